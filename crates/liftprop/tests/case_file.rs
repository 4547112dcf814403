//! The case file contract of docs/case-file.md: formats, units, broadcasting,
//! overrides, and a clear error (key, line, what was expected) for every class
//! of bad input.

use std::f64::consts::PI;
use std::path::Path;

use approx::assert_relative_eq;
use liftprop::case::{AirfoilSource, Case, CaseError, Damping, Document, Format, Override};

fn example_with(edit: impl Fn(&str) -> String) -> Result<Case, CaseError> {
    let text = edit(liftprop::case::EXAMPLE_TOML);
    Case::from_text(&text, Format::Toml, "t.toml", Path::new("."), &[])
}

/// Replaces the whole line that starts with `key` (a unique key of the example).
fn replace_line(text: &str, key: &str, new: &str) -> String {
    let mut hit = 0;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with(key) {
                hit += 1;
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert_eq!(hit, 1, "`{key}` must start exactly one line of the example");
    out.join("\n")
}

/// The line (1-based) of the example where `key` starts a line.
fn line_of(text: &str, key: &str) -> usize {
    text.lines().position(|l| l.starts_with(key)).unwrap() + 1
}

/// The single problem of a failed case: (key, message, line).
fn one_problem(r: Result<Case, CaseError>) -> (String, String, Option<usize>) {
    let e = r.expect_err("the case must be rejected");
    let p = e.problems();
    assert_eq!(p.len(), 1, "expected exactly one problem, got: {e}");
    let loc = p[0].location.clone().expect("problems carry a location");
    (p[0].key.clone(), p[0].message.clone(), loc.line)
}

#[test]
fn example_is_valid_and_in_si_units() {
    let c = Case::example(&[]).unwrap();
    assert_eq!(c.rotor.blades, 2);
    assert_eq!(c.blade.stations(), 10);
    // twist_deg[0] = 19.5 deg, alpha_h_deg = 10 deg: converted to radians.
    assert_relative_eq!(c.blade.twist[0], 19.5 * PI / 180.0, max_relative = 1e-15);
    assert_relative_eq!(c.operating.alpha_h, 10.0 * PI / 180.0, max_relative = 1e-15);
    // shear_center = -0.1 is a scalar: broadcast to every station.
    assert_eq!(c.blade.shear_center, vec![-0.1; 10]);
    assert_eq!(c.blade.airfoil, vec![0; 10]);
    assert_eq!(
        c.airfoils[0].source,
        AirfoilSource::Builtin("naca4412".into())
    );
    assert_eq!(c.structure.damping, Damping::Ratio(0.01));
    assert!(c.blade.ga_flap.is_some());
}

#[test]
fn defaults_of_optional_keys() {
    // A minimal case: only the required keys.
    let text = r#"
        [rotor]
        blades = 3
        radius = 2.0
        [blade]
        r = [0.5, 2.0]
        chord = 0.1
        twist_deg = 0.0
        airfoil = "flat"
        mass = 1.0
        ea = 1e7
        ei_flap = 1e3
        ei_edge = 1e4
        gj = 1e3
        polar_inertia = 1e-3
        [airfoils.flat]
        model = "thin-airfoil"
        [operating]
        rpm = 600
        v_inf = 0
    "#;
    let c = Case::from_text(text, Format::Toml, "min.toml", Path::new("."), &[]).unwrap();
    assert_eq!(c.rotor.hub_radius, 0.0);
    // 600 rpm = 600 * 2π / 60 = 20π rad/s.
    assert_relative_eq!(c.operating.omega, 20.0 * PI, max_relative = 1e-15);
    assert_eq!(c.operating.rho, 1.225);
    assert_eq!(c.blade.shear_center, vec![-0.5, -0.5]);
    assert_eq!(c.blade.ga_flap, None);
    assert_eq!(c.structure.elements, 20);
    assert_eq!(c.analysis.harmonics, 5);
    assert_eq!(c.analysis.azimuth_points, 72);
    assert_eq!(
        c.airfoils[0].source,
        AirfoilSource::ThinAirfoil {
            alpha_zero: 0.0,
            cl_alpha: 2.0 * PI,
            cd0: 0.0,
            cm0: 0.0
        }
    );
}

#[test]
fn json_and_yaml_give_the_same_case_as_toml() {
    let toml_case = Case::example(&[]).unwrap();
    let doc = Document::parse(liftprop::case::EXAMPLE_TOML, Format::Toml, "x").unwrap();
    for format in [Format::Json, Format::Yaml] {
        let text = format.write(doc.table()).unwrap();
        let c = Case::from_text(&text, format, "x", Path::new("."), &[]).unwrap();
        assert_eq!(c, toml_case, "{format}");
    }
}

#[test]
fn overrides_are_applied_before_typing() {
    let set = |s: &str| Override::parse(s).unwrap();
    let mut sets = vec![
        set("operating.v_inf=25"),
        set("rotor.blades=3"),
        set("blade.chord[3]=0.09"),
        set("blade.mass=0.5"),
        set("name=renamed"),
    ];
    let c = Case::example(&sets).unwrap();
    assert_eq!(c.operating.v_inf, 25.0);
    assert_eq!(c.rotor.blades, 3);
    assert_eq!(c.blade.chord[3], 0.09);
    assert_eq!(c.blade.mass, vec![0.5; 10]);
    assert_eq!(c.name, "renamed");
    // damping_ratio together with alpha is contradictory: reported, not guessed.
    sets.push(set("structure.alpha=0.5"));
    sets.push(set("structure.damping_ratio=0.0"));
    let e = Case::example(&sets).unwrap_err();
    assert_eq!(e.problems()[0].key, "structure.damping_ratio");
}

/// An override of one of two alternative keys replaces the other one where
/// the file gives it: the example gives omega, `--set operating.rpm` wins.
#[test]
fn overrides_replace_the_alternative_key_of_the_file() {
    let set = |s: &str| Override::parse(s).unwrap();
    let c = Case::example(&[set("operating.rpm=1800")]).unwrap();
    // 1800 rpm = 1800 · 2π / 60 = 60π rad/s.
    assert_relative_eq!(c.operating.omega, 60.0 * PI, max_relative = 1e-15);
    // Two overrides of the alternatives contradict each other: reported.
    let e = Case::example(&[set("operating.rpm=1800"), set("operating.omega=100")]).unwrap_err();
    assert!(e.to_string().contains("not both"), "{e}");
    let c = Case::example(&[set("structure.alpha=0.5"), set("structure.beta=1e-5")]).unwrap();
    assert_eq!(
        c.structure.damping,
        Damping::Rayleigh {
            alpha: 0.5,
            beta: 1e-5
        }
    );
}

#[test]
fn bad_overrides_are_clear_errors() {
    for (arg, needle) in [
        ("no-equals", "expected KEY=VALUE"),
        ("=3", "dotted key path"),
        ("a..b=3", "dotted key path"),
        ("rotor.blades=", "empty"),
    ] {
        let e = Override::parse(arg).unwrap_err();
        assert!(e.to_string().contains(needle), "{arg}: {e}");
    }
    for (arg, needle) in [
        ("blade.chord[30]=1", "out of range"),
        (
            "blade.shear_center[0]=0",
            "`blade.shear_center` is not an array",
        ),
        ("name.x=1", "`name` is not a table"),
    ] {
        let o = Override::parse(arg).unwrap();
        let e = Case::example(&[o]).unwrap_err();
        assert!(e.to_string().contains(needle), "{arg}: {e}");
    }
}

#[test]
fn error_names_key_line_and_expectation_for_each_bad_input_class() {
    let ex = liftprop::case::EXAMPLE_TOML;
    // (description, edited text, expected key, line of the key in the edited
    // text (None: do not check), words the message must contain)
    struct Bad {
        what: &'static str,
        text: String,
        key: &'static str,
        line_key: Option<&'static str>,
        needle: &'static str,
    }
    let bad = vec![
        Bad {
            what: "missing required key",
            text: replace_line(ex, "ea ", ""),
            key: "blade.ea",
            line_key: Some("[blade]"),
            needle: "missing; expected N at every station",
        },
        Bad {
            what: "missing rotor speed",
            text: replace_line(ex, "omega ", ""),
            key: "operating.omega",
            line_key: Some("[operating]"),
            needle: "missing; expected the rotor speed in rad/s",
        },
        Bad {
            what: "station arrays of unequal length",
            text: replace_line(ex, "mass ", "mass = [1.15, 1.10, 0.89]"),
            key: "blade.mass",
            line_key: Some("mass "),
            needle: "has 3 entries, expected 10",
        },
        Bad {
            what: "r not strictly increasing",
            text: replace_line(
                ex,
                "r ",
                "r = [0.10, 0.20, 0.30, 0.40, 0.50, 0.50, 0.70, 0.80, 0.90, 1.00]",
            ),
            key: "blade.r[5]",
            line_key: Some("r "),
            needle: "increase strictly",
        },
        Bad {
            what: "r outside [hub_radius, radius]",
            text: replace_line(
                ex,
                "r ",
                "r = [0.05, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90, 1.00]",
            ),
            key: "blade.r[0]",
            line_key: Some("r "),
            needle: "outside [rotor.hub_radius, rotor.radius]",
        },
        Bad {
            what: "non-positive chord",
            text: replace_line(ex, "chord ", "chord = 0.0"),
            key: "blade.chord",
            line_key: Some("chord "),
            needle: "expected a value > 0 m, got 0",
        },
        Bad {
            what: "non-positive mass",
            text: replace_line(
                ex,
                "mass ",
                "mass = [1.15, 1.10, 0.89, 0.67, -0.55, 0.43, 0.36, 0.28, 0.21, 0.13]",
            ),
            key: "blade.mass[4]",
            line_key: Some("mass "),
            needle: "expected a value > 0 kg/m, got -0.55",
        },
        Bad {
            what: "non-positive stiffness",
            text: replace_line(ex, "gj ", "gj = -1"),
            key: "blade.gj",
            line_key: Some("gj "),
            needle: "expected a value > 0 N m^2",
        },
        Bad {
            what: "NaN",
            text: replace_line(ex, "ei_flap ", "ei_flap = nan"),
            key: "blade.ei_flap",
            line_key: Some("ei_flap "),
            needle: "expected a finite number N m^2, got NaN",
        },
        Bad {
            what: "infinite value",
            text: replace_line(ex, "v_inf ", "v_inf = inf"),
            key: "operating.v_inf",
            line_key: Some("v_inf "),
            needle: "expected a finite number m/s, got inf",
        },
        Bad {
            what: "unknown airfoil name",
            text: replace_line(ex, "airfoil ", "airfoil = \"naca0012\""),
            key: "blade.airfoil",
            line_key: Some("airfoil "),
            needle: "unknown airfoil `naca0012`; defined: naca4412",
        },
        Bad {
            what: "missing polar file",
            text: replace_line(ex, "builtin ", "polars = [\"no/such/file.pol\"]"),
            key: "airfoils.naca4412.polars[0]",
            line_key: Some("polars "),
            needle: "polar file `no/such/file.pol` not found",
        },
        Bad {
            what: "blades < 1",
            text: replace_line(ex, "blades ", "blades = 0"),
            key: "rotor.blades",
            line_key: Some("blades "),
            needle: "integer within [1, 64], got 0",
        },
        Bad {
            what: "omega < 0",
            text: replace_line(ex, "omega ", "omega = -209.0"),
            key: "operating.omega",
            line_key: Some("omega "),
            needle: "expected a value >= 0 rad/s, got -209",
        },
        Bad {
            what: "rho < 0",
            text: replace_line(ex, "rho ", "rho = -1.2"),
            key: "operating.rho",
            line_key: Some("rho "),
            needle: "expected a value >= 0 kg/m^3",
        },
        Bad {
            what: "elements < 1",
            text: replace_line(ex, "elements ", "elements = 0"),
            key: "structure.elements",
            line_key: Some("elements "),
            needle: "integer within [1, 2000], got 0",
        },
        Bad {
            what: "unknown key (a typo)",
            text: replace_line(ex, "chord ", "chrod = 0.1"),
            key: "blade.chrod",
            line_key: Some("chrod "),
            needle: "did you mean `chord`?",
        },
        Bad {
            what: "wrong type",
            text: replace_line(ex, "radius ", "radius = \"one metre\""),
            key: "rotor.radius",
            line_key: Some("radius "),
            needle: "expected a number",
        },
        Bad {
            what: "too few azimuth points for the harmonics",
            text: replace_line(ex, "azimuth_points ", "azimuth_points = 10"),
            key: "analysis.azimuth_points",
            line_key: Some("azimuth_points "),
            needle: "cannot resolve 5 harmonics",
        },
    ];
    for b in bad {
        let (key, message, line) = one_problem(Case::from_text(
            &b.text,
            Format::Toml,
            "t.toml",
            Path::new("."),
            &[],
        ));
        assert_eq!(key, b.key, "{}: {message}", b.what);
        assert!(
            message.contains(b.needle),
            "{}: `{message}` lacks `{}`",
            b.what,
            b.needle
        );
        if let Some(lk) = b.line_key {
            assert_eq!(line, Some(line_of(&b.text, lk)), "{}: line", b.what);
        }
    }
}

#[test]
fn all_problems_are_reported_at_once() {
    let ex = liftprop::case::EXAMPLE_TOML;
    let text = replace_line(ex, "blades ", "blades = 0");
    let text = replace_line(&text, "rho ", "rho = -1");
    let text = replace_line(&text, "chord ", "chord = -0.1");
    let e = Case::from_text(&text, Format::Toml, "t.toml", Path::new("."), &[]).unwrap_err();
    let keys: Vec<&str> = e.problems().iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["rotor.blades", "blade.chord", "operating.rho"]);
    let shown = e.to_string();
    assert!(
        shown.starts_with("invalid case t.toml: 3 problems"),
        "{shown}"
    );
    assert!(shown.contains(&format!("t.toml:{}: blade.chord", line_of(&text, "chord "))));
}

#[test]
fn syntax_errors_carry_the_line_in_every_format() {
    let cases = [
        (Format::Toml, "[rotor]\nblades = 2\nradius = [1.0\n", 3),
        (
            Format::Json,
            "{\n  \"rotor\": {\n    \"blades\": ,\n  }\n}\n",
            3,
        ),
        (Format::Yaml, "rotor:\n  blades: 2\n  radius: [1.0\n", 3),
    ];
    for (format, text, line) in cases {
        let e = Case::from_text(text, format, "s", Path::new("."), &[]).unwrap_err();
        match e {
            CaseError::Syntax { line: l, .. } => {
                // YAML reports an unclosed flow sequence at the end of input.
                assert!(l.is_some_and(|l| l >= line), "{format}: line {l:?}")
            }
            other => panic!("{format}: expected a syntax error, got {other}"),
        }
    }
}

#[test]
fn yaml_and_json_errors_point_at_their_lines() {
    let doc = Document::parse(liftprop::case::EXAMPLE_TOML, Format::Toml, "x").unwrap();
    for format in [Format::Json, Format::Yaml] {
        let text = format.write(doc.table()).unwrap();
        let (key_text, bad) = match format {
            Format::Json => ("\"blades\": 2", "\"blades\": 0"),
            _ => ("blades: 2", "blades: 0"),
        };
        let line = text.lines().position(|l| l.contains(key_text)).unwrap() + 1;
        let text = text.replace(key_text, bad);
        let (key, _, l) = one_problem(Case::from_text(&text, format, "x", Path::new("."), &[]));
        assert_eq!(key, "rotor.blades");
        assert_eq!(l, Some(line), "{format}");
    }
}

#[test]
fn polar_files_resolve_relative_to_the_case_file() {
    let dir = std::env::temp_dir().join(format!("liftprop-case-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("polars")).unwrap();
    let pol = liftprop::airfoil::builtin::polar_files("naca4412").unwrap()[0];
    std::fs::write(dir.join("polars").join(pol.name), pol.text).unwrap();
    let text = replace_line(
        liftprop::case::EXAMPLE_TOML,
        "builtin ",
        &format!("polars = [\"polars/{}\"]", pol.name),
    );
    let path = dir.join("case.toml");
    std::fs::write(&path, &text).unwrap();
    let c = Case::load(&path, &[]).unwrap();
    assert_eq!(
        c.airfoils[0].source,
        AirfoilSource::Polars(vec![dir.join("polars").join(pol.name)])
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn derived_quantities_of_the_example() {
    let d = Case::example(&[]).unwrap().derived();
    // (14): μ = v∞ cos α_H / (Ω R) = 22 cos 10° / 209 = 0.1036640
    assert_relative_eq!(
        d.mu.unwrap(),
        22.0 * 10f64.to_radians().cos() / 209.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(d.mu.unwrap(), 0.103664, max_relative = 1e-5);
    // (24): μ_z = 22 sin 10° / 209 = 0.0182788
    assert_relative_eq!(d.mu_z.unwrap(), 0.0182788, max_relative = 1e-5);
    // Tip Mach 209 / 340.3; advancing tip (209 + 22 cos 10°) / 340.3.
    assert_relative_eq!(d.tip_mach, 0.614164, max_relative = 1e-5);
    assert_relative_eq!(d.advancing_tip_mach, 0.677831, max_relative = 1e-5);
    // The stations span hub to tip at 0.1 m spacing, so the trapezoidal rule
    // by hand: mass = 0.1 (1.15/2 + 1.10 + 0.89 + 0.67 + 0.55 + 0.43 + 0.36 +
    // 0.28 + 0.21 + 0.13/2) = 0.513 kg; chord area = 0.1 (0.075/2 + 0.653 +
    // 0.045/2) = 0.0713 m²; σ = 2 · 0.0713 / π = 0.045391.
    assert_relative_eq!(d.blade_mass, 0.513, max_relative = 1e-12);
    assert_relative_eq!(d.blade_area, 0.0713, max_relative = 1e-12);
    assert_relative_eq!(d.solidity, 0.045391, max_relative = 1e-5);
    // Chord at 0.75 R, between 0.074 (0.7) and 0.066 (0.8): 0.070 m;
    // Re = 0.75 · 209 · 0.070 / 1.46e-5 = 7.5154e5.
    assert_relative_eq!(d.chord_75, 0.070, max_relative = 1e-12);
    assert_relative_eq!(d.reynolds_75, 7.5154e5, max_relative = 1e-4);
    assert_eq!(d.mesh.free_dofs, 120);
    assert_relative_eq!(d.mesh.element_length, 0.045, max_relative = 1e-12);
}

#[test]
fn non_rotating_case_has_no_advance_ratio() {
    let c = Case::example(&[Override::parse("operating.omega=0").unwrap()]).unwrap();
    let d = c.derived();
    assert_eq!(d.mu, None);
    assert_eq!(d.mu_z, None);
    assert_eq!(d.root_centrifugal_force, 0.0);
}

#[test]
fn format_follows_the_extension() {
    let f = |p: &str| Format::from_extension(Path::new(p));
    assert_eq!(f("a.toml"), Some(Format::Toml));
    assert_eq!(f("a.JSON"), Some(Format::Json));
    assert_eq!(f("a.yml"), Some(Format::Yaml));
    assert_eq!(f("a.yaml"), Some(Format::Yaml));
    assert_eq!(f("a.txt"), None);
    assert!(matches!(
        Case::load(Path::new("case.txt"), &[]),
        Err(CaseError::UnknownFormat { .. })
    ));
    assert!(matches!(
        Case::load(Path::new("/no/such/case.toml"), &[]),
        Err(CaseError::Io { .. })
    ));
}

#[test]
fn example_with_helper_rejects_bad_text() {
    // The helper above edits the example; a trivially broken edit must fail.
    assert!(example_with(|t| t.replace("[rotor]", "[rotor")).is_err());
}
