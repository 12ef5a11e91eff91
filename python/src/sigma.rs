//! `awe.estimate_sigma`: the forecast's Sigma of a record, as `awe run`
//! estimates it from the whole record.

use crate::compute::compute;
use crate::errors::value_err;
use crate::params::params_of;
use crate::records::record_of;
use pyo3::prelude::*;

/// The forecast's Sigma `(hh, ht, tt)` of a record over the operating gates
/// of `params` (`h_min`..`h_max`), as `awe run` estimates it from the whole
/// record (`planner::forecast::Sigma::estimate`).
#[pyfunction]
#[pyo3(signature = (record=None, params=None))]
pub(crate) fn estimate_sigma<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<(f64, f64, f64)> {
    let p = params_of(params)?;
    let (rec, _) = record_of(py, record)?;
    let grid = planner::Grid::new(&rec.heights_m, &p).map_err(value_err)?;
    let s = compute(py, || planner::forecast::Sigma::estimate(&rec.operating(&grid)))?;
    Ok((s.hh, s.ht, s.tt))
}
