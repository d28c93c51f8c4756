//! The shipped scenarios, and every way a scenario file can be wrong.

use std::path::{Path, PathBuf};

use mrbp_cos::{minimal_chain, Point};
use mrbp_sim::{Scenario, ScenarioError};

#[path = "support/scenario_text.rs"]
mod scenario_text;
use scenario_text::{field_error, write_scenario};

fn shipped(k: u32) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/paper-{k}.toml"))
}

const VALID: &str = r#"
map = "FLOOR"
start = [2.0, 10.0]
goal = [13.0, 15.0]
[team]
robots = 3
poses = [[12.28, 8.78, 1.46]]
"#;

#[test]
fn the_paper_scenarios_load_and_their_first_robot_sees_the_goal() {
    let minimal = [2, 3, 3, 4, 5];
    for (k, want) in (1..=5).zip(minimal) {
        let s = Scenario::load(&shipped(k), None).unwrap();
        assert_eq!(s.poses.len(), 5, "paper-{k}");
        let model = s.model(None).unwrap();
        assert!(
            model.sees(s.poses[0].position(), s.goals[0]),
            "paper-{k}: robot 0 must see the goal"
        );
        let chain = minimal_chain(&model, &s.goals).unwrap();
        assert_eq!(chain.len(), want, "paper-{k}: minimal chain");
    }
}

#[test]
fn the_same_seed_draws_the_same_poses_and_another_seed_others() {
    let a = Scenario::load(&shipped(3), Some(4)).unwrap();
    let b = Scenario::load(&shipped(3), Some(4)).unwrap();
    let c = Scenario::load(&shipped(3), Some(5)).unwrap();
    assert_eq!(a.poses, b.poses);
    assert_ne!(a.poses[1..], c.poses[1..]);
    assert_eq!(
        a.poses[0], c.poses[0],
        "the fixed pose does not depend on the seed"
    );
}

#[test]
fn a_start_inside_a_wall_is_named() {
    let (field, reason) =
        field_error(&VALID.replace("start = [2.0, 10.0]", "start = [0.01, 10.0]"));
    assert_eq!(field, "start");
    assert!(reason.contains("inside a wall"), "{reason}");
}

#[test]
fn a_goal_off_the_map_is_named_with_the_map_extent() {
    let (field, reason) = field_error(&VALID.replace("goal = [13.0, 15.0]", "goal = [60.0, 15.0]"));
    assert_eq!(field, "goal");
    assert!(
        reason.contains("off the map") && reason.contains("x 0 to 40"),
        "{reason}"
    );
}

#[test]
fn a_pose_closer_to_a_wall_than_the_radius_is_named_by_index() {
    let (field, _) = field_error(&VALID.replace(
        "[[12.28, 8.78, 1.46]]",
        "[[12.28, 8.78, 1.46], [0.1, 10.0, 0.0]]",
    ));
    assert_eq!(field, "team.poses[1]");
}

#[test]
fn overlapping_poses_are_refused() {
    let (field, reason) = field_error(&VALID.replace(
        "[[12.28, 8.78, 1.46]]",
        "[[12.28, 8.78, 1.46], [12.38, 8.78, 0.0]]",
    ));
    assert_eq!(field, "team.poses[1]");
    assert!(reason.contains("overlaps robot 0"), "{reason}");
}

#[test]
fn more_robots_than_free_space_is_refused() {
    let (field, reason) = field_error(&VALID.replace("robots = 3", "robots = 100000"));
    assert_eq!(field, "team.robots");
    assert!(reason.contains("more robots than free space"), "{reason}");
}

#[test]
fn an_unknown_key_is_an_error_with_its_line() {
    let (_dir, path) = write_scenario(&VALID.replace("[team]", "sight = 3\n[team]"));
    let err = Scenario::load(&path, None).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, ScenarioError::Syntax { .. }), "{text}");
    assert!(text.contains("line 5") && text.contains("sight"), "{text}");
}

#[test]
fn a_kill_by_id_without_a_time_is_refused() {
    let (field, reason) = field_error(&format!("{VALID}\n[[fault]]\nkill = 1\n"));
    assert_eq!(field, "fault[0]");
    assert!(reason.contains("at_s"), "{reason}");
}

#[test]
fn a_kill_of_a_robot_the_team_lacks_is_refused() {
    let (field, reason) = field_error(&format!("{VALID}\n[[fault]]\nkill = 7\nat_s = 3.0\n"));
    assert_eq!(field, "fault[0]");
    assert!(reason.contains("robots 0 to 2"), "{reason}");
}

#[test]
fn a_bad_radio_probability_is_named() {
    let (field, reason) = field_error(&format!("{VALID}\n[radio]\nloss = 1.5\n"));
    assert_eq!(field, "radio");
    assert!(reason.contains("loss"), "{reason}");
}

/// Two rooms, 3 m x 2 m each, with no door between them, in a temporary folder.
fn two_sealed_rooms() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (60usize, 20usize);
    let mut pixels = vec![254u8; w * h];
    for row in 0..h {
        pixels[row * w + 30] = 0;
        pixels[row * w] = 0;
        pixels[row * w + w - 1] = 0;
    }
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend_from_slice(&pixels);
    std::fs::write(dir.path().join("rooms.pgm"), pgm).unwrap();
    std::fs::write(
        dir.path().join("rooms.yaml"),
        "image: rooms.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    dir
}

#[test]
fn a_sealed_pocket_holds_no_location_no_random_pose_and_a_pose_in_it_is_refused_by_name() {
    let dir = two_sealed_rooms();
    let path = dir.path().join("s.toml");
    let text = "map = \"rooms.yaml\"\nstart = [1.0, 1.0]\ngoal = [2.5, 1.5]\n[team]\nrobots = 4\n";
    std::fs::write(&path, text).unwrap();
    for seed in 0..20 {
        let s = Scenario::load(&path, Some(seed)).unwrap();
        assert!(
            s.poses.iter().all(|p| p.x < 3.0),
            "seed {seed}: a random pose in the sealed room: {:?}",
            s.poses
        );
    }
    let model = Scenario::load(&path, None).unwrap().model(None).unwrap();
    assert!(model.lattice().points().iter().all(|p| p.x < 3.0));
    std::fs::write(&path, format!("{text}poses = [[4.5, 1.0, 0.0]]\n")).unwrap();
    match Scenario::load(&path, None) {
        Err(ScenarioError::Field { field, reason, .. }) => {
            assert_eq!(field, "team.poses[0]");
            assert!(reason.contains("sealed off"), "{reason}");
        }
        other => panic!("expected the pose named, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn a_goal_no_chain_can_reach_is_refused_when_the_model_is_built() {
    // The goal's room is sealed off.
    let dir = two_sealed_rooms();
    let path = dir.path().join("s.toml");
    std::fs::write(
        &path,
        "map = \"rooms.yaml\"\nstart = [1.0, 1.0]\ngoal = [5.0, 1.0]\n[team]\nrobots = 2\n",
    )
    .unwrap();
    let scenario = Scenario::load(&path, None).unwrap();
    match scenario.model(None) {
        Err(ScenarioError::Field { field, reason, .. }) => {
            assert_eq!(field, "goal");
            assert!(reason.contains("no chain of sight"), "{reason}");
        }
        other => panic!(
            "expected an error naming the goal, got {:?}",
            other.map(|_| ())
        ),
    }
}

#[test]
fn a_missing_map_names_the_field_and_the_file() {
    let (_dir, path) = write_scenario(&VALID.replace("FLOOR", "no-such-map.yaml"));
    let err = Scenario::load(&path, None).unwrap_err();
    assert!(matches!(err, ScenarioError::Map { .. }), "{err}");
    assert!(err.to_string().contains("no-such-map.yaml"), "{err}");
}

#[test]
fn the_resolved_scenario_reads_back_as_the_same_scenario_from_anywhere() {
    let s = Scenario::load(&shipped(2), Some(6)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, s.to_toml()).unwrap();
    let again = Scenario::load(&path, None).unwrap();
    assert_eq!(again.poses, s.poses);
    assert_eq!(again.seed, 6);
    assert_eq!(again.mrbp, s.mrbp);
    assert_eq!((again.start, &again.goals), (s.start, &s.goals));
}

#[test]
fn a_scenario_drawn_on_a_generated_floor_loads_and_needs_the_chain_it_was_drawn_for() {
    use mrbp_cos::{generate_floor, save_ros_as, FloorSpec, RosImage};
    use mrbp_sim::{draw_scenario, MrbpParams, ScenarioDraw};

    let dir = tempfile::tempdir().unwrap();
    let map = generate_floor(&FloorSpec::office(30.0, 20.0, 3)).unwrap();
    save_ros_as(&map, &dir.path().join("office.yaml"), RosImage::Png).unwrap();
    for seed in [0, 1] {
        let draw = ScenarioDraw {
            map_file: PathBuf::from("office.yaml"),
            chain_robots: 3..=5,
            team: 5..=8,
            goals: 1,
            seed,
            params: MrbpParams::default(),
        };
        let drawn = draw_scenario(&map, &draw).unwrap();
        assert_eq!(
            draw_scenario(&map, &draw).unwrap().to_toml(""),
            drawn.to_toml(""),
            "the same draw twice"
        );
        let path = dir.path().join(format!("s{seed}.toml"));
        std::fs::write(&path, drawn.to_toml("drawn")).unwrap();
        let scenario = Scenario::load(&path, None).unwrap();
        assert!((5..=8).contains(&scenario.poses.len()));
        assert!(scenario.poses.len() >= drawn.chain_robots);
        let model = scenario.model(None).unwrap();
        let chain = minimal_chain(&model, &scenario.goals).unwrap();
        assert_eq!(chain.len(), drawn.chain_robots);
        assert!((3..=5).contains(&chain.len()));
        let seer = scenario.poses[0];
        assert!(model.sees(Point::new(seer.x, seer.y), scenario.goals[0]));
    }
}

#[test]
fn a_draw_of_three_goals_places_a_seer_for_each_and_a_team_that_spans_the_tree() {
    use mrbp_cos::{generate_floor, save_ros_as, FloorSpec, RosImage};
    use mrbp_sim::{draw_scenario, MrbpParams, ScenarioDraw};

    let dir = tempfile::tempdir().unwrap();
    let map = generate_floor(&FloorSpec::office(36.0, 22.0, 5)).unwrap();
    save_ros_as(&map, &dir.path().join("office.yaml"), RosImage::Png).unwrap();
    let draw = ScenarioDraw {
        map_file: PathBuf::from("office.yaml"),
        chain_robots: 2..=4,
        team: 6..=10,
        goals: 3,
        seed: 4,
        params: MrbpParams::default(),
    };
    let drawn = draw_scenario(&map, &draw).unwrap();
    let path = dir.path().join("three.toml");
    std::fs::write(&path, drawn.to_toml("drawn")).unwrap();
    let scenario = Scenario::load(&path, None).unwrap();
    assert_eq!(scenario.goals.len(), 3);
    let model = scenario.model(None).unwrap();
    let tree = minimal_chain(&model, &scenario.goals).unwrap();
    assert_eq!(tree.len(), drawn.chain_robots);
    assert!(scenario.poses.len() >= tree.len() && scenario.poses.len() <= 10);
    for (k, &goal) in scenario.goals.iter().enumerate() {
        let chain = minimal_chain(&model, &[goal]).unwrap();
        assert!((2..=4).contains(&chain.len()), "goal {k}: {}", chain.len());
        let seer = scenario.poses[k].position();
        assert!(model.sees(seer, goal), "robot {k} sees goal {k}");
    }
}

#[test]
fn a_draw_that_cannot_be_met_says_why() {
    use mrbp_cos::floor;
    use mrbp_sim::{draw_scenario, DrawError, MrbpParams, ScenarioDraw};

    let draw = ScenarioDraw {
        map_file: PathBuf::from("floor.yaml"),
        chain_robots: 4..=5,
        team: 2..=3,
        goals: 1,
        seed: 0,
        params: MrbpParams::default(),
    };
    let err = draw_scenario(&floor(), &draw).unwrap_err();
    assert!(matches!(err, DrawError::Ranges { .. }), "{err}");
    assert!(err.to_string().contains("smaller than the smallest chain"));
}
