//! The study's comparison under an export limit (METHOD.md 14): per
//! sensor, the best cap-aware strategy against the best cap-blind one, the
//! difference of their mean net power with its paired 95 % interval (the
//! same resampled day blocks for both, each side's best re-chosen on each
//! resample, as the findings choose a sensor's best).

use super::Scenario;
use crate::bootstrap::interval95;
use crate::sensor::Sensor;
use serde::Serialize;

/// One sensor's best cap-aware strategy against its best cap-blind one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CapComparison {
    /// Sensor configuration.
    pub sensor: Sensor,
    /// The best cap-aware strategy (`expected_energy`, `ucb(0.54)`, ...).
    pub aware: String,
    /// Its mean net power (kW).
    pub aware_kw: f64,
    /// Its mean curtailed power `P_gen - p1` (kW).
    pub aware_curtailed_kw: f64,
    /// Its curtailed energy over the evaluated part (MWh).
    pub aware_curtailed_mwh: f64,
    /// The best cap-blind strategy.
    pub blind: String,
    /// Its mean net power (kW).
    pub blind_kw: f64,
    /// Its mean curtailed power (kW).
    pub blind_curtailed_kw: f64,
    /// Its curtailed energy over the evaluated part (MWh).
    pub blind_curtailed_mwh: f64,
    /// `aware_kw - blind_kw` (kW).
    pub difference_kw: f64,
    /// Paired 95 % bootstrap interval of the difference (`null` without
    /// the bootstrap's intervals).
    pub ci95: Option<[f64; 2]>,
}

/// The name of a scenario's strategy: its objective, UCB with its alpha.
fn strategy(s: &Scenario) -> String {
    match s.alpha {
        Some(alpha) => format!("{}({alpha:.2})", s.objective),
        None => s.objective.to_string(),
    }
}

/// The best of one sensor's three scenarios (ties: the first, in the
/// order EE, UCB, PI).
fn best(scenarios: &[Scenario]) -> &Scenario {
    scenarios
        .iter()
        .reduce(|a, b| if b.metrics.mean_power_kw > a.metrics.mean_power_kw { b } else { a })
        .expect("three")
}

/// The largest resampled mean of a sensor's runs on each resample; `None`
/// without the bootstrap.
fn best_resampled(means: &[Option<Vec<f64>>]) -> Option<Vec<f64>> {
    let runs: Vec<&[f64]> = means.iter().map(|m| m.as_deref()).collect::<Option<_>>()?;
    let r_count = runs.first()?.len();
    Some((0..r_count).map(|r| runs.iter().map(|m| m[r]).fold(f64::NEG_INFINITY, f64::max)).collect())
}

/// The comparison per sensor from the nine cap-aware and the nine
/// cap-blind scenarios (three per sensor, in [`Sensor::ALL`] order) and
/// every run's resampled means per sensor; `intervals` of `tau_s` seconds
/// evaluated.
pub(super) fn compare(
    aware: &[Scenario],
    blind: &[Scenario],
    aware_means: &[Vec<Option<Vec<f64>>>],
    blind_means: &[Vec<Option<Vec<f64>>>],
    intervals: usize,
    tau_s: f64,
) -> Vec<CapComparison> {
    let mwh = |kw: f64| kw * intervals as f64 * tau_s / 3600.0 / 1000.0;
    Sensor::ALL
        .into_iter()
        .enumerate()
        .map(|(j, sensor)| {
            let (a, b) = (best(&aware[3 * j..3 * j + 3]), best(&blind[3 * j..3 * j + 3]));
            let ci95 = match (best_resampled(&aware_means[j]), best_resampled(&blind_means[j])) {
                (Some(x), Some(y)) => interval95(&x.iter().zip(&y).map(|(x, y)| x - y).collect::<Vec<f64>>()),
                _ => None,
            };
            let curtailed = |s: &Scenario| s.metrics.p1_curtailed_kw.unwrap_or(0.0);
            CapComparison {
                sensor,
                aware: strategy(a),
                aware_kw: a.metrics.mean_power_kw,
                aware_curtailed_kw: curtailed(a),
                aware_curtailed_mwh: mwh(curtailed(a)),
                blind: strategy(b),
                blind_kw: b.metrics.mean_power_kw,
                blind_curtailed_kw: curtailed(b),
                blind_curtailed_mwh: mwh(curtailed(b)),
                difference_kw: a.metrics.mean_power_kw - b.metrics.mean_power_kw,
                ci95,
            }
        })
        .collect()
}
