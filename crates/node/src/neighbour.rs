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
    /// What this node last sent it, and in which datagram.
    pub told: Option<Told>,
    /// What the last message of this node that it acknowledged said.
    pub acked: Option<Said>,
    /// The sequence number of the last message it addressed to this node, and when that
    /// arrived: what this node's beacons acknowledge.
    pub last_message: Option<(u64, Instant)>,
}

/// What a message said, as far as the quiet rules compare messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Said {
    /// The version of the sender's belief.
    pub version: u64,
    /// The sender's allocation.
    pub allocation: Option<usize>,
    /// The sender's stage.
    pub stage: Option<u32>,
    /// Whether it advised (else it shared).
    pub advised: bool,
}

impl Said {
    /// Whether a recipient told `self` has heard what a message saying `now` would tell it:
    /// the same belief version the same way, or (`by_role`) the same stage and kind, and for
    /// a robot in a chain the same allocation. A free robot's belief is its spread evidence,
    /// whose argmax follows it as it drives: where it believes it stands weighs little in
    /// anyone's occupancy, and repeating it would cost a message a period.
    pub fn covers(&self, now: &Said, by_role: bool) -> bool {
        if (self.stage, self.advised) != (now.stage, now.advised) {
            return false;
        }
        if !by_role {
            return self.version == now.version;
        }
        now.stage.is_none() || self.allocation == now.allocation
    }
}

/// A message sent: what it said and the sequence number of its datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Told {
    pub said: Said,
    pub sequence: u64,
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
            acked: None,
            last_message: None,
        }
    }
}
