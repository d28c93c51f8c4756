//! What a run leaves behind besides its summary: poses over time, events, animation frames.

use std::fmt::Write as _;

use mrbp_cos::Point;
use serde::Serialize;

use crate::nav::{NavEvent, Recovery};
use crate::world::Pose;

/// Every robot's pose at the sensor rate, as `poses.csv` has it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseLog {
    csv: String,
}

impl PoseLog {
    /// An empty log with the CSV header.
    pub fn new() -> Self {
        Self {
            csv: "t,robot,x,y,theta\n".to_owned(),
        }
    }

    /// Appends one robot's pose at `t`. Fixed precision keeps the file byte-identical for the
    /// same run (millimetres and milliradians are finer than any sensor here).
    pub fn push(&mut self, t: f64, robot: usize, pose: Pose) {
        // Writing to a String cannot fail.
        let _ = writeln!(
            self.csv,
            "{t:.2},{robot},{:.4},{:.4},{:.4}",
            pose.x, pose.y, pose.theta
        );
    }

    /// The CSV text.
    pub fn as_csv(&self) -> &str {
        &self.csv
    }
}

/// Something that happened during a run, one line of `events.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunEvent {
    /// Simulated time, seconds.
    pub t: f64,
    /// The robot it concerns, if one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<u32>,
    /// What happened.
    #[serde(flatten)]
    pub what: EventKind,
}

/// The kinds of [`RunEvent`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum EventKind {
    /// The robot's allocation moved to a location.
    Allocation {
        /// The location, `[x, y]` metres.
        to: [f64; 2],
    },
    /// The robot holds no allocation any more (a CBBA robot outbid with nothing left to
    /// win); it stays where it is.
    Released,
    /// The robot heard a new neighbour.
    NeighbourUp {
        /// The neighbour.
        neighbour: u32,
    },
    /// The robot dropped a silent neighbour.
    NeighbourDown {
        /// The neighbour.
        neighbour: u32,
    },
    /// Under the stage rules, the robot's place in the chain changed.
    Role {
        /// 0 for a root (it sees the goal), the predecessor's plus one for a recruit, none
        /// when free.
        stage: Option<u32>,
        /// The robot whose advice it follows, for a recruit.
        predecessor: Option<u32>,
    },
    /// The robot reached its allocation.
    Arrived,
    /// The robot's allocation cannot be reached from where it is; it keeps trying.
    Unreachable,
    /// The robot made no progress toward its allocation for a while; it tries a recovery
    /// and then its route again.
    Stuck {
        /// What it tries.
        recovery: Recovery,
    },
    /// Parked at its allocation, the robot stood aside for one stuck behind it.
    GaveWay,
    /// The robot's positions formed a chain that stood for the hold time (from `t`).
    ChainFormed {
        /// The chain's robots from start to goal.
        chain: Vec<u32>,
    },
    /// A chain stood again after a kill, for the hold time (from `t`).
    ChainRecovered {
        /// The chain's robots from start to goal.
        chain: Vec<u32>,
    },
    /// The robot saw a goal, the first robot of the run to see it.
    GoalSighted {
        /// The goal's index in the scenario's goals.
        goal: u32,
    },
    /// A fault killed the robot.
    Killed,
    /// The baseline's team cannot span a chain with the model's link margin; it planned with
    /// this smaller one.
    ReducedMargin {
        /// The margin planned with, metres.
        margin_m: f64,
    },
}

impl From<NavEvent> for EventKind {
    fn from(event: NavEvent) -> Self {
        match event {
            NavEvent::Arrived => EventKind::Arrived,
            NavEvent::Unreachable => EventKind::Unreachable,
            NavEvent::Stuck(recovery) => EventKind::Stuck { recovery },
            NavEvent::GaveWay => EventKind::GaveWay,
        }
    }
}

/// A chain of sight as it stood at one moment, for the picture of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainAt {
    /// Simulated time, seconds.
    pub t_s: f64,
    /// The chain's robots from start to goal.
    pub robots: Vec<usize>,
    /// Every robot's position then.
    pub positions: Vec<Point>,
}

/// The chain of the positions changed at a sample: `chain.csv` has one row each.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainChange {
    /// Simulated time, seconds.
    pub t: f64,
    /// The chain from then on, robot indices from start to goal; `None` when none stands.
    pub robots: Option<Vec<usize>>,
}

impl ChainChange {
    /// `chain.csv`: a header, then `t,robots` with the robots separated by spaces (empty
    /// when no chain stands).
    pub fn csv(changes: &[ChainChange]) -> String {
        let mut csv = "t,robots\n".to_owned();
        for change in changes {
            let robots: Vec<String> = change
                .robots
                .iter()
                .flatten()
                .map(usize::to_string)
                .collect();
            // Writing to a String cannot fail.
            let _ = writeln!(csv, "{:.2},{}", change.t, robots.join(" "));
        }
        csv
    }
}

/// One frame of the run's animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulated time, seconds.
    pub t: f64,
    /// Every robot's position and heading.
    pub poses: Vec<(Point, f64)>,
    /// Which robots are alive.
    pub alive: Vec<bool>,
    /// The chain of the positions then, robot indices from start to goal.
    pub chain: Option<Vec<usize>>,
}
