//! The comparison's outputs: the table printed on stdout and `compare.json`.

use crate::files::{create_dir, write_file, ReportError};
use planner::compare::CompareReport;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A fixed-width table, one row per sensor and planner.
pub fn table(r: &CompareReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} over {} intervals of {}; omniscient {:.3} kW",
        r.objective, r.intervals, r.source, r.omniscient_kw
    );
    let _ = writeln!(
        s,
        "{:<9} {:<14} {:>9} {:>7} {:>8} {:>10} {:>5} {:>8} {:>10} {:>10}",
        "sensor", "planner", "mean_kW", "ratio", "differs", "max_gap", "ties", "warnings", "solve_med", "solve_p99"
    );
    for r in &r.rows {
        let _ = writeln!(
            s,
            "{:<9} {:<14} {:>9.3} {:>7} {:>8} {:>10.2e} {:>5} {:>8} {:>8.3}ms {:>8.3}ms",
            r.sensor.name(),
            r.planner,
            r.mean_power_kw,
            crate::study::ratio(r.ratio),
            r.first_move_differs,
            r.max_rel_gap,
            r.ties,
            r.warnings,
            r.solve_ms_median,
            r.solve_ms_p99
        );
    }
    s.push_str(&crate::cap::compare_line(r));
    for note in &r.skipped {
        let _ = writeln!(s, "skipped: {note}");
    }
    s
}

/// `compare.json`'s text: what `--json` prints.
pub fn json(r: &CompareReport) -> String {
    serde_json::to_string_pretty(r).expect("report serializes") + "\n"
}

/// Writes `compare.json` into `dir` (created if missing).
pub fn write(r: &CompareReport, dir: &Path) -> Result<PathBuf, ReportError> {
    create_dir(dir)?;
    let path = dir.join("compare.json");
    write_file(&path, json(r).as_bytes())?;
    Ok(path)
}
