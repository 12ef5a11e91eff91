//! FMI 2.0 and FMI 3.0 Co-Simulation FMU of a buoyant airborne wind energy
//! turbine: one model, one variable table, one library exporting both ABIs.
//!
//! Wind at the range gates in; altitude, power, energy, sensor readings and
//! forecasts out; the altitude set by an external setpoint or by the
//! planner's own MPC policy (METHOD.md section 10). Layers, each ignorant
//! of the ones above it:
//!
//! 0. [`identity`] (model identifier, GUID, log categories, the hash, FMI
//!    version strings) and [`lifecycle`] (the instance states a saved state
//!    carries): leaves;
//! 1. [`model`]: the co-simulation model in safe Rust, testable without FFI,
//!    over [`variables`] (the single source of truth for the variables) and
//!    [`controller`] (the adapter to the planner);
//! 2. [`machine`]: the FMI 2.0 and FMI 3.0 state machines;
//! 3. [`ffi`]: the `extern "C"` functions of FMI 2.0 ([`ffi::fmi2`]) and FMI
//!    3.0 ([`ffi::fmi3`]), each generated from one table, over one guard
//!    and one instance type that neither interface module is imported by.
//!
//! [`xml`] generates the FMI 2.0 `modelDescription.xml` and the HTML
//! documentation, [`xml3`] the FMI 3.0 `modelDescription.xml`; only
//! the tools and the tests use it. [`harness`] holds the entry points of the
//! fuzz targets (`fuzz/`), which the normal test suite calls too.

#![warn(clippy::undocumented_unsafe_blocks)]

pub mod controller;
pub mod ffi;
pub mod harness;
pub mod identity;
pub mod lifecycle;
pub mod machine;
pub mod model;
pub mod variables;
pub mod xml;
pub mod xml3;
