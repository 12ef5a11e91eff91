use super::search::Work;
use super::*;
use crate::forecast::{fit, FitError, Fitted, ForecastModel};
use crate::record::{default_record, Wind};

fn fit_of(climatology: Vec<f64>, q: f64, kernel: Kernel, l_h: f64, l_t: f64, r: f64) -> GpFit {
    GpFit { climatology, gp_variance: q, gp_kernel: kernel, gp_length_height: l_h, gp_length_time: l_t, gp_noise: r }
}

#[test]
fn one_gate_by_hand() {
    // q = 4, r = 1, l_t = 2 (rho = e^-1/2). Observe y = 2 (X = M + 2):
    // S = 5, g = 4/5, m = 1.6, P = 4 - 16/5 = 0.8.
    let params = Params { horizon: 2, samples: 9, ..Params::default() };
    let g = Gpkf::new(&params, &[300.0], fit_of(vec![7.0], 4.0, Kernel::Exponential, 50.0, 2.0, 1.0), Sensor::Remote)
        .unwrap();
    let mut f = g.filter();
    let mut ll = 0.0;
    g.observe_scored(&mut f, 0, &[9.0], &mut ll);
    assert!((f.mean()[0] - 1.6).abs() < 1e-15);
    assert!((f.covariance()[0] - 0.8).abs() < 1e-15);
    // -(ln(2 pi 5) + 4/5) / 2
    assert!((ll + ((2.0 * PI * 5.0).ln() + 0.8) / 2.0).abs() < 1e-14);
    let rho = (-0.5f64).exp();
    for s in 1..=2 {
        let a = rho.powi(s as i32);
        let (mu, var) = g.moments(&f, s, 0);
        assert!((mu - (7.0 + a * 1.6)).abs() < 1e-14);
        assert!((var - (a * a * 0.8 + (1.0 - a * a) * 4.0 + 1.0)).abs() < 1e-14);
    }
    // Second interval, y = -1: predict m = 1.6 rho, P = 0.8 rho^2 + 4 (1 - rho^2), then update.
    g.observe(&mut f, 0, &[6.0]);
    let (m0, p0) = (1.6 * rho, 0.8 * rho * rho + 4.0 * (1.0 - rho * rho));
    let s = p0 + 1.0;
    assert!((f.mean()[0] - (m0 + p0 / s * (-1.0 - m0))).abs() < 1e-14);
    assert!((f.covariance()[0] - (p0 - p0 * p0 / s)).abs() < 1e-14);
    assert_eq!(f.intervals(), 2);
}

#[test]
fn two_gates_by_hand_observing_one() {
    // Exponential kernel, gates 100 m apart, l_h = 100: C = q [[1, e^-1], [e^-1, 1]].
    // The single sensor at gate 0 observes y0 = 1: m = C[:, 0] / (q + r) y0.
    let params = Params { horizon: 1, samples: 5, ..Params::default() };
    let (q, r) = (2.0, 0.5);
    let g = Gpkf::new(
        &params,
        &[200.0, 300.0],
        fit_of(vec![5.0, 6.0], q, Kernel::Exponential, 100.0, 4.0, r),
        Sensor::Single,
    )
    .unwrap();
    let mut f = g.filter();
    // Gate 1's reading is not observed by the single sensor at gate 0: a NaN there is never read.
    g.observe(&mut f, 0, &[6.0, f64::NAN]);
    let c01 = q * (-1.0f64).exp();
    let s = q + r;
    assert!((f.mean()[0] - q / s).abs() < 1e-15);
    assert!((f.mean()[1] - c01 / s).abs() < 1e-15);
    let p = f.covariance();
    assert!((p[0] - (q - q * q / s)).abs() < 1e-15);
    assert!((p[1] - (c01 - q * c01 / s)).abs() < 1e-15);
    assert_eq!(p[1], p[2], "symmetric after the interval");
    assert!((p[3] - (q - c01 * c01 / s)).abs() < 1e-15);
    // Squared exponential at the same distance: exp(-1/2).
    let se = Kernel::SquaredExponential.covariance(q, 200.0, 300.0, 100.0);
    assert!((se - q * (-0.5f64).exp()).abs() < 1e-15);
}

#[test]
fn a_saved_state_restores_the_same_filter() {
    let params = Params::default();
    let heights: Vec<f64> = (0..6).map(|i| 150.0 + 50.0 * i as f64).collect();
    let g = Gpkf::new(
        &params,
        &heights,
        fit_of(vec![6.0; 6], 3.0, Kernel::SquaredExponential, 120.0, 8.0, 0.04),
        Sensor::Multiple,
    )
    .unwrap();
    let mut f = g.filter();
    for t in 0..5 {
        let row: Vec<f64> = (0..6).map(|i| 4.0 + ((t * 3 + i) % 5) as f64).collect();
        g.observe(&mut f, (t * 2) % 6, &row);
    }
    assert_eq!(g.restore(&f.state()).unwrap(), f);
    let json = serde_json::to_string(&f.state()).unwrap();
    let back: FilterState = serde_json::from_str(&json).unwrap();
    assert_eq!(g.restore(&back).unwrap(), f);
    assert_eq!(f.state().covariance.len(), 21);
    // Both continue alike.
    let (mut a, mut b) = (f.clone(), g.restore(&f.state()).unwrap());
    let row = [5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
    g.observe(&mut a, 3, &row);
    g.observe(&mut b, 3, &row);
    assert_eq!(a, b);
}

#[test]
fn bad_states_are_refused() {
    let params = Params::default();
    let g = Gpkf::new(
        &params,
        &[150.0, 200.0, 250.0],
        fit_of(vec![6.0; 3], 3.0, Kernel::Exponential, 120.0, 8.0, 0.04),
        Sensor::Remote,
    )
    .unwrap();
    let good = g.filter().state();
    let cases = [
        (FilterState { mean: vec![0.0; 2], ..good.clone() }, "`mean` has 2 values; expected 3 for 3 operating gates"),
        (FilterState { covariance: vec![0.0; 9], ..good.clone() }, "`covariance` has 9 values; expected 6"),
        (FilterState { mean: vec![0.0, f64::NAN, 0.0], ..good.clone() }, "`mean`[1] = NaN must be finite"),
        (
            FilterState { covariance: vec![1.0, 0.0, 0.0, -1.0, 0.0, 1.0], ..good.clone() },
            "`covariance`[3] = -1 must be finite and >= 0 (a variance)",
        ),
        (
            FilterState { covariance: vec![1.0, f64::INFINITY, 0.0, 1.0, 0.0, 1.0], ..good.clone() },
            "`covariance`[1] = inf must be finite",
        ),
    ];
    for (state, want) in cases {
        let e = g.restore(&state).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn bad_fitted_values_are_refused_naming_the_parameter() {
    let params = Params::default();
    let ok = fit_of(vec![6.0, 7.0], 3.0, Kernel::Exponential, 120.0, 8.0, 0.04);
    let cases = [
        (GpFit { gp_variance: -0.1, ..ok.clone() }, "parameter `gp_variance` = -0.1 must lie within [0, 14400]"),
        (
            GpFit { gp_length_height: 0.0, ..ok.clone() },
            "parameter `gp_length_height` = 0 must lie within [0.001, 1e7]",
        ),
        (
            GpFit { gp_length_time: f64::INFINITY, ..ok.clone() },
            "parameter `gp_length_time` = inf must lie within [0.01, 1e6]",
        ),
        (GpFit { gp_noise: 0.0, ..ok.clone() }, "parameter `gp_noise` = 0 must lie within [1e-6, 14400]"),
        (
            GpFit { climatology: vec![6.0, f64::NAN], ..ok.clone() },
            "parameter `climatology` = NaN must lie within [0, 120]",
        ),
        (
            GpFit { climatology: vec![6.0], ..ok.clone() },
            "parameter `climatology` has 1 value(s); expected one per operating gate (2)",
        ),
    ];
    for (fit, want) in cases {
        let e = Gpkf::new(&params, &[150.0, 200.0], fit, Sensor::Single).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
    }
    let heights: Vec<f64> = (0..=limits::MAX_GP_GATES).map(|i| i as f64 + 1.0).collect();
    let many = GpFit { climatology: vec![5.0; heights.len()], ..ok };
    let e = Gpkf::new(&params, &heights, many, Sensor::Single).unwrap_err().to_string();
    assert!(e.contains("operating gates of the gpkf forecast: 201 exceeds the limit of 200"), "{e}");
}

/// The first `k` intervals of the default record on its operating gates, with the heights.
fn default_wind(k: usize) -> (Wind, Vec<f64>) {
    let rec = default_record();
    let grid = crate::Grid::new(&rec.heights_m, &Params::default()).unwrap();
    let wind = rec.operating(&grid);
    (Wind { x: wind.x[..k * wind.n].to_vec(), n: wind.n }, grid.heights_m().to_vec())
}

#[test]
fn fast_likelihood_is_the_filter_s_bit_for_bit() {
    // The default record's first 400 intervals, with a few values missing
    // (so the search leaves its fixed point and finds it again).
    let (mut wind, heights) = default_wind(400);
    let n = wind.n;
    for (k, i) in [(150, 3), (151, 0), (151, 17), (300, 9)] {
        wind.x[k * n + i] = f64::NAN;
    }
    let params = Params::default();
    let climatology: Vec<f64> =
        (0..n).map(|i| (0..400).map(|k| wind.at(k, i)).filter(|x| x.is_finite()).sum::<f64>() / 400.0).collect();
    let mut fast_total = 0;
    for (kernel, l_h, l_t, r) in [
        (Kernel::Exponential, 400.0, 16.0, 0.01),
        (Kernel::SquaredExponential, 100.0, 2.0, 0.25),
        (Kernel::Exponential, 25.0, 128.0, 1.0),
    ] {
        let fit = fit_of(climatology.clone(), 2.5, kernel, l_h, l_t, r);
        let g = Gpkf::new(&params, &heights, fit.clone(), Sensor::Remote).unwrap();
        let mut f = g.filter();
        let mut want = 0.0;
        for k in 0..400 {
            g.observe_scored(&mut f, 0, wind.row(k), &mut want);
        }
        let prior = Prior::new(&heights, kernel, 2.5, l_h, l_t, r);
        let residuals = search::Residuals::new(&wind, &climatology);
        let mut work = Work::new(n);
        let got = work.log_likelihood(&prior, &residuals);
        assert_eq!(got.to_bits(), want.to_bits(), "{kernel:?} {l_h} {l_t} {r}: {got} vs {want}");
        fast_total += work.fast_intervals;
    }
    // The fixed point is reached (else this test would not test the kept gains).
    assert!(fast_total > 400, "{fast_total} intervals on the fixed point");
}

#[test]
fn fits_are_refused_on_too_few_finite_values() {
    let heights = [150.0, 200.0, 250.0];
    let grid = GpGrid::default();
    // Gate 1 is never finite: its climatology is undefined.
    let w = Wind::from_rows(&[vec![5.0, f64::NAN, 6.0], vec![5.5, f64::NAN, 7.0]]);
    let e = fit(ForecastModel::Gpkf, &w, &heights, &grid).unwrap_err();
    assert_eq!(e, FitError::GateWithoutValues { model: "gpkf", gate: 1, height_m: 200.0, intervals: 2 });
    assert!(
        e.to_string().contains("operating gate 1 (200 m) has no finite wind speed in the fitting data (2 intervals)"),
        "{e}"
    );
    // One finite value per gate: each residual is 0, no variance.
    let w = Wind::from_rows(&[vec![5.0, 6.0], vec![f64::NAN, f64::NAN]]);
    let e = fit(ForecastModel::Gpkf, &w, &[150.0, 200.0], &grid).unwrap_err().to_string();
    assert!(e.contains("has 2 finite wind speed(s); the variance q of the residuals (one more than the operating gates) needs at least 3"), "{e}");
    // No interval at all.
    let w = Wind { x: vec![], n: 3 };
    let e = fit(ForecastModel::Gpkf, &w, &heights, &grid).unwrap_err();
    assert!(matches!(e, FitError::GateWithoutValues { gate: 0, intervals: 0, .. }), "{e}");
    // Shear is never short of values (section 4's conventions): no pair gives 1/7.
    let Fitted::Shear(s) =
        fit(ForecastModel::Shear, &Wind::from_rows(&[vec![0.1, 0.2, 0.3]]), &heights, &grid).unwrap()
    else {
        panic!("a shear fit")
    };
    assert_eq!((s.fit.shear_exponent, s.pairs), (1.0 / 7.0, 0));
}

#[test]
fn the_grid_is_checked_before_the_search() {
    let (wind, heights) = default_wind(10);
    let big = GpGrid { noise_std: vec![0.1; 100], ..GpGrid::default() };
    let e = fit_gpkf(&wind, &heights, &big).unwrap_err().to_string();
    assert!(e.contains("parameter `gp grid points` = 12800 must lie within [1, 10000]"), "{e}");
    let empty = GpGrid { kernels: vec![], ..GpGrid::default() };
    assert!(fit_gpkf(&wind, &heights, &empty).unwrap_err().to_string().contains("`gp grid points` = 0"));
    let zero_noise = GpGrid { noise_std: vec![0.0], ..GpGrid::default() };
    let e = fit_gpkf(&wind, &heights, &zero_noise).unwrap_err().to_string();
    assert!(e.contains("parameter `gp_noise` = 0"), "{e}");
    // The work: 768 points x 50,000 intervals x 18^3 is beyond the limit, refused before the search.
    let long = Wind { x: vec![5.0; 18 * 50_000], n: 18 };
    let e = fit_gpkf(&long, &heights, &GpGrid::default()).unwrap_err().to_string();
    assert!(
        e.contains("the gpkf grid search's work (grid points x intervals x operating gates^3): 223948800000 exceeds the limit of 200000000000"),
        "{e}"
    );
    // One gate has no spacing for l_h.
    let e = fit_gpkf(&Wind::from_rows(&[vec![5.0], vec![6.0]]), &[150.0], &GpGrid::default()).unwrap_err();
    assert_eq!(e, FitError::TooFewGates { model: "gpkf", found: 1 });
}

#[test]
fn median_spacing_and_grid_edges() {
    assert_eq!(search::median_spacing(&[0.0, 10.0, 30.0, 60.0]), 20.0);
    assert_eq!(search::median_spacing(&[0.0, 10.0, 30.0]), 15.0);
    let (wind, heights) = default_wind(50);
    // One value per axis: each is its axis's smallest and largest.
    let one = GpGrid {
        kernels: vec![Kernel::SquaredExponential],
        length_height_factors: vec![3.0],
        length_time: vec![5.0],
        noise_std: vec![0.3],
    };
    let report = fit_gpkf(&wind, &heights, &one).unwrap();
    assert_eq!(report.at_grid_edge, ["gp_length_height", "gp_length_time", "gp_noise"]);
    assert_eq!(
        (report.fit.gp_kernel, report.fit.gp_length_height, report.fit.gp_length_time),
        (Kernel::SquaredExponential, 150.0, 5.0)
    );
    assert_eq!(report.fit.gp_noise, 0.3 * 0.3);
    assert_eq!((report.points, report.spacing_m, report.intervals), (1, 50.0, 50));
    // Its log-likelihood is the sequential filter's with a profiler (to
    // rounding: the search sums it in C's eigenbasis).
    let g = Gpkf::new(&Params::default(), &heights, report.fit.clone(), Sensor::Remote).unwrap();
    let (mut f, mut ll) = (g.filter(), 0.0);
    for k in 0..50 {
        g.observe_scored(&mut f, 0, wind.row(k), &mut ll);
    }
    assert!(((report.log_likelihood - ll) / ll).abs() < 1e-11, "{} vs {ll}", report.log_likelihood);
    // The climatology is each gate's mean and q the residuals' variance.
    for (i, &m) in report.fit.climatology.iter().enumerate() {
        let want = (0..50).map(|k| wind.at(k, i)).sum::<f64>() / 50.0;
        assert!((m - want).abs() < 1e-12);
    }
    let e: Vec<f64> = (0..50 * wind.n).map(|at| wind.x[at] - report.fit.climatology[at % wind.n]).collect();
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    let q = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / e.len() as f64;
    assert!((report.fit.gp_variance - q).abs() < 1e-12 * q);
}

#[test]
fn eigenbasis_likelihood_is_the_sequential_filter_s() {
    // The whole default record (complete), at points from well to badly
    // conditioned (a squared exponential 32 gates long is singular to
    // rounding) and from short to long memory.
    let (wind, heights) = default_wind(2976);
    let n = wind.n;
    let params = Params::default();
    let climatology: Vec<f64> = (0..n).map(|i| (0..2976).map(|k| wind.at(k, i)).sum::<f64>() / 2976.0).collect();
    let residuals = search::Residuals::new(&wind, &climatology);
    let mut modes = search::Modes::new(n, 2976);
    let mut worst: f64 = 0.0;
    for (kernel, l_h, l_t, r) in [
        (Kernel::Exponential, 400.0, 16.0, 0.01),
        (Kernel::Exponential, 25.0, 1.0, 1.0),
        (Kernel::Exponential, 3200.0, 128.0, 0.0004),
        (Kernel::SquaredExponential, 100.0, 4.0, 0.0004),
        (Kernel::SquaredExponential, 1600.0, 128.0, 0.0025),
        (Kernel::SquaredExponential, 200.0, 8.0, 0.25),
    ] {
        let g = Gpkf::new(&params, &heights, fit_of(climatology.clone(), 2.5, kernel, l_h, l_t, r), Sensor::Remote)
            .unwrap();
        let (mut f, mut want) = (g.filter(), 0.0);
        for k in 0..2976 {
            g.observe_scored(&mut f, 0, wind.row(k), &mut want);
        }
        let prior = Prior::new(&heights, kernel, 2.5, l_h, l_t, r);
        modes.project(&prior, &residuals);
        let got = modes.log_likelihood(&prior);
        worst = worst.max(((got - want) / want).abs());
    }
    // Both sum 53,568 terms; the sequential filter's covariance of a C
    // singular to rounding itself wanders at about 1e-13 relative (its
    // worst case here, 4e-13). 1e-11 lies between that and the search's
    // tie tolerance, 1e-9.
    assert!(worst < 1e-11, "{worst:e}");
}
