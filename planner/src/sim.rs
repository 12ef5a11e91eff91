//! The closed-loop season simulator and its baselines (METHOD.md section 7):
//! model predictive control over a wind record, the omniscient optimum, the
//! best and worst fixed altitudes, and the metrics of section 8.

use crate::bootstrap::Bootstrap;
use crate::config::{ConfigError, Params};
use crate::forecast::{
    Forecast, ForecastKind, Memory, Observation, Persistence, SampleCache, Sigma, SigmaSums, Source,
};
use crate::grid::Grid;
use crate::objective::{ucb_rank, Evaluator, MeanCache, Objective, PowerCache, StageRewards};
use crate::plant::{power, power_parts};
use crate::power::Power;
use crate::record::{Record, Wind};
use crate::sensor::Sensor;
use crate::solve::planes::UcbPlans;
use crate::solve::{self, dp, PlannerKind, Problem, Solution, SolveError};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError, RwLock};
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
    /// solved from shared [`UcbPlanes`](crate::objective::UcbPlanes) (UCB with the exact DP and the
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
/// shared [`UcbPlanes`](crate::objective::UcbPlanes) instead of each building a reward table). The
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
/// exact DP that decide on one forecast solve from shared [`UcbPlanes`](crate::objective::UcbPlanes).
fn lockstep(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    mut observe: Option<&mut dyn FnMut(&EpochView<'_>)>,
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    let Some(mut step) = Lockstep::new(policies, wind, schedule) else { return Ok(()) };
    step.launch(flown);
    // A single run keeps its samples from epoch to epoch, up to
    // [`SAMPLE_CACHE_MAX`] (winds recorded to 0.01 m/s recur, and so do a
    // cell's mean and deviation); many runs in lockstep, which share each
    // epoch's samples already and run beside other groups in a study,
    // clear them at each epoch, so that a study's memory does not grow.
    let mut ws = Workspace::new(grid_len(policies), if policies.len() == 1 { SAMPLE_CACHE_MAX } else { 0 });
    let mut decided = Vec::new();
    while step.begin() {
        if step.shared {
            ws.clear_epoch();
        }
        for g in 0..step.groups.len() {
            decided.clear();
            step.decide(g, &mut ws, observe.as_deref_mut(), &mut decided)?;
            for &(i, gate) in &decided {
                step.next[i] = gate;
            }
        }
        step.end(flown);
        tick();
        crate::cancel::check()?;
    }
    Ok(())
}

fn grid_len(policies: &[Policy]) -> usize {
    policies.first().map_or(0, |p| p.grid.len())
}

/// What a thread keeps to decide groups of runs: scratch and the caches
/// of one epoch (of one lockstep), so that no epoch allocates.
struct Workspace {
    readings: Vec<f64>,
    cache: PlanCache,
    powers: RefCell<PowerCache>,
    planes: UcbPlans,
    ranks: Vec<usize>,
    starts: Vec<usize>,
}

impl Workspace {
    fn new(gates: usize, max_samples: usize) -> Workspace {
        Workspace {
            readings: vec![f64::NAN; gates],
            cache: PlanCache::new(max_samples),
            powers: RefCell::new(PowerCache::default()),
            planes: UcbPlans::default(),
            ranks: Vec::new(),
            starts: Vec::new(),
        }
    }

    /// At an epoch's start: the samples are kept within the cache's bound,
    /// the sorted powers of the last epoch's forecasts are forgotten.
    fn clear_epoch(&mut self) {
        self.cache.bound();
        self.powers.get_mut().clear();
    }

    /// Forgets every cache (before another season's epoch).
    fn forget(&mut self) {
        self.cache.samples.clear();
        self.cache.means.get_mut().clear();
        self.powers.get_mut().clear();
    }
}

/// The state of several controllers' season in lockstep between epochs:
/// every run's last gate and memory, and the epoch's groups of runs that
/// decide on one forecast. The groups of an epoch are independent of one
/// another (each reads only the state of the last epoch), so that they may
/// be decided in any order, by any thread: a group's decisions are the
/// same alone or beside others, only the caches it finds filled differ.
struct Lockstep<'p> {
    policies: &'p [Policy],
    wind: &'p Wind,
    schedule: SigmaSchedule<'p>,
    /// All runs share a forecaster (else each decides alone).
    shared: bool,
    with_memory: bool,
    /// The forecast depends on the last gate (not for a sensor that
    /// observes every gate).
    by_gate: bool,
    /// The interval being decided.
    k: usize,
    /// Each run's gate in the last interval, and in the one being decided.
    last: Vec<usize>,
    next: Vec<usize>,
    memories: Vec<Option<Memory>>,
    sigma: Option<Sigma>,
    sources: Vec<Vec<Source>>,
    keys: Vec<Vec<(usize, usize)>>,
    order: Vec<usize>,
    /// The epoch's groups; the first run of each is the one whose
    /// observation (or sources) makes the group's forecast.
    groups: Vec<Vec<usize>>,
}

impl<'p> Lockstep<'p> {
    fn new(policies: &'p [Policy], wind: &'p Wind, schedule: SigmaSchedule<'p>) -> Option<Lockstep<'p>> {
        let first = policies.first()?;
        let grid = &first.grid;
        // Memory starts empty at the first evaluated interval (METHOD.md 11.3).
        let memories: Vec<Option<Memory>> = policies
            .iter()
            .map(|p| (p.persistence.kind == ForecastKind::Memory).then(|| Memory::new(p.grid.len())))
            .collect();
        let same = |p: &Policy| p.persistence == first.persistence && p.params == first.params && p.grid == *grid;
        let shared = policies.iter().all(same);
        Some(Lockstep {
            policies,
            wind,
            schedule,
            shared,
            with_memory: shared && memories.iter().any(Option::is_some),
            // A sensor that observes every gate forecasts the same whatever
            // the gate flown: then one forecast serves all runs.
            by_gate: !first.sensor().observes_every_gate(),
            k: 0,
            last: vec![grid.start(); policies.len()], // launch interval
            next: vec![grid.start(); policies.len()],
            memories,
            sigma: None,
            sources: vec![Vec::new(); policies.len()],
            keys: vec![Vec::new(); policies.len()],
            order: (0..policies.len()).collect(),
            groups: Vec::new(),
        })
    }

    /// Tells `flown` every run's launch gate (interval 0).
    fn launch(&mut self, flown: &mut dyn FnMut(usize, usize, usize)) {
        if self.wind.intervals() > 0 {
            for i in 0..self.policies.len() {
                flown(i, 0, self.last[i]);
            }
        }
        self.k = 1;
    }

    /// Prepares the next epoch (its memories, `Sigma_k` and groups);
    /// `false` once every interval is decided.
    fn begin(&mut self) -> bool {
        let k = self.k;
        if k >= self.wind.intervals() {
            self.groups.clear();
            return false;
        }
        let (policies, last) = (self.policies, &self.last);
        let row = self.wind.row(k - 1);
        for (i, m) in self.memories.iter_mut().enumerate() {
            if let Some(m) = m {
                m.observe(k - 1, policies[i].sensor(), last[i], row);
            }
        }
        self.sigma = self.schedule.at(k);
        self.groups.clear();
        if !self.shared {
            self.groups.extend((0..policies.len()).map(|i| vec![i]));
            return true;
        }
        // Without memory the forecast depends on the last gate only: groups
        // of equal last gate, in order of the gate (one group when the
        // sensor observes every gate). With memory, groups of equal sources
        // (gate and age of every lead and gate's mean, METHOD.md 11.3),
        // which fix the forecast: runs with equal last gate and last-seen
        // intervals are among them, and so are runs whose memories differ
        // only where no source is taken.
        let sigma = self.sigma;
        if self.with_memory {
            for i in 0..policies.len() {
                // The sources read the readings at observed gates only, so
                // the unmasked row serves.
                let obs = Observation { a_t: last[i], readings: row, memory: self.memories[i].as_ref(), sigma };
                self.sources[i] = policies[i].persistence.sources(&obs);
                self.keys[i] = self.sources[i].iter().map(|s| (s.gate, s.age)).collect();
            }
        }
        let (with_memory, by_gate, keys) = (self.with_memory, self.by_gate, &self.keys);
        let key = |i: usize| (if with_memory || !by_gate { 0 } else { last[i] }, &keys[i]);
        self.order.sort_by(|&x, &y| key(x).cmp(&key(y)).then(x.cmp(&y)));
        for (n, &i) in self.order.iter().enumerate() {
            match self.groups.last_mut() {
                Some(g) if key(self.order[n - 1]) == key(i) => g.push(i),
                _ => self.groups.push(vec![i]),
            }
        }
        if !with_memory {
            for runs in &self.groups {
                // Section 4's sources (the unmasked row serves, as above).
                let obs = Observation { a_t: last[runs[0]], readings: row, memory: None, sigma };
                self.sources[runs[0]] = policies[0].persistence.sources(&obs);
            }
        }
        true
    }

    /// Decides group `g` of the epoch: pushes `(run, gate)` for each of its
    /// runs onto `decided`. The runs decide on one forecast, made from the
    /// first one's observation (or, when they share a forecaster, from its
    /// sources); each plans from its own last gate. Runs that share a
    /// forecaster also share, within an epoch, the samples of equal `(mu,
    /// sigma)` and their sorted powers across forecasts (what `ws` kept of
    /// the epoch's groups it decided before).
    fn decide<'f>(
        &self,
        g: usize,
        ws: &mut Workspace,
        mut observe: Option<&mut (dyn FnMut(&EpochView<'_>) + 'f)>,
        decided: &mut Vec<(usize, usize)>,
    ) -> Result<(), SolveError> {
        let (policies, last, k) = (self.policies, &self.last, self.k);
        let at = &self.groups[g][..];
        let row = self.wind.row(k - 1);
        let p0 = &policies[at[0]];
        let a0 = last[at[0]];
        let t0 = Instant::now();
        let f = if self.shared {
            p0.persistence.forecast_from(&self.sources[at[0]], &mut ws.cache.samples)
        } else {
            mask(p0.sensor(), a0, row, &mut ws.readings);
            let memory = self.memories[at[0]].as_ref();
            let obs = Observation { a_t: a0, readings: &ws.readings, memory, sigma: self.sigma };
            p0.persistence.forecast_observed(&obs)
        };
        let ev = Evaluator::new(&p0.params, &p0.grid, &f).with_means(&ws.cache.means);
        let ev = if at.len() > 1 { ev.shared_with(&ws.powers) } else { ev };
        let forecast_s = t0.elapsed().as_secs_f64();
        // Unobserved, the UCB runs with the exact DP share one set of
        // planes of their ranks' rewards.
        let blind = observe.is_none();
        let plane_rank = |i: usize| if blind { policies[i].plane_rank(f.n) } else { None };
        ws.ranks.clear();
        ws.starts.clear();
        for &i in at {
            if let Some(rank) = plane_rank(i) {
                ws.ranks.push(rank);
                ws.starts.push(last[i]);
            }
        }
        if !ws.ranks.is_empty() {
            ws.planes.fill(&ev, &ws.ranks, &ws.starts);
        }
        for &i in at {
            let a_t = last[i];
            if let Some(rank) = plane_rank(i) {
                decided.push((i, ws.planes.first_move(&p0.grid, f.leads, rank, a_t)));
                continue;
            }
            let Some(observe) = observe.as_mut() else {
                decided.push((i, policies[i].plan(&ev, a_t, row[a_t])?.1.first()));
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
            decided.push((i, solution.first()));
        }
        Ok(())
    }

    /// Ends the epoch once every group is decided (`next` filled): tells
    /// `flown` every run's gate, in the order of the runs.
    fn end(&mut self, flown: &mut dyn FnMut(usize, usize, usize)) {
        for (i, &gate) in self.next.iter().enumerate() {
            flown(i, self.k, gate);
        }
        self.last.copy_from_slice(&self.next);
        self.k += 1;
    }
}

/// One of several lockstep seasons run side by side by
/// [`seasons_flown_unobserved`]: its runs and what it tells of their gates.
pub struct Unit<'a> {
    /// The runs, in lockstep (as [`season_flown_unobserved`]'s `policies`).
    pub policies: &'a [Policy],
    /// Told every run's gate of every interval, as [`season_flown`]'s `flown`.
    pub flown: &'a mut (dyn FnMut(usize, usize, usize) + Send),
}

/// Most threads of computation [`seasons_flown_unobserved`] (and a study)
/// takes. A study's three sensors decide on about 1 to 10 forecasts per
/// epoch each (the single sensor about 10, the multiple 5, the remote 1),
/// so that past 16 threads none would find work.
pub const MAX_THREADS: usize = 16;

/// [`season_flown_unobserved`] for several lockstep seasons over the same
/// wind, on `threads` threads of computation (the calling thread among
/// them; at most [`MAX_THREADS`]). With one thread the seasons run one
/// after another, each as [`season_flown_unobserved`] runs it. With more,
/// each epoch of a season is one task for the thread that takes it, and a
/// thread that finds no season's epoch to take helps decide the groups of
/// one under way (the runs that decide on one forecast): a group decides
/// the same alone or beside others, so the results do not depend on the
/// threads, only the caches a group finds filled do. `tick` is called
/// after every epoch of every season. On an error every thread stops and
/// the error of the first season (in the order of `units`) that failed is
/// returned.
pub fn seasons_flown_unobserved(
    units: &mut [Unit<'_>],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<(), SolveError> {
    let threads = threads.clamp(1, MAX_THREADS);
    if threads == 1 {
        for unit in units.iter_mut() {
            lockstep(unit.policies, wind, schedule, tick, None, unit.flown)?;
        }
        return Ok(());
    }
    let mut slots = Vec::new();
    let mut progress = Vec::new();
    for unit in units.iter_mut() {
        let Some(mut step) = Lockstep::new(unit.policies, wind, schedule) else { continue };
        step.launch(unit.flown);
        progress.push(Progress { left: wind.intervals().saturating_sub(1), ..Progress::default() });
        slots.push(Slot {
            step: RwLock::new(step),
            decided: Mutex::new(Vec::new()),
            flown: Mutex::new(&mut *unit.flown),
            gates: grid_len(unit.policies),
        });
    }
    let pool = Pool {
        sched: Mutex::new(Sched { units: progress, failed: None, stop: false, waiting: 0 }),
        wake: Condvar::new(),
        slots,
    };
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads)
            .map(|_| {
                let (token, pool) = (crate::cancel::current(), &pool);
                scope.spawn(move || crate::cancel::within(token, || pool.work(tick)))
            })
            .collect();
        pool.work(tick);
        for h in helpers {
            h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
    });
    match pool.sched.into_inner().unwrap_or_else(PoisonError::into_inner).failed {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

/// A season of [`seasons_flown_unobserved`]: its state between epochs,
/// the decisions of the epoch under way, its `flown`.
struct Slot<'p, 'f> {
    step: RwLock<Lockstep<'p>>,
    decided: Mutex<Vec<(usize, usize)>>,
    flown: Mutex<&'f mut (dyn FnMut(usize, usize, usize) + Send)>,
    gates: usize,
}

/// Where a season of the pool is, as the threads see it (under the
/// pool's lock).
#[derive(Default)]
struct Progress {
    /// A thread runs its epoch under way (or is about to).
    owned: bool,
    done: bool,
    /// The epoch under way: its groups, how many are taken, how many
    /// being decided, and the order they are taken in (the largest first,
    /// so that the last ones taken are short).
    groups: usize,
    claimed: usize,
    running: usize,
    claim: Vec<usize>,
    /// Epochs done and left, and the seconds they took, to estimate the
    /// work left.
    epochs: usize,
    left: usize,
    spent: f64,
}

impl Progress {
    /// Seconds of work left, as the epochs so far took (a season not yet
    /// begun comes first).
    fn work_left(&self) -> f64 {
        if self.epochs == 0 {
            f64::INFINITY
        } else {
            self.left as f64 * self.spent / self.epochs as f64
        }
    }
}

struct Sched {
    units: Vec<Progress>,
    /// The first season (by index) that failed, and its error.
    failed: Option<(usize, SolveError)>,
    stop: bool,
    /// Threads waiting on the pool's condition variable.
    waiting: usize,
}

struct Pool<'p, 'f> {
    sched: Mutex<Sched>,
    /// Signalled whenever an epoch may be taken, a group may be helped
    /// with, an epoch's last group is decided, or the pool stops.
    wake: Condvar,
    slots: Vec<Slot<'p, 'f>>,
}

/// Stops the pool if its thread panics, so that no other waits for it.
struct StopOnPanic<'a, 'p, 'f>(&'a Pool<'p, 'f>);

impl Drop for StopOnPanic<'_, '_, '_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.lock().stop = true;
            self.0.wake.notify_all();
        }
    }
}

/// A thread's workspace and which season's epoch its caches hold.
struct Hand {
    ws: Workspace,
    holds: Option<(usize, usize)>,
    decided: Vec<(usize, usize)>,
}

impl Pool<'_, '_> {
    fn lock(&self) -> MutexGuard<'_, Sched> {
        self.sched.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn wait<'g>(&self, mut guard: MutexGuard<'g, Sched>) -> MutexGuard<'g, Sched> {
        guard.waiting += 1;
        let mut guard = self.wake.wait(guard).unwrap_or_else(PoisonError::into_inner);
        guard.waiting -= 1;
        guard
    }

    /// Wakes the waiting threads, if any (a notification is a system call
    /// even when no thread waits: an epoch makes several).
    fn notify(&self, s: &Sched) {
        if s.waiting > 0 {
            self.wake.notify_all();
        }
    }

    fn fail(&self, unit: usize, e: SolveError) {
        let mut s = self.lock();
        if s.failed.as_ref().is_none_or(|(u, _)| unit < *u) {
            s.failed = Some((unit, e));
        }
        s.stop = true;
        drop(s);
        self.wake.notify_all();
    }

    /// A thread's loop: takes the epoch of the season with the most work
    /// left that no thread runs, else helps with the epoch under way that
    /// has the most groups not yet taken, else waits.
    fn work(&self, tick: &(dyn Fn() + Sync)) {
        let _stop = StopOnPanic(self);
        let gates = self.slots.iter().map(|s| s.gates).max().unwrap_or(0);
        let mut hand = Hand { ws: Workspace::new(gates, 0), holds: None, decided: Vec::new() };
        let mut s = self.lock();
        loop {
            if s.stop || s.units.iter().all(|p| p.done) {
                return;
            }
            let free = (0..s.units.len()).filter(|&u| !s.units[u].owned && !s.units[u].done);
            if let Some(u) =
                free.max_by(|&a, &b| s.units[a].work_left().total_cmp(&s.units[b].work_left()).then(b.cmp(&a)))
            {
                s.units[u].owned = true;
                drop(s);
                self.epoch(u, &mut hand, tick);
                s = self.lock();
                continue;
            }
            let open = (0..s.units.len()).filter(|&u| s.units[u].owned && s.units[u].claimed < s.units[u].groups);
            if let Some(u) = open.max_by_key(|&u| (s.units[u].groups - s.units[u].claimed, std::cmp::Reverse(u))) {
                let p = &mut s.units[u];
                let (g, epoch) = (p.claim[p.claimed], p.epochs);
                p.claimed += 1;
                p.running += 1;
                drop(s);
                self.group(u, epoch, g, &mut hand);
                s = self.lock();
                let p = &mut s.units[u];
                p.running -= 1;
                if p.running == 0 && p.claimed == p.groups {
                    self.notify(&s);
                }
                continue;
            }
            s = self.wait(s);
        }
    }

    /// Decides group `g` of season `u`'s epoch (the `epoch`-th).
    fn group(&self, u: usize, epoch: usize, g: usize, hand: &mut Hand) {
        if hand.holds != Some((u, epoch)) {
            // The caches are one season's, of one epoch (as one thread's
            // season keeps them).
            hand.ws.forget();
            hand.holds = Some((u, epoch));
        }
        let slot = &self.slots[u];
        hand.decided.clear();
        let step = slot.step.read().unwrap_or_else(PoisonError::into_inner);
        let decided = step.decide(g, &mut hand.ws, None, &mut hand.decided);
        drop(step);
        match decided {
            Ok(()) => slot.decided.lock().unwrap_or_else(PoisonError::into_inner).extend_from_slice(&hand.decided),
            Err(e) => self.fail(u, e),
        }
    }

    /// Runs the next epoch of season `u`, which this thread took: begins
    /// it, decides its groups (others may help), ends it.
    fn epoch(&self, u: usize, hand: &mut Hand, tick: &(dyn Fn() + Sync)) {
        let started = Instant::now();
        let slot = &self.slots[u];
        let mut step = slot.step.write().unwrap_or_else(PoisonError::into_inner);
        let more = step.begin();
        let groups = step.groups.len();
        let mut claim: Vec<usize> = (0..groups).collect();
        claim.sort_by_key(|&g| std::cmp::Reverse(step.groups[g].len()));
        drop(step);
        let mut s = self.lock();
        let p = &mut s.units[u];
        if !more {
            (p.done, p.owned) = (true, false);
            self.notify(&s);
            return;
        }
        let epoch = p.epochs;
        (p.groups, p.claimed, p.running, p.claim) = (groups, 0, 0, claim);
        if groups > 1 {
            self.notify(&s);
        }
        loop {
            if s.stop {
                return;
            }
            let p = &mut s.units[u];
            if p.claimed == p.groups {
                break;
            }
            let g = p.claim[p.claimed];
            p.claimed += 1;
            p.running += 1;
            drop(s);
            self.group(u, epoch, g, hand);
            s = self.lock();
            s.units[u].running -= 1;
        }
        while s.units[u].running > 0 && !s.stop {
            s = self.wait(s);
        }
        if s.stop {
            return;
        }
        drop(s);
        let mut step = slot.step.write().unwrap_or_else(PoisonError::into_inner);
        for (i, gate) in slot.decided.lock().unwrap_or_else(PoisonError::into_inner).drain(..) {
            step.next[i] = gate;
        }
        step.end(&mut **slot.flown.lock().unwrap_or_else(PoisonError::into_inner));
        drop(step);
        tick();
        if let Err(e) = crate::cancel::check() {
            self.fail(u, e.into());
            return;
        }
        let mut s = self.lock();
        let p = &mut s.units[u];
        p.owned = false;
        p.epochs += 1;
        p.left = p.left.saturating_sub(1);
        p.spent += started.elapsed().as_secs_f64();
        self.notify(&s);
    }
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

    /// Every sensor's runs (EE, PI, three UCB levels) of `toy`, as a study
    /// has them, with memory or without.
    fn study_like(memory: bool) -> (Params, Grid, Wind, Vec<Vec<Policy>>) {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let kind = if memory { ForecastKind::Memory } else { ForecastKind::Persistence };
        let objectives = [
            Objective::ExpectedEnergy,
            Objective::ProbabilityOfImprovement,
            Objective::Ucb { alpha: 0.5 },
            Objective::Ucb { alpha: 0.7 },
            Objective::Ucb { alpha: 0.95 },
        ];
        let policies = Sensor::ALL
            .into_iter()
            .map(|sensor| {
                objectives
                    .iter()
                    .map(|&o| {
                        let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, o, PlannerKind::Dp).unwrap();
                        p.with_forecast(kind)
                    })
                    .collect()
            })
            .collect();
        (params, grid, wind, policies)
    }

    /// Every season's `(run, k, gate)`, in the order told.
    type Told = Vec<Vec<(usize, usize, usize)>>;

    /// What `seasons_flown_unobserved` returns and tells on `threads`
    /// threads, and its ticks.
    fn side_by_side(policies: &[Vec<Policy>], wind: &Wind, threads: usize) -> (Result<(), SolveError>, Told, usize) {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let mut told: Told = vec![Vec::new(); policies.len()];
        let mut flown: Vec<_> =
            told.iter_mut().map(|t| move |run: usize, k: usize, gate: usize| t.push((run, k, gate))).collect();
        let mut units: Vec<Unit<'_>> =
            policies.iter().zip(&mut flown).map(|(policies, flown)| Unit { policies, flown }).collect();
        let ticks = AtomicUsize::new(0);
        let tick = || {
            ticks.fetch_add(1, Ordering::Relaxed);
        };
        let done = seasons_flown_unobserved(&mut units, wind, SigmaSchedule::Fixed, threads, &tick);
        drop(units);
        drop(flown);
        (done, told, ticks.into_inner())
    }

    #[test]
    fn seasons_side_by_side_do_not_depend_on_the_threads() {
        for memory in [false, true] {
            let (_, _, wind, policies) = study_like(memory);
            // Alone, one run at a time: what every thread count must give.
            let alone: Vec<Vec<Vec<usize>>> =
                policies.iter().map(|runs| runs.iter().map(|p| simulate(p, &wind).unwrap().gates).collect()).collect();
            for threads in [1, 2, 3, 8, MAX_THREADS, MAX_THREADS + 5] {
                let (done, told, ticks) = side_by_side(&policies, &wind, threads);
                done.unwrap();
                assert_eq!(ticks, policies.len() * (wind.intervals() - 1), "threads {threads}");
                for (unit, told) in told.iter().enumerate() {
                    // Each run's gates are told in the order of the intervals.
                    let mut gates = vec![Vec::new(); policies[unit].len()];
                    for &(run, k, gate) in told {
                        assert_eq!(k, gates[run].len(), "threads {threads} unit {unit} run {run}");
                        gates[run].push(gate);
                    }
                    assert_eq!(gates, alone[unit], "memory {memory} threads {threads} unit {unit}");
                }
            }
        }
    }

    #[test]
    fn seasons_side_by_side_stop_on_cancellation_and_on_a_panic() {
        let (_, _, wind, policies) = study_like(false);
        for threads in [1, 3, 8] {
            let token = crate::cancel::Token::new();
            token.cancel();
            let (done, told, ticks) = crate::cancel::scope(token, || side_by_side(&policies, &wind, threads));
            assert!(matches!(done, Err(SolveError::Cancelled(_))), "threads {threads}: {done:?}");
            // Each season stops after its first epoch at the latest.
            assert!(ticks <= policies.len(), "threads {threads}: {ticks} epochs");
            assert!(told.iter().all(|t| t.len() <= 2 * policies[0].len()), "threads {threads}");
        }
        // A panic in one season's `flown` reaches the caller: no thread is
        // left waiting for the one that panicked.
        for threads in [1, 3, 8] {
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                let mut quiet = |_: usize, _: usize, _: usize| {};
                let mut loud = |_: usize, k: usize, _: usize| assert!(k < 5, "interval {k}");
                let mut units = vec![
                    Unit { policies: &policies[0], flown: &mut quiet },
                    Unit { policies: &policies[1], flown: &mut loud },
                ];
                seasons_flown_unobserved(&mut units, &wind, SigmaSchedule::Fixed, threads, &|| {})
            }));
            let panic = caught.expect_err("the panic reaches the caller");
            let message = panic.downcast_ref::<String>().map(String::as_str).unwrap_or_default();
            assert!(message.contains("interval 5"), "threads {threads}: {message}");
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
