//! The study's outputs: the table printed on stdout, `study.csv`,
//! `study.json` and the figures.

use crate::figures;
use crate::files::{create_dir, write_file, ReportError};
pub use crate::report::{baselines, Extras};
use planner::evaluation::SigmaMode;
use planner::forecast::Fitted;
use planner::sim::Metrics;
use planner::study::{Finding, StudyReport};
use std::fmt::Write as _;
use std::path::Path;

/// The readable table printed on stdout.
pub fn table(r: &StudyReport) -> String {
    let mut s = String::new();
    let _ =
        writeln!(s, "record: {} ({} intervals, {} gates)", r.record.path, r.record.intervals, r.record.gates_m.len());
    let e = &r.evaluation;
    let split = e.train_days.map_or("no split".to_string(), |d| {
        format!("train {d} days ({} intervals), test {} intervals", e.train_intervals, e.test_intervals)
    });
    let boot = match &e.bootstrap.ci95_reason {
        None => format!(
            "95 % intervals from {} paired resamples of {} day blocks (seed {})",
            e.bootstrap.resamples, e.bootstrap.blocks, e.bootstrap.seed
        ),
        Some(why) => format!("no 95 % intervals ({why}): verdicts by the point value"),
    };
    let _ = writeln!(s, "evaluation: {split}; sigma {}; forecast {}; {boot}", e.sigma.name(), e.forecast.name());
    let _ = writeln!(s, "{}", forecast_used(r));
    let _ = writeln!(
        s,
        "\n{:<10} {:<28} {:>6} {:>9} {:>17} {:>8} {:>8} {:>8} {:>7} {:>8} {:>6}",
        "sensor",
        "objective",
        "alpha",
        "net kW",
        "95 % interval",
        "p1 kW",
        "p2 kW",
        "p3 kW",
        "ratio",
        "travel",
        "moves"
    );
    let row = |s: &mut String, sensor: &str, obj: &str, alpha: String, m: &Metrics, ci: Option<[f64; 2]>| {
        let _ = writeln!(
            s,
            "{:<10} {:<28} {:>6} {:>9.3} {:>17} {:>8.3} {:>8.3} {:>8.3} {:>7} {:>8.2} {:>6}",
            sensor,
            obj,
            alpha,
            m.mean_power_kw,
            interval(ci, 2),
            m.p1_kw,
            m.p2_kw,
            m.p3_kw,
            ratio(m.ratio),
            m.travel_km,
            m.moves
        );
    };
    for sc in &r.scenarios {
        let alpha = sc.alpha.map_or("-".into(), |a| format!("{a:.2}"));
        row(&mut s, sc.sensor.name(), sc.objective, alpha, &sc.metrics, sc.ci95);
    }
    for (name, b) in baselines(r) {
        let label = match b.altitude_m {
            Some(h) => format!("{} {h:.0} m", name.replace('_', " ")),
            None => name.replace('_', " "),
        };
        row(&mut s, "baseline", &label, "-".into(), &b.metrics, b.ci95);
    }
    let _ = writeln!(s, "\nfindings of the reference study, on this record (judged by the bands of METHOD.md 8):");
    finding_lines(&mut s, &r.findings);
    s.push_str(&crate::cap::table(r));
    s
}

/// What the runs' forecast used: section 4's `Sigma` for persistence and
/// memory; a fitted model's values for shear and GP-KF, which do not use
/// it (METHOD.md 13; `study.json` keeps `sigma` all the same).
fn forecast_used(r: &StudyReport) -> String {
    let e = &r.evaluation;
    match e.fitted.as_ref().and_then(crate::fit::summary) {
        None => format!("sigma: hh {:.4}  ht {:.4}  tt {:.4}", r.sigma[0][0], r.sigma[0][1], r.sigma[1][1]),
        // Under online Sigma only 13.1's Sigma_b runs online (11.2); the
        // line's Sigma_b is the training part's.
        Some(line) if e.sigma == SigmaMode::Online && matches!(e.fitted, Some(Fitted::Shear(_))) => {
            format!("{line}; the runs take this beta and estimate Sigma_b online (METHOD.md 11.2)")
        }
        Some(line) => line,
    }
}

/// Two lines per finding of the printed tables: its verdict and claim,
/// then what was measured and its value with the interval (or each
/// part's, or why there is none).
pub(crate) fn finding_lines(s: &mut String, findings: &[Finding]) {
    for f in findings {
        let judged = match (&f.reason, f.parts.is_empty()) {
            (Some(why), _) => format!("n/a: {why}"),
            (None, true) => value_text(f.value, f.ci95),
            (None, false) => f
                .parts
                .iter()
                .map(|p| format!("{} {} ({})", p.name, value_text(p.value, p.ci95), p.verdict))
                .collect::<Vec<_>>()
                .join("; "),
        };
        let _ = writeln!(s, "  [{}] {}\n         {}; {judged}", f.verdict, f.claim, f.measured);
    }
}

/// `value V [lo, hi]` of a finding or a part (four decimals).
fn value_text(v: Option<f64>, ci: Option<[f64; 2]>) -> String {
    let v = v.map_or("n/a".to_string(), |v| format!("{v:.4}"));
    let ci = interval(ci, 4);
    if ci.is_empty() {
        format!("value {v}")
    } else {
        format!("value {v} {ci}")
    }
}

/// The actualized power ratio with four decimals, or `n/a` where it is
/// undefined (the omniscient mean is not positive).
pub fn ratio(r: Option<f64>) -> String {
    r.map_or("n/a".to_string(), |x| format!("{x:.4}"))
}

/// `[lo, hi]` with `digits` decimals, or empty without the bootstrap.
fn interval(ci: Option<[f64; 2]>, digits: usize) -> String {
    ci.map_or(String::new(), |[lo, hi]| format!("[{lo:.digits$}, {hi:.digits$}]"))
}

/// One CSV row per scenario and baseline; under an export limit also one
/// per cap-blind scenario, and a last column of the curtailed power.
pub fn csv(r: &StudyReport) -> String {
    let capped = r.export_limit.is_some();
    let mut s = String::from(
        "kind,sensor,objective,alpha,altitude_m,mean_power_kw,p1_kw,p2_kw,p3_kw,ratio,travel_km,moves,ci_lo,ci_hi",
    );
    s.push_str(if capped { ",p1_curtailed_kw\n" } else { "\n" });
    type Row<'a> = (&'a str, &'a str, &'a str, Option<f64>, Option<f64>, &'a Metrics, Option<[f64; 2]>);
    let mut row = |(kind, sensor, obj, alpha, alt, m, ci): Row<'_>| {
        let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
        let _ = write!(
            s,
            "{kind},{sensor},{obj},{},{},{},{},{},{},{},{},{},{},{}",
            o(alpha),
            o(alt),
            m.mean_power_kw,
            m.p1_kw,
            m.p2_kw,
            m.p3_kw,
            o(m.ratio),
            m.travel_km,
            m.moves,
            o(ci.map(|c| c[0])),
            o(ci.map(|c| c[1]))
        );
        if capped {
            let _ = write!(s, ",{}", o(m.p1_curtailed_kw));
        }
        s.push('\n');
    };
    for sc in &r.scenarios {
        row(("scenario", sc.sensor.name(), sc.objective, sc.alpha, None, &sc.metrics, sc.ci95));
    }
    for sc in &r.cap_blind_scenarios {
        row(("cap_blind_scenario", sc.sensor.name(), sc.objective, sc.alpha, None, &sc.metrics, sc.ci95));
    }
    for (name, b) in baselines(r) {
        row(("baseline", "", name, None, b.altitude_m, &b.metrics, b.ci95));
    }
    s
}

/// `study.json`'s text: what `--json` prints.
pub fn json(r: &StudyReport) -> String {
    serde_json::to_string_pretty(r).expect("the report serializes") + "\n"
}

/// Writes `study.json`, `study.csv`, the figures and `report.html` into `dir`.
pub fn write(r: &StudyReport, extras: &Extras, dir: &Path) -> Result<Vec<std::path::PathBuf>, ReportError> {
    create_dir(dir)?;
    let json = dir.join("study.json");
    write_file(&json, self::json(r).as_bytes())?;
    let csv = dir.join("study.csv");
    write_file(&csv, self::csv(r).as_bytes())?;
    let mut out = vec![json, csv];
    let svgs = write_figures(r, extras, dir, &mut out)?;
    let html = dir.join("report.html");
    write_file(&html, crate::html::study(r, extras, &svgs).as_bytes())?;
    out.push(html);
    Ok(out)
}

/// Writes the study's figures ([`figures::ALL`]) into `dir`, pushing their
/// paths onto `out`: their titles and SVG texts, for `report.html`.
pub fn write_figures(
    r: &StudyReport,
    extras: &Extras,
    dir: &Path,
    out: &mut Vec<std::path::PathBuf>,
) -> Result<Vec<(&'static str, String)>, ReportError> {
    let mut svgs = Vec::new();
    for (name, title, draw) in figures::for_report(r) {
        let path = dir.join(name);
        let svg = draw(r, &extras.timeline).map_err(|source| ReportError::Figure { path: path.clone(), source })?;
        write_file(&path, svg.as_bytes())?;
        svgs.push((title, svg));
        out.push(path);
    }
    Ok(svgs)
}
