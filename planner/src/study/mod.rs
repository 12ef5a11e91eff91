//! The study of METHOD.md section 8: nine sensor x objective scenarios, the
//! UCB alpha sweep per sensor, the three baselines, the headline findings of
//! the reference study checked on the record at hand, and the report files
//! (`study.json`, `study.csv`, three SVG figures). Under the options of
//! METHOD.md section 11 ([`Evaluation`]) every run is evaluated on the test
//! part, and every mean power and finding has a bootstrap interval.

mod cap;
mod findings;
mod forecasts;

pub use cap::CapComparison;

pub use findings::{band, Band, Basis, Finding, FindingPart, Verdict, BANDS};
use findings::{findings, Sample};
pub use forecasts::{run_forecasts, ForecastComparison, ForecastStudy, ScenarioSkill, StrategyPower};

use crate::bootstrap::{interval95, Bootstrap};
use crate::cap::{ExportLimit, ExportLimitInfo};
use crate::config::Params;
use crate::evaluation::{net, Evaluation, EvaluationInfo, Setup};
use crate::limits;
use crate::objective::Objective;
use crate::plant::capped_power;
use crate::power::PowerInfo;
use crate::record::{Record, Wind};
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::sim::{self, Metrics, Policy, Tally, Trajectory};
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
    /// 95 % bootstrap interval of the mean net power (`null` without the bootstrap).
    pub ci95: Option<[f64; 2]>,
}

/// The baselines.
#[derive(Debug, Clone, Serialize)]
pub struct Baselines {
    /// Exact optimum with perfect knowledge (over the evaluated part).
    pub omniscient: Baseline,
    /// Best fixed altitude, chosen on the evaluated part (hindsight).
    pub fixed_best: Baseline,
    /// Worst fixed altitude, chosen on the evaluated part (hindsight).
    pub fixed_worst: Baseline,
    /// With a split: the best fixed altitude of the training part, flown over the test part.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fixed_trained_best: Option<Baseline>,
    /// With a split: the worst fixed altitude of the training part, flown over the test part.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fixed_trained_worst: Option<Baseline>,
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
    /// 95 % bootstrap interval of the mean net power.
    pub ci95: Option<[f64; 2]>,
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
    /// 95 % bootstrap interval of the mean net power.
    pub ci95: Option<[f64; 2]>,
}

/// The whole study's results.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    /// The record.
    pub record: RecordInfo,
    /// Parameters used.
    pub params: Params,
    /// The power model (METHOD.md sections 2 and 12).
    pub power: PowerInfo,
    /// Horizon solver used.
    pub planner: PlannerKind,
    /// How the runs were evaluated (METHOD.md section 11).
    pub evaluation: EvaluationInfo,
    /// `[[hh, ht], [ht, tt]]`: the whole record's, the training part's, or
    /// with online `Sigma` the last epoch's `Sigma_{K-1}`.
    pub sigma: [[f64; 2]; 2],
    /// Baselines.
    pub baselines: Baselines,
    /// The nine scenarios (UCB at its best alpha per sensor).
    pub scenarios: Vec<Scenario>,
    /// Every point of the UCB sweep.
    pub ucb_sweep: Vec<SweepPoint>,
    /// The reference study's claims, checked.
    pub findings: Vec<Finding>,
    /// The export limit the runs flew under (METHOD.md 14); absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub export_limit: Option<ExportLimitInfo>,
    /// Under an export limit: the nine scenarios planned cap-blind (UCB at
    /// the best alpha of their own sweep) and curtailed; empty without one.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cap_blind_scenarios: Vec<Scenario>,
    /// Under an export limit: per sensor, the best cap-aware strategy
    /// against the best cap-blind one; empty without one.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cap_comparison: Vec<CapComparison>,
    /// Wall time of the computation (s).
    pub wall_time_s: f64,
    /// The trajectories of the omniscient optimum and of the nine
    /// scenarios by name (`omniscient`, `sensor/objective`), over the first
    /// [`FIGURE_S`] of the evaluated part, for the figures: the study keeps
    /// no run's whole trajectory.
    #[serde(skip)]
    pub trajectories: Vec<(String, Trajectory)>,
    /// The wind on the operating gates over the first [`FIGURE_S`] of the
    /// evaluated part, for the figures.
    #[serde(skip)]
    pub wind: Wind,
}

/// How much of the evaluated part the report keeps for the figures (s):
/// one week.
pub const FIGURE_S: f64 = 7.0 * 86_400.0;

/// Parses a sweep `start:stop:step` (inclusive), e.g. `0.50:0.99:0.01`.
/// The number of alphas is counted before any is built and bounded by
/// [`limits::MAX_ALPHAS`]; each alpha is rounded to 1e-12 (so that
/// `0.5 + 4 * 0.01` prints and compares as 0.54) and must stay in `(0, 1]`.
pub fn parse_alphas(spec: &str) -> Result<Vec<f64>, RunError> {
    let bad = |expected| RunError::Option { name: "alphas", value: spec.to_string(), expected };
    let form = "start:stop:step with 0 < start <= stop <= 1 and a finite step > 0";
    let parts: Vec<f64> =
        spec.split(':').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad(form))?;
    let [a, b, d] = parts[..] else { return Err(bad(form)) };
    if !(a > 0.0 && a <= b && b <= 1.0 && d > 0.0 && d.is_finite()) {
        return Err(bad(form));
    }
    let count = ((b - a) / d + 1e-9).floor() + 1.0;
    if count > limits::MAX_ALPHAS as f64 {
        return Err(RunError::Limit {
            name: "alphas",
            value: spec.to_string(),
            what: "the number of alphas",
            count,
            limit: limits::MAX_ALPHAS as u64,
        });
    }
    let alphas: Vec<f64> = (0..count as usize).map(|k| ((a + k as f64 * d) * 1e12).round() / 1e12).collect();
    if alphas[0] <= 0.0 {
        return Err(bad("alphas of at least 1e-12 (each alpha is rounded to 1e-12)"));
    }
    Ok(alphas)
}

/// The default sweep `0.50, 0.51, ..., 0.99`.
pub fn default_alphas() -> Vec<f64> {
    parse_alphas("0.50:0.99:0.01").expect("valid default")
}

/// How a study computes: how many threads of computation its three
/// sensors' runs share, and a progress callback.
#[derive(Clone, Copy)]
pub struct Execution<'a> {
    /// Threads of computation, the calling thread among them: 1 to
    /// [`sim::MAX_THREADS`]. With 1 the sensors run one after another in
    /// the calling thread, which is what a worker of a sweep wants: one
    /// thread of computation per core. With more, the three sensors'
    /// seasons run side by side and a thread with no season to take helps
    /// decide another's runs ([`sim::seasons_flown_unobserved`]). The
    /// results do not depend on it.
    pub threads: usize,
    /// Called once per epoch of each sensor's runs.
    pub tick: &'a (dyn Fn() + Sync),
}

/// What `threads` accepts, in words (for the error).
const THREADS_EXPECTED: &str = "1 to 16";
const _: () = assert!(sim::MAX_THREADS == 16, "THREADS_EXPECTED names sim::MAX_THREADS");

impl Default for Execution<'_> {
    /// One thread per sensor, no progress.
    fn default() -> Self {
        Execution { threads: Sensor::ALL.len(), tick: &|| {} }
    }
}

/// What a study is of: the record and its identity, the model, the UCB
/// alphas, the planner, the evaluation options (METHOD.md 11 and 13) and
/// the export limit (METHOD.md 14, over the whole record). Every study
/// entry point ([`run`], [`run_forecasts`]) takes one.
#[derive(Debug, Clone)]
pub struct StudyInput<'a> {
    /// The wind record.
    pub record: &'a Record,
    /// SHA-256 of the record file's bytes, hex (reported, not checked).
    pub sha256: String,
    /// The model's parameters.
    pub params: &'a Params,
    /// The UCB sweep's alphas (at least one).
    pub alphas: &'a [f64],
    /// The horizon solver.
    pub planner: PlannerKind,
    /// The evaluation options; `Evaluation::default()` is sections 1-10.
    pub evaluation: Evaluation,
    /// The export limit; [`ExportLimit::None`] by default.
    pub limit: ExportLimit,
}

impl<'a> StudyInput<'a> {
    /// The study of sections 1-10 of `record` under `params` with `alphas`:
    /// the DP planner, the default evaluation, no export limit, no SHA-256.
    pub fn new(record: &'a Record, params: &'a Params, alphas: &'a [f64]) -> Self {
        StudyInput {
            record,
            sha256: String::new(),
            params,
            alphas,
            planner: PlannerKind::Dp,
            evaluation: Evaluation::default(),
            limit: ExportLimit::None,
        }
    }

    /// The same study, reporting `sha256` as the record's.
    pub fn with_sha256(self, sha256: String) -> Self {
        StudyInput { sha256, ..self }
    }

    /// The same study, planned by `planner`.
    pub fn with_planner(self, planner: PlannerKind) -> Self {
        StudyInput { planner, ..self }
    }

    /// The same study under `evaluation`.
    pub fn with_evaluation(self, evaluation: Evaluation) -> Self {
        StudyInput { evaluation, ..self }
    }

    /// The same study under the export limit `limit`.
    pub fn with_export_limit(self, limit: ExportLimit) -> Self {
        StudyInput { limit, ..self }
    }
}

/// The runs of one sensor, in order: EE, PI, then UCB at every alpha.
const EE: usize = 0;
const PI: usize = 1;
const UCB0: usize = 2;

/// Runs the study of `input` (METHOD.md sections 8, 11 and 14): every
/// sensor with EE, PI and the UCB sweep in lockstep (sensors in parallel as
/// `execution` allows), the baselines over the evaluated part, and the
/// bootstrap intervals of every mean power and finding. Under an export
/// limit every run and baseline flies under the cap, and the nine
/// scenarios run twice, cap-aware and cap-blind, for the comparison of
/// their best strategies per sensor ([`CapComparison`]).
pub fn run(input: &StudyInput, execution: &Execution) -> Result<StudyReport, RunError> {
    Ok(study_runs(input, execution)?.0)
}

/// What a study keeps of its runs beyond its report, for a study of
/// several forecasts (METHOD.md 13.4): per sensor (in `Sensor::ALL` order),
/// every run's mean net power and bootstrap means (EE, PI, then UCB at
/// every alpha), and the setup.
pub(crate) struct Runs {
    pub(crate) power: Vec<Vec<f64>>,
    pub(crate) resampled: Vec<Vec<Option<Vec<f64>>>>,
    pub(crate) setup: Setup,
}

/// [`run`] with what it keeps of its runs.
pub(crate) fn study_runs(input: &StudyInput, execution: &Execution) -> Result<(StudyReport, Runs), RunError> {
    let StudyInput { record, ref sha256, params, alphas, planner, ref evaluation, ref limit } = *input;
    let started = std::time::Instant::now();
    if alphas.is_empty() {
        return Err(RunError::Option { name: "alphas", value: String::new(), expected: "at least one alpha" });
    }
    if !(1..=sim::MAX_THREADS).contains(&execution.threads) {
        return Err(RunError::Option {
            name: "threads",
            value: execution.threads.to_string(),
            expected: THREADS_EXPECTED,
        });
    }
    let tick = execution.tick;
    // Resampled: every run, each gate's hold power (the hindsight fixed
    // altitude is re-chosen on each resample), the five baselines and the PI
    // moves' numerators and denominators.
    // Under an export limit the runs are flown twice (cap-aware and -blind).
    let ways = if limit.is_none() { 1 } else { 2 };
    let series = |gates: usize| ways * Sensor::ALL.len() * (UCB0 + alphas.len()) + gates + 5 + 4;
    let setup = evaluation.prepare_resampled(record, params, &series)?.with_export_limit(limit.clone(), false)?;
    let grid = &setup.grid;
    let omni = setup.omniscient();
    let omni_kw = omni.mean_power_kw();
    let (best_gate, best) = setup.fixed_hindsight(true);
    let (worst_gate, worst) = setup.fixed_hindsight(false);
    let trained_best = setup.fixed_trained(true);
    let trained_worst = setup.fixed_trained(false);

    // The figures' intervals: the first week, as the heat map draws it.
    let keep = ((FIGURE_S / params.tau_s).round() as usize).min(setup.test.intervals());
    let mut objectives = vec![Objective::ExpectedEnergy, Objective::ProbabilityOfImprovement];
    objectives.extend(alphas.iter().map(|&alpha| Objective::Ucb { alpha }));
    let sensor_policies_of = |sensor: Sensor, blind: bool| {
        objectives
            .iter()
            .map(|&o| Ok(setup.policy(sensor, o, planner)?.with_export_limit(setup.test_limit(), blind)))
            .collect::<Result<Vec<_>, RunError>>()
    };
    let sensor_policies = |sensor: Sensor| sensor_policies_of(sensor, false);
    // Each sensor's runs in lockstep (they share each epoch's forecasts).
    // The three lockstep seasons share nothing: on one thread they run one
    // after another (each sensor's policies built only for its season),
    // on more side by side, the threads helping with one another's groups
    // of runs.
    let boot = setup.bootstrap.as_ref();
    let (test, p) = (&setup.test, &setup.params);
    let tallies = |policies: &[Policy]| -> Vec<Tally> { policies.iter().map(|_| setup.tally(keep)).collect() };
    let seasons = |policies: &[Vec<Policy>], threads: usize| -> Result<Vec<Vec<Tally>>, RunError> {
        let mut per_sensor: Vec<Vec<Tally>> = policies.iter().map(|p| tallies(p)).collect();
        let mut flown: Vec<_> = per_sensor
            .iter_mut()
            .map(|tallies| move |run: usize, _: usize, gate: usize| tallies[run].fly(p, grid, test, boot, gate))
            .collect();
        let mut units: Vec<sim::Unit<'_>> =
            policies.iter().zip(&mut flown).map(|(policies, flown)| sim::Unit { policies, flown }).collect();
        sim::seasons_flown_unobserved(&mut units, test, setup.schedule(), threads, tick)?;
        drop(units);
        drop(flown);
        Ok(per_sensor)
    };
    let all_sensors = |policies_of: &dyn Fn(Sensor) -> Result<Vec<Policy>, RunError>| {
        if execution.threads == 1 {
            let mut per_sensor = Vec::new();
            for sensor in Sensor::ALL {
                per_sensor.extend(seasons(&[policies_of(sensor)?], 1)?);
            }
            Ok::<_, RunError>(per_sensor)
        } else {
            let policies = Sensor::ALL.into_iter().map(policies_of).collect::<Result<Vec<_>, _>>()?;
            seasons(&policies, execution.threads)
        }
    };
    let per_sensor: Vec<Vec<Tally>> = all_sensors(&sensor_policies)?;
    let per_sensor_blind: Vec<Vec<Tally>> =
        if limit.is_none() { Vec::new() } else { all_sensors(&|sensor| sensor_policies_of(sensor, true))? };

    // Every run's resampled mean powers (the same blocks for all: paired).
    let boot = setup.bootstrap.as_ref();
    let resampled = |t: &Tally| boot.map(|b| b.means_of_sums(t.net_block_sums()));
    let per_sensor_means: Vec<Vec<Option<Vec<f64>>>> =
        per_sensor.iter().map(|runs| runs.iter().map(resampled).collect()).collect();
    let ci = |m: &Option<Vec<f64>>| m.as_deref().and_then(interval95);

    let mut scenarios = Vec::new();
    let mut ucb_sweep = Vec::new();
    let week = Wind { x: setup.test.x[..keep * setup.test.n].to_vec(), n: setup.test.n };
    let test_limit = setup.test_limit();
    let figure =
        |gates: &[usize]| Trajectory::evaluate_capped(params, grid, &week, &test_limit, gates[..keep].to_vec());
    let mut trajectories = vec![("omniscient".to_string(), figure(&omni.gates))];
    for ((sensor, runs), means) in Sensor::ALL.into_iter().zip(&per_sensor).zip(&per_sensor_means) {
        for (k, t) in runs[UCB0..].iter().enumerate() {
            let p = t.mean_power_kw();
            ucb_sweep.push(SweepPoint { sensor, alpha: alphas[k], mean_power_kw: p, ci95: ci(&means[UCB0 + k]) });
        }
        for (scenario, run) in sensor_scenarios(sensor, runs, means, alphas, omni_kw) {
            trajectories.push((format!("{sensor}/{}", scenario.objective), figure(runs[run].head())));
            scenarios.push(scenario);
        }
    }
    let (cap_blind_scenarios, cap_comparison) = if limit.is_none() {
        (Vec::new(), Vec::new())
    } else {
        let blind_means: Vec<Vec<Option<Vec<f64>>>> =
            per_sensor_blind.iter().map(|runs| runs.iter().map(resampled).collect()).collect();
        let blind: Vec<Scenario> = Sensor::ALL
            .into_iter()
            .zip(&per_sensor_blind)
            .zip(&blind_means)
            .flat_map(|((sensor, runs), means)| sensor_scenarios(sensor, runs, means, alphas, omni_kw))
            .map(|(scenario, _)| scenario)
            .collect();
        let comparison =
            cap::compare(&scenarios, &blind, &per_sensor_means, &blind_means, setup.test.intervals(), params.tau_s);
        (blind, comparison)
    };
    let baseline = |t: &Trajectory, gate: Option<usize>| Baseline {
        metrics: t.metrics(omni_kw),
        altitude_m: gate.map(|g| grid.heights_m()[g]),
        ci95: setup.ci95(t),
    };
    let baselines = Baselines {
        omniscient: baseline(&omni, None),
        fixed_best: baseline(&best, Some(best_gate)),
        fixed_worst: baseline(&worst, Some(worst_gate)),
        fixed_trained_best: trained_best.as_ref().map(|(g, t)| baseline(t, Some(*g))),
        fixed_trained_worst: trained_worst.as_ref().map(|(g, t)| baseline(t, Some(*g))),
    };

    // The findings: on the study's numbers, and on each resample. With a
    // split the fixed altitude they compare against is the trained one.
    let epochs = setup.test.intervals().saturating_sub(1).max(1) as f64;
    let moves = [0, 1].map(|j| per_sensor[j][PI].metrics(omni_kw).moves);
    let fixed_run = trained_best.as_ref().map_or(&best, |(_, t)| t);
    let point = Sample {
        ee: [0, 1, 2].map(|j| per_sensor[j][EE].mean_power_kw()),
        pi: [0, 1, 2].map(|j| per_sensor[j][PI].mean_power_kw()),
        sweep: [0, 1, 2].map(|j| per_sensor[j][UCB0..].iter().map(Tally::mean_power_kw).collect()),
        fixed: fixed_run.mean_power_kw(),
        pi_moves: moves.map(|m| m as f64 / epochs),
    };
    let resamples = match boot {
        None => Vec::new(),
        Some(b) => resample_findings(b, &setup, &per_sensor, &per_sensor_means, trained_best.as_ref().map(|x| &x.1)),
    };
    let short = setup.under_a_day().then(|| {
        format!(
            "fewer than one day evaluated: {} intervals, a day is {}",
            setup.test.intervals(),
            crate::bootstrap::day_block(params.tau_s)
        )
    });
    let findings = findings(&point, moves, alphas, &resamples, short.as_deref());
    let sigma = setup.sigma;
    let power = per_sensor.iter().map(|runs| runs.iter().map(Tally::mean_power_kw).collect()).collect();
    let report = StudyReport {
        record: RecordInfo {
            path: record.source.clone(),
            sha256: sha256.clone(),
            intervals: record.intervals(),
            gates_m: grid.heights_m().to_vec(),
        },
        params: params.clone(),
        power: params.power.info(),
        planner,
        evaluation: setup.info(),
        sigma: [[sigma.hh, sigma.ht], [sigma.ht, sigma.tt]],
        baselines,
        scenarios,
        ucb_sweep,
        findings,
        export_limit: setup.test_limit().info(),
        cap_blind_scenarios,
        cap_comparison,
        wall_time_s: started.elapsed().as_secs_f64(),
        trajectories,
        wind: week,
    };
    Ok((report, Runs { power, resampled: per_sensor_means, setup }))
}

/// The three scenarios of one sensor's runs (EE, PI, then UCB at every
/// alpha): EE, UCB at the best alpha (ties: the smallest) and PI, each
/// with its run's index.
fn sensor_scenarios(
    sensor: Sensor,
    runs: &[Tally],
    means: &[Option<Vec<f64>>],
    alphas: &[f64],
    omni_kw: f64,
) -> Vec<(Scenario, usize)> {
    let sweep: Vec<f64> = runs[UCB0..].iter().map(Tally::mean_power_kw).collect();
    let mut best_k = 0;
    for (k, &p) in sweep.iter().enumerate() {
        if p > sweep[best_k] {
            best_k = k;
        }
    }
    [
        ("expected_energy", None, EE),
        ("ucb", Some(alphas[best_k]), UCB0 + best_k),
        ("probability_of_improvement", None, PI),
    ]
    .into_iter()
    .map(|(objective, alpha, run)| {
        let metrics = runs[run].metrics(omni_kw);
        let ci95 = means[run].as_deref().and_then(interval95);
        (Scenario { sensor, objective, alpha, metrics, ci95 }, run)
    })
    .collect()
}

/// One [`Sample`] per bootstrap resample. The fixed altitude is `trained`
/// (resampled only) with a split, else re-chosen on each resample among
/// all gates by its resampled mean hold power (ties: the lower gate).
fn resample_findings(
    boot: &Bootstrap,
    setup: &Setup,
    per_sensor: &[Vec<Tally>],
    means: &[Vec<Option<Vec<f64>>>],
    trained: Option<&Trajectory>,
) -> Vec<Sample> {
    let r_count = boot.resamples();
    let m = |j: usize, run: usize| means[j][run].as_deref().expect("resampled with the bootstrap");
    let fixed: Vec<f64> = match trained {
        Some(t) => boot.means(&net(t)),
        None => {
            let (params, test, limit) = (&setup.params, &setup.test, setup.test_limit());
            let gates: Vec<Vec<f64>> = (0..setup.grid.len())
                .map(|i| {
                    let h = setup.grid.heights_m()[i];
                    let hold: Vec<f64> = (0..test.intervals())
                        .map(|k| capped_power(params, 0.0, test.at(k, i), h, limit.at(k)))
                        .collect();
                    boot.means(&hold)
                })
                .collect();
            (0..r_count).map(|r| gates.iter().map(|g| g[r]).fold(f64::NEG_INFINITY, f64::max)).collect()
        }
    };
    let epoch_series: Vec<f64> = (0..setup.test.intervals()).map(|k| if k == 0 { 0.0 } else { 1.0 }).collect();
    let epoch_sums = boot.block_sums(&epoch_series);
    let pi_moves: Vec<Vec<f64>> =
        (0..2).map(|j| boot.ratios_of_sums(per_sensor[j][PI].moved_block_sums(), &epoch_sums)).collect();
    let alphas = per_sensor[0].len() - UCB0;
    (0..r_count)
        .map(|r| Sample {
            ee: [0, 1, 2].map(|j| m(j, EE)[r]),
            pi: [0, 1, 2].map(|j| m(j, PI)[r]),
            sweep: [0, 1, 2].map(|j| (0..alphas).map(|a| m(j, UCB0 + a)[r]).collect()),
            fixed: fixed[r],
            pi_moves: [pi_moves[0][r], pi_moves[1][r]],
        })
        .collect()
}
