//! Season-long cross-checks of the convex planners against DP: at every epoch
//! of the full default-record season (on DP's closed-loop trajectory), for each objective and
//! sensor, the flow LP's optimum equals DP's to 1e-6 relative, and the
//! continuous relaxation (rho = 0) bounds DP's expected-energy optimum.

use planner::forecast::{Persistence, Sigma};
use planner::model::power;
use planner::objective::Evaluator;
use planner::record::{default_record, Wind};
use planner::sim::{mask, simulate, Policy};
use planner::solve::{continuous, dp, flow, PlannerKind, Problem};
use planner::{Grid, Objective, Params, Sensor};
use rayon::prelude::*;

/// The default record's season (2976 half-hour intervals) on the default grid.
fn season() -> (Params, Grid, Wind) {
    let params = Params::default();
    let record = default_record();
    let grid = Grid::new(&record.heights_m, &params).unwrap();
    let wind = record.operating(&grid);
    (params, grid, wind)
}

fn objectives() -> [Objective; 3] {
    [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.8 }, Objective::ProbabilityOfImprovement]
}

/// Relative difference with a floor of 1 (kW, or 1 unit of log-probability)
/// so that optima near zero are compared absolutely.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

#[test]
fn flow_equals_dp_and_continuous_bounds_dp_at_every_epoch() {
    let (params, grid, wind) = season();
    let sigma = Sigma::estimate(&wind);
    let combos: Vec<(Sensor, Objective)> =
        Sensor::ALL.iter().flat_map(|&s| objectives().into_iter().map(move |o| (s, o))).collect();
    let results: Vec<(Sensor, Objective, usize, f64, f64, usize)> = combos
        .par_iter()
        .map(|&(sensor, objective)| {
            let policy = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
            let traj = simulate(&policy, &wind).unwrap();
            let persistence = Persistence::new(&params, sigma, sensor);
            let mut readings = vec![f64::NAN; grid.len()];
            let (mut worst_flow, mut worst_bound, mut ties, mut epochs) = (0.0f64, f64::INFINITY, 0, 0);
            for k in 1..wind.intervals() {
                let a_t = traj.gates[k - 1];
                mask(sensor, a_t, wind.row(k - 1), &mut readings);
                let f = persistence.forecast(a_t, &readings);
                let ev = Evaluator::new(&params, &grid, &f);
                let rewards = ev.rewards(&objective, power(&params, 0.0, wind.at(k - 1, a_t)), a_t);
                let problem = Problem { grid: &grid, rewards: &rewards, evaluator: &ev, start: a_t, objective };
                let d = dp::solve(&grid, &rewards, a_t);
                assert_eq!(d.path[0], traj.gates[k], "DP replays the closed loop");
                let fl = flow::solve(&problem).unwrap_or_else(|e| panic!("{sensor} {objective} epoch {k}: {e}"));
                let gap = rel(fl.plan.value, d.value);
                assert!(gap <= 1e-6, "{sensor} {objective} epoch {k}: flow {} vs dp {}", fl.plan.value, d.value);
                worst_flow = worst_flow.max(gap);
                ties += fl.plan.tie as usize;
                if objective == Objective::ExpectedEnergy {
                    let c = continuous::solve(&problem, 0.0).unwrap();
                    // Clarabel's gap tolerance (1e-8 relative) is the only slack allowed.
                    let slack = c.plan.value - d.value + 1e-7 * d.value.abs().max(1.0);
                    assert!(slack >= 0.0, "{sensor} epoch {k}: bound {} < dp {}", c.plan.value, d.value);
                    worst_bound = worst_bound.min(c.plan.value - d.value);
                }
                epochs += 1;
            }
            (sensor, objective, epochs, worst_flow, worst_bound, ties)
        })
        .collect();
    for (sensor, objective, epochs, worst_flow, worst_bound, ties) in results {
        eprintln!(
            "{sensor:>8} {objective:<28} epochs {epochs}  max rel |flow - dp| {worst_flow:.2e}  \
             min (bound - dp) {}  fractional LP optima {ties}",
            if worst_bound.is_finite() { format!("{worst_bound:.2e} kW") } else { "-".into() }
        );
        assert_eq!(epochs, 2975);
    }
}
