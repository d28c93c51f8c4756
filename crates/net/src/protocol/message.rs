//! The messages of the world protocol (see the table in [`super`]).

use mrbp_cos::GoalsInView;
use mrbp_node::Counters;
use mrbp_sim::nav::Recovery;
use mrbp_sim::trial::EventKind;
use serde::{Deserialize, Serialize};

use super::{ControlToken, DecodeError, Rejections};
use crate::clock::time_scale_ok;

/// The most beams a scan may carry (a world scans 181).
pub const MAX_BEAMS: usize = 1024;

/// A message to the world server.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ToWorld {
    /// "I am robot `id`": registers the sender's address as that robot's.
    Hello {
        /// The robot's id, an index into the scenario's team.
        id: u32,
    },
    /// Drive with this unicycle command until the next one (or 0.5 s sim, then stop).
    Drive {
        /// Forward speed, m/s.
        v: f64,
        /// Turn rate, rad/s.
        w: f64,
    },
    /// The robot's running totals.
    Status(RobotStatus),
    /// Something that happened on the robot, for the run's event log.
    Note {
        /// Sim time of the event, microseconds.
        time_us: u64,
        /// What happened.
        event: NetEvent,
    },
    /// Relay mode: put this MRBP datagram on the simulated radio.
    Radio {
        /// The recipient robot, `None` for a broadcast.
        to: Option<u32>,
        /// The MRBP datagram as the node encoded it.
        payload: Vec<u8>,
    },
}

/// A message to a robot process.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ToRobot {
    /// The answer to a hello.
    Welcome {
        /// The id the robot said hello with.
        id: u32,
        /// The world's clock, sim microseconds (0 until every robot has said hello).
        time_us: u64,
        /// The world's time step, sim microseconds.
        dt_us: u64,
        /// Sim seconds per wall second.
        time_scale: f64,
        /// Robots in the team.
        robots: u32,
    },
    /// What the robot senses now.
    Sense {
        /// The world's clock, sim microseconds.
        time_us: u64,
        /// Pose `[x, y, theta]` in the map frame (perfect localisation, as in the paper).
        pose: [f64; 3],
        /// A laser sweep, when one is due (10 Hz sim).
        scan: Option<Scan>,
        /// The goals the robot sees, their indices in the scenario's goals (judged with the
        /// scan; empty: it sees none, or no scan is due).
        goals_seen: GoalsInView,
    },
    /// Relay mode: an MRBP datagram the radio delivered.
    Deliver {
        /// The sender robot.
        from: u32,
        /// The datagram, as sent.
        payload: Vec<u8>,
    },
    /// The run is over: report a last status and exit.
    Shutdown {
        /// The launcher's control token, when it gave one (a robot holding a token obeys
        /// only a shutdown that carries it).
        token: Option<ControlToken>,
    },
}

impl ToWorld {
    /// Whether the decoded message makes sense (finite coordinates); the receiver drops one
    /// that does not as a bad datagram.
    pub fn check(&self) -> Result<(), DecodeError> {
        match self {
            ToWorld::Note {
                event: NetEvent::Allocation([x, y]),
                ..
            } if !(x.is_finite() && y.is_finite()) => {
                Err(DecodeError::Invalid("allocation off the map"))
            }
            _ => Ok(()),
        }
    }
}

impl ToRobot {
    /// Whether the decoded message makes sense (a sane time scale, a finite pose, a scan
    /// with finite fields and at most [`MAX_BEAMS`] beams); the receiver drops one that does
    /// not as a bad datagram.
    pub fn check(&self) -> Result<(), DecodeError> {
        match self {
            ToRobot::Welcome { time_scale, .. } if !time_scale_ok(*time_scale) => {
                Err(DecodeError::Invalid("time scale out of range"))
            }
            ToRobot::Sense { pose, .. } if !pose.iter().all(|v| v.is_finite()) => {
                Err(DecodeError::Invalid("pose not finite"))
            }
            ToRobot::Sense {
                scan: Some(scan), ..
            } => scan.check(),
            _ => Ok(()),
        }
    }

    /// This message with its scan's ranges brought into `[0, range_max]` (after
    /// [`check`](Self::check)).
    pub fn clamped(mut self) -> Self {
        if let ToRobot::Sense {
            scan: Some(scan), ..
        } = &mut self
        {
            let max = scan.range_max as f32;
            for r in &mut scan.ranges {
                *r = r.clamp(0.0, max);
            }
        }
        self
    }
}

/// One laser sweep, as [`mrbp_sim::world::LaserScan`] lays it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scan {
    /// Angle of the first beam relative to the heading, radians.
    pub angle_min: f64,
    /// Angle between beams, radians.
    pub angle_increment: f64,
    /// Range of a beam that hits nothing, metres.
    pub range_max: f64,
    /// Every beam's range, metres.
    pub ranges: Vec<f32>,
}

impl Scan {
    /// Finite angles, a positive finite maximum range, finite ranges, at most
    /// [`MAX_BEAMS`] beams.
    pub fn check(&self) -> Result<(), DecodeError> {
        if self.ranges.len() > MAX_BEAMS {
            return Err(DecodeError::Invalid("too many beams"));
        }
        if !(self.angle_min.is_finite() && self.angle_increment.is_finite()) {
            return Err(DecodeError::Invalid("scan angles not finite"));
        }
        if !(self.range_max.is_finite() && self.range_max > 0.0 && self.range_max <= 1e6) {
            return Err(DecodeError::Invalid("scan range out of bounds"));
        }
        if !self.ranges.iter().all(|r| r.is_finite()) {
            return Err(DecodeError::Invalid("scan ranges not finite"));
        }
        Ok(())
    }
}

impl From<mrbp_sim::world::LaserScan> for Scan {
    fn from(s: mrbp_sim::world::LaserScan) -> Self {
        Self {
            angle_min: s.angle_min,
            angle_increment: s.angle_increment,
            range_max: s.range_max,
            ranges: s.ranges,
        }
    }
}

impl From<Scan> for mrbp_sim::world::LaserScan {
    fn from(s: Scan) -> Self {
        Self {
            angle_min: s.angle_min,
            angle_increment: s.angle_increment,
            range_max: s.range_max,
            ranges: s.ranges,
        }
    }
}

/// Events a robot reports for the run's `events.jsonl`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum NetEvent {
    /// The allocation moved to the location at `[x, y]`.
    Allocation([f64; 2]),
    /// A neighbour was heard for the first time (or again).
    NeighbourUp(u32),
    /// A neighbour was dropped after its timeout.
    NeighbourDown(u32),
    /// Navigation reached the allocation.
    Arrived,
    /// Navigation found no path to the allocation.
    Unreachable,
    /// Navigation made no progress for a while, and tries this recovery.
    Stuck(Recovery),
    /// Parked, the robot stood aside for one stuck behind it.
    GaveWay,
    /// The robot's place in the chain changed: its stage (none when free) and predecessor.
    Role {
        /// 0 for a root, the predecessor's plus one for a recruit, none when free.
        stage: Option<u32>,
        /// The robot it takes advice from, for a recruit.
        predecessor: Option<u32>,
    },
}

impl NetEvent {
    /// A robot's event as the wire carries it; `None` for what only the world knows
    /// (formation, kills, margins, first sightings).
    pub fn of(kind: EventKind) -> Option<Self> {
        Some(match kind {
            EventKind::Allocation { to } => NetEvent::Allocation(to),
            EventKind::NeighbourUp { neighbour } => NetEvent::NeighbourUp(neighbour),
            EventKind::NeighbourDown { neighbour } => NetEvent::NeighbourDown(neighbour),
            EventKind::Arrived => NetEvent::Arrived,
            EventKind::Unreachable => NetEvent::Unreachable,
            EventKind::Stuck { recovery } => NetEvent::Stuck(recovery),
            EventKind::GaveWay => NetEvent::GaveWay,
            EventKind::Role { stage, predecessor } => NetEvent::Role { stage, predecessor },
            EventKind::ChainFormed { .. }
            | EventKind::ChainRecovered { .. }
            | EventKind::Killed
            | EventKind::GoalSighted { .. }
            | EventKind::Released
            | EventKind::ReducedMargin { .. } => return None,
        })
    }

    /// The event as a run logs it.
    pub fn kind(self) -> EventKind {
        match self {
            NetEvent::Allocation(to) => EventKind::Allocation { to },
            NetEvent::NeighbourUp(neighbour) => EventKind::NeighbourUp { neighbour },
            NetEvent::NeighbourDown(neighbour) => EventKind::NeighbourDown { neighbour },
            NetEvent::Arrived => EventKind::Arrived,
            NetEvent::Unreachable => EventKind::Unreachable,
            NetEvent::Stuck(recovery) => EventKind::Stuck { recovery },
            NetEvent::GaveWay => EventKind::GaveWay,
            NetEvent::Role { stage, predecessor } => EventKind::Role { stage, predecessor },
        }
    }
}

/// A robot's running totals, as it reports them to the world.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotStatus {
    /// The robot's process id.
    pub pid: u32,
    /// The node's counters: what it sent, received and dropped (zero before the node runs).
    pub node: Counters,
    /// Allocation changes.
    pub allocation_changes: u64,
    /// Direct mode: copies of its datagrams its sender-side medium lost (the scenario's
    /// `[radio]` loss).
    pub radio_dropped: u64,
    /// World-protocol datagrams refused, by reason.
    pub world_rejected: Rejections,
    /// Size of a beacon datagram, bytes (0 before the first).
    pub beacon_bytes: u32,
    /// Largest advice datagram sent, bytes.
    pub advice_bytes_max: u32,
    /// Bytes of advice datagrams sent, summed.
    pub advice_bytes_total: u64,
    /// CPU time the process used so far (user + system), seconds; `None` where unknown.
    pub cpu_s: Option<f64>,
    /// Wall seconds since the process started.
    pub wall_s: f64,
    /// The process's resident set now, bytes (0 where unknown).
    pub rss_bytes: u64,
    /// The peak resident set so far, bytes (0 where unknown).
    pub peak_rss_bytes: u64,
}
