//! The implicit step's linear system over the free degrees of freedom:
//! `A = a_M M + a_K K` (for implicit Euler with Rayleigh damping, `a_M = 1 + h α` and
//! `a_K = h β + h²`). Pinned vertices are Dirichlet conditions: their DOFs leave the system
//! (no penalty springs). The pattern is built once per assembly pattern and pin set; every
//! step refills the values from the blocks through a precomputed scatter list.

use super::Assembly;
use crate::reuse::{emptied, refill, resized};
use std::sync::Arc;

use crate::solve::{SparsityPattern, SymmetricCsc};

/// Where one stored entry of the system gets its stiffness from: entry `index % 9`
/// (column-major) of block slot `index / 9`, the transposition of a block's lower mirror
/// already folded in. A flat index and no branch, because refilling ~20 entries per
/// unknown every step is a gather the step waits for.
#[derive(Copy, Clone, Debug)]
struct Source {
    index: u32,
}

/// The reduced system and the map between vertices and its unknowns.
#[derive(Clone, Debug, Default)]
pub struct ReducedSystem {
    /// The matrix (values refreshed by [`ReducedSystem::fill`]).
    pub matrix: SymmetricCsc,
    /// The stiffness alone in the same pattern (for `K v` over the free DOFs, summed in
    /// the pattern's fixed order so that results never depend on hash-map history).
    stiffness_values: Vec<f64>,
    /// Unknown index of each vertex's x DOF (`u32::MAX` for a pinned vertex).
    free_index: Vec<u32>,
    /// The vertex of each free block.
    free_vertices: Vec<u32>,
    sources: Vec<Source>,
    /// The diagonal entries that also carry a vertex's mass: (entry, vertex).
    mass_entries: Vec<(u32, u32)>,
    /// The build's working tables, kept for the next build (see [`crate::reuse`]).
    scratch: BuildScratch,
    built_for: Option<(u64, u64)>,
}

/// The system's values taken out of it ([`ReducedSystem::detach_values`]).
#[derive(Debug, Default)]
pub(crate) struct DetachedValues {
    /// The matrix's stored values.
    pub matrix: Vec<f64>,
    /// The stiffness alone, in the same pattern.
    pub stiffness: Vec<f64>,
}

/// Per free vertex, the stored blocks it couples to, in one flat table bucketed by vertex.
#[derive(Clone, Debug, Default)]
struct BuildScratch {
    start: Vec<usize>,
    next: Vec<usize>,
    /// (other vertex, block slot).
    coupled: Vec<(u32, u32)>,
}

impl ReducedSystem {
    /// Whether the pattern must be rebuilt for this assembly pattern and pin set.
    pub fn is_current(&self, pattern_version: u64, pins_version: u64) -> bool {
        self.built_for == Some((pattern_version, pins_version))
    }

    /// Build the pattern for the assembly and pin flags (`pinned[v]`); the values read
    /// zero until the next [`ReducedSystem::fill`].
    pub fn build(&mut self, assembly: &Assembly, pinned: &[bool], versions: (u64, u64)) {
        self.build_unfilled(assembly, pinned, versions);
        self.matrix.values_mut().fill(0.0);
        self.stiffness_values.fill(0.0);
    }

    /// [`ReducedSystem::build`] for a caller that fills the values next (the step): they
    /// are left as the memory they reuse held, since a fill writes every one of them.
    /// Zeroing them was about a third of the build's instructions after a cut (two
    /// tables of 1.2 MB on the 50 x 50 sheet, callgrind).
    pub(crate) fn build_unfilled(
        &mut self,
        assembly: &Assembly,
        pinned: &[bool],
        versions: (u64, u64),
    ) {
        let n_vertices = assembly.mass().len();
        // Every table is refilled in the memory of the last build's (crate::reuse).
        refill(&mut self.free_index, n_vertices, u32::MAX);
        self.free_vertices.clear();
        for v in 0..n_vertices {
            if !pinned.get(v).copied().unwrap_or(false) {
                self.free_index[v] = self.free_vertices.len() as u32;
                self.free_vertices.push(v as u32);
            }
        }
        // Per free vertex, the stored blocks it couples to, (other vertex, slot), in one
        // flat table bucketed by vertex: counted, then filled (a Vec per vertex and the
        // hash index's order cost most of this build, which the first step after every
        // cut pays).
        let free_pair = |(i, j): (u32, u32)| {
            let (fi, fj) = (self.free_index[i as usize], self.free_index[j as usize]);
            (fi != u32::MAX && fj != u32::MAX).then_some((fi as usize, fj as usize))
        };
        let n_free = self.free_vertices.len();
        let BuildScratch {
            start,
            next,
            coupled,
        } = &mut self.scratch;
        refill(start, n_free + 1, 0);
        for (key, _) in assembly.stiffness().slots() {
            if let Some((fi, fj)) = free_pair(key) {
                start[fj + 1] += 1;
                if fi != fj {
                    start[fi + 1] += 1;
                }
            }
        }
        for k in 0..n_free {
            start[k + 1] += start[k];
        }
        emptied(next, n_free + 1);
        next.extend_from_slice(start);
        // Every entry is written below (the counts are exact), so none is cleared first.
        resized(coupled, start[n_free], (0, 0));
        for ((i, j), slot) in assembly.stiffness().slots() {
            if let Some((fi, fj)) = free_pair((i, j)) {
                coupled[next[fj]] = (i, slot);
                next[fj] += 1;
                if fi != fj {
                    coupled[next[fi]] = (j, slot);
                    next[fi] += 1;
                }
            }
        }
        let n = 3 * n_free;
        let entries = 9 * coupled.len();
        // Written by index into tables of their final size: a push per entry kept its
        // capacity check and length store in the innermost loop.
        // The old pattern's tables are refilled when no solver's analysis still holds it
        // (a direct solver keeps the pattern it analysed until it meets the new one).
        let (old_pattern, mut values) = std::mem::take(&mut self.matrix).into_parts();
        let (mut col_ptr, mut rows) = Arc::try_unwrap(old_pattern)
            .map(SparsityPattern::into_tables)
            .unwrap_or_default();
        emptied(&mut col_ptr, n + 1);
        // Rows and sources are written for every entry below: neither is cleared first.
        resized(&mut rows, entries, 0);
        resized(&mut self.sources, entries, Source { index: 0 });
        emptied(&mut self.mass_entries, n);
        col_ptr.push(0);
        let mut k = 0;
        for fj in 0..n_free {
            let vj = self.free_vertices[fj];
            let column = &mut coupled[start[fj]..start[fj + 1]];
            column.sort_unstable();
            for c in 0..3u32 {
                for &(vi, slot) in column.iter() {
                    let first_row = 3 * self.free_index[vi as usize] as usize;
                    if vi == vj {
                        self.mass_entries.push(((k + c as usize) as u32, vj));
                    }
                    // Stored blocks are (min, max): entry (vi, vj) is the block itself
                    // when vi <= vj, else the transpose of block (vj, vi).
                    let (row_step, col_step) = if vi > vj { (3, 1) } else { (1, 3) };
                    let base = 9 * slot + col_step * c;
                    // Three rows at a time: one bounds check each table, not one an entry.
                    rows[k..k + 3].copy_from_slice(&[first_row, first_row + 1, first_row + 2]);
                    self.sources[k..k + 3].copy_from_slice(&[
                        Source { index: base },
                        Source {
                            index: base + row_step,
                        },
                        Source {
                            index: base + 2 * row_step,
                        },
                    ]);
                    k += 3;
                }
                col_ptr.push(k);
            }
        }
        // Sized only: the fill that follows writes every value.
        resized(&mut values, entries, 0.0);
        resized(&mut self.stiffness_values, entries, 0.0);
        let pattern = SparsityPattern::new_trusted(n, col_ptr, rows);
        self.matrix = SymmetricCsc::new_trusted(Arc::new(pattern), values);
        self.built_for = Some(versions);
    }

    /// Refill the values: `a_m M + a_k K`, from the assembly the pattern was built for
    /// (entries another assembly lacks read as zero).
    pub fn fill(&mut self, assembly: &Assembly, a_m: f64, a_k: f64) {
        let mut values = self.detach_values();
        self.fill_detached(assembly, a_m, a_k, &mut values);
        self.attach_values(values);
    }

    /// Take the matrix's values and the stiffness out, so that they can be filled while
    /// the pattern is lent elsewhere (the step's analysis beside its fill).
    pub(crate) fn detach_values(&mut self) -> DetachedValues {
        DetachedValues {
            matrix: self.matrix.detach_values(),
            stiffness: std::mem::take(&mut self.stiffness_values),
        }
    }

    /// Put detached values back.
    pub(crate) fn attach_values(&mut self, values: DetachedValues) {
        self.matrix.attach_values(values.matrix);
        self.stiffness_values = values.stiffness;
    }

    /// [`ReducedSystem::fill`] into detached values.
    pub(crate) fn fill_detached(
        &self,
        assembly: &Assembly,
        a_m: f64,
        a_k: f64,
        values: &mut DetachedValues,
    ) {
        let blocks = assembly.stiffness();
        for ((value, stiffness), s) in values
            .matrix
            .iter_mut()
            .zip(&mut values.stiffness)
            .zip(&self.sources)
        {
            let k = blocks.entry(s.index as usize);
            *stiffness = k;
            *value = a_k * k;
        }
        let mass = assembly.mass();
        for &(entry, v) in &self.mass_entries {
            if let (Some(value), Some(m)) =
                (values.matrix.get_mut(entry as usize), mass.get(v as usize))
            {
                *value += a_m * m;
            }
        }
    }

    /// `y = K x` over the free DOFs, with the stiffness of the last fill (nothing when
    /// `x` or `y` is not of the system's order).
    pub fn multiply_stiffness(&self, x: &[f64], y: &mut [f64]) {
        self.multiply_detached(&self.stiffness_values, x, y);
    }

    /// [`ReducedSystem::multiply_stiffness`] with detached stiffness values.
    pub(crate) fn multiply_detached(&self, stiffness: &[f64], x: &[f64], y: &mut [f64]) {
        let m = &self.matrix;
        y.fill(0.0);
        let (n, col_ptr, rows) = (m.n(), m.col_ptr(), m.rows());
        if x.len() != n || y.len() != n || stiffness.len() != rows.len() {
            return;
        }
        for c in 0..n {
            let xc = x[c];
            for k in col_ptr[c]..col_ptr[c + 1] {
                y[rows[k]] += stiffness[k] * xc;
            }
        }
    }

    /// Unknown index of vertex `v`'s first DOF, `None` when pinned.
    pub fn unknown_of(&self, v: usize) -> Option<usize> {
        match self.free_index.get(v) {
            Some(&i) if i != u32::MAX => Some(3 * i as usize),
            _ => None,
        }
    }

    /// The free vertices, in unknown order.
    pub fn free_vertices(&self) -> &[u32] {
        &self.free_vertices
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::Material;
    use crate::mesh::Mesh;

    #[test]
    fn a_build_reads_zero_and_an_unfilled_build_fills_as_it_does() {
        let coarse = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
        let fine = Mesh::grid(6, 5, 1.0, 1.0).unwrap();
        let assembly = |m: &Mesh| Assembly::new(m, &Material::default(), m.positions()).unwrap();
        let (a, b) = (assembly(&coarse), assembly(&fine));
        let pins = |m: &Mesh| (0..m.vertex_count()).map(|v| v < 3).collect::<Vec<_>>();
        // Each system first built and filled for the other sheet, so the rebuilt one
        // reuses tables that held values.
        let (mut public, mut unfilled) = (ReducedSystem::default(), ReducedSystem::default());
        for system in [&mut public, &mut unfilled] {
            system.build(&a, &pins(&coarse), (0, 0));
            system.fill(&a, 1.0, 1.0);
        }
        public.build(&b, &pins(&fine), (1, 0));
        assert!(public.matrix.values().iter().all(|&v| v == 0.0));
        assert!(public.stiffness_values.iter().all(|&v| v == 0.0));
        unfilled.build_unfilled(&b, &pins(&fine), (1, 0));
        public.fill(&b, 1.5, 0.25);
        unfilled.fill(&b, 1.5, 0.25);
        assert_eq!(public.matrix, unfilled.matrix);
        assert_eq!(public.stiffness_values, unfilled.stiffness_values);
    }
}
