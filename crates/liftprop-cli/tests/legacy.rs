//! `liftprop legacy` and the legacy column of `compare`, run against the
//! real binary.

use std::path::Path;
use std::process::{Command, Output};

fn liftprop(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_liftprop"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the liftprop binary runs")
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("stdout is exactly one JSON document")
}

/// The legacy mean is the steady state (`steady --json`), its amplitude the
/// per-node |X₁ − X₀| at the root, Aq (1) of the example by hand
/// (80° · ½ · 1.225 · 22² Pa = 23716 deg Pa), and the legacy column of
/// `compare` the same numbers.
#[test]
fn legacy_json_is_consistent_with_steady_and_compare() {
    let dir = tempfile::tempdir().unwrap();
    let l = json(&liftprop(
        &["legacy", "--json", "--aero", "linear"],
        dir.path(),
    ));
    let s = json(&liftprop(&["steady", "--json"], dir.path()));
    let tip_mean = l["legacy"]["tip"]["u_z"]["mean"].as_f64().unwrap();
    let steady_tip = s["tip_deflection_m"]["z"].as_f64().unwrap();
    assert!(
        (tip_mean - steady_tip).abs() < 1e-12,
        "{tip_mean} vs {steady_tip}"
    );
    let aq = l["legacy"]["aq"]["aq_deg_pa"].as_f64().unwrap();
    assert!((aq - 80.0 * 0.5 * 1.225 * 22.0 * 22.0).abs() < 1e-6, "{aq}");
    assert_eq!(l["legacy"]["variant"], "amatt");
    assert_eq!(l["legacy"]["psi_star_deg"], 90.0);
    let root = l["legacy"]["root_loads"]["flap_bending"]["amplitude"][0]
        .as_f64()
        .unwrap();
    let node0 = l["legacy"]["nodes"][0]["flap_bending"]["amplitude"]
        .as_f64()
        .unwrap();
    assert!(root > 0.0 && (root - node0).abs() < 1e-12);
    // The advancing blade's extra lift bends it up: X₁ > X₀, phase −90°.
    let phase = l["legacy"]["tip"]["u_z"]["phase_deg"][0].as_f64().unwrap();
    assert!((phase + 90.0).abs() < 1e-9, "{phase}");
    assert!(l["deviation"]["legacy_vs_harmonic"]["tip_u_z_1p_percent"].is_number());
    let c = json(&liftprop(
        &["compare", "--json", "--aero", "linear"],
        dir.path(),
    ));
    let c_root = c["legacy"]["root_loads"]["flap_bending"]["amplitude"][0]
        .as_f64()
        .unwrap();
    assert!((c_root - root).abs() < 1e-12);
    assert!(c["legacy_deviation"]["tip_u_z_1p_vs_transient_percent"].is_number());
}

/// The ref. 25 variant is flagged in the JSON, the table and on stderr; a
/// bad variant is a usage error (exit 2); hover has no legacy amplitude.
#[test]
fn variant_is_flagged_and_hover_is_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let o = liftprop(&["legacy", "--variant", "induced-velocity"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("VARIANT") && table.contains("ref. 25"),
        "{table}"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("ref. 25"));
    let v = json(&liftprop(
        &["legacy", "--json", "--variant", "induced-velocity"],
        dir.path(),
    ));
    assert_eq!(v["legacy"]["variant"], "induced-velocity");
    assert!(
        v["legacy"]["variant_note"]
            .as_str()
            .unwrap()
            .contains("ref. 25")
    );
    let bad = liftprop(&["legacy", "--variant", "amat"], dir.path());
    assert_eq!(bad.status.code(), Some(2));
    let h = json(&liftprop(
        &["legacy", "--json", "--set", "operating.v_inf=0"],
        dir.path(),
    ));
    assert_eq!(h["legacy"]["tangential_disturbance"], 0.0);
    assert_eq!(h["legacy"]["tip"]["u_z"]["amplitude"][0], 0.0);
    let still = liftprop(&["legacy", "--set", "operating.omega=0"], dir.path());
    assert_eq!(still.status.code(), Some(2));
}
