//! The steady state of the paper's section 4.1: blade element theory on the
//! fictive axisymmetric condition with the uniform inflow of (28).
//!
//! Every section sees U_T = Ω r and U_P = v∞ sin α_H + λ₀ Ω R; λ₀ and c_T are
//! found together, λ₀ = c_T(λ₀) / (2 √(μ² + (μ_z + λ₀)²)), by Brent's method
//! on λ₀ (c_T falls as λ₀ grows, so the root is unique on the branch with the
//! sign of the thrust). Prandtl's tip and root loss attenuates the lift. The
//! sections are equal annuli from the hub radius to the tip, evaluated at
//! their midpoints (`analysis.sections`); chord and twist are interpolated
//! linearly between the case's stations, and each section takes the airfoil
//! of its nearest station. This module covers the rigid blade; the precone
//! angle is neglected in the aerodynamics (cos β_p ≈ 1).
//!
//! Optionally (`analysis.steady_inflow = "bemt"`) classical annular blade
//! element momentum theory for the axial flow component, solved as CCBlade
//! does (Ning 2014, Wind Energy 17): per section a 1-D residual in the inflow
//! angle Φ — blade-element thrust minus annular momentum thrust
//! 4πρ r F (V_x + v_i) v_i, with v_i = Ω r tan Φ − V_x — bracketed from
//! Φ(v_i = 0) upwards and solved by Brent's method; Prandtl's F enters the
//! momentum side, swirl is neglected. λ₀ for the harmonic stage then follows
//! from the rotor's c_T through (28).

use serde::Serialize;

use crate::aero::{self, Air, SectionFlow};
use crate::airfoil::AirfoilModel;
use crate::case::{Case, SteadyInflow};
use crate::inflow;
use crate::interp::{Akima, HermitePoint, brent, linear_clamped};

/// One blade section of the steady solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionResult {
    /// Radius, m.
    pub r: f64,
    /// Annulus width, m.
    pub dr: f64,
    /// Chord, m.
    pub chord: f64,
    /// Pitch θ (twist + collective), rad.
    pub theta: f64,
    /// Inflow angle Φ, rad.
    pub phi: f64,
    /// Angle of attack θ − Φ (the polar's α), rad.
    pub alpha: f64,
    /// Resultant air speed w, m/s.
    pub w: f64,
    /// Reynolds number.
    pub reynolds: f64,
    /// Mach number.
    pub mach: f64,
    /// Lift coefficient (before the loss factor).
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Quarter-chord moment coefficient.
    pub cm: f64,
    /// Lift-curve slope at the operating point, 1/rad.
    pub cl_alpha: f64,
    /// Zero-lift angle of the polar at the section's Re and M, rad (NaN if none).
    pub alpha_zero: f64,
    /// Prandtl loss factor (on the lift for uniform inflow, on the momentum
    /// balance for BEMT).
    pub loss: f64,
    /// Lift per length (with the loss factor for uniform inflow), N/m.
    pub lift: f64,
    /// Drag per length, N/m.
    pub drag: f64,
    /// Thrust per length of one blade, N/m.
    pub thrust_per_length: f64,
    /// In-plane force per length opposing the rotation, N/m.
    pub in_plane_per_length: f64,
    /// α outside the tabulated polar (post-stall model used).
    pub post_stall: bool,
}

/// The steady aerodynamic solution of the rotor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyAero {
    /// Rotor thrust T, N.
    pub thrust: f64,
    /// Rotor torque Q, N m.
    pub torque: f64,
    /// Shaft power P = Q Ω, W.
    pub power: f64,
    /// Thrust coefficient c_T = T / (ρ π R² (Ω R)²) (28).
    pub ct: f64,
    /// Power coefficient c_P = P / (ρ π R² (Ω R)³).
    pub cp: f64,
    /// Mean induced inflow ratio λ₀ (28).
    pub lambda0: f64,
    /// Advance ratio μ (14).
    pub mu: f64,
    /// Axial advance ratio μ_z (24).
    pub mu_z: f64,
    /// Figure of merit c_T^{3/2} / (√2 c_P), in hover (v∞ = 0) only.
    pub figure_of_merit: Option<f64>,
    /// Propulsive efficiency T v∞ / P, in axial flight (α_H = 90°) only.
    pub propulsive_efficiency: Option<f64>,
    /// Brent iterations of the λ₀ solve (uniform inflow), or the largest
    /// number of iterations of a section (BEMT).
    pub iterations: usize,
    /// The inflow model used.
    pub inflow_model: &'static str,
    /// Sections, root to tip.
    pub sections: Vec<SectionResult>,
    /// Things the user should know (post-stall sections, polars clamped).
    pub warnings: Vec<String>,
}

/// Why the steady solution failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    /// The case does not rotate.
    #[error("the steady state needs rotation: operating.omega is 0")]
    NotRotating,
    /// No inflow ratio satisfies (28) together with the blade element thrust.
    #[error(
        "the uniform inflow λ₀ of (28) did not converge: {message} (after {iterations} \
         evaluations, last residual {residual:.3e})"
    )]
    Inflow {
        /// What happened.
        message: String,
        /// Blade-element evaluations done.
        iterations: usize,
        /// |λ − c_T/(2√(μ² + (μ_z + λ)²))| at the last evaluation.
        residual: f64,
    },
}

/// One blade section's geometry: (r, dr, chord, θ, airfoil index).
pub(crate) type Geometry = (f64, f64, f64, f64, usize);

/// The blade sections of a case.
fn sections_of(case: &Case) -> Vec<Geometry> {
    let (r0, r1) = (case.rotor.hub_radius, case.rotor.radius);
    let n = case.analysis.sections;
    let dr = (r1 - r0) / n as f64;
    (0..n)
        .map(|i| section_at(case, r0 + (i as f64 + 0.5) * dr, dr))
        .collect()
}

/// The geometry of a section at radius r (annulus width dr).
pub(crate) fn section_at(case: &Case, r: f64, dr: f64) -> Geometry {
    let b = &case.blade;
    let nearest =
        b.r.iter()
            .enumerate()
            .min_by(|x, y| (x.1 - r).abs().total_cmp(&(y.1 - r).abs()))
            .map_or(0, |(k, _)| k);
    (
        r,
        dr,
        linear_clamped(&b.r, &b.chord, r),
        linear_clamped(&b.r, &b.twist, r) + case.rotor.collective,
        b.airfoil[nearest],
    )
}

struct Evaluation {
    flows: Vec<SectionFlow>,
    thrust: f64,
    torque: f64,
}

pub(crate) fn air_of(case: &Case) -> Air {
    let op = &case.operating;
    Air {
        rho: op.rho,
        speed_of_sound: op.speed_of_sound,
        kinematic_viscosity: op.kinematic_viscosity,
    }
}

/// Blade element loads with the perpendicular air speed U_P of each section
/// (lift attenuated by Prandtl's factor for the uniform inflow, not for BEMT).
fn evaluate_with(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
    u_p: &[f64],
) -> Evaluation {
    evaluate_disturbed(case, geometry, airfoils, u_p, 0.0)
}

/// As [`evaluate_with`] with `tangential` (m/s) added to every section's
/// tangential speed: U_T = Ω r + `tangential` ([`Disturbance`]).
fn evaluate_disturbed(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
    u_p: &[f64],
    tangential: f64,
) -> Evaluation {
    let loss_on_lift = case.analysis.steady_inflow == SteadyInflow::Uniform;
    let op = &case.operating;
    let rot = &case.rotor;
    let air = air_of(case);
    let n = rot.blades as f64;
    let mut thrust = 0.0;
    let mut torque = 0.0;
    let flows = geometry
        .iter()
        .zip(u_p)
        .map(|(&(r, dr, chord, theta, af), &up)| {
            let f = aero::section(
                &airfoils[af],
                &air,
                op.omega * r + tangential,
                up,
                theta,
                chord,
                r,
                (rot.blades, rot.hub_radius, rot.radius),
                loss_on_lift,
            );
            thrust += n * f.thrust * dr;
            torque += n * f.in_plane * r * dr;
            f
        })
        .collect();
    Evaluation {
        flows,
        thrust,
        torque,
    }
}

fn evaluate(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
    lambda0: f64,
) -> Evaluation {
    let op = &case.operating;
    let u_p = op.v_inf * op.alpha_h.sin() + lambda0 * op.omega * case.rotor.radius;
    evaluate_with(case, geometry, airfoils, &vec![u_p; geometry.len()])
}

/// Annular BEMT: per section the perpendicular air speed V_x + v_i that
/// balances blade-element and momentum thrust, and the Brent iterations used.
fn bemt_inflow(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
) -> Result<(Vec<f64>, usize), SteadyError> {
    let op = &case.operating;
    let rot = &case.rotor;
    let air = air_of(case);
    let v_x = op.v_inf * op.alpha_h.sin();
    let n = rot.blades as f64;
    let mut most = 0;
    let mut out = Vec::with_capacity(case.analysis.sections);
    for &(r, _, chord, theta, af) in geometry {
        let v_y = op.omega * r;
        // Residual in Φ: element thrust − momentum thrust, both per unit span.
        let residual = |phi: f64| {
            let u = v_y * phi.tan();
            let v_i = u - v_x;
            let f = aero::section(
                &airfoils[af],
                &air,
                v_y,
                u,
                theta,
                chord,
                r,
                (rot.blades, rot.hub_radius, rot.radius),
                false,
            );
            let element = n * f.thrust;
            let momentum = 4.0 * std::f64::consts::PI * r * op.rho * f.loss * u * v_i;
            element - momentum
        };
        let phi0 = v_x.atan2(v_y).max(1e-9);
        if residual(phi0) <= 0.0 {
            // No thrust even without induced velocity: no induction.
            out.push(v_x);
            continue;
        }
        let mut hi = phi0 + 0.02;
        while residual(hi) > 0.0 {
            hi += 0.02;
            if hi > 1.4 {
                return Err(SteadyError::Inflow {
                    message: format!("no BEMT inflow angle balances the thrust at r = {r:.4} m"),
                    iterations: 0,
                    residual: residual(hi).abs(),
                });
            }
        }
        let (phi, it) = brent(residual, phi0, hi, 1e-12, 200).ok_or(SteadyError::Inflow {
            message: format!("BEMT residual not bracketed at r = {r:.4} m"),
            iterations: 0,
            residual: f64::NAN,
        })?;
        most = most.max(it);
        out.push(v_y * phi.tan());
    }
    Ok((out, most))
}

/// Advancing-tip Mach number above which the section speeds count as
/// transonic: the drag rise of thin sections starts near M = 0.7–0.8 and the
/// quasi-steady, incompressible model of the paper loses its basis as the
/// flow turns locally supersonic.
pub const TRANSONIC_TIP_MACH: f64 = 0.9;

/// How far (in Mach number) the advancing tip may exceed the highest Mach
/// number of the polar tables before it is said: the polars' Prandtl–Glauert
/// scaling of c_lα alone changes by about 10 % over 0.1 near M = 0.6.
pub const POLAR_MACH_MARGIN: f64 = 0.1;

/// Warnings about the operating point that the results do not show by
/// themselves: transonic or supersonic section speeds, the polars' Mach
/// range exceeded at the advancing tip, the vortex-ring state in descent,
/// and airfoil polars whose lift is not physical.
fn operating_warnings(case: &Case, airfoils: &[AirfoilModel], thrust: f64) -> Vec<String> {
    let op = &case.operating;
    let rot = &case.rotor;
    let mut out = Vec::new();
    if op.rho == 0.0 {
        return out;
    }
    let advancing = (op.omega * rot.radius + op.v_inf * op.alpha_h.cos()) / op.speed_of_sound;
    if advancing > TRANSONIC_TIP_MACH {
        out.push(format!(
            "advancing-tip Mach number {advancing:.3} exceeds {TRANSONIC_TIP_MACH}: {} section \
             speeds, where the quasi-steady aerodynamics and the polars' interpolation in Mach \
             do not hold (shocks, drag rise); loads there are not reliable",
            if advancing >= 1.0 {
                "supersonic"
            } else {
                "transonic"
            }
        ));
    }
    let top_mach = airfoils
        .iter()
        .filter_map(|a| match a {
            AirfoilModel::Tables(set) => Some(set.ranges().1.1),
            AirfoilModel::Thin { .. } => None,
        })
        .fold(f64::NAN, f64::min);
    if top_mach.is_finite() && advancing > top_mach + POLAR_MACH_MARGIN {
        out.push(format!(
            "the advancing tip reaches Mach {advancing:.3}, beyond the polar tables (up to Mach \
             {top_mach}) by {:.2}: the coefficients of the highest-Mach table are used there, \
             without the compressibility the tables leave out",
            advancing - top_mach
        ));
    }
    // Vortex-ring state: axial descent V_d = −v∞ sin α_H between 0 and
    // 2 v_h (v_h = √(T / 2ρA), the hover induced velocity of this thrust),
    // where the wake is not a slipstream and momentum theory, and with it
    // the inflow (28), has no solution of the assumed form (Johnson,
    // *Helicopter Theory*, 1980, §4.1.2 and figure 4-4).
    let descent = -op.v_inf * op.alpha_h.sin();
    if descent > 0.0 && thrust > 0.0 {
        let v_h = (thrust / (2.0 * op.rho * std::f64::consts::PI * rot.radius * rot.radius)).sqrt();
        if descent < 2.0 * v_h {
            out.push(format!(
                "descent through the disk at {descent:.2} m/s = {:.2} v_h (v_h = √(T/2ρA) = \
                 {v_h:.2} m/s): vortex-ring or turbulent-wake state (0 < V_d < 2 v_h), where the \
                 momentum theory behind the inflow (28) does not hold; thrust, power, the \
                 efficiency and the loads are not reliable",
                descent / v_h
            ));
        }
    }
    let names: Vec<&str> = case.airfoils.iter().map(|a| a.name.as_str()).collect();
    out.extend(crate::airfoil::plausibility(airfoils, &names));
    out
}

/// The steady solution of the rigid blade (no elastic deformation).
pub fn rigid(case: &Case, airfoils: &[AirfoilModel]) -> Result<SteadyAero, SteadyError> {
    solve(case, sections_of(case), airfoils, None, true)
}

/// The steady blade element solution for the given section geometry (the
/// pitch θ includes any elastic twist). `guess`: a λ₀ near the solution, to
/// bracket the root tightly (the aeroelastic iteration passes the previous
/// one); `details`: also find each section's zero-lift angle and the
/// warnings (costly; only for the final result).
fn solve(
    case: &Case,
    geometry: Vec<Geometry>,
    airfoils: &[AirfoilModel],
    guess: Option<f64>,
    details: bool,
) -> Result<SteadyAero, SteadyError> {
    solve_inflow(
        case,
        geometry,
        airfoils,
        Inflow::Solve {
            guess,
            tolerance: 1e-13,
        },
        details,
    )
}

/// The chord-Newton solution of (28) of [`Inflow::Chord`]: `None` when the
/// mode is another one or the steps do not converge within a few evaluations.
/// `advance`: (μ, μ_z); `first`: the evaluation at the start, if known.
fn chord_inflow(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
    mode: Inflow,
    norm: f64,
    (mu, mu_z): (f64, f64),
    first: Option<Evaluation>,
) -> Option<(Evaluation, f64, usize)> {
    let Inflow::Chord {
        start,
        slope,
        tolerance,
    } = mode
    else {
        return None;
    };
    if norm <= 0.0 {
        return None;
    }
    let g_of = |l: f64, ev: &Evaluation| {
        l - ev.thrust / norm / (2.0 * (mu * mu + (mu_z + l) * (mu_z + l)).sqrt())
    };
    let g_at = |l: f64| {
        let ev = evaluate(case, geometry, airfoils, l);
        let g = g_of(l, &ev);
        (ev, g)
    };
    // Secant steps; the first with the given slope, or a finite difference.
    let mut l = start;
    let (mut ev, mut g) = match first {
        Some(ev) => {
            let g = g_of(l, &ev);
            (ev, g)
        }
        None => g_at(l),
    };
    let mut evaluations = 1;
    let mut slope = match slope {
        Some(d) => d,
        None => {
            let h = 1e-4 * l.abs().max(1e-6);
            let (_, gh) = g_at(l + h);
            evaluations += 1;
            (gh - g) / h
        }
    };
    while evaluations <= 12 {
        if g.abs() <= tolerance.max(1e-13) * l.abs().max(1e-12) {
            return Some((ev, l, evaluations));
        }
        if !(slope.is_finite() && slope > 0.0) {
            return None;
        }
        let next = l - g / slope;
        if !(next.is_finite() && mu_z + next > 0.0) {
            return None;
        }
        let (e, gn) = g_at(next);
        evaluations += 1;
        if next != l {
            slope = (gn - g) / (next - l);
        }
        (l, ev, g) = (next, e, gn);
    }
    None
}

/// The uniform inflow equation (28) of a case's operating point: the
/// residual g(λ) = λ − c_T/(2√(μ² + (μ_z + λ)²)) for a blade-element thrust.
#[derive(Debug, Clone, Copy)]
struct InflowEquation {
    /// Advance ratio μ (14).
    mu: f64,
    /// Axial advance ratio μ_z (24).
    mu_z: f64,
    /// T / c_T = ρ π R² (Ω R)², N.
    norm: f64,
}

impl InflowEquation {
    fn of(case: &Case) -> InflowEquation {
        let (op, rot) = (&case.operating, &case.rotor);
        let tip_speed = op.omega * rot.radius;
        InflowEquation {
            mu: inflow::advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius).unwrap_or(0.0),
            mu_z: inflow::axial_advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius)
                .unwrap_or(0.0),
            norm: op.rho * std::f64::consts::PI * rot.radius * rot.radius * tip_speed * tip_speed,
        }
    }

    /// g(λ) for the rotor thrust `thrust` (N) at λ.
    fn residual(&self, l: f64, thrust: f64) -> f64 {
        let (mu, mu_z) = (self.mu, self.mu_z);
        l - thrust / self.norm / (2.0 * (mu * mu + (mu_z + l) * (mu_z + l)).sqrt())
    }
}

/// How the uniform inflow λ₀ of a blade element solution is found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Inflow {
    /// Solved from (28) (Brent, to the absolute tolerance on λ₀), near the
    /// guess if given.
    Solve {
        /// A λ₀ near the root.
        guess: Option<f64>,
        /// Absolute tolerance on λ₀.
        tolerance: f64,
    },
    /// Solved by secant steps on g(λ) (monotone, dg/dλ > 1 on the branch of
    /// positive thrust) from a start near the root: a few blade element
    /// evaluations where Brent needs about nine; Brent if that does not
    /// converge quickly or leaves the branch.
    Chord {
        /// Start value of λ₀.
        start: f64,
        /// dg/dλ of the residual g of (28) at the start, if known (else a
        /// finite difference); later steps are secant steps.
        slope: Option<f64>,
        /// Converged when |g| ≤ tolerance · λ₀ (at least 1e-13).
        tolerance: f64,
    },
    /// Not solved: the given λ₀ and an extra tangential speed, m/s (the
    /// disturbed state of a [`Disturbance`]).
    Given {
        /// λ₀ (28) held fixed.
        lambda0: f64,
        /// Added to U_T = Ω r, m/s.
        tangential: f64,
    },
}

fn solve_inflow(
    case: &Case,
    geometry: Vec<Geometry>,
    airfoils: &[AirfoilModel],
    inflow_mode: Inflow,
    details: bool,
) -> Result<SteadyAero, SteadyError> {
    solve_inflow_from(case, geometry, airfoils, inflow_mode, details, None).map(|(aero, _)| aero)
}

/// As [`solve_inflow`], with the blade-element evaluation at the start λ₀
/// of an [`Inflow::Chord`] mode if already known (`first`, the same
/// geometry; ignored by the other modes), and also returning the
/// evaluation of the result (for the next solve of the same geometry).
fn solve_inflow_from(
    case: &Case,
    geometry: Vec<Geometry>,
    airfoils: &[AirfoilModel],
    inflow_mode: Inflow,
    details: bool,
    first: Option<Evaluation>,
) -> Result<(SteadyAero, Evaluation), SteadyError> {
    let (guess, tolerance) = match inflow_mode {
        Inflow::Solve { guess, tolerance } => (guess, tolerance),
        Inflow::Chord { start: l, .. } => (Some(l), 1e-13),
        Inflow::Given { lambda0, .. } => (Some(lambda0), 1e-13),
    };
    let op = &case.operating;
    let rot = &case.rotor;
    if op.omega <= 0.0 {
        return Err(SteadyError::NotRotating);
    }
    let tip_speed = op.omega * rot.radius;
    let mu = inflow::advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius).unwrap_or(0.0);
    let mu_z =
        inflow::axial_advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius).unwrap_or(0.0);
    let norm = op.rho * std::f64::consts::PI * rot.radius * rot.radius * tip_speed * tip_speed;
    let mut evaluations = 0usize;
    let mut last_residual = f64::NAN;
    let (ev, lambda0, iterations) = if let Inflow::Given {
        lambda0,
        tangential,
    } = inflow_mode
    {
        let lambda0 = if op.rho == 0.0 { 0.0 } else { lambda0 };
        let u_p = op.v_inf * op.alpha_h.sin() + lambda0 * tip_speed;
        let u_p = vec![u_p; geometry.len()];
        let ev = evaluate_disturbed(case, &geometry, airfoils, &u_p, tangential);
        (ev, lambda0, 0)
    } else if op.rho == 0.0 {
        (evaluate(case, &geometry, airfoils, 0.0), 0.0, 0)
    } else if let Some((ev, l, it)) = (case.analysis.steady_inflow == SteadyInflow::Uniform)
        .then(|| {
            chord_inflow(
                case,
                &geometry,
                airfoils,
                inflow_mode,
                norm,
                (mu, mu_z),
                first,
            )
        })
        .flatten()
    {
        (ev, l, it)
    } else if case.analysis.steady_inflow == SteadyInflow::Bemt {
        let (u_p, it) = bemt_inflow(case, &geometry, airfoils)?;
        let ev = evaluate_with(case, &geometry, airfoils, &u_p);
        let lambda0 =
            inflow::uniform_inflow(ev.thrust / norm, mu, mu_z).ok_or(SteadyError::Inflow {
                message: "no λ₀ of (28) for the BEMT thrust".into(),
                iterations: it,
                residual: f64::NAN,
            })?;
        (ev, lambda0, it)
    } else {
        let mut residual = |l: f64| {
            evaluations += 1;
            let ct = evaluate(case, &geometry, airfoils, l).thrust / norm;
            let g = l - ct / (2.0 * (mu * mu + (mu_z + l) * (mu_z + l)).sqrt());
            last_residual = g;
            g
        };
        // Positive-thrust branch first: μ_z + λ > 0; then the negative one.
        let lo = (-mu_z).max(0.0) + 1e-10;
        // A tight bracket around a good guess, if it holds the root.
        let near = guess.filter(|&g| g > lo).and_then(|g| {
            let (a, b) = ((g * 0.995).max(lo), g * 1.005);
            (residual(a) < 0.0 && residual(b) > 0.0).then_some((a, b))
        });
        let glo = if near.is_some() { -1.0 } else { residual(lo) };
        let (a, b) = if let Some(ab) = near {
            ab
        } else if glo < 0.0 {
            let mut hi = lo + 0.05;
            while residual(hi) < 0.0 && hi < 2.0 {
                hi = lo + 2.0 * (hi - lo);
            }
            (lo, hi)
        } else {
            // A non-negative residual at λ = lo. In forward flight (μ > 0)
            // the residual is continuous in λ (the square root of (28) never
            // vanishes) and negative far below, so the root lies below lo:
            // search down from there, whichever sign μ_z + λ takes (a
            // windmilling disk in climb has λ between −μ_z and 0; a lightly
            // loaded one in fast descent λ between 0 and −μ_z). In axial
            // flight (μ = 0) the branches part at μ_z + λ = 0: the negative
            // one, below −μ_z.
            let below = |residual: &mut dyn FnMut(f64) -> f64, top: f64| {
                let mut bottom = top - 0.05;
                while residual(bottom) > 0.0 && bottom > -2.0 {
                    bottom = top + 2.0 * (bottom - top);
                }
                (bottom, top)
            };
            if mu > 1e-9 {
                below(&mut residual, lo)
            } else {
                below(&mut residual, (-mu_z).min(0.0) - 1e-10)
            }
        };
        let (l, it) = match brent(&mut residual, a, b, tolerance, 200) {
            Some(x) => x,
            None => {
                return Err(SteadyError::Inflow {
                    message: "no inflow ratio brackets a root (vortex-ring state?)".into(),
                    iterations: evaluations,
                    residual: last_residual.abs(),
                });
            }
        };
        (evaluate(case, &geometry, airfoils, l), l, it)
    };
    let aero = assemble(case, &geometry, airfoils, &ev, lambda0, iterations, details);
    Ok((aero, ev))
}

/// The steady solution of an evaluation `ev` of `geometry` at the inflow
/// `lambda0` (`iterations`: what the λ₀ solve took; `details`: as in
/// [`solve`]).
fn assemble(
    case: &Case,
    geometry: &[Geometry],
    airfoils: &[AirfoilModel],
    ev: &Evaluation,
    lambda0: f64,
    iterations: usize,
    details: bool,
) -> SteadyAero {
    let op = &case.operating;
    let rot = &case.rotor;
    let tip_speed = op.omega * rot.radius;
    let mu = inflow::advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius).unwrap_or(0.0);
    let mu_z =
        inflow::axial_advance_ratio(op.v_inf, op.alpha_h, op.omega, rot.radius).unwrap_or(0.0);
    let norm = op.rho * std::f64::consts::PI * rot.radius * rot.radius * tip_speed * tip_speed;
    let power = ev.torque * op.omega;
    let (ct, cp) = if norm > 0.0 {
        (ev.thrust / norm, power / (norm * tip_speed))
    } else {
        (0.0, 0.0)
    };
    // The warnings only for the reported result (`details`): the
    // intermediate solutions of an aeroelastic iteration drop theirs, and
    // the polars' plausibility check alone costs as much as a blade-element
    // evaluation.
    let mut warnings = if details { case.warnings() } else { Vec::new() };
    if op.rho == 0.0 && details {
        warnings.push("rho = 0: in vacuo, no aerodynamic loads".to_string());
    }
    let sections: Vec<SectionResult> = geometry
        .iter()
        .zip(&ev.flows)
        .map(|(&(r, dr, chord, theta, af), f)| SectionResult {
            r,
            dr,
            chord,
            theta,
            phi: f.phi,
            alpha: f.alpha,
            w: f.w,
            reynolds: f.reynolds,
            mach: f.mach,
            cl: f.coefficients.cl,
            cd: f.coefficients.cd,
            cm: f.coefficients.cm,
            cl_alpha: f.coefficients.cl_alpha,
            alpha_zero: if details {
                airfoils[af]
                    .zero_lift_angle_from(
                        f.reynolds,
                        f.mach,
                        f.alpha - f.coefficients.cl / f.coefficients.cl_alpha,
                    )
                    .unwrap_or(f64::NAN)
            } else {
                f64::NAN
            },
            loss: f.loss,
            lift: f.lift,
            drag: f.drag,
            thrust_per_length: f.thrust,
            in_plane_per_length: f.in_plane,
            post_stall: f.coefficients.post_stall,
        })
        .collect();
    let span = |pred: &dyn Fn(&SectionFlow) -> bool| {
        let rs: Vec<f64> = sections
            .iter()
            .zip(&ev.flows)
            .filter(|(_, f)| pred(f))
            .map(|(s, _)| s.r)
            .collect();
        (!rs.is_empty()).then(|| (rs[0], rs[rs.len() - 1], rs.len()))
    };
    if op.rho > 0.0 && details {
        if let Some((a, b, n)) = span(&|f| f.coefficients.post_stall) {
            warnings.push(format!(
                "angle of attack outside the tabulated polar at {n} sections (r = {a:.3} .. {b:.3} m): \
                 post-stall (Viterna) coefficients used"
            ));
        }
        if let Some((a, b, n)) = span(&|f| f.coefficients.clamped) {
            warnings.push(format!(
                "Reynolds or Mach number outside the polar tables at {n} sections (r = {a:.3} .. {b:.3} m): \
                 nearest table used"
            ));
        }
    }
    if details {
        warnings.extend(operating_warnings(case, airfoils, ev.thrust));
    }
    let figure_of_merit = (op.v_inf == 0.0 && ct > 0.0 && cp > 0.0)
        .then(|| ct.powf(1.5) / (std::f64::consts::SQRT_2 * cp));
    // Axial climb only: in descent T v∞ sin α_H / P is negative and no
    // efficiency (the rotor then takes energy from the flow it brakes).
    let propulsive_efficiency =
        (mu.abs() < 1e-12 && op.v_inf > 0.0 && op.alpha_h.sin() > 0.0 && power > 0.0)
            .then(|| ev.thrust * op.v_inf * op.alpha_h.sin() / power);
    SteadyAero {
        thrust: ev.thrust,
        torque: ev.torque,
        power,
        ct,
        cp,
        lambda0,
        mu,
        mu_z,
        figure_of_merit,
        propulsive_efficiency,
        iterations,
        inflow_model: match case.analysis.steady_inflow {
            SteadyInflow::Uniform => "uniform",
            SteadyInflow::Bemt => "bemt",
        },
        sections,
        warnings,
    }
}

/// Settings of the aeroelastic iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticOptions {
    /// Converged when the remaining relative error of the displacements and
    /// of the thrust are both estimated below this: the last relative change
    /// ‖Δu‖/‖u‖ (and |ΔT|/T) itself, or, while the iteration contracts by a
    /// factor q < ½ per step, the a-posteriori bound q/(1 − q) times it of a
    /// linearly converging fixed point.
    pub tolerance: f64,
    /// Give up after this many aero ⇄ structure iterations.
    pub max_iterations: usize,
    /// Relaxation factor of the first displacement update, 0 < r ≤ 1; later
    /// ones are Anderson's accelerated steps, or where those are refused
    /// Aitken's dynamic relaxation (see `Anderson`).
    pub relaxation: f64,
}

impl Default for ElasticOptions {
    fn default() -> Self {
        ElasticOptions {
            tolerance: 1e-9,
            max_iterations: 100,
            relaxation: 1.0,
        }
    }
}

/// One structural node of the steady aeroelastic solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NodeResult {
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// Displacement u_x, u_y, u_z, m (blade frame).
    pub displacement: [f64; 3],
    /// Elastic twist θ_x, rad (nose up positive).
    pub twist: f64,
    /// Aerodynamic load per length at the node: p_x, p_y, p_z (N/m), m_x (N m/m).
    pub aero_load: [f64; 4],
    /// Internal force and moment that the inboard part exerts on the outboard
    /// part at this node, blade frame: [F_x, F_y, F_z, M_x, M_y, M_z] — axial,
    /// lag shear, flap shear (N), torque, flap bending, lag bending (N m). At
    /// the root, the clamp's reaction on the blade; zero at the tip.
    pub internal: [f64; 6],
}

/// The steady aeroelastic equilibrium (3) of the elastic blade.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyElastic {
    /// The aerodynamics of the deformed blade.
    pub aero: SteadyAero,
    /// The structural state (displacements, stress resultants).
    pub structure: crate::beam::StaticSolution,
    /// Aero ⇄ structure iterations.
    pub iterations: usize,
    /// Last relative displacement change.
    pub residual: f64,
    /// Tip displacement, m (blade frame).
    pub tip_deflection: [f64; 3],
    /// Elastic twist at the tip, rad.
    pub tip_twist: f64,
    /// Node results, root to tip.
    pub nodes: Vec<NodeResult>,
    /// The aerodynamic loads along the blade that the structure carries.
    pub loads: LoadDistribution,
    /// The last secant pairs of the aeroelastic iteration, to start a
    /// neighbouring design point's iteration with (see [`elastic_with`]).
    pub secant: Secant,
}

/// The last secant pairs (Δu, Δf) of an aeroelastic iteration (Anderson's
/// history, see `Anderson`): an estimate of the Jacobian of the fixed-point
/// map on a few directions, which changes little between neighbouring
/// design points, so that the first step from a warm start is already a
/// quasi-Newton step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Secant {
    /// (Δu, Δf), newest first.
    pairs: Vec<(Vec<f64>, Vec<f64>)>,
    /// The coupled λ₀ iteration's slope g′ of (28)'s residual, the load
    /// vector's derivative ∂F/∂λ₀ and the thrust's ∂T/∂λ₀ (uniform inflow),
    /// to start the next point's iteration with a coupled step.
    inflow: Option<(f64, Vec<f64>, f64)>,
}

/// Why the aeroelastic equilibrium failed (besides the aerodynamic errors).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElasticError {
    /// The aerodynamic solution failed.
    #[error(transparent)]
    Aero(#[from] SteadyError),
    /// A structural solve failed.
    #[error(transparent)]
    Structure(#[from] crate::beam::BeamError),
    /// The iteration did not converge.
    #[error(
        "steady aeroelastic equilibrium did not converge: relative displacement change \
         {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last relative displacement change.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The deformation grew without bound.
    #[error(
        "steady aeroelastic iteration diverged after {iterations} iterations: {what} \
         (torsional divergence? check gj, shear_center and the operating point)"
    )]
    Diverged {
        /// Iterations done.
        iterations: usize,
        /// What grew.
        what: String,
    },
}

/// The local flap slope β = precone − θ_y (θ_y = −∂u_z/∂x) at spanwise
/// coordinate s, rad: the coning that tilts the thrust-direction load and,
/// in forward flight, adds β v∞ cos α_H cos Ψ to U_P (docs/harmonic.md, the section model).
pub fn flap_slope(case: &Case, model: &crate::beam::BeamModel, u: &[f64], s: f64) -> f64 {
    case.rotor.precone - nodal_at(model, u, 4, s)
}

/// Linear interpolation of a nodal quantity (index `dof` of each node's six
/// DOFs; the root node is zero) at spanwise coordinate s.
pub fn nodal_at(model: &crate::beam::BeamModel, u: &[f64], dof: usize, s: f64) -> f64 {
    linear_clamped(model.node_s(), &nodal_values(model, u, dof), s)
}

/// The values of a nodal quantity (index `dof` of each node's six DOFs;
/// zero at the root node) at the nodes, for [`linear_clamped`] over
/// `model.node_s()` at many points of one state.
fn nodal_values(model: &crate::beam::BeamModel, u: &[f64], dof: usize) -> Vec<f64> {
    (0..model.node_s().len())
        .map(|n| crate::beam::dof_index(n, dof).map_or(0.0, |i| u[i]))
        .collect()
}

/// Section loads of a steady solution moved to the structural nodes: p_x,
/// p_y, p_z per length and the moment per length about the shear centre,
/// m_x = ½ρw²c² c_m + e (L cos α + D sin α), e = (c/2)(a + ½) the distance of
/// the quarter chord ahead of the shear centre. The thrust-direction load is
/// tilted with the local flap slope β (coning): p_x = −p_n sin β, p_z = p_n cos β.
/// Section values, with the blade's ends evaluated too, are carried to the
/// nodes by Akima splines over the radii.
fn load_distribution(
    case: &Case,
    model: &crate::beam::BeamModel,
    airfoils: &[AirfoilModel],
    u: &[f64],
    aero: &SteadyAero,
    tangential: f64,
) -> LoadDistribution {
    let op = &case.operating;
    let rot = &case.rotor;
    let b = &case.blade;
    let xs = model.node_s();
    let (slopes, twists) = (nodal_values(model, u, 4), nodal_values(model, u, 3));
    let loads_of = |x: &SectionResult| -> [f64; 4] {
        // flap_slope(case, model, u, x.r), with the nodal values taken once.
        let beta = rot.precone - linear_clamped(xs, &slopes, x.r);
        let a = linear_clamped(&b.r, &b.shear_center, x.r);
        let e = 0.5 * x.chord * (a + 0.5);
        let m_ac = 0.5 * op.rho * x.w * x.w * x.chord * x.chord * x.cm;
        let m_x = m_ac + e * (x.lift * x.alpha.cos() + x.drag * x.alpha.sin());
        let p_n = x.thrust_per_length;
        [
            -p_n * beta.sin(),
            -x.in_plane_per_length,
            p_n * beta.cos(),
            m_x,
        ]
    };
    // The blade's ends, evaluated like the sections with the inflow angle of
    // the nearest section: the loss factor makes the lift vanish there (at the
    // root only with a hub), so the steep fall of the loading towards the tip
    // is captured instead of extrapolated.
    let end = |r: f64, near: &SectionResult| -> SectionResult {
        let (_, _, chord, theta, af) = section_at(case, r, 0.0);
        let theta = theta + linear_clamped(xs, &twists, r);
        let u_t = op.omega * r + tangential;
        let f = aero::section(
            &airfoils[af],
            &Air {
                rho: op.rho,
                speed_of_sound: op.speed_of_sound,
                kinematic_viscosity: op.kinematic_viscosity,
            },
            u_t,
            u_t * near.phi.tan(),
            theta,
            chord,
            r,
            (rot.blades, rot.hub_radius, rot.radius),
            true,
        );
        SectionResult {
            r,
            chord,
            w: f.w,
            alpha: f.alpha,
            phi: f.phi,
            cm: f.coefficients.cm,
            lift: f.lift,
            drag: f.drag,
            thrust_per_length: f.thrust,
            in_plane_per_length: f.in_plane,
            ..near.clone()
        }
    };
    let (Some(first), Some(last)) = (aero.sections.first(), aero.sections.last()) else {
        return LoadDistribution {
            r: vec![rot.hub_radius, rot.radius],
            values: vec![[0.0; 4]; 2],
            splines: Vec::new(),
            slopes: Vec::new(),
        };
    };
    let root = (rot.hub_radius > 0.0).then(|| end(rot.hub_radius, first));
    let tip = end(rot.radius, last);
    let points = || {
        root.iter()
            .chain(&aero.sections)
            .chain(std::iter::once(&tip))
    };
    let r: Vec<f64> = points().map(|x| x.r).collect();
    let values: Vec<[f64; 4]> = points().map(loads_of).collect();
    let splines: Vec<Akima> = (0..4)
        .filter_map(|k| {
            let v: Vec<f64> = values.iter().map(|p| p[k]).collect();
            Akima::new(&r, &v)
        })
        .collect();
    // The four splines' slopes packed per knot (one Hermite basis for all
    // four in `at`).
    let slopes = if splines.len() == 4 {
        (0..r.len())
            .map(|i| std::array::from_fn(|k| splines[k].slopes()[i]))
            .collect()
    } else {
        Vec::new()
    };
    LoadDistribution {
        r,
        values,
        splines,
        slopes,
    }
}

/// Aerodynamic loads per length along the blade, blade frame: (p_x, p_y,
/// p_z, m_x) at the section radii and the blade's ends, with Akima splines
/// between them (constant beyond).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadDistribution {
    /// Radii of the points, m.
    pub r: Vec<f64>,
    /// (p_x, p_y, p_z) in N/m and m_x in N m/m at each point.
    pub values: Vec<[f64; 4]>,
    splines: Vec<Akima>,
    /// The splines' knot slopes, per knot.
    slopes: Vec<[f64; 4]>,
}

impl LoadDistribution {
    /// The loads per length at spanwise coordinate s.
    pub fn at(&self, s: f64) -> [f64; 4] {
        if self.splines.len() == 4 {
            // The four splines share their knots: one search and one cubic
            // Hermite basis for all (the arithmetic of `Akima::eval_in`, bit
            // for bit).
            let y = &self.values;
            match HermitePoint::at(&self.r, s) {
                HermitePoint::Below => y[0],
                HermitePoint::Above => y[y.len() - 1],
                HermitePoint::Inside { k, h, basis: c } => {
                    let (m0, m1) = (&self.slopes[k], &self.slopes[k + 1]);
                    std::array::from_fn(|j| {
                        c[0] * y[k][j]
                            + c[1] * (m0[j] * h)
                            + c[2] * y[k + 1][j]
                            + c[3] * (m1[j] * h)
                    })
                }
            }
        } else {
            self.values[0]
        }
    }
}

/// The steady aeroelastic equilibrium (3): blade element aerodynamics of the
/// deformed blade (elastic twist added to the pitch, flap slope tilting the
/// thrust-direction load) ⇄ the nonlinear beam under centrifugal and
/// aerodynamic loads, iterated with Anderson-accelerated (where refused,
/// Aitken-relaxed) fixed-point updates until displacements and thrust
/// settle.
pub fn elastic(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &crate::beam::BeamModel,
    options: ElasticOptions,
) -> Result<SteadyElastic, ElasticError> {
    elastic_from(case, airfoils, model, options, None)
}

/// A state near the solution to start the aeroelastic iteration from, e.g.
/// the solution of a neighbouring design point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticStart<'a> {
    /// Displacements of the free DOFs, m and rad; used only when they fit
    /// the model (same number of DOFs) and are finite.
    pub u: &'a [f64],
    /// Uniform inflow ratio λ₀ (28) to start the inflow solution from.
    pub lambda0: f64,
}

/// As [`elastic`], started from a nearby state instead of the undeformed
/// blade under centrifugal load alone: the same equilibrium to within
/// `options.tolerance`, in fewer iterations when the start is close.
pub fn elastic_from(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &crate::beam::BeamModel,
    options: ElasticOptions,
    start: Option<ElasticStart>,
) -> Result<SteadyElastic, ElasticError> {
    elastic_impl(case, airfoils, model, options, start, None, None, true)
}

/// As [`elastic_from`], also with the secant pairs of a neighbouring
/// design point's iteration ([`SteadyElastic::secant`]; used when they fit
/// the model): the same equilibrium to within `options.tolerance`, in fewer
/// iterations along a sweep.
pub fn elastic_with(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &crate::beam::BeamModel,
    options: ElasticOptions,
    start: Option<ElasticStart>,
    secant: Option<&Secant>,
) -> Result<SteadyElastic, ElasticError> {
    elastic_impl(case, airfoils, model, options, start, None, secant, true)
}

/// A disturbed pseudo-steady flow: the legacy method's second equilibrium
/// (`crate::legacy`). Every section sees U_T = Ω r + `tangential` and the
/// undisturbed U_P = v∞ sin α_H + λ₀ Ω R with λ₀ held at the given value
/// (not re-solved from (28)); the aeroelastic feedback is the same as in
/// the undisturbed state (elastic twist into the pitch, flap slope tilting
/// the thrust-direction load), with no inertia and no damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    /// Added to every section's tangential speed, m/s.
    pub tangential: f64,
    /// The uniform inflow ratio λ₀ (28) of the undisturbed state.
    pub lambda0: f64,
}

/// The steady aeroelastic equilibrium (3) in the disturbed flow of
/// `disturbance`, started from `start` (e.g. the undisturbed state).
pub fn elastic_disturbed(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &crate::beam::BeamModel,
    options: ElasticOptions,
    start: Option<ElasticStart>,
    disturbance: Disturbance,
) -> Result<SteadyElastic, ElasticError> {
    elastic_impl(
        case,
        airfoils,
        model,
        options,
        start,
        Some(disturbance),
        None,
        true,
    )
}

/// `couple_inflow`: λ₀ as a part of the fixed point where it applies
/// (uniform inflow, undisturbed flow); `false` solves it for every state
/// (the nested iteration, which the tests compare against).
#[allow(clippy::too_many_arguments)]
fn elastic_impl(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &crate::beam::BeamModel,
    options: ElasticOptions,
    start: Option<ElasticStart>,
    disturbance: Option<Disturbance>,
    secant: Option<&Secant>,
    couple_inflow: bool,
) -> Result<SteadyElastic, ElasticError> {
    use crate::beam::StaticOptions;
    let omega = case.operating.omega;
    if omega <= 0.0 {
        return Err(SteadyError::NotRotating.into());
    }
    let base = sections_of(case);
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Keeps the factorised structural tangent from one iteration to the next.
    let mut prepared = model.prepare_static(omega);
    let start = start.filter(|s| {
        s.u.len() == model.dofs() && s.u.iter().all(|x| x.is_finite()) && s.lambda0.is_finite()
    });
    let mut state = match start {
        Some(s) => crate::beam::StaticSolution {
            omega,
            u: s.u.to_vec(),
            stress: model.stress(s.u, omega),
            iterations: 0,
            residual: f64::NAN,
        },
        None => model.static_equilibrium_prepared(
            &mut prepared,
            None,
            StaticOptions::default(),
            None,
        )?,
    };
    let mut last_thrust = f64::NAN;
    let mut last_lambda = start.map(|s| s.lambda0);
    let mut residual = f64::INFINITY;
    let mut omega_r = options.relaxation;
    let mut last_du: Option<Vec<f64>> = None;
    let mut history = Anderson::default();
    // Consecutive relaxed steps at Aitken's floor after which the residual
    // grew (see the runaway test below), and whether the last step was one.
    let mut runaway = 0usize;
    let mut floor_step = false;
    let uniform = case.analysis.steady_inflow == SteadyInflow::Uniform && case.operating.rho > 0.0;
    // λ₀ of (28) as a part of the fixed point (uniform inflow, undisturbed
    // flow): x = (u, R λ₀) ↦ (the structure's equilibrium under the loads
    // of (u, λ₀), R (λ₀ − g(λ₀)/g′)), g the residual of (28) for the
    // geometry of u and g′ its slope at the first state. Its fixed point is
    // the nested one's (g = 0 there), and each iteration takes one blade
    // element evaluation instead of the chord steps of a λ₀ solve (about
    // two evaluations). R (m) makes R λ₀ = v_i/Ω a length like u: the
    // weight of λ₀ in Anderson's least-squares fit.
    let coupled = couple_inflow && uniform && disturbance.is_none();
    let equation = InflowEquation::of(case);
    let weight = case.rotor.radius;
    let dofs = model.dofs();
    let width = dofs + usize::from(coupled);
    // Another point's secant pairs only with its displacements (a warm
    // start of the same model and inflow model).
    if let (Some(sec), Some(_)) = (secant, start) {
        history.carried = sec
            .pairs
            .iter()
            .filter(|(a, b)| a.len() == width && b.len() == width)
            .cloned()
            .collect();
    }
    let twisted = |u: &[f64]| -> Vec<Geometry> {
        let twists = nodal_values(model, u, 3);
        base.iter()
            .map(|&(r, dr, c, th, af)| {
                (
                    r,
                    dr,
                    c,
                    th + linear_clamped(model.node_s(), &twists, r),
                    af,
                )
            })
            .collect()
    };
    // The slope g′ of (28)'s residual, taken once at the first state (a
    // forward difference) or carried by a warm start.
    let mut slope: Option<f64> = None;
    // The side of −μ_z the first state's λ₀ lies on: in axial flight (μ = 0)
    // the residual of (28) is singular at μ_z + λ₀ = 0 and each side a
    // branch of its own, which a coupled iterate must not leave.
    let mut branch: Option<f64> = None;
    let on_branch = |l: f64, branch: Option<f64>| {
        l.is_finite()
            && branch.is_some_and(|b| {
                equation.mu > 1e-9 || (equation.mu_z + l) * (equation.mu_z + b) > 0.0
            })
    };
    // (g′ ≥ 1 on the positive-thrust branch; anything else is no slope to
    // step with.)
    let usable = |d: f64| d.is_finite() && d > 0.0;
    // The coupled iterate's λ₀ (x's last entry over R).
    let mut lambda: Option<f64> = None;
    // ∂F/∂λ₀ of the aerodynamic load vector at the first state, and the
    // evaluation that finds it (the first state's at λ₀ + h).
    let mut dload: Option<(Vec<f64>, f64)> = None;
    let mut probe: Option<(SteadyAero, f64, f64)> = None;
    // A warm start on the positive-thrust branch (μ_z + λ₀ > 0, where the
    // chord steps of a solved λ₀ would stay too) with the neighbour's slope
    // and load derivative: coupled from the first step.
    if let (true, Some(st), Some((d, dl, dt))) =
        (coupled, start, secant.and_then(|sec| sec.inflow.as_ref()))
    {
        if usable(*d) && dl.len() == dofs && equation.mu_z + st.lambda0 > 0.0 {
            slope = Some(*d);
            dload = Some((dl.clone(), *dt));
            branch = Some(st.lambda0);
            lambda = Some(st.lambda0);
        }
    }
    let (mut last_residual, mut last_thrust_change) = (f64::INFINITY, f64::INFINITY);
    let mut last_lambda_change = f64::INFINITY;
    for it in 1..=options.max_iterations {
        let geometry = twisted(&state.u);
        let (aero, ev, lambda_k, lambda_next) = match (slope, lambda) {
            (Some(d), Some(l)) if coupled && usable(d) && on_branch(l, branch) => {
                let ev = evaluate(case, &geometry, airfoils, l);
                let aero = assemble(case, &geometry, airfoils, &ev, l, 1, false);
                let next = l - equation.residual(l, ev.thrust) / d;
                (aero, ev, l, next)
            }
            _ => {
                // λ₀ solved for this geometry: the first state, every
                // state of the other inflow models, and a coupled iterate
                // that left its branch or became undefined (its history then
                // starts anew).
                if coupled && it > 1 {
                    history.pairs.clear();
                    history.carried.clear();
                }
                // While the deformation is still far from converged, λ₀
                // need not be exact: to a fraction of the last relative
                // change.
                let mode = match (disturbance, slope, last_lambda) {
                    (Some(d), _, _) => Inflow::Given {
                        lambda0: d.lambda0,
                        tangential: d.tangential,
                    },
                    (None, Some(d), Some(l)) => Inflow::Chord {
                        start: l,
                        slope: Some(d),
                        tolerance: 1e-4 * residual.min(1.0),
                    },
                    // The first state: λ₀ to 1e-6 (refined by the later
                    // steps), from the start's value or a typical one.
                    _ => Inflow::Chord {
                        start: last_lambda.unwrap_or(0.03),
                        slope: None,
                        tolerance: if coupled { 1e-3 } else { 1e-6 },
                    },
                };
                let (aero, ev) =
                    solve_inflow_from(case, geometry.clone(), airfoils, mode, false, None)?;
                let l = aero.lambda0;
                if uniform && disturbance.is_none() && slope.is_none() {
                    // g′ (and ∂F/∂λ₀ for the coupled steps) by a forward
                    // difference at the first state (g is smooth and nearly
                    // linear in λ₀).
                    let h = 1e-5 * l.abs().max(1e-6);
                    let ev_h = evaluate(case, &geometry, airfoils, l + h);
                    slope = Some(
                        (equation.residual(l + h, ev_h.thrust) - equation.residual(l, ev.thrust))
                            / h,
                    );
                    if coupled {
                        probe = Some((
                            assemble(case, &geometry, airfoils, &ev_h, l + h, 0, false),
                            h,
                            (ev_h.thrust - ev.thrust) / h,
                        ));
                        branch = Some(l);
                    }
                }
                let next = match slope {
                    Some(d) if coupled && usable(d) => l - equation.residual(l, ev.thrust) / d,
                    _ => l,
                };
                (aero, ev, l, next)
            }
        };
        last_lambda = Some(lambda_k);
        let tangential = disturbance.map_or(0.0, |d| d.tangential);
        let loads = load_distribution(case, model, airfoils, &state.u, &aero, tangential);
        let mut f_ae = model.distributed_load_vector_fn(&|s| loads.at(s));
        if let Some((aero_h, h, dt)) = probe.take() {
            let loads_h = load_distribution(case, model, airfoils, &state.u, &aero_h, 0.0);
            let f_h = model.distributed_load_vector_fn(&|s| loads_h.at(s));
            dload = Some((
                f_h.iter().zip(&f_ae).map(|(a, b)| (a - b) / h).collect(),
                dt,
            ));
        }
        // The coupled step's loads at the updated λ₀, to first order: the
        // structure then sees about the nested iteration's loads.
        if let Some((d, _)) = &dload {
            let dl = lambda_next - lambda_k;
            f_ae.iter_mut().zip(d).for_each(|(f, d)| *f += dl * d);
        }
        // The structure's own nonlinearity (K_G of the stresses) is
        // converged inside, starting from the last state's stresses: that
        // takes fewer outer iterations than updating it only here.
        // Inexact inner solves while the outer change is large (as the λ₀
        // tolerance above); the default tolerance once it is small. (At
        // most 1e-4: tighter early inner solves only cost chord steps, the
        // outer iterations and the result stay the same.)
        let inner = StaticOptions {
            tolerance: (1e-3 * residual).clamp(StaticOptions::default().tolerance, 1e-4),
            ..StaticOptions::default()
        };
        let next = model.static_equilibrium_prepared(
            &mut prepared,
            Some(&f_ae),
            inner,
            Some((&state.u, &state.stress)),
        )?;
        let mut du: Vec<f64> = next.u.iter().zip(&state.u).map(|(a, b)| a - b).collect();
        residual = norm(&du) / norm(&next.u).max(f64::MIN_POSITIVE);
        // Relative to the thrust, absolute in vacuo (no thrust at all).
        // The coupled step's thrust at the updated λ₀ to first order (about
        // the nested iteration's: the thrust of this geometry).
        let thrust = match &dload {
            Some((_, dt)) => aero.thrust + dt * (lambda_next - lambda_k),
            None => aero.thrust,
        };
        let thrust_change = (thrust - last_thrust).abs() / thrust.abs().max(1e-300);
        last_thrust = thrust;
        // The coupled λ₀'s remaining change, relative (absolute below 1e-4,
        // where λ₀ ≈ 0 in a windmilling or lightly loaded state).
        let lambda_change = (lambda_next - lambda_k).abs() / lambda_k.abs().max(1e-4);
        let tip_twist = next.u[next.u.len() - 3];
        if !tip_twist.is_finite() || tip_twist.abs() > 0.5 {
            return Err(ElasticError::Diverged {
                iterations: it,
                what: format!(
                    "the elastic twist at the tip reached {:.1}°",
                    tip_twist.to_degrees()
                ),
            });
        }
        // One contraction factor q for all three, the largest of their
        // ratios: the thrust's own ratio can be tiny after an accelerated
        // step and then promises more than the displacements deliver (the
        // example at v∞ = 36 m/s, α_H = 30° stopped 3e-9 off in thrust).
        // (A quantity that did not change at all — λ₀ held or solved
        // outside the fixed point, the thrust in vacuo — has no say.)
        let q = [
            (residual, last_residual),
            (thrust_change, last_thrust_change),
            (lambda_change, last_lambda_change),
        ]
        .iter()
        .filter(|(change, _)| *change != 0.0)
        .map(|(change, previous)| change / previous)
        .fold(0.0f64, |m, q| {
            if q.is_finite() {
                m.max(q)
            } else {
                f64::INFINITY
            }
        });
        let remaining = |change: f64| {
            if q < 0.5 {
                change * q / (1.0 - q)
            } else {
                change
            }
        };
        let converged = remaining(residual) <= options.tolerance
            && remaining(thrust_change) <= options.tolerance
            && remaining(lambda_change) <= options.tolerance;
        last_residual = residual;
        last_thrust_change = thrust_change;
        last_lambda_change = lambda_change;
        if converged {
            let n = next.u.len();
            // The reported aerodynamics with the section details, for the
            // deformation the loads were computed with.
            let mode = match (disturbance, slope, last_lambda) {
                (Some(d), _, _) => Inflow::Given {
                    lambda0: d.lambda0,
                    tangential: d.tangential,
                },
                (None, Some(d), Some(l)) => Inflow::Chord {
                    start: l,
                    slope: Some(d),
                    tolerance: 0.0,
                },
                _ => Inflow::Solve {
                    guess: last_lambda,
                    tolerance: 1e-13,
                },
            };
            // The loop's last evaluation is of this geometry at this λ₀:
            // the start of the chord steps.
            let (aero, _) = solve_inflow_from(case, geometry, airfoils, mode, true, Some(ev))?;
            let nodes = (0..model.nodes().len())
                .map(|j| {
                    let d = |k| crate::beam::dof_index(j, k).map_or(0.0, |i| next.u[i]);
                    let internal = if j < model.elements().len() {
                        let f = model
                            .element_end_forces(j, &next.u, omega, &next.stress, &|s| loads.at(s));
                        [f[0], f[1], f[2], f[3], f[4], f[5]]
                    } else {
                        [0.0; 6]
                    };
                    NodeResult {
                        s: model.node_s()[j],
                        displacement: [d(0), d(1), d(2)],
                        twist: d(3),
                        aero_load: loads.at(model.node_s()[j]),
                        internal,
                    }
                })
                .collect();
            return Ok(SteadyElastic {
                loads,
                tip_deflection: [next.u[n - 6], next.u[n - 5], next.u[n - 4]],
                tip_twist: next.u[n - 3],
                aero,
                structure: next,
                iterations: it,
                residual,
                nodes,
                secant: Secant {
                    inflow: slope.zip(dload).map(|(d, (dl, dt))| (d, dl, dt)),
                    ..history.secant()
                },
            });
        }
        // The fixed point's residual f = G(x) − x of x = (u, R λ₀).
        let mut x = state.u.clone();
        if coupled {
            x.push(weight * lambda_k);
            du.push(weight * (lambda_next - lambda_k));
        }
        // Relaxed update with Aitken's dynamic relaxation factor (Irons & Tuck
        // 1969, as in partitioned fluid–structure coupling, Küttler & Wall
        // 2008): ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / ‖r_k − r_{k−1}‖²,
        // r = x_next − x; the stresses follow the relaxed state. Kept up to
        // date in every iteration: it is the step whenever Anderson's is
        // refused.
        if let Some(prev) = last_du.as_ref().filter(|p| p.len() == du.len()) {
            let diff: Vec<f64> = du.iter().zip(prev).map(|(a, b)| a - b).collect();
            let dd: f64 = diff.iter().map(|x| x * x).sum();
            if dd > 0.0 {
                let num: f64 = prev.iter().zip(&diff).map(|(a, b)| a * b).sum();
                omega_r = (-omega_r * num / dd).clamp(AITKEN_FLOOR, 2.0);
            }
        }
        // A runaway: the residual grows step after step under relaxed steps
        // at Aitken's floor — the signature of a fixed-point map with a real
        // eigenvalue λ > 1 (each step multiplies that error component by
        // 1 + ω(λ − 1) > 1, and Aitken's factor, −ω/(ρ − 1) < 0 for a
        // growth ρ, stays clamped). The aerodynamic stiffness then exceeds
        // the structure's along that direction: static aeroelastic
        // divergence (the equilibrium, if there is one, is unstable), which
        // no positive relaxation converges. Stopped with the estimate of λ
        // rather than iterated to the limit.
        let grew = last_du.as_ref().is_some_and(|p| norm(&du) > norm(p));
        // The same direction as the last change: a real λ > 1, not an
        // oscillation that the floor's relaxation cannot damp (λ < −39).
        let onward = last_du
            .as_ref()
            .is_some_and(|p| du.iter().zip(p).map(|(a, b)| a * b).sum::<f64>() > 0.0);
        runaway = if grew && onward && floor_step {
            runaway + 1
        } else {
            0
        };
        if runaway >= RUNAWAY_STEPS {
            let growth = norm(&du) / last_du.as_ref().map_or(1.0, |p| norm(p));
            return Err(ElasticError::Diverged {
                iterations: it,
                what: format!(
                    "the deformation runs away from the equilibrium (tip twist {:.2}°, the \
                     change growing by {:.4} per relaxed step of {AITKEN_FLOOR}: the aero ⇄ \
                     structure map has a real eigenvalue ≈ {:.3} > 1, static aeroelastic \
                     divergence)",
                    tip_twist.to_degrees(),
                    growth,
                    1.0 + (growth - 1.0) / AITKEN_FLOOR,
                ),
            });
        }
        // A growing residual: the secant pairs describe the map far from
        // here (a strongly nonlinear start); begin a new history.
        if grew {
            history.pairs.clear();
            history.carried.clear();
        }
        history.push(x.clone(), du.clone());
        let accelerated = history.step();
        floor_step = accelerated.is_none() && omega_r == AITKEN_FLOOR;
        let mut u: Vec<f64> = match accelerated {
            Some(u) => u,
            _ => x.iter().zip(&du).map(|(a, d)| a + omega_r * d).collect(),
        };
        if coupled {
            lambda = u.pop().map(|l| l / weight);
        }
        last_du = Some(du);
        state = crate::beam::StaticSolution {
            stress: model.stress(&u, omega),
            u,
            ..next
        };
    }
    Err(ElasticError::NotConverged {
        iterations: options.max_iterations,
        residual,
        tolerance: options.tolerance,
    })
}

/// The smallest Aitken relaxation factor of the aeroelastic iteration.
const AITKEN_FLOOR: f64 = 0.05;

/// Relaxed steps at [`AITKEN_FLOOR`] with a growing residual, in a row, that
/// make a runaway (static aeroelastic divergence) an error: a growing
/// residual at the floor happens only a step or two at a time on the way
/// into a converging iteration (the torsion-softened blades of
/// `tests/steady_elastic.rs`).
const RUNAWAY_STEPS: usize = 8;

/// Anderson acceleration of the aeroelastic fixed point u ↦ G(u) (the
/// structure's equilibrium under the loads of u; Anderson 1965, in the form
/// of Walker & Ni, SIAM J. Numer. Anal. 49, 2011, with mixing 1): from the
/// last few iterates u_i and their residuals f_i = G(u_i) − u_i,
/// u_{k+1} = u_k + f_k − Σ γ_j (Δu_j + Δf_j), γ the least-squares solution
/// of ΔF γ ≈ f_k. It is a multisecant quasi-Newton step on f(u) = 0, so its
/// fixed point is the same solution; where the plain iteration contracts by
/// 0.1–0.4 per step (two or three aeroelastic modes share the error), it
/// takes about half the steps.
///
/// A quasi-Newton step would also converge to an equilibrium that the
/// physical iteration runs away from — a blade beyond its torsional
/// divergence speed. So the secant estimate S = ΔU⁺ ΔF of the Jacobian
/// J − I of f on the history's span is checked first: a real eigenvalue of
/// S at or above 0 (J with a real eigenvalue at or above 1: aerodynamic
/// stiffness beyond the structure's along that direction) refuses the step,
/// and the Aitken-relaxed one (positive relaxation only) lets the
/// divergence show as today.
#[derive(Debug, Default)]
struct Anderson {
    /// (u_i, f_i), oldest first, at most `DEPTH + 1`.
    pairs: std::collections::VecDeque<(Vec<f64>, Vec<f64>)>,
    /// Secant pairs (Δu, Δf) of a neighbouring design point, newest first:
    /// used after this iteration's own (older information last).
    carried: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Anderson {
    /// Secant pairs kept (the window of the least-squares fit).
    const DEPTH: usize = 3;

    fn push(&mut self, u: Vec<f64>, f: Vec<f64>) {
        if self.pairs.len() > Self::DEPTH {
            self.pairs.pop_front();
        }
        self.pairs.push_back((u, f));
    }

    /// The secant pairs (Δu_j, Δf_j), newest first, at most `DEPTH`: this
    /// iteration's, then the carried ones.
    fn differences(&self) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let diff =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
        let h = &self.pairs;
        let own = (1..h.len())
            .rev()
            .map(|j| (diff(&h[j].0, &h[j - 1].0), diff(&h[j].1, &h[j - 1].1)));
        own.chain(self.carried.iter().cloned())
            .take(Self::DEPTH)
            .unzip()
    }

    /// The history to hand to a neighbouring design point.
    fn secant(&self) -> Secant {
        let (du, df) = self.differences();
        Secant {
            pairs: du.into_iter().zip(df).collect(),
            inflow: None,
        }
    }

    /// The accelerated next iterate, `None` without a usable history or
    /// when the secant Jacobian shows divergence (see the type's docs).
    fn step(&self) -> Option<Vec<f64>> {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let (uk, fk) = self.pairs.back()?;
        // Differences, newest first, so that a degenerate column drops the
        // oldest information.
        let (du, df) = self.differences();
        // Modified Gram–Schmidt QR of ΔU, keeping the leading columns that
        // are independent to 1e-8 (a nearly dependent one spoils both
        // least-squares fits).
        let mut q: Vec<Vec<f64>> = Vec::new();
        let mut r = [[0.0f64; 3]; 3];
        for col in &du {
            let j = q.len();
            let mut v = col.clone();
            let norm0 = dot(&v, &v).sqrt();
            for (i, qi) in q.iter().enumerate() {
                let c = dot(qi, &v);
                r[i][j] = c;
                v.iter_mut().zip(qi).for_each(|(x, y)| *x -= c * y);
            }
            let norm = dot(&v, &v).sqrt();
            // (A NaN norm stops too.)
            if norm.is_nan() || norm <= 1e-8 * norm0 {
                break;
            }
            r[j][j] = norm;
            v.iter_mut().for_each(|x| *x /= norm);
            q.push(v);
        }
        let p = q.len();
        if p == 0 {
            return None;
        }
        // S = R⁻¹ Qᵀ ΔF (p × p).
        let mut s = [[0.0f64; 3]; 3];
        for c in 0..p {
            let mut y: Vec<f64> = q.iter().map(|qi| dot(qi, &df[c])).collect();
            for i in (0..p).rev() {
                let t: f64 = ((i + 1)..p).map(|k| r[i][k] * y[k]).sum();
                y[i] = (y[i] - t) / r[i][i];
            }
            for i in 0..p {
                s[i][c] = y[i];
            }
        }
        if !s.iter().flatten().all(|x| x.is_finite()) || has_nonnegative_eigenvalue(&s, p) {
            return None;
        }
        // γ = argmin ‖f_k − ΔF γ‖ over the same p columns (normal
        // equations by a QR of ΔF, p ≤ 3).
        let mut qf: Vec<Vec<f64>> = Vec::new();
        let mut rf = [[0.0f64; 3]; 3];
        for (j, col) in df.iter().take(p).enumerate() {
            let mut v = col.clone();
            for (i, qi) in qf.iter().enumerate() {
                let c = dot(qi, &v);
                rf[i][j] = c;
                v.iter_mut().zip(qi).for_each(|(x, y)| *x -= c * y);
            }
            let norm = dot(&v, &v).sqrt();
            if norm.is_nan() || norm <= 0.0 {
                return None;
            }
            rf[j][j] = norm;
            v.iter_mut().for_each(|x| *x /= norm);
            qf.push(v);
        }
        let mut gamma: Vec<f64> = qf.iter().map(|qi| dot(qi, fk)).collect();
        for i in (0..p).rev() {
            let t: f64 = ((i + 1)..p).map(|k| rf[i][k] * gamma[k]).sum();
            gamma[i] = (gamma[i] - t) / rf[i][i];
        }
        let mut next: Vec<f64> = uk.iter().zip(fk).map(|(u, f)| u + f).collect();
        for (j, g) in gamma.iter().enumerate() {
            for ((x, a), b) in next.iter_mut().zip(&du[j]).zip(&df[j]) {
                *x -= g * (a + b);
            }
        }
        // No longer a step than Aitken's longest, 2 f_k: a longer one
        // extrapolates the secant model beyond where it was sampled (in the
        // strongly nonlinear start of a soft blade it overshoots into a
        // twist that diverges).
        let step2: f64 = next.iter().zip(uk).map(|(a, b)| (a - b) * (a - b)).sum();
        (next.iter().all(|x| x.is_finite()) && step2 <= 4.0 * dot(fk, fk)).then_some(next)
    }
}

/// Whether the leading `p` × `p` block of `s` (p ≤ 3) has a real eigenvalue
/// t ≥ 0: its characteristic polynomial, monic and positive for large t, is
/// ≤ 0 somewhere on [0, ∞) — at 0 or at a local minimum beyond it.
fn has_nonnegative_eigenvalue(s: &[[f64; 3]; 3], p: usize) -> bool {
    let tr: f64 = (0..p).map(|i| s[i][i]).sum();
    let minor = |i: usize, j: usize| s[i][i] * s[j][j] - s[i][j] * s[j][i];
    match p {
        0 => false,
        1 => s[0][0] >= 0.0,
        2 => {
            // t² − tr t + det.
            let det = minor(0, 1);
            det <= 0.0 || (tr >= 0.0 && tr * tr >= 4.0 * det)
        }
        _ => {
            // t³ − tr t² + c₂ t − det.
            let c2 = minor(0, 1) + minor(0, 2) + minor(1, 2);
            let det = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1])
                - s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0])
                + s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
            let poly = |t: f64| ((t - tr) * t + c2) * t - det;
            if poly(0.0) <= 0.0 {
                return true;
            }
            // The local minimum: the larger root of 3t² − 2 tr t + c₂.
            let disc = tr * tr - 3.0 * c2;
            if disc < 0.0 {
                return false;
            }
            let t = (tr + disc.sqrt()) / 3.0;
            t > 0.0 && poly(t) <= 0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// λ₀ as a part of the aeroelastic fixed point converges to the fixed
    /// point of the nested iteration (λ₀ solved for every state), on the
    /// inflow branches of (28): forward flight (the example), hover, axial
    /// climb (μ = 0), descent in forward flight, and a windmilling disk
    /// (v∞ = 36 m/s at α_H = 30°: negative thrust, λ₀ < 0). Both stop at the
    /// 1e-9 tolerance; against a solve to 1e-13 each is within 5e-11 in
    /// thrust here, so 1e-8 relative between them is the tolerance with
    /// margin. The coupled iteration needs no more outer iterations (the
    /// ten cases of `profile numbers`: the same counts).
    #[test]
    fn coupled_inflow_reaches_the_nested_fixed_point() {
        for sets in [
            &[][..],
            &["operating.v_inf=0"],
            &["operating.v_inf=10", "operating.alpha_h_deg=90"],
            &["operating.v_inf=10", "operating.alpha_h_deg=-10"],
            &["operating.v_inf=36", "operating.alpha_h_deg=30"],
        ] {
            let overrides: Vec<crate::case::Override> = sets
                .iter()
                .map(|s| crate::case::Override::parse(s).unwrap())
                .collect();
            let case = Case::example(&overrides).unwrap();
            let airfoils = crate::airfoil::load(&case).unwrap();
            let model = crate::beam::BeamModel::from_case(&case);
            let run = |couple| {
                elastic_impl(
                    &case,
                    &airfoils,
                    &model,
                    ElasticOptions::default(),
                    None,
                    None,
                    None,
                    couple,
                )
                .unwrap()
            };
            let (coupled, nested) = (run(true), run(false));
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(
                rel(coupled.aero.thrust, nested.aero.thrust) <= 1e-8,
                "{sets:?}: thrust {} vs {}",
                coupled.aero.thrust,
                nested.aero.thrust
            );
            assert!(
                rel(coupled.aero.lambda0, nested.aero.lambda0) <= 1e-8,
                "{sets:?}: λ₀ {} vs {}",
                coupled.aero.lambda0,
                nested.aero.lambda0
            );
            let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let du: Vec<f64> = (coupled.structure.u.iter())
                .zip(&nested.structure.u)
                .map(|(a, b)| a - b)
                .collect();
            assert!(
                norm(&du) <= 1e-8 * norm(&nested.structure.u),
                "{sets:?}: ‖Δu‖/‖u‖ = {:.2e}",
                norm(&du) / norm(&nested.structure.u)
            );
            assert!(
                coupled.iterations <= nested.iterations,
                "{sets:?}: {} coupled vs {} nested iterations",
                coupled.iterations,
                nested.iterations
            );
        }
    }

    /// A warm start carries the coupled iteration's slope of (28) and load
    /// derivative, and reaches the cold start's equilibrium (1e-8, as
    /// above) at a neighbouring rotor speed.
    #[test]
    fn coupled_warm_start_reaches_the_cold_equilibrium() {
        let load = |rpm: &str| {
            let case =
                Case::example(&[
                    crate::case::Override::parse(&format!("operating.rpm={rpm}")).unwrap(),
                ])
                .unwrap();
            let airfoils = crate::airfoil::load(&case).unwrap();
            let model = crate::beam::BeamModel::from_case(&case);
            (case, airfoils, model)
        };
        let (case0, airfoils0, model0) = load("1950");
        let first = elastic(&case0, &airfoils0, &model0, ElasticOptions::default()).unwrap();
        assert!(first.secant.inflow.is_some());
        let (case, airfoils, model) = load("2000");
        let cold = elastic(&case, &airfoils, &model, ElasticOptions::default()).unwrap();
        let warm = elastic_with(
            &case,
            &airfoils,
            &model,
            ElasticOptions::default(),
            Some(ElasticStart {
                u: &first.structure.u,
                lambda0: first.aero.lambda0,
            }),
            Some(&first.secant),
        )
        .unwrap();
        assert!((warm.aero.thrust - cold.aero.thrust).abs() <= 1e-8 * cold.aero.thrust);
        assert!((warm.aero.lambda0 - cold.aero.lambda0).abs() <= 1e-8 * cold.aero.lambda0);
        assert!(
            warm.iterations < cold.iterations,
            "{} vs {}",
            warm.iterations,
            cold.iterations
        );
    }

    /// The iterates of u ↦ G(u) = J u + c with Anderson's steps (plain
    /// ones where it refuses), from u = 0; returns (iterations to
    /// ‖G(u) − u‖ ≤ 1e-12, steps refused).
    fn anderson_on(j: [[f64; 3]; 3], c: [f64; 3]) -> (usize, usize) {
        let g = |u: &[f64]| -> Vec<f64> {
            (0..3)
                .map(|i| (0..3).map(|k| j[i][k] * u[k]).sum::<f64>() + c[i])
                .collect()
        };
        let mut history = Anderson::default();
        let mut u = vec![0.0; 3];
        let mut refused = 0;
        for it in 1..=60 {
            let f: Vec<f64> = g(&u).iter().zip(&u).map(|(a, b)| a - b).collect();
            if f.iter().map(|x| x * x).sum::<f64>().sqrt() <= 1e-12 {
                return (it, refused);
            }
            history.push(u.clone(), f.clone());
            u = match history.step() {
                Some(next) => next,
                None => {
                    refused += usize::from(it > 1);
                    u.iter().zip(&f).map(|(a, b)| a + b).collect()
                }
            };
        }
        (usize::MAX, refused)
    }

    /// A contracting linear map with two slow modes (eigenvalues 0.45 and
    /// −0.5, what the plain iteration needs ≈ 40 steps for to 1e-12; within
    /// the step-length cap, ‖(I − J)⁻¹‖ < 2): the
    /// secant steps of a depth-3 history solve a 3-dimensional linear
    /// problem in at most 3 + 2 steps (Anderson ≡ GMRES on linear maps,
    /// Walker & Ni 2011), none refused.
    #[test]
    fn anderson_solves_a_contracting_linear_map_in_a_few_steps() {
        let j = [[0.45, 0.1, 0.0], [0.0, -0.5, 0.2], [0.0, 0.0, 0.1]];
        let (it, refused) = anderson_on(j, [1.0, 2.0, 3.0]);
        assert!(it <= 6, "{it} iterations");
        assert_eq!(refused, 0);
    }

    /// A divergent map (an eigenvalue 1.3 of J: the plain iteration runs
    /// away, the physical picture of torsional divergence) must not be
    /// "solved" by the secant steps: every step is refused.
    #[test]
    fn anderson_refuses_a_divergent_map() {
        let j = [[1.3, 0.1, 0.0], [0.0, 0.4, 0.2], [0.0, 0.0, 0.1]];
        let (it, refused) = anderson_on(j, [1.0, 2.0, 3.0]);
        assert_eq!(it, usize::MAX, "converged to the unstable point");
        assert!(refused >= 50, "{refused} refused");
    }

    /// The eigenvalue test against matrices with known spectra.
    #[test]
    fn nonnegative_eigenvalue_test() {
        let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
        assert!(!has_nonnegative_eigenvalue(&diag(-1.0, -0.5, -0.2), 3));
        assert!(has_nonnegative_eigenvalue(&diag(-1.0, 0.3, -0.2), 3));
        assert!(has_nonnegative_eigenvalue(&diag(-1.0, 0.3, 0.2), 3));
        assert!(has_nonnegative_eigenvalue(&diag(1.0, 2.0, 3.0), 3));
        // A complex pair −0.1 ± 2i and −0.3; then +0.1 ± 2i (no real one ≥ 0).
        let rot = |a: f64| [[a, 2.0, 0.0], [-2.0, a, 0.0], [0.0, 0.0, -0.3]];
        assert!(!has_nonnegative_eigenvalue(&rot(-0.1), 3));
        assert!(!has_nonnegative_eigenvalue(&rot(0.1), 3));
        assert!(!has_nonnegative_eigenvalue(&rot(0.1), 2));
        assert!(has_nonnegative_eigenvalue(&diag(-1.0, 0.5, 0.0), 2));
        assert!(!has_nonnegative_eigenvalue(&diag(-1.0, -0.5, 0.0), 2));
        assert!(has_nonnegative_eigenvalue(&diag(0.0, -0.5, 0.0), 1));
        assert!(!has_nonnegative_eigenvalue(&diag(-0.1, 0.5, 0.0), 1));
    }
}
