//! Reading a record from a file whose format is detected by content, and the
//! options and report shared by every reader.

use super::error::RecordError;
use super::options::{Format, ReadOptions, ReadReport};
use super::{csvfmt, psl, Record};
use crate::files;
use crate::limits::MAX_RECORD_BYTES;
use crate::text::{self, token, Fields};
use std::path::Path;

/// Detects the format from the first lines: a PSL file has a `WINDS` line
/// among its first three non-empty lines (or starts with a `$` separator); a
/// CSV whose header is exactly `time,height_m,speed_m_s` is long, any other
/// CSV header starting with `time` is wide.
pub fn detect(text: &str) -> Option<Format> {
    let mut lines = text.trim_start_matches('\u{feff}').lines().map(str::trim).filter(|l| !l.is_empty());
    let first: Vec<&str> = lines.by_ref().filter(|l| !l.starts_with('#')).take(3).collect();
    if first.first() == Some(&"$") || first.iter().any(|l| l.split_whitespace().next() == Some("WINDS")) {
        return Some(Format::Psl);
    }
    let header: Vec<String> =
        first.first()?.split(',').map(|f| f.trim().trim_matches('"').to_ascii_lowercase()).collect();
    match header.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["time", "height_m", "speed_m_s"] => Some(Format::LongCsv),
        ["time", ..] => Some(Format::WideCsv),
        _ => None,
    }
}

impl Record {
    /// Reads a record in any supported format (detected by content), checks it
    /// and applies the options.
    pub fn read(path: impl AsRef<Path>, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
        let path = path.as_ref();
        read_bytes(path, &read_file(path)?, opts)
    }

    /// As [`Record::read`], from text; `source` names it in messages and
    /// becomes [`Record::source`].
    pub fn parse(
        text: &str,
        source: impl AsRef<Path>,
        opts: &ReadOptions,
    ) -> Result<(Record, ReadReport), RecordError> {
        let path = source.as_ref();
        match detect(text) {
            Some(Format::WideCsv) => csvfmt::parse_wide_csv(text, path, opts),
            Some(Format::LongCsv) => csvfmt::parse_long_csv(text, path, opts),
            Some(Format::Psl) => psl::parse_psl(text, path, opts),
            // `detect` never names arrays: they are not text.
            Some(Format::Arrays) | None => {
                let (n, line) = text.lines().enumerate().find(|(_, l)| !l.trim().is_empty()).unwrap_or((0, ""));
                if line.is_empty() {
                    return Err(RecordError::Empty { path: path.to_path_buf(), reason: "the file is empty" });
                }
                Err(RecordError::UnknownFormat {
                    path: path.to_path_buf(),
                    line: n + 1,
                    column: 1,
                    text: token(line.trim()),
                })
            }
        }
    }
}

/// Reads a record from the bytes of a file in any supported format (detected
/// by content): the entry point of [`Record::read`], of the `awe` front end
/// and of the fuzz targets. `source` names the bytes in messages and becomes
/// [`Record::source`]. The bytes must be UTF-8 text (a leading byte order
/// mark is skipped) without NUL bytes, and at most
/// [`limits::MAX_RECORD_BYTES`](crate::limits::MAX_RECORD_BYTES)
/// long; an encoding error names the line and column of the bad byte.
pub fn read_bytes(
    source: impl AsRef<Path>,
    bytes: &[u8],
    opts: &ReadOptions,
) -> Result<(Record, ReadReport), RecordError> {
    let path = source.as_ref();
    Record::parse(decode(path, bytes)?, path, opts)
}

/// The bytes as UTF-8 text without a byte order mark, at most
/// [`MAX_RECORD_BYTES`] long, or a [`RecordError::Encoding`] at the first
/// bad byte (its column a whitespace field in a PSL file, a comma-separated
/// one otherwise).
pub(crate) fn decode<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a str, RecordError> {
    if bytes.len() as u64 > MAX_RECORD_BYTES {
        return Err(too_large(path, bytes.len()));
    }
    let fields = |before: &str| if detect(before) == Some(Format::Psl) { Fields::Whitespace } else { Fields::Commas };
    Ok(text::decode(path, bytes, fields)?)
}

/// Reads a wide CSV file (see [`parse_wide_csv`](super::parse_wide_csv)).
pub fn read_wide_csv(path: impl AsRef<Path>, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let path = path.as_ref();
    csvfmt::parse_wide_csv(&read_text(path)?, path, opts)
}

/// Reads a long CSV file (see [`parse_long_csv`](super::parse_long_csv)).
pub fn read_long_csv(path: impl AsRef<Path>, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let path = path.as_ref();
    csvfmt::parse_long_csv(&read_text(path)?, path, opts)
}

/// Reads a NOAA PSL profiler file (see [`parse_psl`](super::parse_psl)).
pub fn read_psl(path: impl AsRef<Path>, opts: &ReadOptions) -> Result<(Record, ReadReport), RecordError> {
    let path = path.as_ref();
    psl::parse_psl(&read_text(path)?, path, opts)
}

fn too_large(path: &Path, len: usize) -> RecordError {
    RecordError::TooLarge {
        path: path.to_path_buf(),
        line: None,
        what: "file size (bytes)",
        value: len as f64,
        limit: MAX_RECORD_BYTES,
        limit_name: "MAX_RECORD_BYTES",
    }
}

/// The bytes of a record file: a regular file of at most
/// [`MAX_RECORD_BYTES`], checked before it is opened ([`files::read_regular`]),
/// so that a FIFO or a device such as `/dev/zero` is refused at once.
pub fn read_file(path: &Path) -> Result<Vec<u8>, RecordError> {
    Ok(files::read_regular(path, MAX_RECORD_BYTES, "MAX_RECORD_BYTES")?)
}

fn read_text(path: &Path) -> Result<String, RecordError> {
    let bytes = read_file(path)?;
    decode(path, &bytes).map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_formats() {
        assert_eq!(detect("time,150,200\n0,1,2\n"), Some(Format::WideCsv));
        assert_eq!(detect("\u{feff}# comment\nTime, Height_m, Speed_m_s\n"), Some(Format::LongCsv));
        assert_eq!(detect("\r\n CTD\r\n WINDS    rev 5.1\r\n"), Some(Format::Psl));
        assert_eq!(detect("$\n CTD\n"), Some(Format::Psl));
        assert_eq!(detect("date,150\n"), None);
    }

    #[test]
    fn unknown_and_empty() {
        let e = Record::parse("\n\nfoo,bar\n", "f.txt", &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, RecordError::UnknownFormat { line: 3, column: 1, .. }), "{e}");
        assert!(e.to_string().starts_with("f.txt:3:1: unknown record format"), "{e}");
        let e = Record::parse("  \n", "f.txt", &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, RecordError::Empty { .. }), "{e}");
    }

    #[test]
    fn a_file_that_is_no_record_has_a_word_quoted_not_a_line() {
        let e = Record::parse("root:x:0:0:root:/root:/bin/bash\n", "passwd", &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(&e, RecordError::UnknownFormat { line: 1, column: 1, text, .. } if text == "root\u{2026}"),
            "{e}"
        );
        assert!(!e.to_string().contains("x:0"), "{e}");
        let e = read_wide_csv_text("date time:0:1,150\n0,1\n");
        assert!(matches!(&e, RecordError::BadHeader { column: 1, text, .. } if text == "date\u{2026}"), "{e}");
    }

    fn read_wide_csv_text(text: &str) -> RecordError {
        csvfmt::parse_wide_csv(text, Path::new("w.csv"), &ReadOptions::default()).unwrap_err()
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_before_they_are_opened() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("wind.csv");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        for (path, kind) in
            [(fifo.as_path(), "a FIFO"), (Path::new("/dev/zero"), "a device"), (dir.path(), "a directory")]
        {
            let e = Record::read(path, &ReadOptions::default()).unwrap_err();
            assert!(matches!(e, RecordError::File(files::FileError::NotRegular { .. })), "{e}");
            assert!(e.to_string().starts_with(&format!("{}: {kind}, not a regular file", path.display())), "{e}");
        }
    }

    #[test]
    fn io_error_names_file() {
        let e = Record::read("/nonexistent/wind.csv", &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, RecordError::File(files::FileError::Io { .. })));
        assert!(e.to_string().starts_with("/nonexistent/wind.csv: "), "{e}");
    }
}
