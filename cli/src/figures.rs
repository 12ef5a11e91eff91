//! The study's figures as SVG text: the three of METHOD.md section 8 (the
//! wind field of one week with the flown altitudes, mean power versus alpha
//! per sensor, the nine scenarios against the baselines) and a forest plot of
//! the findings with their bands, intervals and verdicts.
//!
//! Conventions every figure follows, so that it can go into a paper as it
//! is: 1100 px wide with text of at least 14 px; a label with its unit on
//! every axis; integer ticks without a decimal point; legends in a strip of
//! their own, outside the data; the perceptually uniform viridis map with a
//! labelled colour bar for the wind; dates (UTC) on the time axis when the
//! record's times are dates; colours of the Okabe-Ito palette, which stay
//! distinct under the common colour-vision deficiencies.

use crate::verdicts::{unit, FindingView, Verdict};
use chrono::{DateTime, Datelike, Utc};
use planner::sensor::Sensor;
use planner::study::StudyReport;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;
use std::error::Error;

mod curtailment;
mod forecasts;
pub use forecasts::{forecasts, model_color};

/// Why a figure could not be drawn (what the plotting library said).
pub type FigureError = Box<dyn Error + Send + Sync>;

/// A figure: the report and its record's times to SVG text.
pub type Figure = fn(&StudyReport, &Timeline) -> Result<String, FigureError>;

/// The study's four figures: file name, title (for `report.html`), writer.
pub const ALL: [(&str, &str, Figure); 4] = [
    ("heatmap_week.svg", "Wind field and flown altitude, first week", heatmap),
    ("scenarios.svg", "The nine scenarios against the baselines", scenarios),
    ("findings.svg", "Findings: values, intervals, bands and verdicts", findings),
    ("power_vs_alpha.svg", "UCB: mean net power versus alpha", power_vs_alpha),
];

/// The figures of a study's report: [`ALL`], and under an export limit
/// (METHOD.md 14) the curtailed energy of every scenario.
pub fn for_report(r: &StudyReport) -> Vec<(&'static str, &'static str, Figure)> {
    let mut out = ALL.to_vec();
    if r.export_limit.is_some() {
        out.push(curtailment::CURTAILMENT);
    }
    out
}

/// Width of every figure (px).
pub const WIDTH: u32 = 1100;
/// Smallest text of any figure (px): above the 11 px per 1100 px of width
/// that a page or a slide shrinking the figure to half still shows readably.
pub const SMALL: u32 = 15;
const LABEL: u32 = 17;
const TITLE: u32 = 21;

/// When the evaluated part starts, for time axes in dates.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timeline {
    /// Start of the first evaluated interval (s since 1970, UTC); `None`
    /// when the record's times are not dates (plain seconds).
    pub start_s: Option<f64>,
}

/// The week shown by the heat map (s): what the study keeps for the figures.
const WEEK_S: f64 = planner::study::FIGURE_S;

/// A tick label: integers without a decimal point, others with the fewest
/// decimals (at most 6) that show them, and no `-0`.
pub fn tick(v: &f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Okabe-Ito colours of the three sensors.
pub fn sensor_color(s: Sensor) -> RGBColor {
    match s {
        Sensor::Single => RGBColor(213, 94, 0),
        Sensor::Multiple => RGBColor(0, 114, 178),
        Sensor::Remote => RGBColor(0, 158, 115),
    }
}

/// The colour of a verdict, in the forest plot and in `report.html`.
pub fn verdict_color(v: Verdict) -> RGBColor {
    match v {
        Verdict::Holds => RGBColor(0, 130, 90),
        Verdict::Fails => RGBColor(200, 50, 30),
        Verdict::Inconclusive => RGBColor(170, 95, 0),
        Verdict::NotAssessable => RGBColor(110, 110, 110),
    }
}

/// Relative luminance of a colour (WCAG 2).
pub fn luminance(c: RGBColor) -> f64 {
    let lin = |u: u8| {
        let x = u as f64 / 255.0;
        if x <= 0.04045 {
            x / 12.92
        } else {
            ((x + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
}

/// Black or white, whichever contrasts more with `c` (WCAG 2's contrast
/// ratio; the two are equal at a luminance of about 0.179).
pub fn text_on(c: RGBColor) -> RGBColor {
    if luminance(c) > 0.179 {
        BLACK
    } else {
        WHITE
    }
}

/// The wind's colour range over the heat map's week: `(min, max)` (m/s).
pub fn wind_range(r: &StudyReport) -> (f64, f64) {
    let k_max = week_intervals(r);
    (0..k_max)
        .flat_map(|k| r.wind.row(k).iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
}

fn week_intervals(r: &StudyReport) -> usize {
    ((WEEK_S / r.params.tau_s).round() as usize).min(r.wind.intervals())
}

fn font(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

fn svg(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> Result<(), FigureError>) -> Result<String, FigureError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(text)
}

/// A drawing area of an SVG figure.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The page of a plot: `title` centred in a strip at the top of `root`;
/// returns the plot's area and, `foot` pixels high, the strip of its
/// legends below it.
fn page<'a>(root: &Area<'a>, title: &str, foot: u32) -> Result<(Area<'a>, Area<'a>), FigureError> {
    let (top, rest) = root.split_vertically(44);
    let (body, foot) = rest.split_vertically(rest.dim_in_pixel().1 - foot);
    top.draw(&Text::new(title, (WIDTH as i32 / 2, 24), font(TITLE).pos(Pos::new(HPos::Center, VPos::Center))))?;
    Ok((body, foot))
}

/// A plot on `area` with the margins and label areas the plots share
/// (`right`: the right margin).
fn plot_on<'a, 'b>(area: &'a Area<'b>, right: u32) -> ChartBuilder<'a, 'b, SVGBackend<'b>> {
    let mut plot = ChartBuilder::on(area);
    plot.margin_left(10).margin_right(right).margin_top(8).x_label_area_size(56).y_label_area_size(84);
    plot
}

/// One entry of a legend strip.
enum Key {
    /// A line of this colour and width (a halo of the second colour).
    Line(RGBColor, u32, Option<RGBColor>),
    /// A filled square.
    Patch(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
}

/// A legend as a row of keys, centred in `area` (outside the data).
fn legend(area: &Area<'_>, keys: &[(String, Key)]) -> Result<(), FigureError> {
    let style = font(SMALL).pos(Pos::new(HPos::Left, VPos::Center));
    let widths: Vec<i32> =
        keys.iter().map(|(name, _)| area.estimate_text_size(name, &style).map_or(100, |(w, _)| w as i32)).collect();
    let total: i32 = widths.iter().map(|w| w + 30 + 26).sum::<i32>() - 26;
    let (w, h) = area.dim_in_pixel();
    let (mut x, y) = (((w as i32 - total) / 2).max(4), h as i32 / 2);
    for ((name, key), tw) in keys.iter().zip(widths) {
        match *key {
            Key::Line(c, width, halo) => {
                if let Some(halo) = halo {
                    area.draw(&PathElement::new(vec![(x, y), (x + 24, y)], halo.stroke_width(width + 3)))?;
                }
                area.draw(&PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(width)))?;
            }
            Key::Patch(c) => area.draw(&Rectangle::new([(x + 4, y - 8), (x + 20, y + 8)], c.filled()))?,
            Key::Dashed(c) => {
                for s in [0, 10, 20] {
                    area.draw(&PathElement::new(vec![(x + s, y), (x + s + 5, y)], c.stroke_width(2)))?;
                }
            }
        }
        area.draw(&Text::new(name.clone(), (x + 30, y), style.clone()))?;
        x += tw + 30 + 26;
    }
    Ok(())
}

/// A chart with both axes in `f64`.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Ticks of the x axis at chosen places with chosen labels (plotters picks
/// its own places; a time axis wants midnights, a bar chart its bars):
/// drawn on `root` below the plotting area.
fn x_ticks(root: &Area<'_>, chart: &Chart<'_, '_>, ticks: &[(f64, String)]) -> Result<(), FigureError> {
    let (_, ys) = chart.plotting_area().get_pixel_range();
    let y0 = chart.y_range().start;
    let style = font(SMALL).pos(Pos::new(HPos::Center, VPos::Top));
    for (x, label) in ticks {
        let (px, _) = chart.backend_coord(&(*x, y0));
        root.draw(&PathElement::new(vec![(px, ys.end), (px, ys.end + 6)], BLACK.stroke_width(1)))?;
        root.draw(&Text::new(label.clone(), (px, ys.end + 9), style.clone()))?;
    }
    Ok(())
}

/// Ticks of a time axis in hours since the first evaluated interval: at
/// whole days (UTC midnights when `start_s` is a date), or whole hours on a
/// record shorter than about two days; at most 10.
fn time_ticks(span_h: f64, start_s: Option<f64>) -> Vec<f64> {
    let step = [1.0, 2.0, 3.0, 6.0, 12.0, 24.0, 48.0, 96.0, 168.0]
        .into_iter()
        .find(|s| span_h / s <= 9.0)
        .unwrap_or(24.0 * (span_h / 24.0 / 9.0).ceil());
    // Offset (h) of the first tick: the first whole multiple of `step` of
    // the UTC clock (so day ticks are at midnights).
    let off = start_s.map_or(0.0, |s| {
        let h = s / 3600.0;
        (h / step).ceil() * step - h
    });
    (0..).map(|i| off + i as f64 * step).take_while(|&t| t <= span_h + 1e-9).collect()
}

fn date_of(start_s: f64, hours: f64) -> Option<DateTime<Utc>> {
    DateTime::from_timestamp((start_s + hours * 3600.0).round() as i64, 0)
}

/// A time tick's label: `Jul 03` at midnights, `Jul 03 06:00` otherwise, or
/// the hours when the times are not dates.
fn time_label(start_s: Option<f64>, hours: f64) -> String {
    match start_s.and_then(|s| date_of(s, hours)) {
        Some(d) if d.format("%H:%M").to_string() == "00:00" => d.format("%b %d").to_string(),
        Some(d) => d.format("%b %d %H:%M").to_string(),
        None => tick(&hours),
    }
}

/// The time axis' label.
fn time_desc(start_s: Option<f64>, span_h: f64) -> String {
    match start_s.and_then(|s| Some((date_of(s, 0.0)?, date_of(s, span_h)?))) {
        Some((a, b)) if a.year() == b.year() => format!("date (UTC), {}", a.year()),
        Some(_) => "date (UTC)".to_string(),
        None => "time since the first evaluated interval (h)".to_string(),
    }
}

/// Heat map of the wind over the first week evaluated, with the flown
/// trajectories of the omniscient optimum, remote EE and single EE; a colour
/// bar on the right, the legend below.
pub fn heatmap(r: &StudyReport, time: &Timeline) -> Result<String, FigureError> {
    let gates = &r.record.gates_m;
    let hours_per = r.params.tau_s / 3600.0;
    let k_max = week_intervals(r);
    let half = |i: usize, up: bool| {
        let g = gates[i];
        let other = if up { gates.get(i + 1).copied() } else { i.checked_sub(1).map(|j| gates[j]) };
        other.map_or(if up { g + 25.0 } else { g - 25.0 }, |o| 0.5 * (g + o))
    };
    let (y0, y1) = (half(0, false), half(gates.len() - 1, true));
    let (vmin, vmax) = wind_range(r);
    // A flat field still gets a bar of some height.
    let (c0, c1) = if vmax - vmin > 1e-9 { (vmin, vmax) } else { (vmin - 0.5, vmax + 0.5) };
    let color = move |v: f64| ViridisRGB::get_color_normalized(v, c0, c1);
    let span_h = (k_max as f64 * hours_per).max(hours_per);
    let ticks = time_ticks(span_h, time.start_s);
    let title = match time.start_s.and_then(|s| date_of(s, 0.0)) {
        Some(d) => {
            format!("Wind speed and flown altitude, first week evaluated (from {})", d.format("%Y-%m-%d %H:%M UTC"))
        }
        None => "Wind speed and flown altitude, first week evaluated".to_string(),
    };
    svg((WIDTH, 620), |root| {
        let (body, foot) = page(root, &title, 44)?;
        let (main, bar) = body.split_horizontally(WIDTH - 150);
        let mut chart = plot_on(&main, 16).build_cartesian_2d(0.0..span_h, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(time_desc(time.start_s, span_h))
            .y_desc("altitude (m)")
            .x_labels(0)
            .y_label_formatter(&tick)
            .label_style(font(SMALL))
            .axis_desc_style(font(LABEL))
            .draw()?;
        chart.draw_series((0..k_max).flat_map(|k| {
            (0..gates.len()).map(move |i| {
                let x = k as f64 * hours_per;
                Rectangle::new([(x, half(i, false)), (x + hours_per, half(i, true))], color(r.wind.at(k, i)).filled())
            })
        }))?;
        let styles = [
            ("omniscient", "omniscient optimum", RGBColor(230, 30, 130), BLACK),
            ("remote/expected_energy", "remote, expected energy", WHITE, BLACK),
            ("single/expected_energy", "single, expected energy", RGBColor(230, 159, 0), BLACK),
        ];
        let mut keys = Vec::new();
        for (name, label, c, halo) in styles {
            let Some((_, t)) = r.trajectories.iter().find(|(n, _)| n == name) else { continue };
            let pts: Vec<(f64, f64)> = t.gates[..k_max.min(t.gates.len())]
                .iter()
                .enumerate()
                .flat_map(|(k, &g)| [(k as f64 * hours_per, gates[g]), ((k + 1) as f64 * hours_per, gates[g])])
                .collect();
            // A contrasting halo keeps each line visible on every colour of the map.
            chart.draw_series(LineSeries::new(pts.clone(), halo.stroke_width(5)))?;
            chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
            keys.push((label.to_string(), Key::Line(c, 2, Some(halo))));
        }
        legend(&foot, &keys)?;
        let labels: Vec<(f64, String)> = ticks.iter().map(|&h| (h, time_label(time.start_s, h))).collect();
        x_ticks(root, &chart, &labels)?;
        // The colour bar, as tall as the plotting area.
        let (_, ys) = chart.plotting_area().get_pixel_range();
        let (bx, _) = bar.get_pixel_range();
        let (x0, x1) = (bx.start + 8, bx.start + 32);
        let steps = 128;
        let h = (ys.end - ys.start) as f64;
        for s in 0..steps {
            let a = ys.end - (h * s as f64 / steps as f64).round() as i32;
            let b = ys.end - (h * (s + 1) as f64 / steps as f64).round() as i32;
            let v = c0 + (c1 - c0) * (s as f64 + 0.5) / steps as f64;
            root.draw(&Rectangle::new([(x0, b), (x1, a)], color(v).filled()))?;
        }
        root.draw(&Rectangle::new([(x0, ys.start), (x1, ys.end)], BLACK.stroke_width(1)))?;
        let y_of = |v: f64| ys.end - ((v - c0) / (c1 - c0) * h).round() as i32;
        let label = font(SMALL).pos(Pos::new(HPos::Left, VPos::Center));
        // The data's own extremes at the bar's ends, round values between.
        let end = |v: f64| tick(&((v * 10.0).round() / 10.0));
        let mut marks = vec![(vmin, end(vmin)), (vmax, end(vmax))];
        let step = [1.0, 2.0, 5.0, 10.0, 20.0].into_iter().find(|s| (c1 - c0) / s <= 6.0).unwrap_or(50.0);
        let mut v = (c0 / step).ceil() * step;
        while v < c1 {
            if (v - vmin).abs() > 0.08 * (c1 - c0) && (vmax - v).abs() > 0.08 * (c1 - c0) {
                marks.push((v, tick(&v)));
            }
            v += step;
        }
        for (v, text) in marks {
            let y = y_of(v);
            root.draw(&PathElement::new(vec![(x1, y), (x1 + 5, y)], BLACK.stroke_width(1)))?;
            root.draw(&Text::new(text, (x1 + 8, y), label.clone()))?;
        }
        let desc = font(LABEL).transform(FontTransform::Rotate90).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw(&Text::new("wind speed (m/s)", (x1 + 80, (ys.start + ys.end) / 2), desc))?;
        Ok(())
    })
}

/// Mean net power versus UCB alpha, one line per sensor with its 95 %
/// band and its best alpha marked.
pub fn power_vs_alpha(r: &StudyReport, _: &Timeline) -> Result<String, FigureError> {
    let ys = r.ucb_sweep.iter().flat_map(|p| {
        let ci = p.ci95.unwrap_or([p.mean_power_kw; 2]);
        [p.mean_power_kw, ci[0], ci[1]]
    });
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    let pad = 0.05 * (hi - lo).max(1e-3);
    let (a0, a1) = r.ucb_sweep.iter().fold((1.0f64, 0.0f64), |(a, b), p| (a.min(p.alpha), b.max(p.alpha)));
    let banded = r.ucb_sweep.iter().any(|p| p.ci95.is_some());
    svg((WIDTH, 600), |root| {
        let (body, foot) = page(root, "UCB: mean net power versus alpha, per sensor", 44)?;
        let mut chart = plot_on(&body, 24).build_cartesian_2d(a0..a1.max(a0 + 1e-3), (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("UCB quantile level alpha (dimensionless)")
            .y_desc("mean net power (kW)")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style(font(SMALL))
            .axis_desc_style(font(LABEL))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let mut keys = Vec::new();
        for sensor in Sensor::ALL {
            let c = sensor_color(sensor);
            let pts: Vec<_> = r.ucb_sweep.iter().filter(|p| p.sensor == sensor).collect();
            if pts.iter().all(|p| p.ci95.is_some()) && !pts.is_empty() {
                let mut band: Vec<(f64, f64)> = pts.iter().map(|p| (p.alpha, p.ci95.map_or(0.0, |c| c[1]))).collect();
                band.extend(pts.iter().rev().map(|p| (p.alpha, p.ci95.map_or(0.0, |c| c[0]))));
                chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.11).filled())))?;
            }
            chart.draw_series(LineSeries::new(pts.iter().map(|p| (p.alpha, p.mean_power_kw)), c.stroke_width(3)))?;
            if let Some(best) = pts.iter().copied().reduce(|a, b| if b.mean_power_kw > a.mean_power_kw { b } else { a })
            {
                chart.draw_series(std::iter::once(Circle::new((best.alpha, best.mean_power_kw), 6, c.filled())))?;
            }
            keys.push((sensor.name().to_string(), Key::Line(c, 3, None)));
        }
        if banded {
            keys.push(("shaded: 95 % interval; dot: best alpha".to_string(), Key::Patch(RGBColor(200, 200, 200))));
        } else {
            keys.push(("dot: best alpha".to_string(), Key::Patch(RGBColor(200, 200, 200))));
        }
        legend(&foot, &keys)?;
        Ok(())
    })
}

/// A scenario's short label under its bar (the sensor is its colour).
fn objective_label(objective: &str, alpha: Option<f64>) -> String {
    match objective {
        "expected_energy" => "EE".to_string(),
        "ucb" => alpha.map_or("UCB".to_string(), |a| format!("UCB {a:.2}")),
        "probability_of_improvement" => "PI".to_string(),
        o => o.to_string(),
    }
}

/// The x axis of a bar chart over the nine scenarios.
pub(crate) const SCENARIO_AXIS: &str =
    "scenario: objective (EE expected energy, PI probability of improvement, UCB at its best alpha)";

/// A bar chart's mesh (no x labels: the slots' ticks are drawn by
/// [`x_ticks`]), its axes described by `x` and `y`.
pub(crate) fn bar_mesh(chart: &mut Chart<'_, '_>, x: &str, y: &str) -> Result<(), FigureError> {
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc(x)
        .y_desc(y)
        .x_labels(0)
        .y_label_formatter(&tick)
        .label_style(font(SMALL))
        .axis_desc_style(font(LABEL))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    Ok(())
}

/// Bar chart of the nine scenarios with their 95 % intervals as error bars
/// and the baselines as horizontal lines.
pub fn scenarios(r: &StudyReport, _: &Timeline) -> Result<String, FigureError> {
    let b = &r.baselines;
    let mut lines = vec![
        ("omniscient".to_string(), b.omniscient.metrics.mean_power_kw, Key::Line(BLACK, 2, None)),
        (
            format!("fixed best ({} m)", b.fixed_best.altitude_m.map_or("-".into(), |h| tick(&h))),
            b.fixed_best.metrics.mean_power_kw,
            Key::Dashed(RGBColor(90, 90, 90)),
        ),
        (
            format!("fixed worst ({} m)", b.fixed_worst.altitude_m.map_or("-".into(), |h| tick(&h))),
            b.fixed_worst.metrics.mean_power_kw,
            Key::Line(RGBColor(160, 160, 160), 2, None),
        ),
    ];
    if let Some(t) = &b.fixed_trained_best {
        lines.push((
            format!("fixed trained best ({} m)", t.altitude_m.map_or("-".into(), |h| tick(&h))),
            t.metrics.mean_power_kw,
            Key::Dashed(RGBColor(204, 121, 167)),
        ));
    }
    let vals = r
        .scenarios
        .iter()
        .flat_map(|s| {
            let ci = s.ci95.unwrap_or([s.metrics.mean_power_kw; 2]);
            [s.metrics.mean_power_kw, ci[0], ci[1]]
        })
        .chain(lines.iter().map(|l| l.1));
    let (lo, hi) = vals.fold((0.0f64, 0.0f64), |(a, c), v| (a.min(v), c.max(v)));
    let n = r.scenarios.len();
    let names: Vec<String> = r.scenarios.iter().map(|s| objective_label(s.objective, s.alpha)).collect();
    let ticks: Vec<(f64, String)> = names.iter().enumerate().map(|(k, s)| (k as f64 + 0.5, s.clone())).collect();
    svg((WIDTH, 640), |root| {
        let (body, foot) = page(root, "Mean net power per scenario (95 % intervals) against the baselines", 84)?;
        let (keys1, keys2) = foot.split_vertically(40);
        let mut chart = bars(&body, n, [lo, hi], SCENARIO_AXIS, "mean net power (kW)")?;
        chart.draw_series(r.scenarios.iter().enumerate().map(|(k, s)| {
            Rectangle::new(
                [(k as f64 + 0.18, 0.0), (k as f64 + 0.82, s.metrics.mean_power_kw)],
                sensor_color(s.sensor).filled(),
            )
        }))?;
        for (name, v, key) in &lines {
            let _ = name;
            let style = |c: &RGBColor| c.stroke_width(2);
            match key {
                Key::Dashed(c) => {
                    chart.draw_series(DashedLineSeries::new(vec![(0.0, *v), (n as f64, *v)], 10, 6, style(c)))?;
                }
                Key::Line(c, ..) | Key::Patch(c) => {
                    chart.draw_series(LineSeries::new(vec![(0.0, *v), (n as f64, *v)], style(c)))?;
                }
            }
        }
        chart.draw_series(r.scenarios.iter().enumerate().filter_map(|(k, s)| {
            let [a, b] = s.ci95?;
            Some(ErrorBar::new_vertical(k as f64 + 0.5, a, s.metrics.mean_power_kw, b, BLACK.stroke_width(2), 14))
        }))?;
        let sensors: Vec<(String, Key)> =
            Sensor::ALL.iter().map(|&s| (format!("{} sensor", s.name()), Key::Patch(sensor_color(s)))).collect();
        let mut sensors = sensors;
        if r.scenarios.iter().any(|s| s.ci95.is_some()) {
            sensors.push(("95 % interval".to_string(), Key::Line(BLACK, 2, None)));
        }
        legend(&keys1, &sensors)?;
        let baselines: Vec<(String, Key)> = lines.into_iter().map(|(name, _, key)| (name, key)).collect();
        legend(&keys2, &baselines)?;
        x_ticks(root, &chart, &ticks)?;
        Ok(())
    })
}

/// Height of one claim's panel in the forest plot, per row of values.
const PANEL_BASE: u32 = 92;
const PANEL_ROW: u32 = 34;

/// Forest plot of the findings: per claim, its band (shaded, METHOD.md
/// section 8), the measured value with its 95 % interval (the two parts of a
/// two-sensor claim on rows of their own), the verdict in the title and the
/// colour of the marks, and an x axis labelled with the value's unit.
pub fn findings(r: &StudyReport, _: &Timeline) -> Result<String, FigureError> {
    let views: Vec<FindingView> = r.findings.iter().map(FindingView::of).collect();
    let rows_of = |f: &FindingView| f.rows().len().max(1) as u32;
    let heights: Vec<u32> = views.iter().map(|f| PANEL_BASE + PANEL_ROW * rows_of(f)).collect();
    let head = 76;
    let total = head + heights.iter().sum::<u32>() + 10;
    svg((WIDTH, total), |root| {
        let (top, mut body) = root.split_vertically(head);
        top.draw(&Text::new(
            "Findings: measured value and 95 % interval against the band where the claim holds (shaded)",
            (WIDTH as i32 / 2, 22),
            font(TITLE - 2).pos(Pos::new(HPos::Center, VPos::Center)),
        ))?;
        let (_, keys) = top.split_vertically(40);
        legend(
            &keys,
            &Verdict::ALL.iter().map(|&v| (v.name().to_string(), Key::Patch(verdict_color(v)))).collect::<Vec<_>>(),
        )?;
        for (f, h) in views.iter().zip(&heights) {
            let (panel, rest) = body.split_vertically(*h);
            body = rest;
            finding_panel(&panel, f)?;
        }
        Ok(())
    })
}

fn finding_panel(panel: &Area<'_>, f: &FindingView) -> Result<(), FigureError> {
    let rows = f.rows();
    let mut xs: Vec<f64> =
        rows.iter().flat_map(|r| [r.value, r.ci95.map(|c| c[0]), r.ci95.map(|c| c[1])]).flatten().collect();
    xs.extend(f.band.iter().flatten());
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (-1.0, 1.0) };
    let pad = 0.12 * (hi - lo).max(1e-3);
    let (x0, x1) = (lo - pad, hi + pad);
    let color = verdict_color(f.verdict);
    let basis = match f.basis.as_deref() {
        Some("point") => " (by the point value)",
        _ => "",
    };
    let caption = format!("[{}] {}{basis}", f.verdict.name(), f.claim);
    let (title, area) = panel.split_vertically(30);
    title.draw(&Text::new(caption, (12, 18), font(LABEL).color(&color).pos(Pos::new(HPos::Left, VPos::Center))))?;
    let n = rows.len().max(1);
    let mut chart = ChartBuilder::on(&area)
        .margin_left(10)
        .margin_right(24)
        .x_label_area_size(44)
        .y_label_area_size(120)
        .build_cartesian_2d(x0..x1, -0.5..(n as f64 - 0.5))?;
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    let yl = |y: &f64| labels.get(y.round().max(0.0) as usize).cloned().unwrap_or_default();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n)
        .x_labels(8)
        .x_desc(unit(&f.claim))
        .x_label_formatter(&tick)
        .y_label_formatter(&yl)
        .label_style(font(SMALL))
        .axis_desc_style(font(SMALL))
        .light_line_style(RGBColor(245, 245, 245))
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    let band = (f.band[0].unwrap_or(x0).max(x0), f.band[1].unwrap_or(x1).min(x1));
    if band.0 < band.1 {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(band.0, -0.5), (band.1, n as f64 - 0.5)],
            RGBColor(0, 158, 115).mix(0.16).filled(),
        )))?;
    }
    for (k, row) in rows.iter().enumerate() {
        let y = k as f64;
        let c = verdict_color(row.verdict);
        if let Some([a, b]) = row.ci95 {
            chart.draw_series(std::iter::once(ErrorBar::new_horizontal(
                y,
                a,
                row.value.unwrap_or(a),
                b,
                c.stroke_width(3),
                12,
            )))?;
        }
        match row.value {
            Some(v) => {
                chart.draw_series(std::iter::once(Circle::new((v, y), 7, c.filled())))?;
            }
            None => {
                let why = f.reason.clone().unwrap_or_else(|| "no value on this record".to_string());
                chart.draw_series(std::iter::once(Text::new(
                    format!("not assessed: {why}"),
                    (x0 + 0.02 * (x1 - x0), y),
                    font(SMALL).color(&c).pos(Pos::new(HPos::Left, VPos::Center)),
                )))?;
            }
        }
    }
    Ok(())
}

/// A bar chart's frame on `body`: `n` slots of width 1 along x (labelled
/// by [`x_ticks`]), y over `[lo, hi]` of the values with a margin, the
/// mesh and the axis descriptions drawn.
fn bars<'a, 'b>(
    body: &'a Area<'b>,
    n: usize,
    [lo, hi]: [f64; 2],
    x: &str,
    y: &str,
) -> Result<Chart<'a, 'b>, FigureError> {
    let span = (hi - lo).max(1e-3);
    let mut chart =
        plot_on(body, 24).build_cartesian_2d(0.0..n.max(1) as f64, (lo - 0.02 * span)..(hi + 0.06 * span))?;
    bar_mesh(&mut chart, x, y)?;
    Ok(chart)
}
