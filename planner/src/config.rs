//! Plant, forecast and planning parameters (METHOD.md section 1), with their
//! defaults and validation. One [`Params`] value configures every part of the
//! chain: the planner, the season simulator, the study and the FMU.

use crate::num::Num;
use crate::power::PowerModel;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A parameter value outside its valid range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// A parameter is outside its range.
    #[error("parameter `{name}` = {} must lie within {}{}, {}]", Num(*.value), bracket(*.min_open), Num(*.min), Num(*.max))]
    OutOfRange {
        /// Parameter name, as in the config file and CLI.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Whether the lower bound itself is excluded.
        min_open: bool,
        /// Upper bound.
        max: f64,
    },
    /// A count is zero or above its limit.
    #[error("parameter `{name}` = {value} must lie within [1, {max}]")]
    Count {
        /// Parameter name.
        name: &'static str,
        /// The offending value.
        value: usize,
        /// Largest accepted value.
        max: usize,
    },
    /// The work of one epoch exceeds a limit.
    #[error("{what}: {value} exceeds the limit of {limit}")]
    Work {
        /// What is counted.
        what: &'static str,
        /// The count.
        value: usize,
        /// Its limit.
        limit: usize,
    },
    /// A season of a convex planner asks for more work than
    /// [`limits::MAX_CONVEX_WORK`], refused before it runs.
    #[error(
        "planner `{planner}` runs {epochs} planning epochs of {} work units each (horizon x {} = {horizon} x \
         {per_lead}): {} exceeds the limit of {} per season (MAX_CONVEX_WORK); {}",
        season_work(*.horizon, *.per_lead, 1),
        .unit,
        season_work(*.horizon, *.per_lead, *.epochs),
        limits::MAX_CONVEX_WORK,
        fit_text(*.fit, *.epochs)
    )]
    ConvexWork {
        /// The planner, as `--planner` names it (`flow`, `continuous:0.5`).
        planner: String,
        /// What a work unit of the planner counts ([`crate::solve::lead_unit`]).
        unit: &'static str,
        /// Planning epochs of the season.
        epochs: u64,
        /// The horizon asked for.
        horizon: usize,
        /// Work units per lead of the horizon ([`crate::solve::lead_size`]).
        per_lead: u64,
        /// The largest horizon that fits (0: none).
        fit: usize,
    },
    /// The forecast's `Sigma` is not positive semidefinite.
    #[error(
        "Sigma = [[{}, {}], [{}, {}]] must be positive semidefinite: |sigma_ht| = {} exceeds sqrt(sigma_hh * sigma_tt) = {}",
        Num(*.hh), Num(*.ht), Num(*.ht), Num(*.tt), Num(.ht.abs()), Num((.hh * .tt).sqrt())
    )]
    NotSemidefinite {
        /// `sigma_hh`.
        hh: f64,
        /// `sigma_ht`.
        ht: f64,
        /// `sigma_tt`.
        tt: f64,
    },
    /// A single parameter is invalid for another reason.
    #[error("parameter `{name}` = {}: {reason}", Num(*.value))]
    Invalid {
        /// Parameter name, as in the config file and CLI.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// A parameter with one value per operating gate has another number of
    /// values.
    #[error("parameter `{name}` has {found} value(s); expected one per operating gate ({expected})")]
    PerGate {
        /// Parameter name.
        name: &'static str,
        /// Values given.
        found: usize,
        /// Operating gates.
        expected: usize,
    },
    /// A power table was named (`power_table`) but not read: the front end
    /// that reads parameter files reads it ([`PowerModel::resolve`]).
    #[error("parameter `power_table` = {}: the table was named but not read", path.display())]
    PowerTableUnread {
        /// The table's path, as named.
        path: std::path::PathBuf,
    },
    /// The altitude bounds are inconsistent.
    #[error("h_min = {} m must be below h_max = {} m", Num(*.h_min), Num(*.h_max))]
    Bounds {
        /// Lower bound (m).
        h_min: f64,
        /// Upper bound (m).
        h_max: f64,
    },
    /// Fewer than two record gates fall within `[h_min, h_max]`.
    #[error("only {found} record gate(s) lie within [h_min, h_max] = [{}, {}] m; at least two are needed", Num(*.h_min), Num(*.h_max))]
    TooFewGates {
        /// Gates found in range.
        found: usize,
        /// Lower bound (m).
        h_min: f64,
        /// Upper bound (m).
        h_max: f64,
    },
    /// The record's interval is not the planning interval.
    #[error(
        "record interval is {} s but the planning interval tau is {} s (resample the record or set tau)",
        Num(*.record_s),
        Num(*.tau_s)
    )]
    Interval {
        /// Record interval (s).
        record_s: f64,
        /// Planning interval (s).
        tau_s: f64,
    },
}

/// The work of a convex season ([`limits::MAX_CONVEX_WORK`]): `epochs x
/// horizon x per_lead` units (saturating).
pub(crate) fn season_work(horizon: usize, per_lead: u64, epochs: u64) -> u64 {
    per_lead.saturating_mul(horizon as u64).saturating_mul(epochs)
}

/// What to do instead of a season that [`ConfigError::ConvexWork`] refuses.
fn fit_text(fit: usize, epochs: u64) -> String {
    if fit >= 1 {
        format!("the largest horizon that fits is {fit} (--horizon {fit}), or plan with dp (--planner dp)")
    } else {
        format!("no horizon fits {epochs} epochs: plan with dp (--planner dp) or evaluate a shorter record")
    }
}

/// The opening bracket of an interval: `(` when its bound is excluded.
fn bracket(open: bool) -> &'static str {
    if open {
        "("
    } else {
        "["
    }
}

/// Every constant of METHOD.md's table, with its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Lowest operating altitude (m).
    pub h_min: f64,
    /// Highest operating altitude (m).
    pub h_max: f64,
    /// Climb/descent rate limit (km/min).
    pub r_max: f64,
    /// Planning interval (s); equals the record interval.
    pub tau_s: f64,
    /// Planning horizon in intervals.
    pub horizon: usize,
    /// Rated wind speed (m/s).
    pub v_r: f64,
    /// Generation constant (kW s^3/m^3).
    pub k1: f64,
    /// Hold constant (kW s^2/m^2).
    pub k2: f64,
    /// Adjustment constant (kW s^2/(m^2 km)).
    pub k3: f64,
    /// Forecast truncation bound (m/s).
    pub v_cap: f64,
    /// Quantile samples per forecast.
    pub samples: usize,
    /// Altitude before the first interval (m); `None` means `h_min`
    /// (the lowest operating gate when `h_min` is not a gate).
    pub h_start: Option<f64>,
    /// The generated power `p1` (METHOD.md sections 2 and 12): the paper's
    /// `k1 min(v_r, v)^3` or a table. In parameter files and reports the key
    /// `power_table`, the table's path; absent for the paper's model.
    #[serde(rename = "power_table", skip_serializing_if = "PowerModel::is_paper")]
    pub power: PowerModel,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            h_min: 150.0,
            h_max: 1000.0,
            r_max: 0.01,
            tau_s: 1800.0,
            horizon: 3,
            v_r: 12.0,
            k1: 0.0579,
            k2: 0.09,
            k3: 1.08,
            v_cap: 17.0,
            samples: 100,
            h_start: None,
            power: PowerModel::Paper,
        }
    }
}

/// The limits sit beside the parameters they bound: `config::limits` is
/// [`crate::limits`].
pub use crate::limits;

/// Checks `lo <= value <= hi` (finite); `lo_open` excludes `lo` itself.
pub(crate) fn within(name: &'static str, value: f64, lo: f64, lo_open: bool, hi: f64) -> Result<(), ConfigError> {
    let above = if lo_open { value > lo } else { value >= lo };
    if value.is_finite() && above && value <= hi {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange { name, value, min: lo, min_open: lo_open, max: hi })
    }
}

/// Checks the entries of the forecast's `Sigma` against
/// [`limits::MAX_SIGMA`] (each finite; `sigma_hh`, `sigma_tt` >= 0) and the
/// matrix for positive semidefiniteness, `sigma_ht^2 <= sigma_hh *
/// sigma_tt`, with a relative slack of 1e-12 for an estimate of a singular
/// matrix whose rounding lands just outside.
pub fn check_sigma(hh: f64, ht: f64, tt: f64) -> Result<(), ConfigError> {
    use limits::MAX_SIGMA;
    within("sigma_hh", hh, 0.0, false, MAX_SIGMA)?;
    within("sigma_ht", ht, -MAX_SIGMA, false, MAX_SIGMA)?;
    within("sigma_tt", tt, 0.0, false, MAX_SIGMA)?;
    if ht * ht > hh * tt * (1.0 + 1e-12) {
        return Err(ConfigError::NotSemidefinite { hh, ht, tt });
    }
    Ok(())
}

/// Checks `1 <= value <= max` for a count.
fn count(name: &'static str, value: usize, max: usize) -> Result<(), ConfigError> {
    if (1..=max).contains(&value) {
        Ok(())
    } else {
        Err(ConfigError::Count { name, value, max })
    }
}

impl Params {
    /// Largest altitude change per interval (m): `r_max * tau`.
    pub fn max_move_m(&self) -> f64 {
        self.r_max * 1000.0 * self.tau_s / 60.0
    }

    /// Checks every parameter against its valid range ([`limits`]).
    pub fn validate(&self) -> Result<(), ConfigError> {
        use limits::*;
        within("h_min", self.h_min, 0.0, false, MAX_ALTITUDE_M)?;
        within("h_max", self.h_max, 0.0, true, MAX_ALTITUDE_M)?;
        if self.h_min >= self.h_max {
            return Err(ConfigError::Bounds { h_min: self.h_min, h_max: self.h_max });
        }
        within("r_max", self.r_max, 0.0, true, MAX_R_MAX)?;
        within("tau_s", self.tau_s, TAU_S.0, false, TAU_S.1)?;
        count("horizon", self.horizon, MAX_HORIZON)?;
        within("v_r", self.v_r, 0.0, true, MAX_SPEED_M_S)?;
        within("k1", self.k1, 0.0, false, MAX_K)?;
        within("k2", self.k2, 0.0, false, MAX_K)?;
        within("k3", self.k3, 0.0, false, MAX_K)?;
        within("v_cap", self.v_cap, 0.0, true, MAX_SPEED_M_S)?;
        count("samples", self.samples, MAX_SAMPLES)?;
        if let PowerModel::Unread(path) = &self.power {
            return Err(ConfigError::PowerTableUnread { path: path.clone() });
        }
        if let Some(h) = self.h_start {
            if !(h.is_finite() && h >= self.h_min && h <= self.h_max) {
                return Err(ConfigError::OutOfRange {
                    name: "h_start",
                    value: h,
                    min: self.h_min,
                    min_open: false,
                    max: self.h_max,
                });
            }
        }
        Ok(())
    }

    /// Checks the work of one planning epoch over `gates` operating gates
    /// against [`limits::MAX_GATES`] and [`limits::MAX_FORECAST_VALUES`].
    pub fn check_work(&self, gates: usize) -> Result<(), ConfigError> {
        use limits::*;
        if gates > MAX_GATES {
            return Err(ConfigError::Work { what: "operating gates", value: gates, limit: MAX_GATES });
        }
        let values = self.horizon.saturating_mul(gates).saturating_mul(self.samples);
        if values > MAX_FORECAST_VALUES {
            return Err(ConfigError::Work {
                what: "forecast values per epoch (horizon x operating gates x samples)",
                value: values,
                limit: MAX_FORECAST_VALUES,
            });
        }
        Ok(())
    }

    /// The work of one planning epoch over `gates` operating gates, in the
    /// units of [`limits::MAX_STEP_WORK`]: `horizon x gates x (samples +
    /// EPOCH_CELL_SAMPLES)`.
    pub fn epoch_work(&self, gates: usize) -> u64 {
        let cells = (self.horizon as u64).saturating_mul(gates as u64);
        cells.saturating_mul((self.samples as u64).saturating_add(limits::EPOCH_CELL_SAMPLES as u64))
    }

    /// Refuses a record interval (s) other than the planning interval `tau`.
    pub fn check_interval(&self, record_s: f64) -> Result<(), ConfigError> {
        if (record_s - self.tau_s).abs() > 1e-6 {
            return Err(ConfigError::Interval { record_s, tau_s: self.tau_s });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Grid;

    #[test]
    fn defaults_are_valid_and_move_limit_is_300_m() {
        let p = Params::default();
        p.validate().unwrap();
        assert!((p.max_move_m() - 300.0).abs() < 1e-9);
    }

    #[test]
    fn bad_settings_are_refused() {
        let cases: Vec<(Params, &str)> = vec![
            (Params { h_min: 1000.0, h_max: 150.0, ..Params::default() }, "h_min"),
            (Params { r_max: 0.0, ..Params::default() }, "r_max"),
            (Params { r_max: -1.0, ..Params::default() }, "r_max"),
            (Params { horizon: 0, ..Params::default() }, "horizon"),
            (Params { samples: 0, ..Params::default() }, "samples"),
            (Params { v_cap: f64::NAN, ..Params::default() }, "v_cap"),
            (Params { h_start: Some(2000.0), ..Params::default() }, "h_start"),
            (Params { horizon: limits::MAX_HORIZON + 1, ..Params::default() }, "horizon` = 49 must lie within [1, 48]"),
            (Params { horizon: usize::MAX, ..Params::default() }, "horizon"),
            (
                Params { samples: limits::MAX_SAMPLES + 1, ..Params::default() },
                "samples` = 10001 must lie within [1, 10000]",
            ),
            (Params { k1: 1e308, ..Params::default() }, "k1` = 1e308 must lie within [0, 1e6]"),
            (Params { tau_s: 1e-300, ..Params::default() }, "tau_s"),
            (Params { r_max: f64::INFINITY, ..Params::default() }, "r_max` = inf must lie within (0, 1]"),
            (Params { v_r: 1e9, ..Params::default() }, "v_r"),
            (Params { h_max: 1e9, ..Params::default() }, "h_max"),
        ];
        for (p, word) in cases {
            let e = p.validate().unwrap_err().to_string();
            assert!(e.contains(word), "{e} should mention {word}");
        }
    }

    #[test]
    fn limits_themselves_are_accepted() {
        let p = Params {
            horizon: limits::MAX_HORIZON,
            samples: limits::MAX_SAMPLES,
            k1: limits::MAX_K,
            tau_s: limits::TAU_S.0,
            ..Params::default()
        };
        p.validate().unwrap();
    }

    #[test]
    fn epoch_work_is_bounded_before_allocation() {
        let p = Params::default();
        p.check_work(18).unwrap();
        p.check_work(limits::MAX_GATES).unwrap();
        let e = p.check_work(limits::MAX_GATES + 1).unwrap_err().to_string();
        assert!(e.contains("operating gates: 1001 exceeds the limit of 1000"), "{e}");
        // 48 x 18 x 10000 = 8.64 million values: each within its limit, too many together
        let big = Params { horizon: limits::MAX_HORIZON, samples: limits::MAX_SAMPLES, ..Params::default() };
        let e = big.check_work(18).unwrap_err().to_string();
        assert!(e.contains("8640000 exceeds the limit of 4000000"), "{e}");
        let e = Grid::new(&(0..20).map(|i| 150.0 + 50.0 * i as f64).collect::<Vec<_>>(), &big).unwrap_err();
        assert!(matches!(e, ConfigError::Work { .. }), "{e}");
    }

    #[test]
    fn sigma_is_bounded_and_positive_semidefinite() {
        let m = limits::MAX_SIGMA;
        check_sigma(1.0, 0.5, 2.0).unwrap();
        check_sigma(m, -m, m).unwrap();
        check_sigma(0.0, 0.0, 0.0).unwrap();
        let cases = [
            ((1e308, 0.0, 1.0), "parameter `sigma_hh` = 1e308 must lie within [0, 14400]"),
            ((f64::MAX, 0.0, 1.0), "`sigma_hh` = 1.7976931348623157e308"),
            ((1.0, 1e300, 1.0), "parameter `sigma_ht` = 1e300 must lie within [-14400, 14400]"),
            ((1.0, 0.0, -1e-300), "parameter `sigma_tt` = -1e-300 must lie within [0, 14400]"),
            ((1.0, f64::NAN, 1.0), "`sigma_ht` = NaN"),
            ((1.0, 3.0, 4.0), "Sigma = [[1, 3], [3, 4]] must be positive semidefinite: |sigma_ht| = 3 exceeds sqrt(sigma_hh * sigma_tt) = 2"),
        ];
        for ((hh, ht, tt), want) in cases {
            let e = check_sigma(hh, ht, tt).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
            assert!(e.len() < 160, "{e}");
        }
    }

    #[test]
    fn record_interval_must_equal_tau() {
        let p = Params::default();
        assert!(p.check_interval(1800.0).is_ok());
        let e = p.check_interval(600.0).unwrap_err();
        assert_eq!(e, ConfigError::Interval { record_s: 600.0, tau_s: 1800.0 });
        assert!(e.to_string().contains("resample"));
    }
}
