//! The study's figures as SVG: the three of METHOD.md section 8 (the wind
//! field of one week with the flown altitudes, mean power versus alpha per
//! sensor, the nine scenarios against the baselines) and a forest plot of the
//! findings with their bands and intervals.

use planner::sensor::Sensor;
use planner::study::{StudyReport, Verdict};
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

/// A figure writer.
pub type Figure = fn(&StudyReport, &Path) -> Result<(), Box<dyn Error + Send + Sync>>;

/// Intervals in the week shown by the heat map.
const WEEK: usize = 7 * 48;

fn wind_color(v: f64, vmax: f64) -> HSLColor {
    let t = (v / vmax).clamp(0.0, 1.0);
    HSLColor(0.66 * (1.0 - t), 0.85, 0.35 + 0.25 * t)
}

/// Heat map of the wind over the first week with the flown trajectories.
pub fn heatmap(r: &StudyReport, path: &Path) -> Result<(), Box<dyn Error + Send + Sync>> {
    let gates = &r.record.gates_m;
    let hours_per = r.params.tau_s / 3600.0;
    let k_max = WEEK.min(r.wind.intervals());
    let half = |i: usize, up: bool| {
        let g = gates[i];
        let other = if up { gates.get(i + 1).copied() } else { i.checked_sub(1).map(|j| gates[j]) };
        other.map_or(if up { g + 25.0 } else { g - 25.0 }, |o| 0.5 * (g + o))
    };
    let (y0, y1) = (half(0, false), half(gates.len() - 1, true));
    let vmax = (0..k_max).flat_map(|k| r.wind.row(k).iter().copied()).fold(1.0, f64::max);
    let root = SVGBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Wind speed (colour, 0-{vmax:.0} m/s) and flown altitude, first week"), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..k_max as f64 * hours_per, y0..y1)?;
    chart.configure_mesh().disable_mesh().x_desc("time (h)").y_desc("altitude (m)").draw()?;
    chart.draw_series((0..k_max).flat_map(|k| {
        (0..gates.len()).map(move |i| {
            let x = k as f64 * hours_per;
            Rectangle::new(
                [(x, half(i, false)), (x + hours_per, half(i, true))],
                wind_color(r.wind.at(k, i), vmax).filled(),
            )
        })
    }))?;
    let styles = [("omniscient", BLACK), ("remote/expected_energy", WHITE), ("single/expected_energy", MAGENTA)];
    for (name, color) in styles {
        let Some((_, t)) = r.trajectories.iter().find(|(n, _)| n == name) else { continue };
        let pts: Vec<(f64, f64)> = t.gates[..k_max]
            .iter()
            .enumerate()
            .flat_map(|(k, &g)| [(k as f64 * hours_per, gates[g]), ((k + 1) as f64 * hours_per, gates[g])])
            .collect();
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    // Grey behind the legend so that the white trajectory's entry shows.
    chart.configure_series_labels().background_style(RGBColor(170, 170, 170).mix(0.9)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

fn sensor_color(s: Sensor) -> RGBColor {
    match s {
        Sensor::Single => RGBColor(214, 39, 40),
        Sensor::Multiple => RGBColor(31, 119, 180),
        Sensor::Remote => RGBColor(44, 160, 44),
    }
}

/// Mean net power versus UCB alpha, one line per sensor.
pub fn power_vs_alpha(r: &StudyReport, path: &Path) -> Result<(), Box<dyn Error + Send + Sync>> {
    let (lo, hi) = r
        .ucb_sweep
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.mean_power_kw), b.max(p.mean_power_kw)));
    let pad = 0.05 * (hi - lo).max(1e-3);
    let (a0, a1) = r.ucb_sweep.iter().fold((1.0f64, 0.0f64), |(a, b), p| (a.min(p.alpha), b.max(p.alpha)));
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("UCB: mean net power versus alpha", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(a0..a1.max(a0 + 1e-3), (lo - pad)..(hi + pad))?;
    chart.configure_mesh().x_desc("alpha").y_desc("mean net power (kW)").draw()?;
    for sensor in Sensor::ALL {
        let c = sensor_color(sensor);
        let pts: Vec<(f64, f64)> =
            r.ucb_sweep.iter().filter(|p| p.sensor == sensor).map(|p| (p.alpha, p.mean_power_kw)).collect();
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
            .label(sensor.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// Bar chart of the nine scenarios with the baselines as horizontal lines.
pub fn scenarios(r: &StudyReport, path: &Path) -> Result<(), Box<dyn Error + Send + Sync>> {
    let b = &r.baselines;
    let lines = [
        ("omniscient", b.omniscient.metrics.mean_power_kw, BLACK),
        ("fixed best", b.fixed_best.metrics.mean_power_kw, RGBColor(120, 120, 120)),
        ("fixed worst", b.fixed_worst.metrics.mean_power_kw, RGBColor(190, 190, 190)),
    ];
    let vals = r.scenarios.iter().map(|s| s.metrics.mean_power_kw).chain(lines.iter().map(|l| l.1));
    let (lo, hi) = vals.fold((0.0f64, f64::NEG_INFINITY), |(a, c), v| (a.min(v), c.max(v)));
    let n = r.scenarios.len();
    let root = SVGBackend::new(path, (1000, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Mean net power per scenario against the baselines", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..n as f64, lo..(hi * 1.08))?;
    let names: Vec<String> = r
        .scenarios
        .iter()
        .map(|s| {
            let o = match s.objective {
                "expected_energy" => "EE".to_string(),
                "ucb" => format!("UCB {:.2}", s.alpha.unwrap_or(f64::NAN)),
                _ => "PI".to_string(),
            };
            format!("{} {o}", s.sensor.name())
        })
        .collect();
    chart.configure_mesh().disable_x_mesh().disable_x_axis().y_desc("mean net power (kW)").draw()?;
    chart.draw_series(r.scenarios.iter().enumerate().map(|(k, s)| {
        let c = sensor_color(s.sensor);
        Rectangle::new([(k as f64 + 0.15, 0.0), (k as f64 + 0.85, s.metrics.mean_power_kw)], c.filled())
    }))?;
    // Scenario names above their bars (the x axis is categorical).
    let label_gap = 0.045 * (hi * 1.08 - lo);
    chart.draw_series(r.scenarios.iter().zip(&names).enumerate().map(|(k, (s, name))| {
        Text::new(name.clone(), (k as f64 + 0.12, s.metrics.mean_power_kw.max(0.0) + label_gap), ("sans-serif", 13))
    }))?;
    for (name, v, c) in lines {
        chart
            .draw_series(LineSeries::new(vec![(0.0, v), (n as f64, v)], c.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// Forest plot of the findings: per claim, its band (shaded, METHOD.md
/// section 8) and the measured value with its 95 % interval; the two parts
/// of a two-sensor claim on rows of their own. Each claim has its own axis,
/// since the values have different units.
pub fn findings(r: &StudyReport, path: &Path) -> Result<(), Box<dyn Error + Send + Sync>> {
    let n = r.findings.len().max(1);
    let root = SVGBackend::new(path, (900, 130 * n as u32 + 40)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw(&Text::new(
        "Findings: measured value and 95 % interval against the band where the claim holds",
        (12, 12),
        ("sans-serif", 17),
    ))?;
    for (f, panel) in r.findings.iter().zip(body.split_evenly((n, 1))) {
        // (label, value, interval) rows: the value itself, or its parts.
        let rows: Vec<(String, f64, Option<[f64; 2]>)> = if f.parts.is_empty() {
            f.value.map(|v| ("value".to_string(), v, f.ci95)).into_iter().collect()
        } else {
            f.parts.iter().filter_map(|p| p.value.map(|v| (p.name.to_string(), v, p.ci95))).collect()
        };
        let mut xs: Vec<f64> =
            rows.iter().flat_map(|(_, v, ci)| [Some(*v), ci.map(|c| c[0]), ci.map(|c| c[1])]).flatten().collect();
        xs.extend(f.band.iter().flatten());
        let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (-1.0, 1.0) };
        let pad = 0.1 * (hi - lo).max(1e-3);
        let (x0, x1) = (lo - pad, hi + pad);
        let caption = format!("[{}] {}", f.verdict, f.claim);
        let mut chart = ChartBuilder::on(&panel)
            .caption(caption, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(24)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, -0.5..(rows.len().max(1) as f64 - 0.5))?;
        let labels: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(rows.len().max(1))
            .y_label_formatter(&|y| labels.get(y.round() as usize).cloned().unwrap_or_default())
            .draw()?;
        let band = (f.band[0].unwrap_or(x0).max(x0), f.band[1].unwrap_or(x1).min(x1));
        let top = rows.len().max(1) as f64 - 0.5;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(band.0, -0.5), (band.1, top)],
            RGBColor(44, 160, 44).mix(0.18).filled(),
        )))?;
        let color = match f.verdict {
            Verdict::Holds => RGBColor(31, 119, 180),
            Verdict::Fails => RGBColor(214, 39, 40),
            Verdict::Inconclusive => RGBColor(255, 127, 14),
            Verdict::NotAssessable => RGBColor(127, 127, 127),
        };
        for (k, (_, v, ci)) in rows.iter().enumerate() {
            let y = k as f64;
            if let Some([a, b]) = ci {
                chart.draw_series(LineSeries::new(vec![(*a, y), (*b, y)], color.stroke_width(2)))?;
            }
            chart.draw_series(std::iter::once(Circle::new((*v, y), 5, color.filled())))?;
        }
    }
    root.present()?;
    Ok(())
}
