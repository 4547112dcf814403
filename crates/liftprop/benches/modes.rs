//! Natural modes of the example blade (static centrifugal state, assembly,
//! eigensolution) and a Campbell sweep. Target (docs/performance.md): the lowest 10
//! modes of a 20-element blade in ≤ 1 ms.

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::beam::{BeamModel, StaticOptions};
use liftprop::case::{Case, Override};
use liftprop::modal;

fn model(elements: usize) -> (BeamModel, f64) {
    let case =
        Case::example(&[Override::parse(&format!("structure.elements={elements}")).unwrap()])
            .unwrap();
    (BeamModel::from_case(&case), case.operating.omega)
}

fn bench(c: &mut Criterion) {
    for e in [20usize, 60] {
        let (m, omega) = model(e);
        c.bench_function(&format!("modes/10 lowest, {e} elements"), |b| {
            b.iter(|| {
                modal::natural_modes(black_box(&m), omega, 10, StaticOptions::default()).unwrap()
            })
        });
    }
    // Fine meshes: the Krylov method must not fall back to the dense one
    // (which took > 100 s and 7.4 GB at 2000 elements).
    let mut fine = c.benchmark_group("modes fine mesh");
    fine.sample_size(10);
    for e in [200usize, 2000] {
        let (m, omega) = model(e);
        fine.bench_function(format!("10 lowest, {e} elements"), |b| {
            b.iter(|| {
                modal::natural_modes(black_box(&m), omega, 10, StaticOptions::default()).unwrap()
            })
        });
    }
    fine.finish();
    let (m20, omega) = model(20);
    c.bench_function("modes/static centrifugal state, 20 elements", |b| {
        b.iter(|| {
            m20.static_equilibrium(omega, None, StaticOptions::default())
                .unwrap()
        })
    });
    let st = m20
        .static_equilibrium(omega, None, StaticOptions::default())
        .unwrap();
    let (k, mm) = (m20.stiffness_about(&st), m20.mass());
    c.bench_function("modes/eigensolution only (Krylov), 20 elements", |b| {
        b.iter(|| modal::eigenpairs(black_box(&k), &mm, 10).unwrap())
    });
    c.bench_function("modes/eigensolution only (dense), 20 elements", |b| {
        b.iter(|| modal::eigenpairs_dense(black_box(&k), &mm, 10).unwrap())
    });
    let case = Case::example(&[]).unwrap();
    c.bench_function("modes/model from case + matrices, 20 elements", |b| {
        b.iter(|| {
            let m = BeamModel::from_case(black_box(&case));
            (m.mass(), m.rotating_stiffness(209.0))
        })
    });
    let (m, omega) = model(20);
    let speeds: Vec<f64> = (0..50).map(|i| 1.2 * omega * i as f64 / 49.0).collect();
    let mut g = c.benchmark_group("campbell");
    g.sample_size(20);
    g.bench_function("50 speeds, 8 modes, 20 elements", |b| {
        b.iter(|| {
            modal::campbell(&m, black_box(&speeds), 8, StaticOptions::default(), &|| {}).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
