//! An online controller (sensor, forecast, objective and horizon solver)
//! and its planning epoch: the one epoch function that the season
//! simulator, `compare`, `scale`, the FMU and the Python package run; and
//! what a sensor observes of an interval ([`mask`]).

use super::cache::PlanCache;
use crate::cap::ExportLimit;
use crate::config::{ConfigError, Params};
use crate::forecast::{Forecast, ForecastKind, Forecaster, Model, Observation, Persistence, RunState, Sigma};
use crate::grid::Grid;
use crate::objective::{ucb_rank, Evaluator, Objective, StageRewards};
use crate::plant::capped_power;
use crate::sensor::Sensor;
use crate::solve::{self, PlannerKind, Problem, Solution, SolveError};
use std::time::Instant;

/// An online controller: sensor, forecast, objective and horizon solver.
#[derive(Debug, Clone)]
pub struct Policy {
    /// Plant and planning parameters.
    pub params: Params,
    /// Operating gates.
    pub grid: Grid,
    /// The forecaster: one of the four models (METHOD.md 4, 11.3, 13) with
    /// its sensor configuration and its `Sigma` or fitted values.
    pub forecaster: Forecaster,
    /// What the planner maximizes.
    pub objective: Objective,
    /// Which horizon solver.
    pub planner: PlannerKind,
    /// The export limit over the season flown (METHOD.md 14; none by
    /// default): its interval `k` is the season's.
    pub export_limit: ExportLimit,
    /// Plan as if there were no export limit (the cap-blind variant of
    /// METHOD.md 14), the limit still curtailing what is flown.
    pub cap_blind: bool,
}

impl Policy {
    /// Builds a controller with section 4's persistence forecast; checks
    /// the parameters and the objective. [`Policy::with_forecaster`] gives
    /// it another model.
    pub fn new(
        params: Params,
        grid: Grid,
        sigma: Sigma,
        sensor: Sensor,
        objective: Objective,
        planner: PlannerKind,
    ) -> Result<Policy, ConfigError> {
        params.validate()?;
        objective.validate()?;
        let forecaster = Forecaster::Persistence(Persistence::new(&params, sigma, sensor));
        Ok(Policy { params, grid, forecaster, objective, planner, export_limit: ExportLimit::None, cap_blind: false })
    }

    /// The same controller with `forecaster` (made by [`Forecaster::new`]
    /// for these parameters and gates), whose sensor it then flies with.
    pub fn with_forecaster(self, forecaster: Forecaster) -> Policy {
        Policy { forecaster, ..self }
    }

    /// The same controller with section 4's forecast or 11.3's memory-aware
    /// one (the season simulator then keeps each run's [`Memory`](crate::forecast::Memory));
    /// a shear or GP-KF controller is returned unchanged.
    pub fn with_forecast(mut self, kind: ForecastKind) -> Policy {
        if let Forecaster::Persistence(p) = self.forecaster {
            self.forecaster = Forecaster::Persistence(p.with_kind(kind));
        }
        self
    }

    /// The same controller under the export limit `limit` (METHOD.md 14),
    /// planning with it (`blind = false`: the cap of the epoch held over
    /// the horizon) or as if there were none (`blind = true`).
    pub fn with_export_limit(mut self, limit: ExportLimit, blind: bool) -> Policy {
        self.export_limit = limit;
        self.cap_blind = blind;
        self
    }

    /// The cap the controller plans its horizon with at epoch `k` (the
    /// one deciding interval `k`): `c_k`, or `+inf` for none or when blind.
    pub fn planning_cap(&self, k: usize) -> f64 {
        if self.cap_blind {
            f64::INFINITY
        } else {
            self.export_limit.at(k)
        }
    }

    /// The sensor configuration.
    pub fn sensor(&self) -> Sensor {
        self.forecaster.sensor()
    }

    /// A run's forecast state before its first observed interval (nothing
    /// observed; for the GP-KF `m = 0`, `P = C`): what a controller that
    /// plans epoch after epoch keeps ([`Policy::observe`],
    /// [`Policy::epoch_from`]).
    pub fn start(&self) -> RunState {
        self.forecaster.start(self.grid.len())
    }

    /// Shows `state` interval `t` (consecutive from the first observed),
    /// flown at gate `a_t`: `readings` holds the interval's wind at every
    /// operating gate, of which only those the sensor observes are read
    /// (NaN elsewhere serves). The season simulator feeds every run's state
    /// so before each epoch.
    pub fn observe(&self, state: &mut RunState, t: usize, a_t: usize, readings: &[f64]) {
        self.forecaster.observe(state, t, a_t, readings);
    }

    /// The state of a run that has observed only the interval flown at
    /// `a_t` with `readings` (what the stateless epochs forecast from: for
    /// persistence without memory, section 4's forecast exactly).
    fn one_interval(&self, a_t: usize, readings: &[f64]) -> RunState {
        let mut state = self.start();
        self.observe(&mut state, 0, a_t, readings);
        state
    }

    /// One planning epoch after flying gate `a_t` in the last interval, with
    /// that interval's readings (one per operating gate; only the observed
    /// ones are read): the forecast, the stage rewards and the solution.
    /// Section 4's forecast with the policy's `Sigma`: [`Policy::epoch_observed`]
    /// with [`Observation::last`].
    pub fn epoch(&self, a_t: usize, readings: &[f64]) -> Result<Epoch, SolveError> {
        self.epoch_observed(&Observation::last(a_t, readings))
    }

    /// One planning epoch from what the turbine knows: the last interval's
    /// gate and readings, and, for METHOD.md 11.2-11.3, its memory and the
    /// epoch's `Sigma_k`. The season simulator runs exactly these steps
    /// (forecast, [`Evaluator`], rewards, solve), sharing the first two
    /// between runs that see the same observation.
    /// For persistence and memory the observation is all the forecast
    /// reads; shear reads its readings and `Sigma_k` (as `Sigma_b`), and the
    /// GP-KF forecasts from a filter that observed only its readings (a run
    /// that keeps its filter plans with [`Policy::epoch_from`]).
    pub fn epoch_observed(&self, obs: &Observation<'_>) -> Result<Epoch, SolveError> {
        let t0 = Instant::now();
        let forecast = match &self.forecaster {
            Forecaster::Persistence(p) => p.forecast_observed(obs),
            other => {
                let state = self.one_interval(obs.a_t, obs.readings);
                let mut sources = Vec::new();
                other.sources_into(&state, obs.a_t, obs.readings, obs.sigma, &mut sources);
                other.forecast_from(&sources, &mut Default::default())
            }
        };
        let ev = Evaluator::new(&self.params, &self.grid, &forecast);
        let forecast_s = t0.elapsed().as_secs_f64();
        let (rewards, solution, times) = self.plan(&ev, obs.a_t, obs.readings[obs.a_t])?;
        drop(ev);
        Ok(Epoch { forecast, rewards, solution, forecast_s: forecast_s + times.0, solve_s: times.1 })
    }

    /// [`Policy::epoch`] with what `cache` kept of the earlier epochs (the
    /// same epoch, bit for bit, as the season simulator plans it): for a
    /// controller that plans epoch after epoch from the last interval alone
    /// (the FMU's persistence). A model with a state (memory, GP-KF) plans
    /// with [`Policy::epoch_from`].
    pub fn epoch_cached(&self, a_t: usize, readings: &[f64], cache: &mut PlanCache) -> Result<Epoch, SolveError> {
        self.epoch_cached_under(a_t, readings, f64::INFINITY, cache)
    }

    /// [`Policy::epoch_cached`] for an epoch whose cap `cap` (kW; `+inf`
    /// for none) arrives with it rather than from the policy's export
    /// limit, as the FMU's `export_limit` input does (METHOD.md 14): the
    /// horizon is planned with `cap`, or with none when the policy is
    /// cap-blind.
    pub fn epoch_cached_under(
        &self,
        a_t: usize,
        readings: &[f64],
        cap: f64,
        cache: &mut PlanCache,
    ) -> Result<Epoch, SolveError> {
        let state = self.one_interval(a_t, readings);
        self.epoch_from_under(&state, a_t, readings, None, cap, cache)
    }

    /// One planning epoch from a run's `state`, which has observed every
    /// interval through the last one ([`Policy::start`], then
    /// [`Policy::observe`] interval after interval), flown at `a_t` with
    /// `readings` (one per operating gate; only the observed ones are
    /// read), through what `cache` kept of the earlier epochs: the epoch the
    /// season simulator plans for that run, bit for bit. `sigma`: 11.2's
    /// `Sigma_k` (`Sigma_b` for shear), `None`: the forecaster's own.
    pub fn epoch_from(
        &self,
        state: &RunState,
        a_t: usize,
        readings: &[f64],
        sigma: Option<Sigma>,
        cache: &mut PlanCache,
    ) -> Result<Epoch, SolveError> {
        self.epoch_from_under(state, a_t, readings, sigma, f64::INFINITY, cache)
    }

    /// [`Policy::epoch_from`] under the epoch's cap `cap` (kW; `+inf` for
    /// none, METHOD.md 14), planned with unless the policy is cap-blind.
    pub fn epoch_from_under(
        &self,
        state: &RunState,
        a_t: usize,
        readings: &[f64],
        sigma: Option<Sigma>,
        cap: f64,
        cache: &mut PlanCache,
    ) -> Result<Epoch, SolveError> {
        let cap = if self.cap_blind { f64::INFINITY } else { cap };
        let t0 = Instant::now();
        cache.bound();
        let mut sources = std::mem::take(&mut cache.sources);
        self.forecaster.sources_into(state, a_t, readings, sigma, &mut sources);
        let forecast = self.forecaster.forecast_from(&sources, &mut cache.samples);
        cache.sources = sources;
        let ev = Evaluator::new(&self.params, &self.grid, &forecast).with_means(&cache.means).with_cap(cap);
        let forecast_s = t0.elapsed().as_secs_f64();
        let (rewards, solution, times) = self.plan(&ev, a_t, readings[a_t])?;
        drop(ev);
        Ok(Epoch { forecast, rewards, solution, forecast_s: forecast_s + times.0, solve_s: times.1 })
    }

    /// The next gate: the first move of [`Policy::epoch`]'s solution.
    pub fn decide(&self, a_t: usize, readings: &[f64]) -> Result<usize, SolveError> {
        Ok(self.epoch(a_t, readings)?.solution.first())
    }

    /// The rewards and solution of an epoch whose forecast is already
    /// evaluated (shared by runs that see the same forecast); `reading` is the
    /// wind at `a_t`. PI's reference is the hold power at that reading
    /// under the evaluator's cap (METHOD.md 14). Also returns the seconds
    /// spent on the rewards and on the solve.
    pub(super) fn plan(
        &self,
        ev: &Evaluator<'_>,
        a_t: usize,
        reading: f64,
    ) -> Result<(StageRewards, Solution, (f64, f64)), SolveError> {
        let t0 = Instant::now();
        let h = self.grid.heights_m()[a_t];
        let rewards = ev.rewards(&self.objective, capped_power(&self.params, 0.0, reading, h, ev.cap()), a_t);
        let t1 = Instant::now();
        let solution = solve::solve(
            self.planner,
            &Problem { grid: &self.grid, rewards: &rewards, evaluator: ev, start: a_t, objective: self.objective },
        )?;
        let times = ((t1 - t0).as_secs_f64(), t1.elapsed().as_secs_f64());
        Ok((rewards, solution, times))
    }

    /// The UCB rank of this controller when its horizon problem can be
    /// solved from shared [`UcbPlanes`](crate::objective::UcbPlanes) (UCB with the exact DP and the
    /// paper's power model, whose runs the planes rely on) for `n` samples
    /// per forecast; `None` for every other controller.
    pub(super) fn plane_rank(&self, n: usize) -> Option<usize> {
        match (self.objective, self.planner) {
            (Objective::Ucb { alpha }, PlannerKind::Dp) if self.params.power.is_paper() => Some(ucb_rank(alpha, n)),
            _ => None,
        }
    }

    /// Mean and standard deviation of the lead-1 forecast at every gate,
    /// from the last interval alone (as [`Policy::epoch_cached`]).
    pub fn forecast_mean_std(&self, a_t: usize, readings: &[f64]) -> Vec<(f64, f64)> {
        if let Forecaster::Persistence(p) = &self.forecaster {
            return (0..self.grid.len()).map(|i| p.moments(a_t, readings, 1, i)).collect();
        }
        self.forecast_mean_std_from(&self.one_interval(a_t, readings), a_t, readings)
    }

    /// Mean and standard deviation of the lead-1 forecast at every gate
    /// from a run's `state` (as [`Policy::epoch_from`] forecasts, without
    /// sampling).
    pub fn forecast_mean_std_from(&self, state: &RunState, a_t: usize, readings: &[f64]) -> Vec<(f64, f64)> {
        let mut sources = Vec::new();
        self.forecaster.sources_into(state, a_t, readings, None, &mut sources);
        sources.iter().take(self.grid.len()).map(|s| (s.mean, s.variance.max(0.0).sqrt())).collect()
    }
}

/// One planning epoch, owned: what [`Policy::epoch`] returns.
#[derive(Debug, Clone)]
pub struct Epoch {
    /// The forecast made after the last interval.
    pub forecast: Forecast,
    /// The stage rewards of the objective.
    pub rewards: StageRewards,
    /// The solved horizon problem.
    pub solution: Solution,
    /// Seconds spent on the forecast, its statistics and the rewards.
    pub forecast_s: f64,
    /// Seconds spent in the solver.
    pub solve_s: f64,
}

/// One planning epoch of a season as an observer sees it.
pub struct EpochView<'a> {
    /// Index of the policy among those simulated.
    pub policy: usize,
    /// The interval being decided (`a_k`); the epoch follows interval `k - 1`.
    pub k: usize,
    /// The gate flown in interval `k - 1`.
    pub a_t: usize,
    /// The forecast's statistics (the forecast itself: `evaluator.forecast()`).
    pub evaluator: &'a Evaluator<'a>,
    /// The stage rewards of the policy's objective.
    pub rewards: &'a StageRewards,
    /// The policy's solution.
    pub solution: &'a Solution,
    /// Seconds spent on the forecast, its statistics and the rewards (a
    /// forecast shared by several runs is counted in each).
    pub forecast_s: f64,
    /// Seconds spent in the solver.
    pub solve_s: f64,
    /// Runs that decided on this forecast at this epoch (1 when unshared).
    pub shared_by: usize,
}

impl EpochView<'_> {
    /// The horizon problem the policy solved, for solving it again with
    /// another planner.
    pub fn problem(&self, objective: Objective) -> Problem<'_> {
        Problem {
            grid: self.evaluator.grid(),
            rewards: self.rewards,
            evaluator: self.evaluator,
            start: self.a_t,
            objective,
        }
    }
}

/// Copies the readings the sensor observes after flying `a_t`; the rest become NaN.
pub fn mask(sensor: Sensor, a_t: usize, row: &[f64], out: &mut [f64]) {
    for (i, (o, &x)) in out.iter_mut().zip(row).enumerate() {
        *o = if sensor.observes(a_t, i) { x } else { f64::NAN };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{simulate, toy};

    #[test]
    fn single_sensor_probability_of_improvement_never_moves() {
        // The single-sensor forecast is centred on the current reading at every
        // gate, so staying has half its (symmetric) mass above the hold power and
        // any move, which adds a cost and widens the forecast, has less. This
        // holds while truncation at 0 and v_cap is negligible: winds of 8-13 m/s
        // with small Sigma.
        let (params, grid, wind) = toy();
        let sigma = Sigma { hh: 0.01, ht: 0.0, tt: 0.05 };
        let p = Policy::new(params, grid, sigma, Sensor::Single, Objective::ProbabilityOfImprovement, PlannerKind::Dp)
            .unwrap();
        let t = simulate(&p, &wind).unwrap();
        assert_eq!(t.metrics(1.0).moves, 0);
    }

    #[test]
    fn truncation_at_zero_lets_single_sensor_pi_move_in_light_wind() {
        // In light wind the truncation at 0 skews a wide forecast upwards: a far
        // gate's forecast puts more than half its mass above the current reading,
        // enough to beat staying despite the move cost. The default record shows
        // such moves; METHOD.md's claim of no moves needs negligible truncation.
        let params = Params { samples: 100, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        let sigma = Sigma { hh: 1.05, ht: 0.09, tt: 1.3 }; // about the default record's
        let p = Policy::new(params, grid, sigma, Sensor::Single, Objective::ProbabilityOfImprovement, PlannerKind::Dp)
            .unwrap();
        let mut readings = vec![f64::NAN; 18];
        readings[0] = 4.0;
        assert_ne!(p.decide(0, &readings).unwrap(), 0);
        readings[0] = 9.0;
        assert_eq!(p.decide(0, &readings).unwrap(), 0);
    }
}
