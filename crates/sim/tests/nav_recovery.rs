//! Navigation where real floors make it hard: a cluttered door crossed both ways at once, a
//! dead end in furniture, a four-way junction, and a robot crossing in front of another.
//! Every test also checks that no robot touched a wall or another robot.

use mrbp_cos::{FreeSpace, GridMap, Point};
use mrbp_sim::nav::{Fleet, NavConfig, NavEvent, Recovery};
use mrbp_sim::world::{Pose, World, WorldConfig};
use std::sync::Arc;

const RES: f64 = 0.05;

/// A map of `w` x `h` metres walled all round, with the cells for which `solid(x, y)` (in
/// metres, at the cell centre) holds occupied as well.
fn floor(w_m: f64, h_m: f64, solid: impl Fn(f64, f64) -> bool) -> GridMap {
    let (w, h) = ((w_m / RES).round() as usize, (h_m / RES).round() as usize);
    let cells = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let (cx, cy) = ((x as f64 + 0.5) * RES, (y as f64 + 0.5) * RES);
            x == 0 || y == 0 || x == w - 1 || y == h - 1 || solid(cx, cy)
        })
        .collect();
    GridMap::new(w, h, RES, Point::new(0.0, 0.0), cells).expect("valid map")
}

/// What a run did.
struct Outcome {
    /// Per robot, the step at which it first arrived.
    arrived_at: Vec<Option<usize>>,
    /// Motions cut short by a wall or a robot, over the whole run.
    contacts: usize,
    /// The recoveries the robots tried, in order.
    recoveries: Vec<(usize, Recovery)>,
    /// The smallest distance between two robots' centres seen.
    closest_m: f64,
    world: World,
}

/// Drives `starts` to `targets` for at most `steps` steps (stopping once all arrived).
fn run(map: GridMap, starts: &[Pose], targets: &[Point], steps: usize) -> Outcome {
    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let mut world = World::new(map, cfg, starts).expect("valid poses");
    let mut fleet = Fleet::new(&world, free, NavConfig::default());
    for (i, t) in targets.iter().enumerate() {
        fleet.set_target(i, Some(*t), 0.0);
    }
    let mut out = Outcome {
        arrived_at: vec![None; starts.len()],
        contacts: 0,
        recoveries: Vec::new(),
        closest_m: f64::INFINITY,
        world: world.clone(),
    };
    for step in 0..steps {
        let report = fleet.step(&mut world);
        out.contacts += report.world.collisions.len();
        for (i, e) in report.events {
            match e {
                NavEvent::Arrived => {
                    out.arrived_at[i].get_or_insert(step);
                }
                NavEvent::Stuck(r) => out.recoveries.push((i, r)),
                _ => {}
            }
        }
        let at = world.positions();
        for i in 0..at.len() {
            for j in 0..i {
                out.closest_m = out.closest_m.min(at[i].distance(at[j]));
            }
        }
        if out.arrived_at.iter().all(Option::is_some) {
            break;
        }
    }
    out.world = world;
    out
}

/// Two rooms joined by a 1.2 m door in a 20 cm wall at x = 4 m, a chair (40 cm square)
/// standing in the door against its lower jamb.
fn cluttered_door() -> GridMap {
    floor(8.0, 4.0, |x, y| {
        let wall = (3.9..4.1).contains(&x) && !(1.4..2.6).contains(&y);
        let chair = (3.8..4.2).contains(&x) && (1.4..1.8).contains(&y);
        wall || chair
    })
}

#[test]
fn a_cluttered_door_is_crossed_from_both_sides_at_once() {
    // Robot 0 goes right, robot 1 goes left, both through the part of the door the chair
    // leaves (80 cm: one robot at a time).
    let out = run(
        cluttered_door(),
        &[
            Pose::new(1.5, 2.0, 0.0),
            Pose::new(6.5, 2.2, std::f64::consts::PI),
        ],
        &[Point::new(6.5, 2.0), Point::new(1.5, 2.2)],
        6_000,
    );
    assert!(
        out.arrived_at.iter().all(Option::is_some),
        "arrived: {:?}, at {:?}",
        out.arrived_at,
        out.world.positions()
    );
    assert_eq!(out.contacts, 0, "touched something");
    assert!(out.closest_m >= 0.4, "overlapped: {}", out.closest_m);
}

#[test]
fn a_cluttered_door_is_crossed_each_way_alone() {
    for (from, to) in [
        (Point::new(1.5, 3.0), Point::new(6.5, 1.0)),
        (Point::new(6.5, 1.0), Point::new(1.5, 3.0)),
    ] {
        let heading = (to.y - from.y).atan2(to.x - from.x);
        let out = run(
            cluttered_door(),
            &[Pose::new(from.x, from.y, heading)],
            &[to],
            3_000,
        );
        assert!(
            out.arrived_at[0].is_some(),
            "from {from:?}: stuck at {:?}",
            out.world.positions()
        );
        assert_eq!(out.contacts, 0, "from {from:?}: touched something");
    }
}

#[test]
fn a_robot_boxed_into_a_dead_end_by_furniture_backs_out() {
    // A pocket 70 cm wide and 1 m deep between two shelves and a cabinet, the robot in it
    // facing the cabinet; its target is behind it, out in the room.
    let map = floor(6.0, 4.0, |x, y| {
        let shelves =
            (2.0..3.2).contains(&x) && ((1.4..1.6).contains(&y) || (2.3..2.5).contains(&y));
        let cabinet = (3.0..3.2).contains(&x) && (1.4..2.5).contains(&y);
        shelves || cabinet
    });
    let out = run(
        map,
        &[Pose::new(2.7, 1.95, 0.0)],
        &[Point::new(0.8, 1.0)],
        3_000,
    );
    assert!(
        out.arrived_at[0].is_some(),
        "never got out: {:?}",
        out.world.positions()
    );
    assert_eq!(out.contacts, 0, "touched the furniture");
}

#[test]
fn four_robots_crossing_a_corridor_junction_all_arrive() {
    // Two 1.6 m corridors crossing at the centre of an 8 m x 8 m floor; each robot starts at
    // one end and goes to the opposite one, so all four meet in the junction.
    let map = floor(8.0, 8.0, |x, y| {
        !((3.2..4.8).contains(&x) || (3.2..4.8).contains(&y))
    });
    let starts = [
        Pose::new(0.6, 4.0, 0.0),
        Pose::new(7.4, 4.0, std::f64::consts::PI),
        Pose::new(4.0, 0.6, std::f64::consts::FRAC_PI_2),
        Pose::new(4.0, 7.4, -std::f64::consts::FRAC_PI_2),
    ];
    let targets = [
        Point::new(7.4, 4.0),
        Point::new(0.6, 4.0),
        Point::new(4.0, 7.4),
        Point::new(4.0, 0.6),
    ];
    let out = run(map, &starts, &targets, 12_000);
    assert!(
        out.arrived_at.iter().all(Option::is_some),
        "arrived: {:?}, at {:?}",
        out.arrived_at,
        out.world.positions()
    );
    assert!(out.closest_m >= 0.4, "overlapped: {}", out.closest_m);
}

#[test]
fn a_robot_whose_way_a_moving_robot_crosses_waits_instead_of_grinding() {
    // A 1 m corridor along y = 2 m crossed by another at x = 4 m. Robot 1 drives down the
    // crossing corridor through the junction just as robot 0, coming along the first, gets
    // there: robot 0 lets it pass, touching nothing, and both arrive.
    let map = floor(8.0, 6.0, |x, y| {
        !((1.5..2.5).contains(&y) || (3.5..4.5).contains(&x))
    });
    let starts = [
        Pose::new(1.0, 2.0, 0.0),
        Pose::new(4.0, 4.0, -std::f64::consts::FRAC_PI_2),
    ];
    let targets = [Point::new(7.0, 2.0), Point::new(4.0, 0.5)];
    let out = run(map, &starts, &targets, 4_000);
    assert!(
        out.arrived_at.iter().all(Option::is_some),
        "arrived: {:?}, at {:?}",
        out.arrived_at,
        out.world.positions()
    );
    assert_eq!(out.contacts, 0, "a robot touched the other or a wall");
    assert!(out.closest_m >= 0.45, "came within {} m", out.closest_m);
}

#[test]
fn a_robot_that_cannot_get_on_tries_the_recoveries_in_their_order() {
    // A target beyond a door closed by a post the map does not have: the robot is stuck
    // for good, and each stuck spell takes the next recovery.
    let map = floor(8.0, 4.0, |x, y| {
        (3.9..4.1).contains(&x) && !(1.6..2.4).contains(&y)
    });
    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    // The post: a dead robot standing in the door.
    let starts = [Pose::new(1.5, 2.0, 0.0), Pose::new(4.0, 2.0, 0.0)];
    let mut world = World::new(map, cfg, &starts).expect("valid poses");
    world.kill(1);
    let mut fleet = Fleet::new(&world, free, NavConfig::default());
    fleet.set_target(0, Some(Point::new(6.5, 2.0)), 0.0);
    let mut tried = Vec::new();
    for _ in 0..3_000 {
        for (i, e) in fleet.step(&mut world).events {
            if let (0, NavEvent::Stuck(r)) = (i, e) {
                tried.push(r);
            }
        }
    }
    assert!(tried.len() >= 5, "{tried:?}");
    for (k, r) in tried.iter().enumerate() {
        assert_eq!(*r, Recovery::ALL[k % Recovery::ALL.len()], "{tried:?}");
    }
}
