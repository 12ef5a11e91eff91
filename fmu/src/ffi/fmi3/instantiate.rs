//! The FMI 3.0 functions without an instance: the version, the three
//! instantiations (Co-Simulation; Model Exchange and Scheduled Execution,
//! which this FMU refuses with the reason) and `fmi3FreeInstance`.

use super::log::Logger;
use super::types::*;
use crate::ffi::guard;
use crate::ffi::instance::Instance;
use crate::ffi::log::{Level, Sink};
use crate::identity::{self, LOG_CATEGORIES, LOG_STATUS_ERROR};
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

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

/// What an instantiation of another interface than Co-Simulation (`func`)
/// returns: NULL, after logging why. The body of the two functions below,
/// whose alike parameter lists are the ABI's (one function per symbol).
fn co_simulation_only(logger: Option<fmi3LogMessageCallback>, env: *mut c_void, func: &str) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let msg = "not supported: this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)";
        refuse(logger, env, func, msg)
    }));
    result.unwrap_or(std::ptr::null_mut())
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

/// An instantiation this FMU refuses: the parameters FMI 3 gives every
/// `fmi3Instantiate*` function, then `$extra`'s; the body logs why
/// ([`co_simulation_only`]) and returns NULL. One exported symbol each, as
/// the ABI asks, written once here.
macro_rules! refused_instantiation {
    ($(#[$doc:meta])* $name:ident($($extra:ident: $ty:ty),*)) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `instanceName` must be NULL or NUL-terminated; `logMessage` NULL or valid.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            _instanceName: fmi3String,
            _instantiationToken: fmi3String,
            _resourcePath: fmi3String,
            _visible: fmi3BooleanIn,
            _loggingOn: fmi3BooleanIn,
            instanceEnvironment: fmi3InstanceEnvironment,
            logMessage: Option<fmi3LogMessageCallback>,
            $($extra: $ty),*
        ) -> fmi3Instance {
            co_simulation_only(logMessage, instanceEnvironment, stringify!($name))
        }
    };
}

refused_instantiation!(
    /// `fmi3InstantiateModelExchange`: this FMU is Co-Simulation only; logs
    /// why and returns NULL.
    fmi3InstantiateModelExchange()
);

refused_instantiation!(
    /// `fmi3InstantiateScheduledExecution`: this FMU is Co-Simulation only;
    /// logs why and returns NULL.
    fmi3InstantiateScheduledExecution(
        _clockUpdate: fmi3Callback,
        _lockPreemption: fmi3Callback,
        _unlockPreemption: fmi3Callback
    )
);

/// `fmi3FreeInstance`: frees the instance and its FMU states, in every
/// state; anything but a live FMI 3.0 instance is ignored. From a callback
/// of the instance, the instance is freed when the call that made the
/// callback returns.
#[no_mangle]
pub extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    guard::free_instance(instance, true);
}
