//! Files from outside: the one check of a file's kind and size that every
//! reader of the workspace makes (records, power tables, parameter files,
//! the FMU's power table), before the file is opened.
//!
//! A FIFO blocks `open()` until a writer comes, and no signal reaches a
//! thread blocked there; a device such as `/dev/zero` never ends; a
//! directory is no data. So the path's metadata is looked at first (through
//! symlinks): anything but a regular file is refused, named for what it is,
//! and so is a file larger than its limit, before a byte is read. The file
//! is then opened without blocking (a FIFO put in its place since is refused
//! again from the open file) and read up to one byte past the limit, so a
//! file that grows meanwhile is refused too.

use std::fmt;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What a path that is not a regular file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A directory.
    Directory,
    /// A FIFO (named pipe).
    Fifo,
    /// A character or block device (`/dev/zero`, a terminal, a disk).
    Device,
    /// A Unix domain socket.
    Socket,
    /// Anything else that is not a regular file.
    Other,
}

impl FileKind {
    /// The kind of a file of type `t`; `None` for a regular file.
    pub fn of(t: std::fs::FileType) -> Option<FileKind> {
        if t.is_file() {
            return None;
        }
        if t.is_dir() {
            return Some(FileKind::Directory);
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt as _;
            if t.is_fifo() {
                return Some(FileKind::Fifo);
            }
            if t.is_char_device() || t.is_block_device() {
                return Some(FileKind::Device);
            }
            if t.is_socket() {
                return Some(FileKind::Socket);
            }
        }
        Some(FileKind::Other)
    }
}

impl FileKind {
    /// What to do instead, for a stream (empty for a directory).
    fn hint(self) -> &'static str {
        match self {
            FileKind::Directory => "",
            _ => " (reading it could block or never end): regular files only; copy the data into one first",
        }
    }
}

impl fmt::Display for FileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileKind::Directory => "a directory",
            FileKind::Fifo => "a FIFO",
            FileKind::Device => "a device",
            FileKind::Socket => "a socket",
            FileKind::Other => "a special file",
        })
    }
}

/// Why a file was not read.
#[derive(Debug, Error)]
pub enum FileError {
    /// The file could not be looked at, opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The path is not a regular file (refused before it is opened).
    #[error("{}: {kind}, not a regular file{}", path.display(), kind.hint())]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// What it is.
        kind: FileKind,
    },
    /// The file is larger than its limit (refused from its size before it is
    /// read, or once the limit is passed while reading).
    #[error("{}: file size (bytes): {size} exceeds the limit of {limit} ({limit_name})", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, or the bytes read when it grew past the limit while read.
        size: u64,
        /// The limit (bytes).
        limit: u64,
        /// The limit's name in [`crate::config::limits`].
        limit_name: &'static str,
    },
}

impl FileError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            FileError::Io { path, .. } | FileError::NotRegular { path, .. } | FileError::TooLarge { path, .. } => path,
        }
    }
}

/// Checks, from its metadata and without opening it, that `path` is a
/// regular file of at most `limit` bytes; returns its size.
pub fn check_regular(path: &Path, limit: u64, limit_name: &'static str) -> Result<u64, FileError> {
    let meta = std::fs::metadata(path).map_err(|source| FileError::Io { path: path.to_path_buf(), source })?;
    if let Some(kind) = FileKind::of(meta.file_type()) {
        return Err(FileError::NotRegular { path: path.to_path_buf(), kind });
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge { path: path.to_path_buf(), size: meta.len(), limit, limit_name });
    }
    Ok(meta.len())
}

/// The bytes of the regular file `path`, at most `limit` of them
/// (`limit_name` names the limit in messages): checked by
/// [`check_regular`] before it is opened, opened without blocking, checked
/// again from the open file, and read up to one byte past the limit.
pub fn read_regular(path: &Path, limit: u64, limit_name: &'static str) -> Result<Vec<u8>, FileError> {
    let io = |source| FileError::Io { path: path.to_path_buf(), source };
    let size = check_regular(path, limit, limit_name)?;
    let mut open = std::fs::OpenOptions::new();
    open.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        // A FIFO swapped in after the check must not block the open, nor a
        // terminal become the controlling one.
        open.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = open.open(path).map_err(io)?;
    if let Some(kind) = FileKind::of(file.metadata().map_err(io)?.file_type()) {
        return Err(FileError::NotRegular { path: path.to_path_buf(), kind });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge { path: path.to_path_buf(), size: bytes.len() as u64, limit, limit_name });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_files_are_read_within_their_limit() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.csv");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_regular(&f, 10, "TEN").unwrap(), b"0123456789");
        let e = read_regular(&f, 9, "NINE").unwrap_err();
        assert!(matches!(e, FileError::TooLarge { size: 10, limit: 9, .. }), "{e}");
        assert_eq!(e.to_string(), format!("{}: file size (bytes): 10 exceeds the limit of 9 (NINE)", f.display()));
        let e = read_regular(&dir.path().join("none.csv"), 10, "TEN").unwrap_err();
        assert!(matches!(&e, FileError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound), "{e}");
        assert_eq!(e.path(), dir.path().join("none.csv"));
    }

    #[test]
    fn a_directory_is_refused_by_kind() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_regular(dir.path(), 10, "TEN").unwrap_err();
        assert!(matches!(e, FileError::NotRegular { kind: FileKind::Directory, .. }), "{e}");
        assert_eq!(e.to_string(), format!("{}: a directory, not a regular file", dir.path().display()));
    }

    #[cfg(unix)]
    #[test]
    fn fifos_and_devices_are_refused_before_they_are_opened() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("wind.fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        // Opening this FIFO for reading would block for ever: the test ends
        // only if the check refuses it first.
        let e = read_regular(&fifo, 10, "TEN").unwrap_err();
        assert!(matches!(e, FileError::NotRegular { kind: FileKind::Fifo, .. }), "{e}");
        assert!(e.to_string().starts_with(&format!("{}: a FIFO, not a regular file", fifo.display())), "{e}");
        // A symlink to it is the FIFO.
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        assert!(matches!(read_regular(&link, 10, "TEN"), Err(FileError::NotRegular { kind: FileKind::Fifo, .. })));
        // `/dev/zero` never ends: refused by kind, with no byte read.
        let e = read_regular(Path::new("/dev/zero"), u64::MAX - 1, "BIG").unwrap_err();
        assert!(matches!(e, FileError::NotRegular { kind: FileKind::Device, .. }), "{e}");
        assert_eq!(
            e.to_string(),
            "/dev/zero: a device, not a regular file (reading it could block or never end): \
             regular files only; copy the data into one first"
        );
    }
}
