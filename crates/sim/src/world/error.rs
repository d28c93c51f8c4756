//! Why a world could not be built.

use thiserror::Error;

/// A world could not be built from its map, configuration and poses.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WorldError {
    /// A configuration field is not a positive finite number (or a positive count).
    #[error("world config field `{field}` must be positive and finite, got {value}")]
    BadConfig {
        /// The offending field, as spelled in the configuration.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A starting pose has a non-finite component.
    #[error("pose of robot {robot} is not finite")]
    PoseNotFinite {
        /// The robot's index.
        robot: usize,
    },
    /// A starting pose puts the disc closer than its radius to an occupied cell.
    #[error(
        "robot {robot} at ({x}, {y}) overlaps a wall or leaves the map (clearance {clearance_m} m)"
    )]
    PoseInWall {
        /// The robot's index.
        robot: usize,
        /// Its x position.
        x: f64,
        /// Its y position.
        y: f64,
        /// Distance to the nearest occupied cell.
        clearance_m: f64,
    },
    /// Two starting poses put discs closer than two radii.
    #[error("robots {a} and {b} overlap (centres {distance_m} m apart)")]
    PosesOverlap {
        /// The lower index.
        a: usize,
        /// The higher index.
        b: usize,
        /// Distance between their centres.
        distance_m: f64,
    },
}
