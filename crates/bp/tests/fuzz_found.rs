//! Inputs the fuzzer found, kept as regression tests.

use mrbp_bp::{loopy_bp, parse_uai, LoopyOptions};

/// Factor values from 1e-1 to 6e93 in one model: the tables are scaled into `f32` range one
/// by one, and loopy BP must still give marginals that are distributions.
#[test]
fn models_with_values_over_ninety_decades_give_finite_marginals() {
    for text in [
        include_str!("data/fuzz-uai-overflow.uai"),
        include_str!("data/fuzz-uai-overflow-2.uai"),
    ] {
        check(text);
    }
}

fn check(text: &str) {
    let mrf = parse_uai(text).expect("the file is a valid UAI model");
    for schedule in [mrbp_bp::Schedule::Residual, mrbp_bp::Schedule::Flooding] {
        let options = LoopyOptions {
            schedule,
            max_iterations: 50,
            ..LoopyOptions::default()
        };
        let outcome = loopy_bp(&mrf, &options).expect("valid options");
        for m in &outcome.marginals {
            assert!(
                m.as_slice().iter().all(|p| p.is_finite() && *p >= 0.0),
                "{m:?}"
            );
            let sum: f64 = m.as_slice().iter().map(|&p| f64::from(p)).sum();
            assert!((sum - 1.0).abs() < 1e-3, "sums to {sum}");
        }
    }
}
