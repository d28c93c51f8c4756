//! # mrbp-sim: the simulated world of MRBP
//!
//! (Being built: see the project's issues.) Scenarios, bodies that drive and collide,
//! sensors, navigation, the radio medium and the trial runner.
