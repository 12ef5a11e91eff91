//! Wind records: interval-averaged wind speed at each range gate.
//!
//! A [`Record`] holds every gate of the source; [`Wind`] is the slice over the
//! operating gates of a [`Grid`] that the forecast, the planners and the
//! simulator read.
//!
//! Reading: [`Record::read`] detects the format (wide CSV, long CSV, NOAA PSL
//! profiler file) and checks the record: times strictly increasing and evenly
//! spaced (or averaged onto a fixed interval), heights strictly increasing and
//! non-negative, speeds finite and non-negative, missing values refused unless
//! filled. Every error names the file, line and column. [`from_arrays`]
//! builds a record from arrays in memory with the same checks, its errors
//! naming the array and the index. [`synth`] generates a
//! synthetic season; [`default_record`] is the one committed in `data/`.

mod arrays;
mod assemble;
mod csvfmt;
mod error;
pub mod fuzz;
mod options;
mod psl;
mod read;
mod stats;
pub mod synth;
pub(crate) mod time;

pub use crate::text::{EXCERPT_CHARS, TOKEN_CHARS};
pub use arrays::{check_array_size, from_arrays};
pub use csvfmt::{parse_long_csv, parse_wide_csv};
pub use error::RecordError;
pub use options::{Format, ReadOptions, ReadReport};
pub use psl::parse_psl;
pub use read::{detect, read_bytes, read_file, read_long_csv, read_psl, read_wide_csv};
pub use stats::{stats, RecordStats, DAY_HOURS_UTC, HIGH_SPEED_M_S, NIGHT_HOURS_UTC};
pub use time::format_iso;

use crate::grid::Grid;

/// Interval-averaged wind speeds `X_k(h_i)` on a grid of times and gate heights.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Start time of each interval, seconds since 1970-01-01 UTC (or since the
    /// file's own origin when it gives plain seconds). Strictly increasing.
    pub times_s: Vec<f64>,
    /// Gate heights above ground (m), strictly increasing.
    pub heights_m: Vec<f64>,
    /// Speeds (m/s), row-major: `speeds[k * heights_m.len() + i]`; NaN = missing.
    pub speeds: Vec<f64>,
    /// Interval length (s).
    pub interval_s: f64,
    /// Where the record came from (a path, or a description).
    pub source: String,
}

impl Record {
    /// Number of intervals `K`.
    pub fn intervals(&self) -> usize {
        self.times_s.len()
    }

    /// Number of gates in the record.
    pub fn gates(&self) -> usize {
        self.heights_m.len()
    }

    /// Speed at interval `k`, gate `i` of the record.
    pub fn speed(&self, k: usize, i: usize) -> f64 {
        self.speeds[k * self.heights_m.len() + i]
    }

    /// The speeds of interval `k`, one per record gate.
    pub fn row(&self, k: usize) -> &[f64] {
        let g = self.heights_m.len();
        &self.speeds[k * g..(k + 1) * g]
    }

    /// The record restricted to the grid's operating gates.
    pub fn operating(&self, grid: &Grid) -> Wind {
        let n = grid.len();
        let mut x = Vec::with_capacity(self.intervals() * n);
        for k in 0..self.intervals() {
            x.extend(grid.record_index().iter().map(|&i| self.speed(k, i)));
        }
        Wind { x, n }
    }
}

/// Wind speeds on the operating gates, row-major `x[k * n + i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    /// Speeds (m/s).
    pub x: Vec<f64>,
    /// Number of operating gates.
    pub n: usize,
}

impl Wind {
    /// Builds a wind matrix from rows of equal length.
    pub fn from_rows(rows: &[Vec<f64>]) -> Wind {
        let n = rows.first().map_or(0, |r| r.len());
        assert!(rows.iter().all(|r| r.len() == n), "rows of unequal length");
        Wind { x: rows.concat(), n }
    }

    /// Number of intervals.
    pub fn intervals(&self) -> usize {
        self.x.len().checked_div(self.n).unwrap_or(0)
    }

    /// Speed at interval `k`, operating gate `i`.
    #[inline]
    pub fn at(&self, k: usize, i: usize) -> f64 {
        self.x[k * self.n + i]
    }

    /// The speeds of interval `k`.
    #[inline]
    pub fn row(&self, k: usize) -> &[f64] {
        &self.x[k * self.n..(k + 1) * self.n]
    }
}

/// The text of `planner/data/default_record.csv`, the committed synthetic
/// season ([`synth::generate`] with seed 2014), embedded so that the planner
/// runs without a data file (and so that its bytes can be hashed).
pub const DEFAULT_RECORD_CSV: &str = include_str!("../../data/default_record.csv");

/// The hex SHA-256 of [`DEFAULT_RECORD_CSV`]'s bytes, computed when the
/// crate is built (what a study reports as the record's digest).
pub const DEFAULT_RECORD_SHA256: &str = include_str!(concat!(env!("OUT_DIR"), "/default_record.sha256"));

/// [`DEFAULT_RECORD_CSV`]'s numbers as the build script read them (see
/// `build.rs`): `K`, `G`, the interval, the times, the heights and the
/// speeds, little-endian `f64`s; empty when the text is not of the plain
/// shape the build script reads, and then the text is parsed at run time.
const DEFAULT_RECORD_BIN: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/default_record.bin"));

/// Where the embedded default record came from, as its `source` says.
const DEFAULT_RECORD_SOURCE: &str = "embedded default record (synthetic, seed 2014)";

/// The embedded default record, [`DEFAULT_RECORD_CSV`] parsed: read from the
/// numbers the build script stored (no text is parsed at run time), the
/// same record bit for bit (a test compares it with the parsed text).
pub fn default_record() -> Record {
    let mut record = decode_built(DEFAULT_RECORD_BIN).unwrap_or_else(default_record_parsed);
    record.source = DEFAULT_RECORD_SOURCE.to_string();
    record
}

/// [`DEFAULT_RECORD_CSV`] parsed by the reader.
fn default_record_parsed() -> Record {
    let (record, _) =
        parse_wide_csv(DEFAULT_RECORD_CSV, std::path::Path::new("default_record.csv"), &ReadOptions::default())
            .expect("the committed default record is valid");
    record
}

/// The record of `bin` (laid out as [`DEFAULT_RECORD_BIN`]); `None` when
/// the build script stored none (or what it stored does not add up).
fn decode_built(bin: &[u8]) -> Option<Record> {
    let mut values = bin.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("chunks of 8 bytes")));
    let (k, g, interval_s) = (values.next()?, values.next()?, values.next()?);
    let (k, g) = (k as usize, g as usize);
    if bin.len() != 8 * (3 + k + g + k * g) {
        return None;
    }
    let times_s: Vec<f64> = values.by_ref().take(k).collect();
    let heights_m: Vec<f64> = values.by_ref().take(g).collect();
    let speeds: Vec<f64> = values.collect();
    Some(Record { times_s, heights_m, speeds, interval_s, source: String::new() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field of two records, floats by their bits.
    fn bits(r: &Record) -> (Vec<u64>, Vec<u64>, Vec<u64>, u64, &str) {
        let b = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        (b(&r.times_s), b(&r.heights_m), b(&r.speeds), r.interval_s.to_bits(), &r.source)
    }

    #[test]
    fn the_built_default_record_is_the_parsed_text_bit_for_bit() {
        let built = decode_built(DEFAULT_RECORD_BIN).expect("the build script stores the committed record");
        let mut parsed = default_record_parsed();
        parsed.source = String::new();
        assert_eq!(bits(&built), bits(&parsed));
        assert_eq!(built.intervals(), DEFAULT_RECORD_CSV.lines().count() - 1);
        // What callers get: the same, with its source named.
        let mut want = parsed;
        want.source = DEFAULT_RECORD_SOURCE.to_string();
        assert_eq!(bits(&default_record()), bits(&want));
    }

    #[test]
    fn a_missing_or_short_built_record_is_refused() {
        assert!(decode_built(&[]).is_none());
        assert!(decode_built(&DEFAULT_RECORD_BIN[..DEFAULT_RECORD_BIN.len() - 8]).is_none());
        assert!(decode_built(&DEFAULT_RECORD_BIN[..16]).is_none());
    }

    #[test]
    fn the_built_digest_is_the_texts() {
        assert_eq!(DEFAULT_RECORD_SHA256, crate::power::table::sha256_hex(DEFAULT_RECORD_CSV.as_bytes()));
        assert_eq!(DEFAULT_RECORD_SHA256.len(), 64);
    }
}
