//! Datagrams for the node's tests: advice as a peer of a corridor node sends it.

use mrbp_bp::Distribution;
use mrbp_node::wire::{encode, Outgoing, Stamp, TeamKey};
use mrbp_node::RobotId;

/// States of the corridor the tests' nodes run.
pub const STATES: usize = 16;

/// A distribution over [`STATES`] peaked at `at`.
fn peak(at: usize) -> Distribution {
    let mut w = vec![0.01; STATES];
    w[at] = 1.0;
    Distribution::from_weights(w, None)
        .expect("finite weights")
        .0
}

/// Advice to robot 0 stamped `stamp`, peaked at `advised`, sharing a belief peaked at `own`,
/// tagged under `key` when given.
pub fn advice_datagram(stamp: Stamp, advised: usize, own: usize, key: Option<&TeamKey>) -> Vec<u8> {
    let (a, b) = (peak(advised), peak(own));
    let body = Outgoing::Advice {
        recipient: RobotId(0),
        stage: None,
        advice: Some(&a),
        belief: &b,
    };
    encode(stamp, &body, key, 1200).expect("fits").bytes
}
