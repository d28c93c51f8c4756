//! A soak of the simulator: random scenarios on generated floors (offices and halls, random
//! teams, radio loss and range, a kill), each run to its end with the physical invariants
//! checked on every sample (`support/invariants.rs`) and the summary checked for sense. The
//! seeds are fixed, chosen before looking at any outcome; six run in every test run, a
//! thousand with `cargo test --release -p mrbp-sim --test soak -- --ignored`.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;

use mrbp_cos::{generate_floor, FloorKind, FloorSpec};
use mrbp_sim::trial::{run_trial, Method, TrialError, TrialOptions};
use mrbp_sim::{
    derive_seed, draw_scenario, MrbpParams, ScenarioDraw, ScenarioFile, ScenarioSource,
};

#[path = "support/invariants.rs"]
mod invariants;

/// One random scenario from `seed`: its floor, team, radio and fault, run for `duration_s`.
/// Returns the metres the robots drove, `None` when the floor holds no scenario to draw or
/// the baseline drawn cannot assign the team (both clean errors, counted by the caller).
fn soak_one(seed: u64, duration_s: f64) -> Option<f64> {
    let pick = |what: &str, n: u64| derive_seed(seed, what, 0) % n;
    let kind = if pick("kind", 2) == 0 {
        FloorKind::Office
    } else {
        FloorKind::Hall
    };
    let spec = FloorSpec {
        kind,
        width_m: 18.0 + pick("width", 8) as f64,
        height_m: 16.0 + pick("height", 6) as f64,
        resolution: 0.05,
        clutter: pick("clutter", 3) != 0,
        seed,
    };
    let map = generate_floor(&spec).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    let draw = ScenarioDraw {
        map_file: PathBuf::from("soak.yaml"),
        chain_robots: 2..=3,
        team: 3..=6,
        goals: 1,
        seed,
        params: MrbpParams::default(),
    };
    let drawn = match draw_scenario(&map, &draw) {
        Ok(drawn) => drawn,
        // A floor without a start and goal that need such a chain: nothing to soak.
        Err(e) => {
            eprintln!("seed {seed}: no scenario ({e})");
            return None;
        }
    };
    let loss = [0.0, 0.1, 0.3][pick("loss", 3) as usize];
    let range = ["", "range_m = 12.0\n"][pick("range", 2) as usize];
    let fault = match pick("fault", 3) {
        0 => String::new(),
        1 => "[[fault]]\nkill = \"cut-vertex\"\nafter_chain_s = 3\n".into(),
        _ => format!(
            "[[fault]]\nkill = {}\nat_s = 20\n",
            pick("victim", drawn.robots as u64)
        ),
    };
    let text = format!(
        "{}\n[radio]\nloss = {loss}\n{range}\n{fault}",
        drawn
            .to_toml("soak")
            .replace("duration_s = 300", &format!("duration_s = {duration_s}"))
    );
    let file: ScenarioFile = toml::from_str(&text).unwrap_or_else(|e| panic!("{text}\n{e}"));
    let source = ScenarioSource {
        path: PathBuf::from(format!("soak-{seed}.toml")),
        file: file.clone(),
        map,
    };
    let scenario = source
        .resolve(file)
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    let model = Arc::new(
        scenario
            .model(None)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}")),
    );
    let method = [Method::Mrbp, Method::Mrbp, Method::Optimal][pick("method", 3) as usize];
    let options = TrialOptions {
        frame_period_s: None,
        method,
        ..TrialOptions::default()
    };
    let outcome = match run_trial(&scenario, &model, &options, |_| ControlFlow::Continue(())) {
        Ok(outcome) => outcome,
        // A baseline that cannot assign says so, as the harness records it: a clean error.
        Err(TrialError::Assignment(e)) => {
            eprintln!("seed {seed}: the baseline cannot assign ({e})");
            return None;
        }
        Err(e) => panic!("seed {seed}: {e}"),
    };
    let top_speed = scenario.mrbp.world_config().max_speed;
    let radius = scenario.mrbp.robot_radius_m;
    let moved = invariants::check_poses(
        &scenario.map,
        outcome.records.poses.as_csv(),
        radius,
        top_speed,
    );
    let r = &outcome.report;
    assert!((r.duration_s - duration_s).abs() < 1e-6, "seed {seed}");
    assert!((0.0..=1.0).contains(&r.chain_held_fraction), "seed {seed}");
    assert!(r
        .robots
        .iter()
        .all(|b| b.distance_m.is_finite() && b.stuck_s >= 0.0));
    if let Some(k) = r.killed {
        assert!(
            !r.robots[k as usize].alive,
            "seed {seed}: the killed robot lives"
        );
    }
    assert!(!r.success || r.chain_formed_at_s.is_some(), "seed {seed}");
    assert!(outcome.records.events.windows(2).all(|w| w[0].t <= w[1].t));
    Some(moved)
}

/// Soaks every seed; most of them must hold a scenario, and the robots must drive.
fn soak(seeds: impl Iterator<Item = u64>, duration_s: f64) {
    let (mut ran, mut tried, mut moved) = (0, 0, 0.0);
    for seed in seeds {
        tried += 1;
        if let Some(m) = soak_one(seed, duration_s) {
            ran += 1;
            moved += m;
        }
    }
    assert!(
        2 * ran >= tried,
        "only {ran} of {tried} seeds held a scenario"
    );
    assert!(
        moved > 1.0,
        "the robots drove {moved} m: the checks saw no motion"
    );
}

#[test]
fn a_few_random_scenarios_keep_every_invariant() {
    // 1053: the draw once put robot 0 a hair closer to a wall than its radius, and the
    // scenario it wrote did not load.
    soak([11, 12, 13, 14, 15, 16, 1053].into_iter(), 60.0);
}

#[test]
#[ignore = "a long soak: run with --release -- --ignored"]
fn a_thousand_random_scenarios_keep_every_invariant() {
    soak(1000..2000, 60.0);
}
