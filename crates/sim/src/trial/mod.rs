//! The trial runner: a scenario played out in the simulated world.
//!
//! Every robot is a body in the [`World`](crate::world::World), runs its own MRBP
//! [`Node`](mrbp_node::Node) (the code a robot runs
//! over UDP, driven here by the simulated clock) and navigates to its allocation with the
//! wavefront planner and VFH+ ([`Fleet`](crate::nav::Fleet)). Datagrams travel through the
//! [`Radio`](crate::radio::Radio). Faults
//! kill robots; the [`Measurement`] (shared with the network world server) measures the
//! success criteria of docs/model.md, section 9, on the *positions*.
//!
//! One step of `dt`, in this order: faults; radio deliveries due; observations due; node
//! timers and transmissions; allocation events to navigation; navigation and physics; the
//! chain check and the records.

mod belief_log;
mod chain_watch;
mod idle_team;
mod kills;
mod measurement;
mod method;
mod record;
mod report;
mod runner;
mod stuck_spells;
mod victim;

pub use belief_log::{BeliefFrame, Heat};
pub use chain_watch::{ChainWatch, Formation, HOLD_S};
pub use idle_team::{IdleTeam, IDLE_MOVE_M};
pub use kills::{KillSchedule, Victim};
pub use measurement::{Measurement, Records, SAMPLE_PERIOD_S};
pub use method::{BaselinePlan, Method, UnknownMethod};
pub use record::{ChainAt, ChainChange, EventKind, Frame, PoseLog, RunEvent};
pub use report::{Counts, RobotReport, RunMeasures, RunReport, Task};
pub use victim::cut_vertex_victim;

pub use runner::{run_trial, BeliefPick, Progress, TrialError, TrialOptions, TrialOutcome};
pub use stuck_spells::StuckSpells;
