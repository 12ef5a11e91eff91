//! The one guard every instance function of both interfaces runs through,
//! over the registry of live instances.
//!
//! A handle is dereferenced only when the registry holds it. The registry
//! also marks the instance whose call is in progress, which makes the guard
//! safe against an importer that calls back into the FMU from a callback the
//! FMU makes (the standard forbids it, but an FMU must not corrupt its host):
//!
//! - a call on an instance whose call is in progress (from its `logger` /
//!   `logMessage`, or from another thread) is refused with `fmiXError`
//!   without touching the instance;
//! - `fmiXFreeInstance` of such an instance is deferred: the instance is
//!   unregistered at once (every later call is refused), sends no further
//!   message, and is freed when the call in progress returns.

use super::instance::Instance;
use super::log::Level;
use crate::identity::LOG_STATUS_ERROR;
use crate::machine::Function;
use std::collections::BTreeMap;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// A status type of the C ABI (`fmi2Status`, `fmi3Status`).
pub(crate) trait FmiStatus: Copy {
    /// `fmiXError`.
    const ERROR: Self;
    /// Whether the call completed (OK or Warning), so that its transition applies.
    fn completed(self) -> bool;
}

/// What the registry knows of a live instance.
struct Entry {
    /// Created through the FMI 3.0 interface.
    fmi3: bool,
    /// One of its calls is in progress.
    busy: bool,
    /// Freed by the importer during that call: free it when the call returns.
    freed: bool,
    /// The instance's own view of `freed`, so that it stops logging.
    released: Arc<AtomicBool>,
}

/// The live instances by address: a pointer not in here is refused without
/// being dereferenced.
static LIVE: Mutex<BTreeMap<usize, Entry>> = Mutex::new(BTreeMap::new());

fn live() -> MutexGuard<'static, BTreeMap<usize, Entry>> {
    // Every update under the lock is a single field or map operation, so a
    // poisoned lock cannot hold an inconsistent registry and stays usable.
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Registers `inst` as live and returns its handle.
pub(crate) fn register(inst: Instance) -> *mut c_void {
    let entry = Entry { fmi3: inst.is_fmi3(), busy: false, freed: false, released: inst.released.clone() };
    let p = Box::into_raw(Box::new(inst));
    live().insert(p as usize, entry);
    p as *mut c_void
}

/// Drops an instance that has left the registry.
///
/// # Safety
/// `c` came from [`register`], is no longer registered, and no reference to
/// it exists.
unsafe fn destroy(c: *mut c_void) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: from Box::into_raw in `register`; unregistered, so no other
        // call can reach it (contract of this function).
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}

/// Frees the instance `c` and the FMU states it still owns, when `c` is a
/// live instance of the interface `fmi3` (`fmi2FreeInstance`,
/// `fmi3FreeInstance`: legal in every state, so not through [`call`]);
/// deferred to the end of the call in progress when there is one.
pub(crate) fn free_instance(c: *mut c_void, fmi3: bool) {
    let mut live = live();
    let key = c as usize;
    match live.get_mut(&key) {
        Some(e) if e.fmi3 == fmi3 && !e.freed => {
            if e.busy {
                e.freed = true;
                e.released.store(true, Ordering::Release);
                return;
            }
        }
        _ => return,
    }
    live.remove(&key);
    drop(live);
    // SAFETY: registered until just now and not busy, so no reference exists.
    unsafe { destroy(c) };
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The one helper behind every instance function of both interfaces:
/// pointer check (a live instance, not in a call already), interface check,
/// state check, panic barrier, error logging, state transition, and the
/// deferred free. The body gets the instance and the function's row of the
/// table.
pub(crate) fn call<S: FmiStatus>(
    c: *mut c_void,
    func: &'static Function,
    body: impl FnOnce(&mut Instance, &'static Function) -> Result<S, String>,
) -> S {
    let key = c as usize;
    match live().get_mut(&key) {
        Some(e) if !e.busy && !e.freed => e.busy = true,
        _ => return S::ERROR,
    }
    // SAFETY: `c` is registered, so it came from `register` and points to a
    // live `Instance`; it is marked busy, so no other call creates a
    // reference to it until this one clears the mark, and a free meanwhile
    // is deferred.
    let inst = unsafe { &mut *(c as *mut Instance) };
    let status = run(inst, func, body);
    let free_now = {
        let mut live = live();
        let freed = live.get_mut(&key).is_some_and(|e| {
            e.busy = false;
            e.freed
        });
        if freed {
            live.remove(&key);
        }
        freed
    };
    if free_now {
        // SAFETY: just unregistered; `inst` is not used after this point.
        unsafe { destroy(c) };
    }
    status
}

/// [`call`] on an instance it has reserved.
fn run<S: FmiStatus>(
    inst: &mut Instance,
    func: &'static Function,
    body: impl FnOnce(&mut Instance, &'static Function) -> Result<S, String>,
) -> S {
    if inst.is_fmi3() != func.fmi3 {
        let made_by = if inst.is_fmi3() { "fmi3InstantiateCoSimulation" } else { "fmi2Instantiate" };
        // Sent as is: the message names a function of the other interface.
        inst.send(Level::Error, LOG_STATUS_ERROR, &format!("{}: the instance was created by {made_by}", func.name));
        return S::ERROR;
    }
    if let Err(msg) = func.check(inst.state) {
        inst.fail(&msg);
        return S::ERROR;
    }
    let failed = |inst: &mut Instance, msg: String| {
        if func.keeps_state_on_error {
            inst.log(Level::Error, LOG_STATUS_ERROR, &msg);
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
