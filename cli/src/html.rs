//! `report.html`: the whole study on one self-contained page (no script, no
//! style sheet, font or image fetched from anywhere; the figures inline as
//! SVG), readable on a phone (tables scroll sideways, figures shrink to the
//! screen's width) and printable (no figure split across pages).
//!
//! Numbers come from the report's JSON form, the fields of `study.json`, so
//! that the page shows exactly what the report says (a `null` shows as
//! `n/a`).

use crate::figures::{text_on, tick, verdict_color};
use crate::report::{baselines, Extras};
use crate::verdicts::{FindingView, Verdict};
use planner::power::PowerInfo;
use planner::study::{ForecastStudy, StudyReport};
use serde_json::Value;
use std::fmt::Write as _;

/// Text with `&`, `<`, `>` and `"` escaped for HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;margin:0 auto;max-width:1160px;padding:0 14px 40px;color:#1a1a1a;line-height:1.45}
h1{font-size:1.6em;margin:18px 0 4px}h2{font-size:1.25em;margin:28px 0 8px;border-bottom:1px solid #ccc}
.meta{color:#555;margin:0 0 10px}
.wrap{overflow-x:auto;-webkit-overflow-scrolling:touch}
table{border-collapse:collapse;font-size:.92em;margin:4px 0 10px}
th,td{padding:4px 8px;border-bottom:1px solid #e3e3e3;text-align:left;vertical-align:top}
td.n,th.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
th{background:#f4f4f4}
dl{display:grid;grid-template-columns:minmax(7em,max-content) 1fr;gap:2px 14px;margin:0}\ndt{overflow-wrap:anywhere}
dt{color:#555}dd{margin:0;overflow-wrap:anywhere}
code{font-size:.95em}
.v{display:inline-block;padding:1px 7px;border-radius:4px;font-weight:600;white-space:nowrap}
.part td:first-child{padding-left:22px}
figure{margin:14px 0 22px;break-inside:avoid;page-break-inside:avoid}
figure svg{width:100%;height:auto;display:block}
figcaption{color:#444;font-size:.95em;margin-top:4px}
@media print{body{max-width:none;padding:0}.wrap{overflow:visible}h2{break-after:avoid}table{font-size:8.5pt}}
";

fn num(v: &Value, digits: usize) -> String {
    match v.as_f64() {
        Some(x) if v.is_u64() || v.is_i64() => format!("{x}"),
        Some(x) => format!("{x:.digits$}"),
        None => "n/a".to_string(),
    }
}

fn interval(ci: &Value, digits: usize) -> String {
    match ci.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect::<Vec<_>>()) {
        Some(a) if a.len() == 2 => format!("[{:.digits$}, {:.digits$}]", a[0], a[1]),
        _ => "n/a".to_string(),
    }
}

fn band(b: [Option<f64>; 2]) -> String {
    match b {
        [Some(lo), Some(hi)] => format!("[{lo}, {hi}]"),
        [None, Some(hi)] => format!("&le; {hi}"),
        [Some(lo), None] => format!("&ge; {lo}"),
        [None, None] => "any".to_string(),
    }
}

/// A JSON object's leaves as `(dotted key, text)` rows.
fn leaves(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                leaves(&key, x, out);
            }
        }
        Value::Null => out.push((prefix.to_string(), "none".to_string())),
        Value::String(s) => out.push((prefix.to_string(), s.clone())),
        Value::Number(n) => out.push((prefix.to_string(), n.as_f64().map_or(n.to_string(), |x| tick(&x)))),
        x => out.push((prefix.to_string(), x.to_string())),
    }
}

/// What the report says of the power model (METHOD.md sections 2 and 12).
fn power_rows(power: &PowerInfo) -> Vec<(String, String)> {
    let range = |x: &[f64], unit: &str| match (x.first(), x.last()) {
        (Some(a), Some(b)) => format!("{}, {} to {} {unit}", x.len(), tick(a), tick(b)),
        _ => "none".to_string(),
    };
    match power {
        PowerInfo::Paper => vec![("model".to_string(), "paper: p1 = k1 min(v_r, v)³ (METHOD.md 2)".to_string())],
        PowerInfo::Table { path, sha256, speeds, heights } => vec![
            ("model".to_string(), "table: p1 = P_gen(v, h), bilinear (METHOD.md 12); v_r and k1 unused".to_string()),
            ("path".to_string(), path.clone()),
            ("sha256".to_string(), sha256.clone()),
            ("speeds".to_string(), range(speeds, "m/s")),
            ("heights".to_string(), range(heights, "m")),
        ],
    }
}

/// A parameter's name with its unit (METHOD.md section 1).
fn with_unit(key: &str) -> String {
    let unit = match key {
        "h_min" | "h_max" | "h_start" => "m",
        "r_max" => "km/min",
        "tau_s" => "s",
        "horizon" => "intervals",
        "v_r" | "v_cap" => "m/s",
        "k1" => "kW s³/m³",
        "k2" => "kW s²/m²",
        "k3" => "kW s²/(m² km)",
        _ => return key.to_string(),
    };
    format!("{key} ({unit})")
}

fn definitions(s: &mut String, rows: &[(String, String)]) {
    s.push_str("<dl>\n");
    for (k, v) in rows {
        let _ = writeln!(s, "<dt>{}</dt><dd>{}</dd>", escape(k), escape(v));
    }
    s.push_str("</dl>\n");
}

/// The badge of a verdict: its name on its colour, in the text colour
/// that colour needs ([`text_on`]).
pub fn badge(v: Verdict) -> String {
    let c = verdict_color(v);
    let t = text_on(c);
    format!(
        "<span class=\"v\" style=\"background:#{:02x}{:02x}{:02x};color:#{:02x}{:02x}{:02x}\">{}</span>",
        c.0,
        c.1,
        c.2,
        t.0,
        t.1,
        t.2,
        v.name()
    )
}

const RUN_COLUMNS: &str = "<th class=n>net kW</th><th class=n>95 % interval</th><th class=n>p1 kW</th><th class=n>p2 kW</th><th class=n>p3 kW</th><th class=n>ratio</th><th class=n>travel km</th><th class=n>moves</th>";

/// The metric cells of a run (a scenario or a baseline) from its JSON form.
fn run_cells(v: &Value) -> String {
    format!(
        "<td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td>",
        num(&v["mean_power_kw"], 3),
        interval(&v["ci95"], 2),
        num(&v["p1_kw"], 3),
        num(&v["p2_kw"], 3),
        num(&v["p3_kw"], 3),
        num(&v["ratio"], 4),
        num(&v["travel_km"], 2),
        num(&v["moves"], 0),
    )
}

/// The study's page: `figures` are the figures' titles and SVG texts.
pub fn study(r: &StudyReport, extras: &Extras, figures: &[(&str, String)]) -> String {
    study_with(r, extras, figures, "")
}

/// [`study`] with `section` (HTML: a study of several forecasts' own) after
/// the figures.
pub fn study_with(r: &StudyReport, extras: &Extras, figures: &[(&str, String)], section: &str) -> String {
    let json = serde_json::to_value(r).unwrap_or(Value::Null);
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>awe study: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        escape(&r.record.path)
    );
    let _ = writeln!(s, "<h1>Altitude control study</h1>");
    let _ = writeln!(
        s,
        "<p class=meta>awe {} &middot; planner {} &middot; computed in {:.1} s</p>",
        env!("CARGO_PKG_VERSION"),
        escape(r.planner.name()),
        r.wall_time_s
    );

    s.push_str("<h2 id=record>Record</h2>\n");
    let g = &r.record.gates_m;
    let gates = match (g.first(), g.last()) {
        (Some(a), Some(b)) => format!("{} operating gates, {a} to {b} m", g.len()),
        _ => "none".to_string(),
    };
    let mut rows = vec![
        ("path".to_string(), r.record.path.clone()),
        ("sha256".to_string(), r.record.sha256.clone()),
        ("intervals".to_string(), format!("{} of {} s", r.record.intervals, r.params.tau_s)),
    ];
    if let Some([a, b]) = &extras.span {
        rows.push(("span".to_string(), format!("{a} to {b} (interval starts)")));
    }
    rows.push(("gates".to_string(), gates));
    rows.push(("filled values".to_string(), extras.filled.to_string()));
    if let Some(n) = &extras.note {
        rows.push(("reading".to_string(), n.clone()));
    }
    definitions(&mut s, &rows);

    s.push_str("<h2 id=parameters>Parameters</h2>\n");
    let mut rows = Vec::new();
    leaves("", &json["params"], &mut rows);
    let rows: Vec<(String, String)> = rows.into_iter().map(|(k, v)| (with_unit(&k), v)).collect();
    definitions(&mut s, &rows);
    s.push_str("<h2 id=power>Power model</h2>\n");
    definitions(&mut s, &power_rows(&r.power));
    s.push_str("<h2 id=evaluation>Evaluation</h2>\n");
    let mut rows = vec![("planner".to_string(), r.planner.name().to_string())];
    leaves("", &json["evaluation"], &mut rows);
    let sg = r.sigma;
    // Shear and GP-KF use their fitted values (listed above), not Sigma.
    let label = match r.evaluation.fitted.as_ref().and_then(crate::fit::summary) {
        None => "sigma (hh, ht, tt)".to_string(),
        Some(_) => {
            format!("sigma (hh, ht, tt) of METHOD.md 4, unused by the {} forecast", r.evaluation.forecast.name())
        }
    };
    rows.push((label, format!("{:.4}, {:.4}, {:.4}", sg[0][0], sg[0][1], sg[1][1])));
    definitions(&mut s, &rows);

    s.push_str("<h2 id=scenarios>Scenarios</h2>\n<div class=wrap><table>\n");
    let _ = writeln!(s, "<tr><th>sensor</th><th>objective</th><th class=n>alpha</th>{RUN_COLUMNS}</tr>");
    for v in json["scenarios"].as_array().into_iter().flatten() {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td class=n>{}</td>{}</tr>",
            escape(v["sensor"].as_str().unwrap_or("")),
            escape(&v["objective"].as_str().unwrap_or("").replace('_', " ")),
            if v["alpha"].is_null() { "-".to_string() } else { num(&v["alpha"], 2) },
            run_cells(v)
        );
    }
    s.push_str("</table></div>\n");

    s.push_str("<h2 id=baselines>Baselines</h2>\n<div class=wrap><table>\n");
    let _ = writeln!(s, "<tr><th>baseline</th><th class=n>altitude m</th>{RUN_COLUMNS}</tr>");
    for (name, b) in baselines(r) {
        let v = &serde_json::to_value(b).unwrap_or(Value::Null);
        let alt = if v["altitude_m"].is_null() { "-".to_string() } else { num(&v["altitude_m"], 0) };
        let _ =
            writeln!(s, "<tr><td>{}</td><td class=n>{alt}</td>{}</tr>", escape(&name.replace('_', " ")), run_cells(v));
    }
    s.push_str("</table></div>\n");
    s.push_str(&export_limit(r));

    s.push_str("<h2 id=findings>Findings</h2>\n");
    if let Some(why) = &r.evaluation.bootstrap.ci95_reason {
        let _ =
            writeln!(s, "<p><b>No 95 % intervals</b> ({}): the verdicts rest on the point values.</p>", escape(why));
    }
    s.push_str(
        "<p>Each claim of the reference study, judged by METHOD.md section 8: <b>holds</b> when the 95 % interval lies \
         inside the band, <b>fails</b> when it lies outside, <b>inconclusive</b> when it meets both, <b>n/a</b> when the \
         record cannot assess it; without an interval, by the point value.</p>\n<div class=wrap><table>\n\
         <tr><th>verdict</th><th>claim</th><th class=n>value</th><th class=n>95 % interval</th><th class=n>band</th><th>measured</th></tr>\n",
    );
    for f in r.findings.iter().map(FindingView::of) {
        let mut note = escape(&f.measured);
        if f.basis.as_deref() == Some("point") {
            note += " <i>(judged by the point value)</i>";
        }
        if let Some(why) = &f.reason {
            let _ = write!(note, " <i>(n/a: {})</i>", escape(why));
        }
        let value = f.value.map_or("n/a".to_string(), |v| format!("{v:.4}"));
        let ci = f.ci95.map_or("n/a".to_string(), |[a, b]| format!("[{a:.4}, {b:.4}]"));
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td class=n>{value}</td><td class=n>{ci}</td><td class=n>{}</td><td>{note}</td></tr>",
            badge(f.verdict),
            escape(&f.claim),
            band(f.band)
        );
        for p in &f.parts {
            let _ = writeln!(
                s,
                "<tr class=part><td>{}</td><td>part: {}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td></td></tr>",
                badge(p.verdict),
                escape(&p.label),
                p.value.map_or("n/a".to_string(), |v| format!("{v:.4}")),
                p.ci95.map_or("n/a".to_string(), |[a, b]| format!("[{a:.4}, {b:.4}]")),
                band(f.band)
            );
        }
    }
    s.push_str("</table></div>\n");

    s.push_str("<h2 id=figures>Figures</h2>\n");
    for (title, svg) in figures {
        let _ = writeln!(s, "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>", strip_prolog(svg), escape(title));
    }
    s.push_str(section);
    let _ = writeln!(
        s,
        "<p class=meta>Written by awe {} (awe-altitude). The same numbers are in study.json and study.csv beside this page.</p>\n</body>\n</html>",
        env!("CARGO_PKG_VERSION")
    );
    s
}

/// An SVG document's `<svg>` element, without an XML declaration before it.
fn strip_prolog(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..])
}

/// The report page's section on the export limit (after the baselines);
/// empty without a limit.
fn export_limit(r: &StudyReport) -> String {
    let Some(info) = &r.export_limit else { return String::new() };
    let mut s = String::from("<h2 id=export-limit>Export limit</h2>\n");
    let _ = writeln!(
        s,
        "<p>Every run flew under the export limit of METHOD.md section 14: {}. The cap-aware controllers plan their \
         horizon with the cap of the epoch; the cap-blind ones plan without it and are curtailed. Curtailed: the mean \
         of <i>P</i><sub>gen</sub> &minus; <i>p</i><sub>1</sub>, and its energy over the evaluated part.</p>",
        escape(&crate::cap::describe(info))
    );
    s.push_str(
        "<div class=wrap><table>\n<tr><th>sensor</th><th>best cap-aware</th><th>net kW</th><th>curtailed kW</th>\
         <th>curtailed MWh</th><th>best cap-blind</th><th>net kW</th><th>curtailed kW</th><th>curtailed MWh</th>\
         <th>aware &minus; blind kW</th><th>95 % interval</th></tr>\n",
    );
    for c in &r.cap_comparison {
        let ci = c.ci95.map_or("&ndash;".to_string(), |[lo, hi]| format!("[{lo:+.3}, {hi:+.3}]"));
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td>\
             <td>{:.3}</td><td>{:+.3}</td><td>{ci}</td></tr>",
            c.sensor.name(),
            escape(&c.aware),
            c.aware_kw,
            c.aware_curtailed_kw,
            c.aware_curtailed_mwh,
            escape(&c.blind),
            c.blind_kw,
            c.blind_curtailed_kw,
            c.blind_curtailed_mwh,
            c.difference_kw
        );
    }
    s.push_str("</table></div>\n");
    s
}

/// The section of a study of several forecasts (METHOD.md 13.4): the
/// comparison with its figure, the two findings, the fitted values and the
/// skill table.
pub fn forecasts(r: &ForecastStudy, figure: &str) -> String {
    let mut s = String::new();
    s.push_str("<h2 id=forecasts>Forecasts</h2>\n");
    let _ = writeln!(
        s,
        "<p>The study once per forecast model ({}), on the same resamples; the sections above are the {} study's. \
         Per sensor, the best strategy (re-chosen on each resample among EE, PI and every swept alpha):</p>",
        escape(&r.forecasts.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")),
        escape(r.forecasts.first().map_or("", |m| m.name()))
    );
    s.push_str("<div class=wrap><table>\n<tr><th>sensor</th><th>forecast</th><th>best strategy</th><th class=n>net kW</th><th class=n>95 % interval</th></tr>\n");
    for c in &r.comparison {
        for m in &c.models {
            let ci = m.ci95.map_or("n/a".to_string(), |[a, b]| format!("[{a:.3}, {b:.3}]"));
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=n>{:.3}</td><td class=n>{ci}</td></tr>",
                escape(c.sensor.name()),
                escape(m.forecast.name()),
                escape(&m.strategy),
                m.mean_power_kw
            );
        }
    }
    s.push_str("</table></div>\n");
    let _ = writeln!(
        s,
        "<figure>\n{}\n<figcaption>Best net power per sensor under each forecast</figcaption>\n</figure>",
        strip_prolog(figure)
    );
    if !r.findings.is_empty() {
        s.push_str("<div class=wrap><table>\n<tr><th>verdict</th><th>claim (beyond the paper)</th><th class=n>value</th><th class=n>95 % interval</th><th>measured</th></tr>\n");
        for f in &r.findings {
            let mut note = escape(&f.measured);
            if let Some(why) = &f.reason {
                let _ = write!(note, " <i>(n/a: {})</i>", escape(why));
            }
            let value = f.value.map_or("n/a".to_string(), |v| format!("{v:.4}"));
            let ci = f.ci95.map_or("n/a".to_string(), |[a, b]| format!("[{a:.4}, {b:.4}]"));
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td class=n>{value}</td><td class=n>{ci}</td><td>{note}</td></tr>",
                badge(f.verdict),
                escape(&f.claim)
            );
        }
        s.push_str("</table></div>\n");
    }
    s.push_str("<h3>Fitted values</h3>\n");
    for st in &r.studies {
        if let Some(fitted) = &st.evaluation.fitted {
            let mut rows = Vec::new();
            leaves("", &serde_json::to_value(fitted).unwrap_or(Value::Null), &mut rows);
            definitions(&mut s, &rows);
        }
    }
    s.push_str("<h3>Forecast skill (METHOD.md 13.3)</h3>\n<div class=wrap><table>\n<tr><th>forecast</th><th>sensor</th><th>objective</th><th class=n>lead</th><th class=n>scored</th><th class=n>RMSE m/s</th><th class=n>CRPS m/s</th></tr>\n");
    for sk in &r.skill {
        for l in &sk.leads {
            let f = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{v:.4}"));
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td></tr>",
                escape(sk.forecast.name()),
                escape(sk.sensor.name()),
                escape(&crate::report::objective(sk.objective, sk.alpha)),
                l.lead,
                l.scored,
                f(l.rmse),
                f(l.crps)
            );
        }
    }
    s.push_str("</table></div>\n");
    s
}
