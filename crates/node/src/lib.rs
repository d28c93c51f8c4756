//! # mrbp-node: one robot's MRBP node, sans-IO
//!
//! (Being built: see the project's issues.) Time, random numbers and bytes go in; datagrams,
//! allocations and timeouts come out.
