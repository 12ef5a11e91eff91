//! Golden report: the study's CSV on the first 10 days of the default record
//! must match the committed file (numbers to 1e-9 relative), so that any
//! change in the science shows up as a reviewed change of
//! `tests/golden/study_10days.csv`. Regenerate with
//! `UPDATE_GOLDEN=1 cargo test -p awe-cli --test golden`.

use planner::record::{default_record, Record};
use planner::solve::PlannerKind;
use planner::{study, Params};

fn first_days(days: usize) -> Record {
    let mut r = default_record();
    let k = days * 48;
    r.speeds.truncate(k * r.gates());
    r.times_s.truncate(k);
    r
}

#[test]
fn study_csv_matches_the_golden_file() {
    let rec = first_days(10);
    let alphas = study::parse_alphas("0.50:0.99:0.07").unwrap();
    let report =
        study::run(&rec, String::new(), &Params::default(), &alphas, PlannerKind::Dp, &Default::default()).unwrap();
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
