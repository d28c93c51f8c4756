//! Scenarios drawn on a map from a seed, as the paper set up its own: a start and a goal
//! whose minimal chain needs a given number of robots, robot 0 standing where the chain meets
//! the goal (the robot the paper placed by hand), the rest of the team at random poses. With
//! several goals, each goal's own chain needs that many robots, robot `k` stands where goal
//! `k`'s chain meets it, and the team can span the tree to them all.

use std::ops::RangeInclusive;
use std::path::PathBuf;

use mrbp_cos::{minimal_chain, ChainOfSight, FreeSpace, GridMap, Point};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

use crate::scenario::body_fits;
use crate::MrbpParams;

/// Starts tried before giving up.
const STARTS: usize = 12;
/// Goals tried per start.
const GOALS_PER_START: usize = 300;
/// The start stands at least this far from any wall, metres: a base point in the open.
const START_CLEARANCE_M: f64 = 0.5;
/// Two seers' bodies stand at least this far apart, metres.
const SEER_GAP_M: f64 = 0.3;
/// The start's region holds at least this share of the map's free space (not a pocket).
const START_REGION_SHARE: f64 = 0.5;

/// What to draw.
#[derive(Debug, Clone)]
pub struct ScenarioDraw {
    /// The map as the scenario file names it (relative to where the scenario is written).
    pub map_file: PathBuf,
    /// Robots the minimal chain may need.
    pub chain_robots: RangeInclusive<usize>,
    /// Robots in the team (at least the chain's).
    pub team: RangeInclusive<usize>,
    /// Goals (at least one).
    pub goals: usize,
    /// The seed of every choice, and the scenario's own seed.
    pub seed: u64,
    /// The model's parameters the minimal chain is planned with.
    pub params: MrbpParams,
}

/// A drawn scenario and the minimal chain it needs.
#[derive(Debug, Clone)]
pub struct DrawnScenario {
    /// The map as the scenario names it.
    pub map_file: PathBuf,
    /// The start, metres.
    pub start: Point,
    /// The goals, metres.
    pub goals: Vec<Point>,
    /// Robots in the team.
    pub robots: usize,
    /// Robot `k`'s pose `[x, y, theta]`, one per goal: the location of goal `k`'s minimal
    /// chain that sees it, facing it.
    pub seers: Vec<[f64; 3]>,
    /// The scenario's seed (the random poses of the other robots).
    pub seed: u64,
    /// Robots in its minimal chain (with several goals, the tree's).
    pub chain_robots: usize,
}

impl DrawnScenario {
    /// The scenario file's text: the default MRBP parameters, no faults, 300 s.
    pub fn to_toml(&self, comment: &str) -> String {
        let mut text = String::new();
        for line in comment.lines() {
            text.push_str(&format!("# {line}\n"));
        }
        let point = |p: &Point| format!("[{:.3}, {:.3}]", p.x, p.y);
        let goals = match self.goals.as_slice() {
            [one] => format!("goal = {}", point(one)),
            several => format!(
                "goals = [{}]",
                several.iter().map(point).collect::<Vec<_>>().join(", ")
            ),
        };
        let poses: Vec<String> = self
            .seers
            .iter()
            .map(|[x, y, theta]| format!("[{x:.3}, {y:.3}, {theta:.3}]"))
            .collect();
        text.push_str(&format!(
            "map = {:?}\nstart = {}\n{goals}\nseed = {}\nduration_s = 300\n\n[team]\nrobots = {}\nposes = [{}]\n",
            self.map_file.to_string_lossy(),
            point(&self.start),
            self.seed,
            self.robots,
            poses.join(", "),
        ));
        text
    }
}

/// Why no scenario was drawn.
#[derive(Debug, Error)]
pub enum DrawError {
    /// The ranges make no scenario: empty, or a team smaller than the chain.
    #[error("chain of {chain:?} robots with a team of {team:?}: {reason}")]
    Ranges {
        /// The chain range asked for.
        chain: RangeInclusive<usize>,
        /// The team range asked for.
        team: RangeInclusive<usize>,
        /// What is wrong.
        reason: &'static str,
    },
    /// The map has no open place for a start.
    #[error("no free cell {START_CLEARANCE_M} m from every wall in a region holding half the free space")]
    NoStart,
    /// Every start and goal tried needed a chain outside the range.
    #[error("no start and goal among {tried} tried need a chain of {chain:?} robots")]
    NoGoal {
        /// Start and goal pairs tried.
        tried: usize,
        /// The chain range asked for.
        chain: RangeInclusive<usize>,
    },
    /// The model could not be built.
    #[error("the model: {0}")]
    Model(String),
}

/// Draws a scenario on `map` (the same draw, map and seed give the same scenario).
pub fn draw_scenario(map: &GridMap, draw: &ScenarioDraw) -> Result<DrawnScenario, DrawError> {
    check_ranges(draw)?;
    let mut rng = ChaCha8Rng::seed_from_u64(draw.seed);
    let radius = draw.params.robot_radius_m;
    let body = FreeSpace::inflate(map, radius);
    let open = FreeSpace::inflate(map, START_CLEARANCE_M.max(radius));
    let open_cells: Vec<usize> = (0..map.len())
        .filter(|&i| open.is_free(map.cell_at(i)))
        .collect();
    let map_free: Vec<usize> = (0..map.len()).filter(|&i| !map.cells()[i]).collect();
    if open_cells.is_empty() || map_free.is_empty() {
        return Err(DrawError::NoStart);
    }
    // The chain length is drawn first, so that long chains are not left to chance (random
    // goals mostly need short ones); any length in range is taken once half the starts
    // failed to give the drawn one.
    let wanted = rng.random_range(draw.chain_robots.clone());
    let mut tried = 0;
    for attempt in 0..STARTS {
        let accept = |n: usize| {
            if attempt < STARTS / 2 {
                n == wanted
            } else {
                draw.chain_robots.contains(&n)
            }
        };
        let start = draw_start(map, &open_cells, &body, &mut rng).ok_or(DrawError::NoStart)?;
        let model = ChainOfSight::build(map.clone(), start, draw.params.cos_params(), None)
            .map_err(|e| DrawError::Model(e.to_string()))?;
        let mut goals: Vec<(Point, Point)> = Vec::new();
        for _ in 0..GOALS_PER_START {
            tried += 1;
            let goal = map.center_of(map.cell_at(map_free[rng.random_range(0..map_free.len())]));
            let Some((chain_len, at)) = seer(&model, goal, radius) else {
                continue;
            };
            let apart = goals
                .iter()
                .all(|&(_, other)| other.distance(at) > 2.0 * radius + SEER_GAP_M);
            if !accept(chain_len) || !apart {
                continue;
            }
            goals.push((goal, at));
            if goals.len() < draw.goals {
                continue;
            }
            let points: Vec<Point> = goals.iter().map(|&(g, _)| g).collect();
            let needed = match points.as_slice() {
                [_] => chain_len,
                _ => minimal_chain(&model, &points).map_or(usize::MAX, |t| t.len()),
            };
            if needed > *draw.team.end() {
                goals.clear();
                continue;
            }
            let lo = (*draw.team.start()).max(needed).max(points.len());
            let robots = rng.random_range(lo..=*draw.team.end());
            return Ok(DrawnScenario {
                map_file: draw.map_file.clone(),
                start,
                robots,
                seers: goals
                    .iter()
                    .map(|&(g, at)| [at.x, at.y, heading(at, g)])
                    .collect(),
                goals: points,
                seed: draw.seed,
                chain_robots: needed,
            });
        }
    }
    Err(DrawError::NoGoal {
        tried,
        chain: draw.chain_robots.clone(),
    })
}

/// A start: an open cell (of `open_cells`) whose region of `body` free space holds at least
/// [`START_REGION_SHARE`] of it; `None` after 100 tries.
fn draw_start(
    map: &GridMap,
    open_cells: &[usize],
    body: &FreeSpace,
    rng: &mut ChaCha8Rng,
) -> Option<Point> {
    (0..100).find_map(|_| {
        let cell = map.cell_at(open_cells[rng.random_range(0..open_cells.len())]);
        let region = body.reachable_from(cell);
        (region.free_count() as f64 >= START_REGION_SHARE * body.free_count() as f64)
            .then(|| map.center_of(cell))
    })
}

/// The robots of `goal`'s minimal chain and where the one that sees the goal stands, when a
/// body fits there.
pub(crate) fn seer(model: &ChainOfSight, goal: Point, radius: f64) -> Option<(usize, Point)> {
    let chain = minimal_chain(model, &[goal])?;
    let at = model.lattice().point(*chain.last()?);
    // Written to the millimetre: the scenario's own check must accept that pose (a location
    // of the inflated grid can lie a hair closer to a wall than a body's radius; the soak
    // found one).
    let at = Point::new((at.x * 1e3).round() / 1e3, (at.y * 1e3).round() / 1e3);
    body_fits(model.map(), at, radius).then_some((chain.len(), at))
}

/// Whether the chain and team ranges can make a scenario at all.
fn check_ranges(draw: &ScenarioDraw) -> Result<(), DrawError> {
    let ranges = |reason| DrawError::Ranges {
        chain: draw.chain_robots.clone(),
        team: draw.team.clone(),
        reason,
    };
    if draw.chain_robots.is_empty() || draw.team.is_empty() || *draw.chain_robots.start() == 0 {
        return Err(ranges("a range is empty or allows a chain of none"));
    }
    if draw.goals == 0 || draw.goals > *draw.team.end() {
        return Err(ranges(
            "a team needs a robot for each goal, and one goal at least",
        ));
    }
    if draw.team.end() < draw.chain_robots.start() {
        return Err(ranges(
            "the largest team is smaller than the smallest chain",
        ));
    }
    Ok(())
}

pub(crate) fn heading(from: Point, to: Point) -> f64 {
    (to.y - from.y).atan2(to.x - from.x)
}
