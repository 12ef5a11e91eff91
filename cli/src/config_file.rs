//! Parameter files: TOML (`.toml`, any case) or JSON, UTF-8 with or without a
//! byte order mark, whose top level is a table (object) of `Params` keys:
//! missing keys keep their defaults, unknown keys are refused, and the result
//! is validated like every other parameter source. The key `power_table`
//! names a power table (METHOD.md 12) relative to the file's folder.

use planner::config::limits;
use planner::files::FileError;
use planner::power::PowerTableError;
use planner::{ConfigError, Grid, Params};
use std::path::Path;
use thiserror::Error;

/// Why a parameter file was refused.
#[derive(Debug, Error)]
pub enum ConfigFileError {
    /// The file was not read: not there, not a regular file, or larger
    /// than [`limits::MAX_CONFIG_BYTES`] ([`planner::files`]).
    #[error("config file {source}")]
    File {
        /// Why, with the file.
        #[source]
        source: FileError,
    },
    /// The bytes are not UTF-8 text.
    #[error("config file {name}: not UTF-8 text: {source}")]
    NotUtf8 {
        /// The file.
        name: String,
        /// Where the text stops being UTF-8.
        #[source]
        source: std::str::Utf8Error,
    },
    /// TOML that does not parse into `Params` (the message has line and column).
    #[error("config file {name}: {source}")]
    Toml {
        /// The file.
        name: String,
        /// The parser's error.
        #[source]
        source: toml::de::Error,
    },
    /// JSON that does not parse into `Params` (the message has line and column).
    #[error("config file {name}: {source}")]
    Json {
        /// The file.
        name: String,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// The top level is not a table (TOML) or an object (JSON).
    #[error("config file {name}: the top level must be a table of parameter keys (a JSON object), not {found}")]
    NotATable {
        /// The file.
        name: String,
        /// What the top level is (`an array`, `a number`, ...).
        found: &'static str,
    },
    /// The file's `power_table` could not be read or checked.
    #[error("config file {name}: {source}")]
    PowerTable {
        /// The file.
        name: String,
        /// Why the table was refused (with its line and column).
        #[source]
        source: Box<PowerTableError>,
    },
    /// The parameters parse but are out of range.
    #[error("config file {name}: {source}")]
    Invalid {
        /// The file.
        name: String,
        /// The range check that failed.
        #[source]
        source: ConfigError,
    },
}

/// Reads a parameter file (TOML when the extension is `.toml` in any case,
/// else JSON): a regular file of at most [`limits::MAX_CONFIG_BYTES`], checked
/// before it is opened ([`planner::files::read_regular`]).
pub fn read(path: &Path) -> Result<Params, ConfigFileError> {
    let bytes = planner::files::read_regular(path, limits::MAX_CONFIG_BYTES, "MAX_CONFIG_BYTES")
        .map_err(|source| ConfigFileError::File { source })?;
    let name = path.display().to_string();
    let toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let base = path.parent().unwrap_or(Path::new(""));
    parse(&name, &bytes, toml, Some(base))
}

/// Parses and validates the bytes of a parameter file: TOML when `toml`,
/// else JSON. `name` names the bytes in messages. A `power_table` is read
/// relative to `base` (the file's folder); without a `base` it is refused
/// ([`ConfigError::PowerTableUnread`]). The entry point of [`read`] and of
/// the `params` fuzz target.
pub fn parse(name: &str, bytes: &[u8], toml: bool, base: Option<&Path>) -> Result<Params, ConfigFileError> {
    let name_s = || name.to_string();
    let text = std::str::from_utf8(bytes).map_err(|source| ConfigFileError::NotUtf8 { name: name_s(), source })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut params: Params = if toml {
        toml::from_str(text).map_err(|source| ConfigFileError::Toml { name: name_s(), source })?
    } else {
        let json = |source| ConfigFileError::Json { name: name_s(), source };
        // serde's derive also accepts a sequence for a struct (fields by
        // position): look at the top level first.
        let value: serde_json::Value = serde_json::from_str(text).map_err(json)?;
        let found = match value {
            serde_json::Value::Object(_) => None,
            serde_json::Value::Array(_) => Some("an array"),
            serde_json::Value::Null => Some("null"),
            serde_json::Value::Bool(_) => Some("a boolean"),
            serde_json::Value::Number(_) => Some("a number"),
            serde_json::Value::String(_) => Some("a string"),
        };
        if let Some(found) = found {
            return Err(ConfigFileError::NotATable { name: name_s(), found });
        }
        // Parsed again from the text so that errors keep line and column.
        serde_json::from_str(text).map_err(json)?
    };
    if let Some(base) = base {
        let model = std::mem::take(&mut params.power);
        params.power =
            model.resolve(base).map_err(|e| ConfigFileError::PowerTable { name: name_s(), source: Box::new(e) })?;
    }
    params.validate().map_err(|source| ConfigFileError::Invalid { name: name_s(), source })?;
    Ok(params)
}

/// The invariants of the parameter file parser, as one function over bytes:
/// called by the `params` cargo-fuzz target (`fuzz/`), by the replay of its
/// corpus and by the seeded tests. Parses `data` as TOML (`toml`) or JSON
/// with [`parse`]; accepted parameters must validate and
/// either build the grid of the default record's gates (150-1000 m every
/// 50 m) within the work limits or be refused by [`Grid::new`]
/// with an error. Panics on a violated invariant.
pub fn check_config_bytes(data: &[u8], toml: bool) -> Result<Params, ConfigFileError> {
    let result = parse("fuzz", data, toml, None);
    if let Ok(p) = &result {
        p.validate().expect("accepted parameters validate");
        let gates: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * f64::from(i)).collect();
        match Grid::new(&gates, p) {
            Ok(grid) => {
                assert!(grid.len() >= 2 && grid.len() <= limits::MAX_GATES);
                assert!(grid.max_move_m().is_finite() && grid.max_move_m() > 0.0);
                p.check_work(grid.len()).expect("a built grid is within the work limits");
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_file_keeps_defaults_and_refuses_unknown_keys() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("p.toml");
        std::fs::write(&good, "horizon = 4\nk3 = 2.0\n").unwrap();
        let p = read(&good).unwrap();
        assert_eq!(p.horizon, 4);
        assert_eq!(p.k3, 2.0);
        assert_eq!(p.k1, Params::default().k1);
        let bad = dir.path().join("q.toml");
        std::fs::write(&bad, "horizn = 4\n").unwrap();
        let e = read(&bad).unwrap_err().to_string();
        assert!(e.contains("horizn"), "{e}");
    }
}
