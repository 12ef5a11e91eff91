//! The power surface as a table (METHOD.md section 12): the file format,
//! its validation, and the bilinear interpolation of `P_gen(v, h)`.
//!
//! A table is a CSV file, UTF-8: the header `v_m_s` then one column per
//! height in m above ground, strictly increasing; then one row per wind
//! speed in m/s, strictly increasing and `>= 0`, with `P_gen` in kW at each
//! height (finite; negative for a system that consumes power to stay
//! aloft). Fields are trimmed; blank lines and lines starting with `#` are
//! skipped, as in records. Every error names the line and the column (the
//! comma-separated field) in the `file:line:column: message` form; a table
//! given as arrays names the cell as if it were the file
//! [`PowerTable::to_csv`] writes (row `r`, column `c` of the values at line
//! `r + 2`, column `c + 2`).
//!
//! Here the table, its reading and checks and its evaluation; its errors
//! are `error`'s ([`PowerTableError`]), the interpolation's steps
//! `interp`'s.

use crate::files;
use crate::limits::{
    MAX_ALTITUDE_M, MAX_SPEED_M_S, MAX_TABLE_BYTES, MAX_TABLE_HEIGHTS, MAX_TABLE_POWER_KW, MAX_TABLE_SPEEDS,
};
use crate::num::Num;
use crate::text::{self, excerpt, token, Fields, Rows};
use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use std::path::Path;

mod error;
mod interp;

pub use error::PowerTableError;
use error::{bad_value, no_heights, not_increasing, too_few, too_many_heights, too_many_speeds};
use interp::{lerp, Bracket, SpeedIndex};

/// The first header field of a table.
pub const SPEED_COLUMN: &str = "v_m_s";

/// `P_gen(v, h)` on a grid of speeds x heights (METHOD.md section 12),
/// validated: speeds and heights strictly increasing within their limits,
/// at least two speeds and one height, every value finite within
/// [`MAX_TABLE_POWER_KW`].
#[derive(Debug, Clone, PartialEq)]
pub struct PowerTable {
    /// Where the table came from (a path, or a description of arrays).
    pub path: String,
    /// SHA-256 of the file's bytes (hex); of [`PowerTable::to_csv`]'s text
    /// for a table given as arrays.
    pub sha256: String,
    speeds: Vec<f64>,
    heights: Vec<f64>,
    /// Row-major: `values[r * heights.len() + c]` at speed `r`, height `c`.
    values: Vec<f64>,
    /// Where to start looking for a speed's row (derived from `speeds`).
    index: SpeedIndex,
}

/// SHA-256 of bytes, as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().fold(String::with_capacity(64), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// A table's `P_gen(., h)` at one height: the two neighbouring columns and
/// the weight of the upper one, computed once per gate.
#[derive(Debug, Clone, Copy)]
pub struct TableColumn<'a> {
    table: &'a PowerTable,
    at: Bracket,
}

impl TableColumn<'_> {
    /// `P_gen(v, h)` (kW): first in `v` at the two neighbouring heights,
    /// then in `h` (METHOD.md section 12's `lerp_h(lerp_v(...))`).
    #[inline]
    pub fn p_gen(&self, v: f64) -> f64 {
        let t = self.table;
        let b = Bracket::found(&t.speeds, v, |xs, x| t.index.first_above(xs, x));
        let at = |c: usize| lerp(t.value(b.i0, c), t.value(b.i1, c), b.t);
        let low = at(self.at.i0);
        if self.at.t == 0.0 {
            low
        } else {
            lerp(low, at(self.at.i1), self.at.t)
        }
    }
}

impl PowerTable {
    /// A table from its grid and values (row-major, `values[r * heights.len()
    /// + c]`), checked as a file is; `path` names it in messages. Its
    /// `sha256` is that of [`PowerTable::to_csv`]'s text.
    pub fn from_arrays(
        path: &str,
        speeds: Vec<f64>,
        heights: Vec<f64>,
        values: Vec<f64>,
    ) -> Result<PowerTable, PowerTableError> {
        let name = || path.to_string();
        if heights.len() > MAX_TABLE_HEIGHTS {
            return Err(too_many_heights(path, 1, MAX_TABLE_HEIGHTS + 2));
        }
        if speeds.len() > MAX_TABLE_SPEEDS {
            return Err(too_many_speeds(path, MAX_TABLE_SPEEDS + 2));
        }
        if heights.is_empty() {
            return Err(no_heights(path, 1));
        }
        if values.len() != speeds.len().saturating_mul(heights.len()) {
            return Err(PowerTableError::Shape {
                name: name(),
                speeds: speeds.len(),
                heights: heights.len(),
                values: values.len(),
            });
        }
        for (c, &h) in heights.iter().enumerate() {
            let text = Num(h).to_string();
            check_height(path, 1, c + 2, &text, Some(h), c.checked_sub(1).map(|p| heights[p]))?;
        }
        let width = heights.len();
        for (r, &v) in speeds.iter().enumerate() {
            check_speed(path, r + 2, &Num(v).to_string(), Some(v), r.checked_sub(1).map(|p| speeds[p]))?;
            for c in 0..width {
                let p = values[r * width + c];
                check_power(path, r + 2, c + 2, &Num(p).to_string(), Some(p))?;
            }
        }
        if speeds.len() < 2 {
            return Err(too_few(path, speeds.len() + 2, speeds.len()));
        }
        let norm = |x: Vec<f64>| x.into_iter().map(|v| v + 0.0).collect::<Vec<f64>>();
        let speeds = norm(speeds);
        let mut t = PowerTable {
            path: name(),
            sha256: String::new(),
            index: SpeedIndex::new(&speeds),
            speeds,
            heights: norm(heights),
            values: norm(values),
        };
        t.sha256 = sha256_hex(t.to_csv().as_bytes());
        Ok(t)
    }

    /// Parses a table's bytes; `path` names it in messages and in the table.
    pub fn parse(path: &str, bytes: &[u8]) -> Result<PowerTable, PowerTableError> {
        if bytes.len() as u64 > MAX_TABLE_BYTES {
            return Err(PowerTableError::TooLarge { name: path.to_string(), limit: MAX_TABLE_BYTES });
        }
        let text = text::decode(Path::new(path), bytes, |_| Fields::Commas)
            .map_err(|source| PowerTableError::Encoding { source })?;
        let mut rows = Rows::new(text);
        let (hl, header) = rows.next_row().ok_or_else(|| PowerTableError::Empty { name: path.to_string() })?;
        let first = header[0];
        if !first.eq_ignore_ascii_case(SPEED_COLUMN) {
            return Err(PowerTableError::BadHeader {
                name: path.to_string(),
                line: hl,
                column: 1,
                text: token(first),
                reason: "expected `v_m_s` as the first column (the wind speed in m/s)",
            });
        }
        if header.len() > MAX_TABLE_HEIGHTS + 1 {
            return Err(too_many_heights(path, hl, MAX_TABLE_HEIGHTS + 2));
        }
        if header.len() < 2 {
            return Err(no_heights(path, hl));
        }
        let mut heights = Vec::with_capacity(header.len() - 1);
        for (c, text) in header.iter().enumerate().skip(1) {
            let h = check_height(path, hl, c + 1, text, text.parse().ok(), heights.last().copied())?;
            heights.push(h);
        }
        let width = header.len();
        let (mut speeds, mut values) = (Vec::new(), Vec::new());
        let mut last_line = hl;
        while let Some((line, row)) = rows.next_row() {
            last_line = line;
            if speeds.len() == MAX_TABLE_SPEEDS {
                return Err(too_many_speeds(path, line));
            }
            if row.len() != width {
                return Err(PowerTableError::Ragged {
                    name: path.to_string(),
                    line,
                    column: row.len().min(width) + 1,
                    expected: width,
                    found: row.len(),
                });
            }
            speeds.push(check_speed(path, line, row[0], row[0].parse().ok(), speeds.last().copied())?);
            for (c, text) in row.iter().enumerate().skip(1) {
                values.push(check_power(path, line, c + 1, text, text.parse().ok())?);
            }
        }
        if speeds.len() < 2 {
            return Err(too_few(path, last_line + 1, speeds.len()));
        }
        Ok(PowerTable {
            path: path.to_string(),
            sha256: sha256_hex(bytes),
            index: SpeedIndex::new(&speeds),
            speeds,
            heights,
            values,
        })
    }

    /// Reads a table file: a regular file of at most [`MAX_TABLE_BYTES`],
    /// checked before it is opened ([`files::read_regular`]).
    pub fn read(path: impl AsRef<Path>) -> Result<PowerTable, PowerTableError> {
        let path = path.as_ref();
        let bytes = files::read_regular(path, MAX_TABLE_BYTES, "limits::MAX_TABLE_BYTES")
            .map_err(|source| PowerTableError::File { source })?;
        PowerTable::parse(&path.display().to_string(), &bytes)
    }

    /// The table as CSV, every number in the shortest form that reads back
    /// to the same `f64`: reading the text gives back this table.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(SPEED_COLUMN);
        for h in &self.heights {
            let _ = write!(s, ",{h}");
        }
        s.push('\n');
        for (r, v) in self.speeds.iter().enumerate() {
            let _ = write!(s, "{v}");
            for p in self.row(r) {
                let _ = write!(s, ",{p}");
            }
            s.push('\n');
        }
        s
    }

    /// Wind speeds of the rows (m/s), strictly increasing.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// Heights of the columns (m), strictly increasing.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// All values, row-major (`values[r * heights.len() + c]`, kW).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values of speed row `r` (kW), one per height.
    pub fn row(&self, r: usize) -> &[f64] {
        let w = self.heights.len();
        &self.values[r * w..(r + 1) * w]
    }

    #[inline]
    fn value(&self, r: usize, c: usize) -> f64 {
        self.values[r * self.heights.len() + c]
    }

    /// `P_gen(., h)` at height `h` (m), for evaluating many speeds there.
    pub fn column(&self, h: f64) -> TableColumn<'_> {
        TableColumn { table: self, at: Bracket::of(&self.heights, h) }
    }

    /// `P_gen(v, h)` (kW) by METHOD.md section 12's bilinear interpolation.
    pub fn p_gen(&self, v: f64, h: f64) -> f64 {
        self.column(h).p_gen(v)
    }
}

/// A header height: a number within `[0, MAX_ALTITUDE_M]`, above `previous`.
fn check_height(
    path: &str,
    line: usize,
    column: usize,
    text: &str,
    parsed: Option<f64>,
    previous: Option<f64>,
) -> Result<f64, PowerTableError> {
    let h = parsed.filter(|h| (0.0..=MAX_ALTITUDE_M).contains(h)).ok_or_else(|| PowerTableError::BadHeader {
        name: path.to_string(),
        line,
        column,
        text: excerpt(text),
        reason: "expected a height in m above ground (a number within [0, 20000], limits::MAX_ALTITUDE_M)",
    })?;
    match previous {
        Some(p) if h <= p => Err(not_increasing(path, line, column, text, "height", p)),
        _ => Ok(h + 0.0),
    }
}

/// A row's speed: a number within `[0, MAX_SPEED_M_S]`, above `previous`.
fn check_speed(
    path: &str,
    line: usize,
    text: &str,
    parsed: Option<f64>,
    previous: Option<f64>,
) -> Result<f64, PowerTableError> {
    let v = parsed
        .filter(|v| (0.0..=MAX_SPEED_M_S).contains(v))
        .ok_or_else(|| bad_value(path, line, 1, text, "a wind speed in m/s within [0, 120] (limits::MAX_SPEED_M_S)"))?;
    match previous {
        Some(p) if v <= p => Err(not_increasing(path, line, 1, text, "speed", p)),
        _ => Ok(v + 0.0),
    }
}

/// A cell: a finite power in kW within `[-MAX_TABLE_POWER_KW, MAX_TABLE_POWER_KW]`.
fn check_power(
    path: &str,
    line: usize,
    column: usize,
    text: &str,
    parsed: Option<f64>,
) -> Result<f64, PowerTableError> {
    parsed.filter(|p| p.abs() <= MAX_TABLE_POWER_KW).map(|p| p + 0.0).ok_or_else(|| {
        bad_value(path, line, column, text, "a finite power in kW within [-1e9, 1e9] (limits::MAX_TABLE_POWER_KW)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::FileError;

    fn parse(text: &str) -> Result<PowerTable, PowerTableError> {
        PowerTable::parse("t.csv", text.as_bytes())
    }

    fn at(e: &PowerTableError) -> (usize, usize) {
        match *e {
            PowerTableError::BadHeader { line, column, .. }
            | PowerTableError::Ragged { line, column, .. }
            | PowerTableError::BadValue { line, column, .. }
            | PowerTableError::NotIncreasing { line, column, .. }
            | PowerTableError::TooMany { line, column, .. }
            | PowerTableError::TooFewSpeeds { line, column, .. } => (line, column),
            _ => panic!("no location: {e}"),
        }
    }

    #[test]
    fn reads_and_interpolates_in_the_order_of_section_12() {
        let t = parse("# a comment\nv_m_s, 100, 300\n0,0,0\n10,100,300\n20,50,-10\n").unwrap();
        assert_eq!(t.speeds(), [0.0, 10.0, 20.0]);
        assert_eq!(t.heights(), [100.0, 300.0]);
        assert_eq!(t.row(2), [50.0, -10.0]);
        // grid points exactly
        assert_eq!(t.p_gen(10.0, 300.0), 300.0);
        // in v at both heights, then in h: lerp(lerp(0,100,.5), lerp(0,300,.5), .25)
        assert_eq!(t.p_gen(5.0, 150.0), 50.0 + (150.0 - 50.0) * 0.25);
        // outside: the end row and the end column
        assert_eq!(t.p_gen(25.0, 300.0), -10.0);
        assert_eq!(t.p_gen(25.0, 1000.0), -10.0);
        assert_eq!(t.p_gen(15.0, 50.0), 75.0);
        assert!(t.p_gen(f64::NAN, 150.0).is_nan());
        assert_eq!(t.sha256, sha256_hex(b"# a comment\nv_m_s, 100, 300\n0,0,0\n10,100,300\n20,50,-10\n"));
        // one column: no height dependence
        let one = parse("v_m_s,200\n0,0\n10,10\n").unwrap();
        assert_eq!(one.p_gen(5.0, 0.0), one.p_gen(5.0, 5000.0));
        assert_eq!(one.p_gen(5.0, 200.0), 5.0);
    }

    #[test]
    fn csv_and_arrays_round_trip() {
        let t = parse("v_m_s,100,300\n0,0,-0\n10,100.5,300\n").unwrap();
        let back = parse(&t.to_csv()).unwrap();
        assert_eq!((back.speeds(), back.heights(), back.values()), (t.speeds(), t.heights(), t.values()));
        assert_eq!(back.values()[1].to_bits(), 0.0f64.to_bits(), "-0 is read as 0");
        let a = PowerTable::from_arrays("a", t.speeds().to_vec(), t.heights().to_vec(), t.values().to_vec()).unwrap();
        assert_eq!(a.values(), t.values());
        assert_eq!(a.sha256, sha256_hex(t.to_csv().as_bytes()));
    }

    #[test]
    fn bad_tables_name_line_and_column() {
        let many_rows: String = "v_m_s,100\n".to_string()
            + &(0..=MAX_TABLE_SPEEDS).map(|i| format!("{},1\n", i as f64 * 0.1)).collect::<String>();
        let many_cols = "v_m_s".to_string() + &(0..=MAX_TABLE_HEIGHTS).map(|i| format!(",{i}")).collect::<String>();
        let cases: Vec<(String, (usize, usize), &str)> = vec![
            ("speed,100\n0,1\n1,2\n".into(), (1, 1), "`v_m_s`"),
            ("v_m_s,100,high\n0,1,1\n1,2,2\n".into(), (1, 3), "bad power table header field `high`"),
            ("v_m_s,100,100\n0,1,1\n1,2,2\n".into(), (1, 3), "height `100` is not above"),
            ("v_m_s,300,100\n0,1,1\n1,2,2\n".into(), (1, 3), "heights must be strictly increasing"),
            ("v_m_s\n0\n1\n".into(), (1, 2), "at least one height"),
            ("v_m_s,100\n0,1\n0,2\n".into(), (3, 1), "speed `0` is not above the previous one (0)"),
            ("v_m_s,100\n2,1\n1,2\n".into(), (3, 1), "speeds must be strictly increasing"),
            ("v_m_s,100\n0,1\n1,NaN\n".into(), (3, 2), "bad value `NaN`: expected a finite power"),
            ("v_m_s,100\n0,1\n1,inf\n".into(), (3, 2), "finite power"),
            ("v_m_s,100\n-1,1\n1,2\n".into(), (2, 1), "a wind speed in m/s"),
            ("v_m_s,100,200\n0,1,1\n1,2\n".into(), (3, 3), "expected 3 fields"),
            ("v_m_s,100,200\n0,1,1\n1,2,\n".into(), (3, 3), "bad value ``"),
            ("v_m_s,100\n0,1\n".into(), (3, 1), "1 speed row(s); a power table needs at least two"),
            (many_rows, (MAX_TABLE_SPEEDS + 2, 1), "more than 256 speeds (rows)"),
            (many_cols + "\n0,1\n", (1, MAX_TABLE_HEIGHTS + 2), "more than 64 heights (columns)"),
        ];
        for (text, want, words) in cases {
            let e = parse(&text).unwrap_err();
            assert_eq!(at(&e), want, "{:?}: {e}", &text[..text.len().min(60)]);
            let msg = e.to_string();
            assert!(msg.starts_with(&format!("t.csv:{}:{}: ", want.0, want.1)), "{msg}");
            assert!(msg.contains(words), "{msg} should say {words}");
        }
        assert!(matches!(parse("\n# only a comment\n"), Err(PowerTableError::Empty { .. })));
        let e = PowerTable::parse("t.csv", b"v_m_s,100\n0,1\n\xff,2\n").unwrap_err();
        assert!(e.to_string().contains("t.csv:3:1: byte 0xFF"), "{e}");
        let e = PowerTable::read("/nonexistent/kite.csv").unwrap_err();
        assert!(e.to_string().starts_with("power table /nonexistent/kite.csv: "), "{e}");
    }

    #[test]
    fn a_file_that_is_no_table_has_a_word_quoted_not_a_line() {
        // The first line of /etc/passwd, as a table named by mistake.
        let e = PowerTable::parse("passwd", b"root:x:0:0:root:/root:/bin/bash\nbin:x:1:1::/:\n").unwrap_err();
        assert!(
            matches!(&e, PowerTableError::BadHeader { line: 1, column: 1, text, .. } if text == "root\u{2026}"),
            "{e}"
        );
        assert!(!e.to_string().contains("x:0"), "{e}");
        // At most TOKEN_CHARS characters of a long word, control characters never.
        let e = PowerTable::parse("t", format!("{}\n", "w".repeat(100)).as_bytes()).unwrap_err();
        let quoted = format!("`{}\u{2026}`", "w".repeat(crate::record::TOKEN_CHARS));
        assert!(e.to_string().contains(&quoted), "{e}");
        let e = PowerTable::parse("t", b"speed\x1b[2J,100\n").unwrap_err();
        assert!(e.to_string().contains("`speed\u{2026}`"), "{e}");
        // A file that is a table has its bad cells quoted as before.
        let e = PowerTable::parse("t", b"v_m_s,100\n0,1\n1,abc def\n").unwrap_err();
        assert!(e.to_string().contains("bad value `abc def`"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_before_they_are_opened() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("kite.csv");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        for (path, kind) in
            [(fifo.as_path(), "a FIFO"), (Path::new("/dev/zero"), "a device"), (dir.path(), "a directory")]
        {
            let e = PowerTable::read(path).unwrap_err();
            assert!(matches!(e, PowerTableError::File { source: FileError::NotRegular { .. } }), "{e}");
            let want = format!("power table {}: {kind}, not a regular file", path.display());
            assert!(e.to_string().starts_with(&want), "{e}");
        }
        let big = dir.path().join("big.csv");
        std::fs::write(&big, vec![b'#'; MAX_TABLE_BYTES as usize + 1]).unwrap();
        let e = PowerTable::read(&big).unwrap_err();
        assert!(matches!(e, PowerTableError::File { source: FileError::TooLarge { .. } }), "{e}");
        assert!(e.to_string().ends_with("1048577 exceeds the limit of 1048576 (limits::MAX_TABLE_BYTES)"), "{e}");
    }

    #[test]
    fn arrays_are_checked_like_files() {
        let ok = |s: Vec<f64>, h: Vec<f64>, v: Vec<f64>| PowerTable::from_arrays("arrays", s, h, v);
        let e = ok(vec![0.0, 1.0], vec![100.0], vec![1.0, f64::NAN]).unwrap_err();
        assert_eq!(at(&e), (3, 2), "{e}");
        let e = ok(vec![0.0, 0.0], vec![100.0], vec![1.0, 2.0]).unwrap_err();
        assert_eq!(at(&e), (3, 1), "{e}");
        let e = ok(vec![0.0, 1.0], vec![200.0, 100.0], vec![1.0; 4]).unwrap_err();
        assert_eq!(at(&e), (1, 3), "{e}");
        let e = ok(vec![0.0], vec![100.0], vec![1.0]).unwrap_err();
        assert_eq!(at(&e), (3, 1), "{e}");
        let e = ok(vec![0.0, 1.0], vec![100.0], vec![1.0]).unwrap_err();
        assert!(matches!(e, PowerTableError::Shape { values: 1, .. }), "{e}");
        let e = ok(vec![0.0, 1.0], vec![], vec![]).unwrap_err();
        assert_eq!(at(&e), (1, 2), "{e}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config { cases: 300, rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha, ..Default::default() })]
        /// The bucket index finds the binary search's row for any strictly
        /// increasing speeds, even or wildly uneven, at grid points, just
        /// beside them and between.
        #[test]
        fn speed_index_finds_the_binary_searchs_row(
            first in 0.0f64..50.0,
            steps in proptest::collection::vec((1e-6f64..1.0, 0u32..4), 1..256),
            fractions in proptest::collection::vec(0.0f64..1.0, 1..64),
        ) {
            // a step's scale: 1e-6 to 1e3 m/s, so that buckets hold from none to many rows
            let mut speeds = vec![first];
            for (step, scale) in steps {
                let next = speeds[speeds.len() - 1] + step * 10f64.powi(3 * scale as i32 - 6);
                proptest::prop_assume!(next > speeds[speeds.len() - 1]);
                speeds.push(next);
            }
            let index = SpeedIndex::new(&speeds);
            let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
            let mut probes: Vec<f64> = fractions.iter().map(|f| lo + f * (hi - lo)).collect();
            for &s in &speeds {
                probes.extend([s, s.next_down(), s.next_up()]);
            }
            for v in probes.into_iter().filter(|&v| lo < v && v < hi) {
                let want = speeds.partition_point(|&s| s <= v);
                proptest::prop_assert_eq!(index.first_above(&speeds, v), want, "v = {}", v);
            }
        }
    }
}
