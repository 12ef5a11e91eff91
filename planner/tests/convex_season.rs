//! Season-long cross-checks of the convex planners against DP: at every epoch
//! of the full default-record season (on DP's closed-loop trajectory), for each objective and
//! sensor, the flow LP's optimum equals DP's to 1e-6 relative, and the
//! continuous relaxation (rho = 0) bounds DP's expected-energy optimum.

use planner::forecast::Sigma;
use planner::record::{default_record, Wind};
use planner::sim::{simulate_observed, Policy};
use planner::solve::{continuous, flow, PlannerKind};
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
            let (mut worst_flow, mut worst_bound, mut ties, mut epochs) = (0.0f64, f64::INFINITY, 0, 0);
            simulate_observed(&policy, &wind, &mut |e| {
                let (k, d) = (e.k, &e.solution.plan);
                let problem = e.problem(objective);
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
            })
            .unwrap();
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
