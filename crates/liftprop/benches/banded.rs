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

/// A symmetric banded matrix like a blade's stiffness: diagonally dominant,
/// or shifted by `shift` times the identity (indefinite, as K − σM in the
/// Lanczos method).
fn symmetric(n: usize, k: usize, shift: f64) -> BandMatrix<f64> {
    let mut a = BandMatrix::zeros(n, k, k);
    for j in 0..n {
        a.set(j, j, 4.0 * k as f64 * (1.0 + j as f64 / n as f64) - shift);
        for i in j + 1..(j + k + 1).min(n) {
            let v = 1.0 / (1.0 + (i - j) as f64) + 0.1 * ((i + 2 * j) as f64).sin();
            a.set(i, j, v);
            a.set(j, i, v);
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
    // The Lanczos kernels (LDLᵀ of the shifted stiffness, its solves, the
    // mass products) and the real LU of the static equilibrium, 126 DOFs.
    let n = 126;
    let a = symmetric(n, 11, 60.0);
    let x: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
    let mut g = c.benchmark_group("banded real, 126 DOFs");
    g.bench_function("mul_vec", |bench| {
        bench.iter(|| black_box(&a).mul_vec(black_box(&x)))
    });
    g.bench_function("LDLT", |bench| bench.iter(|| black_box(&a).ldlt().unwrap()));
    let f = a.ldlt().unwrap();
    g.bench_function("LDLT solve", |bench| {
        bench.iter(|| {
            let mut y = x.clone();
            f.solve_in_place(black_box(&mut y));
            y
        })
    });
    let d = symmetric(n, 11, 0.0);
    g.bench_function("LU + solve", |bench| {
        bench.iter(|| black_box(d.clone()).lu().unwrap().solve(black_box(&x)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
