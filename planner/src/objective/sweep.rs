//! The UCB stage rewards of many ranks on one forecast (a UCB alpha sweep's
//! runs that decide on the same forecast): every rank's rewards are laid
//! out side by side, one plane per rank, so that each run's horizon
//! problem reads its rank's plane instead of building a reward table.
//!
//! The values are those of [`Evaluator::rewards`] bit for bit: the
//! `rank`-th smallest power sample of each move class, found among the
//! three monotone runs of the paper's power curve over ascending samples
//! (power is monotone between its extremes `v*` and `v_r`, and adjacent
//! samples differ far beyond rounding, as `rank.rs`'s tests check against
//! a sort), by elimination ([`super::power_rank`]) when few ranks are asked, else by
//! merging the runs from the top down to the smallest rank.

use super::rank::{falling_end, rank_in_runs, rank_in_upper_runs, top_ranks};
use super::{paper_power, paper_powers, power_rank_split, Evaluator};
use crate::grid::Grid;
use crate::power::{power_at_hold, Generation};
use crate::solve::{dp, Plan};

/// The UCB stage rewards of several ranks on one forecast: for each rank,
/// the `rank`-th smallest power sample of every (lead, move class) that a
/// path from one of the starting gates can take. Reused from epoch to
/// epoch, so that no epoch allocates.
#[derive(Debug, Clone, Default)]
pub struct UcbPlanes {
    ranks: Vec<usize>,
    /// Slots per plane: leads x the grid's move classes.
    width: usize,
    classes: usize,
    values: Vec<f64>,
    below_rated: Vec<usize>,
    /// Per destination gate: whether its samples are all finite (2: not known yet).
    finite: Vec<u8>,
    done: Vec<bool>,
    scratch: (Vec<f64>, Vec<f64>),
}

impl UcbPlanes {
    /// The 1-based ranks of the planes, ascending and distinct.
    pub fn ranks(&self) -> &[usize] {
        &self.ranks
    }

    /// The plane of `rank` (one of [`UcbPlanes::ranks`]).
    fn plane(&self, rank: usize) -> &[f64] {
        let k = self.ranks.binary_search(&rank).expect("a rank of the planes");
        &self.values[k * self.width..(k + 1) * self.width]
    }

    /// The exact DP's plan ([`dp::solve`]) of the horizon problem from gate
    /// `start` (one of the starting gates the planes were filled for) with
    /// the UCB rewards of `rank`.
    pub fn plan(&self, grid: &Grid, leads: usize, rank: usize, start: usize) -> Plan {
        let (plane, classes) = (self.plane(rank), self.classes);
        dp::solve_with(grid, leads, start, |s, from, to| {
            plane[(s - 1) * classes + grid.flat_class(from, to).expect("a candidate move is reachable")]
        })
    }
}

impl Evaluator<'_> {
    /// Fills `planes` with the UCB rewards of `ranks` (1-based, any order,
    /// repeats allowed) for horizon problems starting at any gate of
    /// `starts`. Relies on the three monotone runs of the paper's power
    /// curve: for the paper's model only (a table's powers have no known
    /// runs; its runs take [`Evaluator::rewards`]).
    pub fn ucb_planes(&self, ranks: &[usize], starts: &[usize], planes: &mut UcbPlanes) {
        let (grid, forecast, params) = (self.grid, self.forecast, self.params);
        assert!(params.power.is_paper(), "UCB planes rely on the paper's power curve");
        let gen = Generation::Paper { k1: params.k1, v_r: params.v_r };
        let (leads, gates) = (forecast.leads, forecast.gates);
        planes.ranks.clear();
        planes.ranks.extend_from_slice(ranks);
        planes.ranks.sort_unstable();
        planes.ranks.dedup();
        planes.classes = grid.class_count();
        planes.width = leads * planes.classes;
        let width = planes.width;
        let n = forecast.n;
        // A search per rank reads about 2 log2(n) + 3 powers; the merge from
        // the top takes n - (smallest rank) + 1 steps after the n powers
        // (about a third of a search's cost each: they vectorize).
        let search = match planes.ranks.first() {
            Some(&rmin) => {
                let per_rank = 2 * (usize::BITS - n.leading_zeros()) as usize + 3;
                planes.ranks.len() * per_rank <= n - rmin + 1 + n / 3
            }
            None => true,
        };
        planes.values.clear();
        planes.values.resize(planes.ranks.len() * width, f64::NEG_INFINITY);
        planes.below_rated.clear();
        planes.below_rated.resize(gates, usize::MAX);
        let (mut lo, mut hi) = (
            starts.iter().copied().min().expect("at least one start"),
            starts.iter().copied().max().expect("at least one start"),
        );
        for s in 1..=leads {
            if s > 1 {
                (lo, hi) = (*grid.reach(lo).start(), *grid.reach(hi).end());
            }
            planes.done.clear();
            planes.done.resize(planes.classes, false);
            planes.below_rated.fill(usize::MAX);
            planes.finite.clear();
            planes.finite.resize(gates, 2);
            for to in 0..gates {
                let reach = grid.reach(to);
                for from in lo.max(*reach.start())..=hi.min(*reach.end()) {
                    let c = grid.flat_class(from, to).expect("reachable move");
                    if std::mem::replace(&mut planes.done[c], true) {
                        continue;
                    }
                    let slot = (s - 1) * planes.classes + c;
                    let u = grid.move_km(from, to).abs();
                    let v = forecast.samples(s, to);
                    let b2 = &mut planes.below_rated[to];
                    if *b2 == usize::MAX {
                        *b2 = v.partition_point(|&x| x < params.v_r);
                    }
                    let b2 = *b2;
                    let hold = params.k2 + params.k3 * u;
                    let b1 = falling_end(params, v, b2, hold);
                    let got = &mut planes.scratch.1;
                    got.clear();
                    got.resize(planes.ranks.len(), f64::NAN);
                    let finite = &mut planes.finite[to];
                    if *finite == 2 {
                        *finite = u8::from(v.iter().fold(true, |ok, x| ok & x.is_finite()));
                    }
                    if *finite == 0 {
                        // Not the three runs: as the old paths did, a sort
                        // for a shared evaluator, else the elimination.
                        let p = &mut planes.scratch.0;
                        p.clear();
                        p.extend(v.iter().map(|&x| power_at_hold(&gen, hold, x)));
                        p.sort_unstable_by(f64::total_cmp);
                        for (g, &rank) in got.iter_mut().zip(&planes.ranks) {
                            *g = if self.share { p[rank - 1] } else { power_rank_split(params, v, b2, u, rank) };
                        }
                    } else if b1 == 0 && b2 == v.len() {
                        // One rising run: the powers are in order already.
                        for (g, &rank) in got.iter_mut().zip(&planes.ranks) {
                            *g = power_at_hold(&gen, hold, v[rank - 1]);
                        }
                    } else if search {
                        let pw = |q: usize| paper_power(params.k1, params.v_r, hold, v[q]);
                        for (g, &rank) in got.iter_mut().zip(&planes.ranks) {
                            *g = rank_in_upper_runs(pw, v.len(), b1, b2, rank)
                                .unwrap_or_else(|| rank_in_runs(pw, v.len(), b1, b2, rank));
                        }
                    } else {
                        let p = &mut planes.scratch.0;
                        paper_powers(params.k1, params.v_r, hold, v, p);
                        top_ranks(p, b1, b2, &planes.ranks, got);
                    }
                    for (k, &g) in got.iter().enumerate() {
                        planes.values[k * width + slot] = g;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::forecast::{Persistence, Sigma};
    use crate::objective::{ucb_rank, Objective};
    use crate::sensor::Sensor;
    use crate::solve::dp;

    #[test]
    fn planes_plan_as_the_reward_tables_do_for_few_and_many_ranks() {
        let params = Params { samples: 40, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        // Light to strong wind, so that every run of the power curve occurs.
        let readings: Vec<f64> = (0..18).map(|i| 0.5 + 0.95 * i as f64).collect();
        let sigma = Sigma { hh: 0.4, ht: 0.05, tt: 2.5 };
        let forecasts =
            [Sensor::Multiple, Sensor::Single].map(|s| Persistence::new(&params, sigma, s).forecast(9, &readings));
        let few = [0.3, 0.7, 0.7];
        let many: Vec<f64> = (1..=40).map(|k| k as f64 / 40.0).collect();
        for (f, alphas) in forecasts.iter().flat_map(|f| [(f, &few[..]), (f, &many[..])]) {
            let ev = Evaluator::new(&params, &grid, f);
            let ranks: Vec<usize> = alphas.iter().map(|&a| ucb_rank(a, 40)).collect();
            let starts = [0, 9, 17];
            let mut planes = UcbPlanes::default();
            ev.ucb_planes(&ranks, &starts, &mut planes);
            for &alpha in alphas {
                for &start in &starts {
                    let table = ev.rewards(&Objective::Ucb { alpha }, 0.0, start);
                    let want = dp::solve(&grid, &table, start);
                    assert_eq!(planes.plan(&grid, 3, ucb_rank(alpha, 40), start), want, "alpha {alpha} start {start}");
                }
            }
        }
    }
}
