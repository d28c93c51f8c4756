//! The robots a trial runs MRBP nodes for: chain-of-sight robots or task-site robots. The
//! same node code runs both; only what a robot observes and where it drives differ.

use mrbp_node::{Instant, Transmit};

use crate::plan_in_place::{snapshot, BeliefSnapshot};
use crate::robot::{Robot, RobotEvent};
use crate::site_robot::SiteRobot;
use crate::world::{LaserScan, Pose};

/// One robot's MRBP side, for either problem.
pub(super) enum NodeRobot {
    /// A chain-of-sight robot.
    Chain(Box<Robot<u32>>),
    /// A robot staffing task sites.
    Sites(Box<SiteRobot<u32>>),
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

impl NodeRobot {
    pub fn observation_due(&self, now: Instant) -> bool {
        match self {
            NodeRobot::Chain(r) => r.observation_due(now),
            NodeRobot::Sites(r) => r.observation_due(now),
        }
    }

    /// What the robot senses at `now` (a task-site robot needs no goal).
    pub fn sense(&mut self, now: Instant, pose: Pose, goal_seen: Option<u32>, scan: &LaserScan) {
        match self {
            NodeRobot::Chain(r) => r.sense(now, pose, goal_seen, scan),
            NodeRobot::Sites(r) => r.sense(now, pose, scan),
        }
    }

    pub fn handle_datagram(&mut self, now: Instant, from: u32, bytes: &[u8]) {
        on_node!(self, node => node.handle_datagram(now, from, bytes))
    }

    /// Runs the node's timers when they are due.
    pub fn handle_timeout_if_due(&mut self, now: Instant) {
        on_node!(self, node => if node.poll_timeout().is_some_and(|due| due <= now) {
            node.handle_timeout(now);
        })
    }

    pub fn poll_transmit(&mut self, now: Instant) -> Option<Transmit<u32>> {
        on_node!(self, node => node.poll_transmit(now))
    }

    pub fn poll_event(&mut self) -> Option<RobotEvent> {
        match self {
            NodeRobot::Chain(r) => r.poll_event(),
            NodeRobot::Sites(r) => r.poll_event(),
        }
    }

    /// Datagrams the node dropped.
    pub fn dropped_total(&self) -> u64 {
        match self {
            NodeRobot::Chain(r) => r.node().counters().dropped_total(),
            NodeRobot::Sites(r) => r.node().counters().dropped_total(),
        }
    }

    /// The belief over locations, for the pictures and the viewer: chain-of-sight robots only.
    pub fn beliefs(&self) -> Option<BeliefSnapshot> {
        match self {
            NodeRobot::Chain(r) => Some(snapshot(r.node())),
            NodeRobot::Sites(_) => None,
        }
    }
}
