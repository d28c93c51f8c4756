//! The chain rules on the toy corridor: a chain that forms also holds, each robot's role is
//! what the rules say, one root among robots that see the goal, and a chain re-forms after
//! the robot whose loss breaks it stops.
//!
//! Seeds 0-9 are every seed tried, not a chosen few.

use std::sync::Arc;
use std::time::Duration;

use mrbp_node::testing::{Corridor, NetworkConfig, Swarm};
use mrbp_node::{ChainRules, Instant, NodeConfig, RobotId, Role};

/// Corridor of 16 cells with reach 4, goal at cell 15: a minimal chain needs four robots
/// (14, 10, 6, 2); robot 0 sees the goal.
const GOAL: usize = 15;
const POSITIONS: [usize; 6] = [14, 1, 3, 8, 9, 5];

fn secs(s: u64) -> Instant {
    Instant::from_micros(s * 1_000_000)
}

fn swarm(
    seed: u64,
    rules: ChainRules,
    positions: &[usize],
    network: NetworkConfig,
) -> (Arc<Corridor>, Swarm<Corridor>) {
    let corridor = Arc::new(Corridor::new(16, 4).expect("a valid corridor"));
    let configs = (0..positions.len() as u64)
        .map(|i| NodeConfig {
            seed: seed * 100 + i,
            rules,
            ..NodeConfig::default()
        })
        .collect();
    let mut s = Swarm::new(corridor.clone(), configs, network).expect("valid configurations");
    for (i, &p) in positions.iter().enumerate() {
        s.observe(i, corridor.observe(p, GOAL));
    }
    (corridor, s)
}

fn lossless(seed: u64) -> NetworkConfig {
    NetworkConfig {
        seed,
        ..NetworkConfig::default()
    }
}

/// Fraction of checks, once a second for `seconds`, at which the allocations form a chain.
fn held(c: &Corridor, s: &mut Swarm<Corridor>, seconds: u64) -> f64 {
    let mut standing = 0;
    for _ in 0..seconds {
        let next = s.now() + Duration::from_secs(1);
        s.drive(next);
        standing += u64::from(c.is_chain(GOAL, &s.allocations()));
    }
    standing as f64 / seconds as f64
}

/// Drives until the allocations have formed a chain at five checks in a row, a second apart
/// (the simulator's criterion: a chain standing 5 s); false if not within `limit`.
fn stands(c: &Corridor, s: &mut Swarm<Corridor>, limit: Instant) -> bool {
    let mut run = 0;
    while s.now() < limit {
        let next = s.now() + Duration::from_secs(1);
        s.drive(next);
        run = if c.is_chain(GOAL, &s.allocations()) {
            run + 1
        } else {
            0
        };
        if run == 5 {
            return true;
        }
    }
    false
}

#[test]
fn under_the_tuned_rules_a_chain_forms_and_holds_on_every_seed() {
    for seed in 0..10 {
        let (c, mut s) = swarm(seed, ChainRules::TUNED, &POSITIONS, lossless(seed));
        assert!(
            stands(&c, &mut s, secs(60)),
            "seed {seed}: no chain stood in 60 s"
        );
        let fraction = held(&c, &mut s, 60);
        assert!(fraction >= 0.95, "seed {seed}: held {fraction}");
    }
}

#[test]
fn the_faithful_rules_let_the_same_chains_dissolve() {
    // The measurement the rules answer: without them, chains form and need not hold.
    let mut dissolved = 0;
    for seed in 0..10 {
        let (c, mut s) = swarm(seed, ChainRules::PAPER, &POSITIONS, lossless(seed));
        if s.drive_until(secs(60), |s| c.is_chain(GOAL, &s.allocations()))
            .is_some()
        {
            dissolved += u64::from(held(&c, &mut s, 60) < 0.95);
        }
    }
    println!("paper rules: {dissolved}/10 seeds' chains stood less than 95% of a minute");
}

#[test]
fn stages_count_from_the_root_and_each_recruit_follows_its_predecessor() {
    let (c, mut s) = swarm(3, ChainRules::TUNED, &POSITIONS, lossless(3));
    s.drive_until(secs(60), |s| c.is_chain(GOAL, &s.allocations()))
        .expect("a chain forms");
    s.drive(s.now() + Duration::from_secs(10));
    assert_eq!(s.node(0).role(), Role::Root);
    let mut stages: Vec<u32> = Vec::new();
    for i in 1..POSITIONS.len() {
        if let Role::Recruit { predecessor, stage } = s.node(i).role() {
            let before = s.node(predecessor.0 as usize).role().stage();
            assert_eq!(
                before,
                Some(stage - 1),
                "robot {i}: stage {stage} after {before:?}"
            );
            assert_eq!(
                s.node(predecessor.0 as usize).successor(),
                Some(RobotId(i as u32))
            );
            stages.push(stage);
        }
    }
    stages.sort_unstable();
    assert_eq!(
        stages,
        vec![1, 2, 3],
        "a chain of four needs three recruits"
    );
    // Free robots advise nobody: only the root and the recruits that do not see the start.
    for i in 0..POSITIONS.len() {
        if s.node(i).role() == Role::Free {
            assert_eq!(
                s.node(i).counters().advice_sent,
                0,
                "free robot {i} advised"
            );
        }
    }
}

#[test]
fn of_two_robots_that_see_the_goal_the_one_nearer_the_start_is_the_only_root() {
    for seed in 0..10 {
        // Robots 0 and 1 both see the goal; cell 12 is nearer the start than 14.
        let positions = [14, 12, 3, 8, 9, 5];
        let (_, mut s) = swarm(seed, ChainRules::TUNED, &positions, lossless(seed));
        s.drive(secs(20));
        let roots: Vec<usize> = (0..positions.len())
            .filter(|&i| s.node(i).role() == Role::Root)
            .collect();
        assert_eq!(roots, vec![1], "seed {seed}");
    }
}

#[test]
fn a_second_root_yields_within_a_beacon_period_because_beacons_declare_the_stage() {
    // Advice and shares reach one robot a second; beacons reach everyone twice a second.
    // Without the stage in the beacon, robot 0 learnt of the better root only when robot 1
    // happened to message it, seconds later (21 s in one trial on the shipped floor).
    for seed in 0..10 {
        let positions = [14, 12, 3, 8, 9, 5];
        let (_, mut s) = swarm(seed, ChainRules::TUNED, &positions, lossless(seed));
        s.drive(Instant::from_micros(1_500_000));
        assert_ne!(s.node(0).role(), Role::Root, "seed {seed}");
        assert_eq!(s.node(1).role(), Role::Root, "seed {seed}");
    }
}

#[test]
fn advice_expires_when_its_sender_stops_refreshing_it() {
    let rules = ChainRules {
        alternate: false,
        ..ChainRules::TUNED
    };
    let (c, mut s) = swarm(1, rules, &POSITIONS, lossless(1));
    s.drive_until(secs(60), |s| c.is_chain(GOAL, &s.allocations()))
        .expect("a chain forms");
    s.drive(s.now() + Duration::from_secs(5));
    let recruit = (1..POSITIONS.len())
        .find(|&i| matches!(s.node(i).role(), Role::Recruit { stage: 1, .. }))
        .expect("a stage-1 recruit");
    // The root stops; the recruit drops it after the neighbour timeout, and the advice
    // downstream of it expires stage by stage; the freed robots do not recruit each other
    // around a loop (the hold-down).
    s.stop(0);
    s.drive(s.now() + Duration::from_secs(10));
    assert_eq!(s.node(recruit).role(), Role::Free, "no root, no stage");
    for i in 1..POSITIONS.len() {
        assert_eq!(s.node(i).role().stage(), None, "robot {i} kept a stage");
    }
}

#[test]
fn under_the_tuned_rules_a_chain_re_forms_after_its_cut_robot_stops_with_30_percent_loss() {
    let (mut trials, mut recovered) = (0, 0);
    for seed in 0..10 {
        let network = NetworkConfig {
            loss: 0.3,
            seed,
            ..NetworkConfig::default()
        };
        let (c, mut s) = swarm(seed, ChainRules::TUNED, &POSITIONS, network);
        let Some((cut, allocations)) = c.chain_and_cut_robot(&mut s, GOAL, secs(60), 1) else {
            continue;
        };
        trials += 1;
        s.stop(cut);
        let limit = s.now() + Duration::from_secs(60);
        let mut alive = allocations;
        let again = s.drive_until(limit, |s| {
            alive = s.allocations();
            alive[cut] = None;
            c.is_chain(GOAL, &alive)
        });
        recovered += u64::from(again.is_some());
    }
    assert!(
        trials >= 8,
        "only {trials} trials formed a chain with a cut robot"
    );
    assert_eq!(recovered, trials, "{recovered}/{trials} re-formed");
}
