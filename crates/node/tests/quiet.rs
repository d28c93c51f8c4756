//! The quiet rules on the toy corridor: a settled chain says what it believes once a
//! refresh instead of every second, and under acknowledged quiet a robot withholds a
//! message only from a recipient whose beacons acknowledge one that said the same.

use mrbp_node::testing::{Corridor, NetworkConfig, Swarm};
use mrbp_node::{ChainRules, Instant, NodeConfig, ACKNOWLEDGED_REFRESH, QUIET_REFRESH};
use std::sync::Arc;

/// Corridor of 16 cells with reach 4, goal at cell 15: the minimal chain is 14, 10, 6, 2.
const GOAL: usize = 15;
const CHAIN: [usize; 4] = [14, 10, 6, 2];
/// The window in which messages are counted, after the team has settled.
const WINDOW_S: u64 = 20;

fn secs(s: u64) -> Instant {
    Instant::from_micros(s * 1_000_000)
}

/// A team standing at `positions`, robot `i` following `rules[i]`.
fn team(rules: &[ChainRules], positions: &[usize]) -> (Arc<Corridor>, Swarm<Corridor>) {
    let corridor = Arc::new(Corridor::new(16, 4).expect("a valid corridor"));
    let configs = (rules.iter().enumerate())
        .map(|(i, &rules)| NodeConfig {
            seed: 7 + i as u64,
            rules,
            ..NodeConfig::default()
        })
        .collect();
    let mut s = Swarm::new(corridor.clone(), configs, NetworkConfig::default())
        .expect("valid configurations");
    for (i, &p) in positions.iter().enumerate() {
        s.observe(i, corridor.observe(p, GOAL));
    }
    (corridor, s)
}

/// Messages (advice and shares) node `i` has sent so far.
fn messages(s: &Swarm<Corridor>, i: usize) -> u64 {
    let c = s.node(i).counters();
    c.advice_sent + c.shares_sent
}

/// Messages each robot sent in the window after 20 s of settling, and whether the
/// allocations formed the chain at every second of it.
fn settled_window(rules: ChainRules) -> (Vec<u64>, bool) {
    let (c, mut s) = team(&[rules; 4], &CHAIN);
    s.drive(secs(20));
    let before: Vec<u64> = (0..4).map(|i| messages(&s, i)).collect();
    let mut held = true;
    for t in 21..=20 + WINDOW_S {
        s.drive(secs(t));
        held &= c.is_chain(GOAL, &s.allocations());
    }
    let sent = (0..4).map(|i| messages(&s, i) - before[i]).collect();
    (sent, held)
}

#[test]
fn a_settled_chain_sends_a_message_per_robot_per_refresh_and_still_holds() {
    let loud = ChainRules {
        quiet_when_settled: false,
        acknowledged_quiet: false,
        ..ChainRules::TUNED
    };
    let told = ChainRules {
        acknowledged_quiet: false,
        ..ChainRules::TUNED
    };
    let (sent, held) = settled_window(loud);
    assert!(held);
    // One message a period (1 s) each, give or take the window's edges.
    assert!(sent.iter().all(|&n| n >= WINDOW_S - 1), "{sent:?}");
    for (rules, refresh) in [
        (told, QUIET_REFRESH),
        (ChainRules::TUNED, ACKNOWLEDGED_REFRESH),
    ] {
        let (sent, held) = settled_window(rules);
        assert!(held, "{rules:?}");
        let most = WINDOW_S / refresh.as_secs() + 1;
        assert!(sent.iter().all(|&n| n <= most), "{sent:?} with {rules:?}");
    }
}

#[test]
fn a_robot_withholds_only_what_its_recipient_acknowledges() {
    // The root at 14 advises robot 1 at 10 every period it has nothing else to say; robot 1,
    // a recruit without a successor, shares with the root. With its beacons acknowledging,
    // the root falls quiet; with its beacons silent on what it heard, the root goes on.
    let silent = ChainRules {
        acknowledged_quiet: false,
        ..ChainRules::TUNED
    };
    let root_sent = |recipient: ChainRules| {
        let (_, mut s) = team(&[ChainRules::TUNED, recipient], &CHAIN[..2]);
        s.drive(secs(10));
        let before = messages(&s, 0);
        s.drive(secs(10 + WINDOW_S));
        let withheld = s.node(0).counters().messages_withheld;
        (messages(&s, 0) - before, withheld)
    };
    let (acknowledged, withheld) = root_sent(ChainRules::TUNED);
    assert!(
        acknowledged <= WINDOW_S / QUIET_REFRESH.as_secs() + 1,
        "{acknowledged}"
    );
    assert!(withheld >= WINDOW_S - acknowledged, "{withheld}");
    let (unacknowledged, withheld) = root_sent(silent);
    assert!(unacknowledged >= WINDOW_S - 1, "{unacknowledged}");
    assert_eq!(withheld, 0);
}
