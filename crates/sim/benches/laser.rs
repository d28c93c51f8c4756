//! The cost of one laser scan: 181 beams of 8 m on the shipped 800 x 400 floor, cast with
//! empty-space skipping, against the cell-by-cell walk it replaces (in the same run, so the
//! ratio is meaningful on a noisy machine); and a scan among 120 robots, their bodies alone.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

mod common;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mrbp_cos::{floor, Point};
use mrbp_sim::world::{first_occupied, LaserConfig, SweepCache, World, WorldConfig};

fn laser(c: &mut Criterion) {
    // Seeded poses all over the floor's corridors and rooms.
    let poses = common::free_poses(&floor(), 16, 7);
    let world = World::new(floor(), WorldConfig::default(), &poses).expect("free poses");
    let map = floor();
    let cfg = LaserConfig::default();
    let mut group = c.benchmark_group("laser");
    group.bench_function("scan 181 beams 8 m (floor)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % poses.len();
            black_box(world.scan(i))
        })
    });
    group.bench_function("cell walk 181 beams 8 m (floor)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % poses.len();
            let p = poses[i];
            let from = Point::new(p.x, p.y);
            let ranges: Vec<f32> = (0..cfg.beams)
                .map(|k| {
                    let a = p.theta - cfg.fov_rad / 2.0
                        + k as f64 * cfg.fov_rad / (cfg.beams - 1) as f64;
                    first_occupied(&map, from, (a.cos(), a.sin()), cfg.range_m)
                        .unwrap_or(cfg.range_m) as f32
                })
                .collect();
            black_box(ranges)
        })
    });
    // A crowded floor, every robot's map rays kept from its last sweep: what is left is
    // the other robots' bodies, which a team of hundreds pays for at every scan.
    let crowd = common::free_poses(&floor(), 120, 11);
    let crowded = World::new(floor(), WorldConfig::default(), &crowd).expect("free poses");
    let mut caches = vec![SweepCache::default(); crowd.len()];
    for (i, cache) in caches.iter_mut().enumerate() {
        crowded.scan_reusing(i, cache);
    }
    group.bench_function(
        "scan 181 beams 8 m, 120 robots, map rays kept (floor)",
        |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % crowd.len();
                black_box(crowded.scan_reusing(i, &mut caches[i]))
            })
        },
    );
    group.finish();
}

criterion_group!(benches, laser);
criterion_main!(benches);
