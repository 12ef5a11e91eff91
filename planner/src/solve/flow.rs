//! The flow relaxation of the horizon problem (METHOD.md section 9), solved
//! with Clarabel: one unit of flow leaves `a_0` through the time-expanded gate
//! graph (layer `s` = the gates at lead `s`), with conservation at every inner
//! node and reward `g_s(j -> i)` per unit on each edge. The node-arc incidence
//! matrix is totally unimodular, so the LP optimum is a path's value and
//! equals the DP optimum, for any objective. When several paths are optimal,
//! the interior-point method returns a mix of them (fractional flows); the
//! path is then recovered from the edges that carry flow, in tie-rule order.

use super::status::{solve_conic, ConvexSolution, ConvexStatus};
use super::{dp, Plan, Problem, SolveError};
use crate::grid::Grid;
use crate::num::Num;
use crate::objective::StageRewards;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// Name of this planner in errors.
const NAME: &str = "flow";

/// A flow at least this large (of one unit) marks an edge as used by an
/// optimal path; wrong choices are caught by the check against the LP value.
const SUPPORT_FLOW: f64 = 1e-6;

/// A flow strictly between this and `1 - FRACTIONAL` means the LP mixed
/// several optimal paths (a tie).
const FRACTIONAL: f64 = 1e-4;

/// Relative tolerance (floor 1 kW or 1 unit of objective) for the recovered
/// path's value against the LP optimum: well above Clarabel's 1e-8 gap.
pub const VALUE_TOL: f64 = 1e-6;

/// The edges of the time-expanded graph that lie on some feasible path.
struct Graph {
    /// `(lead s, from, to, reward)`, sorted by lead, then from, then to.
    edges: Vec<(usize, usize, usize, f64)>,
    /// Equality row of node `(s, i)` for `s = 0..T-1` at `s * n + i`.
    row: Vec<usize>,
    /// Number of equality rows.
    rows: usize,
}

/// Builds the pruned graph, checking the data first: the start gate, the table
/// shape, non-finite rewards (only `NEG_INFINITY`, "forbidden", is allowed)
/// and that some path of `T` moves exists.
fn graph(grid: &Grid, rewards: &StageRewards, start: usize) -> Result<Graph, SolveError> {
    let (n, leads) = (grid.len(), rewards.leads);
    check_shape(grid, rewards, start)?;
    // Forward: which nodes some feasible path reaches.
    let mut fwd = vec![false; (leads + 1) * n];
    fwd[start] = true;
    for s in 1..=leads {
        for j in 0..n {
            if !fwd[(s - 1) * n + j] {
                continue;
            }
            for i in grid.reach(j) {
                let g = rewards.get(s, j, i);
                if g.is_nan() || g == f64::INFINITY {
                    return Err(SolveError::Infeasible {
                        reason: format!(
                            "reward of the move {j} -> {i} at lead {s} is {} (must be finite or -inf)",
                            Num(g)
                        ),
                    });
                }
                if g > f64::NEG_INFINITY {
                    fwd[s * n + i] = true;
                }
            }
        }
        if !(0..n).any(|i| fwd[s * n + i]) {
            return Err(SolveError::Infeasible {
                reason: format!(
                    "no gate can be reached at lead {s} of {leads} from gate {start} ({} m): every move is forbidden",
                    grid.heights_m()[start]
                ),
            });
        }
    }
    // Backward: which nodes reach the last layer; keep edges between live nodes.
    let mut live = vec![false; (leads + 1) * n];
    live[leads * n..].copy_from_slice(&fwd[leads * n..]);
    for s in (1..=leads).rev() {
        for j in 0..n {
            if !fwd[(s - 1) * n + j] {
                continue;
            }
            live[(s - 1) * n + j] = grid.reach(j).any(|i| live[s * n + i] && rewards.get(s, j, i) > f64::NEG_INFINITY);
        }
    }
    let mut row = vec![usize::MAX; leads * n];
    let mut rows = 0;
    for (k, r) in row.iter_mut().enumerate() {
        if live[k] {
            *r = rows;
            rows += 1;
        }
    }
    let mut edges = Vec::new();
    for s in 1..=leads {
        for j in (0..n).filter(|&j| live[(s - 1) * n + j]) {
            for i in grid.reach(j).filter(|&i| live[s * n + i]) {
                let g = rewards.get(s, j, i);
                if g > f64::NEG_INFINITY {
                    edges.push((s, j, i, g));
                }
            }
        }
    }
    Ok(Graph { edges, row, rows })
}

/// Checks that the start gate and the reward table fit the grid.
pub(crate) fn check_shape(grid: &Grid, rewards: &StageRewards, start: usize) -> Result<(), SolveError> {
    let n = grid.len();
    if start >= n {
        return Err(SolveError::Infeasible { reason: format!("start gate {start} is outside the grid of {n} gates") });
    }
    if rewards.gates != n {
        return Err(SolveError::Infeasible {
            reason: format!("reward table has {} gates, the grid {n}", rewards.gates),
        });
    }
    if rewards.leads == 0 {
        return Err(SolveError::Infeasible { reason: "the horizon has no interval".into() });
    }
    Ok(())
}

/// Solves the horizon problem by the flow LP.
pub fn solve(problem: &Problem<'_>) -> Result<ConvexSolution, SolveError> {
    solve_rewards(problem.grid, problem.rewards, problem.start)
}

/// Solves the flow LP over a stage-reward table from gate `start`.
pub fn solve_rewards(grid: &Grid, rewards: &StageRewards, start: usize) -> Result<ConvexSolution, SolveError> {
    let (n, leads) = (grid.len(), rewards.leads);
    let Graph { edges, row, rows } = graph(grid, rewards, start)?;
    let m = edges.len();
    // Columns = edges. Rows: conservation (zero cone) then f >= 0 (nonnegative
    // cone, as -f + s = 0). The source row is "outflow = 1", inner rows are
    // "inflow - outflow = 0"; rows of the last layer are implied and omitted.
    let mut colptr = Vec::with_capacity(m + 1);
    let mut rowval = Vec::with_capacity(3 * m);
    let mut nzval = Vec::with_capacity(3 * m);
    colptr.push(0);
    for (e, &(s, j, i, _)) in edges.iter().enumerate() {
        rowval.push(row[(s - 1) * n + j]);
        nzval.push(if s == 1 { 1.0 } else { -1.0 });
        if s < leads {
            rowval.push(row[s * n + i]);
            nzval.push(1.0);
        }
        rowval.push(rows + e);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(rows + m, m, colptr, rowval, nzval);
    let p = CscMatrix::zeros((m, m));
    let q: Vec<f64> = edges.iter().map(|e| -e.3).collect(); // maximize => minimize the negative
    let mut b = vec![0.0; rows + m];
    b[row[start]] = 1.0;
    let cones = [SupportedConeT::ZeroConeT(rows), SupportedConeT::NonnegativeConeT(m)];
    let sol = solve_conic(NAME, &p, &q, &a, &b, &cones)?;
    let status = sol.status;
    let value = -sol.obj_val;
    let x = &sol.x;
    let tie = x.iter().any(|&f| f > FRACTIONAL && f < 1.0 - FRACTIONAL);

    // Recover a path: DP (with its tie rule) over the edges that carry flow.
    // Every path in the support of the interior-point optimum is optimal, so
    // this picks among the tied optimal paths the one DP's tie rule prefers.
    let mut index = vec![usize::MAX; leads * n * n];
    for (e, &(s, j, i, _)) in edges.iter().enumerate() {
        index[((s - 1) * n + j) * n + i] = e;
    }
    let restricted = |min_flow: f64| {
        dp::solve_with(grid, leads, start, |s, j, i| match index[((s - 1) * n + j) * n + i] {
            usize::MAX => f64::NEG_INFINITY,
            e if x[e] >= min_flow => edges[e].3,
            _ => f64::NEG_INFINITY,
        })
    };
    let tol = VALUE_TOL * value.abs().max(1.0);
    let mut path_plan = restricted(SUPPORT_FLOW);
    if path_plan.value.is_nan() || path_plan.value < value - tol {
        // The threshold cut an optimal path (or left none): use every edge.
        path_plan = restricted(f64::NEG_INFINITY);
    }
    if (path_plan.value - value).abs() > tol {
        return Err(ConvexStatus::NumericalTrouble.into_error(
            NAME,
            &format!("the recovered path is worth {} but the LP optimum is {}", Num(path_plan.value), Num(value)),
        ));
    }
    Ok(ConvexSolution {
        plan: Plan { path: path_plan.path, value, tie },
        status,
        iterations: sol.iterations,
        size: (m, rows + m),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;

    fn grid(n: usize) -> Grid {
        let heights: Vec<f64> = (0..n).map(|i| 150.0 + 50.0 * i as f64).collect();
        let params = Params { h_max: 150.0 + 50.0 * (n - 1) as f64, r_max: 100.0 / 30_000.0, ..Params::default() };
        Grid::new(&heights, &params).unwrap()
    }

    #[test]
    fn small_table_matches_dp() {
        let g = grid(5);
        let mut r = StageRewards::new(2, 5);
        for s in 1..=2 {
            for to in 0..5 {
                for from in g.reach(to) {
                    r.set(s, from, to, (to as f64 * 1.3 + s as f64 - from as f64 * 0.7).sin());
                }
            }
        }
        let d = dp::solve(&g, &r, 2);
        let f = solve_rewards(&g, &r, 2).unwrap();
        assert!((f.plan.value - d.value).abs() < 1e-7, "{} vs {}", f.plan.value, d.value);
        assert_eq!(f.plan.path, d.path);
        assert_eq!(f.status, ConvexStatus::Solved);
    }

    #[test]
    fn bad_data_is_refused_before_the_solver() {
        let g = grid(4);
        let r = StageRewards::new(2, 4);
        let e = solve_rewards(&g, &r, 0).unwrap_err().to_string();
        assert!(e.contains("no gate can be reached at lead 1"), "{e}");
        let e = solve_rewards(&g, &r, 9).unwrap_err().to_string();
        assert!(e.contains("outside the grid"), "{e}");
        let mut r = StageRewards::new(1, 4);
        r.set(1, 0, 1, f64::NAN);
        let e = solve_rewards(&g, &r, 0).unwrap_err().to_string();
        assert!(e.contains("NaN"), "{e}");
    }
}
