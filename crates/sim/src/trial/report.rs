//! `run.json`: the summary of one simulated run (SPEC section 7).

use serde::Serialize;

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
    /// Simulated seconds run.
    pub duration_s: f64,
    /// The positions formed a chain that stood [`HOLD_S`](super::HOLD_S) seconds (and, in a
    /// fault run, a chain stood again for as long after the kill).
    pub success: bool,
    /// Start of the first interval in which the positions' chain stood for the hold time.
    pub chain_formed_at_s: Option<f64>,
    /// Advice messages sent until the allocations first formed a chain (the paper's measure).
    pub messages_until_allocation_chain: Option<u64>,
    /// Advice messages sent until the positions' chain began to stand.
    pub messages_until_position_chain: Option<u64>,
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
}

/// Totals over the team.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Counts {
    /// Beacons sent.
    pub beacons_sent: u64,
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
    /// Motions cut short at contact.
    pub collisions: u64,
}
