//! JSON values to and from Python objects.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

/// A JSON value as the Python object `json.loads` would give for its text
/// (null → None, integers → int, other numbers → float).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value (bool, int, float, str, list/tuple, dict, numpy scalar or
/// array) as JSON; `what` names it in the error.
pub fn py_to_json(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| PyValueError::new_err(format!("{what}: integer out of range")))?;
        return Ok(Value::from(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return float(v.extract()?, what);
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut m = serde_json::Map::new();
        for (k, x) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{what}: keys must be strings")))?;
            let inner = format!("{what}.{key}");
            m.insert(key, py_to_json(&x, &inner)?);
        }
        return Ok(Value::Object(m));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            out.push(py_to_json(&x?, &format!("{what}[{i}]"))?);
        }
        return Ok(Value::Array(out));
    }
    // numpy: arrays and scalars know `tolist()` (a scalar gives a Python
    // number, an array nested lists).
    if v.hasattr("tolist")? && v.hasattr("dtype")? {
        return py_to_json(&v.call_method0("tolist")?, what);
    }
    Err(PyTypeError::new_err(format!(
        "{what}: expected a bool, int, float, str, list or dict, got {}",
        v.get_type().name()?
    )))
}

fn float(x: f64, what: &str) -> PyResult<Value> {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .ok_or_else(|| PyValueError::new_err(format!("{what}: {x} is not a finite number")))
}
