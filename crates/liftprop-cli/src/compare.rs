//! `liftprop compare`: the harmonic (frequency-domain) and transient
//! (time-marching) responses of the same blade about the same steady state,
//! side by side, with the deviations of the transient from the harmonic
//! result and the times both took.

use liftprop::case::Case;
use liftprop::harmonic::{HarmonicOptions, HarmonicResponse};
use liftprop::inflow::Harmonics;
use liftprop::legacy::{AqVariant, LegacyResponse};
use liftprop::transient::TransientResponse;
use serde_json::{Value, json};

use crate::periodic::{Periodic, Setup};
use crate::table::Table;
use crate::transient::AeroArg;
use crate::{harmonic, transient};

/// Which signal of a periodic response.
#[derive(Clone, Copy)]
enum Place {
    Tip,
    R75,
    Root,
}

/// One compared quantity: JSON key prefix, table label, unit, the signal
/// (place and component) and the factor from SI to the table's unit.
pub struct Quantity {
    pub key: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    place: Place,
    component: usize,
    pub scale: f64,
}

impl Quantity {
    pub fn of<'a>(&self, p: Periodic<'a>) -> &'a Harmonics {
        let all = match self.place {
            Place::Tip => p.tip,
            Place::R75 => p.r75,
            Place::Root => p.root,
        };
        &all[self.component]
    }
}

/// The quantities whose 1P amplitude and phase are compared (in this order).
pub const QUANTITIES: [Quantity; 8] = [
    Quantity {
        key: "tip_u_z",
        label: "tip flap u_z",
        unit: "mm",
        place: Place::Tip,
        component: 2,
        scale: 1e3,
    },
    Quantity {
        key: "tip_u_y",
        label: "tip lag u_y",
        unit: "mm",
        place: Place::Tip,
        component: 1,
        scale: 1e3,
    },
    Quantity {
        key: "tip_theta_x",
        label: "tip twist θ_x",
        unit: "°",
        place: Place::Tip,
        component: 3,
        scale: 180.0 / std::f64::consts::PI,
    },
    Quantity {
        key: "r75_u_z",
        label: "r75 flap u_z",
        unit: "mm",
        place: Place::R75,
        component: 2,
        scale: 1e3,
    },
    Quantity {
        key: "root_flap_bending",
        label: "root flap bending M_y",
        unit: "N m",
        place: Place::Root,
        component: 4,
        scale: 1.0,
    },
    Quantity {
        key: "root_lag_bending",
        label: "root lag bending M_z",
        unit: "N m",
        place: Place::Root,
        component: 5,
        scale: 1.0,
    },
    Quantity {
        key: "root_torque",
        label: "root torque M_x",
        unit: "N m",
        place: Place::Root,
        component: 3,
        scale: 1.0,
    },
    Quantity {
        key: "root_flap_shear",
        label: "root flap shear F_z",
        unit: "N",
        place: Place::Root,
        component: 2,
        scale: 1.0,
    },
];

/// 100 (transient − harmonic) / harmonic; `None` for a vanishing harmonic value.
pub fn percent(harmonic: f64, transient: f64) -> Option<f64> {
    (harmonic != 0.0 && harmonic.is_finite() && transient.is_finite())
        .then(|| 100.0 * (transient - harmonic) / harmonic)
}

/// A value in a table's unit as a cell: degrees to 4 digits, mm to 3, else 2.
pub fn cell(unit: &str, x: f64) -> String {
    match unit {
        "°" => format!("{x:.4}"),
        "mm" => format!("{x:.3}"),
        _ => format!("{x:.2}"),
    }
}

/// An angle difference in degrees wrapped to (−180, 180].
fn wrap_deg(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// The 1P amplitude and phase (degrees; `None` for a zero amplitude).
fn first(h: &Harmonics) -> (f64, Option<f64>) {
    match h.amplitudes.first() {
        Some(a) if a.norm() > 0.0 => (a.norm(), Some(a.arg().to_degrees())),
        Some(a) => (a.norm(), None),
        None => (0.0, None),
    }
}

/// One row of the comparison.
pub struct Row {
    /// JSON key of the deviation in percent.
    pub key: String,
    /// JSON key of the phase difference, when the row has one.
    pub phase_key: Option<String>,
    pub label: String,
    pub unit: &'static str,
    pub harmonic: f64,
    pub transient: f64,
    pub deviation: Option<f64>,
    pub phase: Option<f64>,
}

/// The compared quantities (1P amplitudes, tip mean) in table units.
pub fn rows(h: Periodic, t: Periodic) -> Vec<Row> {
    let mut out = Vec::with_capacity(QUANTITIES.len() + 1);
    // The mean of the tip flap deflection (the steady part of the response).
    let q = &QUANTITIES[0];
    let (hm, tm) = (q.of(h).mean, q.of(t).mean);
    out.push(Row {
        key: format!("{}_mean_percent", q.key),
        phase_key: None,
        label: format!("{} mean", q.label),
        unit: q.unit,
        harmonic: q.scale * hm,
        transient: q.scale * tm,
        deviation: percent(hm, tm),
        phase: None,
    });
    for q in &QUANTITIES {
        let ((ha, hp), (ta, tp)) = (first(q.of(h)), first(q.of(t)));
        out.push(Row {
            key: format!("{}_1p_percent", q.key),
            phase_key: Some(format!("{}_1p_phase_deg", q.key)),
            label: format!("{} 1P", q.label),
            unit: q.unit,
            harmonic: q.scale * ha,
            transient: q.scale * ta,
            deviation: percent(ha, ta),
            phase: hp.zip(tp).map(|(a, b)| wrap_deg(b - a)),
        });
    }
    out
}

pub fn run(case: &Case, aero: AeroArg, steps: Option<usize>, as_json: bool) -> anyhow::Result<()> {
    transient::need_rotation(case, "compare")?;
    let t_options = transient::options(case, aero, steps)?;
    let setup = Setup::new(case)?;
    let mut warnings = setup.warnings();
    let (hr, h_elapsed) = harmonic::solve(case, &setup, HarmonicOptions::from_case(case))?;
    warnings.extend(hr.warnings.iter().cloned());
    // Its applicability warning (crosswind angle) belongs to `legacy`; the
    // table's note says what it leaves out.
    let (lr, l_elapsed) = crate::legacy::solve(case, &setup, AqVariant::Amatt)?;
    for w in &warnings {
        errln!("warning: {w}");
    }
    let (tr, t_elapsed) = transient::solve(case, &setup, t_options)?;
    let res = Compared {
        aero,
        h: &hr,
        h_elapsed,
        t: &tr,
        t_elapsed,
        legacy: &lr,
        l_elapsed,
    };
    if as_json {
        let v = to_json(case, &res, &warnings);
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_tables(case, &res)?;
    }
    Ok(())
}

/// Both results and their times.
pub struct Compared<'a> {
    pub aero: AeroArg,
    pub h: &'a HarmonicResponse,
    pub h_elapsed: f64,
    pub t: &'a TransientResponse,
    pub t_elapsed: f64,
    /// The legacy two-equilibrium estimate (Amatt) about the same state.
    pub legacy: &'a LegacyResponse,
    pub l_elapsed: f64,
}

impl Compared<'_> {
    fn time_ratio(&self) -> Option<f64> {
        (self.h_elapsed > 0.0).then(|| self.t_elapsed / self.h_elapsed)
    }
}

/// The JSON document of `compare --json`.
pub fn to_json(case: &Case, c: &Compared, warnings: &[String]) -> Value {
    let (hp, tp) = (harmonic::periodic(c.h), transient::periodic(c.t));
    let mut h = serde_json::Map::new();
    hp.json_fields(&mut h);
    h.insert("elapsed_s".into(), json!(c.h_elapsed));
    let mut t = serde_json::Map::new();
    tp.json_fields(&mut t);
    t.insert("revolutions".into(), json!(c.t.revolutions));
    t.insert("converged".into(), json!(c.t.converged));
    t.insert("change".into(), json!(c.t.change));
    t.insert(
        "steps_per_revolution".into(),
        json!(c.t.steps_per_revolution),
    );
    t.insert("elapsed_s".into(), json!(c.t_elapsed));
    let mut deviation = serde_json::Map::new();
    for r in rows(hp, tp) {
        deviation.insert(r.key, json!(r.deviation));
        if let Some(k) = r.phase_key {
            deviation.insert(k, json!(r.phase));
        }
    }
    let lp = crate::legacy::periodic(c.legacy);
    let mut legacy_deviation = serde_json::Map::new();
    for r in crate::legacy::rows(lp, hp, tp) {
        legacy_deviation.insert(
            format!("{}_vs_harmonic_percent", r.key),
            json!(r.vs_harmonic),
        );
        legacy_deviation.insert(
            format!("{}_vs_transient_percent", r.key),
            json!(r.vs_transient),
        );
    }
    let mut legacy = serde_json::Map::new();
    lp.json_fields(&mut legacy);
    legacy.insert("variant".into(), json!(c.legacy.variant.name()));
    legacy.insert("aq_deg_pa".into(), json!(c.legacy.aq.aq_deg_pa()));
    legacy.insert(
        "crosswind_angle_deg".into(),
        json!(c.legacy.aq.crosswind_angle.to_degrees()),
    );
    legacy.insert("elapsed_s".into(), json!(c.l_elapsed));
    json!({
        "name": case.name,
        "omega": c.h.omega,
        "aero": c.aero.name(),
        "harmonics": hp.orders(),
        "excitation": c.h.excitation.name(),
        "harmonic": h,
        "transient": t,
        "deviation": deviation,
        "legacy": legacy,
        "legacy_deviation": legacy_deviation,
        "time_ratio": c.time_ratio(),
        "warnings": warnings,
    })
}

fn print_tables(case: &Case, c: &Compared) -> anyhow::Result<()> {
    let (hp, tp) = (harmonic::periodic(c.h), transient::periodic(c.t));
    outln!(
        "harmonic (frequency domain, paper §4.2–4.4) vs transient (time marching, §5.2) \
         about the same steady aeroelastic state: Ω = {} rad/s ({:.1} rpm)",
        c.h.omega,
        c.h.omega * 30.0 / std::f64::consts::PI
    );
    outln!(
        "{}: transient {}",
        case.name,
        transient::summary(c.aero, c.t)
    );
    if let Some(note) = c.h.excitation.note() {
        outln!("note: {note}");
    }
    outln!("deviation = 100 (transient − harmonic) / harmonic; phase Δ = transient − harmonic");
    outln!(
        "legacy: the two-equilibrium estimate of Amatt et al. (paper §3.2; quasi-steady, no \
         inertia, damping or magnification; `liftprop legacy` for more)"
    );
    outln!();
    let mut t = Table::new(
        &[
            "quantity",
            "unit",
            "harmonic",
            "transient",
            "deviation [%]",
            "phase Δ [°]",
            "legacy",
        ],
        &[false, false, true, true, true, true, true],
    );
    let legacy = crate::legacy::rows(crate::legacy::periodic(c.legacy), hp, tp);
    for (r, l) in rows(hp, tp).into_iter().zip(legacy) {
        let value = |x: f64| cell(r.unit, x);
        let opt = |x: Option<f64>, digits: usize| {
            x.map_or_else(|| "-".to_string(), |v| format!("{v:+.digits$}"))
        };
        t.row(vec![
            r.label.clone(),
            r.unit.to_string(),
            value(r.harmonic),
            value(r.transient),
            opt(r.deviation, 2),
            if r.phase_key.is_some() {
                opt(r.phase, 2)
            } else {
                String::new()
            },
            value(l.legacy),
        ]);
    }
    out!("{}", t.render());
    outln!();
    let ratio = c
        .time_ratio()
        .map_or_else(|| "-".to_string(), |r| format!("{r:.0}"));
    outln!(
        "harmonic {:.3} ms, transient {:.1} ms, ratio {ratio}",
        1e3 * c.h_elapsed,
        1e3 * c.t_elapsed
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_differences_wrap_to_the_half_open_interval() {
        assert_eq!(wrap_deg(0.0), 0.0);
        assert_eq!(wrap_deg(180.0), 180.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-190.0), 170.0);
        assert!((wrap_deg(350.5) + 9.5).abs() < 1e-12);
        assert!((wrap_deg(-359.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn deviation_is_relative_to_the_harmonic_value() {
        assert_eq!(
            percent(2.0, 2.2).map(|x| (x * 1e9).round() / 1e9),
            Some(10.0)
        );
        assert_eq!(percent(-4.0, -3.0), Some(-25.0));
        assert_eq!(percent(0.0, 1.0), None);
    }
}
