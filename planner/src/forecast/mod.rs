//! The forecasts (METHOD.md sections 4, 11.3 and 13): at each decision
//! epoch, for every lead `s = 1..T` and operating gate, the mean `mu` and
//! standard deviation `sigma` of a normal that is truncated to `[0, v_cap]`
//! and sampled at its midpoint quantiles. Four models make the moments, one
//! interface ([`Model`], dispatched by [`Forecaster`]) serves them all:
//!
//! - **persistence** (section 4, paper eqs. 1-2, [`Persistence`]): the mean
//!   is the nearest observed reading, the variance grows with the distance
//!   in gates and in intervals through the second-moment matrix [`Sigma`] of
//!   the record's finite differences;
//! - **memory** (11.3, [`Persistence`] with [`ForecastKind::Memory`]): also
//!   every gate's last observation before the last interval ([`Memory`]);
//! - **shear** (13.1, [`shear`]): the nearest reading extrapolated by a
//!   power law whose exponent is fitted once, with the residuals' `Sigma_b`;
//! - **gpkf** (13.2, [`gpkf`]): a Gaussian process over height filtered in
//!   time, whose hyperparameters are found once by a grid search on the
//!   likelihood, and whose filter each run keeps.
//!
//! The fits ([`fit`], [`Fitted`]) are plain values shared by every run; the
//! per-run state ([`Model::State`]) is what each run keeps between epochs.
//! [`skill`] scores the forecasts (13.3). Every model's moments are sampled
//! by the same code ([`Sampler`], [`Persistence::forecast_from`]).
//!
//! Files, from the top down: `forecaster` (the four models as one value,
//! and their fits), [`shear`] and [`gpkf`] (13.1, 13.2), `model` (the
//! interface, and persistence's implementation of it), this file
//! (persistence and memory, the sources, the samples), `sigma` ([`Sigma`]
//! and its running sums), `error`.

mod error;
mod forecaster;
pub mod gpkf;
mod model;
pub mod shear;
mod sigma;
pub mod skill;

pub use error::FitError;
pub use forecaster::{fit, Fitted, Forecaster, RunState};
pub use model::{ForecastModel, Model};
pub use sigma::{Sigma, SigmaSums};

use crate::config::Params;
use crate::sensor::Sensor;
use crate::truncnorm::{midpoints, TruncNormal};
use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;
use std::sync::Arc;

/// Which forecast the controller makes (METHOD.md 4 and 11.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForecastKind {
    /// Section 4: the nearest gate observed in the last interval.
    #[default]
    Persistence,
    /// Section 11.3: also every gate's last observation before it.
    Memory,
}

crate::names::named!(ForecastKind, "forecast", "persistence or memory", [
    Persistence => "persistence",
    Memory => "memory",
]);

/// What a turbine remembers of its sensor's past readings (METHOD.md 11.3):
/// for every operating gate, the last interval at which it was observed and
/// the reading then. Starts empty at the first evaluated interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Memory {
    now: Option<usize>,
    seen: Vec<Option<usize>>,
    value: Vec<f64>,
}

impl Memory {
    /// Nothing observed yet, over `gates` operating gates.
    pub fn new(gates: usize) -> Memory {
        Memory { now: None, seen: vec![None; gates], value: vec![f64::NAN; gates] }
    }

    /// Records what `sensor` observed in interval `t` after flying gate
    /// `a_t`: `row` holds the interval's wind (only the observed gates are
    /// read). Intervals are numbered as the caller likes, increasing.
    pub fn observe(&mut self, t: usize, sensor: Sensor, a_t: usize, row: &[f64]) {
        self.now = Some(t);
        for (j, &x) in row.iter().enumerate().take(self.seen.len()) {
            if sensor.observes(a_t, j) {
                self.seen[j] = Some(t);
                self.value[j] = x;
            }
        }
    }

    /// The last interval observed (`t`), if any.
    pub fn now(&self) -> Option<usize> {
        self.now
    }

    /// The last interval at which gate `j` was observed.
    pub fn last_seen(&self, j: usize) -> Option<usize> {
        self.seen[j]
    }

    /// Every gate's last-seen interval: with the record, this determines the
    /// memory, so runs with equal vectors (and last gate) share a forecast.
    pub fn last_seen_all(&self) -> &[Option<usize>] {
        &self.seen
    }

    /// The reading of gate `j` at its last observation (NaN if never).
    pub fn value(&self, j: usize) -> f64 {
        self.value[j]
    }
}

/// Where a forecast's mean comes from (METHOD.md 4 and 11.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    /// The gate whose reading is the mean.
    pub gate: usize,
    /// Intervals back from `t` of that reading (0: section 4's `h'`).
    pub age: usize,
    /// The mean `mu`.
    pub mean: f64,
    /// `v = d Sigma d^T` (not clamped).
    pub variance: f64,
}

/// What a forecast is made from at one epoch.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Gate flown in the last interval `t`.
    pub a_t: usize,
    /// That interval's readings, one per operating gate (unobserved ones unread).
    pub readings: &'a [f64],
    /// The turbine's memory through `t` (section 11.3); `None`: section 4.
    pub memory: Option<&'a Memory>,
    /// `Sigma` for this epoch (section 11.2's `Sigma_k`); `None`: the
    /// forecaster's own.
    pub sigma: Option<Sigma>,
}

impl<'a> Observation<'a> {
    /// Section 4's observation: the last interval's readings only.
    pub fn last(a_t: usize, readings: &'a [f64]) -> Observation<'a> {
        Observation { a_t, readings, memory: None, sigma: None }
    }
}

/// Forecast samples already drawn, by `(mu, sigma)`: the truncated normal's
/// midpoint quantiles depend on nothing else (for one forecaster), so runs
/// whose forecasts differ at some gates share the others' samples. The
/// forecasts made from the cache read their samples in its store, which
/// they share (nothing is copied); the store grows only while no forecast
/// made from it is alive, and is started afresh otherwise.
#[derive(Debug, Clone, Default)]
pub struct SampleCache {
    map: crate::floatkey::BitsMap<(u64, u64), usize>,
    store: Arc<Vec<f64>>,
    scratch: Scratch,
}

/// A draw's distributions new to the cache, kept for their capacity: each
/// one's place in the store, itself and its standardized bounds, and the
/// arguments of their `erfc`, two each (so that no draw allocates them).
#[derive(Debug, Clone, Default)]
struct Scratch {
    fresh: Vec<(usize, TruncNormal, crate::truncnorm::Standard)>,
    erfc: Vec<f64>,
}

impl SampleCache {
    /// Forgets every sample (e.g. at each epoch, to bound the memory).
    pub fn clear(&mut self) {
        self.map.clear();
        match Arc::get_mut(&mut self.store) {
            Some(store) => store.clear(),
            None => self.store = Arc::default(),
        }
    }

    /// The map, the store to append to and the draw's scratch: a fresh
    /// store (and the map forgotten) when a forecast still reads the
    /// current one.
    fn parts_mut(&mut self) -> (&mut crate::floatkey::BitsMap<(u64, u64), usize>, &mut Vec<f64>, &mut Scratch) {
        if Arc::get_mut(&mut self.store).is_none() {
            self.map.clear();
            self.store = Arc::default();
        }
        (&mut self.map, Arc::get_mut(&mut self.store).expect("a store no forecast reads"), &mut self.scratch)
    }

    /// Forgets every sample if more than `max` are kept, so that a cache
    /// kept across epochs stays within `max` plus one epoch's samples.
    pub fn bound(&mut self, max: usize) {
        if self.store.len() > max {
            self.clear();
        }
    }

    /// Samples kept.
    pub fn len(&self) -> usize {
        self.store.len()
    }

    /// Whether no sample is kept.
    pub fn is_empty(&self) -> bool {
        self.store.is_empty()
    }
}

/// Tolerance of METHOD.md 11.3's replacement rule on the variance.
pub const MEMORY_TIE_TOL: f64 = 1e-12;

/// Which cells of a forecast are sampled. A forecast that only the horizon
/// problems from a few gates read needs only the cells their paths can
/// reach (the DP from one gate reaches 13 of the 18 gates at lead 1 on the
/// default grid); the others keep their moments but no samples, and
/// reading their samples is a bug ([`Forecast::samples`] panics).
#[derive(Debug, Clone, Copy)]
pub enum Cells<'a> {
    /// Every lead and gate.
    All,
    /// At lead `s`, the gates of `reached[s - 1]` only
    /// ([`Grid::reached`](crate::grid::Grid::reached)).
    Reached(&'a [RangeInclusive<usize>]),
}

impl Cells<'_> {
    /// Whether lead `s` (1-based), gate `i` is sampled.
    #[inline]
    fn has(&self, s: usize, i: usize) -> bool {
        match self {
            Cells::All => true,
            Cells::Reached(reached) => reached[s - 1].contains(&i),
        }
    }
}

/// Where a cell that is not sampled starts in a forecast's store.
const UNDRAWN: usize = usize::MAX;

/// Forecast samples for leads `s = 1..T` at every operating gate.
#[derive(Clone)]
pub struct Forecast {
    /// Horizon `T`.
    pub leads: usize,
    /// Number of operating gates `N`.
    pub gates: usize,
    /// Samples per forecast `n`.
    pub n: usize,
    mean: Vec<f64>,
    std: Vec<f64>,
    /// Where each cell's `n` samples start in `store` (lead outer);
    /// [`UNDRAWN`] for a cell not sampled.
    at: Vec<usize>,
    /// The samples: the forecast's own, or a [`SampleCache`]'s store.
    store: Arc<Vec<f64>>,
}

/// Equal when the shapes, the moments and every cell's samples are (as
/// `f64`s), wherever the samples are stored.
impl PartialEq for Forecast {
    fn eq(&self, other: &Forecast) -> bool {
        (self.leads, self.gates, self.n) == (other.leads, other.gates, other.n)
            && self.mean == other.mean
            && self.std == other.std
            && self.cells().eq(other.cells())
    }
}

impl std::fmt::Debug for Forecast {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Forecast")
            .field("leads", &self.leads)
            .field("gates", &self.gates)
            .field("n", &self.n)
            .field("mean", &self.mean)
            .field("std", &self.std)
            .field("samples", &self.cells().collect::<Vec<_>>())
            .finish()
    }
}

/// Per-study constants of the forecast: the sample probabilities.
#[derive(Debug, Clone, PartialEq)]
pub struct Persistence {
    /// Uncertainty model.
    pub sigma: Sigma,
    /// Sensor configuration.
    pub sensor: Sensor,
    /// Horizon `T`.
    pub leads: usize,
    /// Truncation bound `v_cap` (m/s).
    pub v_cap: f64,
    /// Section 4 or 11.3: whether the controller keeps a [`Memory`] (the
    /// season simulator does when this is [`ForecastKind::Memory`]).
    pub kind: ForecastKind,
    probs: Vec<f64>,
}

impl Persistence {
    /// The forecaster for a sensor configuration.
    pub fn new(params: &Params, sigma: Sigma, sensor: Sensor) -> Persistence {
        Persistence {
            sigma,
            sensor,
            leads: params.horizon,
            v_cap: params.v_cap,
            kind: ForecastKind::Persistence,
            probs: midpoints(params.samples),
        }
    }

    /// The same forecaster with memory (11.3) or without.
    pub fn with_kind(mut self, kind: ForecastKind) -> Persistence {
        self.kind = kind;
        self
    }

    /// Mean and standard deviation at lead `s` (1-based) and gate `i`, given
    /// the gate `a_t` flown in the last interval and its readings.
    #[inline]
    pub fn moments(&self, a_t: usize, readings: &[f64], s: usize, i: usize) -> (f64, f64) {
        let j = self.sensor.nearest_observed(a_t, i);
        let dh = i as f64 - j as f64;
        (readings[j], self.sigma.variance(dh, s as f64).sqrt())
    }

    /// The forecast made at an epoch whose last interval was flown at gate
    /// `a_t` with `readings` (one per operating gate; unobserved ones unread).
    pub fn forecast(&self, a_t: usize, readings: &[f64]) -> Forecast {
        self.forecast_observed(&Observation::last(a_t, readings))
    }

    /// The source of the forecast at lead `s` (1-based) and gate `i`:
    /// section 4's `h'`, or with a memory section 11.3's choice among `h'`
    /// and every gate last observed before `t`, visited in tie order (`h'`,
    /// then the more recent, then the smaller `abs(i - j)`, then the lower
    /// gate), a candidate replacing the incumbent only if its `v` is smaller
    /// by more than [`MEMORY_TIE_TOL`].
    pub fn source(&self, obs: &Observation<'_>, s: usize, i: usize) -> Source {
        let sigma = obs.sigma.unwrap_or(self.sigma);
        let j = self.sensor.nearest_observed(obs.a_t, i);
        let mut best =
            Source { gate: j, age: 0, mean: obs.readings[j], variance: sigma.quadratic(i as f64 - j as f64, s as f64) };
        let Some(memory) = obs.memory else { return best };
        let Some(t) = memory.now() else { return best };
        let mut older: Vec<(usize, usize)> = (0..memory.last_seen_all().len())
            .filter_map(|g| memory.last_seen(g).filter(|&tj| tj < t).map(|tj| (t - tj, g)))
            .collect();
        older.sort_unstable_by_key(|&(age, g)| (age, g.abs_diff(i), g));
        for (age, g) in older {
            let v = sigma.quadratic(i as f64 - g as f64, (s + age) as f64);
            if v < best.variance - MEMORY_TIE_TOL {
                best = Source { gate: g, age, mean: memory.value(g), variance: v };
            }
        }
        best
    }

    /// Every lead and gate's [`Persistence::source`], lead outer (the same
    /// choices, each gate's candidates ordered once for all leads).
    pub fn sources(&self, obs: &Observation<'_>) -> Vec<Source> {
        let sigma = obs.sigma.unwrap_or(self.sigma);
        let gates = obs.readings.len();
        let older: Vec<(usize, usize)> = match obs.memory {
            Some(m) => match m.now() {
                Some(t) => (0..m.last_seen_all().len())
                    .filter_map(|g| m.last_seen(g).filter(|&tj| tj < t).map(|tj| (t - tj, g)))
                    .collect(),
                None => Vec::new(),
            },
            None => Vec::new(),
        };
        if older.is_empty() {
            // Section 4's sources only (no memory, or nothing older than
            // `t`): each lead and gate's nearest observed gate, lead outer.
            let mut out = Vec::with_capacity(self.leads * gates);
            for s in 1..=self.leads {
                out.extend((0..gates).map(|i| {
                    let j = self.sensor.nearest_observed(obs.a_t, i);
                    Source {
                        gate: j,
                        age: 0,
                        mean: obs.readings[j],
                        variance: sigma.quadratic(i as f64 - j as f64, s as f64),
                    }
                }));
            }
            return out;
        }
        let blank = Source { gate: 0, age: 0, mean: f64::NAN, variance: f64::NAN };
        let mut out = vec![blank; self.leads * gates];
        let mut cands = older.clone();
        for i in 0..gates {
            cands.sort_unstable_by_key(|&(age, g)| (age, g.abs_diff(i), g));
            let j = self.sensor.nearest_observed(obs.a_t, i);
            for s in 1..=self.leads {
                let mut best = Source {
                    gate: j,
                    age: 0,
                    mean: obs.readings[j],
                    variance: sigma.quadratic(i as f64 - j as f64, s as f64),
                };
                for &(age, g) in &cands {
                    let v = sigma.quadratic(i as f64 - g as f64, (s + age) as f64);
                    if v < best.variance - MEMORY_TIE_TOL {
                        let memory = obs.memory.expect("older candidates come from a memory");
                        best = Source { gate: g, age, mean: memory.value(g), variance: v };
                    }
                }
                out[(s - 1) * gates + i] = best;
            }
        }
        out
    }

    /// The `(gate, age)` of every lead and gate's source (lead outer): with
    /// the record, it fixes the forecast made from `obs` (the readings are
    /// only read at the sources; unobserved ones may hold anything).
    pub fn source_table(&self, obs: &Observation<'_>) -> Vec<(usize, usize)> {
        self.sources(obs).iter().map(|s| (s.gate, s.age)).collect()
    }

    /// The forecast whose every lead and gate (lead outer) has the mean and
    /// variance of `sources`; samples already drawn for the same `(mu,
    /// sigma)` are copied from `cache`, and new ones stored there.
    pub fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast {
        self.forecast_cells(sources, Cells::All, cache)
    }

    /// [`Persistence::forecast_from`] sampling only `cells`.
    pub fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        draw(self.leads, self.v_cap, &self.probs, sources, cells, cache)
    }

    /// Mean and standard deviation at lead `s` (1-based) and gate `i` of
    /// the forecast made from `obs`.
    #[inline]
    pub fn moments_observed(&self, obs: &Observation<'_>, s: usize, i: usize) -> (f64, f64) {
        if obs.memory.is_none() && obs.sigma.is_none() {
            return self.moments(obs.a_t, obs.readings, s, i);
        }
        let src = self.source(obs, s, i);
        (src.mean, src.variance.max(0.0).sqrt())
    }

    /// The forecast made from `obs` (sections 4, 11.2, 11.3).
    pub fn forecast_observed(&self, obs: &Observation<'_>) -> Forecast {
        if obs.memory.is_some() {
            return self.forecast_from(&self.sources(obs), &mut SampleCache::default());
        }
        let sigma = obs.sigma.unwrap_or(self.sigma);
        let gates = obs.readings.len();
        let n = self.probs.len();
        let cells = self.leads * gates;
        let mut mean = Vec::with_capacity(cells);
        let mut std = Vec::with_capacity(cells);
        let mut samples = vec![0.0; cells * n];
        for s in 1..=self.leads {
            for i in 0..gates {
                // Section 4 (with 11.2's Sigma_k when given).
                let j = self.sensor.nearest_observed(obs.a_t, i);
                let (mu, sd) = (obs.readings[j], sigma.variance(i as f64 - j as f64, s as f64).sqrt());
                let at = ((s - 1) * gates + i) * n;
                TruncNormal { mu, sigma: sd, lo: 0.0, hi: self.v_cap }
                    .quantiles_into(&self.probs, &mut samples[at..at + n]);
                mean.push(mu);
                std.push(sd);
            }
        }
        let at = (0..cells).map(|c| c * n).collect();
        Forecast { leads: self.leads, gates, n, mean, std, at, store: Arc::new(samples) }
    }
}

/// Section 4's samples for every lead and gate of `sources` (lead outer)
/// that `cells` holds:
/// the truncated normal's midpoint quantiles at `probs` on `[0, v_cap]`,
/// with standard deviation `sqrt(max(variance, 0))`; samples already drawn
/// for the same `(mu, sigma)` are read from `cache`, new ones stored there.
/// Every model's forecast is sampled here ([`Persistence::forecast_from`],
/// [`Sampler::forecast_from`]).
fn draw(
    leads: usize,
    v_cap: f64,
    probs: &[f64],
    sources: &[Source],
    cells: Cells<'_>,
    cache: &mut SampleCache,
) -> Forecast {
    crate::simd::dispatch(Draw { leads, v_cap, probs, sources, cells, cache })
}

/// [`draw`] as a [`crate::simd::Kernel`]: every cell's quantiles in one
/// dispatch.
struct Draw<'a> {
    leads: usize,
    v_cap: f64,
    probs: &'a [f64],
    sources: &'a [Source],
    cells: Cells<'a>,
    cache: &'a mut SampleCache,
}

impl crate::simd::Kernel for Draw<'_> {
    type Output = Forecast;
    #[inline(always)]
    fn run(self) -> Forecast {
        let Draw { leads, v_cap, probs, sources, cells, cache } = self;
        let n = probs.len();
        let gates = sources.len() / leads.max(1);
        let mut mean = Vec::with_capacity(sources.len());
        let mut std = Vec::with_capacity(sources.len());
        let mut offsets = Vec::with_capacity(sources.len());
        let (map, store, Scratch { fresh, erfc }) = cache.parts_mut();
        fresh.clear();
        erfc.clear();
        for (c, src) in sources.iter().enumerate() {
            let (mu, sd) = (src.mean, src.variance.max(0.0).sqrt());
            mean.push(mu);
            std.push(sd);
            if !cells.has(c / gates + 1, c % gates) {
                offsets.push(UNDRAWN);
                continue;
            }
            let key = (mu.to_bits(), sd.to_bits());
            let at = match map.get(&key) {
                Some(&at) => at,
                None => {
                    // Drawn into the cache's store, which the forecast reads.
                    let at = store.len();
                    store.resize(at + n, 0.0);
                    map.insert(key, at);
                    let d = TruncNormal { mu, sigma: sd, lo: 0.0, hi: v_cap };
                    match d.standard() {
                        Some(standard) => {
                            erfc.extend_from_slice(&standard.erfc_args());
                            fresh.push((at, d, standard));
                        }
                        None => d.quantiles_portable(probs, &mut store[at..at + n]),
                    }
                    at
                }
            };
            offsets.push(at);
        }
        // The new distributions' `Phi` at both bounds, side by side.
        crate::vecmath::erfc_in_place(erfc);
        for (&(at, d, standard), e) in fresh.iter().zip(erfc.chunks_exact(2)) {
            d.quantiles_standard(&standard, [0.5 * e[0], 0.5 * e[1]], probs, &mut store[at..at + n]);
        }
        Forecast { leads, gates, n, mean, std, at: offsets, store: Arc::clone(&cache.store) }
    }
}

/// The sampling every forecast model shares (METHOD.md 4 and 13): the
/// normal of each lead and gate's `(mu, sigma)` truncated to `[0, v_cap]`,
/// at the `n` midpoint probabilities `(q - 1/2) / n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    /// Horizon `T`.
    pub leads: usize,
    /// Truncation bound `v_cap` (m/s).
    pub v_cap: f64,
    probs: Vec<f64>,
}

impl Sampler {
    /// The sampler of `params` (horizon, `v_cap`, samples).
    pub fn new(params: &Params) -> Sampler {
        Sampler { leads: params.horizon, v_cap: params.v_cap, probs: midpoints(params.samples) }
    }

    /// Samples per forecast `n`.
    pub fn samples(&self) -> usize {
        self.probs.len()
    }

    /// The forecast of `sources` (lead outer, as [`Model::sources_into`]
    /// writes them), sampled through `cache` as
    /// [`Persistence::forecast_from`] samples.
    pub fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast {
        self.forecast_cells(sources, Cells::All, cache)
    }

    /// [`Sampler::forecast_from`] sampling only `cells`.
    pub fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        draw(self.leads, self.v_cap, &self.probs, sources, cells, cache)
    }
}

impl Forecast {
    /// Samples (ascending) at lead `s` (1-based) and gate `i`.
    ///
    /// # Panics
    ///
    /// When the cell was not sampled ([`Cells::Reached`] left it out).
    #[inline]
    pub fn samples(&self, s: usize, i: usize) -> &[f64] {
        let at = self.at[(s - 1) * self.gates + i];
        assert!(at != UNDRAWN, "the forecast's cell at lead {s}, gate {i} was not sampled");
        &self.store[at..at + self.n]
    }

    /// Whether the cell at lead `s` (1-based) and gate `i` was sampled.
    #[inline]
    pub fn sampled(&self, s: usize, i: usize) -> bool {
        self.at[(s - 1) * self.gates + i] != UNDRAWN
    }

    /// Every cell's samples (`None`: not sampled), lead outer.
    fn cells(&self) -> impl Iterator<Item = Option<&[f64]>> + '_ {
        self.at.iter().map(|&at| (at != UNDRAWN).then(|| &self.store[at..at + self.n]))
    }

    /// Mean `mu` of the parent normal at lead `s`, gate `i`.
    pub fn mean(&self, s: usize, i: usize) -> f64 {
        self.mean[(s - 1) * self.gates + i]
    }

    /// Standard deviation of the parent normal at lead `s`, gate `i`.
    pub fn std(&self, s: usize, i: usize) -> f64 {
        self.std[(s - 1) * self.gates + i]
    }
}

#[cfg(test)]
mod tests;
