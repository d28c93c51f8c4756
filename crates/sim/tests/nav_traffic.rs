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

/// Two 4 m x 4 m rooms side by side, 5 cm cells, walled all round, joined by a door
/// `door_m` wide in the middle of the wall between them (at x = 4 m).
fn two_rooms(door_m: f64) -> GridMap {
    let (w, h) = (160usize, 80usize);
    let half_door = door_m / 2.0 / 0.05;
    let cells = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let in_door = (y as f64 + 0.5 - h as f64 / 2.0).abs() < half_door;
            x == 0 || y == 0 || x == w - 1 || y == h - 1 || (x == w / 2 && !in_door)
        })
        .collect();
    GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).expect("valid map")
}

/// A robot parked in a 1 m door (no room beside it) and one that must go through: the one
/// behind gets stuck, the parked one gives way, and both end at their targets.
#[test]
fn a_robot_parked_in_a_doorway_gives_way_and_both_arrive() {
    let map = two_rooms(1.0);
    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let (parked, through) = (Point::new(4.2, 2.0), Point::new(7.0, 2.0));
    let starts = [Pose::new(3.6, 2.0, 0.0), Pose::new(1.0, 2.0, 0.0)];
    let mut world = World::new(map, cfg.clone(), &starts).expect("valid poses");
    let mut fleet = Fleet::new(&world, free, NavConfig::default());
    fleet.set_target(0, Some(parked), 0.0);
    fleet.set_target(1, Some(through), 0.0);
    let mut gave_way = 0;
    let mut passed = false;
    for _ in 0..4_000 {
        for (i, e) in fleet.step(&mut world).events {
            gave_way += usize::from(i == 0 && e == NavEvent::GaveWay);
        }
        passed |= world.pose(1).position().distance(through) < 0.15;
    }
    assert!(gave_way >= 1, "the parked robot never gave way");
    assert!(
        passed,
        "robot 1 never got through: {:?}",
        world.pose(1).position()
    );
    assert!(
        world.pose(0).position().distance(parked) < 0.2,
        "robot 0 did not return"
    );
    assert!(!fleet.navigator(0).is_giving_way());
}

/// Without giving way (the paper's navigation) the same door stays shut: the test above
/// measures the rule, not the map.
#[test]
fn without_giving_way_the_robot_behind_the_doorway_never_arrives() {
    let map = two_rooms(1.0);
    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let starts = [Pose::new(3.6, 2.0, 0.0), Pose::new(1.0, 2.0, 0.0)];
    let mut world = World::new(map, cfg.clone(), &starts).expect("valid poses");
    let nav = NavConfig {
        give_way_s: 0.0,
        ..NavConfig::default()
    };
    let mut fleet = Fleet::new(&world, free, nav);
    fleet.set_target(0, Some(Point::new(4.2, 2.0)), 0.0);
    fleet.set_target(1, Some(Point::new(7.0, 2.0)), 0.0);
    for _ in 0..4_000 {
        fleet.step(&mut world);
    }
    assert!(world.pose(1).position().distance(Point::new(7.0, 2.0)) > 1.0);
}
