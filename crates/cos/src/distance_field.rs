//! Geodesic distance through free space from one source cell to every cell.
//!
//! Dijkstra on the flat cell array, 8-connected: a straight step costs one resolution, a
//! diagonal one `sqrt 2` resolutions, and a diagonal step needs both side cells free (no
//! cutting of corners). The queue is a binary heap of packed `u64` keys: the distance's
//! `f32` bits (which order like the numbers for non-negative values) above the cell index.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::{Cell, FreeSpace, Point};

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
            dijkstra(free, source, &mut dist);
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

fn pack(d: f32, index: usize) -> Reverse<u64> {
    Reverse(((d.to_bits() as u64) << 32) | index as u64)
}

fn dijkstra(free: &FreeSpace, source: Cell, dist: &mut [f32]) {
    let (w, h) = (free.width(), free.height());
    let ok = free.as_slice();
    let straight = free.resolution() as f32;
    let diagonal = straight * std::f32::consts::SQRT_2;
    let mut heap = BinaryHeap::with_capacity(1024);
    let s = source.y as usize * w + source.x as usize;
    dist[s] = 0.0;
    heap.push(pack(0.0, s));
    while let Some(Reverse(key)) = heap.pop() {
        let d = f32::from_bits((key >> 32) as u32);
        let i = (key & 0xffff_ffff) as usize;
        if d > dist[i] {
            continue;
        }
        let (x, y) = (i % w, i / w);
        let left = x > 0 && ok[i - 1];
        let right = x + 1 < w && ok[i + 1];
        let down = y > 0 && ok[i - w];
        let up = y + 1 < h && ok[i + w];
        let mut relax = |j: usize, step: f32, heap: &mut BinaryHeap<Reverse<u64>>| {
            let nd = d + step;
            if nd < dist[j] {
                dist[j] = nd;
                heap.push(pack(nd, j));
            }
        };
        if left {
            relax(i - 1, straight, &mut heap);
        }
        if right {
            relax(i + 1, straight, &mut heap);
        }
        if down {
            relax(i - w, straight, &mut heap);
            if left && ok[i - w - 1] {
                relax(i - w - 1, diagonal, &mut heap);
            }
            if right && ok[i - w + 1] {
                relax(i - w + 1, diagonal, &mut heap);
            }
        }
        if up {
            relax(i + w, straight, &mut heap);
            if left && ok[i + w - 1] {
                relax(i + w - 1, diagonal, &mut heap);
            }
            if right && ok[i + w + 1] {
                relax(i + w + 1, diagonal, &mut heap);
            }
        }
    }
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
}
