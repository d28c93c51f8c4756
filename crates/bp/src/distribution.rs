//! Normalised probability vectors over a finite set of states.

use std::sync::OnceLock;

use thiserror::Error;

/// What happened when a vector of weights was normalised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[must_use]
pub enum Normalisation {
    /// The weights had positive mass and were scaled to sum to one.
    Normal,
    /// Every weight was zero (or underflowed): the result is uniform over the allowed states.
    /// MRBP counts these as degenerate updates.
    Degenerate,
}

/// A weight vector could not become a distribution.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DistributionError {
    /// A distribution over no states is meaningless.
    #[error("a distribution needs at least one state")]
    Empty,
    /// A weight was NaN, infinite or negative.
    #[error("weight {index} is {value}, not a finite non-negative number")]
    BadWeight {
        /// Index of the offending weight.
        index: usize,
        /// The offending value.
        value: f32,
    },
    /// Two vectors that must range over the same states do not.
    #[error("length mismatch: {left} states against {right}")]
    LengthMismatch {
        /// States of the left operand.
        left: usize,
        /// States of the right operand.
        right: usize,
    },
}

/// A probability distribution over `len()` states: finite, non-negative, summing to one.
///
/// The invariant is established by every constructor, so a `Distribution` handed to a
/// function is always usable as is.
///
/// A distribution may also know its *support*: the states outside which every probability
/// is zero (one decoded from a sparse message does). Work that only touches the states
/// with mass, such as occupancy from a neighbour's peaked belief, then costs the support,
/// not the number of states. One built from its support alone
/// ([`from_sparse_normalised`](Self::from_sparse_normalised)) stores only that, and lays its
/// probabilities out by state the first time something asks for them all
/// ([`as_slice`](Self::as_slice)): a robot that keeps a hundred neighbours' peaked beliefs
/// keeps a hundred short lists, not a hundred vectors over every location. Equality
/// compares the probabilities only.
#[derive(Debug, Clone)]
pub struct Distribution {
    len: usize,
    /// The probabilities by state: set at construction, or laid out from `sparse` on first
    /// use.
    dense: OnceLock<Vec<f32>>,
    /// Ascending states outside which every probability is zero, and theirs; `None`: not
    /// known.
    sparse: Option<Sparse>,
}

#[derive(Debug, Clone)]
struct Sparse {
    support: Box<[u32]>,
    values: Box<[f32]>,
}

impl PartialEq for Distribution {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && (0..self.len).all(|i| self.get(i) == other.get(i))
    }
}

impl Distribution {
    fn dense(p: Vec<f32>) -> Self {
        Self {
            len: p.len(),
            dense: OnceLock::from(p),
            sparse: None,
        }
    }

    /// The probabilities by state, laid out from the support if not yet.
    fn probabilities(&self) -> &[f32] {
        self.dense.get_or_init(|| {
            let mut p = Vec::new();
            self.scatter_into(&mut p);
            p
        })
    }

    /// The probabilities by state in `out` (resized to [`len`](Self::len)), from the support.
    fn scatter_into(&self, out: &mut Vec<f32>) {
        out.clear();
        out.resize(self.len, 0.0);
        if let Some(s) = &self.sparse {
            for (&i, &v) in s.support.iter().zip(s.values.iter()) {
                out[i as usize] = v;
            }
        }
    }

    /// The probabilities by state: [`as_slice`](Self::as_slice) when they are laid out, else
    /// laid out in `scratch` for the caller, leaving the distribution as short as it was.
    pub fn as_slice_in<'a>(&'a self, scratch: &'a mut Vec<f32>) -> &'a [f32] {
        match self.dense.get() {
            Some(p) => p,
            None => {
                self.scatter_into(scratch);
                scratch
            }
        }
    }

    /// The uniform distribution over `states` states.
    ///
    /// # Panics
    /// If `states` is zero (a programming error, not an input error).
    pub fn uniform(states: usize) -> Self {
        assert!(states > 0, "a distribution needs at least one state");
        Self::dense(vec![1.0 / states as f32; states])
    }

    /// The uniform distribution over the states where `allowed` is true (all states if none is).
    pub fn uniform_over(allowed: &[bool]) -> Self {
        let mut p = vec![0.0; allowed.len()];
        fill_uniform(&mut p, Some(allowed));
        Self::dense(p)
    }

    /// Normalises `weights` into a distribution. All-zero weights become uniform over the
    /// `allowed` states (or all states) and are reported as [`Normalisation::Degenerate`].
    pub fn from_weights(
        mut weights: Vec<f32>,
        allowed: Option<&[bool]>,
    ) -> Result<(Self, Normalisation), DistributionError> {
        if weights.is_empty() {
            return Err(DistributionError::Empty);
        }
        if let Some((index, &value)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w >= 0.0))
        {
            return Err(DistributionError::BadWeight { index, value });
        }
        if let Some(mask) = allowed {
            if mask.len() != weights.len() {
                return Err(DistributionError::LengthMismatch {
                    left: weights.len(),
                    right: mask.len(),
                });
            }
        }
        let how = normalise_in_place(&mut weights, allowed);
        Ok((Self::dense(weights), how))
    }

    /// Wraps weights that the caller has already normalised with [`normalise_in_place`].
    ///
    /// Checked in debug builds only: this is the hot path of message passing.
    pub fn from_normalised(p: Vec<f32>) -> Self {
        debug_assert!(!p.is_empty());
        debug_assert!(p.iter().all(|w| w.is_finite() && *w >= 0.0));
        debug_assert!((p.iter().map(|&w| w as f64).sum::<f64>() - 1.0).abs() < 1e-3);
        Self::dense(p)
    }

    /// Wraps normalised weights that are zero outside `support` (ascending states below
    /// `p.len()`), and keeps the support. Checked in debug builds only, as
    /// [`from_normalised`](Self::from_normalised).
    pub fn from_normalised_sparse(p: Vec<f32>, support: Vec<u32>) -> Self {
        debug_assert!(support.windows(2).all(|w| w[0] < w[1]));
        debug_assert!(support.last().is_none_or(|&s| (s as usize) < p.len()));
        debug_assert!({
            let mut inside = vec![false; p.len()];
            support.iter().for_each(|&s| inside[s as usize] = true);
            p.iter().zip(&inside).all(|(&w, &i)| i || w == 0.0)
        });
        let values = support.iter().map(|&i| p[i as usize]).collect();
        let mut d = Self::from_normalised(p);
        d.sparse = Some(Sparse {
            support: support.into_boxed_slice(),
            values,
        });
        d
    }

    /// A distribution over `len` states that is `values[k]` at state `support[k]` and zero
    /// elsewhere, stored as that alone. The support ascends below `len`, the values are
    /// normalised (checked in debug builds only, as
    /// [`from_normalised`](Self::from_normalised)).
    pub fn from_sparse_normalised(len: usize, support: Vec<u32>, values: Vec<f32>) -> Self {
        debug_assert!(len > 0 && support.len() == values.len());
        debug_assert!(support.windows(2).all(|w| w[0] < w[1]));
        debug_assert!(support.last().is_none_or(|&s| (s as usize) < len));
        debug_assert!(values.iter().all(|w| w.is_finite() && *w >= 0.0));
        debug_assert!((values.iter().map(|&w| w as f64).sum::<f64>() - 1.0).abs() < 1e-3);
        Self {
            len,
            dense: OnceLock::new(),
            sparse: Some(Sparse {
                support: support.into_boxed_slice(),
                values: values.into_boxed_slice(),
            }),
        }
    }

    /// The states outside which every probability is zero, ascending, when known.
    pub fn support(&self) -> Option<&[u32]> {
        self.sparse.as_ref().map(|s| &*s.support)
    }

    /// The support and the probabilities there, when the support is known.
    pub fn sparse_entries(&self) -> Option<(&[u32], &[f32])> {
        self.sparse.as_ref().map(|s| (&*s.support, &*s.values))
    }

    /// Whether both are kept as their supports (see [`sparse_entries`](Self::sparse_entries))
    /// and these are the same, value for value and bit for bit: then whatever is computed from
    /// one, the other gives too. False when either is not kept sparse, whatever its values.
    pub fn same_support_and_values(&self, other: &Distribution) -> bool {
        match (self.sparse_entries(), other.sparse_entries()) {
            (Some((s, v)), Some((t, w))) => {
                self.len == other.len
                    && s == t
                    && v.iter()
                        .map(|x| x.to_bits())
                        .eq(w.iter().map(|x| x.to_bits()))
            }
            _ => false,
        }
    }

    /// The probabilities by state if they are laid out already (always, unless the
    /// distribution was built from its support alone and nobody has asked for them).
    pub fn laid_out(&self) -> Option<&[f32]> {
        self.dense.get().map(Vec::as_slice)
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a distribution has at least one state.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The probabilities, indexed by state.
    pub fn as_slice(&self) -> &[f32] {
        self.probabilities()
    }

    /// Gives the vector back.
    pub fn into_vec(self) -> Vec<f32> {
        self.probabilities();
        self.dense.into_inner().unwrap_or_default()
    }

    /// Probability of one state.
    pub fn get(&self, state: usize) -> f32 {
        match (self.dense.get(), &self.sparse) {
            (None, Some(s)) => s
                .support
                .binary_search(&(state as u32))
                .map_or(0.0, |k| s.values[k]),
            _ => self.probabilities()[state],
        }
    }

    /// The most probable state; ties go to the lowest index, so the answer is deterministic.
    pub fn argmax(&self) -> usize {
        if let (None, Some(s)) = (self.dense.get(), &self.sparse) {
            // Some state of the support has mass, and the support ascends: the first of the
            // largest is the lowest-indexed one.
            let mut best = 0;
            for (k, &w) in s.values.iter().enumerate() {
                if w > s.values[best] {
                    best = k;
                }
            }
            return s.support.get(best).map_or(0, |&i| i as usize);
        }
        // The largest value first, then the first state that holds it: the first strictly
        // greater, as one scan would find, in two scans the vector unit runs.
        let p = self.probabilities();
        first_index_of(p, largest(p)).unwrap_or(0)
    }

    /// Shannon entropy in nats.
    pub fn entropy(&self) -> f64 {
        self.probabilities()
            .iter()
            .filter(|&&w| w > 0.0)
            .map(|&w| {
                let w = w as f64;
                -w * w.ln()
            })
            .sum()
    }

    /// Kullback-Leibler divergence `KL(self || other)` in nats; infinite where `other` rules
    /// out a state that `self` allows.
    pub fn kl_divergence(&self, other: &Distribution) -> Result<f64, DistributionError> {
        if self.len() != other.len() {
            return Err(DistributionError::LengthMismatch {
                left: self.len(),
                right: other.len(),
            });
        }
        let mut kl = 0.0;
        for (&p, &q) in self.probabilities().iter().zip(other.probabilities()) {
            if p > 0.0 {
                if q <= 0.0 {
                    return Ok(f64::INFINITY);
                }
                kl += p as f64 * (p as f64 / q as f64).ln();
            }
        }
        Ok(kl.max(0.0))
    }

    /// Largest absolute difference between two distributions (the residual of loopy BP).
    pub fn max_abs_diff(&self, other: &Distribution) -> f32 {
        self.probabilities()
            .iter()
            .zip(other.probabilities())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max)
    }

    /// Mixes with the uniform distribution: `(1 - eps) p + eps / n`.
    ///
    /// MRBP applies this to every received advice message so that two neighbours whose advice
    /// does not overlap cannot veto every state between them.
    pub fn mix_uniform(&mut self, eps: f32) {
        // Every state gets mass: the support is all of them.
        self.probabilities();
        self.sparse = None;
        let floor = eps / self.len as f32;
        if let Some(p) = self.dense.get_mut() {
            for w in p {
                *w = (1.0 - eps) * *w + floor;
            }
        }
    }
}

/// Scales `weights` to sum to one. All-zero weights (including weights that are zero outside
/// `allowed`) become uniform over `allowed` and the result is [`Normalisation::Degenerate`].
///
/// The weights must be finite and non-negative.
pub fn normalise_in_place(weights: &mut [f32], allowed: Option<&[bool]>) -> Normalisation {
    let sum = sum_f64(weights);
    if sum > 0.0 && sum.is_finite() {
        let inv = 1.0 / sum;
        if inv <= f64::from(f32::MAX) {
            let inv = inv as f32;
            for w in weights.iter_mut() {
                *w *= inv;
            }
        } else {
            // A sum of subnormals: its inverse does not fit an f32 (the fuzzer found one).
            for w in weights.iter_mut() {
                *w = (f64::from(*w) * inv) as f32;
            }
        }
        Normalisation::Normal
    } else {
        fill_uniform(weights, allowed);
        Normalisation::Degenerate
    }
}

/// The largest of `values`, or 0 when none is positive: `values.iter().fold(0.0, f32::max)`
/// for values that are not NaN, in 32 running maxima side by side (eight SSE registers of
/// four): the loop is bound by loads, not by the latency of one comparison after another, and
/// a comparison, not `f32::max` (whose care for NaN keeps the compiler from vectorising).
pub fn largest(values: &[f32]) -> f32 {
    let mut lanes = [0.0f32; 32];
    let chunks = values.chunks_exact(32);
    let rest = chunks.remainder().iter().fold(0.0, |m, &w| larger(m, w));
    for chunk in chunks {
        for (lane, &w) in lanes.iter_mut().zip(chunk) {
            *lane = larger(*lane, w);
        }
    }
    lanes.into_iter().fold(rest, larger)
}

/// The larger of two values that are not NaN, by one comparison (see [`largest`]).
#[inline(always)]
fn larger(a: f32, b: f32) -> f32 {
    if b > a {
        b
    } else {
        a
    }
}

/// Sets every `values[i]` to `combine(values[i], others[i])` and returns the largest result,
/// as [`largest`] would after, in the same pass: a product of factors rescaled as it goes
/// reads each vector once, not twice.
pub fn combine_largest(
    values: &mut [f32],
    others: &[f32],
    combine: impl Fn(f32, f32) -> f32,
) -> f32 {
    assert_eq!(values.len(), others.len(), "vectors of the same states");
    let mut lanes = [0.0f32; 32];
    let mut chunks = values.chunks_exact_mut(32);
    let mut other_chunks = others.chunks_exact(32);
    for (chunk, other) in chunks.by_ref().zip(other_chunks.by_ref()) {
        for ((lane, v), &o) in lanes.iter_mut().zip(chunk).zip(other) {
            *v = combine(*v, o);
            *lane = larger(*lane, *v);
        }
    }
    let mut rest = 0.0f32;
    for (v, &o) in chunks
        .into_remainder()
        .iter_mut()
        .zip(other_chunks.remainder())
    {
        *v = combine(*v, o);
        rest = larger(rest, *v);
    }
    lanes.into_iter().fold(rest, larger)
}

/// The first index holding `value`, found a block of 32 at a time (a comparison of the block
/// the vector unit runs, then the position within the one block that holds it).
fn first_index_of(values: &[f32], value: f32) -> Option<usize> {
    let mut chunks = values.chunks_exact(32);
    for (k, chunk) in chunks.by_ref().enumerate() {
        if chunk.iter().fold(false, |hit, &w| hit | (w == value)) {
            return chunk.iter().position(|&w| w == value).map(|i| k * 32 + i);
        }
    }
    let start = values.len() - chunks.remainder().len();
    (chunks.remainder().iter())
        .position(|&w| w == value)
        .map(|i| start + i)
}

/// The sum in f64, which keeps it exact enough for vectors of 10^5 states and more. Eight
/// partial sums, not one: a single running sum waits on the latency of every addition in
/// turn, eight fill the vector unit.
fn sum_f64(weights: &[f32]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let chunks = weights.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().map(|&w| f64::from(w)).sum();
    for chunk in chunks {
        for (lane, &w) in lanes.iter_mut().zip(chunk) {
            *lane += f64::from(w);
        }
    }
    lanes.iter().sum::<f64>() + rest
}

fn fill_uniform(weights: &mut [f32], allowed: Option<&[bool]>) {
    let count = allowed.map_or(weights.len(), |m| m.iter().filter(|&&a| a).count());
    match allowed {
        Some(mask) if count > 0 => {
            let u = 1.0 / count as f32;
            for (w, &a) in weights.iter_mut().zip(mask) {
                *w = if a { u } else { 0.0 };
            }
        }
        _ => {
            let u = 1.0 / weights.len() as f32;
            weights.fill(u);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subnormal_weights_normalise_to_a_distribution() {
        let mut w = vec![1e-45f32, 2e-45, 0.0];
        assert_eq!(normalise_in_place(&mut w, None), Normalisation::Normal);
        assert!(w.iter().all(|p| p.is_finite()), "{w:?}");
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-3, "{w:?}");
    }

    #[test]
    fn all_zero_weights_become_uniform_over_allowed_states_and_are_degenerate() {
        let (d, how) =
            Distribution::from_weights(vec![0.0; 4], Some(&[true, false, true, false])).unwrap();
        assert_eq!(how, Normalisation::Degenerate);
        assert_eq!(d.as_slice(), &[0.5, 0.0, 0.5, 0.0]);
    }

    #[test]
    fn nan_weight_is_rejected_with_its_index() {
        let err = Distribution::from_weights(vec![1.0, f32::NAN], None).unwrap_err();
        assert!(matches!(err, DistributionError::BadWeight { index: 1, .. }));
    }

    #[test]
    fn one_kept_as_its_support_reads_as_its_laid_out_twin() {
        let dense = Distribution::from_normalised(vec![0.0, 0.25, 0.0, 0.5, 0.25, 0.0]);
        let sparse = Distribution::from_sparse_normalised(6, vec![1, 3, 4], vec![0.25, 0.5, 0.25]);
        assert!(sparse.laid_out().is_none(), "nothing laid out until asked");
        assert_eq!(sparse.len(), 6);
        assert_eq!(sparse.support(), Some(&[1u32, 3, 4][..]));
        for i in 0..6 {
            assert_eq!(sparse.get(i), dense.get(i));
        }
        assert_eq!(sparse.argmax(), 3);
        assert!(
            sparse.laid_out().is_none(),
            "get and argmax read the support"
        );
        assert_eq!(sparse, dense);
        assert_eq!(sparse.as_slice(), dense.as_slice());
        assert!((sparse.entropy() - dense.entropy()).abs() < 1e-12);
        let (mut a, mut b) = (sparse.clone(), dense.clone());
        a.mix_uniform(0.1);
        b.mix_uniform(0.1);
        assert_eq!(a.as_slice(), b.as_slice());
        assert!(a.support().is_none());
        assert_eq!(sparse.into_vec(), dense.into_vec());
        let tie = Distribution::from_sparse_normalised(4, vec![1, 2], vec![0.5, 0.5]);
        assert_eq!(tie.argmax(), 1);
    }

    #[test]
    fn argmax_breaks_ties_toward_the_lowest_index() {
        let (d, _) = Distribution::from_weights(vec![1.0, 3.0, 3.0], None).unwrap();
        assert_eq!(d.argmax(), 1);
    }

    #[test]
    fn argmax_is_the_first_strictly_greater_of_one_scan_at_every_length() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for len in (1..70).chain([1000, 4097]) {
            // Few distinct values, so that the largest is often tied.
            let w: Vec<f32> = (0..len).map(|_| rng.random_range(0..4) as f32).collect();
            let (d, _) = Distribution::from_weights(w, None).unwrap();
            let p = d.as_slice();
            let mut first = 0;
            for (i, &x) in p.iter().enumerate() {
                if x > p[first] {
                    first = i;
                }
            }
            assert_eq!(d.argmax(), first, "length {len}");
        }
    }

    #[test]
    fn largest_is_the_running_maximum_at_every_length() {
        for len in 0..70 {
            let w: Vec<f32> = (0..len).map(|i| ((i * 37) % 23) as f32 * 0.5).collect();
            assert_eq!(
                largest(&w),
                w.iter().copied().fold(0.0, f32::max),
                "length {len}"
            );
        }
        assert_eq!(largest(&[0.0; 40]), 0.0);
    }

    #[test]
    fn combine_largest_writes_each_combination_and_returns_their_maximum() {
        for len in 0..70 {
            let a: Vec<f32> = (0..len).map(|i| ((i * 37) % 23) as f32 * 0.5).collect();
            let b: Vec<f32> = (0..len).map(|i| ((i * 11) % 7) as f32 * 0.25).collect();
            let mut combined = a.clone();
            let max = combine_largest(&mut combined, &b, |x, y| x * y);
            let expected: Vec<f32> = a.iter().zip(&b).map(|(x, y)| x * y).collect();
            assert_eq!(combined, expected, "length {len}");
            assert_eq!(max, largest(&expected), "length {len}");
        }
    }

    #[test]
    fn the_lane_sum_agrees_with_one_running_sum() {
        let w: Vec<f32> = (0..100_003)
            .map(|i| ((i * 7919) % 1000) as f32 * 1e-3)
            .collect();
        let running: f64 = w.iter().map(|&x| f64::from(x)).sum();
        assert!((sum_f64(&w) - running).abs() <= 1e-12 * running);
        assert_eq!(sum_f64(&[]), 0.0);
        assert_eq!(sum_f64(&[0.5, 0.25]), 0.75);
    }

    #[test]
    fn entropy_of_uniform_is_ln_n_and_kl_to_itself_is_zero() {
        let u = Distribution::uniform(8);
        assert!((u.entropy() - (8f64).ln()).abs() < 1e-6);
        assert!(u.kl_divergence(&u).unwrap().abs() < 1e-9);
    }

    #[test]
    fn kl_is_infinite_where_the_other_rules_out_a_state() {
        let (p, _) = Distribution::from_weights(vec![0.5, 0.5], None).unwrap();
        let (q, _) = Distribution::from_weights(vec![1.0, 0.0], None).unwrap();
        assert_eq!(p.kl_divergence(&q).unwrap(), f64::INFINITY);
    }

    #[test]
    fn mixing_with_uniform_keeps_the_sum_at_one() {
        let (mut d, _) = Distribution::from_weights(vec![1.0, 0.0, 0.0, 0.0], None).unwrap();
        d.mix_uniform(0.1);
        let s: f32 = d.as_slice().iter().sum();
        assert!((s - 1.0).abs() < 1e-6);
        assert!(d.get(3) > 0.0);
    }
}
