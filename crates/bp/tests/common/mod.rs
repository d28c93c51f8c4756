//! Random models shared by the integration tests.

#![allow(dead_code)]

use mrbp_bp::{MrfBuilder, PairwiseMrf};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The most joint states a generated tree may have, so that enumeration stays fast.
pub const TREE_JOINT_LIMIT: usize = 50_000;

/// A random tree-structured model: up to 12 variables of cardinality up to 6 (cut down where
/// the joint states would pass [`TREE_JOINT_LIMIT`]), each variable `i > 0` joined to a
/// random earlier one, with positive unary and pairwise tables.
pub fn tree_model() -> impl Strategy<Value = PairwiseMrf> {
    (1usize..=12, any::<u64>()).prop_map(|(n, seed)| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut joint = 1usize;
        let cards: Vec<usize> = (0..n)
            .map(|_| {
                let c = rng
                    .random_range(1..=6usize)
                    .min(TREE_JOINT_LIMIT / joint)
                    .max(1);
                joint *= c;
                c
            })
            .collect();
        let mut b = MrfBuilder::new(cards.clone()).expect("cardinalities are positive");
        for (v, &c) in cards.iter().enumerate() {
            let table: Vec<f64> = (0..c).map(|_| rng.random_range(0.01..1.0)).collect();
            b.add_unary(v, &table).expect("the table fits its variable");
        }
        for v in 1..n {
            let parent = rng.random_range(0..v);
            let table: Vec<f64> = (0..cards[v] * cards[parent])
                .map(|_| rng.random_range(0.01..1.0))
                .collect();
            // Alternate the scope order to exercise both layouts.
            let (first, second) = if v % 2 == 0 { (v, parent) } else { (parent, v) };
            b.add_pairwise(first, second, &table)
                .expect("the table fits its scope");
        }
        b.build().expect("positive tables make valid kernels")
    })
}

/// A `side x side` Ising grid of binary spins with couplings `+-coupling` drawn from `seed`
/// (a spin glass: frustrated plaquettes) and small random fields.
pub fn spin_glass(side: usize, coupling: f64, seed: u64) -> PairwiseMrf {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = MrfBuilder::new(vec![2; side * side]).expect("binary spins");
    for v in 0..side * side {
        let h: f64 = rng.random_range(-0.1..0.1);
        b.add_unary(v, &[h.exp(), (-h).exp()])
            .expect("binary table");
    }
    for r in 0..side {
        for c in 0..side {
            let v = r * side + c;
            let mut neighbours = Vec::new();
            if c + 1 < side {
                neighbours.push(v + 1);
            }
            if r + 1 < side {
                neighbours.push(v + side);
            }
            for w in neighbours {
                let j = if rng.random_bool(0.5) {
                    coupling
                } else {
                    -coupling
                };
                let table = [j.exp(), (-j).exp(), (-j).exp(), j.exp()];
                b.add_pairwise(v, w, &table).expect("binary table");
            }
        }
    }
    b.build().expect("positive tables make valid kernels")
}
