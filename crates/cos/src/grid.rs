//! The occupancy grid every other part of chain-of-sight stands on.

use thiserror::Error;

/// A position in the map frame, in metres (x right, y up, as in ROS).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point {
    /// Metres to the right of the map frame's origin.
    pub x: f64,
    /// Metres up from the map frame's origin.
    pub y: f64,
}

impl Point {
    /// A point from its coordinates.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to another point.
    pub fn distance(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Whether `self.distance(other) <= r`, decided exactly as that comparison would be,
    /// but from the squared distance unless it lies within rounding of `r * r` (a hypot is
    /// several times dearer than a square).
    pub fn within(self, other: Point, r: f64) -> bool {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        let (d2, r2) = (dx * dx + dy * dy, r * r);
        // Both sides are within a few ulps of the true values: a relative band of 1e-12
        // is far wider than their rounding, and outside it the answer is the same (for a
        // positive radius: a negative or NaN one is left to the comparison itself).
        if r.is_nan() || r <= 0.0 {
            dx.hypot(dy) <= r
        } else if d2 < r2 * (1.0 - 1e-12) {
            true
        } else if d2 > r2 * (1.0 + 1e-12) {
            false
        } else {
            dx.hypot(dy) <= r
        }
    }

    /// Whether `self.distance(other) < r`, decided exactly as that comparison would be, as
    /// [`within`](Self::within) decides its own.
    pub fn closer_than(self, other: Point, r: f64) -> bool {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        let (d2, r2) = (dx * dx + dy * dy, r * r);
        if r.is_nan() || r <= 0.0 {
            dx.hypot(dy) < r
        } else if d2 < r2 * (1.0 - 1e-12) {
            true
        } else if d2 > r2 * (1.0 + 1e-12) {
            false
        } else {
            dx.hypot(dy) < r
        }
    }
}

/// A cell of the grid: column `x` from the left, row `y` from the bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, from the left edge.
    pub x: u32,
    /// Row, from the bottom edge (the first row of a ROS map image is the top one).
    pub y: u32,
}

impl Cell {
    /// A cell from its column and row.
    pub const fn new(x: u32, y: u32) -> Self {
        Self { x, y }
    }
}

/// The 8-neighbourhood of a cell as `(dx, dy)` steps: the four sides first, then the
/// diagonals. The order breaks ties wherever a search takes the first best neighbour.
pub const EIGHT_NEIGHBOURS: [(i64, i64); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// A grid could not be built from its parts.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GridError {
    /// Width or height is zero, or their product overflows.
    #[error("a map must have at least one cell, got {width} x {height}")]
    Empty {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// The resolution is not a positive finite number of metres per cell.
    #[error("resolution must be a positive number of metres per cell, got {0}")]
    BadResolution(f64),
    /// The origin is not finite.
    #[error("origin must be finite, got [{0}, {1}]")]
    BadOrigin(f64, f64),
    /// The cell data does not have `width * height` entries.
    #[error("{width} x {height} map needs {expected} cells, got {got}")]
    WrongCellCount {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
        /// `width * height`.
        expected: usize,
        /// Cells supplied.
        got: usize,
    },
}

/// An occupancy grid: `width x height` square cells of `resolution` metres, the lower-left
/// corner of cell (0, 0) at `origin` in the map frame (ROS map_server convention). A cell is
/// occupied or free; unknown cells are occupied, because a robot must not plan through them.
#[derive(Debug, Clone, PartialEq)]
pub struct GridMap {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    /// Row-major from the bottom row: index `y * width + x`.
    occupied: Vec<bool>,
}

impl GridMap {
    /// A grid from its cells, row-major from the bottom row (`occupied[y * width + x]`).
    pub fn new(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point,
        occupied: Vec<bool>,
    ) -> Result<Self, GridError> {
        let expected = width
            .checked_mul(height)
            .filter(|&n| n > 0 && width <= u32::MAX as usize && height <= u32::MAX as usize)
            .ok_or(GridError::Empty { width, height })?;
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(GridError::BadResolution(resolution));
        }
        if !(origin.x.is_finite() && origin.y.is_finite()) {
            return Err(GridError::BadOrigin(origin.x, origin.y));
        }
        if occupied.len() != expected {
            return Err(GridError::WrongCellCount {
                width,
                height,
                expected,
                got: occupied.len(),
            });
        }
        Ok(Self {
            width,
            height,
            resolution,
            origin,
            occupied,
        })
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.occupied.len()
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Map-frame position of the lower-left corner of cell (0, 0).
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// The occupancy of every cell, row-major from the bottom row.
    pub fn cells(&self) -> &[bool] {
        &self.occupied
    }

    /// Flat index of a cell (`y * width + x`).
    pub fn index(&self, cell: Cell) -> usize {
        cell.y as usize * self.width + cell.x as usize
    }

    /// The cell with a flat index.
    pub fn cell_at(&self, index: usize) -> Cell {
        Cell::new((index % self.width) as u32, (index / self.width) as u32)
    }

    /// Whether a cell is occupied; cells off the map are occupied.
    pub fn is_occupied(&self, cell: Cell) -> bool {
        (cell.x as usize) >= self.width
            || (cell.y as usize) >= self.height
            || self.occupied[self.index(cell)]
    }

    /// Whether the cell at signed coordinates is occupied; off the map counts as occupied.
    pub fn is_occupied_xy(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return true;
        }
        self.occupied[y as usize * self.width + x as usize]
    }

    /// The cell containing a map-frame point, or `None` off the map.
    pub fn cell_of(&self, p: Point) -> Option<Cell> {
        cell_in(self.origin, self.resolution, self.width, self.height, p)
    }

    /// The map-frame centre of a cell.
    pub fn center_of(&self, cell: Cell) -> Point {
        center_in(self.origin, self.resolution, cell)
    }

    /// Whether a point lies on the map and in a free cell.
    pub fn is_free_point(&self, p: Point) -> bool {
        self.cell_of(p).is_some_and(|c| !self.is_occupied(c))
    }
}

/// The cell of a grid frame (`width x height` cells of `resolution` metres from `origin`)
/// containing `p`; `None` off the frame, or for a point that is not a number.
pub(crate) fn cell_in(
    origin: Point,
    resolution: f64,
    width: usize,
    height: usize,
    p: Point,
) -> Option<Cell> {
    let fx = ((p.x - origin.x) / resolution).floor();
    let fy = ((p.y - origin.y) / resolution).floor();
    // Written so that NaN fails every comparison and lands off the frame.
    if !(fx >= 0.0 && fy >= 0.0 && fx < width as f64 && fy < height as f64) {
        return None;
    }
    Some(Cell::new(fx as u32, fy as u32))
}

/// The map-frame centre of a cell of a grid frame.
pub(crate) fn center_in(origin: Point, resolution: f64, cell: Cell) -> Point {
    Point::new(
        origin.x + (cell.x as f64 + 0.5) * resolution,
        origin.y + (cell.y as f64 + 0.5) * resolution,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `within` and `closer_than` answer as the distance compared with the radius does, for
    /// random points and radii, radii equal to the distance itself or an ulp either side of
    /// it, and zero, negative and NaN radii.
    #[test]
    fn within_and_closer_than_are_the_distance_compared_exactly() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut scale = 1e-3;
        for k in 0..20_000 {
            if k % 1000 == 0 {
                scale *= 4.0;
            }
            let mut p = || {
                Point::new(
                    rng.random_range(-scale..scale),
                    rng.random_range(-scale..scale),
                )
            };
            let (a, b) = (p(), p());
            let d = a.distance(b);
            let up = f64::from_bits(d.to_bits() + 1);
            let down = f64::from_bits(d.to_bits().saturating_sub(1));
            let random = rng.random_range(0.0..2.0 * scale);
            for r in [d, up, down, random, 0.0, -d, f64::NAN] {
                assert_eq!(a.within(b, r), d <= r, "{a:?} {b:?} {r}");
                assert_eq!(a.closer_than(b, r), d < r, "{a:?} {b:?} {r}");
            }
        }
        assert!(Point::new(0.0, 0.0).within(Point::new(3.0, 4.0), 5.0));
        assert!(!Point::new(0.0, 0.0).closer_than(Point::new(3.0, 4.0), 5.0));
    }

    #[test]
    fn points_and_cells_convert_both_ways_with_the_origin_at_the_lower_left() {
        let map = GridMap::new(4, 3, 0.5, Point::new(-1.0, 2.0), vec![false; 12]).unwrap();
        assert_eq!(map.cell_of(Point::new(-1.0, 2.0)), Some(Cell::new(0, 0)));
        assert_eq!(map.cell_of(Point::new(0.9, 3.4)), Some(Cell::new(3, 2)));
        assert_eq!(map.cell_of(Point::new(1.0, 2.0)), None);
        assert_eq!(map.center_of(Cell::new(1, 1)), Point::new(-0.25, 2.75));
    }

    #[test]
    fn a_point_that_is_not_a_number_is_off_the_map() {
        let map = GridMap::new(4, 3, 0.5, Point::default(), vec![false; 12]).unwrap();
        assert_eq!(map.cell_of(Point::new(f64::NAN, 1.0)), None);
        assert!(!map.is_free_point(Point::new(1.0, f64::NAN)));
    }

    #[test]
    fn wrong_cell_count_is_an_error_naming_both_counts() {
        let err = GridMap::new(2, 2, 1.0, Point::default(), vec![false; 3]).unwrap_err();
        assert!(matches!(
            err,
            GridError::WrongCellCount {
                expected: 4,
                got: 3,
                ..
            }
        ));
    }
}
