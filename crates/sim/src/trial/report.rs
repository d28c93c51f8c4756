//! `run.json`: the summary of one simulated run (docs/model.md, section 9).

use mrbp_cos::{minimal_chain, ChainOfSight};
use serde::Serialize;

use super::{ChainWatch, StuckSpells};
use crate::world::World;
use crate::Scenario;

/// The summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// The scenario's file name.
    pub scenario: String,
    /// The seed the run used.
    pub seed: u64,
    /// What allocated the robots: `mrbp` or a centralised baseline's name.
    pub method: String,
    /// The set of MRBP parameters the run started from (`tuned` or `paper`).
    pub variant: String,
    /// The task: `chain` (a chain or tree of sight from the start to the goals) or `sites`
    /// (every task site staffed). For `sites`, the `chain` fields below are of the
    /// staffing: formed when every site first had its robots, `chain` the robots staffing
    /// them site by site, `minimal_chain_robots` the robots the sites need.
    pub task: Task,
    /// Simulated seconds run.
    pub duration_s: f64,
    /// The positions formed a chain that stood [`HOLD_S`](super::HOLD_S) seconds (and, in a
    /// fault run, a chain stood again for as long after the kill).
    pub success: bool,
    /// Start of the first interval in which the positions' chain stood for the hold time.
    pub chain_formed_at_s: Option<f64>,
    /// When a robot first saw the goal (the last goal to be seen, with several), seconds; 0
    /// when one sees it from the start.
    pub goal_sighted_at_s: Option<f64>,
    /// Advice messages sent until the allocations first formed a chain (the paper's measure).
    pub messages_until_allocation_chain: Option<u64>,
    /// Advice messages sent until the positions' chain began to stand.
    pub messages_until_position_chain: Option<u64>,
    /// CBBA: bulletins sent until the live robots' claims were first free of conflicts
    /// ([`mrbp_cbba::conflict_free`]); `None` for the other methods and for an auction
    /// that never settled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub messages_until_agreement: Option<u64>,
    /// Advice messages sent in the whole run.
    pub messages_total: u64,
    /// Whether the positions form a chain at the end.
    pub chain_at_end: bool,
    /// Share of the time after formation during which a chain stood.
    pub chain_held_fraction: f64,
    /// The chain's robots from start to goal, at formation.
    pub chain: Vec<u32>,
    /// Fewest robots on lattice locations that make a chain.
    pub minimal_chain_robots: Option<usize>,
    /// Each robot at the end.
    pub robots: Vec<RobotReport>,
    /// The robot a fault killed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub killed: Option<u32>,
    /// When it was killed, seconds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub killed_at_s: Option<f64>,
    /// Start of the first interval after the kill in which a chain stood for the hold time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recovered_at_s: Option<f64>,
    /// Datagram and collision counts.
    pub counts: Counts,
}

/// What a run's robots were asked to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// Link the start to the goals by a chain (or tree) of sight.
    Chain,
    /// Staff every task site.
    Sites,
}

/// One robot's end of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotReport {
    /// Its id.
    pub id: u32,
    /// Its pose `[x, y, theta]` at the end.
    pub final_pose: [f64; 3],
    /// Whether it is alive.
    pub alive: bool,
    /// Metres it drove.
    pub distance_m: f64,
    /// Seconds it spent stuck, over all its spells without progress
    /// ([`StuckSpells`](crate::trial::StuckSpells)).
    pub stuck_s: f64,
}

/// Totals over the team.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Counts {
    /// Beacons sent.
    pub beacons_sent: u64,
    /// Payload bytes the robots put on the radio, every kind of datagram (a broadcast counts
    /// once); 0 in a networked run whose robots talk over their own UDP sockets.
    pub bytes_sent: u64,
    /// Datagrams the radio delivered.
    pub datagrams_delivered: u64,
    /// Datagrams the radio lost or could not deliver.
    pub datagrams_dropped_by_radio: u64,
    /// Datagrams the nodes dropped (malformed, replayed, ...).
    pub datagrams_dropped_by_nodes: u64,
    /// Beliefs or messages that fell back to uniform.
    pub degenerate_updates: u64,
    /// Allocation changes over the team.
    pub allocation_changes: u64,
    /// Motions cut short at contact (steps), with walls and with robots.
    pub collisions: u64,
    /// Of `collisions`, those against another robot (the rest are walls and unmapped
    /// obstacles).
    pub robot_contacts: u64,
    /// The longest time one robot went without progress toward its target, seconds
    /// ([`StuckSpells`](crate::trial::StuckSpells)); 0 when none was ever stuck.
    pub longest_stuck_s: f64,
    /// The longest span in which no chain stood and no robot moved, seconds
    /// ([`IdleTeam`](crate::trial::IdleTeam)).
    pub idle_team_s: f64,
}

/// What a run measured beyond the world's own state: the ingredients of a [`RunReport`]
/// that the simulator and the world server both have.
#[derive(Debug, Clone, Copy)]
pub struct RunMeasures<'a> {
    /// What allocated the robots: `mrbp` or a baseline's name.
    pub method: &'a str,
    /// The chain watch from the start of the run.
    pub watch: &'a ChainWatch,
    /// The chain watch from the kill, if a robot was killed.
    pub recovery: Option<&'a ChainWatch>,
    /// The first robot killed and when.
    pub killed: Option<(usize, f64)>,
    /// Advice messages sent until the allocations first formed a chain.
    pub messages_until_allocation_chain: Option<u64>,
    /// Advice messages sent in the whole run.
    pub messages_total: u64,
    /// Whether the live robots' positions form a chain at the end.
    pub chain_at_end: bool,
    /// The robots' spells without progress.
    pub stuck: &'a StuckSpells,
    /// When each goal was first seen.
    pub goals_sighted_at: &'a [Option<f64>],
}

impl RunReport {
    /// The summary of a run of `scenario` that ended with `world` as it is. Success, as docs/model.md
    /// (section 9) defines it: a chain of the positions stood [`HOLD_S`](super::HOLD_S) seconds, and,
    /// in a fault run, stood as long again after the kill.
    pub fn new(
        scenario: &Scenario,
        model: &ChainOfSight,
        world: &World,
        measured: RunMeasures<'_>,
        counts: Counts,
    ) -> Self {
        let formed = measured.watch.formed();
        let recovered = measured.recovery.and_then(ChainWatch::formed);
        let ids = |robots: &[usize]| robots.iter().map(|&r| r as u32).collect::<Vec<_>>();
        RunReport {
            scenario: scenario
                .path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            seed: scenario.seed,
            method: measured.method.to_owned(),
            variant: scenario.mrbp.variant.name().to_owned(),
            task: if scenario.sites.is_empty() {
                Task::Chain
            } else {
                Task::Sites
            },
            duration_s: world.time(),
            success: formed.is_some() && (measured.killed.is_none() || recovered.is_some()),
            chain_formed_at_s: formed.map(|f| f.at_s),
            goal_sighted_at_s: match measured.goals_sighted_at {
                [] => None,
                goals => goals
                    .iter()
                    .try_fold(0.0f64, |last, t| t.map(|t| last.max(t))),
            },
            messages_until_allocation_chain: measured.messages_until_allocation_chain,
            messages_until_position_chain: formed.map(|f| f.messages),
            messages_until_agreement: None,
            messages_total: measured.messages_total,
            chain_at_end: measured.chain_at_end,
            chain_held_fraction: measured.watch.held_fraction(),
            chain: formed.map(|f| ids(&f.robots)).unwrap_or_default(),
            minimal_chain_robots: if scenario.sites.is_empty() {
                minimal_chain(model, &scenario.goals).map(|c| c.len())
            } else {
                Some(scenario.sites.iter().map(|s| s.robots as usize).sum())
            },
            robots: (0..world.len())
                .map(|i| {
                    let p = world.pose(i);
                    RobotReport {
                        id: i as u32,
                        final_pose: [p.x, p.y, p.theta],
                        alive: world.alive(i),
                        distance_m: world.odometry(i),
                        stuck_s: measured.stuck.total_s(i),
                    }
                })
                .collect(),
            killed: measured.killed.map(|(r, _)| r as u32),
            killed_at_s: measured.killed.map(|(_, t)| t),
            recovered_at_s: recovered.map(|f| f.at_s),
            counts,
        }
    }
}
