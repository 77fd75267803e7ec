//! Crossing tests per second: one cubic cut path against 10^5 mesh-edge-sized segments.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use incise::curve::CutPath;
use nalgebra::Point2;
use std::hint::black_box;

/// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG), so every run tests the
/// same segments.
fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

fn crossings(c: &mut Criterion) {
    let path = CutPath::cubic(
        Point2::new(0.1, 0.5),
        Point2::new(0.4, 0.8),
        Point2::new(0.6, 0.2),
        Point2::new(0.9, 0.5),
    )
    .unwrap();
    let mut state = 7u64;
    // Segments about as long as the 50 x 50 sheet's edges, spread over the unit square.
    let segments: Vec<(Point2<f64>, Point2<f64>)> = (0..100_000)
        .map(|_| {
            let a = Point2::new(lcg(&mut state), lcg(&mut state));
            let angle = lcg(&mut state) * std::f64::consts::TAU;
            (
                a,
                a + nalgebra::Vector2::new(angle.cos(), angle.sin()) * 0.02,
            )
        })
        .collect();
    let mut group = c.benchmark_group("curve");
    group.throughput(Throughput::Elements(segments.len() as u64));
    group.bench_function("cubic vs 1e5 segments", |b| {
        b.iter(|| {
            let mut hits = 0usize;
            for (a, q) in &segments {
                hits += black_box(&path).crossings(a, q).len();
            }
            hits
        })
    });
    group.finish();
}

criterion_group!(benches, crossings);
criterion_main!(benches);
