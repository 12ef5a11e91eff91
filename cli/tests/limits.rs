//! Reproducers of a hostile test run, one test each: every input that once
//! panicked, aborted on allocation, hung or exited 0 with a NaN is now
//! refused with a message that names the line and column or the parameter
//! and the limit (`planner::config::limits`).

use awe_cli::args::{check_finite, read_note, CliError};
use awe_cli::config_file::{self, ConfigFileError};
use planner::config::limits;
use planner::record::{read_bytes, Format, ReadOptions, RecordError};
use planner::Params;
use std::process::Command;

const PSL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planner/tests/fixtures/ctd21125.15w");

fn read(text: &[u8], opts: ReadOptions) -> Result<(planner::Record, planner::record::ReadReport), RecordError> {
    read_bytes("r.csv", text, &opts)
}

fn resample(r: f64) -> ReadOptions {
    ReadOptions { resample_s: Some(r), fill: false }
}

/// Runs `awe` with `args` in `dir`; returns (exit code, stdout, stderr).
fn awe(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn refused(dir: &std::path::Path, args: &[&str], words: &[&str]) {
    let (code, out, err) = awe(dir, args);
    assert_eq!(code, Some(1), "{args:?} should exit 1\nstdout: {out}\nstderr: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: `{w}` not in\n{err}");
    }
}

const EE: [&str; 5] = ["run", "--sensor", "remote", "--objective", "ee"];

fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    EE.iter().copied().chain(extra.iter().copied()).collect()
}

#[test]
fn far_time_with_resampling_is_refused_not_overflowed() {
    // Once: index out of bounds in the resampler (the interval count overflowed).
    let e = read(b"time,150,200\n0,1,2\n1e300,1,2\n", resample(1800.0)).unwrap_err();
    assert!(matches!(e, RecordError::BadValue { line: 3, column: 1, .. }), "{e}");
    assert!(e.to_string().contains("MAX_ABS_TIME_S"), "{e}");
    // A time within range but a span of 5e8 intervals: refused before allocating.
    let e = read(b"time,150,200\n0,1,2\n900000000000,1,2\n", resample(1800.0)).unwrap_err();
    match &e {
        RecordError::TooLarge { value, limit, limit_name, .. } => {
            assert_eq!((*value, *limit, *limit_name), (5e8 + 1.0, limits::MAX_INTERVALS as u64, "MAX_INTERVALS"));
        }
        _ => panic!("{e}"),
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.csv"), "time,150,200\n0,1,2\n1e300,1,2\n").unwrap();
    refused(dir.path(), &with(&["--record", "r.csv", "--resample", "1800"]), &["r.csv:3:1:", "1e300"]);
}

#[test]
fn huge_horizon_and_samples_name_the_parameter_and_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, String); 5] = [
        ("--horizon", "9223372036854775807", format!("[1, {}]", limits::MAX_HORIZON)),
        ("--horizon", "1000000000", format!("[1, {}]", limits::MAX_HORIZON)),
        ("--horizon", "49", format!("[1, {}]", limits::MAX_HORIZON)),
        ("--samples", "10000000", format!("[1, {}]", limits::MAX_SAMPLES)),
        ("--samples", "10001", format!("[1, {}]", limits::MAX_SAMPLES)),
    ];
    for (flag, value, range) in &cases {
        let name = flag.trim_start_matches("--");
        refused(dir.path(), &with(&[flag, value]), &[&format!("`{name}` = {value}"), range]);
    }
}

#[test]
fn resampling_that_would_exceed_the_record_size_is_refused_before_allocating() {
    // Once: 3 GB for `--resample 1` on the default record.
    let dir = tempfile::tempdir().unwrap();
    refused(dir.path(), &with(&["--resample", "1"]), &["MAX_INTERVALS", "exceeds the limit of 1000000"]);
    // Library: 1 s over the 62-day default record is 5.36 million intervals.
    let text = planner::record::DEFAULT_RECORD_CSV.as_bytes();
    let e = read(text, resample(1.0)).unwrap_err();
    assert!(matches!(e, RecordError::TooLarge { limit_name: "MAX_INTERVALS", .. }), "{e}");
    // 10 s: 535,681 intervals, within MAX_INTERVALS, but x 18 gates above MAX_RECORD_VALUES.
    let e = read(text, resample(10.0)).unwrap_err();
    match &e {
        RecordError::TooLarge { value, limit_name: "MAX_RECORD_VALUES", .. } => {
            let intervals = (2976.0 - 1.0) * 180.0 + 1.0;
            assert_eq!(*value, intervals * 18.0);
        }
        _ => panic!("{e}"),
    }
    // The identity resampling keeps the record bit for bit.
    let (same, rep) = read(text, resample(1800.0)).unwrap();
    let default = planner::record::default_record();
    assert_eq!((same.speeds, same.times_s), (default.speeds, default.times_s));
    assert_eq!(rep.resampled_from, Some(1800.0));
}

#[test]
fn resample_interval_obeys_the_range_of_tau() {
    let text = b"time,150,200\n0,1,2\n1800,1,2\n";
    for r in [1e-300, 0.5, 0.0, -1800.0, f64::NAN, f64::INFINITY, limits::TAU_S.1 * 1.000001] {
        let e = read(text, resample(r)).unwrap_err();
        assert!(matches!(e, RecordError::BadOption { name: "resample_s", .. }), "{r}: {e}");
        assert!(e.to_string().contains("[1, 604800]"), "{e}");
    }
    for r in [limits::TAU_S.0, limits::TAU_S.1] {
        let (rec, _) = read(text, ReadOptions { resample_s: Some(r), fill: true }).unwrap();
        assert_eq!(rec.interval_s, r);
    }
    let dir = tempfile::tempdir().unwrap();
    refused(dir.path(), &with(&["--resample", "1e-300"]), &["resample_s = 1e-300", "[1, 604800]"]);
    refused(dir.path(), &with(&["--resample", "1e-300", "--tau", "1e-300"]), &["tau_s", "1e-300"]);
}

#[test]
fn speeds_above_the_limit_are_refused_with_line_and_column() {
    for (v, ok) in [("1e300", false), ("120.000001", false), ("inf", false), ("120", true), ("-0", true)] {
        let text = format!("time,150,200\n0,1,2\n1800,3,{v}\n");
        match read(text.as_bytes(), ReadOptions::default()) {
            Ok((r, _)) => {
                assert!(ok, "{v} accepted");
                let last = r.speed(1, 1);
                assert!(last <= limits::MAX_SPEED_M_S && last.is_sign_positive(), "{v} read as {last}");
            }
            Err(e) => {
                assert!(!ok, "{v}: {e}");
                assert!(matches!(e, RecordError::BadValue { line: 3, column: 3, .. }), "{v}: {e}");
                assert!(e.to_string().contains("MAX_SPEED_M_S"), "{e}");
            }
        }
    }
    let long = b"time,height_m,speed_m_s\n0,150,1\n0,200,1e300\n";
    assert!(matches!(
        read(long, ReadOptions::default()).unwrap_err(),
        RecordError::BadValue { line: 3, column: 3, .. }
    ));
    let psl = std::fs::read_to_string(PSL).unwrap().replacen(" 0.151      2.5", " 0.151    1e300", 1);
    let e = read_bytes("p.15w", psl.as_bytes(), &resample(1800.0)).unwrap_err();
    assert!(matches!(e, RecordError::BadValue { line: 12, column: 2, .. }), "{e}");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.csv"), "time,150,200\n0,1,2\n1800,1e300,2\n").unwrap();
    refused(dir.path(), &with(&["--record", "r.csv"]), &["r.csv:3:2:", "MAX_SPEED_M_S"]);
    refused(dir.path(), &with(&["--k1", "1e308"]), &["`k1` = 1e308", "[0, 1e6]"]);
}

#[test]
fn non_finite_output_is_refused_by_the_last_line_check() {
    let good = planner::sim::Metrics {
        mean_power_kw: 1.0,
        p1_kw: 1.0,
        p2_kw: 0.0,
        p3_kw: 0.0,
        p1_curtailed_kw: None,
        ratio: Some(1.0),
        travel_km: 0.0,
        moves: 0,
    };
    check_finite("metrics", &good).unwrap();
    let e =
        check_finite("metrics", &planner::sim::Metrics { p1_curtailed_kw: Some(f64::INFINITY), ..good }).unwrap_err();
    assert!(matches!(&e, CliError::NonFinite { at, .. } if at == "p1_curtailed_kw"), "{e}");
    let e = check_finite("metrics", &planner::sim::Metrics { ratio: Some(f64::NAN), ..good }).unwrap_err();
    assert!(matches!(&e, CliError::NonFinite { at, .. } if at == "ratio"), "{e}");
    assert!(e.to_string().starts_with("metrics: non-finite number `NaN` at ratio"), "{e}");
    let e = awe_cli::args::check_finite_text("trajectory t.csv", "k,net_kw\n0,1.5\n1,-inf\n").unwrap_err();
    assert!(e.to_string().contains("`-inf` at line 3"), "{e}");
}

fn psl_with_time_line(line: &str) -> String {
    let text = std::fs::read_to_string(PSL).unwrap();
    text.replacen("21 05 05 15 00 01   0", line, 1)
}

#[test]
fn psl_time_lines_are_range_checked() {
    // Once: read as year 2000, 36 million values filled, 1.15 GB, exit 0.
    let text = psl_with_time_line("-9223372036854775808 05 05 15 00 01 0");
    let e = read_bytes("p.15w", text.as_bytes(), &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap_err();
    assert!(matches!(e, RecordError::BadRecord { line: 5, column: 1, .. }), "{e}");
    // Once: an offset of i64::MIN wrapped to 0.
    let text = psl_with_time_line("21 05 05 15 00 01 -9223372036854775808");
    let e = read_bytes("p.15w", text.as_bytes(), &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap_err();
    assert!(matches!(e, RecordError::BadRecord { line: 5, column: 7, .. }), "{e}");
    assert!(e.to_string().contains("MAX_UTC_OFFSET_MIN"), "{e}");
    // Fields that would wrap in a cast to u32 (2^32 + 5 = 5).
    let text = psl_with_time_line("21 4294967301 05 15 00 01 0");
    let e = read_bytes("p.15w", text.as_bytes(), &resample(1800.0)).unwrap_err();
    assert!(matches!(e, RecordError::BadRecord { line: 5, column: 1, .. }), "{e}");
    // A far year still within the limits: refused by the record size, not filled.
    let text = psl_with_time_line("1900 05 05 15 00 01 0");
    let e = read_bytes("p.15w", text.as_bytes(), &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap_err();
    assert!(matches!(e, RecordError::TooLarge { .. } | RecordError::NotIncreasing { .. }), "{e}");
    // The offset at its limit is accepted: the first record moves a day later,
    // after the others, which is an order error at its line, not a wrap.
    let text = psl_with_time_line("21 05 05 15 00 01 -1440");
    let e = read_bytes("p.15w", text.as_bytes(), &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap_err();
    assert!(matches!(e, RecordError::NotIncreasing { .. }), "{e}");
}

#[test]
fn messages_quote_a_short_excerpt() {
    let field = "x".repeat(10_000_000);
    let text = format!("time,150,200\n0,1,2\n1800,{field},2\n");
    let e = read(text.as_bytes(), ReadOptions::default()).unwrap_err();
    let msg = e.to_string();
    let quoted = format!("`{}\u{2026}`", "x".repeat(planner::record::EXCERPT_CHARS));
    assert!(msg.contains(&quoted), "{}", &msg[..200.min(msg.len())]);
    assert!(msg.len() < 300, "{} bytes", msg.len());
    // Control characters are escaped, not written raw to a terminal.
    let e = read(b"time,150,200\n0,1,2\n1800,\x1b[31m,2\n", ReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("\\u{1b}[31m"), "{e}");
}

#[test]
fn encoding_errors_name_line_and_column_of_the_bad_byte() {
    // Latin-1 degree sign in line 3, field 2.
    let e = read(b"time,150,200\n0,1,2\n1800,3\xb0,2\n", ReadOptions::default()).unwrap_err();
    match &e {
        RecordError::Encoding { line, column, offset, byte, .. } => {
            assert_eq!((*line, *column, *offset, *byte), (3, 2, 25, 0xb0));
        }
        _ => panic!("{e}"),
    }
    assert!(e.to_string().starts_with("r.csv:3:2: byte 0xB0"), "{e}");
    // UTF-16 with its byte order mark.
    let utf16: Vec<u8> =
        [0xff, 0xfe].into_iter().chain("time,150\n".encode_utf16().flat_map(u16::to_le_bytes)).collect();
    let e = read(&utf16, ReadOptions::default()).unwrap_err();
    assert!(matches!(e, RecordError::Encoding { line: 1, column: 1, offset: 0, byte: 0xff, .. }), "{e}");
    assert!(e.to_string().contains("UTF-16"), "{e}");
    // A NUL byte (UTF-16 without a byte order mark is mostly NULs).
    let e = read(b"\xef\xbb\xbftime,150,200\n0,1,\x002\n", ReadOptions::default()).unwrap_err();
    assert!(matches!(e, RecordError::Encoding { line: 2, column: 3, offset: 20, byte: 0, .. }), "{e}");
    // PSL columns are whitespace fields.
    let mut psl = std::fs::read(PSL).unwrap();
    let at = psl.windows(5).position(|w| w == b"0.151").unwrap() + 1;
    psl[at] = 0xe9;
    let e = read_bytes("p.15w", &psl, &resample(1800.0)).unwrap_err();
    assert!(matches!(e, RecordError::Encoding { line: 12, column: 1, .. }), "{e}");
    // A byte order mark alone is skipped, in every format.
    let mut bom = b"\xef\xbb\xbf".to_vec();
    bom.extend(std::fs::read(PSL).unwrap());
    let (r, rep) = read_bytes("p.15w", &bom, &ReadOptions { resample_s: Some(1800.0), fill: true }).unwrap();
    assert_eq!((rep.format, r.intervals()), (Format::Psl, 2));
}

#[test]
fn hints_speak_of_the_options_not_of_library_fields() {
    let e = read(b"time,150,200\n0,1,\n1800,1,2\n", ReadOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("(--fill)") && !msg.contains("ReadOptions"), "{msg}");
    let e = read(b"time,150\n0,1\n60,1\n100,1\n", ReadOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("(--resample SECONDS)") && !msg.contains("ReadOptions"), "{msg}");
    let e = read(b"time,150\n0,1\n", ReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("(--resample SECONDS)"), "{e}");
}

#[test]
fn one_row_record_reports_no_nan_spacing() {
    let (r, rep) = read(b"time,150,200\n0,1,2\n", resample(1800.0)).unwrap();
    assert_eq!(rep.resampled_from, None);
    let note = read_note(&r, &rep, Some(1800.0), None).unwrap();
    assert_eq!(note, "resampled a single time onto 1800 s intervals");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("one.csv"), "time,150,200\n0,1,2\n").unwrap();
    let (code, _, err) =
        awe(dir.path(), &["run", "--record", "one.csv", "--resample", "1800", "--baseline", "omniscient"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("resampled a single time") && !err.contains("NaN"), "{err}");
}

#[test]
fn fill_note_counts_the_fills_on_operating_gates() {
    // Gates 150, 200 (operating) and 2000 m (above h_max): one fill at 200 m, two at 2000 m.
    let text = b"time,150,200,2000\n0,1,2,\n1800,1,,3\n3600,1,2,\n";
    let (r, rep) = read(text, ReadOptions { resample_s: None, fill: true }).unwrap();
    assert_eq!((rep.filled, rep.filled_per_gate.clone()), (3, vec![0, 1, 2]));
    let note = read_note(&r, &rep, None, Some(&Params::default())).unwrap();
    assert_eq!(note, "filled 3 missing value(s), 1 of them on the 2 operating gates");
    // The PSL sample: most fills are high-mode gates above 1000 m.
    let (r, rep) =
        read_bytes("p.15w", &std::fs::read(PSL).unwrap(), &ReadOptions { resample_s: Some(1800.0), fill: true })
            .unwrap();
    assert_eq!(rep.filled_per_gate.iter().sum::<usize>(), rep.filled);
    let on: usize =
        (0..r.gates()).filter(|&i| (150.0..=1000.0).contains(&r.heights_m[i])).map(|i| rep.filled_per_gate[i]).sum();
    assert!(on < rep.filled, "{on} of {}", rep.filled);
    let note = read_note(&r, &rep, Some(1800.0), Some(&Params::default())).unwrap();
    assert!(note.contains(&format!("filled {} missing value(s), {on} of them on the", rep.filled)), "{note}");
}

#[test]
fn config_files_bom_case_and_top_level() {
    let json = |t: &str| config_file::parse("p.json", t.as_bytes(), false, None);
    let toml = |t: &str| config_file::parse("p.toml", t.as_bytes(), true, None);
    assert_eq!(json("\u{feff}{\"horizon\": 4}").unwrap().horizon, 4);
    assert_eq!(toml("\u{feff}horizon = 4\n").unwrap().horizon, 4);
    // Once accepted: a top-level JSON array filled the fields by position.
    let e = json("[150, 1000]").unwrap_err();
    assert!(matches!(&e, ConfigFileError::NotATable { name, found: "an array" } if name == "p.json"), "{e}");
    for (text, found) in [("3", "a number"), ("null", "null"), ("\"x\"", "a string"), ("true", "a boolean")] {
        let e = json(text).unwrap_err();
        assert!(matches!(&e, ConfigFileError::NotATable { found: f, .. } if *f == found), "{e}");
    }
    // Scalar keys refuse anything but their scalar.
    for text in
        ["{\"horizon\": [4]}", "{\"h_start\": [400]}", "{\"k1\": {\"a\": 1}}", "{\"k1\": \"1\"}", "{\"horizon\": 3.5}"]
    {
        assert!(matches!(json(text).unwrap_err(), ConfigFileError::Json { .. }), "{text}");
    }
    for text in ["horizon = [4]", "k1 = { a = 1 }", "k1 = \"1\"", "[horizon]\nx = 1"] {
        assert!(matches!(toml(text).unwrap_err(), ConfigFileError::Toml { .. }), "{text}");
    }
    // The extension decides, in any case.
    let dir = tempfile::tempdir().unwrap();
    for name in ["p.TOML", "p.Toml", "p.toml"] {
        let path = dir.path().join(name);
        std::fs::write(&path, "horizon = 5\n").unwrap();
        assert_eq!(config_file::read(&path).unwrap().horizon, 5, "{name}");
    }
    let path = dir.path().join("bom.json");
    std::fs::write(&path, "\u{feff}{\"samples\": 50}").unwrap();
    assert_eq!(config_file::read(&path).unwrap().samples, 50);
}

#[test]
fn no_rust_source_reads_outside_the_repository() {
    // The PSL sample once came from a shared folder beside the repository: a
    // clone elsewhere failed. Every Rust source of the workspace is checked.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let needle = ["..", "/shared"].concat();
    let mut stack: Vec<std::path::PathBuf> = ["planner", "cli", "fmu", "fuzz"].iter().map(|d| root.join(d)).collect();
    let mut seen = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() && !path.ends_with("target") {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                assert!(!text.contains(&needle), "{} reads outside the repository", path.display());
                seen += 1;
            }
        }
    }
    assert!(seen > 50, "only {seen} Rust sources found under {}", root.display());
}

#[test]
fn study_threads_outside_one_to_sixteen_are_refused_naming_the_option() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(planner::sim::MAX_THREADS, 16);
    for value in ["0", "17", "-1", "x"] {
        let arg = format!("--threads={value}");
        let (code, out, err) = awe(dir.path(), &["study", &arg, "--out", "o"]);
        // A usage error (clap's exit code 2), before any work or file.
        assert_eq!(code, Some(2), "--threads {value}\nstdout: {out}\nstderr: {err}");
        assert!(err.contains("--threads") && err.contains(&format!("'{value}'")), "{err}");
        assert!(!dir.path().join("o").exists());
    }
}

/// A wide CSV record of `k` 30-minute intervals at two gates.
fn long_record(dir: &std::path::Path, k: usize) -> String {
    let mut s = String::from("time,150,200\n");
    for i in 0..k {
        s.push_str(&format!("{},{},{}\n", 1800 * i, 5 + i % 7, 6 + i % 5));
    }
    std::fs::write(dir.join("long.csv"), s).unwrap();
    "long.csv".to_string()
}

#[test]
fn alphas_are_counted_and_bounded_before_any_is_built() {
    // Once: a 40 GB allocation (SIGABRT), a "capacity overflow" panic, NaN and 0.0 alphas.
    let dir = tempfile::tempdir().unwrap();
    fn study(alphas: &str) -> Vec<&str> {
        vec!["study", "--out", "o", "--bootstrap", "0", "--alphas", alphas]
    }
    let limit = limits::MAX_ALPHAS.to_string();
    refused(
        dir.path(),
        &study("0.5:1:1e-10"),
        &["`alphas` = 0.5:1:1e-10", "is 5.000000001e9, above the limit of 1000"],
    );
    refused(dir.path(), &study("0.5:1:1e-300"), &["`alphas` = 0.5:1:1e-300", "5e299", &limit]);
    refused(dir.path(), &study("0.5:1:1e-7"), &["alphas", &limit]);
    refused(dir.path(), &study("0.5:1:inf"), &["`alphas` = 0.5:1:inf", "finite step"]);
    refused(dir.path(), &study("5e-324:5e-324:1"), &["alphas", "at least 1e-12"]);
    assert!(!dir.path().join("o").exists(), "a refused study writes nothing");
    // the limit itself is accepted by the parser
    let most = planner::study::parse_alphas("0.001:1:0.001").unwrap();
    assert_eq!((most.len(), most[0], most[most.len() - 1]), (limits::MAX_ALPHAS, 0.001, 1.0));
}

#[test]
fn scale_epochs_are_bounded() {
    // Once: a 160 GB allocation (SIGABRT) and an arithmetic overflow panic.
    let dir = tempfile::tempdir().unwrap();
    let limit = format!("[1, {}]", limits::MAX_SCALE_EPOCHS);
    for n in ["10000000000", "18446744073709551615", "0"] {
        refused(dir.path(), &["scale", "--epochs", n, "--out", "o"], &[&format!("`epochs` = {n}"), &limit]);
    }
}

#[test]
fn the_bootstrap_is_bounded_before_it_draws() {
    // Once: an 83 GB allocation (SIGABRT) on a long record with a million resamples.
    let dir = tempfile::tempdir().unwrap();
    let rec = long_record(dir.path(), 100_000); // 2083 day blocks
    refused(
        dir.path(),
        &with(&["--record", &rec, "--bootstrap", "1000000"]),
        &["`bootstrap` = 1000000", "resamples x day blocks is 2.083e9", &limits::MAX_BOOTSTRAP_DRAWS.to_string()],
    );
    // a study multiplies the draws by the series it resamples: 20,000
    // resamples of 2083 blocks fit, but not over a thousand alphas
    refused(
        dir.path(),
        &["study", "--record", &rec, "--bootstrap", "20000", "--alphas", "0.001:1:0.001", "--out", "o"],
        &["`bootstrap` = 20000", "the bootstrap's work", &limits::MAX_BOOTSTRAP_WORK.to_string()],
    );
    // The bound as it is: 0 (off) is accepted, so it starts at 0, whatever the
    // value (negative or beyond any integer type: clap's usage error, exit 2).
    let bound = "a count within [0, 1000000] (0 = off; limits::MAX_RESAMPLES)";
    refused(dir.path(), &with(&["--bootstrap", "1000001"]), &["option `bootstrap` = 1000001: expected", bound]);
    assert!(bound.contains(&limits::MAX_RESAMPLES.to_string()));
    for n in ["18446744073709551616", "-1", "100000000000000000000000000000000000000000"] {
        let (code, _, err) = awe(dir.path(), &with(&[&format!("--bootstrap={n}")]));
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains(&format!("invalid value '{n}' for '--bootstrap <R>': expected {bound}")), "{err}");
    }
}

#[test]
fn a_ratio_without_positive_omniscient_power_prints_n_a() {
    // Once: "ratio 2.5893" for a worse policy when every power is negative.
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = awe(dir.path(), &["run", "--baseline", "fixed-worst", "--v-r", "1e-3", "--bootstrap", "0"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("ratio n/a"), "{out}");
    assert!(out.contains("mean net power -"), "{out}");
    let (code, out, err) = awe(
        dir.path(),
        &["study", "--v-r", "1e-3", "--bootstrap", "0", "--alphas", "0.5:0.9:0.4", "--out", "o", "--threads", "1"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains(" n/a "), "{out}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/study.json")).unwrap()).unwrap();
    assert!(json["scenarios"].as_array().unwrap().iter().all(|s| s["ratio"].is_null()));
    let csv = std::fs::read_to_string(dir.path().join("o/study.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "ratio").unwrap();
    assert!(csv.lines().skip(1).all(|l| l.split(',').nth(col) == Some("")), "{csv}");
}

#[test]
fn a_convex_season_beyond_its_work_bound_is_refused_before_it_runs() {
    // Once: `awe run --planner flow --horizon 24` ran for minutes without a word.
    let dir = tempfile::tempdir().unwrap();
    let limit = limits::MAX_CONVEX_WORK.to_string();
    let words =
        ["planner `flow` runs 2975 planning epochs", &limit, "MAX_CONVEX_WORK", "the largest horizon that fits is 17"];
    refused(dir.path(), &with(&["--planner", "flow", "--horizon", "24"]), &words);
    // compare checks every planner's season before the first runs
    refused(dir.path(), &["compare", "--horizon", "24", "--sensor", "single", "--out", "o"], &words);
    assert!(!dir.path().join("o").exists());
    // a shorter season fits at the same horizon (two days of the default record)
    let rec = dir.path().join("days.csv");
    let full = planner::record::default_record();
    let mut text = String::from("time");
    for h in &full.heights_m {
        text.push_str(&format!(",{h}"));
    }
    text.push('\n');
    for k in 0..96 {
        text.push_str(&full.times_s[k].to_string());
        for g in 0..full.gates() {
            text.push_str(&format!(",{}", full.speed(k, g)));
        }
        text.push('\n');
    }
    std::fs::write(&rec, text).unwrap();
    let (code, out, err) =
        awe(dir.path(), &with(&["--planner", "flow", "--horizon", "24", "--bootstrap", "0", "--record", "days.csv"]));
    assert_eq!(code, Some(0), "{out}{err}");
}
