//! The FMI 2.0 Co-Simulation state machine: which call is allowed in which
//! state, with one allowed-state mask per function as in the Reference FMUs
//! (`modelica/Reference-FMUs`, `src/fmi2Functions.c`). A call outside its mask
//! is an "Illegal call sequence": logged, `fmi2Error`, and the instance
//! becomes [`State::Terminated`].

/// States of a co-simulation slave (bit flags, so that masks are unions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
pub enum State {
    /// Before instantiation / after freeing (never observed by an instance).
    StartAndEnd = 1 << 0,
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated = 1 << 1,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 2,
    /// Ready for `fmi2DoStep`.
    StepComplete = 1 << 3,
    /// Inside an asynchronous `fmi2DoStep` (never: steps are synchronous).
    StepInProgress = 1 << 4,
    /// After a failed step (never: a failing step terminates).
    StepFailed = 1 << 5,
    /// After `fmi2CancelStep` (never).
    StepCanceled = 1 << 6,
    /// After `fmi2Terminate` or an error.
    Terminated = 1 << 7,
}

impl State {
    /// Stable code for serialized FMU states.
    pub fn code(self) -> u8 {
        (self as u16).trailing_zeros() as u8
    }

    /// Inverse of [`State::code`].
    pub fn from_code(c: u8) -> Option<State> {
        use State::*;
        [
            StartAndEnd,
            Instantiated,
            InitializationMode,
            StepComplete,
            StepInProgress,
            StepFailed,
            StepCanceled,
            Terminated,
        ]
        .into_iter()
        .find(|s| s.code() == c)
    }

    /// Name as in the FMI standard.
    pub fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "StartAndEnd",
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
        }
    }
}

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    /// Whether `s` is in the set.
    pub fn allows(self, s: State) -> bool {
        self.0 & s as u16 != 0
    }
}

const fn m(states: &[State]) -> Mask {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i] as u16;
        i += 1;
    }
    Mask(bits)
}

use State::*;

/// The instance functions of the FMI 2.0 common and co-simulation API.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)] // each variant is the FMI function of the same name
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const ANY_LIVE: Mask = m(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated]);
const GETTABLE: Mask = m(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated]);
const STATUS: Mask = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);

impl Func {
    /// The states in which the function may be called (FMI 2.0, section 4.2.4).
    pub fn mask(self) -> Mask {
        use Func::*;
        match self {
            SetDebugLogging => m(&[
                Instantiated,
                InitializationMode,
                StepComplete,
                StepInProgress,
                StepFailed,
                StepCanceled,
                Terminated,
            ]),
            FreeInstance => m(&[
                StartAndEnd,
                Instantiated,
                InitializationMode,
                StepComplete,
                StepInProgress,
                StepFailed,
                StepCanceled,
                Terminated,
            ]),
            Reset => ANY_LIVE,
            SetupExperiment | EnterInitializationMode => m(&[Instantiated]),
            ExitInitializationMode => m(&[InitializationMode]),
            Terminate => m(&[StepComplete, StepFailed]),
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => GETTABLE,
            SetReal | SetInteger | SetBoolean | SetString => m(&[Instantiated, InitializationMode, StepComplete]),
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => ANY_LIVE,
            SetRealInputDerivatives => m(&[Instantiated, InitializationMode, StepComplete]),
            GetRealOutputDerivatives => m(&[StepComplete, StepFailed, StepCanceled, Terminated]),
            DoStep => m(&[StepComplete]),
            CancelStep => m(&[StepInProgress]),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STATUS,
        }
    }

    /// Whether a failure leaves the instance in its state instead of
    /// Terminated: the FMU-state functions refuse before changing anything
    /// (a refused state is untrusted input, not a failed simulation).
    pub fn keeps_state_on_error(self) -> bool {
        use Func::*;
        matches!(
            self,
            GetFMUstate | SetFMUstate | FreeFMUstate | SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate
        )
    }

    /// The C name, for messages.
    pub fn name(self) -> &'static str {
        use Func::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

/// Checks a call against the current state.
pub fn check(func: Func, state: State) -> Result<(), String> {
    if func.mask().allows(state) {
        Ok(())
    } else {
        Err(format!("{}: Illegal call sequence (the instance is in state {}).", func.name(), state.name()))
    }
}

/// The state after a successful call of `func` from `state`.
pub fn next(func: Func, state: State) -> State {
    match func {
        Func::EnterInitializationMode => InitializationMode,
        Func::ExitInitializationMode => StepComplete,
        Func::Terminate => Terminated,
        Func::Reset => Instantiated,
        _ => state,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_follow_the_standard() {
        assert!(check(Func::DoStep, Instantiated).unwrap_err().contains("Illegal call sequence"));
        assert!(check(Func::DoStep, StepComplete).is_ok());
        assert!(check(Func::SetupExperiment, InitializationMode).is_err());
        assert!(check(Func::GetReal, Instantiated).is_err());
        assert!(check(Func::Reset, Terminated).is_ok());
        assert!(check(Func::Terminate, Terminated).is_err());
        assert!(check(Func::CancelStep, StepComplete).is_err());
        for s in [StartAndEnd, Instantiated, Terminated, StepCanceled] {
            assert_eq!(State::from_code(s.code()), Some(s));
        }
        assert_eq!(next(Func::Reset, Terminated), Instantiated);
    }
}
