//! Exact backward dynamic programming over gates with the tie rule of
//! METHOD.md section 6: candidates in order of `|move|` ascending, then lower
//! altitude first; a candidate replaces the incumbent only if it is better
//! by more than `1e-9`. The same routine solves the omniscient season.

use super::Plan;
use crate::grid::Grid;
use crate::objective::StageRewards;

/// Margin by which a candidate must beat the incumbent.
pub const TIE_EPS: f64 = 1e-9;

/// Best path over `stages` steps from `start`, with `reward(s, from, to)` for
/// step `s = 1..=stages`. Returns the gates of steps `1..=stages`.
pub fn solve_with(grid: &Grid, stages: usize, start: usize, reward: impl Fn(usize, usize, usize) -> f64) -> Plan {
    solve_core(grid, stages, start, |s, from, to, _| reward(s, from, to))
}

/// [`solve_with`] for rewards that depend on a move only through its flat
/// move class ([`Grid::flat_class`]): `reward(s, class)`.
pub fn solve_by_class(grid: &Grid, stages: usize, start: usize, reward: impl Fn(usize, usize) -> f64) -> Plan {
    solve_core(grid, stages, start, |s, _, _, class| reward(s, class))
}

/// The recursion of [`solve_with`], with `reward(s, from, to, class)`.
fn solve_core(grid: &Grid, stages: usize, start: usize, reward: impl Fn(usize, usize, usize, usize) -> f64) -> Plan {
    let n = grid.len();
    let mut next = vec![0.0; n]; // value-to-go after the last stage
    let mut cur = vec![0.0; n];
    let mut choice = vec![0usize; stages * n];
    let mut tie = false;
    let span = spans(grid, stages, start);
    for s in (1..=stages).rev() {
        let (lo, hi) = span[s - 1];
        for from in lo..=hi {
            let mut best = f64::NEG_INFINITY;
            let mut arg = usize::MAX;
            for (&to, &class) in grid.order(from).iter().zip(grid.order_classes(from)) {
                let v = reward(s, from, to, class) + next[to];
                if arg == usize::MAX || v > best + TIE_EPS {
                    best = v;
                    arg = to;
                } else if s == 1 && (v - best).abs() <= TIE_EPS {
                    tie = true;
                }
            }
            cur[from] = best;
            choice[(s - 1) * n + from] = arg;
        }
        std::mem::swap(&mut cur, &mut next);
    }
    let mut path = Vec::with_capacity(stages);
    let mut at = start;
    for s in 1..=stages {
        at = choice[(s - 1) * n + at];
        path.push(at);
    }
    Plan { path, value: next[start], tie }
}

/// The gates that can be the origin of each stage `s = 1..=stages` of a
/// path from `start`, as `(lo, hi)`. Only gates that a path from `start`
/// reaches in `s - 1` moves can be the origin of stage `s`; the values of
/// the others would feed no reachable gate, so they are not computed (the
/// path, its value and the tie flag are those of the full recursion).
/// Reach sets are intervals containing their gate, so those gates form an
/// interval per stage.
fn spans(grid: &Grid, stages: usize, start: usize) -> Vec<(usize, usize)> {
    grid.origins(start, start, stages).map(|(_, lo, hi)| (lo, hi)).collect()
}

/// One stage of [`first_moves_by_class`] from `from`: into `best`, each
/// table's value over `from`'s candidates in tie-rule order (the first
/// taken, a later one only if better by more than [`TIE_EPS`]), the
/// rewards of the stage's `plane` plus the values to go `next`; with
/// `first`, each table's chosen gate too.
fn best_over_lanes(
    grid: &Grid,
    from: usize,
    lanes: usize,
    plane: &[f64],
    next: &[f64],
    best: &mut [f64],
    mut first: Option<&mut [usize]>,
) {
    fn lane(v: &[f64], i: usize, lanes: usize) -> &[f64] {
        &v[i * lanes..(i + 1) * lanes]
    }
    for (k, (&to, &class)) in grid.order(from).iter().zip(grid.order_classes(from)).enumerate() {
        let (r, to_go) = (lane(plane, class, lanes), lane(next, to, lanes));
        if k == 0 {
            for ((b, &r), &g) in best.iter_mut().zip(r).zip(to_go) {
                *b = r + g;
            }
            if let Some(f) = first.as_deref_mut() {
                f.fill(to);
            }
            continue;
        }
        match first.as_deref_mut() {
            None => {
                for ((b, &r), &g) in best.iter_mut().zip(r).zip(to_go) {
                    let v = r + g;
                    *b = if v > *b + TIE_EPS { v } else { *b };
                }
            }
            Some(f) => {
                for (((b, f), &r), &g) in best.iter_mut().zip(f.iter_mut()).zip(r).zip(to_go) {
                    let v = r + g;
                    let better = v > *b + TIE_EPS;
                    *b = if better { v } else { *b };
                    *f = if better { to } else { *f };
                }
            }
        }
    }
}

/// Buffers of [`first_moves_by_class`], kept by the caller.
#[derive(Debug, Clone, Default)]
pub struct LaneScratch {
    next: Vec<f64>,
    cur: Vec<f64>,
    best: Vec<f64>,
}

/// The first move of [`solve_by_class`]'s path for `lanes` reward tables
/// at once, side by side: the reward of class `c` at step `s` in table
/// `k` is `rewards[((s - 1) * classes + c) * lanes + k]`. Each table's
/// recursion is [`solve_by_class`]'s, with the same operations in the same
/// order and the same tie rule, so each first move is its path's first
/// gate; the tables share the loops, which run over them side by side
/// (and vectorize). Writes `first[k]` for each table.
#[allow(clippy::too_many_arguments)] // the layout of the tables is part of the call
pub fn first_moves_by_class(
    grid: &Grid,
    stages: usize,
    start: usize,
    classes: usize,
    lanes: usize,
    rewards: &[f64],
    scratch: &mut LaneScratch,
    first: &mut [usize],
) {
    let n = grid.len();
    let LaneScratch { next, cur, best } = scratch;
    next.clear();
    next.resize(n * lanes, 0.0);
    cur.clear();
    cur.resize(n * lanes, 0.0);
    best.clear();
    best.resize(lanes, 0.0);
    let span = spans(grid, stages, start);
    // Stages after the first need only their values: the first move is
    // stage 1's choice from `start`.
    for s in (2..=stages).rev() {
        let (lo, hi) = span[s - 1];
        let plane = &rewards[(s - 1) * classes * lanes..s * classes * lanes];
        for from in lo..=hi {
            let best = &mut cur[from * lanes..(from + 1) * lanes];
            best_over_lanes(grid, from, lanes, plane, next, best, None);
        }
        std::mem::swap(cur, next);
    }
    best_over_lanes(grid, start, lanes, &rewards[..classes * lanes], next, best, Some(&mut first[..lanes]));
}

/// Solves the horizon problem over a stage-reward table.
pub fn solve(grid: &Grid, rewards: &StageRewards, start: usize) -> Plan {
    solve_with(grid, rewards.leads, start, |s, from, to| rewards.get(s, from, to))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use proptest::prelude::*;

    fn grid(n: usize, step_m: f64, max_move_m: f64) -> Grid {
        let heights: Vec<f64> = (0..n).map(|i| 150.0 + step_m * i as f64).collect();
        let params =
            Params { h_max: 150.0 + step_m * (n - 1) as f64, r_max: max_move_m / 30_000.0, ..Params::default() };
        Grid::new(&heights, &params).unwrap()
    }

    /// Enumerates every path, visiting moves in tie-rule order at each step.
    fn brute(grid: &Grid, r: &StageRewards, start: usize) -> (f64, Vec<Vec<usize>>) {
        fn rec(
            grid: &Grid,
            r: &StageRewards,
            s: usize,
            at: usize,
            acc: f64,
            path: &mut Vec<usize>,
            all: &mut Vec<(f64, Vec<usize>)>,
        ) {
            if s > r.leads {
                all.push((acc, path.clone()));
                return;
            }
            for &to in grid.order(at) {
                path.push(to);
                rec(grid, r, s + 1, to, acc + r.get(s, at, to), path, all);
                path.pop();
            }
        }
        let mut all = Vec::new();
        rec(grid, r, 1, start, 0.0, &mut Vec::new(), &mut all);
        let best = all.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max);
        let optimal = all.into_iter().filter(|x| x.0 >= best - 1e-6).map(|x| x.1).collect();
        (best, optimal)
    }

    fn table(grid: &Grid, leads: usize, values: &[f64]) -> StageRewards {
        let n = grid.len();
        let mut r = StageRewards::new(leads, n);
        let mut it = values.iter().cycle();
        for s in 1..=leads {
            for to in 0..n {
                for from in grid.reach(to) {
                    r.set(s, from, to, *it.next().unwrap());
                }
            }
        }
        r
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha, ..ProptestConfig::default() })]
        #[test]
        fn dp_equals_brute_force(n in 2usize..7, leads in 1usize..4, reach in 1usize..3, start_pick in 0usize..7,
                                 values in proptest::collection::vec(-10.0f64..10.0, 1..60)) {
            let g = grid(n, 50.0, 50.0 * reach as f64);
            let start = start_pick % n;
            let r = table(&g, leads, &values);
            let plan = solve(&g, &r, start);
            let (best, optimal) = brute(&g, &r, start);
            prop_assert!((plan.value - best).abs() < 1e-9);
            let path_value: f64 = plan.path.iter().enumerate().fold((0.0, start), |(acc, at), (k, &to)| (acc + r.get(k + 1, at, to), to)).0;
            prop_assert!((path_value - best).abs() < 1e-9);
            prop_assert!(optimal.contains(&plan.path));
        }

        #[test]
        fn dp_follows_the_tie_rule_on_integer_rewards(n in 2usize..6, leads in 1usize..3, values in proptest::collection::vec(0i32..3, 1..40)) {
            // Integer rewards make exact ties common; the first optimal path in
            // brute-force (tie-rule) order must win at the first step.
            let g = grid(n, 50.0, 100.0);
            let vals: Vec<f64> = values.iter().map(|&v| v as f64).collect();
            let r = table(&g, leads, &vals);
            let plan = solve(&g, &r, 0);
            let (_, optimal) = brute(&g, &r, 0);
            prop_assert_eq!(plan.path[0], optimal[0][0]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha, ..ProptestConfig::default() })]
        #[test]
        fn lanes_give_each_tables_first_move(n in 2usize..9, leads in 1usize..4, reach in 1usize..4, start_pick in 0usize..9,
                                             lanes in 1usize..7, values in proptest::collection::vec(0i32..4, 1..200),
                                             scale in prop_oneof![Just(1.0), Just(1e-10), Just(0.3)]) {
            // Small integers (scaled) make exact ties and ties within the
            // margin common, so the tie rule decides many first moves.
            let g = grid(n, 50.0, 50.0 * reach as f64);
            let start = start_pick % n;
            let classes = g.class_count();
            let rewards: Vec<f64> = (0..leads * classes * lanes).map(|i| values[i % values.len()] as f64 * scale).collect();
            let mut first = vec![usize::MAX; lanes];
            first_moves_by_class(&g, leads, start, classes, lanes, &rewards, &mut LaneScratch::default(), &mut first);
            for (k, &got) in first.iter().enumerate() {
                let plan = solve_by_class(&g, leads, start, |s, c| rewards[((s - 1) * classes + c) * lanes + k]);
                // The same recursion through the table API.
                let mut r = StageRewards::new(leads, n);
                for s in 1..=leads {
                    for to in 0..n {
                        for from in g.reach(to) {
                            r.set(s, from, to, rewards[((s - 1) * classes + g.flat_class(from, to).unwrap()) * lanes + k]);
                        }
                    }
                }
                prop_assert_eq!(&plan, &solve(&g, &r, start));
                prop_assert_eq!(got, plan.path[0], "lane {}", k);
            }
        }
    }

    #[test]
    fn tie_rule_by_hand() {
        let g = grid(5, 50.0, 100.0);
        // All rewards equal: stay put.
        let r = table(&g, 2, &[1.0]);
        let p = solve(&g, &r, 2);
        assert_eq!(p.path, vec![2, 2]);
        assert!(p.tie);
        // Going up or down one gate equally good, better than staying: lower first.
        let mut r = StageRewards::new(1, 5);
        for to in g.reach(2) {
            r.set(1, 2, to, if to == 1 || to == 3 { 5.0 } else { 0.0 });
        }
        assert_eq!(solve(&g, &r, 2).path, vec![1]);
        // Better by less than 1e-9 does not replace the incumbent.
        r.set(1, 2, 3, 5.0 + 1e-10);
        assert_eq!(solve(&g, &r, 2).path, vec![1]);
        r.set(1, 2, 3, 5.0 + 1e-8);
        assert_eq!(solve(&g, &r, 2).path, vec![3]);
        assert!(!solve(&g, &r, 2).tie);
    }
}
