//! The `power_table` parameter given from Python: a path, a pandas
//! DataFrame or `(speeds, heights, values)`, refused in the words and at the
//! line and column of the table's file, sizes checked before any value is
//! converted.

use crate::convert::{is_bool, shown};
use crate::errors::value_err;
use planner::config::limits::{MAX_TABLE_HEIGHTS, MAX_TABLE_SPEEDS};
use planner::power::table::SPEED_COLUMN;
use planner::power::{PowerModel, PowerTable, PowerTableError};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

/// The items of a Python sequence, a numpy array or a pandas index
/// (`tolist()` when it has one, so numpy scalars become Python numbers);
/// `Err(n)` when it has `n > most` items, told from its length before any
/// item is converted (a zero-stride array of 1e9 rows costs nothing).
fn items<'py>(v: &Bound<'py, PyAny>, most: usize, what: &str) -> PyResult<Result<Vec<Bound<'py, PyAny>>, usize>> {
    if v.is_instance_of::<pyo3::types::PyString>() || v.is_instance_of::<pyo3::types::PyBytes>() {
        return Err(PyTypeError::new_err(format!(
            "parameter `power_table`: {what}: expected a sequence of numbers, not a string"
        )));
    }
    let not_sequence = || {
        PyTypeError::new_err(format!(
            "parameter `power_table`: {what}: expected a sequence of numbers, got {}",
            v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
        ))
    };
    match v.len() {
        Ok(n) if n > most => return Ok(Err(n)),
        Ok(_) => {}
        Err(_) => return Err(not_sequence()),
    }
    // A 2-D array is iterated by rows, each converted when its own length
    // is checked: its `tolist()` would convert every value first.
    let nested = v.getattr("ndim").ok().and_then(|n| n.extract::<usize>().ok()).is_some_and(|n| n > 1);
    let list = if !nested && v.hasattr("tolist")? { v.call_method0("tolist")? } else { v.clone() };
    let list: Vec<Bound<'py, PyAny>> =
        list.try_iter().map_err(|_| not_sequence())?.take(most + 1).collect::<PyResult<_>>()?;
    if list.len() > most {
        return Ok(Err(list.len()));
    }
    Ok(Ok(list))
}

/// A table given as arrays with more heights (`heights`) or speeds than its
/// limit, refused where the cell past the limit would be in the table's file.
fn too_many(name: &str, heights: bool) -> PyErr {
    let (what, limit, limit_name, line, column) = if heights {
        ("heights (columns)", MAX_TABLE_HEIGHTS, "limits::MAX_TABLE_HEIGHTS", 1, MAX_TABLE_HEIGHTS + 2)
    } else {
        ("speeds (rows)", MAX_TABLE_SPEEDS, "limits::MAX_TABLE_SPEEDS", MAX_TABLE_SPEEDS + 2, 1)
    };
    value_err(PowerTableError::TooMany { name: name.to_string(), line, column, what, limit, limit_name })
}

/// `power_table`: a path (str or os.PathLike) to a table file, a pandas
/// DataFrame (index: wind speed in m/s; columns: heights in m; kW; or the
/// file's layout, a first column `v_m_s`), or `(speeds, heights, values)`
/// with `values[i][j]` at speed `i`, height `j`; `None` or `""` for the
/// paper's model. Every refusal names the line and column the cell would have in
/// the table's file ([`PowerTable::to_csv`]), and sizes are checked before
/// any value is converted.
pub(crate) fn power_table_of(v: &Bound<'_, PyAny>) -> PyResult<PowerModel> {
    if v.is_none() {
        return Ok(PowerModel::Paper);
    }
    if let Ok(path) = v.extract::<PathBuf>() {
        return PowerModel::read(path).map_err(value_err);
    }
    let frame = v.hasattr("index")? && v.hasattr("columns")? && v.hasattr("to_numpy")?;
    let (name, speeds, heights, rows) = if frame {
        let mut f = v.clone();
        let name = "power_table (DataFrame)";
        // A frame read from a table file without index_col: the file's layout.
        let first = f.getattr("columns")?.get_item(0).ok();
        let speed_column =
            first.is_some_and(|c| c.extract::<String>().is_ok_and(|c| c.trim().eq_ignore_ascii_case(SPEED_COLUMN)));
        // The shape first: indexing or converting a frame of 1e8 rows takes seconds.
        let (n_rows, n_columns): (usize, usize) = f.getattr("shape")?.extract()?;
        if n_rows > MAX_TABLE_SPEEDS {
            return Err(too_many(name, false));
        }
        if n_columns > MAX_TABLE_HEIGHTS + usize::from(speed_column) {
            return Err(too_many(name, true));
        }
        if speed_column {
            f = f.call_method1("set_index", (f.getattr("columns")?.get_item(0)?,))?;
        }
        let rows = f.call_method0("to_numpy")?;
        (name, f.getattr("index")?, f.getattr("columns")?, rows)
    } else if let Ok((speeds, heights, rows)) = v.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        ("power_table (arrays)", speeds, heights, rows)
    } else {
        return Err(PyTypeError::new_err(format!(
            "parameter `power_table` = {}: expected a path, a DataFrame (index: wind speed in m/s, columns: heights in m) or (speeds, heights, values)",
            shown(v)
        )));
    };
    let cell = |x: &Bound<'_, PyAny>, line: usize, column: usize| -> PyResult<f64> {
        let parsed = if is_bool(x) {
            None
        } else if let Ok(t) = x.extract::<String>() {
            t.trim().parse().ok()
        } else {
            x.extract::<f64>().ok()
        };
        parsed.ok_or_else(|| {
            value_err(PowerTableError::BadValue {
                name: name.to_string(),
                line,
                column,
                text: shown(x),
                expected: "a number",
            })
        })
    };
    let heights = items(&heights, MAX_TABLE_HEIGHTS, "heights")?.map_err(|_| too_many(name, true))?;
    let mut hs = Vec::with_capacity(heights.len());
    for (c, h) in heights.iter().enumerate() {
        hs.push(cell(h, 1, c + 2).map_err(|_| {
            value_err(PowerTableError::BadHeader {
                name: name.to_string(),
                line: 1,
                column: c + 2,
                text: shown(h),
                reason: "expected a height in m above ground (a number)",
            })
        })?);
    }
    let speeds = items(&speeds, MAX_TABLE_SPEEDS, "speeds")?.map_err(|_| too_many(name, false))?;
    let rows = items(&rows, MAX_TABLE_SPEEDS, "values")?.map_err(|_| too_many(name, false))?;
    if rows.len() != speeds.len() {
        return Err(PyValueError::new_err(format!(
            "parameter `power_table`: {name}: {} speeds but {} rows of values (one row per speed)",
            speeds.len(),
            rows.len()
        )));
    }
    let (mut vs, mut values) = (Vec::with_capacity(speeds.len()), Vec::with_capacity(speeds.len() * hs.len()));
    for (r, (speed, row)) in speeds.iter().zip(&rows).enumerate() {
        vs.push(cell(speed, r + 2, 1)?);
        let line = r + 2;
        let (row, found) = match items(row, MAX_TABLE_HEIGHTS, "a row of values")? {
            Ok(row) => {
                let n = row.len();
                (row, n)
            }
            Err(n) => (Vec::new(), n),
        };
        if found != hs.len() {
            return Err(value_err(PowerTableError::Ragged {
                name: name.to_string(),
                line,
                column: found.min(hs.len()) + 2,
                expected: hs.len() + 1,
                found: found + 1,
            }));
        }
        for (c, x) in row.iter().enumerate() {
            values.push(cell(x, line, c + 2)?);
        }
    }
    let table = PowerTable::from_arrays(name, vs, hs, values).map_err(value_err)?;
    Ok(PowerModel::Table(std::sync::Arc::new(table)))
}
