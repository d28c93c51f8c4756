//! The padded grid a cell search runs on: the map's cells with a border of one blocked cell
//! on every side, so that neighbours need no bounds checks and no division by the width.
//!
//! A cell holds its tentative distance: [`BLOCKED`] for a blocked (or border) cell, infinity
//! for a free one not reached yet. A search weighed by a [`WallCost`] keeps each cell's cost
//! beside its distance ([`WeightedCell`]): a relaxation reads both from one place, where two
//! arrays of the map's size cost two cache misses (the weighted search of 1000 x 1000 cells a
//! fifth faster so, the route plans of 500 robots on a 100 m map a quarter).

use crate::{FreeSpace, WallCost};
use std::ops::Range;

/// The tentative distance of a blocked (or border) cell: no relaxation improves it, so one
/// value says both what is free and how far it is.
pub(crate) const BLOCKED: f32 = f32::NEG_INFINITY;

/// What a search reads and writes of its padded grid.
pub(crate) trait SearchCells {
    /// The tentative distance of the padded cell `j`.
    fn distance(&self, j: usize) -> f32;
    /// Sets it.
    fn set_distance(&mut self, j: usize, d: f32);
    /// What a step into `j` costs per metre of its length.
    fn entering(&self, j: usize) -> f32;
    /// The largest [`entering`](Self::entering) of any cell.
    fn max_entering(&self) -> f32;
    /// Puts the cells of `range` back as the grid was made: infinity unless blocked.
    fn unreach(&mut self, range: Range<usize>);
    /// Cells, the border's included.
    fn cell_count(&self) -> usize;
}

/// The plain search's cells: a distance each, every step its length.
impl SearchCells for [f32] {
    #[inline(always)]
    fn distance(&self, j: usize) -> f32 {
        self[j]
    }

    #[inline(always)]
    fn set_distance(&mut self, j: usize, d: f32) {
        self[j] = d;
    }

    #[inline(always)]
    fn entering(&self, _j: usize) -> f32 {
        1.0
    }

    fn max_entering(&self) -> f32 {
        1.0
    }

    fn unreach(&mut self, range: Range<usize>) {
        self[range].iter_mut().for_each(unreach);
    }

    fn cell_count(&self) -> usize {
        self.len()
    }
}

/// A cell of a weighted search: its tentative distance and its wall cost per metre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WeightedCell {
    distance: f32,
    cost: f32,
}

/// The weighted search's cells (the largest cost given by their [`WallCost`]).
pub(crate) struct Weighted<'a> {
    pub(crate) cells: &'a mut [WeightedCell],
    pub(crate) max_cost: f32,
}

impl SearchCells for Weighted<'_> {
    #[inline(always)]
    fn distance(&self, j: usize) -> f32 {
        self.cells[j].distance
    }

    #[inline(always)]
    fn set_distance(&mut self, j: usize, d: f32) {
        self.cells[j].distance = d;
    }

    #[inline(always)]
    fn entering(&self, j: usize) -> f32 {
        self.cells[j].cost
    }

    fn max_entering(&self) -> f32 {
        self.max_cost
    }

    fn unreach(&mut self, range: Range<usize>) {
        self.cells[range]
            .iter_mut()
            .for_each(|c| unreach(&mut c.distance));
    }

    fn cell_count(&self) -> usize {
        self.cells.len()
    }
}

fn unreach(d: &mut f32) {
    if *d != BLOCKED {
        *d = f32::INFINITY;
    }
}

/// The padded grid of a plain search not begun.
pub(crate) fn plain_grid(free: &FreeSpace) -> Vec<f32> {
    let (w, h) = (free.width(), free.height());
    let pw = w + 2;
    let mut pd = Vec::with_capacity(pw * (h + 2));
    pd.resize(pw + 1, BLOCKED);
    for row in free.as_slice().chunks_exact(w) {
        pd.extend(
            row.iter()
                .map(|&ok| if ok { f32::INFINITY } else { BLOCKED }),
        );
        // This row's right border and the next one's left.
        pd.extend([BLOCKED, BLOCKED]);
    }
    pd.resize(pw * (h + 2), BLOCKED);
    pd
}

/// The padded grid of a search weighed by `cost` (built for `free`'s grid) not begun.
pub(crate) fn weighted_grid(free: &FreeSpace, cost: &WallCost) -> Vec<WeightedCell> {
    (plain_grid(free).into_iter())
        .zip(cost.padded())
        .map(|(distance, &cost)| WeightedCell { distance, cost })
        .collect()
}
