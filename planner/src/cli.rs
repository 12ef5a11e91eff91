//! Argument types and the record/parameter loading shared by the `awe`
//! subcommands. The binary only parses, calls the library and prints.

use crate::config::Params;
use crate::record::{ReadOptions, Record};
use crate::solve::PlannerKind;
use clap::Args;
use sha2::{Digest, Sha256};
use std::path::PathBuf;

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

impl RecordArgs {
    /// Reads the record and returns it with the SHA-256 of its bytes and a
    /// note of what reading did (fills, resampling) for stderr.
    pub fn load(&self) -> Result<(Record, String, Option<String>), String> {
        let opts = ReadOptions { resample_s: self.resample, fill: self.fill };
        match &self.record {
            None => {
                let r = crate::record::default_record();
                Ok((r, sha256(crate::record::DEFAULT_RECORD_CSV.as_bytes()), None))
            }
            Some(path) => {
                let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
                let (r, report) = Record::read(path, &opts).map_err(|e| e.to_string())?;
                let mut notes = Vec::new();
                if report.filled > 0 {
                    notes.push(format!("filled {} missing value(s)", report.filled));
                }
                if let Some(s) = report.resampled_from {
                    notes.push(format!("resampled from {s} s to {} s intervals", r.interval_s));
                }
                let note = (!notes.is_empty()).then(|| format!("{}: {}", path.display(), notes.join(", ")));
                Ok((r, sha256(&bytes), note))
            }
        }
    }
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
    /// Horizon solver.
    #[arg(long, default_value = "dp")]
    pub planner: PlannerKind,
}

impl ParamArgs {
    /// The validated parameters.
    pub fn params(&self) -> Result<Params, String> {
        let mut p = match &self.config {
            Some(path) => Params::from_file(path).map_err(|e| e.to_string())?,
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
        p.validate().map_err(|e| e.to_string())?;
        Ok(p)
    }
}

/// Formats an interval's start time: ISO 8601 UTC for epoch times.
pub fn format_time(t: f64) -> String {
    // Times before 1990 are taken as plain seconds from the file's own origin.
    if t >= 631_152_000.0 {
        if let Some(dt) = chrono::DateTime::from_timestamp(t.floor() as i64, 0) {
            return dt.format("%Y-%m-%dT%H:%M:%SZ").to_string();
        }
    }
    format!("{t}")
}
