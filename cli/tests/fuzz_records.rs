//! Seeded, count-bounded fuzzing of the record readers and the parameter
//! file parser in-process, through the same invariant checks as the
//! cargo-fuzz targets (`planner::record::fuzz`, `awe_cli::config_file::check_config_bytes`).
//! Mutations: truncation, bit flips, hostile values, reordered and
//! duplicated lines, encodings, extra and missing fields (`common::KINDS`).
//! A failure prints the seed, the case and the mutated bytes.

mod common;

use awe_cli::config_file::check_config_bytes;
use planner::record::fuzz::{check_read, check_read_with, options_from};
use planner::record::ReadOptions;
use rand::seq::SliceRandom;
use rand::Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};

const SEED: u64 = 0x5EED_2014;
const RECORD_CASES: u64 = 3000;
const CONFIG_CASES: u64 = 1000;

/// Runs `f` and turns a panic into one naming the case that reproduces it.
fn case<T>(what: &str, seed: u64, case: u64, detail: impl Fn() -> String, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(e) => {
            let msg = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
            panic!("{what}: seed {seed:#x}, case {case}: {}\n{}", msg.unwrap_or_default(), detail())
        }
    }
}

#[test]
fn mutated_records_through_every_reader() {
    let bases = common::bases();
    let (mut accepted, mut refused) = (0usize, 0usize);
    for c in 0..RECORD_CASES {
        let mut rng = common::rng(SEED, c);
        let (name, base) = &bases[c as usize % bases.len()];
        let (data, kinds) = common::mutate(base, &mut rng);
        let detail = || format!("base {name}, mutations {kinds:?}, bytes: {}", common::preview(&data));
        // The options of the fuzz target, and one set chosen at random.
        let random = ReadOptions {
            resample_s: *[None, Some(1800.0), Some(900.0), Some(1.0), Some(604_800.0)].choose(&mut rng).unwrap(),
            fill: rng.gen_bool(0.5),
        };
        for opts in [options_from(&data), random] {
            match case("reader", SEED, c, detail, || check_read_with(&data, &opts)) {
                Ok(_) => accepted += 1,
                Err(_) => refused += 1,
            }
        }
    }
    eprintln!("{RECORD_CASES} cases x 2 option sets: {accepted} accepted, {refused} refused");
    // Both outcomes occur: the mutations neither break every record nor none.
    assert!(accepted > 100 && refused > 1000, "accepted {accepted}, refused {refused}");
}

#[test]
fn unmutated_fixtures_read_with_the_options_they_need() {
    // The baseline of the mutations: each base record reads (PSL files with
    // resampling and filling, the gaps with filling).
    for (name, data) in common::bases() {
        let opts = match name {
            "ctd21125.15w" => ReadOptions { resample_s: Some(1800.0), fill: true },
            "gaps_wide.csv" => ReadOptions { resample_s: None, fill: true },
            _ => ReadOptions::default(),
        };
        let (r, _) = check_read_with(&data, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(r.intervals() >= 2, "{name}");
        // The target's own option byte: the CSVs start with `t` (resample 1800 s, no fill).
        let _ = check_read(&data);
    }
}

const CONFIG_BASES: &[(&str, bool)] = &[
    ("horizon = 4\nk3 = 2.0\nh_start = 300.0\n", true),
    ("h_min = 150.0\nh_max = 1000.0\nr_max = 0.01\ntau_s = 1800.0\nhorizon = 3\nv_r = 12.0\nk1 = 0.0579\nk2 = 0.09\nk3 = 1.08\nv_cap = 17.0\nsamples = 100\n", true),
    ("{\"horizon\": 4, \"k3\": 2.0, \"h_start\": null}", false),
    ("{\"h_min\": 150, \"h_max\": 1000, \"r_max\": 0.01, \"tau_s\": 1800, \"horizon\": 3, \"samples\": 100, \"v_cap\": 17}", false),
];

/// Values for a config field: the limits, just inside and outside, and worse.
const CONFIG_VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "48",
    "49",
    "10000",
    "10001",
    "1e308",
    "-0.0",
    "1e-300",
    "604800",
    "604800.1",
    "0.999",
    "120",
    "120.000001",
    "20000",
    "20000.5",
    "1000000",
    "1000001",
    "nan",
    "inf",
    "-inf",
    "[1]",
    "{}",
    "\"x\"",
    "true",
    "null",
    "18446744073709551616",
    "9223372036854775807",
    "1.5",
];

#[test]
fn mutated_parameter_files_through_the_parser_and_the_grid() {
    let (mut accepted, mut refused) = (0usize, 0usize);
    for c in 0..CONFIG_CASES {
        let mut rng = common::rng(SEED ^ 0xC0F1, c);
        let (base, toml) = CONFIG_BASES[c as usize % CONFIG_BASES.len()];
        let mut text = base.to_string();
        for _ in 0..rng.gen_range(1..=3) {
            // Replace one value (after `=` or `:`) by a hostile one.
            let seps: Vec<usize> = text.match_indices(['=', ':']).map(|(i, _)| i + 1).collect();
            let &at = seps.choose(&mut rng).unwrap();
            let end = text[at..].find([',', '\n', '}']).map_or(text.len(), |e| at + e);
            text.replace_range(at..end, &format!(" {}", CONFIG_VALUES.choose(&mut rng).unwrap()));
        }
        let mut bytes = text.into_bytes();
        if rng.gen_bool(0.3) {
            bytes = common::mutate(&bytes, &mut rng).0;
        }
        let detail = || format!("toml {toml}, bytes: {}", common::preview(&bytes));
        match case("config", SEED ^ 0xC0F1, c, detail, || check_config_bytes(&bytes, toml)) {
            Ok(_) => accepted += 1,
            Err(e) => {
                assert!(!e.to_string().is_empty());
                refused += 1;
            }
        }
    }
    eprintln!("{CONFIG_CASES} cases: {accepted} accepted, {refused} refused");
    assert!(accepted > 50 && refused > 300, "accepted {accepted}, refused {refused}");
}
