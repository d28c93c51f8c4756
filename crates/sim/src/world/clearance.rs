//! Exact distance from a point to the nearest occupied cell, searched in a local window.
//!
//! The distance is measured to the nearest point of the occupied cell's square (not to its
//! centre), so "clearance >= radius" really means the disc touches no occupied cell. Cells
//! off the map count as occupied, so the map's edge is a wall.
//!
//! `mrbp_cos::Clearance` is a different measure on purpose: a whole-map field from cell centre
//! to cell centre, which the inflation and the location lattice use. It can read up to half a
//! cell more than this exact query, so a location may sit a few millimetres too close to a
//! wall for a body to stand exactly on it; the navigator's arrival tolerance absorbs that,
//! and scenario poses are checked with this query, as the world checks them.

use mrbp_cos::{GridMap, Point};

/// Distance in metres from `p` to the nearest occupied cell, or `reach` if no occupied cell
/// lies within `reach`. Cost: the `(2 reach / resolution + 2)^2` cells of the window.
pub fn clearance(map: &GridMap, p: Point, reach: f64) -> f64 {
    let h = map.resolution();
    let o = map.origin();
    let gx = (p.x - o.x) / h;
    let gy = (p.y - o.y) / h;
    let r = reach / h;
    let (x0, x1) = ((gx - r).floor() as i64, (gx + r).floor() as i64);
    let (y0, y1) = ((gy - r).floor() as i64, (gy + r).floor() as i64);
    let mut best2 = r * r;
    let mut found = false;
    for cy in y0..=y1 {
        // Distance along y from the point to the row's band [cy, cy + 1].
        let dy = band_gap(gy, cy);
        let dy2 = dy * dy;
        if dy2 >= best2 {
            continue;
        }
        for cx in x0..=x1 {
            let dx = band_gap(gx, cx);
            let d2 = dx * dx + dy2;
            if d2 < best2 && map.is_occupied_xy(cx, cy) {
                best2 = d2;
                found = true;
            }
        }
    }
    if found {
        best2.sqrt() * h
    } else {
        // Exactly `reach`, not a rounded `sqrt(r^2) * h`: callers compare against it.
        reach
    }
}

/// Gap between coordinate `g` and the unit interval `[c, c + 1]` (zero inside it).
fn band_gap(g: f64, c: i64) -> f64 {
    let lo = c as f64;
    if g < lo {
        lo - g
    } else if g > lo + 1.0 {
        g - lo - 1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_with_wall_column(x: usize) -> GridMap {
        let (w, h) = (10, 10);
        let cells = (0..w * h).map(|i| i % w == x).collect();
        GridMap::new(w, h, 0.1, Point::new(0.0, 0.0), cells).unwrap()
    }

    #[test]
    fn clearance_is_measured_to_the_cell_boundary_not_its_centre() {
        let map = map_with_wall_column(5); // wall occupies x in [0.5, 0.6)
        let d = clearance(&map, Point::new(0.3, 0.5), 1.0);
        assert!((d - 0.2).abs() < 1e-9, "{d}");
        let d = clearance(&map, Point::new(0.75, 0.5), 1.0);
        assert!((d - 0.15).abs() < 1e-9, "{d}");
    }

    #[test]
    fn the_map_edge_counts_as_a_wall_and_reach_caps_the_answer() {
        let map = map_with_wall_column(100); // no wall inside the map
        let d = clearance(&map, Point::new(0.5, 0.13), 1.0);
        assert!((d - 0.13).abs() < 1e-9, "{d}");
        assert_eq!(clearance(&map, Point::new(0.5, 0.5), 0.2), 0.2);
    }
}
