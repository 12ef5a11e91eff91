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
    rank_in_runs(pw, v.len(), falling_end(params, v, b2, hold), b2, rank)
}

/// Where power's first (falling) run over the ascending samples `v` ends,
/// for the hold coefficient `hold`: the samples below
/// `v* = 2 hold / (3 k1)` among the `b2` below `v_r` (none when the first
/// is not, the common case, without a search).
pub(super) fn falling_end(params: &Params, v: &[f64], b2: usize, hold: f64) -> usize {
    falling_end_from(v, b2, falling_bound(params, hold), 0)
}

/// `v* = 2 hold / (3 k1)`, below which power falls as the wind grows.
pub(super) fn falling_bound(params: &Params, hold: f64) -> f64 {
    if params.k1 > 0.0 {
        2.0 * hold / (3.0 * params.k1)
    } else {
        f64::INFINITY
    }
}

/// [`falling_end`] for a known `v_star`, searching from `from`, which
/// must not lie past the end (it does not when it is the end for a
/// smaller `v*`). Counted eight samples at a time up to the first eight
/// that are not all below `v*` (all but a light wind's cells have few
/// below it): over ascending `v`, the count of them all.
pub(super) fn falling_end_from(v: &[f64], b2: usize, v_star: f64, from: usize) -> usize {
    if b2 == 0 || v[0] >= v_star {
        return 0;
    }
    let mut below = from;
    for chunk in v[from..b2].chunks(8) {
        let c = count_below(chunk, v_star);
        below += c;
        if c < chunk.len() {
            break;
        }
    }
    below
}

/// How many of the ascending `v` lie below `bound` (their partition
/// point), counted rather than searched: a count over a hundred samples
/// vectorizes, while each step of a binary search waits for the last.
pub(super) fn count_below(v: &[f64], bound: f64) -> usize {
    v.iter().map(|&x| usize::from(x < bound)).sum()
}

/// The `rank`-th smallest (1-based) of `n` values `pw(0..n)` that form
/// three monotone runs, falling on `[0, b1)`, rising on `[b1, b2)` and
/// falling on `[b2, n)`: [`power_rank_split`]'s elimination.
pub(super) fn rank_in_runs(pw: impl Fn(usize) -> f64, n: usize, b1: usize, b2: usize, rank: usize) -> f64 {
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

/// The values at the sorted positions `ranks` (1-based, ascending,
/// distinct) of the `n` finite `values` in three monotone runs, falling
/// on `[0, b1)`, rising on `[b1, b2)` and falling on `[b2, n)`, into `out`
/// (one per rank), read from the two upper runs alone. Each group of
/// neighbouring ranks costs a binary search for how the two runs share
/// its largest rank ([`co_rank`]), then a merge of the
/// two runs downwards from there while both last, and the rest of the
/// group is read off the run left by index (above rated speed the last
/// run is often short). Returns `false`, with `out` to be overwritten, when
/// the first run reaches the smallest rank asked (its largest value, its
/// first, lies above the value found there) or could (it has at least that
/// many values). The values are a sort's (see [`top_ranks`] on equal
/// values).
pub(crate) fn ranks_in_upper_runs(values: &[f64], b1: usize, b2: usize, ranks: &[usize], out: &mut [f64]) -> bool {
    let Some(&rmin) = ranks.first() else { return true };
    if b1 >= rmin {
        return false;
    }
    // Ranks further apart than a search costs in merge steps are found by
    // a search of their own.
    let mut k = 0;
    while k < ranks.len() {
        let mut e = k + 1;
        while e < ranks.len() && ranks[e] - ranks[e - 1] <= MERGE_GAP {
            e += 1;
        }
        merge_upper_runs(values, b1, b2, &ranks[k..e], &mut out[k..e]);
        k = e;
    }
    b1 == 0 || values[0] <= out[0]
}

/// Positions between two ranks beyond which [`ranks_in_upper_runs`] finds
/// the upper one by a search of its own rather than by merging down to it.
const MERGE_GAP: usize = 12;

/// How the smallest `r` values of the two upper runs (the rising one
/// ascending, A[i] = values[b1 + i], and the last one reversed, B[j] =
/// values[n - 1 - j]) split between them: the count `i` taken from A, the
/// fewest of A whose next is not below B's (a branch-free binary search).
fn co_rank(values: &[f64], b1: usize, b2: usize, r: usize) -> usize {
    co_rank_by(|q| values[q], values.len(), b1, b2, r)
}

/// [`co_rank`] of the `n` values `value(0..n)`, each read where the search
/// needs it.
#[inline(always)]
fn co_rank_by(value: impl Fn(usize) -> f64, n: usize, b1: usize, b2: usize, r: usize) -> usize {
    let (la, lb) = (b2 - b1, n - b2);
    let (mut lo, mut hi) = (r.saturating_sub(lb), r.min(la));
    while lo < hi {
        let i = (lo + hi) / 2;
        let below = value(b1 + i) < value(n - (r - i));
        lo = if below { i + 1 } else { lo };
        hi = if below { hi } else { i };
    }
    lo
}

/// [`ranks_in_upper_runs`] of the one rank `rank` (above the first run:
/// `b1 < rank`) over the `n` values `value(0..n)`, each computed only where
/// it is read: the `O(log n)` of [`co_rank`]'s search and one more, rather
/// than all `n` (a UCB run that plans alone, the common case of a
/// stateful forecast's runs, asks one rank). `None` where
/// [`ranks_in_upper_runs`] returns `false`: the first run may reach the
/// rank, and all `n` values are needed.
#[inline(always)]
pub(super) fn upper_rank_by(value: impl Fn(usize) -> f64, n: usize, b1: usize, b2: usize, rank: usize) -> Option<f64> {
    debug_assert!(b1 < rank && rank <= n);
    // `merge_upper_runs` for one rank: its first merge step, or the one
    // run left.
    let r = rank - b1;
    let i = co_rank_by(&value, n, b1, b2, r);
    let j = r - i;
    let found = if i > 0 && j > 0 {
        let (x, y) = (value(b1 + i - 1), value(n - j));
        if x >= y {
            x
        } else {
            y
        }
    } else if i > 0 {
        value(b1 + i - 1)
    } else {
        value(n - j)
    };
    (b1 == 0 || value(0) <= found).then_some(found)
}

/// [`ranks_in_upper_runs`] for one group of ranks, the first run known to
/// lie below the smallest.
fn merge_upper_runs(values: &[f64], b1: usize, b2: usize, ranks: &[usize], out: &mut [f64]) {
    let n = values.len();
    let Some(&rtop) = ranks.last() else { return };
    // The smallest rtop - b1 of the two runs: A[..i] = values[b1..b1 + i]
    // and B[..j] = values[n - j..] reversed; the heads are A[i - 1] and
    // B[j - 1] = values[n - j], the largest of each.
    let r = rtop - b1;
    let mut i = co_rank(values, b1, b2, r);
    let mut j = r - i;
    let mut want = ranks.len();
    let mut pos = rtop;
    while want > 0 && i > 0 && j > 0 {
        let (x, y) = (values[b1 + i - 1], values[n - j]);
        let take_x = x >= y;
        let top = if take_x { x } else { y };
        i -= usize::from(take_x);
        j -= usize::from(!take_x);
        if pos == ranks[want - 1] {
            want -= 1;
            out[want] = top;
        }
        pos -= 1;
    }
    // One run left: the value at position p <= pos is its (pos - p)-th
    // next one (the runs hold pos - b1 values still, rmin - b1 of them at
    // least).
    while want > 0 {
        let skip = pos - ranks[want - 1];
        want -= 1;
        out[want] = if i > 0 { values[b1 + i - 1 - skip] } else { values[n - j + skip] };
    }
}

/// The values at the sorted positions `ranks` (1-based, ascending) of
/// finite `values` in three monotone runs, falling on `[0, b1)`, rising on
/// `[b1, b2)` and falling on `[b2, n)`, into `out` (one per
/// rank): from the two upper runs alone where the first lies below the
/// ranks ([`ranks_in_upper_runs`]), else (light wind) the three runs are
/// merged from the largest value down to the smallest rank asked.
/// Equal finite values are the same bits unless they are zeros of opposite
/// sign, which power never gives (see [`merge_monotone_runs_with`]), so the
/// values are a sort's.
pub(super) fn top_ranks(values: &[f64], b1: usize, b2: usize, ranks: &[usize], out: &mut [f64]) {
    if ranks_in_upper_runs(values, b1, b2, ranks, out) {
        return;
    }
    let n = values.len();
    let (lowest, highest) = (ranks[0], ranks[ranks.len() - 1]);
    if highest < n + 1 - lowest {
        // The ranks lie low: merged from the smallest value up instead
        // (`highest` steps rather than `n + 1 - lowest`).
        return bottom_ranks(values, b1, b2, ranks, out);
    }
    let head = |i: usize, j: usize, l: usize| {
        let x = if i < b1 { values[i] } else { f64::NEG_INFINITY };
        let y = if j > b1 { values[j - 1] } else { f64::NEG_INFINITY };
        let z = if l < n { values[l] } else { f64::NEG_INFINITY };
        (x, y, z)
    };
    // The heads: the falling runs read forwards, the rising one backwards.
    let (mut i, mut j, mut l) = (0, b2, b2);
    let mut want = ranks.len();
    let mut pos = n;
    while want > 0 {
        // Branch-free: which run gives the next value is not predictable.
        let (x, y, z) = head(i, j, l);
        let take_x = x >= y && x >= z;
        let take_y = !take_x && y >= z;
        let top = if take_x {
            x
        } else if take_y {
            y
        } else {
            z
        };
        i += usize::from(take_x);
        j -= usize::from(take_y);
        l += usize::from(!take_x && !take_y);
        if pos == ranks[want - 1] {
            want -= 1;
            out[want] = top;
        }
        pos -= 1;
    }
}

/// [`top_ranks`]'s merge of the three runs from the smallest value up to
/// the largest rank asked (ranks ascending, distinct, at least one): the
/// same values, as equal finite powers are the same bits.
fn bottom_ranks(values: &[f64], b1: usize, b2: usize, ranks: &[usize], out: &mut [f64]) {
    let n = values.len();
    // The heads, each run read in ascending order: the falling runs
    // backwards, the rising one forwards; an exhausted run offers +inf,
    // which is never taken (at most `n` values are).
    let head = |i: usize, j: usize, l: usize| {
        let x = if i > 0 { values[i - 1] } else { f64::INFINITY };
        let y = if j < b2 { values[j] } else { f64::INFINITY };
        let z = if l > b2 { values[l - 1] } else { f64::INFINITY };
        (x, y, z)
    };
    let (mut i, mut j, mut l) = (b1, b1, n);
    let mut want = 0;
    let mut pos = 1;
    while want < ranks.len() {
        // Branch-free, as in `top_ranks`.
        let (x, y, z) = head(i, j, l);
        let take_x = x <= y && x <= z;
        let take_y = !take_x && y <= z;
        let bottom = if take_x {
            x
        } else if take_y {
            y
        } else {
            z
        };
        i -= usize::from(take_x);
        j += usize::from(take_y);
        l -= usize::from(!take_x && !take_y);
        if pos == ranks[want] {
            out[want] = bottom;
            want += 1;
        }
        pos += 1;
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
    use crate::plant::power;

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
    fn top_ranks_and_the_elimination_read_the_sorted_powers() {
        let params = Params::default();
        let mut seed = 5u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut upper, mut with_first_run) = (0, 0);
        let (mut fast_upper, mut three_runs_needed) = (0, 0);
        let (mut from_upper, mut not_from_upper) = (0, 0);
        let (mut bottom_up, mut one_by_one) = (0, 0);
        for case in 0..300 {
            let n = 1 + case % 120;
            let (mu, spread) = (18.0 * next(), 14.0 * next());
            let mut v: Vec<f64> = (0..n).map(|_| (mu + spread * (next() - 0.5)).clamp(0.0, 17.0)).collect();
            v.sort_by(f64::total_cmp);
            let u = [0.0, 0.1, 0.3][case % 3];
            let hold = params.k2 + params.k3 * u;
            let p: Vec<f64> = v.iter().map(|&x| power(&params, u, x, 300.0)).collect();
            let b2 = v.partition_point(|&x| x < params.v_r);
            let b1 = falling_end(&params, &v, b2, hold);
            // From any start at or below the end, the count of every sample
            // below `v*` (a partition point found by a search).
            let whole = v[..b2].partition_point(|&x| x < falling_bound(&params, hold));
            for from in [0, b1 / 2, b1] {
                assert_eq!(falling_end_from(&v, b2, falling_bound(&params, hold), from), whole, "case {case}");
            }
            let mut want = p.clone();
            want.sort_by(f64::total_cmp);
            let ranks: Vec<usize> = (1..=n).filter(|r| (r + case) % 3 != 0 || *r == n).collect();
            let mut got = vec![f64::NAN; ranks.len()];
            top_ranks(&p, b1, b2, &ranks, &mut got);
            // The upper ranks alone: the two upper runs' merge, where it
            // claims to hold, reads the same values.
            let upper_ranks = &ranks[ranks.len() / 2..];
            let mut fast = vec![f64::NAN; upper_ranks.len()];
            if ranks_in_upper_runs(&p, b1, b2, upper_ranks, &mut fast) {
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fast), bits(&got[ranks.len() / 2..]), "case {case}");
                fast_upper += 1;
            } else {
                three_runs_needed += 1;
            }
            if b1 > 0 {
                with_first_run += 1;
            }
            // Any contiguous or scattered subset of the ranks, from the
            // two upper runs, where it claims to hold.
            for sub in [
                &ranks[..],
                &ranks[ranks.len() / 3..],
                &ranks[ranks.len() - 1..],
                &ranks[ranks.len() / 2..ranks.len() / 2 + 1],
            ] {
                let mut part = vec![f64::NAN; sub.len()];
                if ranks_in_upper_runs(&p, b1, b2, sub, &mut part) {
                    for (&r, &g) in sub.iter().zip(&part) {
                        assert_eq!(g.to_bits(), want[r - 1].to_bits(), "case {case} rank {r} of {sub:?}");
                    }
                    from_upper += 1;
                } else {
                    not_from_upper += 1;
                }
            }
            // Low ranks, merged from the bottom up, and single ranks.
            for sub in [&ranks[..1], &ranks[..ranks.len().div_ceil(3)], &ranks[ranks.len() / 4..ranks.len() / 4 + 1]] {
                let mut part = vec![f64::NAN; sub.len()];
                top_ranks(&p, b1, b2, sub, &mut part);
                for (&r, &g) in sub.iter().zip(&part) {
                    assert_eq!(g.to_bits(), want[r - 1].to_bits(), "case {case} rank {r} of {sub:?}");
                }
                bottom_up += usize::from(
                    sub[sub.len() - 1] < n + 1 - sub[0] && !ranks_in_upper_runs(&p, b1, b2, sub, &mut part),
                );
            }
            for (&r, &g) in ranks.iter().zip(&got) {
                assert_eq!(g.to_bits(), want[r - 1].to_bits(), "case {case} rank {r}");
                assert_eq!(rank_in_runs(|q| p[q], n, b1, b2, r).to_bits(), g.to_bits(), "case {case} rank {r}");
                let mut w = [f64::NAN];
                let holds = ranks_in_upper_runs(&p, b1, b2, &[r], &mut w);
                if holds {
                    assert_eq!(w[0].to_bits(), g.to_bits(), "case {case} rank {r}");
                    upper += 1;
                }
                // One rank with each value read where it is needed: the
                // sorted value exactly where the merge holds, else none.
                if b1 < r {
                    let one = upper_rank_by(|q| p[q], n, b1, b2, r);
                    assert_eq!(one.map(f64::to_bits), holds.then(|| g.to_bits()), "case {case} rank {r}");
                    one_by_one += usize::from(one.is_some());
                }
            }
        }
        // Both searches and all three runs were exercised, and the upper
        // runs' merge both held and fell back to the three runs.
        assert!(upper > 1000 && with_first_run > 20, "{upper} {with_first_run}");
        assert!(fast_upper > 100 && three_runs_needed > 5, "{fast_upper} {three_runs_needed}");
        assert!(from_upper > 600 && not_from_upper > 20, "{from_upper} {not_from_upper}");
        assert!(bottom_up > 20, "{bottom_up} merges from the bottom up");
        assert!(one_by_one > 1000, "{one_by_one} single ranks read one by one");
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
