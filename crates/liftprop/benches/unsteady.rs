//! The harmonic response and the damped modes of the example with unsteady
//! aerodynamics (issue 18, item 7: the complete harmonic result with
//! `theodorsen` ≤ 0.4 ms), beside the quasi-steady ones.

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::beam::BeamModel;
use liftprop::case::{Case, Override};
use liftprop::harmonic::{self, HarmonicOptions};
use liftprop::typical_section::TypicalSection;
use liftprop::unsteady::{self, Unsteady};
use liftprop::{airfoil, modal, steady};

fn bench(c: &mut Criterion) {
    for model in ["quasi-steady", "theodorsen", "jones"] {
        let set = Override::parse(&format!("analysis.unsteady=\"{model}\"")).unwrap();
        let case = Case::example(&[set]).unwrap();
        let polars = airfoil::load(&case).unwrap();
        let beam = BeamModel::from_case(&case);
        let state =
            steady::elastic(&case, &polars, &beam, steady::ElasticOptions::default()).unwrap();
        let modes = modal::natural_modes_about(&beam, state.structure.clone(), 10).unwrap();
        let options = HarmonicOptions::from_case(&case);
        c.bench_function(&format!("unsteady/harmonic complete 1..5P, {model}"), |b| {
            b.iter(|| {
                harmonic::solve(
                    black_box(&case),
                    &polars,
                    &beam,
                    &state,
                    &modes.modes,
                    options,
                )
                .unwrap()
            })
        });
        let r = harmonic::solve(&case, &polars, &beam, &state, &modes.modes, options).unwrap();
        let unsteady = case.analysis.unsteady;
        c.bench_function(&format!("unsteady/damped modes (10 modes), {model}"), |b| {
            b.iter(|| {
                unsteady::damped_modes(black_box(&r), &beam, &modes.modes, 1.225, unsteady).unwrap()
            })
        });
    }
    c.bench_function(
        "unsteady/typical section flutter speed, p-k with C(k)",
        |b| {
            b.iter(|| {
                black_box(TypicalSection::HODGES_PIERCE)
                    .flutter(Unsteady::Theodorsen, 0.05, 4.0)
                    .unwrap()
            })
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
