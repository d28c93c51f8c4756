//! The minimal chain: the fewest robots on lattice locations that link start and goal; with
//! several goals, a tree of sight found by the shortest-path heuristic for Steiner trees
//! (Takahashi and Matsuyama 1980): grow the tree from the start by the shortest chain to the
//! nearest goal not linked yet, until every goal is linked. It is a heuristic: a tree with
//! fewer robots may exist (with one goal the chain is the fewest).
//!
//! Every link is a planning link with a margin ([`ChainOfSight::links_with`]); a link to
//! the start or the goal loses one margin of range, not two, since only the robot may stand
//! off its place ([`ChainOfSight::links_to_fixed`]).
//!
//! Breadth-first search over the `sees` graph on `L`, level by level. The neighbours of a
//! frontier are found in parallel (each location's visible locations in range), then merged
//! in frontier order, so the result does not depend on the number of threads.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::{ChainOfSight, LocationId, Point};

/// Goals and margins a model remembers the minimal chain of, at most.
const REMEMBERED: usize = 64;

/// The minimal chains a model has found, by goals and margin. A chain depends on nothing
/// else, and every trial of a scenario asks for the same one (its report, a baseline, CBBA's
/// tasks): the search, a ray walk per candidate link, runs once per model.
#[derive(Debug, Default)]
pub(crate) struct ChainMemo(Mutex<Vec<(ChainKey, Option<Vec<LocationId>>)>>);

/// The goals' coordinates and a margin, as bits.
type ChainKey = Vec<u64>;

impl ChainMemo {
    fn get_or_find(
        &self,
        key: ChainKey,
        find: impl FnOnce() -> Option<Vec<LocationId>>,
    ) -> Option<Vec<LocationId>> {
        let known = |memo: &Self| {
            let entries = memo.0.lock().ok()?;
            entries
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, c)| c.clone())
        };
        if let Some(chain) = known(self) {
            return chain;
        }
        let chain = find();
        // A poisoned lock only loses the memo: the answer is still returned.
        if let Ok(mut entries) = self.0.lock() {
            if entries.len() >= REMEMBERED {
                entries.remove(0);
            }
            entries.push((key, chain.clone()));
        }
        chain
    }
}

impl Clone for ChainMemo {
    fn clone(&self) -> Self {
        let entries = self.0.lock().map(|e| e.clone()).unwrap_or_default();
        Self(Mutex::new(entries))
    }
}

/// The locations of a minimal chain from the start side to the goal side with the model's
/// link margin (with several goals, a tree: each branch from the start side in the order the
/// tree grew); an empty chain when the start sees every goal, `None` when some goal cannot
/// be linked through `L`.
pub fn minimal_chain(model: &ChainOfSight, goals: &[Point]) -> Option<Vec<LocationId>> {
    minimal_chain_with_margin(model, goals, model.params().link_margin_m)
}

/// [`minimal_chain`] with links planned with `margin_m` instead of the model's margin.
pub fn minimal_chain_with_margin(
    model: &ChainOfSight,
    goals: &[Point],
    margin_m: f64,
) -> Option<Vec<LocationId>> {
    let key = goals
        .iter()
        .flat_map(|g| [g.x.to_bits(), g.y.to_bits()])
        .chain([margin_m.to_bits()])
        .collect();
    model
        .chain_memo()
        .get_or_find(key, || tree(model, goals, margin_m))
}

/// The tree of [`minimal_chain_with_margin`]: chains from the tree so far to the nearest
/// unlinked goal until none is left.
fn tree(model: &ChainOfSight, goals: &[Point], margin_m: f64) -> Option<Vec<LocationId>> {
    let mut unlinked: Vec<Point> = goals
        .iter()
        .copied()
        .filter(|&g| !model.sees(model.start(), g))
        .collect();
    let mut placed: Vec<LocationId> = Vec::new();
    while !unlinked.is_empty() {
        let branch = search(model, &placed, &unlinked, margin_m)?;
        placed.extend(&branch);
        let lattice = model.lattice();
        unlinked.retain(|&g| {
            !placed
                .iter()
                .any(|&id| model.links_to_fixed(lattice.point(id), g, margin_m))
        });
    }
    Some(placed)
}

/// The locations of a shortest chain from the start or a `placed` location to a location
/// that sees one of `goals`, not counting the placed one it starts from: empty when a placed
/// location sees a goal already.
fn search(
    model: &ChainOfSight,
    placed: &[LocationId],
    goals: &[Point],
    margin_m: f64,
) -> Option<Vec<LocationId>> {
    let lattice = model.lattice();
    let range = model.params().sight_range_m;
    let sees_goal = |id: LocationId| {
        goals
            .iter()
            .any(|&g| model.links_to_fixed(lattice.point(id), g, margin_m))
    };
    if placed.iter().any(|&id| sees_goal(id)) {
        return Some(Vec::new());
    }
    let n = lattice.len();
    let rings = (range / lattice.spacing_m()).ceil() as i64 + 1;
    // Only locations not reached yet are tested: a link costs a ray walk, a look-up does not.
    let linked_unseen = |p: Point, seen: &[bool], fixed: bool| -> Vec<LocationId> {
        lattice
            .around(lattice.coarse_near(p), rings)
            .into_iter()
            .filter(|&x| {
                let q = lattice.point(x);
                !seen[x.index()]
                    && if fixed {
                        model.links_to_fixed(q, p, margin_m)
                    } else {
                        model.links_with(p, q, margin_m)
                    }
            })
            .collect()
    };
    // A placed location is a root: it is seen, and a chain from it stops before it.
    let mut parent: Vec<u32> = vec![u32::MAX; n];
    let mut seen = vec![false; n];
    for id in placed {
        seen[id.index()] = true;
    }
    let mut frontier = Vec::new();
    let roots = std::iter::once((model.start(), true))
        .chain(placed.iter().map(|&id| (lattice.point(id), false)));
    for (root, fixed) in roots {
        for id in linked_unseen(root, &seen, fixed) {
            if !seen[id.index()] {
                seen[id.index()] = true;
                frontier.push(id);
            }
        }
    }
    while !frontier.is_empty() {
        if let Some(&end) = frontier.iter().find(|&&id| sees_goal(id)) {
            let mut path = vec![end];
            let mut at = end;
            while parent[at.index()] != u32::MAX {
                at = LocationId(parent[at.index()]);
                path.push(at);
            }
            path.reverse();
            return Some(path);
        }
        let expansions: Vec<Vec<LocationId>> = frontier
            .par_iter()
            .map(|&u| linked_unseen(lattice.point(u), &seen, false))
            .collect();
        let mut next = Vec::new();
        for (&u, vs) in frontier.iter().zip(expansions) {
            for v in vs {
                if !seen[v.index()] {
                    seen[v.index()] = true;
                    parent[v.index()] = u.0;
                    next.push(v);
                }
            }
        }
        frontier = next;
    }
    None
}
