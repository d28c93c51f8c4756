//! The goal to be found first: a team that starts out of sight of the goal searches for it,
//! one robot sees it, and the chain forms; a scenario that cannot hide the goal is refused
//! with the field that says why.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mrbp_sim::trial::{run_trial, EventKind, TrialOptions};
use mrbp_sim::Scenario;

#[path = "support/scenario_text.rs"]
mod scenario_text;
use scenario_text::field_error;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/unknown")
        .join(name)
}

#[test]
fn a_team_that_starts_blind_finds_the_goal_and_then_forms_the_chain() {
    let s = Scenario::load(&shipped("paper-3-unknown.toml"), Some(7)).unwrap();
    assert!(!s.goal_known);
    for pose in &s.poses {
        assert!(pose.position().distance(s.start) <= 3.0, "{pose:?}");
        assert!(!mrbp_cos::sees(
            &s.map,
            pose.position(),
            s.goals[0],
            s.mrbp.sight_range
        ));
    }
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions::default();
    let outcome = run_trial(&s, &model, &options, |_| ControlFlow::Continue(())).unwrap();
    let report = &outcome.report;
    assert!(report.success, "{report:?}");
    let sighted = report.goal_sighted_at_s.expect("the goal was seen");
    let formed = report.chain_formed_at_s.expect("the chain formed");
    assert!(sighted > 0.0 && formed >= sighted, "{sighted} {formed}");
    // The sighting is logged once, by the robot that made it.
    let sightings: Vec<_> = (outcome.records.events.iter())
        .filter(|e| matches!(e.what, EventKind::GoalSighted { goal: 0 }))
        .collect();
    assert_eq!(sightings.len(), 1);
    assert_eq!(sightings[0].t, sighted);
    assert!(sightings[0].robot.is_some());
    // The robots spread out to search: the team drove farther than to the nearest place.
    let driven: f64 = report.robots.iter().map(|r| r.distance_m).sum();
    assert!(driven > 5.0 * 10.0, "{driven} m");
}

#[test]
fn a_known_goal_is_seen_at_once_by_the_robot_placed_to_see_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-3.toml");
    let s = Scenario::load(&path, Some(0)).unwrap();
    assert!(s.goal_known);
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        frame_period_s: None,
        ..TrialOptions::default()
    };
    let mut short = s.clone();
    short.duration_s = 1.0;
    let outcome = run_trial(&short, &model, &options, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(outcome.report.goal_sighted_at_s, Some(0.0));
}

#[test]
fn a_goal_that_cannot_be_hidden_or_a_bad_radius_is_refused_by_its_field() {
    let head = "map = \"FLOOR\"\nstart = [2.0, 10.0]\ngoal = [21.0, 2.0]\ngoal_known = false\n";
    // Robot 0 placed where paper-3 puts its seer: it sees the goal.
    let seer = format!("{head}[team]\nrobots = 3\nposes = [[18.78, 9.28, -1.27]]\n");
    let (field, reason) = field_error(&seer);
    assert_eq!(field, "team.poses[0]");
    assert!(reason.contains("goal_known = false"), "{reason}");
    for bad in ["0.0", "-1.0", "nan"] {
        let text = format!("{head}[team]\nrobots = 3\naround_start_m = {bad}\n");
        assert_eq!(field_error(&text).0, "team.around_start_m", "{bad}");
    }
    // More robots than fit near the start.
    let crowd = format!("{head}[team]\nrobots = 40\naround_start_m = 0.5\n");
    assert_eq!(field_error(&crowd).0, "team.robots");
}
