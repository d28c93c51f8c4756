//! The cost of driving close to obstacles: a multiplier per free cell that grows as the cell
//! nears the edge of free space, so that a plan over it keeps to the middle of doors and
//! passages where it can (Nav2's inflation layer, in the form of a step cost).
//!
//! A cell `e` metres inside free space (from the nearest cell that is not free) costs
//! `1 + weight * exp(-e / decay_m)` per metre crossed. With the defaults, a cell on the edge
//! costs 7 per metre, one 30 cm in about 1.8 and one a metre in 1.0: a route takes a gap at
//! the edge of what the robot fits through only when the way around is several times longer.
//!
//! ```
//! use mrbp_cos::{DistanceField, FreeSpace, GridMap, Point, WallCost, WallCostParams};
//!
//! // A 4 m x 2 m room at 10 cm cells.
//! let map = GridMap::new(40, 20, 0.1, Point::new(0.0, 0.0), vec![false; 800])?;
//! let free = FreeSpace::inflate(&map, 0.2);
//! let cost = WallCost::of(&free, WallCostParams::default());
//! let edge = free.cell_of(Point::new(2.0, 0.25)).unwrap();
//! let middle = free.cell_of(Point::new(2.0, 1.0)).unwrap();
//! assert!(cost.multiplier(edge) > 3.0 * cost.multiplier(middle));
//! // A field over it: cost-weighted metres, never less than the geodesic distance.
//! let source = free.cell_of(Point::new(0.5, 1.0)).unwrap();
//! let weighted = DistanceField::weighted(&free, &cost, source);
//! let plain = DistanceField::from_cell(&free, source);
//! assert!(weighted.distance(edge) >= plain.distance(edge));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::{Cell, Clearance, FreeSpace, GridMap};

/// How steeply the cost grows toward the edge of free space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallCostParams {
    /// Extra cost per metre on the edge of free space.
    pub weight: f32,
    /// Metres over which the extra cost falls by a factor e.
    pub decay_m: f32,
}

impl Default for WallCostParams {
    fn default() -> Self {
        Self {
            weight: 6.0,
            decay_m: 0.15,
        }
    }
}

/// The cost per metre of crossing each cell of a free space (1 far from obstacles, more near
/// them); cells that are not free have none (they are never entered).
#[derive(Debug, Clone, PartialEq)]
pub struct WallCost {
    width: usize,
    height: usize,
    per_metre: Vec<f32>,
    /// The same, with a border of one cell (cost 1) round the grid: the layout the distance
    /// search runs on, kept so that no plan has to copy the costs into it.
    padded: Vec<f32>,
    params: WallCostParams,
}

impl WallCost {
    /// The cost over `free`: each free cell's depth inside it is the distance from its centre
    /// to the centre of the nearest cell that is not free (or beyond the map's edge), less
    /// half a cell.
    pub fn of(free: &FreeSpace, params: WallCostParams) -> WallCost {
        let (w, h) = (free.width(), free.height());
        let blocked: Vec<bool> = free.as_slice().iter().map(|&f| !f).collect();
        // Safe: the dimensions and resolution come from a free space built on a valid map.
        let mask = GridMap::new(w, h, free.resolution(), free.origin(), blocked)
            .expect("a free space has valid dimensions");
        let depth = Clearance::of(&mask);
        let half_cell = free.resolution() as f32 / 2.0;
        let per_metre = depth
            .as_slice()
            .iter()
            .map(|&d| {
                let inside = (d - half_cell).max(0.0);
                1.0 + params.weight * (-inside / params.decay_m).exp()
            })
            .collect::<Vec<f32>>();
        let pw = w + 2;
        let mut padded = vec![1.0f32; pw * (h + 2)];
        for (y, row) in per_metre.chunks_exact(w).enumerate() {
            let at = (y + 1) * pw + 1;
            padded[at..at + w].copy_from_slice(row);
        }
        WallCost {
            width: w,
            height: h,
            per_metre,
            padded,
            params,
        }
    }

    /// The cost per metre of crossing `cell` (1 off the map: it is never entered).
    pub fn multiplier(&self, cell: Cell) -> f32 {
        if (cell.x as usize) < self.width && (cell.y as usize) < self.height {
            self.per_metre[cell.y as usize * self.width + cell.x as usize]
        } else {
            1.0
        }
    }

    /// The cost per metre of every cell, row-major from the bottom row.
    pub fn as_slice(&self) -> &[f32] {
        &self.per_metre
    }

    /// [`as_slice`](Self::as_slice) with a border of one cell of cost 1 round the grid, rows
    /// of `width + 2`.
    pub fn padded(&self) -> &[f32] {
        &self.padded
    }

    /// The largest cost per metre any cell can have.
    pub fn max_multiplier(&self) -> f32 {
        1.0 + self.params.weight.max(0.0)
    }

    /// The parameters it was built with.
    pub fn params(&self) -> WallCostParams {
        self.params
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DistanceField, Point};

    /// Two rooms joined by two doors in a 30 cm wall: a narrow one on the straight line and
    /// a wide one a little out of the way.
    fn two_doors() -> (FreeSpace, Cell, Cell) {
        let (w, h) = (60usize, 80usize);
        let mut cells = vec![false; w * h];
        for y in 0..h {
            // The wall at x 2.9..3.2 m, with a 0.6 m door at y 2.7..3.3 m and a 2 m one at
            // 3.8..5.8 m.
            let door = (27..33).contains(&y) || (38..58).contains(&y);
            if !door {
                for x in 29..32 {
                    cells[y * w + x] = true;
                }
            }
        }
        let map = GridMap::new(w, h, 0.1, Point::default(), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.25);
        let a = free.cell_of(Point::new(1.0, 3.0)).unwrap();
        let b = free.cell_of(Point::new(5.0, 3.0)).unwrap();
        (free, a, b)
    }

    #[test]
    fn the_cost_falls_with_depth_and_is_one_far_inside() {
        let (free, _, _) = two_doors();
        let cost = WallCost::of(&free, WallCostParams::default());
        let near = cost.multiplier(free.cell_of(Point::new(1.0, 0.3)).unwrap());
        let mid = cost.multiplier(free.cell_of(Point::new(1.0, 0.6)).unwrap());
        let far = cost.multiplier(free.cell_of(Point::new(1.5, 3.0)).unwrap());
        assert!(near > mid && mid > far, "{near} {mid} {far}");
        assert!((far - 1.0).abs() < 0.01, "{far}");
        assert!(near <= cost.max_multiplier());
    }

    #[test]
    fn a_weighted_plan_takes_the_wide_door_and_a_plain_one_the_narrow() {
        let (free, a, b) = two_doors();
        let cost = WallCost::of(&free, WallCostParams::default());
        let plain = DistanceField::from_cell(&free, b);
        let weighted = DistanceField::weighted(&free, &cost, b);
        // Descend each field from `a` and see which door it crosses the wall in.
        let door_row = |f: &DistanceField| {
            let mut c = a;
            while c != b {
                let next = crate::EIGHT_NEIGHBOURS
                    .iter()
                    .map(|&(dx, dy)| Cell::new((c.x as i64 + dx) as u32, (c.y as i64 + dy) as u32))
                    .filter(|&n| free.is_free(n))
                    .min_by(|p, q| f.distance(*p).total_cmp(&f.distance(*q)))
                    .unwrap();
                if next.x == 30 {
                    return next.y;
                }
                c = next;
            }
            unreachable!("the descent crosses the wall")
        };
        assert!((27..33).contains(&door_row(&plain)));
        assert!((38..58).contains(&door_row(&weighted)));
        assert!(weighted.distance(a) >= plain.distance(a));
    }
}
