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
//! a sort): a binary search for each group of neighbouring ranks, then a
//! merge of the two upper runs down through the group
//! ([`super::rank::ranks_in_upper_runs`]), or all three runs merged in light wind.

use super::rank::{count_below, falling_bound, falling_end_from, rank_in_runs, top_ranks, upper_rank_by};
use super::{power_rank_split, Evaluator};
use crate::power::{net_at_hold, paper_p1, power_at_hold, Generation};

/// The UCB stage rewards of several ranks on one forecast: for each rank,
/// the `rank`-th smallest power sample of every (lead, move class) that a
/// path from one of the starting gates can take, the ranks of a slot side
/// by side. Reused from epoch to epoch, so that no epoch allocates. The
/// horizon problems of the ranks are solved from them by
/// [`crate::solve::planes`].
#[derive(Debug, Clone, Default)]
pub struct UcbPlanes {
    ranks: Vec<usize>,
    classes: usize,
    /// Rewards at `((s - 1) * classes + class) * ranks + k` for the `k`-th rank.
    values: Vec<f64>,
    /// The one starting gate the planes were filled for, if only one.
    start: Option<usize>,
    /// Which move classes into the gate at hand a path can take.
    needed: Vec<bool>,
    scratch: (Vec<f64>, Vec<f64>, Vec<f64>),
}

impl UcbPlanes {
    /// The 1-based ranks of the planes, ascending and distinct.
    pub fn ranks(&self) -> &[usize] {
        &self.ranks
    }

    /// The move classes of the grid the planes were filled for
    /// ([`Grid::class_count`](crate::grid::Grid::class_count)).
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// The rewards: that of the `k`-th rank of [`UcbPlanes::ranks`] for
    /// lead `s` (1-based) and move class `class` at `((s - 1) * classes +
    /// class) * ranks + k`.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The one starting gate the planes were filled for, if only one.
    pub fn start(&self) -> Option<usize> {
        self.start
    }
}

impl Evaluator<'_> {
    /// Fills `planes` with the UCB rewards of `ranks` (1-based, any order,
    /// repeats allowed) for horizon problems starting at any gate of
    /// `starts`. Relies on the three monotone runs of the paper's power
    /// curve: for the paper's model only, uncapped (a table's or a capped
    /// model's powers have no known runs; its runs take [`Evaluator::rewards`]).
    /// Compiled for the CPU's vector extensions ([`crate::simd`]), the same
    /// bits on every CPU.
    pub fn ucb_planes(&self, ranks: &[usize], starts: &[usize], planes: &mut UcbPlanes) {
        crate::simd::dispatch(Planes { ev: self, ranks, starts, planes });
    }

    /// [`Evaluator::ucb_planes`] for any CPU.
    #[inline(always)]
    fn ucb_planes_portable(&self, ranks: &[usize], starts: &[usize], planes: &mut UcbPlanes) {
        let (grid, forecast, params) = (self.grid, self.forecast, self.params);
        assert!(self.plain_paper(), "UCB planes rely on the paper's uncapped power curve");
        let gen = Generation::Paper { k1: params.k1, v_r: params.v_r };
        let (leads, gates) = (forecast.leads, forecast.gates);
        planes.ranks.clear();
        planes.ranks.extend_from_slice(ranks);
        planes.ranks.sort_unstable();
        planes.ranks.dedup();
        planes.classes = grid.class_count();
        let lanes = planes.ranks.len();
        planes.values.clear();
        planes.values.resize(leads * planes.classes * lanes, f64::NEG_INFINITY);
        planes.start = starts.first().copied().filter(|&a| starts.iter().all(|&b| b == a));
        let (first_lo, first_hi) = (
            starts.iter().copied().min().expect("at least one start"),
            starts.iter().copied().max().expect("at least one start"),
        );
        let UcbPlanes { ranks, classes, values, needed, scratch: (powers, got, p1), .. } = planes;
        got.clear();
        got.resize(ranks.len(), f64::NAN);
        for (s, lo, hi) in grid.origins(first_lo, first_hi, leads) {
            for to in 0..gates {
                // The move classes into `to` from the gates a path reaches
                // in s - 1 moves.
                let reach = grid.reach(to);
                let (first, last) = (lo.max(*reach.start()), hi.min(*reach.end()));
                if first > last {
                    continue;
                }
                let base = grid.flat_class_base(to);
                let lengths = grid.move_classes(to);
                needed.clear();
                needed.resize(lengths.len(), false);
                for from in first..=last {
                    needed[grid.flat_class(from, to).expect("reachable move") - base] = true;
                }
                let v = forecast.samples(s, to);
                // A fold rather than `all`, so that the test vectorizes.
                let finite = v.iter().fold(true, |ok, x| ok & x.is_finite());
                // (Counted, not searched: see `count_below`; samples that are
                // not all finite take a search, as before.)
                let b2 = if finite { count_below(v, params.v_r) } else { v.partition_point(|&x| x < params.v_r) };
                // The generated power of each sample, for every class that
                // merges powers (filled when the first one does).
                let mut p1_ready = false;
                // The classes in order of move length: `v*` grows with the
                // hold coefficient, so each first run's end is searched
                // from the last one's.
                let (mut b1, mut v_star_before) = (0, f64::NEG_INFINITY);
                for (c, &u) in lengths.iter().enumerate() {
                    if !needed[c] {
                        continue;
                    }
                    let slot = (s - 1) * *classes + base + c;
                    let hold = params.k2 + params.k3 * u;
                    let v_star = falling_bound(params, hold);
                    if v_star < v_star_before {
                        b1 = 0;
                    }
                    v_star_before = v_star;
                    b1 = falling_end_from(v, b2, v_star, b1);
                    if !finite {
                        // Not the three runs: as the old paths did, a sort
                        // for a shared evaluator, else the elimination.
                        powers.clear();
                        powers.extend(v.iter().map(|&x| power_at_hold(&gen, hold, x)));
                        powers.sort_unstable_by(f64::total_cmp);
                        for (g, &rank) in got.iter_mut().zip(ranks.iter()) {
                            *g = if self.share { powers[rank - 1] } else { power_rank_split(params, v, b2, u, rank) };
                        }
                    } else if b1 == 0 && b2 == v.len() {
                        // One rising run: the powers are in order already.
                        for (g, &rank) in got.iter_mut().zip(ranks.iter()) {
                            *g = power_at_hold(&gen, hold, v[rank - 1]);
                        }
                    } else {
                        if !p1_ready {
                            p1.resize(v.len(), 0.0);
                            for (o, &x) in p1.iter_mut().zip(v) {
                                *o = paper_p1(params.k1, params.v_r, x);
                            }
                            p1_ready = true;
                        }
                        // One rank: the powers where its search reads
                        // them (the two upper runs' split, else the
                        // elimination over all three runs, `O(log n)`
                        // powers either way), not all of them; several:
                        // all, merged.
                        if let &[rank] = &ranks[..] {
                            let power = |q: usize| net_at_hold(p1[q], hold, v[q]);
                            got[0] = match (b1 < rank).then(|| upper_rank_by(power, v.len(), b1, b2, rank)).flatten() {
                                Some(value) => value,
                                None => rank_in_runs(power, v.len(), b1, b2, rank),
                            };
                        } else {
                            powers.resize(v.len(), 0.0);
                            for ((o, &p), &x) in powers.iter_mut().zip(p1.iter()).zip(v) {
                                *o = net_at_hold(p, hold, x);
                            }
                            top_ranks(powers, b1, b2, ranks, got);
                        }
                    }
                    if let [one] = got[..] {
                        // (Not a call to `memcpy` for one value.)
                        values[slot] = one;
                    } else {
                        values[slot * lanes..(slot + 1) * lanes].copy_from_slice(got);
                    }
                }
            }
        }
    }
}

/// [`Evaluator::ucb_planes`] as a [`crate::simd::Kernel`].
struct Planes<'e, 'a> {
    ev: &'e Evaluator<'a>,
    ranks: &'e [usize],
    starts: &'e [usize],
    planes: &'e mut UcbPlanes,
}

impl crate::simd::Kernel for Planes<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.ev.ucb_planes_portable(self.ranks, self.starts, self.planes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::forecast::{Persistence, Sigma};
    use crate::grid::Grid;
    use crate::sensor::Sensor;
    use crate::simd::{dispatch_at, Level};

    #[test]
    fn planes_are_the_same_bits_at_every_vector_level() {
        let params = Params::default();
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        // Light to strong wind, so that every run of the power curve occurs.
        let readings: Vec<f64> = (0..18).map(|i| 0.3 + 1.1 * i as f64).collect();
        let sigma = Sigma { hh: 0.4, ht: 0.05, tt: 2.5 };
        let mut compared = 0;
        for sensor in [Sensor::Single, Sensor::Multiple, Sensor::Remote] {
            for a_t in [0, 8, 17] {
                let f = Persistence::new(&params, sigma, sensor).forecast(a_t, &readings);
                let ev = Evaluator::new(&params, &grid, &f);
                let many: Vec<usize> = (1..=100).step_by(3).collect();
                for (ranks, starts) in [(&[60][..], &[a_t][..]), (&[1, 50, 99, 100], &[0, 17]), (&many, &[a_t, 5])] {
                    let mut want = UcbPlanes::default();
                    dispatch_at(Level::Portable, Planes { ev: &ev, ranks, starts, planes: &mut want });
                    assert!(want.values().iter().any(|v| v.is_finite()));
                    for level in Level::supported() {
                        let mut got = UcbPlanes::default();
                        dispatch_at(level, Planes { ev: &ev, ranks, starts, planes: &mut got });
                        let bits = |p: &UcbPlanes| p.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&got), bits(&want), "{level:?} {sensor:?} {ranks:?} {starts:?}");
                        compared += got.values().len();
                    }
                }
            }
        }
        assert!(compared > 10_000, "{compared}");
    }
}
