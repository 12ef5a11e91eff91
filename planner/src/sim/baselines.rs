//! The baselines of METHOD.md section 7: the omniscient optimum (one DP
//! over the whole record with perfect knowledge) and the best and worst
//! fixed altitudes; each also under an export limit (section 14: the
//! omniscient optimum knows every cap, a fixed altitude is chosen by its
//! capped mean and flown under the cap).

use super::trajectory::Trajectory;
use crate::cap::ExportLimit;
use crate::config::Params;
use crate::grid::Grid;
use crate::plant::{capped_parts, capped_power};
use crate::record::Wind;
use crate::solve::dp;

/// The omniscient optimum: one DP over the whole record with perfect knowledge.
pub fn omniscient(params: &Params, grid: &Grid, wind: &Wind) -> Trajectory {
    omniscient_capped(params, grid, wind, &ExportLimit::None)
}

/// [`omniscient`] under the export limit `limit`, every cap known.
pub fn omniscient_capped(params: &Params, grid: &Grid, wind: &Wind, limit: &ExportLimit) -> Trajectory {
    let plan = dp::solve_with(grid, wind.intervals(), grid.start(), |s, from, to| {
        capped_power(params, grid.move_km(from, to), wind.at(s - 1, to), grid.heights_m()[to], limit.at(s - 1))
    });
    Trajectory::evaluate_capped(params, grid, wind, limit, plan.path)
}

/// The fixed altitude with the highest (`best = true`) or lowest mean hold
/// power, flown for the whole record; also returns its gate.
pub fn fixed(params: &Params, grid: &Grid, wind: &Wind, best: bool) -> (usize, Trajectory) {
    fixed_capped(params, grid, wind, &ExportLimit::None, best)
}

/// [`fixed`] under the export limit `limit`.
pub fn fixed_capped(params: &Params, grid: &Grid, wind: &Wind, limit: &ExportLimit, best: bool) -> (usize, Trajectory) {
    let pick = fixed_gate_capped(params, grid, wind, limit, best);
    (pick, fixed_at_capped(params, grid, wind, limit, pick))
}

/// The gate with the highest (`best = true`) or lowest mean hold power
/// `mean_k p(0, X_k(h))` over `wind` (ties: the lower gate).
pub fn fixed_gate(params: &Params, grid: &Grid, wind: &Wind, best: bool) -> usize {
    fixed_gate_capped(params, grid, wind, &ExportLimit::None, best)
}

/// [`fixed_gate`] by the capped mean `mean_k [min(P_gen(X_k(h)), c_k) - k2
/// X_k(h)^2]` under the export limit `limit` (its interval `k` that of `wind`).
pub fn fixed_gate_capped(params: &Params, grid: &Grid, wind: &Wind, limit: &ExportLimit, best: bool) -> usize {
    let k = wind.intervals();
    let h = grid.heights_m();
    let means: Vec<f64> = (0..grid.len())
        .map(|i| (0..k).map(|t| capped_power(params, 0.0, wind.at(t, i), h[i], limit.at(t))).sum::<f64>() / k as f64)
        .collect();
    let mut pick = 0;
    for i in 1..grid.len() {
        if (best && means[i] > means[pick]) || (!best && means[i] < means[pick]) {
            pick = i;
        }
    }
    pick
}

/// Gate `pick` flown over the whole of `wind`. A fixed run flies `h` from
/// the first interval on, with no move at all (METHOD.md section 7), so it
/// pays no climb from `h_start`.
pub fn fixed_at(params: &Params, grid: &Grid, wind: &Wind, pick: usize) -> Trajectory {
    fixed_at_capped(params, grid, wind, &ExportLimit::None, pick)
}

/// [`fixed_at`] flown under the export limit `limit`.
pub fn fixed_at_capped(params: &Params, grid: &Grid, wind: &Wind, limit: &ExportLimit, pick: usize) -> Trajectory {
    let k = wind.intervals();
    let winds: Vec<f64> = (0..k).map(|t| wind.at(t, pick)).collect();
    let h = grid.heights_m()[pick];
    let (power, cut): (Vec<_>, Vec<f64>) =
        winds.iter().enumerate().map(|(t, &v)| capped_parts(params, 0.0, v, h, limit.at(t))).unzip();
    let curtailed = (!limit.is_none()).then_some(cut);
    Trajectory { gates: vec![pick; k], moves_km: vec![0.0; k], wind: winds, power, curtailed }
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
    fn omniscient_bounds_every_controller_and_fixed_baselines_order() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let omni = omniscient(&params, &grid, &wind).mean_power_kw();
        let (_, best) = fixed(&params, &grid, &wind, true);
        let (_, worst) = fixed(&params, &grid, &wind, false);
        assert!(best.mean_power_kw() >= worst.mean_power_kw());
        // Flying the best fixed gate from h_start (climb included) is a controller too.
        let ramp = best.gates.iter().enumerate().map(|(k, &g)| g.min(grid.start() + 6 * (k + 1))).collect();
        let climb = Trajectory::evaluate(&params, &grid, &wind, ramp);
        assert!(omni >= climb.mean_power_kw() - 1e-12);
        assert!(best.moves_km.iter().all(|&u| u == 0.0));
        for sensor in Sensor::ALL {
            for objective in
                [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.8 }, Objective::ProbabilityOfImprovement]
            {
                let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
                let t = simulate(&p, &wind).unwrap();
                assert_eq!(t.gates[0], grid.start());
                assert!(t.metrics(omni).ratio.unwrap() <= 1.0 + 1e-12, "{sensor} {objective}");
                // every move respects the rate limit
                assert!(t.moves_km.iter().all(|u| u.abs() <= 0.3 + 1e-12));
            }
        }
    }
}
