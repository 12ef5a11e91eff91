//! The one interface of the four forecast models ([`Model`]), the models
//! as one value the planner can hold ([`Forecaster`], with each run's
//! [`RunState`]), and their fits ([`fit`], [`Fitted`]).
//!
//! A run starts its state at the first evaluated interval
//! ([`Model::start`]), shows it every interval it flew ([`Model::observe`]:
//! the model reads the gates its sensor observed), and at each epoch asks
//! for section 4's layout: every lead's mean and variance at every
//! operating gate, lead outer ([`Model::sources_into`]), which
//! [`Model::forecast_from`] samples. The objectives, the solvers and the
//! season simulator see only the [`Forecast`].

use super::gpkf::{fit_gpkf, GpFilter, GpFitReport, GpGrid, Gpkf};
use super::shear::{fit_shear, Shear, ShearFitReport};
use super::{FitError, Forecast, ForecastKind, Memory, Observation, Persistence, SampleCache, Sigma, Source};
use crate::config::{ConfigError, Params};
use crate::record::Wind;
use crate::sensor::Sensor;
use serde::{Deserialize, Serialize};

/// Which forecast model (METHOD.md 4, 11.3, 13.1, 13.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForecastModel {
    /// Section 4: the nearest gate observed in the last interval.
    #[default]
    Persistence,
    /// Section 11.3: also every gate's last observation before it.
    Memory,
    /// Section 13.1: the nearest reading extrapolated by a fitted power law.
    Shear,
    /// Section 13.2: a Gaussian process over height, filtered in time.
    Gpkf,
}

crate::names::named!(ForecastModel, "forecast", "persistence, memory, shear or gpkf", [
    Persistence => "persistence",
    Memory => "memory",
    Shear => "shear",
    Gpkf => "gpkf",
]);

impl From<ForecastKind> for ForecastModel {
    fn from(kind: ForecastKind) -> ForecastModel {
        match kind {
            ForecastKind::Persistence => ForecastModel::Persistence,
            ForecastKind::Memory => ForecastModel::Memory,
        }
    }
}

impl ForecastModel {
    /// Whether the model has values fitted on the record (13.1, 13.2).
    pub fn is_fitted(self) -> bool {
        matches!(self, ForecastModel::Shear | ForecastModel::Gpkf)
    }
}

/// A forecast model: what a run keeps between epochs and the moments it
/// forecasts from it.
pub trait Model {
    /// What one run keeps between epochs (nothing, a [`Memory`], a filter).
    type State: Clone + std::fmt::Debug;

    /// Which model.
    fn model(&self) -> ForecastModel;

    /// The sensor configuration whose observations the model reads.
    fn sensor(&self) -> Sensor;

    /// Horizon `T`.
    fn leads(&self) -> usize;

    /// A run's state at the first evaluated interval, over `gates`
    /// operating gates (nothing observed yet).
    fn start(&self, gates: usize) -> Self::State;

    /// Shows the state interval `t` (numbered as the caller likes,
    /// consecutive), flown at gate `a_t`: `row` holds the interval's wind at
    /// every operating gate, of which only the gates the sensor observes
    /// are read.
    fn observe(&self, state: &mut Self::State, t: usize, a_t: usize, row: &[f64]);

    /// The forecast's moments at the epoch after the last observed
    /// interval, flown at `a_t` with `readings` (one per operating gate;
    /// unobserved ones unread), into `out`: every lead's [`Source`] at
    /// every gate, lead outer (`out[(s - 1) * N + i]`). `sigma` is the
    /// epoch's `Sigma` under 11.2 (`Sigma_b` for shear); `None`: the
    /// model's own. Shear and GP-KF allocate nothing once `out` has its
    /// capacity; persistence and memory build their sources as before.
    fn sources_into(
        &self,
        state: &Self::State,
        a_t: usize,
        readings: &[f64],
        sigma: Option<Sigma>,
        out: &mut Vec<Source>,
    );

    /// Section 4's samples of `sources`, through `cache`.
    fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast;

    /// The sampled forecast at the epoch after the last observed interval.
    fn forecast(&self, state: &Self::State, a_t: usize, readings: &[f64], sigma: Option<Sigma>) -> Forecast {
        let mut sources = Vec::new();
        self.sources_into(state, a_t, readings, sigma, &mut sources);
        self.forecast_from(&sources, &mut SampleCache::default())
    }
}

/// Sections 4 and 11.3: the state is the memory (11.3) or nothing.
impl Model for Persistence {
    type State = Option<Memory>;

    fn model(&self) -> ForecastModel {
        self.kind.into()
    }

    fn sensor(&self) -> Sensor {
        self.sensor
    }

    fn leads(&self) -> usize {
        self.leads
    }

    fn start(&self, gates: usize) -> Option<Memory> {
        (self.kind == ForecastKind::Memory).then(|| Memory::new(gates))
    }

    fn observe(&self, state: &mut Option<Memory>, t: usize, a_t: usize, row: &[f64]) {
        if let Some(memory) = state {
            memory.observe(t, self.sensor, a_t, row);
        }
    }

    fn sources_into(
        &self,
        state: &Option<Memory>,
        a_t: usize,
        readings: &[f64],
        sigma: Option<Sigma>,
        out: &mut Vec<Source>,
    ) {
        *out = self.sources(&Observation { a_t, readings, memory: state.as_ref(), sigma });
    }

    fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast {
        Persistence::forecast_from(self, sources, cache)
    }
}

/// One of the four models, as a policy holds it.
#[derive(Debug, Clone, PartialEq)]
pub enum Forecaster {
    /// Persistence (section 4) or memory (11.3), by its kind.
    Persistence(Persistence),
    /// Shear (13.1).
    Shear(Shear),
    /// GP-KF (13.2).
    Gpkf(Gpkf),
}

/// One run's state under a [`Forecaster`], made by its [`Model::start`].
#[derive(Debug, Clone, PartialEq)]
pub enum RunState {
    /// Persistence's: the memory under 11.3, else nothing.
    Persistence(Option<Memory>),
    /// Shear keeps nothing.
    Shear,
    /// The GP-KF's filter.
    Gpkf(GpFilter),
}

impl Forecaster {
    /// The forecaster of `fitted`'s model for `sensor` on the operating
    /// gates at `heights` (m): persistence and memory with section 4's
    /// `sigma`, shear and GP-KF with their fitted values (checked against
    /// the limits; `sigma` unused).
    pub fn new(
        params: &Params,
        heights: &[f64],
        sigma: Sigma,
        sensor: Sensor,
        fitted: &Fitted,
    ) -> Result<Forecaster, ConfigError> {
        Ok(match fitted {
            Fitted::Persistence => Forecaster::Persistence(Persistence::new(params, sigma, sensor)),
            Fitted::Memory => {
                Forecaster::Persistence(Persistence::new(params, sigma, sensor).with_kind(ForecastKind::Memory))
            }
            Fitted::Shear(report) => Forecaster::Shear(Shear::new(params, heights, report.fit, sensor)?),
            Fitted::Gpkf(report) => Forecaster::Gpkf(Gpkf::new(params, heights, report.fit.clone(), sensor)?),
        })
    }
}

/// Panics with the message of a run state made by another forecaster.
fn mismatch() -> ! {
    panic!("a run's state comes from its own forecaster's `start`")
}

/// Dispatches to the model held.
///
/// # Panics
///
/// When given a [`RunState`] that another kind of forecaster started.
impl Model for Forecaster {
    type State = RunState;

    fn model(&self) -> ForecastModel {
        match self {
            Forecaster::Persistence(p) => p.model(),
            Forecaster::Shear(s) => s.model(),
            Forecaster::Gpkf(g) => g.model(),
        }
    }

    fn sensor(&self) -> Sensor {
        match self {
            Forecaster::Persistence(p) => p.sensor,
            Forecaster::Shear(s) => s.sensor,
            Forecaster::Gpkf(g) => g.sensor,
        }
    }

    fn leads(&self) -> usize {
        match self {
            Forecaster::Persistence(p) => Model::leads(p),
            Forecaster::Shear(s) => s.leads(),
            Forecaster::Gpkf(g) => g.leads(),
        }
    }

    fn start(&self, gates: usize) -> RunState {
        match self {
            Forecaster::Persistence(p) => RunState::Persistence(p.start(gates)),
            Forecaster::Shear(_) => RunState::Shear,
            Forecaster::Gpkf(g) => RunState::Gpkf(g.filter()),
        }
    }

    fn observe(&self, state: &mut RunState, t: usize, a_t: usize, row: &[f64]) {
        match (self, state) {
            (Forecaster::Persistence(p), RunState::Persistence(m)) => Model::observe(p, m, t, a_t, row),
            (Forecaster::Shear(_), RunState::Shear) => {}
            (Forecaster::Gpkf(g), RunState::Gpkf(f)) => g.observe(f, a_t, row),
            _ => mismatch(),
        }
    }

    fn sources_into(
        &self,
        state: &RunState,
        a_t: usize,
        readings: &[f64],
        sigma: Option<Sigma>,
        out: &mut Vec<Source>,
    ) {
        match (self, state) {
            (Forecaster::Persistence(p), RunState::Persistence(m)) => p.sources_into(m, a_t, readings, sigma, out),
            (Forecaster::Shear(s), RunState::Shear) => s.sources_into(&(), a_t, readings, sigma, out),
            (Forecaster::Gpkf(g), RunState::Gpkf(f)) => g.sources_into(f, a_t, readings, sigma, out),
            _ => mismatch(),
        }
    }

    fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast {
        match self {
            Forecaster::Persistence(p) => p.forecast_from(sources, cache),
            Forecaster::Shear(s) => Model::forecast_from(s, sources, cache),
            Forecaster::Gpkf(g) => Model::forecast_from(g, sources, cache),
        }
    }
}

/// A model's fitted values (METHOD.md 13), done once and shared by every
/// run: nothing for persistence and memory (section 4's `Sigma` is
/// estimated where it always was), 13.1's for shear, 13.2's for GP-KF. In
/// files, the model under `forecast` beside its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "forecast", rename_all = "snake_case")]
pub enum Fitted {
    /// Section 4.
    Persistence,
    /// Section 11.3.
    Memory,
    /// Section 13.1.
    Shear(ShearFitReport),
    /// Section 13.2.
    Gpkf(GpFitReport),
}

impl Fitted {
    /// Which model.
    pub fn model(&self) -> ForecastModel {
        match self {
            Fitted::Persistence => ForecastModel::Persistence,
            Fitted::Memory => ForecastModel::Memory,
            Fitted::Shear(_) => ForecastModel::Shear,
            Fitted::Gpkf(_) => ForecastModel::Gpkf,
        }
    }
}

/// Fits `model` to `wind`, the fitting data (METHOD.md 13: the whole
/// record, or its training part under `sigma = train | online`) on the
/// operating gates at `heights` (m); the GP-KF searches `grid`.
pub fn fit(model: ForecastModel, wind: &Wind, heights: &[f64], grid: &GpGrid) -> Result<Fitted, FitError> {
    Ok(match model {
        ForecastModel::Persistence => Fitted::Persistence,
        ForecastModel::Memory => Fitted::Memory,
        ForecastModel::Shear => Fitted::Shear(fit_shear(wind, heights)?),
        ForecastModel::Gpkf => Fitted::Gpkf(fit_gpkf(wind, heights, grid)?),
    })
}
