//! Plant, forecast and planning parameters (METHOD.md section 1), with their
//! defaults and validation. One [`Params`] value configures every part of the
//! chain: the planner, the season simulator, the study and the FMU.

use crate::grid::Grid;
use crate::num::Num;
use crate::power::PowerModel;
use crate::solve::PlannerKind;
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
        crate::solve::lead_unit(*.planner),
        season_work(*.horizon, *.per_lead, *.epochs),
        limits::MAX_CONVEX_WORK,
        fit_text(*.fit, *.epochs)
    )]
    ConvexWork {
        /// The planner (`flow`, `continuous`).
        planner: PlannerKind,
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
fn season_work(horizon: usize, per_lead: u64, epochs: u64) -> u64 {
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

/// Limits shared by every front end (the CLI, the FMU, the library): each
/// bounds the work or memory of one run before anything is allocated, or
/// keeps every computed power finite. They are far beyond any physical use.
pub mod limits {
    /// Largest planning horizon (intervals): a day of 30-minute intervals.
    pub const MAX_HORIZON: usize = 48;
    /// Largest number of quantile samples per forecast.
    pub const MAX_SAMPLES: usize = 10_000;
    /// Largest number of operating gates (1 m spacing over 1 km).
    pub const MAX_GATES: usize = 1_000;
    /// Largest forecast one epoch may build, `horizon x gates x samples`
    /// values (32 MB of `f64`).
    pub const MAX_FORECAST_VALUES: usize = 4_000_000;
    /// The cost of one (lead, gate) cell of a planning epoch beyond its
    /// quantile samples (the reward table and the solver), in samples: an
    /// epoch costs about `horizon x gates x (samples + EPOCH_CELL_SAMPLES)`
    /// work units ([`super::Params::epoch_work`]), each 25-40 ns on one core.
    pub const EPOCH_CELL_SAMPLES: usize = 32;
    /// Largest work of one FMU communication step with an internal
    /// controller: the planning epochs it runs x the work of one epoch
    /// ([`super::Params::epoch_work`]), about 1-2 s on one core. A whole
    /// 62-day season at the defaults (2,976 epochs of 3 x 18 x 132 units,
    /// 2.1e7) fits in one step; a longer step is refused before it runs,
    /// with the longest step that fits.
    pub const MAX_STEP_WORK: u64 = 50_000_000;
    /// Largest work of one season (a closed loop over a record) of a convex
    /// planner, `flow` or `continuous`: its planning epochs x the size of
    /// one epoch's program, horizon x [`crate::solve::lead_size`] (the flow
    /// LP's variables, one per move between gates and lead; the continuous
    /// relaxation's rows). Measured on one core of a loaded machine, a flow
    /// variable costs 5-25 us per epoch and a continuous row about 1.5 us,
    /// so a flow season at the limit takes one to three minutes. The default
    /// record (2,975 epochs, 192 moves between its 18 gates) fits up to
    /// horizon 17 with `flow`, and at every horizon with `continuous`; a
    /// longer season is refused before it runs, with the largest horizon
    /// that fits.
    pub const MAX_CONVEX_WORK: u64 = 10_000_000;
    /// Largest wind speed accepted anywhere (m/s). The strongest gust ever
    /// measured near the ground is 113 m/s; profiler winds in the lowest
    /// kilometre stay far below.
    pub const MAX_SPEED_M_S: f64 = 120.0;
    /// Highest altitude bound (m).
    pub const MAX_ALTITUDE_M: f64 = 20_000.0;
    /// Largest second moment of the forecast's `Sigma` (m^2/s^2): an entry
    /// is the mean product of two differences of wind speeds within `[0,
    /// MAX_SPEED_M_S]`, so its magnitude is at most `MAX_SPEED_M_S^2`.
    /// `sigma_hh` and `sigma_tt` lie in `[0, MAX_SIGMA]`, `sigma_ht` in
    /// `[-MAX_SIGMA, MAX_SIGMA]`, and together they are positive
    /// semidefinite (`|sigma_ht| <= sqrt(sigma_hh * sigma_tt)`):
    /// [`super::check_sigma`].
    pub const MAX_SIGMA: f64 = MAX_SPEED_M_S * MAX_SPEED_M_S;
    /// Shortest and longest planning interval (s): one second to one week.
    pub const TAU_S: (f64, f64) = (1.0, 604_800.0);
    /// Largest rate limit (km/min): 1 km/min, far above any tethered climb.
    pub const MAX_R_MAX: f64 = 1.0;
    /// Largest power constant `k1`, `k2` or `k3`: with speeds below
    /// [`MAX_SPEED_M_S`] every power stays far inside `f64`.
    pub const MAX_K: f64 = 1e6;
    /// Largest number of intervals in a record, as read or after resampling
    /// (57 years of 30-minute intervals, 11.6 days of 1-second ones).
    pub const MAX_INTERVALS: usize = 1_000_000;
    /// Largest number of values in a record, `intervals x gates`, as read
    /// (every value parsed) or after resampling: checked before the record
    /// is allocated (the reader needs about 100 bytes per value).
    pub const MAX_RECORD_VALUES: usize = 4_000_000;
    /// Largest record file (bytes), checked while reading, so a device or a
    /// runaway file is refused instead of read into memory.
    pub const MAX_RECORD_BYTES: u64 = 256 * 1024 * 1024;
    /// Largest parameter file (bytes).
    pub const MAX_CONFIG_BYTES: u64 = 1024 * 1024;
    /// Largest magnitude of a record time (s since 1970-01-01 UTC, or since
    /// the file's own origin): about 31,700 years, beyond any ISO 8601 year
    /// 0000-9999, and small enough that every whole second and every
    /// resampling bin index is exact in `f64`.
    pub const MAX_ABS_TIME_S: f64 = 1e12;
    /// Largest UTC offset of a PSL time line (minutes): one day.
    pub const MAX_UTC_OFFSET_MIN: i64 = 1440;
    /// Largest number of alphas in a study's UCB sweep: a step of 0.001
    /// over `(0, 1]`. Each alpha is a season per sensor, so the study's work
    /// grows with it (the default sweep has 50).
    pub const MAX_ALPHAS: usize = 1_000;
    /// Largest number of bootstrap resamples `R` (METHOD.md 11.4).
    pub const MAX_RESAMPLES: usize = 1_000_000;
    /// Largest `R x B` (resamples times day blocks): the drawn block
    /// indices are kept in memory, 4 bytes each (200 MB). The default
    /// bootstrap on the largest record the limits allow (1e6 intervals of
    /// 30 minutes: 20,833 days) draws 4.2e7.
    pub const MAX_BOOTSTRAP_DRAWS: usize = 50_000_000;
    /// Largest bootstrap work `R x B x series` (resamples times day blocks
    /// times the resampled series of a run, a study or a comparison): one
    /// addition each, about ten seconds of one core at the limit. The default
    /// study on the largest record draws 4.2e7 and resamples about 180
    /// series (7.5e9).
    pub const MAX_BOOTSTRAP_WORK: u64 = 20_000_000_000;
    /// Largest number of epochs `awe scale` samples per sweep point.
    pub const MAX_SCALE_EPOCHS: usize = 10_000;
    /// Largest number of speeds (rows) of a power table (METHOD.md section
    /// 12): a step of 0.1 m/s up to 25.5 m/s.
    pub const MAX_TABLE_SPEEDS: usize = 256;
    /// Largest number of heights (columns) of a power table.
    pub const MAX_TABLE_HEIGHTS: usize = 64;
    /// Largest power table file (bytes): 256 x 65 fields of up to 60 bytes.
    pub const MAX_TABLE_BYTES: u64 = 1024 * 1024;
    /// Largest magnitude of a power table's `P_gen` (kW): a terawatt, far
    /// beyond any airborne system, and small enough that every power stays
    /// finite.
    pub const MAX_TABLE_POWER_KW: f64 = 1e9;
    /// Bounds of the shear exponent `beta` (`shear_exponent`, METHOD.md
    /// 13.1). Measured exponents lie within about `[-0.3, 1]` (a low-level
    /// jet below the top gate, a stable night); `[-2, 2]` is far beyond, and
    /// with gates within `[MIN_SHEAR_HEIGHT_M, MAX_ALTITUDE_M]` keeps every
    /// extrapolated mean `X (h / h')^beta` finite.
    pub const SHEAR_EXPONENT: (f64, f64) = (-2.0, 2.0);
    /// Lowest operating gate of the shear forecast (m): a power law in
    /// height has no value at the ground.
    pub const MIN_SHEAR_HEIGHT_M: f64 = 1.0;
    /// Largest variance `q` of the GP-KF's residual field (`gp_variance`,
    /// m^2/s^2, METHOD.md 13.2), from 0: a variance of speeds within `[0,
    /// MAX_SPEED_M_S]` is at most `MAX_SPEED_M_S^2 / 4`, below [`MAX_SIGMA`].
    pub const MAX_GP_VARIANCE: f64 = MAX_SIGMA;
    /// Bounds of the GP-KF's length over height `l_h` (`gp_length_height`,
    /// m): from a millimetre to 10,000 km, beyond the grid search's
    /// `64 dh` for any gate spacing within [`MAX_ALTITUDE_M`].
    pub const GP_LENGTH_HEIGHT_M: (f64, f64) = (1e-3, 1e7);
    /// Bounds of the GP-KF's length in time `l_t` (`gp_length_time`, in
    /// intervals): with `rho = exp(-1 / l_t)`, from a field new every
    /// interval (`rho = e^-100`) to one that keeps its anomaly for a million
    /// intervals (`1 - rho^2` still exact to 1e-10).
    pub const GP_LENGTH_TIME: (f64, f64) = (1e-2, 1e6);
    /// Bounds of the GP-KF's measurement noise `r` (`gp_noise`, a variance
    /// in m^2/s^2): from (1 mm/s)^2, which keeps every innovation variance
    /// `S = P_jj + r` positive, to [`MAX_SIGMA`].
    pub const GP_NOISE: (f64, f64) = (1e-6, MAX_SIGMA);
    /// Largest number of operating gates of the GP-KF: its filter costs
    /// `gates^2` per observed gate, up to `gates^3` (8e6) per interval with a
    /// profiler, and keeps `gates^2` values per run.
    pub const MAX_GP_GATES: usize = 200;
    /// Largest grid of the GP-KF's hyperparameter search (points: kernels x
    /// `l_h` x `l_t` x `r`; METHOD.md's grid has 768).
    pub const MAX_GP_GRID_POINTS: usize = 10_000;
    /// Largest work of the GP-KF's grid search, `points x intervals x
    /// gates^3` (one unit per multiply-add of the filter's updates when no
    /// covariance converges): the default record's fit is 1.3e10, about a
    /// second; at the limit a minute or two of one core.
    pub const MAX_GP_FIT_WORK: u64 = 200_000_000_000;
}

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

    /// Refuses a season of `epochs` planning epochs of the convex planner
    /// `planner` on `grid` beyond [`limits::MAX_CONVEX_WORK`], naming the
    /// largest horizon that fits; DP is bounded per epoch by [`Params::check_work`].
    pub fn check_season_work(&self, planner: PlannerKind, grid: &Grid, epochs: usize) -> Result<(), ConfigError> {
        let Some(per_lead) = crate::solve::lead_size(planner, grid) else {
            return Ok(());
        };
        let epochs = epochs as u64;
        if season_work(self.horizon, per_lead, epochs) <= limits::MAX_CONVEX_WORK {
            return Ok(());
        }
        let fit = limits::MAX_CONVEX_WORK / epochs.saturating_mul(per_lead).max(1);
        Err(ConfigError::ConvexWork {
            planner,
            epochs,
            horizon: self.horizon,
            per_lead,
            fit: fit.min(limits::MAX_HORIZON as u64) as usize,
        })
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
    fn a_convex_season_is_bounded_before_it_runs() {
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let flow = PlannerKind::Flow;
        let season = |horizon: usize, planner: PlannerKind, epochs: usize| {
            let p = Params { horizon, ..Params::default() };
            p.check_season_work(planner, &Grid::new(&heights, &p).unwrap(), epochs)
        };
        // The default season (2,975 epochs, 192 moves between 18 gates) fits
        // up to horizon 17 with flow: 17 x 192 x 2975 = 9.7e6 <= 1e7 < 18 x 192 x 2975.
        const { assert!(17 * 192 * 2975 <= limits::MAX_CONVEX_WORK && 18 * 192 * 2975 > limits::MAX_CONVEX_WORK) };
        season(3, flow, 2975).unwrap();
        season(17, flow, 2975).unwrap();
        let e = season(24, flow, 2975).unwrap_err();
        assert!(matches!(e, ConfigError::ConvexWork { fit: 17, per_lead: 192, epochs: 2975, .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            "planner `flow` runs 2975 planning epochs of 4608 work units each (horizon x moves between gates = 24 \
             x 192): 13708800 exceeds the limit of 10000000 per season (MAX_CONVEX_WORK); the largest horizon that \
             fits is 17 (--horizon 17), or plan with dp (--planner dp)"
        );
        // The continuous relaxation (25 rows per lead) fits every horizon there,
        // DP is bounded per epoch instead, and a record too long for any horizon says so.
        season(limits::MAX_HORIZON, "continuous:0.5".parse().unwrap(), 2975).unwrap();
        season(limits::MAX_HORIZON, PlannerKind::Dp, usize::MAX).unwrap();
        let e = season(1, flow, 1_000_000).unwrap_err().to_string();
        assert!(
            e.ends_with("no horizon fits 1000000 epochs: plan with dp (--planner dp) or evaluate a shorter record"),
            "{e}"
        );
        let e = season(1, "continuous".parse().unwrap(), 1_000_000).unwrap_err().to_string();
        assert!(e.contains("horizon x (gates + 7) = 1 x 25): 25000000 exceeds"), "{e}");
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
