//! Conjugate Gradient, plain or with the Jacobi (diagonal) preconditioner.

use super::{LinearSolver, SolveStats, SymmetricCsc, check_sizes, dot, norm};
use crate::Result;

/// (Preconditioned) Conjugate Gradient with a relative-residual stop.
#[derive(Clone, Debug)]
pub struct ConjugateGradient {
    tolerance: f64,
    max_iterations: usize,
    jacobi: bool,
}

impl ConjugateGradient {
    /// CG stopping at `|r| <= tolerance |b|` or after `max_iterations`; `jacobi` turns on
    /// the diagonal preconditioner.
    pub fn new(tolerance: f64, max_iterations: usize, jacobi: bool) -> Self {
        ConjugateGradient {
            tolerance,
            max_iterations,
            jacobi,
        }
    }
}

impl LinearSolver for ConjugateGradient {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_sizes(a, b, x)?;
        let n = a.n;
        let nb = norm(b);
        if nb == 0.0 {
            x.fill(0.0);
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        let inverse_diagonal: Vec<f64> = if self.jacobi {
            a.diagonal()
                .iter()
                .map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 })
                .collect()
        } else {
            vec![1.0; n]
        };
        if x.iter().any(|v| !v.is_finite()) {
            x.fill(0.0);
        }
        let mut ap = vec![0.0; n];
        a.multiply(x, &mut ap);
        let mut r: Vec<f64> = b.iter().zip(&ap).map(|(b, ax)| b - ax).collect();
        let mut z: Vec<f64> = r
            .iter()
            .zip(&inverse_diagonal)
            .map(|(r, d)| r * d)
            .collect();
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut residual = norm(&r) / nb;
        let mut iterations = 0;
        while residual > self.tolerance && iterations < self.max_iterations {
            a.multiply(&p, &mut ap);
            let pap = dot(&p, &ap);
            if !(pap > 0.0) {
                // Not positive definite along p (or breakdown): stop and say so.
                break;
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            for i in 0..n {
                z[i] = r[i] * inverse_diagonal[i];
            }
            let rz_next = dot(&r, &z);
            let beta = rz_next / rz;
            rz = rz_next;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
            iterations += 1;
            residual = norm(&r) / nb;
        }
        Ok(SolveStats {
            iterations,
            residual,
            converged: residual <= self.tolerance && residual.is_finite(),
        })
    }

    fn name(&self) -> &'static str {
        if self.jacobi { "pcg" } else { "cg" }
    }
}
