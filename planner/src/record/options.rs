//! The options of reading a record and the report of what reading did,
//! shared by every reader (a leaf: the readers and the format detection
//! depend on it, it depends on none of them).

use serde::Serialize;

/// How to read a record.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReadOptions {
    /// Average onto intervals of this length (s), aligned to the time origin,
    /// instead of requiring evenly spaced times, e.g. `Some(1800.0)` for the
    /// planning interval.
    pub resample_s: Option<f64>,
    /// Fill missing values (linearly in time per gate, then in height) instead
    /// of refusing the record.
    pub fill: bool,
}

/// The supported file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Format {
    /// `time,<h1>,<h2>,...`, one row per time.
    WideCsv,
    /// `time,height_m,speed_m_s`, one row per value, in any order.
    LongCsv,
    /// NOAA PSL 915-MHz profiler consensus winds (`$`-separated records).
    Psl,
    /// Arrays in memory ([`from_arrays`](super::from_arrays)), not a file.
    Arrays,
}

/// What reading did besides parsing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReadReport {
    /// The format read.
    pub format: Format,
    /// Distinct times in the file (PSL records sharing a time count once).
    pub source_times: usize,
    /// Missing values filled (0 unless [`ReadOptions::fill`]).
    pub filled: usize,
    /// Missing values filled at each record gate (same order as
    /// [`Record::heights_m`](super::Record::heights_m)), so that a front end can say how many fall on
    /// the operating gates.
    pub filled_per_gate: Vec<usize>,
    /// When resampled: the file's median spacing of times (s); `None` when
    /// not resampled, or when the file has a single time (no spacing).
    pub resampled_from: Option<f64>,
}
