//! The sum-product updates of MRBP: the belief (paper Eq. 1) and the advice message (Eq. 2).

#[cfg(test)]
use crate::SparseKernel;
use crate::{
    combine_largest, largest, normalise_in_place, Compatibility, Distribution, Normalisation,
};

/// Multiplies `acc` by `factor` element by element and rescales so that the largest entry is
/// one. Returns false when the product is zero everywhere.
///
/// Rescaling after every factor keeps products of hundreds of peaked messages inside the
/// range of `f32`; entries that fall below `f32::MIN_POSITIVE` relative to the largest one
/// carry no weight that could ever matter after normalisation.
pub fn multiply_rescaled(acc: &mut [f32], factor: &[f32]) -> bool {
    assert_eq!(
        acc.len(),
        factor.len(),
        "factors must range over the same states"
    );
    let max = combine_largest(acc, factor, |a, f| a * f);
    if max <= 0.0 {
        return false;
    }
    if !(0.5..=2.0).contains(&max) {
        let inv = 1.0 / max;
        for a in acc.iter_mut() {
            *a *= inv;
        }
    }
    true
}

/// The belief `b(x) = Z phi(x) prod_j m_j(x)` (Eq. 1).
///
/// A product that is zero everywhere becomes uniform over `allowed` and is reported as
/// [`Normalisation::Degenerate`].
pub fn belief<'a>(
    local_evidence: &[f32],
    messages: impl IntoIterator<Item = &'a Distribution>,
    allowed: Option<&[bool]>,
) -> (Distribution, Normalisation) {
    let (mut acc, mut alive) = rescaled(local_evidence);
    for m in messages {
        if !alive {
            break;
        }
        alive = multiply_rescaled(&mut acc, m.as_slice());
    }
    if !alive {
        acc.fill(0.0);
    }
    let how = normalise_in_place(&mut acc, allowed);
    (Distribution::from_normalised(acc), how)
}

/// The cavity product `h(x) = phi(x) prod_{k != skip} m_k(x)` that a sender folds into its
/// advice to neighbour `skip` (Eq. 2), computed directly rather than by dividing the belief,
/// so that a message with zeros never poisons the result. Unnormalised: only its shape
/// matters, and its largest entry is kept between 0.5 and 2 (or it is all zeros).
pub fn cavity<'a>(
    local_evidence: &[f32],
    messages: impl IntoIterator<Item = &'a Distribution>,
    skip: usize,
) -> Vec<f32> {
    let (mut acc, mut alive) = rescaled(local_evidence);
    for (k, m) in messages.into_iter().enumerate() {
        if k == skip {
            continue;
        }
        if !alive {
            break;
        }
        alive = multiply_rescaled(&mut acc, m.as_slice());
    }
    if !alive {
        acc.fill(0.0);
    }
    acc
}

/// The advice message `m(x_i) = Z sum_{x_j} h(x_j) psi(x_j, x_i)` (Eq. 2) from a cavity
/// product `h` over the sender's states, normalised. A message that is zero everywhere
/// becomes uniform over `allowed` and is reported as degenerate.
pub fn advice<K: Compatibility + ?Sized>(
    cavity: &[f32],
    kernel: &K,
    allowed: Option<&[bool]>,
) -> (Distribution, Normalisation) {
    let mut out = vec![0.0f32; kernel.columns()];
    kernel.accumulate_transposed(cavity, &mut out);
    let how = normalise_in_place(&mut out, allowed);
    (Distribution::from_normalised(out), how)
}

/// How Eq. 2 folds the sender's states into a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Inference {
    /// The paper's sum over the sender's states: marginals (sum-product).
    #[default]
    SumProduct,
    /// The largest term instead of the sum: max-marginals (max-product).
    MaxProduct,
}

/// [`advice`], or its max-product form (the same message with the maximum over the sender's
/// states in place of the sum).
pub fn advice_by<K: Compatibility + ?Sized>(
    inference: Inference,
    cavity: &[f32],
    kernel: &K,
    allowed: Option<&[bool]>,
) -> (Distribution, Normalisation) {
    match inference {
        Inference::SumProduct => advice(cavity, kernel, allowed),
        Inference::MaxProduct => {
            let mut out = vec![0.0f32; kernel.columns()];
            kernel.maximise_transposed(cavity, &mut out);
            let how = normalise_in_place(&mut out, allowed);
            (Distribution::from_normalised(out), how)
        }
    }
}

/// A copy of a non-negative vector rescaled so its largest entry is one, and false with it if
/// the vector is all zeros (then the copy is unscaled).
fn rescaled(values: &[f32]) -> (Vec<f32>, bool) {
    let max = largest(values);
    if max <= 0.0 {
        return (values.to_vec(), false);
    }
    let inv = 1.0 / max;
    (values.iter().map(|&v| v * inv).collect(), true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(w: &[f32]) -> Distribution {
        Distribution::from_weights(w.to_vec(), None).unwrap().0
    }

    #[test]
    fn belief_is_the_normalised_product() {
        let (b, how) = belief(
            &[1.0, 1.0, 2.0],
            [&dist(&[1.0, 1.0, 0.0]), &dist(&[1.0, 3.0, 1.0])],
            None,
        );
        assert_eq!(how, Normalisation::Normal);
        assert!((b.get(0) - 0.25).abs() < 1e-6 && (b.get(1) - 0.75).abs() < 1e-6);
    }

    #[test]
    fn contradicting_messages_give_a_degenerate_uniform_belief() {
        let (b, how) = belief(&[1.0, 1.0], [&dist(&[1.0, 0.0]), &dist(&[0.0, 1.0])], None);
        assert_eq!(how, Normalisation::Degenerate);
        assert_eq!(b.as_slice(), &[0.5, 0.5]);
    }

    #[test]
    fn cavity_leaves_out_exactly_the_skipped_message() {
        let ms = [dist(&[1.0, 0.0]), dist(&[1.0, 1.0])];
        let h = cavity(&[1.0, 1.0], &ms, 0);
        assert_eq!(h[0], h[1], "the vetoing message 0 must be left out");
        let h = cavity(&[1.0, 1.0], &ms, 1);
        assert_eq!(h[1], 0.0, "message 0 must be kept when 1 is skipped");
    }

    #[test]
    fn advice_sums_the_kernel_rows_weighted_by_the_cavity() {
        let k = SparseKernel::from_rows(2, vec![vec![(1, 1.0)], vec![(0, 1.0)]]).unwrap();
        let (m, _) = advice(&[1.0, 0.0], &k, None);
        assert_eq!(m.as_slice(), &[0.0, 1.0]);
    }

    #[test]
    fn max_product_advice_takes_the_largest_term_not_the_sum() {
        // Row 0: columns 0 and 1; row 1: column 1 and a uniform part of 0.3 on each of 3.
        let kernel =
            crate::SparseKernel::from_rows(3, vec![vec![(0, 1.0), (1, 0.5)], vec![(1, 1.0)]])
                .unwrap()
                .with_uniform_parts([(1, 0.9)])
                .unwrap();
        let h = [1.0, 0.8];
        // psi(1, x) = explicit + 0.3: terms for column 0: 1.0 and 0.24; column 1: 0.5 and
        // 1.04; column 2: 0 and 0.24.
        let (max, how) = advice_by(Inference::MaxProduct, &h, &kernel, None);
        assert_eq!(how, Normalisation::Normal);
        let expected = [1.0f32, 1.04, 0.24];
        let total: f32 = expected.iter().sum();
        for (got, want) in max.as_slice().iter().zip(expected) {
            assert!((got - want / total).abs() < 1e-6, "{:?}", max.as_slice());
        }
        let (sum, _) = advice_by(Inference::SumProduct, &h, &kernel, None);
        assert_eq!(sum, advice(&h, &kernel, None).0);
        assert_ne!(sum, max);
        // The compact kernel gives the same maxima within its quantisation.
        let plain = crate::SparseKernel::from_rows(
            3,
            vec![vec![(0, 1.0), (1, 0.5)], vec![(1, 1.0), (2, 0.25)]],
        )
        .unwrap();
        let compact = crate::CompactKernel::new(&plain);
        let (a, _) = advice_by(Inference::MaxProduct, &h, &plain, None);
        let (b, _) = advice_by(Inference::MaxProduct, &h, &compact, None);
        for (x, y) in a.as_slice().iter().zip(b.as_slice()) {
            assert!(
                (x - y).abs() < 1e-3,
                "{:?} vs {:?}",
                a.as_slice(),
                b.as_slice()
            );
        }
    }
}
