//! One FMU instance, whichever interface created it: the model, its machine
//! state, the logging settings and the FMU states it has handed out, with
//! the bodies the two interfaces share (debug logging, the step, the FMU
//! states). Knows nothing of the registry or the guard above it.

use super::log::{Level, Sink};
use super::{non_null, slice, slice_mut};
use crate::identity::{LOG_CATEGORIES, LOG_STATUS_ERROR, LOG_STATUS_WARNING};
use crate::machine::{Function, State};
use crate::model::Model;
use std::collections::HashSet;
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// One FMU instance behind an `fmi2Component` or an `fmi3Instance`.
pub(crate) struct Instance {
    sink: Box<dyn Sink>,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
    /// Set when the importer has freed the instance while one of its calls
    /// was in progress (from a callback): the call finishes, but sends
    /// nothing more to an importer that considers the instance gone.
    pub(crate) released: Arc<AtomicBool>,
    pub(crate) state: State,
    pub(crate) model: Model,
    /// FMU states handed out by this instance and not yet freed.
    fmu_states: HashSet<usize>,
    /// The texts of the last String getter call: the pointers it returned
    /// point into them, valid until the next call (FMI 2.0 section 2.1.7).
    texts: Vec<CString>,
}

/// A saved FMU state: the model's bytes ([`Model::save`]), which carry the
/// machine state too; the serialized form is the same bytes.
struct Snapshot {
    bytes: Vec<u8>,
}

impl Instance {
    /// A new instance in state Instantiated that logs through `sink`, with
    /// the FMU's resources folder `resources` (where a bare `power_table`
    /// file name is looked for).
    pub(crate) fn new(sink: Box<dyn Sink>, logging_on: bool, resources: Option<std::path::PathBuf>) -> Instance {
        let mut model = Model::new();
        model.set_resources(resources);
        Instance {
            sink,
            logging_on,
            categories: [true; LOG_CATEGORIES.len()],
            released: Arc::new(AtomicBool::new(false)),
            state: State::Instantiated,
            model,
            fmu_states: HashSet::new(),
            texts: Vec::new(),
        }
    }

    /// Whether the instance was created through the FMI 3.0 interface.
    pub(crate) fn is_fmi3(&self) -> bool {
        self.sink.fmi3()
    }

    /// Sends `msg` as it is, whatever the logging settings (unless the
    /// instance has been released).
    pub(crate) fn send(&self, level: Level, cat: usize, msg: &str) {
        if !self.released.load(Ordering::Acquire) {
            self.sink.send(level, LOG_CATEGORIES[cat].0, msg);
        }
    }

    /// Logs `msg` in category `cat`: always for warnings and errors
    /// ([`Level::always_logged`]), otherwise while debug logging is on for
    /// the category; the message gets the interface's function names.
    pub(crate) fn log(&self, level: Level, cat: usize, msg: &str) {
        if level.always_logged() || (self.logging_on && self.categories[cat]) {
            self.send(level, cat, &self.sink.localize(msg));
        }
    }

    /// Logs `msg` as an error and terminates the instance.
    pub(crate) fn fail(&mut self, msg: &str) {
        self.log(Level::Error, LOG_STATUS_ERROR, msg);
        self.state = State::Terminated;
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        for s in &self.fmu_states {
            // SAFETY: every registered state came from Box::into_raw of a
            // Snapshot and has not been freed (freeing unregisters it).
            drop(unsafe { Box::from_raw(*s as *mut Snapshot) });
        }
    }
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

/// Shared body of the String getters: the texts of `vrs` into `out`, as
/// pointers that stay valid until the next call on the instance.
pub(crate) fn get_strings(i: &mut Instance, vrs: &[u32], out: &mut [*const c_char]) -> Result<(), String> {
    let mut texts = Vec::with_capacity(vrs.len());
    for &r in vrs {
        let text = i.model.get_string(r).map_err(|e| e.0)?;
        // The model refuses NUL in its texts, so this cannot fail.
        texts.push(CString::new(text).map_err(|_| format!("value reference {r}: the text holds a NUL"))?);
    }
    i.texts = texts;
    for (o, t) in out.iter_mut().zip(&i.texts) {
        *o = t.as_ptr();
    }
    Ok(())
}

/// Shared body of the String setters: each of `values` (NUL-terminated
/// UTF-8) into the variable of the same index in `vrs`.
///
/// # Safety
/// Every pointer of `values` must be NULL or NUL-terminated.
pub(crate) unsafe fn set_strings(i: &mut Instance, vrs: &[u32], values: &[*const c_char]) -> Result<(), String> {
    for (&r, &p) in vrs.iter().zip(values) {
        non_null(p, "value[i]")?;
        // SAFETY: non-null, NUL-terminated by contract.
        let text = unsafe { CStr::from_ptr(p) };
        let text = text.to_str().map_err(|_| format!("value reference {r}: the text is not UTF-8"))?;
        i.model.set_string(r, text).map_err(|e| e.0)?;
    }
    Ok(())
}

/// Shared body of `fmiXDoStep`: one communication step; logs the step's
/// warnings and returns whether there were any.
pub(crate) fn do_step(i: &mut Instance, f: &Function, t: f64, h: f64) -> Result<bool, String> {
    let report = i.model.do_step(t, h).map_err(|e| e.0)?;
    for w in &report.warnings {
        i.log(Level::Warning, LOG_STATUS_WARNING, &format!("{}: {w}", f.name));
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
