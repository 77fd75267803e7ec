//! A progressive cut: a curved path across the hanging 50 x 50 sheet drawn over 60
//! frames, the crack following the blade a stretch a frame while the sheet moves, and the
//! same cut made at once from the same state beside it. Prints the speed aims' figures
//! (the whole progressive cut against the cut at once, the dearest frame's extension
//! against the whole, a step after an extension against a plain step, also side by side
//! with the plain step right after it; and the same extensions back to back, which shows
//! what the steps between cost them) and writes
//! pictures of the rest mesh with the crack part-way and at the end, and of the sheet
//! falling apart.
//!
//! `cargo run --release --example progressive_cut [-- --out DIR] [--steps N]` (`N`
//! steps after the cut, 15 by default).

#[path = "support/cli.rs"]
mod cli;
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;
#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;

use std::time::Instant;

use incise::curve::PathParam;
use incise::{CutHandle, CutPath, CutReport, CutSpace, Simulation};
use nalgebra::{Point2, Point3, Vector3};

const DT: f64 = 1.0 / 60.0;
/// Frames the blade takes to cross the sheet.
const FRAMES: usize = 60;

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Frame `frame`'s extension of progressive cut `handle`: the blade a fraction
/// `frame / FRAMES` along the path, the last frame ending the cut.
fn extension(sim: &mut Simulation, handle: CutHandle, frame: usize) -> incise::Result<CutReport> {
    if frame == FRAMES {
        sim.end_cut(handle)
    } else {
        let t = frame as f64 / FRAMES as f64;
        sim.extend_cut(handle, PathParam { segment: 0, t })
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(15)?;
    std::fs::create_dir_all(&out)?;
    let sim = sheets::hanging(50, 10, 4_000)?;
    // Its copies load prepared for cutting, with the room `hanging` reserved.
    let state = sim.snapshot();
    let path = CutPath::cubic(
        Point2::new(-0.02, 0.47),
        Point2::new(0.35, 0.72),
        Point2::new(0.65, 0.26),
        Point2::new(1.02, 0.53),
    )?;

    // The same cut at once, and plain steps, from the same state.
    let (mut at_once, mut plain) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        let mut copy = Simulation::from_snapshot(state.clone())?;
        copy.step(DT)?;
        let start = Instant::now();
        copy.step(DT)?;
        plain.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        copy.cut(&path)?;
        at_once.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let (at_once, plain) = (median(at_once), median(plain));

    // The progressive cut: a stretch, then a step, every frame.
    let state_for_back_to_back = state.clone();
    let mut sim = Simulation::from_snapshot(state)?;
    sim.step(DT)?;
    let handle = sim.begin_cut(CutSpace::Material, path.clone())?;
    let (mut extensions, mut steps_after) = (Vec::new(), Vec::new());
    let mut pieces = 1;
    for frame in 1..=FRAMES {
        // The whole call, the progressive cut's own bookkeeping with the stretch's cut.
        let start = Instant::now();
        let report = extension(&mut sim, handle, frame)?;
        extensions.push(start.elapsed().as_secs_f64() * 1e3);
        pieces = report.pieces;
        let start = Instant::now();
        sim.step(DT)?;
        if report.changed {
            steps_after.push(start.elapsed().as_secs_f64() * 1e3);
        }
        if frame == FRAMES / 2 {
            picture::rest_mesh(sim.mesh(), &out.join("progressive_cut-half.png"), 600)?;
        }
    }
    picture::rest_mesh(sim.mesh(), &out.join("progressive_cut-rest.png"), 600)?;
    for _ in 0..steps {
        sim.step(DT)?;
    }
    let camera = picture::look_at(
        Point3::new(0.5, -1.6, 0.2),
        Point3::new(0.5, 0.5, -0.3),
        Vector3::z(),
        0.9,
        1.0,
    );
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("progressive_cut-deformed.png"),
        [600, 600],
    )?;

    // The same 60 extensions back to back, no step between: what the steps' eviction of
    // the cutter's data from the caches costs the extensions.
    let mut back_to_back = Vec::new();
    for _ in 0..3 {
        let mut copy = Simulation::from_snapshot(state_for_back_to_back.clone())?;
        copy.step(DT)?;
        let handle = copy.begin_cut(CutSpace::Material, path.clone())?;
        let start = Instant::now();
        for frame in 1..=FRAMES {
            extension(&mut copy, handle, frame)?;
        }
        back_to_back.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let back_to_back = median(back_to_back);

    // Each step after an extension against the plain step right after it, side by side
    // (the machine's speed drifts between the runs above): the same progressive cut with
    // a second step every frame.
    let (mut paired, mut paired_parts) = (Vec::new(), Vec::new());
    let mut copy = Simulation::from_snapshot(state_for_back_to_back.clone())?;
    copy.step(DT)?;
    let handle = copy.begin_cut(CutSpace::Material, path.clone())?;
    for frame in 1..=FRAMES {
        let report = extension(&mut copy, handle, frame)?;
        let start = Instant::now();
        let after = copy.step(DT)?;
        let after_ms = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let plain = copy.step(DT)?;
        let plain_ms = start.elapsed().as_secs_f64();
        if report.changed {
            paired.push(after_ms / plain_ms);
            paired_parts.push((
                after.assemble_ms / plain.assemble_ms,
                after.solve_ms / plain.solve_ms,
            ));
        }
    }
    let paired_count = paired.len();
    let paired = median(paired);
    let build_ratio = median(paired_parts.iter().map(|p| p.0).collect());
    let solve_ratio = median(paired_parts.iter().map(|p| p.1).collect());

    let whole: f64 = extensions.iter().sum();
    let dearest = extensions.iter().copied().fold(0.0, f64::max);
    println!("50 x 50 sheet, a cubic across it drawn over {FRAMES} frames: {pieces} pieces");
    println!(
        "the progressive cut in all {whole:.2} ms, the same cut at once {at_once:.2} ms: {:.2}x (aim: at most 1.3x)",
        whole / at_once
    );
    println!(
        "the same 60 extensions back to back, no step between: {back_to_back:.2} ms, {:.2}x the cut at once (the steps between cost the extensions {:.2}x)",
        back_to_back / at_once,
        whole / back_to_back
    );
    println!(
        "the dearest frame's extension {dearest:.2} ms: {:.2} of the whole (aim: at most 1/10)",
        dearest / whole
    );
    println!(
        "a step after an extension {:.2} ms (median of {}), a plain step {plain:.2} ms: {:.2}x (aim: at most 1.3x)",
        median(steps_after.clone()),
        steps_after.len(),
        median(steps_after.clone()) / plain
    );
    println!(
        "  side by side, each against the plain step right after it: {paired:.2}x (median of {paired_count} pairs; building the system {build_ratio:.2}x, the solve {solve_ratio:.2}x)"
    );
    println!("wrote {}", out.display());
    Ok(())
}
