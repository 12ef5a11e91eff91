//! The C types of FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`)
//! as this FMU reads and writes them, and `fmi3Status` as the shared guard
//! and logger see it. One alias per typedef of the headers, as `fmi2.rs`
//! writes FMI 2.0's: the two lists are alike because the two ABIs are.

use crate::ffi::guard::FmiStatus;
use crate::ffi::log::Level;
use std::ffi::{c_char, c_void};

/// `fmi3Instance`: an instance handle.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's context, passed back to callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an FMU-state handle.
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean` as this FMU writes it (C99 `bool`).
pub type fmi3Boolean = bool;
/// `fmi3Boolean` as this FMU reads it: one byte, nonzero is true.
pub type fmi3BooleanIn = u8;
/// `fmi3String`.
pub type fmi3String = *const c_char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`.
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock` (a C99 `bool`), read as a byte.
pub type fmi3Clock = u8;
/// `fmi3IntervalQualifier` (an enum in C, an int here).
pub type fmi3IntervalQualifier = i32;
/// `fmi3DependencyKind` (an enum in C, an int here).
pub type fmi3DependencyKind = i32;

/// `fmi3Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi3Status {
    /// All well.
    fmi3OK = 0,
    /// Completed, with something to report.
    fmi3Warning = 1,
    /// Not completed (never returned: steps do not discard).
    fmi3Discard = 2,
    /// Failed; the instance is Terminated (FMU-state functions: refused, unchanged).
    fmi3Error = 3,
    /// The instance is unusable (never returned).
    fmi3Fatal = 4,
}

use fmi3Status::{fmi3Error, fmi3OK, fmi3Warning};

impl FmiStatus for fmi3Status {
    const ERROR: Self = fmi3Error;
    fn completed(self) -> bool {
        self <= fmi3Warning
    }
}

impl From<Level> for fmi3Status {
    fn from(level: Level) -> fmi3Status {
        match level {
            Level::Ok => fmi3OK,
            Level::Warning => fmi3Warning,
            Level::Discard => fmi3Status::fmi3Discard,
            Level::Error => fmi3Error,
        }
    }
}

/// `fmi3LogMessageCallback`: `logMessage(env, status, category, message)`.
pub type fmi3LogMessageCallback = unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

/// `fmi3IntermediateUpdateCallback` (never called: no intermediate update).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3BooleanIn,
        fmi3BooleanIn,
        fmi3BooleanIn,
        fmi3BooleanIn,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;

/// A callback of `fmi3InstantiateScheduledExecution` (never called).
pub type fmi3Callback = Option<unsafe extern "C" fn()>;
