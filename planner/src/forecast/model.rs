//! The one interface of the four forecast models ([`Model`]), which each
//! model implements (persistence and memory here), and which of them a
//! run uses ([`ForecastModel`]); [`super::Forecaster`] holds one of them.
//!
//! A run starts its state at the first evaluated interval
//! ([`Model::start`]), shows it every interval it flew ([`Model::observe`]:
//! the model reads the gates its sensor observed), and at each epoch asks
//! for section 4's layout: every lead's mean and variance at every
//! operating gate, lead outer ([`Model::sources_into`]), which
//! [`Model::forecast_from`] samples (or [`Model::forecast_cells`], the
//! cells a plan can reach). The objectives, the solvers and the season
//! simulator see only the [`Forecast`].

use super::{Cells, Forecast, ForecastKind, Memory, Observation, Persistence, SampleCache, Sigma, Source};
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

    /// Section 4's samples of `sources` at `cells`, through `cache`.
    fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast;

    /// Section 4's samples of `sources` at every cell, through `cache`.
    fn forecast_from(&self, sources: &[Source], cache: &mut SampleCache) -> Forecast {
        self.forecast_cells(sources, Cells::All, cache)
    }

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

    fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        Persistence::forecast_cells(self, sources, cells, cache)
    }
}
