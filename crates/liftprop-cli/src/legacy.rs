//! `liftprop legacy`: the legacy two-equilibrium (Amatt) estimate of the 1P
//! response beside the harmonic method and the transient reference.

use std::time::Instant;

use liftprop::case::Case;
use liftprop::harmonic::{HarmonicOptions, HarmonicResponse};
use liftprop::legacy::{self, AqFactor, AqVariant, LegacyOptions, LegacyResponse};
use liftprop::transient::TransientResponse;
use serde_json::{Value, json};

use crate::compare::{self, QUANTITIES};
use crate::periodic::{Periodic, Setup};
use crate::table::Table;
use crate::transient::AeroArg;
use crate::{harmonic, transient};

/// What the legacy method leaves out, in the paper's words (section 3.2 and 4).
pub const LEAVES_OUT: [&str; 4] = [
    "aerodynamic loads and deformations are both quasi-steady: no inertia, no aerodynamic damping",
    "amplitude magnification due to excitation in the vicinity of resonances is not considered",
    "crosswind angles are small (it was made for General Aviation propellers below ten degrees)",
    "aeroelastic interaction limited to steady torsional deformation; only the azimuth of maximum Aq (90°) is solved, X(Ψ) = X₀ + (X₁ − X₀) cos(Ψ − 90°): no phase lag, no 2P..nP",
];

/// The legacy variant from the command line's name.
pub fn variant(name: &str) -> Result<AqVariant, String> {
    AqVariant::from_name(name)
        .ok_or_else(|| format!("expected `amatt` or `induced-velocity`, got `{name}`"))
}

/// The legacy estimate about the steady state of `setup`, and its time (s).
pub fn solve(
    case: &Case,
    setup: &Setup,
    variant: AqVariant,
) -> anyhow::Result<(LegacyResponse, f64)> {
    let start = Instant::now();
    let r = legacy::solve(
        case,
        &setup.airfoils,
        &setup.model,
        &setup.state,
        LegacyOptions {
            variant,
            ..LegacyOptions::default()
        },
    )?;
    Ok((r, start.elapsed().as_secs_f64()))
}

/// The tip, r75 and root signals of the legacy estimate.
pub fn periodic(r: &LegacyResponse) -> Periodic<'_> {
    Periodic {
        tip: &r.tip,
        r75: &r.r75,
        root: &r.root,
    }
}

pub fn run(
    case: &Case,
    variant: AqVariant,
    aero: AeroArg,
    steps: Option<usize>,
    as_json: bool,
) -> anyhow::Result<()> {
    transient::need_rotation(case, "legacy")?;
    let t_options = transient::options(case, aero, steps)?;
    let setup = Setup::new(case)?;
    let mut warnings = setup.warnings();
    let (l, l_elapsed) = solve(case, &setup, variant)?;
    warnings.extend(l.warnings.iter().cloned());
    let (hr, h_elapsed) = harmonic::solve(case, &setup, HarmonicOptions::from_case(case))?;
    warnings.extend(hr.warnings.iter().cloned());
    for w in &warnings {
        errln!("warning: {w}");
    }
    let (tr, t_elapsed) = transient::solve(case, &setup, t_options)?;
    let all = Legacy {
        l: &l,
        l_elapsed,
        h: &hr,
        h_elapsed,
        t: &tr,
        t_elapsed,
        aero,
    };
    if as_json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&to_json(case, &all, &warnings))?
        );
    } else {
        print_tables(case, &all)?;
    }
    Ok(())
}

/// The three results and their times.
pub struct Legacy<'a> {
    pub l: &'a LegacyResponse,
    pub l_elapsed: f64,
    pub h: &'a HarmonicResponse,
    pub h_elapsed: f64,
    pub t: &'a TransientResponse,
    pub t_elapsed: f64,
    pub aero: AeroArg,
}

/// One row: a quantity's legacy, harmonic and transient 1P amplitude (or mean).
pub struct Row {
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

/// The compared quantities of `compare` with the legacy value beside them.
pub fn rows(l: Periodic, h: Periodic, t: Periodic) -> Vec<Row> {
    let one = |x: &liftprop::inflow::Harmonics| x.amplitudes.first().map_or(0.0, |a| a.norm());
    let mut out = Vec::with_capacity(QUANTITIES.len() + 1);
    let q = &QUANTITIES[0];
    let (lm, hm, tm) = (q.of(l).mean, q.of(h).mean, q.of(t).mean);
    out.push(Row {
        key: format!("{}_mean", q.key),
        label: format!("{} mean", q.label),
        unit: q.unit,
        legacy: q.scale * lm,
        harmonic: q.scale * hm,
        transient: q.scale * tm,
        vs_harmonic: compare::percent(hm, lm),
        vs_transient: compare::percent(tm, lm),
    });
    for q in &QUANTITIES {
        let (la, ha, ta) = (one(q.of(l)), one(q.of(h)), one(q.of(t)));
        out.push(Row {
            key: format!("{}_1p", q.key),
            label: format!("{} 1P", q.label),
            unit: q.unit,
            legacy: q.scale * la,
            harmonic: q.scale * ha,
            transient: q.scale * ta,
            vs_harmonic: compare::percent(ha, la),
            vs_transient: compare::percent(ta, la),
        });
    }
    out
}

fn aq_json(a: &AqFactor) -> Value {
    json!({
        "crosswind_angle_deg": a.crosswind_angle.to_degrees(),
        "speed": a.speed,
        "dynamic_pressure_pa": a.dynamic_pressure,
        "aq_deg_pa": a.aq_deg_pa(),
    })
}

/// `{mean, amplitude}` of a two-state signal (the 1P amplitude |X₁ − X₀|).
fn two_state(h: &liftprop::inflow::Harmonics) -> Value {
    json!({
        "mean": h.mean,
        "amplitude": h.amplitudes.first().map_or(0.0, |a| a.norm()),
    })
}

/// The legacy estimate's own fields: variant, Aq, disturbance, tip/r75/root
/// and the per-node mean and amplitude.
pub fn legacy_json(l: &LegacyResponse, elapsed: f64) -> serde_json::Map<String, Value> {
    let mut m = serde_json::Map::new();
    m.insert("variant".into(), json!(l.variant.name()));
    m.insert(
        "variant_note".into(),
        match l.variant {
            AqVariant::Amatt => json!("Amatt et al. (the paper's ref. 24)"),
            AqVariant::InducedVelocity => json!(
                "Aq with the axial induced velocity after the paper's ref. 25 (our reading: \
                 the disturbed crosswind speed scaled by Aq_i / Aq)"
            ),
        },
    );
    m.insert("psi_star_deg".into(), json!(l.psi_star.to_degrees()));
    m.insert("aq".into(), aq_json(&l.aq));
    m.insert("aq_induced".into(), aq_json(&l.aq_induced));
    m.insert(
        "tangential_disturbance".into(),
        json!(l.tangential_disturbance),
    );
    m.insert("disturbed_thrust_n".into(), json!(l.disturbed.aero.thrust));
    m.insert("iterations".into(), json!(l.disturbed.iterations));
    periodic(l).json_fields(&mut m);
    let names = ["u_x", "u_y", "u_z", "theta_x", "theta_y", "theta_z"];
    let loads = [
        "axial_force",
        "lag_shear",
        "flap_shear",
        "torque",
        "flap_bending",
        "lag_bending",
    ];
    let nodes: Vec<Value> = l
        .nodes
        .iter()
        .map(|n| {
            let mut o = serde_json::Map::new();
            o.insert("s".into(), json!(n.s));
            for (k, name) in names.iter().enumerate() {
                o.insert((*name).into(), two_state(&n.displacement[k]));
            }
            for (k, name) in loads.iter().enumerate() {
                o.insert((*name).into(), two_state(&n.internal[k]));
            }
            Value::Object(o)
        })
        .collect();
    m.insert("nodes".into(), Value::Array(nodes));
    m.insert("leaves_out".into(), json!(LEAVES_OUT));
    m.insert("elapsed_s".into(), json!(elapsed));
    m
}

/// The JSON document of `legacy --json`.
pub fn to_json(case: &Case, c: &Legacy, warnings: &[String]) -> Value {
    let (lp, hp, tp) = (
        periodic(c.l),
        harmonic::periodic(c.h),
        transient::periodic(c.t),
    );
    let mut h = serde_json::Map::new();
    hp.json_fields(&mut h);
    h.insert("elapsed_s".into(), json!(c.h_elapsed));
    let mut t = serde_json::Map::new();
    tp.json_fields(&mut t);
    t.insert("aero".into(), json!(c.aero.name()));
    t.insert("converged".into(), json!(c.t.converged));
    t.insert("elapsed_s".into(), json!(c.t_elapsed));
    let (mut vs_h, mut vs_t) = (serde_json::Map::new(), serde_json::Map::new());
    for r in rows(lp, hp, tp) {
        vs_h.insert(format!("{}_percent", r.key), json!(r.vs_harmonic));
        vs_t.insert(format!("{}_percent", r.key), json!(r.vs_transient));
    }
    json!({
        "name": case.name,
        "omega": c.h.omega,
        "legacy": legacy_json(c.l, c.l_elapsed),
        "harmonic": h,
        "transient": t,
        "deviation": {"legacy_vs_harmonic": vs_h, "legacy_vs_transient": vs_t},
        "warnings": warnings,
    })
}

/// The Aq line of the tables.
pub fn aq_line(l: &LegacyResponse) -> String {
    let (a, b) = (&l.aq, &l.aq_induced);
    format!(
        "Aq (1) = α_A · q = {:.1}° · {:.1} Pa = {:.0} deg Pa; with the induced velocity (ref. 25): \
         A_i = {:.1}°, q_i = {:.1} Pa, Aq_i = {:.0} deg Pa",
        a.crosswind_angle.to_degrees(),
        a.dynamic_pressure,
        a.aq_deg_pa(),
        b.crosswind_angle.to_degrees(),
        b.dynamic_pressure,
        b.aq_deg_pa()
    )
}

fn print_tables(case: &Case, c: &Legacy) -> anyhow::Result<()> {
    let l = c.l;
    outln!(
        "legacy two-equilibrium estimate (Amatt et al., paper §3.2{}) beside the harmonic method \
         and the transient ({}): {}",
        if l.variant == AqVariant::InducedVelocity {
            "; VARIANT with the induced velocity in Aq after ref. 25, flagged"
        } else {
            ""
        },
        c.aero.name(),
        case.name
    );
    outln!(
        "state 0: steady aeroelastic state; state 1: pseudo-steady state at Ψ* = {:.0}° with \
         U_T = Ωr + {:.3} m/s, the same U_P (λ₀ = {:.5}), {} iterations",
        l.psi_star.to_degrees(),
        l.tangential_disturbance,
        l.disturbed.aero.lambda0,
        l.disturbed.iterations
    );
    outln!("{}", aq_line(l));
    outln!("legacy X(Ψ) = X₀ + (X₁ − X₀) cos(Ψ − Ψ*); deviations = 100 (legacy − other) / other");
    outln!();
    let mut t = Table::new(
        &[
            "quantity",
            "unit",
            "legacy",
            "harmonic",
            "transient",
            "vs harmonic [%]",
            "vs transient [%]",
        ],
        &[false, false, true, true, true, true, true],
    );
    let opt = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |v| format!("{v:+.1}"));
    for r in rows(
        periodic(l),
        harmonic::periodic(c.h),
        transient::periodic(c.t),
    ) {
        let value = |x: f64| compare::cell(r.unit, x);
        t.row(vec![
            r.label.clone(),
            r.unit.to_string(),
            value(r.legacy),
            value(r.harmonic),
            value(r.transient),
            opt(r.vs_harmonic),
            opt(r.vs_transient),
        ]);
    }
    out!("{}", t.render());
    outln!();
    let mut s = Table::new(
        &[
            "s [m]",
            "u_z mean [mm]",
            "u_z amp [mm]",
            "M_y mean [N m]",
            "M_y amp [N m]",
            "harmonic M_y 1P [N m]",
            "M_z amp [N m]",
        ],
        &[true; 7],
    );
    for (n, hn) in l.nodes.iter().zip(&c.h.nodes) {
        let amp = |h: &liftprop::inflow::Harmonics| h.amplitudes.first().map_or(0.0, |a| a.norm());
        s.row(vec![
            format!("{:.4}", n.s),
            format!("{:.3}", 1e3 * n.displacement[2].mean),
            format!("{:.3}", 1e3 * amp(&n.displacement[2])),
            format!("{:.2}", n.internal[4].mean),
            format!("{:.2}", amp(&n.internal[4])),
            format!("{:.2}", amp(&hn.internal[4])),
            format!("{:.2}", amp(&n.internal[5])),
        ]);
    }
    out!("{}", s.render());
    outln!();
    outln!("what the legacy method leaves out (the paper, §3.2):");
    for w in LEAVES_OUT {
        outln!("  - {w}");
    }
    outln!(
        "legacy {:.3} ms (two steady solutions), harmonic {:.3} ms, transient {:.1} ms",
        1e3 * c.l_elapsed,
        1e3 * c.h_elapsed,
        1e3 * c.t_elapsed
    );
    Ok(())
}
