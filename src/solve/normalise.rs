//! Matrix normalisation (docs/method.md §5, thesis 3.21-3.27), dense and honest about it:
//! each variant is what its name says, the thesis's literal LDLᵀ rebuild is offered under
//! its own name beside the exact power, and none pretends that the normalised system has
//! the physical solution (the caller measures the error against the direct solve).
//!
//! Dense matrix functions cost O(n³) time and n² memory: above [`DENSE_LIMIT`] unknowns
//! they refuse unless forced.

use nalgebra::DMatrix;

use super::eigen::symmetric_eigen;
use serde::{Deserialize, Serialize};

use super::SymmetricCsc;
use crate::{Error, Result};

/// A power this close to 1/2 is the square root (Newton–Schulz applies).
const HALF_POWER: f64 = 1e-15;

/// Newton–Schulz's square root has converged once `|Y² - A| / |A|` is under this.
const NEWTON_SCHULZ_CONVERGED: f64 = 1e-12;

/// Largest order normalised without `force` (a 3,000 x 3,000 eigendecomposition takes
/// seconds and 72 MB here; each step would pay it).
pub const DENSE_LIMIT: usize = 3000;

/// Which normalisation.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum NormalisationKind {
    /// None: the system as assembled.
    #[default]
    None,
    /// ES-CGM as the exact p-th power `Q diag(λ_i^p) Qᵀ` (symmetric eigendecomposition of
    /// the base matrix plus ε I).
    ExactPower,
    /// The thesis's literal rebuild `L (D + ε I)^p Lᵀ` from `M = L D Lᵀ`: D holds pivots,
    /// not eigenvalues, so this is not the matrix power (the report measures how far).
    LdltDiagonal,
    /// AS-CGM: the coupled Newton–Schulz iteration for the square root (p = 1/2 only),
    /// scaled by the Frobenius norm so that it converges, with a convergence check.
    NewtonSchulz,
    /// The log variant the thesis reports crashing: `L log(D + ε I) Lᵀ`. Pivots below 1
    /// give negative logarithms, so the result is usually indefinite; the solve then
    /// fails with a clear error or returns a finite (unphysical) result, never crashes.
    Log,
}

/// Normalisation settings.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NormalisationSettings {
    /// Which normalisation.
    pub kind: NormalisationKind,
    /// The power p (default 1/2, Table 5.4's choice).
    pub p: f64,
    /// Regularisation ε added to the diagonal (default 1e-6, the thesis's).
    pub epsilon: f64,
    /// Newton–Schulz iteration cap (default 30).
    pub iterations: usize,
    /// Apply the function to the covariance form (3.21) of the matrix instead of the
    /// matrix itself.
    pub covariance: bool,
    /// Solve `A^{1/2} y = b`, then `A^{1/2} x = y`: the physical solution through the
    /// normalised matrix (p = 1/2 only).
    pub preserve_solution: bool,
    /// Normalise above [`DENSE_LIMIT`] unknowns anyway.
    pub force: bool,
}

impl Default for NormalisationSettings {
    fn default() -> Self {
        NormalisationSettings {
            kind: NormalisationKind::None,
            p: 0.5,
            epsilon: 1e-6,
            iterations: 30,
            covariance: false,
            preserve_solution: false,
            force: false,
        }
    }
}

impl NormalisationSettings {
    /// Check the fields.
    pub fn validate(&self) -> Result<()> {
        if !(self.p.is_finite() && self.p > 0.0) {
            return Err(Error::field(
                "p",
                format!("must be positive and finite, got {}", self.p),
            ));
        }
        if !(self.epsilon.is_finite() && self.epsilon >= 0.0) {
            return Err(Error::field(
                "epsilon",
                format!("must be non-negative and finite, got {}", self.epsilon),
            ));
        }
        if self.iterations == 0 {
            return Err(Error::field("iterations", "must be at least 1"));
        }
        let half = (self.p - 0.5).abs() < HALF_POWER;
        if self.kind == NormalisationKind::NewtonSchulz && !half {
            return Err(Error::field(
                "p",
                "Newton–Schulz computes the square root: p must be 0.5",
            ));
        }
        if self.preserve_solution && !half {
            return Err(Error::field(
                "preserve_solution",
                "solving with A^{1/2} twice recovers A^{-1} b only for p = 0.5",
            ));
        }
        Ok(())
    }
}

/// The covariance form (3.21): `1/(n-1) Σ_i (a_i - ā)ᵀ (a_i - ā)` over the rows a_i.
pub(crate) fn covariance(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mean = a.row_mean();
    let mut centred = a.clone();
    for mut row in centred.row_iter_mut() {
        row -= &mean;
    }
    centred.transpose() * &centred / ((n.max(2) - 1) as f64)
}

/// `M = L D Lᵀ` without pivoting (the thesis's factorisation); `None` at a zero pivot.
pub(crate) fn ldlt(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, Vec<f64>)> {
    if !m.is_square() {
        return None;
    }
    let n = m.nrows();
    let mut l = DMatrix::<f64>::identity(n, n);
    let mut d = vec![0.0; n];
    for j in 0..n {
        let mut dj = m[(j, j)];
        for k in 0..j {
            dj -= l[(j, k)] * l[(j, k)] * d[k];
        }
        if dj == 0.0 || !dj.is_finite() {
            return None;
        }
        d[j] = dj;
        for i in j + 1..n {
            let mut v = m[(i, j)];
            for k in 0..j {
                v -= l[(i, k)] * l[(j, k)] * d[k];
            }
            l[(i, j)] = v / dj;
        }
    }
    Some((l, d))
}

/// `sqrt(A)` by the coupled Newton–Schulz iteration (3.27) on `A / c`, `c = |A|_F`, so the
/// eigenvalues of `A / c` lie in (0, 1] and `|I - A/c| < 1`. Converged when
/// `|Y² - A/c|_F <= 1e-12 |A/c|_F`; otherwise an error after `iterations`.
pub(crate) fn newton_schulz_sqrt(
    a: &DMatrix<f64>,
    iterations: usize,
) -> Result<(DMatrix<f64>, usize)> {
    if !a.is_square() {
        return Err(Error::field("matrix", "must be square"));
    }
    let n = a.nrows();
    let c = a.norm();
    if !(c > 0.0 && c.is_finite()) {
        return Err(Error::numerical("matrix", "has no finite positive norm"));
    }
    let target = a / c;
    let identity = DMatrix::<f64>::identity(n, n);
    let mut y = target.clone();
    let mut z = identity.clone();
    for k in 1..=iterations {
        let t = (&identity * 3.0 - &z * &y) * 0.5;
        y = &y * &t;
        z = &t * &z;
        let residual = (&y * &y - &target).norm() / target.norm();
        if !residual.is_finite() {
            break;
        }
        if residual <= NEWTON_SCHULZ_CONVERGED {
            return Ok((y * c.sqrt(), k));
        }
    }
    Err(Error::field(
        "normalisation.iterations",
        format!("Newton–Schulz did not converge in {iterations} iterations"),
    ))
}

/// The normalised matrix of `a` (dense).
pub fn normalise(a: &SymmetricCsc, s: &NormalisationSettings) -> Result<DMatrix<f64>> {
    s.validate()?;
    if a.n() > DENSE_LIMIT && !s.force {
        return Err(Error::field(
            "normalisation",
            format!(
                "a dense matrix function of order {} costs O(n³); above {DENSE_LIMIT} set force",
                a.n()
            ),
        ));
    }
    let dense = a.to_dense();
    let base = if s.covariance {
        covariance(&dense)
    } else {
        dense
    };
    let n = base.nrows();
    if n == 0 {
        // Every function of the empty matrix is the empty matrix.
        return Ok(base);
    }
    let regularised = &base + DMatrix::<f64>::identity(n, n) * s.epsilon;
    match s.kind {
        NormalisationKind::None => Ok(base),
        NormalisationKind::ExactPower => {
            let eigen = symmetric_eigen(regularised, "normalisation")?;
            if let Some(l) = eigen.eigenvalues.iter().find(|l| !(**l > 0.0)) {
                return Err(Error::field(
                    "normalisation",
                    format!("the matrix has eigenvalue {l:e}: its power is not real"),
                ));
            }
            let powered = eigen.eigenvalues.map(|l| l.powf(s.p));
            Ok(&eigen.eigenvectors
                * DMatrix::from_diagonal(&powered)
                * eigen.eigenvectors.transpose())
        }
        NormalisationKind::LdltDiagonal | NormalisationKind::Log => {
            let (l, d) = ldlt(&base)
                .ok_or_else(|| Error::field("normalisation", "LDLᵀ met a zero pivot"))?;
            let f: Vec<f64> = d
                .iter()
                .map(|&di| {
                    let v = di + s.epsilon;
                    if s.kind == NormalisationKind::Log {
                        v.ln()
                    } else {
                        v.powf(s.p)
                    }
                })
                .collect();
            if let Some(i) = f.iter().position(|v| !v.is_finite()) {
                return Err(Error::field(
                    "normalisation",
                    format!(
                        "pivot {i} ({:e}) has no real {}",
                        d[i],
                        if s.kind == NormalisationKind::Log {
                            "logarithm"
                        } else {
                            "power"
                        }
                    ),
                ));
            }
            Ok(&l * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(f)) * l.transpose())
        }
        NormalisationKind::NewtonSchulz => {
            newton_schulz_sqrt(&regularised, s.iterations).map(|(m, _)| m)
        }
    }
}
