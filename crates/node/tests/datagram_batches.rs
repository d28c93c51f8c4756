//! A node refreshes its belief once for every datagram taken before its next output, and the
//! belief it reaches is the one it reaches when it is polled after each datagram.

mod support;

use std::sync::Arc;

use mrbp_node::testing::Corridor;
use mrbp_node::wire::Stamp;
use mrbp_node::{Event, Instant, Node, NodeConfig, RobotId};
use support::{advice_datagram, STATES};

/// Advice to robot 0 from `sender`, peaked at `advised`, sharing a belief peaked at `own`.
fn advice(sender: u32, advised: usize, own: usize) -> Vec<u8> {
    let stamp = Stamp {
        sender: RobotId(sender),
        epoch: 0,
        sequence: 1,
    };
    advice_datagram(stamp, advised, own, None)
}

fn observed_node() -> Node<Corridor, u32> {
    let model = Arc::new(Corridor::new(STATES, 4).expect("valid corridor"));
    let observation = model.observe(2, 12);
    let mut node =
        Node::new(RobotId(0), NodeConfig::default(), model, Instant::ZERO).expect("valid config");
    node.observe(Instant::ZERO, observation);
    while node.poll_event().is_some() {}
    node
}

fn allocations(node: &mut Node<Corridor, u32>) -> Vec<usize> {
    std::iter::from_fn(|| node.poll_event())
        .filter_map(|e| match e {
            Event::AllocationChanged { to, .. } => Some(to),
            _ => None,
        })
        .collect()
}

#[test]
fn a_batch_of_datagrams_gives_the_belief_of_the_same_datagrams_one_by_one() {
    let datagrams = [advice(1, 9, 8), advice(2, 11, 10), advice(3, 9, 7)];
    let now = Instant::from_micros(100_000);

    let mut one_by_one = observed_node();
    let mut moves = Vec::new();
    for d in &datagrams {
        one_by_one.handle_datagram(now, 1, d);
        moves.extend(allocations(&mut one_by_one));
    }

    let mut batched = observed_node();
    let before = batched.belief().clone();
    for d in &datagrams {
        batched.handle_datagram(now, 1, d);
    }
    // Not refreshed yet: the belief is the one of the last refresh.
    assert_eq!(batched.belief(), &before);
    let batch_moves = allocations(&mut batched);

    assert_eq!(batched.belief(), one_by_one.belief());
    assert_ne!(batched.belief(), &before);
    assert_eq!(batched.allocation(), one_by_one.allocation());
    // One refresh gives at most one move, to where the one-by-one node ends.
    assert!(!moves.is_empty());
    assert!(batch_moves.len() <= 1, "{batch_moves:?}");
    assert_eq!(batch_moves.last(), moves.last());
    assert_eq!(batched.counters().advice_received, 3);
}
