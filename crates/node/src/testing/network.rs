//! The in-memory network of the swarm harness: seeded loss, duplication, delay and jitter.

use std::time::Duration;

/// How the simulated network treats each datagram, independently per recipient.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkConfig {
    /// Probability that a datagram is lost.
    pub loss: f64,
    /// Probability that a delivered datagram arrives twice.
    pub duplicate: f64,
    /// Fixed delay of every datagram.
    pub latency: Duration,
    /// Extra delay drawn uniformly from `[0, jitter]`; datagrams overtake each other when it
    /// exceeds the gap between them.
    pub jitter: Duration,
    /// Seed of the network's generator.
    pub seed: u64,
}

impl Default for NetworkConfig {
    /// A perfect network with 1 ms latency.
    fn default() -> Self {
        Self {
            loss: 0.0,
            duplicate: 0.0,
            latency: Duration::from_millis(1),
            jitter: Duration::ZERO,
            seed: 0,
        }
    }
}

/// What the network did with the datagrams it was given.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NetworkStats {
    /// Copies handed to the network (one per recipient).
    pub sent: u64,
    /// Copies lost.
    pub lost: u64,
    /// Copies cut off by a partition or addressed to a stopped node.
    pub cut: u64,
    /// Extra copies made by duplication.
    pub duplicated: u64,
    /// Copies delivered.
    pub delivered: u64,
}
