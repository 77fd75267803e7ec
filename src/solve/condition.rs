//! Condition number estimates: Lanczos through Conjugate Gradient's own coefficients
//! (Golub & Van Loan, §10.2.6). k CG steps on `A x = b` define the k x k tridiagonal
//! Lanczos matrix T with `T_jj = 1/α_j + β_{j-1}/α_{j-1}` and
//! `T_{j,j+1} = √β_j / α_j`; its extreme eigenvalues (Ritz values) approach A's extreme
//! eigenvalues from inside, so the estimate is a lower bound that tightens with k.

use nalgebra::DMatrix;

use super::eigen::symmetric_eigen;
use serde::{Deserialize, Serialize};

use super::{SymmetricCsc, dot, norm};
use crate::{Error, Result};

/// The Lanczos run stops once the residual is this small against the right-hand side:
/// the Krylov space is exhausted, further coefficients would be rounding.
const LANCZOS_BREAKDOWN: f64 = 1e-12;

/// Matrices above this order are not estimated (each iteration is one product, but the
/// estimate is a report, not a step: it must stay cheap next to the run).
pub const CONDITION_ESTIMATE_LIMIT: usize = 500_000;

/// The estimate.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionEstimate {
    /// Smallest Ritz value.
    pub lambda_min: f64,
    /// Largest Ritz value.
    pub lambda_max: f64,
    /// `lambda_max / lambda_min`.
    pub condition_number: f64,
    /// Lanczos (CG) steps taken.
    pub iterations: usize,
}

/// Estimate the condition number of symmetric positive definite `a` with up to
/// `max_iterations` Lanczos steps (stopping early when CG's residual falls below 1e-12,
/// when the Krylov space is exhausted).
pub fn estimate_condition(a: &SymmetricCsc, max_iterations: usize) -> Result<ConditionEstimate> {
    let n = a.n();
    if n == 0 {
        return Err(Error::field("matrix", "is empty"));
    }
    if max_iterations == 0 {
        return Err(Error::field(
            "max_iterations",
            "must be at least 1 (no Lanczos step, no estimate)",
        ));
    }
    if n > CONDITION_ESTIMATE_LIMIT {
        return Err(Error::field(
            "matrix",
            format!("order {n} is above the estimate's limit {CONDITION_ESTIMATE_LIMIT}"),
        ));
    }
    // A fixed, non-special start vector (a linear congruential sequence): the estimate is
    // reproducible and the start has components along every eigenvector in practice.
    let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
    let b: Vec<f64> = (0..n)
        .map(|_| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect();
    let nb = norm(&b);
    let mut x = vec![0.0; n];
    let mut r = b.clone();
    let mut p = r.clone();
    let mut ap = vec![0.0; n];
    let mut rr = dot(&r, &r);
    let mut alphas = Vec::new();
    let mut betas = Vec::new();
    for _ in 0..max_iterations.min(n) {
        a.multiply(&p, &mut ap);
        let pap = dot(&p, &ap);
        if !(pap > 0.0) {
            return Err(Error::field(
                "matrix",
                "is not positive definite (CG found a direction of non-positive curvature)",
            ));
        }
        let alpha = rr / pap;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        let rr_next = dot(&r, &r);
        let beta = rr_next / rr;
        alphas.push(alpha);
        betas.push(beta);
        rr = rr_next;
        if rr.sqrt() <= LANCZOS_BREAKDOWN * nb {
            break;
        }
        for i in 0..n {
            p[i] = r[i] + beta * p[i];
        }
    }
    let k = alphas.len();
    let mut t = DMatrix::<f64>::zeros(k, k);
    for j in 0..k {
        t[(j, j)] = 1.0 / alphas[j]
            + if j > 0 {
                betas[j - 1] / alphas[j - 1]
            } else {
                0.0
            };
        if j + 1 < k {
            let off = betas[j].sqrt() / alphas[j];
            t[(j, j + 1)] = off;
            t[(j + 1, j)] = off;
        }
    }
    let eigen = symmetric_eigen(t, "matrix")?;
    let lambda_min = eigen
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let lambda_max = eigen
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if !(lambda_min > 0.0 && lambda_max.is_finite()) {
        return Err(Error::numerical("matrix", "is not positive definite"));
    }
    Ok(ConditionEstimate {
        lambda_min,
        lambda_max,
        condition_number: lambda_max / lambda_min,
        iterations: k,
    })
}
