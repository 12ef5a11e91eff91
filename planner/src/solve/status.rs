//! Our own words for how a convex solve ended, so that no Clarabel type leaks
//! out of [`crate::solve`]: the convex planners map Clarabel's status into a
//! [`ConvexStatus`], accept [`ConvexStatus::Solved`] and (with a warning)
//! [`ConvexStatus::AlmostSolved`], and turn everything else into a
//! [`SolveError::Solver`].

use super::SolveError;
use clarabel::solver::SolverStatus;
use serde::{Deserialize, Serialize};
use std::fmt;

/// How a convex solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvexStatus {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to the reduced tolerances only: usable, with a warning.
    AlmostSolved,
    /// The solver found a certificate of primal infeasibility (our own checks
    /// run first, so this means the data are inconsistent).
    Infeasible,
    /// The solver found a certificate of dual infeasibility (unbounded objective).
    Unbounded,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// Numerical trouble: a factorization failed or progress stalled.
    NumericalTrouble,
    /// The solver refused the problem data or settings, or did not run.
    SetupFailed,
}

impl ConvexStatus {
    /// Maps Clarabel's status (kept private to the crate).
    pub(crate) fn from_clarabel(status: SolverStatus) -> ConvexStatus {
        match status {
            SolverStatus::Solved => ConvexStatus::Solved,
            SolverStatus::AlmostSolved => ConvexStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => ConvexStatus::Infeasible,
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => ConvexStatus::Unbounded,
            SolverStatus::MaxIterations => ConvexStatus::MaxIterations,
            SolverStatus::MaxTime => ConvexStatus::MaxTime,
            SolverStatus::NumericalError | SolverStatus::InsufficientProgress => ConvexStatus::NumericalTrouble,
            SolverStatus::Unsolved | SolverStatus::CallbackTerminated => ConvexStatus::SetupFailed,
        }
    }

    /// Whether the primal solution can be used.
    pub fn is_usable(self) -> bool {
        matches!(self, ConvexStatus::Solved | ConvexStatus::AlmostSolved)
    }

    /// A warning to pass on to the user, if the solution is usable but not clean.
    pub fn warning(self) -> Option<&'static str> {
        match self {
            ConvexStatus::AlmostSolved => Some("solved to reduced accuracy only"),
            _ => None,
        }
    }

    /// The error for an unusable status of `planner`'s solver.
    pub(crate) fn into_error(self, planner: &'static str, detail: &str) -> SolveError {
        let status = if detail.is_empty() { self.to_string() } else { format!("{self} ({detail})") };
        SolveError::Solver { planner, status }
    }
}

impl fmt::Display for ConvexStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ConvexStatus::Solved => "solved",
            ConvexStatus::AlmostSolved => "almost solved (reduced accuracy)",
            ConvexStatus::Infeasible => "infeasible",
            ConvexStatus::Unbounded => "unbounded",
            ConvexStatus::MaxIterations => "iteration limit reached",
            ConvexStatus::MaxTime => "time limit reached",
            ConvexStatus::NumericalTrouble => "numerical trouble",
            ConvexStatus::SetupFailed => "solver setup failed",
        })
    }
}

/// What a convex planner returns beyond its [`super::Plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexSolution {
    /// The plan (path, value of the convex optimum, tie flag).
    pub plan: super::Plan,
    /// How the solve ended (always usable here).
    pub status: ConvexStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Variables and constraint rows of the convex program.
    pub size: (usize, usize),
}

impl ConvexSolution {
    /// The status warning, if any (reduced accuracy).
    pub fn warning(&self) -> Option<&'static str> {
        self.status.warning()
    }
}

/// What a usable Clarabel solve returns, in our own types.
pub(crate) struct Solved {
    /// Optimal objective of the minimization.
    pub obj_val: f64,
    /// Primal solution.
    pub x: Vec<f64>,
    /// Our status (solved or almost solved).
    pub status: ConvexStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Solves `min 1/2 x'Px + q'x  s.t.  Ax + s = b, s in cones` with the
/// planners' settings; any status but solved or almost solved is an error.
pub(crate) fn solve_conic(
    planner: &'static str,
    p: &clarabel::algebra::CscMatrix<f64>,
    q: &[f64],
    a: &clarabel::algebra::CscMatrix<f64>,
    b: &[f64],
    cones: &[clarabel::solver::SupportedConeT<f64>],
) -> Result<Solved, SolveError> {
    use clarabel::solver::{DefaultSolver, IPSolver};
    let mut solver = DefaultSolver::new(p, q, a, b, cones, settings()?)
        .map_err(|e| ConvexStatus::SetupFailed.into_error(planner, &e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    let status = ConvexStatus::from_clarabel(sol.status);
    if !status.is_usable() {
        return Err(status.into_error(planner, ""));
    }
    Ok(Solved { obj_val: sol.obj_val, x: sol.x.clone(), status, iterations: sol.iterations })
}

/// Default Clarabel settings of both convex planners: quiet, default
/// tolerances (1e-8 gap and feasibility), a generous iteration limit.
pub(crate) fn settings() -> Result<clarabel::solver::DefaultSettings<f64>, SolveError> {
    clarabel::solver::DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| SolveError::Solver { planner: "clarabel", status: format!("solver setup failed ({e})") })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_clarabel_status_maps() {
        use SolverStatus::*;
        let all = [
            Unsolved,
            Solved,
            PrimalInfeasible,
            DualInfeasible,
            AlmostSolved,
            AlmostPrimalInfeasible,
            AlmostDualInfeasible,
            MaxIterations,
            MaxTime,
            NumericalError,
            InsufficientProgress,
            CallbackTerminated,
        ];
        let usable: Vec<bool> = all.iter().map(|&s| ConvexStatus::from_clarabel(s).is_usable()).collect();
        assert_eq!(usable.iter().filter(|&&u| u).count(), 2);
        assert_eq!(ConvexStatus::from_clarabel(AlmostSolved).warning(), Some("solved to reduced accuracy only"));
        assert_eq!(ConvexStatus::from_clarabel(Solved).warning(), None);
        let e = ConvexStatus::from_clarabel(NumericalError).into_error("flow", "");
        assert_eq!(e.to_string(), "flow solver failed: numerical trouble");
    }
}
