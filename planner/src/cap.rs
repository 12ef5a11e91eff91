//! The export limit of METHOD.md section 14: a cap `c_k >= 0` kW on the
//! generated power of each interval, set by the grid operator ([`ExportLimit`]:
//! none, a constant, or a series on the record's intervals read from a
//! `time,cap_kw` CSV, [`ExportLimit::read`]).
//!
//! What the cap does to the power is written once, in [`crate::power::cap_p1`]
//! (and [`crate::plant::capped_parts`] for a set of parameters): every
//! other part of the library (the objectives, the simulator, the baselines,
//! the convex planners, the metrics) takes the cap of an interval from here
//! ([`ExportLimit::at`]). `+inf`, and any value `>= 1e30`, is no cap; with no
//! cap every number is the uncapped model's, bit for bit.
//!
//! The series file is read as records and power tables are: the file's
//! kind and size first ([`crate::files`], [`MAX_CAP_BYTES`]), then UTF-8 text
//! split into lines and fields ([`crate::text`]); every error names the
//! line and the column (the comma-separated field).

use crate::files::{self, FileError};
use crate::limits::MAX_CAP_BYTES;
use crate::num::Num;
use crate::power::table::sha256_hex;
use crate::record::time::{describe, parse_time};
use crate::text::{self, excerpt, token, EncodingError, Fields, Rows};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;
use thiserror::Error;

/// Caps at or above this (kW) are none (METHOD.md 14), as is `+inf`.
pub const NO_CAP_KW: f64 = 1e30;

/// How far a series' time may lie from the record's (s) and still be the
/// same instant: far below any record interval, above the rounding of a
/// time written with fractional seconds.
const SAME_INSTANT_S: f64 = 1e-6;

/// The header of a series file.
pub const SERIES_HEADER: [&str; 2] = ["time", "cap_kw"];

/// A cap (kW) checked: `None` for NaN and negatives; `+inf` for no cap
/// (`+inf` or any value `>= 1e30`); else the value (a negative zero made
/// positive).
pub fn check_cap(kw: f64) -> Option<f64> {
    if kw.is_nan() || kw < 0.0 {
        None
    } else if kw >= NO_CAP_KW {
        Some(f64::INFINITY)
    } else {
        Some(kw + 0.0)
    }
}

/// The export limit over a season.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ExportLimit {
    /// No cap (the default): every interval's cap is `+inf`.
    #[default]
    None,
    /// The same finite cap (kW) in every interval.
    Constant(f64),
    /// One cap per record interval.
    Series(CapSeries),
}

/// One cap per interval of a record (kW; `+inf` for none), and the part of
/// it a run sees.
#[derive(Debug, Clone, PartialEq)]
pub struct CapSeries {
    /// Where the series was read from.
    pub path: String,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
    caps: Arc<[f64]>,
    first: usize,
}

impl CapSeries {
    /// The caps a run sees (from the part's first interval on).
    pub fn caps(&self) -> &[f64] {
        &self.caps[self.first..]
    }
}

/// What reports say of an export limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ExportLimitInfo {
    /// A constant cap.
    Constant {
        /// The cap (kW).
        kw: f64,
    },
    /// A series.
    Series {
        /// Where it was read from.
        path: String,
        /// SHA-256 of its bytes (hex).
        sha256: String,
        /// Its rows (the record's intervals).
        intervals: usize,
        /// Rows with a finite cap.
        capped: usize,
        /// The smallest cap (kW); `None` when no row has a finite one.
        min_kw: Option<f64>,
    },
}

impl ExportLimit {
    /// A constant cap of `kw` (METHOD.md 14): `>= 0`; `+inf` or `>= 1e30` is
    /// [`ExportLimit::None`].
    pub fn constant(kw: f64) -> Result<ExportLimit, CapError> {
        match check_cap(kw) {
            None => Err(CapError::Value { name: "export_limit", value: kw }),
            Some(c) if c == f64::INFINITY => Ok(ExportLimit::None),
            Some(c) => Ok(ExportLimit::Constant(c)),
        }
    }

    /// A series of one cap per record interval (each checked as
    /// [`ExportLimit::constant`] checks its value), named `path` in reports.
    pub fn series(path: &str, caps: &[f64]) -> Result<ExportLimit, CapError> {
        let checked = caps
            .iter()
            .enumerate()
            .map(|(k, &c)| check_cap(c).ok_or(CapError::SeriesValue { name: path.to_string(), interval: k, value: c }))
            .collect::<Result<Vec<f64>, CapError>>()?;
        let bytes: Vec<u8> = checked.iter().flat_map(|c| c.to_le_bytes()).collect();
        Ok(ExportLimit::Series(CapSeries {
            path: path.to_string(),
            sha256: sha256_hex(&bytes),
            caps: checked.into(),
            first: 0,
        }))
    }

    /// Reads a series file for a record whose intervals start at `times_s`.
    pub fn read(path: impl AsRef<Path>, times_s: &[f64]) -> Result<ExportLimit, CapError> {
        let path = path.as_ref();
        let bytes = files::read_regular(path, MAX_CAP_BYTES, "limits::MAX_CAP_BYTES")
            .map_err(|source| CapError::File { source })?;
        ExportLimit::parse(&path.display().to_string(), &bytes, times_s)
    }

    /// Parses the bytes of a series file named `name` for a record whose
    /// intervals start at `times_s`: the header `time,cap_kw`, then one
    /// row per record interval in the record's order, its time the
    /// record's (the same instant, as ISO 8601 or as seconds) and its cap a
    /// number `>= 0` or `inf`. Blank lines and lines starting with `#` are
    /// skipped, as in records.
    pub fn parse(name: &str, bytes: &[u8], times_s: &[f64]) -> Result<ExportLimit, CapError> {
        if bytes.len() as u64 > MAX_CAP_BYTES {
            return Err(CapError::TooLarge { name: name.to_string(), limit: MAX_CAP_BYTES });
        }
        let text =
            text::decode(Path::new(name), bytes, |_| Fields::Commas).map_err(|source| CapError::Encoding { source })?;
        let mut rows = Rows::new(text);
        let (hl, header) = rows.next_row().ok_or_else(|| CapError::Empty { name: name.to_string() })?;
        for (c, want) in SERIES_HEADER.iter().enumerate() {
            match header.get(c) {
                Some(f) if f.eq_ignore_ascii_case(want) => {}
                got => {
                    return Err(CapError::BadHeader {
                        name: name.to_string(),
                        line: hl,
                        column: c + 1,
                        text: got.map_or_else(String::new, |f| token(f)),
                        expected: want,
                    })
                }
            }
        }
        if header.len() > 2 {
            return Err(ragged(name, hl, header.len()));
        }
        let mut caps = Vec::with_capacity(times_s.len());
        let mut last_line = hl;
        while let Some((line, fields)) = rows.next_row() {
            last_line = line;
            if fields.len() != 2 {
                return Err(ragged(name, line, fields.len()));
            }
            let k = caps.len();
            let Some(&want) = times_s.get(k) else {
                return Err(CapError::TooMany { name: name.to_string(), line, intervals: times_s.len() });
            };
            let bad_time = || CapError::BadTime { name: name.to_string(), line, column: 1, text: excerpt(fields[0]) };
            let t = parse_time(fields[0]).ok_or_else(bad_time)?;
            if (t - want).abs() > SAME_INSTANT_S {
                return Err(CapError::TimeDiffers {
                    name: name.to_string(),
                    line,
                    column: 1,
                    text: excerpt(fields[0]),
                    interval: k,
                    expected: describe(want),
                });
            }
            let cap = fields[1].parse::<f64>().ok().and_then(check_cap).ok_or_else(|| CapError::BadCap {
                name: name.to_string(),
                line,
                column: 2,
                text: excerpt(fields[1]),
            })?;
            caps.push(cap);
        }
        if caps.len() < times_s.len() {
            return Err(CapError::TooFew {
                name: name.to_string(),
                line: last_line + 1,
                rows: caps.len(),
                intervals: times_s.len(),
            });
        }
        Ok(ExportLimit::Series(CapSeries {
            path: name.to_string(),
            sha256: sha256_hex(bytes),
            caps: caps.into(),
            first: 0,
        }))
    }

    /// Whether there is no cap at all.
    pub fn is_none(&self) -> bool {
        matches!(self, ExportLimit::None)
    }

    /// The cap of interval `k` of the run (kW; `+inf` for none).
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        match self {
            ExportLimit::None => f64::INFINITY,
            ExportLimit::Constant(c) => *c,
            ExportLimit::Series(s) => s.caps[s.first + k],
        }
    }

    /// The limit of a part of the season that starts at its interval
    /// `first` (a split's test part uses its own rows).
    pub fn part(&self, first: usize) -> ExportLimit {
        match self {
            ExportLimit::Series(s) => ExportLimit::Series(CapSeries { first: s.first + first, ..s.clone() }),
            other => other.clone(),
        }
    }

    /// Refuses a series that does not have one cap per interval of a
    /// season of `intervals` intervals.
    pub fn fits(&self, intervals: usize) -> Result<(), CapError> {
        match self {
            ExportLimit::Series(s) if s.caps().len() != intervals => {
                Err(CapError::Length { name: s.path.clone(), rows: s.caps().len(), intervals })
            }
            _ => Ok(()),
        }
    }

    /// What reports say of the limit; `None` without one.
    pub fn info(&self) -> Option<ExportLimitInfo> {
        match self {
            ExportLimit::None => None,
            ExportLimit::Constant(kw) => Some(ExportLimitInfo::Constant { kw: *kw }),
            ExportLimit::Series(s) => {
                let finite: Vec<f64> = s.caps().iter().copied().filter(|c| c.is_finite()).collect();
                Some(ExportLimitInfo::Series {
                    path: s.path.clone(),
                    sha256: s.sha256.clone(),
                    intervals: s.caps().len(),
                    capped: finite.len(),
                    min_kw: finite.iter().copied().reduce(f64::min),
                })
            }
        }
    }
}

fn ragged(name: &str, line: usize, found: usize) -> CapError {
    CapError::Ragged { name: name.to_string(), line, column: found.min(2) + 1, found }
}

/// Why an export limit was refused.
#[derive(Debug, Error)]
pub enum CapError {
    /// A constant cap is negative or NaN.
    #[error("parameter `{name}` = {} kW: expected a cap >= 0 kW (inf or any value >= 1e30: no cap)", Num(*.value))]
    Value {
        /// The parameter, as on the command line and in parameter files.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A cap of a series given as numbers is negative or NaN.
    #[error(
        "export limit {name}: cap {} kW of interval {interval}: expected a cap >= 0 kW (inf or any value >= 1e30: no cap)",
        Num(*.value)
    )]
    SeriesValue {
        /// The series.
        name: String,
        /// Its interval (0-based).
        interval: usize,
        /// The value given.
        value: f64,
    },
    /// The file was not read: not there, not a regular file, or too large.
    #[error("export limit {source}")]
    File {
        /// Why, with the file.
        #[source]
        source: FileError,
    },
    /// The bytes are larger than [`MAX_CAP_BYTES`].
    #[error("export limit {name}: larger than the limit of {limit} bytes (limits::MAX_CAP_BYTES)")]
    TooLarge {
        /// The file.
        name: String,
        /// The limit (bytes).
        limit: u64,
    },
    /// The bytes are not UTF-8 text (the message has line and column).
    #[error("export limit {source}")]
    Encoding {
        /// The decoder's error, with line and column.
        #[source]
        source: EncodingError,
    },
    /// The file has no header line.
    #[error("export limit {name}: no header line (expected `time,cap_kw`)")]
    Empty {
        /// The file.
        name: String,
    },
    /// A header field is not the expected one.
    #[error(
        "{name}:{line}:{column}: bad export limit header field `{text}`: expected `{expected}` (header `time,cap_kw`)"
    )]
    BadHeader {
        /// The file.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The field found (empty when missing).
        text: String,
        /// The field expected.
        expected: &'static str,
    },
    /// A line does not have two fields.
    #[error("{name}:{line}:{column}: expected 2 fields (`time,cap_kw`), found {found}")]
    Ragged {
        /// The file.
        name: String,
        /// Line (1-based).
        line: usize,
        /// The first missing or surplus field (1-based).
        column: usize,
        /// Fields found.
        found: usize,
    },
    /// A time does not parse.
    #[error("{name}:{line}:{column}: bad time `{text}`: expected ISO 8601 UTC or seconds, as in the record")]
    BadTime {
        /// The file.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The field.
        text: String,
    },
    /// A time is not the record's interval at that row.
    #[error(
        "{name}:{line}:{column}: time `{text}` is not the start of the record's interval {interval} ({expected}): \
         one row per record interval, in the record's order"
    )]
    TimeDiffers {
        /// The file.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The field.
        text: String,
        /// The record's interval of the row (0-based).
        interval: usize,
        /// The record's time of that interval.
        expected: String,
    },
    /// A cap does not parse or is negative or NaN.
    #[error(
        "{name}:{line}:{column}: bad cap `{text}`: expected a number of kW >= 0 or `inf` (any value >= 1e30: no cap)"
    )]
    BadCap {
        /// The file.
        name: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The field.
        text: String,
    },
    /// The file ends before the record does.
    #[error(
        "{name}:{line}:1: the series ends after {rows} row(s) but the record has {intervals} interval(s): \
         one row per record interval"
    )]
    TooFew {
        /// The file.
        name: String,
        /// The line after the last row.
        line: usize,
        /// Rows read.
        rows: usize,
        /// The record's intervals.
        intervals: usize,
    },
    /// The file has a row beyond the record's last interval.
    #[error("{name}:{line}:1: a row beyond the record's {intervals} interval(s): one row per record interval")]
    TooMany {
        /// The file.
        name: String,
        /// Line of the first surplus row.
        line: usize,
        /// The record's intervals.
        intervals: usize,
    },
    /// A series does not have one cap per interval of the season it is
    /// used for.
    #[error("export limit {name}: {rows} cap(s) for a season of {intervals} interval(s): one per record interval")]
    Length {
        /// The series.
        name: String,
        /// Its caps.
        rows: usize,
        /// The season's intervals.
        intervals: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIMES: [f64; 3] = [1_404_172_800.0, 1_404_174_600.0, 1_404_176_400.0];

    fn parse(text: &str) -> Result<ExportLimit, CapError> {
        ExportLimit::parse("caps.csv", text.as_bytes(), &TIMES)
    }

    #[test]
    fn caps_are_checked_and_large_ones_are_none() {
        assert_eq!(ExportLimit::constant(40.0).unwrap(), ExportLimit::Constant(40.0));
        assert_eq!(ExportLimit::constant(0.0).unwrap(), ExportLimit::Constant(0.0));
        assert_eq!(ExportLimit::constant(-0.0).unwrap().at(0).to_bits(), 0.0f64.to_bits());
        assert_eq!(ExportLimit::constant(1e30).unwrap(), ExportLimit::None);
        assert_eq!(ExportLimit::constant(f64::INFINITY).unwrap(), ExportLimit::None);
        for bad in [-1.0, -1e-300, f64::NAN, f64::NEG_INFINITY] {
            let e = ExportLimit::constant(bad).unwrap_err().to_string();
            assert!(e.contains("parameter `export_limit`") && e.contains(">= 0 kW"), "{e}");
        }
        assert_eq!(ExportLimit::None.at(7), f64::INFINITY);
    }

    #[test]
    fn a_series_reads_the_records_intervals_as_instants() {
        let s = parse("time,cap_kw\n2014-07-01T00:00:00Z,40\n# comment\n\n1404174600,inf\n2014-07-01 01:00:00,1e30\n")
            .unwrap();
        assert_eq!([s.at(0), s.at(1), s.at(2)], [40.0, f64::INFINITY, f64::INFINITY]);
        let part = s.part(1);
        assert_eq!(part.at(0), f64::INFINITY);
        part.fits(2).unwrap();
        assert!(part.fits(3).unwrap_err().to_string().contains("2 cap(s) for a season of 3"));
        let Some(ExportLimitInfo::Series { intervals, capped, min_kw, .. }) = s.info() else { panic!() };
        assert_eq!((intervals, capped, min_kw), (3, 1, Some(40.0)));
    }

    #[test]
    fn a_series_that_does_not_fit_names_line_and_column() {
        let head = "time,cap_kw\n";
        let cases = [
            ("", "no header line"),
            ("t,cap_kw\n", "caps.csv:1:1: bad export limit header field `t`: expected `time`"),
            ("time,kw\n", "caps.csv:1:2: bad export limit header field `kw`"),
            ("time\n", "caps.csv:1:2: bad export limit header field ``"),
            ("time,cap_kw,x\n", "caps.csv:1:3: expected 2 fields"),
            ("time,cap_kw\n1404172800,40\n", "caps.csv:3:1: the series ends after 1 row(s) but the record has 3"),
            ("time,cap_kw\n1404172800,40\n1404174600,40\n1404176400,40\n1404178200,4\n", "caps.csv:5:1: a row beyond"),
            (
                "time,cap_kw\n1404172800,40\n1404174601,40\n",
                "caps.csv:3:1: time `1404174601` is not the start of the record's interval 1 (2014-07-01T00:30:00Z)",
            ),
            ("time,cap_kw\nnoon,40\n", "caps.csv:2:1: bad time `noon`"),
            ("time,cap_kw\n1404172800,-1\n", "caps.csv:2:2: bad cap `-1`"),
            ("time,cap_kw\n1404172800,NaN\n", "caps.csv:2:2: bad cap `NaN`"),
            ("time,cap_kw\n1404172800,forty\n", "caps.csv:2:2: bad cap `forty`"),
            ("time,cap_kw\n1404172800\n", "caps.csv:2:2: expected 2 fields (`time,cap_kw`), found 1"),
        ];
        for (text, want) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        let e = ExportLimit::parse("caps.csv", b"time,cap_kw\n\xff", &TIMES).unwrap_err().to_string();
        assert!(e.contains("caps.csv:2:1") && e.contains("UTF-8"), "{e}");
        assert!(parse(head).unwrap_err().to_string().contains("caps.csv:2:1: the series ends after 0 row(s)"));
    }

    #[test]
    fn a_series_given_as_numbers_is_checked() {
        let s = ExportLimit::series("python", &[1.0, 2e30, 0.0]).unwrap();
        assert_eq!([s.at(0), s.at(1), s.at(2)], [1.0, f64::INFINITY, 0.0]);
        let e = ExportLimit::series("python", &[1.0, f64::NAN]).unwrap_err().to_string();
        assert!(e.contains("cap NaN kW of interval 1"), "{e}");
    }
}
