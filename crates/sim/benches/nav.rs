//! Navigation's cost: a fleet step (every robot commanded, half of them scanning, the world
//! stepped) with the Player-style wavefront and VFH+ against the wall cost and the DWB-style
//! controller, and one route planned over plain geodesic distance against one weighed by
//! the wall cost, on the shipped floor.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

mod common;

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use mrbp_cos::{floor, FreeSpace, Point, WallCost, WallCostParams};
use mrbp_sim::nav::{LocalController, NavConfig, Route};
use mrbp_sim::world::WorldConfig;

/// Steps per measured batch: 10 simulated seconds at 20 Hz.
const STEPS: usize = 200;

fn fleet_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nav");
    group.sample_size(10);
    let targets = [
        Point::new(14.0, 18.5),
        Point::new(2.0, 10.0),
        Point::new(30.0, 10.0),
    ];
    let paper = NavConfig {
        local: LocalController::Vfh,
        wall_cost: None,
        ..NavConfig::default()
    };
    for (name, nav) in [("vfh", paper), ("dwb", NavConfig::default())] {
        let team = common::team_with(floor(), 5, &targets, 1, nav);
        group.bench_function(format!("5 robots floor x200 steps {name}"), |b| {
            b.iter_batched(
                || team.clone(),
                |(mut world, mut fleet)| {
                    for _ in 0..STEPS {
                        fleet.step(&mut world);
                    }
                    world
                },
                BatchSize::LargeInput,
            )
        });
    }
    let map = floor();
    let free = FreeSpace::inflate(&map, WorldConfig::default().radius_m + 0.05);
    let cost = WallCost::of(&free, WallCostParams::default());
    let target = Point::new(14.0, 18.5);
    group.bench_function("route floor plain", |b| {
        b.iter(|| Route::plan(black_box(&free), target))
    });
    group.bench_function("route floor wall cost", |b| {
        b.iter(|| Route::plan_weighted(black_box(&free), &cost, target))
    });
    group.bench_function("wall cost floor", |b| {
        b.iter(|| WallCost::of(black_box(&free), WallCostParams::default()))
    });
    group.finish();
}

criterion_group!(benches, fleet_step);
criterion_main!(benches);
