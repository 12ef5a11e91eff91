//! The table of the FMI 3.0 instance functions this FMU provides:
//! initialization, the accessors of the types it has variables of, FMU
//! states and the communication step. One row per exported function: the
//! shape of the ABI, each body a call of the shared part.

use super::types::*;
use super::values::{get3, resolve_all, set3, to_i32, to_u64, Access};
use crate::ffi::instance::{
    deserialize_fmu_state, do_step, fmu_state_size, free_fmu_state, get_fmu_state, get_strings, serialize_fmu_state,
    set_debug_logging, set_fmu_state, set_strings,
};
use crate::ffi::log::Level;
use crate::ffi::{fmi_functions, non_null, slice, slice_mut};
use crate::identity::LOG_EVENTS;
use crate::machine::{states, Function, State, ANY_INSTANTIATED, GETTABLE3, SETTABLE3, STEP_MODE};
use crate::model::Model;
use crate::variables::TIME_VR;
use fmi3Status::{fmi3OK, fmi3Warning};
use planner::num::Num;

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

    /// `fmi3Terminate`.
    fn fmi3Terminate() { mask: states(&[STEP_MODE]), then: Some(State::Terminated) } |_| { Ok(fmi3OK) }

    /// `fmi3Reset`: back to Instantiated with every variable at its start value.
    fn fmi3Reset() { mask: ANY_INSTANTIATED, then: Some(State::Instantiated) } |i| {
        i.model.reset();
        Ok(fmi3OK)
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
}
