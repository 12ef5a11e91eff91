//! The scaling study of the horizon planners: per-epoch solve time of DP, the
//! flow LP and the continuous relaxation as the gate spacing shrinks (the
//! record interpolated in height) and as the horizon grows, with the
//! forecast building (samples, statistics, stage rewards) timed apart. Writes
//! a table, `scale.csv`, `scale.json` and a log-log plot `scale.svg`, and fits
//! the growth exponent of each planner (the slope of the log-log line).

use crate::config::{ConfigError, Params};
use crate::forecast::Sigma;
use crate::grid::Grid;
use crate::limits;
use crate::objective::Objective;
use crate::power::PowerInfo;
use crate::record::{Record, Wind};
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::sim::{mask, Policy, Season};
use crate::solve::{PlannerKind, SolveError};
use crate::stats::{loglog_slope, quantiles};
use serde::{Deserialize, Serialize};

/// What to sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScaleOptions {
    /// Gate spacings (m) at the horizon of `params`.
    pub spacings_m: Vec<f64>,
    /// Horizons (intervals) at the record's own gates.
    pub horizons: Vec<usize>,
    /// Epochs sampled evenly over the season per point.
    pub epochs: usize,
    /// Sensor configuration of the forecasts.
    pub sensor: Sensor,
}

impl Default for ScaleOptions {
    fn default() -> Self {
        ScaleOptions {
            spacings_m: vec![50.0, 25.0, 10.0, 5.0],
            horizons: vec![3, 6, 12, 24],
            epochs: 30,
            sensor: Sensor::Remote,
        }
    }
}

/// One measured point of the sweep, for one planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScaleRow {
    /// `spacing` or `horizon`: which sweep the point belongs to.
    pub sweep: String,
    /// Gate spacing (m); `None` for the record's own gates.
    pub spacing_m: Option<f64>,
    /// Horizon `T` (intervals).
    pub horizon: usize,
    /// Operating gates `N`.
    pub gates: usize,
    /// Variables of the flow LP (edges of the pruned time-expanded graph), median over epochs.
    pub flow_variables: usize,
    /// Planner name.
    pub planner: String,
    /// Median time to build the forecast and the stage rewards (ms).
    pub forecast_ms: f64,
    /// Median solve time per epoch (ms).
    pub solve_ms_median: f64,
    /// 90th percentile of the solve time (ms).
    pub solve_ms_p90: f64,
}

/// Fitted growth exponent of one planner in one sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slope {
    /// `spacing` (time against `N`) or `horizon` (time against `T`).
    pub sweep: String,
    /// Planner name, or `forecast`.
    pub planner: String,
    /// Least-squares slope of `log(time)` against `log(N)` or `log(T)`.
    pub exponent: Option<f64>,
}

/// The scaling study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScaleReport {
    /// Where the record came from.
    pub source: String,
    /// The power model (METHOD.md sections 2 and 12).
    #[serde(default)]
    pub power: PowerInfo,
    /// The sweep settings.
    pub options: ScaleOptions,
    /// Every measured point.
    pub rows: Vec<ScaleRow>,
    /// Growth exponents.
    pub slopes: Vec<Slope>,
}

/// The record resampled at gates `h_min, h_min + dh, ...` up to `h_max`
/// (within the record's span), linearly in height; a gate between a missing
/// and a present reading is missing.
pub fn interpolate_heights(record: &Record, h_min: f64, h_max: f64, dh: f64) -> Record {
    let src = &record.heights_m;
    let (lo, hi) = (h_min.max(src[0]), h_max.min(src[src.len() - 1]));
    let count = ((hi - lo) / dh + 1e-9).floor() as usize + 1;
    let heights: Vec<f64> = (0..count).map(|k| lo + dh * k as f64).collect();
    let mut speeds = Vec::with_capacity(record.intervals() * heights.len());
    for k in 0..record.intervals() {
        let row = record.row(k);
        for &h in &heights {
            let j = src.partition_point(|&g| g <= h).clamp(1, src.len() - 1);
            let w = ((h - src[j - 1]) / (src[j] - src[j - 1])).clamp(0.0, 1.0);
            // Exact gates copy their reading, so a missing neighbour does not spoil them.
            speeds.push(if w <= 0.0 {
                row[j - 1]
            } else if w >= 1.0 {
                row[j]
            } else {
                row[j - 1] * (1.0 - w) + row[j] * w
            });
        }
    }
    Record {
        times_s: record.times_s.clone(),
        heights_m: heights,
        speeds,
        interval_s: record.interval_s,
        source: format!("{} interpolated to {dh} m gates", record.source),
    }
}

/// `count` epochs spread evenly over the season, each with a start gate
/// cycling over the grid (so that edge and interior gates both appear).
pub fn sample_epochs(grid: &Grid, wind: &Wind, count: usize) -> Vec<(usize, usize)> {
    let k_max = wind.intervals().saturating_sub(1).max(1);
    (0..count).map(|c| (1 + c * (k_max - 1) / count.max(1), (c * 7) % grid.len())).collect()
}

/// Measures one point of a sweep: every planner on the same sampled epochs.
fn measure(
    record: &Record,
    params: &Params,
    options: &ScaleOptions,
    sweep: &str,
    spacing_m: Option<f64>,
) -> Result<Vec<ScaleRow>, RunError> {
    let Season { grid, wind } = Season::new(record, params)?;
    let sigma = Sigma::estimate(&wind);
    let policies = PlannerKind::ALL
        .iter()
        .map(|&kind| Policy::new(params.clone(), grid.clone(), sigma, options.sensor, Objective::ExpectedEnergy, kind))
        .collect::<Result<Vec<_>, _>>()?;
    let mut forecast_ms = Vec::new();
    let mut solve: Vec<Vec<f64>> = vec![Vec::new(); policies.len()];
    let mut vars = Vec::new();
    let mut readings = vec![f64::NAN; grid.len()];
    for (k, a_t) in sample_epochs(&grid, &wind, options.epochs) {
        crate::cancel::check().map_err(SolveError::from)?;
        mask(options.sensor, a_t, wind.row(k - 1), &mut readings);
        for (p, policy) in policies.iter().enumerate() {
            let epoch = policy.epoch(a_t, &readings)?;
            if p == 0 {
                forecast_ms.push(epoch.forecast_s * 1e3);
            }
            solve[p].push(epoch.solve_s * 1e3);
            if let (PlannerKind::Flow, Some(c)) = (policy.planner, epoch.solution.convex) {
                vars.push(c.size.0);
            }
            std::hint::black_box(epoch);
        }
    }
    // `scale` refuses a sweep without epochs, so every sample has one.
    let (f_med, _) = quantiles(forecast_ms, 0.9).unwrap_or_default();
    let (v_med, _) = quantiles(vars.iter().map(|&v| v as f64).collect(), 0.9).unwrap_or_default();
    Ok(PlannerKind::ALL
        .iter()
        .zip(solve)
        .map(|(kind, times)| {
            let (med, p90) = quantiles(times, 0.9).unwrap_or_default();
            ScaleRow {
                sweep: sweep.to_string(),
                spacing_m,
                horizon: params.horizon,
                gates: grid.len(),
                flow_variables: v_med as usize,
                planner: kind.name().to_string(),
                forecast_ms: f_med,
                solve_ms_median: med,
                solve_ms_p90: p90,
            }
        })
        .collect())
}

/// Runs the scaling study on `record` (interpolated for the spacing sweep).
pub fn scale(record: &Record, params: &Params, options: &ScaleOptions) -> Result<ScaleReport, RunError> {
    params.validate()?;
    if !(1..=limits::MAX_SCALE_EPOCHS).contains(&options.epochs) {
        return Err(ConfigError::Count { name: "epochs", value: options.epochs, max: limits::MAX_SCALE_EPOCHS }.into());
    }
    let mut rows = Vec::new();
    for &dh in &options.spacings_m {
        let r = interpolate_heights(record, params.h_min, params.h_max, dh);
        rows.extend(measure(&r, params, options, "spacing", Some(dh))?);
    }
    for &t in &options.horizons {
        let p = Params { horizon: t, ..params.clone() };
        rows.extend(measure(record, &p, options, "horizon", None)?);
    }
    let mut slopes = Vec::new();
    for sweep in ["spacing", "horizon"] {
        let x = |r: &ScaleRow| if sweep == "spacing" { r.gates as f64 } else { r.horizon as f64 };
        let mut names: Vec<String> = PlannerKind::ALL.iter().map(|k| k.name().to_string()).collect();
        names.push("forecast".into());
        for name in names {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.sweep == sweep && (r.planner == name || (name == "forecast" && r.planner == "dp")))
                .map(|r| (x(r), if name == "forecast" { r.forecast_ms } else { r.solve_ms_median }))
                .collect();
            if pts.len() >= 2 {
                slopes.push(Slope { sweep: sweep.into(), planner: name, exponent: loglog_slope(&pts) });
            }
        }
    }
    Ok(ScaleReport {
        source: record.source.clone(),
        power: params.power.info(),
        options: options.clone(),
        rows,
        slopes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_keeps_gates_and_halves_between() {
        let rec = Record {
            times_s: vec![0.0],
            heights_m: vec![100.0, 150.0, 200.0],
            speeds: vec![4.0, 6.0, f64::NAN],
            interval_s: 1800.0,
            source: "t".into(),
        };
        let r = interpolate_heights(&rec, 100.0, 200.0, 25.0);
        assert_eq!(r.heights_m, vec![100.0, 125.0, 150.0, 175.0, 200.0]);
        assert_eq!(&r.speeds[..3], &[4.0, 5.0, 6.0]);
        assert!(r.speeds[3].is_nan() && r.speeds[4].is_nan());
    }
}
