//! Checks every cut must pass, shared by the scenario and property tests.

use incise::curve::CutPath;
use incise::fem::Assembly;
use incise::{EdgeKind, Mesh, Simulation, TriangleId};
use nalgebra::Point2;

/// Distance from `q` to the path: dense sampling, then around every local minimum a
/// zoom that samples its bracket afresh and keeps the best sample's neighbours (a looping
/// path can pass near `q` more than once). A golden-section search assumed the distance
/// unimodal within a sample's bracket; beside the sharp turn of a loop it is not, and it
/// settled 6e-8 from a crack vertex that lies on the path (proptest).
pub fn distance_to_path(path: &CutPath, q: Point2<f64>) -> f64 {
    sampled_distance(path, q, 400, 1)
}

/// [`distance_to_path`] with 200,000 samples a segment and a zoom bracket of two
/// samples each side: for the rare vertex the coarse search puts off the path. Beside a
/// near-cusp of a loopy cubic the nearest point lay 1.5 coarse samples from the sampled
/// local minimum, so the coarse zoom settled 1.7e-5 off a vertex lying on the path
/// (proptest, seed 22). Too slow to run for every vertex and path.
pub fn dense_distance_to_path(path: &CutPath, q: Point2<f64>) -> f64 {
    sampled_distance(path, q, 200_000, 2)
}

fn sampled_distance(path: &CutPath, q: Point2<f64>, n: usize, bracket: usize) -> f64 {
    const ZOOM: usize = 16;
    let mut best = f64::INFINITY;
    for s in path.segments() {
        let at = |t: f64| (s.point(t) - q).norm();
        let d: Vec<f64> = (0..=n).map(|i| at(i as f64 / n as f64)).collect();
        for i in 0..=n {
            best = best.min(d[i]);
            let left = if i == 0 { f64::INFINITY } else { d[i - 1] };
            let right = if i == n { f64::INFINITY } else { d[i + 1] };
            if d[i] > left || d[i] > right {
                continue;
            }
            let (mut a, mut b) = (
                i.saturating_sub(bracket) as f64 / n as f64,
                (i + bracket).min(n) as f64 / n as f64,
            );
            // Each round keeps two of sixteen steps: the bracket shrinks eightfold,
            // to below 1e-16 of the parameter in twenty rounds.
            for _ in 0..20 {
                let step = (b - a) / ZOOM as f64;
                let (k, dk) = (0..=ZOOM)
                    .map(|k| (k, at(a + step * k as f64)))
                    .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
                best = best.min(dk);
                (a, b) = (
                    a + step * (k as f64 - 1.0).max(0.0),
                    a + step * (k as f64 + 1.0).min(ZOOM as f64),
                );
            }
        }
    }
    best
}

/// Every triangle of a flat sheet turns counter-clockwise, judged exactly (robust
/// orientation): a sliver 2e-20 rad wide is still the right way round.
pub fn assert_every_triangle_turns_counter_clockwise(mesh: &Mesh) {
    for t in 0..mesh.triangle_count() {
        let c = mesh.corners(TriangleId(t as u32)).unwrap().map(|p| p.xy());
        let turn = incise::geometry::orient2d(&c[0], &c[1], &c[2]);
        assert!(
            turn > 0.0,
            "triangle {t} is not counter-clockwise: {turn:e}"
        );
    }
}

/// What a cut's invariants are judged against: the mesh's area and vertices before it.
pub struct Before {
    area: f64,
    positions: Vec<Point2<f64>>,
    longest_edge: f64,
}

impl Before {
    /// The baseline of `mesh` as it is now.
    pub fn of(mesh: &Mesh) -> Before {
        let mut positions: Vec<Point2<f64>> = mesh.positions().iter().map(|p| p.xy()).collect();
        positions.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let longest_edge = mesh
            .edges()
            .iter()
            .map(|e| {
                (mesh.positions()[e.vertices[1].index()] - mesh.positions()[e.vertices[0].index()])
                    .norm()
            })
            .fold(0.0, f64::max);
        Before {
            area: mesh.rest_area(),
            positions,
            longest_edge,
        }
    }

    /// Count the vertices of `mesh` off every crack as there before the cut too (for a
    /// sequence of cuts checked once at its end, called before each cut): the cutter may
    /// pass a later path through any of them.
    pub fn include(&mut self, mesh: &Mesh) {
        let on_crack: std::collections::HashSet<u32> = mesh
            .edges()
            .iter()
            .filter(|e| e.kind() == EdgeKind::Crack)
            .flat_map(|e| e.vertices.map(|v| v.0))
            .collect();
        for (v, p) in mesh.positions().iter().enumerate() {
            if !on_crack.contains(&(v as u32)) {
                self.positions.push(p.xy());
            }
        }
        self.positions
            .sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        self.positions.dedup();
    }

    /// The rest area before the cut.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Whether a vertex stood at `q` before the cut.
    fn had_vertex_at(&self, q: Point2<f64>) -> bool {
        self.positions
            .binary_search_by(|a| a.x.total_cmp(&q.x).then(a.y.total_cmp(&q.y)))
            .is_ok()
    }
}

/// How far off its path a vertex that was there before the cut may lie on the new crack,
/// as a fraction of the longest edge before it: the cutter passes a path through a vertex
/// it crosses an edge within a thousandth of an edge from (rather than making a sliver
/// beside it), and snapping may lengthen an edge a little first.
const MERGED_VERTEX_OFFSET: f64 = 2e-3;

/// The invariants of a cut on a flat sheet: conformal, area kept, every triangle
/// counter-clockwise with positive area and none flat (its height under 1e-12 of its
/// longest edge), every crack vertex the cut made on one of the paths to 1e-12, and one
/// that was there before within [`MERGED_VERTEX_OFFSET`] of an edge.
pub fn assert_cut_invariants(mesh: &Mesh, before: &Before, paths: &[&CutPath]) {
    mesh.check_conformity().expect("conformal after the cut");
    let area = mesh.rest_area();
    let area_before = before.area;
    assert!(
        (area - area_before).abs() <= 1e-12 * area_before,
        "area {area} vs {area_before}"
    );
    assert_every_triangle_turns_counter_clockwise(mesh);
    assert_eq!(mesh.quality().flat_triangles, 0, "a flat triangle");
    for e in mesh.edges() {
        if e.kind() != EdgeKind::Crack {
            continue;
        }
        for v in e.vertices {
            let q = mesh.position(v).unwrap().xy();
            let nearest = |distance: fn(&CutPath, Point2<f64>) -> f64| {
                paths
                    .iter()
                    .map(|p| distance(p, q))
                    .fold(f64::INFINITY, f64::min)
            };
            let mut d = nearest(distance_to_path);
            if d > 1e-12 {
                d = nearest(dense_distance_to_path);
            }
            if before.had_vertex_at(q) {
                let reach = MERGED_VERTEX_OFFSET * before.longest_edge;
                assert!(
                    d <= reach.max(1e-12),
                    "crack vertex {v} at {q:?} (there before the cut) is {d} off the path"
                );
            } else {
                assert!(d <= 1e-12, "crack vertex {v} at {q:?} is {d} off the path");
            }
        }
    }
}

/// Distance from `q` to the nearest crack edge.
pub fn distance_to_crack(mesh: &Mesh, q: Point2<f64>) -> f64 {
    mesh.edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .map(|e| {
            let (a, b) = (
                mesh.position(e.vertices[0]).unwrap().xy(),
                mesh.position(e.vertices[1]).unwrap().xy(),
            );
            let d = b - a;
            let t = ((q - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (a + d * t - q).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// How closely the report's deviation finds the crack's largest distance from the path
/// (`src/incision/report.rs` searches each chord's stretch to a thousandth).
pub const DEVIATION_ACCURACY: f64 = 2e-3;

/// A point of `path` (129 samples a segment) more than the chordal tolerance `tol` inside
/// the sheet `[0, size.x] x [0, size.y]` that lies further than `reach` from every crack
/// edge, with that distance; `None` when the crack covers the path.
pub fn uncovered_point(
    mesh: &Mesh,
    path: &CutPath,
    tol: f64,
    reach: f64,
    size: Point2<f64>,
) -> Option<(Point2<f64>, f64)> {
    path.segments()
        .iter()
        .flat_map(|s| (0..=128).map(move |k| s.point(k as f64 / 128.0)))
        .filter(|q| q.x > tol && q.y > tol && q.x < size.x - tol && q.y < size.y - tol)
        .map(|q| (q, distance_to_crack(mesh, q)))
        .find(|&(_, d)| d > reach)
}

/// Refinement leaves a changed triangle with aspect ratio above `d` only for a reason
/// its report gives: below the area-ratio floor, or its longest-edge path ends on a crack
/// edge refinement may not split; no budget ran out and no edit was refused.
pub fn assert_ill_shaped_triangles_accounted_for(mesh: &Mesh, report: &incise::CutReport, d: f64) {
    let Some(refined) = &report.refine else {
        assert!(
            !report.changed,
            "a changed mesh without a refinement report"
        );
        return;
    };
    let ill_shaped = report
        .delta
        .changed_triangles
        .iter()
        .filter(|&&t| mesh.aspect_ratio(t).unwrap() > d)
        .count();
    let limits = refined.limits;
    assert_eq!(
        ill_shaped,
        limits.below_area_floor + limits.blocked_by_crack,
        "{limits:?}"
    );
    assert!(
        !limits.budget_exhausted && !limits.edit_refused,
        "{limits:?}"
    );
}

/// How far inside a circumcircle, relative to the in-circle determinant's rounding
/// scale, a vertex may lie before its edge counts as not locally Delaunay: far above
/// rounding, far below the 1.5% of a real violation.
const DELAUNAY_SLACK: f64 = 1e-10;

/// The edges inside one original element (both triangles descend from it) that are not
/// cracks yet fail the empty-circumcircle test: the conditional Delaunay property of the
/// cut says there are none. Returns (edge, how far inside, relative).
pub fn conditional_delaunay_violations(mesh: &Mesh) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    for (k, e) in mesh.edges().iter().enumerate() {
        let (first, second) = e.triangles();
        let Some(second) = second else { continue };
        if e.kind() == EdgeKind::Crack {
            continue;
        }
        let (t1, t2) = (
            mesh.triangles()[first.index()],
            mesh.triangles()[second.index()],
        );
        if t1.origin != t2.origin {
            continue;
        }
        let apex = |t: &incise::mesh::Triangle| {
            *t.vertices
                .iter()
                .find(|v| !e.vertices.contains(v))
                .expect("a triangle has a vertex off each of its edges")
        };
        let corners = t1.vertices.map(|v| mesh.position(v).unwrap().xy());
        let d = mesh.position(apex(&t2)).unwrap().xy();
        let inside = incise::geometry::incircle(&corners[0], &corners[1], &corners[2], &d);
        let scale = corners
            .iter()
            .map(|c| (c - d).norm_squared())
            .fold(0.0, f64::max)
            * corners
                .iter()
                .map(|c| (c - d).norm())
                .fold(0.0, f64::max)
                .powi(2);
        if inside > DELAUNAY_SLACK * scale {
            out.push((k, inside / scale));
        }
    }
    out
}

/// The largest difference between the simulation's stiffness, refreshed at its
/// positions, and a fresh assembly's, relative to the largest entry.
pub fn assembly_difference(sim: &Simulation) -> f64 {
    let mut kept = sim.assembly().clone();
    kept.refresh(sim.positions()).unwrap();
    let fresh = Assembly::new(sim.mesh(), sim.material(), sim.positions()).unwrap();
    let (a, b) = (kept.stiffness_matrix(), fresh.stiffness_matrix());
    let dense = |m: &incise::solve::SymmetricCsc| {
        let mut d = std::collections::BTreeMap::new();
        for c in 0..m.n() {
            for k in m.col_ptr()[c]..m.col_ptr()[c + 1] {
                d.insert((m.rows()[k], c), m.values()[k]);
            }
        }
        d
    };
    let (da, db) = (dense(&a), dense(&b));
    let scale = db.values().fold(0.0f64, |s, v| s.max(v.abs()));
    let keys: std::collections::BTreeSet<_> = da.keys().chain(db.keys()).collect();
    let worst = keys
        .into_iter()
        .map(|k| (da.get(k).unwrap_or(&0.0) - db.get(k).unwrap_or(&0.0)).abs())
        .fold(0.0, f64::max);
    worst / scale
}
