//! Element quality, crack accuracy and cut time against node snapping and the bisection
//! optimisation: the measurement behind docs/method.md's tables.
//!
//! `cargo run --release --example cut_quality` prints a Markdown table. Each row cuts a
//! fresh sheet 30 times with the same gently curved cubic (the bench's path) and reports
//! the median times and the quality of the last result over the triangles the cut changed
//! (the region; the rest of the sheet keeps its grid quality, aspect ratio 1.41).
//! `-- --quick` is the smoke mode the tests run (3 cuts a row instead of 30).
//!
//! Three more tables cut every scenario of tests/cut_scenarios.rs with the default options,
//! with the refinement threshold d at 2.5 instead of 3, and with the area floor at 1%
//! instead of the thesis's 3%, and report the quality of the triangles each scenario's
//! cuts changed.

#[path = "support/cut_scenarios.rs"]
mod cut_scenarios;

use incise::Mesh;
use incise::curve::CutPath;
use incise::cut::{CutOptions, CutPhaseTimes, Cutter};
use incise::refine::RefineOptions;
use nalgebra::Point2;

fn median(times: &[CutPhaseTimes], f: impl Fn(&CutPhaseTimes) -> f64) -> f64 {
    let mut v: Vec<f64> = times.iter().map(f).collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), incise::Error> {
    let runs = if std::env::args().any(|a| a == "--quick") {
        3
    } else {
        30
    };
    println!(
        "| sheet | snap | refine | crossed | new triangles per crossed | AR mean | AR p95 | AR max | min angle (deg) | area ratio min | max deviation | median cut (ms) | of which refine (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let refined = RefineOptions::default();
    let configurations = [
        (0.0, None, "off"),
        (0.0, Some(refined), "on"),
        (0.1, None, "off"),
        (0.2, None, "off"),
        (0.3, None, "off"),
        (0.4, None, "off"),
        (0.3, Some(refined), "on"),
        (
            0.3,
            Some(RefineOptions {
                split_crack_edges: true,
                ..refined
            }),
            "on, crack edges split",
        ),
    ];
    for (n, span) in [(50usize, 1.02), (300, 1.02 / 6.0)] {
        let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * span, 0.5 + (y - 0.5) * span);
        let path = CutPath::cubic(p(0.0, 0.47), p(0.35, 0.62), p(0.65, 0.36), p(1.0, 0.53))?;
        let base = Mesh::grid(n, n, 1.0, 1.0)?;
        // The broad phase and pieces prepared and kept beside the sheet, as a simulation
        // keeps them.
        let mut prepared = Cutter::new();
        prepared.prepare(&base);
        for (snap, refine, label) in configurations {
            let options = CutOptions {
                snap_fraction: snap,
                refine,
                ..CutOptions::default()
            };
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..runs {
                let (mut mesh, mut cutter) = (base.clone(), prepared.clone());
                mesh.reserve(10_000, 20_000)?;
                cutter.reserve(&mesh, 10_000, 20_000)?;
                let report = cutter.cut(&mut mesh, &path, &options)?;
                times.push(report.time_ms);
                last = Some((report, mesh));
            }
            let Some((report, mesh)) = last else {
                continue;
            };
            let q = mesh.quality_of(&report.delta.changed_triangles);
            println!(
                "| {n}x{n} | {snap} | {label} | {} | {:.2} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} | {:.1e} | {:.3} | {:.3} |",
                report.crossed_triangles,
                report.new_triangles as f64 / report.crossed_triangles as f64,
                q.aspect_ratio.mean,
                q.aspect_ratio.p95,
                q.aspect_ratio.max,
                q.min_angle_deg.min,
                q.area_ratio.min,
                report.max_deviation,
                median(&times, |t| t.total),
                median(&times, |t| t.refine),
            );
        }
    }
    scenarios()
}

/// Quality of each scenario's cut triangles with the default options.
fn scenarios() -> Result<(), incise::Error> {
    // The thesis's threshold d = 3 and area floor 3% (the defaults), a stricter d = 2.5,
    // and a lower floor of 1%.
    for (d, area_floor) in [(3.0, 0.03), (2.5, 0.03), (3.0, 0.01)] {
        let options = CutOptions {
            refine: Some(RefineOptions {
                max_aspect_ratio: d,
                min_area_ratio: area_floor,
                ..RefineOptions::default()
            }),
            ..CutOptions::default()
        };
        let floor_label = if area_floor == 0.03 {
            String::new()
        } else {
            format!(", area floor {}%", area_floor * 100.0)
        };
        println!();
        println!(
            "| scenario (d = {d}{floor_label}) | crossed | new triangles per crossed | AR p95 | AR max | min angle (deg) | above d: below area floor | above d: walk ends on a crack |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for (name, n, cuts) in cut_scenarios::all()? {
            let mut mesh = Mesh::grid(n, n, 1.0, 1.0)?;
            let (mut crossed, mut new, mut changed) = (0, 0, Vec::new());
            let (mut floor, mut crack) = (0, 0);
            for paths in &cuts {
                let report = mesh.cut_all(paths, &options)?;
                crossed += report.crossed_triangles;
                new += report.new_triangles;
                changed.extend(report.delta.changed_triangles.iter().copied());
                if let Some(r) = &report.refine {
                    floor += r.limits.below_area_floor;
                    crack += r.limits.blocked_by_crack;
                }
            }
            changed.sort_unstable();
            changed.dedup();
            let q = mesh.quality_of(&changed);
            println!(
                "| {name} | {crossed} | {:.2} | {:.2} | {:.2} | {:.2} | {floor} | {crack} |",
                new as f64 / crossed.max(1) as f64,
                q.aspect_ratio.p95,
                q.aspect_ratio.max,
                q.min_angle_deg.min,
            );
        }
    }
    Ok(())
}
