//! The trial runner on the shipped floor: determinism and physical honesty of a whole run.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;

use mrbp_sim::trial::{run_trial, TrialOptions, TrialOutcome};
use mrbp_sim::{Scenario, ScenarioSource};
use sha2::{Digest, Sha256};

#[path = "support/invariants.rs"]
mod invariants;

fn scenario(seed: u64, duration_s: f64) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-1.toml");
    let source = ScenarioSource::read(&path).unwrap();
    let mut file = source.file.clone();
    file.seed = seed;
    file.duration_s = duration_s;
    source.resolve(file).unwrap()
}

fn run(s: &Scenario) -> TrialOutcome {
    let model = Arc::new(s.model(None).unwrap());
    run_trial(s, &model, &TrialOptions::default(), |_| {
        ControlFlow::Continue(())
    })
    .unwrap()
}

fn digest(outcome: &TrialOutcome) -> ([u8; 32], [u8; 32]) {
    let json = serde_json::to_string_pretty(&outcome.report).unwrap();
    (
        Sha256::digest(json.as_bytes()).into(),
        Sha256::digest(outcome.records.poses.as_csv().as_bytes()).into(),
    )
}

#[test]
fn the_same_scenario_and_seed_give_byte_identical_run_json_and_poses_csv() {
    let s = scenario(3, 40.0);
    let (a, b) = (run(&s), run(&s));
    assert_eq!(digest(&a), digest(&b));
    assert!(a.report.messages_total > 0, "the robots talked");
    let other = run(&scenario(4, 40.0));
    assert_ne!(digest(&a).1, digest(&other).1, "another seed, another run");
}

#[test]
fn a_run_never_puts_a_robot_in_a_wall_or_on_another_robot_and_never_teleports() {
    let s = scenario(1, 60.0);
    let outcome = run(&s);
    let csv = outcome.records.poses.as_csv();
    let moved = invariants::check_poses(&s.map, csv, s.mrbp.robot_radius_m, 0.5);
    assert!(
        moved > 1.0,
        "the robots drove ({moved} m): the checks saw motion"
    );
}

/// Regression: a baseline that could assign nobody (a chain of five for a team of three)
/// ran its trial with every robot standing still and reported status ok.
#[test]
fn a_baseline_that_cannot_assign_says_why_instead_of_running_a_trial() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-5.toml");
    let mut s = Scenario::load(&path, Some(0)).unwrap();
    s.poses.truncate(3);
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        method: mrbp_sim::trial::Method::Optimal,
        ..TrialOptions::default()
    };
    let Err(err) = run_trial(&s, &model, &options, |_| ControlFlow::Continue(())) else {
        panic!("no trial without a plan");
    };
    let text = err.to_string();
    assert!(text.contains("needs 5 robots, the team has 3"), "{text}");
}

/// On the shipped floor a goal at (21, 15) needs a chain of three with the full link margin
/// and of two with half of it: a team of two plans with half, and the trial says so.
#[test]
fn a_baseline_that_plans_with_a_smaller_margin_says_so() {
    let mut s = scenario(0, 5.0);
    s.goals = vec![mrbp_cos::Point::new(21.0, 15.0)];
    s.poses.truncate(2);
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        method: mrbp_sim::trial::Method::Optimal,
        ..TrialOptions::default()
    };
    let outcome = run_trial(&s, &model, &options, |_| ControlFlow::Continue(())).unwrap();
    let half = s.mrbp.link_margin_m / 2.0;
    assert!(outcome
        .records
        .events
        .iter()
        .any(|e| e.what == mrbp_sim::trial::EventKind::ReducedMargin { margin_m: half }));
}
