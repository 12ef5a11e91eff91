//! Per-epoch cost of each horizon planner, at the default 50 m gates and at
//! 5 m gates (the record interpolated in height), with the forecast building
//! (samples, statistics and stage rewards) timed apart from the solve, since
//! every planner pays for the former.
//!
//! `cargo bench -p awe-planner --bench planners`

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use planner::forecast::{Forecast, Persistence, Sigma};
use planner::objective::{Evaluator, StageRewards};
use planner::plant::power;
use planner::record::default_record;
use planner::scale::{interpolate_heights, sample_epochs};
use planner::sim::mask;
use planner::solve::{solve, PlannerKind, Problem};
use planner::{Grid, Objective, Params, Record, Sensor};
use std::hint::black_box;

/// Epochs sampled over the season; each bench iteration solves one of them.
const EPOCHS: usize = 24;

struct Case {
    label: &'static str,
    params: Params,
    grid: Grid,
    /// `(a_t, readings, p_ref)` per sampled epoch.
    epochs: Vec<(usize, Vec<f64>, f64)>,
    persistence: Persistence,
}

fn case(label: &'static str, record: &Record, spacing_m: Option<f64>) -> Case {
    let params = Params::default();
    let record = match spacing_m {
        Some(dh) => interpolate_heights(record, params.h_min, params.h_max, dh),
        None => record.clone(),
    };
    let grid = Grid::new(&record.heights_m, &params).unwrap();
    let wind = record.operating(&grid);
    let sigma = Sigma::estimate(&wind);
    let persistence = Persistence::new(&params, sigma, Sensor::Remote);
    let epochs = sample_epochs(&grid, &wind, EPOCHS)
        .into_iter()
        .map(|(k, a_t)| {
            let mut readings = vec![f64::NAN; grid.len()];
            mask(Sensor::Remote, a_t, wind.row(k - 1), &mut readings);
            let p_ref = power(&params, 0.0, wind.at(k - 1, a_t), grid.heights_m()[a_t]);
            (a_t, readings, p_ref)
        })
        .collect();
    Case { label, params, grid, epochs, persistence }
}

fn benches(c: &mut Criterion) {
    let record = default_record();
    let cases = [case("default", &record, None), case("5m", &record, Some(5.0))];
    for case in &cases {
        let mut group = c.benchmark_group(format!("epoch/{}", case.label));
        group.sample_size(if case.label == "default" { 60 } else { 10 });
        let mut at = 0;
        group.bench_function("forecast+rewards", |b| {
            b.iter(|| {
                let (a_t, readings, p_ref) = &case.epochs[at % EPOCHS];
                at += 1;
                let f = case.persistence.forecast(*a_t, readings);
                let ev = Evaluator::new(&case.params, &case.grid, &f);
                black_box(ev.rewards(&Objective::ExpectedEnergy, *p_ref, *a_t))
            })
        });
        let prepared: Vec<(usize, Forecast, f64)> =
            case.epochs.iter().map(|(a, r, p)| (*a, case.persistence.forecast(*a, r), *p)).collect();
        let evs: Vec<Evaluator<'_>> =
            prepared.iter().map(|(_, f, _)| Evaluator::new(&case.params, &case.grid, f)).collect();
        let rewards: Vec<StageRewards> =
            evs.iter().zip(&prepared).map(|(ev, (a, _, p))| ev.rewards(&Objective::ExpectedEnergy, *p, *a)).collect();
        for kind in PlannerKind::ALL {
            let mut at = 0;
            group.bench_function(BenchmarkId::new("solve", kind.name()), |b| {
                b.iter(|| {
                    let i = at % EPOCHS;
                    at += 1;
                    let problem = Problem {
                        grid: &case.grid,
                        rewards: &rewards[i],
                        evaluator: &evs[i],
                        start: prepared[i].0,
                        objective: Objective::ExpectedEnergy,
                    };
                    black_box(solve(kind, &problem).unwrap())
                })
            });
        }
        group.finish();
    }
}

criterion_group!(planners, benches);
criterion_main!(planners);
