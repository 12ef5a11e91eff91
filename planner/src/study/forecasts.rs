//! A study of several forecasts (METHOD.md 13.4): the study of section 8
//! once per model, each judged on its own scenarios and sweep, the same
//! bootstrap resamples for all (paired across models too); the comparison
//! of each sensor's best strategy under each model, the two findings
//! beyond the paper, and the forecast skill of 13.3 for every scenario.

use super::findings::{argmax, judge, Band, Finding, Verdict};
use super::{study_runs, Execution, Runs, StudyInput, StudyReport, EE, PI, UCB0};
use crate::bootstrap::interval95;
use crate::evaluation::Evaluation;
use crate::forecast::skill::{LeadSkill, SkillTally};
use crate::forecast::ForecastModel;
use crate::objective::Objective;
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::sim;
use crate::solve::PlannerKind;
use serde::Serialize;

/// One sensor's best strategy under one model.
#[derive(Debug, Clone, Serialize)]
pub struct StrategyPower {
    /// The model.
    pub forecast: ForecastModel,
    /// The best strategy on the study's numbers: `expected_energy`,
    /// `probability_of_improvement` or `ucb(alpha)`.
    pub strategy: String,
    /// Its mean net power (kW).
    pub mean_power_kw: f64,
    /// 95 % interval of the best strategy's power, the best strategy
    /// re-chosen on each resample among EE, PI and every swept alpha.
    pub ci95: Option<[f64; 2]>,
}

/// Per sensor, the best strategy under each model (METHOD.md 13.4).
#[derive(Debug, Clone, Serialize)]
pub struct ForecastComparison {
    /// The sensor.
    pub sensor: Sensor,
    /// One per model, in the study's order.
    pub models: Vec<StrategyPower>,
}

/// The forecast skill of one scenario under one model (METHOD.md 13.3).
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioSkill {
    /// The model.
    pub forecast: ForecastModel,
    /// The sensor.
    pub sensor: Sensor,
    /// The objective (`expected_energy`, `ucb`, `probability_of_improvement`).
    pub objective: &'static str,
    /// UCB's best alpha (`None` unless UCB).
    pub alpha: Option<f64>,
    /// RMSE and CRPS per lead.
    pub leads: Vec<LeadSkill>,
}

/// The study of several forecasts: each model's study (the first of which,
/// when it is persistence, is `awe study`'s bit for bit), the comparison,
/// the two findings (absent unless the models hold persistence and gpkf),
/// the skill table.
#[derive(Debug, Clone, Serialize)]
pub struct ForecastStudy {
    /// The models, in the order asked for.
    pub forecasts: Vec<ForecastModel>,
    /// Each model's study, in that order (with its fitted values in
    /// `evaluation.fitted`).
    pub studies: Vec<StudyReport>,
    /// Per sensor, the best strategy under each model.
    pub comparison: Vec<ForecastComparison>,
    /// GP-KF against persistence (METHOD.md 13.4).
    pub findings: Vec<Finding>,
    /// Every model's skill for each of its nine scenarios.
    pub skill: Vec<ScenarioSkill>,
    /// Wall time of the whole computation (s).
    pub wall_time_s: f64,
}

/// Sensor indices in `Sensor::ALL`.
const SINGLE: usize = 0;
const REMOTE: usize = 2;

/// Each sensor's best power on one sample: the largest over its runs.
fn best(power: &[f64]) -> f64 {
    power.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The name of a run of a sensor's study (EE, PI, then UCB at each alpha).
fn strategy(run: usize, alphas: &[f64]) -> String {
    match run {
        EE => "expected_energy".to_string(),
        PI => "probability_of_improvement".to_string(),
        k => format!("ucb({:.2})", alphas[k - UCB0]),
    }
}

/// Every resample's best power of sensor `j` (`None` without the bootstrap).
fn resampled_best(runs: &Runs, j: usize) -> Option<Vec<f64>> {
    let means: Vec<&[f64]> = runs.resampled[j].iter().map(|m| m.as_deref()).collect::<Option<_>>()?;
    let r_count = means.first()?.len();
    Some((0..r_count).map(|r| means.iter().map(|m| m[r]).fold(f64::NEG_INFINITY, f64::max)).collect())
}

/// The study of METHOD.md 13.4 over `forecasts` (persistence, shear,
/// gpkf; each once), each under `input`'s evaluation with its model: see
/// [`ForecastStudy`]. An export limit does not combine with it.
pub fn run_forecasts(
    input: &StudyInput,
    forecasts: &[ForecastModel],
    execution: &Execution,
) -> Result<ForecastStudy, RunError> {
    let StudyInput { alphas, planner, ref evaluation, .. } = *input;
    let started = std::time::Instant::now();
    let listed =
        |m: &ForecastModel| matches!(m, ForecastModel::Persistence | ForecastModel::Shear | ForecastModel::Gpkf);
    let unique = forecasts.iter().enumerate().all(|(i, m)| !forecasts[..i].contains(m));
    if forecasts.is_empty() || !forecasts.iter().all(listed) || !unique {
        return Err(RunError::Option {
            name: "forecasts",
            value: forecasts.iter().map(|m| m.name()).collect::<Vec<_>>().join(","),
            expected: "one or more of persistence, shear and gpkf, each once (memory does not combine with them)",
        });
    }
    if !input.limit.is_none() {
        // Section 13.4 compares forecasts on the uncapped power; under a
        // cap each study would run twice (14).
        return Err(RunError::Option {
            name: "forecasts",
            value: forecasts.iter().map(|m| m.name()).collect::<Vec<_>>().join(","),
            expected: "no export limit beside it (study the forecasts, or the export limit, one at a time)",
        });
    }
    let mut studies = Vec::new();
    let mut runs = Vec::new();
    for &forecast in forecasts {
        let evaluation = Evaluation { forecast, fitted_given: None, ..evaluation.clone() };
        let (report, r) = study_runs(&StudyInput { evaluation, ..input.clone() }, execution)?;
        studies.push(report);
        runs.push(r);
    }
    let comparison = Sensor::ALL
        .into_iter()
        .enumerate()
        .map(|(j, sensor)| ForecastComparison {
            sensor,
            models: forecasts
                .iter()
                .zip(&runs)
                .map(|(&forecast, r)| StrategyPower {
                    forecast,
                    strategy: strategy(argmax(&r.power[j]), alphas),
                    mean_power_kw: best(&r.power[j]),
                    ci95: resampled_best(r, j).as_deref().and_then(interval95),
                })
                .collect(),
        })
        .collect();
    let at = |m| forecasts.iter().position(|&f| f == m);
    let findings = match (at(ForecastModel::Persistence), at(ForecastModel::Gpkf)) {
        (Some(p), Some(g)) => gpkf_findings(&runs[p], &runs[g]),
        _ => Vec::new(),
    };
    let mut skill = Vec::new();
    for ((&forecast, study), r) in forecasts.iter().zip(&studies).zip(&runs) {
        skill.extend(scenario_skill(forecast, study, r, planner)?);
    }
    Ok(ForecastStudy {
        forecasts: forecasts.to_vec(),
        studies,
        comparison,
        findings,
        skill,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// The two findings of METHOD.md 13.4 from persistence's runs and the
/// GP-KF's (the same test part, so the same resamples).
fn gpkf_findings(persistence: &Runs, gpkf: &Runs) -> Vec<Finding> {
    let setup = &persistence.setup;
    let short = setup.under_a_day().then(|| {
        format!(
            "fewer than one day evaluated: {} intervals, a day is {}",
            setup.test.intervals(),
            crate::bootstrap::day_block(setup.params.tau_s)
        )
    });
    let [p_single, g_single] = [persistence, gpkf].map(|r| best(&r.power[SINGLE]));
    let [p_remote, g_remote] = [persistence, gpkf].map(|r| best(&r.power[REMOTE]));
    let d = (g_single - p_single) / p_single.abs();
    let g = (g_remote - g_single) - (p_remote - p_single);
    let resampled = |j| [persistence, gpkf].map(|r| resampled_best(r, j));
    let ([Some(ps), Some(gs)], [Some(pr), Some(gr)]) = (resampled(SINGLE), resampled(REMOTE)) else {
        return build(d, None, g, None, [p_single, g_single, p_remote, g_remote], short);
    };
    let ds: Vec<f64> = ps.iter().zip(&gs).map(|(p, g)| (g - p) / p.abs()).filter(|x| x.is_finite()).collect();
    let gs_: Vec<f64> = (0..ps.len()).map(|r| (gr[r] - gs[r]) - (pr[r] - ps[r])).collect();
    build(d, interval95(&ds), g, interval95(&gs_), [p_single, g_single, p_remote, g_remote], short)
}

/// The two findings from their values and intervals (`powers`: single
/// under persistence and GP-KF, remote under both).
fn build(
    d: f64,
    d_ci: Option<[f64; 2]>,
    g: f64,
    g_ci: Option<[f64; 2]>,
    [p_single, g_single, p_remote, g_remote]: [f64; 4],
    short: Option<String>,
) -> Vec<Finding> {
    let positive = Band { lo: Some(0.0), hi: None, strict_lo: true, strict_hi: false, slack: 0.0 };
    let negative = Band { lo: None, hi: Some(0.0), strict_lo: false, strict_hi: true, slack: 0.0 };
    let d_reason = short.clone().or_else(|| (p_single == 0.0).then(|| "reference power is zero".to_string()));
    let pct = |x: f64| if x.is_finite() { format!("{:+.1}%", 100.0 * x) } else { "n/a".to_string() };
    let one = |claim: &str, measured: String, band: Band, value: f64, ci: Option<[f64; 2]>, reason: Option<String>| {
        let (verdict, basis, reason) = judge(band, value, ci, reason.as_deref());
        let assessed = verdict != Verdict::NotAssessable;
        Finding {
            claim: claim.to_string(),
            measured,
            verdict,
            holds: verdict == Verdict::Holds,
            basis,
            reason,
            band: [band.lo, band.hi],
            value: assessed.then_some(value),
            ci95: if assessed { ci } else { None },
            parts: Vec::new(),
        }
    };
    vec![
        one(
            "GP-KF improves the single sensor (best strategy)",
            format!("single {g_single:.3} kW under gpkf vs {p_single:.3} kW under persistence: {}", pct(d)),
            positive,
            d,
            d_ci,
            d_reason,
        ),
        one(
            "GP-KF narrows the gap between the remote and the single sensor (best strategies)",
            format!(
                "remote - single: {:.3} kW under gpkf vs {:.3} kW under persistence: {g:+.3} kW",
                g_remote - g_single,
                p_remote - p_single
            ),
            negative,
            g,
            g_ci,
            short,
        ),
    ]
}

/// The skill of each of a study's nine scenarios (METHOD.md 13.3): each
/// scenario's controller flown again alone over the evaluated part (the
/// same trajectory as in the study's lockstep), every forecast scored.
fn scenario_skill(
    forecast: ForecastModel,
    study: &StudyReport,
    runs: &Runs,
    planner: PlannerKind,
) -> Result<Vec<ScenarioSkill>, RunError> {
    let setup = &runs.setup;
    let mut out = Vec::new();
    for sc in &study.scenarios {
        let objective = match sc.objective {
            "expected_energy" => Objective::ExpectedEnergy,
            "probability_of_improvement" => Objective::ProbabilityOfImprovement,
            _ => Objective::Ucb { alpha: sc.alpha.expect("a UCB scenario has its alpha") },
        };
        let policy = setup.policy(sc.sensor, objective, planner)?;
        let mut tally = SkillTally::new(setup.params.horizon);
        let test = &setup.test;
        sim::season(std::slice::from_ref(&policy), test, setup.schedule(), &|| {}, &mut |view| {
            tally.add_forecast(view.evaluator.forecast(), test, view.k);
        })?;
        out.push(ScenarioSkill {
            forecast,
            sensor: sc.sensor,
            objective: sc.objective,
            alpha: sc.alpha,
            leads: tally.skill(),
        });
    }
    Ok(out)
}
