//! Symmetric Gauss–Seidel: a forward then a backward sweep per iteration (so the
//! iteration is symmetric, as the thesis's preconditioned variant of §5.6 needs).

use super::{LinearSolver, SolveStats, SymmetricCsc, check_vectors, norm, relative_residual};
use crate::Result;

/// Symmetric Gauss–Seidel iteration with a relative-residual stop.
#[derive(Clone, Debug)]
pub struct SymmetricGaussSeidel {
    tolerance: f64,
    max_iterations: usize,
}

impl SymmetricGaussSeidel {
    /// Sweeps until `|r| <= tolerance |b|` or `max_iterations` double sweeps.
    pub fn new(tolerance: f64, max_iterations: usize) -> Self {
        SymmetricGaussSeidel {
            tolerance,
            max_iterations,
        }
    }
}

fn relax(a: &SymmetricCsc, b: &[f64], x: &mut [f64], i: usize) {
    // Column i is row i (both triangles are stored).
    let mut sum = b[i];
    let mut diagonal = 0.0;
    for k in a.col_ptr()[i]..a.col_ptr()[i + 1] {
        let j = a.rows()[k];
        if j == i {
            diagonal = a.values()[k];
        } else {
            sum -= a.values()[k] * x[j];
        }
    }
    if diagonal != 0.0 {
        x[i] = sum / diagonal;
    }
}

impl LinearSolver for SymmetricGaussSeidel {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_vectors(a, b, x)?;
        if norm(b) == 0.0 {
            x.fill(0.0);
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        if x.iter().any(|v| !v.is_finite()) {
            x.fill(0.0);
        }
        let mut residual = relative_residual(a, b, x);
        let mut iterations = 0;
        while residual > self.tolerance && iterations < self.max_iterations {
            for i in 0..a.n() {
                relax(a, b, x, i);
            }
            for i in (0..a.n()).rev() {
                relax(a, b, x, i);
            }
            iterations += 1;
            // The residual costs one product: check it every few sweeps only.
            if iterations % 4 == 0 || iterations == self.max_iterations {
                residual = relative_residual(a, b, x);
                if !residual.is_finite() {
                    break;
                }
            }
        }
        Ok(SolveStats {
            iterations,
            residual,
            converged: residual <= self.tolerance,
        })
    }

    fn name(&self) -> &'static str {
        "gauss_seidel"
    }
}
