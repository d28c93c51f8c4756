//! Geodesic distance on the location lattice, for the distance factor `D` of `phi`.
//!
//! `D` must be recomputed whenever a robot moves, and a full-resolution [`DistanceField`]
//! (hundreds of thousands of cells) per observation is too slow for a simulator running
//! several robots faster than real time. So the distance is computed on the lattice graph:
//! the nodes are the locations, each joined to its 8 lattice neighbours when the straight
//! segment between them lies in free space, weighted by its length; the robot's position is
//! joined to the locations within two lattice steps that it reaches by a free straight
//! segment. Dijkstra over a few thousand nodes takes well under a millisecond. Paths bend
//! only at locations, in 8 lattice directions, so the distances differ from the cell-level
//! geodesic by a few percent (tested against [`DistanceField`] around a wall).
//!
//! [`DistanceField`]: crate::DistanceField

use crate::bucket_queue::BucketQueue;
use crate::visibility::segment_is_free;
use crate::{FreeSpace, Lattice, LocationId, Point};

/// The lattice graph: for every location, its free straight edges to lattice neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeGraph {
    starts: Vec<u32>,
    targets: Vec<u32>,
    weights: Vec<f32>,
    /// The shortest edge, the width of a bucket of the search's queue.
    shortest: f32,
    /// The longest edge.
    longest: f32,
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
    /// The graph of a lattice over its free space.
    pub fn new(lattice: &Lattice, free: &FreeSpace) -> LatticeGraph {
        let mut starts = Vec::with_capacity(lattice.len() + 1);
        let (mut targets, mut weights) = (Vec::new(), Vec::new());
        starts.push(0);
        for id in lattice.ids() {
            let (i, j) = lattice.coarse_of(id);
            let p = lattice.point(id);
            for (di, dj) in NEIGHBOURS {
                if let Some(n) = lattice.at_coarse(i + di, j + dj) {
                    let q = lattice.point(n);
                    if segment_is_free(free, p, q) {
                        targets.push(n.0);
                        weights.push(p.distance(q) as f32);
                    }
                }
            }
            starts.push(targets.len() as u32);
        }
        let shortest = weights.iter().copied().fold(f32::INFINITY, f32::min);
        let longest = weights.iter().copied().fold(0.0, f32::max);
        LatticeGraph {
            starts,
            targets,
            weights,
            shortest,
            longest,
        }
    }

    /// Number of directed edges.
    pub fn edges(&self) -> usize {
        self.targets.len()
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

    /// Dijkstra with a [`BucketQueue`] one shortest edge wide, as for cells: the distances
    /// are a binary heap's bit for bit.
    fn dijkstra(&self, seeds: &[(u32, f32)]) -> Vec<f32> {
        let n = self.starts.len() - 1;
        let mut dist = vec![f32::INFINITY; n];
        if self.edges() == 0 {
            for &(id, d) in seeds {
                if let Some(slot) = dist.get_mut(id as usize) {
                    *slot = slot.min(d);
                }
            }
            return dist;
        }
        let mut queue = BucketQueue::new(self.shortest, self.longest);
        for &(id, d) in seeds {
            if (id as usize) < n && d < dist[id as usize] {
                dist[id as usize] = d;
                queue.push(d, id as usize);
            }
        }
        while let Some((d, u)) = queue.pop() {
            if d > dist[u] {
                continue;
            }
            let (a, b) = (self.starts[u] as usize, self.starts[u + 1] as usize);
            for (&v, &w) in self.targets[a..b].iter().zip(&self.weights[a..b]) {
                let nd = d + w;
                if nd < dist[v as usize] {
                    dist[v as usize] = nd;
                    queue.push(nd, v as usize);
                }
            }
        }
        dist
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

    /// The textbook search the bucket queue replaced: a binary heap, exact order.
    fn heap_dijkstra(graph: &LatticeGraph, seeds: &[(u32, f32)]) -> Vec<f32> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut dist = vec![f32::INFINITY; graph.starts.len() - 1];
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
            let (a, b) = (graph.starts[u] as usize, graph.starts[u + 1] as usize);
            for (&v, &w) in graph.targets[a..b].iter().zip(&graph.weights[a..b]) {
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
                    bits(&heap_dijkstra(&graph, &seeds))
                );
                let around = lattice.around(lattice.coarse_near(p), 2);
                let near: Vec<(u32, f32)> = around
                    .iter()
                    .filter(|&&id| crate::visibility::segment_is_free(&free, p, lattice.point(id)))
                    .map(|&id| (id.0, p.distance(lattice.point(id)) as f32))
                    .collect();
                if !near.is_empty() {
                    assert_eq!(bits(&fast), bits(&heap_dijkstra(&graph, &near)));
                    assert!(fast.iter().filter(|d| d.is_finite()).count() > 100);
                }
            }
        }
    }
}
