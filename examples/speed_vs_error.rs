//! The speed-against-error report (METHOD.md §6): the thesis's experiments under
//! every solver and normalisation, written to `docs/speed-vs-error.md` with a plot of
//! time against error in `docs/images/speed-vs-error.png`.
//!
//! `cargo run --release --example speed_vs_error` (a few minutes here);
//! `-- --quick --out DIR` is the smoke mode CI runs (small sheets, few steps, written to
//! DIR instead of docs/).

#[path = "support/lagged_factor.rs"]
mod lagged_factor;
#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;
// Its line plots serve the thesis tables.
#[allow(dead_code)]
#[path = "support/plot.rs"]
mod plot;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use incise::solve::{
    NormalisationKind, NormalisationSettings, SymmetricCsc, estimate_condition, normalise,
};
use incise::{
    CutPath, Material, Mesh, SimConfig, Simulation, SolverKind, SolverSettings, VertexId,
};
use nalgebra::Point2;

type Fallible<T> = Result<T, Box<dyn std::error::Error>>;

fn pinned_sheet(n: usize) -> Fallible<Simulation> {
    let mesh = Mesh::grid(n, n, 1.0, 1.0)?;
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default())?;
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true)?;
    for _ in 0..5 {
        sim.step(1.0 / 60.0)?;
    }
    Ok(sim)
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// The cut patterns: the thesis's straight-ish, curvy and flower-like cuts, and the
/// 20-slit kirigami.
fn patterns() -> Fallible<Vec<(&'static str, Vec<CutPath>)>> {
    let flower: Vec<Point2<f64>> = (0..72)
        .map(|k| {
            let a = k as f64 / 72.0 * std::f64::consts::TAU;
            let r = 0.2 + 0.06 * (6.0 * a).cos();
            p(0.5 + r * a.cos(), 0.45 + r * a.sin())
        })
        .chain(std::iter::once(p(0.76, 0.45)))
        .collect();
    let mut kirigami = Vec::new();
    for row in 0..4 {
        for col in 0..5 {
            let y = 0.2 + 0.15 * row as f64;
            let x = 0.08 + 0.18 * col as f64 + if row % 2 == 1 { 0.09 } else { 0.0 };
            kirigami.push(CutPath::polyline(&[p(x, y), p(x + 0.12, y + 0.004)])?);
        }
    }
    Ok(vec![
        (
            "straight",
            vec![CutPath::polyline(&[p(-0.05, 0.52), p(1.05, 0.47)])?],
        ),
        (
            "curvy",
            vec![CutPath::cubic(
                p(-0.02, 0.5),
                p(0.3, 0.95),
                p(0.7, 0.05),
                p(1.02, 0.5),
            )?],
        ),
        ("flower", vec![CutPath::polyline(&flower)?]),
        ("kirigami (20 cuts)", kirigami),
    ])
}

const SOLVERS: [(&str, SolverKind); 5] = [
    ("direct", SolverKind::Direct),
    ("cg", SolverKind::Cg),
    ("pcg (Jacobi)", SolverKind::Pcg),
    ("gauss_seidel", SolverKind::GaussSeidel),
    ("gauss_seidel_pcg", SolverKind::GaussSeidelPcg),
];

struct Row {
    label: String,
    step_ms: f64,
    iterations: usize,
    error: f64,
    converged: bool,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Steps from `base` under `solver`: median step time and iterations, largest relative
/// error against the direct solve of the same system.
fn run(base: &Simulation, solver: SolverSettings, steps: usize, label: String) -> Fallible<Row> {
    let mut snapshot = base.snapshot();
    snapshot.config.solver = solver;
    let mut sim = Simulation::from_snapshot(snapshot)?;
    let (mut times, mut iterations) = (Vec::new(), Vec::new());
    let (mut error, mut converged) = (0.0f64, true);
    for _ in 0..steps {
        let r = sim.step(1.0 / 60.0)?;
        times.push(r.time_ms);
        iterations.push(r.solve.iterations as f64);
        converged &= r.solve.converged;
        error = error.max(sim.last_solve_relative_error()?.unwrap_or(f64::NAN));
    }
    Ok(Row {
        label,
        step_ms: median(&mut times),
        iterations: median(&mut iterations) as usize,
        error,
        converged,
    })
}

fn condition(sim: &mut Simulation) -> Fallible<f64> {
    let a = sim.linear_system(1.0 / 60.0)?;
    Ok(estimate_condition(a, 400)?.condition_number)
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
    let (n, steps, small, small_steps) = if quick { (12, 2, 6, 1) } else { (50, 8, 14, 2) };
    let started = Instant::now();
    let mut md = String::new();
    writeln!(md, "# Speed against error\n")?;
    writeln!(
        md,
        "Written by `cargo run --release --example speed_vs_error`{} on {} ({} logical cores), \
         in {{TOTAL}} s. Every figure below is what that run measured; the machine is shared, so \
         times are medians and only ratios within one table mean much.\n",
        if quick {
            " -- --quick (smoke mode: small sheets, not the report)"
        } else {
            ""
        },
        sheets::machine(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
    )?;
    writeln!(
        md,
        "The sheet: {n} x {n} vertices, pinned along its top edge, default material, five \
         steps of 1/60 s before the cut; then {steps} steps per solver from the same state \
         (a snapshot). *Error* is the largest over those steps of `|Δv - Δv*| / |Δv*|`, Δv* \
         the direct solution of the same unnormalised system. Iterative solvers stop at a \
         relative residual of 1e-8 or 2,000 iterations.\n"
    )?;
    let mut series: Vec<plot::Series> = Vec::new();
    let colours = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
    ];
    for (k, _) in SOLVERS.iter().enumerate() {
        series.push(plot::Series {
            rgb: colours[k],
            points: Vec::new(),
        });
    }
    for (name, paths) in patterns()? {
        eprintln!("[{:.0} s] {name}", started.elapsed().as_secs_f64());
        let mut base = pinned_sheet(n)?;
        let before = condition(&mut base)?;
        let report = base.cut_all(&paths)?;
        let q = base.mesh().quality();
        let after = condition(&mut base)?;
        writeln!(
            md,
            "## {name}\n\n{} crossed triangles, {} pieces, aspect ratio mean {:.2} / max {:.2}; \
             condition number {:.3e} before the cut, {:.3e} after.\n",
            report.crossed_triangles,
            report.pieces,
            q.aspect_ratio.mean,
            q.aspect_ratio.max,
            before,
            after
        )?;
        writeln!(
            md,
            "| solver | step (ms, median) | iterations (median) | relative error | converged |"
        )?;
        writeln!(md, "|---|---|---|---|---|")?;
        for (k, (label, kind)) in SOLVERS.iter().enumerate() {
            let settings = SolverSettings {
                kind: *kind,
                ..SolverSettings::default()
            };
            let row = run(&base, settings, steps, label.to_string())?;
            writeln!(
                md,
                "| {} | {:.2} | {} | {:.2e} | {} |",
                row.label, row.step_ms, row.iterations, row.error, row.converged
            )?;
            series[k].points.push((row.step_ms, row.error.max(1e-17)));
        }
        writeln!(md)?;
    }
    writeln!(
        md,
        "The thesis (Table 5.2, 2,500 vertices): aspect ratio 4.3-14.9 without its \
         optimisation, condition numbers 1.4e5-1.4e6, CG 68-194 ms per solve.\n"
    )?;

    let sweep_steps = if quick { 1 } else { 4 };
    eprintln!("[{:.0} s] tolerance sweep", started.elapsed().as_secs_f64());
    let sweep = tolerance_sweep(&mut md, n, sweep_steps)?;
    eprintln!(
        "[{:.0} s] an earlier step's factor",
        started.elapsed().as_secs_f64()
    );
    earlier_factor(&mut md, n, if quick { 4 } else { 12 })?;

    // Normalisation: dense, so on a smaller sheet.
    let mut base = pinned_sheet(small)?;
    let curvy = &patterns()?[1].1;
    base.cut_all(curvy)?;
    let unknowns = base.linear_system(1.0 / 60.0)?.n();
    writeln!(
        md,
        "## Matrix normalisation\n\nDense matrix functions cost O(n³): these runs use a \
         {small} x {small} sheet ({unknowns} unknowns) after the curvy cut, {small_steps} \
         step(s) each; the crate refuses above 3,000 unknowns unless forced. p = 1/2, \
         ε = 1e-6 unless stated.\n"
    )?;
    writeln!(
        md,
        "| normalisation | solver | step (ms, median) | iterations | converged | relative error | condition number of the matrix solved |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    let a = base.linear_system(1.0 / 60.0)?.clone();
    let plain_condition = estimate_condition(&a, 400)?.condition_number;
    let norm = |kind, p: f64, preserve: bool, covariance: bool| NormalisationSettings {
        kind,
        p,
        preserve_solution: preserve,
        covariance,
        ..NormalisationSettings::default()
    };
    let variants: Vec<(String, NormalisationSettings)> = vec![
        (
            "none".into(),
            norm(NormalisationKind::None, 0.5, false, false),
        ),
        (
            "exact power (eigendecomposition)".into(),
            norm(NormalisationKind::ExactPower, 0.5, false, false),
        ),
        (
            "thesis's LDLᵀ-diagonal rebuild".into(),
            norm(NormalisationKind::LdltDiagonal, 0.5, false, false),
        ),
        (
            "Newton–Schulz square root".into(),
            norm(NormalisationKind::NewtonSchulz, 0.5, false, false),
        ),
        (
            "log of the LDLᵀ pivots".into(),
            norm(NormalisationKind::Log, 0.5, false, false),
        ),
        (
            "exact power of the covariance form".into(),
            norm(NormalisationKind::ExactPower, 0.5, false, true),
        ),
        (
            "exact square root, solved twice (solution-preserving)".into(),
            norm(NormalisationKind::ExactPower, 0.5, true, false),
        ),
        (
            "exact square root, solved twice, ε = 0".into(),
            NormalisationSettings {
                epsilon: 0.0,
                ..norm(NormalisationKind::ExactPower, 0.5, true, false)
            },
        ),
    ];
    let mut normalised_points = Vec::new();
    for (label, settings) in &variants {
        eprintln!("[{:.0} s] {label}", started.elapsed().as_secs_f64());
        let matrix_condition = if settings.kind == NormalisationKind::None {
            Ok(plain_condition)
        } else {
            normalise(&a, settings)
                .map_err(|e| e.to_string())
                .and_then(|m| {
                    estimate_condition(&SymmetricCsc::from_dense(&m), 400)
                        .map_err(|e| e.to_string())
                })
                .map(|c| c.condition_number)
        };
        for (solver_label, kind) in [
            ("pcg (Jacobi)", SolverKind::Pcg),
            ("direct", SolverKind::Direct),
        ] {
            let solver = SolverSettings {
                kind,
                normalisation: *settings,
                ..SolverSettings::default()
            };
            let cond = matrix_condition
                .as_ref()
                .map_or_else(|e| format!("— ({e})"), |c| format!("{c:.3e}"));
            match run(&base, solver, small_steps, label.clone()) {
                Ok(row) => {
                    writeln!(
                        md,
                        "| {label} | {solver_label} | {:.2} | {} | {} | {:.2e} | {cond} |",
                        row.step_ms, row.iterations, row.converged, row.error
                    )?;
                    normalised_points.push((row.step_ms, row.error.max(1e-17)));
                }
                Err(e) => writeln!(
                    md,
                    "| {label} | {solver_label} | — | — | — | fails: {e} | {cond} |"
                )?,
            }
        }
    }
    series.push(plot::Series {
        rgb: [140, 86, 75],
        points: normalised_points,
    });
    writeln!(
        md,
        "\nThe thesis (Table 5.4, 6,400 vertices): condition numbers 1.87e4-0.91e5 \
         unnormalised, 82-112 with p = 1/2; CG 66-72 ms against 42-51 ms. What it leaves \
         unsaid, measured above: the normalised system has another solution (the error \
         column), except when the square root is solved twice — and then only to the \
         regularisation: the thesis's ε = 1e-6 is not small next to this sheet's \
         smallest eigenvalues (masses of about a gram), so ε = 0 is shown too.\n"
    )?;
    writeln!(md, "### The power p (Table 5.4)\n")?;
    writeln!(
        md,
        "| p | condition number of A^p | pcg step (ms) | relative error |"
    )?;
    writeln!(md, "|---|---|---|---|")?;
    for p in [0.25, 0.5, 0.75, 1.0] {
        let settings = norm(NormalisationKind::ExactPower, p, false, false);
        let cond = estimate_condition(&SymmetricCsc::from_dense(&normalise(&a, &settings)?), 400)?
            .condition_number;
        let row = run(
            &base,
            SolverSettings {
                kind: SolverKind::Pcg,
                normalisation: settings,
                ..SolverSettings::default()
            },
            small_steps,
            format!("{p}"),
        )?;
        writeln!(
            md,
            "| {p} | {cond:.3e} | {:.2} | {:.2e} |",
            row.step_ms, row.error
        )?;
    }
    let picture = out.join("images").join("speed-vs-error.png");
    let sweep_picture = out.join("images").join("tolerance-sweep.png");
    let (sweep_xs, sweep_ys) = plot::scatter(&sweep_picture, &sweep)?;
    let (xs, ys) = plot::scatter(&picture, &series)?;
    writeln!(
        md,
        "\n## Time against error\n\n![time per step against relative error](images/speed-vs-error.png)\n\n\
         Log-log: time per step from 1e{} to 1e{} ms (x), relative error from 1e{} to 1e{} (y; \
         exact solves plotted at 1e-17). Blue direct, orange CG, green Jacobi-PCG, red \
         Gauss–Seidel, purple SGS-PCG (one point per cut pattern); brown the normalised \
         solves on the small sheet.",
        xs.0, xs.1, ys.0, ys.1
    )?;
    writeln!(
        md,
        "\n\n![time per step against relative error over the tolerance sweep](images/tolerance-sweep.png)\n\n\
         The tolerance sweep, log-log: time per step from 1e{} to 1e{} ms (x), relative error \
         from 1e{} to 1e{} (y; exact solves at 1e-17). Orange CG, green Jacobi-PCG, red \
         Gauss–Seidel, purple SGS-PCG, one point per tolerance and sheet (before and after \
         the cut); blue the direct solve.",
        sweep_xs.0, sweep_xs.1, sweep_ys.0, sweep_ys.1
    )?;
    let md = md.replace(
        "{TOTAL}",
        &format!("{:.0}", started.elapsed().as_secs_f64()),
    );
    std::fs::write(out.join("speed-vs-error.md"), md)?;
    println!(
        "wrote {} and {} in {:.0} s",
        out.join("speed-vs-error.md").display(),
        picture.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

const SWEEP_TOLERANCES: [f64; 5] = [1e-2, 1e-4, 1e-6, 1e-8, 1e-10];

/// Every solver at every tolerance of the sweep on the sheet before and after the curvy
/// cut: the table into `md`, the points for the plot returned (one series per solver).
fn tolerance_sweep(md: &mut String, n: usize, steps: usize) -> Fallible<Vec<plot::Series>> {
    writeln!(
        md,
        "## Tolerance sweep\n\nEach iterative solver stopped at relative residuals from \
         1e-2 to 1e-10 (2,000 iterations at most), {steps} step(s) from the same state, on the \
         {n} x {n} sheet before the cut and after the curvy one. *Error* as above: the \
         largest over the steps against the direct solve.\n"
    )?;
    let mut before = pinned_sheet(n)?;
    let mut after = pinned_sheet(n)?;
    after.cut_all(&patterns()?[1].1)?;
    let colours = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
    ];
    let mut series: Vec<plot::Series> = colours
        .iter()
        .map(|&rgb| plot::Series {
            rgb,
            points: Vec::new(),
        })
        .collect();
    writeln!(
        md,
        "| solver | tolerance | before: step ms | iterations | error | after: step ms | iterations | error |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    for (k, (label, kind)) in SOLVERS.iter().enumerate() {
        let tolerances: &[f64] = if *kind == SolverKind::Direct {
            &[1e-8]
        } else {
            &SWEEP_TOLERANCES
        };
        for &tolerance in tolerances {
            let settings = SolverSettings {
                kind: *kind,
                tolerance,
                ..SolverSettings::default()
            };
            let mut cells = Vec::new();
            for sim in [&mut before, &mut after] {
                let row = run(sim, settings, steps, label.to_string())?;
                series[k].points.push((row.step_ms, row.error.max(1e-17)));
                cells.push(format!(
                    "{:.2} | {} | {:.2e}{}",
                    row.step_ms,
                    row.iterations,
                    row.error,
                    if row.converged {
                        ""
                    } else {
                        " (not converged)"
                    }
                ));
            }
            let tolerance = if *kind == SolverKind::Direct {
                "exact".to_string()
            } else {
                format!("{tolerance:.0e}")
            };
            writeln!(
                md,
                "| {label} | {tolerance} | {} | {} |",
                cells[0], cells[1]
            )?;
        }
    }
    writeln!(md)?;
    Ok(series)
}

/// The lagged-factor study (support/lagged_factor.rs) on the sheet before the cut.
fn earlier_factor(md: &mut String, n: usize, steps: usize) -> Fallible<()> {
    const TARGET: f64 = 1e-6;
    const CAP: usize = 12;
    let mut sim = pinned_sheet(n)?;
    let study = lagged_factor::study(&mut sim, steps, &[1, 2, 3, 5, 8], TARGET, CAP)?;
    writeln!(
        md,
        "## An earlier step's factor as the preconditioner\n\n\
         The frame-budget issue's suggested method: CG preconditioned by the Cholesky factor \
         of the matrix `lag` steps before, as it is or warped by per-vertex rotations since \
         then, warm-started from the previous step's velocity change, stopped as soon as its \
         true error to the direct solve is at most {TARGET:.0e} (an oracle: no stopping rule \
         can stop sooner). {steps} consecutive steps of the {n} x {n} sheet before the cut; \
         medians; \"> {CAP}\" when {CAP} iterations did not reach it.\n"
    )?;
    writeln!(
        md,
        "| lag (steps) | iterations, factor as it is | iterations, warped | warped solve ms |"
    )?;
    writeln!(md, "|---|---|---|---|")?;
    let shown = |count: Option<usize>| count.map_or(format!("> {CAP}"), |c| c.to_string());
    for row in &study.rows {
        writeln!(
            md,
            "| {} | {} | {} | {:.2} |",
            row.lag,
            shown(row.plain),
            shown(row.warped),
            row.warped_ms
        )?;
    }
    let best = study
        .rows
        .iter()
        .map(|r| r.warped_ms)
        .fold(f64::INFINITY, f64::min);
    writeln!(
        md,
        "\nThe parts, measured in the same run: a step with the direct solver {:.2} ms, of \
         which the element pass and fill {:.2} ms; a numeric factorisation {:.2} ms; one \
         solve with a kept factor (both triangular solves) {:.2} ms; one product with the \
         matrix {:.3} ms. Even with the factor refreshed for free on another core, a step \
         would cost the element pass plus the best warped solve, {:.2} ms: {:.2} of the \
         direct step, which {} the aim of 1/4. A membrane's stiffness is large in its \
         plane and nearly nil across it, so a rotation the factor has not seen turns stiff \
         directions into soft ones, and the mismatch grows with the ratio of the two.\n",
        study.direct_step_ms,
        study.element_pass_ms,
        study.factorise_ms,
        study.triangular_ms,
        study.multiply_ms,
        study.element_pass_ms + best,
        (study.element_pass_ms + best) / study.direct_step_ms,
        if (study.element_pass_ms + best) / study.direct_step_ms <= 0.25 {
            "meets"
        } else {
            "misses"
        }
    )?;
    Ok(())
}
