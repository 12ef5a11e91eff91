//! Benchmarks of the planner's hot paths on the embedded default record, per
//! stage: the forecast (remote and multiple sensors; one cell's quantiles;
//! the remote forecast from a sample cache that holds it), the objectives' stage
//! rewards (expected energy, and the 50 UCB ranks of the study's sweep from
//! one shared evaluator, as reward tables and as the unobserved sweep's
//! planes with a DP per rank), the DP solve, one planning epoch per objective
//! (alone, and within a season as the FMU plans it, with what it kept of the
//! earlier epochs), one season run; one sensor's 52 lockstep runs of the
//! study, and the whole default study.
//!
//! `cargo bench -p awe-planner --bench season`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use planner::evaluation::Evaluation;
use planner::forecast::{Observation, Persistence, SampleCache, Sigma};
use planner::objective::{ucb_rank, Evaluator};
use planner::plant::power;
use planner::record::default_record;
use planner::sim::{mask, simulate, PlanCache, Policy};
use planner::solve::planes::UcbPlans;
use planner::solve::{dp, PlannerKind};
use planner::truncnorm::{midpoints, TruncNormal};
use planner::{study, Grid, Objective, Params, Sensor};

fn setup() -> (Params, Grid, planner::record::Wind, Sigma) {
    let params = Params::default();
    let rec = default_record();
    let grid = Grid::new(&rec.heights_m, &params).unwrap();
    let wind = rec.operating(&grid);
    let sigma = Sigma::estimate(&wind);
    (params, grid, wind, sigma)
}

const OBJECTIVES: [(&str, Objective); 3] = [
    ("expected_energy", Objective::ExpectedEnergy),
    ("ucb_0.6", Objective::Ucb { alpha: 0.6 }),
    ("probability_of_improvement", Objective::ProbabilityOfImprovement),
];

fn stages(c: &mut Criterion) {
    let (params, grid, wind, sigma) = setup();
    let mut g = c.benchmark_group("stage");
    let (a_t, row) = (8, wind.row(1000).to_vec());
    let p_ref = power(&params, 0.0, row[a_t], grid.heights_m()[a_t]);
    for sensor in [Sensor::Remote, Sensor::Multiple] {
        let persistence = Persistence::new(&params, sigma, sensor);
        let mut readings = vec![f64::NAN; grid.len()];
        mask(sensor, a_t, &row, &mut readings);
        g.bench_function(format!("forecast/{sensor}"), |b| {
            b.iter(|| persistence.forecast(black_box(a_t), black_box(&readings)))
        });
    }
    // One cell's midpoint quantiles: a lightly truncated normal, and one
    // whose mean lies near v_cap (mirrored, heavily truncated).
    let probs = midpoints(params.samples);
    let mut out = vec![0.0; probs.len()];
    for (name, mu, sd) in [("body", 8.0, 1.5), ("near_v_cap", 16.0, 2.5)] {
        let d = TruncNormal { mu, sigma: sd, lo: 0.0, hi: params.v_cap };
        g.bench_function(format!("quantiles/{name}"), |b| b.iter(|| black_box(&d).quantiles_into(&probs, &mut out)));
    }
    // The remote sensor's forecast from a sample cache that holds every
    // cell: what a season's epoch pays for cells it has drawn before.
    let remote = Persistence::new(&params, sigma, Sensor::Remote);
    let sources = remote.sources(&Observation::last(a_t, &row));
    let mut cache = SampleCache::default();
    drop(remote.forecast_from(&sources, &mut cache));
    g.bench_function("forecast_cached/remote", |b| b.iter(|| remote.forecast_from(black_box(&sources), &mut cache)));
    let persistence = Persistence::new(&params, sigma, Sensor::Multiple);
    let mut readings = vec![f64::NAN; grid.len()];
    mask(Sensor::Multiple, a_t, &row, &mut readings);
    let f = persistence.forecast(a_t, &readings);
    g.bench_function("rewards/expected_energy", |b| {
        b.iter(|| Evaluator::new(&params, &grid, &f).rewards(&Objective::ExpectedEnergy, p_ref, black_box(a_t)))
    });
    let alphas = study::default_alphas();
    g.bench_function("rewards/ucb_sweep_50_shared", |b| {
        b.iter(|| {
            let ev = Evaluator::new(&params, &grid, &f).shared();
            for &alpha in &alphas {
                black_box(ev.rewards(&Objective::Ucb { alpha }, p_ref, a_t));
            }
        })
    });
    // The unobserved sweep's runs at one gate: one set of planes for their
    // ranks, then a DP per rank (the study's path without an observer).
    let ranks: Vec<usize> = alphas.iter().map(|&a| ucb_rank(a, params.samples)).collect();
    // And one rank in the lightest wind of the record, where power's
    // first, falling run holds many samples.
    let light = (0..wind.intervals())
        .min_by(|&x, &y| wind.row(x).iter().sum::<f64>().total_cmp(&wind.row(y).iter().sum::<f64>()))
        .expect("a record has intervals");
    let mut readings = vec![f64::NAN; grid.len()];
    mask(Sensor::Multiple, a_t, wind.row(light), &mut readings);
    let f_light = persistence.forecast(a_t, &readings);
    for (name, ranks, f) in [
        ("50_ranks", &ranks[..], &f),
        ("3_ranks", &ranks[10..13], &f),
        ("1_rank", &ranks[25..26], &f),
        ("1_rank_light_wind", &ranks[25..26], &f_light),
    ] {
        let mut planes = UcbPlans::default();
        g.bench_function(format!("ucb_planes/{name}"), |b| {
            b.iter(|| {
                let ev = Evaluator::new(&params, &grid, f);
                planes.fill(&ev, black_box(ranks), &[a_t]);
                for &rank in ranks {
                    black_box(planes.plan(&grid, params.horizon, rank, a_t));
                }
            })
        });
    }
    let rewards = Evaluator::new(&params, &grid, &f).rewards(&Objective::ExpectedEnergy, p_ref, a_t);
    g.bench_function("dp_solve", |b| b.iter(|| dp::solve(&grid, black_box(&rewards), a_t)));
    g.finish();
}

fn study_sensor(c: &mut Criterion) {
    let params = Params::default();
    let rec = default_record();
    let setup = Evaluation { bootstrap: 0, ..Evaluation::default() }.prepare(&rec, &params).unwrap();
    let mut g = c.benchmark_group("study_sensor");
    g.sample_size(10);
    for sensor in Sensor::ALL {
        let mut objectives = vec![Objective::ExpectedEnergy, Objective::ProbabilityOfImprovement];
        objectives.extend(study::default_alphas().into_iter().map(|alpha| Objective::Ucb { alpha }));
        let policies: Vec<Policy> =
            objectives.into_iter().map(|o| setup.policy(sensor, o, PlannerKind::Dp).unwrap()).collect();
        g.bench_function(format!("{sensor}_52_runs"), |b| {
            b.iter(|| setup.simulate_tallied(black_box(&policies), &|| {}, 0).unwrap())
        });
    }
    g.finish();
}

fn epoch(c: &mut Criterion) {
    let (params, grid, wind, sigma) = setup();
    let mut g = c.benchmark_group("epoch");
    for (name, objective) in OBJECTIVES {
        let p = Policy::new(params.clone(), grid.clone(), sigma, Sensor::Multiple, objective, PlannerKind::Dp).unwrap();
        let row = wind.row(1000).to_vec();
        g.bench_function(name, |b| b.iter(|| p.decide(black_box(8), black_box(&row)).unwrap()));
    }
    g.finish();
}

/// One epoch as a controller that plans epoch after epoch (the FMU's)
/// plans it: with the samples and means it kept ([`PlanCache`]), at the
/// next interval of the default record each time, flying its own decisions,
/// so that the cache sees the record's recurrence and no more.
fn epoch_in_season(c: &mut Criterion) {
    let (params, grid, wind, sigma) = setup();
    let mut g = c.benchmark_group("epoch_in_season");
    for (sensor, (name, objective)) in
        [(Sensor::Multiple, OBJECTIVES[0]), (Sensor::Remote, OBJECTIVES[0]), (Sensor::Multiple, OBJECTIVES[1])]
    {
        let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
        let mut cache = PlanCache::new(1 << 17);
        let (mut k, mut a_t) = (1, grid.start());
        let mut readings = vec![f64::NAN; grid.len()];
        g.bench_function(format!("{sensor}/{name}"), |b| {
            b.iter(|| {
                mask(sensor, a_t, wind.row(k - 1), &mut readings);
                a_t = p.epoch_cached(a_t, black_box(&readings), &mut cache).unwrap().solution.first();
                k = if k + 1 < wind.intervals() { k + 1 } else { 1 };
            })
        });
    }
    g.finish();
}

fn season(c: &mut Criterion) {
    let (params, grid, wind, sigma) = setup();
    let mut g = c.benchmark_group("season");
    g.sample_size(10);
    for (name, objective) in OBJECTIVES {
        let p = Policy::new(params.clone(), grid.clone(), sigma, Sensor::Multiple, objective, PlannerKind::Dp).unwrap();
        g.bench_function(name, |b| b.iter(|| simulate(&p, black_box(&wind)).unwrap()));
    }
    // `awe run --sensor remote --objective expected_energy`'s season.
    let p =
        Policy::new(params.clone(), grid.clone(), sigma, Sensor::Remote, Objective::ExpectedEnergy, PlannerKind::Dp)
            .unwrap();
    g.bench_function("remote_expected_energy", |b| b.iter(|| simulate(&p, black_box(&wind)).unwrap()));
    g.finish();
}

/// The whole default study (`awe study`: 156 runs, the baselines and the
/// bootstrap of 2000 resamples) on both cores and on one thread.
fn whole_study(c: &mut Criterion) {
    let params = Params::default();
    let rec = default_record();
    let alphas = study::default_alphas();
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    for threads in [3, 1] {
        let execution = study::Execution { threads, tick: &|| {} };
        g.bench_function(format!("default_threads_{threads}"), |b| {
            b.iter(|| study::run(&study::StudyInput::new(&rec, &params, &alphas), &execution).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, stages, epoch, epoch_in_season, season, study_sensor, whole_study);
criterion_main!(benches);
