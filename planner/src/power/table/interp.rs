//! The interpolation of METHOD.md section 12 on the table's ascending
//! speeds and heights: where a value falls between two grid points
//! ([`Bracket`]), where a speed's row is looked for first ([`SpeedIndex`]),
//! and the linear step between two values ([`lerp`]).

/// Where `x` falls among ascending `xs`: the two neighbours and the weight
/// of the upper one, `x = xs[i0] + t (xs[i1] - xs[i0])`; outside the range,
/// the end point with weight 0. A NaN `x` gives a NaN weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bracket {
    pub(super) i0: usize,
    pub(super) i1: usize,
    pub(super) t: f64,
}

impl Bracket {
    pub(super) fn of(xs: &[f64], x: f64) -> Bracket {
        Bracket::found(xs, x, |xs, x| xs.partition_point(|&s| s <= x))
    }

    /// [`Bracket::of`] with `first_above(xs, x)`, the index of the first
    /// point above `x`, called only for `xs[0] < x < xs[last]`.
    #[inline]
    pub(super) fn found(xs: &[f64], x: f64, first_above: impl FnOnce(&[f64], f64) -> usize) -> Bracket {
        let last = xs.len() - 1;
        if x <= xs[0] {
            return Bracket { i0: 0, i1: 0, t: 0.0 };
        }
        if x >= xs[last] {
            return Bracket { i0: last, i1: last, t: 0.0 };
        }
        if x.is_nan() {
            return Bracket { i0: 0, i1: 0, t: f64::NAN };
        }
        // xs[0] < x < xs[last]: the first point above x is within 1..=last.
        let i1 = first_above(xs, x);
        let i0 = i1 - 1;
        Bracket { i0, i1, t: (x - xs[i0]) / (xs[i1] - xs[i0]) }
    }
}

/// Buckets of equal width over the speeds' range, each with the first speed
/// row above its lower edge: where a search for a speed's row starts. The
/// objectives evaluate the table at every forecast sample, and a binary
/// search over the rows was most of a study's time with a table; from the
/// bucket's row the answer is a step or two away for a table of about even
/// steps, and at most the table's rows for any other. The row found is the
/// binary search's (the first row above the speed is unique), so every
/// power is the same.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SpeedIndex {
    lo: f64,
    /// Buckets per m/s.
    per_m_s: f64,
    first_above: Vec<u32>,
}

impl SpeedIndex {
    /// Buckets per speed row.
    const PER_ROW: usize = 4;

    pub(super) fn new(speeds: &[f64]) -> SpeedIndex {
        let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
        let buckets = Self::PER_ROW * speeds.len();
        let per_m_s = buckets as f64 / (hi - lo);
        let first_above =
            (0..buckets).map(|k| speeds.partition_point(|&s| s <= lo + k as f64 / per_m_s) as u32).collect();
        SpeedIndex { lo, per_m_s, first_above }
    }

    /// The index of the first of `speeds` above `v`, for `speeds[0] < v <
    /// speeds[last]`.
    #[inline]
    pub(super) fn first_above(&self, speeds: &[f64], v: f64) -> usize {
        // saturating: a huge quotient lands in the last bucket
        let k = (((v - self.lo) * self.per_m_s) as usize).min(self.first_above.len() - 1);
        let mut i = (self.first_above[k] as usize).clamp(1, speeds.len() - 1);
        // speeds[0] < v stops this at 1, and speeds[last] > v the next at last
        while speeds[i - 1] > v {
            i -= 1;
        }
        while speeds[i] <= v {
            i += 1;
        }
        i
    }
}

/// `y0 + (y1 - y0) t`, exactly `y0` at `t = 0` (an end value or a grid point).
#[inline]
pub(super) fn lerp(y0: f64, y1: f64, t: f64) -> f64 {
    if t == 0.0 {
        y0
    } else {
        y0 + (y1 - y0) * t
    }
}
