//! Argument types and the record/parameter loading shared by the `awe`
//! subcommands. The binary only parses, calls the library and prints.

use crate::config_file::{self, ConfigFileError};
use clap::builder::TypedValueParser as _;
use clap::Args;
use planner::config::{ConfigError, Params};
use planner::evaluation::{Evaluation, SigmaMode};
use planner::forecast::{Fitted, ForecastModel};
use planner::grid::Grid;
use planner::power::{PowerModel, PowerTableError};
use planner::record::{read_bytes, read_file, ReadOptions, ReadReport, Record, RecordError};
use planner::report::RunError;
use planner::solve::PlannerKind;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::PathBuf;
use thiserror::Error;

/// Why a front-end step failed: the library's errors, kept with their
/// sources, and the front end's own last-line output check.
#[derive(Debug, Error)]
pub enum CliError {
    /// The record could not be read or checked.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A parameter is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The config file could not be read, parsed or validated.
    #[error(transparent)]
    ConfigFile(#[from] ConfigFileError),
    /// The power table of `--power-table` could not be read or checked.
    #[error(transparent)]
    PowerTable(#[from] PowerTableError),
    /// An output would carry a non-finite number: refused, never written.
    #[error(
        "{what}: non-finite number `{value}` at {at}; refusing to report it (check the record and the parameters)"
    )]
    NonFinite {
        /// The output (`metrics`, `trajectory FILE`, `study report`, ...).
        what: String,
        /// Where: a field path or `line N`.
        at: String,
        /// The value as written.
        value: String,
    },
}

/// Refuses `value` (a report about to be printed or written) when any float
/// in it is NaN or infinite ([`crate::finite::first_non_finite`]).
pub fn check_finite<T: Serialize + ?Sized>(what: &str, value: &T) -> Result<(), CliError> {
    match crate::finite::first_non_finite(value) {
        None => Ok(()),
        Some((at, v)) => Err(CliError::NonFinite { what: what.to_string(), at, value: v.to_string() }),
    }
}

/// Refuses `text` (a table or CSV about to be printed or written) when it
/// shows a NaN or infinite number ([`crate::finite::non_finite_in_text`]).
pub fn check_finite_text(what: &str, text: &str) -> Result<(), CliError> {
    match crate::finite::non_finite_in_text(text) {
        None => Ok(()),
        Some((line, word)) => {
            Err(CliError::NonFinite { what: what.to_string(), at: format!("line {line}"), value: word })
        }
    }
}

/// Where the wind record comes from and how to read it.
#[derive(Debug, Clone, Args)]
pub struct RecordArgs {
    /// Wind record (wide CSV, long CSV or NOAA PSL profiler file; detected by
    /// content). Default: the embedded synthetic season.
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Fill missing values (linear in time, then height) instead of refusing them.
    #[arg(long)]
    pub fill: bool,
    /// Average the record onto intervals of this many seconds (e.g. 1800).
    #[arg(long, value_name = "SECONDS")]
    pub resample: Option<f64>,
}

/// A record as read for a subcommand, with what the study's report files
/// say about it beyond the record itself.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The record.
    pub record: Record,
    /// SHA-256 of the record file's bytes (of the embedded CSV for the default).
    pub sha256: String,
    /// What reading did (fills, resampling), for stderr; `None` when nothing.
    pub note: Option<String>,
    /// Missing values filled (0 without `--fill`).
    pub filled: usize,
}

impl RecordArgs {
    /// Reads the record, with the SHA-256 of its bytes and a note of what
    /// reading did (fills, resampling) for stderr; `params` (when valid) say
    /// which gates operate, so that the note counts the fills on them.
    pub fn load(&self, params: Option<&Params>) -> Result<Loaded, CliError> {
        let opts = ReadOptions { resample_s: self.resample, fill: self.fill };
        match &self.record {
            None => {
                let (record, filled) = match opts {
                    ReadOptions { resample_s: None, fill: false } => (planner::record::default_record(), 0),
                    _ => {
                        let name = "embedded default record (synthetic, seed 2014)";
                        let (mut r, report) = read_bytes(name, planner::record::DEFAULT_RECORD_CSV.as_bytes(), &opts)?;
                        r.source = name.to_string();
                        (r, report.filled)
                    }
                };
                Ok(Loaded { record, sha256: planner::record::DEFAULT_RECORD_SHA256.to_string(), note: None, filled })
            }
            Some(path) => {
                let bytes = read_file(path)?;
                let (r, report) = read_bytes(path, &bytes, &opts)?;
                let note = read_note(&r, &report, self.resample, params);
                Ok(Loaded {
                    filled: report.filled,
                    record: r,
                    sha256: sha256(&bytes),
                    note: note.map(|n| format!("{}: {n}", path.display())),
                })
            }
        }
    }
}

/// What reading did, for stderr: fills (and how many fall on the operating
/// gates), resampling. `None` when it did neither.
pub fn read_note(r: &Record, report: &ReadReport, resample: Option<f64>, params: Option<&Params>) -> Option<String> {
    let mut notes = Vec::new();
    if report.filled > 0 {
        let mut note = format!("filled {} missing value(s)", report.filled);
        if let Some(grid) = params.and_then(|p| Grid::new(&r.heights_m, p).ok()) {
            let on: usize =
                grid.record_index().iter().map(|&i| report.filled_per_gate.get(i).copied().unwrap_or(0)).sum();
            note += &format!(", {on} of them on the {} operating gates", grid.len());
        }
        notes.push(note);
    }
    if let Some(to) = resample {
        notes.push(match report.resampled_from {
            Some(from) => format!("resampled from a median spacing of {from} s onto {to} s intervals"),
            None => format!("resampled a single time onto {to} s intervals"),
        });
    }
    (!notes.is_empty()).then(|| notes.join(", "))
}

/// Hex SHA-256 of bytes.
pub fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Every parameter of METHOD.md section 1, from a config file and flags
/// (flags win over the file, the file over the defaults).
#[derive(Debug, Clone, Args, Default)]
pub struct ParamArgs {
    /// TOML (`.toml`) or JSON parameter file; keys as in `Params`.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Lowest operating altitude (m) [150].
    #[arg(long)]
    pub h_min: Option<f64>,
    /// Highest operating altitude (m) [1000].
    #[arg(long)]
    pub h_max: Option<f64>,
    /// Climb/descent rate limit (km/min) [0.01].
    #[arg(long)]
    pub r_max: Option<f64>,
    /// Planning interval (s) [1800]; must equal the record interval.
    #[arg(long)]
    pub tau: Option<f64>,
    /// Planning horizon (intervals) [3].
    #[arg(long)]
    pub horizon: Option<usize>,
    /// Rated wind speed (m/s) [12].
    #[arg(long)]
    pub v_r: Option<f64>,
    /// Generation constant k1 (kW s^3/m^3) [0.0579].
    #[arg(long)]
    pub k1: Option<f64>,
    /// Hold constant k2 (kW s^2/m^2) [0.09].
    #[arg(long)]
    pub k2: Option<f64>,
    /// Adjustment constant k3 (kW s^2/(m^2 km)) [1.08].
    #[arg(long)]
    pub k3: Option<f64>,
    /// Forecast truncation bound (m/s) [17].
    #[arg(long)]
    pub v_cap: Option<f64>,
    /// Quantile samples per forecast [100].
    #[arg(long)]
    pub samples: Option<usize>,
    /// Altitude before the first interval (m) [h_min].
    #[arg(long)]
    pub h_start: Option<f64>,
    /// The generated power as a table P_gen(v, h) (CSV: header `v_m_s`
    /// then heights in m; one row per wind speed in m/s; kW) instead of
    /// the paper's k1 min(v_r, v)^3 (METHOD.md 12); `--power-table ""`:
    /// the paper's model [paper; or the config file's `power_table`].
    // An empty value is allowed (clap's path parser refuses it): no table.
    #[arg(long, value_name = "FILE", value_parser = clap::builder::OsStringValueParser::new().map(PathBuf::from))]
    pub power_table: Option<PathBuf>,
    /// Horizon solver.
    #[arg(long, default_value = "dp")]
    pub planner: PlannerKind,
}

impl ParamArgs {
    /// The validated parameters.
    pub fn params(&self) -> Result<Params, CliError> {
        let mut p = match &self.config {
            Some(path) => config_file::read(path)?,
            None => Params::default(),
        };
        macro_rules! set {
            ($($f:ident => $g:ident),*) => { $(if let Some(v) = self.$f { p.$g = v; })* };
        }
        set!(h_min => h_min, h_max => h_max, r_max => r_max, tau => tau_s, horizon => horizon, v_r => v_r,
             k1 => k1, k2 => k2, k3 => k3, v_cap => v_cap, samples => samples);
        if self.h_start.is_some() {
            p.h_start = self.h_start;
        }
        if let Some(path) = &self.power_table {
            p.power = PowerModel::read(path)?;
        }
        p.validate()?;
        Ok(p)
    }
}

/// The honest-evaluation options of METHOD.md section 11 (`study`, `run`,
/// `compare`).
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// Train/test split: the first D days train (Sigma, the trained fixed
    /// altitudes), the rest is evaluated [no split].
    #[arg(long, value_name = "D")]
    pub train_days: Option<f64>,
    /// Sigma of the forecast: full (whole record), train (training part) or
    /// online (running estimate); [full without a split, train with one].
    #[arg(long)]
    pub sigma: Option<SigmaMode>,
    /// Forecast: persistence (METHOD 4), memory (11.3, every gate's last
    /// observation), shear (13.1, a fitted power law) or gpkf (13.2, a
    /// Gaussian process filtered in time); shear and gpkf are fitted on the
    /// record (the training part with --train-days) unless --fitted gives
    /// their values [persistence; or the --fitted file's model].
    #[arg(long)]
    pub forecast: Option<ForecastModel>,
    /// Fitted values of the shear or gpkf forecast (`awe fit`'s output,
    /// TOML, or JSON when the name does not end in .toml) instead of
    /// fitting them on the record.
    #[arg(long, value_name = "FILE")]
    pub fitted: Option<PathBuf>,
    /// Paired day-block bootstrap resamples for the 95 % intervals (0 = off).
    #[arg(long, value_name = "R", default_value_t = 2000, value_parser = resamples)]
    pub bootstrap: usize,
}

impl EvalArgs {
    /// The `--fitted` file's values, read and checked against the limits.
    pub fn fitted(&self) -> Result<Option<Fitted>, CliError> {
        Ok(self.fitted.as_deref().map(config_file::read_fitted).transpose()?)
    }

    /// The evaluation options with the `--fitted` file's values, validated:
    /// the forecast is `--forecast`, else the file's model, else persistence.
    pub fn evaluation(&self, fitted: Option<Fitted>) -> Result<Evaluation, RunError> {
        let forecast = self.forecast.or(fitted.as_ref().map(Fitted::model)).unwrap_or_default();
        let e = Evaluation {
            train_days: self.train_days,
            sigma: self.sigma,
            forecast,
            bootstrap: self.bootstrap,
            sigma_given: None,
            fitted_given: fitted,
        };
        e.validate()?;
        Ok(e)
    }
}

/// `--bootstrap R`: any count that fits in `usize` (the planner checks
/// its bound, [`planner::evaluation::BOOTSTRAP_EXPECTED`]); a negative
/// integer or one beyond `usize` is refused here with the same words, so no
/// message says less than the bound.
fn resamples(text: &str) -> Result<usize, String> {
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    match text.parse::<usize>() {
        Ok(n) => Ok(n),
        Err(_) if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) => {
            Err(format!("expected {}", planner::evaluation::BOOTSTRAP_EXPECTED))
        }
        Err(e) => Err(e.to_string()),
    }
}

/// Formats an interval's start time: ISO 8601 UTC for epoch times.
pub fn format_time(t: f64) -> String {
    match date_time(t) {
        Some(dt) => dt.format("%Y-%m-%dT%H:%M:%SZ").to_string(),
        None => format!("{t}"),
    }
}

/// A record time as a UTC date, when it is one: times before 1990 are taken
/// as plain seconds from the file's own origin.
pub fn date_time(t: f64) -> Option<chrono::DateTime<chrono::Utc>> {
    if t >= 631_152_000.0 {
        chrono::DateTime::from_timestamp(t.floor() as i64, 0)
    } else {
        None
    }
}
