//! The run report's stresses and Goodman check, against the real binary.

use std::process::Command;

fn run(dir: &std::path::Path, sets: &[&str]) -> (serde_json::Value, String) {
    let mut args = vec!["run", "-o", dir.to_str().unwrap(), "--json"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_liftprop"))
        .args(&args)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    (
        serde_json::from_slice(&o.stdout).unwrap(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The critical location's safety factor is the Goodman formula of its own
/// stresses and the case's material (SF = 1/(σ_a/(k S_e) + σ_m/S_u) with
/// S_u = 1200 MPa, S_e = 400 MPa, k = 0.6 of data/example.toml), the
/// smallest of all; the report has the CSV, the Goodman diagram and the
/// stress section; a weaker material (S_e = 100 MPa) puts SF < 1 into the
/// warnings.
#[test]
fn goodman_check_of_the_example() {
    let dir = tempfile::tempdir().unwrap();
    let (v, _) = run(dir.path(), &[]);
    let f = &v["stress"]["fatigue"];
    let c = &f["critical"];
    let (m, a) = (
        c["sigma_mean_pa"].as_f64().unwrap(),
        c["sigma_alternating_pa"].as_f64().unwrap(),
    );
    let want = 1.0 / (a / (0.6 * 400e6) + m.max(0.0) / 1200e6);
    let sf = c["safety_factor"].as_f64().unwrap();
    assert!((sf - want).abs() < 1e-9 * want, "{sf} vs {want}");
    let all: Vec<f64> = f["safety_factor"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    assert!(all.iter().all(|&x| x >= sf));
    assert_eq!(f["failing"], 0);
    // The lower spar cap at the root: flap bending and the centrifugal
    // force both pull it.
    assert_eq!(c["point"], "spar_cap_lower");
    assert!(m > 0.0);
    for file in ["stress.csv", "goodman.svg", "report.html"] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.contains("Stresses and fatigue") && html.contains("worst Goodman safety factor"));

    let weak = tempfile::tempdir().unwrap();
    let (w, stderr) = run(weak.path(), &["fatigue.endurance_limit=1e8"]);
    assert!(w["stress"]["fatigue"]["failing"].as_u64().unwrap() > 0);
    let warnings = w["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|x| x.as_str().unwrap().contains("Goodman safety factor")),
        "{warnings:?}"
    );
    assert!(stderr.contains("Goodman safety factor"));
}
