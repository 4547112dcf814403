//! `liftprop transient`: the time-marching reference (section 5.2 of the
//! paper) about the steady aeroelastic state, Fourier-analysed over its
//! converged last revolution into the form of the harmonic result.

use clap::ValueEnum;
use liftprop::case::Case;
use liftprop::harmonic::{self, HarmonicOptions};
use liftprop::stability::Stability;
use liftprop::transient::{self, Aero, TransientError, TransientOptions, TransientResponse};
use serde_json::{Value, json};

use crate::BadInput;
use crate::periodic::{self, Periodic, Setup};

/// Fewest time steps per revolution `--steps` accepts.
pub const MIN_STEPS: usize = 36;

/// `--aero`: the aerodynamics of the time marching.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AeroArg {
    /// The nonlinear quasi-steady section model with the polars (c_l, c_d,
    /// c_m at the instantaneous α, Re and Mach).
    Full,
    /// The harmonic method's own approximations (linear lift curve, lift
    /// only), so that the two methods can be checked term by term.
    Linear,
}

impl AeroArg {
    pub fn aero(self) -> Aero {
        match self {
            AeroArg::Full => Aero::Full,
            AeroArg::Linear => Aero::Linear,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            AeroArg::Full => "full",
            AeroArg::Linear => "linear",
        }
    }

    fn description(self) -> &'static str {
        match self {
            AeroArg::Full => "full (polars: c_l, c_d, c_m at the instantaneous α, Re, M)",
            AeroArg::Linear => "linear (the harmonic method's approximations: c_lα, lift only)",
        }
    }
}

/// The options of the case with `--aero` and `--steps`, checked.
pub fn options(
    case: &Case,
    aero: AeroArg,
    steps: Option<usize>,
) -> Result<TransientOptions, BadInput> {
    let mut options = TransientOptions::from_case(case);
    options.aero = aero.aero();
    if let Some(n) = steps {
        let h = options.harmonics;
        if n < MIN_STEPS {
            return Err(BadInput(format!(
                "--steps {n}: expected at least {MIN_STEPS} time steps per revolution"
            )));
        }
        if n <= 2 * h {
            return Err(BadInput(format!(
                "--steps {n}: {n} steps per revolution cannot resolve analysis.harmonics = \
                 {h} harmonics; expected more than 2 x harmonics = {} steps",
                2 * h
            )));
        }
        options.steps_per_revolution = n;
    }
    Ok(options)
}

/// The transient response about the steady state of `setup`, and the
/// seconds the time marching took. A run that does not become periodic is
/// an error that says why, from the damped aeroelastic modes (a marginal or
/// unstable mode, or none).
pub fn solve(
    case: &Case,
    setup: &Setup,
    options: TransientOptions,
) -> anyhow::Result<(TransientResponse, f64)> {
    let t = std::time::Instant::now();
    match transient::solve(
        case,
        &setup.airfoils,
        &setup.model,
        &setup.state,
        &setup.modes,
        options,
    ) {
        Ok(r) => Ok((r, t.elapsed().as_secs_f64())),
        Err(e @ TransientError::NotPeriodic { revolutions, .. }) => {
            let why = match stability(case, setup) {
                Ok(s) => s.not_periodic_reason(revolutions),
                Err(x) => format!("the damped aeroelastic modes could not be computed: {x:#}"),
            };
            Err(anyhow::anyhow!("{e}; {why}"))
        }
        Err(e) => Err(e.into()),
    }
}

/// The stability of the harmonic method's linearised system about the
/// steady state of `setup` (its damped aeroelastic modes).
pub fn stability(case: &Case, setup: &Setup) -> anyhow::Result<Stability> {
    let (r, _) = crate::harmonic::solve(case, setup, HarmonicOptions::from_case(case))?;
    let damped = harmonic::aeroelastic_modes(&r.system, &setup.modes, case.operating.omega)?;
    Ok(Stability::of(&damped))
}

/// The tip, r75 and root signals of a transient response.
pub fn periodic(r: &TransientResponse) -> Periodic<'_> {
    Periodic {
        tip: &r.tip,
        r75: &r.r75,
        root: &r.root,
    }
}

/// Exit 2 unless the case rotates.
pub fn need_rotation(case: &Case, command: &str) -> Result<(), BadInput> {
    periodic::need_rotation(
        case,
        command,
        "the time marching runs over revolutions of the rotor",
    )
}

pub fn run(case: &Case, aero: AeroArg, steps: Option<usize>, as_json: bool) -> anyhow::Result<()> {
    need_rotation(case, "transient")?;
    let options = options(case, aero, steps)?;
    let setup = Setup::new(case)?;
    let warnings = setup.warnings();
    for w in &warnings {
        errln!("warning: {w}");
    }
    let (r, elapsed) = solve(case, &setup, options)?;
    if as_json {
        let v = to_json(case, aero, &r, elapsed, &warnings);
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_tables(case, aero, &r, elapsed)?;
    }
    Ok(())
}

/// The JSON document of `transient --json`.
pub fn to_json(
    case: &Case,
    aero: AeroArg,
    r: &TransientResponse,
    elapsed: f64,
    warnings: &[String],
) -> Value {
    let p = periodic(r);
    let steps = r.steps_per_revolution;
    let history: Vec<Value> = r
        .tip_history
        .iter()
        .enumerate()
        .map(|(j, u)| {
            json!({
                "psi_deg": 360.0 * (j + 1) as f64 / steps as f64,
                "u_x": u[0],
                "u_y": u[1],
                "u_z": u[2],
            })
        })
        .collect();
    let mut m = serde_json::Map::new();
    m.insert("name".into(), json!(case.name));
    m.insert("omega".into(), json!(r.omega));
    m.insert("rpm".into(), json!(r.omega * 30.0 / std::f64::consts::PI));
    m.insert("aero".into(), json!(aero.name()));
    m.insert("steps_per_revolution".into(), json!(steps));
    m.insert("harmonics".into(), json!(p.orders()));
    p.json_fields(&mut m);
    m.insert("excitation".into(), json!(r.excitation.name()));
    m.insert("revolutions".into(), json!(r.revolutions));
    m.insert("converged".into(), json!(r.converged));
    m.insert("change".into(), json!(r.change));
    m.insert("newton_iterations".into(), json!(r.newton_iterations));
    m.insert("tip_history".into(), Value::Array(history));
    m.insert("warnings".into(), json!(warnings));
    m.insert("elapsed_s".into(), json!(elapsed));
    Value::Object(m)
}

/// The run in one line: aerodynamics, steps, revolutions, change.
pub fn summary(aero: AeroArg, r: &TransientResponse) -> String {
    if let Some(note) = r.excitation.note() {
        return format!("aero {}, no time marching: {note}", aero.description());
    }
    format!(
        "aero {}, {} steps per revolution, {} after {} revolutions (last change {:.2e} of \
         the scale of the tip motion), {:.2} Newton iterations per step",
        aero.description(),
        r.steps_per_revolution,
        if r.converged {
            "periodic"
        } else {
            "NOT periodic"
        },
        r.revolutions,
        r.change,
        r.newton_iterations
    )
}

fn print_tables(
    case: &Case,
    aero: AeroArg,
    r: &TransientResponse,
    elapsed: f64,
) -> anyhow::Result<()> {
    let p = periodic(r);
    outln!(
        "transient response (paper §5.2, Newmark average acceleration) about the steady \
         aeroelastic state, Fourier analysis of the last revolution, 1P..{}P: Ω = {} rad/s \
         ({:.1} rpm)",
        p.orders().len(),
        r.omega,
        r.omega * 30.0 / std::f64::consts::PI
    );
    outln!("{}: {}", case.name, summary(aero, r));
    outln!("x(Ψ) = mean + Σ amplitude·cos(iΨ + phase)");
    outln!();
    out!("{}", periodic::deflection_table(p).render());
    outln!();
    out!("{}", periodic::root_load_table(p).render());
    outln!();
    outln!("transient solution in {:.3} s", elapsed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use liftprop::case::Override;

    #[test]
    fn steps_flag_is_checked() {
        let case = Case::example(&[]).unwrap();
        let o = options(&case, AeroArg::Linear, None).unwrap();
        assert_eq!(o.steps_per_revolution, 360);
        assert_eq!(o.aero, Aero::Linear);
        assert_eq!(
            options(&case, AeroArg::Full, None).unwrap().aero,
            Aero::Full
        );
        assert_eq!(
            options(&case, AeroArg::Full, Some(72))
                .unwrap()
                .steps_per_revolution,
            72
        );
        for bad in [0, 10, 35] {
            let e = options(&case, AeroArg::Full, Some(bad)).unwrap_err();
            assert!(e.0.contains("--steps"), "{}", e.0);
        }
        // 20 harmonics need more than 40 steps.
        let many = Case::example(&[Override::parse("analysis.harmonics=20").unwrap()]).unwrap();
        assert!(options(&many, AeroArg::Full, Some(40)).is_err());
        assert!(options(&many, AeroArg::Full, Some(41)).is_ok());
    }
}
