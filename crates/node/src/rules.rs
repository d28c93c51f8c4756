//! The chain rules: how a node turns the paper's broadcast advice into a chain that holds.
//!
//! The paper's MRBP sends every neighbour the same advice, "be one stage toward the start
//! from me", and multiplies all advice it receives. Robots at the same stage then advise each
//! other onward and the chain dissolves (the paper's own open issues: recipient-specific
//! advice, feedback on advice). Each rule here is one answer, and each can be switched on
//! alone; [`ChainRules::PAPER`] has them all off, [`ChainRules::TUNED`] is the combination
//! the project measured best.

use std::time::Duration;

/// Which chain rules a node follows. Every rule is local: a robot decides from its own
/// observation and the messages it hears.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChainRules {
    /// Advice to one successor: a robot sends real advice only to the neighbour it chose as
    /// its successor (the one whose shared belief puts most mass where the advice points,
    /// kept until another has twice as much); every other message only shares its belief.
    pub successor: bool,
    /// With `successor`: every other message period goes to a random neighbour other than
    /// the successor (a share, so that everyone learns the sender's belief for occupancy);
    /// off, every message goes to the successor.
    pub alternate: bool,
    /// Advice not refreshed for this long is dropped, as if never received (`None`: advice
    /// is kept until its sender is dropped).
    pub advice_expiry: Option<Duration>,
    /// Stages: a robot whose observation makes it a root has stage 0; a robot that takes
    /// advice from a staged predecessor has the predecessor's stage plus one, and uses only
    /// that predecessor's advice (advice from its own stage or beyond is ignored); a robot in
    /// no chain advises nobody, and successors are chosen only among robots of no stage or
    /// of the next stage. Stages travel in every advice message.
    pub stages: bool,
    /// With `stages`: a recruit that glimpses the goal stays a recruit, and its evidence
    /// drops the root term (it is not pinned where it glimpsed the goal).
    pub recruits_keep_stage: bool,
    /// With `stages`: of two roots that hear each other, the one with the worse rank (for
    /// chain-of-sight, farther from the start) stops being a root.
    pub single_root: bool,
    /// With `stages`: a root's recruit that loses its root takes the root's place: it keeps
    /// the root's last shared belief as advice (for chain-of-sight, the place from which the
    /// goal was seen) until it becomes a root or is recruited again, for at most
    /// [`ROOT_SUCCESSION`], and searches it: one place at a time, each place it stood at
    /// without becoming a root crossed off (the root's body may stand on the best one).
    /// Without it, nobody else knows where the goal is.
    pub root_succession: bool,
    /// A node advises from where it stands as much as from what it believes: half its advice
    /// is the compatibility row of its allocation, so that the locations it recommends most
    /// link to the location it holds, and half the paper's advice (the rows of every location
    /// weighted by its cavity belief), so that a recipient that cannot stand on the row's
    /// places (a body stands there) still has others.
    pub advise_from_allocation: bool,
    /// With `stages`: a robot of another anchor's chain is no candidate successor (beacons
    /// declare the anchor of the sender's chain: a root's own, a recruit's predecessor's).
    /// Without it, two goals' chains that need the same place near the start advise the same
    /// recruit, and the one it does not follow waits on it for ever instead of recruiting a
    /// free robot. With one anchor (one goal) it changes nothing.
    pub anchored_successor: bool,
    /// With `successor`: beacons declare the successor the sender advises, and a recruit
    /// keeps the advice it holds from a neighbour fresh (its expiry restarted) while that
    /// neighbour's beacons name it as successor and declare the allocation it advised from.
    /// Without it a successor advised every other second, whose two advice messages in a row
    /// are lost, loses its advice and its stage, and the chain behind it comes apart.
    pub committed_advice: bool,
    /// A neighbour's timeout adapts to the loss of its beacons as this node measures it (the
    /// gaps between the beacons it hears): long enough that a live neighbour's beacons are all
    /// lost within it less than once in [`TIMEOUT_FALSE_DROP`]'s inverse, never shorter than
    /// the configured timeout, never longer than [`MAX_TIMEOUT_PERIODS`] beacon periods. On a
    /// clean radio it is the configured timeout, so that a dead robot is noticed as quickly.
    pub adaptive_timeout: bool,
    /// With `successor`: beacons declare the state the sender stands at (the model's
    /// [`standing_state`](mrbp_bp::AllocationModel::standing_state)), and a robot advises
    /// the candidate that the best assignment of the candidates to the places the chain still
    /// needs gives the next place ([`recruit`](crate::recruit)), rather than the one whose
    /// belief already leans there (at the start nobody's does, and a successor drawn at
    /// random drove 25 m past a free robot 3 m away).
    pub nearest_successor: bool,
    /// With `stages` and `committed_advice`: a free robot that hears a chain whose farthest
    /// member it hears advises a successor it does not hear drives toward that member's
    /// place (the driver adds the pull to its evidence:
    /// [`Node::chain_beyond_range`](crate::Node::chain_beyond_range)), until it is in range
    /// of the chain's end and is recruited.
    pub rally: bool,
    /// A message whose recipient was last sent the same belief (and advice, or a share, as
    /// now) is withheld, unless the node has sent nothing for
    /// [`QUIET_REFRESH`]: a settled team, whose beliefs do not change, says so once every
    /// few seconds instead of every second. With `committed_advice`, beacons keep the
    /// successor's advice fresh meanwhile.
    pub quiet_when_settled: bool,
    /// With `stages` and anchors: a chain whose end's allocation links (the model's
    /// [`linked`](mrbp_bp::AllocationModel::linked)) to the allocation of a robot in the
    /// chain of a lower anchor has joined that chain, which reaches the start for both: its
    /// end needs no successor. The chain of the lowest anchor always grows to the start, so
    /// two chains never end on each other. Without it every goal's chain grew its own way to
    /// the start, and a team that spans the tree of several goals only when they share a
    /// trunk ran out of robots.
    pub join_lower_anchor: bool,
    /// With `quiet_when_settled`: beacons acknowledge the last message each neighbour sent
    /// that the sender still holds (not dropped with its sender, not expired advice), and a
    /// message is withheld only while its recipient acknowledges one that said the same: the same allocation, stage, and advice or share (rather than the very
    /// same belief, which changes with every step a robot drives). Unacknowledged, it is
    /// sent again at the next message period, so a lost message costs one period, not
    /// [`QUIET_REFRESH`].
    pub acknowledged_quiet: bool,
}

/// The longest a node with `acknowledged_quiet` goes without sending a message. Nothing it
/// says is lost unnoticed (an unacknowledged message is sent again at the next period); the
/// refresh bounds how stale a recipient's copy of a settled belief can grow, which the
/// acknowledgement does not see (the same allocation, a changed shape). 4 s gave a settled
/// paper trial 380 kB on the radio, 8 s 250 kB, 30 s 170 kB, with the same successes.
pub const ACKNOWLEDGED_REFRESH: Duration = Duration::from_secs(30);

/// The most acknowledgements one beacon carries (the latest first): a robot among hundreds
/// keeps its beacons small.
pub const MAX_ACKS: usize = 8;

/// The longest a node with `quiet_when_settled` goes without sending a message: shorter
/// than the tuned advice expiry, so that a successor whose predecessor's beacons are all
/// lost still hears its advice again before it runs out.
pub const QUIET_REFRESH: Duration = Duration::from_secs(4);

/// The chance, per timeout, that a live neighbour is dropped because every beacon it sent
/// in the timeout was lost, that an adaptive timeout aims for.
pub const TIMEOUT_FALSE_DROP: f32 = 1e-4;

/// The longest adaptive timeout, in beacon periods.
pub const MAX_TIMEOUT_PERIODS: u32 = 16;

/// How long a successor follows a lost root's last belief.
pub const ROOT_SUCCESSION: Duration = Duration::from_secs(120);

impl ChainRules {
    /// The paper's MRBP: no rule.
    pub const PAPER: ChainRules = ChainRules {
        successor: false,
        alternate: false,
        advice_expiry: None,
        stages: false,
        recruits_keep_stage: false,
        single_root: false,
        root_succession: false,
        advise_from_allocation: false,
        anchored_successor: false,
        committed_advice: false,
        adaptive_timeout: false,
        nearest_successor: false,
        rally: false,
        quiet_when_settled: false,
        join_lower_anchor: false,
        acknowledged_quiet: false,
    };

    /// Every rule on, advice expiring after 5 s (3 s lost the chain under 30% loss whenever two messages in a row were lost).
    pub const TUNED: ChainRules = ChainRules {
        successor: true,
        alternate: true,
        advice_expiry: Some(Duration::from_secs(5)),
        stages: true,
        recruits_keep_stage: true,
        single_root: true,
        root_succession: true,
        advise_from_allocation: true,
        anchored_successor: true,
        committed_advice: true,
        adaptive_timeout: true,
        nearest_successor: true,
        rally: true,
        quiet_when_settled: true,
        join_lower_anchor: true,
        acknowledged_quiet: true,
    };
}

impl Default for ChainRules {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Stages beyond this are refused: a chain longer than this many robots is a stage counting
/// up around a loop of stale advice, not a chain.
pub(crate) const MAX_STAGE: u32 = 1024;
