//! The one matrix type the solvers know: a symmetric sparse matrix in compressed sparse
//! column form with both triangles stored (so column i is also row i, which Gauss–Seidel
//! needs) and row indices sorted within each column.
//!
//! The pattern is a value of its own, [`SparsityPattern`]: checked once when it is made,
//! never changed after, and shared (`Arc`) by every matrix of that pattern and by a
//! direct solver's analysis of it. A solver tells a pattern it has analysed by the
//! pointer, as faer's symbolic factorisations are shared: no version counter to keep in
//! step, and no comparison of index tables before a solve.

use std::sync::Arc;

use crate::{Error, Result};

/// The stored entries' places of a symmetric sparse matrix (both triangles), checked
/// when made: `n + 1` column starts rising from 0 to the entry count, rows below `n` and
/// strictly increasing within each column.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SparsityPattern {
    n: usize,
    col_ptr: Vec<usize>,
    rows: Vec<usize>,
}

impl SparsityPattern {
    /// The pattern of these column starts and row indices; refused (naming the column)
    /// when they do not make a pattern of order `n`.
    pub fn new(n: usize, col_ptr: Vec<usize>, rows: Vec<usize>) -> Result<SparsityPattern> {
        let bad = |reason: String| Err(Error::field("pattern", reason));
        if col_ptr.len() != n.saturating_add(1) || col_ptr[0] != 0 {
            return bad(format!(
                "needs {} column starts from 0",
                n.saturating_add(1)
            ));
        }
        if col_ptr[n] != rows.len() {
            return bad("entry count disagrees with the column starts".into());
        }
        for c in 0..n {
            let (start, end) = (col_ptr[c], col_ptr[c + 1]);
            if end < start || end > rows.len() {
                return bad(format!("column {c} has a bad range"));
            }
            let column = &rows[start..end];
            // Strictly increasing, so only the last row can reach `n`; one pass without an
            // early exit (two passes with one were a tenth of the first step's analysis).
            let increasing = column.windows(2).fold(true, |ok, w| ok & (w[0] < w[1]));
            if !increasing || column.last().is_some_and(|&r| r >= n) {
                return bad(format!(
                    "column {c}: rows must be below {n} and strictly increasing"
                ));
            }
        }
        Ok(SparsityPattern { n, col_ptr, rows })
    }

    /// [`SparsityPattern::new`] for tables the crate built to be valid (checked in debug
    /// builds).
    pub(crate) fn new_trusted(n: usize, col_ptr: Vec<usize>, rows: Vec<usize>) -> SparsityPattern {
        debug_assert!(SparsityPattern::new(n, col_ptr.clone(), rows.clone()).is_ok());
        SparsityPattern { n, col_ptr, rows }
    }

    /// The order of the matrix.
    pub fn order(&self) -> usize {
        self.n
    }

    /// Column starts into [`SparsityPattern::rows`], `n + 1` of them.
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// Row index of each stored entry, sorted within a column.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// The number of stored entries.
    pub fn entries(&self) -> usize {
        self.rows.len()
    }

    /// The tables, for a builder that refills their memory.
    pub(crate) fn into_tables(self) -> (Vec<usize>, Vec<usize>) {
        (self.col_ptr, self.rows)
    }
}

/// A symmetric sparse matrix, both triangles stored: a shared [`SparsityPattern`] and a
/// value per stored entry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SymmetricCsc {
    pattern: Arc<SparsityPattern>,
    values: Vec<f64>,
}

impl SymmetricCsc {
    /// The matrix of this pattern and these values, one per stored entry in the
    /// pattern's order; refused when the counts differ.
    pub fn new(pattern: Arc<SparsityPattern>, values: Vec<f64>) -> Result<SymmetricCsc> {
        if values.len() != pattern.entries() {
            return Err(Error::field(
                "values",
                format!("{} values for {} entries", values.len(), pattern.entries()),
            ));
        }
        Ok(SymmetricCsc { pattern, values })
    }

    /// [`SymmetricCsc::new`] for values the crate sized to the pattern.
    pub(crate) fn new_trusted(pattern: Arc<SparsityPattern>, values: Vec<f64>) -> SymmetricCsc {
        debug_assert_eq!(values.len(), pattern.entries());
        SymmetricCsc { pattern, values }
    }

    /// The matrix of these entries `(row, column, value)` (duplicates summed; each
    /// off-diagonal entry must be given in both orders). Refused: an entry whose row or
    /// column is not below `n` (the error names it), and an order whose column starts
    /// cannot be had.
    pub fn from_triplets(n: usize, entries: &[(usize, usize, f64)]) -> Result<SymmetricCsc> {
        if let Some((k, (r, c, _))) = entries
            .iter()
            .enumerate()
            .find(|(_, (r, c, _))| *r >= n || *c >= n)
        {
            return Err(Error::field(
                format!("entries[{k}]"),
                format!("({r}, {c}) must lie below the order {n}"),
            ));
        }
        let mut col_ptr = Vec::new();
        col_ptr
            .try_reserve_exact(n.saturating_add(1))
            .map_err(|_| Error::cannot_reserve("n", n))?;
        col_ptr.resize(n + 1, 0);
        Ok(SymmetricCsc::from_triplets_in_range(col_ptr, entries))
    }

    /// [`SymmetricCsc::from_triplets`] for entries known to lie below the order, with its
    /// column starts given (`n + 1` zeros).
    pub(crate) fn from_triplets_in_range(
        mut col_ptr: Vec<usize>,
        entries: &[(usize, usize, f64)],
    ) -> SymmetricCsc {
        let n = col_ptr.len().saturating_sub(1);
        let mut sorted = entries.to_vec();
        sorted.sort_by_key(|&(r, c, _)| (c, r));
        let (mut rows, mut values) = (Vec::new(), Vec::<f64>::new());
        let mut col = 0;
        for (r, c, v) in sorted {
            while col < c {
                col += 1;
                col_ptr[col] = rows.len();
            }
            if rows.len() > col_ptr[c] && rows.last() == Some(&r) {
                if let Some(last) = values.last_mut() {
                    *last += v;
                }
                continue;
            }
            rows.push(r);
            values.push(v);
        }
        while col < n {
            col += 1;
            col_ptr[col] = rows.len();
        }
        let pattern = Arc::new(SparsityPattern::new_trusted(n, col_ptr, rows));
        SymmetricCsc::new_trusted(pattern, values)
    }

    /// The order of the matrix.
    pub fn n(&self) -> usize {
        self.pattern.n
    }

    /// Column starts into [`SymmetricCsc::rows`] and [`SymmetricCsc::values`].
    pub fn col_ptr(&self) -> &[usize] {
        &self.pattern.col_ptr
    }

    /// Row index of each stored entry, sorted within a column.
    pub fn rows(&self) -> &[usize] {
        &self.pattern.rows
    }

    /// The stored entries, in the pattern's order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The stored entries to write (their count is the pattern's).
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// The pattern, shared with every matrix and analysis of it.
    pub fn pattern(&self) -> &Arc<SparsityPattern> {
        &self.pattern
    }

    /// The values taken out, leaving none (see [`SymmetricCsc::attach_values`]).
    pub(crate) fn detach_values(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.values)
    }

    /// Values given back after [`SymmetricCsc::detach_values`], one per entry.
    pub(crate) fn attach_values(&mut self, values: Vec<f64>) {
        debug_assert_eq!(values.len(), self.pattern.entries());
        self.values = values;
    }

    /// The pattern and values taken apart, for a builder that refills their memory.
    pub(crate) fn into_parts(self) -> (Arc<SparsityPattern>, Vec<f64>) {
        (self.pattern, self.values)
    }

    /// `y = A x`. Vectors of the wrong length give `y = 0` (the solvers check them first
    /// and report the error).
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        let (n, col_ptr, rows) = (self.n(), self.col_ptr(), self.rows());
        if x.len() != n || y.len() != n {
            return;
        }
        for c in 0..n {
            let xc = x[c];
            let (start, end) = (col_ptr[c], col_ptr[c + 1]);
            for (&r, &v) in rows[start..end].iter().zip(&self.values[start..end]) {
                y[r] += v * xc;
            }
        }
    }

    /// The diagonal (0 where no entry is stored).
    pub fn diagonal(&self) -> Vec<f64> {
        let (col_ptr, rows) = (self.col_ptr(), self.rows());
        (0..self.n())
            .map(|c| {
                let range = col_ptr[c]..col_ptr[c + 1];
                match rows[range.clone()].binary_search(&c) {
                    Ok(k) => self.values[range.start + k],
                    Err(_) => 0.0,
                }
            })
            .collect()
    }

    /// The matrix in dense form (for small dense checks and the dense normalisations).
    pub fn to_dense(&self) -> nalgebra::DMatrix<f64> {
        let (n, col_ptr, rows) = (self.n(), self.col_ptr(), self.rows());
        let mut d = nalgebra::DMatrix::zeros(n, n);
        for c in 0..n {
            for k in col_ptr[c]..col_ptr[c + 1] {
                d[(rows[k], c)] += self.values[k];
            }
        }
        d
    }

    /// A dense matrix as CSC: its symmetric part `(D + Dᵀ) / 2`, both triangles, exact
    /// zeros dropped; a matrix that is not square is read as its leading square block.
    pub fn from_dense(d: &nalgebra::DMatrix<f64>) -> SymmetricCsc {
        let n = d.nrows().min(d.ncols());
        let (mut col_ptr, mut rows, mut values) =
            (Vec::with_capacity(n + 1), Vec::new(), Vec::new());
        col_ptr.push(0);
        for c in 0..n {
            for r in 0..n {
                let v = 0.5 * (d[(r, c)] + d[(c, r)]);
                if v != 0.0 {
                    rows.push(r);
                    values.push(v);
                }
            }
            col_ptr.push(rows.len());
        }
        let pattern = SparsityPattern::new_trusted(n, col_ptr, rows);
        SymmetricCsc::new_trusted(Arc::new(pattern), values)
    }

    /// Matrix Market coordinate text (`symmetric`: the lower triangle, 1-based).
    pub fn to_matrix_market(&self) -> String {
        let mut lines = Vec::new();
        let (col_ptr, rows) = (self.col_ptr(), self.rows());
        for c in 0..self.n() {
            for k in col_ptr[c]..col_ptr[c + 1] {
                if rows[k] >= c {
                    lines.push(format!("{} {} {:e}", rows[k] + 1, c + 1, self.values[k]));
                }
            }
        }
        format!(
            "%%MatrixMarket matrix coordinate real symmetric\n{} {} {}\n{}\n",
            self.n(),
            self.n(),
            lines.len(),
            lines.join("\n")
        )
    }
}
