//! Writing report files: the one error type of the outputs (the path kept
//! with the source) and the helpers every output uses.

use std::path::{Path, PathBuf};
use thiserror::Error;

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
