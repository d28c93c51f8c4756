//! Exact marginals of a small [`PairwiseMrf`] by enumerating every joint state: the ground
//! truth that tests hold loopy BP against.

use thiserror::Error;

use crate::{Distribution, PairwiseMrf};

/// The default cap on joint states for [`exact_marginals`]: about a second of work.
pub const EXACT_STATE_LIMIT: u64 = 1 << 22;

/// Exact marginals could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExactError {
    /// Enumeration would visit more joint states than allowed.
    #[error("the model has {states} joint states, more than the limit of {limit} for enumeration")]
    TooManyStates {
        /// The joint states of the model (saturated at `u64::MAX`).
        states: u64,
        /// The limit asked for.
        limit: u64,
    },
    /// Every joint state has probability zero.
    #[error("every joint state has probability zero: the model has no distribution")]
    ZeroPartition,
}

/// The marginal of every variable, computed in `f64` over all joint states, refusing
/// models with more than `limit` joint states.
pub fn exact_marginals(mrf: &PairwiseMrf, limit: u64) -> Result<Vec<Distribution>, ExactError> {
    let states = mrf
        .cardinalities()
        .iter()
        .try_fold(1u64, |acc, &c| acc.checked_mul(c as u64))
        .unwrap_or(u64::MAX);
    if states > limit {
        return Err(ExactError::TooManyStates { states, limit });
    }
    let mut sums: Vec<Vec<f64>> = mrf.cardinalities().iter().map(|&c| vec![0.0; c]).collect();
    let mut x = vec![0usize; mrf.variables()];
    let mut total = 0.0f64;
    loop {
        let p = weight(mrf, &x);
        if p > 0.0 {
            total += p;
            for (v, &xv) in x.iter().enumerate() {
                sums[v][xv] += p;
            }
        }
        if !advance(&mut x, mrf.cardinalities()) {
            break;
        }
    }
    if total <= 0.0 {
        return Err(ExactError::ZeroPartition);
    }
    Ok(sums
        .into_iter()
        .map(|s| {
            let p: Vec<f32> = s.iter().map(|&w| (w / total) as f32).collect();
            // Rounding each of a normalised f64 vector's entries to f32 keeps it normalised
            // to within f32 precision.
            Distribution::from_normalised(p)
        })
        .collect())
}

/// The unnormalised probability of joint state `x`.
fn weight(mrf: &PairwiseMrf, x: &[usize]) -> f64 {
    let mut p = 1.0f64;
    for (v, &xv) in x.iter().enumerate() {
        p *= mrf.unary(v)[xv] as f64;
    }
    for e in mrf.edges() {
        p *= e.value(x[e.a], x[e.b]) as f64;
    }
    p
}

/// Steps `x` to the next joint state (the last variable fastest); false after the last one.
fn advance(x: &mut [usize], cardinalities: &[usize]) -> bool {
    for (xv, &c) in x.iter_mut().zip(cardinalities).rev() {
        *xv += 1;
        if *xv < c {
            return true;
        }
        *xv = 0;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MrfBuilder;

    #[test]
    fn a_loop_of_three_is_exact() {
        // Three binary variables that must all differ from each other pairwise cannot;
        // with soft "differ" factors the marginals stay uniform by symmetry.
        let mut b = MrfBuilder::new(vec![2, 2, 2]).unwrap();
        for (i, j) in [(0, 1), (1, 2), (0, 2)] {
            b.add_pairwise(i, j, &[1.0, 2.0, 2.0, 1.0]).unwrap();
        }
        b.add_unary(0, &[3.0, 1.0]).unwrap();
        let m = exact_marginals(&b.build().unwrap(), EXACT_STATE_LIMIT).unwrap();
        // Joint weights: enumerate by hand. x0 = 0 carries 3, x0 = 1 carries 1.
        // Pair products for (x1, x2) given x0 = 0: (0,0): 1*1*1, (0,1): 1*2*2 = 4,
        // (1,0): 2*2*1 = 4, (1,1): 2*1*2 = 4; sum 13. Same for x0 = 1 by symmetry.
        assert!((m[0].get(0) - 0.75).abs() < 1e-6);
        // P(x1 = 0) = (3 * 5 + 1 * 8) / (4 * 13): (x1 = 0 | x0 = 1) gives 4 + 4.
        assert!((m[1].get(0) - 23.0 / 52.0).abs() < 1e-6);
    }

    #[test]
    fn too_many_states_are_refused_with_the_count() {
        let mrf = MrfBuilder::new(vec![10; 7]).unwrap().build().unwrap();
        assert_eq!(
            exact_marginals(&mrf, 1000),
            Err(ExactError::TooManyStates {
                states: 10_000_000,
                limit: 1000
            })
        );
    }

    #[test]
    fn an_all_zero_factor_has_no_distribution() {
        let mut b = MrfBuilder::new(vec![2]).unwrap();
        b.add_unary(0, &[0.0, 0.0]).unwrap();
        assert_eq!(
            exact_marginals(&b.build().unwrap(), 10),
            Err(ExactError::ZeroPartition)
        );
    }
}
