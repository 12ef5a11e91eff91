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

/// `a` relative to `b`, in percent: `100 (a / b - 1)`.
pub fn pct(a: f64, b: f64) -> f64 {
    100.0 * (a / b - 1.0)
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
}
