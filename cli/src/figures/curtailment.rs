//! The figure of a study under an export limit (METHOD.md 14): the energy
//! each scenario's run could not export, cap-aware beside cap-blind.

use super::{legend, objective_label, page, plot_on, scenario_mesh, sensor_color, svg, x_ticks, FigureError, Key};
use super::{Figure, Timeline, WIDTH};
use planner::study::StudyReport;
use plotters::prelude::*;

/// The figure as the study's writer takes it: name, title, writer.
pub const CURTAILMENT: (&str, &str, Figure) =
    ("curtailment.svg", "Export limit: curtailed energy per scenario, cap-aware and cap-blind", curtailment);

/// Curtailed energy (MWh over the evaluated part) of every scenario: a
/// filled bar for the cap-aware run, an outlined one beside it for the
/// cap-blind run of the same scenario.
pub fn curtailment(r: &StudyReport, _: &Timeline) -> Result<String, FigureError> {
    let hours = r.evaluation.test_intervals as f64 * r.params.tau_s / 3600.0;
    let mwh = |kw: Option<f64>| kw.unwrap_or(0.0) * hours / 1000.0;
    let pairs: Vec<(f64, f64)> = r
        .scenarios
        .iter()
        .enumerate()
        .map(|(k, s)| {
            (mwh(s.metrics.p1_curtailed_kw), mwh(r.cap_blind_scenarios.get(k).and_then(|b| b.metrics.p1_curtailed_kw)))
        })
        .collect();
    let hi = pairs.iter().fold(0.0f64, |m, &(a, b)| m.max(a).max(b)).max(1e-3);
    let n = r.scenarios.len();
    let ticks: Vec<(f64, String)> =
        r.scenarios.iter().enumerate().map(|(k, s)| (k as f64 + 0.5, objective_label(s.objective, s.alpha))).collect();
    svg((WIDTH, 600), |root| {
        let (body, foot) = page(root, "Curtailed energy per scenario under the export limit", 44)?;
        let mut chart = plot_on(&body, 24).build_cartesian_2d(0.0..n.max(1) as f64, 0.0..hi * 1.08)?;
        scenario_mesh(&mut chart, "curtailed energy (MWh)")?;
        for (k, (s, &(aware, blind))) in r.scenarios.iter().zip(&pairs).enumerate() {
            let c = sensor_color(s.sensor);
            let x = k as f64;
            chart.draw_series([Rectangle::new([(x + 0.12, 0.0), (x + 0.48, aware)], c.filled())])?;
            chart.draw_series([Rectangle::new([(x + 0.52, 0.0), (x + 0.88, blind)], c.stroke_width(2))])?;
        }
        let mut keys: Vec<(String, Key)> = planner::Sensor::ALL
            .iter()
            .map(|&s| (format!("{}: cap-aware, filled", s.name()), Key::Patch(sensor_color(s))))
            .collect();
        keys.push(("outlined: cap-blind (UCB at its own alpha)".to_string(), Key::Line(BLACK, 2, None)));
        legend(&foot, &keys)?;
        x_ticks(root, &chart, &ticks)?;
        Ok(())
    })
}
