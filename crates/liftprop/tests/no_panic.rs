//! No input may make the case reader panic: random text and randomly mutated
//! versions of the example, in all three formats, with random `--set`
//! overrides, go through parsing and validation (and, when valid, the derived
//! quantities). Every outcome must be `Ok` or a `CaseError`.

use std::path::Path;

use liftprop::case::{Case, Document, Format, Override};
use proptest::prelude::*;

const WEIRD: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e-308",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "\"x\"",
    "[]",
    "[1, 2]",
    "[[1]]",
    "{}",
    "true",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "0.0000001",
    "\"\"",
    "null",
    "~",
];

const KEYS: &[&str] = &[
    "name",
    "rotor.blades",
    "rotor.radius",
    "rotor.hub_radius",
    "rotor.precone_deg",
    "blade.r",
    "blade.r[0]",
    "blade.r[9]",
    "blade.chord",
    "blade.chord[3]",
    "blade.airfoil",
    "blade.shear_center",
    "blade.ga_flap",
    "airfoils.naca4412.builtin",
    "airfoils.naca4412.model",
    "airfoils.naca4412.polars",
    "airfoils.other.model",
    "operating.omega",
    "operating.rpm",
    "operating.alpha_h_deg",
    "structure.elements",
    "structure.damping_ratio",
    "structure.alpha",
    "analysis.harmonics",
    "analysis.azimuth_points",
    "rotor",
    "blade",
    "unknown.key",
];

fn example_in(format: Format) -> String {
    let doc = Document::parse(liftprop::case::EXAMPLE_TOML, Format::Toml, "x").unwrap();
    match format {
        Format::Toml => liftprop::case::EXAMPLE_TOML.to_string(),
        f => f.write(doc.table()).unwrap(),
    }
}

fn read(text: &str, format: Format, overrides: &[Override]) {
    if let Ok(case) = Case::from_text(text, format, "fuzz", Path::new("."), overrides) {
        let _ = case.derived();
    }
}

fn format_strategy() -> impl Strategy<Value = Format> {
    prop_oneof![Just(Format::Toml), Just(Format::Json), Just(Format::Yaml)]
}

#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the n-th number-like token with a weird value.
    Number(usize, usize),
    /// Delete a line.
    DeleteLine(usize),
    /// Duplicate a line.
    DuplicateLine(usize),
    /// Replace a char range with random text.
    Splice(usize, usize, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0..WEIRD.len()).prop_map(|(i, w)| Mutation::Number(i, w)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0usize..8, ".{0,6}").prop_map(|(i, n, s)| Mutation::Splice(i, n, s)),
    ]
}

fn mutate(text: &str, m: &Mutation) -> String {
    match m {
        Mutation::Number(i, w) => {
            let tokens: Vec<(usize, usize)> = number_tokens(text);
            if tokens.is_empty() {
                return text.to_string();
            }
            let (a, b) = tokens[i % tokens.len()];
            format!("{}{}{}", &text[..a], WEIRD[*w], &text[b..])
        }
        Mutation::DeleteLine(i) | Mutation::DuplicateLine(i) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return String::new();
            }
            let k = i % lines.len();
            if matches!(m, Mutation::DeleteLine(_)) {
                lines.remove(k);
            } else {
                lines.insert(k, lines[k]);
            }
            lines.join("\n")
        }
        Mutation::Splice(i, n, s) => {
            let chars: Vec<char> = text.chars().collect();
            let a = i % (chars.len() + 1);
            let b = (a + n).min(chars.len());
            let mut out: String = chars[..a].iter().collect();
            out.push_str(s);
            out.extend(&chars[b..]);
            out
        }
    }
}

/// Byte ranges of tokens that look like numbers.
fn number_tokens(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit()) {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b"+-.".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, .. ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}", format in format_strategy()) {
        read(&text, format, &[]);
    }

    #[test]
    fn mutated_example_never_panics(
        format in format_strategy(),
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let mut text = example_in(format);
        for m in &mutations {
            text = mutate(&text, m);
        }
        read(&text, format, &[]);
    }

    #[test]
    fn random_overrides_never_panic(
        sets in proptest::collection::vec((0..KEYS.len(), 0..WEIRD.len()), 1..4),
        raw in "\\PC{0,20}",
    ) {
        let mut overrides = Vec::new();
        for (k, w) in sets {
            if let Ok(o) = Override::parse(&format!("{}={}", KEYS[k], WEIRD[w])) {
                overrides.push(o);
            }
        }
        if let Ok(o) = Override::parse(&raw) {
            overrides.push(o);
        }
        read(liftprop::case::EXAMPLE_TOML, Format::Toml, &overrides);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, .. ProptestConfig::default() })]

    /// Valid but odd cases (numbers of the example replaced by random ones)
    /// through the beam model, the modal analysis, the steady solutions and
    /// the harmonic response and the transient:
    /// an error or a result, never a panic.
    #[test]
    fn odd_valid_cases_never_panic_in_the_modal_analysis(
        mutations in proptest::collection::vec((any::<usize>(), 0..WEIRD.len()), 1..4),
    ) {
        let mut text = liftprop::case::EXAMPLE_TOML.to_string();
        for (i, w) in &mutations {
            text = mutate(&text, &Mutation::Number(*i, *w));
        }
        let small = [
            Override::parse("structure.elements=8").unwrap(),
            Override::parse("analysis.sections=8").unwrap(),
        ];
        if let Ok(case) = Case::from_text(&text, Format::Toml, "fuzz", Path::new("."), &small) {
            let model = liftprop::beam::BeamModel::from_case(&case);
            let _ = liftprop::modal::natural_modes(
                &model,
                case.operating.omega,
                6,
                liftprop::beam::StaticOptions::default(),
            );
            // The steady solutions too: a result or an error, never a panic.
            if let Ok(airfoils) = liftprop::airfoil::load(&case) {
                let _ = liftprop::steady::rigid(&case, &airfoils);
                let state = liftprop::steady::elastic(
                    &case,
                    &airfoils,
                    &model,
                    liftprop::steady::ElasticOptions::default(),
                );
                // And the harmonic response about it, with its damped modes.
                if let Ok(state) = state {
                    if let Ok(modes) =
                        liftprop::modal::natural_modes_about(&model, state.structure.clone(), 4)
                    {
                        let options = liftprop::harmonic::HarmonicOptions::from_case(&case);
                        let _ = liftprop::harmonic::solve(
                            &case, &airfoils, &model, &state, &modes.modes, options,
                        );
                        // And a short transient (coarse steps, few revolutions).
                        let short = liftprop::transient::TransientOptions {
                            steps_per_revolution: 24,
                            max_revolutions: 3,
                            ..liftprop::transient::TransientOptions::from_case(&case)
                        };
                        let _ = liftprop::transient::solve(
                            &case, &airfoils, &model, &state, &modes.modes, short,
                        );
                    }
                }
            }
        }
    }
}

/// A shipped XFOIL polar (NACA 4412, Re 4e5, M 0.25) to mutate.
fn shipped_polar() -> &'static str {
    liftprop::airfoil::builtin::polar_files("naca4412")
        .unwrap()
        .iter()
        .find(|f| f.name == "naca4412_re4.0e5_m0.25.pol")
        .unwrap()
        .text
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, .. ProptestConfig::default() })]

    /// The polar parser (the stable equivalent of the `polar` fuzz target):
    /// a shipped file cut at a random byte, with random bytes overwritten
    /// and random text appended, gives a table or a `PolarFileError`; a
    /// table gives a polar or an `AirfoilError`; a polar gives finite
    /// coefficients at every angle.
    #[test]
    fn polar_parser_never_panics(
        cut in 0usize..6000,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6),
        tail in ".{0,80}",
    ) {
        let mut bytes = shipped_polar().as_bytes().to_vec();
        bytes.truncate(cut);
        for (at, b) in &edits {
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] = *b;
            }
        }
        bytes.extend_from_slice(tail.as_bytes());
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(table) = liftprop::airfoil::xfoil::parse(&text, "fuzz.pol") {
            if let Ok(polar) = liftprop::airfoil::Polar::new(table, "fuzz.pol") {
                for deg in [-180.0f64, -60.0, -3.0, 0.0, 4.0, 30.0, 120.0] {
                    let c = polar.eval(deg.to_radians());
                    prop_assert!(c.cl.is_finite() && c.cd.is_finite() && c.cm.is_finite(), "{deg}: {c:?}");
                }
                let model = liftprop::airfoil::AirfoilModel::Tables(
                    liftprop::airfoil::PolarSet::new(vec![polar]).unwrap(),
                );
                let _ = liftprop::airfoil::plausibility(&[model], &["fuzz"]);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, .. ProptestConfig::default() })]

    /// Random `--set` (and `--unset`) overrides of the example, then the
    /// steady aeroelastic solution and the modes about it (the stable
    /// equivalent of the `set_solve` fuzz target): a result or an error,
    /// never a panic.
    #[test]
    fn set_then_solve_never_panics(
        sets in proptest::collection::vec((0..KEYS.len(), 0..WEIRD.len(), any::<bool>()), 1..4),
    ) {
        let mut overrides = vec![
            Override::parse("structure.elements=8").unwrap(),
            Override::parse("analysis.sections=8").unwrap(),
        ];
        for (k, w, unset) in &sets {
            let o = if *unset {
                Override::unset(KEYS[*k])
            } else {
                Override::parse(&format!("{}={}", KEYS[*k], WEIRD[*w]))
            };
            overrides.extend(o.ok());
        }
        if let Ok(case) = Case::example(&overrides) {
            if case.structure.elements > 40 {
                return Ok(());
            }
            if let Ok(airfoils) = liftprop::airfoil::load(&case) {
                let model = liftprop::beam::BeamModel::from_case(&case);
                if let Ok(state) = liftprop::steady::elastic(
                    &case,
                    &airfoils,
                    &model,
                    liftprop::steady::ElasticOptions::default(),
                ) {
                    let _ = liftprop::modal::natural_modes_about(&model, state.structure.clone(), 6);
                }
            }
        }
    }
}
