//! What a world server run produced: the simulator's summary plus what only a networked run
//! has (each robot process's counters, the server's own).

use mrbp_sim::trial::{Records, RunReport};
use serde::Serialize;
use serde_json::Value;

use super::ProcessFaultRecord;
use crate::protocol::{Rejections, RobotStatus};

/// Everything a finished run produced.
#[derive(Debug, Clone)]
pub struct WorldOutcome {
    /// The summary, as `mrbp sim` writes it.
    pub report: RunReport,
    /// Every robot's last status (`None`: never heard one), in id order.
    pub statuses: Vec<Option<RobotStatus>>,
    /// The server's own counters.
    pub server: ServerStats,
    /// Poses, events and paths, as the simulator records them.
    pub records: Records,
}

/// The world server's counters.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ServerStats {
    /// `"relay"` or `"direct"`.
    pub radio: String,
    /// Sim seconds per wall second asked for.
    pub time_scale: f64,
    /// Wall seconds from the start of the clock to the end of the run.
    pub wall_s: f64,
    /// CPU seconds the server process used.
    pub cpu_s: Option<f64>,
    /// The server's resident set at the end, bytes (0 where unknown).
    pub rss_bytes: u64,
    /// The server's peak resident set, bytes (0 where unknown).
    pub peak_rss_bytes: u64,
    /// Steps that started more than one step period late.
    pub late_steps: u64,
    /// Datagrams received.
    pub datagrams_received: u64,
    /// Datagrams the world's end of the link refused, by reason.
    pub rejected: Rejections,
    /// Well-formed datagrams from an address that had not said hello, or with an id outside
    /// the team.
    pub stranger_datagrams: u64,
    /// Hellos for a robot heard lately from another address, or from another address in
    /// the robot's own epoch (a takeover refused).
    pub refused_hellos: u64,
    /// Hellos of a new life (another address, a newer epoch) that took over a silent
    /// robot's id: restarted processes.
    pub takeovers: u64,
    /// Radio datagrams in direct mode, or for a robot outside the team.
    pub misrouted_datagrams: u64,
    /// Datagrams the server sent.
    pub datagrams_sent: u64,
    /// Bytes of one sense message with a scan, the largest the server sends.
    pub sense_bytes: usize,
    /// The process faults announced (freezes and restarts), in order.
    pub process_faults: Vec<ProcessFaultRecord>,
}

impl WorldOutcome {
    /// `run.json`: the simulator's summary with, in each robot's entry, its process's counters
    /// under `"net"`, and the server's under a top-level `"net"`.
    pub fn run_json(&self) -> Value {
        let mut v = serde_json::to_value(&self.report).unwrap_or(Value::Null);
        if let Some(robots) = v.get_mut("robots").and_then(Value::as_array_mut) {
            for (entry, status) in robots.iter_mut().zip(&self.statuses) {
                if let (Some(obj), Some(s)) = (entry.as_object_mut(), status) {
                    obj.insert("pid".into(), Value::from(s.pid));
                    obj.insert("net".into(), status_json(s));
                }
            }
        }
        if let Some(obj) = v.as_object_mut() {
            obj.insert(
                "net".into(),
                serde_json::to_value(&self.server).unwrap_or(Value::Null),
            );
        }
        v
    }
}

fn status_json(s: &RobotStatus) -> Value {
    let dropped: serde_json::Map<String, Value> = s
        .node
        .drops()
        .map(|(r, n)| (format!("{r:?}"), Value::from(n)))
        .collect();
    serde_json::json!({
        "beacons_sent": s.node.beacons_sent,
        "advice_sent": s.node.advice_sent,
        "shares_sent": s.node.shares_sent,
        "messages_withheld": s.node.messages_withheld,
        "beacons_received": s.node.beacons_received,
        "advice_received": s.node.advice_received,
        "shares_received": s.node.shares_received,
        "allocation_changes": s.allocation_changes,
        "degenerate_updates": s.node.degenerate_updates,
        "dropped": dropped,
        "radio_dropped": s.radio_dropped,
        "world_rejected": s.world_rejected,
        "beacon_bytes": s.beacon_bytes,
        "advice_bytes_max": s.advice_bytes_max,
        "advice_bytes_mean": if s.node.advice_sent > 0 { s.advice_bytes_total as f64 / s.node.advice_sent as f64 } else { 0.0 },
        "cpu_s": s.cpu_s,
        "wall_s": s.wall_s,
        "rss_bytes": s.rss_bytes,
        "peak_rss_bytes": s.peak_rss_bytes,
    })
}
