//! The plant's power under a set of parameters (METHOD.md section 2, paper
//! eq. 7, and section 12): `p(u, v, h)` with the constants of a [`Params`]
//! and the power model it holds ([`crate::power`]).
//!
//! One floor above both: the parameters hold a [`PowerModel`] as a plain
//! value, and the power a model gives under them is computed here.

use crate::config::Params;
use crate::power::{cap_p1, net_at_hold, power_at_hold, Generation, Power, PowerModel};

/// The generated power of `params`' model at height `h_m` (m).
#[inline]
pub fn generation(params: &Params, h_m: f64) -> Generation<'_> {
    match &params.power {
        PowerModel::Paper => Generation::Paper { k1: params.k1, v_r: params.v_r },
        PowerModel::Table(t) => Generation::Table(t.column(h_m)),
        PowerModel::Unread(_) => Generation::Unread,
    }
}

/// The three parts of `p(u, v, h)` for a move of `u_km` kilometres into
/// height `h_m` (m) at wind `v` (m/s).
#[inline]
pub fn power_parts(params: &Params, u_km: f64, v: f64, h_m: f64) -> Power {
    let v2 = v * v;
    Power { p1: generation(params, h_m).p1(v), p2: params.k2 * v2, p3: params.k3 * v2 * u_km.abs() }
}

/// Net power `p(u, v, h)` (kW).
#[inline]
pub fn power(params: &Params, u_km: f64, v: f64, h_m: f64) -> f64 {
    power_at_hold(&generation(params, h_m), params.k2 + params.k3 * u_km.abs(), v)
}

/// The three parts of section 14's capped power `p(u, v, h) = min(P_gen,
/// c) - k2 v^2 - k3 v^2 |u|` under the cap `c` (kW; `+inf` for none), with
/// `p1 = min(P_gen, c)`, and the curtailed part `P_gen - p1`. With no cap
/// the parts are [`power_parts`]' and the curtailed part is 0.
#[inline]
pub fn capped_parts(params: &Params, u_km: f64, v: f64, h_m: f64, c: f64) -> (Power, f64) {
    let mut p = power_parts(params, u_km, v, h_m);
    let gen = p.p1;
    p.p1 = cap_p1(gen, c);
    (p, gen - p.p1)
}

/// Net power under the cap `c` (kW; `+inf` for none): [`power`] with
/// `p1 = min(P_gen, c)`, the same bits as [`power`] with no cap.
#[inline]
pub fn capped_power(params: &Params, u_km: f64, v: f64, h_m: f64, c: f64) -> f64 {
    net_at_hold(cap_p1(generation(params, h_m).p1(v), c), params.k2 + params.k3 * u_km.abs(), v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn an_empty_table_name_is_the_papers_model() {
        assert_eq!(PowerModel::read("").unwrap(), PowerModel::Paper);
        let p: Params = serde_json::from_str(r#"{"power_table": ""}"#).unwrap();
        assert_eq!(p.power, PowerModel::Paper);
        assert_eq!(p.power.clone().resolve(Path::new("/nonexistent")).unwrap(), PowerModel::Paper);
        p.validate().unwrap();
        // A name is a table to read.
        let p: Params = serde_json::from_str(r#"{"power_table": "kite.csv"}"#).unwrap();
        assert_eq!(p.power, PowerModel::Unread("kite.csv".into()));
    }

    #[test]
    fn hand_checked_values() {
        let p = Params::default();
        // v = 10, no move: 0.0579*1000 - 0.09*100 = 57.9 - 9 = 48.9
        assert!((power(&p, 0.0, 10.0, 300.0) - 48.9).abs() < 1e-12);
        // v = 15 above rated, move 0.3 km: 0.0579*1728 - 0.09*225 - 1.08*225*0.3
        let want = 0.0579 * 1728.0 - 0.09 * 225.0 - 1.08 * 225.0 * 0.3;
        assert!((power(&p, -0.3, 15.0, 300.0) - want).abs() < 1e-12);
        let parts = power_parts(&p, 0.3, 15.0, 300.0);
        assert!((parts.net() - want).abs() < 1e-12);
        assert!((parts.p3 - 72.9).abs() < 1e-12);
        assert_eq!(power(&p, 0.0, 0.0, 300.0), 0.0);
    }
}
