//! The options `run`, `study` and `compare` share: the evaluation (training
//! days, Sigma, forecast, bootstrap), the planner, and what `run` flies.

use crate::convert::{is_bool, shown};
use crate::errors::value_err;
use planner::evaluation::{Evaluation, SigmaMode, Subject, BOOTSTRAP_EXPECTED};
use planner::forecast::{Fitted, ForecastModel};
use planner::solve::PlannerKind;
use planner::{Objective, Sensor};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The bootstrap's resamples when none are given (METHOD.md section 11).
const DEFAULT_BOOTSTRAP: usize = 2000;

/// A count option (`bootstrap`, `threads`): a Python or numpy integer, not a
/// bool; any size is read, so that the message quotes the value given.
pub(crate) fn option_count(name: &str, v: &Bound<'_, PyAny>, expected: &str) -> PyResult<i128> {
    let index = if is_bool(v) { None } else { v.call_method0("__index__").ok() };
    let Some(index) = index else {
        return Err(PyTypeError::new_err(format!("option `{name}` = {}: expected an integer", shown(v))));
    };
    index
        .extract::<i128>()
        .map_err(|_| PyValueError::new_err(format!("option `{name}` = {}: expected {expected}", shown(&index))))
}

/// The names of the evaluation options, as `run`, `study` and `compare`
/// take them and pass them on in one dict.
const EVALUATION_OPTIONS: [&str; 5] = ["train_days", "sigma", "forecast", "bootstrap", "fitted"];

/// The evaluation (METHOD.md section 11) from the options `run`, `study`
/// and `compare` pass on as one dict (absent or `None`: the default): a key
/// that is not an option, or a value of the wrong type, is a `TypeError`
/// naming it; a value out of its range a `ValueError`.
pub(crate) fn evaluation_of(options: Option<&Bound<'_, PyDict>>) -> PyResult<Evaluation> {
    let get = |name: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        Ok(options.map(|d| d.get_item(name)).transpose()?.flatten().filter(|v| !v.is_none()))
    };
    if let Some(d) = options {
        for key in d.keys() {
            let known = key.extract::<String>().is_ok_and(|k| EVALUATION_OPTIONS.contains(&k.as_str()));
            if !known {
                return Err(PyTypeError::new_err(format!(
                    "unknown evaluation option {}: expected one of {}",
                    shown(&key),
                    EVALUATION_OPTIONS.join(", ")
                )));
            }
        }
    }
    let train_days: Option<f64> = match options {
        Some(d) => optional(d, "train_days", "a number of days")?,
        None => None,
    };
    let text = |name: &str| -> PyResult<Option<String>> { options.map_or(Ok(None), |d| optional(d, name, "a string")) };
    let sigma = text("sigma")?.map(|s| s.parse::<SigmaMode>()).transpose().map_err(value_err)?;
    let fitted_given = get("fitted")?.map(|v| fitted_of(&v)).transpose()?;
    // As `awe run --fitted FILE`: without a forecast, the fitted values' model.
    let forecast = match text("forecast")? {
        Some(name) => name.parse::<ForecastModel>().map_err(value_err)?,
        None => fitted_given.as_ref().map(Fitted::model).unwrap_or_default(),
    };
    let bootstrap = match get("bootstrap")? {
        None => DEFAULT_BOOTSTRAP,
        Some(b) => {
            let n = option_count("bootstrap", &b, BOOTSTRAP_EXPECTED)?;
            usize::try_from(n).map_err(|_| {
                PyValueError::new_err(format!("option `bootstrap` = {n}: expected {BOOTSTRAP_EXPECTED}"))
            })?
        }
    };
    let e = Evaluation { train_days, sigma, forecast, bootstrap, sigma_given: None, fitted_given };
    e.validate().map_err(value_err)?;
    Ok(e)
}

/// The option `fitted`: the dict `fit_forecast` returns (or its JSON text,
/// as `awe fit --json` prints it), read as `awe run --fitted FILE` reads a
/// file: a key neither model has, a value of the wrong type or out of its
/// limit is a `ValueError` naming it.
fn fitted_of(v: &Bound<'_, PyAny>) -> PyResult<Fitted> {
    let text = match v.extract::<String>() {
        Ok(text) => text,
        Err(_) => {
            v.py().import("json")?.call_method1("dumps", (v,)).and_then(|t| t.extract::<String>()).map_err(|_| {
                PyTypeError::new_err(format!(
                    "option `fitted` = {}: expected the dict `fit_forecast` returns (numbers, strings and lists)",
                    shown(v)
                ))
            })?
        }
    };
    awe_cli::config_file::parse_fitted("option `fitted`", text.as_bytes(), false).map_err(|e| {
        // The option is no file: its messages start at its name.
        let message = e.to_string();
        value_err(message.strip_prefix("config file ").unwrap_or(&message))
    })
}

/// The value of option `name` in `options` (absent or `None`: `None`); a
/// value that is not `expected` (a bool is not a number) is a `TypeError`
/// naming the option.
pub(crate) fn optional<'py, T: for<'a> FromPyObject<'a, 'py>>(
    options: &Bound<'py, PyDict>,
    name: &str,
    expected: &str,
) -> PyResult<Option<T>> {
    let Some(v) = options.get_item(name)?.filter(|v| !v.is_none()) else { return Ok(None) };
    let refused = || PyTypeError::new_err(format!("option `{name}` = {}: expected {expected}", shown(&v)));
    if is_bool(&v) {
        return Err(refused());
    }
    v.extract::<T>().map(Some).map_err(|_| refused())
}

pub(crate) fn planner_of(planner: &str) -> PyResult<PlannerKind> {
    planner.parse::<PlannerKind>().map_err(value_err)
}

/// What `run` flies: a baseline by name, or a controller (sensor, objective, alpha).
pub(crate) fn subject_of(
    sensor: Option<&str>,
    objective: Option<&str>,
    alpha: Option<f64>,
    baseline: Option<&str>,
    planner: PlannerKind,
) -> PyResult<Subject> {
    match baseline {
        Some(b) => {
            if sensor.is_some() || objective.is_some() || alpha.is_some() {
                return Err(PyValueError::new_err("baseline excludes sensor, objective and alpha"));
            }
            Subject::baseline(b).map_err(value_err)
        }
        None => {
            let (Some(sensor), Some(objective)) = (sensor, objective) else {
                return Err(PyValueError::new_err("sensor and objective are needed unless a baseline is given"));
            };
            Ok(Subject::Controller {
                sensor: sensor.parse::<Sensor>().map_err(value_err)?,
                objective: Objective::parse(objective, alpha).map_err(value_err)?,
                planner,
            })
        }
    }
}
