//! Chain checks on physical positions: is there a chain of sight from the start to the goal,
//! and which robots' loss would break it.

use std::collections::VecDeque;

use crate::{sees, GridMap, Point};

/// The robots (indices into `positions`) of a shortest chain of sight from `start` to `goal`,
/// in order from the start side; `Some(vec![])` when the start sees the goal itself, `None`
/// when no chain exists. Breadth-first search over the `sees` graph of start, robots and goal.
pub fn chain(
    map: &GridMap,
    start: Point,
    goal: Point,
    positions: &[Point],
    sight_range_m: f64,
) -> Option<Vec<usize>> {
    chain_without(map, start, goal, positions, sight_range_m, None)
}

/// The robots whose loss alone breaks every chain from start to goal (cut vertices between
/// them), ascending; empty when there is no chain at all.
pub fn cut_vertices(
    map: &GridMap,
    start: Point,
    goal: Point,
    positions: &[Point],
    sight_range_m: f64,
) -> Vec<usize> {
    let Some(shortest) = chain(map, start, goal, positions, sight_range_m) else {
        return Vec::new();
    };
    // A robot on every chain is on the shortest one; test only those.
    let mut cuts: Vec<usize> = shortest
        .into_iter()
        .filter(|&r| chain_without(map, start, goal, positions, sight_range_m, Some(r)).is_none())
        .collect();
    cuts.sort_unstable();
    cuts
}

fn chain_without(
    map: &GridMap,
    start: Point,
    goal: Point,
    positions: &[Point],
    range: f64,
    skip: Option<usize>,
) -> Option<Vec<usize>> {
    if sees(map, start, goal, range) {
        return Some(Vec::new());
    }
    let n = positions.len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    for (i, &p) in positions.iter().enumerate() {
        if Some(i) != skip && sees(map, start, p, range) {
            seen[i] = true;
            queue.push_back(i);
        }
    }
    while let Some(u) = queue.pop_front() {
        if sees(map, positions[u], goal, range) {
            let mut path = vec![u];
            let mut at = u;
            while let Some(p) = parent[at] {
                path.push(p);
                at = p;
            }
            path.reverse();
            return Some(path);
        }
        for v in 0..n {
            if !seen[v] && Some(v) != skip && sees(map, positions[u], positions[v], range) {
                seen[v] = true;
                parent[v] = Some(u);
                queue.push_back(v);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L-shaped corridor: 10 x 10 m open with a 7 x 7 m block in the upper right.
    fn l_map() -> GridMap {
        let mut cells = vec![false; 100 * 100];
        for y in 30..100 {
            for x in 30..100 {
                cells[y * 100 + x] = true;
            }
        }
        GridMap::new(100, 100, 0.1, Point::default(), cells).unwrap()
    }

    #[test]
    fn a_corner_robot_links_the_two_legs_and_is_a_cut_vertex() {
        let map = l_map();
        let (start, goal) = (Point::new(9.0, 1.5), Point::new(1.5, 9.0));
        assert_eq!(chain(&map, start, goal, &[], 20.0), None);
        let robots = [
            Point::new(5.0, 2.0),
            Point::new(1.5, 1.5),
            Point::new(2.0, 1.0),
        ];
        assert_eq!(chain(&map, start, goal, &robots, 20.0), Some(vec![1]));
        // Robot 2 also sees both ends, so neither corner robot alone is a cut vertex.
        assert_eq!(
            cut_vertices(&map, start, goal, &robots, 20.0),
            Vec::<usize>::new()
        );
        assert_eq!(cut_vertices(&map, start, goal, &robots[..2], 20.0), vec![1]);
        // With a short sight range the chain needs relays.
        let relay = [
            Point::new(1.5, 1.5),
            Point::new(5.0, 1.5),
            Point::new(1.5, 5.0),
        ];
        assert_eq!(chain(&map, start, goal, &relay, 4.5), Some(vec![1, 0, 2]));
    }
}
