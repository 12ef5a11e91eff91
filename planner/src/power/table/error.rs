//! Why a power table was refused ([`PowerTableError`]): every error of a
//! file names its line and column, and a table given as arrays names the
//! cell as if it were the file.

use crate::files::FileError;
use crate::limits::{MAX_TABLE_HEIGHTS, MAX_TABLE_SPEEDS};
use crate::num::Num;
use crate::text::{excerpt, EncodingError};
use thiserror::Error;

/// Why a power table was refused.
#[derive(Debug, Error)]
pub enum PowerTableError {
    /// The file was not read: not there, not a regular file, or larger
    /// than [`MAX_TABLE_BYTES`](crate::limits::MAX_TABLE_BYTES) ([`files`](crate::files)).
    #[error("power table {source}")]
    File {
        /// Why, with the file.
        #[source]
        source: FileError,
    },
    /// The file is larger than [`MAX_TABLE_BYTES`](crate::limits::MAX_TABLE_BYTES).
    #[error("power table {name}: larger than the limit of {limit} bytes (limits::MAX_TABLE_BYTES)")]
    TooLarge {
        /// The table.
        name: String,
        /// The limit (bytes).
        limit: u64,
    },
    /// The bytes are not UTF-8 text (the message has line and column).
    #[error("power table {source}")]
    Encoding {
        /// The decoder's error, with line and column.
        #[source]
        source: EncodingError,
    },
    /// The file has no header line.
    #[error("power table {name}: no header line (expected `v_m_s,<height_1>,...`)")]
    Empty {
        /// The table.
        name: String,
    },
    /// A header field is malformed.
    #[error("{name}:{line}:{column}: bad power table header field `{text}`: {reason}")]
    BadHeader {
        /// The table.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// What was expected.
        reason: &'static str,
    },
    /// A line has the wrong number of fields: a missing or surplus cell.
    #[error("{name}:{line}:{column}: expected {expected} fields (a speed and one value per height), found {found}")]
    Ragged {
        /// The table.
        name: String,
        /// Line (1-based).
        line: usize,
        /// The first missing or surplus field (1-based).
        column: usize,
        /// Fields expected.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A speed or power does not parse or is out of range.
    #[error("{name}:{line}:{column}: bad value `{text}`: expected {expected}")]
    BadValue {
        /// The table.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A speed or height is not above the one before it.
    #[error("{name}:{line}:{column}: {what} `{text}` is not above the previous one ({}); {what}s must be strictly increasing", Num(*.previous))]
    NotIncreasing {
        /// The table.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The offending field.
        text: String,
        /// `"speed"` or `"height"`.
        what: &'static str,
        /// The value before it.
        previous: f64,
    },
    /// More speeds or heights than the limit.
    #[error("{name}:{line}:{column}: more than {limit} {what} ({limit_name})")]
    TooMany {
        /// The table.
        name: String,
        /// Line (1-based) where the limit was crossed.
        line: usize,
        /// Column (1-based) where the limit was crossed.
        column: usize,
        /// `"speeds (rows)"` or `"heights (columns)"`.
        what: &'static str,
        /// The limit.
        limit: usize,
        /// The limit's name in [`crate::limits`].
        limit_name: &'static str,
    },
    /// Fewer than two speeds.
    #[error("{name}:{line}:{column}: {found} speed row(s); a power table needs at least two")]
    TooFewSpeeds {
        /// The table.
        name: String,
        /// Line (1-based) where the next row was expected.
        line: usize,
        /// Column (1-based).
        column: usize,
        /// Rows found.
        found: usize,
    },
    /// Arrays whose shapes do not fit together (a table given as arrays).
    #[error("power table {name}: {values} values for {speeds} speeds x {heights} heights")]
    Shape {
        /// The table.
        name: String,
        /// Number of speeds.
        speeds: usize,
        /// Number of heights.
        heights: usize,
        /// Number of values.
        values: usize,
    },
}

pub(super) fn bad_value(path: &str, line: usize, column: usize, text: &str, expected: &'static str) -> PowerTableError {
    PowerTableError::BadValue { name: path.to_string(), line, column, text: excerpt(text), expected }
}

pub(super) fn not_increasing(
    path: &str,
    line: usize,
    column: usize,
    text: &str,
    what: &'static str,
    previous: f64,
) -> PowerTableError {
    PowerTableError::NotIncreasing { name: path.to_string(), line, column, text: excerpt(text), what, previous }
}

pub(super) fn too_many_heights(path: &str, line: usize, column: usize) -> PowerTableError {
    PowerTableError::TooMany {
        name: path.to_string(),
        line,
        column,
        what: "heights (columns)",
        limit: MAX_TABLE_HEIGHTS,
        limit_name: "limits::MAX_TABLE_HEIGHTS",
    }
}

pub(super) fn too_many_speeds(path: &str, line: usize) -> PowerTableError {
    PowerTableError::TooMany {
        name: path.to_string(),
        line,
        column: 1,
        what: "speeds (rows)",
        limit: MAX_TABLE_SPEEDS,
        limit_name: "limits::MAX_TABLE_SPEEDS",
    }
}

pub(super) fn too_few(path: &str, line: usize, found: usize) -> PowerTableError {
    PowerTableError::TooFewSpeeds { name: path.to_string(), line, column: 1, found }
}

pub(super) fn no_heights(path: &str, line: usize) -> PowerTableError {
    PowerTableError::BadHeader {
        name: path.to_string(),
        line,
        column: 2,
        text: String::new(),
        reason: "expected at least one height (m) after `v_m_s`",
    }
}
