//! The location lattice `L`: every `stride`-th free cell in x and y (docs/model.md, section 1).

use crate::{Cell, FreeSpace, Point};

/// The index of a location in the lattice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LocationId(pub u32);

impl LocationId {
    /// The index as a `usize`, for indexing distributions.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

const NONE: u32 = u32::MAX;

/// The locations: cells `(offset + i * stride, offset + j * stride)` that are in free space,
/// numbered row by row from the bottom. A coarse grid of `(i, j)` answers lookups in constant
/// time.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    stride: usize,
    offset: usize,
    resolution: f64,
    origin: Point,
    coarse_width: usize,
    coarse_height: usize,
    coarse: Vec<u32>,
    cells: Vec<Cell>,
    points: Vec<Point>,
}

impl Lattice {
    /// The lattice of a free space with locations `spacing_m` apart (rounded to whole cells,
    /// at least one). Locations sit in the middle of their `stride x stride` block.
    pub fn new(free: &FreeSpace, spacing_m: f64) -> Lattice {
        let stride = ((spacing_m / free.resolution()).round() as usize).max(1);
        let offset = stride / 2;
        let coarse_width = (free.width() + stride - 1 - offset) / stride;
        let coarse_height = (free.height() + stride - 1 - offset) / stride;
        let mut coarse = vec![NONE; coarse_width * coarse_height];
        let (mut cells, mut points) = (Vec::new(), Vec::new());
        for j in 0..coarse_height {
            for i in 0..coarse_width {
                let cell = Cell::new((offset + i * stride) as u32, (offset + j * stride) as u32);
                if free.is_free(cell) {
                    coarse[j * coarse_width + i] = cells.len() as u32;
                    cells.push(cell);
                    points.push(free.center_of(cell));
                }
            }
        }
        Lattice {
            stride,
            offset,
            resolution: free.resolution(),
            origin: free.origin(),
            coarse_width,
            coarse_height,
            coarse,
            cells,
            points,
        }
    }

    /// Number of locations.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there is no location at all (no free space).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Cells between neighbouring locations.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Metres between neighbouring locations.
    pub fn spacing_m(&self) -> f64 {
        self.stride as f64 * self.resolution
    }

    /// Every location, in order.
    pub fn ids(&self) -> impl Iterator<Item = LocationId> + '_ {
        (0..self.cells.len() as u32).map(LocationId)
    }

    /// The map-frame centre of a location.
    ///
    /// # Panics
    /// If `id` is not below [`len`](Self::len).
    pub fn point(&self, id: LocationId) -> Point {
        self.points[id.index()]
    }

    /// The cell of a location.
    ///
    /// # Panics
    /// If `id` is not below [`len`](Self::len).
    pub fn cell(&self, id: LocationId) -> Cell {
        self.cells[id.index()]
    }

    /// Every location's centre, indexed by id.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Size of the coarse grid of lattice positions (free or not).
    pub fn coarse_size(&self) -> (usize, usize) {
        (self.coarse_width, self.coarse_height)
    }

    /// The coarse position `(i, j)` of a location.
    pub fn coarse_of(&self, id: LocationId) -> (i64, i64) {
        let c = self.cells[id.index()];
        (
            ((c.x as usize - self.offset) / self.stride) as i64,
            ((c.y as usize - self.offset) / self.stride) as i64,
        )
    }

    /// The location at coarse position `(i, j)`, if that lattice point is free.
    pub fn at_coarse(&self, i: i64, j: i64) -> Option<LocationId> {
        if i < 0 || j < 0 || i as usize >= self.coarse_width || j as usize >= self.coarse_height {
            return None;
        }
        let id = self.coarse[j as usize * self.coarse_width + i as usize];
        (id != NONE).then_some(LocationId(id))
    }

    /// The location at a cell, if the cell is a lattice point.
    pub fn at_cell(&self, cell: Cell) -> Option<LocationId> {
        let (x, y) = (cell.x as usize, cell.y as usize);
        if x < self.offset || y < self.offset {
            return None;
        }
        if (x - self.offset) % self.stride != 0 || (y - self.offset) % self.stride != 0 {
            return None;
        }
        self.at_coarse(
            ((x - self.offset) / self.stride) as i64,
            ((y - self.offset) / self.stride) as i64,
        )
    }

    /// The coarse position nearest to a map-frame point (possibly off the coarse grid).
    pub fn coarse_near(&self, p: Point) -> (i64, i64) {
        let to = |v: f64, o: f64| {
            (((v - o) / self.resolution - 0.5 - self.offset as f64) / self.stride as f64).round()
                as i64
        };
        (to(p.x, self.origin.x), to(p.y, self.origin.y))
    }

    /// Locations whose coarse position is within `rings` of `(i, j)` in both axes, by id.
    pub fn around(&self, (i, j): (i64, i64), rings: i64) -> Vec<LocationId> {
        let mut out = Vec::new();
        for cj in (j - rings)..=(j + rings) {
            for ci in (i - rings)..=(i + rings) {
                if let Some(id) = self.at_coarse(ci, cj) {
                    out.push(id);
                }
            }
        }
        out
    }

    /// The location nearest to a point (Euclidean, ties to the lower id); `None` when the
    /// lattice is empty. Searches square rings of the coarse grid outward from the point.
    pub fn nearest(&self, p: Point) -> Option<LocationId> {
        if self.is_empty() {
            return None;
        }
        let (ci, cj) = self.coarse_near(p);
        let max_ring = self.coarse_width.max(self.coarse_height) as i64 + ci.abs().max(cj.abs());
        let spacing = self.spacing_m();
        let mut best: Option<(f64, LocationId)> = None;
        for r in 0..=max_ring {
            // Every location in ring r is at least (r - 1/2) spacings from the point.
            if best.is_some_and(|(bd, _)| (r as f64 - 0.5) * spacing > bd) {
                break;
            }
            for id in ring(self, (ci, cj), r) {
                let d = self.points[id.index()].distance(p);
                if best.is_none_or(|(bd, bid)| d < bd || (d == bd && id < bid)) {
                    best = Some((d, id));
                }
            }
        }
        best.map(|(_, id)| id)
    }
}

/// Locations exactly `r` rings around `(i, j)` (the square's border).
fn ring(lattice: &Lattice, (i, j): (i64, i64), r: i64) -> Vec<LocationId> {
    if r == 0 {
        return lattice.at_coarse(i, j).into_iter().collect();
    }
    let mut out = Vec::new();
    for d in -r..=r {
        out.extend(lattice.at_coarse(i + d, j - r));
        out.extend(lattice.at_coarse(i + d, j + r));
    }
    for d in (-r + 1)..r {
        out.extend(lattice.at_coarse(i - r, j + d));
        out.extend(lattice.at_coarse(i + r, j + d));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GridMap;

    fn lattice() -> Lattice {
        // 40 x 20 cells of 0.05 m, a wall in the middle column band.
        let mut cells = vec![false; 800];
        for y in 0..20 {
            cells[y * 40 + 22] = true;
        }
        let map = GridMap::new(40, 20, 0.05, Point::default(), cells).unwrap();
        Lattice::new(&FreeSpace::inflate(&map, 0.0), 0.25)
    }

    #[test]
    fn locations_sit_every_stride_cells_and_skip_walls() {
        let l = lattice();
        assert_eq!(l.stride(), 5);
        assert_eq!(l.cell(LocationId(0)), Cell::new(2, 2));
        assert!(l.ids().all(|id| l.cell(id).x != 22));
        assert_eq!(l.len(), 7 * 4);
        for id in l.ids() {
            assert_eq!(l.at_cell(l.cell(id)), Some(id));
        }
    }

    #[test]
    fn nearest_agrees_with_a_linear_scan() {
        let l = lattice();
        for k in 0..200 {
            let p = Point::new(-0.5 + (k % 20) as f64 * 0.16, -0.3 + (k / 20) as f64 * 0.17);
            let scan = l
                .ids()
                .min_by(|&a, &b| l.point(a).distance(p).total_cmp(&l.point(b).distance(p)))
                .unwrap();
            let got = l.nearest(p).unwrap();
            assert!((l.point(got).distance(p) - l.point(scan).distance(p)).abs() < 1e-12);
        }
    }
}
