//! Direct sparse Cholesky through faer. The symbolic analysis (ordering and elimination
//! tree) depends on the pattern only: it is kept while the pattern version is unchanged
//! and redone after a cut.

use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};

use super::{LinearSolver, SolveStats, SymmetricCsc, check_sizes, relative_residual};
use crate::{Error, Result};

/// Sparse LLᵀ with a cached symbolic factorisation.
#[derive(Debug, Default)]
pub struct DirectCholesky {
    symbolic: Option<(u64, usize, SymbolicSparseColMat<usize>, SymbolicLlt<usize>)>,
    analyses: usize,
}

impl DirectCholesky {
    /// How many symbolic analyses have run (one per pattern).
    pub fn analyses(&self) -> usize {
        self.analyses
    }
}

impl LinearSolver for DirectCholesky {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_sizes(a, b, x)?;
        if a.n == 0 {
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        let stale = self
            .symbolic
            .as_ref()
            .is_none_or(|(v, n, _, _)| *v != a.pattern_version || *n != a.n);
        if stale {
            let pattern = SymbolicSparseColMat::new_checked(
                a.n,
                a.n,
                a.col_ptr.clone(),
                None,
                a.rows.clone(),
            );
            let llt = SymbolicLlt::try_new(pattern.as_ref(), Side::Upper)
                .map_err(|e| Error::field("system", format!("symbolic analysis failed: {e:?}")))?;
            self.symbolic = Some((a.pattern_version, a.n, pattern, llt));
            self.analyses += 1;
        }
        let (_, _, pattern, symbolic) = self.symbolic.as_ref().expect("set above");
        let matrix = SparseColMatRef::new(pattern.as_ref(), &a.values);
        let llt =
            Llt::try_new_with_symbolic(symbolic.clone(), matrix, Side::Upper).map_err(|e| {
                Error::field(
                    "system",
                    format!("the system matrix is not positive definite: {e}"),
                )
            })?;
        let mut rhs = faer::Mat::from_fn(a.n, 1, |i, _| b[i]);
        llt.solve_in_place(rhs.as_mut());
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = rhs[(i, 0)];
        }
        let residual = relative_residual(a, b, x);
        Ok(SolveStats {
            iterations: 0,
            residual,
            converged: residual.is_finite(),
        })
    }

    fn name(&self) -> &'static str {
        "direct"
    }
}
