//! Where the other robots are, as a robot's own laser shows them: the navigator's only source
//! for them, in the simulator as in a robot process, so both drive on the same inputs.
//!
//! A hit is a wall when the beam, continued half a cell, enters an occupied cell of the map;
//! the other hits are bodies the map does not have (robots, mostly). Consecutive such beams
//! whose hits lie within a body's diameter of the group's first hit are one body, whose centre
//! is taken one radius behind the middle of its hits, along the beam.
//!
//! ```
//! use mrbp_cos::{GridMap, Point};
//! use mrbp_sim::nav::robots_seen;
//! use mrbp_sim::world::{LaserScan, Pose};
//!
//! // An empty 10 x 10 m room; three beams hit a body 2 m ahead.
//! let map = GridMap::new(100, 100, 0.1, Point::default(), vec![false; 10_000]).unwrap();
//! let scan = LaserScan {
//!     angle_min: -0.05,
//!     angle_increment: 0.05,
//!     range_max: 8.0,
//!     ranges: vec![2.0, 1.9, 2.0],
//! };
//! let seen = robots_seen(&map, Pose::new(5.0, 5.0, 0.0), &scan, 0.2);
//! assert_eq!(seen.len(), 1);
//! // One radius behind the middle of the three hits.
//! assert!(seen[0].distance(Point::new(7.165, 5.0)) < 0.01);
//! ```

use mrbp_cos::{GridMap, Point};

use crate::world::{LaserScan, Pose};

/// What [`robots_seen_reusing`] made of each beam of a robot's last scan: where it hit and
/// whether the map is free just past the hit. A pure function of the pose, the beam's angle
/// and its range, so a robot that stands still computes it again only for the beams whose
/// range changed (those on a moving robot). One per robot, kept by whoever scans.
#[derive(Debug, Clone, Default)]
pub struct SeenCache {
    /// The pose, and the scan's first angle and increment, as bits.
    from: Option<([u64; 3], [u64; 2])>,
    /// Per beam: the range it was read with, as bits (none yet), and its hit.
    beams: Vec<(Option<u32>, Option<BeamHit>)>,
}

/// Where a beam hit, and whether the map is free just past the hit.
type BeamHit = (Point, bool);

/// The centres of the bodies the map does not have that `scan`, taken at `pose`, hits, for
/// bodies of `radius_m`; in beam order.
pub fn robots_seen(map: &GridMap, pose: Pose, scan: &LaserScan, radius_m: f64) -> Vec<Point> {
    robots_seen_reusing(map, pose, scan, radius_m, &mut SeenCache::default())
}

/// [`robots_seen`], reusing what `cache` holds of the beams that read the same range from
/// the same pose as before (then it keeps this scan's beams). The bodies are
/// [`robots_seen`]'s, bit for bit.
pub fn robots_seen_reusing(
    map: &GridMap,
    pose: Pose,
    scan: &LaserScan,
    radius_m: f64,
    cache: &mut SeenCache,
) -> Vec<Point> {
    let beyond = 0.5 * map.resolution();
    let key = (
        pose.bits(),
        [scan.angle_min.to_bits(), scan.angle_increment.to_bits()],
    );
    if cache.from != Some(key) || cache.beams.len() != scan.ranges.len() {
        cache.from = Some(key);
        cache.beams.clear();
        cache.beams.resize(scan.ranges.len(), (None, None));
    }
    let mut bodies = Vec::new();
    // The hits of the body being gathered: its first hit, the sum of its hits and their count.
    let mut group: Option<(Point, Point, usize)> = None;
    let own = pose.position();
    let close = |group: Option<(Point, Point, usize)>, bodies: &mut Vec<Point>| {
        if let Some((_, sum, n)) = group {
            let middle = Point::new(sum.x / n as f64, sum.y / n as f64);
            let d = middle.distance(own).max(1e-9);
            let (dx, dy) = ((middle.x - own.x) / d, (middle.y - own.y) / d);
            bodies.push(Point::new(
                middle.x + radius_m * dx,
                middle.y + radius_m * dy,
            ));
        }
    };
    let mut last_beam = None;
    for (k, (&reading, kept)) in scan.ranges.iter().zip(&mut cache.beams).enumerate() {
        let range = f64::from(reading);
        if kept.0 != Some(reading.to_bits()) {
            let hit = (range.is_finite() && range < scan.range_max).then(|| {
                let (s, c) = (pose.theta + scan.angle(k)).sin_cos();
                let hit = Point::new(own.x + range * c, own.y + range * s);
                let past = Point::new(hit.x + beyond * c, hit.y + beyond * s);
                (hit, map.is_free_point(past))
            });
            *kept = (Some(reading.to_bits()), hit);
        }
        let hit = kept.1;
        match hit {
            Some((hit, true)) => {
                let joins = last_beam == Some(k.wrapping_sub(1))
                    && group.is_some_and(|(first, _, _)| first.distance(hit) <= 2.0 * radius_m);
                if joins {
                    if let Some((_, sum, n)) = &mut group {
                        *sum = Point::new(sum.x + hit.x, sum.y + hit.y);
                        *n += 1;
                    }
                } else {
                    close(group.take(), &mut bodies);
                    group = Some((hit, hit, 1));
                }
                last_beam = Some(k);
            }
            _ => {
                close(group.take(), &mut bodies);
                last_beam = None;
            }
        }
    }
    close(group, &mut bodies);
    bodies
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 x 10 m room with a wall along x = 8 m.
    fn room() -> GridMap {
        let cells = (0..10_000).map(|i| i % 100 == 80).collect();
        GridMap::new(100, 100, 0.1, Point::default(), cells).unwrap()
    }

    fn scan(ranges: Vec<f32>, increment: f64) -> LaserScan {
        let n = ranges.len() as f64;
        LaserScan {
            angle_min: -0.5 * increment * (n - 1.0),
            angle_increment: increment,
            range_max: 8.0,
            ranges,
        }
    }

    #[test]
    fn a_wall_is_no_robot() {
        let pose = Pose::new(5.0, 5.0, 0.0);
        // Beams straight at the wall 3 m ahead.
        let seen = robots_seen(&room(), pose, &scan(vec![3.0, 3.0, 3.0], 0.01), 0.2);
        assert!(seen.is_empty(), "{seen:?}");
    }

    #[test]
    fn two_bodies_apart_are_two_robots_and_a_gap_splits_them() {
        let pose = Pose::new(2.0, 5.0, 0.0);
        // Two beams on a body 2 m ahead, a beam into the distance, two on a body 4 m ahead.
        let ranges = vec![2.0, 2.0, 8.0, 4.0, 4.0];
        let seen = robots_seen(&room(), pose, &scan(ranges, 0.02), 0.2);
        assert_eq!(seen.len(), 2, "{seen:?}");
        assert!((seen[0].distance(pose.position()) - 2.2).abs() < 0.01);
        assert!((seen[1].distance(pose.position()) - 4.2).abs() < 0.01);
    }

    #[test]
    fn a_kept_cache_sees_what_a_fresh_one_sees_as_bodies_move() {
        let pose = Pose::new(2.0, 5.0, 0.0);
        let mut cache = SeenCache::default();
        for ranges in [
            vec![2.0, 2.0, 8.0, 4.0, 4.0],
            vec![2.0, 2.1, 8.0, 8.0, 4.0],
            vec![8.0, 8.0, 8.0, 8.0, 8.0],
            vec![1.0, 1.0, 1.0, 6.0, 6.0],
        ] {
            let s = scan(ranges, 0.02);
            let kept = robots_seen_reusing(&room(), pose, &s, 0.2, &mut cache);
            assert_eq!(kept, robots_seen(&room(), pose, &s, 0.2));
        }
        // A turn invalidates every beam.
        let turned = Pose::new(2.0, 5.0, 0.3);
        let s = scan(vec![1.0, 1.0, 1.0, 6.0, 6.0], 0.02);
        let kept = robots_seen_reusing(&room(), turned, &s, 0.2, &mut cache);
        assert_eq!(kept, robots_seen(&room(), turned, &s, 0.2));
    }

    #[test]
    fn neighbouring_beams_on_bodies_at_different_depths_are_different_robots() {
        let pose = Pose::new(2.0, 5.0, 0.0);
        let seen = robots_seen(&room(), pose, &scan(vec![1.0, 3.0], 0.01), 0.2);
        assert_eq!(seen.len(), 2, "{seen:?}");
    }
}
