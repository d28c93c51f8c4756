//! Drawing an occupancy grid in metres: rectangles and discs of wall or free space.

use crate::{GridMap, Point};

/// A grid being drawn, origin at (0, 0), row-major from the bottom row.
pub(crate) struct Painter {
    width: usize,
    height: usize,
    resolution: f64,
    cells: Vec<bool>,
}

impl Painter {
    /// A `width` x `height` cell canvas, every cell `occupied` or free.
    pub(crate) fn new(width: usize, height: usize, resolution: f64, occupied: bool) -> Self {
        Self {
            width,
            height,
            resolution,
            cells: vec![occupied; width * height],
        }
    }

    /// The cell index range `[v0, v1)` metres covers along an axis of `n` cells.
    fn span(&self, v0: f64, v1: f64, n: usize) -> std::ops::Range<usize> {
        let c = |v: f64| ((v / self.resolution).round().max(0.0) as usize).min(n);
        c(v0)..c(v1)
    }

    fn set(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, value: bool) {
        for y in self.span(y0, y1, self.height) {
            for x in self.span(x0, x1, self.width) {
                self.cells[y * self.width + x] = value;
            }
        }
    }

    /// Fills the rectangle `[x0, x1) x [y0, y1)` metres with wall.
    pub(crate) fn wall(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        self.set(x0, y0, x1, y1, true);
    }

    /// Clears the rectangle `[x0, x1) x [y0, y1)` metres.
    pub(crate) fn clear(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        self.set(x0, y0, x1, y1, false);
    }

    /// Fills the disc of radius `r` around `(cx, cy)` with wall.
    pub(crate) fn disc(&mut self, cx: f64, cy: f64, r: f64) {
        let res = self.resolution;
        for y in self.span(cy - r, cy + r + res, self.height) {
            for x in self.span(cx - r, cx + r + res, self.width) {
                let (px, py) = ((x as f64 + 0.5) * res, (y as f64 + 0.5) * res);
                if (px - cx).hypot(py - cy) <= r {
                    self.cells[y * self.width + x] = true;
                }
            }
        }
    }

    /// Sets the one cell that holds the point `(x, y)` metres, if it is on the canvas.
    pub(crate) fn point(&mut self, x: f64, y: f64, occupied: bool) {
        let (cx, cy) = ((x / self.resolution).floor(), (y / self.resolution).floor());
        if cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.width && (cy as usize) < self.height {
            self.cells[cy as usize * self.width + cx as usize] = occupied;
        }
    }

    /// Whether the cell holding `(x, y)` metres is occupied (off the canvas counts as occupied).
    pub(crate) fn occupied_at(&self, x: f64, y: f64) -> bool {
        let (cx, cy) = ((x / self.resolution).floor(), (y / self.resolution).floor());
        if cx < 0.0 || cy < 0.0 || cx as usize >= self.width || cy as usize >= self.height {
            return true;
        }
        self.cells[cy as usize * self.width + cx as usize]
    }

    /// The finished map, origin at (0, 0).
    pub(crate) fn into_map(self) -> GridMap {
        GridMap::new(
            self.width,
            self.height,
            self.resolution,
            Point::new(0.0, 0.0),
            self.cells,
        )
        .expect("a painter's dimensions are positive and its cell count matches them")
    }
}
