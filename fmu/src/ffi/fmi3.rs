//! The FMI 3.0 C ABI: every function of `fmi3Functions.h`, `extern "C"`,
//! for a Co-Simulation FMU without event mode, clocks or intermediate
//! update, over the same guard, instance and model as the FMI 2.0 ABI
//! ([`crate::ffi`]); one library exports both (the symbol names do not
//! clash).
//!
//! The instance functions are one table (`fmi_functions!`, as for FMI 2.0):
//! each row has its allowed-state mask ([`crate::machine`], FMI 3.0 names)
//! and runs through the shared guard (live-instance and interface check,
//! state mask, `catch_unwind`, logging, transition). What differs from FMI
//! 2.0:
//!
//! - arrays: a value reference names one variable of the FMI 3 view of the
//!   variable table ([`var::lookup3`]), a per-gate row being one array, and
//!   `nValues` must equal the number of elements the value references hold
//!   (checked before anything is read or written);
//! - types: `Float64`, `Int32`, `UInt64`, `Boolean`, and Enumerations
//!   through `fmi3GetInt64`/`fmi3SetInt64`; the accessor must match the
//!   variable's type; `time` is read-only;
//! - `fmi3Boolean` arguments are read as bytes (any nonzero byte is true),
//!   so that a value other than 0 or 1 from C is not undefined behaviour;
//! - messages are plain text (not format strings) and name FMI 3 functions;
//! - the functions of what this FMU does not provide (Model Exchange,
//!   Scheduled Execution, event mode, clocks, configuration mode,
//!   derivatives, dependencies) exist and fail with `fmi3Error` and a
//!   message saying so.

use super::guard::{self, FmiStatus};
use super::instance::{
    deserialize_fmu_state, do_step, fmu_state_size, free_fmu_state, get_fmu_state, get_strings, serialize_fmu_state,
    set_debug_logging, set_fmu_state, set_strings, Instance,
};
use super::log::{c_message, Level, Sink};
use super::{fmi_functions, non_null, slice, slice_mut};
use crate::identity::{self, LOG_CATEGORIES, LOG_EVENTS, LOG_STATUS_ERROR};
use crate::machine::{states, Function, State, ANY_INSTANTIATED, GETTABLE3, SETTABLE3, STEP_MODE};
use crate::model::{Model, ModelError};
use crate::variables::{self as var, Fmi3Type, TIME_VR};
use planner::num::Num;
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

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

/// A message of the shared model, which names FMI 2.0 functions, with the
/// FMI 3.0 names instead.
fn fmi3_names(msg: &str) -> String {
    const NAMES: [(&str, &str); 6] = [
        ("fmi2SetReal", "fmi3SetFloat64"),
        ("fmi2GetReal", "fmi3GetFloat64"),
        ("fmi2SetInteger", "fmi3SetInt32/fmi3SetInt64"),
        ("fmi2GetInteger", "fmi3GetInt32/fmi3GetInt64"),
        ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
        ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ];
    if !msg.contains("fmi2") {
        return msg.to_string();
    }
    let mut m = msg.to_string();
    for (a, b) in NAMES {
        m = m.replace(a, b);
    }
    m.replace("fmi2", "fmi3")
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

/// The `logMessage` of `fmi3InstantiateCoSimulation` (NULL: no logging),
/// with the instance's environment.
struct Logger {
    logger: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
}

impl Sink for Logger {
    fn fmi3(&self) -> bool {
        true
    }

    fn localize(&self, msg: &str) -> String {
        fmi3_names(msg)
    }

    fn send(&self, level: Level, category: &str, msg: &str) {
        let Some(logger) = self.logger else { return };
        let category = c_message(category, '#');
        let message = c_message(msg, '#');
        // SAFETY: `logger` is the importer's callback given to
        // fmi3InstantiateCoSimulation; the strings are valid, NUL-terminated
        // and outlive the call.
        unsafe { logger(self.env, level.into(), category.as_ptr(), message.as_ptr()) };
    }
}

// ------------------------------------------------------------------------
// Functions without an instance
// ------------------------------------------------------------------------

/// `fmi3GetVersion`: `"3.0"`.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    identity::FMI3_VERSION.as_ptr()
}

/// The instance name, or an empty one for NULL.
///
/// # Safety
/// `p` must be NULL or NUL-terminated.
unsafe fn name_of(p: fmi3String) -> CString {
    if p.is_null() {
        CString::default()
    } else {
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_owned()
    }
}

/// Logs why an instantiation was refused (when a logger was given) and
/// returns NULL.
fn refuse(logger: Option<fmi3LogMessageCallback>, env: *mut c_void, func: &str, msg: &str) -> fmi3Instance {
    let category = LOG_CATEGORIES[LOG_STATUS_ERROR].0;
    Logger { logger, env }.send(Level::Error, category, &format!("{func}: {msg}"));
    std::ptr::null_mut()
}

/// `fmi3InstantiateCoSimulation`: checks the name, the token and the
/// requested features (no event mode, no intermediate variables); returns
/// NULL (after logging why, when a logger was given, whatever `loggingOn`:
/// the standard asks for the reason of a failed instantiation) on failure.
/// `logMessage` may be NULL (no logging); with `loggingOn == false` the
/// instance still logs its warnings and errors (with the reason), and its
/// debug messages once `fmi3SetDebugLogging` switches logging on.
///
/// # Safety
/// String arguments must be NULL or NUL-terminated; the callbacks NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3BooleanIn,
    loggingOn: fmi3BooleanIn,
    eventModeUsed: fmi3BooleanIn,
    _earlyReturnAllowed: fmi3BooleanIn,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: contract of this function.
        let name = unsafe { name_of(instanceName) };
        let env = instanceEnvironment;
        if name.as_bytes().is_empty() {
            return refuse(logMessage, env, F, "instanceName must be a non-empty string");
        }
        if instantiationToken.is_null() {
            return refuse(logMessage, env, F, "instantiationToken must not be NULL");
        }
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        let token = unsafe { CStr::from_ptr(instantiationToken) }.to_string_lossy();
        if token != identity::INSTANTIATION_TOKEN {
            let msg = format!(
                "instantiationToken = {token} does not match this binary's {}: modelDescription.xml and binary are from different builds",
                identity::INSTANTIATION_TOKEN
            );
            return refuse(logMessage, env, F, &msg);
        }
        if eventModeUsed != 0 {
            return refuse(
                logMessage,
                env,
                F,
                "eventModeUsed = true, but this FMU has no event mode (hasEventMode=\"false\")",
            );
        }
        if nRequiredIntermediateVariables != 0 {
            let msg = format!(
                "nRequiredIntermediateVariables = {nRequiredIntermediateVariables}, but this FMU has no intermediate update (providesIntermediateUpdate=\"false\")"
            );
            return refuse(logMessage, env, F, &msg);
        }
        let resources = if resourcePath.is_null() {
            None
        } else {
            // SAFETY: non-null and NUL-terminated by the caller's contract.
            let dir = unsafe { CStr::from_ptr(resourcePath) }.to_string_lossy().into_owned();
            (!dir.is_empty()).then(|| std::path::PathBuf::from(dir))
        };
        guard::register(Instance::new(Box::new(Logger { logger: logMessage, env }), loggingOn != 0, resources))
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange`: this FMU is Co-Simulation only; logs
/// why and returns NULL.
///
/// # Safety
/// `instanceName` must be NULL or NUL-terminated; `logMessage` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3BooleanIn,
    _loggingOn: fmi3BooleanIn,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let msg = "not supported: this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)";
        refuse(logMessage, instanceEnvironment, "fmi3InstantiateModelExchange", msg)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateScheduledExecution`: this FMU is Co-Simulation only;
/// logs why and returns NULL.
///
/// # Safety
/// `instanceName` must be NULL or NUL-terminated; `logMessage` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3BooleanIn,
    _loggingOn: fmi3BooleanIn,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _clockUpdate: fmi3Callback,
    _lockPreemption: fmi3Callback,
    _unlockPreemption: fmi3Callback,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let msg = "not supported: this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)";
        refuse(logMessage, instanceEnvironment, "fmi3InstantiateScheduledExecution", msg)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3FreeInstance`: frees the instance and its FMU states, in every
/// state; anything but a live FMI 3.0 instance is ignored. From a callback
/// of the instance, the instance is freed when the call that made the
/// callback returns.
#[no_mangle]
pub extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    guard::free_instance(instance, true);
}

// ------------------------------------------------------------------------
// Values: arrays and types
// ------------------------------------------------------------------------

/// The accessor families of FMI 3.0 this FMU has variables for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Access {
    Float64,
    Int32,
    /// Also the Enumerations.
    Int64,
    UInt64,
    Boolean,
    String,
}

impl Access {
    fn of(t: Fmi3Type) -> Access {
        match t {
            Fmi3Type::Float64 => Access::Float64,
            Fmi3Type::Int32 => Access::Int32,
            Fmi3Type::UInt64 => Access::UInt64,
            Fmi3Type::Enumeration(_) => Access::Int64,
            Fmi3Type::Boolean => Access::Boolean,
            Fmi3Type::String => Access::String,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Access::Float64 => "Float64",
            Access::Int32 => "Int32",
            Access::Int64 => "Int64",
            Access::UInt64 => "UInt64",
            Access::Boolean => "Boolean",
            Access::String => "String",
        }
    }
}

/// The store slots `(first, count)` of value reference `r` for an accessor
/// of `access`, or why not.
fn resolve(r: u32, access: Access) -> Result<(u32, usize), String> {
    if r == TIME_VR {
        return if access == Access::Float64 {
            Ok((TIME_VR, 1))
        } else {
            Err(format!("value reference {r} is `time`, a Float64 variable: use fmi3GetFloat64"))
        };
    }
    let v = var::lookup3(r).ok_or_else(|| format!("unknown value reference {r}"))?;
    let want = Access::of(v.ty());
    if want != access {
        return Err(format!(
            "value reference {r} is `{}`, a {} variable: use fmi3Get{}/fmi3Set{}",
            v.spec.name,
            v.ty().name(),
            want.name(),
            want.name()
        ));
    }
    Ok((r, v.spec.count))
}

/// Every `(first, count)` of `vrs`, after checking that their elements
/// add up to `n_values`.
fn resolve_all(vrs: &[u32], access: Access, n_values: usize) -> Result<Vec<(u32, usize)>, String> {
    let slots = vrs.iter().map(|&r| resolve(r, access)).collect::<Result<Vec<_>, _>>()?;
    let total: usize = slots.iter().map(|&(_, n)| n).sum();
    if total != n_values {
        return Err(format!(
            "nValues = {n_values}, but the {} value reference(s) given hold {total} value(s)",
            vrs.len()
        ));
    }
    Ok(slots)
}

/// Shared body of the getters: every element of every value reference, in order.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements, `values` NULL or to `n_values`.
unsafe fn get3<T>(
    i: &mut Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    access: Access,
    f: impl Fn(&Model, u32) -> Result<T, ModelError>,
) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    let slots = resolve_all(vrs, access, n_values)?;
    // SAFETY: contract of this function.
    let out = unsafe { slice_mut(values, n_values, "values") }?;
    let mut k = 0;
    for (first, count) in slots {
        for j in 0..count as u32 {
            out[k] = f(&i.model, first + j).map_err(|e| e.0)?;
            k += 1;
        }
    }
    Ok(fmi3OK)
}

/// Shared body of the setters: every element of every value reference, in order.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements, `values` NULL or to `n_values`.
unsafe fn set3<T: Copy>(
    i: &mut Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    access: Access,
    f: impl Fn(&mut Model, u32, T) -> Result<(), ModelError>,
) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    let slots = resolve_all(vrs, access, n_values)?;
    if slots.iter().any(|&(first, _)| first == TIME_VR) {
        return Err("`time` is the independent variable and cannot be set".into());
    }
    // SAFETY: contract of this function.
    let values = unsafe { slice(values, n_values, "values") }?;
    let mut k = 0;
    for (first, count) in slots {
        for j in 0..count as u32 {
            f(&mut i.model, first + j, values[k]).map_err(|e| e.0)?;
            k += 1;
        }
    }
    Ok(fmi3OK)
}

/// Shared body of the accessors of types this FMU has no variables of
/// (`Float32`, the small integers, `String`, `Binary`, `Clock`): only the
/// empty call succeeds.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements.
unsafe fn none_of(vr: *const fmi3ValueReference, nvr: usize, n_values: usize, ty: &str) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    if let Some(r) = vrs.first() {
        return Err(format!("unknown value reference {r}: this FMU has no {ty} variables"));
    }
    if n_values != 0 {
        return Err(format!("nValues = {n_values}, but no value reference was given"));
    }
    Ok(fmi3OK)
}

/// The message of a function this FMU does not provide.
fn unsupported<T>(why: &str) -> Result<T, String> {
    Err(format!("not supported: {why}"))
}

const NO_ME: &str = "this FMU implements Co-Simulation only, not Model Exchange";
const NO_EVENTS: &str =
    "this FMU has no event mode (hasEventMode=\"false\"): fmi3ExitInitializationMode enters Step Mode";
const NO_CLOCKS: &str = "this FMU has no clocks";
const NO_CONFIG: &str =
    "this FMU has no structural parameters (the number of gates is fixed), so no configuration mode";

fn to_i32(r: u32, x: i64) -> Result<i32, ModelError> {
    i32::try_from(x).map_err(|_| ModelError(format!("value reference {r}: {x} is outside the range of this variable")))
}

fn to_u64(r: u32, x: i32) -> Result<u64, ModelError> {
    u64::try_from(x).map_err(|_| ModelError(format!("value reference {r}: count {x} is negative (internal error)")))
}

// ------------------------------------------------------------------------
// Instance functions: the table
// ------------------------------------------------------------------------

fmi_functions! {
    instance: fmi3Instance, status: fmi3Status, defaults: Function::DEFAULT3;

    /// `fmi3SetDebugLogging`: switches debug logging and categories.
    ///
    /// # Safety
    /// `categories` must be NULL or point to `nCategories` NUL-terminated strings.
    unsafe fn fmi3SetDebugLogging(loggingOn: fmi3BooleanIn, nCategories: usize, categories: *const fmi3String) {
        mask: ANY_INSTANTIATED,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set_debug_logging(i, loggingOn != 0, categories, nCategories) }?;
        Ok(fmi3OK)
    }

    /// `fmi3EnterInitializationMode`: start and (optional) stop time; the
    /// tolerance is unused.
    fn fmi3EnterInitializationMode(
        _toleranceDefined: fmi3BooleanIn,
        _tolerance: fmi3Float64,
        startTime: fmi3Float64,
        stopTimeDefined: fmi3BooleanIn,
        stopTime: fmi3Float64,
    ) { mask: states(&[State::Instantiated]), then: Some(State::InitializationMode) } |i| {
        i.model.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime)).map_err(|e| e.0)?;
        Ok(fmi3OK)
    }

    /// `fmi3ExitInitializationMode`: validates the parameters, initializes
    /// and enters Step Mode (no event mode).
    fn fmi3ExitInitializationMode() { mask: states(&[State::InitializationMode]), then: Some(STEP_MODE) } |i| {
        i.model.exit_initialization().map_err(|e| e.0)?;
        i.log(Level::Ok, LOG_EVENTS, &format!("initialized at t = {} s", Num(i.model.time())));
        Ok(fmi3OK)
    }

    /// `fmi3EnterEventMode`: not supported (no event mode).
    fn fmi3EnterEventMode() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_EVENTS) }

    /// `fmi3Terminate`.
    fn fmi3Terminate() { mask: states(&[STEP_MODE]), then: Some(State::Terminated) } |_| { Ok(fmi3OK) }

    /// `fmi3Reset`: back to Instantiated with every variable at its start value.
    fn fmi3Reset() { mask: ANY_INSTANTIATED, then: Some(State::Instantiated) } |i| {
        i.model.reset();
        Ok(fmi3OK)
    }

    /// `fmi3GetFloat32`: no Float32 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetFloat32(vr: *const fmi3ValueReference, nvr: usize, _values: *mut fmi3Float32, nValues: usize) {
        mask: GETTABLE3,
    } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Float32") }
    }

    /// `fmi3GetFloat64`: Float64 variables and arrays, and `time`.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetFloat64(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Float64, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe {
            get3(i, vr, nvr, values, nValues, Access::Float64, |m, r| if r == TIME_VR { Ok(m.time()) } else { m.get_real(r) })
        }
    }

    /// `fmi3GetInt8`: no Int8 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetInt8(vr: *const fmi3ValueReference, nvr: usize, _values: *mut i8, nValues: usize) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Int8") }
    }

    /// `fmi3GetUInt8`: no UInt8 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetUInt8(vr: *const fmi3ValueReference, nvr: usize, _values: *mut u8, nValues: usize) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt8") }
    }

    /// `fmi3GetInt16`: no Int16 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetInt16(vr: *const fmi3ValueReference, nvr: usize, _values: *mut i16, nValues: usize) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Int16") }
    }

    /// `fmi3GetUInt16`: no UInt16 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetUInt16(vr: *const fmi3ValueReference, nvr: usize, _values: *mut u16, nValues: usize) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt16") }
    }

    /// `fmi3GetInt32`: `horizon` and `samples`.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetInt32(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int32, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { get3(i, vr, nvr, values, nValues, Access::Int32, Model::get_integer) }
    }

    /// `fmi3GetUInt32`: no UInt32 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetUInt32(vr: *const fmi3ValueReference, nvr: usize, _values: *mut u32, nValues: usize) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt32") }
    }

    /// `fmi3GetInt64`: the Enumerations (`sensor`, `controller`, `motion`).
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetInt64(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int64, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { get3(i, vr, nvr, values, nValues, Access::Int64, |m, r| m.get_integer(r).map(i64::from)) }
    }

    /// `fmi3GetUInt64`: the counts (`moves`, `interval`).
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetUInt64(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3UInt64, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { get3(i, vr, nvr, values, nValues, Access::UInt64, |m, r| to_u64(r, m.get_integer(r)?)) }
    }

    /// `fmi3GetBoolean`: `observed`.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetBoolean(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Boolean, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { get3(i, vr, nvr, values, nValues, Access::Boolean, Model::get_boolean) }
    }

    /// `fmi3GetString` (`power_table`): the texts stay valid until the
    /// next call on the instance.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3GetString(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3String, nValues: usize) {
        mask: GETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        resolve_all(vrs, Access::String, nValues)?;
        // SAFETY: forwarded contract.
        let out = unsafe { slice_mut(values, nValues, "values") }?;
        get_strings(i, vrs, out)?;
        Ok(fmi3OK)
    }

    /// `fmi3GetBinary`: no Binary variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetBinary(
        vr: *const fmi3ValueReference,
        nvr: usize,
        _valueSizes: *mut usize,
        _values: *mut fmi3Binary,
        nValues: usize,
    ) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Binary") }
    }

    /// `fmi3GetClock`: no clocks.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3GetClock(vr: *const fmi3ValueReference, nvr: usize, _values: *mut fmi3Clock) { mask: GETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nvr, "Clock") }
    }

    /// `fmi3SetFloat32`: no Float32 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetFloat32(vr: *const fmi3ValueReference, nvr: usize, _values: *const fmi3Float32, nValues: usize) {
        mask: SETTABLE3,
    } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Float32") }
    }

    /// `fmi3SetFloat64`: parameters and inputs, arrays included (`wind`,
    /// `gate_height`), checked as in FMI 2.0.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3SetFloat64(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Float64, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set3(i, vr, nvr, values, nValues, Access::Float64, Model::set_real) }
    }

    /// `fmi3SetInt8`: no Int8 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetInt8(vr: *const fmi3ValueReference, nvr: usize, _values: *const i8, nValues: usize) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Int8") }
    }

    /// `fmi3SetUInt8`: no UInt8 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetUInt8(vr: *const fmi3ValueReference, nvr: usize, _values: *const u8, nValues: usize) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt8") }
    }

    /// `fmi3SetInt16`: no Int16 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetInt16(vr: *const fmi3ValueReference, nvr: usize, _values: *const i16, nValues: usize) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Int16") }
    }

    /// `fmi3SetUInt16`: no UInt16 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetUInt16(vr: *const fmi3ValueReference, nvr: usize, _values: *const u16, nValues: usize) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt16") }
    }

    /// `fmi3SetInt32`: `horizon` and `samples`.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3SetInt32(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Int32, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set3(i, vr, nvr, values, nValues, Access::Int32, Model::set_integer) }
    }

    /// `fmi3SetUInt32`: no UInt32 variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetUInt32(vr: *const fmi3ValueReference, nvr: usize, _values: *const u32, nValues: usize) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "UInt32") }
    }

    /// `fmi3SetInt64`: the Enumerations, checked against their items.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3SetInt64(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Int64, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set3(i, vr, nvr, values, nValues, Access::Int64, |m, r, x| m.set_integer(r, to_i32(r, x)?)) }
    }

    /// `fmi3SetUInt64`: the counts are outputs, so this only ever reports why not.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3SetUInt64(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3UInt64, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe {
            set3(i, vr, nvr, values, nValues, Access::UInt64, |m, r, x| {
                m.set_integer(r, to_i32(r, i64::try_from(x).unwrap_or(i64::MAX))?)
            })
        }
    }

    /// `fmi3SetBoolean`: every Boolean is an output, so this only ever reports why not.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`.
    unsafe fn fmi3SetBoolean(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3BooleanIn, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set3(i, vr, nvr, values, nValues, Access::Boolean, |m, r, x| m.set_boolean(r, x != 0)) }
    }

    /// `fmi3SetString` (`power_table`, a fixed parameter: before
    /// `fmi3ExitInitializationMode`).
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements, `values` to `nValues`
    /// strings, each NULL or NUL-terminated.
    unsafe fn fmi3SetString(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3String, nValues: usize) {
        mask: SETTABLE3,
    } |i| {
        // SAFETY: forwarded contract.
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        resolve_all(vrs, Access::String, nValues)?;
        // SAFETY: forwarded contract.
        let values = unsafe { slice(values, nValues, "values") }?;
        // SAFETY: forwarded contract.
        unsafe { set_strings(i, vrs, values) }?;
        Ok(fmi3OK)
    }

    /// `fmi3SetBinary`: no Binary variables.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetBinary(
        vr: *const fmi3ValueReference,
        nvr: usize,
        _valueSizes: *const usize,
        _values: *const fmi3Binary,
        nValues: usize,
    ) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nValues, "Binary") }
    }

    /// `fmi3SetClock`: no clocks.
    ///
    /// # Safety
    /// `vr` must be NULL or point to `nvr` elements.
    unsafe fn fmi3SetClock(vr: *const fmi3ValueReference, nvr: usize, _values: *const fmi3Clock) { mask: SETTABLE3 } |_| {
        // SAFETY: forwarded contract.
        unsafe { none_of(vr, nvr, nvr, "Clock") }
    }

    /// `fmi3GetNumberOfVariableDependencies`: not provided.
    fn fmi3GetNumberOfVariableDependencies(_valueReference: fmi3ValueReference, _nDependencies: *mut usize) {
        mask: ANY_INSTANTIATED,
    } |_| {
        unsupported("the dependencies are those of ModelStructure in modelDescription.xml (providesPerElementDependencies=\"false\")")
    }

    /// `fmi3GetVariableDependencies`: not provided.
    fn fmi3GetVariableDependencies(
        _dependent: fmi3ValueReference,
        _elementIndicesOfDependent: *mut usize,
        _independents: *mut fmi3ValueReference,
        _elementIndicesOfIndependents: *mut usize,
        _dependencyKinds: *mut fmi3DependencyKind,
        _nDependencies: usize,
    ) { mask: ANY_INSTANTIATED } |_| {
        unsupported("the dependencies are those of ModelStructure in modelDescription.xml (providesPerElementDependencies=\"false\")")
    }

    /// `fmi3GetFMUState`: saves the complete state.
    ///
    /// # Safety
    /// `FMUState` must point to a writable `fmi3FMUState` (NULL or a state of this instance).
    unsafe fn fmi3GetFMUState(FMUState: *mut fmi3FMUState) { mask: ANY_INSTANTIATED, keeps_state_on_error: true } |i| {
        // SAFETY: forwarded contract.
        unsafe { get_fmu_state(i, FMUState) }?;
        Ok(fmi3OK)
    }

    /// `fmi3SetFMUState`: restores a state of this instance (saved or
    /// deserialized), machine state included; a refused state leaves the
    /// instance as it was.
    fn fmi3SetFMUState(FMUState: fmi3FMUState) { mask: ANY_INSTANTIATED, keeps_state_on_error: true } |i| {
        set_fmu_state(i, FMUState)?;
        Ok(fmi3OK)
    }

    /// `fmi3FreeFMUState`: frees a state and sets `*FMUState` to NULL.
    ///
    /// # Safety
    /// `FMUState` must point to a writable `fmi3FMUState`.
    unsafe fn fmi3FreeFMUState(FMUState: *mut fmi3FMUState) { mask: ANY_INSTANTIATED, keeps_state_on_error: true } |i| {
        // SAFETY: forwarded contract.
        unsafe { free_fmu_state(i, FMUState) }?;
        Ok(fmi3OK)
    }

    /// `fmi3SerializedFMUStateSize`.
    ///
    /// # Safety
    /// `size` must point to a writable `size_t`.
    unsafe fn fmi3SerializedFMUStateSize(FMUState: fmi3FMUState, size: *mut usize) {
        mask: ANY_INSTANTIATED,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { fmu_state_size(i, FMUState, size) }?;
        Ok(fmi3OK)
    }

    /// `fmi3SerializeFMUState`: `size` must equal `fmi3SerializedFMUStateSize`.
    ///
    /// # Safety
    /// `serializedState` must point to `size` writable bytes.
    unsafe fn fmi3SerializeFMUState(FMUState: fmi3FMUState, serializedState: *mut fmi3Byte, size: usize) {
        mask: ANY_INSTANTIATED,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { serialize_fmu_state(i, FMUState, serializedState, size) }?;
        Ok(fmi3OK)
    }

    /// `fmi3DeserializeFMUState`: validates the bytes completely and creates
    /// or updates an FMU state of this instance; refused bytes leave the
    /// instance and `*FMUState` as they were. The bytes are those of the FMI
    /// 2.0 FMU too (the same model and states).
    ///
    /// # Safety
    /// `serializedState` must point to `size` bytes; `FMUState` to a writable
    /// `fmi3FMUState` (NULL or a state of this instance).
    unsafe fn fmi3DeserializeFMUState(serializedState: *const fmi3Byte, size: usize, FMUState: *mut fmi3FMUState) {
        mask: ANY_INSTANTIATED,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { deserialize_fmu_state(i, serializedState, size, FMUState) }?;
        Ok(fmi3OK)
    }

    /// `fmi3GetDirectionalDerivative`: not provided.
    fn fmi3GetDirectionalDerivative(
        _unknowns: *const fmi3ValueReference,
        _nUnknowns: usize,
        _knowns: *const fmi3ValueReference,
        _nKnowns: usize,
        _seed: *const fmi3Float64,
        _nSeed: usize,
        _sensitivity: *mut fmi3Float64,
        _nSensitivity: usize,
    ) { mask: ANY_INSTANTIATED } |_| {
        unsupported("providesDirectionalDerivatives=\"false\"")
    }

    /// `fmi3GetAdjointDerivative`: not provided.
    fn fmi3GetAdjointDerivative(
        _unknowns: *const fmi3ValueReference,
        _nUnknowns: usize,
        _knowns: *const fmi3ValueReference,
        _nKnowns: usize,
        _seed: *const fmi3Float64,
        _nSeed: usize,
        _sensitivity: *mut fmi3Float64,
        _nSensitivity: usize,
    ) { mask: ANY_INSTANTIATED } |_| {
        unsupported("providesAdjointDerivatives=\"false\"")
    }

    /// `fmi3EnterConfigurationMode`: not supported (no structural parameters).
    fn fmi3EnterConfigurationMode() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CONFIG) }

    /// `fmi3ExitConfigurationMode`: not supported (no structural parameters).
    fn fmi3ExitConfigurationMode() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CONFIG) }

    /// `fmi3GetIntervalDecimal`: no clocks.
    fn fmi3GetIntervalDecimal(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _intervals: *mut fmi3Float64,
        _qualifiers: *mut fmi3IntervalQualifier,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3GetIntervalFraction`: no clocks.
    fn fmi3GetIntervalFraction(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64,
        _qualifiers: *mut fmi3IntervalQualifier,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3GetShiftDecimal`: no clocks.
    fn fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _shifts: *mut fmi3Float64) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3GetShiftFraction`: no clocks.
    fn fmi3GetShiftFraction(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3SetIntervalDecimal`: no clocks.
    fn fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _intervals: *const fmi3Float64) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3SetIntervalFraction`: no clocks.
    fn fmi3SetIntervalFraction(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3SetShiftDecimal`: no clocks.
    fn fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _shifts: *const fmi3Float64) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3SetShiftFraction`: no clocks.
    fn fmi3SetShiftFraction(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_CLOCKS) }

    /// `fmi3EvaluateDiscreteStates`: not supported (no event mode).
    fn fmi3EvaluateDiscreteStates() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_EVENTS) }

    /// `fmi3UpdateDiscreteStates`: not supported (no event mode).
    fn fmi3UpdateDiscreteStates(
        _discreteStatesNeedUpdate: *mut fmi3Boolean,
        _terminateSimulation: *mut fmi3Boolean,
        _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
        _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
        _nextEventTimeDefined: *mut fmi3Boolean,
        _nextEventTime: *mut fmi3Float64,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_EVENTS) }

    /// `fmi3EnterContinuousTimeMode`: Model Exchange only.
    fn fmi3EnterContinuousTimeMode() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_ME) }

    /// `fmi3CompletedIntegratorStep`: Model Exchange only.
    fn fmi3CompletedIntegratorStep(
        _noSetFMUStatePriorToCurrentPoint: fmi3BooleanIn,
        _enterEventMode: *mut fmi3Boolean,
        _terminateSimulation: *mut fmi3Boolean,
    ) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_ME) }

    /// `fmi3SetTime`: Model Exchange only.
    fn fmi3SetTime(_time: fmi3Float64) { mask: ANY_INSTANTIATED } |_| { unsupported(NO_ME) }

    /// `fmi3SetContinuousStates`: Model Exchange only.
    fn fmi3SetContinuousStates(_continuousStates: *const fmi3Float64, _nContinuousStates: usize) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_ME) }

    /// `fmi3GetContinuousStateDerivatives`: Model Exchange only.
    fn fmi3GetContinuousStateDerivatives(_derivatives: *mut fmi3Float64, _nContinuousStates: usize) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_ME) }

    /// `fmi3GetEventIndicators`: Model Exchange only.
    fn fmi3GetEventIndicators(_eventIndicators: *mut fmi3Float64, _nEventIndicators: usize) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_ME) }

    /// `fmi3GetContinuousStates`: Model Exchange only.
    fn fmi3GetContinuousStates(_continuousStates: *mut fmi3Float64, _nContinuousStates: usize) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_ME) }

    /// `fmi3GetNominalsOfContinuousStates`: Model Exchange only.
    fn fmi3GetNominalsOfContinuousStates(_nominals: *mut fmi3Float64, _nContinuousStates: usize) {
        mask: ANY_INSTANTIATED,
    } |_| { unsupported(NO_ME) }

    /// `fmi3GetNumberOfEventIndicators`: Model Exchange only.
    fn fmi3GetNumberOfEventIndicators(_nEventIndicators: *mut usize) { mask: ANY_INSTANTIATED } |_| {
        unsupported(NO_ME)
    }

    /// `fmi3GetNumberOfContinuousStates`: Model Exchange only.
    fn fmi3GetNumberOfContinuousStates(_nContinuousStates: *mut usize) { mask: ANY_INSTANTIATED } |_| {
        unsupported(NO_ME)
    }

    /// `fmi3EnterStepMode`: not supported (no event mode to leave).
    fn fmi3EnterStepMode() { mask: ANY_INSTANTIATED } |_| { unsupported(NO_EVENTS) }

    /// `fmi3GetOutputDerivatives`: not provided.
    fn fmi3GetOutputDerivatives(
        _vr: *const fmi3ValueReference,
        _nvr: usize,
        _orders: *const fmi3Int32,
        _values: *mut fmi3Float64,
        _nValues: usize,
    ) { mask: ANY_INSTANTIATED } |_| {
        unsupported("maxOutputDerivativeOrder=\"0\"")
    }

    /// `fmi3DoStep`: one communication step; `fmi3Warning` with a logged
    /// message when the step completed with something to report. Never
    /// asks for event handling or termination and never returns early;
    /// `*lastSuccessfulTime` is the time reached (the current time when the
    /// step fails). The four out-pointers must not be NULL.
    ///
    /// # Safety
    /// The out-pointers must be NULL or writable.
    unsafe fn fmi3DoStep(
        currentCommunicationPoint: fmi3Float64,
        communicationStepSize: fmi3Float64,
        _noSetFMUStatePriorToCurrentPoint: fmi3BooleanIn,
        eventHandlingNeeded: *mut fmi3Boolean,
        terminateSimulation: *mut fmi3Boolean,
        earlyReturn: *mut fmi3Boolean,
        lastSuccessfulTime: *mut fmi3Float64,
    ) { mask: states(&[STEP_MODE]) } |i, f| {
        non_null(eventHandlingNeeded, "eventHandlingNeeded")?;
        non_null(terminateSimulation, "terminateSimulation")?;
        non_null(earlyReturn, "earlyReturn")?;
        non_null(lastSuccessfulTime, "lastSuccessfulTime")?;
        let stepped = do_step(i, f, currentCommunicationPoint, communicationStepSize);
        // Written after the step whatever its outcome: a refused step leaves
        // the time where it was, and the importer sees it there.
        // SAFETY: non-null and writable by contract.
        unsafe {
            *eventHandlingNeeded = false;
            *terminateSimulation = false;
            *earlyReturn = false;
            *lastSuccessfulTime = i.model.time();
        }
        Ok(if stepped? { fmi3Warning } else { fmi3OK })
    }

    /// `fmi3ActivateModelPartition`: Scheduled Execution only.
    fn fmi3ActivateModelPartition(_clockReference: fmi3ValueReference, _activationTime: fmi3Float64) {
        mask: ANY_INSTANTIATED,
    } |_| {
        unsupported("this FMU implements Co-Simulation only, not Scheduled Execution")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use State::*;

    #[test]
    fn masks_follow_the_fmi3_state_machine() {
        assert!(spec::fmi3DoStep.check(Instantiated).unwrap_err().contains("state Instantiated"));
        assert!(spec::fmi3DoStep.check(InitializationMode).is_err());
        assert!(spec::fmi3DoStep.check(STEP_MODE).is_ok());
        assert!(spec::fmi3GetFloat64.check(Instantiated).is_ok(), "start values are readable (FMI 3.0 2.3.2)");
        assert!(spec::fmi3SetFloat64.check(Terminated).is_err());
        assert!(spec::fmi3EnterInitializationMode.check(STEP_MODE).unwrap_err().contains("state StepMode"));
        assert!(spec::fmi3Terminate.check(InitializationMode).is_err());
        assert!(spec::fmi3Reset.check(Terminated).is_ok());
        assert_eq!(spec::fmi3ExitInitializationMode.next(InitializationMode), STEP_MODE);
        assert_eq!(spec::fmi3Reset.next(Terminated), Instantiated);
    }

    #[test]
    fn every_row_has_a_mask_and_a_unique_fmi3_name() {
        let mut names = std::collections::HashSet::new();
        for f in spec::ALL {
            assert!(f.fmi3 && f.name.starts_with("fmi3") && names.insert(f.name), "{}", f.name);
            assert!(State::ALL.iter().any(|&s| f.mask.allows(s)), "{} is allowed nowhere", f.name);
            assert!(!f.mask.allows(StartAndEnd), "{}", f.name);
        }
        // fmi3Functions.h has 75 functions: 5 without an instance (version,
        // three instantiations, fmi3FreeInstance) and these 70.
        assert_eq!(spec::ALL.len(), 70);
        let keep: Vec<&str> = spec::ALL.iter().filter(|f| f.keeps_state_on_error).map(|f| f.name).collect();
        assert_eq!(keep.len(), 6);
        assert!(keep.iter().all(|n| n.contains("FMUState")));
    }

    #[test]
    fn model_messages_name_fmi3_functions() {
        assert_eq!(
            fmi3_names("parameter `tau` is fixed: set it before fmi2ExitInitializationMode (or call fmi2Reset)"),
            "parameter `tau` is fixed: set it before fmi3ExitInitializationMode (or call fmi3Reset)"
        );
        assert_eq!(
            fmi3_names("unknown value reference 7 for fmi2SetReal"),
            "unknown value reference 7 for fmi3SetFloat64"
        );
    }

    #[test]
    fn value_references_resolve_to_arrays_of_the_table_and_check_the_type() {
        use var::{vr, Id, GATES};
        assert_eq!(resolve(vr(Id::Wind, 0), Access::Float64), Ok((vr(Id::Wind, 0), GATES)));
        assert_eq!(resolve(TIME_VR, Access::Float64), Ok((TIME_VR, 1)));
        assert!(resolve(vr(Id::Wind, 1), Access::Float64).unwrap_err().contains("unknown value reference"));
        assert!(resolve(vr(Id::Sensor, 0), Access::Int32).unwrap_err().contains("use fmi3GetInt64"));
        assert!(resolve(vr(Id::Moves, 0), Access::Int64).unwrap_err().contains("UInt64"));
        let e = resolve_all(&[vr(Id::Wind, 0), vr(Id::Setpoint, 0)], Access::Float64, 18).unwrap_err();
        assert!(e.contains("nValues = 18") && e.contains("hold 19"), "{e}");
    }
}
