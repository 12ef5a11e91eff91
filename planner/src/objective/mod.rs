//! Control objectives (METHOD.md section 5): the stage reward of each move
//! at each lead, computed from one forecast's samples.
//!
//! [`Evaluator`] does the work that every objective shares once per forecast
//! (sample means, and the sorted power samples of each move length), so that
//! many runs that see the same forecast (a UCB alpha sweep) pay for it once.

use crate::config::Params;
use crate::floatkey::BitsMap;
use crate::forecast::Forecast;
use crate::grid::Grid;
use crate::names::NameError;
use crate::plant::generation;
use crate::power::{cap_p1, net_at_hold, paper_p1};
use serde::{Deserialize, Serialize};
use std::cell::{OnceCell, RefCell};
use std::fmt;
use std::rc::Rc;
use std::str::FromStr;

mod rank;
mod sweep;
pub use rank::{merge_monotone_runs, power_rank};
use rank::{merge_monotone_runs_with, power_rank_split};
pub use sweep::UcbPlanes;

/// What the planner maximizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "objective", rename_all = "snake_case")]
pub enum Objective {
    /// Expected net power (EE).
    ExpectedEnergy,
    /// Upper confidence bound: the `alpha` quantile of net power (UCB).
    Ucb {
        /// Quantile level in `(0, 1]`.
        alpha: f64,
    },
    /// Log-probability that net power beats the current hold power (PI).
    ProbabilityOfImprovement,
}

impl Objective {
    /// Short name used in files and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::ExpectedEnergy => "expected_energy",
            Objective::Ucb { .. } => "ucb",
            Objective::ProbabilityOfImprovement => "probability_of_improvement",
        }
    }

    /// Checks `alpha` for UCB.
    pub fn validate(&self) -> Result<(), crate::ConfigError> {
        match *self {
            Objective::Ucb { alpha } if !(alpha > 0.0 && alpha <= 1.0) => {
                Err(crate::ConfigError::Invalid { name: "alpha", value: alpha, reason: "must lie in (0, 1]" })
            }
            _ => Ok(()),
        }
    }

    /// Parses `expected-energy`/`ee`, `ucb` (needs `alpha`), `probability-of-improvement`/`pi`.
    pub fn parse(name: &str, alpha: Option<f64>) -> Result<Objective, NameError> {
        let o = match name.replace('-', "_").as_str() {
            "expected_energy" | "ee" => Objective::ExpectedEnergy,
            "ucb" => Objective::Ucb { alpha: alpha.ok_or(NameError::MissingAlpha)? },
            "probability_of_improvement" | "pi" => Objective::ProbabilityOfImprovement,
            _ => {
                return Err(NameError::Unknown {
                    what: "objective",
                    text: name.to_string(),
                    expected: "expected-energy, ucb or probability-of-improvement",
                })
            }
        };
        o.validate()?;
        Ok(o)
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Objective::Ucb { alpha } => write!(f, "ucb({alpha:.2})"),
            o => f.write_str(o.name()),
        }
    }
}

impl FromStr for Objective {
    type Err = NameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.split_once(':') {
            Some((name, a)) => {
                let bad = || NameError::NotANumber { what: "alpha", text: a.to_string(), given: s.to_string() };
                Objective::parse(name, Some(a.parse().map_err(|_| bad())?))
            }
            None => Objective::parse(s, None),
        }
    }
}

/// The paper's net power `k1 min(v, v_r)^3 - hold v^2` ([`power_at_hold`]
/// of [`crate::power::Generation::Paper`], the same bits), for loops in which the power
/// model is known, without its dispatch.
#[inline(always)]
pub(crate) fn paper_power(k1: f64, v_r: f64, hold: f64, v: f64) -> f64 {
    net_at_hold(paper_p1(k1, v_r, v), hold, v)
}

/// [`paper_power`] of every sample into `out`: a loop without the power
/// model's dispatch, which the compiler vectorizes.
pub(crate) fn paper_powers(k1: f64, v_r: f64, hold: f64, v: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.extend(v.iter().map(|&x| paper_power(k1, v_r, hold, x)));
}

/// 1-based rank of the UCB quantile: `ceil(alpha * n - 1e-9)` clamped to `1..n`.
pub fn ucb_rank(alpha: f64, n: usize) -> usize {
    ((alpha * n as f64 - 1e-9).ceil() as i64).clamp(1, n as i64) as usize
}

/// Stage rewards `g_s(from -> to)` for leads `s = 1..T`.
#[derive(Debug, Clone, PartialEq)]
pub struct StageRewards {
    /// Horizon `T`.
    pub leads: usize,
    /// Number of operating gates.
    pub gates: usize,
    g: Vec<f64>,
}

impl StageRewards {
    /// A table filled with `NEG_INFINITY` (every move infeasible).
    pub fn new(leads: usize, gates: usize) -> StageRewards {
        StageRewards { leads, gates, g: vec![f64::NEG_INFINITY; leads * gates * gates] }
    }

    /// Reward of the move `from -> to` at lead `s` (1-based); `NEG_INFINITY`
    /// when the move is not feasible.
    #[inline]
    pub fn get(&self, s: usize, from: usize, to: usize) -> f64 {
        self.g[((s - 1) * self.gates + to) * self.gates + from]
    }

    /// Sets the reward of `from -> to` at lead `s`.
    #[inline]
    pub fn set(&mut self, s: usize, from: usize, to: usize, value: f64) {
        self.g[((s - 1) * self.gates + to) * self.gates + from] = value;
    }
}

/// Sorted power samples by `(mu, sigma, |u|)` of the forecast cell and the
/// move, and with a table the cell's height (a table's power depends on it;
/// the paper's does not, so its key leaves the height out and equal cells of
/// any gates share): the samples of a cell depend only on its `(mu, sigma)`
/// (for one forecaster), so the evaluators of one epoch's forecasts, which differ at
/// some gates and agree at others, share the sorting of the others. One
/// cache serves one forecaster and one set of parameters; clear it at each
/// epoch to bound its memory.
#[derive(Debug, Default)]
pub struct PowerCache {
    /// By `(mu, sigma, |u|, height, cap)`: the cap of the evaluator's
    /// epoch too (METHOD.md 14), so that no sorted powers of one cap are
    /// read under another.
    map: BitsMap<SortedKey, Rc<[f64]>>,
}

/// The bits of a [`PowerCache`] key: `(mu, sigma, |u|, height, cap)`.
type SortedKey = (u64, u64, u64, u64, u64);

impl PowerCache {
    /// Forgets every sorted array.
    pub fn clear(&mut self) {
        self.map.clear();
    }
}

/// The sums over a forecast cell's samples of `p1 - p2` and of `V^2` (the
/// expected-energy objective's), by the cell's `(mu, sigma)`: for one
/// forecaster and the paper's power model they depend on nothing else, so
/// a run kept over many epochs finds most of them again (winds recorded to
/// 0.01 m/s recur). One cache serves one forecaster and one set of
/// parameters; clear it with the samples it was computed from.
#[derive(Debug, Clone, Default)]
pub struct MeanCache {
    map: BitsMap<(u64, u64), (f64, f64)>,
}

impl MeanCache {
    /// Forgets every sum.
    pub fn clear(&mut self) {
        self.map.clear();
    }
}

/// Shared per-forecast work for the objectives.
pub struct Evaluator<'a> {
    params: &'a Params,
    grid: &'a Grid,
    forecast: &'a Forecast,
    /// Per (lead, gate): mean of `p1 - p2` and of `V^2` over the samples,
    /// computed on first use (UCB and PI never need them).
    means: OnceCell<(Vec<f64>, Vec<f64>)>,
    /// With a table: `P_gen` at every forecast sample, laid out as the
    /// samples are, computed on first use. A move's powers differ from it
    /// only by their hold cost, so each sample's table lookup (a search for
    /// its row and three interpolations) is done once, not once per move.
    gens: OnceCell<Vec<f64>>,
    sorted: OnceCell<Vec<OnceCell<Rc<[f64]>>>>,
    share: bool,
    cache: Option<&'a RefCell<PowerCache>>,
    mean_cache: Option<&'a RefCell<MeanCache>>,
    /// The export limit the horizon is planned with (kW, METHOD.md 14):
    /// every sample's generated power is capped by it; `+inf` for none.
    cap: f64,
}

impl<'a> Evaluator<'a> {
    /// Prepares the evaluation of one forecast.
    pub fn new(params: &'a Params, grid: &'a Grid, forecast: &'a Forecast) -> Evaluator<'a> {
        Evaluator {
            params,
            grid,
            forecast,
            means: OnceCell::new(),
            gens: OnceCell::new(),
            sorted: OnceCell::new(),
            share: false,
            cache: None,
            mean_cache: None,
            cap: f64::INFINITY,
        }
    }

    /// The same evaluator planning under the export limit `cap` (kW;
    /// `+inf` for none, METHOD.md 14): every sample's generated power is
    /// `min(P_gen, cap)` before an objective averages, ranks or counts it.
    pub fn with_cap(mut self, cap: f64) -> Evaluator<'a> {
        self.cap = cap;
        self
    }

    /// The export limit the rewards are computed under (kW; `+inf` for none).
    pub fn cap(&self) -> f64 {
        self.cap
    }

    /// Whether the power is the paper's, uncapped: the form whose
    /// monotone runs and `(mu, sigma)`-keyed sums the fast paths rely on.
    fn plain_paper(&self) -> bool {
        self.params.power.is_paper() && self.cap == f64::INFINITY
    }

    /// The same evaluator, taking and leaving its cells' sample means in
    /// `cache` (the forecaster's and parameters' of this evaluator), for
    /// the paper's power model, whose means depend on the cell's `(mu,
    /// sigma)` alone (a table's also depend on the height).
    pub fn with_means(mut self, cache: &'a RefCell<MeanCache>) -> Evaluator<'a> {
        self.mean_cache = Some(cache);
        self
    }

    fn means(&self) -> &(Vec<f64>, Vec<f64>) {
        self.means.get_or_init(|| {
            let (params, forecast, heights) = (self.params, self.forecast, self.grid.heights_m());
            let cells = forecast.leads * forecast.gates;
            let mut gen = Vec::with_capacity(cells);
            let mut v2 = Vec::with_capacity(cells);
            let inv_n = 1.0 / forecast.n as f64;
            let cache = self.mean_cache.filter(|_| self.plain_paper());
            let cap = self.cap;
            for s in 1..=forecast.leads {
                for (i, &h) in heights.iter().enumerate().take(forecast.gates) {
                    let sums = || {
                        let (mut a, mut b) = (0.0, 0.0);
                        let p1 = generation(params, h);
                        for &v in forecast.samples(s, i) {
                            a += net_at_hold(cap_p1(p1.p1(v), cap), params.k2, v);
                            b += v * v;
                        }
                        (a, b)
                    };
                    let (a, b) = match cache {
                        None => sums(),
                        Some(cache) => {
                            let key = (forecast.mean(s, i).to_bits(), forecast.std(s, i).to_bits());
                            let hit = cache.borrow().map.get(&key).copied();
                            hit.unwrap_or_else(|| {
                                let got = sums();
                                cache.borrow_mut().map.insert(key, got);
                                got
                            })
                        }
                    };
                    gen.push(a * inv_n);
                    v2.push(b * inv_n);
                }
            }
            (gen, v2)
        })
    }

    /// Marks the evaluator as shared by several runs (a UCB sweep): UCB then
    /// sorts each move class's power samples once for every rank asked,
    /// instead of selecting one rank per query. Both give the same values.
    pub fn shared(mut self) -> Evaluator<'a> {
        self.share = true;
        self
    }

    /// [`Evaluator::shared`], taking and leaving sorted power samples in
    /// `cache` (the forecaster's and parameters' of this evaluator): equal
    /// cells of other forecasts of the epoch are sorted once.
    pub fn shared_with(mut self, cache: &'a RefCell<PowerCache>) -> Evaluator<'a> {
        self.share = true;
        self.cache = Some(cache);
        self
    }

    /// The parameters the statistics were computed with.
    pub fn params(&self) -> &Params {
        self.params
    }

    /// The operating gates.
    pub fn grid(&self) -> &'a Grid {
        self.grid
    }

    /// The forecast evaluated.
    pub fn forecast(&self) -> &Forecast {
        self.forecast
    }

    /// Expected `p1 - p2` (kW) at lead `s`, gate `i`.
    #[inline]
    pub fn expected_gen(&self, s: usize, i: usize) -> f64 {
        self.means().0[(s - 1) * self.forecast.gates + i]
    }

    /// Expected `V^2` (m^2/s^2) at lead `s`, gate `i`.
    #[inline]
    pub fn expected_v2(&self, s: usize, i: usize) -> f64 {
        self.means().1[(s - 1) * self.forecast.gates + i]
    }

    /// Power samples of the move class `class` (flat index) at lead `s`,
    /// computed from the destination's forecast samples.
    fn powers_into(&self, s: usize, to: usize, u: f64, out: &mut Vec<f64>) {
        let hold = self.params.k2 + self.params.k3 * u;
        let samples = self.forecast.samples(s, to);
        if self.plain_paper() {
            return paper_powers(self.params.k1, self.params.v_r, hold, samples, out);
        }
        out.clear();
        // power_at_hold with the capped p1(v) looked up once per forecast
        let at = ((s - 1) * self.forecast.gates + to) * self.forecast.n;
        let p1 = &self.table_gens()[at..at + samples.len()];
        out.extend(p1.iter().zip(samples).map(|(&p1, &v)| net_at_hold(p1, hold, v)));
    }

    /// The `gens` of a table or of a capped model: `min(P_gen, cap)` at
    /// every sample, leads x gates x samples.
    fn table_gens(&self) -> &[f64] {
        self.gens.get_or_init(|| {
            let (forecast, heights) = (self.forecast, self.grid.heights_m());
            let mut out = Vec::with_capacity(forecast.leads * forecast.gates * forecast.n);
            for s in 1..=forecast.leads {
                for (i, &h) in heights.iter().enumerate().take(forecast.gates) {
                    let gen = generation(self.params, h);
                    out.extend(forecast.samples(s, i).iter().map(|&v| cap_p1(gen.p1(v), self.cap)));
                }
            }
            out
        })
    }

    /// Sorted power samples of move `from -> to` at lead `s`, computed once
    /// per (lead, destination, move length) and shared by every later query
    /// (and, with a [`PowerCache`], by the other forecasts of the epoch).
    fn sorted_for(&self, s: usize, from: usize, to: usize, scratch: &mut (Vec<f64>, Vec<f64>)) -> &[f64] {
        let class = self.grid.flat_class(from, to).expect("reachable move");
        let cells = self
            .sorted
            .get_or_init(|| (0..self.forecast.leads * self.grid.class_count()).map(|_| OnceCell::new()).collect());
        cells[(s - 1) * self.grid.class_count() + class].get_or_init(|| {
            let u = self.grid.move_km(from, to).abs();
            let mut sort = || {
                let (powers, merge) = &mut *scratch;
                self.powers_into(s, to, u, powers);
                let mut out: Rc<[f64]> = std::iter::repeat_n(0.0, powers.len()).collect();
                let fresh = Rc::get_mut(&mut out).expect("a new Rc is unique");
                if self.plain_paper() {
                    merge_monotone_runs_with(powers, fresh, merge);
                } else {
                    // A table's (or a capped) power over ascending speeds has no known runs.
                    fresh.copy_from_slice(powers);
                    fresh.sort_unstable_by(f64::total_cmp);
                }
                out
            };
            match self.cache {
                None => sort(),
                Some(cache) => {
                    let (mu, sd) = (self.forecast.mean(s, to), self.forecast.std(s, to));
                    let h = if self.params.power.is_paper() { 0 } else { self.grid.heights_m()[to].to_bits() };
                    let key = (mu.to_bits(), sd.to_bits(), u.to_bits(), h, self.cap.to_bits());
                    if let Some(hit) = cache.borrow().map.get(&key) {
                        return Rc::clone(hit);
                    }
                    let sorted = sort();
                    cache.borrow_mut().map.insert(key, Rc::clone(&sorted));
                    sorted
                }
            }
        })
    }

    /// Shared UCB's stage rewards at 1-based `rank`: the rank-th of each
    /// move class's sorted powers, for the moves that [`Evaluator::rewards`]
    /// fills (from gates reachable from `start`), in the same order.
    fn ucb_sorted_rewards(
        &self,
        rank: usize,
        start: usize,
        out: &mut StageRewards,
        scratch: &mut (Vec<f64>, Vec<f64>),
    ) {
        for (s, lo, hi) in self.grid.origins(start, start, self.forecast.leads) {
            for to in 0..self.forecast.gates {
                let reach = self.grid.reach(to);
                for from in lo.max(*reach.start())..=hi.min(*reach.end()) {
                    let g = self.sorted_for(s, from, to, scratch)[rank - 1];
                    out.set(s, from, to, g);
                }
            }
        }
    }

    /// Expected energy's stage rewards `E[p1 - p2] - k3 |u| E[V^2]` of the
    /// moves that [`Evaluator::rewards`] fills (from gates reachable from
    /// `start`), each cell's two means read once for all its moves.
    fn expected_energy_rewards(&self, start: usize, out: &mut StageRewards) {
        let (gen, v2) = self.means();
        let (grid, k3, gates) = (self.grid, self.params.k3, self.forecast.gates);
        for (s, lo, hi) in grid.origins(start, start, self.forecast.leads) {
            for to in 0..gates {
                let (g, w) = (gen[(s - 1) * gates + to], v2[(s - 1) * gates + to]);
                let reach = grid.reach(to);
                for from in lo.max(*reach.start())..=hi.min(*reach.end()) {
                    let u = grid.move_km(from, to).abs();
                    out.set(s, from, to, g - k3 * u * w);
                }
            }
        }
    }

    /// The stage rewards of `objective` for a horizon problem starting at gate
    /// `start` (moves from gates no path from `start` reaches are left
    /// infeasible); `p_ref`
    /// is the hold power at the current reading, `p(0, X_t(a_t))` (PI only).
    pub fn rewards(&self, objective: &Objective, p_ref: f64, start: usize) -> StageRewards {
        let (leads, gates, n) = (self.forecast.leads, self.forecast.gates, self.forecast.n);
        let mut out = StageRewards::new(leads, gates);
        let rank = match objective {
            Objective::Ucb { alpha } => ucb_rank(*alpha, n),
            _ => 0,
        };
        if let Objective::ExpectedEnergy = objective {
            self.expected_energy_rewards(start, &mut out);
            return out;
        }
        let mut scratch = (Vec::with_capacity(n), Vec::with_capacity(n));
        if rank > 0 && self.share {
            self.ucb_sorted_rewards(rank, start, &mut out, &mut scratch);
            return out;
        }
        // UCB and PI depend on the move only through its length: evaluate
        // each (lead, destination, move length) class once.
        let classes = self.grid.class_count();
        let mut memo = vec![f64::NAN; leads * classes];
        // Samples below rated speed, per (lead, destination): shared by its move classes.
        let mut below_rated = vec![usize::MAX; leads * gates];
        // Only moves from gates reachable from `start` in s - 1 moves can
        // lie on a path; the others stay infeasible.
        // Reach sets are intervals containing their gate, so the gates
        // reachable in s - 1 moves form the interval [lo, hi].
        for (s, lo, hi) in self.grid.origins(start, start, leads) {
            for to in 0..gates {
                for from in self.grid.reach(to) {
                    if from < lo || from > hi {
                        continue;
                    }
                    let g = match objective {
                        Objective::ExpectedEnergy => unreachable!("expected energy returned above"),
                        _ => {
                            let c = (s - 1) * classes + self.grid.flat_class(from, to).expect("reachable");
                            if memo[c].is_nan() {
                                memo[c] = if let (Objective::Ucb { .. }, false) = (objective, self.plain_paper()) {
                                    // A table or a cap: select the rank among the powers.
                                    let powers = &mut scratch.0;
                                    self.powers_into(s, to, self.grid.move_km(from, to).abs(), powers);
                                    *powers.select_nth_unstable_by(rank - 1, f64::total_cmp).1
                                } else if let Objective::Ucb { .. } = objective {
                                    let u = self.grid.move_km(from, to).abs();
                                    let v = self.forecast.samples(s, to);
                                    let b2 = &mut below_rated[(s - 1) * gates + to];
                                    if *b2 == usize::MAX {
                                        *b2 = v.partition_point(|&x| x < self.params.v_r);
                                    }
                                    power_rank_split(self.params, v, *b2, u, rank)
                                } else {
                                    let powers = &mut scratch.0;
                                    self.powers_into(s, to, self.grid.move_km(from, to).abs(), powers);
                                    let above = powers.iter().filter(|&&p| p > p_ref).count();
                                    ((above as f64).max(0.5) / n as f64).ln()
                                };
                            }
                            memo[c]
                        }
                    };
                    out.set(s, from, to, g);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forecast::{Persistence, Sigma};
    use crate::plant::power;
    use crate::sensor::Sensor;

    #[test]
    fn ucb_rank_rule() {
        assert_eq!(ucb_rank(0.5, 100), 50);
        assert_eq!(ucb_rank(0.54, 100), 54);
        assert_eq!(ucb_rank(0.99, 100), 99);
        assert_eq!(ucb_rank(1.0, 100), 100);
        assert_eq!(ucb_rank(0.001, 100), 1);
        assert_eq!(ucb_rank(0.57, 100), 57); // 0.57*100 = 56.99999999999999 in floating point
    }

    fn setup() -> (Params, Grid, Forecast) {
        let params = Params { samples: 40, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        let readings: Vec<f64> = (0..18).map(|i| 4.0 + 0.6 * i as f64).collect();
        let f =
            Persistence::new(&params, Sigma { hh: 0.3, ht: 0.05, tt: 2.0 }, Sensor::Multiple).forecast(8, &readings);
        (params, grid, f)
    }

    /// A table with heights between and beyond the gates, not monotone in
    /// `v` (so that UCB cannot rely on the paper's runs).
    fn table_params() -> Params {
        let speeds: Vec<f64> = (0..12).map(|i| 1.5 * i as f64).collect();
        let heights = vec![100.0, 420.0, 700.0, 1200.0];
        let values = speeds
            .iter()
            .flat_map(|&v| heights.iter().map(move |&h| 30.0 * (0.4 * v).sin() + 0.01 * h * v - 5.0))
            .collect();
        let t = crate::power::PowerTable::from_arrays("wavy", speeds, heights, values).unwrap();
        Params { power: crate::power::PowerModel::Table(std::sync::Arc::new(t)), ..setup().0 }
    }

    #[test]
    fn objectives_match_their_definitions_on_raw_samples() {
        let (params, grid, f) = setup();
        check_definitions(&params, &grid, &f);
        check_definitions(&table_params(), &grid, &f);
    }

    fn check_definitions(params: &Params, grid: &Grid, f: &Forecast) {
        let ev = Evaluator::new(params, grid, f);
        let p_ref = power(params, 0.0, 8.0, 300.0);
        for from in [0, 8, 17] {
            let ee = ev.rewards(&Objective::ExpectedEnergy, p_ref, from);
            let ucb = ev.rewards(&Objective::Ucb { alpha: 0.7 }, p_ref, from);
            let pi = ev.rewards(&Objective::ProbabilityOfImprovement, p_ref, from);
            for s in 1..=3 {
                for to in 0..18 {
                    if !grid.reachable(from, to) {
                        assert_eq!(ee.get(s, from, to), f64::NEG_INFINITY);
                        continue;
                    }
                    let u = grid.move_km(from, to);
                    let h = grid.heights_m()[to];
                    let mut p: Vec<f64> = f.samples(s, to).iter().map(|&v| power(params, u, v, h)).collect();
                    let mean = p.iter().sum::<f64>() / p.len() as f64;
                    assert!((ee.get(s, from, to) - mean).abs() < 1e-12);
                    let count = p.iter().filter(|&&x| x > p_ref).count();
                    assert_eq!(pi.get(s, from, to), ((count as f64).max(0.5) / 40.0).ln());
                    p.sort_by(f64::total_cmp);
                    assert_eq!(ucb.get(s, from, to), p[27], "rank ceil(0.7*40) = 28");
                }
            }
        }
    }

    #[test]
    fn shared_and_single_ucb_agree() {
        let (paper, grid, f) = setup();
        for params in [paper, table_params()] {
            let single = Evaluator::new(&params, &grid, &f);
            let shared = Evaluator::new(&params, &grid, &f).shared();
            let cache = RefCell::new(PowerCache::default());
            let cached = Evaluator::new(&params, &grid, &f).shared_with(&cache);
            for alpha in [0.01, 0.3, 0.5, 0.54, 0.9, 1.0] {
                let o = Objective::Ucb { alpha };
                assert_eq!(single.rewards(&o, 0.0, 5), shared.rewards(&o, 0.0, 5));
                assert_eq!(single.rewards(&o, 0.0, 5), cached.rewards(&o, 0.0, 5));
            }
        }
    }

    #[test]
    fn objective_names_parse() {
        assert_eq!("ee".parse::<Objective>().unwrap(), Objective::ExpectedEnergy);
        assert_eq!("ucb:0.6".parse::<Objective>().unwrap(), Objective::Ucb { alpha: 0.6 });
        assert_eq!("probability-of-improvement".parse::<Objective>().unwrap(), Objective::ProbabilityOfImprovement);
        assert_eq!("ucb".parse::<Objective>().unwrap_err(), NameError::MissingAlpha);
        assert!("ucb:1.5".parse::<Objective>().unwrap_err().to_string().contains("alpha"));
        assert!("ucb:0".parse::<Objective>().is_err());
    }
}
