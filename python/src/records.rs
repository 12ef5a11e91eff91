//! Wind records: the `Record` class, `read_record`, the record argument of
//! `run`, `study`, `compare` and `estimate_sigma`, and the size check of
//! arrays before the Python side converts them.

use crate::compute::compute;
use crate::errors::{record_err, value_err};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use planner::record::{check_array_size, from_arrays, read_bytes, ReadOptions, RecordError as RustRecordError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sha2::{Digest, Sha256};
use std::path::PathBuf;

/// Hex SHA-256 of bytes (as the `awe` command line reports a record).
fn sha256(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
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
pub(crate) fn read_record(
    py: Python<'_>,
    path: Option<PathBuf>,
    fill: bool,
    resample: Option<f64>,
) -> PyResult<Record> {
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

/// The record argument: a `Record`, a path, or `None` for the default season.
pub(crate) fn record_of(py: Python<'_>, record: Option<&Bound<'_, PyAny>>) -> PyResult<(planner::Record, String)> {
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

/// Refuses arrays of `rows x gates` values beyond the record's size limits
/// (`RecordError`, as `Record.from_arrays` words it, naming `source`),
/// before the Python side converts array-likes to float64.
#[pyfunction]
#[pyo3(name = "_check_array_size", signature = (rows, gates, source = "arrays"))]
pub(crate) fn check_array_size_py(py: Python<'_>, rows: usize, gates: usize, source: &str) -> PyResult<()> {
    check_array_size(source, rows, gates).map_err(|e| record_err(py, &e))
}
