//! Parameter files: TOML (`.toml`, any case) or JSON, UTF-8 with or without a
//! byte order mark, whose top level is a table (object) of `Params` keys:
//! missing keys keep their defaults, unknown keys are refused, and the result
//! is validated like every other parameter source. The key `power_table`
//! names a power table (METHOD.md 12) relative to the file's folder.
//!
//! The same reading serves a forecast's fitted values (`awe fit`'s output,
//! read back by `--fitted`, [`read_fitted`]): a table whose `forecast` names
//! the model (`shear` or `gpkf`) beside its values, checked against the
//! limits.

use planner::config::limits;
use planner::files::FileError;
use planner::forecast::gpkf::GpFitReport;
use planner::forecast::shear::ShearFitReport;
use planner::forecast::{Fitted, ForecastModel};
use planner::power::PowerTableError;
use planner::{ConfigError, Grid, Params};
use serde::de::DeserializeOwned;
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
    /// A key that the file's kind of table does not have.
    #[error("config file {name}: unknown key `{key}`, expected one of {expected}")]
    UnknownKey {
        /// The file.
        name: String,
        /// The key.
        key: String,
        /// The keys accepted.
        expected: String,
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
    let (name, bytes, toml) = read_bytes(path)?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse(&name, &bytes, toml, Some(base))
}

/// A file's name, bytes (at most [`limits::MAX_CONFIG_BYTES`], checked
/// before it is opened) and whether it is TOML (by its extension).
fn read_bytes(path: &Path) -> Result<(String, Vec<u8>, bool), ConfigFileError> {
    let bytes = planner::files::read_regular(path, limits::MAX_CONFIG_BYTES, "MAX_CONFIG_BYTES")
        .map_err(|source| ConfigFileError::File { source })?;
    let toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    Ok((path.display().to_string(), bytes, toml))
}

/// Reads a forecast's fitted values (`awe fit`'s TOML, or its JSON when
/// the extension is not `.toml`), as [`read`] reads parameters, and checks
/// them against the limits ([`Fitted::validate`]).
pub fn read_fitted(path: &Path) -> Result<Fitted, ConfigFileError> {
    let (name, bytes, toml) = read_bytes(path)?;
    parse_fitted(&name, &bytes, toml)
}

/// Parses and checks the bytes of a fitted-values file (TOML when `toml`).
/// The model's values are read as a table of their own (beside the
/// `forecast` key) so that every error keeps its line and column; a key
/// neither has is refused by name.
pub fn parse_fitted(name: &str, bytes: &[u8], toml: bool) -> Result<Fitted, ConfigFileError> {
    /// The `forecast` key alone (the others are read by the model's table).
    #[derive(serde::Deserialize)]
    struct Model {
        forecast: ForecastModel,
    }
    let model: Model = parse_table(name, bytes, toml)?;
    let fitted = match model.forecast {
        ForecastModel::Shear => Fitted::Shear(parse_table::<ShearFitReport>(name, bytes, toml)?),
        ForecastModel::Gpkf => Fitted::Gpkf(parse_table::<GpFitReport>(name, bytes, toml)?),
        ForecastModel::Persistence => Fitted::Persistence,
        ForecastModel::Memory => Fitted::Memory,
    };
    // The keys read are those the values write back.
    let known = serde_json::to_value(&fitted).expect("fitted values serialize");
    let keys: Vec<String> = match parse_table::<serde_json::Value>(name, bytes, toml)? {
        serde_json::Value::Object(map) => map.keys().cloned().collect(),
        _ => Vec::new(),
    };
    if let Some(key) = keys.into_iter().find(|k| known.get(k).is_none()) {
        let mut expected: Vec<&str> = known.as_object().map_or(Vec::new(), |m| m.keys().map(String::as_str).collect());
        expected.sort_unstable();
        return Err(ConfigFileError::UnknownKey { name: name.to_string(), key, expected: expected.join(", ") });
    }
    fitted.validate().map_err(|source| ConfigFileError::Invalid { name: name.to_string(), source })?;
    Ok(fitted)
}

/// The table (object) at the top of the TOML (when `toml`) or JSON text
/// of `bytes` as a `T`; errors keep line and column.
fn parse_table<T: DeserializeOwned>(name: &str, bytes: &[u8], toml: bool) -> Result<T, ConfigFileError> {
    let name_s = || name.to_string();
    let text = std::str::from_utf8(bytes).map_err(|source| ConfigFileError::NotUtf8 { name: name_s(), source })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if toml {
        return toml::from_str(text).map_err(|source| ConfigFileError::Toml { name: name_s(), source });
    }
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
    serde_json::from_str(text).map_err(json)
}

/// Parses and validates the bytes of a parameter file: TOML when `toml`,
/// else JSON. `name` names the bytes in messages. A `power_table` is read
/// relative to `base` (the file's folder); without a `base` it is refused
/// ([`ConfigError::PowerTableUnread`]). The entry point of [`read`] and of
/// the `params` fuzz target.
pub fn parse(name: &str, bytes: &[u8], toml: bool, base: Option<&Path>) -> Result<Params, ConfigFileError> {
    let name_s = || name.to_string();
    let mut params: Params = parse_table(name, bytes, toml)?;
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
