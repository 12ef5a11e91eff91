//! Entry points shared by the `cargo-fuzz` targets (`fuzz/` at the
//! repository root) and the normal test suite, so that what the fuzzer
//! exercises is exactly what every CI run replays (its corpus included).
//!
//! Each function takes arbitrary bytes and panics when an invariant of the
//! FMU breaks; a panic is what a fuzzer reports as a crash.

use crate::lifecycle::State;
use crate::model::{state, Model, Phase};
use crate::variables::{self as var, Id, N_REAL};

/// What [`fmu_state`] did with the bytes.
#[derive(Debug, Clone, PartialEq)]
pub enum StateOutcome {
    /// Refused, with the message the FMU logs.
    Refused(String),
    /// Accepted; `steps` steps then completed (each with finite outputs).
    Accepted {
        /// The machine state saved in the bytes.
        machine: State,
        /// Steps that completed after the restore.
        steps: usize,
    },
}

fn all_finite(m: &Model) -> Result<(), String> {
    for vr in 0..N_REAL as u32 {
        let x = m.get_real(vr).map_err(|e| e.0)?;
        if !x.is_finite() {
            return Err(format!("real vr {vr} = {x}"));
        }
    }
    Ok(())
}

/// Restores `bytes` into a fresh model as `fmi2DeSerializeFMUstate` +
/// `fmi2SetFMUstate` do, then goes on as an importer would: initializes a
/// state saved before initialization, and steps a running one (a third of
/// an interval, then a whole one, with the inputs it holds).
///
/// # Panics
/// When a refused state changed the model, when a step that returned `Ok`
/// left a non-finite output, or when an accepted state does not survive
/// its own save and restore.
pub fn fmu_state(bytes: &[u8]) -> StateOutcome {
    let fresh = Model::new().save(State::Instantiated);
    let mut m = Model::new();
    let machine = match m.restore(bytes) {
        Ok(machine) => machine,
        Err(e) => {
            assert!(e.0.starts_with("serialized FMU state refused: "), "unexpected message: {e}");
            assert_eq!(m.save(State::Instantiated), fresh, "a refused state changed the model");
            return StateOutcome::Refused(e.0);
        }
    };
    all_finite(&m).unwrap_or_else(|e| panic!("accepted state with a non-finite value: {e}"));
    let again = m.save(machine);
    let mut twin = Model::new();
    assert_eq!(twin.restore(&again).map_err(|e| e.0), Ok(machine), "an accepted state does not restore after saving");
    let mut steps = 0;
    if machine == State::Terminated {
        return StateOutcome::Accepted { machine, steps };
    }
    if m.phase() == Phase::Configuring && m.exit_initialization().is_err() {
        return StateOutcome::Accepted { machine, steps };
    }
    let tau = m.get_real(var::vr(Id::Tau, 0)).expect("tau");
    for h in [tau / 3.0, tau] {
        let t = m.time();
        if m.do_step(t, h).is_err() {
            break;
        }
        all_finite(&m).unwrap_or_else(|e| panic!("fmi2OK step with a non-finite output: {e}"));
        steps += 1;
    }
    StateOutcome::Accepted { machine, steps }
}

/// The fuzz target's body: `bytes` as they are, then with a valid header
/// and checksum put on them ([`state::seal`]), so that mutations also reach
/// the field validation behind the checksum.
///
/// # Panics
/// As [`fmu_state`].
pub fn fuzz_state(bytes: &[u8]) {
    fmu_state(bytes);
    let mut sealed = bytes.to_vec();
    state::seal(&mut sealed);
    fmu_state(&sealed);
}
