//! Honest evaluation (METHOD.md section 11): the train/test split, the
//! training or online `Sigma`, the forecast model (section 4's
//! persistence, 11.3's memory, 13's shear and GP-KF) and the paired
//! day-block bootstrap, as one set of options ([`Evaluation`]) that the
//! study, single runs and the planner comparison share. The defaults keep
//! sections 1-10 bit for bit (the bootstrap only adds intervals).
//!
//! [`Evaluation::prepare`] checks the options against the record and
//! returns a [`Setup`]: the wind of the evaluated part, the `Sigma` (or its
//! running sums), the forecast model with its values fitted once on the
//! fitting data of METHOD.md 13 (or given), and the resampled blocks. All
//! runs go through [`crate::sim::season`] and so through the one planning
//! epoch of [`crate::sim::Policy`].

use crate::bootstrap::{self, Bootstrap};
use crate::cap::ExportLimit;
use crate::config::{ConfigError, Params};
use crate::forecast::gpkf::GpGrid;
use crate::forecast::shear::shear_sums;
use crate::forecast::{fit, Fitted, ForecastModel, Forecaster, Sigma, SigmaSums};
use crate::grid::Grid;
use crate::limits;
use crate::names::NameError;
use crate::num::Num;
use crate::objective::Objective;
use crate::record::{Record, Wind};
use crate::report::RunError;
use crate::sensor::Sensor;
use crate::sim::{self, EpochView, Metrics, Policy, Season, SigmaSchedule, Tally, Trajectory};
use crate::solve::{self, PlannerKind, SolveError};
use serde::{Deserialize, Serialize};

/// Which `Sigma` the forecast uses (METHOD.md 4, 11.1, 11.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SigmaMode {
    /// Section 4: estimated once from the whole record.
    Full,
    /// Section 11.1: from the training part only (needs a split).
    Train,
    /// Section 11.2: `Sigma_k` from every difference observed by `t = k-1` (needs a split).
    Online,
}

crate::names::named!(SigmaMode, "sigma", "full, train or online", [
    Full => "full",
    Train => "train",
    Online => "online",
]);

/// What the `bootstrap` option accepts, as every front end's refusal says
/// it (a value above the limit here; a negative one or one beyond any
/// integer type where a front end reads it): 0 turns the bootstrap off.
pub const BOOTSTRAP_EXPECTED: &str = "a count within [0, 1000000] (0 = off; limits::MAX_RESAMPLES)";

/// The options of METHOD.md section 11, shared by the study, single runs
/// and the comparison. `Evaluation::default()` is sections 1-10 (plus the
/// bootstrap's intervals, which change no number).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Days of training (11.1); `None`: no split, the whole record is evaluated.
    pub train_days: Option<f64>,
    /// Which `Sigma`; `None`: `full` without a split, `train` with one.
    pub sigma: Option<SigmaMode>,
    /// The forecast model: section 4's persistence, 11.3's memory-aware
    /// forecast, 13.1's shear or 13.2's GP-KF.
    pub forecast: ForecastModel,
    /// Bootstrap resamples `R` (11.4); 0 turns the intervals off.
    pub bootstrap: usize,
    /// A given `Sigma` instead of section 4's estimate (with `sigma` full
    /// only), e.g. to evaluate a sub-record with another record's `Sigma`.
    pub sigma_given: Option<Sigma>,
    /// Fitted values given (e.g. read from `awe fit`'s file) instead of
    /// fitting `forecast` on the record: their model must be `forecast`,
    /// their values lie within the limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fitted_given: Option<Fitted>,
}

impl Default for Evaluation {
    fn default() -> Self {
        Evaluation {
            train_days: None,
            sigma: None,
            forecast: ForecastModel::Persistence,
            bootstrap: bootstrap::DEFAULT_RESAMPLES,
            sigma_given: None,
            fitted_given: None,
        }
    }
}

/// The bootstrap settings of a report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BootstrapInfo {
    /// Resamples `R` asked for (0: no intervals).
    pub resamples: usize,
    /// Seed of the generator (ChaCha8, `seed_from_u64`).
    pub seed: u64,
    /// Intervals per block (one day).
    pub block_intervals: usize,
    /// Day blocks `B` of the evaluated part (the last one takes the remainder).
    pub blocks: usize,
    /// Why every `ci95` is `null` (`None` when there are intervals): the
    /// bootstrap is off, or fewer than 10 day blocks were evaluated.
    pub ci95_reason: Option<String>,
}

/// What a report says about its evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationInfo {
    /// Days of training, as given.
    pub train_days: Option<f64>,
    /// Intervals of the training part `S` (0 without a split).
    pub train_intervals: usize,
    /// Intervals evaluated `K - S`.
    pub test_intervals: usize,
    /// Which `Sigma`.
    pub sigma: SigmaMode,
    /// Which forecast.
    pub forecast: ForecastModel,
    /// The shear or GP-KF forecast's fitted values (absent for persistence
    /// and memory, which fit nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fitted: Option<Fitted>,
    /// The bootstrap.
    pub bootstrap: BootstrapInfo,
}

/// An evaluation checked against a record: everything the runs need.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Parameters.
    pub params: Params,
    /// Operating gates.
    pub grid: Grid,
    /// The whole record on the operating gates.
    pub wind: Wind,
    /// First evaluated interval of the record (`S`, or 0 without a split).
    pub first: usize,
    /// The evaluated part (intervals `first..K-1`), as a record of its own.
    pub test: Wind,
    /// Days of training, as given.
    pub train_days: Option<f64>,
    /// Which `Sigma`.
    pub sigma_mode: SigmaMode,
    /// The policies' `Sigma`: the whole record's (or the given one), the
    /// training part's, or with `online` the last epoch's `Sigma_{K-1}`
    /// (reported only: the runs use `Sigma_k` at each epoch).
    pub sigma: Sigma,
    /// Running sums of the whole record (with `online`): of section 4's
    /// differences, or for shear of its residuals with the training part's
    /// `beta` (13.1's online `Sigma_b`).
    pub sums: Option<SigmaSums>,
    /// Which forecast.
    pub forecast: ForecastModel,
    /// Its values, fitted once on the fitting data of METHOD.md 13 (the
    /// whole record, or the training part under `sigma = train | online`),
    /// or given; shared by every run.
    pub fitted: Fitted,
    /// Day blocks over the evaluated part (`None` with 0 resamples or
    /// fewer than [`bootstrap::MIN_BLOCKS`] blocks).
    pub bootstrap: Option<Bootstrap>,
    /// Resamples asked for.
    pub resamples: usize,
    /// The export limit over the whole record (METHOD.md 14; none unless
    /// [`Setup::with_export_limit`] sets one).
    pub export_limit: ExportLimit,
    /// Whether the controllers plan cap-blind (METHOD.md 14).
    pub cap_blind: bool,
}

/// `S = round(D * 86400 / tau)`, halves up.
fn train_intervals(days: f64, tau_s: f64) -> f64 {
    (days * 86_400.0 / tau_s).round()
}

impl Evaluation {
    /// The `Sigma` mode in force: the given one, or `full` without a split
    /// and `train` with one.
    pub fn sigma_mode(&self) -> SigmaMode {
        self.sigma.unwrap_or(if self.train_days.is_some() { SigmaMode::Train } else { SigmaMode::Full })
    }

    /// Checks the options that do not depend on the record.
    pub fn validate(&self) -> Result<(), RunError> {
        let mode = self.sigma_mode();
        if self.train_days.is_none() && mode != SigmaMode::Full {
            return Err(RunError::Option {
                name: "sigma",
                value: mode.name().to_string(),
                expected: "`full` without a train/test split (`train` and `online` need train_days)",
            });
        }
        if let Some(s) = self.sigma_given {
            if mode != SigmaMode::Full {
                return Err(RunError::Option {
                    name: "sigma",
                    value: mode.name().to_string(),
                    expected: "`full` with a given Sigma",
                });
            }
            if crate::config::check_sigma(s.hh, s.ht, s.tt).is_err() {
                return Err(RunError::Option {
                    name: "sigma_given",
                    value: format!("[[{}, {}], [{}, {}]]", Num(s.hh), Num(s.ht), Num(s.ht), Num(s.tt)),
                    expected: "a positive semidefinite matrix with finite entries within [-MAX_SIGMA, MAX_SIGMA] = [-14400, 14400] m^2/s^2 (sigma_hh, sigma_tt >= 0)",
                });
            }
        }
        if let Some(given) = &self.fitted_given {
            if given.model() != self.forecast {
                return Err(RunError::Option {
                    name: "fitted",
                    value: given.model().name().to_string(),
                    expected: "fitted values of the model given as `forecast`",
                });
            }
        }
        if self.bootstrap > limits::MAX_RESAMPLES {
            return Err(RunError::Option {
                name: "bootstrap",
                value: self.bootstrap.to_string(),
                expected: BOOTSTRAP_EXPECTED,
            });
        }
        Ok(())
    }

    /// Checks the options against `record` and `params` and prepares the
    /// runs, for one resampled series per run.
    pub fn prepare(&self, record: &Record, params: &Params) -> Result<Setup, RunError> {
        self.prepare_resampled(record, params, &|_| 1)
    }

    /// [`Evaluation::prepare`] for a computation that resamples
    /// `series(gates)` series over `gates` operating gates: the bootstrap's
    /// memory (resamples x day blocks, [`limits::MAX_BOOTSTRAP_DRAWS`]) and
    /// work (times the series, [`limits::MAX_BOOTSTRAP_WORK`]) are checked
    /// before anything is drawn.
    pub fn prepare_resampled(
        &self,
        record: &Record,
        params: &Params,
        series: &dyn Fn(usize) -> usize,
    ) -> Result<Setup, RunError> {
        self.validate()?;
        let Season { grid, wind } = Season::new(record, params)?;
        let k = wind.intervals();
        let first = match self.train_days {
            None => 0,
            Some(d) => {
                let s = train_intervals(d, params.tau_s);
                if !(s >= 2.0 && s <= k as f64 - 2.0) {
                    return Err(RunError::Option {
                        name: "train_days",
                        value: format!(
                            "{} (S = {} training intervals of tau = {} s, K = {k})",
                            Num(d),
                            Num(s),
                            Num(params.tau_s)
                        ),
                        expected: "S = round(D * 86400 / tau) with 2 <= S <= K - 2",
                    });
                }
                s as usize
            }
        };
        let mode = self.sigma_mode();
        let sums = SigmaSums::new(&wind);
        let sigma = match (mode, self.sigma_given) {
            (SigmaMode::Full, Some(s)) => s,
            (SigmaMode::Full, None) => sums.total(),
            (SigmaMode::Train, _) => sums.through(first.checked_sub(2)),
            (SigmaMode::Online, _) => sums.at_epoch(k - 1),
        };
        let (fitted, sums) = self.fit(&wind, grid.heights_m(), first, mode, sums)?;
        let test = Wind { x: wind.x[first * wind.n..].to_vec(), n: wind.n };
        let blocks = bootstrap::block_count(test.intervals(), bootstrap::day_block(params.tau_s));
        let bounded = |what, count: f64, limit: u64| {
            if count > limit as f64 {
                Err(RunError::Limit { name: "bootstrap", value: self.bootstrap.to_string(), what, count, limit })
            } else {
                Ok(())
            }
        };
        let draws = self.bootstrap as f64 * blocks as f64;
        bounded("resamples x day blocks", draws, limits::MAX_BOOTSTRAP_DRAWS as u64)?;
        let work = draws * series(grid.len()) as f64;
        bounded("the bootstrap's work (resamples x day blocks x resampled series)", work, limits::MAX_BOOTSTRAP_WORK)?;
        let bootstrap = (self.bootstrap > 0 && blocks >= bootstrap::MIN_BLOCKS)
            .then(|| Bootstrap::days(test.intervals(), params.tau_s, self.bootstrap));
        Ok(Setup {
            params: params.clone(),
            grid,
            wind,
            first,
            test,
            train_days: self.train_days,
            sigma_mode: mode,
            sigma,
            sums: (mode == SigmaMode::Online).then_some(sums),
            forecast: self.forecast,
            fitted,
            bootstrap,
            resamples: self.bootstrap,
            export_limit: ExportLimit::None,
            cap_blind: false,
        })
    }
}

impl Evaluation {
    /// The forecast's values fitted on `record` under these options (the
    /// fitting data of METHOD.md 13: the whole record, or the training part
    /// under `sigma = train | online`), or the given ones, checked: what
    /// `awe fit` prints and every run of [`Evaluation::prepare`] shares.
    pub fn fit_forecast(&self, record: &Record, params: &Params) -> Result<Fitted, RunError> {
        Ok(Evaluation { bootstrap: 0, ..self.clone() }.prepare(record, params)?.fitted)
    }

    /// The forecast's fitted values (METHOD.md 13), given or fitted on the
    /// fitting data: the whole `wind` under `sigma = full`, its first
    /// `first` intervals (the training part) under `train` and `online`;
    /// with the running sums the runs use under `online` (for shear, of
    /// its residuals with the training part's `beta`).
    fn fit(
        &self,
        wind: &Wind,
        heights: &[f64],
        first: usize,
        mode: SigmaMode,
        sums: SigmaSums,
    ) -> Result<(Fitted, SigmaSums), RunError> {
        let fitted = match &self.fitted_given {
            Some(given) => {
                given.validate()?;
                if let Fitted::Gpkf(report) = given {
                    if report.heights_m != heights {
                        return Err(RunError::Option {
                            name: "fitted",
                            value: format!("gpkf fitted on the gates at {:?} m", report.heights_m),
                            expected: "values fitted on the operating gates of this record and these parameters (h_min to h_max)",
                        });
                    }
                }
                given.clone()
            }
            None => {
                let data = match mode {
                    SigmaMode::Full => std::borrow::Cow::Borrowed(wind),
                    SigmaMode::Train | SigmaMode::Online => {
                        std::borrow::Cow::Owned(Wind { x: wind.x[..first * wind.n].to_vec(), n: wind.n })
                    }
                };
                fit(self.forecast, &data, heights, &GpGrid::default())?
            }
        };
        let sums = match (&fitted, mode) {
            (Fitted::Shear(report), SigmaMode::Online) => shear_sums(wind, heights, report.fit.shear_exponent),
            _ => sums,
        };
        Ok((fitted, sums))
    }
}

impl Setup {
    /// The same runs under the export limit `limit` over the whole record
    /// (METHOD.md 14; a series needs one cap per record interval, and the
    /// test part uses its own rows), the controllers planning with it or,
    /// `blind`, as if there were none. The default, no limit, keeps every
    /// run as it is.
    pub fn with_export_limit(mut self, limit: ExportLimit, blind: bool) -> Result<Setup, RunError> {
        limit.fits(self.wind.intervals())?;
        self.export_limit = limit;
        self.cap_blind = blind;
        Ok(self)
    }

    /// The export limit over the evaluated part (its interval 0 is the
    /// part's first).
    pub fn test_limit(&self) -> ExportLimit {
        self.export_limit.part(self.first)
    }

    /// Whether the record is split into training and test parts.
    pub fn split(&self) -> bool {
        self.train_days.is_some()
    }

    /// Day blocks `B` of the evaluated part.
    pub fn blocks(&self) -> usize {
        bootstrap::block_count(self.test.intervals(), bootstrap::day_block(self.params.tau_s))
    }

    /// Whether fewer than one day (`round(86400 / tau)` intervals) is
    /// evaluated: then no finding can be assessed (METHOD.md 8).
    pub fn under_a_day(&self) -> bool {
        self.test.intervals() < bootstrap::day_block(self.params.tau_s)
    }

    /// What a report says about this evaluation.
    pub fn info(&self) -> EvaluationInfo {
        let blocks = self.blocks();
        EvaluationInfo {
            train_days: self.train_days,
            train_intervals: self.first,
            test_intervals: self.test.intervals(),
            sigma: self.sigma_mode,
            forecast: self.forecast,
            fitted: self.forecast.is_fitted().then(|| self.fitted.clone()),
            bootstrap: BootstrapInfo {
                resamples: self.resamples,
                seed: bootstrap::SEED,
                block_intervals: bootstrap::day_block(self.params.tau_s),
                blocks,
                ci95_reason: if self.resamples == 0 {
                    Some("the bootstrap is off (0 resamples)".to_string())
                } else {
                    bootstrap::no_interval_reason(blocks)
                },
            },
        }
    }

    /// A controller under this evaluation (its `Sigma` and forecast model
    /// with the fitted values); a convex planner's season is first checked
    /// against its work bound ([`Setup::check_season_work`]).
    pub fn policy(&self, sensor: Sensor, objective: Objective, planner: PlannerKind) -> Result<Policy, ConfigError> {
        self.check_season_work(planner)?;
        let policy = Policy::new(self.params.clone(), self.grid.clone(), self.sigma, sensor, objective, planner)?;
        let forecaster = Forecaster::new(&self.params, self.grid.heights_m(), self.sigma, sensor, &self.fitted)?;
        Ok(policy.with_forecaster(forecaster).with_export_limit(self.test_limit(), self.cap_blind))
    }

    /// Refuses a season of `planner` over the evaluated part beyond
    /// `MAX_CONVEX_WORK` ([`solve::check_season_work`]), before it runs.
    pub fn check_season_work(&self, planner: PlannerKind) -> Result<(), ConfigError> {
        solve::check_season_work(&self.params, planner, &self.grid, self.test.intervals().saturating_sub(1))
    }

    /// Which `Sigma` the runs use at each epoch.
    pub fn schedule(&self) -> SigmaSchedule<'_> {
        match &self.sums {
            Some(sums) => SigmaSchedule::Online { sums, first: self.first },
            None => SigmaSchedule::Fixed,
        }
    }

    /// Runs `policies` in lockstep over the evaluated part.
    pub fn simulate_many(&self, policies: &[Policy], tick: &(dyn Fn() + Sync)) -> Result<Vec<Trajectory>, SolveError> {
        sim::season_unobserved(policies, &self.test, self.schedule(), tick)
    }

    /// Runs `policies` in lockstep over the evaluated part, keeping of each
    /// run only its [`Tally`] (with block sums for this evaluation's
    /// bootstrap and the first `keep` gates): the memory of a study does not
    /// grow with its runs' trajectories.
    pub fn simulate_tallied(
        &self,
        policies: &[Policy],
        tick: &(dyn Fn() + Sync),
        keep: usize,
    ) -> Result<Vec<Tally>, SolveError> {
        let boot = self.bootstrap.as_ref();
        let mut tallies: Vec<Tally> = policies.iter().map(|_| self.tally(keep)).collect();
        sim::season_flown_unobserved(policies, &self.test, self.schedule(), tick, &mut |run, _, gate| {
            tallies[run].fly(&self.params, &self.grid, &self.test, boot, gate)
        })?;
        Ok(tallies)
    }

    /// A run's [`Tally`] over the evaluated part: block sums for this
    /// evaluation's bootstrap, the first `keep` gates, flown under the
    /// export limit.
    pub fn tally(&self, keep: usize) -> Tally {
        Tally::new(self.grid.start(), self.bootstrap.as_ref(), keep).capped(self.test_limit())
    }

    /// Runs one policy over the evaluated part, showing every epoch to `observe`.
    pub fn simulate_observed(
        &self,
        policy: &Policy,
        observe: &mut dyn FnMut(&EpochView<'_>),
    ) -> Result<Trajectory, SolveError> {
        Ok(sim::season(std::slice::from_ref(policy), &self.test, self.schedule(), &|| {}, observe)?.remove(0))
    }

    /// The omniscient optimum over the evaluated part (from `a_{S-1} = h_start`).
    pub fn omniscient(&self) -> Trajectory {
        sim::omniscient_capped(&self.params, &self.grid, &self.test, &self.test_limit())
    }

    /// Section 7's fixed best (`best`) or worst altitude chosen on the
    /// evaluated part itself (hindsight), with its gate.
    pub fn fixed_hindsight(&self, best: bool) -> (usize, Trajectory) {
        sim::fixed_capped(&self.params, &self.grid, &self.test, &self.test_limit(), best)
    }

    /// Section 11.1's fixed trained best or worst: the gate chosen on the
    /// training part, flown over the test part; `None` without a split.
    pub fn fixed_trained(&self, best: bool) -> Option<(usize, Trajectory)> {
        if !self.split() {
            return None;
        }
        let train = Wind { x: self.wind.x[..self.first * self.wind.n].to_vec(), n: self.wind.n };
        // The training part's caps are the record's first rows.
        let gate = sim::fixed_gate_capped(&self.params, &self.grid, &train, &self.export_limit, best);
        Some((gate, sim::fixed_at_capped(&self.params, &self.grid, &self.test, &self.test_limit(), gate)))
    }

    /// The 95 % interval of a run's mean net power over the evaluated part.
    pub fn ci95(&self, t: &Trajectory) -> Option<[f64; 2]> {
        let b = self.bootstrap.as_ref()?;
        bootstrap::interval95(&b.means(&net(t)))
    }
}

/// A run's net power per interval.
pub fn net(t: &Trajectory) -> Vec<f64> {
    t.power.iter().map(|p| p.net()).collect()
}

/// What a single run flies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Subject {
    /// An online controller.
    Controller {
        /// Sensor configuration.
        sensor: Sensor,
        /// Objective.
        objective: Objective,
        /// Horizon solver.
        planner: PlannerKind,
    },
    /// The omniscient optimum.
    Omniscient,
    /// The fixed best (`true`) or worst altitude, chosen on the evaluated part (hindsight).
    Fixed(bool),
    /// The fixed best (`true`) or worst altitude chosen on the training part (needs a split).
    FixedTrained(bool),
}

impl Subject {
    /// The baseline named on the command line or from Python: `omniscient`,
    /// `fixed-best`, `fixed-worst`, `fixed-trained-best`, `fixed-trained-worst`.
    pub fn baseline(name: &str) -> Result<Subject, NameError> {
        Ok(match name {
            "omniscient" => Subject::Omniscient,
            "fixed-best" => Subject::Fixed(true),
            "fixed-worst" => Subject::Fixed(false),
            "fixed-trained-best" => Subject::FixedTrained(true),
            "fixed-trained-worst" => Subject::FixedTrained(false),
            _ => {
                return Err(NameError::Unknown {
                    what: "baseline",
                    text: name.to_string(),
                    expected: "omniscient, fixed-best, fixed-worst, fixed-trained-best or fixed-trained-worst",
                })
            }
        })
    }
}

/// One run over the evaluated part of a record.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// What was flown, readable (`multiple ucb(0.60)`, `fixed-best at 1000 m`).
    pub label: String,
    /// First evaluated interval of the record: the trajectory's interval
    /// `k` is the record's `first + k`.
    pub first: usize,
    /// The trajectory over the evaluated part.
    pub trajectory: Trajectory,
    /// Its metrics (ratio against the omniscient optimum over the same part).
    pub metrics: Metrics,
    /// 95 % interval of the mean net power (`None` without the bootstrap).
    pub ci95: Option<[f64; 2]>,
    /// Altitude held by a fixed run (m).
    pub altitude_m: Option<f64>,
    /// Height of each operating gate (m): the trajectory's gate `g` flies `heights_m[g]`.
    pub heights_m: Vec<f64>,
    /// The evaluation.
    pub evaluation: EvaluationInfo,
}

/// One scenario or baseline over `record` under `evaluation` (what `awe
/// run` prints).
pub fn run(
    record: &Record,
    params: &Params,
    evaluation: &Evaluation,
    subject: Subject,
) -> Result<RunOutcome, RunError> {
    run_with_progress(record, params, evaluation, subject, &|| {})
}

/// As [`run`], calling `tick` after every planning epoch of a controller
/// (for a progress bar; a baseline has no epochs).
pub fn run_with_progress(
    record: &Record,
    params: &Params,
    evaluation: &Evaluation,
    subject: Subject,
    tick: &(dyn Fn() + Sync),
) -> Result<RunOutcome, RunError> {
    run_prepared(&evaluation.prepare(record, params)?, subject, tick)
}

/// As [`run_with_progress`], on runs already prepared by
/// [`Evaluation::prepare`] (so that a caller that needs the setup first,
/// say for the number of epochs, prepares once).
pub fn run_prepared(setup: &Setup, subject: Subject, tick: &(dyn Fn() + Sync)) -> Result<RunOutcome, RunError> {
    let omni = setup.omniscient();
    let name = |best: bool| if best { "fixed-best" } else { "fixed-worst" };
    let (label, trajectory, gate) = match subject {
        Subject::Omniscient => ("omniscient".to_string(), omni.clone(), None),
        Subject::Fixed(best) => {
            let (g, t) = setup.fixed_hindsight(best);
            (format!("{} at {} m", name(best), setup.grid.heights_m()[g]), t, Some(g))
        }
        Subject::FixedTrained(best) => {
            let Some((g, t)) = setup.fixed_trained(best) else {
                return Err(RunError::Option {
                    name: "baseline",
                    value: if best { "fixed-trained-best" } else { "fixed-trained-worst" }.to_string(),
                    expected: "a train/test split (train_days) for a trained fixed altitude",
                });
            };
            let name = if best { "fixed-trained-best" } else { "fixed-trained-worst" };
            (format!("{name} at {} m", setup.grid.heights_m()[g]), t, Some(g))
        }
        Subject::Controller { sensor, objective, planner } => {
            objective.validate()?;
            let policy = setup.policy(sensor, objective, planner)?;
            let blind = if setup.cap_blind && !setup.export_limit.is_none() { " cap-blind" } else { "" };
            let label = format!("{sensor} {objective}{blind}");
            (label, setup.simulate_many(std::slice::from_ref(&policy), tick)?.remove(0), None)
        }
    };
    Ok(RunOutcome {
        label,
        first: setup.first,
        metrics: trajectory.metrics(omni.mean_power_kw()),
        ci95: setup.ci95(&trajectory),
        altitude_m: gate.map(|g| setup.grid.heights_m()[g]),
        heights_m: setup.grid.heights_m().to_vec(),
        trajectory,
        evaluation: setup.info(),
    })
}
