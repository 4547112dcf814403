//! The transient reference of the example: 6 revolutions at 360 steps per
//! revolution (the paper: 30 s), full polars and the linear variant, each
//! quasi-steady and with R. T. Jones's aerodynamic states
//! (`analysis.unsteady = "jones"`, issue 18: target ≤ 0.25 s).

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::beam::BeamModel;
use liftprop::case::{Case, Override};
use liftprop::transient::{self, Aero, LoadProjection, TransientOptions};
use liftprop::{airfoil, modal, steady};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("transient");
    group.sample_size(10);
    for (name, aero, unsteady) in [
        ("full polars", Aero::Full, "quasi-steady"),
        ("linear (--aero linear)", Aero::Linear, "quasi-steady"),
        ("full polars, jones", Aero::Full, "jones"),
        ("linear (--aero linear), jones", Aero::Linear, "jones"),
    ] {
        // The paper's load projection (between the nodes), as these rows
        // have always been measured.
        let set = [
            Override::parse(&format!("analysis.unsteady=\"{unsteady}\"")).unwrap(),
            Override::parse("analysis.linearisation=\"paper\"").unwrap(),
        ];
        let case = Case::example(&set).unwrap();
        let polars = airfoil::load(&case).unwrap();
        let model = BeamModel::from_case(&case);
        let state =
            steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
        let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
        let options = TransientOptions {
            aero,
            min_revolutions: 6,
            fixed: true,
            projection: liftprop::analyses::projection_of(&case),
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
    // As `liftprop transient` runs the example with `jones`: loads between
    // the nodes (the projection of the paper's linearisation), full polars,
    // until periodic (5 revolutions).
    let set = Override::parse("analysis.unsteady=\"jones\"").unwrap();
    let case = Case::example(&[set]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
    let options = TransientOptions {
        projection: LoadProjection::Nodes,
        ..TransientOptions::from_case(&case)
    };
    group.bench_function(
        "the example until periodic, nodes, full polars, jones",
        |b| {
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
        },
    );
    // As `liftprop transient` runs the example with the defaults (exact
    // linearisation: loads from the sections; Jones's states), until periodic.
    let case = Case::example(&[]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
    let options = TransientOptions {
        projection: liftprop::analyses::projection_of(&case),
        ..TransientOptions::from_case(&case)
    };
    group.bench_function(
        "the example until periodic, defaults (sections, jones)",
        |b| {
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
        },
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
