//! The one matrix type the solvers know: a symmetric sparse matrix in compressed sparse
//! column form with both triangles stored (so column i is also row i, which Gauss–Seidel
//! needs), row indices sorted within each column, and a pattern version that changes when
//! the pattern does (so a direct solver knows when to redo its symbolic analysis).

use crate::{Error, Result};

/// A symmetric sparse matrix, both triangles stored.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SymmetricCsc {
    /// Order of the matrix.
    pub n: usize,
    /// Column starts into `rows` / `values`, `n + 1` of them.
    pub col_ptr: Vec<usize>,
    /// Row index of each stored entry, sorted within a column.
    pub rows: Vec<usize>,
    /// The entries.
    pub values: Vec<f64>,
    /// Changes whenever `col_ptr` or `rows` change.
    pub pattern_version: u64,
}

impl SymmetricCsc {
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
        col_ptr: Vec<usize>,
        entries: &[(usize, usize, f64)],
    ) -> SymmetricCsc {
        let n = col_ptr.len().saturating_sub(1);
        let mut sorted = entries.to_vec();
        sorted.sort_by_key(|&(r, c, _)| (c, r));
        let mut m = SymmetricCsc {
            n,
            col_ptr,
            ..SymmetricCsc::default()
        };
        let mut col = 0;
        for (r, c, v) in sorted {
            while col < c {
                col += 1;
                m.col_ptr[col] = m.rows.len();
            }
            if m.rows.len() > m.col_ptr[c] && m.rows.last() == Some(&r) {
                if let Some(last) = m.values.last_mut() {
                    *last += v;
                }
                continue;
            }
            m.rows.push(r);
            m.values.push(v);
        }
        while col < n {
            col += 1;
            m.col_ptr[col] = m.rows.len();
        }
        m
    }

    /// Check the structure: `n + 1` column starts rising from 0 to the entry count, row
    /// indices in range and strictly increasing within each column, a value per entry.
    pub fn validate(&self) -> Result<()> {
        self.validate_pattern()?;
        if self.rows.len() != self.values.len() {
            return Err(Error::field(
                "matrix",
                format!(
                    "{} values for {} entries",
                    self.values.len(),
                    self.rows.len()
                ),
            ));
        }
        Ok(())
    }

    /// [`SymmetricCsc::validate`] without the values: the pattern alone, which is what a
    /// solver's [`prepare`](super::LinearSolver::prepare) reads.
    pub fn validate_pattern(&self) -> Result<()> {
        let bad = |reason: String| Err(Error::field("matrix", reason));
        if self.col_ptr.len() != self.n + 1 || self.col_ptr[0] != 0 {
            return bad(format!("needs {} column starts from 0", self.n + 1));
        }
        if self.col_ptr[self.n] != self.rows.len() {
            return bad("entry count disagrees with the column starts".into());
        }
        for c in 0..self.n {
            let (start, end) = (self.col_ptr[c], self.col_ptr[c + 1]);
            if end < start || end > self.rows.len() {
                return bad(format!("column {c} has a bad range"));
            }
            let rows = &self.rows[start..end];
            // Strictly increasing, so only the last row can reach `n`; one pass without an
            // early exit (two passes with one were a tenth of the first step's analysis).
            let increasing = rows.windows(2).fold(true, |ok, w| ok & (w[0] < w[1]));
            if !increasing || rows.last().is_some_and(|&r| r >= self.n) {
                return bad(format!(
                    "column {c}: rows must be below {} and strictly increasing",
                    self.n
                ));
            }
        }
        Ok(())
    }

    /// `y = A x`. A matrix that fails [`SymmetricCsc::validate`], or vectors of the wrong
    /// length, give `y = 0` (the solvers validate first and report the error).
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        if x.len() != self.n || y.len() != self.n || self.col_ptr.len() != self.n + 1 {
            return;
        }
        for c in 0..self.n {
            let xc = x[c];
            let (start, end) = (self.col_ptr[c], self.col_ptr[c + 1]);
            let (Some(rows), Some(values)) =
                (self.rows.get(start..end), self.values.get(start..end))
            else {
                return;
            };
            for (&r, &v) in rows.iter().zip(values) {
                if let Some(yr) = y.get_mut(r) {
                    *yr += v * xc;
                }
            }
        }
    }

    /// The diagonal (0 where no entry is stored, or where the structure is invalid).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n)
            .map(|c| {
                let range = match (self.col_ptr.get(c), self.col_ptr.get(c + 1)) {
                    (Some(&a), Some(&b)) if a <= b => a..b,
                    _ => return 0.0,
                };
                match self.rows.get(range.clone()).map(|r| r.binary_search(&c)) {
                    Some(Ok(k)) => self.values.get(range.start + k).copied().unwrap_or(0.0),
                    _ => 0.0,
                }
            })
            .collect()
    }

    /// The matrix as a dense row-major array (for tests and small dense checks; empty for
    /// a matrix that fails [`SymmetricCsc::validate`]).
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        if self.validate().is_err() {
            return Vec::new();
        }
        let mut d = vec![vec![0.0; self.n]; self.n];
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                d[self.rows[k]][c] += self.values[k];
            }
        }
        d
    }

    /// Matrix Market coordinate text (`symmetric`: the lower triangle, 1-based; a header
    /// with no entries for a matrix that fails [`SymmetricCsc::validate`]).
    pub fn to_matrix_market(&self) -> String {
        let mut lines = Vec::new();
        if self.validate().is_err() {
            return format!(
                "%%MatrixMarket matrix coordinate real symmetric\n{} {} 0\n",
                self.n, self.n
            );
        }
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                if self.rows[k] >= c {
                    lines.push(format!(
                        "{} {} {:e}",
                        self.rows[k] + 1,
                        c + 1,
                        self.values[k]
                    ));
                }
            }
        }
        format!(
            "%%MatrixMarket matrix coordinate real symmetric\n{} {} {}\n{}\n",
            self.n,
            self.n,
            lines.len(),
            lines.join("\n")
        )
    }
}
