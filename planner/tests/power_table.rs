//! The power surface as a table (METHOD.md section 12) against the paper's
//! model (section 2): a table sampled from `k1 min(v_r, v)^3` gives every
//! scenario's and baseline's mean power of a season to the interpolation
//! error bound, and a bilinear surface is reproduced at arbitrary points.

use planner::config::limits::MAX_TABLE_SPEEDS;
use planner::plant::{power, power_parts};
use planner::power::{PowerModel, PowerTable};
use planner::record::default_record;
use planner::{study, Params};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};
use std::sync::Arc;

/// Speed step of the sampled paper table (m/s): `v_r = 12` is the 241st
/// row, and one more row at 40 m/s holds the rated power beyond it.
const STEP: f64 = 0.05;

/// `P_gen(v) = k1 min(v_r, v)^3` sampled at 0, 0.05, ..., 12 m/s and 40 m/s,
/// one height column (METHOD.md 12 samples every 0.01 m/s to 40 m/s,
/// 4001 rows, beyond `limits::MAX_TABLE_SPEEDS`; this table keeps the
/// limit and puts `v_r` on a row, so the flat part above it is exact).
fn sampled_paper_table(p: &Params) -> PowerTable {
    let rows = (p.v_r / STEP).round() as usize;
    let mut speeds: Vec<f64> = (0..=rows).map(|i| i as f64 * STEP).collect();
    speeds.push(40.0);
    assert!(speeds.len() <= MAX_TABLE_SPEEDS);
    assert_eq!(speeds[rows], p.v_r, "v_r is a row");
    let values = speeds.iter().map(|&v| p.k1 * v.min(p.v_r).powi(3)).collect();
    PowerTable::from_arrays("sampled paper", speeds, vec![500.0], values).unwrap()
}

/// The error bound of linear interpolation between rows `STEP` apart:
/// `STEP^2 / 8 * max |f''|` with `f'' = 6 k1 v` on `[0, v_r]` (kW);
/// 1.3e-3 kW at the defaults. Above `v_r` the table is exact.
fn interpolation_bound(p: &Params) -> f64 {
    STEP * STEP / 8.0 * 6.0 * p.k1 * p.v_r
}

fn with_table(p: &Params, t: PowerTable) -> Params {
    Params { power: PowerModel::Table(Arc::new(t)), ..p.clone() }
}

#[test]
fn sampled_paper_table_is_within_the_bound_pointwise() {
    let paper = Params::default();
    let table = with_table(&paper, sampled_paper_table(&paper));
    let bound = interpolation_bound(&paper);
    let mut worst = 0.0f64;
    for i in 0..=60_000 {
        let v = i as f64 * 1e-3;
        for u in [0.0, 0.3] {
            let (a, b) = (power(&paper, u, v, 300.0), power(&table, u, v, 300.0));
            worst = worst.max((a - b).abs());
            assert!((a - b).abs() <= bound, "v = {v}: paper {a}, table {b}");
        }
        // The costs are the same formula under both models.
        let (a, b) = (power_parts(&paper, 0.2, v, 0.0), power_parts(&table, 0.2, v, 0.0));
        assert_eq!((a.p2, a.p3), (b.p2, b.p3));
    }
    // The bound is not vacuous: the error between rows comes close to it.
    assert!(worst > 0.5 * bound, "worst {worst}, bound {bound}");
}

/// Every EE and UCB scenario's and every baseline's mean net power over the first 30 days of
/// the default season with the sampled table equals the paper model's to
/// the interpolation bound: each interval's power differs by at most the
/// bound, so a mean does too, provided the planners decide the same (the
/// moves are checked equal too). Single points of the UCB sweep may decide
/// differently at a near tie (over the whole season, ucb 0.71 of the single
/// sensor does, by 0.004 kW), so the sweep is not compared.
#[test]
fn sampled_paper_table_reproduces_the_study() {
    let mut rec = default_record();
    let k = 30 * 48;
    rec.speeds.truncate(k * rec.gates());
    rec.times_s.truncate(k);
    let paper = Params::default();
    let table = with_table(&paper, sampled_paper_table(&paper));
    let alphas = study::parse_alphas("0.50:0.99:0.07").unwrap();
    let run = |p: &Params| study::run(&study::StudyInput::new(&rec, p, &alphas), &Default::default()).unwrap();
    let (a, b) = (run(&paper), run(&table));
    let bound = interpolation_bound(&paper);
    let close = |x: f64, y: f64, what: &str| assert!((x - y).abs() <= bound, "{what}: paper {x}, table {y}");
    assert_eq!(a.scenarios.len(), 9);
    for (x, y) in a.scenarios.iter().zip(&b.scenarios) {
        let what = format!("{}/{}", x.sensor, x.objective);
        if x.objective == "probability_of_improvement" {
            // PI counts the samples whose power beats p_ref: a step function
            // of power, so an error within the bound moves a sample across
            // p_ref at a near tie and the runs part (the multiple sensor's
            // does here). They stay within 0.1 % of each other.
            let (p, t) = (x.metrics.mean_power_kw, y.metrics.mean_power_kw);
            assert!((p - t).abs() <= 1e-3 * p.abs(), "{what}: paper {p}, table {t}");
            continue;
        }
        close(x.metrics.mean_power_kw, y.metrics.mean_power_kw, &what);
        close(x.metrics.p1_kw, y.metrics.p1_kw, &what);
        assert_eq!((x.alpha, x.metrics.moves, x.metrics.p2_kw), (y.alpha, y.metrics.moves, y.metrics.p2_kw), "{what}");
    }
    let (x, y) = (&a.baselines, &b.baselines);
    close(x.omniscient.metrics.mean_power_kw, y.omniscient.metrics.mean_power_kw, "omniscient");
    close(x.fixed_best.metrics.mean_power_kw, y.fixed_best.metrics.mean_power_kw, "fixed best");
    close(x.fixed_worst.metrics.mean_power_kw, y.fixed_worst.metrics.mean_power_kw, "fixed worst");
    assert_eq!(x.fixed_best.altitude_m, y.fixed_best.altitude_m);
    assert_eq!(serde_json::to_value(&a.power).unwrap(), serde_json::json!({"model": "paper"}));
    let info = serde_json::to_value(&b.power).unwrap();
    assert_eq!(info["model"], "table");
    assert_eq!(info["heights"], serde_json::json!([500.0]));
    assert_eq!(info["sha256"].as_str().unwrap().len(), 64);
}

proptest! {
    #![proptest_config(Config { cases: 256, rng_algorithm: RngAlgorithm::ChaCha, rng_seed: RngSeed::Fixed(12), ..Config::default() })]
    /// Bilinear interpolation is exact for `a + b v + c h + d v h`, so a
    /// table sampled from it gives it back at any point inside the grid, to
    /// rounding: a few ulps of the largest term (1e-9 relative of 1e4 kW
    /// is far above the ~1e-12 rounding of a handful of operations, and far
    /// below any interpolation error a wrong order or weight would make).
    /// Outside, the end row and column: the surface at the clamped point.
    #[test]
    fn a_bilinear_surface_is_reproduced(
        (a, b, c, d) in (-50.0f64..50.0, -10.0f64..10.0, -0.05f64..0.05, -0.01f64..0.01),
        rows in 2usize..40, cols in 1usize..8,
        dv in 0.1f64..2.0, dh in 10.0f64..300.0, h0 in 0.0f64..500.0,
        (fv, fh) in (-0.2f64..1.2, -0.2f64..1.2),
    ) {
        let f = |v: f64, h: f64| a + b * v + c * h + d * v * h;
        let speeds: Vec<f64> = (0..rows).map(|i| i as f64 * dv).collect();
        let heights: Vec<f64> = (0..cols).map(|j| h0 + j as f64 * dh).collect();
        let values = speeds.iter().flat_map(|&v| heights.iter().map(move |&h| f(v, h))).collect();
        let t = PowerTable::from_arrays("bilinear", speeds.clone(), heights.clone(), values).unwrap();
        let (v_end, h_end) = (speeds[rows - 1], heights[cols - 1]);
        let v = fv * v_end;
        let h = h0 + fh * (h_end - h0).max(dh);
        // One column: no height dependence, the column's own height.
        let (vc, hc) = (v.clamp(0.0, v_end), if cols == 1 { h0 } else { h.clamp(h0, h_end) });
        let want = f(vc, hc);
        let got = t.p_gen(v, h);
        let scale = a.abs() + b.abs() * v_end + c.abs() * h_end + d.abs() * v_end * h_end;
        prop_assert!((got - want).abs() <= 1e-9 * scale.max(1.0), "({v}, {h}): {got} vs {want}");
    }
}
