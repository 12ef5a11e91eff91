//! The scaling study's outputs: the table printed on stdout, `scale.csv`,
//! `scale.json` and the log-log plot `scale.svg`.

use crate::files::{create_dir, write_file, ReportError};
use planner::scale::{ScaleReport, ScaleRow};
use planner::solve::PlannerKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A fixed-width table of every point, then the fitted exponents.
pub fn table(r: &ScaleReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<8} {:>9} {:>3} {:>5} {:>8} {:<11} {:>12} {:>12} {:>12}",
        "sweep", "spacing_m", "T", "N", "flow_var", "planner", "forecast_ms", "solve_ms_med", "solve_ms_p90"
    );
    for r in &r.rows {
        let dh = r.spacing_m.map_or("record".to_string(), |d| format!("{d}"));
        let _ = writeln!(
            s,
            "{:<8} {:>9} {:>3} {:>5} {:>8} {:<11} {:>12.4} {:>12.4} {:>12.4}",
            r.sweep,
            dh,
            r.horizon,
            r.gates,
            r.flow_variables,
            r.planner,
            r.forecast_ms,
            r.solve_ms_median,
            r.solve_ms_p90
        );
    }
    let _ = writeln!(s, "\ngrowth exponents (slope of log time against log N or log T):");
    for sl in &r.slopes {
        let e = sl.exponent.map_or("n/a".to_string(), |e| format!("{e:.2}"));
        let _ = writeln!(s, "  {:<8} {:<11} {:>6}", sl.sweep, sl.planner, e);
    }
    s
}

/// The points as CSV.
pub fn csv(r: &ScaleReport) -> String {
    let mut s =
        String::from("sweep,spacing_m,horizon,gates,flow_variables,planner,forecast_ms,solve_ms_median,solve_ms_p90\n");
    for r in &r.rows {
        let dh = r.spacing_m.map_or(String::new(), |d| d.to_string());
        let _ = writeln!(
            s,
            "{},{dh},{},{},{},{},{},{},{}",
            r.sweep, r.horizon, r.gates, r.flow_variables, r.planner, r.forecast_ms, r.solve_ms_median, r.solve_ms_p90
        );
    }
    s
}

/// `scale.json`'s text: what `--json` prints.
pub fn json(r: &ScaleReport) -> String {
    serde_json::to_string_pretty(r).expect("report serializes") + "\n"
}

/// Writes `scale.csv`, `scale.json` and `scale.svg` into `dir` (created if missing).
pub fn write(r: &ScaleReport, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    create_dir(dir)?;
    let (csv, json, svg) = (dir.join("scale.csv"), dir.join("scale.json"), dir.join("scale.svg"));
    write_file(&csv, self::csv(r).as_bytes())?;
    write_file(&json, self::json(r).as_bytes())?;
    plot(r, &svg)?;
    Ok(vec![csv, json, svg])
}

/// Log-log plot: time against `N` (spacing sweep) and against `T` (horizon sweep).
pub fn plot(r: &ScaleReport, path: &Path) -> Result<(), ReportError> {
    use plotters::prelude::*;
    let err = |e: String| ReportError::Figure { path: path.to_path_buf(), source: e.into() };
    let root = SVGBackend::new(path, (1100, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let panels = root.split_evenly((1, 2));
    let colors = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(120, 120, 120)];
    for (panel, sweep) in panels.iter().zip(["spacing", "horizon"]) {
        let rows: Vec<&ScaleRow> = r.rows.iter().filter(|r| r.sweep == sweep).collect();
        if rows.is_empty() {
            continue;
        }
        let x = |r: &ScaleRow| if sweep == "spacing" { r.gates as f64 } else { r.horizon as f64 };
        let xs: Vec<f64> = rows.iter().map(|r| x(r)).collect();
        let ys: Vec<f64> = rows.iter().flat_map(|r| [r.solve_ms_median, r.forecast_ms]).filter(|&y| y > 0.0).collect();
        let (x0, x1) = (xs.iter().cloned().fold(f64::INFINITY, f64::min), xs.iter().cloned().fold(0.0, f64::max));
        let (y0, y1) = (ys.iter().cloned().fold(f64::INFINITY, f64::min), ys.iter().cloned().fold(0.0, f64::max));
        let caption = if sweep == "spacing" {
            format!("solve time vs gates N (T = {})", rows[0].horizon)
        } else {
            "solve time vs horizon T (record gates)".to_string()
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(caption, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((x0 * 0.8..x1 * 1.25).log_scale(), (y0 * 0.5..y1 * 2.0).log_scale())
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(if sweep == "spacing" { "operating gates N" } else { "horizon T (intervals)" })
            .y_desc("ms per epoch (median)")
            .draw()
            .map_err(|e| err(e.to_string()))?;
        let mut names: Vec<String> = PlannerKind::ALL.iter().map(|k| k.name().to_string()).collect();
        names.push("forecast".into());
        for (c, name) in names.iter().enumerate() {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.planner == *name || (name == "forecast" && r.planner == "dp"))
                .map(|r| (x(r), if name == "forecast" { r.forecast_ms } else { r.solve_ms_median }))
                .filter(|p| p.1 > 0.0)
                .collect();
            let color = colors[c % colors.len()];
            let label = if name == "forecast" { "forecast + rewards".to_string() } else { name.clone() };
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(|e| err(e.to_string()))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|e| err(e.to_string()))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
