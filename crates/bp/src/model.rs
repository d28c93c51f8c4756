//! The interface between an allocation problem and the robots that solve it by MRBP.

use crate::{Distribution, SparseKernel};

/// An allocation problem as MRBP sees it: a set of states (tasks, locations), a robot's local
/// evidence `phi_i(x_i, y_i)` from its observation `y_i` and its neighbours' shared beliefs
/// (paper Eq. 3 and 4), and the compatibility `psi(x_j, x_i)` between the states of two
/// robots (a sparse kernel, the same for every pair).
///
/// The robot node is generic over this trait and knows nothing else of the problem;
/// chain-of-sight is one implementation, another allocation problem is another.
pub trait AllocationModel {
    /// What one robot perceives (for chain-of-sight: its pose, whether it sees the goal,
    /// which locations its laser finds blocked).
    type Observation;

    /// Number of states every robot's variable ranges over.
    fn states(&self) -> usize;

    /// Writes `phi_i(x)` for every state into `out` (length [`states`](Self::states)), from
    /// the robot's observation and the last shared belief of each neighbour. Values are finite
    /// and non-negative; they need not be normalised.
    fn local_evidence(
        &self,
        observation: &Self::Observation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    );

    /// The compatibility kernel `psi(x_j, x_i)`: row `x_j` (the sender's state) lists the
    /// recipient states it recommends.
    fn compatibility(&self) -> &SparseKernel;

    /// The states a degenerate (all-zero) update may fall back to; `None` means all.
    fn allowed(&self) -> Option<&[bool]> {
        None
    }
}
