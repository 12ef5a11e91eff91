//! Errors of the record readers and writer.
//!
//! Every variant that points into a file names the file, the 1-based line and
//! the 1-based column, in the `file:line:column: message` form that editors and
//! terminals turn into links. A column is a field number: the comma-separated
//! field of a CSV line, or the whitespace-separated field of a PSL line.

use crate::files::FileError;
use crate::num::Num;
use crate::text::EncodingError;
use std::path::PathBuf;
use thiserror::Error;

/// Why a wind record could not be read, checked or written.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The file could not be opened, read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file was not read: not a regular file, too large, or not there
    /// ([`crate::files`]).
    #[error(transparent)]
    File(#[from] FileError),
    /// The file holds no data.
    #[error("{}: {reason}", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// What was missing.
        reason: &'static str,
    },
    /// The content matches none of the supported formats.
    #[error("{}:{line}:{column}: unknown record format at `{text}`: expected a wide CSV (`time,<h1>,...`), a long CSV (`time,height_m,speed_m_s`) or a NOAA PSL profiler file", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The first non-empty line.
        text: String,
    },
    /// A header line is malformed.
    #[error("{}:{line}:{column}: bad header field `{text}`: {reason}", path.display())]
    BadHeader {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// What was expected.
        reason: String,
    },
    /// A line has the wrong number of fields.
    #[error("{}:{line}:{column}: expected {expected} fields, found {found}", path.display())]
    Ragged {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// The first missing or surplus field (1-based).
        column: usize,
        /// Fields expected.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field does not parse as what it should be.
    #[error("{}:{line}:{column}: bad value `{text}`: expected {expected}", path.display())]
    BadValue {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A time or height is not above the one before it.
    #[error("{}:{line}:{column}: {what} `{text}` is not above the previous one (line {previous_line}); {what}s must be strictly increasing", path.display())]
    NotIncreasing {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// `"time"` or `"height"`.
        what: &'static str,
        /// Line of the previous value.
        previous_line: usize,
    },
    /// The same (time, height) appears twice.
    #[error("{}:{line}:{column}: duplicate value for time {time} and height {} m (first given on line {first_line})", path.display(), Num(*.height_m))]
    Duplicate {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The time, as ISO 8601 or seconds.
        time: String,
        /// The height (m).
        height_m: f64,
        /// Line of the first value.
        first_line: usize,
    },
    /// Consecutive times are not evenly spaced.
    #[error("{}:{line}:{column}: time `{text}` is {} s after the previous one, but the record's interval is {} s; average onto a fixed interval with the resample option (--resample SECONDS)", path.display(), Num(*.found_s), Num(*.expected_s))]
    UnevenSpacing {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending time.
        text: String,
        /// The interval set by the first two times (s).
        expected_s: f64,
        /// The spacing found (s).
        found_s: f64,
    },
    /// A value of an array given to [`from_arrays`](super::from_arrays) is
    /// out of range or out of order (arrays have no lines: the array and
    /// its index say where).
    #[error("{}: {array}[{index}] = {}: {expected}", path.display(), Num(*.value))]
    BadArray {
        /// What the arrays are called in messages.
        path: PathBuf,
        /// The array (`times`, `gates_m`, `speeds`).
        array: &'static str,
        /// Where in it: `k` or `k, i` (0-based, as in numpy).
        index: String,
        /// The value found.
        value: f64,
        /// What is accepted there.
        expected: String,
    },
    /// Only one time, so the interval cannot be inferred.
    #[error("{}: only one time in the record, so its interval is unknown; give it with the resample option (--resample SECONDS)", path.display())]
    NoInterval {
        /// The file.
        path: PathBuf,
    },
    /// The record has missing values and filling was not asked for.
    #[error("{}: {count} missing value(s); the first is {} (time {first_time}, height {} m); interpolate them with the fill option (--fill)", path.display(), location(*first_line, *first_column), Num(*.first_height_m))]
    Missing {
        /// The file.
        path: PathBuf,
        /// Number of missing values.
        count: usize,
        /// Line of the first missing value in record order (time, then height),
        /// or `None` when the file has no entry for it at all.
        first_line: Option<usize>,
        /// Column of the first missing value, as `first_line`.
        first_column: Option<usize>,
        /// Time of the first missing value.
        first_time: String,
        /// Height of the first missing value (m).
        first_height_m: f64,
    },
    /// A NOAA PSL profiler record is malformed.
    #[error("{}:{line}:{column}: bad PSL profiler record at `{text}`: {reason}", path.display())]
    BadRecord {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending text.
        text: String,
        /// What was expected.
        reason: String,
    },
    /// The bytes are not UTF-8 text, or hold a NUL byte (the message is
    /// [`EncodingError`]'s).
    #[error("{}", EncodingError { path: path.clone(), line: *line, column: *column, offset: *offset, byte: *byte, reason })]
    Encoding {
        /// The file.
        path: PathBuf,
        /// Line of the bad byte (1-based).
        line: usize,
        /// Field of the bad byte (1-based, as for every other error).
        column: usize,
        /// Byte offset in the file (0-based).
        offset: usize,
        /// The bad byte.
        byte: u8,
        /// What the byte suggests (UTF-16, Latin-1, binary data).
        reason: &'static str,
    },
    /// The record would exceed a size limit of [`crate::limits`];
    /// checked before the record is allocated.
    #[error("{}{}: {what}: {} exceeds the limit of {limit} ({limit_name})", path.display(), line.map_or(String::new(), |l| format!(":{l}")), count_text(*value))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The line where the limit was crossed, when one line crosses it.
        line: Option<usize>,
        /// What is counted.
        what: &'static str,
        /// The count (a float, since an overflowing count is still reported).
        value: f64,
        /// The limit.
        limit: u64,
        /// The name of the limit in [`crate::limits`].
        limit_name: &'static str,
    },
    /// A read option is out of range.
    #[error("read option {name} = {}: {reason}", Num(*.value))]
    BadOption {
        /// Option name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
}

impl From<EncodingError> for RecordError {
    fn from(e: EncodingError) -> RecordError {
        let EncodingError { path, line, column, offset, byte, reason } = e;
        RecordError::Encoding { path, line, column, offset, byte, reason }
    }
}

/// A count for messages: the integer when it is one, else scientific.
fn count_text(value: f64) -> String {
    if value.is_finite() && value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value:.0}")
    } else {
        format!("{value:e}")
    }
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("at line {l}, column {c}"),
        (Some(l), None) => format!("on line {l}"),
        _ => "absent from the file".to_string(),
    }
}
