//! The statistical forecasts (METHOD.md 13) inside the closed loop, checked
//! by independent paths: a season in lockstep (runs grouped by the filter
//! they share, caches kept) against each run replayed by hand one epoch at a
//! time, its GP-KF filter rebuilt from the whole history at every epoch;
//! shear with a profiler against persistence over a season; the fit made
//! once by the evaluation against the fit of the fitting data by hand; a
//! run's state through its plain numbers and back.

use planner::evaluation::{Evaluation, SigmaMode};
use planner::forecast::gpkf::{GpGrid, StateError};
use planner::forecast::shear::shear_sums;
use planner::forecast::{fit, Fitted, ForecastKind, ForecastModel, Forecaster, Model, RunState};
use planner::record::{default_record, Wind};
use planner::sim::{self, PlanCache, Policy};
use planner::solve::PlannerKind;
use planner::{Objective, Params, Sensor};

mod common;
use common::slice;

/// The gates of one run replayed by hand over `test` (the evaluated part),
/// one epoch at a time through `Policy::epoch_from`: before each epoch the
/// run's state is rebuilt from scratch by observing every interval flown so
/// far (so nothing the season simulator keeps is used), with a fresh cache.
fn by_hand(policy: &Policy, test: &Wind, sigma: &dyn Fn(usize) -> Option<planner::forecast::Sigma>) -> Vec<usize> {
    let mut gates = vec![policy.grid.start()];
    let mut readings = vec![f64::NAN; test.n];
    for k in 1..test.intervals() {
        let mut state = policy.start();
        for (t, &a) in gates.iter().enumerate() {
            sim::mask(policy.sensor(), a, test.row(t), &mut readings);
            policy.observe(&mut state, t, a, &readings);
        }
        let a_t = gates[k - 1];
        sim::mask(policy.sensor(), a_t, test.row(k - 1), &mut readings);
        let epoch = policy.epoch_from(&state, a_t, &readings, sigma(k), &mut PlanCache::new(0)).unwrap();
        gates.push(epoch.solution.first());
    }
    gates
}

/// Several objectives of one sensor, in lockstep under `setup`.
fn policies(setup: &planner::evaluation::Setup, sensor: Sensor) -> Vec<Policy> {
    [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.6 }, Objective::Ucb { alpha: 0.9 }]
        .into_iter()
        .chain([Objective::ProbabilityOfImprovement])
        .map(|o| setup.policy(sensor, o, PlannerKind::Dp).unwrap())
        .collect()
}

#[test]
fn gpkf_and_shear_seasons_equal_the_loop_by_hand() {
    let rec = slice(&default_record(), 0, 4 * 48);
    let params = Params { samples: 30, ..Params::default() };
    for (forecast, sigma) in [
        (ForecastModel::Gpkf, None),
        (ForecastModel::Gpkf, Some(SigmaMode::Train)),
        (ForecastModel::Shear, Some(SigmaMode::Online)),
    ] {
        let eval = Evaluation { train_days: Some(1.0), sigma, forecast, bootstrap: 0, ..Evaluation::default() };
        let setup = eval.prepare(&rec, &params).unwrap();
        assert_eq!(setup.fitted.model(), forecast);
        for sensor in Sensor::ALL {
            let runs = policies(&setup, sensor);
            let season = setup.simulate_many(&runs, &|| {}).unwrap();
            let schedule = setup.schedule();
            for (p, t) in runs.iter().zip(&season) {
                let want = by_hand(p, &setup.test, &|k| schedule.at(k));
                assert_eq!(t.gates, want, "{forecast} {sigma:?} {sensor} {}", p.objective);
            }
        }
    }
}

#[test]
fn the_fit_is_made_once_on_the_fitting_data_of_method_13() {
    let rec = slice(&default_record(), 0, 6 * 48);
    let params = Params::default();
    let grid = planner::Grid::new(&rec.heights_m, &params).unwrap();
    let wind = rec.operating(&grid);
    let train = Wind { x: wind.x[..2 * 48 * wind.n].to_vec(), n: wind.n };
    for forecast in [ForecastModel::Shear, ForecastModel::Gpkf] {
        for (train_days, sigma, data) in [
            (None, None, &wind),
            (Some(2.0), Some(SigmaMode::Full), &wind),
            (Some(2.0), None, &train),
            (Some(2.0), Some(SigmaMode::Online), &train),
        ] {
            let eval = Evaluation { train_days, sigma, forecast, bootstrap: 0, ..Evaluation::default() };
            let want = fit(forecast, data, grid.heights_m(), &GpGrid::default()).unwrap();
            assert_eq!(eval.fit_forecast(&rec, &params).unwrap(), want, "{forecast} {train_days:?} {sigma:?}");
            let setup = eval.prepare(&rec, &params).unwrap();
            assert_eq!(setup.fitted, want);
            assert_eq!(setup.info().fitted.as_ref(), Some(&want));
            // Online shear runs 13.1's Sigma_b on the whole record's running
            // sums, with the training part's exponent.
            if let (Fitted::Shear(report), Some(SigmaMode::Online)) = (&want, sigma) {
                let sums = shear_sums(&wind, grid.heights_m(), report.fit.shear_exponent);
                assert_eq!(setup.sums.as_ref(), Some(&sums));
            }
        }
    }
    // Persistence and memory fit nothing, and their reports say nothing of it.
    for forecast in [ForecastModel::Persistence, ForecastModel::Memory] {
        let setup = Evaluation { forecast, bootstrap: 0, ..Evaluation::default() }.prepare(&rec, &params).unwrap();
        assert!(setup.info().fitted.is_none());
        let json = serde_json::to_value(setup.info()).unwrap();
        assert!(json.get("fitted").is_none(), "{json}");
        assert_eq!(json["forecast"], forecast.name());
    }
}

#[test]
fn given_fitted_values_are_the_fit_and_are_checked() {
    let rec = slice(&default_record(), 0, 4 * 48);
    let params = Params::default();
    let base = Evaluation { forecast: ForecastModel::Gpkf, bootstrap: 0, ..Evaluation::default() };
    let fitted = base.fit_forecast(&rec, &params).unwrap();
    let given = Evaluation { fitted_given: Some(fitted.clone()), ..base.clone() };
    let (a, b) = (base.prepare(&rec, &params).unwrap(), given.prepare(&rec, &params).unwrap());
    assert_eq!(a.fitted, b.fitted);
    let run = |s: &planner::evaluation::Setup| {
        s.simulate_many(&[s.policy(Sensor::Single, Objective::Ucb { alpha: 0.8 }, PlannerKind::Dp).unwrap()], &|| {})
    };
    assert_eq!(run(&a).unwrap(), run(&b).unwrap());
    // The values alone (as an FMU's parameters give them) fly the same.
    let Fitted::Gpkf(report) = &fitted else { unreachable!() };
    let bare = Fitted::given_gpkf(report.fit.clone(), &report.heights_m);
    let c = Evaluation { fitted_given: Some(bare), ..base.clone() }.prepare(&rec, &params).unwrap();
    assert_eq!(run(&c).unwrap(), run(&a).unwrap());
    // Another model's values than the forecast's.
    let e = Evaluation { forecast: ForecastModel::Shear, ..given.clone() }.validate().unwrap_err().to_string();
    assert!(e.contains("option `fitted` = gpkf") && e.contains("model given as `forecast`"), "{e}");
    // Values out of their limits, named with the limit.
    let Fitted::Gpkf(mut report) = fitted.clone() else { unreachable!() };
    report.fit.gp_noise = -1.0;
    let bad = Evaluation { fitted_given: Some(Fitted::Gpkf(report)), ..base.clone() };
    let e = bad.prepare(&rec, &params).unwrap_err().to_string();
    assert!(e.contains("`gp_noise` = -1"), "{e}");
    // Values fitted on other gates.
    let low = Params { h_max: 800.0, ..Params::default() };
    let e = given.prepare(&rec, &low).unwrap_err().to_string();
    assert!(e.contains("option `fitted`") && e.contains("operating gates"), "{e}");
}

#[test]
fn shear_with_a_profiler_flies_persistence_s_season() {
    let rec = slice(&default_record(), 0, 3 * 48);
    let params = Params { samples: 30, ..Params::default() };
    let season = |forecast| {
        let setup = Evaluation { forecast, bootstrap: 0, ..Evaluation::default() }.prepare(&rec, &params).unwrap();
        setup.simulate_many(&policies(&setup, Sensor::Remote), &|| {}).unwrap()
    };
    let (shear, persistence) = (season(ForecastModel::Shear), season(ForecastModel::Persistence));
    assert_eq!(shear, persistence);
    // So do the shear values given alone.
    let fitted = Evaluation { forecast: ForecastModel::Shear, ..Evaluation::default() }.fit_forecast(&rec, &params);
    let Fitted::Shear(report) = fitted.unwrap() else { unreachable!() };
    let given = Evaluation {
        forecast: ForecastModel::Shear,
        fitted_given: Some(Fitted::given_shear(report.fit)),
        bootstrap: 0,
        ..Evaluation::default()
    };
    let setup = given.prepare(&rec, &params).unwrap();
    assert_eq!(setup.simulate_many(&policies(&setup, Sensor::Remote), &|| {}).unwrap(), persistence);
    // And with a tether sensor it does not (the exponent is not 0).
    let setup = Evaluation { forecast: ForecastModel::Shear, bootstrap: 0, ..Evaluation::default() }
        .prepare(&rec, &params)
        .unwrap();
    let Fitted::Shear(report) = &setup.fitted else { unreachable!() };
    assert!(report.fit.shear_exponent > 0.05, "{}", report.fit.shear_exponent);
}

#[test]
fn a_run_s_state_goes_through_plain_numbers_and_back() {
    let rec = slice(&default_record(), 0, 2 * 48);
    let params = Params { samples: 10, ..Params::default() };
    let grid = planner::Grid::new(&rec.heights_m, &params).unwrap();
    let wind = rec.operating(&grid);
    let n = grid.len();
    let gpkf = fit(ForecastModel::Gpkf, &wind, grid.heights_m(), &GpGrid::default()).unwrap();
    let sigma = planner::forecast::Sigma::estimate(&wind);
    for (fitted, len) in [
        (Fitted::Persistence, 0),
        (Fitted::Memory, 1 + 2 * n),
        (fit(ForecastModel::Shear, &wind, grid.heights_m(), &GpGrid::default()).unwrap(), 0),
        (gpkf.clone(), 1 + n + n * (n + 1) / 2),
    ] {
        for sensor in Sensor::ALL {
            let f = Forecaster::new(&params, grid.heights_m(), sigma, sensor, &fitted).unwrap();
            assert_eq!(f.state_len(n), len);
            // By bits: a memory's never-seen readings are NaN.
            let bits = |s: &RunState| s.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let mut state = f.start(n);
            assert_eq!(bits(&f.restore(n, &state.values()).unwrap()), bits(&state));
            for t in 0..7 {
                f.observe(&mut state, t, (3 * t) % n, wind.row(t));
                let values = state.values();
                assert_eq!(values.len(), len);
                let back = f.restore(n, &values).unwrap();
                assert_eq!(bits(&back), bits(&state), "{} {sensor} t {t}", fitted.model());
                if !matches!(state, RunState::Persistence(Some(_))) {
                    assert_eq!(back, state);
                }
                // The restored state forecasts as the original, bit for bit.
                let (mut a, mut b) = (Vec::new(), Vec::new());
                f.sources_into(&state, 2, wind.row(t), None, &mut a);
                f.sources_into(&back, 2, wind.row(t), None, &mut b);
                let cells = |s: &[planner::forecast::Source]| {
                    s.iter().map(|s| (s.gate, s.age, s.mean.to_bits(), s.variance.to_bits())).collect::<Vec<_>>()
                };
                assert_eq!(cells(&a), cells(&b));
            }
        }
    }
    // Refused: a wrong length, a broken count, a non-finite filter value.
    let f = Forecaster::new(&params, grid.heights_m(), sigma, Sensor::Single, &gpkf).unwrap();
    let good = f.start(n).values();
    let e = f.restore(n, &good[1..]).unwrap_err();
    assert!(matches!(e, StateError::Length { part: "state", .. }), "{e}");
    assert!(e.to_string().contains(&format!("expected {}", good.len())), "{e}");
    let mut bad = good.clone();
    bad[0] = 1.5;
    let e = f.restore(n, &bad).unwrap_err().to_string();
    assert!(e.contains("`intervals`[0] = 1.5 must be a whole number"), "{e}");
    let mut bad = good.clone();
    bad[1] = f64::NAN;
    assert!(f.restore(n, &bad).unwrap_err().to_string().contains("`mean`[0] = NaN must be finite"));
    let memory = Forecaster::new(&params, grid.heights_m(), sigma, Sensor::Single, &Fitted::Memory).unwrap();
    let mut bad = memory.start(n).values();
    bad[2] = -2.0;
    let e = memory.restore(n, &bad).unwrap_err().to_string();
    assert!(e.contains("`seen`[1] = -2") && e.contains("-1 (never)"), "{e}");
    // A memory policy's memory is kept only by a memory forecaster.
    assert!(matches!(memory.start(n), RunState::Persistence(Some(_))));
    let p = Policy::new(params, grid, sigma, Sensor::Single, Objective::ExpectedEnergy, PlannerKind::Dp)
        .unwrap()
        .with_forecast(ForecastKind::Memory);
    assert_eq!(p.forecaster.model(), ForecastModel::Memory);
}

#[test]
fn a_gpkf_study_does_not_depend_on_its_threads() {
    let rec = slice(&default_record(), 0, 3 * 48);
    let params = Params { samples: 20, ..Params::default() };
    let alphas = planner::study::parse_alphas("0.5:0.99:0.1").unwrap();
    let eval = Evaluation { forecast: ForecastModel::Gpkf, bootstrap: 0, ..Evaluation::default() };
    let study = |threads| {
        let execution = planner::study::Execution { threads, tick: &|| {} };
        let r = planner::study::run(
            &planner::study::StudyInput::new(&rec, &params, &alphas).with_evaluation(eval.clone()),
            &execution,
        )
        .unwrap();
        serde_json::to_value((&r.scenarios, &r.ucb_sweep, &r.evaluation)).unwrap()
    };
    let one = study(1);
    assert_eq!(study(3), one);
    assert_eq!(one[2]["forecast"], "gpkf");
}
