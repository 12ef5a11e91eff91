//! The verdicts of METHOD.md section 8 and the day blocks of 11.4 on records
//! built to hit each rule: a month (intervals, every verdict consistent with
//! its interval and band), three days (too few blocks: point verdicts with
//! the reason), six hours (under a day: every finding `n/a`), a flat wind
//! field (every alpha ties: the alpha claims `n/a`) and a turbine that
//! cannot make power (the ratio undefined).
//!
//! The consistency checks restate the rule from the report's own fields
//! (band, value, interval) rather than calling the planner's `Band`, so that
//! a wrong rule in the planner cannot agree with itself here.

use planner::evaluation::{self, Evaluation, Subject};
use planner::record::default_record;
use planner::study::{self, Basis, Finding, StudyReport, Verdict};
use planner::{Params, Record};

fn first_intervals(k: usize) -> Record {
    let mut r = default_record();
    r.speeds.truncate(k * r.gates());
    r.times_s.truncate(k);
    r
}

fn study_of(rec: &Record, params: &Params, alphas: &str, bootstrap: usize) -> StudyReport {
    let eval = Evaluation { bootstrap, ..Evaluation::default() };
    let alphas = study::parse_alphas(alphas).unwrap();
    study::run(&study::StudyInput::new(rec, params, &alphas).with_evaluation(eval.clone()), &Default::default())
        .unwrap()
}

/// The band's bounds as numbers: unbounded ends become infinities; `alpha*`
/// has 1e-9 of slack for the decimal alpha grid and the slope's upper bound
/// 0 is strict (METHOD.md 8's table).
fn bounds(claim: usize, band: [Option<f64>; 2]) -> (f64, f64, bool, f64) {
    let slack = if claim == 5 { 1e-9 } else { 0.0 };
    (band[0].unwrap_or(f64::NEG_INFINITY), band[1].unwrap_or(f64::INFINITY), claim == 4, slack)
}

fn inside(x: f64, (lo, hi, strict, slack): (f64, f64, bool, f64)) -> bool {
    x >= lo - slack && if strict { x < hi } else { x <= hi + slack }
}

/// METHOD.md 8's rule for one value: by its interval when it has one, else by
/// the point.
fn expected(value: f64, ci: Option<[f64; 2]>, b: (f64, f64, bool, f64)) -> (Verdict, Basis) {
    match ci {
        None => (if inside(value, b) { Verdict::Holds } else { Verdict::Fails }, Basis::Point),
        Some([lo, hi]) => {
            let (blo, bhi, strict, slack) = b;
            let out = hi < blo - slack || if strict { lo >= bhi } else { lo > bhi + slack };
            let v = if inside(lo, b) && inside(hi, b) {
                Verdict::Holds
            } else if out {
                Verdict::Fails
            } else {
                Verdict::Inconclusive
            };
            (v, Basis::Interval)
        }
    }
}

/// Every assessed finding (and part) has the verdict its value, interval
/// and band give; `holds` agrees with `verdict`; a two-part claim combines
/// its parts and has no value or interval of its own.
fn check_consistent(findings: &[Finding]) {
    for (f, x) in findings.iter().enumerate() {
        assert_eq!(x.holds, x.verdict == Verdict::Holds, "{x:?}");
        let b = bounds(f, x.band);
        if x.parts.is_empty() {
            if x.verdict == Verdict::NotAssessable {
                assert!(x.reason.is_some() && x.value.is_none() && x.basis.is_none(), "{x:?}");
                continue;
            }
            let (v, basis) = expected(x.value.unwrap(), x.ci95, b);
            assert_eq!((x.verdict, x.basis), (v, Some(basis)), "{x:?}");
        } else {
            assert!(x.value.is_none() && x.ci95.is_none(), "{x:?}");
            for p in &x.parts {
                if p.verdict != Verdict::NotAssessable {
                    let (v, basis) = expected(p.value.unwrap(), p.ci95, b);
                    assert_eq!((p.verdict, p.basis), (v, Some(basis)), "{x:?}");
                }
            }
            let [a, c] = [x.parts[0].verdict, x.parts[1].verdict];
            let want = match (a, c) {
                (Verdict::Holds, Verdict::Holds) => Verdict::Holds,
                _ if a == Verdict::Fails || c == Verdict::Fails => Verdict::Fails,
                _ if a == Verdict::NotAssessable || c == Verdict::NotAssessable => Verdict::NotAssessable,
                _ => Verdict::Inconclusive,
            };
            assert_eq!(x.verdict, want, "{x:?}");
        }
    }
}

#[test]
fn a_month_has_intervals_and_every_verdict_follows_its_interval_and_band() {
    let r = study_of(&first_intervals(30 * 48), &Params::default(), "0.50:0.99:0.01", 500);
    let boot = &r.evaluation.bootstrap;
    assert_eq!((boot.blocks, boot.ci95_reason.as_deref()), (30, None));
    assert!(r.scenarios.iter().all(|s| s.ci95.is_some()));
    check_consistent(&r.findings);
    // the one-part claims that are assessed rest on their intervals
    for x in r.findings.iter().filter(|x| x.parts.is_empty() && x.verdict != Verdict::NotAssessable) {
        assert_eq!(x.basis, Some(Basis::Interval), "{x:?}");
        let [lo, hi] = x.ci95.unwrap();
        assert!(lo <= hi, "{x:?}");
    }
    // each verdict is one of the four words in the report
    let json = serde_json::to_value(&r).unwrap();
    for f in json["findings"].as_array().unwrap() {
        assert!(["holds", "fails", "inconclusive", "n/a"].contains(&f["verdict"].as_str().unwrap()), "{f}");
    }
}

#[test]
fn three_days_give_no_interval_and_point_verdicts_with_the_reason() {
    // 3 days and 5 intervals: 3 blocks, the last one taking the remainder
    let r = study_of(&first_intervals(3 * 48 + 5), &Params::default(), "0.50:0.99:0.07", 2000);
    let boot = &r.evaluation.bootstrap;
    assert_eq!(boot.blocks, 3);
    assert_eq!(boot.ci95_reason.as_deref(), Some("3 day blocks; an interval needs at least 10"));
    assert!(r.scenarios.iter().all(|s| s.ci95.is_none()));
    assert!(r.ucb_sweep.iter().all(|s| s.ci95.is_none()));
    assert!(r.baselines.omniscient.ci95.is_none() && r.baselines.fixed_best.ci95.is_none());
    check_consistent(&r.findings);
    for x in &r.findings {
        assert!(x.ci95.is_none() && x.parts.iter().all(|p| p.ci95.is_none()), "{x:?}");
        if x.verdict != Verdict::NotAssessable {
            assert_eq!(x.basis, Some(Basis::Point), "{x:?}");
        }
    }
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["evaluation"]["bootstrap"]["ci95_reason"], "3 day blocks; an interval needs at least 10");
}

#[test]
fn six_hours_leave_every_finding_unassessed() {
    let r = study_of(&first_intervals(12), &Params::default(), "0.50:0.99:0.07", 2000);
    assert_eq!(r.evaluation.bootstrap.blocks, 1);
    for x in &r.findings {
        assert_eq!((x.verdict, x.basis, x.holds), (Verdict::NotAssessable, None, false), "{x:?}");
        let why = x.reason.as_deref().unwrap();
        assert!(why.contains("fewer than one day evaluated: 12 intervals, a day is 48"), "{why}");
        assert!(x.parts.iter().all(|p| p.verdict == Verdict::NotAssessable && p.value.is_none()), "{x:?}");
    }
    // the runs themselves are still reported
    assert_eq!(r.scenarios.len(), 9);
    assert!(r.scenarios.iter().all(|s| s.metrics.mean_power_kw.is_finite()));
}

#[test]
fn a_flat_wind_field_leaves_the_alpha_claims_unassessed() {
    // The same 8 m/s everywhere for two days: Sigma is zero, every forecast
    // is exact, and every UCB alpha flies the same path.
    let (k, heights) = (96, vec![150.0, 200.0, 250.0, 300.0]);
    let rec = Record {
        times_s: (0..k).map(|i| 1800.0 * i as f64).collect(),
        speeds: vec![8.0; k * heights.len()],
        heights_m: heights,
        interval_s: 1800.0,
        source: "flat".into(),
    };
    let r = study_of(&rec, &Params::default(), "0.50:0.99:0.01", 0);
    let multiple: Vec<f64> =
        r.ucb_sweep.iter().filter(|p| p.sensor.name() == "multiple").map(|p| p.mean_power_kw).collect();
    assert!(multiple.windows(2).all(|w| w[0] == w[1]), "{multiple:?}");
    for (f, x) in r.findings.iter().enumerate() {
        if f >= 4 {
            assert_eq!(x.verdict, Verdict::NotAssessable, "{x:?}");
            assert!(x.reason.as_deref().unwrap().contains("flat"), "{x:?}");
        } else {
            assert_ne!(x.verdict, Verdict::NotAssessable, "{x:?}");
        }
    }
    check_consistent(&r.findings);
}

#[test]
fn without_positive_omniscient_power_the_ratio_is_undefined() {
    // A rated speed of 1 mm/s: the turbine generates nothing and pays to hold.
    let rec = first_intervals(2 * 48);
    let params = Params { v_r: 1e-3, ..Params::default() };
    let worst =
        evaluation::run(&rec, &params, &Evaluation { bootstrap: 0, ..Default::default() }, Subject::Fixed(false))
            .unwrap();
    assert!(worst.metrics.mean_power_kw < 0.0);
    assert_eq!(worst.metrics.ratio, None);
    let r = study_of(&rec, &params, "0.50:0.99:0.49", 0);
    assert!(r.baselines.omniscient.metrics.mean_power_kw < 0.0);
    assert!(r.scenarios.iter().all(|s| s.metrics.ratio.is_none()));
    let json = serde_json::to_value(&r).unwrap();
    assert!(json["baselines"]["fixed_worst"]["ratio"].is_null());
    // with positive power it is defined and at most 1
    let ok = evaluation::run(&rec, &Params::default(), &Evaluation::default(), Subject::Fixed(false)).unwrap();
    assert!(ok.metrics.ratio.is_some_and(|x| x > 0.0 && x <= 1.0));
}
