//! One robot's MRBP side as both drivers run it: its [`Node`], the observation it builds
//! from its sensing ([`observation`]: its position, whether it sees the goal, what its laser
//! rules out, remembered for [`BLOCKED_HOLD_S`]), handed to the node at most every observe
//! period, and the node's events turned into what a driver acts on: a target in metres to
//! drive to, and the events a run logs.
//!
//! The simulator's trial runner and a robot process over UDP each hold one `Robot` per robot
//! and differ only in where datagrams, time and sensing come from.
//!
//! ```
//! use std::path::Path;
//! use std::sync::Arc;
//! use mrbp_node::{Instant, RobotId};
//! use mrbp_sim::robot::{Robot, RobotEvent};
//! use mrbp_sim::world::World;
//! use mrbp_sim::Scenario;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper-1.toml");
//! let scenario = Scenario::load(Path::new(path), None)?;
//! let model = Arc::new(scenario.model(None)?);
//! let world = World::new(scenario.map.clone(), scenario.mrbp.world_config(), &scenario.poses)?;
//! let config = scenario.mrbp.node_config(7);
//! let mut robot: Robot<u32> = Robot::new(RobotId(0), config, model, Instant::ZERO, 0.5)?;
//! robot.sense(Instant::ZERO, world.pose(0), &world.goals_seen(0, &scenario.goals), &world.scan(0));
//! // Its first observation gives it an allocation: a target to drive to.
//! let mut targets = std::iter::from_fn(|| robot.poll_event())
//!     .filter(|e| matches!(e, RobotEvent::Target(_)));
//! assert!(targets.next().is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use mrbp_cos::{
    rally_factor, ChainOfSight, CosObservation, Exploration, GoalsInView, LocationId, Point,
};
use mrbp_node::{ConfigError, Event, Instant, Node, NodeConfig, RobotId};

use crate::sensing::{observation, BlockedMemory, BLOCKED_HOLD_S};
use crate::trial::EventKind;
use crate::world::{LaserScan, Pose};

/// One robot's node and observation builder.
pub struct Robot<P: Copy + Eq + Ord> {
    node: Node<ChainOfSight, P>,
    model: Arc<ChainOfSight>,
    blocked: BlockedMemory,
    observe_period_us: u64,
    next_observe_us: u64,
    /// The last observation handed to the node, whose distances a robot that has not moved
    /// reuses.
    last: Option<CosObservation>,
    /// What the robot has seen, when it searches for a goal nobody knows the place of.
    exploration: Option<Exploration>,
    /// The pull toward a chain out of radio range, and the location it pulls to.
    rally: Option<(usize, Arc<Vec<f32>>)>,
}

/// What the node's events mean to a driver.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotEvent {
    /// The allocation moved: drive to this location (`None`: hold no place, stay where it
    /// is; a chain-of-sight robot always holds one, a robot of task sites staffing none
    /// does not).
    Target(Option<Point>),
    /// Something a run logs (a neighbour up or down, a new role).
    Log(EventKind),
    /// A belief or message fell back to uniform (counted, not logged).
    Degenerate,
}

impl<P: Copy + Eq + Ord> Robot<P> {
    /// Robot `id` with its node configured by `config`, started at `now`; it hands its node
    /// an observation at most every `observe_period_s`.
    pub fn new(
        id: RobotId,
        config: NodeConfig,
        model: Arc<ChainOfSight>,
        now: Instant,
        observe_period_s: f64,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            node: Node::new(id, config, model.clone(), now)?,
            model,
            blocked: BlockedMemory::new(BLOCKED_HOLD_S),
            observe_period_us: (observe_period_s * 1e6).round() as u64,
            next_observe_us: 0,
            last: None,
            exploration: None,
            rally: None,
        })
    }

    /// This robot searches for the goal (a scenario with `goal_known = false`): until it sees
    /// a goal or hears of a chain, its observations carry the exploration factor of what it
    /// has seen (docs/model.md, section 13).
    pub fn searching(mut self) -> Self {
        self.exploration = Some(Exploration::new(&self.model));
        self
    }

    /// The robot sensed at `now`: its pose, the goals it sees, its latest scan. The node
    /// gets an observation when one is due.
    pub fn sense(&mut self, now: Instant, pose: Pose, goals: &GoalsInView, scan: &LaserScan) {
        let now_us = now.as_micros();
        if now_us < self.next_observe_us {
            return;
        }
        self.next_observe_us = now_us.saturating_add(self.observe_period_us);
        let t = now_us as f64 * 1e-6;
        let previous = self.last.as_ref();
        let o = observation(
            &self.model,
            previous,
            pose,
            goals.clone(),
            scan,
            &mut self.blocked,
            t,
        );
        let o = match &mut self.exploration {
            Some(e) if goals.is_empty() && !self.node.hears_a_chain() => {
                e.look_from(&self.model, pose.position());
                // Where lower-numbered neighbours are heading will be seen by them.
                let me = self.node.id();
                let others: Vec<LocationId> = (self.node.neighbours().into_iter())
                    .filter(|&j| j < me)
                    .filter_map(|j| self.node.neighbour_allocation(j))
                    .map(|a| LocationId(a as u32))
                    .collect();
                o.exploring(e.factor_beside(&self.model, &others))
            }
            _ => match self.node.chain_beyond_range().filter(|_| goals.is_empty()) {
                Some(place) => o.exploring(self.rally_toward(place)),
                None => o,
            },
        };
        self.last = Some(o.clone());
        self.node.observe(now, o);
    }

    /// The factor that pulls this robot toward location `place` (docs/model.md, section
    /// 13), the same `Arc` while the place is the same, so that the node keeps its evidence.
    fn rally_toward(&mut self, place: usize) -> Arc<Vec<f32>> {
        match &self.rally {
            Some((p, factor)) if *p == place => factor.clone(),
            _ => {
                let factor = Arc::new(rally_factor(&self.model, LocationId(place as u32)));
                self.rally = Some((place, factor.clone()));
                factor
            }
        }
    }

    /// Whether an observation is due at `now` (a driver that builds a scan only for the node
    /// asks first).
    pub fn observation_due(&self, now: Instant) -> bool {
        now.as_micros() >= self.next_observe_us
    }

    /// The next node event, as a driver acts on it.
    pub fn poll_event(&mut self) -> Option<RobotEvent> {
        let event = self.node.poll_event()?;
        Some(match event {
            Event::AllocationChanged { to, .. } => {
                RobotEvent::Target(Some(self.model.lattice().point(LocationId(to as u32))))
            }
            Event::NeighbourUp(j) => RobotEvent::Log(EventKind::NeighbourUp { neighbour: j.0 }),
            Event::NeighbourDown(j) => RobotEvent::Log(EventKind::NeighbourDown { neighbour: j.0 }),
            Event::RoleChanged { to, .. } => RobotEvent::Log(EventKind::Role {
                stage: to.stage(),
                predecessor: to.predecessor().map(|p| p.0),
            }),
            Event::DegenerateUpdate => RobotEvent::Degenerate,
        })
    }

    /// The node, for its timers, datagrams and counters.
    pub fn node(&self) -> &Node<ChainOfSight, P> {
        &self.node
    }

    /// The node, to drive it.
    pub fn node_mut(&mut self) -> &mut Node<ChainOfSight, P> {
        &mut self.node
    }
}
