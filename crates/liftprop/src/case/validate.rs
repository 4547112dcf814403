//! From the untyped document to a validated [`Case`]: types, defaults, units,
//! ranges. Every problem found is collected, so a user fixes a file in one go.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use super::document::Document;
use super::error::{CaseError, Problem};
use super::raw::{Column, RawAirfoil, RawCase};
use super::{
    Airfoil, AirfoilSource, Analysis, BUILTIN_AIRFOILS, Blade, Case, Damping, Fatigue,
    Linearisation, LineariseAbout, Operating, Resonance, Rotor, SteadyInflow, StressPoint,
    Structure,
};
use crate::inflow::InflowModel;
use crate::unsteady::Unsteady;

/// Largest tip radius accepted, m.
pub const MAX_RADIUS: f64 = 100.0;

/// What a number must satisfy, with the words used to say so.
#[derive(Clone, Copy)]
enum Rule {
    Positive,
    NonNegative,
    Finite,
    /// Closed interval.
    Within(f64, f64),
}

impl Rule {
    fn check(self, v: f64, unit: &str) -> Result<(), String> {
        // The texts only for a message (a sweep validates a case per point).
        let u = || {
            if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            }
        };
        if !v.is_finite() {
            return Err(format!(
                "expected a finite number{}, got {}",
                u(),
                number(v)
            ));
        }
        match self {
            Rule::Positive if v <= 0.0 => {
                Err(format!("expected a value > 0{}, got {}", u(), number(v)))
            }
            Rule::NonNegative if v < 0.0 => {
                Err(format!("expected a value >= 0{}, got {}", u(), number(v)))
            }
            Rule::Within(a, b) if !(a..=b).contains(&v) => Err(format!(
                "expected a value within [{}, {}]{}, got {}",
                number(a),
                number(b),
                u(),
                number(v)
            )),
            _ => Ok(()),
        }
    }
}

/// A number as a user reads it: plain for ordinary sizes, with an exponent
/// for very large or small ones (`1e308`, not 309 digits).
fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Makes serde's messages speak the case file's language, and suggests the
/// nearest known key for a misspelt one.
fn friendly(message: &str) -> String {
    let first = message.lines().next().unwrap_or(message).trim();
    let mut m = first
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected an integer")
        .replace("expected u64", "expected an integer")
        .replace("expected usize", "expected an integer")
        .replace("expected a string", "expected a string (in quotes)")
        .replace("expected a sequence", "expected an array [...]")
        .replace("expected a map", "expected a table");
    // The names of the library's own types mean nothing to a user.
    if let Some(i) = m.find("expected struct Raw") {
        m = format!("{}expected a table (a [section] of keys)", &m[..i]);
    }

    if let Some(rest) = first.strip_prefix("unknown field `") {
        if let Some((bad, known)) = rest.split_once("`, expected one of ") {
            let known: Vec<&str> = known.split(", ").map(|k| k.trim_matches('`')).collect();
            if let Some(best) = known
                .iter()
                .min_by_key(|k| edit_distance(bad, k))
                .filter(|k| edit_distance(bad, k) <= 2.max(bad.len() / 3))
            {
                m = format!(
                    "unknown key `{bad}`; did you mean `{best}`? (known keys: {})",
                    known.join(", ")
                );
            } else {
                m = format!("unknown key `{bad}`; known keys: {}", known.join(", "));
            }
        } else if let Some((bad, _)) = rest.split_once('`') {
            m = format!("unknown key `{bad}`");
        }
    }
    m
}

/// Levenshtein distance, for key suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[derive(Default)]
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn problem(&mut self, key: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem::new(key, message));
    }

    /// A required value: reports it missing with what was expected.
    fn required<T>(&mut self, v: Option<T>, key: &str, expected: &str) -> Option<T> {
        if v.is_none() {
            self.problem(key, format!("missing; expected {expected}"));
        }
        v
    }

    /// Checks a number against a rule, with the unit in the message.
    fn number(&mut self, v: f64, key: &str, rule: Rule, unit: &str) -> f64 {
        if let Err(m) = rule.check(v, unit) {
            self.problem(key, m);
        }
        v
    }

    fn optional(&mut self, v: Option<f64>, default: f64, key: &str, rule: Rule, unit: &str) -> f64 {
        match v {
            Some(x) => self.number(x, key, rule, unit),
            None => default,
        }
    }

    fn integer(&mut self, v: i64, key: &str, min: i64, max: i64) -> usize {
        if v < min || v > max {
            self.problem(
                key,
                format!("expected an integer within [{min}, {max}], got {v}"),
            );
        }
        v.clamp(min, max) as usize
    }

    /// A station column broadcast to `n` stations, each entry checked.
    fn column(
        &mut self,
        col: Option<&Column<f64>>,
        key: &str,
        n: usize,
        rule: Rule,
        unit: &str,
        default: Option<f64>,
    ) -> Vec<f64> {
        let Some(col) = col else {
            return match default {
                Some(d) => vec![d; n],
                None => {
                    self.problem(
                        key,
                        format!(
                            "missing; expected {unit} at every station: an array of {n} numbers \
                             or one number for all"
                        ),
                    );
                    vec![1.0; n]
                }
            };
        };
        if let Some(len) = col.len() {
            if len != n {
                self.problem(
                    key,
                    format!(
                        "has {len} entries, expected {n} (one per station of blade.r) or a \
                         single number for all stations"
                    ),
                );
                return vec![1.0; n];
            }
        }
        let v = col.expand(n);
        for (i, &x) in v.iter().enumerate() {
            // The key's text only for a message.
            if rule.check(x, unit).is_ok() {
                continue;
            }
            let k = match col {
                Column::One(_) => key.to_string(),
                Column::Many(_) => format!("{key}[{i}]"),
            };
            let before = self.problems.len();
            self.number(x, &k, rule, unit);
            // One message for a scalar broadcast to all stations.
            if matches!(col, Column::One(_)) && self.problems.len() > before {
                break;
            }
        }
        v
    }
}

pub(crate) fn case_from_document(doc: &Document, base_dir: &Path) -> Result<Case, CaseError> {
    // Values of the wrong type, all of them: each one found is removed from
    // a copy of the tree and the typing tried again, so that a file with
    // three wrong values gets three problems in one message.
    // (The tree is copied for the removals only when a value is wrong: a
    // sweep types a case per point.)
    let mut wrong: Vec<Problem> = Vec::new();
    let typed = |table: toml::Value| serde_path_to_error::deserialize::<_, RawCase>(table);
    let raw: Option<RawCase> = match typed(toml::Value::Table(doc.table().clone())) {
        Ok(raw) => Some(raw),
        Err(first) => {
            let mut table = doc.table().clone();
            let mut e = first;
            loop {
                let path = e.path().to_string();
                let key = if path == "." { String::new() } else { path };
                let removed = wrong.len() < 100 && super::document::remove_key(&mut table, &key);
                wrong.push(Problem::new(key, friendly(&e.into_inner().to_string())));
                if !removed {
                    break None;
                }
                match typed(toml::Value::Table(table.clone())) {
                    Ok(raw) => break Some(raw),
                    Err(next) => e = next,
                }
            }
        }
    };
    let mut c = Checker::default();
    let Some(raw) = raw else {
        return Err(doc.located(wrong));
    };
    let case = check(&mut c, raw, base_dir);
    if !wrong.is_empty() {
        // The other problems, but not those of the removed values (which
        // would be "missing").
        let bare = |k: &str| k.split('[').next().unwrap_or(k).to_string();
        let mut removed: Vec<String> = wrong.iter().map(|p| bare(&p.key)).collect();
        // A misspelt key leaves the key it was meant to be "missing": the
        // "did you mean" of the first problem says it already.
        for p in &wrong {
            if let Some(best) = p
                .message
                .split("did you mean `")
                .nth(1)
                .and_then(|t| t.split('`').next())
            {
                let key = bare(&p.key);
                let parent = key.rsplit_once('.').map_or("", |(a, _)| a);
                removed.push(if parent.is_empty() {
                    best.to_string()
                } else {
                    format!("{parent}.{best}")
                });
            }
        }
        let own = |k: &str| {
            let k = bare(k);
            removed.iter().any(|r| {
                k == *r || k.starts_with(&format!("{r}.")) || r.starts_with(&format!("{k}."))
            })
        };
        wrong.extend(c.problems.into_iter().filter(|p| !own(&p.key)));
        return Err(doc.located(wrong));
    }
    if c.problems.is_empty() {
        overflow(&mut c, &case);
    }
    if c.problems.is_empty() {
        Ok(case)
    } else {
        Err(doc.located(c.problems))
    }
}

fn check(c: &mut Checker, raw: RawCase, base_dir: &Path) -> Case {
    let name = raw.name.unwrap_or_else(|| "unnamed case".to_string());

    // [rotor]
    let r = c
        .required(
            raw.rotor,
            "rotor",
            "a [rotor] section with blades and radius",
        )
        .unwrap_or_default();
    let blades = c
        .required(
            r.blades,
            "rotor.blades",
            "the number of blades, an integer >= 1",
        )
        .map_or(2, |b| c.integer(b, "rotor.blades", 1, 64));
    let before = c.problems.len();
    let radius = c
        .required(r.radius, "rotor.radius", "the tip radius R in m, > 0")
        .map_or(1.0, |v| c.number(v, "rotor.radius", Rule::Positive, "m"));
    if radius.is_finite() && radius > MAX_RADIUS {
        c.problem(
            "rotor.radius",
            format!(
                "expected a tip radius of at most {MAX_RADIUS} m (propellers and rotors; the \
                 tip speed, disk area and loads of larger ones overflow or are not physical), \
                 got {}",
                number(radius)
            ),
        );
    }
    // Checks against R only with a valid R: a wrong radius is reported once,
    // not again by every station and offset measured against it.
    let radius_ok = c.problems.len() == before;
    let hub_radius = c.optional(
        r.hub_radius,
        0.0,
        "rotor.hub_radius",
        if radius_ok {
            Rule::Within(0.0, radius)
        } else {
            Rule::NonNegative
        },
        "m, from 0 to below rotor.radius",
    );
    if radius_ok && hub_radius == radius {
        c.problem(
            "rotor.hub_radius",
            format!("must be below rotor.radius = {radius} m, got {hub_radius}"),
        );
    }
    let precone = c.optional(
        r.precone_deg,
        0.0,
        "rotor.precone_deg",
        Rule::Within(-45.0, 45.0),
        "deg",
    );
    let collective = c.optional(
        r.collective_deg,
        0.0,
        "rotor.collective_deg",
        Rule::Within(-90.0, 90.0),
        "deg",
    );
    let rotor = Rotor {
        blades,
        radius,
        hub_radius,
        precone: precone.to_radians(),
        collective: collective.to_radians(),
    };

    // [airfoils] first, so that [blade] can refer to them by index.
    let raw_airfoils = raw.airfoils.unwrap_or_default();
    let airfoils = check_airfoils(c, &raw_airfoils, base_dir);

    // [blade]
    let b = c
        .required(
            raw.blade,
            "blade",
            "a [blade] section with the station tables",
        )
        .unwrap_or_default();
    let r_st = match b.r.as_ref() {
        None => {
            c.problem(
                "blade.r",
                "missing; expected the station radii in m, an array increasing from root to tip",
            );
            vec![hub_radius.max(0.0), radius]
        }
        Some(Column::One(_)) => {
            c.problem(
                "blade.r",
                "expected an array of at least 2 station radii in m, got a single number",
            );
            vec![hub_radius.max(0.0), radius]
        }
        Some(Column::Many(v)) => {
            if v.len() < 2 {
                c.problem(
                    "blade.r",
                    format!("expected at least 2 stations, got {}", v.len()),
                );
            }
            for (i, &x) in v.iter().enumerate() {
                let key = format!("blade.r[{i}]");
                if let Err(m) = Rule::Finite.check(x, "m") {
                    c.problem(key, m);
                } else if radius_ok && (x < hub_radius - 1e-12 || x > radius + 1e-12) {
                    c.problem(
                        key,
                        format!(
                            "station radius {x} m lies outside [rotor.hub_radius, rotor.radius] \
                             = [{hub_radius}, {radius}] m"
                        ),
                    );
                } else if i > 0 && x <= v[i - 1] {
                    c.problem(
                        key,
                        format!(
                            "station radii must increase strictly from root to tip: {x} m follows \
                             {} m",
                            v[i - 1]
                        ),
                    );
                }
            }
            v.clone()
        }
    };
    let n = r_st.len();
    let chord = c.column(
        b.chord.as_ref(),
        "blade.chord",
        n,
        Rule::Positive,
        "m",
        None,
    );
    let twist = c.column(
        b.twist_deg.as_ref(),
        "blade.twist_deg",
        n,
        Rule::Within(-90.0, 90.0),
        "deg",
        None,
    );
    let airfoil = check_airfoil_column(c, b.airfoil.as_ref(), n, &airfoils);
    let shear_center = c.column(
        b.shear_center.as_ref(),
        "blade.shear_center",
        n,
        Rule::Within(-1.0, 1.0),
        "semichords from mid-chord, within the chord",
        Some(-0.5),
    );
    let span = if radius_ok {
        Rule::Within(-radius, radius)
    } else {
        Rule::Finite
    };
    let sweep = c.column(b.sweep.as_ref(), "blade.sweep", n, span, "m", Some(0.0));
    let prebend = c.column(b.prebend.as_ref(), "blade.prebend", n, span, "m", Some(0.0));
    let pos = Rule::Positive;
    let mass = c.column(b.mass.as_ref(), "blade.mass", n, pos, "kg/m", None);
    let ea = c.column(b.ea.as_ref(), "blade.ea", n, pos, "N", None);
    let ei_flap = c.column(b.ei_flap.as_ref(), "blade.ei_flap", n, pos, "N m^2", None);
    let ei_edge = c.column(b.ei_edge.as_ref(), "blade.ei_edge", n, pos, "N m^2", None);
    let gj = c.column(b.gj.as_ref(), "blade.gj", n, pos, "N m^2", None);
    let ga_flap = b
        .ga_flap
        .as_ref()
        .map(|col| c.column(Some(col), "blade.ga_flap", n, pos, "N", None));
    let ga_edge = b
        .ga_edge
        .as_ref()
        .map(|col| c.column(Some(col), "blade.ga_edge", n, pos, "N", None));
    let polar_inertia = c.column(
        b.polar_inertia.as_ref(),
        "blade.polar_inertia",
        n,
        pos,
        "kg m",
        None,
    );
    let nonneg = Rule::NonNegative;
    let rotary_inertia_flap = c.column(
        b.rotary_inertia_flap.as_ref(),
        "blade.rotary_inertia_flap",
        n,
        nonneg,
        "kg m",
        Some(0.0),
    );
    let rotary_inertia_edge = c.column(
        b.rotary_inertia_edge.as_ref(),
        "blade.rotary_inertia_edge",
        n,
        nonneg,
        "kg m",
        Some(0.0),
    );
    let cg_offset = c.column(
        b.cg_offset.as_ref(),
        "blade.cg_offset",
        n,
        Rule::Finite,
        "m",
        Some(0.0),
    );
    for (i, (&e, &ch)) in cg_offset.iter().zip(&chord).enumerate() {
        let key = match b.cg_offset {
            Some(Column::Many(_)) => format!("blade.cg_offset[{i}]"),
            _ => "blade.cg_offset".to_string(),
        };
        if e.is_finite() && ch > 0.0 && e.abs() > ch {
            c.problem(
                key,
                format!("|cg_offset| = {} m exceeds the chord {ch} m", e.abs()),
            );
            break;
        }
        // polar_inertia is about the shear centre, so it holds the offset
        // mass's own m e²: the inertia about the c.g., polar_inertia − m e²,
        // must be positive, or the section's (and the element's) mass
        // matrix is not positive definite.
        let (m, ip) = (mass[i], polar_inertia[i]);
        if e.is_finite() && m > 0.0 && ip > 0.0 && m * e * e >= ip {
            c.problem(
                key,
                format!(
                    "a centre of mass {e} m from the shear centre needs blade.polar_inertia \
                     (about the shear centre, which includes mass·cg_offset²) above \
                     mass·cg_offset² = {:.4e} kg m at station {i} (r = {} m), got {ip:.4e} kg m; \
                     expected |cg_offset| < √(polar_inertia/mass) = {:.4} m there",
                    m * e * e,
                    r_st[i],
                    (ip / m).sqrt()
                ),
            );
            break;
        }
    }
    let tension_center_offset = c.column(
        b.tension_center_offset.as_ref(),
        "blade.tension_center_offset",
        n,
        Rule::Finite,
        "m",
        Some(0.0),
    );
    for (i, (&e, &ch)) in tension_center_offset.iter().zip(&chord).enumerate() {
        if e.is_finite() && ch > 0.0 && e.abs() > ch {
            let key = match b.tension_center_offset {
                Some(Column::Many(_)) => format!("blade.tension_center_offset[{i}]"),
                _ => "blade.tension_center_offset".to_string(),
            };
            c.problem(
                key,
                format!(
                    "|tension_center_offset| = {} m exceeds the chord {ch} m",
                    e.abs()
                ),
            );
            break;
        }
    }
    let tension_radius_of_gyration = b.tension_radius_of_gyration.as_ref().map(|col| {
        c.column(
            Some(col),
            "blade.tension_radius_of_gyration",
            n,
            Rule::NonNegative,
            "m",
            None,
        )
    });
    let blade = Blade {
        twist: twist.iter().map(|t| t.to_radians()).collect(),
        r: r_st,
        chord,
        airfoil,
        shear_center,
        sweep,
        prebend,
        mass,
        ea,
        ei_flap,
        ei_edge,
        gj,
        ga_flap,
        ga_edge,
        polar_inertia,
        rotary_inertia_flap,
        rotary_inertia_edge,
        cg_offset,
        tension_center_offset,
        tension_radius_of_gyration,
    };

    // [operating]
    let o = c
        .required(
            raw.operating,
            "operating",
            "an [operating] section with omega (or rpm) and v_inf",
        )
        .unwrap_or_default();
    let omega = match (o.omega, o.rpm) {
        (Some(_), Some(_)) => {
            c.problem(
                "operating.rpm",
                "give either omega (rad/s) or rpm, not both",
            );
            0.0
        }
        (Some(w), None) => c.number(w, "operating.omega", Rule::NonNegative, "rad/s"),
        (None, Some(n)) => {
            c.number(
                n,
                "operating.rpm",
                Rule::NonNegative,
                "revolutions per minute",
            ) * PI
                / 30.0
        }
        (None, None) => {
            c.problem(
                "operating.omega",
                "missing; expected the rotor speed in rad/s, >= 0 (or operating.rpm)",
            );
            0.0
        }
    };
    let v_inf = c
        .required(o.v_inf, "operating.v_inf", "the flight speed in m/s, >= 0")
        .map_or(0.0, |v| {
            c.number(v, "operating.v_inf", Rule::NonNegative, "m/s")
        });
    let alpha_h = c.optional(
        o.alpha_h_deg,
        0.0,
        "operating.alpha_h_deg",
        Rule::Within(-90.0, 90.0),
        "deg",
    );
    let rho = c.optional(o.rho, 1.225, "operating.rho", Rule::NonNegative, "kg/m^3");
    let speed_of_sound = c.optional(
        o.speed_of_sound,
        340.3,
        "operating.speed_of_sound",
        Rule::Positive,
        "m/s",
    );
    let kinematic_viscosity = c.optional(
        o.kinematic_viscosity,
        1.46e-5,
        "operating.kinematic_viscosity",
        Rule::Positive,
        "m^2/s",
    );
    let operating = Operating {
        omega,
        v_inf,
        alpha_h: alpha_h.to_radians(),
        rho,
        speed_of_sound,
        kinematic_viscosity,
    };

    // [structure]
    let s = raw.structure.unwrap_or_default();
    let elements = s
        .elements
        .map_or(20, |e| c.integer(e, "structure.elements", 1, 2000));
    let damping = match (s.damping_ratio, s.alpha, s.beta) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            c.problem(
                "structure.damping_ratio",
                "give either damping_ratio or Rayleigh alpha/beta, not both",
            );
            Damping::Ratio(0.0)
        }
        (Some(z), None, None) => Damping::Ratio(c.number(
            z,
            "structure.damping_ratio",
            Rule::Within(0.0, 0.99),
            "fraction of critical damping",
        )),
        (None, None, None) => Damping::Ratio(0.01),
        (None, a, b) => Damping::Rayleigh {
            alpha: c.optional(a, 0.0, "structure.alpha", Rule::NonNegative, "1/s"),
            beta: c.optional(b, 0.0, "structure.beta", Rule::NonNegative, "s"),
        },
    };
    let linearise_about = match s.linearise_about.as_deref() {
        None | Some("undeformed") => LineariseAbout::Undeformed,
        Some("deformed") => LineariseAbout::Deformed,
        Some(other) => {
            c.problem(
                "structure.linearise_about",
                format!(
                    "unknown geometry `{other}`; expected \"undeformed\" (the default) or \"deformed\""
                ),
            );
            LineariseAbout::Undeformed
        }
    };
    let structure = Structure {
        elements,
        damping,
        linearise_about,
    };

    // [analysis]
    let a = raw.analysis.unwrap_or_default();
    let harmonics = a
        .harmonics
        .map_or(5, |h| c.integer(h, "analysis.harmonics", 1, 50));
    let azimuth_points = a
        .azimuth_points
        .map_or(72, |p| c.integer(p, "analysis.azimuth_points", 4, 100_000));
    if azimuth_points <= 2 * harmonics {
        c.problem(
            "analysis.azimuth_points",
            format!(
                "{azimuth_points} points per revolution cannot resolve {harmonics} harmonics: \
                 expected more than 2 x harmonics = {}",
                2 * harmonics
            ),
        );
    }
    let sections = a
        .sections
        .map_or(40, |n| c.integer(n, "analysis.sections", 2, 2000));
    let steady_inflow = match a.steady_inflow.as_deref() {
        None | Some("uniform") => SteadyInflow::Uniform,
        Some("bemt") => SteadyInflow::Bemt,
        Some(other) => {
            c.problem(
                "analysis.steady_inflow",
                format!("unknown inflow model `{other}`; expected \"uniform\" (the paper's (28)) or \"bemt\""),
            );
            SteadyInflow::Uniform
        }
    };
    let inflow_model = match a.inflow_model.as_deref() {
        None | Some("drees") => InflowModel::Drees,
        Some("coleman") => InflowModel::Coleman,
        Some("white-blake") => InflowModel::WhiteBlake,
        Some("pitt-peters") => InflowModel::PittPeters,
        Some(other) => {
            c.problem(
                "analysis.inflow_model",
                format!(
                    "unknown inflow model `{other}`; expected \"drees\" (the paper's (26), the \
                     default), \"coleman\", \"white-blake\" or \"pitt-peters\""
                ),
            );
            InflowModel::Drees
        }
    };
    let linearisation = match a.linearisation.as_deref() {
        None | Some("exact") => Linearisation::Exact,
        Some("paper") => Linearisation::Paper,
        Some(other) => {
            c.problem(
                "analysis.linearisation",
                format!(
                    "unknown linearisation `{other}`; expected \"exact\" (the full section \
                     model, the default) or \"paper\" (the paper's approximations (13)-(42))"
                ),
            );
            Linearisation::Exact
        }
    };
    let periodic_coupling = a.periodic_coupling.unwrap_or(false);
    if periodic_coupling && linearisation == Linearisation::Paper {
        c.problem(
            "analysis.periodic_coupling",
            "true needs analysis.linearisation = \"exact\": the paper's linearisation has \
             constant coefficients, nothing couples its harmonics",
        );
    }
    let unsteady = match a.unsteady.as_deref() {
        Some("quasi-steady") => Unsteady::QuasiSteady,
        Some("theodorsen") => Unsteady::Theodorsen,
        None | Some("jones") => Unsteady::Jones,
        Some(other) => {
            c.problem(
                "analysis.unsteady",
                format!(
                    "unknown section aerodynamics `{other}`; expected \"jones\" (Jones's \
                     two-state approximation of C(k), the default), \"theodorsen\" (C(k) and the \
                     apparent-mass loads) or \"quasi-steady\" (the paper's)"
                ),
            );
            Unsteady::Jones
        }
    };
    let analysis = Analysis {
        harmonics,
        azimuth_points,
        sections,
        steady_inflow,
        inflow_model,
        linearisation,
        periodic_coupling,
        unsteady,
    };

    // [stress] and [fatigue]
    let mut stress_points = Vec::new();
    if let Some(points) = raw.stress.and_then(|s| s.points) {
        for (pname, p) in points {
            let key = |k: &str| format!("stress.points.{pname}.{k}");
            let y = c.column(p.y.as_ref(), &key("y"), n, Rule::Finite, "m", None);
            let z = c.column(p.z.as_ref(), &key("z"), n, Rule::Finite, "m", None);
            let modulus = c.column(
                p.modulus.as_ref(),
                &key("modulus"),
                n,
                Rule::Positive,
                "Pa",
                None,
            );
            for (i, ((&yi, &zi), &ch)) in y.iter().zip(&z).zip(&blade.chord).enumerate() {
                // A bad chord is reported on its own.
                if ch > 0.0 && yi.hypot(zi) > ch {
                    c.problem(
                        format!("stress.points.{pname}"),
                        format!(
                            "the point (y, z) = ({yi}, {zi}) m at station {i} lies more than a \
                             chord ({ch} m) from the shear centre"
                        ),
                    );
                    break;
                }
            }
            stress_points.push(StressPoint {
                name: pname,
                y,
                z,
                modulus,
            });
        }
    }
    let fatigue = raw.fatigue.map(|f| {
        let su = c.required(
            f.ultimate_strength,
            "fatigue.ultimate_strength",
            "the ultimate strength S_u in Pa",
        );
        let se = c.required(
            f.endurance_limit,
            "fatigue.endurance_limit",
            "the endurance limit S_e in Pa at the design cycle count",
        );
        let su = su.map_or(1.0, |v| {
            c.number(v, "fatigue.ultimate_strength", Rule::Positive, "Pa")
        });
        let se = se.map_or(1.0, |v| {
            c.number(v, "fatigue.endurance_limit", Rule::Positive, "Pa")
        });
        if se > su {
            c.problem(
                "fatigue.endurance_limit",
                format!("expected S_e <= S_u = {su} Pa (the ultimate strength), got {se}"),
            );
        }
        let k = c.optional(
            f.knock_down,
            1.0,
            "fatigue.knock_down",
            Rule::Within(1e-6, 1.0),
            "",
        );
        let cycles = f
            .design_cycles
            .map(|v| c.number(v, "fatigue.design_cycles", Rule::Positive, "cycles"));
        Fatigue {
            ultimate_strength: su,
            endurance_limit: se,
            knock_down: k,
            design_cycles: cycles,
        }
    });

    // [resonance]
    let r = raw.resonance.unwrap_or_default();
    let resonance = Resonance {
        margin_pct: c.optional(
            r.margin_pct,
            crate::resonance::DEFAULT_THRESHOLD_PCT,
            "resonance.margin_pct",
            Rule::Within(0.0, 100.0),
            "%",
        ),
        orders: r.orders.map_or(crate::resonance::DEFAULT_ORDERS, |n| {
            c.integer(n, "resonance.orders", 1, 50)
        }),
    };

    Case {
        name,
        rotor,
        blade,
        airfoils,
        operating,
        structure,
        analysis,
        stress_points,
        fatigue,
        resonance,
    }
}

/// Values each within its range can still multiply beyond the range of
/// floating-point numbers (a rotor speed and radius whose tip speed, or a
/// mass whose centrifugal force, is infinite): the quantities `check`
/// derives must be finite, or the analyses would compute with infinities.
fn overflow(c: &mut Checker, case: &Case) {
    let d = case.derived();
    let quantities = [
        (
            "tip speed Ω R",
            d.tip_speed,
            "operating.omega",
            "operating.omega, rotor.radius",
        ),
        (
            "advancing-tip Mach number",
            d.advancing_tip_mach,
            "operating.speed_of_sound",
            "operating.omega, rotor.radius, operating.v_inf, operating.speed_of_sound",
        ),
        (
            "disk area π R²",
            d.disk_area,
            "rotor.radius",
            "rotor.radius",
        ),
        (
            "blade area ∫c dr",
            d.blade_area,
            "blade.chord",
            "blade.chord, blade.r",
        ),
        (
            "solidity",
            d.solidity,
            "blade.chord",
            "rotor.blades, blade.chord, rotor.radius",
        ),
        (
            "blade mass ∫m dr",
            d.blade_mass,
            "blade.mass",
            "blade.mass, blade.r",
        ),
        (
            "root centrifugal force Ω² ∫m r dr",
            d.root_centrifugal_force,
            "operating.omega",
            "operating.omega, blade.mass, blade.r",
        ),
        (
            "Reynolds number at 0.75 R",
            d.reynolds_75,
            "operating.omega",
            "operating.omega, rotor.radius, blade.chord, operating.kinematic_viscosity",
        ),
    ];
    for (what, v, key, inputs) in quantities {
        if !v.is_finite() {
            c.problem(
                key,
                format!(
                    "the {what} of this case is {v} (it follows from {inputs}): expected values \
                     whose products are finite numbers"
                ),
            );
        }
    }
}

fn check_airfoils(
    c: &mut Checker,
    raw: &BTreeMap<String, RawAirfoil>,
    base_dir: &Path,
) -> Vec<Airfoil> {
    let mut out = Vec::with_capacity(raw.len());
    for (name, a) in raw {
        let key = format!("airfoils.{name}");
        let given = [a.polars.is_some(), a.builtin.is_some(), a.model.is_some()];
        let source = match given.iter().filter(|&&g| g).count() {
            0 => {
                c.problem(
                    &key,
                    "no source: expected one of polars = [\"file.pol\", ...], builtin = \"naca4412\" \
                     or model = \"thin-airfoil\"",
                );
                None
            }
            1 => Some(()),
            _ => {
                c.problem(&key, "give only one of polars, builtin or model");
                None
            }
        };
        let thin_keys = [
            ("alpha_zero_deg", a.alpha_zero_deg),
            ("cl_alpha", a.cl_alpha),
            ("cd0", a.cd0),
            ("cm0", a.cm0),
        ];
        if a.model.is_none() {
            for (k, v) in thin_keys {
                if v.is_some() {
                    c.problem(
                        format!("{key}.{k}"),
                        "only used with model = \"thin-airfoil\"; polars give their own coefficients",
                    );
                }
            }
        }
        let source = source.and_then(|()| {
            if let Some(files) = &a.polars {
                if files.is_empty() {
                    c.problem(
                        format!("{key}.polars"),
                        "empty; expected at least one XFOIL polar file",
                    );
                }
                let mut paths = Vec::with_capacity(files.len());
                for (i, f) in files.iter().enumerate() {
                    let p = base_dir.join(f);
                    if !p.is_file() {
                        c.problem(
                            format!("{key}.polars[{i}]"),
                            format!(
                                "polar file `{f}` not found (looked for {}; relative paths are \
                                 taken from the case file's folder)",
                                p.display()
                            ),
                        );
                    }
                    paths.push(p);
                }
                Some(AirfoilSource::Polars(paths))
            } else if let Some(b) = &a.builtin {
                if BUILTIN_AIRFOILS.contains(&b.as_str()) {
                    Some(AirfoilSource::Builtin(b.clone()))
                } else {
                    c.problem(
                        format!("{key}.builtin"),
                        format!(
                            "unknown built-in polar set `{b}`; available: {}",
                            BUILTIN_AIRFOILS.join(", ")
                        ),
                    );
                    None
                }
            } else if let Some(m) = &a.model {
                if m != "thin-airfoil" {
                    c.problem(
                        format!("{key}.model"),
                        format!("unknown model `{m}`; expected \"thin-airfoil\""),
                    );
                }
                Some(AirfoilSource::ThinAirfoil {
                    alpha_zero: c
                        .optional(
                            a.alpha_zero_deg,
                            0.0,
                            &format!("{key}.alpha_zero_deg"),
                            Rule::Within(-30.0, 30.0),
                            "deg",
                        )
                        .to_radians(),
                    cl_alpha: c.optional(
                        a.cl_alpha,
                        2.0 * PI,
                        &format!("{key}.cl_alpha"),
                        Rule::Positive,
                        "1/rad",
                    ),
                    cd0: c.optional(a.cd0, 0.0, &format!("{key}.cd0"), Rule::NonNegative, ""),
                    cm0: c.optional(
                        a.cm0,
                        0.0,
                        &format!("{key}.cm0"),
                        Rule::Within(-1.0, 1.0),
                        "",
                    ),
                })
            } else {
                None
            }
        });
        out.push(Airfoil {
            name: name.clone(),
            source: source.unwrap_or(AirfoilSource::ThinAirfoil {
                alpha_zero: 0.0,
                cl_alpha: 2.0 * PI,
                cd0: 0.0,
                cm0: 0.0,
            }),
        });
    }
    out
}

fn check_airfoil_column(
    c: &mut Checker,
    col: Option<&Column<String>>,
    n: usize,
    airfoils: &[Airfoil],
) -> Vec<usize> {
    let defined = || {
        if airfoils.is_empty() {
            "none is defined (add an [airfoils.NAME] section)".to_string()
        } else {
            let names: Vec<&str> = airfoils.iter().map(|a| a.name.as_str()).collect();
            format!("defined: {}", names.join(", "))
        }
    };
    let Some(col) = col else {
        c.problem(
            "blade.airfoil",
            format!(
                "missing; expected an airfoil name from [airfoils] (one for all stations or one \
                 per station); {}",
                defined()
            ),
        );
        return vec![0; n];
    };
    if let Some(len) = col.len() {
        if len != n {
            c.problem(
                "blade.airfoil",
                format!("has {len} entries, expected {n} (one per station) or a single name"),
            );
            return vec![0; n];
        }
    }
    let names = col.expand(n);
    let mut out = Vec::with_capacity(n);
    for (i, name) in names.iter().enumerate() {
        match airfoils.iter().position(|a| &a.name == name) {
            Some(k) => out.push(k),
            None => {
                let key = match col {
                    Column::One(_) => "blade.airfoil".to_string(),
                    Column::Many(_) => format!("blade.airfoil[{i}]"),
                };
                c.problem(key, format!("unknown airfoil `{name}`; {}", defined()));
                out.push(0);
                if matches!(col, Column::One(_)) {
                    out.resize(n, 0);
                    break;
                }
            }
        }
    }
    out
}
