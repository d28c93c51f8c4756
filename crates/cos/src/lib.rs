//! # mrbp-cos: the chain-of-sight task
//!
//! The paper's example problem as an [`mrbp_bp::AllocationModel`]: occupancy-grid maps,
//! their file formats and realistic floors generated from a seed ([`generate_floor`]), the
//! location lattice, geodesic distance, line of sight, the local
//! evidence `phi = D * G * O` and the compatibility `psi`, chain checks, the minimal chain and
//! the centralised baselines.
//!
//! ```
//! use mrbp_cos::{Cell, DistanceField, FreeSpace, GridMap, Point};
//!
//! let map = GridMap::new(10, 5, 0.1, Point::new(0.0, 0.0), vec![false; 50])?;
//! assert_eq!(map.cell_of(Point::new(0.25, 0.05)), Some(Cell::new(2, 0)));
//! let free = FreeSpace::inflate(&map, 0.05);
//! let field = DistanceField::from_cell(&free, Cell::new(1, 2));
//! assert!((field.distance(Cell::new(4, 2)) - 0.3).abs() < 1e-6);
//! # Ok::<(), mrbp_cos::GridError>(())
//! ```

mod baseline;
mod bucket_queue;
mod chain;
mod clearance;
mod distance_field;
mod exploration;
mod floor;
mod floorplan;
mod format;
mod free_space;
mod goals_in_view;
mod grid;
mod lattice;
mod lattice_geodesic;
mod link_hops;
mod minimal_chain;
mod model;
mod observation;
mod painter;
mod params;
mod psi;
mod psi_cache;
mod rally;
mod root_place;
mod search_cells;
mod travel_memo;
mod visibility;
mod wall_cost;

pub use baseline::{
    assign_greedily, assign_optimally, chain_the_team_spans, greedy_assignment, optimal_assignment,
    Assignment, AssignmentError,
};
pub use chain::{chain, cut_vertices};
pub use clearance::Clearance;
pub use distance_field::{DistanceField, SearchBound, SearchGrid};
pub use exploration::{Exploration, EXPLORED_FACTOR};
pub use floor::{floor, FLOOR_HEIGHT, FLOOR_RESOLUTION, FLOOR_WIDTH};
pub use floorplan::{generate_floor, FloorKind, FloorSpec, FloorSpecError};
pub use format::{
    load_bitmap, load_map, load_movingai, load_ros, parse_movingai, parse_ros, save_ros,
    save_ros_as, MapError, RosImage, MAX_IMAGE_SIDE,
};
pub use free_space::FreeSpace;
pub use goals_in_view::GoalsInView;
pub use grid::{Cell, GridError, GridMap, Point, EIGHT_NEIGHBOURS};
pub use lattice::{Lattice, LocationId};
pub use lattice_geodesic::LatticeGraph;
pub use minimal_chain::{minimal_chain, minimal_chain_with_margin};
pub use model::{ChainOfSight, CosError, PsiSource};
pub use observation::{CosObservation, EvidenceParts};
pub use params::{CosParams, OccupancyRule, PsiRule, PsiTarget};
pub use psi::{build_psi, PSI_VERSION};
pub use psi_cache::cache_key;
pub use rally::{rally_factor, RALLY_FLOOR, RALLY_SIGMA_M};
pub use root_place::{OTHER_PLACES, ROOT_PLACE_REACH_M};
pub use visibility::{sees, sees_fixed_with_margin, sees_with_margin, segment_is_free, walk};
pub use wall_cost::{WallCost, WallCostParams};
