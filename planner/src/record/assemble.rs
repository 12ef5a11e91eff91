//! What every reader shares: the (time, height, speed) samples a reader parses
//! become one grid of all times x all heights; then the grid is checked (even
//! spacing, or averaged onto a fixed interval), missing values are refused or
//! filled, and the [`Record`] is built. Readers only parse and report where
//! each value came from, so that every check names the line and column.

use super::error::RecordError;
use super::options::{Format, ReadOptions, ReadReport};
use super::time::describe;
use super::Record;
use crate::limits::{MAX_ABS_TIME_S, MAX_ALTITUDE_M, MAX_INTERVALS, MAX_RECORD_VALUES, MAX_SPEED_M_S, TAU_S};
use crate::text::excerpt;
use std::path::Path;

/// Relative tolerance on even spacing, for times given as decimal seconds.
const SPACING_TOL: f64 = 1e-6;

/// One parsed value and where it came from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    /// Time (s).
    pub t: f64,
    /// Line and column of the time.
    pub t_at: (usize, usize),
    /// Height (m), already checked to be non-negative.
    pub h: f64,
    /// Speed (m/s), finite and non-negative, or NaN for missing.
    pub v: f64,
    /// Line and column of the speed.
    pub at: (usize, usize),
}

/// A grid of all times x all heights, before the interval checks.
pub(crate) struct Table {
    pub times: Vec<f64>,
    /// Where each time first appears.
    pub time_at: Vec<(usize, usize)>,
    pub heights: Vec<f64>,
    pub speeds: Vec<f64>,
    /// Where each cell's value came from; `None` when the file has none.
    pub cell_at: Vec<Option<(usize, usize)>>,
}

/// Parses a speed field: empty or `NaN` is missing; otherwise a number in
/// `[0, MAX_SPEED_M_S]` (`-0` is read as 0).
pub(crate) fn parse_speed(path: &Path, text: &str, line: usize, column: usize) -> Result<f64, RecordError> {
    if text.is_empty() || text.eq_ignore_ascii_case("nan") {
        return Ok(f64::NAN);
    }
    match text.parse::<f64>() {
        Ok(v) if (0.0..=MAX_SPEED_M_S).contains(&v) => Ok(v + 0.0),
        _ => Err(bad_value(
            path,
            text,
            line,
            column,
            "a speed (m/s) within [0, 120] (limits::MAX_SPEED_M_S), or empty/NaN for missing",
        )),
    }
}

/// Parses a height (m): within `[0, MAX_ALTITUDE_M]` (`-0` is read as 0).
pub(crate) fn parse_height(path: &Path, text: &str, line: usize, column: usize) -> Result<f64, RecordError> {
    match text.parse::<f64>() {
        Ok(h) if (0.0..=MAX_ALTITUDE_M).contains(&h) => Ok(h + 0.0),
        _ => Err(bad_value(path, text, line, column, "a height (m) within [0, 20000] (limits::MAX_ALTITUDE_M)")),
    }
}

/// Checks a parsed time against [`MAX_ABS_TIME_S`].
pub(crate) fn time_in_range(t: f64) -> bool {
    t.abs() <= MAX_ABS_TIME_S
}

/// A [`RecordError::BadValue`], quoting at most a short excerpt of `text`.
pub(crate) fn bad_value(path: &Path, text: &str, line: usize, column: usize, expected: &'static str) -> RecordError {
    RecordError::BadValue { path: path.to_path_buf(), line, column, text: excerpt(text), expected }
}

/// Pushes a sample, refusing more than [`MAX_RECORD_VALUES`] of them, so
/// that the samples of a huge file are bounded while they are read.
pub(crate) fn push_sample(path: &Path, samples: &mut Vec<Sample>, s: Sample) -> Result<(), RecordError> {
    if samples.len() >= MAX_RECORD_VALUES {
        return Err(RecordError::TooLarge {
            path: path.to_path_buf(),
            line: Some(s.at.0),
            what: "values in the file",
            value: (MAX_RECORD_VALUES + 1) as f64,
            limit: MAX_RECORD_VALUES as u64,
            limit_name: "MAX_RECORD_VALUES",
        });
    }
    samples.push(s);
    Ok(())
}

/// Refuses a record of `intervals x gates` values beyond [`MAX_INTERVALS`]
/// or [`MAX_RECORD_VALUES`], before it is allocated. The counts are floats so
/// that a count too large for `usize` is still reported.
pub(crate) fn check_size(path: &Path, intervals: f64, gates: usize, what: &'static str) -> Result<(), RecordError> {
    let too_large = |what, value, limit: usize, limit_name| RecordError::TooLarge {
        path: path.to_path_buf(),
        line: None,
        what,
        value,
        limit: limit as u64,
        limit_name,
    };
    // `(0..=max).contains` also refuses NaN.
    if !(0.0..=MAX_INTERVALS as f64).contains(&intervals) {
        return Err(too_large(what, intervals, MAX_INTERVALS, "MAX_INTERVALS"));
    }
    let values = intervals * gates as f64;
    if !(0.0..=MAX_RECORD_VALUES as f64).contains(&values) {
        let what =
            if what == "intervals" { "values (intervals x gates)" } else { "resampled values (intervals x gates)" };
        return Err(too_large(what, values, MAX_RECORD_VALUES, "MAX_RECORD_VALUES"));
    }
    Ok(())
}

/// Builds, checks and (optionally) resamples and fills the record.
pub(crate) fn finish(
    path: &Path,
    samples: Vec<Sample>,
    format: Format,
    opts: &ReadOptions,
) -> Result<(Record, ReadReport), RecordError> {
    check_resample(opts)?;
    let table = assemble(path, samples)?;
    finish_table(path, table, format, opts)
}

/// Refuses a resampling interval outside the range of tau.
pub(crate) fn check_resample(opts: &ReadOptions) -> Result<(), RecordError> {
    if let Some(r) = opts.resample_s {
        if !(r.is_finite() && (TAU_S.0..=TAU_S.1).contains(&r)) {
            return Err(RecordError::BadOption {
                name: "resample_s",
                value: r,
                reason: "must lie within [1, 604800] s, the range of tau (limits::TAU_S)",
            });
        }
    }
    Ok(())
}

/// Checks the table's spacing (or resamples it) and its missing values
/// (refused, or filled), and builds the record.
pub(crate) fn finish_table(
    path: &Path,
    table: Table,
    format: Format,
    opts: &ReadOptions,
) -> Result<(Record, ReadReport), RecordError> {
    let source_times = table.times.len();
    let (mut table, interval_s, resampled_from) = match opts.resample_s {
        Some(r) => {
            let from = median_spacing(&table.times);
            (resample(path, table, r)?, r, from)
        }
        None => {
            let interval = check_spacing(path, &table)?;
            (table, interval, None)
        }
    };
    let missing = table.speeds.iter().filter(|v| v.is_nan()).count();
    let mut filled = 0;
    let g = table.heights.len();
    let mut filled_per_gate = vec![0; g];
    if missing > 0 {
        if !opts.fill {
            let first = table.speeds.iter().position(|v| v.is_nan()).unwrap_or(0);
            let at = table.cell_at[first];
            return Err(RecordError::Missing {
                path: path.to_path_buf(),
                count: missing,
                first_line: at.map(|a| a.0),
                first_column: at.map(|a| a.1),
                first_time: describe(table.times[first / g]),
                first_height_m: table.heights[first % g],
            });
        }
        if missing == table.speeds.len() {
            return Err(RecordError::Empty {
                path: path.to_path_buf(),
                reason: "every value is missing; nothing to fill from",
            });
        }
        for (c, v) in table.speeds.iter().enumerate() {
            if v.is_nan() {
                filled_per_gate[c % g] += 1;
            }
        }
        filled = fill(&table.heights, &mut table.speeds);
    }
    let record = Record {
        times_s: table.times,
        heights_m: table.heights,
        speeds: table.speeds,
        interval_s,
        source: path.display().to_string(),
    };
    Ok((record, ReadReport { format, source_times, filled, filled_per_gate, resampled_from }))
}

/// Places the samples on the grid of all their times x all their heights.
fn assemble(path: &Path, mut samples: Vec<Sample>) -> Result<Table, RecordError> {
    if samples.is_empty() {
        return Err(RecordError::Empty { path: path.to_path_buf(), reason: "no data rows" });
    }
    // Stable sort: among equal (time, height) the file's first value leads,
    // so a duplicate is reported at its later line.
    samples.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.h.total_cmp(&b.h)));
    let mut heights: Vec<f64> = samples.iter().map(|s| s.h).collect();
    heights.sort_by(f64::total_cmp);
    heights.dedup();
    let g = heights.len();
    let distinct_times = 1 + samples.windows(2).filter(|w| w[0].t != w[1].t).count();
    check_size(path, distinct_times as f64, g, "intervals")?;
    let mut table = Table { times: Vec::new(), time_at: Vec::new(), heights, speeds: Vec::new(), cell_at: Vec::new() };
    let mut prev: Option<&Sample> = None;
    for (n, s) in samples.iter().enumerate() {
        if !matches!(prev, Some(p) if p.t == s.t) {
            table.times.push(s.t);
            // The earliest line that gives this time, whatever its height (the
            // run of equal times is contiguous after the sort).
            let run = samples[n..].iter().take_while(|o| o.t == s.t);
            table.time_at.push(run.map(|o| o.t_at).min().unwrap_or(s.t_at));
            table.speeds.resize(table.speeds.len() + g, f64::NAN);
            table.cell_at.resize(table.cell_at.len() + g, None);
        } else if let Some(p) = prev.filter(|p| p.h == s.h) {
            return Err(RecordError::Duplicate {
                path: path.to_path_buf(),
                line: s.at.0,
                column: s.at.1,
                time: describe(s.t),
                height_m: s.h,
                first_line: p.at.0,
            });
        }
        let i = table.heights.partition_point(|&h| h < s.h);
        let cell = (table.times.len() - 1) * g + i;
        table.speeds[cell] = s.v;
        table.cell_at[cell] = Some(s.at);
        prev = Some(s);
    }
    Ok(table)
}

/// The first time `k` whose spacing from time `k - 1` differs from the
/// interval set by the first two times: `(k, interval, spacing found)`.
pub(crate) fn first_uneven(t: &[f64]) -> Option<(usize, f64, f64)> {
    let interval = t.get(1).zip(t.first()).map(|(b, a)| b - a)?;
    (2..t.len()).map(|k| (k, interval, t[k] - t[k - 1])).find(|&(_, i, found)| (found - i).abs() > SPACING_TOL * i)
}

/// The interval set by the first two times; every later spacing must match.
fn check_spacing(path: &Path, table: &Table) -> Result<f64, RecordError> {
    let t = &table.times;
    if t.len() < 2 {
        return Err(RecordError::NoInterval { path: path.to_path_buf() });
    }
    let interval = t[1] - t[0];
    if let Some((k, _, found)) = first_uneven(t) {
        let (line, column) = table.time_at[k];
        return Err(RecordError::UnevenSpacing {
            path: path.to_path_buf(),
            line,
            column,
            text: describe(t[k]),
            expected_s: interval,
            found_s: found,
        });
    }
    Ok(interval)
}

/// The median spacing of the times; `None` for a single time.
fn median_spacing(times: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// Averages onto intervals `[j r, (j + 1) r)` (aligned to the time origin, so
/// 15:00:01 and 15:15:49 both fall in the 15:00 interval of 30 min). Missing
/// values are left out of the averages; an interval with no value at a gate
/// stays missing, as does an interval with no source time at all.
///
/// The number of intervals is computed in `f64` and checked against the
/// limits before anything is allocated; with `|t| <= MAX_ABS_TIME_S` and
/// `r >= 1 s` every bin index is an exact integer in `f64`.
fn resample(path: &Path, table: Table, r: f64) -> Result<Table, RecordError> {
    let g = table.heights.len();
    let bin = |t: f64| (t / r).floor();
    let first = bin(table.times[0]);
    let span = bin(table.times[table.times.len() - 1]) - first + 1.0;
    check_size(path, span, g, "resampled intervals")?;
    let count = span as usize;
    let mut sum = vec![0.0; count * g];
    let mut n = vec![0u32; count * g];
    let mut out = Table {
        times: (0..count).map(|j| (first + j as f64) * r).collect(),
        time_at: vec![(0, 0); count],
        heights: table.heights,
        speeds: vec![f64::NAN; count * g],
        cell_at: vec![None; count * g],
    };
    for (k, &t) in table.times.iter().enumerate() {
        let j = (bin(t) - first) as usize;
        for i in 0..g {
            let (src, dst) = (k * g + i, j * g + i);
            let v = table.speeds[src];
            if v.is_nan() {
                // Point a later "missing" message at the value that was missing.
                if out.cell_at[dst].is_none() {
                    out.cell_at[dst] = table.cell_at[src];
                }
            } else {
                sum[dst] += v;
                n[dst] += 1;
            }
        }
    }
    for c in 0..count * g {
        if n[c] > 0 {
            out.speeds[c] = sum[c] / f64::from(n[c]);
        }
    }
    // The result must be a record: finite, strictly increasing times.
    if out.times.iter().any(|t| !t.is_finite()) || out.times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(RecordError::BadOption {
            name: "resample_s",
            value: r,
            reason: "gives interval start times that are not finite and strictly increasing",
        });
    }
    Ok(out)
}

/// Fills missing values in place and returns how many it filled: first
/// linearly in time between the nearest values of the same gate; what is left
/// (gaps at the start or end of a gate's series, or a gate with no value at
/// all) linearly in height between the nearest values of the same interval,
/// extended from the nearest gate above or below at the ends; what is still
/// left (intervals with no value at any gate) from the nearest interval in
/// time. Interpolating in time first keeps a gate's own history, which the
/// persistence forecast relies on, wherever that history brackets the gap.
pub(crate) fn fill(heights: &[f64], speeds: &mut [f64]) -> usize {
    let g = heights.len();
    let k = speeds.len() / g;
    let before = speeds.iter().filter(|v| v.is_nan()).count();
    // 1. time, per gate, interior gaps only (interval index = time, as the
    //    times are evenly spaced by now).
    for i in 0..g {
        let series: Vec<f64> = (0..k).map(|t| speeds[t * g + i]).collect();
        for (t, v) in interpolate(&series, |j| j as f64, false).into_iter().enumerate() {
            speeds[t * g + i] = v;
        }
    }
    // 2. height, per interval, with nearest-edge extension.
    for row in speeds.chunks_mut(g) {
        let filled = interpolate(row, |j| heights[j], true);
        row.copy_from_slice(&filled);
    }
    // 3. rows that had nothing: nearest row in time (ties go to the earlier).
    let empty: Vec<bool> = speeds.chunks(g).map(|r| r[0].is_nan()).collect();
    for t in 0..k {
        if empty[t] {
            let src = (1..k)
                .flat_map(|d| [t.checked_sub(d), Some(t + d)])
                .flatten()
                .find(|&s| s < k && !empty[s])
                .expect("at least one value is present");
            speeds.copy_within(src * g..(src + 1) * g, t * g);
        }
    }
    before
}

/// Linear interpolation of the NaNs of `y` at abscissae `x(j)` between the
/// nearest present values; with `extend`, leading and trailing NaNs take the
/// nearest present value. A series with no value is returned unchanged.
fn interpolate(y: &[f64], x: impl Fn(usize) -> f64, extend: bool) -> Vec<f64> {
    let present: Vec<usize> = (0..y.len()).filter(|&j| !y[j].is_nan()).collect();
    let mut out = y.to_vec();
    let (Some(&lo), Some(&hi)) = (present.first(), present.last()) else { return out };
    for pair in present.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        for (j, o) in out.iter_mut().enumerate().take(b).skip(a + 1) {
            let w = (x(j) - x(a)) / (x(b) - x(a));
            *o = y[a] + w * (y[b] - y[a]);
        }
    }
    if extend {
        out[..lo].fill(y[lo]);
        out[hi + 1..].fill(y[hi]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(t: f64, h: f64, v: f64, line: usize) -> Sample {
        Sample { t, t_at: (line, 1), h, v, at: (line, 2) }
    }

    fn run(samples: Vec<Sample>, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
        finish(Path::new("x.csv"), samples, Format::LongCsv, opts)
    }

    #[test]
    fn grid_of_all_times_and_heights() {
        let (r, rep) = run(
            vec![s(1800.0, 200.0, 3.0, 4), s(0.0, 100.0, 1.0, 2), s(0.0, 200.0, 2.0, 3), s(1800.0, 100.0, 4.0, 5)],
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(r.times_s, [0.0, 1800.0]);
        assert_eq!(r.heights_m, [100.0, 200.0]);
        assert_eq!(r.speeds, [1.0, 2.0, 4.0, 3.0]);
        assert_eq!(r.interval_s, 1800.0);
        assert_eq!(rep.filled, 0);
    }

    #[test]
    fn duplicate_names_later_line() {
        let e = run(vec![s(0.0, 100.0, 1.0, 2), s(0.0, 100.0, 1.0, 7)], &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, RecordError::Duplicate { line: 7, column: 2, first_line: 2, .. }), "{e}");
        assert!(e.to_string().starts_with("x.csv:7:2: duplicate"), "{e}");
    }

    #[test]
    fn uneven_spacing_names_line() {
        let e = run(vec![s(0.0, 1.0, 1.0, 2), s(60.0, 1.0, 1.0, 3), s(130.0, 1.0, 1.0, 4)], &ReadOptions::default())
            .unwrap_err();
        assert!(matches!(e, RecordError::UnevenSpacing { line: 4, column: 1, .. }), "{e}");
        assert!(e.to_string().contains("resample"), "{e}");
    }

    #[test]
    fn single_time_needs_interval() {
        let e = run(vec![s(0.0, 1.0, 1.0, 2)], &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, RecordError::NoInterval { .. }));
        let (r, _) = run(vec![s(0.0, 1.0, 1.0, 2)], &ReadOptions { resample_s: Some(600.0), fill: false }).unwrap();
        assert_eq!(r.interval_s, 600.0);
    }

    #[test]
    fn missing_refused_with_first_location() {
        let e = run(
            vec![s(0.0, 1.0, 1.0, 2), s(0.0, 2.0, 1.0, 3), s(60.0, 1.0, f64::NAN, 4), s(120.0, 2.0, 1.0, 5)],
            &ReadOptions::default(),
        )
        .unwrap_err();
        match &e {
            RecordError::Missing { count, first_line, first_column, first_height_m, .. } => {
                assert_eq!((*count, *first_line, *first_column, *first_height_m), (3, Some(4), Some(2), 1.0));
            }
            _ => panic!("{e}"),
        }
        assert!(e.to_string().contains("fill option"), "{e}");
    }

    #[test]
    fn fill_time_then_height_then_nearest_row() {
        let h = [100.0, 200.0, 400.0];
        let n = f64::NAN;
        #[rustfmt::skip]
        let mut v = vec![
            n,   n,   n,    // row with nothing: copied from the nearest row
            1.0, n,   5.0,  // gate 200 m has no value at all: height-linear
            n,   n,   7.0,  // gate 100 m time-linear, 200 m from height
            3.0, n,   n,    // 400 m trailing gap in time: from height (edge)
        ];
        assert_eq!(fill(&h, &mut v), 8);
        let row1 = [1.0, 1.0 + 4.0 / 3.0, 5.0];
        let row2 = [2.0, 2.0 + 5.0 / 3.0, 7.0];
        let row3 = [3.0, 3.0, 3.0];
        let want: Vec<f64> = [row1, row1, row2, row3].concat();
        for (a, b) in v.iter().zip(&want) {
            assert!((a - b).abs() < 1e-12, "{v:?}");
        }
    }

    #[test]
    fn fill_reports_count() {
        let (r, rep) = run(
            vec![s(0.0, 1.0, 1.0, 2), s(60.0, 1.0, f64::NAN, 3), s(120.0, 1.0, 3.0, 4)],
            &ReadOptions { resample_s: None, fill: true },
        )
        .unwrap();
        assert_eq!(rep.filled, 1);
        assert_eq!(r.speeds, [1.0, 2.0, 3.0]);
    }

    #[test]
    fn resample_averages_and_aligns() {
        let samples = vec![
            s(1.0, 1.0, 2.0, 2),
            s(949.0, 1.0, 4.0, 3),
            s(1803.0, 1.0, f64::NAN, 4),
            s(2751.0, 1.0, 5.0, 5),
            s(5500.0, 1.0, 1.0, 6),
        ];
        let e = run(samples.clone(), &ReadOptions { resample_s: Some(1800.0), fill: false }).unwrap_err();
        // The 3600 s interval has no source time: absent from the file.
        assert!(matches!(e, RecordError::Missing { count: 1, first_line: None, .. }), "{e}");
        let (r, rep) = run(samples, &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap();
        assert_eq!(r.times_s, [0.0, 1800.0, 3600.0, 5400.0]);
        assert_eq!(r.speeds, [3.0, 5.0, 3.0, 1.0]);
        assert_eq!((rep.filled, rep.source_times, r.interval_s), (1, 5, 1800.0));
        assert_eq!(rep.resampled_from, Some(948.0));
    }

    #[test]
    fn bad_resample_option() {
        let e = run(vec![s(0.0, 1.0, 1.0, 2)], &ReadOptions { resample_s: Some(0.0), fill: false }).unwrap_err();
        assert!(matches!(e, RecordError::BadOption { .. }));
    }

    #[test]
    fn value_parsers() {
        let p = Path::new("f");
        assert!(parse_speed(p, "", 1, 1).unwrap().is_nan());
        assert!(parse_speed(p, "NaN", 1, 1).unwrap().is_nan());
        assert_eq!(parse_speed(p, "3.5", 1, 1).unwrap(), 3.5);
        for bad in ["-1", "inf", "x"] {
            let e = parse_speed(p, bad, 3, 4).unwrap_err();
            assert!(e.to_string().starts_with("f:3:4: bad value"), "{e}");
        }
        assert!(parse_height(p, "-5", 1, 2).is_err());
    }
}
