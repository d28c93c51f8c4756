//! Loopy BP is exact on trees: both schedules against enumeration.

mod common;

use mrbp_bp::{exact_marginals, loopy_bp, LoopyOptions, Schedule};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// On random trees (up to 12 variables, cardinality up to 6) BP marginals equal the
    /// exact ones within 1e-5, and every message and marginal is normalised.
    #[test]
    fn bp_marginals_are_exact_on_trees(mrf in common::tree_model()) {
        let exact = exact_marginals(&mrf, common::TREE_JOINT_LIMIT as u64).unwrap();
        for schedule in [Schedule::Flooding, Schedule::Residual] {
            let options = LoopyOptions { schedule, ..LoopyOptions::default() };
            let bp = loopy_bp(&mrf, &options).unwrap();
            prop_assert!(bp.converged, "{:?} did not converge", schedule);
            for (v, (b, e)) in bp.marginals.iter().zip(&exact).enumerate() {
                let diff = b.max_abs_diff(e);
                prop_assert!(diff <= 1e-5, "{:?}: variable {} off by {}", schedule, v, diff);
            }
            for d in bp.marginals.iter().chain(&bp.messages) {
                let sum: f64 = d.as_slice().iter().map(|&p| p as f64).sum();
                prop_assert!((sum - 1.0).abs() < 1e-5);
                prop_assert!(d.as_slice().iter().all(|p| p.is_finite() && *p >= 0.0));
            }
        }
    }
}

/// Flooding on a tree converges within its diameter plus one iteration.
#[test]
fn flooding_on_a_chain_converges_in_diameter_plus_one() {
    let mut b = mrbp_bp::MrfBuilder::new(vec![3; 6]).unwrap();
    for v in 0..5 {
        b.add_pairwise(v, v + 1, &[3.0, 1.0, 1.0, 1.0, 3.0, 1.0, 1.0, 1.0, 3.0])
            .unwrap();
    }
    b.add_unary(0, &[5.0, 1.0, 1.0]).unwrap();
    let options = LoopyOptions {
        schedule: Schedule::Flooding,
        ..LoopyOptions::default()
    };
    let bp = loopy_bp(&b.build().unwrap(), &options).unwrap();
    // Diameter 5: messages are final after 5 iterations; the 6th sees no change.
    assert!(bp.converged);
    assert!(bp.iterations <= 6, "{} iterations", bp.iterations);
}
