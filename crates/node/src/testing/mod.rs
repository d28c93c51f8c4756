//! Test support (behind the `testing` feature): an in-memory swarm of nodes on a simulated
//! clock with a faulty network, and a toy allocation model to run it on.
//!
//! ```
//! use std::sync::Arc;
//! use std::time::Duration;
//! use mrbp_node::testing::{Corridor, NetworkConfig, Swarm};
//! use mrbp_node::{Instant, NodeConfig};
//!
//! let corridor = Arc::new(Corridor::new(12, 3)?);
//! let configs = (0..4).map(|i| NodeConfig { seed: i, ..NodeConfig::default() }).collect();
//! let mut swarm = Swarm::new(corridor.clone(), configs, NetworkConfig::default())?;
//! for (i, at) in [11, 2, 5, 8].into_iter().enumerate() {
//!     swarm.observe(i, corridor.observe(at, 11));
//! }
//! let formed = swarm.drive_until(Instant::from_micros(60_000_000), |s| {
//!     corridor.is_chain(11, &s.allocations())
//! });
//! assert!(formed.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod corridor;
mod network;
mod swarm;

pub use corridor::{Corridor, CorridorError, CorridorObservation};
pub use network::{NetworkConfig, NetworkStats};
pub use swarm::Swarm;
