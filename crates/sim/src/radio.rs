//! The radio medium that carries the nodes' datagrams between robots.
//!
//! [`Radio`] takes opaque datagrams from a robot (by index), decides at send time who will
//! hear each copy (range, partitions, dead robots, loss) and when (latency, jitter, reorder
//! delay, fault delay), and hands them out in a deterministic order: by delivery time, then
//! by the order they were queued. Time is integer microseconds, so nothing drifts. Every
//! random choice draws from one seeded ChaCha generator, so a seed reproduces the traffic.
//!
//! ```
//! use mrbp_cos::Point;
//! use mrbp_sim::radio::{Destination, Radio, RadioConfig};
//!
//! let mut radio = Radio::new(RadioConfig::default(), 3, 7)?;
//! let at = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(2.0, 0.0)];
//! radio.send(0, 0, Destination::Broadcast, b"hello".to_vec(), &at)?;
//! let first = radio.poll(1_000_000).expect("delivered within a second");
//! assert_eq!((first.from, first.to, &first.payload[..]), (0, 1, &b"hello"[..]));
//! # Ok::<(), mrbp_sim::radio::RadioError>(())
//! ```

mod config;
mod counters;
mod fault;
mod medium;

pub use config::{RadioConfig, RadioError};
pub use counters::RadioCounters;
pub use fault::RadioFault;
pub use medium::{Delivery, Destination, Radio};
