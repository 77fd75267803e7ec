//! Direct sparse Cholesky through faer. The symbolic analysis (ordering, elimination
//! tree, supernodes) depends on the pattern only: it is kept while the pattern is
//! unchanged and redone after a cut. A system of full 3 x 3 vertex blocks, which every
//! step builds, is analysed on its vertex graph ([`super::blocked`]); any other matrix by
//! faer on its unknowns. The supernodal factorisation is used either way: faer's
//! automatic choice picks the simplicial one for some cut sheets, whose numeric
//! factorisation measured twice as slow here (docs/performance.md).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::supernodal::{
    SupernodalLltRef, factorize_supernodal_numeric_llt, factorize_supernodal_numeric_llt_scratch,
};
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Par, Side};

use super::blocked::{BlockedAnalysis, analyse_blocked};
use super::{
    LinearSolver, SolveStats, SymmetricCsc, check_sizes, check_vectors, relative_residual,
};
use crate::reuse::{emptied, resized};
use crate::{Error, Result};

/// The symbolic factorisation of one pattern, by whichever path analysed it.
enum Symbolic {
    /// faer's own analysis of the unknowns (AMD on them), for a matrix not made of full
    /// vertex blocks.
    Unknowns {
        symbolic: SymbolicCholesky<usize>,
        /// The analysed pattern as faer reads it.
        pattern: SymbolicSparseColMat<usize>,
    },
    /// The analysis on the vertex graph, with the permuted matrix it factorises.
    Blocked {
        analysis: BlockedAnalysis,
        /// The entries of the permuted lower triangle, gathered anew every solve.
        permuted: Vec<f64>,
    },
}

struct Analysis {
    version: u64,
    /// The analysed pattern, to tell whether a later matrix still has it.
    col_ptr: Vec<usize>,
    rows: Vec<usize>,
    symbolic: Symbolic,
    factor: Vec<f64>,
    /// faer's working memory, with the request it was allocated for.
    scratch: (MemBuffer, StackReq),
}

/// The tables of a replaced analysis, whose memory the next one refills.
#[derive(Default)]
struct Recycled {
    col_ptr: Vec<usize>,
    rows: Vec<usize>,
    factor: Vec<f64>,
    permuted: Vec<f64>,
    scratch: Option<(MemBuffer, StackReq)>,
}

impl From<Analysis> for Recycled {
    fn from(a: Analysis) -> Recycled {
        let permuted = match a.symbolic {
            Symbolic::Blocked { permuted, .. } => permuted,
            Symbolic::Unknowns { .. } => Vec::new(),
        };
        Recycled {
            col_ptr: a.col_ptr,
            rows: a.rows,
            factor: a.factor,
            permuted,
            scratch: Some(a.scratch),
        }
    }
}

impl std::fmt::Debug for Analysis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Analysis")
            .field("version", &self.version)
            .field("order", &(self.col_ptr.len() - 1))
            .field(
                "vertex_blocks",
                &matches!(self.symbolic, Symbolic::Blocked { .. }),
            )
            .field("factor_entries", &self.factor.len())
            .finish()
    }
}

/// Sparse LLᵀ with a cached symbolic factorisation.
#[derive(Debug, Default)]
pub struct DirectCholesky {
    analysis: Option<Analysis>,
    analyses: usize,
}

impl DirectCholesky {
    /// How many symbolic analyses have run (one per pattern).
    pub fn analyses(&self) -> usize {
        self.analyses
    }

    /// Entries of the Cholesky factor of the last analysed pattern (`None` before the
    /// first solve): what the numeric factorisation of every solve works through.
    pub fn factor_entries(&self) -> Option<usize> {
        self.analysis.as_ref().map(|a| a.factor.len())
    }

    fn analyse(&mut self, a: &SymmetricCsc) -> Result<()> {
        let par = Par::Seq;
        let (mut symbolic, factor_len, scratch) = match analyse_blocked(a)? {
            Some(analysis) => {
                let scratch = factorize_supernodal_numeric_llt_scratch::<usize, f64>(
                    &analysis.symbolic,
                    par,
                    Default::default(),
                )
                .or(analysis.symbolic.solve_in_place_scratch::<f64>(1, par));
                let len = analysis.symbolic.len_val();
                let permuted = Vec::new();
                (Symbolic::Blocked { analysis, permuted }, len, scratch)
            }
            None => {
                let pattern = SymbolicSparseColMat::new_checked(
                    a.n,
                    a.n,
                    a.col_ptr.clone(),
                    None,
                    a.rows.clone(),
                );
                let params = CholeskySymbolicParams {
                    supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                    ..Default::default()
                };
                let symbolic = factorize_symbolic_cholesky(
                    pattern.as_ref(),
                    Side::Upper,
                    SymmetricOrdering::Amd,
                    params,
                )
                .map_err(|e| {
                    Error::numerical("system", format!("symbolic analysis failed: {e:?}"))
                })?;
                let scratch = symbolic
                    .factorize_numeric_llt_scratch::<f64>(par, Default::default())
                    .or(symbolic.solve_in_place_scratch::<f64>(1, par));
                let len = symbolic.len_val();
                (Symbolic::Unknowns { symbolic, pattern }, len, scratch)
            }
        };
        // The replaced analysis lends its tables' memory to the new one (crate::reuse),
        // once the new one has succeeded (a failed analysis keeps the old).
        let mut recycled = self.analysis.take().map(Recycled::from).unwrap_or_default();
        if let Symbolic::Blocked { analysis, permuted } = &mut symbolic {
            *permuted = std::mem::take(&mut recycled.permuted);
            emptied(permuted, analysis.gather.len());
        }
        let scratch_req = scratch;
        let scratch = match recycled.scratch {
            Some((buffer, req))
                if req.size_bytes() >= scratch_req.size_bytes()
                    && req.align_bytes() >= scratch_req.align_bytes() =>
            {
                (buffer, req)
            }
            _ => (
                MemBuffer::try_new(scratch_req).map_err(|_| {
                    Error::numerical("system", "out of memory for the factorisation")
                })?,
                scratch_req,
            ),
        };
        let mut col_ptr = recycled.col_ptr;
        emptied(&mut col_ptr, a.col_ptr.len());
        col_ptr.extend_from_slice(&a.col_ptr);
        let mut rows = recycled.rows;
        emptied(&mut rows, a.rows.len());
        rows.extend_from_slice(&a.rows);
        // faer clears the factor itself before each factorisation.
        let mut factor = recycled.factor;
        resized(&mut factor, factor_len, 0.0);
        self.analysis = Some(Analysis {
            version: a.pattern_version,
            col_ptr,
            rows,
            symbolic,
            factor,
            scratch,
        });
        self.analyses += 1;
        Ok(())
    }
}

impl DirectCholesky {
    /// Whether the kept analysis is of `a`'s pattern. Kept for a pattern equal to the one
    /// analysed, not merely of the same version: the fields are public, and a pattern
    /// changed under an unchanged version made faer's numeric factorisation panic on the
    /// value count (fuzz). Equal to an analysed pattern means valid too, so a kept
    /// analysis skips the structural validation (a compare of the two index tables costs
    /// less).
    fn keeps_analysis_of(&self, a: &SymmetricCsc) -> bool {
        self.analysed(a) && a.values.len() == a.rows.len()
    }

    /// Whether the kept analysis is of `a`'s pattern, whatever `a`'s values.
    fn analysed(&self, a: &SymmetricCsc) -> bool {
        self.analysis.as_ref().is_some_and(|s| {
            s.version == a.pattern_version
                // The order too: it is a field of its own (fuzz: an order changed under an
                // unchanged pattern indexed past the right-hand side).
                && a.col_ptr.len() == a.n + 1
                && s.col_ptr == a.col_ptr
                && s.rows == a.rows
        })
    }
}

impl LinearSolver for DirectCholesky {
    fn needs_preparing(&self, a: &SymmetricCsc) -> bool {
        a.n > 0 && !self.analysed(a)
    }

    fn prepare(&mut self, a: &SymmetricCsc) -> Result<()> {
        if !self.needs_preparing(a) {
            return Ok(());
        }
        a.validate_pattern()?;
        self.analyse(a)
    }

    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        let kept = self.keeps_analysis_of(a);
        if kept {
            check_vectors(a, b, x)?;
        } else {
            check_sizes(a, b, x)?;
        }
        if a.n == 0 {
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        if !kept {
            self.analyse(a)?;
        }
        let Some(s) = self.analysis.as_mut() else {
            return Err(Error::field("system", "no symbolic analysis"));
        };
        let not_definite = |e: &dyn std::fmt::Debug| {
            Error::numerical(
                "system",
                format!("the system matrix is not positive definite: {e:?}"),
            )
        };
        let par = Par::Seq;
        let stack = MemStack::new(&mut s.scratch.0);
        match &mut s.symbolic {
            Symbolic::Unknowns { symbolic, pattern } => {
                let matrix = SparseColMatRef::new(pattern.as_ref(), &a.values);
                symbolic
                    .factorize_numeric_llt::<f64>(
                        &mut s.factor,
                        matrix,
                        Side::Upper,
                        Default::default(),
                        par,
                        stack,
                        Default::default(),
                    )
                    .map_err(|e| not_definite(&e))?;
                let mut rhs = faer::Mat::from_fn(a.n, 1, |i, _| b[i]);
                LltRef::new(symbolic, &s.factor).solve_in_place_with_conj(
                    Conj::No,
                    rhs.as_mut(),
                    par,
                    stack,
                );
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi = rhs[(i, 0)];
                }
            }
            Symbolic::Blocked { analysis, permuted } => {
                permuted.clear();
                permuted.extend(analysis.gather.iter().map(|&k| a.values[k]));
                let matrix = SparseColMatRef::new(analysis.lower.as_ref(), permuted);
                factorize_supernodal_numeric_llt::<usize, f64>(
                    &mut s.factor,
                    matrix,
                    Default::default(),
                    &analysis.symbolic,
                    par,
                    stack,
                    Default::default(),
                )
                .map_err(|e| not_definite(&e))?;
                let mut rhs = faer::Mat::from_fn(a.n, 1, |i, _| b[analysis.forward[i]]);
                SupernodalLltRef::<usize, f64>::new(&analysis.symbolic, &s.factor)
                    .solve_in_place_with_conj(Conj::No, rhs.as_mut(), par, stack);
                for (xi, &k) in x.iter_mut().zip(&analysis.inverse) {
                    *xi = rhs[(k, 0)];
                }
            }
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
