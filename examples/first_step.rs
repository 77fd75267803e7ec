//! The first step after a cut against a plain step, measured side by side: the 50 x 50
//! sheet of `benches/step.rs` (pinned along its top edge, ten steps of falling), then in
//! each round a plain step, the bench's cubic cut in place (not timed), the first step
//! after it and one later step, every round from the same snapshot. The ratio of each
//! round's first step to its own plain step is taken before the medians: rounds a few
//! tens of milliseconds long share the host's state, so on a shared machine whose speed
//! swings from minute to minute these ratios stay put where criterion's separate
//! benchmarks, minutes apart, do not.
//!
//! Both ways of running the first step's analysis are measured, alternating round by
//! round: beside the element pass on a second thread (the default) and on the caller's
//! thread.
//!
//! `cargo run --release --example first_step [-- --rounds N]`

#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;

use std::time::Instant;

use incise::{CutPath, Simulation, Snapshot};
use nalgebra::Point2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = match args.iter().position(|a| a == "--rounds") {
        Some(i) => args.get(i + 1).ok_or("--rounds needs a count")?.parse()?,
        None => 40,
    };
    if rounds == 0 {
        return Err("--rounds must be at least 1".into());
    }
    let before = fallen_sheet(50)?.snapshot();
    let mut sequential = before.clone();
    sequential.config.solver.background_analysis = false;
    let cut = the_cut()?;
    let dt = 1.0 / 60.0;
    let mut rows = [Rows::default(), Rows::default()];
    for round in 0..2 * rounds {
        let (state, rows) = if round % 2 == 0 {
            (&before, &mut rows[0])
        } else {
            (&sequential, &mut rows[1])
        };
        let [plain, first, later] = one_round(state, &cut, dt)?;
        rows.plain.push(plain);
        rows.first.push(first);
        rows.later.push(later);
        rows.first_ratio.push(first / plain);
        rows.later_ratio.push(later / plain);
    }
    println!("50 x 50 sheet, the bench's cubic cut in place, {rounds} rounds each (medians)");
    println!(
        "analysis          plain ms  first ms  later ms  first/plain  later/plain  rounds over 1.3x"
    );
    for (name, rows) in ["beside (default)", "caller's thread"]
        .iter()
        .zip(&mut rows)
    {
        let over = rows.first_ratio.iter().filter(|&&r| r > 1.3).count();
        println!(
            "{name:<17} {:>8.2}  {:>8.2}  {:>8.2}  {:>11.3}  {:>11.3}  {over:>3} of {rounds}",
            median(&mut rows.plain),
            median(&mut rows.first),
            median(&mut rows.later),
            median(&mut rows.first_ratio),
            median(&mut rows.later_ratio),
        );
    }
    Ok(())
}

/// The times of one round, in ms: a plain step, the first step after the cut, a later one.
fn one_round(state: &Snapshot, cut: &CutPath, dt: f64) -> incise::Result<[f64; 3]> {
    let mut sim = Simulation::from_snapshot(state.clone())?;
    // The solver's analysis of the uncut pattern, done here, as in a running simulation.
    sim.step(dt)?;
    sim.prepare_for_cutting(2_000, 4_000)?;
    let plain = timed(|| sim.step(dt))?;
    sim.cut(cut)?;
    let first = timed(|| sim.step(dt))?;
    let later = timed(|| sim.step(dt))?;
    Ok([plain, first, later])
}

fn timed(step: impl FnOnce() -> incise::Result<incise::StepReport>) -> incise::Result<f64> {
    let start = Instant::now();
    step()?;
    Ok(start.elapsed().as_secs_f64() * 1e3)
}

#[derive(Default)]
struct Rows {
    plain: Vec<f64>,
    first: Vec<f64>,
    later: Vec<f64>,
    first_ratio: Vec<f64>,
    later_ratio: Vec<f64>,
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// The bench's sheet: pinned along its top edge, ten steps into its fall.
fn fallen_sheet(n: usize) -> incise::Result<Simulation> {
    sheets::hanging(n, 10, 0)
}

/// The bench's cut: a cubic across the whole sheet.
fn the_cut() -> incise::Result<CutPath> {
    let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * 1.02, 0.5 + (y - 0.5) * 1.02);
    CutPath::cubic(p(0.0, 0.47), p(0.35, 0.62), p(0.65, 0.36), p(1.0, 0.53))
}
