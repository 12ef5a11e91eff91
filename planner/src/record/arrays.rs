//! Records from arrays in memory (the Python package's `Record.from_arrays`):
//! the same checks as a read file, without going through text. The sizes
//! are checked first, from the array lengths, before anything is copied;
//! then every value in one pass, each error naming the array and the index;
//! then the spacing, resampling and missing values as for a file.

use super::assemble::{check_resample, check_size, finish_table, first_uneven, time_in_range, Table};
use super::error::RecordError;
use super::options::{Format, ReadOptions, ReadReport};
use super::Record;

use crate::limits::{MAX_ALTITUDE_M, MAX_SPEED_M_S};
use crate::num::Num;
use std::path::Path;

/// Refuses arrays of `rows x gates` values beyond `MAX_INTERVALS` or
/// `MAX_RECORD_VALUES`, as [`from_arrays`] does first: for a caller that
/// checks the sizes before it copies the arrays.
pub fn check_array_size(source: &str, rows: usize, gates: usize) -> Result<(), RecordError> {
    check_size(Path::new(source), rows as f64, gates, "intervals")
}

/// Builds a record from interval start times (s), gate heights (m) and the
/// speeds (m/s, NaN = missing) row by row (`times.len() x heights_m.len()`),
/// checked as a file is: sizes within `MAX_INTERVALS` and
/// `MAX_RECORD_VALUES`, heights within `[0, MAX_ALTITUDE_M]` and strictly
/// increasing, times finite within `MAX_ABS_TIME_S`, strictly increasing
/// and evenly spaced (unless resampled), speeds within `[0, MAX_SPEED_M_S]`,
/// missing values refused unless filled. `source` names the arrays in
/// messages and in the record.
pub fn from_arrays(
    source: &str,
    times: &[f64],
    heights_m: &[f64],
    speeds: &[f64],
    opts: &ReadOptions,
) -> Result<(Record, ReadReport), RecordError> {
    let path = Path::new(source);
    let (rows, gates) = (times.len(), heights_m.len());
    check_array_size(source, rows, gates)?;
    if speeds.len() != rows * gates {
        return Err(RecordError::BadOption {
            name: "speeds",
            value: speeds.len() as f64,
            reason: "must hold len(times) x len(gates_m) values, row by row",
        });
    }
    if gates == 0 {
        return Err(RecordError::Empty { path: path.to_path_buf(), reason: "no gate heights" });
    }
    if rows == 0 {
        return Err(RecordError::Empty { path: path.to_path_buf(), reason: "no times" });
    }
    check_resample(opts)?;
    let bad = |array, index: String, value, expected: String| RecordError::BadArray {
        path: path.to_path_buf(),
        array,
        index,
        value,
        expected,
    };
    for (i, &h) in heights_m.iter().enumerate() {
        if !(0.0..=MAX_ALTITUDE_M).contains(&h) {
            let expected = "a height (m) within [0, 20000] (limits::MAX_ALTITUDE_M)".to_string();
            return Err(bad("gates_m", i.to_string(), h, expected));
        }
        if i > 0 && h <= heights_m[i - 1] {
            let expected =
                format!("above gates_m[{}] = {} (heights strictly increasing)", i - 1, Num(heights_m[i - 1]));
            return Err(bad("gates_m", i.to_string(), h, expected));
        }
    }
    for (k, &t) in times.iter().enumerate() {
        if !(t.is_finite() && time_in_range(t)) {
            let expected = "a finite time (s) within +-1e12 (limits::MAX_ABS_TIME_S)".to_string();
            return Err(bad("times", k.to_string(), t, expected));
        }
        if k > 0 && t <= times[k - 1] {
            let expected = format!("after times[{}] = {} (times strictly increasing)", k - 1, Num(times[k - 1]));
            return Err(bad("times", k.to_string(), t, expected));
        }
    }
    if let Some((k, v)) = speeds.iter().enumerate().find(|(_, v)| !(v.is_nan() || (0.0..=MAX_SPEED_M_S).contains(*v))) {
        let expected = "a speed (m/s) within [0, 120] (limits::MAX_SPEED_M_S), or NaN for missing".to_string();
        return Err(bad("speeds", format!("{}, {}", k / gates, k % gates), *v, expected));
    }
    if opts.resample_s.is_none() {
        if let Some((k, interval, found)) = first_uneven(times) {
            let expected = format!(
                "{} s after times[{}], but the record's interval is {} s; average onto a fixed interval \
                 with the resample option",
                Num(found),
                k - 1,
                Num(interval)
            );
            return Err(bad("times", k.to_string(), times[k], expected));
        }
    }
    let table = Table {
        times: times.to_vec(),
        time_at: vec![(0, 0); rows],
        heights: heights_m.iter().map(|h| h + 0.0).collect(),
        // `+ 0.0` reads -0 as 0, as the readers do.
        speeds: speeds.iter().map(|v| v + 0.0).collect(),
        cell_at: vec![None; rows * gates],
    };
    finish_table(path, table, Format::Arrays, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(times: &[f64], heights: &[f64], speeds: &[f64]) -> Result<Record, RecordError> {
        from_arrays("arrays", times, heights, speeds, &ReadOptions::default()).map(|(r, _)| r)
    }

    #[test]
    fn equals_the_wide_csv_of_the_same_values() {
        let text = "time,150,200\n0,1.5,-0\n1800,2,3.25\n3600,4,5\n";
        let (csv, _) = super::super::parse_wide_csv(text, Path::new("arrays"), &ReadOptions::default()).unwrap();
        let arrays = read(&[0.0, 1800.0, 3600.0], &[150.0, 200.0], &[1.5, -0.0, 2.0, 3.25, 4.0, 5.0]).unwrap();
        assert_eq!(arrays, csv);
        assert!(arrays.speeds[1].is_sign_positive(), "-0 is read as 0");
    }

    #[test]
    fn errors_name_the_array_and_index() {
        /// Times, heights, speeds and the message's start.
        type Case<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a str);
        let cases: [Case; 10] = [
            (&[0.0, 1800.0], &[150.0, 150.0], &[1.0; 4], "arrays: gates_m[1] = 150: above gates_m[0] = 150"),
            (&[0.0, 1800.0], &[-1.0, 150.0], &[1.0; 4], "arrays: gates_m[0] = -1: a height (m) within [0, 20000]"),
            (&[0.0, 0.0], &[150.0], &[1.0; 2], "arrays: times[1] = 0: after times[0] = 0"),
            (&[0.0, f64::INFINITY], &[150.0], &[1.0; 2], "arrays: times[1] = inf: a finite time"),
            (&[0.0, 1800.0], &[150.0, 200.0], &[1.0, 1.0, 1.0, 121.0], "arrays: speeds[1, 1] = 121: a speed (m/s)"),
            (&[0.0, 1800.0, 3000.0], &[150.0], &[1.0; 3], "arrays: times[2] = 3000: 1200 s after times[1]"),
            // Numbers of any size in the fewest digits (planner::num), never 301 of them.
            (&[0.0, 1e300], &[150.0], &[1.0; 2], "arrays: times[1] = 1e300: a finite time"),
            (&[1e11, 1e11], &[150.0], &[1.0; 2], "arrays: times[1] = 1e11: after times[0] = 1e11"),
            (&[0.0, 1800.0], &[-1e308, 150.0], &[1.0; 4], "arrays: gates_m[0] = -1e308: a height (m)"),
            (&[0.0, 1.5e-7, 3e-7 + 1e-6], &[150.0], &[1.0, 1e300, 1.0], "arrays: speeds[1, 0] = 1e300: a speed"),
        ];
        for (t, h, s, want) in cases {
            let e = read(t, h, s).unwrap_err().to_string();
            assert!(e.starts_with(want), "{e}");
        }
    }

    #[test]
    fn sizes_are_checked_from_the_lengths_first() {
        // Four gates of a million and one rows: refused before any value is looked at.
        let rows = crate::limits::MAX_INTERVALS + 1;
        let times = vec![f64::NAN; rows];
        let e = read(&times, &[150.0], &[]).unwrap_err();
        assert!(matches!(e, RecordError::TooLarge { limit_name: "MAX_INTERVALS", .. }), "{e}");
        let e = read(&[0.0, 1.0], &vec![1.0; 2_000_001], &[]).unwrap_err();
        assert!(matches!(e, RecordError::TooLarge { limit_name: "MAX_RECORD_VALUES", .. }), "{e}");
    }
}
