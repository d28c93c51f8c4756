//! One row of `results.csv`: a trial's parameters and metrics, or why it has none.

use serde::{Deserialize, Serialize};

use super::spec::{kill_label, TrialSpec};
use crate::trial::{Method, RunReport};
use crate::Scenario;

/// How a trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// It ran to its time limit; the metrics are its own.
    Ok,
    /// Its scenario or model could not be set up (see `error`).
    Error,
    /// It panicked (see `error`).
    Crashed,
    /// It ran out of its wall-clock budget.
    TimedOut,
}

impl Status {
    /// The spelling in `results.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Error => "error",
            Status::Crashed => "crashed",
            Status::TimedOut => "timed-out",
        }
    }
}

/// A trial's row. Its fields, in order, are the columns of `results.csv`
/// ([`COLUMNS`](super::csv::COLUMNS)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    /// The trial's id (its run folder's name).
    pub id: String,
    /// `base`, a grid's name, or `fault`.
    pub group: String,
    /// The method.
    pub method: Method,
    /// The scenario's file stem.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// Grid overrides, `key=value` joined by `;`.
    pub overrides: String,
    /// The fault injected (`cut-vertex`, `robot3`), empty for none.
    pub fault: String,
    /// Robots in the team (when the scenario resolved).
    pub robots: Option<usize>,
    /// Radio loss probability.
    pub radio_loss: Option<f64>,
    /// Radio range in metres; empty for unlimited.
    pub radio_range_m: Option<f64>,
    /// Simulated time limit, seconds.
    pub duration_s: Option<f64>,
    /// How it ended.
    pub status: Status,
    /// Why it did not run, for a status other than `ok`.
    pub error: String,
    /// A chain stood for the hold time; in a fault trial, a chain stood again after the kill.
    pub success: bool,
    /// When the positions' chain began to stand, seconds.
    pub chain_formed_at_s: Option<f64>,
    /// When a robot first saw the goal (the last of several), seconds.
    pub goal_sighted_at_s: Option<f64>,
    /// Advice messages until the allocations first formed a chain (the paper's measure).
    pub messages_until_allocation_chain: Option<u64>,
    /// Advice messages until the positions' chain began to stand.
    pub messages_until_position_chain: Option<u64>,
    /// CBBA: bulletins until the robots' claims were first free of conflicts.
    pub messages_until_agreement: Option<u64>,
    /// Advice messages in the whole run.
    pub messages_total: Option<u64>,
    /// Payload bytes the robots put on the radio in the whole run, every kind of datagram.
    pub bytes_sent: Option<u64>,
    /// Robots in the chain at formation (0 when none formed).
    pub chain_robots: Option<usize>,
    /// Robots in the minimal chain.
    pub minimal_chain_robots: Option<usize>,
    /// Metres driven by the whole team.
    pub distance_m: Option<f64>,
    /// Share of the time after formation during which a chain stood.
    pub chain_held_fraction: Option<f64>,
    /// Whether a chain stands at the end.
    pub chain_at_end: Option<bool>,
    /// The robot killed, empty when none was.
    pub killed: Option<u32>,
    /// When it was killed, seconds.
    pub killed_at_s: Option<f64>,
    /// When a chain stood again after the kill, seconds.
    pub recovered_at_s: Option<f64>,
    /// Motions cut short at contact.
    pub collisions: Option<u64>,
    /// Of `collisions`, contacts with another robot.
    pub robot_contacts: Option<u64>,
    /// The longest time one robot went without progress, seconds.
    pub longest_stuck_s: Option<f64>,
    /// The longest span without a chain in which no robot moved, seconds.
    pub idle_team_s: Option<f64>,
    /// Wall-clock seconds the trial took. Not a column of `results.csv`, which holds only
    /// what the seed decides (so that a suite run twice, or in shards, gives the same file):
    /// the binary writes it to `timings.csv`; 0 in a row read back.
    #[serde(skip)]
    pub wall_s: f64,
}

impl ResultRow {
    /// The row of a trial that did not produce a report.
    pub fn failed(spec: &TrialSpec, status: Status, error: &str, wall_s: f64) -> Self {
        Self {
            id: spec.id.clone(),
            group: spec.group.clone(),
            method: spec.method,
            scenario: stem(&spec.scenario.to_string_lossy()),
            seed: spec.seed,
            overrides: spec.overrides_label(),
            fault: spec.fault.as_ref().map(kill_label).unwrap_or_default(),
            robots: None,
            radio_loss: None,
            radio_range_m: None,
            duration_s: None,
            status,
            error: error.to_owned(),
            success: false,
            chain_formed_at_s: None,
            goal_sighted_at_s: None,
            messages_until_allocation_chain: None,
            messages_until_position_chain: None,
            messages_until_agreement: None,
            messages_total: None,
            bytes_sent: None,
            chain_robots: None,
            minimal_chain_robots: None,
            distance_m: None,
            chain_held_fraction: None,
            chain_at_end: None,
            killed: None,
            killed_at_s: None,
            recovered_at_s: None,
            collisions: None,
            robot_contacts: None,
            longest_stuck_s: None,
            idle_team_s: None,
            wall_s,
        }
    }

    /// The row of a trial that ran: `scenario` is the resolved scenario it ran on.
    pub fn from_report(spec: &TrialSpec, scenario: &Scenario, r: &RunReport, wall_s: f64) -> Self {
        let success = if spec.fault.is_some() {
            r.recovered_at_s.is_some()
        } else {
            r.success
        };
        Self {
            robots: Some(scenario.poses.len()),
            radio_loss: Some(scenario.radio.loss),
            radio_range_m: scenario.radio.range_m,
            duration_s: Some(scenario.duration_s),
            status: Status::Ok,
            error: String::new(),
            success,
            chain_formed_at_s: r.chain_formed_at_s,
            goal_sighted_at_s: r.goal_sighted_at_s,
            messages_until_allocation_chain: r.messages_until_allocation_chain,
            messages_until_position_chain: r.messages_until_position_chain,
            messages_until_agreement: r.messages_until_agreement,
            messages_total: Some(r.messages_total),
            bytes_sent: Some(r.counts.bytes_sent),
            chain_robots: Some(r.chain.len()),
            minimal_chain_robots: r.minimal_chain_robots,
            distance_m: Some(r.robots.iter().map(|b| b.distance_m).sum()),
            chain_held_fraction: Some(r.chain_held_fraction),
            chain_at_end: Some(r.chain_at_end),
            killed: r.killed,
            killed_at_s: r.killed_at_s,
            recovered_at_s: r.recovered_at_s,
            collisions: Some(r.counts.collisions),
            robot_contacts: Some(r.counts.robot_contacts),
            longest_stuck_s: Some(r.counts.longest_stuck_s),
            idle_team_s: Some(r.counts.idle_team_s),
            ..Self::failed(spec, Status::Ok, "", wall_s)
        }
    }

    /// Seconds from the kill until a chain stood again.
    pub fn recovery_s(&self) -> Option<f64> {
        Some(self.recovered_at_s? - self.killed_at_s?)
    }

    /// Robots in the chain beyond the minimal chain, for a trial whose chain formed.
    pub fn extra_robots(&self) -> Option<f64> {
        self.chain_formed_at_s?;
        Some(self.chain_robots? as f64 - self.minimal_chain_robots? as f64)
    }
}

/// A file name without its folder and extension.
fn stem(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_status_is_written_as_its_name() {
        for s in [Status::Ok, Status::Error, Status::Crashed, Status::TimedOut] {
            let json = serde_json::to_string(&s).expect("serialises");
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
    }
}
