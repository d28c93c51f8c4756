//! A root at the edge of sight, and a root lost before it advised anyone (issue 33): the
//! shipped scenarios of `scenarios/edge/` form their chain in each of ten seeds, and nobody
//! stands idle for long on the way.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mrbp_sim::trial::{run_trial, EventKind, RunReport, TrialOptions, TrialOutcome};
use mrbp_sim::Scenario;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/edge")
        .join(name)
}

/// Every seed of 0-9 of scenario `name`, run on two threads, in seed order.
fn ten_seeds(name: &str) -> Vec<(Scenario, TrialOutcome)> {
    let run = |seed: u64| {
        let s = Scenario::load(&shipped(name), Some(seed)).unwrap();
        let model = Arc::new(s.model(None).unwrap());
        let options = TrialOptions::default();
        let outcome = run_trial(&s, &model, &options, |_| ControlFlow::Continue(())).unwrap();
        (s, outcome)
    };
    std::thread::scope(|scope| {
        let odd = scope.spawn(|| (1..10).step_by(2).map(run).collect::<Vec<_>>());
        let even: Vec<_> = (0..10).step_by(2).map(run).collect();
        let odd = odd.join().expect("the odd seeds ran");
        even.into_iter()
            .zip(odd)
            .flat_map(|(e, o)| [e, o])
            .collect()
    })
}

fn idle_below_30_s(report: &RunReport) {
    assert!(report.counts.idle_team_s <= 30.0, "{report:?}");
}

#[test]
fn a_root_5_cm_inside_its_sight_range_still_leads_to_a_chain_in_ten_seeds() {
    for (s, outcome) in ten_seeds("root-at-the-edge.toml") {
        let root = s.poses[0].position();
        let d = root.distance(s.goals[0]);
        assert!((7.8..=8.0).contains(&d), "{d} m");
        assert!(mrbp_cos::sees(&s.map, root, s.goals[0], s.mrbp.sight_range));
        let report = &outcome.report;
        assert!(report.success, "seed {}: {report:?}", s.seed);
        assert!(report.chain_at_end, "seed {}", s.seed);
        idle_below_30_s(report);
    }
}

#[test]
fn a_team_whose_root_dies_before_advising_anyone_finds_the_goal_in_ten_seeds() {
    for (s, outcome) in ten_seeds("root-lost-at-once.toml") {
        let events = &outcome.records.events;
        let killed_at = (events.iter())
            .find(|e| matches!(e.what, EventKind::Killed) && e.robot == Some(0))
            .map(|e| e.t);
        let killed_at = killed_at.expect("robot 0 was killed");
        assert!(killed_at < 0.06, "seed {}: {killed_at}", s.seed);
        // Nobody was recruited by the root: its place was known to nobody.
        assert!(
            !events.iter().any(|e| matches!(
                e.what,
                EventKind::Role {
                    predecessor: Some(0),
                    ..
                }
            )),
            "seed {}",
            s.seed
        );
        let report = &outcome.report;
        assert!(report.success, "seed {}: {report:?}", s.seed);
        let recovered = report
            .recovered_at_s
            .expect("the chain stood after the kill");
        let sighted = report.goal_sighted_at_s.unwrap_or(0.0);
        assert!(recovered > killed_at, "seed {}: {recovered}", s.seed);
        assert!(sighted <= recovered, "seed {}", s.seed);
        idle_below_30_s(report);
    }
}

#[test]
fn a_root_beside_a_door_frame_whose_place_needs_one_robot_too_many_moves_and_the_chain_forms_in_ten_seeds(
) {
    for (s, outcome) in ten_seeds("root-by-a-door.toml") {
        let root = s.poses[0].position();
        let d = root.distance(s.goals[0]);
        assert!((7.8..=8.0).contains(&d), "{d} m");
        assert!(mrbp_cos::sees(&s.map, root, s.goals[0], s.mrbp.sight_range));
        // What makes the case: a chain whose root stays in the doorway needs six robots, and
        // the team has five.
        let model = s.model(None).unwrap();
        let here = model.lattice().nearest(root).unwrap().index();
        let team = s.poses.len();
        assert_eq!(team, 5);
        assert_eq!(model.robots_needed_from(here, team), team + 1);
        let report = &outcome.report;
        assert!(report.success, "seed {}: {report:?}", s.seed);
        assert!(report.chain_at_end, "seed {}", s.seed);
        // The chain's robot by the goal (robot 0, unless another robot that sees the goal
        // nearer the start took over as the root) stands where the team suffices, not in
        // the doorway, and sees the goal from there.
        let last = *report.chain.last().expect("a chain stands");
        let end = &report.robots[last as usize];
        let at = mrbp_cos::Point::new(end.final_pose[0], end.final_pose[1]);
        let there = model.lattice().nearest(at).unwrap().index();
        assert_ne!(there, here, "seed {}: {end:?}", s.seed);
        assert!(
            model.robots_needed_from(there, team) <= team,
            "seed {}",
            s.seed
        );
        assert!(
            mrbp_cos::sees(&s.map, at, s.goals[0], s.mrbp.sight_range),
            "seed {}",
            s.seed
        );
        idle_below_30_s(report);
    }
}
