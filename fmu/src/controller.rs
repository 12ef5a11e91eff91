//! The adapter between the FMU and the planner's closed-loop policy.
//!
//! The FMU's internal controller and its forecast outputs run the season
//! simulator's own code (`planner::sim::Policy`), so that the FMU and
//! `awe run` produce the same altitudes. Everything the FMU needs from the
//! planner beyond the power model and the grid goes through this module, so
//! that the rest of the crate does not change when the planner's API does.

use planner::forecast::Sigma;
use planner::objective::Objective;
use planner::solve::PlannerKind;
use planner::{Grid, Params};

pub use planner::sensor::Sensor;

/// The sensor configuration of an enumeration value (1-based, as in the
/// model description).
pub fn sensor_from_fmi(v: i32) -> Option<Sensor> {
    Some(match v {
        1 => Sensor::Single,
        2 => Sensor::Multiple,
        3 => Sensor::Remote,
        _ => return None,
    })
}

/// Who sets the altitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// The `altitude_setpoint` input.
    External,
    /// MPC with the expected-energy objective.
    ExpectedEnergy,
    /// MPC with the UCB objective at `alpha`.
    Ucb,
    /// MPC with the probability-of-improvement objective.
    ProbabilityOfImprovement,
}

impl ControllerKind {
    /// From the enumeration value (1-based).
    pub fn from_fmi(v: i32) -> Option<ControllerKind> {
        Some(match v {
            1 => ControllerKind::External,
            2 => ControllerKind::ExpectedEnergy,
            3 => ControllerKind::Ucb,
            4 => ControllerKind::ProbabilityOfImprovement,
            _ => return None,
        })
    }
}

/// How the altitude moves between gates (METHOD.md section 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// New gate at the start of the interval.
    Step,
    /// Toward the target at `r_max`.
    Ramp,
}

impl Motion {
    /// From the enumeration value (1-based).
    pub fn from_fmi(v: i32) -> Option<Motion> {
        Some(match v {
            1 => Motion::Step,
            2 => Motion::Ramp,
            _ => return None,
        })
    }
}

/// Everything the policy is built from.
#[derive(Debug, Clone)]
pub struct Setup<'a> {
    /// Plant and planning parameters.
    pub params: &'a Params,
    /// Operating gates.
    pub grid: &'a Grid,
    /// `[hh, ht, tt]` of the forecast's Sigma.
    pub sigma: [f64; 3],
    /// Sensor configuration.
    pub sensor: Sensor,
    /// Controller (the objective, for the internal ones).
    pub kind: ControllerKind,
    /// UCB quantile level.
    pub alpha: f64,
}

/// The planner's policy for one FMU instance. The external controller has
/// one too: its forecast feeds the forecast outputs (the objective is then
/// irrelevant, expected energy is used).
#[derive(Debug, Clone)]
pub struct Controller {
    policy: planner::sim::Policy,
}

impl Controller {
    /// Builds the policy; refuses parameters the planner refuses.
    pub fn new(s: &Setup<'_>) -> Result<Controller, String> {
        let objective = match s.kind {
            ControllerKind::External | ControllerKind::ExpectedEnergy => Objective::ExpectedEnergy,
            ControllerKind::Ucb => Objective::Ucb { alpha: s.alpha },
            ControllerKind::ProbabilityOfImprovement => Objective::ProbabilityOfImprovement,
        };
        let sigma = Sigma { hh: s.sigma[0], ht: s.sigma[1], tt: s.sigma[2] };
        let policy =
            planner::sim::Policy::new(s.params.clone(), s.grid.clone(), sigma, s.sensor, objective, PlannerKind::Dp)
                .map_err(|e| format!("invalid parameter: {e}"))?;
        Ok(Controller { policy })
    }

    /// One epoch after the interval flown at gate `a_t` with `readings`
    /// (one per operating gate, NaN = not observed): the forecast mean and
    /// standard deviation (m/s) per gate for the next interval (lead 1) and,
    /// when `decide`, the next gate (operating index).
    ///
    /// Deciding runs the planner's own epoch (`Policy::epoch`) and reads the
    /// lead-1 moments from its forecast, so the FMU's epoch is the planner's.
    pub fn epoch(&self, a_t: usize, readings: &[f64], decide: bool) -> Result<Epoch, String> {
        let p = &self.policy;
        if !decide {
            return Ok((p.forecast_mean_std(a_t, readings), None));
        }
        let e = p.epoch(a_t, readings).map_err(|e| format!("planner: {e}"))?;
        let moments = (0..p.grid.len()).map(|i| (e.forecast.mean(1, i), e.forecast.std(1, i))).collect();
        Ok((moments, Some(e.solution.first())))
    }
}

/// What one epoch yields: the lead-1 forecast `(mean, std)` per operating
/// gate, and the next gate when the controller decides.
pub type Epoch = (Vec<(f64, f64)>, Option<usize>);

/// Sigma `[hh, ht, tt]` estimated from the embedded default record on the
/// default grid: the parameters' start values, so that an FMU left at its
/// defaults forecasts exactly as `awe run` does on the default record.
pub fn default_sigma() -> [f64; 3] {
    static CELL: std::sync::OnceLock<[f64; 3]> = std::sync::OnceLock::new();
    *CELL.get_or_init(|| {
        let record = planner::record::default_record();
        let grid = Grid::new(&record.heights_m, &Params::default()).expect("the default record fits the default grid");
        let s = Sigma::estimate(&record.operating(&grid));
        [s.hh, s.ht, s.tt]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumeration_values_and_default_sigma() {
        assert_eq!(sensor_from_fmi(0), None);
        assert_eq!(sensor_from_fmi(3), Some(Sensor::Remote));
        assert_eq!(ControllerKind::from_fmi(3), Some(ControllerKind::Ucb));
        assert_eq!(Motion::from_fmi(2), Some(Motion::Ramp));
        let s = default_sigma();
        assert!(s.iter().all(|x| x.is_finite()) && s[0] >= 0.0 && s[2] >= 0.0 && s[1] * s[1] <= s[0] * s[2]);
    }
}
