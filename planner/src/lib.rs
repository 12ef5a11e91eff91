//! Altitude planning for buoyant airborne wind energy (AWE) turbines.
//!
//! The science of `METHOD.md` as a library: wind records ([`record`]), the
//! plant's power model ([`model`]), the operating gate grid ([`grid`]), sensor
//! configurations ([`sensor`]), the persistence forecast ([`forecast`]), the
//! control objectives ([`objective`]), the horizon solvers ([`solve`]), the
//! closed-loop season simulator with its baselines ([`sim`]), the study
//! ([`study`]) and its honest evaluation ([`evaluation`], [`bootstrap`]).

pub mod bootstrap;
pub mod cli;
pub mod compare;
pub mod config;
pub mod evaluation;
pub mod forecast;
pub mod grid;
pub mod model;
pub mod names;
pub mod objective;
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
