//! Order statistics of the net power over forecast samples, for UCB: the
//! samples split into three monotone runs of power, so one rank is found with
//! `O(log n)` power evaluations, and all of them by merging the runs.

use crate::config::Params;
use crate::power::power_at_hold;

/// The `rank`-th smallest (1-based) net power `p(u, v)` over ascending wind
/// samples `v`, without computing them all. Power falls below
/// `v* = 2 (k2 + k3 |u|) / (3 k1)`, rises from there to `v_r` and falls above
/// it, so the samples split into three monotone runs at known places; the
/// rank is then found by discarding, a third of the remaining rank at a time,
/// the prefix of the run whose candidate is smallest: `O(log n)` powers.
pub fn power_rank(params: &Params, v: &[f64], u_km: f64, rank: usize) -> f64 {
    power_rank_split(params, v, v.partition_point(|&x| x < params.v_r), u_km, rank)
}

/// [`power_rank`] with `b2`, the number of samples below `v_r`, known.
pub(super) fn power_rank_split(params: &Params, v: &[f64], b2: usize, u_km: f64, rank: usize) -> f64 {
    let hold = params.k2 + params.k3 * u_km;
    let pw = |q: usize| power_at_hold(params, hold, v[q]);
    let v_star = if params.k1 > 0.0 { 2.0 * hold / (3.0 * params.k1) } else { f64::INFINITY };
    let n = v.len();
    let b1 = v[..b2].partition_point(|&x| x < v_star);
    // Run r's i-th smallest element, each run read in ascending power order.
    let at = |r: usize, i: usize| match r {
        0 => pw(b1 - 1 - i),
        1 => pw(b1 + i),
        _ => pw(n - 1 - i),
    };
    let len = [b1, b2 - b1, n - b2];
    let mut off = [0usize; 3];
    let mut k = rank;
    loop {
        let mut active = [0usize; 3];
        let mut count = 0;
        for r in 0..3 {
            if off[r] < len[r] {
                active[count] = r;
                count += 1;
            }
        }
        if count == 1 {
            return at(active[0], off[active[0]] + k - 1);
        }
        let step = (k / count).max(1);
        let mut best: Option<(usize, usize, f64)> = None;
        for &r in &active[..count] {
            let t = step.min(len[r] - off[r]);
            let c = at(r, off[r] + t - 1);
            if best.is_none_or(|b| c < b.2) {
                best = Some((r, t, c));
            }
        }
        let (r, t, c) = best.expect("two active runs");
        if k == t {
            return c;
        }
        off[r] += t;
        k -= t;
    }
}

/// Splits values into three runs `[0, b1) [b1, b2) [b2, n)`, falling, rising,
/// falling; `None` when they form more runs than that.
fn three_runs(values: &[f64]) -> Option<(usize, usize)> {
    let n = values.len();
    let falling_end = |from: usize| (from + 1..n).find(|&k| values[k] > values[k - 1]).unwrap_or(n);
    let rising_end = |from: usize| (from + 1..n).find(|&k| values[k] < values[k - 1]).unwrap_or(n);
    let b1 = if n == 0 { 0 } else { falling_end(0) };
    let b2 = if b1 >= n { n } else { rising_end(b1) };
    let b3 = if b2 >= n { n } else { falling_end(b2) };
    (b3 >= n).then_some((b1, b2))
}

/// Sorts values that form a few monotone runs (power is piecewise monotone
/// in wind speed, so power over ascending samples has at most three runs:
/// falling, rising, falling above rated speed) by merging the runs: linear
/// time instead of a sort. More than three runs fall back to a sort.
pub fn merge_monotone_runs(values: &[f64], out: &mut [f64]) {
    let n = values.len();
    let Some((b1, b2)) = three_runs(values) else {
        out.copy_from_slice(values);
        out.sort_unstable_by(f64::total_cmp);
        return;
    };
    // Ascending cursors: run A from its end down, B from its start up, C from its end down.
    let (mut a, mut b, mut c) = (b1, b1, n);
    for o in out.iter_mut() {
        let va = if a > 0 { values[a - 1] } else { f64::INFINITY };
        let vb = if b < b2 { values[b] } else { f64::INFINITY };
        let vc = if c > b2 { values[c - 1] } else { f64::INFINITY };
        if va <= vb && va <= vc {
            *o = va;
            a -= 1;
        } else if vb <= vc {
            *o = vb;
            b += 1;
        } else {
            *o = vc;
            c -= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::power::power;

    #[test]
    fn merge_sorts_piecewise_monotone_sequences() {
        let cases: Vec<Vec<f64>> = vec![
            vec![5.0, 3.0, 1.0, 2.0, 4.0, 6.0, 3.5, 0.5],
            vec![1.0, 1.0, 1.0],
            vec![3.0, 2.0, 2.0, 1.0],
            vec![0.0],
            vec![],
            vec![1.0, 2.0, 1.0, 2.0, 1.0, 2.0],
            (0..50).map(|i| ((i as f64) * 0.7).sin()).collect(),
        ];
        for v in cases {
            let mut out = vec![0.0; v.len()];
            merge_monotone_runs(&v, &mut out);
            let mut want = v.clone();
            want.sort_by(f64::total_cmp);
            assert_eq!(out, want);
        }
    }

    #[test]
    fn power_rank_equals_the_sorted_powers() {
        let params = Params::default();
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..300 {
            let n = 1 + case % 37;
            let (mu, spread) = (20.0 * next(), 8.0 * next());
            let mut v: Vec<f64> = (0..n).map(|_| (mu + spread * (next() - 0.5)).clamp(0.0, 17.0)).collect();
            if case % 5 == 0 {
                v.iter_mut().take(n / 2).for_each(|x| *x = 0.0); // ties at the truncation bound
            }
            v.sort_by(f64::total_cmp);
            let u = [0.0, 0.05, 0.3][case % 3];
            let mut p: Vec<f64> = v.iter().map(|&x| power(&params, u, x)).collect();
            p.sort_by(f64::total_cmp);
            for rank in 1..=n {
                assert_eq!(power_rank(&params, &v, u, rank), p[rank - 1], "case {case} rank {rank}");
            }
        }
    }
}
