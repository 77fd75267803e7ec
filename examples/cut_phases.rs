//! The punch of docs/performance.md, phase by phase: a disc of radius 0.4 cut out of the
//! prepared 50 x 50 sheet without refinement (the issue's phases: locate, triangulate,
//! separate), each time from a fresh copy with room reserved, so no table grows inside
//! the cut. Prints what the cut did and the medians of the phase times its report gives.
//!
//! `cargo run --release --example cut_phases [-- --reps N] [--no-snap]`
//!
//! On a shared machine the times swing with the host; instruction counts do not. To count
//! the instructions inside the cuts (valgrind's callgrind, one cut more than `--reps`):
//!
//! ```sh
//! cargo build --release --example cut_phases
//! valgrind --tool=callgrind --toggle-collect='*cut_all_keeping*' \
//!     target/release/examples/cut_phases --reps 20
//! ```

use incise::Mesh;
use incise::curve::CutPath;
use incise::cut::{CutOptions, Cutter};
use nalgebra::Point2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reps = match args.iter().position(|a| a == "--reps") {
        Some(i) => args.get(i + 1).ok_or("--reps needs a count")?.parse()?,
        None => 300,
    };
    let mut options = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    if args.iter().any(|a| a == "--no-snap") {
        options.snap_fraction = 0.0;
    }
    let sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
    // The broad phase and pieces prepared and kept beside the sheet, as a simulation
    // keeps them.
    let mut prepared = Cutter::new();
    prepared.prepare(&sheet);
    let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.4)?;

    let report = sheet.clone().cut(&punch, &options)?;
    println!(
        "crossed triangles {}, new triangles {}, new vertices {}, snapped vertices {}, \
         crack edges {}, pieces {}",
        report.crossed_triangles,
        report.new_triangles,
        report.new_vertices,
        report.snapped_vertices,
        report.crack_edges,
        report.pieces
    );
    let mut phases: [Vec<f64>; 4] = Default::default();
    for _ in 0..reps {
        let (mut mesh, mut cutter) = (sheet.clone(), prepared.clone());
        mesh.reserve(10_000, 20_000)?;
        cutter.reserve(&mesh, 10_000, 20_000)?;
        let t = cutter.cut(&mut mesh, &punch, &options)?.time_ms;
        for (list, ms) in phases
            .iter_mut()
            .zip([t.total, t.locate, t.triangulate, t.separate])
        {
            list.push(ms);
        }
    }
    let median = |list: &mut Vec<f64>| {
        list.sort_by(f64::total_cmp);
        list.get(list.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let [total, locate, triangulate, separate] = phases.each_mut().map(median);
    println!(
        "medians of {reps} cuts, ms: total {total:.4}, locate {locate:.4}, \
         triangulate {triangulate:.4}, separate {separate:.4}"
    );
    Ok(())
}
