//! `liftprop run`: the report folder, its HTML and SVG files, and the page
//! in a headless browser. The (slow) run happens once for all tests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Every file `run` writes.
const FILES: [&str; 18] = [
    "summary.json",
    "report.html",
    "sections.csv",
    "span.csv",
    "modes.csv",
    "campbell.csv",
    "harmonics.csv",
    "time_history.csv",
    "campbell.svg",
    "transfer.svg",
    "def75.svg",
    "wind_angle_spectrum.svg",
    "dynamic_pressure_spectrum.svg",
    "tip_harmonic_vs_transient.svg",
    "tip_1p_vs_harmonics.svg",
    "span.svg",
    "root_bending.svg",
    "mode_shapes.svg",
];

/// The report of the built-in example, written once into a temporary directory.
fn report() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, out) = DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("report");
        let o = Command::new(env!("CARGO_BIN_EXE_liftprop"))
            .args(["run", "--png", "-o"])
            .arg(&out)
            .current_dir(dir.path())
            .output()
            .expect("the liftprop binary runs");
        assert_eq!(
            o.status.code(),
            Some(0),
            "stderr: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        (dir, out)
    });
    out
}

/// `--png`: a PNG next to every SVG, rendered with the embedded font (the
/// file starts with the PNG signature and is of plot size, not empty).
#[test]
fn png_versions_of_the_plots() {
    let dir = report();
    for f in FILES.iter().filter(|f| f.ends_with(".svg")) {
        let p = dir.join(f.replace(".svg", ".png"));
        let bytes = std::fs::read(&p).unwrap_or_default();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{} is not a PNG",
            p.display()
        );
        assert!(bytes.len() > 5_000, "{} is suspiciously small", p.display());
    }
}

#[test]
fn run_writes_every_file() {
    let dir = report();
    for f in FILES {
        let p = dir.join(f);
        let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{f} missing or empty");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "steady",
        "modes",
        "frequency_margins",
        "campbell",
        "harmonic",
        "transient",
        "compare",
        "warnings",
    ] {
        assert!(!v[key].is_null(), "summary.json lacks {key}");
    }
    assert!(v["steady"]["thrust_n"].as_f64().unwrap() > 0.0);
    assert_eq!(v["modes"]["modes"].as_array().unwrap().len(), 10);
    assert_eq!(v["campbell"]["rpm"].as_array().unwrap().len(), 25);
    assert!(v["harmonic"]["damped_modes"].as_array().unwrap().len() > 1);
    assert!(
        v["harmonic"]["transfer"]["f_z_r75"]
            .as_array()
            .unwrap()
            .len()
            > 10
    );
    assert!(v["compare"]["deviation"]["tip_u_z_1p_percent"].is_number());
    // The CSV tables have a header and rows of equal width.
    for f in FILES.iter().filter(|f| f.ends_with(".csv")) {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert!(lines.len() > 2, "{f}: {} lines", lines.len());
        let width = lines[0].split(',').count();
        for l in &lines {
            assert_eq!(l.split(',').count(), width, "{f}: {l}");
        }
    }
}

/// The values of `attr="..."` in `html`.
fn attributes<'a>(html: &'a str, attr: &str) -> Vec<&'a str> {
    let needle = format!("{attr}=\"");
    html.match_indices(&needle)
        .filter_map(|(i, _)| {
            let rest = &html[i + needle.len()..];
            rest.find('"').map(|end| &rest[..end])
        })
        .collect()
}

#[test]
fn html_references_only_existing_files() {
    let dir = report();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let mut refs: Vec<&str> = attributes(&html, "href");
    refs.extend(attributes(&html, "src"));
    assert!(refs.len() >= FILES.len() - 1, "{refs:?}");
    for r in refs {
        assert!(
            !r.contains("://") && !r.starts_with('/'),
            "{r}: not a relative link"
        );
        assert!(dir.join(r).is_file(), "report.html links to missing {r}");
    }
    for f in FILES.iter().filter(|f| **f != "report.html") {
        assert!(html.contains(&format!("href=\"{f}\"")), "no link to {f}");
    }
    // The plots are inline, the key numbers and warnings are there.
    assert!(html.matches("<svg").count() >= 10);
    for needle in [
        "id=\"warnings\"",
        "thrust T",
        "power P",
        "margin [%]",
        "DEF₇₅",
        "magnification",
        "estimate (45)",
        "Root loads",
        "Hub loads",
        "deviation [%]",
        "angle of attack leaves the linear range",
    ] {
        assert!(html.contains(needle), "report.html lacks {needle}");
    }
}

#[test]
fn every_svg_parses() {
    let dir = report();
    for f in FILES.iter().filter(|f| f.ends_with(".svg")) {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{f}");
        let texts: String = doc
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .collect();
        assert!(texts.contains('['), "{f}: no axis label with a unit");
    }
}

#[test]
fn report_renders_in_headless_chromium() {
    let chromium = Path::new("/usr/bin/chromium");
    if !chromium.exists() {
        if std::env::var("LIFTPROP_REQUIRE_CHROMIUM").as_deref() == Ok("1") {
            panic!("LIFTPROP_REQUIRE_CHROMIUM=1 but /usr/bin/chromium is missing");
        }
        println!("skipped: chromium not installed");
        return;
    }
    let dir = report();
    let profile = tempfile::tempdir().unwrap();
    let page = std::fs::canonicalize(dir.join("report.html")).unwrap();
    let o = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert_eq!(
        o.status.code(),
        Some(0),
        "chromium failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    for id in [
        "warnings",
        "steady",
        "modes",
        "harmonic",
        "compare",
        "plots",
        "files",
        "fig-campbell",
        "fig-transfer",
        "fig-def75",
        "fig-wind_angle_spectrum",
        "fig-dynamic_pressure_spectrum",
        "fig-tip_harmonic_vs_transient",
        "fig-tip_1p_vs_harmonics",
        "fig-span",
        "fig-root_bending",
        "fig-mode_shapes",
    ] {
        assert!(
            dom.contains(&format!("id=\"{id}\"")),
            "rendered DOM lacks #{id}"
        );
    }
    assert!(dom.matches("<svg").count() >= 10, "inline SVGs missing");
    assert!(dom.contains("Campbell diagram"));
}

#[test]
fn run_needs_rotation() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_liftprop"))
        .args(["run", "--set", "operating.omega=0", "-o", "out"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("needs rotation"));
    assert!(!dir.path().join("out").exists());
}
