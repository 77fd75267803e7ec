//! How a simulation runs: gravity, the solver, the cut options, an optional ground.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::cut::CutOptions;
use crate::solve::SolverSettings;
use crate::{Error, Result};

/// Simulation settings.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Gravity, m/s² (default (0, 0, -9.81): the sheet's rest plane is horizontal).
    pub gravity: Vector3<f64>,
    /// The linear solver of the implicit step.
    pub solver: SolverSettings,
    /// How cuts are made (refinement included).
    pub cut: CutOptions,
    /// A ground plane z = this value, only when a scene names one: vertices below it are
    /// put back on it and lose their downward velocity.
    pub ground: Option<f64>,
    /// Threads a step's element pass (each element's rotation, forces and stiffness) is
    /// shared among, the caller's among them (default 1: the step stays on the caller's
    /// thread). The result is the same to the bit for any count; docs/performance.md
    /// says what a second core gives.
    pub element_threads: usize,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            gravity: Vector3::new(0.0, 0.0, -9.81),
            solver: SolverSettings::default(),
            cut: CutOptions::default(),
            ground: None,
            element_threads: 1,
        }
    }
}

impl SimConfig {
    /// Check every field; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        if let Some(i) = self.gravity.iter().position(|g| !g.is_finite()) {
            return Err(Error::field(format!("gravity[{i}]"), "must be finite"));
        }
        self.solver.validate().map_err(|e| e.within("solver"))?;
        let most = crate::fem::MAX_ELEMENT_THREADS;
        if !(1..=most).contains(&self.element_threads) {
            return Err(Error::field(
                "element_threads",
                format!("must be 1 to {most}, got {}", self.element_threads),
            ));
        }
        if let Some(g) = self.ground
            && !g.is_finite()
        {
            return Err(Error::field("ground", "must be finite"));
        }
        Ok(())
    }
}
