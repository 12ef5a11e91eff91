//! FMI 2.0 Co-Simulation FMU of a buoyant airborne wind energy turbine.
//!
//! Wind at the range gates in; altitude, power, energy, sensor readings and
//! forecasts out; the altitude set by an external setpoint or by the
//! planner's own MPC policy (METHOD.md section 10). Three layers, each
//! ignorant of the one above: [`model`] (safe Rust, testable without FFI),
//! [`machine`] (the FMI 2.0 state machine) and [`ffi`] (the `extern "C"`
//! functions). [`variables`] is the single source of truth for the variables;
//! [`xml`] generates `modelDescription.xml` and the HTML documentation from it.
//! [`harness`] holds the entry points of the fuzz targets (`fuzz/`), which the
//! normal test suite calls too.

#![warn(clippy::undocumented_unsafe_blocks)]

pub mod controller;
pub mod ffi;
pub mod harness;
pub mod machine;
pub mod model;
pub mod variables;
pub mod xml;
