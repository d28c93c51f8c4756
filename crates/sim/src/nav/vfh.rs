//! VFH+ (Ulrich and Borenstein, 1998): local obstacle avoidance on a laser scan.
//!
//! Per scan: a polar histogram of obstacle density in the robot frame, with every reading
//! widened by the robot radius plus a safety distance; a binary histogram with hysteresis;
//! a mask of the directions the robot's turning circles cannot reach past nearby obstacles;
//! candidate directions at the edges (and centres) of free valleys, and the one of least cost
//! toward the target, the current heading and the previous choice.
//!
//! One rule of the road on top: while the caller says another robot is ahead, directions left
//! of the target cost extra, so two robots meeting head-on both take the right-hand valley
//! instead of dodging into the same side and deadlocking.

use crate::world::LaserScan;
use std::f64::consts::PI;

/// VFH+ parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct VfhConfig {
    /// Number of sectors around the robot (72 gives 5 degrees each).
    pub sectors: usize,
    /// Readings farther than this are ignored, metres.
    pub window_m: f64,
    /// Clearance kept beyond the robot radius, metres.
    pub safety_m: f64,
    /// Density above which a sector is blocked.
    pub threshold_high: f64,
    /// Density below which a sector is free again.
    pub threshold_low: f64,
    /// Valleys wider than this many sectors offer a candidate on each side.
    pub wide_valley: usize,
    /// Weight of the angle to the target.
    pub mu_target: f64,
    /// Weight of the angle to the current heading.
    pub mu_heading: f64,
    /// Weight of the angle to the previous choice.
    pub mu_previous: f64,
    /// Extra cost per radian a candidate lies left of the target while keeping right.
    pub mu_keep_right: f64,
}

impl Default for VfhConfig {
    fn default() -> Self {
        Self {
            sectors: 72,
            window_m: 2.0,
            safety_m: 0.1,
            threshold_high: 0.6,
            threshold_low: 0.3,
            wide_valley: 12,
            mu_target: 5.0,
            mu_heading: 2.0,
            mu_previous: 2.0,
            mu_keep_right: 8.0,
        }
    }
}

/// One robot's VFH+ state: the binary histogram (for hysteresis) and the previous choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Vfh {
    cfg: VfhConfig,
    blocked: Vec<bool>,
    previous: f64,
}

impl Vfh {
    /// A fresh state.
    pub fn new(cfg: VfhConfig) -> Self {
        let n = cfg.sectors.max(4);
        Self {
            cfg: VfhConfig { sectors: n, ..cfg },
            blocked: vec![false; n],
            previous: 0.0,
        }
    }

    /// The direction to drive (radians relative to the heading), or `None` if every
    /// direction within the scan's field of view is blocked. `target` is the target's
    /// direction relative to the heading, `radius` the robot's, `turn_radius` the radius of
    /// its current turning circles (speed / top turn rate); `keep_right` penalises
    /// directions left of the target (another robot is ahead).
    pub fn steer(
        &mut self,
        scan: &LaserScan,
        target: f64,
        radius: f64,
        turn_radius: f64,
        keep_right: bool,
    ) -> Option<f64> {
        let n = self.cfg.sectors;
        let width = 2.0 * PI / n as f64;
        let density = self.polar_histogram(scan, radius, width);
        for (b, &d) in self.blocked.iter_mut().zip(&density) {
            if d > self.cfg.threshold_high {
                *b = true;
            } else if d < self.cfg.threshold_low {
                *b = false;
            }
        }
        let (left_limit, right_limit) = self.turning_limits(scan, radius, turn_radius);
        let half_fov =
            (scan.angle_increment * (scan.ranges.len().saturating_sub(1)) as f64 / 2.0).max(width);
        let usable = |k: usize| {
            let a = sector_angle(k, width);
            !self.blocked[k] && a.abs() <= half_fov && a <= left_limit && a >= right_limit
        };
        let mask: Vec<bool> = (0..n).map(usable).collect();
        let best = self
            .candidates(&mask, target, width)
            .into_iter()
            .map(|c| (self.cost(c, target, keep_right), c))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, c)| c);
        if let Some(c) = best {
            self.previous = c;
        }
        best
    }

    /// Obstacle density per sector: the largest `(1 - d / window)^2 + 0.05` of the readings
    /// whose enlargement angle `asin((radius + safety) / d)` covers the sector. (A maximum,
    /// not the paper's sum: with 181 beams a sum would block every sector near any wall.)
    fn polar_histogram(&self, scan: &LaserScan, radius: f64, width: f64) -> Vec<f64> {
        let n = self.cfg.sectors;
        let mut h = vec![0.0f64; n];
        let grow = radius + self.cfg.safety_m;
        for (k, &r) in scan.ranges.iter().enumerate() {
            let d = r as f64;
            if !d.is_finite() || d >= self.cfg.window_m || d >= scan.range_max {
                continue;
            }
            let m = (1.0 - d / self.cfg.window_m).powi(2) + 0.05;
            let beta = scan.angle(k);
            let gamma = if d <= grow {
                PI / 2.0
            } else {
                (grow / d).asin()
            };
            let lo = ((beta - gamma) / width).floor() as i64;
            let hi = ((beta + gamma) / width).ceil() as i64;
            for s in lo..=hi {
                let a = s as f64 * width;
                if (a - beta).abs() <= gamma + width / 2.0 {
                    let cell = &mut h[s.rem_euclid(n as i64) as usize];
                    *cell = cell.max(m);
                }
            }
        }
        h
    }

    /// The leftmost and rightmost directions the turning circles leave open: an obstacle
    /// inside the left circle (grown by radius and safety) blocks every direction left of it.
    fn turning_limits(&self, scan: &LaserScan, radius: f64, turn_radius: f64) -> (f64, f64) {
        let (mut left, mut right) = (PI, -PI);
        let grow = radius + self.cfg.safety_m;
        for (k, &r) in scan.ranges.iter().enumerate() {
            let d = r as f64;
            if !d.is_finite() || d >= scan.range_max || d >= self.cfg.window_m {
                continue;
            }
            let a = scan.angle(k);
            let (x, y) = (d * a.cos(), d * a.sin());
            let to_left = x.hypot(y - turn_radius);
            let to_right = x.hypot(y + turn_radius);
            if a > 0.0 && to_left < turn_radius + grow {
                left = left.min(a);
            }
            if a < 0.0 && to_right < turn_radius + grow {
                right = right.max(a);
            }
        }
        (left, right)
    }

    /// Candidate directions: the target's if it is free, and for each valley of free sectors
    /// its centre (narrow) or a direction `wide_valley / 2` sectors inside each edge (wide).
    fn candidates(&self, free: &[bool], target: f64, width: f64) -> Vec<f64> {
        let n = free.len();
        let mut out = Vec::new();
        let target_sector = (target / width).round().rem_euclid(n as f64) as usize % n;
        if free[target_sector] {
            out.push(target);
        }
        // Valleys never wrap: the laser's field of view is under a full turn in practice, and
        // a full ring of free sectors is a single valley handled by the target candidate.
        let order: Vec<usize> = (0..n).map(|i| (i + n / 2) % n).collect();
        let mut i = 0;
        while i < n {
            if !free[order[i]] {
                i += 1;
                continue;
            }
            let start = i;
            while i < n && free[order[i]] {
                i += 1;
            }
            let (a, b) = (order[start], order[i - 1]);
            let (lo, hi) = (sector_angle(a, width), sector_angle(b, width));
            let len = i - start;
            if len > self.cfg.wide_valley {
                let inset = (self.cfg.wide_valley / 2) as f64 * width;
                out.push(lo + inset);
                out.push(hi - inset);
            } else {
                out.push((lo + hi) / 2.0);
            }
        }
        out
    }

    fn cost(&self, c: f64, target: f64, keep_right: bool) -> f64 {
        let left_of_target = if keep_right {
            crate::world::wrap_angle(c - target).max(0.0)
        } else {
            0.0
        };
        self.cfg.mu_target * angle_between(c, target)
            + self.cfg.mu_heading * c.abs()
            + self.cfg.mu_previous * angle_between(c, self.previous)
            + self.cfg.mu_keep_right * left_of_target
    }
}

/// The angle of sector `k`'s centre in `(-pi, pi]`.
fn sector_angle(k: usize, width: f64) -> f64 {
    crate::world::wrap_angle(k as f64 * width)
}

/// The absolute difference of two angles, in `[0, pi]`.
fn angle_between(a: f64, b: f64) -> f64 {
    crate::world::wrap_angle(a - b).abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan_with(ranges: impl Fn(f64) -> f32) -> LaserScan {
        let inc = PI / 180.0;
        LaserScan {
            angle_min: -PI / 2.0,
            angle_increment: inc,
            range_max: 8.0,
            ranges: (0..181)
                .map(|k| ranges(-PI / 2.0 + k as f64 * inc))
                .collect(),
        }
    }

    #[test]
    fn an_open_scan_steers_straight_at_the_target() {
        let mut vfh = Vfh::new(VfhConfig::default());
        let dir = vfh
            .steer(&scan_with(|_| 8.0), 0.3, 0.2, 0.3, false)
            .unwrap();
        assert!((dir - 0.3).abs() < 1e-9);
    }

    #[test]
    fn an_obstacle_dead_ahead_is_passed_on_one_side() {
        let mut vfh = Vfh::new(VfhConfig::default());
        // A post 0.45 m ahead, about 0.15 m wide.
        let scan = scan_with(|a| if a.abs() < 0.15 { 0.45 } else { 8.0 });
        let dir = vfh.steer(&scan, 0.0, 0.2, 0.1, false).unwrap();
        assert!(dir.abs() > 0.35, "must clear the post: {dir}");
        assert!(dir.abs() < 1.6, "but not turn back: {dir}");
    }

    #[test]
    fn a_wall_all_round_leaves_no_direction() {
        let mut vfh = Vfh::new(VfhConfig::default());
        assert_eq!(vfh.steer(&scan_with(|_| 0.3), 0.0, 0.2, 0.3, false), None);
    }

    #[test]
    fn keeping_right_takes_the_right_hand_valley_round_a_robot_dead_ahead() {
        // A disc 0.5 m dead ahead: two equal valleys, one each side.
        let scan = scan_with(|a| if a.abs() < 0.3 { 0.5 } else { 8.0 });
        let mut vfh = Vfh::new(VfhConfig::default());
        let dir = vfh.steer(&scan, 0.0, 0.2, 0.1, true).unwrap();
        assert!(dir < -0.35, "must pass on the right: {dir}");
        let mut vfh = Vfh::new(VfhConfig::default());
        let mirrored = scan_with(|a| if a.abs() < 0.3 { 0.5 } else { 8.0 });
        assert!(vfh.steer(&mirrored, 0.05, 0.2, 0.1, true).unwrap() < 0.0);
    }
}
