//! Navigation: a route planner over a wall cost, a DWB-style local controller, recoveries and
//! giving way; the paper's wavefront planner and VFH+ local avoidance as the faithful option.
//!
//! A [`Route`] is the distance field from a target over inflated free space, weighed by the
//! [`mrbp_cos::WallCost`] of a [`NavSpace`] or plain geodesic (planned once per target,
//! shared, and kept in a [`RouteCache`]); a [`Navigator`] steers toward a lookahead point
//! down that field, lets [`Dwb`] (or [`Vfh`]) choose the command from the laser scan, stops
//! on arrival, tries a [`Recovery`] when it makes no progress, and reports [`NavEvent`]s. A [`Fleet`] runs every robot's navigator against a
//! [`crate::world::World`], and passes a stuck robot's route to the robots near it, so that
//! one parked in its way gives way ([`Navigator::give_way`]).
//!
//! ```
//! use mrbp_cos::{FreeSpace, GridMap, Point};
//! use mrbp_sim::nav::{Fleet, NavConfig, NavEvent};
//! use mrbp_sim::world::{Pose, World, WorldConfig};
//! use std::sync::Arc;
//!
//! let map = GridMap::new(60, 40, 0.1, Point::new(0.0, 0.0), vec![false; 2400])?;
//! let free = Arc::new(FreeSpace::inflate(&map, 0.25));
//! let mut world = World::new(map, WorldConfig::default(), &[Pose::new(1.0, 2.0, 0.0)])?;
//! let mut fleet = Fleet::new(&world, free, NavConfig::default());
//! fleet.set_target(0, Some(Point::new(4.5, 2.5)), world.time());
//! let mut arrived = false;
//! for _ in 0..400 {
//!     arrived |= fleet.step(&mut world).events.contains(&(0, NavEvent::Arrived));
//! }
//! assert!(arrived && world.pose(0).position().distance(Point::new(4.5, 2.5)) < 0.2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dwb;
mod fleet;
mod nav_space;
mod navigator;
mod recovery;
mod robots_seen;
mod route;
mod route_cache;
mod vfh;

pub use dwb::{Dwb, DwbConfig, DwbInputs};
pub use fleet::{Fleet, FleetStep};
pub use nav_space::NavSpace;
pub use navigator::{LocalController, NavConfig, NavEvent, Navigator};
pub use recovery::{Recovery, WAIT_S};
pub use robots_seen::{robots_seen, robots_seen_reusing, SeenCache};
pub use route::Route;
pub use route_cache::RouteCache;
pub use vfh::{Vfh, VfhConfig};
