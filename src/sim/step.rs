//! The implicit Euler step, linearised once (Baraff & Witkin 1998; docs/method.md §4 corrects
//! the thesis's (3.19)): `(M + h D + h² K) Δv = h (f(x0, v0) - h K v0)`, then
//! `v1 = v0 + Δv`, `x1 = x0 + h v1`, with `D = α M + β K` and
//! `f = f_elastic + M g + f_external - D v0`.

use std::sync::Mutex;
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::Simulation;
use crate::fem::{Assembly, DetachedValues, ReducedSystem};
use crate::solve::{LinearSolver, SolveStats, SymmetricCsc};
use crate::{Error, Result};

/// What a step did.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// The solve.
    pub solve: SolveStats,
    /// Wall time of the whole step, ms.
    pub time_ms: f64,
    /// Of which the element pass (rotations, forces, stiffness), ms.
    pub assemble_ms: f64,
    /// Of which the linear solve, ms.
    pub solve_ms: f64,
}

/// Energies of the current state, J.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Energy {
    /// ½ Σ m |v|².
    pub kinetic: f64,
    /// The co-rotational elastic energy.
    pub elastic: f64,
    /// -Σ m g·x (zero at the origin).
    pub gravitational: f64,
}

impl Energy {
    /// The sum.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.gravitational
    }
}

/// The fewest stored entries of a step's system for which its analysis moves to a second
/// thread: below, starting and joining the thread costs about what it hides (the first
/// step after a circle cut measured 0.63 -> 0.67-0.77 ms on an 8 x 8 sheet, 1.41-1.44 ->
/// 1.44-1.61 ms on 15 x 15, 5.48-5.57 -> 5.59-5.67 ms on 30 x 30, 52,704 entries before
/// the cut; the 50 x 50 sheet's 150,804 gained 0.8-3.5 ms in one stretch and nothing in
/// the host's slowest; docs/performance.md).
const BACKGROUND_ANALYSIS_MIN_ENTRIES: usize = 100_000;

impl Simulation {
    /// Advance by `dt` seconds. On error (a bad `dt`, a system the solver cannot solve, a
    /// non-finite result) the state is left as it was.
    pub fn step(&mut self, dt: f64) -> Result<StepReport> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::field(
                "dt",
                format!("must be positive and finite, got {dt}"),
            ));
        }
        let h = dt;
        let start = Instant::now();
        let b = self.build_system(h)?;
        let assembled = start.elapsed();
        let n = self.system.matrix.n();
        // A copy, so a failed solve leaves the warm start (part of the state) as it was.
        let mut dv = self.warm_start.clone();
        if dv.len() != n {
            dv = vec![0.0; n];
        }
        let solve_start = Instant::now();
        let solved = self.solver.solve(&self.system.matrix, &b, &mut dv);
        let solve_time = solve_start.elapsed();
        let stats = match solved {
            Ok(s) => s,
            Err(e) => return Err(e.within("step")),
        };
        if let Some(i) = dv.iter().position(|d| !d.is_finite()) {
            return Err(Error::numerical(
                format!("step.dv[{i}]"),
                "the solve gave a non-finite velocity change",
            ));
        }
        // Checked before anything is written: a finite velocity change can still carry a
        // position past the largest float (huge forces or time steps).
        let free = self.system.free_vertices();
        let (x, u) = (&self.positions, &self.velocities);
        if let Some(k) = free.iter().enumerate().position(|(k, &v)| {
            let (velocity, position) = advanced(x, u, &dv, h, k, v as usize);
            !velocity
                .iter()
                .chain(position.iter())
                .all(|c| c.is_finite())
        }) {
            return Err(Error::numerical(
                format!("step.positions[{}]", free[k]),
                "the step would carry the vertex beyond the largest float",
            ));
        }
        for (k, &v) in free.iter().enumerate() {
            let v = v as usize;
            (self.velocities[v], self.positions[v]) =
                advanced(&self.positions, &self.velocities, &dv, h, k, v);
        }
        if let Some(ground) = self.config.ground {
            for (x, v) in self.positions.iter_mut().zip(&mut self.velocities) {
                if x.z < ground {
                    x.z = ground;
                    v.z = v.z.max(0.0);
                }
            }
        }
        self.assembly.commit_rotations();
        self.warm_start = dv;
        self.last_rhs = b;
        self.time += h;
        self.steps += 1;
        self.buffers.update(&self.mesh, &self.positions, false);
        self.tear_if_overstressed();
        Ok(StepReport {
            solve: stats,
            time_ms: start.elapsed().as_secs_f64() * 1e3,
            assemble_ms: assembled.as_secs_f64() * 1e3,
            solve_ms: solve_time.as_secs_f64() * 1e3,
        })
    }

    /// Refresh the element pass at the current positions and fill the step's system
    /// `(M + h D + h² K)` and right-hand side `h (f - h K v)` over the free DOFs.
    ///
    /// On a new pattern (after a cut or a change of pins) the positions are checked
    /// first, so that nothing fails once the pattern is rebuilt (the element pass fails
    /// only on them); the pattern depends on the assembly's pattern only, not on the
    /// values the element pass refreshes. The solver's analysis of it then runs on a
    /// second thread beside the element pass, the fill and the right-hand side
    /// ([`prepared_beside`]), when the settings allow one and the solver has work to do:
    /// the analysis reads the pattern only, and the values it does not read are filled
    /// detached from it. Its result is the same on either thread.
    fn build_system(&mut self, h: f64) -> Result<Vec<f64>> {
        let versions = (self.assembly.pattern_version(), self.pins_version);
        let new_pattern = !self.system.is_current(versions.0, versions.1);
        if new_pattern {
            self.assembly
                .check_positions(&self.positions)
                .map_err(|e| e.within("step"))?;
            // Its values are written by the fill below.
            self.system
                .build_unfilled(&self.assembly, &self.pinned, versions);
        }
        let background = new_pattern
            && self.config.solver.background_analysis
            && self.system.matrix.rows().len() >= BACKGROUND_ANALYSIS_MIN_ENTRIES
            && self.solver.needs_preparing(&self.system.matrix);
        let mut values = self.system.detach_values();
        let Simulation {
            assembly,
            positions,
            velocities,
            external,
            system,
            solver,
            config,
            ..
        } = self;
        let system: &ReducedSystem = system;
        let state = StepState {
            positions,
            velocities,
            external,
            gravity: config.gravity,
            element_threads: config.element_threads,
        };
        let built = if background {
            prepared_beside(solver.as_mut(), &system.matrix, || {
                refresh_and_fill(assembly, system, &mut values, &state, h)
            })
        } else {
            refresh_and_fill(assembly, system, &mut values, &state, h)
        };
        self.system.attach_values(values);
        built
    }

    /// The linear system a step of `dt` would solve now (free DOFs only, free vertices in
    /// id order, vertex-major), without stepping.
    pub fn linear_system(&mut self, dt: f64) -> Result<&crate::solve::SymmetricCsc> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::field(
                "dt",
                format!("must be positive and finite, got {dt}"),
            ));
        }
        self.build_system(dt)?;
        Ok(&self.system.matrix)
    }

    /// Energies of the current state.
    pub fn energy(&self) -> Energy {
        let mass = self.assembly.mass();
        let kinetic = 0.5
            * self
                .velocities
                .iter()
                .zip(mass)
                .map(|(v, m)| m * v.norm_squared())
                .sum::<f64>();
        let gravitational = -self
            .positions
            .iter()
            .zip(mass)
            .map(|(x, m)| m * self.config.gravity.dot(&x.coords))
            .sum::<f64>();
        Energy {
            kinetic,
            elastic: self.assembly.elastic_energy_at(&self.positions),
            gravitational,
        }
    }

    /// Relative error `|Δv - Δv*| / |Δv*|` of the last step's solve against a direct
    /// solve of the same (unnormalised) system; `None` before the first step or after a
    /// cut (the system it solved no longer exists). 0 when both are the same direct
    /// solve, bit for bit.
    pub fn last_solve_relative_error(&self) -> Result<Option<f64>> {
        let a = &self.system.matrix;
        if self.last_rhs.len() != a.n() || self.warm_start.len() != a.n() || a.n() == 0 {
            return Ok(None);
        }
        let mut exact = vec![0.0; a.n()];
        crate::solve::DirectCholesky::default().solve(a, &self.last_rhs, &mut exact)?;
        let norm = exact.iter().map(|x| x * x).sum::<f64>().sqrt();
        let diff = exact
            .iter()
            .zip(&self.warm_start)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        Ok(Some(if norm == 0.0 { diff } else { diff / norm }))
    }

    /// The linear system of the last step over the free DOFs (pinned vertices' DOFs
    /// removed), free vertices in id order, vertex-major.
    pub fn system_matrix(&self) -> &crate::solve::SymmetricCsc {
        &self.system.matrix
    }
}

/// Velocity and position of vertex `v` (free DOF block `k`) after a step of `h` with
/// velocity change `dv` (semi-implicit: the new velocity moves the vertex).
fn advanced(
    x: &[Point3<f64>],
    u: &[Vector3<f64>],
    dv: &[f64],
    h: f64,
    k: usize,
    v: usize,
) -> (Vector3<f64>, Point3<f64>) {
    let velocity = u[v] + Vector3::new(dv[3 * k], dv[3 * k + 1], dv[3 * k + 2]);
    (velocity, x[v] + velocity * h)
}

/// What a step reads of the simulation besides its assembly and system.
struct StepState<'a> {
    positions: &'a [Point3<f64>],
    velocities: &'a [Vector3<f64>],
    external: &'a [Vector3<f64>],
    gravity: Vector3<f64>,
    element_threads: usize,
}

/// The element pass at the current positions (a trial: `step` commits it once it has
/// succeeded; `linear_system` never does), the system's values filled into `values`, and
/// the right-hand side `h (f - h K v)` over the free DOFs.
fn refresh_and_fill(
    assembly: &mut Assembly,
    system: &ReducedSystem,
    values: &mut DetachedValues,
    state: &StepState<'_>,
    h: f64,
) -> Result<Vec<f64>> {
    assembly
        .refresh_trial_on(state.positions, state.element_threads)
        .map_err(|e| e.within("step"))?;
    let damping = assembly.material().damping;
    let (alpha, beta) = (damping.mass, damping.stiffness);
    system.fill_detached(assembly, 1.0 + h * alpha, h * beta + h * h, values);
    // K v over the free DOFs: pinned vertices have zero velocity.
    let n = system.matrix.n();
    let free = system.free_vertices();
    let mut v_free = vec![0.0; n];
    for (k, &v) in free.iter().enumerate() {
        v_free[3 * k..3 * k + 3].copy_from_slice(state.velocities[v as usize].as_slice());
    }
    let mut kv = vec![0.0; n];
    system.multiply_detached(&values.stiffness, &v_free, &mut kv);
    let mass = assembly.mass();
    let forces = assembly.forces();
    let mut b = vec![0.0; n];
    for (k, &v) in free.iter().enumerate() {
        let v = v as usize;
        let kv = Vector3::new(kv[3 * k], kv[3 * k + 1], kv[3 * k + 2]);
        let f = forces[v] + state.gravity * mass[v] + state.external[v]
            - state.velocities[v] * (alpha * mass[v])
            - kv * beta;
        let rhs = (f - kv * h) * h;
        b[3 * k..3 * k + 3].copy_from_slice(rhs.as_slice());
    }
    Ok(b)
}

/// Run `work` on this thread while a second one prepares `solver` for `matrix`'s pattern
/// ([`LinearSolver::prepare`]). Whichever thread gets to the preparation first does it:
/// the helper as soon as it runs, or this one once `work` is done, when the helper has
/// not started (no free core) or could not be started (a platform without threads). Its
/// outcome is dropped: a failed preparation is redone by the solve, which reports it.
fn prepared_beside<R>(
    solver: &mut dyn LinearSolver,
    matrix: &SymmetricCsc,
    work: impl FnOnce() -> R,
) -> R {
    // Taking the solver out is the claim: whoever takes it prepares it, unlocked.
    let pending = Mutex::new(Some(solver));
    let prepare = |claimed: Option<&mut dyn LinearSolver>| {
        if let Some(solver) = claimed {
            let _ = solver.prepare(matrix);
        }
    };
    std::thread::scope(|scope| {
        let helper = std::thread::Builder::new()
            .name("incise-analysis".into())
            .spawn_scoped(scope, || {
                prepare(pending.lock().ok().and_then(|mut p| p.take()));
            });
        let done = work();
        prepare(pending.try_lock().ok().and_then(|mut p| p.take()));
        // Joined here: a thread that panicked would make the scope panic if left
        // unjoined.
        if let Ok(helper) = helper {
            let _ = helper.join();
        }
        done
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts its preparations.
    #[derive(Debug, Default)]
    struct Counting {
        prepared: std::sync::atomic::AtomicUsize,
    }

    impl LinearSolver for Counting {
        fn solve(&mut self, _: &SymmetricCsc, _: &[f64], _: &mut [f64]) -> Result<SolveStats> {
            Err(Error::field("solver", "not a solver"))
        }

        fn name(&self) -> &'static str {
            "counting"
        }

        fn prepare(&mut self, _: &SymmetricCsc) -> Result<()> {
            self.prepared
                .fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            Ok(())
        }
    }

    #[test]
    fn the_preparation_beside_the_work_runs_once_whichever_thread_claims_it() {
        let matrix = SymmetricCsc::from_triplets(1, &[(0, 0, 1.0)]).unwrap();
        // Work long enough for the helper to claim it, and work done at once (either).
        for pause_ms in [20u64, 0] {
            let mut solver = Counting::default();
            let done = prepared_beside(&mut solver, &matrix, || {
                std::thread::sleep(std::time::Duration::from_millis(pause_ms));
                7
            });
            assert_eq!(done, 7);
            assert_eq!(solver.prepared.into_inner(), 1);
        }
    }
}
