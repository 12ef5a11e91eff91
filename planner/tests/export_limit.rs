//! The export limit of METHOD.md section 14, checked against the
//! section's formulas recomputed here: the capped power and its
//! invariants, the objectives on capped samples, the closed loop (the
//! omniscient optimum bounds every controller under the cap, a series equal
//! to a constant is the constant, no cap is the uncapped model bit for
//! bit), the cap-aware controller against the cap-blind one where the cap
//! binds, and the split's own rows.

use planner::cap::ExportLimit;
use planner::evaluation::{self, Evaluation, Subject};
use planner::forecast::{Persistence, Sigma};
use planner::objective::{Evaluator, Objective, PowerCache};
use planner::plant::{capped_parts, capped_power, power, power_parts};
use planner::record::{default_record, Record};
use planner::sensor::Sensor;
use planner::sim::Season;
use planner::solve::PlannerKind;
use planner::study;
use planner::{Grid, Params};
use proptest::prelude::*;
use std::cell::RefCell;

mod common;
use common::slice;

/// Section 14's net power with section 2's `P_gen`, written out here.
fn formula(p: &Params, u_km: f64, v: f64, c: f64) -> f64 {
    let gen = p.k1 * v.min(p.v_r).powi(3);
    gen.min(c) - p.k2 * v * v - p.k3 * v * v * u_km.abs()
}

proptest! {
    #[test]
    fn capped_power_is_the_formula_and_keeps_its_invariants(
        v in 0.0f64..30.0, u in -0.3f64..0.3, c in 0.0f64..150.0, c2 in 0.0f64..150.0,
    ) {
        let p = Params::default();
        let (parts, cut) = capped_parts(&p, u, v, 300.0, c);
        // The formula, to rounding (the terms are summed in another order).
        prop_assert!((capped_power(&p, u, v, 300.0, c) - formula(&p, u, v, c)).abs() < 1e-9);
        prop_assert!((parts.net() - capped_power(&p, u, v, 300.0, c)).abs() < 1e-9);
        prop_assert!(parts.p1 <= c && cut >= 0.0);
        let full = power_parts(&p, u, v, 300.0);
        // p1 + curtailed = P_gen, exactly when nothing is cut.
        prop_assert!((parts.p1 + cut - full.p1).abs() <= 1e-12 * full.p1.abs().max(1.0));
        prop_assert_eq!((parts.p2, parts.p3), (full.p2, full.p3));
        // A cap never adds power, and a larger one never takes more.
        prop_assert!(capped_power(&p, u, v, 300.0, c) <= power(&p, u, v, 300.0));
        let (lo, hi) = (c.min(c2), c.max(c2));
        prop_assert!(capped_power(&p, u, v, 300.0, lo) <= capped_power(&p, u, v, 300.0, hi));
        // No cap is the uncapped model, bit for bit.
        prop_assert_eq!(capped_power(&p, u, v, 300.0, f64::INFINITY).to_bits(), power(&p, u, v, 300.0).to_bits());
        let (none, zero) = capped_parts(&p, u, v, 300.0, f64::INFINITY);
        prop_assert_eq!(none, full);
        prop_assert_eq!(zero, 0.0);
    }
}

/// The stage rewards under a cap are section 5's objectives on the
/// capped power samples (computed here from the raw samples), with PI's
/// reference `min(P_gen(X_t(a_t)), c) - k2 X_t(a_t)^2`; the shared and
/// cached evaluators agree with the single one.
#[test]
fn objectives_rank_and_count_the_capped_samples() {
    let params = Params { samples: 40, ..Params::default() };
    let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
    let grid = Grid::new(&heights, &params).unwrap();
    let readings: Vec<f64> = (0..18).map(|i| 6.0 + 0.6 * i as f64).collect();
    let f = Persistence::new(&params, Sigma { hh: 0.3, ht: 0.05, tt: 2.0 }, Sensor::Multiple).forecast(4, &readings);
    for cap in [0.0, 25.0, 60.0] {
        let ev = Evaluator::new(&params, &grid, &f).with_cap(cap);
        let cache = RefCell::new(PowerCache::default());
        let shared = Evaluator::new(&params, &grid, &f).with_cap(cap).shared_with(&cache);
        let p_ref = formula(&params, 0.0, readings[4], cap);
        let from = 4;
        let ee = ev.rewards(&Objective::ExpectedEnergy, p_ref, from);
        let ucb = ev.rewards(&Objective::Ucb { alpha: 0.7 }, p_ref, from);
        let pi = ev.rewards(&Objective::ProbabilityOfImprovement, p_ref, from);
        assert_eq!(ucb, shared.rewards(&Objective::Ucb { alpha: 0.7 }, p_ref, from));
        let mut checked = 0;
        for s in 1..=3 {
            for to in 0..18 {
                if !grid.reachable(from, to) {
                    continue;
                }
                let u = grid.move_km(from, to);
                let mut p: Vec<f64> = f.samples(s, to).iter().map(|&v| formula(&params, u, v, cap)).collect();
                let mean = p.iter().sum::<f64>() / p.len() as f64;
                assert!((ee.get(s, from, to) - mean).abs() < 1e-9, "cap {cap} lead {s} gate {to}");
                let above = p.iter().filter(|&&x| x > p_ref).count();
                assert_eq!(pi.get(s, from, to), ((above as f64).max(0.5) / 40.0).ln(), "cap {cap}");
                p.sort_by(f64::total_cmp);
                assert!((ucb.get(s, from, to) - p[27]).abs() < 1e-9, "rank ceil(0.7 * 40) = 28");
                assert!(ucb.get(s, from, to) <= cap - params.k2 * f.samples(s, to)[0].powi(2) + 1e-9);
                checked += 1;
            }
        }
        assert!(checked > 20);
    }
}

fn setup(rec: &Record, limit: ExportLimit, blind: bool) -> evaluation::Setup {
    Evaluation { bootstrap: 0, ..Evaluation::default() }
        .prepare(rec, &Params::default())
        .unwrap()
        .with_export_limit(limit, blind)
        .unwrap()
}

/// Under a cap the omniscient optimum, which knows every cap, bounds every
/// controller (cap-aware or blind) and every fixed altitude; and a series
/// of one value in every interval is that constant, bit for bit.
#[test]
fn omniscient_bounds_every_controller_and_a_constant_series_is_the_constant() {
    let rec = slice(&default_record(), 0, 240);
    let constant = setup(&rec, ExportLimit::Constant(40.0), false);
    let series = setup(&rec, ExportLimit::series("forty", &vec![40.0; 240]).unwrap(), false);
    let omni = constant.omniscient();
    assert_eq!(omni, series.omniscient());
    let omni_kw = omni.mean_power_kw();
    assert!(omni.power.iter().all(|p| p.p1 <= 40.0));
    for blind in [false, true] {
        let constant = setup(&rec, ExportLimit::Constant(40.0), blind);
        let series = setup(&rec, ExportLimit::series("forty", &vec![40.0; 240]).unwrap(), blind);
        for sensor in Sensor::ALL {
            for objective in
                [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.6 }, Objective::ProbabilityOfImprovement]
            {
                let policy = constant.policy(sensor, objective, PlannerKind::Dp).unwrap();
                let t = constant.simulate_many(std::slice::from_ref(&policy), &|| {}).unwrap().remove(0);
                let other = series.policy(sensor, objective, PlannerKind::Dp).unwrap();
                assert_eq!(series.simulate_many(std::slice::from_ref(&other), &|| {}).unwrap()[0], t);
                assert!(t.mean_power_kw() <= omni_kw + 1e-9, "{sensor} {objective} blind {blind}");
                assert!(t.power.iter().all(|p| p.p1 <= 40.0));
            }
        }
    }
    for best in [true, false] {
        assert!(constant.fixed_hindsight(best).1.mean_power_kw() <= omni_kw + 1e-9);
    }
}

/// No cap (none, `+inf`, `>= 1e30`, a series of `inf`) flies and reports
/// what the uncapped model does, bit for bit (the series reports a
/// curtailed power of zero besides).
#[test]
fn no_cap_is_the_uncapped_model_bit_for_bit() {
    let rec = slice(&default_record(), 0, 200);
    let plain = Evaluation { bootstrap: 0, ..Evaluation::default() };
    assert_eq!(ExportLimit::constant(1e30).unwrap(), ExportLimit::None);
    for subject in [
        Subject::Controller {
            sensor: Sensor::Multiple,
            objective: Objective::Ucb { alpha: 0.6 },
            planner: PlannerKind::Dp,
        },
        Subject::Controller {
            sensor: Sensor::Remote,
            objective: Objective::ExpectedEnergy,
            planner: PlannerKind::Flow,
        },
        Subject::Omniscient,
        Subject::Fixed(true),
    ] {
        let want = evaluation::run(&rec, &Params::default(), &plain, subject).unwrap();
        let none = evaluation::run_prepared(&setup(&rec, ExportLimit::None, false), subject, &|| {}).unwrap();
        assert_eq!(none.trajectory, want.trajectory);
        assert_eq!(none.metrics, want.metrics);
        let inf = ExportLimit::series("inf", &vec![f64::INFINITY; 200]).unwrap();
        let series = evaluation::run_prepared(&setup(&rec, inf, false), subject, &|| {}).unwrap();
        assert_eq!(series.trajectory.gates, want.trajectory.gates);
        assert_eq!(series.trajectory.power, want.trajectory.power);
        assert_eq!(series.metrics.p1_curtailed_kw, Some(0.0));
        assert_eq!(series.metrics.mean_power_kw.to_bits(), want.metrics.mean_power_kw.to_bits());
    }
}

/// A record where the wind grows with height and a cap that binds at the
/// lowest gate already: a cap-aware controller sees nothing to gain in
/// climbing and holds low, where holding costs least; a cap-blind one
/// climbs for wind it cannot sell and pays for it.
#[test]
fn cap_aware_beats_cap_blind_where_the_cap_binds() {
    let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
    let k = 300;
    let speeds: Vec<f64> =
        (0..k).flat_map(|t| (0..18).map(move |i| 9.0 + 0.25 * i as f64 + 0.8 * ((t as f64) / 5.0).sin())).collect();
    let rec = Record {
        times_s: (0..k).map(|t| 1_404_172_800.0 + 1800.0 * t as f64).collect(),
        heights_m: heights,
        speeds,
        interval_s: 1800.0,
        source: "shear".into(),
    };
    // P_gen at the lowest gate is at least 0.0579 * 8.2^3 = 31.9 kW.
    let cap = 25.0;
    // (Remote sensors, which see the wind above: the others forecast the
    // gates above them with the wind at their own, and see no gain in
    // climbing, capped or not.)
    let sensor = Sensor::Remote;
    for objective in [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.6 }] {
        let run = |blind: bool| {
            let s = setup(&rec, ExportLimit::Constant(cap), blind);
            evaluation::run_prepared(&s, Subject::Controller { sensor, objective, planner: PlannerKind::Dp }, &|| {})
                .unwrap()
        };
        let (aware, blind) = (run(false), run(true));
        assert!(
            aware.metrics.mean_power_kw > blind.metrics.mean_power_kw + 0.5,
            "{objective}: {:?} {:?}",
            aware.metrics,
            blind.metrics
        );
        assert!(aware.metrics.travel_km < blind.metrics.travel_km, "{objective}");
        // Both are curtailed; the blind one, flying higher, more.
        assert!(blind.metrics.p1_curtailed_kw.unwrap() > aware.metrics.p1_curtailed_kw.unwrap());
    }
}

/// With a split the test part flies under its own rows of the series, and
/// the trained fixed altitude is chosen by the training part's caps: caps
/// of 0 over the training part make every gate's capped mean `-k2 mean
/// v^2`, so the best is the gate of least training wind.
#[test]
fn a_split_uses_the_series_own_rows() {
    let rec = slice(&default_record(), 0, 480);
    let eval = Evaluation { train_days: Some(3.0), bootstrap: 0, ..Evaluation::default() };
    let s = 144; // 3 days of 30 minutes
    let caps: Vec<f64> = (0..480).map(|k| if k < s { 0.0 } else { f64::INFINITY }).collect();
    let capped = eval
        .prepare(&rec, &Params::default())
        .unwrap()
        .with_export_limit(ExportLimit::series("split", &caps).unwrap(), false)
        .unwrap();
    let plain = eval.prepare(&rec, &Params::default()).unwrap();
    let subject =
        Subject::Controller { sensor: Sensor::Single, objective: Objective::ExpectedEnergy, planner: PlannerKind::Dp };
    let a = evaluation::run_prepared(&capped, subject, &|| {}).unwrap();
    let b = evaluation::run_prepared(&plain, subject, &|| {}).unwrap();
    assert_eq!(a.trajectory.power, b.trajectory.power, "the test part's caps are all inf");
    let (gate, _) = capped.fixed_trained(true).unwrap();
    let season = Season::new(&rec, &Params::default()).unwrap();
    let mean_v2 = |i: usize| (0..s).map(|k| season.wind.at(k, i).powi(2)).sum::<f64>();
    let least = (0..season.grid.len()).min_by(|&x, &y| mean_v2(x).total_cmp(&mean_v2(y))).unwrap();
    assert_eq!(gate, least);
    assert_ne!(gate, plain.fixed_trained(true).unwrap().0, "the uncapped choice differs");
    // A series that does not fit the record is refused.
    let e = eval
        .prepare(&rec, &Params::default())
        .unwrap()
        .with_export_limit(ExportLimit::series("short", &caps[..479]).unwrap(), false)
        .unwrap_err();
    assert!(e.to_string().contains("479 cap(s) for a season of 480 interval(s)"), "{e}");
}

/// The study under a cap runs its scenarios both ways and reports, per
/// sensor, the best strategies' difference with its paired interval.
#[test]
fn a_capped_study_compares_cap_aware_with_cap_blind() {
    let rec = slice(&default_record(), 0, 12 * 48);
    let alphas = study::parse_alphas("0.50:0.90:0.2").unwrap();
    let eval = Evaluation { bootstrap: 200, ..Evaluation::default() };
    let run = |limit: &ExportLimit| {
        let p = Params::default();
        study::run(
            &study::StudyInput::new(&rec, &p, &alphas).with_evaluation(eval.clone()).with_export_limit(limit.clone()),
            &Default::default(),
        )
        .unwrap()
    };
    let r = run(&ExportLimit::Constant(35.0));
    assert_eq!(r.cap_comparison.len(), 3);
    assert_eq!(r.cap_blind_scenarios.len(), 9);
    for (j, c) in r.cap_comparison.iter().enumerate() {
        let best =
            |sc: &[study::Scenario]| sc.iter().map(|s| s.metrics.mean_power_kw).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(c.aware_kw, best(&r.scenarios[3 * j..3 * j + 3]));
        assert_eq!(c.blind_kw, best(&r.cap_blind_scenarios[3 * j..3 * j + 3]));
        assert_eq!(c.difference_kw, c.aware_kw - c.blind_kw);
        let [lo, hi] = c.ci95.expect("12 day blocks give an interval");
        assert!(lo <= hi && lo.is_finite() && hi.is_finite());
        let mwh = c.aware_curtailed_kw * (12 * 48) as f64 * 0.5 / 1000.0;
        assert!((c.aware_curtailed_mwh - mwh).abs() < 1e-9);
    }
    for sc in r.scenarios.iter().chain(&r.cap_blind_scenarios) {
        assert!(sc.metrics.p1_kw <= 35.0 && sc.metrics.p1_curtailed_kw.unwrap() >= 0.0);
        assert!(sc.metrics.mean_power_kw <= r.baselines.omniscient.metrics.mean_power_kw + 1e-9);
    }
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["export_limit"], serde_json::json!({"kind": "constant", "kw": 35.0}));
    assert!(json["scenarios"][0]["p1_curtailed_kw"].is_number());
    // Without a cap none of it is reported.
    let plain = run(&ExportLimit::None);
    let json = serde_json::to_value(&plain).unwrap();
    for key in ["export_limit", "cap_blind_scenarios", "cap_comparison"] {
        assert!(json.get(key).is_none(), "{key}");
    }
    assert!(json["scenarios"][0].get("p1_curtailed_kw").is_none());
}

/// The convex formulations plan with the capped `p1` (METHOD.md 9, 14):
/// the flow LP's optimum is DP's at every epoch of a capped season (to
/// Clarabel's tolerances, 1e-8 relative gap, which leave it within 1e-6),
/// and the continuous relaxation bounds DP from above; the loops report
/// the curtailed power, which the omniscient optimum bounds from above too.
#[test]
fn the_convex_planners_plan_with_the_capped_power() {
    let rec = slice(&default_record(), 0, 150);
    let options = planner::compare::CompareOptions { planners: PlannerKind::ALL.to_vec(), ..Default::default() };
    let eval = Evaluation { bootstrap: 0, ..Evaluation::default() };
    let limit = ExportLimit::Constant(30.0);
    let r = planner::compare::compare_capped(&rec, &Params::default(), &options, &eval, &limit, false).unwrap();
    assert_eq!(r.export_limit, limit.info());
    let omni = setup(&rec, limit.clone(), false).omniscient().mean_power_kw();
    assert_eq!(r.omniscient_kw, omni);
    for row in &r.rows {
        assert!(row.p1_curtailed_kw.unwrap() >= 0.0);
        assert!(row.mean_power_kw <= omni + 1e-9, "{row:?}");
        match row.planner.as_str() {
            "dp" => assert_eq!((row.first_move_differs, row.max_rel_gap), (0, 0.0)),
            "flow" => assert!(row.max_rel_gap <= 1e-6, "{row:?}"),
            _ => {}
        }
    }
    // The relaxation's bound: its optimum at an epoch is at least DP's.
    let s = setup(&rec, limit, false);
    let continuous = PlannerKind::ALL[2]; // dp, flow, continuous
    let policy = s.policy(Sensor::Remote, Objective::ExpectedEnergy, continuous).unwrap();
    let mut epochs = 0;
    s.simulate_observed(&policy, &mut |e| {
        let dp = planner::solve::dp::solve(e.evaluator.grid(), e.rewards, e.a_t);
        assert!(e.solution.plan.value >= dp.value - 1e-6 * dp.value.abs().max(1.0), "epoch {}", e.k);
        assert_eq!(e.evaluator.cap(), 30.0);
        epochs += 1;
    })
    .unwrap();
    assert_eq!(epochs, 149);
}

#[test]
fn a_study_of_several_forecasts_refuses_an_export_limit_before_any_run() {
    let rec = slice(&default_record(), 0, 2 * 48);
    let (p, alphas) = (Params::default(), [0.5]);
    let input = study::StudyInput::new(&rec, &p, &alphas).with_export_limit(ExportLimit::Constant(40.0));
    let forecasts = [planner::forecast::ForecastModel::Persistence];
    let err = study::run_forecasts(&input, &forecasts, &Default::default()).unwrap_err().to_string();
    assert!(err.contains("`forecasts` = persistence") && err.contains("no export limit beside it"), "{err}");
    // Without the cap the same input runs.
    let input = study::StudyInput { limit: ExportLimit::None, ..input };
    assert_eq!(study::run_forecasts(&input, &forecasts, &Default::default()).unwrap().studies.len(), 1);
}
