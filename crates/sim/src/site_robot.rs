//! One robot of the task-site problem as the simulator drives it: its [`Node`] over
//! [`TaskSites`], the observation it hands the node (its geodesic distance to every site) at
//! most every observe period, and the place it drives to: the site its belief picks, on the
//! place of its rank among the robots it knows staff that site too.
//!
//! ```
//! use std::sync::Arc;
//! use mrbp_cos::{floor, ChainOfSight, CosParams, Point};
//! use mrbp_node::{Instant, NodeConfig, RobotId};
//! use mrbp_sim::robot::RobotEvent;
//! use mrbp_sim::site_robot::SiteRobot;
//! use mrbp_sim::world::{LaserScan, Pose};
//! use mrbp_sites::{Site, TaskSites};
//!
//! let geometry = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)?;
//! let sites = vec![Site { at: [10.0, 10.0], robots: 1 }];
//! let model = Arc::new(TaskSites::new(Arc::new(geometry), sites)?);
//! let mut robot: SiteRobot<u32> = SiteRobot::new(RobotId(0), NodeConfig::default(), model, Instant::ZERO, 0.5)?;
//! let pose = Pose::new(4.0, 10.0, 0.0);
//! // A scan of no beams: it sees nothing in the way.
//! let scan = LaserScan { angle_min: 0.0, angle_increment: 0.0, range_max: 8.0, ranges: vec![] };
//! robot.sense(Instant::ZERO, pose, &scan);
//! // Alone, it takes the site: a place to drive to.
//! let target = std::iter::from_fn(|| robot.poll_event())
//!     .find_map(|e| match e { RobotEvent::Target(t) => t, _ => None });
//! assert!(target.unwrap().distance(Point::new(10.0, 10.0)) < 1.5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use mrbp_cos::{LocationId, Point};
use mrbp_node::{ConfigError, Event, Instant, Node, NodeConfig, RobotId};
use mrbp_sites::{SiteObservation, TaskSites};

use crate::robot::RobotEvent;
use crate::sensing::{blocked_locations, BlockedMemory, BLOCKED_HOLD_S};
use crate::trial::EventKind;
use crate::world::{LaserScan, Pose};

/// One robot's node over the task sites, and the place it last drove to; `P` is how its
/// driver names a sender (a robot index in the simulator, a peer over UDP).
pub struct SiteRobot<P: Copy + Eq + Ord> {
    node: Node<TaskSites, P>,
    model: Arc<TaskSites>,
    observe_period_us: u64,
    next_observe_us: u64,
    /// The last observation and where it was made: a robot that has not moved reuses it.
    last: Option<(Point, SiteObservation)>,
    /// The place handed to the driver last (`None`: none, or no site).
    place: Option<LocationId>,
    /// The places its laser found a body on, recently.
    blocked: BlockedMemory,
    /// What `blocked` remembers now, ascending.
    bodies_at: Vec<LocationId>,
    events: std::collections::VecDeque<RobotEvent>,
}

impl<P: Copy + Eq + Ord> SiteRobot<P> {
    /// Robot `id` with its node configured by `config`, started at `now`; it hands its node
    /// an observation at most every `observe_period_s`.
    pub fn new(
        id: RobotId,
        config: NodeConfig,
        model: Arc<TaskSites>,
        now: Instant,
        observe_period_s: f64,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            node: Node::new(id, config, model.clone(), now)?,
            model,
            observe_period_us: (observe_period_s * 1e6).round() as u64,
            next_observe_us: 0,
            last: None,
            place: None,
            blocked: BlockedMemory::new(BLOCKED_HOLD_S),
            bodies_at: Vec::new(),
            events: Default::default(),
        })
    }

    /// Whether an observation is due at `now`.
    pub fn observation_due(&self, now: Instant) -> bool {
        now.as_micros() >= self.next_observe_us
    }

    /// The robot stands at `pose` at `now` with its latest laser scan: the node gets an
    /// observation when one is due, and the robot a place its laser finds no body on.
    pub fn sense(&mut self, now: Instant, pose: Pose, scan: &LaserScan) {
        if !self.observation_due(now) {
            return;
        }
        self.next_observe_us = now.as_micros().saturating_add(self.observe_period_us);
        let position = pose.position();
        let observation = match &self.last {
            Some((p, o)) if *p == position => o.clone(),
            _ => self.model.observe(position),
        };
        self.last = Some((position, observation.clone()));
        let seen = blocked_locations(self.model.geometry(), pose, scan);
        self.bodies_at = self.blocked.remember(now.as_micros() as f64 * 1e-6, seen);
        self.node.observe(now, observation);
        self.drain_node();
        // The neighbours at its site may have changed: its rank among them, and its place.
        self.update_place();
    }

    /// The next event, as a driver acts on it.
    pub fn poll_event(&mut self) -> Option<RobotEvent> {
        self.drain_node();
        self.events.pop_front()
    }

    /// The node's events turned into the driver's, the place updated with the allocation.
    fn drain_node(&mut self) {
        while let Some(event) = self.node.poll_event() {
            let e = match event {
                Event::AllocationChanged { .. } => {
                    self.update_place();
                    continue;
                }
                Event::NeighbourUp(j) => RobotEvent::Log(EventKind::NeighbourUp { neighbour: j.0 }),
                Event::NeighbourDown(j) => {
                    RobotEvent::Log(EventKind::NeighbourDown { neighbour: j.0 })
                }
                Event::RoleChanged { to, .. } => RobotEvent::Log(EventKind::Role {
                    stage: to.stage(),
                    predecessor: to.predecessor().map(|p| p.0),
                }),
                Event::DegenerateUpdate => RobotEvent::Degenerate,
            };
            self.events.push_back(e);
        }
    }

    /// The place of its site it should stand on now; a new one is an event.
    fn update_place(&mut self) {
        let place = self
            .node
            .allocation()
            .filter(|&s| s < self.model.idle())
            .map(|site| {
                let me = self.node.id();
                let others: Vec<u32> = (self.node.neighbours().into_iter())
                    .filter(|&j| self.node.neighbour_allocation(j) == Some(site))
                    .map(|j| j.0)
                    .collect();
                self.model.place_at(site, me.0, &others, &self.bodies_at)
            });
        if place != self.place {
            self.place = place;
            let lattice = self.model.geometry().lattice();
            self.events
                .push_back(RobotEvent::Target(place.map(|id| lattice.point(id))));
        }
    }

    /// The node, for its timers, datagrams and counters.
    pub fn node(&self) -> &Node<TaskSites, P> {
        &self.node
    }

    /// The node, to drive it.
    pub fn node_mut(&mut self) -> &mut Node<TaskSites, P> {
        &mut self.node
    }
}
