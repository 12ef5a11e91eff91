//! The options `run`, `study` and `compare` share: the evaluation (training
//! days, Sigma, forecast, bootstrap), the planner, and what `run` flies.

use crate::convert::{is_bool, shown};
use crate::errors::value_err;
use planner::evaluation::{Evaluation, SigmaMode, Subject, BOOTSTRAP_EXPECTED};
use planner::forecast::{ForecastKind, ForecastModel};
use planner::solve::PlannerKind;
use planner::{Objective, Sensor};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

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

pub(crate) fn evaluation_of(
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Evaluation> {
    let sigma = sigma.map(|s| s.parse::<SigmaMode>()).transpose().map_err(value_err)?;
    let forecast = ForecastModel::from(forecast.parse::<ForecastKind>().map_err(value_err)?);
    let bootstrap = match bootstrap.filter(|b| !b.is_none()) {
        None => DEFAULT_BOOTSTRAP,
        Some(b) => {
            let n = option_count("bootstrap", b, BOOTSTRAP_EXPECTED)?;
            usize::try_from(n).map_err(|_| {
                PyValueError::new_err(format!("option `bootstrap` = {n}: expected {BOOTSTRAP_EXPECTED}"))
            })?
        }
    };
    let e = Evaluation { train_days, sigma, forecast, bootstrap, sigma_given: None, fitted_given: None };
    e.validate().map_err(value_err)?;
    Ok(e)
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
