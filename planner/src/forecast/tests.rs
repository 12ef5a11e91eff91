//! The forecasts' samples, sources and moments.

use super::*;

/// Every cell's samples and moments, floats by their bits.
fn bits(f: &Forecast) -> Vec<u64> {
    let mut out = vec![f.leads as u64, f.gates as u64, f.n as u64];
    for s in 1..=f.leads {
        for i in 0..f.gates {
            out.extend([f.mean(s, i).to_bits(), f.std(s, i).to_bits()]);
            out.extend(f.samples(s, i).iter().map(|v| v.to_bits()));
        }
    }
    out
}

#[test]
fn forecasts_from_a_kept_cache_are_the_fresh_ones_bit_for_bit() {
    let params = Params { horizon: 3, samples: 20, ..Params::default() };
    let sigma = Sigma { hh: 0.3, ht: 0.05, tt: 1.2 };
    for sensor in [Sensor::Single, Sensor::Multiple, Sensor::Remote] {
        let p = Persistence::new(&params, sigma, sensor);
        let mut cache = SampleCache::default();
        let mut alive = Vec::new();
        // Readings that recur (so cells are found again) and gates that change.
        for (epoch, a_t) in [0usize, 2, 2, 5, 1, 2, 0, 5].into_iter().enumerate() {
            let readings: Vec<f64> = (0..6).map(|g| 3.0 + ((g + epoch % 3) % 4) as f64 * 1.5).collect();
            let fresh = p.forecast(a_t, &readings);
            let obs = Observation::last(a_t, &readings);
            let sources = p.sources(&obs);
            for (c, src) in sources.iter().enumerate() {
                let one = p.source(&obs, c / readings.len() + 1, c % readings.len());
                assert_eq!((src.gate, src.age), (one.gate, one.age));
                assert_eq!((src.mean.to_bits(), src.variance.to_bits()), (one.mean.to_bits(), one.variance.to_bits()));
            }
            let kept = p.forecast_from(&sources, &mut cache);
            assert_eq!(bits(&kept), bits(&fresh), "{sensor:?} epoch {epoch}");
            assert_eq!(kept, fresh);
            // Some forecasts outlive the next epoch: the cache then starts
            // a store of its own, and the kept forecast is unchanged.
            if epoch % 3 == 0 {
                alive.push((bits(&kept), kept));
            }
            if epoch == 4 {
                cache.bound(0);
                assert!(cache.is_empty());
            }
        }
        for (want, f) in &alive {
            assert_eq!(&bits(f), want);
        }
    }
}

#[test]
fn draws_are_the_same_bits_at_every_vector_level_and_reached_cells_only() {
    use crate::simd::{dispatch_at, Level};
    let params = Params::default();
    let sigma = Sigma { hh: 0.3, ht: 0.05, tt: 1.2 };
    let readings: Vec<f64> = (0..18).map(|g| 0.2 + 1.3 * g as f64).collect();
    let p = Persistence::new(&params, sigma, Sensor::Multiple);
    let sources = p.sources(&Observation::last(9, &readings));
    let reached = [3..=15, 0..=17, 0..=17];
    for cells in [Cells::All, Cells::Reached(&reached)] {
        let draw_at = |level| {
            let cache = &mut SampleCache::default();
            dispatch_at(level, Draw { leads: 3, v_cap: 17.0, probs: &p.probs, sources: &sources, cells, cache })
        };
        let want = draw_at(Level::Portable);
        for level in Level::supported() {
            let got = draw_at(level);
            let bits = |f: &Forecast| {
                f.cells().map(|c| c.map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>())).collect::<Vec<_>>()
            };
            assert_eq!(bits(&got), bits(&want), "{level:?}");
            assert_eq!(got, want, "{level:?}");
        }
        for s in 1..=3 {
            for i in 0..18 {
                assert_eq!(want.sampled(s, i), cells.has(s, i));
                assert_eq!(
                    (want.mean(s, i), want.std(s, i)),
                    (sources[(s - 1) * 18 + i].mean, p.moments(9, &readings, s, i).1)
                );
            }
        }
    }
    // A cell left out is not read silently.
    let part = p.forecast_cells(&sources, Cells::Reached(&reached), &mut SampleCache::default());
    assert_eq!(part.samples(1, 3), p.forecast(9, &readings).samples(1, 3));
    let read = std::panic::catch_unwind(|| part.samples(1, 2).len());
    assert!(read.is_err());
}

#[test]
fn persistence_means_follow_the_sensor() {
    let params = Params { horizon: 2, samples: 5, ..Params::default() };
    let sigma = Sigma { hh: 0.5, ht: 0.1, tt: 1.0 };
    let readings = [3.0, 4.0, 5.0, 6.0];
    for (sensor, want) in [
        (Sensor::Single, [5.0, 5.0, 5.0, 5.0]),
        (Sensor::Multiple, [3.0, 4.0, 5.0, 5.0]),
        (Sensor::Remote, [3.0, 4.0, 5.0, 6.0]),
    ] {
        let f = Persistence::new(&params, sigma, sensor).forecast(2, &readings);
        for (i, &w) in want.iter().enumerate() {
            assert_eq!(f.mean(1, i), w);
            let j = sensor.nearest_observed(2, i);
            let dh = i as f64 - j as f64;
            let var = 0.5 * dh * dh + 2.0 * 0.1 * dh * 2.0 + 4.0;
            assert!((f.std(2, i) - var.sqrt()).abs() < 1e-15);
        }
        let med = f.samples(1, 3)[2];
        // the middle midpoint quantile of a symmetric, lightly truncated normal is its mean
        assert!((med - f.mean(1, 3)).abs() < 1e-3, "{med}");
    }
}

#[test]
fn a_draw_takes_each_cells_quantiles_as_one_distribution_does() {
    // A draw takes its new cells' `erfc` side by side; each cell must still
    // be what `TruncNormal::quantiles_into` gives that distribution alone:
    // degenerate deviations, means far outside [0, v_cap] (where `Phi(b)`
    // underflows and the logarithms take over), a NaN variance, repeated moments
    // within one draw, at every vector level.
    use crate::simd::{dispatch_at, Level};
    let probs = midpoints(100);
    let mut moments = vec![(8.0, 2.25), (8.0, 2.25), (0.0, 0.0), (5.0, -1.0), (16.9, 9.0), (-300.0, 4.0)];
    moments.extend([(400.0, 1.0), (3.0, f64::NAN), (1e6, 1e-6), (2.0, 1e12), (8.0, 2.25)]);
    for k in 0..60 {
        moments.push((k as f64 * 0.37 - 3.0, 0.05 + (k % 7) as f64 * 0.8));
    }
    let sources: Vec<Source> =
        moments.iter().map(|&(mean, variance)| Source { gate: 0, age: 0, mean, variance }).collect();
    let leads = 2;
    for level in Level::supported() {
        let cache = &mut SampleCache::default();
        let f =
            dispatch_at(level, Draw { leads, v_cap: 17.0, probs: &probs, sources: &sources, cells: Cells::All, cache });
        for (c, src) in sources.iter().enumerate() {
            let d = TruncNormal { mu: src.mean, sigma: src.variance.max(0.0).sqrt(), lo: 0.0, hi: 17.0 };
            let mut want = vec![0.0; probs.len()];
            d.quantiles_into(&probs, &mut want);
            let got = f.samples(c / f.gates + 1, c % f.gates);
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(got), bits(&want), "{level:?} cell {c}: {d:?}");
        }
    }
}
