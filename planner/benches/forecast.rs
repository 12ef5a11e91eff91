//! Benchmarks of the statistical forecasts (METHOD.md 13) on the embedded
//! default record: the GP-KF filter's interval (a profiler's 18 scalar
//! updates, the tether's up to the flown gate, the hub's one), its moments
//! for every lead and gate, a whole GP-KF forecast drawn with no sample
//! shared (the quantiles a filter's own means cost), the shear forecast's
//! moments, and the two fits (shear; the GP-KF's 768-point grid search).
//!
//! `cargo bench -p awe-planner --bench forecast`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use planner::forecast::gpkf::{fit_gpkf, GpGrid, Gpkf};
use planner::forecast::shear::{fit_shear, Shear};
use planner::forecast::{Model, SampleCache};
use planner::record::{default_record, Wind};
use planner::{Grid, Params, Sensor};

fn setup() -> (Params, Vec<f64>, Wind) {
    let params = Params::default();
    let rec = default_record();
    let grid = Grid::new(&rec.heights_m, &params).unwrap();
    let wind = rec.operating(&grid);
    (params, grid.heights_m().to_vec(), wind)
}

fn filter(c: &mut Criterion) {
    let (params, heights, wind) = setup();
    let fit = fit_gpkf(&wind, &heights, &GpGrid::default()).unwrap().fit;
    let mut g = c.benchmark_group("gpkf");
    for (sensor, a_t) in [(Sensor::Remote, 8), (Sensor::Multiple, 8), (Sensor::Single, 8)] {
        let gpkf = Gpkf::new(&params, &heights, fit.clone(), sensor).unwrap();
        let mut state = gpkf.filter();
        for k in 0..100 {
            gpkf.observe(&mut state, a_t, wind.row(k));
        }
        let row = wind.row(1000).to_vec();
        g.bench_function(format!("observe/{sensor}"), |b| b.iter(|| gpkf.observe(&mut state, a_t, black_box(&row))));
    }
    let gpkf = Gpkf::new(&params, &heights, fit, Sensor::Multiple).unwrap();
    let mut state = gpkf.filter();
    for k in 0..100 {
        gpkf.observe(&mut state, 8, wind.row(k));
    }
    let mut sources = Vec::new();
    g.bench_function("sources", |b| {
        b.iter(|| gpkf.sources_into(black_box(&state), 8, &[], None, &mut sources));
    });
    gpkf.sources_into(&state, 8, &[], None, &mut sources);
    let mut cache = SampleCache::default();
    g.bench_function("forecast_unshared", |b| {
        b.iter(|| {
            cache.clear();
            gpkf.forecast_from(black_box(&sources), &mut cache)
        })
    });
    g.finish();

    let shear_fit = fit_shear(&wind, &heights).unwrap().fit;
    let shear = Shear::new(&params, &heights, shear_fit, Sensor::Single).unwrap();
    let row = wind.row(1000).to_vec();
    c.bench_function("shear/sources", |b| b.iter(|| shear.sources_into(&(), 8, black_box(&row), None, &mut sources)));
}

fn fits(c: &mut Criterion) {
    let (_, heights, wind) = setup();
    let mut g = c.benchmark_group("fit");
    g.sample_size(10);
    g.bench_function("shear/default_record", |b| b.iter(|| fit_shear(black_box(&wind), &heights).unwrap()));
    g.bench_function("gpkf/default_record", |b| {
        b.iter(|| fit_gpkf(black_box(&wind), &heights, &GpGrid::default()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, filter, fits);
criterion_main!(benches);
