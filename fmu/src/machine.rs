//! The FMI 2.0 Co-Simulation state machine: which call is allowed in which
//! state, with one allowed-state mask per function as in the Reference FMUs
//! (`modelica/Reference-FMUs`, `src/fmi2Functions.c`). A call outside its mask
//! is an "Illegal call sequence": logged, `fmi2Error`, and the instance
//! becomes [`State::Terminated`]. The masks themselves stand beside each
//! function in the table of the FFI layer (`ffi/fmi2.rs`); this module gives them their type
//! ([`Function`]) and their meaning ([`Function::check`], [`Function::next`]).
//!
//! The FMI 3.0 Co-Simulation state machine (the table in `ffi/fmi3.rs`, masks as
//! in the Reference FMUs' `src/fmi3Functions.c`, restricted to the states
//! this FMU can reach: no event, configuration or clock activation mode) uses
//! the same states under their FMI 3 names ([`State::fmi3_name`]):
//! StepMode is [`STEP_MODE`].

pub use crate::lifecycle::State;
use State::*;

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    /// Whether `s` is in the set.
    pub fn allows(self, s: State) -> bool {
        self.0 & s as u16 != 0
    }
}

/// The set of `states`.
pub const fn states(states: &[State]) -> Mask {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i] as u16;
        i += 1;
    }
    Mask(bits)
}

/// Every state between `fmi2Instantiate` and `fmi2FreeInstance`.
pub const ANY_INSTANTIATED: Mask = Mask(states(&State::ALL).0 & !(StartAndEnd as u16));
/// Every state of an instance outside a step in progress.
pub const NOT_STEPPING: Mask = Mask(ANY_INSTANTIATED.0 & !(StepInProgress as u16));
/// Where the getters are allowed (FMI 2.0, section 4.2.4).
pub const GETTABLE: Mask = states(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated]);
/// Where inputs and parameters may be set.
pub const SETTABLE: Mask = states(&[Instantiated, InitializationMode, StepComplete]);
/// Where the status inquiries are allowed.
pub const STATUS: Mask = states(&[StepComplete, StepInProgress, StepFailed, Terminated]);

/// FMI 3.0 Step Mode: the state after `fmi3ExitInitializationMode` (no event mode).
pub const STEP_MODE: State = StepComplete;
/// Where the FMI 3.0 getters are allowed: also in Instantiated, where they
/// read the start values (FMI 3.0 section 2.3.2; calculated outputs read 0
/// until initialization), unlike FMI 2.0.
pub const GETTABLE3: Mask = states(&[Instantiated, InitializationMode, STEP_MODE, Terminated]);
/// Where FMI 3.0 inputs and parameters may be set (the model refuses
/// parameters after initialization, as for FMI 2.0).
pub const SETTABLE3: Mask = states(&[Instantiated, InitializationMode, STEP_MODE]);

/// What the state machine knows of one FMI function: its name (for
/// messages), the states in which it may be called (FMI 2.0, section 4.2.4),
/// the state after it succeeds, and whether a failure keeps the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Function {
    /// The C name.
    pub name: &'static str,
    /// The states in which it may be called.
    pub mask: Mask,
    /// The state after a successful call (`None`: unchanged).
    pub then: Option<State>,
    /// Whether a failure leaves the instance in its state instead of
    /// Terminated: the FMU-state functions refuse before changing anything
    /// (a refused state is untrusted input, not a failed simulation).
    pub keeps_state_on_error: bool,
    /// Whether this is an FMI 3.0 function (its messages use the FMI 3.0
    /// state names, and it accepts FMI 3.0 instances only).
    pub fmi3: bool,
}

impl Function {
    /// The fields a table row does not give: allowed nowhere, no transition,
    /// failures terminate.
    pub const DEFAULT: Function =
        Function { name: "", mask: Mask(0), then: None, keeps_state_on_error: false, fmi3: false };
    /// [`Function::DEFAULT`] of an FMI 3.0 function.
    pub const DEFAULT3: Function = Function { fmi3: true, ..Function::DEFAULT };

    /// Checks a call against the current state.
    pub fn check(&self, state: State) -> Result<(), String> {
        if self.mask.allows(state) {
            Ok(())
        } else {
            let name = if self.fmi3 { state.fmi3_name() } else { state.name() };
            Err(format!("{}: Illegal call sequence (the instance is in state {name}).", self.name))
        }
    }

    /// The state after a successful call from `state`.
    pub fn next(&self, state: State) -> State {
        self.then.unwrap_or(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_and_next_follow_the_mask_and_the_transition() {
        let f = Function { name: "fmi2Reset", mask: NOT_STEPPING, then: Some(Instantiated), ..Function::DEFAULT };
        assert!(f.check(Terminated).is_ok());
        assert!(f.check(StartAndEnd).unwrap_err().contains("fmi2Reset: Illegal call sequence"));
        assert_eq!(f.next(Terminated), Instantiated);
        assert_eq!(Function::DEFAULT.next(StepComplete), StepComplete);
        assert!(State::ALL.iter().all(|&s| !Function::DEFAULT.mask.allows(s)));
        let live = [Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated];
        assert_eq!(NOT_STEPPING, states(&live));
        assert_eq!(ANY_INSTANTIATED, states(&[&live[..], &[StepInProgress]].concat()));
        let f3 = Function { name: "fmi3DoStep", mask: states(&[STEP_MODE]), ..Function::DEFAULT3 };
        assert!(f3
            .check(Terminated)
            .unwrap_err()
            .contains("fmi3DoStep: Illegal call sequence (the instance is in state Terminated)"));
        assert!(f3.check(StepComplete).is_ok());
        let f3 = Function { name: "fmi3Terminate", mask: states(&[Instantiated]), ..Function::DEFAULT3 };
        assert!(f3.check(StepComplete).unwrap_err().contains("state StepMode"));
        assert!(GETTABLE3.allows(Instantiated) && !GETTABLE.allows(Instantiated));
        assert!(GETTABLE3.allows(STEP_MODE) && SETTABLE3.allows(STEP_MODE) && !SETTABLE3.allows(Terminated));
    }
}
