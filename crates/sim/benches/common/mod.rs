//! What the simulator benches share: a large generated map, and a team placed and sent off
//! on it.

// Each bench binary compiles this module and uses only part of it.
#![allow(dead_code)]

use mrbp_cos::{FreeSpace, GridMap, Point};
use mrbp_sim::nav::{Fleet, NavConfig};
use mrbp_sim::world::{clearance, Pose, World, WorldConfig};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// A square of `rooms x rooms` rooms of `room_m` metres on 5 cm cells: walls 20 cm thick round
/// each room, a 1.2 m door in the middle of every inner wall. Twenty rooms of 5 m make the
/// 2000 x 2000 map.
pub fn rooms(rooms: usize, room_m: f64) -> GridMap {
    let res = 0.05;
    let room = (room_m / res).round() as usize;
    let side = rooms * room;
    let (wall, door) = (4, 24);
    let mut cells = vec![false; side * side];
    for y in 0..side {
        for x in 0..side {
            let (rx, ry) = (x % room, y % room);
            let in_door = |r: usize| r.abs_diff(room / 2) < door / 2;
            let on_vertical = rx < wall / 2 || rx >= room - wall / 2;
            let on_horizontal = ry < wall / 2 || ry >= room - wall / 2;
            let edge = x < wall || y < wall || x >= side - wall || y >= side - wall;
            let blocked = edge
                || (on_vertical && !in_door(ry))
                || (on_horizontal && !in_door(rx))
                || (on_vertical && on_horizontal);
            cells[y * side + x] = blocked;
        }
    }
    GridMap::new(side, side, res, Point::new(0.0, 0.0), cells).expect("a valid size")
}

/// `n` robots at seeded random free poses of `map` and a fleet sending robot `i` to the
/// `i % targets.len()`-th target: the world, the fleet, and how many routes were planned.
pub fn team(map: GridMap, n: usize, targets: &[Point], seed: u64) -> (World, Fleet) {
    team_with(map, n, targets, seed, NavConfig::default())
}

/// [`team`] with navigation parameters of its own.
pub fn team_with(
    map: GridMap,
    n: usize,
    targets: &[Point],
    seed: u64,
    nav: NavConfig,
) -> (World, Fleet) {
    let cfg = WorldConfig::default();
    let poses = free_poses(&map, n, seed);
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let mut world = World::new(map, cfg, &poses).expect("free, apart poses");
    let mut fleet = Fleet::new(&world, free, nav);
    for i in 0..n {
        fleet.set_target(i, Some(targets[i % targets.len()]), 0.0);
    }
    // One step so that every robot has its first scan.
    fleet.step(&mut world);
    (world, fleet)
}

/// `n` seeded random poses of `map`, 10 cm clear of walls and 20 cm clear of each other.
pub fn free_poses(map: &GridMap, n: usize, seed: u64) -> Vec<Pose> {
    let radius = WorldConfig::default().radius_m;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h) = (
        map.width() as f64 * map.resolution(),
        map.height() as f64 * map.resolution(),
    );
    let mut poses: Vec<Pose> = Vec::with_capacity(n);
    while poses.len() < n {
        let p = Point::new(rng.random_range(0.0..w), rng.random_range(0.0..h));
        let clear = clearance(map, p, 1.0) >= radius + 0.1;
        let apart = poses
            .iter()
            .all(|q| q.position().distance(p) >= 2.0 * radius + 0.2);
        if clear && apart {
            poses.push(Pose::new(p.x, p.y, rng.random_range(-3.0..3.0)));
        }
    }
    poses
}

/// Room centres of the `rooms` map, every `every`-th room along each axis.
pub fn room_centres(rooms: usize, room_m: f64, every: usize) -> Vec<Point> {
    let mut out = Vec::new();
    for ry in (0..rooms).step_by(every) {
        for rx in (0..rooms).step_by(every) {
            out.push(Point::new(
                (rx as f64 + 0.5) * room_m,
                (ry as f64 + 0.5) * room_m,
            ));
        }
    }
    out
}
