//! Geodesic distance through free space from one source cell to every cell.
//!
//! Dijkstra on the flat cell array, 8-connected: a straight step costs one resolution, a
//! diagonal one `sqrt 2` resolutions, and a diagonal step needs both side cells free (no
//! cutting of corners). The queue is a ring of buckets one straight step wide (Dial's
//! algorithm): pushing and popping cost O(1), against O(log n) for a binary heap.
//!
//! [`DistanceField::weighted`] multiplies every step by the [`WallCost`] of the cell it
//! enters: the same search, its distances in cost-weighted metres, for plans that keep off
//! the walls.

use crate::{Cell, FreeSpace, Point, WallCost};

/// Geodesic distances in metres from a source to every cell; `f32::INFINITY` where the
/// source cannot reach.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    source: Cell,
    dist: Vec<f32>,
}

impl DistanceField {
    /// Distances from a source cell. The source itself may lie outside free space (a robot
    /// pushed against a wall): it is seeded anyway and the search leaves it into free cells.
    /// A source off the map reaches nothing.
    pub fn from_cell(free: &FreeSpace, source: Cell) -> DistanceField {
        let (w, h) = (free.width(), free.height());
        let mut dist = vec![f32::INFINITY; w * h];
        if (source.x as usize) < w && (source.y as usize) < h {
            dijkstra(free, None, source, &mut dist);
        }
        DistanceField {
            width: w,
            height: h,
            source,
            dist,
        }
    }

    /// Cost-weighted distances from a source cell: each step costs its length times the
    /// [`WallCost`] of the cell it enters, so the field descends along the middle of passages
    /// where it can. Panics if `cost` was built for a grid of another size.
    pub fn weighted(free: &FreeSpace, cost: &WallCost, source: Cell) -> DistanceField {
        let (w, h) = (free.width(), free.height());
        assert!(
            cost.width() == w && cost.height() == h,
            "a wall cost of {}x{} cells for a free space of {w}x{h}",
            cost.width(),
            cost.height()
        );
        let mut dist = vec![f32::INFINITY; w * h];
        if (source.x as usize) < w && (source.y as usize) < h {
            dijkstra(free, Some(cost), source, &mut dist);
        }
        DistanceField {
            width: w,
            height: h,
            source,
            dist,
        }
    }

    /// Distances from the cell containing a map-frame point; `None` when it is off the map.
    pub fn from_point(free: &FreeSpace, p: Point) -> Option<DistanceField> {
        free.cell_of(p).map(|c| Self::from_cell(free, c))
    }

    /// Distance of a cell in metres; infinite when unreachable or off the map.
    pub fn distance(&self, cell: Cell) -> f32 {
        if (cell.x as usize) < self.width && (cell.y as usize) < self.height {
            self.dist[cell.y as usize * self.width + cell.x as usize]
        } else {
            f32::INFINITY
        }
    }

    /// Distances per flat cell index (`y * width + x`).
    pub fn as_slice(&self) -> &[f32] {
        &self.dist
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

/// Dijkstra with a bucket queue (Dial's algorithm): bucket `k` holds the cells whose
/// tentative distance lies in `[k, k + 1)` straight steps. A relaxation adds at least one
/// straight step (a wall cost multiplies steps by at least 1), so no cell can improve another
/// of its own bucket, and a bucket can be drained in any order; steps are at most `sqrt 2`
/// times the largest multiplier, so a ring of that many buckets plus three holds every live
/// entry. Entries carry the distance they were pushed with and are skipped when the
/// cell has improved since (lazy deletion), and every improvement is pushed again: the
/// search is label-correcting, so the result is the least fixed point of the relaxation
/// (the minimum over paths of the summed steps) whatever the order within a bucket, and
/// equal bit for bit to a binary-heap Dijkstra's.
///
/// The grid is padded with one blocked cell on every side, so neighbours need no bounds
/// checks and no division by the width. A blocked cell's tentative distance is minus
/// infinity, so that no relaxation improves it and one array says both what is free and how
/// far it is (the source, seeded even when blocked, counts as free once seeded: a diagonal
/// step past its corner is never shorter than the straight step out of it).
fn dijkstra(free: &FreeSpace, cost: Option<&WallCost>, source: Cell, dist: &mut [f32]) {
    let (w, h) = (free.width(), free.height());
    let pw = w + 2;
    let mut pd = vec![BLOCKED; pw * (h + 2)];
    for (y, row) in free.as_slice().chunks_exact(w).enumerate() {
        let at = (y + 1) * pw + 1;
        for (d, &ok) in pd[at..at + w].iter_mut().zip(row) {
            if ok {
                *d = f32::INFINITY;
            }
        }
    }
    match cost {
        None => search(&mut pd, pw, free.resolution() as f32, |_| 1.0, 4, source),
        Some(cost) => {
            let mut per_metre = vec![1.0f32; pd.len()];
            for (y, row) in cost.as_slice().chunks_exact(w).enumerate() {
                let at = (y + 1) * pw + 1;
                per_metre[at..at + w].copy_from_slice(row);
            }
            let ring = (cost.max_multiplier() * std::f32::consts::SQRT_2).ceil() as usize + 3;
            let entering = |j: usize| per_metre[j];
            search(
                &mut pd,
                pw,
                free.resolution() as f32,
                entering,
                ring,
                source,
            )
        }
    }
    for (y, row) in dist.chunks_exact_mut(w).enumerate() {
        let at = (y + 1) * pw + 1;
        for (d, &p) in row.iter_mut().zip(&pd[at..at + w]) {
            *d = if p == BLOCKED { f32::INFINITY } else { p };
        }
    }
}

/// The tentative distance of a blocked (or padding) cell.
const BLOCKED: f32 = f32::NEG_INFINITY;

/// The search itself over the padded grid `pd` (rows of `pw` cells: [`BLOCKED`], or
/// infinity for a free cell not reached yet), each step's length multiplied by
/// `entering(j)` for the padded cell `j` it enters; `ring` buckets. Leaves the distances in
/// `pd`.
fn search(
    pd: &mut [f32],
    pw: usize,
    resolution: f32,
    entering: impl Fn(usize) -> f32,
    ring_len: usize,
    source: Cell,
) {
    let straight = resolution;
    let diagonal = straight * std::f32::consts::SQRT_2;
    let per_bucket = 1.0 / straight;
    // A power of two, so that a bucket's slot is a mask, not a division.
    let ring_len = ring_len.next_power_of_two();
    let mask = ring_len - 1;
    let slot_of = |d: f32| (d * per_bucket) as usize & mask;
    let mut ring: Vec<Vec<u64>> = vec![Vec::new(); ring_len];
    let s = (source.y as usize + 1) * pw + source.x as usize + 1;
    pd[s] = 0.0;
    ring[0].push(pack(0.0, s));
    let mut live = 1usize;
    let mut current = 0usize;
    while live > 0 {
        let slot = current & mask;
        while let Some(key) = ring[slot].pop() {
            live -= 1;
            let d = f32::from_bits((key >> 32) as u32);
            let i = (key & 0xffff_ffff) as usize;
            if d > pd[i] {
                continue;
            }
            let mut relax = |pd: &mut [f32], j: usize, step: f32| {
                let nd = d + step * entering(j);
                if nd < pd[j] {
                    pd[j] = nd;
                    ring[slot_of(nd)].push(pack(nd, j));
                    live += 1;
                }
            };
            let free = |pd: &[f32], j: usize| pd[j] != BLOCKED;
            let (left, right, down, up) = (
                free(pd, i - 1),
                free(pd, i + 1),
                free(pd, i - pw),
                free(pd, i + pw),
            );
            relax(pd, i - 1, straight);
            relax(pd, i + 1, straight);
            relax(pd, i - pw, straight);
            relax(pd, i + pw, straight);
            if down {
                if left {
                    relax(pd, i - pw - 1, diagonal);
                }
                if right {
                    relax(pd, i - pw + 1, diagonal);
                }
            }
            if up {
                if left {
                    relax(pd, i + pw - 1, diagonal);
                }
                if right {
                    relax(pd, i + pw + 1, diagonal);
                }
            }
        }
        current += 1;
    }
}

/// A queue entry: the distance's `f32` bits above the padded cell index.
fn pack(d: f32, index: usize) -> u64 {
    ((d.to_bits() as u64) << 32) | index as u64
}

#[cfg(test)]
mod tests {
    use super::*;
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

    /// The textbook search the bucket queue replaced: a binary heap, exact order.
    fn heap_dijkstra(free: &FreeSpace, source: Cell) -> Vec<f32> {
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
                if d + step < dist[j] {
                    dist[j] = d + step;
                    heap.push(Reverse(pack(d + step, j)));
                }
            }
        }
        dist
    }

    #[test]
    fn the_bucket_queue_gives_the_binary_heaps_distances_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (w, h, res) in [(60, 40, 0.05), (33, 71, 0.1), (50, 50, 0.037)] {
            let cells = (0..w * h).map(|_| rng.random_bool(0.25)).collect();
            let map = GridMap::new(w, h, res, Point::default(), cells).unwrap();
            let free = FreeSpace::inflate(&map, 0.0);
            for _ in 0..5 {
                let source = loop {
                    let c = Cell::new(rng.random_range(0..w as u32), rng.random_range(0..h as u32));
                    if free.is_free(c) {
                        break c;
                    }
                };
                let fast = DistanceField::from_cell(&free, source);
                let slow = heap_dijkstra(&free, source);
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
}
