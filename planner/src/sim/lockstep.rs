//! The engine of the MPC loop of METHOD.md section 7 (with 11.2's
//! `Sigma_k` and 11.3's memory): several controllers flown over the same
//! record in lockstep, epoch by epoch, the runs that see the same forecast
//! deciding on it together; and which `Sigma` each epoch forecasts with
//! ([`SigmaSchedule`]).

use super::cache::{PlanCache, SAMPLE_CACHE_MAX};
use super::policy::{mask, EpochView, Policy};
use crate::forecast::{ForecastKind, Memory, Observation, Sigma, SigmaSums, Source};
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

/// The state of several controllers' season in lockstep between epochs:
/// every run's last gate and memory, and the epoch's groups of runs that
/// decide on one forecast. The groups of an epoch are independent of one
/// another (each reads only the state of the last epoch), so that they may
/// be decided in any order, by any thread: a group's decisions are the
/// same alone or beside others, only the caches it finds filled differ.
pub(super) struct Lockstep<'p> {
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
    pub(super) next: Vec<usize>,
    memories: Vec<Option<Memory>>,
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
        // Memory starts empty at the first evaluated interval (METHOD.md 11.3).
        let memories: Vec<Option<Memory>> = policies
            .iter()
            .map(|p| (p.persistence.kind == ForecastKind::Memory).then(|| Memory::new(p.grid.len())))
            .collect();
        let same = |p: &Policy| {
            p.persistence == first.persistence
                && p.params == first.params
                && p.grid == *grid
                && (p.export_limit == first.export_limit && p.cap_blind == first.cap_blind)
        };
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
    pub(super) fn launch(&mut self, flown: &mut dyn FnMut(usize, usize, usize)) {
        if self.wind.intervals() > 0 {
            for i in 0..self.policies.len() {
                flown(i, 0, self.last[i]);
            }
        }
        self.k = 1;
    }

    /// Prepares the next epoch (its memories, `Sigma_k` and groups);
    /// `false` once every interval is decided.
    pub(super) fn begin(&mut self) -> bool {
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
        let f = if self.shared {
            p0.persistence.forecast_from(&self.sources[at[0]], &mut ws.cache.samples)
        } else {
            mask(p0.sensor(), a0, row, &mut ws.readings);
            let memory = self.memories[at[0]].as_ref();
            let obs = Observation { a_t: a0, readings: &ws.readings, memory, sigma: self.sigma };
            p0.persistence.forecast_observed(&obs)
        };
        // The runs of a group share their export limit (METHOD.md 14).
        let cap = p0.planning_cap(k);
        let ev = Evaluator::new(&p0.params, &p0.grid, &f).with_means(&ws.cache.means).with_cap(cap);
        let ev = if at.len() > 1 { ev.shared_with(&ws.powers) } else { ev };
        let forecast_s = t0.elapsed().as_secs_f64();
        // Unobserved, the UCB runs with the exact DP share one set of
        // planes of their ranks' rewards.
        // (The planes rely on the uncapped power curve.)
        let blind = observe.is_none() && cap == f64::INFINITY;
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
    use crate::forecast::Sigma;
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
}
