//! CBBA as a method of the trial runner: its robots bid over the simulated radio, drive to
//! the locations they win, form the chain, and re-run the auction when a winner dies.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;

use mrbp_sim::trial::{run_trial, EventKind, Method, TrialOptions, TrialOutcome};
use mrbp_sim::{CutVertex, FaultFile, KillTarget, Scenario, ScenarioSource};

fn scenario(name: &str, seed: u64, duration_s: f64, loss: f64) -> Scenario {
    with_faults(name, seed, duration_s, loss, Vec::new())
}

fn with_faults(
    name: &str,
    seed: u64,
    duration_s: f64,
    loss: f64,
    faults: Vec<FaultFile>,
) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"));
    let source = ScenarioSource::read(&path).unwrap();
    let mut file = source.file.clone();
    file.seed = seed;
    file.duration_s = duration_s;
    file.faults = faults;
    let mut s = source.resolve(file).unwrap();
    s.radio.loss = loss;
    s
}

fn run(s: &Scenario) -> TrialOutcome {
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        method: Method::Cbba,
        frame_period_s: None,
        ..TrialOptions::default()
    };
    run_trial(s, &model, &options, |_| ControlFlow::Continue(())).unwrap()
}

#[test]
fn cbba_robots_bid_over_a_lossy_radio_and_form_the_minimal_chain() {
    let s = scenario("paper-3", 6, 120.0, 0.3);
    let outcome = run(&s);
    let r = &outcome.report;
    assert_eq!(r.method, "cbba");
    assert!(r.success, "the chain stood: {r:?}");
    assert_eq!(Some(r.chain.len()), r.minimal_chain_robots);
    // Every robot broadcasts a bulletin at least every heartbeat: at least two a second.
    assert!(
        r.messages_total >= 2 * 5 * 100,
        "{} bulletins",
        r.messages_total
    );
    assert!(
        r.counts.bytes_sent > 50 * r.messages_total,
        "bulletins carry claims"
    );
    assert!(
        r.counts.datagrams_dropped_by_radio > 0,
        "30% of copies lost"
    );
    assert!(r.messages_until_allocation_chain.is_some());
    // The claims settled, after at least every robot's first bulletin.
    let agreed = r.messages_until_agreement.expect("the auction settled");
    assert!(
        (5..r.messages_total).contains(&agreed),
        "agreed after {agreed}"
    );
    // No MRBP node ran: no beacons.
    assert_eq!(r.counts.beacons_sent, 0);
}

#[test]
fn the_same_seed_gives_the_same_cbba_run() {
    let s = scenario("paper-2", 1, 40.0, 0.1);
    let (a, b) = (run(&s), run(&s));
    assert_eq!(a.report, b.report);
    assert_eq!(a.records.poses.as_csv(), b.records.poses.as_csv());
}

#[test]
fn a_killed_winners_location_is_auctioned_again_and_the_chain_recovers() {
    let kill = FaultFile {
        kill: KillTarget::Named(CutVertex::CutVertex),
        at_s: None,
        after_chain_s: Some(5.0),
        member: None,
    };
    let s = with_faults("paper-5-spare", 10, 200.0, 0.0, vec![kill]);
    let outcome = run(&s);
    let r = &outcome.report;
    let killed = r.killed.expect("the cut vertex was killed") as usize;
    assert!(r.recovered_at_s.is_some(), "a chain stood again: {r:?}");
    // Someone else was sent to a location after the kill.
    let after = r.killed_at_s.unwrap();
    let replaced = outcome.records.events.iter().any(|e| {
        e.t > after
            && e.robot.is_some_and(|i| i as usize != killed)
            && matches!(e.what, EventKind::Allocation { .. })
    });
    assert!(replaced, "a survivor took the dead robot's place");
}
