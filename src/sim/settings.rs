//! Settings changed while the simulation runs: the solver and the cut options, as a
//! game's quality menu or a testbed's keys change them, without rebuilding the scene.

use super::Simulation;
use crate::Result;
use crate::cut::CutOptions;
use crate::solve::SolverSettings;

impl Simulation {
    /// Solve the following steps with `solver`. The state is kept; what the old solver
    /// kept between steps (a factor's analysis, a warm start) is dropped. Refused,
    /// naming the field and the simulation unchanged, for invalid settings.
    pub fn set_solver(&mut self, solver: SolverSettings) -> Result<()> {
        solver.validate().map_err(|e| e.within("solver"))?;
        self.solver = solver.build().map_err(|e| e.within("solver"))?;
        self.config.solver = solver;
        self.warm_start.clear();
        Ok(())
    }

    /// Make the following cuts with `options` (refinement among them). Refused, naming
    /// the field and the simulation unchanged, for invalid options.
    pub fn set_cut_options(&mut self, options: CutOptions) -> Result<()> {
        options.validate().map_err(|e| e.within("cut"))?;
        self.config.cut = options;
        Ok(())
    }
}
