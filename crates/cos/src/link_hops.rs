//! Link hops: for every location, how many planning links separate it from the start (0 for a
//! location that links to the start itself), by breadth-first search over the lattice, one
//! level at a time, each level's links tested in parallel.

use rayon::prelude::*;

use crate::{Lattice, LocationId, Point};

/// Hops of a location no chain from the start reaches.
pub const UNREACHED: u32 = u32::MAX;

/// Every location's hops from the start. `links_to_start(p)` says whether a robot at `p`
/// links to the start, `links(p, q)` whether robots at `p` and `q` link; `range_m` bounds
/// the distance of a link.
pub fn link_hops(
    lattice: &Lattice,
    range_m: f64,
    links_to_start: impl Fn(Point) -> bool + Sync,
    links: impl Fn(Point, Point) -> bool + Sync,
) -> Vec<u32> {
    let n = lattice.len();
    let mut hops = vec![UNREACHED; n];
    let ids: Vec<LocationId> = lattice.ids().collect();
    let mut frontier: Vec<LocationId> = ids
        .par_iter()
        .copied()
        .filter(|&id| links_to_start(lattice.point(id)))
        .collect();
    let rings = (range_m / lattice.spacing_m()).ceil() as i64;
    let mut level = 0;
    while !frontier.is_empty() {
        for id in &frontier {
            hops[id.index()] = level;
        }
        level += 1;
        // Each location not reached yet is tested against the frontier in range, and joins
        // the next level at its first link.
        let in_frontier = {
            let mut mark = vec![false; n];
            for id in &frontier {
                mark[id.index()] = true;
            }
            mark
        };
        let candidates: Vec<LocationId> = {
            let mut seen = vec![false; n];
            let mut out = Vec::new();
            for id in &frontier {
                for x in lattice.around(lattice.coarse_of(*id), rings) {
                    if hops[x.index()] == UNREACHED && !seen[x.index()] {
                        seen[x.index()] = true;
                        out.push(x);
                    }
                }
            }
            out.sort_unstable();
            out
        };
        frontier = candidates
            .into_par_iter()
            .filter(|&x| {
                let p = lattice.point(x);
                lattice
                    .around(lattice.coarse_of(x), rings)
                    .into_iter()
                    .filter(|f| in_frontier[f.index()])
                    .any(|f| {
                        let q = lattice.point(f);
                        q.distance(p) <= range_m && links(q, p)
                    })
            })
            .collect();
    }
    hops
}
