//! Benchmark of the quantile kernels' vectorized `erfc`
//! (`planner/src/vecmath.rs`, at the CPU's widest vector extension) against
//! `libm::erfc`, which it reproduces bit for bit, one value at a time, on
//! values like the kernels': 64 arguments with `|x|` in 1.5..8 of both
//! signs. Divide a time by 64 for the time per value.
//!
//! `cargo bench -p awe-planner --bench vecmath`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use planner::vecmath_bench;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Times `scalar` one value at a time and `in_place` on the whole block.
fn compare(c: &mut Criterion, name: &str, xs: &[f64], scalar: fn(f64) -> f64, in_place: fn(&mut [f64])) {
    let mut g = c.benchmark_group(format!("{name}/{}", xs.len()));
    let mut out = xs.to_vec();
    g.bench_function("scalar", |b| {
        b.iter(|| {
            for (o, &x) in out.iter_mut().zip(black_box(xs)) {
                *o = scalar(x);
            }
            black_box(&out);
        })
    });
    g.bench_function("in_place", |b| {
        b.iter(|| {
            out.copy_from_slice(black_box(xs));
            in_place(&mut out);
            black_box(&out);
        })
    });
    g.finish();
}

fn erfc(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let xs: Vec<f64> = (0..64).map(|_| rng.gen_range(1.5..8.0) * if rng.gen() { 1.0 } else { -1.0 }).collect();
    compare(c, "erfc", &xs, libm::erfc, vecmath_bench::erfc_in_place);
}

criterion_group!(benches, erfc);
criterion_main!(benches);
