//! Cut latency: a gently curved cut across the thesis's 50 x 50 sheet, and the same cut
//! six times shorter on a 300 x 300 sheet (about the same number of crossed triangles),
//! with node snapping (the default) and without; a disc punch crossing about 150
//! triangles (the size); and the bisection optimisation after the first cut.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use incise::Mesh;
use incise::curve::CutPath;
use incise::cut::CutOptions;
use incise::refine::RefineOptions;
use nalgebra::Point2;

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
        let mut sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        sheet.prepare_for_cutting();
        let path = path(span);
        for (name, options) in &variants {
            bench_cut(&mut group, &sheet, n, name, &path, options);
        }
        // The size: a cut crossing about 150 triangles of the 50 x 50 sheet, here
        // a disc punched from the middle (radius 0.4; six times smaller on 300 x 300).
        let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.4 * span / 1.02).unwrap();
        bench_cut(
            &mut group,
            &sheet,
            n,
            "punch, snapping",
            &punch,
            &variants[0].1,
        );
    }
    group.finish();
}

/// A clone of `sheet` with room reserved: a clone drops spare capacity, and a table
/// growing (copying the whole sheet) inside the timed part would be timed.
fn roomy_clone(sheet: &Mesh) -> Mesh {
    let mut mesh = sheet.clone();
    mesh.reserve(10_000, 20_000).unwrap();
    mesh
}

/// One cut of `sheet` by `path`, timed from a fresh clone each time (with room reserved
/// for the new rows, so no table grows inside the timed part).
fn bench_cut(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    sheet: &Mesh,
    n: usize,
    name: &str,
    path: &CutPath,
    options: &CutOptions,
) {
    let crossed = sheet.clone().cut(path, options).unwrap().crossed_triangles;
    group.bench_function(
        format!("{n}x{n} sheet, {name}, {crossed} crossed triangles"),
        |b| {
            b.iter_batched(
                || roomy_clone(sheet),
                // Hand the mesh back so that dropping it is not timed.
                |mut mesh| {
                    let report = mesh.cut(path, options).unwrap();
                    (mesh, report)
                },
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
            let mut sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
            sheet.prepare_for_cutting();
            let options = CutOptions {
                snap_fraction: snap,
                refine: None,
                ..CutOptions::default()
            };
            let report = sheet.cut(&path(span), &options).unwrap();
            let seeds = report.delta.changed_triangles;
            let refine = RefineOptions::default();
            group.bench_function(
                format!("{n}x{n} sheet, snap {snap}, {} cut triangles", seeds.len()),
                |b| {
                    b.iter_batched(
                        || roomy_clone(&sheet),
                        |mut mesh| {
                            let report = mesh.refine(&seeds, &refine).unwrap();
                            (mesh, report)
                        },
                        BatchSize::LargeInput,
                    )
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, cuts, refinement);
criterion_main!(benches);
