//! One step of world and navigation (every robot commanded, half of them scanning: the laser
//! runs at 10 Hz on a 20 Hz step), for 5 robots on the shipped floor and 100 robots on a
//! 2000 x 2000 map of rooms.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

mod common;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use mrbp_cos::{floor, Point};

/// Steps per measured batch: 10 simulated seconds at 20 Hz.
const STEPS: usize = 200;

fn world_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.sample_size(10);
    let targets = [
        Point::new(14.0, 18.5),
        Point::new(2.0, 10.0),
        Point::new(30.0, 10.0),
    ];
    let five = common::team(floor(), 5, &targets, 1);
    group.bench_function("5 robots floor x200 steps", |b| {
        b.iter_batched(
            || five.clone(),
            |(mut world, mut fleet)| {
                for _ in 0..STEPS {
                    fleet.step(&mut world);
                }
                world
            },
            BatchSize::LargeInput,
        )
    });
    let hundred = common::team(
        common::rooms(20, 5.0),
        100,
        &common::room_centres(20, 5.0, 7),
        2,
    );
    group.bench_function("100 robots 2000x2000 x200 steps", |b| {
        b.iter_batched(
            || hundred.clone(),
            |(mut world, mut fleet)| {
                for _ in 0..STEPS {
                    fleet.step(&mut world);
                }
                world
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, world_step);
criterion_main!(benches);
