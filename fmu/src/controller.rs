//! The adapter between the FMU and the planner's closed-loop policy.
//!
//! The FMU's internal controller and its forecast outputs run the season
//! simulator's own code (`planner::sim::Policy`), so that the FMU and
//! `awe run` produce the same altitudes. Everything the FMU needs from the
//! planner beyond the power model and the grid goes through this module, so
//! that the rest of the crate does not change when the planner's API does.
//! With the `planner-policy` feature off (the planner's `sim` and `forecast`
//! modules not yet available), [`build`] returns `None`: the external
//! controller works, the internal ones are refused at initialization, and the
//! forecast outputs stay 0.

use planner::{Grid, Params};

/// Wind sensor configuration (METHOD.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sensor {
    /// Anemometer at the hub.
    Single,
    /// Sensors along the tether.
    Multiple,
    /// Ground profiler.
    Remote,
}

impl Sensor {
    /// From the enumeration value (1-based, as in the model description).
    pub fn from_fmi(v: i32) -> Option<Sensor> {
        Some(match v {
            1 => Sensor::Single,
            2 => Sensor::Multiple,
            3 => Sensor::Remote,
            _ => return None,
        })
    }

    /// Whether operating gate `i` is observed while flying operating gate `a_t`.
    #[inline]
    pub fn observes(self, a_t: usize, i: usize) -> bool {
        // Same table as METHOD.md section 3; replaced by
        // `planner::sensor::Sensor::observes` once that lands.
        match self {
            Sensor::Single => i == a_t,
            Sensor::Multiple => i <= a_t,
            Sensor::Remote => true,
        }
    }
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

/// What the planner's policy is asked for at each epoch.
pub trait Policy: Send {
    /// The next gate (operating index) given the current gate and the last
    /// interval's average readings at every operating gate (NaN = not observed).
    fn decide(&mut self, a_t: usize, readings: &[f64]) -> usize;
    /// Forecast mean and standard deviation (m/s) per operating gate for the
    /// next interval (lead 1).
    fn forecast_mean_std(&mut self, a_t: usize, readings: &[f64]) -> Vec<(f64, f64)>;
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

/// The planner's policy for `setup`, or `None` when this build has none.
pub fn build(setup: &Setup<'_>) -> Option<Box<dyn Policy>> {
    imp::build(setup)
}

/// Sigma `[hh, ht, tt]` estimated from the default record (the parameters'
/// start values).
pub fn default_sigma() -> [f64; 3] {
    imp::default_sigma()
}

/// Whether this build has the internal controller.
pub const HAS_POLICY: bool = cfg!(feature = "planner-policy");

#[cfg(not(feature = "planner-policy"))]
mod imp {
    use super::{Policy, Setup};

    pub fn build(_setup: &Setup<'_>) -> Option<Box<dyn Policy>> {
        None
    }

    /// Placeholder until `planner::forecast::Sigma::estimate` and
    /// `planner::record::default_record` land: plausible magnitudes for
    /// 50 m gates and 30 min intervals.
    pub fn default_sigma() -> [f64; 3] {
        [0.5, 0.05, 1.0]
    }
}

#[cfg(feature = "planner-policy")]
mod imp {
    use super::{ControllerKind, Policy, Sensor, Setup};
    use planner::forecast::Sigma;
    use planner::objective::Objective;

    struct Wrapped(planner::sim::Policy);

    impl Policy for Wrapped {
        fn decide(&mut self, a_t: usize, readings: &[f64]) -> usize {
            self.0.decide(a_t, readings)
        }
        fn forecast_mean_std(&mut self, a_t: usize, readings: &[f64]) -> Vec<(f64, f64)> {
            self.0.forecast_mean_std(a_t, readings)
        }
    }

    pub fn build(s: &Setup<'_>) -> Option<Box<dyn Policy>> {
        let sensor = match s.sensor {
            Sensor::Single => planner::sensor::Sensor::Single,
            Sensor::Multiple => planner::sensor::Sensor::Multiple,
            Sensor::Remote => planner::sensor::Sensor::Remote,
        };
        // The external controller still gets a policy: its forecast feeds the
        // forecast outputs; the objective is then irrelevant.
        let objective = match s.kind {
            ControllerKind::External | ControllerKind::ExpectedEnergy => Objective::ExpectedEnergy,
            ControllerKind::Ucb => Objective::Ucb { alpha: s.alpha },
            ControllerKind::ProbabilityOfImprovement => Objective::ProbabilityOfImprovement,
        };
        let sigma = Sigma { hh: s.sigma[0], ht: s.sigma[1], tt: s.sigma[2] };
        let policy = planner::sim::Policy::new(s.params.clone(), s.grid.clone(), sigma, sensor, objective);
        Some(Box::new(Wrapped(policy)))
    }

    pub fn default_sigma() -> [f64; 3] {
        let record = planner::record::default_record();
        let grid = planner::Grid::new(&record.heights_m, &planner::Params::default()).expect("default grid");
        let s = Sigma::estimate(&record.operating(&grid));
        [s.hh, s.ht, s.tt]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_table_of_method_section_3() {
        assert!(Sensor::Single.observes(4, 4) && !Sensor::Single.observes(4, 3));
        assert!(Sensor::Multiple.observes(4, 0) && Sensor::Multiple.observes(4, 4) && !Sensor::Multiple.observes(4, 5));
        assert!(Sensor::Remote.observes(0, 17));
        assert_eq!(Sensor::from_fmi(0), None);
        assert_eq!(ControllerKind::from_fmi(3), Some(ControllerKind::Ucb));
        assert_eq!(Motion::from_fmi(2), Some(Motion::Ramp));
        let s = default_sigma();
        assert!(s.iter().all(|x| x.is_finite()) && s[0] >= 0.0 && s[2] >= 0.0 && s[1] * s[1] <= s[0] * s[2]);
    }
}
