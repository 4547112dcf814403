//! The steady aeroelastic equilibrium (3) of the elastic blade.

use liftprop::airfoil;
use liftprop::beam::{BeamModel, StaticOptions};
use liftprop::case::{Case, Override};
use liftprop::interp::linear_clamped;
use liftprop::steady::{self, ElasticError, ElasticOptions, SteadyElastic};

fn example(sets: &[&str]) -> Case {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    Case::example(&o).unwrap()
}

fn solve(case: &Case) -> Result<SteadyElastic, ElasticError> {
    let a = airfoil::load(case).unwrap();
    let m = BeamModel::from_case(case);
    steady::elastic(case, &a, &m, ElasticOptions::default())
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// A (nearly) rigid blade reproduces the rigid-blade aerodynamics.
#[test]
fn stiff_blade_reproduces_the_rigid_solution() {
    let case = example(&[
        "blade.ei_flap=1e9",
        "blade.ei_edge=1e10",
        "blade.gj=1e9",
        "blade.ea=1e12",
        "blade.ga_flap=1e12",
        "blade.ga_edge=1e12",
    ]);
    let s = solve(&case).unwrap();
    let rigid = steady::rigid(&case, &airfoil::load(&case).unwrap()).unwrap();
    assert!(
        rel(s.aero.thrust, rigid.thrust) < 1e-5,
        "{} vs {}",
        s.aero.thrust,
        rigid.thrust
    );
    assert!(rel(s.aero.power, rigid.power) < 1e-5);
    assert!(s.tip_deflection[2].abs() < 1e-5, "{:?}", s.tip_deflection);
}

/// Global equilibrium: the clamp's reaction from the finite elements equals
/// minus the integrated aerodynamic and centrifugal loads on the deformed
/// blade (forces), and their moments about the root (flap and lag bending).
#[test]
fn root_reaction_balances_the_integrated_loads() {
    let case = example(&[]);
    let s = solve(&case).unwrap();
    let s_res = s.clone();
    let s_loads = |r: &SteadyElastic, x: f64| r.loads.at(x);
    let w2 = case.operating.omega.powi(2);
    let b = &case.blade;
    let nodes = &s.nodes;
    let xs: Vec<f64> = nodes.iter().map(|n| n.s).collect();
    let col = |k: usize| -> Vec<f64> { nodes.iter().map(|n| n.displacement[k]).collect() };
    let (ux, uy, uz) = (col(0), col(1), col(2));

    // Fine trapezoidal quadrature of the loads per length along the blade.
    let n = 20000;
    let (s0, s1) = (xs[0], xs[xs.len() - 1]);
    let mut f = [0.0; 3];
    let mut m = [0.0; 3];
    for i in 0..=n {
        let s = s0 + (s1 - s0) * i as f64 / n as f64;
        let w = if i == 0 || i == n { 0.5 } else { 1.0 } * (s1 - s0) / n as f64;
        let pos = [
            s + linear_clamped(&xs, &ux, s),
            linear_clamped(&xs, &uy, s),
            linear_clamped(&xs, &uz, s),
        ];
        let mass = linear_clamped(&b.r, &b.mass, s);
        let q = s_loads(&s_res, s);
        let load = [q[0] + mass * w2 * pos[0], q[1] + mass * w2 * pos[1], q[2]];
        let arm = [pos[0] - s0, pos[1], pos[2]];
        for d in 0..3 {
            f[d] += w * load[d];
        }
        m[1] += w * (arm[2] * load[0] - arm[0] * load[2]);
        m[2] += w * (arm[0] * load[1] - arm[1] * load[0]);
    }
    let r = nodes[0].internal;
    // The reaction is minus the applied loads. (The elements integrate the
    // loads with 5 Gauss points each; the √(R − r)-like fall of the lift at
    // the tip makes that 1.5e-4 short of the fine quadrature here.)
    assert!(rel(-r[0], f[0]) < 1e-4, "axial {} vs {}", -r[0], f[0]);
    assert!(rel(-r[1], f[1]) < 1e-3, "lag shear {} vs {}", -r[1], f[1]);
    assert!(rel(-r[2], f[2]) < 5e-4, "flap shear {} vs {}", -r[2], f[2]);
    assert!(rel(-r[4], m[1]) < 1e-2, "flap moment {} vs {}", -r[4], m[1]);
    assert!(rel(-r[5], m[2]) < 1e-2, "lag moment {} vs {}", -r[5], m[2]);
    // The flap shear at the root carries the thrust of one blade.
    assert!(
        rel(-r[2], s.aero.thrust / 2.0) < 2e-2,
        "{} vs T/2 = {}",
        -r[2],
        s.aero.thrust / 2.0
    );
}

/// Refinement: elements 20 → 40 and sections 40 → 80 change little
/// (measured: tip flap deflection 0.11 % and 0.22 %, thrust less).
#[test]
fn converges_under_element_and_section_refinement() {
    let base = solve(&example(&[])).unwrap();
    let fine_mesh = solve(&example(&["structure.elements=40"])).unwrap();
    let fine_aero = solve(&example(&["analysis.sections=80"])).unwrap();
    assert!(rel(fine_mesh.tip_deflection[2], base.tip_deflection[2]) < 3e-3);
    assert!(rel(fine_mesh.aero.thrust, base.aero.thrust) < 1e-3);
    assert!(rel(fine_aero.aero.thrust, base.aero.thrust) < 5e-3);
    assert!(rel(fine_aero.tip_deflection[2], base.tip_deflection[2]) < 5e-3);
}

/// Centrifugal stiffening: under the same aerodynamic loads the rotating
/// blade deflects far less in flap than the non-rotating one.
#[test]
fn centrifugal_stiffening_reduces_flap_deflection() {
    let case = example(&[]);
    let s = solve(&case).unwrap();
    let model = BeamModel::from_case(&case);
    let f = model.distributed_load_vector_fn(&|x| s.loads.at(x));
    let still = model
        .static_equilibrium(0.0, Some(&f), StaticOptions::default())
        .unwrap();
    let uz_still = still.u[still.u.len() - 4];
    assert!(
        s.tip_deflection[2] < 0.5 * uz_still,
        "{} vs {}",
        s.tip_deflection[2],
        uz_still
    );
}

/// Elastic twist feeds back the way physics says: with the shear centre well
/// behind the quarter chord the lift twists the blade nose up and raises the
/// thrust above the rigid value.
#[test]
fn elastic_twist_feeds_back() {
    let case = example(&["blade.shear_center=0.2", "blade.gj=40"]);
    let s = solve(&case).unwrap();
    let rigid = steady::rigid(&case, &airfoil::load(&case).unwrap()).unwrap();
    assert!(s.tip_twist > 0.0, "twist {}", s.tip_twist);
    assert!(
        s.aero.thrust > 1.01 * rigid.thrust,
        "{} vs {}",
        s.aero.thrust,
        rigid.thrust
    );
}

/// A torsionally weak blade with the shear centre far aft diverges: an error
/// that says so, not a number.
#[test]
fn torsional_divergence_is_an_error() {
    let case = example(&["blade.shear_center=0.9", "blade.gj=0.3"]);
    match solve(&case) {
        Err(ElasticError::Diverged { what, .. }) => assert!(what.contains("twist"), "{what}"),
        Err(ElasticError::NotConverged { .. }) => {}
        other => panic!("expected divergence, got {other:?}"),
    }
}

/// The blade the OpenMDAO example's optimiser reaches with the defaults
/// (docs/python.md: chord 76–120 mm, twist 19° at the root to 3–5°
/// outboard, in the example's cruise): below about 1950 rpm its steady
/// iteration converges (slowly: the fixed-point map's largest eigenvalue
/// approaches 1), above it the map's largest real eigenvalue exceeds 1 — the
/// deformation runs away along the twist at the smallest relaxation, a
/// static aeroelastic divergence — and the error says so within a few
/// iterations instead of failing to converge after 100. The harmonic
/// analysis finds a non-oscillatory unstable damped mode of this blade
/// already at 1850 rpm (its frozen inflow lacks the stabilising response of
/// λ₀ to the thrust that the steady iteration has).
#[test]
fn the_optimisers_divergent_blade_is_diagnosed() {
    let blade = [
        "blade.chord=[0.07577,0.10061,0.11189,0.11651,0.11697,0.10742,0.08987,0.11784,0.12,0.1121]",
        "blade.twist_deg=[19.384,11.927,10.519,9.545,9.220,8.806,9.964,3.738,3.332,5.192]",
    ];
    let at = |rpm: f64| {
        let mut sets = blade.to_vec();
        let r = format!("operating.rpm={rpm}");
        sets.push(&r);
        solve(&example(&sets))
    };
    let slow = at(1850.0).expect("converges below the divergence");
    assert!(slow.iterations > 20, "{}", slow.iterations);
    for rpm in [2000.0, 2200.0] {
        match at(rpm) {
            Err(ElasticError::Diverged { iterations, what }) => {
                assert!(iterations < 30, "{rpm} rpm: {iterations}");
                assert!(what.contains("static aeroelastic divergence"), "{what}");
            }
            other => panic!("{rpm} rpm: expected the divergence, got {other:?}"),
        }
    }
}
