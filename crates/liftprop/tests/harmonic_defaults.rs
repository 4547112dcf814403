//! The default analysis (`linearisation = "exact"`, `unsteady = "jones"`)
//! against the full transient with the same aerodynamics (Jones's states,
//! loads projected from the sections): docs/harmonic.md, "Defaults".

use liftprop::beam::BeamModel;
use liftprop::case::{Case, Linearisation, Override};
use liftprop::harmonic::{self, HarmonicOptions, HarmonicResponse};
use liftprop::modal::Mode;
use liftprop::stability::{Stability, Verdict};
use liftprop::steady::{self, SteadyElastic};
use liftprop::transient::{self, Aero, TransientOptions, TransientResponse};
use liftprop::unsteady::Unsteady;
use liftprop::{airfoil, modal};
use num_complex::Complex64;

struct Setup {
    case: Case,
    airfoils: Vec<airfoil::AirfoilModel>,
    model: BeamModel,
    state: SteadyElastic,
    modes: Vec<Mode>,
}

fn setup(sets: &[&str]) -> Setup {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    let case = Case::example(&o).unwrap();
    let airfoils = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &airfoils, &model, Default::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 10)
        .unwrap()
        .modes;
    Setup {
        case,
        airfoils,
        model,
        state,
        modes,
    }
}

fn harmonic(s: &Setup) -> HarmonicResponse {
    harmonic::solve(
        &s.case,
        &s.airfoils,
        &s.model,
        &s.state,
        &s.modes,
        HarmonicOptions::from_case(&s.case),
    )
    .unwrap()
}

/// The transient as `liftprop compare --aero full` runs it for the case:
/// the case's aerodynamics and the load projection of its linearisation.
fn transient(s: &Setup) -> TransientResponse {
    let options = TransientOptions {
        aero: Aero::Full,
        projection: liftprop::analyses::projection_of(&s.case),
        ..TransientOptions::from_case(&s.case)
    };
    transient::solve(&s.case, &s.airfoils, &s.model, &s.state, &s.modes, options).unwrap()
}

/// (t/h − 1, arg(t/h) in degrees).
fn deviation(h: Complex64, t: Complex64) -> (f64, f64) {
    (t.norm() / h.norm() - 1.0, (t / h).arg().to_degrees())
}

#[test]
fn the_defaults_are_the_exact_linearisation_with_jones() {
    let case = Case::example(&[]).unwrap();
    assert_eq!(case.analysis.linearisation, Linearisation::Exact);
    assert_eq!(case.analysis.unsteady, Unsteady::Jones);
    assert!(!case.analysis.periodic_coupling);
}

/// With the defaults the example is stable: the first torsion mode, which
/// the exact linearisation with quasi-steady aerodynamics finds unstable
/// (ζ = −0.012, docs/harmonic.md), is damped by the circulation lag and the
/// apparent mass; with the quasi-steady model the verdict is `unstable`.
#[test]
fn the_example_is_stable_with_the_defaults_and_not_quasi_steady() {
    let verdict = |s: &Setup| {
        let h = harmonic(s);
        let modes = liftprop::unsteady::damped_modes(
            &h,
            &s.model,
            &s.modes,
            s.case.operating.rho,
            s.case.analysis.unsteady,
        )
        .unwrap();
        let v = Stability::of(&modes);
        println!("{:?}: {v:?}", s.case.analysis.unsteady);
        v.verdict
    };
    assert_eq!(verdict(&setup(&[])), Verdict::Stable);
    assert_eq!(
        verdict(&setup(&["analysis.unsteady=quasi-steady"])),
        Verdict::Unstable
    );
}

/// The defaults with periodic coupling against the full Jones transient at
/// v∞ = 10 m/s (μ = 0.047) and on the example (v∞ = 22 m/s, μ = 0.10).
/// The coupling carries the circulation lag of its terms (docs/harmonic.md,
/// "The circulation lag of the periodic coupling"). Measured (release
/// build, 20 elements; docs/harmonic.md "Defaults"):
///
/// | quantity | 10 m/s | 22 m/s |
/// |---|---|---|
/// | tip u_z mean | +0.13 % | +0.21 % |
/// | tip u_z 1P | −0.24 %, −0.06° | −0.20 %, +0.45° |
/// | root flap bending 1P | −0.65 %, +0.07° | −0.51 %, +0.61° |
/// | root lag bending 1P | +2.09 %, +0.47° | +4.18 %, +1.84° |
/// | tip twist 1P | −0.80 %, −0.64° | −1.03 %, −0.52° |
/// | root flap shear 2P | −9.26 %, +5.24° | +4.37 %, +5.05° |
///
/// The bounds are issue 17's targets: 1 % for the tip mean and 1P and the
/// root flap bending 1P (1° on the phases), 5 % and 5° for lag bending and
/// twist, the right sign and 10 % for the 2P shear (its phase held at 10°).
/// Without the lag on the coupling terms the example's root flap bending
/// 1P missed its 1 % (−1.19 %) and the tip mean was −0.77 %.
#[test]
fn defaults_with_periodic_coupling_against_the_full_transient() {
    for v in [10.0, 22.0] {
        let s = setup(&[
            &format!("operating.v_inf={v}"),
            "analysis.periodic_coupling=true",
        ]);
        let h = harmonic(&s);
        let t = transient(&s);
        assert!(h.coupling_sweeps > 0);
        let mean = t.tip[2].mean / h.tip[2].mean - 1.0;
        println!("v = {v}: tip u_z mean {:.3} %", 100.0 * mean);
        assert!(mean.abs() < 0.01, "v = {v}: tip u_z mean {mean}");
        let checks = [
            (
                "tip u_z 1P",
                h.tip[2].amplitudes[0],
                t.tip[2].amplitudes[0],
                0.01,
                1.0,
            ),
            (
                "root M_y 1P",
                h.root[4].amplitudes[0],
                t.root[4].amplitudes[0],
                0.01,
                1.0,
            ),
            (
                "root M_z 1P",
                h.root[5].amplitudes[0],
                t.root[5].amplitudes[0],
                0.05,
                5.0,
            ),
            (
                "tip θ_x 1P",
                h.tip[3].amplitudes[0],
                t.tip[3].amplitudes[0],
                0.05,
                5.0,
            ),
            (
                "root F_z 2P",
                h.root[2].amplitudes[1],
                t.root[2].amplitudes[1],
                0.10,
                10.0,
            ),
        ];
        for (name, a, b, tol, deg) in checks {
            let (dev, phase) = deviation(a, b);
            println!("v = {v}: {name}: {:.3} %, {phase:.2}°", 100.0 * dev);
            assert!(dev.abs() < tol, "v = {v}: {name}: {:.3} %", 100.0 * dev);
            assert!(phase.abs() < deg, "v = {v}: {name}: {phase:.2}°");
        }
    }
}
