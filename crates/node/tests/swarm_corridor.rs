//! The node in a swarm, on the toy corridor model: chains form, also with 30% loss, and
//! form again after the robot whose loss breaks the chain is stopped.
//!
//! As docs/model.md, section 9, says of the faithful model, chains form but need not hold: these tests
//! measure when the allocations *first* form a chain, over ten seeds each, and print how
//! many still form one at the end.

use std::sync::Arc;
use std::time::Duration;

use mrbp_node::testing::{Corridor, NetworkConfig, Swarm};
use mrbp_node::{Event, Instant, NodeConfig, RobotId};

/// Corridor of 16 cells with reach 4, goal at cell 15: only the robot at 14 sees it; a
/// minimal chain needs four robots (14, 10, 6, 2), so one of the six may fail.
const GOAL: usize = 15;
const POSITIONS: [usize; 6] = [14, 1, 3, 8, 9, 5];
const SEEDS: u64 = 10;

fn secs(s: u64) -> Instant {
    Instant::from_micros(s * 1_000_000)
}

fn swarm(seed: u64, network: NetworkConfig) -> (Arc<Corridor>, Swarm<Corridor>) {
    let corridor = Arc::new(Corridor::new(16, 4).expect("a valid corridor"));
    let configs = (0..POSITIONS.len() as u64)
        .map(|i| NodeConfig {
            seed: seed * 100 + i,
            ..NodeConfig::default()
        })
        .collect();
    let mut s = Swarm::new(corridor.clone(), configs, network).expect("valid configurations");
    for (i, &p) in POSITIONS.iter().enumerate() {
        s.observe(i, corridor.observe(p, GOAL));
    }
    (corridor, s)
}

/// Runs every seed until the allocations first form a chain (or 60 s pass), then 60 s more;
/// returns (seeds that formed one, seeds still in one at the end, mean messages to form).
fn first_chains(network: impl Fn(u64) -> NetworkConfig) -> (u64, u64, f64) {
    let (mut formed, mut held, mut messages) = (0, 0, 0u64);
    for seed in 0..SEEDS {
        let (c, mut s) = swarm(seed, network(seed));
        if s.drive_until(secs(60), |s| c.is_chain(GOAL, &s.allocations()))
            .is_some()
        {
            formed += 1;
            messages += s.advice_sent();
            let later = s.now() + Duration::from_secs(60);
            s.drive(later);
            held += u64::from(c.is_chain(GOAL, &s.allocations()));
        }
    }
    (formed, held, messages as f64 / formed.max(1) as f64)
}

#[test]
fn allocations_first_form_a_chain() {
    let (formed, held, messages) = first_chains(|seed| NetworkConfig {
        seed,
        ..NetworkConfig::default()
    });
    println!("lossless: {formed}/{SEEDS} formed a chain after {messages:.1} messages on average, {held} held 60 s later");
    assert!(formed >= 9, "only {formed} of {SEEDS} seeds formed a chain");
}

#[test]
fn with_30_percent_loss_allocations_still_form_a_chain() {
    let (formed, held, messages) = first_chains(|seed| NetworkConfig {
        loss: 0.3,
        duplicate: 0.05,
        jitter: Duration::from_millis(30),
        seed,
        ..NetworkConfig::default()
    });
    println!("30% loss: {formed}/{SEEDS} formed a chain after {messages:.1} messages on average, {held} held 60 s later");
    assert!(formed >= 8, "only {formed} of {SEEDS} seeds formed a chain");
}

#[test]
fn stopping_the_robot_whose_loss_breaks_the_chain_is_noticed_and_a_chain_forms_again() {
    let (mut trials, mut recovered) = (0, 0);
    for seed in 0..SEEDS {
        let (c, mut s) = swarm(
            seed,
            NetworkConfig {
                seed,
                ..NetworkConfig::default()
            },
        );
        // The goal is only seen from where robot 0 stands: stopping it leaves no chain to
        // form, so the robot stopped is a cut vertex among the others.
        let Some((cut, _)) = c.chain_and_cut_robot(&mut s, GOAL, secs(60), 1) else {
            continue;
        };
        trials += 1;
        let stopped_at = s.now();
        s.stop(cut);
        let timeout = NodeConfig::default().neighbour_timeout;
        s.drive(stopped_at + timeout + Duration::from_millis(2));
        for i in (0..POSITIONS.len()).filter(|&i| i != cut) {
            assert!(
                !s.node(i).neighbours().contains(&RobotId(cut as u32)),
                "seed {seed}: robot {i} still lists the stopped robot {cut}"
            );
            assert!(s.node(i).incoming_advice(RobotId(cut as u32)).is_none());
        }
        assert!(s
            .events()
            .iter()
            .any(|&(t, _, e)| e == Event::NeighbourDown(RobotId(cut as u32)) && t > stopped_at));
        let limit = s.now() + Duration::from_secs(60);
        recovered += u64::from(
            s.drive_until(limit, |s| c.is_chain(GOAL, &s.allocations()))
                .is_some(),
        );
    }
    println!("fault: {recovered}/{trials} formed a chain again after the cut robot stopped");
    assert!(trials >= 5, "only {trials} trials had a cut robot to stop");
    assert!(
        recovered * 10 >= trials * 8,
        "only {recovered} of {trials} recovered"
    );
}

#[test]
fn a_seed_reproduces_a_run_bit_for_bit() {
    let run = || {
        let (_, mut s) = swarm(
            3,
            NetworkConfig {
                loss: 0.2,
                jitter: Duration::from_millis(20),
                seed: 3,
                ..NetworkConfig::default()
            },
        );
        s.drive(secs(20));
        let beliefs: Vec<Vec<f32>> = s
            .nodes()
            .iter()
            .map(|n| n.belief().as_slice().to_vec())
            .collect();
        (s.events().to_vec(), beliefs, s.network_stats())
    };
    assert_eq!(run(), run());
}

#[test]
fn a_partition_drops_the_other_side_and_healing_brings_it_back() {
    let (_, mut s) = swarm(1, NetworkConfig::default());
    s.drive(secs(5));
    assert_eq!(s.node(0).neighbours().len(), 5);
    s.partition(&[0, 0, 0, 1, 1, 1]);
    s.drive(secs(8));
    assert_eq!(s.node(0).neighbours(), vec![RobotId(1), RobotId(2)]);
    assert_eq!(s.node(4).neighbours(), vec![RobotId(3), RobotId(5)]);
    s.heal();
    s.drive(secs(10));
    assert_eq!(s.node(0).neighbours().len(), 5);
}
