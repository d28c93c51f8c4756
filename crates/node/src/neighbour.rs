//! What a node keeps about one neighbour.

use mrbp_bp::Distribution;

use crate::{BeaconLoss, Instant, RobotId};

/// One entry of the neighbour table: where the robot is reached, when it was last heard, and
/// the last advice and shared belief it sent.
#[derive(Debug, Clone)]
pub(crate) struct Neighbour<A> {
    /// The driver's address its last datagram came from.
    pub address: A,
    /// When it was last heard, by beacon or advice.
    pub last_heard: Instant,
    /// When it is dropped unless heard again: `last_heard` plus its timeout.
    pub deadline: Instant,
    /// How many of its beacons are lost, for an adaptive timeout.
    pub beacons: BeaconLoss,
    /// Its last advice to this node `m_ji`, already mixed with the uniform floor.
    pub advice: Option<Distribution>,
    /// When that advice arrived, or when its sender last declared that it still stands
    /// (committed advice).
    pub advice_at: Instant,
    /// The sender's allocation when it sent that advice: its beacons keep the advice fresh
    /// only while they declare this allocation.
    pub advised_from: Option<usize>,
    /// The last belief it shared about itself `b_j`.
    pub belief: Option<Distribution>,
    /// The argmax of that belief: where it allocates itself. Kept (it is derivable) so that
    /// the root election at every belief update costs no argmax over every state.
    pub allocation: Option<usize>,
    /// The stage it declared in its last message.
    pub stage: Option<u32>,
    /// The anchor of its chain, as its last beacon declared it.
    pub anchor: Option<u32>,
    /// The successor it advises, as its last beacon declared it.
    pub successor: Option<RobotId>,
    /// The state it stands at, as its last beacon declared it.
    pub at: Option<usize>,
    /// What this node last sent it: the version of the belief, and whether with advice.
    pub told: Option<(u64, bool)>,
}

impl<A> Neighbour<A> {
    /// A neighbour just heard from, with nothing received yet.
    pub fn new(address: A, now: Instant, deadline: Instant) -> Self {
        Self {
            address,
            last_heard: now,
            deadline,
            beacons: BeaconLoss::default(),
            advice: None,
            advice_at: now,
            advised_from: None,
            belief: None,
            allocation: None,
            stage: None,
            anchor: None,
            successor: None,
            at: None,
            told: None,
        }
    }
}
