//! # mrbp-cos: the chain-of-sight task
//!
//! The paper's example problem as an [`mrbp_bp::AllocationModel`]: occupancy-grid maps and
//! their file formats, the location lattice, geodesic distance, line of sight, the local
//! evidence `phi = D * G * O` and the compatibility `psi`, chain checks, the minimal chain and
//! the centralised baselines.
//!
//! ```
//! use mrbp_cos::{Cell, GridMap, Point};
//!
//! let map = GridMap::new(10, 5, 0.1, Point::new(0.0, 0.0), vec![false; 50])?;
//! assert_eq!(map.cell_of(Point::new(0.25, 0.05)), Some(Cell::new(2, 0)));
//! # Ok::<(), mrbp_cos::GridError>(())
//! ```

mod grid;

pub use grid::{Cell, GridError, GridMap, Point};
