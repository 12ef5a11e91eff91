//! Seeded, count-bounded fuzzing of the `awe` front end as a child process:
//! mutated small records through `awe run`, and every parameter at, just
//! inside and just outside its limits. Each child has a timeout. Failures:
//! a signal, a hang, a panic message, exit 0 with NaN or inf in stdout or in
//! the written trajectory, or a non-zero exit whose error names neither a
//! line and column nor a parameter, option or limit.

mod common;

use planner::config::limits;
use rand::seq::SliceRandom;
use rand::Rng;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SEED: u64 = 0xC11_2014;
const RECORD_RUNS: u64 = 500;
/// Generous: a run on these records takes milliseconds; only a hang reaches it.
const TIMEOUT: Duration = Duration::from_secs(60);

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn awe(dir: &Path, args: &[String]) -> Outcome {
    let mut child = Command::new(env!("CARGO_BIN_EXE_awe"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read both pipes on threads so a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || std::io::read_to_string(&mut out).unwrap_or_default());
    let t_err = std::thread::spawn(move || std::io::read_to_string(&mut err).unwrap_or_default());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIMEOUT {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("awe {args:?} hung (killed after {TIMEOUT:?})");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Outcome { code: status.code(), stdout: t_out.join().unwrap(), stderr: t_err.join().unwrap() }
}

/// A word that Rust's float formatting writes for NaN or an infinity.
fn non_finite_word(text: &str) -> Option<String> {
    text.split(|c: char| c.is_whitespace() || ",:()=".contains(c))
        .map(|w| w.trim_start_matches(['+', '-']))
        .find(|w| w.starts_with("NaN") || *w == "inf" || w.starts_with("inf ") || w.eq_ignore_ascii_case("nan"))
        .map(str::to_string)
}

/// The error names where (`file:line:column:` or `file:line:`) or what
/// (a parameter, an option, a limit). File-level errors without a line
/// say what the whole file lacks, and are listed here.
fn names_where_or_what(err: &str) -> bool {
    let err = err.lines().find(|l| l.starts_with("error")).unwrap_or(err);
    let located = err.trim_start_matches("error: ").split(": ").next().is_some_and(|head| {
        let parts: Vec<&str> = head.rsplitn(3, ':').collect();
        parts.len() >= 2 && parts[0].parse::<usize>().is_ok()
    });
    const WHAT: &[&str] = &[
        "`h_min`",
        "`h_max`",
        "`r_max`",
        "`tau_s`",
        "`horizon`",
        "`v_r`",
        "`k1`",
        "`k2`",
        "`k3`",
        "`v_cap`",
        "`samples`",
        "`h_start`",
        "h_min =",
        "[h_min, h_max]",
        "tau",
        "alpha",
        "--fill",
        "--resample",
        "resample_s",
        "MAX_",
        "--sensor",
        "--objective",
        "--baseline",
        "--horizon",
        "--samples",
        "--tau",
        "--k1",
        "--h-min",
        "--h-max",
        "--r-max",
        "--v-r",
        "--k2",
        "--k3",
        "--v-cap",
        "--h-start",
        "--alpha",
    ];
    const FILE_LEVEL: &[&str] = &["the file is empty", "no header", "no data rows", "every value is missing"];
    located || WHAT.iter().any(|w| err.contains(w)) || FILE_LEVEL.iter().any(|w| err.contains(w))
}

/// Checks one run; returns whether it succeeded.
fn check(args: &[String], o: &Outcome, trajectory: Option<&Path>, detail: &dyn Fn() -> String) -> bool {
    let what = || format!("awe {}\n{}\nstdout: {}\nstderr: {}", args.join(" "), detail(), o.stdout, o.stderr);
    assert!(o.code.is_some(), "killed by a signal: {}", what());
    assert!(!o.stderr.contains("panicked"), "panic: {}", what());
    match o.code {
        Some(0) => {
            assert!(non_finite_word(&o.stdout).is_none(), "exit 0 with a non-finite number: {}", what());
            if let Some(path) = trajectory {
                let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("no trajectory ({e}): {}", what()));
                for line in text.lines().skip(1) {
                    for field in line.split(',').skip(2) {
                        let v: f64 = field.parse().unwrap_or_else(|_| panic!("field `{field}`: {}", what()));
                        assert!(v.is_finite(), "trajectory value {field}: {}", what());
                    }
                }
            }
            true
        }
        Some(1) | Some(2) => {
            // 2 is clap's usage error, which names the flag.
            let first =
                o.stderr.lines().find(|l| l.starts_with("error")).unwrap_or_else(|| panic!("no error: {}", what()));
            assert!(names_where_or_what(&o.stderr), "error names no location or parameter: {first}\n{}", what());
            false
        }
        c => panic!("exit code {c:?}: {}", what()),
    }
}

#[test]
fn mutated_records_through_awe_run() {
    let dir = tempfile::tempdir().unwrap();
    let bases = common::bases();
    let (mut ok, mut refused) = (0usize, 0usize);
    for c in 0..RECORD_RUNS {
        let mut rng = common::rng(SEED, c);
        let (name, base) = &bases[c as usize % bases.len()];
        let (data, kinds) = common::mutate(base, &mut rng);
        let record = dir.path().join(format!("r{c}.csv"));
        std::fs::write(&record, &data).unwrap();
        let trajectory = dir.path().join(format!("t{c}.csv"));
        let mut args: Vec<String> = vec!["run".into(), "--record".into(), record.display().to_string()];
        if rng.gen_bool(0.7) {
            args.extend(["--resample".into(), "1800".into()]);
        }
        if rng.gen_bool(0.7) {
            args.push("--fill".into());
        }
        match rng.gen_range(0..4) {
            0 => args.extend([
                "--baseline".into(),
                (*["omniscient", "fixed-best", "fixed-worst"].choose(&mut rng).unwrap()).into(),
            ]),
            n => {
                let sensor = ["single", "multiple", "remote"][n - 1];
                let objective = *["ee", "pi", "ucb"].choose(&mut rng).unwrap();
                args.extend(["--sensor".into(), sensor.into(), "--objective".into(), objective.into()]);
                if objective == "ucb" {
                    args.extend(["--alpha".into(), "0.9".into()]);
                }
            }
        }
        args.extend(["--trajectory".into(), trajectory.display().to_string()]);
        let o = awe(dir.path(), &args);
        let detail =
            || format!("seed {SEED:#x}, case {c}, base {name}, mutations {kinds:?}, bytes: {}", common::preview(&data));
        if check(&args, &o, Some(&trajectory), &detail) {
            ok += 1;
        } else {
            refused += 1;
        }
    }
    eprintln!("{RECORD_RUNS} runs: {ok} succeeded, {refused} refused");
    assert!(ok > 50 && refused > 50, "ok {ok}, refused {refused}");
}

/// Each parameter: (flag, lowest accepted or the open bound, whether that
/// bound is excluded, highest accepted).
fn parameter_limits() -> Vec<(&'static str, f64, bool, f64)> {
    use limits::*;
    vec![
        ("--h-min", 0.0, false, MAX_ALTITUDE_M), // with --h-max at its limit
        ("--h-max", 0.0, true, MAX_ALTITUDE_M),
        ("--r-max", 0.0, true, MAX_R_MAX),
        ("--tau", TAU_S.0, false, TAU_S.1),
        ("--v-r", 0.0, true, MAX_SPEED_M_S),
        ("--k1", 0.0, false, MAX_K),
        ("--k2", 0.0, false, MAX_K),
        ("--k3", 0.0, false, MAX_K),
        ("--v-cap", 0.0, true, MAX_SPEED_M_S),
        ("--h-start", 150.0, false, 1000.0),
        ("--horizon", 1.0, false, MAX_HORIZON as f64),
        ("--samples", 1.0, false, MAX_SAMPLES as f64),
    ]
}

#[test]
fn every_parameter_at_just_inside_and_just_outside_its_limits() {
    let dir = tempfile::tempdir().unwrap();
    let record = format!("{}/small_wide.csv", common::FIXTURES);
    let mut runs = 0;
    for (flag, lo, lo_open, hi) in parameter_limits() {
        let integer = matches!(flag, "--horizon" | "--samples");
        let step = |x: f64, up: bool| {
            if integer {
                if up {
                    x + 1.0
                } else {
                    x - 1.0
                }
            } else {
                let d = (x.abs() * 1e-9).max(1e-12);
                if up {
                    x + d
                } else {
                    x - d
                }
            }
        };
        // (value, accepted by the limits)
        let mut values = vec![
            (lo, !lo_open),
            (step(lo, true), true),
            (step(lo, false), false),
            (hi, true),
            (step(hi, false), true),
            (step(hi, true), false),
        ];
        if !integer {
            values.extend([(f64::NAN, false), (f64::INFINITY, false), (-f64::INFINITY, false), (1e308, false)]);
        }
        for (v, within) in values {
            let text = if integer { format!("{}", v as i64) } else { format!("{v:?}") };
            let mut args: Vec<String> = ["run", "--record", &record, "--sensor", "remote", "--objective", "ee"]
                .iter()
                .map(|s| s.to_string())
                .collect();
            if flag == "--h-start" {
                args.extend(["--h-min".into(), "150".into(), "--h-max".into(), "1000".into()]);
            }
            if flag == "--h-min" {
                args.push(format!("--h-max={}", limits::MAX_ALTITUDE_M));
            }
            args.push(format!("{flag}={text}"));
            let o = awe(dir.path(), &args);
            runs += 1;
            let ok = check(&args, &o, None, &|| format!("{flag} = {text}, within the limits: {within}"));
            if !within {
                assert!(!ok, "{flag}={text} is outside its limits but was accepted:\n{}", o.stdout);
                let name = flag.trim_start_matches("--").replace('-', "_");
                let name = if name == "tau" { "tau_s".to_string() } else { name };
                assert!(
                    o.stderr.contains(&format!("`{name}`")) || o.code == Some(2),
                    "{flag}={text}: the error does not name `{name}`: {}",
                    o.stderr
                );
            } else if ok {
                assert!(o.stdout.contains("mean net power"), "{}", o.stdout);
            } else {
                // Within its own limits, a value may still be refused by the
                // record (tau must equal its interval, two gates must be in
                // range) or by the other bound (h_min below h_max).
                assert!(
                    ["record interval", "record gate", "must be below h_max"].iter().any(|w| o.stderr.contains(w)),
                    "{flag}={text} is within its limits but refused: {}",
                    o.stderr
                );
            }
        }
    }
    assert!(runs >= 100, "{runs} runs");
}
