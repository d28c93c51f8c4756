//! The world server, in the role Gazebo plays in the paper: it steps the robots' bodies
//! ([`mrbp_sim::world::World`]) in real time (or `time_scale` times faster), senses for
//! every connected robot process, takes their velocity commands, and in relay mode carries
//! their MRBP datagrams through the scenario's radio ([`mrbp_sim::radio::Radio`]). It
//! measures the run as the simulator does and returns the same summary.
//!
//! Call order: [`WorldServer::bind`], tell the robots [`WorldServer::local_addr`], then
//! [`WorldServer::run`]. The clock starts when every robot has said hello, so that robots
//! loading their model at different speeds all start at sim time 0.

mod clients;
mod outcome;
mod process_fault;
mod server;

use std::net::SocketAddr;
use std::time::Duration;

use mrbp_sim::radio::RadioError;
use mrbp_sim::world::WorldError;
use thiserror::Error;

#[cfg(doc)]
use crate::progress::WorldLine;
use crate::protocol::ControlToken;
use mrbp_sim::Fault;

pub use outcome::{ServerStats, WorldOutcome};
pub use process_fault::{Freeze, ProcessFaultRecord, ProcessFaults};
pub use server::WorldServer;

/// How long the world waits for every robot's hello before it starts with those it has.
pub const START_TIMEOUT: Duration = Duration::from_secs(60);
/// A robot process not heard for this long (wall clock) may be replaced by a new life of it
/// (a hello from another address in a newer epoch: a restart). A silent robot is not taken
/// for dead: its body stands still once its last command has run out, and it goes on when
/// it is heard again (a process that was stopped and continued).
pub const ROBOT_SILENCE: Duration = Duration::from_secs(1);

/// How the world server runs.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldConfig {
    /// The address to listen on (port 0: any free port).
    pub listen: SocketAddr,
    /// Sim seconds per wall second (1: real time).
    pub time_scale: f64,
    /// Sim seconds to run; `None`: the scenario's `duration_s`.
    pub duration_s: Option<f64>,
    /// Whether MRBP datagrams go through the world (`true`, relay mode) or straight between
    /// the robots (`false`, direct mode: the world only does physics).
    pub relay: bool,
    /// The team key: with it, every world datagram is tagged, and only tagged ones are taken.
    pub team_key: Option<[u8; 32]>,
    /// The world's epoch (its datagrams' seal; raise it when the world restarts).
    pub epoch: u32,
    /// The launcher's control token, sent with the shutdown.
    pub control_token: Option<ControlToken>,
    /// Robot processes to stop for a while (announced as [`WorldLine::Freeze`]).
    pub freezes: Vec<Freeze>,
    /// Robot processes to kill and start again (announced as [`WorldLine::Restart`]).
    pub restarts: Vec<Fault>,
    /// Seconds between two frames the run's watcher sees (a live view); `None` records none.
    pub frame_period_s: Option<f64>,
    /// What the robots allocate themselves with (`mrbp` or `cbba`): the report says it.
    pub method: mrbp_sim::trial::Method,
}

/// The world server could not run.
#[derive(Debug, Error)]
pub enum WorldServerError {
    /// The socket could not be bound.
    #[error("cannot bind {addr}: {cause}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        cause: std::io::Error,
    },
    /// The socket failed.
    #[error("socket error while {what}: {cause}")]
    Io {
        /// What the world was doing.
        what: &'static str,
        /// Why.
        cause: std::io::Error,
    },
    /// The time scale is outside [`crate::MIN_TIME_SCALE`]..=[`crate::MAX_TIME_SCALE`].
    #[error("time scale {0} is outside {min}..={max}", min = crate::MIN_TIME_SCALE, max = crate::MAX_TIME_SCALE)]
    TimeScale(f64),
    /// The run length is not a positive number.
    #[error("duration {0} s is not a positive number")]
    Duration(f64),
    /// The scenario's poses or the world's settings were refused.
    #[error("world: {0}")]
    World(#[from] WorldError),
    /// The scenario's radio settings were refused.
    #[error("radio: {0}")]
    Radio(#[from] RadioError),
}
