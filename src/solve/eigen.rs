//! The symmetric eigendecomposition the dense routines share, made total: nalgebra's
//! `SymmetricEigen::new` panics on an empty matrix and iterates without bound on one
//! holding a NaN.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::{Error, Result};

/// Sweeps allowed per order before the decomposition is declared failed (the implicit
/// QR iteration converges in a few per eigenvalue; this is a bound, not a tolerance).
const SWEEPS_PER_ORDER: usize = 100;

/// The eigendecomposition of symmetric `m` (its lower triangle is read). Refused, as
/// `what`: an empty matrix, a non-finite entry, no convergence within the bound.
pub(crate) fn symmetric_eigen(
    m: DMatrix<f64>,
    what: &str,
) -> Result<SymmetricEigen<f64, nalgebra::Dyn>> {
    if m.is_empty() || !m.is_square() {
        return Err(Error::field(
            what,
            "an eigendecomposition needs a non-empty square matrix",
        ));
    }
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        return Err(Error::field(
            what,
            format!("entry ({}, {}) is not finite", k % m.nrows(), k / m.nrows()),
        ));
    }
    let bound = SWEEPS_PER_ORDER.saturating_mul(m.nrows()).max(1);
    SymmetricEigen::try_new(m, f64::EPSILON, bound)
        .ok_or_else(|| Error::numerical(what, "the eigendecomposition did not converge"))
}
