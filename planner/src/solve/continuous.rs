//! The continuous-altitude relaxation of the expected-energy horizon problem
//! (METHOD.md section 9), solved with Clarabel. Altitudes `h_s` (km) are real
//! in `[h_min, h_max]` with `|h_s - h_{s-1}| <= r_max * tau`; the expected
//! `p1 - p2` at lead `s` is replaced by the concave piecewise-linear upper
//! envelope of its gate values (epigraph rows `t_s <= a_k h_s + b_k`); the
//! move costs `c_s w_s` with `w_s >= +-(h_s - h_{s-1})` and `c_s` the smallest
//! expected `k3 V^2` over the gates reachable at lead `s`. Every gate path is
//! feasible here and worth at least as much, so with `rho = 0` the optimum
//! bounds the DP optimum from above. An optional penalty
//! `rho/2 (h_s - h_{s-1})^2` makes it a QP. As a planner it flies `h_1`
//! rounded to the nearest gate reachable from `a_0`.

use super::status::{solve_conic, ConvexSolution, ConvexStatus};
use super::{Plan, Problem, SolveError};
use crate::grid::Grid;
use crate::num::Num;
use crate::objective::Objective;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// Name of this planner in errors.
const NAME: &str = "continuous";

/// Slack (km) on the rate limit, matching the grid's reachability tolerance
/// (1e-6 m), so that every gate move stays feasible in the relaxation.
const RATE_TOL_KM: f64 = 1e-9;

/// One lead of the relaxation.
#[derive(Debug, Clone, PartialEq)]
pub struct Lead {
    /// Points `(h_i in km, expected p1 - p2 in kW)` whose upper concave
    /// envelope replaces the generation term (any order).
    pub points: Vec<(f64, f64)>,
    /// Move cost coefficient `c_s` (kW per km moved), `>= 0`.
    pub move_cost: f64,
}

/// The continuous-altitude program, in km and kW.
#[derive(Debug, Clone, PartialEq)]
pub struct Relaxation {
    /// Lowest altitude (km).
    pub lo_km: f64,
    /// Highest altitude (km).
    pub hi_km: f64,
    /// Current altitude `h_0` (km).
    pub start_km: f64,
    /// Largest move per interval (km).
    pub max_move_km: f64,
    /// The leads `s = 1..T`.
    pub leads: Vec<Lead>,
    /// Quadratic move penalty `rho` (kW/km^2).
    pub rho: f64,
}

/// The optimum of a [`Relaxation`].
#[derive(Debug, Clone, PartialEq)]
pub struct Relaxed {
    /// Optimal value (kW summed over leads): `sum t_s - c_s w_s - rho/2 u_s^2`.
    pub value: f64,
    /// Optimal altitudes `h_1..h_T` (km).
    pub heights_km: Vec<f64>,
    /// How the solve ended (usable).
    pub status: ConvexStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Variables and constraint rows.
    pub size: (usize, usize),
}

/// Upper concave envelope of points, as lines `(slope, intercept)` whose
/// pointwise minimum is the envelope (a single line of slope 0 for one point).
pub fn envelope(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
    p.dedup_by(|b, a| a.0 == b.0); // keep the highest value at each height
                                   // Monotone chain, upper hull: drop a middle point on or below the chord.
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(p.len());
    for q in p {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            if (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0) >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(q);
    }
    if hull.len() == 1 {
        return vec![(0.0, hull[0].1)];
    }
    hull.windows(2)
        .map(|w| {
            let slope = (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
            (slope, w[0].1 - slope * w[0].0)
        })
        .collect()
}

impl Relaxation {
    /// The relaxation of an expected-energy horizon problem.
    pub fn from_problem(problem: &Problem<'_>, rho: f64) -> Result<Relaxation, SolveError> {
        if problem.objective != Objective::ExpectedEnergy {
            return Err(SolveError::Unsupported { planner: NAME, objective: problem.objective.to_string() });
        }
        let (grid, ev) = (problem.grid, problem.evaluator);
        let f = ev.forecast();
        let n = grid.len();
        if problem.start >= n || f.gates != n || f.leads == 0 {
            return Err(SolveError::Infeasible {
                reason: format!(
                    "start gate {} / forecast of {} gates and {} leads do not fit the grid of {n} gates",
                    problem.start, f.gates, f.leads
                ),
            });
        }
        let k3 = ev.params().k3;
        let km: Vec<f64> = grid.heights_m().iter().map(|h| h / 1000.0).collect();
        let mut reached = vec![false; n];
        reached[problem.start] = true;
        let mut leads = Vec::with_capacity(f.leads);
        for s in 1..=f.leads {
            reached = step(grid, &reached);
            let v2_min = (0..n).filter(|&i| reached[i]).map(|i| ev.expected_v2(s, i)).fold(f64::INFINITY, f64::min);
            leads.push(Lead {
                points: (0..n).map(|i| (km[i], ev.expected_gen(s, i))).collect(),
                move_cost: k3 * v2_min,
            });
        }
        Ok(Relaxation {
            lo_km: km[0],
            hi_km: km[n - 1],
            start_km: km[problem.start],
            max_move_km: grid.max_move_m() / 1000.0 + RATE_TOL_KM,
            leads,
            rho,
        })
    }

    /// Checks bounds, rates and data before any solver runs.
    pub fn check(&self) -> Result<(), SolveError> {
        let bad = |reason: String| Err(SolveError::Infeasible { reason });
        let finite = [self.lo_km, self.hi_km, self.start_km, self.max_move_km, self.rho].iter().all(|x| x.is_finite());
        if !finite {
            return bad(format!(
                "non-finite bound, start, rate or penalty (h in [{}, {}] km, h_0 = {} km, max move {} km, rho {})",
                self.lo_km, self.hi_km, self.start_km, self.max_move_km, self.rho
            ));
        }
        if self.lo_km > self.hi_km {
            return bad(format!(
                "altitude bounds are empty: h_min = {} km > h_max = {} km",
                Num(self.lo_km),
                Num(self.hi_km)
            ));
        }
        if self.max_move_km < 0.0 || self.rho < 0.0 {
            return bad(format!("negative move limit {} km or penalty {}", Num(self.max_move_km), Num(self.rho)));
        }
        let gap = (self.lo_km - self.start_km).max(self.start_km - self.hi_km);
        if gap > self.max_move_km {
            return bad(format!(
                "h_0 = {} km lies {gap} km outside [{}, {}] km, beyond one move of {} km",
                self.start_km, self.lo_km, self.hi_km, self.max_move_km
            ));
        }
        if self.leads.is_empty() {
            return bad("the horizon has no interval".into());
        }
        for (s, lead) in self.leads.iter().enumerate() {
            let ok = !lead.points.is_empty()
                && lead.points.iter().all(|p| p.0.is_finite() && p.1.is_finite())
                && lead.move_cost.is_finite()
                && lead.move_cost >= 0.0;
            if !ok {
                return bad(format!("lead {}: no envelope points, or a non-finite value or move cost", s + 1));
            }
        }
        Ok(())
    }

    /// Solves the program with Clarabel (an LP, or a QP when `rho > 0`).
    pub fn solve(&self) -> Result<Relaxed, SolveError> {
        self.check()?;
        let t = self.leads.len();
        let (h, tv, w) = (|s: usize| s, |s: usize| t + s, |s: usize| 2 * t + s); // 0-based lead s
        let (mut ri, mut cj, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut row = |entries: &[(usize, f64)], rhs: f64| {
            let r = b.len();
            for &(c, v) in entries {
                ri.push(r);
                cj.push(c);
                vals.push(v);
            }
            b.push(rhs);
        };
        let r = self.max_move_km;
        for (s, lead) in self.leads.iter().enumerate() {
            for (slope, icpt) in envelope(&lead.points) {
                row(&[(tv(s), 1.0), (h(s), -slope)], icpt); // t_s <= slope h_s + icpt
            }
            // The move u_s = h_s - h_{s-1}; h_0 is data, moved to the right-hand side.
            let (prev, h0) = if s == 0 { (None, self.start_km) } else { (Some(h(s - 1)), 0.0) };
            let mv = |sign: f64, extra: Option<(usize, f64)>| {
                let mut e = vec![(h(s), sign)];
                if let Some(p) = prev {
                    e.push((p, -sign));
                }
                e.extend(extra);
                e
            };
            row(&mv(1.0, Some((w(s), -1.0))), h0); // u_s - w_s <= 0
            row(&mv(-1.0, Some((w(s), -1.0))), -h0); // -u_s - w_s <= 0
            row(&mv(1.0, None), r + h0); // u_s <= r
            row(&mv(-1.0, None), r - h0); // -u_s <= r
            row(&[(h(s), 1.0)], self.hi_km);
            row(&[(h(s), -1.0)], -self.lo_km);
            row(&[(w(s), 1.0)], r); // keeps w bounded when its cost is 0
        }
        let (m, nv) = (b.len(), 3 * t);
        let a = CscMatrix::new_from_triplets(m, nv, ri, cj, vals);
        let mut q = vec![0.0; nv];
        for (s, lead) in self.leads.iter().enumerate() {
            q[tv(s)] = -1.0;
            q[w(s)] = lead.move_cost;
        }
        // rho/2 sum (h_s - h_{s-1})^2: tridiagonal Hessian (upper triangle), a
        // linear term from h_0, and a constant added back to the value.
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        if self.rho > 0.0 {
            for s in 0..t {
                pi.push(h(s));
                pj.push(h(s));
                pv.push(self.rho * if s + 1 < t { 2.0 } else { 1.0 });
                if s + 1 < t {
                    pi.push(h(s));
                    pj.push(h(s + 1));
                    pv.push(-self.rho);
                }
            }
            q[h(0)] -= self.rho * self.start_km;
        }
        let constant = 0.5 * self.rho * self.start_km * self.start_km;
        let p = CscMatrix::new_from_triplets(nv, nv, pi, pj, pv);
        let cones = [SupportedConeT::NonnegativeConeT(m)];
        let sol = solve_conic(NAME, &p, &q, &a, &b, &cones)?;
        Ok(Relaxed {
            value: -(sol.obj_val + constant),
            heights_km: sol.x[..t].to_vec(),
            status: sol.status,
            iterations: sol.iterations,
            size: (nv, m),
        })
    }
}

/// Gates reachable in one more move from the set `from`.
fn step(grid: &Grid, from: &[bool]) -> Vec<bool> {
    let mut out = vec![false; from.len()];
    for j in (0..from.len()).filter(|&j| from[j]) {
        for i in grid.reach(j) {
            out[i] = true;
        }
    }
    out
}

/// The gate reachable from `from` nearest to `h_km` (ties: the lower gate),
/// and whether the choice was a tie (within 1e-6 km).
fn round(grid: &Grid, from: usize, h_km: f64) -> (usize, bool) {
    let d = |i: usize| (grid.heights_m()[i] / 1000.0 - h_km).abs();
    let mut best = from;
    for i in grid.reach(from) {
        if d(i) < d(best) || (d(i) == d(best) && i < best) {
            best = i;
        }
    }
    let tie = grid.reach(from).any(|i| i != best && (d(i) - d(best)).abs() <= 1e-6);
    (best, tie)
}

/// Solves the relaxation of `problem` with move penalty `rho` and rounds the
/// optimal altitudes to a gate path (`h_1` to the nearest gate reachable from
/// `a_0`, then each next one from the previous gate). The plan's value is the
/// relaxed optimum (an upper bound on DP's when `rho = 0`).
pub fn solve(problem: &Problem<'_>, rho: f64) -> Result<ConvexSolution, SolveError> {
    let relaxed = Relaxation::from_problem(problem, rho)?.solve()?;
    let mut path = Vec::with_capacity(relaxed.heights_km.len());
    let (mut at, mut tie) = (problem.start, false);
    for (s, &h) in relaxed.heights_km.iter().enumerate() {
        let (g, t) = round(problem.grid, at, h);
        if s == 0 {
            tie = t;
        }
        path.push(g);
        at = g;
    }
    Ok(ConvexSolution {
        plan: Plan { path, value: relaxed.value, tie },
        status: relaxed.status,
        iterations: relaxed.iterations,
        size: relaxed.size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_of_a_concave_and_a_bumpy_set() {
        let lines = envelope(&[(0.0, 0.0), (1.0, 2.0), (2.0, 1.0), (3.0, 1.5), (0.5, 0.1)]);
        // hull: (0,0) -> (1,2) -> (3,1.5)
        assert_eq!(lines.len(), 2);
        let at = |x: f64| lines.iter().map(|(a, b)| a * x + b).fold(f64::INFINITY, f64::min);
        assert!((at(1.0) - 2.0).abs() < 1e-12 && (at(2.0) - 1.75).abs() < 1e-12 && at(0.5) >= 0.1);
        assert_eq!(envelope(&[(1.0, 4.0)]), vec![(0.0, 4.0)]);
        assert_eq!(envelope(&[(1.0, 4.0), (1.0, 5.0)]), vec![(0.0, 5.0)]);
    }

    fn one_lead(points: Vec<(f64, f64)>, move_cost: f64) -> Relaxation {
        Relaxation {
            lo_km: 0.0,
            hi_km: 1.0,
            start_km: 0.0,
            max_move_km: 0.3,
            leads: vec![Lead { points, move_cost }],
            rho: 0.0,
        }
    }

    #[test]
    fn climbs_toward_the_peak_as_far_as_the_rate_allows() {
        // Generation rises linearly to 1 km; cost 10 kW/km moved.
        let r = one_lead(vec![(0.0, 0.0), (1.0, 100.0)], 10.0);
        let x = r.solve().unwrap();
        assert!((x.heights_km[0] - 0.3).abs() < 1e-6, "{:?}", x.heights_km);
        assert!((x.value - (30.0 - 3.0)).abs() < 1e-6, "{}", x.value);
        // With a quadratic penalty the optimum is interior: 100 - 10 - rho u = 0, u = 0.15.
        let x = Relaxation { rho: 600.0, ..r }.solve().unwrap();
        assert!((x.heights_km[0] - 0.15).abs() < 1e-6, "{:?}", x.heights_km);
    }

    #[test]
    fn infeasible_bounds_are_refused_before_the_solver() {
        let e = Relaxation { lo_km: 0.5, hi_km: 0.4, ..one_lead(vec![(0.0, 0.0)], 0.0) }.solve().unwrap_err();
        assert!(e.to_string().contains("bounds are empty"), "{e}");
        let e = Relaxation { start_km: 1.5, ..one_lead(vec![(0.0, 0.0)], 0.0) }.solve().unwrap_err();
        assert!(e.to_string().contains("beyond one move"), "{e}");
    }
}
