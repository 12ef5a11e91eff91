//! Cross-checks of the statistical forecasts (METHOD.md 13) by independent
//! paths: the GP-KF filter against the direct GP posterior computed from the
//! full space-time covariance (`nalgebra`'s Cholesky), shear with a profiler
//! against persistence bit for bit, the grid search on fields drawn from
//! known hyperparameters, the one interface against each model used
//! directly, and invariants of every model's moments.

use nalgebra::{DMatrix, DVector};
use planner::forecast::gpkf::{fit_gpkf, GpFit, GpGrid, Gpkf, Kernel};
use planner::forecast::shear::{fit_shear, shear_sums, Shear, ShearFit};
use planner::forecast::{
    fit, FitError, Fitted, ForecastKind, ForecastModel, Forecaster, Memory, Model, Observation, Persistence,
    SampleCache, Sigma, SigmaSums,
};
use planner::record::{default_record, Wind};
use planner::{Grid, Params, Sensor};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The default record's operating gates and wind.
fn default_wind() -> (Vec<f64>, Wind) {
    let rec = default_record();
    let grid = Grid::new(&rec.heights_m, &Params::default()).unwrap();
    (grid.heights_m().to_vec(), rec.operating(&grid))
}

/// A standard normal by Box-Muller.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let (u, v): (f64, f64) = (rng.gen_range(f64::EPSILON..1.0), rng.gen());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// `C` of a fit on `heights`, by the kernel's formula.
fn covariance(fit: &GpFit, heights: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(heights.len(), heights.len(), |a, b| {
        let d = heights[a] - heights[b];
        let x = match fit.gp_kernel {
            Kernel::Exponential => d.abs() / fit.gp_length_height,
            Kernel::SquaredExponential => d * d / (2.0 * fit.gp_length_height * fit.gp_length_height),
        };
        fit.gp_variance * (-x).exp()
    })
}

/// The direct GP posterior of the stationary space-time field with
/// `Cov(f_t[a], f_u[b]) = rho^|t - u| C_ab`, given observations `(t, gate,
/// y)` with noise `r`: the mean and covariance of `f_now` over every gate,
/// and the predictive mean and variance of a measurement `s` intervals on.
struct Direct {
    mean: DVector<f64>,
    cov: DMatrix<f64>,
    /// Per lead `s = 1..`: the predictive mean and variance per gate.
    leads: Vec<(DVector<f64>, DVector<f64>)>,
}

fn direct(fit: &GpFit, heights: &[f64], obs: &[(usize, usize, f64)], now: usize, leads: usize) -> Direct {
    let n = heights.len();
    let c = covariance(fit, heights);
    let rho = (-1.0 / fit.gp_length_time).exp();
    let cov = |t: usize, a: usize, u: usize, b: usize| rho.powi(t.abs_diff(u) as i32) * c[(a, b)];
    let o = obs.len();
    let k_oo = DMatrix::from_fn(o, o, |p, q| {
        cov(obs[p].0, obs[p].1, obs[q].0, obs[q].1) + if p == q { fit.gp_noise } else { 0.0 }
    });
    let y = DVector::from_fn(o, |p, _| obs[p].2);
    let chol = k_oo.cholesky().expect("K_oo is positive definite");
    let alpha = chol.solve(&y);
    let at = |t: usize| {
        let k_fo = DMatrix::from_fn(n, o, |a, q| cov(t, a, obs[q].0, obs[q].1));
        let mean = &k_fo * &alpha;
        let cov_post = &c - &k_fo * chol.solve(&k_fo.transpose());
        (mean, cov_post)
    };
    let (mean, cov_now) = at(now);
    let leads = (1..=leads)
        .map(|s| {
            let (m, p) = at(now + s);
            let clim = DVector::from_vec(fit.climatology.clone());
            (clim + m, DVector::from_fn(n, |a, _| p[(a, a)] + fit.gp_noise))
        })
        .collect();
    Direct { mean, cov: cov_now, leads }
}

#[test]
fn gpkf_filter_equals_the_direct_gp_posterior() {
    let heights = [150.0, 200.0, 250.0, 300.0, 350.0];
    let params = Params { horizon: 3, ..Params::default() };
    let fits = [
        GpFit {
            climatology: vec![6.0, 6.5, 7.0, 7.4, 7.9],
            gp_variance: 2.0,
            gp_kernel: Kernel::Exponential,
            gp_length_height: 100.0,
            gp_length_time: 3.0,
            gp_noise: 0.09,
        },
        GpFit {
            climatology: vec![5.0, 5.2, 5.8, 6.1, 6.0],
            gp_variance: 3.5,
            gp_kernel: Kernel::SquaredExponential,
            gp_length_height: 80.0,
            gp_length_time: 1.5,
            gp_noise: 0.25,
        },
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let path = [2usize, 4, 0, 3, 1];
    for fit in &fits {
        for sensor in Sensor::ALL {
            let g = Gpkf::new(&params, &heights, fit.clone(), sensor).unwrap();
            let mut filter = g.filter();
            let mut obs = Vec::new();
            for (t, &a_t) in path.iter().enumerate() {
                let mut row: Vec<f64> = (0..5).map(|i| fit.climatology[i] + 1.5 * normal(&mut rng)).collect();
                if t == 3 {
                    row[0] = f64::NAN; // skipped by the filter, absent from the direct posterior
                }
                g.observe(&mut filter, a_t, &row);
                for (j, &x) in row.iter().enumerate() {
                    if sensor.observes(a_t, j) && x.is_finite() {
                        obs.push((t, j, x - fit.climatology[j]));
                    }
                }
                let d = direct(fit, &heights, &obs, t, params.horizon);
                // Both are exact in exact arithmetic; in floating point
                // they differ by the rounding of a few dozen operations on
                // values of order 10: far below 1e-10.
                for a in 0..5 {
                    assert!((filter.mean()[a] - d.mean[a]).abs() < 1e-10, "{sensor} t={t} m[{a}]");
                    for b in 0..5 {
                        let p = filter.covariance()[a * 5 + b];
                        assert!(
                            (p - d.cov[(a, b)]).abs() < 1e-10,
                            "{sensor} t={t} P[{a},{b}]: {p} vs {}",
                            d.cov[(a, b)]
                        );
                    }
                }
                for (s, (mu, var)) in d.leads.iter().enumerate() {
                    for i in 0..5 {
                        let (m, v) = g.moments(&filter, s + 1, i);
                        assert!((m - mu[i]).abs() < 1e-10, "{sensor} t={t} s={} mu[{i}]", s + 1);
                        assert!((v - var[i]).abs() < 1e-10, "{sensor} t={t} s={} var[{i}]", s + 1);
                    }
                }
            }
        }
    }
}

#[test]
fn shear_with_a_profiler_is_persistence_bit_for_bit() {
    let (heights, wind) = default_wind();
    let params = Params::default();
    let report = fit_shear(&wind, &heights).unwrap();
    assert!(report.pairs > 0 && report.fit.shear_exponent.abs() > 0.01, "a real shear: {report:?}");
    let shear = Shear::new(&params, &heights, report.fit, Sensor::Remote).unwrap();
    let persistence = Persistence::new(&params, Sigma::estimate(&wind), Sensor::Remote);
    // Sigma_b's D_t moment is section 4's, bit for bit, so are the online ones.
    assert_eq!(report.fit.sigma_tt.to_bits(), Sigma::estimate(&wind).tt.to_bits());
    let (sb, s4) = (shear_sums(&wind, &heights, report.fit.shear_exponent), SigmaSums::new(&wind));
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let (mut cache_a, mut cache_b) = (SampleCache::default(), SampleCache::default());
    for k in 1..wind.intervals() {
        let row = wind.row(k - 1);
        let online = k % 2 == 0;
        let (sig_b, sig_4) = if online { (Some(sb.at_epoch(k)), Some(s4.at_epoch(k))) } else { (None, None) };
        shear.sources_into(&(), 0, row, sig_b, &mut a);
        persistence.sources_into(&None, 0, row, sig_4, &mut b);
        let bits = |v: &[planner::forecast::Source]| {
            v.iter().map(|s| (s.gate, s.mean.to_bits(), s.variance.to_bits())).collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b), "epoch {k}");
        if k % 97 == 0 {
            cache_a.clear();
            cache_b.clear();
            assert_eq!(shear.forecast_from(&a, &mut cache_a), persistence.forecast_from(&b, &mut cache_b));
        }
    }
    // With the single sensor the means differ wherever the gate differs from the one flown.
    let single = Shear::new(&params, &heights, report.fit, Sensor::Single).unwrap();
    single.sources_into(&(), 5, wind.row(10), None, &mut a);
    assert_eq!(a[5].mean, wind.at(10, 5));
    assert_ne!(a[6].mean, wind.at(10, 5));
}

/// A field drawn from the GP-KF's own model: `f_0 ~ N(0, C)`, `f_{k+1} =
/// rho f_k + sqrt(1 - rho^2) L z`, `X = M + f + sqrt(r) e`.
fn synthetic(fit: &GpFit, heights: &[f64], intervals: usize, seed: u64) -> Wind {
    let n = heights.len();
    let l = covariance(fit, heights).cholesky().expect("C positive definite").l();
    let rho = (-1.0 / fit.gp_length_time).exp();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let draw = |rng: &mut ChaCha8Rng| &l * DVector::from_fn(n, |_, _| normal(rng));
    let mut f = draw(&mut rng);
    let mut x = Vec::with_capacity(n * intervals);
    for _ in 0..intervals {
        for i in 0..n {
            x.push(fit.climatology[i] + f[i] + fit.gp_noise.sqrt() * normal(&mut rng));
        }
        f = f * rho + draw(&mut rng) * (1.0 - rho * rho).sqrt();
    }
    Wind { x, n }
}

#[test]
fn grid_search_recovers_known_hyperparameters() {
    let heights: Vec<f64> = (0..10).map(|i| 100.0 + 50.0 * i as f64).collect();
    let climatology: Vec<f64> = (0..10).map(|i| 20.0 + 0.3 * i as f64).collect();
    // Points inside the grid, one per kernel; 3,000 intervals of 10 gates.
    for (seed, kernel, f, l_t, s) in [
        (1, Kernel::Exponential, 4.0, 8.0, 0.1),
        (2, Kernel::SquaredExponential, 2.0, 16.0, 0.2),
        (3, Kernel::Exponential, 16.0, 4.0, 0.5),
    ] {
        let truth = GpFit {
            climatology: climatology.clone(),
            gp_variance: 4.0,
            gp_kernel: kernel,
            gp_length_height: f * 50.0,
            gp_length_time: l_t,
            gp_noise: s * s,
        };
        let wind = synthetic(&truth, &heights, 3000, seed);
        let report = fit_gpkf(&wind, &heights, &GpGrid::default()).unwrap();
        let got = &report.fit;
        assert_eq!(
            (got.gp_kernel, got.gp_length_height, got.gp_length_time, got.gp_noise),
            (kernel, f * 50.0, l_t, s * s),
            "seed {seed}"
        );
        assert!(report.at_grid_edge.is_empty(), "{:?}", report.at_grid_edge);
    }
}

#[test]
fn default_record_fit_is_method_s() {
    // METHOD.md 13.2: on the default record the exponential kernel wins,
    // with l_h = 400 m.
    let (heights, wind) = default_wind();
    let report = fit_gpkf(&wind, &heights, &GpGrid::default()).unwrap();
    assert_eq!((report.fit.gp_kernel, report.fit.gp_length_height), (Kernel::Exponential, 400.0), "{report:?}");
    assert_eq!((report.points, report.spacing_m, report.intervals), (768, 50.0, wind.intervals()));
    // The squared exponential's best is far behind ("about 10,000").
    let se = GpGrid { kernels: vec![Kernel::SquaredExponential], ..GpGrid::default() };
    let behind = report.log_likelihood - fit_gpkf(&wind, &heights, &se).unwrap().log_likelihood;
    assert!(behind > 1000.0, "{behind}");
}

#[test]
fn the_interface_is_each_model_used_directly() {
    let (heights, wind) = default_wind();
    let params = Params { samples: 30, ..Params::default() };
    let sigma = Sigma::estimate(&wind);
    let grid = GpGrid::default();
    let part = Wind { x: wind.x[..300 * wind.n].to_vec(), n: wind.n };
    let fitted: Vec<Fitted> = ForecastModel::ALL.iter().map(|&m| fit(m, &part, &heights, &grid).unwrap()).collect();
    assert_eq!(fitted.iter().map(Fitted::model).collect::<Vec<_>>(), ForecastModel::ALL);
    for sensor in Sensor::ALL {
        for f in &fitted {
            let forecaster = Forecaster::new(&params, &heights, sigma, sensor, f).unwrap();
            assert_eq!((forecaster.model(), forecaster.sensor(), forecaster.leads()), (f.model(), sensor, 3));
            let mut state = forecaster.start(heights.len());
            let mut memory = Memory::new(heights.len());
            let persistence = Persistence::new(&params, sigma, sensor);
            let direct_gpkf = match f {
                Fitted::Gpkf(r) => Some(Gpkf::new(&params, &heights, r.fit.clone(), sensor).unwrap()),
                _ => None,
            };
            let mut filter = direct_gpkf.as_ref().map(Gpkf::filter);
            let mut a_t = 0;
            for k in 1..60 {
                let row = wind.row(k - 1);
                forecaster.observe(&mut state, k - 1, a_t, row);
                memory.observe(k - 1, sensor, a_t, row);
                if let (Some(g), Some(fl)) = (&direct_gpkf, &mut filter) {
                    g.observe(fl, a_t, row);
                }
                let got = forecaster.forecast(&state, a_t, row, None);
                let want = match f {
                    Fitted::Persistence => persistence.forecast(a_t, row),
                    Fitted::Memory => {
                        let kept = persistence.clone().with_kind(ForecastKind::Memory);
                        kept.forecast_observed(&Observation { a_t, readings: row, memory: Some(&memory), sigma: None })
                    }
                    Fitted::Shear(r) => {
                        Shear::new(&params, &heights, r.fit, sensor).unwrap().forecast(&(), a_t, row, None)
                    }
                    Fitted::Gpkf(_) => direct_gpkf.as_ref().unwrap().forecast(filter.as_ref().unwrap(), a_t, row, None),
                };
                assert_eq!(got, want, "{sensor} {:?} epoch {k}", f.model());
                a_t = (a_t + k * 5) % heights.len();
            }
        }
    }
}

#[test]
fn fitted_values_round_trip_through_json_and_toml_under_their_parameter_names() {
    let (heights, wind) = default_wind();
    let part = Wind { x: wind.x[..200 * wind.n].to_vec(), n: wind.n };
    for model in [ForecastModel::Shear, ForecastModel::Gpkf] {
        let f = fit(model, &part, &heights, &GpGrid::default()).unwrap();
        let text = serde_json::to_string(&f).unwrap();
        assert!(text.contains(&format!("\"forecast\":\"{model}\"")), "{text}");
        let names: &[&str] = match model {
            ForecastModel::Shear => &["shear_exponent", "sigma_hh", "sigma_ht", "sigma_tt"],
            _ => &["climatology", "gp_variance", "gp_kernel", "gp_length_height", "gp_length_time", "gp_noise"],
        };
        for name in names {
            assert!(text.contains(&format!("\"{name}\":")), "{name} in {text}");
        }
        assert_eq!(serde_json::from_str::<Fitted>(&text).unwrap(), f);
        // As a parameter file (`awe fit` prints TOML): the same values back.
        let text = toml::to_string(&f).unwrap();
        assert!(text.contains(&format!("forecast = \"{model}\"")), "{text}");
        assert_eq!(toml::from_str::<Fitted>(&text).unwrap(), f, "{text}");
    }
}

#[test]
fn a_fit_is_refused_when_a_gate_has_no_value_in_the_training_part() {
    // A gate whose sensor failed through the training part: the GP-KF
    // cannot know its climatology, and says which gate it is.
    let (heights, wind) = default_wind();
    let mut part = Wind { x: wind.x[..100 * wind.n].to_vec(), n: wind.n };
    for k in 0..100 {
        part.x[k * part.n + 7] = f64::NAN;
    }
    let e = fit(ForecastModel::Gpkf, &part, &heights, &GpGrid::default()).unwrap_err();
    assert_eq!(e, FitError::GateWithoutValues { model: "gpkf", gate: 7, height_m: 500.0, intervals: 100 });
    // Shear still fits (the gate's pairs are left out).
    assert!(fit(ForecastModel::Shear, &part, &heights, &GpGrid::default()).is_ok());
}

fn gp_fit_strategy(gates: usize) -> impl Strategy<Value = GpFit> {
    (
        proptest::collection::vec(0.0..30.0f64, gates),
        0.0..100.0f64,
        prop_oneof![Just(Kernel::Exponential), Just(Kernel::SquaredExponential)],
        1.0..5000.0f64,
        0.05..1000.0f64,
        1e-6..10.0f64,
    )
        .prop_map(|(climatology, gp_variance, gp_kernel, gp_length_height, gp_length_time, gp_noise)| GpFit {
            climatology,
            gp_variance,
            gp_kernel,
            gp_length_height,
            gp_length_time,
            gp_noise,
        })
}

proptest! {
    #[test]
    fn gpkf_moments_are_finite_with_positive_sigma(
        (gates, fit, sensor, steps) in (2usize..8).prop_flat_map(|n| (
            Just(n),
            gp_fit_strategy(n),
            prop_oneof![Just(Sensor::Single), Just(Sensor::Multiple), Just(Sensor::Remote)],
            proptest::collection::vec((0..n, proptest::collection::vec(prop_oneof![9 => 0.0..40.0f64, 1 => Just(f64::NAN)], n)), 1..25),
        )),
        spacing in 1.0..200.0f64,
    ) {
        let heights: Vec<f64> = (0..gates).map(|i| 10.0 + spacing * i as f64).collect();
        let params = Params { horizon: 4, ..Params::default() };
        let g = Gpkf::new(&params, &heights, fit.clone(), sensor).unwrap();
        let mut filter = g.filter();
        let mut out = Vec::new();
        for (a_t, row) in &steps {
            g.observe(&mut filter, *a_t, row);
            g.sources_into(&filter, *a_t, row, None, &mut out);
            prop_assert_eq!(out.len(), 4 * gates);
            for src in &out {
                prop_assert!(src.mean.is_finite());
                prop_assert!(src.variance.is_finite() && src.variance.sqrt() > 0.0, "{}", src.variance);
            }
        }
        // The saved state restores to the same filter.
        prop_assert_eq!(g.restore(&filter.state()).unwrap(), filter);
    }

    #[test]
    fn shear_moments_are_finite(
        beta in -2.0..2.0f64,
        (hh, tt, corr) in (0.0..50.0f64, 0.0..50.0f64, -1.0..1.0f64),
        heights in proptest::collection::vec(1.0..20_000.0f64, 2..10),
        readings_seed in any::<u64>(),
        sensor in prop_oneof![Just(Sensor::Single), Just(Sensor::Multiple), Just(Sensor::Remote)],
    ) {
        let mut heights = heights;
        heights.sort_by(f64::total_cmp);
        heights.dedup();
        prop_assume!(heights.len() >= 2);
        let fit = ShearFit { shear_exponent: beta, sigma_hh: hh, sigma_ht: corr * (hh * tt).sqrt(), sigma_tt: tt };
        let params = Params::default();
        let shear = Shear::new(&params, &heights, fit, sensor).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(readings_seed);
        let readings: Vec<f64> = heights.iter().map(|_| rng.gen_range(0.0..120.0)).collect();
        let mut out = Vec::new();
        for a_t in 0..heights.len() {
            shear.sources_into(&(), a_t, &readings, None, &mut out);
            for src in &out {
                prop_assert!(src.mean.is_finite() && src.mean >= 0.0, "{}", src.mean);
                prop_assert!(src.variance.is_finite());
                prop_assert!(src.variance >= -1e-9 * (hh + tt + 1.0) * 1e4, "{}", src.variance);
            }
        }
    }
}
