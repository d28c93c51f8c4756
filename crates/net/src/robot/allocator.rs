//! What allocates a robot process: its MRBP node (over a chain of sight, or over task
//! sites), or its CBBA agent. All are sans-IO and take the same inputs (sensing, datagrams,
//! time); the process drives each the same way.

use mrbp_cos::GoalsInView;
use mrbp_node::{Counters, Destination, Instant, Transmit};
use mrbp_sim::cbba_robot::CbbaRobot;
use mrbp_sim::node_robot::NodeRobot;
use mrbp_sim::robot::RobotEvent;
use mrbp_sim::world::{LaserScan, Pose};

use crate::peer::Peer;

/// A robot process's allocator.
pub(super) enum Allocator {
    /// The robot's MRBP node and observation builder, for either problem.
    Mrbp(Box<NodeRobot<Peer>>),
    /// The robot's CBBA agent. Its bulletins are broadcasts through the world's relay, which
    /// names each sender's robot id (a datagram straight from a socket names no robot and is
    /// dropped; the agent counts the bulletins it refuses); it counts them as the node counts
    /// its shares.
    Cbba {
        /// The agent and its scores.
        bidder: Box<CbbaRobot>,
        /// Bulletins sent.
        sent: u64,
    },
}

impl Allocator {
    /// When the allocator's next timer is due.
    pub fn poll_timeout(&self) -> Option<Instant> {
        match self {
            Allocator::Mrbp(robot) => robot.poll_timeout(),
            Allocator::Cbba { bidder, .. } => {
                Some(Instant::from_micros(bidder.agent().poll_timeout()))
            }
        }
    }

    /// Runs the timers due at `now`.
    pub fn handle_timeout(&mut self, now: Instant) {
        match self {
            Allocator::Mrbp(robot) => robot.handle_timeout_if_due(now),
            Allocator::Cbba { bidder, .. } => {
                if bidder.agent().poll_timeout() <= now.as_micros() {
                    bidder.agent_mut().handle_timeout(now.as_micros());
                }
            }
        }
    }

    /// The robot sensed at `now`.
    pub fn sense(&mut self, now: Instant, pose: Pose, goals: &GoalsInView, scan: &LaserScan) {
        match self {
            Allocator::Mrbp(robot) => {
                if robot.observation_due(now) {
                    robot.sense(now, pose, goals, scan);
                }
            }
            Allocator::Cbba { bidder, .. } => bidder.sense(now, pose.position()),
        }
    }

    /// A datagram from `from`. A CBBA bulletin is taken only from a robot the relay names.
    pub fn handle_datagram(&mut self, now: Instant, from: Peer, bytes: &[u8]) {
        match self {
            Allocator::Mrbp(robot) => robot.handle_datagram(now, from, bytes),
            Allocator::Cbba { bidder, .. } => {
                if let Peer::Robot(j) = from {
                    // A refused bulletin is counted by the agent and changes nothing.
                    let _ = (bidder.agent_mut()).handle_datagram(now.as_micros(), j, bytes);
                }
            }
        }
    }

    /// What the allocator sends now.
    pub fn poll_transmit(&mut self, now: Instant) -> Option<Transmit<Peer>> {
        match self {
            Allocator::Mrbp(robot) => robot.poll_transmit(now),
            Allocator::Cbba { bidder, sent, .. } => {
                let payload = bidder.agent_mut().poll_transmit(now.as_micros())?;
                *sent += 1;
                Some(Transmit {
                    destination: Destination::Broadcast,
                    payload,
                })
            }
        }
    }

    /// The next event a driver acts on.
    pub fn poll_event(&mut self) -> Option<RobotEvent> {
        match self {
            Allocator::Mrbp(robot) => robot.poll_event(),
            Allocator::Cbba { bidder, .. } => bidder.poll_target().map(RobotEvent::Target),
        }
    }

    /// The counters the world adds up: the node's, or the agent's bulletins as shares.
    pub fn counters(&self) -> Counters {
        match self {
            Allocator::Mrbp(robot) => robot.counters().clone(),
            Allocator::Cbba { sent, .. } => {
                let mut counters = Counters::default();
                counters.shares_sent = *sent;
                counters
            }
        }
    }
}
