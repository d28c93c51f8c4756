//! The node in a swarm on the chain-of-sight model of the shipped floor (planning: the
//! robots stand still and observe once): the allocations form a chain of sight, also with
//! 30% loss, and form one again after the robot whose loss breaks it is stopped.
//!
//! The scene is the paper's first configuration: start `(2, 10)` in the west corridor, the
//! goal `(14, 18.5)` in the office above it, one robot at `(13, 17.5)` that sees the goal and
//! four at fixed free places in the corridor. As docs/model.md, section 9, says of the faithful model,
//! chains form but need not hold, so the tests measure when the allocations *first* form a
//! chain, over several seeds, and print per-seed figures (messages, time, whether the chain
//! still stands at the end).

use std::sync::{Arc, OnceLock};
use std::time::Duration;

use mrbp_cos::Point;
use mrbp_cos::{chain, cut_vertices, floor, ChainOfSight, CosObservation, CosParams, LocationId};
use mrbp_node::testing::{NetworkConfig, Swarm};
use mrbp_node::{Event, Instant, NodeConfig, RobotId};

const START: (f64, f64) = (2.0, 10.0);
const GOAL: (f64, f64) = (14.0, 18.5);
/// Robot 0 sees the goal; the others stand in the corridor, none of them at a chain place.
const POSITIONS: [(f64, f64); 5] = [
    (13.0, 17.5),
    (18.0, 10.0),
    (21.0, 9.0),
    (24.0, 10.5),
    (27.0, 10.0),
];
const SEEDS: u64 = 8;
/// Simulated time a chain has to form in (about 60 advice messages per robot).
const FORM_WITHIN: Duration = Duration::from_secs(60);
/// Simulated time after the first chain before looking whether one still stands.
const HOLD_FOR: Duration = Duration::from_secs(30);
/// Interval at which a standing chain is looked for after the first one.
const SAMPLE: Duration = Duration::from_millis(500);

fn point((x, y): (f64, f64)) -> Point {
    Point::new(x, y)
}

/// The model and each robot's one observation, built once for every test of this file.
fn scene() -> &'static (Arc<ChainOfSight>, Vec<CosObservation>) {
    static SCENE: OnceLock<(Arc<ChainOfSight>, Vec<CosObservation>)> = OnceLock::new();
    SCENE.get_or_init(|| {
        let model = ChainOfSight::build(floor(), point(START), CosParams::default(), None)
            .expect("the shipped floor sees the start");
        let goal = point(GOAL);
        let observations = POSITIONS
            .iter()
            .map(|&p| model.observe(point(p), model.sees(point(p), goal).then_some(0), vec![]))
            .collect();
        (Arc::new(model), observations)
    })
}

fn swarm(seed: u64, network: NetworkConfig) -> Swarm<ChainOfSight> {
    let (model, observations) = scene();
    let configs = (0..POSITIONS.len() as u64)
        .map(|i| NodeConfig {
            seed: seed * 100 + i,
            ..NodeConfig::default()
        })
        .collect();
    let mut s = Swarm::new(model.clone(), configs, network).expect("valid configurations");
    for (i, o) in observations.iter().enumerate() {
        s.observe(i, o.clone());
    }
    s
}

/// The robots with an allocation and the points of their allocated locations.
fn allocated(allocations: &[Option<usize>]) -> (Vec<usize>, Vec<Point>) {
    let lattice = scene().0.lattice();
    allocations
        .iter()
        .enumerate()
        .filter_map(|(robot, a)| a.map(|s| (robot, lattice.point(LocationId(s as u32)))))
        .unzip()
}

/// The robots of a shortest chain of sight over the allocated locations, if there is one.
fn allocation_chain(allocations: &[Option<usize>]) -> Option<Vec<usize>> {
    let model = &scene().0;
    let (robots, points) = allocated(allocations);
    let range = model.params().sight_range_m;
    chain(model.map(), point(START), &[point(GOAL)], &points, range)
        .map(|c| c.into_iter().map(|k| robots[k]).collect())
}

/// The robots whose loss alone breaks every chain over the allocated locations.
fn allocation_cuts(allocations: &[Option<usize>]) -> Vec<usize> {
    let model = &scene().0;
    let (robots, points) = allocated(allocations);
    let range = model.params().sight_range_m;
    cut_vertices(model.map(), point(START), &[point(GOAL)], &points, range)
        .into_iter()
        .map(|k| robots[k])
        .collect()
}

fn forms_chain(s: &Swarm<ChainOfSight>) -> bool {
    allocation_chain(&s.allocations()).is_some()
}

/// Runs every seed until the allocations first form a chain (or [`FORM_WITHIN`] passes),
/// then [`HOLD_FOR`] more; prints each seed (messages to the first chain, the share of the
/// following [`HOLD_FOR`] in which a chain stood, sampled every [`SAMPLE`]) and returns the
/// seeds that formed a chain.
fn first_chains(label: &str, network: impl Fn(u64) -> NetworkConfig) -> u64 {
    let mut formed = 0;
    for seed in 0..SEEDS {
        let mut s = swarm(seed, network(seed));
        let Some(at) = s.drive_until(Instant::ZERO + FORM_WITHIN, forms_chain) else {
            println!("{label} seed {seed}: no chain within {FORM_WITHIN:?}");
            continue;
        };
        formed += 1;
        let (messages, robots) = (s.advice_sent(), allocation_chain(&s.allocations()));
        let samples = (HOLD_FOR.as_millis() / SAMPLE.as_millis()) as u32;
        let standing = (1..=samples)
            .filter(|&k| {
                s.drive(at + SAMPLE * k);
                forms_chain(&s)
            })
            .count();
        println!(
            "{label} seed {seed}: chain {robots:?} at {at:?} after {messages} messages; \
             standing in {standing}/{samples} samples of the next {HOLD_FOR:?}, at the end: {}",
            forms_chain(&s)
        );
    }
    println!("{label}: {formed}/{SEEDS} seeds formed a chain");
    formed
}

#[test]
fn the_scene_has_a_chain_and_only_robot_0_sees_the_goal() {
    let (model, observations) = scene();
    let seeing: Vec<bool> = observations.iter().map(|o| o.sees_goal()).collect();
    assert_eq!(seeing, vec![true, false, false, false, false]);
    // The robots' own places form no chain: the team has to move for one.
    let lattice = model.lattice();
    let here: Vec<Option<usize>> = POSITIONS
        .iter()
        .map(|&p| lattice.nearest(point(p)).map(|id| id.index()))
        .collect();
    assert_eq!(allocation_chain(&here), None);
}

#[test]
fn allocations_form_a_chain_of_sight() {
    let formed = first_chains("lossless", |seed| NetworkConfig {
        seed,
        ..NetworkConfig::default()
    });
    assert_eq!(
        formed, SEEDS,
        "only {formed} of {SEEDS} seeds formed a chain"
    );
}

#[test]
fn with_30_percent_loss_allocations_still_form_a_chain_of_sight() {
    let formed = first_chains("30% loss", |seed| NetworkConfig {
        loss: 0.3,
        duplicate: 0.05,
        jitter: Duration::from_millis(30),
        seed,
        ..NetworkConfig::default()
    });
    assert_eq!(
        formed, SEEDS,
        "only {formed} of {SEEDS} seeds formed a chain"
    );
}

#[test]
fn stopping_the_cut_robot_is_noticed_in_time_and_a_chain_forms_again() {
    let timeout = NodeConfig::default().neighbour_timeout;
    let (mut trials, mut recovered) = (0, 0);
    for seed in 0..SEEDS {
        let mut s = swarm(
            seed,
            NetworkConfig {
                seed,
                ..NetworkConfig::default()
            },
        );
        if s.drive_until(Instant::ZERO + FORM_WITHIN, forms_chain)
            .is_none()
        {
            println!("fault seed {seed}: no chain to break");
            continue;
        }
        // Robot 0 alone sees the goal: without it nobody knows where the goal is, so the
        // robot stopped is a cut vertex among the others, as in the paper's fault trials.
        let Some(cut) = allocation_cuts(&s.allocations())
            .into_iter()
            .find(|&r| r != 0)
        else {
            println!("fault seed {seed}: only robot 0 is a cut vertex");
            continue;
        };
        trials += 1;
        let mut without = s.allocations();
        without[cut] = None;
        assert_eq!(
            allocation_chain(&without),
            None,
            "seed {seed}: {cut} is a cut vertex"
        );
        let gone = RobotId(cut as u32);
        let listed: Vec<usize> = (0..POSITIONS.len())
            .filter(|&i| i != cut && s.node(i).neighbours().contains(&gone))
            .collect();
        let stopped_at = s.now();
        s.stop(cut);
        s.drive(stopped_at + timeout + Duration::from_millis(2));
        for i in (0..POSITIONS.len()).filter(|&i| i != cut) {
            assert!(
                !s.node(i).neighbours().contains(&gone),
                "seed {seed}: robot {i} still lists the stopped robot {cut}"
            );
            assert!(s.node(i).incoming_advice(gone).is_none());
        }
        for &i in &listed {
            let me = RobotId(i as u32);
            assert!(
                s.events().iter().any(|&(t, who, e)| who == me
                    && e == Event::NeighbourDown(gone)
                    && t > stopped_at),
                "seed {seed}: robot {i} never reported robot {cut} down"
            );
        }
        let again = s.drive_until(s.now() + FORM_WITHIN, forms_chain);
        println!(
            "fault seed {seed}: stopped robot {cut} at {stopped_at:?}, chain again after {:?}",
            again.map(|t| t - stopped_at)
        );
        recovered += u64::from(again.is_some());
    }
    println!("fault: {recovered}/{trials} formed a chain again after the cut robot stopped");
    assert!(
        trials >= SEEDS / 2,
        "only {trials} trials had a cut robot to stop"
    );
    assert_eq!(recovered, trials, "only {recovered} of {trials} recovered");
}
