//! Conjugate Gradient, plain, with the Jacobi (diagonal) preconditioner, or with the
//! symmetric Gauss–Seidel preconditioner (the thesis's "pre-conditioned Gauss–Seidel",
//! §5.6, read as SGS-preconditioned CG: `M = (D + L) D⁻¹ (D + U)`, symmetric positive
//! definite when A is, so CG stays CG).

use super::{LinearSolver, SolveStats, SymmetricCsc, check_vectors, dot, norm};
use crate::Result;

/// CG's preconditioner.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Preconditioner {
    /// None.
    Identity,
    /// The diagonal.
    Jacobi,
    /// One symmetric Gauss–Seidel sweep.
    SymmetricGaussSeidel,
}

/// (Preconditioned) Conjugate Gradient with a relative-residual stop.
#[derive(Clone, Debug)]
pub struct ConjugateGradient {
    tolerance: f64,
    max_iterations: usize,
    preconditioner: Preconditioner,
}

impl ConjugateGradient {
    /// CG stopping at `|r| <= tolerance |b|` or after `max_iterations`.
    pub fn new(tolerance: f64, max_iterations: usize, preconditioner: Preconditioner) -> Self {
        ConjugateGradient {
            tolerance,
            max_iterations,
            preconditioner,
        }
    }
}

/// `z = M⁻¹ r` for the symmetric Gauss–Seidel preconditioner: `(D + L) y = r`, then
/// `(D + U) z = D y` (column i is row i: both triangles are stored).
fn sgs_apply(a: &SymmetricCsc, diagonal: &[f64], r: &[f64], z: &mut [f64]) {
    let n = a.n();
    for i in 0..n {
        let mut v = r[i];
        for k in a.col_ptr()[i]..a.col_ptr()[i + 1] {
            let j = a.rows()[k];
            if j < i {
                v -= a.values()[k] * z[j];
            }
        }
        z[i] = if diagonal[i] != 0.0 {
            v / diagonal[i]
        } else {
            v
        };
    }
    for i in (0..n).rev() {
        let mut v = 0.0;
        for k in a.col_ptr()[i]..a.col_ptr()[i + 1] {
            let j = a.rows()[k];
            if j > i {
                v += a.values()[k] * z[j];
            }
        }
        if diagonal[i] != 0.0 {
            z[i] -= v / diagonal[i];
        }
    }
}

impl LinearSolver for ConjugateGradient {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_vectors(a, b, x)?;
        let n = a.n();
        let nb = norm(b);
        if nb == 0.0 {
            x.fill(0.0);
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        let diagonal = a.diagonal();
        let inverse_diagonal: Vec<f64> = match self.preconditioner {
            Preconditioner::Jacobi => diagonal
                .iter()
                .map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 })
                .collect(),
            _ => vec![1.0; n],
        };
        let precondition = |r: &[f64], z: &mut [f64]| match self.preconditioner {
            Preconditioner::SymmetricGaussSeidel => sgs_apply(a, &diagonal, r, z),
            _ => {
                for i in 0..n {
                    z[i] = r[i] * inverse_diagonal[i];
                }
            }
        };
        if x.iter().any(|v| !v.is_finite()) {
            x.fill(0.0);
        }
        let mut ap = vec![0.0; n];
        a.multiply(x, &mut ap);
        let mut r: Vec<f64> = b.iter().zip(&ap).map(|(b, ax)| b - ax).collect();
        let mut z = vec![0.0; n];
        precondition(&r, &mut z);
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
            precondition(&r, &mut z);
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
        match self.preconditioner {
            Preconditioner::Identity => "cg",
            Preconditioner::Jacobi => "pcg",
            Preconditioner::SymmetricGaussSeidel => "gauss_seidel_pcg",
        }
    }
}
