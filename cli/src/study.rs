//! The study's outputs: the table printed on stdout, `study.csv`,
//! `study.json` and the figures.

use crate::figures;
use crate::files::{create_dir, write_file, ReportError};
use planner::sim::Metrics;
use planner::study::{Baseline, StudyReport};
use std::fmt::Write as _;
use std::path::Path;

/// The readable table printed on stdout.
pub fn table(r: &StudyReport) -> String {
    let mut s = String::new();
    let _ =
        writeln!(s, "record: {} ({} intervals, {} gates)", r.record.path, r.record.intervals, r.record.gates_m.len());
    let _ = writeln!(s, "sigma: hh {:.4}  ht {:.4}  tt {:.4}", r.sigma[0][0], r.sigma[0][1], r.sigma[1][1]);
    let _ = writeln!(
        s,
        "\n{:<10} {:<28} {:>6} {:>9} {:>8} {:>8} {:>8} {:>7} {:>8} {:>6}",
        "sensor", "objective", "alpha", "net kW", "p1 kW", "p2 kW", "p3 kW", "ratio", "travel", "moves"
    );
    let row = |s: &mut String, sensor: &str, obj: &str, alpha: String, m: &Metrics| {
        let _ = writeln!(
            s,
            "{:<10} {:<28} {:>6} {:>9.3} {:>8.3} {:>8.3} {:>8.3} {:>7.4} {:>8.2} {:>6}",
            sensor, obj, alpha, m.mean_power_kw, m.p1_kw, m.p2_kw, m.p3_kw, m.ratio, m.travel_km, m.moves
        );
    };
    for sc in &r.scenarios {
        row(&mut s, sc.sensor.name(), sc.objective, sc.alpha.map_or("-".into(), |a| format!("{a:.2}")), &sc.metrics);
    }
    let b = &r.baselines;
    row(&mut s, "baseline", "omniscient", "-".into(), &b.omniscient.metrics);
    let alt = |x: &Baseline| format!("fixed {:.0} m", x.altitude_m.unwrap_or(f64::NAN));
    row(&mut s, "baseline", &format!("best {}", alt(&b.fixed_best)), "-".into(), &b.fixed_best.metrics);
    row(&mut s, "baseline", &format!("worst {}", alt(&b.fixed_worst)), "-".into(), &b.fixed_worst.metrics);
    let _ = writeln!(s, "\nfindings of the reference study, on this record:");
    for f in &r.findings {
        let _ = writeln!(s, "  [{}] {}\n         {}", if f.holds { "holds" } else { "fails" }, f.claim, f.measured);
    }
    s
}

/// One CSV row per scenario and baseline.
pub fn csv(r: &StudyReport) -> String {
    let mut s =
        String::from("kind,sensor,objective,alpha,altitude_m,mean_power_kw,p1_kw,p2_kw,p3_kw,ratio,travel_km,moves\n");
    let mut row = |kind: &str, sensor: &str, obj: &str, alpha: Option<f64>, alt: Option<f64>, m: &Metrics| {
        let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
        let _ = writeln!(
            s,
            "{kind},{sensor},{obj},{},{},{},{},{},{},{},{},{}",
            o(alpha),
            o(alt),
            m.mean_power_kw,
            m.p1_kw,
            m.p2_kw,
            m.p3_kw,
            m.ratio,
            m.travel_km,
            m.moves
        );
    };
    for sc in &r.scenarios {
        row("scenario", sc.sensor.name(), sc.objective, sc.alpha, None, &sc.metrics);
    }
    let b = &r.baselines;
    row("baseline", "", "omniscient", None, None, &b.omniscient.metrics);
    row("baseline", "", "fixed_best", None, b.fixed_best.altitude_m, &b.fixed_best.metrics);
    row("baseline", "", "fixed_worst", None, b.fixed_worst.altitude_m, &b.fixed_worst.metrics);
    s
}

/// Writes `study.json`, `study.csv` and the figures into `dir`.
pub fn write(r: &StudyReport, dir: &Path) -> Result<Vec<std::path::PathBuf>, ReportError> {
    create_dir(dir)?;
    let json = dir.join("study.json");
    let text = serde_json::to_string_pretty(r).expect("the report serializes");
    write_file(&json, (text + "\n").as_bytes())?;
    let csv = dir.join("study.csv");
    write_file(&csv, self::csv(r).as_bytes())?;
    let mut out = vec![json, csv];
    for (name, draw) in [
        ("heatmap_week.svg", figures::heatmap as figures::Figure),
        ("power_vs_alpha.svg", figures::power_vs_alpha),
        ("scenarios.svg", figures::scenarios),
    ] {
        let path = dir.join(name);
        draw(r, &path).map_err(|source| ReportError::Figure { path: path.clone(), source })?;
        out.push(path);
    }
    Ok(out)
}
