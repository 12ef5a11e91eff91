//! Forecast skill (METHOD.md 13.3): per lead, the RMSE of the untruncated
//! means and the CRPS of the truncated samples, over every forecast made at
//! a decision epoch for every operating gate whose target lies in the
//! evaluated part. [`SkillTally`] collects a run's scores epoch by epoch;
//! [`crps_gaussian`] is the closed form for an untruncated normal.

use super::Forecast;
use crate::record::Wind;
use crate::truncnorm::phi_cdf;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The sample CRPS `(1/n) sum_q |v_q - x| - (1/(2 n^2)) sum_q sum_r |v_q -
/// v_r|` of `samples`, which must be ascending (as every forecast's are):
/// the double sum is then `2 sum_q (2q - n - 1) v_q` (`q` 1-based), so the
/// score costs `O(n)`. 0 for no samples.
pub fn crps_sample(samples: &[f64], x: f64) -> f64 {
    debug_assert!(samples.windows(2).all(|w| w[0] <= w[1]), "samples ascending");
    let n = samples.len();
    if n == 0 {
        return 0.0;
    }
    let (mut spread, mut pairs) = (0.0, 0.0);
    for (q, &v) in samples.iter().enumerate() {
        spread += (v - x).abs();
        pairs += (2.0 * q as f64 + 1.0 - n as f64) * v;
    }
    let n = n as f64;
    spread / n - pairs / (n * n)
}

/// The CRPS of `Normal(mu, sigma^2)` at `x`, in closed form: `sigma (z (2
/// Phi(z) - 1) + 2 phi(z) - 1 / sqrt(pi))`, `z = (x - mu) / sigma`;
/// `|x - mu|` for `sigma = 0`.
pub fn crps_gaussian(mu: f64, sigma: f64, x: f64) -> f64 {
    if sigma == 0.0 {
        return (x - mu).abs();
    }
    let z = (x - mu) / sigma;
    let pdf = (-0.5 * z * z).exp() / (2.0 * PI).sqrt();
    sigma * (z * (2.0 * phi_cdf(z) - 1.0) + 2.0 * pdf - 1.0 / PI.sqrt())
}

/// The running sums of one lead.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct LeadSums {
    count: u64,
    squared: f64,
    crps: f64,
}

/// One lead's skill.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LeadSkill {
    /// Lead `s` (1-based).
    pub lead: usize,
    /// Forecasts scored (epoch and gate pairs).
    pub scored: u64,
    /// `sqrt(mean (mu - x)^2)` (m/s); `None` when none is scored.
    pub rmse: Option<f64>,
    /// Mean sample CRPS (m/s); `None` when none is scored.
    pub crps: Option<f64>,
}

/// A run's forecast skill, collected epoch by epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct SkillTally {
    leads: Vec<LeadSums>,
}

impl SkillTally {
    /// Nothing scored, for leads `1..=leads`.
    pub fn new(leads: usize) -> SkillTally {
        SkillTally { leads: vec![LeadSums::default(); leads] }
    }

    /// Scores one forecast at lead `s` (1-based): mean `mu` (untruncated),
    /// its ascending `samples`, the realized `x`. A non-finite `x` is not
    /// scored.
    pub fn add(&mut self, s: usize, mu: f64, samples: &[f64], x: f64) {
        if !x.is_finite() {
            return;
        }
        let sums = &mut self.leads[s - 1];
        sums.count += 1;
        sums.squared += (mu - x) * (mu - x);
        sums.crps += crps_sample(samples, x);
    }

    /// Scores every lead and gate of `forecast`, made at epoch `k` of
    /// `wind` (the evaluated part, its intervals numbered from 0): lead `s`
    /// targets interval `k + s - 1`, scored when it lies in `wind`.
    pub fn add_forecast(&mut self, forecast: &Forecast, wind: &Wind, k: usize) {
        for s in 1..=forecast.leads.min(self.leads.len()) {
            let target = k + s - 1;
            if target >= wind.intervals() {
                break;
            }
            for (i, &x) in wind.row(target).iter().enumerate().take(forecast.gates) {
                self.add(s, forecast.mean(s, i), forecast.samples(s, i), x);
            }
        }
    }

    /// Adds `other`'s scores (of the same leads).
    pub fn merge(&mut self, other: &SkillTally) {
        for (a, b) in self.leads.iter_mut().zip(&other.leads) {
            a.count += b.count;
            a.squared += b.squared;
            a.crps += b.crps;
        }
    }

    /// The skill per lead.
    pub fn skill(&self) -> Vec<LeadSkill> {
        self.leads
            .iter()
            .enumerate()
            .map(|(at, sums)| {
                let n = sums.count as f64;
                let scored = sums.count > 0;
                LeadSkill {
                    lead: at + 1,
                    scored: sums.count,
                    rmse: scored.then(|| (sums.squared / n).sqrt()),
                    crps: scored.then(|| sums.crps / n),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::forecast::{Persistence, Sigma};
    use crate::sensor::Sensor;
    use crate::truncnorm::{midpoints, TruncNormal};

    /// The definition's double sum, term by term.
    fn crps_literal(v: &[f64], x: f64) -> f64 {
        let n = v.len() as f64;
        let spread: f64 = v.iter().map(|a| (a - x).abs()).sum();
        let pairs: f64 = v.iter().map(|a| v.iter().map(|b| (a - b).abs()).sum::<f64>()).sum();
        spread / n - pairs / (2.0 * n * n)
    }

    #[test]
    fn sample_crps_by_hand_and_against_the_definition() {
        // [1, 2, 3] at 2: (1 + 0 + 1) / 3 - 8 / 18 = 2/9.
        assert!((crps_sample(&[1.0, 2.0, 3.0], 2.0) - 2.0 / 9.0).abs() < 1e-15);
        // One sample: the absolute error.
        assert_eq!(crps_sample(&[4.0], 1.5), 2.5);
        let mut v: Vec<f64> = (0..37).map(|q| ((q * 7919) % 101) as f64 / 13.0).collect();
        v.sort_by(f64::total_cmp);
        for x in [-1.0, 0.0, 3.3, 7.7, 100.0] {
            // The two sums differ in rounding only: 37^2 terms of size < 10.
            assert!((crps_sample(&v, x) - crps_literal(&v, x)).abs() < 1e-12, "{x}");
        }
    }

    #[test]
    fn midpoint_samples_approach_the_gaussian_closed_form() {
        // The midpoint sample's CDF is within 1/(2n) of the normal's
        // everywhere, and the two CRPS integrands differ by at most twice
        // that over the samples' range (under 8 sigma for n = 2000) and by
        // less in the tails: the scores differ by less than 8 sigma / n.
        let (mu, sigma, n) = (8.0, 1.5, 2000);
        let mut v = vec![0.0; n];
        TruncNormal { mu, sigma, lo: -1e9, hi: 1e9 }.quantiles_into(&midpoints(n), &mut v);
        for x in [2.0, 7.0, 8.0, 9.5, 15.0] {
            let (a, b) = (crps_sample(&v, x), crps_gaussian(mu, sigma, x));
            assert!((a - b).abs() < 8.0 * sigma / n as f64, "{x}: {a} vs {b}");
        }
        // At the mean, sigma (2 phi(0) - 1/sqrt(pi)) = sigma (sqrt 2 - 1) / sqrt pi.
        let want = sigma * (2f64.sqrt() - 1.0) / PI.sqrt();
        assert!((crps_gaussian(mu, sigma, mu) - want).abs() < 1e-15);
        assert_eq!(crps_gaussian(3.0, 0.0, 1.0), 2.0);
    }

    #[test]
    fn skill_per_lead_counts_only_targets_inside_the_record() {
        let params = Params { horizon: 3, samples: 5, ..Params::default() };
        let p = Persistence::new(&params, Sigma { hh: 0.2, ht: 0.0, tt: 0.5 }, Sensor::Remote);
        let wind = Wind::from_rows(&[vec![5.0, 6.0], vec![7.0, 8.0], vec![4.0, f64::NAN]]);
        let mut tally = SkillTally::new(3);
        // Epoch 1 forecasts from interval 0: leads target intervals 1, 2, 3.
        let f = p.forecast(0, wind.row(0));
        tally.add_forecast(&f, &wind, 1);
        let skill = tally.skill();
        assert_eq!(
            skill.iter().map(|s| s.scored).collect::<Vec<_>>(),
            [2, 1, 0],
            "interval 2's NaN and interval 3 left out"
        );
        // Lead 1: errors 5 - 7 and 6 - 8; lead 2: 5 - 4.
        assert!((skill[0].rmse.unwrap() - 2.0).abs() < 1e-15);
        assert!((skill[1].rmse.unwrap() - 1.0).abs() < 1e-15);
        assert_eq!((skill[2].rmse, skill[2].crps), (None, None));
        let want = (crps_sample(f.samples(1, 0), 7.0) + crps_sample(f.samples(1, 1), 8.0)) / 2.0;
        assert_eq!(skill[0].crps, Some(want));
        let mut twice = tally.clone();
        twice.merge(&tally);
        assert_eq!(twice.skill()[0].scored, 4);
        assert_eq!(twice.skill()[0].rmse, skill[0].rmse);
    }
}
