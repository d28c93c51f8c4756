//! One robot as a process: its MRBP node and its navigation over a UDP socket, on the sim
//! clock the world server gives.
//!
//! The robot says hello to the world until it is welcomed, builds its
//! [`Robot`](mrbp_sim::robot::Robot) (the node and observation builder the simulator runs
//! too), or with `method = cbba` its [`CbbaRobot`](mrbp_sim::cbba_robot::CbbaRobot), at the
//! first sensing, then answers every sensing with a velocity command from its
//! navigator, hands its node an observation every 0.5 s sim, sends what the node transmits (through the world in
//! relay mode, straight to the other robots' sockets in direct mode), and reports its
//! counters. It exits when the world says the run is over, or when the world has been silent
//! for [`WORLD_SILENCE`].

mod allocator;
mod direct_radio;
mod driver;

use std::net::SocketAddr;
use std::time::Duration;

use mrbp_node::ConfigError;
use mrbp_sim::trial::Method;

use crate::protocol::ControlToken;
use thiserror::Error;

pub use driver::run_robot;

/// How long a robot waits for the world's welcome before it gives up.
pub const JOIN_TIMEOUT: Duration = Duration::from_secs(60);
/// How long a running robot waits for any word from the world before it exits, so that no
/// robot outlives its world.
pub const WORLD_SILENCE: Duration = Duration::from_secs(3);

/// Where MRBP datagrams go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RadioMode {
    /// Through the world server, which applies the scenario's radio (range, loss, latency).
    Relay,
    /// Straight to the other robots: a broadcast is one copy to every address of `peers`
    /// (loopback has no broadcast), advice goes to the address a peer's datagrams came from.
    /// The sender applies the scenario's `[radio]` loss, duplication, latency and
    /// reordering (not its range: a sender does not know where its receivers are).
    Direct {
        /// Every robot's well-known address (this robot's own is skipped).
        peers: Vec<SocketAddr>,
    },
}

/// How one robot process runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotConfig {
    /// The robot's id: its index in the scenario's team.
    pub id: u32,
    /// The world server.
    pub world: SocketAddr,
    /// The address to bind (port 0: any free port).
    pub bind: SocketAddr,
    /// Where MRBP datagrams go.
    pub radio: RadioMode,
    /// The team's key; `None` runs without authentication.
    pub team_key: Option<[u8; 32]>,
    /// This run's epoch (raise it on every restart, so peers do not take fresh sequence
    /// numbers for replays, and the world tells this life from the last).
    pub epoch: u32,
    /// The launcher's control token: when given, only a shutdown carrying it is obeyed.
    pub control_token: Option<ControlToken>,
    /// What allocates the robot: its MRBP node, or a CBBA agent (`mrbp` or `cbba`; the
    /// centralised baselines are no robot's own).
    pub method: Method,
}

/// A robot process could not run.
#[derive(Debug, Error)]
pub enum RobotError {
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
        /// What the robot was doing.
        what: &'static str,
        /// Why.
        cause: std::io::Error,
    },
    /// The node refused its configuration.
    #[error("node configuration: {0}")]
    Node(#[from] ConfigError),
    /// The scenario's `[radio]` cannot drive direct mode's medium.
    #[error("radio: {0}")]
    Radio(#[from] mrbp_sim::radio::RadioError),
    /// The id is not one of the scenario's robots.
    #[error("robot id {id} is not in the scenario's team of {robots}")]
    NoSuchRobot {
        /// The id.
        id: u32,
        /// Team size.
        robots: usize,
    },
    /// The method is not one a robot runs for itself, or cannot run here.
    #[error("method {method}: {reason}")]
    Method {
        /// The method.
        method: Method,
        /// Why it cannot run.
        reason: &'static str,
    },
    /// The scenario's task sites cannot be set up on its floor.
    #[error("task sites: {0}")]
    Sites(mrbp_sim::ScenarioError),
    /// CBBA's team has no chain to bid for.
    #[error("CBBA's tasks: {0}")]
    Tasks(#[from] mrbp_cos::AssignmentError),
    /// The world never answered.
    #[error("no welcome from the world at {world} within {waited:?}")]
    NoWelcome {
        /// The world's address.
        world: SocketAddr,
        /// How long the robot waited.
        waited: Duration,
    },
    /// The world went silent during the run.
    #[error("the world at {world} has been silent for {silent:?}")]
    WorldSilent {
        /// The world's address.
        world: SocketAddr,
        /// How long.
        silent: Duration,
    },
}
