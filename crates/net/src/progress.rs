//! The world server's progress lines: one JSON object per line on its standard output, which
//! the launcher reads to learn the world's address, its clock and the chain.

use std::net::SocketAddr;

use serde::{Deserialize, Serialize};

/// One line of the world server's standard output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "line", rename_all = "snake_case")]
pub enum WorldLine {
    /// The first line: where the world listens.
    Listening {
        /// Its socket address.
        addr: SocketAddr,
    },
    /// Every robot said hello (or the wait timed out); the clock runs from now.
    Started {
        /// Robots that had said hello.
        joined: u32,
    },
    /// Every half second of sim time.
    Tick(Tick),
    /// A fault killed a robot (the world chose it by the rule the simulator uses): its body
    /// stopped, and its process must die too.
    Killed {
        /// The robot.
        robot: u32,
        /// Sim seconds.
        t: f64,
    },
    /// A freeze is due: the launcher stops the robot's process (SIGSTOP) and lets it go on
    /// (SIGCONT) `for_s` sim seconds later. The world does nothing to the body: it stands
    /// still once its last command runs out.
    Freeze {
        /// The robot.
        robot: u32,
        /// Sim seconds.
        t: f64,
        /// How long, sim seconds.
        for_s: f64,
    },
    /// A restart is due: the launcher kills the robot's process and starts it again, in a
    /// newer epoch; its hello takes over the robot's id once the old one is silent.
    Restart {
        /// The robot.
        robot: u32,
        /// Sim seconds.
        t: f64,
    },
    /// The run is over and the summary computed.
    Finished {
        /// Whether the run succeeded (docs/model.md, section 9).
        success: bool,
    },
}

/// The state of the run at one moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tick {
    /// Sim seconds.
    pub t: f64,
    /// The chain of the live robots' positions, robot ids from the start side.
    pub chain: Option<Vec<u32>>,
    /// A chain has stood for the hold time.
    pub formed: bool,
    /// A chain has stood again for the hold time after a kill.
    pub recovered: bool,
    /// Advice messages sent so far, as the robots reported them.
    pub messages: u64,
}

impl WorldLine {
    /// The line as JSON, without the newline.
    pub fn to_json(&self) -> String {
        // Plain numbers, strings and lists: serialising cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses one line; `None` for anything else (a log line that went astray).
    pub fn parse(line: &str) -> Option<Self> {
        serde_json::from_str(line.trim()).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_round_trip_and_other_text_is_not_a_line() {
        let tick = WorldLine::Tick(Tick {
            t: 1.5,
            chain: Some(vec![2, 0]),
            formed: false,
            recovered: false,
            messages: 7,
        });
        assert_eq!(WorldLine::parse(&tick.to_json()), Some(tick));
        let killed = WorldLine::Killed { robot: 3, t: 41.2 };
        assert_eq!(WorldLine::parse(&killed.to_json()), Some(killed));
        assert_eq!(WorldLine::parse("hello"), None);
    }
}
