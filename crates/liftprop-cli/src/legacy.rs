//! `liftprop legacy`: the legacy two-equilibrium (Amatt) estimate of the 1P
//! response beside the harmonic method and the transient reference.

use liftprop::case::Case;
use liftprop::harmonic::{HarmonicOptions, HarmonicResponse};
use liftprop::legacy::{AqVariant, LEAVES_OUT, LegacyResponse};
use liftprop::schema::legacy::{periodic, rows};
use liftprop::transient::TransientResponse;

use crate::periodic::Setup;
use crate::table::Table;
use crate::transient::AeroArg;
use crate::{harmonic, transient};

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
    Ok(liftprop::analyses::legacy_solve(case, setup, variant)?)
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
    let (hr, h_elapsed) =
        liftprop::analyses::harmonic_solve(case, &setup, HarmonicOptions::from_case(case))?;
    warnings.extend(hr.warnings.iter().cloned());
    for w in &warnings {
        errln!("warning: {w}");
    }
    let (tr, t_elapsed) = transient::solve(case, &setup, t_options)?;
    if as_json {
        let doc = liftprop::schema::LegacyDoc::new(
            case,
            &l,
            l_elapsed,
            &hr,
            h_elapsed,
            &tr,
            t_elapsed,
            aero.aero(),
            &warnings,
        );
        outln!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        let all = Legacy {
            l: &l,
            l_elapsed,
            h: &hr,
            h_elapsed,
            t: &tr,
            t_elapsed,
            aero,
        };
        print_tables(case, &all)?;
    }
    Ok(())
}

/// The three results and their times.
struct Legacy<'a> {
    l: &'a LegacyResponse,
    l_elapsed: f64,
    h: &'a HarmonicResponse,
    h_elapsed: f64,
    t: &'a TransientResponse,
    t_elapsed: f64,
    aero: AeroArg,
}

/// A value in a table's unit as a cell: degrees to 4 digits, mm to 3, else 2.
pub fn cell(unit: &str, x: f64) -> String {
    match unit {
        "°" => format!("{x:.4}"),
        "mm" => format!("{x:.3}"),
        _ => format!("{x:.2}"),
    }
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
        liftprop::schema::aero_name(c.aero.aero()),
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
        let value = |x: f64| cell(r.unit, x);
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
