//! The statistical forecasts (METHOD.md 13) through the `awe` program:
//! `awe run --forecast shear|gpkf`, `awe fit` and its file read back by
//! `--fitted`, `awe study --forecast`, each checked against another path
//! (persistence, the library's epoch replayed one at a time, fitting in
//! place, the default study), and the refusals of bad values.

use planner::evaluation::Evaluation;
use planner::forecast::{Fitted, ForecastModel};
use planner::record::{default_record, read_bytes, ReadOptions};
use planner::sim::{self, PlanCache};
use planner::solve::PlannerKind;
use planner::{Objective, Params, Sensor};
use std::path::Path;
use std::process::Command;

/// `awe ARGS` in `dir`: success, stdout, stderr.
fn awe(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    (out.status.success(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// `awe ARGS` in `dir`, which must succeed: its stdout.
fn ok(dir: &Path, args: &[&str]) -> String {
    let (success, stdout, stderr) = awe(dir, args);
    assert!(success, "awe {}: {stderr}", args.join(" "));
    stdout
}

/// `awe ARGS` in `dir`, which must fail with exit status 1: its stderr.
fn refused(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_awe")).current_dir(dir).args(args).output().unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "awe {}: {stdout}", args.join(" "));
    assert!(!stdout.contains("NaN"), "{stdout}");
    String::from_utf8(out.stderr).unwrap()
}

/// The first `days` days of the default record as a wide CSV in `dir`.
fn record(dir: &Path, days: usize) -> String {
    let mut r = default_record();
    let k = days * 48;
    r.speeds.truncate(k * r.gates());
    r.times_s.truncate(k);
    let path = dir.join("rec.csv");
    r.write_wide_csv(&path).unwrap();
    "rec.csv".to_string()
}

/// A run's trajectory CSV, written to `name` in `dir`.
fn trajectory(dir: &Path, name: &str, args: &[&str]) -> String {
    ok(dir, &[&["-q", "run", "--bootstrap", "0", "--trajectory", name][..], args].concat());
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn shear_with_the_profiler_runs_persistence_s_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let rec = record(dir.path(), 10);
    for objective in [&["--objective", "ucb", "--alpha", "0.7"][..], &["--objective", "expected-energy"]] {
        let base = [&["--record", &rec, "--sensor", "remote"][..], objective].concat();
        let persistence = trajectory(dir.path(), "p.csv", &base);
        let shear = trajectory(dir.path(), "s.csv", &[&base[..], &["--forecast", "shear"]].concat());
        assert_eq!(shear, persistence);
        // A tether sensor extrapolates, and flies otherwise.
        let single = |f: &str| {
            let args = [&["--record", &rec, "--sensor", "single", "--forecast", f][..], objective].concat();
            trajectory(dir.path(), "x.csv", &args)
        };
        assert_ne!(single("shear"), single("persistence"));
    }
}

#[test]
fn gpkf_run_is_the_library_s_epoch_replayed_one_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    let rec = record(dir.path(), 6);
    for (sensor, alpha) in [("single", "0.8"), ("multiple", "0.6"), ("remote", "0.9")] {
        let csv = trajectory(
            dir.path(),
            "g.csv",
            &["--record", &rec, "--sensor", sensor, "--objective", "ucb", "--alpha", alpha, "--forecast", "gpkf"],
        );
        let altitudes: Vec<f64> = csv.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
        // The same record read by the library, the fit made by the
        // evaluation, then every epoch planned by `Policy::epoch_from` with
        // a filter this loop keeps itself.
        let bytes = std::fs::read(dir.path().join(&rec)).unwrap();
        let (record, _) = read_bytes(dir.path().join(&rec), &bytes, &ReadOptions::default()).unwrap();
        let params = Params::default();
        let eval = Evaluation { forecast: ForecastModel::Gpkf, bootstrap: 0, ..Evaluation::default() };
        let setup = eval.prepare(&record, &params).unwrap();
        let sensor: Sensor = sensor.parse().unwrap();
        let objective = Objective::Ucb { alpha: alpha.parse().unwrap() };
        let policy = setup.policy(sensor, objective, PlannerKind::Dp).unwrap();
        let (test, grid) = (&setup.test, &setup.grid);
        let mut state = policy.start();
        let mut cache = PlanCache::new(1 << 16);
        let mut readings = vec![f64::NAN; grid.len()];
        let mut gates = vec![grid.start()];
        for k in 1..test.intervals() {
            let a_t = gates[k - 1];
            sim::mask(sensor, a_t, test.row(k - 1), &mut readings);
            policy.observe(&mut state, k - 1, a_t, &readings);
            gates.push(policy.epoch_from(&state, a_t, &readings, None, &mut cache).unwrap().solution.first());
        }
        let want: Vec<f64> = gates.iter().map(|&g| grid.heights_m()[g]).collect();
        assert_eq!(altitudes, want, "{sensor}");
    }
}

#[test]
fn fit_file_read_back_runs_as_fitting_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let rec = record(dir.path(), 6);
    for (forecast, train) in [("gpkf", None), ("shear", None), ("gpkf", Some("2")), ("shear", Some("3"))] {
        let mut fit_args = vec!["fit", "--record", &rec, "--forecast", forecast];
        let mut run_args = vec!["--record", &rec, "--sensor", "single", "--objective", "ucb", "--alpha", "0.8"];
        if let Some(d) = train {
            fit_args.extend(["--train-days", d]);
            run_args.extend(["--train-days", d]);
        }
        let toml = ok(dir.path(), &fit_args);
        assert!(toml.starts_with(&format!("# The {forecast} forecast's values")), "{toml}");
        std::fs::write(dir.path().join("f.toml"), &toml).unwrap();
        let json = ok(dir.path(), &[&fit_args[..], &["--json"]].concat());
        std::fs::write(dir.path().join("f.json"), &json).unwrap();
        // The two files hold the same values, those the library fits.
        let from_toml: Fitted = toml::from_str(&toml).unwrap();
        let from_json: Fitted = serde_json::from_str(&json).unwrap();
        assert_eq!(from_toml, from_json);
        assert_eq!(from_toml.model().name(), forecast);
        let in_place = trajectory(dir.path(), "a.csv", &[&run_args[..], &["--forecast", forecast]].concat());
        for file in ["f.toml", "f.json"] {
            // The model comes from the file, or is named and agrees.
            let given = trajectory(dir.path(), "b.csv", &[&run_args[..], &["--fitted", file]].concat());
            assert_eq!(given, in_place, "{forecast} {train:?} {file}");
            let named =
                trajectory(dir.path(), "c.csv", &[&run_args[..], &["--forecast", forecast, "--fitted", file]].concat());
            assert_eq!(named, in_place);
        }
    }
}

/// study.json without its timings.
fn study_json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let out =
        ok(dir, &[&["-q", "study", "--json", "--bootstrap", "200", "--alphas", "0.5:0.99:0.07"][..], args].concat());
    let mut v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v.as_object_mut().unwrap().remove("wall_time_s");
    v
}

#[test]
fn the_study_with_persistence_named_is_the_default_and_gpkf_reports_its_fit() {
    let dir = tempfile::tempdir().unwrap();
    let rec = record(dir.path(), 10);
    let default = study_json(dir.path(), &["--record", &rec, "--out", "a"]);
    let named = study_json(dir.path(), &["--record", &rec, "--out", "b", "--forecast", "persistence"]);
    assert_eq!(named, default);
    assert_eq!(default["evaluation"]["forecast"], "persistence");
    assert!(default["evaluation"].get("fitted").is_none());
    let gpkf = study_json(dir.path(), &["--record", &rec, "--out", "c", "--forecast", "gpkf"]);
    assert_eq!(gpkf["evaluation"]["forecast"], "gpkf");
    let fitted = &gpkf["evaluation"]["fitted"];
    assert_eq!(fitted["forecast"], "gpkf");
    let fit = ok(dir.path(), &["fit", "--record", &rec, "--forecast", "gpkf", "--json"]);
    assert_eq!(fitted, &serde_json::from_str::<serde_json::Value>(&fit).unwrap());
    assert_ne!(gpkf["scenarios"], default["scenarios"]);
}

/// The printed study table and study.json of one study (no bootstrap, a
/// short sweep).
fn table_and_json(dir: &Path, args: &[&str]) -> (String, serde_json::Value) {
    let base = ["-q", "study", "--bootstrap", "0", "--alphas", "0.5:0.99:0.07"];
    let table = ok(dir, &[&base[..], args].concat());
    let out = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    let json = std::fs::read_to_string(dir.join(out).join("study.json")).unwrap();
    (table, serde_json::from_str(&json).unwrap())
}

/// The printed line of what the forecast used, built here from study.json.
fn used_line(v: &serde_json::Value) -> String {
    let f = &v["evaluation"]["fitted"];
    let x = |v: &serde_json::Value| v.as_f64().unwrap();
    match f["forecast"].as_str() {
        None => {
            let s = &v["sigma"];
            format!("sigma: hh {:.4}  ht {:.4}  tt {:.4}", x(&s[0][0]), x(&s[0][1]), x(&s[1][1]))
        }
        Some("shear") => {
            let p = &f["fit"];
            let (hh, ht, tt) = (x(&p["sigma_hh"]), x(&p["sigma_ht"]), x(&p["sigma_tt"]));
            format!(
                "shear forecast fitted on {} intervals: beta {:.4}, Sigma_b [[{hh:.4}, {ht:.4}], [{ht:.4}, {tt:.4}]]",
                f["intervals"],
                x(&p["shear_exponent"])
            )
        }
        Some(_) => {
            let p = &f["fit"];
            format!(
                "gpkf forecast fitted on {} intervals: kernel {}, l_h {} m, l_t {} intervals, r {:.4} m^2/s^2, q {:.4} m^2/s^2",
                f["intervals"],
                p["gp_kernel"].as_str().unwrap(),
                x(&p["gp_length_height"]),
                x(&p["gp_length_time"]),
                x(&p["gp_noise"]),
                x(&p["gp_variance"])
            )
        }
    }
}

#[test]
fn a_study_prints_what_its_forecast_used() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = record(d, 6);
    // Persistence and memory plan with section 4's Sigma, and print it.
    for forecast in ["persistence", "memory"] {
        let (table, json) = table_and_json(d, &["--record", &rec, "--out", forecast, "--forecast", forecast]);
        assert_eq!(table.lines().nth(2).unwrap(), used_line(&json), "{table}");
    }
    // Shear and GP-KF print their fitted values in its place: no Sigma
    // line, and the values study.json reports (the fit's, not Sigma).
    for forecast in ["shear", "gpkf"] {
        let (table, json) = table_and_json(d, &["--record", &rec, "--out", forecast, "--forecast", forecast]);
        assert!(!table.contains("sigma: hh"), "{table}");
        let want = used_line(&json);
        assert!(want.starts_with(&format!("{forecast} forecast fitted on")), "{want}");
        assert_eq!(table.lines().nth(2).unwrap(), want, "{table}");
        let html = std::fs::read_to_string(d.join(forecast).join("report.html")).unwrap();
        assert!(html.contains(&format!("unused by the {forecast} forecast")), "{forecast}");
    }
    // Under online Sigma, shear's Sigma_b runs online: the line says so.
    let (table, json) = table_and_json(
        d,
        &["--record", &rec, "--out", "online", "--forecast", "shear", "--train-days", "2", "--sigma", "online"],
    );
    let line = table.lines().nth(2).unwrap();
    assert_eq!(
        line,
        format!("{}; the runs take this beta and estimate Sigma_b online (METHOD.md 11.2)", used_line(&json))
    );
    // A study of several forecasts: each part's table says what its model used.
    let (table, json) = table_and_json(d, &["--record", &rec, "--out", "multi", "--forecasts", "persistence,gpkf"]);
    let parts: Vec<&str> = table.split("=== forecast ").skip(1).filter(|p| !p.starts_with("skill")).collect();
    for (part, st) in parts.iter().zip(json["studies"].as_array().unwrap()) {
        assert_eq!(part.lines().nth(3).unwrap(), used_line(st), "{part}");
    }
    assert_eq!(parts.len(), 2);
}

#[test]
fn bad_forecast_values_are_refused_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = record(d, 3);
    let run = ["run", "--record", &rec, "--sensor", "single", "--objective", "expected-energy", "--bootstrap", "0"];
    // An unknown model: a usage error naming the accepted ones.
    let (success, _, stderr) = awe(d, &[&run[..], &["--forecast", "oracle"]].concat());
    assert!(!success && stderr.contains("persistence, memory, shear or gpkf"), "{stderr}");
    // `awe fit` fits only the fitted models.
    let (success, _, stderr) = awe(d, &["fit", "--record", &rec, "--forecast", "memory"]);
    assert!(!success && stderr.contains("shear or gpkf"), "{stderr}");
    let fit = ok(d, &["fit", "--record", &rec, "--forecast", "gpkf"]);
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    // Malformed TOML: line and column.
    write("broken.toml", &fit.replacen("gp_variance = ", "gp_variance = = ", 1));
    let e = refused(d, &[&run[..], &["--fitted", "broken.toml"]].concat());
    let line = fit.lines().position(|l| l.starts_with("gp_variance")).unwrap() + 1;
    assert!(e.contains("broken.toml") && e.contains(&format!("line {line}")) && e.contains("column"), "{e}");
    // A value out of its limit, named with the limit.
    let noise = fit.lines().find(|l| l.starts_with("gp_noise")).unwrap();
    write("noise.toml", &fit.replace(noise, "gp_noise = -0.5"));
    let e = refused(d, &[&run[..], &["--fitted", "noise.toml"]].concat());
    assert!(e.contains("`gp_noise` = -0.5") && e.contains("within"), "{e}");
    let kernel = fit.lines().find(|l| l.starts_with("gp_kernel")).unwrap();
    write("kernel.toml", &fit.replace(kernel, "gp_kernel = \"matern\""));
    let e = refused(d, &[&run[..], &["--fitted", "kernel.toml"]].concat());
    assert!(e.contains("matern") && e.contains("line"), "{e}");
    // Unknown keys, in the values' table and beside it.
    write("extra.toml", &fit.replace("[fit]\n", "[fit]\ngp_mystery = 1.0\n"));
    let e = refused(d, &[&run[..], &["--fitted", "extra.toml"]].concat());
    assert!(e.contains("gp_mystery") && e.contains("line"), "{e}");
    write("top.toml", &fit.replace("forecast = \"gpkf\"\n", "forecast = \"gpkf\"\nmystery = 2\n"));
    let e = refused(d, &[&run[..], &["--fitted", "top.toml"]].concat());
    assert!(e.contains("unknown key `mystery`") && e.contains("heights_m"), "{e}");
    // The file's model against --forecast, and against the gates flown.
    write("ok.toml", &fit);
    let e = refused(d, &[&run[..], &["--forecast", "shear", "--fitted", "ok.toml"]].concat());
    assert!(e.contains("option `fitted` = gpkf"), "{e}");
    let e = refused(d, &[&run[..], &["--h-max", "800", "--fitted", "ok.toml"]].concat());
    assert!(e.contains("operating gates"), "{e}");
    // A missing file, a directory: refused before anything is read.
    let e = refused(d, &[&run[..], &["--fitted", "absent.toml"]].concat());
    assert!(e.contains("absent.toml"), "{e}");
    std::fs::create_dir(d.join("dir.toml")).unwrap();
    let e = refused(d, &[&run[..], &["--fitted", "dir.toml"]].concat());
    assert!(e.contains("dir.toml: a directory, not a regular file"), "{e}");
    // --json errors carry their kind.
    let out = Command::new(env!("CARGO_BIN_EXE_awe"))
        .current_dir(d)
        .args(["fit", "--record", &rec, "--forecast", "gpkf", "--json", "--train-days", "0.01"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["kind"], "option", "{v}");
}

#[test]
fn a_study_of_several_forecasts_compares_them_and_keeps_persistence_s_study() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = record(d, 10);
    let default = study_json(d, &["--record", &rec, "--out", "a"]);
    let multi = study_json(d, &["--record", &rec, "--out", "m", "--forecasts", "persistence,shear,gpkf"]);
    assert_eq!(multi["forecasts"], serde_json::json!(["persistence", "shear", "gpkf"]));
    let studies = multi["studies"].as_array().unwrap();
    assert_eq!(studies.len(), 3);
    // Persistence's part is `awe study`'s, bit for bit (its timing aside).
    let mut first = studies[0].clone();
    first.as_object_mut().unwrap().remove("wall_time_s");
    assert_eq!(first, default);
    for (st, name) in studies.iter().zip(["persistence", "shear", "gpkf"]) {
        assert_eq!(st["evaluation"]["forecast"], name);
        assert_eq!(st["evaluation"].get("fitted").is_some(), name != "persistence");
    }
    // Each sensor's best strategy is the best of its study's scenarios
    // (EE, PI and UCB at its best alpha), its interval around it.
    let comparison = multi["comparison"].as_array().unwrap();
    assert_eq!(comparison.len(), 3);
    let mut best = std::collections::HashMap::new();
    for c in comparison {
        let sensor = c["sensor"].as_str().unwrap();
        for (m, st) in c["models"].as_array().unwrap().iter().zip(studies) {
            let want = st["scenarios"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|s| s["sensor"] == sensor)
                .map(|s| s["mean_power_kw"].as_f64().unwrap())
                .fold(f64::NEG_INFINITY, f64::max);
            let got = m["mean_power_kw"].as_f64().unwrap();
            assert_eq!(got, want, "{sensor} {}", m["forecast"]);
            let ci = m["ci95"].as_array().unwrap();
            assert!(ci[0].as_f64().unwrap() <= got && got <= ci[1].as_f64().unwrap(), "{m}");
            best.insert((sensor.to_string(), m["forecast"].as_str().unwrap().to_string()), got);
        }
    }
    // The two findings, from those powers, with verdicts of section 8.
    let findings = multi["findings"].as_array().unwrap();
    assert_eq!(findings.len(), 2);
    let p = |s: &str, f: &str| best[&(s.to_string(), f.to_string())];
    let dv = (p("single", "gpkf") - p("single", "persistence")) / p("single", "persistence").abs();
    let gv = (p("remote", "gpkf") - p("single", "gpkf")) - (p("remote", "persistence") - p("single", "persistence"));
    for (f, v) in findings.iter().zip([dv, gv]) {
        assert!((f["value"].as_f64().unwrap() - v).abs() <= 1e-12 * v.abs().max(1.0), "{f}");
        let [lo, hi] = [0, 1].map(|i| f["ci95"][i].as_f64().unwrap());
        let verdict = f["verdict"].as_str().unwrap();
        let inside = |x: f64| if f["band"][0].is_null() { x < 0.0 } else { x > 0.0 };
        // A half-line band: both ends outside puts the interval outside.
        let want = match (inside(lo), inside(hi)) {
            (true, true) => "holds",
            (false, false) => "fails",
            _ => "inconclusive",
        };
        assert_eq!(verdict, want, "{f}");
    }
    // The skill of every model's nine scenarios, per lead; a profiler's
    // shear forecasts are persistence's, so are their scores.
    let skill = multi["skill"].as_array().unwrap();
    assert_eq!(skill.len(), 27);
    let horizon = default["params"]["horizon"].as_u64().unwrap() as usize;
    for s in skill {
        let leads = s["leads"].as_array().unwrap();
        assert_eq!(leads.len(), horizon);
        for (k, l) in leads.iter().enumerate() {
            assert_eq!(l["lead"], k + 1);
            let (rmse, crps) = (l["rmse"].as_f64().unwrap(), l["crps"].as_f64().unwrap());
            // Both are positive on a real season (no forecast is exact
            // everywhere). CRPS has no bound by the RMSE of the means: a
            // wide forecast's spread adds to it (on the vendored sodar day
            // CRPS exceeds RMSE).
            assert!(rmse > 0.0 && rmse.is_finite() && crps > 0.0 && crps.is_finite(), "{l}");
        }
    }
    let remote =
        |f: &str| skill.iter().filter(|s| s["forecast"] == f && s["sensor"] == "remote").cloned().collect::<Vec<_>>();
    let strip = |v: Vec<serde_json::Value>| v.into_iter().map(|s| s["leads"].clone()).collect::<Vec<_>>();
    assert_eq!(strip(remote("shear")), strip(remote("persistence")));
    // The files: every model's rows in study.csv, the skill in skill.csv,
    // the comparison's figure and section in report.html.
    let csv = std::fs::read_to_string(d.join("m/study.csv")).unwrap();
    assert!(csv.starts_with("forecast,kind,sensor,"), "{csv}");
    let single = std::fs::read_to_string(d.join("a/study.csv")).unwrap();
    for line in single.lines().skip(1) {
        assert!(csv.lines().any(|l| l == format!("persistence,{line}")), "{line}");
    }
    assert_eq!(csv.lines().filter(|l| l.starts_with("gpkf,scenario,")).count(), 9);
    let skill_csv = std::fs::read_to_string(d.join("m/skill.csv")).unwrap();
    assert_eq!(skill_csv.lines().count(), 1 + 27 * horizon);
    let html = std::fs::read_to_string(d.join("m/report.html")).unwrap();
    assert!(html.contains("<h2 id=forecasts>Forecasts</h2>") && html.contains("GP-KF narrows the gap"));
    let svg = std::fs::read_to_string(d.join("m/forecasts.svg")).unwrap();
    assert!(svg.contains("gpkf") && svg.contains("single sensor"), "{svg}");
    // Without gpkf, no finding; a short evaluation judges none.
    let two = study_json(d, &["--record", &rec, "--out", "t", "--forecasts", "persistence,shear"]);
    assert_eq!(two["findings"], serde_json::json!([]));
    let short =
        study_json(d, &["--record", &rec, "--out", "s", "--forecasts", "gpkf,persistence", "--train-days", "9.5"]);
    for f in short["findings"].as_array().unwrap() {
        assert_eq!(f["verdict"], "n/a", "{f}");
        assert!(f["reason"].as_str().unwrap().contains("fewer than one day"), "{f}");
    }
}

#[test]
fn bad_forecast_lists_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = record(d, 2);
    for (list, want) in [("memory", "memory does not combine"), ("gpkf,gpkf", "each once")] {
        let e = refused(d, &["study", "--record", &rec, "--out", "x", "--forecasts", list, "--bootstrap", "0"]);
        assert!(e.contains("option `forecasts`") && e.contains(want), "{e}");
    }
    let (success, _, e) = awe(d, &["study", "--record", &rec, "--forecasts", "gpkf", "--forecast", "shear"]);
    assert!(!success && e.contains("cannot be used with"), "{e}");
    let (success, _, e) = awe(d, &["study", "--record", &rec, "--forecasts", "oracle"]);
    assert!(!success && e.contains("persistence, memory, shear or gpkf"), "{e}");
}

/// The real sodar record of the test fixtures (a day at 15 min, 150-500 m;
/// provenance in planner/tests/fixtures/README.md).
const SODAR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planner/tests/fixtures/sodar_20230404.csv");

#[test]
fn a_study_of_several_forecasts_on_a_real_record_keeps_its_bounds_and_persistence_s_study() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // As the forecasts guide runs it: averaged onto the 30-min planning
    // interval, its few gaps filled, the operating gates 150-500 m.
    let on_the_record = ["--record", SODAR, "--resample", "1800", "--fill", "--h-max", "500"];
    let multi = study_json(d, &[&on_the_record[..], &["--out", "m", "--forecasts", "persistence,shear,gpkf"]].concat());
    let plain = study_json(d, &[&on_the_record[..], &["--out", "p"]].concat());
    let studies = multi["studies"].as_array().unwrap();
    assert_eq!(studies.len(), 3);
    // Persistence's part is a plain study of the record, bit for bit.
    let mut first = studies[0].clone();
    first.as_object_mut().unwrap().remove("wall_time_s");
    assert_eq!(first, plain);
    assert_eq!(plain["record"]["intervals"], 48);
    assert_eq!(plain["record"]["gates_m"], serde_json::json!([150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0]));
    let x = |v: &serde_json::Value, what: &str| {
        let x = v.as_f64().unwrap_or_else(|| panic!("{what}: {v}"));
        assert!(x.is_finite(), "{what}: {x}");
        x
    };
    for (st, name) in studies.iter().zip(["persistence", "shear", "gpkf"]) {
        assert_eq!(st["evaluation"]["forecast"], name);
        let best = x(&st["baselines"]["omniscient"]["mean_power_kw"], "omniscient");
        // Every scenario present: three sensors x three objectives.
        let mut seen = Vec::new();
        for sc in st["scenarios"].as_array().unwrap() {
            seen.push(format!("{}/{}", sc["sensor"].as_str().unwrap(), sc["objective"].as_str().unwrap()));
            let what = format!("{name} {sc}");
            for key in ["mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio", "travel_km"] {
                x(&sc[key], &what);
            }
            // No controller beats the omniscient optimum of the same power
            // (its ratio is at most 1; 1e-12 allows for the summation order).
            let p = x(&sc["mean_power_kw"], &what);
            assert!(p <= best * (1.0 + 1e-12), "{what}: {p} > omniscient {best}");
            assert!(x(&sc["ratio"], &what) <= 1.0 + 1e-12, "{what}");
        }
        seen.sort();
        let mut want = Vec::new();
        for s in ["multiple", "remote", "single"] {
            for o in ["expected_energy", "probability_of_improvement", "ucb"] {
                want.push(format!("{s}/{o}"));
            }
        }
        assert_eq!(seen, want, "{name}");
        for pt in st["ucb_sweep"].as_array().unwrap() {
            let p = x(&pt["mean_power_kw"], name);
            assert!(p <= best * (1.0 + 1e-12), "{name} {pt}");
        }
        for b in ["fixed_best", "fixed_worst"] {
            assert!(x(&st["baselines"][b]["mean_power_kw"], b) <= best * (1.0 + 1e-12), "{name} {b}");
        }
    }
    // With the profiler every gate is seen: shear is persistence there.
    let remote = |st: &serde_json::Value| {
        st["scenarios"].as_array().unwrap().iter().filter(|s| s["sensor"] == "remote").cloned().collect::<Vec<_>>()
    };
    assert_eq!(remote(&studies[1]), remote(&studies[0]));
    // The comparison, findings and skill: finite, the best of each study.
    for c in multi["comparison"].as_array().unwrap() {
        for (m, st) in c["models"].as_array().unwrap().iter().zip(studies) {
            let got = x(&m["mean_power_kw"], "comparison");
            let best = st["scenarios"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|s| s["sensor"] == c["sensor"])
                .map(|s| x(&s["mean_power_kw"], "scenario"))
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(got, best, "{c}");
        }
    }
    assert_eq!(multi["findings"].as_array().unwrap().len(), 2);
    for f in multi["findings"].as_array().unwrap() {
        x(&f["value"], "finding");
    }
    let skill = multi["skill"].as_array().unwrap();
    assert_eq!(skill.len(), 27);
    for s in skill {
        let leads = s["leads"].as_array().unwrap();
        assert_eq!(leads.len(), 3, "{s}");
        for l in leads {
            // (A wide sample can score a CRPS above the mean's RMSE: no order between them.)
            assert!(x(&l["rmse"], "rmse") > 0.0 && x(&l["crps"], "crps") > 0.0, "{l}");
        }
    }
    let scores = |f: &str| {
        skill
            .iter()
            .filter(|s| s["forecast"] == f && s["sensor"] == "remote")
            .map(|s| s["leads"].clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(scores("shear"), scores("persistence"));
}
