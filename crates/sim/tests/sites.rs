//! Task sites, the second allocation problem, on the shipped floor: the same node staffs
//! every site and staffs it again after a robot dies; the Hungarian method and CBBA staff it
//! too; a scenario that cannot work is refused by the field that says why.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mrbp_sim::trial::{run_trial, Method, TrialError, TrialOptions, TrialOutcome};
use mrbp_sim::{Fault, Scenario, ScenarioError};
use mrbp_sites::{every_site_staffed, staff};

#[path = "support/scenario_text.rs"]
mod scenario_text;
use scenario_text::{field_error, write_scenario};

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sites/four-sites.toml")
}

fn run(s: &Scenario, method: Method) -> Result<TrialOutcome, TrialError> {
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        method,
        frame_period_s: None,
        ..TrialOptions::default()
    };
    run_trial(s, &model, &options, |_| ControlFlow::Continue(()))
}

fn final_positions(outcome: &TrialOutcome) -> Vec<mrbp_cos::Point> {
    (outcome.records.trajectories.iter())
        .map(|path| *path.last().unwrap())
        .collect()
}

#[test]
fn mrbp_staffs_every_site_with_as_many_robots_as_it_needs_and_keeps_them_there() {
    let s = Scenario::load(&shipped(), Some(4)).unwrap();
    assert_eq!(s.sites.len(), 4);
    assert!(s.goals.is_empty());
    let outcome = run(&s, Method::Mrbp).unwrap();
    let report = &outcome.report;
    assert!(report.success, "{report:?}");
    assert!(report.chain_at_end);
    assert_eq!(report.minimal_chain_robots, Some(6));
    assert_eq!(report.goal_sighted_at_s, None);
    let finals = final_positions(&outcome);
    assert!(every_site_staffed(&s.sites, &finals));
    // Each site has exactly its robots near it; the seventh robot is spare.
    let staffed = staff(&s.sites, &finals);
    for (robots, site) in staffed.iter().zip(&s.sites) {
        assert_eq!(robots.len(), site.robots as usize);
    }
    assert!(report.messages_total > 0);
}

#[test]
fn a_site_whose_robot_dies_is_staffed_again_by_the_spare() {
    let mut s = Scenario::load(&shipped(), Some(4)).unwrap();
    s.replace_faults(&[Fault::KillCutVertex { after_chain_s: 5.0 }])
        .unwrap();
    let outcome = run(&s, Method::Mrbp).unwrap();
    let report = &outcome.report;
    let killed = report.killed.expect("a robot of a site was killed") as usize;
    assert!(report.recovered_at_s.is_some(), "{report:?}");
    assert!(report.success);
    let finals = final_positions(&outcome);
    let alive: Vec<_> = (0..finals.len()).filter(|&i| i != killed).collect();
    let live: Vec<_> = alive.iter().map(|&i| finals[i]).collect();
    assert!(every_site_staffed(&s.sites, &live));
}

#[test]
fn the_hungarian_method_and_cbba_staff_the_same_sites() {
    let s = Scenario::load(&shipped(), Some(4)).unwrap();
    let optimal = run(&s, Method::Optimal).unwrap();
    assert!(optimal.report.success);
    assert_eq!(optimal.report.messages_total, 0);
    let cbba = run(&s, Method::Cbba).unwrap();
    assert!(cbba.report.success);
    assert!(cbba.report.messages_until_agreement.is_some());
    // The optimum drives least.
    let driven = |o: &TrialOutcome| o.report.robots.iter().map(|r| r.distance_m).sum::<f64>();
    assert!(driven(&optimal) <= driven(&cbba) + 1.0);
}

/// A scenario of `rest` on the shipped floor, from the paper's start.
fn text(rest: &str) -> String {
    format!("map = \"FLOOR\"\nstart = [2.0, 10.0]\n{rest}")
}

#[test]
fn sites_that_cannot_work_are_refused_by_their_field() {
    let site =
        |x: f64, y: f64, robots: u32| format!("[[site]]\nat = [{x}, {y}]\nrobots = {robots}\n");
    let team = |n: usize| format!("[team]\nrobots = {n}\n");
    let cases = [
        (
            "goal.toml",
            format!("goal = [21.0, 2.0]\n{}{}", team(3), site(6.0, 16.0, 1)),
            "goal",
        ),
        (
            "wall.toml",
            format!("{}{}", team(3), site(0.05, 0.05, 1)),
            "site[0].at",
        ),
        (
            "none.toml",
            format!("{}{}{}", team(3), site(6.0, 16.0, 1), site(20.0, 10.0, 0)),
            "site[1].robots",
        ),
        (
            "crowd.toml",
            format!("{}{}", team(2), site(20.0, 10.0, 3)),
            "team.robots",
        ),
    ];
    for (name, rest, field) in cases {
        assert_eq!(field_error(&text(&rest)).0, field, "{name}");
    }
    // Five robots cannot stand 0.8 m apart within a metre of one point: the model says which
    // site has no room, naming its field.
    let (_dir, path) = write_scenario(&text(&format!("{}{}", team(6), site(20.0, 10.0, 5))));
    let s = Scenario::load(&path, None).unwrap();
    let geometry = Arc::new(s.model(None).unwrap());
    match s.sites_model(geometry) {
        Err(ScenarioError::Field { field, .. }) => assert_eq!(field, "site[0]"),
        other => panic!("expected a field error, got {other:?}"),
    }
}
