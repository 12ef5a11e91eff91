//! The GP-KF forecast (METHOD.md 13.2): a Gaussian process over height,
//! filtered in time.
//!
//! The residual field `f_k = X_k - M` over the `N` operating gates follows
//! `f_{k+1} = rho f_k + w_k`, `w_k ~ Normal(0, (1 - rho^2) C)`, `rho = exp(-1
//! / l_t)`, with the stationary covariance over height `C_ij = q k(|h_i -
//! h_j|)` ([`Kernel`]); observing gate `j` gives `y = X_k(h_j) - M_j =
//! f_k[j] + e`, `e ~ Normal(0, r)`. Each run keeps its own [`GpFilter`] (the mean
//! `m` and covariance `P` of `f` given what its sensor saw), started at the
//! first evaluated interval with `m = 0`, `P = C`; the fitted values
//! ([`GpFit`]: `M`, `q`, the kernel, `l_h`, `l_t`, `r`) are found once by
//! [`fit_gpkf`]'s grid search on the likelihood and shared by every run.
//!
//! Forecast at lead `s`, gate `i`: `mu = M_i + rho^s m_i`, `sigma^2 =
//! rho^(2s) P_ii + (1 - rho^(2s)) C_ii + r`, with `rho^s` the product of `s`
//! factors `rho` (left to right) and `rho^(2s) = rho^s * rho^s`.
//!
//! **Why hand loops and not `faer` or `nalgebra`.** Every operation of the
//! filter is a scalar update of METHOD.md's sequential form: a column
//! scaled by `1 / S`, a rank-one update `P <- P - g P[j, :]`, a symmetrized
//! sum; nothing is factorized or inverted. On 18 x 18 matrices (2.6 KB, in
//! L1) these are loops over contiguous rows that the compiler vectorizes;
//! a linear-algebra crate adds nothing to them but a dependency, generic
//! dispatch and, for `faer`, a thread pool and its own blocking tuned for
//! large matrices. The loops also fix the order of every floating-point
//! operation as METHOD.md writes it (no fused multiply-add, no reordered
//! sums), so the FMU and `awe run` agree bit for bit. The tests check the
//! filter against the direct GP posterior computed with `nalgebra` from the
//! full space-time covariance.

mod search;

pub(crate) use search::median_spacing;
pub use search::{fit_gpkf, GpFitReport, GpGrid};

use super::{Cells, Model, SampleCache, Sampler, Source};
use crate::config::{limits, within, ConfigError, Params};
use crate::forecast::{Forecast, ForecastModel, Sigma};
use crate::sensor::Sensor;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use thiserror::Error;

/// The covariance over height of the residual field (METHOD.md 13.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kernel {
    /// `C_ij = q exp(-|h_i - h_j| / l_h)`.
    Exponential,
    /// `C_ij = q exp(-(h_i - h_j)^2 / (2 l_h^2))`.
    SquaredExponential,
}

crate::names::named!(Kernel, "gp_kernel", "exponential or squared_exponential", [
    Exponential => "exponential",
    SquaredExponential => "squared_exponential",
]);

impl Kernel {
    /// `C_ij` for gates at `h_i`, `h_j` (m), variance `q`, length `l_h` (m).
    #[inline]
    pub fn covariance(self, q: f64, h_i: f64, h_j: f64, l_h: f64) -> f64 {
        let d = h_i - h_j;
        match self {
            Kernel::Exponential => q * libm::exp(-d.abs() / l_h),
            Kernel::SquaredExponential => q * libm::exp(-(d * d) / (2.0 * l_h * l_h)),
        }
    }
}

/// The GP-KF's fitted values (METHOD.md 13.2), shared by every run: what
/// `awe fit` prints and the FMU takes as parameters (named as here).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpFit {
    /// Climatology `M_i` (m/s), one per operating gate, ascending height.
    pub climatology: Vec<f64>,
    /// Variance `q` of the residual field (m^2/s^2).
    pub gp_variance: f64,
    /// Covariance over height.
    pub gp_kernel: Kernel,
    /// Length over height `l_h` (m).
    pub gp_length_height: f64,
    /// Length in time `l_t` (intervals).
    pub gp_length_time: f64,
    /// Measurement noise `r`: a variance (m^2/s^2).
    pub gp_noise: f64,
}

impl GpFit {
    /// Checks every value against [`limits`] for `gates` operating gates
    /// (the climatology has one speed per gate within `[0,
    /// MAX_SPEED_M_S]`); errors name the parameter and its limit.
    pub fn validate(&self, gates: usize) -> Result<(), ConfigError> {
        use limits::*;
        if gates > MAX_GP_GATES {
            return Err(ConfigError::Work {
                what: "operating gates of the gpkf forecast",
                value: gates,
                limit: MAX_GP_GATES,
            });
        }
        if self.climatology.len() != gates {
            return Err(ConfigError::PerGate { name: "climatology", found: self.climatology.len(), expected: gates });
        }
        for &m in &self.climatology {
            within("climatology", m, 0.0, false, MAX_SPEED_M_S)?;
        }
        within("gp_variance", self.gp_variance, 0.0, false, MAX_GP_VARIANCE)?;
        within("gp_length_height", self.gp_length_height, GP_LENGTH_HEIGHT_M.0, false, GP_LENGTH_HEIGHT_M.1)?;
        within("gp_length_time", self.gp_length_time, GP_LENGTH_TIME.0, false, GP_LENGTH_TIME.1)?;
        within("gp_noise", self.gp_noise, GP_NOISE.0, false, GP_NOISE.1)?;
        Ok(())
    }
}

/// What the filter and the forecast derive from a [`GpFit`] on the
/// operating gates, computed once: `C`, `(1 - rho^2) C`, `rho`, `rho^2`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Prior {
    /// Gates `N`.
    n: usize,
    /// `C`, row-major.
    c: Vec<f64>,
    /// `(1 - rho^2) C`, row-major: the predict step's added covariance.
    q: Vec<f64>,
    rho: f64,
    rho2: f64,
    /// Noise `r`.
    r: f64,
}

impl Prior {
    /// The prior of `kernel` with variance `q`, length `l_h` over the gates
    /// at `heights` (m), length `l_t` in time and noise `r`.
    pub(crate) fn new(heights: &[f64], kernel: Kernel, q: f64, l_h: f64, l_t: f64, r: f64) -> Prior {
        let n = heights.len();
        let mut c = vec![0.0; n * n];
        for (a, &ha) in heights.iter().enumerate() {
            for (b, &hb) in heights.iter().enumerate() {
                c[a * n + b] = kernel.covariance(q, ha, hb, l_h);
            }
        }
        let mut prior = Prior { n, c, q: vec![0.0; n * n], rho: 0.0, rho2: 0.0, r };
        prior.set_time(l_t);
        prior
    }

    /// Sets `l_t` (and so `rho` and `(1 - rho^2) C`), keeping `C`.
    pub(crate) fn set_time(&mut self, l_t: f64) {
        self.rho = libm::exp(-1.0 / l_t);
        self.rho2 = self.rho * self.rho;
        let w = 1.0 - self.rho2;
        for (q, &c) in self.q.iter_mut().zip(&self.c) {
            *q = w * c;
        }
    }

    /// Sets the noise `r`.
    pub(crate) fn set_noise(&mut self, r: f64) {
        self.r = r;
    }
}

/// The filter's mean and covariance with the scratch of a scalar update:
/// the one implementation of METHOD.md 13.2's predict and update steps,
/// shared by every run's [`GpFilter`] and by the fit's likelihood.
#[derive(Debug)]
pub(crate) struct Core {
    n: usize,
    /// `m`.
    m: Vec<f64>,
    /// `P`, row-major.
    p: Vec<f64>,
    /// `g = P[:, j] / S` of the last update.
    g: Vec<f64>,
    /// `P[j, :]` before the last update.
    row: Vec<f64>,
}

/// A copy into an existing core reuses its vectors (no allocation).
impl Clone for Core {
    fn clone(&self) -> Core {
        Core { n: self.n, m: self.m.clone(), p: self.p.clone(), g: self.g.clone(), row: self.row.clone() }
    }

    fn clone_from(&mut self, source: &Core) {
        self.n = source.n;
        self.m.clone_from(&source.m);
        self.p.clone_from(&source.p);
        self.g.clone_from(&source.g);
        self.row.clone_from(&source.row);
    }
}

impl Core {
    /// `m = 0`, `P = C`.
    pub(crate) fn new(prior: &Prior) -> Core {
        let n = prior.n;
        Core { n, m: vec![0.0; n], p: prior.c.clone(), g: vec![0.0; n], row: vec![0.0; n] }
    }

    /// Back to `m = 0`, `P = C` (no allocation).
    pub(crate) fn reset(&mut self, prior: &Prior) {
        self.m.fill(0.0);
        self.p.copy_from_slice(&prior.c);
    }

    /// `m <- rho m`.
    #[inline]
    pub(crate) fn predict_mean(&mut self, prior: &Prior) {
        for m in &mut self.m {
            *m *= prior.rho;
        }
    }

    /// `P <- rho^2 P + (1 - rho^2) C`.
    #[inline]
    pub(crate) fn predict_covariance(&mut self, prior: &Prior) {
        for (p, &q) in self.p.iter_mut().zip(&prior.q) {
            *p = prior.rho2 * *p + q;
        }
    }

    /// The scalar update with `y` at gate `j`: `S = P_jj + r`, `g = P[:, j]
    /// / S`, `m <- m + g (y - m_j)`, `P <- P - g P[j, :]`. Returns `(S, v)`,
    /// `v = y - m_j` before the update. `O(N^2)`, no allocation.
    #[inline]
    pub(crate) fn update(&mut self, prior: &Prior, j: usize, y: f64) -> (f64, f64) {
        let n = self.n;
        let s = self.p[j * n + j] + prior.r;
        for (a, g) in self.g.iter_mut().enumerate() {
            *g = self.p[a * n + j] / s;
        }
        self.row.copy_from_slice(&self.p[j * n..(j + 1) * n]);
        let v = y - self.m[j];
        for (m, &g) in self.m.iter_mut().zip(&self.g) {
            *m += g * v;
        }
        for (p_row, &g) in self.p.chunks_exact_mut(n).zip(&self.g) {
            for (p, &r) in p_row.iter_mut().zip(&self.row) {
                *p -= g * r;
            }
        }
        (s, v)
    }

    /// `P <- (P + P^T) / 2`.
    pub(crate) fn symmetrize(&mut self) {
        let n = self.n;
        for a in 0..n {
            for b in a + 1..n {
                let x = (self.p[a * n + b] + self.p[b * n + a]) / 2.0;
                self.p[a * n + b] = x;
                self.p[b * n + a] = x;
            }
        }
    }
}

/// One scalar update's term of the log-likelihood, `-(ln(2 pi S) + v^2 /
/// S) / 2`, with `ln(2 pi S)` given.
#[inline]
pub(crate) fn likelihood_term(ln_2pi_s: f64, s: f64, v: f64) -> f64 {
    -(ln_2pi_s + v * v / s) / 2.0
}

/// `ln(2 pi S)`.
#[inline]
pub(crate) fn ln_2pi(s: f64) -> f64 {
    libm::log(2.0 * PI * s)
}

/// One run's GP-KF filter (METHOD.md 13.2): the mean and covariance of the
/// residual field given what the run's sensor observed, with preallocated
/// scratch, so that observing an interval costs `O(N^2)` per observed gate
/// and allocates nothing. [`GpFilter::state`] is its compact state.
#[derive(Debug)]
pub struct GpFilter {
    core: Core,
    /// Intervals observed since the start (the first one is not predicted).
    intervals: u64,
}

/// A copy into an existing filter reuses its vectors (no allocation).
impl Clone for GpFilter {
    fn clone(&self) -> GpFilter {
        GpFilter { core: self.core.clone(), intervals: self.intervals }
    }

    fn clone_from(&mut self, source: &GpFilter) {
        self.core.clone_from(&source.core);
        self.intervals = source.intervals;
    }
}

/// Equal when the intervals observed, the means and the covariances are.
impl PartialEq for GpFilter {
    fn eq(&self, other: &GpFilter) -> bool {
        self.intervals == other.intervals && self.core.m == other.core.m && self.core.p == other.core.p
    }
}

impl GpFilter {
    /// Intervals observed so far.
    pub fn intervals(&self) -> u64 {
        self.intervals
    }

    /// The mean `m` of the residual field over the operating gates.
    pub fn mean(&self) -> &[f64] {
        &self.core.m
    }

    /// The covariance `P`, row-major (symmetric between intervals).
    pub fn covariance(&self) -> &[f64] {
        &self.core.p
    }

    /// The compact state: `m` and `P`'s upper triangle (`P` is symmetric
    /// between intervals, so nothing is lost).
    pub fn state(&self) -> FilterState {
        let n = self.core.n;
        let mut covariance = Vec::with_capacity(n * (n + 1) / 2);
        for a in 0..n {
            covariance.extend_from_slice(&self.core.p[a * n + a..(a + 1) * n]);
        }
        FilterState { intervals: self.intervals, mean: self.core.m.clone(), covariance }
    }
}

/// A [`GpFilter`]'s state as saved (in an FMU state, a file): `N + N (N +
/// 1) / 2` numbers and the count of intervals observed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterState {
    /// Intervals observed since the filter started (0: `m = 0`, `P = C`).
    pub intervals: u64,
    /// The mean `m`, one per operating gate.
    pub mean: Vec<f64>,
    /// `P`'s upper triangle, row by row: `P_00, P_01, .., P_0(N-1), P_11, ..`.
    pub covariance: Vec<f64>,
}

/// A saved forecast state ([`FilterState`], or any model's values) that
/// does not fit the forecaster.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StateError {
    /// A part has the wrong number of values (any model's: `state` is the
    /// whole of a forecaster's values, which a persistence or shear state
    /// has none of).
    #[error("forecast state: `{part}` has {found} values; expected {expected} for {gates} operating gates")]
    Length {
        /// `mean`, `covariance`, or `state`.
        part: &'static str,
        /// Values found.
        found: usize,
        /// Values expected.
        expected: usize,
        /// Operating gates.
        gates: usize,
    },
    /// A count of intervals that is not a whole number within its range.
    #[error("forecast state: `{part}`[{index}] = {} must be a whole number of intervals within [{}, 2^53]", crate::num::Num(*.value), if *.never { "-1 (never)" } else { "0" })]
    Count {
        /// `intervals`, `now` or `seen`.
        part: &'static str,
        /// Index within the part.
        index: usize,
        /// The value.
        value: f64,
        /// Whether -1 (never observed) is allowed.
        never: bool,
    },
    /// A value is not finite, or a variance is negative.
    #[error("GP-KF filter state: `{part}`[{index}] = {} must be finite{}", crate::num::Num(*.value), if *.variance { " and >= 0 (a variance)" } else { "" })]
    Value {
        /// `mean` or `covariance`.
        part: &'static str,
        /// Index within the part.
        index: usize,
        /// The value.
        value: f64,
        /// Whether it is a diagonal entry of `P`.
        variance: bool,
    },
}

/// The GP-KF forecaster of one sensor configuration: the fitted values
/// and what is derived from them on the operating gates.
#[derive(Debug, Clone, PartialEq)]
pub struct Gpkf {
    fit: GpFit,
    /// Sensor configuration.
    pub sensor: Sensor,
    sampler: Sampler,
    prior: Prior,
    /// `rho^s`, `rho^(2s)` and `1 - rho^(2s)` for `s = 1..T`.
    leads: Vec<(f64, f64, f64)>,
}

impl Gpkf {
    /// The forecaster of `fit` on the operating gates at `heights` (m):
    /// checks `fit` against the limits ([`GpFit::validate`]).
    pub fn new(params: &Params, heights: &[f64], fit: GpFit, sensor: Sensor) -> Result<Gpkf, ConfigError> {
        fit.validate(heights.len())?;
        let prior =
            Prior::new(heights, fit.gp_kernel, fit.gp_variance, fit.gp_length_height, fit.gp_length_time, fit.gp_noise);
        let mut leads = Vec::with_capacity(params.horizon);
        let mut a = 1.0;
        for _ in 0..params.horizon {
            a *= prior.rho;
            let b = a * a;
            leads.push((a, b, 1.0 - b));
        }
        Ok(Gpkf { fit, sensor, sampler: Sampler::new(params), prior, leads })
    }

    /// The fitted values.
    pub fn fit(&self) -> &GpFit {
        &self.fit
    }

    /// The sampler (horizon, `v_cap`, samples).
    pub fn sampler(&self) -> &Sampler {
        &self.sampler
    }

    /// Operating gates `N`.
    pub fn gates(&self) -> usize {
        self.prior.n
    }

    /// A filter at the first evaluated interval: `m = 0`, `P = C`.
    pub fn filter(&self) -> GpFilter {
        GpFilter { core: Core::new(&self.prior), intervals: 0 }
    }

    /// A filter from a saved state (checked: its lengths, finite values,
    /// variances `>= 0`).
    pub fn restore(&self, state: &FilterState) -> Result<GpFilter, StateError> {
        let n = self.prior.n;
        let tri = n * (n + 1) / 2;
        for (part, found, expected) in [("mean", state.mean.len(), n), ("covariance", state.covariance.len(), tri)] {
            if found != expected {
                return Err(StateError::Length { part, found, expected, gates: n });
            }
        }
        let mut filter = self.filter();
        filter.intervals = state.intervals;
        for (index, &value) in state.mean.iter().enumerate() {
            if !value.is_finite() {
                return Err(StateError::Value { part: "mean", index, value, variance: false });
            }
        }
        filter.core.m.copy_from_slice(&state.mean);
        let mut at = 0;
        for a in 0..n {
            for b in a..n {
                let value = state.covariance[at];
                let variance = a == b;
                if !value.is_finite() || (variance && value < 0.0) {
                    return Err(StateError::Value { part: "covariance", index: at, value, variance });
                }
                filter.core.p[a * n + b] = value;
                filter.core.p[b * n + a] = value;
                at += 1;
            }
        }
        Ok(filter)
    }

    /// Observes interval `t` after flying gate `a_t` (`row`: the interval's
    /// wind at every operating gate; only the gates the sensor observes are
    /// read, non-finite ones skipped): predicts unless it is the filter's
    /// first interval, updates gate by gate in ascending order, symmetrizes.
    pub fn observe(&self, filter: &mut GpFilter, a_t: usize, row: &[f64]) {
        self.observe_scored(filter, a_t, row, &mut 0.0);
    }

    /// [`Gpkf::observe`], adding each scalar update's log-likelihood term
    /// `-(ln(2 pi S) + v^2 / S) / 2` to `log_likelihood` in order.
    pub fn observe_scored(&self, filter: &mut GpFilter, a_t: usize, row: &[f64], log_likelihood: &mut f64) {
        let prior = &self.prior;
        let core = &mut filter.core;
        if filter.intervals > 0 {
            core.predict_mean(prior);
            core.predict_covariance(prior);
        }
        for (j, (&x, &m)) in row.iter().zip(&self.fit.climatology).enumerate() {
            if !self.sensor.observes(a_t, j) {
                continue;
            }
            let y = x - m;
            if y.is_finite() {
                let (s, v) = core.update(prior, j, y);
                *log_likelihood += likelihood_term(ln_2pi(s), s, v);
            }
        }
        core.symmetrize();
        filter.intervals += 1;
    }

    /// Mean and variance at lead `s` (1-based) and gate `i` from `filter`.
    #[inline]
    pub fn moments(&self, filter: &GpFilter, s: usize, i: usize) -> (f64, f64) {
        let (a, b, c) = self.leads[s - 1];
        let n = self.prior.n;
        let mean = self.fit.climatology[i] + a * filter.core.m[i];
        let variance = b * filter.core.p[i * n + i] + c * self.prior.c[i * n + i] + self.prior.r;
        (mean, variance)
    }
}

impl Model for Gpkf {
    type State = GpFilter;

    fn model(&self) -> ForecastModel {
        ForecastModel::Gpkf
    }

    fn sensor(&self) -> Sensor {
        self.sensor
    }

    fn leads(&self) -> usize {
        self.sampler.leads
    }

    fn start(&self, _gates: usize) -> GpFilter {
        self.filter()
    }

    fn observe(&self, state: &mut GpFilter, _t: usize, a_t: usize, row: &[f64]) {
        Gpkf::observe(self, state, a_t, row);
    }

    /// Every lead and gate's moments from the filter (the readings and
    /// `Sigma` are not used: the filter holds everything observed). The
    /// source's gate is the gate itself, its age 0: its mean draws on every
    /// observation.
    fn sources_into(
        &self,
        state: &GpFilter,
        _a_t: usize,
        _readings: &[f64],
        _sigma: Option<Sigma>,
        out: &mut Vec<Source>,
    ) {
        out.clear();
        for s in 1..=self.sampler.leads {
            out.extend((0..self.prior.n).map(|i| {
                let (mean, variance) = self.moments(state, s, i);
                Source { gate: i, age: 0, mean, variance }
            }));
        }
    }

    fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        self.sampler.forecast_cells(sources, cells, cache)
    }
}

#[cfg(test)]
mod tests;
