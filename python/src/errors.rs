//! Errors as the package raises them: the `RecordError` exception with its
//! `path`, `line` and `column`, and the planner's messages with the command
//! line's options spelt as the Python arguments they are here, numbers
//! printed as the planner prints them (`_num`).

use planner::record::RecordError as RustRecordError;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

create_exception!(_awe, RecordError, PyValueError, "A wind record could not be read or checked.");

/// Where a record error points: path, line and column when it has them.
fn location(e: &RustRecordError) -> (Option<PathBuf>, Option<usize>, Option<usize>) {
    use RustRecordError as E;
    match e {
        E::Io { path, .. } | E::Empty { path, .. } | E::NoInterval { path, .. } => (Some(path.clone()), None, None),
        E::File(f) => (Some(f.path().to_path_buf()), None, None),
        E::UnknownFormat { path, line, column, .. }
        | E::BadHeader { path, line, column, .. }
        | E::Ragged { path, line, column, .. }
        | E::BadValue { path, line, column, .. }
        | E::NotIncreasing { path, line, column, .. }
        | E::Duplicate { path, line, column, .. }
        | E::UnevenSpacing { path, line, column, .. }
        | E::BadRecord { path, line, column, .. }
        | E::Encoding { path, line, column, .. } => (Some(path.clone()), Some(*line), Some(*column)),
        E::Missing { path, first_line, first_column, .. } => (Some(path.clone()), *first_line, *first_column),
        E::TooLarge { path, line, .. } => (Some(path.clone()), *line, None),
        E::BadArray { path, .. } => (Some(path.clone()), None, None),
        E::BadOption { .. } => (None, None, None),
    }
}

/// A [`RecordError`] with `path`, `line` and `column` attributes (`None`
/// where the error has none).
pub(crate) fn record_err(py: Python<'_>, e: &RustRecordError) -> PyErr {
    let err = RecordError::new_err(python_spelling(&e.to_string()));
    let (path, line, column) = location(e);
    let value = err.value(py);
    let path = path.map(|p| p.display().to_string());
    let set = || -> PyResult<()> {
        value.setattr("path", path)?;
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

pub(crate) fn value_err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(python_spelling(&e.to_string()))
}

/// The command line's options that take no value: a Python argument `NAME=True`.
const SWITCHES: [&str; 1] = ["fill"];

/// A planner message with the command line's options spelt as the Python
/// arguments they are here: `(--alpha)` becomes `(alpha=)`, `(--resample
/// SECONDS)` `(resample=SECONDS)`, `(--fill)` `(fill=True)`, `--train-days`
/// `train_days`. Only options in parentheses are rewritten: the planner
/// writes its hints that way, and text quoted from a file never is.
fn python_spelling(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(at) = rest.find("(--") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 3..];
        let Some(end) = after.find(')') else {
            out.push_str(&rest[at..]);
            return out;
        };
        let inner = &after[..end];
        let (name, value) = inner.split_once(' ').unwrap_or((inner, ""));
        let name = name.replace('-', "_");
        let value = if value.is_empty() && SWITCHES.contains(&name.as_str()) { "True" } else { value };
        out.push_str(&format!("({name}={value})"));
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

/// `x` as the planner's messages print a number ([`planner::num::Num`]):
/// the fewest digits that read back as `x`, in scientific notation outside
/// `[1e-4, 1e6)`. The one number format of the package's messages.
#[pyfunction]
#[pyo3(name = "_num")]
pub(crate) fn num_py(x: f64) -> String {
    planner::num::num(x)
}
