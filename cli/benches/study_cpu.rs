//! The bar of METHOD.md 13's GP-KF study: `awe study --forecast gpkf` on
//! the default record against `awe study`, the fit included, measured side
//! by side in one run. Each study is the whole `awe` process with one
//! thread of computation (`--threads 1`, the default resamples), taken in
//! turns, `ROUNDS` rounds (`AWE_BENCH_ROUNDS` overrides); the CPU is the
//! children's user + system time from `getrusage`, so that other work on
//! the machine counts as little as it can. Prints each round, the medians
//! and their ratio. A timing, so never a pass/fail test.
//!
//! `cargo bench -p awe-cli --bench study_cpu`

use std::path::Path;
use std::process::Command;

const ROUNDS: usize = 3;

/// The children's user + system CPU seconds so far.
fn children_cpu_s() -> f64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: `usage` is a valid, writable `rusage`; `getrusage` fills it.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, usage.as_mut_ptr()) };
    assert_eq!(rc, 0, "getrusage: {}", std::io::Error::last_os_error());
    // SAFETY: `getrusage` returned 0, so it initialized `usage`.
    let usage = unsafe { usage.assume_init() };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(usage.ru_utime) + s(usage.ru_stime)
}

/// CPU seconds of one `awe -q study --threads 1` with `extra` arguments.
fn study_cpu_s(out: &Path, extra: &[&str]) -> f64 {
    let before = children_cpu_s();
    let status = Command::new(env!("CARGO_BIN_EXE_awe"))
        .args(["-q", "study", "--threads", "1", "--out"])
        .arg(out)
        .args(extra)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("awe runs");
    assert!(status.success(), "awe study {extra:?}: {status}");
    children_cpu_s() - before
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes `--bench`; a filter that names neither study skips.
    let filter: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    if !filter.is_empty() && !filter.iter().any(|f| "study_cpu".contains(f.as_str())) {
        return;
    }
    let rounds = std::env::var("AWE_BENCH_ROUNDS").ok().and_then(|v| v.parse().ok()).unwrap_or(ROUNDS).max(1);
    let dir = tempfile::tempdir().expect("a temporary directory");
    let (mut persistence, mut gpkf) = (Vec::new(), Vec::new());
    for round in 1..=rounds {
        let p = study_cpu_s(&dir.path().join("persistence"), &[]);
        let g = study_cpu_s(&dir.path().join("gpkf"), &["--forecast", "gpkf"]);
        println!("round {round}: awe study {p:.2} s CPU, awe study --forecast gpkf {g:.2} s CPU ({:.2}x)", g / p);
        persistence.push(p);
        gpkf.push(g);
    }
    let (p, g) = (median(persistence), median(gpkf));
    println!("median of {rounds}: awe study {p:.2} s, --forecast gpkf {g:.2} s: {:.2}x (the bar: 3x)", g / p);
}
