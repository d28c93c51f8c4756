//! The one datagram CBBA agents exchange: a sender's claims on every task and the time of
//! the newest news it has from every agent. Magic and version, then a postcard payload;
//! decoding checks every length and value against the team it is for and never panics.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::Claim;

/// The first bytes of every bulletin.
pub const MAGIC: [u8; 4] = *b"CBBA";
/// The version of the layout after the magic.
pub const VERSION: u8 = 1;

/// A sender's view of the auction, laid out on the wire field by field as here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bulletin {
    /// Who sent it.
    pub sender: u32,
    /// Per task, who the sender believes wins it, with what bid.
    pub claims: Vec<Claim>,
    /// Per agent, microseconds (on the team's clock) of the sender's newest news from it;
    /// `None` when it has heard nothing.
    pub heard_us: Vec<Option<u64>>,
}

/// A datagram that is not a bulletin for this team.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BulletinError {
    /// It does not start with [`MAGIC`].
    #[error("not a CBBA bulletin (bad magic)")]
    Magic,
    /// Its version is not [`VERSION`].
    #[error("CBBA bulletin version {0}, expected {VERSION}")]
    Version(u8),
    /// The payload does not parse.
    #[error("malformed CBBA bulletin: {0}")]
    Malformed(String),
    /// It claims a sender other than the one it came from, or one outside the team.
    #[error("bulletin names sender {named}, but came from {from}")]
    Sender {
        /// The sender it names.
        named: u32,
        /// Where it came from.
        from: u32,
    },
    /// Its claims or timestamps are not one per task and one per agent.
    #[error(
        "bulletin holds {claims} claims and {heard} timestamps, expected {tasks} and {agents}"
    )]
    Shape {
        /// Claims it holds.
        claims: usize,
        /// Timestamps it holds.
        heard: usize,
        /// Tasks of the auction.
        tasks: usize,
        /// Agents of the team.
        agents: usize,
    },
    /// A claim names an agent outside the team, or bids a value that is not a positive
    /// finite number (or a bid without a winner).
    #[error("task {task}: claim {winner:?} with bid {bid} is impossible")]
    Claim {
        /// The task.
        task: usize,
        /// The winner it names.
        winner: Option<u32>,
        /// The bid.
        bid: f64,
    },
}

impl Bulletin {
    /// The datagram.
    pub fn encode(&self) -> Vec<u8> {
        let mut bytes = MAGIC.to_vec();
        bytes.push(VERSION);
        // Serialising plain integers, floats and vectors into a Vec cannot fail.
        bytes.extend(postcard::to_stdvec(self).expect("a bulletin serialises"));
        bytes
    }

    /// The bulletin in `bytes`, which came from agent `from` of a team of `agents` agents
    /// bidding on `tasks` tasks.
    pub fn decode(
        bytes: &[u8],
        from: u32,
        tasks: usize,
        agents: usize,
    ) -> Result<Bulletin, BulletinError> {
        let rest = bytes.strip_prefix(&MAGIC).ok_or(BulletinError::Magic)?;
        let (&version, payload) = rest.split_first().ok_or(BulletinError::Magic)?;
        if version != VERSION {
            return Err(BulletinError::Version(version));
        }
        let b: Bulletin =
            postcard::from_bytes(payload).map_err(|e| BulletinError::Malformed(e.to_string()))?;
        if b.sender != from || b.sender as usize >= agents {
            return Err(BulletinError::Sender {
                named: b.sender,
                from,
            });
        }
        if b.claims.len() != tasks || b.heard_us.len() != agents {
            return Err(BulletinError::Shape {
                claims: b.claims.len(),
                heard: b.heard_us.len(),
                tasks,
                agents,
            });
        }
        for (task, &Claim { winner, bid }) in b.claims.iter().enumerate() {
            let valid = match winner {
                Some(w) => (w as usize) < agents && bid.is_finite() && bid > 0.0,
                None => bid == 0.0,
            };
            if !valid {
                return Err(BulletinError::Claim { task, winner, bid });
            }
        }
        Ok(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sample() -> Bulletin {
        Bulletin {
            sender: 2,
            claims: vec![
                Claim {
                    winner: Some(1),
                    bid: 0.25,
                },
                Claim::NONE,
            ],
            heard_us: vec![Some(10), None, Some(1_000_000)],
        }
    }

    #[test]
    fn a_bulletin_round_trips() {
        let b = sample();
        assert_eq!(Bulletin::decode(&b.encode(), 2, 2, 3), Ok(b));
    }

    #[test]
    fn a_bulletin_cut_at_any_byte_is_refused() {
        let bytes = sample().encode();
        for cut in 0..bytes.len() {
            assert!(
                Bulletin::decode(&bytes[..cut], 2, 2, 3).is_err(),
                "cut at {cut}"
            );
        }
    }

    #[test]
    fn a_forged_sender_is_refused() {
        let bytes = sample().encode();
        assert_eq!(
            Bulletin::decode(&bytes, 1, 2, 3),
            Err(BulletinError::Sender { named: 2, from: 1 })
        );
    }

    #[test]
    fn a_bulletin_for_another_team_is_refused() {
        let bytes = sample().encode();
        assert!(matches!(
            Bulletin::decode(&bytes, 2, 3, 3),
            Err(BulletinError::Shape { .. })
        ));
        assert!(matches!(
            Bulletin::decode(&bytes, 2, 2, 4),
            Err(BulletinError::Shape { .. })
        ));
        let mut other = bytes.clone();
        other[4] = 9;
        assert_eq!(
            Bulletin::decode(&other, 2, 2, 3),
            Err(BulletinError::Version(9))
        );
        other[0] = b'X';
        assert_eq!(Bulletin::decode(&other, 2, 2, 3), Err(BulletinError::Magic));
    }

    #[test]
    fn impossible_claims_are_refused() {
        for (winner, bid) in [
            (Some(7), 1.0),
            (Some(1), f64::NAN),
            (Some(1), -1.0),
            (Some(1), f64::INFINITY),
            (None, 0.5),
        ] {
            let mut b = sample();
            b.claims[0] = Claim { winner, bid };
            assert!(
                matches!(
                    Bulletin::decode(&b.encode(), 2, 2, 3),
                    Err(BulletinError::Claim { task: 0, .. })
                ),
                "{winner:?} {bid}"
            );
        }
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
            let mut framed = MAGIC.to_vec();
            framed.push(VERSION);
            framed.extend(&bytes);
            let _ = Bulletin::decode(&framed, 0, 3, 4);
            let _ = Bulletin::decode(&bytes, 0, 3, 4);
        }
    }
}
