//! The clearance field: the Euclidean distance from every cell to the nearest occupied cell.
//!
//! Computed with the exact two-pass squared-distance transform of Felzenszwalb and
//! Huttenlocher (linear in the number of cells), not by scanning a disc around every cell.
//! The border of the map counts as occupied: a cell next to the edge has the clearance of a
//! cell next to a wall, because a robot cannot leave the map.

use crate::{Cell, GridMap, Point};

/// Distance in metres from each cell's centre to the centre of the nearest occupied cell
/// (the cells just outside the map count as occupied). Occupied cells have clearance 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    metres: Vec<f32>,
}

impl Clearance {
    /// The clearance field of a map.
    pub fn of(map: &GridMap) -> Clearance {
        let (w, h) = (map.width(), map.height());
        // Pad by one occupied cell on every side so that the map edge acts as a wall.
        let (pw, ph) = (w + 2, h + 2);
        let mut sq = vec![f64::INFINITY; pw * ph];
        for y in 0..ph {
            for x in 0..pw {
                let border = x == 0 || y == 0 || x == pw - 1 || y == ph - 1;
                if border || map.cells()[(y - 1) * w + (x - 1)] {
                    sq[y * pw + x] = 0.0;
                }
            }
        }
        let n = pw.max(ph);
        let mut scratch = Scratch::new(n);
        let mut line = vec![0.0f64; n];
        // Columns first, then rows.
        for x in 0..pw {
            for y in 0..ph {
                line[y] = sq[y * pw + x];
            }
            scratch.transform(&line[..ph]);
            for y in 0..ph {
                sq[y * pw + x] = scratch.out[y];
            }
        }
        for y in 0..ph {
            scratch.transform(&sq[y * pw..(y + 1) * pw]);
            sq[y * pw..(y + 1) * pw].copy_from_slice(&scratch.out[..pw]);
        }
        let res = map.resolution();
        let mut metres = Vec::with_capacity(w * h);
        for y in 1..=h {
            for x in 1..=w {
                metres.push((sq[y * pw + x].sqrt() * res) as f32);
            }
        }
        Clearance {
            width: w,
            height: h,
            resolution: res,
            origin: map.origin(),
            metres,
        }
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Clearance of every cell in metres, row-major from the bottom row.
    pub fn as_slice(&self) -> &[f32] {
        &self.metres
    }

    /// Clearance of a cell in metres; 0 off the map.
    pub fn at(&self, cell: Cell) -> f32 {
        if (cell.x as usize) < self.width && (cell.y as usize) < self.height {
            self.metres[cell.y as usize * self.width + cell.x as usize]
        } else {
            0.0
        }
    }

    /// Clearance of the cell at signed indices; 0 off the map.
    pub fn at_xy(&self, x: i64, y: i64) -> f32 {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return 0.0;
        }
        self.metres[y as usize * self.width + x as usize]
    }

    /// Clearance of the cell containing a map-frame point; 0 off the map.
    pub fn at_point(&self, p: Point) -> f32 {
        let fx = ((p.x - self.origin.x) / self.resolution).floor();
        let fy = ((p.y - self.origin.y) / self.resolution).floor();
        if fx < 0.0 || fy < 0.0 || fx >= self.width as f64 || fy >= self.height as f64 {
            return 0.0;
        }
        self.at(Cell::new(fx as u32, fy as u32))
    }
}

/// Buffers of the one-dimensional lower-envelope transform.
struct Scratch {
    out: Vec<f64>,
    v: Vec<usize>,
    z: Vec<f64>,
}

impl Scratch {
    fn new(n: usize) -> Self {
        Self {
            out: vec![0.0; n],
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// `out[q] = min_p (q - p)^2 + f[p]`, the lower envelope of parabolas rooted at the
    /// finite entries of `f`. An all-infinite line stays infinite.
    fn transform(&mut self, f: &[f64]) {
        let n = f.len();
        let mut k: usize = 0;
        let mut any = false;
        for q in 0..n {
            if !f[q].is_finite() {
                continue;
            }
            if !any {
                any = true;
                self.v[0] = q;
                self.z[0] = f64::NEG_INFINITY;
                self.z[1] = f64::INFINITY;
                continue;
            }
            // z[0] is minus infinity, so the loop stops at k = 0 at the latest.
            let mut s;
            loop {
                let p = self.v[k];
                s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
                if s <= self.z[k] {
                    k -= 1;
                } else {
                    break;
                }
            }
            k += 1;
            self.v[k] = q;
            self.z[k] = s;
            self.z[k + 1] = f64::INFINITY;
        }
        if !any {
            self.out[..n].fill(f64::INFINITY);
            return;
        }
        let mut k = 0;
        for q in 0..n {
            while self.z[k + 1] < q as f64 {
                k += 1;
            }
            let p = self.v[k];
            let d = q as f64 - p as f64;
            self.out[q] = d * d + f[p];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(map: &GridMap, cell: Cell) -> f32 {
        let (w, h) = (map.width() as i64, map.height() as i64);
        let mut best = f64::INFINITY;
        for y in -1..=h {
            for x in -1..=w {
                if map.is_occupied_xy(x, y) {
                    let d = ((x - cell.x as i64) as f64).hypot((y - cell.y as i64) as f64);
                    best = best.min(d);
                }
            }
        }
        (best * map.resolution()) as f32
    }

    #[test]
    fn the_map_edge_counts_as_a_wall() {
        let map = GridMap::new(5, 5, 0.1, Point::default(), vec![false; 25]).unwrap();
        let c = Clearance::of(&map);
        assert!((c.at(Cell::new(2, 2)) - 0.3).abs() < 1e-6);
        assert!((c.at(Cell::new(0, 3)) - 0.1).abs() < 1e-6);
        assert_eq!(c.at(Cell::new(9, 9)), 0.0);
    }

    proptest! {
        #[test]
        fn matches_a_brute_force_scan(cells in proptest::collection::vec(proptest::bool::weighted(0.1), 12 * 9)) {
            let map = GridMap::new(12, 9, 0.05, Point::default(), cells).unwrap();
            let c = Clearance::of(&map);
            for i in 0..map.len() {
                let cell = map.cell_at(i);
                prop_assert!((c.at(cell) - brute(&map, cell)).abs() < 1e-5, "cell {:?}", cell);
            }
        }
    }
}
