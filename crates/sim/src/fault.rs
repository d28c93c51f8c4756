//! A fault injected into a run, as a scenario's `[[fault]]` tables or a command line's
//! `--kill` give it.
//!
//! ```
//! use mrbp_sim::Fault;
//!
//! assert_eq!("3@40".parse(), Ok(Fault::KillRobot { robot: 3, at_s: 40.0 }));
//! assert_eq!("cut-vertex@10".parse(), Ok(Fault::KillCutVertex { after_chain_s: 10.0 }));
//! assert_eq!(
//!     "chain-member-1@10".parse(),
//!     Ok(Fault::KillChainMember { member: 1, after_chain_s: 10.0 })
//! );
//! assert!("robot@ten".parse::<Fault>().is_err());
//! ```

use std::fmt;
use std::str::FromStr;

/// A fault, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault {
    /// Kill robot `robot` at `at_s` seconds.
    KillRobot {
        /// The robot's id (index into the team).
        robot: u32,
        /// Simulated time of the kill.
        at_s: f64,
    },
    /// Kill the cut vertex of the chain `after_chain_s` seconds after the chain first stands.
    KillCutVertex {
        /// Delay after the chain first stands.
        after_chain_s: f64,
    },
    /// Kill the robot at place `member` of the standing chain (from the start side, from 0)
    /// `after_chain_s` seconds after the chain first stands; no kill when the chain is
    /// shorter.
    KillChainMember {
        /// The place in the chain.
        member: u32,
        /// Delay after the chain first stands.
        after_chain_s: f64,
    },
}

impl FromStr for Fault {
    type Err = String;

    /// `ID@SECONDS` (sim time), `cut-vertex@SECONDS` or `chain-member-K@SECONDS` (seconds
    /// after the chain first stands).
    fn from_str(s: &str) -> Result<Self, String> {
        let (who, when) = s.split_once('@').ok_or_else(|| {
            format!("`{s}`: expected ID@SECONDS, cut-vertex@SECONDS or chain-member-K@SECONDS")
        })?;
        let t: f64 = when
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite() && *t >= 0.0)
            .ok_or_else(|| format!("`{when}` is not a non-negative number of seconds"))?;
        if who == "cut-vertex" {
            return Ok(Fault::KillCutVertex { after_chain_s: t });
        }
        if let Some(k) = who.strip_prefix("chain-member-") {
            let member = k
                .parse()
                .map_err(|_| format!("`{k}` is not a place in the chain (0, 1, ...)"))?;
            return Ok(Fault::KillChainMember {
                member,
                after_chain_s: t,
            });
        }
        let robot = who.parse().map_err(|_| {
            format!("`{who}` is neither a robot id nor `cut-vertex` nor `chain-member-K`")
        })?;
        Ok(Fault::KillRobot { robot, at_s: t })
    }
}

impl fmt::Display for Fault {
    /// As [`FromStr`] reads it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::KillRobot { robot, at_s } => write!(f, "{robot}@{at_s}"),
            Fault::KillCutVertex { after_chain_s } => write!(f, "cut-vertex@{after_chain_s}"),
            Fault::KillChainMember {
                member,
                after_chain_s,
            } => write!(f, "chain-member-{member}@{after_chain_s}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_fault_reads_back() {
        for fault in [
            Fault::KillRobot {
                robot: 4,
                at_s: 12.25,
            },
            Fault::KillCutVertex { after_chain_s: 0.1 },
            Fault::KillChainMember {
                member: 2,
                after_chain_s: 30.0,
            },
        ] {
            assert_eq!(fault.to_string().parse(), Ok(fault));
        }
    }

    #[test]
    fn bad_kills_say_what_is_wrong() {
        let err = |s: &str| s.parse::<Fault>().unwrap_err();
        assert!(err("3").contains("expected ID@SECONDS"));
        assert!(err("3@-1").contains("non-negative"));
        assert!(err("3@inf").contains("non-negative"));
        assert!(err("x@1").contains("neither a robot id"));
        assert!(err("chain-member-x@1").contains("not a place"));
    }
}
