//! The invariants of the record readers, as one function over bytes: called
//! by the `records` cargo-fuzz target (`fuzz/`), by the replay of its corpus
//! and by the seeded fuzz tests of the normal suite, so all three check the
//! same thing. A violated invariant panics, which is what a fuzzer reports.

use super::{read_bytes, ReadOptions, ReadReport, Record, RecordError};
use crate::limits::{MAX_ALTITUDE_M, MAX_INTERVALS, MAX_RECORD_VALUES, MAX_SPEED_M_S};
use crate::{Grid, Params};

/// Read options derived from the first byte, so that a fuzzer explores
/// them with the content: bit 0 fills, bits 1-2 choose no resampling,
/// 1800 s, 600 s or 1 s.
pub fn options_from(data: &[u8]) -> ReadOptions {
    let b = data.first().copied().unwrap_or(0);
    let resample_s = [None, Some(1800.0), Some(600.0), Some(1.0)][usize::from((b >> 1) & 3)];
    ReadOptions { resample_s, fill: b & 1 == 1 }
}

/// [`check_read_with`] with [`options_from`] the bytes.
pub fn check_read(data: &[u8]) -> Result<(Record, ReadReport), RecordError> {
    check_read_with(data, &options_from(data))
}

/// Reads `data` with [`read_bytes`] and checks what comes out, panicking on
/// a violated invariant:
///
/// - a record has finite, strictly increasing times and heights (heights in
///   `[0, MAX_ALTITUDE_M]`), every speed present and in `[0, MAX_SPEED_M_S]`,
///   a positive finite interval, at most `MAX_INTERVALS` intervals and
///   `MAX_RECORD_VALUES` values, fill counts that add up; it survives a
///   wide-CSV round trip, and the default operating grid builds or is
///   refused with an error;
/// - an error has a message of bounded length (excerpts, not whole fields)
///   and any line or column it names is 1-based.
pub fn check_read_with(data: &[u8], opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let result = read_bytes("fuzz", data, opts);
    match &result {
        Ok((r, rep)) => check_record(r, rep),
        Err(e) => check_error(e),
    }
    result
}

fn check_record(r: &Record, rep: &ReadReport) {
    let (k, g) = (r.intervals(), r.gates());
    assert!(k >= 1 && g >= 1, "empty record accepted");
    assert!(k <= MAX_INTERVALS && k * g <= MAX_RECORD_VALUES, "{k} x {g} beyond the limits");
    assert_eq!(r.speeds.len(), k * g);
    assert!(r.times_s.iter().all(|t| t.is_finite()), "non-finite time");
    assert!(r.times_s.windows(2).all(|w| w[0] < w[1]), "times not increasing");
    assert!(r.heights_m.iter().all(|h| (0.0..=MAX_ALTITUDE_M).contains(h)), "height out of range");
    assert!(r.heights_m.windows(2).all(|w| w[0] < w[1]), "heights not increasing");
    assert!(r.speeds.iter().all(|v| (0.0..=MAX_SPEED_M_S).contains(v)), "speed missing or out of range");
    assert!(r.interval_s.is_finite() && r.interval_s > 0.0, "interval {}", r.interval_s);
    assert_eq!(rep.filled_per_gate.len(), g);
    assert_eq!(rep.filled_per_gate.iter().sum::<usize>(), rep.filled);
    assert!(rep.resampled_from.is_none_or(f64::is_finite), "resampled from {:?}", rep.resampled_from);
    if k >= 2 {
        let text = r.to_wide_csv();
        let (back, _) = read_bytes("round trip", text.as_bytes(), &ReadOptions::default())
            .unwrap_or_else(|e| panic!("the written record does not read back: {e}"));
        assert_eq!((&back.times_s, &back.heights_m, &back.speeds), (&r.times_s, &r.heights_m, &r.speeds));
    }
    if let Ok(grid) = Grid::new(&r.heights_m, &Params::default()) {
        let wind = r.operating(&grid);
        assert_eq!(wind.intervals(), k);
    }
}

fn check_error(e: &RecordError) {
    let msg = e.to_string();
    assert!(!msg.is_empty());
    // An excerpt is at most 40 characters; paths and reasons are short.
    assert!(msg.chars().count() < 600, "message of {} characters: {msg:.200}", msg.chars().count());
    let at = match *e {
        RecordError::UnknownFormat { line, column, .. }
        | RecordError::BadHeader { line, column, .. }
        | RecordError::Ragged { line, column, .. }
        | RecordError::BadValue { line, column, .. }
        | RecordError::NotIncreasing { line, column, .. }
        | RecordError::Duplicate { line, column, .. }
        | RecordError::UnevenSpacing { line, column, .. }
        | RecordError::BadRecord { line, column, .. }
        | RecordError::Encoding { line, column, .. } => Some((line, column)),
        _ => None,
    };
    if let Some((line, column)) = at {
        assert!(line >= 1 && column >= 1, "{msg}");
        assert!(msg.contains(&format!(":{line}:{column}: ")), "{msg}");
    }
}
