//! `--json` errors: a subcommand that prints its report as JSON on stdout
//! also prints its error there, as `{"error": {"kind", "message"}}` on one
//! line, besides the unchanged `error: ...` on stderr and the same exit
//! code; without `--json` stdout stays empty. The program as a library call
//! (`awe_cli::program::run`) returns the binary's exit codes.

use std::ffi::OsString;
use std::path::Path;
use std::process::Command;

/// Runs the `awe` binary with `args` in `dir`: (exit code, stdout, stderr).
fn awe(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.code(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// A fast study (one alpha, no bootstrap) for the cases that fail late.
const FAST: [&str; 4] = ["--alphas", "0.5:0.5:0.1", "--bootstrap", "0"];

/// Checks one failing command: with `--json` (given in `args`), its exit
/// code is `code`, stdout is exactly one JSON object whose kind is `kind`
/// and whose message is the text stderr gives after `error: `; the same
/// arguments without `--json` give the same stderr and exit code and an
/// empty stdout.
fn refused_as_json(dir: &Path, args: &[&str], code: i32, kind: &str) {
    let (got, out, err) = awe(dir, args);
    assert_eq!(got, Some(code), "{args:?}\nstdout: {out}\nstderr: {err}");
    assert!(out.ends_with('\n') && out.trim_end().lines().count() == 1, "{args:?}: not one line: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"));
    let object = v.as_object().unwrap();
    assert_eq!(object.keys().collect::<Vec<_>>(), ["error"], "{out}");
    let error = v["error"].as_object().unwrap();
    assert_eq!(error.len(), 2, "{out}");
    assert_eq!(error["kind"], kind, "{args:?}: {out}");
    assert!(awe_cli::program::ERROR_KINDS.contains(&kind), "{kind} is not a documented kind");
    let message = error["message"].as_str().unwrap();
    assert!(!message.is_empty() && !message.starts_with("error"), "{message}");
    // stderr: `error: MESSAGE` (clap adds its usage tip after the first line)
    let shown = err.strip_prefix("error: ").unwrap_or_else(|| panic!("{args:?}: {err}"));
    if kind == "usage" && code == 2 {
        assert_eq!(shown.lines().next().unwrap(), message, "{args:?}");
    } else {
        assert_eq!(shown, format!("{message}\n"), "{args:?}");
    }

    let plain: Vec<&str> = args.iter().copied().filter(|a| *a != "--json").collect();
    let (got, out, plain_err) = awe(dir, &plain);
    assert_eq!(got, Some(code), "{plain:?}");
    assert_eq!(out, "", "{plain:?}: an error without --json prints nothing on stdout");
    assert_eq!(plain_err, err, "{plain:?}: stderr does not depend on --json");
}

#[test]
fn every_kind_of_error_is_json_on_stdout_with_json() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("bad.toml"), "horizon = \"x\"\n").unwrap();
    std::fs::write(d.join("table.csv"), "speed,150\n").unwrap();
    std::fs::write(d.join("blocker"), "a file, not a folder").unwrap();
    let cases: &[(&[&str], i32, &str)] = &[
        (&["study", "--json", "--record", "missing.csv"], 1, "record"),
        (&["study", "--json", "--horizon", "0"], 1, "parameter"),
        (&["compare", "--json", "--config", "bad.toml"], 1, "config_file"),
        (&["scale", "--json", "--power-table", "table.csv"], 1, "power_table"),
        (&["study", "--json", "--export-limit", "-1"], 1, "export_limit"),
        (&["study", "--json", "--alphas", "2:1:0.1"], 1, "option"),
        (&["compare", "--json", "--sigma", "online"], 1, "option"),
        (&["study", "--json", "--alphas", "0.5:1:1e-10"], 1, "limit"),
        (&["compare", "--json", "--planner", "flow"], 1, "usage"),
        (&["study", "--json", "--out", "blocker/sub", FAST[0], FAST[1], FAST[2], FAST[3]], 1, "output"),
        // usage errors of the argument parser: exit code 2
        (&["study", "--json", "--threads", "0"], 2, "usage"),
        (&["scale", "--json", "--epochs", "many"], 2, "usage"),
    ];
    for &(args, code, kind) in cases {
        refused_as_json(d, args, code, kind);
    }
    assert!(!d.join("blocker").is_dir() && !d.join("out").exists(), "a refused command writes nothing");
}

#[test]
fn success_with_json_prints_the_report_alone_and_help_is_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = awe(dir.path(), &["study", "--json", "--out", "s", FAST[0], FAST[1], FAST[2], FAST[3]]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("error").is_none() && v["scenarios"].is_array(), "{out}");
    // --help and --version are clap's successes, printed as text on stdout
    let (code, out, err) = awe(dir.path(), &["study", "--json", "--help"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.starts_with("The full study") && out.contains("Usage: awe study"), "{out}");
    assert_eq!(err, "");
}

#[test]
fn the_program_as_a_function_returns_the_exit_codes_of_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str| dir.path().join(name).into_os_string();
    let run = |args: &[&str], last: Option<OsString>| {
        let mut all: Vec<OsString> = std::iter::once("awe").chain(args.iter().copied()).map(OsString::from).collect();
        all.extend(last);
        awe_cli::program::run(all)
    };
    assert_eq!(run(&["--version"], None), 0);
    assert_eq!(run(&["study", "--threads", "0"], None), 2);
    assert_eq!(run(&["study", "--record"], Some(file("missing.csv"))), 1);
    // and writes the binary's files
    assert_eq!(run(&["synth", "--seed", "7", "--quiet", "--out"], Some(file("lib.csv"))), 0);
    let (code, _, err) = awe(dir.path(), &["synth", "--seed", "7", "--quiet", "--out", "bin.csv"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read(file("lib.csv")).unwrap(), std::fs::read(file("bin.csv")).unwrap());
}
