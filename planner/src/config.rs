//! Plant, forecast and planning parameters (METHOD.md section 1), with their
//! defaults and validation. One [`Params`] value configures every part of the
//! chain: the planner, the season simulator, the study and the FMU.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A parameter value outside its valid range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// A single parameter is out of range.
    #[error("parameter `{name}` = {value}: {reason}")]
    Invalid {
        /// Parameter name, as in the config file and CLI.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// The altitude bounds are inconsistent.
    #[error("h_min = {h_min} m must be below h_max = {h_max} m")]
    Bounds {
        /// Lower bound (m).
        h_min: f64,
        /// Upper bound (m).
        h_max: f64,
    },
    /// Fewer than two record gates fall within `[h_min, h_max]`.
    #[error("only {found} record gate(s) lie within [{h_min}, {h_max}] m; at least two are needed")]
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
        "record interval is {record_s} s but the planning interval tau is {tau_s} s (resample the record or set tau)"
    )]
    Interval {
        /// Record interval (s).
        record_s: f64,
        /// Planning interval (s).
        tau_s: f64,
    },
    /// A config file could not be read or parsed.
    #[error("config file {path}: {message}")]
    File {
        /// The file.
        path: String,
        /// Parser message (with line and column where the parser gives them).
        message: String,
    },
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
        }
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::Invalid { name, value, reason: "must be finite and > 0" })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::Invalid { name, value, reason: "must be finite and >= 0" })
    }
}

impl Params {
    /// Largest altitude change per interval (m): `r_max * tau`.
    pub fn max_move_m(&self) -> f64 {
        self.r_max * 1000.0 * self.tau_s / 60.0
    }

    /// Checks every parameter against its valid range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        non_negative("h_min", self.h_min)?;
        positive("h_max", self.h_max)?;
        if self.h_min >= self.h_max {
            return Err(ConfigError::Bounds { h_min: self.h_min, h_max: self.h_max });
        }
        positive("r_max", self.r_max)?;
        positive("tau_s", self.tau_s)?;
        if self.horizon == 0 {
            return Err(ConfigError::Invalid { name: "horizon", value: 0.0, reason: "must be at least 1 interval" });
        }
        positive("v_r", self.v_r)?;
        non_negative("k1", self.k1)?;
        non_negative("k2", self.k2)?;
        non_negative("k3", self.k3)?;
        positive("v_cap", self.v_cap)?;
        if self.samples == 0 {
            return Err(ConfigError::Invalid { name: "samples", value: 0.0, reason: "must be at least 1" });
        }
        if let Some(h) = self.h_start {
            if !(h.is_finite() && h >= self.h_min && h <= self.h_max) {
                return Err(ConfigError::Invalid {
                    name: "h_start",
                    value: h,
                    reason: "must lie within [h_min, h_max]",
                });
            }
        }
        Ok(())
    }

    /// Refuses a record interval (s) other than the planning interval `tau`.
    pub fn check_interval(&self, record_s: f64) -> Result<(), ConfigError> {
        if (record_s - self.tau_s).abs() > 1e-6 {
            return Err(ConfigError::Interval { record_s, tau_s: self.tau_s });
        }
        Ok(())
    }

    /// Reads a TOML (`.toml`) or JSON (any other extension) parameter file;
    /// missing keys keep their defaults, unknown keys are refused.
    pub fn from_file(path: &std::path::Path) -> Result<Params, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::File { path: path.display().to_string(), message: e.to_string() })?;
        let err = |message: String| ConfigError::File { path: path.display().to_string(), message };
        let params: Params = if path.extension().is_some_and(|e| e == "toml") {
            toml::from_str(&text).map_err(|e| err(e.to_string()))?
        } else {
            serde_json::from_str(&text).map_err(|e| err(e.to_string()))?
        };
        params.validate()?;
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        ];
        for (p, word) in cases {
            let e = p.validate().unwrap_err().to_string();
            assert!(e.contains(word), "{e} should mention {word}");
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

    #[test]
    fn toml_file_keeps_defaults_and_refuses_unknown_keys() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("p.toml");
        std::fs::write(&good, "horizon = 4\nk3 = 2.0\n").unwrap();
        let p = Params::from_file(&good).unwrap();
        assert_eq!(p.horizon, 4);
        assert_eq!(p.k3, 2.0);
        assert_eq!(p.k1, Params::default().k1);
        let bad = dir.path().join("q.toml");
        std::fs::write(&bad, "horizn = 4\n").unwrap();
        let e = Params::from_file(&bad).unwrap_err().to_string();
        assert!(e.contains("horizn"), "{e}");
    }
}
