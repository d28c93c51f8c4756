//! Encode and decode of an advice datagram with peaked distributions, and with a broad one
//! (every state a candidate, so the selection has to prune and the packing to search); the
//! mass a peaked 100,000-state belief loses to the 1200-byte budget; an encode of a belief
//! spread over thousands of states.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mrbp_bp::Distribution;
use mrbp_node::wire::{decode, encode, Outgoing, Stamp, TeamKey};
use mrbp_node::RobotId;

/// A 2-D Gaussian bump (sigma 1.5 cells) on a 100-wide lattice, over a uniform floor of 0.1%.
fn peaked(states: usize, width: usize) -> Distribution {
    let floor = 1e-3 / states as f32;
    let (cx, cy) = ((width / 2) as f32, ((states / width) / 2) as f32);
    let w: Vec<f32> = (0..states)
        .map(|i| {
            let (x, y) = ((i % width) as f32, (i / width) as f32);
            (-((x - cx).powi(2) + (y - cy).powi(2)) / 4.5).exp()
        })
        .collect();
    let sum: f32 = w.iter().sum();
    let w = w.into_iter().map(|v| v / sum * 0.999 + floor).collect();
    Distribution::from_weights(w, None)
        .expect("finite weights")
        .0
}

/// A 2-D Gaussian bump of `sigma` cells on a `width`-wide lattice, nothing else.
fn spread(states: usize, width: usize, sigma: f32) -> Distribution {
    let (cx, cy) = ((width / 2) as f32, ((states / width) / 2) as f32);
    let w = (0..states)
        .map(|i| {
            let (x, y) = ((i % width) as f32, (i / width) as f32);
            (-((x - cx).powi(2) + (y - cy).powi(2)) / (2.0 * sigma * sigma)).exp()
        })
        .collect();
    Distribution::from_weights(w, None)
        .expect("finite weights")
        .0
}

/// Masses between 1 and 2 in a fixed scrambled order: no state is negligible.
fn broad(states: usize) -> Distribution {
    let w = (0..states)
        .map(|i| 1.0 + ((i * 7919) % 1000) as f32 / 1000.0)
        .collect();
    Distribution::from_weights(w, None)
        .expect("finite weights")
        .0
}

/// An advice datagram's body to robot 2 whose advice and belief are both `d`.
fn advice_carrying(d: &Distribution) -> Outgoing<'_> {
    Outgoing::Advice {
        recipient: RobotId(2),
        stage: None,
        advice: Some(d),
        belief: d,
    }
}

fn bench(c: &mut Criterion) {
    let key = TeamKey::new([7; 32]);
    let stamp = Stamp {
        sender: RobotId(1),
        epoch: 0,
        sequence: 0,
    };
    let d = peaked(10_000, 100);
    let body = advice_carrying(&d);
    c.bench_function("encode+decode advice, L = 10,000, 1200 B, tagged", |b| {
        b.iter(|| {
            let e = encode(stamp, black_box(&body), Some(&key), 1200).expect("fits");
            decode(black_box(&e.bytes), Some(&key), 10_000).expect("decodes")
        })
    });
    let broad = broad(10_000);
    let body = advice_carrying(&broad);
    c.bench_function(
        "encode+decode broad advice, L = 10,000, 1200 B, tagged",
        |b| {
            b.iter(|| {
                let e = encode(stamp, black_box(&body), Some(&key), 1200).expect("fits");
                decode(black_box(&e.bytes), Some(&key), 10_000).expect("decodes")
            })
        },
    );
    let big = peaked(100_000, 316);
    let body = advice_carrying(&big);
    let e = encode(stamp, &body, Some(&key), 1200).expect("fits");
    println!(
        "L = 100,000 peaked belief in 1200 bytes ({} used): advice dropped {:.4}%, belief dropped {:.4}%",
        e.bytes.len(),
        100.0 * e.advice_dropped,
        100.0 * e.belief_dropped
    );
    c.bench_function("encode advice, L = 100,000, 1200 B, tagged", |b| {
        b.iter(|| encode(stamp, black_box(&body), Some(&key), 1200).expect("fits"))
    });
    // A belief spread over a few thousand states (the 500-robot run's are): more sendable
    // states than the datagram holds, in the order of the lattice.
    let wide = spread(34_475, 185, 12.0);
    let body = advice_carrying(&wide);
    c.bench_function(
        "encode advice, spread over thousands, L = 34,475, 1200 B",
        |b| b.iter(|| encode(stamp, black_box(&body), None, 1200).expect("fits")),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
