//! The run's faults as a schedule of kills: those at a fixed time, and the one due a while
//! after the chain first stands. Who dies is decided when the kill falls due
//! ([`Measurement::kills_due`](super::Measurement::kills_due)).

use crate::Fault;

/// The robot a scheduled kill takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Victim {
    /// A robot by index.
    Robot(usize),
    /// Whichever robot is the cut vertex of the chain when the kill is due.
    CutVertex,
    /// The robot at this place (from the start side) of the chain when the kill is due.
    ChainMember(usize),
}

/// Kills still to come.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KillSchedule {
    /// Victims and the sim time they are due.
    due: Vec<(Victim, f64)>,
    /// The kill armed when the chain first stands: whom, and how long after.
    after_chain: Option<(Victim, f64)>,
}

impl KillSchedule {
    /// The schedule of `faults`; of several faults timed after the chain, the last one given
    /// counts.
    pub fn new(faults: &[Fault]) -> Self {
        let mut schedule = Self::default();
        for fault in faults {
            match *fault {
                Fault::KillRobot { robot, at_s } => {
                    schedule.due.push((Victim::Robot(robot as usize), at_s))
                }
                Fault::KillCutVertex { after_chain_s } => {
                    schedule.after_chain = Some((Victim::CutVertex, after_chain_s))
                }
                Fault::KillChainMember {
                    member,
                    after_chain_s,
                } => {
                    schedule.after_chain =
                        Some((Victim::ChainMember(member as usize), after_chain_s))
                }
            }
        }
        schedule
    }

    /// The chain first stood, as seen at sim time `t`: arms the kill timed after it.
    pub fn chain_formed(&mut self, t: f64) {
        if let Some((victim, after)) = self.after_chain.take() {
            self.due.push((victim, t + after));
        }
    }

    /// Takes the kills due at sim time `t`, in the order they were scheduled.
    pub fn take_due(&mut self, t: f64) -> Vec<Victim> {
        let due = self
            .due
            .iter()
            .filter(|&&(_, at)| at <= t)
            .map(|&(v, _)| v)
            .collect();
        self.due.retain(|&(_, at)| at > t);
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kill_after_the_chain_waits_for_the_chain() {
        let mut s = KillSchedule::new(&[
            Fault::KillRobot {
                robot: 2,
                at_s: 10.0,
            },
            Fault::KillCutVertex { after_chain_s: 5.0 },
        ]);
        assert_eq!(s.take_due(9.9), vec![]);
        assert_eq!(s.take_due(10.0), vec![Victim::Robot(2)]);
        assert_eq!(
            s.take_due(100.0),
            vec![],
            "no chain yet: no cut-vertex kill"
        );
        s.chain_formed(100.0);
        s.chain_formed(101.0);
        assert_eq!(s.take_due(104.9), vec![]);
        assert_eq!(s.take_due(105.0), vec![Victim::CutVertex]);
        assert_eq!(s.take_due(200.0), vec![], "armed once");
    }
}
