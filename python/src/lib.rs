//! The `awe` Python package's extension module `awe._awe`: reading wind
//! records, validated parameters, single runs, the study and the planner
//! comparison of the `planner` library, with the GIL released while they
//! compute. The pure-Python wrapper `awe/__init__.py` builds the pandas
//! frames; every report is serialized with serde_json exactly as the `awe`
//! command line writes it.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use planner::cancel;
use planner::compare::{self, CompareOptions};
use planner::config::limits::{MAX_HORIZON, MAX_RECORD_BYTES, MAX_SAMPLES, MAX_TABLE_HEIGHTS, MAX_TABLE_SPEEDS};
use planner::evaluation::{self, Evaluation, SigmaMode, Subject, BOOTSTRAP_EXPECTED};
use planner::forecast::ForecastKind;
use planner::power::table::SPEED_COLUMN;
use planner::power::{PowerModel, PowerTable, PowerTableError};
use planner::record::{check_array_size, from_arrays, read_bytes, ReadOptions, RecordError as RustRecordError};
use planner::solve::PlannerKind;
use planner::{study, Objective, Sensor};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sha2::{Digest, Sha256};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

mod cli;

create_exception!(_awe, RecordError, PyValueError, "A wind record could not be read or checked.");

/// Hex SHA-256 of bytes (as the `awe` command line reports a record).
fn sha256(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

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
fn record_err(py: Python<'_>, e: &RustRecordError) -> PyErr {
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

fn value_err(e: impl std::fmt::Display) -> PyErr {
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

/// How often the waiting thread wakes to check for Ctrl-C while `compute` runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Stack of the computing thread: as much as a main thread's, since the
/// computation used to run on the caller's.
const COMPUTE_STACK_BYTES: usize = 8 << 20;

/// Runs `f` without the GIL in a thread of its own, while the calling thread
/// checks for signals (`py.check_signals()`) every [`SIGNAL_POLL`]: on
/// Ctrl-C (or any signal handler raising) it cancels `f` through a
/// [`cancel::Token`] (the planner's loops check it once per epoch), waits for
/// `f` to return and raises the handler's exception (`KeyboardInterrupt`),
/// so no thread is left computing. A panic becomes a `RuntimeError`, never
/// an abort.
fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    let token = cancel::Token::new();
    let (done_tx, done_rx) = mpsc::channel::<()>();
    let outcome = std::thread::scope(|scope| {
        let worker_token = token.clone();
        let worker = std::thread::Builder::new()
            .name("awe-compute".into())
            .stack_size(COMPUTE_STACK_BYTES)
            .spawn_scoped(scope, move || {
                let out = cancel::scope(worker_token, || catch_unwind(AssertUnwindSafe(f)));
                // Dropping the sender wakes the waiting thread at once.
                drop(done_tx);
                out
            })
            .map_err(|e| PyRuntimeError::new_err(format!("could not start the computing thread: {e}")))?;
        // The receiver is not `Sync`, so it moves into each wait and back.
        let mut done_rx = Some(done_rx);
        let mut interrupt = None;
        while let Some(rx) = done_rx.take() {
            let (rx, waited) = py.detach(move || {
                let waited = rx.recv_timeout(SIGNAL_POLL);
                (rx, waited)
            });
            if waited == Err(RecvTimeoutError::Timeout) {
                match py.check_signals() {
                    // The planner stops within one epoch of the cancel.
                    Err(e) => {
                        token.cancel();
                        interrupt = Some(e);
                    }
                    Ok(()) => done_rx = Some(rx),
                }
            }
        }
        // Joined, not only finished: no thread is left once this returns.
        let joined = py.detach(|| worker.join());
        match interrupt {
            Some(e) => Err(e),
            None => Ok(joined.unwrap_or_else(Err)),
        }
    })?;
    outcome.map_err(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        PyRuntimeError::new_err(format!("internal error in the planner: {msg}"))
    })
}

/// A value serialized with serde_json and parsed by Python's `json.loads`.
fn to_python<'py, T: serde::Serialize + ?Sized>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(value_err)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A wind record: interval start times, gate heights and speeds.
#[pyclass(module = "awe._awe", name = "Record", frozen)]
pub struct Record {
    inner: planner::Record,
    sha256: String,
}

#[pymethods]
impl Record {
    /// Builds a record from arrays, checked as a read file is.
    #[staticmethod]
    ///
    /// `source` names the record in its errors and as its `source` (a
    /// netCDF file's path, say); `sha256` replaces the hash of the values
    /// (a netCDF record reports its file's, as a read text record does).
    #[pyo3(signature = (times, gates_m, speeds, fill=false, source="arrays", sha256=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays(
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        gates_m: PyReadonlyArray1<'_, f64>,
        speeds: PyReadonlyArray2<'_, f64>,
        fill: bool,
        source: &str,
        sha256: Option<String>,
    ) -> PyResult<Record> {
        let (t, h, s) = (times.as_array(), gates_m.as_array(), speeds.as_array());
        if s.shape() != [t.len(), h.len()] {
            return Err(PyValueError::new_err(format!(
                "speeds has shape {:?}; expected (len(times), len(gates_m)) = ({}, {})",
                s.shape(),
                t.len(),
                h.len()
            )));
        }
        // The sizes from the shapes, before anything is copied.
        check_array_size(source, t.len(), h.len()).map_err(|e| record_err(py, &e))?;
        // Row-major copies whatever the arrays' strides; the planner checks
        // every value as it checks a file's, its errors naming array and index.
        let (t, h, s): (Vec<f64>, Vec<f64>, Vec<f64>) =
            (t.iter().copied().collect(), h.iter().copied().collect(), s.iter().copied().collect());
        let opts = ReadOptions { resample_s: None, fill };
        let (rec, _) = compute(py, || from_arrays(source, &t, &h, &s, &opts))?.map_err(|e| record_err(py, &e))?;
        if let Some(sha256) = sha256 {
            return Ok(Record { inner: rec, sha256 });
        }
        // The SHA-256 of the values given: times, gates, speeds as little-endian f64.
        let mut hash = Sha256::new();
        for x in t.iter().chain(&h).chain(&s) {
            hash.update(x.to_le_bytes());
        }
        Ok(Record { inner: rec, sha256: hex(&hash.finalize()) })
    }

    /// Gate heights above ground (m).
    #[getter]
    fn gates_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.heights_m.clone().into_pyarray(py)
    }

    /// Start time of each interval (s since 1970-01-01 UTC or the file's origin).
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.times_s.clone().into_pyarray(py)
    }

    /// Speeds (m/s), shape `(intervals, gates)`; NaN = missing.
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let shape = (self.inner.intervals(), self.inner.gates());
        let a = Array2::from_shape_vec(shape, self.inner.speeds.clone()).map_err(value_err)?;
        Ok(a.into_pyarray(py))
    }

    /// Interval length (s).
    #[getter]
    fn interval_s(&self) -> f64 {
        self.inner.interval_s
    }

    /// Where the record came from.
    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    /// SHA-256 (hex) of the bytes read, as `study.json` reports it; of a
    /// record from arrays, of its times, gates and speeds as little-endian f64.
    #[getter]
    fn sha256(&self) -> String {
        self.sha256.clone()
    }

    fn __len__(&self) -> usize {
        self.inner.intervals()
    }

    fn __repr__(&self) -> String {
        format!(
            "Record(source={:?}, intervals={}, gates={}, interval_s={})",
            self.inner.source,
            self.inner.intervals(),
            self.inner.gates(),
            self.inner.interval_s
        )
    }
}

/// Reads a record file (format detected by content); `None`: the embedded default season.
#[pyfunction]
#[pyo3(signature = (path=None, fill=false, resample=None))]
fn read_record(py: Python<'_>, path: Option<PathBuf>, fill: bool, resample: Option<f64>) -> PyResult<Record> {
    let opts = ReadOptions { resample_s: resample, fill };
    let bytes_of_default = planner::record::DEFAULT_RECORD_CSV.as_bytes();
    let result = compute(py, || -> Result<Record, RustRecordError> {
        match &path {
            None => {
                let name = "embedded default record (synthetic, seed 2014)";
                let mut r = if opts == ReadOptions::default() {
                    planner::record::default_record()
                } else {
                    read_bytes(name, bytes_of_default, &opts)?.0
                };
                r.source = name.to_string();
                Ok(Record { inner: r, sha256: planner::record::DEFAULT_RECORD_SHA256.to_string() })
            }
            Some(p) => {
                let bytes = planner::record::read_file(p)?;
                let (r, _) = read_bytes(p, &bytes, &opts)?;
                Ok(Record { inner: r, sha256: sha256(&bytes) })
            }
        }
    })?;
    result.map_err(|e| record_err(py, &e))
}

/// Validated parameters (METHOD.md section 1), keys as in a parameter file.
#[pyclass(module = "awe._awe", name = "Params", frozen)]
#[derive(Clone)]
pub struct Params {
    inner: planner::Params,
}

const PARAM_KEYS: &str = "h_min, h_max, r_max, tau_s, horizon, v_r, k1, k2, k3, v_cap, samples, h_start, power_table";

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
fn power_table_of(v: &Bound<'_, PyAny>) -> PyResult<PowerModel> {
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

/// Whether `v` is a Python or numpy bool (both convert to numbers, and
/// neither is meant as one).
fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<pyo3::types::PyBool>()
        || v.get_type().name().is_ok_and(|n| matches!(n.to_string().as_str(), "bool" | "bool_"))
}

/// `repr(v)`, at most 40 characters (an integer of 400 digits stays
/// readable): the value as the user wrote it, type and all (`3.0`, not `3`,
/// where an integer was expected). A number checked against its range is
/// printed by the planner's messages instead ([`planner::num::Num`]).
fn shown(v: &Bound<'_, PyAny>) -> String {
    let text = v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    if text.chars().count() <= 40 {
        text
    } else {
        let head: String = text.chars().take(20).collect();
        format!("{head}... ({} characters)", text.chars().count())
    }
}

/// A float parameter: a Python or numpy number (not a bool).
fn float_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if is_bool(v) {
        return Err(PyTypeError::new_err(format!("parameter `{key}` = {}: expected a number, not a bool", shown(v))));
    }
    v.extract::<f64>().map_err(|e| {
        if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(v.py()) {
            PyValueError::new_err(format!(
                "parameter `{key}` = {}: too large for a floating-point number (beyond 1.8e308)",
                shown(v)
            ))
        } else {
            PyTypeError::new_err(format!(
                "parameter `{key}` = {}: expected a number, got {}",
                shown(v),
                v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
            ))
        }
    })
}

/// A count parameter: a Python or numpy integer (anything with `__index__`
/// but a bool; a float, even 3.0, is refused).
fn count_of(key: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    let index = if is_bool(v) { None } else { v.call_method0("__index__").ok() };
    let Some(index) = index else {
        return Err(PyTypeError::new_err(format!(
            "parameter `{key}` = {}: expected an integer, got {}",
            shown(v),
            v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
        )));
    };
    // A value out of usize (negative, or beyond 2^64) is refused here with
    // the parameter's limit, in the user's own digits; the rest by `validate`.
    match index.extract::<usize>() {
        Ok(n) => Ok(n),
        Err(_) => {
            let max = if key == "horizon" { MAX_HORIZON } else { MAX_SAMPLES };
            Err(PyValueError::new_err(format!("parameter `{key}` = {} must lie within [1, {max}]", shown(&index))))
        }
    }
}

impl Params {
    fn build(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<planner::Params> {
        let mut p = planner::Params::default();
        if let Some(kw) = kwargs {
            for (k, v) in kw.iter() {
                let key: String = k.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "params: key {} ({}): expected a parameter name, a str (one of {PARAM_KEYS})",
                        shown(&k),
                        k.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                    ))
                })?;
                match key.as_str() {
                    "h_min" => p.h_min = float_of(&key, &v)?,
                    "h_max" => p.h_max = float_of(&key, &v)?,
                    "r_max" => p.r_max = float_of(&key, &v)?,
                    "tau_s" => p.tau_s = float_of(&key, &v)?,
                    "horizon" => p.horizon = count_of(&key, &v)?,
                    "v_r" => p.v_r = float_of(&key, &v)?,
                    "k1" => p.k1 = float_of(&key, &v)?,
                    "k2" => p.k2 = float_of(&key, &v)?,
                    "k3" => p.k3 = float_of(&key, &v)?,
                    "v_cap" => p.v_cap = float_of(&key, &v)?,
                    "samples" => p.samples = count_of(&key, &v)?,
                    "h_start" => p.h_start = if v.is_none() { None } else { Some(float_of(&key, &v)?) },
                    "power_table" => p.power = power_table_of(&v)?,
                    _ => {
                        return Err(PyValueError::new_err(format!(
                            "unknown parameter `{key}` (expected one of {PARAM_KEYS})"
                        )))
                    }
                }
            }
        }
        p.validate().map_err(value_err)?;
        Ok(p)
    }
}

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Params> {
        Ok(Params { inner: Params::build(kwargs)? })
    }

    /// The parameters as a dict (as `study.json` writes them).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// The power model as reports name it: `{"model": "paper"}` or
    /// `{"model": "table", "path", "sha256", "speeds", "heights"}`.
    fn power<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.power.info())
    }

    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let d = self.to_dict(py)?;
        match d.get_item(name) {
            Ok(v) => Ok(v.unbind()),
            Err(_) => Err(pyo3::exceptions::PyAttributeError::new_err(format!("Params has no attribute `{name}`"))),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Params>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("Params({})", self.to_dict(py)?.repr()?))
    }
}

/// The record argument: a `Record`, a path, or `None` for the default season.
fn record_of(py: Python<'_>, record: Option<&Bound<'_, PyAny>>) -> PyResult<(planner::Record, String)> {
    match record {
        Some(r) if r.is_instance_of::<Record>() => {
            let r = r.cast::<Record>()?.get();
            Ok((r.inner.clone(), r.sha256.clone()))
        }
        Some(r) if !r.is_none() => {
            let path: PathBuf = r.extract()?;
            let r = read_record(py, Some(path), false, None)?;
            Ok((r.inner, r.sha256))
        }
        _ => {
            let r = read_record(py, None, false, None)?;
            Ok((r.inner, r.sha256))
        }
    }
}

fn params_of(params: Option<&Bound<'_, PyAny>>) -> PyResult<planner::Params> {
    match params {
        None => Ok(planner::Params::default()),
        Some(p) if p.is_none() => Ok(planner::Params::default()),
        Some(p) => {
            if let Ok(p) = p.cast::<Params>() {
                Ok(p.get().inner.clone())
            } else if let Ok(d) = p.cast::<PyDict>() {
                Params::build(Some(d))
            } else {
                Err(PyTypeError::new_err("params: expected awe.Params, a dict or None"))
            }
        }
    }
}

/// The bootstrap's resamples when none are given (METHOD.md section 11).
const DEFAULT_BOOTSTRAP: usize = 2000;

/// A count option (`bootstrap`, `threads`): a Python or numpy integer, not a
/// bool; any size is read, so that the message quotes the value given.
fn option_count(name: &str, v: &Bound<'_, PyAny>, expected: &str) -> PyResult<i128> {
    let index = if is_bool(v) { None } else { v.call_method0("__index__").ok() };
    let Some(index) = index else {
        return Err(PyTypeError::new_err(format!("option `{name}` = {}: expected an integer", shown(v))));
    };
    index
        .extract::<i128>()
        .map_err(|_| PyValueError::new_err(format!("option `{name}` = {}: expected {expected}", shown(&index))))
}

fn evaluation_of(
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Evaluation> {
    let sigma = sigma.map(|s| s.parse::<SigmaMode>()).transpose().map_err(value_err)?;
    let forecast = forecast.parse::<ForecastKind>().map_err(value_err)?;
    let bootstrap = match bootstrap.filter(|b| !b.is_none()) {
        None => DEFAULT_BOOTSTRAP,
        Some(b) => {
            let n = option_count("bootstrap", b, BOOTSTRAP_EXPECTED)?;
            usize::try_from(n).map_err(|_| {
                PyValueError::new_err(format!("option `bootstrap` = {n}: expected {BOOTSTRAP_EXPECTED}"))
            })?
        }
    };
    let e = Evaluation { train_days, sigma, forecast, bootstrap, sigma_given: None };
    e.validate().map_err(value_err)?;
    Ok(e)
}

fn planner_of(planner: &str) -> PyResult<PlannerKind> {
    planner.parse::<PlannerKind>().map_err(value_err)
}

/// What `run` flies: a baseline by name, or a controller (sensor, objective, alpha).
fn subject_of(
    sensor: Option<&str>,
    objective: Option<&str>,
    alpha: Option<f64>,
    baseline: Option<&str>,
    planner: PlannerKind,
) -> PyResult<Subject> {
    match baseline {
        Some(b) => {
            if sensor.is_some() || objective.is_some() || alpha.is_some() {
                return Err(PyValueError::new_err("baseline excludes sensor, objective and alpha"));
            }
            Subject::baseline(b).map_err(value_err)
        }
        None => {
            let (Some(sensor), Some(objective)) = (sensor, objective) else {
                return Err(PyValueError::new_err("sensor and objective are needed unless a baseline is given"));
            };
            Ok(Subject::Controller {
                sensor: sensor.parse::<Sensor>().map_err(value_err)?,
                objective: Objective::parse(objective, alpha).map_err(value_err)?,
                planner,
            })
        }
    }
}

/// One scenario or baseline (what `awe run` prints): a dict of the label,
/// metrics, interval, evaluation and the trajectory's columns.
#[pyfunction]
#[pyo3(name = "run", signature = (record=None, sensor=None, objective=None, alpha=None, baseline=None, planner="dp",
                    params=None, train_days=None, sigma=None, forecast="persistence", bootstrap=None))]
#[allow(clippy::too_many_arguments)]
fn py_run<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    sensor: Option<&str>,
    objective: Option<&str>,
    alpha: Option<f64>,
    baseline: Option<&str>,
    planner: &str,
    params: Option<&Bound<'py, PyAny>>,
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_of(params)?;
    let eval = evaluation_of(train_days, sigma, forecast, bootstrap)?;
    let subject = subject_of(sensor, objective, alpha, baseline, planner_of(planner)?)?;
    let (rec, _) = record_of(py, record)?;
    let out = compute(py, || evaluation::run(&rec, &p, &eval, subject))?.map_err(value_err)?;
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
    d.set_item("trajectory", cols)?;
    Ok(d)
}

/// The study (what `awe study` writes to `study.json`), as a dict.
#[pyfunction]
#[pyo3(name = "study", signature = (record=None, params=None, alphas="0.50:0.99:0.01", planner="dp", train_days=None,
                    sigma=None, forecast="persistence", bootstrap=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn py_study<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    alphas: &str,
    planner: &str,
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
    threads: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = params_of(params)?;
    let eval = evaluation_of(train_days, sigma, forecast, bootstrap)?;
    let planner = planner_of(planner)?;
    let alphas = study::parse_alphas(alphas).map_err(value_err)?;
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
    let execution = study::Execution { threads: threads as usize, tick: &|| {} };
    let report =
        compute(py, || study::run_evaluated(&rec, sha, &p, &alphas, planner, &eval, &execution))?.map_err(value_err)?;
    to_python(py, &report)
}

/// The planner comparison (what `awe compare` writes to `compare.json`), as a dict.
#[pyfunction]
#[pyo3(name = "compare", signature = (record=None, params=None, sensor=None, objective="expected-energy", alpha=None,
                    planners=None, train_days=None, sigma=None, forecast="persistence",
                    bootstrap=None))]
#[allow(clippy::too_many_arguments)]
fn py_compare<'py>(
    py: Python<'py>,
    record: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    sensor: Option<&str>,
    objective: &str,
    alpha: Option<f64>,
    planners: Option<&Bound<'py, PyAny>>,
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = params_of(params)?;
    let eval = evaluation_of(train_days, sigma, forecast, bootstrap)?;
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
    let report = compute(py, || compare::compare_evaluated(&rec, &p, &options, &eval))?.map_err(value_err)?;
    to_python(py, &report)
}

/// The forecast's Sigma `(hh, ht, tt)` of a record over the operating gates
/// of `params` (`h_min`..`h_max`), as `awe run` estimates it from the whole
/// record (`planner::forecast::Sigma::estimate`).
#[pyfunction]
#[pyo3(signature = (record=None, params=None))]
fn estimate_sigma<'py>(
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

/// Checks the options of `study` without a record (the sweep's spec check):
/// `ValueError` naming the option, as `study` would raise it.
#[pyfunction]
#[pyo3(name = "_check_study", signature = (alphas="0.50:0.99:0.01", planner="dp", train_days=None, sigma=None,
                    forecast="persistence", bootstrap=None))]
fn check_study(
    alphas: &str,
    planner: &str,
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<f64>> {
    evaluation_of(train_days, sigma, forecast, bootstrap)?;
    planner_of(planner)?;
    study::parse_alphas(alphas).map_err(value_err)
}

/// Checks the options of `run` without a record and names what it flies as
/// `study.csv` does: `(kind, sensor, objective, alpha)`, e.g.
/// `("scenario", "multiple", "ucb", 0.75)` or `("baseline", "", "fixed_best", None)`.
#[pyfunction]
#[pyo3(name = "_check_run", signature = (sensor=None, objective=None, alpha=None, baseline=None, planner="dp",
                    train_days=None, sigma=None, forecast="persistence", bootstrap=None))]
#[allow(clippy::too_many_arguments)]
fn check_run(
    sensor: Option<&str>,
    objective: Option<&str>,
    alpha: Option<f64>,
    baseline: Option<&str>,
    planner: &str,
    train_days: Option<f64>,
    sigma: Option<&str>,
    forecast: &str,
    bootstrap: Option<&Bound<'_, PyAny>>,
) -> PyResult<(&'static str, &'static str, String, Option<f64>)> {
    evaluation_of(train_days, sigma, forecast, bootstrap)?;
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

/// Refuses arrays of `rows x gates` values beyond the record's size limits
/// (`RecordError`, as `Record.from_arrays` words it, naming `source`),
/// before the Python side converts array-likes to float64.
#[pyfunction]
#[pyo3(name = "_check_array_size", signature = (rows, gates, source = "arrays"))]
fn check_array_size_py(py: Python<'_>, rows: usize, gates: usize, source: &str) -> PyResult<()> {
    check_array_size(source, rows, gates).map_err(|e| record_err(py, &e))
}

/// `x` as the planner's messages print a number ([`planner::num::Num`]):
/// the fewest digits that read back as `x`, in scientific notation outside
/// `[1e-4, 1e6)`. The one number format of the package's messages.
#[pyfunction]
#[pyo3(name = "_num")]
fn num_py(x: f64) -> String {
    planner::num::num(x)
}

/// `params` (awe.Params, a dict or None) as `awe.run` reads it: the
/// package's other entry points (`awe.fmu.simulate`) check it in the same words.
#[pyfunction]
#[pyo3(name = "_params", signature = (params=None))]
fn params_py(params: Option<&Bound<'_, PyAny>>) -> PyResult<Params> {
    Ok(Params { inner: params_of(params)? })
}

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
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(py_run, m)?)?;
    m.add_function(wrap_pyfunction!(py_study, m)?)?;
    m.add_function(wrap_pyfunction!(py_compare, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_sigma, m)?)?;
    m.add_function(wrap_pyfunction!(check_study, m)?)?;
    m.add_function(wrap_pyfunction!(check_run, m)?)?;
    m.add_function(wrap_pyfunction!(check_array_size_py, m)?)?;
    m.add_function(wrap_pyfunction!(num_py, m)?)?;
    m.add_function(wrap_pyfunction!(params_py, m)?)?;
    cli::register(m)?;
    Ok(())
}
