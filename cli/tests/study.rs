//! The study end to end on the embedded default record: every controller is
//! bounded by the omniscient optimum, the report has the documented shape,
//! and the CLI writes what the README promises.

use planner::record::default_record;
use planner::{study, Params};
use std::process::Command;

#[test]
fn study_on_default_record_is_bounded_by_omniscient_and_reports_every_field() {
    let rec = default_record();
    let alphas = study::parse_alphas("0.50:0.99:0.07").unwrap();
    let report = study::run(
        &study::StudyInput::new(&rec, &Params::default(), &alphas).with_sha256("sha".into()),
        &Default::default(),
    )
    .unwrap();
    assert_eq!(report.scenarios.len(), 9);
    assert_eq!(report.ucb_sweep.len(), 3 * alphas.len());
    let omni = report.baselines.omniscient.metrics.mean_power_kw;
    for s in &report.scenarios {
        assert!(s.metrics.ratio.unwrap() <= 1.0 + 1e-12, "{s:?}");
        assert!(s.metrics.mean_power_kw <= omni + 1e-12);
        assert_eq!(s.alpha.is_some(), s.objective == "ucb");
    }
    for p in &report.ucb_sweep {
        assert!(p.mean_power_kw <= omni + 1e-12);
    }
    assert!(report.baselines.fixed_best.metrics.mean_power_kw >= report.baselines.fixed_worst.metrics.mean_power_kw);
    let json: serde_json::Value = serde_json::to_value(&report).unwrap();
    for key in ["record", "sigma", "baselines", "scenarios", "ucb_sweep", "findings"] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    for key in ["path", "sha256", "intervals", "gates_m"] {
        assert!(json["record"].get(key).is_some(), "missing record.{key}");
    }
    for key in ["mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio", "travel_km", "moves"] {
        assert!(json["scenarios"][0].get(key).is_some(), "missing scenario {key}");
        assert!(json["baselines"]["omniscient"].get(key).is_some(), "missing omniscient {key}");
    }
    assert!(json["baselines"]["fixed_best"]["altitude_m"].is_number());
    assert_eq!(json["sigma"][0][1], json["sigma"][1][0]);
    assert_eq!(report.findings.len(), 6);

    let dir = tempfile::tempdir().unwrap();
    let files = awe_cli::study::write(&report, &Default::default(), dir.path()).unwrap();
    assert_eq!(files.len(), 7);
    let csv = std::fs::read_to_string(dir.path().join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9 + 3);
    for svg in ["heatmap_week.svg", "power_vs_alpha.svg", "scenarios.svg", "findings.svg"] {
        let text = std::fs::read_to_string(dir.path().join(svg)).unwrap();
        assert!(text.starts_with("<svg") && text.contains("</svg>"), "{svg}");
    }
}

fn awe(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn run_writes_a_trajectory_whose_energy_matches_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    let (ok, _, err) =
        awe(&["run", "--sensor", "multiple", "--objective", "expected-energy", "--trajectory", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "k,time,altitude_m,move_km,wind_m_s,p1_kw,p2_kw,p3_kw,net_kw");
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    assert_eq!(rows.len(), 2976);
    assert_eq!(rows[0][1], "2014-07-01T00:00:00Z");
    let params = Params::default();
    let mut prev = 150.0;
    for r in &rows {
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let (alt, u, v) = (f(2), f(3), f(4));
        assert!(((alt - prev) / 1000.0 - u).abs() < 1e-12);
        let want = planner::plant::power(&params, u, v, alt);
        assert!((f(8) - want).abs() <= 1e-12 * want.abs().max(1.0));
        assert!((f(5) - f(6) - f(7) - f(8)).abs() < 1e-9);
        prev = alt;
    }
}

#[test]
fn bad_input_is_refused_with_clear_messages() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "time,150,200\n0,5.0,6.0\n1800,5.5,x7\n").unwrap();
    let (ok, _, err) = awe(&["run", "--baseline", "omniscient", "--record", bad.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("bad.csv:3:3:") && err.contains("x7"), "{err}");
    let cases: &[(&[&str], &str)] = &[
        (&["run", "--sensor", "remote", "--objective", "ucb"], "alpha"),
        (&["run", "--sensor", "remote", "--objective", "ucb", "--alpha", "1.5"], "alpha"),
        (&["run", "--sensor", "remote", "--objective", "ee", "--horizon", "0"], "horizon"),
        (&["run", "--sensor", "remote", "--objective", "ee", "--r-max=-1"], "r_max"),
        (&["run", "--sensor", "remote", "--objective", "ee", "--h-min", "990", "--h-max", "995"], "gate"),
        (&["run", "--sensor", "radar", "--objective", "ee"], "radar"),
        (&["run", "--baseline", "luck"], "luck"),
        (&["study", "--alphas", "0.9:0.5:0.01"], "alpha"),
        (&["run", "--sensor", "remote", "--objective", "ee", "--tau", "600"], "interval"),
        (&["compare", "--tau", "600"], "interval"),
        (&["scale", "--tau", "600", "--epochs", "1"], "interval"),
        (&["study", "--tau", "600"], "interval"),
        (&["run", "--baseline", "omniscient", "--sigma", "online"], "sigma"),
        (&["run", "--baseline", "fixed-trained-best"], "train"),
        (&["run", "--baseline", "omniscient", "--train-days", "0.01"], "train_days"),
        (&["run", "--baseline", "omniscient", "--train-days", "70"], "train_days"),
        (&["run", "--baseline", "omniscient", "--forecast", "oracle"], "oracle"),
        (&["compare", "--sigma", "train"], "sigma"),
        (&["study", "--bootstrap", "100000000"], "bootstrap"),
    ];
    for (args, word) in cases {
        let (ok, _, err) = awe(args);
        assert!(!ok, "{args:?} should fail");
        assert!(err.contains(word), "{args:?}: {err}");
    }
}

/// `awe run` with a split flies the test part only: its trajectory starts at
/// the first test interval, its energy matches the library's power, its
/// baseline is the trained one, and the bootstrap interval brackets the mean.
#[test]
fn run_with_a_split_evaluates_the_test_part() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    let args =
        ["run", "--baseline", "fixed-trained-best", "--train-days", "14", "--trajectory", path.to_str().unwrap()];
    let (ok, out, err) = awe(&args);
    assert!(ok, "{err}");
    assert!(out.contains("fixed-trained-best at 950 m"), "{out}");
    assert!(out.contains("over the test part (2304 intervals from interval 672)"), "{out}");
    let mean: f64 = out.split("mean net power ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    let ci = out.split("[95 % ").nth(1).unwrap().split(']').next().unwrap();
    let [lo, hi]: [f64; 2] = ci.split(", ").map(|x| x.parse().unwrap()).collect::<Vec<_>>().try_into().unwrap();
    assert!(lo < mean && mean < hi, "{out}");
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 2304);
    // 14 days of 48 half-hour intervals after 2014-07-01.
    assert!(rows[0].starts_with("0,2014-07-15T00:00:00Z,950,0,"), "{}", rows[0]);
    let net: f64 = rows.iter().map(|r| r.rsplit(',').next().unwrap().parse::<f64>().unwrap()).sum::<f64>();
    assert!((net / 2304.0 - mean).abs() < 1e-4, "{} vs {mean}", net / 2304.0);

    let (ok, out, err) = awe(&["run", "--baseline", "omniscient", "--bootstrap", "0"]);
    assert!(ok, "{err}");
    assert!(!out.contains("95 %"), "{out}");
}

/// METHOD.md 8's `d = (P_a - P_b) / |P_b|` on a study whose powers are all
/// negative (`--k2 3`: the climb costs more than the turbine makes): remote
/// makes more than multiple and single, so "remote beats ..." measures
/// `d > 0` (the former `P_a / P_b - 1` gave `d < 0`), each `d` recomputed here
/// from the scenarios' mean powers (best strategy per sensor).
#[test]
fn findings_against_negative_powers_keep_their_direction() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (ok, json, err) = awe(&[
        "study",
        "--quiet",
        "--json",
        "--k2",
        "3",
        "--alphas",
        "0.5:0.9:0.2",
        "--bootstrap",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    let best = |sensor: &str| {
        report["scenarios"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["sensor"] == sensor)
            .map(|s| s["mean_power_kw"].as_f64().unwrap())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (remote, multiple, single) = (best("remote"), best("multiple"), best("single"));
    assert!(multiple < remote && single < remote && remote < 0.0, "{remote} {multiple} {single}");
    let findings = report["findings"].as_array().unwrap();
    for (f, reference) in [(0, multiple), (1, single)] {
        let d = findings[f]["value"].as_f64().unwrap();
        let want = (remote - reference) / reference.abs();
        assert!(d > 0.0 && (d - want).abs() <= 1e-12 * want, "{}: {d} vs {want}", findings[f]["claim"]);
        let [lo, hi] = [0, 1].map(|i| findings[f]["ci95"][i].as_f64().unwrap());
        assert!(lo <= hi && lo > -1.0, "{}", findings[f]);
        let text = findings[f]["measured"].as_str().unwrap();
        assert!(text.ends_with(&format!(": +{:.1}%", 100.0 * want)), "{text}");
    }
    // parity: each sensor against the best fixed altitude, also negative
    let fixed = report["baselines"]["fixed_best"]["mean_power_kw"].as_f64().unwrap();
    assert!(fixed < 0.0, "{fixed}");
    for (part, power) in findings[2]["parts"].as_array().unwrap().iter().zip([single, multiple]) {
        let want = (power - fixed) / fixed.abs();
        assert!((part["value"].as_f64().unwrap() - want).abs() <= 1e-12 * want.abs().max(1e-3), "{part}");
    }
}
