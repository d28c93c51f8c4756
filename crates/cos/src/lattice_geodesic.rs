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

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::visibility::segment_is_free;
use crate::{FreeSpace, Lattice, LocationId, Point};

/// The lattice graph: for every location, its free straight edges to lattice neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeGraph {
    starts: Vec<u32>,
    targets: Vec<u32>,
    weights: Vec<f32>,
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
        LatticeGraph {
            starts,
            targets,
            weights,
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

    fn dijkstra(&self, seeds: &[(u32, f32)]) -> Vec<f32> {
        let n = self.starts.len() - 1;
        let mut dist = vec![f32::INFINITY; n];
        let mut heap = BinaryHeap::new();
        for &(id, d) in seeds {
            if (id as usize) < n && d < dist[id as usize] {
                dist[id as usize] = d;
                heap.push(Reverse(((d.to_bits() as u64) << 32) | id as u64));
            }
        }
        while let Some(Reverse(key)) = heap.pop() {
            let d = f32::from_bits((key >> 32) as u32);
            let u = (key & 0xffff_ffff) as usize;
            if d > dist[u] {
                continue;
            }
            let (a, b) = (self.starts[u] as usize, self.starts[u + 1] as usize);
            for (&v, &w) in self.targets[a..b].iter().zip(&self.weights[a..b]) {
                let nd = d + w;
                if nd < dist[v as usize] {
                    dist[v as usize] = nd;
                    heap.push(Reverse(((nd.to_bits() as u64) << 32) | v as u64));
                }
            }
        }
        dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
}
