//! Laser rays that skip empty space: a per-map table of how far a ray may jump from each
//! cell, and the grid walk that takes those jumps.
//!
//! From any point of a cell whose centre lies `C` cells from the nearest occupied cell's
//! centre (the map's [`Clearance`]), no occupied cell is nearer than `C - sqrt 2` cells. A ray
//! in that cell jumps the whole cells of `C - sqrt 2 - LANDING_CELLS` at once, landing in a
//! free cell short of every obstacle, and resumes the cell walk of [`super::first_occupied`] from there. Near walls,
//! where jumps would be short, it walks cell by cell. The crossing distances are computed
//! from the ray's origin with the walk's own formula, so the reading is the walk's, bit for
//! bit, except for a ray that passes within rounding of a cell corner.

use super::grid_walk::{cell_index, grid_start, Axis};
use mrbp_cos::{Clearance, GridMap, Point};
use std::f64::consts::SQRT_2;
use std::sync::Arc;

/// How far short of the nearest obstacle a jump lands, in cells: far more than the rounding
/// of an `f32` clearance or of the landing point, so the landing cell is surely free.
const LANDING_CELLS: f32 = 0.01;

/// A map with its jump table, for casting many rays.
#[derive(Debug, Clone)]
pub struct RayCaster {
    map: Arc<GridMap>,
    /// Per cell: 0 if occupied, else one more than the whole cells a ray may jump from any
    /// point of it (capped). A byte per cell, as small as the map, so that the walk reads
    /// one compact table.
    code: Vec<u8>,
}

impl RayCaster {
    /// The jump table of `map` (one distance transform, linear in the cells).
    pub fn new(map: Arc<GridMap>) -> Self {
        let clearance = Clearance::of(&map);
        Self::with_clearance(map, &clearance)
    }

    /// The jump table of `map` from its clearance, computed once elsewhere (the chain-of-sight
    /// model keeps one); a clearance of another size is computed again.
    pub fn with_clearance(map: Arc<GridMap>, clearance: &Clearance) -> Self {
        if (clearance.width(), clearance.height()) != (map.width(), map.height()) {
            return Self::new(map);
        }
        let per_cell = 1.0 / map.resolution() as f32;
        let margin = SQRT_2 as f32 + LANDING_CELLS;
        let code = clearance
            .as_slice()
            .iter()
            .zip(map.cells())
            .map(|(&c, &occupied)| {
                if occupied {
                    0
                } else {
                    // Truncation toward zero keeps the jump a lower bound.
                    1 + (c * per_cell - margin).clamp(0.0, 254.0) as u8
                }
            })
            .collect();
        Self { map, code }
    }

    /// The map rays are cast on.
    pub fn map(&self) -> &Arc<GridMap> {
        &self.map
    }

    /// Distance from `from` along the unit direction `dir` to where the ray enters the first
    /// occupied cell (zero if `from` is in one; off the map is occupied), or `None` if that is
    /// farther than `max_len`: the answer of [`super::first_occupied`].
    pub fn first_occupied(&self, from: Point, dir: (f64, f64), max_len: f64) -> Option<f64> {
        let map = &*self.map;
        let (dx, dy) = dir;
        let Some((gx, gy)) = grid_start(map, from, dir) else {
            return Some(0.0);
        };
        let h = map.resolution();
        let (mut ix, mut iy) = (cell_index(gx), cell_index(gy));
        let mut code = self.code_at(ix, iy);
        if code == 0 {
            return Some(0.0);
        }
        let (ax, ay) = (Axis::new(gx, dx), Axis::new(gy, dy));
        let (mut tx, mut ty) = (ax.crossing(ix), ay.crossing(iy));
        let t_end = max_len / h;
        // The walk is in free cell (ix, iy) with code `code`, entered at `t_in`.
        let mut t_in = 0.0;
        loop {
            if code >= 2 {
                t_in += f64::from(code - 1);
                if t_in >= t_end {
                    return None;
                }
                ix = cell_index(gx + t_in * dx);
                iy = cell_index(gy + t_in * dy);
                tx = ax.crossing(ix);
                ty = ay.crossing(iy);
                code = self.code_at(ix, iy);
                if code != 0 {
                    continue;
                }
                // Unreachable by the margin; should rounding ever land in a wall, walk on.
            }
            if tx < ty {
                ix += ax.step;
                t_in = tx;
                tx = ax.crossing(ix);
            } else {
                iy += ay.step;
                t_in = ty;
                ty = ay.crossing(iy);
            }
            if t_in > t_end {
                return None;
            }
            code = self.code_at(ix, iy);
            if code == 0 {
                return Some(t_in * h);
            }
        }
    }
}

impl RayCaster {
    /// The code of cell `(x, y)`: 0 for occupied cells and off the map.
    fn code_at(&self, x: i64, y: i64) -> u8 {
        let (w, h) = (self.map.width() as i64, self.map.height() as i64);
        if x < 0 || y < 0 || x >= w || y >= h {
            return 0;
        }
        self.code[(y * w + x) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::super::grid_walk::first_occupied;
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The walk and the jumps agree on random rays over the shipped floor: bit for bit on
    /// nearly all, and within a cell on the rest (rays through a corner).
    #[test]
    fn jumping_rays_read_what_the_cell_walk_reads() {
        let map = Arc::new(mrbp_cos::floor());
        let caster = RayCaster::new(map.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut exact, mut hits, n) = (0, 0, 20_000);
        for _ in 0..n {
            let from = Point::new(rng.random_range(-1.0..41.0), rng.random_range(-1.0..21.0));
            let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let dir = (a.cos(), a.sin());
            let len = rng.random_range(0.0..12.0);
            let walk = first_occupied(&map, from, dir, len);
            let jump = caster.first_occupied(from, dir, len);
            hits += usize::from(walk.is_some_and(|d| d > 0.0));
            match (walk, jump) {
                (Some(a), Some(b)) => {
                    assert!(
                        (a - b).abs() <= map.resolution(),
                        "{from:?} {dir:?}: {a} {b}"
                    );
                    exact += usize::from(a == b);
                }
                (None, None) => exact += 1,
                other => panic!("{from:?} {dir:?} {len}: {other:?}"),
            }
        }
        assert!(exact >= n - n / 1000, "only {exact} of {n} bit-equal");
        assert!(
            hits > n / 4,
            "too few rays hit a wall to prove anything: {hits}"
        );
    }

    #[test]
    fn a_ray_along_a_wall_and_a_ray_across_open_space_stop_where_the_walk_does() {
        // 10 m x 10 m of 5 cm cells, walls round the edge and a wall at x = 7 m.
        let (w, h) = (200usize, 200usize);
        let cells = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                x == 0 || y == 0 || x == w - 1 || y == h - 1 || x == 140
            })
            .collect();
        let map = Arc::new(GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).unwrap());
        let caster = RayCaster::new(map.clone());
        for (from, dir) in [
            (Point::new(1.0, 5.0), (1.0, 0.0)),
            (Point::new(6.93, 1.0), (0.0, 1.0)),
            (Point::new(2.0, 2.0), (0.6, 0.8)),
        ] {
            let walk = first_occupied(&map, from, dir, 20.0);
            assert!(walk.is_some());
            assert_eq!(caster.first_occupied(from, dir, 20.0), walk);
        }
    }
}
