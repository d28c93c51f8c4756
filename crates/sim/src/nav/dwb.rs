//! A DWB-style local controller (after Nav2's DWB and Fox, Burgard and Thrun's dynamic
//! window, 1997): sample forward speeds and turn rates, roll each pair out for a short
//! horizon, drop the rollouts that come within a body of an obstacle the laser has seen or of
//! another robot, and take the one that gets furthest down the route's distance field while
//! keeping clear.
//!
//! Where VFH+ blocks every direction within its safety distance of an obstacle, a rollout is
//! refused only when the body itself would touch, so a robot drives through a gap it fits
//! through instead of turning to and fro before it; the route's wall cost keeps it to the
//! middle of that gap.

use crate::world::{Pose, VelocityCommand};
use mrbp_cos::Point;

/// The controller's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DwbConfig {
    /// Seconds between two choices (the laser's period): in between, the robot keeps the
    /// last command.
    pub period_s: f64,
    /// Seconds each rollout looks ahead.
    pub horizon_s: f64,
    /// Seconds between the points of a rollout checked against obstacles.
    pub step_s: f64,
    /// Forward speeds tried, as fractions of the top speed.
    pub speeds: usize,
    /// Turn rates tried, spread evenly over the top turn rate both ways (odd, so that
    /// straight ahead is one).
    pub turn_rates: usize,
    /// Clearance kept beyond the body radius, metres: a rollout nearer than this to an
    /// obstacle is refused.
    pub margin_m: f64,
    /// Room kept between two robots' bodies, metres: a rollout that brings the robot nearer
    /// than this to another is refused (robots move; walls do not).
    pub robot_margin_m: f64,
    /// Clearance beyond the margin below which a rollout pays for closeness, metres.
    pub comfort_m: f64,
    /// Weight of closeness (per unit of the comfort band lost).
    pub w_clearance: f64,
    /// Weight of the heading error at the rollout's end, per radian.
    pub w_heading: f64,
    /// Weight of progress down the field, per metre.
    pub w_progress: f64,
    /// Extra cost per radian per second of turning left while another robot is ahead (the
    /// rule of the road: both pass on the right).
    pub w_keep_right: f64,
}

impl Default for DwbConfig {
    fn default() -> Self {
        Self {
            period_s: 0.1,
            horizon_s: 1.2,
            step_s: 0.15,
            speeds: 5,
            turn_rates: 15,
            margin_m: 0.03,
            robot_margin_m: 0.05,
            comfort_m: 0.2,
            w_clearance: 0.25,
            w_heading: 0.08,
            w_progress: 1.0,
            w_keep_right: 0.05,
        }
    }
}

/// What a rollout is scored against.
pub struct DwbInputs<'a> {
    /// Where the robot is.
    pub pose: Pose,
    /// Obstacle points in the map frame (laser hits), already limited to those near enough
    /// to matter.
    pub obstacles: &'a [Point],
    /// Other robots' centres.
    pub robots: &'a [Point],
    /// The route's distance to the target from a point (infinite off the route's space).
    pub field: &'a dyn Fn(Point) -> f64,
    /// The point the robot steers toward (the route's lookahead).
    pub look: Point,
    /// Whether another robot is ahead on the way (keep right).
    pub keep_right: bool,
}

/// The controller: stateless apart from its parameters and the robot's limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Dwb {
    cfg: DwbConfig,
    radius: f64,
    max_speed: f64,
    max_turn_rate: f64,
}

impl Dwb {
    /// A controller for a body of `radius` with the given top speed and turn rate.
    pub fn new(cfg: DwbConfig, radius: f64, max_speed: f64, max_turn_rate: f64) -> Self {
        Self {
            cfg,
            radius,
            max_speed,
            max_turn_rate,
        }
    }

    /// The body radius plus the margin kept from obstacles and the band that costs
    /// closeness, plus the rollouts' reach at top speed: the obstacles farther than this from
    /// the robot cannot matter.
    pub fn reach(&self) -> f64 {
        self.reach_at(self.max_speed)
    }

    /// [`Dwb::reach`] for rollouts at speed `v`.
    fn reach_at(&self, v: f64) -> f64 {
        v * self.cfg.horizon_s + self.radius + self.cfg.margin_m + self.cfg.comfort_m
    }

    /// The best command with some forward speed, or `None` when every rollout that moves
    /// forward would touch something (the caller turns on the spot or recovers).
    pub fn choose(&self, input: &DwbInputs) -> Option<VelocityCommand> {
        let here = input.pose.position();
        let start = (input.field)(here);
        let mut best: Option<(f64, VelocityCommand)> = None;
        let speeds = self.cfg.speeds.max(1);
        let turns = self.cfg.turn_rates.max(1) | 1;
        let mut near = Vec::with_capacity(input.obstacles.len());
        for a in 1..=speeds {
            let v = self.max_speed * a as f64 / speeds as f64;
            // What a rollout at this speed cannot reach does not matter to it.
            let reach = self.reach_at(v);
            near.clear();
            near.extend(input.obstacles.iter().filter(|q| q.within(here, reach)));
            let input = &DwbInputs {
                obstacles: &near,
                ..*input
            };
            for b in 0..turns {
                let w = if turns == 1 {
                    0.0
                } else {
                    self.max_turn_rate * (2.0 * b as f64 / (turns - 1) as f64 - 1.0)
                };
                let Some(score) = self.score(input, start, v, w) else {
                    continue;
                };
                if best.is_none_or(|(s, _)| score > s) {
                    best = Some((score, VelocityCommand::new(v, w)));
                }
            }
        }
        best.map(|(_, cmd)| cmd)
    }

    /// A rollout's score, or `None` when it touches something. A robot already nearer than
    /// the margins (pushed, or met at a corner) may still move away: a step is refused only
    /// when it is inside the margin and nearer than the robot is now.
    fn score(&self, input: &DwbInputs, start: f64, v: f64, w: f64) -> Option<f64> {
        let touch = self.radius + self.cfg.margin_m;
        let robot_touch = self.radius + self.cfg.robot_margin_m;
        let steps = (self.cfg.horizon_s / self.cfg.step_s).ceil().max(1.0) as usize;
        let (wall_now, robot_now) = self.clearances(input, input.pose.position());
        let mut pose = input.pose;
        let mut nearest = f64::INFINITY;
        for _ in 0..steps {
            pose = rollout_step(pose, v, w, self.cfg.step_s);
            let (wall, robot) = self.clearances(input, pose.position());
            if (wall < touch && wall < wall_now) || (robot < robot_touch && robot < robot_now) {
                return None;
            }
            nearest = nearest.min(wall).min(robot);
        }
        let end = pose.position();
        let remaining = (input.field)(end);
        if !remaining.is_finite() {
            return None;
        }
        let progress = if start.is_finite() {
            start - remaining
        } else {
            -remaining
        };
        let lost = ((touch + self.cfg.comfort_m - nearest) / self.cfg.comfort_m).clamp(0.0, 1.0);
        let to_look = (input.look.y - end.y).atan2(input.look.x - end.x);
        let heading = crate::world::wrap_angle(to_look - pose.theta).abs();
        let left = if input.keep_right { w.max(0.0) } else { 0.0 };
        Some(
            self.cfg.w_progress * progress
                - self.cfg.w_clearance * lost
                - self.cfg.w_heading * heading
                - self.cfg.w_keep_right * left,
        )
    }
}

impl Dwb {
    /// From `p`: the distance to the nearest obstacle point, and to the nearest other
    /// robot's body (its centre less a radius).
    fn clearances(&self, input: &DwbInputs, p: Point) -> (f64, f64) {
        let nearest_sq = |points: &[Point]| {
            points
                .iter()
                .map(|q| (q.x - p.x).powi(2) + (q.y - p.y).powi(2))
                .fold(f64::INFINITY, f64::min)
        };
        let wall = nearest_sq(input.obstacles).sqrt();
        let robot = nearest_sq(input.robots).sqrt() - self.radius;
        (wall, robot)
    }
}

/// The unicycle driven at `v`, `w` for `dt` seconds (exact arcs).
fn rollout_step(p: Pose, v: f64, w: f64, dt: f64) -> Pose {
    if w.abs() < 1e-9 {
        let (s, c) = p.theta.sin_cos();
        return Pose::new(p.x + v * dt * c, p.y + v * dt * s, p.theta);
    }
    let theta = p.theta + w * dt;
    let r = v / w;
    Pose::new(
        p.x + r * (theta.sin() - p.theta.sin()),
        p.y - r * (theta.cos() - p.theta.cos()),
        theta,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dwb() -> Dwb {
        Dwb::new(DwbConfig::default(), 0.2, 0.5, 1.5)
    }

    #[test]
    fn with_nothing_in_the_way_it_drives_straight_down_the_field() {
        let field = |p: Point| (5.0 - p.x).abs();
        let input = DwbInputs {
            pose: Pose::new(0.0, 0.0, 0.0),
            obstacles: &[],
            robots: &[],
            field: &field,
            look: Point::new(1.0, 0.0),
            keep_right: false,
        };
        let cmd = dwb().choose(&input).unwrap();
        assert!((cmd.v - 0.5).abs() < 1e-9 && cmd.w.abs() < 1e-9, "{cmd:?}");
    }

    #[test]
    fn it_threads_a_gap_the_body_fits_and_refuses_a_wall() {
        // A gap 0.5 m wide straight ahead (posts at y = +-0.25 m, 0.4 m away): a 0.4 m body
        // fits with 5 cm a side.
        let posts: Vec<Point> = (0..8)
            .flat_map(|k| {
                let x = 0.4 + 0.03 * k as f64;
                [Point::new(x, 0.26), Point::new(x, -0.26)]
            })
            .collect();
        let field = |p: Point| (5.0 - p.x).abs() + p.y.abs();
        let input = DwbInputs {
            pose: Pose::new(0.0, 0.0, 0.0),
            obstacles: &posts,
            robots: &[],
            field: &field,
            look: Point::new(1.0, 0.0),
            keep_right: false,
        };
        let cmd = dwb().choose(&input).unwrap();
        assert!(cmd.v > 0.0 && cmd.w.abs() < 0.3, "{cmd:?}");
        // A wall across the way, 0.3 m ahead: nothing that drives at it is safe; at most the
        // robot turns about where it stands.
        let wall: Vec<Point> = (0..40)
            .map(|k| Point::new(0.3, -1.0 + 0.05 * k as f64))
            .collect();
        let blocked = DwbInputs {
            obstacles: &wall,
            ..input
        };
        let cmd = dwb().choose(&blocked);
        assert!(cmd.is_none_or(|c| c.v / c.w.abs() < 0.1), "{cmd:?}");
    }

    #[test]
    fn a_robot_ahead_is_passed_on_the_right() {
        let field = |p: Point| (5.0 - p.x).abs();
        let input = DwbInputs {
            pose: Pose::new(0.0, 0.0, 0.0),
            obstacles: &[],
            robots: &[Point::new(1.2, 0.05)],
            field: &field,
            // The navigator aims beside a robot ahead, to its right.
            look: Point::new(1.2, -0.55),
            keep_right: true,
        };
        let cmd = dwb().choose(&input).unwrap();
        assert!(cmd.w < 0.0, "turns right: {cmd:?}");
    }
}
