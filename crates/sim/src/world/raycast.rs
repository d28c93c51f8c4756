//! Grid traversal of a ray (Amanatides and Woo, 1987) and ray-disc intersection.

use mrbp_cos::{GridMap, Point};

/// Distance from `from` along the unit direction `dir` to where the ray enters the first
/// occupied cell (zero if `from` is in one; off the map is occupied), or `None` if that is
/// farther than `max_len`. Visits every cell the ray passes through, in order.
pub fn first_occupied(map: &GridMap, from: Point, dir: (f64, f64), max_len: f64) -> Option<f64> {
    let (dx, dy) = dir;
    if !(dx.is_finite() && dy.is_finite() && from.x.is_finite() && from.y.is_finite()) {
        return Some(0.0);
    }
    let h = map.resolution();
    let o = map.origin();
    let (gx, gy) = ((from.x - o.x) / h, (from.y - o.y) / h);
    let (mut ix, mut iy) = (gx.floor() as i64, gy.floor() as i64);
    if map.is_occupied_xy(ix, iy) {
        return Some(0.0);
    }
    let axis = |g: f64, i: i64, d: f64| -> (i64, f64, f64) {
        if d > 0.0 {
            (1, ((i + 1) as f64 - g) / d, 1.0 / d)
        } else if d < 0.0 {
            (-1, (i as f64 - g) / d, -1.0 / d)
        } else {
            (0, f64::INFINITY, f64::INFINITY)
        }
    };
    let (sx, mut tx, ddx) = axis(gx, ix, dx);
    let (sy, mut ty, ddy) = axis(gy, iy, dy);
    let t_end = max_len / h;
    loop {
        let t = if tx < ty {
            ix += sx;
            let t = tx;
            tx += ddx;
            t
        } else {
            iy += sy;
            let t = ty;
            ty += ddy;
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
}
