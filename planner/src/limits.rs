//! Limits shared by every front end (the CLI, the FMU, the library): each
//! bounds the work or memory of one run before anything is allocated, or
//! keeps every computed power finite. They are far beyond any physical use.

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
/// work units ([`Params::epoch_work`](crate::config::Params::epoch_work)),
/// each 25-40 ns on one core.
pub const EPOCH_CELL_SAMPLES: usize = 32;
/// Largest work of one FMU communication step with an internal
/// controller: the planning epochs it runs x the work of one epoch
/// ([`Params::epoch_work`](crate::config::Params::epoch_work)), about 1-2 s
/// on one core. A whole 62-day season at the defaults (2,976 epochs of 3 x
/// 18 x 132 units, 2.1e7) fits in one step; a longer step is refused before
/// it runs, with the longest step that fits.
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
/// [`check_sigma`](crate::config::check_sigma).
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
/// Largest export limit series file (bytes): one `time,cap_kw` row per
/// record interval, up to [`MAX_INTERVALS`] rows of about 30 bytes.
pub const MAX_CAP_BYTES: u64 = 64 * 1024 * 1024;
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
