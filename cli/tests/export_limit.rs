//! `--export-limit`, `--export-limit-file` and `--cap-blind` (METHOD.md
//! 14) through the `awe` program: the trajectory's power recomputed here
//! from the record by section 14's formula, the cap-aware controller
//! against the cap-blind one where the cap binds, no cap and a constant
//! series as they must be, the study's comparison, and bad caps refused
//! with the parameter, or the file's line and column, named.

use planner::record::{default_record, Record};
use planner::Params;
use std::path::Path;
use std::process::Command;

fn awe(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// The first `k` intervals of the default record, written as a wide CSV.
fn short_record(dir: &Path, k: usize) -> Record {
    let r = default_record();
    let g = r.gates();
    let short = Record {
        times_s: r.times_s[..k].to_vec(),
        speeds: r.speeds[..k * g].to_vec(),
        source: "short".into(),
        ..r.clone()
    };
    short.write_wide_csv(dir.join("short.csv")).unwrap();
    short
}

/// The rows of a CSV as fields, with its header.
fn rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn a_capped_run_never_exceeds_the_cap_and_its_power_is_section_14s() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 400);
    let (code, out, err) = awe(
        d,
        &[
            "run",
            "--record",
            "short.csv",
            "--sensor",
            "remote",
            "--objective",
            "ee",
            "--export-limit",
            "40",
            "--trajectory",
            "t.csv",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("curtailed"), "{out}");
    let (h, rows) = rows(&std::fs::read_to_string(d.join("t.csv")).unwrap());
    assert_eq!(rows.len(), 400);
    let p = Params::default();
    let f = |r: &[String], name: &str| r[col(&h, name)].parse::<f64>().unwrap();
    let (mut capped, mut prev_alt) = (0, 150.0);
    for (k, r) in rows.iter().enumerate() {
        let alt = f(r, "altitude_m");
        let gate = rec.heights_m.iter().position(|&x| x == alt).expect("a record gate");
        let v = rec.speed(k, gate);
        assert_eq!(f(r, "wind_m_s"), v, "interval {k}");
        let u = (alt - prev_alt) / 1000.0;
        assert!((f(r, "move_km") - u).abs() < 1e-12);
        let gen = p.k1 * v.min(p.v_r).powi(3);
        // Section 14's formula; the tolerance covers the order of the sums.
        let want = gen.min(40.0) - p.k2 * v * v - p.k3 * v * v * u.abs();
        assert!(f(r, "p1_kw") <= 40.0, "interval {k}");
        assert!((f(r, "net_kw") - want).abs() < 1e-9, "interval {k}: {} vs {want}", f(r, "net_kw"));
        assert!((f(r, "p1_curtailed_kw") - (gen - gen.min(40.0))).abs() < 1e-9);
        assert_eq!(f(r, "cap_kw"), 40.0);
        capped += usize::from(gen > 40.0);
        prev_alt = alt;
    }
    assert!(capped > 20, "the cap binds in {capped} intervals");
}

#[test]
fn no_cap_and_a_constant_series_are_what_they_say_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 200);
    let base = ["run", "--record", "short.csv", "--sensor", "multiple", "--objective", "ucb", "--alpha", "0.6"];
    let run = |extra: &[&str], file: &str| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--trajectory", file]);
        let (code, out, err) = awe(d, &args);
        assert_eq!(code, 0, "{err}");
        (out, std::fs::read(d.join(file)).unwrap())
    };
    assert_eq!(run(&[], "plain.csv"), run(&["--export-limit", "1e30"], "big.csv"));
    assert_eq!(run(&[], "plain.csv"), run(&["--export-limit", "inf"], "inf.csv"));
    let mut series = String::from("time,cap_kw\n");
    for &t in &rec.times_s {
        series += &format!("{},40\n", planner::record::format_iso(t));
    }
    std::fs::write(d.join("caps.csv"), series).unwrap();
    assert_eq!(run(&["--export-limit", "40"], "c.csv"), run(&["--export-limit-file", "caps.csv"], "s.csv"));
    assert_ne!(run(&[], "plain.csv").1, run(&["--export-limit", "40"], "c.csv").1);
}

#[test]
fn cap_aware_flies_lower_and_nets_more_than_cap_blind_where_the_cap_binds() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Wind growing with height, strong enough at the lowest gate (over
    // 8.2 m/s, P_gen over 31.9 kW) that a 25 kW cap always binds.
    let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
    let k = 300;
    let rec = Record {
        times_s: (0..k).map(|t| 1_404_172_800.0 + 1800.0 * t as f64).collect(),
        speeds: (0..k)
            .flat_map(|t| (0..18).map(move |i| 9.0 + 0.25 * i as f64 + 0.8 * ((t as f64) / 5.0).sin()))
            .collect(),
        heights_m: heights,
        interval_s: 1800.0,
        source: "shear".into(),
    };
    rec.write_wide_csv(d.join("shear.csv")).unwrap();
    let mean = |blind: bool| {
        let mut args =
            vec!["run", "--record", "shear.csv", "--sensor", "remote", "--objective", "ee", "--export-limit", "25"];
        if blind {
            args.push("--cap-blind");
        }
        let (code, out, err) = awe(d, &args);
        assert_eq!(code, 0, "{err}");
        assert_eq!(out.contains("cap-blind"), blind, "{out}");
        let at = out.find("mean net power ").unwrap() + "mean net power ".len();
        out[at..].split(' ').next().unwrap().parse::<f64>().unwrap()
    };
    let (aware, blind) = (mean(false), mean(true));
    assert!(aware > blind + 0.5, "aware {aware} kW, blind {blind} kW");
}

#[test]
fn bad_caps_are_refused_with_the_parameter_or_the_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 3);
    let t: Vec<String> = rec.times_s.iter().map(|&t| planner::record::format_iso(t)).collect();
    let run = ["run", "--record", "short.csv", "--sensor", "remote", "--objective", "ee"];
    let refused = |extra: &[&str], code: i32, want: &str| {
        let mut args = run.to_vec();
        args.extend_from_slice(extra);
        let (got, out, err) = awe(d, &args);
        assert_eq!(got, code, "{extra:?}: {err}");
        assert!(err.contains(want), "{extra:?}: {err}");
        assert!(out.is_empty(), "{out}");
    };
    refused(&["--export-limit", "-1"], 1, "parameter `export_limit` = -1 kW: expected a cap >= 0 kW");
    refused(&["--export-limit", "NaN"], 1, "parameter `export_limit` = NaN kW");
    refused(&["--export-limit", "forty"], 2, "invalid value 'forty' for '--export-limit <KW>'");
    refused(&["--export-limit", "4", "--export-limit-file", "caps.csv"], 2, "cannot be used with");
    refused(&["--cap-blind"], 2, "--export-limit");
    let files = [
        (
            "few.csv",
            format!("time,cap_kw\n{},40\n{},40\n", t[0], t[1]),
            "few.csv:4:1: the series ends after 2 row(s) but the record has 3",
        ),
        (
            "many.csv",
            format!("time,cap_kw\n{},1\n{},2\n{},3\n{},4\n", t[0], t[1], t[2], t[2]),
            "many.csv:5:1: a row beyond the record's 3 interval(s)",
        ),
        (
            "time.csv",
            format!("time,cap_kw\n{},1\n2014-07-01T00:31:00Z,2\n{},3\n", t[0], t[2]),
            "time.csv:3:1: time `2014-07-01T00:31:00Z` is not the start of the record's interval 1",
        ),
        ("neg.csv", format!("time,cap_kw\n{},1\n{},-2\n{},3\n", t[0], t[1], t[2]), "neg.csv:3:2: bad cap `-2`"),
        ("nan.csv", format!("time,cap_kw\n{},NaN\n", t[0]), "nan.csv:2:2: bad cap `NaN`"),
        ("head.csv", "when,cap_kw\n".to_string(), "head.csv:1:1: bad export limit header field `when`"),
    ];
    for (name, text, want) in &files {
        std::fs::write(d.join(name), text).unwrap();
        refused(&["--export-limit-file", name], 1, want);
    }
    refused(&["--export-limit-file", "missing.csv"], 1, "export limit missing.csv");
    // The JSON error names its kind.
    let (code, out, _) = awe(d, &["compare", "--json", "--record", "short.csv", "--export-limit-file", "few.csv"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["error"]["kind"], "export_limit", "{out}");
}

#[test]
fn a_capped_study_reports_the_comparison_with_its_interval() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    short_record(d, 12 * 48);
    let (code, out, err) = awe(
        d,
        &[
            "study",
            "--record",
            "short.csv",
            "--alphas",
            "0.5:0.9:0.2",
            "--bootstrap",
            "200",
            "--export-limit",
            "35",
            "--out",
            "o",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("export limit (METHOD.md 14): 35 kW in every interval"), "{out}");
    assert!(out.contains("cap-aware against cap-blind, best strategy per sensor"), "{out}");
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(d.join("o/study.json")).unwrap()).unwrap();
    let cmp = json["cap_comparison"].as_array().unwrap();
    assert_eq!(cmp.len(), 3);
    for c in cmp {
        let (a, b) = (c["aware_kw"].as_f64().unwrap(), c["blind_kw"].as_f64().unwrap());
        assert_eq!(c["difference_kw"].as_f64().unwrap(), a - b);
        let ci = c["ci95"].as_array().expect("12 day blocks give an interval");
        assert!(ci[0].as_f64().unwrap() <= ci[1].as_f64().unwrap());
        let line = format!("aware {} {a:.3} kW", c["aware"].as_str().unwrap());
        assert!(out.contains(&line), "{line} in {out}");
    }
    let csv = std::fs::read_to_string(d.join("o/study.csv")).unwrap();
    let (h, rows) = rows(&csv);
    assert_eq!(h.last().unwrap(), "p1_curtailed_kw");
    assert_eq!(rows.iter().filter(|r| r[0] == "cap_blind_scenario").count(), 9);
    assert!(rows.iter().all(|r| r.last().unwrap().parse::<f64>().unwrap() >= 0.0));
    let html = std::fs::read_to_string(d.join("o/report.html")).unwrap();
    assert!(html.contains("<h2 id=export-limit>Export limit</h2>") && html.contains("curtailed MWh"));
}
