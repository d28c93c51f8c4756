//! # mrbp-node: one robot's MRBP node, sans-IO, and its wire protocol
//!
//! [`Node`] is the state machine a robot runs (`docs/model.md`, section 5): it finds
//! neighbours from beacons, drops the silent ones, sends one message every message period and
//! recomputes its belief and allocation from every message it receives. Under the paper's
//! rules the message is advice to a random neighbour; under the [`ChainRules`] (section 6)
//! it is advice to one chosen successor or a shared belief, with stages counted from the
//! root, advice that expires, one root and a successor for a lost root. Time
//! ([`Instant`]), randomness (a seed in [`NodeConfig`]), observations and bytes go in;
//! [`Transmit`]s, [`Event`]s and timeouts come out. The problem is seen only through
//! [`mrbp_bp::AllocationModel`].
//!
//! [`wire`] is the datagram format: a fixed header, a postcard payload with sparse quantised
//! distributions inside a byte budget, an optional truncated HMAC-SHA256 tag, and per-sender
//! replay windows.
//!
//! ```
//! use std::sync::Arc;
//! use mrbp_bp::{AllocationModel, Distribution, SparseKernel};
//! use mrbp_node::{Destination, Instant, Node, NodeConfig, RobotId};
//!
//! /// Three states; a robot prefers the state it observes and advises the one to its right.
//! struct Line(SparseKernel);
//! impl AllocationModel for Line {
//!     type Observation = usize;
//!     fn states(&self) -> usize { 3 }
//!     fn local_evidence(&self, at: &usize, _: &[&Distribution], out: &mut [f32]) {
//!         for (x, v) in out.iter_mut().enumerate() { *v = if x == *at { 1.0 } else { 0.1 }; }
//!     }
//!     fn compatibility(&self) -> &SparseKernel { &self.0 }
//! }
//!
//! let psi = SparseKernel::from_rows(3, vec![vec![(1, 1.0)], vec![(2, 1.0)], vec![(2, 1.0)]])?;
//! let model = Arc::new(Line(psi));
//! let config = |seed| NodeConfig { seed, ..NodeConfig::default() };
//! let t0 = Instant::ZERO;
//! let mut a: Node<Line, u32> = Node::new(RobotId(0), config(1), model.clone(), t0)?;
//! let mut b: Node<Line, u32> = Node::new(RobotId(1), config(2), model, t0)?;
//! a.observe(t0, 0);
//! b.observe(t0, 0);
//! assert_eq!(b.allocation(), Some(0));
//!
//! // Beacons make them neighbours; then `a`'s advice moves `b` one state right.
//! let mut now = t0;
//! while b.allocation() == Some(0) {
//!     for (from, to, addr) in [(&mut a, &mut b, 0u32)] {
//!         from.handle_timeout(now);
//!         while let Some(t) = from.poll_transmit(now) {
//!             assert!(t.payload.len() <= 1200);
//!             to.handle_datagram(now, addr, &t.payload);
//!         }
//!     }
//!     b.handle_timeout(now);
//!     while let Some(t) = b.poll_transmit(now) {
//!         if matches!(t.destination, Destination::Broadcast) { a.handle_datagram(now, 1, &t.payload); }
//!     }
//!     now = a.poll_timeout().unwrap().min(b.poll_timeout().unwrap());
//! }
//! assert_eq!(b.allocation(), Some(1));
//! assert_eq!(b.neighbours(), vec![RobotId(0)]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod beacon_loss;
mod config;
mod counters;
mod event;
mod neighbour;
mod node;
pub mod recruit;
mod robot_id;
mod role;
mod rules;
mod time;
mod transmit;
pub mod wire;

#[cfg(feature = "testing")]
pub mod testing;

pub use beacon_loss::BeaconLoss;
pub use config::{ConfigError, NodeConfig, MIN_BUDGET};
pub use counters::{Counters, DropReason};
pub use event::Event;
pub use node::Node;
pub use robot_id::RobotId;
pub use role::Role;
pub use rules::{
    ChainRules, ACKNOWLEDGED_REFRESH, MAX_ACKS, MAX_TIMEOUT_PERIODS, QUIET_REFRESH,
    ROOT_SUCCESSION, TIMEOUT_FALSE_DROP,
};
pub use time::Instant;
pub use transmit::{Destination, Transmit};
