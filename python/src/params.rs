//! The `Params` class: parameters read from Python values, key by key, and
//! validated by the planner; the `params` argument of every entry point.

use crate::convert::{is_bool, shown, to_python};
use crate::errors::value_err;
use crate::power_table::power_table_of;
use planner::config::limits::{MAX_HORIZON, MAX_SAMPLES};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Validated parameters (METHOD.md section 1), keys as in a parameter file.
#[pyclass(module = "awe._awe", name = "Params", frozen)]
#[derive(Clone)]
pub struct Params {
    inner: planner::Params,
}

const PARAM_KEYS: &str = "h_min, h_max, r_max, tau_s, horizon, v_r, k1, k2, k3, v_cap, samples, h_start, power_table";

/// A float parameter: a Python or numpy number (not a bool).
fn float_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if is_bool(v) {
        return Err(PyTypeError::new_err(format!("parameter `{key}` = {}: expected a number, not a bool", shown(v))));
    }
    v.extract::<f64>().map_err(|e| {
        if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(v.py()) {
            PyValueError::new_err(format!(
                "parameter `{key}` = {}: too large for a floating-point number (beyond 1.8e308)",
                shown(v)
            ))
        } else {
            PyTypeError::new_err(format!(
                "parameter `{key}` = {}: expected a number, got {}",
                shown(v),
                v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
            ))
        }
    })
}

/// A count parameter: a Python or numpy integer (anything with `__index__`
/// but a bool; a float, even 3.0, is refused).
fn count_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    let index = if is_bool(v) { None } else { v.call_method0("__index__").ok() };
    let Some(index) = index else {
        return Err(PyTypeError::new_err(format!(
            "parameter `{key}` = {}: expected an integer, got {}",
            shown(v),
            v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
        )));
    };
    // A value out of usize (negative, or beyond 2^64) is refused here with
    // the parameter's limit, in the user's own digits; the rest by `validate`.
    match index.extract::<usize>() {
        Ok(n) => Ok(n),
        Err(_) => {
            let max = if key == "horizon" { MAX_HORIZON } else { MAX_SAMPLES };
            Err(PyValueError::new_err(format!("parameter `{key}` = {} must lie within [1, {max}]", shown(&index))))
        }
    }
}

impl Params {
    fn build(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<planner::Params> {
        let mut p = planner::Params::default();
        if let Some(kw) = kwargs {
            for (k, v) in kw.iter() {
                let key: String = k.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "params: key {} ({}): expected a parameter name, a str (one of {PARAM_KEYS})",
                        shown(&k),
                        k.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                    ))
                })?;
                match key.as_str() {
                    "h_min" => p.h_min = float_of(&key, &v)?,
                    "h_max" => p.h_max = float_of(&key, &v)?,
                    "r_max" => p.r_max = float_of(&key, &v)?,
                    "tau_s" => p.tau_s = float_of(&key, &v)?,
                    "horizon" => p.horizon = count_of(&key, &v)?,
                    "v_r" => p.v_r = float_of(&key, &v)?,
                    "k1" => p.k1 = float_of(&key, &v)?,
                    "k2" => p.k2 = float_of(&key, &v)?,
                    "k3" => p.k3 = float_of(&key, &v)?,
                    "v_cap" => p.v_cap = float_of(&key, &v)?,
                    "samples" => p.samples = count_of(&key, &v)?,
                    "h_start" => p.h_start = if v.is_none() { None } else { Some(float_of(&key, &v)?) },
                    "power_table" => p.power = power_table_of(&v)?,
                    _ => {
                        return Err(PyValueError::new_err(format!(
                            "unknown parameter `{key}` (expected one of {PARAM_KEYS})"
                        )))
                    }
                }
            }
        }
        p.validate().map_err(value_err)?;
        Ok(p)
    }
}

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Params> {
        Ok(Params { inner: Params::build(kwargs)? })
    }

    /// The parameters as a dict (as `study.json` writes them).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// The power model as reports name it: `{"model": "paper"}` or
    /// `{"model": "table", "path", "sha256", "speeds", "heights"}`.
    fn power<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.power.info())
    }

    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let d = self.to_dict(py)?;
        match d.get_item(name) {
            Ok(v) => Ok(v.unbind()),
            Err(_) => Err(pyo3::exceptions::PyAttributeError::new_err(format!("Params has no attribute `{name}`"))),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Params>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("Params({})", self.to_dict(py)?.repr()?))
    }
}

pub(crate) fn params_of(params: Option<&Bound<'_, PyAny>>) -> PyResult<planner::Params> {
    match params {
        None => Ok(planner::Params::default()),
        Some(p) if p.is_none() => Ok(planner::Params::default()),
        Some(p) => {
            if let Ok(p) = p.cast::<Params>() {
                Ok(p.get().inner.clone())
            } else if let Ok(d) = p.cast::<PyDict>() {
                Params::build(Some(d))
            } else {
                Err(PyTypeError::new_err("params: expected awe.Params, a dict or None"))
            }
        }
    }
}

/// `params` (awe.Params, a dict or None) as `awe.run` reads it: the
/// package's other entry points (`awe.fmu.simulate`) check it in the same words.
#[pyfunction]
#[pyo3(name = "_params", signature = (params=None))]
pub(crate) fn params_py(params: Option<&Bound<'_, PyAny>>) -> PyResult<Params> {
    Ok(Params { inner: params_of(params)? })
}
