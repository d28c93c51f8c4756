//! Faults of a robot's process rather than its body: a freeze (the process is stopped for a
//! while, then goes on) and a restart (the process is killed and started again). The world
//! picks the victim when one is due, by the rule kills use, and says so on its standard
//! output; the launcher does it to the process.

use std::fmt;
use std::str::FromStr;

use mrbp_sim::trial::{KillSchedule, Measurement, Victim};
use mrbp_sim::world::World;
use mrbp_sim::Fault;
use serde::Serialize;

/// A process stopped at a fault's time for `for_s` sim seconds: `FAULT+SECONDS`, for
/// instance `cut-vertex@5+5` (5 s after the chain first stands, the cut vertex, for 5 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freeze {
    /// Whom and when, as a kill would be given.
    pub fault: Fault,
    /// How long the process stays stopped, sim seconds.
    pub for_s: f64,
}

impl FromStr for Freeze {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (fault, for_s) = s
            .rsplit_once('+')
            .ok_or_else(|| format!("`{s}`: expected FAULT+SECONDS, for instance 2@30+5"))?;
        let for_s = for_s
            .parse()
            .ok()
            .filter(|d: &f64| d.is_finite() && *d > 0.0)
            .ok_or_else(|| format!("`{for_s}` is not a positive number of seconds"))?;
        Ok(Freeze {
            fault: fault.parse()?,
            for_s,
        })
    }
}

impl fmt::Display for Freeze {
    /// As [`FromStr`] reads it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}+{}", self.fault, self.for_s)
    }
}

/// What a process fault did, for run.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProcessFaultRecord {
    /// `"freeze"` or `"restart"`.
    pub what: &'static str,
    /// The robot whose process it was.
    pub robot: u32,
    /// Sim seconds.
    pub t: f64,
    /// A freeze's length, sim seconds.
    pub for_s: Option<f64>,
}

/// The process faults still to come, each with its own schedule (so that several may wait
/// for the chain).
#[derive(Debug, Clone, Default)]
pub struct ProcessFaults {
    freezes: Vec<(KillSchedule, f64)>,
    restarts: Vec<KillSchedule>,
    chain_seen: bool,
}

impl ProcessFaults {
    /// The schedule of `freezes` and `restarts`.
    pub fn new(freezes: &[Freeze], restarts: &[Fault]) -> Self {
        Self {
            freezes: freezes
                .iter()
                .map(|f| (KillSchedule::new(&[f.fault]), f.for_s))
                .collect(),
            restarts: restarts
                .iter()
                .map(|f| KillSchedule::new(std::slice::from_ref(f)))
                .collect(),
            chain_seen: false,
        }
    }

    /// The faults due now, their victims chosen by `measurement`'s rule.
    pub fn due(&mut self, world: &World, measurement: &mut Measurement) -> Vec<ProcessFaultRecord> {
        let t = world.time();
        if !self.chain_seen && measurement.formed() {
            self.chain_seen = true;
            for (s, _) in &mut self.freezes {
                s.chain_formed(t);
            }
            for s in &mut self.restarts {
                s.chain_formed(t);
            }
        }
        let mut due = Vec::new();
        let mut record = |victims: Vec<Victim>, what, for_s, m: &mut Measurement| {
            for v in victims {
                if let Some(robot) = m.choose(world, v) {
                    due.push(ProcessFaultRecord {
                        what,
                        robot: robot as u32,
                        t,
                        for_s,
                    });
                }
            }
        };
        for (s, for_s) in &mut self.freezes {
            record(s.take_due(t), "freeze", Some(*for_s), measurement);
        }
        for s in &mut self.restarts {
            record(s.take_due(t), "restart", None, measurement);
        }
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_freeze_reads_and_prints_as_fault_plus_seconds() {
        for text in ["2@30+5", "cut-vertex@5+5", "chain-member-1@2.5+0.5"] {
            let f: Freeze = text.parse().expect(text);
            assert_eq!(f.to_string(), text);
        }
        assert_eq!(
            "cut-vertex@5+5".parse::<Freeze>().map(|f| f.fault),
            Ok(Fault::KillCutVertex { after_chain_s: 5.0 })
        );
        for bad in ["2@30", "2@30+0", "2@30+-1", "x@1+1", "2@30+nan"] {
            assert!(bad.parse::<Freeze>().is_err(), "{bad}");
        }
    }
}
