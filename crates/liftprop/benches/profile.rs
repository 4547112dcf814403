//! A fixed amount of work for instruction-count profiling (no criterion:
//! the same instructions on every run, so callgrind's counts before and
//! after a change can be compared on a loaded machine):
//!
//! ```sh
//! cargo bench -p liftprop --bench profile --no-run
//! valgrind --tool=callgrind target/release/deps/profile-* pipeline 20
//! callgrind_annotate --inclusive=yes callgrind.out.*
//! ```
//!
//! Arguments: the work (`pipeline`: one cold design point of the example,
//! steady + 10 modes + complete harmonic + damped modes; `modes`: the 10
//! lowest natural modes about the centrifugal state; `chain`: the 16
//! points along the rpm of the `sweep` bench, warm-started from each other;
//! `sweep`: the 1,000-point envelope of the `sweep` bench on the current
//! rayon pool) and
//! how often to repeat it, then any `--set`-style overrides of the example
//! (e.g. `analysis.linearisation="paper" analysis.unsteady="quasi-steady"`
//! for the paper's method; `pipeline`, `modes`, `chain` and `sweep`).
//! Prints the wall time per repetition (meaningful
//! only on a quiet machine). Under `cargo bench` (argument `--bench`) it
//! runs the pipeline a few times as a smoke test. `numbers` prints the key
//! results of a few design points to full precision (to compare a speed-up
//! against the code before it).

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;
use std::time::Instant;

use liftprop::airfoil;
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::pipeline::{self, Analysis};
use liftprop::sweep::{self, Axis, Study, StudyOptions};

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let work = args.first().map_or("pipeline", String::as_str);
    let repeat: usize = args.get(1).and_then(|n| n.parse().ok()).unwrap_or(20);
    let sets: Vec<liftprop::case::Override> = args
        .iter()
        .skip(2)
        .map(|s| liftprop::case::Override::parse(s).unwrap())
        .collect();
    let case = Case::example(&sets).unwrap();
    let polars = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    match work {
        "pipeline" => {
            let start = Instant::now();
            for _ in 0..repeat {
                black_box(
                    pipeline::run(black_box(&case), &polars, &model, Analysis::Harmonic, None)
                        .unwrap(),
                );
            }
            let per = start.elapsed().as_secs_f64() / repeat as f64;
            println!("pipeline: {:.3} ms per point ({repeat} points)", 1e3 * per);
        }
        "modes" => {
            // The `modes` bench's "10 lowest, 20 elements": static
            // centrifugal state, matrices, eigensolution.
            let start = Instant::now();
            for _ in 0..repeat {
                black_box(
                    liftprop::modal::natural_modes(
                        black_box(&model),
                        case.operating.omega,
                        10,
                        liftprop::beam::StaticOptions::default(),
                    )
                    .unwrap(),
                );
            }
            let per = start.elapsed().as_secs_f64() / repeat as f64;
            println!("modes: {:.3} ms per solve ({repeat} solves)", 1e3 * per);
        }
        "sweep" => {
            let points = sweep::grid(&[
                Axis::range("operating.v_inf", 0.0, 40.0, 5, false),
                Axis::range("operating.alpha_h_deg", 0.0, 30.0, 10, false),
                Axis::range("operating.rpm", 1700.0, 2300.0, 20, false),
            ])
            .unwrap();
            let study = Study::example(&sets, StudyOptions::default()).unwrap();
            let start = Instant::now();
            for _ in 0..repeat {
                black_box(study.evaluate(black_box(&points)));
            }
            let per = start.elapsed().as_secs_f64() / repeat as f64;
            println!(
                "sweep: {:.0} points/s ({} threads)",
                points.len() as f64 / per,
                rayon::current_num_threads()
            );
        }
        "chain" => {
            // The 16-point rpm chain of the sweep bench, warm-started.
            let chain =
                sweep::grid(&[Axis::range("operating.rpm", 1850.0, 2300.0, 16, false)]).unwrap();
            let study = Study::example(&sets, StudyOptions::default()).unwrap();
            let start = Instant::now();
            for _ in 0..repeat {
                black_box(study.evaluate(black_box(&chain)));
            }
            let per = start.elapsed().as_secs_f64() / (repeat * chain.len()) as f64;
            println!("chain: {:.3} ms per point", 1e3 * per);
        }
        "numbers" => numbers(),
        other => {
            eprintln!("unknown work `{other}`: pipeline, modes, chain, sweep or numbers");
            std::process::exit(2);
        }
    }
}

/// The key numbers of a few design points, one `name value` per line.
fn numbers() {
    use liftprop::case::Override;
    let cases: &[&[&str]] = &[
        &[],
        &["operating.v_inf=40", "operating.alpha_h_deg=30"],
        &["operating.rpm=1700"],
        &["operating.v_inf=0"],
        &["structure.linearise_about=\"deformed\""],
        &["analysis.steady_inflow=\"bemt\""],
        &["operating.v_inf=10", "operating.alpha_h_deg=90"],
        &["blade.sweep=[0,0,0,0,0,0,0,0.01,0.03,0.06]"],
        &["structure.elements=60"],
        &["structure.elements=200"],
    ];
    for (c, sets) in cases.iter().enumerate() {
        let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
        let case = Case::example(&overrides).unwrap();
        let polars = airfoil::load(&case).unwrap();
        let model = BeamModel::from_case(&case);
        let p = pipeline::run(&case, &polars, &model, Analysis::Harmonic, None).unwrap();
        let s = &p.steady;
        let mut out: Vec<(String, f64)> = vec![
            ("thrust".into(), s.aero.thrust),
            ("torque".into(), s.aero.torque),
            ("lambda0".into(), s.aero.lambda0),
        ];
        for k in 0..3 {
            out.push((format!("tip_u{k}"), s.tip_deflection[k]));
        }
        out.push(("tip_twist".into(), s.tip_twist));
        for k in 0..6 {
            out.push((format!("root_internal{k}"), s.nodes[0].internal[k]));
        }
        for m in &p.modes {
            out.push((format!("mode{}_hz", m.index), m.frequency_hz));
        }
        for m in &p.damped {
            out.push((format!("damped{}_hz", m.index), m.damped_frequency_hz));
            out.push((format!("damped{}_zeta", m.index), m.damping_ratio));
        }
        let h = p.harmonic.as_ref().unwrap();
        for (name, sig) in [
            ("tip_uy", &h.tip[1]),
            ("tip_uz", &h.tip[2]),
            ("tip_twist", &h.tip[3]),
            ("root_torque", &h.root[3]),
            ("root_flap", &h.root[4]),
            ("root_lag", &h.root[5]),
        ] {
            for (i, a) in sig.amplitudes.iter().enumerate() {
                out.push((format!("{name}_{}p", i + 1), a.norm()));
            }
        }
        out.push(("magnification_1p".into(), h.magnification_1p));
        out.push(("steady_iterations".into(), s.iterations as f64));
        for (name, v) in out {
            println!("case{c} {name} {v:.15e}");
        }
    }
}
