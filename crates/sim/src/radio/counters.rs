//! What the radio did with the datagrams it was given.

/// Running totals of the medium. A broadcast is one `sent` datagram and one `copies` entry
/// per robot it was addressed to; every copy ends either delivered or dropped for exactly one
/// reason (duplicates add to `delivered` and `duplicated`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RadioCounters {
    /// Datagrams handed to `send`.
    pub sent: u64,
    /// Payload bytes of the datagrams live robots sent (a broadcast counts once: it is one
    /// transmission).
    pub bytes_sent: u64,
    /// Copies addressed to a receiver (one per receiver of a broadcast).
    pub copies: u64,
    /// Copies handed to their receiver by `poll`, duplicates included.
    pub delivered: u64,
    /// Extra copies made by the duplicate fault.
    pub duplicated: u64,
    /// Copies lost to random loss (the configured `loss` and drop faults).
    pub dropped_loss: u64,
    /// Copies to receivers out of range.
    pub dropped_range: u64,
    /// Copies across a partition.
    pub dropped_partition: u64,
    /// Datagrams from a dead sender (counted per datagram, not per copy).
    pub dropped_dead_sender: u64,
    /// Copies whose receiver was dead at send or delivery time.
    pub dropped_dead_receiver: u64,
}

impl RadioCounters {
    /// Everything the radio lost or could not deliver, whatever the reason.
    pub fn dropped_total(&self) -> u64 {
        self.dropped_loss
            + self.dropped_range
            + self.dropped_partition
            + self.dropped_dead_sender
            + self.dropped_dead_receiver
    }
}
