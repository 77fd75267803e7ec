//! Direct sparse Cholesky through faer. The symbolic analysis (AMD ordering, elimination
//! tree, supernodes) depends on the pattern only: it is kept while the pattern version is
//! unchanged and redone after a cut. The supernodal factorisation is forced: faer's
//! automatic choice picks the simplicial one for some cut sheets, whose numeric
//! factorisation measured twice as slow here (docs/performance.md).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Par, Side};

use super::{
    LinearSolver, SolveStats, SymmetricCsc, check_sizes, check_vectors, relative_residual,
};
use crate::{Error, Result};

struct Analysis {
    version: u64,
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicCholesky<usize>,
    factor: Vec<f64>,
    scratch: MemBuffer,
}

impl std::fmt::Debug for Analysis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Analysis")
            .field("version", &self.version)
            .field("order", &self.symbolic.nrows())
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
        let pattern =
            SymbolicSparseColMat::new_checked(a.n, a.n, a.col_ptr.clone(), None, a.rows.clone());
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let ordering = vertex_ordering(a)?;
        let order = match &ordering {
            Some((forward, inverse)) => {
                SymmetricOrdering::Custom(PermRef::new_checked(forward, inverse, a.n))
            }
            None => SymmetricOrdering::Amd,
        };
        let symbolic = factorize_symbolic_cholesky(pattern.as_ref(), Side::Upper, order, params)
            .map_err(|e| Error::field("system", format!("symbolic analysis failed: {e:?}")))?;
        let par = Par::Seq;
        let scratch = MemBuffer::try_new(
            symbolic
                .factorize_numeric_llt_scratch::<f64>(par, Default::default())
                .or(symbolic.solve_in_place_scratch::<f64>(1, par)),
        )
        .map_err(|_| Error::field("system", "out of memory for the factorisation"))?;
        self.analysis = Some(Analysis {
            version: a.pattern_version,
            factor: vec![0.0; symbolic.len_val()],
            pattern,
            symbolic,
            scratch,
        });
        self.analyses += 1;
        Ok(())
    }
}

/// A fill-reducing ordering of a system whose unknowns come in threes (a vertex's x, y
/// and z), found by AMD on the graph of the vertices and expanded to their unknowns:
/// `None` when the order is not a multiple of three or the stored pattern is not made of
/// full 3 x 3 blocks (faer's AMD on the unknowns then: this solver takes any symmetric
/// matrix, and a vertex graph would overstate another pattern's coupling). The three unknowns of a vertex couple to the same unknowns, so AMD on the unknowns
/// would merge them anyway; on the vertices it reads a ninth of the entries. Measured
/// on the 50 x 50 sheet after a cut (scratch harness): the symbolic analysis with AMD on
/// the unknowns 5.0-6.6 ms, of which 2.7-3.9 ms the ordering; this ordering gives the
/// same factor size (469,746 entries) and the first step after the cut, which pays for
/// the analysis, 17.9-18.2 -> 16.9-17.1 ms (docs/performance.md).
fn vertex_ordering(a: &SymmetricCsc) -> Result<Option<(Vec<usize>, Vec<usize>)>> {
    if a.n % 3 != 0 || a.n == 0 {
        return Ok(None);
    }
    let nb = a.n / 3;
    // The upper pattern of the vertex graph: block (I, J) is stored when any of its
    // entries is.
    let mut col_ptr = Vec::with_capacity(nb + 1);
    let mut rows: Vec<usize> = Vec::with_capacity(a.rows.len() / 9 + nb);
    col_ptr.push(0);
    // Stored entries of the upper triangle, the part the factorisation reads (the matrix
    // may store both).
    let mut upper = 0;
    // The column a block row was last listed in: each block row is listed once per
    // vertex column, though each of its three unknown columns holds it up to three times.
    let mut listed_in = vec![usize::MAX; nb];
    for j in 0..nb {
        let first = rows.len();
        for c in 3 * j..3 * j + 3 {
            let stored = &a.rows[a.col_ptr[c]..a.col_ptr[c + 1]];
            // Rows are sorted within a column (validated), so the upper part is a prefix.
            let in_upper = stored.partition_point(|&i| i <= c);
            upper += in_upper;
            for &i in &stored[..in_upper] {
                let block = i / 3;
                if listed_in[block] != j {
                    listed_in[block] = j;
                    rows.push(block);
                }
            }
        }
        // Already sorted when the first column holds every block, as full blocks do.
        rows[first..].sort_unstable();
        col_ptr.push(rows.len());
    }
    // Full blocks only: each block above the diagonal holds 9 upper entries, each
    // diagonal block 6. Every upper entry lies in exactly one block and no block holds
    // more, so equal counts mean every block is full.
    let diagonal = (0..nb)
        .filter(|&j| rows[col_ptr[j]..col_ptr[j + 1]].last() == Some(&j))
        .count();
    if 9 * (rows.len() - diagonal) + 6 * diagonal != upper {
        return Ok(None);
    }
    let graph = SymbolicSparseColMat::new_checked(nb, nb, col_ptr, None, rows);
    let (mut forward, mut inverse) = (vec![0usize; nb], vec![0usize; nb]);
    let mut scratch = MemBuffer::try_new(amd::order_scratch::<usize>(nb, graph.compute_nnz()))
        .map_err(|_| Error::field("system", "out of memory for the ordering"))?;
    amd::order(
        &mut forward,
        &mut inverse,
        graph.as_ref(),
        amd::Control::default(),
        MemStack::new(&mut scratch),
    )
    .map_err(|e| Error::field("system", format!("ordering failed: {e:?}")))?;
    let expand = |blocks: &[usize]| -> Vec<usize> {
        blocks
            .iter()
            .flat_map(|&b| [3 * b, 3 * b + 1, 3 * b + 2])
            .collect()
    };
    Ok(Some((expand(&forward), expand(&inverse))))
}

impl LinearSolver for DirectCholesky {
    fn solve(&mut self, a: &SymmetricCsc, b: &[f64], x: &mut [f64]) -> Result<SolveStats> {
        // The analysis is kept for a pattern equal to the one analysed, not merely of the
        // same version: the fields are public, and a pattern changed under an unchanged
        // version made faer's numeric factorisation panic on the value count (fuzz).
        // Equal to an analysed pattern means valid too, so a kept analysis skips the
        // structural validation (a compare of the two index tables costs less).
        let kept = self.analysis.as_ref().is_some_and(|s| {
            s.version == a.pattern_version
                && s.symbolic.nrows() == a.n
                && s.pattern.col_ptr() == a.col_ptr.as_slice()
                && s.pattern.row_idx() == a.rows.as_slice()
                && a.values.len() == a.rows.len()
        });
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
        let matrix = SparseColMatRef::new(s.pattern.as_ref(), &a.values);
        let par = Par::Seq;
        s.symbolic
            .factorize_numeric_llt::<f64>(
                &mut s.factor,
                matrix,
                Side::Upper,
                Default::default(),
                par,
                MemStack::new(&mut s.scratch),
                Default::default(),
            )
            .map_err(|e| {
                Error::field(
                    "system",
                    format!("the system matrix is not positive definite: {e:?}"),
                )
            })?;
        let mut rhs = faer::Mat::from_fn(a.n, 1, |i, _| b[i]);
        LltRef::new(&s.symbolic, &s.factor).solve_in_place_with_conj(
            Conj::No,
            rhs.as_mut(),
            par,
            MemStack::new(&mut s.scratch),
        );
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

#[cfg(test)]
mod tests {
    use super::*;

    /// An upper pattern given column by column (rows per column).
    fn upper(columns: &[&[usize]]) -> SymmetricCsc {
        let mut col_ptr = vec![0];
        let mut rows = Vec::new();
        for c in columns {
            rows.extend_from_slice(c);
            col_ptr.push(rows.len());
        }
        let values = vec![1.0; rows.len()];
        SymmetricCsc {
            n: columns.len(),
            col_ptr,
            rows,
            values,
            pattern_version: 0,
        }
    }

    #[test]
    fn the_vertex_ordering_is_used_for_full_blocks_only() {
        // Two vertices coupled by a full block: the vertex graph's ordering, expanded.
        let full: Vec<Vec<usize>> = (0..6).map(|c| (0..=c).collect()).collect();
        let full: Vec<&[usize]> = full.iter().map(|c| c.as_slice()).collect();
        let (forward, inverse) = vertex_ordering(&upper(&full)).unwrap().unwrap();
        // The same stored in full (both triangles), as the step's system is.
        let both: Vec<Vec<usize>> = (0..6).map(|_| (0..6).collect()).collect();
        let both: Vec<&[usize]> = both.iter().map(|c| c.as_slice()).collect();
        assert!(vertex_ordering(&upper(&both)).unwrap().is_some());
        for (i, &f) in forward.iter().enumerate() {
            assert_eq!(inverse[f], i);
            assert_eq!(f % 3, i % 3);
        }
        // Six unknowns that do not come in full blocks (a diagonal matrix): AMD on the
        // unknowns instead.
        let diagonal: Vec<Vec<usize>> = (0..6).map(|c| vec![c]).collect();
        let diagonal: Vec<&[usize]> = diagonal.iter().map(|c| c.as_slice()).collect();
        assert!(vertex_ordering(&upper(&diagonal)).unwrap().is_none());
    }
}
