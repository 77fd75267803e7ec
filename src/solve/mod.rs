//! Linear solvers for the implicit step (METHOD.md §5). Knows sparse matrices and vectors
//! only, never the mesh: Conjugate Gradient, Jacobi-preconditioned CG, symmetric
//! Gauss–Seidel and a direct sparse Cholesky through faer, behind one [`LinearSolver`]
//! trait. Every solve reports its iterations, residual and whether it converged.

mod cg;
mod direct;
mod gauss_seidel;
mod matrix;

pub use cg::ConjugateGradient;
pub use direct::DirectCholesky;
pub use gauss_seidel::SymmetricGaussSeidel;
pub use matrix::SymmetricCsc;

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
    /// Sparse Cholesky (faer), symbolic analysis kept while the pattern is fixed.
    Direct,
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
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            kind: SolverKind::Direct,
            tolerance: 1e-8,
            max_iterations: 2000,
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
        Ok(())
    }

    /// The solver these settings describe.
    pub fn build(&self) -> Result<Box<dyn LinearSolver>> {
        self.validate()?;
        Ok(match self.kind {
            SolverKind::Cg => Box::new(ConjugateGradient::new(
                self.tolerance,
                self.max_iterations,
                false,
            )),
            SolverKind::Pcg => Box::new(ConjugateGradient::new(
                self.tolerance,
                self.max_iterations,
                true,
            )),
            SolverKind::GaussSeidel => Box::new(SymmetricGaussSeidel::new(
                self.tolerance,
                self.max_iterations,
            )),
            SolverKind::Direct => Box::new(DirectCholesky::default()),
        })
    }
}

fn check_sizes(a: &SymmetricCsc, b: &[f64], x: &[f64]) -> Result<()> {
    a.validate()?;
    if b.len() != a.n || x.len() != a.n {
        return Err(Error::field(
            "b",
            format!(
                "matrix of order {} with right-hand side of {} and start of {}",
                a.n,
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
    let mut ax = vec![0.0; a.n];
    a.multiply(x, &mut ax);
    let r: Vec<f64> = b.iter().zip(&ax).map(|(b, ax)| b - ax).collect();
    let nb = norm(b);
    if nb == 0.0 { norm(&r) } else { norm(&r) / nb }
}
