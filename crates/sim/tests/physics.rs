//! Physical honesty of the world: seeded random drives never put a disc into a wall or into
//! another disc, never move faster than the top speed, and reproduce bit for bit.

use mrbp_cos::{GridMap, Point};
use mrbp_sim::world::{Pose, VelocityCommand, World, WorldConfig};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A 6 m x 4 m room of 0.05 m cells: outer walls, an inner wall with a 0.8 m doorway, and a
/// pillar.
fn walled_room() -> GridMap {
    let (w, h) = (120usize, 80usize);
    let mut cells = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            let border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
            let inner = x == 60 && !(32..48).contains(&y);
            let pillar = (25..30).contains(&x) && (50..55).contains(&y);
            cells[y * w + x] = border || inner || pillar;
        }
    }
    GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).expect("valid map")
}

/// Distance from `p` to the nearest occupied cell's square, by brute force over every cell
/// within one metre (written independently of the world's own clearance query).
fn brute_clearance(map: &GridMap, p: Point) -> f64 {
    let mut best = f64::INFINITY;
    let h = map.resolution();
    let (cx, cy) = ((p.x / h) as i64, (p.y / h) as i64);
    for y in cy - 20..=cy + 20 {
        for x in cx - 20..=cx + 20 {
            if map.is_occupied_xy(x, y) {
                let nx = p.x.clamp(x as f64 * h, (x + 1) as f64 * h);
                let ny = p.y.clamp(y as f64 * h, (y + 1) as f64 * h);
                best = best.min((p.x - nx).hypot(p.y - ny));
            }
        }
    }
    best
}

fn start_poses() -> Vec<Pose> {
    vec![
        Pose::new(0.6, 0.6, 0.0),
        Pose::new(1.5, 1.0, 1.0),
        Pose::new(2.5, 3.0, -2.0),
        Pose::new(4.0, 1.0, 3.0),
        Pose::new(5.0, 3.0, 0.5),
        Pose::new(3.5, 2.0, -1.0),
    ]
}

/// Drive every robot with random commands (new ones every half second) for `steps` steps,
/// checking the invariants after every step; returns the final poses.
fn random_drive(seed: u64, steps: usize) -> Vec<Pose> {
    let map = walled_room();
    let cfg = WorldConfig::default();
    let r = cfg.radius_m;
    let mut world = World::new(map.clone(), cfg.clone(), &start_poses()).expect("valid poses");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut commands = vec![VelocityCommand::STOP; world.len()];
    let mut contacts = 0;
    for step in 0..steps {
        if step % 10 == 0 {
            for c in commands.iter_mut() {
                *c = VelocityCommand::new(rng.random_range(-0.6..0.8), rng.random_range(-2.0..2.0));
            }
        }
        if step == steps / 2 {
            world.kill(3);
        }
        let before = world.positions();
        contacts += world.step(&commands).collisions.len();
        let after = world.positions();
        for i in 0..world.len() {
            let moved = before[i].distance(after[i]);
            assert!(
                moved <= cfg.max_speed * cfg.dt_s + 1e-12,
                "robot {i} jumped {moved}"
            );
            let c = brute_clearance(&map, after[i]);
            assert!(
                c >= r - 1e-9,
                "robot {i} at {:?} is {c} m from a wall",
                after[i]
            );
            for j in 0..i {
                let d = after[i].distance(after[j]);
                assert!(d >= 2.0 * r - 1e-9, "robots {j} and {i} overlap: {d}");
            }
        }
        if step > steps / 2 {
            assert_eq!(before[3], after[3], "a dead robot moved");
        }
    }
    assert!(
        contacts > 0,
        "the drive never touched anything: the test proves nothing"
    );
    (0..world.len()).map(|i| world.pose(i)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn random_drives_never_enter_walls_or_each_other(seed in any::<u64>()) {
        random_drive(seed, 600);
    }
}

#[test]
fn a_seed_reproduces_a_drive_bit_for_bit() {
    let a = random_drive(11, 300);
    let b = random_drive(11, 300);
    let bits = |v: &[Pose]| -> Vec<[u64; 3]> {
        v.iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.theta.to_bits()])
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&random_drive(12, 300)));
}

/// Drive a fleet until every robot has arrived (or `max_steps` pass), checking that no two
/// robots ever overlap; returns the steps taken and whether all arrived.
fn navigate(map: GridMap, starts: &[Pose], targets: &[Point], max_steps: usize) -> (usize, bool) {
    use mrbp_cos::FreeSpace;
    use mrbp_sim::nav::{Fleet, NavConfig, NavEvent};
    use std::sync::Arc;

    let cfg = WorldConfig::default();
    let free = Arc::new(FreeSpace::inflate(&map, cfg.radius_m + 0.05));
    let mut world = World::new(map, cfg.clone(), starts).expect("valid poses");
    let mut fleet = Fleet::new(&world, free, NavConfig::default());
    for (i, &t) in targets.iter().enumerate() {
        fleet.set_target(i, Some(t), 0.0);
    }
    let mut arrived = vec![false; starts.len()];
    for step in 0..max_steps {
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
            for (i, &t) in targets.iter().enumerate() {
                assert!(world.pose(i).position().distance(t) <= 0.16, "robot {i}");
            }
            return (step + 1, true);
        }
    }
    (max_steps, false)
}

#[test]
fn a_robot_reaches_a_target_through_a_doorway() {
    // From the left half of the room, through the doorway, to the right half.
    let (steps, ok) = navigate(
        walled_room(),
        &[Pose::new(1.0, 1.0, 0.0)],
        &[Point::new(5.0, 1.0)],
        2_400,
    );
    assert!(ok, "did not arrive in {steps} steps");
}

/// Regression: two robots meeting head-on in a corridor both dodged toward the same wall and
/// deadlocked (stuck, back off, meet again) until the time ran out. With the rule of the road
/// (aim to pass a robot ahead on the right, prefer right-hand valleys, slow down near it)
/// they pass each other and both arrive.
#[test]
fn head_on_robots_in_a_corridor_pass_on_the_right_instead_of_deadlocking() {
    // A 10 m x 1.6 m corridor: room for two discs and their safety margins side by side.
    let (w, h) = (200usize, 32usize);
    let cells = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            x == 0 || y == 0 || x == w - 1 || y == h - 1
        })
        .collect();
    let map = GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).expect("valid map");
    let (steps, ok) = navigate(
        map,
        &[
            Pose::new(1.0, 0.8, 0.0),
            Pose::new(9.0, 0.8, std::f64::consts::PI),
        ],
        &[Point::new(9.0, 0.8), Point::new(1.0, 0.8)],
        3_000,
    );
    assert!(ok, "did not both arrive in {steps} steps");
}
