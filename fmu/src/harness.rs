//! Entry points shared by the `cargo-fuzz` targets (`fuzz/` at the
//! repository root) and the normal test suite, so that what the fuzzer
//! exercises is exactly what every CI run replays (its corpus included).
//!
//! Each function takes arbitrary bytes and panics when an invariant of the
//! FMU breaks; a panic is what a fuzzer reports as a crash.

use crate::lifecycle::State;
use crate::model::{state, Model, Phase};
use crate::variables::{self as var, vr, Id, N_REAL};
use std::sync::atomic::{AtomicU8, AtomicUsize, Ordering};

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

/// Every Real finite, but for the `export_limit` input, which may be `+inf`
/// (none, METHOD.md 14) and must be a cap.
fn all_finite(m: &Model) -> Result<(), String> {
    let cap_vr = var::vr(Id::ExportLimit, 0);
    for vr in 0..N_REAL as u32 {
        let x = m.get_real(vr).map_err(|e| e.0)?;
        if vr == cap_vr {
            if planner::cap::check_cap(x).is_none() {
                return Err(format!("export_limit (real vr {vr}) = {x} is no cap"));
            }
            continue;
        }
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

/// What [`fmi3_calls`] observed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CallsOutcome {
    /// Calls that returned `fmi3OK` or `fmi3Warning`.
    pub completed: usize,
    /// Calls that returned `fmi3Error`.
    pub refused: usize,
    /// Instances freed by their own `logMessage` during a refused call.
    pub freed_in_callback: usize,
    /// Steps refused by the work bound (`MAX_STEP_WORK`).
    pub over_budget: usize,
}

/// Messages of the [`fmi3_calls`] instances (one process-wide list: the
/// FMI 3.0 logger gets no instance, and fuzz inputs run one at a time).
static CALL_LOG: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// An instance the next message frees from inside the callback (0: none),
/// as a hostile importer would.
static FREE_ON_LOG: AtomicUsize = AtomicUsize::new(0);
/// The status of a call on that instance made from the callback before
/// freeing it (`u8::MAX`: none made).
static REENTERED: AtomicU8 = AtomicU8::new(u8::MAX);

unsafe extern "C" fn call_logger(
    _: *mut std::ffi::c_void,
    _: crate::ffi::fmi3::fmi3Status,
    _: *const std::ffi::c_char,
    msg: *const std::ffi::c_char,
) {
    use crate::ffi::fmi3::{fmi3FreeInstance, fmi3GetFloat64};
    // SAFETY: the FMU passes a valid NUL-terminated message.
    let text = unsafe { std::ffi::CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    CALL_LOG.lock().unwrap_or_else(|p| p.into_inner()).push(text);
    let c = FREE_ON_LOG.swap(0, Ordering::SeqCst) as *mut std::ffi::c_void;
    if !c.is_null() {
        let mut t = 0.0;
        // SAFETY: one value reference, one value; `c` is the instance
        // logging, which the FMU must refuse without touching it.
        let s = unsafe { fmi3GetFloat64(c, &crate::variables::TIME_VR, 1, &mut t, 1) };
        REENTERED.store(s as u8, Ordering::SeqCst);
        fmi3FreeInstance(c);
    }
}

/// The work figures of a refusal by `MAX_STEP_WORK`: `(work units per
/// epoch, the longest step that fits in intervals)`, read from its message.
fn budget_hint(msg: &str) -> Option<(u64, u64)> {
    let number_after = |key: &str| -> Option<u64> {
        let rest = &msg[msg.find(key)? + key.len()..];
        rest.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()
    };
    Some((number_after("planning epochs of ")?, number_after("steps of at most ")?))
}

/// Drives one FMI 3.0 instance through the C ABI with a call sequence
/// decoded from `bytes` (4 bytes a call: which call, and three argument
/// bytes): array getters and setters with value references among the
/// variables, `time` and unknown ones, right and wrong `nValues`, values in
/// and out of range, steps of every size (one over the work bound), the
/// lifecycle calls, FMU-state round trips and a `logMessage` that frees its
/// instance, in any order.
///
/// # Panics
/// When a call returns anything but OK, Warning or Error, when a getter or
/// setter completes although `nValues` is not the number of elements of its
/// value references, when a Float64 read after `fmi3OK` is not finite, when
/// `fmi3DoStep` completes with a flag set or a wrong last successful time,
/// when `fmi3SetFloat64` accepts a value outside its variable's min/max,
/// when a step refused by the work bound proposes a step that does not fit,
/// when a call made from `logMessage` on the instance that is logging is
/// not refused or an instance freed there stays alive (an operation frees
/// it from its callback during a refused step, then goes on with a new
/// one), or when any message reports an internal error (a caught panic).
pub fn fmi3_calls(bytes: &[u8]) -> CallsOutcome {
    use crate::ffi::fmi3::*;
    use crate::variables::{vars3, TIME_VR};
    use planner::config::limits::MAX_STEP_WORK;
    let token = std::ffi::CString::new(crate::xml3::instantiation_token()).expect("no NUL in the token");
    let instantiate = || {
        // SAFETY: valid strings, no intermediate variables, a valid logger.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"fuzz".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                1,
                0,
                0,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(call_logger),
                None,
            )
        };
        assert!(!c.is_null(), "instantiation failed");
        c
    };
    let mut c = instantiate();
    // Whether the last message refuses a step by the work bound; if so, the
    // step it proposes fits and one more interval does not.
    let over_budget = || {
        let log = CALL_LOG.lock().unwrap_or_else(|p| p.into_inner());
        let Some(m) = log.last().filter(|m| m.contains("MAX_STEP_WORK")) else { return false };
        let (per_epoch, fit) = budget_hint(m).unwrap_or_else(|| panic!("no figures in `{m}`"));
        assert!(fit >= 1 && fit * per_epoch <= MAX_STEP_WORK, "{m}");
        assert!((fit + 1) * per_epoch > MAX_STEP_WORK, "{m}");
        true
    };
    // The numeric variables (none of these calls reads or sets a String),
    // so that the committed call sequences keep their value references.
    let mut vrs: Vec<(u32, usize)> =
        vars3().filter(|v| v.ty() != crate::variables::Fmi3Type::String).map(|v| (v.vr, v.spec.count)).collect();
    vrs.extend([(TIME_VR, 1), (vr(Id::Wind, 1), 0), (9999, 0), (u32::MAX, 0)]);
    let count = |r: u32| vrs.iter().find(|x| x.0 == r).map_or(0, |x| x.1);
    let xs = [0.0, 1.0, 5.5, 150.0, 1800.0, -1.0, f64::NAN, f64::INFINITY, 1e300, 3.0];
    let mut out = CallsOutcome::default();
    let mut state: *mut std::ffi::c_void = std::ptr::null_mut();
    let mut time = 0.0;
    for call in bytes.chunks(4) {
        let [op, a, b, d] = [0, 1, 2, 3].map(|i| call.get(i).copied().unwrap_or(0));
        let refs: Vec<u32> = (0..usize::from(b % 3)).map(|j| vrs[(usize::from(a) + 7 * j) % vrs.len()].0).collect();
        let want: usize = refs.iter().map(|&r| count(r)).sum();
        let n = if d % 4 == 0 { want } else { usize::from(d) % 40 };
        let mut values = vec![xs[usize::from(d) % xs.len()]; n];
        let sizes_ok = n == want && refs.iter().all(|&r| count(r) > 0);
        let status = match op % 8 {
            0 => {
                // SAFETY: arrays of the stated lengths.
                let s = unsafe { fmi3GetFloat64(c, refs.as_ptr(), refs.len(), values.as_mut_ptr(), n) };
                if s == fmi3Status::fmi3OK {
                    assert!(values.iter().all(|x| x.is_finite()), "a non-finite Float64 after fmi3OK: {values:?}");
                }
                s
            }
            1 => {
                // SAFETY: arrays of the stated lengths.
                let s = unsafe { fmi3SetFloat64(c, refs.as_ptr(), refs.len(), values.as_ptr(), n) };
                if s == fmi3Status::fmi3OK {
                    // Every value accepted lies within its variable's min/max
                    // (the Sigma entries' physical bounds among them).
                    let scalars = refs.iter().flat_map(|&r| (0..count(r) as u32).map(move |j| r + j));
                    for (x, r) in values.iter().zip(scalars) {
                        if let Some(v) = var::lookup(var::Store::Real, r) {
                            let within = v.spec.min.is_none_or(|m| *x >= m) && v.spec.max.is_none_or(|m| *x <= m);
                            assert!(within, "fmi3SetFloat64 accepted {} = {x}, outside its bounds", v.name);
                        }
                    }
                }
                s
            }
            2 => {
                let ints: Vec<i64> = values.iter().map(|&x| if x.is_finite() { x as i64 } else { i64::MIN }).collect();
                // SAFETY: arrays of the stated lengths.
                unsafe { fmi3SetInt64(c, refs.as_ptr(), refs.len(), ints.as_ptr(), n) }
            }
            3 => {
                let mut h = [60.0, 600.0, 1800.0, 1e-3, 0.0, -60.0, f64::NAN, 1e12, 1.8e7][usize::from(a) % 9];
                let mut controller = 0i64;
                let cv = vr(Id::Controller, 0);
                // SAFETY: one value reference, one value.
                let read = unsafe { fmi3GetInt64(c, &cv, 1, &mut controller, 1) };
                if h == 1.8e7 && (read != fmi3Status::fmi3OK || controller == 1) {
                    // 10,000 intervals: cheap for the external controller,
                    // but too slow for a fuzz run; over the budget for the
                    // internal ones at their default settings.
                    h = 1e12;
                }
                let (mut e, mut t, mut r, mut last) = (true, true, true, f64::NAN);
                // SAFETY: writable out-values.
                let s = unsafe { fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last) };
                if s <= fmi3Status::fmi3Warning {
                    assert!(!e && !t && !r, "fmi3DoStep completed with a flag set");
                    let mut now = f64::NAN;
                    // SAFETY: one-element arrays.
                    let st = unsafe { fmi3GetFloat64(c, &TIME_VR, 1, &mut now, 1) };
                    assert_eq!((st, last), (fmi3Status::fmi3OK, now), "lastSuccessfulTime is not the time reached");
                    assert!((last - (time + h)).abs() <= 1e-6 * (1.0 + last.abs()), "{last} after {time} + {h}");
                    time = last;
                } else if over_budget() {
                    out.over_budget += 1;
                }
                s
            }
            4 if a % 5 == 4 => {
                // A logMessage that frees the instance that is logging, during
                // a refused call (a NaN step), after calling it once more.
                FREE_ON_LOG.store(c as usize, Ordering::SeqCst);
                REENTERED.store(u8::MAX, Ordering::SeqCst);
                let (mut e, mut t, mut r, mut last) = (true, true, true, f64::NAN);
                // SAFETY: writable out-values.
                let s = unsafe { fmi3DoStep(c, time, f64::NAN, 1, &mut e, &mut t, &mut r, &mut last) };
                assert_eq!(s, fmi3Status::fmi3Error, "a NaN step completed");
                if FREE_ON_LOG.swap(0, Ordering::SeqCst) == 0 {
                    // It logged (logging is on unless switched off), so it is gone.
                    assert_eq!(
                        REENTERED.load(Ordering::SeqCst),
                        fmi3Status::fmi3Error as u8,
                        "a call from the callback on the logging instance was not refused"
                    );
                    assert_eq!(fmi3Reset(c), fmi3Status::fmi3Error, "an instance freed in its callback lives on");
                    out.freed_in_callback += 1;
                    c = instantiate();
                    // The new instance plans itself (EE, UCB or PI), so that
                    // later steps meet the planner's work bound too ...
                    let (cv, kind) = (vr(Id::Controller, 0), 2 + i64::from(b % 3));
                    // SAFETY: one value reference, one value.
                    let set = unsafe { fmi3SetInt64(c, &cv, 1, &kind, 1) };
                    assert_eq!(set, fmi3Status::fmi3OK, "controller {kind} refused");
                    if d % 2 == 0 {
                        // ... and takes a step over the bound at its defaults
                        // (10,000 epochs of 3 x 18 x 132 units), refused.
                        assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0), fmi3Status::fmi3OK);
                        assert_eq!(fmi3ExitInitializationMode(c), fmi3Status::fmi3OK);
                        // SAFETY: writable out-values.
                        let s = unsafe { fmi3DoStep(c, 0.0, 1.8e7, 1, &mut e, &mut t, &mut r, &mut last) };
                        assert!(s == fmi3Status::fmi3Error && over_budget(), "a step over the work bound ran");
                        out.over_budget += 1;
                    }
                    time = 0.0;
                    state = std::ptr::null_mut(); // freed with its instance
                }
                s
            }
            4 => match a % 5 {
                0 => fmi3EnterInitializationMode(c, 0, 0.0, 0.0, b % 2, f64::from(d) * 1800.0),
                1 => fmi3ExitInitializationMode(c),
                2 => fmi3Terminate(c),
                _ => {
                    time = 0.0;
                    fmi3Reset(c)
                }
            },
            5 => {
                // SAFETY: a writable handle of this instance.
                let s = unsafe { fmi3GetFMUState(c, &mut state) };
                if s == fmi3Status::fmi3OK && a % 2 == 0 {
                    let s2 = fmi3SetFMUState(c, state);
                    assert_eq!(s2, fmi3Status::fmi3OK, "a state just saved is refused");
                }
                s
            }
            6 => {
                let mut ints = vec![0i64; n];
                // SAFETY: arrays of the stated lengths.
                unsafe { fmi3GetInt64(c, refs.as_ptr(), refs.len(), ints.as_mut_ptr(), n) }
            }
            _ => {
                let mut flags = vec![false; n];
                // SAFETY: arrays of the stated lengths.
                unsafe { fmi3GetBoolean(c, refs.as_ptr(), refs.len(), flags.as_mut_ptr(), n) }
            }
        };
        match status {
            fmi3Status::fmi3OK | fmi3Status::fmi3Warning => {
                if matches!(op % 8, 0 | 1 | 2 | 6 | 7) {
                    assert!(sizes_ok || refs.is_empty() && n == 0, "completed with nValues {n} for {refs:?} ({want})");
                }
                out.completed += 1;
            }
            fmi3Status::fmi3Error => out.refused += 1,
            s => panic!("unexpected status {s:?}"),
        }
    }
    fmi3FreeInstance(c);
    let log = std::mem::take(&mut *CALL_LOG.lock().unwrap_or_else(|p| p.into_inner()));
    assert!(log.iter().all(|m| !m.contains("internal error")), "{log:?}");
    out
}
