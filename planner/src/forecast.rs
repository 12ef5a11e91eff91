//! The persistence forecast with its Gaussian uncertainty model
//! (METHOD.md section 4, paper eqs. 1-2): the mean is the nearest observed
//! reading, the variance grows with the distance in gates and in intervals
//! through the second-moment matrix `Sigma` of the record's finite differences.

use crate::config::Params;
use crate::record::Wind;
use crate::sensor::Sensor;
use crate::truncnorm::{midpoints, TruncNormal};
use serde::{Deserialize, Serialize};

/// Second moments of the height and time differences of the wind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sigma {
    /// `E[D_h^2]` (m^2/s^2 per gate^2).
    pub hh: f64,
    /// `E[D_h D_t]`.
    pub ht: f64,
    /// `E[D_t^2]` (m^2/s^2 per interval^2).
    pub tt: f64,
}

impl Sigma {
    /// Estimates `Sigma` from every `(k, i)` with `k <= K-2`, `i <= N-2` whose
    /// three values are finite (zero mean assumed: nothing is subtracted).
    pub fn estimate(wind: &Wind) -> Sigma {
        let (mut hh, mut ht, mut tt, mut m) = (0.0, 0.0, 0.0, 0usize);
        let k_count = wind.intervals();
        for k in 0..k_count.saturating_sub(1) {
            for i in 0..wind.n.saturating_sub(1) {
                let x = wind.at(k, i);
                let dh = wind.at(k, i + 1) - x;
                let dt = wind.at(k + 1, i) - x;
                if dh.is_finite() && dt.is_finite() {
                    hh += dh * dh;
                    ht += dh * dt;
                    tt += dt * dt;
                    m += 1;
                }
            }
        }
        if m == 0 {
            return Sigma { hh: 0.0, ht: 0.0, tt: 0.0 };
        }
        let m = m as f64;
        Sigma { hh: hh / m, ht: ht / m, tt: tt / m }
    }

    /// Variance `d Sigma d^T` for a distance of `dh` gates and `dt` intervals.
    #[inline]
    pub fn variance(&self, dh: f64, dt: f64) -> f64 {
        (self.hh * dh * dh + 2.0 * self.ht * dh * dt + self.tt * dt * dt).max(0.0)
    }
}

/// Forecast samples for leads `s = 1..T` at every operating gate.
#[derive(Debug, Clone, PartialEq)]
pub struct Forecast {
    /// Horizon `T`.
    pub leads: usize,
    /// Number of operating gates `N`.
    pub gates: usize,
    /// Samples per forecast `n`.
    pub n: usize,
    mean: Vec<f64>,
    std: Vec<f64>,
    samples: Vec<f64>,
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
    probs: Vec<f64>,
}

impl Persistence {
    /// The forecaster for a sensor configuration.
    pub fn new(params: &Params, sigma: Sigma, sensor: Sensor) -> Persistence {
        Persistence { sigma, sensor, leads: params.horizon, v_cap: params.v_cap, probs: midpoints(params.samples) }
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
        let gates = readings.len();
        let n = self.probs.len();
        let mut f = Forecast {
            leads: self.leads,
            gates,
            n,
            mean: Vec::with_capacity(self.leads * gates),
            std: Vec::with_capacity(self.leads * gates),
            samples: vec![0.0; self.leads * gates * n],
        };
        for s in 1..=self.leads {
            for i in 0..gates {
                let (mu, sd) = self.moments(a_t, readings, s, i);
                let at = ((s - 1) * gates + i) * n;
                TruncNormal { mu, sigma: sd, lo: 0.0, hi: self.v_cap }
                    .quantiles_into(&self.probs, &mut f.samples[at..at + n]);
                f.mean.push(mu);
                f.std.push(sd);
            }
        }
        f
    }
}

impl Forecast {
    /// Samples (ascending) at lead `s` (1-based) and gate `i`.
    #[inline]
    pub fn samples(&self, s: usize, i: usize) -> &[f64] {
        let at = ((s - 1) * self.gates + i) * self.n;
        &self.samples[at..at + self.n]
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
mod tests {
    use super::*;

    #[test]
    fn sigma_by_hand() {
        // X = [[1, 2], [4, 8]]: one (k, i) pair: D_h = 1, D_t = 3.
        let w = Wind::from_rows(&[vec![1.0, 2.0], vec![4.0, 8.0]]);
        assert_eq!(Sigma::estimate(&w), Sigma { hh: 1.0, ht: 3.0, tt: 9.0 });
        // Three rows, three gates: pairs (k,i) in {0,1}x{0,1}.
        let w = Wind::from_rows(&[vec![1.0, 2.0, 4.0], vec![2.0, 2.0, 2.0], vec![0.0, 1.0, f64::NAN]]);
        // (0,0): dh=1 dt=1; (0,1): dh=2 dt=0; (1,0): dh=0 dt=-2; (1,1): dh=0 dt=-1
        let s = Sigma::estimate(&w);
        assert!((s.hh - 5.0 / 4.0).abs() < 1e-15);
        assert!((s.ht - 1.0 / 4.0).abs() < 1e-15);
        assert!((s.tt - 6.0 / 4.0).abs() < 1e-15);
        assert_eq!(s.variance(1.0, 2.0), 1.25 + 2.0 * 0.25 * 2.0 + 1.5 * 4.0);
    }

    #[test]
    fn persistence_means_follow_the_sensor() {
        let params = Params { horizon: 2, samples: 5, ..Params::default() };
        let sigma = Sigma { hh: 0.5, ht: 0.1, tt: 1.0 };
        let readings = [3.0, 4.0, 5.0, 6.0];
        for (sensor, want) in [
            (Sensor::Single, [5.0, 5.0, 5.0, 5.0]),
            (Sensor::Multiple, [3.0, 4.0, 5.0, 5.0]),
            (Sensor::Remote, [3.0, 4.0, 5.0, 6.0]),
        ] {
            let f = Persistence::new(&params, sigma, sensor).forecast(2, &readings);
            for (i, &w) in want.iter().enumerate() {
                assert_eq!(f.mean(1, i), w);
                let j = sensor.nearest_observed(2, i);
                let dh = i as f64 - j as f64;
                let var = 0.5 * dh * dh + 2.0 * 0.1 * dh * 2.0 + 4.0;
                assert!((f.std(2, i) - var.sqrt()).abs() < 1e-15);
            }
            let med = f.samples(1, 3)[2];
            // the middle midpoint quantile of a symmetric, lightly truncated normal is its mean
            assert!((med - f.mean(1, 3)).abs() < 1e-3, "{med}");
        }
    }
}
