//! The wavefront planner: a distance transform from the target over inflated free space, and
//! the lookahead point found by descending it.

use mrbp_cos::{
    Cell, DistanceField, FreeSpace, Point, SearchBound, SearchGrid, WallCost, EIGHT_NEIGHBOURS,
};
use std::sync::Arc;

/// How far around a robot outside free space (in the inflation margin, say after a push) the
/// route looks for a cell to rejoin the field, in cells.
const REJOIN_CELLS: i64 = 8;

/// How far beyond the robot it is planned for a route searches: 5 m farther than the robot is
/// from its target, so that every cell within 5 m of the robot is final. A robot drives
/// downhill, and its controller reads the field a rollout (about a metre) around it; a robot
/// pushed out of the searched region plans again. (Half as far again plus 10 m, as before,
/// searched most of a 100 m map for a robot 50 m from its target: a tenth of a 500-robot run.)
const BOUND_FACTOR: f32 = 1.0;
const BOUND_SLACK_M: f32 = 5.0;

/// The cell where a robot at `p` joins free space: its own, or (pushed into the inflation
/// margin) the free cell nearest to it within [`REJOIN_CELLS`]. A bounded search must reach a
/// free cell, or it searches the whole map.
fn rejoin_cell(free: &FreeSpace, p: Point) -> Option<Cell> {
    let here = free.cell_of(p)?;
    if free.is_free(here) {
        return Some(here);
    }
    let mut best: Option<(f64, Cell)> = None;
    for c in free
        .cells_around(here, REJOIN_CELLS)
        .filter(|&c| free.is_free(c))
    {
        let d = p.distance(free.center_of(c));
        if best.is_none_or(|(b, _)| d < b) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c).or(Some(here))
}

/// A plan to one target: the geodesic distance from the target to every free cell, or, for a
/// route planned from a robot's position, to every cell up to a bound beyond the robot. Cheap
/// to clone (the field is shared), so robots with the same target can share one.
#[derive(Debug, Clone)]
pub struct Route {
    target: Point,
    field: Arc<DistanceField>,
}

impl Route {
    /// Plan to `target` over `free`; `None` when the target is off the map.
    pub fn plan(free: &FreeSpace, target: Point) -> Option<Route> {
        DistanceField::from_point(free, target).map(|f| Route {
            target,
            field: Arc::new(f),
        })
    }

    /// Plan to `target` over `free`, each step weighed by the wall cost of the cell it
    /// enters ([`DistanceField::weighted`]): the route keeps to the middle of passages.
    /// `None` when the target is off the map.
    pub fn plan_weighted(free: &FreeSpace, cost: &WallCost, target: Point) -> Option<Route> {
        free.cell_of(target).map(|c| Route {
            target,
            field: Arc::new(DistanceField::weighted(free, cost, c)),
        })
    }

    /// Plan to `target` over `grid`'s free space (weighed by its wall cost, if it has one)
    /// for a robot at `from`: searched until every cell up to the robot's distance plus 5 m
    /// is settled, so that the plan costs the region between the two, not the whole map.
    /// `None` when the target is off the map.
    pub fn plan_from(grid: &mut SearchGrid, target: Point, from: Point) -> Option<Route> {
        let free = grid.free();
        let source = free.cell_of(target)?;
        let bound = rejoin_cell(free, from).map(|reach| SearchBound {
            reach,
            factor: BOUND_FACTOR,
            slack_m: BOUND_SLACK_M,
        });
        Some(Route {
            target,
            field: Arc::new(grid.toward(source, bound)),
        })
    }

    /// Whether the route says where to go from `p`: its field reaches `p` or a cell near it,
    /// or it was searched to the end (so that nothing found means nothing to find).
    pub fn covers(&self, free: &FreeSpace, p: Point) -> bool {
        self.field.limit().is_infinite() || self.entry(free, p).is_some()
    }

    /// A route from a field already computed for `target`.
    pub fn from_field(target: Point, field: Arc<DistanceField>) -> Route {
        Route { target, field }
    }

    /// The target.
    pub fn target(&self) -> Point {
        self.target
    }

    /// The shared distance field.
    pub fn field(&self) -> &Arc<DistanceField> {
        &self.field
    }

    /// Geodesic metres (cost-weighted for a weighted route) from `p`'s cell to the target
    /// (infinite when unreachable).
    pub fn distance_at(&self, free: &FreeSpace, p: Point) -> f32 {
        free.cell_of(p)
            .map_or(f32::INFINITY, |c| self.field.distance(c))
    }

    /// The point to steer toward from `p`: the centre of the cell reached by descending the
    /// field `cells` steps from `p`'s cell (or from the best reachable cell near it), or the
    /// target itself once the descent reaches its cell. `None` when nothing near `p` reaches
    /// the target.
    pub fn lookahead(&self, free: &FreeSpace, p: Point, cells: usize) -> Option<Point> {
        let cell = self.descent(free, p)?.take(cells + 1).last()?;
        if cell == self.field.source() {
            return Some(self.target);
        }
        Some(free.center_of(cell))
    }

    /// The way a robot at `p` will drive: the centres of the cells down the field from `p`'s
    /// entry cell, at most `cells` of them after it, ending at the target's cell. Empty when
    /// nothing near `p` reaches the target.
    pub fn path(&self, free: &FreeSpace, p: Point, cells: usize) -> Vec<Point> {
        self.descent(free, p)
            .into_iter()
            .flatten()
            .take(cells + 1)
            .map(|c| free.center_of(c))
            .collect()
    }

    /// The cells down the field from `p`'s entry cell (itself first) to the source.
    fn descent(&self, free: &FreeSpace, p: Point) -> Option<impl Iterator<Item = Cell> + '_> {
        let entry = self.entry(free, p)?;
        let source = self.field.source();
        Some(std::iter::successors(Some(entry), move |&c| {
            (c != source).then(|| self.downhill(c)).flatten()
        }))
    }

    /// `p`'s own cell if it reaches the target, else the nearby cell minimising field
    /// distance plus the straight distance to it; ties go to the first in row-major order.
    fn entry(&self, free: &FreeSpace, p: Point) -> Option<Cell> {
        let here = free.cell_of(p)?;
        if self.field.distance(here).is_finite() {
            return Some(here);
        }
        let mut best: Option<(f64, Cell)> = None;
        for c in free.cells_around(here, REJOIN_CELLS) {
            let d = self.field.distance(c) as f64;
            if d.is_finite() {
                let cost = d + p.distance(free.center_of(c));
                if best.is_none_or(|(b, _)| cost < b) {
                    best = Some((cost, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// The 8-neighbour with the smallest distance, if smaller than `cell`'s own.
    fn downhill(&self, cell: Cell) -> Option<Cell> {
        let mut best = (self.field.distance(cell), None);
        for (dx, dy) in EIGHT_NEIGHBOURS {
            let (x, y) = (cell.x as i64 + dx, cell.y as i64 + dy);
            if x < 0 || y < 0 {
                continue;
            }
            let c = Cell::new(x as u32, y as u32);
            let d = self.field.distance(c);
            if d < best.0 {
                best = (d, Some(c));
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrbp_cos::GridMap;

    #[test]
    fn the_lookahead_goes_around_a_wall_not_through_it() {
        // 4 m x 4 m, 0.1 m cells, a wall at x = 2 m from the bottom up to y = 3 m.
        let (w, h) = (40, 40);
        let cells = (0..w * h).map(|i| i % w == 20 && i / w < 30).collect();
        let map = GridMap::new(w, h, 0.1, Point::new(0.0, 0.0), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.25);
        let route = Route::plan(&free, Point::new(3.0, 1.0)).unwrap();
        let look = route.lookahead(&free, Point::new(1.0, 1.0), 6).unwrap();
        assert!(look.y > 1.3, "heads up toward the gap: {look:?}");
        assert!(route.distance_at(&free, Point::new(1.0, 1.0)) > 4.0);
        let near = route.lookahead(&free, Point::new(2.9, 1.0), 6).unwrap();
        assert_eq!(near, Point::new(3.0, 1.0));
    }

    /// Regression: a robot pushed into the inflation margin stands on a cell no search
    /// settles, and its plan searched the whole map (a tenth of a 500-robot run).
    #[test]
    fn a_robot_in_the_inflation_margin_gets_a_bounded_plan_that_covers_it() {
        // 30 m x 4 m, 0.1 m cells, a wall along the bottom inflated by 0.3 m.
        let (w, h) = (300, 40);
        let cells = (0..w * h).map(|i| i / w == 0).collect();
        let map = GridMap::new(w, h, 0.1, Point::new(0.0, 0.0), cells).unwrap();
        let free = std::sync::Arc::new(FreeSpace::inflate(&map, 0.3));
        let robot = Point::new(4.0, 0.25);
        assert!(!free.is_free(free.cell_of(robot).unwrap()));
        let mut grid = SearchGrid::new(free.clone());
        let route = Route::plan_from(&mut grid, Point::new(2.0, 2.0), robot).unwrap();
        assert!(route.field().limit().is_finite(), "bounded");
        assert!(route.field().as_slice().len() < w * h / 2);
        assert!(route.covers(&free, robot));
        assert!(route.lookahead(&free, robot, 6).is_some());
    }
}
