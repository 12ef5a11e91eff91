//! The study of METHOD.md section 8: nine sensor x objective scenarios, the
//! UCB alpha sweep per sensor, the three baselines, the headline findings of
//! the reference study checked on the record at hand, and the report files
//! (`study.json`, `study.csv`, three SVG figures).

mod findings;

use findings::findings;
pub use findings::Finding;

use crate::config::Params;
use crate::forecast::Sigma;
use crate::objective::Objective;
use crate::record::{Record, Wind};
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::sim::{self, Metrics, Policy, Season, Trajectory};
use crate::solve::PlannerKind;
use serde::Serialize;

/// Identity of the record a study ran on.
#[derive(Debug, Clone, Serialize)]
pub struct RecordInfo {
    /// Path or description.
    pub path: String,
    /// SHA-256 of the record file's bytes, hex.
    pub sha256: String,
    /// Number of intervals `K`.
    pub intervals: usize,
    /// Operating gate heights (m).
    pub gates_m: Vec<f64>,
}

/// A baseline's metrics.
#[derive(Debug, Clone, Serialize)]
pub struct Baseline {
    /// The metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Altitude held (fixed baselines only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<f64>,
}

/// The three baselines.
#[derive(Debug, Clone, Serialize)]
pub struct Baselines {
    /// Exact optimum with perfect knowledge.
    pub omniscient: Baseline,
    /// Best fixed altitude.
    pub fixed_best: Baseline,
    /// Worst fixed altitude.
    pub fixed_worst: Baseline,
}

/// One sensor x objective scenario.
#[derive(Debug, Clone, Serialize)]
pub struct Scenario {
    /// Sensor configuration.
    pub sensor: Sensor,
    /// Objective name.
    pub objective: &'static str,
    /// UCB level (the sweep's best), `None` unless UCB.
    pub alpha: Option<f64>,
    /// The metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// One point of the UCB sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Sensor configuration.
    pub sensor: Sensor,
    /// UCB level.
    pub alpha: f64,
    /// Mean net power (kW).
    pub mean_power_kw: f64,
}

/// The whole study's results.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    /// The record.
    pub record: RecordInfo,
    /// Parameters used.
    pub params: Params,
    /// Horizon solver used.
    pub planner: PlannerKind,
    /// `[[hh, ht], [ht, tt]]`.
    pub sigma: [[f64; 2]; 2],
    /// Baselines.
    pub baselines: Baselines,
    /// The nine scenarios (UCB at its best alpha per sensor).
    pub scenarios: Vec<Scenario>,
    /// Every point of the UCB sweep.
    pub ucb_sweep: Vec<SweepPoint>,
    /// The reference study's claims, checked.
    pub findings: Vec<Finding>,
    /// Wall time of the computation (s).
    pub wall_time_s: f64,
    /// Every run's trajectory by name (`omniscient`, `sensor/objective`), for the figures.
    #[serde(skip)]
    pub trajectories: Vec<(String, Trajectory)>,
    /// The wind on the operating gates, for the figures.
    #[serde(skip)]
    pub wind: Wind,
}

/// Parses a sweep `start:stop:step` (inclusive), e.g. `0.50:0.99:0.01`.
pub fn parse_alphas(spec: &str) -> Result<Vec<f64>, RunError> {
    let bad = || RunError::Option {
        name: "alphas",
        value: spec.to_string(),
        expected: "start:stop:step with 0 < start <= stop <= 1, step > 0",
    };
    let parts: Vec<f64> =
        spec.split(':').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    let [a, b, d] = parts[..] else { return Err(bad()) };
    if !(a > 0.0 && a <= b && b <= 1.0 && d > 0.0) {
        return Err(bad());
    }
    let n = ((b - a) / d + 1e-9).floor() as usize;
    // Rounded to 1e-12 so that 0.5 + 4 * 0.01 prints and compares as 0.54.
    Ok((0..=n).map(|k| ((a + k as f64 * d) * 1e12).round() / 1e12).collect())
}

/// The default sweep `0.50, 0.51, ..., 0.99`.
pub fn default_alphas() -> Vec<f64> {
    parse_alphas("0.50:0.99:0.01").expect("valid default")
}

/// Runs the study: every sensor with EE, PI and the UCB sweep in lockstep
/// (sensors in parallel), plus the baselines.
pub fn run(
    record: &Record,
    sha256: String,
    params: &Params,
    alphas: &[f64],
    planner: PlannerKind,
    tick: &(dyn Fn() + Sync),
) -> Result<StudyReport, RunError> {
    let started = std::time::Instant::now();
    if alphas.is_empty() {
        return Err(RunError::Option { name: "alphas", value: String::new(), expected: "at least one alpha" });
    }
    let Season { grid, wind } = Season::new(record, params)?;
    let sigma = Sigma::estimate(&wind);
    let omni = sim::omniscient(params, &grid, &wind);
    let omni_kw = omni.mean_power_kw();
    let (best_gate, best) = sim::fixed(params, &grid, &wind, true);
    let (worst_gate, worst) = sim::fixed(params, &grid, &wind, false);

    let sensor_runs = |sensor: Sensor| -> Result<Vec<Trajectory>, RunError> {
        let mut objectives = vec![Objective::ExpectedEnergy, Objective::ProbabilityOfImprovement];
        objectives.extend(alphas.iter().map(|&alpha| Objective::Ucb { alpha }));
        let policies = objectives
            .into_iter()
            .map(|o| Policy::new(params.clone(), grid.clone(), sigma, sensor, o, planner))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(sim::simulate_many_with(&policies, &wind, tick)?)
    };
    // One thread per sensor: the three lockstep groups share nothing.
    let per_sensor: Vec<Vec<Trajectory>> = std::thread::scope(|scope| {
        let handles: Vec<_> = Sensor::ALL.map(|sensor| scope.spawn(move || sensor_runs(sensor))).into();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
            .collect::<Result<_, RunError>>()
    })?;

    let mut scenarios = Vec::new();
    let mut ucb_sweep = Vec::new();
    let mut trajectories = vec![("omniscient".to_string(), omni.clone())];
    for (sensor, runs) in Sensor::ALL.into_iter().zip(&per_sensor) {
        let sweep: Vec<f64> = runs[2..].iter().map(Trajectory::mean_power_kw).collect();
        let mut best_k = 0;
        for (k, &p) in sweep.iter().enumerate() {
            ucb_sweep.push(SweepPoint { sensor, alpha: alphas[k], mean_power_kw: p });
            if p > sweep[best_k] {
                best_k = k;
            }
        }
        for (objective, alpha, t) in [
            ("expected_energy", None, &runs[0]),
            ("ucb", Some(alphas[best_k]), &runs[2 + best_k]),
            ("probability_of_improvement", None, &runs[1]),
        ] {
            scenarios.push(Scenario { sensor, objective, alpha, metrics: t.metrics(omni_kw) });
            trajectories.push((format!("{sensor}/{objective}"), t.clone()));
        }
    }
    let baselines = Baselines {
        omniscient: Baseline { metrics: omni.metrics(omni_kw), altitude_m: None },
        fixed_best: Baseline { metrics: best.metrics(omni_kw), altitude_m: Some(grid.heights_m[best_gate]) },
        fixed_worst: Baseline { metrics: worst.metrics(omni_kw), altitude_m: Some(grid.heights_m[worst_gate]) },
    };
    let findings = findings(&scenarios, &ucb_sweep, &baselines);
    Ok(StudyReport {
        record: RecordInfo {
            path: record.source.clone(),
            sha256,
            intervals: record.intervals(),
            gates_m: grid.heights_m.clone(),
        },
        params: params.clone(),
        planner,
        sigma: [[sigma.hh, sigma.ht], [sigma.ht, sigma.tt]],
        baselines,
        scenarios,
        ucb_sweep,
        findings,
        wall_time_s: started.elapsed().as_secs_f64(),
        trajectories,
        wind,
    })
}
