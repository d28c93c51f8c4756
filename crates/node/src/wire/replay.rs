//! Replay protection per sender: epochs and a 64-sequence sliding window (RFC 4303, 3.4.3).
//!
//! A sender's epoch only rises (it raises it on every restart); within an epoch, a sequence
//! number is accepted once, and only if it is within 64 of the highest one accepted. The check
//! and the update are separate so that a datagram moves the window only once it has been
//! authenticated and decoded in full.

use thiserror::Error;

/// Width of the window in sequence numbers.
pub const WINDOW: u64 = 64;

/// Why a datagram was taken for a replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum ReplayError {
    /// The epoch is lower than one already seen from this sender.
    #[error("epoch {found} is older than epoch {current}")]
    OldEpoch {
        /// Epoch of the datagram.
        found: u32,
        /// Highest epoch seen from the sender.
        current: u32,
    },
    /// This sequence number was already accepted.
    #[error("sequence {sequence} was already received")]
    Replayed {
        /// The repeated sequence number.
        sequence: u64,
    },
    /// The sequence number is too far behind the highest one to be checked.
    #[error("sequence {sequence} is more than {WINDOW} behind {highest}")]
    TooOld {
        /// The sequence number.
        sequence: u64,
        /// Highest sequence number accepted.
        highest: u64,
    },
}

/// What one receiver knows of one sender's epochs and sequence numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReplayWindow {
    epoch: u32,
    highest: u64,
    /// Bit `i` set: sequence `highest - i` was accepted.
    seen: u64,
}

impl ReplayWindow {
    /// The window after accepting the first datagram of a sender.
    pub fn first(epoch: u32, sequence: u64) -> Self {
        Self {
            epoch,
            highest: sequence,
            seen: 1,
        }
    }

    /// The sender's latest epoch accepted.
    pub fn epoch(&self) -> u32 {
        self.epoch
    }

    /// Whether `(epoch, sequence)` may be accepted; does not change the window.
    pub fn check(&self, epoch: u32, sequence: u64) -> Result<(), ReplayError> {
        if epoch < self.epoch {
            return Err(ReplayError::OldEpoch {
                found: epoch,
                current: self.epoch,
            });
        }
        if epoch > self.epoch || sequence > self.highest {
            return Ok(());
        }
        let behind = self.highest - sequence;
        if behind >= WINDOW {
            return Err(ReplayError::TooOld {
                sequence,
                highest: self.highest,
            });
        }
        if self.seen & (1 << behind) != 0 {
            return Err(ReplayError::Replayed { sequence });
        }
        Ok(())
    }

    /// Records `(epoch, sequence)` as accepted. Call only after [`check`](Self::check) passed.
    pub fn accept(&mut self, epoch: u32, sequence: u64) {
        if epoch > self.epoch {
            *self = Self::first(epoch, sequence);
        } else if sequence > self.highest {
            let shift = sequence - self.highest;
            self.seen = if shift >= WINDOW {
                1
            } else {
                (self.seen << shift) | 1
            };
            self.highest = sequence;
        } else {
            self.seen |= 1 << (self.highest - sequence);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sequence_is_accepted_once_and_out_of_order_within_the_window() {
        let mut w = ReplayWindow::first(0, 10);
        assert_eq!(w.check(0, 10), Err(ReplayError::Replayed { sequence: 10 }));
        assert_eq!(w.check(0, 12), Ok(()));
        w.accept(0, 12);
        assert_eq!(w.check(0, 11), Ok(()));
        w.accept(0, 11);
        assert_eq!(w.check(0, 11), Err(ReplayError::Replayed { sequence: 11 }));
        assert_eq!(w.check(0, 10), Err(ReplayError::Replayed { sequence: 10 }));
    }

    #[test]
    fn sequences_beyond_the_window_are_too_old() {
        let mut w = ReplayWindow::first(0, 0);
        w.accept(0, 100);
        assert_eq!(
            w.check(0, 36),
            Err(ReplayError::TooOld {
                sequence: 36,
                highest: 100
            })
        );
        assert_eq!(w.check(0, 37), Ok(()));
    }

    #[test]
    fn a_new_epoch_resets_the_window_and_an_old_one_is_refused() {
        let mut w = ReplayWindow::first(2, 500);
        assert_eq!(w.check(3, 0), Ok(()));
        w.accept(3, 0);
        assert_eq!(
            w.check(2, 501),
            Err(ReplayError::OldEpoch {
                found: 2,
                current: 3
            })
        );
    }
}
