//! The shear forecast (METHOD.md 13.1): the nearest observed reading
//! extrapolated to the candidate gate by a power law, the wind-energy
//! industry's standard for a single hub sensor.
//!
//! - Exponent `beta = sum(w y) / sum(w^2)` (least squares through the
//!   origin) over every `(k, i)`, `i <= N-2`, of the fitting data with both
//!   speeds finite and `>= 0.5` m/s: `y = ln(X_k(h_{i+1}) / X_k(h_i))`, `w =
//!   ln(h_{i+1} / h_i)`; `1/7` without such a pair.
//! - Mean `mu = X_t(h') * (h / h')^beta` (`h'` as in section 4), evaluated
//!   as `(h / h')`, then `^beta`, then the product: `h' = h` gives `X_t(h)`
//!   exactly, so with a profiler shear is persistence bit for bit.
//! - Variance `d Sigma_b d^T`, with `Sigma_b` section 4's second moment of
//!   the shear residual `X_k(h_{i+1}) - X_k(h_i) (h_{i+1} / h_i)^beta` in
//!   place of `D_h` ([`shear_sums`]; 11.2's running sums under online
//!   Sigma, with the training part's `beta`).

use super::{Cells, Model, SampleCache, Sampler, Sigma, SigmaSums, Source};
use crate::config::{check_sigma, limits, within, ConfigError, Params};
use crate::forecast::{FitError, Forecast, ForecastModel};
use crate::record::Wind;
use crate::sensor::Sensor;
use serde::{Deserialize, Serialize};

/// The exponent without a usable pair of speeds: the 1/7 power law.
pub const DEFAULT_EXPONENT: f64 = 1.0 / 7.0;

/// Smallest speed (m/s) of a pair that enters the exponent's fit: the
/// logarithm of a ratio of near-calm speeds is noise.
pub const MIN_FIT_SPEED_M_S: f64 = 0.5;

/// The shear forecast's fitted values (METHOD.md 13.1), shared by every
/// run: what `awe fit` prints and the FMU takes as parameters (named as
/// here; `sigma_*` are the FMU's `Sigma` parameters, set to `Sigma_b`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShearFit {
    /// Exponent `beta`.
    pub shear_exponent: f64,
    /// `Sigma_b`'s `E[D_h^2]` of the shear residual (m^2/s^2 per gate^2).
    pub sigma_hh: f64,
    /// `Sigma_b`'s `E[D_h D_t]`.
    pub sigma_ht: f64,
    /// `Sigma_b`'s `E[D_t^2]` (section 4's).
    pub sigma_tt: f64,
}

/// The shear fit with what a report says about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShearFitReport {
    /// The fitted values.
    pub fit: ShearFit,
    /// Pairs of speeds the exponent was fitted on (0: the default 1/7).
    pub pairs: usize,
    /// Intervals of the fitting data.
    pub intervals: usize,
}

impl ShearFit {
    /// `Sigma_b`.
    pub fn sigma(&self) -> Sigma {
        Sigma { hh: self.sigma_hh, ht: self.sigma_ht, tt: self.sigma_tt }
    }

    /// Checks the exponent against [`limits::SHEAR_EXPONENT`] and `Sigma_b`
    /// as section 4's `Sigma` is checked ([`check_sigma`]).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let (lo, hi) = limits::SHEAR_EXPONENT;
        within("shear_exponent", self.shear_exponent, lo, false, hi)?;
        check_sigma(self.sigma_hh, self.sigma_ht, self.sigma_tt)
    }
}

/// Refuses operating gates below [`limits::MIN_SHEAR_HEIGHT_M`] (the
/// lowest one is checked: heights increase).
fn check_heights(heights: &[f64]) -> Result<(), ConfigError> {
    match heights.first() {
        Some(&h) if h.is_nan() || h < limits::MIN_SHEAR_HEIGHT_M => Err(ConfigError::Invalid {
            name: "h_min",
            value: h,
            reason: "the shear forecast needs every operating gate at or above 1 m (a power law in height has no value at the ground)",
        }),
        _ => Ok(()),
    }
}

/// The exponent `beta` over `wind` (the fitting data) on the gates at
/// `heights`, with the number of pairs it was fitted on.
pub fn shear_exponent(wind: &Wind, heights: &[f64]) -> (f64, usize) {
    let (mut wy, mut ww, mut pairs) = (0.0, 0.0, 0usize);
    let logs: Vec<f64> = heights.windows(2).map(|h| libm::log(h[1] / h[0])).collect();
    for k in 0..wind.intervals() {
        for (i, &w) in logs.iter().enumerate() {
            let (lo, hi) = (wind.at(k, i), wind.at(k, i + 1));
            if lo.is_finite() && hi.is_finite() && lo >= MIN_FIT_SPEED_M_S && hi >= MIN_FIT_SPEED_M_S {
                let y = libm::log(hi / lo);
                wy += w * y;
                ww += w * w;
                pairs += 1;
            }
        }
    }
    if pairs == 0 {
        (DEFAULT_EXPONENT, 0)
    } else {
        (wy / ww, pairs)
    }
}

/// `(h_{i+1} / h_i)^beta` for `i = 0..N-2`.
fn step_factors(heights: &[f64], beta: f64) -> Vec<f64> {
    heights.windows(2).map(|h| libm::pow(h[1] / h[0], beta)).collect()
}

/// Section 4's running sums with `D_h` the shear residual `X_k(h_{i+1}) -
/// X_k(h_i) * (h_{i+1} / h_i)^beta` ([`SigmaSums`]: `total()` is `Sigma_b`
/// over `wind`, `at_epoch(k)` 11.2's online `Sigma_b`).
pub fn shear_sums(wind: &Wind, heights: &[f64], beta: f64) -> SigmaSums {
    let up = step_factors(heights, beta);
    SigmaSums::of_height_differences(wind, |k, i| wind.at(k, i + 1) - wind.at(k, i) * up[i])
}

/// Fits the shear forecast (METHOD.md 13.1) to `wind`, the fitting data on
/// the operating gates at `heights` (m): `beta`, then `Sigma_b` with it.
/// Never short of values (no pair: `beta = 1/7`; no finite difference:
/// `Sigma_b = 0`, as section 4's `Sigma`), but refused for gates below
/// [`limits::MIN_SHEAR_HEIGHT_M`] or a fit outside the limits.
pub fn fit_shear(wind: &Wind, heights: &[f64]) -> Result<ShearFitReport, FitError> {
    assert_eq!(heights.len(), wind.n, "one height per operating gate");
    check_heights(heights)?;
    let (beta, pairs) = shear_exponent(wind, heights);
    let sigma = shear_sums(wind, heights, beta).total();
    let fit = ShearFit { shear_exponent: beta, sigma_hh: sigma.hh, sigma_ht: sigma.ht, sigma_tt: sigma.tt };
    fit.validate()?;
    Ok(ShearFitReport { fit, pairs, intervals: wind.intervals() })
}

/// The shear forecaster of one sensor configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Shear {
    fit: ShearFit,
    /// Sensor configuration.
    pub sensor: Sensor,
    sampler: Sampler,
    /// Gates `N`.
    n: usize,
    /// `(h_i / h_j)^beta` at `i * N + j`.
    factor: Vec<f64>,
}

impl Shear {
    /// The forecaster of `fit` on the operating gates at `heights` (m):
    /// checks `fit` and the heights against the limits.
    pub fn new(params: &Params, heights: &[f64], fit: ShearFit, sensor: Sensor) -> Result<Shear, ConfigError> {
        fit.validate()?;
        check_heights(heights)?;
        let n = heights.len();
        let mut factor = Vec::with_capacity(n * n);
        for &h in heights {
            factor.extend(heights.iter().map(|&h_obs| libm::pow(h / h_obs, fit.shear_exponent)));
        }
        Ok(Shear { fit, sensor, sampler: Sampler::new(params), n, factor })
    }

    /// The fitted values.
    pub fn fit(&self) -> &ShearFit {
        &self.fit
    }

    /// The sampler (horizon, `v_cap`, samples).
    pub fn sampler(&self) -> &Sampler {
        &self.sampler
    }

    /// The source of lead `s` (1-based), gate `i` after flying `a_t` with
    /// `readings`, with `Sigma_b` = `sigma`.
    #[inline]
    pub fn source(&self, a_t: usize, readings: &[f64], sigma: Sigma, s: usize, i: usize) -> Source {
        let j = self.sensor.nearest_observed(a_t, i);
        Source {
            gate: j,
            age: 0,
            mean: readings[j] * self.factor[i * self.n + j],
            variance: sigma.quadratic(i as f64 - j as f64, s as f64),
        }
    }
}

impl Model for Shear {
    type State = ();

    fn model(&self) -> ForecastModel {
        ForecastModel::Shear
    }

    fn sensor(&self) -> Sensor {
        self.sensor
    }

    fn leads(&self) -> usize {
        self.sampler.leads
    }

    fn start(&self, _gates: usize) {}

    fn observe(&self, _state: &mut (), _t: usize, _a_t: usize, _row: &[f64]) {}

    /// Section 4's sources with the extrapolated mean and `Sigma_b` (or
    /// `sigma`, 11.2's online `Sigma_b` at this epoch).
    fn sources_into(&self, _state: &(), a_t: usize, readings: &[f64], sigma: Option<Sigma>, out: &mut Vec<Source>) {
        let sigma = sigma.unwrap_or(self.fit.sigma());
        out.clear();
        for s in 1..=self.sampler.leads {
            out.extend((0..self.n).map(|i| self.source(a_t, readings, sigma, s, i)));
        }
    }

    fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        self.sampler.forecast_cells(sources, cells, cache)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_by_hand() {
        // Heights 100, 200, 400: w = ln 2 for both steps. One interval with
        // speeds 4, 5, 8: y = ln(5/4), ln(8/5). beta = (ln2 ln1.25 + ln2 ln1.6) / (2 ln2^2) = ln 2 / (2 ln 2) = 0.5.
        let w = Wind::from_rows(&[vec![4.0, 5.0, 8.0]]);
        let (beta, pairs) = shear_exponent(&w, &[100.0, 200.0, 400.0]);
        assert_eq!(pairs, 2);
        assert!((beta - 0.5).abs() < 1e-15, "{beta}");
        // Pairs with a speed below 0.5 m/s or not finite are left out:
        // only (5, 8) remains, y = ln 1.6, beta = ln 1.6 / ln 2.
        let w = Wind::from_rows(&[vec![0.4, 5.0, 8.0], vec![f64::NAN, 1.0, 2.0]]);
        let (beta, pairs) = shear_exponent(&w, &[100.0, 200.0, 400.0]);
        assert_eq!(pairs, 2, "(5, 8) and (1, 2)");
        let want = (std::f64::consts::LN_2 * 1.6f64.ln() + std::f64::consts::LN_2 * std::f64::consts::LN_2)
            / (2.0 * std::f64::consts::LN_2 * std::f64::consts::LN_2);
        assert!((beta - want).abs() < 1e-15);
        // No usable pair: the 1/7 law.
        let w = Wind::from_rows(&[vec![0.1, 0.2, f64::NAN]]);
        assert_eq!(shear_exponent(&w, &[100.0, 200.0, 400.0]), (1.0 / 7.0, 0));
    }

    #[test]
    fn sigma_b_by_hand_and_zero_exponent_is_section_4() {
        // Gates 100, 400 (ratio 4), beta = 0.5: factor 2. Rows [1, 3], [2, 5].
        // One (k, i): residual D_h = 3 - 1 * 2 = 1, D_t = 2 - 1 = 1.
        let w = Wind::from_rows(&[vec![1.0, 3.0], vec![2.0, 5.0]]);
        let s = shear_sums(&w, &[100.0, 400.0], 0.5).total();
        assert_eq!(s, Sigma { hh: 1.0, ht: 1.0, tt: 1.0 });
        // beta = 0: the residual is section 4's D_h, bit for bit.
        let w = Wind::from_rows(&[vec![1.1, 2.3, 4.7], vec![2.9, 2.2, 2.1], vec![0.3, 1.7, f64::NAN]]);
        let heights = [150.0, 200.0, 250.0];
        assert_eq!(shear_sums(&w, &heights, 0.0), SigmaSums::new(&w));
    }

    #[test]
    fn mean_is_extrapolated_from_the_nearest_observed_gate() {
        let params = Params { horizon: 2, samples: 7, ..Params::default() };
        let heights = [100.0, 200.0, 400.0];
        let fit = ShearFit { shear_exponent: 0.5, sigma_hh: 0.5, sigma_ht: 0.1, sigma_tt: 1.0 };
        let readings = [4.0, 5.0, 8.0];
        let single = Shear::new(&params, &heights, fit, Sensor::Single).unwrap();
        let mut out = Vec::new();
        single.sources_into(&(), 1, &readings, None, &mut out);
        // Flown at 200 m (5 m/s): 100 m gets 5 (1/2)^0.5, 400 m gets 5 2^0.5.
        let want = [5.0 * 0.5f64.sqrt(), 5.0, 5.0 * 2f64.sqrt()];
        for (i, w) in want.iter().enumerate() {
            assert!((out[i].mean - w).abs() < 1e-14, "{i}: {} vs {w}", out[i].mean);
            // lead 2, d = (i - 1, 2)
            let dh = i as f64 - 1.0;
            let v = 0.5 * dh * dh + 2.0 * 0.1 * dh * 2.0 + 4.0;
            assert!((out[3 + i].variance - v).abs() < 1e-14);
        }
        // The multiple sensor observes gates 0 and 1 after flying 1.
        let multiple = Shear::new(&params, &heights, fit, Sensor::Multiple).unwrap();
        multiple.sources_into(&(), 1, &readings, None, &mut out);
        assert_eq!([out[0].mean, out[1].mean], [4.0, 5.0]);
        assert!((out[2].mean - 5.0 * 2f64.sqrt()).abs() < 1e-14);
        // The online Sigma_b replaces the fitted one.
        let online = Sigma { hh: 0.0, ht: 0.0, tt: 2.0 };
        multiple.sources_into(&(), 1, &readings, Some(online), &mut out);
        assert_eq!(out[2].variance, 2.0);
    }

    #[test]
    fn bad_values_and_low_gates_are_refused() {
        let params = Params::default();
        let ok = ShearFit { shear_exponent: 0.2, sigma_hh: 0.5, sigma_ht: 0.1, sigma_tt: 1.0 };
        let cases = [
            (ShearFit { shear_exponent: 2.5, ..ok }, "parameter `shear_exponent` = 2.5 must lie within [-2, 2]"),
            (ShearFit { shear_exponent: f64::NAN, ..ok }, "`shear_exponent` = NaN"),
            (ShearFit { sigma_hh: -1.0, ..ok }, "`sigma_hh` = -1"),
            (ShearFit { sigma_ht: 5.0, ..ok }, "positive semidefinite"),
        ];
        for (fit, want) in cases {
            let e = Shear::new(&params, &[150.0, 200.0], fit, Sensor::Single).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
        }
        let e = Shear::new(&params, &[0.0, 50.0], ok, Sensor::Single).unwrap_err().to_string();
        assert!(e.contains("`h_min` = 0") && e.contains("at or above 1 m"), "{e}");
        let w = Wind::from_rows(&[vec![1.0, 2.0]]);
        assert!(matches!(
            fit_shear(&w, &[0.5, 50.0]),
            Err(FitError::Config(ConfigError::Invalid { name: "h_min", .. }))
        ));
    }
}
