//! The exact linearisation of the section model (beyond the paper): the
//! Jacobian of the full quasi-steady model against finite differences, the
//! excitation against a direct Fourier integral, and the projected dynamic
//! loads' convergence with the mesh.

#![allow(clippy::needless_range_loop)] // index loops over the components read as the formulas
use liftprop::aero::{self, Approximations, SectionMotion};
use liftprop::beam::BeamModel;
use liftprop::case::{Case, Override};
use liftprop::harmonic::{self, HarmonicOptions, HarmonicResponse};
use liftprop::inflow::{HarmonicAnalysis, InflowModel, RotorInflow, SectionInflow};
use liftprop::linearisation::{self, MOTION_VARIABLES};
use liftprop::steady::{self, ElasticOptions, SteadyElastic};
use liftprop::{airfoil, modal};
use num_complex::Complex64;
use std::f64::consts::TAU;

fn example(sets: &[&str]) -> Case {
    let mut o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    o.push(Override::parse("analysis.linearisation=exact").unwrap());
    Case::example(&o).unwrap()
}

struct Setup {
    case: Case,
    airfoils: Vec<airfoil::AirfoilModel>,
    model: BeamModel,
    state: SteadyElastic,
    modes: Vec<modal::Mode>,
}

fn setup(case: Case) -> Setup {
    let airfoils = airfoil::load(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let state = steady::elastic(&case, &airfoils, &model, ElasticOptions::default()).unwrap();
    let modes = modal::natural_modes_about(&model, state.structure.clone(), 8)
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

fn respond(s: &Setup) -> HarmonicResponse {
    let options = HarmonicOptions::from_case(&s.case);
    harmonic::solve(&s.case, &s.airfoils, &s.model, &s.state, &s.modes, options).unwrap()
}

fn air(case: &Case) -> aero::Air {
    aero::Air {
        rho: case.operating.rho,
        speed_of_sound: case.operating.speed_of_sound,
        kinematic_viscosity: case.operating.kinematic_viscosity,
    }
}

fn inflow(s: &Setup) -> RotorInflow {
    let op = &s.case.operating;
    RotorInflow::new(
        InflowModel::Drees,
        s.state.aero.lambda0,
        op.omega,
        s.case.rotor.radius,
        op.v_inf,
        op.alpha_h,
    )
}

/// Sets motion variable k (u̇_y, u̇_z, θ_x, θ̇_x, β) of `m` to `v` added.
fn nudge(m: &mut SectionMotion, k: usize, v: f64) {
    match k {
        0 => m.u_y_dot += v,
        1 => m.u_z_dot += v,
        2 => m.twist += v,
        3 => m.twist_rate += v,
        _ => m.flap_slope += v,
    }
}

/// The Jacobian of the full section model by forward-mode differentiation
/// against central finite differences of `aero::quasi_steady` with
/// `Approximations::NONE` (an independent code path: plain f64 arithmetic
/// and the polar's values only), every entry, at every section radius of
/// the steady loads, at eight azimuths of the example's inflow, at rest and
/// in motion; the loads themselves equal the model's to round-off. Includes
/// a case at v∞ = 40 m/s (μ = 0.19), where the retreating side reaches the
/// polar's nonlinear range. Also the angle path (the factors the
/// circulation lag of the periodic coupling acts through): ∂α/∂q against
/// finite differences of the 3/4-chord angle the model reports, ∂p/∂α_eff
/// against finite differences of `aero::quasi_steady_lagged` with the
/// polars read at α + ε (the unsteady transient's section model).
#[test]
fn section_jacobian_matches_finite_differences_of_the_full_model() {
    for sets in [&[][..], &["operating.v_inf=40"][..]] {
        let s = setup(example(sets));
        let air = air(&s.case);
        let inflow = inflow(&s);
        let mut checked = 0;
        for &r in &s.state.loads.r {
            let x = harmonic::reference_at(&s.case, &s.airfoils, &s.model, &s.state, r);
            if x.loss < 0.01 {
                continue;
            }
            let af = &s.airfoils[0];
            for k in 0..8 {
                let f = inflow.at(r, TAU * k as f64 / 8.0);
                for moving in [false, true] {
                    let mut m = SectionMotion::steady(&x);
                    if moving {
                        m.u_y_dot += 0.7;
                        m.u_z_dot -= 1.1;
                        m.twist += 0.004;
                        m.twist_rate -= 0.9;
                        m.flap_slope += 0.01;
                    }
                    let j = linearisation::section_jacobian(af, &air, &x, &f, &m);
                    // The full model with the polars read at α + ε (the
                    // transient's lagged section model with a shifted lag).
                    let lagged = |m: &SectionMotion, eps: f64| {
                        aero::quasi_steady_lagged(
                            af,
                            &air,
                            &x,
                            &f,
                            m,
                            Approximations::NONE,
                            |a, _| a + eps,
                        )
                    };
                    let model = |m: &SectionMotion| lagged(m, 0.0).vector();
                    // The angle path: ∂p/∂α_eff.
                    assert!(
                        (j.alpha - lagged(&m, 0.0).alpha).abs() <= 1e-14,
                        "r = {r}: α"
                    );
                    let (pa, pb) = (lagged(&m, 1e-6).vector(), lagged(&m, -1e-6).vector());
                    let fd: [f64; 4] = std::array::from_fn(|c| (pa[c] - pb[c]) / 2e-6);
                    let scale = fd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    for c in 0..4 {
                        assert!(
                            (fd[c] - j.load_alpha[c]).abs() <= 1e-5 * scale,
                            "{sets:?} r = {r}, Ψ {k}/8: ∂p{c}/∂α = {} vs {}",
                            j.load_alpha[c],
                            fd[c]
                        );
                    }
                    let p = model(&m);
                    for c in 0..4 {
                        let scale = p.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                        assert!(
                            (j.loads[c] - p[c]).abs() <= 1e-12 * scale,
                            "r = {r}: load {c} {} vs {}",
                            j.loads[c],
                            p[c]
                        );
                    }
                    // Steps: velocities 1e-4 m/s (w ≈ 100 m/s), angles 1e-6 rad,
                    // twist rate 1e-3 rad/s.
                    let steps = [1e-4, 1e-4, 1e-6, 1e-3, 1e-6];
                    for q in 0..MOTION_VARIABLES {
                        let (mut a, mut b) = (m, m);
                        nudge(&mut a, q, steps[q]);
                        nudge(&mut b, q, -steps[q]);
                        let (pa, pb) = (model(&a), model(&b));
                        let fd: [f64; 4] =
                            std::array::from_fn(|c| (pa[c] - pb[c]) / (2.0 * steps[q]));
                        let scale = fd.iter().chain(&j.d[q]).fold(0.0f64, |a, v| a.max(v.abs()));
                        for c in 0..4 {
                            assert!(
                                (fd[c] - j.d[q][c]).abs() <= 1e-5 * scale,
                                "{sets:?} r = {r}, Ψ {k}/8, moving {moving}: ∂p{c}/∂q{q} = {} vs \
                                 finite difference {}",
                                j.d[q][c],
                                fd[c]
                            );
                        }
                        // The angle path: ∂α/∂q.
                        let fd = (lagged(&a, 0.0).alpha - lagged(&b, 0.0).alpha) / (2.0 * steps[q]);
                        let scale = fd.abs().max(j.alpha_d[q].abs()).max(1e-3);
                        assert!(
                            (fd - j.alpha_d[q]).abs() <= 1e-5 * scale,
                            "{sets:?} r = {r}, Ψ {k}/8: ∂α/∂q{q} = {} vs {fd}",
                            j.alpha_d[q]
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}

/// The exact excitation of a section: the FFT of N samples of the held-
/// still section model over a revolution against a direct Fourier integral
/// over 2000 azimuths of `aero::quasi_steady` (no approximations), at 0.4,
/// 0.75 and 0.95 R, harmonics 0..5 (0: the mean shift from the steady
/// loads); the Jacobian's mean likewise against the average of central
/// finite differences over the 2000 azimuths. The polars are interpolated
/// linearly in ln Re and M between tables, so the loads have kinks over the
/// azimuth and their harmonics decay like 1/h²: the aliasing of 72 samples
/// (the default `analysis.azimuth_points`) is 1e-5 of the amplitudes, of 720
/// samples 1e-7.
#[test]
fn exact_excitation_is_the_fourier_analysis_of_the_section_model() {
    let s = setup(example(&[]));
    let air = air(&s.case);
    let inflow = inflow(&s);
    for (points, tolerance) in [(72, 1e-4), (720, 2e-6)] {
        let fft = HarmonicAnalysis::new(points);
        let grid = harmonic::azimuth_grid(points);
        let fine = 2000;
        for r in [0.4, 0.75, 0.95] {
            let x = harmonic::reference_at(&s.case, &s.airfoils, &s.model, &s.state, r);
            let af = &s.airfoils[0];
            let sample =
                linearisation::sample_revolution(af, &air, &x, &inflow, &fft, &grid, 5, 0, false);
            let m = SectionMotion::steady(&x);
            let rest = SectionInflow {
                u_t: x.u_t,
                u_p: x.u_p,
                u_r: 0.0,
                phi_dot: 0.0,
            };
            let p0 = aero::quasi_steady(af, &air, &x, &rest, &m, Approximations::NONE).vector();
            let mut direct = [[Complex64::new(0.0, 0.0); 6]; 4];
            let mut jac_mean = [[0.0; 4]; MOTION_VARIABLES];
            let steps = [1e-4, 1e-4, 1e-6, 1e-3, 1e-6];
            for k in 0..fine {
                let psi = TAU * k as f64 / fine as f64;
                let f = inflow.at(r, psi);
                let p = aero::quasi_steady(af, &air, &x, &f, &m, Approximations::NONE).vector();
                for c in 0..4 {
                    for (h, d) in direct[c].iter_mut().enumerate() {
                        let w = if h == 0 { 1.0 } else { 2.0 };
                        *d += Complex64::from_polar(w / fine as f64, -(h as f64) * psi)
                            * (p[c] - p0[c]);
                    }
                }
                for q in 0..MOTION_VARIABLES {
                    let (mut a, mut b) = (m, m);
                    nudge(&mut a, q, steps[q]);
                    nudge(&mut b, q, -steps[q]);
                    let pa =
                        aero::quasi_steady(af, &air, &x, &f, &a, Approximations::NONE).vector();
                    let pb =
                        aero::quasi_steady(af, &air, &x, &f, &b, Approximations::NONE).vector();
                    for c in 0..4 {
                        jac_mean[q][c] += (pa[c] - pb[c]) / (2.0 * steps[q]) / fine as f64;
                    }
                }
            }
            for c in 0..4 {
                let scale = direct[c].iter().fold(0.0f64, |a, z| a.max(z.norm()));
                let got = |h: usize| {
                    if h == 0 {
                        Complex64::new(sample.loads[c].mean, 0.0)
                    } else {
                        sample.loads[c].amplitudes[h - 1]
                    }
                };
                for (h, want) in direct[c].iter().enumerate() {
                    assert!(
                        (got(h) - want).norm() <= tolerance * scale,
                        "{points} points, r = {r}, component {c}, {h}P: {} vs {want}",
                        got(h)
                    );
                }
            }
            for q in 0..MOTION_VARIABLES {
                let scale = jac_mean[q].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for c in 0..4 {
                    let got = sample.jacobian[q][c].mean;
                    assert!(
                        (got - jac_mean[q][c]).abs() <= 10.0 * tolerance * scale,
                        "r = {r}: mean ∂p{c}/∂q{q} {got} vs {}",
                        jac_mean[q][c]
                    );
                }
            }
        }
    }
}

/// The dynamic loads projected like the steady ones converge with the mesh:
/// the root flap bending 1P at 20 elements within 0.5 % (and 1°) of 160
/// elements (with loads linear between the nodes (43), the paper variant,
/// it is 2.6 % off at 20 elements).
#[test]
fn projected_root_flap_bending_converges_at_20_elements() {
    let coarse = respond(&setup(example(&[])));
    let fine = respond(&setup(example(&["structure.elements=160"])));
    for (name, c) in [("flap bending", 4), ("flap shear", 2), ("lag bending", 5)] {
        let (a, b) = (coarse.root[c].amplitudes[0], fine.root[c].amplitudes[0]);
        let dev = (a.norm() - b.norm()) / b.norm();
        let phase = (a / b).arg().to_degrees();
        println!(
            "root {name} 1P: 20 elements {a:.4}, 160 elements {b:.4}: {:.3} %, {phase:.3}°",
            100.0 * dev
        );
        if c == 4 {
            assert!(dev.abs() < 0.005 && phase.abs() < 1.0);
        }
    }
}

/// The exact variant's dynamic internal loads satisfy the blade's dynamic
/// equilibrium, as the paper variant's do (tests/harmonic.rs): the hub's
/// force on the blade at harmonic i plus the projected aerodynamic force
/// (external and motion-dependent: the sum of the consistent nodal loads'
/// translations is ∫ p ds) minus the inertia force vanish, flap and lag
/// (without structural damping; in the plane of rotation the inertia term
/// carries ω² + Ω² for the spin softening). With periodic coupling too,
/// where the aerodynamic force carries the coupling terms and their
/// circulation lag.
#[test]
fn exact_root_loads_balance_aerodynamic_and_inertia_forces() {
    for coupled in ["false", "true"] {
        let s = setup(example(&[
            "structure.damping_ratio=0",
            &format!("analysis.periodic_coupling={coupled}"),
        ]));
        let r = respond(&s);
        assert_eq!(r.coupling_sweeps > 0, coupled == "true");
        assert!(r.unsteady.is_some(), "the default unsteady aerodynamics");
        let p = r.projected.as_ref().unwrap();
        let omega = s.case.operating.omega;
        let mut all = vec![
            r.mean_shift
                .iter()
                .map(|&x| Complex64::new(x, 0.0))
                .collect(),
        ];
        all.extend(r.amplitudes.iter().cloned());
        for (h, u) in r.amplitudes.iter().enumerate().take(3) {
            let w = (h + 1) as f64 * omega;
            for comp in [1usize, 2] {
                let inertial = if comp == 1 {
                    w * w + omega * omega
                } else {
                    w * w
                };
                let mut aero = Complex64::new(0.0, 0.0);
                let mut inertia = Complex64::new(0.0, 0.0);
                for e in 0..s.model.elements().len() {
                    let fe = p.element_loads(&s.model, e, h + 1, &all, omega);
                    aero += fe[comp] + fe[6 + comp];
                    // The unsteady aerodynamics' change (the default "jones"),
                    // projected from the sections as well.
                    if let Some(c) = &r.unsteady {
                        let de = c.element_loads(&s.model, e, h + 1, u);
                        aero += de[comp] + de[6 + comp];
                    }
                    let map = s.model.element_dof_indices(e);
                    let m = s.model.element_mass(e);
                    for row in [comp, 6 + comp] {
                        for (b, ib) in map.iter().enumerate() {
                            if let Some(i) = *ib {
                                inertia += u[i] * (-inertial * m[row][b]);
                            }
                        }
                    }
                }
                let root = r.root[comp].amplitudes[h];
                let residual = root + aero - inertia;
                assert!(
                    residual.norm() < 1e-6 * root.norm().max(aero.norm()),
                    "coupled {coupled}, harmonic {}, component {comp}: root {root}, aero {aero}, \
                 inertia {inertia}",
                    h + 1
                );
            }
        }
    }
}

/// The exact variant's few azimuth samples of the section model
/// (`harmonic::exact_samples`: 24 for n = 5, 44 with periodic coupling)
/// against a fine reference of 720 samples on the example: the 1P
/// amplitudes of tip u_z, tip twist, root flap and lag bending within 2e-3
/// (measured ≤ 1.1e-3, docs/harmonic.md "Cost"), the tip mean within 5e-4
/// and the 2P flap shear within 1 % (measured ≤ 0.45 %).
#[test]
fn few_azimuth_samples_match_the_fine_reference() {
    for coupled in [false, true] {
        let c = if coupled { "true" } else { "false" };
        let s = setup(example(&[&format!("analysis.periodic_coupling={c}")]));
        let options = HarmonicOptions::from_case(&s.case);
        assert_eq!(
            harmonic::exact_samples(options.harmonics, coupled),
            if coupled { 44 } else { 24 }
        );
        let solve = |o: HarmonicOptions| {
            harmonic::solve(&s.case, &s.airfoils, &s.model, &s.state, &s.modes, o).unwrap()
        };
        let few = solve(options);
        let fine = solve(HarmonicOptions {
            exact_azimuth_points: Some(720),
            ..options
        });
        let rel = |a: Complex64, b: Complex64| (a - b).norm() / b.norm();
        for (what, a, b) in [
            ("tip u_z", &few.tip[2], &fine.tip[2]),
            ("tip twist", &few.tip[3], &fine.tip[3]),
            ("root flap", &few.root[4], &fine.root[4]),
            ("root lag", &few.root[5], &fine.root[5]),
        ] {
            let e = rel(a.amplitudes[0], b.amplitudes[0]);
            println!("coupled {coupled}, {what} 1P: {e:.2e}");
            assert!(e < 2e-3, "coupled {coupled}, {what} 1P: {e:.2e}");
        }
        let mean = (few.tip[2].mean - fine.tip[2].mean).abs() / fine.tip[2].mean.abs();
        assert!(mean < 5e-4, "coupled {coupled}, tip mean: {mean:.2e}");
        let e = rel(few.root[2].amplitudes[1], fine.root[2].amplitudes[1]);
        println!("coupled {coupled}, tip mean {mean:.2e}, root flap shear 2P: {e:.2e}");
        assert!(e < 1e-2, "coupled {coupled}, root flap shear 2P: {e:.2e}");
    }
}
