//! # mrbp-sim: the simulated world of MRBP
//!
//! Scenarios, bodies that drive and collide, sensors, navigation, the radio medium and the
//! trial runner.

pub mod nav;
pub mod radio;
pub mod world;
