//! What a run flew: every interval of it ([`Trajectory`]) or the running
//! sums behind its metrics ([`Tally`]), and the metrics of METHOD.md
//! section 8 ([`Metrics`], [`ratio`]).

use crate::bootstrap::Bootstrap;
use crate::cap::ExportLimit;
use crate::config::Params;
use crate::grid::Grid;
use crate::plant::capped_parts;
use crate::power::Power;
use crate::record::Wind;
use serde::{Deserialize, Serialize};

/// What happened in each interval of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Gate flown in each interval.
    pub gates: Vec<usize>,
    /// Move into each interval (km).
    pub moves_km: Vec<f64>,
    /// Wind at the flown gate (m/s).
    pub wind: Vec<f64>,
    /// Power of each interval (under an export limit, `p1 = min(P_gen, c_k)`).
    pub power: Vec<Power>,
    /// Under an export limit (METHOD.md 14), the curtailed power `P_gen -
    /// p1` of each interval (kW); `None` without one.
    pub curtailed: Option<Vec<f64>>,
}

impl Trajectory {
    /// Evaluates a gate sequence on the record, moving from `h_start`.
    pub fn evaluate(params: &Params, grid: &Grid, wind: &Wind, gates: Vec<usize>) -> Trajectory {
        Trajectory::evaluate_capped(params, grid, wind, &ExportLimit::None, gates)
    }

    /// [`Trajectory::evaluate`] under the export limit `limit` (its
    /// interval `k` that of `wind`, METHOD.md 14).
    pub fn evaluate_capped(
        params: &Params,
        grid: &Grid,
        wind: &Wind,
        limit: &ExportLimit,
        gates: Vec<usize>,
    ) -> Trajectory {
        let mut prev = grid.start();
        let (mut moves_km, mut winds, mut pw, mut cut) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (k, &a) in gates.iter().enumerate() {
            let u = grid.move_km(prev, a);
            let v = wind.at(k, a);
            moves_km.push(u);
            winds.push(v);
            let (p, curtailed) = capped_parts(params, u, v, grid.heights_m()[a], limit.at(k));
            pw.push(p);
            cut.push(curtailed);
            prev = a;
        }
        let curtailed = (!limit.is_none()).then_some(cut);
        Trajectory { gates, moves_km, wind: winds, power: pw, curtailed }
    }

    /// Mean net power (kW) over all intervals.
    pub fn mean_power_kw(&self) -> f64 {
        self.power.iter().map(Power::net).sum::<f64>() / self.power.len() as f64
    }

    /// The metrics of METHOD.md section 8; `omniscient_kw` is the omniscient
    /// mean net power for the ratio.
    pub fn metrics(&self, omniscient_kw: f64) -> Metrics {
        let k = self.power.len() as f64;
        let mean = |f: fn(&Power) -> f64| self.power.iter().map(f).sum::<f64>() / k;
        let mean_power_kw = self.mean_power_kw();
        Metrics {
            mean_power_kw,
            p1_kw: mean(|p| p.p1),
            p2_kw: mean(|p| p.p2),
            p3_kw: mean(|p| p.p3),
            p1_curtailed_kw: self.curtailed.as_ref().map(|c| c.iter().sum::<f64>() / k),
            ratio: ratio(mean_power_kw, omniscient_kw),
            travel_km: self.moves_km.iter().map(|u| u.abs()).sum(),
            moves: self.moves_km.iter().filter(|u| **u != 0.0).count(),
        }
    }
}

/// What is kept of a run as it is flown, instead of its [`Trajectory`]:
/// the sums behind its [`Metrics`], taken in the order
/// [`Trajectory::metrics`] takes them (so that they are the same bits), the
/// per-block sums of its net power and of its moves for a [`Bootstrap`],
/// and its first gates. Its memory does not grow with the record beyond
/// the block sums (one value per block).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    prev: usize,
    intervals: usize,
    /// Sums of net power, `p1`, `p2`, `p3` and `|u|`, from `-0.0` as `Iterator::sum` starts.
    sums: [f64; 5],
    moves: usize,
    net_blocks: Vec<f64>,
    moved_blocks: Vec<f64>,
    head: Vec<usize>,
    keep: usize,
    /// The export limit flown under, and the sum of the curtailed power.
    limit: ExportLimit,
    curtailed: f64,
}

impl Tally {
    /// Nothing flown yet, from the gate `start` (`h_start`'s); block sums
    /// for `bootstrap` (none without one); the first `keep` gates kept.
    pub fn new(start: usize, bootstrap: Option<&Bootstrap>, keep: usize) -> Tally {
        let blocks = bootstrap.map_or(0, Bootstrap::blocks);
        Tally {
            prev: start,
            intervals: 0,
            sums: [-0.0; 5],
            moves: 0,
            net_blocks: vec![-0.0; blocks],
            moved_blocks: vec![-0.0; blocks],
            head: Vec::with_capacity(keep),
            keep,
            limit: ExportLimit::None,
            curtailed: -0.0,
        }
    }

    /// The same tally of a run flown under the export limit `limit` (its
    /// interval `k` that of the wind flown, METHOD.md 14).
    pub fn capped(mut self, limit: ExportLimit) -> Tally {
        self.limit = limit;
        self
    }

    /// Interval `k` (the next one) flown at `gate` over `wind`, as
    /// [`Trajectory::evaluate`] evaluates it; `bootstrap` is the one given
    /// to [`Tally::new`].
    pub fn fly(&mut self, params: &Params, grid: &Grid, wind: &Wind, bootstrap: Option<&Bootstrap>, gate: usize) {
        let k = self.intervals;
        let u = grid.move_km(self.prev, gate);
        let (p, curtailed) = capped_parts(params, u, wind.at(k, gate), grid.heights_m()[gate], self.limit.at(k));
        self.curtailed += curtailed;
        let net = p.net();
        for (sum, x) in self.sums.iter_mut().zip([net, p.p1, p.p2, p.p3, u.abs()]) {
            *sum += x;
        }
        self.moves += usize::from(u != 0.0);
        if let Some(b) = bootstrap {
            let block = b.block_of(k);
            self.net_blocks[block] += net;
            self.moved_blocks[block] += if u != 0.0 { 1.0 } else { 0.0 };
        }
        if self.head.len() < self.keep {
            self.head.push(gate);
        }
        self.prev = gate;
        self.intervals += 1;
    }

    /// Mean net power (kW) over the intervals flown.
    pub fn mean_power_kw(&self) -> f64 {
        self.sums[0] / self.intervals as f64
    }

    /// [`Trajectory::metrics`] of the run flown.
    pub fn metrics(&self, omniscient_kw: f64) -> Metrics {
        let k = self.intervals as f64;
        let mean_power_kw = self.mean_power_kw();
        Metrics {
            mean_power_kw,
            p1_kw: self.sums[1] / k,
            p2_kw: self.sums[2] / k,
            p3_kw: self.sums[3] / k,
            p1_curtailed_kw: (!self.limit.is_none()).then(|| self.curtailed / k),
            ratio: ratio(mean_power_kw, omniscient_kw),
            travel_km: self.sums[4],
            moves: self.moves,
        }
    }

    /// Per-block sums of the net power ([`Bootstrap::block_sums`] of it).
    pub fn net_block_sums(&self) -> &[f64] {
        &self.net_blocks
    }

    /// Per-block sums of the moves (1 for an interval with a move, else 0).
    pub fn moved_block_sums(&self) -> &[f64] {
        &self.moved_blocks
    }

    /// The first gates flown (at most `keep`).
    pub fn head(&self) -> &[usize] {
        &self.head
    }
}

/// The actualized power ratio `mean / omniscient`, defined only when the
/// omniscient mean is positive (METHOD.md 8).
pub fn ratio(mean_kw: f64, omniscient_kw: f64) -> Option<f64> {
    (omniscient_kw > 0.0).then(|| mean_kw / omniscient_kw)
}

/// Season metrics of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Mean net power (kW).
    pub mean_power_kw: f64,
    /// Mean generated power `p1` (kW).
    pub p1_kw: f64,
    /// Mean holding cost `p2` (kW).
    pub p2_kw: f64,
    /// Mean adjustment cost `p3` (kW).
    pub p3_kw: f64,
    /// Under an export limit (METHOD.md 14), the mean curtailed power
    /// `P_gen - p1` (kW); absent without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p1_curtailed_kw: Option<f64>,
    /// Actualized power ratio: mean net power / omniscient mean net power;
    /// `None` (`null`, printed `n/a`) when the omniscient mean is not
    /// positive, where a ratio of two negative powers would rank a worse
    /// policy above 1 (METHOD.md 8).
    pub ratio: Option<f64>,
    /// Total climb plus descent (km).
    pub travel_km: f64,
    /// Number of intervals with a move.
    pub moves: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forecast::Sigma;
    use crate::objective::Objective;
    use crate::sensor::Sensor;
    use crate::sim::{simulate, toy, Policy};
    use crate::solve::PlannerKind;

    #[test]
    fn a_tally_is_its_trajectory_bit_for_bit() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let boot = Bootstrap::new(wind.intervals(), 7, 30, 5);
        for objective in [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.7 }] {
            let p =
                Policy::new(params.clone(), grid.clone(), sigma, Sensor::Multiple, objective, PlannerKind::Dp).unwrap();
            let t = simulate(&p, &wind).unwrap();
            let mut tally = Tally::new(grid.start(), Some(&boot), 10);
            for &g in &t.gates {
                tally.fly(&params, &grid, &wind, Some(&boot), g);
            }
            assert_eq!(tally.metrics(40.0), t.metrics(40.0));
            assert_eq!(tally.mean_power_kw().to_bits(), t.mean_power_kw().to_bits());
            let net: Vec<f64> = t.power.iter().map(Power::net).collect();
            assert_eq!(tally.net_block_sums(), boot.block_sums(&net));
            let moved: Vec<f64> = t.moves_km.iter().map(|&u| if u != 0.0 { 1.0 } else { 0.0 }).collect();
            assert_eq!(tally.moved_block_sums(), boot.block_sums(&moved));
            assert_eq!(tally.head(), &t.gates[..10]);
        }
    }
}
