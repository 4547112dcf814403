//! The documents of the legacy two-equilibrium estimate (`liftprop legacy
//! --json`, `legacy` of `summary.json`, the legacy side of `compare`).

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::compare::{HarmonicSide, QUANTITIES, percent};
use super::{Periodic, PeriodicFields, aero_name};
use crate::case::Case;
use crate::harmonic::HarmonicResponse;
use crate::inflow::Harmonics;
use crate::legacy::{AqFactor, AqVariant, LEAVES_OUT, LegacyResponse};
use crate::transient::{Aero, TransientResponse};

/// The tip, r75 and root signals of the legacy estimate.
pub fn periodic(l: &LegacyResponse) -> Periodic<'_> {
    Periodic {
        tip: &l.tip,
        r75: &l.r75,
        root: &l.root,
    }
}

/// An Aq factor (1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AqDoc {
    /// Crosswind angle, deg.
    pub crosswind_angle_deg: f64,
    /// Speed of the flow the factor is built on, m/s.
    pub speed: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Aq with A in degrees, deg Pa.
    pub aq_deg_pa: f64,
}

impl AqDoc {
    /// The view of `a`.
    pub fn of(a: &AqFactor) -> AqDoc {
        AqDoc {
            crosswind_angle_deg: a.crosswind_angle.to_degrees(),
            speed: a.speed,
            dynamic_pressure_pa: a.dynamic_pressure,
            aq_deg_pa: a.aq_deg_pa(),
        }
    }
}

/// Mean X₀ and amplitude |X₁ − X₀| of a two-state signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwoState {
    /// X₀.
    pub mean: f64,
    /// |X₁ − X₀|.
    pub amplitude: f64,
}

impl TwoState {
    fn of(h: &Harmonics) -> TwoState {
        TwoState {
            mean: h.mean,
            amplitude: h.amplitudes.first().map_or(0.0, |a| a.norm()),
        }
    }
}

/// One node of the legacy estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegacyNodeDoc {
    /// Spanwise coordinate, m.
    pub s: f64,
    pub u_x: TwoState,
    pub u_y: TwoState,
    pub u_z: TwoState,
    pub theta_x: TwoState,
    pub theta_y: TwoState,
    pub theta_z: TwoState,
    pub axial_force: TwoState,
    pub lag_shear: TwoState,
    pub flap_shear: TwoState,
    pub torque: TwoState,
    pub flap_bending: TwoState,
    pub lag_bending: TwoState,
}

/// The legacy estimate's own fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegacyFields {
    /// `amatt` or `induced-velocity` (the flagged ref. 25 variant).
    pub variant: &'static str,
    /// What the variant is.
    pub variant_note: &'static str,
    /// Azimuth of the disturbed state, deg.
    pub psi_star_deg: f64,
    /// Amatt's Aq factor (1).
    pub aq: AqDoc,
    /// The factor with the axial induced velocity (ref. 25).
    pub aq_induced: AqDoc,
    /// Speed added to U_T in the disturbed state, m/s.
    pub tangential_disturbance: f64,
    /// Thrust of the disturbed state (all blades at Ψ*), N.
    pub disturbed_thrust_n: f64,
    /// Aeroelastic iterations of the disturbed state.
    pub iterations: usize,
    /// Tip, r75, root loads (one harmonic: |X₁ − X₀| at phase −Ψ*).
    #[serde(flatten)]
    pub periodic: PeriodicFields,
    /// Per node.
    pub nodes: Vec<LegacyNodeDoc>,
    /// What the method leaves out (the paper's §3.2).
    pub leaves_out: [&'static str; 4],
    /// Seconds it took.
    pub elapsed_s: f64,
}

impl LegacyFields {
    /// The view of `l`, computed in `elapsed` seconds.
    pub fn new(l: &LegacyResponse, elapsed: f64) -> LegacyFields {
        LegacyFields {
            variant: l.variant.name(),
            variant_note: match l.variant {
                AqVariant::Amatt => "Amatt et al. (the paper's ref. 24)",
                AqVariant::InducedVelocity => {
                    "Aq with the axial induced velocity after the paper's ref. 25 (our reading: \
                     the disturbed crosswind speed scaled by Aq_i / Aq)"
                }
            },
            psi_star_deg: l.psi_star.to_degrees(),
            aq: AqDoc::of(&l.aq),
            aq_induced: AqDoc::of(&l.aq_induced),
            tangential_disturbance: l.tangential_disturbance,
            disturbed_thrust_n: l.disturbed.aero.thrust,
            iterations: l.disturbed.iterations,
            periodic: PeriodicFields::of(periodic(l)),
            nodes: l
                .nodes
                .iter()
                .map(|n| {
                    let d = |k: usize| TwoState::of(&n.displacement[k]);
                    let f = |k: usize| TwoState::of(&n.internal[k]);
                    LegacyNodeDoc {
                        s: n.s,
                        u_x: d(0),
                        u_y: d(1),
                        u_z: d(2),
                        theta_x: d(3),
                        theta_y: d(4),
                        theta_z: d(5),
                        axial_force: f(0),
                        lag_shear: f(1),
                        flap_shear: f(2),
                        torque: f(3),
                        flap_bending: f(4),
                        lag_bending: f(5),
                    }
                })
                .collect(),
            leaves_out: LEAVES_OUT,
            elapsed_s: elapsed,
        }
    }
}

/// One quantity: its legacy, harmonic and transient 1P amplitude (or mean).
#[derive(Debug, Clone, PartialEq)]
pub struct LegacyRow {
    /// JSON key prefix (`tip_u_z_1p`, ...).
    pub key: String,
    pub label: String,
    pub unit: &'static str,
    pub legacy: f64,
    pub harmonic: f64,
    pub transient: f64,
    /// 100 (legacy − harmonic) / harmonic.
    pub vs_harmonic: Option<f64>,
    /// 100 (legacy − transient) / transient.
    pub vs_transient: Option<f64>,
}

/// The quantities of the comparison with the legacy value beside them, in
/// table units.
pub fn rows(l: Periodic, h: Periodic, t: Periodic) -> Vec<LegacyRow> {
    let one = |x: &Harmonics| x.amplitudes.first().map_or(0.0, |a| a.norm());
    let mut out = Vec::with_capacity(QUANTITIES.len() + 1);
    let q = &QUANTITIES[0];
    let (lm, hm, tm) = (q.of(l).mean, q.of(h).mean, q.of(t).mean);
    out.push(LegacyRow {
        key: format!("{}_mean", q.key),
        label: format!("{} mean", q.label),
        unit: q.unit,
        legacy: q.scale * lm,
        harmonic: q.scale * hm,
        transient: q.scale * tm,
        vs_harmonic: percent(hm, lm),
        vs_transient: percent(tm, lm),
    });
    for q in &QUANTITIES {
        let (la, ha, ta) = (one(q.of(l)), one(q.of(h)), one(q.of(t)));
        out.push(LegacyRow {
            key: format!("{}_1p", q.key),
            label: format!("{} 1P", q.label),
            unit: q.unit,
            legacy: q.scale * la,
            harmonic: q.scale * ha,
            transient: q.scale * ta,
            vs_harmonic: percent(ha, la),
            vs_transient: percent(ta, la),
        });
    }
    out
}

/// The legacy side of `compare`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegacySide {
    /// Tip, r75 and root loads.
    #[serde(flatten)]
    pub periodic: PeriodicFields,
    /// The Aq variant.
    pub variant: &'static str,
    /// Amatt's Aq (1), deg Pa.
    pub aq_deg_pa: f64,
    /// The crosswind angle α_A = 90° − α_H, deg.
    pub crosswind_angle_deg: f64,
    /// Seconds it took.
    pub elapsed_s: f64,
}

impl LegacySide {
    /// The view of `l`, computed in `elapsed` seconds.
    pub fn new(l: &LegacyResponse, elapsed: f64) -> LegacySide {
        LegacySide {
            periodic: PeriodicFields::of(periodic(l)),
            variant: l.variant.name(),
            aq_deg_pa: l.aq.aq_deg_pa(),
            crosswind_angle_deg: l.aq.crosswind_angle.to_degrees(),
            elapsed_s: elapsed,
        }
    }
}

/// `legacy_deviation` of `compare`: per row `<key>_vs_harmonic_percent` and
/// `<key>_vs_transient_percent`.
#[derive(Debug, Clone, PartialEq)]
pub struct SideDeviation(pub Vec<LegacyRow>);

impl Serialize for SideDeviation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for r in &self.0 {
            m.serialize_entry(&format!("{}_vs_harmonic_percent", r.key), &r.vs_harmonic)?;
            m.serialize_entry(&format!("{}_vs_transient_percent", r.key), &r.vs_transient)?;
        }
        m.end()
    }
}

/// One direction of the deviations: per row `<key>_percent`.
#[derive(Debug, Clone, PartialEq)]
pub struct OneDeviation {
    rows: Vec<LegacyRow>,
    against_transient: bool,
}

impl Serialize for OneDeviation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for r in &self.rows {
            let v = if self.against_transient {
                r.vs_transient
            } else {
                r.vs_harmonic
            };
            m.serialize_entry(&format!("{}_percent", r.key), &v)?;
        }
        m.end()
    }
}

/// `deviation` of `legacy --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegacyDeviation {
    /// 100 (legacy − harmonic) / harmonic.
    pub legacy_vs_harmonic: OneDeviation,
    /// 100 (legacy − transient) / transient.
    pub legacy_vs_transient: OneDeviation,
}

/// The transient side of `legacy --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientBrief {
    /// Tip, r75 and root loads.
    #[serde(flatten)]
    pub periodic: PeriodicFields,
    /// `full` or `linear`.
    pub aero: &'static str,
    /// Whether it became periodic.
    pub converged: bool,
    /// Seconds it took.
    pub elapsed_s: f64,
}

/// `liftprop legacy --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegacyDoc {
    /// Case name.
    pub name: String,
    /// Rotor speed, rad/s.
    pub omega: f64,
    /// The legacy estimate.
    pub legacy: LegacyFields,
    /// The harmonic response beside it.
    pub harmonic: HarmonicSide,
    /// The transient beside it.
    pub transient: TransientBrief,
    /// The legacy estimate's deviations.
    pub deviation: LegacyDeviation,
    /// Everything the user should know.
    pub warnings: Vec<String>,
}

impl LegacyDoc {
    /// The document of the three results and their times.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        case: &Case,
        l: &LegacyResponse,
        l_elapsed: f64,
        h: &HarmonicResponse,
        h_elapsed: f64,
        t: &TransientResponse,
        t_elapsed: f64,
        aero: Aero,
        warnings: &[String],
    ) -> LegacyDoc {
        let (lp, hp, tp) = (periodic(l), Periodic::harmonic(h), Periodic::transient(t));
        let r = rows(lp, hp, tp);
        LegacyDoc {
            name: case.name.clone(),
            omega: h.omega,
            legacy: LegacyFields::new(l, l_elapsed),
            harmonic: HarmonicSide {
                periodic: PeriodicFields::of(hp),
                elapsed_s: h_elapsed,
            },
            transient: TransientBrief {
                periodic: PeriodicFields::of(tp),
                aero: aero_name(aero),
                converged: t.converged,
                elapsed_s: t_elapsed,
            },
            deviation: LegacyDeviation {
                legacy_vs_harmonic: OneDeviation {
                    rows: r.clone(),
                    against_transient: false,
                },
                legacy_vs_transient: OneDeviation {
                    rows: r,
                    against_transient: true,
                },
            },
            warnings: warnings.to_vec(),
        }
    }
}
