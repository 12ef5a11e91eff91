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

/// Implements `name()`, `Display` and `FromStr` for a fieldless enum from
/// one list of `Variant => "name"` pairs, so that a name is written once:
/// `named!(Sensor, "sensor", "single, multiple or remote", [Single => "single", ...]);`
macro_rules! named {
    ($ty:ident, $what:literal, $expected:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        impl $ty {
            /// Every value, in documentation order.
            pub const ALL: [$ty; [$($name),+].len()] = [$($ty::$variant),+];

            /// Lower-case name used in files and on the command line.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::names::NameError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $ty::ALL.into_iter().find(|x| x.name() == s).ok_or_else(|| $crate::names::NameError::Unknown {
                    what: $what,
                    text: s.to_string(),
                    expected: $expected,
                })
            }
        }
    };
}
pub(crate) use named;
