//! Python values in and out: what a value is as the checks see it (a bool
//! is never a number), how a message quotes it, and a report handed to
//! Python as `json.loads` reads what the command line writes.

use crate::errors::value_err;
use pyo3::prelude::*;

/// A value serialized with serde_json and parsed by Python's `json.loads`.
pub(crate) fn to_python<'py, T: serde::Serialize + ?Sized>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(value_err)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Whether `v` is a Python or numpy bool (both convert to numbers, and
/// neither is meant as one).
pub(crate) fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<pyo3::types::PyBool>()
        || v.get_type().name().is_ok_and(|n| matches!(n.to_string().as_str(), "bool" | "bool_"))
}

/// `repr(v)`, at most 40 characters (an integer of 400 digits stays
/// readable): the value as the user wrote it, type and all (`3.0`, not `3`,
/// where an integer was expected). A number checked against its range is
/// printed by the planner's messages instead ([`planner::num::Num`]).
pub(crate) fn shown(v: &Bound<'_, PyAny>) -> String {
    let text = v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    if text.chars().count() <= 40 {
        text
    } else {
        let head: String = text.chars().take(20).collect();
        format!("{head}... ({} characters)", text.chars().count())
    }
}
