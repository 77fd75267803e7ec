//! Simulation cost: one implicit step of a pinned sheet (50 x 50 and 100 x 100) under each
//! solver; the incremental matrix update after the ~150-triangle cut against a fresh
//! assembly of the same mesh; steps after the cut against steps before.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use incise::fem::Assembly;
use incise::solve::{DirectCholesky, LinearSolver};
use incise::{
    CutPath, Material, Mesh, SimConfig, Simulation, SolverKind, SolverSettings, VertexId,
};
use nalgebra::Point2;

fn sheet(n: usize, kind: SolverKind) -> Simulation {
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let config = SimConfig {
        solver: SolverSettings {
            kind,
            ..SolverSettings::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    // Let it fall into a deformed, moving state first: steps at rest are not typical.
    for _ in 0..10 {
        sim.step(1.0 / 60.0).unwrap();
    }
    sim
}

fn the_cut() -> CutPath {
    let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * 1.02, 0.5 + (y - 0.5) * 1.02);
    CutPath::cubic(p(0.0, 0.47), p(0.35, 0.62), p(0.65, 0.36), p(1.0, 0.53)).unwrap()
}

fn steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    // Unpreconditioned CG on the 100 x 100 sheet takes seconds a step: ten samples.
    group.sample_size(10);
    for n in [50usize, 100] {
        for (name, kind) in [
            ("direct", SolverKind::Direct),
            ("pcg", SolverKind::Pcg),
            ("cg", SolverKind::Cg),
        ] {
            let mut sim = sheet(n, kind);
            group.bench_function(format!("{n}x{n} sheet, {name}"), |b| {
                b.iter(|| sim.step(1.0 / 60.0).unwrap())
            });
        }
    }
    let mut cut = sheet(50, SolverKind::Direct);
    cut.prepare_for_cutting(2_000, 4_000).unwrap();
    cut.cut(&the_cut()).unwrap();
    // The first step after a cut also rebuilds the reduced system's pattern and redoes
    // the direct solver's symbolic analysis (the pattern changed); timed on its own, from
    // a fresh copy of the cut sheet each time.
    let cut_state = cut.snapshot();
    group.bench_function("50x50 sheet, direct, first step after the cut", |b| {
        b.iter_batched(
            || Simulation::from_snapshot(cut_state.clone()).unwrap(),
            |mut sim| {
                sim.step(1.0 / 60.0).unwrap();
                sim
            },
            BatchSize::LargeInput,
        )
    });
    // The same in a running simulation: cut in place (untimed), then the step, which
    // replaces the solver's analysis of the pattern before the cut; by default it runs
    // that analysis on a second thread beside its element pass, and the second row keeps
    // it on the caller's thread.
    let before = sheet(50, SolverKind::Direct).snapshot();
    let mut sequential = before.clone();
    sequential.config.solver.background_analysis = false;
    for (name, state) in [
        ("", &before),
        (", analysis on the caller's thread", &sequential),
    ] {
        group.bench_function(
            format!("50x50 sheet, direct, first step after an in-place cut{name}"),
            |b| {
                b.iter_batched(
                    || {
                        let mut sim = Simulation::from_snapshot(state.clone()).unwrap();
                        sim.step(1.0 / 60.0).unwrap();
                        sim.prepare_for_cutting(2_000, 4_000).unwrap();
                        sim.cut(&the_cut()).unwrap();
                        sim
                    },
                    |mut sim| {
                        sim.step(1.0 / 60.0).unwrap();
                        sim
                    },
                    BatchSize::LargeInput,
                )
            },
        );
    }
    cut.step(1.0 / 60.0).unwrap();
    group.bench_function("50x50 sheet, direct, after the cut", |b| {
        b.iter(|| cut.step(1.0 / 60.0).unwrap())
    });
    group.finish();
}

fn assembly(c: &mut Criterion) {
    let mut group = c.benchmark_group("assembly after the cut");
    let before = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    let mut after = before.clone();
    let report = after.cut(&the_cut(), &Default::default()).unwrap();
    let material = Material::default();
    let assembled = Assembly::new(&before, &material, before.positions()).unwrap();
    group.bench_function(
        format!(
            "50x50 sheet, incremental update ({} crossed, {} changed triangles)",
            report.crossed_triangles,
            report.delta.changed_triangles.len()
        ),
        |b| {
            b.iter_batched(
                // Room reserved, as `Simulation::prepare_for_cutting` does: a clone has
                // no spare capacity, and growing the element table and the block index
                // inside the timed part cost several times the update itself.
                || {
                    let mut a = assembled.clone();
                    a.reserve(1_000, 2_000).unwrap();
                    a
                },
                |mut a| {
                    a.apply_delta(&after, &report.delta, after.positions())
                        .unwrap();
                    a
                },
                BatchSize::LargeInput,
            )
        },
    );
    group.bench_function("50x50 sheet, fresh assembly of the cut mesh", |b| {
        b.iter(|| Assembly::new(&after, &material, after.positions()).unwrap())
    });
    group.finish();
}

/// The direct solve of one step's system alone (50 x 50 sheet): with the symbolic
/// analysis kept, as in every step, it is faer's numeric factorisation and two triangular
/// solves.
fn direct_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("direct solve");
    let mut sim = sheet(50, SolverKind::Direct);
    let a = sim.linear_system(1.0 / 60.0).unwrap().clone();
    let b: Vec<f64> = (0..a.n()).map(|i| ((i % 7) as f64 - 3.0) * 1e-3).collect();
    let mut solver = DirectCholesky::default();
    let mut x = vec![0.0; a.n()];
    solver.solve(&a, &b, &mut x).unwrap();
    let entries = solver.factor_entries().unwrap_or(0);
    group.bench_function(
        format!(
            "50x50 sheet's system ({} unknowns, {} matrix entries, {entries} factor entries), analysis kept",
            a.n(),
            a.values().len()
        ),
        |bench| bench.iter(|| solver.solve(&a, &b, &mut x).unwrap()),
    );
    group.finish();
}

criterion_group!(benches, steps, assembly, direct_solve);
criterion_main!(benches);
