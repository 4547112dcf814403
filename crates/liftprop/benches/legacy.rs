//! The legacy two-equilibrium estimate (Amatt) of the example beside the
//! harmonic method: the disturbed state about a given steady state (what the
//! legacy method adds to the steady solution), and the whole estimate with
//! the steady state. `LIFTPROP_COST=legacy|harmonic|none N` runs the
//! bench binary's `cost` mode instead: N repetitions of one of them after
//! the common set-up, for instruction counts under callgrind (README).

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::harmonic::{self, HarmonicOptions};
use liftprop::legacy::{self, LegacyOptions};
use liftprop::{airfoil, modal, steady};

fn bench(c: &mut Criterion) {
    let case = Case::example(&[]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    c.bench_function("legacy/disturbed state about a given steady state", |b| {
        b.iter(|| {
            legacy::solve(
                black_box(&case),
                &polars,
                &model,
                &state,
                LegacyOptions::default(),
            )
            .unwrap()
        })
    });
    c.bench_function("legacy/complete (steady state + disturbed state)", |b| {
        b.iter(|| {
            let s = steady::elastic(
                black_box(&case),
                &polars,
                &model,
                steady::ElasticOptions::default(),
            )
            .unwrap();
            legacy::solve(&case, &polars, &model, &s, LegacyOptions::default()).unwrap()
        })
    });
}

/// N repetitions of one analysis after the common set-up (steady state and
/// modes), for callgrind: the difference of two runs' counts divided by N is
/// the analysis's instruction count.
fn cost(what: &str, n: usize) {
    let case = Case::example(&[]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &polars, &model, steady::ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
    let options = HarmonicOptions::from_case(&case);
    for _ in 0..n {
        match what {
            "legacy" => {
                black_box(
                    legacy::solve(&case, &polars, &model, &state, LegacyOptions::default())
                        .unwrap(),
                );
            }
            "harmonic" => {
                black_box(
                    harmonic::solve(&case, &polars, &model, &state, &modes.modes, options).unwrap(),
                );
            }
            _ => {}
        }
    }
}

criterion_group!(benches, bench);

fn main() {
    if let Ok(what) = std::env::var("LIFTPROP_COST") {
        let n = std::env::var("LIFTPROP_COST_N")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(10);
        cost(&what, n);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
