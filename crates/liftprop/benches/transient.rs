//! The transient reference of the example: 6 revolutions at 360 steps per
//! revolution (the paper: 30 s), full polars and the linear variant.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::transient::{self, Aero, TransientOptions};
use liftprop::{airfoil, modal, steady};

fn bench(c: &mut Criterion) {
    let case = Case::example(&[]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
    let mut group = c.benchmark_group("transient");
    group.sample_size(10);
    for (name, aero) in [
        ("full polars", Aero::Full),
        ("linear (--aero linear)", Aero::Linear),
    ] {
        let options = TransientOptions {
            aero,
            min_revolutions: 6,
            fixed: true,
            ..TransientOptions::from_case(&case)
        };
        group.bench_function(format!("6 revolutions x 360 steps, {name}"), |b| {
            b.iter(|| {
                transient::solve(
                    black_box(&case),
                    &polars,
                    &model,
                    &state,
                    &modes.modes,
                    options,
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
