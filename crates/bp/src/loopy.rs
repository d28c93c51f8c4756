//! Loopy belief propagation on a [`PairwiseMrf`]: the flooding schedule and residual BP
//! (Elidan, McGraw and Koller, 2006), with damping, a tolerance and an iteration cap.
//!
//! Messages are computed with the same [`cavity`] and [`advice`] functions that a robot
//! node uses, so the two are one implementation of Eq. 1 and 2. Every message starts uniform.

use thiserror::Error;

use crate::queue::ResidualQueue;
use crate::{advice, belief, cavity, normalise_in_place, Distribution, Normalisation, PairwiseMrf};

/// The order in which messages are updated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Schedule {
    /// Every message is recomputed from the previous iteration's messages, all at once.
    Flooding,
    /// Residual BP: the message whose recomputation would change it most is committed first,
    /// then the messages that depend on it are recomputed. Ties go to the lowest message index.
    /// One iteration is as many single-message updates as there are messages.
    #[default]
    Residual,
}

/// Options of [`loopy_bp`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopyOptions {
    /// The update order.
    pub schedule: Schedule,
    /// Weight of the old message in each update, `m <- (1 - d) m_new + d m_old`, in `[0, 1)`.
    pub damping: f32,
    /// BP has converged when no message would change by more than this (max-abs difference).
    pub tolerance: f32,
    /// The most iterations to run.
    pub max_iterations: usize,
}

impl Default for LoopyOptions {
    /// Residual schedule, no damping, tolerance `1e-6` (well above the `f32` noise of about
    /// `1e-7` on a message), at most 1000 iterations.
    fn default() -> Self {
        Self {
            schedule: Schedule::Residual,
            damping: 0.0,
            tolerance: 1e-6,
            max_iterations: 1000,
        }
    }
}

/// Options that make no sense.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum LoopyOptionsError {
    /// Damping must be in `[0, 1)`: at 1 no message ever changes.
    #[error("damping {0} is not in [0, 1)")]
    Damping(f32),
    /// The tolerance must be a finite non-negative number.
    #[error("tolerance {0} is not a finite non-negative number")]
    Tolerance(f32),
}

/// What loopy BP computed.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopyOutcome {
    /// The belief of every variable.
    pub marginals: Vec<Distribution>,
    /// The final message of every directed slot (see [`PairwiseMrf::directed`]).
    pub messages: Vec<Distribution>,
    /// Iterations run (for residual BP: single updates divided by the number of messages,
    /// rounded up).
    pub iterations: usize,
    /// The largest change the last iteration made to a message (flooding), or the largest
    /// change still pending (residual).
    pub residual: f32,
    /// Whether the residual fell below the tolerance within the iteration cap.
    pub converged: bool,
    /// Message updates and beliefs whose product was zero everywhere (made uniform).
    pub degenerate: usize,
}

/// Runs loopy BP on `mrf`. On a tree it converges to the exact marginals.
pub fn loopy_bp(
    mrf: &PairwiseMrf,
    options: &LoopyOptions,
) -> Result<LoopyOutcome, LoopyOptionsError> {
    if !(0.0..1.0).contains(&options.damping) {
        return Err(LoopyOptionsError::Damping(options.damping));
    }
    if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
        return Err(LoopyOptionsError::Tolerance(options.tolerance));
    }
    let mut state = State {
        messages: (0..mrf.messages())
            .map(|m| Distribution::uniform(mrf.cardinalities()[mrf.directed(m).to]))
            .collect(),
        degenerate: 0,
    };
    let (iterations, residual) = match options.schedule {
        Schedule::Flooding => flooding(mrf, options, &mut state),
        Schedule::Residual => residual_bp(mrf, options, &mut state),
    };
    let marginals = (0..mrf.variables())
        .map(|v| {
            let incoming = mrf.incoming(v).iter().map(|&k| &state.messages[k]);
            let (b, how) = belief(mrf.unary(v), incoming, None);
            state.degenerate += usize::from(how == Normalisation::Degenerate);
            b
        })
        .collect();
    Ok(LoopyOutcome {
        marginals,
        messages: state.messages,
        iterations,
        residual,
        converged: residual <= options.tolerance,
        degenerate: state.degenerate,
    })
}

/// The messages being passed and a count of degenerate updates.
struct State {
    messages: Vec<Distribution>,
    degenerate: usize,
}

impl State {
    /// The damped new value of message `m` from the current messages.
    fn recompute(&mut self, mrf: &PairwiseMrf, m: usize, damping: f32) -> Distribution {
        let d = mrf.directed(m);
        let incoming = mrf.incoming(d.from);
        // The reverse message is always among the sender's incoming messages; if it were
        // not, skipping nothing would still give a normalised (if wrong) message.
        let skip = incoming
            .iter()
            .position(|&k| k == PairwiseMrf::reverse(m))
            .unwrap_or(usize::MAX);
        let h = cavity(
            mrf.unary(d.from),
            incoming.iter().map(|&k| &self.messages[k]),
            skip,
        );
        let kernel = mrf.edges()[d.edge].kernel_from(d.from);
        let (new, how) = advice(&h, kernel, None);
        self.degenerate += usize::from(how == Normalisation::Degenerate);
        if damping == 0.0 {
            return new;
        }
        let mut mixed: Vec<f32> = new
            .as_slice()
            .iter()
            .zip(self.messages[m].as_slice())
            .map(|(&n, &o)| (1.0 - damping) * n + damping * o)
            .collect();
        // A convex mixture of two distributions has positive mass: this only rescales.
        let _ = normalise_in_place(&mut mixed, None);
        Distribution::from_normalised(mixed)
    }
}

/// Synchronous updates; returns the iterations run and the last iteration's residual.
fn flooding(mrf: &PairwiseMrf, options: &LoopyOptions, state: &mut State) -> (usize, f32) {
    if mrf.messages() == 0 {
        return (0, 0.0);
    }
    let mut residual = f32::INFINITY;
    let mut iterations = 0;
    while iterations < options.max_iterations && residual > options.tolerance {
        let next: Vec<Distribution> = (0..mrf.messages())
            .map(|m| state.recompute(mrf, m, options.damping))
            .collect();
        residual = next
            .iter()
            .zip(&state.messages)
            .map(|(n, o)| n.max_abs_diff(o))
            .fold(0.0, f32::max);
        state.messages = next;
        iterations += 1;
    }
    (iterations, residual)
}

/// Residual BP; returns the iterations run and the largest pending residual.
fn residual_bp(mrf: &PairwiseMrf, options: &LoopyOptions, state: &mut State) -> (usize, f32) {
    let n = mrf.messages();
    if n == 0 {
        return (0, 0.0);
    }
    let mut pending: Vec<Distribution> = (0..n)
        .map(|m| state.recompute(mrf, m, options.damping))
        .collect();
    let priorities = pending
        .iter()
        .zip(&state.messages)
        .map(|(p, o)| p.max_abs_diff(o))
        .collect();
    let mut queue = ResidualQueue::new(priorities);
    let budget = options.max_iterations.saturating_mul(n);
    let mut updates = 0;
    while let Some((m, r)) = queue.peek() {
        if r <= options.tolerance || updates >= budget {
            break;
        }
        // Commit m: swap in its pending value (the old value is recomputed below if needed).
        std::mem::swap(&mut state.messages[m], &mut pending[m]);
        queue.update(m, 0.0);
        updates += 1;
        let to = mrf.directed(m).to;
        for &k in mrf.incoming(to) {
            let out = PairwiseMrf::reverse(k);
            if out == PairwiseMrf::reverse(m) {
                continue;
            }
            pending[out] = state.recompute(mrf, out, options.damping);
            queue.update(out, pending[out].max_abs_diff(&state.messages[out]));
        }
        if options.damping > 0.0 {
            // With damping a committed message's next value depends on itself.
            pending[m] = state.recompute(mrf, m, options.damping);
            queue.update(m, pending[m].max_abs_diff(&state.messages[m]));
        }
    }
    let residual = queue.peek().map_or(0.0, |(_, r)| r);
    (updates.div_ceil(n), residual)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MrfBuilder;

    fn chain() -> PairwiseMrf {
        let mut b = MrfBuilder::new(vec![2, 2, 2]).unwrap();
        b.add_unary(0, &[0.9, 0.1]).unwrap();
        b.add_pairwise(0, 1, &[0.8, 0.2, 0.2, 0.8]).unwrap();
        b.add_pairwise(1, 2, &[0.8, 0.2, 0.2, 0.8]).unwrap();
        b.build().unwrap()
    }

    #[test]
    fn both_schedules_give_the_hand_computed_chain_marginals() {
        // P(x1 = 0) = 0.9 * 0.8 + 0.1 * 0.2 = 0.74; P(x2 = 0) = 0.74 * 0.8 + 0.26 * 0.2.
        for schedule in [Schedule::Flooding, Schedule::Residual] {
            let options = LoopyOptions {
                schedule,
                ..LoopyOptions::default()
            };
            let out = loopy_bp(&chain(), &options).unwrap();
            assert!(out.converged, "{schedule:?}");
            assert!((out.marginals[1].get(0) - 0.74).abs() < 1e-6);
            assert!((out.marginals[2].get(0) - 0.644).abs() < 1e-6);
        }
    }

    #[test]
    fn damping_of_one_is_rejected() {
        let options = LoopyOptions {
            damping: 1.0,
            ..LoopyOptions::default()
        };
        assert_eq!(
            loopy_bp(&chain(), &options),
            Err(LoopyOptionsError::Damping(1.0))
        );
    }

    #[test]
    fn a_model_without_edges_converges_at_once_to_its_unary_factors() {
        let mut b = MrfBuilder::new(vec![3]).unwrap();
        b.add_unary(0, &[1.0, 1.0, 2.0]).unwrap();
        let out = loopy_bp(&b.build().unwrap(), &LoopyOptions::default()).unwrap();
        assert_eq!((out.iterations, out.converged), (0, true));
        assert_eq!(out.marginals[0].as_slice(), &[0.25, 0.25, 0.5]);
    }
}
