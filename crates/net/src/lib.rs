//! # mrbp-net: MRBP over real UDP
//!
//! In the paper "each robot was controlled by its own process and communicated with other
//! robots through UDP/IP". This crate is that: the same node ([`mrbp_node::Node`]) and
//! navigation ([`mrbp_sim::nav::Navigator`]) as the simulator, driven by a real
//! [`std::net::UdpSocket`] and the wall clock. It is the one room below the binary allowed to
//! read a clock.
//!
//! * [`world`]: the world server (Gazebo's role): bodies, sensing, commands, and in relay
//!   mode the radio between robots; it measures the run as the simulator does.
//! * [`robot`]: one robot process: hello, sensing in, velocity commands and MRBP datagrams out.
//! * [`protocol`]: the versioned, postcard-encoded datagrams between them (message table).
//! * [`progress`]: the world's JSON progress lines, which the launcher reads.
//! * [`read_team_key`]: the team key file (32 bytes or 64 hex digits).
//! * [`Children`]: child processes killed and reaped on drop, for launchers and tests.
//! * [`own_cpu_seconds`], [`resident_set`]: what a process costs, from `/proc`.
//!
//! ```no_run
//! use std::{path::Path, sync::Arc};
//! use mrbp_net::world::{WorldConfig, WorldServer};
//! use mrbp_sim::Scenario;
//!
//! let scenario = Scenario::load(Path::new("scenarios/paper-1.toml"), None)?;
//! let model = Arc::new(scenario.model(None)?);
//! let config = WorldConfig {
//!     listen: "127.0.0.1:0".parse()?,
//!     time_scale: 10.0,
//!     duration_s: Some(60.0),
//!     relay: true,
//!     team_key: None,
//!     epoch: mrbp_net::epoch_now(),
//!     control_token: None,
//!     freezes: Vec::new(),
//!     restarts: Vec::new(),
//!     frame_period_s: None,
//!     method: mrbp_sim::trial::Method::Mrbp,
//! };
//! let server = WorldServer::bind(&scenario, model, config)?;
//! println!("robots: connect to {}", server.local_addr()?);
//! let outcome = server.run(|line| println!("{}", line.to_json()), |_progress| {})?;
//! println!("chain formed at {:?} s", outcome.report.chain_formed_at_s);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod clock;
mod cpu;
mod key;
mod memory;
mod peer;
mod process;
pub mod progress;
pub mod protocol;
pub mod robot;
mod transient;
pub mod world;

pub use clock::{epoch_now, time_scale_ok, SimClock, MAX_TIME_SCALE, MIN_TIME_SCALE};
pub use cpu::{cpu_seconds, own_cpu_seconds};
pub use key::{read_team_key, KeyError};
pub use memory::{resident_set, ResidentSet};
pub use peer::Peer;
pub use process::Children;
