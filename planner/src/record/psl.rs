//! NOAA PSL 915-MHz wind profiler consensus files (`.NNw`).
//!
//! A file is a sequence of records separated by `$` lines (CRLF or LF). One
//! record: site line; `WINDS rev` line; latitude, longitude, elevation;
//! `yy mm dd HH MM SS offset`; consensus averaging time (min), number of beams,
//! number of range gates `n`; beam and radar settings lines; the column header
//! `HT SPD DIR ...`; then `n` gate rows (height km above ground, speed m/s,
//! direction, ...). `999999` is missing. Only height and speed are read; the
//! columns are found by their header names.
//!
//! Times: `yy` < 70 is 20yy, else 19yy; the stated time minus the offset
//! (minutes) is taken as UTC (PSL files carry offset 0, so the time is read as
//! stated). The time stamps a record as given; no shift to the centre of the
//! averaging window.
//!
//! Modes: profilers alternate low- and high-range modes with different gate
//! heights, and write the records of one consensus period with the same time.
//! The reader keeps every gate of every mode: records sharing a time merge
//! into one row on the union of all gate heights (km -> m, rounded to the
//! millimetre so equal heights compare equal). A record whose time is shared
//! by no other mode leaves the other mode's gates missing in its row, for
//! `fill` or resampling to deal with; real consensus times are not evenly
//! spaced either (15:00:01, 15:15:49, ...), so such files are read with
//! `ReadOptions::resample_s`. Keeping the union rather than choosing a mode
//! drops nothing and lets the operating grid choose the gates within bounds.

use super::assemble::{finish, parse_speed, push_sample, time_in_range, Sample};
use super::error::RecordError;
use super::options::{Format, ReadOptions, ReadReport};
use super::Record;
use crate::limits::{MAX_ALTITUDE_M, MAX_UTC_OFFSET_MIN};
use crate::text::excerpt;
use chrono::NaiveDate;
use std::path::Path;

/// The missing-value marker.
const MISSING: &str = "999999";

/// Parses a PSL profiler file; `path` names the text in messages and the record.
pub fn parse_psl(text: &str, path: &Path, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = Lines { all: text.split('\n').map(|l| l.trim_end_matches('\r')).collect(), pos: 0, path };
    let mut samples = Vec::new();
    let mut previous: Option<(f64, usize)> = None;
    while lines.skip_separators() {
        let (t, t_line) = read_record(&mut lines, &mut samples)?;
        if let Some((_, previous_line)) = previous.filter(|&(p, _)| t < p) {
            return Err(RecordError::NotIncreasing {
                path: path.into(),
                line: t_line,
                column: 1,
                text: excerpt(lines.all[t_line - 1].trim()),
                what: "time",
                previous_line,
            });
        }
        previous = Some((t, t_line));
    }
    finish(path, samples, Format::Psl, opts)
}

/// Reads one record at the cursor; returns its time and the line of the time.
fn read_record(lines: &mut Lines, samples: &mut Vec<Sample>) -> Result<(f64, usize), RecordError> {
    lines.next("a site line")?;
    let (n, f) = lines.next("the `WINDS rev` line")?;
    if f.first() != Some(&"WINDS") {
        return Err(lines.bad(n, 1, &f, "expected the data type line `WINDS rev ...`; only wind records are read"));
    }
    let (n, f) = lines.next("latitude, longitude and elevation")?;
    lines.numbers::<f64>(n, &f, 3, "latitude, longitude (degrees) and elevation (m)")?;
    let (t_line, f) = lines.next("the time line `yy mm dd HH MM SS offset`")?;
    let v = lines.numbers::<i64>(t_line, &f, 7, "the time line `yy mm dd HH MM SS offset` (integers)")?;
    let year = match v[0] {
        0..70 => 2000 + v[0],
        70..100 => 1900 + v[0],
        1000..=9999 => v[0],
        _ => return Err(lines.bad(t_line, 1, &f, "expected a two-digit year (or a year 1000-9999)")),
    };
    if v[6].unsigned_abs() > MAX_UTC_OFFSET_MIN.unsigned_abs() {
        return Err(lines.bad(t_line, 7, &f, "expected a UTC offset within 1440 minutes (limits::MAX_UTC_OFFSET_MIN)"));
    }
    let small = |x: i64| u32::try_from(x).ok();
    let t = NaiveDate::from_ymd_opt(year as i32, small(v[1]).unwrap_or(0), small(v[2]).unwrap_or(0))
        .and_then(|d| d.and_hms_opt(small(v[3])?, small(v[4])?, small(v[5])?))
        .and_then(|d| d.and_utc().timestamp().checked_sub(v[6].checked_mul(60)?))
        .map(|t| t as f64)
        .filter(|&t| time_in_range(t))
        .ok_or_else(|| lines.bad(t_line, 1, &f, "not a valid date and time"))?;
    let (n, f) = lines.next("averaging time, beams and range gates")?;
    let gates = lines.numbers::<usize>(n, &f, 3, "averaging time (min), beams and range gates (integers)")?[2];
    // Beam and radar settings lines vary between revisions: skip to the header.
    let (header_line, header) = loop {
        let (n, f) = lines.next("the column header `HT SPD DIR ...`")?;
        if f.first() == Some(&"HT") {
            break (n, f);
        }
    };
    let spd = header
        .iter()
        .position(|&c| c == "SPD")
        .ok_or_else(|| lines.bad(header_line, header.len() + 1, &header, "the column header has no `SPD` column"))?;
    let what = format!("{gates} gate rows, as the line after the time declares");
    for _ in 0..gates {
        let (n, f) = lines.next(&what)?;
        if f.len() <= spd {
            return Err(RecordError::Ragged {
                path: lines.path.into(),
                line: n,
                column: f.len() + 1,
                expected: header.len(),
                found: f.len(),
            });
        }
        let km = f[0].parse::<f64>().ok().filter(|h| (0.0..=MAX_ALTITUDE_M / 1e3).contains(h) && f[0] != MISSING);
        let km = km.ok_or_else(|| {
            lines.bad(n, 1, &f, "expected a gate height (km) within [0, 20] (limits::MAX_ALTITUDE_M)")
        })?;
        let v = if f[spd] == MISSING { f64::NAN } else { parse_speed(lines.path, f[spd], n, spd + 1)? };
        let h = (km * 1e6).round() / 1e3 + 0.0;
        push_sample(lines.path, samples, Sample { t, t_at: (t_line, 1), h, v, at: (n, spd + 1) })?;
    }
    if let Some((n, f)) = lines.peek_content() {
        return Err(lines.bad(n, 1, &f, &format!("more gate rows than the {gates} declared; expected a `$` line")));
    }
    Ok((t, t_line))
}

/// A cursor over the lines of the file (1-based numbers).
struct Lines<'a> {
    all: Vec<&'a str>,
    pos: usize,
    path: &'a Path,
}

impl<'a> Lines<'a> {
    /// Skips blank and `$` lines; false at the end of the file.
    fn skip_separators(&mut self) -> bool {
        while self.pos < self.all.len() && matches!(self.all[self.pos].trim(), "" | "$") {
            self.pos += 1;
        }
        self.pos < self.all.len()
    }

    /// The next line of the current record, split into fields.
    fn next(&mut self, what: &str) -> Result<(usize, Vec<&'a str>), RecordError> {
        match self.all.get(self.pos).map(|l| l.trim()) {
            Some(l) if !matches!(l, "" | "$") => {
                self.pos += 1;
                Ok((self.pos, l.split_whitespace().collect()))
            }
            found => {
                let (n, text) = (self.pos + 1, found.unwrap_or("end of file"));
                Err(self.bad(n, 1, &[text], &format!("the record ends early; expected {what}")))
            }
        }
    }

    /// The next line if it belongs to the current record (not blank, not `$`).
    fn peek_content(&self) -> Option<(usize, Vec<&'a str>)> {
        let l = self.all.get(self.pos)?.trim();
        (!matches!(l, "" | "$")).then(|| (self.pos + 1, l.split_whitespace().collect()))
    }

    /// The first `count` fields as numbers.
    fn numbers<T: std::str::FromStr>(
        &self,
        line: usize,
        f: &[&str],
        count: usize,
        what: &str,
    ) -> Result<Vec<T>, RecordError> {
        (0..count)
            .map(|c| {
                let text = f.get(c).copied().unwrap_or("");
                text.parse::<T>().map_err(|_| self.bad(line, c + 1, &[text], &format!("expected {what}")))
            })
            .collect()
    }

    fn bad(&self, line: usize, column: usize, fields: &[&str], reason: &str) -> RecordError {
        let text = if column <= fields.len() { excerpt(fields[column - 1]) } else { excerpt(&fields.join(" ")) };
        RecordError::BadRecord { path: self.path.into(), line, column, text, reason: reason.to_string() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One record in the layout of the real files (CRLF endings).
    fn record(time: &str, gates: &[(&str, &str)]) -> String {
        let mut s = format!(
            " TST\r\n WINDS    rev 5.1\r\n  34.66  -87.35    187\r\n  {time}   0\r\n  24  3  {}\r\n\
             00:04 (0.0) 02:05 (0.0) 02:05 (0.0)\r\n  160 160 50 50 708 708 50 50\r\n\
             20.9  20.9  0  4000 4000 49 49 708 708\r\n  38 90.0  38 74.7  308 74.7\r\n\
             HT      SPD      DIR   MET_QC\r\n",
            gates.len()
        );
        for (h, v) in gates {
            s += &format!(" {h}  {v}  307  0\r\n");
        }
        s + "$\r\n"
    }

    /// Two consensus periods, each a low-mode and a high-mode record with
    /// distinct gates. Record 1 is lines 2-14 (time on 5, header on 11, gates
    /// on 12-13, `$` on 14); record 2 lines 15-27; times on 5, 18, 31, 44.
    fn sample() -> String {
        let low = [("0.150", "2.5"), ("0.250", "3.5")];
        let high = [("0.300", "4.5"), ("0.500", "999999")];
        format!(
            "\r\n{}{}{}{}",
            record("14 07 01 00 00 00", &low),
            record("14 07 01 00 00 00", &high),
            record("14 07 01 00 30 00", &low),
            record("14 07 01 00 30 00", &[("0.300", "5.5"), ("0.500", "6.5")])
        )
    }

    fn parse(text: &str, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
        parse_psl(text, Path::new("p.15w"), opts)
    }

    #[test]
    fn merges_modes_on_union_of_heights() {
        let text = sample();
        let e = parse(&text, &ReadOptions::default()).unwrap_err();
        // The 999999 of record 2's second gate.
        assert!(matches!(e, RecordError::Missing { count: 1, first_line: Some(26), first_column: Some(2), .. }), "{e}");
        let (r, rep) = parse(&text, &ReadOptions { resample_s: None, fill: true }).unwrap();
        assert_eq!(r.heights_m, [150.0, 250.0, 300.0, 500.0]);
        assert_eq!(r.times_s, [1_404_172_800.0, 1_404_174_600.0]);
        assert_eq!(r.interval_s, 1800.0);
        // 500 m at 00:00 has no earlier time: extended from 300 m.
        assert_eq!(r.row(0), [2.5, 3.5, 4.5, 4.5]);
        assert_eq!(r.row(1), [2.5, 3.5, 5.5, 6.5]);
        assert_eq!((rep.format, rep.source_times, rep.filled), (Format::Psl, 2, 1));
    }

    #[test]
    fn lf_endings_and_utc_offset() {
        let text = sample().replace("\r\n", "\n").replace("00 00 00   0", "01 00 00   60");
        let (r, _) = parse(&text, &ReadOptions { resample_s: None, fill: true }).unwrap();
        assert_eq!(r.times_s[0], 1_404_172_800.0);
    }

    #[test]
    fn malformed_records_name_line_and_column() {
        let good = sample();
        let lines: Vec<&str> = good.split("\r\n").collect();
        let with = |n: usize, new: &str| {
            let mut l = lines.clone();
            l[n - 1] = new;
            l.join("\r\n")
        };
        let cases = [
            (with(3, " TEMPS rev 5.1"), 3, 1),
            (with(4, "  34.66  x  187"), 4, 2),
            (with(5, "  14 07 01 00 00"), 5, 6),
            (with(5, "  14 13 01 00 00 00 0"), 5, 1),
            (with(6, "  24  3"), 6, 3),
            (with(11, "  SPD HT DIR"), 14, 1),
            (with(12, " 0.150  -2.5  307  0"), 12, 2),
            (with(12, " 0.150"), 12, 2),
            (with(12, " -0.150  2.5  307  0"), 12, 1),
            (with(13, "$"), 13, 1),
            (with(14, " 0.350  2.5  307  0"), 14, 1),
            (with(44, "  14 07 01 00 20 00   0"), 44, 1),
        ];
        for (text, line, column) in cases {
            let e = parse(&text, &ReadOptions { resample_s: None, fill: true }).unwrap_err();
            let at = match e {
                RecordError::BadRecord { line, column, .. }
                | RecordError::BadValue { line, column, .. }
                | RecordError::Ragged { line, column, .. }
                | RecordError::NotIncreasing { line, column, .. } => (line, column),
                _ => panic!("{e}"),
            };
            assert_eq!(at, (line, column), "{e}");
            assert!(e.to_string().starts_with(&format!("p.15w:{line}:{column}: ")), "{e}");
        }
    }
}
