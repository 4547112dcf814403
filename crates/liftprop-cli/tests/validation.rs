//! Validation that catches what the solvers would choke on, physics
//! warnings, and messages in the user's words (issue 12, items 5–7). Each
//! test is a reproducer of the issue that failed before the fix.

use std::path::Path;
use std::process::{Command, Output};

fn liftprop(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_liftprop"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the liftprop binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The example case written to `dir/NAME.toml` with its airfoil reading
/// the polar file `polar` (relative to `dir`).
fn case_with_polar(dir: &Path, name: &str, polar: &str) -> String {
    let o = liftprop(&["example"], dir);
    let text = String::from_utf8(o.stdout).unwrap();
    let at = text.find("[airfoils.naca4412]").unwrap();
    let end = text[at + 1..]
        .find("\n[")
        .map_or(text.len(), |i| at + 1 + i);
    let case = format!(
        "{}[airfoils.naca4412]\npolars = [\"{polar}\"]\n{}",
        &text[..at],
        &text[end..]
    );
    let file = format!("{name}.toml");
    std::fs::write(dir.join(&file), case).unwrap();
    file
}

/// A real polar file of the shipped set (XFOIL 6.99, NACA 4412, Re 4e5, M 0.25).
fn good_polar() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/polars/naca4412/naca4412_re4.0e5_m0.25.pol");
    std::fs::read_to_string(p).unwrap()
}

/// Polar files that are empty, binary, header-only, single-row, truncated
/// (before the table; inside a row) or contain NaN: `check` called the case
/// valid and `steady` then exited 1. Now both exit 2 and name the file and
/// line.
#[test]
fn bad_polar_files_are_bad_input_in_check_and_steady() {
    let dir = tempfile::tempdir().unwrap();
    let good = good_polar();
    let lines: Vec<&str> = good.lines().collect();
    // The column names and rule are lines 11 and 12 of an XFOIL file.
    assert!(
        lines[11].trim_start().starts_with("------"),
        "{}",
        lines[11]
    );
    let head = |n: usize| lines[..n].join("\n") + "\n";
    let mut nan = lines.clone();
    let row = nan[19].replacen("0.9", "nan", 1);
    nan[19] = &row;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", Vec::new(), "empty.pol:1: the file is empty"),
        (
            "binary",
            vec![0x7f, b'E', b'L', b'F', 2, 1, 1, 0, 0xff, 0xfe, 0, 0],
            "binary.pol:1: not a text file",
        ),
        (
            "header",
            head(12).into_bytes(),
            "header.pol:12: the table ends with 0 rows",
        ),
        (
            "single",
            head(13).into_bytes(),
            "single.pol:13: the table ends with 1 row;",
        ),
        (
            "cut",
            head(9).into_bytes(),
            "cut.pol:9: the file ends before the table",
        ),
        (
            "row",
            (head(14) + "   2.000   0.71").into_bytes(),
            "row.pol:15: expected at least 5 columns",
        ),
        (
            "nan",
            (nan.join("\n") + "\n").into_bytes(),
            "nan.pol:20: column CL: `nan",
        ),
        (
            "upward",
            head(40).into_bytes(),
            "expected angles on both sides of 0°",
        ),
    ];
    for (name, bytes, want) in cases {
        let polar = format!("{name}.pol");
        std::fs::write(dir.path().join(&polar), bytes).unwrap();
        let case = case_with_polar(dir.path(), name, &polar);
        for cmd in ["check", "steady"] {
            let o = liftprop(&[cmd, &case], dir.path());
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{name} {cmd}: {err}");
            assert!(err.contains(want), "{name} {cmd}: want `{want}` in {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // The good file passes.
    std::fs::write(dir.path().join("good.pol"), &good).unwrap();
    let case = case_with_polar(dir.path(), "good", "good.pol");
    let o = liftprop(&["check", &case], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// `--set rotor.radius=-1` gave 12 problems, among them "within [0, -1] m"
/// for the hub radius and every station: now the root cause, once.
#[test]
fn a_wrong_radius_is_reported_once() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(&["check", "--set", "rotor.radius=-1"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("1 problem\n"), "{err}");
    assert!(
        err.contains("rotor.radius") && !err.contains("[0, -1]"),
        "{err}"
    );
}

/// `rotor.radius = 1e308` was valid with null (infinite) derived
/// quantities; an overflowing product of valid values (Ω = 1e200 rad/s)
/// too.
#[test]
fn overflowing_values_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(&["check", "--set", "rotor.radius=1e308"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("at most 100 m") && err.contains("got 1e308"),
        "{err}"
    );
    let o = liftprop(
        &["check", "--json", "--set", "operating.omega=1e200"],
        dir.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("operating.omega") && err.contains("is inf"),
        "{err}"
    );
}

/// `blade.cg_offset = 0.045` passed `|cg_offset| <= chord` and then failed
/// with "mass matrix not positive definite". The rule is now the physical
/// one: the polar inertia about the shear centre includes m e², so it must
/// exceed it (at the example's tip, m = 0.13 kg/m and polar_inertia =
/// 2.1e-5 kg m: |e| < √(2.1e-5/0.13) = 0.0127 m).
#[test]
fn cg_offset_beyond_the_polar_inertia_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    for e in ["0.045", "0.013"] {
        let set = format!("blade.cg_offset={e}");
        let o = liftprop(&["check", "--set", &set], dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}: {err}");
        assert!(
            err.contains("blade.cg_offset") && err.contains("polar_inertia"),
            "{err}"
        );
    }
    // Just inside the rule, the modes run, on a fine mesh too.
    for n in ["20", "200"] {
        let mesh = format!("structure.elements={n}");
        let o = liftprop(
            &[
                "modes",
                "--count",
                "3",
                "--set",
                "blade.cg_offset=0.012",
                "--set",
                &mesh,
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{n}: {}", stderr(&o));
    }
}

/// A blade table that stops short of the tip used to be extrapolated
/// silently: now the rule (properties held at the last station) is said.
#[test]
fn stations_short_of_the_tip_are_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(
        &["steady", "--json", "--set", "rotor.radius=1.2"],
        dir.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("blade.r ends at 1 m, 0.2000 m (18.2 % of the blade) inside rotor.radius"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["warnings"].to_string().contains("blade.r ends at"), "{v}");
    let o = liftprop(&["check", "--set", "rotor.radius=1.2"], dir.path());
    assert!(stderr(&o).contains("blade.r ends at"), "{}", stderr(&o));
}

/// Physics warnings (item 6): a transonic advancing tip; the vortex-ring
/// state in axial descent (α_H = −90° at 18.6 m/s, about 1.6 v_h of the
/// thrust there); lift that no airfoil has.
#[test]
fn physics_warnings() {
    let dir = tempfile::tempdir().unwrap();
    // Ω R = 300 m/s: (300 + 22 cos 10°)/340.3 = 0.945.
    let o = liftprop(&["steady", "--set", "operating.omega=300"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("advancing-tip Mach number 0.945 exceeds 0.9: transonic"),
        "{err}"
    );
    assert!(
        err.contains("beyond the polar tables (up to Mach 0.7)"),
        "{err}"
    );

    let o = liftprop(
        &[
            "steady",
            "--json",
            "--set",
            "operating.alpha_h_deg=-90",
            "--set",
            "operating.v_inf=18.6",
        ],
        dir.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("vortex-ring or turbulent-wake state"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // No efficiency in descent (it was η = -2.7 there).
    assert!(
        v["propulsive_efficiency"].is_null(),
        "{}",
        v["propulsive_efficiency"]
    );
    // Climb at the same speed: no warning.
    let o = liftprop(
        &[
            "steady",
            "--set",
            "operating.alpha_h_deg=90",
            "--set",
            "operating.v_inf=18.6",
        ],
        dir.path(),
    );
    assert!(!stderr(&o).contains("vortex-ring"), "{}", stderr(&o));

    // A thin airfoil with c_lα = 20 /rad, and a polar file with its CL
    // column ten times too large.
    let o = liftprop(
        &[
            "check",
            "--unset",
            "airfoils.naca4412.builtin",
            "--set",
            "airfoils.naca4412.model=thin-airfoil",
            "--set",
            "airfoils.naca4412.cl_alpha=20",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("cl_alpha = 20 1/rad"), "{}", stderr(&o));
    let scaled: String = good_polar()
        .lines()
        .enumerate()
        .map(|(i, l)| {
            let mut f: Vec<String> = l.split_whitespace().map(str::to_string).collect();
            if i >= 12 && f.len() > 2 {
                f[1] = format!("{:.4}", 10.0 * f[1].parse::<f64>().unwrap());
                format!("  {}\n", f.join("  "))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(dir.path().join("big.pol"), scaled).unwrap();
    let case = case_with_polar(dir.path(), "big", "big.pol");
    let o = liftprop(&["check", &case], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("is beyond what an airfoil reaches"), "{err}");
    // The example's own polars raise none of these.
    let o = liftprop(&["check"], dir.path());
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

/// `--unset KEY` removes a key (to switch from damping_ratio to alpha/beta,
/// or back to a default); a key that is not there is an error.
#[test]
fn unset_removes_a_key() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(
        &[
            "check",
            "--unset",
            "structure.damping_ratio",
            "--set",
            "structure.alpha=2",
            "--set",
            "structure.beta=1e-5",
        ],
        dir.path(),
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.contains("Rayleigh α = 2 1/s, β = 0.00001 s"), "{out}");
    let o = liftprop(&["check", "--unset", "structure.no_such_key"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing to remove"), "{}", stderr(&o));
    let o = liftprop(&["check", "--unset", "blade.chord[2]"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// `campbell --rpm -100:2000:5` said "unexpected argument '-1'": now the
/// range is read and the negative speed explained.
#[test]
fn negative_campbell_speeds_are_explained() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(&["campbell", "--rpm", "-100:2000:5"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("START -100 rpm is negative"), "{err}");
    assert!(!err.contains("unexpected argument"), "{err}");
}

/// `run -o existing_file` ran the whole analysis, then failed: now it fails
/// first, at once, with exit 2.
#[test]
fn run_checks_its_output_folder_first() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("taken"), "x").unwrap();
    let t = std::time::Instant::now();
    let o = liftprop(&["run", "-o", "taken"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("-o taken: exists and is not a folder"),
        "{err}"
    );
    // No analysis ran (its warnings would be on stderr).
    assert!(!err.contains("warning"), "{err}");
    assert!(t.elapsed().as_secs_f64() < 30.0);
}

/// Library jargon reached users: "set DuplicateKeyPolicy in Options", "use
/// from_str_multiple", "budget breached: Nodes {...}", "expected struct
/// RawRotor". Now the messages speak of the case file.
#[test]
fn messages_in_the_users_words() {
    let dir = tempfile::tempdir().unwrap();
    let mut bomb = String::from("a: &a [x, x, x, x, x, x, x, x, x]\n");
    for i in 1..9u8 {
        let (p, c) = ((b'a' + i - 1) as char, (b'a' + i) as char);
        bomb.push_str(&format!(
            "{c}: &{c} [{}]\n",
            vec![format!("*{p}"); 9].join(", ")
        ));
    }
    let files = [
        (
            "dup.yaml",
            "name: a\nname: b\n".to_string(),
            "dup.yaml:2: not valid YAML: the key `name` is given twice",
        ),
        (
            "multi.yaml",
            "name: a\n---\nname: b\n".to_string(),
            "more than one YAML document",
        ),
        ("bomb.yaml", bomb, "expands to too many values"),
    ];
    for (name, text, want) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
        let o = liftprop(&["check", name], dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(want), "{name}: want `{want}` in {err}");
        for jargon in [
            "DuplicateKeyPolicy",
            "from_str_multiple",
            "budget breached",
            "Nodes {",
        ] {
            assert!(!err.contains(jargon), "{name}: {err}");
        }
    }
    let o = liftprop(&["check", "--set", "rotor=5"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("expected a table") && !err.contains("RawRotor"),
        "{err}"
    );
}

/// A file with three wrong-typed values reported "1 problem" three times in
/// a row (one per fix); the README promises every problem at once.
#[test]
fn every_wrong_type_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(&["example"], dir.path());
    let text = String::from_utf8(o.stdout)
        .unwrap()
        .replacen("blades = 2", "blades = \"two\"", 1)
        .replacen("v_inf = 22.0", "v_inf = \"fast\"", 1)
        .replacen("elements = 20", "elements = 2.5", 1);
    std::fs::write(dir.path().join("three.toml"), text).unwrap();
    let o = liftprop(&["check", "three.toml"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("3 problems"), "{err}");
    for key in ["rotor.blades", "operating.v_inf", "structure.elements"] {
        assert!(err.contains(key), "{key}: {err}");
    }
    // Missing-key follow-ups of the removed values are not reported.
    assert!(!err.contains("missing"), "{err}");
    // A wrong type beside a wrong value: both.
    let o = liftprop(
        &[
            "check",
            "--set",
            "rotor.blades=x",
            "--set",
            "operating.rho=-1",
        ],
        dir.path(),
    );
    let err = stderr(&o);
    assert!(
        err.contains("2 problems") && err.contains("operating.rho"),
        "{err}"
    );
}
