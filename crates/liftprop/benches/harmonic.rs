//! The harmonic response of the example (the paper's method: 50 ms in the
//! paper), 1..5P, including the Fourier analysis of the inflow and the matrix
//! assembly, about a given steady aeroelastic state and its modes; and the
//! damped aeroelastic modes and the complete pipeline.

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::harmonic::{self, HarmonicOptions};
use liftprop::{airfoil, modal, steady};

fn bench(c: &mut Criterion) {
    // The paper's method (the README's "paper" rows and issue 16's targets)
    // and the defaults (exact linearisation, Jones's unsteady aerodynamics).
    for (variant, sets) in [
        (
            "paper",
            &[
                "analysis.linearisation=\"paper\"",
                "analysis.unsteady=\"quasi-steady\"",
            ][..],
        ),
        ("defaults", &[][..]),
        (
            "defaults + periodic coupling",
            &["analysis.periodic_coupling=true"][..],
        ),
    ] {
        variant_bench(c, variant, sets);
    }
}

fn variant_bench(c: &mut Criterion, variant: &str, sets: &[&str]) {
    let o: Vec<liftprop::case::Override> = sets
        .iter()
        .map(|s| liftprop::case::Override::parse(s).unwrap())
        .collect();
    let case = Case::example(&o).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
    let options = HarmonicOptions::from_case(&case);
    c.bench_function(
        &format!(
            "harmonic/response 1..5P (amplitudes incl. FFT and assembly), 20 elements, {variant}"
        ),
        |b| {
            b.iter(|| {
                harmonic::response(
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
    c.bench_function(&format!("harmonic/complete 1..5P (with loads, hub loads, DEF, magnification, warnings), {variant}"),
        |b| {
            b.iter(|| {
                harmonic::solve(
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
    let one = HarmonicOptions {
        harmonics: 1,
        ..options
    };
    c.bench_function(
        &format!("harmonic/response 1P only (amplitudes), {variant}"),
        |b| {
            b.iter(|| {
                harmonic::response(black_box(&case), &polars, &model, &state, &modes.modes, one)
                    .unwrap()
            })
        },
    );
    let refs = harmonic::node_references(&case, &polars, &model, &state);
    let d = harmonic::node_derivatives(&refs, case.operating.rho);
    let rayleigh = harmonic::Rayleigh::from_case(case.structure.damping, &modes.modes).unwrap();
    let system = harmonic::DynamicSystem::of_model(
        &model,
        model.mass(),
        model.stiffness_about(&state.structure),
        harmonic::aero_stiffness(&model, &d),
        harmonic::aero_damping(&model, &d),
        rayleigh,
    );
    if variant == "paper" {
        c.bench_function(
            "harmonic/damped aeroelastic modes (10 modes), quasi-steady",
            |b| {
                b.iter(|| {
                    harmonic::aeroelastic_modes(
                        black_box(&system),
                        &modes.modes,
                        case.operating.omega,
                    )
                    .unwrap()
                })
            },
        );
    }
    // As a sweep point of the harmonic analysis: the pipeline and the damped
    // modes of the case's section aerodynamics (the stability verdict).
    c.bench_function(
        &format!("pipeline/steady + 10 modes + harmonic 1..5P + damped modes, {variant}"),
        |b| {
            b.iter(|| {
                let state = steady::elastic(
                    black_box(&case),
                    &polars,
                    &model,
                    steady::ElasticOptions::default(),
                )
                .unwrap();
                let modes =
                    modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
                let h =
                    harmonic::solve(&case, &polars, &model, &state, &modes.modes, options).unwrap();
                liftprop::unsteady::damped_modes(
                    &h,
                    &model,
                    &modes.modes,
                    case.operating.rho,
                    case.analysis.unsteady,
                )
                .unwrap()
            })
        },
    );
    c.bench_function(
        &format!("pipeline/steady + 10 modes + harmonic 1..5P, {variant}"),
        |b| {
            b.iter(|| {
                let state = steady::elastic(
                    black_box(&case),
                    &polars,
                    &model,
                    steady::ElasticOptions::default(),
                )
                .unwrap();
                let modes =
                    modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
                harmonic::solve(&case, &polars, &model, &state, &modes.modes, options).unwrap()
            })
        },
    );
}

/// The pipeline on fine meshes (200 and 2000 elements): steady state, 10
/// modes, the complete harmonic result.
fn fine_meshes(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline fine mesh");
    g.sample_size(10);
    for e in [200usize, 2000] {
        let case =
            Case::example(&[
                liftprop::case::Override::parse(&format!("structure.elements={e}")).unwrap(),
            ])
            .unwrap();
        let polars = airfoil::load(&case).unwrap();
        let model = BeamModel::from_case(&case);
        let options = HarmonicOptions::from_case(&case);
        g.bench_function(
            format!("steady + 10 modes + harmonic 1..5P, {e} elements"),
            |b| {
                b.iter(|| {
                    let state = steady::elastic(
                        black_box(&case),
                        &polars,
                        &model,
                        steady::ElasticOptions::default(),
                    )
                    .unwrap();
                    let modes =
                        modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
                    harmonic::solve(&case, &polars, &model, &state, &modes.modes, options).unwrap()
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench, fine_meshes);
criterion_main!(benches);
