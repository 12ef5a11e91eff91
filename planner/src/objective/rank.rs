//! Order statistics of the net power over forecast samples, for UCB: the
//! samples split into three monotone runs of power, so one rank is found with
//! `O(log n)` power evaluations, and all of them by merging the runs.

use crate::config::Params;
use crate::power::{power_at_hold, Generation};

/// The `rank`-th smallest (1-based) net power `p(u, v)` of the paper's model
/// (METHOD.md section 2) over ascending wind samples `v`, without computing
/// them all (a table's power has no such known runs: the objectives select
/// its rank instead). Power falls below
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
    let gen = Generation::Paper { k1: params.k1, v_r: params.v_r };
    let pw = |q: usize| power_at_hold(&gen, hold, v[q]);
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
    merge_monotone_runs_with(values, out, &mut Vec::new());
}

/// [`merge_monotone_runs`] with a scratch buffer kept by the caller. The
/// two falling runs are reversed into `scratch`; the three ascending runs
/// are merged while all three last, then the two left, then the last one is
/// copied: power's runs interleave only over short stretches, so the
/// branches are well predicted. Values that are not all finite are sorted
/// instead. Two finite values that compare equal are the same bits unless
/// they are zeros of opposite sign, which power never gives (`k1 v^3 -
/// hold v^2` at `v = 0` is `+0`), so the output is a sort's whichever of
/// equal values is taken first.
pub(super) fn merge_monotone_runs_with(values: &[f64], out: &mut [f64], scratch: &mut Vec<f64>) {
    let n = values.len();
    // A fold rather than `all`, so that the test vectorizes.
    let finite = values.iter().fold(true, |ok, v| ok & v.is_finite());
    let runs = if finite { three_runs(values) } else { None };
    let Some((b1, b2)) = runs else {
        out.copy_from_slice(values);
        out.sort_unstable_by(f64::total_cmp);
        return;
    };
    if b1 <= 1 && b2 == n {
        // values[0] < values[1] <= ... (a falling run of one, then rising): sorted.
        out.copy_from_slice(values);
        return;
    }
    scratch.clear();
    scratch.extend(values[..b1].iter().rev());
    scratch.extend(values[b2..].iter().rev());
    let (x, z) = scratch.split_at(b1);
    let y = &values[b1..b2];
    let (mut i, mut j, mut l, mut o) = (0, 0, 0, 0);
    while i < x.len() && j < y.len() && l < z.len() {
        let (a, b, c) = (x[i], y[j], z[l]);
        out[o] = if a <= b && a <= c {
            i += 1;
            a
        } else if b <= c {
            j += 1;
            b
        } else {
            l += 1;
            c
        };
        o += 1;
    }
    let rest: [&[f64]; 3] = [&x[i..], &y[j..], &z[l..]];
    let mut left = rest.iter().filter(|r| !r.is_empty());
    match (left.next(), left.next()) {
        (Some(p), Some(q)) => merge_two(p, q, &mut out[o..]),
        (Some(p), None) => out[o..].copy_from_slice(p),
        _ => {}
    }
}

/// Merges two ascending runs into `out` (of their total length).
fn merge_two(p: &[f64], q: &[f64], out: &mut [f64]) {
    let (mut i, mut j) = (0, 0);
    for o in out.iter_mut() {
        *o = if j >= q.len() || (i < p.len() && p[i] <= q[j]) {
            i += 1;
            p[i - 1]
        } else {
            j += 1;
            q[j - 1]
        };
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
            vec![2.0, f64::INFINITY, 1.0],
            vec![0.5, 1.0, 3.0, 2.0],
            vec![1.0, 2.0, 3.0],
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
    fn merge_sorts_powers_over_sorted_samples_bit_for_bit() {
        // Power over ascending samples falls, rises, falls: the merge must
        // give exactly a sort's output, whichever runs are present.
        let params = Params::default();
        let mut seed = 11u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut scratch = Vec::new();
        for case in 0..400 {
            let n = 1 + case % 120;
            let (mu, spread) = (18.0 * next(), 12.0 * next());
            let mut v: Vec<f64> = (0..n).map(|_| (mu + spread * (next() - 0.5)).clamp(0.0, 17.0)).collect();
            v.sort_by(f64::total_cmp);
            let u = [0.0, 0.1, 0.3][case % 3];
            let p: Vec<f64> = v.iter().map(|&x| power(&params, u, x, 300.0)).collect();
            let mut want = p.clone();
            want.sort_by(f64::total_cmp);
            let mut got = vec![f64::NAN; n];
            merge_monotone_runs_with(&p, &mut got, &mut scratch);
            assert_eq!(
                got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "case {case}"
            );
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
            let mut p: Vec<f64> = v.iter().map(|&x| power(&params, u, x, 300.0)).collect();
            p.sort_by(f64::total_cmp);
            for rank in 1..=n {
                assert_eq!(power_rank(&params, &v, u, rank), p[rank - 1], "case {case} rank {rank}");
            }
        }
    }
}
