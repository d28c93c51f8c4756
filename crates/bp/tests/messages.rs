//! Invariants of the message functions that both robot nodes and loopy BP use.

use mrbp_bp::{advice, belief, cavity, Distribution, Normalisation, SparseKernel};
use proptest::prelude::*;

fn distribution(len: usize) -> impl Strategy<Value = Distribution> {
    proptest::collection::vec(0.0f32..1.0, len).prop_map(|mut w| {
        w[0] += 1e-3; // keep some mass so the case is not degenerate
        Distribution::from_weights(w, None)
            .expect("finite non-negative weights")
            .0
    })
}

fn kernel(rows: usize, columns: usize) -> impl Strategy<Value = SparseKernel> {
    proptest::collection::vec(
        proptest::collection::vec((0..columns as u32, 0.0f32..1.0), 0..6),
        rows,
    )
    .prop_map(move |rows| SparseKernel::from_rows(columns, rows).expect("columns in range"))
}

fn sum(d: &Distribution) -> f64 {
    d.as_slice().iter().map(|&p| p as f64).sum()
}

proptest! {
    /// Beliefs and advice messages sum to one and hold finite non-negative numbers, whatever
    /// the inputs (including kernels and evidence with zeros).
    #[test]
    fn messages_and_beliefs_stay_normalised(
        phi in proptest::collection::vec(0.0f32..1.0, 8),
        messages in proptest::collection::vec(distribution(8), 0..10),
        psi in kernel(8, 5),
    ) {
        let (b, _) = belief(&phi, &messages, None);
        prop_assert!((sum(&b) - 1.0).abs() < 1e-5);
        let h = cavity(&phi, &messages, 0);
        let (m, _) = advice(&h, &psi, None);
        prop_assert_eq!(m.len(), 5);
        prop_assert!((sum(&m) - 1.0).abs() < 1e-5);
        prop_assert!(m.as_slice().iter().chain(b.as_slice()).all(|p| p.is_finite() && *p >= 0.0));
    }

    /// The cavity product leaving out message `skip` is proportional to the plain product of
    /// the evidence and every other message, computed in f64.
    #[test]
    fn cavity_equals_the_product_over_the_other_neighbours(
        phi in proptest::collection::vec(0.1f32..1.0, 6),
        messages in proptest::collection::vec(distribution(6), 1..12),
        skip in 0usize..12,
    ) {
        let skip = skip % messages.len();
        let h = cavity(&phi, &messages, skip);
        let mut expected: Vec<f64> = phi.iter().map(|&p| p as f64).collect();
        for (_, m) in messages.iter().enumerate().filter(|&(k, _)| k != skip) {
            for (e, &p) in expected.iter_mut().zip(m.as_slice()) {
                *e *= p as f64;
            }
        }
        let hs: f64 = h.iter().map(|&x| x as f64).sum();
        let es: f64 = expected.iter().sum();
        prop_assume!(es > 1e-30);
        for (a, e) in h.iter().zip(&expected) {
            prop_assert!((*a as f64 / hs - e / es).abs() < 1e-4, "{} vs {}", a, e);
        }
    }

    /// 200 sharply peaked messages (each puts 0.9 to 0.99 on one state) multiply into a
    /// belief without underflow: the state most of them favour wins, and the product is
    /// never mistaken for the all-zero (degenerate) case.
    #[test]
    fn two_hundred_peaked_messages_multiply_without_underflow(
        peaks in proptest::collection::vec((0usize..4, 0.9f32..0.99), 200),
    ) {
        let messages: Vec<Distribution> = peaks
            .iter()
            .map(|&(at, mass)| {
                let mut w = vec![(1.0 - mass) / 3.0; 4];
                w[at] = mass;
                Distribution::from_weights(w, None).expect("positive weights").0
            })
            .collect();
        let (b, how) = belief(&[1.0; 4], &messages, None);
        prop_assert_eq!(how, Normalisation::Normal);
        // Log-space reference.
        let mut log = [0.0f64; 4];
        for m in &messages {
            for (l, &p) in log.iter_mut().zip(m.as_slice()) {
                *l += (p as f64).ln();
            }
        }
        let best = (0..4).fold(0, |b, i| if log[i] > log[b] { i } else { b });
        // The winner in log space wins in the belief (up to f32 rounding on near ties), and
        // a runner-up within a factor e^-5 keeps its relative weight.
        prop_assert!(b.get(best) >= b.get(b.argmax()) * 0.999);
        for i in 0..4 {
            let ratio = (log[i] - log[best]).exp();
            if ratio > (-5.0f64).exp() {
                let got = b.get(i) as f64 / b.get(best) as f64;
                prop_assert!((got - ratio).abs() < 1e-3 * ratio.max(1e-3), "{} vs {}", got, ratio);
            }
        }
        prop_assert!((sum(&b) - 1.0).abs() < 1e-5);
        let h = cavity(&[1.0; 4], &messages, 7);
        prop_assert!(h.iter().any(|&x| x > 0.0), "the cavity product underflowed");
    }
}
