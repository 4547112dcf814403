//! The document of the steady state (`liftprop steady --json`, `steady` of
//! `summary.json`).

use serde::Serialize;

use super::{Structure, Xyz};
use crate::case::Case;
use crate::steady::{SectionResult, SteadyAero, SteadyElastic};

/// One blade section of the steady state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Radius r, m.
    pub r: f64,
    /// Chord, m.
    pub chord: f64,
    /// Angle of attack α, degrees.
    pub alpha_deg: f64,
    /// Inflow angle Φ, degrees.
    pub phi_deg: f64,
    /// Pitch θ (twist + collective + elastic twist), degrees.
    pub theta_deg: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Moment coefficient (quarter chord).
    pub cm: f64,
    /// Section speed, m/s.
    pub w: f64,
    /// Reynolds number.
    pub reynolds: f64,
    /// Mach number.
    pub mach: f64,
    /// Lift-curve slope c_lα, 1/rad.
    pub cl_alpha: f64,
    /// Zero-lift angle α_z, degrees.
    pub alpha_zero_deg: f64,
    /// Prandtl loss factor F.
    pub loss_factor: f64,
    /// Lift per length, N/m.
    pub lift_n_per_m: f64,
    /// Drag per length, N/m.
    pub drag_n_per_m: f64,
    /// Whether α is outside the tabulated polar.
    pub post_stall: bool,
}

impl Section {
    fn of(x: &SectionResult) -> Section {
        Section {
            r: x.r,
            chord: x.chord,
            alpha_deg: x.alpha.to_degrees(),
            phi_deg: x.phi.to_degrees(),
            theta_deg: x.theta.to_degrees(),
            cl: x.cl,
            cd: x.cd,
            cm: x.cm,
            w: x.w,
            reynolds: x.reynolds,
            mach: x.mach,
            cl_alpha: x.cl_alpha,
            alpha_zero_deg: x.alpha_zero.to_degrees(),
            loss_factor: x.loss,
            lift_n_per_m: x.lift,
            drag_n_per_m: x.drag,
            post_stall: x.post_stall,
        }
    }
}

/// Aerodynamic load per length at a node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AeroLoad {
    /// p_x, N/m.
    pub px: f64,
    /// p_y, N/m.
    pub py: f64,
    /// p_z, N/m.
    pub pz: f64,
    /// m_x, N m/m.
    pub mx: f64,
}

/// One node of the elastic blade.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Node {
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// Displacement, m.
    pub u: Xyz<f64>,
    /// Elastic twist, degrees.
    pub twist_deg: f64,
    /// Aerodynamic load per length.
    pub aero_load: AeroLoad,
    /// Internal axial force F_x, N.
    pub axial_force_n: f64,
    /// Internal lag shear F_y, N.
    pub shear_lag_n: f64,
    /// Internal flap shear F_z, N.
    pub shear_flap_n: f64,
    /// Torque M_x, N m.
    pub torque_nm: f64,
    /// Flap bending moment M_y, N m.
    pub bending_flap_nm: f64,
    /// Lag bending moment M_z, N m.
    pub bending_lag_nm: f64,
}

/// The fields only the elastic blade has (after the rigid ones).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticFields {
    /// The structural-model choices.
    pub structure: Structure,
    /// Last relative displacement change of the aero ⇄ structure iteration.
    pub residual: f64,
    /// Per node, root to tip.
    pub span: Vec<Node>,
}

/// The steady state of a rigid or elastic blade.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Steady {
    /// Case name.
    pub name: String,
    /// Whether the blade is rigid (undeformed).
    pub rigid: bool,
    /// Thrust T, N.
    pub thrust_n: f64,
    /// Torque Q, N m.
    pub torque_nm: f64,
    /// Power P, W.
    pub power_w: f64,
    /// Thrust coefficient c_T (28).
    pub ct: f64,
    /// Power coefficient c_P.
    pub cp: f64,
    /// Uniform inflow ratio λ₀ (28).
    pub lambda0: f64,
    /// Advance ratio μ (14).
    pub mu: f64,
    /// Axial advance ratio μ_z (24).
    pub mu_z: f64,
    /// Figure of merit (hover only).
    pub figure_of_merit: Option<f64>,
    /// Propulsive efficiency (axial flight only).
    pub propulsive_efficiency: Option<f64>,
    /// Tip deflection, m (zero for the rigid blade).
    pub tip_deflection_m: Xyz<f64>,
    /// Elastic twist at the tip, degrees.
    pub tip_twist_deg: f64,
    /// Iterations: of λ₀ (rigid), of the aero ⇄ structure loop (elastic).
    pub iterations: usize,
    /// Sections, root to tip.
    pub sections: Vec<Section>,
    /// The steady state's warnings.
    pub warnings: Vec<String>,
    /// The elastic blade's fields.
    #[serde(flatten)]
    pub elastic: Option<ElasticFields>,
}

impl Steady {
    /// The document of the rigid blade's steady state.
    pub fn rigid(case: &Case, s: &SteadyAero) -> Steady {
        Steady {
            name: case.name.clone(),
            rigid: true,
            thrust_n: s.thrust,
            torque_nm: s.torque,
            power_w: s.power,
            ct: s.ct,
            cp: s.cp,
            lambda0: s.lambda0,
            mu: s.mu,
            mu_z: s.mu_z,
            figure_of_merit: s.figure_of_merit,
            propulsive_efficiency: s.propulsive_efficiency,
            tip_deflection_m: Xyz {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            tip_twist_deg: 0.0,
            iterations: s.iterations,
            sections: s.sections.iter().map(Section::of).collect(),
            warnings: s.warnings.clone(),
            elastic: None,
        }
    }

    /// The document of the elastic blade's steady aeroelastic equilibrium.
    pub fn elastic(case: &Case, e: &SteadyElastic) -> Steady {
        let span = e
            .nodes
            .iter()
            .map(|n| {
                let f = n.internal;
                let p = n.aero_load;
                Node {
                    s: n.s,
                    u: Xyz::of(&n.displacement),
                    twist_deg: n.twist.to_degrees(),
                    aero_load: AeroLoad {
                        px: p[0],
                        py: p[1],
                        pz: p[2],
                        mx: p[3],
                    },
                    axial_force_n: f[0],
                    shear_lag_n: f[1],
                    shear_flap_n: f[2],
                    torque_nm: f[3],
                    bending_flap_nm: f[4],
                    bending_lag_nm: f[5],
                }
            })
            .collect();
        Steady {
            rigid: false,
            tip_deflection_m: Xyz::of(&e.tip_deflection),
            tip_twist_deg: e.tip_twist.to_degrees(),
            iterations: e.iterations,
            elastic: Some(ElasticFields {
                structure: Structure::of(case),
                residual: e.residual,
                span,
            }),
            ..Steady::rigid(case, &e.aero)
        }
    }

    /// The document of either.
    pub fn of(case: &Case, s: &crate::analyses::SteadyRun) -> Steady {
        match s.elastic() {
            Some(e) => Steady::elastic(case, e),
            None => Steady::rigid(case, s.aero()),
        }
    }
}
