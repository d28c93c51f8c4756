//! How much of one neighbour's beacons a node hears, and the timeout that loss calls for.

use std::time::Duration;

use crate::{Instant, MAX_TIMEOUT_PERIODS, TIMEOUT_FALSE_DROP};

/// Weight an earlier beacon keeps at each new one: the estimate remembers about the last
/// twenty beacons heard (ten seconds at the default period).
const DECAY: f32 = 0.95;

/// The loss of one neighbour's beacons, estimated from the gaps between those that arrive:
/// a gap of `k` beacon periods is one beacon heard of `k` sent. Beacons are broadcast at a
/// fixed period, so unlike sequence numbers (which also count unicasts to other robots) the
/// gaps measure this link alone.
///
/// ```
/// use std::time::Duration;
/// use mrbp_node::{BeaconLoss, Instant};
///
/// let period = Duration::from_millis(500);
/// let mut loss = BeaconLoss::default();
/// // Every other beacon is lost: each arrives a second after the last.
/// for s in 0..40 {
///     loss.heard(Instant::from_micros(s * 1_000_000), period);
/// }
/// assert!((loss.loss() - 0.5).abs() < 0.05);
/// let timeout = loss.timeout(period, Duration::from_millis(1500));
/// assert_eq!(timeout, 14 * period);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BeaconLoss {
    last: Option<Instant>,
    /// Beacons sent, as the gaps count them, decayed.
    sent: f32,
    /// Beacons heard, decayed.
    heard: f32,
}

impl BeaconLoss {
    /// A beacon of the neighbour arrived at `now`; beacons are sent every `period`.
    pub fn heard(&mut self, now: Instant, period: Duration) {
        if let Some(last) = self.last {
            let gap = now.saturating_duration_since(last).as_secs_f32();
            // The startup burst comes faster than the period: one slot, never fewer.
            let slots = (gap / period.as_secs_f32()).round().max(1.0);
            self.sent = DECAY * self.sent + slots;
            self.heard = DECAY * self.heard + 1.0;
        }
        self.last = Some(now);
    }

    /// The share of the neighbour's beacons lost (0 before two have been heard).
    pub fn loss(&self) -> f32 {
        if self.sent <= 0.0 {
            return 0.0;
        }
        (1.0 - self.heard / self.sent).clamp(0.0, 1.0)
    }

    /// The timeout for this neighbour: the fewest beacon periods in which every beacon is
    /// lost with a chance below [`TIMEOUT_FALSE_DROP`], at least `base` and at most
    /// [`MAX_TIMEOUT_PERIODS`] periods.
    pub fn timeout(&self, period: Duration, base: Duration) -> Duration {
        let loss = self.loss();
        let periods = if loss <= 0.0 {
            1
        } else if loss >= 1.0 {
            MAX_TIMEOUT_PERIODS
        } else {
            let k = (TIMEOUT_FALSE_DROP.ln() / loss.ln()).ceil();
            (k as u32).clamp(1, MAX_TIMEOUT_PERIODS)
        };
        (period * periods).max(base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(ms: u64) -> Instant {
        Instant::from_micros(ms * 1000)
    }

    #[test]
    fn a_clean_link_keeps_the_configured_timeout() {
        let period = Duration::from_millis(500);
        let mut b = BeaconLoss::default();
        for i in 0..30 {
            b.heard(at(500 * i), period);
        }
        assert_eq!(b.loss(), 0.0);
        let base = Duration::from_millis(1500);
        assert_eq!(b.timeout(period, base), base);
    }

    #[test]
    fn thirty_percent_loss_takes_eight_periods_and_a_silent_link_the_most() {
        let period = Duration::from_millis(500);
        let base = Duration::from_millis(1500);
        // 0.3^8 = 6.6e-5 is the first power below 1e-4.
        let b = BeaconLoss {
            last: None,
            sent: 10.0,
            heard: 7.0,
        };
        assert!((b.loss() - 0.3).abs() < 1e-6);
        assert_eq!(b.timeout(period, base), 8 * period);
        let silent = BeaconLoss {
            last: None,
            sent: 10.0,
            heard: 0.0,
        };
        assert_eq!(silent.timeout(period, base), MAX_TIMEOUT_PERIODS * period);
    }

    #[test]
    fn the_startup_burst_counts_one_slot_a_beacon() {
        let period = Duration::from_millis(500);
        let mut b = BeaconLoss::default();
        for ms in [0, 100, 200, 700, 1200] {
            b.heard(at(ms), period);
        }
        assert_eq!(b.loss(), 0.0);
    }
}
