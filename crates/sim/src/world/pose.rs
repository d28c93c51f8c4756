//! A robot's pose in the map frame and the velocity command it is driven by.

use mrbp_cos::Point;
use std::f64::consts::PI;

/// Where a robot stands and which way it faces: metres in the map frame, heading in radians
/// counter-clockwise from the x axis, kept in `(-pi, pi]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Metres to the right of the map frame's origin.
    pub x: f64,
    /// Metres up from the map frame's origin.
    pub y: f64,
    /// Heading in radians, counter-clockwise from the x axis.
    pub theta: f64,
}

impl Pose {
    /// A pose from its parts; the heading is wrapped into `(-pi, pi]`.
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self {
            x,
            y,
            theta: wrap_angle(theta),
        }
    }

    /// The position, without the heading.
    pub fn position(self) -> Point {
        Point::new(self.x, self.y)
    }

    /// The pose as bits: the key of whatever is cached for exactly this pose (a sweep of
    /// the map, the beams read from it).
    pub fn bits(self) -> [u64; 3] {
        [self.x.to_bits(), self.y.to_bits(), self.theta.to_bits()]
    }

    /// Whether every component is a finite number.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// A unicycle velocity command: forward speed and turn rate. The world clamps it to the
/// body's limits; a non-finite component counts as zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VelocityCommand {
    /// Forward speed in metres per second (negative drives backwards).
    pub v: f64,
    /// Turn rate in radians per second, counter-clockwise positive.
    pub w: f64,
}

impl VelocityCommand {
    /// Stand still.
    pub const STOP: Self = Self { v: 0.0, w: 0.0 };

    /// A command from its parts.
    pub const fn new(v: f64, w: f64) -> Self {
        Self { v, w }
    }
}

/// An angle wrapped into `(-pi, pi]`; a non-finite angle becomes zero.
pub fn wrap_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return 0.0;
    }
    let mut r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r -= 2.0 * PI;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
        assert_eq!(wrap_angle(f64::NAN), 0.0);
    }
}
