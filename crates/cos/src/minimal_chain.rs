//! The minimal chain: the fewest robots on lattice locations that link start and goal.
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

/// The minimal chains a model has found, by goal and margin. A chain depends on nothing
/// else, and every trial of a scenario asks for the same one (its report, a baseline, CBBA's
/// tasks): the search, a ray walk per candidate link, runs once per model.
#[derive(Debug, Default)]
pub(crate) struct ChainMemo(Mutex<Vec<(ChainKey, Option<Vec<LocationId>>)>>);

/// A goal's coordinates and a margin, as bits.
type ChainKey = [u64; 3];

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
/// link margin; an empty chain when the start sees the goal, `None` when no chain through
/// `L` reaches the goal.
pub fn minimal_chain(model: &ChainOfSight, goal: Point) -> Option<Vec<LocationId>> {
    minimal_chain_with_margin(model, goal, model.params().link_margin_m)
}

/// [`minimal_chain`] with links planned with `margin_m` instead of the model's margin.
pub fn minimal_chain_with_margin(
    model: &ChainOfSight,
    goal: Point,
    margin_m: f64,
) -> Option<Vec<LocationId>> {
    let key = [goal.x.to_bits(), goal.y.to_bits(), margin_m.to_bits()];
    model
        .chain_memo()
        .get_or_find(key, || search(model, goal, margin_m))
}

/// The breadth-first search of [`minimal_chain_with_margin`].
fn search(model: &ChainOfSight, goal: Point, margin_m: f64) -> Option<Vec<LocationId>> {
    let lattice = model.lattice();
    let range = model.params().sight_range_m;
    if model.sees(model.start(), goal) {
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
    let sees_goal = |id: LocationId| model.links_to_fixed(lattice.point(id), goal, margin_m);
    let mut parent: Vec<u32> = vec![u32::MAX; n];
    let mut seen = vec![false; n];
    let mut frontier = linked_unseen(model.start(), &seen, true);
    for id in &frontier {
        seen[id.index()] = true;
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
