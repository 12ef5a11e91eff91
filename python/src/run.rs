//! `awe.run`: one scenario or baseline, as `awe run` prints it, and the
//! check of its options without a record (`_check_run`).

use crate::cap::cap_option;
use crate::compute::compute;
use crate::convert::shown;
use crate::convert::to_python;
use crate::errors::value_err;
use crate::options::{evaluation_of, optional, planner_of, subject_of};
use crate::params::params_of;
use crate::records::record_of;
use numpy::IntoPyArray;
use planner::evaluation::{self, Subject};
use planner::Objective;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The keywords of `run` that name what it flies.
const SUBJECT_KEYS: [&str; 4] = ["sensor", "objective", "alpha", "baseline"];

/// One scenario or baseline (what `awe run` prints): a dict of the label,
/// metrics, interval, evaluation and the trajectory's columns.
#[pyfunction]
#[pyo3(name = "run", signature = (record=None, sensor=None, objective=None, alpha=None, baseline=None, planner="dp",
                    params=None, evaluation=None, export_limit=None, cap_blind=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn py_run<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    sensor: Option<&str>,
    objective: Option<&str>,
    alpha: Option<f64>,
    baseline: Option<&str>,
    planner: &str,
    params: Option<&Bound<'py, PyAny>>,
    evaluation: Option<&Bound<'py, PyDict>>,
    export_limit: Option<&Bound<'py, PyAny>>,
    cap_blind: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_of(params)?;
    let eval = evaluation_of(evaluation)?;
    let subject = subject_of(sensor, objective, alpha, baseline, planner_of(planner)?)?;
    let cap = cap_option(export_limit, cap_blind)?;
    let (rec, _) = record_of(py, record)?;
    let limit = cap.limit(&rec)?;
    let (out, flown) = compute(py, || {
        let setup = eval.prepare(&rec, &p)?.with_export_limit(limit, cap_blind)?;
        Ok::<_, planner::report::RunError>((evaluation::run_prepared(&setup, subject, &|| {})?, setup.test_limit()))
    })?
    .map_err(value_err)?;
    let t = &out.trajectory;
    let d = PyDict::new(py);
    d.set_item("label", &out.label)?;
    d.set_item("first", out.first)?;
    d.set_item("metrics", to_python(py, &out.metrics)?)?;
    d.set_item("ci95", out.ci95.map(|[a, b]| (a, b)))?;
    d.set_item("altitude_m", out.altitude_m)?;
    d.set_item("heights_m", out.heights_m.clone().into_pyarray(py))?;
    d.set_item("evaluation", to_python(py, &out.evaluation)?)?;
    let n = t.gates.len();
    let cols = PyDict::new(py);
    cols.set_item("k", (0..n as i64).collect::<Vec<_>>().into_pyarray(py))?;
    cols.set_item("time", rec.times_s[out.first..out.first + n].to_vec().into_pyarray(py))?;
    cols.set_item("altitude_m", t.gates.iter().map(|&g| out.heights_m[g]).collect::<Vec<_>>().into_pyarray(py))?;
    cols.set_item("move_km", t.moves_km.clone().into_pyarray(py))?;
    cols.set_item("wind_m_s", t.wind.clone().into_pyarray(py))?;
    cols.set_item("p1_kw", t.power.iter().map(|p| p.p1).collect::<Vec<_>>().into_pyarray(py))?;
    cols.set_item("p2_kw", t.power.iter().map(|p| p.p2).collect::<Vec<_>>().into_pyarray(py))?;
    cols.set_item("p3_kw", t.power.iter().map(|p| p.p3).collect::<Vec<_>>().into_pyarray(py))?;
    cols.set_item("net_kw", t.power.iter().map(|p| p.net()).collect::<Vec<_>>().into_pyarray(py))?;
    if let Some(cut) = &t.curtailed {
        // As `awe run --trajectory` under a limit: the cap flown (NaN for none) and the curtailed power.
        let caps: Vec<f64> = (0..n).map(|k| flown.at(k)).map(|c| if c.is_finite() { c } else { f64::NAN }).collect();
        cols.set_item("cap_kw", caps.into_pyarray(py))?;
        cols.set_item("p1_curtailed_kw", cut.clone().into_pyarray(py))?;
    }
    d.set_item("trajectory", cols)?;
    Ok(d)
}

/// Checks the options of `run` without a record and names what it flies as
/// `study.csv` does: `(kind, sensor, objective, alpha)`, e.g.
/// `("scenario", "multiple", "ucb", 0.75)` or `("baseline", "", "fixed_best", None)`.
/// `subject` holds what `run` flies as `run`'s keywords name it (`sensor`,
/// `objective`, `alpha`, `baseline`), as the sweep's scenarios hold it.
#[pyfunction]
#[pyo3(name = "_check_run", signature = (subject, planner="dp", evaluation=None))]
pub(crate) fn check_run(
    subject: &Bound<'_, PyDict>,
    planner: &str,
    evaluation: Option<&Bound<'_, PyDict>>,
) -> PyResult<(&'static str, &'static str, String, Option<f64>)> {
    evaluation_of(evaluation)?;
    let text = |name: &str| -> PyResult<Option<String>> { optional(subject, name, "a string") };
    let (sensor, objective, baseline) = (text("sensor")?, text("objective")?, text("baseline")?);
    let alpha: Option<f64> = optional(subject, "alpha", "a number")?;
    for key in subject.keys() {
        if !key.extract::<String>().is_ok_and(|k| SUBJECT_KEYS.contains(&k.as_str())) {
            return Err(PyTypeError::new_err(format!(
                "unknown key {} of what `run` flies: expected one of {}",
                shown(&key),
                SUBJECT_KEYS.join(", ")
            )));
        }
    }
    let (sensor, objective, baseline) = (sensor.as_deref(), objective.as_deref(), baseline.as_deref());
    Ok(match subject_of(sensor, objective, alpha, baseline, planner_of(planner)?)? {
        Subject::Controller { sensor, objective, .. } => {
            let alpha = match objective {
                Objective::Ucb { alpha } => Some(alpha),
                _ => None,
            };
            ("scenario", sensor.name(), objective.name().to_string(), alpha)
        }
        _ => ("baseline", "", baseline.unwrap_or_default().replace('-', "_"), None),
    })
}
