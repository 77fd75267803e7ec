//! The thesis's chapter 5, reproduced side by side: writes `docs/thesis-comparison.md`
//! and its plots from what this run measures, each table beside the thesis's own figures
//! (quoted as the thesis's).
//!
//! `cargo run --release --example thesis_tables` (a few minutes here);
//! `-- --quick --out DIR` is the smoke mode the tests run (small sheets, few repeats,
//! written to DIR; not the report).

// Both support files serve other examples and benches too.
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;
#[allow(dead_code)]
#[path = "support/plot.rs"]
mod plot;
#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;
#[path = "support/thesis_measure.rs"]
mod thesis_measure;
#[allow(dead_code)]
#[path = "support/thesis_patterns.rs"]
mod thesis_patterns;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use incise::refine::RefineOptions;
use incise::solve::{NormalisationKind, NormalisationSettings, SymmetricCsc, estimate_condition};
use incise::{CutOptions, CutPath};
use nalgebra::{Point2, Vector2};
use thesis_measure::{
    CG_TOLERANCE, DT, Fallible, Random, cg_solve, condition, copy, hanging, mean_sd, median, ms,
    new_element_quality, pm,
};
use thesis_patterns::{small_sheet_scenes, thesis_patterns_at};

/// The sizes and repeats of one run.
struct Sizes {
    /// The thesis's 2,500-vertex sheet's side (50).
    sheet: usize,
    /// Random placements of each pattern (the thesis: ten).
    placements: usize,
    /// Random punches per aspect-ratio target (the thesis: twenty).
    punches: usize,
    /// Rounds of each Table 5.3 frame.
    rounds: usize,
    /// Sheet sides for the dense normalisation, and the thesis's (80: 6,400 vertices).
    normalised: Vec<usize>,
    thesis_normalised: usize,
}

fn main() -> Fallible<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("docs"));
    std::fs::create_dir_all(out.join("images"))?;
    let sizes = if quick {
        Sizes {
            sheet: 12,
            placements: 2,
            punches: 2,
            rounds: 3,
            normalised: vec![5, 6],
            thesis_normalised: 10,
        }
    } else {
        Sizes {
            sheet: 50,
            placements: 10,
            punches: 20,
            rounds: 15,
            normalised: vec![10, 14, 20],
            thesis_normalised: 80,
        }
    };
    let started = Instant::now();
    let mut md = String::new();
    writeln!(md, "# The thesis's chapter 5, side by side\n")?;
    writeln!(
        md,
        "Written by `cargo run --release --example thesis_tables`{} on {} ({} logical \
         cores), in {{TOTAL}} s; every figure of ours below is what that run measured. The \
         thesis's figures are quoted as the thesis gives them: its machine was a laptop \
         with an Intel Core i7-6700HQ at 2.60 GHz and a GeForce GTX 970M, its frames \
         included rendering (OpenGL) and its solver was its own CG; ours are the library \
         alone, without rendering, one thread. Its frames are reported as the lowest frames \
         per second; ours as milliseconds (1000 / ms is frames per second).\n",
        if quick {
            " -- --quick (smoke mode: small sheets, few repeats; not the report)"
        } else {
            ""
        },
        sheets::machine(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
    )?;
    let section = |name: &str| eprintln!("[{:.0} s] {name}", started.elapsed().as_secs_f64());

    section("Tables 5.1 and 5.2");
    patterns_tables(&mut md, &sizes, &out)?;
    section("the curvature-point rule");
    curvature_rules(&mut md, &sizes)?;
    section("§5.2 punches");
    punches(&mut md, &sizes, &out)?;
    section("Table 5.3");
    small_sheet_frames(&mut md, &sizes)?;
    section("Table 5.4");
    normalisation(&mut md, &sizes)?;
    section("the kirigami");
    kirigami(&mut md, &sizes, &out)?;

    let md = md.replace(
        "{TOTAL}",
        &format!("{:.0}", started.elapsed().as_secs_f64()),
    );
    std::fs::write(out.join("thesis-comparison.md"), md)?;
    println!(
        "wrote {} in {:.0} s",
        out.join("thesis-comparison.md").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The thesis's conditions for Tables 5.1-5.2: no optimisation (our node snapping and
/// refinement both off).
fn unoptimised() -> CutOptions {
    CutOptions {
        snap_fraction: 0.0,
        refine: None,
        ..CutOptions::default()
    }
}

/// A random place for a pattern: up to half a cell of the `n` x `n` sheet either way.
fn jitter(random: &mut Random, n: usize) -> Vector2<f64> {
    let cell = 1.0 / (n as f64 - 1.0);
    Vector2::new(
        random.between(-0.5, 0.5) * cell,
        random.between(-0.5, 0.5) * cell,
    )
}

/// What one cut of a pattern measured.
#[derive(Default)]
struct PatternRun {
    intersected: Vec<f64>,
    aspect: Vec<f64>,
    area: Vec<f64>,
    condition: Vec<f64>,
    cg_iterations: Vec<f64>,
    cg_ms: Vec<f64>,
    frame_ms: Vec<f64>,
}

/// Cut `path` into a copy of `base` with `options` (the simulation's cut options) and
/// record the new elements' quality, the system's condition, a CG solve and the frame
/// (the cut and a direct step).
fn measure_cut(
    base: &incise::Simulation,
    path: &CutPath,
    options: CutOptions,
    into: &mut PatternRun,
) -> Fallible<()> {
    let mut snapshot = base.snapshot();
    snapshot.config.cut = options;
    let mut sim = incise::Simulation::from_snapshot(snapshot)?;
    sim.prepare_for_cutting(20_000, 40_000)?;
    sim.step(DT)?;
    let start = Instant::now();
    let report = sim.cut(path)?;
    sim.step(DT)?;
    into.frame_ms.push(ms(start));
    let (aspect, area) = new_element_quality(sim.mesh(), &report);
    into.aspect.push(mean_sd(&aspect).0);
    into.area.push(mean_sd(&area).0);
    into.condition.push(condition(&mut sim)?);
    let (iterations, solve_ms) = cg_solve(&sim)?;
    into.cg_iterations.push(iterations as f64);
    into.cg_ms.push(solve_ms);
    Ok(())
}

fn patterns_tables(md: &mut String, sizes: &Sizes, out: &std::path::Path) -> Fallible<()> {
    let n = sizes.sheet;
    let base = hanging(n)?;
    let mut random = Random::new(51);
    let names: Vec<&str> = thesis_patterns_at(1.0, Vector2::zeros())
        .iter()
        .map(|(name, _)| *name)
        .collect();
    let mut plain: Vec<PatternRun> = names.iter().map(|_| PatternRun::default()).collect();
    let mut ours: Vec<PatternRun> = names.iter().map(|_| PatternRun::default()).collect();
    for _ in 0..sizes.placements {
        let offset = jitter(&mut random, n);
        for (k, (_, path)) in thesis_patterns_at(1.0, offset).into_iter().enumerate() {
            // Intersected: the triangles of the uncut sheet the path crosses.
            let mut probe = base.mesh().clone();
            let crossed = probe.cut(&path, &unoptimised())?.crossed_triangles;
            plain[k].intersected.push(crossed as f64);
            measure_cut(&base, &path, unoptimised(), &mut plain[k])?;
            measure_cut(&base, &path, CutOptions::default(), &mut ours[k])?;
        }
    }
    // The thesis's figures of the same pattern, in our order: its (a) straight-ish, (b)
    // curvy, (d) flower-like, and (c), read as our disc.
    let thesis_intersected = ["151 ± 3 (a)", "152 ± 6 (b)", "152 ± 2 (d)", "151 ± 4 (c)"];
    writeln!(
        md,
        "## Table 5.1 and Fig. 5.1: the four patterns\n\n\
         The {n} x {n} sheet (the thesis's 2,500 vertices and 4,802 triangles at 50 x 50), \
         hanging by its top edge; each pattern cut {} times, moved at random by up to half a \
         cell each way. The thesis's Fig. 5.1 shows a straight-ish line, a curvy cut, and \
         two closed cuts, (d) flower-like; we read (c) as a disc. *Intersected*: the \
         triangles of the uncut sheet the path crosses.\n",
        sizes.placements
    )?;
    // Fig. 5.1: each pattern at its place, cut with the defaults.
    let mut pictures = Vec::new();
    for (k, (_, path)) in thesis_patterns_at(1.0, Vector2::zeros())
        .into_iter()
        .enumerate()
    {
        let mut mesh = base.mesh().clone();
        mesh.cut(&path, &CutOptions::default())?;
        let name = format!("thesis-pattern-{}.png", k + 1);
        picture::rest_mesh(&mesh, &out.join("images").join(&name), 300)?;
        pictures.push(name);
    }
    writeln!(md, "| {} |", names.join(" | "))?;
    writeln!(md, "|{}", "---|".repeat(names.len()))?;
    let cells: Vec<String> = pictures
        .iter()
        .zip(&names)
        .map(|(file, name)| format!("![{name}](images/{file})"))
        .collect();
    writeln!(md, "| {} |\n", cells.join(" | "))?;
    writeln!(md, "| pattern | intersected (ours) | the thesis |")?;
    writeln!(md, "|---|---|---|")?;
    for (k, name) in names.iter().enumerate() {
        writeln!(
            md,
            "| {name} | {} | {} |",
            pm(&plain[k].intersected, 1),
            thesis_intersected[k]
        )?;
    }
    writeln!(
        md,
        "\n## Table 5.2: the patterns without optimisation, and with ours\n\n\
         *Without*: the conditional Delaunay triangulation of each crossed triangle only \
         (no node snapping, no refinement), as the thesis's Table 5.2 was made. *Ours*: the \
         defaults (node snapping and the bisection refinement to aspect ratio 3). Aspect \
         ratio (longest over shortest edge) and area ratio (area over the original \
         element's) of the triangles the cut wrote, means over the cuts of each one's mean; \
         the condition number of the step's system after the cut; plain CG to a relative \
         residual of {CG_TOLERANCE:.0e} on it; the frame: the cut and the next step with \
         the direct solver.\n"
    )?;
    writeln!(
        md,
        "| pattern | | aspect ratio | area ratio | condition number | CG iterations | CG ms | frame ms |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    let thesis_rows = [
        "(a) | 4.26 ± 1.16 | 0.16 ± 0.17 | (1.37 ± 0.18) × 10⁵ | — | 68.21 | 1000 / 13.39 FPS",
        "(b) | 4.64 ± 1.38 | 0.37 ± 0.23 | (5.08 ± 0.70) × 10⁵ | — | 74.27 | 1000 / 12.48 FPS",
        "(d) | 14.90 ± 6.44 | 0.33 ± 0.26 | (1.42 ± 0.32) × 10⁶ | — | 193.50 | 1000 / 4.99 FPS",
        "(c) | 14.08 ± 7.12 | 0.06 ± 0.04 | (5.65 ± 0.38) × 10⁵ | — | 114.04 | 1000 / 8.30 FPS",
    ];
    for (k, name) in names.iter().enumerate() {
        for (label, run) in [("without", &plain[k]), ("ours", &ours[k])] {
            writeln!(
                md,
                "| {name} | {label} | {} | {} | {:.3e} | {:.0} | {:.1} | {:.2} |",
                pm(&run.aspect, 2),
                pm(&run.area, 2),
                mean_sd(&run.condition).0,
                mean_sd(&run.cg_iterations).0,
                mean_sd(&run.cg_ms).0,
                median(run.frame_ms.clone()),
            )?;
        }
        writeln!(md, "| {name} | the thesis {} |", thesis_rows[k])?;
    }
    writeln!(
        md,
        "\nEach pattern's thesis row is its Table 5.2's row of the same pattern, lettered as \
         its Fig. 5.1 letters it ((c) read as our disc); its frame column is its lowest \
         frames per second during the cut. Its condition numbers are of its global \
         stiffness matrix; ours of the matrix a step solves, `M + h D + h² K`.\n"
    )?;
    Ok(())
}

/// The curvature-point rule: off, the crate's reading and the thesis's, on the four
/// patterns (no refinement, so the points show).
fn curvature_rules(md: &mut String, sizes: &Sizes) -> Fallible<()> {
    let n = sizes.sheet;
    let sheet = hanging(n)?.mesh().clone();
    writeln!(
        md,
        "## The curvature-point rule (thesis 3.1.2)\n\n\
         The thesis adds the path's point of largest curvature inside a crossed triangle \
         where the chord between the two crossings is longer than the segment between the \
         midpoints of the two crossed edges. The crate's default compares the chord with \
         the triangle's shortest half-edge instead and adds the point only where its chordal \
         subdivision (chords within 5% of the mean edge of the path) added none; \
         `CutOptions::thesis_curvature_rule` applies the thesis's rule as stated. Each \
         pattern cut once at its place on the {n} x {n} sheet, and a turn sharper than a \
         triangle on two coarse sheets with the chordal tolerance loosened (the last rows), \
         node snapping on, no refinement: crack vertices made, the largest distance from the crack to the path \
         (the report's `max_deviation`, in material units; the sheet's edge is {:.4}), and \
         the aspect ratio of the triangles written.\n",
        1.0 / (n as f64 - 1.0)
    )?;
    writeln!(
        md,
        "| pattern | rule | crack vertices | largest deviation | aspect ratio mean | aspect ratio max |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    let rules = [
        ("none", false, false),
        ("the crate's", true, false),
        ("the thesis's", true, true),
    ];
    // Beside the four patterns, a turn sharper than a triangle on coarse sheets with the
    // chordal tolerance loosened, where the subdivision leaves the rules room to act.
    let tight = CutPath::cubic(
        Point2::new(-0.02, 0.3),
        Point2::new(1.2, 0.6),
        Point2::new(-0.2, 0.6),
        Point2::new(1.02, 0.3),
    )?;
    // On the 12 x 12 sheet the subdivision adds no point and the crate's rule acts; on
    // the 10 x 10 one with a tighter tolerance it does, and only the thesis's acts.
    let cases = thesis_patterns_at(1.0, Vector2::zeros())
        .into_iter()
        .map(|(name, path)| (name, path, sheet.clone(), None))
        .chain([
            (
                "tight turn, 12 x 12, tolerance 0.5",
                tight.clone(),
                incise::Mesh::grid(12, 12, 1.0, 1.0)?,
                Some(0.5),
            ),
            (
                "tight turn, 10 x 10, tolerance 0.05",
                tight,
                incise::Mesh::grid(10, 10, 1.0, 1.0)?,
                Some(0.05),
            ),
        ]);
    for (name, path, sheet, tolerance) in cases {
        for (label, curvature_points, thesis) in rules {
            let options = CutOptions {
                curvature_points,
                thesis_curvature_rule: thesis,
                chordal_tolerance: tolerance,
                refine: None,
                ..CutOptions::default()
            };
            let mut mesh = sheet.clone();
            let report = mesh.cut(&path, &options)?;
            let (aspect, _) = new_element_quality(&mesh, &report);
            let max = aspect.iter().copied().fold(0.0, f64::max);
            writeln!(
                md,
                "| {name} | {label} | {} | {:.2e} | {:.2} | {:.2} |",
                report.new_vertices,
                report.max_deviation,
                mean_sd(&aspect).0,
                max
            )?;
        }
    }
    writeln!(md)?;
    Ok(())
}

/// A random flower-like closed path (the thesis's §5.2 punches): a base radius with a few
/// lobes about a point near the middle of the sheet.
fn random_punch(random: &mut Random) -> Fallible<CutPath> {
    let centre = Point2::new(random.between(0.4, 0.6), random.between(0.4, 0.6));
    let base = random.between(0.12, 0.2);
    let lobes = (random.between(4.0, 8.0)) as usize;
    let depth = random.between(0.15, 0.3) * base;
    let turn = random.between(0.0, std::f64::consts::TAU);
    let points: Vec<Point2<f64>> = (0..=72)
        .map(|k| {
            let a = k as f64 / 72.0 * std::f64::consts::TAU;
            let r = base + depth * (lobes as f64 * a + turn).cos();
            centre + Vector2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    Ok(CutPath::polyline(&points)?)
}

fn punches(md: &mut String, sizes: &Sizes, out: &std::path::Path) -> Fallible<()> {
    let n = sizes.sheet;
    let base = hanging(n)?;
    let mut random = Random::new(52);
    let shapes: Vec<CutPath> = (0..sizes.punches)
        .map(|_| random_punch(&mut random))
        .collect::<Fallible<_>>()?;
    writeln!(
        md,
        "## §5.2, Figs. 5.2-5.8: random punches at aspect-ratio targets\n\n\
         {} random flower-like punches on the {n} x {n} sheet, each cut with the refinement \
         bounded by an aspect-ratio target (a triangle above it is bisected unless its area \
         ratio is at or below 3%) and, first, without any optimisation. Means over the \
         punches: the aspect ratio and area ratio of the triangles the cut wrote, the \
         triangles added, the cut's time (locate to assembly), the condition number after \
         it and a plain-CG solve (to {CG_TOLERANCE:.0e}).\n",
        sizes.punches
    )?;
    writeln!(
        md,
        "| aspect-ratio target | aspect ratio | area ratio | triangles added | cut ms | condition number | CG ms |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    let targets = [
        None,
        Some(2.0),
        Some(2.5),
        Some(3.0),
        Some(3.5),
        Some(4.0),
        Some(5.0),
    ];
    let mut added_points = Vec::new();
    let mut time_points = Vec::new();
    for target in targets {
        let options = match target {
            None => unoptimised(),
            Some(t) => CutOptions {
                refine: Some(RefineOptions {
                    max_aspect_ratio: t,
                    ..RefineOptions::default()
                }),
                ..CutOptions::default()
            },
        };
        let (mut aspect, mut area, mut added, mut cut_ms, mut cond, mut cg) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        for shape in &shapes {
            let mut snapshot = base.snapshot();
            snapshot.config.cut = options;
            let mut sim = incise::Simulation::from_snapshot(snapshot)?;
            sim.prepare_for_cutting(20_000, 40_000)?;
            let before = sim.mesh().triangle_count();
            let report = sim.cut(shape)?;
            let (a, r) = new_element_quality(sim.mesh(), &report);
            aspect.push(mean_sd(&a).0);
            area.push(mean_sd(&r).0);
            added.push((sim.mesh().triangle_count() - before) as f64);
            cut_ms.push(report.time_ms.total);
            cond.push(condition(&mut sim)?);
            cg.push(cg_solve(&sim)?.1);
        }
        let label = target.map_or("none (no optimisation)".to_string(), |t| format!("{t}"));
        writeln!(
            md,
            "| {label} | {} | {} | {:.0} | {:.2} | {:.3e} | {:.1} |",
            pm(&aspect, 2),
            pm(&area, 3),
            mean_sd(&added).0,
            mean_sd(&cut_ms).0,
            mean_sd(&cond).0,
            mean_sd(&cg).0
        )?;
        if let Some(t) = target {
            added_points.push((t, mean_sd(&added).0));
            time_points.push((t, mean_sd(&cut_ms).0));
        }
    }
    let picture = out.join("images").join("thesis-punches.png");
    let (x_top, y_top) = plot::lines(
        &picture,
        &[plot::Series {
            rgb: [31, 119, 180],
            points: added_points,
        }],
    )?;
    writeln!(
        md,
        "\n![triangles added against the aspect-ratio target](images/thesis-punches.png)\n\n\
         Triangles added by a punch (y, 0 to {y_top}) against the aspect-ratio target (x, 0 \
         to {x_top}). The thesis (its Figs. 5.2-5.5, 2,500 vertices): with the target at 3 \
         and the area floor at 3%, about 100 intersected and 522 new elements a punch, mean \
         aspect ratio about 3, the lowest frame rate 20.66-30.35 FPS; it picks 3 and 3% as \
         the criteria, which are our defaults.\n"
    )?;
    let _ = time_points;
    Ok(())
}

fn small_sheet_frames(md: &mut String, sizes: &Sizes) -> Fallible<()> {
    writeln!(
        md,
        "## Table 5.3: the 225-vertex scenes\n\n\
         The thesis's 15 x 15 sheet hanging by its top edge, ten steps into its fall: a step \
         before the cut, the frame of the cut (the cut and a step), a step after it; \
         medians and the worst of {} rounds, each from the same state, direct solver.\n",
        sizes.rounds
    )?;
    writeln!(
        md,
        "| scene | vertices before → after | before ms (worst) | during ms (worst) | after ms (worst) | the thesis: vertices, lowest FPS before / during / after |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    let thesis = [
        "225 → 302; 80.09 / 60.89 / 77.98",
        "225 → 358; 80.10 / 50.64 / 57.63",
        "225 → 338; 80.10 / 46.74 / 47.56",
    ];
    for (k, (name, earlier, cut)) in small_sheet_scenes().into_iter().enumerate() {
        let mut state = hanging(15)?;
        for path in &earlier {
            state.cut(path)?;
            state.step(DT)?;
        }
        let (mut before, mut during, mut after) = (vec![], vec![], vec![]);
        let mut counts = (0, 0);
        for _ in 0..sizes.rounds {
            let mut sim = copy(&state)?;
            sim.step(DT)?;
            let start = Instant::now();
            sim.step(DT)?;
            before.push(ms(start));
            counts.0 = sim.mesh().vertex_count();
            let start = Instant::now();
            sim.cut(&cut)?;
            sim.step(DT)?;
            during.push(ms(start));
            let start = Instant::now();
            sim.step(DT)?;
            after.push(ms(start));
            counts.1 = sim.mesh().vertex_count();
        }
        let show = |v: &Vec<f64>| {
            format!(
                "{:.2} ({:.2})",
                median(v.clone()),
                v.iter().copied().fold(0.0, f64::max)
            )
        };
        writeln!(
            md,
            "| {name} | {} → {} | {} | {} | {} | {} |",
            counts.0,
            counts.1,
            show(&before),
            show(&during),
            show(&after),
            thesis[k]
        )?;
    }
    writeln!(
        md,
        "\nThe thesis's vertex counts before its intersecting cuts already include its first \
         cut's; ours count the sheet as the timed cut finds it.\n"
    )?;
    Ok(())
}

/// Table 5.4: the p-norm normalisation against none, at sizes the dense matrix functions
/// can run, and the thesis's size without it.
fn normalisation(md: &mut String, sizes: &Sizes) -> Fallible<()> {
    writeln!(
        md,
        "## Table 5.4: the p-norm normalisation\n\n\
         The thesis cuts a 6,400-vertex sheet once at random and compares the condition \
         number and the CG time with and without its square-root normalisation. The crate's \
         normalisations are dense matrix functions (an eigendecomposition, O(n³) time, n² \
         memory): measured here on small sheets after one curvy cut, with the cost of the \
         normalisation itself; at the thesis's size the unnormalised system, and the dense \
         cost extrapolated as n³ from the largest size measured. The crate offers no sparse \
         or approximate form of the p-th power.\n"
    )?;
    writeln!(
        md,
        "| sheet | unknowns | condition, none | CG ms, none | condition, p = 1/2 | normalisation ms | CG ms, p = 1/2 | relative error of Δv, p = 1/2 |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    let curvy = CutPath::cubic(
        Point2::new(-0.02, 0.5),
        Point2::new(0.3, 0.95),
        Point2::new(0.7, 0.05),
        Point2::new(1.02, 0.5),
    )?;
    let square_root = NormalisationSettings {
        kind: NormalisationKind::ExactPower,
        p: 0.5,
        ..NormalisationSettings::default()
    };
    let mut largest: Option<(usize, f64)> = None;
    for &side in &sizes.normalised {
        let mut sim = hanging(side)?;
        sim.cut(&curvy)?;
        let (a, b, exact) = step_system(&mut sim)?;
        let plain_condition = estimate_condition(&a, 400)?.condition_number;
        let (plain_cg, _) = cg_timed(&a, &b, &exact)?;
        let start = Instant::now();
        let dense = incise::solve::normalise(&a, &square_root)?;
        let normalise_ms = ms(start);
        let normalised = SymmetricCsc::from_dense(&dense);
        let normalised_condition = estimate_condition(&normalised, 400)?.condition_number;
        let (normalised_cg, error) = cg_timed(&normalised, &b, &exact)?;
        writeln!(
            md,
            "| {side} x {side} | {} | {plain_condition:.3e} | {plain_cg:.2} | {normalised_condition:.3e} | {normalise_ms:.0} | {normalised_cg:.2} | {error:.2e} |",
            a.n(),
        )?;
        largest = Some((a.n(), normalise_ms));
    }
    let side = sizes.thesis_normalised;
    let mut sim = hanging(side)?;
    sim.cut(&curvy)?;
    let (a, b, exact) = step_system(&mut sim)?;
    let unknowns = a.n();
    let plain_condition = estimate_condition(&a, 400)?.condition_number;
    let (plain_cg, _) = cg_timed(&a, &b, &exact)?;
    let extrapolated = largest.map_or(f64::NAN, |(n, t)| t * (unknowns as f64 / n as f64).powi(3));
    writeln!(
        md,
        "| {side} x {side} (the thesis's size) | {unknowns} | {plain_condition:.3e} | {plain_cg:.2} | — | about {:.0} s (extrapolated), {:.1} GB a dense matrix | — | — |",
        extrapolated / 1e3,
        (unknowns * unknowns * 8) as f64 / 1e9
    )?;
    writeln!(
        md,
        "\nBoth CG columns solve the same right-hand side, the step's `h (f - h K v)`, to a \
         relative residual of {CG_TOLERANCE:.0e}; *CG ms, p = 1/2* does not count the \
         normalisation, and each of its iterations multiplies by a dense matrix (n² \
         entries against the sparse system's few dozen a row). The thesis (Table 5.4): without normalisation, condition (1.87 × 10⁴, \
         0.91 × 10⁵) and CG 66.26-71.64 ms; the log-norm infinite; the p-norm with p = 1/2, \
         condition (8.23 × 10¹, 1.12 × 10²) and CG 41.67-50.86 ms. It does not count the \
         normalisation's own cost, nor say that the normalised system has another solution: \
         the last column measures how far its Δv is from the direct solve of the system \
         itself (docs/speed-vs-error.md has every normalisation).\n"
    )?;
    Ok(())
}

/// The system a step of `sim` solves now, its right-hand side and its direct solution
/// (the velocity change of a direct step from the same state, on a copy).
fn step_system(sim: &mut incise::Simulation) -> Fallible<(SymmetricCsc, Vec<f64>, Vec<f64>)> {
    let a = sim.linear_system(DT)?.clone();
    let mut stepped = copy(sim)?;
    let before = stepped.velocities().to_vec();
    stepped.step(DT)?;
    let free: Vec<usize> = (0..before.len())
        .filter(|&v| !sim.is_pinned(incise::VertexId(v as u32)))
        .collect();
    let mut exact = vec![0.0; a.n()];
    for (k, &v) in free.iter().enumerate() {
        let change = stepped.velocities()[v] - before[v];
        exact[3 * k..3 * k + 3].copy_from_slice(change.as_slice());
    }
    let mut b = vec![0.0; a.n()];
    a.multiply(&exact, &mut b);
    Ok((a, b, exact))
}

/// Plain CG on `a x = b` to [`CG_TOLERANCE`] from zero: its time, ms, and the relative
/// difference of its solution to `exact`.
fn cg_timed(a: &SymmetricCsc, b: &[f64], exact: &[f64]) -> Fallible<(f64, f64)> {
    use incise::solve::{ConjugateGradient, LinearSolver, Preconditioner};
    let mut cg = ConjugateGradient::new(CG_TOLERANCE, 20_000, Preconditioner::Identity);
    let mut x = vec![0.0; a.n()];
    let start = Instant::now();
    cg.solve(a, b, &mut x)?;
    let time = ms(start);
    let norm = exact.iter().map(|v| v * v).sum::<f64>().sqrt();
    let diff = x
        .iter()
        .zip(exact)
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt();
    Ok((time, diff / norm))
}

/// The kirigami's twenty slits, cut one a frame (Figs. 5.16-5.19).
fn kirigami(md: &mut String, sizes: &Sizes, out: &std::path::Path) -> Fallible<()> {
    let n = sizes.sheet;
    let mut sim = hanging(n)?;
    sim.step(DT)?;
    let slits = sheets::kirigami_slits()?;
    writeln!(
        md,
        "## Figs. 5.16-5.19: the kirigami, cut by cut\n\n\
         The kirigami example's twenty staggered slits on the hanging {n} x {n} sheet, one a \
         frame: the triangles each slit crossed, the unknowns of the system after it, the \
         frame of the cut (the cut and a step, direct solver), the step after it, and a \
         plain-CG solve (to {CG_TOLERANCE:.0e}) of that system.\n"
    )?;
    writeln!(
        md,
        "| cut | crossed | unknowns | during ms | after ms | CG ms |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    let (mut during_points, mut after_points) = (Vec::new(), Vec::new());
    for (k, slit) in slits.iter().enumerate() {
        let start = Instant::now();
        let report = sim.cut(slit)?;
        sim.step(DT)?;
        let during = ms(start);
        let start = Instant::now();
        sim.step(DT)?;
        let after = ms(start);
        let unknowns = sim.system_matrix().n();
        let (_, cg) = cg_solve(&sim)?;
        writeln!(
            md,
            "| {} | {} | {unknowns} | {during:.2} | {after:.2} | {cg:.1} |",
            k + 1,
            report.crossed_triangles
        )?;
        during_points.push(((k + 1) as f64, during));
        after_points.push(((k + 1) as f64, after));
    }
    let picture = out.join("images").join("thesis-kirigami.png");
    let (x_top, y_top) = plot::lines(
        &picture,
        &[
            plot::Series {
                rgb: [214, 39, 40],
                points: during_points,
            },
            plot::Series {
                rgb: [31, 119, 180],
                points: after_points,
            },
        ],
    )?;
    writeln!(
        md,
        "\n![frame times cut by cut](images/thesis-kirigami.png)\n\n\
         Milliseconds (y, 0 to {y_top}) against the cut's number (x, 0 to {x_top}): red the \
         frame of each cut, blue the step after it. The thesis (Figs. 5.17-5.19, 2,500 \
         vertices, 20 cuts, CG): its lowest frame rates during and after each cut for its \
         baseline and its normalisations, falling from about 30 to under 10 FPS as the \
         matrix grows; normalising every step's matrix densely is out of reach at this \
         size here (Table 5.4's extrapolation), so the series runs the plain system.\n"
    )?;
    Ok(())
}
