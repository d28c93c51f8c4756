//! A robot's observation and the local evidence `phi = D * G * O` it gives (docs/model.md, section 3).

use std::sync::{Arc, OnceLock};

use mrbp_bp::Distribution;

use crate::{CosParams, GoalsInView, Lattice, LocationId, OccupancyRule, Point};

/// What one robot perceives, with the geodesic distance from it to every location computed
/// once (by [`ChainOfSight::observe`](crate::ChainOfSight::observe)).
///
/// What depends only on the position (the distances, `D`, and `D * G`, computed the first
/// time a root asks for it) is shared by the observations a robot makes without moving.
#[derive(Debug, Clone)]
pub struct CosObservation {
    position: Point,
    goals: GoalsInView,
    blocked: Vec<LocationId>,
    distance: Arc<[f32]>,
    distance_factor: Arc<[f32]>,
    /// `D * G` for this position, once a robot that sees the goal has needed it.
    with_goal: Arc<OnceLock<Vec<f32>>>,
    /// The exploration factor `E` of a robot searching for an unknown goal.
    exploration: Option<Arc<Vec<f32>>>,
}

/// Equal perceptions: the position, the goal seen, the blocked set and the distances
/// (what is cached from them is not compared).
impl PartialEq for CosObservation {
    fn eq(&self, other: &Self) -> bool {
        self.position == other.position
            && self.goals == other.goals
            && self.blocked == other.blocked
            && self.distance == other.distance
            && self.distance_factor == other.distance_factor
            && self.exploration == other.exploration
    }
}

/// The three factors of `phi` for one observation, each one entry per location.
#[derive(Debug, Clone, PartialEq)]
pub struct EvidenceParts {
    /// `D(x)`: 1 for the nearest reachable location, `eps` for the farthest, 0 unreachable.
    pub distance: Vec<f32>,
    /// `G(x)`: a Gaussian around the robot if it sees the goal, else 1.
    pub goal: Vec<f32>,
    /// `O(x) = M(x) * prod_k (1 - b_k(x))`.
    pub occupancy: Vec<f32>,
    /// `E(x)`: [`EXPLORED_FACTOR`](crate::EXPLORED_FACTOR) where a robot searching for the
    /// goal has already looked, else 1 (1 everywhere for a robot that is not searching).
    pub exploration: Vec<f32>,
}

impl CosObservation {
    /// An observation from its parts: `goals` are the goals the robot sees (their indices
    /// in the task's goals; `None` or empty: it sees none), `distance` holds metres to every location (`f32::INFINITY`
    /// unreachable) and `eps` is the distance factor's floor.
    pub fn new(
        position: Point,
        goals: impl Into<GoalsInView>,
        mut blocked: Vec<LocationId>,
        distance: Vec<f32>,
        eps: f64,
    ) -> CosObservation {
        blocked.sort_unstable();
        blocked.dedup();
        let distance_factor = distance_factor(&distance, eps as f32);
        CosObservation {
            position,
            goals: goals.into(),
            blocked,
            distance: distance.into(),
            distance_factor: distance_factor.into(),
            with_goal: Arc::default(),
            exploration: None,
        }
    }

    /// This observation of a robot in no chain that goes somewhere of its own: `factor` is
    /// its exploration factor `E` when it searches for a goal nobody has seen (one entry per
    /// location, see [`Exploration`](crate::Exploration)), or the pull toward a chain out of
    /// its radio range when it rallies ([`rally_factor`](crate::rally_factor)). A robot that
    /// sees a goal has nothing left to search: the factor is then ignored.
    pub fn exploring(mut self, factor: Arc<Vec<f32>>) -> CosObservation {
        self.exploration = Some(factor);
        self
    }

    /// The exploration factor `E` the local evidence uses: `None` unless the robot searches
    /// and sees no goal.
    pub fn exploration(&self) -> Option<&[f32]> {
        self.exploration
            .as_deref()
            .filter(|_| !self.sees_goal())
            .map(Vec::as_slice)
    }

    /// The same position and distances with another goal sighting and blocked set (and no
    /// exploration factor: [`exploring`](Self::exploring) adds one).
    pub fn with_sensing(
        &self,
        goals: impl Into<GoalsInView>,
        mut blocked: Vec<LocationId>,
    ) -> CosObservation {
        blocked.sort_unstable();
        blocked.dedup();
        CosObservation {
            position: self.position,
            goals: goals.into(),
            blocked,
            distance: self.distance.clone(),
            distance_factor: self.distance_factor.clone(),
            with_goal: self.with_goal.clone(),
            exploration: None,
        }
    }

    /// Whether this observation's local evidence is `other`'s, known without comparing
    /// vectors: the same position, sight of the goal and blocked locations, and the same
    /// distance factor and exploration factor (the very ones, as a robot that has not moved
    /// keeps them). `false` when unsure.
    pub fn gives_the_evidence_of(&self, other: &CosObservation) -> bool {
        let same_exploration = match (&self.exploration, &other.exploration) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        self.position == other.position
            && self.goals == other.goals
            && self.blocked == other.blocked
            && Arc::ptr_eq(&self.distance_factor, &other.distance_factor)
            && same_exploration
    }

    /// The robot's position.
    pub fn position(&self) -> Point {
        self.position
    }

    /// Whether the robot sees a goal.
    pub fn sees_goal(&self) -> bool {
        !self.goals.is_empty()
    }

    /// Which goal the robot sees: its index in the task's goals (with several in view, the
    /// first).
    pub fn goal_seen(&self) -> Option<u32> {
        self.goals.first()
    }

    /// Every goal the robot sees.
    pub fn goals_seen(&self) -> &GoalsInView {
        &self.goals
    }

    /// Locations the robot found blocked, sorted.
    pub fn blocked(&self) -> &[LocationId] {
        &self.blocked
    }

    /// Geodesic metres from the robot to every location.
    pub fn distance(&self) -> &[f32] {
        &self.distance
    }

    /// The distance factor `D`.
    pub fn distance_factor(&self) -> &[f32] {
        &self.distance_factor
    }

    /// The three factors of `phi` separately (for pictures such as the paper's Fig. 4).
    pub fn local_evidence_parts(
        &self,
        lattice: &Lattice,
        params: &CosParams,
        shared_beliefs: &[&Distribution],
    ) -> EvidenceParts {
        let n = self.distance_factor.len();
        let mut goal = vec![1.0f32; n];
        if self.sees_goal() {
            let s2 = 2.0 * params.sigma_goal_m * params.sigma_goal_m;
            for (g, p) in goal.iter_mut().zip(lattice.points()) {
                let d2 = p.distance(self.position).powi(2);
                *g = (-d2 / s2).exp() as f32;
            }
        }
        let mut occupancy = vec![1.0f32; n];
        self.occupancy_into(params.occupancy, shared_beliefs, &mut occupancy);
        EvidenceParts {
            distance: self.distance_factor.to_vec(),
            goal,
            occupancy,
            exploration: self
                .exploration()
                .map_or_else(|| vec![1.0; n], <[f32]>::to_vec),
        }
    }

    /// Writes `phi = D * G * O` into `out`, or `D * O` when `goal_term` is false (a recruit
    /// that glimpses the goal is not pinned by it), times `E` for a robot that searches. `D * G` is computed once per position and
    /// kept: an observation belongs to one model, whose `lattice` and `params` these are. Shared beliefs of another length are
    /// ignored; the product is rescaled as it goes so that many neighbours cannot underflow
    /// it.
    pub fn local_evidence(
        &self,
        lattice: &Lattice,
        params: &CosParams,
        shared_beliefs: &[&Distribution],
        goal_term: bool,
        out: &mut [f32],
    ) {
        let base: &[f32] = if self.sees_goal() && goal_term {
            self.with_goal.get_or_init(|| {
                let s2 = 2.0 * params.sigma_goal_m * params.sigma_goal_m;
                let goal = lattice.points().iter().map(|p| {
                    let d2 = p.distance(self.position).powi(2);
                    (-d2 / s2).exp() as f32
                });
                self.distance_factor
                    .iter()
                    .zip(goal)
                    .map(|(&d, g)| d * g)
                    .collect()
            })
        } else {
            &self.distance_factor
        };
        match self.exploration() {
            Some(e) => {
                for ((o, &b), &e) in out.iter_mut().zip(base).zip(e) {
                    *o = b * e;
                }
            }
            None => out.iter_mut().zip(base).for_each(|(o, &b)| *o = b),
        }
        self.occupancy_into(params.occupancy, shared_beliefs, out);
    }

    /// Writes `phi = D * G' * O` into `out` (times `E` for a robot that searches): a root's
    /// evidence with `goal` (one entry per location) as its goal term in place of the
    /// Gaussian around its position (the root-place rule, [`root_place_factor`]).
    ///
    /// [`root_place_factor`]: crate::ChainOfSight::root_place_factor
    pub fn local_evidence_with_goal(
        &self,
        params: &CosParams,
        shared_beliefs: &[&Distribution],
        goal: &[f32],
        out: &mut [f32],
    ) {
        for ((o, &d), &g) in out.iter_mut().zip(self.distance_factor.iter()).zip(goal) {
            *o = d * g;
        }
        if let Some(e) = self.exploration() {
            out.iter_mut().zip(e).for_each(|(o, &e)| *o *= e);
        }
        self.occupancy_into(params.occupancy, shared_beliefs, out);
    }

    fn occupancy_into(
        &self,
        rule: OccupancyRule,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        for id in &self.blocked {
            if let Some(o) = out.get_mut(id.index()) {
                *o = 0.0;
            }
        }
        // An upper bound of `out`'s largest entry: exact after a dense factor, and still an
        // upper bound after a sparse one (factors are at most one).
        let mut bound = f32::INFINITY;
        let mut sparse_since_exact = false;
        let mut scratch: Vec<f32> = Vec::new();
        for b in shared_beliefs {
            if b.len() != out.len() {
                continue;
            }
            match b
                .sparse_entries()
                .filter(|(s, _)| s.len() * SPARSE_BELOW < out.len())
            {
                Some((support, values)) => {
                    // Outside its support a belief's factor is exactly 1: only the support
                    // is touched, and the result is the dense loop's bit for bit.
                    let scale = rule_scale(rule, values);
                    for (&i, &p) in support.iter().zip(values) {
                        let i = i as usize;
                        out[i] *= (1.0 - p * scale).max(0.0);
                    }
                    sparse_since_exact = true;
                    if bound < UNDERFLOW_GUARD {
                        bound = rescale_if_tiny(out);
                        sparse_since_exact = false;
                    }
                }
                None => {
                    // A broad belief kept as its support is laid out in the scratch vector,
                    // not in the belief: the node keeps it short.
                    let p = b.as_slice_in(&mut scratch);
                    bound = apply_dense(out, p, rule_scale(rule, p));
                    sparse_since_exact = false;
                }
            }
        }
        if sparse_since_exact {
            rescale_if_tiny(out);
        }
    }
}

/// What a belief's probabilities are multiplied by before `1 - b` is taken: 1 under the
/// paper's rule, one over the peak under the claim rule (its values over its support or over
/// every state: the peak is the same).
fn rule_scale(rule: OccupancyRule, values: &[f32]) -> f32 {
    match rule {
        OccupancyRule::Belief => 1.0,
        OccupancyRule::Claim => {
            let peak = mrbp_bp::largest(values);
            // A distribution has positive mass somewhere.
            1.0 / peak.max(f32::MIN_POSITIVE)
        }
    }
}

/// `out *= 1 - p * scale` over every state, rescaled when it grows tiny; the largest entry
/// afterwards (an exact bound).
fn apply_dense(out: &mut [f32], p: &[f32], scale: f32) -> f32 {
    let max = mrbp_bp::combine_largest(out, p, |o, p| o * (1.0 - p * scale).max(0.0));
    if max > 0.0 && max < UNDERFLOW_GUARD {
        rescale(out, max)
    } else {
        max
    }
}

/// A belief whose support is smaller than `1 / SPARSE_BELOW` of the states is applied over
/// its support only.
const SPARSE_BELOW: usize = 4;
/// The occupancy product is rescaled when its largest entry falls below this.
const UNDERFLOW_GUARD: f32 = 1e-20;

/// Rescales `out` to a largest entry of one if that entry is positive and below
/// [`UNDERFLOW_GUARD`]; returns the largest entry after.
fn rescale_if_tiny(out: &mut [f32]) -> f32 {
    let max = mrbp_bp::largest(out);
    if max > 0.0 && max < UNDERFLOW_GUARD {
        rescale(out, max)
    } else {
        max
    }
}

/// Divides `out` by its largest entry `max`; returns the new largest entry.
fn rescale(out: &mut [f32], max: f32) -> f32 {
    let inv = 1.0 / max;
    out.iter_mut().for_each(|o| *o *= inv);
    max * inv
}

/// `D(x) = eps + (1 - eps) (d_max - d) / (d_max - d_min)` over reachable locations, 0 for
/// unreachable ones; 1 everywhere reachable when all distances are equal.
/// `D` of a location the lattice graph does not reach from the robot, as a share of the
/// floor `eps`. Every location of the lattice is reachable in free space (the lattice holds
/// only those), so a location the graph does not reach lies behind a passage too narrow for
/// the graph's straight segments, not beyond reach: farther than every location the graph
/// reaches. With `D = 0` there, two robots in a room whose door the graph missed could never
/// be advised out of it (two of thirty chains on a generated office never formed).
pub const UNLINKED_SHARE: f32 = 0.5;

fn distance_factor(distance: &[f32], eps: f32) -> Vec<f32> {
    let (d_min, d_max) = reachable_range(distance);
    let span = d_max - d_min;
    distance
        .iter()
        .map(|&d| {
            if !d.is_finite() {
                UNLINKED_SHARE * eps
            } else if span <= 0.0 {
                1.0
            } else {
                eps + (1.0 - eps) * (d_max - d) / span
            }
        })
        .collect()
}

/// The least and the largest finite distance (`(inf, 0)` when none is finite), 16 of each
/// side by side: a fold that filters the unreachable first runs one comparison at a time.
/// Distances are never negative, so an unreachable one counted as 0 cannot be the largest
/// finite one, and an infinite one is never less than a finite one.
fn reachable_range(distance: &[f32]) -> (f32, f32) {
    let (mut lo, mut hi) = ([f32::INFINITY; 16], [0.0f32; 16]);
    let mut chunks = distance.chunks_exact(16);
    for chunk in chunks.by_ref() {
        for ((lo, hi), &d) in lo.iter_mut().zip(hi.iter_mut()).zip(chunk) {
            *lo = if d < *lo { d } else { *lo };
            let finite = if d.is_finite() { d } else { 0.0 };
            *hi = if finite > *hi { finite } else { *hi };
        }
    }
    let (mut low, mut high) = (f32::INFINITY, 0.0f32);
    for &d in chunks.remainder().iter().chain(&lo) {
        low = if d < low { d } else { low };
    }
    for &d in chunks.remainder().iter().chain(&hi) {
        let finite = if d.is_finite() { d } else { 0.0 };
        high = if finite > high { finite } else { high };
    }
    (low, high)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reachable_range_is_the_filtered_folds_at_every_length() {
        for len in 0..60 {
            let d: Vec<f32> = (0..len)
                .map(|i| match i % 5 {
                    0 => f32::INFINITY,
                    _ => ((i * 37) % 23) as f32 * 0.25,
                })
                .collect();
            let reachable = || d.iter().copied().filter(|d| d.is_finite());
            let (lo, hi) = reachable_range(&d);
            assert_eq!(
                lo,
                reachable().fold(f32::INFINITY, f32::min),
                "length {len}"
            );
            if reachable().count() > 0 {
                assert_eq!(
                    hi,
                    reachable().fold(f32::NEG_INFINITY, f32::max),
                    "length {len}"
                );
            }
        }
    }

    #[test]
    fn distance_factor_maps_linearly_from_one_to_eps() {
        let f = distance_factor(&[2.0, 4.0, 6.0, f32::INFINITY], 0.01);
        assert_eq!(f[0], 1.0);
        assert!((f[1] - 0.505).abs() < 1e-6);
        assert!((f[2] - 0.01).abs() < 1e-7);
        assert_eq!(f[3], UNLINKED_SHARE * 0.01);
    }

    #[test]
    fn occupancy_multiplies_one_minus_each_shared_belief_and_zeroes_blocked() {
        let obs = CosObservation::new(
            Point::default(),
            None,
            vec![LocationId(2)],
            vec![1.0; 3],
            0.01,
        );
        let b = Distribution::from_weights(vec![0.5, 0.5, 0.0], None)
            .unwrap()
            .0;
        let mut out = vec![1.0; 3];
        obs.occupancy_into(OccupancyRule::Belief, &[&b, &b], &mut out);
        assert_eq!(out, vec![0.25, 0.25, 0.0]);
    }

    /// A peaked belief over `n` states around `centre`, with its support known or not.
    fn peaked(n: usize, centre: usize, width: usize, sparse: bool) -> Distribution {
        let mut w = vec![0.0f32; n];
        let support: Vec<u32> = (centre.saturating_sub(width)..(centre + width).min(n))
            .map(|i| i as u32)
            .collect();
        for &i in &support {
            w[i as usize] = 1.0 / (1.0 + (i as f32 - centre as f32).abs());
        }
        let (d, _) = Distribution::from_weights(w, None).unwrap();
        if sparse {
            Distribution::from_normalised_sparse(d.into_vec(), support)
        } else {
            d
        }
    }

    #[test]
    fn sparse_beliefs_give_the_dense_occupancy_bit_for_bit_and_still_guard_underflow() {
        let n = 400;
        let obs = CosObservation::new(Point::default(), None, vec![], vec![1.0; n], 0.01);
        for rule in [OccupancyRule::Belief, OccupancyRule::Claim] {
            let dense: Vec<Distribution> =
                (0..40).map(|k| peaked(n, 7 * k + 30, 12, false)).collect();
            let sparse: Vec<Distribution> =
                (0..40).map(|k| peaked(n, 7 * k + 30, 12, true)).collect();
            assert!(sparse.iter().all(|d| d.support().is_some()));
            let start: Vec<f32> = (0..n).map(|i| 0.01 + (i % 17) as f32 / 17.0).collect();
            let (mut a, mut b) = (start.clone(), start.clone());
            obs.occupancy_into(rule, &dense.iter().collect::<Vec<_>>(), &mut a);
            obs.occupancy_into(rule, &sparse.iter().collect::<Vec<_>>(), &mut b);
            assert_eq!(a, b, "{rule:?}");
        }
        // Every state claimed, again and again: the product would underflow without the
        // rescale, and both paths keep a positive largest entry of one.
        let everywhere: Vec<Distribution> = (0..200).map(|k| peaked(8, k % 8, 1, true)).collect();
        let mut out = vec![1e-10f32; 8];
        obs.occupancy_into(
            OccupancyRule::Belief,
            &everywhere.iter().collect::<Vec<_>>(),
            &mut out,
        );
        let max = out.iter().copied().fold(0.0f32, f32::max);
        assert!(max > 1e-20, "{out:?}");
    }

    #[test]
    fn a_searching_robot_weighs_its_evidence_by_exploration_until_it_sees_a_goal() {
        let params = CosParams::default();
        let lattice_free = crate::FreeSpace::inflate(
            &crate::GridMap::new(4, 1, 1.0, Point::default(), vec![false; 4]).unwrap(),
            0.0,
        );
        let lattice = Lattice::new(&lattice_free, 1.0);
        let n = lattice.len();
        let distance: Vec<f32> = (0..n).map(|i| i as f32).collect();
        let e: Arc<Vec<f32>> = Arc::new((0..n).map(|i| if i < 2 { 0.05 } else { 1.0 }).collect());
        let plain = CosObservation::new(Point::default(), None, vec![], distance.clone(), 0.01);
        let searching = plain.clone().exploring(e.clone());
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        plain.local_evidence(&lattice, &params, &[], true, &mut a);
        searching.local_evidence(&lattice, &params, &[], true, &mut b);
        for i in 0..n {
            assert_eq!(b[i], a[i] * e[i], "state {i}");
        }
        assert_ne!(plain, searching);
        // The nearest location it has not seen is its peak.
        let peak = (0..n).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap();
        assert_eq!(peak, 2);
        // Seeing a goal ends the search.
        let seer =
            CosObservation::new(Point::default(), Some(0), vec![], distance, 0.01).exploring(e);
        assert!(seer.exploration().is_none());
    }

    #[test]
    fn the_claim_rule_rules_out_the_location_a_neighbour_most_believes_in() {
        let obs = CosObservation::new(Point::default(), None, vec![], vec![1.0; 3], 0.01);
        let b = Distribution::from_weights(vec![0.5, 0.25, 0.25], None)
            .unwrap()
            .0;
        let mut out = vec![1.0; 3];
        obs.occupancy_into(OccupancyRule::Claim, &[&b], &mut out);
        assert_eq!(out, vec![0.0, 0.5, 0.5]);
    }
}
