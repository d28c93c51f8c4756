//! Which robot a `kill = "cut-vertex"` fault takes.

use mrbp_cos::{cut_vertices, sees, GridMap, Point};

/// The robot of the standing `chain` (ids, start to goal) whose loss alone breaks every
/// chain of the live `robots` (`(id, position)`), from the start side, preferring one that
/// does not itself see a goal: with the only robot that sees a goal gone, nobody knows
/// where the goal is, and the paper's robots have no search phase to find it again (its
/// Sec. VI-B), so such a kill tests nothing about recovery. `None` when no robot is a cut
/// vertex.
pub fn cut_vertex_victim(
    map: &GridMap,
    start: Point,
    goals: &[Point],
    sight_range_m: f64,
    robots: &[(usize, Point)],
    chain: &[usize],
) -> Option<usize> {
    let positions: Vec<Point> = robots.iter().map(|&(_, p)| p).collect();
    let cuts: Vec<usize> = cut_vertices(map, start, goals, &positions, sight_range_m)
        .into_iter()
        .map(|k| robots[k].0)
        .collect();
    let position = |id: usize| robots.iter().find(|&&(r, _)| r == id).map(|&(_, p)| p);
    let in_chain = || chain.iter().copied().filter(|r| cuts.contains(r));
    in_chain()
        .find(|&r| {
            position(r).is_some_and(|p| !goals.iter().any(|&g| sees(map, p, g, sight_range_m)))
        })
        .or_else(|| in_chain().next())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 20 x 2 m corridor: sight 8 m, start at its west end, goal at its east end.
    fn corridor() -> GridMap {
        GridMap::new(200, 20, 0.1, Point::default(), vec![false; 4000]).unwrap()
    }

    #[test]
    fn the_robot_that_sees_the_goal_is_spared_when_another_cut_vertex_exists() {
        let map = corridor();
        let (start, goal) = (Point::new(0.5, 1.0), Point::new(19.5, 1.0));
        // Robot 7 sees the start, robot 3 sees the goal; both are cut vertices.
        let robots = [(3, Point::new(13.0, 1.0)), (7, Point::new(6.0, 1.0))];
        let victim = cut_vertex_victim(&map, start, &[goal], 8.0, &robots, &[7, 3]);
        assert_eq!(victim, Some(7));
    }

    #[test]
    fn with_no_chain_there_is_no_victim() {
        let map = corridor();
        let robots = [(0, Point::new(3.0, 1.0))];
        let v = cut_vertex_victim(
            &map,
            Point::new(0.5, 1.0),
            &[Point::new(19.5, 1.0)],
            8.0,
            &robots,
            &[],
        );
        assert_eq!(v, None);
    }
}
