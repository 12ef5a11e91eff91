//! Solvers of the horizon problem (METHOD.md section 6): maximize the sum of
//! stage rewards over gate paths from the current altitude. [`dp`] is exact;
//! the convex formulations of section 9 sit beside it behind [`solve()`]:
//! [`flow`] (the LP over the time-expanded gate graph, an exact cross-check)
//! and [`continuous`] (the continuous-altitude relaxation, a planner of its own).
//! [`planes`] solves the problems of many UCB ranks on one forecast at once.

pub mod continuous;
pub mod dp;
pub mod flow;
pub mod planes;
pub mod status;

use crate::config::{season_work, ConfigError, Params};
use crate::grid::Grid;
use crate::limits;
use crate::names::NameError;
use crate::objective::{Evaluator, Objective, StageRewards};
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
    /// The run was cancelled through its [`crate::cancel::Token`].
    #[error(transparent)]
    Cancelled(#[from] crate::cancel::Cancelled),
}

/// Which horizon solver a controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PlannerKind {
    /// Exact backward dynamic programming.
    #[default]
    Dp,
    /// The flow LP over the time-expanded gate graph (Clarabel); exact.
    Flow,
    /// The continuous-altitude relaxation (Clarabel), expected energy only.
    Continuous {
        /// Quadratic move penalty `rho` (kW/km^2); 0 keeps the upper bound.
        #[serde(default)]
        rho: Penalty,
    },
}

/// A finite, non-negative move penalty `rho` (kW/km^2). A newtype so that
/// [`PlannerKind`] stays `Copy + Eq + Hash` (compared by bit pattern).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
#[serde(try_from = "f64", into = "f64")]
pub struct Penalty(f64);

impl Penalty {
    /// No penalty: the relaxation stays an LP and bounds DP from above.
    pub const ZERO: Penalty = Penalty(0.0);

    /// A penalty; refuses negative or non-finite values.
    pub fn new(rho: f64) -> Result<Penalty, ConfigError> {
        if rho.is_finite() && rho >= 0.0 {
            Ok(Penalty(rho + 0.0)) // + 0.0 turns -0.0 into 0.0, so equal values hash alike
        } else {
            Err(ConfigError::Invalid { name: "rho", value: rho, reason: "the move penalty must be finite and >= 0" })
        }
    }

    /// The value (kW/km^2).
    pub fn get(self) -> f64 {
        self.0
    }
}

impl TryFrom<f64> for Penalty {
    type Error = ConfigError;
    fn try_from(rho: f64) -> Result<Self, Self::Error> {
        Penalty::new(rho)
    }
}

impl From<Penalty> for f64 {
    fn from(p: Penalty) -> f64 {
        p.0
    }
}

impl PartialEq for Penalty {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}

impl Eq for Penalty {}

impl std::hash::Hash for Penalty {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.to_bits().hash(state);
    }
}

impl PlannerKind {
    /// The three planners with default settings, in report order.
    pub const ALL: [PlannerKind; 3] =
        [PlannerKind::Dp, PlannerKind::Flow, PlannerKind::Continuous { rho: Penalty::ZERO }];

    /// Name used in files and on the command line (without settings).
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Dp => "dp",
            PlannerKind::Flow => "flow",
            PlannerKind::Continuous { .. } => "continuous",
        }
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlannerKind::Continuous { rho } if rho.get() != 0.0 => write!(f, "continuous:{}", rho.get()),
            k => f.write_str(k.name()),
        }
    }
}

impl FromStr for PlannerKind {
    type Err = NameError;
    /// `dp`, `flow`, `continuous` or `continuous:RHO` (move penalty in kW/km^2).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, arg) = match s.split_once(':') {
            Some((n, a)) => (n, Some(a)),
            None => (s, None),
        };
        match (name, arg) {
            ("dp", None) => Ok(PlannerKind::Dp),
            ("flow", None) => Ok(PlannerKind::Flow),
            ("continuous", None) => Ok(PlannerKind::Continuous { rho: Penalty::ZERO }),
            ("continuous", Some(a)) => {
                let bad =
                    || NameError::NotANumber { what: "move penalty rho", text: a.to_string(), given: s.to_string() };
                let rho = a.parse::<f64>().map_err(|_| bad())?;
                Ok(PlannerKind::Continuous { rho: Penalty::new(rho)? })
            }
            ("dp" | "flow", Some(_)) => {
                Err(NameError::NoSetting { what: "planner", name: name.to_string(), given: s.to_string() })
            }
            _ => Err(NameError::Unknown {
                what: "planner",
                text: s.to_string(),
                expected: "dp, flow, continuous or continuous:RHO",
            }),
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
    /// The objective the rewards were computed for (the continuous
    /// relaxation is defined for expected energy only).
    pub objective: Objective,
}

/// What a horizon solver returns: the plan and, for the convex planners,
/// how Clarabel's solve ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The planned path, its value and the tie flag.
    pub plan: Plan,
    /// The convex solve's outcome; `None` for DP.
    pub convex: Option<ConvexOutcome>,
}

/// How a convex solve ended, beyond its plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvexOutcome {
    /// Clarabel's status in our words (always usable here).
    pub status: status::ConvexStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Variables and constraint rows of the convex program.
    pub size: (usize, usize),
}

impl Solution {
    /// The first move of the plan: the gate to fly next.
    pub fn first(&self) -> usize {
        self.plan.path[0]
    }

    /// The solver's warning (reduced accuracy), if any.
    pub fn warning(&self) -> Option<&'static str> {
        self.convex.and_then(|c| c.status.warning())
    }
}

impl From<status::ConvexSolution> for Solution {
    fn from(s: status::ConvexSolution) -> Solution {
        Solution {
            plan: s.plan,
            convex: Some(ConvexOutcome { status: s.status, iterations: s.iterations, size: s.size }),
        }
    }
}

/// What one lead of the horizon adds to the program of a convex planner
/// on `grid`, in the work units of [`crate::config::limits::MAX_CONVEX_WORK`]
/// ([`lead_unit`] says what they count): the flow LP's variables, one per
/// move between gates (`sum_j |reach(j)|`, at least the pruned graph's
/// edges of a lead); the continuous relaxation's constraint rows (at most
/// one envelope piece per gate, and seven more). `None` for DP, whose
/// epochs [`crate::config::limits::MAX_FORECAST_VALUES`] bounds.
pub fn lead_size(kind: PlannerKind, grid: &Grid) -> Option<u64> {
    match kind {
        PlannerKind::Dp => None,
        PlannerKind::Flow => Some((0..grid.len()).map(|j| grid.reach(j).count() as u64).sum()),
        PlannerKind::Continuous { .. } => Some(grid.len() as u64 + 7),
    }
}

/// What [`lead_size`] counts for planner `kind`, as messages say it.
pub fn lead_unit(kind: PlannerKind) -> &'static str {
    match kind {
        PlannerKind::Dp => "nothing",
        PlannerKind::Flow => "moves between gates",
        PlannerKind::Continuous { .. } => "(gates + 7)",
    }
}

/// Refuses a season of `epochs` planning epochs of the convex planner
/// `planner` on `grid` under `params` beyond [`limits::MAX_CONVEX_WORK`],
/// naming the largest horizon that fits; DP is bounded per epoch by
/// [`Params::check_work`].
pub fn check_season_work(params: &Params, planner: PlannerKind, grid: &Grid, epochs: usize) -> Result<(), ConfigError> {
    let Some(per_lead) = lead_size(planner, grid) else {
        return Ok(());
    };
    let epochs = epochs as u64;
    if season_work(params.horizon, per_lead, epochs) <= limits::MAX_CONVEX_WORK {
        return Ok(());
    }
    let fit = limits::MAX_CONVEX_WORK / epochs.saturating_mul(per_lead).max(1);
    Err(ConfigError::ConvexWork {
        planner: planner.to_string(),
        unit: lead_unit(planner),
        epochs,
        horizon: params.horizon,
        per_lead,
        fit: fit.min(limits::MAX_HORIZON as u64) as usize,
    })
}

/// Solves `problem` with the chosen planner.
pub fn solve(kind: PlannerKind, problem: &Problem<'_>) -> Result<Solution, SolveError> {
    Ok(match kind {
        PlannerKind::Dp => Solution { plan: dp::solve(problem.grid, problem.rewards, problem.start), convex: None },
        PlannerKind::Flow => flow::solve(problem)?.into(),
        PlannerKind::Continuous { rho } => continuous::solve(problem, rho.get())?.into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planner_names_round_trip() {
        for s in ["dp", "flow", "continuous", "continuous:0.5"] {
            let k: PlannerKind = s.parse().unwrap();
            assert_eq!(k.to_string(), s);
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(serde_json::from_str::<PlannerKind>(&json).unwrap(), k);
        }
        assert_eq!("continuous:0".parse::<PlannerKind>().unwrap(), PlannerKind::Continuous { rho: Penalty::ZERO });
        assert_eq!("continuous:-0".parse::<PlannerKind>().unwrap(), PlannerKind::Continuous { rho: Penalty::ZERO });
        assert!("continuous:-1".parse::<PlannerKind>().unwrap_err().to_string().contains("rho"));
        assert!("flow:1".parse::<PlannerKind>().is_err());
        assert!("simplex".parse::<PlannerKind>().unwrap_err().to_string().contains("continuous"));
        assert!(serde_json::from_str::<PlannerKind>(r#"{"continuous":{"rho":-1.0}}"#).is_err());
        assert_eq!(serde_json::from_str::<PlannerKind>(r#"{"continuous":{}}"#).unwrap().to_string(), "continuous");
    }

    #[test]
    fn a_convex_season_is_bounded_before_it_runs() {
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let flow = PlannerKind::Flow;
        let season = |horizon: usize, planner: PlannerKind, epochs: usize| {
            let p = Params { horizon, ..Params::default() };
            check_season_work(&p, planner, &Grid::new(&heights, &p).unwrap(), epochs)
        };
        // The default season (2,975 epochs, 192 moves between 18 gates) fits
        // up to horizon 17 with flow: 17 x 192 x 2975 = 9.7e6 <= 1e7 < 18 x 192 x 2975.
        const { assert!(17 * 192 * 2975 <= limits::MAX_CONVEX_WORK && 18 * 192 * 2975 > limits::MAX_CONVEX_WORK) };
        season(3, flow, 2975).unwrap();
        season(17, flow, 2975).unwrap();
        let e = season(24, flow, 2975).unwrap_err();
        assert!(matches!(e, ConfigError::ConvexWork { fit: 17, per_lead: 192, epochs: 2975, .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            "planner `flow` runs 2975 planning epochs of 4608 work units each (horizon x moves between gates = 24 \
             x 192): 13708800 exceeds the limit of 10000000 per season (MAX_CONVEX_WORK); the largest horizon that \
             fits is 17 (--horizon 17), or plan with dp (--planner dp)"
        );
        // The continuous relaxation (25 rows per lead) fits every horizon there,
        // DP is bounded per epoch instead, and a record too long for any horizon says so.
        season(limits::MAX_HORIZON, "continuous:0.5".parse().unwrap(), 2975).unwrap();
        season(limits::MAX_HORIZON, PlannerKind::Dp, usize::MAX).unwrap();
        let e = season(1, flow, 1_000_000).unwrap_err().to_string();
        assert!(
            e.ends_with("no horizon fits 1000000 epochs: plan with dp (--planner dp) or evaluate a shorter record"),
            "{e}"
        );
        let e = season(1, "continuous".parse().unwrap(), 1_000_000).unwrap_err().to_string();
        assert!(e.contains("horizon x (gates + 7) = 1 x 25): 25000000 exceeds"), "{e}");
    }
}
