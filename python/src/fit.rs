//! `awe.fit_forecast`: a forecast's values fitted on a record (METHOD.md
//! 13), as `awe fit --json` prints them.

use crate::compute::compute;
use crate::convert::to_python;
use crate::errors::value_err;
use crate::params::params_of;
use crate::records::record_of;
use planner::evaluation::{Evaluation, SigmaMode};
use planner::forecast::ForecastModel;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The fitted values of `forecast` (shear or gpkf) on the fitting data the
/// runs use under `train_days` and `sigma`: the dict of `awe fit --json`,
/// which the option `fitted` reads back.
#[pyfunction]
#[pyo3(name = "fit_forecast", signature = (record=None, forecast="gpkf", params=None, train_days=None, sigma=None))]
pub(crate) fn py_fit_forecast<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    forecast: &str,
    params: Option<&Bound<'py, PyAny>>,
    train_days: Option<f64>,
    sigma: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let forecast = forecast.parse::<ForecastModel>().map_err(value_err)?;
    if !forecast.is_fitted() {
        return Err(PyValueError::new_err(format!(
            "forecast = {:?}: expected shear or gpkf (persistence and memory fit nothing)",
            forecast.name()
        )));
    }
    let sigma = sigma.map(|s| s.parse::<SigmaMode>()).transpose().map_err(value_err)?;
    let p = params_of(params)?;
    let eval = Evaluation { train_days, sigma, forecast, bootstrap: 0, ..Evaluation::default() };
    eval.validate().map_err(value_err)?;
    let (rec, _) = record_of(py, record)?;
    let fitted = compute(py, || eval.fit_forecast(&rec, &p))?.map_err(value_err)?;
    // As `awe fit`: never a value that is not a number.
    if let Some((path, v)) = awe_cli::finite::first_non_finite(&fitted) {
        return Err(PyValueError::new_err(format!("the fitted values' {path} is {v}: the record cannot be fitted")));
    }
    to_python(py, &fitted)
}
