//! A scenario on a user's own map from the start and goal they chose: the scenario draw's
//! placement of robot 0 (where the minimal chain meets the goal, facing it) and its file,
//! with the choices checked at once and every refusal naming the argument it is about.

use std::path::PathBuf;

use mrbp_cos::{minimal_chain, ChainOfSight, FreeSpace, GridMap, Point};
use thiserror::Error;

use crate::scenario::checked_point;
use crate::scenario_draw::{heading, seer, DrawnScenario};
use crate::MrbpParams;

/// Where the user wants the start and the goal, and how many robots.
#[derive(Debug, Clone)]
pub struct ScenarioPlace {
    /// The map as the scenario file names it (relative to where the scenario is written).
    pub map_file: PathBuf,
    /// The start, metres in the map frame.
    pub start: [f64; 2],
    /// The goal, metres in the map frame.
    pub goal: [f64; 2],
    /// Robots in the team; `None`: the minimal chain's robots and one spare.
    pub robots: Option<usize>,
    /// The scenario's seed (the random poses of the robots after robot 0).
    pub seed: u64,
    /// The model's parameters the minimal chain is planned with.
    pub params: MrbpParams,
}

/// Why no scenario was placed; each names the argument (`--start`, `--goal`, `--robots`).
#[derive(Debug, Error)]
pub enum PlaceError {
    /// The start or the goal is off the map or inside a wall.
    #[error("--{arg}: {reason}")]
    Point {
        /// `start` or `goal`.
        arg: &'static str,
        /// What is wrong, with the point and the map's extent.
        reason: String,
    },
    /// The start's free space is a pocket sealed off from most of the floor, and no chain of
    /// sight from it reaches the goal.
    #[error(
        "--start: the start ({x}, {y}) is in a sealed region of {region_m2:.1} m² of the map's {free_m2:.1} m² of free space, from which no chain of sight reaches the goal"
    )]
    Sealed {
        /// The start, metres.
        x: f64,
        /// The start, metres.
        y: f64,
        /// The free space a robot can drive to from the start, square metres.
        region_m2: f64,
        /// The map's free space for a robot's body, square metres.
        free_m2: f64,
    },
    /// No chain of sight from the start reaches the goal.
    #[error(
        "--goal: no chain of sight from the start reaches the goal ({x}, {y}) with sight range {sight_range} m"
    )]
    Unreachable {
        /// The goal, metres.
        x: f64,
        /// The goal, metres.
        y: f64,
        /// The robots' sight range, metres.
        sight_range: f64,
    },
    /// The place of the minimal chain that sees the goal has no room for a robot's body.
    #[error("--goal: the place that sees the goal ({x}, {y}), at ({at_x:.3}, {at_y:.3}), has no room for a robot's body")]
    NoRoomForRoot {
        /// The goal, metres.
        x: f64,
        /// The goal, metres.
        y: f64,
        /// The place, metres.
        at_x: f64,
        /// The place, metres.
        at_y: f64,
    },
    /// The team is smaller than the minimal chain.
    #[error(
        "--robots {robots}: the minimal chain from the start to the goal needs {needed} robots"
    )]
    TeamTooSmall {
        /// Robots asked for.
        robots: usize,
        /// Robots in the minimal chain.
        needed: usize,
    },
    /// The start is where no model can be built (no location a robot's body fits in sight).
    #[error("--start: {0}")]
    Model(String),
}

/// Places a scenario on `map` with the user's start and goal: robot 0 stands at the place of
/// the minimal chain that sees the goal, facing it, and the team is at least that chain.
pub fn place_scenario(map: &GridMap, place: &ScenarioPlace) -> Result<DrawnScenario, PlaceError> {
    let point =
        |arg, p| checked_point(map, p, arg).map_err(|reason| PlaceError::Point { arg, reason });
    let start = point("start", place.start)?;
    let goal = point("goal", place.goal)?;
    let radius = place.params.robot_radius_m;
    let model = ChainOfSight::build(map.clone(), start, place.params.cos_params(), None)
        .map_err(|e| PlaceError::Model(e.to_string()))?;
    let Some(chain) = minimal_chain(&model, &[goal]) else {
        return Err(unreachable(
            map,
            start,
            goal,
            radius,
            place.params.sight_range,
        ));
    };
    let Some((needed, at)) = seer(&model, goal, radius) else {
        let at = chain.last().map_or(goal, |&id| model.lattice().point(id));
        return Err(PlaceError::NoRoomForRoot {
            x: goal.x,
            y: goal.y,
            at_x: at.x,
            at_y: at.y,
        });
    };
    let robots = place.robots.unwrap_or(needed + 1);
    if robots < needed {
        return Err(PlaceError::TeamTooSmall { robots, needed });
    }
    Ok(DrawnScenario {
        map_file: place.map_file.clone(),
        start,
        goals: vec![goal],
        robots,
        seers: vec![[at.x, at.y, heading(at, goal)]],
        seed: place.seed,
        chain_robots: needed,
    })
}

/// Why no chain reaches the goal: the start's region is sealed off (it holds less than half
/// of the free space a body fits in), or the goal is out of every reachable place's sight.
fn unreachable(
    map: &GridMap,
    start: Point,
    goal: Point,
    radius: f64,
    sight_range: f64,
) -> PlaceError {
    let body = FreeSpace::inflate(map, radius);
    let cell_m2 = map.resolution() * map.resolution();
    let region = body
        .cell_of(start)
        .map_or(0, |cell| body.reachable_from(cell).free_count());
    let free = body.free_count();
    if 2 * region < free {
        return PlaceError::Sealed {
            x: start.x,
            y: start.y,
            region_m2: region as f64 * cell_m2,
            free_m2: free as f64 * cell_m2,
        };
    }
    PlaceError::Unreachable {
        x: goal.x,
        y: goal.y,
        sight_range,
    }
}
