//! The radio's parameters, as the scenario's `[radio]` table spells them, and their checks.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// How the medium behaves. Parses straight from a scenario's `[radio]`
/// table; unknown keys are an error, missing ones take the defaults (a perfect radio with
/// 2 ms latency and unlimited range).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadioConfig {
    /// Communication range in metres; `None` is unlimited.
    pub range_m: Option<f64>,
    /// Probability that a copy is lost, in `[0, 1]`.
    pub loss: f64,
    /// Base one-way latency in seconds.
    pub latency_s: f64,
    /// Extra latency drawn uniformly from `[0, jitter_s]` per copy, seconds.
    pub jitter_s: f64,
    /// Probability that a delivered copy arrives twice, in `[0, 1]`.
    pub duplicate: f64,
    /// Probability that a copy is held back by an extra uniform delay in
    /// `[0, reorder_delay_s]`, so that later datagrams overtake it, in `[0, 1]`.
    pub reorder: f64,
    /// The longest extra delay of a reordered copy, seconds.
    pub reorder_delay_s: f64,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self {
            range_m: None,
            loss: 0.0,
            latency_s: 0.002,
            jitter_s: 0.0,
            duplicate: 0.0,
            reorder: 0.0,
            reorder_delay_s: 0.05,
        }
    }
}

/// A radio could not be set up, or was asked something impossible.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RadioError {
    /// A probability outside `[0, 1]` (or not a number).
    #[error("radio field `{field}` is a probability and must be in [0, 1], got {value}")]
    BadProbability {
        /// The field, as spelled in the configuration.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A duration or range that is negative or not finite.
    #[error("radio field `{field}` must be a non-negative finite number, got {value}")]
    BadQuantity {
        /// The field, as spelled in the configuration.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A robot index beyond the team.
    #[error("no robot {robot} on a radio of {robots} robots")]
    UnknownRobot {
        /// The index asked for.
        robot: usize,
        /// Robots on the medium.
        robots: usize,
    },
    /// The positions passed to `send` do not cover every robot.
    #[error("{got} positions given for {robots} robots")]
    WrongPositionCount {
        /// Positions given.
        got: usize,
        /// Robots on the medium.
        robots: usize,
    },
}

/// The checked form of [`RadioConfig`]: durations in integer microseconds.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Checked {
    pub range_m: Option<f64>,
    pub loss: f64,
    pub latency_us: u64,
    pub jitter_us: u64,
    pub duplicate: f64,
    pub reorder: f64,
    pub reorder_delay_us: u64,
}

impl RadioConfig {
    /// Check every field, naming the first bad one.
    pub(crate) fn check(&self) -> Result<Checked, RadioError> {
        let prob = |field: &'static str, value: f64| {
            if (0.0..=1.0).contains(&value) {
                Ok(value)
            } else {
                Err(RadioError::BadProbability { field, value })
            }
        };
        let secs = |field: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(seconds_to_us(value))
            } else {
                Err(RadioError::BadQuantity { field, value })
            }
        };
        if let Some(r) = self.range_m {
            if !(r.is_finite() && r >= 0.0) {
                return Err(RadioError::BadQuantity {
                    field: "range_m",
                    value: r,
                });
            }
        }
        Ok(Checked {
            range_m: self.range_m,
            loss: prob("loss", self.loss)?,
            latency_us: secs("latency_s", self.latency_s)?,
            jitter_us: secs("jitter_s", self.jitter_s)?,
            duplicate: prob("duplicate", self.duplicate)?,
            reorder: prob("reorder", self.reorder)?,
            reorder_delay_us: secs("reorder_delay_s", self.reorder_delay_s)?,
        })
    }
}

/// Seconds as whole microseconds (rounded; saturating for absurdly long durations).
pub(crate) fn seconds_to_us(s: f64) -> u64 {
    (s * 1e6).round().min(u64::MAX as f64) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_radio_table_parses_and_bad_probabilities_name_their_field() {
        let cfg: RadioConfig = toml::from_str("loss = 1.5\nrange_m = 10.0").unwrap();
        assert_eq!(cfg.range_m, Some(10.0));
        assert_eq!(
            cfg.check().unwrap_err(),
            RadioError::BadProbability {
                field: "loss",
                value: 1.5
            }
        );
        assert!(toml::from_str::<RadioConfig>("lost = 0.1").is_err());
        let bad = RadioConfig {
            latency_s: -1.0,
            ..RadioConfig::default()
        };
        assert!(matches!(
            bad.check(),
            Err(RadioError::BadQuantity {
                field: "latency_s",
                ..
            })
        ));
    }
}
