//! What a stuck robot tries before it drives its route again: Nav2's recovery behaviours in a
//! fixed order ([`Recovery::ALL`]), the next one at each `stuck` until the robot arrives.
//!
//! ```
//! use mrbp_sim::nav::{NavConfig, Recovery};
//!
//! assert_eq!(NavConfig::default().recoveries, Recovery::ALL.to_vec());
//! assert_eq!(Recovery::ALL.map(Recovery::name), ["back-up", "rotate", "wait", "replan"]);
//! ```

use crate::world::LaserScan;
use serde::{Deserialize, Serialize};

/// What a robot that has made no progress for a while does before it tries its route again
/// (Nav2's recovery behaviours, in a fixed order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Recovery {
    /// Back up for [`NavConfig::backoff_s`](super::NavConfig::backoff_s), then follow a detour around the bodies in the
    /// way (robots, what the laser finds that the map has not) for [`NavConfig::detour_s`](super::NavConfig::detour_s).
    BackUp,
    /// Turn on the spot toward the most open direction of the laser scan.
    Rotate,
    /// Stand still for [`WAIT_S`]: what is in the way may be moving.
    Wait,
    /// A detour around the bodies in the way with a tighter margin, over plain geodesic
    /// distance (no wall cost): a way through a gap the first plan kept clear of.
    Replan,
}

impl Recovery {
    /// Every recovery, in the order a stuck robot tries them.
    pub const ALL: [Recovery; 4] = [
        Recovery::BackUp,
        Recovery::Rotate,
        Recovery::Wait,
        Recovery::Replan,
    ];

    /// The name used in events: `back-up`, `rotate`, `wait`, `replan`.
    pub fn name(self) -> &'static str {
        match self {
            Recovery::BackUp => "back-up",
            Recovery::Rotate => "rotate",
            Recovery::Wait => "wait",
            Recovery::Replan => "replan",
        }
    }
}

/// Seconds a robot stands still in [`Recovery::Wait`].
pub const WAIT_S: f64 = 3.0;
/// At most this long a robot turns in [`Recovery::Rotate`], seconds.
pub(super) const ROTATE_S: f64 = 3.0;

/// The direction of the scan (relative to the heading) with the most room: the middle of
/// the widest run of readings at least 1 m long, or the longest reading when none is.
pub(super) fn most_open(scan: &LaserScan) -> f64 {
    let mut best = (0usize, 0usize); // (length, first index)
    let mut run = 0usize;
    for (k, &r) in scan.ranges.iter().enumerate() {
        if f64::from(r) >= 1.0 {
            run += 1;
            if run > best.0 {
                best = (run, k + 1 - run);
            }
        } else {
            run = 0;
        }
    }
    if best.0 > 0 {
        return scan.angle(best.1 + best.0 / 2);
    }
    scan.ranges
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0.0, |(k, _)| scan.angle(k))
}
