//! Benchmarks: cell Dijkstra on 1000 x 1000 (plain and wall-cost weighted), 8 m sight lines, lattice geodesic, psi builds.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use mrbp_cos::{
    build_psi, floor, sees, Cell, ChainOfSight, Clearance, CosParams, DistanceField, FreeSpace,
    GridMap, Lattice, LatticeGraph, Point, PsiTarget, WallCost, WallCostParams,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A `side x side` map at 0.05 m per cell with random 1 m blocks on a `density` of it.
fn blocks(side: usize, density: f64, seed: u64) -> GridMap {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut cells = vec![false; side * side];
    for by in 0..side / 20 {
        for bx in 0..side / 20 {
            if rng.random_bool(density) {
                for y in by * 20..by * 20 + 20 {
                    for x in bx * 20..bx * 20 + 20 {
                        cells[y * side + x] = true;
                    }
                }
            }
        }
    }
    GridMap::new(side, side, 0.05, Point::default(), cells).expect("valid size")
}

fn dijkstra(c: &mut Criterion) {
    let map = blocks(1000, 0.1, 1);
    let free = FreeSpace::inflate(&map, 0.2);
    let source = (0..map.len())
        .map(|i| map.cell_at(i))
        .find(|&c| free.is_free(c) && c.x > 400 && c.y > 400)
        .unwrap_or(Cell::new(500, 500));
    // Every reachable cell is settled: the throughput is settled cells per second.
    let settled = DistanceField::from_cell(&free, source)
        .as_slice()
        .iter()
        .filter(|d| d.is_finite())
        .count();
    eprintln!("dijkstra 1000x1000: {settled} settled cells");
    let mut group = c.benchmark_group("dijkstra");
    group.throughput(Throughput::Elements(settled as u64));
    group.bench_function("1000x1000", |b| {
        b.iter(|| DistanceField::from_cell(black_box(&free), source))
    });
    // The same search with the wall cost of route plans (every step times the cost of the
    // cell it enters).
    let cost = WallCost::of(&free, WallCostParams::default());
    group.bench_function("1000x1000 weighted", |b| {
        b.iter(|| DistanceField::weighted(black_box(&free), &cost, source))
    });
    group.finish();
}

fn line_of_sight(c: &mut Criterion) {
    let map = floor();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let segs: Vec<(Point, Point)> = (0..1000)
        .map(|_| {
            let a = Point::new(rng.random_range(1.0..39.0), rng.random_range(1.0..19.0));
            let t: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            (a, Point::new(a.x + 8.0 * t.cos(), a.y + 8.0 * t.sin()))
        })
        .collect();
    c.bench_function("sees 8 m x1000 (floor)", |b| {
        b.iter(|| segs.iter().filter(|(a, p)| sees(&map, *a, *p, 8.0)).count())
    });
}

fn lattice_geodesic(c: &mut Criterion) {
    let model = ChainOfSight::build(floor(), Point::new(2.0, 10.0), CosParams::default(), None)
        .expect("the floor's start is valid");
    c.bench_function("observe (lattice geodesic, floor)", |b| {
        b.iter(|| model.observe(black_box(Point::new(20.0, 10.0)), None, Vec::new()))
    });
    // A 100 m map of blocks at 0.05 m, its lattice at 0.5 m (tens of thousands of locations,
    // as the 500-robot run's): the search is bound by reading the graph's edges.
    let big = blocks(2000, 0.35, 3);
    let free = FreeSpace::inflate(&big, CosParams::default().robot_radius_m);
    let lattice = Lattice::new(&free, CosParams::default().spacing_m);
    let graph = LatticeGraph::new(&lattice, &free);
    eprintln!(
        "2000x2000: {} locations, {} edges",
        lattice.len(),
        graph.edges()
    );
    c.bench_function("lattice geodesic, 2000x2000", |b| {
        b.iter(|| graph.from_point(&lattice, &free, black_box(Point::new(50.5, 50.5))))
    });
}

fn psi(c: &mut Criterion) {
    let params = CosParams::default();
    let prep_with = |map: &GridMap, start: Point, params: &CosParams| {
        let free = FreeSpace::inflate(map, params.robot_radius_m);
        let lattice = Lattice::new(&free, params.spacing_m);
        let field = DistanceField::from_point(&free, start).expect("start on the map");
        let d: Vec<f32> = lattice
            .ids()
            .map(|id| field.distance(lattice.cell(id)))
            .collect();
        let _ = LatticeGraph::new(&lattice, &free);
        (lattice, d)
    };
    let prep = |map: &GridMap, start: Point| prep_with(map, start, &params);
    let map = floor();
    let start = Point::new(2.0, 10.0);
    let (lattice, d) = prep(&map, start);
    let mut group = c.benchmark_group("psi");
    group.sample_size(10);
    let clearance = Clearance::of(&map);
    // The tuned variant's target rule adds a breadth-first search over planning links.
    let fewest = CosParams {
        psi_target: PsiTarget::FewestLinks,
        ..params
    };
    group.bench_function("floor", |b| {
        b.iter(|| build_psi(&map, &clearance, &lattice, start, &d, &params))
    });
    group.bench_function("floor, fewest links", |b| {
        b.iter(|| build_psi(&map, &clearance, &lattice, start, &d, &fewest))
    });
    let big = blocks(2000, 0.35, 3);
    let start = Point::new(50.5, 50.5);
    let (lattice, d) = prep(&big, start);
    eprintln!("2000x2000: {} locations", lattice.len());
    let clearance = Clearance::of(&big);
    group.bench_function("2000x2000", |b| {
        b.iter(|| build_psi(&big, &clearance, &lattice, start, &d, &params))
    });
    group.bench_function("2000x2000, fewest links", |b| {
        b.iter(|| build_psi(&big, &clearance, &lattice, start, &d, &fewest))
    });
    // The same map on a lattice twice as fine: four times the locations.
    let fine = CosParams {
        spacing_m: params.spacing_m / 2.0,
        ..params
    };
    let (lattice, d) = prep_with(&big, start, &fine);
    eprintln!(
        "2000x2000 at {} m: {} locations",
        fine.spacing_m,
        lattice.len()
    );
    group.bench_function("2000x2000 fine lattice", |b| {
        b.iter(|| build_psi(&big, &clearance, &lattice, start, &d, &fine))
    });
    // Sparser blocks on the fine lattice: at least 100,000 locations.
    let open = blocks(2000, 0.2, 3);
    let inflated = FreeSpace::inflate(&open, fine.robot_radius_m);
    let start = (0..open.len())
        .map(|i| open.cell_at(i))
        .find(|&c| inflated.is_free(c) && c.x >= 1000 && c.y >= 1000)
        .map_or(start, |c| open.center_of(c));
    let (lattice, d) = prep_with(&open, start, &fine);
    eprintln!(
        "2000x2000, sparser blocks, at {} m: {} locations",
        fine.spacing_m,
        lattice.len()
    );
    let clearance = Clearance::of(&open);
    group.bench_function("2000x2000 fine lattice, 100k locations", |b| {
        b.iter(|| build_psi(&open, &clearance, &lattice, start, &d, &fine))
    });
    group.finish();
}

criterion_group!(benches, dijkstra, line_of_sight, lattice_geodesic, psi);
criterion_main!(benches);
