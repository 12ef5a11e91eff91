//! Small descriptive statistics shared by the reports: least-squares slopes,
//! nearest-rank quantiles and percentage differences.

/// Least-squares slope of `y` on `x`; `None` with fewer than two points or
/// when every `x` is the same.
pub fn slope(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then_some(sxy / sxx)
}

/// Slope of `log y` against `log x` over the points with both positive: the
/// growth exponent of a power law.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> =
        points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    slope(&logs)
}

/// Median and the `q` quantile (nearest rank) of a sample; `None` when empty.
pub fn quantiles(mut v: Vec<f64>, q: f64) -> Option<(f64, f64)> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let at = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    Some((at(0.5), at(q)))
}

/// `a` relative to `b` (METHOD.md 8's `d`): `(a - b) / |b|`, so that a
/// larger `a` gives `d > 0` whatever the sign of `b`; NaN when `b` is zero
/// (or NaN). With `b > 0` it is computed as `a / b - 1`, the same number
/// bit for bit as before negative references were handled.
pub fn relative(a: f64, b: f64) -> f64 {
    if b > 0.0 {
        a / b - 1.0
    } else if b < 0.0 {
        (a - b) / b.abs()
    } else {
        f64::NAN
    }
}

/// `a` relative to `b`, in percent: `100 d` ([`relative`]).
pub fn pct(a: f64, b: f64) -> f64 {
    100.0 * relative(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slopes_and_quantiles() {
        assert!((loglog_slope(&[(1.0, 3.0), (2.0, 12.0), (4.0, 48.0)]).unwrap() - 2.0).abs() < 1e-12);
        assert!((slope(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(slope(&[(1.0, 1.0)]), None);
        assert_eq!(slope(&[(1.0, 1.0), (1.0, 2.0)]), None);
        assert_eq!(loglog_slope(&[(1.0, 3.0), (0.0, 12.0)]), None);
        assert_eq!(quantiles(vec![3.0, 1.0, 2.0, 4.0], 0.99), Some((2.0, 4.0)));
        assert_eq!(quantiles(vec![], 0.5), None);
        assert!((pct(110.0, 100.0) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn the_relative_difference_rises_with_a_whatever_the_sign_of_b() {
        // 21 kW more than a reference of -737 kW is 21/737 better, not worse.
        assert!((relative(-716.0, -737.0) - 21.0 / 737.0).abs() < 1e-15);
        assert!((relative(-758.0, -737.0) + 21.0 / 737.0).abs() < 1e-15);
        assert!((relative(111.0, 100.0) - 0.11).abs() < 1e-15);
        assert!(relative(1.0, 0.0).is_nan() && relative(1.0, -0.0).is_nan() && relative(1.0, f64::NAN).is_nan());
        // A positive reference: exactly the former `a / b - 1`.
        for (a, b) in [(37.011, 32.893), (28.949, 28.034), (0.1, 3.0), (-5.0, 7.0)] {
            assert_eq!(relative(a, b).to_bits(), (a / b - 1.0).to_bits());
        }
        // Monotone in `a` for every nonzero `b`, and `(a - b) / |b|` up to rounding.
        for b in [-737.0, -1e-3, 2e-3, 43.0] {
            let mut last = f64::NEG_INFINITY;
            for k in -50..=50 {
                let a = b + k as f64 * 0.37;
                let d = relative(a, b);
                assert!(d > last, "{a} {b}");
                assert!((d - (a - b) / b.abs()).abs() <= 1e-12 * d.abs().max(1.0), "{a} {b}");
                last = d;
            }
        }
    }
}
