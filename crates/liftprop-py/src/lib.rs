//! `liftprop._liftprop`: the compiled part of the Python package `liftprop`.
//!
//! A thin layer over the library: cases in, results out. Every computation
//! runs with the Python interpreter released (`Python::detach`), so other
//! Python threads go on meanwhile, and inside `catch_unwind`, so a defect
//! surfaces as `AnalysisError`, never as a panic across the boundary. The
//! Python side (`python/liftprop/__init__.py`) wraps the raw results into
//! the documented classes.
//!
//! Units: SI and radians in every array and number (as in the library);
//! the `to_dict()` documents are the command line's JSON (`_deg` keys in
//! degrees), from the library's `liftprop::schema`.

mod convert;
mod results;

// The Rust side's allocations (about two thousand short-lived buffers per
// design point) through mimalloc's thread-local free lists: cheaper than
// the system allocator, and the batch's rayon threads do not contend for
// one heap. Python's own objects keep Python's allocator.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use liftprop::analyses::{self, AnalysisError as LibAnalysisError};
use liftprop::case::{
    self as lcase, Case as LibCase, CaseError as LibCaseError, Document, Format, Override,
};
use liftprop::pipeline::Analysis;
use liftprop::sweep::{Point, Study, StudyError, StudyOptions};
use liftprop::transient::Aero;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use convert::{json_to_py, py_to_json};
use results::Raw;

create_exception!(
    _liftprop,
    CaseError,
    PyValueError,
    "The case (or an override) is invalid; `.problems` lists every problem found."
);
create_exception!(
    _liftprop,
    AnalysisError,
    PyRuntimeError,
    "An analysis failed (no convergence, singular system, ...); `.kind`, \
     `.iterations` and `.residual` say where."
);

/// A `CaseError` with `.problems`: one dict per problem, `key` (dotted path
/// with station indices), `location` (`file:line`, `--set KEY`, or None)
/// and `message`, as the command line prints them.
fn case_error(py: Python<'_>, e: &LibCaseError) -> PyErr {
    let err = CaseError::new_err(e.to_string());
    let problems = PyList::empty(py);
    for p in e.problems() {
        let d = PyDict::new(py);
        let _ = d.set_item("key", &p.key);
        let _ = d.set_item("location", p.location.as_ref().map(|l| l.to_string()));
        let _ = d.set_item("line", p.location.as_ref().and_then(|l| l.line));
        let _ = d.set_item("message", &p.message);
        let _ = problems.append(d);
    }
    let _ = err.value(py).setattr("problems", problems);
    err
}

/// A `CaseError` with one problem at `key`.
fn case_problem(py: Python<'_>, key: &str, message: String) -> PyErr {
    let err = CaseError::new_err(format!("{key}: {message}"));
    let d = PyDict::new(py);
    let _ = d.set_item("key", key);
    let _ = d.set_item("location", py.None());
    let _ = d.set_item("line", py.None());
    let _ = d.set_item("message", message);
    let problems = PyList::empty(py);
    let _ = problems.append(d);
    let _ = err.value(py).setattr("problems", problems);
    err
}

/// An `AnalysisError` with `.kind` (as a sweep's `error_kind`),
/// `.iterations` and `.residual` (None where the solver gives none).
fn analysis_error(
    py: Python<'_>,
    message: String,
    kind: &str,
    iterations: Option<u64>,
    residual: Option<f64>,
) -> PyErr {
    let err = AnalysisError::new_err(message);
    let v = err.value(py);
    let _ = v.setattr("kind", kind);
    let _ = v.setattr("iterations", iterations);
    let _ = v.setattr("residual", residual);
    err
}

fn lib_error(py: Python<'_>, e: LibAnalysisError) -> PyErr {
    match &e {
        LibAnalysisError::Options(m) => PyValueError::new_err(m.clone()),
        LibAnalysisError::Airfoil(a) => {
            let err = CaseError::new_err(a.to_string());
            let _ = err.value(py).setattr("problems", PyList::empty(py));
            err
        }
        _ => match e.point_error() {
            Some(p) => analysis_error(py, p.message, p.kind.name(), p.iterations, p.residual),
            None => analysis_error(py, e.to_string(), "analysis", None, None),
        },
    }
}

/// Runs `f` with the interpreter released, a panic turned into an error.
fn compute<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, LibAnalysisError> + Send,
) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(f))) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(lib_error(py, e)),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(analysis_error(
                py,
                format!("internal error (a defect of liftprop, please report it): {what}"),
                "internal",
                None,
                None,
            ))
        }
    }
}

/// A validated case: its document (to apply overrides to), the directory
/// relative polar paths are read from, and the validated case.
#[pyclass(frozen, name = "Case", module = "liftprop._liftprop")]
#[derive(Clone)]
struct PyCase {
    doc: Document,
    base_dir: PathBuf,
    case: LibCase,
    origin: String,
}

impl PyCase {
    fn from_doc(py: Python<'_>, doc: Document, base_dir: &Path, origin: &str) -> PyResult<PyCase> {
        let case = LibCase::from_document(&doc, base_dir).map_err(|e| case_error(py, &e))?;
        Ok(PyCase {
            doc,
            base_dir: base_dir.to_path_buf(),
            case,
            origin: origin.to_string(),
        })
    }

    fn need_rotation(&self, py: Python<'_>, what: &str) -> PyResult<()> {
        if self.case.operating.omega <= 0.0 {
            return Err(case_problem(
                py,
                "operating.omega",
                format!("{what} needs rotation: operating.omega is 0"),
            ));
        }
        Ok(())
    }
}

/// The overrides of a dict `{key: value}` (the `--set` semantics).
fn overrides_of(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Vec<Override>> {
    let mut out = Vec::with_capacity(d.len());
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("override keys must be strings"))?;
        let json = py_to_json(&v, &key)?;
        let value: toml::Value = toml::Value::try_from(&json)
            .map_err(|e| PyTypeError::new_err(format!("override {key}: {e}")))?;
        out.push(Override::new(&key, value).map_err(|e| case_error(py, &e))?);
    }
    Ok(out)
}

#[pymethods]
impl PyCase {
    /// The built-in example propeller.
    #[staticmethod]
    fn example(py: Python<'_>) -> PyResult<PyCase> {
        let doc = Document::parse(lcase::EXAMPLE_TOML, Format::Toml, lcase::EXAMPLE_ORIGIN)
            .map_err(|e| case_error(py, &e))?;
        PyCase::from_doc(py, doc, Path::new("."), lcase::EXAMPLE_ORIGIN)
    }

    /// A case file (.toml, .json, .yaml/.yml); relative polar paths are
    /// read from its directory.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<PyCase> {
        let err = |e: LibCaseError| case_error(py, &e);
        let format = Format::from_extension(&path).ok_or_else(|| {
            err(LibCaseError::UnknownFormat {
                path: path.to_path_buf(),
            })
        })?;
        let text = std::fs::read_to_string(&path).map_err(|source| {
            err(LibCaseError::Io {
                path: path.to_path_buf(),
                source,
            })
        })?;
        let origin = path.display().to_string();
        let doc = Document::parse(&text, format, &origin).map_err(err)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        PyCase::from_doc(py, doc, dir, &origin)
    }

    /// A case from a dict of the case file's structure; relative polar
    /// paths are read from `base_dir` (the working directory by default).
    #[staticmethod]
    #[pyo3(signature = (d, base_dir=None))]
    fn from_dict(
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<PyCase> {
        let json = py_to_json(d.as_any(), "case")?;
        let text =
            serde_json::to_string(&json).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let origin = "<dict>";
        let doc = Document::parse(&text, Format::Json, origin).map_err(|e| case_error(py, &e))?;
        let dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
        PyCase::from_doc(py, doc, &dir, origin)
    }

    /// A new case with the overrides `{key: value}` applied, as `--set
    /// key=value` would (e.g. `{"operating.v_inf": 10.0, "blade.chord[3]":
    /// 0.08}`).
    fn with_overrides(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<PyCase> {
        let mut doc = self.doc.clone();
        for o in overrides_of(py, overrides)? {
            doc.apply(&o).map_err(|e| case_error(py, &e))?;
        }
        PyCase::from_doc(py, doc, &self.base_dir, &self.origin)
    }

    /// The case document as a dict (the case file's structure).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let v = serde_json::to_value(self.doc.table())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(json_to_py(py, &v)?.unbind())
    }

    /// The derived quantities and the warnings (`liftprop check --json`);
    /// reads the polars, as every analysis does.
    fn check(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let c = &self.case;
        let (derived, warnings) = compute(py, || analyses::check(c))?;
        let doc = liftprop::schema::Check::new(c, &self.origin, derived, warnings);
        let v = serde_json::to_value(&doc).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(json_to_py(py, &v)?.unbind())
    }

    /// The case name.
    #[getter]
    fn name(&self) -> String {
        self.case.name.clone()
    }

    /// Where the case came from (file name, `<built-in example>`, `<dict>`).
    #[getter]
    fn source(&self) -> String {
        self.origin.clone()
    }

    /// The folder that relative polar paths are read from.
    #[getter]
    fn base_dir(&self) -> PathBuf {
        self.base_dir.clone()
    }

    fn __repr__(&self) -> String {
        format!("Case({:?} from {})", self.case.name, self.origin)
    }

    /// Pickling (e.g. to send the case to the workers of a cluster): the
    /// document as JSON text, the polar directory and the origin.
    fn __reduce__(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, (String, PathBuf, String))> {
        let text = serde_json::to_string(self.doc.table())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let restore = py.get_type::<PyCase>().getattr("_restore")?;
        Ok((
            restore.unbind(),
            (text, self.base_dir.clone(), self.origin.clone()),
        ))
    }

    /// The case of [`PyCase::__reduce__`]'s state.
    #[staticmethod]
    fn _restore(py: Python<'_>, text: &str, base_dir: PathBuf, origin: &str) -> PyResult<PyCase> {
        let doc = Document::parse(text, Format::Json, origin).map_err(|e| case_error(py, &e))?;
        PyCase::from_doc(py, doc, &base_dir, origin)
    }
}

/// The steady state (elastic, or the rigid blade's aerodynamics).
#[pyfunction]
#[pyo3(signature = (case, rigid=false))]
fn steady(py: Python<'_>, case: &PyCase, rigid: bool) -> PyResult<Raw> {
    case.need_rotation(py, "steady")?;
    let c = &case.case;
    let s = compute(py, || analyses::steady_state(c, rigid))?;
    results::steady(py, c, &s)
}

/// The lowest `count` natural modes about the case's static state.
#[pyfunction]
#[pyo3(signature = (case, count=10))]
fn modes(py: Python<'_>, case: &PyCase, count: usize) -> PyResult<Raw> {
    if !(1..=500).contains(&count) {
        return Err(PyValueError::new_err(format!(
            "count {count}: expected an integer from 1 to 500"
        )));
    }
    let c = &case.case;
    let m = compute(py, || analyses::modes(c, count))?;
    results::modes(py, c, &m)
}

/// The Campbell diagram at the speeds `rpm` (default: 0 to 1.2 x the
/// case's speed, 25 speeds), `count` tracked modes.
#[pyfunction]
#[pyo3(signature = (case, rpm=None, count=8, margin_pct=None, orders=None))]
fn campbell(
    py: Python<'_>,
    case: &PyCase,
    rpm: Option<Vec<f64>>,
    count: usize,
    margin_pct: Option<f64>,
    orders: Option<usize>,
) -> PyResult<Raw> {
    let c = &case.case;
    let rpm = match rpm {
        Some(r) => r,
        None => {
            let top = 1.2 * c.operating.omega * analyses::RPM;
            (0..25).map(|i| top * i as f64 / 24.0).collect()
        }
    };
    if rpm.is_empty() || rpm.iter().any(|r| !r.is_finite() || *r < 0.0) {
        return Err(PyValueError::new_err(
            "rpm: expected one or more finite speeds >= 0 (rpm)",
        ));
    }
    if rpm.iter().all(|&r| r == 0.0) && rpm.len() > 1 {
        return Err(case_problem(
            py,
            "operating.omega",
            "campbell needs rotation: the case has omega = 0, so give the speeds with rpm=[...]"
                .into(),
        ));
    }
    if !(1..=200).contains(&count) {
        return Err(PyValueError::new_err(format!(
            "count {count}: expected an integer from 1 to 200"
        )));
    }
    if rpm.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PyValueError::new_err(
            "rpm: expected ascending speeds (rpm), as a Campbell diagram's axis",
        ));
    }
    let margin_pct = margin_pct.unwrap_or(c.resonance.margin_pct);
    if !(margin_pct.is_finite() && margin_pct > 0.0 && margin_pct < 100.0) {
        return Err(PyValueError::new_err(format!(
            "margin_pct {margin_pct}: expected a threshold in percent, > 0 and < 100"
        )));
    }
    let orders = orders.unwrap_or(c.resonance.orders);
    if !(1..=50).contains(&orders) {
        return Err(PyValueError::new_err(format!(
            "orders {orders}: expected the highest line nP, an integer from 1 to 50"
        )));
    }
    let (d, m) = compute(py, || {
        analyses::diagram_with_margins(c, &rpm, count, margin_pct, orders, &|| {})
    })?;
    results::campbell(py, c, &d, m)
}

/// The harmonic response (the paper's method) with `harmonics` harmonics
/// (default: the case's `analysis.harmonics`).
#[pyfunction]
#[pyo3(signature = (case, harmonics=None))]
fn harmonic(py: Python<'_>, case: &PyCase, harmonics: Option<usize>) -> PyResult<Raw> {
    case.need_rotation(py, "harmonic")?;
    let c = &case.case;
    let h = compute(py, || analyses::harmonic(c, harmonics))?;
    results::harmonic(py, c, &h)
}

fn aero_of(aero: &str) -> PyResult<Aero> {
    Aero::parse(aero).map_err(|e| PyValueError::new_err(format!("aero {aero:?}: {e}")))
}

/// The time-marching reference.
#[pyfunction]
#[pyo3(signature = (case, aero="full", steps=None))]
fn transient(py: Python<'_>, case: &PyCase, aero: &str, steps: Option<usize>) -> PyResult<Raw> {
    case.need_rotation(py, "transient")?;
    let a = aero_of(aero)?;
    let c = &case.case;
    let t = compute(py, || analyses::transient(c, a, steps))?;
    results::transient(py, c, &t)
}

/// Harmonic vs transient about the same steady state.
#[pyfunction]
#[pyo3(signature = (case, aero="full", steps=None))]
fn compare(py: Python<'_>, case: &PyCase, aero: &str, steps: Option<usize>) -> PyResult<Raw> {
    case.need_rotation(py, "compare")?;
    let a = aero_of(aero)?;
    let c = &case.case;
    let r = compute(py, || analyses::compare(c, a, steps))?;
    results::compare(py, c, &r)
}

/// The whole analysis into the report folder `out_dir` (as `liftprop
/// run`); returns the `summary.json` document.
#[pyfunction]
#[pyo3(signature = (case, out_dir, png=false))]
fn report(py: Python<'_>, case: &PyCase, out_dir: PathBuf, png: bool) -> PyResult<Py<PyAny>> {
    case.need_rotation(py, "report")?;
    let (c, origin) = (&case.case, case.origin.as_str());
    let summary = py.detach(|| {
        catch_unwind(AssertUnwindSafe(|| {
            liftprop_cli::report::write_folder(c, origin, &out_dir, png)
                .map_err(|e| format!("{e:#}"))
        }))
        .unwrap_or_else(|_| Err("internal error in the report (a defect of liftprop)".into()))
    });
    match summary {
        Ok(s) => {
            let v = serde_json::to_value(&s).map_err(|e| PyValueError::new_err(e.to_string()))?;
            Ok(json_to_py(py, &v)?.unbind())
        }
        Err(m) => Err(analysis_error(py, m, "report", None, None)),
    }
}

/// Many design points of `case` in one call, in parallel: `overrides` is a
/// list of dicts `{key: value}` (one per point, `--set` semantics),
/// `analysis` one of steady, modes, harmonic, compare. Returns (columns,
/// seconds spent evaluating in Rust): a dict of column name to numpy array
/// (index, the design keys, status, warnings, error_kind, error_message,
/// error_iterations, error_residual, then the metrics), one row per point
/// in the order given. A failing point is a row with its error. The points
/// get the indices `first_index`, `first_index + 1`, ...: a batch that is a
/// part of a larger study (split at multiples of `chain`) then forms the same
/// warm-start chains, and gives the same numbers, as the whole study.
#[pyfunction]
#[pyo3(signature = (case, overrides, analysis="harmonic", threads=None, chain=16, modes=6, first_index=0, parts=false))]
#[allow(clippy::too_many_arguments)]
fn evaluate_batch_raw(
    py: Python<'_>,
    case: &PyCase,
    overrides: &Bound<'_, PyList>,
    analysis: &str,
    threads: Option<usize>,
    chain: usize,
    modes: usize,
    first_index: u64,
    parts: bool,
) -> PyResult<(Py<PyDict>, f64)> {
    let analysis = Analysis::from_name(analysis).ok_or_else(|| {
        PyValueError::new_err(format!(
            "analysis {analysis:?}: expected one of steady, modes, harmonic, compare"
        ))
    })?;
    if threads == Some(0) {
        return Err(PyValueError::new_err("threads: expected at least 1"));
    }
    let mut points = Vec::with_capacity(overrides.len());
    for (i, d) in overrides.iter().enumerate() {
        let d = d.cast::<PyDict>().map_err(|_| {
            PyTypeError::new_err(format!("overrides[{i}]: expected a dict {{key: value}}"))
        })?;
        points.push(Point {
            index: first_index + i as u64,
            overrides: overrides_of(py, d)?,
        });
    }
    let options = StudyOptions {
        analysis,
        chain: chain.max(1),
        modes,
        parts,
    };
    let study = Study::new(case.doc.clone(), &case.base_dir, options).map_err(|e| match e {
        StudyError::Case(c) => case_error(py, &c),
        StudyError::Airfoil(a) => lib_error(py, LibAnalysisError::Airfoil(a)),
    })?;
    let layout = study.layout(&points);
    let (records, seconds) = py.detach(|| {
        let t = std::time::Instant::now();
        let run = || study.evaluate(&points);
        let records = match threads {
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map(|pool| pool.install(run))
                .map_err(|e| e.to_string()),
            None => Ok(run()),
        };
        (records, t.elapsed().as_secs_f64())
    });
    let records = records.map_err(PyRuntimeError::new_err)?;
    let rows: Vec<_> = records.iter().map(|r| r.row(&layout)).collect();
    Ok((results::columns(py, &layout, &rows)?, seconds))
}

#[pymodule]
fn _liftprop(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyCase>()?;
    m.add_class::<Raw>()?;
    m.add("CaseError", py.get_type::<CaseError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(steady, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(campbell, m)?)?;
    m.add_function(wrap_pyfunction!(harmonic, m)?)?;
    m.add_function(wrap_pyfunction!(transient, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_batch_raw, m)?)?;
    Ok(())
}
