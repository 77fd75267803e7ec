//! Cut latency: a gently curved cut across the thesis's 50 x 50 sheet, and the same cut
//! six times shorter on a 300 x 300 sheet (about the same number of crossed triangles),
//! with node snapping (the default) and without; a disc punch crossing 146 triangles
//! once snapping has moved vertices onto it (its path intersects 270 of the uncut sheet),
//! with refinement and without it (the phases alone); the punch again with every
//! cache emptied first, on both sheets; and the
//! bisection optimisation after the first cut, both on a fresh clone of the cut sheet and
//! right after the cut, as a cut runs it. Then the thesis's own measure of the issue's
//! size (Table 5.1: the elements of the uncut sheet the path intersects, about 150): its
//! straight-ish, curvy and flower-like patterns and a disc, each intersecting about 150
//! triangles of either sheet, without refinement.

// The patterns are shared with examples/thesis_tables.rs, which uses the rest.
#[allow(dead_code)]
#[path = "../examples/support/thesis_patterns.rs"]
mod thesis_patterns;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use incise::curve::CutPath;
use incise::cut::{CutOptions, Cutter};
use incise::refine::RefineOptions;
use incise::{CutReport, Mesh};
use nalgebra::Point2;
use thesis_patterns::thesis_patterns;

/// A gently curved cubic across the middle of the sheet, `span` long, centred on (0.5, 0.5).
fn path(span: f64) -> CutPath {
    let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * span, 0.5 + (y - 0.5) * span);
    CutPath::cubic(p(0.0, 0.47), p(0.35, 0.62), p(0.65, 0.36), p(1.0, 0.53)).unwrap()
}

fn cuts(c: &mut Criterion) {
    let mut group = c.benchmark_group("cut");
    let variants = [
        ("snapping", CutOptions::default()),
        (
            "no snapping",
            CutOptions {
                snap_fraction: 0.0,
                ..CutOptions::default()
            },
        ),
    ];
    for (n, span) in [(50usize, 1.02), (300, 1.02 / 6.0)] {
        let sheet = prepared(n);
        let path = path(span);
        for (name, options) in &variants {
            bench_cut(&mut group, &sheet, n, name, &path, options);
        }
        // A disc punched from the middle (radius 0.4; six times smaller on 300 x 300): 146
        // triangles crossed after snapping, 270 intersected by its path on the uncut
        // sheet, 1.8 times the size by the thesis's measure (`thesis_cuts`).
        let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.4 * span / 1.02).unwrap();
        bench_cut(
            &mut group,
            &sheet,
            n,
            "punch, snapping",
            &punch,
            &variants[0].1,
        );
        // The phases alone (locate, triangulate, separate): the punch without the
        // bisection optimisation.
        bench_cut(
            &mut group,
            &sheet,
            n,
            "punch, snapping, no refinement",
            &punch,
            &CutOptions {
                refine: None,
                ..CutOptions::default()
            },
        );
    }
    group.finish();
}

/// The punch without refinement with the caches emptied before each cut, on both sheets.
///
/// The warm benchmarks above compare unlike states: the 50 x 50 sheet (under a megabyte)
/// is still in the cache after its clone, the 300 x 300 one (about 17 MB) mostly is not.
/// In an application neither is: between two cuts the frames' simulation and drawing
/// stream through other memory. Here a buffer twice the size of this machine's last-level
/// cache (32 MB) is read after the clone, so both cuts start from memory.
fn cold_cuts(c: &mut Criterion) {
    let mut group = c.benchmark_group("cut, cold cache");
    // Each iteration reads 64 MB untimed: fewer samples keep the run to a minute a cut.
    group.sample_size(30);
    let evict: Vec<u64> = (0..8u64 << 20).collect();
    let options = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    for (n, span, thesis_span) in [(50usize, 1.02, 1.0), (300, 1.02 / 6.0, 49.0 / 299.0)] {
        let sheet = prepared(n);
        let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.4 * span / 1.02).unwrap();
        let mut cuts = vec![("punch, snapping, no refinement".to_string(), punch)];
        // The thesis's closed patterns at its size: the same cut on either sheet.
        for (name, path) in thesis_patterns(thesis_span) {
            if path.is_closed() {
                cuts.push((format!("thesis's {name}, no refinement"), path));
            }
        }
        for (name, path) in &cuts {
            let crossed = cut(roomy_clone(&sheet), path, &options).1.crossed_triangles;
            group.bench_function(
                format!("{n}x{n} sheet, {name}, {crossed} crossed triangles"),
                |b| {
                    b.iter_batched(
                        || {
                            let mesh = roomy_clone(&sheet);
                            // Through `black_box`, so the sum cannot be hoisted out of the
                            // loop.
                            let sum = black_box(&evict)
                                .iter()
                                .fold(0u64, |s, &x| s.wrapping_add(x));
                            black_box(sum);
                            mesh
                        },
                        |mesh| cut(mesh, path, &options),
                        BatchSize::LargeInput,
                    )
                },
            );
        }
    }
    group.finish();
}

/// An n x n sheet and a cutter with its broad phase and pieces prepared, as a
/// simulation keeps them.
fn prepared(n: usize) -> (Mesh, Cutter) {
    let sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let mut cutter = Cutter::new();
    cutter.prepare(&sheet);
    (sheet, cutter)
}

/// A clone of `sheet` and its cutter with room reserved: a clone drops spare capacity,
/// and a table growing (copying the whole sheet) inside the timed part would be timed.
fn roomy_clone((sheet, cutter): &(Mesh, Cutter)) -> (Mesh, Cutter) {
    let (mut mesh, mut cutter) = (sheet.clone(), cutter.clone());
    mesh.reserve(10_000, 20_000).unwrap();
    cutter.reserve(&mesh, 10_000, 20_000).unwrap();
    (mesh, cutter)
}

/// Cut the mesh with its cutter; both handed back with the report, so that dropping
/// them is not timed.
fn cut(
    (mut mesh, mut cutter): (Mesh, Cutter),
    path: &CutPath,
    options: &CutOptions,
) -> ((Mesh, Cutter), CutReport) {
    let report = cutter.cut(&mut mesh, path, options).unwrap();
    ((mesh, cutter), report)
}

/// One cut of `sheet` by `path`, timed from a fresh clone each time (with room reserved
/// for the new rows, so no table grows inside the timed part).
fn bench_cut(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    sheet: &(Mesh, Cutter),
    n: usize,
    name: &str,
    path: &CutPath,
    options: &CutOptions,
) {
    let crossed = cut(roomy_clone(sheet), path, options).1.crossed_triangles;
    group.bench_function(
        format!("{n}x{n} sheet, {name}, {crossed} crossed triangles"),
        |b| {
            b.iter_batched(
                || roomy_clone(sheet),
                |mesh| cut(mesh, path, options),
                BatchSize::LargeInput,
            )
        },
    );
}

/// The bisection optimisation alone, on the triangles the cut (without refinement) changed.
fn refinement(c: &mut Criterion) {
    let mut group = c.benchmark_group("refine after cut");
    for (n, span) in [(50usize, 1.02), (300, 1.02 / 6.0)] {
        for snap in [0.3, 0.0] {
            let mut sheet = prepared(n);
            let options = CutOptions {
                snap_fraction: snap,
                refine: None,
                ..CutOptions::default()
            };
            let uncut = sheet.clone();
            let report = sheet.1.cut(&mut sheet.0, &path(span), &options).unwrap();
            let seeds = report.delta.changed_triangles;
            let refine = RefineOptions::default();
            // On a fresh clone of the cut sheet: the clone has just written every table,
            // so on the large sheet the rows the refinement reads have left the cache.
            group.bench_function(
                format!("{n}x{n} sheet, snap {snap}, {} cut triangles", seeds.len()),
                |b| {
                    b.iter_batched(
                        || roomy_clone(&sheet),
                        |(mut mesh, cutter)| {
                            let report = mesh.refine(&seeds, &refine).unwrap();
                            ((mesh, cutter), report)
                        },
                        BatchSize::LargeInput,
                    )
                },
            );
            // As a cut with refinement on runs it: right after the cut (untimed) on the
            // same mesh, whose rows around the crack the cut has just touched.
            group.bench_function(
                format!(
                    "{n}x{n} sheet, snap {snap}, {} cut triangles, right after the cut",
                    seeds.len()
                ),
                |b| {
                    b.iter_custom(|iters| {
                        let mut total = Duration::ZERO;
                        for _ in 0..iters {
                            let (mut mesh, mut cutter) = roomy_clone(&uncut);
                            let cut = cutter.cut(&mut mesh, &path(span), &options).unwrap();
                            let start = Instant::now();
                            let report =
                                mesh.refine(&cut.delta.changed_triangles, &refine).unwrap();
                            total += start.elapsed();
                            black_box((mesh, report));
                        }
                        total
                    })
                },
            );
        }
    }
    group.finish();
}

/// The thesis's patterns without refinement (the phases), named with the
/// triangles each path intersects on the uncut sheet and those it crosses once node
/// snapping has moved vertices onto it.
fn thesis_cuts(c: &mut Criterion) {
    let mut group = c.benchmark_group("cut, the thesis's patterns");
    let options = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    let unsnapped = CutOptions {
        snap_fraction: 0.0,
        ..options
    };
    for (n, span) in [(50usize, 1.0), (300, 49.0 / 299.0)] {
        let sheet = prepared(n);
        for (name, path) in thesis_patterns(span) {
            let intersected = cut(roomy_clone(&sheet), &path, &unsnapped)
                .1
                .crossed_triangles;
            bench_cut(
                &mut group,
                &sheet,
                n,
                &format!("{name}, {intersected} intersected"),
                &path,
                &options,
            );
        }
    }
    group.finish();
}

criterion_group!(benches, cuts, cold_cuts, thesis_cuts, refinement);
criterion_main!(benches);
