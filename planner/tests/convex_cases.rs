//! Hand-built horizon problems with known answers for the convex planners
//! (a single obvious best altitude, a tie, an unreachable target, infeasible
//! bounds), and seeded random small instances: the flow LP equals DP for
//! every objective, and the continuous relaxation bounds DP from above.

use planner::forecast::{Forecast, Persistence, Sigma};
use planner::objective::{Evaluator, StageRewards};
use planner::plant::power;
use planner::power::{PowerModel, PowerTable};
use planner::solve::continuous::{Lead, Relaxation};
use planner::solve::{continuous, dp, flow, solve, PlannerKind, Problem, SolveError};
use planner::{Grid, Objective, Params, Sensor};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestCaseError};
use std::sync::Arc;

/// The default 18 gates (150..1000 m every 50 m), moves of up to 6 gates.
fn grid(params: &Params) -> Grid {
    let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
    Grid::new(&heights, params).unwrap()
}

/// A deterministic forecast (`Sigma = 0`, remote sensor): every sample at
/// every lead equals the reading at its gate.
fn exact(params: &Params, readings: &[f64]) -> Forecast {
    Persistence::new(params, Sigma { hh: 0.0, ht: 0.0, tt: 0.0 }, Sensor::Remote).forecast(0, readings)
}

/// Hold power with the paper's model (any height: it has none).
fn gen(params: &Params, v: f64) -> f64 {
    power(params, 0.0, v, 150.0)
}

struct Case {
    params: Params,
    grid: Grid,
    forecast: Forecast,
}

impl Case {
    fn new(horizon: usize, readings: &[f64]) -> Case {
        let params = Params { horizon, samples: 10, ..Params::default() };
        let grid = grid(&params);
        let forecast = exact(&params, readings);
        Case { params, grid, forecast }
    }

    /// (dp, flow, continuous) plans from `start` for expected energy.
    fn solve(&self, start: usize) -> (planner::solve::Plan, planner::solve::Plan, planner::solve::Plan) {
        let ev = Evaluator::new(&self.params, &self.grid, &self.forecast);
        let objective = Objective::ExpectedEnergy;
        let rewards = ev.rewards(&objective, 0.0, start);
        let problem = Problem { grid: &self.grid, rewards: &rewards, evaluator: &ev, start, objective };
        let d = solve(PlannerKind::Dp, &problem).unwrap().plan;
        let f = solve(PlannerKind::Flow, &problem).unwrap().plan;
        let c = solve("continuous".parse().unwrap(), &problem).unwrap().plan;
        (d, f, c)
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs().max(1.0)
}

#[test]
fn single_obvious_best_altitude() {
    // Calm (6 m/s) everywhere but gate 3 (300 m, 11 m/s); start at the bottom.
    let mut readings = vec![6.0; 18];
    readings[3] = 11.0;
    let case = Case::new(3, &readings);
    let (d, f, c) = case.solve(0);
    let k3 = case.params.k3;
    let want = 3.0 * gen(&case.params, 11.0) - k3 * 121.0 * 0.15;
    assert_eq!(d.path, vec![3, 3, 3]);
    assert!(close(d.value, want), "{} vs {want}", d.value);
    assert_eq!(f.path, vec![3, 3, 3]);
    assert!(close(f.value, want) && !f.tie, "{f:?}");
    // The relaxation climbs to the peak too, and charges the move at the
    // cheapest reachable V^2 (36): its bound is exactly that much higher.
    assert_eq!(c.path[0], 3);
    let bound = 3.0 * gen(&case.params, 11.0) - k3 * 36.0 * 0.15;
    assert!(close(c.value, bound), "{} vs {bound}", c.value);
}

/// The work bound of a convex season (`limits::MAX_CONVEX_WORK`) counts
/// horizon x `lead_size` units per epoch: at least the variables of each
/// flow LP and the rows of each continuous relaxation that Clarabel solves,
/// from every start gate, at every horizon up to 12.
#[test]
fn the_work_bound_counts_at_least_the_programs_solved() {
    let readings: Vec<f64> = (0..18).map(|i| 6.0 + (i as f64 * 1.7).sin().abs() * 5.0).collect();
    for horizon in 1..=12 {
        let case = Case::new(horizon, &readings);
        let ev = Evaluator::new(&case.params, &case.grid, &case.forecast);
        let flow_lead = planner::solve::lead_size(PlannerKind::Flow, &case.grid).unwrap();
        let continuous_kind = "continuous".parse().unwrap();
        let cont_lead = planner::solve::lead_size(continuous_kind, &case.grid).unwrap();
        assert_eq!(planner::solve::lead_size(PlannerKind::Dp, &case.grid), None);
        // 18 gates, each reaching up to 6 gates either way.
        assert_eq!((flow_lead, cont_lead), (192, 25));
        for start in 0..18 {
            let objective = Objective::ExpectedEnergy;
            let rewards = ev.rewards(&objective, 0.0, start);
            let problem = Problem { grid: &case.grid, rewards: &rewards, evaluator: &ev, start, objective };
            let (variables, _) = solve(PlannerKind::Flow, &problem).unwrap().convex.unwrap().size;
            assert!(variables as u64 <= horizon as u64 * flow_lead, "horizon {horizon} from {start}: {variables}");
            let (_, rows) = solve(continuous_kind, &problem).unwrap().convex.unwrap().size;
            assert!(rows as u64 <= horizon as u64 * cont_lead, "horizon {horizon} from {start}: {rows}");
        }
    }
}

#[test]
fn tie_between_two_peaks_is_reported_and_broken_by_the_tie_rule() {
    // From gate 5, gates 3 and 7 are equally windy and equally far.
    let mut readings = vec![6.0; 18];
    readings[3] = 11.0;
    readings[7] = 11.0;
    let case = Case::new(2, &readings);
    let (d, f, c) = case.solve(5);
    assert_eq!(d.path, vec![3, 3], "tie rule: lower altitude first");
    assert!(d.tie);
    assert!(f.tie, "the LP mixes the two optimal paths");
    assert_eq!(f.path, d.path);
    assert!(close(f.value, d.value));
    // The envelope is flat between the peaks, so the relaxation stays at
    // 400 m and collects the peak's generation without moving: a loose bound.
    assert!(close(c.value, 2.0 * gen(&case.params, 11.0)), "{}", c.value);
    assert_eq!(c.path[0], 5);
    assert!(c.value >= d.value);
}

#[test]
fn all_equal_rewards_stay_put_with_a_tie() {
    let g = grid(&Params::default());
    let mut r = StageRewards::new(3, 18);
    for s in 1..=3 {
        for to in 0..18 {
            for from in g.reach(to) {
                r.set(s, from, to, 1.0);
            }
        }
    }
    let f = flow::solve_rewards(&g, &r, 9).unwrap();
    assert_eq!(f.plan.path, vec![9, 9, 9]);
    assert!(f.plan.tie && close(f.plan.value, 3.0));
}

#[test]
fn unreachable_target() {
    // The only windy gate (1000 m) is 17 gates above the start: out of reach
    // within two moves of 6 gates, so climbing only costs.
    let mut readings = vec![6.0; 18];
    readings[17] = 11.0;
    let case = Case::new(2, &readings);
    let (d, f, c) = case.solve(0);
    assert_eq!(d.path, vec![0, 0]);
    assert!(close(d.value, 2.0 * gen(&case.params, 6.0)));
    assert_eq!(f.path, d.path);
    assert!(close(f.value, d.value));
    assert!(c.value >= d.value - 1e-7);
    // A table whose only finite rewards need a move the grid forbids: no
    // path, refused with a reason before Clarabel is called.
    let g = &case.grid;
    let mut r = StageRewards::new(1, 18);
    r.set(1, 0, 12, 5.0); // 0 -> 12 is 600 m: not a feasible edge, never read
    for to in g.reach(0) {
        assert_eq!(r.get(1, 0, to), f64::NEG_INFINITY);
    }
    match flow::solve_rewards(g, &r, 0) {
        Err(SolveError::Infeasible { reason }) => {
            assert!(reason.contains("no gate can be reached at lead 1"), "{reason}")
        }
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

#[test]
fn infeasible_bounds_and_bad_problems_fail_before_clarabel() {
    let lead = Lead { points: vec![(0.15, 1.0), (1.0, 2.0)], move_cost: 1.0 };
    let base =
        Relaxation { lo_km: 0.15, hi_km: 1.0, start_km: 0.15, max_move_km: 0.3, leads: vec![lead.clone()], rho: 0.0 };
    let reason = |r: Relaxation| match r.solve() {
        Err(SolveError::Infeasible { reason }) => reason,
        other => panic!("expected Infeasible, got {other:?}"),
    };
    assert!(reason(Relaxation { lo_km: 1.2, ..base.clone() }).contains("bounds are empty"));
    assert!(reason(Relaxation { start_km: 1.5, ..base.clone() }).contains("beyond one move"));
    assert!(reason(Relaxation { max_move_km: -0.1, ..base.clone() }).contains("negative move limit"));
    assert!(reason(Relaxation { leads: vec![], ..base.clone() }).contains("no interval"));
    let nan = Lead { points: vec![(0.2, f64::NAN)], ..lead };
    assert!(reason(Relaxation { leads: vec![nan], ..base.clone() }).contains("lead 1"));
    assert!(base.solve().is_ok());

    // Through the planner interface: a start gate off the grid, and an
    // objective the relaxation does not support.
    let case = Case::new(2, &[6.0; 18]);
    let ev = Evaluator::new(&case.params, &case.grid, &case.forecast);
    let rewards = ev.rewards(&Objective::ExpectedEnergy, 0.0, 0);
    let off = Problem {
        grid: &case.grid,
        rewards: &rewards,
        evaluator: &ev,
        start: 40,
        objective: Objective::ExpectedEnergy,
    };
    for kind in [PlannerKind::Flow, "continuous".parse().unwrap()] {
        assert!(matches!(solve(kind, &off), Err(SolveError::Infeasible { .. })), "{kind}");
    }
    let ucb = Objective::Ucb { alpha: 0.7 };
    let r = ev.rewards(&ucb, 0.0, 0);
    let p = Problem { grid: &case.grid, rewards: &r, evaluator: &ev, start: 0, objective: ucb };
    let e = continuous::solve(&p, 0.0).unwrap_err();
    assert!(matches!(e, SolveError::Unsupported { planner: "continuous", .. }), "{e}");
    assert!(flow::solve(&p).is_ok(), "the flow LP handles every objective");
}

#[test]
fn quadratic_penalty_shortens_moves() {
    // A steady gradient upward: the LP climbs at the full rate, a stiff
    // penalty makes it climb less (and its value is no longer a bound).
    let readings: Vec<f64> = (0..18).map(|i| 5.0 + 0.35 * i as f64).collect();
    let case = Case::new(3, &readings);
    let ev = Evaluator::new(&case.params, &case.grid, &case.forecast);
    let rewards = ev.rewards(&Objective::ExpectedEnergy, 0.0, 0);
    let p =
        Problem { grid: &case.grid, rewards: &rewards, evaluator: &ev, start: 0, objective: Objective::ExpectedEnergy };
    let free = continuous::solve(&p, 0.0).unwrap();
    let stiff = continuous::solve(&p, 2000.0).unwrap();
    assert_eq!(free.plan.path[0], 6);
    assert!(stiff.plan.path[0] < free.plan.path[0], "{:?}", stiff.plan.path);
    assert!(stiff.plan.value < free.plan.value);
}

/// Gates, horizon, readings, `Sigma` parts, sensor, start, reach in gates.
type Instance = (usize, usize, Vec<f64>, (f64, f64, f64), usize, usize, usize);

/// A random small instance.
fn instance() -> impl Strategy<Value = Instance> {
    (
        2usize..8,
        1usize..5,
        proptest::collection::vec(0.0f64..18.0, 8),
        (0.0f64..2.0, -0.3f64..0.3, 0.0f64..3.0),
        0usize..3,
        0usize..8,
        1usize..4,
    )
}

proptest! {
    #![proptest_config(Config { cases: 150, rng_algorithm: RngAlgorithm::ChaCha, rng_seed: RngSeed::Fixed(2014), ..Config::default() })]
    #[test]
    fn random_instances(inst in instance()) {
        check_instance(inst, PowerModel::Paper)?;
    }

    /// DP = flow LP with a power table (METHOD.md section 12) whose power
    /// rises and falls with height and is not monotone in speed.
    #[test]
    fn random_instances_with_a_table(inst in instance()) {
        check_instance(inst, wavy_table())?;
    }
}

fn wavy_table() -> PowerModel {
    let speeds: Vec<f64> = (0..15).map(|i| 1.25 * i as f64).collect();
    let heights: Vec<f64> = vec![120.0, 260.0, 410.0, 800.0];
    let values = speeds
        .iter()
        .flat_map(|&v| heights.iter().map(move |&h| 20.0 * (0.35 * v).sin() * (h / 300.0).cos() + 0.4 * v * v - 3.0))
        .collect();
    PowerModel::Table(Arc::new(PowerTable::from_arrays("wavy", speeds, heights, values).unwrap()))
}

fn check_instance(
    (n, leads, speeds, (hh, ht, tt), sensor, start, reach): Instance,
    power_model: PowerModel,
) -> Result<(), TestCaseError> {
    {
        let params = Params {
            power: power_model,
            h_max: 150.0 + 50.0 * (n - 1) as f64,
            horizon: leads,
            samples: 12,
            r_max: 50.0 * reach as f64 / 30_000.0,
            ..Params::default()
        };
        let heights: Vec<f64> = (0..n).map(|i| 150.0 + 50.0 * i as f64).collect();
        let g = Grid::new(&heights, &params).unwrap();
        let sigma = Sigma { hh, ht: ht * (hh * tt).sqrt(), tt };
        let sensor = Sensor::ALL[sensor];
        let start = start % n;
        let f = Persistence::new(&params, sigma, sensor).forecast(start, &speeds[..n]);
        let ev = Evaluator::new(&params, &g, &f);
        let p_ref = power(&params, 0.0, speeds[start], heights[start]);
        for objective in [Objective::ExpectedEnergy, Objective::Ucb { alpha: 0.6 }, Objective::ProbabilityOfImprovement]
        {
            let rewards = ev.rewards(&objective, p_ref, start);
            let problem = Problem { grid: &g, rewards: &rewards, evaluator: &ev, start, objective };
            let d = dp::solve(&g, &rewards, start);
            let fl = flow::solve(&problem).unwrap();
            prop_assert!(close(fl.plan.value, d.value), "{objective}: flow {} dp {}", fl.plan.value, d.value);
            let path_value: f64 = fl
                .plan
                .path
                .iter()
                .enumerate()
                .fold((0.0, start), |(acc, at), (k, &to)| (acc + rewards.get(k + 1, at, to), to))
                .0;
            prop_assert!(close(path_value, d.value), "recovered path is optimal");
            if objective == Objective::ExpectedEnergy {
                let c = continuous::solve(&problem, 0.0).unwrap();
                prop_assert!(
                    c.plan.value >= d.value - 1e-7 * d.value.abs().max(1.0),
                    "bound {} < dp {}",
                    c.plan.value,
                    d.value
                );
                prop_assert!(g.reachable(start, c.plan.path[0]));
            }
        }
    }
    Ok(())
}
