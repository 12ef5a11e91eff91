//! Cross-checks of the honest-evaluation options (METHOD.md section 11):
//! the split against a sub-record, online Sigma against from-scratch
//! estimates, memory against persistence (remote) and against a brute-force
//! search, the lockstep sharing of memory forecasts, the bootstrap's
//! degenerate cases and coverage, and the refusals.

use planner::bootstrap::{interval95, Bootstrap, SEED};
use planner::evaluation::{self, Evaluation, SigmaMode, Subject};
use planner::forecast::{ForecastKind, ForecastModel, Memory, Model, Observation, Persistence, Sigma, SigmaSums};
use planner::record::{default_record, Record, Wind};
use planner::sim::{self, Policy};
use planner::solve::PlannerKind;
use planner::study::{self, StudyReport};
use planner::{Grid, Objective, Params, Sensor};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::slice;

fn alphas() -> Vec<f64> {
    study::parse_alphas("0.50:0.99:0.16").unwrap()
}

fn study_of(rec: &Record, eval: &Evaluation) -> StudyReport {
    study::run(
        &study::StudyInput::new(rec, &Params::default(), &alphas()).with_evaluation(eval.clone()),
        &Default::default(),
    )
    .unwrap()
}

fn operating(rec: &Record) -> (Grid, Wind) {
    let grid = Grid::new(&rec.heights_m, &Params::default()).unwrap();
    let wind = rec.operating(&grid);
    (grid, wind)
}

#[test]
fn split_with_full_sigma_equals_the_test_part_as_a_record_of_its_own() {
    let rec = slice(&default_record(), 0, 12 * 48);
    let (_, wind) = operating(&rec);
    let split =
        Evaluation { train_days: Some(4.0), sigma: Some(SigmaMode::Full), bootstrap: 0, ..Evaluation::default() };
    let got = study_of(&rec, &split);
    assert_eq!(got.evaluation.train_intervals, 192);
    assert_eq!(got.evaluation.test_intervals, 12 * 48 - 192);
    let test = slice(&rec, 192, 12 * 48);
    let whole = Evaluation { sigma_given: Some(Sigma::estimate(&wind)), bootstrap: 0, ..Evaluation::default() };
    let want = study_of(&test, &whole);
    assert_eq!(got.sigma, want.sigma);
    for (g, w) in got.scenarios.iter().zip(&want.scenarios) {
        assert_eq!((g.sensor, g.objective, g.alpha, g.metrics), (w.sensor, w.objective, w.alpha, w.metrics));
    }
    for (g, w) in got.ucb_sweep.iter().zip(&want.ucb_sweep) {
        assert_eq!((g.sensor, g.alpha, g.mean_power_kw), (w.sensor, w.alpha, w.mean_power_kw));
    }
    let (gb, wb) = (&got.baselines, &want.baselines);
    assert_eq!(gb.omniscient.metrics, wb.omniscient.metrics);
    assert_eq!((gb.fixed_best.metrics, gb.fixed_best.altitude_m), (wb.fixed_best.metrics, wb.fixed_best.altitude_m));
    assert_eq!(gb.fixed_worst.metrics, wb.fixed_worst.metrics);
    assert!(wb.fixed_trained_best.is_none());
    // The trained choice is the hindsight choice of the training part, flown over the test part.
    let train = study_of(&slice(&rec, 0, 192), &Evaluation { bootstrap: 0, ..Evaluation::default() });
    let trained = gb.fixed_trained_best.as_ref().unwrap();
    assert_eq!(trained.altitude_m, train.baselines.fixed_best.altitude_m);
    let gate = got.record.gates_m.iter().position(|&h| Some(h) == trained.altitude_m).unwrap();
    let (test_grid, test_wind) = operating(&test);
    let flown = sim::fixed_at(&Params::default(), &test_grid, &test_wind, gate);
    assert_eq!(trained.metrics, flown.metrics(wb.omniscient.metrics.mean_power_kw));
    assert_eq!(gb.fixed_trained_worst.as_ref().unwrap().altitude_m, train.baselines.fixed_worst.altitude_m);
    for (g, w) in got.findings.iter().zip(&want.findings) {
        // The parity finding compares with the trained fixed altitude under a split.
        if !g.claim.contains("fixed altitude (within") {
            assert_eq!((g.value, g.holds), (w.value, w.holds), "{}", g.claim);
        }
    }
}

#[test]
fn training_sigma_is_the_estimate_of_the_training_part() {
    let rec = slice(&default_record(), 0, 6 * 48);
    let eval = Evaluation { train_days: Some(2.5), bootstrap: 0, ..Evaluation::default() };
    let setup = eval.prepare(&rec, &Params::default()).unwrap();
    assert_eq!((setup.first, setup.sigma_mode), (120, SigmaMode::Train));
    let (_, train) = operating(&slice(&rec, 0, 120));
    assert_eq!(setup.sigma, Sigma::estimate(&train));
    // halves round up: 1/96 day is half an interval
    let half = Evaluation { train_days: Some(2.5 + 1.0 / 96.0), bootstrap: 0, ..Evaluation::default() };
    assert_eq!(half.prepare(&rec, &Params::default()).unwrap().first, 121);
}

#[test]
fn online_sigma_equals_a_from_scratch_estimate_at_every_epoch() {
    let rec = slice(&default_record(), 0, 5 * 48);
    let (_, wind) = operating(&rec);
    let sums = SigmaSums::new(&wind);
    for k in [0, 1, 2, 3, 7, 48, 100, 5 * 48 - 1, 5 * 48] {
        // Sigma_k: the (k', i) with k' <= k - 2, i.e. the record's rows 0..=k-1.
        let rows = k.min(wind.intervals());
        let prefix = Wind { x: wind.x[..rows * wind.n].to_vec(), n: wind.n };
        assert_eq!(sums.at_epoch(k), Sigma::estimate(&prefix), "epoch {k}");
    }
    assert_eq!(sums.at_epoch(1), Sigma { hh: 0.0, ht: 0.0, tt: 0.0 });
    assert_eq!(sums.total(), Sigma::estimate(&wind));
}

/// The closed loop by hand: one epoch at a time with `Policy::epoch_observed`,
/// `Sigma_k` re-estimated from scratch and the memory rebuilt from the
/// whole history at every epoch.
fn by_hand(policy: &Policy, wind: &Wind, first: usize, online: bool) -> Vec<usize> {
    let test = Wind { x: wind.x[first * wind.n..].to_vec(), n: wind.n };
    let mut gates = vec![policy.grid.start()];
    let mut readings = vec![f64::NAN; wind.n];
    for k in 1..test.intervals() {
        let mut memory = Memory::new(wind.n);
        for (t, &a) in gates.iter().enumerate() {
            memory.observe(t, policy.sensor(), a, test.row(t));
        }
        let a_t = gates[k - 1];
        sim::mask(policy.sensor(), a_t, test.row(k - 1), &mut readings);
        let rows = first + k - 1; // rows 0..=first+k-2 of the record
        let sigma = online.then(|| Sigma::estimate(&Wind { x: wind.x[..rows * wind.n].to_vec(), n: wind.n }));
        let with_memory = policy.forecaster.model() == ForecastModel::Memory;
        let obs = Observation { a_t, readings: &readings, memory: with_memory.then_some(&memory), sigma };
        gates.push(policy.epoch_observed(&obs).unwrap().solution.first());
    }
    gates
}

#[test]
fn the_season_with_online_sigma_and_memory_equals_the_loop_by_hand() {
    let rec = slice(&default_record(), 0, 4 * 48);
    let params = Params { samples: 30, ..Params::default() };
    let (_, wind) = operating(&rec);
    for (forecast, sensor) in [
        (ForecastModel::Memory, Sensor::Single),
        (ForecastModel::Memory, Sensor::Multiple),
        (ForecastModel::Persistence, Sensor::Multiple),
    ] {
        let eval = Evaluation {
            train_days: Some(2.0),
            sigma: Some(SigmaMode::Online),
            forecast,
            bootstrap: 0,
            ..Evaluation::default()
        };
        let setup = eval.prepare(&rec, &params).unwrap();
        let policies: Vec<Policy> = [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.7 }]
            .into_iter()
            .map(|o| setup.policy(sensor, o, PlannerKind::Dp).unwrap())
            .collect();
        let runs = setup.simulate_many(&policies, &|| {}).unwrap();
        for (p, t) in policies.iter().zip(&runs) {
            assert_eq!(t.gates, by_hand(p, &wind, setup.first, true), "{forecast} {sensor} {}", p.objective);
        }
    }
}

#[test]
fn memory_lockstep_sharing_equals_every_run_alone() {
    let rec = slice(&default_record(), 0, 5 * 48);
    let params = Params { samples: 40, ..Params::default() };
    let eval = Evaluation { forecast: ForecastModel::Memory, bootstrap: 0, ..Evaluation::default() };
    let setup = eval.prepare(&rec, &params).unwrap();
    for sensor in [Sensor::Single, Sensor::Multiple] {
        let mut objectives = vec![Objective::ExpectedEnergy, Objective::ProbabilityOfImprovement];
        objectives.extend([0.5, 0.6, 0.7, 0.8, 0.9, 0.99].map(|alpha| Objective::Ucb { alpha }));
        let policies: Vec<Policy> =
            objectives.into_iter().map(|o| setup.policy(sensor, o, PlannerKind::Dp).unwrap()).collect();
        let mut shared = 0usize;
        let many = sim::season(&policies, &setup.test, setup.schedule(), &|| {}, &mut |e| {
            shared += (e.shared_by > 1) as usize;
        })
        .unwrap();
        assert!(shared > 0, "{sensor}: some forecasts are shared");
        for (p, t) in policies.iter().zip(&many) {
            assert_eq!(&setup.simulate_observed(p, &mut |_| {}).unwrap(), t, "{sensor} {}", p.objective);
        }
    }
}

#[test]
fn remote_memory_equals_remote_persistence() {
    let rec = slice(&default_record(), 0, 8 * 48);
    for base in [
        Evaluation { bootstrap: 0, ..Evaluation::default() },
        Evaluation { train_days: Some(3.0), sigma: Some(SigmaMode::Online), bootstrap: 0, ..Evaluation::default() },
    ] {
        let plain = study_of(&rec, &base);
        let memory = study_of(&rec, &Evaluation { forecast: ForecastModel::Memory, ..base.clone() });
        let remote = |r: &StudyReport| {
            let s: Vec<_> =
                r.scenarios.iter().filter(|s| s.sensor == Sensor::Remote).map(|s| (s.alpha, s.metrics)).collect();
            let w: Vec<_> =
                r.ucb_sweep.iter().filter(|p| p.sensor == Sensor::Remote).map(|p| p.mean_power_kw).collect();
            (s, w)
        };
        assert_eq!(remote(&plain), remote(&memory));
        assert_eq!(memory.evaluation.forecast, ForecastModel::Memory);
        // ... while the sensors that do not see every gate use their memory.
        let multiple = |r: &StudyReport| {
            r.ucb_sweep.iter().filter(|p| p.sensor != Sensor::Remote).map(|p| p.mean_power_kw).collect::<Vec<_>>()
        };
        assert_ne!(multiple(&plain), multiple(&memory));
    }
}

/// Brute force of METHOD.md 11.3 for integer Sigma (every `v` an exact
/// integer, so the replacement rule is: the smallest `v`, ties to the first
/// in tie order): each gate's last observation found by scanning every past
/// interval, all candidates listed, the minimum taken.
#[allow(clippy::needless_range_loop)]
fn brute_force(
    sensor: Sensor,
    sigma: Sigma,
    path: &[usize],
    x: &[Vec<f64>],
    s: usize,
    i: usize,
) -> (usize, usize, f64, f64) {
    let t = path.len() - 1;
    let h = sensor.nearest_observed(path[t], i);
    // (tie rank, gate, age, mean, v); tie rank 0 for h'.
    let mut cands = vec![((0, 0, 0, 0), h, 0, x[t][h], sigma.quadratic(i as f64 - h as f64, s as f64))];
    for j in 0..x[0].len() {
        let last = (0..=t).rev().find(|&tp| sensor.observes(path[tp], j));
        if let Some(tj) = last.filter(|&tj| tj < t) {
            let age = t - tj;
            let v = sigma.quadratic(i as f64 - j as f64, (s + age) as f64);
            cands.push(((1, age, j.abs_diff(i), j), j, age, x[tj][j], v));
        }
    }
    let best = cands.iter().min_by(|a, b| a.4.partial_cmp(&b.4).unwrap().then(a.0.cmp(&b.0))).unwrap();
    (best.1, best.2, best.3, best.4)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha, ..ProptestConfig::default() })]
    #[test]
    fn memory_source_matches_brute_force(
        seed in any::<u64>(),
        gates in 2usize..8,
        t in 0usize..14,
        sensor in prop::sample::select(Sensor::ALL.to_vec()),
        (hh, tt, ht) in (0i32..4, 0i32..4, -3i32..4).prop_filter("PSD", |(a, b, c)| c * c <= a * b),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x: Vec<Vec<f64>> = (0..=t).map(|_| (0..gates).map(|_| rng.gen_range(0.0..15.0)).collect()).collect();
        let path: Vec<usize> = (0..=t).map(|_| rng.gen_range(0..gates)).collect();
        let sigma = Sigma { hh: hh as f64, ht: ht as f64, tt: tt as f64 };
        let params = Params { horizon: 3, samples: 5, ..Params::default() };
        let p = Persistence::new(&params, sigma, sensor).with_kind(ForecastKind::Memory);
        let mut memory = Memory::new(gates);
        for (tp, &a) in path.iter().enumerate() {
            memory.observe(tp, sensor, a, &x[tp]);
        }
        let mut readings = vec![f64::NAN; gates];
        sim::mask(sensor, path[t], &x[t], &mut readings);
        let obs = Observation { a_t: path[t], readings: &readings, memory: Some(&memory), sigma: None };
        let table = p.sources(&obs);
        for s in 1..=3 {
            for i in 0..gates {
                let got = p.source(&obs, s, i);
                prop_assert_eq!(table[(s - 1) * gates + i], got);
                let want = brute_force(sensor, sigma, &path, &x, s, i);
                prop_assert_eq!((got.gate, got.age, got.mean, got.variance), want, "s {} i {}", s, i);
                let (mu, sd) = p.moments_observed(&obs, s, i);
                prop_assert_eq!((mu, sd), (want.2, want.3.max(0.0).sqrt()));
            }
        }
        if sensor == Sensor::Remote {
            let plain = Observation { memory: None, ..obs };
            prop_assert_eq!(p.forecast_observed(&obs), p.forecast_observed(&plain));
        }
    }
}

#[test]
fn memory_prefers_an_older_reading_nearer_the_candidate() {
    // Multiple sensors: flown at gate 3 in interval 0, then gate 0 in 1. At
    // epoch 2, gate 3's persistence source is gate 0 (3 gates away, lead s);
    // memory offers gate 3 itself, one interval older.
    let sigma = Sigma { hh: 1.0, ht: 0.0, tt: 1.0 };
    let params = Params { horizon: 1, samples: 5, ..Params::default() };
    let p = Persistence::new(&params, sigma, Sensor::Multiple).with_kind(ForecastKind::Memory);
    let x = [vec![1.0, 2.0, 3.0, 4.0], vec![5.0, 6.0, 7.0, 8.0]];
    let mut m = Memory::new(4);
    m.observe(0, Sensor::Multiple, 3, &x[0]);
    m.observe(1, Sensor::Multiple, 0, &x[1]);
    let readings = [5.0, f64::NAN, f64::NAN, f64::NAN];
    let obs = Observation { a_t: 0, readings: &readings, memory: Some(&m), sigma: None };
    let src = p.source(&obs, 1, 3);
    assert_eq!((src.gate, src.age, src.mean, src.variance), (3, 1, 4.0, 4.0)); // 0 + 2^2 vs 3^2 + 1
                                                                               // gate 1: h' = gate 0 (v = 1 + 1 = 2); gate 1 one interval older: v = 0 + 4: h' stays
    assert_eq!(p.source(&obs, 1, 1).gate, 0);
    // Gate 2: h' = gate 0 (dh 2, dt 1), v = 4 hh + tt; gate 2 itself (dh 0, dt 2), v = 4 tt.
    assert_eq!(p.source(&obs, 1, 2).gate, 2); // 5 against 4
                                              // hh = 0.75 ties them; a candidate smaller by less than 1e-12 does not replace h' either.
    for hh in [0.75, 0.75 + 1e-13] {
        let tied = Observation { sigma: Some(Sigma { hh, ht: 0.0, tt: 1.0 }), ..obs };
        let src = p.source(&tied, 1, 2);
        assert_eq!((src.gate, src.age), (0, 0), "hh {hh}: {src:?}");
    }
    let clear = Observation { sigma: Some(Sigma { hh: 0.75 + 1e-9, ht: 0.0, tt: 1.0 }), ..obs };
    assert_eq!(p.source(&clear, 1, 2).gate, 2);
}

#[test]
fn bootstrap_of_a_constant_collapses_and_a_paired_self_difference_is_zero() {
    // 61 whole days and 31 intervals: the last block takes the remainder
    let b = Bootstrap::new(62 * 48 - 17, 48, 2000, SEED);
    assert_eq!(b.blocks(), 61);
    for c in [0.5, 2.0, 33.25] {
        assert_eq!(interval95(&b.means(&vec![c; b.intervals()])), Some([c, c]));
    }
    let c = 0.1; // not a dyadic fraction: the block sums round
    let [lo, hi] = interval95(&b.means(&vec![c; b.intervals()])).unwrap();
    assert!((lo - c).abs() <= 1e-12 && (hi - c).abs() <= 1e-12, "{lo} {hi}");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let series: Vec<f64> = (0..b.intervals()).map(|_| rng.gen_range(-5.0..40.0)).collect();
    let (x, y) = (b.means(&series), b.means(&series));
    let diff: Vec<f64> = x.iter().zip(&y).map(|(a, b)| a - b).collect();
    assert_eq!(interval95(&diff), Some([0.0, 0.0]));
    let ratio: Vec<f64> = b.ratios(&series, &series).iter().map(|r| r - 1.0).collect();
    assert_eq!(interval95(&ratio), Some([0.0, 0.0]));
    // and a non-degenerate series has a non-degenerate interval containing its mean
    let [lo, hi] = interval95(&x).unwrap();
    let mean = series.iter().sum::<f64>() / series.len() as f64;
    assert!(lo < mean && mean < hi, "{lo} {mean} {hi}");
}

#[test]
fn bootstrap_intervals_cover_the_true_mean_about_95_percent_of_the_time() {
    // 400 seasons of 62 days: AR(1) within each day (phi = 0.95, strongly
    // dependent within the day, independent across days), known mean 30.
    // With n = 400 the binomial standard error of 95 % is 1.1 %; the
    // percentile interval with 62 blocks runs a little narrow (by a factor
    // sqrt(61/62) in width), so coverage is accepted in [0.91, 0.99]. An
    // interval that ignored the days (resampling intervals) would cover
    // about half the time.
    let b = Bootstrap::new(62 * 48, 48, 1000, SEED);
    let mut rng = ChaCha8Rng::seed_from_u64(2014);
    let normal = |rng: &mut ChaCha8Rng| {
        let (u, v): (f64, f64) = (rng.gen_range(1e-12..1.0), rng.gen_range(0.0..1.0));
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    let (mut covered, trials) = (0, 400);
    for _ in 0..trials {
        let mut series = Vec::with_capacity(b.intervals());
        for _ in 0..62 {
            let mut e = normal(&mut rng) * 10.0;
            for _ in 0..48 {
                series.push(30.0 + e);
                e = 0.95 * e + normal(&mut rng) * 10.0 * (1.0f64 - 0.95 * 0.95).sqrt();
            }
        }
        let [lo, hi] = interval95(&b.means(&series)).unwrap();
        covered += (lo <= 30.0 && 30.0 <= hi) as usize;
    }
    let rate = covered as f64 / trials as f64;
    assert!((0.91..=0.99).contains(&rate), "coverage {rate}");
}

/// Every number of a study but the intervals: each scenario's metrics and
/// UCB level, each sweep point, each baseline's metrics and altitude.
fn numbers(r: &study::StudyReport) -> Vec<String> {
    let mut out: Vec<String> =
        r.scenarios.iter().map(|s| format!("{} {} {:?} {:?}", s.sensor, s.objective, s.alpha, s.metrics)).collect();
    out.extend(r.ucb_sweep.iter().map(|p| format!("{} {:?} {:?}", p.sensor, p.alpha, p.mean_power_kw)));
    let b = &r.baselines;
    for x in [&b.omniscient, &b.fixed_best, &b.fixed_worst] {
        out.push(format!("{:?} {:?}", x.metrics, x.altitude_m));
    }
    out
}

#[test]
fn study_reports_intervals_everywhere_and_the_defaults_change_no_number() {
    let rec = slice(&default_record(), 0, 10 * 48);
    let with = study_of(&rec, &Evaluation::default());
    let without = study_of(&rec, &Evaluation { bootstrap: 0, ..Evaluation::default() });
    let legacy = study::run(&study::StudyInput::new(&rec, &Params::default(), &alphas()), &Default::default()).unwrap();
    assert_eq!(numbers(&with), numbers(&without));
    assert_eq!(numbers(&with), numbers(&legacy));
    let json = serde_json::to_value(&with).unwrap();
    let e = &json["evaluation"];
    assert_eq!(e["sigma"], "full");
    assert_eq!(e["forecast"], "persistence");
    assert_eq!(e["train_intervals"], 0);
    assert_eq!(e["test_intervals"], 480);
    assert_eq!(e["bootstrap"]["resamples"], 2000);
    assert_eq!(e["bootstrap"]["seed"], SEED);
    assert_eq!(e["bootstrap"]["block_intervals"], 48);
    for s in json["scenarios"].as_array().unwrap().iter().chain(json["ucb_sweep"].as_array().unwrap()) {
        let ci = s["ci95"].as_array().unwrap();
        let p = s["mean_power_kw"].as_f64().unwrap();
        assert!(ci[0].as_f64().unwrap() <= ci[1].as_f64().unwrap() && ci[0].as_f64().unwrap() < p + 10.0);
    }
    for b in ["omniscient", "fixed_best", "fixed_worst"] {
        assert!(json["baselines"][b]["ci95"].is_array(), "{b}");
    }
    assert!(json["baselines"].get("fixed_trained_best").is_none());
    for f in json["findings"].as_array().unwrap() {
        assert!(f.get("value").is_some() && f.get("ci95").is_some() && f.get("holds").is_some());
    }
    assert!(without.scenarios.iter().all(|s| s.ci95.is_none()));
    // the same blocks for every run: a run's interval does not depend on the others
    let again = study_of(&rec, &Evaluation::default());
    assert_eq!(serde_json::to_value(&again.scenarios).unwrap(), json["scenarios"]);
}

#[test]
fn the_study_does_not_depend_on_its_threads_and_counts_every_epoch() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let rec = slice(&default_record(), 0, 4 * 48);
    let eval = Evaluation { bootstrap: 50, ..Evaluation::default() };
    let run = |threads: usize| {
        let ticks = AtomicUsize::new(0);
        let tick = || {
            ticks.fetch_add(1, Ordering::Relaxed);
        };
        let execution = study::Execution { threads, tick: &tick };
        let r = study::run(
            &study::StudyInput::new(&rec, &Params::default(), &alphas()).with_evaluation(eval.clone()),
            &execution,
        )
        .unwrap();
        (
            serde_json::to_value(&r.scenarios).unwrap(),
            serde_json::to_value(&r.ucb_sweep).unwrap(),
            numbers(&r),
            ticks.into_inner(),
        )
    };
    let one = run(1);
    // One tick per epoch of each of the three sensors' lockstep groups.
    assert_eq!(one.3, 3 * (4 * 48 - 1));
    // More threads than the three sensors help with one another's groups.
    for threads in [2, 3, 8, planner::sim::MAX_THREADS] {
        assert_eq!(run(threads), one, "threads = {threads}");
    }
    for threads in [0, planner::sim::MAX_THREADS + 1] {
        let bad = study::Execution { threads, tick: &|| {} };
        let err = study::run(
            &study::StudyInput::new(&rec, &Params::default(), &alphas()).with_evaluation(eval.clone()),
            &bad,
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains(&format!("`threads` = {threads}")) && err.contains("1 to 16"), "{err}");
    }
}

#[test]
fn a_split_study_reports_the_trained_baselines() {
    let rec = slice(&default_record(), 0, 8 * 48);
    let r = study_of(&rec, &Evaluation { train_days: Some(3.0), ..Evaluation::default() });
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["evaluation"]["sigma"], "train");
    assert_eq!(json["evaluation"]["train_days"], 3.0);
    for b in ["fixed_trained_best", "fixed_trained_worst"] {
        assert!(json["baselines"][b]["altitude_m"].is_number(), "{b}");
        // five test days: too few blocks for an interval (METHOD.md 11.4)
        assert!(json["baselines"][b]["ci95"].is_null(), "{b}");
    }
    assert_eq!(json["evaluation"]["bootstrap"]["blocks"], 5);
    assert_eq!(json["evaluation"]["bootstrap"]["ci95_reason"], "5 day blocks; an interval needs at least 10");
    let omni = r.baselines.omniscient.metrics.mean_power_kw;
    assert!(r.scenarios.iter().all(|s| s.metrics.mean_power_kw <= omni + 1e-12));
    // hindsight is at least as good as the trained choice on the test part
    let trained = r.baselines.fixed_trained_best.as_ref().unwrap().metrics.mean_power_kw;
    assert!(r.baselines.fixed_best.metrics.mean_power_kw >= trained);
}

#[test]
fn single_runs_and_compare_use_the_evaluation() {
    // 12 test days: enough day blocks for intervals (METHOD.md 11.4)
    let rec = slice(&default_record(), 0, 14 * 48);
    let params = Params::default();
    let eval = Evaluation {
        train_days: Some(2.0),
        sigma: Some(SigmaMode::Online),
        forecast: ForecastModel::Memory,
        ..Evaluation::default()
    };
    let subject = Subject::Controller {
        sensor: Sensor::Multiple,
        objective: Objective::ExpectedEnergy,
        planner: PlannerKind::Dp,
    };
    let one = evaluation::run(&rec, &params, &eval, subject).unwrap();
    assert_eq!(one.first, 96);
    assert_eq!(one.trajectory.gates.len(), 14 * 48 - 96);
    assert!(one.ci95.is_some() && one.metrics.ratio.unwrap() <= 1.0 + 1e-12);
    assert_eq!(one.evaluation.bootstrap.ci95_reason, None);
    let report = planner::study::run(
        &planner::study::StudyInput::new(&rec, &params, &[0.5]).with_evaluation(eval.clone()),
        &Default::default(),
    )
    .unwrap();
    let ee =
        report.scenarios.iter().find(|s| s.sensor == Sensor::Multiple && s.objective == "expected_energy").unwrap();
    assert_eq!(ee.metrics, one.metrics);
    assert_eq!(ee.ci95, one.ci95);
    let options = planner::compare::CompareOptions {
        sensors: vec![Sensor::Multiple],
        planners: vec![PlannerKind::Dp],
        ..Default::default()
    };
    let cmp = planner::compare::compare_evaluated(&rec, &params, &options, &eval).unwrap();
    assert_eq!(cmp.rows[0].mean_power_kw, one.metrics.mean_power_kw);
    assert_eq!(cmp.rows[0].ci95, one.ci95);
    assert_eq!(cmp.intervals, 14 * 48 - 96);
    let trained = evaluation::run(&rec, &params, &eval, Subject::FixedTrained(true)).unwrap();
    assert!(trained.altitude_m.is_some());
}

#[test]
fn bad_options_are_refused_naming_the_option_and_its_limit() {
    let rec = slice(&default_record(), 0, 4 * 48);
    let params = Params::default();
    let err = |e: Evaluation| e.prepare(&rec, &params).unwrap_err().to_string();
    let e = err(Evaluation { train_days: Some(0.02), ..Evaluation::default() }); // S = 1
    assert!(e.contains("train_days") && e.contains("2 <= S <= K - 2") && e.contains("S = 1"), "{e}");
    let e = err(Evaluation { train_days: Some(3.99), ..Evaluation::default() }); // S = 192 = K
    assert!(e.contains("train_days") && e.contains("K = 192"), "{e}");
    assert!(err(Evaluation { train_days: Some(f64::NAN), ..Evaluation::default() }).contains("train_days"));
    // a tiny value prints as itself, not as 300 digits
    let e = err(Evaluation { train_days: Some(1e-300), ..Evaluation::default() });
    assert!(e.contains("train_days` = 1e-300 (S = 0 training intervals") && e.len() < 200, "{e}");
    assert!(err(Evaluation { train_days: Some(-1.0), ..Evaluation::default() }).contains("train_days"));
    for mode in [SigmaMode::Train, SigmaMode::Online] {
        let e = err(Evaluation { sigma: Some(mode), ..Evaluation::default() });
        assert!(e.contains("sigma") && e.contains(mode.name()) && e.contains("train_days"), "{e}");
    }
    let e = err(Evaluation { bootstrap: 10_000_000, ..Evaluation::default() });
    assert!(e.contains("bootstrap") && e.contains("1000000"), "{e}");
    let bad = Sigma { hh: 1.0, ht: 2.0, tt: 1.0 };
    assert!(err(Evaluation { sigma_given: Some(bad), ..Evaluation::default() }).contains("sigma_given"));
    let huge = Sigma { hh: f64::MAX, ht: 0.0, tt: 1.0 };
    let e = err(Evaluation { sigma_given: Some(huge), ..Evaluation::default() });
    assert!(e.contains("sigma_given") && e.contains("1.7976931348623157e308") && e.contains("14400"), "{e}");
    let no_split = evaluation::run(&rec, &params, &Evaluation::default(), Subject::FixedTrained(true));
    assert!(no_split.unwrap_err().to_string().contains("train_days"));
    assert!("sometimes".parse::<SigmaMode>().unwrap_err().to_string().contains("full, train or online"));
    assert!("oracle".parse::<ForecastKind>().unwrap_err().to_string().contains("persistence or memory"));
}
