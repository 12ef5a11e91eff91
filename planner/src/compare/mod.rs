//! Planner comparison over one season: for each sensor configuration, the
//! closed loop run with each planner, and at every epoch of that loop the
//! planner's first move and objective value set against DP's on the same
//! horizon problem. Reports mean net power, the actualized ratio against the
//! omniscient optimum, how often the first move differs from DP's, the
//! largest relative objective gap to DP (the flow LP: solver tolerance; the
//! continuous relaxation: its bound gap) and the solve time per epoch.

use crate::cap::{ExportLimit, ExportLimitInfo};
use crate::config::Params;
use crate::evaluation::{Evaluation, EvaluationInfo};
use crate::objective::Objective;
use crate::power::PowerInfo;
use crate::record::Record;
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::solve::{dp, PlannerKind};
use crate::stats::quantiles;
use serde::{Deserialize, Serialize};

/// What to compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompareOptions {
    /// The objective every planner maximizes.
    pub objective: Objective,
    /// Sensor configurations, one closed loop per planner each.
    pub sensors: Vec<Sensor>,
    /// Planners (DP is always solved alongside, as the reference).
    pub planners: Vec<PlannerKind>,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            objective: Objective::ExpectedEnergy,
            sensors: Sensor::ALL.to_vec(),
            planners: PlannerKind::ALL.to_vec(),
        }
    }
}

/// One planner's closed loop under one sensor configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompareRow {
    /// Sensor configuration.
    pub sensor: Sensor,
    /// Planner (with its settings, e.g. `continuous:0.5`).
    pub planner: String,
    /// Mean net power over the season (kW).
    pub mean_power_kw: f64,
    /// Mean net power / omniscient mean net power.
    pub ratio: Option<f64>,
    /// Under an export limit (METHOD.md 14), the mean curtailed power (kW);
    /// absent without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p1_curtailed_kw: Option<f64>,
    /// Decision epochs.
    pub epochs: usize,
    /// Epochs where the planner's first move differs from DP's.
    pub first_move_differs: usize,
    /// Largest `|J - J_dp| / max(|J_dp|, 1)` over the epochs (`J` the
    /// planner's optimal value: for the relaxation, its bound).
    pub max_rel_gap: f64,
    /// Epochs at which the solver reported tied optimal paths.
    pub ties: usize,
    /// Epochs solved to reduced accuracy only (Clarabel "almost solved").
    pub warnings: usize,
    /// Median solve time per epoch (ms), forecast building excluded.
    pub solve_ms_median: f64,
    /// 99th percentile of the solve time per epoch (ms).
    pub solve_ms_p99: f64,
    /// Median time to build the forecast and the stage rewards (ms).
    pub forecast_ms_median: f64,
    /// 95 % bootstrap interval of the mean net power (METHOD.md 11.4).
    #[serde(default)]
    pub ci95: Option<[f64; 2]>,
}

/// The comparison of one season.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompareReport {
    /// Where the record came from.
    pub source: String,
    /// The objective.
    pub objective: Objective,
    /// Intervals evaluated (the test part with a split).
    pub intervals: usize,
    /// The power model (METHOD.md sections 2 and 12).
    #[serde(default)]
    pub power: PowerInfo,
    /// How the runs were evaluated (METHOD.md section 11).
    #[serde(default)]
    pub evaluation: Option<EvaluationInfo>,
    /// Omniscient mean net power (kW).
    pub omniscient_kw: f64,
    /// The export limit the loops flew under (METHOD.md 14), and whether
    /// they planned cap-blind; absent without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub export_limit: Option<ExportLimitInfo>,
    /// Whether the loops planned cap-blind (METHOD.md 14); absent unless so.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub cap_blind: bool,
    /// One row per sensor and planner.
    pub rows: Vec<CompareRow>,
    /// Planner/objective pairs left out, with the reason.
    pub skipped: Vec<String>,
}

/// Runs the comparison over `record` with `params`: for each sensor and
/// planner, the season simulator with an observer that solves DP beside the
/// planner at every epoch. Sections 1-10: [`compare_evaluated`] with
/// `Evaluation::default()`.
pub fn compare(record: &Record, params: &Params, options: &CompareOptions) -> Result<CompareReport, RunError> {
    compare_evaluated(record, params, options, &Evaluation::default())
}

/// As [`compare`], under `evaluation` (METHOD.md section 11): every closed
/// loop runs over the evaluated part, with its `Sigma` and forecast.
pub fn compare_evaluated(
    record: &Record,
    params: &Params,
    options: &CompareOptions,
    evaluation: &Evaluation,
) -> Result<CompareReport, RunError> {
    compare_capped(record, params, options, evaluation, &ExportLimit::None, false)
}

/// As [`compare_evaluated`], under the export limit `limit` over the whole
/// record (METHOD.md 14): every closed loop and the omniscient optimum fly
/// under the cap, the planners planning with it or, `blind`, without.
pub fn compare_capped(
    record: &Record,
    params: &Params,
    options: &CompareOptions,
    evaluation: &Evaluation,
    limit: &ExportLimit,
    blind: bool,
) -> Result<CompareReport, RunError> {
    options.objective.validate()?;
    // One resampled series per closed loop, and the omniscient optimum.
    let setup = evaluation
        .prepare_resampled(record, params, &|_| options.sensors.len() * options.planners.len() + 1)?
        .with_export_limit(limit.clone(), blind)?;
    let grid = &setup.grid;
    let omni = setup.omniscient().mean_power_kw();
    let k_count = setup.test.intervals();
    // Every planner's season checked before the first one runs.
    let skips = |kind| matches!(kind, PlannerKind::Continuous { .. }) && options.objective != Objective::ExpectedEnergy;
    for &kind in options.planners.iter().filter(|&&k| !skips(k)) {
        setup.check_season_work(kind)?;
    }
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for &sensor in &options.sensors {
        for &kind in &options.planners {
            if skips(kind) {
                skipped.push(format!("{kind} with {} ({sensor}): expected energy only", options.objective));
                continue;
            }
            let policy = setup.policy(sensor, options.objective, kind)?;
            let (mut differs, mut gap, mut ties, mut warnings) = (0, 0.0f64, 0, 0);
            let (mut solve_ms, mut forecast_ms) = (Vec::new(), Vec::new());
            let trajectory = setup.simulate_observed(&policy, &mut |e| {
                forecast_ms.push(e.forecast_s * 1e3);
                solve_ms.push(e.solve_s * 1e3);
                let reference = dp::solve(grid, e.rewards, e.a_t);
                differs += (e.solution.first() != reference.path[0]) as usize;
                let value = e.solution.plan.value;
                gap = gap.max((value - reference.value).abs() / reference.value.abs().max(1.0));
                ties += e.solution.plan.tie as usize;
                warnings += e.solution.warning().is_some() as usize;
            })?;
            let metrics = trajectory.metrics(omni);
            // `Season::new` guarantees one epoch at least.
            let (med, p99) = quantiles(solve_ms, 0.99).unwrap_or_default();
            let (f_med, _) = quantiles(forecast_ms, 0.99).unwrap_or_default();
            rows.push(CompareRow {
                sensor,
                planner: kind.to_string(),
                mean_power_kw: metrics.mean_power_kw,
                ratio: metrics.ratio,
                p1_curtailed_kw: metrics.p1_curtailed_kw,
                epochs: k_count.saturating_sub(1),
                first_move_differs: differs,
                max_rel_gap: gap,
                ties,
                warnings,
                solve_ms_median: med,
                solve_ms_p99: p99,
                forecast_ms_median: f_med,
                ci95: setup.ci95(&trajectory),
            });
        }
    }
    Ok(CompareReport {
        source: record.source.clone(),
        objective: options.objective,
        intervals: k_count,
        power: params.power.info(),
        evaluation: Some(setup.info()),
        omniscient_kw: omni,
        export_limit: setup.test_limit().info(),
        cap_blind: blind && !limit.is_none(),
        rows,
        skipped,
    })
}
