//! Reading text files: bytes as UTF-8 text (with the line and column of the
//! first bad byte), the data lines of a CSV text split into fields, and the
//! excerpts of a file that messages quote.
//!
//! The one home of what the record readers ([`crate::record`]) and the power
//! table ([`crate::power::table`]) share, so that both count lines and
//! columns alike: a line is 1-based, a column is the 1-based field (the
//! comma-separated field of a CSV line, the whitespace-separated field of a
//! PSL line), in the `file:line:column: message` form that editors and
//! terminals turn into links.

use std::path::{Path, PathBuf};
use thiserror::Error;

/// Longest excerpt of a file quoted in a message (characters); longer text
/// is cut there and ends with an ellipsis.
pub const EXCERPT_CHARS: usize = 40;

/// Longest token quoted from the first field of a file that may be no
/// record or table at all (characters): see `token`.
pub const TOKEN_CHARS: usize = 16;

/// The bytes of a file are not UTF-8 text, or hold a NUL byte.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}:{line}:{column}: byte 0x{byte:02X} at offset {offset}: {reason}; save the file as UTF-8 text", path.display())]
pub struct EncodingError {
    /// The file.
    pub path: PathBuf,
    /// Line of the bad byte (1-based).
    pub line: usize,
    /// Field of the bad byte (1-based, as for every other error).
    pub column: usize,
    /// Byte offset in the file (0-based).
    pub offset: usize,
    /// The bad byte.
    pub byte: u8,
    /// What the byte suggests (UTF-16, Latin-1, binary data).
    pub reason: &'static str,
}

/// How the fields of a line are separated, which says in which field
/// (column) a bad byte lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fields {
    /// Comma-separated (CSV).
    Commas,
    /// Separated by runs of whitespace (a NOAA PSL profiler file).
    Whitespace,
}

/// The bytes as UTF-8 text without a byte order mark, or an
/// [`EncodingError`] at the first bad byte; `fields` is told the valid text
/// before that byte and says how its fields are separated.
pub(crate) fn decode<'a>(
    path: &Path,
    bytes: &'a [u8],
    fields: impl FnOnce(&str) -> Fields,
) -> Result<&'a str, EncodingError> {
    let all_len = bytes.len();
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let (bad, reason) = match std::str::from_utf8(bytes) {
        Ok(text) => match text.bytes().position(|b| b == 0) {
            None => return Ok(text),
            Some(at) => (at, "a NUL byte (UTF-16 text or binary data?)"),
        },
        Err(e) => {
            let at = e.valid_up_to();
            let reason = if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
                "a UTF-16 byte order mark: the file is UTF-16 text"
            } else {
                "not UTF-8 (Latin-1 or another 8-bit encoding?)"
            };
            (at, reason)
        }
    };
    // Everything before the bad byte is valid UTF-8 without NUL.
    let before = std::str::from_utf8(&bytes[..bad]).unwrap_or("");
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let in_line = &before[line_start..];
    // The column is a field number, as in every other error.
    let column = if fields(before) == Fields::Whitespace {
        let fields = in_line.split_whitespace().count();
        if in_line.is_empty() || in_line.ends_with(char::is_whitespace) {
            fields + 1
        } else {
            fields
        }
    } else {
        in_line.matches(',').count() + 1
    };
    Err(EncodingError {
        path: path.to_path_buf(),
        line: before.matches('\n').count() + 1,
        column,
        offset: bad + all_len - bytes.len(),
        byte: bytes[bad],
        reason,
    })
}

/// The data lines of a CSV text, with their 1-based line numbers, split into
/// trimmed fields (surrounding double quotes removed). Counting lines here,
/// rather than in a general CSV parser, keeps the numbers exact across blank
/// and comment lines; the files hold numbers and times, so quoted commas are
/// not supported.
pub(crate) struct Rows<'a> {
    lines: std::iter::Enumerate<std::str::Split<'a, char>>,
}

impl<'a> Rows<'a> {
    pub(crate) fn new(text: &'a str) -> Rows<'a> {
        Rows { lines: text.trim_start_matches('\u{feff}').split('\n').enumerate() }
    }

    pub(crate) fn next_row(&mut self) -> Option<(usize, Vec<&'a str>)> {
        for (n, line) in self.lines.by_ref() {
            let line = line.trim();
            if !line.is_empty() && !line.starts_with('#') {
                let fields = line.split(',').map(|f| f.trim().trim_matches('"').trim()).collect();
                return Some((n + 1, fields));
            }
        }
        None
    }
}

/// The text of a file quoted in a message: control characters escaped, cut
/// after [`EXCERPT_CHARS`] characters with an ellipsis, so that a message
/// never carries a whole 10 MB field or raw NUL bytes.
pub(crate) fn excerpt(text: &str) -> String {
    let mut out = String::new();
    for (n, c) in text.chars().enumerate() {
        if n == EXCERPT_CHARS {
            out.push('\u{2026}');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// The start of the first field of a file that is not what it was read as
/// (a header that is no record's or table's), as a message quotes it: at
/// most [`TOKEN_CHARS`] letters, digits and `_ - . +`, cut at the first
/// other character with an ellipsis. A file named by mistake
/// (`/etc/passwd` as a power table) never has a line quoted, only a word
/// (`root…`).
pub(crate) fn token(text: &str) -> String {
    let mut out = String::new();
    for (n, c) in text.chars().enumerate() {
        if n == TOKEN_CHARS || !(c.is_alphanumeric() || "_-.+".contains(c)) {
            out.push('\u{2026}');
            break;
        }
        out.push(c);
    }
    out
}
