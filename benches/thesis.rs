//! The thesis's comparison scenes (its Table 5.3: a single cut, intersecting cuts and a
//! punch on a sheet of 225 vertices, 15 x 15) timed as frames: a step before the cut, the
//! frame of the cut (the cut and a step), a step after it. The thesis reports its lowest
//! frames per second for the same three moments; docs/performance.md sets them beside
//! these.

// The patterns are shared with examples/thesis_tables.rs, which uses the rest.
#[allow(dead_code)]
#[path = "../examples/support/thesis_patterns.rs"]
mod thesis_patterns;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use incise::{Material, Mesh, SimConfig, Simulation, VertexId};
use thesis_patterns::small_sheet_scenes;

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

fn frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("thesis scenes, 15x15 sheet");
    for (name, earlier, cut) in small_sheet_scenes() {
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
/// solver), which loads prepared for cuts with the room the original had left.
fn copy(sim: &Simulation) -> Simulation {
    Simulation::from_snapshot(sim.snapshot()).unwrap()
}

criterion_group!(benches, frames);
criterion_main!(benches);
