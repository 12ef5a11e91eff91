//! The GP-KF's fit (METHOD.md 13.2): the climatology `M`, the variance `q`,
//! then the grid point (kernel, `l_h`, `l_t`, `r`) whose filter gives the
//! fitting data, as the profiler sees it, the largest log-likelihood.
//!
//! **Every gate observed: the filter in `C`'s eigenbasis.** With all `N`
//! gates observed and independent noise `r I`, the filter keeps `P` a
//! function of `C`: `P = C` at the start, the predict step `rho^2 P + (1 -
//! rho^2) C` and the interval's updates `(P^-1 + I / r)^-1` both preserve
//! it. In the eigenbasis `C = U diag(lambda) U^T` the filter decouples into
//! `N` scalar filters, one per mode `z = U^T y`: `p <- rho^2 p + (1 -
//! rho^2) lambda`, `S = p + r`, `m <- m + p / S (z - m)`, `p <- p - p^2 /
//! S`, and the chain rule makes the sum of METHOD.md's sequential terms
//! `-(ln(2 pi S) + v^2 / S) / 2` over an interval's gates equal to the sum
//! of the modes' (the log-density of the interval's `y` given the past;
//! `U` is orthogonal). So a grid point costs `O(N)` per interval instead of
//! `O(N^3)`, and `U^T y` is computed once per kernel and `l_h` (16 of
//! them) with `nalgebra`'s symmetric eigensolver. The two sums agree to
//! rounding: the test `eigenbasis_likelihood_is_the_sequential_filter_s`
//! holds them within 1e-11 relative, far inside the grid search's tie
//! tolerance of 1e-9.
//!
//! **A value missing: the sequential filter.** A skipped gate breaks the
//! decoupling, so fitting data with a non-finite value (records are filled
//! before they are evaluated, so only a caller's own data) runs METHOD.md's
//! sequential filter as written. Its covariance evolves the same way
//! whatever the wind, and in floating point usually lands on a fixed point
//! (`P` after an interval's updates equal, bit for bit, to `P` before
//! them) after some tens of intervals: from then on, while every gate is
//! finite, the interval's gains, `S` and `ln(2 pi S)` are kept and only the
//! mean is updated. That is exact (the kept values are the ones the full
//! recursion would compute again: `fast_likelihood_is_the_filter_s_bit_for_bit`).

use super::{likelihood_term, ln_2pi, Core, GpFit, Kernel, Prior};
use crate::config::{limits, within, ConfigError};
use crate::forecast::FitError;
use crate::record::Wind;
use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// The hyperparameter grid of the GP-KF's fit, visited in this order:
/// kernel, then `l_h`, `l_t`, `r`, each as listed. [`GpGrid::default`] is
/// METHOD.md 13.2's (768 points).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpGrid {
    /// Kernels.
    pub kernels: Vec<Kernel>,
    /// `l_h / dh`, with `dh` the median spacing of the operating gates.
    pub length_height_factors: Vec<f64>,
    /// `l_t` (intervals).
    pub length_time: Vec<f64>,
    /// `sqrt(r)` (m/s); `r = s * s`.
    pub noise_std: Vec<f64>,
}

impl Default for GpGrid {
    fn default() -> Self {
        GpGrid {
            kernels: vec![Kernel::Exponential, Kernel::SquaredExponential],
            length_height_factors: vec![0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0],
            length_time: vec![1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0],
            noise_std: vec![0.02, 0.05, 0.1, 0.2, 0.5, 1.0],
        }
    }
}

impl GpGrid {
    /// Points of the grid.
    pub fn points(&self) -> usize {
        self.kernels.len() * self.length_height_factors.len() * self.length_time.len() * self.noise_std.len()
    }

    /// Checks the grid's size ([`limits::MAX_GP_GRID_POINTS`], every axis
    /// non-empty) and that each of its values, with the gate spacing
    /// `dh`, lies within the limits of the fitted value it gives.
    pub fn validate(&self, dh: f64) -> Result<(), ConfigError> {
        use limits::*;
        let points = self.points();
        if !(1..=MAX_GP_GRID_POINTS).contains(&points) {
            return Err(ConfigError::Count { name: "gp grid points", value: points, max: MAX_GP_GRID_POINTS });
        }
        for &f in &self.length_height_factors {
            within("gp_length_height", f * dh, GP_LENGTH_HEIGHT_M.0, false, GP_LENGTH_HEIGHT_M.1)?;
        }
        for &l in &self.length_time {
            within("gp_length_time", l, GP_LENGTH_TIME.0, false, GP_LENGTH_TIME.1)?;
        }
        for &s in &self.noise_std {
            within("gp_noise", s * s, GP_NOISE.0, false, GP_NOISE.1)?;
        }
        Ok(())
    }
}

/// The GP-KF's fit with what a report says about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GpFitReport {
    /// The fitted values.
    pub fit: GpFit,
    /// Heights of the operating gates (m), one per climatology value.
    pub heights_m: Vec<f64>,
    /// Median spacing `dh` of the operating gates (m): `l_h = f dh`.
    pub spacing_m: f64,
    /// Intervals of the fitting data.
    pub intervals: usize,
    /// Log-likelihood of the fitting data at the chosen point.
    pub log_likelihood: f64,
    /// Grid points visited.
    pub points: usize,
    /// The fitted values on the grid's edge (its smallest or largest value
    /// on that axis): `gp_length_height`, `gp_length_time`, `gp_noise`.
    pub at_grid_edge: Vec<String>,
}

/// The median of the spacings of `heights` (the mean of the two middle
/// spacings when their number is even).
pub(crate) fn median_spacing(heights: &[f64]) -> f64 {
    let mut d: Vec<f64> = heights.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    match d.len() {
        0 => 0.0,
        n if n % 2 == 1 => d[n / 2],
        n => (d[n / 2 - 1] + d[n / 2]) / 2.0,
    }
}

/// The residuals `y = X - M` of the fitting data, row by row, and which
/// rows are complete.
pub(super) struct Residuals {
    y: Vec<f64>,
    full: Vec<bool>,
    n: usize,
}

impl Residuals {
    /// The residuals of `wind` from `climatology`.
    pub(super) fn new(wind: &Wind, climatology: &[f64]) -> Residuals {
        let n = wind.n;
        let y: Vec<f64> = wind.x.iter().enumerate().map(|(at, &x)| x - climatology[at % n]).collect();
        let full = y.chunks_exact(n).map(|row| row.iter().all(|e| e.is_finite())).collect();
        Residuals { y, full, n }
    }

    /// The finite residuals.
    fn finite(&self) -> impl Iterator<Item = f64> + '_ {
        self.y.iter().copied().filter(|e| e.is_finite())
    }
}

/// Fits the GP-KF (METHOD.md 13.2) to `wind`, the fitting data on the
/// operating gates at `heights` (m): `M_i` the mean of gate `i`'s finite
/// values, `q` the variance of every finite residual, then the point of
/// `grid` of the largest log-likelihood (a point replaces the incumbent
/// only if it exceeds it by more than `1e-9 |incumbent|`). The gates, the
/// grid and the work are checked against [`limits`] before the search runs.
pub fn fit_gpkf(wind: &Wind, heights: &[f64], grid: &GpGrid) -> Result<GpFitReport, FitError> {
    const MODEL: &str = "gpkf";
    let n = wind.n;
    let k = wind.intervals();
    assert_eq!(heights.len(), n, "one height per operating gate");
    if n > limits::MAX_GP_GATES {
        return Err(ConfigError::Work {
            what: "operating gates of the gpkf forecast",
            value: n,
            limit: limits::MAX_GP_GATES,
        }
        .into());
    }
    if n < 2 {
        return Err(FitError::TooFewGates { model: MODEL, found: n });
    }
    let dh = median_spacing(heights);
    grid.validate(dh)?;
    let work = (grid.points() as u64).saturating_mul(k as u64).saturating_mul((n as u64).saturating_pow(3));
    if work > limits::MAX_GP_FIT_WORK {
        return Err(ConfigError::Work {
            what: "the gpkf grid search's work (grid points x intervals x operating gates^3)",
            value: usize::try_from(work).unwrap_or(usize::MAX),
            limit: usize::try_from(limits::MAX_GP_FIT_WORK).unwrap_or(usize::MAX),
        }
        .into());
    }
    let mut climatology = Vec::with_capacity(n);
    for (i, &h) in heights.iter().enumerate() {
        let (sum, count) =
            (0..k).map(|t| wind.at(t, i)).filter(|x| x.is_finite()).fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
        if count == 0 {
            return Err(FitError::GateWithoutValues { model: MODEL, gate: i, height_m: h, intervals: k });
        }
        climatology.push(sum / count as f64);
    }
    let data = Residuals::new(wind, &climatology);
    // Each gate's residuals sum to zero, so `q` needs more values than the
    // climatology uses up: one more than the gates.
    let found = data.finite().count();
    if found <= n {
        return Err(FitError::TooFewValues {
            model: MODEL,
            what: "the variance q of the residuals (one more than the operating gates)",
            found,
            needed: n + 1,
            intervals: k,
            gates: n,
        });
    }
    let count = found as f64;
    let mean = data.finite().sum::<f64>() / count;
    let q = data.finite().map(|e| (e - mean) * (e - mean)).sum::<f64>() / count;
    within("gp_variance", q, 0.0, false, limits::MAX_GP_VARIANCE)?;

    let complete = data.full.iter().all(|&f| f);
    let mut work = Work::new(n);
    let mut modes = Modes::new(n, k);
    // The incumbent: log-likelihood, kernel, l_h / dh, l_t, sqrt(r).
    let mut best: Option<(f64, Kernel, f64, f64, f64)> = None;
    for &kernel in &grid.kernels {
        for &f in &grid.length_height_factors {
            let mut prior = Prior::new(heights, kernel, q, f * dh, 1.0, 0.0);
            if complete {
                modes.project(&prior, &data);
            }
            for &l_t in &grid.length_time {
                prior.set_time(l_t);
                for &s in &grid.noise_std {
                    prior.set_noise(s * s);
                    let ll = if complete { modes.log_likelihood(&prior) } else { work.log_likelihood(&prior, &data) };
                    let better = match best {
                        None => true,
                        Some((inc, ..)) => ll > inc + 1e-9 * inc.abs(),
                    };
                    if better {
                        best = Some((ll, kernel, f, l_t, s));
                    }
                }
            }
        }
    }
    let (log_likelihood, kernel, f, l_t, s) = best.expect("a validated grid has a point");
    let (l_h, r) = (f * dh, s * s);
    let on_edge = |axis: &[f64], v: f64| {
        v == axis.iter().copied().fold(f64::INFINITY, f64::min)
            || v == axis.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    };
    let at_grid_edge = [
        ("gp_length_height", on_edge(&grid.length_height_factors, f)),
        ("gp_length_time", on_edge(&grid.length_time, l_t)),
        ("gp_noise", on_edge(&grid.noise_std, s)),
    ]
    .into_iter()
    .filter(|&(_, edge)| edge)
    .map(|(name, _)| name.to_string())
    .collect();
    let fit = GpFit {
        climatology,
        gp_variance: q,
        gp_kernel: kernel,
        gp_length_height: l_h,
        gp_length_time: l_t,
        gp_noise: r,
    };
    Ok(GpFitReport {
        fit,
        heights_m: heights.to_vec(),
        spacing_m: dh,
        intervals: k,
        log_likelihood,
        points: grid.points(),
        at_grid_edge,
    })
}

/// The buffers of the likelihood, allocated once per fit.
pub(super) struct Work {
    core: Core,
    /// `P` after the last interval's updates.
    before: Vec<f64>,
    /// Per gate, the kept gain `g` (row-major), `S` and `ln(2 pi S)`.
    gains: Vec<f64>,
    s: Vec<f64>,
    ln_s: Vec<f64>,
    /// Intervals computed from the kept gains (for the tests).
    pub(super) fast_intervals: usize,
}

impl Work {
    pub(super) fn new(n: usize) -> Work {
        let prior = Prior { n, c: vec![0.0; n * n], q: vec![0.0; n * n], rho: 0.0, rho2: 0.0, r: 0.0 };
        Work {
            core: Core::new(&prior),
            before: vec![0.0; n * n],
            gains: vec![0.0; n * n],
            s: vec![0.0; n],
            ln_s: vec![0.0; n],
            fast_intervals: 0,
        }
    }

    /// The log-likelihood of `data` under `prior`: METHOD.md 13.2's filter
    /// with every gate observed (non-finite residuals skipped), from `m =
    /// 0`, `P = C`, summing `-(ln(2 pi S) + v^2 / S) / 2` over every scalar
    /// update in order; bit for bit what [`super::Gpkf::observe_scored`]
    /// sums with a profiler.
    pub(super) fn log_likelihood(&mut self, prior: &Prior, data: &Residuals) -> f64 {
        let n = data.n;
        self.core.reset(prior);
        let mut ll = 0.0;
        let mut fixed = false;
        for (t, row) in data.y.chunks_exact(n).enumerate() {
            let full = data.full[t];
            if t > 0 {
                self.core.predict_mean(prior);
            }
            if fixed && full {
                // `P` is at its fixed point: the kept gains are this interval's.
                self.fast_intervals += 1;
                let m = &mut self.core.m;
                for (j, (&y, g)) in row.iter().zip(self.gains.chunks_exact(n)).enumerate() {
                    let v = y - m[j];
                    ll += likelihood_term(self.ln_s[j], self.s[j], v);
                    for (m, &g) in m.iter_mut().zip(g) {
                        *m += g * v;
                    }
                }
                continue;
            }
            self.before.copy_from_slice(&self.core.p);
            if t > 0 {
                self.core.predict_covariance(prior);
            }
            for (j, &y) in row.iter().enumerate() {
                if !y.is_finite() {
                    continue;
                }
                let (s, v) = self.core.update(prior, j, y);
                let ln_s = ln_2pi(s);
                ll += likelihood_term(ln_s, s, v);
                if full {
                    self.gains[j * n..(j + 1) * n].copy_from_slice(&self.core.g);
                    self.s[j] = s;
                    self.ln_s[j] = ln_s;
                }
            }
            self.core.symmetrize();
            // The fixed point needs a predicted interval: the first is not.
            fixed = full && t > 0 && self.before.iter().zip(&self.core.p).all(|(a, b)| a.to_bits() == b.to_bits());
        }
        ll
    }
}

/// The modes of a fully observed fitting data set in the eigenbasis of
/// one `C` (see the module's documentation), with the scalar filters'
/// buffers.
pub(super) struct Modes {
    n: usize,
    /// `C`'s eigenvalues, clamped at 0 (rounding may leave a
    /// near-singular `C`'s smallest ones just below).
    lambda: Vec<f64>,
    /// `z_t = U^T y_t`, row by row.
    z: Vec<f64>,
    /// Per mode: the mean, the variance, the last `S` and its `ln(2 pi S)`
    /// (the scalar recursions settle within tens of intervals, so the
    /// logarithm is mostly kept).
    m: Vec<f64>,
    p: Vec<f64>,
    s: Vec<f64>,
    ln_s: Vec<f64>,
}

impl Modes {
    pub(super) fn new(n: usize, intervals: usize) -> Modes {
        Modes {
            n,
            lambda: vec![0.0; n],
            z: vec![0.0; n * intervals],
            m: vec![0.0; n],
            p: vec![0.0; n],
            s: vec![0.0; n],
            ln_s: vec![0.0; n],
        }
    }

    /// Diagonalizes `prior`'s `C` and projects `data` (complete) onto its
    /// eigenvectors.
    pub(super) fn project(&mut self, prior: &Prior, data: &Residuals) {
        let n = self.n;
        let eigen = SymmetricEigen::new(DMatrix::from_row_slice(n, n, &prior.c));
        for (l, &e) in self.lambda.iter_mut().zip(eigen.eigenvalues.iter()) {
            *l = e.max(0.0);
        }
        let u = &eigen.eigenvectors;
        for (z, y) in self.z.chunks_exact_mut(n).zip(data.y.chunks_exact(n)) {
            for (k, z) in z.iter_mut().enumerate() {
                *z = u.column(k).iter().zip(y).map(|(u, y)| u * y).sum();
            }
        }
    }

    /// The log-likelihood under `prior` (whose `C` was projected last).
    pub(super) fn log_likelihood(&mut self, prior: &Prior) -> f64 {
        let n = self.n;
        self.m.fill(0.0);
        self.p.copy_from_slice(&self.lambda);
        self.s.fill(f64::NAN);
        let w = 1.0 - prior.rho2;
        let mut ll = 0.0;
        for (t, z) in self.z.chunks_exact(n).enumerate() {
            if t > 0 {
                for ((m, p), &l) in self.m.iter_mut().zip(&mut self.p).zip(&self.lambda) {
                    *m *= prior.rho;
                    *p = prior.rho2 * *p + w * l;
                }
            }
            let modes = z.iter().zip(&mut self.m).zip(&mut self.p).zip(self.s.iter_mut().zip(&mut self.ln_s));
            for (((&z, m), p), (s_kept, ln_s)) in modes {
                let s = *p + prior.r;
                if s.to_bits() != s_kept.to_bits() {
                    *s_kept = s;
                    *ln_s = ln_2pi(s);
                }
                let v = z - *m;
                ll += likelihood_term(*ln_s, s, v);
                let g = *p / s;
                *m += g * v;
                *p -= g * *p;
            }
        }
        ll
    }
}
