//! Conservative advancement: drive a disc along its arc as far as it can go without coming
//! closer than its radius to an occupied cell or closer than two radii to another disc.
//!
//! From a point whose clearance exceeds the radius by `free`, the disc can move any path of
//! length `free` without touching anything. The motion is advanced by (almost) that much, the
//! clearance is measured again, and so on, until the step is done or the free distance
//! vanishes without growing (contact). A body moving away from a contact regains room
//! geometrically, so it is never glued to a wall; a body pressing on (or sliding tangentially
//! along) one stops.

use super::body::drive;
use super::clearance::clearance;
use super::Pose;
use mrbp_cos::{GridMap, Point};

/// Iterations before a motion that is still not done counts as blocked.
const MAX_ITERATIONS: usize = 64;
/// Fraction of the free distance taken per iteration (below one, so no float rounding ever
/// lands a disc exactly on, or past, its contact distance).
const SAFETY: f64 = 0.99;
/// Free distance below which a disc that is not gaining room is in contact, in metres; also
/// the probing move with which a disc at contact tries to back away.
const CONTACT_M: f64 = 1e-9;
/// An arc shorter than this, metres, is a turn on the spot.
const MIN_ARC_M: f64 = 1e-12;

/// What cut a motion short.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blocker {
    /// An occupied cell (or the map's edge).
    Wall,
    /// Another robot, by index.
    Robot(usize),
}

/// The outcome of advancing one body through one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advance {
    /// Where the body ends.
    pub pose: Pose,
    /// Metres of arc it actually drove.
    pub driven_m: f64,
    /// What stopped it early, if anything.
    pub blocked: Option<Blocker>,
}

/// Advance a disc of `radius` from `start` at constant `(v, w)` for `dt` seconds, stopping at
/// contact with the map or any disc in `others` (index, centre; same radius).
pub fn advance(
    map: &GridMap,
    radius: f64,
    start: Pose,
    (v, w): (f64, f64),
    dt: f64,
    others: &[(usize, Point)],
) -> Advance {
    let speed = v.abs();
    let length = speed * dt;
    if length <= MIN_ARC_M {
        // Turning on the spot never changes what a disc covers. (An arc shorter than this is
        // below the precision of the clearance test: `radius + length` rounds to `radius`,
        // and the disc would be stopped from turning as well.)
        return Advance {
            pose: drive(start, 0.0, w, dt),
            driven_m: 0.0,
            blocked: None,
        };
    }
    let mut done = 0.0;
    let mut blocked = None;
    // The last committed point that was not yet in contact: (free distance there, arc done).
    let mut previous: Option<(f64, f64)> = None;
    for _ in 0..MAX_ITERATIONS {
        let p = drive(start, v, w, done / speed).position();
        let remaining = length - done;
        let (free, by) = free_distance(map, radius, p, remaining, others);
        if free >= remaining {
            done = length;
            blocked = None;
            break;
        }
        blocked = Some(by);
        if free <= CONTACT_M {
            // Near contact: go on only if the last move gained room (backing away);
            // otherwise return to the last point that had room, and stop there.
            match previous {
                Some((f, d)) if free <= f || free <= 0.0 => {
                    done = d;
                    break;
                }
                None if free <= 0.0 => break,
                _ => {}
            }
            previous = Some((free, done));
            done += CONTACT_M;
            continue;
        }
        previous = Some((free, done));
        done += free * SAFETY;
    }
    let tau = if blocked.is_some() { done / speed } else { dt };
    Advance {
        pose: drive(start, v, w, tau),
        driven_m: done,
        blocked,
    }
}

/// How far a disc at `p` can move without contact (capped at `want`), and what is closest.
fn free_distance(
    map: &GridMap,
    radius: f64,
    p: Point,
    want: f64,
    others: &[(usize, Point)],
) -> (f64, Blocker) {
    let reach = radius + want;
    let c = clearance(map, p, reach);
    // Nothing within reach is room for the whole move: `reach - radius` can round below
    // `want`, and a disc in open space would count as blocked by a wall.
    let mut free = if c >= reach { want } else { c - radius };
    let mut by = Blocker::Wall;
    for &(j, q) in others {
        let f = p.distance(q) - 2.0 * radius;
        if f < free {
            free = f;
            by = Blocker::Robot(j);
        }
    }
    (free, by)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_map() -> GridMap {
        GridMap::new(100, 100, 0.05, Point::new(0.0, 0.0), vec![false; 10_000]).unwrap()
    }

    #[test]
    fn a_disc_driving_at_another_stops_at_contact_and_can_back_away() {
        let map = open_map();
        let other = [(1, Point::new(2.0, 2.5))];
        let mut pose = Pose::new(1.5, 2.5, 0.0);
        let mut stopped = false;
        for _ in 0..100 {
            let a = advance(&map, 0.2, pose, (0.5, 0.0), 0.05, &other);
            pose = a.pose;
            assert!(pose.position().distance(other[0].1) >= 0.4);
            stopped |= a.blocked == Some(Blocker::Robot(1));
        }
        assert!(stopped);
        assert!(pose.x > 1.5999, "{pose:?}");
        let back = advance(&map, 0.2, pose, (-0.5, 0.0), 0.05, &other);
        assert_eq!(back.blocked, None);
        assert!((back.driven_m - 0.025).abs() < 1e-12);
    }

    /// Open space is never a contact. `radius + want - radius` rounds below `want` for many
    /// radii and steps, and every such step once counted as a wall contact: all 40 contacts
    /// of one paper-5 trial were in the open.
    #[test]
    fn a_disc_in_open_space_is_never_blocked() {
        let map = open_map();
        for radius in [0.15, 0.2, 0.25] {
            for k in 0..200 {
                let v = 0.01 + 0.003_71 * k as f64;
                for w in [0.0, 0.4, -1.1] {
                    let start = Pose::new(2.5, 2.5, 0.7);
                    let a = advance(&map, radius, start, (v, w), 0.1, &[]);
                    assert_eq!(a.blocked, None, "radius {radius}, v {v}, w {w}");
                    assert!((a.driven_m - v * 0.1).abs() < 1e-12);
                }
            }
        }
    }

    /// A command with a vanishing forward speed still turns the robot: it once froze a robot
    /// in place, turning neither way, because its arc was shorter than the clearance test
    /// can resolve.
    #[test]
    fn a_vanishing_forward_speed_still_turns_the_disc() {
        let map = open_map();
        let start = Pose::new(2.5, 2.5, 0.3);
        let a = advance(&map, 0.2, start, (5.6e-34, 1.5), 0.05, &[]);
        assert_eq!(a.blocked, None);
        assert!(
            (a.pose.theta - (0.3 + 1.5 * 0.05)).abs() < 1e-12,
            "{:?}",
            a.pose
        );
    }

    #[test]
    fn the_map_edge_stops_a_disc() {
        let map = open_map();
        let mut pose = Pose::new(0.5, 2.5, std::f64::consts::PI);
        for _ in 0..100 {
            pose = advance(&map, 0.2, pose, (0.5, 0.0), 0.05, &[]).pose;
        }
        assert!(pose.x >= 0.2 && pose.x < 0.2001, "{pose:?}");
    }
}
