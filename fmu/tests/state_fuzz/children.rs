//! The parent side of the fuzz tests: each batch in a child process (this
//! test binary re-executed), killed when it exceeds the timeout.

use crate::{BATCHES, BATCH_ENV, CHILD_TIMEOUT, SEED};
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

// ---------------------------------------------------------------------
// The parent side: run the batches in children with a timeout.
// ---------------------------------------------------------------------

/// Runs `test` (this test's own name) in [`BATCHES`] child processes, or,
/// inside a child, runs `body` on its batch.
pub(crate) fn in_children(test: &str, body: fn()) {
    if std::env::var_os(BATCH_ENV).is_some() {
        body();
    } else {
        run_children(test);
    }
}

pub(crate) fn run_children(child_test: &str) {
    let exe = std::env::current_exe().unwrap();
    let dir = std::env::temp_dir();
    let mut running = Vec::new();
    for b in 0..BATCHES {
        let out = dir.join(format!("awe-fmu-fuzz-{}-{child_test}-{b}.log", std::process::id()));
        let file = std::fs::File::create(&out).unwrap();
        let child = Command::new(&exe)
            .args(["--exact", child_test, "--nocapture", "--test-threads", "1"])
            .env(BATCH_ENV, b.to_string())
            .stdin(Stdio::null())
            .stdout(file.try_clone().unwrap())
            .stderr(file)
            .spawn()
            .unwrap();
        running.push((b, child, out, Instant::now()));
    }
    let mut failures = Vec::new();
    for (b, mut child, out, started) in running {
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if started.elapsed() > CHILD_TIMEOUT {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut log = String::new();
        std::fs::File::open(&out).unwrap().read_to_string(&mut log).unwrap();
        let _ = std::fs::remove_file(&out);
        let last_case = log.lines().rfind(|l| l.starts_with("case ")).unwrap_or("(none)").to_string();
        let ran = log.lines().filter(|l| l.starts_with("case ")).count();
        match status {
            Some(s) if s.success() && log.contains("1 passed") && ran > 0 => {}
            Some(s) => failures.push(format!(
                "batch {b} (seed {SEED:#x}): child exited with {s} after {ran} cases; last case started: {last_case}\n{}",
                tail(&log)
            )),
            None => failures.push(format!(
                "batch {b} (seed {SEED:#x}): child killed after {CHILD_TIMEOUT:?} (hang); last case started: {last_case}"
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

pub(crate) fn tail(log: &str) -> String {
    let lines: Vec<&str> = log.lines().collect();
    lines[lines.len().saturating_sub(40)..].join("\n")
}

pub(crate) fn batch() -> u64 {
    std::env::var(BATCH_ENV).ok().and_then(|s| s.parse().ok()).unwrap_or(0)
}
