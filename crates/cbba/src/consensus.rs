//! The consensus phase's decision rule: what a receiver does with one task's entry of a
//! neighbour's bulletin (Choi, Brunet and How 2009, Table 1).
//!
//! For task `j`, receiver `i` holds a winner `z_ij` and a winning bid `y_ij`; sender `k`
//! holds `z_kj` and `y_kj`. Each also holds, per agent `m`, the time `s_m` of the newest
//! information it has from `m`. The rule compares winners first, then (where the winners
//! are third agents) whose information about them is newer, then the bids.

/// What the receiver does with its entry for a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// Take the sender's winner and bid.
    Update,
    /// Forget the task's winner: nobody holds it.
    Reset,
    /// Keep its own entry.
    Leave,
}

/// One side's entry for a task: its winner (`None`: unassigned) and the winning bid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Claim {
    /// The agent that wins the task, as this side believes.
    pub winner: Option<u32>,
    /// The bid it wins with (0 when unassigned).
    pub bid: f64,
}

impl Claim {
    /// Nobody holds the task.
    pub const NONE: Claim = Claim {
        winner: None,
        bid: 0.0,
    };
}

/// Whether `a` beats `b`: a higher bid, or an equal bid from the lower agent id (the
/// published tie-break, so that every agent ranks two claims the same way).
pub fn beats(a: Claim, b: Claim) -> bool {
    match (a.winner, b.winner) {
        (None, _) => false,
        (Some(_), None) => true,
        (Some(x), Some(y)) => a.bid > b.bid || (a.bid == b.bid && x < y),
    }
}

/// The decision of receiver `i` on sender `k`'s claim for one task. `newer(m)` says whether
/// the sender's information from agent `m` is newer than the receiver's (`s_km > s_im`).
pub fn decide(i: u32, k: u32, theirs: Claim, mine: Claim, newer: impl Fn(u32) -> bool) -> Decision {
    use Decision::{Leave, Reset, Update};
    let update_if = |c: bool| if c { Update } else { Leave };
    match theirs.winner {
        // The sender thinks it wins the task itself.
        Some(zk) if zk == k => match mine.winner {
            Some(zi) if zi == i => update_if(beats(theirs, mine)),
            Some(zi) if zi == k => Update,
            Some(m) => update_if(newer(m) || beats(theirs, mine)),
            None => Update,
        },
        // The sender thinks the receiver wins it.
        Some(zk) if zk == i => match mine.winner {
            Some(zi) if zi == i => Leave,
            Some(zi) if zi == k => Reset,
            Some(m) => {
                if newer(m) {
                    Reset
                } else {
                    Leave
                }
            }
            None => Leave,
        },
        // The sender thinks a third agent m wins it.
        Some(m) => match mine.winner {
            Some(zi) if zi == i => update_if(newer(m) && beats(theirs, mine)),
            Some(zi) if zi == k => {
                if newer(m) {
                    Update
                } else {
                    Reset
                }
            }
            Some(zi) if zi == m => update_if(newer(m)),
            Some(n) => {
                if newer(m) && (newer(n) || beats(theirs, mine)) {
                    Update
                } else if newer(n) && !newer(m) {
                    Reset
                } else {
                    Leave
                }
            }
            None => update_if(newer(m)),
        },
        // The sender thinks nobody holds it.
        None => match mine.winner {
            Some(zi) if zi == i => Leave,
            Some(zi) if zi == k => Update,
            Some(m) => update_if(newer(m)),
            None => Leave,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Decision::{Leave, Reset, Update};

    const I: u32 = 0;
    const K: u32 = 1;
    const M: u32 = 2;
    const N: u32 = 3;

    fn claim(winner: u32, bid: f64) -> Claim {
        Claim {
            winner: Some(winner),
            bid,
        }
    }

    fn never(_: u32) -> bool {
        false
    }

    fn always(_: u32) -> bool {
        true
    }

    /// One case: the sender's claim, the receiver's, whose news the sender has newer, and
    /// the decision of receiver `I` on sender `K`'s claim.
    type Case = (Claim, Claim, fn(u32) -> bool, Decision);

    fn check(cases: &[Case]) {
        for (n, &(theirs, mine, newer, expected)) in cases.iter().enumerate() {
            assert_eq!(decide(I, K, theirs, mine, newer), expected, "case {n}");
        }
    }

    #[test]
    fn a_sender_claiming_for_itself_wins_on_the_higher_bid() {
        check(&[
            (claim(K, 2.0), claim(I, 1.0), never, Update),
            (claim(K, 1.0), claim(I, 2.0), never, Leave),
            // Equal bids: the lower id wins, and the receiver (0) is lower.
            (claim(K, 1.0), claim(I, 1.0), never, Leave),
            (claim(K, 1.0), Claim::NONE, never, Update),
            (claim(K, 0.5), claim(K, 3.0), never, Update),
        ]);
    }

    #[test]
    fn a_claim_for_a_third_agent_needs_newer_news_of_it() {
        check(&[
            (claim(K, 1.0), claim(M, 2.0), never, Leave),
            (claim(K, 1.0), claim(M, 2.0), always, Update),
            (claim(M, 1.0), claim(M, 2.0), never, Leave),
            (claim(M, 1.0), claim(M, 2.0), always, Update),
            (claim(M, 1.0), Claim::NONE, never, Leave),
            (claim(M, 1.0), claim(K, 1.0), never, Reset),
            (claim(M, 3.0), claim(I, 1.0), always, Update),
            (claim(M, 3.0), claim(I, 1.0), never, Leave),
        ]);
    }

    #[test]
    fn two_different_third_agents_are_settled_by_whose_news_is_newer() {
        let newer_n: fn(u32) -> bool = |a| a == N;
        let newer_m: fn(u32) -> bool = |a| a == M;
        check(&[
            (claim(M, 1.0), claim(N, 2.0), newer_n, Reset),
            (claim(M, 3.0), claim(N, 2.0), newer_m, Update),
            (claim(M, 1.0), claim(N, 2.0), newer_m, Leave),
            (claim(M, 1.0), claim(N, 2.0), always, Update),
        ]);
    }

    #[test]
    fn a_sender_that_says_the_receiver_wins_never_overrules_it() {
        check(&[
            (claim(I, 1.0), claim(I, 1.0), always, Leave),
            (claim(I, 1.0), claim(K, 1.0), never, Reset),
            (claim(I, 1.0), claim(M, 1.0), always, Reset),
            (claim(I, 1.0), claim(M, 1.0), never, Leave),
            (claim(I, 1.0), Claim::NONE, always, Leave),
        ]);
    }

    #[test]
    fn an_unassigned_claim_releases_only_what_the_sender_held() {
        check(&[
            (Claim::NONE, claim(I, 1.0), always, Leave),
            (Claim::NONE, claim(K, 1.0), never, Update),
            (Claim::NONE, claim(M, 1.0), always, Update),
            (Claim::NONE, claim(M, 1.0), never, Leave),
            (Claim::NONE, Claim::NONE, always, Leave),
        ]);
    }

    #[test]
    fn ties_break_to_the_lower_id_and_nobody_beats_a_holder() {
        assert!(beats(claim(1, 1.0), claim(2, 1.0)));
        assert!(!beats(claim(2, 1.0), claim(1, 1.0)));
        assert!(beats(claim(5, 0.1), Claim::NONE));
        assert!(!beats(Claim::NONE, claim(5, 0.1)));
    }
}
