//! Chain checks on physical positions: does a chain (with several goals, a tree) of sight
//! link the start to every goal, and which robots' loss would break it.

use std::collections::VecDeque;

use crate::{sees, GridMap, Point};

/// The robots (indices into `positions`) that link `start` to every one of `goals` by sight:
/// for one goal a shortest chain in order from the start side; for several, the union of a
/// shortest chain to each goal (one breadth-first tree, so the chains share their common
/// part), each goal's chain from the start side in the order the goals are given, a robot
/// listed once. `Some(vec![])` when the start sees every goal itself, `None` when some goal
/// cannot be linked. Breadth-first search over the `sees` graph of start, robots and goals.
pub fn chain(
    map: &GridMap,
    start: Point,
    goals: &[Point],
    positions: &[Point],
    sight_range_m: f64,
) -> Option<Vec<usize>> {
    chain_without(map, start, goals, positions, sight_range_m, None)
}

/// The robots whose loss alone unlinks some goal from the start (cut vertices of the
/// chain), ascending; empty when not every goal is linked at all.
pub fn cut_vertices(
    map: &GridMap,
    start: Point,
    goals: &[Point],
    positions: &[Point],
    sight_range_m: f64,
) -> Vec<usize> {
    let Some(shortest) = chain(map, start, goals, positions, sight_range_m) else {
        return Vec::new();
    };
    // A robot on every chain to some goal is on the shortest one to it; test only those.
    let mut cuts: Vec<usize> = shortest
        .into_iter()
        .filter(|&r| chain_without(map, start, goals, positions, sight_range_m, Some(r)).is_none())
        .collect();
    cuts.sort_unstable();
    cuts
}

/// Who links a goal to the start in the breadth-first search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seer {
    /// Nobody reached so far sees it.
    Nobody,
    /// The start sees it itself.
    Start,
    /// This robot, the first in breadth-first order that sees it.
    Robot(usize),
}

fn chain_without(
    map: &GridMap,
    start: Point,
    goals: &[Point],
    positions: &[Point],
    range: f64,
    skip: Option<usize>,
) -> Option<Vec<usize>> {
    let mut seer: Vec<Seer> = goals
        .iter()
        .map(|&g| match sees(map, start, g, range) {
            true => Seer::Start,
            false => Seer::Nobody,
        })
        .collect();
    let mut unlinked = seer.iter().filter(|&&s| s == Seer::Nobody).count();
    let n = positions.len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    if unlinked > 0 {
        for (i, &p) in positions.iter().enumerate() {
            if Some(i) != skip && sees(map, start, p, range) {
                seen[i] = true;
                queue.push_back(i);
            }
        }
    }
    while let Some(u) = queue.pop_front() {
        for (s, &g) in seer.iter_mut().zip(goals) {
            if *s == Seer::Nobody && sees(map, positions[u], g, range) {
                *s = Seer::Robot(u);
                unlinked -= 1;
            }
        }
        if unlinked == 0 {
            break;
        }
        for v in 0..n {
            if !seen[v] && Some(v) != skip && sees(map, positions[u], positions[v], range) {
                seen[v] = true;
                parent[v] = Some(u);
                queue.push_back(v);
            }
        }
    }
    if unlinked > 0 {
        return None;
    }
    let mut robots = Vec::new();
    let ends = seer.into_iter().filter_map(|s| match s {
        Seer::Robot(r) => Some(r),
        _ => None,
    });
    for end in ends {
        let mut path = vec![end];
        let mut at = end;
        while let Some(p) = parent[at] {
            path.push(p);
            at = p;
        }
        for r in path.into_iter().rev() {
            if !robots.contains(&r) {
                robots.push(r);
            }
        }
    }
    Some(robots)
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
        assert_eq!(chain(&map, start, &[goal], &[], 20.0), None);
        let robots = [
            Point::new(5.0, 2.0),
            Point::new(1.5, 1.5),
            Point::new(2.0, 1.0),
        ];
        assert_eq!(chain(&map, start, &[goal], &robots, 20.0), Some(vec![1]));
        // Robot 2 also sees both ends, so neither corner robot alone is a cut vertex.
        assert_eq!(
            cut_vertices(&map, start, &[goal], &robots, 20.0),
            Vec::<usize>::new()
        );
        assert_eq!(
            cut_vertices(&map, start, &[goal], &robots[..2], 20.0),
            vec![1]
        );
        // With a short sight range the chain needs relays.
        let relay = [
            Point::new(1.5, 1.5),
            Point::new(5.0, 1.5),
            Point::new(1.5, 5.0),
        ];
        assert_eq!(
            chain(&map, start, &[goal], &relay, 4.5),
            Some(vec![1, 0, 2])
        );
    }

    #[test]
    fn two_goals_are_linked_by_a_tree_whose_shared_robot_is_a_cut_vertex() {
        let map = l_map();
        let start = Point::new(9.0, 1.5);
        let (far, corner) = (Point::new(1.5, 9.5), Point::new(1.0, 1.0));
        // Robot 0, in the corner, sees the start and the corner goal; robot 1 is a relay up the
        // west leg toward the far goal.
        let robots = [Point::new(1.5, 1.5), Point::new(1.5, 5.0)];
        assert_eq!(chain(&map, start, &[corner], &robots, 20.0), Some(vec![]));
        assert_eq!(chain(&map, start, &[far], &robots, 4.5), None);
        assert_eq!(
            chain(&map, start, &[far, corner], &robots, 8.2),
            Some(vec![0])
        );
        // With a shorter range the far goal needs the relay.
        assert_eq!(
            chain(&map, start, &[corner, far], &robots, 7.6),
            Some(vec![0, 1])
        );
        assert_eq!(
            cut_vertices(&map, start, &[corner, far], &robots, 7.6),
            vec![0, 1]
        );
        assert_eq!(cut_vertices(&map, start, &[corner], &robots, 7.6), vec![0]);
        // Every goal must be linked: one unreachable goal leaves no chain.
        assert_eq!(chain(&map, start, &[corner, far], &robots[..1], 7.6), None);
    }
}
