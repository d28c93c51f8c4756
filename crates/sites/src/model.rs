//! The task-site problem as an [`AllocationModel`]: a robot's state is the site it staffs,
//! or none (docs/model.md, section 14).

use std::sync::Arc;

use mrbp_bp::{AllocationModel, Distribution, KernelError, SparseKernel};
use mrbp_cos::{ChainOfSight, LocationId, Point};
use thiserror::Error;

use crate::{places, Site, SiteObservation};

/// Metres over which the distance factor falls by `e`. Measured on thirty trials of ten
/// generated floors (docs/model.md, section 14): 8 m staffed as many as 20 m and 50 m, 5%
/// sooner and with 13% less driving; 4 m left far sites unstaffed.
pub const DISTANCE_DECAY_M: f32 = 8.0;
/// The evidence for staffing no site: below any reachable site's (a site 100 m away has
/// `exp(-12.5) = 3.7e-6`), above a site whose robots are all there (0 under the claim rule).
pub const IDLE_EVIDENCE: f32 = 1e-6;

/// The task sites could not be set up.
#[derive(Debug, Error)]
pub enum SitesError {
    /// No site was given.
    #[error("no site: give at least one [[site]]")]
    NoSites,
    /// A site needs no robot.
    #[error("site {site}: `robots` must be at least 1")]
    NoRobots {
        /// The site's index.
        site: usize,
    },
    /// The floor has too few locations near a site for its robots.
    #[error("site {site} at ({x}, {y}): fewer than {robots} reachable places {spacing} m apart within a metre of it")]
    NoRoom {
        /// The site's index.
        site: usize,
        /// Its x, metres.
        x: f64,
        /// Its y, metres.
        y: f64,
        /// The robots it needs.
        robots: u32,
        /// The spacing between robots' places.
        spacing: f64,
    },
    /// The compatibility could not be stored.
    #[error("psi: {0}")]
    Kernel(#[from] KernelError),
}

/// Robots staffing task sites on a floor: state `s < sites` is "I staff site `s`", the last
/// state is "I staff none".
#[derive(Debug, Clone)]
pub struct TaskSites {
    geometry: Arc<ChainOfSight>,
    sites: Vec<Site>,
    places: Vec<Vec<LocationId>>,
    psi: SparseKernel,
}

impl TaskSites {
    /// The sites on `geometry`'s floor (its lattice, free space and geodesics; its start and
    /// goals play no part).
    pub fn new(geometry: Arc<ChainOfSight>, sites: Vec<Site>) -> Result<Self, SitesError> {
        if sites.is_empty() {
            return Err(SitesError::NoSites);
        }
        let mut all_places = Vec::with_capacity(sites.len());
        for (i, site) in sites.iter().enumerate() {
            if site.robots == 0 {
                return Err(SitesError::NoRobots { site: i });
            }
            let s = places(&geometry, site).ok_or(SitesError::NoRoom {
                site: i,
                x: site.at[0],
                y: site.at[1],
                robots: site.robots,
                spacing: crate::PLACE_SPACING_M,
            })?;
            all_places.push(s);
        }
        let psi = compatibility(&sites)?;
        Ok(Self {
            geometry,
            sites,
            places: all_places,
            psi,
        })
    }

    /// The sites, in the scenario's order.
    pub fn sites(&self) -> &[Site] {
        &self.sites
    }

    /// The state "I staff no site".
    pub fn idle(&self) -> usize {
        self.sites.len()
    }

    /// The floor's geometry.
    pub fn geometry(&self) -> &Arc<ChainOfSight> {
        &self.geometry
    }

    /// The places site `site`'s robots stand on, nearest the site first: as many as it
    /// needs, then the spares.
    pub fn places(&self, site: usize) -> &[LocationId] {
        &self.places[site]
    }

    /// Every site's places without the spares, site by site: the tasks of the auction and
    /// the baselines.
    pub fn staffing_places(&self) -> Vec<LocationId> {
        (self.places.iter().zip(&self.sites))
            .flat_map(|(places, site)| &places[..site.robots as usize])
            .copied()
            .collect()
    }

    /// A robot's observation at `position`: geodesic metres to every site's first place.
    pub fn observe(&self, position: Point) -> SiteObservation {
        let g = &self.geometry;
        let d = g
            .lattice_graph()
            .from_point(g.lattice(), g.free_space(), position);
        SiteObservation::new(self.places.iter().map(|s| d[s[0].index()]).collect())
    }

    /// Where robot `me` stands at site `site`, among `others`, the robots it knows to staff
    /// it too: the free place of its rank by id, so that robots of one site spread over its
    /// places without a word about it. Places in `blocked` (its laser finds a body there)
    /// are skipped while another is left.
    pub fn place_at(
        &self,
        site: usize,
        me: u32,
        others: &[u32],
        blocked: &[LocationId],
    ) -> LocationId {
        let rank = others.iter().filter(|&&o| o < me).count();
        let all = &self.places[site];
        let free: Vec<LocationId> = all
            .iter()
            .copied()
            .filter(|p| !blocked.contains(p))
            .collect();
        let places = if free.is_empty() {
            all.as_slice()
        } else {
            &free
        };
        places[rank % places.len()]
    }
}

/// Row `s` (a sender at site `s`) recommends every state, its own site less by one robot
/// of what it needs (not at all for a site of one); the idle row recommends every state
/// alike. Rows sum to one.
fn compatibility(sites: &[Site]) -> Result<SparseKernel, KernelError> {
    let states = sites.len() + 1;
    let row = |own: Option<usize>| {
        let weights: Vec<f32> = (0..states)
            .map(|x| match own {
                Some(s) if x == s => (sites[s].robots - 1) as f32 / sites[s].robots as f32,
                _ => 1.0,
            })
            .collect();
        let total: f32 = weights.iter().sum();
        weights
            .into_iter()
            .enumerate()
            .map(move |(x, w)| (x as u32, w / total))
    };
    let rows = (0..sites.len()).map(|s| row(Some(s))).chain([row(None)]);
    SparseKernel::from_rows(states, rows)
}

impl AllocationModel for TaskSites {
    type Observation = SiteObservation;

    fn states(&self) -> usize {
        self.sites.len() + 1
    }

    /// `phi(s) = exp(-d(s) / DISTANCE_DECAY_M) * P(fewer than robots(s) others staff s)`,
    /// each neighbour `k` taken to staff `s` with probability `b_k(s) / max b_k` (the claim
    /// rule of chain-of-sight's occupancy, of which this is the count: for a site of one it
    /// is `prod_k (1 - c_k(s))`); `phi(none) = IDLE_EVIDENCE`.
    fn local_evidence(
        &self,
        observation: &SiteObservation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        let states = self.states();
        let claims: Vec<(f32, &Distribution)> = shared_beliefs
            .iter()
            .filter(|b| b.len() == states)
            .map(|b| {
                let peak = b.get(b.argmax()).max(f32::MIN_POSITIVE);
                (1.0 / peak, *b)
            })
            .collect();
        let mut count = Vec::new();
        for (s, site) in self.sites.iter().enumerate() {
            let d = observation
                .distance_m()
                .get(s)
                .copied()
                .unwrap_or(f32::INFINITY);
            let distance = if d.is_finite() {
                (-d / DISTANCE_DECAY_M).exp()
            } else {
                0.0
            };
            out[s] = distance * fewer_than(site.robots as usize, &claims, s, &mut count);
        }
        out[self.idle()] = IDLE_EVIDENCE;
    }

    fn compatibility(&self) -> &SparseKernel {
        &self.psi
    }
}

/// `P(fewer than need claims on state s)`, the claims independent (a Poisson-binomial
/// distribution, counted up to `need`).
fn fewer_than(need: usize, claims: &[(f32, &Distribution)], s: usize, p: &mut Vec<f32>) -> f32 {
    // p[c]: probability of exactly c claims so far, for c < need.
    p.clear();
    p.resize(need, 0.0);
    p[0] = 1.0;
    for &(scale, b) in claims {
        let c = (b.get(s) * scale).clamp(0.0, 1.0);
        for k in (0..need).rev() {
            let from_below = if k > 0 { p[k - 1] * c } else { 0.0 };
            p[k] = p[k] * (1.0 - c) + from_below;
        }
    }
    p.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peaked(states: usize, at: usize) -> Distribution {
        let w: Vec<f32> = (0..states)
            .map(|s| if s == at { 0.9 } else { 0.025 })
            .collect();
        Distribution::from_weights(w, None).unwrap().0
    }

    #[test]
    fn a_site_of_two_stays_open_to_a_third_robot_until_two_others_claim_it() {
        let states = 3;
        let one = peaked(states, 0);
        let claims = |bs: &[&Distribution]| -> Vec<(f32, Distribution)> {
            bs.iter()
                .map(|b| (1.0 / b.get(b.argmax()), (*b).clone()))
                .collect()
        };
        let mut scratch = Vec::new();
        let owned = claims(&[&one]);
        let refs: Vec<(f32, &Distribution)> = owned.iter().map(|(s, b)| (*s, b)).collect();
        // One robot claims site 0 for sure: a site of two still needs one more.
        assert_eq!(fewer_than(2, &refs, 0, &mut scratch), 1.0);
        // A site of one does not.
        assert_eq!(fewer_than(1, &refs, 0, &mut scratch), 0.0);
        let owned = claims(&[&one, &one]);
        let refs: Vec<(f32, &Distribution)> = owned.iter().map(|(s, b)| (*s, b)).collect();
        assert_eq!(fewer_than(2, &refs, 0, &mut scratch), 0.0);
        // The other site is claimed in proportion: 0.025 / 0.9 by each.
        let c = 0.025f32 / 0.9;
        let expected = (1.0 - c) * (1.0 - c);
        assert!((fewer_than(1, &refs, 1, &mut scratch) - expected).abs() < 1e-6);
    }

    #[test]
    fn psi_rows_sum_to_one_and_advise_against_the_senders_full_site() {
        let sites = [
            Site {
                at: [0.0, 0.0],
                robots: 1,
            },
            Site {
                at: [5.0, 0.0],
                robots: 2,
            },
        ];
        let psi = compatibility(&sites).unwrap();
        for row in 0..3 {
            let total: f32 = psi.row(row).1.iter().sum();
            assert!((total - 1.0).abs() < 1e-6, "row {row}");
        }
        let weight = |row: usize, col: u32| {
            let (cols, weights) = psi.row(row);
            cols.iter()
                .position(|&c| c == col)
                .map_or(0.0, |k| weights[k])
        };
        assert_eq!(weight(0, 0), 0.0);
        assert!((weight(1, 1) - 0.5 * weight(1, 0)).abs() < 1e-6);
        assert_eq!(weight(2, 0), weight(2, 2));
    }
}
