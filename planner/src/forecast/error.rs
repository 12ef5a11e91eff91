//! Why a forecast model cannot be fitted to a record (METHOD.md 13).

use crate::config::ConfigError;
use crate::num::Num;
use thiserror::Error;

/// A fit that cannot be made from the fitting data, or whose values (or
/// work) fall outside the limits of [`crate::config::limits`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FitError {
    /// An operating gate has no finite wind speed in the fitting data, so
    /// its climatology `M_i` (13.2) is undefined.
    #[error(
        "cannot fit the {model} forecast: operating gate {gate} ({} m) has no finite wind speed in the fitting data ({intervals} intervals), so its climatology M_{gate} is undefined",
        Num(*.height_m)
    )]
    GateWithoutValues {
        /// The model (`gpkf`).
        model: &'static str,
        /// Index of the operating gate.
        gate: usize,
        /// Its height (m).
        height_m: f64,
        /// Intervals of the fitting data.
        intervals: usize,
    },
    /// Too few finite values for a fitted quantity.
    #[error(
        "cannot fit the {model} forecast: the fitting data ({intervals} intervals x {gates} operating gates) has {found} finite wind speed(s); {what} needs at least {needed}"
    )]
    TooFewValues {
        /// The model.
        model: &'static str,
        /// What cannot be estimated (e.g. "the variance q").
        what: &'static str,
        /// Finite values found.
        found: usize,
        /// Finite values needed.
        needed: usize,
        /// Intervals of the fitting data.
        intervals: usize,
        /// Operating gates.
        gates: usize,
    },
    /// Fewer than two operating gates: no spacing to scale `l_h` by.
    #[error("cannot fit the {model} forecast: {found} operating gate(s); the length over height needs at least 2")]
    TooFewGates {
        /// The model.
        model: &'static str,
        /// Operating gates.
        found: usize,
    },
    /// A fitted value, a grid value or the fit's work outside its limit
    /// (the error names the parameter and the limit).
    #[error(transparent)]
    Config(#[from] ConfigError),
}
