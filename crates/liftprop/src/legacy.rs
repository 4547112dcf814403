//! The legacy two-equilibrium estimate of the 1xP loads (Amatt et al., the
//! paper's ref. [24], described in its section 3.2), for comparison with the
//! harmonic method.
//!
//! "This approach compares the undisturbed steady-state equilibrium at
//! axisymmetric inflow with a second, disturbed equilibrium condition"; "a
//! second disturbed pseudo steady-state determines loads and deformations at
//! the azimuthal position with maximum Aq value"; "aeroelastic interactions
//! are limited to steady torsional deformations, which are iteratively
//! considered". Its assumptions, in the paper's words: loads are a harmonic
//! oscillation with the mean of the undisturbed state and the amplitude of
//! the difference to the disturbed one; loads and deformations are
//! quasi-steady; aerodynamic damping and inertia are negligible; magnification
//! near resonances is not considered; crosswind angles are small.
//!
//! Here:
//!
//! - **State 0** is the steady aeroelastic equilibrium of 4.1
//!   ([`steady::elastic`]): U_T = Ωr, U_P = v∞ sin α_H + λ₀ΩR.
//! - **State 1** is the same solver ([`steady::elastic_disturbed`]) with the
//!   tangential speed of the azimuth of maximum Aq, Ψ* = 90° (the advancing
//!   blade): U_T = Ωr + v∞ cos α_H (23), and the same U_P (λ₀ of state 0).
//!   Elastic twist is fed back into the pitch as in state 0; there is no
//!   inertia, no damping, no magnification.
//! - Per quantity X (nodal displacements, internal loads): mean X₀, amplitude
//!   |X₁ − X₀|, and X(Ψ) = X₀ + (X₁ − X₀) cos(Ψ − Ψ*), written as a 1P
//!   [`Harmonics`] with x̂₁ = (X₁ − X₀) e^{−jΨ*}.
//! - The Aq factor (1), Aq = A (ρ/2) v∞², with the crosswind angle
//!   A = α_A = 90° − α_H (2).
//!
//! The variant of the paper's ref. [25] ([`AqVariant::InducedVelocity`])
//! includes the axial induced velocity in the Aq factor: the flow through
//! the disk is v∞ sin α_H + v_i (v_i = λ₀ΩR) axially and v∞ cos α_H in the
//! plane, so A_i = atan(v∞ cos α_H / (v∞ sin α_H + v_i)) and
//! q_i = (ρ/2)((v∞ cos α_H)² + (v∞ sin α_H + v_i)²). The paper gives only
//! this idea, not the formulas of ref. [25]; this reading keeps the method's
//! premise that the 1xP loads are proportional to Aq and scales the disturbed
//! state's crosswind speed by Aq_i / Aq. It is flagged as such in every
//! result.
//!
//! Cost: two steady aeroelastic solutions (the second started from the
//! first), no eigensolution, no complex solve.

use num_complex::Complex64;
use serde::Serialize;

use crate::airfoil::AirfoilModel;
use crate::beam::{BeamModel, dof_index};
use crate::case::Case;
use crate::inflow::Harmonics;
use crate::steady::{self, Disturbance, ElasticError, ElasticOptions, ElasticStart, SteadyElastic};

/// What the legacy method leaves out, in the paper's words (its §3.2 and 4).
pub const LEAVES_OUT: [&str; 4] = [
    "aerodynamic loads and deformations are both quasi-steady: no inertia, no aerodynamic damping",
    "amplitude magnification due to excitation in the vicinity of resonances is not considered",
    "crosswind angles are small (it was made for General Aviation propellers below ten degrees)",
    "aeroelastic interaction limited to steady torsional deformation; only the azimuth of maximum Aq (90°) is solved, X(Ψ) = X₀ + (X₁ − X₀) cos(Ψ − 90°): no phase lag, no 2P..nP",
];

/// Which Aq factor sets the disturbed state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AqVariant {
    /// Amatt et al. (ref. [24]): Aq = α_A (ρ/2) v∞² (1), the disturbed
    /// tangential speed v∞ cos α_H.
    #[default]
    Amatt,
    /// With the axial induced velocity in the Aq factor (after the paper's
    /// ref. [25]; our reading, see the module documentation).
    InducedVelocity,
}

impl AqVariant {
    /// The name the command line and JSON use.
    pub fn name(&self) -> &'static str {
        match self {
            AqVariant::Amatt => "amatt",
            AqVariant::InducedVelocity => "induced-velocity",
        }
    }

    /// The variant of a name ([`Self::name`]).
    pub fn from_name(name: &str) -> Option<AqVariant> {
        match name {
            "amatt" => Some(AqVariant::Amatt),
            "induced-velocity" => Some(AqVariant::InducedVelocity),
            _ => None,
        }
    }
}

/// An Aq factor (1) and what it is made of.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AqFactor {
    /// Crosswind angle A, rad (α_A = 90° − α_H (2), or A_i with the induced velocity).
    pub crosswind_angle: f64,
    /// Speed of the flow the factor is built on, m/s.
    pub speed: f64,
    /// Dynamic pressure q = (ρ/2) speed², Pa.
    pub dynamic_pressure: f64,
    /// Aq = A q, Pa rad.
    pub aq: f64,
}

impl AqFactor {
    /// Aq in the customary unit deg Pa (A in degrees).
    pub fn aq_deg_pa(&self) -> f64 {
        self.aq.to_degrees()
    }

    /// Amatt's factor (1) of the case: A = 90° − α_H, q of v∞.
    pub fn amatt(case: &Case) -> AqFactor {
        let op = &case.operating;
        let a = std::f64::consts::FRAC_PI_2 - op.alpha_h;
        let q = 0.5 * op.rho * op.v_inf * op.v_inf;
        AqFactor {
            crosswind_angle: a,
            speed: op.v_inf,
            dynamic_pressure: q,
            aq: a * q,
        }
    }

    /// The factor with the axial induced velocity v_i = λ₀ Ω R (ref. [25]).
    pub fn with_induced_velocity(case: &Case, lambda0: f64) -> AqFactor {
        let op = &case.operating;
        let v_i = lambda0 * op.omega * case.rotor.radius;
        let (axial, in_plane) = (
            op.v_inf * op.alpha_h.sin() + v_i,
            op.v_inf * op.alpha_h.cos(),
        );
        let a = in_plane.atan2(axial);
        let speed = in_plane.hypot(axial);
        let q = 0.5 * op.rho * speed * speed;
        AqFactor {
            crosswind_angle: a,
            speed,
            dynamic_pressure: q,
            aq: a * q,
        }
    }
}

/// Settings of the legacy estimate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegacyOptions {
    /// Which Aq factor sets the disturbed state.
    pub variant: AqVariant,
    /// The aeroelastic iteration of the disturbed state.
    pub elastic: ElasticOptions,
}

/// One structural node of the legacy estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct LegacyNode {
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// u_x, u_y, u_z (m), θ_x, θ_y, θ_z (rad), blade frame: mean X₀ and the 1P
    /// harmonic (X₁ − X₀) e^{−jΨ*}.
    pub displacement: [Harmonics; 6],
    /// Internal loads [F_x, F_y, F_z, M_x, M_y, M_z] (N, N m) as in
    /// [`steady::NodeResult::internal`]: mean and 1P harmonic.
    pub internal: [Harmonics; 6],
}

/// The legacy estimate of the 1xP response.
#[derive(Debug, Clone, PartialEq)]
pub struct LegacyResponse {
    /// The Aq factor variant used.
    pub variant: AqVariant,
    /// Azimuth of the disturbed state, rad (90°: the advancing blade).
    pub psi_star: f64,
    /// Amatt's Aq factor (1) of the case.
    pub aq: AqFactor,
    /// The factor with the induced velocity (ref. [25]), always given.
    pub aq_induced: AqFactor,
    /// The crosswind speed added to U_T in the disturbed state, m/s.
    pub tangential_disturbance: f64,
    /// The disturbed equilibrium (state 1).
    pub disturbed: SteadyElastic,
    /// Per node, root to tip.
    pub nodes: Vec<LegacyNode>,
    /// The six DOFs at the tip node.
    pub tip: [Harmonics; 6],
    /// The six DOFs at 75 % radius.
    pub r75: [Harmonics; 6],
    /// Root loads (the root row of the internal loads).
    pub root: [Harmonics; 6],
    /// Things the user must know.
    pub warnings: Vec<String>,
}

/// A quasi-steady "harmonic" of two states: mean `x0`, 1P (x1 − x0) e^{−jΨ*}.
fn two_state(x0: f64, x1: f64, psi_star: f64) -> Harmonics {
    Harmonics {
        mean: x0,
        amplitudes: vec![Complex64::from_polar(x1 - x0, -psi_star)],
    }
}

/// The six DOFs of node `j` of a free-DOF vector.
fn node_dofs(u: &[f64], j: usize) -> [f64; 6] {
    std::array::from_fn(|k| dof_index(j, k).map_or(0.0, |i| u[i]))
}

/// The legacy estimate about the undisturbed steady aeroelastic state
/// `undisturbed` (state 0, from [`steady::elastic`] of the same case, model
/// and polars).
pub fn solve(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    undisturbed: &SteadyElastic,
    options: LegacyOptions,
) -> Result<LegacyResponse, ElasticError> {
    let op = &case.operating;
    let psi_star = std::f64::consts::FRAC_PI_2;
    let lambda0 = undisturbed.aero.lambda0;
    let aq = AqFactor::amatt(case);
    let aq_induced = AqFactor::with_induced_velocity(case, lambda0);
    let crosswind = op.v_inf * op.alpha_h.cos();
    let tangential = match options.variant {
        AqVariant::Amatt => crosswind,
        AqVariant::InducedVelocity if aq.aq != 0.0 => crosswind * aq_induced.aq / aq.aq,
        AqVariant::InducedVelocity => 0.0,
    };
    let disturbed = if tangential == 0.0 || op.rho == 0.0 {
        undisturbed.clone()
    } else {
        steady::elastic_disturbed(
            case,
            airfoils,
            model,
            options.elastic,
            Some(ElasticStart {
                u: &undisturbed.structure.u,
                lambda0,
            }),
            Disturbance {
                tangential,
                lambda0,
            },
        )?
    };
    let (u0, u1) = (&undisturbed.structure.u, &disturbed.structure.u);
    let nodes: Vec<LegacyNode> = undisturbed
        .nodes
        .iter()
        .zip(&disturbed.nodes)
        .enumerate()
        .map(|(j, (n0, n1))| {
            let (d0, d1) = (node_dofs(u0, j), node_dofs(u1, j));
            LegacyNode {
                s: n0.s,
                displacement: std::array::from_fn(|k| two_state(d0[k], d1[k], psi_star)),
                internal: std::array::from_fn(|k| {
                    two_state(n0.internal[k], n1.internal[k], psi_star)
                }),
            }
        })
        .collect();
    let s75 = 0.75 * case.rotor.radius;
    let (r0, r1) = (
        model.displacement_at(u0, s75),
        model.displacement_at(u1, s75),
    );
    let r75 = std::array::from_fn(|k| two_state(r0[k], r1[k], psi_star));
    let last = nodes.len() - 1;
    let tip = nodes[last].displacement.clone();
    let root = nodes[0].internal.clone();
    let mut warnings = Vec::new();
    let limit = 10f64.to_radians();
    if op.rho > 0.0 && crosswind != 0.0 && aq.crosswind_angle.abs() > limit {
        warnings.push(format!(
            "legacy method: crosswind angle α_A = {:.1}° is far beyond the small angles \
             (below ten degrees) it was made for; it neglects inertia, aerodynamic damping \
             and dynamic magnification, and the paper's authors found it unsuited to \
             lifting propellers in forward flight",
            aq.crosswind_angle.to_degrees()
        ));
    }
    if options.variant == AqVariant::InducedVelocity {
        warnings.push(
            "legacy method: Aq with the axial induced velocity (after the paper's ref. 25; \
             our reading: the disturbed crosswind speed scaled by Aq_i / Aq)"
                .to_string(),
        );
    }
    Ok(LegacyResponse {
        variant: options.variant,
        psi_star,
        aq,
        aq_induced,
        tangential_disturbance: tangential,
        disturbed,
        nodes,
        tip,
        r75,
        root,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// X(Ψ) = X₀ + (X₁ − X₀) cos(Ψ − Ψ*): the disturbed value at Ψ*, the
    /// mean a quarter revolution away, the mirror value opposite.
    #[test]
    fn two_states_make_a_cosine_about_psi_star() {
        let h = two_state(2.0, 5.0, std::f64::consts::FRAC_PI_2);
        assert!((h.at(std::f64::consts::FRAC_PI_2) - 5.0).abs() < 1e-12);
        assert!((h.at(0.0) - 2.0).abs() < 1e-12);
        assert!((h.at(-std::f64::consts::FRAC_PI_2) + 1.0).abs() < 1e-12);
        assert!((h.amplitudes[0].norm() - 3.0).abs() < 1e-12);
        assert!((h.alternating() - 3.0).abs() < 1e-9);
    }

    /// Aq (1) of the example by hand: α_H = 10°, so A = 80° = 1.39626 rad;
    /// q = ½ · 1.225 · 22² = 296.45 Pa; Aq = 413.92 Pa rad = 23716 deg Pa.
    #[test]
    fn aq_factor_of_the_example() {
        let case = Case::example(&[]).unwrap();
        let a = AqFactor::amatt(&case);
        assert!((a.crosswind_angle - 80f64.to_radians()).abs() < 1e-12);
        assert!((a.dynamic_pressure - 296.45).abs() < 1e-9);
        assert!((a.aq - 1.396_263_4 * 296.45).abs() < 1e-4);
        assert!((a.aq_deg_pa() - 80.0 * 296.45).abs() < 1e-6);
        // With v_i = 0 the induced variant is Amatt's factor.
        let b = AqFactor::with_induced_velocity(&case, 0.0);
        assert!((b.aq - a.aq).abs() < 1e-9 * a.aq);
        // With v_i > 0 the flow through the disk is steeper: smaller angle.
        let c = AqFactor::with_induced_velocity(&case, 0.02);
        assert!(c.crosswind_angle < a.crosswind_angle);
    }
}
