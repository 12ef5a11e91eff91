//! Section 4's second-moment matrix `Sigma` of the record's finite
//! differences in height and time ([`Sigma`]), and the running sums that
//! give it over any prefix of the record ([`SigmaSums`], METHOD.md 11.1 and
//! 11.2).

use crate::record::Wind;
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
        SigmaSums::new(wind).total()
    }

    /// The quadratic form `hh*dh*dh + 2*ht*dh*dt + tt*dt*dt`, evaluated in
    /// this order (METHOD.md 11.3), not clamped at 0.
    #[inline]
    pub fn quadratic(&self, dh: f64, dt: f64) -> f64 {
        self.hh * dh * dh + 2.0 * self.ht * dh * dt + self.tt * dt * dt
    }

    /// Variance `d Sigma d^T` for a distance of `dh` gates and `dt` intervals.
    #[inline]
    pub fn variance(&self, dh: f64, dt: f64) -> f64 {
        self.quadratic(dh, dt).max(0.0)
    }
}

/// Running sums of section 4's second moments, row by row, so that the
/// estimate over any prefix of the record costs nothing (METHOD.md 11.1,
/// 11.2). The sums run in the order of [`Sigma::estimate`] (interval outer,
/// gate inner), so a prefix is bit for bit the estimate over that prefix.
#[derive(Debug, Clone, PartialEq)]
pub struct SigmaSums {
    /// `(hh, ht, tt, M)` summed over the `(k, i)` with `k <= r`, at index `r`.
    after: Vec<(f64, f64, f64, usize)>,
}

impl SigmaSums {
    /// The running sums over every `(k, i)` of the record.
    pub fn new(wind: &Wind) -> SigmaSums {
        SigmaSums::of_height_differences(wind, |k, i| wind.at(k, i + 1) - wind.at(k, i))
    }

    /// The running sums with `D_h` at `(k, i)` given by `dh(k, i)` (`D_t`
    /// unchanged): section 4's with `X_k(h_{i+1}) - X_k(h_i)`, 13.1's
    /// `Sigma_b` with the shear residual.
    pub(crate) fn of_height_differences(wind: &Wind, height_difference: impl Fn(usize, usize) -> f64) -> SigmaSums {
        let (mut hh, mut ht, mut tt, mut m) = (0.0, 0.0, 0.0, 0usize);
        let k_count = wind.intervals();
        let mut after = Vec::with_capacity(k_count.saturating_sub(1));
        for k in 0..k_count.saturating_sub(1) {
            for i in 0..wind.n.saturating_sub(1) {
                let x = wind.at(k, i);
                let dh = height_difference(k, i);
                let dt = wind.at(k + 1, i) - x;
                if dh.is_finite() && dt.is_finite() {
                    hh += dh * dh;
                    ht += dh * dt;
                    tt += dt * dt;
                    m += 1;
                }
            }
            after.push((hh, ht, tt, m));
        }
        SigmaSums { after }
    }

    /// `Sigma` over the `(k, i)` with `k <= last` (the whole record when
    /// `last` is beyond it; all zero when `last` is `None` or no difference
    /// is finite).
    pub fn through(&self, last: Option<usize>) -> Sigma {
        let zero = Sigma { hh: 0.0, ht: 0.0, tt: 0.0 };
        let Some(last) = last else { return zero };
        let Some(&(hh, ht, tt, m)) = self.after.get(last).or(self.after.last()) else { return zero };
        if m == 0 {
            return zero;
        }
        let m = m as f64;
        Sigma { hh: hh / m, ht: ht / m, tt: tt / m }
    }

    /// Section 4's estimate over the whole record.
    pub fn total(&self) -> Sigma {
        self.through(self.after.len().checked_sub(1))
    }

    /// `Sigma_k` of METHOD.md 11.2 at epoch `k` of the record: the `(k', i)`
    /// with `k' <= k - 2`, every difference observed by `t = k - 1`.
    pub fn at_epoch(&self, k: usize) -> Sigma {
        self.through(k.checked_sub(2))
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
}
