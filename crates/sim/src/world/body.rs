//! One robot's body: its state and unicycle kinematics with speed and acceleration limits.

use super::{Pose, VelocityCommand, WorldConfig};

/// The physical state of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Where it is.
    pub pose: Pose,
    /// Current forward speed, metres per second.
    pub v: f64,
    /// Current turn rate, radians per second.
    pub w: f64,
    /// Whether it still moves; a dead body stays where it is, as an obstacle.
    pub alive: bool,
    /// Metres driven so far.
    pub odometry_m: f64,
}

impl Body {
    /// A body at rest.
    pub fn at(pose: Pose) -> Self {
        Self {
            pose,
            v: 0.0,
            w: 0.0,
            alive: true,
            odometry_m: 0.0,
        }
    }

    /// The velocity the body will actually have this step: the command clamped to the top
    /// speeds, approached from the current velocity within the acceleration limits.
    pub fn next_velocity(&self, cmd: VelocityCommand, cfg: &WorldConfig) -> (f64, f64) {
        let finite_or_zero = |x: f64| if x.is_finite() { x } else { 0.0 };
        let v_goal = finite_or_zero(cmd.v).clamp(-cfg.max_speed, cfg.max_speed);
        let w_goal = finite_or_zero(cmd.w).clamp(-cfg.max_turn_rate, cfg.max_turn_rate);
        let dv = cfg.max_accel * cfg.dt_s;
        let dw = cfg.max_turn_accel * cfg.dt_s;
        let v = v_goal.clamp(self.v - dv, self.v + dv);
        let w = w_goal.clamp(self.w - dw, self.w + dw);
        (v, w)
    }
}

/// The pose reached from `start` after driving at constant `(v, w)` for `tau` seconds: the
/// exact unicycle arc (a straight line when `w` is zero).
pub fn drive(start: Pose, v: f64, w: f64, tau: f64) -> Pose {
    let th = start.theta;
    if w.abs() < 1e-9 {
        return Pose::new(
            start.x + v * tau * th.cos(),
            start.y + v * tau * th.sin(),
            th + w * tau,
        );
    }
    let th1 = th + w * tau;
    let k = v / w;
    Pose::new(
        start.x + k * (th1.sin() - th.sin()),
        start.y - k * (th1.cos() - th.cos()),
        th1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_quarter_turn_at_constant_speed_follows_the_circle() {
        // Radius v / w = 1: from the origin facing +x, a quarter turn ends at (1, 1) facing +y.
        let p = drive(Pose::new(0.0, 0.0, 0.0), 0.5, 0.5, PI);
        assert!(
            (p.x - 1.0).abs() < 1e-9 && (p.y - 1.0).abs() < 1e-9,
            "{p:?}"
        );
        assert!((p.theta - PI / 2.0).abs() < 1e-9);
    }

    #[test]
    fn commands_are_clamped_to_speed_and_acceleration_limits() {
        let cfg = WorldConfig::default();
        let b = Body::at(Pose::default());
        let (v, w) = b.next_velocity(VelocityCommand::new(9.0, -9.0), &cfg);
        assert!((v - cfg.max_accel * cfg.dt_s).abs() < 1e-12);
        assert!((w + cfg.max_turn_accel * cfg.dt_s).abs() < 1e-12);
        let fast = Body { v: 0.5, ..b };
        let (v, _) = fast.next_velocity(VelocityCommand::new(9.0, f64::NAN), &cfg);
        assert_eq!(v, cfg.max_speed);
    }
}
