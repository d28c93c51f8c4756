//! Geodesic distance on the location lattice, for the distance factor `D` of `phi`.
//!
//! `D` must be recomputed whenever a robot moves, and a full-resolution [`DistanceField`]
//! (hundreds of thousands of cells) per observation is too slow for a simulator running
//! several robots faster than real time. So the distance is computed on the lattice graph:
//! the nodes are the locations, each joined to its 8 lattice neighbours when the straight
//! segment between them lies in free space, weighted by its length (one spacing, or `sqrt 2`
//! spacings on a diagonal); the robot's position is
//! joined to the locations within two lattice steps that it reaches by a free straight
//! segment. Dijkstra over a few thousand nodes takes well under a millisecond. Paths bend
//! only at locations, in 8 lattice directions, so the distances differ from the cell-level
//! geodesic by a few percent (tested against [`DistanceField`] around a wall).
//!
//! [`DistanceField`]: crate::DistanceField

use crate::bucket_queue::BucketQueue;
use crate::visibility::segment_is_free;
use crate::{FreeSpace, Lattice, LocationId, Point};

/// The lattice graph, laid out on the lattice's coarse grid (padded by one position on
/// every side): for every position, which of its 8 neighbours it has an
/// edge to, one bit each (none for a position that is not a location). An edge is one
/// lattice spacing long, or `sqrt 2` spacings on a diagonal. A search finds a node's
/// neighbours at fixed offsets, near it in memory, and the whole graph is a byte per
/// position: an observation's search reads it from the cache, where an edge list of a few
/// hundred thousand entries had to come from memory.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeGraph {
    /// Columns of the padded grid.
    width: usize,
    /// Per padded position: bit `k` set when it has an edge toward `NEIGHBOURS[k]`.
    edges_out: Vec<u8>,
    /// The length of an edge toward each of [`NEIGHBOURS`].
    lengths: [f32; 8],
    /// Per location: its padded position.
    position_of: Vec<u32>,
    /// Edges (directed).
    edges: usize,
}

const NEIGHBOURS: [(i64, i64); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

impl LatticeGraph {
    /// The graph of a lattice over its free space. Panics on a lattice whose coarse grid,
    /// with its border, has `2^32` positions or more.
    pub fn new(lattice: &Lattice, free: &FreeSpace) -> LatticeGraph {
        let (cw, ch) = lattice.coarse_size();
        let width = cw + 2;
        let padded = |(i, j): (i64, i64)| (j as usize + 1) * width + i as usize + 1;
        let spacing = lattice.spacing_m();
        let lengths =
            NEIGHBOURS.map(|(di, dj)| (spacing * ((di * di + dj * dj) as f64).sqrt()) as f32);
        let mut edges_out = vec![0u8; width * (ch + 2)];
        let mut position_of = Vec::with_capacity(lattice.len());
        let mut edges = 0;
        for id in lattice.ids() {
            let (i, j) = lattice.coarse_of(id);
            let at = padded((i, j));
            position_of.push(
                u32::try_from(at).expect("a lattice's padded grid has fewer than 2^32 positions"),
            );
            let p = lattice.point(id);
            for (k, (di, dj)) in NEIGHBOURS.into_iter().enumerate() {
                if let Some(n) = lattice.at_coarse(i + di, j + dj) {
                    if segment_is_free(free, p, lattice.point(n)) {
                        edges_out[at] |= 1 << k;
                        edges += 1;
                    }
                }
            }
        }
        LatticeGraph {
            width,
            edges_out,
            lengths,
            position_of,
            edges,
        }
    }

    /// Number of directed edges.
    pub fn edges(&self) -> usize {
        self.edges
    }

    /// How far each of [`NEIGHBOURS`] lies from a position on the padded grid.
    fn offsets(&self) -> [isize; 8] {
        NEIGHBOURS.map(|(di, dj)| (dj * self.width as i64 + di) as isize)
    }

    /// Geodesic distance in metres from a location to every location (`f32::INFINITY` where
    /// unreachable).
    pub fn from_location(&self, source: LocationId) -> Vec<f32> {
        self.dijkstra(&[(source.0, 0.0)])
    }

    /// Geodesic distance in metres from a map-frame point to every location. The point is
    /// joined to the locations within two lattice steps it reaches by a free straight segment;
    /// a point outside free space (a robot pressed against a wall) that reaches none is joined
    /// to the nearest location directly.
    pub fn from_point(&self, lattice: &Lattice, free: &FreeSpace, p: Point) -> Vec<f32> {
        let around = lattice.around(lattice.coarse_near(p), 2);
        let mut seeds: Vec<(u32, f32)> = around
            .iter()
            .filter(|&&id| segment_is_free(free, p, lattice.point(id)))
            .map(|&id| (id.0, p.distance(lattice.point(id)) as f32))
            .collect();
        if seeds.is_empty() {
            if let Some(id) = lattice.nearest(p) {
                seeds.push((id.0, p.distance(lattice.point(id)) as f32));
            }
        }
        self.dijkstra(&seeds)
    }

    /// Dijkstra with a [`BucketQueue`] one shortest edge wide, as for cells, over the
    /// padded grid: the distances are a binary heap's bit for bit.
    fn dijkstra(&self, seeds: &[(u32, f32)]) -> Vec<f32> {
        let n = self.position_of.len();
        let mut dist = vec![f32::INFINITY; self.edges_out.len()];
        let seeded = seeds.iter().filter(|&&(id, _)| (id as usize) < n);
        if self.edges == 0 {
            for &(id, d) in seeded {
                let at = self.position_of[id as usize] as usize;
                dist[at] = dist[at].min(d);
            }
            return self.by_location(&dist);
        }
        let (shortest, longest) = (self.lengths[0], self.lengths[4]);
        let mut queue = BucketQueue::new(shortest, longest);
        for &(id, d) in seeded {
            let at = self.position_of[id as usize] as usize;
            if d < dist[at] {
                dist[at] = d;
                queue.push(d, at);
            }
        }
        let (offsets, lengths) = (self.offsets(), self.lengths);
        while let Some((d, u)) = queue.pop() {
            if d > dist[u] {
                continue;
            }
            let out = self.edges_out[u];
            for k in 0..8 {
                if out & (1 << k) == 0 {
                    continue;
                }
                // An edge joins two locations, both on the grid.
                let v = u.wrapping_add_signed(offsets[k]);
                let nd = d + lengths[k];
                if nd < dist[v] {
                    dist[v] = nd;
                    queue.push(nd, v);
                }
            }
        }
        self.by_location(&dist)
    }

    /// The distances of a search over the padded grid, indexed by location.
    fn by_location(&self, dist: &[f32]) -> Vec<f32> {
        self.position_of
            .iter()
            .map(|&at| dist[at as usize])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bucket_queue::{pack, unpack};
    use crate::{DistanceField, GridMap};

    #[test]
    fn lattice_distance_is_close_to_the_cell_geodesic_around_a_wall() {
        // 6 x 4 m at 0.05 m, a wall from the bottom to 3 m at x = 3 m.
        let (w, h) = (120, 80);
        let mut cells = vec![false; w * h];
        for y in 0..60 {
            for x in 58..62 {
                cells[y * w + x] = true;
            }
        }
        let map = GridMap::new(w, h, 0.05, Point::default(), cells).unwrap();
        let free = FreeSpace::inflate(&map, 0.2);
        let lattice = Lattice::new(&free, 0.5);
        let graph = LatticeGraph::new(&lattice, &free);
        let p = Point::new(1.0, 1.0);
        let d = graph.from_point(&lattice, &free, p);
        let field = DistanceField::from_point(&free, p).unwrap();
        for id in lattice.ids() {
            let exact = field.distance(lattice.cell(id));
            if exact.is_finite() {
                assert!(
                    d[id.index()] >= exact / 1.09 - 0.08,
                    "{id:?}: {} < {exact}",
                    d[id.index()]
                );
                assert!(
                    d[id.index()] <= exact * 1.09 + 0.3,
                    "{id:?}: {} vs {exact}",
                    d[id.index()]
                );
            }
        }
        let beyond = lattice.nearest(Point::new(5.0, 1.0)).unwrap();
        assert!(d[beyond.index()] > 6.0, "the path goes around the wall");
    }

    /// The textbook search the bucket queue replaced: a binary heap, exact order, over an
    /// edge list by location read from the lattice itself.
    fn heap_dijkstra(lattice: &Lattice, free: &FreeSpace, seeds: &[(u32, f32)]) -> Vec<f32> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let edges: Vec<Vec<(u32, f32)>> = lattice
            .ids()
            .map(|id| {
                let (i, j) = lattice.coarse_of(id);
                let p = lattice.point(id);
                NEIGHBOURS
                    .iter()
                    .filter_map(|&(di, dj)| lattice.at_coarse(i + di, j + dj))
                    .filter(|&n| crate::visibility::segment_is_free(free, p, lattice.point(n)))
                    .map(|n| (n.0, p.distance(lattice.point(n)) as f32))
                    .collect()
            })
            .collect();
        let mut dist = vec![f32::INFINITY; lattice.len()];
        let mut heap = BinaryHeap::new();
        for &(id, d) in seeds {
            if d < dist[id as usize] {
                dist[id as usize] = d;
                heap.push(Reverse(pack(d, id as usize)));
            }
        }
        while let Some(Reverse(key)) = heap.pop() {
            let (d, u) = unpack(key);
            if d > dist[u] {
                continue;
            }
            for &(v, w) in &edges[u] {
                if d + w < dist[v as usize] {
                    dist[v as usize] = d + w;
                    heap.push(Reverse(pack(d + w, v as usize)));
                }
            }
        }
        dist
    }

    #[test]
    fn the_bucket_queue_gives_the_binary_heaps_distances_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (w, h, spacing) in [(200, 120, 0.5), (150, 150, 0.35)] {
            let cells = (0..w * h).map(|_| rng.random_bool(0.002)).collect();
            let map = GridMap::new(w, h, 0.05, Point::default(), cells).unwrap();
            let free = FreeSpace::inflate(&map, 0.1);
            let lattice = Lattice::new(&free, spacing);
            let graph = LatticeGraph::new(&lattice, &free);
            for _ in 0..8 {
                let p = Point::new(
                    rng.random_range(0.0..w as f64 * 0.05),
                    rng.random_range(0.0..h as f64 * 0.05),
                );
                let fast = graph.from_point(&lattice, &free, p);
                // Seeds far apart too: the search starts at the nearest and takes each in
                // its turn.
                let seeds: Vec<(u32, f32)> = (0..4)
                    .map(|_| {
                        (
                            rng.random_range(0..lattice.len() as u32),
                            rng.random_range(0.0..20.0),
                        )
                    })
                    .collect();
                let bits = |v: &[f32]| v.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&graph.dijkstra(&seeds)),
                    bits(&heap_dijkstra(&lattice, &free, &seeds))
                );
                let around = lattice.around(lattice.coarse_near(p), 2);
                let near: Vec<(u32, f32)> = around
                    .iter()
                    .filter(|&&id| crate::visibility::segment_is_free(&free, p, lattice.point(id)))
                    .map(|&id| (id.0, p.distance(lattice.point(id)) as f32))
                    .collect();
                if !near.is_empty() {
                    assert_eq!(bits(&fast), bits(&heap_dijkstra(&lattice, &free, &near)));
                    assert!(fast.iter().filter(|d| d.is_finite()).count() > 100);
                }
            }
        }
    }
}
