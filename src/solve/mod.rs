//! Linear solvers for the implicit step (docs/method.md §5). Knows sparse matrices and vectors
//! only, never the mesh: Conjugate Gradient, Jacobi-preconditioned CG, symmetric
//! Gauss–Seidel and a direct sparse Cholesky through faer, behind one [`LinearSolver`]
//! trait. Every solve reports its iterations, residual and whether it converged.

mod blocked;
mod cg;
mod condition;
mod direct;
mod eigen;
mod gauss_seidel;
mod matrix;
mod normalise;

pub use cg::{ConjugateGradient, Preconditioner};
pub use condition::{CONDITION_ESTIMATE_LIMIT, ConditionEstimate, estimate_condition};
pub use direct::{CholeskySymbolic, DirectCholesky};
pub use gauss_seidel::SymmetricGaussSeidel;
pub use matrix::{SparsityPattern, SymmetricCsc};
pub use normalise::{DENSE_LIMIT, NormalisationKind, NormalisationSettings, normalise};

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// How a solve went.
#[derive(Copy, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SolveStats {
    /// Iterations (0 for the direct solver).
    pub iterations: usize,
    /// Final relative residual |b - A x| / |b| (0 for b = 0).
    pub residual: f64,
    /// Whether the tolerance was reached.
    pub converged: bool,
}

/// A solver of `A x = b` for symmetric positive definite `A`.
pub trait LinearSolver: std::fmt::Debug + Send {
    /// Solve, starting from the `x` given (a warm start) and overwriting it. An `Err` for
    /// input it cannot handle (wrong sizes, a matrix that is not positive definite for
    /// the direct solver); non-convergence of an iterative method is not an error: it is
    /// reported in [`SolveStats::converged`].
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats>;

    /// A short name for reports.
    fn name(&self) -> &'static str;

    /// Whether [`LinearSolver::prepare`] would do work for matrices of `a`'s pattern:
    /// true for the direct solver when it has not analysed that pattern. A step asks
    /// this after a cut to decide whether to analyse beside its element pass.
    fn needs_preparing(&self, a: &SymmetricCsc) -> bool {
        let _ = a;
        false
    }

    /// Do now, for `a`'s pattern, the work a first solve with it would do before reading
    /// the values (the direct solver's symbolic analysis); `a`'s values are not read, and
    /// may be absent (the step fills them meanwhile). An `Err` for a pattern the solver
    /// cannot handle, which leaves it as it was.
    fn prepare(&mut self, a: &SymmetricCsc) -> Result<()> {
        let _ = a;
        Ok(())
    }
}

/// Which solver.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// Conjugate Gradient.
    Cg,
    /// Jacobi-preconditioned Conjugate Gradient.
    Pcg,
    /// Symmetric Gauss–Seidel sweeps.
    GaussSeidel,
    /// CG preconditioned by a symmetric Gauss–Seidel sweep (the thesis's "pre-conditioned
    /// Gauss–Seidel", §5.6; an extension of the scene contract).
    GaussSeidelPcg,
    /// Sparse Cholesky (faer), symbolic analysis kept while the pattern is fixed.
    Direct,
    /// The library's default method: the fastest measured at the default tolerance on
    /// the thesis's sheet, which is the direct solve (docs/speed-vs-error.md sweeps every
    /// solver's tolerance; no iterative one reaches 1e-6 in a direct solve's time).
    Default,
}

/// Solver settings.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Which solver.
    pub kind: SolverKind,
    /// Relative residual to reach (iterative solvers).
    pub tolerance: f64,
    /// Iteration cap (iterative solvers).
    pub max_iterations: usize,
    /// Optional matrix normalisation (dense; small systems only).
    pub normalisation: NormalisationSettings,
    /// Let the first step after a cut (or a change of pins) run the direct solver's
    /// symbolic analysis of the new pattern on a second thread, beside its element pass
    /// (default true), for a system of 100,000 stored entries or more (about a 45 x 45
    /// sheet; below, the thread costs what it hides). The thread lives for that step
    /// only; the results are the same bit for bit either way. False keeps every step on
    /// the caller's thread; where no thread can be started, the step runs it there
    /// anyway.
    pub background_analysis: bool,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            kind: SolverKind::Direct,
            tolerance: 1e-8,
            max_iterations: 2000,
            normalisation: NormalisationSettings::default(),
            background_analysis: true,
        }
    }
}

impl SolverSettings {
    /// Check the fields.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::field(
                "tolerance",
                format!("must lie in (0, 1), got {}", self.tolerance),
            ));
        }
        if self.max_iterations == 0 {
            return Err(Error::field("max_iterations", "must be at least 1"));
        }
        self.normalisation
            .validate()
            .map_err(|e| e.within("normalisation"))
    }

    /// The solver these settings describe.
    pub fn build(&self) -> Result<Box<dyn LinearSolver>> {
        self.validate()?;
        let inner = self.build_plain();
        Ok(if self.normalisation.kind == NormalisationKind::None {
            inner
        } else {
            Box::new(NormalisedSolver {
                settings: self.normalisation,
                inner,
            })
        })
    }

    fn build_plain(&self) -> Box<dyn LinearSolver> {
        match self.kind {
            SolverKind::Cg => Box::new(ConjugateGradient::new(
                self.tolerance,
                self.max_iterations,
                Preconditioner::Identity,
            )),
            SolverKind::Pcg => Box::new(ConjugateGradient::new(
                self.tolerance,
                self.max_iterations,
                Preconditioner::Jacobi,
            )),
            SolverKind::GaussSeidelPcg => Box::new(ConjugateGradient::new(
                self.tolerance,
                self.max_iterations,
                Preconditioner::SymmetricGaussSeidel,
            )),
            SolverKind::GaussSeidel => Box::new(SymmetricGaussSeidel::new(
                self.tolerance,
                self.max_iterations,
            )),
            SolverKind::Direct | SolverKind::Default => Box::new(DirectCholesky::default()),
        }
    }
}

/// A solver that normalises the matrix first (dense) and solves the normalised system
/// with the inner solver; with `preserve_solution`, twice, recovering `A⁻¹ b`.
#[derive(Debug)]
pub struct NormalisedSolver {
    settings: NormalisationSettings,
    inner: Box<dyn LinearSolver>,
}

impl LinearSolver for NormalisedSolver {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_vectors(a, b, x)?;
        let dense = normalise(a, &self.settings)?;
        // Every normalised matrix gets a pattern of its own: a direct inner solver
        // re-analyses it (its zeros need not match the last one's).
        let normalised = SymmetricCsc::from_dense(&dense);
        let first = self.inner.solve(&normalised, b, x)?;
        if !self.settings.preserve_solution {
            return Ok(first);
        }
        let y = x.to_vec();
        let second = self.inner.solve(&normalised, &y, x)?;
        Ok(SolveStats {
            iterations: first.iterations + second.iterations,
            residual: relative_residual(a, b, x),
            converged: first.converged && second.converged,
        })
    }

    fn name(&self) -> &'static str {
        "normalised"
    }
}

/// Refuse a right-hand side or start of the wrong length, and a right-hand side that is
/// not finite (the matrix is valid by construction).
fn check_vectors(a: &SymmetricCsc, b: &[f64], x: &[f64]) -> Result<()> {
    if b.len() != a.n() || x.len() != a.n() {
        return Err(Error::field(
            "b",
            format!(
                "matrix of order {} with right-hand side of {} and start of {}",
                a.n(),
                b.len(),
                x.len()
            ),
        ));
    }
    if let Some(i) = b.iter().position(|v| !v.is_finite()) {
        return Err(Error::field(
            format!("b[{i}]"),
            "the right-hand side is not finite",
        ));
    }
    Ok(())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Relative residual |b - A x| / |b|.
pub fn relative_residual(a: &SymmetricCsc, b: &[f64], x: &[f64]) -> f64 {
    let mut ax = vec![0.0; a.n()];
    a.multiply(x, &mut ax);
    let r: Vec<f64> = b.iter().zip(&ax).map(|(b, ax)| b - ax).collect();
    let nb = norm(b);
    if nb == 0.0 { norm(&r) } else { norm(&r) / nb }
}
