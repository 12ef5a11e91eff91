//! The figure of a study of several forecasts (METHOD.md 13.4): per
//! sensor, the best strategy's mean net power under each model, with its
//! interval; and each model's colour.

use super::*;
use planner::forecast::ForecastModel;
use planner::study::ForecastStudy;

/// A forecast model's colour (Okabe-Ito): persistence grey, shear orange,
/// gpkf blue, memory reddish purple.
pub fn model_color(m: ForecastModel) -> RGBColor {
    match m {
        ForecastModel::Persistence => RGBColor(153, 153, 153),
        ForecastModel::Shear => RGBColor(230, 159, 0),
        ForecastModel::Gpkf => RGBColor(0, 114, 178),
        ForecastModel::Memory => RGBColor(204, 121, 167),
    }
}

/// A study of several forecasts (METHOD.md 13.4): per sensor, the best
/// strategy's mean net power under each model, with its 95 % interval.
pub fn forecasts(r: &ForecastStudy) -> Result<String, FigureError> {
    let models = r.forecasts.len().max(1);
    let vals = r.comparison.iter().flat_map(|c| c.models.iter()).flat_map(|m| {
        let ci = m.ci95.unwrap_or([m.mean_power_kw; 2]);
        [m.mean_power_kw, ci[0], ci[1]]
    });
    let (lo, hi) = vals.fold((0.0f64, 0.0f64), |(a, c), v| (a.min(v), c.max(v)));
    let n = r.comparison.len();
    let ticks: Vec<(f64, String)> =
        r.comparison.iter().enumerate().map(|(k, c)| (k as f64 + 0.5, format!("{} sensor", c.sensor.name()))).collect();
    let width = 0.8 / models as f64;
    let x = |k: usize, m: usize| k as f64 + 0.1 + width * m as f64;
    svg((WIDTH, 600), |root| {
        let (body, foot) = page(root, "Best strategy per sensor under each forecast (95 % intervals)", 44)?;
        let mut chart = bars(&body, n, [lo, hi], "sensor configuration", "mean net power of the best strategy (kW)")?;
        for (k, c) in r.comparison.iter().enumerate() {
            chart.draw_series(c.models.iter().enumerate().map(|(m, p)| {
                Rectangle::new(
                    [(x(k, m) + 0.08 * width, 0.0), (x(k, m) + 0.92 * width, p.mean_power_kw)],
                    model_color(p.forecast).filled(),
                )
            }))?;
            chart.draw_series(c.models.iter().enumerate().filter_map(|(m, p)| {
                let [a, b] = p.ci95?;
                Some(ErrorBar::new_vertical(x(k, m) + 0.5 * width, a, p.mean_power_kw, b, BLACK.stroke_width(2), 12))
            }))?;
        }
        let mut keys: Vec<(String, Key)> =
            r.forecasts.iter().map(|&m| (m.name().to_string(), Key::Patch(model_color(m)))).collect();
        if r.comparison.iter().flat_map(|c| &c.models).any(|m| m.ci95.is_some()) {
            keys.push(("95 % interval".to_string(), Key::Line(BLACK, 2, None)));
        }
        legend(&foot, &keys)?;
        x_ticks(root, &chart, &ticks)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_show_integers_without_a_point() {
        for (v, want) in [
            (1000.0, "1000"),
            (20.0, "20"),
            (0.55, "0.55"),
            (-0.0, "0"),
            (-1.5, "-1.5"),
            (1e-7, "0"),
            (0.1 + 0.2, "0.3"),
        ] {
            assert_eq!(tick(&v), want, "{v}");
        }
    }

    #[test]
    fn text_is_dark_on_light_cells_and_light_on_dark_ones() {
        assert_eq!(text_on(RGBColor(253, 231, 37)), BLACK, "viridis yellow");
        assert_eq!(text_on(RGBColor(68, 1, 84)), WHITE, "viridis purple");
        for v in Verdict::ALL {
            // Each verdict's colour carries white text at WCAG's 4.5:1.
            assert!(1.05 / (luminance(verdict_color(v)) + 0.05) >= 4.5, "{v:?}");
        }
    }

    #[test]
    fn time_ticks_fall_on_midnights() {
        // 2014-07-01 06:00 UTC: the first day tick is 18 h in.
        let start = 1_404_194_400.0;
        let t = time_ticks(168.0, Some(start));
        assert_eq!(t[0], 18.0);
        assert!(t.windows(2).all(|w| w[1] - w[0] == 24.0));
        assert_eq!(time_label(Some(start), t[0]), "Jul 02");
        assert_eq!(time_label(None, 24.0), "24");
        assert!(time_ticks(6.0, None).len() <= 10);
    }
}
