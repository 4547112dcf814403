//! The rigid steady state of the example (blade element theory with the
//! uniform inflow of (28), 40 sections, XFOIL polars), and polar loading.

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::case::{Case, Override};
use liftprop::{airfoil, steady};

fn bench(c: &mut Criterion) {
    let case = Case::example(&[]).unwrap();
    c.bench_function("steady/load built-in polars (20 XFOIL files)", |b| {
        b.iter(|| airfoil::load(black_box(&case)).unwrap())
    });
    let polars = airfoil::load(&case).unwrap();
    c.bench_function("steady/rigid, uniform inflow (28), 40 sections", |b| {
        b.iter(|| steady::rigid(black_box(&case), &polars).unwrap())
    });
    let model = liftprop::beam::BeamModel::from_case(&case);
    c.bench_function(
        "steady/aeroelastic equilibrium, 20 elements, 40 sections",
        |b| {
            b.iter(|| {
                steady::elastic(
                    black_box(&case),
                    &polars,
                    &model,
                    steady::ElasticOptions::default(),
                )
                .unwrap()
            })
        },
    );
    let bemt = Case::example(&[Override::parse("analysis.steady_inflow=bemt").unwrap()]).unwrap();
    c.bench_function("steady/rigid, BEMT, 40 sections", |b| {
        b.iter(|| steady::rigid(black_box(&bemt), &polars).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
