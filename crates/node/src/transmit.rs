//! What the node asks its driver to send.

/// Where a datagram goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Destination<A> {
    /// Everyone in radio range (beacons).
    Broadcast,
    /// One peer, at the address its datagrams came from (advice).
    Unicast(A),
}

/// One datagram to send.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Transmit<A> {
    /// Where it goes.
    pub destination: Destination<A>,
    /// The bytes, never more than the configured payload budget.
    pub payload: Vec<u8>,
}
