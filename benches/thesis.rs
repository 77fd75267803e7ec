//! The thesis's comparison scenes (its Table 5.3: a single cut, intersecting cuts and a
//! punch on a sheet of 225 vertices, 15 x 15) timed as frames: a step before the cut, the
//! frame of the cut (the cut and a step), a step after it. The thesis reports its lowest
//! frames per second for the same three moments; docs/performance.md sets them beside
//! these.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use incise::{CutPath, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::Point2;

const DT: f64 = 1.0 / 60.0;

/// The 15 x 15 sheet hanging by its top edge, ten steps into its fall, prepared for cuts.
fn hanging() -> Simulation {
    let n = 15;
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..10 {
        sim.step(DT).unwrap();
    }
    sim.prepare_for_cutting(1_000, 2_000).unwrap();
    sim
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// Each scene: its name, the cuts made before the timed one, and the timed one.
fn scenes() -> Vec<(&'static str, Vec<CutPath>, CutPath)> {
    let across = CutPath::cubic(p(-0.1, 0.45), p(0.3, 0.7), p(0.6, 0.3), p(1.1, 0.55)).unwrap();
    let down = CutPath::cubic(p(0.45, -0.1), p(0.3, 0.3), p(0.7, 0.6), p(0.55, 1.1)).unwrap();
    vec![
        ("single cut", vec![], across.clone()),
        ("intersecting cuts", vec![across], down),
        (
            "punch",
            vec![],
            CutPath::circle(p(0.5, 0.45), 0.25).unwrap(),
        ),
    ]
}

fn frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("thesis scenes, 15x15 sheet");
    for (name, earlier, cut) in scenes() {
        let mut before = hanging();
        for path in &earlier {
            before.cut(path).unwrap();
            before.step(DT).unwrap();
        }
        let mut stepping = copy(&before);
        group.bench_function(format!("{name}: a step before"), |b| {
            b.iter(|| stepping.step(DT).unwrap())
        });
        group.bench_function(format!("{name}: the cut and a step"), |b| {
            b.iter_batched(
                || copy(&before),
                |mut sim| {
                    sim.cut(&cut).unwrap();
                    sim.step(DT).unwrap();
                    sim
                },
                BatchSize::LargeInput,
            )
        });
        let mut after = copy(&before);
        after.cut(&cut).unwrap();
        after.step(DT).unwrap();
        group.bench_function(format!("{name}: a step after"), |b| {
            b.iter(|| after.step(DT).unwrap())
        });
    }
    group.finish();
}

/// A copy of a simulation through its snapshot (the type is not `Clone`: it owns a
/// solver), prepared for cuts again since a snapshot carries no spare capacity.
fn copy(sim: &Simulation) -> Simulation {
    let mut copy = Simulation::from_snapshot(sim.snapshot()).unwrap();
    copy.prepare_for_cutting(1_000, 2_000).unwrap();
    copy
}

criterion_group!(benches, frames);
criterion_main!(benches);
