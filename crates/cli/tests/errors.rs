//! Every command's errors through the binary, one table: each message names where (the file,
//! the line or the field, the argument) and what, and says no clause twice however many
//! layers wrap its cause (issue 38: `/nonexistent.toml: No such file or directory (os error
//! 2): No such file or directory (os error 2)`, and a missing map said three times).

use std::path::{Path, PathBuf};
use std::process::Command;

/// One bad input: the command line (run in the case's folder) and what the message must say.
struct Case {
    args: &'static [&'static str],
    says: &'static [&'static str],
}

const fn case(args: &'static [&'static str], says: &'static [&'static str]) -> Case {
    Case { args, says }
}

/// A scenario on `map` with these lines after its map, start and goal.
fn scenario(map: &str, start: [f64; 2], goal: [f64; 2], rest: &str) -> String {
    format!(
        "map = {map:?}\nstart = [{}, {}]\ngoal = [{}, {}]\nseed = 1\n{rest}",
        start[0], start[1], goal[0], goal[1]
    )
}

/// A ROS map YAML naming `image`, with `extra` lines (or instead of `origin` when `origin` is
/// false).
fn map_yaml(image: &str, origin: bool, resolution: f64) -> String {
    let origin = if origin {
        "origin: [0.0, 0.0, 0.0]\n"
    } else {
        ""
    };
    format!("image: {image}\nresolution: {resolution}\n{origin}negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
}

/// The files the cases read, in `dir`.
fn write_inputs(dir: &Path) {
    let floor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps");
    for name in ["floor.yaml", "floor.pgm"] {
        std::fs::copy(floor.join(name), dir.join(name)).expect("the shipped floor copies");
    }
    let team = "[team]\nrobots = 3\n";
    let files: Vec<(&str, String)> = vec![
        ("missing-map.toml", scenario("maps/nope.yaml", [2.0, 3.5], [31.0, 12.0], team)),
        ("no-origin.yaml", map_yaml("floor.pgm", false, 0.05)),
        ("no-origin.toml", scenario("no-origin.yaml", [2.0, 3.5], [31.0, 12.0], team)),
        ("no-image.yaml", map_yaml("none.pgm", true, 0.05)),
        ("no-image.toml", scenario("no-image.yaml", [2.0, 3.5], [31.0, 12.0], team)),
        ("garbage.pgm", "not an image".into()),
        ("garbage.yaml", map_yaml("garbage.pgm", true, 0.05)),
        ("garbage.toml", scenario("garbage.yaml", [2.0, 3.5], [31.0, 12.0], team)),
        ("negative.yaml", map_yaml("floor.pgm", true, -1.0)),
        ("negative.toml", scenario("negative.yaml", [2.0, 3.5], [31.0, 12.0], team)),
        ("syntax.toml", "map = \"floor.yaml\"\nstart = [2.0,\n".into()),
        ("wrong-type.toml", "map = \"floor.yaml\"\nstart = \"here\"\ngoal = [31.0, 12.0]\nseed = 1\n[team]\nrobots = 3\n".into()),
        ("off-map.toml", scenario("floor.yaml", [-5.0, 1.0], [31.0, 12.0], team)),
        ("goal-in-wall.toml", scenario("floor.yaml", [2.0, 3.5], [0.01, 0.01], team)),
        ("no-robots.toml", scenario("floor.yaml", [2.0, 3.5], [31.0, 12.0], "[team]\nrobots = 0\n")),
        ("too-many-poses.toml", scenario("floor.yaml", [2.0, 3.5], [31.0, 12.0], "[team]\nrobots = 1\nposes = [[3.0, 3.5, 0.0], [4.0, 3.5, 0.0]]\n")),
        ("duration.toml", scenario("floor.yaml", [2.0, 3.5], [31.0, 12.0], "duration_s = -4\n[team]\nrobots = 3\n")),
        ("suite-syntax.toml", "name = \"x\"\nscenarios = [\n".into()),
        ("suite-type.toml", "name = \"x\"\nscenarios = [\"off-map.toml\"]\nseeds = \"zero\"\n".into()),
        ("bad.uai", "MARKOV\n2\n2 x\n".into()),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).expect("an input is written");
    }
    std::fs::create_dir_all(dir.join("empty-run")).expect("a folder is made");
}

/// The message of a failed run: what follows `error: ` on standard error.
fn message(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .args(args)
        .current_dir(dir)
        .env("MRBP_CACHE_DIR", dir.join("cache"))
        .output()
        .expect("the mrbp binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded: {stderr}");
    let at = stderr
        .find("error: ")
        .unwrap_or_else(|| panic!("{args:?}: no error in {stderr:?}"));
    stderr[at + "error: ".len()..].trim().to_owned()
}

#[test]
fn every_message_names_where_says_what_and_no_clause_twice() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    write_inputs(dir.path());
    let cases = [
        // sim: files that are not there or do not parse.
        case(
            &["sim", "nonexistent.toml"],
            &["nonexistent.toml", "No such file"],
        ),
        case(
            &["sim", "missing-map.toml"],
            &[
                "missing-map.toml",
                "field `map`",
                "maps/nope.yaml",
                "No such file",
            ],
        ),
        case(
            &["sim", "no-origin.toml"],
            &[
                "no-origin.toml",
                "field `map`",
                "no-origin.yaml",
                "missing field `origin`",
            ],
        ),
        case(
            &["sim", "no-image.toml"],
            &["field `map`", "none.pgm", "No such file"],
        ),
        case(
            &["sim", "garbage.toml"],
            &["field `map`", "garbage.pgm", "cannot read the image"],
        ),
        case(
            &["sim", "negative.toml"],
            &["negative.yaml", "field `resolution`", "-1"],
        ),
        case(
            &["sim", "syntax.toml"],
            &["syntax.toml", "line 3", "invalid array"],
        ),
        case(
            &["sim", "wrong-type.toml"],
            &["wrong-type.toml", "line 2", "invalid type"],
        ),
        // sim: values that cannot work on the map, and an impossible team.
        case(
            &["sim", "off-map.toml"],
            &["off-map.toml", "field `start`", "off the map", "x 0 to 40"],
        ),
        case(
            &["sim", "goal-in-wall.toml"],
            &["goal-in-wall.toml", "field `goal`", "inside a wall"],
        ),
        case(
            &["sim", "no-robots.toml"],
            &["field `team.robots`", "at least one robot"],
        ),
        case(
            &["sim", "too-many-poses.toml"],
            &["field `team.poses`", "2 fixed poses for a team of 1"],
        ),
        case(
            &["sim", "duration.toml"],
            &["field `duration_s`", "positive"],
        ),
        case(&["sim", "floor.yaml"], &["floor.yaml"]),
        // plan
        case(
            &["plan", "nonexistent.toml"],
            &["nonexistent.toml", "No such file"],
        ),
        case(
            &["plan", "off-map.toml"],
            &["off-map.toml", "field `start`", "off the map"],
        ),
        case(
            &["plan", "no-origin.toml"],
            &["field `map`", "no-origin.yaml", "missing field `origin`"],
        ),
        // experiment
        case(
            &["experiment", "nosuite.toml", "--out", "ex"],
            &["nosuite.toml", "No such file"],
        ),
        case(
            &["experiment", "suite-syntax.toml", "--out", "ex"],
            &["suite-syntax.toml", "line 3"],
        ),
        case(
            &["experiment", "suite-type.toml", "--out", "ex"],
            &["suite-type.toml", "line 3", "invalid type"],
        ),
        // launch
        case(
            &["launch", "nonexistent.toml"],
            &["nonexistent.toml", "No such file"],
        ),
        case(
            &["launch", "missing-map.toml"],
            &["field `map`", "maps/nope.yaml", "No such file"],
        ),
        case(
            &["launch", "goal-in-wall.toml"],
            &["field `goal`", "inside a wall"],
        ),
        // map generate
        case(
            &["map", "generate", "--resolution", "5", "--out", "g.yaml"],
            &["resolution 5 m", "0.01 to 0.2 m"],
        ),
        case(
            &["map", "generate", "--kind", "castle", "--out", "g.yaml"],
            &["--kind", "castle"],
        ),
        // scenario draw and new
        case(
            &["scenario", "draw", "--map", "nomap.yaml", "--out", "d.toml"],
            &["nomap.yaml", "No such file"],
        ),
        case(
            &[
                "scenario",
                "draw",
                "--map",
                "no-origin.yaml",
                "--out",
                "d.toml",
            ],
            &["no-origin.yaml", "missing field `origin`"],
        ),
        case(
            &[
                "scenario",
                "draw",
                "--map",
                "floor.yaml",
                "--chain",
                "5-3",
                "--out",
                "d.toml",
            ],
            &["--chain", "the range is empty"],
        ),
        case(
            &[
                "scenario",
                "draw",
                "--map",
                "floor.yaml",
                "--chain",
                "6",
                "--team",
                "3",
                "--out",
                "d.toml",
            ],
            &["floor.yaml", "smaller than the smallest chain"],
        ),
        case(
            &[
                "scenario",
                "new",
                "--map",
                "floor.yaml",
                "--start",
                "2,3.5",
                "--goal",
                "0.01,0.01",
            ],
            &["--goal", "inside a wall"],
        ),
        case(
            &[
                "scenario",
                "new",
                "--map",
                "floor.yaml",
                "--start",
                "-5,1",
                "--goal",
                "31,12",
            ],
            &["--start", "off the map"],
        ),
        case(
            &[
                "scenario",
                "new",
                "--map",
                "floor.yaml",
                "--start",
                "2,3.5",
                "--goal",
                "31,12",
                "--robots",
                "2",
            ],
            &["--robots 2", "needs 5 robots"],
        ),
        case(
            &[
                "scenario",
                "new",
                "--map",
                "nomap.yaml",
                "--start",
                "2,3.5",
                "--goal",
                "31,12",
            ],
            &["nomap.yaml", "No such file"],
        ),
        // view
        case(&["view", "no-such-run"], &["no-such-run", "scenario.toml"]),
        case(&["view", "empty-run"], &["empty-run", "scenario.toml"]),
        // infer
        case(&["infer", "nope.uai"], &["nope.uai", "No such file"]),
        case(&["infer", "bad.uai"], &["bad.uai", "line 3", "cardinality"]),
    ];
    assert!(cases.len() >= 20);
    let mut failures = Vec::new();
    for Case { args, says } in &cases {
        let message = message(dir.path(), args);
        let clauses: Vec<&str> = message.split(": ").collect();
        for (k, clause) in clauses.iter().enumerate() {
            if clauses[..k].contains(clause) {
                failures.push(format!("{args:?}: `{clause}` twice in {message:?}"));
            }
        }
        for expected in *says {
            if !message.contains(expected) {
                failures.push(format!("{args:?}: {message:?} does not say {expected:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Regression: the three messages the issue quoted, whole (each said its cause two or three
/// times).
#[test]
fn the_quoted_messages_say_their_cause_once() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    write_inputs(dir.path());
    let missing = PathBuf::from("/nonexistent.toml");
    let quoted = [
        (
            vec!["sim", missing.to_str().expect("UTF-8")],
            "/nonexistent.toml: No such file or directory (os error 2)",
        ),
        (
            vec!["sim", "missing-map.toml"],
            "missing-map.toml: field `map`: maps/nope.yaml: No such file or directory (os error 2)",
        ),
        (
            vec!["sim", "no-origin.toml"],
            "no-origin.toml: field `map`: no-origin.yaml: missing field `origin`",
        ),
    ];
    for (args, expected) in quoted {
        assert_eq!(message(dir.path(), &args), expected, "{args:?}");
    }
}
