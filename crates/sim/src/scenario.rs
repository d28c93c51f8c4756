//! Scenario files: one TOML file fixes a run.
//!
//! A file is parsed into [`ScenarioFile`] (the keys as written, unknown keys rejected), then
//! resolved into a checked [`Scenario`]: the map loaded, every position checked against it,
//! the random poses drawn from the seed. Positions are metres in the map frame. The file is a
//! little over 500 lines because the file's keys and every check of them, each naming its
//! key, belong together.
//!
//! ```toml
//! map = "../maps/floor.yaml"        # relative to this file
//! start = [2.0, 3.5]
//! goal = [31.0, 12.0]
//! seed = 7
//! duration_s = 300
//! [team]
//! robots = 5                        # random free poses from the seed ...
//! poses = [[30.0, 11.0, 0.0]]       # ... after these fixed ones
//! [mrbp]
//! sight_range = 8.0
//! [radio]
//! loss = 0.1
//! [[fault]]
//! kill = "cut-vertex"
//! after_chain_s = 5
//! ```

use std::path::{Path, PathBuf};

use mrbp_cos::{load_map, minimal_chain, ChainOfSight, FreeSpace, GridMap, MapError, Point};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use std::sync::Arc;

use mrbp_sites::{Site, SitesError, TaskSites};

use crate::fault::Fault;
use crate::params::MrbpParams;
use crate::radio::RadioConfig;
use crate::world::{clearance, Pose};

/// A scenario could not be read or is impossible.
///
/// A variant that says its cause in its message holds it as `cause`, not as a `source()`:
/// printed with its chain of sources, the cause would be said twice.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: {cause}")]
    Read {
        /// The scenario file.
        file: PathBuf,
        /// Why it could not be read.
        cause: std::io::Error,
    },
    /// The file is not valid TOML or does not have the scenario's keys (with line and column).
    #[error("{file}: {message}")]
    Syntax {
        /// The scenario file.
        file: PathBuf,
        /// The parser's message, naming line, column and key.
        message: String,
    },
    /// The map named by `map` could not be loaded.
    #[error("{file}: field `map`: {cause}")]
    Map {
        /// The scenario file.
        file: PathBuf,
        /// Why the map failed to load.
        cause: MapError,
    },
    /// A field has a value that cannot work on this map.
    #[error("{file}: field `{field}`: {reason}")]
    Field {
        /// The scenario file.
        file: PathBuf,
        /// The offending key, e.g. `start` or `team.poses[2]`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
}

/// A scenario's keys as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// The map, relative to the scenario file.
    pub map: PathBuf,
    /// The start location `[x, y]`, metres.
    pub start: [f64; 2],
    /// The goal object `[x, y]`, metres (give this or `goals`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f64; 2]>,
    /// Several goal objects `[[x, y], ...]`, metres: the robots link the start to every one
    /// of them (give this or `goal`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goals: Vec<[f64; 2]>,
    /// Task sites, `[[site]]` tables (`at = [x, y]`, `robots = k`): the robots staff them
    /// instead of forming a chain (give these or a goal; docs/model.md, section 14).
    #[serde(default, rename = "site", skip_serializing_if = "Vec::is_empty")]
    pub sites: Vec<Site>,
    /// Whether the robots know that the goal is in sight of someone: `false` starts a team
    /// none of whose robots sees a goal, and each robot searches (docs/model.md, section
    /// 13) until it sees one or hears of a chain.
    #[serde(default = "known", skip_serializing_if = "is_true")]
    pub goal_known: bool,
    /// Seed of every random choice of the run.
    #[serde(default)]
    pub seed: u64,
    /// Simulated time limit of a run, seconds.
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// The robots.
    pub team: TeamFile,
    /// MRBP's parameters (the defaults of docs/model.md for what is left out).
    #[serde(default)]
    pub mrbp: MrbpParams,
    /// The radio medium.
    #[serde(default)]
    pub radio: RadioConfig,
    /// Faults injected into the run.
    #[serde(default, rename = "fault")]
    pub faults: Vec<FaultFile>,
}

fn default_duration() -> f64 {
    300.0
}

fn known() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// The `[team]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TeamFile {
    /// Number of robots in all.
    pub robots: usize,
    /// Fixed poses `[x, y, theta]` of the first robots; the rest are drawn from the seed.
    #[serde(default)]
    pub poses: Vec<[f64; 3]>,
    /// Random poses are drawn within this many metres of the start (anywhere on the floor
    /// without it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub around_start_m: Option<f64>,
}

/// One `[[fault]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultFile {
    /// Which robot to kill: an id, or `"cut-vertex"` for the robot whose loss breaks the chain.
    pub kill: KillTarget,
    /// For a robot id: the simulated time of the kill, seconds.
    #[serde(default)]
    pub at_s: Option<f64>,
    /// For `"cut-vertex"` and `"chain-member"`: seconds after the chain first stands.
    #[serde(default)]
    pub after_chain_s: Option<f64>,
    /// For `"chain-member"`: which robot of the standing chain, counted from the start side
    /// from 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub member: Option<u32>,
}

/// The robot a fault kills.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum KillTarget {
    /// A robot by its id.
    Robot(u32),
    /// The cut vertex of the standing chain, written `"cut-vertex"`.
    Named(CutVertex),
}

/// The named kill targets, `"cut-vertex"` and `"chain-member"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CutVertex {
    /// The robot whose loss breaks the standing chain.
    CutVertex,
    /// The robot at place `member` of the standing chain (from the start side).
    ChainMember,
}

/// A checked scenario: the map is loaded and every position fits on it.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The map's file, as the scenario names it joined to the scenario's folder.
    pub map_file: PathBuf,
    /// The map.
    pub map: GridMap,
    /// Seed of every random choice of the run.
    pub seed: u64,
    /// Simulated time limit of a run, seconds.
    pub duration_s: f64,
    /// MRBP's parameters, checked.
    pub mrbp: MrbpParams,
    /// The radio medium, checked.
    pub radio: RadioConfig,
    /// The start location.
    pub start: Point,
    /// The goal objects (at least one), in the file's order.
    pub goals: Vec<Point>,
    /// `false`: no robot sees a goal at the start, and the robots search for it.
    pub goal_known: bool,
    /// The task sites, when the robots staff sites instead of forming a chain (then
    /// `goals` is empty).
    pub sites: Vec<Site>,
    /// Every robot's initial pose, in id order.
    pub poses: Vec<Pose>,
    /// Checked faults.
    pub faults: Vec<Fault>,
}

/// A scenario file read and its map loaded, not yet checked: what an experiment varies
/// (seed, overrides, faults) before it [`resolve`](ScenarioSource::resolve)s each trial.
#[derive(Debug, Clone)]
pub struct ScenarioSource {
    /// The file it came from.
    pub path: PathBuf,
    /// The keys as written.
    pub file: ScenarioFile,
    /// The map the file names.
    pub map: GridMap,
}

impl ScenarioSource {
    /// Reads and parses a scenario file and loads its map.
    pub fn read(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            file: path.to_owned(),
            cause: source,
        })?;
        let file: ScenarioFile = toml::from_str(&text).map_err(|e| ScenarioError::Syntax {
            file: path.to_owned(),
            message: syntax_message(&text, &e),
        })?;
        let map = load_map(&map_file(path, &file)).map_err(|source| ScenarioError::Map {
            file: path.to_owned(),
            cause: source,
        })?;
        Ok(Self {
            path: path.to_owned(),
            file,
            map,
        })
    }

    /// `file` (this source's, or a variation of it) checked against the map, with the
    /// random poses drawn.
    pub fn resolve(&self, file: ScenarioFile) -> Result<Scenario, ScenarioError> {
        Scenario::resolve(self.path.clone(), file, self.map.clone())
    }
}

/// The map's file: the scenario's `map` joined to the scenario's folder.
fn map_file(scenario: &Path, file: &ScenarioFile) -> PathBuf {
    scenario.parent().unwrap_or(Path::new(".")).join(&file.map)
}

impl Scenario {
    /// Reads, parses and checks a scenario file; `seed` overrides the file's seed.
    pub fn load(path: &Path, seed: Option<u64>) -> Result<Self, ScenarioError> {
        let source = ScenarioSource::read(path)?;
        let mut file = source.file.clone();
        if let Some(seed) = seed {
            file.seed = seed;
        }
        source.resolve(file)
    }

    /// Checks a parsed scenario against its map and draws the random poses.
    fn resolve(path: PathBuf, file: ScenarioFile, map: GridMap) -> Result<Self, ScenarioError> {
        let field = |field: &str, reason: String| ScenarioError::Field {
            file: path.clone(),
            field: field.to_owned(),
            reason,
        };
        file.mrbp
            .check()
            .map_err(|e| field(&format!("mrbp.{}", e.field), e.reason))?;
        file.radio
            .check()
            .map_err(|e| field("radio", e.to_string()))?;
        if !(file.duration_s.is_finite() && file.duration_s > 0.0) {
            return Err(field(
                "duration_s",
                "must be a positive number of seconds".into(),
            ));
        }
        let start = checked_point(&map, file.start, "start").map_err(|r| field("start", r))?;
        let goals = checked_goals(&map, &file).map_err(|(name, reason)| field(&name, reason))?;
        if file.team.robots == 0 {
            return Err(field(
                "team.robots",
                "a team needs at least one robot".into(),
            ));
        }
        if file.team.poses.len() > file.team.robots {
            return Err(field(
                "team.poses",
                format!(
                    "{} fixed poses for a team of {} robots",
                    file.team.poses.len(),
                    file.team.robots
                ),
            ));
        }
        let poses = team_poses(&file, &map, start, &goals)
            .map_err(|(name, reason)| field(&name, reason))?;
        let faults = file
            .faults
            .iter()
            .enumerate()
            .map(|(i, f)| {
                checked_fault(f, file.team.robots).map_err(|r| field(&format!("fault[{i}]"), r))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Scenario {
            map_file: map_file(&path, &file),
            path,
            map,
            seed: file.seed,
            duration_s: file.duration_s,
            mrbp: file.mrbp,
            radio: file.radio,
            start,
            goals,
            goal_known: file.goal_known,
            sites: file.sites.clone(),
            poses,
            faults,
        })
    }

    /// Replaces the faults (a command line's `--kill`), checked as the file's are; the
    /// scenario the run folder keeps says the same.
    pub fn replace_faults(&mut self, faults: &[Fault]) -> Result<(), ScenarioError> {
        let written: Vec<FaultFile> = faults.iter().map(|&f| f.into()).collect();
        self.faults = written
            .iter()
            .enumerate()
            .map(|(i, f)| {
                checked_fault(f, self.poses.len()).map_err(|reason| ScenarioError::Field {
                    file: self.path.clone(),
                    field: format!("--kill[{i}]"),
                    reason,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    /// Builds the chain-of-sight model of this scenario (reading or writing `psi` in
    /// `cache_dir`) and checks that a chain can reach the goal at all.
    pub fn model(&self, cache_dir: Option<&Path>) -> Result<ChainOfSight, ScenarioError> {
        let field = |field: &str, reason: String| ScenarioError::Field {
            file: self.path.clone(),
            field: field.to_owned(),
            reason,
        };
        let model = ChainOfSight::build(
            self.map.clone(),
            self.start,
            self.mrbp.cos_params(),
            cache_dir,
        )
        .map_err(|e| field("start", e.to_string()))?;
        let model = match self.mrbp.root_place {
            true => model.with_root_places(self.goals.clone(), self.poses.len()),
            false => model,
        };
        for (i, &goal) in self.goals.iter().enumerate() {
            if minimal_chain(&model, &[goal]).is_none() {
                let name = match self.goals.len() {
                    1 => "goal".to_owned(),
                    _ => format!("goals[{i}]"),
                };
                return Err(field(
                    &name,
                    format!(
                        "no chain of sight from the start can reach the goal ({}, {}) with sight range {} m",
                        goal.x, goal.y, self.mrbp.sight_range
                    ),
                ));
            }
        }
        Ok(model)
    }

    /// Whether a chain-of-sight robot searches for the goal while it sees none and hears of
    /// no chain (docs/model.md, section 13): always when the goal is not known, and under
    /// `search_without_root` when it is (a team whose root is lost, or that hears none).
    pub fn robots_search(&self) -> bool {
        !self.goal_known || self.mrbp.search_without_root
    }

    /// The node configuration of robot `robot`: [`MrbpParams::site_node_config`] for a
    /// scenario of task sites, [`MrbpParams::node_config`] for a chain, each seeded from
    /// the scenario's seed and the robot.
    pub fn node_config(&self, robot: u32) -> mrbp_node::NodeConfig {
        let seed = crate::derive_seed(self.seed, "node", u64::from(robot));
        let config = match self.sites.is_empty() {
            true => self.mrbp.node_config(seed),
            false => self.mrbp.site_node_config(seed),
        };
        mrbp_node::NodeConfig {
            team_size: u32::try_from(self.poses.len()).ok(),
            ..config
        }
    }

    /// The task-site model of a scenario with `[[site]]` tables, on `geometry` (its
    /// [`model`](Self::model)); an error names the site that has no room for its robots.
    pub fn sites_model(&self, geometry: Arc<ChainOfSight>) -> Result<TaskSites, ScenarioError> {
        TaskSites::new(geometry, self.sites.clone()).map_err(|e| {
            let field = match e {
                SitesError::NoRoom { site, .. } | SitesError::NoRobots { site } => {
                    format!("site[{site}]")
                }
                SitesError::NoSites | SitesError::Kernel(_) => "site".to_owned(),
            };
            ScenarioError::Field {
                file: self.path.clone(),
                field,
                reason: e.to_string(),
            }
        })
    }

    /// The scenario as resolved, as TOML: the run folder keeps it, and `mrbp sim` on it
    /// repeats the run wherever the folder is. Every pose is fixed (the random ones as
    /// drawn), every parameter explicit, and the map's path absolute.
    pub fn to_toml(&self) -> String {
        let file = ScenarioFile {
            map: std::fs::canonicalize(&self.map_file).unwrap_or_else(|_| self.map_file.clone()),
            start: [self.start.x, self.start.y],
            goal: match self.goals.as_slice() {
                [one] => Some([one.x, one.y]),
                _ => None,
            },
            goals: match self.goals.as_slice() {
                [_] => Vec::new(),
                several => several.iter().map(|g| [g.x, g.y]).collect(),
            },
            goal_known: self.goal_known,
            sites: self.sites.clone(),
            seed: self.seed,
            duration_s: self.duration_s,
            team: TeamFile {
                robots: self.poses.len(),
                poses: self.poses.iter().map(|p| [p.x, p.y, p.theta]).collect(),
                around_start_m: None,
            },
            mrbp: self.mrbp.clone(),
            radio: self.radio.clone(),
            faults: self.faults.iter().map(|&f| f.into()).collect(),
        };
        // A ScenarioFile holds only strings, numbers, arrays and tables: it always serialises.
        toml::to_string_pretty(&file).unwrap_or_default()
    }
}

/// The goals of `goal` or `goals`, each checked (none for a scenario of task sites, whose
/// sites are checked instead); an error names the field.
fn checked_goals(map: &GridMap, file: &ScenarioFile) -> Result<Vec<Point>, (String, String)> {
    if !file.sites.is_empty() {
        return checked_sites(map, file).map(|()| Vec::new());
    }
    match (file.goal, file.goals.as_slice()) {
        (Some(_), [_, ..]) => Err(("goals".into(), "give `goal` or `goals`, not both".into())),
        (None, []) => Err((
            "goal".into(),
            "missing: give `goal = [x, y]` or `goals = [[x, y], ...]`".into(),
        )),
        (Some(goal), []) => Ok(vec![
            checked_point(map, goal, "goal").map_err(|r| ("goal".into(), r))?
        ]),
        (None, several) => several
            .iter()
            .enumerate()
            .map(|(i, &g)| {
                let name = format!("goals[{i}]");
                checked_point(map, g, "goal").map_err(|r| (name, r))
            })
            .collect(),
    }
}

/// Task sites: no goal beside them, each on the map and free, each needing a robot, and no
/// more robots needed than the team has.
fn checked_sites(map: &GridMap, file: &ScenarioFile) -> Result<(), (String, String)> {
    if file.goal.is_some() || !file.goals.is_empty() {
        let field = if file.goal.is_some() { "goal" } else { "goals" };
        return Err((
            field.into(),
            "a scenario of task sites ([[site]]) has no goal: give sites or a goal".into(),
        ));
    }
    for (i, site) in file.sites.iter().enumerate() {
        checked_point(map, site.at, "site").map_err(|r| (format!("site[{i}].at"), r))?;
        if site.robots == 0 {
            return Err((
                format!("site[{i}].robots"),
                "a site needs at least one robot".into(),
            ));
        }
    }
    let needed: u32 = file.sites.iter().map(|s| s.robots).sum();
    if needed as usize > file.team.robots {
        return Err((
            "team.robots".into(),
            format!(
                "the sites need {needed} robots, the team has {}",
                file.team.robots
            ),
        ));
    }
    Ok(())
}

pub(crate) fn checked_point(map: &GridMap, [x, y]: [f64; 2], what: &str) -> Result<Point, String> {
    let p = Point::new(x, y);
    if !(x.is_finite() && y.is_finite()) {
        return Err("must be two finite numbers [x, y]".into());
    }
    if map.cell_of(p).is_none() {
        let o = map.origin();
        let w = map.width() as f64 * map.resolution();
        let h = map.height() as f64 * map.resolution();
        return Err(format!(
            "the {what} ({x}, {y}) is off the map, which spans x {} to {} and y {} to {}",
            o.x,
            o.x + w,
            o.y,
            o.y + h
        ));
    }
    if !map.is_free_point(p) {
        return Err(format!("the {what} ({x}, {y}) is inside a wall"));
    }
    Ok(p)
}

/// Whether a robot's disc at `p` touches no occupied cell: the world's own test, so that a
/// scenario that passes here is one the world accepts.
pub(crate) fn body_fits(map: &GridMap, p: Point, radius: f64) -> bool {
    clearance(map, p, radius) >= radius
}

/// A field of the scenario file and why it is wrong.
type FieldError = (String, String);

/// The team's poses: the fixed ones checked, then random ones drawn from the seed. Robots
/// stand only where they can drive to the start's region from: a sealed pocket of free space
/// is no place for a robot of the team. When the goal is not known, no robot may see one.
fn team_poses(
    file: &ScenarioFile,
    map: &GridMap,
    start: Point,
    goals: &[Point],
) -> Result<Vec<Pose>, FieldError> {
    let radius = file.mrbp.robot_radius_m;
    let inflated = FreeSpace::inflate(map, radius);
    let free = match map.cell_of(start) {
        Some(c) => inflated.reachable_from(c),
        None => inflated,
    };
    let mut poses = fixed_poses(&file.team.poses, map, &free, radius)?;
    let sees_a_goal = |p: Point| {
        let range = file.mrbp.sight_range;
        goals.iter().find(|&&g| mrbp_cos::sees(map, p, g, range))
    };
    if !file.goal_known {
        hidden_from_goals(&poses, sees_a_goal)?;
    }
    let near_start = match file.team.around_start_m {
        Some(r) if !(r.is_finite() && r > 0.0) => {
            return Err((
                "team.around_start_m".into(),
                "must be a positive number of metres".into(),
            ))
        }
        Some(r) => r,
        None => f64::INFINITY,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(file.seed);
    let free_cells: Vec<usize> = (0..map.len())
        .filter(|&i| free.is_free(map.cell_at(i)))
        .filter(|&i| map.center_of(map.cell_at(i)).distance(start) <= near_start)
        .collect();
    if free_cells.is_empty() {
        let (name, within) = match file.team.around_start_m {
            Some(r) => ("team.around_start_m", format!(" within {r} m of the start")),
            None => ("map", String::new()),
        };
        return Err((
            name.into(),
            format!("the map has no free space a robot fits in{within}"),
        ));
    }
    while poses.len() < file.team.robots {
        let placed = (0..10_000).find_map(|_| {
            let cell = map.cell_at(free_cells[rng.random_range(0..free_cells.len())]);
            let position = map.center_of(cell);
            let theta = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            (body_fits(map, position, radius)
                && overlapping(&poses, position, radius).is_none()
                && (file.goal_known || sees_a_goal(position).is_none()))
            .then(|| Pose::new(position.x, position.y, theta))
        });
        let Some(pose) = placed else {
            return Err((
                "team.robots".into(),
                format!(
                    "no free pose left for robot {} of {}: more robots than free space{}",
                    poses.len(),
                    file.team.robots,
                    if file.goal_known {
                        ""
                    } else {
                        " out of sight of the goal"
                    }
                ),
            ));
        };
        poses.push(pose);
    }
    Ok(poses)
}

/// With `goal_known = false`: no fixed pose may see a goal.
fn hidden_from_goals<'g>(
    poses: &[Pose],
    sees_a_goal: impl Fn(Point) -> Option<&'g Point>,
) -> Result<(), FieldError> {
    for (i, pose) in poses.iter().enumerate() {
        if let Some(g) = sees_a_goal(pose.position()) {
            return Err((
                format!("team.poses[{i}]"),
                format!(
                    "robot {i} sees the goal ({}, {}), but goal_known = false: no robot may see a goal at the start",
                    g.x, g.y
                ),
            ));
        }
    }
    Ok(())
}

/// The poses the file fixes, each on the map, clear of walls and of the others, and in
/// `free` (the free space reachable from the start's region).
fn fixed_poses(
    given: &[[f64; 3]],
    map: &GridMap,
    free: &FreeSpace,
    radius: f64,
) -> Result<Vec<Pose>, FieldError> {
    let mut poses: Vec<Pose> = Vec::new();
    for (i, &[x, y, theta]) in given.iter().enumerate() {
        let wrong = |reason: String| (format!("team.poses[{i}]"), reason);
        let position = Point::new(x, y);
        if !(x.is_finite() && y.is_finite() && theta.is_finite()) {
            return Err(wrong("must be three finite numbers [x, y, theta]".into()));
        }
        if map.cell_of(position).is_none() {
            return Err(wrong(format!("({x}, {y}) is off the map")));
        }
        if !body_fits(map, position, radius) {
            return Err(wrong(format!(
                "({x}, {y}) is inside a wall or closer to one than the robot radius {radius} m"
            )));
        }
        if !free.is_free_point(position) {
            return Err(wrong(format!(
                "({x}, {y}) is sealed off: no path from there to the start's region"
            )));
        }
        if let Some(j) = overlapping(&poses, position, radius) {
            return Err(wrong(format!("robot {i} overlaps robot {j}")));
        }
        poses.push(Pose::new(x, y, theta));
    }
    Ok(poses)
}

fn overlapping(poses: &[Pose], p: Point, radius: f64) -> Option<usize> {
    poses
        .iter()
        .position(|q| q.position().distance(p) < 2.0 * radius + 1e-9)
}

impl From<Fault> for FaultFile {
    fn from(fault: Fault) -> Self {
        let (kill, at_s, after_chain_s, member) = match fault {
            Fault::KillRobot { robot, at_s } => (KillTarget::Robot(robot), Some(at_s), None, None),
            Fault::KillCutVertex { after_chain_s } => (
                KillTarget::Named(CutVertex::CutVertex),
                None,
                Some(after_chain_s),
                None,
            ),
            Fault::KillChainMember {
                member,
                after_chain_s,
            } => (
                KillTarget::Named(CutVertex::ChainMember),
                None,
                Some(after_chain_s),
                Some(member),
            ),
        };
        FaultFile {
            kill,
            at_s,
            after_chain_s,
            member,
        }
    }
}

fn checked_fault(f: &FaultFile, robots: usize) -> Result<Fault, String> {
    if f.member.is_some() && f.kill != KillTarget::Named(CutVertex::ChainMember) {
        return Err("`member` belongs to kill = \"chain-member\" only".into());
    }
    match (f.kill, f.at_s, f.after_chain_s) {
        (KillTarget::Robot(id), Some(at_s), None) => {
            if id as usize >= robots {
                return Err(format!(
                    "kill = {id}, but the team has robots 0 to {}",
                    robots - 1
                ));
            }
            if !(at_s.is_finite() && at_s >= 0.0) {
                return Err("at_s must be a non-negative number of seconds".into());
            }
            Ok(Fault::KillRobot { robot: id, at_s })
        }
        (KillTarget::Named(CutVertex::CutVertex), None, Some(after)) => {
            if !(after.is_finite() && after >= 0.0) {
                return Err("after_chain_s must be a non-negative number of seconds".into());
            }
            Ok(Fault::KillCutVertex {
                after_chain_s: after,
            })
        }
        (KillTarget::Named(CutVertex::ChainMember), None, Some(after)) => {
            if !(after.is_finite() && after >= 0.0) {
                return Err("after_chain_s must be a non-negative number of seconds".into());
            }
            let member = f
                .member
                .ok_or("kill = \"chain-member\" needs `member` (0: the robot nearest the start)")?;
            if member as usize >= robots {
                return Err(format!(
                    "member = {member}, but the team has {robots} robots"
                ));
            }
            Ok(Fault::KillChainMember {
                member,
                after_chain_s: after,
            })
        }
        (KillTarget::Robot(_), _, _) => {
            Err("a kill by robot id needs `at_s` (and no `after_chain_s`)".into())
        }
        (KillTarget::Named(_), _, _) => Err(
            "kill = \"cut-vertex\" or \"chain-member\" needs `after_chain_s` (and no `at_s`)"
                .into(),
        ),
    }
}

/// The parser's message with the line and column of the error, when it knows them.
fn syntax_message(text: &str, err: &toml::de::Error) -> String {
    match err.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {}", err.message())
        }
        None => err.message().to_owned(),
    }
}
