//! One robot's MRBP side for either problem of a scenario, as both drivers (the simulator's
//! trial runner and a robot process over UDP) run it: a chain-of-sight [`Robot`] (searching
//! for the goal when nobody knows its place) or a task-site [`SiteRobot`]. The same node code
//! runs both; only what a robot observes and where it drives differ. `P` is how the driver
//! names a sender.
//!
//! ```
//! use std::path::Path;
//! use std::sync::Arc;
//! use mrbp_node::Instant;
//! use mrbp_sim::node_robot::NodeRobot;
//! use mrbp_sim::robot::RobotEvent;
//! use mrbp_sim::world::World;
//! use mrbp_sim::Scenario;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sites/four-sites.toml");
//! let scenario = Scenario::load(Path::new(path), None)?;
//! let model = Arc::new(scenario.model(None)?);
//! let sites = Arc::new(scenario.sites_model(model.clone())?);
//! let config = scenario.node_config(0);
//! let mut robot: NodeRobot<u32> =
//!     NodeRobot::new(&model, Some(&sites), false, 0, config, Instant::ZERO, 0.5)?;
//! let world = World::new(scenario.map.clone(), scenario.mrbp.world_config(), &scenario.poses)?;
//! let no_goal = mrbp_cos::GoalsInView::none();
//! robot.sense(Instant::ZERO, world.pose(0), &no_goal, &world.scan(0));
//! // Alone, it takes a site: a place to drive to.
//! let target = std::iter::from_fn(|| robot.poll_event())
//!     .find_map(|e| match e { RobotEvent::Target(t) => t, _ => None });
//! assert!(target.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use mrbp_cos::{ChainOfSight, GoalsInView};
use mrbp_node::{ConfigError, Counters, Instant, NodeConfig, RobotId, Transmit};
use mrbp_sites::TaskSites;

use crate::plan_in_place::{snapshot, BeliefSnapshot};
use crate::robot::{Robot, RobotEvent};
use crate::site_robot::SiteRobot;
use crate::world::{LaserScan, Pose};

/// One robot's MRBP side, for either problem.
pub enum NodeRobot<P: Copy + Eq + Ord> {
    /// A chain-of-sight robot.
    Chain(Box<Robot<P>>),
    /// A robot staffing task sites.
    Sites(Box<SiteRobot<P>>),
}

/// The same call on the node of either kind of robot.
macro_rules! on_node {
    ($robot:expr, $node:ident => $call:expr) => {
        match $robot {
            NodeRobot::Chain(r) => {
                let $node = r.node_mut();
                $call
            }
            NodeRobot::Sites(r) => {
                let $node = r.node_mut();
                $call
            }
        }
    };
}

impl<P: Copy + Eq + Ord> NodeRobot<P> {
    /// Robot `id`, its node configured by `config` (a scenario's is
    /// [`Scenario::node_config`](crate::Scenario::node_config)), started at `now`, observing
    /// at most every `observe_period_s`: a task-site robot when `sites` are given (a
    /// scenario's [`sites_model`](crate::Scenario::sites_model)), else a chain-of-sight robot
    /// over `model`, searching for the goal when `searching` (nobody knows its place).
    pub fn new(
        model: &Arc<ChainOfSight>,
        sites: Option<&Arc<TaskSites>>,
        searching: bool,
        id: u32,
        config: NodeConfig,
        now: Instant,
        observe_period_s: f64,
    ) -> Result<Self, ConfigError> {
        let id = RobotId(id);
        if let Some(sites) = sites {
            let robot = SiteRobot::new(id, config, sites.clone(), now, observe_period_s)?;
            return Ok(NodeRobot::Sites(Box::new(robot)));
        }
        let robot = Robot::new(id, config, model.clone(), now, observe_period_s)?;
        Ok(NodeRobot::Chain(Box::new(if searching {
            robot.searching()
        } else {
            robot
        })))
    }

    /// Whether an observation is due at `now`.
    pub fn observation_due(&self, now: Instant) -> bool {
        match self {
            NodeRobot::Chain(r) => r.observation_due(now),
            NodeRobot::Sites(r) => r.observation_due(now),
        }
    }

    /// What the robot senses at `now` (a task-site robot needs no goal).
    pub fn sense(&mut self, now: Instant, pose: Pose, goals: &GoalsInView, scan: &LaserScan) {
        match self {
            NodeRobot::Chain(r) => r.sense(now, pose, goals, scan),
            NodeRobot::Sites(r) => r.sense(now, pose, scan),
        }
    }

    /// A datagram from `from`.
    pub fn handle_datagram(&mut self, now: Instant, from: P, bytes: &[u8]) {
        on_node!(self, node => node.handle_datagram(now, from, bytes))
    }

    /// When the node's next timer is due.
    pub fn poll_timeout(&self) -> Option<Instant> {
        match self {
            NodeRobot::Chain(r) => r.node().poll_timeout(),
            NodeRobot::Sites(r) => r.node().poll_timeout(),
        }
    }

    /// Runs the node's timers when they are due.
    pub fn handle_timeout_if_due(&mut self, now: Instant) {
        on_node!(self, node => if node.poll_timeout().is_some_and(|due| due <= now) {
            node.handle_timeout(now);
        })
    }

    /// What the node sends now.
    pub fn poll_transmit(&mut self, now: Instant) -> Option<Transmit<P>> {
        on_node!(self, node => node.poll_transmit(now))
    }

    /// The next event, as a driver acts on it.
    pub fn poll_event(&mut self) -> Option<RobotEvent> {
        match self {
            NodeRobot::Chain(r) => r.poll_event(),
            NodeRobot::Sites(r) => r.poll_event(),
        }
    }

    /// The node's counters.
    pub fn counters(&self) -> &Counters {
        match self {
            NodeRobot::Chain(r) => r.node().counters(),
            NodeRobot::Sites(r) => r.node().counters(),
        }
    }

    /// The belief over locations, for the pictures and the viewer: chain-of-sight robots
    /// only (a task-site robot's states are sites, not locations).
    pub fn beliefs(&self) -> Option<BeliefSnapshot> {
        match self {
            NodeRobot::Chain(r) => Some(snapshot(r.node())),
            NodeRobot::Sites(_) => None,
        }
    }
}
