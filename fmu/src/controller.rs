//! The adapter between the FMU and the planner's closed-loop policy.
//!
//! The FMU's internal controller and its forecast outputs run the season
//! simulator's own code (`planner::sim::Policy`), so that the FMU and
//! `awe run` produce the same altitudes. Everything the FMU needs from the
//! planner beyond the power model and the grid goes through this module, so
//! that the rest of the crate does not change when the planner's API does.

use planner::forecast::gpkf::{GpFit, Kernel};
use planner::forecast::shear::ShearFit;
use planner::forecast::{Fitted, ForecastModel, Forecaster, RunState, Sigma};
use planner::objective::Objective;
use planner::sim::PlanCache;
use planner::solve::PlannerKind;
use planner::{Grid, Params};
use std::cell::RefCell;

pub use planner::sensor::Sensor;

/// An FMI enumeration type: its name and items `(variant, name,
/// description)`; item `i` has the value `i + 1` (values start at 1). The
/// model description, the setters' checks and the model read these tables
/// only.
#[derive(Debug)]
pub struct Enumeration<T: 'static> {
    /// Type name in `TypeDefinitions`.
    pub name: &'static str,
    /// Items in value order.
    pub items: &'static [(T, &'static str, &'static str)],
}

impl<T: Copy> Enumeration<T> {
    /// The variant of the enumeration value `v`.
    pub fn from_fmi(&self, v: i32) -> Option<T> {
        let i = usize::try_from(v.checked_sub(1)?).ok()?;
        self.items.get(i).map(|&(t, _, _)| t)
    }

    /// Items `(value, name, description)`.
    pub fn values(&self) -> Vec<(i32, &'static str, &'static str)> {
        self.items.iter().enumerate().map(|(i, &(_, n, d))| (i as i32 + 1, n, d)).collect()
    }

    /// The largest value.
    pub const fn max(&self) -> i32 {
        self.items.len() as i32
    }
}

/// The sensor configurations.
pub const SENSORS: Enumeration<Sensor> = Enumeration {
    name: "Sensor",
    items: &[
        (Sensor::Single, "single", "anemometer at the hub: observes the flown gate only"),
        (Sensor::Multiple, "multiple", "sensors along the tether: observe every gate at or below the flown gate"),
        (Sensor::Remote, "remote", "ground profiler: observes every gate"),
    ],
};

/// The altitude controllers.
pub const CONTROLLERS: Enumeration<ControllerKind> = Enumeration {
    name: "Controller",
    items: &[
        (ControllerKind::External, "external", "the altitude follows the altitude_setpoint input"),
        (ControllerKind::ExpectedEnergy, "expected_energy", "internal MPC planner, expected-energy objective"),
        (ControllerKind::Ucb, "ucb", "internal MPC planner, upper-confidence-bound objective at alpha"),
        (
            ControllerKind::ProbabilityOfImprovement,
            "probability_of_improvement",
            "internal MPC planner, probability-of-improvement objective",
        ),
    ],
};

/// The motions between gates.
pub const MOTIONS: Enumeration<Motion> = Enumeration {
    name: "Motion",
    items: &[
        (Motion::Step, "step", "the altitude jumps to its new gate at the start of the interval"),
        (Motion::Ramp, "ramp", "the altitude moves toward its target at r_max"),
    ],
};

/// The forecast models (METHOD.md 4, 11.3, 13.1, 13.2).
pub const FORECASTS: Enumeration<ForecastModel> = Enumeration {
    name: "Forecast",
    items: &[
        (ForecastModel::Persistence, "persistence", "section 4: the nearest gate observed in the last interval"),
        (ForecastModel::Memory, "memory", "section 11.3: also every gate's last observation before it"),
        (
            ForecastModel::Shear,
            "shear",
            "section 13.1: the nearest reading extrapolated by the power law of exponent shear_exponent, with sigma_hh/ht/tt as Sigma_b",
        ),
        (
            ForecastModel::Gpkf,
            "gpkf",
            "section 13.2: a Gaussian process over height around the climatology, filtered in time (the gp_* parameters)",
        ),
    ],
};

/// The GP-KF's covariances over height (`planner::forecast::gpkf::Kernel`).
pub const KERNELS: Enumeration<Kernel> = Enumeration {
    name: "Kernel",
    items: &[
        (Kernel::Exponential, "exponential", "C_ij = q exp(-|h_i - h_j| / l_h)"),
        (Kernel::SquaredExponential, "squared_exponential", "C_ij = q exp(-(h_i - h_j)^2 / (2 l_h^2))"),
    ],
};

/// The fitted values of `model` as the FMU's parameters give them (what
/// `awe fit` prints): `sigma` is the shear's `Sigma_b`, `climatology` one
/// value per operating gate, `heights` the operating gates' heights.
pub struct FitParams<'a> {
    /// The model.
    pub model: ForecastModel,
    /// `[hh, ht, tt]`: section 4's Sigma, or the shear's `Sigma_b`.
    pub sigma: [f64; 3],
    /// 13.1's exponent `beta`.
    pub shear_exponent: f64,
    /// 13.2's climatology `M_i` per operating gate (m/s).
    pub climatology: &'a [f64],
    /// The operating gates' heights (m).
    pub heights: &'a [f64],
    /// `q` (m^2/s^2).
    pub gp_variance: f64,
    /// The covariance over height.
    pub gp_kernel: Kernel,
    /// `l_h` (m).
    pub gp_length_height: f64,
    /// `l_t` (intervals).
    pub gp_length_time: f64,
    /// `r` (m^2/s^2).
    pub gp_noise: f64,
}

impl FitParams<'_> {
    /// The planner's [`Fitted`] values, checked against the limits of
    /// `planner::limits` (the error names the parameter and its limit).
    pub fn fitted(&self) -> Result<Fitted, String> {
        let fitted = match self.model {
            ForecastModel::Persistence => Fitted::Persistence,
            ForecastModel::Memory => Fitted::Memory,
            ForecastModel::Shear => Fitted::given_shear(ShearFit {
                shear_exponent: self.shear_exponent,
                sigma_hh: self.sigma[0],
                sigma_ht: self.sigma[1],
                sigma_tt: self.sigma[2],
            }),
            ForecastModel::Gpkf => Fitted::given_gpkf(
                GpFit {
                    climatology: self.climatology.to_vec(),
                    gp_variance: self.gp_variance,
                    gp_kernel: self.gp_kernel,
                    gp_length_height: self.gp_length_height,
                    gp_length_time: self.gp_length_time,
                    gp_noise: self.gp_noise,
                },
                self.heights,
            ),
        };
        fitted.validate().map_err(|e| format!("invalid parameter: {e}"))?;
        Ok(fitted)
    }
}

/// The sensor configuration of an enumeration value (1-based, as in the
/// model description).
pub fn sensor_from_fmi(v: i32) -> Option<Sensor> {
    SENSORS.from_fmi(v)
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
        CONTROLLERS.from_fmi(v)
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
        MOTIONS.from_fmi(v)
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
    /// Plan as if there were no export limit (METHOD.md 14's cap-blind
    /// controller).
    pub cap_blind: bool,
    /// The forecast model with its fitted values (METHOD.md 13).
    pub fitted: &'a Fitted,
}

/// The planner's policy for one FMU instance. The external controller has
/// one too: its forecast feeds the forecast outputs (the objective is then
/// irrelevant, expected energy is used).
#[derive(Debug, Clone)]
pub struct Controller {
    policy: planner::sim::Policy,
    /// What the planner keeps from epoch to epoch (the forecast samples
    /// and their means by `(mu, sigma)`): the same decisions, drawn faster
    /// when a cell's mean and deviation recur.
    cache: RefCell<PlanCache>,
    /// What the forecast keeps from interval to interval (the memory, the
    /// GP-KF filter; nothing for persistence and shear): part of the FMU's
    /// saved state ([`Controller::state_values`]).
    state: RefCell<RunState>,
    /// Which model (persistence forecasts its outputs from the last
    /// interval alone, as it always has).
    model: ForecastModel,
}

/// How many forecast samples an instance keeps from epoch to epoch (1 MiB):
/// less than `awe run` keeps, since an importer may run many instances.
pub const SAMPLE_CACHE_MAX: usize = 1 << 17;

impl Controller {
    /// Builds the policy; refuses parameters the planner refuses.
    pub fn new(s: &Setup<'_>) -> Result<Controller, String> {
        let objective = match s.kind {
            ControllerKind::External | ControllerKind::ExpectedEnergy => Objective::ExpectedEnergy,
            ControllerKind::Ucb => Objective::Ucb { alpha: s.alpha },
            ControllerKind::ProbabilityOfImprovement => Objective::ProbabilityOfImprovement,
        };
        let sigma = Sigma { hh: s.sigma[0], ht: s.sigma[1], tt: s.sigma[2] };
        let invalid = |e: planner::ConfigError| format!("invalid parameter: {e}");
        let policy =
            planner::sim::Policy::new(s.params.clone(), s.grid.clone(), sigma, s.sensor, objective, PlannerKind::Dp)
                .map_err(invalid)?;
        let forecaster = Forecaster::new(s.params, s.grid.heights_m(), sigma, s.sensor, s.fitted).map_err(invalid)?;
        let policy = policy.with_forecaster(forecaster).with_export_limit(planner::cap::ExportLimit::None, s.cap_blind);
        let state = RefCell::new(policy.start());
        Ok(Controller { policy, cache: RefCell::new(PlanCache::new(SAMPLE_CACHE_MAX)), state, model: s.fitted.model() })
    }

    /// The forecast's state as plain numbers, for the FMU's saved state.
    pub fn state_values(&self) -> Vec<f64> {
        self.state.borrow().values()
    }

    /// Takes back the forecast's state a saved state held after
    /// `completed` intervals, checked: its length against
    /// `Forecaster::state_len`, its counts and filter values, and the
    /// GP-KF's count of observed intervals against `completed`.
    pub fn restore_state(&self, values: &[f64], completed: u64) -> Result<(), String> {
        let state = self
            .policy
            .forecaster
            .restore(self.policy.grid.len(), values)
            .map_err(|e| format!("the forecast's state is refused: {e}"))?;
        if self.model == ForecastModel::Gpkf && values[0] != completed as f64 {
            return Err(format!(
                "the forecast's state has observed {} intervals, but {completed} are complete",
                planner::num::Num(values[0])
            ));
        }
        *self.state.borrow_mut() = state;
        Ok(())
    }

    /// One epoch after interval `t` (consecutive from 0, the launch
    /// interval), flown at gate `a_t` with `readings` (one per operating
    /// gate, NaN = not observed), which the forecast's state observes
    /// first: the forecast mean and standard deviation (m/s) per gate for
    /// the next interval (lead 1) and, when `decide`, the next gate
    /// (operating index), planned under the export limit `cap` of the next
    /// interval (kW; `+inf` for none; ignored when cap-blind).
    ///
    /// Deciding runs the planner's own epoch (`Policy::epoch_from_under`
    /// from the run's state, as the season simulator plans) and reads the
    /// lead-1 moments from its forecast, so the FMU's epoch is the planner's.
    pub fn epoch(&self, t: usize, a_t: usize, readings: &[f64], decide: bool, cap: f64) -> Result<Epoch, String> {
        let p = &self.policy;
        let mut state = self.state.borrow_mut();
        p.observe(&mut state, t, a_t, readings);
        if !decide {
            if self.model == ForecastModel::Persistence {
                return Ok((p.forecast_mean_std(a_t, readings), None));
            }
            return Ok((p.forecast_mean_std_from(&state, a_t, readings), None));
        }
        let e = p
            .epoch_from_under(&state, a_t, readings, None, cap, &mut self.cache.borrow_mut())
            .map_err(|e| format!("planner: {e}"))?;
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
        assert_eq!(Motion::from_fmi(3), None);
        assert_eq!(ControllerKind::from_fmi(i32::MIN), None);
        assert_eq!(CONTROLLERS.values()[3], (4, "probability_of_improvement", CONTROLLERS.items[3].2));
        assert_eq!((SENSORS.max(), CONTROLLERS.max(), MOTIONS.max()), (3, 4, 2));
        assert_eq!(
            (FORECASTS.from_fmi(4), KERNELS.from_fmi(2)),
            (Some(ForecastModel::Gpkf), Some(Kernel::SquaredExponential))
        );
        // The enumerations name their items as the planner does.
        for &(m, name, _) in FORECASTS.items {
            assert_eq!(m.name(), name);
        }
        for &(k, name, _) in KERNELS.items {
            assert_eq!(k.name(), name);
        }
        let s = default_sigma();
        assert!(s.iter().all(|x| x.is_finite()) && s[0] >= 0.0 && s[2] >= 0.0 && s[1] * s[1] <= s[0] * s[2]);
    }
}
