//! Whole runs: the 300 s trial of `scenarios/paper-1.toml` with rendering off (5 robots, MRBP
//! nodes, radio, world and navigation), paper-3 with a team of 40 (MRBP included, unlimited
//! radio) for 60 simulated seconds, 100 robots navigating a 2000 x 2000 map of rooms
//! for 30 simulated seconds, planning included, and 500 robots with their nodes on a
//! 100 m office for 2 simulated seconds. The throughput criterion reports is simulated
//! seconds per wall second ("elem/s").

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mrbp_sim::trial::{run_trial, TrialOptions};
use mrbp_sim::Scenario;
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;

/// Benchmarks whole MRBP trials of `scenario` (rendering off) as `trial/NAME`, in simulated
/// seconds per wall second.
fn bench_trial(c: &mut Criterion, name: &str, scenario: &Scenario) {
    let model = Arc::new(scenario.model(None).expect("the scenario has a model"));
    let options = TrialOptions {
        frame_period_s: None,
        ..TrialOptions::default()
    };
    let run = || {
        run_trial(scenario, &model, &options, |_| ControlFlow::Continue(()))
            .expect("the trial runs")
    };
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    group.throughput(Throughput::Elements(scenario.duration_s.round() as u64));
    group.bench_function(name, |b| b.iter(run));
    group.finish();
}

fn paper_1(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-1.toml");
    let scenario = Scenario::load(&path, None).expect("the shipped scenario loads");
    bench_trial(c, "paper-1 300 s no render", &scenario);
}

fn forty_robots(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let shipped =
        std::fs::read_to_string(root.join("scenarios/paper-3.toml")).expect("the shipped scenario");
    let floor = root.join("maps/floor.yaml");
    let text = shipped
        .replace("../maps/floor.yaml", &floor.to_string_lossy())
        .replace("robots = 5", "robots = 40")
        .replace("duration_s = 300", "duration_s = 60");
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("paper-3-forty.toml");
    std::fs::write(&path, text).expect("the scenario is written");
    let scenario = Scenario::load(&path, None).expect("forty robots fit the floor");
    bench_trial(c, "paper-3 40 robots 60 s", &scenario);
}

fn hundred_robots(c: &mut Criterion) {
    const SIMULATED_S: f64 = 30.0;
    let map = common::rooms(20, 5.0);
    let targets = common::room_centres(20, 5.0, 7);
    let run = || {
        let (mut world, mut fleet) = common::team(map.clone(), 100, &targets, 3);
        while world.time() < SIMULATED_S {
            fleet.step(&mut world);
        }
        world
    };
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    group.throughput(Throughput::Elements(SIMULATED_S as u64));
    group.bench_function("100 robots 2000x2000 30 s", |b| b.iter(run));
    group.finish();
}

/// Issue 13's scale test: `scenarios/scale/office-100m-500.toml` (500 robots with MRBP nodes,
/// lasers, a 30 m radio, a 2060 x 2060 office of 34,475 locations) for 2 simulated seconds.
fn five_hundred_robots(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/scale/office-100m-500.toml");
    let mut scenario = Scenario::load(&path, None).expect("the shipped scenario loads");
    scenario.duration_s = 2.0;
    bench_trial(c, "500 robots office 100 m 2 s", &scenario);
}

criterion_group!(
    benches,
    paper_1,
    forty_robots,
    hundred_robots,
    five_hundred_robots
);
criterion_main!(benches);
