//! Errors of the report-producing runs (study, compare, scale) and of writing
//! their files, with the one file helper they share.

use crate::config::ConfigError;
use crate::solve::SolveError;
use std::path::{Path, PathBuf};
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
}

/// Why a report file could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// Creating a folder or writing a file failed.
    #[error("writing {}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// Drawing a figure failed.
    #[error("drawing {}: {source}", path.display())]
    Figure {
        /// The figure's file.
        path: PathBuf,
        /// What the plotting library said.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Creates `dir` (and its parents) if missing.
pub fn create_dir(dir: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io { path: dir.to_path_buf(), source })
}

/// Writes `bytes` to `path`.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    std::fs::write(path, bytes).map_err(|source| ReportError::Io { path: path.to_path_buf(), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn io_errors_keep_the_path_and_the_source() {
        let dir = tempfile::tempdir().unwrap();
        let blocker = dir.path().join("file");
        std::fs::write(&blocker, b"x").unwrap();
        let e = create_dir(&blocker.join("sub")).unwrap_err();
        assert!(e.to_string().contains("file/sub"), "{e}");
        assert!(std::error::Error::source(&e).is_some());
        let e = write_file(&blocker.join("a.csv"), b"").unwrap_err();
        assert!(matches!(&e, ReportError::Io { path, .. } if path.ends_with("a.csv")), "{e}");
    }
}
