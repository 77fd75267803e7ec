//! A progressive cut against the same cut made at once, side by side: the bench's cubic
//! across the hanging 50 x 50 sheet drawn over 60 frames, every iteration from the same
//! snapshot. The cut at once; the 60 extensions back to back; the 60 extensions with a
//! step after each, only the extensions timed (the steps empty the caches the extensions
//! would find warm); and the step right after the first extension against a plain step.
//! `examples/progressive_cut.rs` reports the same aims with the dearest frame.

#[allow(dead_code)]
#[path = "../examples/support/sheets.rs"]
mod sheets;

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use incise::curve::PathParam;
use incise::{CutPath, CutSpace, Simulation, Snapshot};
use nalgebra::Point2;

const DT: f64 = 1.0 / 60.0;
/// Frames the blade takes to cross the sheet.
const FRAMES: usize = 60;

/// The sheet one step after loading `state` (the solver has analysed its pattern, as in
/// a running simulation).
fn running(state: &Snapshot) -> Simulation {
    let mut sim = Simulation::from_snapshot(state.clone()).unwrap();
    sim.step(DT).unwrap();
    sim
}

/// Frame `frame` of the progressive cut: the blade `frame / FRAMES` along the path, the
/// last frame ending the cut.
fn extend(sim: &mut Simulation, handle: incise::CutHandle, frame: usize) {
    if frame == FRAMES {
        sim.end_cut(handle).unwrap();
    } else {
        let t = frame as f64 / FRAMES as f64;
        sim.extend_cut(handle, PathParam { segment: 0, t }).unwrap();
    }
}

/// `iters` runs of `work` on a fresh copy of `state` each, summing the time each says it
/// spent (only its own part).
fn timed(state: &Snapshot, iters: u64, work: impl Fn(&mut Simulation) -> Duration) -> Duration {
    (0..iters).map(|_| work(&mut running(state))).sum()
}

fn progressive(c: &mut Criterion) {
    // Prepared for cutting; its copies load prepared.
    let state = sheets::hanging(50, 10, 4_000).unwrap().snapshot();
    let path = CutPath::cubic(
        Point2::new(-0.02, 0.47),
        Point2::new(0.35, 0.72),
        Point2::new(0.65, 0.26),
        Point2::new(1.02, 0.53),
    )
    .unwrap();
    let mut group = c.benchmark_group("progressive cut, 50x50 sheet");
    group.sample_size(10);
    group.bench_function("the cut at once", |b| {
        b.iter_custom(|iters| {
            timed(&state, iters, |sim| {
                let start = Instant::now();
                sim.cut(&path).unwrap();
                start.elapsed()
            })
        })
    });
    group.bench_function("60 extensions back to back", |b| {
        b.iter_custom(|iters| {
            timed(&state, iters, |sim| {
                let start = Instant::now();
                let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
                for frame in 1..=FRAMES {
                    extend(sim, handle, frame);
                }
                start.elapsed()
            })
        })
    });
    group.bench_function("60 extensions, a step after each (extensions timed)", |b| {
        b.iter_custom(|iters| {
            timed(&state, iters, |sim| {
                let start = Instant::now();
                let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
                let mut spent = start.elapsed();
                for frame in 1..=FRAMES {
                    let start = Instant::now();
                    extend(sim, handle, frame);
                    spent += start.elapsed();
                    sim.step(DT).unwrap();
                }
                spent
            })
        })
    });
    group.bench_function("a plain step", |b| {
        b.iter_custom(|iters| {
            timed(&state, iters, |sim| {
                let start = Instant::now();
                sim.step(DT).unwrap();
                start.elapsed()
            })
        })
    });
    group.bench_function("the step after the first extension", |b| {
        b.iter_custom(|iters| {
            timed(&state, iters, |sim| {
                let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
                extend(sim, handle, 1);
                let start = Instant::now();
                sim.step(DT).unwrap();
                start.elapsed()
            })
        })
    });
    group.finish();
}

criterion_group!(benches, progressive);
criterion_main!(benches);
