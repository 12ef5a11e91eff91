//! Seeded mutations of wind records for the fuzz tests of the normal suite:
//! every case is reproducible from its seed, which a failure prints.

#![allow(dead_code)] // each test binary uses part of it

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The test fixtures every mutation starts from.
pub const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planner/tests/fixtures");

/// The base records: three small hand-written ones (wide, long, PSL), one
/// with gaps, and the real PSL sample.
pub fn bases() -> Vec<(&'static str, Vec<u8>)> {
    ["small_wide.csv", "small_long.csv", "small.15w", "gaps_wide.csv", "ctd21125.15w"]
        .into_iter()
        .map(|n| (n, std::fs::read(format!("{FIXTURES}/{n}")).unwrap()))
        .collect()
}

/// Field values that once broke a reader or a computation.
pub const HOSTILE: &[&str] = &[
    "1e300",
    "-1e300",
    "-0",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "999999",
    "1e12",
    "120",
    "120.0000001",
    "0x10",
    "1_0",
    " ",
    "\"",
    "2014-07-01T00:00:00Z",
    "9999-12-31T23:59:59Z",
    "0000-01-01T00:00:00Z",
    "$",
];

/// The kinds of mutation, by name (printed with a failing seed).
pub const KINDS: &[&str] = &[
    "truncate",
    "bit flip",
    "hostile field",
    "duplicate line",
    "swap lines",
    "delete line",
    "BOM",
    "UTF-16",
    "Latin-1 byte",
    "CRLF",
    "lone CR",
    "NUL byte",
    "extra field",
    "missing field",
    "long field",
    "repeat block",
];

/// A seeded generator for case `case` of a test (fixed base seed).
pub fn rng(base: u64, case: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(base ^ case.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

fn lines(data: &[u8]) -> Vec<Vec<u8>> {
    data.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect()
}

fn join(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// Byte ranges of the fields of `data` (split on `,`, whitespace and newlines).
fn fields(data: &[u8]) -> Vec<(usize, usize)> {
    let sep = |b: u8| b == b',' || b.is_ascii_whitespace();
    let mut out = Vec::new();
    let mut start = None;
    for (i, &b) in data.iter().enumerate() {
        match (sep(b), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, data.len()));
    }
    out
}

/// Applies one mutation of kind `kind` (an index into [`KINDS`]).
pub fn mutate_once(data: &[u8], kind: usize, rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut d = data.to_vec();
    let n = d.len().max(1);
    match kind {
        0 => d.truncate(rng.gen_range(0..n)),
        1 => {
            if !d.is_empty() {
                let i = rng.gen_range(0..d.len());
                d[i] ^= 1 << rng.gen_range(0..8);
            }
        }
        2 | 14 => {
            let f = fields(&d);
            if let Some(&(s, e)) = f.choose(rng) {
                let value = if kind == 14 {
                    "7".repeat(rng.gen_range(100..5000))
                } else {
                    HOSTILE.choose(rng).unwrap().to_string()
                };
                d.splice(s..e, value.bytes());
            }
        }
        3..=5 => {
            let mut l = lines(&d);
            let (i, j) = (rng.gen_range(0..l.len()), rng.gen_range(0..l.len()));
            match kind {
                3 => {
                    let line = l[i].clone();
                    l.insert(j, line);
                }
                4 => l.swap(i, j),
                _ => {
                    l.remove(i);
                }
            }
            d = join(&l);
        }
        6 => d.splice(0..0, [0xef, 0xbb, 0xbf]).for_each(drop),
        7 => {
            let text = String::from_utf8_lossy(&d).into_owned();
            let bom = if rng.gen_bool(0.5) { vec![0xff, 0xfe] } else { vec![] };
            d = bom.into_iter().chain(text.encode_utf16().flat_map(u16::to_le_bytes)).collect();
        }
        8 | 11 => {
            let i = rng.gen_range(0..=d.len());
            d.insert(i, if kind == 8 { *[0xe9u8, 0xb0, 0xff, 0x80].choose(rng).unwrap() } else { 0 });
        }
        9 => d = String::from_utf8_lossy(&d).replace("\r\n", "\n").replace('\n', "\r\n").into_bytes(),
        10 => d = String::from_utf8_lossy(&d).replace("\r\n", "\n").replace('\n', "\r").into_bytes(),
        12 | 13 => {
            let mut l = lines(&d);
            let i = rng.gen_range(0..l.len());
            if kind == 12 {
                l[i].extend_from_slice(if rng.gen_bool(0.5) { b",5" } else { b" 5" });
            } else if let Some(p) = l[i].iter().rposition(|&b| b == b',' || b == b' ') {
                l[i].truncate(p);
            }
            d = join(&l);
        }
        _ => {
            // Repeat a block of lines (more records, reordered times).
            let l = lines(&d);
            let i = rng.gen_range(0..l.len());
            let j = rng.gen_range(i..l.len().min(i + 20) + 1).min(l.len());
            let mut out = l.clone();
            out.splice(j..j, l[i..j].iter().cloned());
            d = join(&out);
        }
    }
    d
}

/// One to three mutations of `data`; returns the bytes and the kinds applied.
pub fn mutate(data: &[u8], rng: &mut ChaCha8Rng) -> (Vec<u8>, Vec<&'static str>) {
    let mut d = data.to_vec();
    let mut kinds = Vec::new();
    for _ in 0..rng.gen_range(1..=3) {
        let k = rng.gen_range(0..KINDS.len());
        d = mutate_once(&d, k, rng);
        kinds.push(KINDS[k]);
    }
    (d, kinds)
}

/// The first bytes of `data`, escaped, for a failure message.
pub fn preview(data: &[u8]) -> String {
    let s: String = String::from_utf8_lossy(&data[..data.len().min(300)]).escape_debug().collect();
    format!("{s}{}", if data.len() > 300 { "..." } else { "" })
}
