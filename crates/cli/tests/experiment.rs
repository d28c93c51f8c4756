//! `mrbp experiment` and `mrbp report` end to end through the binary: a tiny suite (one
//! scenario, two seeds, 60 simulated seconds, MRBP and the greedy baseline), resuming, the
//! report rebuilt from the CSV, and the errors of a malformed suite and a malformed CSV.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mrbp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .args(args)
        .env("MRBP_CACHE_DIR", cache_dir())
        .output()
        .expect("the mrbp binary runs")
}

/// One psi cache for every test of this file, beside the build's other outputs.
fn cache_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache")
}

fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-1.toml")
}

fn tiny_suite(dir: &Path) -> PathBuf {
    let path = dir.join("tiny.toml");
    let text = format!(
        "name = \"tiny\"\nscenarios = [{:?}]\nseeds = [0, 1]\nmethods = [\"mrbp\", \"greedy\"]\nduration_s = 60\n",
        scenario().display().to_string()
    );
    std::fs::write(&path, text).expect("the suite is written");
    path
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_tiny_suite_runs_end_to_end_resumes_and_its_report_rebuilds_from_the_csv() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let suite = tiny_suite(dir.path());
    let out = dir.path().join("out");
    let out_s = out.to_str().expect("a UTF-8 path");
    let suite_s = suite.to_str().expect("a UTF-8 path");

    let first = mrbp(&["experiment", suite_s, "--jobs", "2", "--out", out_s]);
    assert!(first.status.success(), "{}", stderr(&first));
    let csv = read(&out.join("results.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    for column in ["method", "scenario", "seed", "killed", "success"] {
        assert!(header.contains(&column), "no column {column} in {header:?}");
    }
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4, "{csv}");
    let method = header
        .iter()
        .position(|c| *c == "method")
        .expect("checked above");
    let mut methods: Vec<&str> = rows
        .iter()
        .map(|r| r.split(',').nth(method).expect("a full row"))
        .collect();
    methods.sort_unstable();
    assert_eq!(methods, ["greedy", "greedy", "mrbp", "mrbp"]);
    assert!(out.join("trials/paper-1-mrbp-s0/run.json").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).expect("summary.json is JSON");
    assert_eq!(summary["trials"], 4);
    assert_eq!(summary["paper"]["successes"], "50/50");
    let report = read(&out.join("report.md"));
    assert!(report.contains("plots/success.svg"), "{report}");
    assert!(out.join("plots/success.png").exists());

    // Resume: nothing left to run; then one row removed is the one trial run again.
    let again = mrbp(&["experiment", suite_s, "--jobs", "2", "--out", out_s]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(stderr(&again).contains("4 already"), "{}", stderr(&again));
    assert_eq!(read(&out.join("results.csv")), csv);
    let without_last: String = csv.lines().take(4).map(|l| format!("{l}\n")).collect();
    std::fs::write(out.join("results.csv"), without_last).expect("results.csv is rewritten");
    let resumed = mrbp(&["experiment", suite_s, "--jobs", "2", "--out", out_s]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(
        stderr(&resumed).contains("1 to run"),
        "{}",
        stderr(&resumed)
    );
    assert_eq!(read(&out.join("results.csv")).lines().count(), 5);

    // The report from the CSV alone equals the one the experiment wrote.
    let written = (
        read(&out.join("report.md")),
        read(&out.join("summary.json")),
    );
    std::fs::remove_file(out.join("report.md")).expect("report.md is removed");
    let rebuilt = mrbp(&["report", out_s]);
    assert!(rebuilt.status.success(), "{}", stderr(&rebuilt));
    assert_eq!(
        (
            read(&out.join("report.md")),
            read(&out.join("summary.json"))
        ),
        written
    );
}

#[test]
fn a_suite_with_an_unknown_key_is_rejected_naming_the_key_and_line() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        "name = \"bad\"\nscenarios = [\"a.toml\"]\nseeds = [0]\nmethod = [\"mrbp\"]\n",
    )
    .expect("the suite is written");
    let o = mrbp(&["experiment", path.to_str().expect("a UTF-8 path")]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("bad.toml") && err.contains("line 4") && err.contains("method"),
        "{err}"
    );
}

#[test]
fn a_bad_grid_value_names_the_trial_and_the_field_in_its_row() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("grid.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"g\"\nscenarios = [{:?}]\nseeds = [0]\nduration_s = 1\n[[grid]]\nname = \"loss\"\nvalues = {{ \"radio.loss\" = [1.5] }}\n",
            scenario().display().to_string()
        ),
    )
    .expect("the suite is written");
    let out = dir.path().join("out");
    let o = mrbp(&[
        "experiment",
        path.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = read(&out.join("results.csv"));
    assert!(csv.contains(",error,") && csv.contains("loss"), "{csv}");
}

#[test]
fn a_malformed_results_csv_is_rejected_naming_its_line() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let header = mrbp_sim::experiment::csv::header();
    std::fs::write(
        dir.path().join("results.csv"),
        format!("{header}not,enough,fields\n"),
    )
    .expect("results.csv is written");
    let o = mrbp(&["report", dir.path().to_str().expect("a UTF-8 path")]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("results.csv") && err.contains("line 2"),
        "{err}"
    );
}

#[test]
fn a_trial_over_its_wall_time_budget_is_recorded_as_timed_out_and_the_suite_goes_on() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let suite = tiny_suite(dir.path());
    let out = dir.path().join("out");
    let out_s = out.to_str().expect("a UTF-8 path");
    let suite_s = suite.to_str().expect("a UTF-8 path");
    let run = mrbp(&[
        "experiment",
        suite_s,
        "--jobs",
        "1",
        "--out",
        out_s,
        "--trial-timeout-s",
        "0.000001",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let csv = read(&out.join("results.csv"));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for row in rows {
        assert!(row.contains("timed-out"), "{row}");
        assert!(row.contains("over the budget"), "{row}");
    }
    assert!(!stderr(&run).contains("panicked"), "{}", stderr(&run));
}

/// The tiny suite run whole, and in two shards merged by `mrbp report`: the same
/// results.csv, summary.json and report.md, byte for byte; the wall times go to
/// timings.csv, one line per trial of the shard.
#[test]
fn two_shards_merged_give_the_whole_suite_s_results_and_report() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let suite = tiny_suite(dir.path());
    let suite_s = suite.to_str().expect("a UTF-8 path");
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec!["experiment", suite_s, "--jobs", "2", "--out"];
        args.push(out.to_str().expect("a UTF-8 path"));
        args.extend_from_slice(extra);
        let o = mrbp(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        out
    };
    let whole = run("whole", &[]);
    let first = run("shard-1", &["--shard", "1/2"]);
    let second = run("shard-2", &["--shard", "2/2"]);
    for (shard, trials) in [(&first, 2), (&second, 2), (&whole, 4)] {
        assert_eq!(read(&shard.join("results.csv")).lines().count(), 1 + trials);
        let timings = read(&shard.join("timings.csv"));
        assert_eq!(timings.lines().count(), 1 + trials, "{timings}");
    }
    let merged = dir.path().join("merged");
    let o = mrbp(&[
        "report",
        first.to_str().expect("UTF-8"),
        second.to_str().expect("UTF-8"),
        "--out",
        merged.to_str().expect("UTF-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for file in ["results.csv", "summary.json", "report.md", "suite.toml"] {
        assert_eq!(
            read(&merged.join(file)),
            read(&whole.join(file)),
            "{file} differs"
        );
    }
    let o = mrbp(&[
        "report",
        first.to_str().expect("UTF-8"),
        second.to_str().expect("UTF-8"),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("--out"),
        "{}",
        stderr(&o)
    );
    let bad = mrbp(&["experiment", suite_s, "--shard", "3/2"]);
    assert!(
        !bad.status.success() && stderr(&bad).contains("3/2"),
        "{}",
        stderr(&bad)
    );
}
