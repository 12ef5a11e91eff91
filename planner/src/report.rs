//! The error of the report-producing runs (study, compare, scale).

use crate::config::ConfigError;
use crate::forecast::FitError;
use crate::num::Num;
use crate::solve::SolveError;
use thiserror::Error;

/// Why a study, comparison or scaling run could not run.
#[derive(Debug, Error)]
pub enum RunError {
    /// Bad parameters, or parameters that do not fit the record.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A planner failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The forecast model cannot be fitted to the record (METHOD.md 13).
    #[error(transparent)]
    Fit(#[from] FitError),
    /// The export limit is invalid or does not fit the record (METHOD.md 14).
    #[error(transparent)]
    ExportLimit {
        /// Why.
        #[from]
        source: crate::cap::CapError,
    },
    /// An option of the run itself is out of range.
    #[error("option `{name}` = {value}: expected {expected}")]
    Option {
        /// The option, as on the command line.
        name: &'static str,
        /// Its value as given.
        value: String,
        /// What is accepted.
        expected: &'static str,
    },
    /// An option asks for more work than its limit allows.
    #[error("option `{name}` = {value}: {what} is {}, above the limit of {limit}", Num(*.count))]
    Limit {
        /// The option, as on the command line.
        name: &'static str,
        /// Its value as given.
        value: String,
        /// What is counted.
        what: &'static str,
        /// The count it asks for (an `f64`, since it may exceed every integer type).
        count: f64,
        /// The largest accepted count.
        limit: u64,
    },
}
