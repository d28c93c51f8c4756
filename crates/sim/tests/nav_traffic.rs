//! Traffic in a corridor: robots meeting off-centre, and a robot passing one parked in its
//! way, all arrive without ever overlapping (the rule of the road in `nav`).

use mrbp_cos::{FreeSpace, GridMap, Point};
use mrbp_sim::nav::{Fleet, NavConfig, NavEvent};
use mrbp_sim::world::{Pose, World, WorldConfig};
use std::sync::Arc;

/// A 10 m corridor of 5 cm cells, `width_m` wide, walled all round.
fn corridor(width_m: f64) -> GridMap {
    let (w, h) = (200usize, (width_m / 0.05).round() as usize);
    let cells = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            x == 0 || y == 0 || x == w - 1 || y == h - 1
        })
        .collect();
    GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).expect("valid map")
}

/// Steps until every robot with a target has arrived, or `None` after `max_steps`; checks
/// that no two robots overlap on the way.
fn steps_to_arrive(map: GridMap, starts: &[Pose], targets: &[Option<Point>]) -> Option<usize> {
    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let mut world = World::new(map, cfg.clone(), starts).expect("valid poses");
    let mut fleet = Fleet::new(&world, free, NavConfig::default());
    for (i, t) in targets.iter().enumerate() {
        fleet.set_target(i, *t, 0.0);
    }
    let mut arrived: Vec<bool> = targets.iter().map(Option::is_none).collect();
    for step in 0..3_000 {
        for (i, e) in fleet.step(&mut world).events {
            arrived[i] |= e == NavEvent::Arrived;
        }
        let at = world.positions();
        for i in 0..at.len() {
            for j in 0..i {
                assert!(at[i].distance(at[j]) >= 2.0 * cfg.radius_m - 1e-9);
            }
        }
        if arrived.iter().all(|&a| a) {
            return Some(step + 1);
        }
    }
    None
}

#[test]
fn robots_meeting_off_centre_both_arrive() {
    // Robot 1 starts 15 cm left of robot 0's line (as robot 0 sees it): the side robot 0
    // would naturally dodge to without the rule.
    let steps = steps_to_arrive(
        corridor(1.6),
        &[
            Pose::new(1.0, 0.8, 0.0),
            Pose::new(9.0, 0.95, std::f64::consts::PI),
        ],
        &[Some(Point::new(9.0, 0.8)), Some(Point::new(1.0, 0.95))],
    );
    assert!(steps.is_some_and(|s| s < 1_500), "{steps:?}");
}

#[test]
fn a_robot_passes_one_parked_in_the_middle_of_the_corridor() {
    // 2 m wide: beside the parked disc, room for a disc and its safety margins.
    let steps = steps_to_arrive(
        corridor(2.0),
        &[Pose::new(1.0, 1.0, 0.0), Pose::new(5.0, 1.0, 0.0)],
        &[Some(Point::new(9.0, 1.0)), None],
    );
    assert!(steps.is_some_and(|s| s < 1_500), "{steps:?}");
}
