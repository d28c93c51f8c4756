//! A robot's place in the chain under the stage rules.

use crate::RobotId;

/// Where a node stands in the chain the team builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Role {
    /// In no chain: no root term, no advice taken, no advice given.
    #[default]
    Free,
    /// Its observation anchors the chain (stage 0): it takes no advice.
    Root,
    /// Recruited by `predecessor`, whose advice alone it follows.
    Recruit {
        /// The robot it takes advice from.
        predecessor: RobotId,
        /// The predecessor's stage plus one.
        stage: u32,
    },
}

impl Role {
    /// The stage the node declares in its messages.
    pub fn stage(self) -> Option<u32> {
        match self {
            Role::Free => None,
            Role::Root => Some(0),
            Role::Recruit { stage, .. } => Some(stage),
        }
    }

    /// The predecessor, for a recruit.
    pub fn predecessor(self) -> Option<RobotId> {
        match self {
            Role::Recruit { predecessor, .. } => Some(predecessor),
            _ => None,
        }
    }
}
