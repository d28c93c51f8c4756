//! One advice message on a sparse kernel, in nanoseconds per nonzero, on the f32 kernel and
//! on the compact one (four bytes per nonzero), against a plain dense matrix-vector product.
//!
//! Kernels have `L` states and `k` nonzeros per row, with columns either clustered around
//! the row's own index (as chain-of-sight's psi: a location advises locations near its
//! target) or drawn uniformly at random.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mrbp_bp::{advice, CompactKernel, SparseKernel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `states x states` kernel with `per_row` distinct columns per row.
fn kernel(states: usize, per_row: usize, clustered: bool, seed: u64) -> SparseKernel {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rows = (0..states).map(|row| {
        let cols: Vec<u32> = if clustered {
            // A window of 2 per_row states around the row, every other one taken at random.
            let start = row.saturating_sub(per_row).min(states - 2 * per_row);
            let mut picked = Vec::with_capacity(per_row);
            let mut c = start;
            while picked.len() < per_row {
                if rng.random_bool(0.5) || (start + 2 * per_row - c) <= per_row - picked.len() {
                    picked.push(c as u32);
                }
                c += 1;
            }
            picked
        } else {
            let mut picked: Vec<u32> = (0..per_row)
                .map(|_| rng.random_range(0..states as u32))
                .collect();
            picked.sort_unstable();
            picked.dedup();
            picked
        };
        let weights: Vec<(u32, f32)> = cols
            .into_iter()
            .map(|c| (c, rng.random_range(0.01f32..1.0)))
            .collect();
        weights
    });
    // Columns are below `states` by construction.
    SparseKernel::from_rows(states, rows).expect("columns in range")
}

fn cavity(states: usize, seed: u64) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..states).map(|_| rng.random_range(0.0f32..1.0)).collect()
}

fn sparse(c: &mut Criterion) {
    let mut group = c.benchmark_group("advice_sparse");
    group.sample_size(10);
    for (states, per_row) in [(10_000usize, 100usize), (100_000, 300)] {
        for clustered in [true, false] {
            let psi = kernel(states, per_row, clustered, 1);
            let h = cavity(states, 2);
            let layout = if clustered { "clustered" } else { "random" };
            group.throughput(Throughput::Elements(psi.nonzeros() as u64));
            group.bench_with_input(
                BenchmarkId::new(layout, format!("L{states}_k{per_row}")),
                &psi,
                |b, psi| b.iter(|| advice(black_box(&h), psi, None)),
            );
            let compact = CompactKernel::new(&psi);
            group.bench_with_input(
                BenchmarkId::new(format!("{layout} compact"), format!("L{states}_k{per_row}")),
                &compact,
                |b, psi| b.iter(|| advice(black_box(&h), psi, None)),
            );
            println!(
                "{layout} L={states} k={per_row}: {} nonzeros, {:.2} bytes per nonzero (f32), {:.2} (compact)",
                psi.nonzeros(),
                psi.memory_bytes() as f64 / psi.nonzeros() as f64,
                compact.memory_bytes() as f64 / compact.nonzeros() as f64
            );
        }
    }
    group.finish();
}

/// `out(j) = sum_i h(i) m(i, j)` over a dense row-major matrix.
fn dense_transposed(h: &[f32], matrix: &[f32], out: &mut [f32]) {
    out.fill(0.0);
    for (&hi, row) in h.iter().zip(matrix.chunks_exact(out.len())) {
        for (o, &m) in out.iter_mut().zip(row) {
            *o += hi * m;
        }
    }
}

fn dense(c: &mut Criterion) {
    let states = 2_000;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let matrix: Vec<f32> = (0..states * states)
        .map(|_| rng.random_range(0.0f32..1.0))
        .collect();
    let h = cavity(states, 4);
    let mut out = vec![0.0f32; states];
    let mut group = c.benchmark_group("advice_dense");
    group.throughput(Throughput::Elements((states * states) as u64));
    group.bench_function("L2000", |b| {
        b.iter(|| dense_transposed(black_box(&h), &matrix, &mut out))
    });
    group.finish();
}

criterion_group!(benches, sparse, dense);
criterion_main!(benches);
