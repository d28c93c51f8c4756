//! A node with 20 neighbours at L = 10,000 handling one advice message and then refreshing
//! (decode, floor, store; at the next poll local evidence with 20 shared beliefs, belief over
//! 20 messages, allocation).

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use mrbp_bp::Distribution;
use mrbp_node::testing::Corridor;
use mrbp_node::wire::{encode, Outgoing, Stamp};
use mrbp_node::{Instant, Node, NodeConfig, RobotId};

const STATES: usize = 10_000;

fn peak(at: usize) -> Distribution {
    let w = (0..STATES)
        .map(|i| (-(i as f32 - at as f32).powi(2) / 8.0).exp() + 1e-7)
        .collect();
    Distribution::from_weights(w, None)
        .expect("finite weights")
        .0
}

fn advice_from(sender: u32, sequence: u64, d: &Distribution) -> Vec<u8> {
    let stamp = Stamp {
        sender: RobotId(sender),
        epoch: 0,
        sequence,
    };
    let body = Outgoing::Advice {
        recipient: RobotId(0),
        stage: None,
        advice: Some(d),
        belief: d,
    };
    encode(stamp, &body, None, 1200).expect("fits").bytes
}

fn bench(c: &mut Criterion) {
    let model = Arc::new(Corridor::new(STATES, 40).expect("valid corridor"));
    let mut node: Node<Corridor, u32> = Node::new(
        RobotId(0),
        NodeConfig::default(),
        model.clone(),
        Instant::ZERO,
    )
    .expect("valid config");
    node.observe(Instant::ZERO, model.observe(5_000, STATES - 1));
    for j in 1..=20u32 {
        let bytes = advice_from(j, 0, &peak(j as usize * 400));
        node.handle_datagram(Instant::ZERO, j, &bytes);
    }
    assert_eq!(node.neighbours().len(), 20);
    let d = peak(4_321);
    let mut sequence = 0;
    c.bench_function("handle one advice, 20 neighbours, L = 10,000", |b| {
        b.iter_batched(
            || {
                sequence += 1;
                advice_from(7, sequence, &d)
            },
            |bytes| {
                node.handle_datagram(Instant::ZERO, 7, &bytes);
                // The refresh runs before the next output.
                while node.poll_event().is_some() {}
            },
            BatchSize::SmallInput,
        )
    });
    assert_eq!(node.counters().dropped_total(), 0);
}

criterion_group!(benches, bench);
criterion_main!(benches);
