//! Counts of what a node sent, received and dropped.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::wire::{DecodeError, HeaderError, ReplayError, SparseError};

/// Why a datagram was dropped (received) or not sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum DropReason {
    /// Shorter than a header (and tag).
    Truncated,
    /// The authentication tag did not verify.
    BadTag,
    /// Not MRBP's magic.
    WrongMagic,
    /// Another wire version.
    WrongVersion,
    /// An unknown message kind.
    UnknownKind,
    /// The header's payload length does not match the datagram.
    LengthMismatch,
    /// The payload does not parse, or has bytes left over.
    BadPayload,
    /// A distribution over another number of states than the model has.
    WrongStates,
    /// A distribution with bad entries (index out of range, no mass, cut short).
    BadDistribution,
    /// A sequence number already received, or too old for the replay window.
    Replayed,
    /// An epoch older than one already seen from the sender.
    OldEpoch,
    /// A datagram that claims to come from this node.
    OwnId,
    /// A new sender while the replay table is full.
    TooManySenders,
    /// An advice message whose recipient was dropped before it could be sent.
    RecipientGone,
    /// An outgoing message that could not be encoded in the budget.
    EncodeFailed,
}

impl DropReason {
    /// The reason a decode error counts under.
    pub fn of_decode(error: &DecodeError) -> Self {
        match error {
            DecodeError::TooShortForTag { .. } => DropReason::Truncated,
            DecodeError::BadTag => DropReason::BadTag,
            DecodeError::Header(h) => match h {
                HeaderError::Truncated { .. } => DropReason::Truncated,
                HeaderError::WrongMagic { .. } => DropReason::WrongMagic,
                HeaderError::WrongVersion { .. } => DropReason::WrongVersion,
                HeaderError::UnknownKind { .. } => DropReason::UnknownKind,
                HeaderError::LengthMismatch { .. } => DropReason::LengthMismatch,
            },
            DecodeError::Payload { .. }
            | DecodeError::TrailingBytes { .. }
            | DecodeError::AllocationOutOfRange { .. } => DropReason::BadPayload,
            DecodeError::Distribution { source, .. } => match source {
                SparseError::StatesMismatch { .. } => DropReason::WrongStates,
                _ => DropReason::BadDistribution,
            },
        }
    }

    /// The reason a replay error counts under.
    pub fn of_replay(error: &ReplayError) -> Self {
        match error {
            ReplayError::OldEpoch { .. } => DropReason::OldEpoch,
            ReplayError::Replayed { .. } | ReplayError::TooOld { .. } => DropReason::Replayed,
        }
    }
}

/// Running totals of one node.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Counters {
    /// Beacons sent.
    pub beacons_sent: u64,
    /// Advice messages sent.
    pub advice_sent: u64,
    /// Messages sent that only share the belief (no advice), under the successor rule.
    pub shares_sent: u64,
    /// Beacons received and accepted.
    pub beacons_received: u64,
    /// Advice messages addressed to this node, received and accepted.
    pub advice_received: u64,
    /// Messages addressed to this node that only shared their sender's belief.
    pub shares_received: u64,
    /// Advice messages for another recipient, whose shared belief was used.
    pub advice_overheard: u64,
    /// Beliefs or advice messages that came out zero everywhere.
    pub degenerate_updates: u64,
    /// Probability mass left out by the encoder, summed over sent advice and beliefs.
    pub mass_dropped: f64,
    /// Messages not sent because the recipient had already been told the same
    /// ([`ChainRules::quiet_when_settled`](crate::ChainRules::quiet_when_settled)).
    pub messages_withheld: u64,
    dropped: BTreeMap<DropReason, u64>,
}

impl Counters {
    /// Datagrams dropped for `reason`.
    pub fn dropped(&self, reason: DropReason) -> u64 {
        self.dropped.get(&reason).copied().unwrap_or(0)
    }

    /// Datagrams dropped for any reason.
    pub fn dropped_total(&self) -> u64 {
        // Saturating: counters reported over a network are not trusted to be small.
        self.dropped
            .values()
            .fold(0u64, |acc, &n| acc.saturating_add(n))
    }

    /// Every reason that dropped something, with its count, in a fixed order.
    pub fn drops(&self) -> impl Iterator<Item = (DropReason, u64)> + '_ {
        self.dropped.iter().map(|(&r, &n)| (r, n))
    }

    pub(crate) fn drop_one(&mut self, reason: DropReason) {
        *self.dropped.entry(reason).or_insert(0) += 1;
    }
}
