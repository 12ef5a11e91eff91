//! The four forecast models as one value a policy holds ([`Forecaster`],
//! with each run's [`RunState`]), dispatching to the model held, and their
//! fits ([`fit`], [`Fitted`]).

use super::gpkf::{fit_gpkf, median_spacing, FilterState, GpFilter, GpFit, GpFitReport, GpGrid, Gpkf, StateError};
use super::model::{ForecastModel, Model};
use super::shear::{fit_shear, Shear, ShearFit, ShearFitReport};
use super::{Cells, FitError, Forecast, ForecastKind, Memory, Persistence, SampleCache, Sigma, Source};
use crate::config::{ConfigError, Params};
use crate::record::Wind;
use crate::sensor::Sensor;
use serde::{Deserialize, Serialize};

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
#[derive(Debug, PartialEq)]
pub enum RunState {
    /// Persistence's: the memory under 11.3, else nothing.
    Persistence(Option<Memory>),
    /// Shear keeps nothing.
    Shear,
    /// The GP-KF's filter.
    Gpkf(GpFilter),
}

/// A copy of a filter into a filter reuses its vectors (no allocation).
impl Clone for RunState {
    fn clone(&self) -> RunState {
        match self {
            RunState::Persistence(m) => RunState::Persistence(m.clone()),
            RunState::Shear => RunState::Shear,
            RunState::Gpkf(f) => RunState::Gpkf(f.clone()),
        }
    }

    fn clone_from(&mut self, source: &RunState) {
        match (self, source) {
            (RunState::Gpkf(to), RunState::Gpkf(from)) => to.clone_from(from),
            (to, from) => *to = from.clone(),
        }
    }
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

/// Largest whole number an `f64` holds exactly (2^53): the bound of a
/// count of intervals in a saved state.
const MAX_EXACT: f64 = 9_007_199_254_740_992.0;

/// A count read back from a saved state: a whole number within `[0,
/// 2^53]`, or -1 (`None`) where `never` allows it.
fn count(part: &'static str, index: usize, value: f64, never: bool) -> Result<Option<u64>, StateError> {
    if never && value == -1.0 {
        return Ok(None);
    }
    if value.fract() != 0.0 || !(0.0..=MAX_EXACT).contains(&value) {
        return Err(StateError::Count { part, index, value, never });
    }
    Ok(Some(value as u64))
}

/// A saved state's number of values for its forecaster.
fn expect_len(part: &'static str, found: usize, expected: usize, gates: usize) -> Result<(), StateError> {
    if found != expected {
        return Err(StateError::Length { part, found, expected, gates });
    }
    Ok(())
}

impl RunState {
    /// The state as plain numbers, for a host that saves it (an FMU's
    /// state): nothing for persistence without memory and for shear; for
    /// memory `[now, seen_0 .. seen_(N-1), value_0 .. value_(N-1)]` (an
    /// interval, -1 for never; a reading, NaN for never); for the GP-KF
    /// `[intervals, m_0 .. m_(N-1), P's upper triangle row by row]`
    /// ([`FilterState`]). [`Forecaster::state_len`] values, which
    /// [`Forecaster::restore`] reads back to the same state.
    pub fn values(&self) -> Vec<f64> {
        let interval = |t: Option<usize>| t.map_or(-1.0, |t| t as f64);
        match self {
            RunState::Persistence(None) | RunState::Shear => Vec::new(),
            RunState::Persistence(Some(m)) => {
                let mut out = Vec::with_capacity(1 + 2 * m.seen.len());
                out.push(interval(m.now));
                out.extend(m.seen.iter().map(|&t| interval(t)));
                out.extend_from_slice(&m.value);
                out
            }
            RunState::Gpkf(f) => {
                let state = f.state();
                let mut out = Vec::with_capacity(1 + state.mean.len() + state.covariance.len());
                out.push(state.intervals as f64);
                out.extend_from_slice(&state.mean);
                out.extend_from_slice(&state.covariance);
                out
            }
        }
    }
}

impl Forecaster {
    /// How many values [`RunState::values`] gives for this forecaster's
    /// state over `gates` operating gates.
    pub fn state_len(&self, gates: usize) -> usize {
        match self {
            Forecaster::Persistence(p) if p.kind == ForecastKind::Memory => 1 + 2 * gates,
            Forecaster::Persistence(_) | Forecaster::Shear(_) => 0,
            Forecaster::Gpkf(_) => 1 + gates + gates * (gates + 1) / 2,
        }
    }

    /// The state that [`RunState::values`] saved as `values`, over `gates`
    /// operating gates, checked: its length, whole intervals, finite
    /// filter values and variances `>= 0`.
    pub fn restore(&self, gates: usize, values: &[f64]) -> Result<RunState, StateError> {
        expect_len("state", values.len(), self.state_len(gates), gates)?;
        Ok(match self {
            Forecaster::Persistence(p) if p.kind == ForecastKind::Memory => {
                let now = count("now", 0, values[0], true)?;
                let mut memory = Memory::new(gates);
                memory.now = now.map(|t| t as usize);
                for (j, &t) in values[1..=gates].iter().enumerate() {
                    memory.seen[j] = count("seen", j, t, true)?.map(|t| t as usize);
                }
                memory.value.copy_from_slice(&values[1 + gates..]);
                RunState::Persistence(Some(memory))
            }
            Forecaster::Persistence(_) => RunState::Persistence(None),
            Forecaster::Shear(_) => RunState::Shear,
            Forecaster::Gpkf(g) => {
                expect_len("state", gates, g.gates(), g.gates())?;
                let intervals = count("intervals", 0, values[0], false)?.unwrap_or(0);
                let state = FilterState {
                    intervals,
                    mean: values[1..=gates].to_vec(),
                    covariance: values[1 + gates..].to_vec(),
                };
                RunState::Gpkf(g.restore(&state)?)
            }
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

    fn forecast_cells(&self, sources: &[Source], cells: Cells<'_>, cache: &mut SampleCache) -> Forecast {
        match self {
            Forecaster::Persistence(p) => Model::forecast_cells(p, sources, cells, cache),
            Forecaster::Shear(s) => s.forecast_cells(sources, cells, cache),
            Forecaster::Gpkf(g) => g.forecast_cells(sources, cells, cache),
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
    /// Shear's values given as they are (e.g. an FMU's parameters), not
    /// fitted here: the report's counts are 0.
    pub fn given_shear(fit: ShearFit) -> Fitted {
        Fitted::Shear(ShearFitReport { fit, pairs: 0, intervals: 0 })
    }

    /// The GP-KF's values given as they are for the operating gates at
    /// `heights` (m), not fitted here: the report's counts and
    /// log-likelihood are 0, nothing is on a grid's edge.
    pub fn given_gpkf(fit: GpFit, heights: &[f64]) -> Fitted {
        Fitted::Gpkf(GpFitReport {
            fit,
            heights_m: heights.to_vec(),
            spacing_m: median_spacing(heights),
            intervals: 0,
            log_likelihood: 0.0,
            points: 0,
            at_grid_edge: Vec::new(),
        })
    }

    /// Checks the fitted values against the limits (those of
    /// [`Forecaster::new`], which also checks them against the gates):
    /// for the GP-KF, one climatology value and one height per gate.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Fitted::Persistence | Fitted::Memory => Ok(()),
            Fitted::Shear(report) => report.fit.validate(),
            Fitted::Gpkf(report) => {
                let gates = report.heights_m.len();
                report.fit.validate(gates)
            }
        }
    }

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
