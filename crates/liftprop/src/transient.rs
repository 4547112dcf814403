//! The time-marching reference of the paper's section 5.2: the blade
//! integrated in time over the revolutions of forward flight, independent of
//! the linearisation of the harmonic method.
//!
//! ```text
//! M ü + C_R u̇ + (K_L + K_SP + K_PM + K_G(N(u))) u = F_CF + F_AE(u, u̇, t)
//! ```
//!
//! - **Integrator**: Newmark's average acceleration (β = ¼, γ = ½:
//!   unconditionally stable, no numerical damping), each step solved by
//!   modified Newton iterations with the constant effective stiffness
//!   K_std + (2/Δt) C_R + (4/Δt²) M factorised once; the internal force is
//!   that of the steady model, with the geometric stiffness of the current
//!   axial force N(u) and the other stress resultants of the steady state.
//! - **Aerodynamics**: the nonlinear quasi-steady section model
//!   ([`aero::quasi_steady`]) at every structural node at the instantaneous
//!   azimuth Ψ = Ωt, with the rotor inflow of the case's linear inflow model
//!   (Drees by default) and the node's instantaneous velocities, twist, twist
//!   rate and flap slope; `Aero::Full` reads c_l, c_d, c_m of the polars at
//!   the instantaneous α, Re and M, `Aero::Linear` uses the harmonic method's
//!   own approximations ([`aero::Approximations::PAPER`]). The loads are
//!   carried to the structure as the steady aerodynamic load plus the
//!   consistent nodal loads (43) of the change of the nodal section loads
//!   from their steady values, so that the steady state is an exact
//!   equilibrium of the same discretisation. K_AE and C_AE are not used.
//! - **Periodic state**: started from the steady state at rest, the oblique
//!   inflow faded in over the first revolution (a sudden start would leave
//!   the lightly damped torsion mode ringing for many revolutions); each
//!   revolution is compared with the one before (tip flap deflection); the run
//!   ends when the largest change over a revolution falls below the tolerance
//!   times the scale of the tip's motion — its alternating deflection, but at
//!   least [`SCALE_FLOOR`] of its steady deflection (so that a nearly steady
//!   response is not judged by its round-off) — or fails after the maximum.
//!   The last revolution is Fourier-analysed into the form of the harmonic
//!   result.
//! - **No excitation**: in axisymmetric inflow (hover, axial flight) and in
//!   vacuo the steady state is an exact equilibrium of the time-invariant
//!   blade, so the periodic response is the steady state itself: it is
//!   returned without time marching (0 revolutions, zero amplitudes).

use crate::aero::{self, Approximations, SectionMotion, SectionReference};
use crate::airfoil::AirfoilModel;
use crate::banded::{BandMatrix, SingularMatrix};
use crate::beam::{BeamModel, FieldProbe, dof_index};
use crate::case::Case;
use crate::harmonic::{self, Rayleigh};
use crate::inflow::{Excitation, HarmonicAnalysis, Harmonics, RotorInflow, SectionInflow};
use crate::interp::{Akima, HermitePoint};
use crate::modal::Mode;
use crate::steady::{self, SteadyElastic};
use crate::unsteady::{self, JONES, Unsteady};
use std::cell::RefCell;

/// Relative correction at which the Newton iterations of a step stop.
pub const NEWTON_TOLERANCE: f64 = 1e-9;

/// The periodicity test measures the change between revolutions against the
/// tip's alternating deflection, but against no less than this fraction of
/// the size of its steady deflection |u_tip| (and no less than 1e-9 of the
/// tip radius): with almost no excitation (v∞ cos α_H → 0) the alternating
/// part tends to zero while the round-off of the time marching (1e-15 m)
/// does not.
pub const SCALE_FLOOR: f64 = 1e-3;

/// Which aerodynamics the transient runs with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aero {
    /// The nonlinear quasi-steady model with the polars (c_l, c_d, c_m at
    /// the instantaneous α, Re, M), the default.
    Full,
    /// The harmonic method's approximations: linear lift curve, lift only,
    /// w = w₀ + ΔU_T, β = β₀, steady load direction (and so steady Re, M).
    Linear,
    /// The approximations given, each of the paper's on or off on its own
    /// (`transient --aero load-direction,flap-slope`); see
    /// [`Aero::of`] for the normal form.
    Custom(Approximations),
}

impl Aero {
    /// The approximations of the section model it makes.
    pub fn approximations(self) -> Approximations {
        match self {
            Aero::Full => Approximations::NONE,
            Aero::Linear => Approximations::PAPER,
            Aero::Custom(a) => a,
        }
    }

    /// The aerodynamics named `text`: `full`, `linear`, or the paper's
    /// approximations to make as a comma-separated list of their names
    /// (`load-direction`, `linear-lift`, `re-mach`, `flap-slope`, `speed`),
    /// the others dropped. The message of an error names what was expected.
    pub fn parse(text: &str) -> Result<Aero, String> {
        let names: Vec<&str> = aero::Approximation::ALL.iter().map(|a| a.name()).collect();
        let expected = || {
            format!(
                "expected full, linear or a comma-separated list of the approximations to make                  ({})",
                names.join(", ")
            )
        };
        match text.trim() {
            "full" => return Ok(Aero::Full),
            "linear" => return Ok(Aero::Linear),
            "" => return Err(format!("empty aerodynamics: {}", expected())),
            _ => {}
        }
        let mut on = Vec::new();
        for part in text.split(',') {
            let name = part.trim();
            let a = aero::Approximation::parse(name)
                .ok_or_else(|| format!("unknown approximation {name:?}: {}", expected()))?;
            if on.contains(&a) {
                return Err(format!("approximation {name:?} given twice"));
            }
            on.push(a);
        }
        Ok(Aero::of(Approximations::of(&on)))
    }

    /// The aerodynamics with the approximations `a`: [`Aero::Full`] for none,
    /// [`Aero::Linear`] for all of the paper's, else [`Aero::Custom`].
    pub fn of(a: Approximations) -> Aero {
        if a == Approximations::NONE {
            Aero::Full
        } else if a == Approximations::PAPER {
            Aero::Linear
        } else {
            Aero::Custom(a)
        }
    }
}

/// How the aerodynamic loads reach the structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadProjection {
    /// Like the steady loads: the section model at the radii of the steady
    /// load distribution (the blade-element sections and the blade's ends)
    /// with the motion of the finite-element field there, Akima splines
    /// through the sections, consistent nodal loads by Gauss quadrature (the
    /// default; the projection of the exact harmonic method).
    Sections,
    /// At the structural nodes, the loads varying linearly between them
    /// (43) (the projection of the paper's harmonic method).
    Nodes,
}

/// Settings of the time integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransientOptions {
    /// Time steps per revolution.
    pub steps_per_revolution: usize,
    /// Periodic when the largest change of the tip flap deflection between
    /// consecutive revolutions is below this fraction of the scale of its
    /// motion (its alternating value, at least [`SCALE_FLOOR`] of the steady
    /// tip deflection).
    pub tolerance: f64,
    /// Fail after this many revolutions.
    pub max_revolutions: usize,
    /// Run at least this many revolutions (≥ 2), or exactly this many when
    /// `fixed` is set.
    pub min_revolutions: usize,
    /// Run exactly `min_revolutions`, without the periodicity test.
    pub fixed: bool,
    /// Which aerodynamics.
    pub aero: Aero,
    /// How the aerodynamic loads reach the structure.
    pub projection: LoadProjection,
    /// Harmonics of the Fourier analysis of the last revolution.
    pub harmonics: usize,
    /// Without a periodic excitation (axisymmetric inflow, in vacuo) return
    /// the steady state as the response instead of marching in time (the
    /// default; the marching would only confirm it, to round-off).
    pub steady_shortcut: bool,
    /// When the run reaches `max_revolutions` without becoming periodic,
    /// return its last revolution with `converged = false` instead of
    /// [`TransientError::NotPeriodic`] (a report shows it marked as not
    /// periodic, with the reason; off by default).
    pub keep_not_periodic: bool,
    /// Start from the steady state with the velocity field `amplitude`
    /// (m/s per unit modal coordinate) × the shape of natural mode `index`
    /// (1-based, of the `modes` passed to [`solve`]) instead of at rest: a
    /// free vibration of that mode on top of the forced response, whose
    /// growth or decay over the revolutions measures its damping in the
    /// time-marching model (none by default; the inflow is faded in all the
    /// same).
    pub perturbation: Option<(usize, f64)>,
    /// The section aerodynamics in time (`analysis.unsteady` by default):
    /// quasi-steady, or — for `jones` and `theodorsen` alike — R. T. Jones's
    /// two aerodynamic states per load point lagging the circulatory lift
    /// ([`JonesStates`]) and the non-circulatory (apparent-mass) loads;
    /// Theodorsen's C(k) has no finite state-space form, Jones's is its
    /// approximation in time.
    pub unsteady: Unsteady,
}

impl TransientOptions {
    /// Defaults with the case's number of harmonics: 360 steps per
    /// revolution, tolerance 1e-3, 2 to 30 revolutions, full aerodynamics.
    pub fn from_case(case: &Case) -> TransientOptions {
        TransientOptions {
            steps_per_revolution: 360,
            tolerance: 1e-3,
            max_revolutions: 30,
            min_revolutions: 2,
            fixed: false,
            aero: Aero::Full,
            projection: LoadProjection::Sections,
            harmonics: case.analysis.harmonics,
            steady_shortcut: true,
            keep_not_periodic: false,
            perturbation: None,
            unsteady: case.analysis.unsteady,
        }
    }
}

/// Why the transient failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransientError {
    /// The case does not rotate.
    #[error("the transient needs rotation: operating.omega is 0")]
    NotRotating,
    /// The response did not become periodic.
    #[error(
        "the transient did not become periodic within {revolutions} revolutions: the tip \
         deflection still changed by {change:.3e} of the scale of its motion (its alternating \
         value, at least 1e-3 of its steady deflection) between the last two (tolerance \
         {tolerance:.1e})"
    )]
    NotPeriodic {
        /// Revolutions run.
        revolutions: usize,
        /// Last relative change.
        change: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The Newton iterations of a time step did not converge.
    #[error(
        "time step {step} (revolution {revolution}) did not converge: relative correction \
         {residual:.3e} after {iterations} Newton iterations"
    )]
    Step {
        /// Step within the run.
        step: usize,
        /// Revolution.
        revolution: usize,
        /// Iterations done.
        iterations: usize,
        /// Last relative correction.
        residual: f64,
    },
    /// A matrix was singular.
    #[error("singular matrix in the time integration: {0}")]
    Singular(#[from] SingularMatrix),
    /// The perturbation names a natural mode that was not passed.
    #[error("the perturbation names natural mode {index}, but {modes} modes were given")]
    NoSuchMode {
        /// The mode asked for (1-based).
        index: usize,
        /// Modes given.
        modes: usize,
    },
    /// Rayleigh damping could not be set up.
    #[error(transparent)]
    Damping(#[from] harmonic::HarmonicError),
}

/// The converged periodic response, in the form of the harmonic result.
#[derive(Debug, Clone, PartialEq)]
pub struct TransientResponse {
    /// Rotor speed Ω, rad/s.
    pub omega: f64,
    /// Revolutions run.
    pub revolutions: usize,
    /// Whether the periodicity test passed (always true for a periodic run;
    /// for a run of fixed length, or one with
    /// [`TransientOptions::keep_not_periodic`], whether the last change met
    /// the tolerance).
    pub converged: bool,
    /// Last revolution-to-revolution change of the tip flap deflection,
    /// relative to the scale of its motion (see [`SCALE_FLOOR`]); 0 without
    /// time marching.
    pub change: f64,
    /// What drives the response; without a periodic excitation the steady
    /// state is returned as the response, without time marching.
    pub excitation: Excitation,
    /// Time steps per revolution.
    pub steps_per_revolution: usize,
    /// The six DOFs at the tip over the last revolution: mean and harmonics.
    pub tip: [Harmonics; 6],
    /// The six DOFs at 75 % radius.
    pub r75: [Harmonics; 6],
    /// Root loads [F_x, F_y, F_z, M_x, M_y, M_z] (the hub's force and moment
    /// on the blade, blade frame), as in the harmonic result.
    pub root: [Harmonics; 6],
    /// Tip displacement (u_x, u_y, u_z) at every step of the last revolution, m.
    pub tip_history: Vec<[f64; 3]>,
    /// Tip rotations (θ_x, θ_y, θ_z) at every step of every revolution run
    /// (revolution after revolution), rad.
    pub tip_rotation_history: Vec<[f64; 3]>,
    /// Mean Newton iterations per step.
    pub newton_iterations: f64,
    /// The section aerodynamics it ran with ([`TransientOptions::unsteady`]).
    pub unsteady: Unsteady,
}

/// The per-node data of the aerodynamic loads.
struct NodeAero<'a> {
    reference: SectionReference,
    airfoil: &'a AirfoilModel,
    /// Section loads in the steady state (the offset of the perturbation).
    steady: [f64; 4],
    /// The steady finite-element field there (sections only), m and rad.
    field: [f64; 6],
    /// The steady 3/4-chord angle of attack (rad) and air speed (m/s) of the
    /// section model (the rest state of the aerodynamic states).
    steady_flow: (f64, f64),
}

/// A node or section of the load evaluation: its airfoil and its section
/// loads in the steady state (zero where the section sees no air).
fn node_aero<'a>(
    case: &Case,
    airfoils: &'a [AirfoilModel],
    air: &aero::Air,
    approx: Approximations,
    x: SectionReference,
    field: [f64; 6],
) -> NodeAero<'a> {
    let airfoil = &airfoils[steady::section_at(case, x.r, 0.0).4];
    let rest = SectionInflow {
        u_t: x.u_t,
        u_p: x.u_p,
        u_r: 0.0,
        phi_dot: 0.0,
    };
    let (steady, steady_flow) = if x.w > 1e-9 && air.rho > 0.0 {
        let p = aero::quasi_steady(airfoil, air, &x, &rest, &SectionMotion::steady(&x), approx);
        (p.vector(), (p.alpha, p.w))
    } else {
        ([0.0; 4], (x.alpha, x.w))
    };
    NodeAero {
        reference: x,
        airfoil,
        steady,
        field,
        steady_flow,
    }
}

/// The section loads p − p_std of the state (u, u̇) at azimuth ψ at the
/// radii of `nodes` (sections of the steady loads), with the motion of the
/// finite-element field there.
#[allow(clippy::too_many_arguments)]
fn section_load_change(
    nodes: &[NodeAero],
    probes: &[FieldProbe],
    model: &BeamModel,
    air: &aero::Air,
    inflow: &RotorInflow,
    approx: Approximations,
    u: &[f64],
    v: &[f64],
    psi: f64,
    ramp: f64,
    circulatory: &dyn Fn(usize, f64, f64) -> f64,
) -> Vec<[f64; 4]> {
    let (sp, cp) = psi.sin_cos();
    nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let x = &n.reference;
            if x.w <= 1e-9 || air.rho == 0.0 {
                return [0.0; 4];
            }
            // The change of the field from the steady state: the section
            // references carry the steady twist and flap slope as the steady
            // loads do (linear between the nodes), the shape functions
            // interpolate the motion.
            let at = probes[i].displacement(model, u);
            let d: [f64; 6] = std::array::from_fn(|k| at[k] - n.field[k]);
            let dv = probes[i].displacement(model, v);
            let full = inflow.at_trig(x.r, sp, cp);
            let f = SectionInflow {
                u_t: x.u_t + ramp * (full.u_t - x.u_t),
                u_p: x.u_p + ramp * (full.u_p - x.u_p),
                u_r: ramp * full.u_r,
                phi_dot: ramp * full.phi_dot,
            };
            let m = SectionMotion {
                u_y_dot: dv[1],
                u_z_dot: dv[2],
                twist: x.twist + d[3],
                twist_rate: dv[3],
                flap_slope: x.flap_slope - d[4],
            };
            let p = aero::quasi_steady_lagged(n.airfoil, air, x, &f, &m, approx, |a, w| {
                circulatory(i, a, w)
            })
            .vector();
            std::array::from_fn(|k| p[k] - n.steady[k])
        })
        .collect()
}

/// Akima splines through section loads (linear where they cannot be splined).
struct SectionSplines<'a> {
    radii: &'a [f64],
    values: Vec<[f64; 4]>,
    splines: Vec<Option<Akima>>,
}

impl<'a> SectionSplines<'a> {
    fn new(radii: &'a [f64], values: Vec<[f64; 4]>) -> SectionSplines<'a> {
        let splines = (0..4)
            .map(|c| {
                let v: Vec<f64> = values.iter().map(|p| p[c]).collect();
                Akima::new(radii, &v)
            })
            .collect();
        SectionSplines {
            radii,
            values,
            splines,
        }
    }

    fn at(&self, s: f64) -> [f64; 4] {
        self.at_point(&HermitePoint::at(self.radii, s), s)
    }

    /// The loads at `s`, located on the radii as `point`.
    fn at_point(&self, point: &HermitePoint, s: f64) -> [f64; 4] {
        std::array::from_fn(|c| match &self.splines[c] {
            Some(a) => a.value_at(point),
            None => {
                let v: Vec<f64> = self.values.iter().map(|p| p[c]).collect();
                crate::interp::linear_clamped(self.radii, &v, s)
            }
        })
    }
}

/// The node loads p − p_std of the state (u, u̇) at azimuth ψ.
#[allow(clippy::too_many_arguments)]
fn load_change(
    nodes: &[NodeAero],
    case: &Case,
    air: &aero::Air,
    inflow: &RotorInflow,
    approx: Approximations,
    u: &[f64],
    v: &[f64],
    psi: f64,
    ramp: f64,
    circulatory: &dyn Fn(usize, f64, f64) -> f64,
) -> Vec<[f64; 4]> {
    let (sp, cp) = psi.sin_cos();
    nodes
        .iter()
        .enumerate()
        .map(|(j, n)| {
            let x = &n.reference;
            if j == 0 || x.w <= 1e-9 || air.rho == 0.0 {
                return [0.0; 4];
            }
            let at = |w: &[f64], k| dof_index(j, k).map_or(0.0, |i| w[i]);
            let full = inflow.at_trig(x.r, sp, cp);
            // The oblique inflow faded in from the axisymmetric steady one.
            let f = SectionInflow {
                u_t: x.u_t + ramp * (full.u_t - x.u_t),
                u_p: x.u_p + ramp * (full.u_p - x.u_p),
                u_r: ramp * full.u_r,
                phi_dot: ramp * full.phi_dot,
            };
            let m = SectionMotion {
                u_y_dot: at(v, 1),
                u_z_dot: at(v, 2),
                twist: at(u, 3),
                twist_rate: at(v, 3),
                flap_slope: case.rotor.precone - at(u, 4),
            };
            let p = aero::quasi_steady_lagged(n.airfoil, air, x, &f, &m, approx, |a, w| {
                circulatory(j, a, w)
            })
            .vector();
            std::array::from_fn(|k| p[k] - n.steady[k])
        })
        .collect()
}

/// R. T. Jones's two aerodynamic states of each load point (node or
/// section), the time-domain form of his approximation of Wagner's indicial
/// lift φ(s) ≈ 1 − A₁e^{−b₁s} − A₂e^{−b₂s} ([`JONES`]):
///
/// ```text
/// ẋⱼ = −bⱼ (w/b) xⱼ + α,     α_eff = ½ α + (w/b) Σⱼ Aⱼ bⱼ xⱼ
/// ```
///
/// with α the instantaneous 3/4-chord angle of attack of the section model
/// (the downwash w₃/₄/w of the issue's form), b the semichord and w the air
/// speed — the steady w₀ under the linear lift of the harmonic method (its
/// reduced frequencies are kᵢ = iΩb/w₀), the instantaneous w otherwise. The
/// circulatory lift (and the drag and moment of the polar) is read at α_eff;
/// at rest xⱼ = α b/(bⱼ w) and α_eff = α (A₁ + A₂ = ½). The states are
/// advanced by the trapezoidal rule over the Newmark step (unconditionally
/// stable, second order like the structure's integrator) and fixed once the
/// step's Newton iterations have converged.
#[derive(Debug, Clone)]
pub struct JonesStates {
    x: Vec<[f64; 2]>,
    alpha: Vec<f64>,
    speed: Vec<f64>,
    steady_speed: Vec<f64>,
    semichord: Vec<f64>,
    frozen: bool,
}

impl JonesStates {
    /// At rest at the steady 3/4-chord angles α₀ (rad) and speeds w₀ (m/s) of
    /// points of semichords b (m); `frozen`: the time scale b/w₀ throughout.
    pub fn at_rest(steady: &[(f64, f64)], semichord: &[f64], frozen: bool) -> JonesStates {
        let x = steady
            .iter()
            .zip(semichord)
            .map(|(&(alpha, w), &b)| {
                std::array::from_fn(|j| {
                    if w > 1e-9 {
                        alpha * b / (JONES[j].1 * w)
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        JonesStates {
            x,
            alpha: steady.iter().map(|s| s.0).collect(),
            speed: steady.iter().map(|s| s.1).collect(),
            steady_speed: steady.iter().map(|s| s.1).collect(),
            semichord: semichord.to_vec(),
            frozen,
        }
    }

    /// w/b of point i at speed w, 1/s.
    fn rate(&self, i: usize, w: f64) -> f64 {
        let w = if self.frozen { self.steady_speed[i] } else { w };
        w / self.semichord[i]
    }

    /// The states of point i a step dt (s) on, ending at (α, w).
    fn next(&self, i: usize, alpha: f64, w: f64, dt: f64) -> [f64; 2] {
        let (r0, r1) = (self.rate(i, self.speed[i]), self.rate(i, w));
        std::array::from_fn(|j| {
            let b = JONES[j].1;
            (self.x[i][j] * (1.0 - 0.5 * dt * b * r0) + 0.5 * dt * (self.alpha[i] + alpha))
                / (1.0 + 0.5 * dt * b * r1)
        })
    }

    /// The effective angle α_eff (rad) of point i a step dt (s) on, ending at
    /// the 3/4-chord angle α (rad) and speed w (m/s) (dt = 0: the response
    /// now).
    pub fn effective(&self, i: usize, alpha: f64, w: f64, dt: f64) -> f64 {
        if self.speed[i] <= 1e-9 {
            return alpha;
        }
        let x = self.next(i, alpha, w, dt);
        let r = self.rate(i, w);
        0.5 * alpha + r * (0..2).map(|j| JONES[j].0 * JONES[j].1 * x[j]).sum::<f64>()
    }

    /// Advances every point a step dt (s) to its (α, w) at the step's end.
    pub fn advance(&mut self, end: &[(f64, f64)], dt: f64) {
        for (i, &(alpha, w)) in end.iter().enumerate() {
            if self.speed[i] <= 1e-9 {
                continue;
            }
            self.x[i] = self.next(i, alpha, w, dt);
            self.alpha[i] = alpha;
            self.speed[i] = w;
        }
    }

    /// The effective angles of all points now, rad.
    pub fn effective_now(&self) -> Vec<f64> {
        (0..self.x.len())
            .map(|i| self.effective(i, self.alpha[i], self.speed[i], 0.0))
            .collect()
    }
}

/// The time-marching response of the blade about its steady state.
///
/// `modes`: the natural modes about the steady state (for Rayleigh damping
/// from a ratio, as in the harmonic method).
pub fn solve(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    options: TransientOptions,
) -> Result<TransientResponse, TransientError> {
    let op = &case.operating;
    let omega = op.omega;
    if omega <= 0.0 {
        return Err(TransientError::NotRotating);
    }
    let approx = options.aero.approximations();
    let air = steady::air_of(case);
    let steps = options.steps_per_revolution.max(8);
    let dt = std::f64::consts::TAU / omega / steps as f64;
    let rayleigh = Rayleigh::from_case(case.structure.damping, modes)?;
    let inflow = RotorInflow::new(
        case.analysis.inflow_model,
        state.aero.lambda0,
        omega,
        case.rotor.radius,
        op.v_inf,
        op.alpha_h,
    );
    let references = harmonic::node_references(case, airfoils, model, state);
    let nodes: Vec<NodeAero> = references
        .into_iter()
        .map(|x| node_aero(case, airfoils, &air, approx, x, [0.0; 6]))
        .collect();

    // The sections of the steady loads, for the projection like the steady
    // loads.
    let radii = state.loads.r.clone();
    let section_nodes: Vec<NodeAero> = match options.projection {
        LoadProjection::Nodes => Vec::new(),
        LoadProjection::Sections => radii
            .iter()
            .map(|&r| {
                let x = harmonic::reference_at(case, airfoils, model, state, r);
                let field = model.displacement_at(&state.structure.u, x.r);
                node_aero(case, airfoils, &air, approx, x, field)
            })
            .collect(),
    };
    let projection = options.projection;
    // The field at the sections and the sections at the quadrature points of
    // the load projection, located once.
    let probes: Vec<FieldProbe> = section_nodes
        .iter()
        .map(|x| model.probe(x.reference.r))
        .collect();
    let load_points = model.load_points();
    let load_bases: Vec<HermitePoint> = load_points
        .iter()
        .map(|&s| HermitePoint::at(&radii, s))
        .collect();

    // The aerodynamic states of the load points (`analysis.unsteady`).
    let lagged = options.unsteady != Unsteady::QuasiSteady;
    let points: &[NodeAero] = match projection {
        LoadProjection::Nodes => &nodes,
        LoadProjection::Sections => &section_nodes,
    };
    let rest: Vec<(f64, f64)> = points.iter().map(|p| p.steady_flow).collect();
    let semichords: Vec<f64> = points.iter().map(|p| 0.5 * p.reference.chord).collect();
    let lag = RefCell::new(JonesStates::at_rest(&rest, &semichords, approx.linear_lift));
    let trial = RefCell::new(rest);
    // The circulatory angle during a step: the states a step on from the
    // last converged one, the (α, w) recorded to advance them with.
    let stepping = |i: usize, alpha: f64, w: f64| -> f64 {
        if lagged {
            trial.borrow_mut()[i] = (alpha, w);
            lag.borrow().effective(i, alpha, w, dt)
        } else {
            alpha
        }
    };
    let quasi_steady = |_: usize, alpha: f64, _: f64| alpha;

    // Constant parts: K0 = K_L + K_SP + K_PM, M, C_R, the steady loads.
    let mass = model.mass();
    let k0 = model.rotating_stiffness(omega);
    let k_std = model.stiffness_about(&state.structure);
    let mut damping = BandMatrix::zeros(mass.n(), mass.kl(), mass.ku());
    damping.add_scaled(&mass, rayleigh.alpha);
    damping.add_scaled(&k_std, rayleigh.beta);
    // The non-circulatory loads: the apparent mass M_AE and the damping
    // C_AE,nc of the structure's motion at the nodes, loads linear between
    // them (43), as the harmonic method's node operators.
    let apparent: Vec<[[[f64; 4]; 6]; 2]> = if lagged {
        nodes
            .iter()
            .map(|n| unsteady::node_apparent(&n.reference, air.rho))
            .collect()
    } else {
        Vec::new()
    };
    let mut mass = mass;
    if lagged {
        let acc: Vec<[[f64; 4]; 6]> = apparent.iter().map(|o| o[0]).collect();
        let vel: Vec<[[f64; 4]; 6]> = apparent.iter().map(|o| o[1]).collect();
        mass.add_scaled(&unsteady::assemble_real(model, &acc), 1.0);
        damping.add_scaled(&unsteady::assemble_real(model, &vel), 1.0);
    }
    // The non-circulatory loads of the air's motion at the nodes at time t
    // (the wind angle as a pitch of the air, the coning term as a plunge),
    // its rates by central differences of the faded-in inflow.
    let air_apparent = |t: f64| -> Vec<[f64; 4]> {
        let delta = dt / 8.0;
        nodes
            .iter()
            .map(|n| {
                let x = &n.reference;
                let at = |t: f64| {
                    let ramp = ramp_of(t, omega);
                    let f = inflow.at(x.r, omega * t);
                    let u_t = x.u_t + ramp * (f.u_t - x.u_t);
                    let u_p = x.u_p + ramp * (f.u_p - x.u_p);
                    (u_p.atan2(u_t), -x.phi.cos() * x.flap_slope * ramp * f.u_r)
                };
                let (p0, _) = at(t);
                let (pm, hm) = at(t - delta);
                let (pp, hp) = at(t + delta);
                unsteady::node_air_apparent(
                    x,
                    air.rho,
                    (pp - pm) / (2.0 * delta),
                    (pp - 2.0 * p0 + pm) / (delta * delta),
                    (hp - hm) / (2.0 * delta),
                )
            })
            .collect()
    };
    let f_cf = model.centrifugal_load(omega);
    let f_ae_std = model.distributed_load_vector_fn(&|s| state.loads.at(s));
    let f_steady: Vec<f64> = f_cf.iter().zip(&f_ae_std).map(|(a, b)| a + b).collect();
    let mut k_eff = k_std.clone();
    k_eff.add_scaled(&damping, 2.0 / dt);
    k_eff.add_scaled(&mass, 4.0 / (dt * dt));
    let k_eff = k_eff.lu()?;

    // Internal force of the steady model: (K0 + K_G(σ(u))) u with the axial
    // force of the current state and the other resultants (shear, torque,
    // bending) of the steady state. Their K_G(σ_std) u is what the harmonic
    // method's K_std linearises; letting them follow u would add the
    // variation K_G(δσ) u_std, an initial-displacement term of the same
    // order that the undeformed K_std does not carry (see docs/structure.md).
    //
    // K_G is linear in the resultants, so K_G(σ(u)) u = K_G(σ_std) u +
    // K_G(N(u) − N_std) u: the steady part is one banded matrix, formed once,
    // and each evaluation forms only the axial force's change (three of the
    // ten unit stress fields) — the same force, a third of the work.
    let steady_stress = &state.structure.stress;
    let mut k_ref = k0;
    k_ref.add_scaled(&model.geometric_stiffness(steady_stress), 1.0);
    // K_G(N(u) − N_std) u.
    let axial_change_force = |u: &[f64]| -> Vec<f64> {
        let mut change = model.stress(u, omega);
        for (c, s) in change.elements.iter_mut().zip(&steady_stress.elements) {
            *c = crate::beam::ElementStress {
                axial: std::array::from_fn(|k| c.axial[k] - s.axial[k]),
                ..Default::default()
            };
        }
        model.geometric_force(&change, u)
    };
    let internal = |u: &[f64]| -> Vec<f64> {
        let mut f = k_ref.mul_vec(u);
        let g = axial_change_force(u);
        f.iter_mut().zip(&g).for_each(|(a, b)| *a += b);
        f
    };
    // In a Newmark step ü = 4/Δt² (x − uₙ) − 4/Δt u̇ₙ − üₙ and u̇ = 2/Δt (x −
    // uₙ) − u̇ₙ, so M ü + C u̇ + K_ref x = (K_ref + 4/Δt² M + 2/Δt C) x − gₙ
    // with gₙ = M (4/Δt² uₙ + 4/Δt u̇ₙ + üₙ) + C (2/Δt uₙ + u̇ₙ) fixed over
    // the step: one banded product per Newton iteration instead of three.
    let mut k_step = k_ref.clone();
    k_step.add_scaled(&mass, 4.0 / (dt * dt));
    k_step.add_scaled(&damping, 2.0 / dt);
    let step_force = |x: &[f64], g_n: &[f64]| -> Vec<f64> {
        let mut f = k_step.mul_vec(x);
        let g = axial_change_force(x);
        f.iter_mut()
            .zip(&g)
            .zip(g_n)
            .for_each(|((a, b), c)| *a += b - c);
        f
    };
    // The forward-flight inflow is faded in over the first revolution,
    // ½(1 − cos(π t/T)), so that the start excites the lightly damped higher
    // modes (torsion) as little as possible: a sudden start leaves them
    // ringing for many revolutions.
    let ramp_at = |t: f64| ramp_of(t, omega);
    let external = |u: &[f64],
                    v: &[f64],
                    psi: f64,
                    ramp: f64,
                    circulatory: &dyn Fn(usize, f64, f64) -> f64|
     -> Vec<f64> {
        let f = match projection {
            LoadProjection::Nodes => {
                let dp = load_change(
                    &nodes,
                    case,
                    &air,
                    &inflow,
                    approx,
                    u,
                    v,
                    psi,
                    ramp,
                    circulatory,
                );
                model.distributed_load_vector(&dp)
            }
            LoadProjection::Sections => {
                let dp = section_load_change(
                    &section_nodes,
                    &probes,
                    model,
                    &air,
                    &inflow,
                    approx,
                    u,
                    v,
                    psi,
                    ramp,
                    circulatory,
                );
                let splines = SectionSplines::new(&radii, dp);
                let at: Vec<[f64; 4]> = load_points
                    .iter()
                    .zip(&load_bases)
                    .map(|(&s, b)| splines.at_point(b, s))
                    .collect();
                model.distributed_load_vector_at(&at)
            }
        };
        f_steady.iter().zip(&f).map(|(a, b)| a + b).collect()
    };
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();

    let n = model.dofs();
    let mut u = state.structure.u.clone();
    let mut v = vec![0.0; n];
    if let Some((index, amplitude)) = options.perturbation {
        let shape =
            index
                .checked_sub(1)
                .and_then(|i| modes.get(i))
                .ok_or(TransientError::NoSuchMode {
                    index,
                    modes: modes.len(),
                })?;
        v.iter_mut()
            .zip(&shape.shape)
            .for_each(|(a, b)| *a = amplitude * b);
    }
    // Initial acceleration from M ü = F − C u̇ − f_int.
    let mut a = {
        let now = |i: usize, alpha: f64, w: f64| {
            if lagged {
                lag.borrow().effective(i, alpha, w, 0.0)
            } else {
                alpha
            }
        };
        let mut f = external(&u, &v, 0.0, 0.0, &now);
        if lagged {
            let cv = damping.mul_vec(&v);
            let fa = model.distributed_load_vector(&air_apparent(0.0));
            for i in 0..n {
                f[i] += fa[i] - cv[i];
            }
        }
        let fi = internal(&u);
        let mut r: Vec<f64> = f.iter().zip(&fi).map(|(x, y)| x - y).collect();
        mass.clone().lu()?.solve_in_place(&mut r);
        r
    };
    let tip_node = model.node_s().len() - 1;
    let tip_uz = dof_index(tip_node, 2).unwrap_or(0);
    let s75 = 0.75 * case.rotor.radius;
    let me = model.element_mass(0);
    let ke = model.element_stiffness_about(0, omega, &state.structure.stress);
    // Root loads: element 0's inner-end forces with inertia and damping.
    // The non-circulatory node loads of nodes 0 and 1 (element 0) in the
    // state (u̇, ü) at time t, loads linear between them as in M_AE, C_AE,nc.
    let element_apparent = |v: &[f64], a: &[f64], t: f64| -> [[f64; 4]; 2] {
        let air_loads = air_apparent(t);
        std::array::from_fn(|node| {
            let mut p = air_loads[node];
            let [acc, vel] = &apparent[node];
            for (d, (ra, rv)) in acc.iter().zip(vel).enumerate() {
                if let Some(i) = dof_index(node, d) {
                    for (c, pc) in p.iter_mut().enumerate() {
                        *pc += ra[c] * a[i] + rv[c] * v[i];
                    }
                }
            }
            p
        })
    };
    let (s0, s1) = (model.node_s()[0], model.node_s()[1]);
    let root_at = |u: &[f64],
                   v: &[f64],
                   a: &[f64],
                   t: f64,
                   circulatory: &dyn Fn(usize, f64, f64) -> f64|
     -> [f64; 6] {
        let psi = omega * t;
        let stress = model.stress(u, omega);
        let nc = lagged.then(|| element_apparent(v, a, t));
        let with_nc = |p: [f64; 4], s: f64| -> [f64; 4] {
            match &nc {
                None => p,
                Some(q) => {
                    let r = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
                    std::array::from_fn(|c| p[c] + (1.0 - r) * q[0][c] + r * q[1][c])
                }
            }
        };
        let static_part = match projection {
            LoadProjection::Nodes => {
                let dp = load_change(
                    &nodes,
                    case,
                    &air,
                    &inflow,
                    approx,
                    u,
                    v,
                    psi,
                    ramp_at(t),
                    circulatory,
                );
                model.element_end_forces(0, u, omega, &stress, &|s| {
                    let r = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
                    let base = state.loads.at(s);
                    with_nc(
                        std::array::from_fn(|c| base[c] + (1.0 - r) * dp[0][c] + r * dp[1][c]),
                        s,
                    )
                })
            }
            LoadProjection::Sections => {
                let dp = section_load_change(
                    &section_nodes,
                    &probes,
                    model,
                    &air,
                    &inflow,
                    approx,
                    u,
                    v,
                    psi,
                    ramp_at(t),
                    circulatory,
                );
                let splines = SectionSplines::new(&radii, dp);
                model.element_end_forces(0, u, omega, &stress, &|s| {
                    let base = state.loads.at(s);
                    let d = splines.at(s);
                    with_nc(std::array::from_fn(|c| base[c] + d[c]), s)
                })
            }
        };
        let ae = model.element_vector(0, a);
        let ve = model.element_vector(0, v);
        std::array::from_fn(|r| {
            static_part[r]
                + (0..12)
                    .map(|c| {
                        me[r][c] * (ae[c] + rayleigh.alpha * ve[c])
                            + rayleigh.beta * ke[r][c] * ve[c]
                    })
                    .sum::<f64>()
        })
    };
    let nh = options.harmonics.max(1).min((steps - 1) / 2);
    let tip_of = |x: &[f64]| -> [f64; 6] {
        std::array::from_fn(|c| dof_index(tip_node, c).map_or(0.0, |i| x[i]))
    };

    // Without a periodic excitation the steady state is an exact
    // equilibrium of the time-invariant blade: it is the response.
    let excitation = Excitation::of(&inflow, air.rho);
    if excitation != Excitation::Periodic
        && options.steady_shortcut
        && options.perturbation.is_none()
    {
        let u = &state.structure.u;
        let rest = vec![0.0; n];
        let constant = |mean: f64| Harmonics {
            mean,
            amplitudes: vec![num_complex::Complex64::new(0.0, 0.0); nh],
        };
        let tip = tip_of(u);
        let r75 = model.displacement_at(u, s75);
        let root = root_at(u, &rest, &rest, 0.0, &quasi_steady);
        return Ok(TransientResponse {
            omega,
            revolutions: 0,
            converged: true,
            change: 0.0,
            excitation,
            steps_per_revolution: steps,
            tip: tip.map(constant),
            r75: r75.map(constant),
            root: root.map(constant),
            tip_history: vec![[tip[0], tip[1], tip[2]]; steps],
            tip_rotation_history: vec![[tip[3], tip[4], tip[5]]; steps],
            newton_iterations: 0.0,
            unsteady: options.unsteady,
        });
    }

    // The scale the revolution-to-revolution change is measured against
    // (beside the alternating deflection).
    let floor = {
        let t = tip_of(&state.structure.u);
        (SCALE_FLOOR * t[..3].iter().map(|x| x * x).sum::<f64>().sqrt())
            .max(1e-9 * case.rotor.radius)
    };
    let mut last_rev: Option<Vec<f64>> = None;
    let mut rotation_history = Vec::new();
    let mut change = f64::INFINITY;
    let mut newton_total = 0usize;
    let mut step_count = 0usize;
    let max_revs = if options.fixed {
        options.min_revolutions.max(1)
    } else {
        options.max_revolutions.max(2)
    };
    for rev in 1..=max_revs {
        let mut uz = Vec::with_capacity(steps);
        let mut samples_u: Vec<Vec<f64>> = Vec::with_capacity(steps);
        let mut samples_state: Vec<(f64, Vec<f64>, Vec<f64>)> = Vec::with_capacity(steps);
        let mut samples_lag: Vec<Vec<f64>> = Vec::new();
        for k in 1..=steps {
            let t = ((rev - 1) * steps + k) as f64 * dt;
            let psi = omega * t;
            // The air's non-circulatory loads do not depend on the state.
            let f_air = lagged.then(|| model.distributed_load_vector(&air_apparent(t)));
            // Predictor, then modified Newton on the residual of the step.
            let mut x: Vec<f64> = (0..n)
                .map(|i| u[i] + dt * v[i] + 0.5 * dt * dt * a[i])
                .collect();
            let mut converged = false;
            let mut residual = f64::INFINITY;
            let mut xv = vec![0.0; n];
            let g_n = {
                let pm: Vec<f64> = (0..n)
                    .map(|i| 4.0 / (dt * dt) * u[i] + 4.0 / dt * v[i] + a[i])
                    .collect();
                let pc: Vec<f64> = (0..n).map(|i| 2.0 / dt * u[i] + v[i]).collect();
                let mut g = mass.mul_vec(&pm);
                g.iter_mut()
                    .zip(damping.mul_vec(&pc))
                    .for_each(|(a, b)| *a += b);
                g
            };
            for _ in 0..30 {
                for i in 0..n {
                    xv[i] = 2.0 / dt * (x[i] - u[i]) - v[i];
                }
                let mut f = external(&x, &xv, psi, ramp_at(t), &stepping);
                if let Some(fa) = &f_air {
                    f.iter_mut().zip(fa).for_each(|(a, b)| *a += b);
                }
                let fi = step_force(&x, &g_n);
                let mut r: Vec<f64> = (0..n).map(|i| f[i] - fi[i]).collect();
                k_eff.solve_in_place(&mut r);
                for (xi, di) in x.iter_mut().zip(&r) {
                    *xi += di;
                }
                residual = norm(&r) / norm(&x).max(f64::MIN_POSITIVE);
                newton_total += 1;
                if residual <= NEWTON_TOLERANCE {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(TransientError::Step {
                    step: step_count + 1,
                    revolution: rev,
                    iterations: 30,
                    residual,
                });
            }
            for i in 0..n {
                let vn = 2.0 / dt * (x[i] - u[i]) - v[i];
                let an = 4.0 / (dt * dt) * (x[i] - u[i]) - 4.0 / dt * v[i] - a[i];
                v[i] = vn;
                a[i] = an;
            }
            u = x;
            if lagged {
                // The states fixed at the converged step (its last
                // evaluation, within the Newton tolerance of the end).
                let mut states = lag.borrow_mut();
                states.advance(&trial.borrow(), dt);
                samples_lag.push(states.effective_now());
            }
            step_count += 1;
            uz.push(u[tip_uz]);
            let tip = tip_of(&u);
            rotation_history.push([tip[3], tip[4], tip[5]]);
            samples_state.push((t, v.clone(), a.clone()));
            samples_u.push(u.clone());
        }
        if let Some(prev) = &last_rev {
            let (lo, hi) = uz
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            let scale = (0.5 * (hi - lo)).max(floor);
            let diff = uz
                .iter()
                .zip(prev)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f64, f64::max);
            // A NaN state is never periodic.
            change = if diff.is_finite() {
                diff / scale
            } else {
                f64::INFINITY
            };
        }
        last_rev = Some(uz);
        let done = if options.fixed {
            rev == max_revs
        } else {
            (rev >= options.min_revolutions.max(2) && change <= options.tolerance)
                || (options.keep_not_periodic && rev == max_revs)
        };
        if done {
            // Fourier analysis of the last revolution: sample j ends the step
            // at Ψ = 2π(j + 1)/steps, i.e. at entry (j + 1) mod steps of an
            // azimuth grid starting at Ψ = 0.
            let samples_root: Vec<[f64; 6]> = samples_u
                .iter()
                .zip(&samples_state)
                .enumerate()
                .map(|(k, (u, (t, v, a)))| match samples_lag.get(k) {
                    Some(effective) => root_at(u, v, a, *t, &|i, _, _| effective[i]),
                    None => root_at(u, v, a, *t, &quasi_steady),
                })
                .collect();
            let fft = HarmonicAnalysis::new(steps);
            let analyse = |f: &dyn Fn(usize) -> f64| {
                let mut at = vec![0.0; steps];
                for j in 0..steps {
                    at[(j + 1) % steps] = f(j);
                }
                fft.harmonics(&at, nh)
            };
            let tip: [Harmonics; 6] = std::array::from_fn(|d| {
                let idx = dof_index(tip_node, d);
                analyse(&|k| idx.map_or(0.0, |i| samples_u[k][i]))
            });
            let r75_samples: Vec<[f64; 6]> = samples_u
                .iter()
                .map(|x| model.displacement_at(x, s75))
                .collect();
            let r75: [Harmonics; 6] = std::array::from_fn(|d| analyse(&|k| r75_samples[k][d]));
            let root: [Harmonics; 6] = std::array::from_fn(|c| analyse(&|k| samples_root[k][c]));
            let tip_history = samples_u
                .iter()
                .map(|x| {
                    let d = tip_of(x);
                    [d[0], d[1], d[2]]
                })
                .collect();
            let converged = change <= options.tolerance;
            return Ok(TransientResponse {
                omega,
                revolutions: rev,
                converged,
                change,
                excitation,
                steps_per_revolution: steps,
                tip,
                r75,
                root,
                tip_history,
                tip_rotation_history: rotation_history,
                newton_iterations: newton_total as f64 / step_count.max(1) as f64,
                unsteady: options.unsteady,
            });
        }
    }
    Err(TransientError::NotPeriodic {
        revolutions: max_revs,
        change,
        tolerance: options.tolerance,
    })
}

/// The fade-in ½(1 − cos(πΩt/2π)) of the oblique inflow over the first
/// revolution at rotor speed Ω (rad/s), t in s.
fn ramp_of(t: f64, omega: f64) -> f64 {
    let period = std::f64::consts::TAU / omega;
    if t >= period {
        1.0
    } else {
        0.5 * (1.0 - (std::f64::consts::PI * t / period).cos())
    }
}

/// One step of Newmark's average-acceleration method for a linear system
/// m ẍ + c ẋ + k x = f(t) of one degree of freedom (the integrator of
/// [`solve`] written out for its test against the analytic response).
pub fn newmark_scalar(
    (m, c, k): (f64, f64, f64),
    (x, v, a): (f64, f64, f64),
    f_next: f64,
    dt: f64,
) -> (f64, f64, f64) {
    let k_eff = k + 2.0 / dt * c + 4.0 / (dt * dt) * m;
    let rhs = f_next + m * (4.0 / (dt * dt) * x + 4.0 / dt * v + a) + c * (2.0 / dt * x + v);
    let xn = rhs / k_eff;
    let vn = 2.0 / dt * (xn - x) - v;
    let an = 4.0 / (dt * dt) * (xn - x) - 4.0 / dt * v - a;
    (xn, vn, an)
}
