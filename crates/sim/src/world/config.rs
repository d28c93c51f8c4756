//! The world's parameters: body limits, laser, goal sensor and time step.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Everything the world needs to know besides the map and the starting poses. Defaults
/// follow a Pioneer-class robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldConfig {
    /// Robot disc radius in metres.
    pub radius_m: f64,
    /// Top forward speed in metres per second (also the top reverse speed).
    pub max_speed: f64,
    /// Top turn rate in radians per second.
    pub max_turn_rate: f64,
    /// Linear acceleration limit in metres per second squared.
    pub max_accel: f64,
    /// Angular acceleration limit in radians per second squared.
    pub max_turn_accel: f64,
    /// Fixed time step in seconds.
    pub dt_s: f64,
    /// The laser range finder.
    pub laser: LaserConfig,
    /// Goal sensing range in metres.
    pub sight_range_m: f64,
    /// Goal sensing field of view in radians, centred on the heading (2 pi sees all round).
    pub goal_fov_rad: f64,
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            radius_m: 0.2,
            max_speed: 0.5,
            max_turn_rate: 1.5,
            max_accel: 1.0,
            max_turn_accel: 3.0,
            dt_s: 0.05,
            laser: LaserConfig::default(),
            sight_range_m: 8.0,
            goal_fov_rad: 2.0 * PI,
        }
    }
}

/// A planar laser range finder centred on the robot and facing its heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserConfig {
    /// Number of beams, evenly spread over the field of view (ends included).
    pub beams: usize,
    /// Field of view in radians, centred on the heading.
    pub fov_rad: f64,
    /// Maximum range in metres; a beam that hits nothing reads this.
    pub range_m: f64,
    /// Scans per second.
    pub rate_hz: f64,
}

impl Default for LaserConfig {
    fn default() -> Self {
        Self {
            beams: 181,
            fov_rad: PI,
            range_m: 8.0,
            rate_hz: 10.0,
        }
    }
}
