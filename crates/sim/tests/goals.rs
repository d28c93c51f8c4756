//! Several goals on the shipped floor: a tree of sight from the start to every goal, formed
//! by MRBP and by the centralised baseline, and a scenario file that names its goals wrongly.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mrbp_cos::chain;
use mrbp_sim::trial::{run_trial, EventKind, Method, TrialOptions, TrialOutcome};
use mrbp_sim::{Scenario, ScenarioError};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/goals")
        .join(name)
}

fn run(s: &Scenario, method: Method) -> TrialOutcome {
    let model = Arc::new(s.model(None).unwrap());
    let options = TrialOptions {
        method,
        ..TrialOptions::default()
    };
    run_trial(s, &model, &options, |_| ControlFlow::Continue(())).unwrap()
}

/// Whether the robots' final positions link the start to every goal of `s`.
fn links_every_goal(s: &Scenario, outcome: &TrialOutcome) -> bool {
    let finals: Vec<_> = outcome
        .records
        .trajectories
        .iter()
        .map(|path| *path.last().unwrap())
        .collect();
    chain(&s.map, s.start, &s.goals, &finals, s.mrbp.sight_range).is_some()
}

#[test]
fn mrbp_links_the_start_to_both_goals_by_one_tree_and_keeps_it() {
    let s = Scenario::load(&shipped("two-goals.toml"), Some(5)).unwrap();
    assert_eq!(s.goals.len(), 2);
    let outcome = run(&s, Method::Mrbp);
    assert!(
        outcome.report.success,
        "{:?}",
        outcome.report.chain_formed_at_s
    );
    assert!(outcome.report.chain_at_end);
    assert!(links_every_goal(&s, &outcome));
    // The tree is more than one goal's chain: some goal's chain leaves out robots of the
    // other's branch (the branches may share a trunk: a chain that links to the chain of a
    // lower goal ends there, docs/model.md, section 6).
    let tree = outcome.records.final_chain.clone().unwrap();
    let finals: Vec<_> = tree
        .iter()
        .map(|&r| *outcome.records.trajectories[r].last().unwrap())
        .collect();
    let chains: Vec<Vec<usize>> = (s.goals.iter())
        .map(|&goal| chain(&s.map, s.start, &[goal], &finals, s.mrbp.sight_range).unwrap())
        .collect();
    assert!(
        chains.iter().any(|one| one.len() < tree.len()),
        "{chains:?} of {tree:?}"
    );
}

#[test]
fn the_optimal_baseline_assigns_a_tree_to_three_goals() {
    let s = Scenario::load(&shipped("three-goals.toml"), Some(2)).unwrap();
    let model = s.model(None).unwrap();
    let tree = mrbp_cos::minimal_chain(&model, &s.goals).unwrap();
    assert!(tree.len() <= s.poses.len(), "the team spans the tree");
    let outcome = run(&s, Method::Optimal);
    assert!(outcome.report.success);
    assert!(links_every_goal(&s, &outcome));
}

#[test]
fn a_scenario_with_both_goal_and_goals_or_a_goal_in_a_wall_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let floor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml");
    let write = |name: &str, goals: &str| {
        let path = dir.path().join(name);
        let text = format!("map = {floor:?}\nstart = [2.0, 10.0]\n{goals}\n[team]\nrobots = 5\n");
        std::fs::write(&path, text).unwrap();
        path
    };
    let field_of = |path: &Path| match Scenario::load(path, None) {
        Err(ScenarioError::Field { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let both = write("both.toml", "goal = [13.0, 15.0]\ngoals = [[13.0, 2.0]]");
    assert_eq!(field_of(&both), "goals");
    let neither = write("neither.toml", "");
    assert_eq!(field_of(&neither), "goal");
    // The floor's outer wall is at x = 0.
    let in_wall = write("wall.toml", "goals = [[13.0, 15.0], [0.05, 10.0]]");
    assert_eq!(field_of(&in_wall), "goals[1]");
}

/// Two goals 4.2 m apart, robot 1 placed where the second goal's chain meets it: it sees both
/// goals, and robot 0, which sees the first, stands nearer the start. Seeds 0-9 (chosen
/// before they were run): robot 1 serves the second goal, and the tree stands in every one.
/// (When a robot's sensing named only the first goal in view, robot 1 was outranked as the
/// first goal's root, the second goal had no root, and 5 of these 10 trials failed.)
#[test]
fn a_root_that_sees_two_goals_serves_the_one_no_better_root_serves_in_ten_seeds() {
    let path = shipped("two-goals-in-one-view.toml");
    let first = Scenario::load(&path, Some(0)).unwrap();
    let seer = first.poses[1].position();
    for goal in &first.goals {
        assert!(mrbp_cos::sees(
            &first.map,
            seer,
            *goal,
            first.mrbp.sight_range
        ));
    }
    let outcomes: Vec<(Scenario, TrialOutcome)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2u64)
            .map(|half| {
                let path = &path;
                scope.spawn(move || {
                    (0..10u64)
                        .filter(|seed| seed % 2 == half)
                        .map(|seed| {
                            let s = Scenario::load(path, Some(seed)).unwrap();
                            let outcome = run(&s, Method::Mrbp);
                            (s, outcome)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("the seeds ran"))
            .collect()
    });
    assert_eq!(outcomes.len(), 10);
    for (s, outcome) in &outcomes {
        let report = &outcome.report;
        assert!(report.success, "seed {}: {report:?}", s.seed);
        assert!(report.chain_at_end, "seed {}", s.seed);
        assert!(links_every_goal(s, outcome), "seed {}", s.seed);
        assert!(report.counts.idle_team_s <= 30.0, "seed {}", s.seed);
        // Robot 1 became a root at once and stayed one.
        let roles: Vec<Option<u32>> = (outcome.records.events.iter())
            .filter(|e| e.robot == Some(1))
            .filter_map(|e| match e.what {
                EventKind::Role { stage, .. } => Some(stage),
                _ => None,
            })
            .collect();
        assert_eq!(roles, vec![Some(0)], "seed {}", s.seed);
    }
}
