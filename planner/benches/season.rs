//! Benchmarks of the planner's hot paths on the embedded default record: one
//! planning epoch per objective (forecast, rewards, DP) and one season run.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use planner::forecast::Sigma;
use planner::record::default_record;
use planner::sim::{simulate, Policy};
use planner::solve::PlannerKind;
use planner::{Grid, Objective, Params, Sensor};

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

fn season(c: &mut Criterion) {
    let (params, grid, wind, sigma) = setup();
    let mut g = c.benchmark_group("season");
    g.sample_size(10);
    for (name, objective) in OBJECTIVES {
        let p = Policy::new(params.clone(), grid.clone(), sigma, Sensor::Multiple, objective, PlannerKind::Dp).unwrap();
        g.bench_function(name, |b| b.iter(|| simulate(&p, black_box(&wind)).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, epoch, season);
criterion_main!(benches);
