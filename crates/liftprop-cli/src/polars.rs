//! `liftprop polars`: runs XFOIL over a Re × Mach grid and caches the polar files.
//!
//! What Debian's XFOIL 6.99 does, and how this module copes (docs/aerodynamics.md,
//! `data/polars/naca4412/make_polars.sh`):
//!
//! - It is built with floating-point traps: with plotting switched off it dies
//!   with SIGFPE on the first viscous solve. Plotting therefore stays on and
//!   XFOIL runs under `xvfb-run -a`, which gives it a virtual X display.
//! - It appends to an existing polar file, so every polar starts from a fresh
//!   file and the later processes of the same polar append to it on purpose.
//! - It leaves angles that did not converge out of the file, and can crash
//!   (SIGFPE) at high Mach, losing the rest of a sweep. So each polar is swept
//!   outward from α = 0 by two processes (up from 0, down from −STEP, like the
//!   shipped script), and every angle still missing then gets one more chance
//!   in a fresh process that first converges the nearest angle that did
//!   converge and then steps to the missing one. What is still missing after
//!   that is reported on stderr and in the manifest.
//! - It writes stray files (`:00.bl`) into its working directory and reads an
//!   `xfoil.def` from it if there is one, so each process runs in its own
//!   fresh temporary directory, with a copy of the polar file so far, which is
//!   copied back when the process ends.
//!
//! Layout of the output directory DIR:
//!
//! - `DIR/<name>.pol`: the XFOIL polar save files, rows in the order XFOIL
//!   wrote them (up sweep, down sweep, retries; readers sort);
//! - `DIR/xfoil/<name>_up.in`, `_down.in`, `_retry_a<α>.in`: the exact command
//!   scripts XFOIL read on stdin (for a coordinate file also
//!   `DIR/xfoil/<airfoil>.dat`, the labelled copy the scripts `LOAD`), so
//!   `cd DIR/xfoil && xvfb-run -a xfoil < <name>_up.in` repeats a run;
//! - `DIR/manifest.json`: per polar what was asked for, what is missing and
//!   how every XFOIL process ended. It is also the cache: a polar whose
//!   request matches an entry, and whose file is unchanged, is not recomputed.
//!
//! Two `liftprop polars` runs must not write into the same DIR at the same time.

use std::collections::BTreeSet;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use serde::{Deserialize, Serialize};

use crate::BadInput;

/// Name of the manifest (and cache index) inside the output directory.
const MANIFEST: &str = "manifest.json";
/// Subdirectory of the output directory holding the XFOIL command scripts.
const SCRIPTS: &str = "xfoil";
/// XFOIL's default N_crit; the scripts set it explicitly anyway, so that an
/// `xfoil.def` or a changed default cannot alter a result silently.
const DEFAULT_NCRIT: f64 = 9.0;
/// A process is stopped after this much time plus [`TIMEOUT_PER_ANGLE`] per
/// angle (scaled with `--iter` / 200). XFOIL needs well under a second per
/// angle at 200 iterations and 160 panels: the limit only ends a hung process.
const TIMEOUT_BASE: Duration = Duration::from_secs(60);
const TIMEOUT_PER_ANGLE: Duration = Duration::from_secs(10);
/// Longest airfoil name taken from a coordinate file's name: XFOIL keeps file
/// names in short fixed-length strings, and the polar name adds about 20
/// characters.
const MAX_NAME_LEN: usize = 40;

/// Arguments of `liftprop polars`.
#[derive(Debug, clap::Args)]
pub struct PolarsArgs {
    /// Airfoil: a NACA 4- or 5-digit designation for XFOIL's generator
    /// (`naca4412`, `NACA 23012`), or a coordinate file in XFOIL's format (an
    /// optional name line, then one `x y` pair per line, trailing edge over the
    /// upper side to the leading edge and back; write `./naca4412` for a file
    /// that is called like a designation).
    #[arg(long, value_name = "NAME_OR_FILE")]
    pub airfoil: String,
    /// Reynolds numbers, comma-separated, at most 3 significant digits each
    /// (XFOIL's polar file keeps no more), e.g. `1e5,2e5,4e5`.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub re: String,
    /// Mach numbers, comma-separated, 0 <= M < 1 with at most 3 decimals
    /// (XFOIL's Karman-Tsien compressibility correction).
    #[arg(
        long,
        value_name = "LIST",
        default_value = "0",
        allow_hyphen_values = true
    )]
    pub mach: String,
    /// Angles of attack A:B:STEP in degrees, A <= 0 <= B, A and B multiples of
    /// STEP; swept outward from 0 (0 up to B, then -STEP down to A).
    #[arg(
        long,
        value_name = "A:B:STEP",
        default_value = "-12:18:0.5",
        allow_hyphen_values = true
    )]
    pub alpha: String,
    /// Output directory: polar files, XFOIL scripts, manifest.json (the cache).
    #[arg(long, value_name = "DIR", default_value = "polars")]
    pub out: PathBuf,
    /// XFOIL processes at a time [default: available parallelism].
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// XFOIL viscous iterations per angle (`ITER`).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub iter: u32,
    /// Transition amplification exponent N_crit (`VPAR N`; 9 is XFOIL's
    /// default, an average wind tunnel).
    #[arg(long, value_name = "X", default_value_t = DEFAULT_NCRIT, allow_negative_numbers = true)]
    pub ncrit: f64,
}

/// Runs `liftprop polars`: every (Re, Mach) polar that is not cached is made
/// with XFOIL; progress and the missing angles go to stderr.
///
/// Angles XFOIL cannot converge are reported, not an error (post-stall
/// angles often fail); a polar left with fewer than two angles, which no
/// reader can use, is an error after everything else has been written.
pub fn run(args: &PolarsArgs) -> anyhow::Result<()> {
    let plan = Plan::from_args(args)?;
    let outcomes = execute(&plan)?;
    let unusable: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.entry.angles_requested - o.entry.missing_alpha_deg.len() < 2)
        .map(|o| o.entry.file.as_str())
        .collect();
    if !unusable.is_empty() {
        anyhow::bail!(
            "XFOIL converged fewer than 2 angles for {} of {} polars ({}); see {}",
            unusable.len(),
            outcomes.len(),
            unusable.join(", "),
            plan.out.join(MANIFEST).display()
        );
    }
    Ok(())
}

/// A bad command-line argument: exit code 2, like a bad case.
fn bad(message: String) -> anyhow::Error {
    BadInput(message).into()
}

// ---------------------------------------------------------------------------
// Validated request

/// The validated request: everything `execute` needs.
#[derive(Debug, Clone)]
struct Plan {
    airfoil: Airfoil,
    res: Vec<f64>,
    machs: Vec<f64>,
    alpha: AlphaSpec,
    out: PathBuf,
    jobs: usize,
    iter: u32,
    ncrit: f64,
}

impl Plan {
    fn from_args(args: &PolarsArgs) -> anyhow::Result<Plan> {
        let airfoil = Airfoil::resolve(&args.airfoil)?;
        let res = parse_list("--re", &args.re, "1e5,2e5,4e5")?;
        for &re in &res {
            if re <= 0.0 {
                return Err(bad(format!("--re: {re} is not a Reynolds number > 0")));
            }
            if significant_digits(re) > 3 {
                return Err(bad(format!(
                    "--re: {re} has more than 3 significant digits; XFOIL's polar file keeps 3, \
                     so it would read back as {}",
                    format_re(round_significant(re, 3))
                )));
            }
        }
        let machs = parse_list("--mach", &args.mach, "0,0.3,0.6")?;
        for &m in &machs {
            if !(0.0..1.0).contains(&m) {
                return Err(bad(format!(
                    "--mach: {m} is outside 0 <= M < 1 (XFOIL is a subsonic code)"
                )));
            }
            if ((m * 1000.0).round() - m * 1000.0).abs() > 1e-6 {
                return Err(bad(format!(
                    "--mach: {m} has more than 3 decimals; XFOIL's polar file keeps 3"
                )));
            }
        }
        let alpha = AlphaSpec::parse(&args.alpha)?;
        let jobs = match args.jobs {
            Some(0) => return Err(bad("--jobs: expected at least 1 process, got 0".into())),
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        if !(1..=10_000).contains(&args.iter) {
            return Err(bad(format!(
                "--iter: expected 1 to 10000 viscous iterations, got {}",
                args.iter
            )));
        }
        if !(args.ncrit.is_finite() && args.ncrit > 0.0 && args.ncrit <= 100.0) {
            return Err(bad(format!(
                "--ncrit: expected a number > 0 (9 is XFOIL's default), got {}",
                args.ncrit
            )));
        }
        Ok(Plan {
            airfoil,
            res,
            machs,
            alpha,
            out: args.out.clone(),
            jobs,
            iter: args.iter,
            ncrit: args.ncrit,
        })
    }

    /// One job per (Re, Mach), Re outer, in the order given.
    fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for &re in &self.res {
            for &mach in &self.machs {
                jobs.push(Job {
                    name: polar_name(&self.airfoil.name, re, mach),
                    re,
                    mach,
                });
            }
        }
        jobs
    }

    /// What the manifest says about a polar before it is run; also the cache key.
    fn request(&self, job: &Job) -> Entry {
        Entry {
            airfoil: self.airfoil.name.clone(),
            source: self.airfoil.source.clone(),
            coordinates_fnv1a64: self.airfoil.hash.map(hex),
            re: job.re,
            mach: job.mach,
            file: format!("{}.pol", job.name),
            alpha_deg: self.alpha,
            iter: self.iter,
            ncrit: self.ncrit,
            angles_requested: self.alpha.count(),
            missing_alpha_deg: Vec::new(),
            recovered_alpha_deg: Vec::new(),
            runs: Vec::new(),
            pol_fnv1a64: None,
        }
    }

    /// Time after which one XFOIL process of `angles` angles is stopped.
    fn timeout(&self, angles: usize) -> Duration {
        let scale = (f64::from(self.iter) / 200.0).max(1.0);
        TIMEOUT_BASE + TIMEOUT_PER_ANGLE.mul_f64(scale * angles as f64)
    }
}

/// One polar to make: one (Re, Mach).
#[derive(Debug, Clone)]
struct Job {
    /// File stem, e.g. `naca4412_re4.0e5_m0.25`.
    name: String,
    re: f64,
    mach: f64,
}

/// A comma-separated list of distinct finite numbers.
fn parse_list(flag: &str, text: &str, example: &str) -> anyhow::Result<Vec<f64>> {
    let trimmed = text.trim();
    if trimmed.is_empty() {
        return Err(bad(format!(
            "{flag}: empty list; give comma-separated numbers, e.g. {flag} {example}"
        )));
    }
    let mut out: Vec<f64> = Vec::new();
    for (i, item) in trimmed.split(',').enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(bad(format!(
                "{flag} `{trimmed}`: entry {} is empty; give comma-separated numbers, e.g. {example}",
                i + 1
            )));
        }
        let v = item
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                bad(format!(
                    "{flag} `{trimmed}`: `{item}` is not a number; give comma-separated numbers, e.g. {example}"
                ))
            })?;
        if out.contains(&v) {
            return Err(bad(format!("{flag}: {item} is listed twice")));
        }
        out.push(v);
    }
    Ok(out)
}

/// Significant digits of the shortest decimal form of `x`.
fn significant_digits(x: f64) -> usize {
    let s = format!("{:e}", x.abs());
    let mantissa = s.split('e').next().unwrap_or("");
    mantissa.chars().filter(char::is_ascii_digit).count()
}

fn round_significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// The requested angles of attack, degrees: every multiple of `step` from
/// `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct AlphaSpec {
    min: f64,
    max: f64,
    step: f64,
}

impl AlphaSpec {
    fn parse(text: &str) -> anyhow::Result<AlphaSpec> {
        let err = |what: String| bad(format!("--alpha `{text}`: {what}"));
        let parts: Vec<&str> = text.split(':').collect();
        let [a, b, s] = parts.as_slice() else {
            return Err(err("expected A:B:STEP in degrees, e.g. -12:18:0.5".into()));
        };
        let num = |t: &str, name: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(format!("{name} `{t}` is not a number (degrees)")))
        };
        let (min, max, step) = (num(a, "A")?, num(b, "B")?, num(s, "STEP")?);
        if step <= 0.0 {
            return Err(err(format!("STEP must be > 0, got {step}")));
        }
        if step < 0.01 {
            return Err(err(format!(
                "STEP must be at least 0.01° (XFOIL writes α with 3 decimals), got {step}"
            )));
        }
        if min >= max {
            return Err(err(format!("A must be below B, got A = {min}, B = {max}")));
        }
        if min > 0.0 || max < 0.0 {
            return Err(err(format!(
                "the sweeps start at α = 0, so A <= 0 <= B is needed, got A = {min}, B = {max}"
            )));
        }
        if min < -90.0 || max > 90.0 {
            return Err(err("A and B must lie within ±90°".into()));
        }
        for (name, v) in [("A", min), ("B", max)] {
            let k = v / step;
            if (k - k.round()).abs() > 1e-6 {
                return Err(err(format!(
                    "{name} = {v} is not a multiple of STEP = {step} (every angle is k·STEP, \
                     the sweeps start at 0)"
                )));
            }
        }
        let spec = AlphaSpec { min, max, step };
        if spec.count() > 10_000 {
            return Err(err(format!(
                "{} angles; at most 10000 (use a larger STEP)",
                spec.count()
            )));
        }
        Ok(spec)
    }

    /// Index of the lowest angle (α = k·step).
    fn kmin(&self) -> i64 {
        (self.min / self.step).round() as i64
    }

    /// Index of the highest angle.
    fn kmax(&self) -> i64 {
        (self.max / self.step).round() as i64
    }

    fn count(&self) -> usize {
        (self.kmax() - self.kmin() + 1) as usize
    }

    /// Angle k·step in degrees, without binary noise (3 × 0.1 prints as 0.3).
    fn angle(&self, k: i64) -> f64 {
        snap(k as f64 * self.step)
    }

    /// Index of an angle read from a polar file (3 decimals), if it is one of
    /// the requested ones.
    fn index_of(&self, alpha_deg: f64) -> Option<i64> {
        let k = (alpha_deg / self.step).round();
        let close = (alpha_deg - k * self.step).abs() <= 6e-4 + 1e-6 * alpha_deg.abs();
        let k = k as i64;
        (close && (self.kmin()..=self.kmax()).contains(&k)).then_some(k)
    }

    fn close(&self, other: &AlphaSpec) -> bool {
        close(self.min, other.min) && close(self.max, other.max) && close(self.step, other.step)
    }
}

/// `x` rounded to 1e-9 (and −0 made 0), for printing angles.
fn snap(x: f64) -> f64 {
    (x * 1e9).round() / 1e9 + 0.0
}

/// Shortest decimal form of a number, as it goes into scripts and messages.
fn fmt_num(x: f64) -> String {
    format!("{}", snap(x))
}

/// Equal up to the rounding of a JSON round trip.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

// ---------------------------------------------------------------------------
// Names

/// Re in the file-name and script form of the shipped polars: mantissa with
/// at least one decimal, `e`, exponent (`4.0e5`, `1.2e6`, `1.25e5`). Exact:
/// it reads back as the same number.
fn format_re(re: f64) -> String {
    let s = format!("{re:e}");
    match s.split_once('e') {
        Some((m, e)) if !m.contains('.') => format!("{m}.0e{e}"),
        _ => s,
    }
}

/// Mach with 2 decimals (`0.25`, `0.70`), 3 where the number needs them.
fn format_mach(mach: f64) -> String {
    let two = format!("{mach:.2}");
    if two.parse::<f64>().is_ok_and(|v| v == mach) {
        two
    } else {
        format!("{mach:.3}")
    }
}

/// File stem of a polar: `<airfoil>_re<Re>_m<Mach>`, e.g. `naca4412_re4.0e5_m0.25`.
fn polar_name(airfoil: &str, re: f64, mach: f64) -> String {
    format!("{airfoil}_re{}_m{}", format_re(re), format_mach(mach))
}

/// FNV-1a, 64 bit: a simple, dependency-free content hash for the cache key
/// of a coordinate file and for noticing a polar file changed since it was made.
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn hex(h: u64) -> String {
    format!("{h:016x}")
}

// ---------------------------------------------------------------------------
// Airfoil

/// The airfoil: its name in file names, what the user gave, and for a
/// coordinate file the hash of its bytes and the labelled copy XFOIL loads.
#[derive(Debug, Clone)]
struct Airfoil {
    /// In file names: `naca4412`, or the sanitised stem of a coordinate file.
    name: String,
    /// As given in messages and the manifest: `NACA 4412` or the file path.
    source: String,
    /// FNV-1a 64 of a coordinate file's bytes (`None` for a NACA designation).
    hash: Option<u64>,
    /// The XFOIL command that creates the airfoil.
    command: String,
    /// For a coordinate file: the text of `<name>.dat`, always with a name line.
    coordinates: Option<String>,
}

/// What `--airfoil` says, before looking at the file system.
#[derive(Debug, PartialEq)]
enum Naca {
    /// Not written like a NACA designation: a file path.
    File,
    /// The digits of a designation XFOIL's generator makes.
    Valid(String),
    /// Written like one, but XFOIL cannot make it (why).
    Invalid(String),
}

fn parse_naca(text: &str) -> Naca {
    let lower = text.trim().to_ascii_lowercase();
    let Some(rest) = lower.strip_prefix("naca") else {
        return Naca::File;
    };
    let digits = rest.trim_start_matches([' ', '-', '_']);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Naca::File;
    }
    let d: Vec<u8> = digits.bytes().map(|b| b - b'0').collect();
    match d.len() {
        4 => {
            if d[2] == 0 && d[3] == 0 {
                Naca::Invalid(format!("NACA {digits} has zero thickness"))
            } else if d[0] != 0 && d[1] == 0 {
                Naca::Invalid(format!(
                    "NACA {digits}: {}% camber needs a camber position digit 1-9",
                    d[0]
                ))
            } else {
                Naca::Valid(digits.to_string())
            }
        }
        5 => {
            // XFOIL 6.99's generator knows the non-reflexed mean lines only;
            // for others it prints an error and leaves no airfoil, and the
            // script would then run on nothing.
            let line = &digits[..3];
            if !["210", "220", "230", "240", "250"].contains(&line) {
                Naca::Invalid(format!(
                    "NACA {digits}: XFOIL's 5-digit generator knows the mean lines 210, 220, 230, \
                     240 and 250 (the first three digits), not {line}"
                ))
            } else if &digits[3..] == "00" {
                Naca::Invalid(format!("NACA {digits} has zero thickness"))
            } else {
                Naca::Valid(digits.to_string())
            }
        }
        n => Naca::Invalid(format!(
            "NACA designations have 4 or 5 digits, `{digits}` has {n}"
        )),
    }
}

impl Airfoil {
    fn resolve(text: &str) -> anyhow::Result<Airfoil> {
        let naca = parse_naca(text);
        if let Naca::Valid(digits) = &naca {
            return Ok(Airfoil {
                name: format!("naca{digits}"),
                source: format!("NACA {digits}"),
                hash: None,
                command: format!("NACA {digits}"),
                coordinates: None,
            });
        }
        let path = Path::new(text);
        let bytes = match fs::read(path) {
            Ok(b) => b,
            Err(e) => {
                return Err(bad(match naca {
                    Naca::Invalid(why) => {
                        format!("--airfoil `{text}`: {why}; nor is it a readable file ({e})")
                    }
                    _ => format!(
                        "--airfoil `{text}`: not a NACA 4- or 5-digit designation (e.g. naca4412, \
                         NACA 23012) and not a readable coordinate file ({e})"
                    ),
                }));
            }
        };
        let name = name_from_path(path);
        let coordinates = labelled_coordinates(&bytes, &name)
            .map_err(|why| bad(format!("--airfoil {}: {why}", path.display())))?;
        Ok(Airfoil {
            command: format!("LOAD {name}.dat"),
            hash: Some(fnv1a64(&bytes)),
            source: path.display().to_string(),
            coordinates: Some(coordinates),
            name,
        })
    }
}

/// Airfoil name from a file name: the lower-case stem, anything but letters,
/// digits, `.`, `-` and `_` replaced by `_`, at most [`MAX_NAME_LEN`] long.
fn name_from_path(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .take(MAX_NAME_LEN)
        .collect();
    if name.is_empty() || name.starts_with('.') {
        format!("airfoil{name}")
    } else {
        name
    }
}

/// Numbers of a coordinate line (separated by blanks or commas), `None` if
/// any field is not a finite number.
fn numbers(line: &str) -> Option<Vec<f64>> {
    line.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|f| !f.is_empty())
        .map(|f| f.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

/// Checks a coordinate file in XFOIL's format and returns it with a name
/// line: XFOIL asks for a name on stdin when it loads a plain file, which
/// would derail the script.
fn labelled_coordinates(bytes: &[u8], name: &str) -> Result<String, String> {
    let text = String::from_utf8_lossy(bytes);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .peekable();
    let label = match lines.peek() {
        None => return Err("the file is empty; expected a name line and x y pairs".into()),
        Some((_, first)) if numbers(first).is_none() => {
            let label = first.trim().to_string();
            lines.next();
            label
        }
        // A plain file: label it with its name, made non-numeric so that
        // XFOIL does not take the label for coordinates.
        Some(_) if numbers(name).is_some() => format!("airfoil {name}"),
        Some(_) => name.to_string(),
    };
    let mut out = format!("{label}\n");
    let mut xs = Vec::new();
    for (i, line) in lines {
        match numbers(line) {
            Some(v) if v.len() == 2 => {
                xs.push(v[0]);
                out.push_str(line.trim());
                out.push('\n');
            }
            Some(v) => {
                return Err(format!(
                    "line {}: expected 2 numbers (x y), found {} (multi-element and ISES \
                     files are not supported)",
                    i + 1,
                    v.len()
                ));
            }
            None => {
                return Err(format!(
                    "line {}: `{}` is not an x y pair of numbers",
                    i + 1,
                    line.trim()
                ));
            }
        }
    }
    if xs.len() < 10 {
        return Err(format!(
            "{} coordinate points; at least 10 are needed for XFOIL's paneling",
            xs.len()
        ));
    }
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    if hi - lo <= 0.0 {
        return Err("all points have the same x: not an airfoil".into());
    }
    Ok(out)
}

// ---------------------------------------------------------------------------
// XFOIL scripts

/// The commands that set up the airfoil and the viscous operating point.
fn script_head(plan: &Plan, job: &Job) -> String {
    format!(
        "{}\nPANE\nOPER\nVISC {}\nMACH {}\nITER {}\nVPAR\nN {}\n\n",
        plan.airfoil.command,
        format_re(job.re),
        format_mach(job.mach),
        plan.iter,
        fmt_num(plan.ncrit)
    )
}

/// Accumulation into `<name>.pol` around `commands`, then leave XFOIL.
fn script_tail(job: &Job, commands: &str) -> String {
    format!("PACC\n{}.pol\n\n{commands}PACC\n\nQUIT\n", job.name)
}

/// Which part of a polar a process makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sweep {
    /// 0 up to B.
    Up,
    /// −STEP down to A.
    Down,
}

/// Script of a sweep, `None` when it has no angles (the down sweep for A = 0).
fn sweep_script(plan: &Plan, job: &Job, sweep: Sweep) -> Option<String> {
    let a = &plan.alpha;
    let step = fmt_num(a.step);
    let commands = match sweep {
        Sweep::Up if a.kmax() == 0 => "ALFA 0\n".to_string(),
        Sweep::Up => format!("ASEQ 0 {} {step}\n", fmt_num(a.max)),
        Sweep::Down if a.kmin() == 0 => return None,
        Sweep::Down if a.kmin() == -1 => format!("ALFA -{step}\n"),
        Sweep::Down => format!("ASEQ -{step} {} -{step}\n", fmt_num(a.min)),
    };
    Some(script_head(plan, job) + &script_tail(job, &commands))
}

/// Script of a retry: converge `from` (not recorded: accumulation starts
/// after it), then `alpha`.
///
/// The usual XFOIL advice is `INIT` before a retry; in a fresh process the boundary layer is
/// initialised anew anyway, and Debian's 6.99 dies with SIGFPE on `INIT`
/// before the first solution (checked: `INIT` then `ALFA` in a fresh process
/// crashes, `ALFA` alone does not), so the script leaves it out.
fn retry_script(plan: &Plan, job: &Job, from: Option<f64>, alpha: f64) -> String {
    let mut s = script_head(plan, job);
    if let Some(f) = from {
        s.push_str(&format!("ALFA {}\n", fmt_num(f)));
    }
    s + &script_tail(job, &format!("ALFA {}\n", fmt_num(alpha)))
}

// ---------------------------------------------------------------------------
// Manifest and cache

/// `DIR/manifest.json`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Manifest {
    #[serde(default)]
    generator: String,
    #[serde(default)]
    xfoil: String,
    polars: Vec<Entry>,
}

/// One polar in the manifest: the request (the cache key) and the result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Entry {
    /// Airfoil name in the file name.
    airfoil: String,
    /// The airfoil as given: `NACA 4412` or the coordinate file's path.
    source: String,
    /// FNV-1a 64 (hex) of the coordinate file's bytes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    coordinates_fnv1a64: Option<String>,
    re: f64,
    mach: f64,
    /// The polar file, relative to DIR.
    file: String,
    alpha_deg: AlphaSpec,
    iter: u32,
    ncrit: f64,
    angles_requested: usize,
    /// Requested angles (degrees) not in the file: XFOIL did not converge
    /// them, also not on the retry.
    missing_alpha_deg: Vec<f64>,
    /// Angles the sweeps missed that a retry recovered.
    #[serde(default)]
    recovered_alpha_deg: Vec<f64>,
    /// Every XFOIL process, in order.
    runs: Vec<RunRecord>,
    /// FNV-1a 64 (hex) of the polar file as written: a changed file is remade.
    #[serde(default)]
    pol_fnv1a64: Option<String>,
}

/// How one XFOIL process ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RunRecord {
    /// `up`, `down` or `retry`.
    kind: String,
    /// The script it read, relative to DIR.
    script: String,
    /// Exit code of `xvfb-run xfoil` (XFOIL's own; 128 + n when XFOIL died of
    /// signal n, e.g. 136 for SIGFPE); `None` when it did not start or was stopped.
    exit_code: Option<i32>,
    /// In words: `ok`, `crashed: SIGFPE ...`, `stopped after ... s`, ...
    status: String,
}

/// Same request: the same airfoil (for a file: the same bytes), Re, Mach,
/// angles, iterations and N_crit, into the same file.
fn same_request(a: &Entry, b: &Entry) -> bool {
    a.file == b.file
        && a.airfoil == b.airfoil
        && a.coordinates_fnv1a64 == b.coordinates_fnv1a64
        && close(a.re, b.re)
        && close(a.mach, b.mach)
        && a.alpha_deg.close(&b.alpha_deg)
        && a.iter == b.iter
        && close(a.ncrit, b.ncrit)
}

/// The manifest entry that makes `request` unnecessary: same request, and
/// its polar file is still there as it was written.
fn find_cached<'a>(old: &'a [Entry], request: &Entry, dir: &Path) -> Option<&'a Entry> {
    old.iter().find(|e| {
        same_request(e, request)
            && fs::read(dir.join(&e.file)).is_ok_and(|bytes| {
                e.pol_fnv1a64
                    .as_deref()
                    .is_none_or(|h| h == hex(fnv1a64(&bytes)))
            })
    })
}

/// Reads the manifest; a missing one is empty, an unreadable one is ignored
/// with a warning (everything is then recomputed, nothing is lost).
fn load_manifest(dir: &Path, progress: &Progress) -> Manifest {
    let path = dir.join(MANIFEST);
    match fs::read_to_string(&path) {
        Ok(text) => match serde_json::from_str::<Manifest>(&text) {
            Ok(m) => m,
            Err(e) => {
                progress.say(&format!(
                    "warning: ignoring {} ({e}); recomputing",
                    path.display()
                ));
                Manifest::default()
            }
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Manifest::default(),
        Err(e) => {
            progress.say(&format!(
                "warning: cannot read {} ({e}); recomputing",
                path.display()
            ));
            Manifest::default()
        }
    }
}

/// The new manifest: this run's entries, plus the old entries for other
/// files that are still in DIR (an earlier run with other Re or Mach).
fn merge(old: Vec<Entry>, new: Vec<Entry>, dir: &Path) -> Manifest {
    let mut polars: Vec<Entry> = old
        .into_iter()
        .filter(|e| !new.iter().any(|n| n.file == e.file) && dir.join(&e.file).is_file())
        .collect();
    polars.extend(new);
    polars.sort_by(|a, b| {
        a.airfoil
            .cmp(&b.airfoil)
            .then(a.re.total_cmp(&b.re))
            .then(a.mach.total_cmp(&b.mach))
            .then(a.file.cmp(&b.file))
    });
    Manifest {
        generator: format!("liftprop {} (liftprop polars)", env!("CARGO_PKG_VERSION")),
        xfoil: "xfoil (Debian's XFOIL 6.99) under `xvfb-run -a`, one process per script".into(),
        polars,
    }
}

/// Writes the manifest through a temporary file, so an interrupted write
/// cannot leave half a manifest.
fn write_manifest(dir: &Path, manifest: &Manifest) -> anyhow::Result<()> {
    let path = dir.join(MANIFEST);
    let tmp = dir.join(format!("{MANIFEST}.tmp"));
    let text = serde_json::to_string_pretty(manifest)? + "\n";
    fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

// ---------------------------------------------------------------------------
// Running

/// Progress and messages on stderr; a bar on a terminal, plain lines otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(total: usize) -> Progress {
        use std::io::IsTerminal;
        let bar = (std::io::stderr().is_terminal() && total > 1).then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "polars {bar:40} {pos}/{len} polars {elapsed}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Progress { bar }
    }

    fn say(&self, message: &str) {
        match &self.bar {
            Some(b) => b.println(message),
            None => errln!("{message}"),
        }
    }

    fn tick(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// One polar of the run and whether it came from the cache.
#[derive(Debug, Clone)]
struct Outcome {
    entry: Entry,
    cached: bool,
}

/// Makes (or finds in the cache) every polar of the plan, writes the
/// manifest, reports on stderr.
fn execute(plan: &Plan) -> anyhow::Result<Vec<Outcome>> {
    let dir = &plan.out;
    let scripts = dir.join(SCRIPTS);
    let jobs = plan.jobs();
    let old = load_manifest(dir, &Progress { bar: None }).polars;

    let mut outcomes: Vec<Option<Outcome>> = vec![None; jobs.len()];
    let mut pending: Vec<usize> = Vec::new();
    for (i, job) in jobs.iter().enumerate() {
        match find_cached(&old, &plan.request(job), dir) {
            Some(e) => {
                errln!("{}: cached", job.name);
                outcomes[i] = Some(Outcome {
                    entry: e.clone(),
                    cached: true,
                });
            }
            None => pending.push(i),
        }
    }

    let mut failures: Vec<String> = Vec::new();
    if !pending.is_empty() {
        check_tools()?;
        fs::create_dir_all(&scripts)
            .with_context(|| format!("--out: cannot create {}", scripts.display()))?;
        if let Some(text) = &plan.airfoil.coordinates {
            let path = scripts.join(format!("{}.dat", plan.airfoil.name));
            fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        }
        let workers = plan.jobs.min(pending.len());
        errln!(
            "polars: {} of {} polars of {} to make with XFOIL, {} process{} at a time, into {}",
            pending.len(),
            jobs.len(),
            plan.airfoil.source,
            workers,
            if workers == 1 { "" } else { "es" },
            dir.display()
        );
        let progress = Progress::new(pending.len());
        let next = AtomicUsize::new(0);
        let done = AtomicUsize::new(0);
        let results: Mutex<Vec<(usize, anyhow::Result<Entry>)>> = Mutex::new(Vec::new());
        std::thread::scope(|s| {
            for _ in 0..workers {
                s.spawn(|| {
                    loop {
                        let n = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&i) = pending.get(n) else { break };
                        let job = &jobs[i];
                        let t0 = Instant::now();
                        let result = make_polar(plan, job, &progress);
                        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                        progress.say(&match &result {
                            Ok(e) => format!(
                                "[{k}/{}] {}: {} of {} angles in {:.1} s{}",
                                pending.len(),
                                job.name,
                                e.angles_requested - e.missing_alpha_deg.len(),
                                e.angles_requested,
                                t0.elapsed().as_secs_f64(),
                                describe_gaps(e)
                            ),
                            Err(err) => {
                                format!("[{k}/{}] {}: failed: {err:#}", pending.len(), job.name)
                            }
                        });
                        progress.tick();
                        results
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .push((i, result));
                    }
                });
            }
        });
        progress.finish();
        let results = results.into_inner().unwrap_or_else(|p| p.into_inner());
        for (i, result) in results {
            match result {
                Ok(entry) => {
                    outcomes[i] = Some(Outcome {
                        entry,
                        cached: false,
                    })
                }
                Err(e) => failures.push(format!("{}: {e:#}", jobs[i].name)),
            }
        }
    }

    let outcomes: Vec<Outcome> = outcomes.into_iter().flatten().collect();
    let manifest = merge(old, outcomes.iter().map(|o| o.entry.clone()).collect(), dir);
    write_manifest(dir, &manifest)?;
    summarise(&outcomes, dir);
    if !failures.is_empty() {
        anyhow::bail!(
            "{} polar{} could not be made:\n  {}",
            failures.len(),
            if failures.len() == 1 { "" } else { "s" },
            failures.join("\n  ")
        );
    }
    Ok(outcomes)
}

/// `, missing α = ...` and `, recovered by retry ...` for a progress line.
fn describe_gaps(e: &Entry) -> String {
    let mut s = String::new();
    if !e.recovered_alpha_deg.is_empty() {
        s += &format!(
            ", recovered by retry α = {}",
            list_deg(&e.recovered_alpha_deg)
        );
    }
    if !e.missing_alpha_deg.is_empty() {
        s += &format!(", missing α = {}", list_deg(&e.missing_alpha_deg));
    }
    let crashes = e.runs.iter().filter(|r| r.exit_code != Some(0)).count();
    if crashes > 0 {
        s += &format!(
            ", {crashes} XFOIL process{} ended abnormally",
            if crashes == 1 { "" } else { "es" }
        );
    }
    s
}

fn list_deg(angles: &[f64]) -> String {
    angles
        .iter()
        .map(|&a| fmt_num(a))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The missing angles of every polar, on stderr.
fn summarise(outcomes: &[Outcome], dir: &Path) {
    let gaps: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| !o.entry.missing_alpha_deg.is_empty())
        .collect();
    let cached = outcomes.iter().filter(|o| o.cached).count();
    errln!(
        "polars: {} polar{} in {} ({} cached, {} made); {} with missing angles{}",
        outcomes.len(),
        if outcomes.len() == 1 { "" } else { "s" },
        dir.display(),
        cached,
        outcomes.len() - cached,
        gaps.len(),
        if gaps.is_empty() { "" } else { ":" }
    );
    for o in gaps {
        errln!(
            "  {}: missing α = {} ({} of {})",
            o.entry.file,
            list_deg(&o.entry.missing_alpha_deg),
            o.entry.missing_alpha_deg.len(),
            o.entry.angles_requested
        );
    }
    errln!("polars: manifest {}", dir.join(MANIFEST).display());
}

/// Makes one polar: fresh file, up and down sweeps, retries of the missing
/// angles, and the manifest entry.
fn make_polar(plan: &Plan, job: &Job, progress: &Progress) -> anyhow::Result<Entry> {
    let dir = &plan.out;
    let pol = dir.join(format!("{}.pol", job.name));
    remove_if_exists(&pol)?;
    remove_old_scripts(&dir.join(SCRIPTS), &job.name)?;
    let a = plan.alpha;
    let mut runs = Vec::new();
    for (sweep, kind, angles) in [
        (Sweep::Up, "up", (a.kmax() + 1) as usize),
        (Sweep::Down, "down", (-a.kmin()) as usize),
    ] {
        if let Some(script) = sweep_script(plan, job, sweep) {
            runs.push(run_xfoil(
                plan,
                job,
                kind,
                &format!("{}_{kind}.in", job.name),
                &script,
                angles,
            )?);
        }
    }
    let mut present = present_indices(&a, &pol)?;
    let mut missing: Vec<i64> = (a.kmin()..=a.kmax())
        .filter(|k| !present.contains(k))
        .collect();
    // Outward from 0, so that a recovered angle can be the start of the next.
    missing.sort_by_key(|&k| (k.abs(), k < 0));
    let mut recovered = Vec::new();
    for k in missing {
        let from = neighbour(&present, k).map(|j| a.angle(j));
        let alpha = a.angle(k);
        let script = retry_script(plan, job, from, alpha);
        let name = format!("{}_retry_a{}.in", job.name, fmt_num(alpha));
        runs.push(run_xfoil(plan, job, "retry", &name, &script, 2)?);
        present = present_indices(&a, &pol)?;
        if present.contains(&k) {
            recovered.push(alpha);
        }
    }
    let missing: Vec<f64> = (a.kmin()..=a.kmax())
        .filter(|k| !present.contains(k))
        .map(|k| a.angle(k))
        .collect();
    let bytes = match fs::read(&pol) {
        Ok(b) => Some(b),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(e).with_context(|| format!("reading {}", pol.display())),
    };
    if let Some(b) = &bytes {
        check_polar(&String::from_utf8_lossy(b), job, progress);
    }
    Ok(Entry {
        missing_alpha_deg: missing,
        recovered_alpha_deg: recovered,
        runs,
        pol_fnv1a64: bytes.map(|b| hex(fnv1a64(&b))),
        ..plan.request(job)
    })
}

/// Warns when the file XFOIL wrote does not read back as the polar asked for.
fn check_polar(text: &str, job: &Job, progress: &Progress) {
    let file = format!("{}.pol", job.name);
    if angles_in(text).len() < 2 {
        return;
    }
    match liftprop::airfoil::xfoil::parse(text, &file) {
        Ok(t) if (t.reynolds / job.re - 1.0).abs() > 1e-6 || (t.mach - job.mach).abs() > 1e-6 => {
            progress.say(&format!(
                "warning: {file} reads back as Re = {}, Mach = {}, not Re = {}, Mach = {}",
                t.reynolds, t.mach, job.re, job.mach
            ));
        }
        Ok(_) => {}
        Err(e) => progress.say(&format!("warning: {e}")),
    }
}

/// The converged angle nearest to `k` (the one nearer 0 on a tie), the start
/// of its retry.
fn neighbour(present: &BTreeSet<i64>, k: i64) -> Option<i64> {
    present
        .iter()
        .copied()
        .min_by_key(|&j| ((j - k).abs(), j.abs()))
}

/// The angles (degrees) in the rows of an XFOIL polar file; rows that do not
/// read (a line cut short by a crash) are skipped.
fn angles_in(text: &str) -> Vec<f64> {
    text.lines()
        .skip_while(|l| !l.trim_start().starts_with("------"))
        .skip(1)
        .filter_map(|l| {
            let v = numbers(l)?;
            (v.len() >= 5).then(|| v[0])
        })
        .collect()
}

/// Indices of the requested angles present in a polar file (none if absent).
fn present_indices(a: &AlphaSpec, pol: &Path) -> anyhow::Result<BTreeSet<i64>> {
    match fs::read(pol) {
        Ok(b) => Ok(angles_in(&String::from_utf8_lossy(&b))
            .into_iter()
            .filter_map(|x| a.index_of(x))
            .collect()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(BTreeSet::new()),
        Err(e) => Err(e).with_context(|| format!("reading {}", pol.display())),
    }
}

fn remove_if_exists(path: &Path) -> anyhow::Result<()> {
    match fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e).with_context(|| format!("removing the old {}", path.display())),
    }
}

/// Removes the scripts of an earlier run of this polar, so that DIR/xfoil
/// holds exactly the scripts behind the current file.
fn remove_old_scripts(scripts: &Path, name: &str) -> anyhow::Result<()> {
    let entries =
        fs::read_dir(scripts).with_context(|| format!("reading {}", scripts.display()))?;
    let retry = format!("{name}_retry_a");
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let ours = file == format!("{name}_up.in")
            || file == format!("{name}_down.in")
            || file
                .strip_prefix(&retry)
                .and_then(|r| r.strip_suffix(".in"))
                .is_some_and(|a| a.parse::<f64>().is_ok());
        if ours {
            remove_if_exists(&entry.path())?;
        }
    }
    Ok(())
}

/// Programs a run needs: XFOIL, and xvfb-run with the xauth it calls.
const TOOLS: [&str; 3] = ["xfoil", "xvfb-run", "xauth"];

fn on_path(program: &str) -> bool {
    let Some(path) = std::env::var_os("PATH") else {
        return false;
    };
    std::env::split_paths(&path).any(|d| is_executable(&d.join(program)))
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(p: &Path) -> bool {
    p.is_file()
}

fn missing_tools() -> Vec<&'static str> {
    TOOLS.into_iter().filter(|t| !on_path(t)).collect()
}

fn check_tools() -> anyhow::Result<()> {
    let missing = missing_tools();
    if missing.is_empty() {
        return Ok(());
    }
    anyhow::bail!(
        "{} not found on PATH: liftprop polars runs XFOIL headless under xvfb-run; \
         install the Debian packages xfoil, xvfb and xauth (apt-get install xfoil xvfb xauth)",
        missing.join(", ")
    )
}

/// Sequence number that keeps the temporary directories of one liftprop
/// process apart.
static WORKDIR_SEQ: AtomicUsize = AtomicUsize::new(0);

/// A fresh, empty temporary working directory, removed when dropped.
struct WorkDir(PathBuf);

impl WorkDir {
    fn new() -> anyhow::Result<WorkDir> {
        let base = std::env::temp_dir();
        loop {
            let n = WORKDIR_SEQ.fetch_add(1, Ordering::Relaxed);
            let path = base.join(format!("liftprop-xfoil-{}-{n}", std::process::id()));
            match fs::create_dir(&path) {
                Ok(()) => return Ok(WorkDir(path)),
                // Left over from an earlier process with the same id: take the next.
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(e).with_context(|| {
                        format!("creating a temporary directory in {}", base.display())
                    });
                }
            }
        }
    }
}

impl Drop for WorkDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Runs one XFOIL process on `script` in a fresh working directory holding
/// the polar file so far (XFOIL appends to it) and the airfoil coordinates;
/// copies the polar file back; records how the process ended.
///
/// An XFOIL crash is a result, not an error: only I/O trouble around the
/// process is.
fn run_xfoil(
    plan: &Plan,
    job: &Job,
    kind: &str,
    script_name: &str,
    script: &str,
    angles: usize,
) -> anyhow::Result<RunRecord> {
    let dir = &plan.out;
    let script_path = dir.join(SCRIPTS).join(script_name);
    fs::write(&script_path, script)
        .with_context(|| format!("writing {}", script_path.display()))?;
    let work = WorkDir::new()?;
    let pol_name = format!("{}.pol", job.name);
    let pol = dir.join(&pol_name);
    if pol.is_file() {
        fs::copy(&pol, work.0.join(&pol_name))
            .with_context(|| format!("copying {} to {}", pol.display(), work.0.display()))?;
    }
    if let Some(text) = &plan.airfoil.coordinates {
        let path = work.0.join(format!("{}.dat", plan.airfoil.name));
        fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    let stderr_path = work.0.join("stderr.txt");
    let stderr = fs::File::create(&stderr_path)
        .with_context(|| format!("creating {}", stderr_path.display()))?;
    let mut command = Command::new("xvfb-run");
    command
        .args(["-a", "xfoil"])
        .current_dir(&work.0)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(stderr);
    #[cfg(unix)]
    {
        // Own process group: on a timeout the group (xvfb-run, Xvfb, xfoil)
        // is stopped together, not just the xvfb-run shell.
        use std::os::unix::process::CommandExt;
        command.process_group(0);
    }
    let record = |exit_code: Option<i32>, status: String| RunRecord {
        kind: kind.to_string(),
        script: format!("{SCRIPTS}/{script_name}"),
        exit_code,
        status,
    };
    let mut child = match command.spawn() {
        Ok(c) => c,
        Err(e) => return Ok(record(None, format!("could not start xvfb-run: {e}"))),
    };
    if let Some(mut stdin) = child.stdin.take() {
        // A write error means XFOIL already ended; its status tells why.
        let _ = stdin.write_all(script.as_bytes());
    }
    let timeout = plan.timeout(angles);
    let status = wait_with_timeout(&mut child, timeout)
        .with_context(|| format!("waiting for XFOIL ({script_name})"))?;
    let made = work.0.join(&pol_name);
    if made.is_file() {
        fs::copy(&made, &pol).with_context(|| format!("copying back {}", pol.display()))?;
    }
    let stderr_text = fs::read(&stderr_path)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    Ok(match status {
        Some(s) => record(s.code(), describe_status(s, &stderr_text)),
        None => record(
            None,
            format!(
                "stopped after {:.0} s without finishing",
                timeout.as_secs_f64()
            ),
        ),
    })
}

/// Waits for the child; past `timeout` stops its process group and returns `None`.
fn wait_with_timeout(child: &mut Child, timeout: Duration) -> std::io::Result<Option<ExitStatus>> {
    let deadline = Instant::now() + timeout;
    loop {
        if let Some(s) = child.try_wait()? {
            return Ok(Some(s));
        }
        if Instant::now() >= deadline {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    stop(child);
    Ok(None)
}

/// Stops a timed-out XFOIL: TERM to its process group (Xvfb then removes its
/// lock file), KILL after two seconds, then reaps it.
fn stop(child: &mut Child) {
    #[cfg(unix)]
    {
        let group = format!("-{}", child.id());
        for (signal, grace) in [("-TERM", 2000), ("-KILL", 0)] {
            let _ = Command::new("kill")
                .args([signal, "--", &group])
                .stderr(Stdio::null())
                .status();
            for _ in 0..grace / 20 {
                if matches!(child.try_wait(), Ok(Some(_))) {
                    return;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// An exit status in words, with the last line XFOIL or xvfb-run wrote on
/// stderr when it failed.
fn describe_status(status: ExitStatus, stderr: &str) -> String {
    let last = stderr
        .lines()
        .map(str::trim)
        .rfind(|l| !l.is_empty())
        .unwrap_or("");
    let detail = if last.is_empty() {
        String::new()
    } else {
        format!(" ({last})")
    };
    match status.code() {
        Some(0) => "ok".into(),
        Some(136) => "crashed: SIGFPE, floating-point exception".into(),
        Some(c) if c > 128 => format!("crashed: signal {}{detail}", c - 128),
        Some(c) => format!("exit {c}{detail}"),
        None => {
            #[cfg(unix)]
            {
                use std::os::unix::process::ExitStatusExt;
                if let Some(sig) = status.signal() {
                    return format!("xvfb-run killed by signal {sig}");
                }
            }
            "ended without an exit code".into()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: PolarsArgs,
    }

    fn args(extra: &[&str]) -> Result<PolarsArgs, clap::Error> {
        let mut v = vec!["polars"];
        v.extend_from_slice(extra);
        Cli::try_parse_from(v).map(|c| c.args)
    }

    fn plan_of(extra: &[&str]) -> anyhow::Result<Plan> {
        let a = args(extra).map_err(|e| anyhow::anyhow!("clap: {e}"))?;
        Plan::from_args(&a)
    }

    fn err_of(extra: &[&str]) -> String {
        match plan_of(extra) {
            Ok(p) => panic!("expected an error for {extra:?}, got {p:?}"),
            Err(e) => {
                assert!(e.downcast_ref::<BadInput>().is_some(), "not BadInput: {e}");
                e.to_string()
            }
        }
    }

    /// A unique empty directory under the system's temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(tag: &str) -> TempDir {
            static SEQ: AtomicUsize = AtomicUsize::new(0);
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            let p = std::env::temp_dir().join(format!(
                "liftprop-polars-test-{tag}-{}-{}-{nanos}",
                std::process::id(),
                SEQ.fetch_add(1, Ordering::Relaxed)
            ));
            fs::create_dir_all(&p).unwrap();
            TempDir(p)
        }
        fn path(&self) -> &str {
            self.0.to_str().unwrap()
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn defaults_and_parsing() {
        let a = args(&["--airfoil", "naca4412", "--re", "1e5,2e5,4e5"]).unwrap();
        assert_eq!(a.mach, "0");
        assert_eq!(a.alpha, "-12:18:0.5");
        assert_eq!(a.out, PathBuf::from("polars"));
        assert_eq!(a.jobs, None);
        assert_eq!(a.iter, 200);
        assert_eq!(a.ncrit, 9.0);
        let p = Plan::from_args(&a).unwrap();
        assert_eq!(p.res, vec![1e5, 2e5, 4e5]);
        assert_eq!(p.machs, vec![0.0]);
        assert_eq!(
            (p.alpha.kmin(), p.alpha.kmax(), p.alpha.count()),
            (-24, 36, 61)
        );
        assert!(p.jobs >= 1);
        assert_eq!(p.airfoil.name, "naca4412");
        assert_eq!(p.airfoil.command, "NACA 4412");
        let names: Vec<String> = p.jobs().into_iter().map(|j| j.name).collect();
        assert_eq!(
            names,
            [
                "naca4412_re1.0e5_m0.00",
                "naca4412_re2.0e5_m0.00",
                "naca4412_re4.0e5_m0.00"
            ]
        );

        // Leading minus signs are values, not flags.
        let p = plan_of(&[
            "--airfoil",
            "NACA 23012",
            "--re",
            " 3e5 , 6e5",
            "--mach",
            "0,0.3",
            "--alpha",
            "-4:8:2",
            "--out",
            "x",
            "--jobs",
            "3",
            "--iter",
            "50",
            "--ncrit",
            "7",
        ])
        .unwrap();
        assert_eq!(p.airfoil.name, "naca23012");
        assert_eq!(p.airfoil.command, "NACA 23012");
        assert_eq!(p.res, vec![3e5, 6e5]);
        assert_eq!(p.machs, vec![0.0, 0.3]);
        assert_eq!(
            p.alpha,
            AlphaSpec {
                min: -4.0,
                max: 8.0,
                step: 2.0
            }
        );
        assert_eq!((p.jobs, p.iter, p.ncrit), (3, 50, 7.0));
        assert_eq!(p.jobs().len(), 4);
        assert!(args(&["--re", "1e5"]).is_err(), "--airfoil is required");
        assert!(
            args(&["--airfoil", "naca0012"]).is_err(),
            "--re is required"
        );
    }

    #[test]
    fn bad_input_names_the_argument() {
        let base = ["--airfoil", "naca0012"];
        let with = |more: &[&str]| {
            let mut v = base.to_vec();
            v.extend_from_slice(more);
            err_of(&v)
        };
        for (more, expect) in [
            (&["--re", ""][..], "--re: empty list"),
            (&["--re", "1e5,,2e5"], "--re `1e5,,2e5`: entry 2 is empty"),
            (&["--re", "1e5,abc"], "`abc` is not a number"),
            (&["--re", "inf"], "`inf` is not a number"),
            (&["--re", "0"], "--re: 0 is not a Reynolds number > 0"),
            (
                &["--re", "-1e5"],
                "--re: -100000 is not a Reynolds number > 0",
            ),
            (&["--re", "1e5,1e5"], "--re: 1e5 is listed twice"),
            (&["--re", "123456"], "more than 3 significant digits"),
            (&["--re", "1e5", "--mach", ""], "--mach: empty list"),
            (
                &["--re", "1e5", "--mach", "0.3,x"],
                "--mach `0.3,x`: `x` is not a number",
            ),
            (
                &["--re", "1e5", "--mach", "-0.1"],
                "--mach: -0.1 is outside 0 <= M < 1",
            ),
            (
                &["--re", "1e5", "--mach", "1"],
                "--mach: 1 is outside 0 <= M < 1",
            ),
            (
                &["--re", "1e5", "--mach", "0.2501"],
                "--mach: 0.2501 has more than 3 decimals",
            ),
            (&["--re", "1e5", "--alpha", "-2:4"], "expected A:B:STEP"),
            (&["--re", "1e5", "--alpha", "-2:4:0"], "STEP must be > 0"),
            (&["--re", "1e5", "--alpha", "-2:4:-1"], "STEP must be > 0"),
            (&["--re", "1e5", "--alpha", "4:-2:1"], "A must be below B"),
            (&["--re", "1e5", "--alpha", "2:2:1"], "A must be below B"),
            (&["--re", "1e5", "--alpha", "2:8:1"], "A <= 0 <= B"),
            (&["--re", "1e5", "--alpha", "-8:-2:1"], "A <= 0 <= B"),
            (
                &["--re", "1e5", "--alpha", "-2:x:1"],
                "B `x` is not a number",
            ),
            (
                &["--re", "1e5", "--alpha", "-2.25:4:0.5"],
                "A = -2.25 is not a multiple of STEP",
            ),
            (&["--re", "1e5", "--alpha", "-2:4:0.001"], "at least 0.01"),
            (&["--re", "1e5", "--alpha", "-100:4:1"], "±90°"),
            (
                &["--re", "1e5", "--jobs", "0"],
                "--jobs: expected at least 1",
            ),
            (
                &["--re", "1e5", "--iter", "0"],
                "--iter: expected 1 to 10000",
            ),
            (
                &["--re", "1e5", "--ncrit", "-1"],
                "--ncrit: expected a number > 0",
            ),
            (
                &["--re", "1e5", "--ncrit", "0"],
                "--ncrit: expected a number > 0",
            ),
        ] {
            let e = with(more);
            assert!(e.contains(expect), "{more:?}: `{e}` lacks `{expect}`");
        }
    }

    #[test]
    fn airfoil_names_and_files() {
        for (text, digits) in [
            ("naca4412", "4412"),
            ("NACA 4412", "4412"),
            ("NACA4412", "4412"),
            ("naca-0012", "0012"),
            ("NACA 23012", "23012"),
            ("naca25015", "25015"),
        ] {
            assert_eq!(parse_naca(text), Naca::Valid(digits.into()), "{text}");
        }
        for text in ["e387.dat", "./naca4412", "naca4412.dat", "clark-y", ""] {
            assert_eq!(parse_naca(text), Naca::File, "{text}");
        }
        for (text, why) in [
            ("naca26012", "mean lines 210, 220, 230"),
            ("naca23112", "not 231"),
            ("naca4400", "zero thickness"),
            ("naca23000", "zero thickness"),
            ("naca4012", "camber position"),
            ("naca123", "4 or 5 digits"),
        ] {
            match parse_naca(text) {
                Naca::Invalid(m) => assert!(m.contains(why), "{text}: {m}"),
                other => panic!("{text}: {other:?}"),
            }
            let e = err_of(&["--airfoil", text, "--re", "1e5"]);
            assert!(e.starts_with(&format!("--airfoil `{text}`")), "{e}");
        }
        let e = err_of(&["--airfoil", "/nonexistent/e387.dat", "--re", "1e5"]);
        assert!(
            e.contains("--airfoil") && e.contains("not a readable coordinate file"),
            "{e}"
        );

        // A coordinate file: labelled, plain, broken.
        let dir = TempDir::new("coords");
        let pts: String = (0..=20)
            .map(|i| {
                let x = 1.0 - f64::from(i) / 20.0;
                format!("{x:.4} {:.4}\n", 0.06 * x.sqrt() * (1.0 - x))
            })
            .collect();
        let labelled = dir.0.join("My Foil.dat");
        fs::write(&labelled, format!("My airfoil\n{pts}")).unwrap();
        let a = Airfoil::resolve(labelled.to_str().unwrap()).unwrap();
        assert_eq!(a.name, "my_foil");
        assert_eq!(a.command, "LOAD my_foil.dat");
        assert_eq!(
            a.coordinates.as_deref(),
            Some(format!("My airfoil\n{pts}").as_str())
        );
        assert_eq!(
            a.hash,
            Some(fnv1a64(format!("My airfoil\n{pts}").as_bytes()))
        );
        let plain = dir.0.join("4412.dat");
        fs::write(&plain, &pts).unwrap();
        let a = Airfoil::resolve(plain.to_str().unwrap()).unwrap();
        assert_eq!(a.name, "4412");
        assert_eq!(a.coordinates.unwrap(), format!("airfoil 4412\n{pts}"));
        let broken = dir.0.join("broken.dat");
        fs::write(&broken, format!("name\n{pts}1.0 0.0 7\n")).unwrap();
        let e = err_of(&["--airfoil", broken.to_str().unwrap(), "--re", "1e5"]);
        assert!(e.contains("line 23: expected 2 numbers"), "{e}");
        fs::write(&broken, "name\n1 0\n0 0\n1 0\n").unwrap();
        let e = err_of(&["--airfoil", broken.to_str().unwrap(), "--re", "1e5"]);
        assert!(e.contains("at least 10"), "{e}");
        fs::write(&broken, format!("name\n{pts}x y\n")).unwrap();
        let e = err_of(&["--airfoil", broken.to_str().unwrap(), "--re", "1e5"]);
        assert!(e.contains("`x y` is not an x y pair"), "{e}");
    }

    #[test]
    fn name_formatting() {
        for (re, s) in [
            (4e5, "4.0e5"),
            (1.2e6, "1.2e6"),
            (1e5, "1.0e5"),
            (3e5, "3.0e5"),
            (1.25e5, "1.25e5"),
            (5e4, "5.0e4"),
        ] {
            assert_eq!(format_re(re), s);
            assert_eq!(s.parse::<f64>().unwrap(), re);
        }
        for (m, s) in [
            (0.0, "0.00"),
            (0.25, "0.25"),
            (0.7, "0.70"),
            (0.255, "0.255"),
        ] {
            assert_eq!(format_mach(m), s);
        }
        assert_eq!(polar_name("naca4412", 4e5, 0.25), "naca4412_re4.0e5_m0.25");
        // The shipped polars are named this way, from the Re and Mach in them.
        let files = liftprop::airfoil::builtin::polar_files("naca4412").unwrap();
        for f in files {
            let t = liftprop::airfoil::xfoil::parse(f.text, f.name).unwrap();
            let re = round_significant(t.reynolds, 3);
            assert_eq!(
                format!("{}.pol", polar_name("naca4412", re, t.mach)),
                f.name
            );
        }
        assert_eq!(significant_digits(1.25e5), 3);
        assert_eq!(significant_digits(123456.0), 6);
        assert_eq!(fmt_num(0.1 * 3.0), "0.3");
        assert_eq!(fmt_num(-0.0), "0");
        assert_eq!(
            name_from_path(Path::new("dir/E387 (smoothed).dat")),
            "e387__smoothed_"
        );
        assert_eq!(name_from_path(Path::new(".dat")), "airfoil.dat");
    }

    #[test]
    fn scripts_match_the_shipped_ones() {
        // The shipped scripts are these without the explicit `VPAR / N 9`.
        let p = plan_of(&["--airfoil", "naca4412", "--re", "4e5", "--mach", "0.25"]).unwrap();
        let job = &p.jobs()[0];
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/polars/naca4412/xfoil");
        for (sweep, kind) in [(Sweep::Up, "up"), (Sweep::Down, "down")] {
            let ours = sweep_script(&p, job, sweep).unwrap();
            let shipped = fs::read_to_string(data.join(format!("{}_{kind}.in", job.name))).unwrap();
            assert_eq!(ours.replace("VPAR\nN 9\n\n", ""), shipped, "{kind}");
        }
        let r = retry_script(&p, job, Some(10.5), 11.0);
        assert!(
            r.ends_with(
                "N 9\n\nALFA 10.5\nPACC\nnaca4412_re4.0e5_m0.25.pol\n\nALFA 11\nPACC\n\nQUIT\n"
            ),
            "{r}"
        );
        assert!(!r.contains("INIT"));

        let p = plan_of(&["--airfoil", "naca0012", "--re", "3e5", "--alpha", "0:3:1"]).unwrap();
        let job = &p.jobs()[0];
        assert!(sweep_script(&p, job, Sweep::Down).is_none());
        let p = plan_of(&["--airfoil", "naca0012", "--re", "3e5", "--alpha", "-1:0:1"]).unwrap();
        let job = &p.jobs()[0];
        assert!(
            sweep_script(&p, job, Sweep::Up)
                .unwrap()
                .contains("\nALFA 0\n")
        );
        assert!(
            sweep_script(&p, job, Sweep::Down)
                .unwrap()
                .contains("\nALFA -1\n")
        );
        let p = plan_of(&["--airfoil", "naca0012", "--re", "3e5", "--ncrit", "7.5"]).unwrap();
        assert!(
            sweep_script(&p, &p.jobs()[0], Sweep::Up)
                .unwrap()
                .contains("VPAR\nN 7.5\n\n")
        );
    }

    #[test]
    fn fnv1a64_reference_values() {
        // Reference values of the FNV-1a 64-bit hash (Fowler/Noll/Vo test suite).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(hex(0xab), "00000000000000ab");
    }

    #[test]
    fn angles_and_neighbours() {
        let a = AlphaSpec::parse("-2:4:0.5").unwrap();
        assert_eq!(a.index_of(1.5), Some(3));
        assert_eq!(a.index_of(-2.0), Some(-4));
        assert_eq!(a.index_of(1.2), None);
        assert_eq!(a.index_of(4.5), None, "outside the range");
        let text = liftprop::airfoil::builtin::polar_files("naca4412").unwrap()[0].text;
        let angles = angles_in(text);
        assert_eq!(angles.first(), Some(&0.0));
        assert!(angles.len() > 50);
        assert_eq!(angles_in("no table\n"), Vec::<f64>::new());
        let cut = "  ------ ----\n   1.000   0.1\n   2.000   0.2 0.01 0.0 0.0\n";
        assert_eq!(angles_in(cut), vec![2.0]);
        let present: BTreeSet<i64> = [0, 1, 2, 5, -1].into_iter().collect();
        assert_eq!(neighbour(&present, 3), Some(2));
        assert_eq!(neighbour(&present, 4), Some(5));
        assert_eq!(neighbour(&present, -3), Some(-1));
        assert_eq!(neighbour(&BTreeSet::new(), 3), None);
        let tie: BTreeSet<i64> = [2, 4].into_iter().collect();
        assert_eq!(neighbour(&tie, 3), Some(2), "tie: the one nearer 0");
    }

    /// A fake finished run: a polar file and its manifest entry.
    fn fake_run(plan: &Plan) -> (Job, Entry) {
        let job = plan.jobs()[0].clone();
        let text = "fake polar\n";
        fs::write(plan.out.join(format!("{}.pol", job.name)), text).unwrap();
        let entry = Entry {
            pol_fnv1a64: Some(hex(fnv1a64(text.as_bytes()))),
            runs: vec![RunRecord {
                kind: "up".into(),
                script: "xfoil/x_up.in".into(),
                exit_code: Some(0),
                status: "ok".into(),
            }],
            missing_alpha_deg: vec![3.0],
            ..plan.request(&job)
        };
        (job, entry)
    }

    #[test]
    fn cache_matches_only_the_same_request() {
        let dir = TempDir::new("cache");
        let base = ["--airfoil", "naca0012", "--re", "3e5", "--out", dir.path()];
        let plan = plan_of(&[&base[..], &["--alpha", "-2:4:1"]].concat()).unwrap();
        let (job, entry) = fake_run(&plan);
        let old = vec![entry.clone()];
        assert_eq!(
            find_cached(&old, &plan.request(&job), &plan.out),
            Some(&entry)
        );

        // JSON round trip keeps the match.
        let m = merge(Vec::new(), old.clone(), &plan.out);
        let back: Manifest = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back.polars, old);
        assert!(find_cached(&back.polars, &plan.request(&job), &plan.out).is_some());

        // Any other request parameter: not cached.
        for more in [
            &["--alpha", "-2:4:1", "--ncrit", "7"][..],
            &["--alpha", "-2:4:1", "--iter", "100"],
            &["--alpha", "-2:4:1", "--mach", "0.1"],
            &["--alpha", "-2:5:1"],
            &["--alpha", "-2:4:0.5"],
        ] {
            let mut v = base.to_vec();
            v.extend_from_slice(more);
            let p = plan_of(&v).unwrap();
            assert!(
                find_cached(&old, &p.request(&p.jobs()[0]), &p.out).is_none(),
                "{more:?}"
            );
        }

        // A changed polar file, or none: not cached.
        let pol = plan.out.join(&entry.file);
        fs::write(&pol, "edited\n").unwrap();
        assert!(find_cached(&old, &plan.request(&job), &plan.out).is_none());
        fs::remove_file(&pol).unwrap();
        assert!(find_cached(&old, &plan.request(&job), &plan.out).is_none());
    }

    #[test]
    fn cache_follows_the_coordinate_file_content() {
        let dir = TempDir::new("cache-coords");
        let out = dir.0.join("out");
        fs::create_dir_all(&out).unwrap();
        let coords = dir.0.join("foil.dat");
        let pts: String = (0..=20)
            .map(|i| format!("{} 0.0{}\n", 1.0 - f64::from(i) / 20.0, i % 3))
            .collect();
        fs::write(&coords, format!("foil\n{pts}")).unwrap();
        let argv = [
            "--airfoil",
            coords.to_str().unwrap(),
            "--re",
            "3e5",
            "--out",
            out.to_str().unwrap(),
        ];
        let plan = plan_of(&argv).unwrap();
        let (job, entry) = fake_run(&plan);
        assert_eq!(job.name, "foil_re3.0e5_m0.00");
        assert_eq!(entry.coordinates_fnv1a64, plan.airfoil.hash.map(hex));
        let old = vec![entry];
        assert!(find_cached(&old, &plan.request(&job), &plan.out).is_some());
        fs::write(&coords, format!("foil\n{pts}0.5 0.01\n")).unwrap();
        let changed = plan_of(&argv).unwrap();
        assert!(find_cached(&old, &changed.request(&job), &changed.out).is_none());
    }

    #[test]
    fn cached_run_needs_no_xfoil_and_keeps_other_entries() {
        let dir = TempDir::new("cached-run");
        let plan = plan_of(&[
            "--airfoil",
            "naca0012",
            "--re",
            "3e5",
            "--alpha",
            "-2:4:1",
            "--out",
            dir.path(),
        ])
        .unwrap();
        let (_, entry) = fake_run(&plan);
        // An entry of an earlier run with another Re, whose file is still there.
        let other = Entry {
            re: 6e5,
            file: "naca0012_re6.0e5_m0.00.pol".into(),
            ..entry.clone()
        };
        fs::write(plan.out.join(&other.file), "other\n").unwrap();
        // And one whose file is gone: dropped.
        let gone = Entry {
            re: 9e5,
            file: "naca0012_re9.0e5_m0.00.pol".into(),
            ..entry.clone()
        };
        let m = merge(
            Vec::new(),
            vec![gone, other.clone(), entry.clone()],
            &plan.out,
        );
        write_manifest(&plan.out, &m).unwrap();
        let pol = plan.out.join(&entry.file);
        let before = fs::metadata(&pol).unwrap().modified().unwrap();
        let outcomes = execute(&plan).unwrap();
        assert_eq!(outcomes.len(), 1);
        assert!(outcomes[0].cached);
        assert_eq!(outcomes[0].entry, entry);
        assert_eq!(fs::metadata(&pol).unwrap().modified().unwrap(), before);
        let text = fs::read_to_string(plan.out.join(MANIFEST)).unwrap();
        let m: Manifest = serde_json::from_str(&text).unwrap();
        assert_eq!(m.polars, vec![entry, other]);

        // A broken manifest is ignored, not an error (the polars are remade).
        fs::write(plan.out.join(MANIFEST), "{ not json").unwrap();
        assert!(
            load_manifest(&plan.out, &Progress { bar: None })
                .polars
                .is_empty()
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_hung_process_is_stopped_with_its_whole_group() {
        use std::os::unix::process::CommandExt;
        let dir = TempDir::new("timeout");
        let pidfile = dir.0.join("pid");
        // A shell with a background grandchild, as xvfb-run has Xvfb and xfoil.
        let mut child = Command::new("sh")
            .args([
                "-c",
                "sleep 30 & echo $! > \"$0\"; wait",
                pidfile.to_str().unwrap(),
            ])
            .process_group(0)
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while !pidfile.is_file() || fs::read_to_string(&pidfile).unwrap().trim().is_empty() {
            assert!(t0.elapsed() < Duration::from_secs(5));
            std::thread::sleep(Duration::from_millis(10));
        }
        let status = wait_with_timeout(&mut child, Duration::from_millis(200)).unwrap();
        assert!(status.is_none(), "reported as finished: {status:?}");
        assert!(t0.elapsed() < Duration::from_secs(10));
        let grandchild = fs::read_to_string(&pidfile).unwrap().trim().to_string();
        // The grandchild is gone too (or a zombie of init's, about to be reaped).
        let t1 = Instant::now();
        loop {
            let stat = fs::read_to_string(format!("/proc/{grandchild}/stat")).unwrap_or_default();
            let state = stat.rsplit(") ").next().and_then(|r| r.chars().next());
            if stat.is_empty() || state == Some('Z') {
                break;
            }
            assert!(
                t1.elapsed() < Duration::from_secs(5),
                "grandchild still running: {stat}"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// XFOIL present, or a reason to skip (a failure under LIFTPROP_REQUIRE_XFOIL=1).
    fn xfoil_available() -> bool {
        let missing = missing_tools();
        if missing.is_empty() {
            return true;
        }
        assert!(
            std::env::var("LIFTPROP_REQUIRE_XFOIL").as_deref() != Ok("1"),
            "{} not installed but LIFTPROP_REQUIRE_XFOIL=1",
            missing.join(", ")
        );
        println!("skipped: xfoil not installed");
        false
    }

    #[test]
    fn xfoil_naca0012_polar_and_cache() {
        if !xfoil_available() {
            return;
        }
        let dir = TempDir::new("xfoil");
        let out = dir.0.join("polars");
        let a = args(&[
            "--airfoil",
            "naca0012",
            "--re",
            "3e5",
            "--mach",
            "0",
            "--alpha",
            "-2:4:1",
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .unwrap();
        // A stale file and a stale retry script must not survive.
        fs::create_dir_all(out.join(SCRIPTS)).unwrap();
        let name = "naca0012_re3.0e5_m0.00";
        fs::write(out.join(format!("{name}.pol")), "stale").unwrap();
        fs::write(
            out.join(SCRIPTS).join(format!("{name}_retry_a7.in")),
            "stale",
        )
        .unwrap();
        run(&a).unwrap();

        let pol = out.join(format!("{name}.pol"));
        let text = fs::read_to_string(&pol).unwrap();
        let t = liftprop::airfoil::xfoil::parse(&text, name).unwrap();
        assert!((t.reynolds - 3e5).abs() < 1e-6 * 3e5, "Re {}", t.reynolds);
        assert_eq!(t.mach, 0.0);
        let i2 = t
            .alpha
            .iter()
            .position(|&x| (x - 2f64.to_radians()).abs() < 1e-6)
            .expect("alpha = 2 deg converged");
        assert!((0.15..0.3).contains(&t.cl[i2]), "cl(2°) = {}", t.cl[i2]);
        assert!(out.join(SCRIPTS).join(format!("{name}_up.in")).is_file());
        assert!(out.join(SCRIPTS).join(format!("{name}_down.in")).is_file());
        assert!(
            !out.join(SCRIPTS)
                .join(format!("{name}_retry_a7.in"))
                .exists()
        );

        let m: Manifest =
            serde_json::from_str(&fs::read_to_string(out.join(MANIFEST)).unwrap()).unwrap();
        assert_eq!(m.polars.len(), 1);
        let e = &m.polars[0];
        assert_eq!((e.airfoil.as_str(), e.re, e.mach), ("naca0012", 3e5, 0.0));
        assert_eq!(e.file, format!("{name}.pol"));
        assert_eq!(
            e.alpha_deg,
            AlphaSpec {
                min: -2.0,
                max: 4.0,
                step: 1.0
            }
        );
        assert_eq!(e.angles_requested, 7);
        assert_eq!(
            e.missing_alpha_deg.len() + t.alpha.len(),
            7,
            "missing {:?}",
            e.missing_alpha_deg
        );
        assert_eq!(e.runs[0].kind, "up");
        assert_eq!(e.runs[1].kind, "down");
        assert!(e.runs.iter().all(|r| r.script.starts_with("xfoil/")));

        // Again: cached, XFOIL not run, the file untouched.
        let before = fs::metadata(&pol).unwrap().modified().unwrap();
        std::thread::sleep(Duration::from_millis(20));
        let plan = Plan::from_args(&a).unwrap();
        let outcomes = execute(&plan).unwrap();
        assert!(outcomes.iter().all(|o| o.cached));
        assert_eq!(fs::metadata(&pol).unwrap().modified().unwrap(), before);
        assert_eq!(fs::read_to_string(&pol).unwrap(), text);
    }

    #[test]
    fn xfoil_retry_recovers_a_missing_angle_from_a_coordinate_file() {
        if !xfoil_available() {
            return;
        }
        // NACA 0012 from its thickness formula, as a plain coordinate file
        // (no name line): exercises LOAD and the labelled copy.
        let dir = TempDir::new("xfoil-retry");
        let coords = dir.0.join("sym12.dat");
        let n = 80;
        let thick = |x: f64| {
            0.6 * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1036 * x.powi(4))
        };
        let mut pts = String::new();
        for i in 0..=2 * n {
            let beta = std::f64::consts::PI * f64::from(i) / f64::from(n);
            let x = 0.5 * (1.0 + beta.cos());
            let y = if i <= n { thick(x) } else { -thick(x) };
            pts += &format!("{x:.6} {y:.6}\n");
        }
        fs::write(&coords, pts).unwrap();
        let out = dir.0.join("out");
        let plan = plan_of(&[
            "--airfoil",
            coords.to_str().unwrap(),
            "--re",
            "3e5",
            "--alpha",
            "-1:3:1",
            "--out",
            out.to_str().unwrap(),
        ])
        .unwrap();
        let outcomes = execute(&plan).unwrap();
        let e = &outcomes[0].entry;
        assert!(e.missing_alpha_deg.is_empty(), "{e:?}");
        let pol = out.join(&e.file);
        let text = fs::read_to_string(&pol).unwrap();
        assert!(text.contains("Calculated polar for: sym12"), "{text}");

        // Take the 2° row out, as if it had not converged, and let a retry make it.
        let without: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("2.000 "))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_ne!(without, text);
        fs::write(&pol, &without).unwrap();
        let job = plan.jobs()[0].clone();
        let mut present = present_indices(&plan.alpha, &pol).unwrap();
        assert!(!present.contains(&2));
        let from = neighbour(&present, 2).map(|j| plan.alpha.angle(j));
        assert_eq!(from, Some(1.0));
        let script = retry_script(&plan, &job, from, 2.0);
        let r = run_xfoil(&plan, &job, "retry", "retry_test.in", &script, 2).unwrap();
        assert_eq!(r.exit_code, Some(0), "{r:?}");
        present = present_indices(&plan.alpha, &pol).unwrap();
        assert!(present.contains(&2));
        // Only the missing angle was appended, not its start.
        let after = fs::read_to_string(&pol).unwrap();
        assert_eq!(angles_in(&after).len(), angles_in(&without).len() + 1);
        assert!(after.starts_with(&without));
    }
}
