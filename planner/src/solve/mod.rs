//! Solvers of the horizon problem (METHOD.md section 6): maximize the sum of
//! stage rewards over gate paths from the current altitude. [`dp`] is exact;
//! the convex formulations of section 9 sit beside it behind [`plan`].

pub mod dp;

use crate::grid::Grid;
use crate::objective::{Evaluator, StageRewards};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// A planned path and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Gates `a_1..a_T` (indices into the grid).
    pub path: Vec<usize>,
    /// Objective value `J` of the path (for relaxations: of the relaxed optimum).
    pub value: f64,
    /// Whether the solver reported several optimal paths.
    pub tie: bool,
}

/// Why a solver did not return a plan.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolveError {
    /// The problem has no feasible path (checked before any solver runs).
    #[error("infeasible horizon problem: {reason}")]
    Infeasible {
        /// What made it infeasible.
        reason: String,
    },
    /// The solver stopped without a usable answer.
    #[error("{planner} solver failed: {status}")]
    Solver {
        /// Which planner.
        planner: &'static str,
        /// Its status, in our words.
        status: String,
    },
    /// This planner does not support the objective.
    #[error("planner `{planner}` does not support objective `{objective}`")]
    Unsupported {
        /// Which planner.
        planner: &'static str,
        /// Which objective.
        objective: String,
    },
}

/// Which horizon solver a controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PlannerKind {
    /// Exact backward dynamic programming.
    #[default]
    Dp,
}

impl PlannerKind {
    /// Name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Dp => "dp",
        }
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlannerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "dp" => Ok(PlannerKind::Dp),
            _ => Err(format!("unknown planner `{s}` (expected dp)")),
        }
    }
}

/// One horizon problem: the grid, the stage rewards, the forecast statistics
/// they came from, and the current gate `a_0`.
pub struct Problem<'a> {
    /// Operating gates and reachability.
    pub grid: &'a Grid,
    /// Stage rewards `g_s(from -> to)`.
    pub rewards: &'a StageRewards,
    /// The forecast statistics behind the rewards (for relaxations).
    pub evaluator: &'a Evaluator<'a>,
    /// Current gate `a_0`.
    pub start: usize,
}

/// Solves `problem` with the chosen planner.
pub fn plan(kind: PlannerKind, problem: &Problem<'_>) -> Result<Plan, SolveError> {
    match kind {
        PlannerKind::Dp => Ok(dp::solve(problem.grid, problem.rewards, problem.start)),
    }
}
