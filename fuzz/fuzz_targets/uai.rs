//! Fuzzes the UAI reader: any text must give a model or an error, never a panic, and a small
//! model it accepts runs loopy BP to marginals that are distributions over its states.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_bp::{loopy_bp, parse_uai, LoopyOptions};

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let Ok(mrf) = parse_uai(text) else {
        return;
    };
    // Small models only: the fuzzer is after the reader, not after big inference.
    let states: usize = mrf.cardinalities().iter().sum();
    if mrf.variables() > 16 || mrf.edges().len() > 32 || states > 4096 {
        return;
    }
    let options = LoopyOptions {
        max_iterations: 50,
        ..LoopyOptions::default()
    };
    let outcome = loopy_bp(&mrf, &options).expect("the default options are valid");
    assert_eq!(outcome.marginals.len(), mrf.variables());
    for m in &outcome.marginals {
        // Summed in f64: an f32 running sum over thousands of states drifts by itself.
        let sum: f64 = m.as_slice().iter().map(|&p| f64::from(p)).sum();
        assert!((sum - 1.0).abs() < 1e-3, "a marginal sums to {sum}");
        assert!(m.as_slice().iter().all(|p| p.is_finite() && *p >= 0.0));
    }
});
