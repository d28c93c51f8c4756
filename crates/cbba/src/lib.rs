//! The consensus-based bundle algorithm (CBBA; Choi, Brunet and How, "Consensus-Based
//! Decentralized Auctions for Robust Task Allocation", IEEE T-RO 2009): the market-based
//! distributed allocation that MRBP is compared with.
//!
//! Each [`Agent`] bids on tasks from its own scores (the bundle phase), broadcasts its
//! claims in a [`Bulletin`], and merges its neighbours' bulletins by the published decision
//! rule ([`consensus::decide`]; the consensus phase). With capacity 1 (a robot stands at
//! one place) it is the consensus-based auction the paper calls CBAA. The agent is sans-IO,
//! as MRBP's node is: the simulator's radio and a UDP socket drive the same code. An agent
//! whose news of a winner is older than [`AgentConfig::lost_after`] takes it for lost and
//! bids on its tasks again, so the auction re-runs when a robot dies.
//!
//! ```
//! use mrbp_cbba::{Agent, AgentConfig, Event};
//!
//! // Two agents, two tasks; agent 0 is better at task 1, agent 1 at task 0.
//! let config = AgentConfig::default();
//! let mut a = Agent::new(0, 2, 2, config.clone(), 0)?;
//! let mut b = Agent::new(1, 2, 2, config, 0)?;
//! a.set_scores(&[Some(1.0), Some(3.0)]);
//! b.set_scores(&[Some(2.0), Some(1.0)]);
//! // One exchange of bulletins each way settles it.
//! let from_a = a.poll_transmit(0).expect("a first bulletin is due at once");
//! let from_b = b.poll_transmit(0).expect("a first bulletin is due at once");
//! b.handle_datagram(1_000, 0, &from_a)?;
//! a.handle_datagram(1_000, 1, &from_b)?;
//! assert_eq!(a.bundle(), &[1]);
//! assert_eq!(b.bundle(), &[0]);
//! assert_eq!(a.poll_event(), Some(Event::Assigned(Some(1))));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod consensus;

mod agent;
mod agreement;
mod bulletin;

pub use agent::{Agent, AgentConfig, AgentConfigError, AgentCounters, Event};
pub use agreement::conflict_free;
pub use bulletin::{Bulletin, BulletinError, MAGIC, VERSION};
pub use consensus::Claim;
