//! `awe.study`: the study as `awe study` writes it to `study.json`, and the
//! check of its options without a record (`_check_study`).

use crate::cap::cap_option;
use crate::compute::compute;
use crate::convert::{shown, to_python};
use crate::errors::value_err;
use crate::options::{evaluation_of, option_count, planner_of};
use crate::params::params_of;
use crate::records::record_of;
use planner::evaluation::Evaluation;
use planner::forecast::ForecastModel;
use planner::solve::PlannerKind;
use planner::{study, Sensor};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The study (what `awe study` writes to `study.json`), as a dict; with
/// `forecasts` (names, or one comma-separated string), the study of several
/// forecasts (METHOD.md 13.4) as `awe study --forecasts` writes it.
#[pyfunction]
#[pyo3(name = "study", signature = (record=None, params=None, alphas="0.50:0.99:0.01", planner="dp", evaluation=None,
                    threads=None, export_limit=None, forecasts=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn py_study<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    alphas: &str,
    planner: &str,
    evaluation: Option<&Bound<'py, PyDict>>,
    threads: Option<&Bound<'_, PyAny>>,
    export_limit: Option<&Bound<'py, PyAny>>,
    forecasts: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = params_of(params)?;
    let cap = cap_option(export_limit, false)?;
    let forecasts = forecasts.filter(|f| !f.is_none()).map(forecasts_of).transpose()?;
    let (eval, planner, alphas) = study_options(alphas, planner, evaluation)?;
    let threads = match threads.filter(|t| !t.is_none()) {
        None => Sensor::ALL.len() as i128,
        Some(t) => option_count("threads", t, "1 to 16")?,
    };
    if !(1..=planner::sim::MAX_THREADS as i128).contains(&threads) {
        return Err(PyValueError::new_err(format!(
            "threads = {threads}: expected 1 to {} (threads of computation)",
            planner::sim::MAX_THREADS
        )));
    }
    let (rec, sha) = record_of(py, record)?;
    let limit = cap.limit(&rec)?;
    let execution = study::Execution { threads: threads as usize, tick: &|| {} };
    let input = study::StudyInput::new(&rec, &p, &alphas)
        .with_sha256(sha)
        .with_planner(planner)
        .with_evaluation(eval)
        .with_export_limit(limit);
    if let Some(models) = forecasts {
        // A study of several forecasts refuses an export limit itself.
        let report = compute(py, || study::run_forecasts(&input, &models, &execution))?.map_err(value_err)?;
        return to_python(py, &report);
    }
    let report = compute(py, || study::run(&input, &execution))?.map_err(value_err)?;
    to_python(py, &report)
}

/// The forecast models of a study of several forecasts: names, or one
/// comma-separated string (`"persistence,shear,gpkf"`).
fn forecasts_of(v: &Bound<'_, PyAny>) -> PyResult<Vec<ForecastModel>> {
    let names: Vec<String> = match v.extract::<String>() {
        Ok(s) => s.split(',').map(|n| n.trim().to_string()).collect(),
        Err(_) => v.extract().map_err(|_| {
            PyTypeError::new_err(format!("option `forecasts` = {}: expected names of forecasts", shown(v)))
        })?,
    };
    names.iter().map(|n| n.parse::<ForecastModel>().map_err(value_err)).collect()
}

/// Checks the options of `study` without a record (the sweep's spec check):
/// `ValueError` naming the option, as `study` would raise it.
#[pyfunction]
#[pyo3(name = "_check_study", signature = (alphas="0.50:0.99:0.01", planner="dp", evaluation=None))]
pub(crate) fn check_study(alphas: &str, planner: &str, evaluation: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<f64>> {
    study_options(alphas, planner, evaluation).map(|(_, _, alphas)| alphas)
}

/// The options `study` and `_check_study` share, checked in one order, so
/// that both raise the same `ValueError` for the same options.
fn study_options(
    alphas: &str,
    planner: &str,
    evaluation: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Evaluation, PlannerKind, Vec<f64>)> {
    let eval = evaluation_of(evaluation)?;
    let planner = planner_of(planner)?;
    let alphas = study::parse_alphas(alphas).map_err(value_err)?;
    Ok((eval, planner, alphas))
}
