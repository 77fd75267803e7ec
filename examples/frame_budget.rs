//! The frame budget's aims, measured side by side in one run (docs/performance.md quotes
//! it): the step of the 50 x 50 sheet, a frame with a cut, the kirigami's slits cut one a
//! frame, a spiral crossing about 2,000 triangles of a 100 x 100 sheet, the first cut of
//! a fresh large simulation against a small one, steps after twenty cuts, and a step's
//! cost per vertex on 300 x 300 against 50 x 50.
//!
//! Every sheet hangs by its top edge, ten steps into its fall; a frame is a cut and the
//! step after it, from a snapshot of the same state each round; figures are medians.
//! `cargo run --release --example frame_budget [-- --rounds N] [--small]` (`--small`:
//! smaller sheets and fewer rounds, for a quick run; not the report's sizes).

#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;

use std::time::Instant;

use incise::{CutPath, Simulation, Snapshot};
use nalgebra::Point2;

type Fallible<T> = Result<T, Box<dyn std::error::Error>>;

const DT: f64 = 1.0 / 60.0;
/// A frame at 60 Hz, ms.
const FRAME_MS: f64 = 1000.0 / 60.0;

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// The hanging sheet with room for the cuts.
fn hanging(n: usize, fallen: usize) -> Fallible<Simulation> {
    Ok(sheets::hanging(n, fallen, 20_000)?)
}

/// The step bench's cubic across the sheet (about 150 triangles of the 50 x 50 sheet
/// intersected), scaled into the window `scale` of the unit sheet about its centre.
fn the_cubic(scale: f64) -> Fallible<CutPath> {
    let q = |x: f64, y: f64| {
        p(
            0.5 + (x - 0.5) * 1.02 * scale,
            0.5 + (y - 0.5) * 1.02 * scale,
        )
    };
    Ok(CutPath::cubic(
        q(0.0, 0.47),
        q(0.35, 0.62),
        q(0.65, 0.36),
        q(1.0, 0.53),
    )?)
}

/// An Archimedean spiral of `turns` turns about the sheet's centre, out to radius 0.45.
fn spiral(turns: f64) -> Fallible<CutPath> {
    let samples = (turns * 96.0) as usize;
    let points: Vec<Point2<f64>> = (0..=samples)
        .map(|k| {
            let s = k as f64 / samples as f64;
            let angle = s * turns * std::f64::consts::TAU;
            let radius = 0.03 + 0.42 * s;
            p(0.5 + radius * angle.cos(), 0.5 + radius * angle.sin())
        })
        .collect();
    Ok(CutPath::polyline(&points)?)
}

/// The median time of a step from `state`, `rounds` times on fresh copies, after one
/// untimed step there (the solver's analysis of the pattern, as in a running simulation).
fn plain_step(state: &Snapshot, rounds: usize) -> Fallible<f64> {
    let mut times = Vec::new();
    for _ in 0..rounds {
        let mut sim = Simulation::from_snapshot(state.clone())?;
        sim.step(DT)?;
        let start = Instant::now();
        sim.step(DT)?;
        times.push(ms(start));
    }
    Ok(median(times))
}

/// A frame with the cuts `paths` in it: the cut and the next step, from `state` (after an
/// untimed step there), `rounds` times. Medians of the frame and of the cut alone, and
/// the triangles the cut crossed.
fn frame_with(state: &Snapshot, paths: &[CutPath], rounds: usize) -> Fallible<(f64, f64, usize)> {
    let (mut frames, mut cuts, mut crossed) = (Vec::new(), Vec::new(), 0);
    for _ in 0..rounds {
        let mut sim = Simulation::from_snapshot(state.clone())?;
        sim.step(DT)?;
        let start = Instant::now();
        let report = sim.cut_all(paths)?;
        cuts.push(ms(start));
        sim.step(DT)?;
        frames.push(ms(start));
        crossed = report.crossed_triangles;
    }
    Ok((median(frames), median(cuts), crossed))
}

fn verdict(holds: bool) -> &'static str {
    if holds { "yes" } else { "no" }
}

fn main() -> Fallible<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let small = args.iter().any(|a| a == "--small");
    let rounds: usize = match args.iter().position(|a| a == "--rounds") {
        Some(i) => args.get(i + 1).ok_or("--rounds needs a count")?.parse()?,
        None if small => 3,
        None => 15,
    };
    if rounds == 0 {
        return Err("--rounds must be at least 1".into());
    }
    let (n, big, large) = if small { (20, 30, 60) } else { (50, 100, 300) };
    println!("| aim | measured | holds? |\n|---|---|---|");

    // A plain step and a frame with the ~150-triangle cut, alternating (the machine's
    // speed drifts over the minutes this report takes: each ratio below is of figures
    // measured side by side).
    let sheet = hanging(n, 10)?.snapshot();
    let cubic = [the_cubic(1.0)?];
    let (mut steps, mut frames, mut cuts, mut crossed) = (Vec::new(), Vec::new(), Vec::new(), 0);
    for _ in 0..rounds {
        steps.push(plain_step(&sheet, 1)?);
        let (frame, cut, count) = frame_with(&sheet, &cubic, 1)?;
        frames.push(frame);
        cuts.push(cut);
        crossed = count;
    }
    let (step, frame, cut) = (median(steps), median(frames), median(cuts));
    println!("| a {n} x {n} step with the direct solver | {step:.2} ms | (the reference) |");

    // The element pass shared with a second core, against one, steps alternating.
    let threads = |count: usize| {
        let mut state = sheet.clone();
        state.config.element_threads = count;
        state
    };
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        one.push(plain_step(&threads(1), 1)?);
        two.push(plain_step(&threads(2), 1)?);
    }
    let (one, two) = (median(one), median(two));
    println!(
        "| the element pass shared with a second core (`element_threads: 2`): a step against one core's | {two:.2} ms against {one:.2} ms: {:.3}x | (measured) |",
        two / one
    );
    println!(
        "| a frame with a {crossed}-triangle cut (the cut and its step) at most 1/2 of a plain step (alternating) | {frame:.2} ms (cut {cut:.2} ms): {:.2} of it | {} |",
        frame / step,
        verdict(frame <= 0.5 * step)
    );

    // The kirigami's slits, one a frame.
    let mut sim = hanging(n, 10)?;
    sim.step(DT)?;
    let mut worst: f64 = 0.0;
    for slit in sheets::kirigami_slits()? {
        let start = Instant::now();
        sim.cut(&slit)?;
        sim.step(DT)?;
        worst = worst.max(ms(start));
    }
    println!(
        "| the kirigami's twenty slits, one a frame: the worst frame within {FRAME_MS:.1} ms | {worst:.2} ms | {} |",
        verdict(worst <= FRAME_MS)
    );

    // Steps after the twenty cuts against steps before, alternating.
    let cut_sheet = sim.snapshot();
    let (mut before, mut after) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        before.push(plain_step(&sheet, 1)?);
        after.push(plain_step(&cut_sheet, 1)?);
    }
    let (before, after) = (median(before), median(after));
    println!(
        "| steps after twenty cuts within 1.3x of steps before (alternating) | {after:.2} ms against {before:.2} ms: {:.2}x | {} |",
        after / before,
        verdict(after <= 1.3 * before)
    );

    // The spiral.
    let spiral_sheet = hanging(big, 10)?.snapshot();
    let (frame, cut, crossed) = frame_with(&spiral_sheet, &[spiral(14.0)?], rounds.min(5))?;
    println!(
        "| a spiral crossing {crossed} triangles of the {big} x {big} sheet, with its step, within {FRAME_MS:.1} ms | {frame:.2} ms (cut {cut:.2} ms) | {} |",
        verdict(frame <= FRAME_MS)
    );

    // The first cut of a fresh simulation: large against small, the same grid cells (the
    // whole small sheet, a window of the large one), alternating.
    let first_cut = |size: usize| -> Fallible<f64> {
        let path = the_cubic((n as f64 - 1.0) / (size as f64 - 1.0))?;
        let mut sim = hanging(size, 0)?;
        let start = Instant::now();
        sim.cut(&path)?;
        Ok(ms(start))
    };
    let (mut smalls, mut larges) = (Vec::new(), Vec::new());
    for _ in 0..rounds.min(9) {
        smalls.push(first_cut(n)?);
        larges.push(first_cut(large)?);
    }
    let (fresh_small, fresh_large) = (median(smalls), median(larges));
    println!(
        "| the first cut of a fresh {large} x {large} simulation at most 1.5x the same cut of a fresh {n} x {n} one | {fresh_large:.2} ms against {fresh_small:.2} ms: {:.2}x | {} |",
        fresh_large / fresh_small,
        verdict(fresh_large <= 1.5 * fresh_small)
    );

    // A step's cost per vertex, large against small, alternating (the machine's speed
    // drifts over the minutes the rows above take).
    let large_sheet = hanging(large, 3)?.snapshot();
    let (mut small_steps, mut large_steps) = (Vec::new(), Vec::new());
    for _ in 0..rounds.min(3) {
        small_steps.push(plain_step(&sheet, 3)?);
        large_steps.push(plain_step(&large_sheet, 1)?);
    }
    let (small_step, large_step) = (median(small_steps), median(large_steps));
    let per_vertex = |ms: f64, side: usize| ms / (side * side) as f64;
    let ratio = per_vertex(large_step, large) / per_vertex(small_step, n);
    println!(
        "| a step per vertex on {large} x {large} within 2x of {n} x {n}'s (alternating) | {large_step:.1} ms a step against {small_step:.2} ms: {ratio:.2}x per vertex | {} |",
        verdict(ratio <= 2.0)
    );
    Ok(())
}
