//! A sparse kernel in four bytes per nonzero, stored by columns: each entry is a 16-bit row
//! offset within a window of its column and a 16-bit weight relative to its row's largest.
//!
//! Advice on a large kernel is bound by memory and by the scatter's read-modify-write of the
//! output: the f32 kernel streams 8 bytes per nonzero (a `u32` column, an `f32` weight) and
//! adds each into the output. This one streams 4 and gathers instead: for each recipient
//! state it sums `h(x_j) psi(x_j, x_i)` over the sender states that advise it, in a
//! register, with no store in the inner loop. A column's entries are cut into *segments*,
//! each spanning at most 65,536 rows from its own base row, so any kernel can be stored; a
//! chain-of-sight column (locations within sight of one location) is one or two segments.
//! Weights are quantised per sender row to `q = round(65535 w / w_max)`: each entry is off
//! by at most `w_max / 131070`, so an advice entry `out(x_i) = sum_j h(x_j) psi(x_j, x_i)`
//! is off by at most `sum_j h(x_j) w_max(x_j) / 131070` over the rows that advise `x_i`
//! (tested against the f32 kernel, which stays the reference).

use crate::{Compatibility, SparseKernel};

/// Rows a segment may span from its base.
const SEGMENT_SPAN: u32 = 1 << 16;
/// The largest quantised weight.
const LEVELS: f32 = 65535.0;
/// Partial sums per column.
const LANES: usize = 8;

/// A [`SparseKernel`] quantised to four bytes per nonzero (see the module's text).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CompactKernel {
    rows: usize,
    /// Column `c`'s segments are `column_segments[c]..column_segments[c + 1]`.
    column_segments: Vec<u32>,
    /// Per segment: its base row.
    segment_base: Vec<u32>,
    /// Segment `s`'s entries are `segment_starts[s]..segment_starts[s + 1]`.
    segment_starts: Vec<u32>,
    /// Per entry: the row offset from its segment's base.
    offsets: Vec<u16>,
    /// Per entry: the quantised weight, in levels of its row.
    levels: Vec<u16>,
    /// Per row: the weight of one quantisation level (`w_max / 65535`).
    level: Vec<f32>,
    /// Rows with a uniform part, as in the f32 kernel.
    uniform: Vec<(u32, f32)>,
}

impl CompactKernel {
    /// The compact form of `kernel`. Entries lighter than half a level of their row
    /// (`w < w_max / 131070`) quantise to zero and are left out, within the error bound.
    pub fn new(kernel: &SparseKernel) -> Self {
        let (rows, columns) = (kernel.rows(), kernel.columns());
        // Quantise row by row, then lay the entries out by column (a counting sort, which
        // keeps each column's rows ascending).
        let mut level = Vec::with_capacity(rows);
        let mut per_column = vec![0u32; columns + 1];
        let mut quantised: Vec<(u32, u32, u16)> = Vec::with_capacity(kernel.nonzeros());
        for row in 0..rows {
            let (cols, weights) = kernel.row(row);
            let max = weights.iter().copied().fold(0.0f32, f32::max);
            level.push(if max > 0.0 { max / LEVELS } else { 0.0 });
            for (&c, &w) in cols.iter().zip(weights) {
                let q = (w / max * LEVELS).round();
                if q >= 1.0 {
                    per_column[c as usize + 1] += 1;
                    // At most LEVELS: fits 16 bits.
                    quantised.push((c, row as u32, q as u16));
                }
            }
        }
        for c in 0..columns {
            per_column[c + 1] += per_column[c];
        }
        let mut by_column = vec![(0u32, 0u16); quantised.len()];
        let mut next = per_column.clone();
        for (c, row, q) in quantised {
            by_column[next[c as usize] as usize] = (row, q);
            next[c as usize] += 1;
        }
        let mut k = CompactKernel {
            rows,
            column_segments: vec![0],
            segment_base: Vec::new(),
            segment_starts: vec![0],
            offsets: Vec::with_capacity(by_column.len()),
            levels: Vec::with_capacity(by_column.len()),
            level,
            uniform: kernel.uniform_parts().to_vec(),
        };
        for c in 0..columns {
            let mut base: Option<u32> = None;
            for &(row, q) in &by_column[per_column[c] as usize..per_column[c + 1] as usize] {
                let b = match base {
                    Some(b) if row - b < SEGMENT_SPAN => b,
                    _ => {
                        k.close_segment();
                        k.segment_base.push(row);
                        base = Some(row);
                        row
                    }
                };
                // Below SEGMENT_SPAN: fits 16 bits.
                k.offsets.push((row - b) as u16);
                k.levels.push(q);
            }
            k.close_segment();
            k.column_segments.push(k.segment_base.len() as u32);
        }
        k
    }

    /// Ends the open segment (if any) at the entries pushed so far.
    fn close_segment(&mut self) {
        if self.segment_starts.len() == self.segment_base.len() {
            self.segment_starts.push(self.offsets.len() as u32);
        }
    }

    /// Stored (nonzero) entries.
    pub fn nonzeros(&self) -> usize {
        self.offsets.len()
    }

    /// Bytes held by the kernel's arrays: 4 per nonzero, 4 per row and per column, 8 per
    /// segment.
    pub fn memory_bytes(&self) -> usize {
        2 * (self.offsets.len() + self.levels.len())
            + 4 * (self.column_segments.len()
                + self.level.len()
                + self.segment_base.len()
                + self.segment_starts.len()
                + 2 * self.uniform.len())
    }
}

impl Compatibility for CompactKernel {
    fn rows(&self) -> usize {
        self.rows
    }

    fn columns(&self) -> usize {
        self.column_segments.len() - 1
    }

    fn accumulate_transposed(&self, h: &[f32], out: &mut [f32]) {
        assert_eq!(h.len(), self.rows, "h must have one entry per kernel row");
        assert_eq!(
            out.len(),
            self.columns(),
            "out must have one entry per column"
        );
        // The sender mass per quantisation level of its row, padded by a segment's span so
        // that every window below is exactly one span long: a 16-bit offset is then within
        // it by its type, and the inner loop needs no bounds check.
        let mut per_level: Vec<f32> = Vec::with_capacity(self.rows + SEGMENT_SPAN as usize);
        per_level.extend(h.iter().zip(&self.level).map(|(&h, &l)| h * l));
        per_level.resize(self.rows + SEGMENT_SPAN as usize, 0.0);
        for (c, o) in out.iter_mut().enumerate() {
            let segments = self.column_segments[c] as usize..self.column_segments[c + 1] as usize;
            // Eight partial sums: one running sum would wait on its own additions.
            let mut lanes = [0.0f32; LANES];
            for s in segments {
                let entries = self.segment_starts[s] as usize..self.segment_starts[s + 1] as usize;
                // Offsets were taken from rows below `rows`.
                let base = self.segment_base[s] as usize;
                let window: &[f32; SEGMENT_SPAN as usize] = per_level
                    [base..base + SEGMENT_SPAN as usize]
                    .try_into()
                    .expect("a window of one span");
                let offsets = self.offsets[entries.clone()].chunks_exact(LANES);
                let levels = self.levels[entries].chunks_exact(LANES);
                let (tail_offsets, tail_levels) = (offsets.remainder(), levels.remainder());
                for (offsets, levels) in offsets.zip(levels) {
                    for lane in 0..LANES {
                        lanes[lane] += window[usize::from(offsets[lane])] * f32::from(levels[lane]);
                    }
                }
                for (lane, (&offset, &q)) in tail_offsets.iter().zip(tail_levels).enumerate() {
                    lanes[lane] += window[usize::from(offset)] * f32::from(q);
                }
            }
            *o += lanes.iter().sum::<f32>();
        }
        add_uniform_parts(&self.uniform, self.columns(), h, out);
    }

    /// The maximum over each column's entries of `h(x_j) * level(x_j) * q`, then over the
    /// uniform parts' `h(x_j) * w / columns`: exact when no row has both entries and a
    /// uniform part (the f32 kernel is exact for those too).
    fn maximise_transposed(&self, h: &[f32], out: &mut [f32]) {
        assert_eq!(h.len(), self.rows, "h must have one entry per kernel row");
        assert_eq!(
            out.len(),
            self.columns(),
            "out must have one entry per column"
        );
        let per_level: Vec<f32> = h.iter().zip(&self.level).map(|(&h, &l)| h * l).collect();
        for (c, o) in out.iter_mut().enumerate() {
            let segments = self.column_segments[c] as usize..self.column_segments[c + 1] as usize;
            for s in segments {
                let entries = self.segment_starts[s] as usize..self.segment_starts[s + 1] as usize;
                let base = self.segment_base[s] as usize;
                for (&offset, &q) in self.offsets[entries.clone()]
                    .iter()
                    .zip(&self.levels[entries])
                {
                    *o = o.max(per_level[base + usize::from(offset)] * f32::from(q));
                }
            }
        }
        let columns = self.columns() as f32;
        let floor = self
            .uniform
            .iter()
            .map(|&(row, w)| h[row as usize] * w / columns)
            .fold(0.0f32, f32::max);
        if floor > 0.0 {
            for o in out.iter_mut() {
                *o = o.max(floor);
            }
        }
    }
}

/// Spreads each uniform row's share of the sender mass evenly over every column.
pub(crate) fn add_uniform_parts(
    uniform: &[(u32, f32)],
    columns: usize,
    h: &[f32],
    out: &mut [f32],
) {
    let uniform_mass: f64 = uniform
        .iter()
        .map(|&(row, w)| f64::from(h[row as usize]) * f64::from(w))
        .sum();
    if uniform_mass > 0.0 {
        let share = (uniform_mass / columns as f64) as f32;
        for o in out.iter_mut() {
            *o += share;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random kernel whose rows span up to `span` columns (wider than a segment when
    /// `span` exceeds 65,536), with weights over five orders of magnitude.
    fn random_kernel(states: usize, per_row: usize, span: usize, seed: u64) -> SparseKernel {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let rows: Vec<Vec<(u32, f32)>> = (0..states)
            .map(|row| {
                let lo = row.saturating_sub(span / 2);
                let hi = (lo + span).min(states);
                (0..per_row)
                    .map(|_| {
                        let c = rng.random_range(lo..hi) as u32;
                        (c, 10f32.powf(rng.random_range(-5.0..0.0)))
                    })
                    .collect::<std::collections::BTreeMap<_, _>>()
                    .into_iter()
                    .collect()
            })
            .collect();
        SparseKernel::from_rows(states, rows)
            .unwrap()
            .with_uniform_parts([(3, 0.5)])
            .unwrap()
    }

    #[test]
    fn advice_on_the_compact_kernel_is_within_its_bound_of_the_f32_kernel() {
        for (states, per_row, span) in [(500, 40, 80), (200_000, 3, 150_000)] {
            let exact = random_kernel(states, per_row, span, 7);
            let compact = CompactKernel::new(&exact);
            let mut rng = ChaCha8Rng::seed_from_u64(8);
            let h: Vec<f32> = (0..states)
                .map(|_| {
                    if rng.random_bool(0.3) {
                        rng.random_range(0.0..1.0)
                    } else {
                        0.0
                    }
                })
                .collect();
            let (mut a, mut b) = (vec![0.0f32; states], vec![0.0f32; states]);
            exact.accumulate_transposed(&h, &mut a);
            compact.accumulate_transposed(&h, &mut b);
            // The bound, column by column, from the rows that hold each column.
            let mut bound = vec![0.0f64; states];
            for (row, &hw) in h.iter().enumerate() {
                let (cols, weights) = exact.row(row);
                let max = weights.iter().copied().fold(0.0f32, f32::max);
                for &c in cols {
                    bound[c as usize] += f64::from(hw) * f64::from(max) / 131_070.0;
                }
            }
            for j in 0..states {
                let err = f64::from((a[j] - b[j]).abs());
                let rounding = 1e-5 * f64::from(a[j].abs()) + 1e-9;
                assert!(
                    err <= bound[j] + rounding,
                    "column {j}: {} vs {}, bound {}",
                    a[j],
                    b[j],
                    bound[j]
                );
            }
            if span < SEGMENT_SPAN as usize {
                // One segment a column: 4 bytes a nonzero, 16 a row and column.
                let per_nonzero = compact.memory_bytes() as f64 / compact.nonzeros() as f64;
                let per_row = compact.nonzeros() as f64 / states as f64;
                assert!(per_nonzero <= 4.0 + 16.5 / per_row, "{per_nonzero}");
            }
        }
    }

    #[test]
    fn a_column_advised_from_rows_further_apart_than_a_segment_is_split() {
        let rows: Vec<Vec<(u32, f32)>> = (0..200_000)
            .map(|r| {
                if r % 70_000 == 0 || r == 199_999 {
                    vec![(5, 1.0)]
                } else {
                    vec![]
                }
            })
            .collect();
        let k = SparseKernel::from_rows(10, rows).unwrap();
        let compact = CompactKernel::new(&k);
        assert_eq!(compact.segment_base, vec![0, 70_000, 140_000]);
        let mut h = vec![0.0f32; 200_000];
        for (r, v) in [(0, 1.0), (70_000, 2.0), (140_000, 4.0), (199_999, 8.0)] {
            h[r] = v;
        }
        let mut out = vec![0.0f32; 10];
        compact.accumulate_transposed(&h, &mut out);
        assert_eq!(out[5], 15.0);
        assert_eq!(out.iter().filter(|&&o| o != 0.0).count(), 1);
    }

    #[test]
    fn every_entry_of_a_wide_row_lands_in_its_column() {
        let k = SparseKernel::from_rows(
            200_000,
            vec![vec![
                (0, 1.0),
                (70_000, 0.5),
                (140_000, 0.25),
                (199_999, 1.0),
            ]],
        )
        .unwrap();
        let compact = CompactKernel::new(&k);
        let mut out = vec![0.0f32; 200_000];
        compact.accumulate_transposed(&[2.0], &mut out);
        for (c, w) in [(0, 2.0), (70_000, 1.0), (140_000, 0.5), (199_999, 2.0)] {
            assert!((out[c] - w).abs() < 1e-4, "column {c}: {}", out[c]);
        }
        assert_eq!(out.iter().filter(|&&o| o != 0.0).count(), 4);
    }

    #[test]
    fn empty_rows_and_uniform_rows_carry_over() {
        let k = SparseKernel::from_rows(3, vec![vec![], vec![(1, 1.0)], vec![]])
            .unwrap()
            .with_uniform_rows([2])
            .unwrap();
        let compact = CompactKernel::new(&k);
        let (mut a, mut b) = (vec![0.0; 3], vec![0.0; 3]);
        k.accumulate_transposed(&[1.0, 1.0, 1.0], &mut a);
        compact.accumulate_transposed(&[1.0, 1.0, 1.0], &mut b);
        assert_eq!(a, b);
    }
}
