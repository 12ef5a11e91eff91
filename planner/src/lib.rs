//! Altitude planning for buoyant airborne wind energy (AWE) turbines.
//!
//! The science of `METHOD.md` as a library: parameters and their limits
//! ([`config`]), numbers in messages ([`num`]), wind records ([`record`]), the plant's power model
//! ([`power`]), the operating gates ([`grid`]), sensor configurations
//! ([`sensor`]), the persistence forecast ([`forecast`]), the control
//! objectives ([`objective`]), the horizon solvers ([`solve`]), the planning
//! epoch and the closed-loop season simulator with its baselines ([`sim`]),
//! the honest evaluation of METHOD.md section 11 ([`evaluation`], with the
//! paired day-block [`bootstrap`]), and the runs that produce reports: the
//! study ([`study`]), the planner
//! comparison ([`compare`]) and the scaling study ([`scale`]). It reads no
//! file but the wind records and the power tables, each through the one
//! check of a file's kind and size ([`files`]), and writes none (long runs
//! can be stopped early through [`cancel`]): the front end (`awe-cli`), the
//! FMU (`awe-fmu`) and other callers do their own input and output.

pub mod bootstrap;
pub mod cancel;
pub mod compare;
pub mod config;
pub mod evaluation;
pub mod files;
mod floatkey;
pub mod forecast;
pub mod grid;
pub mod names;
pub mod num;
pub mod objective;
pub mod power;
pub mod record;
pub mod report;
pub mod scale;
pub mod sensor;
pub mod sim;
pub mod solve;
pub mod stats;
pub mod study;
pub mod truncnorm;

pub use config::{ConfigError, Params};
pub use grid::Grid;
pub use objective::Objective;
pub use record::Record;
pub use sensor::Sensor;
