//! `awe.compare`: the planner comparison as `awe compare` writes it to
//! `compare.json`.

use crate::cap::cap_option;
use crate::compute::compute;
use crate::convert::to_python;
use crate::errors::value_err;
use crate::options::{evaluation_of, planner_of};
use crate::params::params_of;
use crate::records::record_of;
use planner::compare::{self, CompareOptions};
use planner::{Objective, Sensor};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The planner comparison (what `awe compare` writes to `compare.json`), as a dict.
#[pyfunction]
#[pyo3(name = "compare", signature = (record=None, params=None, sensor=None, objective="expected-energy", alpha=None,
                    planners=None, evaluation=None, export_limit=None, cap_blind=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn py_compare<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    sensor: Option<&str>,
    objective: &str,
    alpha: Option<f64>,
    planners: Option<&Bound<'py, PyAny>>,
    evaluation: Option<&Bound<'py, PyDict>>,
    export_limit: Option<&Bound<'py, PyAny>>,
    cap_blind: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let p = params_of(params)?;
    let cap = cap_option(export_limit, cap_blind)?;
    let eval = evaluation_of(evaluation)?;
    let names: Vec<String> = if let Some(planners) = planners.filter(|p| !p.is_none()) {
        if let Ok(s) = planners.extract::<String>() {
            s.split(',').map(str::to_string).collect()
        } else {
            planners.extract()?
        }
    } else {
        vec!["dp".into(), "flow".into(), "continuous".into()]
    };
    let planners = names.iter().map(|n| planner_of(n.trim())).collect::<PyResult<Vec<_>>>()?;
    let options = CompareOptions {
        objective: Objective::parse(objective, alpha).map_err(value_err)?,
        sensors: match sensor {
            None => Sensor::ALL.to_vec(),
            Some(s) => vec![s.parse::<Sensor>().map_err(value_err)?],
        },
        planners,
    };
    let (rec, _) = record_of(py, record)?;
    let limit = cap.limit(&rec)?;
    let report =
        compute(py, || compare::compare_capped(&rec, &p, &options, &eval, &limit, cap_blind))?.map_err(value_err)?;
    to_python(py, &report)
}
