//! The table of the FMI 3.0 instance functions this FMU does not provide:
//! the accessors of the types it has no variables of (only the empty call
//! succeeds), and Model Exchange, Scheduled Execution, event mode, clocks,
//! configuration mode, derivatives and dependencies. Each exists, as the
//! ABI asks, and fails with `fmi3Error` and a message saying why.
//!
//! The functions that only refuse are one row each of the `refused` table
//! (the C signature, why, the doc line): the ABI asks for one exported
//! symbol per function, and the table writes their one body once.

use super::types::*;
use super::values::none_of;
use crate::ffi::fmi_functions;
use crate::machine::{Function, ANY_INSTANTIATED, GETTABLE3, SETTABLE3};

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

const NO_DEPENDENCIES: &str =
    "the dependencies are those of ModelStructure in modelDescription.xml (providesPerElementDependencies=\"false\")";
const NO_DIRECTIONAL: &str = "providesDirectionalDerivatives=\"false\"";
const NO_ADJOINT: &str = "providesAdjointDerivatives=\"false\"";
const NO_OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder=\"0\"";
const NO_SE: &str = "this FMU implements Co-Simulation only, not Scheduled Execution";

/// The table, with a getter and a setter for each type of `absent` (the
/// types of which this FMU has no variables, and whose accessors take
/// nothing but value references and `nValues`): rows of one shape, one per
/// exported symbol, written once here.
macro_rules! unsupported_functions {
    (
        absent: [$($get:ident / $set:ident: $ty:ty = $label:literal;)*]
        refused: [$($name:ident($($arg:ident: $aty:ty),*) = $why:expr, $doc:literal;)*]
        $($rows:tt)*
    ) => {
        fmi_functions! {
            instance: fmi3Instance, status: fmi3Status, defaults: Function::DEFAULT3;
            $(
                #[doc = concat!("`", stringify!($get), "`: no ", $label, " variables.")]
                ///
                /// # Safety
                /// `vr` must be NULL or point to `nvr` elements.
                unsafe fn $get(vr: *const fmi3ValueReference, nvr: usize, _values: *mut $ty, nValues: usize) {
                    mask: GETTABLE3,
                } |_| {
                    // SAFETY: forwarded contract.
                    unsafe { none_of(vr, nvr, nValues, $label) }
                }

                #[doc = concat!("`", stringify!($set), "`: no ", $label, " variables.")]
                ///
                /// # Safety
                /// `vr` must be NULL or point to `nvr` elements.
                unsafe fn $set(vr: *const fmi3ValueReference, nvr: usize, _values: *const $ty, nValues: usize) {
                    mask: SETTABLE3,
                } |_| {
                    // SAFETY: forwarded contract.
                    unsafe { none_of(vr, nvr, nValues, $label) }
                }
            )*
            $(
                #[doc = concat!("`", stringify!($name), "`: ", $doc)]
                fn $name($($arg: $aty),*) { mask: ANY_INSTANTIATED } |_| { unsupported($why) }
            )*
            $($rows)*
        }
    };
}

unsupported_functions! {
    absent: [
        fmi3GetFloat32 / fmi3SetFloat32: fmi3Float32 = "Float32";
        fmi3GetInt8 / fmi3SetInt8: i8 = "Int8";
        fmi3GetUInt8 / fmi3SetUInt8: u8 = "UInt8";
        fmi3GetInt16 / fmi3SetInt16: i16 = "Int16";
        fmi3GetUInt16 / fmi3SetUInt16: u16 = "UInt16";
        fmi3GetUInt32 / fmi3SetUInt32: u32 = "UInt32";
    ]

    refused: [
        fmi3EnterEventMode() = NO_EVENTS, "not supported (no event mode).";
        fmi3GetNumberOfVariableDependencies(
            _valueReference: fmi3ValueReference, _nDependencies: *mut usize
        ) = NO_DEPENDENCIES, "not provided.";
        fmi3GetVariableDependencies(
            _dependent: fmi3ValueReference, _elementIndicesOfDependent: *mut usize,
            _independents: *mut fmi3ValueReference, _elementIndicesOfIndependents: *mut usize,
            _dependencyKinds: *mut fmi3DependencyKind, _nDependencies: usize
        ) = NO_DEPENDENCIES, "not provided.";
        fmi3GetDirectionalDerivative(
            _unknowns: *const fmi3ValueReference, _nUnknowns: usize, _knowns: *const fmi3ValueReference,
            _nKnowns: usize, _seed: *const fmi3Float64, _nSeed: usize, _sensitivity: *mut fmi3Float64,
            _nSensitivity: usize
        ) = NO_DIRECTIONAL, "not provided.";
        fmi3GetAdjointDerivative(
            _unknowns: *const fmi3ValueReference, _nUnknowns: usize, _knowns: *const fmi3ValueReference,
            _nKnowns: usize, _seed: *const fmi3Float64, _nSeed: usize, _sensitivity: *mut fmi3Float64,
            _nSensitivity: usize
        ) = NO_ADJOINT, "not provided.";
        fmi3EnterConfigurationMode() = NO_CONFIG, "not supported (no structural parameters).";
        fmi3ExitConfigurationMode() = NO_CONFIG, "not supported (no structural parameters).";
        fmi3GetIntervalDecimal(
            _vr: *const fmi3ValueReference, _nvr: usize, _intervals: *mut fmi3Float64,
            _qualifiers: *mut fmi3IntervalQualifier
        ) = NO_CLOCKS, "no clocks.";
        fmi3GetIntervalFraction(
            _vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut fmi3UInt64,
            _resolutions: *mut fmi3UInt64, _qualifiers: *mut fmi3IntervalQualifier
        ) = NO_CLOCKS, "no clocks.";
        fmi3GetShiftDecimal(
            _vr: *const fmi3ValueReference, _nvr: usize, _shifts: *mut fmi3Float64
        ) = NO_CLOCKS, "no clocks.";
        fmi3GetShiftFraction(
            _vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut fmi3UInt64,
            _resolutions: *mut fmi3UInt64
        ) = NO_CLOCKS, "no clocks.";
        fmi3SetIntervalDecimal(
            _vr: *const fmi3ValueReference, _nvr: usize, _intervals: *const fmi3Float64
        ) = NO_CLOCKS, "no clocks.";
        fmi3SetIntervalFraction(
            _vr: *const fmi3ValueReference, _nvr: usize, _counters: *const fmi3UInt64,
            _resolutions: *const fmi3UInt64
        ) = NO_CLOCKS, "no clocks.";
        fmi3SetShiftDecimal(
            _vr: *const fmi3ValueReference, _nvr: usize, _shifts: *const fmi3Float64
        ) = NO_CLOCKS, "no clocks.";
        fmi3SetShiftFraction(
            _vr: *const fmi3ValueReference, _nvr: usize, _counters: *const fmi3UInt64,
            _resolutions: *const fmi3UInt64
        ) = NO_CLOCKS, "no clocks.";
        fmi3EvaluateDiscreteStates() = NO_EVENTS, "not supported (no event mode).";
        fmi3UpdateDiscreteStates(
            _discreteStatesNeedUpdate: *mut fmi3Boolean, _terminateSimulation: *mut fmi3Boolean,
            _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
            _valuesOfContinuousStatesChanged: *mut fmi3Boolean, _nextEventTimeDefined: *mut fmi3Boolean,
            _nextEventTime: *mut fmi3Float64
        ) = NO_EVENTS, "not supported (no event mode).";
        fmi3EnterContinuousTimeMode() = NO_ME, "Model Exchange only.";
        fmi3CompletedIntegratorStep(
            _noSetFMUStatePriorToCurrentPoint: fmi3BooleanIn, _enterEventMode: *mut fmi3Boolean,
            _terminateSimulation: *mut fmi3Boolean
        ) = NO_ME, "Model Exchange only.";
        fmi3SetTime(_time: fmi3Float64) = NO_ME, "Model Exchange only.";
        fmi3SetContinuousStates(
            _continuousStates: *const fmi3Float64, _nContinuousStates: usize
        ) = NO_ME, "Model Exchange only.";
        fmi3GetContinuousStateDerivatives(
            _derivatives: *mut fmi3Float64, _nContinuousStates: usize
        ) = NO_ME, "Model Exchange only.";
        fmi3GetEventIndicators(
            _eventIndicators: *mut fmi3Float64, _nEventIndicators: usize
        ) = NO_ME, "Model Exchange only.";
        fmi3GetContinuousStates(
            _continuousStates: *mut fmi3Float64, _nContinuousStates: usize
        ) = NO_ME, "Model Exchange only.";
        fmi3GetNominalsOfContinuousStates(
            _nominals: *mut fmi3Float64, _nContinuousStates: usize
        ) = NO_ME, "Model Exchange only.";
        fmi3GetNumberOfEventIndicators(_nEventIndicators: *mut usize) = NO_ME, "Model Exchange only.";
        fmi3GetNumberOfContinuousStates(_nContinuousStates: *mut usize) = NO_ME, "Model Exchange only.";
        fmi3EnterStepMode() = NO_EVENTS, "not supported (no event mode to leave).";
        fmi3GetOutputDerivatives(
            _vr: *const fmi3ValueReference, _nvr: usize, _orders: *const fmi3Int32,
            _values: *mut fmi3Float64, _nValues: usize
        ) = NO_OUTPUT_DERIVATIVES, "not provided.";
        fmi3ActivateModelPartition(
            _clockReference: fmi3ValueReference, _activationTime: fmi3Float64
        ) = NO_SE, "Scheduled Execution only.";
    ]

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

}
