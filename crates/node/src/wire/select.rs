//! Choosing which states of a distribution are worth sending, in one pass (a few for a
//! spread-out one).
//!
//! A datagram holds a few hundred entries while a distribution ranges over up to `10^5`
//! states, so the encoder must not sort, or even copy, every state. [`largest`] keeps the
//! `capacity` largest masses with a buffer of twice that size: states stream in index order
//! past a bar, and whenever the buffer fills, a partial selection keeps the best half and
//! raises the bar to the smallest mass kept. Blocks of states entirely below the bar are
//! skipped with one vectorisable comparison each. A distribution with more than twice
//! `capacity` sendable states is passed again from a bar guessed from a sample of its
//! states, so that the buffer seldom fills; when fewer than `capacity` states reach the
//! guess, from the floor.
//!
//! "Largest" is a total order: by decreasing mass, ties to the lower index, so the choice is
//! deterministic. It is the order of one integer, [`Candidate::rank_key`], so that selections
//! and sorts compare integers. A state whose mass would quantise to level 0 (below
//! `p_max / 131070`, see the sparse module) is never a candidate.

use super::sparse::LEVELS;

/// States examined together by the skip test.
const BLOCK: usize = 16;

/// One state that may be sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    /// The state.
    pub index: u32,
    /// Its probability.
    pub mass: f32,
}

/// The candidates of one distribution, in increasing index order, and its largest mass.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Selected {
    /// At most `capacity` candidates, the largest masses, by increasing index.
    pub candidates: Vec<Candidate>,
    /// The largest mass of the whole distribution (0 when every mass is 0).
    pub p_max: f32,
}

impl Candidate {
    /// A key that orders candidates best first: by decreasing mass, ties to the lower index.
    /// Masses are positive and finite, and the bits of such an `f32` grow with its value.
    pub fn rank_key(&self) -> u64 {
        (u64::from(u32::MAX - self.mass.to_bits()) << 32) | u64::from(self.index)
    }
}

/// The `capacity` largest sendable masses of `p` (finite and non-negative, as a
/// [`mrbp_bp::Distribution`] guarantees), by increasing index.
pub(crate) fn largest(p: &[f32], capacity: usize) -> Selected {
    // The wire numbers states with a `u32`; states beyond it cannot be named, so never sent.
    let p = &p[..p.len().min(u32::MAX as usize)];
    let p_max = mrbp_bp::largest(p);
    if p_max <= 0.0 || capacity == 0 {
        return Selected {
            candidates: Vec::new(),
            p_max,
        };
    }
    // Masses below half a quantisation level round to zero; the smallest positive `f32`
    // keeps zeros out when `p_max` is so small that the half level underflows.
    let floor = (p_max * (0.5 / LEVELS)).max(f32::from_bits(1));
    // Most distributions have few sendable states: one pass takes them in.
    if let Some(candidates) = at_least(p, capacity, floor, false) {
        return Selected { candidates, p_max };
    }
    // A belief spread over thousands of states lets in every one of them, and each
    // `capacity` more cost a prune; a bar guessed from a sample lets in few more than are
    // kept. When `capacity` states reach the guess, the answer's smallest mass does too, so
    // the states the guess left out are not in it; else the pass is made from the floor.
    let pass = |bar| at_least(p, capacity, bar, true).expect("a pass that may prune finishes");
    if let Some(guess) = sampled_bar(p, capacity, floor) {
        let candidates = pass(guess);
        if candidates.len() == capacity {
            return Selected { candidates, p_max };
        }
    }
    Selected {
        candidates: pass(floor),
        p_max,
    }
}

/// States sampled, one in this many, for the guess of a bar.
const SAMPLE_STRIDE: usize = 16;

/// A mass that about `2 capacity` states of `p` reach, guessed from every
/// [`SAMPLE_STRIDE`]-th state: `None` when too few sampled states reach `floor` for the
/// guess to be worth a pass.
fn sampled_bar(p: &[f32], capacity: usize, floor: f32) -> Option<f32> {
    let rank = (2 * capacity).div_ceil(SAMPLE_STRIDE);
    let mut sample: Vec<f32> = p
        .iter()
        .step_by(SAMPLE_STRIDE)
        .copied()
        .filter(|&w| w >= floor)
        .collect();
    if sample.len() <= rank {
        return None;
    }
    let (_, &mut guess, _) = sample.select_nth_unstable_by(rank - 1, |a, b| b.total_cmp(a));
    Some(guess)
}

/// The `capacity` best of the states of `p` whose mass reaches `bar`, by increasing index
/// (all of them when fewer reach it); `None`, unless `prunes`, when more than twice
/// `capacity` do (the first prune it would make).
fn at_least(p: &[f32], capacity: usize, mut bar: f32, prunes: bool) -> Option<Vec<Candidate>> {
    let full = capacity.saturating_mul(2).min(p.len());
    let mut candidates = Vec::with_capacity(full);
    let mut pruned = false;
    for (block, chunk) in p.chunks(BLOCK).enumerate() {
        if !chunk.iter().fold(false, |any, &w| any | (w >= bar)) {
            continue;
        }
        let base = block * BLOCK;
        for (offset, &mass) in chunk.iter().enumerate() {
            if mass < bar {
                continue;
            }
            // `p` was cut to `u32::MAX` states above, so the index fits.
            let index = (base + offset) as u32;
            candidates.push(Candidate { index, mass });
            if candidates.len() == full && full > capacity {
                if !prunes {
                    return None;
                }
                bar = prune(&mut candidates, capacity);
                pruned = true;
            }
        }
    }
    if candidates.len() > capacity {
        prune(&mut candidates, capacity);
        pruned = true;
    }
    if pruned {
        candidates.sort_unstable_by_key(|c| c.index);
    }
    Some(candidates)
}

/// Keeps the `capacity` best of `candidates` (more than `capacity`, `capacity > 0`) and
/// returns the bar a later state must reach to rank among them: later states have higher
/// indices, so a mass equal to the smallest one kept ranks after it and must be strictly
/// larger.
fn prune(candidates: &mut Vec<Candidate>, capacity: usize) -> f32 {
    candidates.select_nth_unstable_by_key(capacity - 1, Candidate::rank_key);
    candidates.truncate(capacity);
    // After the selection, position `capacity - 1` holds the worst candidate kept.
    let worst = candidates[capacity - 1].mass;
    next_up(worst)
}

/// The smallest `f32` above a positive finite `x` (`f32::next_up`, stable only since 1.86).
fn next_up(x: f32) -> f32 {
    f32::from_bits(x.to_bits() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference: every sendable state ranked, the first `capacity` kept.
    fn by_sorting(p: &[f32], capacity: usize) -> Vec<Candidate> {
        let p_max = p.iter().copied().fold(0.0f32, f32::max);
        let floor = p_max * (0.5 / LEVELS);
        let mut all: Vec<Candidate> = p
            .iter()
            .enumerate()
            .filter(|&(_, &w)| w >= floor && w > 0.0)
            .map(|(i, &mass)| Candidate {
                index: i as u32,
                mass,
            })
            .collect();
        all.sort_by(|a, b| b.mass.total_cmp(&a.mass).then(a.index.cmp(&b.index)));
        all.truncate(capacity);
        all.sort_by_key(|c| c.index);
        all
    }

    /// Deterministic pseudo-random masses with many ties (a xorshift over few levels).
    fn masses(len: usize, seed: u32, levels: u32) -> Vec<f32> {
        let mut s = seed | 1;
        (0..len)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                (s % levels) as f32 / levels as f32
            })
            .collect()
    }

    #[test]
    fn one_pass_selection_equals_sorting_everything() {
        for (len, levels) in [(1, 3), (15, 2), (17, 5), (1000, 4), (10_000, 1000)] {
            for capacity in [0, 1, 2, 7, 16, 333, 20_000] {
                let p = masses(len, len as u32 + capacity as u32, levels);
                let got = largest(&p, capacity).candidates;
                assert_eq!(got, by_sorting(&p, capacity), "len {len} cap {capacity}");
            }
        }
    }

    #[test]
    fn a_sample_that_guesses_too_high_a_bar_leaves_the_answer_unchanged() {
        // The sampled states (every 16th) are heavy, every other one light: the guess lets
        // in too few states and the selection starts again from the floor.
        let p: Vec<f32> = (0..4_000)
            .map(|i| {
                if i % SAMPLE_STRIDE == 0 {
                    1.0
                } else {
                    0.01 + (i % 7) as f32 * 1e-3
                }
            })
            .collect();
        for capacity in [100, 300, 1_000] {
            assert!(sampled_bar(&p, capacity, 1e-6).is_some());
            assert_eq!(largest(&p, capacity).candidates, by_sorting(&p, capacity));
        }
        // And one whose sample is typical of it: the guess holds.
        let spread: Vec<f32> = (0..40_000)
            .map(|i| (-((i as f32 - 20_000.0) / 3_000.0).powi(2)).exp())
            .collect();
        let guess = sampled_bar(&spread, 391, 1e-6).unwrap();
        assert_eq!(
            at_least(&spread, 391, guess, true).map(|c| c.len()),
            Some(391)
        );
        assert_eq!(largest(&spread, 391).candidates, by_sorting(&spread, 391));
    }

    #[test]
    fn masses_below_half_a_level_and_zeros_are_never_candidates() {
        let mut p = vec![0.0f32; 40];
        p[3] = 1.0;
        p[5] = 0.4 / LEVELS;
        p[9] = 0.6 / LEVELS;
        let s = largest(&p, 100);
        let kept: Vec<u32> = s.candidates.iter().map(|c| c.index).collect();
        assert_eq!(kept, vec![3, 9]);
        assert_eq!(s.p_max, 1.0);
    }

    #[test]
    fn the_maximum_is_found_in_the_remainder_and_in_every_lane() {
        for at in 0..21 {
            let mut p = vec![0.25f32; 21];
            p[at] = 0.5;
            assert_eq!(mrbp_bp::largest(&p), 0.5, "at {at}");
        }
        assert_eq!(mrbp_bp::largest(&[]), 0.0);
    }
}
