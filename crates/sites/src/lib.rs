//! # mrbp-sites: task sites, a second allocation problem for MRBP
//!
//! The paper closes by asking for "other allocation scenarios". Here robots staff task sites
//! on a floor, each site needing a given number of robots; a robot's variable is the site it
//! staffs, or none. The local evidence falls with the geodesic distance to a site and with
//! the probability that the neighbours already staff it (the chain-of-sight occupancy term,
//! counted up to the site's need); `psi` says "not the site I take, unless it needs more".
//! It is an [`AllocationModel`](mrbp_bp::AllocationModel) with nothing of chains in it, run
//! by the same node (`mrbp-node`), simulator and harness as chain-of-sight: docs/model.md,
//! section 14.
//!
//! ```
//! use std::sync::Arc;
//! use mrbp_bp::{AllocationModel, Distribution};
//! use mrbp_cos::{floor, ChainOfSight, CosParams, Point};
//! use mrbp_sites::{Site, TaskSites};
//!
//! let floor = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)?;
//! let sites = vec![Site { at: [10.0, 10.0], robots: 2 }, Site { at: [30.0, 10.0], robots: 1 }];
//! let model = TaskSites::new(Arc::new(floor), sites)?;
//! let here = model.observe(Point::new(12.0, 10.0));
//! let mut phi = vec![0.0; model.states()];
//! model.local_evidence(&here, &[], &mut phi);
//! // With nobody else about, the nearest site is the best.
//! assert!(phi[0] > phi[1] && phi[1] > phi[model.idle()]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod model;
mod observation;
mod site;
mod staffing;

pub use model::{SitesError, TaskSites, DISTANCE_DECAY_M, IDLE_EVIDENCE};
pub use observation::SiteObservation;
pub use site::{places, Site, PLACE_SPACING_M, SPARE_PLACES};
pub use staffing::{every_site_staffed, staff, STAFF_RADIUS_M};
