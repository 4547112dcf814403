//! The frequency-domain dynamic response of the paper's sections 4.2–4.4:
//! the blade's periodic response to the oblique inflow, harmonic by harmonic,
//! about the steady aeroelastic state.
//!
//! About the steady state (3) the blade obeys (4)
//! M ü + (C_R + C_AE) u̇ + (K_std + K_AE) u = F_dyn, and for the excitation
//! at ω = iΩ (8) the complex amplitudes solve (9), (10)
//!
//! ```text
//! K_dyn(iΩ) û_i = F̂_i,   K_dyn(ω) = −ω² M + jω (C_R + C_AE) + K_std + K_AE
//! ```
//!
//! with one banded complex LU per harmonic. The pieces:
//!
//! - **K_std** = K_L + K_SP + K_PM + K_G(N_std): the tangent stiffness of the
//!   steady state (constant, as the paper assumes); **M** the consistent mass.
//! - **C_R** = α M + β K_std: Rayleigh damping from `structure.damping_ratio`
//!   at the first two natural modes about the steady state (or α, β given).
//! - **K_AE**, **C_AE**: the paper's linearisation of the quasi-steady section
//!   model at the structural nodes ([`aero::paper_derivatives`]), assembled
//!   with consistent load vectors of loads varying linearly between the nodes
//!   (43): K_AE = −∂F/∂u, C_AE = −∂F/∂u̇ — appendix 7.2 with its typos
//!   corrected (docs/harmonic.md) and with the moment of the lift about the
//!   shear centre.
//! - **F̂_i**: the external loads (41) of the non-uniform inflow: the wind
//!   angle Φ(r, Ψ) (29) of the linear inflow model (Drees (25)–(27) by
//!   default) at every node, Fourier-analysed (30); the 1P wind-speed
//!   variation (31)–(33); the coning term β₀ v∞ cos α_H cos Ψ.
//!
//! Outputs: nodal amplitudes, the response over a revolution, internal loads
//! along the span (mean and per-harmonic amplitudes), root and hub loads,
//! DEF₇₅ (44), the 1P dynamic magnification and the estimate (45), damped
//! aeroelastic modes, and applicability warnings.
//!
//! The mean of the response is the steady state; the mean shift of Φ over a
//! revolution (the 0P part of the non-uniform inflow) is not added, as in the
//! paper. The blade-frame θ_x is taken as the aerodynamic pitch change
//! (straight blades; sweep and precone enter through the node positions and
//! the flap slope only).

use num_complex::Complex64;
use serde::Serialize;

use crate::aero::{self, SectionDerivatives, SectionReference};
use crate::airfoil::AirfoilModel;
use crate::banded::{BandMatrix, SingularMatrix};
use crate::beam::GAUSS;
use crate::beam::{BeamModel, ElementMatrix, HALF_BANDWIDTH, NODE_DOFS, dof_index};
use crate::case::{Case, Damping, Linearisation};
use crate::inflow::{Excitation, HarmonicAnalysis, Harmonics, InflowModel, RotorInflow};
use crate::interp::{Akima, HermitePoint, linear_clamped};
use crate::linearisation::{self, MOTION_VARIABLES, RevolutionSample};
use crate::loads::{self, HubLoads};
use crate::modal::{Mode, ModeKind};
use crate::steady::{self, SteadyElastic};
use crate::unsteady::{HarmonicCorrection, Unsteady};

/// Settings of the harmonic analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicOptions {
    /// Number of harmonics n: the response at 1P..nP (≥ 1).
    pub harmonics: usize,
    /// Azimuth samples per revolution of the wind angle (more than 2n).
    pub azimuth_points: usize,
    /// The linear inflow model of the wind angle (29).
    pub inflow: InflowModel,
    /// The linearisation of the section model (`analysis.linearisation`).
    pub linearisation: Linearisation,
    /// Couple the harmonics through the periodic coefficients of the
    /// Jacobian (`analysis.periodic_coupling`; exact linearisation only).
    pub periodic_coupling: bool,
    /// Azimuth samples of the exact linearisation's section model over the
    /// revolution; `None`: [`exact_samples`] (the wind angle of the paper's
    /// variant keeps `azimuth_points`).
    pub exact_azimuth_points: Option<usize>,
}

/// The azimuth samples of the exact linearisation for `n` harmonics (with
/// the Jacobian's harmonics to 2n when `coupled`): 4(m + 1), at least 24,
/// m the highest harmonic needed — 24 for n = 5 uncoupled, 44 coupled.
/// Against 720 samples on the example (docs/harmonic.md, "Cost") the 1P
/// amplitudes change by at most 1.1e-3 and the 2P flap shear by 0.45 %
/// (72 samples: 3e-5), at a third of the section evaluations.
pub fn exact_samples(n: usize, coupled: bool) -> usize {
    let m = if coupled { 2 * n } else { n };
    (4 * (m + 1)).max(24)
}

impl HarmonicOptions {
    /// The case's `analysis` settings.
    pub fn from_case(case: &Case) -> HarmonicOptions {
        HarmonicOptions {
            harmonics: case.analysis.harmonics,
            azimuth_points: case.analysis.azimuth_points,
            inflow: case.analysis.inflow_model,
            linearisation: case.analysis.linearisation,
            periodic_coupling: case.analysis.periodic_coupling,
            exact_azimuth_points: None,
        }
    }
}

/// Why the harmonic analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarmonicError {
    /// The case does not rotate.
    #[error("the harmonic response needs rotation: operating.omega is 0")]
    NotRotating,
    /// Rayleigh damping from a damping ratio needs two natural modes.
    #[error(
        "Rayleigh damping from structure.damping_ratio needs the first two natural modes, \
         got {0}"
    )]
    TooFewModes(usize),
    /// The dynamic stiffness is singular at an excitation frequency
    /// (undamped resonance).
    #[error(
        "the dynamic stiffness K_dyn is singular at ω = {omega:.4} rad/s (an undamped \
         resonance?): {source}"
    )]
    Singular {
        /// Excitation frequency, rad/s.
        omega: f64,
        /// The zero pivot.
        source: SingularMatrix,
    },
    /// The eigenvalue solver of the damped modes failed.
    #[error("the eigenvalues of the damped aeroelastic system did not converge")]
    Eigen,
    /// The p-k iteration of a damped mode with Theodorsen's aerodynamics
    /// did not settle.
    #[error(
        "the p-k iteration of damped mode {mode} (analysis.unsteady = \"theodorsen\") did not \
         converge after {iterations} iterations: its frequency still changed by {change:.3e} of \
         itself; try analysis.unsteady = \"jones\""
    )]
    PkNotConverged {
        /// The mode (1-based, quasi-steady order).
        mode: usize,
        /// Iterations done.
        iterations: usize,
        /// Relative change in the last iteration.
        change: f64,
    },
    /// The block Gauss–Seidel iterations of the periodic coupling did not
    /// converge.
    #[error(
        "the periodic coupling (harmonic balance over 0..{harmonics}P) did not converge: the \
         last of {sweeps} block Gauss–Seidel sweeps still changed the amplitudes by {change:.3e} \
         of their largest (tolerance {tolerance:.1e}); the blade's periodic coefficients couple \
         the harmonics too strongly (high advance ratio?): set analysis.periodic_coupling = false"
    )]
    CouplingNotConverged {
        /// Harmonics n.
        harmonics: usize,
        /// Sweeps done.
        sweeps: usize,
        /// Relative change of the last sweep.
        change: f64,
        /// The tolerance.
        tolerance: f64,
    },
}

/// Largest number of block Gauss–Seidel sweeps of the periodic coupling.
pub const COUPLING_SWEEPS: usize = 60;

/// The periodic coupling has converged when a sweep changes no amplitude
/// by more than this fraction of the largest amplitude.
pub const COUPLING_TOLERANCE: f64 = 1e-10;

/// Rayleigh damping C_R = α M + β K.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rayleigh {
    /// Mass-proportional coefficient α, 1/s.
    pub alpha: f64,
    /// Stiffness-proportional coefficient β, s.
    pub beta: f64,
}

impl Rayleigh {
    /// The coefficients of the case's damping: for a ratio ζ at the first two
    /// natural circular frequencies ω₁, ω₂ (rad/s),
    /// α = 2ζ ω₁ω₂/(ω₁ + ω₂), β = 2ζ/(ω₁ + ω₂) (ζ(ω) = α/(2ω) + βω/2).
    pub fn from_case(damping: Damping, modes: &[Mode]) -> Result<Rayleigh, HarmonicError> {
        match damping {
            Damping::Rayleigh { alpha, beta } => Ok(Rayleigh { alpha, beta }),
            Damping::Ratio(zeta) => {
                if zeta == 0.0 {
                    return Ok(Rayleigh {
                        alpha: 0.0,
                        beta: 0.0,
                    });
                }
                if modes.len() < 2 {
                    return Err(HarmonicError::TooFewModes(modes.len()));
                }
                let w1 = modes[0].omega_squared.max(0.0).sqrt();
                let w2 = modes[1].omega_squared.max(0.0).sqrt();
                Ok(Rayleigh {
                    alpha: 2.0 * zeta * w1 * w2 / (w1 + w2),
                    beta: 2.0 * zeta / (w1 + w2),
                })
            }
        }
    }

    /// The damping ratio ζ(ω) = α/(2ω) + βω/2 this damping gives a mode at ω (rad/s).
    pub fn ratio_at(&self, omega: f64) -> f64 {
        self.alpha / (2.0 * omega) + self.beta * omega / 2.0
    }
}

/// The linear dynamic system about the steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicSystem {
    /// Mass matrix M.
    pub mass: BandMatrix<f64>,
    /// Rayleigh coefficients of C_R.
    pub rayleigh: Rayleigh,
    /// K_std + K_AE (K_AE is not symmetric).
    pub stiffness: BandMatrix<f64>,
    /// C_R + C_AE = α M + β K_std + C_AE.
    pub damping: BandMatrix<f64>,
    /// DOF scales S of the equilibrated solves (1 for translations, 1/L for
    /// rotations, L a mean element length): S K_dyn S has entries of one
    /// magnitude, so the partial pivoting of the LU rarely interchanges rows.
    scale: Vec<f64>,
    scaled: [BandMatrix<f64>; 3],
}

impl DynamicSystem {
    /// Builds the system from M, K_std, K_AE, C_AE and the Rayleigh
    /// coefficients; `length` (m) is the element length that scales the
    /// rotational DOFs.
    pub fn new(
        mass: BandMatrix<f64>,
        k_std: BandMatrix<f64>,
        k_ae: BandMatrix<f64>,
        c_ae: BandMatrix<f64>,
        rayleigh: Rayleigh,
        length: f64,
    ) -> DynamicSystem {
        let mut damping = c_ae;
        damping.add_scaled(&mass, rayleigh.alpha);
        damping.add_scaled(&k_std, rayleigh.beta);
        let mut stiffness = k_std;
        stiffness.add_scaled(&k_ae, 1.0);
        let l = if length > 0.0 { length } else { 1.0 };
        let scale: Vec<f64> = (0..mass.n())
            .map(|i| if i % NODE_DOFS >= 3 { 1.0 / l } else { 1.0 })
            .collect();
        let scaled = [
            stiffness.scaled(&scale),
            damping.scaled(&scale),
            mass.scaled(&scale),
        ];
        DynamicSystem {
            mass,
            rayleigh,
            stiffness,
            damping,
            scale,
            scaled,
        }
    }

    /// The system of a blade model: its mean element length scales the solves.
    pub fn of_model(
        model: &BeamModel,
        mass: BandMatrix<f64>,
        k_std: BandMatrix<f64>,
        k_ae: BandMatrix<f64>,
        c_ae: BandMatrix<f64>,
        rayleigh: Rayleigh,
    ) -> DynamicSystem {
        let els = model.elements();
        let length = els.iter().map(|e| e.length).sum::<f64>() / els.len().max(1) as f64;
        DynamicSystem::new(mass, k_std, k_ae, c_ae, rayleigh, length)
    }

    /// The dynamic stiffness K_dyn(ω) (9) at ω (rad/s).
    pub fn dynamic_stiffness(&self, omega: f64) -> BandMatrix<Complex64> {
        BandMatrix::dynamic(&self.stiffness, &self.damping, &self.mass, omega)
    }

    /// The factorised K_dyn(ω) for repeated solves (the harmonic balance of
    /// the periodic coupling solves each harmonic's block many times).
    pub fn factor(&self, omega: f64) -> Result<FactoredDynamic<'_>, HarmonicError> {
        self.factor_corrected(omega, None)
    }

    /// The DOF scales S of the equilibrated solves.
    pub fn dof_scale(&self) -> &[f64] {
        &self.scale
    }

    /// K_dyn(ω) + ΔK factorised, ΔK a frequency-dependent correction given
    /// already equilibrated (S ΔK S; the unsteady aerodynamics,
    /// [`crate::unsteady::HarmonicCorrection::matrix`]).
    pub fn factor_corrected(
        &self,
        omega: f64,
        correction: Option<&BandMatrix<Complex64>>,
    ) -> Result<FactoredDynamic<'_>, HarmonicError> {
        let [k, c, m] = &self.scaled;
        let mut a = BandMatrix::dynamic(k, c, m, omega);
        if let Some(d) = correction {
            a.add_scaled(d, Complex64::new(1.0, 0.0));
        }
        let lu = a
            .lu()
            .map_err(|source| HarmonicError::Singular { omega, source })?;
        Ok(FactoredDynamic {
            lu,
            scale: &self.scale,
        })
    }

    /// û = K_dyn(ω)⁻¹ F̂ (10), solved as (S K_dyn S)(S⁻¹û) = S F̂.
    pub fn solve(&self, omega: f64, load: &[Complex64]) -> Result<Vec<Complex64>, HarmonicError> {
        let [k, c, m] = &self.scaled;
        let lu = BandMatrix::dynamic(k, c, m, omega)
            .lu()
            .map_err(|source| HarmonicError::Singular { omega, source })?;
        let mut x: Vec<Complex64> = load.iter().zip(&self.scale).map(|(f, s)| f * s).collect();
        lu.solve_in_place(&mut x);
        for (xi, s) in x.iter_mut().zip(&self.scale) {
            *xi *= s;
        }
        Ok(x)
    }

    /// The static response (K_std + K_AE)⁻¹ F̂ (ω = 0), by a real LU.
    pub fn solve_static(&self, load: &[Complex64]) -> Result<Vec<Complex64>, HarmonicError> {
        let lu = self.scaled[0]
            .clone()
            .lu()
            .map_err(|source| HarmonicError::Singular { omega: 0.0, source })?;
        let part = |f: &dyn Fn(&Complex64) -> f64| {
            let mut x: Vec<f64> = load
                .iter()
                .zip(&self.scale)
                .map(|(z, s)| f(z) * s)
                .collect();
            lu.solve_in_place(&mut x);
            x
        };
        let (re, im) = (part(&|z| z.re), part(&|z| z.im));
        Ok(re
            .iter()
            .zip(&im)
            .zip(&self.scale)
            .map(|((a, b), s)| Complex64::new(a * s, b * s))
            .collect())
    }
}

/// K_dyn(ω) factorised (banded complex LU of the equilibrated matrix).
pub struct FactoredDynamic<'a> {
    lu: crate::banded::BandLu<Complex64>,
    scale: &'a [f64],
}

impl FactoredDynamic<'_> {
    /// û = K_dyn(ω)⁻¹ F̂.
    pub fn solve(&self, load: &[Complex64]) -> Vec<Complex64> {
        let mut x: Vec<Complex64> = load.iter().zip(self.scale).map(|(f, s)| f * s).collect();
        self.lu.solve_in_place(&mut x);
        for (xi, s) in x.iter_mut().zip(self.scale) {
            *xi *= s;
        }
        x
    }
}

/// The steady section state at spanwise coordinate `s` (m) of the steady
/// aeroelastic solution: the reference of the linearisation there.
pub fn reference_at(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    s: f64,
) -> SectionReference {
    reference_of(
        case,
        airfoils,
        model,
        &state.structure.u,
        state.aero.lambda0,
        s,
    )
}

/// The section state at `s` (m) for the displacements `u` and the inflow
/// ratio λ₀ (28).
pub(crate) fn reference_of(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    u: &[f64],
    lambda0: f64,
    s: f64,
) -> SectionReference {
    let op = &case.operating;
    let rot = &case.rotor;
    let (_, _, chord, pitch, af) = steady::section_at(case, s, 0.0);
    SectionReference::new(
        &airfoils[af],
        &steady::air_of(case),
        s,
        chord,
        pitch,
        linear_clamped(&case.blade.r, &case.blade.shear_center, s),
        steady::nodal_at(model, u, 3, s),
        steady::flap_slope(case, model, u, s),
        op.omega * s,
        op.v_inf * op.alpha_h.sin() + lambda0 * op.omega * rot.radius,
        (rot.blades, rot.hub_radius, rot.radius),
    )
}

/// The section references at the structural nodes, root to tip.
pub fn node_references(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
) -> Vec<SectionReference> {
    model
        .node_s()
        .iter()
        .map(|&s| reference_at(case, airfoils, model, state, s))
        .collect()
}

/// The section derivatives of the paper's linearisation at each reference
/// (zero where the air speed vanishes, e.g. a root at the rotor centre in hover).
pub fn node_derivatives(references: &[SectionReference], rho: f64) -> Vec<SectionDerivatives> {
    references
        .iter()
        .map(|x| {
            if x.w > 1e-9 && rho > 0.0 {
                aero::paper_derivatives(x, rho)
            } else {
                SectionDerivatives {
                    twist: [0.0; 4],
                    rates: [[0.0; 4]; 3],
                }
            }
        })
        .collect()
}

/// The load derivatives of a node with respect to its six DOFs: row d holds
/// ∂(p_x, p_y, p_z, m_x)/∂u_d (stiffness) or ∂/∂u̇_d (damping).
fn node_sensitivity(d: &SectionDerivatives, damping: bool) -> [[f64; 4]; NODE_DOFS] {
    let mut out = [[0.0; 4]; NODE_DOFS];
    if damping {
        out[1] = d.rates[0];
        out[2] = d.rates[1];
        out[3] = d.rates[2];
    } else {
        out[3] = d.twist;
    }
    out
}

/// Assembles −∂F/∂u (or −∂F/∂u̇) of nodal loads linear between the nodes (43).
fn assemble_aero(
    model: &BeamModel,
    derivatives: &[SectionDerivatives],
    damping: bool,
) -> BandMatrix<f64> {
    let mut k = BandMatrix::zeros(model.dofs(), HALF_BANDWIDTH, HALF_BANDWIDTH);
    for e in 0..model.elements().len() {
        let w = model.load_matrix(e);
        let rows = model.element_dof_indices(e);
        for end in 0..2 {
            let node = e + end;
            let sens = node_sensitivity(&derivatives[node], damping);
            for (dof, dp) in sens.iter().enumerate() {
                let Some(j) = dof_index(node, dof) else {
                    continue;
                };
                if dp.iter().all(|&x| x == 0.0) {
                    continue;
                }
                for (a, ia) in rows.iter().enumerate() {
                    let Some(i) = *ia else { continue };
                    let v: f64 = (0..4).map(|c| w[a][4 * end + c] * dp[c]).sum();
                    k.add(i, j, -v);
                }
            }
        }
    }
    k
}

/// The aerodynamic stiffness K_AE = −∂F/∂u (appendix 7.2, corrected).
pub fn aero_stiffness(model: &BeamModel, derivatives: &[SectionDerivatives]) -> BandMatrix<f64> {
    assemble_aero(model, derivatives, false)
}

/// The aerodynamic damping C_AE = −∂F/∂u̇ (appendix 7.2, corrected).
pub fn aero_damping(model: &BeamModel, derivatives: &[SectionDerivatives]) -> BandMatrix<f64> {
    assemble_aero(model, derivatives, true)
}

/// The wind angle Φ(r, Ψ) (29) at each node's radius, Fourier-analysed (30).
pub fn wind_angle_harmonics(
    inflow: &RotorInflow,
    radii: &[f64],
    harmonics: usize,
    points: usize,
) -> Vec<Harmonics> {
    let fft = HarmonicAnalysis::new(points);
    let grid = azimuth_grid(points);
    let mut samples = vec![0.0; points];
    radii
        .iter()
        .map(|&r| {
            for (x, e) in samples.iter_mut().zip(&grid) {
                let f = inflow.at_trig(r, e.im, e.re);
                // atan of the ratio where U_T > 0 (cheaper than atan2; the
                // same value), atan2 in the reverse-flow region.
                *x = if f.u_t > 0.0 {
                    (f.u_p / f.u_t).atan()
                } else {
                    f.u_p.atan2(f.u_t)
                };
            }
            fft.harmonics(&samples, harmonics)
        })
        .collect()
}

/// e^{jΨ_n} at `points` equally spaced azimuths Ψ_n = 2πn/points.
pub fn azimuth_grid(points: usize) -> Vec<Complex64> {
    (0..points)
        .map(|k| Complex64::from_polar(1.0, std::f64::consts::TAU * k as f64 / points as f64))
        .collect()
}

/// The external load amplitudes (41) of harmonic `order` at every node,
/// (p_x, p_y, p_z, m_x).
pub fn node_excitation(
    references: &[SectionReference],
    wind_angle: &[Harmonics],
    rho: f64,
    order: usize,
    inflow: &RotorInflow,
) -> Vec<[Complex64; 4]> {
    references
        .iter()
        .zip(wind_angle)
        .map(|(x, phi)| {
            if x.w > 1e-9 && rho > 0.0 {
                aero::paper_excitation(
                    x,
                    rho,
                    order,
                    inflow.omega,
                    inflow.v_plane,
                    phi.amplitudes[order - 1],
                )
            } else {
                [Complex64::new(0.0, 0.0); 4]
            }
        })
        .collect()
}

/// Consistent nodal load vector (43) of complex node loads.
pub fn load_vector(model: &BeamModel, node_loads: &[[Complex64; 4]]) -> Vec<Complex64> {
    let mut f = vec![Complex64::new(0.0, 0.0); model.dofs()];
    for e in 0..model.elements().len() {
        let fe = model.element_nodal_loads(e, [node_loads[e], node_loads[e + 1]]);
        for (a, ia) in model.element_dof_indices(e).iter().enumerate() {
            if let Some(i) = *ia {
                f[i] += fe[a];
            }
        }
    }
    f
}

/// The structural response at one node: six DOFs and the internal loads.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeResponse {
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// u_x, u_y, u_z (m), θ_x, θ_y, θ_z (rad), blade frame: mean (steady)
    /// and harmonics.
    pub displacement: [Harmonics; 6],
    /// Internal loads that the inboard part exerts on the outboard part,
    /// [F_x, F_y, F_z, M_x, M_y, M_z] (N, N m), blade frame — axial force,
    /// lag shear, flap shear, torque, flap bending, lag bending; zero at the tip.
    pub internal: [Harmonics; 6],
}

/// A damped aeroelastic mode: an eigenvalue λ of (M, C_R + C_AE, K_std + K_AE).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DampedMode {
    /// 1-based, in ascending frequency.
    pub index: usize,
    /// Undamped natural frequency |λ|/2π, Hz.
    pub frequency_hz: f64,
    /// Damped frequency Im λ / 2π, Hz.
    pub damped_frequency_hz: f64,
    /// Frequency per revolution |λ|/Ω.
    pub per_rev: f64,
    /// Damping ratio ζ = −Re λ / |λ|; negative: unstable.
    pub damping_ratio: f64,
    /// Kind of the structural mode that dominates it.
    pub kind: ModeKind,
}

/// The estimate (45) of the 1P flap deflection at 75 % radius.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// 1P amplitude of DEF₇₅ (44).
    pub def75: f64,
    /// 1P dynamic magnification H(Ω)₇₅ of u_z there.
    pub magnification: f64,
    /// Steady flap deflection u_z,std there, m.
    pub u_z_steady: f64,
    /// DEF₇₅ · H(Ω)₇₅ · u_z,std, m.
    pub u_z: f64,
    /// The 1P amplitude of u_z there from the full harmonic solution, m.
    pub u_z_harmonic: f64,
}

/// The harmonic response of the blade.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicResponse {
    /// Rotor speed Ω, rad/s.
    pub omega: f64,
    /// The harmonic orders i = 1..n.
    pub orders: Vec<usize>,
    /// The damping used.
    pub rayleigh: Rayleigh,
    /// The linear inflow model's gradients and wake skew.
    pub inflow: RotorInflow,
    /// What drives the response: in hover, axial flight or in vacuo there is
    /// no periodic excitation and every amplitude is exactly zero.
    pub excitation: Excitation,
    /// Complex nodal amplitudes û_i (free DOFs), per harmonic.
    pub amplitudes: Vec<Vec<Complex64>>,
    /// Per node, root to tip.
    pub nodes: Vec<NodeResponse>,
    /// The six DOFs at the tip node.
    pub tip: [Harmonics; 6],
    /// The six DOFs at 75 % radius (interpolated with the shape functions).
    pub r75: [Harmonics; 6],
    /// Root loads (the root row of the internal loads).
    pub root: [Harmonics; 6],
    /// Loads of all blades on the hub, fixed frame (harmonics 1..n+1).
    pub hub: HubLoads,
    /// DEF₇₅(t) (44): mean and harmonics.
    pub def75: Harmonics,
    /// The wind angle Φ(r, Ψ) (29) at each node: mean and harmonics, rad.
    pub wind_angle: Vec<Harmonics>,
    /// 1P dynamic magnification |K_dyn(Ω)⁻¹F̂₁| / |K_dyn(0)⁻¹F̂₁| of u_z at 75 % radius.
    pub magnification_1p: f64,
    /// The estimate (45) beside the full result.
    pub estimate: Estimate,
    /// The section references at the nodes.
    pub sections: Vec<SectionReference>,
    /// The external load vectors F̂_i (free DOFs), per harmonic.
    pub loads: Vec<Vec<Complex64>>,
    /// The linear system the amplitudes solve (for transfer functions and
    /// the damped aeroelastic modes).
    pub system: DynamicSystem,
    /// Things the user must know.
    pub warnings: Vec<String>,
    /// The linearisation of the section model used.
    pub linearisation: Linearisation,
    /// The exact linearisation's projected loads and matrices (`None` for
    /// the paper's).
    pub projected: Option<ProjectedAero>,
    /// The mean shift of the response (0P, free DOFs), m and rad: zero in
    /// the paper's method, whose mean is the steady state.
    pub mean_shift: Vec<f64>,
    /// Block Gauss–Seidel sweeps of the periodic coupling (0 without it).
    pub coupling_sweeps: usize,
    /// The unsteady aerodynamics' corrections (`None`: quasi-steady).
    pub unsteady: Option<HarmonicCorrection>,
}

/// Harmonics of one DOF from the steady value and the amplitude vectors.
fn dof_signal(steady: f64, amplitudes: &[Vec<Complex64>], index: Option<usize>) -> Harmonics {
    Harmonics {
        mean: steady,
        amplitudes: amplitudes
            .iter()
            .map(|u| index.map_or(Complex64::new(0.0, 0.0), |i| u[i]))
            .collect(),
    }
}

/// The complex field at s from a complex free-DOF vector (real and
/// imaginary parts interpolated separately; the interpolation is linear).
fn complex_at(model: &BeamModel, u: &[Complex64], s: f64) -> [Complex64; 6] {
    let re: Vec<f64> = u.iter().map(|z| z.re).collect();
    let im: Vec<f64> = u.iter().map(|z| z.im).collect();
    let (a, b) = (model.displacement_at(&re, s), model.displacement_at(&im, s));
    std::array::from_fn(|k| Complex64::new(a[k], b[k]))
}

/// Node loads of the blade's motion û at ω: Δp = ∂p/∂θ_x θ̂_x + jω ∂p/∂u̇ û.
fn motion_loads(
    derivatives: &[SectionDerivatives],
    u: &[Complex64],
    omega: f64,
) -> Vec<[Complex64; 4]> {
    let j = Complex64::new(0.0, omega);
    derivatives
        .iter()
        .enumerate()
        .map(|(node, d)| {
            let at = |dof| dof_index(node, dof).map_or(Complex64::new(0.0, 0.0), |i| u[i]);
            let (uy, uz, tx) = (at(1), at(2), at(3));
            std::array::from_fn(|c| {
                d.twist[c] * tx + j * (d.rates[0][c] * uy + d.rates[1][c] * uz + d.rates[2][c] * tx)
            })
        })
        .collect()
}

/// The force and moment the inboard node exerts on element `e` (the first
/// six of its end forces) in the harmonic motion û at ω under the element's
/// total dynamic aerodynamic end loads `fe` (external plus motion):
/// rows 0..6 of (K_e − ω² M_e + jω (α M_e + β K_e)) û_e − F̂_e.
fn element_inner_forces(
    model: &BeamModel,
    e: usize,
    k: &crate::beam::ElementMatrix,
    rayleigh: Rayleigh,
    omega: f64,
    u: &[Complex64],
    fe: &[Complex64; 12],
) -> [Complex64; 6] {
    let m = model.element_mass(e);
    let map = model.element_dof_indices(e);
    let ue: [Complex64; 12] =
        std::array::from_fn(|a| map[a].map_or(Complex64::new(0.0, 0.0), |i| u[i]));
    let ck = Complex64::new(1.0, omega * rayleigh.beta);
    let cm = Complex64::new(-omega * omega, omega * rayleigh.alpha);
    std::array::from_fn(|a| {
        let (mut ku, mut mu) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        for b in 0..12 {
            ku += ue[b] * k[a][b];
            mu += ue[b] * m[a][b];
        }
        ck * ku + cm * mu - fe[a]
    })
}

/// Element e's consistent end loads of node loads `p` varying linearly
/// between its nodes (43).
fn nodal_element_loads(model: &BeamModel, e: usize, p: [[Complex64; 4]; 2]) -> [Complex64; 12] {
    let w = model.load_matrix(e);
    std::array::from_fn(|a| (0..8).map(|c| p[c / 4][c % 4] * w[a][c]).sum())
}

/// The harmonic response of the blade about its steady aeroelastic state.
///
/// `modes`: the natural modes about that state (for Rayleigh damping from a
/// ratio and the resonance warning; at least two for a damping ratio).
pub fn solve(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    options: HarmonicOptions,
) -> Result<HarmonicResponse, HarmonicError> {
    let amplitudes = response(case, airfoils, model, state, modes, options)?;
    evaluate(case, airfoils, model, state, modes, amplitudes)
}

/// [`solve`] with the tangent stiffness K_std of the state given
/// (`model.stiffness_about(&state.structure)`, e.g. as the natural modes
/// were solved with it: [`crate::modal::natural_modes_and_stiffness_about`]).
pub fn solve_with_stiffness(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    options: HarmonicOptions,
    k_std: BandMatrix<f64>,
) -> Result<HarmonicResponse, HarmonicError> {
    let amplitudes = response_with(
        Balance::Auto,
        case,
        airfoils,
        model,
        state,
        modes,
        options,
        Some(k_std),
    )?;
    evaluate(case, airfoils, model, state, modes, amplitudes)
}

/// The nodal amplitudes of the harmonic response and what they were solved
/// from: the paper's harmonic response analysis proper (section references,
/// K_AE, C_AE, the wind-angle FFT, F̂_i and one solve per harmonic), without
/// the loads and the other results of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Amplitudes {
    /// The section references at the nodes.
    pub sections: Vec<SectionReference>,
    /// Their derivatives (the paper's linearisation).
    pub derivatives: Vec<SectionDerivatives>,
    /// The linear system.
    pub system: DynamicSystem,
    /// The inflow.
    pub inflow: RotorInflow,
    /// What drives the response.
    pub excitation: Excitation,
    /// The wind angle at each node: mean and harmonics, rad.
    pub wind_angle: Vec<Harmonics>,
    /// External node loads (p_x, p_y, p_z, m_x) per harmonic and node.
    pub node_loads: Vec<Vec<[Complex64; 4]>>,
    /// External load vectors F̂_i per harmonic.
    pub loads: Vec<Vec<Complex64>>,
    /// Nodal amplitudes û_i per harmonic (free DOFs).
    pub amplitudes: Vec<Vec<Complex64>>,
    /// Number of azimuth samples used.
    pub points: usize,
    /// The linearisation used.
    pub linearisation: Linearisation,
    /// The exact linearisation's projected loads and matrices (`None` for
    /// the paper's, whose loads are `node_loads` and `derivatives`).
    pub projected: Option<ProjectedAero>,
    /// The mean shift of the response over the revolution (0P, free DOFs;
    /// zero in the paper's method), m and rad.
    pub mean_shift: Vec<f64>,
    /// Block Gauss–Seidel sweeps of the periodic coupling (0 without it).
    pub coupling_sweeps: usize,
    /// The unsteady aerodynamics' corrections (`None`: quasi-steady;
    /// `analysis.unsteady`), already in `loads` and `amplitudes`.
    pub unsteady: Option<HarmonicCorrection>,
}

/// The corrections of `analysis.unsteady` at the node sections (`None` for
/// the quasi-steady model).
fn unsteady_correction(
    case: &Case,
    references: &[SectionReference],
    wind_angle: &[Harmonics],
    inflow: &RotorInflow,
    n: usize,
    excitation: Excitation,
) -> Option<HarmonicCorrection> {
    let model = case.analysis.unsteady;
    (model != Unsteady::QuasiSteady).then(|| {
        let phi: Vec<Vec<Complex64>> = wind_angle.iter().map(|h| h.amplitudes.clone()).collect();
        HarmonicCorrection::new(
            model,
            references,
            &phi,
            case.operating.rho,
            inflow.omega,
            inflow.v_plane,
            n,
            excitation == Excitation::Periodic,
        )
    })
}

/// Solves harmonic i (1-based) at iΩ: K_dyn(iΩ) û = F̂, with the unsteady
/// correction of the dynamic stiffness and of the load (added to `load`)
/// when there is one.
fn solve_harmonic(
    system: &DynamicSystem,
    model: &BeamModel,
    unsteady: Option<&HarmonicCorrection>,
    i: usize,
    omega: f64,
    load: &mut [Complex64],
) -> Result<Vec<Complex64>, HarmonicError> {
    let w = i as f64 * omega;
    match unsteady {
        None => system.solve(w, load),
        Some(c) => {
            for (f, d) in load.iter_mut().zip(c.load_change(model, i)) {
                *f += d;
            }
            let m = c.matrix(model, i, system.dof_scale());
            Ok(system.factor_corrected(w, Some(&m))?.solve(load))
        }
    }
}

/// The harmonic response proper: nodal amplitudes û_i, i = 1..n (10).
pub fn response(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    options: HarmonicOptions,
) -> Result<Amplitudes, HarmonicError> {
    response_with(
        Balance::Auto,
        case,
        airfoils,
        model,
        state,
        modes,
        options,
        None,
    )
}

/// [`response`] with the harmonic balance solved as `balance` says, and
/// K_std given (else assembled).
#[allow(clippy::too_many_arguments)]
fn response_with(
    balance: Balance,
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    options: HarmonicOptions,
    k_std: Option<BandMatrix<f64>>,
) -> Result<Amplitudes, HarmonicError> {
    let k_std = k_std.unwrap_or_else(|| model.stiffness_about(&state.structure));
    let op = &case.operating;
    let rot = &case.rotor;
    let omega = op.omega;
    if omega <= 0.0 {
        return Err(HarmonicError::NotRotating);
    }
    let n = options.harmonics.max(1);
    let points = options.azimuth_points.max(2 * n + 1);
    let rho = op.rho;
    let references = node_references(case, airfoils, model, state);
    let rayleigh = Rayleigh::from_case(case.structure.damping, modes)?;
    if options.linearisation == Linearisation::Exact {
        return exact_response(
            balance, case, airfoils, model, state, references, rayleigh, n, points, options, k_std,
        );
    }
    let derivatives = node_derivatives(&references, rho);
    let system = DynamicSystem::of_model(
        model,
        model.mass(),
        k_std,
        aero_stiffness(model, &derivatives),
        aero_damping(model, &derivatives),
        rayleigh,
    );
    let inflow = RotorInflow::new(
        options.inflow,
        state.aero.lambda0,
        omega,
        rot.radius,
        op.v_inf,
        op.alpha_h,
    );
    let wind_angle = wind_angle_harmonics(&inflow, model.node_s(), n, points);
    let excitation = Excitation::of(&inflow, rho);
    let unsteady = unsteady_correction(case, &references, &wind_angle, &inflow, n, excitation);
    let mut amplitudes = Vec::with_capacity(n);
    let mut loads = Vec::with_capacity(n);
    let mut node_loads = Vec::with_capacity(n);
    for i in 1..=n {
        // Without a periodic excitation the loads are exactly zero (the
        // Fourier analysis of an axisymmetric inflow leaves round-off of
        // 1e-17, whose phases would be noise).
        let p = if excitation == Excitation::Periodic {
            node_excitation(&references, &wind_angle, rho, i, &inflow)
        } else {
            vec![[Complex64::new(0.0, 0.0); 4]; references.len()]
        };
        let mut f = load_vector(model, &p);
        amplitudes.push(solve_harmonic(
            &system,
            model,
            unsteady.as_ref(),
            i,
            omega,
            &mut f,
        )?);
        loads.push(f);
        node_loads.push(p);
    }
    Ok(Amplitudes {
        sections: references,
        derivatives,
        system,
        inflow,
        excitation,
        wind_angle,
        node_loads,
        loads,
        amplitudes,
        points,
        linearisation: Linearisation::Paper,
        projected: None,
        mean_shift: vec![0.0; model.dofs()],
        coupling_sweeps: 0,
        unsteady,
    })
}

/// The harmonic response with the exact linearisation: the excitation and
/// the revolution-mean Jacobian of the full section model at the sections
/// of the steady loads, projected onto the beam ([`ProjectedAero`]); the
/// mean shift (0P) solved with K_std + K_AE.
#[allow(clippy::too_many_arguments)]
fn exact_response(
    balance: Balance,
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    references: Vec<SectionReference>,
    rayleigh: Rayleigh,
    n: usize,
    points: usize,
    options: HarmonicOptions,
    k_std: BandMatrix<f64>,
) -> Result<Amplitudes, HarmonicError> {
    let op = &case.operating;
    let omega = op.omega;
    let inflow = RotorInflow::new(
        options.inflow,
        state.aero.lambda0,
        omega,
        case.rotor.radius,
        op.v_inf,
        op.alpha_h,
    );
    let excitation = Excitation::of(&inflow, op.rho);
    let wind_angle = wind_angle_harmonics(&inflow, model.node_s(), n, points);
    let coupled = options.periodic_coupling && excitation == Excitation::Periodic;
    // The section model's samples over the revolution: enough for the
    // harmonics needed, far fewer than the wind angle's (its cost).
    let samples = options
        .exact_azimuth_points
        .unwrap_or_else(|| exact_samples(n, coupled))
        .max(2 * n + 1);
    // The coupling of harmonics p, q ∈ 0..n needs the Jacobian's harmonics
    // |p − q| ≤ 2n (q < 0 stands for the conjugate of harmonic −q).
    let jacobian_harmonics = if coupled {
        (2 * n).min((samples - 1) / 2)
    } else {
        0
    };
    let projected = ProjectedAero::new(
        case,
        airfoils,
        model,
        state,
        &inflow,
        n,
        jacobian_harmonics,
        samples,
    );
    let (k_ae, c_ae) = projected.mean_matrices(model);
    let system = DynamicSystem::of_model(model, model.mass(), k_std, k_ae, c_ae, rayleigh);
    let unsteady =
        unsteady_correction(case, &references, &wind_angle, &inflow, n, excitation).map(|mut c| {
            c.elements = Some(project_unsteady(
                case,
                airfoils,
                model,
                state,
                &inflow,
                &projected.radii,
                n,
                points,
                excitation,
            ));
            c
        });
    let mut loads: Vec<Vec<Complex64>> = (1..=n).map(|i| projected.load_vector(model, i)).collect();
    let mut amplitudes = loads
        .iter_mut()
        .enumerate()
        .map(|(h, f)| solve_harmonic(&system, model, unsteady.as_ref(), h + 1, omega, f))
        .collect::<Result<Vec<_>, _>>()?;
    let mean_load = projected.load_vector(model, 0);
    let mut mean_shift: Vec<f64> = system
        .solve_static(&mean_load)?
        .iter()
        .map(|z| z.re)
        .collect();
    let mut coupling_sweeps = 0;
    if coupled {
        let mut all: Vec<Vec<Complex64>> = Vec::with_capacity(n + 1);
        all.push(mean_shift.iter().map(|&x| Complex64::new(x, 0.0)).collect());
        all.append(&mut amplitudes);
        let mut external = vec![mean_load];
        external.extend(loads.iter().cloned());
        coupling_sweeps = harmonic_balance(
            &system,
            &projected,
            model,
            &external,
            &mut all,
            omega,
            unsteady.as_ref(),
            balance,
        )?;
        amplitudes = all.split_off(1);
        mean_shift = all[0].iter().map(|z| z.re).collect();
    }
    Ok(Amplitudes {
        sections: references,
        derivatives: Vec::new(),
        system,
        inflow,
        excitation,
        wind_angle,
        node_loads: Vec::new(),
        loads,
        amplitudes,
        points,
        linearisation: Linearisation::Exact,
        projected: Some(projected),
        mean_shift,
        coupling_sweeps,
        unsteady,
    })
}

/// How the harmonic balance is solved: block Gauss–Seidel with the Krylov
/// method as the fallback, or the Krylov method alone (to check one
/// against the other).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Balance {
    Auto,
    #[cfg_attr(not(test), allow(dead_code))]
    Krylov,
}

/// Restart length of the Krylov fallback (GMRES(m)).
const KRYLOV_RESTART: usize = 30;

/// Largest number of operator applications of the Krylov fallback.
const KRYLOV_ITERATIONS: usize = 300;

/// The harmonic balance of the periodic coupling (docs/harmonic.md): for
/// p = 0..n, K_dyn(pΩ) Û_p = F̂_p − s_p Σ_{q≠p} (K_{p−q} + jqΩ C_{p−q}) U_q
/// (two-sided coefficients, U_−q = conj U_q, s_0 = 1, s_p = 2; with an
/// unsteady model also the circulation lag of the coupling terms), by block
/// Gauss–Seidel sweeps over p with the per-harmonic LU factorisations
/// computed once, from the uncoupled solution `u` (harmonics 0..=n, updated
/// in place). Converged when a sweep changes no amplitude by more than
/// [`COUPLING_TOLERANCE`] of the largest. Where the sweeps do not converge
/// (a change that grows three sweeps in a row, or [`COUPLING_SWEEPS`]
/// sweeps), the same system preconditioned by the diagonal blocks,
/// U + D⁻¹ G(U) = D⁻¹ F, is solved by restarted GMRES from the uncoupled
/// solution, converged at a residual of [`COUPLING_TOLERANCE`] of the
/// right-hand side's. Returns the operator applications done (sweeps, then
/// GMRES iterations).
#[allow(clippy::too_many_arguments)]
fn harmonic_balance(
    system: &DynamicSystem,
    projected: &ProjectedAero,
    model: &BeamModel,
    external: &[Vec<Complex64>],
    u: &mut [Vec<Complex64>],
    omega: f64,
    unsteady: Option<&HarmonicCorrection>,
    balance: Balance,
) -> Result<usize, HarmonicError> {
    let n = u.len() - 1;
    let factors = (0..=n)
        .map(|p| {
            let correction = unsteady
                .filter(|_| p > 0)
                .map(|c| c.matrix(model, p, system.dof_scale()));
            system.factor_corrected(p as f64 * omega, correction.as_ref())
        })
        .collect::<Result<Vec<_>, _>>()?;
    let sweeps = match balance {
        Balance::Auto => match gauss_seidel(&factors, projected, model, external, u, omega) {
            Ok(sweeps) => return Ok(sweeps),
            Err(sweeps) => sweeps,
        },
        Balance::Krylov => 0,
    };
    let iterations = krylov(&factors, projected, model, external, u, omega)?;
    Ok(sweeps + iterations)
}

/// The motion of the response `u` (harmonics 0..=n) at every element's
/// quadrature points, with its angle harmonics.
fn all_motion(
    projected: &ProjectedAero,
    model: &BeamModel,
    u: &[Vec<Complex64>],
    omega: f64,
) -> Vec<CoupledMotion> {
    (0..projected.stiffness.len())
        .map(|e| projected.coupled_motion(model, e, u, omega))
        .collect()
}

/// The block Gauss–Seidel sweeps of [`harmonic_balance`]: `Ok(sweeps)`
/// when converged, `Err(sweeps)` when they diverge or run out.
fn gauss_seidel(
    factors: &[FactoredDynamic<'_>],
    projected: &ProjectedAero,
    model: &BeamModel,
    external: &[Vec<Complex64>],
    u: &mut [Vec<Complex64>],
    omega: f64,
) -> Result<usize, usize> {
    let n = u.len() - 1;
    let norm = |v: &[Complex64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    // The motion of each harmonic at the quadrature points, renewed with
    // the harmonic.
    let mut motion = all_motion(projected, model, u, omega);
    let (mut last, mut growing) = (f64::INFINITY, 0);
    for sweep in 1..=COUPLING_SWEEPS {
        let mut largest_change = 0.0f64;
        for p in 0..=n {
            let coupling = projected.coupling(model, p, &motion);
            let rhs: Vec<Complex64> = external[p]
                .iter()
                .zip(&coupling)
                .map(|(f, g)| f - g)
                .collect();
            let mut next = factors[p].solve(&rhs);
            if p == 0 {
                // The mean is real (the coupling of q and −q is a sum of
                // conjugates).
                next.iter_mut().for_each(|z| z.im = 0.0);
            }
            let d: f64 = next
                .iter()
                .zip(&u[p])
                .map(|(a, b)| (a - b).norm_sqr())
                .sum::<f64>()
                .sqrt();
            largest_change = largest_change.max(d);
            u[p] = next;
            for (e, m) in motion.iter_mut().enumerate() {
                m.set(
                    projected,
                    e,
                    p,
                    projected.element_motion(model, e, p, &u[p], omega),
                );
            }
        }
        let largest = u.iter().map(|v| norm(v)).fold(0.0f64, f64::max);
        let change = if largest > 0.0 {
            largest_change / largest
        } else {
            0.0
        };
        if change <= COUPLING_TOLERANCE {
            return Ok(sweep);
        }
        growing = if change > last { growing + 1 } else { 0 };
        if growing >= 3 || !change.is_finite() {
            return Err(sweep);
        }
        last = change;
    }
    Err(COUPLING_SWEEPS)
}

/// GMRES(m) (Saad & Schultz, SIAM J. Sci. Stat. Comput. 7, 1986) on the
/// harmonic balance preconditioned by its diagonal blocks, U + D⁻¹ G(U) =
/// D⁻¹ F, from the uncoupled solution D⁻¹ F; the result in `u`. The
/// coupling G is only real-linear (U_−q = conj U_q), so the unknowns are
/// the real and imaginary parts. Returns the iterations (operator
/// applications).
fn krylov(
    factors: &[FactoredDynamic<'_>],
    projected: &ProjectedAero,
    model: &BeamModel,
    external: &[Vec<Complex64>],
    u: &mut [Vec<Complex64>],
    omega: f64,
) -> Result<usize, HarmonicError> {
    let n = u.len() - 1;
    let dofs = u[0].len();
    let flatten = |v: &[Vec<Complex64>]| -> Vec<f64> {
        v.iter()
            .flat_map(|h| h.iter().flat_map(|z| [z.re, z.im]))
            .collect()
    };
    let unflatten = |x: &[f64]| -> Vec<Vec<Complex64>> {
        x.chunks(2 * dofs)
            .map(|h| h.chunks(2).map(|z| Complex64::new(z[0], z[1])).collect())
            .collect()
    };
    let apply = |x: &[f64]| -> Vec<f64> {
        let v = unflatten(x);
        let motion = all_motion(projected, model, &v, omega);
        let out: Vec<Vec<Complex64>> = (0..=n)
            .map(|p| {
                let g = factors[p].solve(&projected.coupling(model, p, &motion));
                v[p].iter().zip(&g).map(|(a, b)| a + b).collect()
            })
            .collect();
        flatten(&out)
    };
    let uncoupled: Vec<Vec<Complex64>> = factors
        .iter()
        .zip(external)
        .map(|(f, load)| f.solve(load))
        .collect();
    let b = flatten(&uncoupled);
    let mut x = b.clone();
    let dot = |a: &[f64], c: &[f64]| a.iter().zip(c).map(|(p, q)| p * q).sum::<f64>();
    let b_norm = dot(&b, &b).sqrt();
    if b_norm == 0.0 {
        return Ok(0);
    }
    let target = COUPLING_TOLERANCE * b_norm;
    let mut iterations = 0;
    let mut residual;
    loop {
        let ax = apply(&x);
        iterations += 1;
        let r: Vec<f64> = b.iter().zip(&ax).map(|(p, q)| p - q).collect();
        let beta = dot(&r, &r).sqrt();
        residual = beta;
        if beta <= target || iterations >= KRYLOV_ITERATIONS {
            break;
        }
        let m = KRYLOV_RESTART;
        let mut v: Vec<Vec<f64>> = vec![r.iter().map(|a| a / beta).collect()];
        let mut h = vec![vec![0.0; m]; m + 1];
        let (mut cs, mut sn) = (vec![0.0; m], vec![0.0; m]);
        let mut g = vec![0.0; m + 1];
        g[0] = beta;
        let mut k = 0;
        while k < m && iterations < KRYLOV_ITERATIONS {
            let mut w = apply(&v[k]);
            iterations += 1;
            // Modified Gram–Schmidt.
            for (i, vi) in v.iter().enumerate() {
                let hik = dot(&w, vi);
                h[i][k] = hik;
                w.iter_mut().zip(vi).for_each(|(a, c)| *a -= hik * c);
            }
            let wn = dot(&w, &w).sqrt();
            h[k + 1][k] = wn;
            // The previous rotations on the new column, then its own.
            for i in 0..k {
                let t = cs[i] * h[i][k] + sn[i] * h[i + 1][k];
                h[i + 1][k] = -sn[i] * h[i][k] + cs[i] * h[i + 1][k];
                h[i][k] = t;
            }
            let d = h[k][k].hypot(h[k + 1][k]);
            (cs[k], sn[k]) = if d > 0.0 {
                (h[k][k] / d, h[k + 1][k] / d)
            } else {
                (1.0, 0.0)
            };
            h[k][k] = d;
            h[k + 1][k] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            k += 1;
            residual = g[k].abs();
            if residual <= target || wn == 0.0 {
                break;
            }
            v.push(w.iter().map(|a| a / wn).collect());
        }
        // x += V y with H y = g (upper triangular, k × k).
        let mut y = vec![0.0; k];
        for i in (0..k).rev() {
            let s: f64 = (i + 1..k).map(|j| h[i][j] * y[j]).sum();
            y[i] = (g[i] - s) / h[i][i];
        }
        for (yi, vi) in y.iter().zip(&v) {
            x.iter_mut().zip(vi).for_each(|(a, c)| *a += yi * c);
        }
        if !x.iter().all(|a| a.is_finite()) {
            break;
        }
    }
    if residual > target || !x.iter().all(|a| a.is_finite()) {
        return Err(HarmonicError::CouplingNotConverged {
            harmonics: n,
            sweeps: iterations,
            change: residual / b_norm,
            tolerance: COUPLING_TOLERANCE,
        });
    }
    let mut solution = unflatten(&x);
    // The mean is real.
    solution[0].iter_mut().for_each(|z| z.im = 0.0);
    for (a, b) in u.iter_mut().zip(solution) {
        *a = b;
    }
    Ok(iterations)
}

/// The results of [`solve`] from the amplitudes of [`response`]: response
/// over the revolution, internal, root and hub loads, DEF₇₅, magnification,
/// the estimate (45) and the warnings.
pub fn evaluate(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    modes: &[Mode],
    solved: Amplitudes,
) -> Result<HarmonicResponse, HarmonicError> {
    let Amplitudes {
        sections: references,
        derivatives,
        system,
        inflow,
        excitation,
        wind_angle,
        node_loads,
        loads,
        amplitudes,
        points,
        linearisation,
        projected,
        mean_shift,
        coupling_sweeps,
        unsteady,
    } = solved;
    let rot = &case.rotor;
    let omega = case.operating.omega;
    let n = amplitudes.len();
    let rayleigh = system.rayleigh;
    // Internal loads: element end forces per harmonic.
    let elements = model.elements().len();
    let k_elements: Vec<_> = (0..elements)
        .map(|e| model.element_stiffness_about(e, omega, &state.structure.stress))
        .collect();
    let mut internal_amp = vec![vec![[Complex64::new(0.0, 0.0); 6]; n]; elements + 1];
    let mut internal_mean = vec![[0.0; 6]; elements + 1];
    if let Some(p) = &projected {
        // The response as harmonics 0..=n, the mean shift first.
        let mut all: Vec<Vec<Complex64>> = Vec::with_capacity(n + 1);
        all.push(mean_shift.iter().map(|&x| Complex64::new(x, 0.0)).collect());
        all.extend(amplitudes.iter().cloned());
        for (e, k) in k_elements.iter().enumerate() {
            let motion = p.response_motion(model, e, &all, omega);
            for (h, u) in all.iter().enumerate() {
                let w = h as f64 * omega;
                let mut fe = p.element_loads_with(model, e, h, &all, motion.as_ref(), omega);
                if let (Some(c), true) = (&unsteady, h > 0) {
                    // Projected from the sections like the rest (exact).
                    let de = c.element_loads(model, e, h, u);
                    fe.iter_mut().zip(de).for_each(|(a, b)| *a += b);
                }
                let f = element_inner_forces(model, e, k, rayleigh, w, u, &fe);
                if h == 0 {
                    internal_mean[e] = f.map(|z| z.re);
                } else {
                    internal_amp[e][h - 1] = f;
                }
            }
        }
    } else {
        for (h, (u, p_ext)) in amplitudes.iter().zip(&node_loads).enumerate() {
            let w = (h + 1) as f64 * omega;
            let p_motion = motion_loads(&derivatives, u, w);
            let mut total: Vec<[Complex64; 4]> = p_ext
                .iter()
                .zip(&p_motion)
                .map(|(a, b)| std::array::from_fn(|c| a[c] + b[c]))
                .collect();
            if let Some(c) = &unsteady {
                for (t, d) in total.iter_mut().zip(c.node_loads(h + 1, u)) {
                    t.iter_mut().zip(d).for_each(|(a, b)| *a += b);
                }
            }
            for (e, k) in k_elements.iter().enumerate() {
                let fe = nodal_element_loads(model, e, [total[e], total[e + 1]]);
                internal_amp[e][h] = element_inner_forces(model, e, k, rayleigh, w, u, &fe);
            }
        }
    }
    let u_mean: Vec<f64> = state
        .structure
        .u
        .iter()
        .zip(&mean_shift)
        .map(|(a, b)| a + b)
        .collect();
    let u_std = &u_mean;
    let nodes: Vec<NodeResponse> = (0..=elements)
        .map(|j| NodeResponse {
            s: model.node_s()[j],
            displacement: std::array::from_fn(|d| {
                let index = dof_index(j, d);
                dof_signal(index.map_or(0.0, |i| u_std[i]), &amplitudes, index)
            }),
            internal: std::array::from_fn(|c| Harmonics {
                mean: state.nodes.get(j).map_or(0.0, |x| x.internal[c]) + internal_mean[j][c],
                amplitudes: internal_amp[j].iter().map(|f| f[c]).collect(),
            }),
        })
        .collect();
    let tip = nodes[elements].displacement.clone();
    let root = nodes[0].internal.clone();
    let s75 = 0.75 * rot.radius;
    let r75_steady = model.displacement_at(u_std, s75);
    let r75_amp: Vec<[Complex64; 6]> = amplitudes
        .iter()
        .map(|u| complex_at(model, u, s75))
        .collect();
    let r75: [Harmonics; 6] = std::array::from_fn(|d| Harmonics {
        mean: r75_steady[d],
        amplitudes: r75_amp.iter().map(|a| a[d]).collect(),
    });
    let root_position = model.nodes()[0];
    let hub = loads::hub_loads(
        &root,
        root_position,
        rot.blades,
        n + 1,
        points.max(8 * (n + 1)),
    );

    // DEF₇₅ (44) with the steady section state at 75 % radius (zero without
    // a periodic excitation: in vacuo there are no loads to relate it to).
    let x75 = reference_at(case, airfoils, model, state, s75);
    let def75 = if excitation != Excitation::Periodic {
        Harmonics {
            mean: 0.0,
            amplitudes: vec![Complex64::new(0.0, 0.0); n],
        }
    } else {
        let fft = HarmonicAnalysis::new(points);
        let samples: Vec<f64> = azimuth_grid(points)
            .iter()
            .map(|e| {
                let f = inflow.at_trig(s75, e.im, e.re);
                let w = x75.w + (f.u_t - x75.u_t);
                let cl = x75.cl + x75.cl_alpha * (x75.phi - f.u_p.atan2(f.u_t));
                if x75.cl != 0.0 {
                    (w / x75.w).powi(2) * cl / x75.cl - 1.0
                } else {
                    0.0
                }
            })
            .collect();
        fft.harmonics(&samples, n)
    };

    // 1P dynamic magnification of u_z at 75 % radius against the static
    // response to the same load, K_dyn(0) = K_std + K_AE.
    let static_1p = system.solve_static(&loads[0])?;
    let u75 = |u: &[Complex64]| complex_at(model, u, s75)[2].norm();
    let static_75 = u75(&static_1p);
    let magnification_1p = if static_75 > 0.0 {
        u75(&amplitudes[0]) / static_75
    } else {
        1.0
    };
    let def1 = def75.amplitudes.first().map_or(0.0, |a| a.norm());
    let estimate = Estimate {
        def75: def1,
        magnification: magnification_1p,
        u_z_steady: r75_steady[2],
        u_z: def1 * magnification_1p * r75_steady[2].abs(),
        u_z_harmonic: r75[2].amplitudes[0].norm(),
    };

    let warnings = applicability(
        case,
        airfoils,
        &references,
        &nodes,
        &wind_angle,
        &inflow,
        modes,
        omega,
        n,
    );
    Ok(HarmonicResponse {
        omega,
        orders: (1..=n).collect(),
        rayleigh,
        inflow,
        excitation,
        amplitudes,
        nodes,
        tip,
        r75,
        root,
        hub,
        def75,
        wind_angle,
        magnification_1p,
        estimate,
        sections: references,
        loads,
        system,
        warnings,
        linearisation,
        projected,
        mean_shift,
        coupling_sweeps,
        unsteady,
    })
}

/// Where the harmonic result should not be trusted (docs/harmonic.md).
#[allow(clippy::too_many_arguments)]
fn applicability(
    case: &Case,
    airfoils: &[AirfoilModel],
    references: &[SectionReference],
    nodes: &[NodeResponse],
    wind_angle: &[Harmonics],
    inflow: &RotorInflow,
    modes: &[Mode],
    omega: f64,
    n: usize,
) -> Vec<String> {
    let grid = &azimuth_grid(72);
    let mut warnings = Vec::new();
    let op = &case.operating;
    if op.rho == 0.0 {
        warnings.push("rho = 0: in vacuo, no aerodynamic excitation, the response is zero".into());
    }
    let mu = inflow.v_plane / (omega * case.rotor.radius);
    if mu > 0.3 {
        warnings.push(format!(
            "advance ratio μ = {mu:.3} > 0.3: beyond the method's range of application \
             (paper §4, \"Applicability and Constraints\")"
        ));
    }
    // The angle of attack over a revolution against the polar's linear range:
    // the lift of the polar at the extreme angles against the linear model's.
    let mut outside: Vec<(f64, f64)> = Vec::new();
    if op.rho > 0.0 {
        for ((x, node), phi) in references.iter().zip(nodes).zip(wind_angle) {
            if x.w <= 1e-9 || x.loss < 0.05 {
                continue;
            }
            let (_, _, _, _, af) = steady::section_at(case, x.r, 0.0);
            // Δα over the revolution as one periodic signal: the dynamic
            // twist, the plunge and pitch rates (18), −ΔΦ with its rate, and
            // the coning term (the same terms as the excitation).
            let k = x.pitch_rate_arm() / x.w;
            let (sp, cp) = x.phi.sin_cos();
            let jw = |i: usize| Complex64::new(0.0, (i + 1) as f64 * omega);
            let d = &node.displacement;
            let delta = Harmonics {
                mean: x.phi - phi.mean,
                amplitudes: (0..phi.amplitudes.len())
                    .map(|i| {
                        let rate = |c: usize| d[c].amplitudes[i] * jw(i);
                        let mut a =
                            d[3].amplitudes[i] + (rate(1) * sp - rate(2) * cp) / x.w + rate(3) * k
                                - phi.amplitudes[i] * (Complex64::new(1.0, 0.0) + jw(i) * k);
                        if i == 0 {
                            a -= cp * x.flap_slope * inflow.v_plane / x.w;
                        }
                        a
                    })
                    .collect(),
            };
            let s = delta.samples_with(grid);
            let lo = x.alpha + s.iter().fold(f64::INFINITY, |m, &v| m.min(v));
            let hi = x.alpha + s.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
            let mut worst: Option<(f64, f64)> = None;
            for a in [lo, hi] {
                let c = airfoils[af].coefficients(a, x.reynolds, x.mach);
                let linear = x.cl + x.cl_alpha * (a - x.alpha);
                let dev = (c.cl - linear).abs();
                if (c.post_stall || dev > 0.1 * x.cl.abs().max(0.2))
                    && worst.is_none_or(|(_, d)| dev > d)
                {
                    worst = Some((a, dev));
                }
            }
            if let Some((a, _)) = worst {
                outside.push((x.r, a));
            }
        }
    }
    if let (Some(first), Some(last)) = (outside.first(), outside.last()) {
        let worst = outside
            .iter()
            .map(|x| x.1)
            .fold(0.0f64, |m, a| if a.abs() > m.abs() { a } else { m });
        warnings.push(format!(
            "angle of attack leaves the linear range of the polar during the revolution at {} \
             nodes (r = {:.3} .. {:.3} m; extreme α = {:.1}°): the linearised lift overstates \
             or understates the loads there",
            outside.len(),
            first.0,
            last.0,
            worst.to_degrees()
        ));
    }
    for m in modes {
        let w = m.omega_squared.max(0.0).sqrt();
        for i in 1..=n {
            let x = i as f64 * omega;
            if w > 0.0 && ((x - w) / w).abs() < 0.05 {
                warnings.push(format!(
                    "harmonic {i}P ({:.2} Hz) lies within 5 % of natural mode {} ({}, {:.2} Hz): \
                     near resonance the result depends strongly on the damping",
                    x / std::f64::consts::TAU,
                    m.index,
                    m.kind,
                    m.frequency_hz
                ));
            }
        }
    }
    warnings
}

/// The transfer function (10) of one response quantity over ω: for the load
/// pattern `load` (e.g. F̂₁), `probe(K_dyn(ω)⁻¹ F̂)` at each ω (rad/s).
pub fn transfer(
    system: &DynamicSystem,
    load: &[Complex64],
    omegas: &[f64],
    probe: &dyn Fn(&[Complex64]) -> Complex64,
) -> Result<Vec<Complex64>, HarmonicError> {
    omegas
        .iter()
        .map(|&w| system.solve(w, load).map(|u| probe(&u)))
        .collect()
}

/// The probe of u_z (or any DOF `dof`) at spanwise coordinate `s`.
pub fn displacement_probe(
    model: &BeamModel,
    s: f64,
    dof: usize,
) -> impl Fn(&[Complex64]) -> Complex64 + '_ {
    move |u| complex_at(model, u, s)[dof]
}

/// The damped aeroelastic modes: the eigenvalues of (M, C, K) of `system`
/// reduced to the structural modes `modes` (mass-normalised shapes Φ):
/// M_r q̈ + C_r q̇ + K_r q = 0 with M_r = ΦᵀMΦ, C_r = ΦᵀCΦ, K_r = ΦᵀKΦ, as
/// the first-order system [q̇; q̈] = [0 I; −M_r⁻¹K_r −M_r⁻¹C_r] [q; q̇].
/// Each oscillatory pair is reported once; a real positive eigenvalue (static
/// divergence) is reported with frequency 0 and ζ = −1.
pub fn aeroelastic_modes(
    system: &DynamicSystem,
    modes: &[Mode],
    omega: f64,
) -> Result<Vec<DampedMode>, HarmonicError> {
    aeroelastic_modes_and_pairs(system, modes, omega).map(|r| r.0)
}

/// An eigenvalue of the first-order system with the displacement part of
/// its eigenvector (modal coordinates).
pub(crate) type Eigenpair = (Complex64, Vec<Complex64>);

/// [`aeroelastic_modes`] with the eigenpairs of its first-order system that
/// the reported modes come from (for continuing the modes to unsteady
/// aerodynamics without solving it again): each oscillatory root with its
/// conjugate, each real positive (divergent) root.
///
/// The eigenvalues of the 2m × 2m first-order matrix come from the Francis
/// QR iteration without vectors, and the displacement part x of each
/// reported root's eigenvector [x; λx] from inverse iteration on the
/// quadratic (λ² I + λ M_r⁻¹C_r + M_r⁻¹K_r) x = 0
/// ([`crate::small_eigen`]): the same eigenpairs as the dense eigensolution
/// (to its round-off), which remains the fallback where those kernels
/// cannot certify theirs.
pub(crate) fn aeroelastic_modes_and_pairs(
    system: &DynamicSystem,
    modes: &[Mode],
    omega: f64,
) -> Result<(Vec<DampedMode>, Vec<Eigenpair>), HarmonicError> {
    use faer::Mat;
    use faer::linalg::solvers::Solve;
    let m = modes.len();
    if m == 0 {
        return Ok((Vec::new(), Vec::new()));
    }
    let project = |a: &BandMatrix<f64>| -> Mat<f64> {
        let av: Vec<Vec<f64>> = modes.iter().map(|x| a.mul_vec(&x.shape)).collect();
        // The packed four-way dot product (an iterator sum is one serial
        // chain of adds: most of this function's instructions).
        Mat::from_fn(m, m, |i, j| crate::banded::dot(&modes[i].shape, &av[j]))
    };
    let (mr, cr, kr) = (
        project(&system.mass),
        project(&system.damping),
        project(&system.stiffness),
    );
    let lu = mr.partial_piv_lu();
    let minv_k = lu.solve(&kr);
    let minv_c = lu.solve(&cr);
    let a = Mat::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
        (true, true) => 0.0,
        (true, false) => f64::from(i == j - m),
        (false, true) => -minv_k[(i - m, j)],
        (false, false) => -minv_c[(i - m, j - m)],
    });
    let reported = |l: Complex64| {
        let size = l.norm();
        let oscillatory = l.im > 1e-9 * size.max(1.0);
        let divergent = l.im.abs() <= 1e-9 * size.max(1.0) && l.re > 0.0;
        (oscillatory, divergent)
    };
    let pairs = reported_pairs(&a, &minv_c, &minv_k, m, &reported)
        .map(Ok)
        .unwrap_or_else(|| {
            let eig = a.eigen().map_err(|_| HarmonicError::Eigen)?;
            let (s, u) = (eig.S(), eig.U());
            Ok((0..2 * m)
                .map(|k| {
                    let v = (0..m)
                        .map(|i| Complex64::new(u[(i, k)].re, u[(i, k)].im))
                        .collect();
                    (Complex64::new(s[k].re, s[k].im), v)
                })
                .collect::<Vec<Eigenpair>>())
        })?;
    let mut out = Vec::new();
    for (lambda, u) in &pairs {
        let lambda = *lambda;
        let size = lambda.norm();
        let (oscillatory, divergent) = reported(lambda);
        if !(oscillatory || divergent) {
            continue;
        }
        // The dominant structural mode in the eigenvector's displacement part.
        let dominant = (0..m)
            .max_by(|&a, &b| {
                let na = u[a].norm() * modes[a].omega_squared.abs().sqrt().max(1.0);
                let nb = u[b].norm() * modes[b].omega_squared.abs().sqrt().max(1.0);
                na.total_cmp(&nb)
            })
            .unwrap_or(0);
        out.push(DampedMode {
            index: 0,
            frequency_hz: if oscillatory {
                size / std::f64::consts::TAU
            } else {
                0.0
            },
            damped_frequency_hz: lambda.im.max(0.0) / std::f64::consts::TAU,
            per_rev: if omega > 0.0 && oscillatory {
                size / omega
            } else {
                0.0
            },
            damping_ratio: if oscillatory { -lambda.re / size } else { -1.0 },
            kind: modes[dominant].kind,
        });
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (i, x) in out.iter_mut().enumerate() {
        x.index = i + 1;
    }
    Ok((out, pairs))
}

/// The reported roots of the first-order matrix `a` = [0 I; −K −C] (K, C
/// = `minv_k`, `minv_c`, m × m) with the displacement parts of their
/// eigenvectors, each oscillatory root followed by its conjugate; `None`
/// where the QR iteration or an inverse iteration fails.
fn reported_pairs(
    a: &faer::Mat<f64>,
    minv_c: &faer::Mat<f64>,
    minv_k: &faer::Mat<f64>,
    m: usize,
    reported: &dyn Fn(Complex64) -> (bool, bool),
) -> Option<Vec<Eigenpair>> {
    let n = 2 * m;
    let mut dense: Vec<f64> = (0..n * n).map(|ij| a[(ij / n, ij % n)]).collect();
    let values = crate::small_eigen::real_eigenvalues(&mut dense, n)?;
    let c: Vec<f64> = (0..m * m).map(|ij| minv_c[(ij / m, ij % m)]).collect();
    let k: Vec<f64> = (0..m * m).map(|ij| minv_k[(ij / m, ij % m)]).collect();
    let wanted: Vec<Complex64> = values
        .into_iter()
        .filter(|&l| {
            let (oscillatory, divergent) = reported(l);
            oscillatory || divergent
        })
        .collect();
    let mut pairs: Vec<Eigenpair> = Vec::with_capacity(2 * wanted.len());
    let mut found: Vec<(Complex64, Vec<Complex64>)> = Vec::with_capacity(wanted.len());
    for &l in &wanted {
        // A multiple root: its earlier copies' vectors, for independent ones.
        let cluster: Vec<&[Complex64]> = found
            .iter()
            .filter(|(z, _)| (z - l).norm() <= 1e-8 * l.norm())
            .map(|(_, v)| v.as_slice())
            .collect();
        let x = crate::small_eigen::quadratic_null_vector(&c, &k, m, l, &cluster)?;
        found.push((l, x));
    }
    for (l, x) in found {
        if l.im != 0.0 {
            let conj: Vec<Complex64> = x.iter().map(|z| z.conj()).collect();
            pairs.push((l, x));
            pairs.push((l.conj(), conj));
        } else {
            pairs.push((l, x));
        }
    }
    Some(pairs)
}

/// A profile over the radius through section values: an Akima spline (as
/// the steady loads), linear where the values cannot be splined.
#[derive(Debug, Clone, PartialEq)]
struct Profile {
    spline: Option<Akima>,
    values: Vec<f64>,
}

impl Profile {
    fn new(radii: &[f64], values: Vec<f64>) -> Profile {
        Profile {
            spline: Akima::new(radii, &values),
            values,
        }
    }

    /// The value at `s` with its `basis` ([`HermitePoint::at`]: every
    /// profile has the knots `radii`, so one search and one basis serve all
    /// of them) — [`Akima::eval`]'s value, the same arithmetic.
    fn at(&self, radii: &[f64], basis: &HermitePoint, s: f64) -> f64 {
        match &self.spline {
            Some(a) => a.value_at(basis),
            None => linear_clamped(radii, &self.values, s),
        }
    }
}

/// The change of the dynamic aerodynamic loads from the quasi-steady model to
/// `analysis.unsteady` ([`crate::unsteady::node_operator`] and
/// [`crate::unsteady::node_excitation_change`] at each section of the steady
/// loads, `radii`), projected onto the beam as [`ProjectedAero`] projects the
/// exact linearisation's: Akima splines over the radius through the
/// sections' values, consistent element matrices −∫ Nᵀ (∂Δp/∂u) N ds and
/// loads ∫ Nᵀ Δp ds by 5-point Gauss quadrature — so that the unsteady part
/// of the dynamic loads converges with the mesh as fast as the rest
/// (docs/harmonic.md, "Defaults"). `elements[i − 1][e]`.
#[allow(clippy::too_many_arguments)]
pub fn project_unsteady(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    state: &SteadyElastic,
    inflow: &RotorInflow,
    radii: &[f64],
    n: usize,
    points: usize,
    excitation: Excitation,
) -> Vec<Vec<crate::unsteady::ElementCorrection>> {
    use crate::unsteady::{ElementCorrection, node_excitation_change, node_operator};
    let rho = case.operating.rho;
    let model_u = case.analysis.unsteady;
    let sections: Vec<SectionReference> = radii
        .iter()
        .map(|&s| {
            reference_of(
                case,
                airfoils,
                model,
                &state.structure.u,
                state.aero.lambda0,
                s,
            )
        })
        .collect();
    let periodic = excitation == Excitation::Periodic;
    let wind = if periodic {
        wind_angle_harmonics(inflow, radii, n, points)
    } else {
        Vec::new()
    };
    let zero = Complex64::new(0.0, 0.0);
    let complex_profile = |values: &[Complex64]| {
        (
            Profile::new(radii, values.iter().map(|z| z.re).collect()),
            Profile::new(radii, values.iter().map(|z| z.im).collect()),
        )
    };
    let eval = |p: &(Profile, Profile), b: &HermitePoint, s: f64| {
        Complex64::new(p.0.at(radii, b, s), p.1.at(radii, b, s))
    };
    let ns = model.node_s();
    // Per harmonic: the splines over the radius of the operator's entries
    // that are not zero at every section, and of the excitation's change.
    type Profiles = (
        Vec<(usize, usize, (Profile, Profile))>,
        Vec<(Profile, Profile)>,
    );
    let profiles: Vec<Profiles> = (1..=n)
        .map(|i| {
            let w = i as f64 * inflow.omega;
            let ops: Vec<[[Complex64; 4]; NODE_DOFS]> = sections
                .iter()
                .map(|x| node_operator(x, rho, model_u, w))
                .collect();
            let exc: Vec<[Complex64; 4]> = sections
                .iter()
                .enumerate()
                .map(|(k, x)| {
                    if periodic {
                        node_excitation_change(
                            x,
                            rho,
                            model_u,
                            i,
                            inflow.omega,
                            inflow.v_plane,
                            wind[k].amplitudes[i - 1],
                        )
                    } else {
                        [zero; 4]
                    }
                })
                .collect();
            // Splines of the entries that are not zero at every section.
            let mut op_profiles: Vec<(usize, usize, (Profile, Profile))> = Vec::new();
            for d in 0..NODE_DOFS {
                for c in 0..4 {
                    let v: Vec<Complex64> = ops.iter().map(|o| o[d][c]).collect();
                    if v.iter().any(|z| z.re != 0.0 || z.im != 0.0) {
                        op_profiles.push((d, c, complex_profile(&v)));
                    }
                }
            }
            let exc_profiles: Vec<(Profile, Profile)> = (0..4)
                .map(|c| complex_profile(&exc.iter().map(|x| x[c]).collect::<Vec<_>>()))
                .collect();
            (op_profiles, exc_profiles)
        })
        .collect();
    // The quadrature points, their shape functions and spline bases, shared
    // by the harmonics.
    // (s, weight × Jacobian, shape functions, spline basis) per point.
    type Point = (f64, f64, [[f64; 12]; 6], HermitePoint);
    let quadrature: Vec<Vec<Point>> = model
        .elements()
        .iter()
        .enumerate()
        .map(|(e, el)| {
            let (sa, sb) = (ns[e], ns[e + 1]);
            GAUSS
                .iter()
                .map(|&(xi, weight)| {
                    let s = sa + 0.5 * (1.0 + xi) * (sb - sa);
                    (
                        s,
                        weight * 0.5 * el.length,
                        el.shape_in_blade_frame(xi),
                        HermitePoint::at(radii, s),
                    )
                })
                .collect()
        })
        .collect();
    profiles
        .iter()
        .map(|(op_profiles, exc_profiles)| {
            quadrature
                .iter()
                .map(|points| {
                    // Real and imaginary parts apart (the same operations as
                    // complex numbers times reals, in the same order).
                    let (mut mr, mut mi) = ([[0.0f64; 12]; 12], [[0.0f64; 12]; 12]);
                    let mut loads = [zero; 12];
                    for (s, jw, shape, basis) in points {
                        let (s, jw) = (*s, *jw);
                        let p: [Complex64; 4] =
                            std::array::from_fn(|c| eval(&exc_profiles[c], basis, s));
                        // r[c][b]: load c per unit DOF b of the element.
                        let (mut rr, mut ri) = ([[0.0f64; 12]; 4], [[0.0f64; 12]; 4]);
                        for (d, c, prof) in op_profiles {
                            let v = eval(prof, basis, s);
                            for b in 0..12 {
                                rr[*c][b] += v.re * shape[*d][b];
                                ri[*c][b] += v.im * shape[*d][b];
                            }
                        }
                        for a in 0..12 {
                            let g: [f64; 4] = std::array::from_fn(|c| jw * shape[c][a]);
                            loads[a] += (0..4).map(|c| p[c] * g[c]).sum::<Complex64>();
                            for b in 0..12 {
                                mr[a][b] -= rr[0][b] * g[0]
                                    + rr[1][b] * g[1]
                                    + rr[2][b] * g[2]
                                    + rr[3][b] * g[3];
                                mi[a][b] -= ri[0][b] * g[0]
                                    + ri[1][b] * g[1]
                                    + ri[2][b] * g[2]
                                    + ri[3][b] * g[3];
                            }
                        }
                    }
                    let matrix = std::array::from_fn(|a| {
                        std::array::from_fn(|b| Complex64::new(mr[a][b], mi[a][b]))
                    });
                    ElementCorrection { matrix, loads }
                })
                .collect()
        })
        .collect()
}

/// A complex profile (re, im); `im` `None` for a real quantity (the means).
struct ComplexProfile {
    re: Profile,
    im: Option<Profile>,
}

impl ComplexProfile {
    fn at(&self, radii: &[f64], basis: &HermitePoint, s: f64) -> Complex64 {
        Complex64::new(
            self.re.at(radii, basis, s),
            self.im.as_ref().map_or(0.0, |p| p.at(radii, basis, s)),
        )
    }
}

/// One quadrature point of an element: the shape functions in the blade
/// frame (rows u_x, u_y, u_z, θ_x, θ_y), the weight times the Jacobian of
/// the element's coordinate, and the section Jacobian's harmonics there.
#[derive(Debug, Clone, PartialEq)]
struct QuadraturePoint {
    n: [[f64; 12]; 5],
    jw: f64,
    /// `jac[M + m][k][c]`: the two-sided harmonic m ∈ −M..=M of ∂p_c/∂q_k,
    /// J_m = Ĵ_m/2 for m > 0 and conj(Ĵ_−m)/2 for m < 0 (Ĵ the one-sided
    /// harmonics of the Fourier analysis); m = 0 (the mean, which the
    /// element matrices carry) zero. Empty without periodic coupling.
    jac: Vec<SplitJacobian>,
    /// The circulation lag of the periodic coupling (periodic coupling with
    /// an unsteady model only).
    lag: Option<LagPoint>,
}

/// The Jacobian's part through the 3/4-chord angle at a quadrature point,
/// ∂p/∂q = (∂p/∂α_eff)(∂α/∂q) + the rest, as two-sided harmonics over the
/// revolution (index A + m, m ∈ −A..=A), and the lift deficiency's change
/// C(k_r) − 1 of each harmonic r ∈ −R..=R of the angle (index R + r)
/// (docs/harmonic.md, "The circulation lag of the periodic coupling").
#[derive(Debug, Clone, PartialEq)]
struct LagPoint {
    /// ∂α/∂q_k (per unit of the motion variable k).
    a: Vec<[Complex64; MOTION_VARIABLES]>,
    /// ∂p_c/∂α_eff, N/m and N m/m per rad.
    b: Vec<[Complex64; 4]>,
    /// C(k_r) − 1, k_r = rΩ b/w₀ (conjugate for r < 0, 0 for r = 0).
    d: Vec<Complex64>,
}

/// The harmonics A of the angle path's factors a and b kept: they are
/// smooth over the revolution (harmonic m of the order μᵐ of the mean), so
/// the products of three or more revolutions are left out (docs/harmonic.md
/// gives what that changes on the example).
const LAG_FACTOR_HARMONICS: usize = 3;

impl LagPoint {
    /// The harmonics r ∈ −M..=M of the 3/4-chord angle of the motion:
    /// A_r = Σ_q a_{r−q} · z_q over q ∈ −n..=n (z_−q = conj z_q), the motion
    /// `motion[q]` (two-sided, q ≥ 0) at quadrature point `g`.
    fn angles(&self, motion: &[ElementMotion], g: usize) -> Vec<Complex64> {
        let (ta, tr) = self.tops();
        let n = motion.len() as isize - 1;
        let mut out = vec![Complex64::new(0.0, 0.0); self.d.len()];
        for q in -n..=n {
            let z = motion[q.unsigned_abs()][g];
            let z = if q < 0 { z.map(|v| v.conj()) } else { z };
            for r in (q - ta).max(-tr)..=(q + ta).min(tr) {
                let a = &self.a[(ta + r - q) as usize];
                out[(tr + r) as usize] += (0..MOTION_VARIABLES)
                    .map(|k| a[k] * z[k])
                    .sum::<Complex64>();
            }
        }
        out
    }

    /// (A, R): the harmonics kept of the factors and of the angle.
    fn tops(&self) -> (isize, isize) {
        ((self.a.len() / 2) as isize, (self.d.len() / 2) as isize)
    }

    /// `angles` after the motion of harmonic p ≥ 0 at the point changed from
    /// `old` to `new` (the terms of q = p and q = −p).
    fn update(
        &self,
        angles: &mut [Complex64],
        p: usize,
        old: &[Complex64; MOTION_VARIABLES],
        new: &[Complex64; MOTION_VARIABLES],
    ) {
        let (ta, tr) = self.tops();
        let delta: [Complex64; MOTION_VARIABLES] = std::array::from_fn(|k| new[k] - old[k]);
        let sides: &[isize] = if p == 0 { &[0] } else { &[1, -1] };
        for &side in sides {
            let q = side * p as isize;
            let z = if side < 0 {
                delta.map(|v| v.conj())
            } else {
                delta
            };
            for r in (q - ta).max(-tr)..=(q + ta).min(tr) {
                let a = &self.a[(ta + r - q) as usize];
                angles[(tr + r) as usize] += (0..MOTION_VARIABLES)
                    .map(|k| a[k] * z[k])
                    .sum::<Complex64>();
            }
        }
    }

    /// The change of the loads (two-sided, harmonic p ≥ 0) from the lag of
    /// the angle harmonics `angles`: Σ_r b_{p−r} (C(k_r) − 1) A_r, less the
    /// term r = q = p (b₀ (C(k_p) − 1) a₀ · z_p, which the per-harmonic
    /// unsteady correction of the dynamic stiffness carries); `z_p` the
    /// motion of harmonic p at the point.
    fn loads(
        &self,
        angles: &[Complex64],
        p: usize,
        z_p: &[Complex64; MOTION_VARIABLES],
    ) -> [Complex64; 4] {
        let (ta, tr) = self.tops();
        let p = p as isize;
        let mut out = [Complex64::new(0.0, 0.0); 4];
        for r in (p - ta).max(-tr)..=(p + ta).min(tr) {
            let x = self.d[(tr + r) as usize] * angles[(tr + r) as usize];
            for (o, b) in out.iter_mut().zip(&self.b[(ta + p - r) as usize]) {
                *o += b * x;
            }
        }
        if p <= tr {
            let own: Complex64 = (0..MOTION_VARIABLES)
                .map(|k| self.a[ta as usize][k] * z_p[k])
                .sum::<Complex64>()
                * self.d[(tr + p) as usize];
            for (o, b) in out.iter_mut().zip(&self.b[ta as usize]) {
                *o -= b * own;
            }
        }
        out
    }

    /// The change of the excitation (two-sided, harmonic p ≥ 0) from the
    /// lag of the 3/4-chord angle's harmonics `alpha` of the blade held
    /// still: Σ_{r ≠ p} b_{p−r} (C(k_r) − 1) α_r (r = p: the per-harmonic
    /// correction of the excitation).
    fn excitation(&self, alpha: &[Complex64], p: usize) -> [Complex64; 4] {
        let (ta, tr) = self.tops();
        let p = p as isize;
        let mut out = [Complex64::new(0.0, 0.0); 4];
        for r in ((p - ta).max(-tr)..=(p + ta).min(tr)).filter(|&r| r != p) {
            let x = self.d[(tr + r) as usize] * alpha[(tr + r) as usize];
            for (o, b) in out.iter_mut().zip(&self.b[(ta + p - r) as usize]) {
                *o += b * x;
            }
        }
        out
    }
}

/// A complex Jacobian ∂p_c/∂q_k as its real and imaginary parts, `[k][c]`
/// (the four loads side by side: the products run on packed registers).
#[derive(Debug, Clone, PartialEq)]
struct SplitJacobian {
    re: [[f64; 4]; MOTION_VARIABLES],
    im: [[f64; 4]; MOTION_VARIABLES],
}

impl SplitJacobian {
    /// `scale` × `j`, conjugated if `conj`.
    fn of(j: &[[Complex64; 4]; MOTION_VARIABLES], scale: f64, conj: bool) -> SplitJacobian {
        let sign = if conj { -scale } else { scale };
        SplitJacobian {
            re: j.map(|r| r.map(|z| z.re * scale)),
            im: j.map(|r| r.map(|z| z.im * sign)),
        }
    }
}

/// The two-sided motion variables (u̇_y, u̇_z, θ_x, θ̇_x, β − β₀ = −θ_y) of
/// one harmonic q ≥ 0 of the response at an element's quadrature points
/// (U_q = Û_q/2 for q > 0; the harmonic −q is the conjugate).
type ElementMotion = [[Complex64; MOTION_VARIABLES]; GAUSS.len()];

/// The motion of harmonics 0..=n at an element's quadrature points, with
/// its angle harmonics when the coupling carries the circulation lag
/// (`angles[g]`, [`LagPoint::angles`]).
#[derive(Debug, Clone)]
struct CoupledMotion {
    motion: Vec<ElementMotion>,
    angles: Option<Vec<Vec<Complex64>>>,
}

impl CoupledMotion {
    /// Replaces the motion of harmonic p, keeping the angles in step.
    fn set(&mut self, projected: &ProjectedAero, e: usize, p: usize, next: ElementMotion) {
        if let Some(angles) = &mut self.angles {
            for (g, point) in projected.quadrature[e].iter().enumerate() {
                if let Some(lag) = &point.lag {
                    lag.update(&mut angles[g], p, &self.motion[p][g], &next[g]);
                }
            }
        }
        self.motion[p] = next;
    }
}

/// The dynamic aerodynamic loads of the exact linearisation, projected onto
/// the beam as the steady loads are: the section model sampled over a
/// revolution at the radii of the steady load distribution (the blade
/// element sections and the blade's ends, [`crate::steady::LoadDistribution`]),
/// Akima splines over the radius through the section values of the
/// excitation and of the Jacobian, consistent nodal loads F = ∫ Nᵀ p ds and
/// element matrices −∫ Nᵀ (∂p/∂q) (∂q/∂u) N ds by 5-point Gauss quadrature
/// per element (N the element's shape functions, appendix 7.1). The
/// Jacobian's periodic part (harmonics m ≥ 1, for the periodic coupling)
/// is kept at the quadrature points and applied there: the same quadrature
/// as the element matrices, without forming them.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectedAero {
    /// Section radii, m.
    pub radii: Vec<f64>,
    /// The sections over the revolution.
    pub sections: Vec<RevolutionSample>,
    /// Element e's aerodynamic stiffness −∂F_e/∂u_e of the revolution-mean
    /// Jacobian (K_AE, blade frame).
    pub stiffness: Vec<ElementMatrix>,
    /// The same of the aerodynamic damping −∂F_e/∂u̇_e (C_AE).
    pub damping: Vec<ElementMatrix>,
    /// `loads[i][e]`: element e's consistent external loads of harmonic i
    /// (0: the mean shift over the revolution from the steady loads).
    pub loads: Vec<Vec<[Complex64; 12]>>,
    /// Per element its quadrature points.
    quadrature: Vec<Vec<QuadraturePoint>>,
    /// The Jacobian harmonics kept (0: the mean only).
    jacobian_harmonics: usize,
}

impl ProjectedAero {
    /// Samples and projects: harmonics 0..=`harmonics` of the excitation,
    /// 0..=`jacobian_harmonics` of the Jacobian, from `points` azimuths.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        case: &Case,
        airfoils: &[AirfoilModel],
        model: &BeamModel,
        state: &SteadyElastic,
        inflow: &RotorInflow,
        harmonics: usize,
        jacobian_harmonics: usize,
        points: usize,
    ) -> ProjectedAero {
        let air = steady::air_of(case);
        let periodic = Excitation::of(inflow, air.rho) == Excitation::Periodic;
        let radii = state.loads.r.clone();
        let fft = HarmonicAnalysis::new(points);
        let grid = azimuth_grid(points);
        // The circulation lag of the coupling terms needs the angle path of
        // the Jacobian and the sections' time scales b/w₀ (s).
        let lag =
            jacobian_harmonics > 0 && periodic && case.analysis.unsteady != Unsteady::QuasiSteady;
        let mut time_scale = vec![0.0; radii.len()];
        let sections: Vec<RevolutionSample> = radii
            .iter()
            .zip(time_scale.iter_mut())
            .map(|(&s, tau)| {
                let x = reference_of(
                    case,
                    airfoils,
                    model,
                    &state.structure.u,
                    state.aero.lambda0,
                    s,
                );
                if x.w <= 1e-9 || air.rho <= 0.0 {
                    return RevolutionSample::zero(harmonics, jacobian_harmonics);
                }
                *tau = 0.5 * x.chord / x.w;
                let af = &airfoils[steady::section_at(case, s, 0.0).4];
                let mut r = linearisation::sample_revolution(
                    af,
                    &air,
                    &x,
                    inflow,
                    &fft,
                    &grid,
                    harmonics,
                    jacobian_harmonics,
                    lag,
                );
                if !periodic {
                    // An axisymmetric inflow leaves round-off of 1e-17 in
                    // the Fourier analysis: the excitation is exactly zero,
                    // the Jacobian constant.
                    let zero = RevolutionSample::zero(harmonics, jacobian_harmonics);
                    r.loads = zero.loads;
                    for (row, z) in r.jacobian.iter_mut().zip(zero.jacobian) {
                        for (h, hz) in row.iter_mut().zip(z) {
                            h.amplitudes = hz.amplitudes;
                        }
                    }
                }
                r
            })
            .collect();
        // Profiles of each harmonic of each quantity; the means are real.
        let profile = |f: &dyn Fn(&RevolutionSample) -> &Harmonics, h: usize| {
            let part = |im: bool| {
                let v = sections
                    .iter()
                    .map(|x| {
                        let g = f(x);
                        match (h, im) {
                            (0, _) => g.mean,
                            (_, false) => g.amplitudes[h - 1].re,
                            (_, true) => g.amplitudes[h - 1].im,
                        }
                    })
                    .collect();
                Profile::new(&radii, v)
            };
            ComplexProfile {
                re: part(false),
                im: (h > 0).then(|| part(true)),
            }
        };
        let load_profiles: Vec<[ComplexProfile; 4]> = (0..=harmonics)
            .map(|h| std::array::from_fn(|c| profile(&|x| &x.loads[c], h)))
            .collect();
        let jac_profiles: Vec<Vec<ComplexProfile>> = (0..=jacobian_harmonics)
            .map(|h| {
                (0..MOTION_VARIABLES * 4)
                    .map(|kc| profile(&|x| &x.jacobian[kc / 4][kc % 4], h))
                    .collect()
            })
            .collect();
        // The angle path: per harmonic α, ∂α/∂q_k (5), ∂p_c/∂α (4); a section
        // without air has none (zero).
        let no_lag = linearisation::LagSample {
            alpha: Harmonics {
                mean: 0.0,
                amplitudes: vec![Complex64::new(0.0, 0.0); jacobian_harmonics],
            },
            alpha_d: std::array::from_fn(|_| Harmonics {
                mean: 0.0,
                amplitudes: vec![Complex64::new(0.0, 0.0); jacobian_harmonics],
            }),
            load_alpha: std::array::from_fn(|_| Harmonics {
                mean: 0.0,
                amplitudes: vec![Complex64::new(0.0, 0.0); jacobian_harmonics],
            }),
        };
        let path = |x: &RevolutionSample, i: usize| -> Harmonics {
            let l = x.lag.as_ref().unwrap_or(&no_lag);
            match i {
                0 => l.alpha.clone(),
                1..=MOTION_VARIABLES => l.alpha_d[i - 1].clone(),
                _ => l.load_alpha[i - 1 - MOTION_VARIABLES].clone(),
            }
        };
        // The factors' harmonics A and the angle's R = n + A (the harmonics
        // of a product of a motion harmonic ≤ n and a factor harmonic ≤ A).
        let lag_factor_harmonics = LAG_FACTOR_HARMONICS.min(jacobian_harmonics);
        let lag_angle_harmonics = (harmonics + lag_factor_harmonics).min(jacobian_harmonics);
        let lag_profiles: Vec<Vec<ComplexProfile>> = if lag {
            let paths: Vec<Vec<Harmonics>> = sections
                .iter()
                .map(|x| (0..1 + MOTION_VARIABLES + 4).map(|i| path(x, i)).collect())
                .collect();
            (0..=lag_angle_harmonics)
                .map(|h| {
                    // The angle to R harmonics, the factors to A.
                    let quantities = if h <= lag_factor_harmonics {
                        1 + MOTION_VARIABLES + 4
                    } else {
                        1
                    };
                    (0..quantities)
                        .map(|i| {
                            let part = |im: bool| {
                                let v = paths
                                    .iter()
                                    .map(|p| match (h, im) {
                                        (0, _) => p[i].mean,
                                        (_, false) => p[i].amplitudes[h - 1].re,
                                        (_, true) => p[i].amplitudes[h - 1].im,
                                    })
                                    .collect();
                                Profile::new(&radii, v)
                            };
                            ComplexProfile {
                                re: part(false),
                                im: (h > 0).then(|| part(true)),
                            }
                        })
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };
        let time_scale = Profile::new(&radii, time_scale);
        let rotor_omega = inflow.omega;
        let zero = Complex64::new(0.0, 0.0);
        let ns = model.node_s();
        let elements = model.elements();
        let mut stiffness = Vec::with_capacity(elements.len());
        let mut damping = Vec::with_capacity(elements.len());
        let mut loads = vec![Vec::with_capacity(elements.len()); harmonics + 1];
        let mut quadrature = Vec::with_capacity(elements.len());
        for (e, el) in elements.iter().enumerate() {
            let (sa, sb) = (ns[e], ns[e + 1]);
            let mut k = [[0.0; 12]; 12];
            let mut c = [[0.0; 12]; 12];
            let mut f = vec![[zero; 12]; harmonics + 1];
            let mut points = Vec::with_capacity(GAUSS.len());
            for &(xi, weight) in GAUSS.iter() {
                let s = sa + 0.5 * (1.0 + xi) * (sb - sa);
                let n = el.shape_in_blade_frame(xi);
                let jw = weight * 0.5 * el.length;
                let basis = HermitePoint::at(&radii, s);
                // The loads (p_x, p_y, p_z, m_x) act on the field rows
                // u_x, u_y, u_z, θ_x.
                for (h, fh) in f.iter_mut().enumerate() {
                    let p: [Complex64; 4] =
                        std::array::from_fn(|c| load_profiles[h][c].at(&radii, &basis, s));
                    for (a, fa) in fh.iter_mut().enumerate() {
                        *fa += (0..4).map(|c| p[c] * n[c][a]).sum::<Complex64>() * jw;
                    }
                }
                let d: [[f64; 4]; MOTION_VARIABLES] = std::array::from_fn(|q| {
                    std::array::from_fn(|c| jac_profiles[0][4 * q + c].re.at(&radii, &basis, s))
                });
                // The motion variables from the DOF field: θ_x (row 3) and
                // β = precone − θ_y (row 4) for the stiffness; u̇_y, u̇_z,
                // θ̇_x (rows 1, 2, 3) for the damping.
                let rk: [[f64; 12]; 4] = std::array::from_fn(|c| {
                    std::array::from_fn(|b| d[2][c] * n[3][b] - d[4][c] * n[4][b])
                });
                let rc: [[f64; 12]; 4] = std::array::from_fn(|c| {
                    std::array::from_fn(|b| {
                        d[0][c] * n[1][b] + d[1][c] * n[2][b] + d[3][c] * n[3][b]
                    })
                });
                for a in 0..12 {
                    let g: [f64; 4] = std::array::from_fn(|c| jw * n[c][a]);
                    for b in 0..12 {
                        let (mut sk, mut sc) = (0.0, 0.0);
                        for cc in 0..4 {
                            sk += rk[cc][b] * g[cc];
                            sc += rc[cc][b] * g[cc];
                        }
                        k[a][b] -= sk;
                        c[a][b] -= sc;
                    }
                }
                let one_sided: Vec<[[Complex64; 4]; MOTION_VARIABLES]> = jac_profiles[1..]
                    .iter()
                    .map(|hp| {
                        std::array::from_fn(|q| {
                            std::array::from_fn(|c| hp[4 * q + c].at(&radii, &basis, s))
                        })
                    })
                    .collect();
                let jac = if jacobian_harmonics == 0 {
                    Vec::new()
                } else {
                    let top = jacobian_harmonics as isize;
                    (-top..=top)
                        .map(|m| match m.cmp(&0) {
                            std::cmp::Ordering::Equal => {
                                SplitJacobian::of(&[[zero; 4]; MOTION_VARIABLES], 0.0, false)
                            }
                            std::cmp::Ordering::Greater => {
                                SplitJacobian::of(&one_sided[m as usize - 1], 0.5, false)
                            }
                            std::cmp::Ordering::Less => {
                                SplitJacobian::of(&one_sided[m.unsigned_abs() - 1], 0.5, true)
                            }
                        })
                        .collect()
                };
                let lag_point = lag.then(|| {
                    let (ta, tr) = (lag_factor_harmonics as isize, lag_angle_harmonics as isize);
                    let one_sided: Vec<Vec<Complex64>> = lag_profiles
                        .iter()
                        .map(|hp| hp.iter().map(|p| p.at(&radii, &basis, s)).collect())
                        .collect();
                    // Two-sided harmonic m of quantity i.
                    let two_sided = |i: usize, m: isize| match m.cmp(&0) {
                        std::cmp::Ordering::Equal => one_sided[0][i],
                        std::cmp::Ordering::Greater => 0.5 * one_sided[m as usize][i],
                        std::cmp::Ordering::Less => 0.5 * one_sided[m.unsigned_abs()][i].conj(),
                    };
                    let tau = time_scale.at(&radii, &basis, s);
                    let model_u = case.analysis.unsteady;
                    let point = LagPoint {
                        a: (-ta..=ta)
                            .map(|m| std::array::from_fn(|k| two_sided(1 + k, m)))
                            .collect(),
                        b: (-ta..=ta)
                            .map(|m| {
                                std::array::from_fn(|c| two_sided(1 + MOTION_VARIABLES + c, m))
                            })
                            .collect(),
                        d: (-tr..=tr)
                            .map(|r| {
                                let k = r.unsigned_abs() as f64 * rotor_omega * tau;
                                let d = model_u.deficiency(k) - 1.0;
                                if r < 0 {
                                    d.conj()
                                } else if r == 0 {
                                    Complex64::new(0.0, 0.0)
                                } else {
                                    d
                                }
                            })
                            .collect(),
                    };
                    // The excitation's change from the lag of the angle
                    // harmonics r ≠ p of the blade held still.
                    let alpha: Vec<Complex64> = (-tr..=tr).map(|m| two_sided(0, m)).collect();
                    for (h, fh) in f.iter_mut().enumerate() {
                        let e = point.excitation(&alpha, h);
                        let scale = if h == 0 { jw } else { 2.0 * jw };
                        for (a, fa) in fh.iter_mut().enumerate() {
                            *fa += (0..4).map(|c| e[c] * n[c][a]).sum::<Complex64>() * scale;
                        }
                    }
                    point
                });
                points.push(QuadraturePoint {
                    n: std::array::from_fn(|r| n[r]),
                    jw,
                    jac,
                    lag: lag_point,
                });
            }
            stiffness.push(k);
            damping.push(c);
            quadrature.push(points);
            for (h, fh) in f.into_iter().enumerate() {
                loads[h].push(fh);
            }
        }
        ProjectedAero {
            radii,
            sections,
            stiffness,
            damping,
            loads,
            quadrature,
            jacobian_harmonics,
        }
    }

    /// The number of Jacobian harmonics kept (0: the mean only).
    pub fn jacobian_harmonics(&self) -> usize {
        self.jacobian_harmonics
    }

    /// Assembles the mean element matrices: (K_AE, C_AE).
    pub fn mean_matrices(&self, model: &BeamModel) -> (BandMatrix<f64>, BandMatrix<f64>) {
        let n = model.dofs();
        let mut k = BandMatrix::zeros(n, HALF_BANDWIDTH, HALF_BANDWIDTH);
        let mut c = BandMatrix::zeros(n, HALF_BANDWIDTH, HALF_BANDWIDTH);
        for e in 0..self.stiffness.len() {
            let map = model.element_dof_indices(e);
            for (a, ia) in map.iter().enumerate() {
                let Some(i) = *ia else { continue };
                for (b, ib) in map.iter().enumerate() {
                    let Some(j) = *ib else { continue };
                    k.add(i, j, self.stiffness[e][a][b]);
                    c.add(i, j, self.damping[e][a][b]);
                }
            }
        }
        (k, c)
    }

    /// The external load vector of harmonic i (0: the mean shift), free DOFs.
    pub fn load_vector(&self, model: &BeamModel, i: usize) -> Vec<Complex64> {
        let mut f = vec![Complex64::new(0.0, 0.0); model.dofs()];
        for (e, fe) in self.loads[i].iter().enumerate() {
            for (a, ia) in model.element_dof_indices(e).iter().enumerate() {
                if let Some(j) = *ia {
                    f[j] += fe[a];
                }
            }
        }
        f
    }

    /// The two-sided motion variables of harmonic `q` of the response,
    /// one-sided amplitudes `u` (free DOFs), at element e's quadrature
    /// points, rotor speed Ω.
    fn element_motion(
        &self,
        model: &BeamModel,
        e: usize,
        q: usize,
        u: &[Complex64],
        omega: f64,
    ) -> ElementMotion {
        let zero = Complex64::new(0.0, 0.0);
        let map = model.element_dof_indices(e);
        let ue: [Complex64; 12] = std::array::from_fn(|j| map[j].map_or(zero, |x| u[x]));
        let half = if q == 0 { 1.0 } else { 0.5 };
        let jq = Complex64::new(0.0, q as f64 * omega * half);
        std::array::from_fn(|g| {
            let n = &self.quadrature[e][g].n;
            // The rows u_y, u_z, θ_x, θ_y.
            let x: [Complex64; 4] = std::array::from_fn(|r| {
                let mut acc = zero;
                for b in 0..12 {
                    acc += ue[b] * n[r + 1][b];
                }
                acc
            });
            [jq * x[0], jq * x[1], x[2] * half, jq * x[2], x[3] * -half]
        })
    }

    /// The force of the Jacobian's periodic part (harmonics m ≠ 0) on
    /// element e at harmonic p (one-sided), from the motion of harmonics
    /// q = 0..=n at its quadrature points (`motion[q]`): s_p Σ_{q ≠ p}
    /// (K_{p−q} + jqΩ C_{p−q}) U_q with the two-sided K_m = K̂_m/2 for
    /// m > 0 and conj(K̂_−m)/2 for m < 0 (the same for C), U_−q = conj U_q,
    /// s_0 = 1, s_p = 2 — evaluated as −∫ Nᵀ (∂p/∂q)_{p−q} q_q ds with the
    /// quadrature of the element matrices.
    ///
    /// With the circulation lag (`angles`: [`Self::lag_angles`] of the same
    /// motion), the change of the angle path's loads from it is added
    /// ([`LagPoint::loads`]).
    fn periodic_force(
        &self,
        e: usize,
        p: usize,
        motion: &[ElementMotion],
        angles: Option<&[Vec<Complex64>]>,
    ) -> [Complex64; 12] {
        let zero = Complex64::new(0.0, 0.0);
        let n = motion.len() as isize - 1;
        let top = self.jacobian_harmonics as isize;
        let scale = if p == 0 { 1.0 } else { 2.0 };
        let mut f = [zero; 12];
        for (g, point) in self.quadrature[e].iter().enumerate() {
            let (mut re, mut im) = ([0.0; 4], [0.0; 4]);
            if let (Some(lag), Some(angles)) = (&point.lag, angles) {
                let t = lag.loads(&angles[g], p, &motion[p][g]);
                for c in 0..4 {
                    re[c] += t[c].re;
                    im[c] += t[c].im;
                }
            }
            for q in (-n..=n).filter(|&q| q != p as isize && (p as isize - q).abs() <= top) {
                let z = &motion[q.unsigned_abs()][g];
                let conj = if q < 0 { -1.0 } else { 1.0 };
                let j = &point.jac[(top + p as isize - q) as usize];
                for ((zk, jr), ji) in z.iter().zip(&j.re).zip(&j.im) {
                    let (zr, zi) = (zk.re, zk.im * conj);
                    for c in 0..4 {
                        re[c] += jr[c] * zr - ji[c] * zi;
                        im[c] += jr[c] * zi + ji[c] * zr;
                    }
                }
            }
            let w = point.jw * scale;
            for (a, fa) in f.iter_mut().enumerate() {
                let (mut ar, mut ai) = (0.0, 0.0);
                for c in 0..4 {
                    ar += re[c] * point.n[c][a];
                    ai += im[c] * point.n[c][a];
                }
                *fa -= Complex64::new(ar * w, ai * w);
            }
        }
        f
    }

    /// Element e's aerodynamic end loads (external minus motion-dependent,
    /// blade frame) of harmonic `i` (0: the mean) in the periodic response
    /// `u` (one-sided amplitudes of harmonics 0..=n on the free DOFs; u[0]
    /// the mean shift) at rotor speed Ω: F̂_e,i − Ĝ_e,i with, two-sided,
    /// G_i = Σ_q (K_{i−q} + jqΩ C_{i−q}) U_q (Ĝ_i = 2 G_i for i ≥ 1).
    pub fn element_loads(
        &self,
        model: &BeamModel,
        e: usize,
        i: usize,
        u: &[Vec<Complex64>],
        omega: f64,
    ) -> [Complex64; 12] {
        let motion = self.response_motion(model, e, u, omega);
        self.element_loads_with(model, e, i, u, motion.as_ref(), omega)
    }

    /// The motion of the response `u` (harmonics 0..=n) at element e's
    /// quadrature points, for [`Self::element_loads_with`]; `None` without
    /// periodic coupling (the mean matrices carry the loads).
    fn response_motion(
        &self,
        model: &BeamModel,
        e: usize,
        u: &[Vec<Complex64>],
        omega: f64,
    ) -> Option<CoupledMotion> {
        (self.jacobian_harmonics > 0).then(|| self.coupled_motion(model, e, u, omega))
    }

    /// The motion of the response `u` (harmonics 0..=n) at element e's
    /// quadrature points with its angle harmonics.
    fn coupled_motion(
        &self,
        model: &BeamModel,
        e: usize,
        u: &[Vec<Complex64>],
        omega: f64,
    ) -> CoupledMotion {
        let motion: Vec<ElementMotion> = u
            .iter()
            .enumerate()
            .map(|(q, uq)| self.element_motion(model, e, q, uq, omega))
            .collect();
        let angles = self.lag_angles(e, &motion);
        CoupledMotion { motion, angles }
    }

    /// The angle harmonics of the motion at element e's quadrature points
    /// ([`LagPoint::angles`]); `None` without the circulation lag.
    fn lag_angles(&self, e: usize, motion: &[ElementMotion]) -> Option<Vec<Vec<Complex64>>> {
        self.quadrature[e]
            .iter()
            .enumerate()
            .map(|(g, point)| point.lag.as_ref().map(|lag| lag.angles(motion, g)))
            .collect()
    }

    /// [`Self::element_loads`] with the motion of [`Self::response_motion`].
    fn element_loads_with(
        &self,
        model: &BeamModel,
        e: usize,
        i: usize,
        u: &[Vec<Complex64>],
        motion: Option<&CoupledMotion>,
        omega: f64,
    ) -> [Complex64; 12] {
        let mut g = self.mean_force(model, e, &u[i], i as f64 * omega);
        if let Some(m) = motion {
            let periodic = self.periodic_force(e, i, &m.motion, m.angles.as_deref());
            g.iter_mut().zip(periodic).for_each(|(a, b)| *a += b);
        }
        std::array::from_fn(|a| self.loads[i][e][a] - g[a])
    }

    /// (K_AE,e + jω C_AE,e) û_e of the free-DOF vector `u` on element e.
    fn mean_force(
        &self,
        model: &BeamModel,
        e: usize,
        u: &[Complex64],
        omega: f64,
    ) -> [Complex64; 12] {
        let map = model.element_dof_indices(e);
        let zero = Complex64::new(0.0, 0.0);
        let ue: [Complex64; 12] = std::array::from_fn(|j| map[j].map_or(zero, |x| u[x]));
        let (k, c) = (&self.stiffness[e], &self.damping[e]);
        std::array::from_fn(|a| {
            let mut acc = zero;
            for b in 0..12 {
                acc += Complex64::new(k[a][b], omega * c[a][b]) * ue[b];
            }
            acc
        })
    }

    /// The coupling force of harmonic p from the other harmonics, free DOFs:
    /// s_p Σ_{q≠p} (K_{p−q} + jqΩ C_{p−q}) U_q (see [`Self::periodic_force`]),
    /// from the motion at the quadrature points, `motion[e][q]`.
    fn coupling(&self, model: &BeamModel, p: usize, motion: &[CoupledMotion]) -> Vec<Complex64> {
        let mut out = vec![Complex64::new(0.0, 0.0); model.dofs()];
        for (e, m) in motion.iter().enumerate() {
            let g = self.periodic_force(e, p, &m.motion, m.angles.as_deref());
            for (a, ia) in model.element_dof_indices(e).iter().enumerate() {
                if let Some(i) = *ia {
                    out[i] += g[a];
                }
            }
        }
        out
    }

    /// Element e's aerodynamic end loads of the 1P load pattern with the
    /// response `u` to it at ω (rad/s), with the mean matrices: F̂_e,1 −
    /// (K_AE,e + jω C_AE,e) û_e (for transfer functions).
    pub fn pattern_loads(
        &self,
        model: &BeamModel,
        e: usize,
        u: &[Complex64],
        omega: f64,
    ) -> [Complex64; 12] {
        let g = self.mean_force(model, e, u, omega);
        std::array::from_fn(|a| self.loads[1][e][a] - g[a])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A real periodic signal's two-sided harmonics m ∈ −top..=top, from
    /// (re, im) of m = 1..=len (m = 0: the real `mean`).
    fn two_sided(mean: f64, positive: &[(f64, f64)], top: usize) -> Vec<Complex64> {
        let mut v = vec![Complex64::new(0.0, 0.0); 2 * top + 1];
        v[top] = Complex64::new(mean, 0.0);
        for (m, &(re, im)) in positive.iter().enumerate() {
            v[top + m + 1] = Complex64::new(re, im);
            v[top - m - 1] = Complex64::new(re, -im);
        }
        v
    }

    /// The value at azimuth ψ of two-sided harmonics `h` (index top + m).
    fn at(h: &[Complex64], psi: f64) -> Complex64 {
        let top = (h.len() / 2) as isize;
        (-top..=top)
            .map(|m| h[(top + m) as usize] * Complex64::from_polar(1.0, m as f64 * psi))
            .sum()
    }

    /// The Krylov fallback of the harmonic balance (GMRES on the system
    /// preconditioned by its diagonal blocks) against the block Gauss–Seidel
    /// sweeps, two independent solutions of the same equations: the
    /// example with the defaults and periodic coupling at 22 and 40 m/s
    /// (μ = 0.10, 0.19), every amplitude and the mean shift to 1e-8 of the
    /// largest.
    #[test]
    fn krylov_and_gauss_seidel_solve_the_same_harmonic_balance() {
        for v in ["22", "40"] {
            let o: Vec<crate::case::Override> = [
                format!("operating.v_inf={v}"),
                "analysis.periodic_coupling=true".to_string(),
            ]
            .iter()
            .map(|x| crate::case::Override::parse(x).unwrap())
            .collect();
            let case = Case::example(&o).unwrap();
            let airfoils = crate::airfoil::load(&case).unwrap();
            let model = BeamModel::from_case(&case);
            let state = steady::elastic(&case, &airfoils, &model, Default::default()).unwrap();
            let modes = crate::modal::natural_modes_about(&model, state.structure.clone(), 10)
                .unwrap()
                .modes;
            let options = HarmonicOptions::from_case(&case);
            let solve = |b: Balance| {
                response_with(b, &case, &airfoils, &model, &state, &modes, options, None).unwrap()
            };
            let (gs, kr) = (solve(Balance::Auto), solve(Balance::Krylov));
            assert!(gs.coupling_sweeps > 0 && kr.coupling_sweeps > 0);
            println!(
                "v = {v}: {} sweeps, {} GMRES iterations",
                gs.coupling_sweeps, kr.coupling_sweeps
            );
            let largest = gs
                .amplitudes
                .iter()
                .flatten()
                .map(|z| z.norm())
                .fold(0.0f64, f64::max);
            for (a, b) in gs
                .amplitudes
                .iter()
                .flatten()
                .zip(kr.amplitudes.iter().flatten())
            {
                assert!((a - b).norm() <= 1e-8 * largest, "v = {v}: {a} vs {b}");
            }
            let mean = gs.mean_shift.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (a, b) in gs.mean_shift.iter().zip(&kr.mean_shift) {
                assert!((a - b).abs() <= 1e-8 * mean, "v = {v}: mean {a} vs {b}");
            }
        }
    }

    /// The circulation lag of the coupling against the time domain: the
    /// angle α(ψ) = a(ψ) · z(ψ) sampled over the revolution, its harmonics
    /// r multiplied by C(k_r) − 1 (by a discrete Fourier transform), the
    /// product with b(ψ), and harmonic p of that by a second transform —
    /// the oracle of [`LagPoint::loads`] (plus the term r = q = p it
    /// leaves to the per-harmonic correction); and the incremental
    /// [`LagPoint::update`] against [`LagPoint::angles`] from scratch.
    #[test]
    fn the_lagged_coupling_is_the_time_domain_product() {
        let top = 4;
        // a and b with harmonics up to 2, the motion up to 2: every product
        // stays within ±4 (no truncation).
        let a_k: Vec<Vec<Complex64>> = (0..MOTION_VARIABLES)
            .map(|k| {
                let s = 1.0 + k as f64;
                two_sided(0.3 * s, &[(0.1 * s, -0.05), (0.02, 0.03 * s)], top)
            })
            .collect();
        let b_c: Vec<Vec<Complex64>> = (0..4)
            .map(|c| {
                let s = 1.0 - 0.2 * c as f64;
                two_sided(2.0 * s, &[(0.4, 0.3 * s), (-0.1 * s, 0.05)], top)
            })
            .collect();
        let d = {
            let mut d = two_sided(
                0.0,
                &[(-0.05, -0.08), (-0.15, -0.1), (-0.25, -0.07), (-0.3, -0.05)],
                top,
            );
            d[top] = Complex64::new(0.0, 0.0);
            d
        };
        let lag = LagPoint {
            a: (0..=2 * top)
                .map(|i| std::array::from_fn(|k| a_k[k][i]))
                .collect(),
            b: (0..=2 * top)
                .map(|i| std::array::from_fn(|c| b_c[c][i]))
                .collect(),
            d: d.clone(),
        };
        let zero = [[Complex64::new(0.0, 0.0); MOTION_VARIABLES]; GAUSS.len()];
        let mut motion = vec![zero; 3];
        for (q, m) in motion.iter_mut().enumerate() {
            for (k, z) in m[0].iter_mut().enumerate() {
                let v = Complex64::new(0.2 + 0.1 * k as f64, -0.3 + 0.05 * q as f64);
                *z = if q == 0 { Complex64::new(v.re, 0.0) } else { v };
            }
        }
        let angles = lag.angles(&motion, 0);
        // The time domain: N samples.
        let samples = 64;
        let psi: Vec<f64> = (0..samples)
            .map(|i| std::f64::consts::TAU * i as f64 / samples as f64)
            .collect();
        let z_k: Vec<Vec<Complex64>> = (0..MOTION_VARIABLES)
            .map(|k| {
                let mut v = vec![Complex64::new(0.0, 0.0); 2 * top + 1];
                for q in 0..3 {
                    v[top + q] = motion[q][0][k];
                    v[top - q] = motion[q][0][k].conj();
                }
                v
            })
            .collect();
        let alpha: Vec<f64> = psi
            .iter()
            .map(|&p| {
                (0..MOTION_VARIABLES)
                    .map(|k| (at(&a_k[k], p) * at(&z_k[k], p)).re)
                    .sum()
            })
            .collect();
        let harmonic = |signal: &[Complex64], m: isize| -> Complex64 {
            signal
                .iter()
                .zip(&psi)
                .map(|(v, &p)| v * Complex64::from_polar(1.0, -(m as f64) * p))
                .sum::<Complex64>()
                / samples as f64
        };
        let alpha_c: Vec<Complex64> = alpha.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        let t = top as isize;
        let lagged: Vec<Complex64> = (-t..=t)
            .map(|r| d[(t + r) as usize] * harmonic(&alpha_c, r))
            .collect();
        for r in -t..=t {
            let direct = harmonic(&alpha_c, r);
            assert!((direct - angles[(t + r) as usize]).norm() < 1e-12, "A_{r}");
        }
        for p in 0..3usize {
            let own: Complex64 = (0..MOTION_VARIABLES)
                .map(|k| a_k[k][top] * motion[p][0][k])
                .sum::<Complex64>()
                * d[top + p];
            let got = lag.loads(&angles, p, &motion[p][0]);
            for c in 0..4 {
                let load: Vec<Complex64> = psi
                    .iter()
                    .map(|&x| at(&b_c[c], x) * at(&lagged, x))
                    .collect();
                let expected = harmonic(&load, p as isize) - b_c[c][top] * own;
                assert!(
                    (got[c] - expected).norm() < 1e-12,
                    "p = {p}, c = {c}: {} vs {expected}",
                    got[c]
                );
            }
        }
        // The incremental update of harmonic 1 and of the mean.
        let mut updated = angles.clone();
        for p in [1usize, 0] {
            let mut next = motion[p];
            for (k, z) in next[0].iter_mut().enumerate() {
                *z += Complex64::new(0.07 * k as f64, if p == 0 { 0.0 } else { 0.11 });
            }
            lag.update(&mut updated, p, &motion[p][0], &next[0]);
            motion[p] = next;
        }
        let scratch = lag.angles(&motion, 0);
        for (x, y) in updated.iter().zip(&scratch) {
            assert!((x - y).norm() < 1e-13, "{x} vs {y}");
        }
    }
}
