//! `report.html` in a real browser: headless Chromium (Debian's `chromium`,
//! which `scripts/common.sh` installs; `AWE_CHROMIUM` names another) loads
//! the page from disk with every network request refused, and the test reads
//! what it built: the DOM it dumps holds the four figures and every table
//! row, and a screenshot at a phone's width has the size asked for.

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> PathBuf {
    let exe = std::env::var_os("AWE_CHROMIUM").map_or_else(|| PathBuf::from("chromium"), PathBuf::from);
    let found = Command::new(&exe).arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(
        found,
        "{} not found: this test needs headless Chromium (`apt-get install chromium`; scripts/common.sh installs it)",
        exe.display()
    );
    exe
}

/// Runs headless Chromium on `page` with `args`, in a profile of its own
/// under `dir`; no network (every host resolves to nothing).
fn browse(dir: &Path, page: &Path, args: &[&str]) -> std::process::Output {
    let profile = dir.join("profile");
    Command::new(chromium())
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions"])
        .arg("--host-resolver-rules=MAP * ~NOTFOUND")
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .env("HOME", dir)
        .output()
        .unwrap()
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    let be = |b: &[u8]| u32::from_be_bytes(b.try_into().unwrap());
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

#[test]
fn chromium_renders_the_whole_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let status = Command::new(env!("CARGO_BIN_EXE_awe"))
        .args(["study", "--quiet", "--alphas", "0.50:0.99:0.245", "--bootstrap", "0", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let page = out.join("report.html");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();

    let dom = browse(dir.path(), &page, &["--dump-dom"]);
    assert!(dom.status.success(), "{}", String::from_utf8_lossy(&dom.stderr));
    let dom = String::from_utf8(dom.stdout).unwrap();
    // The parsed page: four inline SVG figures, each with its text.
    assert_eq!(dom.matches("<svg").count(), 4, "{}", &dom[..dom.len().min(500)]);
    for text in ["wind speed (m/s)", "mean net power (kW)", "UCB quantile level alpha (dimensionless)"] {
        assert!(dom.contains(text), "the browser's DOM lacks {text}");
    }
    // Every scenario, baseline and finding as a table row.
    let rows = dom.matches("<tr>").count() + dom.matches("<tr class=\"part\">").count();
    let scenarios = report["scenarios"].as_array().unwrap().len();
    let baselines = report["baselines"].as_object().unwrap().len();
    let findings: usize =
        report["findings"].as_array().unwrap().iter().map(|f| 1 + f["parts"].as_array().map_or(0, Vec::len)).sum();
    assert_eq!(rows, 3 + scenarios + baselines + findings, "header rows + every run and finding");

    // A phone's width: the page lays out and draws at that size.
    let shot = dir.path().join("phone.png");
    let run = browse(dir.path(), &page, &["--window-size=412,1800", &format!("--screenshot={}", shot.display())]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let bytes = std::fs::read(&shot).unwrap();
    assert_eq!(png_size(&bytes), (412, 1800));
    // A blank page compresses to a few kB; text, tables and figures do not.
    assert!(bytes.len() > 40_000, "screenshot of {} bytes", bytes.len());
}
