//! `liftprop harmonic`: the frequency-domain dynamic response (sections
//! 4.2–4.4 of the paper) about the steady aeroelastic state.

use liftprop::beam::{BeamModel, dof_index};
use liftprop::case::Case;
use liftprop::harmonic::{self, DampedMode, HarmonicOptions, HarmonicResponse};
use liftprop::inflow::{Excitation, Harmonics, InflowModel};
use liftprop::stability::{Stability, Verdict};
use liftprop::steady::SteadyElastic;
use num_complex::Complex64;
use serde_json::{Value, json};

use crate::BadInput;
use crate::periodic::{self, Periodic, Setup, phase_cell, signal};
use crate::table::Table;

/// Largest number of harmonics (the same bound as `analysis.harmonics`).
const MAX_HARMONICS: usize = 50;
/// Frequencies of the transfer function, 0 to (n + 1) Ω.
const TRANSFER_POINTS: usize = 241;

/// The options of the case with the `--harmonics` override, checked.
pub fn options(case: &Case, harmonics: Option<usize>) -> Result<HarmonicOptions, BadInput> {
    let mut options = HarmonicOptions::from_case(case);
    if let Some(n) = harmonics {
        let points = case.analysis.azimuth_points;
        if !(1..=MAX_HARMONICS).contains(&n) {
            return Err(BadInput(format!(
                "--harmonics {n}: expected an integer from 1 to {MAX_HARMONICS}"
            )));
        }
        if points <= 2 * n {
            return Err(BadInput(format!(
                "--harmonics {n}: analysis.azimuth_points = {points} cannot resolve {n} \
                 harmonics; expected more than 2 x harmonics = {} points (raise it with \
                 --set analysis.azimuth_points=...)",
                2 * n
            )));
        }
        options.harmonics = n;
    }
    Ok(options)
}

/// Everything the command computes.
pub struct Results {
    pub r: HarmonicResponse,
    pub mu: f64,
    pub inflow_model: InflowModel,
    pub elapsed: f64,
    pub damped: Vec<DampedMode>,
    /// The stability verdict of `damped`.
    pub stability: Stability,
    /// Transfer function of the 1P load pattern: ω (rad/s) and |H(ω)| / |H(0)|.
    pub transfer: Transfer,
    pub warnings: Vec<String>,
}

/// The transfer functions (10) of the 1P load pattern F̂₁ over ω, each
/// normalised by its value at ω = 0.
pub struct Transfer {
    /// ω, rad/s.
    pub omegas: Vec<f64>,
    /// |H(ω)| / |H(0)| of u_z at 75 % radius.
    pub u_z: Vec<f64>,
    /// |H(ω)| / |H(0)| of the internal flap shear F_z at the node nearest
    /// 75 % radius.
    pub f_z: Vec<f64>,
    /// Spanwise coordinate of that node, m.
    pub f_z_s: f64,
}

fn compute(case: &Case, harmonics: Option<usize>) -> anyhow::Result<Results> {
    let options = options(case, harmonics)?;
    let setup = Setup::new(case)?;
    compute_with(case, &setup, options)
}

/// The harmonic response about the steady state of `setup`, with its damped
/// aeroelastic modes, transfer functions and warnings.
pub fn compute_with(
    case: &Case,
    setup: &Setup,
    options: HarmonicOptions,
) -> anyhow::Result<Results> {
    let (r, elapsed) = solve(case, setup, options)?;
    let (model, modes) = (&setup.model, &setup.modes);

    // The damped aeroelastic modes of the same system.
    let omega = case.operating.omega;
    let system = &r.system;
    let damped = harmonic::aeroelastic_modes(system, modes, omega)?;

    // |H(ω)| of u_z at 75 % radius for the 1P load pattern, normalised at ω = 0.
    let n = r.orders.len();
    let top = (n + 1) as f64 * omega;
    let omegas: Vec<f64> = (0..TRANSFER_POINTS)
        .map(|k| top * k as f64 / (TRANSFER_POINTS - 1) as f64)
        .collect();
    // One solve per ω serves both transfer functions (at 2000 elements the
    // 241 banded complex solves are most of the run).
    let probe = harmonic::displacement_probe(model, 0.75 * case.rotor.radius, 2);
    let mut h = Vec::with_capacity(omegas.len());
    let mut f = Vec::with_capacity(omegas.len());
    let f_z_s = {
        let (s, flap_shear) = flap_shear_probe(case, model, &setup.state, &r);
        for &om in &omegas {
            let u = system.solve(om, &r.loads[0])?;
            h.push(probe(&u));
            f.push(flap_shear(om, &u));
        }
        s
    };

    let mut warnings = setup.warnings();
    warnings.extend(r.warnings.iter().cloned());
    let stability = Stability::of(&damped);
    warnings.extend(stability.warnings(&damped));
    Ok(Results {
        stability,
        mu: setup.state.aero.mu,
        inflow_model: options.inflow,
        r,
        elapsed,
        damped,
        transfer: Transfer {
            u_z: normalised(&h),
            f_z: normalised(&f),
            omegas,
            f_z_s,
        },
        warnings,
    })
}

/// |z| / |z(ω = 0)| (NaN when the first value vanishes).
fn normalised(h: &[Complex64]) -> Vec<f64> {
    let h0 = h.first().map_or(0.0, |z| z.norm());
    h.iter()
        .map(|z| if h0 > 0.0 { z.norm() / h0 } else { f64::NAN })
        .collect()
}

/// The internal flap shear F_z at the node nearest 75 % radius (the force
/// the inboard part exerts on the element outboard of it) for the 1P load
/// pattern at ω with the response û to it: rows 0..6 of (K_e − ω² M_e +
/// jω (α M_e + β K_e)) û_e − F̂_e with the external 1P loads and the
/// aerodynamic motion loads at ω, as the library evaluates the internal
/// loads of a harmonic. Returns that node's s and F_z(ω, û).
fn flap_shear_probe<'a>(
    case: &Case,
    model: &'a BeamModel,
    state: &SteadyElastic,
    r: &'a HarmonicResponse,
) -> (f64, impl Fn(f64, &[Complex64]) -> Complex64 + 'a) {
    let rho = case.operating.rho;
    let ns = model.node_s();
    let elements = model.elements().len();
    let target = 0.75 * case.rotor.radius;
    let e = (0..elements)
        .min_by(|&a, &b| (ns[a] - target).abs().total_cmp(&(ns[b] - target).abs()))
        .unwrap_or(0);
    // As the library: no periodic excitation, exactly zero loads.
    let external = if r.excitation == Excitation::Periodic {
        harmonic::node_excitation(&r.sections, &r.wind_angle, rho, 1, &r.inflow)
    } else {
        vec![[Complex64::new(0.0, 0.0); 4]; r.sections.len()]
    };
    let derivatives = harmonic::node_derivatives(&r.sections, rho);
    let k = model.element_stiffness_about(e, case.operating.omega, &state.structure.stress);
    let m = model.element_mass(e);
    let map = model.element_dof_indices(e);
    let w = model.load_matrix(e);
    let zero = Complex64::new(0.0, 0.0);
    let rayleigh = r.system.rayleigh;
    let shear = move |om: f64, u: &[Complex64]| {
        let at = |node: usize, dof: usize| dof_index(node, dof).map_or(zero, |i| u[i]);
        // External plus motion loads (p_x, p_y, p_z, m_x) at the element's two nodes.
        let p: [[Complex64; 4]; 2] = std::array::from_fn(|end| {
            let node = e + end;
            let d = &derivatives[node];
            let j = Complex64::new(0.0, om);
            let (uy, uz, tx) = (at(node, 1), at(node, 2), at(node, 3));
            std::array::from_fn(|c| {
                external[node][c]
                    + d.twist[c] * tx
                    + j * (d.rates[0][c] * uy + d.rates[1][c] * uz + d.rates[2][c] * tx)
            })
        });
        let ue: [Complex64; 12] = std::array::from_fn(|a| map[a].map_or(zero, |i| u[i]));
        let ck = Complex64::new(1.0, om * rayleigh.beta);
        let cm = Complex64::new(-om * om, om * rayleigh.alpha);
        let row = 2; // F_z
        let (mut ku, mut mu) = (zero, zero);
        for b in 0..12 {
            ku += ue[b] * k[row][b];
            mu += ue[b] * m[row][b];
        }
        let fe: Complex64 = (0..8).map(|c| p[c / 4][c % 4] * w[row][c]).sum();
        ck * ku + cm * mu - fe
    };
    (ns[e], shear)
}

/// The harmonic response about the steady state of `setup`, and the seconds
/// the solution took.
pub fn solve(
    case: &Case,
    setup: &Setup,
    options: HarmonicOptions,
) -> anyhow::Result<(HarmonicResponse, f64)> {
    let t = std::time::Instant::now();
    let r = harmonic::solve(
        case,
        &setup.airfoils,
        &setup.model,
        &setup.state,
        &setup.modes,
        options,
    )?;
    Ok((r, t.elapsed().as_secs_f64()))
}

/// The tip, r75 and root signals of a harmonic response.
pub fn periodic(r: &HarmonicResponse) -> Periodic<'_> {
    Periodic {
        tip: &r.tip,
        r75: &r.r75,
        root: &r.root,
    }
}

pub fn run(case: &Case, harmonics: Option<usize>, as_json: bool) -> anyhow::Result<()> {
    periodic::need_rotation(
        case,
        "harmonic",
        "the excitation is at multiples of the rotor speed",
    )?;
    let res = compute(case, harmonics)?;
    for w in &res.warnings {
        errln!("warning: {w}");
    }
    if as_json {
        outln!("{}", serde_json::to_string_pretty(&to_json(case, &res))?);
    } else {
        print_tables(case, &res)?;
    }
    Ok(())
}

/// The JSON document of `harmonic --json`.
pub fn to_json(case: &Case, res: &Results) -> Value {
    let r = &res.r;
    let xyz = |h: &[Harmonics; 3]| {
        json!({
            "x": signal(&h[0]),
            "y": signal(&h[1]),
            "z": signal(&h[2]),
        })
    };
    let hub_orders: Vec<usize> = (1..=r.hub.force[0].amplitudes.len()).collect();
    let span: Vec<Value> = r
        .nodes
        .iter()
        .map(|x| {
            json!({
                "s": x.s,
                "u_z": signal(&x.displacement[2]),
                "flap_bending": periodic::load_signal(&x.internal[4]),
                "lag_bending": periodic::load_signal(&x.internal[5]),
                "torque": periodic::load_signal(&x.internal[3]),
            })
        })
        .collect();
    let damped: Vec<Value> = res
        .damped
        .iter()
        .map(|m| {
            json!({
                "index": m.index,
                "frequency_hz": m.frequency_hz,
                "damped_frequency_hz": m.damped_frequency_hz,
                "per_rev": m.per_rev,
                "damping_ratio": m.damping_ratio,
                "kind": m.kind,
                "unstable": m.damping_ratio < 0.0,
                "stability": Verdict::of_damping_ratio(m.damping_ratio),
            })
        })
        .collect();
    let tr = &res.transfer;
    let per_rev: Vec<f64> = tr.omegas.iter().map(|w| w / r.omega).collect();
    let e = &r.estimate;
    let induced = &r.inflow.induced;
    let mut doc = json!({
        "name": case.name,
        "omega": r.omega,
        "rpm": r.omega * 30.0 / std::f64::consts::PI,
        "mu": res.mu,
        "inflow_model": res.inflow_model.name(),
        "structure": crate::modes::structure_json(case),
        "kx": induced.kx,
        "ky": induced.ky,
        "wake_skew_deg": induced.wake_skew.to_degrees(),
        "harmonics": r.orders,
        "excitation": r.excitation.name(),
        "rayleigh": {"alpha": r.rayleigh.alpha, "beta": r.rayleigh.beta},
        "tip": periodic::dofs(&r.tip),
        "r75": periodic::dofs(&r.r75),
        "def75": signal(&r.def75),
        "magnification_1p": r.magnification_1p,
        "estimate_45": {
            "def75": e.def75,
            "magnification": e.magnification,
            "u_z_steady_m": e.u_z_steady,
            "u_z_estimate_m": e.u_z,
            "u_z_harmonic_m": e.u_z_harmonic,
        },
        "root_loads": periodic::root_loads(&r.root),
        "hub_loads": {
            "harmonics": hub_orders,
            "force": xyz(&r.hub.force),
            "moment": xyz(&r.hub.moment),
        },
        "span": span,
        "damped_modes": damped,
        "transfer": {
            "omega_rad_s": tr.omegas,
            "per_rev": per_rev,
            "u_z_r75": tr.u_z,
            "f_z_r75": tr.f_z,
            "f_z_node_s": tr.f_z_s,
        },
        "warnings": res.warnings,
        "elapsed_s": res.elapsed,
    });
    stability_fields(&mut doc, &res.stability);
    doc
}

/// Puts `stable`, `stability`, `least_damped_mode` and
/// `marginal_damping_ratio` at the top of the JSON document `doc` (after
/// `name`).
pub fn stability_fields(doc: &mut Value, stability: &Stability) {
    let (Value::Object(m), Ok(Value::Object(fields))) = (&*doc, serde_json::to_value(stability))
    else {
        return;
    };
    let mut out = serde_json::Map::with_capacity(m.len() + fields.len());
    let mut fields = Some(fields);
    for (k, v) in m {
        out.insert(k.clone(), v.clone());
        if k == "name" {
            out.extend(fields.take().into_iter().flatten());
        }
    }
    out.extend(fields.into_iter().flatten());
    *doc = Value::Object(out);
}

/// "marginal (least-damped mode 5, torsion, ... damping ratio +0.0002; ...)".
pub fn stability_text(s: &Stability) -> String {
    let limit = liftprop::stability::MARGINAL_DAMPING_RATIO;
    match &s.least_damped_mode {
        None => format!("{} (no damped modes)", s.verdict),
        Some(m) => format!(
            "{} (least-damped mode {}, {}, {:.2} Hz, damping ratio {:+.4}; \
             marginal below |ζ| = {limit})",
            s.verdict, m.index, m.kind, m.frequency_hz, m.damping_ratio
        ),
    }
}

fn print_tables(case: &Case, res: &Results) -> anyhow::Result<()> {
    let r = &res.r;
    let n = r.orders.len();
    let induced = &r.inflow.induced;
    outln!(
        "harmonic response (paper §4.2–4.4) about the steady aeroelastic state, 1P..{n}P: \
         Ω = {} rad/s ({:.1} rpm), μ = {:.4}, inflow model {} (k_x = {:.3}, k_y = {:.3}, \
         wake skew X = {:.1}°)",
        r.omega,
        r.omega * 30.0 / std::f64::consts::PI,
        res.mu,
        res.inflow_model.name(),
        induced.kx,
        induced.ky,
        induced.wake_skew.to_degrees()
    );
    outln!(
        "{}: Rayleigh damping α = {:.4} 1/s, β = {:.3e} s; x(Ψ) = mean + Σ amplitude·cos(iΨ + phase)",
        case.name,
        r.rayleigh.alpha,
        r.rayleigh.beta
    );
    if let Some(note) = r.excitation.note() {
        outln!("note: {note}");
    }
    outln!();

    // Displacements per harmonic.
    out!("{}", periodic::deflection_table(periodic(r)).render());
    outln!();

    // DEF₇₅, magnification, estimate (45).
    let def1 = r.def75.amplitudes.first().map_or(0.0, |a| a.norm());
    outln!(
        "DEF₇₅ (44): mean {:.4}, 1P amplitude {:.4} (phase {}°)",
        r.def75.mean,
        def1,
        phase_cell(&r.def75, 0)
    );
    outln!(
        "1P dynamic magnification of u_z at 75 % radius: H(Ω)₇₅ = {:.3}",
        r.magnification_1p
    );
    let e = &r.estimate;
    outln!(
        "estimate (45): u_z,75 ≈ DEF·H·u_z,std = {:.4} · {:.3} · {:.3} mm = {:.3} mm \
         (full harmonic solution: {:.3} mm)",
        e.def75,
        e.magnification,
        1e3 * e.u_z_steady.abs(),
        1e3 * e.u_z,
        1e3 * e.u_z_harmonic
    );
    let (omegas, magnitude) = (&res.transfer.omegas, &res.transfer.u_z);
    if let Some((k, peak)) = magnitude
        .iter()
        .enumerate()
        .filter(|(_, m)| m.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
    {
        outln!(
            "transfer function |H(ω)|/|H(0)| of u_z,75 for the 1P load, 0..{}P: peak {:.3} at \
             {:.3} per rev ({:.2} Hz)",
            n + 1,
            peak,
            omegas[k] / r.omega,
            omegas[k] / std::f64::consts::TAU
        );
    }
    outln!();

    // Root loads.
    out!("{}", periodic::root_load_table(periodic(r)).render());
    outln!();

    // Hub loads.
    let orders = r.hub.force[0].amplitudes.len();
    let mut header: Vec<String> = [
        format!("hub load ({} blades, fixed frame)", case.rotor.blades),
        "unit".into(),
        "mean".into(),
    ]
    .into();
    header.extend((1..=orders).map(|i| format!("{i}P")));
    let hdr: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut numeric = vec![true; hdr.len()];
    numeric[0] = false;
    numeric[1] = false;
    let mut t = Table::new(&hdr, &numeric);
    let rows = [
        ("force F_x", &r.hub.force[0], "N"),
        ("force F_y", &r.hub.force[1], "N"),
        ("force F_z (thrust)", &r.hub.force[2], "N"),
        ("moment M_x", &r.hub.moment[0], "N m"),
        ("moment M_y", &r.hub.moment[1], "N m"),
        ("moment M_z", &r.hub.moment[2], "N m"),
    ];
    for (label, h, unit) in rows {
        let mut row = vec![
            label.to_string(),
            unit.to_string(),
            format!("{:.2}", h.mean),
        ];
        row.extend(h.amplitudes.iter().map(|a| format!("{:.2}", a.norm())));
        t.row(row);
    }
    out!("{}", t.render());
    outln!();

    // Damped aeroelastic modes.
    outln!("damped aeroelastic modes (M, C_R + C_AE, K_std + K_AE in the natural modes):");
    let mut t = Table::new(
        &[
            "mode",
            "f [Hz]",
            "f_d [Hz]",
            "per rev",
            "damping ratio",
            "kind",
            "",
        ],
        &[true, true, true, true, true, false, false],
    );
    for m in &res.damped {
        t.row(vec![
            m.index.to_string(),
            format!("{:.2}", m.frequency_hz),
            format!("{:.2}", m.damped_frequency_hz),
            format!("{:.3}", m.per_rev),
            format!("{:.4}", m.damping_ratio),
            m.kind.to_string(),
            match Verdict::of_damping_ratio(m.damping_ratio) {
                Verdict::Unstable => "UNSTABLE".into(),
                Verdict::Marginal => "marginal".into(),
                Verdict::Stable => String::new(),
            },
        ]);
    }
    out!("{}", t.render());
    outln!("stability: {}", stability_text(&res.stability));
    outln!();
    outln!("harmonic solution in {:.3} s", res.elapsed);
    if !res.warnings.is_empty() {
        outln!("{} warning(s) on stderr", res.warnings.len());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonics_flag_is_checked() {
        let case = Case::example(&[]).unwrap();
        assert_eq!(options(&case, None).unwrap().harmonics, 5);
        assert_eq!(options(&case, Some(3)).unwrap().harmonics, 3);
        for bad in [0, 36, 51] {
            let e = options(&case, Some(bad)).unwrap_err();
            assert!(e.0.contains("--harmonics"), "{}", e.0);
        }
        assert!(options(&case, Some(35)).is_ok());
    }

    #[test]
    fn flap_shear_probe_at_1p_is_the_internal_load_of_the_response() {
        let case = Case::example(&[]).unwrap();
        let setup = Setup::new(&case).unwrap();
        let (r, _) = solve(&case, &setup, HarmonicOptions::from_case(&case)).unwrap();
        let omega = case.operating.omega;
        let (s, probe) = flap_shear_probe(&case, &setup.model, &setup.state, &r);
        let f = probe(omega, &r.system.solve(omega, &r.loads[0]).unwrap());
        let node = setup.model.node_s().iter().position(|&x| x == s).unwrap();
        let want = r.nodes[node].internal[2].amplitudes[0];
        assert!((s - 0.75 * case.rotor.radius).abs() < 0.05, "{s}");
        assert!(
            (f - want).norm() <= 1e-9 * want.norm().max(1e-12),
            "{f} vs {want}"
        );
    }
}
