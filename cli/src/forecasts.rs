//! The outputs of a study of several forecasts (`awe study --forecasts`,
//! METHOD.md 13.4): the table printed on stdout, `study.json`, `study.csv`
//! (every model's rows, the model first), `skill.csv`, the figures of the
//! first model's study with the comparison's, and `report.html` (the first
//! model's report with a section of the comparison).

use crate::figures;
use crate::files::{create_dir, write_file, ReportError};
use crate::report::{objective, Extras};
use planner::study::ForecastStudy;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The readable table: each model's study table, then the comparison, the
/// two findings and the skill per scenario and lead.
pub fn table(r: &ForecastStudy) -> String {
    let mut s = String::new();
    for st in &r.studies {
        // Each study's table says what its forecast used (fitted values or Sigma).
        let _ = writeln!(s, "=== forecast {} ===", st.evaluation.forecast.name());
        s.push_str(&crate::study::table(st));
        s.push('\n');
    }
    let _ = writeln!(s, "=== comparison (best strategy per sensor, METHOD.md 13.4) ===");
    let _ = writeln!(
        s,
        "{:<10} {:<12} {:<28} {:>9} {:>17}",
        "sensor", "forecast", "best strategy", "net kW", "95 % interval"
    );
    for c in &r.comparison {
        for m in &c.models {
            let ci = m.ci95.map_or(String::new(), |[a, b]| format!("[{a:.2}, {b:.2}]"));
            let _ = writeln!(
                s,
                "{:<10} {:<12} {:<28} {:>9.3} {:>17}",
                c.sensor.name(),
                m.forecast.name(),
                m.strategy,
                m.mean_power_kw,
                ci
            );
        }
    }
    if !r.findings.is_empty() {
        let _ = writeln!(s, "\nfindings beyond the paper (judged by the bands of METHOD.md 13.4):");
        crate::study::finding_lines(&mut s, &r.findings);
    }
    let _ = writeln!(s, "\n=== forecast skill (METHOD.md 13.3): RMSE / CRPS in m/s per lead ===");
    for sk in &r.skill {
        let leads: Vec<String> = sk
            .leads
            .iter()
            .map(|l| match (l.rmse, l.crps) {
                (Some(a), Some(b)) => format!("{a:.3}/{b:.3}"),
                _ => "n/a".to_string(),
            })
            .collect();
        let _ = writeln!(
            s,
            "{:<12} {:<9} {:<32} {}",
            sk.forecast.name(),
            sk.sensor.name(),
            objective(sk.objective, sk.alpha),
            leads.join("  ")
        );
    }
    s
}

/// `study.csv`: every model's study rows (as `awe study` writes them) with
/// the model in a first column.
pub fn csv(r: &ForecastStudy) -> String {
    let mut s = String::new();
    for (k, st) in r.studies.iter().enumerate() {
        let one = crate::study::csv(st);
        let mut lines = one.lines();
        let header = lines.next().unwrap_or_default();
        if k == 0 {
            let _ = writeln!(s, "forecast,{header}");
        }
        for line in lines {
            let _ = writeln!(s, "{},{line}", st.evaluation.forecast.name());
        }
    }
    s
}

/// `skill.csv`: one row per model, scenario and lead.
pub fn skill_csv(r: &ForecastStudy) -> String {
    let mut s = String::from("forecast,sensor,objective,alpha,lead,scored,rmse_m_s,crps_m_s\n");
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for sk in &r.skill {
        for l in &sk.leads {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{}",
                sk.forecast.name(),
                sk.sensor.name(),
                sk.objective,
                o(sk.alpha),
                l.lead,
                l.scored,
                o(l.rmse),
                o(l.crps)
            );
        }
    }
    s
}

/// `study.json`'s text: what `--json` prints.
pub fn json(r: &ForecastStudy) -> String {
    serde_json::to_string_pretty(r).expect("the report serializes") + "\n"
}

/// Writes `study.json`, `study.csv`, `skill.csv`, the first model's figures
/// with `forecasts.svg`, and `report.html` into `dir`.
pub fn write(r: &ForecastStudy, extras: &Extras, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    create_dir(dir)?;
    let mut out = Vec::new();
    for (name, text) in [("study.json", json(r)), ("study.csv", csv(r)), ("skill.csv", skill_csv(r))] {
        let path = dir.join(name);
        write_file(&path, text.as_bytes())?;
        out.push(path);
    }
    let first = r.studies.first().expect("a study of at least one forecast");
    let svgs = crate::study::write_figures(first, extras, dir, &mut out)?;
    let path = dir.join("forecasts.svg");
    let figure = figures::forecasts(r).map_err(|source| ReportError::Figure { path: path.clone(), source })?;
    write_file(&path, figure.as_bytes())?;
    out.push(path);
    let html = dir.join("report.html");
    let section = crate::html::forecasts(r, &figure);
    write_file(&html, crate::html::study_with(first, extras, &svgs, &section).as_bytes())?;
    out.push(html);
    Ok(out)
}
