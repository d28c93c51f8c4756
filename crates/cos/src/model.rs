//! The chain-of-sight model: map, free space, lattice, `psi`, and MRBP's view of it.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mrbp_bp::{AllocationModel, Distribution, KernelError, SparseKernel};
use thiserror::Error;

use crate::minimal_chain::ChainMemo;
use crate::psi_cache::{cache_key, cache_path, load, store};
use crate::root_place::RootPlaces;
use crate::travel_memo::TravelMemo;
use crate::{
    build_psi, sees, sees_fixed_with_margin, sees_with_margin, Clearance, CosObservation,
    CosParams, DistanceField, FreeSpace, GoalsInView, GridMap, Lattice, LatticeGraph, LocationId,
    Point,
};

/// The chain-of-sight model could not be built.
#[derive(Debug, Error)]
pub enum CosError {
    /// The start lies outside the map.
    #[error("start ({x}, {y}) is off the map")]
    StartOffMap {
        /// Start x, metres.
        x: f64,
        /// Start y, metres.
        y: f64,
    },
    /// The start lies in an occupied cell.
    #[error("start ({x}, {y}) is in an occupied cell")]
    StartInWall {
        /// Start x, metres.
        x: f64,
        /// Start y, metres.
        y: f64,
    },
    /// No location sees the start, so no chain can ever reach it.
    #[error("no location sees the start ({x}, {y}) within the sight range")]
    StartUnseen {
        /// Start x, metres.
        x: f64,
        /// Start y, metres.
        y: f64,
    },
    /// The map has no free space once inflated by the robot radius.
    #[error("the map has no location: no free space after inflating by {radius_m} m")]
    NoLocations {
        /// The inflation radius.
        radius_m: f64,
    },
    /// The `psi` cache could not be written.
    #[error("cannot write the psi cache {path}: {cause}")]
    CacheWrite {
        /// The cache file.
        path: PathBuf,
        /// What failed.
        cause: io::Error,
    },
    /// `psi` could not be stored as a kernel (more nonzeros than a `u32` addresses).
    #[error("psi: {0}")]
    Kernel(#[from] KernelError),
}

/// Where the model's `psi` came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsiSource {
    /// Computed now (no cache, or a cache that did not match or was damaged).
    Built,
    /// Read from a matching, intact cache file.
    Cached,
}

/// The chain-of-sight allocation problem on one map with one start.
#[derive(Debug, Clone)]
pub struct ChainOfSight {
    map: GridMap,
    clearance: Clearance,
    free: FreeSpace,
    lattice: Lattice,
    graph: LatticeGraph,
    params: CosParams,
    start: Point,
    start_distance: Vec<f32>,
    psi: SparseKernel,
    psi_source: PsiSource,
    minimal_chains: ChainMemo,
    travel: TravelMemo,
    /// The root-place rule's goals and team, when it is on.
    pub(crate) root_places: Option<RootPlaces>,
}

impl ChainOfSight {
    /// Builds the model: inflates the map, lays the lattice, computes each location's
    /// geodesic distance to the start (cell-level Dijkstra) and `psi`, reading `psi` from
    /// `cache_dir` when a matching intact file is there and writing it there otherwise.
    pub fn build(
        map: GridMap,
        start: Point,
        params: CosParams,
        cache_dir: Option<&Path>,
    ) -> Result<ChainOfSight, CosError> {
        let (x, y) = (start.x, start.y);
        let cell = map.cell_of(start).ok_or(CosError::StartOffMap { x, y })?;
        if map.is_occupied(cell) {
            return Err(CosError::StartInWall { x, y });
        }
        let clearance = Clearance::of(&map);
        let inflated = FreeSpace::from_clearance(&map, &clearance, params.robot_radius_m);
        // Only what a robot can reach from the start's region: a sealed pocket of free space
        // holds no location, so nobody is ever advised into it.
        let field = DistanceField::from_cell(&inflated, cell);
        let free = inflated.reachable_from(cell);
        let lattice = Lattice::new(&free, params.spacing_m);
        if lattice.is_empty() {
            return Err(CosError::NoLocations {
                radius_m: params.robot_radius_m,
            });
        }
        let near = lattice.around(
            lattice.coarse_near(start),
            (params.sight_range_m / lattice.spacing_m()).ceil() as i64 + 1,
        );
        if !near
            .iter()
            .any(|&id| sees(&map, lattice.point(id), start, params.sight_range_m))
        {
            return Err(CosError::StartUnseen { x, y });
        }
        let graph = LatticeGraph::new(&lattice, &free);
        let start_distance: Vec<f32> = lattice
            .ids()
            .map(|id| field.distance(lattice.cell(id)))
            .collect();
        let build = || {
            build_psi(&map, &clearance, &lattice, start, &start_distance, &params)
                .map_err(CosError::from)
        };
        let (psi, psi_source) = match cache_dir {
            None => (build()?, PsiSource::Built),
            Some(dir) => cached_psi(dir, cache_key(&map, start, &params), lattice.len(), build)?,
        };
        Ok(ChainOfSight {
            map,
            clearance,
            free,
            lattice,
            graph,
            params,
            start,
            start_distance,
            psi,
            psi_source,
            minimal_chains: ChainMemo::default(),
            travel: TravelMemo::default(),
            root_places: None,
        })
    }

    /// The minimal chains found on this model so far.
    pub(crate) fn chain_memo(&self) -> &ChainMemo {
        &self.minimal_chains
    }

    /// The (un-inflated) map.
    pub fn map(&self) -> &GridMap {
        &self.map
    }

    /// The clearance field of the map.
    pub fn clearance(&self) -> &Clearance {
        &self.clearance
    }

    /// Free space after inflating by the robot radius, reachable from the start's region.
    pub fn free_space(&self) -> &FreeSpace {
        &self.free
    }

    /// The location lattice `L`.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// The lattice graph used for the distance factor.
    pub fn lattice_graph(&self) -> &LatticeGraph {
        &self.graph
    }

    /// The parameters.
    pub fn params(&self) -> &CosParams {
        &self.params
    }

    /// The start point.
    pub fn start(&self) -> Point {
        self.start
    }

    /// Each location's geodesic distance to the start, metres.
    pub fn start_distance(&self) -> &[f32] {
        &self.start_distance
    }

    /// The compatibility kernel.
    pub fn psi(&self) -> &SparseKernel {
        &self.psi
    }

    /// Whether `psi` was computed or read from the cache.
    pub fn psi_source(&self) -> PsiSource {
        self.psi_source
    }

    /// Whether two points see each other on this map with the model's sight range.
    pub fn sees(&self, a: Point, b: Point) -> bool {
        sees(&self.map, a, b, self.params.sight_range_m)
    }

    /// Whether a planning link holds between two points with the model's link margin
    /// (see [`sees_with_margin`]).
    pub fn links(&self, a: Point, b: Point) -> bool {
        self.links_with(a, b, self.params.link_margin_m)
    }

    /// Whether a planning link holds between two points with `margin_m`.
    pub fn links_with(&self, a: Point, b: Point, margin_m: f64) -> bool {
        sees_with_margin(
            &self.map,
            &self.clearance,
            a,
            b,
            self.params.sight_range_m,
            margin_m,
        )
    }

    /// Whether a planning link holds between a robot's location `a` and a point that does
    /// not move (the start, the goal), with `margin_m` (see [`sees_fixed_with_margin`]).
    pub fn links_to_fixed(&self, a: Point, fixed: Point, margin_m: f64) -> bool {
        sees_fixed_with_margin(
            &self.map,
            &self.clearance,
            a,
            fixed,
            self.params.sight_range_m,
            margin_m,
        )
    }

    /// A robot's observation: its position, the goals it sees (indices into the task's
    /// goals; `None` or empty: it sees none) and the locations its laser finds blocked. Computes the geodesic distance from
    /// the position to every location once (on the lattice graph) and keeps it in the
    /// observation.
    pub fn observe(
        &self,
        position: Point,
        goals: impl Into<GoalsInView>,
        blocked: Vec<LocationId>,
    ) -> CosObservation {
        let distance = self.graph.from_point(&self.lattice, &self.free, position);
        CosObservation::new(
            position,
            goals,
            blocked,
            distance,
            self.params.distance_floor,
        )
    }

    /// [`observe`](Self::observe), reusing `previous`'s geodesic distances when the robot has
    /// not moved since (the same position, bit for bit): a parked robot re-observes twice a
    /// second, and the lattice Dijkstra is most of what an observation costs.
    pub fn observe_after(
        &self,
        previous: Option<&CosObservation>,
        position: Point,
        goals: impl Into<GoalsInView>,
        blocked: Vec<LocationId>,
    ) -> CosObservation {
        match previous {
            Some(p) if p.position() == position => p.with_sensing(goals, blocked),
            _ => self.observe(position, goals, blocked),
        }
    }
}

/// `psi` from the cache file of `key` in `dir` when it is there, intact and of `rows` rows;
/// else built by `build` and written there.
fn cached_psi(
    dir: &Path,
    key: [u8; 32],
    rows: usize,
    build: impl FnOnce() -> Result<SparseKernel, CosError>,
) -> Result<(SparseKernel, PsiSource), CosError> {
    let path = cache_path(dir, &key);
    if let Some(k) = load(&path, &key).filter(|k| k.rows() == rows) {
        return Ok((k, PsiSource::Cached));
    }
    let k = build()?;
    store(&path, &key, &k).map_err(|source| CosError::CacheWrite {
        path,
        cause: source,
    })?;
    Ok((k, PsiSource::Built))
}

impl AllocationModel for ChainOfSight {
    type Observation = CosObservation;

    fn states(&self) -> usize {
        self.lattice.len()
    }

    fn local_evidence(
        &self,
        observation: &CosObservation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        match self.root_place_factor(observation) {
            Some(goal) => {
                observation.local_evidence_with_goal(&self.params, shared_beliefs, &goal, out)
            }
            None => {
                observation.local_evidence(&self.lattice, &self.params, shared_beliefs, true, out)
            }
        }
    }

    fn is_root(&self, observation: &CosObservation) -> bool {
        observation.sees_goal()
    }

    fn same_evidence(&self, earlier: &CosObservation, later: &CosObservation) -> bool {
        later.gives_the_evidence_of(earlier)
    }

    fn local_evidence_without_root(
        &self,
        observation: &CosObservation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        observation.local_evidence(&self.lattice, &self.params, shared_beliefs, false, out);
    }

    fn stands_at(&self, observation: &CosObservation, state: usize) -> bool {
        state < self.lattice.len()
            && observation
                .position()
                .distance(self.lattice.point(LocationId(state as u32)))
                <= self.lattice.spacing_m() / 2.0
    }

    /// A root's anchors are the goals it sees: roots of different goals are branches of one
    /// tree, and only roots of the same goal compete.
    fn root_anchors(&self, observation: &CosObservation) -> Vec<u32> {
        observation.goals_seen().as_slice().to_vec()
    }

    fn standing_state(&self, observation: &CosObservation) -> Option<usize> {
        self.lattice
            .nearest(observation.position())
            .map(LocationId::index)
    }

    fn linked(&self, a: usize, b: usize) -> bool {
        let n = self.lattice.len();
        a < n
            && b < n
            && self.links(
                self.lattice.point(LocationId(a as u32)),
                self.lattice.point(LocationId(b as u32)),
            )
    }

    /// On the lattice graph, each place's distances searched once per model for every robot
    /// that shares it, not once per robot (30 s of the 500-robot run: 4 min 35 s against
    /// 5 min 20 s, both with the search of section 13 on); a location the graph does not
    /// reach counts farther than every one it does, in the order of the straight line. The
    /// straight line alone gave the paper's clean trials a median of 33.6 s to the chain,
    /// against 30.3 s.
    fn travel_to(&self, to: usize) -> Option<Arc<Vec<f32>>> {
        let place = LocationId(
            u32::try_from(to)
                .ok()
                .filter(|&p| (p as usize) < self.lattice.len())?,
        );
        Some(self.travel.get_or_compute(place.0, || {
            let target = self.lattice.point(place);
            let mut d = self.graph.from_location(place);
            let reached = (d.iter().copied())
                .filter(|x| x.is_finite())
                .fold(0.0f32, f32::max);
            for (x, p) in d.iter_mut().zip(self.lattice.points()) {
                if !x.is_finite() {
                    *x = reached + p.distance(target) as f32;
                }
            }
            d
        }))
    }

    fn root_rank(&self, state: usize) -> f32 {
        self.start_distance
            .get(state)
            .copied()
            .unwrap_or(f32::INFINITY)
    }

    fn compatibility(&self) -> &SparseKernel {
        &self.psi
    }
}
