//! The study's figures and `report.html`, checked in the files themselves
//! (sizes, text sizes, labels and units, the colour bar's range against the
//! data, every scenario, baseline and finding on the page, nothing fetched),
//! and the command line's conventions (results on stdout, diagnostics on
//! stderr, `--json`, `--quiet`, completions, the manual page).

use awe_cli::args::RecordArgs;
use awe_cli::figures::{self, Timeline};
use awe_cli::study::{self as out, Extras};
use awe_cli::verdicts::{unit, FindingView, Verdict};
use planner::evaluation::Evaluation;
use planner::study::{self, StudyReport};
use planner::Params;
use std::process::Command;
use std::sync::OnceLock;

/// A study of the default record (coarse alpha grid, 200 resamples: the
/// figures' content, not the numbers' precision, is under test), with or
/// without a 14-day split.
fn report(split: bool) -> &'static (StudyReport, Extras) {
    static FULL: OnceLock<(StudyReport, Extras)> = OnceLock::new();
    static SPLIT: OnceLock<(StudyReport, Extras)> = OnceLock::new();
    (if split { &SPLIT } else { &FULL }).get_or_init(|| {
        let loaded = RecordArgs { record: None, fill: false, resample: None }.load(None).unwrap();
        let eval = Evaluation { bootstrap: 200, train_days: split.then_some(14.0), ..Evaluation::default() };
        let alphas = study::parse_alphas("0.50:0.99:0.07").unwrap();
        let r = study::run(
            &study::StudyInput::new(&loaded.record, &Params::default(), &alphas)
                .with_sha256(loaded.sha256.clone())
                .with_evaluation(eval.clone()),
            &Default::default(),
        )
        .unwrap();
        let extras = Extras::new(&loaded, &r);
        (r, extras)
    })
}

/// The value of attribute `name` of every element that has it.
fn attrs<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
    let key = format!(" {name}=\"");
    svg.match_indices(&key).map(|(i, _)| &svg[i + key.len()..]).map(|s| &s[..s.find('"').unwrap()]).collect()
}

/// The text content of every `<text>` element.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|s| s[s.find('>').unwrap() + 1..s.find("</text>").unwrap()].trim().to_string())
        .collect()
}

fn has_text(svg: &str, want: &str) -> bool {
    texts(svg).iter().any(|t| t == want)
}

/// What every figure promises: 1100 px wide, no text smaller than 11 px per
/// 1100 px of width, no integer tick written with a decimal point.
fn check_common(name: &str, svg: &str) {
    assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"), "{name}");
    let width: f64 = attrs(svg, "width")[0].parse().unwrap();
    assert_eq!(width, 1100.0, "{name}");
    let sizes: Vec<f64> = attrs(svg, "font-size").iter().map(|s| s.parse().unwrap()).collect();
    assert!(!sizes.is_empty(), "{name}: no text");
    let smallest = sizes.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(smallest >= 11.0 * width / 1100.0, "{name}: text of {smallest} px");
    for t in texts(svg) {
        let integer_with_point = t
            .strip_suffix(".0")
            .is_some_and(|i| !i.is_empty() && i.trim_start_matches('-').chars().all(|c| c.is_ascii_digit()));
        assert!(!integer_with_point, "{name}: tick `{t}`");
    }
}

fn draw(r: &StudyReport, e: &Extras, name: &str) -> String {
    let (_, _, f) = figures::ALL.iter().find(|(n, ..)| *n == name).unwrap();
    f(r, &e.timeline).unwrap()
}

#[test]
fn heat_map_has_a_colour_bar_spanning_the_data_and_dated_time_axis() {
    let (r, e) = report(false);
    let svg = draw(r, e, "heatmap_week.svg");
    check_common("heatmap", &svg);
    // The colour bar's ends are the shown week's extremes, found here
    // independently of the figure code: 7 days of 48 intervals.
    let week: Vec<f64> = (0..7 * 48).flat_map(|k| r.wind.row(k).to_vec()).collect();
    let lo = week.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = week.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let end = |v: f64| figures::tick(&((v * 10.0).round() / 10.0));
    assert!(has_text(&svg, &end(lo)) && has_text(&svg, &end(hi)), "{lo} {hi}");
    assert_eq!(figures::wind_range(r), (lo, hi));
    for label in ["wind speed (m/s)", "altitude (m)", "date (UTC), 2014", "Jul 01", "Jul 08", "omniscient optimum"] {
        assert!(has_text(&svg, label), "missing `{label}`");
    }
    // Viridis, not a rainbow: its darkest end (68, 1, 84) is the colour of the lowest wind.
    assert!(svg.contains("#440154"), "no viridis minimum colour");
    // With a split, the evaluated week starts at the first test day.
    let (r, e) = report(true);
    let svg = draw(r, e, "heatmap_week.svg");
    check_common("heatmap (split)", &svg);
    assert!(texts(&svg).iter().any(|t| t.contains("from 2014-07-15 00:00 UTC")), "{:?}", texts(&svg));
    // Plain seconds (no dates): hours since the first evaluated interval.
    let svg = figures::heatmap(r, &Timeline { start_s: None }).unwrap();
    assert!(has_text(&svg, "time since the first evaluated interval (h)") && has_text(&svg, "24"));
}

#[test]
fn scenario_bars_carry_their_intervals_and_labels() {
    let (r, e) = report(false);
    let svg = draw(r, e, "scenarios.svg");
    check_common("scenarios", &svg);
    for s in &r.scenarios {
        let label = match s.objective {
            "expected_energy" => "EE".to_string(),
            "probability_of_improvement" => "PI".to_string(),
            _ => format!("UCB {:.2}", s.alpha.unwrap()),
        };
        assert!(has_text(&svg, &label), "missing `{label}`");
        assert!(s.ci95.is_some());
    }
    let b = r.baselines.fixed_best.altitude_m.unwrap();
    for label in ["mean net power (kW)", "95 % interval", "omniscient", "single sensor", &format!("fixed best ({b} m)")]
    {
        assert!(has_text(&svg, label), "missing `{label}`");
    }
    // One error bar per scenario, in scenario order: its vertical line's
    // length in pixels over its interval's width in kW is the y axis' one
    // scale (to a pixel of rounding).
    let verticals: Vec<(f64, f64)> = svg
        .split("<line ")
        .skip(1)
        .filter(|l| l.contains("stroke=\"#000000\""))
        .map(|l| {
            let n = |a: &str| attrs(&format!(" {l}"), a)[0].parse::<f64>().unwrap();
            (n("x1") - n("x2"), n("y1") - n("y2"))
        })
        .filter(|(dx, _)| *dx == 0.0)
        .collect();
    assert_eq!(verticals.len(), r.scenarios.len(), "{verticals:?}");
    let width = |s: &planner::study::Scenario| s.ci95.unwrap()[1] - s.ci95.unwrap()[0];
    let scale = verticals[0].1 / width(&r.scenarios[0]);
    for ((_, dy), s) in verticals.iter().zip(&r.scenarios) {
        assert!((dy - scale * width(s)).abs() <= 2.0, "{verticals:?}");
    }
}

#[test]
fn forest_plot_names_each_verdict_and_unit() {
    let (r, e) = report(false);
    let svg = draw(r, e, "findings.svg");
    check_common("findings", &svg);
    for v in Verdict::ALL {
        assert!(has_text(&svg, v.name()), "legend lacks {}", v.name());
    }
    for f in r.findings.iter().map(FindingView::of) {
        assert!(
            texts(&svg).iter().any(|t| t.starts_with(&format!("[{}] {}", f.verdict.name(), f.claim))),
            "{}",
            f.claim
        );
        assert_ne!(unit(&f.claim), "value", "no unit for {}", f.claim);
        assert!(has_text(&svg, unit(&f.claim)));
        for row in f.rows() {
            assert!(has_text(&svg, &row.label), "row {}", row.label);
        }
    }
    let svg = draw(r, e, "power_vs_alpha.svg");
    check_common("power_vs_alpha", &svg);
    for label in ["UCB quantile level alpha (dimensionless)", "mean net power (kW)", "single", "multiple", "remote"] {
        assert!(has_text(&svg, label), "missing `{label}`");
    }
}

#[test]
fn report_html_is_self_contained_and_carries_everything() {
    let (r, e) = report(true);
    let dir = tempfile::tempdir().unwrap();
    let files = out::write(r, e, dir.path()).unwrap();
    assert!(files.iter().any(|f| f.ends_with("report.html")));
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    // Nothing fetched: no script, style sheet, image or link, and no address
    // but the SVG namespace (a name, never fetched).
    let lower = html.to_lowercase();
    for bad in ["<script", "<link", "<img", "<iframe", "src=", "href=", "@import", "url("] {
        assert!(!lower.contains(bad), "report.html contains {bad}");
    }
    assert!(!lower.replace("xmlns=\"http://www.w3.org/2000/svg\"", "").contains("http"), "an address in report.html");
    // The four figures inline, each the very file written beside it.
    assert_eq!(html.matches("<svg").count(), 4);
    for (name, ..) in figures::ALL {
        let svg = std::fs::read_to_string(dir.path().join(name)).unwrap();
        assert!(html.contains(&svg[svg.find("<svg").unwrap()..]), "{name} not inline");
    }
    for want in [
        r.record.sha256.as_str(),
        &r.record.path,
        "2014-07-01T00:00:00Z",
        "2014-08-31T23:30:00Z",
        env!("CARGO_PKG_VERSION"),
    ] {
        assert!(html.contains(want), "missing {want}");
    }
    assert!(html.contains("<dt>filled values</dt><dd>0</dd>"));
    assert!(html.contains("<dt>train_days</dt><dd>14</dd>"));
    assert!(html.contains("<dt>h_max (m)</dt><dd>1000</dd>"));
    for s in &r.scenarios {
        let row = format!("<tr><td>{}</td><td>{}</td>", s.sensor.name(), s.objective.replace('_', " "));
        let line = html.lines().find(|l| l.starts_with(&row)).unwrap_or_else(|| panic!("no row {row}"));
        assert!(line.contains(&format!(">{:.3}<", s.metrics.mean_power_kw)), "{line}");
        let [a, b] = s.ci95.unwrap();
        assert!(line.contains(&format!("[{a:.2}, {b:.2}]")), "{line}");
    }
    for (name, b) in out::baselines(r) {
        let row = format!("<tr><td>{}</td>", name.replace('_', " "));
        let line = html.lines().find(|l| l.starts_with(&row)).unwrap_or_else(|| panic!("no row {row}"));
        assert!(line.contains(&format!(">{:.3}<", b.metrics.mean_power_kw)), "{line}");
    }
    assert_eq!(out::baselines(r).len(), 5, "with a split, the trained baselines too");
    for f in r.findings.iter().map(FindingView::of) {
        let line = html.lines().find(|l| l.contains(&format!("<td>{}</td>", awe_cli::html::escape(&f.claim)))).unwrap();
        assert!(line.contains(&format!(">{}</span>", f.verdict.name())), "{line}");
        if let Some(v) = f.value {
            assert!(line.contains(&format!(">{v:.4}<")), "{line}");
        }
    }
}

fn awe(dir: &std::path::Path, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.success(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn results_go_to_stdout_and_diagnostics_to_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let fast = ["--alphas", "0.50:0.99:0.245", "--bootstrap", "0"];
    let (ok, stdout, stderr) = awe(dir.path(), &[&["study", "--out", "a"][..], &fast].concat());
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("record: ") && stdout.contains("findings of the reference study"), "{stdout}");
    assert!(!stdout.contains("wrote") && !stdout.contains("wall time"), "{stdout}");
    assert!(stderr.contains("wrote a/study.json") && stderr.contains("a/report.html"), "{stderr}");
    assert!(stderr.contains("study wall time"), "{stderr}");

    // --json: exactly study.json on stdout.
    let (ok, stdout, stderr) = awe(dir.path(), &[&["study", "--json", "--out", "b"][..], &fast].concat());
    assert!(ok, "{stderr}");
    assert_eq!(stdout, std::fs::read_to_string(dir.path().join("b/study.json")).unwrap());
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["scenarios"].as_array().unwrap().len(), 9);

    // --quiet: nothing on stderr, the same results on stdout.
    let (ok, stdout, stderr) = awe(dir.path(), &[&["-q", "study", "--json", "--out", "c"][..], &fast].concat());
    assert!(ok);
    assert_eq!(stderr, "");
    assert_eq!(stdout, std::fs::read_to_string(dir.path().join("c/study.json")).unwrap());

    // run: the result line on stdout, the file it wrote on stderr.
    let (ok, stdout, stderr) = awe(dir.path(), &["run", "--baseline", "omniscient", "--trajectory", "t.csv"]);
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("omniscient: mean net power") && stdout.lines().count() == 1, "{stdout}");
    assert_eq!(stderr, "wrote t.csv\n");
    let (ok, stdout, stderr) = awe(dir.path(), &["synth", "--seed", "3", "--out", "s.csv", "--quiet"]);
    assert!(ok && stdout.is_empty() && stderr.is_empty(), "{stdout} {stderr}");
    assert!(dir.path().join("s.csv").exists());
}

#[test]
fn completions_and_the_manual_page_generate() {
    let dir = tempfile::tempdir().unwrap();
    for (shell, marker) in [("bash", "_awe()"), ("zsh", "#compdef awe"), ("fish", "complete -c awe")] {
        let (ok, stdout, stderr) = awe(dir.path(), &["completions", shell]);
        assert!(ok, "{shell}: {stderr}");
        assert!(stdout.contains(marker), "{shell}: {}", &stdout[..stdout.len().min(300)]);
        for word in ["study", "json", "train-days", "completions"] {
            assert!(stdout.contains(word), "{shell} completion lacks {word}");
        }
    }
    let (ok, _, stderr) = awe(dir.path(), &["completions", "tcsh"]);
    assert!(!ok && stderr.contains("tcsh"), "{stderr}");
    let (ok, stdout, _) = awe(dir.path(), &["man"]);
    assert!(ok);
    assert!(stdout.starts_with(".ie") || stdout.contains(".TH awe"), "{}", &stdout[..200]);
    assert!(stdout.contains("study") && stdout.contains("quiet"));
}

#[test]
fn report_html_says_why_a_short_record_has_no_intervals() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("time,150,200,250\n");
    for k in 0..3 * 48 {
        csv.push_str(&format!("{},{},{},{}\n", 1800 * k, 5 + k % 4, 6 + k % 3, 7 + k % 5));
    }
    std::fs::write(dir.path().join("short.csv"), csv).unwrap();
    let (ok, out, err) =
        awe(dir.path(), &["study", "--record", "short.csv", "--alphas", "0.5:0.9:0.2", "--out", "o", "--quiet"]);
    assert!(ok, "{err}");
    assert!(out.contains("no 95 % intervals (3 day blocks; an interval needs at least 10)"), "{out}");
    let html = std::fs::read_to_string(dir.path().join("o/report.html")).unwrap();
    assert!(
        html.contains("<b>No 95 % intervals</b> (3 day blocks; an interval needs at least 10): the verdicts rest on the point values."),
        "report.html does not say why"
    );
}
