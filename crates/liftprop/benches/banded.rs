//! The banded solves behind every analysis stage: a blade of 20 Timoshenko
//! elements has 120 free DOFs and half-bandwidth 11 (two nodes of 6 DOFs).

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use liftprop::banded::BandMatrix;
use num_complex::Complex64;

/// A diagonally dominant banded matrix with smooth, deterministic entries.
fn matrix(n: usize, k: usize) -> BandMatrix<Complex64> {
    let mut a = BandMatrix::zeros(n, k, k);
    for j in 0..n {
        for i in j.saturating_sub(k)..(j + k + 1).min(n) {
            let d = i.abs_diff(j) as f64;
            let v = if i == j {
                Complex64::new(4.0 * k as f64, 0.3)
            } else {
                Complex64::new(1.0 / (1.0 + d), 0.1 * ((i + 2 * j) as f64).sin())
            };
            a.set(i, j, v);
        }
    }
    a
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("banded complex LU + solve");
    for elements in [20usize, 60] {
        let n = 6 * elements;
        let a = matrix(n, 11);
        let b: Vec<Complex64> = (0..n).map(|i| Complex64::new(i as f64, 1.0)).collect();
        g.bench_with_input(BenchmarkId::new("free DOFs", n), &n, |bench, _| {
            bench.iter(|| black_box(a.clone()).lu().unwrap().solve(black_box(&b)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
