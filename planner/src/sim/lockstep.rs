//! The engine of the MPC loop of METHOD.md section 7 (with 11.2's
//! `Sigma_k`, 11.3's memory and section 13's models): several controllers
//! flown over the same record in lockstep, epoch by epoch, each run's
//! forecast state fed the interval it flew, the runs that see the same
//! forecast deciding on it together; and which `Sigma` each epoch
//! forecasts with ([`SigmaSchedule`]).

use super::cache::{PlanCache, SAMPLE_CACHE_MAX};
use super::policy::{mask, EpochView, Policy};
use crate::forecast::{Cells, ForecastModel, Model, RunState, SampleCache, Sigma, SigmaSums, Source};
use crate::objective::{Evaluator, PowerCache};
use crate::record::Wind;
use crate::solve::planes::UcbPlans;
use crate::solve::SolveError;
use std::cell::RefCell;
use std::time::Instant;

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

/// The loop of [`season_flown`]; without an observer, the UCB runs with the
/// exact DP that decide on one forecast solve from shared [`UcbPlanes`](crate::objective::UcbPlanes).
pub(super) fn lockstep(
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

pub(super) fn grid_len(policies: &[Policy]) -> usize {
    policies.first().map_or(0, |p| p.grid.len())
}

/// What a thread keeps to decide groups of runs: scratch and the caches
/// of one epoch (of one lockstep), so that no epoch allocates.
pub(super) struct Workspace {
    readings: Vec<f64>,
    cache: PlanCache,
    powers: RefCell<PowerCache>,
    planes: UcbPlans,
    ranks: Vec<usize>,
    starts: Vec<usize>,
    /// The gates the planes' paths reach, per lead ([`crate::grid::Grid::reached`]).
    reached: Vec<std::ops::RangeInclusive<usize>>,
    /// A lone run's sources (of a lockstep whose runs do not share a forecaster).
    sources: Vec<Source>,
}

impl Workspace {
    pub(super) fn new(gates: usize, max_samples: usize) -> Workspace {
        Workspace {
            readings: vec![f64::NAN; gates],
            cache: PlanCache::new(max_samples),
            powers: RefCell::new(PowerCache::default()),
            planes: UcbPlans::default(),
            ranks: Vec::new(),
            starts: Vec::new(),
            reached: Vec::new(),
            sources: Vec::new(),
        }
    }

    /// At an epoch's start: the samples are kept within the cache's bound,
    /// the sorted powers of the last epoch's forecasts are forgotten.
    fn clear_epoch(&mut self) {
        self.cache.bound();
        self.powers.get_mut().clear();
    }

    /// Forgets every cache (before another season's epoch).
    pub(super) fn forget(&mut self) {
        self.cache.samples.clear();
        self.cache.means.get_mut().clear();
        self.powers.get_mut().clear();
    }
}

/// Which runs of a lockstep whose runs share a forecaster decide on one
/// forecast: exactly those whose forecasts are equal, by what fixes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Grouping {
    /// Persistence and shear: the last gate (with the record and the
    /// epoch's `Sigma`), or nothing for a sensor that observes every gate.
    Gate,
    /// Memory (11.3): the sources (gate and age of every lead and gate's mean).
    Sources,
    /// GP-KF (13.2): the filter, which the gates flown since the start fix
    /// (with the record and the sensor): runs of one history share it.
    History,
}

/// The state of several controllers' season in lockstep between epochs:
/// every run's last gate and forecast state, and the epoch's groups of runs
/// that decide on one forecast. The groups of an epoch are independent of one
/// another (each reads only the state of the last epoch), so that they may
/// be decided in any order, by any thread: a group's decisions are the
/// same alone or beside others, only the caches it finds filled differ.
pub(super) struct Lockstep<'p> {
    policies: &'p [Policy],
    wind: &'p Wind,
    schedule: SigmaSchedule<'p>,
    /// All runs share a forecaster (else each decides alone).
    shared: bool,
    grouping: Grouping,
    /// The forecast depends on the last gate (not for a sensor that
    /// observes every gate).
    by_gate: bool,
    /// The interval being decided.
    k: usize,
    /// Each run's gate in the last interval, and in the one being decided.
    last: Vec<usize>,
    pub(super) next: Vec<usize>,
    /// Each run's forecast state, fed every interval it flew.
    states: Vec<RunState>,
    /// Under [`Grouping::History`], each run's class of gates flown so far
    /// (runs of one class have flown the same gates), and scratch.
    history: Vec<usize>,
    flights: Vec<(usize, usize)>,
    classes: Vec<(usize, usize)>,
    /// Per class of this interval, the run that observed it for the class.
    observer: Vec<usize>,
    sigma: Option<Sigma>,
    sources: Vec<Vec<Source>>,
    keys: Vec<Vec<(usize, usize)>>,
    order: Vec<usize>,
    /// The epoch's groups; the first run of each is the one whose
    /// observation (or sources) makes the group's forecast.
    pub(super) groups: Vec<Vec<usize>>,
}

impl<'p> Lockstep<'p> {
    pub(super) fn new(policies: &'p [Policy], wind: &'p Wind, schedule: SigmaSchedule<'p>) -> Option<Lockstep<'p>> {
        let first = policies.first()?;
        let grid = &first.grid;
        // Every state starts at the first evaluated interval (METHOD.md
        // 11.3's empty memory, 13.2's filter at `m = 0`, `P = C`).
        let states: Vec<RunState> = policies.iter().map(|p| p.start()).collect();
        let same = |p: &Policy| {
            p.forecaster == first.forecaster
                && p.params == first.params
                && p.grid == *grid
                && (p.export_limit == first.export_limit && p.cap_blind == first.cap_blind)
        };
        let shared = policies.iter().all(same);
        let grouping = match first.forecaster.model() {
            ForecastModel::Persistence | ForecastModel::Shear => Grouping::Gate,
            ForecastModel::Memory => Grouping::Sources,
            ForecastModel::Gpkf => Grouping::History,
        };
        Some(Lockstep {
            policies,
            wind,
            schedule,
            shared,
            grouping,
            // A sensor that observes every gate forecasts the same whatever
            // the gate flown: then one forecast serves all runs.
            by_gate: !first.sensor().observes_every_gate(),
            k: 0,
            last: vec![grid.start(); policies.len()], // launch interval
            next: vec![grid.start(); policies.len()],
            states,
            history: vec![0; policies.len()],
            flights: Vec::with_capacity(policies.len()),
            classes: Vec::with_capacity(policies.len()),
            observer: Vec::with_capacity(policies.len()),
            sigma: None,
            sources: vec![Vec::new(); policies.len()],
            keys: vec![Vec::new(); policies.len()],
            order: (0..policies.len()).collect(),
            groups: Vec::new(),
        })
    }

    /// Tells `flown` every run's launch gate (interval 0).
    pub(super) fn launch(&mut self, flown: &mut dyn FnMut(usize, usize, usize)) {
        if self.wind.intervals() > 0 {
            for i in 0..self.policies.len() {
                flown(i, 0, self.last[i]);
            }
        }
        self.k = 1;
    }

    /// Prepares the next epoch (its states, `Sigma_k` and groups);
    /// `false` once every interval is decided.
    pub(super) fn begin(&mut self) -> bool {
        let k = self.k;
        if k >= self.wind.intervals() {
            self.groups.clear();
            return false;
        }
        let classed = self.shared && self.grouping == Grouping::History;
        if classed {
            self.classify();
        }
        let (policies, last) = (self.policies, &self.last);
        let row = self.wind.row(k - 1);
        if classed {
            // The runs' classes after this interval first: runs of one
            // class have equal filters after it (the same gates of the same
            // record observed in the same order), so the first run of each
            // class observes and the others take a copy of its filter.
            self.observer.clear();
            self.observer.resize(self.classes.len(), usize::MAX);
            for i in 0..self.states.len() {
                let first = &mut self.observer[self.history[i]];
                if *first == usize::MAX {
                    *first = i;
                    policies[i].observe(&mut self.states[i], k - 1, last[i], row);
                } else {
                    let (done, rest) = self.states.split_at_mut(i);
                    rest[0].clone_from(&done[*first]);
                }
            }
        } else {
            // The states read the row at the gates their sensor observes
            // only, so the unmasked row serves.
            for (i, state) in self.states.iter_mut().enumerate() {
                policies[i].observe(state, k - 1, last[i], row);
            }
        }
        self.sigma = self.schedule.at(k);
        self.groups.clear();
        if !self.shared {
            self.groups.extend((0..policies.len()).map(|i| vec![i]));
            return true;
        }
        // Persistence and shear depend on the last gate only: groups of
        // equal last gate, in order of the gate (one group when the sensor
        // observes every gate). With memory, groups of equal sources (gate
        // and age of every lead and gate's mean, METHOD.md 11.3), which fix
        // the forecast: runs with equal last gate and last-seen intervals
        // are among them, and so are runs whose memories differ only where
        // no source is taken. The GP-KF, groups of one class of gates flown
        // since the start: their filters saw the same gates of the same
        // record, so they are equal (runs whose filters are equal by
        // chance with other histories decide apart, on equal forecasts).
        let sigma = self.sigma;
        let forecaster = &policies[0].forecaster;
        match self.grouping {
            Grouping::Gate => {}
            Grouping::Sources => {
                for (((state, &a_t), sources), key) in
                    self.states.iter().zip(last).zip(&mut self.sources).zip(&mut self.keys)
                {
                    forecaster.sources_into(state, a_t, row, sigma, sources);
                    *key = sources.iter().map(|s| (s.gate, s.age)).collect();
                }
            }
            // Classed above, before the states observed the interval.
            Grouping::History => {}
        }
        let (grouping, by_gate, keys, history) = (self.grouping, self.by_gate, &self.keys, &self.history);
        let key = |i: usize| {
            let first = match grouping {
                Grouping::Gate if by_gate => last[i],
                Grouping::Gate | Grouping::Sources => 0,
                Grouping::History => history[i],
            };
            (first, &keys[i])
        };
        self.order.sort_by(|&x, &y| key(x).cmp(&key(y)).then(x.cmp(&y)));
        for (n, &i) in self.order.iter().enumerate() {
            match self.groups.last_mut() {
                Some(g) if key(self.order[n - 1]) == key(i) => g.push(i),
                _ => self.groups.push(vec![i]),
            }
        }
        if grouping != Grouping::Sources {
            for runs in &self.groups {
                // The first run's sources (the unmasked row serves, as above).
                let i = runs[0];
                forecaster.sources_into(&self.states[i], last[i], row, sigma, &mut self.sources[i]);
            }
        }
        true
    }

    /// Under [`Grouping::History`], each run's class after the interval
    /// just flown: its class before and the gates its sensor observed
    /// (fixed by the gate flown, or the same for all with a sensor that
    /// observes every gate), numbered in order of the pairs.
    fn classify(&mut self) {
        self.flights.clear();
        let by_gate = self.by_gate;
        self.flights.extend(self.history.iter().zip(&self.last).map(|(&c, &a)| (c, if by_gate { a } else { 0 })));
        self.classes.clear();
        self.classes.extend_from_slice(&self.flights);
        self.classes.sort_unstable();
        self.classes.dedup();
        for (c, f) in self.history.iter_mut().zip(&self.flights) {
            *c = self.classes.binary_search(f).expect("every flight is classed");
        }
    }

    /// Decides group `g` of the epoch: pushes `(run, gate)` for each of its
    /// runs onto `decided`. The runs decide on one forecast, made from the
    /// first one's observation (or, when they share a forecaster, from its
    /// sources); each plans from its own last gate. Runs that share a
    /// forecaster also share, within an epoch, the samples of equal `(mu,
    /// sigma)` and their sorted powers across forecasts (what `ws` kept of
    /// the epoch's groups it decided before).
    pub(super) fn decide<'f>(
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
        // The runs of a group share their export limit (METHOD.md 14).
        let cap = p0.planning_cap(k);
        // Unobserved, the UCB runs with the exact DP share one set of
        // planes of their ranks' rewards.
        // (Under a cap they plan without: the planes rely on the uncapped
        // power curve.)
        let blind = observe.is_none() && cap == f64::INFINITY;
        let plane_rank = |i: usize| if blind { policies[i].plane_rank(p0.params.samples) } else { None };
        ws.ranks.clear();
        ws.starts.clear();
        for &i in at {
            if let Some(rank) = plane_rank(i) {
                ws.ranks.push(rank);
                ws.starts.push(last[i]);
            }
        }
        let f = if self.shared {
            let sources = &self.sources[at[0]];
            if ws.ranks.len() == at.len() {
                // Planes alone read the forecast, and only at the cells
                // that paths from the runs' gates reach: the others are
                // not sampled.
                p0.grid.reached(&ws.starts, p0.forecaster.leads(), &mut ws.reached);
                p0.forecaster.forecast_cells(sources, Cells::Reached(&ws.reached), &mut ws.cache.samples)
            } else {
                p0.forecaster.forecast_from(sources, &mut ws.cache.samples)
            }
        } else {
            // Alone: its own forecaster, samples of its own.
            mask(p0.sensor(), a0, row, &mut ws.readings);
            p0.forecaster.sources_into(&self.states[at[0]], a0, &ws.readings, self.sigma, &mut ws.sources);
            p0.forecaster.forecast_from(&ws.sources, &mut SampleCache::default())
        };
        debug_assert_eq!(f.n, p0.params.samples);
        let ev = Evaluator::new(&p0.params, &p0.grid, &f).with_means(&ws.cache.means).with_cap(cap);
        let ev = if at.len() > 1 { ev.shared_with(&ws.powers) } else { ev };
        let forecast_s = t0.elapsed().as_secs_f64();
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
    pub(super) fn end(&mut self, flown: &mut dyn FnMut(usize, usize, usize)) {
        for (i, &gate) in self.next.iter().enumerate() {
            flown(i, self.k, gate);
        }
        self.last.copy_from_slice(&self.next);
        self.k += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forecast::{Forecaster, Sigma};
    use crate::objective::Objective;
    use crate::sensor::Sensor;
    use crate::sim::{simulate, simulate_many, toy};
    use crate::solve::PlannerKind;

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
    fn gpkf_runs_in_lockstep_equal_one_by_one() {
        // Runs of one history share the observation of each interval (one
        // observes, the others copy its filter); they decide on reached
        // cells only when all of a group's runs are UCB runs.
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let fitted = crate::forecast::fit(
            ForecastModel::Gpkf,
            &wind,
            grid.heights_m(),
            &crate::forecast::gpkf::GpGrid::default(),
        )
        .unwrap();
        for sensor in [Sensor::Single, Sensor::Multiple, Sensor::Remote] {
            let objectives = [
                Objective::Ucb { alpha: 0.2 },
                Objective::Ucb { alpha: 0.5 },
                Objective::Ucb { alpha: 0.5 },
                Objective::Ucb { alpha: 0.9 },
                Objective::ExpectedEnergy,
                Objective::ProbabilityOfImprovement,
            ];
            let policies: Vec<Policy> = objectives
                .iter()
                .map(|&o| {
                    let forecaster = Forecaster::new(&params, grid.heights_m(), sigma, sensor, &fitted).unwrap();
                    Policy::new(params.clone(), grid.clone(), sigma, sensor, o, PlannerKind::Dp)
                        .unwrap()
                        .with_forecaster(forecaster)
                })
                .collect();
            let many = simulate_many(&policies, &wind).unwrap();
            for (p, t) in policies.iter().zip(&many) {
                assert_eq!(&simulate(p, &wind).unwrap(), t, "{sensor} {}", p.objective);
            }
            assert_eq!(many[1], many[2], "equal runs fly equal seasons");
        }
    }
}
