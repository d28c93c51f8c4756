//! `mrbp scenario new` end to end: a scenario on the shipped floor and on a generated one from
//! a start and a goal, played by `mrbp sim` until its chain forms; and its refusals (a goal in
//! a wall, a start in a sealed room, a team too small), each naming its argument.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mrbp(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .args(args)
        .current_dir(dir)
        .env("MRBP_CACHE_DIR", dir.join("cache"))
        .output()
        .expect("the mrbp binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn shipped_floor() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml")
}

/// Writes the scenario with `scenario new`, then plays it with `sim`: the chain forms.
fn new_then_sim(dir: &Path, map: &Path, start: &str, goal: &str) {
    let map = map.to_str().expect("a UTF-8 path");
    let args = [
        "scenario",
        "new",
        "--map",
        map,
        "--start",
        start,
        "--goal",
        goal,
        "--out",
        "new/s.toml",
    ];
    let out = mrbp(dir, &args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("wrote new/s.toml: minimal chain of"));
    let written = std::fs::read_to_string(dir.join("new/s.toml")).expect("the scenario is written");
    let file: toml::Table = toml::from_str(&written).expect("the scenario is TOML");
    let poses = file["team"]["poses"].as_array().expect("robot 0's pose");
    assert_eq!(
        poses.len(),
        1,
        "robot 0 placed where the chain meets the goal"
    );

    let sim = [
        "sim",
        "new/s.toml",
        "--no-render",
        "--duration",
        "200",
        "--out",
        "run",
    ];
    let out = mrbp(dir, &sim);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("run/run.json")).expect("run.json is written"),
    )
    .expect("run.json is JSON");
    assert_eq!(report["success"], true, "{report}");
    assert!(report["chain_formed_at_s"].as_f64().is_some());
}

#[test]
fn a_scenario_on_the_shipped_floor_forms_its_chain() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    new_then_sim(dir.path(), &shipped_floor(), "2,3.5", "31,12");
}

#[test]
fn a_scenario_on_a_generated_floor_forms_its_chain() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let generate = [
        "map",
        "generate",
        "--width",
        "30",
        "--height",
        "20",
        "--seed",
        "5",
        "--out",
        "floor/m.yaml",
    ];
    let out = mrbp(dir.path(), &generate);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // A start and a goal three robots apart, from the scenario draw on the same floor.
    let draw = [
        "scenario",
        "draw",
        "--map",
        "floor/m.yaml",
        "--chain",
        "3",
        "--team",
        "4",
        "--seed",
        "1",
        "--out",
        "drawn.toml",
    ];
    let out = mrbp(dir.path(), &draw);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let drawn: toml::Table = toml::from_str(
        &std::fs::read_to_string(dir.path().join("drawn.toml")).expect("the draw is written"),
    )
    .expect("TOML");
    let point = |key: &str| {
        let xy = drawn[key].as_array().expect("a point");
        format!(
            "{},{}",
            xy[0].as_float().expect("x"),
            xy[1].as_float().expect("y")
        )
    };
    let map = dir.path().join("floor/m.yaml");
    new_then_sim(dir.path(), &map, &point("start"), &point("goal"));
}

fn refusal(dir: &Path, map: &str, start: &str, goal: &str, robots: Option<&str>) -> String {
    let mut args = vec![
        "scenario", "new", "--map", map, "--start", start, "--goal", goal,
    ];
    if let Some(r) = robots {
        args.extend(["--robots", r]);
    }
    let out = mrbp(dir, &args);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(
        !dir.join("scenario.toml").exists(),
        "nothing is written when refused"
    );
    text(&out.stderr)
}

#[test]
fn a_goal_in_a_wall_is_refused_by_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let map = shipped_floor();
    let err = refusal(
        dir.path(),
        map.to_str().expect("UTF-8"),
        "2,3.5",
        "0.01,0.01",
        None,
    );
    assert!(
        err.contains("--goal: the goal (0.01, 0.01) is inside a wall"),
        "{err}"
    );
}

#[test]
fn a_team_too_small_says_how_many_robots_the_chain_needs() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let map = shipped_floor();
    let err = refusal(
        dir.path(),
        map.to_str().expect("UTF-8"),
        "2,3.5",
        "31,12",
        Some("3"),
    );
    assert!(
        err.contains("--robots 3: the minimal chain from the start to the goal needs 5 robots"),
        "{err}"
    );
}

/// A 20 x 10 m floor at 0.1 m, walled around, with a sealed room of 5 x 6 m walls inside.
fn sealed_room_map(dir: &Path) {
    let (w, h) = (200usize, 100usize);
    let mut pixels = vec![254u8; w * h];
    for y in 0..h {
        for x in 0..w {
            let border = x < 2 || y < 2 || x >= w - 2 || y >= h - 2;
            let room = (140..=190).contains(&x) && (20..=80).contains(&y);
            let room_wall = room && (x <= 141 || x >= 189 || y <= 21 || y >= 79);
            if border || room_wall {
                pixels[y * w + x] = 0;
            }
        }
    }
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend(pixels);
    std::fs::write(dir.join("sealed.pgm"), pgm).expect("the image is written");
    std::fs::write(
        dir.join("sealed.yaml"),
        "image: sealed.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .expect("the YAML is written");
}

#[test]
fn a_start_in_a_sealed_room_is_refused_by_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    sealed_room_map(dir.path());
    // The room spans x 14 to 19 m and y 2 to 8 m (image rows count from the top).
    let err = refusal(dir.path(), "sealed.yaml", "16.5,5", "4,5", None);
    assert!(
        err.contains("--start: the start (16.5, 5) is in a sealed region of"),
        "{err}"
    );
}
