//! Direct sparse Cholesky through faer, in its two phases. The symbolic analysis
//! (ordering, elimination tree, supernodes) depends on the pattern only: a
//! [`CholeskySymbolic`] made once per [`SparsityPattern`], on any thread, and kept while
//! the matrices solved share that pattern (the same `Arc`, as faer shares its own
//! symbolic factorisations). The numeric factorisation runs every solve. A system of full
//! 3 x 3 vertex blocks, which every step builds, is analysed on its vertex graph
//! ([`super::blocked`]); any other pattern by faer on its unknowns. The supernodal
//! factorisation is used either way: faer's automatic choice picks the simplicial one
//! for some cut sheets, whose numeric factorisation measured twice as slow here
//! (docs/performance.md).

use std::sync::Arc;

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
    LinearSolver, SolveStats, SparsityPattern, SymmetricCsc, check_vectors, relative_residual,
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
    /// The analysis on the vertex graph.
    Blocked(BlockedAnalysis),
}

/// The symbolic Cholesky analysis of one [`SparsityPattern`]: the fill-reducing
/// ordering, the elimination tree and the supernodes, everything the factorisation of a
/// matrix of that pattern needs before it reads a value. Made by
/// [`CholeskySymbolic::analyse`] (on any thread: it is `Send`) and handed to a
/// [`DirectCholesky`] with [`DirectCholesky::set_symbolic`], or made by the solver itself
/// on the first solve of a pattern.
pub struct CholeskySymbolic {
    /// The analysed pattern: a matrix is of it when it shares this `Arc`.
    pattern: Arc<SparsityPattern>,
    symbolic: Symbolic,
    /// Entries of the Cholesky factor.
    factor_len: usize,
    /// faer's working memory for a factorisation and a solve.
    scratch: StackReq,
}

impl std::fmt::Debug for CholeskySymbolic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CholeskySymbolic")
            .field("order", &self.pattern.order())
            .field(
                "vertex_blocks",
                &matches!(self.symbolic, Symbolic::Blocked(_)),
            )
            .field("factor_entries", &self.factor_len)
            .finish()
    }
}

impl CholeskySymbolic {
    /// Analyse `pattern`. Refused (a numerical error) when faer's analysis fails or its
    /// working memory cannot be had.
    pub fn analyse(pattern: &Arc<SparsityPattern>) -> Result<CholeskySymbolic> {
        let par = Par::Seq;
        let (symbolic, factor_len, scratch) = match analyse_blocked(pattern)? {
            Some(analysis) => {
                let scratch = factorize_supernodal_numeric_llt_scratch::<usize, f64>(
                    &analysis.symbolic,
                    par,
                    Default::default(),
                )
                .or(analysis.symbolic.solve_in_place_scratch::<f64>(1, par));
                let len = analysis.symbolic.len_val();
                (Symbolic::Blocked(analysis), len, scratch)
            }
            None => {
                let n = pattern.order();
                let faer_pattern = SymbolicSparseColMat::new_checked(
                    n,
                    n,
                    pattern.col_ptr().to_vec(),
                    None,
                    pattern.rows().to_vec(),
                );
                let params = CholeskySymbolicParams {
                    supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                    ..Default::default()
                };
                let symbolic = factorize_symbolic_cholesky(
                    faer_pattern.as_ref(),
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
                let symbolic = Symbolic::Unknowns {
                    symbolic,
                    pattern: faer_pattern,
                };
                (symbolic, len, scratch)
            }
        };
        Ok(CholeskySymbolic {
            pattern: Arc::clone(pattern),
            symbolic,
            factor_len,
            scratch,
        })
    }

    /// Whether `a` is of the analysed pattern (shares its `Arc`).
    pub fn is_of(&self, a: &SymmetricCsc) -> bool {
        Arc::ptr_eq(&self.pattern, a.pattern())
    }

    /// The analysed pattern.
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }

    /// Entries of the Cholesky factor: what every numeric factorisation works through.
    pub fn factor_entries(&self) -> usize {
        self.factor_len
    }
}

/// A kept symbolic analysis with the memory its factorisations fill.
struct Factorisation {
    symbolic: CholeskySymbolic,
    /// The Cholesky factor's values.
    factor: Vec<f64>,
    /// The entries of the permuted lower triangle (the vertex-graph path), gathered anew
    /// every solve.
    permuted: Vec<f64>,
    /// faer's working memory, with the request it was allocated for.
    scratch: (MemBuffer, StackReq),
    /// The right-hand side in the factor's order, solved in place.
    rhs: Vec<f64>,
    /// Whether `factor` holds the factor of the last matrix factorised.
    factored: bool,
}

/// Sparse LLᵀ: a kept [`CholeskySymbolic`] and a numeric factorisation every solve.
#[derive(Default)]
pub struct DirectCholesky {
    kept: Option<Factorisation>,
    analyses: usize,
}

impl std::fmt::Debug for DirectCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DirectCholesky")
            .field("symbolic", &self.kept.as_ref().map(|k| &k.symbolic))
            .field("analyses", &self.analyses)
            .finish()
    }
}

impl DirectCholesky {
    /// A solver that starts with this analysis (its pattern's matrices are factorised at
    /// once).
    pub fn with_symbolic(symbolic: CholeskySymbolic) -> Result<DirectCholesky> {
        let mut solver = DirectCholesky::default();
        solver.set_symbolic(symbolic)?;
        Ok(solver)
    }

    /// How many symbolic analyses this solver has taken up (made or given), one per
    /// pattern.
    pub fn analyses(&self) -> usize {
        self.analyses
    }

    /// The kept analysis (`None` before the first solve or analysis).
    pub fn symbolic(&self) -> Option<&CholeskySymbolic> {
        self.kept.as_ref().map(|k| &k.symbolic)
    }

    /// Entries of the Cholesky factor of the kept analysis (`None` before the first
    /// solve): what the numeric factorisation of every solve works through.
    pub fn factor_entries(&self) -> Option<usize> {
        self.symbolic().map(CholeskySymbolic::factor_entries)
    }

    /// Take up `symbolic` for the solves of its pattern's matrices (made elsewhere, for
    /// instance on another thread while the matrix's values were filled). The replaced
    /// analysis lends its tables' memory to the new one (crate::reuse). Refused, keeping
    /// the old analysis, when the factorisation's working memory cannot be had.
    pub fn set_symbolic(&mut self, symbolic: CholeskySymbolic) -> Result<()> {
        let request = symbolic.scratch;
        let fits = |req: &StackReq| {
            req.size_bytes() >= request.size_bytes() && req.align_bytes() >= request.align_bytes()
        };
        // Allocated before the old analysis is let go, so that a refusal keeps it.
        let fresh = match &self.kept {
            Some(k) if fits(&k.scratch.1) => None,
            _ => Some((
                MemBuffer::try_new(request).map_err(|_| {
                    Error::numerical("system", "out of memory for the factorisation")
                })?,
                request,
            )),
        };
        let (mut factor, mut permuted, rhs, kept_scratch) = match self.kept.take() {
            Some(k) => (k.factor, k.permuted, k.rhs, Some(k.scratch)),
            None => (Vec::new(), Vec::new(), Vec::new(), None),
        };
        // Fresh memory exactly when none was kept or it was too small.
        let scratch = fresh
            .or(kept_scratch)
            .ok_or_else(|| Error::numerical("system", "no working memory"))?;
        // faer clears the factor itself before each factorisation.
        resized(&mut factor, symbolic.factor_len, 0.0);
        if let Symbolic::Blocked(analysis) = &symbolic.symbolic {
            emptied(&mut permuted, analysis.gather.len());
        }
        self.kept = Some(Factorisation {
            symbolic,
            factor,
            permuted,
            scratch,
            rhs,
            factored: false,
        });
        self.analyses += 1;
        Ok(())
    }

    /// Factorise `a` numerically (analysing its pattern first when it is new), keeping
    /// the factor for [`DirectCholesky::solve_factored`] until the next factorisation.
    /// Refused when `a` is not positive definite; the factor is then not usable until a
    /// factorisation succeeds.
    pub fn factorise(&mut self, a: &SymmetricCsc) -> Result<()> {
        self.prepare(a)?;
        let Some(k) = self.kept.as_mut() else {
            return Err(Error::field("system", "no symbolic analysis"));
        };
        k.factored = false;
        let not_definite = |e: &dyn std::fmt::Debug| {
            Error::numerical(
                "system",
                format!("the system matrix is not positive definite: {e:?}"),
            )
        };
        let par = Par::Seq;
        let stack = MemStack::new(&mut k.scratch.0);
        match &k.symbolic.symbolic {
            Symbolic::Unknowns { symbolic, pattern } => {
                let matrix = SparseColMatRef::new(pattern.as_ref(), a.values());
                symbolic
                    .factorize_numeric_llt::<f64>(
                        &mut k.factor,
                        matrix,
                        Side::Upper,
                        Default::default(),
                        par,
                        stack,
                        Default::default(),
                    )
                    .map_err(|e| not_definite(&e))?;
            }
            Symbolic::Blocked(analysis) => {
                let permuted = &mut k.permuted;
                permuted.clear();
                permuted.extend(analysis.gather.iter().map(|&g| a.values()[g]));
                let matrix = SparseColMatRef::new(analysis.lower.as_ref(), permuted);
                factorize_supernodal_numeric_llt::<usize, f64>(
                    &mut k.factor,
                    matrix,
                    Default::default(),
                    &analysis.symbolic,
                    par,
                    stack,
                    Default::default(),
                )
                .map_err(|e| not_definite(&e))?;
            }
        }
        k.factored = true;
        Ok(())
    }

    /// Whether a factor is kept (the last factorisation succeeded), and of which order.
    pub fn factored_order(&self) -> Option<usize> {
        self.kept
            .as_ref()
            .filter(|k| k.factored)
            .map(|k| k.symbolic.pattern.order())
    }

    /// `x = L⁻ᵀ L⁻¹ b` with the kept factor `L Lᵀ` of the last factorised matrix.
    /// Refused when no factor is kept or the lengths differ from its order.
    pub fn solve_factored(&mut self, b: &[f64], x: &mut [f64]) -> Result<()> {
        let Some(k) = self.kept.as_mut().filter(|k| k.factored) else {
            return Err(Error::field("system", "no factor kept to solve with"));
        };
        let n = k.symbolic.pattern.order();
        if b.len() != n || x.len() != n {
            return Err(Error::field(
                "b",
                format!(
                    "factor of order {n} with right-hand side of {} and result of {}",
                    b.len(),
                    x.len()
                ),
            ));
        }
        let par = Par::Seq;
        let stack = MemStack::new(&mut k.scratch.0);
        let rhs = &mut k.rhs;
        match &k.symbolic.symbolic {
            Symbolic::Unknowns { symbolic, .. } => {
                resized(rhs, n, 0.0);
                rhs.copy_from_slice(b);
                let column = faer::MatMut::from_column_major_slice_mut(rhs, n, 1);
                LltRef::new(symbolic, &k.factor).solve_in_place_with_conj(
                    Conj::No,
                    column,
                    par,
                    stack,
                );
                x.copy_from_slice(rhs);
            }
            Symbolic::Blocked(analysis) => {
                rhs.clear();
                rhs.extend(analysis.forward.iter().map(|&i| b[i]));
                let column = faer::MatMut::from_column_major_slice_mut(rhs, n, 1);
                SupernodalLltRef::<usize, f64>::new(&analysis.symbolic, &k.factor)
                    .solve_in_place_with_conj(Conj::No, column, par, stack);
                for (xi, &j) in x.iter_mut().zip(&analysis.inverse) {
                    *xi = rhs[j];
                }
            }
        }
        Ok(())
    }

    /// Whether the kept analysis is of `a`'s pattern.
    fn has_analysed(&self, a: &SymmetricCsc) -> bool {
        self.symbolic().is_some_and(|s| s.is_of(a))
    }
}

impl LinearSolver for DirectCholesky {
    fn needs_preparing(&self, a: &SymmetricCsc) -> bool {
        a.n() > 0 && !self.has_analysed(a)
    }

    fn prepare(&mut self, a: &SymmetricCsc) -> Result<()> {
        if !self.needs_preparing(a) {
            return Ok(());
        }
        self.set_symbolic(CholeskySymbolic::analyse(a.pattern())?)
    }

    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        check_vectors(a, b, x)?;
        if a.n() == 0 {
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        self.factorise(a)?;
        self.solve_factored(b, x)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 x 3 symmetric positive definite matrix (not made of vertex blocks).
    fn small() -> SymmetricCsc {
        SymmetricCsc::from_triplets(
            3,
            &[
                (0, 0, 4.0),
                (1, 1, 3.0),
                (2, 2, 2.0),
                (0, 1, 1.0),
                (1, 0, 1.0),
                (1, 2, 0.5),
                (2, 1, 0.5),
            ],
        )
        .unwrap()
    }

    #[test]
    fn a_kept_factor_solves_the_matrix_it_was_made_of() {
        let a = small();
        let mut solver = DirectCholesky::default();
        let (b, mut x) = (vec![1.0, -2.0, 0.5], vec![0.0; 3]);
        assert!(solver.solve_factored(&b, &mut x).is_err(), "no factor yet");
        solver.factorise(&a).unwrap();
        assert_eq!(solver.factored_order(), Some(3));
        solver.solve_factored(&b, &mut x).unwrap();
        assert!(relative_residual(&a, &b, &x) < 1e-14);
        let mut short = vec![0.0; 2];
        assert!(solver.solve_factored(&b, &mut short).is_err());
    }

    #[test]
    fn a_failed_factorisation_keeps_no_factor_to_solve_with() {
        let mut solver = DirectCholesky::default();
        solver.factorise(&small()).unwrap();
        let indefinite =
            SymmetricCsc::from_triplets(3, &[(0, 0, 1.0), (1, 1, -1.0), (2, 2, 1.0)]).unwrap();
        assert!(solver.factorise(&indefinite).is_err());
        assert_eq!(solver.factored_order(), None);
        let mut x = vec![0.0; 3];
        assert!(solver.solve_factored(&[1.0; 3], &mut x).is_err());
    }
}
