//! Reads the committed default record (`data/default_record.csv`) once, at
//! build time, so that a run on the embedded record neither parses its text
//! nor hashes it: writes the record's numbers as little-endian `f64`s
//! (`default_record.bin`) and the SHA-256 of the text
//! (`default_record.sha256`) into `OUT_DIR`, for `planner::record` to embed.
//!
//! Only the plain shape the generator writes is read here (header
//! `time,<heights>`, rows `YYYY-MM-DDTHH:MM:SSZ,<speeds>`, evenly spaced,
//! nothing missing). Anything else leaves `default_record.bin` empty, and the
//! library then parses the text at run time as it parses any record. A unit
//! test (`record::tests`) checks that the embedded form is, bit for bit, the
//! record the library's own parser reads from the text, and the digest that
//! of the text.

use sha2::{Digest, Sha256};
use std::path::PathBuf;

const CSV: &str = "data/default_record.csv";

/// The same limits as the library's reader (`limits::MAX_SPEED_M_S`,
/// `limits::MAX_ALTITUDE_M`): outside them the reader decides, not this script.
const MAX_SPEED_M_S: f64 = 120.0;
const MAX_ALTITUDE_M: f64 = 20_000.0;

fn main() {
    println!("cargo:rerun-if-changed={CSV}");
    println!("cargo:rerun-if-changed=build.rs");
    let text = std::fs::read_to_string(CSV).expect("planner/data/default_record.csv is readable");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let digest: String = Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
    std::fs::write(out.join("default_record.sha256"), digest).expect("OUT_DIR is writable");
    let bin = encode(&text).unwrap_or_default();
    std::fs::write(out.join("default_record.bin"), bin).expect("OUT_DIR is writable");
}

/// The record's numbers: `K`, `G` (as `f64`), the interval, `K` times, `G`
/// heights, `K * G` speeds row-major; `None` when the text is not of the
/// plain shape described above.
fn encode(text: &str) -> Option<Vec<u8>> {
    let mut lines = text.split('\n');
    let mut header = lines.next()?.split(',');
    if header.next()? != "time" {
        return None;
    }
    let heights: Vec<f64> = header.map(|h| number(h, MAX_ALTITUDE_M)).collect::<Option<_>>()?;
    if heights.is_empty() || heights.windows(2).any(|w| w[1] <= w[0]) {
        return None;
    }
    let (mut times, mut speeds) = (Vec::new(), Vec::new());
    for line in lines {
        if line.is_empty() {
            continue;
        }
        let mut fields = line.split(',');
        times.push(iso_seconds(fields.next()?)?);
        let before = speeds.len();
        for f in fields {
            speeds.push(number(f, MAX_SPEED_M_S)?);
        }
        if speeds.len() - before != heights.len() {
            return None;
        }
    }
    if times.len() < 2 {
        return None;
    }
    let interval = times[1] - times[0];
    if interval <= 0.0 || times.windows(2).any(|w| w[1] - w[0] != interval) {
        return None;
    }
    let head = [times.len() as f64, heights.len() as f64, interval];
    let all = head.iter().chain(&times).chain(&heights).chain(&speeds);
    Some(all.flat_map(|v| v.to_le_bytes()).collect())
}

/// A plain decimal number within `[0, max]` (`-0` read as 0, as the reader does).
fn number(text: &str, max: f64) -> Option<f64> {
    if text.is_empty() || !text.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
        return None;
    }
    let v: f64 = text.parse().ok()?;
    (0.0..=max).contains(&v).then_some(v + 0.0)
}

/// Seconds since 1970-01-01 UTC of `YYYY-MM-DDTHH:MM:SSZ`.
fn iso_seconds(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    if b.len() != 20 || b[4] != b'-' || b[7] != b'-' || b[10] != b'T' || b[13] != b':' || b[16] != b':' || b[19] != b'Z'
    {
        return None;
    }
    let num = |r: std::ops::Range<usize>| -> Option<i64> {
        let s = &text[r];
        s.bytes().all(|c| c.is_ascii_digit()).then(|| s.parse().ok())?
    };
    let (y, m, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (hh, mm, ss) = (num(11..13)?, num(14..16)?, num(17..19)?);
    if !(1..=12).contains(&m) || d < 1 || d > days_in_month(y, m) || hh > 23 || mm > 59 || ss > 59 {
        return None;
    }
    Some((days_from_civil(y, m, d) * 86_400 + hh * 3_600 + mm * 60 + ss) as f64)
}

fn days_in_month(y: i64, m: i64) -> i64 {
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    [31, if leap { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31][(m - 1) as usize]
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}
