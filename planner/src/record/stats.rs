//! Summary statistics of a record: the mean profile, the diurnal cycle (night
//! and day profiles), persistence at one interval and one day, vertical
//! correlation and the high-speed tail. They describe any record, and are the
//! targets of the synthetic generator ([`super::synth`]).
//!
//! Missing values are left out (pairs with a missing member are skipped).
//! Hours are of the UTC day of the record's times.

use super::Record;
use serde::Serialize;
use std::fmt::Write as _;

/// Night hours (UTC, `[start, end)`) for the night profile.
pub const NIGHT_HOURS_UTC: [u32; 2] = [0, 6];
/// Day hours (UTC, `[start, end)`) for the day profile.
pub const DAY_HOURS_UTC: [u32; 2] = [10, 16];
/// The speed whose exceedance fraction is reported (m/s), the forecast
/// truncation bound `v_cap` of METHOD.md.
pub const HIGH_SPEED_M_S: f64 = 17.0;

/// Statistics of a record (see [`stats`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordStats {
    /// Number of intervals.
    pub intervals: usize,
    /// Interval length (s).
    pub interval_s: f64,
    /// Missing values.
    pub missing: usize,
    /// Gate heights (m).
    pub heights_m: Vec<f64>,
    /// Mean speed per gate (m/s).
    pub mean_m_s: Vec<f64>,
    /// Mean speed per gate over the night hours [`NIGHT_HOURS_UTC`] (m/s).
    pub night_mean_m_s: Vec<f64>,
    /// Mean speed per gate over the day hours [`DAY_HOURS_UTC`] (m/s).
    pub day_mean_m_s: Vec<f64>,
    /// Height of the largest night-time mean (m).
    pub night_max_height_m: f64,
    /// Height of the largest day-time mean (m).
    pub day_max_height_m: f64,
    /// Lag-1 (one interval) autocorrelation, mean over gates.
    pub lag1_autocorr: f64,
    /// Lag-1 autocorrelation, lowest over gates.
    pub lag1_autocorr_min: f64,
    /// Number of (UTC) days with data.
    pub days: usize,
    /// Lowest daily mean speed over all gates (m/s).
    pub daily_mean_min_m_s: f64,
    /// Highest daily mean speed over all gates (m/s).
    pub daily_mean_max_m_s: f64,
    /// Standard deviation of the daily means (m/s).
    pub daily_mean_sd_m_s: f64,
    /// Autocorrelation of the daily means at a lag of one day.
    pub daily_lag1_autocorr: f64,
    /// Correlation of each gate's speed with the lowest gate's.
    pub corr_with_lowest: Vec<f64>,
    /// Correlation of each gate's one-interval speed changes with the lowest
    /// gate's: the vertical coherence of the fluctuations, without the
    /// synoptic and diurnal swings that every gate shares (or, for the
    /// low-level jet, that the lowest gate does not).
    pub change_corr_with_lowest: Vec<f64>,
    /// Height above the lowest gate where [`RecordStats::change_corr_with_lowest`]
    /// first drops below `1/e` (m); NaN when it never does.
    pub change_corr_length_m: f64,
    /// Fraction of values above [`HIGH_SPEED_M_S`].
    pub frac_above_17: f64,
    /// Largest speed (m/s).
    pub max_m_s: f64,
}

/// Computes the statistics of a record.
pub fn stats(record: &Record) -> RecordStats {
    let (k, g) = (record.intervals(), record.gates());
    let column = |i: usize| -> Vec<f64> { (0..k).map(|t| record.speed(t, i)).collect() };
    let hour = |t: usize| ((record.times_s[t].rem_euclid(86_400.0)) / 3600.0) as u32;
    let in_hours = |t: usize, [a, b]: [u32; 2]| (a..b).contains(&hour(t));
    let mean_where =
        |i: usize, keep: &dyn Fn(usize) -> bool| mean((0..k).filter(|&t| keep(t)).map(|t| record.speed(t, i)));
    let night: Vec<f64> = (0..g).map(|i| mean_where(i, &|t| in_hours(t, NIGHT_HOURS_UTC))).collect();
    let day: Vec<f64> = (0..g).map(|i| mean_where(i, &|t| in_hours(t, DAY_HOURS_UTC))).collect();
    let lag1: Vec<f64> = (0..g).map(column).map(|c| pearson(&c[..k.saturating_sub(1)], &c[1.min(k)..])).collect();
    let daily = daily_means(record);
    let lowest = if g > 0 { column(0) } else { Vec::new() };
    let change = |c: Vec<f64>| -> Vec<f64> { c.windows(2).map(|w| w[1] - w[0]).collect() };
    let change_corr: Vec<f64> = (0..g).map(|i| pearson(&change(lowest.clone()), &change(column(i)))).collect();
    let below = change_corr.iter().position(|&c| c < 1.0 / std::f64::consts::E);
    let present: Vec<f64> = record.speeds.iter().copied().filter(|v| !v.is_nan()).collect();
    let daily_mean = mean(daily.iter().copied());
    RecordStats {
        intervals: k,
        interval_s: record.interval_s,
        missing: record.speeds.len() - present.len(),
        heights_m: record.heights_m.clone(),
        mean_m_s: (0..g).map(|i| mean_where(i, &|_| true)).collect(),
        night_max_height_m: height_of_max(&record.heights_m, &night),
        day_max_height_m: height_of_max(&record.heights_m, &day),
        night_mean_m_s: night,
        day_mean_m_s: day,
        lag1_autocorr: mean(lag1.iter().copied()),
        lag1_autocorr_min: lag1.iter().copied().fold(f64::NAN, f64::min),
        days: daily.len(),
        daily_mean_min_m_s: daily.iter().copied().fold(f64::NAN, f64::min),
        daily_mean_max_m_s: daily.iter().copied().fold(f64::NAN, f64::max),
        daily_mean_sd_m_s: mean(daily.iter().map(|d| (d - daily_mean) * (d - daily_mean))).sqrt(),
        daily_lag1_autocorr: pearson(&daily[..daily.len().saturating_sub(1)], &daily[1.min(daily.len())..]),
        corr_with_lowest: (0..g).map(|i| pearson(&lowest, &column(i))).collect(),
        change_corr_length_m: below.map_or(f64::NAN, |i| record.heights_m[i] - record.heights_m[0]),
        change_corr_with_lowest: change_corr,
        frac_above_17: present.iter().filter(|&&v| v > HIGH_SPEED_M_S).count() as f64 / present.len().max(1) as f64,
        max_m_s: present.iter().copied().fold(f64::NAN, f64::max),
    }
}

impl RecordStats {
    /// Two Markdown tables: a summary, and the per-gate profiles.
    pub fn to_markdown(&self) -> String {
        let h = |x: f64| format!("{x:.0} m");
        let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
        let first = |v: &[f64]| v.first().copied().unwrap_or(f64::NAN);
        let rows: [(&str, String); 13] = [
            ("intervals x gates", format!("{} x {} ({} s)", self.intervals, self.heights_m.len(), self.interval_s)),
            ("missing values", self.missing.to_string()),
            (
                "mean speed, lowest / highest gate",
                format!("{:.2} / {:.2} m/s", first(&self.mean_m_s), last(&self.mean_m_s)),
            ),
            (
                "height of the largest mean, night / day",
                format!("{} / {}", h(self.night_max_height_m), h(self.day_max_height_m)),
            ),
            (
                "lag-1 autocorrelation (one interval), mean / lowest gate",
                format!("{:.3} / {:.3}", self.lag1_autocorr, self.lag1_autocorr_min),
            ),
            ("days", self.days.to_string()),
            (
                "daily mean speed, min / max / sd",
                format!(
                    "{:.2} / {:.2} / {:.2} m/s",
                    self.daily_mean_min_m_s, self.daily_mean_max_m_s, self.daily_mean_sd_m_s
                ),
            ),
            ("daily mean autocorrelation at one day", format!("{:.3}", self.daily_lag1_autocorr)),
            (
                "correlation with the lowest gate, next gate / highest gate",
                format!(
                    "{:.3} / {:.3}",
                    self.corr_with_lowest.get(1).copied().unwrap_or(f64::NAN),
                    last(&self.corr_with_lowest)
                ),
            ),
            (
                "correlation of 30-min changes with the lowest gate drops below 1/e at",
                format!("{} above it", h(self.change_corr_length_m)),
            ),
            ("fraction of values above 17 m/s", format!("{:.2} %", 100.0 * self.frac_above_17)),
            ("largest speed", format!("{:.2} m/s", self.max_m_s)),
            (
                "night / day hours (UTC)",
                format!(
                    "{:02}-{:02} / {:02}-{:02}",
                    NIGHT_HOURS_UTC[0], NIGHT_HOURS_UTC[1], DAY_HOURS_UTC[0], DAY_HOURS_UTC[1]
                ),
            ),
        ];
        let mut out = String::from("| statistic | value |\n|---|---|\n");
        for (name, value) in rows {
            let _ = writeln!(out, "| {name} | {value} |");
        }
        out.push_str(
            "\n| height (m) | mean (m/s) | night mean (m/s) | day mean (m/s) | corr. with lowest gate | corr. of changes |\n",
        );
        out.push_str("|---:|---:|---:|---:|---:|---:|\n");
        for i in 0..self.heights_m.len() {
            let _ = writeln!(
                out,
                "| {:.0} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} |",
                self.heights_m[i],
                self.mean_m_s[i],
                self.night_mean_m_s[i],
                self.day_mean_m_s[i],
                self.corr_with_lowest[i],
                self.change_corr_with_lowest[i]
            );
        }
        out
    }
}

/// Mean over all gates of each UTC day with data, in day order.
fn daily_means(record: &Record) -> Vec<f64> {
    let mut days: Vec<(f64, f64, usize)> = Vec::new(); // (day, sum, count)
    for k in 0..record.intervals() {
        let day = (record.times_s[k] / 86_400.0).floor();
        if !matches!(days.last(), Some(d) if d.0 == day) {
            days.push((day, 0.0, 0));
        }
        let d = days.last_mut().expect("pushed above");
        for &v in record.row(k).iter().filter(|v| !v.is_nan()) {
            d.1 += v;
            d.2 += 1;
        }
    }
    days.into_iter().filter(|d| d.2 > 0).map(|d| d.1 / d.2 as f64).collect()
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.filter(|v| !v.is_nan()).fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / n as f64
}

/// Pearson correlation of the pairs where both are present.
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> =
        x.iter().zip(y).map(|(&a, &b)| (a, b)).filter(|(a, b)| !a.is_nan() && !b.is_nan()).collect();
    let (mx, my) = (mean(pairs.iter().map(|p| p.0)), mean(pairs.iter().map(|p| p.1)));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

fn height_of_max(heights: &[f64], values: &[f64]) -> f64 {
    let best = (0..values.len()).filter(|&i| !values[i].is_nan()).max_by(|&a, &b| values[a].total_cmp(&values[b]));
    best.map_or(f64::NAN, |i| heights[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_small_record() {
        // Two days at 12 h spacing (hours 0 and 12), two gates.
        let r = Record {
            times_s: vec![0.0, 43_200.0, 86_400.0, 129_600.0],
            heights_m: vec![100.0, 200.0],
            speeds: vec![1.0, 3.0, 2.0, 2.0, 3.0, 5.0, 4.0, f64::NAN],
            interval_s: 43_200.0,
            source: "t".into(),
        };
        let s = stats(&r);
        assert_eq!(s.mean_m_s, [2.5, 10.0 / 3.0]);
        assert_eq!((s.night_mean_m_s.clone(), s.night_max_height_m), (vec![2.0, 4.0], 200.0));
        assert_eq!((s.day_mean_m_s.clone(), s.day_max_height_m), (vec![3.0, 2.0], 100.0));
        assert_eq!((s.days, s.daily_mean_min_m_s, s.daily_mean_max_m_s), (2, 2.0, 4.0));
        assert_eq!((s.missing, s.max_m_s, s.frac_above_17), (1, 5.0, 0.0));
        assert!((s.corr_with_lowest[0] - 1.0).abs() < 1e-12);
        // Gate 0 rises steadily (1); gate 1 has two pairs, (3, 2) and (2, 5) (-1).
        assert!((s.lag1_autocorr_min + 1.0).abs() < 1e-12 && (s.lag1_autocorr).abs() < 1e-12);
        assert!(s.to_markdown().contains("| 200 | 3.33 | 4.00 | 2.00 |"));
    }
}
