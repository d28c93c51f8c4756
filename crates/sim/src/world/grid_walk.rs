//! Grid traversal of a ray (Amanatides and Woo, 1987) and ray-disc intersection.
//!
//! The walk visits every cell the ray passes through: the exact reference that
//! [`super::RayCaster`]'s empty-space skipping is tested against.

use mrbp_cos::{GridMap, Point};

/// Distance from `from` along the unit direction `dir` to where the ray enters the first
/// occupied cell (zero if `from` is in one; off the map is occupied), or `None` if that is
/// farther than `max_len`. Visits every cell the ray passes through, in order; for many rays
/// on one map, [`super::RayCaster`] gives the same answers faster.
pub fn first_occupied(map: &GridMap, from: Point, dir: (f64, f64), max_len: f64) -> Option<f64> {
    let (dx, dy) = dir;
    let Some((gx, gy)) = grid_start(map, from, dir) else {
        return Some(0.0);
    };
    let h = map.resolution();
    let (mut ix, mut iy) = (cell_index(gx), cell_index(gy));
    if map.is_occupied_xy(ix, iy) {
        return Some(0.0);
    }
    let (ax, ay) = (Axis::new(gx, dx), Axis::new(gy, dy));
    let (mut tx, mut ty) = (ax.crossing(ix), ay.crossing(iy));
    let t_end = max_len / h;
    loop {
        let t = if tx < ty {
            ix += ax.step;
            let t = tx;
            tx = ax.crossing(ix);
            t
        } else {
            iy += ay.step;
            let t = ty;
            ty = ay.crossing(iy);
            t
        };
        if t > t_end {
            return None;
        }
        if map.is_occupied_xy(ix, iy) {
            return Some(t * h);
        }
    }
}

/// Where a ray from `from` starts, in cell units of `map`'s grid; `None` when the ray or its
/// direction `dir` is not finite (such a ray hits at once).
pub(super) fn grid_start(map: &GridMap, from: Point, dir: (f64, f64)) -> Option<(f64, f64)> {
    let (dx, dy) = dir;
    if !(dx.is_finite() && dy.is_finite() && from.x.is_finite() && from.y.is_finite()) {
        return None;
    }
    let h = map.resolution();
    let o = map.origin();
    Some(((from.x - o.x) / h, (from.y - o.y) / h))
}

/// `g.floor() as i64`, without the library call that `floor` is on a baseline x86-64 target
/// (no SSE4.1): the walk restarts after every jump of a laser beam, so this is hot.
pub(super) fn cell_index(g: f64) -> i64 {
    let i = g as i64;
    if (i as f64) > g {
        i - 1
    } else {
        i
    }
}

/// One axis of a ray in grid coordinates: where it starts, which way it steps, and the
/// reciprocal of its direction component.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    g: f64,
    /// +1, -1, or 0 for a ray parallel to the other axis.
    pub step: i64,
    inv: f64,
}

impl Axis {
    /// The axis of a ray starting at grid coordinate `g` with direction component `d`.
    pub fn new(g: f64, d: f64) -> Self {
        let step = if d > 0.0 {
            1
        } else if d < 0.0 {
            -1
        } else {
            0
        };
        Self {
            g,
            step,
            inv: 1.0 / d,
        }
    }

    /// The ray parameter (cells from the origin) at which the ray leaves cell `i` along this
    /// axis; infinite when it never does. Computed from the origin, not accumulated, so a
    /// walk restarted anywhere on the ray finds the same crossings bit for bit.
    pub fn crossing(&self, i: i64) -> f64 {
        match self.step {
            1 => ((i + 1) as f64 - self.g) * self.inv,
            -1 => (i as f64 - self.g) * self.inv,
            _ => f64::INFINITY,
        }
    }
}

/// Distance from `from` along the unit direction `dir` to a disc of `radius` at `centre`, or
/// `None` if the ray misses it or starts inside it.
pub fn ray_disc(from: Point, dir: (f64, f64), centre: Point, radius: f64) -> Option<f64> {
    let (qx, qy) = (centre.x - from.x, centre.y - from.y);
    let b = qx * dir.0 + qy * dir.1;
    let c = qx * qx + qy * qy - radius * radius;
    if c < 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 || b < 0.0 {
        return None;
    }
    Some(b - disc.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_enters_the_first_wall_cell_at_its_boundary() {
        // 10 x 1 cells of 0.5 m, cell 6 occupied: its left side is at x = 3.0.
        let cells = (0..10).map(|i| i == 6).collect();
        let map = GridMap::new(10, 1, 0.5, Point::new(0.0, 0.0), cells).unwrap();
        let d = first_occupied(&map, Point::new(0.25, 0.25), (1.0, 0.0), 8.0).unwrap();
        assert!((d - 2.75).abs() < 1e-12);
        assert_eq!(
            first_occupied(&map, Point::new(0.25, 0.25), (1.0, 0.0), 2.0),
            None
        );
        let left = first_occupied(&map, Point::new(0.25, 0.25), (-1.0, 0.0), 8.0).unwrap();
        assert!((left - 0.25).abs() < 1e-12, "the map edge is a wall");
    }

    #[test]
    fn a_ray_hits_a_disc_at_its_near_side() {
        let d = ray_disc(Point::new(0.0, 0.0), (1.0, 0.0), Point::new(3.0, 0.1), 0.2).unwrap();
        assert!((d - (3.0 - (0.04f64 - 0.01).sqrt())).abs() < 1e-12);
        assert_eq!(
            ray_disc(Point::new(0.0, 0.0), (-1.0, 0.0), Point::new(3.0, 0.0), 0.2),
            None
        );
    }

    #[test]
    fn cell_index_is_floor() {
        for g in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            3.0,
            -3.0,
            1e-300,
            -1e-300,
            7.999_999_999,
            -1e18,
        ] {
            assert_eq!(cell_index(g), g.floor() as i64, "{g}");
        }
        assert_eq!(cell_index(f64::NAN), 0);
    }
}
