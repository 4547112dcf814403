//! Section stress recovery against engineering beam theory.

use std::path::Path;

use liftprop::beam::{BeamModel, StaticOptions};
use liftprop::case::{Case, Format, Override};
use liftprop::inflow::Harmonics;
use liftprop::stress;

/// A straight, untwisted-along-the-span cantilever (constant pitch θ from
/// `twist_deg`) from r₀ = 0.2 m to R = 1.2 m with four stress points.
fn cantilever(sets: &[&str]) -> Case {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    Case::from_text(CANTILEVER, Format::Toml, "cantilever", Path::new("."), &o).unwrap()
}

const CANTILEVER: &str = r#"
[rotor]
blades = 2
radius = 1.2
hub_radius = 0.2
[blade]
r = [0.2, 1.2]
chord = 0.1
twist_deg = 0.0
airfoil = "thin"
mass = 0.5
ea = 2.0e7
ei_flap = 400.0
ei_edge = 2.0e4
gj = 300.0
polar_inertia = 4e-4
[airfoils.thin]
model = "thin-airfoil"
[operating]
omega = 0.0
v_inf = 0.0
rho = 0.0
[structure]
elements = 10
[stress.points.upper]
y = 0.0
z = 0.006
modulus = 1.1e11
[stress.points.lower]
y = 0.0
z = -0.006
modulus = 1.1e11
[stress.points.leading_edge]
y = 0.04
z = 0.001
modulus = 4.0e10
[stress.points.trailing_edge]
y = -0.05
z = 0.0
modulus = 4.0e10
"#;

/// The internal loads at every node of the cantilever under uniform loads
/// per length (p_x, p_y, p_z, m_x) at `omega`, as the harmonic results carry
/// them: [Harmonics; 6] with no harmonics.
fn internal_loads(case: &Case, p: [f64; 4], omega: f64) -> (BeamModel, Vec<[Harmonics; 6]>) {
    let model = BeamModel::from_case(case);
    let f = model.distributed_load_vector_fn(&|_| p);
    let mut prepared = model.prepare_static(omega);
    let sol = model
        .static_equilibrium_prepared(&mut prepared, Some(&f), StaticOptions::default(), None)
        .unwrap();
    let e = model.elements().len();
    let loads = (0..=e)
        .map(|j| {
            let f = if j < e {
                model.element_end_forces(j, &sol.u, omega, &sol.stress, &|_| p)
            } else {
                [0.0; 12]
            };
            std::array::from_fn(|k| Harmonics {
                mean: f[k],
                amplitudes: vec![],
            })
        })
        .collect();
    (model, loads)
}

/// A cantilever of length L under uniform loads q_z (flap) and q_y (lag):
/// the bending moments at distance x from the root are q (L − x)²/2
/// (Gere & Timoshenko, *Mechanics of Materials*, cantilever with uniform
/// load), and the axial stress at (y, z) in principal axes is
/// σ = −E z M_c/EI_flap + E y M_n/EI_edge (Navier), with the moments
/// projected on the chord c = (0, cos θ, sin θ) and the chord normal
/// n = (0, −sin θ, cos θ). The flap moment of an upward load compresses
/// the upper surface; a load towards the leading edge compresses it.
#[test]
fn cantilever_bending_stress_is_navier() {
    for pitch in [0.0f64, 30.0] {
        let case = cantilever(&[&format!("blade.twist_deg={pitch}")]);
        let (qy, qz) = (20.0, 50.0);
        let (model, loads) = internal_loads(&case, [0.0, qy, qz, 0.0], 0.0);
        let field = stress::recover(&case, &model, &loads);
        let th = pitch.to_radians();
        let length = 1.0;
        for (j, node) in field.iter().enumerate() {
            let x = node.s - 0.2;
            // Moments the inboard part exerts on the outboard part: +M_y for
            // an upward load, −M_z for a load towards +y.
            let my = qz * (length - x).powi(2) / 2.0;
            let mz = -qy * (length - x).powi(2) / 2.0;
            let mc = my * th.cos() + mz * th.sin();
            let mn = -my * th.sin() + mz * th.cos();
            // To 1e-3 of the section's peak stress: the beam is solved with
            // its moderate-deflection nonlinearity (tip deflection 1.6 % of
            // the length; 2e-4 here), which linear beam theory leaves out.
            let peak = node.sigma.iter().map(|h| h.mean.abs()).fold(1e3, f64::max);
            for (p, sigma) in case.stress_points.iter().zip(&node.sigma) {
                let (y, z, e) = (p.y[0], p.z[0], p.modulus[0]);
                let want = -e * z * mc / 400.0 + e * y * mn / 2.0e4;
                assert!(
                    (sigma.mean - want).abs() < 1e-3 * peak,
                    "θ = {pitch}°, node {j}, {}: σ = {} vs beam theory {want}",
                    p.name,
                    sigma.mean
                );
            }
        }
        // The root: upward load, untwisted: the upper fibre in compression.
        if pitch == 0.0 {
            assert!(field[0].sigma[case_index(&case, "upper")].mean < 0.0);
            assert!(field[0].sigma[case_index(&case, "lower")].mean > 0.0);
            // The leading edge compressed by the lead-wise load.
            assert!(field[0].sigma[case_index(&case, "leading_edge")].mean < 0.0);
        }
    }
}

fn case_index(case: &Case, name: &str) -> usize {
    case.stress_points
        .iter()
        .position(|p| p.name == name)
        .unwrap()
}

/// The rotating cantilever in vacuo carries its centrifugal force alone:
/// N(r) = m Ω² (R² − r²)/2 for a constant mass per length m (the integral of
/// m Ω² r' from r to R), and σ = E N/EA at every point (no bending).
#[test]
fn centrifugal_stress_is_n_over_a() {
    let case = cantilever(&[]);
    let omega = 150.0;
    let (model, loads) = internal_loads(&case, [0.0; 4], omega);
    let field = stress::recover(&case, &model, &loads);
    for node in &field {
        let n = 0.5 * 0.5 * omega * omega * (1.2f64.powi(2) - node.s.powi(2));
        // To 1e-3 of the section's peak stress: the closed form leaves out
        // the centrifugal force of the blade's own elongation (strain
        // 4e-4 at the root: 2e-4 more N) and the nonlinear beam's small
        // bending moments (0.04 N m at the root).
        let peak = node.sigma.iter().map(|h| h.mean.abs()).fold(1e3, f64::max);
        for (p, sigma) in case.stress_points.iter().zip(&node.sigma) {
            let want = p.modulus[0] * n / 2.0e7;
            assert!(
                (sigma.mean - want).abs() < 1e-3 * peak,
                "s = {}, {}: σ = {} vs N/A·E/E_ref = {want}",
                node.s,
                p.name,
                sigma.mean
            );
        }
    }
}

/// Harmonics pass through the linear map: the alternating stress of a
/// 1P load is the static stress of its amplitude.
#[test]
fn harmonics_map_linearly() {
    let case = cantilever(&[]);
    let model = BeamModel::from_case(&case);
    let one = |mean: f64, amp: f64| Harmonics {
        mean,
        amplitudes: vec![num_complex::Complex64::new(0.0, amp)],
    };
    let loads = [
        one(0.0, 0.0),
        one(0.0, 0.0),
        one(0.0, 0.0),
        one(0.0, 0.0),
        one(100.0, 30.0),
        one(0.0, 0.0),
    ];
    let s = stress::at_root(&case, &model, &loads);
    let up = &s[case_index(&case, "upper")];
    // σ = −E z M_y / EI_flap at the root: mean −1.1e11 · 0.006 · 100 / 400.
    assert!((up.mean + 1.1e11 * 0.006 * 100.0 / 400.0).abs() < 1e-3);
    assert!((up.alternating() - 1.1e11 * 0.006 * 30.0 / 400.0).abs() < 1e-3 * up.alternating());
}

/// Bad stress-point keys are reported with their path.
#[test]
fn bad_stress_points_are_named() {
    let bad = format!(
        "{CANTILEVER}\n[stress.points.cap]\ny = 0.0\nz = 5.0\nmodulus = -1.0\n[fatigue]\nultimate_strength = 1e8\nendurance_limit = 2e8\n"
    );
    let e = Case::from_text(&bad, Format::Toml, "bad", Path::new("."), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("stress.points.cap.modulus"), "{e}");
    assert!(e.contains("stress.points.cap"), "{e}");
    assert!(e.contains("fatigue.endurance_limit"), "{e}");
}
