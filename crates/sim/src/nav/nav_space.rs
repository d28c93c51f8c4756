//! What navigation plans over: the free space of a robot's centre and, unless the
//! Player-style wavefront is wanted, the cost of driving near its edge.

use super::Route;
use mrbp_cos::{FreeSpace, Point, SearchGrid, WallCost, WallCostParams};
use std::sync::{Arc, Mutex};

/// Free space and its wall cost, shared by every navigator of a team (cheap to clone).
#[derive(Debug, Clone)]
pub struct NavSpace {
    free: Arc<FreeSpace>,
    cost: Option<Arc<WallCost>>,
    /// The grid bounded plans search in, made at the first one and shared by the clones.
    grid: Arc<Mutex<Option<SearchGrid>>>,
}

impl NavSpace {
    /// Plans over `free`, with the wall cost of `wall_cost` (`None`: every free cell costs
    /// its length, the paper's wavefront).
    pub fn new(free: Arc<FreeSpace>, wall_cost: Option<WallCostParams>) -> Self {
        let cost = wall_cost.map(|p| Arc::new(WallCost::of(&free, p)));
        Self {
            free,
            cost,
            grid: Arc::default(),
        }
    }

    /// The free space.
    pub fn free(&self) -> &Arc<FreeSpace> {
        &self.free
    }

    /// The wall cost, if plans weigh one.
    pub fn wall_cost(&self) -> Option<&WallCost> {
        self.cost.as_deref()
    }

    /// A route to `target` over this space; `None` when the target is off the map.
    pub fn plan(&self, target: Point) -> Option<Route> {
        self.plan_over(&self.free, target)
    }

    /// A route to `target` for a robot at `from`, searched only as far beyond the robot as
    /// [`Route::plan_from`] says; `None` when the target is off the map.
    pub fn plan_from(&self, target: Point, from: Point) -> Option<Route> {
        match self.grid.try_lock() {
            Ok(mut grid) => {
                let grid = grid.get_or_insert_with(|| self.search_grid());
                Route::plan_from(grid, target, from)
            }
            // Held by a clone on another thread (or left by a panic there): a grid of its own.
            Err(_) => Route::plan_from(&mut self.search_grid(), target, from),
        }
    }

    /// A grid for searches over this space, weighed by its wall cost if it has one.
    fn search_grid(&self) -> SearchGrid {
        match &self.cost {
            Some(cost) => SearchGrid::weighted(self.free.clone(), cost),
            None => SearchGrid::new(self.free.clone()),
        }
    }

    /// A route to `target` over `free`, a copy of this space with cells taken out (bodies
    /// in the way), weighing the same wall cost.
    pub fn plan_over(&self, free: &FreeSpace, target: Point) -> Option<Route> {
        match &self.cost {
            Some(cost) => Route::plan_weighted(free, cost, target),
            None => Route::plan(free, target),
        }
    }
}
