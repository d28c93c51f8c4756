//! Sparse compatibility kernels in compressed-row form.

use thiserror::Error;

use crate::compact_kernel::add_uniform_parts;
use crate::Compatibility;

/// A kernel row could not be stored.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KernelError {
    /// A column index is not below the number of columns.
    #[error("row {row}: column {column} is out of range for {columns} columns")]
    ColumnOutOfRange {
        /// Row holding the entry.
        row: usize,
        /// The offending column.
        column: u32,
        /// Number of columns of the kernel.
        columns: usize,
    },
    /// A weight is NaN, infinite or negative.
    #[error("row {row}, column {column}: weight {value} is not a finite non-negative number")]
    BadWeight {
        /// Row holding the entry.
        row: usize,
        /// Column of the entry.
        column: u32,
        /// The offending value.
        value: f32,
    },
    /// A row marked uniform also has explicit entries.
    #[error("row {row} is marked uniform but has {entries} explicit entries")]
    UniformRowNotEmpty {
        /// The row.
        row: usize,
        /// Its explicit entries.
        entries: usize,
    },
    /// A row marked uniform is not a row of the kernel.
    #[error("row {row} is marked uniform, but the kernel has {rows} rows")]
    UniformRowOutOfRange {
        /// The row.
        row: usize,
        /// Rows of the kernel.
        rows: usize,
    },
    /// The kernel would have more nonzeros than a `u32` offset can address.
    #[error("more than {} nonzeros", u32::MAX)]
    TooLarge,
}

/// A non-negative compatibility `psi(x_j, x_i)` stored as compressed rows (CSR): row `x_j`
/// holds the states `x_i` it is compatible with and their weights.
///
/// Memory is 8 bytes per nonzero (a `u32` column and an `f32` weight) plus 4 bytes per row.
/// It is never densified.
///
/// A row may also have a *uniform part*: `psi(x_j, x_i) += w / columns()` for every `x_i`
/// (with `w = 1` and no entries, a sender state that advises nothing). It is stored as the
/// row and its weight (8 bytes), not as a dense row, and costs one addition per message.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseKernel {
    columns: usize,
    row_starts: Vec<u32>,
    cols: Vec<u32>,
    weights: Vec<f32>,
    /// Rows with a uniform part `weight / columns` on every column, ascending by row.
    uniform: Vec<(u32, f32)>,
}

impl SparseKernel {
    /// Builds a kernel with `columns` columns from its rows, each a list of `(column, weight)`.
    /// Zero weights are dropped; columns within a row are sorted.
    pub fn from_rows<R>(columns: usize, rows: R) -> Result<Self, KernelError>
    where
        R: IntoIterator,
        R::Item: IntoIterator<Item = (u32, f32)>,
    {
        let mut kernel = SparseKernel {
            columns,
            row_starts: vec![0],
            cols: Vec::new(),
            weights: Vec::new(),
            uniform: Vec::new(),
        };
        let mut row_buf: Vec<(u32, f32)> = Vec::new();
        for (row, entries) in rows.into_iter().enumerate() {
            row_buf.clear();
            for (column, value) in entries {
                if column as usize >= columns {
                    return Err(KernelError::ColumnOutOfRange {
                        row,
                        column,
                        columns,
                    });
                }
                if !(value.is_finite() && value >= 0.0) {
                    return Err(KernelError::BadWeight { row, column, value });
                }
                if value > 0.0 {
                    row_buf.push((column, value));
                }
            }
            row_buf.sort_unstable_by_key(|&(c, _)| c);
            kernel.cols.extend(row_buf.iter().map(|&(c, _)| c));
            kernel.weights.extend(row_buf.iter().map(|&(_, w)| w));
            let end = u32::try_from(kernel.cols.len()).map_err(|_| KernelError::TooLarge)?;
            kernel.row_starts.push(end);
        }
        Ok(kernel)
    }

    /// Marks `rows` as uniform (they must have no explicit entries): a sender in such a
    /// state recommends every recipient state alike.
    pub fn with_uniform_rows(
        self,
        rows: impl IntoIterator<Item = usize>,
    ) -> Result<Self, KernelError> {
        let rows: Vec<usize> = rows.into_iter().collect();
        for &row in &rows {
            let entries = self.row_checked(row)?.0.len();
            if entries > 0 {
                return Err(KernelError::UniformRowNotEmpty { row, entries });
            }
        }
        self.with_uniform_parts(rows.into_iter().map(|r| (r, 1.0)))
    }

    /// Adds a uniform part to rows: `psi(x_j, x_i) += weight / columns()` for every `x_i`,
    /// on top of the row's explicit entries. A row given twice gets the sum of its weights.
    pub fn with_uniform_parts(
        mut self,
        parts: impl IntoIterator<Item = (usize, f32)>,
    ) -> Result<Self, KernelError> {
        for (row, weight) in parts {
            self.row_checked(row)?;
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(KernelError::BadWeight {
                    row,
                    column: u32::MAX,
                    value: weight,
                });
            }
            if weight > 0.0 {
                // rows() fits a u32: it is bounded by the u32 row offsets.
                self.uniform.push((row as u32, weight));
            }
        }
        self.uniform.sort_unstable_by_key(|&(r, _)| r);
        self.uniform.dedup_by(|later, first| {
            let same = later.0 == first.0;
            if same {
                first.1 += later.1;
            }
            same
        });
        Ok(self)
    }

    /// The rows with a uniform part and its weight, ascending by row.
    pub fn uniform_parts(&self) -> &[(u32, f32)] {
        &self.uniform
    }

    /// The weight of a row's uniform part (0 when it has none).
    pub fn uniform_weight(&self, row: usize) -> f32 {
        self.uniform
            .binary_search_by_key(&(row as u32), |&(r, _)| r)
            .map_or(0.0, |i| self.uniform[i].1)
    }

    /// Whether a row is uniform over all columns and nothing else.
    pub fn is_uniform_row(&self, row: usize) -> bool {
        self.uniform_weight(row) > 0.0 && self.row(row).0.is_empty()
    }

    fn row_checked(&self, row: usize) -> Result<(&[u32], &[f32]), KernelError> {
        if row >= self.rows() {
            return Err(KernelError::UniformRowOutOfRange {
                row,
                rows: self.rows(),
            });
        }
        Ok(self.row(row))
    }

    /// Number of rows (states of the sender `x_j`).
    pub fn rows(&self) -> usize {
        self.row_starts.len() - 1
    }

    /// Number of columns (states of the recipient `x_i`).
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Number of stored (nonzero) entries.
    pub fn nonzeros(&self) -> usize {
        self.cols.len()
    }

    /// Bytes held by the kernel's arrays.
    pub fn memory_bytes(&self) -> usize {
        (self.row_starts.len() + self.cols.len() + self.weights.len() + 2 * self.uniform.len()) * 4
    }

    /// The columns and weights of one row.
    pub fn row(&self, row: usize) -> (&[u32], &[f32]) {
        let start = self.row_starts[row] as usize;
        let end = self.row_starts[row + 1] as usize;
        (&self.cols[start..end], &self.weights[start..end])
    }

    /// The column a row weighs most (ties to the lower column); `None` for a row with no
    /// explicit entry.
    pub fn row_peak(&self, row: usize) -> Option<usize> {
        let (columns, weights) = self.row(row);
        (columns.iter().zip(weights))
            .fold(None, |best: Option<(u32, f32)>, (&c, &w)| match best {
                Some(b) if b.1 >= w => Some(b),
                _ => Some((c, w)),
            })
            .map(|(c, _)| c as usize)
    }

    /// The walk of peaks from `row` in a square kernel: the peak of `row`, the peak of that
    /// one's row, and so on until a uniform row, a column met twice, or `most` columns. For
    /// chain-of-sight, the places a chain whose end stands at `row` still needs.
    pub fn peaks_from(&self, row: usize, most: usize) -> Vec<usize> {
        let mut peaks = Vec::new();
        let mut at = row;
        while peaks.len() < most && at < self.rows() && !self.is_uniform_row(at) {
            match self.row_peak(at) {
                Some(next) if next != at && !peaks.contains(&next) => {
                    peaks.push(next);
                    at = next;
                }
                _ => break,
            }
        }
        peaks
    }

    /// `out(x_i) += sum_{x_j} h(x_j) psi(x_j, x_i)`: the un-normalised sum of Eq. 2.
    ///
    /// # Panics
    /// If `h` does not have `rows()` entries or `out` does not have `columns()` entries.
    pub fn accumulate_transposed(&self, h: &[f32], out: &mut [f32]) {
        assert_eq!(h.len(), self.rows(), "h must have one entry per kernel row");
        assert_eq!(
            out.len(),
            self.columns,
            "out must have one entry per column"
        );
        for (row, &weight) in h.iter().enumerate() {
            if weight == 0.0 {
                continue;
            }
            let start = self.row_starts[row] as usize;
            let end = self.row_starts[row + 1] as usize;
            scatter_row(
                weight,
                &self.cols[start..end],
                &self.weights[start..end],
                out,
            );
        }
        add_uniform_parts(&self.uniform, self.columns, h, out);
    }
}

impl SparseKernel {
    /// [`Compatibility::maximise_transposed`]: exact also for a row with both explicit
    /// entries and a uniform part (their sum is the row's weight on those columns).
    pub fn maximise_transposed(&self, h: &[f32], out: &mut [f32]) {
        assert_eq!(h.len(), self.rows(), "h must have one entry per kernel row");
        assert_eq!(
            out.len(),
            self.columns,
            "out must have one entry per column"
        );
        let share = |w: f32| w / self.columns as f32;
        let mut uniform = self.uniform.iter().peekable();
        let mut floor = 0.0f32;
        for (row, &weight) in h.iter().enumerate() {
            let part = match uniform.peek() {
                Some(&&(r, w)) if r as usize == row => {
                    uniform.next();
                    share(w)
                }
                _ => 0.0,
            };
            if weight == 0.0 {
                continue;
            }
            floor = floor.max(weight * part);
            let start = self.row_starts[row] as usize;
            let end = self.row_starts[row + 1] as usize;
            for (&col, &w) in self.cols[start..end].iter().zip(&self.weights[start..end]) {
                let o = &mut out[col as usize];
                *o = o.max(weight * (w + part));
            }
        }
        if floor > 0.0 {
            for o in out.iter_mut() {
                *o = o.max(floor);
            }
        }
    }
}

impl Compatibility for SparseKernel {
    fn rows(&self) -> usize {
        SparseKernel::rows(self)
    }

    fn columns(&self) -> usize {
        SparseKernel::columns(self)
    }

    fn accumulate_transposed(&self, h: &[f32], out: &mut [f32]) {
        SparseKernel::accumulate_transposed(self, h, out)
    }

    fn maximise_transposed(&self, h: &[f32], out: &mut [f32]) {
        SparseKernel::maximise_transposed(self, h, out)
    }
}

/// `out[cols[k]] += weight * weights[k]` for every `k`.
///
/// Columns were checked against `out.len()` at construction, so indexing cannot fail.
/// A four-way unrolled version measured no faster (within the noise of a shared machine),
/// so the plain loop stays.
#[inline]
fn scatter_row(weight: f32, cols: &[u32], weights: &[f32], out: &mut [f32]) {
    for (&col, &w) in cols.iter().zip(weights) {
        out[col as usize] += weight * w;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_column_is_reported_with_its_row() {
        let err = SparseKernel::from_rows(2, vec![vec![(0, 1.0)], vec![(2, 1.0)]]).unwrap_err();
        assert_eq!(
            err,
            KernelError::ColumnOutOfRange {
                row: 1,
                column: 2,
                columns: 2
            }
        );
    }

    #[test]
    fn transposed_product_matches_the_dense_sum() {
        let k = SparseKernel::from_rows(3, vec![vec![(2, 0.5), (0, 0.5)], vec![(1, 1.0)]]).unwrap();
        let mut out = vec![0.0; 3];
        k.accumulate_transposed(&[0.25, 0.75], &mut out);
        assert_eq!(out, vec![0.125, 0.75, 0.125]);
        assert_eq!(k.row(0), (&[0u32, 2][..], &[0.5f32, 0.5][..]));
        assert_eq!(k.memory_bytes(), 3 * 4 + 3 * 8);
    }

    #[test]
    fn a_uniform_row_spreads_its_sender_mass_over_every_column() {
        let k = SparseKernel::from_rows(4, vec![vec![(0, 1.0)], vec![]])
            .unwrap()
            .with_uniform_rows([1])
            .unwrap();
        assert!(k.is_uniform_row(1) && !k.is_uniform_row(0));
        let mut out = vec![0.0; 4];
        k.accumulate_transposed(&[1.0, 2.0], &mut out);
        assert_eq!(out, vec![1.5, 0.5, 0.5, 0.5]);
    }

    #[test]
    fn a_uniform_part_adds_to_the_explicit_entries() {
        let k = SparseKernel::from_rows(2, vec![vec![(0, 0.5)]])
            .unwrap()
            .with_uniform_parts([(0, 0.25), (0, 0.25)])
            .unwrap();
        assert_eq!(k.uniform_weight(0), 0.5);
        assert!(!k.is_uniform_row(0));
        let mut out = vec![0.0; 2];
        k.accumulate_transposed(&[2.0], &mut out);
        assert_eq!(out, vec![1.5, 0.5]);
    }

    #[test]
    fn a_uniform_row_with_entries_is_refused() {
        let k = SparseKernel::from_rows(2, vec![vec![(0, 1.0)]]).unwrap();
        assert_eq!(
            k.with_uniform_rows([0]).unwrap_err(),
            KernelError::UniformRowNotEmpty { row: 0, entries: 1 }
        );
    }

    #[test]
    fn memory_is_at_most_eight_bytes_per_nonzero_plus_row_pointers() {
        let states = 10_000usize;
        let rows = (0..states).map(|r| {
            (0..100u32).map(move |k| ((r as u32 + 7 * k) % states as u32, 0.5 + k as f32))
        });
        let k = SparseKernel::from_rows(states, rows).unwrap();
        assert_eq!(k.nonzeros(), 1_000_000);
        assert!(k.memory_bytes() <= 8 * k.nonzeros() + 4 * (k.rows() + 1));
    }

    #[test]
    fn scatter_matches_a_plain_sum_on_rows_of_every_length() {
        // Rows of 0 to 9 entries against a sum written out per entry.
        let rows: Vec<Vec<(u32, f32)>> = (0..10u32)
            .map(|n| (0..n).map(|c| (c, 1.0 + c as f32 * n as f32)).collect())
            .collect();
        let k = SparseKernel::from_rows(10, rows.clone()).unwrap();
        let h: Vec<f32> = (0..10).map(|i| 0.1 * i as f32).collect();
        let mut out = vec![0.0f32; 10];
        k.accumulate_transposed(&h, &mut out);
        let mut expected = vec![0.0f32; 10];
        for (row, entries) in rows.iter().enumerate() {
            for &(c, w) in entries {
                expected[c as usize] += h[row] * w;
            }
        }
        assert_eq!(out, expected);
    }
}
