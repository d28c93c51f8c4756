//! The compatibility `psi` (docs/model.md, section 4), built row by row in parallel.
//!
//! Row `l`: its target `t(l)` is the location `l` links to with the smallest geodesic distance
//! to the start (ties: the one farther from `l`), or, under [`PsiTarget::FewestLinks`], the
//! one fewest links from the start and among those the nearest by geodesic distance; the row is `[sees(l, x)] * exp(-|x - t|^2 /
//! (2 sigma^2))` over the locations within `3 sigma` of `t`, normalised. Finding `t(l)` does
//! not test sight to every location in range: the candidates in range are sorted by distance
//! to the start and tested in that order, and the first one seen is the target.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use mrbp_bp::{KernelError, SparseKernel};
use rayon::prelude::*;

use crate::link_hops::{link_hops, UNREACHED};
use crate::{
    sees_fixed_with_margin, sees_with_margin, Clearance, CosParams, GridMap, Lattice, LocationId,
    Point, PsiRule, PsiTarget,
};

/// The version of what [`build_psi`] computes, part of the psi cache key: bump it with every
/// change to the rows `build_psi` returns (or to the lattice they are over), or a cache
/// written before the change is served after it. 7: planning links with a margin, one margin
/// to the start, locations reachable from the start only. 8: the fewest-links target.
pub const PSI_VERSION: u32 = 8;

/// Builds `psi` for a lattice. `start_distance` holds each location's geodesic distance to
/// the start (`f32::INFINITY` when unreachable).
pub fn build_psi(
    map: &GridMap,
    clearance: &Clearance,
    lattice: &Lattice,
    start: Point,
    start_distance: &[f32],
    params: &CosParams,
) -> Result<SparseKernel, KernelError> {
    let ids: Vec<LocationId> = lattice.ids().collect();
    let sight = Sight {
        map,
        clearance,
        range: params.sight_range_m,
        margin: params.link_margin_m,
    };
    let hops = match params.psi_target {
        PsiTarget::Geodesic => None,
        PsiTarget::FewestLinks => Some(link_hops(
            lattice,
            params.sight_range_m,
            |p| sight.links_to_fixed(p, start),
            |p, q| sight.links(p, q),
        )),
    };
    let order = TargetOrder {
        start_distance,
        hops: hops.as_deref(),
    };
    let rows: Vec<Row> = ids
        .par_iter()
        .map(|&l| row(&sight, lattice, start, &order, params, l))
        .collect();
    let rows = if params.psi_backward > 0.0 {
        both_ways(rows, params.psi_backward as f32)
    } else {
        rows
    };
    let uniform: Vec<(usize, f32)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.uniform > 0.0)
        .map(|(l, r)| (l, r.uniform))
        .collect();
    let entries = rows.into_iter().map(|r| r.entries);
    SparseKernel::from_rows(lattice.len(), entries)?.with_uniform_parts(uniform)
}

/// Each row becomes `1 - backward` itself and `backward` the transposed kernel's row
/// (normalised), so that a robot at `l` also advises "go where your target is me". Rows
/// nobody targets stay as they are.
fn both_ways(rows: Vec<Row>, backward: f32) -> Vec<Row> {
    let mut back: Vec<Vec<(u32, f32)>> = vec![Vec::new(); rows.len()];
    for (l, r) in rows.iter().enumerate() {
        for &(x, w) in &r.entries {
            // Lattice ids fit a u32: the kernel's columns are u32.
            back[x as usize].push((l as u32, w));
        }
    }
    rows.into_iter()
        .zip(back)
        .map(|(forward, back)| {
            let sum: f32 = back.iter().map(|&(_, w)| w).sum();
            if sum <= 0.0 {
                return forward;
            }
            let mut entries: Vec<(u32, f32)> = forward
                .entries
                .iter()
                .map(|&(x, w)| (x, (1.0 - backward) * w))
                .chain(back.iter().map(|&(x, w)| (x, backward * w / sum)))
                .collect();
            entries.sort_unstable_by_key(|&(x, _)| x);
            entries.dedup_by(|later, first| {
                let same = later.0 == first.0;
                if same {
                    first.1 += later.1;
                }
                same
            });
            Row {
                uniform: (1.0 - backward) * forward.uniform,
                entries,
            }
        })
        .collect()
}

/// One row of `psi`: a uniform part and explicit entries, summing to one together.
struct Row {
    /// Weight spread evenly over every location (1 for a location that advises nothing).
    uniform: f32,
    /// The locations it recommends and their weights.
    entries: Vec<(u32, f32)>,
}

/// The planning links psi is built on: sight within the range, with the link margin.
struct Sight<'a> {
    map: &'a GridMap,
    clearance: &'a Clearance,
    range: f64,
    margin: f64,
}

impl Sight<'_> {
    fn links(&self, a: Point, b: Point) -> bool {
        sees_with_margin(self.map, self.clearance, a, b, self.range, self.margin)
    }

    /// A link to the start, which does not move: one margin of range lost, not two.
    fn links_to_fixed(&self, a: Point, fixed: Point) -> bool {
        sees_fixed_with_margin(self.map, self.clearance, a, fixed, self.range, self.margin)
    }
}

/// One row of `psi`, normalised to sum 1.
fn row(
    sight: &Sight<'_>,
    lattice: &Lattice,
    start: Point,
    order: &TargetOrder<'_>,
    params: &CosParams,
    l: LocationId,
) -> Row {
    let p = lattice.point(l);
    let range = params.sight_range_m;
    let rings = (range / lattice.spacing_m()).ceil() as i64;
    let in_range: Vec<LocationId> = lattice
        .around(lattice.coarse_of(l), rings)
        .into_iter()
        .filter(|&x| lattice.point(x).within(p, range))
        .collect();
    let mut entries = Vec::new();
    if sight.links_to_fixed(p, start) {
        match params.psi_rule {
            PsiRule::SeesStartUniform => {
                return Row {
                    uniform: 1.0,
                    entries: Vec::new(),
                }
            }
            PsiRule::Paper => entries = around_target(sight, lattice, params, p, start, &in_range),
        }
    }
    if entries.is_empty() {
        let target = target_of(sight, lattice, order, l, &in_range);
        entries = around_target(sight, lattice, params, p, lattice.point(target), &in_range);
    }
    if entries.is_empty() {
        // Unreachable in practice: the target is seen and at distance 0 from itself.
        entries.push((l.0, 1.0));
    }
    let sum: f32 = entries.iter().map(|&(_, w)| w).sum();
    for e in &mut entries {
        e.1 /= sum;
    }
    Row {
        uniform: 0.0,
        entries,
    }
}

/// How candidate targets are ranked: by link hops from the start first when they are known,
/// then by geodesic distance to the start.
struct TargetOrder<'a> {
    start_distance: &'a [f32],
    hops: Option<&'a [u32]>,
}

/// `t(l)`: among the locations in range that `l` links to, the first by [`TargetOrder`],
/// ties to the one farther from `l`, then to the lower id. `l` itself is in range and
/// linked, so there is always one. With hops known, candidates more than one hop nearer the
/// start than `l` are skipped: they cannot link to it, or `l` would be nearer itself.
fn target_of(
    sight: &Sight<'_>,
    lattice: &Lattice,
    order: &TargetOrder<'_>,
    l: LocationId,
    in_range: &[LocationId],
) -> LocationId {
    let p = lattice.point(l);
    let hops = |x: LocationId| order.hops.map_or(0, |h| h[x.index()]);
    let nearest_possible = match hops(l) {
        UNREACHED | 0 => 0,
        h => h - 1,
    };
    // Candidates come off a heap in rank order until one links: usually one of the first
    // few, so a full sort of every candidate would be wasted. The distance from `l` only
    // breaks ties of hops and distance to the start, so it is computed for the tied ones
    // alone (a hypot per candidate was a tenth of the build).
    let mut ranked: BinaryHeap<Ranked> = in_range
        .iter()
        .filter(|&&x| hops(x) >= nearest_possible)
        .map(|&x| Ranked(hops(x), order.start_distance[x.index()], x))
        .collect();
    let mut tied: Vec<(f64, LocationId)> = Vec::new();
    while let Some(Ranked(h, d, x)) = ranked.pop() {
        tied.clear();
        tied.push((0.0, x));
        while let Some(next) = ranked
            .peek()
            .filter(|n| n.0 == h && n.1.total_cmp(&d).is_eq())
        {
            tied.push((0.0, next.2));
            ranked.pop();
        }
        if tied.len() > 1 {
            for t in &mut tied {
                t.0 = lattice.point(t.1).distance(p);
            }
            // Farther from `l` first, then the lower id.
            tied.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        }
        if let Some(&(_, x)) = tied.iter().find(|(_, x)| sight.links(p, lattice.point(*x))) {
            return x;
        }
    }
    lattice.nearest(p).unwrap_or(LocationId(0))
}

/// A candidate target: hops from the start, geodesic distance to the start, id. The heap's
/// greatest is the first in rank: fewer hops, then nearer the start, then the lower id (ties
/// of the first two are ordered by the distance from the row's location by the caller).
struct Ranked(u32, f32, LocationId);

impl Ord for Ranked {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .0
            .cmp(&self.0)
            .then(other.1.total_cmp(&self.1))
            .then(other.2.cmp(&self.2))
    }
}

impl PartialOrd for Ranked {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Ranked {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Ranked {}

/// The Gaussian around a target point over the locations within 3 sigma that `p` sees.
fn around_target(
    sight: &Sight<'_>,
    lattice: &Lattice,
    params: &CosParams,
    p: Point,
    target: Point,
    in_range: &[LocationId],
) -> Vec<(u32, f32)> {
    let sigma = params.sigma_psi_m;
    let cut = 3.0 * sigma;
    in_range
        .iter()
        .filter_map(|&x| {
            let q = lattice.point(x);
            (q.within(target, cut) && sight.links(p, q)).then(|| {
                let d = q.distance(target);
                (x.0, (-d * d / (2.0 * sigma * sigma)).exp() as f32)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DistanceField, FreeSpace};

    /// A 12 x 3 m corridor at 0.1 m per cell, start at its left end.
    fn corridor() -> (GridMap, Lattice, Vec<f32>, Point) {
        let map = GridMap::new(120, 30, 0.1, Point::default(), vec![false; 3600]).unwrap();
        let free = FreeSpace::inflate(&map, 0.2);
        let lattice = Lattice::new(&free, 0.5);
        let start = Point::new(0.75, 1.55);
        let field = DistanceField::from_point(&free, start).unwrap();
        let d = lattice
            .ids()
            .map(|id| field.distance(lattice.cell(id)))
            .collect();
        (map, lattice, d, start)
    }

    #[test]
    fn rows_are_normalised_and_point_toward_the_start() {
        let (map, lattice, d, start) = corridor();
        let params = CosParams::default();
        let psi = build_psi(&map, &Clearance::of(&map), &lattice, start, &d, &params).unwrap();
        for r in (0..psi.rows()).filter(|&r| !psi.is_uniform_row(r)) {
            let (_, w) = psi.row(r);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        }
        // A location 10 m from the start sees up to 8 m toward it: its row peaks about 8 m
        // to its left.
        let far = lattice.nearest(Point::new(10.75, 1.55)).unwrap();
        let (cols, w) = psi.row(far.index());
        let peak = cols[w
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0];
        let x = lattice.point(LocationId(peak)).x;
        assert!((2.5..3.5).contains(&x), "peak at x = {x}");
    }

    #[test]
    fn the_two_rules_differ_only_on_rows_that_see_the_start() {
        let (map, lattice, d, start) = corridor();
        let uniform = build_psi(
            &map,
            &Clearance::of(&map),
            &lattice,
            start,
            &d,
            &CosParams::default(),
        )
        .unwrap();
        let paper = CosParams {
            psi_rule: PsiRule::Paper,
            ..CosParams::default()
        };
        let paper = build_psi(&map, &Clearance::of(&map), &lattice, start, &d, &paper).unwrap();
        let near = lattice.nearest(Point::new(3.25, 1.55)).unwrap();
        assert!(uniform.is_uniform_row(near.index()));
        assert!(uniform.row(near.index()).0.is_empty());
        let (cols, _) = paper.row(near.index());
        assert!(cols
            .iter()
            .all(|&c| lattice.point(LocationId(c)).distance(start) <= 1.5 + 1e-9));
        let far = lattice.nearest(Point::new(10.75, 1.55)).unwrap();
        assert_eq!(uniform.row(far.index()), paper.row(far.index()));
    }

    #[test]
    fn the_backward_half_keeps_rows_normalised_and_makes_start_rows_advise_the_next_stage() {
        let (map, lattice, d, start) = corridor();
        let params = CosParams {
            psi_backward: 0.25,
            ..CosParams::default()
        };
        let psi = build_psi(&map, &Clearance::of(&map), &lattice, start, &d, &params).unwrap();
        for r in 0..psi.rows() {
            let total: f32 = psi.row(r).1.iter().sum::<f32>() + psi.uniform_weight(r);
            assert!((total - 1.0).abs() < 1e-5, "row {r} sums to {total}");
        }
        // A location that sees the start advised nothing; now a quarter of its row asks for
        // a robot at the locations whose target it is, farther from the start.
        let near = lattice.nearest(Point::new(3.25, 1.55)).unwrap();
        assert!((psi.uniform_weight(near.index()) - 0.75).abs() < 1e-6);
        let (cols, _) = psi.row(near.index());
        assert!(!cols.is_empty());
        assert!(cols.iter().all(|&c| lattice.point(LocationId(c)).x > 3.25));
    }
}
