//! Golden reports: the study's CSV and its findings (verdicts, bases,
//! values, intervals, parts) on the first 10 days of the default record must
//! match the committed files (numbers to 1e-9 relative), so that any change
//! in the science shows up as a reviewed change of `tests/golden/`.
//! Regenerate with `UPDATE_GOLDEN=1 cargo test -p awe-cli --test golden`.

use planner::record::{default_record, Record};
use planner::{study, Params};

fn first_days(days: usize) -> Record {
    let mut r = default_record();
    let k = days * 48;
    r.speeds.truncate(k * r.gates());
    r.times_s.truncate(k);
    r
}

/// The study of the golden files: ten days, so ten day blocks, the fewest
/// that give intervals (METHOD.md 11.4).
fn golden_study() -> study::StudyReport {
    let rec = first_days(10);
    let alphas = study::parse_alphas("0.50:0.99:0.07").unwrap();
    study::run(&study::StudyInput::new(&rec, &Params::default(), &alphas), &Default::default()).unwrap()
}

/// Numbers equal to 1e-9 relative (the same tolerance as the CSV: the
/// golden files guard the science, not the last bits of the summation
/// order); everything else exactly.
fn same(got: &serde_json::Value, want: &serde_json::Value, at: &str) {
    use serde_json::Value;
    match (got, want) {
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{at}: {x} vs {y}");
        }
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{at}");
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                same(x, y, &format!("{at}[{k}]"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "{at}");
            for (k, x) in a {
                same(x, &b[k], &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(got, want, "{at}"),
    }
}

#[test]
fn study_findings_match_the_golden_file() {
    let report = golden_study();
    let got = serde_json::to_value(&report.findings).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/study_10days_findings.json");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
    }
    let want: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("golden file (UPDATE_GOLDEN=1 writes it)")).unwrap();
    same(&got, &want, "findings");
}

#[test]
fn study_csv_matches_the_golden_file() {
    let report = golden_study();
    let got = awe_cli::study::csv(&report);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/study_10days.csv");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(path, &got).unwrap();
    }
    let want = std::fs::read_to_string(path).expect("golden file (UPDATE_GOLDEN=1 writes it)");
    let (got_lines, want_lines): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    assert_eq!(got_lines.len(), want_lines.len());
    for (g, w) in got_lines.iter().zip(&want_lines) {
        for (a, b) in g.split(',').zip(w.split(',')) {
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(y)) => assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{a} vs {b} in\n{g}\n{w}"),
                _ => assert_eq!(a, b, "in\n{g}\n{w}"),
            }
        }
    }
}
