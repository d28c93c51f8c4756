//! Line of sight: which cells a straight segment touches, and whether two points see each other.
//!
//! The traversal is Amanatides and Woo's voxel walk made a supercover: where the segment passes
//! exactly through a cell corner, both cells beside the corner are visited too, so a sight line
//! never slips between two diagonal wall cells.

use crate::{Clearance, FreeSpace, GridMap, Point};

/// Whether `a` sees `b`: `|a - b| <= range_m` and every cell the segment touches is free on the
/// un-inflated map (cells off the map are occupied).
pub fn sees(map: &GridMap, a: Point, b: Point, range_m: f64) -> bool {
    if a.distance(b) > range_m {
        return false;
    }
    walk(map.origin(), map.resolution(), a, b, |x, y| {
        !map.is_occupied_xy(x, y)
    })
}

/// Whether a planning link holds between `a` and `b`: every point within `margin_m` of `a`
/// sees every point within `margin_m` of `b` (a "fat" line of sight), so that two robots
/// parked anywhere within the margin of their locations still see each other.
///
/// Conservative along the line: the two farthest such points are `|a - b| + 2 margin` apart,
/// which must be within `range_m`, and every segment between the two discs lies within
/// `margin` of the segment `ab`, so every cell the segment touches must be free with a
/// clearance of at least `margin` plus one and a half cells (from a cell's centre to any
/// point of it, and from an occupied cell's centre to its edge, rounded up). Within the
/// margin of either end the plain line must be free: a location may stand closer than the
/// margin to a wall (free space keeps only the robot's radius), and the robot parked there
/// stands on the free side of it. A margin of 0 is [`sees`] itself.
pub fn sees_with_margin(
    map: &GridMap,
    clearance: &Clearance,
    a: Point,
    b: Point,
    range_m: f64,
    margin_m: f64,
) -> bool {
    fat_sight(map, clearance, a, b, range_m, margin_m, 2.0 * margin_m)
}

/// [`sees_with_margin`] between a robot's location `a` and a point that does not move (the
/// start, the goal): only the robot may stand off its place, so the range loses one margin,
/// not two.
pub fn sees_fixed_with_margin(
    map: &GridMap,
    clearance: &Clearance,
    a: Point,
    fixed: Point,
    range_m: f64,
    margin_m: f64,
) -> bool {
    fat_sight(map, clearance, a, fixed, range_m, margin_m, margin_m)
}

/// The fat line of sight with `range_loss` taken off the range.
fn fat_sight(
    map: &GridMap,
    clearance: &Clearance,
    a: Point,
    b: Point,
    range_m: f64,
    margin_m: f64,
    range_loss: f64,
) -> bool {
    if margin_m <= 0.0 {
        return sees(map, a, b, range_m);
    }
    if a.distance(b) + range_loss > range_m {
        return false;
    }
    let res = map.resolution();
    let need = (margin_m + 1.5 * res) as f32;
    let near_end_sq = (margin_m + res).powi(2);
    let origin = map.origin();
    let within =
        |p: Point, cx: f64, cy: f64| (cx - p.x).powi(2) + (cy - p.y).powi(2) <= near_end_sq;
    walk(origin, res, a, b, |x, y| {
        if map.is_occupied_xy(x, y) {
            return false;
        }
        if clearance.at_xy(x, y) >= need {
            return true;
        }
        // Most cells have the clearance; only the others pay for the distance to the ends.
        let (cx, cy) = (
            origin.x + (x as f64 + 0.5) * res,
            origin.y + (y as f64 + 0.5) * res,
        );
        within(a, cx, cy) || within(b, cx, cy)
    })
}

/// Whether every cell the segment from `a` to `b` touches is in free space (inflated map).
pub fn segment_is_free(free: &FreeSpace, a: Point, b: Point) -> bool {
    walk(free.origin(), free.resolution(), a, b, |x, y| {
        free.is_free_xy(x, y)
    })
}

/// Visits the cells a segment touches from `a`'s to `b`'s, stopping at the first for which
/// `visit` returns false; returns whether all were accepted. Coordinates are signed cell
/// indices of a grid with the given origin and resolution.
pub fn walk(
    origin: Point,
    resolution: f64,
    a: Point,
    b: Point,
    mut visit: impl FnMut(i64, i64) -> bool,
) -> bool {
    let (ax, ay) = ((a.x - origin.x) / resolution, (a.y - origin.y) / resolution);
    let (bx, by) = ((b.x - origin.x) / resolution, (b.y - origin.y) / resolution);
    if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
        return false;
    }
    let (mut x, mut y) = (ax.floor() as i64, ay.floor() as i64);
    let (ex, ey) = (bx.floor() as i64, by.floor() as i64);
    let (dx, dy) = (bx - ax, by - ay);
    let step_x: i64 = if dx > 0.0 { 1 } else { -1 };
    let step_y: i64 = if dy > 0.0 { 1 } else { -1 };
    let t_delta_x = if dx != 0.0 {
        1.0 / dx.abs()
    } else {
        f64::INFINITY
    };
    let t_delta_y = if dy != 0.0 {
        1.0 / dy.abs()
    } else {
        f64::INFINITY
    };
    let next_x = if step_x > 0 { x as f64 + 1.0 } else { x as f64 };
    let next_y = if step_y > 0 { y as f64 + 1.0 } else { y as f64 };
    let mut t_max_x = if dx != 0.0 {
        (next_x - ax) / dx
    } else {
        f64::INFINITY
    };
    let mut t_max_y = if dy != 0.0 {
        (next_y - ay) / dy
    } else {
        f64::INFINITY
    };
    let mut left_x = (ex - x).abs();
    let mut left_y = (ey - y).abs();
    if !visit(x, y) {
        return false;
    }
    const TIE: f64 = 1e-9;
    while left_x > 0 || left_y > 0 {
        let take_x = left_x > 0 && (left_y == 0 || t_max_x < t_max_y - TIE);
        let take_y = left_y > 0 && (left_x == 0 || t_max_y < t_max_x - TIE);
        if take_x {
            x += step_x;
            t_max_x += t_delta_x;
            left_x -= 1;
        } else if take_y {
            y += step_y;
            t_max_y += t_delta_y;
            left_y -= 1;
        } else {
            // Through a corner: the two cells beside it count as touched.
            if !visit(x + step_x, y) || !visit(x, y + step_y) {
                return false;
            }
            x += step_x;
            y += step_y;
            t_max_x += t_delta_x;
            t_max_y += t_delta_y;
            left_x -= 1;
            left_y -= 1;
        }
        if !visit(x, y) {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn map_with(occupied: &[(usize, usize)]) -> GridMap {
        let mut cells = vec![false; 100];
        for &(x, y) in occupied {
            cells[y * 10 + x] = true;
        }
        GridMap::new(10, 10, 1.0, Point::default(), cells).unwrap()
    }

    #[test]
    fn a_wall_blocks_and_range_limits() {
        let map = map_with(&[(5, 0), (5, 1), (5, 2), (5, 3)]);
        assert!(!sees(
            &map,
            Point::new(1.5, 1.5),
            Point::new(8.5, 1.5),
            20.0
        ));
        assert!(sees(&map, Point::new(1.5, 6.5), Point::new(8.5, 6.5), 20.0));
        assert!(!sees(&map, Point::new(1.5, 6.5), Point::new(8.5, 6.5), 6.9));
    }

    #[test]
    fn a_sight_line_through_a_diagonal_corner_gap_is_blocked() {
        // Regression: a plain voxel walk stepped diagonally between (4,4) and (5,5).
        let map = map_with(&[(5, 4), (4, 5)]);
        assert!(!sees(
            &map,
            Point::new(2.0, 2.0),
            Point::new(7.0, 7.0),
            20.0
        ));
        assert!(sees(&map, Point::new(2.0, 2.0), Point::new(3.0, 3.0), 20.0));
    }

    #[test]
    fn a_link_at_the_edge_of_range_or_grazing_a_corner_holds_only_without_margin() {
        // A 20 x 10 m room at 0.05 m with one wall cell column ending at y = 5 m.
        let (w, h) = (400usize, 200usize);
        let mut cells = vec![false; w * h];
        for y in 0..100 {
            cells[y * w + 200] = true;
        }
        let map = GridMap::new(w, h, 0.05, Point::default(), cells).unwrap();
        let clearance = Clearance::of(&map);
        let (a, b) = (Point::new(2.0, 8.0), Point::new(9.95, 8.0));
        assert!(sees_with_margin(&map, &clearance, a, b, 8.0, 0.0));
        assert!(!sees_with_margin(&map, &clearance, a, b, 8.0, 0.2));
        // To a point that does not move only one margin is lost: 7.75 m holds, 7.85 m not.
        let fixed = Point::new(2.0, 8.0);
        assert!(sees_fixed_with_margin(
            &map,
            &clearance,
            Point::new(9.75, 8.0),
            fixed,
            8.0,
            0.2
        ));
        assert!(!sees_fixed_with_margin(
            &map,
            &clearance,
            Point::new(9.85, 8.0),
            fixed,
            8.0,
            0.2
        ));
        // A line 5 cm above the wall's top end sees past it, the fat line does not.
        let (c, d) = (Point::new(7.0, 5.08), Point::new(13.0, 5.08));
        assert!(sees_with_margin(&map, &clearance, c, d, 8.0, 0.0));
        assert!(!sees_with_margin(&map, &clearance, c, d, 8.0, 0.2));
        // Well clear of the wall, both hold.
        let (e, f) = (Point::new(7.0, 6.0), Point::new(13.0, 6.0));
        assert!(sees_with_margin(&map, &clearance, e, f, 8.0, 0.2));
        // Regression: a location nearer a wall than the margin linked to nothing, not even
        // its neighbour, and psi advised robots onto the location itself.
        let (g, k) = (Point::new(10.27, 2.0), Point::new(14.0, 2.0));
        assert!(sees_with_margin(&map, &clearance, g, k, 8.0, 0.2));
    }

    proptest! {
        #[test]
        fn visited_cells_are_connected_and_end_at_the_target(
            ax in 0.0f64..10.0, ay in 0.0f64..10.0, bx in 0.0f64..10.0, by in 0.0f64..10.0
        ) {
            let mut cells = Vec::new();
            walk(Point::default(), 1.0, Point::new(ax, ay), Point::new(bx, by), |x, y| {
                cells.push((x, y));
                true
            });
            prop_assert_eq!(cells[0], (ax.floor() as i64, ay.floor() as i64));
            prop_assert_eq!(*cells.last().unwrap(), (bx.floor() as i64, by.floor() as i64));
            for pair in cells.windows(2) {
                let d = (pair[0].0 - pair[1].0).abs() + (pair[0].1 - pair[1].1).abs();
                prop_assert!(d <= 2);
            }
            // Every cell the segment passes through (sampled finely) is visited.
            for k in 0..=200 {
                let t = k as f64 / 200.0;
                let p = ((ax + t * (bx - ax)).floor() as i64, (ay + t * (by - ay)).floor() as i64);
                prop_assert!(cells.contains(&p), "missed {:?}", p);
            }
        }
    }
}
