//! Mesh foundation costs: building the sheet, the conformity check, quality statistics.

use criterion::{Criterion, criterion_group, criterion_main};
use incise::Mesh;
use std::hint::black_box;

fn foundation(c: &mut Criterion) {
    let mut group = c.benchmark_group("mesh");
    for n in [50usize, 300] {
        group.bench_function(format!("grid {n}x{n}"), |b| {
            b.iter(|| Mesh::grid(black_box(n), n, 1.0, 1.0).unwrap())
        });
        let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        group.bench_function(format!("check_conformity {n}x{n}"), |b| {
            b.iter(|| black_box(&mesh).check_conformity().unwrap())
        });
        group.bench_function(format!("quality {n}x{n}"), |b| {
            b.iter(|| black_box(&mesh).quality())
        });
    }
    group.finish();
}

criterion_group!(benches, foundation);
criterion_main!(benches);
