//! Errors of reading the names of sensors, objectives and planners, as given
//! on a command line, in a config file or from Python.

use crate::config::ConfigError;
use thiserror::Error;

/// A name or setting that does not parse.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum NameError {
    /// Not one of the known names.
    #[error("unknown {what} `{text}` (expected {expected})")]
    Unknown {
        /// What was named: `sensor`, `objective`, `planner`.
        what: &'static str,
        /// The text given.
        text: String,
        /// The accepted names.
        expected: &'static str,
    },
    /// A setting that is not a number.
    #[error("bad {what} `{text}` in `{given}`: not a number")]
    NotANumber {
        /// Which setting (`alpha`, `move penalty rho`).
        what: &'static str,
        /// The setting's text.
        text: String,
        /// The whole name given.
        given: String,
    },
    /// A setting given to a name that takes none.
    #[error("{what} `{name}` takes no setting (`{given}`)")]
    NoSetting {
        /// What was named.
        what: &'static str,
        /// The name.
        name: String,
        /// The whole text given.
        given: String,
    },
    /// UCB without its quantile level.
    #[error("the ucb objective needs alpha (--alpha)")]
    MissingAlpha,
    /// A setting outside its range.
    #[error(transparent)]
    Range(#[from] ConfigError),
}
