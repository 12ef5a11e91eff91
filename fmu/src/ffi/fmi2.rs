//! The FMI 2.0 C ABI: every common and co-simulation function, `extern "C"`,
//! over the shared guard and instance ([`crate::ffi`]).
//!
//! The instance functions are one table (`fmi_functions!`), each row running
//! through the shared guard. Messages have `%` doubled, because importers
//! such as fmpy pass them to `vsnprintf` as a format string; warnings and
//! errors are logged whatever the debug-logging setting. The C types are
//! written here by hand (`#[repr(C)]`).

use super::guard::{self, FmiStatus};
use super::instance::{
    deserialize_fmu_state, do_step, fmu_state_size, free_fmu_state, get_fmu_state, get_strings, serialize_fmu_state,
    set_debug_logging, set_fmu_state, set_strings, Instance,
};
use super::log::{c_message, Level, Sink};
use super::{fmi_functions, non_null, slice, slice_mut};
use crate::identity::{self, LOG_CATEGORIES, LOG_EVENTS, LOG_STATUS_ERROR, LOG_STATUS_WARNING};
use crate::machine::{states, Function, State, ANY_INSTANTIATED, GETTABLE, NOT_STEPPING, SETTABLE, STATUS};
use crate::model::{Model, ModelError};
use planner::num::Num;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi2Component`: an instance handle.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's context, passed back to callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an FMU-state handle.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type fmi2Boolean = c_int;
/// `fmi2String`.
pub type fmi2String = *const c_char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Type` (`fmi2ModelExchange` = 0, `fmi2CoSimulation` = 1); an int so
/// that an out-of-range value from C is not undefined behaviour.
pub type fmi2Type = c_int;
/// `fmi2StatusKind` (DoStepStatus 0, PendingStatus 1, LastSuccessfulTime 2, Terminated 3).
pub type fmi2StatusKind = c_int;

/// `fmi2Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Completed, with something to report.
    fmi2Warning = 1,
    /// Not completed, the instance can go on.
    fmi2Discard = 2,
    /// Failed; the instance is Terminated.
    fmi2Error = 3,
    /// The instance is unusable.
    fmi2Fatal = 4,
    /// Asynchronous step in progress (never returned).
    fmi2Pending = 5,
}

use fmi2Status::{fmi2Discard, fmi2Error, fmi2OK, fmi2Warning};

/// `fmi2CallbackLogger`: `logger(env, instanceName, status, category, message, ...)`.
pub type fmi2CallbackLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Required.
    pub logger: Option<fmi2CallbackLogger>,
    /// Not used (`canNotUseMemoryManagementFunctions`).
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Not used.
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Not used (no asynchronous steps).
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    /// Passed back to `logger`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

impl FmiStatus for fmi2Status {
    const ERROR: Self = fmi2Error;
    fn completed(self) -> bool {
        self <= fmi2Warning
    }
}

impl From<Level> for fmi2Status {
    fn from(level: Level) -> fmi2Status {
        match level {
            Level::Ok => fmi2OK,
            Level::Warning => fmi2Warning,
            Level::Discard => fmi2Discard,
            Level::Error => fmi2Error,
        }
    }
}

/// The `logger` of `fmi2CallbackFunctions`, with the instance's environment and name.
struct Logger {
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
}

impl Sink for Logger {
    fn fmi3(&self) -> bool {
        false
    }

    fn localize(&self, msg: &str) -> String {
        msg.to_string()
    }

    fn send(&self, level: Level, category: &str, msg: &str) {
        let category = c_message(category, '%');
        let message = c_message(msg, '%');
        // SAFETY: `logger` is the importer's callback given to
        // fmi2Instantiate; every pointer argument is a valid NUL-terminated
        // string that outlives the call, and the message contains no
        // unescaped `%`.
        unsafe {
            (self.logger)(self.env, self.name.as_ptr(), level.into(), category.as_ptr(), message.as_ptr());
        }
    }
}
// ------------------------------------------------------------------------
// Functions without an instance
// ------------------------------------------------------------------------

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    identity::TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    identity::FMI_VERSION.as_ptr()
}

/// `fmi2Instantiate`: checks the callbacks, the type and the GUID; returns
/// NULL (after logging why, when a logger was given) on failure.
///
/// # Safety
/// String arguments must be NULL or NUL-terminated; `functions` must be NULL
/// or point to a valid `fmi2CallbackFunctions`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, and the importer passes a valid struct.
        let f = unsafe { *functions };
        let Some(logger) = f.logger else {
            return std::ptr::null_mut();
        };
        let env = f.componentEnvironment;
        let name = if instanceName.is_null() {
            CString::default()
        } else {
            // SAFETY: non-null and NUL-terminated by the caller's contract.
            unsafe { CStr::from_ptr(instanceName) }.to_owned()
        };
        let logger = Logger { logger, env, name };
        let refuse = |logger: Logger, msg: &str| {
            let category = LOG_CATEGORIES[LOG_STATUS_ERROR].0;
            logger.send(Level::Error, category, &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if logger.name.as_bytes().is_empty() {
            return refuse(logger, "instanceName must be a non-empty string");
        }
        if fmuType != 1 {
            return refuse(
                logger,
                &format!("fmuType = {fmuType}: {} supports fmi2CoSimulation (1) only", identity::MODEL_IDENTIFIER),
            );
        }
        if fmuGUID.is_null() {
            return refuse(logger, "fmuGUID must not be NULL");
        }
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        let guid = unsafe { CStr::from_ptr(fmuGUID) }.to_string_lossy();
        if guid != identity::GUID {
            return refuse(logger, &format!(
                "fmuGUID = {guid} does not match this binary's {}: modelDescription.xml and binary are from different builds",
                identity::GUID
            ));
        }
        let resources = if fmuResourceLocation.is_null() {
            None
        } else {
            // SAFETY: non-null and NUL-terminated by the caller's contract.
            super::path_of_file_uri(&unsafe { CStr::from_ptr(fmuResourceLocation) }.to_string_lossy())
        };
        guard::register(Instance::new(Box::new(logger), loggingOn != 0, resources))
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: frees the instance and the FMU states it still owns,
/// in every state (it is legal in all of them, so it has no mask and does
/// not go through the guard); from a callback of the instance, when the call
/// that made the callback returns.
#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    guard::free_instance(c, false);
}

// ------------------------------------------------------------------------
// Instance functions: the table
// ------------------------------------------------------------------------

fmi_functions! {
    instance: fmi2Component, status: fmi2Status, defaults: Function::DEFAULT;

    /// `fmi2SetDebugLogging`: switches debug logging and categories.
    ///
    /// # Safety
    /// `categories` must be NULL or point to `nCategories` NUL-terminated strings.
    unsafe fn fmi2SetDebugLogging(loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) {
        mask: ANY_INSTANTIATED,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { set_debug_logging(i, loggingOn != 0, categories, nCategories) }?;
        Ok(fmi2OK)
    }

    /// `fmi2SetupExperiment`: start and (optional) stop time; the tolerance is unused.
    fn fmi2SetupExperiment(
        _toleranceDefined: fmi2Boolean,
        _tolerance: fmi2Real,
        startTime: fmi2Real,
        stopTimeDefined: fmi2Boolean,
        stopTime: fmi2Real,
    ) { mask: states(&[State::Instantiated]) } |i| {
        i.model.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime)).map_err(|e| e.0)?;
        Ok(fmi2OK)
    }

    /// `fmi2EnterInitializationMode`.
    fn fmi2EnterInitializationMode() {
        mask: states(&[State::Instantiated]),
        then: Some(State::InitializationMode),
    } |_| { Ok(fmi2OK) }

    /// `fmi2ExitInitializationMode`: validates the parameters and initializes.
    fn fmi2ExitInitializationMode() {
        mask: states(&[State::InitializationMode]),
        then: Some(State::StepComplete),
    } |i| {
        i.model.exit_initialization().map_err(|e| e.0)?;
        i.log(Level::Ok, LOG_EVENTS, &format!("initialized at t = {} s", Num(i.model.time())));
        Ok(fmi2OK)
    }

    /// `fmi2Terminate`.
    fn fmi2Terminate() {
        mask: states(&[State::StepComplete, State::StepFailed]),
        then: Some(State::Terminated),
    } |_| { Ok(fmi2OK) }

    /// `fmi2Reset`: back to Instantiated with every variable at its start value.
    fn fmi2Reset() { mask: NOT_STEPPING, then: Some(State::Instantiated) } |i| {
        i.model.reset();
        Ok(fmi2OK)
    }

    /// `fmi2GetReal`.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2GetReal(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) { mask: GETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { get(i, vr, nvr, value, Model::get_real) }
    }

    /// `fmi2GetInteger` (also Enumerations).
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2GetInteger(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) { mask: GETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { get(i, vr, nvr, value, Model::get_integer) }
    }

    /// `fmi2GetBoolean`.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2GetBoolean(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) { mask: GETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { get(i, vr, nvr, value, |m, r| m.get_boolean(r).map(c_int::from)) }
    }

    /// `fmi2GetString` (`power_table`): the texts stay valid until the
    /// next call on the instance.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2GetString(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) { mask: GETTABLE } |i| {
        // SAFETY: forwarded contract.
        let vr = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: forwarded contract.
        let value = unsafe { slice_mut(value, nvr, "value") }?;
        get_strings(i, vr, value)?;
        Ok(fmi2OK)
    }

    /// `fmi2SetReal`.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2SetReal(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) { mask: SETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { set(i, vr, nvr, value, Model::set_real) }
    }

    /// `fmi2SetInteger` (also Enumerations).
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2SetInteger(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) { mask: SETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { set(i, vr, nvr, value, Model::set_integer) }
    }

    /// `fmi2SetBoolean`.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2SetBoolean(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) { mask: SETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { set(i, vr, nvr, value, |m, r, v| m.set_boolean(r, v != 0)) }
    }

    /// `fmi2SetString` (`power_table`, a fixed parameter: before
    /// `fmi2ExitInitializationMode`).
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements, each
    /// string NULL or NUL-terminated.
    unsafe fn fmi2SetString(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) { mask: SETTABLE } |i| {
        // SAFETY: forwarded contract.
        let vr = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: forwarded contract.
        let value = unsafe { slice(value, nvr, "value") }?;
        // SAFETY: forwarded contract.
        unsafe { set_strings(i, vr, value) }?;
        Ok(fmi2OK)
    }

    /// `fmi2GetFMUstate`: saves the complete state.
    ///
    /// # Safety
    /// `FMUstate` must point to a writable `fmi2FMUstate` (NULL or a state of this instance).
    unsafe fn fmi2GetFMUstate(FMUstate: *mut fmi2FMUstate) { mask: NOT_STEPPING, keeps_state_on_error: true } |i| {
        // SAFETY: forwarded contract.
        unsafe { get_fmu_state(i, FMUstate) }?;
        Ok(fmi2OK)
    }

    /// `fmi2SetFMUstate`: restores a state of this instance (saved or
    /// deserialized), machine state included; a refused state leaves the
    /// instance as it was.
    fn fmi2SetFMUstate(FMUstate: fmi2FMUstate) { mask: NOT_STEPPING, keeps_state_on_error: true } |i| {
        set_fmu_state(i, FMUstate)?;
        Ok(fmi2OK)
    }

    /// `fmi2FreeFMUstate`: frees a state and sets `*FMUstate` to NULL.
    ///
    /// # Safety
    /// `FMUstate` must point to a writable `fmi2FMUstate`.
    unsafe fn fmi2FreeFMUstate(FMUstate: *mut fmi2FMUstate) { mask: NOT_STEPPING, keeps_state_on_error: true } |i| {
        // SAFETY: forwarded contract.
        unsafe { free_fmu_state(i, FMUstate) }?;
        Ok(fmi2OK)
    }

    /// `fmi2SerializedFMUstateSize`.
    ///
    /// # Safety
    /// `size` must point to a writable `size_t`.
    unsafe fn fmi2SerializedFMUstateSize(FMUstate: fmi2FMUstate, size: *mut usize) {
        mask: NOT_STEPPING,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { fmu_state_size(i, FMUstate, size) }?;
        Ok(fmi2OK)
    }

    /// `fmi2SerializeFMUstate`: `size` must equal `fmi2SerializedFMUstateSize`.
    ///
    /// # Safety
    /// `serializedState` must point to `size` writable bytes.
    unsafe fn fmi2SerializeFMUstate(FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) {
        mask: NOT_STEPPING,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { serialize_fmu_state(i, FMUstate, serializedState as *mut u8, size) }?;
        Ok(fmi2OK)
    }

    /// `fmi2DeSerializeFMUstate`: validates the bytes completely (frame,
    /// checksum, every field: [`crate::model::state`]) and creates or updates an
    /// FMU state of this instance; refused bytes leave the instance and
    /// `*FMUstate` as they were.
    ///
    /// # Safety
    /// `serializedState` must point to `size` bytes; `FMUstate` to a writable
    /// `fmi2FMUstate` (NULL or a state of this instance).
    unsafe fn fmi2DeSerializeFMUstate(serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) {
        mask: NOT_STEPPING,
        keeps_state_on_error: true,
    } |i| {
        // SAFETY: forwarded contract.
        unsafe { deserialize_fmu_state(i, serializedState as *const u8, size, FMUstate) }?;
        Ok(fmi2OK)
    }

    /// `fmi2GetDirectionalDerivative`: not provided.
    ///
    /// # Safety
    /// No pointer is read.
    unsafe fn fmi2GetDirectionalDerivative(
        _vUnknown_ref: *const fmi2ValueReference,
        _nUnknown: usize,
        _vKnown_ref: *const fmi2ValueReference,
        _nKnown: usize,
        _dvKnown: *const fmi2Real,
        _dvUnknown: *mut fmi2Real,
    ) { mask: GETTABLE } |_| {
        Err("not supported (providesDirectionalDerivative=\"false\")".into())
    }

    /// `fmi2SetRealInputDerivatives`: not supported (inputs are held).
    ///
    /// # Safety
    /// No pointer is read.
    unsafe fn fmi2SetRealInputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *const fmi2Real,
    ) { mask: SETTABLE } |_| {
        Err("not supported: inputs are interval averages held over the step (canInterpolateInputs=\"false\")".into())
    }

    /// `fmi2GetRealOutputDerivatives`: not supported.
    ///
    /// # Safety
    /// No pointer is read.
    unsafe fn fmi2GetRealOutputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *mut fmi2Real,
    ) { mask: states(&[State::StepComplete, State::StepFailed, State::StepCanceled, State::Terminated]) } |_| {
        Err("not supported (maxOutputDerivativeOrder=\"0\")".into())
    }

    /// `fmi2DoStep`: one communication step; `fmi2Warning` with a logged
    /// message when the step completed with something to report.
    fn fmi2DoStep(
        currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real,
        _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    ) { mask: states(&[State::StepComplete]) } |i, f| {
        Ok(if do_step(i, f, currentCommunicationPoint, communicationStepSize)? { fmi2Warning } else { fmi2OK })
    }

    /// `fmi2CancelStep`: steps are synchronous, so there is nothing to cancel.
    fn fmi2CancelStep() { mask: states(&[State::StepInProgress]) } |_| {
        Err("fmi2DoStep never returns fmi2Pending".into())
    }

    /// `fmi2GetStatus`: nothing is ever pending.
    ///
    /// # Safety
    /// `value` must be NULL or writable.
    unsafe fn fmi2GetStatus(s: fmi2StatusKind, value: *mut fmi2Status) { mask: STATUS } |i, f| {
        // SAFETY: forwarded contract.
        unsafe { status(i, f, s, value, None) }
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the current time.
    ///
    /// # Safety
    /// `value` must be NULL or writable.
    unsafe fn fmi2GetRealStatus(s: fmi2StatusKind, value: *mut fmi2Real) { mask: STATUS } |i, f| {
        let known = (s == 2).then(|| i.model.time());
        // SAFETY: forwarded contract.
        unsafe { status(i, f, s, value, known) }
    }

    /// `fmi2GetIntegerStatus`: no integer status applies.
    ///
    /// # Safety
    /// `value` must be NULL or writable.
    unsafe fn fmi2GetIntegerStatus(s: fmi2StatusKind, value: *mut fmi2Integer) { mask: STATUS } |i, f| {
        // SAFETY: forwarded contract.
        unsafe { status(i, f, s, value, None) }
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never
    /// asks to stop).
    ///
    /// # Safety
    /// `value` must be NULL or writable.
    unsafe fn fmi2GetBooleanStatus(s: fmi2StatusKind, value: *mut fmi2Boolean) { mask: STATUS } |i, f| {
        // SAFETY: forwarded contract.
        unsafe { status(i, f, s, value, (s == 3).then_some(0)) }
    }

    /// `fmi2GetStringStatus`: no string status applies.
    ///
    /// # Safety
    /// `value` must be NULL or writable.
    unsafe fn fmi2GetStringStatus(s: fmi2StatusKind, value: *mut fmi2String) { mask: STATUS } |i, f| {
        // SAFETY: forwarded contract.
        unsafe { status(i, f, s, value, None) }
    }
}

// ------------------------------------------------------------------------
// What the rows share
// ------------------------------------------------------------------------

/// Shared body of the getters.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
unsafe fn get<T>(
    i: &mut Instance,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    f: impl Fn(&Model, u32) -> Result<T, ModelError>,
) -> Result<fmi2Status, String> {
    // SAFETY: contract of this function.
    let vr = unsafe { slice(vr, nvr, "vr") }?;
    // SAFETY: contract of this function.
    let value = unsafe { slice_mut(value, nvr, "value") }?;
    for (v, &r) in value.iter_mut().zip(vr) {
        *v = f(&i.model, r).map_err(|e| e.0)?;
    }
    Ok(fmi2OK)
}

/// Shared body of the setters.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
unsafe fn set<T: Copy>(
    i: &mut Instance,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    f: impl Fn(&mut Model, u32, T) -> Result<(), ModelError>,
) -> Result<fmi2Status, String> {
    // SAFETY: contract of this function.
    let vr = unsafe { slice(vr, nvr, "vr") }?;
    // SAFETY: contract of this function.
    let value = unsafe { slice(value, nvr, "value") }?;
    for (&v, &r) in value.iter().zip(vr) {
        f(&mut i.model, r, v).map_err(|e| e.0)?;
    }
    Ok(fmi2OK)
}

/// Shared body of the status inquiries: writes `known`, the value of the
/// status kind `s` when it applies; otherwise logs that it does not and
/// returns `fmi2Discard` (FMI 2.0 4.2.3).
///
/// # Safety
/// `value` must be NULL or writable.
unsafe fn status<T>(
    i: &Instance,
    func: &Function,
    s: fmi2StatusKind,
    value: *mut T,
    known: Option<T>,
) -> Result<fmi2Status, String> {
    non_null(value, "value")?;
    if let Some(x) = known {
        // SAFETY: non-null and writable by contract.
        unsafe { *value = x };
        return Ok(fmi2OK);
    }
    i.log(
        Level::Discard,
        LOG_STATUS_WARNING,
        &format!(
            "{}: status kind {s} does not apply (fmi2DoStep is synchronous and never returns fmi2Discard)",
            func.name
        ),
    );
    Ok(fmi2Discard)
}

#[cfg(test)]
mod tests {
    use super::*;
    use State::*;

    #[test]
    fn masks_follow_the_standard() {
        assert!(spec::fmi2DoStep.check(Instantiated).unwrap_err().contains("Illegal call sequence"));
        assert!(spec::fmi2DoStep.check(StepComplete).is_ok());
        assert!(spec::fmi2SetupExperiment.check(InitializationMode).is_err());
        assert!(spec::fmi2GetReal.check(Instantiated).is_err());
        assert!(spec::fmi2Reset.check(Terminated).is_ok());
        assert!(spec::fmi2Terminate.check(Terminated).is_err());
        assert!(spec::fmi2CancelStep.check(StepComplete).is_err());
        assert_eq!(spec::fmi2Reset.next(Terminated), Instantiated);
        assert_eq!(spec::fmi2DoStep.next(StepComplete), StepComplete);
    }

    #[test]
    fn every_row_has_a_mask_and_a_unique_fmi2_name() {
        let mut names = std::collections::HashSet::new();
        for f in spec::ALL {
            assert!(f.name.starts_with("fmi2") && names.insert(f.name), "{}", f.name);
            assert!(State::ALL.iter().any(|&s| f.mask.allows(s)), "{} is allowed nowhere", f.name);
            assert!(!f.mask.allows(StartAndEnd), "{}", f.name);
        }
        // the 31 instance functions of FMI 2.0 Co-Simulation, less fmi2FreeInstance
        assert_eq!(spec::ALL.len(), 30);
        let keep: Vec<&str> = spec::ALL.iter().filter(|f| f.keeps_state_on_error).map(|f| f.name).collect();
        assert_eq!(
            keep,
            [
                "fmi2GetFMUstate",
                "fmi2SetFMUstate",
                "fmi2FreeFMUstate",
                "fmi2SerializedFMUstateSize",
                "fmi2SerializeFMUstate",
                "fmi2DeSerializeFMUstate"
            ]
        );
    }
}
