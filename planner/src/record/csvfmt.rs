//! The two CSV layouts, and the wide CSV writer.
//!
//! - wide: header `time,<h1>,<h2>,...` (gate heights in m, strictly
//!   increasing), one row per time in strictly increasing order;
//! - long: header `time,height_m,speed_m_s`, one row per value, in any order;
//!   the record is the grid of all times x all heights, and a combination with
//!   no row is missing.
//!
//! `time` is ISO 8601 UTC (`2014-07-01T00:00:00Z`; the `Z` may be left out and
//! a space may replace the `T`) or plain seconds, one kind per file. Speeds are
//! m/s; an empty field or `NaN` is missing. Fields are trimmed, lines starting
//! with `#` are comments and blank lines are skipped.

use super::assemble::{bad_value, finish, parse_height, parse_speed, push_sample, time_in_range, Sample};
use super::error::RecordError;
use super::options::{Format, ReadOptions, ReadReport};
use super::time::{format_iso, looks_like_epoch, parse_time};
use super::Record;
use crate::text::{excerpt, token, Rows};
use std::fmt::Write as _;
use std::path::Path;

/// Parses a wide CSV; `path` names the text in messages and the record.
pub fn parse_wide_csv(text: &str, path: &Path, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let mut rows = Rows::new(text);
    let (header_line, header) = rows.next_row().ok_or(RecordError::Empty { path: path.into(), reason: "no header" })?;
    expect_time_column(path, header_line, &header)?;
    let mut heights = Vec::with_capacity(header.len() - 1);
    for (c, text) in header.iter().enumerate().skip(1) {
        let h = parse_height(path, text, header_line, c + 1).map_err(|_| RecordError::BadHeader {
            path: path.into(),
            line: header_line,
            column: c + 1,
            text: excerpt(text),
            reason: "expected a gate height in m (a number within [0, 20000], limits::MAX_ALTITUDE_M)".into(),
        })?;
        if heights.last().is_some_and(|&last| h <= last) {
            return Err(RecordError::NotIncreasing {
                path: path.into(),
                line: header_line,
                column: c + 1,
                text: excerpt(text),
                what: "height",
                previous_line: header_line,
            });
        }
        heights.push(h);
    }
    if heights.is_empty() {
        return Err(RecordError::BadHeader {
            path: path.into(),
            line: header_line,
            column: 2,
            text: String::new(),
            reason: "expected at least one gate height after `time`".into(),
        });
    }
    let mut samples = Vec::new();
    let mut times = TimeColumn::default();
    let mut previous: Option<(f64, usize)> = None;
    while let Some((line, row)) = rows.next_row() {
        check_width(path, line, &row, header.len())?;
        let t = times.parse(path, row[0], line)?;
        if let Some((_, previous_line)) = previous.filter(|&(p, _)| t <= p) {
            return Err(RecordError::NotIncreasing {
                path: path.into(),
                line,
                column: 1,
                text: excerpt(row[0]),
                what: "time",
                previous_line,
            });
        }
        previous = Some((t, line));
        for (i, &h) in heights.iter().enumerate() {
            let v = parse_speed(path, row[i + 1], line, i + 2)?;
            push_sample(path, &mut samples, Sample { t, t_at: (line, 1), h, v, at: (line, i + 2) })?;
        }
    }
    finish(path, samples, Format::WideCsv, opts)
}

/// Parses a long CSV; `path` names the text in messages and the record.
pub fn parse_long_csv(text: &str, path: &Path, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let mut rows = Rows::new(text);
    let (header_line, header) = rows.next_row().ok_or(RecordError::Empty { path: path.into(), reason: "no header" })?;
    expect_time_column(path, header_line, &header)?;
    for (c, want) in ["height_m", "speed_m_s"].iter().enumerate() {
        let got = header.get(c + 1).copied().unwrap_or("");
        if !got.eq_ignore_ascii_case(want) {
            return Err(RecordError::BadHeader {
                path: path.into(),
                line: header_line,
                column: c + 2,
                text: excerpt(got),
                reason: format!("expected `{want}` (header `time,height_m,speed_m_s`)"),
            });
        }
    }
    check_width(path, header_line, &header, 3)?;
    let mut samples = Vec::new();
    let mut times = TimeColumn::default();
    while let Some((line, row)) = rows.next_row() {
        check_width(path, line, &row, 3)?;
        let t = times.parse(path, row[0], line)?;
        let h = parse_height(path, row[1], line, 2)?;
        let v = parse_speed(path, row[2], line, 3)?;
        push_sample(path, &mut samples, Sample { t, t_at: (line, 1), h, v, at: (line, 3) })?;
    }
    finish(path, samples, Format::LongCsv, opts)
}

impl Record {
    /// The record as a wide CSV: header `time,<h1>,...`, one row per interval,
    /// times as ISO 8601 UTC when they look like epoch seconds (whole seconds
    /// after 1971) and as plain seconds otherwise, missing values empty. Every
    /// number is written in the shortest form that reads back to the same
    /// `f64`, so reading the text gives back this record.
    pub fn to_wide_csv(&self) -> String {
        let iso = looks_like_epoch(&self.times_s);
        let mut out = String::with_capacity(self.speeds.len() * 6 + self.intervals() * 22);
        out.push_str("time");
        for h in &self.heights_m {
            let _ = write!(out, ",{h}");
        }
        out.push('\n');
        for k in 0..self.intervals() {
            let t = self.times_s[k];
            if iso {
                out.push_str(&format_iso(t));
            } else {
                let _ = write!(out, "{t}");
            }
            for v in self.row(k) {
                out.push(',');
                if !v.is_nan() {
                    let _ = write!(out, "{v}");
                }
            }
            out.push('\n');
        }
        out
    }

    /// The record as a long CSV (`time,height_m,speed_m_s`, one row per
    /// present value; missing values are left out, which the long reader
    /// reads back as missing).
    pub fn to_long_csv(&self) -> String {
        let iso = looks_like_epoch(&self.times_s);
        let mut out = String::from("time,height_m,speed_m_s\n");
        for k in 0..self.intervals() {
            let t = if iso { format_iso(self.times_s[k]) } else { self.times_s[k].to_string() };
            for (h, v) in self.heights_m.iter().zip(self.row(k)).filter(|(_, v)| !v.is_nan()) {
                let _ = writeln!(out, "{t},{h},{v}");
            }
        }
        out
    }

    /// Writes [`Record::to_wide_csv`] to a file.
    pub fn write_wide_csv(&self, path: impl AsRef<Path>) -> Result<(), RecordError> {
        let path = path.as_ref();
        std::fs::write(path, self.to_wide_csv()).map_err(|source| RecordError::Io { path: path.into(), source })
    }
}

/// The time column's values, all ISO 8601 or all plain seconds, so that a
/// stray number in an ISO file is not taken for a time near 1970.
#[derive(Default)]
struct TimeColumn {
    numeric: Option<bool>,
}

impl TimeColumn {
    fn parse(&mut self, path: &Path, text: &str, line: usize) -> Result<f64, RecordError> {
        let numeric = text.parse::<f64>().is_ok();
        let t = parse_time(text).filter(|_| self.numeric != Some(!numeric));
        if t.is_some_and(|t| !time_in_range(t)) {
            return Err(bad_value(path, text, line, 1, "a time within 1e12 s of 1970 (limits::MAX_ABS_TIME_S)"));
        }
        let expected = match self.numeric {
            None => "an ISO 8601 UTC time (2014-07-01T00:00:00Z) or plain seconds",
            Some(true) => "plain seconds, like the first row",
            Some(false) => "an ISO 8601 UTC time, like the first row",
        };
        let t = t.ok_or_else(|| bad_value(path, text, line, 1, expected))?;
        self.numeric = Some(numeric);
        Ok(t)
    }
}

fn expect_time_column(path: &Path, line: usize, header: &[&str]) -> Result<(), RecordError> {
    let first = header.first().copied().unwrap_or("");
    if first.eq_ignore_ascii_case("time") {
        return Ok(());
    }
    Err(RecordError::BadHeader {
        path: path.into(),
        line,
        column: 1,
        text: token(first),
        reason: "expected `time` as the first column".into(),
    })
}

fn check_width(path: &Path, line: usize, row: &[&str], expected: usize) -> Result<(), RecordError> {
    let found = row.len();
    if found == expected {
        return Ok(());
    }
    Err(RecordError::Ragged { path: path.into(), line, column: found.min(expected) + 1, expected, found })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wide(text: &str) -> Result<(Record, ReadReport), RecordError> {
        parse_wide_csv(text, Path::new("w.csv"), &ReadOptions::default())
    }

    fn long(text: &str) -> Result<(Record, ReadReport), RecordError> {
        parse_long_csv(text, Path::new("l.csv"), &ReadOptions::default())
    }

    fn err_at(e: &RecordError) -> (usize, usize) {
        match *e {
            RecordError::BadHeader { line, column, .. }
            | RecordError::Ragged { line, column, .. }
            | RecordError::BadValue { line, column, .. }
            | RecordError::NotIncreasing { line, column, .. }
            | RecordError::Duplicate { line, column, .. }
            | RecordError::UnevenSpacing { line, column, .. } => (line, column),
            _ => panic!("no location: {e}"),
        }
    }

    #[test]
    fn wide_iso_and_seconds() {
        let (r, rep) = wide("time,150,200\n0,1.5,2\n1800,2,3\n").unwrap();
        assert_eq!(r.times_s, [0.0, 1800.0]);
        assert_eq!(r.heights_m, [150.0, 200.0]);
        assert_eq!(r.speeds, [1.5, 2.0, 2.0, 3.0]);
        assert_eq!((r.interval_s, rep.format), (1800.0, Format::WideCsv));
        let (r, _) =
            wide("# note\ntime, 150, 200\r\n\r\n2014-07-01T00:00:00Z,1,2\r\n2014-07-01 00:30:00,3,4\r\n").unwrap();
        assert_eq!(r.times_s, [1_404_172_800.0, 1_404_174_600.0]);
    }

    #[test]
    fn wide_missing_names_cell() {
        let e = wide("time,150,200\n0,1,2\n1800,,3\n3600,NaN,4\n").unwrap_err();
        assert!(matches!(e, RecordError::Missing { count: 2, first_line: Some(3), first_column: Some(2), .. }), "{e}");
        assert!(e.to_string().contains("line 3, column 2"), "{e}");
    }

    #[test]
    fn wide_errors_name_line_and_column() {
        let cases: &[(&str, (usize, usize))] = &[
            ("tim,150\n0,1\n", (1, 1)),
            ("time,150,x\n0,1,2\n", (1, 3)),
            ("time,150,-5\n0,1,2\n", (1, 3)),
            ("time,200,150\n0,1,2\n", (1, 3)),
            ("time,150,200\n0,1,2\n1800,1\n", (3, 3)),
            ("time,150,200\n0,1,2\n1800,1,2,3\n", (3, 4)),
            ("time,150,200\n0,1,2\n1800,1,-2\n", (3, 3)),
            ("time,150,200\n0,1,2\n1800,1,inf\n", (3, 3)),
            ("time,150,200\n0,1,2\n\n1800,abc,2\n", (4, 2)),
            ("time,150,200\n0,1,2\n0,1,2\n", (3, 1)),
            ("time,150,200\n0,1,2\nyesterday,1,2\n", (3, 1)),
            ("time,150,200\n0,1,2\n2014-07-01T00:00:00Z,1,2\n", (3, 1)),
            ("time,150,200\n0,1,2\n1800,1,2\n4000,1,2\n", (4, 1)),
        ];
        for (text, at) in cases {
            let e = wide(text).unwrap_err();
            assert_eq!(err_at(&e), *at, "{text:?}: {e}");
            assert!(e.to_string().starts_with(&format!("w.csv:{}:{}: ", at.0, at.1)), "{e}");
        }
        assert!(matches!(wide("time\n0\n").unwrap_err(), RecordError::BadHeader { column: 2, .. }));
        assert!(matches!(wide("time,150\n").unwrap_err(), RecordError::Empty { .. }));
    }

    #[test]
    fn long_any_order_and_absent_combos() {
        let text = "time,height_m,speed_m_s\n1800,200,4\n0,150,1\n1800,150,3\n0,200,2\n";
        let (r, rep) = long(text).unwrap();
        assert_eq!(r.speeds, [1.0, 2.0, 3.0, 4.0]);
        assert_eq!(rep.format, Format::LongCsv);
        let e = long("time,height_m,speed_m_s\n0,150,1\n1800,150,3\n0,200,2\n").unwrap_err();
        assert!(matches!(e, RecordError::Missing { count: 1, first_line: None, first_column: None, .. }), "{e}");
        assert!(e.to_string().contains("absent from the file"), "{e}");
        let (r, rep) =
            parse_long_csv("time,height_m,speed_m_s\n0,150,1\n1800,150,3\n0,200,2\n", Path::new("l"), &fill()).unwrap();
        // No later time at 200 m to interpolate to: extended from 150 m.
        assert_eq!((r.speeds.as_slice(), rep.filled), ([1.0, 2.0, 3.0, 3.0].as_slice(), 1));
    }

    fn fill() -> ReadOptions {
        ReadOptions { resample_s: None, fill: true }
    }

    #[test]
    fn long_errors_name_line_and_column() {
        let cases: &[(&str, (usize, usize))] = &[
            ("time,height,speed_m_s\n", (1, 2)),
            ("time,height_m,speed\n", (1, 3)),
            ("time,height_m,speed_m_s,x\n", (1, 4)),
            ("time,height_m,speed_m_s\n0,150\n", (2, 3)),
            ("time,height_m,speed_m_s\n0,-1,2\n", (2, 2)),
            ("time,height_m,speed_m_s\n0,150,-2\n", (2, 3)),
            ("time,height_m,speed_m_s\n0,150,2\nnow,150,2\n", (3, 1)),
            ("time,height_m,speed_m_s\n0,150,2\n1800,150,2\n0,150,3\n", (4, 3)),
            ("time,height_m,speed_m_s\n0,150,2\n1800,150,2\n3000,150,3\n", (4, 1)),
        ];
        for (text, at) in cases {
            let e = long(text).unwrap_err();
            assert_eq!(err_at(&e), *at, "{text:?}: {e}");
        }
    }

    #[test]
    fn writer_round_trip_and_forms() {
        let r = Record {
            times_s: vec![1_404_172_800.0, 1_404_174_600.0],
            heights_m: vec![150.0, 212.5],
            speeds: vec![1.25, f64::NAN, 0.1, 17.0],
            interval_s: 1800.0,
            source: "x".into(),
        };
        let text = r.to_wide_csv();
        assert_eq!(text, "time,150,212.5\n2014-07-01T00:00:00Z,1.25,\n2014-07-01T00:30:00Z,0.1,17\n");
        let (back, rep) = parse_wide_csv(&text, Path::new("x"), &fill()).unwrap();
        assert_eq!(rep.filled, 1);
        assert_eq!(back.times_s, r.times_s);
        let long_text = r.to_long_csv();
        assert_eq!(long_text.lines().count(), 4);
        let (from_long, _) = parse_long_csv(&long_text, Path::new("x"), &fill()).unwrap();
        assert_eq!(from_long, back);
        let plain = Record { times_s: vec![0.0, 0.5], ..r };
        assert!(plain.to_wide_csv().contains("\n0.5,0.1,17\n"));
    }
}
