//! Free space: the cells a robot's centre may occupy once obstacles are inflated by its radius.

use crate::grid::{cell_in, center_in};
use crate::{Cell, Clearance, GridMap, Point};

/// The cells whose centre is farther than the robot radius from every occupied cell (and
/// from the map edge), from the map's [`Clearance`] field.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpace {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    radius_m: f64,
    free: Vec<bool>,
}

impl FreeSpace {
    /// Inflates the map's obstacles by `radius_m` metres.
    pub fn inflate(map: &GridMap, radius_m: f64) -> FreeSpace {
        Self::from_clearance(map, &Clearance::of(map), radius_m)
    }

    /// Inflates with a clearance field already computed for this map.
    pub fn from_clearance(map: &GridMap, clearance: &Clearance, radius_m: f64) -> FreeSpace {
        let r = radius_m.max(0.0) as f32;
        let free = clearance
            .as_slice()
            .iter()
            .zip(map.cells())
            .map(|(&c, &occ)| !occ && c > r)
            .collect();
        FreeSpace {
            width: map.width(),
            height: map.height(),
            resolution: map.resolution(),
            origin: map.origin(),
            radius_m,
            free,
        }
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Map-frame position of the lower-left corner of cell (0, 0).
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// The inflation radius in metres.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Whether each cell is free, row-major from the bottom row.
    pub fn as_slice(&self) -> &[bool] {
        &self.free
    }

    /// Whether a cell is free; cells off the map are not.
    pub fn is_free(&self, cell: Cell) -> bool {
        (cell.x as usize) < self.width
            && (cell.y as usize) < self.height
            && self.free[cell.y as usize * self.width + cell.x as usize]
    }

    /// Whether the cell at signed coordinates is free; off the map is not.
    pub fn is_free_xy(&self, x: i64, y: i64) -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < self.width
            && (y as usize) < self.height
            && self.free[y as usize * self.width + x as usize]
    }

    /// Whether the cell containing a map-frame point is free.
    pub fn is_free_point(&self, p: Point) -> bool {
        self.cell_of(p).is_some_and(|c| self.is_free(c))
    }

    /// The cell containing a map-frame point, or `None` off the map.
    pub fn cell_of(&self, p: Point) -> Option<Cell> {
        cell_in(self.origin, self.resolution, self.width, self.height, p)
    }

    /// The map-frame centre of a cell.
    pub fn center_of(&self, cell: Cell) -> Point {
        center_in(self.origin, self.resolution, cell)
    }

    /// The cells of the grid within `span` cells of `centre` in both directions (a square
    /// window clipped to the grid), in row-major order.
    pub fn cells_around(&self, centre: Cell, span: i64) -> impl Iterator<Item = Cell> {
        let (cx, cy) = (i64::from(centre.x), i64::from(centre.y));
        let xs = (cx - span).max(0)..=(cx + span).min(self.width as i64 - 1);
        let ys = (cy - span).max(0)..=(cy + span).min(self.height as i64 - 1);
        ys.flat_map(move |y| xs.clone().map(move |x| Cell::new(x as u32, y as u32)))
    }

    /// This free space with every cell whose centre lies within `radius_m` of one of
    /// `centres` taken out: obstacles the map does not know (robots standing in the way), for
    /// a plan around them.
    pub fn without_discs(&self, centres: &[Point], radius_m: f64) -> FreeSpace {
        let mut out = self.clone();
        let reach = (radius_m / self.resolution).ceil() as i64;
        for c in centres {
            let Some(cell) = self.cell_of(*c) else {
                continue;
            };
            for near in self.cells_around(cell, reach) {
                if self.center_of(near).distance(*c) <= radius_m {
                    out.free[near.y as usize * self.width + near.x as usize] = false;
                }
            }
        }
        out
    }

    /// This free space with only the cells a robot at `source` can drive to (the cells a
    /// [`DistanceField`](crate::DistanceField) from it reaches): a pocket of free space sealed
    /// off from it is taken out. Found by a flood fill over the four side neighbours, which
    /// reaches what the search reaches (its diagonal steps need both side cells free, and
    /// reach nothing the two straight steps do not) at a fraction of the cost. A source off
    /// the map reaches nothing; a blocked one still leads into the free cells beside it.
    pub fn reachable_from(&self, source: Cell) -> FreeSpace {
        let (w, h) = (self.width, self.height);
        let mut reached = vec![false; self.free.len()];
        let mut frontier = Vec::new();
        if (source.x as usize) < w && (source.y as usize) < h {
            let s = source.y as usize * w + source.x as usize;
            reached[s] = true;
            frontier.push(s);
        }
        while let Some(i) = frontier.pop() {
            let (x, y) = (i % w, i / w);
            let sides = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for j in sides.into_iter().flatten() {
                if self.free[j] && !reached[j] {
                    reached[j] = true;
                    frontier.push(j);
                }
            }
        }
        let mut out = self.clone();
        for (f, r) in out.free.iter_mut().zip(reached) {
            *f &= r;
        }
        out
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|&&f| f).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The flood fill keeps the cells the distance search reaches, and only those, on random
    /// floors and from free, blocked and off-map sources.
    #[test]
    fn the_cells_reachable_from_a_source_are_those_its_distance_field_reaches() {
        use crate::DistanceField;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for (w, h, share) in [(60, 40, 0.3), (33, 71, 0.45), (50, 50, 0.55)] {
            let cells = (0..w * h).map(|_| rng.random_bool(share)).collect();
            let map = GridMap::new(w, h, 0.1, Point::default(), cells).unwrap();
            let free = FreeSpace::inflate(&map, 0.0);
            for _ in 0..8 {
                let source = Cell::new(
                    rng.random_range(0..w as u32 + 2),
                    rng.random_range(0..h as u32),
                );
                let field = DistanceField::from_cell(&free, source);
                let kept = free.reachable_from(source);
                for (i, (&k, &f)) in kept.as_slice().iter().zip(free.as_slice()).enumerate() {
                    let searched = f && field.as_slice()[i].is_finite();
                    assert_eq!(k, searched, "{w} x {h} from {source:?}, cell {i}");
                }
            }
        }
    }

    #[test]
    fn a_disc_taken_out_is_not_free_and_the_rest_is_unchanged() {
        let map = GridMap::new(40, 40, 0.1, Point::default(), vec![false; 1600]).unwrap();
        let free = FreeSpace::inflate(&map, 0.2);
        let c = Point::new(2.0, 2.0);
        let out = free.without_discs(&[c], 0.5);
        assert!(!out.is_free_point(c));
        assert!(!out.is_free_point(Point::new(2.4, 2.0)));
        assert!(out.is_free_point(Point::new(2.65, 2.0)));
        // Cell centres sit at odd multiples of 0.05 m from the disc centre: 80 of them within 0.5 m.
        assert_eq!(free.free_count() - out.free_count(), 80);
    }

    #[test]
    fn the_window_around_a_cell_is_clipped_to_the_grid_and_row_major() {
        let map = GridMap::new(10, 4, 0.1, Point::default(), vec![false; 40]).unwrap();
        let free = FreeSpace::inflate(&map, 0.0);
        let corner: Vec<Cell> = free.cells_around(Cell::new(0, 0), 1).collect();
        let expected = [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(x, y)| Cell::new(x, y));
        assert_eq!(corner, expected);
        assert_eq!(free.cells_around(Cell::new(5, 2), 2).count(), 5 * 4);
    }

    #[test]
    fn cells_within_the_radius_of_a_wall_are_not_free() {
        // A wall in column 0 of a 10 x 3 map; radius 0.25 m at 0.1 m per cell.
        let mut cells = vec![false; 30];
        for y in 0..3 {
            cells[y * 10] = true;
        }
        let map = GridMap::new(10, 3, 0.1, Point::default(), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.05);
        assert!(!free.is_free(Cell::new(0, 1)));
        assert!(free.is_free(Cell::new(1, 1)));
        let free = FreeSpace::inflate(&map, 0.15);
        assert!(!free.is_free(Cell::new(1, 1)));
        assert!(free.is_free(Cell::new(2, 1)) && !free.is_free(Cell::new(1, 1)));
        // Rows 0 and 2 touch the map edge.
        assert!(!free.is_free(Cell::new(5, 0)) && !free.is_free(Cell::new(5, 2)));
        assert!(free.is_free_point(Point::new(0.55, 0.15)));
        assert!(!free.is_free_point(Point::new(-0.5, 0.15)));
    }
}
