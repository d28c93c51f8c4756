//! A task site: a place on the floor and how many robots it needs, and the lattice locations
//! its robots stand on.

use mrbp_cos::{ChainOfSight, LocationId, Point};
use serde::{Deserialize, Serialize};

/// One task site, as a scenario's `[[site]]` table gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Where it is, `[x, y]` metres.
    pub at: [f64; 2],
    /// How many robots it needs (at least one).
    pub robots: u32,
}

impl Site {
    /// The site's place.
    pub fn point(&self) -> Point {
        Point::new(self.at[0], self.at[1])
    }
}

/// Robots standing at one site keep at least this far apart, centre to centre, metres:
/// two robot diameters, so that a third can drive between them.
pub const PLACE_SPACING_M: f64 = 0.8;

/// Places beyond what a site needs, for when a body (a dead robot) stands on one.
pub const SPARE_PLACES: usize = 2;

/// The lattice locations a site's robots stand on: the nearest to the site first, each at
/// least [`PLACE_SPACING_M`] from the others, in sight of the site, close enough to staff it
/// (within [`STAFF_RADIUS_M`](crate::STAFF_RADIUS_M) less a robot's radius and a margin) and
/// reachable from the start; `site.robots` of them and up to [`SPARE_PLACES`] more. `None`
/// when there are fewer than `site.robots`.
pub fn places(model: &ChainOfSight, site: &Site) -> Option<Vec<LocationId>> {
    let p = site.point();
    let reachable = model.start_distance();
    let mut near: Vec<(f64, LocationId)> = model
        .lattice()
        .ids()
        .filter(|id| reachable[id.index()].is_finite())
        .map(|id| (model.lattice().point(id).distance(p), id))
        .filter(|&(d, _)| d <= PLACE_RADIUS_M)
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut chosen: Vec<LocationId> = Vec::new();
    for (_, id) in near {
        if chosen.len() == site.robots as usize + SPARE_PLACES {
            break;
        }
        let q = model.lattice().point(id);
        let apart = chosen
            .iter()
            .all(|&c| model.lattice().point(c).distance(q) >= PLACE_SPACING_M);
        if apart && model.sees(p, q) {
            chosen.push(id);
        }
    }
    (chosen.len() >= site.robots as usize).then_some(chosen)
}

/// How far from its site a place may be: a robot parked within its navigator's arrival
/// tolerance of it still staffs the site.
const PLACE_RADIUS_M: f64 = crate::STAFF_RADIUS_M - 0.5;
