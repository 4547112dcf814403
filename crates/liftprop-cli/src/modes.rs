//! `liftprop modes` and `liftprop campbell`.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::Context;
use liftprop::beam::{BeamModel, StaticOptions, StaticSolution};
use liftprop::case::Case;
use liftprop::modal::{self, Campbell, Mode};
use serde_json::{Value, json};

use crate::table::Table;

const RPM: f64 = 30.0 / std::f64::consts::PI;

/// What the modes are taken about.
pub const STATE_VACUO: &str =
    "centrifugally loaded blade, in vacuo (rho = 0: no aerodynamic loads)";
/// What the modes are taken about when there is air.
pub const STATE_AERO: &str = "steady aeroelastic state (aerodynamic loads as static loads; \
     aerodynamic stiffness and damping not included)";

pub fn state_note(case: &Case) -> &'static str {
    if case.operating.rho > 0.0 && case.operating.omega > 0.0 {
        STATE_AERO
    } else {
        STATE_VACUO
    }
}

/// The static state the modes are taken about at rotor speed `omega`: the
/// steady aeroelastic equilibrium with air, the centrifugal state in vacuo
/// (or without rotation).
fn state_at(
    case: &Case,
    airfoils: &[liftprop::airfoil::AirfoilModel],
    model: &BeamModel,
    omega: f64,
) -> Result<liftprop::beam::StaticSolution, modal::ModalError> {
    if case.operating.rho > 0.0 && omega > 0.0 {
        let mut c = case.clone();
        c.operating.omega = omega;
        liftprop::steady::elastic(
            &c,
            airfoils,
            model,
            liftprop::steady::ElasticOptions::default(),
        )
        .map(|e| e.structure)
        .map_err(|e| modal::ModalError::State(e.to_string()))
    } else {
        Ok(model.static_equilibrium(omega, None, StaticOptions::default())?)
    }
}

/// The warning for a modal analysis that fell back to the slow dense
/// eigensolver, if it did.
pub fn method_warning(method: &modal::EigenMethod) -> Option<String> {
    match method {
        modal::EigenMethod::DenseFallback(why) => Some(format!(
            "the Krylov eigensolver could not certify its result ({why}); the modes come from \
             the dense eigensolver, which is slow for large meshes"
        )),
        _ => None,
    }
}

/// A rotor-speed range `A:B:N` in rpm: N equally spaced speeds from A to B.
#[derive(Debug, Clone, PartialEq)]
pub struct RpmRange {
    pub start: f64,
    pub end: f64,
    pub count: usize,
}

impl RpmRange {
    pub fn parse(s: &str) -> Result<RpmRange, String> {
        let parts: Vec<&str> = s.split(':').collect();
        let [a, b, n] = parts.as_slice() else {
            return Err("expected START:END:COUNT in rpm, e.g. 0:2400:25".into());
        };
        let num = |t: &str, what: &str| {
            let v = t
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{what} `{t}` is not a number (rpm)"))?;
            if v < 0.0 {
                return Err(format!(
                    "{what} {v} rpm is negative; rotor speeds are magnitudes here (a blade \
                     turning the other way has the same natural frequencies), so give speeds \
                     >= 0, e.g. 0:2000:25"
                ));
            }
            Ok(v)
        };
        let start = num(a, "START")?;
        let end = num(b, "END")?;
        let count: usize = n
            .trim()
            .parse()
            .ok()
            .filter(|&c| (1..=10_000).contains(&c))
            .ok_or_else(|| format!("COUNT `{n}` is not an integer from 1 to 10000"))?;
        if end < start {
            return Err(format!("END {end} is below START {start}"));
        }
        if count == 1 && end != start {
            return Err("COUNT 1 needs START = END".into());
        }
        Ok(RpmRange { start, end, count })
    }

    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.start];
        }
        (0..self.count)
            .map(|i| self.start + (self.end - self.start) * i as f64 / (self.count - 1) as f64)
            .collect()
    }
}

/// Tip displacement u_x, u_y, u_z, m (+ 0.0 turns a −0 into 0 for printing).
fn tip(state: &StaticSolution) -> [f64; 3] {
    let n = state.u.len();
    [
        state.u[n - 6] + 0.0,
        state.u[n - 5] + 0.0,
        state.u[n - 4] + 0.0,
    ]
}

/// The default speed range of a Campbell diagram: 0 to 1.2 x the case's
/// speed, 25 speeds.
pub fn default_range(case: &Case) -> RpmRange {
    RpmRange {
        start: 0.0,
        end: 1.2 * case.operating.omega * RPM,
        count: 25,
    }
}

/// The modes as CSV (one row per mode).
pub fn modes_csv(modes: &[Mode]) -> String {
    let mut s = String::from("index,frequency_hz,per_rev,kind,flap,lag,torsion,axial\n");
    for m in modes {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            m.index,
            m.frequency_hz,
            m.per_rev.map_or(String::new(), |p| p.to_string()),
            m.kind,
            m.energy.flap,
            m.energy.lag,
            m.energy.torsion,
            m.energy.axial
        ));
    }
    s
}

/// The structural-model choices a result was made with (case keys that
/// choose physics): `structure.linearise_about`, and whether a tension-centre
/// offset and a tension radius of gyration k_A were given (null: the default,
/// the shear centre and √(polar_inertia / mass)).
pub fn structure_json(case: &Case) -> Value {
    let b = &case.blade;
    let offset = b.tension_center_offset.iter().any(|&t| t != 0.0);
    json!({
        "linearise_about": case.structure.linearise_about.name(),
        "initial_stress": "all six resultants (axial, shear, torque, bending)",
        "tension_center_offset_m": if offset { json!(b.tension_center_offset) } else { Value::Null },
        "tension_radius_of_gyration_m": b.tension_radius_of_gyration.as_ref().map(|k| json!(k)),
    })
}

/// The JSON document of `modes --json`: the modes about `state` at `omega`.
pub fn modes_json(case: &Case, omega: f64, state: &StaticSolution, modes: &[Mode]) -> Value {
    let t = tip(state);
    let modes: Vec<_> = modes
        .iter()
        .map(|m| {
            json!({
                "index": m.index,
                "frequency_hz": m.frequency_hz,
                "per_rev": m.per_rev,
                "kind": m.kind,
                "energy": m.energy,
            })
        })
        .collect();
    json!({
        "name": case.name,
        "omega": omega,
        "rpm": omega * RPM,
        "state": state_note(case),
        "structure": structure_json(case),
        "static": {
            "iterations": state.iterations,
            "tip_deflection_m": {"x": t[0], "y": t[1], "z": t[2]},
        },
        "modes": modes,
    })
}

pub fn modes(case: &Case, count: usize, as_json: bool, csv: Option<&Path>) -> anyhow::Result<()> {
    let model = BeamModel::from_case(case);
    let omega = case.operating.omega;
    let airfoils = liftprop::airfoil::load(case)?;
    let a = modal::natural_modes_about(&model, state_at(case, &airfoils, &model, omega)?, count)?;
    if let Some(w) = method_warning(&a.method) {
        errln!("warning: {w}");
    }
    if a.modes.len() < count {
        errln!(
            "warning: --count {count}: the model has {} free DOFs ({} elements), so it has only \
             {} modes; all of them are listed",
            model.dofs(),
            model.elements().len(),
            a.modes.len()
        );
    }
    let note = state_note(case);
    if let Some(path) = csv {
        std::fs::write(path, modes_csv(&a.modes))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let t = tip(&a.state);
    if as_json {
        let v = modes_json(case, omega, &a.state, &a.modes);
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!(
        "natural modes at Ω = {omega} rad/s ({:.1} rpm) about the {note}",
        omega * RPM
    );
    outln!(
        "static tip deflection x, y, z = {:.3e}, {:.3e}, {:.3e} m ({} iterations)",
        t[0],
        t[1],
        t[2],
        a.state.iterations
    );
    outln!();
    let mut tab = Table::new(
        &[
            "mode", "f [Hz]", "per rev", "kind", "flap", "lag", "torsion", "axial",
        ],
        &[true, true, true, false, true, true, true, true],
    );
    let pct = |x: f64| format!("{:.0}%", 100.0 * x);
    for m in &a.modes {
        tab.row(vec![
            m.index.to_string(),
            format!("{:.2}", m.frequency_hz),
            m.per_rev.map_or("-".into(), |p| format!("{p:.3}")),
            m.kind.to_string(),
            pct(m.energy.flap),
            pct(m.energy.lag),
            pct(m.energy.torsion),
            pct(m.energy.axial),
        ]);
    }
    out!("{}", tab.render());
    Ok(())
}

/// A computed Campbell diagram: the speeds (rpm and rad/s) and the tracked modes.
pub struct Diagram {
    pub rpm: Vec<f64>,
    pub omegas: Vec<f64>,
    pub campbell: Campbell,
}

/// The Campbell diagram over `range` (a progress bar on stderr when it is a
/// terminal).
pub fn diagram(case: &Case, range: &RpmRange, count: usize) -> anyhow::Result<Diagram> {
    let model = BeamModel::from_case(case);
    let rpm = range.values();
    let omegas: Vec<f64> = rpm.iter().map(|r| r / RPM).collect();
    let bar = if std::io::stderr().is_terminal() && omegas.len() > 1 {
        let b = indicatif::ProgressBar::new(omegas.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "campbell {bar:40} {pos}/{len} speeds {elapsed}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let done = AtomicU64::new(0);
    let tick = || {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &bar {
            b.set_position(k);
        }
    };
    let airfoils = liftprop::airfoil::load(case)?;
    let c = modal::campbell_with(
        &model,
        &omegas,
        count,
        &|w| state_at(case, &airfoils, &model, w),
        &tick,
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(Diagram {
        rpm,
        omegas,
        campbell: c?,
    })
}

impl Diagram {
    /// Speeds at which the dense eigensolver had to stand in, for stderr.
    pub fn warnings(&self) -> Vec<String> {
        let slow = &self.campbell.dense_fallbacks;
        match slow.first() {
            None => Vec::new(),
            Some((w, why)) => vec![format!(
                "Campbell diagram: the Krylov eigensolver could not certify its result at {} of \
                 {} speeds (first at {:.0} rpm: {why}); the dense eigensolver stood in there",
                slow.len(),
                self.omegas.len(),
                w * RPM
            )],
        }
    }

    /// The diagram as CSV: one row per speed, one column per tracked mode.
    pub fn csv(&self) -> String {
        let c = &self.campbell;
        let mut s = String::from("rpm,omega_rad_s");
        for (i, m) in c.modes.iter().enumerate() {
            s.push_str(&format!(",mode{}_{}_hz", i + 1, m.kind));
        }
        s.push('\n');
        for (k, r) in self.rpm.iter().enumerate() {
            s.push_str(&format!("{r},{}", self.omegas[k]));
            for m in &c.modes {
                s.push_str(&format!(",{}", m.frequency_hz[k]));
            }
            s.push('\n');
        }
        s
    }

    /// The JSON document of `campbell --json`.
    pub fn json(&self, case: &Case) -> Value {
        json!({
            "name": case.name,
            "rpm": self.rpm,
            "omega": self.omegas,
            "state": state_note(case),
            "structure": structure_json(case),
            "modes": self.campbell.modes,
        })
    }
}

pub fn campbell(
    case: &Case,
    range: &RpmRange,
    count: usize,
    as_json: bool,
    csv: Option<&Path>,
) -> anyhow::Result<()> {
    let d = diagram(case, range, count)?;
    for w in d.warnings() {
        errln!("warning: {w}");
    }
    let note = state_note(case);
    if let Some(path) = csv {
        std::fs::write(path, d.csv()).with_context(|| format!("writing {}", path.display()))?;
    }
    if as_json {
        outln!("{}", serde_json::to_string_pretty(&d.json(case))?);
        return Ok(());
    }
    let (rpm, c) = (&d.rpm, &d.campbell);
    outln!("Campbell diagram, natural frequencies in Hz, about the {note}");
    outln!("(modes tracked from speed to speed by their shapes, not sorted by frequency)");
    outln!();
    let mut header = vec!["rpm".to_string(), "1P [Hz]".to_string()];
    header.extend(
        c.modes
            .iter()
            .enumerate()
            .map(|(i, m)| format!("{} {}", i + 1, m.kind)),
    );
    let hdr: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut tab = Table::new(&hdr, &vec![true; hdr.len()]);
    for (k, r) in rpm.iter().enumerate() {
        let mut row = vec![format!("{r:.0}"), format!("{:.2}", r / 60.0)];
        row.extend(c.modes.iter().map(|m| format!("{:.2}", m.frequency_hz[k])));
        tab.row(row);
    }
    out!("{}", tab.render());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpm_ranges() {
        let r = RpmRange::parse("0:2400:5").unwrap();
        assert_eq!(r.values(), vec![0.0, 600.0, 1200.0, 1800.0, 2400.0]);
        assert_eq!(
            RpmRange::parse("1000:1000:1").unwrap().values(),
            vec![1000.0]
        );
        for bad in ["0:100", "a:1:2", "10:5:3", "0:10:0", "-1:5:3", "0:5:1"] {
            assert!(RpmRange::parse(bad).is_err(), "{bad}");
        }
    }
}
