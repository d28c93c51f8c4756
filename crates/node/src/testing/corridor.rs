//! A toy allocation problem: a 1-D corridor, a cousin of chain-of-sight small enough to
//! reason about.
//!
//! States are the cells `0..len` of a corridor; the start (base) is cell 0 and the goal is
//! some cell `g`. Two cells see each other when they are at most `reach` apart. Robots form a
//! chain when the start and the goal are connected through their cells. As in docs/model.md, sections 3
//! and 4: the local evidence is `D * G * O` (a linear preference for cells near the robot,
//! a narrow peak on its own cell while it sees the goal, and `prod_k (1 - b_k)` for the
//! neighbours' shared beliefs), and the compatibility row of cell `x` recommends cell
//! `x - reach` alone (the furthest cell toward the start that `x` sees); cells that see the
//! start have uniform rows (they advise nothing). Each
//! robot's advice thus pushes the next robot one reach further toward the start.

use mrbp_bp::{Distribution, KernelError, SparseKernel};
use thiserror::Error;

use mrbp_bp::AllocationModel;

use super::Swarm;
use crate::Instant;

/// Floor of the distance preference `D` (docs/model.md: `eps = 0.01`).
const D_FLOOR: f32 = 0.01;

/// The corridor cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CorridorError {
    /// Fewer than two cells, or a reach of zero.
    #[error("a corridor of {len} cells with reach {reach} has no chain to form")]
    Degenerate {
        /// Cells.
        len: usize,
        /// Reach.
        reach: usize,
    },
    /// The kernel could not be built.
    #[error(transparent)]
    Kernel(#[from] KernelError),
}

/// What a robot in the corridor perceives: its cell and whether it sees the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CorridorObservation {
    /// The robot's cell.
    pub position: usize,
    /// Whether the goal is within reach of it.
    pub sees_goal: bool,
}

/// The corridor model; see the module docs.
#[derive(Debug, Clone)]
pub struct Corridor {
    len: usize,
    reach: usize,
    kernel: SparseKernel,
}

impl Corridor {
    /// A corridor of `len` cells in which cells `reach` apart see each other.
    pub fn new(len: usize, reach: usize) -> Result<Self, CorridorError> {
        if len < 2 || reach == 0 || u32::try_from(len).is_err() {
            return Err(CorridorError::Degenerate { len, reach });
        }
        let rows = (0..len).map(|x| {
            if x <= reach {
                Vec::new()
            } else {
                vec![((x - reach) as u32, 1.0)]
            }
        });
        let kernel =
            SparseKernel::from_rows(len, rows)?.with_uniform_rows(0..=reach.min(len - 1))?;
        Ok(Self { len, reach, kernel })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a corridor has at least two cells.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// How far a cell sees.
    pub fn reach(&self) -> usize {
        self.reach
    }

    /// The observation of a robot at `position` when the goal is at `goal`.
    pub fn observe(&self, position: usize, goal: usize) -> CorridorObservation {
        CorridorObservation {
            position,
            sees_goal: position.abs_diff(goal) <= self.reach,
        }
    }

    /// The first robot from index `from` on whose loss alone breaks the chain the
    /// allocations form (a cut vertex), if any.
    pub fn cut_robot(
        &self,
        goal: usize,
        allocations: &[Option<usize>],
        from: usize,
    ) -> Option<usize> {
        (from..allocations.len()).find(|&i| {
            let mut without = allocations.to_vec();
            without[i] = None;
            !self.is_chain(goal, &without)
        })
    }

    /// Drives `swarm` until its allocations form a chain to `goal` (or the clock reaches
    /// `until`), then finds that chain's cut robot from index `from` on
    /// ([`Corridor::cut_robot`]). Returns the cut robot and the chain's allocations; `None`
    /// when no chain formed or it has no cut robot.
    pub fn chain_and_cut_robot(
        &self,
        swarm: &mut Swarm<Corridor>,
        goal: usize,
        until: Instant,
        from: usize,
    ) -> Option<(usize, Vec<Option<usize>>)> {
        swarm.drive_until(until, |s| self.is_chain(goal, &s.allocations()))?;
        let allocations = swarm.allocations();
        let cut = self.cut_robot(goal, &allocations, from)?;
        Some((cut, allocations))
    }

    /// Whether the start (cell 0) and `goal` are connected through the allocated cells.
    /// Unallocated robots (`None`) do not count.
    pub fn is_chain(&self, goal: usize, allocations: &[Option<usize>]) -> bool {
        let mut cells: Vec<usize> = allocations.iter().flatten().copied().collect();
        cells.push(goal);
        cells.sort_unstable();
        let mut covered = 0usize;
        for c in cells {
            if c > covered + self.reach {
                return false;
            }
            covered = covered.max(c);
            if covered >= goal {
                return true;
            }
        }
        false
    }
}

impl AllocationModel for Corridor {
    type Observation = CorridorObservation;

    fn states(&self) -> usize {
        self.len
    }

    fn local_evidence(
        &self,
        observation: &CorridorObservation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        self.evidence(observation, shared_beliefs, observation.sees_goal, out);
    }

    fn local_evidence_without_root(
        &self,
        observation: &CorridorObservation,
        shared_beliefs: &[&Distribution],
        out: &mut [f32],
    ) {
        self.evidence(observation, shared_beliefs, false, out);
    }

    fn is_root(&self, observation: &CorridorObservation) -> bool {
        observation.sees_goal
    }

    /// A root nearer the start (cell 0) is the better one.
    fn root_rank(&self, state: usize) -> f32 {
        state as f32
    }

    fn compatibility(&self) -> &SparseKernel {
        &self.kernel
    }
}

impl Corridor {
    /// `D * G * O`, with the goal peak `G` only when `goal_term`.
    fn evidence(
        &self,
        observation: &CorridorObservation,
        shared_beliefs: &[&Distribution],
        goal_term: bool,
        out: &mut [f32],
    ) {
        let p = observation.position;
        let span = (self.len - 1) as f32;
        for (x, v) in out.iter_mut().enumerate() {
            let d = x.abs_diff(p) as f32 / span;
            *v = D_FLOOR + (1.0 - D_FLOOR) * (1.0 - d);
            if goal_term {
                let z = x.abs_diff(p) as f32;
                *v *= (-z * z / 0.5).exp();
            }
        }
        for b in shared_beliefs {
            for (v, &q) in out.iter_mut().zip(b.as_slice()) {
                *v *= (1.0 - q).max(0.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_needs_every_gap_within_reach() {
        let c = Corridor::new(12, 3).unwrap();
        assert!(c.is_chain(11, &[Some(3), Some(6), Some(9)]));
        assert!(!c.is_chain(11, &[Some(3), Some(7), Some(9)]));
        assert!(!c.is_chain(11, &[Some(3), None, Some(9)]));
        assert!(c.is_chain(2, &[]));
    }

    #[test]
    fn a_robot_advises_one_reach_toward_the_start() {
        let c = Corridor::new(12, 3).unwrap();
        let (cols, w) = c.compatibility().row(9);
        let best = cols[w
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0];
        assert_eq!(best, 6);
        assert!(
            c.compatibility().is_uniform_row(2),
            "cells that see the start advise nothing"
        );
    }
}
