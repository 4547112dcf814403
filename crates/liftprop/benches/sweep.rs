//! The analysis of one design point (steady + 10 modes + complete harmonic
//! with its damped aeroelastic modes), cold and started warm from a
//! neighbour, and the throughput of a sweep of operating points of the
//! example (v∞ × α_H × rpm) on 1 and 2 threads.

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::airfoil;
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::pipeline::{self, Analysis};
use liftprop::sweep::{self, Axis, Study, StudyOptions};

fn bench(c: &mut Criterion) {
    let case = Case::example(&[]).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    c.bench_function(
        "pipeline/cold: steady + 10 modes + complete harmonic + damped modes",
        |b| {
            b.iter(|| {
                pipeline::run(black_box(&case), &polars, &model, Analysis::Harmonic, None).unwrap()
            })
        },
    );
    // One chain: 16 points along the rotor speed in steps of 1.5 %, started
    // warm from their neighbours (chain 16) or each cold (chain 1), 1 thread.
    let chain = sweep::grid(&[Axis::range("operating.rpm", 1850.0, 2300.0, 16, false)]).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for (label, length) in [("warm", 16), ("cold", 1)] {
        let study = Study::example(
            &[],
            StudyOptions {
                chain: length,
                ..StudyOptions::default()
            },
        )
        .unwrap();
        c.bench_function(
            &format!("sweep/16 points along rpm (1.5 % steps), {label} starts, 1 thread"),
            |b| b.iter(|| one.install(|| study.evaluate(black_box(&chain)))),
        );
    }

    // 1,000 points with the spacing of the 10,000-point envelope of the
    // README (rpm fastest, 20 speeds from 1700 to 2300).
    let points = sweep::grid(&[
        Axis::range("operating.v_inf", 0.0, 40.0, 5, false),
        Axis::range("operating.alpha_h_deg", 0.0, 30.0, 10, false),
        Axis::range("operating.rpm", 1700.0, 2300.0, 20, false),
    ])
    .unwrap();
    let study = Study::example(&[], StudyOptions::default()).unwrap();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(
            format!("1,000 operating points (harmonic analysis), {threads} thread(s)"),
            |b| b.iter(|| pool.install(|| study.evaluate(black_box(&points)))),
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
