//! What the thesis tables measure, shared by their sections: the hanging sheet, the
//! quality of the triangles a cut made, a plain-CG solve of a step, the condition number,
//! statistics and a seeded random source (the thesis cut at random places; the tables
//! must be the same run to run).

use std::time::Instant;

use incise::solve::estimate_condition;
use incise::{CutReport, Mesh, Simulation, SolverKind, SolverSettings};

pub type Fallible<T> = Result<T, Box<dyn std::error::Error>>;

pub const DT: f64 = 1.0 / 60.0;

/// Relative residual plain CG stops at in these tables (the thesis does not state its).
pub const CG_TOLERANCE: f64 = 1e-6;

/// Lanczos iterations of a condition estimate.
const CONDITION_ITERATIONS: usize = 400;

/// A xorshift64* generator: enough to place cuts at random, the same every run.
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed.max(1))
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn between(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// Mean and standard deviation (0 for fewer than two values).
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, 0.0);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() < 2 {
        0.0
    } else {
        values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
    };
    (mean, var.sqrt())
}

/// `mean ± sd` with `digits` decimals.
pub fn pm(values: &[f64], digits: usize) -> String {
    let (m, s) = mean_sd(values);
    format!("{m:.digits$} ± {s:.digits$}")
}

pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

pub fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

/// An `n` x `n` unit sheet pinned along its top edge, ten steps into its fall (the
/// thesis's sheets hang and move when they are cut), prepared for cuts.
pub fn hanging(n: usize) -> Fallible<Simulation> {
    let mut sim = super::sheets::hanging(n, 10, 0)?;
    sim.prepare_for_cutting(20_000, 40_000)?;
    Ok(sim)
}

/// A copy through the snapshot (prepared for cuts as the original is).
pub fn copy(sim: &Simulation) -> Fallible<Simulation> {
    Ok(Simulation::from_snapshot(sim.snapshot())?)
}

/// Aspect ratios and area ratios of the triangles a cut wrote (its delta's changed
/// triangles: the thesis's "new elements").
pub fn new_element_quality(mesh: &Mesh, report: &CutReport) -> (Vec<f64>, Vec<f64>) {
    let (mut aspect, mut area) = (Vec::new(), Vec::new());
    for &t in &report.delta.changed_triangles {
        if let (Some(a), Some(r)) = (mesh.aspect_ratio(t), mesh.area_ratio(t)) {
            aspect.push(a);
            area.push(r);
        }
    }
    (aspect, area)
}

/// The condition number of the system a step of `sim` would solve now.
pub fn condition(sim: &mut Simulation) -> Fallible<f64> {
    let a = sim.linear_system(DT)?;
    Ok(estimate_condition(a, CONDITION_ITERATIONS)?.condition_number)
}

/// A step of a copy of `sim` with plain CG at [`CG_TOLERANCE`]: its iterations and its
/// solve's time, ms.
pub fn cg_solve(sim: &Simulation) -> Fallible<(usize, f64)> {
    let mut snapshot = sim.snapshot();
    snapshot.config.solver = SolverSettings {
        kind: SolverKind::Cg,
        tolerance: CG_TOLERANCE,
        max_iterations: 20_000,
        ..SolverSettings::default()
    };
    let mut cg = Simulation::from_snapshot(snapshot)?;
    let report = cg.step(DT)?;
    Ok((report.solve.iterations, report.solve_ms))
}
