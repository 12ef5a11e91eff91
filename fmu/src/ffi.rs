//! The FMI 2.0 C ABI: every common and co-simulation function, `extern "C"`.
//!
//! The instance functions are generated from one table (`fmi_functions!`,
//! which the FMI 3.0 table of [`crate::ffi3`] shares with the helpers here):
//! each row writes an FMI function once, with its allowed-state mask (and,
//! where the call changes the state, the state after it) beside it, and a
//! body that runs through [`call`]. `call` validates the instance pointer
//! against the registry of live instances, checks the state mask
//! ([`crate::machine`]), runs the body inside `catch_unwind` and turns any
//! failure into a logged message plus `fmi2Error` (the instance is then
//! Terminated, as in the Reference FMUs). Pointers are checked for null
//! before slices are formed; `nvr == 0` never touches the arrays. Messages
//! have `%` doubled, because importers such as fmpy pass them to `vsnprintf`
//! as a format string. The C types are written here by hand (`#[repr(C)]`).

#![allow(non_camel_case_types, non_snake_case)]

use crate::identity::{self, LOG_CATEGORIES, LOG_EVENTS, LOG_STATUS_ERROR, LOG_STATUS_WARNING};
use crate::machine::{states, Function, State, ANY_INSTANTIATED, GETTABLE, NOT_STEPPING, SETTABLE, STATUS};
use crate::model::{Model, ModelError};
use std::collections::{BTreeSet, HashSet};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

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

/// How an instance logs: through the FMI 2.0 callback (variadic, the
/// message is a format string) or the FMI 3.0 one (optional, plain text).
#[derive(Clone, Copy)]
pub(crate) enum Logger {
    /// `fmi2CallbackFunctions::logger`.
    Fmi2(fmi2CallbackLogger),
    /// The `logMessage` of `fmi3InstantiateCoSimulation` (NULL: no logging).
    Fmi3(Option<crate::ffi3::fmi3LogMessageCallback>),
}

/// One FMU instance behind an `fmi2Component` or an `fmi3Instance`.
pub(crate) struct Instance {
    name: CString,
    logger: Logger,
    env: *mut c_void,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
    pub(crate) state: State,
    pub(crate) model: Model,
    /// FMU states handed out by this instance and not yet freed.
    fmu_states: HashSet<usize>,
}

impl Instance {
    /// A new instance in state Instantiated, registered as live; returns its handle.
    pub(crate) fn register(name: CString, logger: Logger, env: *mut c_void, logging_on: bool) -> *mut c_void {
        let inst = Box::new(Instance {
            name,
            logger,
            env,
            logging_on,
            categories: [true; LOG_CATEGORIES.len()],
            state: State::Instantiated,
            model: Model::new(),
            fmu_states: HashSet::new(),
        });
        let p = Box::into_raw(inst);
        live().insert(p as usize);
        p as *mut c_void
    }

    /// Whether the instance was created through the FMI 3.0 interface.
    fn is_fmi3(&self) -> bool {
        matches!(self.logger, Logger::Fmi3(_))
    }
}

/// A saved FMU state: the model's bytes ([`Model::save`]), which carry the
/// machine state too; the serialized form is the same bytes.
struct Snapshot {
    bytes: Vec<u8>,
}

/// Addresses of the live instances: a pointer not in here is refused
/// without being dereferenced.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> std::sync::MutexGuard<'static, BTreeSet<usize>> {
    // A panic while holding the lock cannot leave the set inconsistent
    // (insert/remove are atomic), so a poisoned lock is still usable.
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Drops NUL bytes and escapes what the importer would interpret: FMI 2.0
/// importers format the message (`%` doubled), FMI 3.0 ones may replace
/// `#<value reference>#` by a variable name (`#` doubled).
fn c_message(msg: &str, fmi2: bool) -> CString {
    let escaped = if fmi2 { msg.replace('%', "%%") } else { msg.replace('#', "##") };
    CString::new(escaped.chars().filter(|&c| c != '\0').collect::<String>()).unwrap_or_default()
}

/// Sends one message through `logger`.
pub(crate) fn send_log(logger: Logger, env: *mut c_void, name: &CStr, status: fmi2Status, category: &str, msg: &str) {
    match logger {
        Logger::Fmi2(logger) => {
            let category = c_message(category, true);
            let message = c_message(msg, true);
            // SAFETY: `logger` is the importer's callback given to
            // fmi2Instantiate; every pointer argument is a valid
            // NUL-terminated string that outlives the call, and the message
            // contains no unescaped `%`.
            unsafe { logger(env, name.as_ptr(), status, category.as_ptr(), message.as_ptr()) };
        }
        Logger::Fmi3(Some(logger)) => {
            let category = c_message(category, false);
            let message = c_message(msg, false);
            // SAFETY: `logger` is the importer's callback given to
            // fmi3InstantiateCoSimulation; the strings are valid,
            // NUL-terminated and outlive the call.
            unsafe { logger(env, crate::ffi3::status3(status), category.as_ptr(), message.as_ptr()) };
        }
        Logger::Fmi3(None) => {}
    }
}

impl Instance {
    /// Logs `msg` in category `cat`. FMI 2.0: always when `status` is a
    /// warning or worse, else when debug logging is on for the category.
    /// FMI 3.0: only while logging is on (`loggingOn == fmi3False` means the
    /// FMU does not call `logMessage`, FMI 3.0 section 2.3.1) and the
    /// category is enabled (all are after `loggingOn == fmi3True`); the
    /// message gets the FMI 3.0 function names.
    pub(crate) fn log(&self, status: fmi2Status, cat: usize, msg: &str) {
        let always = status >= fmi2Warning && !self.is_fmi3();
        if always || (self.logging_on && self.categories[cat]) {
            let msg = if self.is_fmi3() { crate::ffi3::fmi3_names(msg) } else { msg.to_string() };
            send_log(self.logger, self.env, &self.name, status, LOG_CATEGORIES[cat].0, &msg);
        }
    }

    fn fail(&mut self, msg: &str) {
        self.log(fmi2Error, LOG_STATUS_ERROR, msg);
        self.state = State::Terminated;
    }
}

/// The instance behind `c`, if `c` is a live instance of this library.
fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    if c.is_null() || !live().contains(&(c as usize)) {
        return None;
    }
    // SAFETY: `c` was returned by `Box::into_raw` in `Instance::register`
    // and is still registered, so it points to a live `Instance`; FMI
    // forbids concurrent calls on one instance, so this is the only reference.
    Some(unsafe { &mut *(c as *mut Instance) })
}

/// Frees the instance `c` and the FMU states it still owns, when `c` is a
/// live instance of the interface `fmi3` (`fmi2FreeInstance`,
/// `fmi3FreeInstance`: legal in every state, so not through [`call`],
/// which keeps the instance alive).
pub(crate) fn free_instance(c: *mut c_void, fmi3: bool) {
    match instance(c) {
        Some(inst) if inst.is_fmi3() == fmi3 => {}
        _ => return,
    }
    live().remove(&(c as usize));
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from Box::into_raw and was live; it is now
        // unregistered, so no later call can reach it.
        let inst = unsafe { Box::from_raw(c as *mut Instance) };
        for s in &inst.fmu_states {
            // SAFETY: every registered state came from Box::into_raw of a
            // Snapshot and has not been freed (freeing unregisters it).
            drop(unsafe { Box::from_raw(*s as *mut Snapshot) });
        }
    }));
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// A status type of the C ABI (`fmi2Status`, `fmi3Status`).
pub(crate) trait FmiStatus: Copy {
    /// `fmiXError`.
    const ERROR: Self;
    /// Whether the call completed (OK or Warning), so that its transition applies.
    fn completed(self) -> bool;
}

impl FmiStatus for fmi2Status {
    const ERROR: Self = fmi2Error;
    fn completed(self) -> bool {
        self <= fmi2Warning
    }
}

/// The one helper behind every instance function of both interfaces:
/// pointer check (a live instance of the function's interface), state
/// check, panic barrier, error logging, state transition. The body gets the
/// instance and the function's row of the table.
pub(crate) fn call<S: FmiStatus>(
    c: *mut c_void,
    func: &'static Function,
    body: impl FnOnce(&mut Instance, &'static Function) -> Result<S, String>,
) -> S {
    let Some(inst) = instance(c) else {
        return S::ERROR;
    };
    if inst.is_fmi3() != func.fmi3 {
        let made_by = if inst.is_fmi3() { "fmi3InstantiateCoSimulation" } else { "fmi2Instantiate" };
        // Sent as is: the message names a function of the other interface.
        let msg = format!("{}: the instance was created by {made_by}", func.name);
        send_log(inst.logger, inst.env, &inst.name, fmi2Error, LOG_CATEGORIES[LOG_STATUS_ERROR].0, &msg);
        return S::ERROR;
    }
    if let Err(msg) = func.check(inst.state) {
        inst.fail(&msg);
        return S::ERROR;
    }
    let failed = |inst: &mut Instance, msg: String| {
        if func.keeps_state_on_error {
            inst.log(fmi2Error, LOG_STATUS_ERROR, &msg);
        } else {
            inst.fail(&msg)
        }
        S::ERROR
    };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst, func))) {
        Ok(Ok(status)) => {
            if status.completed() {
                inst.state = func.next(inst.state);
            }
            status
        }
        Ok(Err(msg)) => failed(inst, format!("{}: {msg}", func.name)),
        Err(p) => failed(inst, format!("{}: internal error: {}", func.name, panic_text(&*p))),
    }
}

/// The `n` elements at `p` (empty when `n == 0`, whatever `p` is).
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    non_null(p, what)?;
    // SAFETY: non-null, and the caller guarantees `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable variant of [`slice`].
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    non_null(p, what)?;
    // SAFETY: non-null, and the caller guarantees `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

pub(crate) fn non_null<T>(p: *const T, what: &str) -> Result<(), String> {
    if p.is_null() {
        Err(format!("argument `{what}` must not be NULL"))
    } else {
        Ok(())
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
    _fmuResourceLocation: fmi2String,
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
        let refuse = |msg: &str| {
            let category = LOG_CATEGORIES[LOG_STATUS_ERROR].0;
            send_log(Logger::Fmi2(logger), env, &name, fmi2Error, category, &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if name.as_bytes().is_empty() {
            return refuse("instanceName must be a non-empty string");
        }
        if fmuType != 1 {
            return refuse(&format!(
                "fmuType = {fmuType}: {} supports fmi2CoSimulation (1) only",
                identity::MODEL_IDENTIFIER
            ));
        }
        if fmuGUID.is_null() {
            return refuse("fmuGUID must not be NULL");
        }
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        let guid = unsafe { CStr::from_ptr(fmuGUID) }.to_string_lossy();
        if guid != identity::GUID {
            return refuse(&format!(
                "fmuGUID = {guid} does not match this binary's {}: modelDescription.xml and binary are from different builds",
                identity::GUID
            ));
        }
        Instance::register(name, Logger::Fmi2(logger), env, loggingOn != 0)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: frees the instance and the FMU states it still owns,
/// in every state (it is legal in all of them, so it has no mask and does
/// not go through `call`, which keeps the instance alive).
#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    free_instance(c, false);
}

// ------------------------------------------------------------------------
// Instance functions: the table
// ------------------------------------------------------------------------

/// Generates the instance functions of one interface from their rows. The
/// table starts with the interface's handle and status types and the
/// [`Function`] defaults of its rows (`instance: T, status: S, defaults: D;`),
/// then a row is
///
/// ```text
/// /// docs
/// [unsafe] fn fmiXName(arg: type, ...) { mask: MASK [, then: Some(State)] [, keeps_state_on_error: true] }
///     |instance [, function]| { body }
/// ```
///
/// and becomes the `#[no_mangle] extern "C"` function `fmiXName(c, arg, ...)`
/// whose body runs through [`call`] with the row's [`Function`]
/// (`spec::fmiXName`: the name, the fields given, the defaults for the
/// rest). The body sees the instance and, when it names a second
/// parameter, the row's `Function`; it returns `Result<S, String>`.
/// (The `[$unsafe:tt]` after `unsafe` is never written: it only gives the
/// optional keyword a metavariable, so that it can be repeated in the output.)
macro_rules! fmi_functions {
    (
        instance: $C:ty, status: $S:ty, defaults: $D:expr;
        $(
            $(#[$doc:meta])*
            $(unsafe $([$unsafe:tt])?)? fn $name:ident($($arg:ident: $ty:ty),* $(,)?)
                { $($field:ident: $value:expr),* $(,)? }
                |$inst:pat_param $(, $func:pat_param)?| $body:block
        )*
    ) => {
        /// The state-machine half of every row of the table.
        #[allow(non_upper_case_globals)]
        mod spec {
            use super::*;
            $(
                pub(super) const $name: $crate::machine::Function =
                    $crate::machine::Function { name: stringify!($name), $($field: $value,)* ..$D };
            )*
            /// Every row of the table.
            #[cfg(test)]
            pub(super) const ALL: &[$crate::machine::Function] = &[$($name),*];
        }
        $(
            $(#[$doc])*
            #[no_mangle]
            pub $(unsafe $($unsafe)?)? extern "C" fn $name(c: $C, $($arg: $ty),*) -> $S {
                $crate::ffi::call(
                    c,
                    &spec::$name,
                    |$inst: &mut $crate::ffi::Instance, _func: &'static $crate::machine::Function| -> Result<$S, String> {
                        $(let $func = _func;)?
                        $body
                    },
                )
            }
        )*
    };
}
pub(crate) use fmi_functions;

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
        i.log(fmi2OK, LOG_EVENTS, &format!("initialized at t = {} s", i.model.time()));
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

    /// `fmi2GetString`: this FMU has no String variables.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2GetString(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) { mask: GETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { get(i, vr, nvr, value, |_, r| no_string(r)) }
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

    /// `fmi2SetString`: this FMU has no String variables.
    ///
    /// # Safety
    /// `vr` and `value` must be NULL or point to `nvr` elements.
    unsafe fn fmi2SetString(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) { mask: SETTABLE } |i| {
        // SAFETY: forwarded contract.
        unsafe { set(i, vr, nvr, value, |_, r, _| no_string(r)) }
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

/// The refusal of every String value reference.
fn no_string<T>(r: u32) -> Result<T, ModelError> {
    Err(ModelError(format!("unknown value reference {r}: this FMU has no String variables")))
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
        fmi2Discard,
        LOG_STATUS_WARNING,
        &format!(
            "{}: status kind {s} does not apply (fmi2DoStep is synchronous and never returns fmi2Discard)",
            func.name
        ),
    );
    Ok(fmi2Discard)
}

/// Shared body of `fmiXSetDebugLogging`: debug logging on or off, for the
/// listed categories (all when none is listed).
///
/// # Safety
/// `categories` must be NULL or point to `n` NULL or NUL-terminated strings.
pub(crate) unsafe fn set_debug_logging(
    i: &mut Instance,
    on: bool,
    categories: *const *const c_char,
    n: usize,
) -> Result<(), String> {
    // SAFETY: contract of this function.
    let cats = unsafe { slice(categories, n, "categories") }?;
    let mut set = [false; LOG_CATEGORIES.len()];
    for &p in cats {
        non_null(p, "categories[i]")?;
        // SAFETY: non-null, NUL-terminated by contract.
        let name = unsafe { CStr::from_ptr(p) }.to_string_lossy();
        let k = LOG_CATEGORIES
            .iter()
            .position(|(n, _)| *n == name)
            .ok_or_else(|| format!("unknown log category `{name}`"))?;
        set[k] = true;
    }
    i.logging_on = on;
    for (flag, listed) in i.categories.iter_mut().zip(set) {
        if cats.is_empty() || listed {
            *flag = on;
        }
    }
    Ok(())
}

/// Shared body of `fmiXDoStep`: one communication step; logs the step's
/// warnings and returns whether there were any.
pub(crate) fn do_step(i: &mut Instance, f: &Function, t: f64, h: f64) -> Result<bool, String> {
    let report = i.model.do_step(t, h).map_err(|e| e.0)?;
    for w in &report.warnings {
        i.log(fmi2Warning, LOG_STATUS_WARNING, &format!("{}: {w}", f.name));
    }
    Ok(!report.warnings.is_empty())
}

/// Looks up an FMU state handed out by `i`.
fn snapshot<'a>(i: &Instance, s: *mut c_void) -> Result<&'a mut Snapshot, String> {
    non_null(s, "FMUstate")?;
    if !i.fmu_states.contains(&(s as usize)) {
        return Err("FMUstate was not created by this instance or has been freed".into());
    }
    // SAFETY: registered states come from Box::into_raw of a Snapshot and
    // are unregistered when freed; the importer does not use one state from
    // two threads at once.
    Ok(unsafe { &mut *(s as *mut Snapshot) })
}

/// Stores `snap` into `*out`, reusing the state already there if any.
///
/// # Safety
/// `out` must be NULL or point to a writable FMU-state handle.
unsafe fn hand_out(i: &mut Instance, out: *mut *mut c_void, snap: Snapshot) -> Result<(), String> {
    non_null(out, "FMUstate")?;
    // SAFETY: non-null and writable by contract.
    let current = unsafe { *out };
    if current.is_null() {
        let p = Box::into_raw(Box::new(snap)) as *mut c_void;
        i.fmu_states.insert(p as usize);
        // SAFETY: as above.
        unsafe { *out = p };
    } else {
        *snapshot(i, current)? = snap;
    }
    Ok(())
}

/// Shared body of `fmiXGetFMUstate`: saves the complete state into `*out`.
///
/// # Safety
/// `out` must be NULL or point to a writable handle (NULL or a state of `i`).
pub(crate) unsafe fn get_fmu_state(i: &mut Instance, out: *mut *mut c_void) -> Result<(), String> {
    let snap = Snapshot { bytes: i.model.save(i.state) };
    // SAFETY: forwarded contract.
    unsafe { hand_out(i, out, snap) }
}

/// Shared body of `fmiXSetFMUstate`: restores a state of `i` (saved or
/// deserialized), machine state included; a refused state changes nothing.
pub(crate) fn set_fmu_state(i: &mut Instance, s: *mut c_void) -> Result<(), String> {
    let snap = snapshot(i, s)?;
    i.state = i.model.restore(&snap.bytes).map_err(|e| e.0)?;
    Ok(())
}

/// Shared body of `fmiXFreeFMUstate`: frees `*s` and sets it to NULL.
///
/// # Safety
/// `s` must be NULL or point to a writable handle.
pub(crate) unsafe fn free_fmu_state(i: &mut Instance, s: *mut *mut c_void) -> Result<(), String> {
    non_null(s, "FMUstate")?;
    // SAFETY: non-null and writable by contract.
    let p = unsafe { *s };
    if p.is_null() {
        return Ok(()); // like free(NULL)
    }
    snapshot(i, p)?;
    i.fmu_states.remove(&(p as usize));
    // SAFETY: registered (checked above), so from Box::into_raw; now unregistered.
    drop(unsafe { Box::from_raw(p as *mut Snapshot) });
    // SAFETY: as above.
    unsafe { *s = std::ptr::null_mut() };
    Ok(())
}

/// Shared body of `fmiXSerializedFMUstateSize`.
///
/// # Safety
/// `size` must be NULL or writable.
pub(crate) unsafe fn fmu_state_size(i: &mut Instance, s: *mut c_void, size: *mut usize) -> Result<(), String> {
    non_null(size, "size")?;
    let n = snapshot(i, s)?.bytes.len();
    // SAFETY: non-null and writable by contract.
    unsafe { *size = n };
    Ok(())
}

/// Shared body of `fmiXSerializeFMUstate`: `size` must be the state's size.
///
/// # Safety
/// `out` must be NULL or point to `size` writable bytes.
pub(crate) unsafe fn serialize_fmu_state(
    i: &mut Instance,
    s: *mut c_void,
    out: *mut u8,
    size: usize,
) -> Result<(), String> {
    let bytes = &snapshot(i, s)?.bytes;
    if size != bytes.len() {
        return Err(format!("size = {size}, but the serialized FMU state has {} bytes", bytes.len()));
    }
    // SAFETY: contract of this function.
    let out = unsafe { slice_mut(out, size, "serializedState") }?;
    out.copy_from_slice(bytes);
    Ok(())
}

/// Shared body of `fmiXDeSerializeFMUstate`: validates the bytes completely
/// (frame, checksum, every field: [`crate::model::state`]) and creates or
/// updates an FMU state of `i`; refused bytes leave the instance and `*out`
/// as they were.
///
/// # Safety
/// `bytes` must be NULL or point to `size` bytes; `out` NULL or a writable
/// handle (NULL or a state of `i`).
pub(crate) unsafe fn deserialize_fmu_state(
    i: &mut Instance,
    bytes: *const u8,
    size: usize,
    out: *mut *mut c_void,
) -> Result<(), String> {
    // SAFETY: contract of this function.
    let bytes = unsafe { slice(bytes, size, "serializedState") }?;
    // Refuse corrupt bytes now rather than at fmiXSetFMUstate.
    Model::new().restore(bytes).map_err(|e| e.0)?;
    // SAFETY: forwarded contract.
    unsafe { hand_out(i, out, Snapshot { bytes: bytes.to_vec() }) }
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
        let mut names = HashSet::new();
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
