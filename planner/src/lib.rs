//! Altitude planning for buoyant airborne wind energy (AWE) turbines.
//!
//! The science of `METHOD.md` as a library: parameters ([`config`]) and
//! their limits ([`limits`]), numbers in messages ([`num`]), the reading of
//! text files ([`text`]), wind records ([`record`]), the plant's power model
//! ([`power`]) and its power under a set of parameters ([`plant`]), the
//! export limit of the grid ([`cap`]), the
//! operating gates ([`grid`]), sensor configurations ([`sensor`]), the
//! persistence forecast ([`forecast`]), the control objectives
//! ([`objective`]), the horizon solvers ([`solve`]), the planning epoch and
//! the closed-loop season simulator with its baselines ([`sim`]), the honest
//! evaluation of METHOD.md section 11 ([`evaluation`], with the paired
//! day-block [`bootstrap`]), and the runs that produce reports: the study
//! ([`study`]), the planner comparison ([`compare`]) and the scaling study
//! ([`scale`]). It reads no file but the wind records, power tables and
//! export limit series, each through the one check of a file's kind and
//! size ([`files`]), and writes none (long runs can be stopped early through [`cancel`]): the
//! front end (`awe-cli`), the FMU (`awe-fmu`) and other callers do their own
//! input and output. `docs/architecture.md` draws the modules' floors.

pub mod bootstrap;
pub mod cancel;
pub mod cap;
pub mod compare;
pub mod config;
pub mod evaluation;
pub mod files;
mod floatkey;
pub mod forecast;
pub mod grid;
pub mod limits;
pub mod names;
pub mod num;
pub mod objective;
pub mod plant;
pub mod power;
pub mod record;
pub mod report;
pub mod scale;
pub mod sensor;
pub mod sim;
mod simd;
pub mod solve;
pub mod stats;
pub mod study;
pub mod text;
pub mod truncnorm;
mod vecmath;

/// The vectorized `erfc` of the quantile kernels, for the benchmarks only.
#[doc(hidden)]
pub use vecmath::bench_support as vecmath_bench;

pub use config::{ConfigError, Params};
pub use grid::Grid;
pub use objective::Objective;
pub use record::Record;
pub use sensor::Sensor;
