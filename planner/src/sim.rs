//! The closed-loop season simulator and its baselines (METHOD.md section 7):
//! model predictive control over a wind record, the omniscient optimum, the
//! best and worst fixed altitudes, and the metrics of section 8.

use crate::bootstrap::Bootstrap;
use crate::config::{ConfigError, Params};
use crate::forecast::{
    Forecast, ForecastKind, Memory, Observation, Persistence, SampleCache, Sigma, SigmaSums, Source,
};
use crate::grid::Grid;
use crate::objective::{ucb_rank, Evaluator, MeanCache, Objective, PowerCache, StageRewards, UcbPlanes};
use crate::power::{power, power_parts, Power};
use crate::record::{Record, Wind};
use crate::sensor::Sensor;
use crate::solve::{self, dp, PlannerKind, Problem, Solution, SolveError};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::time::Instant;

/// A season's operating gates and the record's wind on them, checked once
/// for every entry point (the study, compare, scale, single runs).
#[derive(Debug, Clone)]
pub struct Season {
    /// Operating gates.
    pub grid: Grid,
    /// The record's wind on the operating gates.
    pub wind: Wind,
}

impl Season {
    /// Validates `params` against the record (the interval must be `tau`)
    /// and builds the operating gates.
    pub fn new(record: &Record, params: &Params) -> Result<Season, ConfigError> {
        params.validate()?;
        params.check_interval(record.interval_s)?;
        let grid = Grid::new(&record.heights_m, params)?;
        let wind = record.operating(&grid);
        Ok(Season { grid, wind })
    }
}

/// An online controller: sensor, forecast, objective and horizon solver.
#[derive(Debug, Clone)]
pub struct Policy {
    /// Plant and planning parameters.
    pub params: Params,
    /// Operating gates.
    pub grid: Grid,
    /// The forecaster (sensor configuration and `Sigma`).
    pub persistence: Persistence,
    /// What the planner maximizes.
    pub objective: Objective,
    /// Which horizon solver.
    pub planner: PlannerKind,
}

impl Policy {
    /// Builds a controller; checks the parameters and the objective.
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
        let persistence = Persistence::new(&params, sigma, sensor);
        Ok(Policy { params, grid, persistence, objective, planner })
    }

    /// The same controller with section 4's forecast or 11.3's memory-aware
    /// one (the season simulator then keeps each run's [`Memory`]).
    pub fn with_forecast(mut self, kind: ForecastKind) -> Policy {
        self.persistence = self.persistence.with_kind(kind);
        self
    }

    /// The sensor configuration.
    pub fn sensor(&self) -> Sensor {
        self.persistence.sensor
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
    pub fn epoch_observed(&self, obs: &Observation<'_>) -> Result<Epoch, SolveError> {
        let t0 = Instant::now();
        let forecast = self.persistence.forecast_observed(obs);
        let ev = Evaluator::new(&self.params, &self.grid, &forecast);
        let forecast_s = t0.elapsed().as_secs_f64();
        let (rewards, solution, times) = self.plan(&ev, obs.a_t, obs.readings[obs.a_t])?;
        drop(ev);
        Ok(Epoch { forecast, rewards, solution, forecast_s: forecast_s + times.0, solve_s: times.1 })
    }

    /// [`Policy::epoch`] with what `cache` kept of the earlier epochs (the
    /// same epoch, bit for bit, as the season simulator plans it): for a
    /// controller that plans epoch after epoch (the FMU's).
    pub fn epoch_cached(&self, a_t: usize, readings: &[f64], cache: &mut PlanCache) -> Result<Epoch, SolveError> {
        let t0 = Instant::now();
        cache.bound();
        let sources = self.persistence.sources(&Observation::last(a_t, readings));
        let forecast = self.persistence.forecast_from(&sources, &mut cache.samples);
        let ev = Evaluator::new(&self.params, &self.grid, &forecast).with_means(&cache.means);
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
    /// wind at `a_t`. Also returns the seconds spent on the rewards and on the
    /// solve.
    fn plan(
        &self,
        ev: &Evaluator<'_>,
        a_t: usize,
        reading: f64,
    ) -> Result<(StageRewards, Solution, (f64, f64)), SolveError> {
        let t0 = Instant::now();
        let h = self.grid.heights_m()[a_t];
        let rewards = ev.rewards(&self.objective, power(&self.params, 0.0, reading, h), a_t);
        let t1 = Instant::now();
        let solution = solve::solve(
            self.planner,
            &Problem { grid: &self.grid, rewards: &rewards, evaluator: ev, start: a_t, objective: self.objective },
        )?;
        let times = ((t1 - t0).as_secs_f64(), t1.elapsed().as_secs_f64());
        Ok((rewards, solution, times))
    }

    /// The UCB rank of this controller when its horizon problem can be
    /// solved from shared [`UcbPlanes`] (UCB with the exact DP and the
    /// paper's power model, whose runs the planes rely on) for `n` samples
    /// per forecast; `None` for every other controller.
    fn plane_rank(&self, n: usize) -> Option<usize> {
        match (self.objective, self.planner) {
            (Objective::Ucb { alpha }, PlannerKind::Dp) if self.params.power.is_paper() => Some(ucb_rank(alpha, n)),
            _ => None,
        }
    }

    /// Mean and standard deviation of the lead-1 forecast at every gate.
    pub fn forecast_mean_std(&self, a_t: usize, readings: &[f64]) -> Vec<(f64, f64)> {
        (0..self.grid.len()).map(|i| self.persistence.moments(a_t, readings, 1, i)).collect()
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

/// What happened in each interval of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Gate flown in each interval.
    pub gates: Vec<usize>,
    /// Move into each interval (km).
    pub moves_km: Vec<f64>,
    /// Wind at the flown gate (m/s).
    pub wind: Vec<f64>,
    /// Power of each interval.
    pub power: Vec<Power>,
}

impl Trajectory {
    /// Evaluates a gate sequence on the record, moving from `h_start`.
    pub fn evaluate(params: &Params, grid: &Grid, wind: &Wind, gates: Vec<usize>) -> Trajectory {
        let mut prev = grid.start();
        let (mut moves_km, mut winds, mut pw) = (Vec::new(), Vec::new(), Vec::new());
        for (k, &a) in gates.iter().enumerate() {
            let u = grid.move_km(prev, a);
            let v = wind.at(k, a);
            moves_km.push(u);
            winds.push(v);
            pw.push(power_parts(params, u, v, grid.heights_m()[a]));
            prev = a;
        }
        Trajectory { gates, moves_km, wind: winds, power: pw }
    }

    /// Mean net power (kW) over all intervals.
    pub fn mean_power_kw(&self) -> f64 {
        self.power.iter().map(Power::net).sum::<f64>() / self.power.len() as f64
    }

    /// The metrics of METHOD.md section 8; `omniscient_kw` is the omniscient
    /// mean net power for the ratio.
    pub fn metrics(&self, omniscient_kw: f64) -> Metrics {
        let k = self.power.len() as f64;
        let mean = |f: fn(&Power) -> f64| self.power.iter().map(f).sum::<f64>() / k;
        let mean_power_kw = self.mean_power_kw();
        Metrics {
            mean_power_kw,
            p1_kw: mean(|p| p.p1),
            p2_kw: mean(|p| p.p2),
            p3_kw: mean(|p| p.p3),
            ratio: ratio(mean_power_kw, omniscient_kw),
            travel_km: self.moves_km.iter().map(|u| u.abs()).sum(),
            moves: self.moves_km.iter().filter(|u| **u != 0.0).count(),
        }
    }
}

/// What is kept of a run as it is flown, instead of its [`Trajectory`]:
/// the sums behind its [`Metrics`], taken in the order
/// [`Trajectory::metrics`] takes them (so that they are the same bits), the
/// per-block sums of its net power and of its moves for a [`Bootstrap`],
/// and its first gates. Its memory does not grow with the record beyond
/// the block sums (one value per block).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    prev: usize,
    intervals: usize,
    /// Sums of net power, `p1`, `p2`, `p3` and `|u|`, from `-0.0` as `Iterator::sum` starts.
    sums: [f64; 5],
    moves: usize,
    net_blocks: Vec<f64>,
    moved_blocks: Vec<f64>,
    head: Vec<usize>,
    keep: usize,
}

impl Tally {
    /// Nothing flown yet, from the gate `start` (`h_start`'s); block sums
    /// for `bootstrap` (none without one); the first `keep` gates kept.
    pub fn new(start: usize, bootstrap: Option<&Bootstrap>, keep: usize) -> Tally {
        let blocks = bootstrap.map_or(0, Bootstrap::blocks);
        Tally {
            prev: start,
            intervals: 0,
            sums: [-0.0; 5],
            moves: 0,
            net_blocks: vec![-0.0; blocks],
            moved_blocks: vec![-0.0; blocks],
            head: Vec::with_capacity(keep),
            keep,
        }
    }

    /// Interval `k` (the next one) flown at `gate` over `wind`, as
    /// [`Trajectory::evaluate`] evaluates it; `bootstrap` is the one given
    /// to [`Tally::new`].
    pub fn fly(&mut self, params: &Params, grid: &Grid, wind: &Wind, bootstrap: Option<&Bootstrap>, gate: usize) {
        let k = self.intervals;
        let u = grid.move_km(self.prev, gate);
        let p = power_parts(params, u, wind.at(k, gate), grid.heights_m()[gate]);
        let net = p.net();
        for (sum, x) in self.sums.iter_mut().zip([net, p.p1, p.p2, p.p3, u.abs()]) {
            *sum += x;
        }
        self.moves += usize::from(u != 0.0);
        if let Some(b) = bootstrap {
            let block = b.block_of(k);
            self.net_blocks[block] += net;
            self.moved_blocks[block] += if u != 0.0 { 1.0 } else { 0.0 };
        }
        if self.head.len() < self.keep {
            self.head.push(gate);
        }
        self.prev = gate;
        self.intervals += 1;
    }

    /// Mean net power (kW) over the intervals flown.
    pub fn mean_power_kw(&self) -> f64 {
        self.sums[0] / self.intervals as f64
    }

    /// [`Trajectory::metrics`] of the run flown.
    pub fn metrics(&self, omniscient_kw: f64) -> Metrics {
        let k = self.intervals as f64;
        let mean_power_kw = self.mean_power_kw();
        Metrics {
            mean_power_kw,
            p1_kw: self.sums[1] / k,
            p2_kw: self.sums[2] / k,
            p3_kw: self.sums[3] / k,
            ratio: ratio(mean_power_kw, omniscient_kw),
            travel_km: self.sums[4],
            moves: self.moves,
        }
    }

    /// Per-block sums of the net power ([`Bootstrap::block_sums`] of it).
    pub fn net_block_sums(&self) -> &[f64] {
        &self.net_blocks
    }

    /// Per-block sums of the moves (1 for an interval with a move, else 0).
    pub fn moved_block_sums(&self) -> &[f64] {
        &self.moved_blocks
    }

    /// The first gates flown (at most `keep`).
    pub fn head(&self) -> &[usize] {
        &self.head
    }
}

/// The actualized power ratio `mean / omniscient`, defined only when the
/// omniscient mean is positive (METHOD.md 8).
pub fn ratio(mean_kw: f64, omniscient_kw: f64) -> Option<f64> {
    (omniscient_kw > 0.0).then(|| mean_kw / omniscient_kw)
}

/// Season metrics of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Mean net power (kW).
    pub mean_power_kw: f64,
    /// Mean generated power `p1` (kW).
    pub p1_kw: f64,
    /// Mean holding cost `p2` (kW).
    pub p2_kw: f64,
    /// Mean adjustment cost `p3` (kW).
    pub p3_kw: f64,
    /// Actualized power ratio: mean net power / omniscient mean net power;
    /// `None` (`null`, printed `n/a`) when the omniscient mean is not
    /// positive, where a ratio of two negative powers would rank a worse
    /// policy above 1 (METHOD.md 8).
    pub ratio: Option<f64>,
    /// Total climb plus descent (km).
    pub travel_km: f64,
    /// Number of intervals with a move.
    pub moves: usize,
}

/// Which `Sigma` the runs of a season forecast with at each epoch.
#[derive(Debug, Clone, Copy, Default)]
pub enum SigmaSchedule<'a> {
    /// Each policy's own `Sigma`, at every epoch (section 4's convention).
    #[default]
    Fixed,
    /// METHOD.md 11.2: `Sigma_k` from the running sums of the whole record;
    /// the simulated wind starts at interval `first` of that record.
    Online {
        /// The running sums over the whole record.
        sums: &'a SigmaSums,
        /// Index in the record of the simulated wind's interval 0.
        first: usize,
    },
}

impl SigmaSchedule<'_> {
    /// The override for epoch `k` of the simulated wind.
    pub fn at(&self, k: usize) -> Option<Sigma> {
        match *self {
            SigmaSchedule::Fixed => None,
            SigmaSchedule::Online { sums, first } => Some(sums.at_epoch(first + k)),
        }
    }
}

/// Runs several controllers over the same record in lockstep. Controllers
/// that share a sensor configuration and `Sigma` see the same forecast
/// whenever they flew the same gate (and, with memory, remember the same
/// last-seen intervals), so each distinct forecast is built and evaluated
/// once per epoch.
pub fn simulate_many(policies: &[Policy], wind: &Wind) -> Result<Vec<Trajectory>, SolveError> {
    simulate_many_with(policies, wind, &|| {})
}

/// As [`simulate_many`], calling `tick` after every epoch (for progress bars).
pub fn simulate_many_with(
    policies: &[Policy],
    wind: &Wind,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Trajectory>, SolveError> {
    season_unobserved(policies, wind, SigmaSchedule::Fixed, tick)
}

/// Runs one controller over the record.
pub fn simulate(policy: &Policy, wind: &Wind) -> Result<Trajectory, SolveError> {
    Ok(season_unobserved(std::slice::from_ref(policy), wind, SigmaSchedule::Fixed, &|| {})?.remove(0))
}

/// As [`simulate`], showing every planning epoch to `observe`.
pub fn simulate_observed(
    policy: &Policy,
    wind: &Wind,
    observe: &mut dyn FnMut(&EpochView<'_>),
) -> Result<Trajectory, SolveError> {
    Ok(season(std::slice::from_ref(policy), wind, SigmaSchedule::Fixed, &|| {}, observe)?.remove(0))
}

/// The MPC loop of METHOD.md section 7 (with 11.2's `Sigma_k` and 11.3's
/// memory), for one or more controllers in lockstep; `tick` after every
/// epoch, `observe` sees every run's every epoch. `wind` is the evaluated
/// part: its interval 0 is the launch interval. [`season_flown`], keeping
/// every run's gates for its trajectory.
pub fn season(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    observe: &mut dyn FnMut(&EpochView<'_>),
) -> Result<Vec<Trajectory>, SolveError> {
    trajectories(policies, wind, |flown| lockstep(policies, wind, schedule, tick, Some(observe), flown))
}

/// [`season`] with no observer: the runs' horizon problems are solved
/// without building what only an observer reads (a UCB sweep's runs read
/// shared [`UcbPlanes`] instead of each building a reward table). The
/// trajectories are the same.
pub fn season_unobserved(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Trajectory>, SolveError> {
    trajectories(policies, wind, |flown| lockstep(policies, wind, schedule, tick, None, flown))
}

/// What a season tells of every run's gate of every interval: `(run, k, gate)`.
type Flown<'a> = dyn FnMut(usize, usize, usize) + 'a;

/// Every run's trajectory from the gates that `run` tells its `flown`.
fn trajectories(
    policies: &[Policy],
    wind: &Wind,
    run: impl FnOnce(&mut Flown<'_>) -> Result<(), SolveError>,
) -> Result<Vec<Trajectory>, SolveError> {
    let mut gates: Vec<Vec<usize>> = vec![Vec::with_capacity(wind.intervals()); policies.len()];
    run(&mut |run, _, gate| gates[run].push(gate))?;
    Ok(policies.iter().zip(gates).map(|(p, g)| Trajectory::evaluate(&p.params, &p.grid, wind, g)).collect())
}

/// The loop of [`season`], keeping only each run's last gate: `flown(run,
/// k, gate)` is told every run's gate of every interval `k`, in the order
/// of `k` (interval 0 is the launch gate), so that a caller may keep what
/// it needs of a run (a [`Tally`], say) instead of its whole trajectory.
pub fn season_flown(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    observe: &mut dyn FnMut(&EpochView<'_>),
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    lockstep(policies, wind, schedule, tick, Some(observe), flown)
}

/// [`season_flown`] with no observer, as [`season_unobserved`] solves.
pub fn season_flown_unobserved(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    lockstep(policies, wind, schedule, tick, None, flown)
}

/// The loop of [`season_flown`]; without an observer, the UCB runs with the
/// exact DP that decide on one forecast solve from shared [`UcbPlanes`].
fn lockstep(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    mut observe: Option<&mut dyn FnMut(&EpochView<'_>)>,
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    let Some(first) = policies.first() else { return Ok(()) };
    let (grid, k_count) = (&first.grid, wind.intervals());
    // Each run's gate in the last interval, and in the one being decided.
    let mut last = vec![grid.start(); policies.len()]; // launch interval
    let mut next = last.clone();
    if k_count > 0 {
        for i in 0..policies.len() {
            flown(i, 0, grid.start());
        }
    }
    // Memory starts empty at the first evaluated interval (METHOD.md 11.3).
    let mut memories: Vec<Option<Memory>> = policies
        .iter()
        .map(|p| (p.persistence.kind == ForecastKind::Memory).then(|| Memory::new(p.grid.len())))
        .collect();
    let same = |p: &Policy| p.persistence == first.persistence && p.params == first.params && p.grid == *grid;
    let shared = policies.iter().all(same);
    let mut readings = vec![f64::NAN; grid.len()];
    // The runs `at` decide on one forecast, made from the first one's
    // observation (or, when they share a forecaster, from its sources);
    // each plans from its own last gate. Runs that share a forecaster also
    // share, within an epoch, the samples of equal `(mu, sigma)` and their
    // sorted powers across forecasts. A single run keeps its samples from
    // epoch to epoch, up to [`SAMPLE_CACHE_MAX`] (winds recorded to 0.01 m/s
    // recur, and so do a cell's mean and deviation); many runs in lockstep, which share each epoch's
    // samples already and run beside other groups in a study, clear them
    // at each epoch, so that a study's memory does not grow.
    let mut cache = PlanCache::new(if policies.len() == 1 { SAMPLE_CACHE_MAX } else { 0 });
    let powers = RefCell::new(PowerCache::default());
    let (mut planes, mut ranks, mut starts) = (UcbPlanes::default(), Vec::new(), Vec::new());
    let mut decide = |at: &[usize],
                      k: usize,
                      last: &[usize],
                      next: &mut [usize],
                      row: &[f64],
                      memory: Option<&Memory>,
                      sources: Option<&[Source]>,
                      sigma: Option<Sigma>,
                      cache: &mut PlanCache| {
        let p0 = &policies[at[0]];
        let a0 = last[at[0]];
        let t0 = Instant::now();
        let f = match sources {
            Some(sources) => p0.persistence.forecast_from(sources, &mut cache.samples),
            None => {
                mask(p0.sensor(), a0, row, &mut readings);
                p0.persistence.forecast_observed(&Observation { a_t: a0, readings: &readings, memory, sigma })
            }
        };
        let ev = Evaluator::new(&p0.params, &p0.grid, &f).with_means(&cache.means);
        let ev = if at.len() > 1 { ev.shared_with(&powers) } else { ev };
        let forecast_s = t0.elapsed().as_secs_f64();
        // Unobserved, the UCB runs with the exact DP share one set of
        // planes of their ranks' rewards.
        let blind = observe.is_none();
        let plane_rank = |i: usize| if blind { policies[i].plane_rank(f.n) } else { None };
        ranks.clear();
        starts.clear();
        for &i in at {
            if let Some(rank) = plane_rank(i) {
                ranks.push(rank);
                starts.push(last[i]);
            }
        }
        if !ranks.is_empty() {
            ev.ucb_planes(&ranks, &starts, &mut planes);
        }
        for &i in at {
            let a_t = last[i];
            if let Some(rank) = plane_rank(i) {
                next[i] = planes.first_move(&p0.grid, f.leads, rank, a_t);
                flown(i, k, next[i]);
                continue;
            }
            let Some(observe) = observe.as_mut() else {
                next[i] = policies[i].plan(&ev, a_t, row[a_t])?.1.first();
                flown(i, k, next[i]);
                continue;
            };
            let (rewards, solution, (rewards_s, solve_s)) = policies[i].plan(&ev, a_t, row[a_t])?;
            let view = EpochView {
                policy: i,
                k,
                a_t,
                evaluator: &ev,
                rewards: &rewards,
                solution: &solution,
                forecast_s: forecast_s + rewards_s,
                solve_s,
                shared_by: at.len(),
            };
            observe(&view);
            next[i] = solution.first();
            flown(i, k, next[i]);
        }
        Ok::<(), SolveError>(())
    };
    let with_memory = shared && memories.iter().any(Option::is_some);
    // A sensor that observes every gate forecasts the same whatever the
    // gate flown: then one forecast serves all runs.
    let by_gate = !first.sensor().observes_every_gate();
    let mut order: Vec<usize> = (0..policies.len()).collect();
    let mut sources: Vec<Vec<Source>> = vec![Vec::new(); policies.len()];
    let mut keys: Vec<Vec<(usize, usize)>> = vec![Vec::new(); policies.len()];
    for k in 1..k_count {
        let row = wind.row(k - 1);
        for (i, m) in memories.iter_mut().enumerate() {
            if let Some(m) = m {
                m.observe(k - 1, policies[i].sensor(), last[i], row);
            }
        }
        let sigma = schedule.at(k);
        if shared {
            cache.bound();
            powers.borrow_mut().clear();
            // Without memory the forecast depends on the last gate only:
            // groups of equal last gate, in order of the gate (one group
            // when the sensor observes every gate). With memory,
            // groups of equal sources (gate and age of every lead and gate's
            // mean, METHOD.md 11.3), which fix the forecast: runs with equal
            // last gate and last-seen intervals are among them, and so are
            // runs whose memories differ only where no source is taken.
            if with_memory {
                for i in 0..policies.len() {
                    // The sources read the readings at observed gates only,
                    // so the unmasked row serves.
                    let obs = Observation { a_t: last[i], readings: row, memory: memories[i].as_ref(), sigma };
                    sources[i] = policies[i].persistence.sources(&obs);
                    keys[i] = sources[i].iter().map(|s| (s.gate, s.age)).collect();
                }
            }
            let key = |i: usize| (if with_memory || !by_gate { 0 } else { last[i] }, &keys[i]);
            order.sort_by(|&x, &y| key(x).cmp(&key(y)).then(x.cmp(&y)));
            let mut groups: Vec<Vec<usize>> = Vec::new();
            for (n, &i) in order.iter().enumerate() {
                match groups.last_mut() {
                    Some(g) if key(order[n - 1]) == key(i) => g.push(i),
                    _ => groups.push(vec![i]),
                }
            }
            for runs in groups {
                if !with_memory {
                    // Section 4's sources (the unmasked row serves, as above).
                    let obs = Observation { a_t: last[runs[0]], readings: row, memory: None, sigma };
                    sources[runs[0]] = first.persistence.sources(&obs);
                }
                let src = Some(sources[runs[0]].as_slice());
                decide(&runs, k, &last, &mut next, row, memories[runs[0]].as_ref(), src, sigma, &mut cache)?;
            }
        } else {
            for (i, memory) in memories.iter().enumerate() {
                decide(&[i], k, &last, &mut next, row, memory.as_ref(), None, sigma, &mut cache)?;
            }
        }
        last.copy_from_slice(&next);
        tick();
        crate::cancel::check()?;
    }
    Ok(())
}

/// How many forecast samples a single run's season keeps for reuse across
/// epochs (8 MiB, beyond one epoch's own).
pub const SAMPLE_CACHE_MAX: usize = 1 << 20;

/// What a controller keeps from epoch to epoch so as to plan faster with
/// the same decisions: the forecast samples already drawn and their cells'
/// expected-energy sums, by `(mu, sigma)` (winds recorded to 0.01 m/s
/// recur, and so do a cell's mean and deviation), up to a bound on the
/// samples kept. One cache serves one forecaster and one set of parameters.
#[derive(Debug, Clone, Default)]
pub struct PlanCache {
    samples: SampleCache,
    means: RefCell<MeanCache>,
    max: usize,
}

impl PlanCache {
    /// Keeps up to `max_samples` samples (plus one epoch's own) from
    /// epoch to epoch; 0 keeps none.
    pub fn new(max_samples: usize) -> PlanCache {
        PlanCache { max: max_samples, ..PlanCache::default() }
    }

    /// Forgets everything once more than the bound is kept (called at
    /// each epoch's start).
    pub fn bound(&mut self) {
        if self.samples.len() > self.max {
            self.samples.clear();
            self.means.get_mut().clear();
        }
    }

    /// Samples kept.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample is kept.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

/// Copies the readings the sensor observes after flying `a_t`; the rest become NaN.
pub fn mask(sensor: Sensor, a_t: usize, row: &[f64], out: &mut [f64]) {
    for (i, (o, &x)) in out.iter_mut().zip(row).enumerate() {
        *o = if sensor.observes(a_t, i) { x } else { f64::NAN };
    }
}

/// The omniscient optimum: one DP over the whole record with perfect knowledge.
pub fn omniscient(params: &Params, grid: &Grid, wind: &Wind) -> Trajectory {
    let plan = dp::solve_with(grid, wind.intervals(), grid.start(), |s, from, to| {
        power(params, grid.move_km(from, to), wind.at(s - 1, to), grid.heights_m()[to])
    });
    Trajectory::evaluate(params, grid, wind, plan.path)
}

/// The fixed altitude with the highest (`best = true`) or lowest mean hold
/// power, flown for the whole record; also returns its gate.
pub fn fixed(params: &Params, grid: &Grid, wind: &Wind, best: bool) -> (usize, Trajectory) {
    let pick = fixed_gate(params, grid, wind, best);
    (pick, fixed_at(params, grid, wind, pick))
}

/// The gate with the highest (`best = true`) or lowest mean hold power
/// `mean_k p(0, X_k(h))` over `wind` (ties: the lower gate).
pub fn fixed_gate(params: &Params, grid: &Grid, wind: &Wind, best: bool) -> usize {
    let k = wind.intervals();
    let h = grid.heights_m();
    let means: Vec<f64> = (0..grid.len())
        .map(|i| (0..k).map(|t| power(params, 0.0, wind.at(t, i), h[i])).sum::<f64>() / k as f64)
        .collect();
    let mut pick = 0;
    for i in 1..grid.len() {
        if (best && means[i] > means[pick]) || (!best && means[i] < means[pick]) {
            pick = i;
        }
    }
    pick
}

/// Gate `pick` flown over the whole of `wind`. A fixed run flies `h` from
/// the first interval on, with no move at all (METHOD.md section 7), so it
/// pays no climb from `h_start`.
pub fn fixed_at(params: &Params, grid: &Grid, wind: &Wind, pick: usize) -> Trajectory {
    let k = wind.intervals();
    let winds: Vec<f64> = (0..k).map(|t| wind.at(t, pick)).collect();
    let h = grid.heights_m()[pick];
    let power = winds.iter().map(|&v| power_parts(params, 0.0, v, h)).collect();
    Trajectory { gates: vec![pick; k], moves_km: vec![0.0; k], wind: winds, power }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toy() -> (Params, Grid, Wind) {
        let params = Params { samples: 20, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        let rows: Vec<Vec<f64>> = (0..60)
            .map(|k| (0..18).map(|i| 5.0 + 0.3 * i as f64 + 3.0 * ((k as f64) / 7.0 + i as f64 / 9.0).sin()).collect())
            .collect();
        (params, grid, Wind::from_rows(&rows))
    }

    #[test]
    fn omniscient_bounds_every_controller_and_fixed_baselines_order() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let omni = omniscient(&params, &grid, &wind).mean_power_kw();
        let (_, best) = fixed(&params, &grid, &wind, true);
        let (_, worst) = fixed(&params, &grid, &wind, false);
        assert!(best.mean_power_kw() >= worst.mean_power_kw());
        // Flying the best fixed gate from h_start (climb included) is a controller too.
        let ramp = best.gates.iter().enumerate().map(|(k, &g)| g.min(grid.start() + 6 * (k + 1))).collect();
        let climb = Trajectory::evaluate(&params, &grid, &wind, ramp);
        assert!(omni >= climb.mean_power_kw() - 1e-12);
        assert!(best.moves_km.iter().all(|&u| u == 0.0));
        for sensor in Sensor::ALL {
            for objective in
                [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.8 }, Objective::ProbabilityOfImprovement]
            {
                let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
                let t = simulate(&p, &wind).unwrap();
                assert_eq!(t.gates[0], grid.start());
                assert!(t.metrics(omni).ratio.unwrap() <= 1.0 + 1e-12, "{sensor} {objective}");
                // every move respects the rate limit
                assert!(t.moves_km.iter().all(|u| u.abs() <= 0.3 + 1e-12));
            }
        }
    }

    #[test]
    fn a_tally_is_its_trajectory_bit_for_bit() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let boot = Bootstrap::new(wind.intervals(), 7, 30, 5);
        for objective in [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.7 }] {
            let p =
                Policy::new(params.clone(), grid.clone(), sigma, Sensor::Multiple, objective, PlannerKind::Dp).unwrap();
            let t = simulate(&p, &wind).unwrap();
            let mut tally = Tally::new(grid.start(), Some(&boot), 10);
            for &g in &t.gates {
                tally.fly(&params, &grid, &wind, Some(&boot), g);
            }
            assert_eq!(tally.metrics(40.0), t.metrics(40.0));
            assert_eq!(tally.mean_power_kw().to_bits(), t.mean_power_kw().to_bits());
            let net: Vec<f64> = t.power.iter().map(Power::net).collect();
            assert_eq!(tally.net_block_sums(), boot.block_sums(&net));
            let moved: Vec<f64> = t.moves_km.iter().map(|&u| if u != 0.0 { 1.0 } else { 0.0 }).collect();
            assert_eq!(tally.moved_block_sums(), boot.block_sums(&moved));
            assert_eq!(tally.head(), &t.gates[..10]);
        }
    }

    #[test]
    fn a_cached_epoch_is_the_epoch_and_the_cache_is_bounded() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        for (sensor, objective) in [
            (Sensor::Remote, Objective::ExpectedEnergy),
            (Sensor::Multiple, Objective::ExpectedEnergy),
            (Sensor::Single, Objective::Ucb { alpha: 0.7 }),
        ] {
            let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
            // A bound of two epochs' samples: the cache is cleared on the
            // way; and one never reached, so that the second pass over the
            // wind (the same gates flown) finds every cell again.
            let cells = params.horizon * grid.len() * params.samples;
            let (mut small, mut big) = (PlanCache::new(2 * cells), PlanCache::new(usize::MAX));
            let (mut a_t, mut readings, mut most) = (grid.start(), vec![f64::NAN; grid.len()], 0);
            let mut after_first_pass = 0;
            for (pass, k) in (1..wind.intervals()).map(|k| (0, k)).chain((1..wind.intervals()).map(|k| (1, k))) {
                if pass == 1 && after_first_pass == 0 {
                    (a_t, after_first_pass) = (grid.start(), big.len());
                }
                mask(sensor, a_t, wind.row(k - 1), &mut readings);
                let want = p.epoch(a_t, &readings).unwrap();
                for cache in [&mut small, &mut big] {
                    let got = p.epoch_cached(a_t, &readings, cache).unwrap();
                    assert_eq!(
                        (&got.forecast, &got.rewards, &got.solution),
                        (&want.forecast, &want.rewards, &want.solution)
                    );
                }
                most = most.max(small.len());
                a_t = want.solution.first();
            }
            assert!(most <= 3 * cells && most > cells, "{sensor} {most}");
            // Nothing new was drawn in the second pass: all of it came from the cache.
            assert_eq!(big.len(), after_first_pass, "{sensor}");
        }
    }

    #[test]
    fn lockstep_equals_one_by_one() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let policies: Vec<Policy> = [0.5, 0.6, 0.9]
            .iter()
            .map(|&alpha| {
                Policy::new(
                    params.clone(),
                    grid.clone(),
                    sigma,
                    Sensor::Multiple,
                    Objective::Ucb { alpha },
                    PlannerKind::Dp,
                )
                .unwrap()
            })
            .collect();
        let many = simulate_many(&policies, &wind).unwrap();
        for (p, t) in policies.iter().zip(&many) {
            assert_eq!(&simulate(p, &wind).unwrap(), t);
        }
    }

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
