//! Geodesic distance through free space from one source cell to every cell.
//!
//! Dijkstra on the flat cell array, 8-connected: a straight step costs one resolution, a
//! diagonal one `sqrt 2` resolutions, and a diagonal step needs both side cells free (no
//! cutting of corners). The queue is a ring of buckets one straight step wide (Dial's
//! algorithm): pushing and popping cost O(1), against O(log n) for a binary heap.
//!
//! [`DistanceField::weighted`] multiplies every step by the [`WallCost`] of the cell it
//! enters: the same search, its distances in cost-weighted metres, for plans that keep off
//! the walls. A [`SearchGrid`] keeps the search's padded grid (for a weighted search, each
//! cell's cost beside its distance) between bounded searches over one free space, so that
//! each costs the region it searches, not the map.

use crate::bucket_queue::BucketQueue;
use crate::search_cells::{
    plain_grid, weighted_grid, SearchCells, Weighted, WeightedCell, BLOCKED,
};
use crate::{Cell, FreeSpace, Point, WallCost};
use std::f32::consts::SQRT_2;
use std::sync::Arc;

/// Geodesic distances in metres from a source to every cell; `f32::INFINITY` where the
/// source cannot reach. A [`bounded`](DistanceField::toward) field holds only the
/// cells within its [`limit`](DistanceField::limit), in the smallest window of the grid that
/// contains them: every distance it gives is exact, and infinity beyond the limit means "not
/// searched", not "unreachable".
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    source: Cell,
    /// The window held: its lower-left cell and size.
    window: Window,
    /// The largest distance searched; infinite when the whole grid was.
    limit: f32,
    dist: Vec<f32>,
}

/// The part of the grid a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Window {
    x0: usize,
    y0: usize,
    width: usize,
    height: usize,
}

/// Where a bounded search may stop: once the cell `reach` is settled at distance `d`, every
/// cell up to `d * factor + slack_m` is settled too, and the search ends there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchBound {
    /// The cell that must be reached (a robot's).
    pub reach: Cell,
    /// How much farther than `reach` to search, as a multiple of its distance.
    pub factor: f32,
    /// And in metres (cost-weighted, for a weighted field).
    pub slack_m: f32,
}

impl DistanceField {
    /// Distances from a source cell. The source itself may lie outside free space (a robot
    /// pushed against a wall): it is seeded anyway and the search leaves it into free cells.
    /// A source off the map reaches nothing.
    pub fn from_cell(free: &FreeSpace, source: Cell) -> DistanceField {
        dijkstra(free, None, source, None)
    }

    /// Cost-weighted distances from a source cell: each step costs its length times the
    /// [`WallCost`] of the cell it enters, so the field descends along the middle of passages
    /// where it can. Panics if `cost` was built for a grid of another size.
    pub fn weighted(free: &FreeSpace, cost: &WallCost, source: Cell) -> DistanceField {
        Self::toward(free, Some(cost), source, None)
    }

    /// [`from_cell`](Self::from_cell) or, with a cost, [`weighted`](Self::weighted),
    /// searched only as far as `bound` says (the whole grid without one, or when its cell is
    /// never reached): a plan for one robot on a big map costs the region between it and its
    /// target, not the map. Panics if `cost` was built for a grid of another size.
    pub fn toward(
        free: &FreeSpace,
        cost: Option<&WallCost>,
        source: Cell,
        bound: Option<SearchBound>,
    ) -> DistanceField {
        check_cost(free, cost);
        dijkstra(free, cost, source, bound)
    }

    /// Distances from the cell containing a map-frame point; `None` when it is off the map.
    pub fn from_point(free: &FreeSpace, p: Point) -> Option<DistanceField> {
        free.cell_of(p).map(|c| Self::from_cell(free, c))
    }

    /// Distance of a cell in metres; infinite when unreachable, beyond the limit or off the
    /// map.
    pub fn distance(&self, cell: Cell) -> f32 {
        let w = &self.window;
        let (x, y) = (cell.x as usize, cell.y as usize);
        if x >= w.x0 && y >= w.y0 && x - w.x0 < w.width && y - w.y0 < w.height {
            self.dist[(y - w.y0) * w.width + (x - w.x0)]
        } else {
            f32::INFINITY
        }
    }

    /// The distances held, row by row over the window (the whole grid for an unbounded
    /// field, `y * width + x`).
    pub fn as_slice(&self) -> &[f32] {
        &self.dist
    }

    /// The largest distance searched: infinite when the whole grid was, so that an infinite
    /// [`distance`](Self::distance) is final only then, or below it.
    pub fn limit(&self) -> f32 {
        self.limit
    }

    /// Whether the field's answer for `cell` is final: a distance, or unreachable for sure.
    pub fn covers(&self, cell: Cell) -> bool {
        self.limit.is_infinite() || self.distance(cell).is_finite()
    }

    /// The source cell.
    pub fn source(&self) -> Cell {
        self.source
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }
}

/// Dijkstra with a [`BucketQueue`] one straight step wide: a relaxation adds at least one
/// straight step (a wall cost multiplies steps by at least 1), and the distances are a binary
/// heap's bit for bit. It runs on a padded grid ([`crate::search_cells`]) made for it.
fn dijkstra(
    free: &FreeSpace,
    cost: Option<&WallCost>,
    source: Cell,
    bound: Option<SearchBound>,
) -> DistanceField {
    match cost {
        None => dijkstra_over(&mut plain_grid(free)[..], free, source, bound).0,
        Some(cost) => {
            let mut cells = weighted_grid(free, cost);
            let mut grid = Weighted {
                cells: &mut cells,
                max_cost: cost.max_multiplier(),
            };
            dijkstra_over(&mut grid, free, source, bound).0
        }
    }
}

/// The search over `cells`, a padded grid of `free` not begun, and the part of it the search
/// wrote, to be restored before the grid serves again: `None` when nothing was. A blocked
/// source (a robot pushed against a wall) is seeded anyway and counts as free once seeded: a
/// diagonal step past its corner is never shorter than the straight step out of it.
fn dijkstra_over<C: SearchCells + ?Sized>(
    cells: &mut C,
    free: &FreeSpace,
    source: Cell,
    bound: Option<SearchBound>,
) -> (DistanceField, Option<Written>) {
    let (w, h) = (free.width(), free.height());
    let whole = Window {
        x0: 0,
        y0: 0,
        width: w,
        height: h,
    };
    let mut field = DistanceField {
        width: w,
        height: h,
        source,
        window: whole,
        limit: f32::INFINITY,
        dist: Vec::new(),
    };
    if (source.x as usize) >= w || (source.y as usize) >= h {
        field.dist = vec![f32::INFINITY; w * h];
        return (field, None);
    }
    let pw = w + 2;
    let padded = |c: Cell| (c.y as usize + 1) * pw + c.x as usize + 1;
    let stop = bound
        .filter(|b| (b.reach.x as usize) < w && (b.reach.y as usize) < h)
        .map(|b| Stop {
            reach: padded(b.reach),
            factor: b.factor,
            slack: b.slack_m,
        });
    let s = padded(source);
    let source_was = cells.distance(s);
    let searched = search(cells, pw, free.resolution() as f32, s, stop);
    field.limit = searched.limit;
    (field.window, field.dist) = kept(cells, pw, &searched, whole);
    let written = Written {
        source: (s, source_was),
        settled: searched.settled.filter(|_| searched.limit.is_finite()),
    };
    (field, Some(written))
}

/// What a search wrote into its padded grid: the source cell (padded index, and the value it
/// held before), and every cell of the box of settled cells grown by one (the tentative cells
/// are their neighbours); without a box (an unbounded search), every cell.
struct Written {
    source: (usize, f32),
    settled: Option<(usize, usize)>,
}

impl Written {
    /// Puts `cells` (rows of `pw`) back as they were made.
    fn restore<C: SearchCells + ?Sized>(&self, cells: &mut C, pw: usize) {
        match self.settled {
            Some((lo, hi)) => {
                let (x0, x1) = (lo % pw - 1, hi % pw + 1);
                for y in lo / pw - 1..=hi / pw + 1 {
                    cells.unreach(y * pw + x0..y * pw + x1 + 1);
                }
            }
            None => cells.unreach(0..cells.cell_count()),
        }
        let (s, was) = self.source;
        cells.set_distance(s, was);
    }
}

/// A padded grid kept between searches over one free space (weighed by one wall cost, when
/// made [`weighted`](SearchGrid::weighted)), so that a bounded search costs the region it
/// searches, not the map: [`DistanceField::toward`] builds a grid of the whole map for each
/// search, which on a map of millions of cells costs more than a search of a few rooms. Gives
/// the same fields as [`DistanceField::toward`], bit for bit.
#[derive(Debug)]
pub struct SearchGrid {
    free: Arc<FreeSpace>,
    cells: GridCells,
}

#[derive(Debug)]
enum GridCells {
    Plain(Vec<f32>),
    /// The cells, and the largest cost their wall cost gives.
    Weighted(Vec<WeightedCell>, f32),
}

impl SearchGrid {
    /// A grid for plain searches over `free` (one `f32` per cell, and a border).
    pub fn new(free: Arc<FreeSpace>) -> SearchGrid {
        let cells = GridCells::Plain(plain_grid(&free));
        SearchGrid { free, cells }
    }

    /// A grid for searches over `free` weighed by `cost` (two `f32`s per cell, and a
    /// border). Panics if `cost` was built for a grid of another size.
    pub fn weighted(free: Arc<FreeSpace>, cost: &WallCost) -> SearchGrid {
        check_cost(&free, Some(cost));
        let cells = GridCells::Weighted(weighted_grid(&free, cost), cost.max_multiplier());
        SearchGrid { free, cells }
    }

    /// The free space searched.
    pub fn free(&self) -> &Arc<FreeSpace> {
        &self.free
    }

    /// [`DistanceField::toward`] over this grid's free space, with its wall cost.
    pub fn toward(&mut self, source: Cell, bound: Option<SearchBound>) -> DistanceField {
        let free = &self.free;
        match &mut self.cells {
            GridCells::Plain(cells) => search_and_restore(&mut cells[..], free, source, bound),
            GridCells::Weighted(cells, max_cost) => {
                let mut grid = Weighted {
                    cells,
                    max_cost: *max_cost,
                };
                search_and_restore(&mut grid, free, source, bound)
            }
        }
    }
}

/// The search over `cells`, left as it found them.
fn search_and_restore<C: SearchCells + ?Sized>(
    cells: &mut C,
    free: &FreeSpace,
    source: Cell,
    bound: Option<SearchBound>,
) -> DistanceField {
    let (field, written) = dijkstra_over(cells, free, source, bound);
    if let Some(written) = written {
        written.restore(cells, free.width() + 2);
    }
    field
}

/// Panics unless `cost` (when given) was built for a grid of `free`'s size.
fn check_cost(free: &FreeSpace, cost: Option<&WallCost>) {
    if let Some(cost) = cost {
        let (w, h) = (free.width(), free.height());
        assert!(
            cost.width() == w && cost.height() == h,
            "a wall cost of {}x{} cells for a free space of {w}x{h}",
            cost.width(),
            cost.height()
        );
    }
}

/// What a field keeps of a finished search over the padded grid `cells`: for a bounded one
/// the window of its settled cells, each beyond the limit (or blocked) infinite; else all of
/// `whole`.
fn kept<C: SearchCells + ?Sized>(
    cells: &C,
    pw: usize,
    searched: &Searched,
    whole: Window,
) -> (Window, Vec<f32>) {
    let window = match searched.settled {
        Some((lo, hi)) if searched.limit.is_finite() => Window {
            x0: lo % pw - 1,
            y0: lo / pw - 1,
            width: hi % pw - lo % pw + 1,
            height: hi / pw - lo / pw + 1,
        },
        _ => whole,
    };
    let mut dist = Vec::with_capacity(window.width * window.height);
    for y in window.y0..window.y0 + window.height {
        let at = (y + 1) * pw + window.x0 + 1;
        dist.extend((at..at + window.width).map(|j| {
            let p = cells.distance(j);
            if p == BLOCKED || p > searched.limit {
                f32::INFINITY
            } else {
                p
            }
        }));
    }
    (window, dist)
}

/// A bounded search's stop, in padded cells.
#[derive(Debug, Clone, Copy)]
struct Stop {
    reach: usize,
    factor: f32,
    slack: f32,
}

/// What a search did: the distance up to which every cell is settled (infinite when it ran
/// out of cells), and the padded columns and rows spanned by the settled cells, as the
/// lowest and highest padded index of the box (`y * pw + x`).
struct Searched {
    limit: f32,
    settled: Option<(usize, usize)>,
}

/// The search itself over the padded grid `pd` (rows of `pw` cells), each step's length
/// multiplied by what entering the cell it enters costs; from the padded cell `s`, to the end
/// or to `stop`. Leaves the distances in `pd`: final up to the returned limit, tentative
/// beyond it.
fn search<C: SearchCells + ?Sized>(
    pd: &mut C,
    pw: usize,
    resolution: f32,
    s: usize,
    stop: Option<Stop>,
) -> Searched {
    let straight = resolution;
    let diagonal = straight * SQRT_2;
    let mut queue = BucketQueue::new(straight, diagonal * pd.max_entering());
    pd.set_distance(s, 0.0);
    queue.push(0.0, s);
    let mut limit = f32::INFINITY;
    let mut ran_out = true;
    // Only a bounded field keeps a window: a whole one needs no box.
    let mut settled = SettledBox::default();
    while let Some((d, i)) = queue.pop() {
        // The bucket holds distances from `bucket` straight steps on: once that is past the
        // limit, every cell up to the limit is settled.
        if limit.is_finite() && queue.bucket() as f32 * straight > limit {
            ran_out = false;
            break;
        }
        if d > pd.distance(i) {
            continue;
        }
        if let Some(stop) = stop.filter(|stop| stop.reach == i) {
            limit = d * stop.factor + stop.slack;
        }
        if stop.is_some() {
            settled.add(i, pw);
        }
        let free = |j: usize| pd.distance(j) != BLOCKED;
        let sides = [free(i - 1), free(i + 1), free(i - pw), free(i + pw)];
        // Inlined by force: the weighted search's was not, and cost a call per step.
        steps_out(
            i,
            pw,
            sides,
            (straight, diagonal),
            #[inline(always)]
            |j, step| {
                let nd = d + step * pd.entering(j);
                if nd < pd.distance(j) {
                    pd.set_distance(j, nd);
                    queue.push(nd, j);
                }
            },
        );
    }
    if ran_out {
        // Everything reachable is settled.
        limit = f32::INFINITY;
    }
    Searched {
        limit,
        settled: settled.corners(pw),
    }
}

/// Calls `step` with each step out of the padded cell `i` and its length: the four straight
/// ones, then each diagonal whose two side cells are free (no cutting of corners), given
/// whether the cells left, right, below and above are free.
#[inline(always)]
fn steps_out(
    i: usize,
    pw: usize,
    [left, right, down, up]: [bool; 4],
    (straight, diagonal): (f32, f32),
    mut step: impl FnMut(usize, f32),
) {
    step(i - 1, straight);
    step(i + 1, straight);
    step(i - pw, straight);
    step(i + pw, straight);
    if down {
        if left {
            step(i - pw - 1, diagonal);
        }
        if right {
            step(i - pw + 1, diagonal);
        }
    }
    if up {
        if left {
            step(i + pw - 1, diagonal);
        }
        if right {
            step(i + pw + 1, diagonal);
        }
    }
}

/// The smallest box of padded columns and rows holding every cell added.
struct SettledBox {
    x: (usize, usize),
    y: (usize, usize),
}

impl Default for SettledBox {
    fn default() -> Self {
        Self {
            x: (usize::MAX, 0),
            y: (usize::MAX, 0),
        }
    }
}

impl SettledBox {
    fn add(&mut self, i: usize, pw: usize) {
        let (x, y) = (i % pw, i / pw);
        self.x = (self.x.0.min(x), self.x.1.max(x));
        self.y = (self.y.0.min(y), self.y.1.max(y));
    }

    /// The lowest and highest padded index of the box, when a cell was added.
    fn corners(&self, pw: usize) -> Option<(usize, usize)> {
        (self.x.0 <= self.x.1).then(|| (self.y.0 * pw + self.x.0, self.y.1 * pw + self.x.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bucket_queue::pack;
    use crate::GridMap;

    fn open(w: usize, h: usize) -> FreeSpace {
        let map = GridMap::new(w, h, 1.0, Point::default(), vec![false; w * h]).unwrap();
        FreeSpace::inflate(&map, 0.0)
    }

    #[test]
    fn open_floor_gives_octile_distances() {
        let free = open(10, 10);
        let f = DistanceField::from_cell(&free, Cell::new(1, 1));
        assert_eq!(f.distance(Cell::new(1, 1)), 0.0);
        assert!((f.distance(Cell::new(5, 1)) - 4.0).abs() < 1e-5);
        let octile = 2.0 + 3.0 * std::f32::consts::SQRT_2;
        assert!((f.distance(Cell::new(4, 6)) - octile).abs() < 1e-4);
        assert!((f.distance(Cell::new(0, 0)) - std::f32::consts::SQRT_2).abs() < 1e-6);
    }

    #[test]
    fn a_diagonal_gap_between_two_walls_is_not_passable() {
        // Two blocks touching at a corner: (3,3) and (4,4) occupied. Going from (3,4) to
        // (4,3) must go around, never through the corner.
        let mut cells = vec![false; 64];
        cells[3 * 8 + 3] = true;
        cells[4 * 8 + 4] = true;
        let map = GridMap::new(8, 8, 1.0, Point::default(), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.0);
        let f = DistanceField::from_cell(&free, Cell::new(3, 4));
        assert!(f.distance(Cell::new(4, 3)) > 2.0);
        assert!(f.distance(Cell::new(4, 3)).is_finite());
    }

    #[test]
    fn off_map_source_reaches_nothing() {
        let free = open(4, 4);
        let f = DistanceField::from_cell(&free, Cell::new(9, 9));
        assert!(f.as_slice().iter().all(|d| d.is_infinite()));
        assert!(DistanceField::from_point(&free, Point::new(-1.0, 0.0)).is_none());
    }

    /// The textbook search the bucket queue replaced: a binary heap, exact order; each step
    /// times the cost of the cell it enters, when a cost is given.
    fn heap_dijkstra(free: &FreeSpace, cost: Option<&WallCost>, source: Cell) -> Vec<f32> {
        use crate::EIGHT_NEIGHBOURS;
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let (w, h) = (free.width() as i64, free.height() as i64);
        let ok = |x: i64, y: i64| free.is_free_xy(x, y);
        let straight = free.resolution() as f32;
        let mut dist = vec![f32::INFINITY; (w * h) as usize];
        let mut heap = BinaryHeap::new();
        let s = (source.y as i64 * w + source.x as i64) as usize;
        dist[s] = 0.0;
        heap.push(Reverse(pack(0.0, s)));
        while let Some(Reverse(key)) = heap.pop() {
            let d = f32::from_bits((key >> 32) as u32);
            let i = (key & 0xffff_ffff) as usize;
            if d > dist[i] {
                continue;
            }
            let (x, y) = (i as i64 % w, i as i64 / w);
            for (dx, dy) in EIGHT_NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                let diagonal = dx != 0 && dy != 0;
                if !ok(nx, ny) || (diagonal && !(ok(x + dx, y) && ok(x, y + dy))) {
                    continue;
                }
                let step = if diagonal {
                    straight * std::f32::consts::SQRT_2
                } else {
                    straight
                };
                let j = (ny * w + nx) as usize;
                let nd = d + step * cost.map_or(1.0, |c| c.as_slice()[j]);
                if nd < dist[j] {
                    dist[j] = nd;
                    heap.push(Reverse(pack(nd, j)));
                }
            }
        }
        dist
    }

    #[test]
    fn the_bucket_queue_gives_the_binary_heaps_distances_bit_for_bit_weighted_or_not() {
        use rand::{Rng, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (w, h, res) in [(60, 40, 0.05), (33, 71, 0.1), (50, 50, 0.037)] {
            let cells = (0..w * h).map(|_| rng.random_bool(0.25)).collect();
            let map = GridMap::new(w, h, res, Point::default(), cells).unwrap();
            let free = FreeSpace::inflate(&map, 0.0);
            let cost = WallCost::of(&free, crate::WallCostParams::default());
            for k in 0..6 {
                let cost = (k % 2 == 1).then_some(&cost);
                let source = loop {
                    let c = Cell::new(rng.random_range(0..w as u32), rng.random_range(0..h as u32));
                    if free.is_free(c) {
                        break c;
                    }
                };
                let fast = DistanceField::toward(&free, cost, source, None);
                let slow = heap_dijkstra(&free, cost, source);
                let bits = |v: &[f32]| v.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(fast.as_slice()),
                    bits(&slow),
                    "{w} x {h}, from {source:?}"
                );
                assert!(slow.iter().filter(|d| d.is_finite()).count() > 1);
            }
        }
    }

    #[test]
    fn a_bounded_field_is_the_whole_field_up_to_its_limit_and_holds_only_a_window() {
        // 20 m x 20 m of 0.1 m cells with a wall across the middle and a door in it.
        let (w, h) = (200, 200);
        let cells = (0..w * h)
            .map(|i| i / w == 100 && !(90..110).contains(&(i % w)))
            .collect();
        let map = GridMap::new(w, h, 0.1, Point::default(), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.2);
        let cost = WallCost::of(&free, crate::WallCostParams::default());
        let source = Cell::new(100, 40);
        let whole = DistanceField::weighted(&free, &cost, source);
        let bound = SearchBound {
            reach: Cell::new(120, 60),
            factor: 1.25,
            slack_m: 1.0,
        };
        let bounded = DistanceField::toward(&free, Some(&cost), source, Some(bound));
        let limit = bounded.limit();
        let reach = whole.distance(bound.reach);
        assert_eq!(limit, reach * 1.25 + 1.0);
        assert!(bounded.as_slice().len() < whole.as_slice().len() / 4);
        let mut inside = 0;
        for y in 0..h as u32 {
            for x in 0..w as u32 {
                let c = Cell::new(x, y);
                let d = whole.distance(c);
                if d <= limit {
                    inside += 1;
                    assert_eq!(bounded.distance(c).to_bits(), d.to_bits(), "{c:?}");
                    assert!(bounded.covers(c));
                } else {
                    assert!(bounded.distance(c).is_infinite(), "{c:?}");
                    assert!(!bounded.covers(c));
                }
            }
        }
        assert!(inside > 1000);
        // Beyond the wall is beyond this limit; an unreachable reach searches everything.
        assert!(bounded.distance(Cell::new(100, 150)).is_infinite());
        let nowhere = SearchBound {
            reach: Cell::new(0, 0),
            ..bound
        };
        let full = DistanceField::toward(&free, Some(&cost), source, Some(nowhere));
        assert_eq!(full, whole);
        assert!(full.covers(Cell::new(0, 0)));
    }

    #[test]
    fn a_search_grid_serves_search_after_search_with_the_fields_of_fresh_ones() {
        use rand::{Rng, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let (w, h) = (120, 90);
        let cells = (0..w * h).map(|_| rng.random_bool(0.2)).collect();
        let map = GridMap::new(w, h, 0.1, Point::default(), cells).unwrap();
        let free = Arc::new(FreeSpace::inflate(&map, 0.0));
        let cost = WallCost::of(&free, crate::WallCostParams::default());
        let mut plain = SearchGrid::new(free.clone());
        let mut weighted = SearchGrid::weighted(free.clone(), &cost);
        let (fresh_plain, fresh_weighted) = (plain_grid(&free), weighted_grid(&free, &cost));
        let cell = |rng: &mut ChaCha8Rng| {
            Cell::new(rng.random_range(0..w as u32), rng.random_range(0..h as u32))
        };
        for k in 0..40 {
            // Blocked sources and reaches too: a robot pushed into a wall plans from there.
            let (source, reach) = (cell(&mut rng), cell(&mut rng));
            let bound = (k % 4 != 0).then_some(SearchBound {
                reach,
                factor: 1.5,
                slack_m: rng.random_range(0.0..3.0),
            });
            let (grid, cost) = match k % 3 {
                0 => (&mut plain, None),
                _ => (&mut weighted, Some(&cost)),
            };
            let expected = DistanceField::toward(&free, cost, source, bound);
            assert_eq!(grid.toward(source, bound), expected, "search {k}");
            match &grid.cells {
                GridCells::Plain(cells) => assert_eq!(cells, &fresh_plain, "after search {k}"),
                GridCells::Weighted(cells, _) => {
                    assert_eq!(cells, &fresh_weighted, "after search {k}")
                }
            }
        }
    }
}
