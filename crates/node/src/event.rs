//! What the node tells its driver happened.

use crate::{RobotId, Role};

/// Something a driver or a user may act on, from [`Node::poll_event`](crate::Node::poll_event).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// The argmax of the belief moved: hand `to` to navigation.
    AllocationChanged {
        /// The previous allocation, `None` for the first.
        from: Option<usize>,
        /// The new allocation (a state of the model).
        to: usize,
    },
    /// A robot was heard for the first time (or again, after it was dropped).
    NeighbourUp(RobotId),
    /// A robot was not heard for the neighbour timeout and was dropped with its message and
    /// shared belief.
    NeighbourDown(RobotId),
    /// A belief or an advice message came out zero everywhere and fell back to uniform.
    DegenerateUpdate,
    /// Under the stage rules, the node's place in the chain changed (it became a root, was
    /// recruited by another predecessor or at another stage, or fell free).
    RoleChanged {
        /// The role before.
        from: Role,
        /// The role now.
        to: Role,
    },
}
