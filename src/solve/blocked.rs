//! The direct solver's analysis of a system whose unknowns come in threes coupled by full
//! 3 x 3 blocks (a vertex's x, y and z: every system a sheet's step builds), done on the
//! graph of the vertices.
//!
//! faer's symbolic analysis of the unknowns walks the elimination tree once per entry of
//! the factor to count its columns; on the 50 x 50 sheet after a cut that is 470,000
//! entries, the hottest loop of the analysis a cut makes the next step pay. The three
//! unknowns of a vertex are indistinguishable (each couples to the same unknowns), so the
//! elimination tree and column counts of the unknowns follow from those of the vertices,
//! a ninth of the work: vertex b's unknowns form a chain 3b -> 3b+1 -> 3b+2 -> 3 parent(b),
//! and unknown 3b+i's column holds 3 count(b) - i entries. faer then builds the supernodes
//! from those. The factor, and so every solve, is the one faer's own analysis of the same
//! ordering gives, to the bit (tested).
//!
//! faer's elimination-tree type can only be had from its own analysis of some matrix, so
//! the tree is handed over through the matrix whose pattern is the tree itself (its
//! elimination tree is the tree, found in one pass): no unsafe code.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::simplicial::{
    prefactorize_symbolic_cholesky, prefactorize_symbolic_cholesky_scratch,
};
use faer::sparse::linalg::cholesky::supernodal::{
    SymbolicSupernodalCholesky, factorize_supernodal_symbolic_cholesky,
    factorize_supernodal_symbolic_cholesky_scratch,
};

use super::SparsityPattern;
use crate::{Error, Result};

/// The symbolic factorisation of `P A Pᵀ` for the vertex ordering `P`, and how to fill the
/// permuted matrix from the system's stored values.
pub(super) struct BlockedAnalysis {
    /// `forward[k]` is the unknown eliminated `k`-th; `inverse` undoes it.
    pub forward: Vec<usize>,
    /// `inverse[forward[k]] == k`.
    pub inverse: Vec<usize>,
    /// The lower triangle of `P A Pᵀ`, which faer's supernodal factorisation reads.
    pub lower: SymbolicSparseColMat<usize>,
    /// For each entry of `lower`, the index of the system's stored value it holds.
    pub gather: Vec<usize>,
    /// Supernodes and their row patterns.
    pub symbolic: SymbolicSupernodalCholesky<usize>,
}

/// The analysis, or `None` when `a` is not made of full 3 x 3 blocks (the caller then
/// lets faer analyse the unknowns).
pub(super) fn analyse_blocked(a: &SparsityPattern) -> Result<Option<BlockedAnalysis>> {
    let Some(graph) = VertexGraph::of(a) else {
        return Ok(None);
    };
    let (vertex_forward, vertex_inverse) = graph.ordering()?;
    let patterns = PermutedPatterns::new(a, &graph, &vertex_inverse);
    let (parent, counts) = expanded_tree(&patterns.vertex_upper)?;
    let n = a.order();
    // The tree handed to faer as the pattern it is the elimination tree of: column p holds
    // p's children and p (children come first: a parent follows its children).
    let mut tree_ptr = vec![0usize; n + 1];
    for &p in &parent {
        if p >= 0 {
            tree_ptr[p as usize + 1] += 1;
        }
    }
    for j in 0..n {
        tree_ptr[j + 1] += tree_ptr[j] + 1;
    }
    let mut tree_rows = vec![0usize; tree_ptr[n]];
    let mut next: Vec<usize> = tree_ptr[..n].to_vec();
    for (c, &p) in parent.iter().enumerate() {
        if p >= 0 {
            tree_rows[next[p as usize]] = c;
            next[p as usize] += 1;
        }
    }
    for (j, &at) in next.iter().enumerate() {
        tree_rows[at] = j;
    }
    let tree = SymbolicSparseColMat::new_checked(n, n, tree_ptr, None, tree_rows);
    let scratch = prefactorize_symbolic_cholesky_scratch::<usize>(n, tree.compute_nnz())
        .or(factorize_supernodal_symbolic_cholesky_scratch::<usize>(n));
    let mut mem = MemBuffer::try_new(scratch)
        .map_err(|_| Error::numerical("system", "out of memory for the analysis"))?;
    let mut etree = vec![0isize; n];
    let mut tree_counts = vec![0usize; n];
    let etree = prefactorize_symbolic_cholesky::<usize>(
        &mut etree,
        &mut tree_counts,
        tree.as_ref(),
        MemStack::new(&mut mem),
    );
    if etree.into_inner() != parent.as_slice() {
        // Cannot happen (a tree is its own elimination tree); faer's analysis then.
        return Ok(None);
    }
    let symbolic = factorize_supernodal_symbolic_cholesky(
        patterns.upper.as_ref(),
        etree,
        &counts,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|e| Error::numerical("system", format!("symbolic analysis failed: {e:?}")))?;
    let expand = |blocks: &[usize]| -> Vec<usize> {
        blocks
            .iter()
            .flat_map(|&b| [3 * b, 3 * b + 1, 3 * b + 2])
            .collect()
    };
    Ok(Some(BlockedAnalysis {
        forward: expand(&vertex_forward),
        inverse: expand(&vertex_inverse),
        lower: patterns.lower,
        gather: patterns.gather,
        symbolic,
    }))
}

/// The upper triangle of the vertex graph of a matrix of full 3 x 3 blocks:
/// `rows[col_ptr[q]..col_ptr[q + 1]]` are the vertices `p <= q` coupled to `q`, sorted, so
/// `q` itself comes last. A vertex's place `k` in that list places its rows in the upper
/// part of each of `q`'s three unknown columns: row `3 p + r` is stored at
/// `a.col_ptr()[3 q + c] + 3 k + r`.
struct VertexGraph {
    col_ptr: Vec<usize>,
    rows: Vec<usize>,
}

impl VertexGraph {
    /// `None` when the order is not a multiple of three, the stored pattern is not made of
    /// full 3 x 3 blocks or a vertex has no diagonal block (the solver takes any symmetric
    /// matrix, and a vertex graph would overstate another pattern's coupling).
    fn of(a: &SparsityPattern) -> Option<VertexGraph> {
        if a.order() % 3 != 0 || a.order() == 0 {
            return None;
        }
        let nb = a.order() / 3;
        let mut col_ptr = Vec::with_capacity(nb + 1);
        let mut rows: Vec<usize> = Vec::with_capacity(a.rows().len() / 9 + nb);
        col_ptr.push(0);
        // Stored entries of the upper triangle, the part the factorisation reads (the
        // matrix may store both).
        let mut upper = 0;
        // The column a block row was last listed in: each block row is listed once per
        // vertex column, though each of its three unknown columns holds it up to three
        // times.
        let mut listed_in = vec![usize::MAX; nb];
        for j in 0..nb {
            let first = rows.len();
            for c in 3 * j..3 * j + 3 {
                let stored = &a.rows()[a.col_ptr()[c]..a.col_ptr()[c + 1]];
                // Rows are sorted within a column (validated), so the upper part is a
                // prefix.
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
            if rows[first..].last() != Some(&j) {
                return None;
            }
            col_ptr.push(rows.len());
        }
        // Full blocks only: each block above the diagonal holds 9 upper entries, each
        // diagonal block 6 (every vertex has one, checked above). Every upper entry lies
        // in exactly one block and no block holds more, so equal counts mean every block
        // is full.
        if 9 * (rows.len() - nb) + 6 * nb != upper {
            return None;
        }
        Some(VertexGraph { col_ptr, rows })
    }

    fn vertices(&self) -> usize {
        self.col_ptr.len() - 1
    }

    /// A fill-reducing ordering of the vertices (AMD), forward and inverse. The three
    /// unknowns of a vertex couple to the same unknowns, so AMD on the unknowns would
    /// merge them anyway; on the vertices it reads a ninth of the entries. Measured on the
    /// 50 x 50 sheet after a cut (scratch harness): the symbolic analysis with AMD on the
    /// unknowns 5.0-6.6 ms, of which 2.7-3.9 ms the ordering; this ordering gives the
    /// same factor size (469,746 entries) and the first step after the cut, which pays
    /// for the analysis, 17.9-18.2 -> 16.9-17.1 ms (docs/performance.md).
    fn ordering(&self) -> Result<(Vec<usize>, Vec<usize>)> {
        let nb = self.vertices();
        let graph = SymbolicSparseColMat::new_checked(
            nb,
            nb,
            self.col_ptr.clone(),
            None,
            self.rows.clone(),
        );
        let (mut forward, mut inverse) = (vec![0usize; nb], vec![0usize; nb]);
        let mut scratch = MemBuffer::try_new(amd::order_scratch::<usize>(nb, graph.compute_nnz()))
            .map_err(|_| Error::numerical("system", "out of memory for the ordering"))?;
        amd::order(
            &mut forward,
            &mut inverse,
            graph.as_ref(),
            amd::Control::default(),
            MemStack::new(&mut scratch),
        )
        .map_err(|e| Error::numerical("system", format!("ordering failed: {e:?}")))?;
        Ok((forward, inverse))
    }
}

/// A block of the permuted lower triangle, and where in the stored upper triangle its
/// values are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
struct PermutedBlock {
    /// Its block row in the permuted order (the sort key within a block column).
    row: usize,
    /// The vertex `q` whose upper columns store it, and its place in `q`'s list.
    source: usize,
    place: usize,
    /// Whether the stored block is this one's transpose.
    transposed: bool,
}

/// The patterns of `P A Pᵀ` the analysis and every factorisation read, built block by
/// block (each vertex block's entries written in order, no per-entry search).
struct PermutedPatterns {
    /// The lower triangle over the unknowns, rows sorted.
    lower: SymbolicSparseColMat<usize>,
    /// For each entry of `lower`, the index of the stored value it takes.
    gather: Vec<usize>,
    /// The upper triangle over the unknowns as faer's supernodal analysis needs it: the
    /// first row of each off-diagonal vertex block only, rows sorted.
    upper: SymbolicSparseColMat<usize>,
    /// The upper triangle over the vertices.
    vertex_upper: SymbolicSparseColMat<usize>,
}

impl PermutedPatterns {
    fn new(a: &SparsityPattern, graph: &VertexGraph, vertex_inverse: &[usize]) -> PermutedPatterns {
        let nb = graph.vertices();
        // The permuted lower triangle over the vertices: each stored block lands in the
        // column of the earlier of its two vertices.
        let mut block_ptr = vec![0usize; nb + 1];
        for q in 0..nb {
            for &p in &graph.rows[graph.col_ptr[q]..graph.col_ptr[q + 1]] {
                block_ptr[vertex_inverse[p].min(vertex_inverse[q]) + 1] += 1;
            }
        }
        for j in 0..nb {
            block_ptr[j + 1] += block_ptr[j];
        }
        let mut blocks = vec![PermutedBlock::default(); block_ptr[nb]];
        let mut next: Vec<usize> = block_ptr[..nb].to_vec();
        for q in 0..nb {
            let listed = &graph.rows[graph.col_ptr[q]..graph.col_ptr[q + 1]];
            for (place, &p) in listed.iter().enumerate() {
                let (ip, iq) = (vertex_inverse[p], vertex_inverse[q]);
                let (row, col) = (ip.max(iq), ip.min(iq));
                blocks[next[col]] = PermutedBlock {
                    row,
                    source: q,
                    place,
                    transposed: ip < iq,
                };
                next[col] += 1;
            }
        }
        for j in 0..nb {
            // The diagonal block first: its row is the column's own. A column holds each
            // row once, so the row alone orders it.
            blocks[block_ptr[j]..block_ptr[j + 1]].sort_unstable_by_key(|b| b.row);
        }
        let entries = 9 * blocks.len() - 3 * nb;
        let (mut col_ptr, mut rows, mut gather) = (
            Vec::with_capacity(3 * nb + 1),
            Vec::with_capacity(entries),
            Vec::with_capacity(entries),
        );
        col_ptr.push(0);
        for j in 0..nb {
            let column = &blocks[block_ptr[j]..block_ptr[j + 1]];
            for c in 0..3 {
                for b in column {
                    // Entry (3 row + r, 3 j + c) of the permuted matrix, found in the
                    // stored upper triangle (of the transpose where it lies below).
                    let (q, base, row) = (3 * b.source, 3 * b.place, 3 * b.row);
                    if b.row == j {
                        for r in c..3 {
                            rows.push(row + r);
                            gather.push(a.col_ptr()[q + r] + base + c);
                        }
                    } else if b.transposed {
                        rows.extend_from_slice(&[row, row + 1, row + 2]);
                        gather.extend_from_slice(&[
                            a.col_ptr()[q] + base + c,
                            a.col_ptr()[q + 1] + base + c,
                            a.col_ptr()[q + 2] + base + c,
                        ]);
                    } else {
                        let k = a.col_ptr()[q + c] + base;
                        rows.extend_from_slice(&[row, row + 1, row + 2]);
                        gather.extend_from_slice(&[k, k + 1, k + 2]);
                    }
                }
                col_ptr.push(rows.len());
            }
        }
        let n = 3 * nb;
        let lower = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
        // The upper triangle over the vertices is the lower one's transpose: reading the
        // columns in order lists each column's rows sorted, the diagonal last.
        let mut upper_ptr = vec![0usize; nb + 1];
        for b in &blocks {
            upper_ptr[b.row + 1] += 1;
        }
        for j in 0..nb {
            upper_ptr[j + 1] += upper_ptr[j];
        }
        let mut upper_rows = vec![0usize; blocks.len()];
        let mut next: Vec<usize> = upper_ptr[..nb].to_vec();
        for j in 0..nb {
            for b in &blocks[block_ptr[j]..block_ptr[j + 1]] {
                upper_rows[next[b.row]] = j;
                next[b.row] += 1;
            }
        }
        // What faer's supernodal analysis reads of the upper triangle: for each column k,
        // the rows above k, each walked up the supernodal tree until a supernode already
        // reached from k (`ereach_super`). A vertex's three unknowns always share a
        // supernode (a chain with counts 3c, 3c - 1, 3c - 2), so rows 3p + 1 and 3p + 2
        // end that walk at once after 3p, and the diagonal block's rows at once too:
        // one row per coupled vertex gives the same supernodes, to the bit (tested), for
        // a third of the entries to build, validate and walk.
        let off_diagonal = blocks.len() - nb;
        let (mut col_ptr, mut rows) = (
            Vec::with_capacity(n + 1),
            Vec::with_capacity(3 * off_diagonal),
        );
        col_ptr.push(0);
        for j in 0..nb {
            // Sorted, the diagonal last.
            let above = &upper_rows[upper_ptr[j]..upper_ptr[j + 1] - 1];
            for _ in 0..3 {
                rows.extend(above.iter().map(|&i| 3 * i));
                col_ptr.push(rows.len());
            }
        }
        PermutedPatterns {
            lower,
            gather,
            upper: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows),
            vertex_upper: SymbolicSparseColMat::new_checked(nb, nb, upper_ptr, None, upper_rows),
        }
    }
}

/// The elimination tree (`-1` for a root) and the column counts (diagonal included) of
/// the unknowns, from faer's analysis of the permuted upper triangle over the vertices.
fn expanded_tree(vertex_upper: &SymbolicSparseColMat<usize>) -> Result<(Vec<isize>, Vec<usize>)> {
    let nb = vertex_upper.ncols();
    let n = 3 * nb;
    let mut mem = MemBuffer::try_new(prefactorize_symbolic_cholesky_scratch::<usize>(
        nb,
        vertex_upper.compute_nnz(),
    ))
    .map_err(|_| Error::numerical("system", "out of memory for the analysis"))?;
    let (mut block_parent, mut block_counts) = (vec![0isize; nb], vec![0usize; nb]);
    prefactorize_symbolic_cholesky::<usize>(
        &mut block_parent,
        &mut block_counts,
        vertex_upper.as_ref(),
        MemStack::new(&mut mem),
    );
    let mut parent = vec![-1isize; n];
    let mut counts = vec![0usize; n];
    for b in 0..nb {
        parent[3 * b] = (3 * b + 1) as isize;
        parent[3 * b + 1] = (3 * b + 2) as isize;
        parent[3 * b + 2] = if block_parent[b] >= 0 {
            3 * block_parent[b]
        } else {
            -1
        };
        for i in 0..3 {
            counts[3 * b + i] = 3 * block_counts[b] - i;
        }
    }
    Ok((parent, counts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{DirectCholesky, LinearSolver, SymmetricCsc};
    use faer::perm::PermRef;
    use faer::sparse::SparseColMatRef;
    use faer::sparse::linalg::SupernodalThreshold;
    use faer::sparse::linalg::cholesky::{
        CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
        factorize_symbolic_cholesky,
    };
    use faer::{Conj, Par, Side};
    use nalgebra::Point2;

    /// The vertex ordering expanded to the unknowns, or `None` where the vertex graph
    /// does not apply.
    fn vertex_ordering(a: &SymmetricCsc) -> Option<(Vec<usize>, Vec<usize>)> {
        let (forward, inverse) = VertexGraph::of(a.pattern())?.ordering().unwrap();
        let expand = |v: Vec<usize>| {
            v.iter()
                .flat_map(|&b| [3 * b, 3 * b + 1, 3 * b + 2])
                .collect()
        };
        Some((expand(forward), expand(inverse)))
    }

    /// The system of a step of a cut sheet, the kind the solver sees every step.
    fn cut_sheet_system() -> SymmetricCsc {
        let n = 14;
        let mesh = crate::Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut sim = crate::Simulation::new(
            mesh,
            crate::Material::default(),
            crate::SimConfig::default(),
        )
        .unwrap();
        let top: Vec<crate::VertexId> = (0..n)
            .map(|i| crate::VertexId((n * (n - 1) + i) as u32))
            .collect();
        sim.set_pinned(&top, true).unwrap();
        sim.step(1.0 / 60.0).unwrap();
        let path = crate::CutPath::cubic(
            Point2::new(-0.1, 0.45),
            Point2::new(0.35, 0.7),
            Point2::new(0.6, 0.2),
            Point2::new(0.8, 0.55),
        )
        .unwrap();
        sim.cut(&path).unwrap();
        sim.linear_system(1.0 / 60.0).unwrap().clone()
    }

    #[test]
    fn the_tree_and_column_counts_from_the_vertex_graph_are_faers_own() {
        let a = cut_sheet_system();
        let graph = VertexGraph::of(a.pattern()).unwrap();
        let (_, vertex_inverse) = graph.ordering().unwrap();
        let patterns = PermutedPatterns::new(a.pattern(), &graph, &vertex_inverse);
        let (parent, counts) = expanded_tree(&patterns.vertex_upper).unwrap();
        let upper = full_permuted_upper(&a, &vertex_inverse);
        let (mut etree, mut faer_counts) = (vec![0isize; a.n()], vec![0usize; a.n()]);
        let mut mem = MemBuffer::new(prefactorize_symbolic_cholesky_scratch::<usize>(
            a.n(),
            upper.compute_nnz(),
        ));
        let faer_tree = prefactorize_symbolic_cholesky::<usize>(
            &mut etree,
            &mut faer_counts,
            upper.as_ref(),
            MemStack::new(&mut mem),
        );
        assert_eq!(faer_tree.into_inner(), parent.as_slice());
        assert_eq!(faer_counts, counts);
    }

    #[test]
    fn the_vertex_graph_analysis_solves_as_faers_analysis_of_the_same_ordering_to_the_bit() {
        let a = cut_sheet_system();
        let b: Vec<f64> = (0..a.n())
            .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let mut ours = vec![0.0; a.n()];
        let mut solver = DirectCholesky::default();
        solver.solve(&a, &b, &mut ours).unwrap();

        let (pattern, symbolic) = faers_own_analysis(&a);
        assert_eq!(solver.factor_entries(), Some(symbolic.len_val()));
        // The same supernodes and row patterns, from the thinned upper pattern.
        assert_same_supernodes(
            &analyse_blocked(a.pattern()).unwrap().unwrap().symbolic,
            &symbolic,
        );
        let mut factor = vec![0.0; symbolic.len_val()];
        let mut mem = MemBuffer::new(
            symbolic
                .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
                .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
        );
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut factor,
                SparseColMatRef::new(pattern.as_ref(), a.values()),
                Side::Upper,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .unwrap();
        let mut theirs = faer::Mat::from_fn(a.n(), 1, |i, _| b[i]);
        LltRef::new(&symbolic, &factor).solve_in_place_with_conj(
            Conj::No,
            theirs.as_mut(),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        for (i, x) in ours.iter().enumerate() {
            assert_eq!(x.to_bits(), theirs[(i, 0)].to_bits(), "unknown {i}");
        }
    }

    /// faer's own supernodal analysis of `a`'s unknowns in the vertex ordering, with the
    /// pattern it was made for.
    fn faers_own_analysis(
        a: &SymmetricCsc,
    ) -> (SymbolicSparseColMat<usize>, SymbolicCholesky<usize>) {
        let (forward, inverse) = vertex_ordering(a).unwrap();
        let pattern = SymbolicSparseColMat::new_checked(
            a.n(),
            a.n(),
            a.col_ptr().to_vec(),
            None,
            a.rows().to_vec(),
        );
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let order = SymmetricOrdering::Custom(PermRef::new_checked(&forward, &inverse, a.n()));
        let symbolic =
            factorize_symbolic_cholesky(pattern.as_ref(), Side::Upper, order, params).unwrap();
        (pattern, symbolic)
    }

    /// The same supernodes and row patterns, index for index.
    fn assert_same_supernodes(
        ours: &SymbolicSupernodalCholesky<usize>,
        theirs: &SymbolicCholesky<usize>,
    ) {
        let SymbolicCholeskyRaw::Supernodal(theirs) = theirs.raw() else {
            panic!("faer's analysis was forced supernodal");
        };
        assert_eq!(ours.supernode_begin(), theirs.supernode_begin());
        assert_eq!(ours.col_ptr_for_row_idx(), theirs.col_ptr_for_row_idx());
        assert_eq!(ours.row_idx(), theirs.row_idx());
    }

    /// The upper triangle of `P A Pᵀ` over the unknowns, every stored entry (the pattern
    /// faer's own analysis of that ordering reads), rows sorted.
    fn full_permuted_upper(
        a: &SymmetricCsc,
        vertex_inverse: &[usize],
    ) -> SymbolicSparseColMat<usize> {
        let place = |i: usize| 3 * vertex_inverse[i / 3] + i % 3;
        let mut columns = vec![Vec::new(); a.n()];
        for j in 0..a.n() {
            for &i in &a.rows()[a.col_ptr()[j]..a.col_ptr()[j + 1]] {
                if i <= j {
                    let (pi, pj) = (place(i), place(j));
                    columns[pi.max(pj)].push(pi.min(pj));
                }
            }
        }
        let mut col_ptr = vec![0];
        let mut rows = Vec::new();
        for mut column in columns {
            column.sort_unstable();
            rows.extend(column);
            col_ptr.push(rows.len());
        }
        SymbolicSparseColMat::new_checked(a.n(), a.n(), col_ptr, None, rows)
    }

    /// The upper triangle of a matrix of full 3 x 3 blocks over `nb` vertices coupled
    /// where `coupled` says (each pair (p, q), p < q, once; every vertex has its
    /// diagonal block).
    fn full_blocks(nb: usize, coupled: &[(usize, usize)]) -> SymmetricCsc {
        let mut above: Vec<Vec<usize>> = (0..nb).map(|q| vec![q]).collect();
        for &(p, q) in coupled {
            above[q].push(p);
        }
        let mut columns: Vec<Vec<usize>> = Vec::new();
        for (q, vertices) in above.iter_mut().enumerate() {
            vertices.sort_unstable();
            vertices.dedup();
            for c in 0..3 {
                let mut rows = Vec::new();
                for &p in vertices.iter() {
                    let last = if p == q { c } else { 2 };
                    rows.extend((0..=last).map(|r| 3 * p + r));
                }
                columns.push(rows);
            }
        }
        let columns: Vec<&[usize]> = columns.iter().map(|c| c.as_slice()).collect();
        upper(&columns)
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// The supernodes and their row patterns from the vertex graph (with the thinned
        /// upper pattern) are faer's own analysis of the unknowns in the same ordering,
        /// index for index, on random vertex graphs.
        #[test]
        fn the_vertex_graph_analysis_has_faers_supernodes(
            nb in 1usize..40,
            pairs in proptest::collection::vec((0usize..40, 0usize..40), 0..120),
        ) {
            let coupled: Vec<(usize, usize)> = pairs
                .iter()
                .map(|&(p, q)| (p % nb, q % nb))
                .filter(|&(p, q)| p != q)
                .map(|(p, q)| (p.min(q), p.max(q)))
                .collect();
            let a = full_blocks(nb, &coupled);
            let ours = analyse_blocked(a.pattern()).unwrap().unwrap();
            proptest::prop_assert_eq!(&ours.forward, &vertex_ordering(&a).unwrap().0);
            assert_same_supernodes(&ours.symbolic, &faers_own_analysis(&a).1);
        }
    }

    /// An upper pattern given column by column (rows per column).
    fn upper(columns: &[&[usize]]) -> SymmetricCsc {
        let mut col_ptr = vec![0];
        let mut rows = Vec::new();
        for c in columns {
            rows.extend_from_slice(c);
            col_ptr.push(rows.len());
        }
        let values = vec![1.0; rows.len()];
        let pattern = SparsityPattern::new(columns.len(), col_ptr, rows).unwrap();
        SymmetricCsc::new(std::sync::Arc::new(pattern), values).unwrap()
    }

    #[test]
    fn the_vertex_ordering_is_used_for_full_blocks_only() {
        // Two vertices coupled by a full block: the vertex graph's ordering, expanded.
        let full: Vec<Vec<usize>> = (0..6).map(|c| (0..=c).collect()).collect();
        let full: Vec<&[usize]> = full.iter().map(|c| c.as_slice()).collect();
        let (forward, inverse) = vertex_ordering(&upper(&full)).unwrap();
        // The same stored in full (both triangles), as the step's system is.
        let both: Vec<Vec<usize>> = (0..6).map(|_| (0..6).collect()).collect();
        let both: Vec<&[usize]> = both.iter().map(|c| c.as_slice()).collect();
        assert!(vertex_ordering(&upper(&both)).is_some());
        for (i, &f) in forward.iter().enumerate() {
            assert_eq!(inverse[f], i);
            assert_eq!(f % 3, i % 3);
        }
        // Six unknowns that do not come in full blocks (a diagonal matrix): AMD on the
        // unknowns instead.
        let diagonal: Vec<Vec<usize>> = (0..6).map(|c| vec![c]).collect();
        let diagonal: Vec<&[usize]> = diagonal.iter().map(|c| c.as_slice()).collect();
        assert!(vertex_ordering(&upper(&diagonal)).is_none());
    }
}
