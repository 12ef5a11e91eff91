//! The `awe` Python package's extension module `awe._awe`: reading wind
//! records, validated parameters, single runs, the study and the planner
//! comparison of the `planner` library, with the GIL released while they
//! compute. The pure-Python wrapper `awe/__init__.py` builds the pandas
//! frames; every report is serialized with serde_json exactly as the `awe`
//! command line writes it.
//!
//! One module per concept, from the top down: the entry points ([`run`],
//! [`study`], [`compare`], [`sigma`], [`fit`], [`cli`]), the arguments they share
//! ([`options`], [`params`] with [`power_table`], [`records`]), and below
//! them how a computation runs ([`compute`]), how Python values are read
//! and shown ([`convert`]) and how errors are raised ([`errors`]).

use planner::config::limits::MAX_RECORD_BYTES;
use pyo3::prelude::*;

mod cap;
mod cli;
mod compare;
mod compute;
mod convert;
mod errors;
mod fit;
mod options;
mod params;
mod power_table;
mod records;
mod run;
mod sigma;
mod study;

use errors::RecordError;
use params::Params;
use records::Record;

/// The extension module `awe._awe`.
#[pymodule]
fn _awe(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("RecordError", m.py().get_type::<RecordError>())?;
    // The planner's size limits that the Python side checks too (the sweep's
    // spec and records, `Record.from_arrays`).
    m.add("MAX_RECORD_BYTES", MAX_RECORD_BYTES)?;
    m.add("MAX_CONFIG_BYTES", planner::config::limits::MAX_CONFIG_BYTES)?;
    m.add("MAX_TABLE_BYTES", planner::config::limits::MAX_TABLE_BYTES)?;
    m.add("MAX_INTERVALS", planner::config::limits::MAX_INTERVALS)?;
    m.add("MAX_RECORD_VALUES", planner::config::limits::MAX_RECORD_VALUES)?;
    m.add_class::<Record>()?;
    m.add_class::<Params>()?;
    m.add_function(wrap_pyfunction!(records::read_record, m)?)?;
    m.add_function(wrap_pyfunction!(run::py_run, m)?)?;
    m.add_function(wrap_pyfunction!(study::py_study, m)?)?;
    m.add_function(wrap_pyfunction!(compare::py_compare, m)?)?;
    m.add_function(wrap_pyfunction!(sigma::estimate_sigma, m)?)?;
    m.add_function(wrap_pyfunction!(fit::py_fit_forecast, m)?)?;
    m.add_function(wrap_pyfunction!(study::check_study, m)?)?;
    m.add_function(wrap_pyfunction!(run::check_run, m)?)?;
    m.add_function(wrap_pyfunction!(cap::check_export_limit, m)?)?;
    m.add_function(wrap_pyfunction!(records::check_array_size_py, m)?)?;
    m.add_function(wrap_pyfunction!(errors::num_py, m)?)?;
    m.add_function(wrap_pyfunction!(params::params_py, m)?)?;
    cli::register(m)?;
    Ok(())
}
