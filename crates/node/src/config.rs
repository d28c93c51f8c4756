//! The settings of one node (the defaults of docs/model.md, section 5).

use std::time::Duration;

use mrbp_bp::Inference;
use thiserror::Error;

use crate::wire::{HEADER_LEN, MAX_BUDGET, TAG_LEN};
use crate::ChainRules;

/// Settings of a node. [`Default`] gives the values of docs/model.md, section 5.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeConfig {
    /// Time between beacons once the startup burst is over (0.5 s).
    pub beacon_period: Duration,
    /// Beacons sent right after start, so that neighbours are found quickly (3).
    pub startup_beacons: u32,
    /// Time between the startup beacons (0.1 s).
    pub startup_beacon_interval: Duration,
    /// A neighbour not heard (beacon or advice) for this long is dropped (3 beacon periods).
    pub neighbour_timeout: Duration,
    /// Time between two advice messages (1 s). The first comes after a random fraction of it,
    /// drawn from the seed, so that robots started together do not send in lockstep.
    pub message_period: Duration,
    /// Weight `eps_m` of the uniform floor mixed into every received advice message (1e-3).
    pub advice_floor: f32,
    /// Weight `lambda` of the previous advice from the same neighbour kept when a new one
    /// arrives: `m <- (1 - lambda) m_new + lambda m_old` (0: none, as the model was first specified). Damping
    /// is loopy BP's usual cure for messages that oscillate.
    pub advice_damping: f32,
    /// How much more probable than the current allocation a location must be before the
    /// robot re-allocates: it moves to `argmax b` only if `b(argmax) > (1 + h) b(current)`
    /// (0: always the argmax, as in the paper). Hysteresis keeps a robot that is driving
    /// to its place, and whose travel-distance factor changes as it goes, from chattering
    /// between near-equal locations.
    pub allocation_hysteresis: f32,
    /// The chain rules ([`ChainRules::PAPER`]: none, as the model was first specified).
    pub rules: ChainRules,
    /// Largest datagram in bytes, tag included (1200).
    pub payload_budget: usize,
    /// The team's secret: datagrams are tagged with HMAC-SHA256 under it and untagged or
    /// mistagged ones are dropped. `None`: no authentication.
    pub team_key: Option<[u8; 32]>,
    /// This run's epoch: raise it on every restart of the robot (a boot counter, or the wall
    /// clock in seconds) so that peers do not take its fresh sequence numbers for replays.
    pub epoch: u32,
    /// Seed of the generator that picks advice recipients and the first message time.
    pub seed: u64,
    /// Largest number of senders whose replay windows are kept (1024); datagrams from new
    /// senders beyond it are dropped. Bounds memory against forged sender ids.
    pub max_senders: usize,
    /// How advice folds the sender's states (Eq. 2): the paper's sum, or max-product.
    pub inference: Inference,
    /// How many robots the team has, when the node knows it: no chain has more stages than
    /// robots, so a predecessor must declare a stage below it. `None`: the bound is twice the
    /// robots this node has heard.
    pub team_size: Option<u32>,
}

impl Default for NodeConfig {
    fn default() -> Self {
        Self {
            beacon_period: Duration::from_millis(500),
            startup_beacons: 3,
            startup_beacon_interval: Duration::from_millis(100),
            neighbour_timeout: Duration::from_millis(1500),
            message_period: Duration::from_secs(1),
            advice_floor: 1e-3,
            advice_damping: 0.0,
            allocation_hysteresis: 0.0,
            rules: ChainRules::PAPER,
            payload_budget: 1200,
            team_key: None,
            epoch: 0,
            seed: 0,
            max_senders: 1024,
            inference: Inference::SumProduct,
            team_size: None,
        }
    }
}

/// A configuration a node cannot run with.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A period that must be positive is zero.
    #[error("`{field}` must be positive")]
    ZeroPeriod {
        /// The field.
        field: &'static str,
    },
    /// The advice damping is not in [0, 1).
    #[error("`advice_damping` is {0}, not in [0, 1)")]
    AdviceDamping(f32),
    /// The allocation hysteresis is negative or not a number.
    #[error("`allocation_hysteresis` is {0}, not a non-negative number")]
    AllocationHysteresis(f32),
    /// The advice floor is not in [0, 1].
    #[error("`advice_floor` is {0}, not in [0, 1]")]
    AdviceFloor(f32),
    /// The payload budget cannot hold a small message, or exceeds a datagram.
    #[error("`payload_budget` is {budget}, not in [{min}, {max}]")]
    PayloadBudget {
        /// The budget.
        budget: usize,
        /// Smallest budget accepted.
        min: usize,
        /// Largest budget accepted.
        max: usize,
    },
    /// The model has no states.
    #[error("the model has no states")]
    NoStates,
}

/// Smallest budget: header, tag and room for a few entries of each distribution.
pub const MIN_BUDGET: usize = HEADER_LEN + TAG_LEN + 64;

impl NodeConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (field, span) in [
            ("beacon_period", self.beacon_period),
            ("startup_beacon_interval", self.startup_beacon_interval),
            ("neighbour_timeout", self.neighbour_timeout),
            ("message_period", self.message_period),
        ] {
            if span.is_zero() {
                return Err(ConfigError::ZeroPeriod { field });
            }
        }
        if !(0.0..=1.0).contains(&self.advice_floor) {
            return Err(ConfigError::AdviceFloor(self.advice_floor));
        }
        if !(0.0..1.0).contains(&self.advice_damping) {
            return Err(ConfigError::AdviceDamping(self.advice_damping));
        }
        if !(self.allocation_hysteresis.is_finite() && self.allocation_hysteresis >= 0.0) {
            return Err(ConfigError::AllocationHysteresis(
                self.allocation_hysteresis,
            ));
        }
        if self.rules.advice_expiry.is_some_and(|e| e.is_zero()) {
            return Err(ConfigError::ZeroPeriod {
                field: "rules.advice_expiry",
            });
        }
        if !(MIN_BUDGET..=MAX_BUDGET).contains(&self.payload_budget) {
            return Err(ConfigError::PayloadBudget {
                budget: self.payload_budget,
                min: MIN_BUDGET,
                max: MAX_BUDGET,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_a_zero_period_or_tiny_budget_is_named() {
        assert_eq!(NodeConfig::default().validate(), Ok(()));
        let c = NodeConfig {
            message_period: Duration::ZERO,
            ..NodeConfig::default()
        };
        assert_eq!(
            c.validate(),
            Err(ConfigError::ZeroPeriod {
                field: "message_period"
            })
        );
        let c = NodeConfig {
            payload_budget: 20,
            ..NodeConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(ConfigError::PayloadBudget { .. })
        ));
    }
}
