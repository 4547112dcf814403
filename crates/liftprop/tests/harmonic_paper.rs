//! The paper's variant of the harmonic method (`analysis.linearisation =
//! "paper"`) reproduces the numbers it gave before the exact linearisation
//! existed: a regression test against `tests/data/harmonic_paper_regression.txt`
//! (its provenance is in that file's header).

use liftprop::case::{Case, Linearisation, Override};
use liftprop::harmonic::{self, HarmonicOptions, HarmonicResponse};
use liftprop::inflow::Harmonics;
use liftprop::steady::{self, ElasticOptions};
use liftprop::{airfoil, modal};

const DATA: &str = include_str!("data/harmonic_paper_regression.txt");

/// The recorded cases: the override list of each `CASE` line and its signals
/// (name, mean, harmonics as (re, im)).
type Signal = (String, Vec<f64>);

fn recorded() -> Vec<(Vec<String>, Vec<Signal>)> {
    let mut out: Vec<(Vec<String>, Vec<Signal>)> = Vec::new();
    for line in DATA
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        if let Some(rest) = line.strip_prefix("CASE ") {
            let sets = rest
                .trim_matches(|c| c == '[' || c == ']')
                .split(',')
                .map(|s| s.trim().trim_matches('"').to_string())
                .filter(|s| !s.is_empty())
                .collect();
            out.push((sets, Vec::new()));
            continue;
        }
        let (name, values) = line.split_once(' ').unwrap();
        let numbers: Vec<f64> = values
            .split([' ', '(', ')', ','])
            .filter_map(|t| t.parse::<f64>().ok())
            .collect();
        out.last_mut()
            .unwrap()
            .1
            .push((name.trim_end_matches(':').to_string(), numbers));
    }
    out
}

fn paper(sets: &[String]) -> HarmonicResponse {
    let mut o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    o.push(Override::parse("analysis.linearisation=paper").unwrap());
    o.push(Override::parse("analysis.unsteady=quasi-steady").unwrap());
    let case = Case::example(&o).unwrap();
    assert_eq!(case.analysis.linearisation, Linearisation::Paper);
    let airfoils = airfoil::load(&case).unwrap();
    let model = liftprop::beam::BeamModel::from_case(&case);
    let state = steady::elastic(&case, &airfoils, &model, ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 8)
        .unwrap()
        .modes;
    let options = HarmonicOptions::from_case(&case);
    harmonic::solve(&case, &airfoils, &model, &state, &modes, options).unwrap()
}

fn values(h: &Harmonics) -> Vec<f64> {
    let mut v = vec![h.mean];
    for a in &h.amplitudes {
        v.extend([a.re, a.im]);
    }
    v
}

/// Every recorded number, to 1e-7 of the largest value of its signal: the
/// method's own numbers, to the level of its solvers' tolerances. The steady
/// state that every harmonic rests on is converged to 1e-9 by an a-posteriori
/// estimate, so a faster solver path reaching the same fixed point (the chord
/// iteration of the speed pass: 1e-9 of the signal here) moves the digits
/// beyond that; a change of the method moves them by 1e-4 and more.
#[test]
fn paper_variant_reproduces_its_recorded_numbers() {
    let cases = recorded();
    assert_eq!(cases.len(), 2);
    for (sets, signals) in &cases {
        let r = paper(sets);
        assert_eq!(signals.len(), 16);
        for (name, want) in signals {
            let got = match name.as_str() {
                "hubFz" => values(&r.hub.force[2]),
                "hubMx" => values(&r.hub.moment[0]),
                "def75" => values(&r.def75),
                "mag" => vec![r.magnification_1p],
                n if n.starts_with("tip") => values(&r.tip[n[3..].parse::<usize>().unwrap()]),
                n if n.starts_with("root") => values(&r.root[n[4..].parse::<usize>().unwrap()]),
                n => panic!("unknown signal {n}"),
            };
            assert_eq!(got.len(), want.len(), "{sets:?} {name}");
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-7 * scale,
                    "{sets:?} {name}[{k}]: {g:e} vs recorded {w:e}"
                );
            }
        }
    }
}

/// The quasi-steady damped modes (the QR iteration without vectors and
/// inverse iteration for the reported roots' vectors) against the oracle
/// of faer's dense eigensolution of the same first-order system
/// [0 I; −M_r⁻¹K_r −M_r⁻¹C_r] of the example: the same roots to their
/// conditioning (1e-9 of |λ|: the oracle's own roots move by up to 1e-10
/// when the reduced matrices change in the last bit; neither solution is
/// the more exact, both have a backward error at round-off), the same
/// kinds.
#[test]
fn damped_modes_match_the_dense_eigensolution() {
    use faer::Mat;
    use faer::linalg::solvers::Solve;
    let o = [
        Override::parse("analysis.linearisation=paper").unwrap(),
        Override::parse("analysis.unsteady=quasi-steady").unwrap(),
    ];
    let case = Case::example(&o).unwrap();
    let airfoils = airfoil::load(&case).unwrap();
    let model = liftprop::beam::BeamModel::from_case(&case);
    let state = steady::elastic(&case, &airfoils, &model, ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10)
        .unwrap()
        .modes;
    let options = HarmonicOptions::from_case(&case);
    let response = harmonic::solve(&case, &airfoils, &model, &state, &modes, options).unwrap();
    let omega = case.operating.omega;
    let got = harmonic::aeroelastic_modes(&response.system, &modes, omega).unwrap();
    let m = modes.len();
    let project = |a: &liftprop::banded::BandMatrix<f64>| {
        let av: Vec<Vec<f64>> = modes.iter().map(|x| a.mul_vec(&x.shape)).collect();
        // The library's dot product: the same reduced matrices bit for bit.
        Mat::from_fn(m, m, |i, j| liftprop::banded::dot(&modes[i].shape, &av[j]))
    };
    let sys = &response.system;
    let (mr, cr, kr) = (
        project(&sys.mass),
        project(&sys.damping),
        project(&sys.stiffness),
    );
    let lu = mr.partial_piv_lu();
    let (mk, mc) = (lu.solve(&kr), lu.solve(&cr));
    let a = Mat::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
        (true, true) => 0.0,
        (true, false) => f64::from(i == j - m),
        (false, true) => -mk[(i - m, j)],
        (false, false) => -mc[(i - m, j - m)],
    });
    let eig = a.eigen().unwrap();
    let mut oracle: Vec<(f64, f64, liftprop::modal::ModeKind)> = (0..2 * m)
        .filter(|&k| eig.S()[k].im > 0.0)
        .map(|k| {
            let (re, im) = (eig.S()[k].re, eig.S()[k].im);
            let size = re.hypot(im);
            // The dominant structural mode, weighted as the library does.
            let u = eig.U();
            let dominant = (0..m)
                .max_by(|&a, &b| {
                    let w = |i: usize| {
                        u[(i, k)].re.hypot(u[(i, k)].im)
                            * modes[i].omega_squared.abs().sqrt().max(1.0)
                    };
                    w(a).total_cmp(&w(b))
                })
                .unwrap();
            (
                size / std::f64::consts::TAU,
                -re / size,
                modes[dominant].kind,
            )
        })
        .collect();
    oracle.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(got.len(), m);
    assert_eq!(oracle.len(), m);
    // The backward error: each root makes A − λI singular to round-off,
    // σ_min(A − λI) ≤ 1e-16 ‖A‖_F (both solutions reach 1e-18 ‖A‖_F here).
    let norm_a = (0..4 * m * m)
        .map(|ij| a[(ij / (2 * m), ij % (2 * m))].powi(2))
        .sum::<f64>()
        .sqrt();
    for g in &got {
        use faer::c64;
        let w = g.frequency_hz * std::f64::consts::TAU;
        let (re, im) = (
            -g.damping_ratio * w,
            g.damped_frequency_hz * std::f64::consts::TAU,
        );
        let shifted = Mat::<c64>::from_fn(2 * m, 2 * m, |i, j| {
            let d = if i == j {
                c64::new(re, im)
            } else {
                c64::new(0.0, 0.0)
            };
            c64::new(a[(i, j)], 0.0) - d
        });
        let sv = shifted.singular_values().unwrap();
        let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(smin <= 1e-16 * norm_a, "σ_min = {smin:e}, ‖A‖ = {norm_a:e}");
    }
    for (g, (f, zeta, kind)) in got.iter().zip(&oracle) {
        assert!(
            (g.frequency_hz - f).abs() < 1e-9 * f,
            "{} vs {f}",
            g.frequency_hz
        );
        // ζ = −Re λ/|λ| to 1e-9 (absolute), as λ.
        assert!(
            (g.damping_ratio - zeta).abs() < 1e-9,
            "{} vs {zeta}",
            g.damping_ratio
        );
        assert_eq!(g.kind, *kind);
    }
}

/// The pipeline hands the tangent stiffness of the natural modes to the
/// harmonic response (`natural_modes_and_stiffness_about`,
/// `solve_with_stiffness`) instead of assembling it again: it is the matrix
/// `stiffness_about` gives, on the undeformed and on the deformed geometry,
/// and the complete harmonic result is bit for bit the one `solve`
/// assembles its own stiffness for (paper and exact linearisations).
#[test]
fn the_modes_stiffness_gives_the_same_harmonic_result() {
    for sets in [
        vec!["analysis.linearisation=\"paper\""],
        vec![
            "analysis.linearisation=\"exact\"",
            "structure.linearise_about=\"deformed\"",
        ],
    ] {
        let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
        let case = Case::example(&o).unwrap();
        let airfoils = airfoil::load(&case).unwrap();
        let model = liftprop::beam::BeamModel::from_case(&case);
        let state = steady::elastic(&case, &airfoils, &model, ElasticOptions::default()).unwrap();
        let (modal, k) =
            modal::natural_modes_and_stiffness_about(&model, state.structure.clone(), 10).unwrap();
        assert_eq!(k, model.stiffness_about(&state.structure), "{sets:?}");
        let alone = modal::natural_modes_about(&model, state.structure.clone(), 10).unwrap();
        assert_eq!(modal.modes, alone.modes, "{sets:?}");
        let options = HarmonicOptions::from_case(&case);
        let own = harmonic::solve(&case, &airfoils, &model, &state, &modal.modes, options).unwrap();
        let given = harmonic::solve_with_stiffness(
            &case,
            &airfoils,
            &model,
            &state,
            &modal.modes,
            options,
            k,
        )
        .unwrap();
        assert!(own == given, "{sets:?}: the results differ");
    }
}
