//! Element quality, crack accuracy and cut time against node snapping and the bisection
//! optimisation: the measurement behind docs/method.md's tables.
//!
//! `cargo run --release --example cut_quality` prints a Markdown table. Each row cuts a
//! fresh sheet 30 times with the same gently curved cubic (the bench's path) and reports
//! the median times and the quality of the last result over the triangles the cut changed
//! (the region; the rest of the sheet keeps its grid quality, aspect ratio 1.41).
//! `-- --quick` is the smoke mode the tests run (3 cuts a row instead of 30).
//!
//! A last table cuts a sphere, a torus and a tube by planes, and by strokes through a
//! camera, and the textured tube and a flat grid (its texture plain or distorted) by
//! circles in texture space, with curved stars snapped onto the cut and without
//! (`CutOptions::snap_curved_stars`), and the flat grid by circles grazing its sides.
//!
//! Three more tables cut every scenario of tests/cut_scenarios.rs with the default options,
//! with the refinement threshold d at 2.5 instead of 3, and with the area floor at 1%
//! instead of the thesis's 3%, and report the quality of the triangles each scenario's
//! cuts changed.

#[path = "support/cut_scenarios.rs"]
mod cut_scenarios;

use incise::curve::Blade;
use incise::curve::CutPath;
use incise::cut::{CutOptions, CutPhaseTimes, Cutter};
use incise::refine::RefineOptions;
use incise::{Material, Mesh, SimConfig, Simulation};
use nalgebra::{Point2, Vector3};

fn median(times: &[CutPhaseTimes], f: impl Fn(&CutPhaseTimes) -> f64) -> f64 {
    let mut v: Vec<f64> = times.iter().map(f).collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), incise::Error> {
    let runs = if std::env::args().any(|a| a == "--quick") {
        3
    } else {
        30
    };
    println!(
        "| sheet | snap | refine | crossed | new triangles per crossed | AR mean | AR p95 | AR max | min angle (deg) | area ratio min | max deviation | median cut (ms) | of which refine (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let refined = RefineOptions::default();
    let configurations = [
        (0.0, None, "off"),
        (0.0, Some(refined), "on"),
        (0.1, None, "off"),
        (0.2, None, "off"),
        (0.3, None, "off"),
        (0.4, None, "off"),
        (0.3, Some(refined), "on"),
        (
            0.3,
            Some(RefineOptions {
                split_crack_edges: true,
                ..refined
            }),
            "on, crack edges split",
        ),
    ];
    for (n, span) in [(50usize, 1.02), (300, 1.02 / 6.0)] {
        let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * span, 0.5 + (y - 0.5) * span);
        let path = CutPath::cubic(p(0.0, 0.47), p(0.35, 0.62), p(0.65, 0.36), p(1.0, 0.53))?;
        let base = Mesh::grid(n, n, 1.0, 1.0)?;
        // The broad phase and pieces prepared and kept beside the sheet, as a simulation
        // keeps them.
        let mut prepared = Cutter::new();
        prepared.prepare(&base);
        for (snap, refine, label) in configurations {
            let options = CutOptions {
                snap_fraction: snap,
                refine,
                ..CutOptions::default()
            };
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..runs {
                let (mut mesh, mut cutter) = (base.clone(), prepared.clone());
                mesh.reserve(10_000, 20_000)?;
                cutter.reserve(&mesh, 10_000, 20_000)?;
                let report = cutter.cut(&mut mesh, &path, &options)?;
                times.push(report.time_ms);
                last = Some((report, mesh));
            }
            let Some((report, mesh)) = last else {
                continue;
            };
            let q = mesh.quality_of(&report.delta.changed_triangles);
            println!(
                "| {n}x{n} | {snap} | {label} | {} | {:.2} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} | {:.1e} | {:.3} | {:.3} |",
                report.crossed_triangles,
                report.new_triangles as f64 / report.crossed_triangles as f64,
                q.aspect_ratio.mean,
                q.aspect_ratio.p95,
                q.aspect_ratio.max,
                q.min_angle_deg.min,
                q.area_ratio.min,
                report.max_deviation,
                median(&times, |t| t.total),
                median(&times, |t| t.refine),
            );
        }
    }
    scenarios()?;
    curved_surfaces(if runs < 30 { 4 } else { 40 })
}

/// Blades across curved surfaces, with curved stars snapped onto the blade or left: the
/// worst aspect ratio of each cut's changed triangles (median and worst over `planes`
/// planes through the middle), their p95, the new triangles per crossed one and the
/// largest change of the rest area.
fn curved_surfaces(planes: usize) -> Result<(), incise::Error> {
    println!();
    println!(
        "| cut | curved stars snapped | worst AR, median of cuts | worst AR, worst cut | AR p95, median | cuts with a triangle above 3 | new triangles per crossed, median | largest rest-area change (relative) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let surfaces = [
        (
            "blade across the flat 50 x 50 sheet",
            Mesh::grid(50, 50, 1.0, 1.0)?,
        ),
        (
            "blade across the 50 x 50 sheet turned in space",
            tilted(50)?,
        ),
        (
            "blade across a sphere (icosphere, 5,120 triangles)",
            Mesh::icosphere(SPHERE_RADIUS, 4)?,
        ),
        (
            "blade across a torus (60 x 24)",
            Mesh::torus(0.4, 0.15, 60, 24)?,
        ),
        (
            "blade across an open tube (40 x 40)",
            Mesh::tube(0.2, 1.0, 40, 40)?,
        ),
    ];
    // The snapped vertices of the sphere's blades, each lifted off its star to keep its
    // area: their distances from the sphere the mesh samples, on the star and lifted.
    let mut lifts = Lifts::default();
    for (name, mesh) in &surfaces {
        let p = mesh.positions();
        let lo = p.iter().fold(p[0], |a, b| a.inf(b));
        let hi = p.iter().fold(p[0], |a, b| a.sup(b));
        let (centre, size) = (nalgebra::center(&lo, &hi), (hi - lo).norm());
        for snap_curved_stars in [false, true] {
            let options = CutOptions {
                snap_curved_stars,
                ..CutOptions::default()
            };
            let mut state = 12345u64;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            let mut tally = Tally::default();
            for _ in 0..planes {
                let point = centre + Vector3::new(next(), next(), next()) * 0.1 * size;
                let blade = Blade::plane(point, Vector3::new(next(), next(), next()))?;
                let mut cut = mesh.clone();
                let report = cut.cut_blade(&blade, &options)?;
                tally.add(&report, mesh.rest_area(), cut.rest_area());
                if snap_curved_stars && name.starts_with("blade across a sphere") {
                    lifts.add(mesh, &report.delta.moved_vertices, SPHERE_RADIUS);
                }
            }
            tally.print(name, snap_curved_stars);
        }
    }
    screen_strokes(if planes < 40 { 2 } else { 16 })?;
    texture_circles(if planes < 40 { 2 } else { 16 })?;
    grazing_circles(if planes < 40 { 2 } else { 16 })?;
    lifts.print();
    Ok(())
}

/// The flat unit `n` x `n` sheet turned about a slanted axis: flat, in no coordinate
/// plane.
fn tilted(n: usize) -> Result<Mesh, incise::Error> {
    let grid = Mesh::grid(n, n, 1.0, 1.0)?;
    let turn = nalgebra::Rotation3::new(Vector3::new(0.4, -0.7, 0.3));
    let positions: Vec<[f64; 3]> = grid
        .positions()
        .iter()
        .map(|p| (turn * p).coords.into())
        .collect();
    Mesh::from_indexed(&positions, &triangle_indices(&grid))
}

/// Strokes across a sphere, a torus and a tube seen from the side through a camera
/// (cutting every layer under them), spread over each surface's height on the screen,
/// with curved stars snapped or left: a row each, as in [`curved_surfaces`].
fn screen_strokes(strokes: usize) -> Result<(), incise::Error> {
    let surfaces = [
        ("sphere", Mesh::icosphere(0.5, 4)?),
        ("torus", Mesh::torus(0.4, 0.15, 60, 24)?),
        ("tube", Mesh::tube(0.2, 1.0, 40, 40)?),
    ];
    let viewport = [800.0, 800.0];
    for (name, mesh) in &surfaces {
        let p = mesh.positions();
        let lo = p.iter().fold(p[0], |a, b| a.inf(b));
        let hi = p.iter().fold(p[0], |a, b| a.sup(b));
        let (centre, size) = (nalgebra::center(&lo, &hi), (hi - lo).norm());
        let eye = centre + Vector3::new(2.5, 0.3, 0.4) * (size / 1.8);
        let view_projection = nalgebra::Perspective3::new(1.0, 0.9, 0.01, 20.0).to_homogeneous()
            * nalgebra::Isometry3::look_at_rh(&eye, &centre, &Vector3::z()).to_homogeneous();
        // The surface's extent on the screen, in pixels (y down).
        let camera = incise::Camera::new(view_projection, viewport)?;
        let (mut top, mut bottom, mut left, mut right) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in camera.project_all(p).into_iter().flatten() {
            let (x, y) = (
                (q.x + 1.0) * 0.5 * viewport[0],
                (1.0 - q.y) * 0.5 * viewport[1],
            );
            (top, bottom) = (top.min(y), bottom.max(y));
            (left, right) = (left.min(x), right.max(x));
        }
        for snap_curved_stars in [false, true] {
            let config = SimConfig {
                cut: CutOptions {
                    snap_curved_stars,
                    ..CutOptions::default()
                },
                ..SimConfig::default()
            };
            let mut tally = Tally::default();
            for k in 0..strokes {
                let y = top + (bottom - top) * (k as f64 + 0.5) / strokes as f64;
                let (x0, x1) = (left - 40.0, right + 40.0);
                let w = x1 - x0;
                let clicks = [
                    [x0, y],
                    [x0 + 0.4 * w, y + 0.06 * w],
                    [x0 + 0.6 * w, y - 0.05 * w],
                    [x1, y + 0.02 * w],
                ];
                let mut sim = Simulation::new(mesh.clone(), Material::default(), config)?;
                let report = sim.cut_screen(&view_projection, viewport, &clicks)?;
                tally.add(&report, mesh.rest_area(), sim.mesh().rest_area());
            }
            tally.print(
                &format!("screen strokes across the {name}, every layer"),
                snap_curved_stars,
            );
        }
    }
    Ok(())
}

/// Circles drawn in texture space on the textured tube (its texture the unit square
/// around and along it) and on a flat grid (its texture its own x, y, or a smooth
/// distortion of them), spread over the middle of the texture with radii from a
/// twentieth to three twentieths of it, with curved stars snapped or left: a row each,
/// as in [`curved_surfaces`].
fn texture_circles(circles: usize) -> Result<(), incise::Error> {
    let surfaces = [
        ("the textured tube (40 x 40)", Mesh::tube(0.2, 1.0, 40, 40)?),
        ("the flat 40 x 40 grid", Mesh::grid(40, 40, 1.0, 1.0)?),
        ("the flat grid, texture distorted", distorted_grid(40)?),
    ];
    for (name, mesh) in &surfaces {
        for snap_curved_stars in [false, true] {
            let options = CutOptions {
                snap_curved_stars,
                ..CutOptions::default()
            };
            let mut tally = Tally::default();
            for k in 0..circles {
                let turn = k as f64 * 0.7;
                let centre = Point2::new(0.5 + 0.15 * turn.cos(), 0.5 + 0.15 * turn.sin());
                let radius = 0.05 + 0.1 * ((k * 7) % 16) as f64 / 16.0;
                let mut cut = mesh.clone();
                let report = cut.cut_uv(&[CutPath::circle(centre, radius)?], &options)?;
                tally.add(&report, mesh.rest_area(), cut.rest_area());
            }
            tally.print(
                &format!("texture-space circles on {name}"),
                snap_curved_stars,
            );
        }
    }
    Ok(())
}

/// Circles about the middle of the flat 40 x 40 grid meeting its four sides at small
/// angles, from half a degree to two: the flat sheet's case of a stroke grazing the
/// tube's rim, the cut and the outline closing a wedge no triangle of the thesis's
/// quality fills above the area floor. A row each, as in [`curved_surfaces`].
fn grazing_circles(circles: usize) -> Result<(), incise::Error> {
    let grid = Mesh::grid(40, 40, 1.0, 1.0)?;
    for snap_curved_stars in [false, true] {
        let options = CutOptions {
            snap_curved_stars,
            ..CutOptions::default()
        };
        let mut tally = Tally::default();
        for k in 0..circles {
            let angle = (0.5 + 1.5 * k as f64 / (circles - 1).max(1) as f64).to_radians();
            let circle = CutPath::circle(Point2::new(0.5, 0.5), 0.5 / angle.cos())?;
            let mut cut = grid.clone();
            let report = cut.cut(&circle, &options)?;
            tally.add(&report, grid.rest_area(), cut.rest_area());
        }
        tally.print(
            "circles grazing the flat 40 x 40 grid's sides (0.5 to 2 degrees)",
            snap_curved_stars,
        );
    }
    Ok(())
}

/// A flat n x n grid over the unit square textured by (x + 0.3 x y, y + 0.2 x²): one
/// affine map inside each triangle, none over any vertex's star.
fn distorted_grid(n: usize) -> Result<Mesh, incise::Error> {
    let grid = Mesh::grid(n, n, 1.0, 1.0)?;
    let positions: Vec<[f64; 3]> = grid.positions().iter().map(|p| p.coords.into()).collect();
    let uvs: Vec<[f64; 2]> = grid
        .positions()
        .iter()
        .map(|p| [p.x + 0.3 * p.x * p.y, p.y + 0.2 * p.x * p.x])
        .collect();
    Mesh::from_indexed_with_uvs(&positions, &uvs, &triangle_indices(&grid))
}

/// A mesh's triangles as vertex indices, as `Mesh::from_indexed` takes them.
fn triangle_indices(mesh: &Mesh) -> Vec<[u32; 3]> {
    mesh.triangles()
        .iter()
        .map(|t| t.vertices.map(|v| v.0))
        .collect()
}

/// A row of the curved surfaces' table, gathered over its cuts.
#[derive(Default)]
struct Tally {
    worst: Vec<f64>,
    p95: Vec<f64>,
    added: Vec<f64>,
    area_change: f64,
}

impl Tally {
    fn add(&mut self, report: &incise::CutReport, area_before: f64, area_after: f64) {
        if let Some(r) = &report.refine {
            self.worst.push(r.after.aspect_ratio.max);
            self.p95.push(r.after.aspect_ratio.p95);
        }
        self.added
            .push(report.new_triangles as f64 / report.crossed_triangles.max(1) as f64);
        self.area_change = self
            .area_change
            .max(((area_after - area_before) / area_before).abs());
    }

    fn print(self, name: &str, snapped: bool) {
        let cuts = self.added.len();
        let above = self.worst.iter().filter(|&&w| w > 3.0).count();
        let worst_cut = self.worst.iter().copied().fold(0.0, f64::max);
        println!(
            "| {name} | {} | {:.2} | {:.2} | {:.2} | {above} of {cuts} | {:.2} | {:.1e} |",
            if snapped { "yes" } else { "no" },
            median_of(self.worst),
            worst_cut,
            median_of(self.p95),
            median_of(self.added),
            self.area_change,
        );
    }
}

/// The radius of the sphere the curved-surface table cuts.
const SPHERE_RADIUS: f64 = 0.5;

/// Distances from the sphere of its snapped vertices, over the mean edge: where the point
/// on the star alone would lie, and where the lift that keeps the star's area puts it.
#[derive(Default)]
struct Lifts {
    on_star: Vec<f64>,
    lifted: Vec<f64>,
}

impl Lifts {
    /// The snaps `moves` made on `sphere` (centred at the origin), in order.
    fn add(&mut self, sphere: &Mesh, moves: &[incise::mesh::MovedVertex], radius: f64) {
        let edges = sphere.edges();
        let mean_edge = edges
            .iter()
            .map(|e| {
                let [a, b] = e.vertices.map(|v| sphere.positions()[v.index()]);
                (b - a).norm()
            })
            .sum::<f64>()
            / edges.len() as f64;
        let mut positions = sphere.positions().to_vec();
        for m in moves {
            let flat = incise::mesh::MovedVertex {
                normal_offset: 0.0,
                ..*m
            };
            let (Some(on_star), Some(lifted)) = (flat.carried(&positions), m.carried(&positions))
            else {
                continue;
            };
            let off = |p: nalgebra::Point3<f64>| (p.coords.norm() - radius).abs() / mean_edge;
            self.on_star.push(off(on_star));
            self.lifted.push(off(lifted));
            positions[m.id.index()] = lifted;
        }
    }

    fn print(self) {
        if self.lifted.is_empty() {
            return;
        }
        let largest = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        println!();
        println!(
            "Snapped vertices of the sphere's blades ({}), distance from the sphere over the mean edge: on the star median {:.1e}, largest {:.1e}; lifted to keep the star's area median {:.1e}, largest {:.1e}.",
            self.lifted.len(),
            median_of(self.on_star.clone()),
            largest(&self.on_star),
            median_of(self.lifted.clone()),
            largest(&self.lifted),
        );
    }
}

/// The middle value (upper median) of `v`.
fn median_of(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Quality of each scenario's cut triangles with the default options.
fn scenarios() -> Result<(), incise::Error> {
    // The thesis's threshold d = 3 and area floor 3% (the defaults), a stricter d = 2.5,
    // and a lower floor of 1%.
    for (d, area_floor) in [(3.0, 0.03), (2.5, 0.03), (3.0, 0.01)] {
        let options = CutOptions {
            refine: Some(RefineOptions {
                max_aspect_ratio: d,
                min_area_ratio: area_floor,
                ..RefineOptions::default()
            }),
            ..CutOptions::default()
        };
        let floor_label = if area_floor == 0.03 {
            String::new()
        } else {
            format!(", area floor {}%", area_floor * 100.0)
        };
        println!();
        println!(
            "| scenario (d = {d}{floor_label}) | crossed | new triangles per crossed | AR p95 | AR max | min angle (deg) | above d: below area floor | above d: walk ends on a crack |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for (name, n, cuts) in cut_scenarios::all()? {
            let mut mesh = Mesh::grid(n, n, 1.0, 1.0)?;
            let (mut crossed, mut new, mut changed) = (0, 0, Vec::new());
            let (mut floor, mut crack) = (0, 0);
            for paths in &cuts {
                let report = mesh.cut_all(paths, &options)?;
                crossed += report.crossed_triangles;
                new += report.new_triangles;
                changed.extend(report.delta.changed_triangles.iter().copied());
                if let Some(r) = &report.refine {
                    floor += r.limits.below_area_floor;
                    crack += r.limits.blocked_by_crack;
                }
            }
            changed.sort_unstable();
            changed.dedup();
            let q = mesh.quality_of(&changed);
            println!(
                "| {name} | {crossed} | {:.2} | {:.2} | {:.2} | {:.2} | {floor} | {crack} |",
                new as f64 / crossed.max(1) as f64,
                q.aspect_ratio.p95,
                q.aspect_ratio.max,
                q.min_angle_deg.min,
            );
        }
    }
    Ok(())
}
