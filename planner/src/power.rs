//! The plant's power model (METHOD.md section 2, paper eq. 7):
//! generated power minus the cost of holding and of adjusting altitude.

use crate::config::Params;
use serde::{Deserialize, Serialize};

/// Power of one interval, split into its three parts (kW).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Power {
    /// Generated power `k1 * min(v_r, v)^3`.
    pub p1: f64,
    /// Holding cost `k2 * v^2`.
    pub p2: f64,
    /// Adjustment cost `k3 * v^2 * |u|`.
    pub p3: f64,
}

impl Power {
    /// Net power `p1 - p2 - p3` (kW); may be negative.
    pub fn net(&self) -> f64 {
        self.p1 - self.p2 - self.p3
    }
}

/// The three parts of `p(u, v)` for a move of `u_km` kilometres at wind `v` (m/s).
#[inline]
pub fn power_parts(params: &Params, u_km: f64, v: f64) -> Power {
    let vg = v.min(params.v_r);
    let v2 = v * v;
    Power { p1: params.k1 * vg * vg * vg, p2: params.k2 * v2, p3: params.k3 * v2 * u_km.abs() }
}

/// Net power `p(u, v)` (kW).
#[inline]
pub fn power(params: &Params, u_km: f64, v: f64) -> f64 {
    power_at_hold(params, params.k2 + params.k3 * u_km.abs(), v)
}

/// Net power `k1 min(v_r, v)^3 - hold v^2` (kW) for the hold coefficient
/// `hold = k2 + k3 |u|`: the form the objectives evaluate once per move length.
#[inline]
pub fn power_at_hold(params: &Params, hold: f64, v: f64) -> f64 {
    let vg = v.min(params.v_r);
    params.k1 * vg * vg * vg - hold * v * v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_checked_values() {
        let p = Params::default();
        // v = 10, no move: 0.0579*1000 - 0.09*100 = 57.9 - 9 = 48.9
        assert!((power(&p, 0.0, 10.0) - 48.9).abs() < 1e-12);
        // v = 15 above rated, move 0.3 km: 0.0579*1728 - 0.09*225 - 1.08*225*0.3
        let want = 0.0579 * 1728.0 - 0.09 * 225.0 - 1.08 * 225.0 * 0.3;
        assert!((power(&p, -0.3, 15.0) - want).abs() < 1e-12);
        let parts = power_parts(&p, 0.3, 15.0);
        assert!((parts.net() - want).abs() < 1e-12);
        assert!((parts.p3 - 72.9).abs() < 1e-12);
        assert_eq!(power(&p, 0.0, 0.0), 0.0);
    }
}
