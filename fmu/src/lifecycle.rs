//! The states of an instance's lifecycle (the FMI 2.0 co-simulation
//! states), as the state machine ([`crate::machine`]) tracks them and as a
//! saved FMU state ([`crate::model::state`]) carries them. A leaf, so that
//! the model can save and validate the state without reaching the machine.
//!
//! The FMI 3.0 co-simulation states this FMU reaches (it has no event
//! mode, no clocks and no configuration mode) are the same four:
//! Instantiated, InitializationMode, StepMode (= [`State::StepComplete`])
//! and Terminated ([`State::fmi3_name`]); so a saved state means the same
//! under either interface.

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
    /// Every state, in the order of their bits.
    pub const ALL: [State; 8] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
    ];

    /// Stable code for serialized FMU states.
    pub fn code(self) -> u8 {
        (self as u16).trailing_zeros() as u8
    }

    /// Inverse of [`State::code`].
    pub fn from_code(c: u8) -> Option<State> {
        State::ALL.into_iter().find(|s| s.code() == c)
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

impl State {
    /// Name as in the FMI 3.0 standard, for the states an FMI 3.0
    /// co-simulation instance of this FMU can be in (the others are FMI
    /// 2.0 states that FMI 3.0 has no counterpart for).
    pub fn fmi3_name(self) -> &'static str {
        match self {
            State::StepComplete => "StepMode",
            State::StepFailed => "StepDiscarded",
            s => s.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for s in State::ALL {
            assert_eq!(State::from_code(s.code()), Some(s));
        }
        assert_eq!(State::from_code(8), None);
    }
}
