//! The world: robots' bodies on a map, stepped at a fixed time step.

use super::advance::{advance, Blocker};
use super::body::Body;
use super::clearance::clearance;
use super::laser::{sweep_reusing, LaserScan, SweepCache};
use super::{wrap_angle, Pose, RayCaster, VelocityCommand, WorldConfig, WorldError};
use mrbp_cos::{GoalsInView, GridMap, Point};
use std::sync::Arc;

/// Bodies that drive and collide on an occupancy grid. Robots are indexed
/// `0..len()` in the order of the starting poses; every step updates them in index order, so
/// a run is a pure function of its inputs.
#[derive(Debug, Clone)]
pub struct World {
    map: Arc<GridMap>,
    /// The laser's jump table over `map`, shared by clones of the world.
    caster: Arc<RayCaster>,
    config: WorldConfig,
    bodies: Vec<Body>,
    steps: u64,
}

/// What happened during one step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepReport {
    /// Every motion cut short this step, in robot order.
    pub collisions: Vec<Collision>,
}

impl StepReport {
    /// Of [`collisions`](Self::collisions), those against another robot.
    pub fn robot_contacts(&self) -> usize {
        self.collisions
            .iter()
            .filter(|c| matches!(c.with, Blocker::Robot(_)))
            .count()
    }
}

/// A robot's motion was cut short at contact; its speed is now zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Collision {
    /// The robot that was stopped.
    pub robot: usize,
    /// What it ran into.
    pub with: Blocker,
}

impl World {
    /// A world with robots at rest at `poses`. Fails when a config value is not positive, or
    /// a pose is not finite, lies closer than the radius to an occupied cell, or overlaps
    /// another robot.
    pub fn new(
        map: impl Into<Arc<GridMap>>,
        config: WorldConfig,
        poses: &[Pose],
    ) -> Result<Self, WorldError> {
        let map = map.into();
        let caster = RayCaster::new(map.clone());
        Self::with_caster(Arc::new(caster), config, poses)
    }

    /// [`World::new`] on the map of `caster`, whose jump table is made already (a trial
    /// makes it from its model's clearance; many worlds on one map may share it).
    pub fn with_caster(
        caster: Arc<RayCaster>,
        config: WorldConfig,
        poses: &[Pose],
    ) -> Result<Self, WorldError> {
        validate(&config)?;
        let map = caster.map().clone();
        let r = config.radius_m;
        for (i, p) in poses.iter().enumerate() {
            if !p.is_finite() {
                return Err(WorldError::PoseNotFinite { robot: i });
            }
            let c = clearance(&map, p.position(), r);
            if c < r {
                return Err(WorldError::PoseInWall {
                    robot: i,
                    x: p.x,
                    y: p.y,
                    clearance_m: c,
                });
            }
            for (j, q) in poses.iter().enumerate().take(i) {
                let d = p.position().distance(q.position());
                if d < 2.0 * r {
                    return Err(WorldError::PosesOverlap {
                        a: j,
                        b: i,
                        distance_m: d,
                    });
                }
            }
        }
        let bodies = poses
            .iter()
            .map(|p| Body::at(Pose::new(p.x, p.y, p.theta)))
            .collect();
        Ok(Self {
            caster,
            map,
            config,
            bodies,
            steps: 0,
        })
    }

    // ---- getters ----

    /// The map the robots drive on.
    pub fn map(&self) -> &Arc<GridMap> {
        &self.map
    }

    /// The configuration.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// Number of robots, dead ones included.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether there are no robots.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated seconds so far (`steps * dt`, computed from the count: no drift).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt_s
    }

    /// Simulated microseconds so far, rounded to the nearest microsecond.
    pub fn time_us(&self) -> u64 {
        (self.time() * 1e6).round() as u64
    }

    /// Robot `i`'s pose. Panics if `i >= len()`.
    pub fn pose(&self, i: usize) -> Pose {
        self.bodies[i].pose
    }

    /// Every robot's position, in index order.
    pub fn positions(&self) -> Vec<Point> {
        self.bodies.iter().map(|b| b.pose.position()).collect()
    }

    /// Robot `i`'s current `(v, w)`. Panics if `i >= len()`.
    pub fn velocity(&self, i: usize) -> (f64, f64) {
        (self.bodies[i].v, self.bodies[i].w)
    }

    /// Whether robot `i` is alive. Panics if `i >= len()`.
    pub fn alive(&self, i: usize) -> bool {
        self.bodies[i].alive
    }

    /// Metres robot `i` has driven. Panics if `i >= len()`.
    pub fn odometry(&self, i: usize) -> f64 {
        self.bodies[i].odometry_m
    }

    // ---- sensors ----

    /// A laser sweep of robot `i` against the map and every other robot (dead ones too).
    /// Panics if `i >= len()`.
    pub fn scan(&self, i: usize) -> LaserScan {
        self.scan_reusing(i, &mut SweepCache::default())
    }

    /// [`scan`](Self::scan), reusing what `cache` (robot `i`'s own) holds of its last sweep
    /// of the map when the robot has not moved since. Panics if `i >= len()`.
    pub fn scan_reusing(&self, i: usize, cache: &mut SweepCache) -> LaserScan {
        let others: Vec<Point> = self
            .bodies
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, b)| b.pose.position())
            .collect();
        sweep_reusing(
            &self.caster,
            &self.config.laser,
            self.bodies[i].pose,
            &others,
            self.config.radius_m,
            cache,
        )
    }

    /// Whether robot `i` sees the point `goal`: within the field of view around its heading,
    /// and [`mrbp_cos::sees`] (within the sight range, every map cell the segment touches
    /// free: the same test the chain check uses). A dead robot sees nothing. Panics if `i >= len()`.
    pub fn sees(&self, i: usize, goal: Point) -> bool {
        let b = &self.bodies[i];
        let from = b.pose.position();
        let d = from.distance(goal);
        if !b.alive || !d.is_finite() || d > self.config.sight_range_m {
            return false;
        }
        if d == 0.0 {
            return self.map.is_free_point(goal);
        }
        let bearing = wrap_angle((goal.y - from.y).atan2(goal.x - from.x) - b.pose.theta);
        if bearing.abs() > self.config.goal_fov_rad / 2.0 {
            return false;
        }
        mrbp_cos::sees(&self.map, from, goal, self.config.sight_range_m)
    }

    /// The indices of the `goals` robot `i` [`sees`](Self::sees).
    pub fn goals_seen(&self, i: usize, goals: &[Point]) -> GoalsInView {
        (0..goals.len() as u32)
            .filter(|&k| self.sees(i, goals[k as usize]))
            .collect()
    }

    // ---- commands ----

    /// Kill robot `i`: it stops at once and stays where it is, as an obstacle. Panics if
    /// `i >= len()`.
    pub fn kill(&mut self, i: usize) {
        let b = &mut self.bodies[i];
        b.alive = false;
        b.v = 0.0;
        b.w = 0.0;
    }

    /// Advance the world by one `dt`. `commands[i]` drives robot `i`; a robot without a
    /// command (the slice is short) is told to stop, extra commands are ignored. Each live
    /// robot, in index order, takes its clamped velocity and drives its arc until contact
    /// with the map or another robot's current position; a robot stopped by contact has its
    /// speed set to zero and is reported.
    pub fn step(&mut self, commands: &[VelocityCommand]) -> StepReport {
        let mut report = StepReport::default();
        let r = self.config.radius_m;
        let dt = self.config.dt_s;
        let mut others = Vec::new();
        for i in 0..self.bodies.len() {
            if !self.bodies[i].alive {
                continue;
            }
            let cmd = commands.get(i).copied().unwrap_or(VelocityCommand::STOP);
            let (v, w) = self.bodies[i].next_velocity(cmd, &self.config);
            let start = self.bodies[i].pose;
            let reach = 2.0 * r + v.abs() * dt + 1e-9;
            others.clear();
            // Squared distances: a robot at the edge of `reach` cannot stop this one anyway.
            others.extend(
                self.bodies
                    .iter()
                    .enumerate()
                    .filter(|&(j, b)| j != i && squared(b.pose.position(), start) < reach * reach)
                    .map(|(j, b)| (j, b.pose.position())),
            );
            let a = advance(&self.map, r, start, (v, w), dt, &others);
            let b = &mut self.bodies[i];
            b.pose = a.pose;
            b.odometry_m += a.driven_m;
            b.w = w;
            b.v = v;
            if let Some(with) = a.blocked {
                b.v = 0.0;
                report.collisions.push(Collision { robot: i, with });
            }
        }
        self.steps += 1;
        report
    }
}

/// Squared distance from `p` to the position of `pose`.
fn squared(p: Point, pose: Pose) -> f64 {
    let (dx, dy) = (p.x - pose.x, p.y - pose.y);
    dx * dx + dy * dy
}

/// Check that every numeric config field is positive and finite.
fn validate(c: &WorldConfig) -> Result<(), WorldError> {
    let fields = [
        ("radius_m", c.radius_m),
        ("max_speed", c.max_speed),
        ("max_turn_rate", c.max_turn_rate),
        ("max_accel", c.max_accel),
        ("max_turn_accel", c.max_turn_accel),
        ("dt_s", c.dt_s),
        ("laser.fov_rad", c.laser.fov_rad),
        ("laser.range_m", c.laser.range_m),
        ("laser.rate_hz", c.laser.rate_hz),
        ("laser.beams", c.laser.beams as f64),
        ("sight_range_m", c.sight_range_m),
        ("goal_fov_rad", c.goal_fov_rad),
    ];
    for (field, value) in fields {
        if !(value.is_finite() && value > 0.0) {
            return Err(WorldError::BadConfig { field, value });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn room() -> GridMap {
        // 5 m x 5 m, 0.05 m cells, a wall column at x in [2.5, 2.55) with a gap at the top.
        let (w, h) = (100, 100);
        let cells = (0..w * h).map(|i| i % w == 50 && i / w < 60).collect();
        GridMap::new(w, h, 0.05, Point::new(0.0, 0.0), cells).unwrap()
    }

    #[test]
    fn poses_in_walls_or_overlapping_are_rejected_naming_the_robots() {
        let cfg = WorldConfig::default();
        let e = World::new(room(), cfg.clone(), &[Pose::new(2.6, 1.0, 0.0)]).unwrap_err();
        assert!(matches!(e, WorldError::PoseInWall { robot: 0, .. }));
        let e = World::new(
            room(),
            cfg.clone(),
            &[Pose::new(1.0, 1.0, 0.0), Pose::new(1.3, 1.0, 0.0)],
        )
        .unwrap_err();
        assert!(matches!(e, WorldError::PosesOverlap { a: 0, b: 1, .. }));
        let bad = WorldConfig { dt_s: 0.0, ..cfg };
        let e = World::new(room(), bad, &[]).unwrap_err();
        assert!(matches!(e, WorldError::BadConfig { field: "dt_s", .. }));
    }

    #[test]
    fn a_dead_robot_does_not_move_and_sees_nothing() {
        let mut w =
            World::new(room(), WorldConfig::default(), &[Pose::new(1.0, 1.0, 0.0)]).unwrap();
        assert!(w.sees(0, Point::new(2.0, 2.0)));
        w.kill(0);
        for _ in 0..10 {
            w.step(&[VelocityCommand::new(0.5, 0.0)]);
        }
        assert_eq!(w.pose(0), Pose::new(1.0, 1.0, 0.0));
        assert!(!w.alive(0) && !w.sees(0, Point::new(2.0, 2.0)));
        assert!((w.time() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_goal_behind_a_wall_or_out_of_the_field_of_view_is_not_seen() {
        let cfg = WorldConfig {
            goal_fov_rad: std::f64::consts::PI,
            ..WorldConfig::default()
        };
        let w = World::new(room(), cfg, &[Pose::new(1.0, 1.0, 0.0)]).unwrap();
        assert!(!w.sees(0, Point::new(4.0, 1.0)), "wall in between");
        assert!(w.sees(0, Point::new(2.0, 1.5)));
        assert!(!w.sees(0, Point::new(0.5, 1.0)), "behind the robot");
    }
}
