//! The export limit of METHOD.md 14 as `run`, `study` and `compare` take it
//! (`export_limit=`: a number in kW, a path to a `time,cap_kw` series, or a
//! sequence with one cap per record interval; `cap_blind=`), checked as
//! the command line checks `--export-limit`, `--export-limit-file` and
//! `--cap-blind`.

use crate::convert::{is_bool, shown};
use crate::errors::value_err;
use planner::cap::ExportLimit;
use planner::record::Record;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

/// What `export_limit=` was given, before a record gives it its intervals.
pub(crate) enum CapOption {
    /// None given (or `None`).
    None,
    /// A number (kW), checked.
    Constant(ExportLimit),
    /// A series file, read against the record.
    File(PathBuf),
    /// One cap per record interval, checked.
    Series(ExportLimit),
}

/// Reads `export_limit=` and `cap_blind=`: a bool is not a cap, a number
/// is checked as `--export-limit` (`ValueError` naming `export_limit` and its
/// limit), a `str` or path-like is a series file, anything else iterable
/// one cap per interval; `cap_blind` needs a limit.
pub(crate) fn cap_option(value: Option<&Bound<'_, PyAny>>, cap_blind: bool) -> PyResult<CapOption> {
    let option = match value.filter(|v| !v.is_none()) {
        None => CapOption::None,
        Some(v) if is_bool(v) => {
            return Err(PyTypeError::new_err(format!(
                "option `export_limit` = {}: expected a number (kW), a path or a sequence of caps",
                shown(v)
            )))
        }
        Some(v) => {
            if let Ok(kw) = v.extract::<f64>() {
                CapOption::Constant(ExportLimit::constant(kw).map_err(value_err)?)
            } else if v.is_instance_of::<pyo3::types::PyString>() || v.hasattr("__fspath__")? {
                CapOption::File(v.extract::<PathBuf>()?)
            } else {
                let caps: Vec<f64> = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "option `export_limit` = {}: expected a number (kW), a path or a sequence of caps (kW)",
                        shown(v)
                    ))
                })?;
                CapOption::Series(ExportLimit::series("export_limit", &caps).map_err(value_err)?)
            }
        }
    };
    if cap_blind && matches!(option, CapOption::None) {
        return Err(PyValueError::new_err("option `cap_blind` = True needs an `export_limit`"));
    }
    Ok(option)
}

impl CapOption {
    /// The limit over `record`: the file read against its intervals, a
    /// sequence checked to have one cap per interval.
    pub(crate) fn limit(self, record: &Record) -> PyResult<ExportLimit> {
        Ok(match self {
            CapOption::None => ExportLimit::None,
            CapOption::Constant(l) => l,
            CapOption::File(p) => ExportLimit::read(&p, &record.times_s).map_err(value_err)?,
            CapOption::Series(l) => {
                l.fits(record.times_s.len()).map_err(value_err)?;
                l
            }
        })
    }
}

/// Checks `export_limit=` and `cap_blind=` without a record (a series file
/// is read, and a sequence's length checked, when a record is given):
/// what the sweeps check before any task starts.
#[pyfunction]
#[pyo3(name = "_check_export_limit", signature = (export_limit=None, cap_blind=false))]
pub(crate) fn check_export_limit(export_limit: Option<&Bound<'_, PyAny>>, cap_blind: bool) -> PyResult<()> {
    cap_option(export_limit, cap_blind).map(|_| ())
}
