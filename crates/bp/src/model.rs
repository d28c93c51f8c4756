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
    /// and non-negative; they need not be normalised. A function of these alone: a node keeps
    /// what it wrote while neither has changed.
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

    /// Whether this observation makes its robot a root: the anchor from which the team's
    /// structure grows (for chain-of-sight: the robot sees the goal). A root's stage is 0;
    /// the robots it recruits take stages 1, 2, ... (see `mrbp-node`'s chain rules).
    /// Models without roots return `false`.
    fn is_root(&self, _observation: &Self::Observation) -> bool {
        false
    }

    /// Whether `later` gives the local evidence `earlier` gives, whatever the shared beliefs,
    /// as far as can be told at once (`false` when unsure, the default): a node that observes
    /// again what it observed before keeps the evidence it has.
    fn same_evidence(&self, _earlier: &Self::Observation, _later: &Self::Observation) -> bool {
        false
    }

    /// `phi_i` as [`local_evidence`](Self::local_evidence) writes it, without the term that
    /// pins a root to its place (for chain-of-sight: the goal attraction `G`). A recruit that
    /// glimpses the goal, or a root that yields to a better one, uses this.
    fn local_evidence_without_root(
        &self,
        observation: &Self::Observation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        self.local_evidence(observation, shared_beliefs, out);
    }

    /// Whether the robot that observed `observation` stands at `state` (for chain-of-sight:
    /// within half a lattice spacing of the location). A recruit searching for a lost root's
    /// view crosses a location off once it has stood there without becoming a root. Models
    /// that cannot tell say `true`.
    fn stands_at(&self, _observation: &Self::Observation, _state: usize) -> bool {
        true
    }

    /// How good a root a robot allocated to `state` makes: of two roots that hear each other,
    /// the one with the lower rank stays root (for chain-of-sight: the geodesic distance
    /// from the location to the start). Ties go to the lower robot id.
    fn root_rank(&self, _state: usize) -> f32 {
        0.0
    }

    /// What a root with `observation` may be anchored to, in order of preference, when the
    /// structure has several anchors (for chain-of-sight, the goals it sees): two roots
    /// compete (the lower [`root_rank`](Self::root_rank) stays root) only when their anchors
    /// are equal, and a root serves the first of its anchors that no better root serves.
    /// Empty by default: every pair of roots competes.
    fn root_anchors(&self, _observation: &Self::Observation) -> Vec<u32> {
        Vec::new()
    }

    /// The state nearest where the robot that observed `observation` stands (for
    /// chain-of-sight: the lattice location nearest its position), which its beacons declare
    /// so that a chain recruits the robot nearest the place it needs. `None` by default: the
    /// model has no places.
    fn standing_state(&self, _observation: &Self::Observation) -> Option<usize> {
        None
    }

    /// How far a robot standing at each state is from state `to`, one entry per state (for
    /// chain-of-sight: the geodesic distance on the lattice graph, metres). Used only with
    /// [`standing_state`](Self::standing_state); `None` by default (every state as near).
    fn travel_to(&self, _to: usize) -> Option<std::sync::Arc<Vec<f32>>> {
        None
    }

    /// Whether robots allocated to states `a` and `b` are linked (for chain-of-sight: the
    /// locations see each other with the planning margin). A branch of the structure whose
    /// end is linked to a robot of a branch of lower anchor has reached the structure: it
    /// needs no successor. `false` by default.
    fn linked(&self, _a: usize, _b: usize) -> bool {
        false
    }
}
