//! The power surface as a table (METHOD.md 12) through the command line:
//! `--power-table FILE` and the parameter files' `power_table` (relative to
//! the file's folder) give the same runs, the reports name the table, and
//! bad tables are refused with their line and column.

use planner::record::default_record;
use std::path::Path;
use std::process::Command;

/// Runs `awe` with `args` in `dir`; returns (exit code, stdout, stderr).
fn awe(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let (code, out, err) = awe(dir, args);
    assert_eq!(code, Some(0), "{args:?}\nstdout: {out}\nstderr: {err}");
    out
}

/// The first `days` days of the default record as a wide CSV in `dir`.
fn short_record(dir: &Path, days: usize) -> String {
    let mut r = default_record();
    let k = days * 48;
    r.speeds.truncate(k * r.gates());
    r.times_s.truncate(k);
    std::fs::write(dir.join("wind.csv"), r.to_wide_csv()).unwrap();
    "wind.csv".to_string()
}

/// A kite-like surface: power rising to 60 kW at 11 m/s, more at height.
const KITE: &str = "\
# a test surface
v_m_s,100,400,1000
0,-2,-2,-3
4,1,2,2.5
8,20,26,30
11,48,56,60
25,48,56,60
25.01,0,0,0
";

#[test]
fn flag_and_parameter_file_give_the_same_study_and_the_report_names_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 10);
    std::fs::create_dir(d.join("kite")).unwrap();
    std::fs::write(d.join("kite/surface.csv"), KITE).unwrap();
    std::fs::write(d.join("kite/p.toml"), "power_table = \"surface.csv\"\nk2 = 0.01\n").unwrap();
    let common = ["study", "--json", "--bootstrap", "0", "--alphas", "0.5:0.9:0.2", "--record", &rec];
    let run = |extra: &[&str], out: &str| {
        let args: Vec<&str> = common.iter().copied().chain(extra.iter().copied()).chain(["--out", out]).collect();
        serde_json::from_str::<serde_json::Value>(&ok(d, &args)).unwrap()
    };
    let by_file = run(&["--config", "kite/p.toml"], "a");
    let by_flag = run(&["--power-table", "kite/surface.csv", "--k2", "0.01"], "b");
    let paper = run(&["--k2", "0.01"], "c");
    let sha = awe_cli::args::sha256(KITE.as_bytes());
    let power = &by_file["power"];
    assert_eq!(power["model"], "table");
    assert_eq!(power["path"], "kite/surface.csv");
    assert_eq!(power["sha256"], sha.as_str());
    assert_eq!(power["speeds"], serde_json::json!([0.0, 4.0, 8.0, 11.0, 25.0, 25.01]));
    assert_eq!(power["heights"], serde_json::json!([100.0, 400.0, 1000.0]));
    assert_eq!(by_file["params"]["power_table"], "kite/surface.csv");
    assert_eq!(paper["power"], serde_json::json!({"model": "paper"}));
    assert!(paper["params"].get("power_table").is_none(), "the paper's parameters are as before");
    for key in ["scenarios", "baselines", "ucb_sweep"] {
        assert_eq!(by_file[key], by_flag[key], "{key}");
        assert_ne!(by_file[key], paper[key], "{key}: the table changes the runs");
    }
    let html = std::fs::read_to_string(d.join("a/report.html")).unwrap();
    assert!(html.contains("<h2 id=power>Power model</h2>"), "report.html names the power model");
    assert!(html.contains(&sha), "report.html shows the table's sha256");
    assert!(html.contains("6, 0 to 25.01 m/s"), "report.html shows the speeds");
    let html = std::fs::read_to_string(d.join("c/report.html")).unwrap();
    assert!(html.contains("paper: p1 = k1 min(v_r, v)³"));
}

#[test]
fn compare_scale_and_run_take_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 3);
    std::fs::write(d.join("t.csv"), KITE).unwrap();
    let compare: serde_json::Value = serde_json::from_str(&ok(
        d,
        &["compare", "--json", "--bootstrap", "0", "--sensor", "remote", "--record", &rec, "--power-table", "t.csv"],
    ))
    .unwrap();
    assert_eq!(compare["power"]["model"], "table");
    // DP = flow LP with a table, over the whole run.
    let rows = compare["rows"].as_array().unwrap();
    let mean = |name: &str| rows.iter().find(|r| r["planner"] == name).unwrap()["mean_power_kw"].as_f64().unwrap();
    assert_eq!(mean("dp"), mean("flow"));
    let scale: serde_json::Value = serde_json::from_str(&ok(
        d,
        &["scale", "--json", "--epochs", "2", "--record", &rec, "--power-table", "t.csv", "--out", "s"],
    ))
    .unwrap();
    assert_eq!(scale["power"]["sha256"], awe_cli::args::sha256(KITE.as_bytes()).as_str());
    let line = |extra: &[&str]| {
        let base = ["run", "--sensor", "remote", "--objective", "ee", "--bootstrap", "0", "--record", &rec];
        ok(d, &base.iter().copied().chain(extra.iter().copied()).collect::<Vec<_>>())
    };
    assert_ne!(line(&["--power-table", "t.csv"]), line(&[]));
}

#[test]
fn bad_tables_are_refused_with_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = short_record(d, 2);
    let many: String =
        "v_m_s,100\n".to_string() + &(0..300).map(|i| format!("{},1\n", i as f64 * 0.1)).collect::<String>();
    let cases: Vec<(&str, String, &str)> = vec![
        ("speeds", "v_m_s,100\n0,1\n5,2\n5,3\n".into(), "t.csv:4:1: speed `5` is not above"),
        ("heights", "v_m_s,300,200\n0,1,1\n5,2,2\n".into(), "t.csv:1:3: height `200` is not above"),
        ("nan", "v_m_s,100\n0,1\n5,NaN\n".into(), "t.csv:3:2: bad value `NaN`"),
        ("rows", many, "t.csv:258:1: more than 256 speeds (rows)"),
        ("one row", "v_m_s,100\n0,1\n".into(), "t.csv:3:1: 1 speed row(s)"),
        ("cell", "v_m_s,100,200\n0,1,1\n5,2\n".into(), "t.csv:3:3: expected 3 fields"),
        ("header", "v_m_s,100,top\n0,1,1\n5,2,2\n".into(), "t.csv:1:3: bad power table header field `top`"),
    ];
    for (what, text, want) in cases {
        std::fs::write(d.join("t.csv"), &text).unwrap();
        let (code, out, err) =
            awe(d, &["run", "--sensor", "remote", "--objective", "ee", "--record", &rec, "--power-table", "t.csv"]);
        assert_eq!(code, Some(1), "{what}: {out}{err}");
        assert!(err.contains(want) && !err.contains("panicked"), "{what}: `{want}` not in {err}");
    }
    // Through a parameter file: the table's path is relative to the file's folder.
    std::fs::create_dir(d.join("sub")).unwrap();
    std::fs::write(d.join("sub/t.csv"), "v_m_s,100\n0,1\n5,NaN\n").unwrap();
    std::fs::write(d.join("sub/p.json"), "{\"power_table\": \"t.csv\"}").unwrap();
    let (code, _, err) =
        awe(d, &["run", "--sensor", "remote", "--objective", "ee", "--record", &rec, "--config", "sub/p.json"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("config file sub/p.json: sub/t.csv:3:2: bad value `NaN`"), "{err}");
    std::fs::write(d.join("sub/p.json"), "{\"power_table\": \"absent.csv\"}").unwrap();
    let (code, _, err) =
        awe(d, &["run", "--sensor", "remote", "--objective", "ee", "--record", &rec, "--config", "sub/p.json"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("power table sub/absent.csv: "), "{err}");
}

#[test]
fn parameter_bytes_without_a_folder_refuse_a_table() {
    // The fuzz entry point reads no file: a named table is refused.
    let e = awe_cli::config_file::check_config_bytes(b"power_table = \"x.csv\"\n", true).unwrap_err();
    assert!(e.to_string().contains("parameter `power_table` = x.csv: the table was named but not read"), "{e}");
}
