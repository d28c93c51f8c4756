//! The laser range finder: beams cast against the map and the other robots' discs.

use super::grid_walk::ray_disc;
use super::{LaserConfig, Pose, RayCaster};
use mrbp_cos::Point;

/// One sweep of the laser, in the robot's frame (angles relative to its heading, counter-
/// clockwise positive), as a ROS `LaserScan` lays it out.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserScan {
    /// Angle of the first beam, radians relative to the heading.
    pub angle_min: f64,
    /// Angle between consecutive beams, radians.
    pub angle_increment: f64,
    /// Maximum range, metres; a beam that hits nothing reads exactly this.
    pub range_max: f64,
    /// Measured range of every beam, metres, from `angle_min` counter-clockwise.
    pub ranges: Vec<f32>,
}

impl LaserScan {
    /// Angle of beam `k` relative to the heading.
    pub fn angle(&self, k: usize) -> f64 {
        self.angle_min + k as f64 * self.angle_increment
    }

    /// Where the beams of a scan taken at `pose` hit something, in the map frame, each with
    /// its range and the unit direction of its beam: beams that hit nothing (at the maximum
    /// range) and beams with a non-finite range (a scan from a broken sender) are left out.
    pub fn hits(&self, pose: Pose) -> impl Iterator<Item = (Point, f64, (f64, f64))> + '_ {
        self.ranges
            .iter()
            .enumerate()
            .filter_map(move |(k, &range)| {
                let range = f64::from(range);
                if !range.is_finite() || range >= self.range_max {
                    return None;
                }
                let (s, c) = (pose.theta + self.angle(k)).sin_cos();
                Some((
                    Point::new(pose.x + range * c, pose.y + range * s),
                    range,
                    (c, s),
                ))
            })
    }
}

/// What one robot's last sweep read of the map alone: a pure function of its pose (the map
/// does not move), so a robot that stands still casts no ray again however the other robots
/// move; only their discs are intersected afresh. One per robot, kept by whoever scans.
#[derive(Debug, Clone, Default)]
pub struct SweepCache {
    /// The pose the ranges were cast from, as bits.
    from: Option<[u64; 3]>,
    /// Each beam's range against the map.
    map_ranges: Vec<f64>,
}

/// Sweep the laser of a robot at `pose` against the caster's map and the discs of `radius`
/// centred at `discs` (the other robots; a disc containing the laser is ignored), casting the
/// map's rays only when `pose` is not the pose `cache` was cast from (then it keeps them for
/// the next sweep). A fresh cache gives the same scan, bit for bit, as a kept one.
pub fn sweep_reusing(
    caster: &RayCaster,
    cfg: &LaserConfig,
    pose: Pose,
    discs: &[Point],
    radius: f64,
    cache: &mut SweepCache,
) -> LaserScan {
    let beams = cfg.beams.max(1);
    let increment = if beams > 1 {
        cfg.fov_rad / (beams - 1) as f64
    } else {
        0.0
    };
    let angle_min = if beams > 1 { -cfg.fov_rad / 2.0 } else { 0.0 };
    let from = pose.position();
    let reach = cfg.range_m + radius;
    let near: Vec<Point> = discs
        .iter()
        .copied()
        // Squared: a disc beyond `reach` could not shorten a beam anyway.
        .filter(|d| (d.x - from.x).powi(2) + (d.y - from.y).powi(2) <= reach * reach)
        .collect();
    // Beam directions by rotating the first one: two trigonometric calls per sweep, not two
    // per beam. Both passes rotate alike, so each beam has the same direction in both.
    let (s0, c0) = (pose.theta + angle_min).sin_cos();
    let (si, ci) = increment.sin_cos();
    let directions = || {
        std::iter::successors(Some((c0, s0)), move |&(c, s)| {
            Some((c * ci - s * si, c * si + s * ci))
        })
        .take(beams)
    };
    let bits = pose.bits();
    if cache.from != Some(bits) || cache.map_ranges.len() != beams {
        cache.map_ranges.clear();
        cache.map_ranges.extend(directions().map(|dir| {
            caster
                .first_occupied(from, dir, cfg.range_m)
                .unwrap_or(cfg.range_m)
        }));
        cache.from = Some(bits);
    }
    // Each disc is tried only against the beams that can reach it (the nearest of them is
    // the same as over every beam: a minimum does not depend on the order taken).
    let dirs: Vec<(f64, f64)> = directions().collect();
    let mut ranges = cache.map_ranges.clone();
    let first = pose.theta + angle_min;
    for &d in &near {
        for k in beams_toward(d, from, radius, first, increment, beams) {
            if let Some(t) = ray_disc(from, dirs[k], d, radius) {
                ranges[k] = ranges[k].min(t);
            }
        }
    }
    let ranges = ranges.into_iter().map(|r| r as f32).collect();
    LaserScan {
        angle_min,
        angle_increment: increment,
        range_max: cfg.range_m,
        ranges,
    }
}

/// The beams (of `beams`, the first at angle `first`, `increment` apart) that may hit the disc
/// of `radius` at `centre` seen from `from`: those within the disc's angular half-width of its
/// direction, and a beam more on each side (beam directions come by rotation, a hair off
/// their exact angles). Every beam when the beams do not spread, or when `from` is inside the
/// disc (whose beams then miss it).
fn beams_toward(
    centre: Point,
    from: Point,
    radius: f64,
    first: f64,
    increment: f64,
    beams: usize,
) -> impl Iterator<Item = usize> {
    use std::f64::consts::TAU;
    let (dx, dy) = (centre.x - from.x, centre.y - from.y);
    let dist = dx.hypot(dy);
    let spread = increment > 0.0 && dist > radius;
    // Every beam once, or up to three windows in ascending order (the direction a turn back,
    // the direction, and a turn on: a sweep that wraps round sees the disc at either end).
    let windows: [Option<(usize, usize)>; 3] = if spread {
        let half = (radius / dist).asin();
        let towards = (dy.atan2(dx) - first).rem_euclid(TAU);
        let last = (beams - 1) as f64;
        [towards - TAU, towards, towards + TAU].map(|a| {
            let lo = ((a - half) / increment).floor() - 1.0;
            let hi = ((a + half) / increment).ceil() + 1.0;
            (hi >= 0.0 && lo <= last).then(|| (lo.max(0.0) as usize, hi.min(last) as usize))
        })
    } else {
        [Some((0, beams - 1)), None, None]
    };
    let mut seen = 0usize;
    windows.into_iter().flatten().flat_map(move |(lo, hi)| {
        // Windows a full turn apart cannot overlap unless the sweep is over a turn wide;
        // beams already tried are skipped all the same.
        let start = lo.max(seen);
        seen = seen.max(hi + 1);
        start..hi + 1
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrbp_cos::GridMap;
    use std::f64::consts::PI;
    use std::sync::Arc;

    /// Every beam that hits a disc is among those tried against it, for sweeps of half a
    /// turn, a whole turn and a single beam, from random poses at random discs.
    #[test]
    fn the_beams_tried_against_a_disc_include_every_beam_that_hits_it() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (beams, fov) in [(181, PI), (360, 2.0 * PI), (91, 1.5 * PI), (1, 0.0)] {
            let increment = if beams > 1 {
                fov / (beams - 1) as f64
            } else {
                0.0
            };
            let angle_min = if beams > 1 { -fov / 2.0 } else { 0.0 };
            let mut hits = 0;
            for _ in 0..300 {
                let from = Point::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
                let theta: f64 = rng.random_range(-10.0..10.0);
                let centre = Point::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0));
                let radius = rng.random_range(0.05..1.0);
                let first = theta + angle_min;
                let (s0, c0) = first.sin_cos();
                let (si, ci) = increment.sin_cos();
                let dirs: Vec<(f64, f64)> = std::iter::successors(Some((c0, s0)), |&(c, s)| {
                    Some((c * ci - s * si, c * si + s * ci))
                })
                .take(beams)
                .collect();
                let tried: Vec<usize> =
                    beams_toward(centre, from, radius, first, increment, beams).collect();
                assert!(tried.windows(2).all(|w| w[0] < w[1]), "each beam once");
                for (k, &dir) in dirs.iter().enumerate() {
                    if ray_disc(from, dir, centre, radius).is_some() {
                        hits += 1;
                        assert!(
                            tried.contains(&k),
                            "beam {k} of {beams} hits but is not tried"
                        );
                    }
                }
            }
            assert!(hits > beams.min(50) / 10, "{beams} beams: {hits} hits");
        }
    }

    #[test]
    fn beams_see_the_wall_ahead_a_robot_to_the_left_and_nothing_behind() {
        // 20 m x 4 m corridor, 0.1 m cells, wall column at x = 5 m.
        let (w, h) = (200, 40);
        let cells = (0..w * h).map(|i| i % w == 50).collect();
        let map = GridMap::new(w, h, 0.1, Point::new(0.0, 0.0), cells).unwrap();
        let cfg = LaserConfig::default();
        let pose = Pose::new(2.0, 2.0, 0.0);
        let caster = RayCaster::new(Arc::new(map));
        let mut cache = SweepCache::default();
        let disc = [Point::new(2.0, 3.0)];
        let scan = sweep_reusing(&caster, &cfg, pose, &disc, 0.2, &mut cache);
        assert_eq!(scan.ranges.len(), 181);
        assert!((scan.angle(90)).abs() < 1e-12);
        assert!((scan.ranges[90] - 3.0).abs() < 1e-5, "{}", scan.ranges[90]);
        assert!((scan.angle(180) - PI / 2.0).abs() < 1e-12);
        assert!(
            (scan.ranges[180] - 0.8).abs() < 1e-5,
            "{}",
            scan.ranges[180]
        );
        assert!(
            (scan.ranges[0] - 2.0).abs() < 1e-5,
            "floor edge: {}",
            scan.ranges[0]
        );
        // The robot to the left walks away: the kept map ranges and a fresh sweep agree.
        let moved = [Point::new(2.5, 3.5)];
        let kept = sweep_reusing(&caster, &cfg, pose, &moved, 0.2, &mut cache);
        let fresh = sweep_reusing(&caster, &cfg, pose, &moved, 0.2, &mut SweepCache::default());
        assert_eq!(kept, fresh);
        assert_ne!(kept, scan, "the disc moved");
        // And the robot itself turns: the cache is cast again.
        let turned = Pose::new(2.0, 2.0, 0.1);
        let kept = sweep_reusing(&caster, &cfg, turned, &moved, 0.2, &mut cache);
        let fresh = sweep_reusing(
            &caster,
            &cfg,
            turned,
            &moved,
            0.2,
            &mut SweepCache::default(),
        );
        assert_eq!(kept, fresh);
    }
}
