//! The physical world: bodies that drive and collide, and their sensors.
//!
//! [`World`] holds the robots' discs on a [`mrbp_cos::GridMap`] and steps them at a fixed
//! `dt`: each takes a [`VelocityCommand`], clamped to its speed and acceleration limits, and
//! drives its unicycle arc by conservative advancement, so that no disc ever comes closer
//! than its radius to an occupied cell or closer than two radii to another disc. Sensors: a
//! laser ([`LaserScan`], grid traversal that skips empty space ([`RayCaster`]) against the map,
//! and the other discs analytically), goal sensing
//! by line of sight, and the pose itself (perfect localisation).
//!
//! ```
//! use mrbp_cos::{GridMap, Point};
//! use mrbp_sim::world::{Pose, VelocityCommand, World, WorldConfig};
//!
//! let map = GridMap::new(40, 40, 0.1, Point::new(0.0, 0.0), vec![false; 1600])?;
//! let mut world = World::new(map, WorldConfig::default(), &[Pose::new(1.0, 2.0, 0.0)])?;
//! for _ in 0..100 {
//!     world.step(&[VelocityCommand::new(0.5, 0.0)]);
//! }
//! assert!(world.pose(0).x > 3.0 && world.pose(0).x <= 3.8, "{:?}", world.pose(0));
//! assert!(world.sees(0, Point::new(3.5, 3.5)));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod advance;
mod body;
mod clearance;
mod config;
mod error;
mod grid_walk;
mod laser;
mod physics;
mod pose;
mod ray_caster;

pub use advance::Blocker;
pub use clearance::clearance;
pub use config::{LaserConfig, WorldConfig};
pub use error::WorldError;
pub use grid_walk::first_occupied;
pub use laser::{LaserScan, SweepCache};
pub use physics::{Collision, StepReport, World};
pub use pose::{wrap_angle, Pose, VelocityCommand};
pub use ray_caster::RayCaster;
