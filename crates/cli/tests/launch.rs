//! `mrbp launch` end to end: a world process and five robot processes on loopback, on the
//! shipped floor, at a high time scale so that each run takes seconds.
//!
//! The runs share a `psi` cache and run one at a time (the machine may be small): a lock
//! serialises them. Every child is killed when a test fails ([`Children`] kills on drop),
//! and every wait is bounded.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::Duration;

use mrbp_cos::Point;
use mrbp_net::Children;
use mrbp_sim::Scenario;
use serde_json::Value;

static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

fn cache_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache")
}

/// Runs `mrbp` with `args` to its end (at most `limit`), returns whether it succeeded.
fn mrbp(args: &[&str], limit: Duration) -> bool {
    let mut children = Children::new();
    let child = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .args(args)
        .env("MRBP_CACHE_DIR", cache_dir())
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("mrbp starts");
    let k = children.adopt("mrbp", child);
    let status = children
        .wait_timeout(k, limit)
        .expect("waiting works")
        .unwrap_or_else(|| panic!("mrbp {args:?} did not finish within {limit:?}"));
    status.success()
}

/// The seed of paper-1 the networked runs use: one on which the simulator, driving the same
/// node and navigation code, forms the chain within 10 s and re-forms it after the cut-vertex
/// kill (seeds 5, 7 and 9 do; the faithful model does not on every seed, see docs/model.md, section 9).
/// These tests are about the processes and the sockets, so they take a seed the model
/// handles and leave the model's statistics to the experiment suites. The task-site tests
/// took it as it was, before their outcome was known (the simulator staffs four-sites with it
/// at 54.9 s; MRBP's processes at about the same time, CBBA's at 28 s).
const SEED: &str = "9";

fn launch(scenario_name: &str, out: &Path, extra: &[&str]) -> Value {
    let scenario = scenario(scenario_name);
    let mut args = vec![
        "launch",
        scenario.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
        "--no-render",
    ];
    args.extend_from_slice(extra);
    mrbp(&args, Duration::from_secs(180));
    read_json(&out.join("run.json"))
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("run.json is JSON")
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v
        .as_object()
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    k.sort();
    k
}

/// Final positions of the live robots, from run.json.
fn live_positions(run: &Value) -> Vec<Point> {
    run["robots"]
        .as_array()
        .expect("robots")
        .iter()
        .filter(|r| r["alive"] == Value::Bool(true))
        .map(|r| {
            Point::new(
                r["final_pose"][0].as_f64().expect("x"),
                r["final_pose"][1].as_f64().expect("y"),
            )
        })
        .collect()
}

#[test]
fn five_robot_processes_form_a_chain_on_the_floor() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "paper-1.toml",
        out.path(),
        &["--seed", SEED, "--time-scale", "15", "--duration", "70"],
    );
    assert!(
        run["chain_formed_at_s"].is_number(),
        "no chain formed: {run:#}"
    );
    let robots = run["robots"].as_array().expect("robots");
    assert_eq!(robots.len(), 5);
    for r in robots {
        assert!(r["pid"].as_u64().is_some_and(|p| p > 0), "{r}");
        let net = &r["net"];
        // Every robot talks: advice from the chain's robots, shared beliefs from all.
        let sent =
            net["advice_sent"].as_u64().unwrap_or(0) + net["shares_sent"].as_u64().unwrap_or(0);
        assert!(sent > 0, "{r}");
        assert!(net["beacons_received"].as_u64().unwrap_or(0) > 0, "{r}");
        assert!(
            net["advice_bytes_max"].as_u64().unwrap_or(9999) <= 1200,
            "{r}"
        );
    }
    for log in ["world.log", "robot-0.log", "robot-4.log"] {
        assert!(out.path().join(log).exists(), "{log}");
    }
}

/// Task sites over UDP: seven robot processes run the same node over the task-site model and
/// their allocations staff every site (four sites needing six robots), as the simulator's do.
#[test]
fn seven_robot_processes_allocate_every_site_its_robots() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "sites/four-sites.toml",
        out.path(),
        &["--seed", SEED, "--time-scale", "10", "--duration", "200"],
    );
    assert_sites_allocated(&run, &["advice_sent", "beacons_received"]);
}

/// CBBA's agents in the robot processes bid for the sites' places, as in the simulator.
#[test]
fn seven_cbba_processes_allocate_every_site_its_robots() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "sites/four-sites.toml",
        out.path(),
        &[
            "--method",
            "cbba",
            "--seed",
            SEED,
            "--time-scale",
            "10",
            "--duration",
            "100",
        ],
    );
    // An agent's bulletins count as shares (it sends no beacons).
    assert_sites_allocated(&run, &["shares_sent"]);
}

/// In a launch of four-sites, the seven processes' allocations staffed every site with the
/// robots it needs, and every process has each counter of `talked` above zero.
/// Whether the bodies then stand on the sites is left out: over the wall clock two robots can
/// jam in a door for minutes (seen once in five runs of MRBP's: robot 5 stuck 102 s, a site
/// left short, while the allocations had staffed every site after 40 messages), and the
/// simulator's tests and suites measure the staffing of bodies.
fn assert_sites_allocated(run: &Value, talked: &[&str]) {
    assert_eq!(run["task"], "sites", "{run:#}");
    assert!(
        run["messages_until_allocation_chain"].is_u64(),
        "the allocations never staffed every site: {run:#}"
    );
    let robots = run["robots"].as_array().expect("robots");
    assert_eq!(robots.len(), 7);
    for r in robots {
        assert!(r["pid"].as_u64().is_some_and(|p| p > 0), "{r}");
        for counter in talked {
            assert!(
                r["net"][counter].as_u64().unwrap_or(0) > 0,
                "{counter}: {r}"
            );
        }
    }
}

/// paper-3 (a chain of three) with the seed every launch test uses: the kill takes a robot of
/// a chain of three processes, and a chain of processes must stand again.
#[test]
fn killing_the_cut_vertex_process_the_chain_re_forms() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "paper-3.toml",
        out.path(),
        &[
            "--seed",
            SEED,
            "--time-scale",
            "15",
            "--duration",
            "200",
            "--kill",
            "cut-vertex@2",
        ],
    );
    let killed = run["killed"].as_u64().expect("a robot was killed") as usize;
    assert_eq!(run["robots"][killed]["alive"], Value::Bool(false));
    let killed_at = run["killed_at_s"].as_f64().expect("kill time");
    let recovered = run["recovered_at_s"]
        .as_f64()
        .unwrap_or_else(|| panic!("no chain after the kill: {run:#}"));
    assert!(recovered >= killed_at, "{recovered} < {killed_at}");
    let events = std::fs::read_to_string(out.path().join("events.jsonl")).expect("events");
    assert!(events.contains("\"killed\""), "no kill event");
    assert!(events.contains("\"chain_recovered\""), "no recovery event");
}

#[test]
fn launch_run_folder_on_paper_3_looks_like_sim_and_its_chain_check_agrees_with_final_poses() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let sim_out = tempfile::tempdir().expect("temp dir");
    let net_out = tempfile::tempdir().expect("temp dir");
    let scenario_path = scenario("paper-3.toml");
    let sim_args = [
        "sim",
        scenario_path.to_str().expect("utf-8"),
        "--out",
        sim_out.path().to_str().expect("utf-8"),
        "--no-render",
    ];
    mrbp(&sim_args, Duration::from_secs(120));
    let run = launch(
        "paper-3.toml",
        net_out.path(),
        &[
            "--time-scale",
            "15",
            "--duration",
            "40",
            "--radio",
            "direct",
        ],
    );
    let sim = read_json(&sim_out.path().join("run.json"));
    for name in ["scenario.toml", "run.json", "poses.csv", "events.jsonl"] {
        assert!(net_out.path().join(name).exists(), "{name} missing");
    }
    // The same summary, plus what only processes have (`net`, each robot's `pid`).
    let mut net_keys = keys(&run);
    net_keys.retain(|k| k != "net");
    let mut sim_keys = keys(&sim);
    sim_keys.retain(|k| !["killed", "killed_at_s", "recovered_at_s"].contains(&k.as_str()));
    net_keys.retain(|k| !["killed", "killed_at_s", "recovered_at_s"].contains(&k.as_str()));
    assert_eq!(net_keys, sim_keys);
    let mut robot_keys = keys(&run["robots"][0]);
    robot_keys.retain(|k| k != "net" && k != "pid");
    assert_eq!(robot_keys, keys(&sim["robots"][0]));
    let poses = std::fs::read_to_string(net_out.path().join("poses.csv")).expect("poses");
    assert_eq!(poses.lines().next(), Some("t,robot,x,y,theta"));
    assert!(poses.lines().count() > 5 * 300, "10 Hz for 40 s, 5 robots");

    let s = Scenario::load(&scenario_path, None).expect("the shipped scenario");
    let chain = mrbp_cos::chain(
        &s.map,
        s.start,
        &s.goals,
        &live_positions(&run),
        s.mrbp.sight_range,
    );
    assert_eq!(
        run["chain_at_end"],
        Value::Bool(chain.is_some()),
        "run.json's chain check disagrees with its final poses"
    );
}

/// The simulator and the processes run the same node, navigation and measurement: one
/// scenario gives the same values both ways, not only the same keys. The world's clock runs
/// on wall time and the robots' datagrams race on real sockets, so times differ a little;
/// what must agree is the outcome, the robot the cut-vertex rule picks, and the traffic. At
/// 10 times real time, not 15: at 15 a tenth of a second of wall time is a neighbour's whole
/// timeout (1.5 s), and on a machine that stalls the processes once ran another run (the chain
/// formed at 82.9 s, not 12.1, and the kill took another robot).
#[test]
fn one_scenario_gives_the_same_values_in_the_simulator_and_over_udp() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let sim_out = tempfile::tempdir().expect("temp dir");
    let net_out = tempfile::tempdir().expect("temp dir");
    let scenario_path = scenario("paper-3.toml");
    let kill = ["--seed", SEED, "--kill", "cut-vertex@5"];
    let mut sim_args = vec![
        "sim",
        scenario_path.to_str().expect("utf-8"),
        "--out",
        sim_out.path().to_str().expect("utf-8"),
        "--no-render",
    ];
    sim_args.extend_from_slice(&kill);
    mrbp(&sim_args, Duration::from_secs(120));
    let sim = read_json(&sim_out.path().join("run.json"));
    let mut launch_args = vec!["--time-scale", "10"];
    launch_args.extend_from_slice(&kill);
    let net = launch("paper-3.toml", net_out.path(), &launch_args);

    for key in ["success", "chain_at_end", "killed", "chain"] {
        assert_eq!(sim[key], net[key], "{key}: sim {sim:#} net {net:#}");
    }
    assert!(
        sim["killed"].is_number(),
        "the fault killed nobody: {sim:#}"
    );
    let rate = |run: &Value| {
        let robots = run["robots"].as_array().expect("robots").len() as f64;
        run["messages_total"].as_f64().expect("messages")
            / robots
            / run["duration_s"].as_f64().expect("duration")
    };
    // A settled robot withholds messages that would tell nothing new (quiet when settled):
    // how many it withholds depends on when its belief settles, which the processes' wall
    // clock shifts (one run: 0.385 against 0.426 a robot a second). Within a fifth.
    let (s, n) = (rate(&sim), rate(&net));
    assert!(
        (n - s).abs() <= 0.2 * s,
        "advice messages per robot per second: sim {s:.3}, net {n:.3}"
    );
    let at = |run: &Value, key: &str| run[key].as_f64().unwrap_or(f64::NAN);
    assert!(
        (at(&sim, "killed_at_s") - at(&net, "killed_at_s")).abs() < 5.0,
        "the kill came at {} in the simulator and {} over UDP",
        at(&sim, "killed_at_s"),
        at(&net, "killed_at_s")
    );
}

/// Direct mode over real sockets applies the scenario's `[radio]` loss at the sender: at
/// 30% loss about that share of the copies is lost, as in a simulated run with the same
/// radio, and the robots still talk and allocate.
#[test]
fn direct_mode_over_real_sockets_is_as_lossy_as_the_scenario_says() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().expect("temp dir");
    let shipped = scenario("paper-3.toml");
    let floor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml");
    let text = std::fs::read_to_string(&shipped)
        .expect("the shipped scenario")
        .replace("../maps/floor.yaml", floor.to_str().expect("utf-8"));
    let lossy = dir.path().join("lossy.toml");
    std::fs::write(&lossy, format!("{text}\n[radio]\nloss = 0.3\n")).expect("written");
    let out = dir.path().join("out");
    let args = [
        "launch",
        lossy.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
        "--no-render",
        "--radio",
        "direct",
        "--seed",
        SEED,
        "--time-scale",
        "15",
        "--duration",
        "40",
    ];
    mrbp(&args, Duration::from_secs(180));
    let run = read_json(&out.join("run.json"));
    let counts = &run["counts"];
    let lost = counts["datagrams_dropped_by_radio"]
        .as_f64()
        .expect("drops");
    let delivered = counts["datagrams_delivered"].as_f64().expect("deliveries");
    let share = lost / (lost + delivered);
    assert!(
        (0.2..0.4).contains(&share),
        "{share:.3} of the copies lost ({lost} lost, {delivered} delivered): {counts}"
    );
    for r in run["robots"].as_array().expect("robots") {
        assert!(r["net"]["radio_dropped"].as_u64().unwrap_or(0) > 0, "{r}");
    }
    // Whether the chain forms is the model's business under loss, and a network run is not
    // reproducible: formation is measured in the notes, not asserted on one run here.
    assert!(delivered > 0.0, "nothing was delivered: {counts}");
    assert!(
        counts["allocation_changes"].as_u64().unwrap_or(0) > 0,
        "{counts}"
    );
}

/// A second process claiming a live robot's id is refused by the world and counted, and the
/// team it tried to join forms its chain all the same.
#[test]
fn an_impostor_with_a_live_id_is_refused_and_counted_and_the_team_works_on() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "paper-1.toml",
        out.path(),
        &[
            "--seed",
            SEED,
            "--time-scale",
            "15",
            // Twice the time the chain takes on a quiet machine: one CI run of 60 s saw
            // none form while the impostor's process was starting.
            "--duration",
            "120",
            "--impostor",
            "0@5",
        ],
    );
    assert!(
        run["net"]["refused_hellos"].as_u64().unwrap_or(0) >= 1,
        "the impostor was not refused: {:#}",
        run["net"]
    );
    assert_eq!(run["net"]["takeovers"], 0, "{:#}", run["net"]);
    assert!(run["chain_formed_at_s"].is_number(), "no chain: {run:#}");
    assert!(out.path().join("impostor-0.log").exists());
}

/// The events of `events.jsonl` named `event`, as (time, robot, the event's object).
fn events(dir: &Path, event: &str) -> Vec<(f64, u64, Value)> {
    let text = std::fs::read_to_string(dir.join("events.jsonl")).expect("events.jsonl");
    text.lines()
        .map(|l| serde_json::from_str::<Value>(l).expect("an event is JSON"))
        .filter(|e| e["event"] == event)
        .map(|e| {
            let t = e["t"].as_f64().expect("a time");
            let robot = e["robot"].as_u64().unwrap_or(u64::MAX);
            (t, robot, e)
        })
        .collect()
}

/// The one process fault the world announced, as (robot, time).
fn the_process_fault(run: &Value, what: &str) -> (u64, f64) {
    let faults = run["net"]["process_faults"]
        .as_array()
        .expect("process faults");
    assert_eq!(faults.len(), 1, "{faults:?}");
    assert_eq!(faults[0]["what"], what);
    let robot = faults[0]["robot"].as_u64().expect("a robot");
    (robot, faults[0]["t"].as_f64().expect("a time"))
}

/// A cut vertex's process stopped (SIGSTOP) for 5 s: every neighbour drops it, it is heard
/// again when it goes on (SIGCONT), and the chain stands at the end, within 30 s of the thaw.
#[test]
fn a_cut_vertex_frozen_for_5_s_is_dropped_then_heard_again_and_the_chain_stands() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let args = ["--seed", SEED, "--time-scale", "15", "--duration", "50"];
    let mut args = args.to_vec();
    args.extend(["--freeze", "cut-vertex@5+5"]);
    let run = launch("paper-1.toml", out.path(), &args);
    let (frozen, at) = the_process_fault(&run, "freeze");
    let thaw = at + 5.0;
    let team = run["robots"].as_array().expect("robots").len() as u64;
    let dropped_by: std::collections::BTreeSet<u64> = events(out.path(), "neighbour_down")
        .into_iter()
        .filter(|(t, _, e)| *t >= at && *t <= thaw && e["neighbour"] == frozen)
        .map(|(_, r, _)| r)
        .collect();
    assert_eq!(
        dropped_by.len() as u64,
        team - 1,
        "robot {frozen} frozen at {at} s was dropped only by {dropped_by:?}"
    );
    let heard_again = events(out.path(), "neighbour_up")
        .into_iter()
        .any(|(t, _, e)| t >= thaw && e["neighbour"] == frozen);
    assert!(heard_again, "robot {frozen} was not heard after {thaw} s");
    assert!(run["chain_at_end"] == Value::Bool(true), "{run:#}");
    assert!(50.0 - thaw <= 30.0, "the end is within 30 s of the thaw");
}

/// A cut vertex's process killed and started again: the new life (a newer epoch, another
/// port) takes over the robot's id at the world, is heard by its neighbours, and the chain
/// stands at the end.
#[test]
fn a_restarted_robot_process_takes_over_its_id_is_heard_again_and_the_chain_stands() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let args = ["--seed", SEED, "--time-scale", "15", "--duration", "50"];
    let mut args = args.to_vec();
    args.extend(["--restart", "cut-vertex@5"]);
    let run = launch("paper-1.toml", out.path(), &args);
    let (restarted, at) = the_process_fault(&run, "restart");
    assert_eq!(run["net"]["takeovers"], 1, "{:#}", run["net"]);
    let heard_by: std::collections::BTreeSet<u64> = events(out.path(), "neighbour_up")
        .into_iter()
        .filter(|(t, _, e)| *t > at && e["neighbour"] == restarted)
        .map(|(_, r, _)| r)
        .collect();
    assert!(
        !heard_by.is_empty(),
        "nobody heard robot {restarted} after its restart at {at} s"
    );
    let entry = &run["robots"][restarted as usize];
    let log = out.path().join(format!("robot-{restarted}-life-1.log"));
    let text = std::fs::read_to_string(&log).expect("the new life's log");
    assert!(
        text.contains(&format!("(pid {})", entry["pid"])),
        "run.json names the new life's process: {text}"
    );
    assert!(
        entry["net"]["beacons_received"].as_u64().unwrap_or(0) > 0,
        "{entry:#}"
    );
    assert!(run["chain_at_end"] == Value::Bool(true), "{run:#}");
}

/// CBBA over real processes: every robot's agent bids over UDP through the world's relay, the
/// chain the team spans forms, and after the cut vertex is killed the auction re-forms it.
#[test]
fn cbba_robot_processes_bid_over_udp_and_re_auction_a_killed_robots_place() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "paper-3.toml",
        out.path(),
        &[
            "--method",
            "cbba",
            "--seed",
            SEED,
            "--time-scale",
            "15",
            "--duration",
            "200",
            "--kill",
            "cut-vertex@5",
        ],
    );
    assert_eq!(run["method"], "cbba", "{run:#}");
    assert!(run["chain_formed_at_s"].is_number(), "no chain: {run:#}");
    assert!(run["killed"].is_number(), "{run:#}");
    assert!(
        run["recovered_at_s"].is_number(),
        "no re-formed chain: {run:#}"
    );
    // Bulletins are the messages: every robot sent some, and none is advice.
    for r in run["robots"].as_array().expect("robots") {
        let net = &r["net"];
        assert!(net["shares_sent"].as_u64().unwrap_or(0) > 0, "{r}");
        assert_eq!(net["advice_sent"].as_u64(), Some(0), "{r}");
    }
    assert!(run["messages_total"].as_u64().unwrap_or(0) > 0);
}

#[test]
fn a_launch_a_robot_could_not_run_is_refused_before_any_process_starts() {
    let out = tempfile::tempdir().expect("temp dir");
    let direct = scenario("paper-1.toml");
    let path = direct.to_str().expect("utf-8 path");
    let dir = out.path().join("x");
    let dir = dir.to_str().expect("utf-8 path");
    for extra in [
        &["--method", "cbba", "--radio", "direct"][..],
        &["--method", "optimal"][..],
    ] {
        let mut args = vec!["launch", path, "--out", dir];
        args.extend_from_slice(extra);
        assert!(!mrbp(&args, Duration::from_secs(30)), "{extra:?}");
    }
    // Five robots cannot stand 0.8 m apart within a metre of one point: refused, naming the
    // site, before any robot process would fail on it.
    let floor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml");
    let crowded = out.path().join("crowded.toml");
    let text = format!(
        "map = {:?}\nstart = [2.0, 10.0]\nduration_s = 60\n\n[team]\nrobots = 6\n\n[[site]]\nat = [20.0, 10.0]\nrobots = 5\n",
        floor.to_str().expect("utf-8")
    );
    std::fs::write(&crowded, text).expect("written");
    let output = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .args(["launch", crowded.to_str().expect("utf-8"), "--out", dir])
        .env("MRBP_CACHE_DIR", cache_dir())
        .output()
        .expect("mrbp runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    assert!(stderr.contains("site[0]"), "{stderr}");
    assert!(!Path::new(dir).join("robot-0.log").exists(), "{stderr}");
}

/// The goal to be found first, over real processes: each robot process searches with its own
/// exploration factor until one sees the goal, and the chain forms after that.
#[test]
fn robot_processes_search_for_an_unknown_goal_and_then_form_the_chain() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = tempfile::tempdir().expect("temp dir");
    let run = launch(
        "unknown/paper-3-unknown.toml",
        out.path(),
        &["--seed", SEED, "--time-scale", "15", "--duration", "250"],
    );
    let sighted = run["goal_sighted_at_s"]
        .as_f64()
        .expect("the goal was seen");
    let formed = run["chain_formed_at_s"].as_f64().expect("a chain formed");
    assert!(sighted > 0.0 && formed >= sighted, "{run:#}");
}
