//! Every file `awe` reads (the record, the power table, the parameter file
//! and the table it names) is refused at once when it is a FIFO, a device
//! or a directory (`planner::files`): opening a FIFO would block until a
//! writer came, `/dev/zero` never ends. A file that is no table or record
//! has a word of it quoted, never a line; an empty power table name is the
//! paper's model.

#![cfg(unix)]

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `awe` with `args` in `dir`: (exit code, stdout, stderr). A run that
/// has not ended after a minute (far beyond the fraction of a second these
/// take, even on a loaded machine) is killed and fails the test, so a
/// regression that blocks in `open()` fails instead of hanging the suite.
fn awe(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_awe"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("awe {args:?} did not end within 60 s (blocked on a special file?)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn refused(dir: &Path, args: &[&str], want: &str) {
    let (code, out, err) = awe(dir, args);
    assert_eq!(code, Some(1), "{args:?} should exit 1\nstdout: {out}\nstderr: {err}");
    assert!(err.contains(want), "{args:?}: `{want}` not in\n{err}");
}

const RUN: [&str; 7] = ["run", "--sensor", "remote", "--objective", "ee", "--bootstrap", "0"];

fn run_with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    RUN.iter().copied().chain(extra.iter().copied()).collect()
}

/// A folder with a FIFO `wind.fifo` (no writer ever comes) and a folder `dir`.
fn specials() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    assert!(Command::new("mkfifo").arg(dir.path().join("wind.fifo")).status().unwrap().success());
    std::fs::create_dir(dir.path().join("dir")).unwrap();
    dir
}

#[test]
fn special_files_are_refused_at_once_by_every_option_that_reads_a_file() {
    let dir = specials();
    let d = dir.path();
    for (path, kind) in [("wind.fifo", "a FIFO"), ("/dev/zero", "a device"), ("dir", "a directory")] {
        let not_regular = format!("{path}: {kind}, not a regular file");
        refused(d, &run_with(&["--record", path]), &format!("error: {not_regular}"));
        refused(d, &run_with(&["--power-table", path]), &format!("error: power table {not_regular}"));
        refused(d, &run_with(&["--config", path]), &format!("error: config file {not_regular}"));
        // The table a parameter file names, relative to the file's folder.
        let config = d.join("p.toml");
        std::fs::write(&config, format!("power_table = \"{path}\"\n")).unwrap();
        // relative to the file's folder, here the working directory
        refused(
            d,
            &run_with(&["--config", "p.toml"]),
            &format!("error: config file p.toml: power table {not_regular}"),
        );
    }
    // Every subcommand reads its record the same way.
    for args in [
        vec!["study", "--record", "wind.fifo", "--bootstrap", "0", "--out", "out"],
        vec!["compare", "--record", "wind.fifo", "--out", "out"],
    ] {
        refused(d, &args, "wind.fifo: a FIFO, not a regular file");
    }
    assert!(!d.join("out").exists(), "nothing is written for a refused record");
}

#[test]
fn a_file_that_is_no_table_or_record_has_a_word_quoted_never_a_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("passwd"), "root:x:0:0:root:/root:/bin/bash\nbin:x:1:1::/:\n").unwrap();
    for (flag, want) in [
        ("--power-table", "passwd:1:1: bad power table header field `root\u{2026}`"),
        ("--record", "passwd:1:1: unknown record format at `root\u{2026}`"),
    ] {
        let (code, _, err) = awe(dir.path(), &run_with(&[flag, "passwd"]));
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains(want), "{err}");
        assert!(!err.contains("x:0"), "a line of the file is quoted: {err}");
    }
}

#[test]
fn an_empty_power_table_is_the_papers_model_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (code, paper, err) = awe(d, &RUN);
    assert_eq!(code, Some(0), "{err}");
    let (code, out, err) = awe(d, &run_with(&["--power-table", ""]));
    assert_eq!((code, out.as_str()), (Some(0), paper.as_str()), "{err}");
    std::fs::write(d.join("p.json"), r#"{"power_table": ""}"#).unwrap();
    std::fs::write(d.join("p.toml"), "power_table = \"\"\n").unwrap();
    for config in ["p.json", "p.toml"] {
        let (code, out, err) = awe(d, &run_with(&["--config", config]));
        assert_eq!((code, out.as_str()), (Some(0), paper.as_str()), "{config}: {err}");
    }
}
