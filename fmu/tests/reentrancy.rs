//! An importer that calls back into the FMU from the logging callback the
//! FMU calls, through the C ABI of the built library (both interfaces): a
//! `logMessage` / `logger` that frees the instance that is logging, during a
//! refused step, and one that calls another function of that instance. The
//! standard forbids both; the FMU must survive them: the call on the logging
//! instance is refused without touching it, the free is deferred until the
//! call that logs returns, and nothing is logged after the free. (Run under
//! valgrind, the library before this guard wrote into the freed instance.)

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;
use awe_fmu::variables::TIME_VR;
use common::*;
use std::cell::{Cell, RefCell};

/// What the callback does, and what it saw. `env` of the instance points to it.
struct Probe {
    /// The instance that logs to this probe (set after instantiation).
    instance: Cell<C>,
    /// `fmiXFreeInstance`.
    free: unsafe extern "C" fn(C),
    /// A call on the instance from inside the callback (a getter of `time`);
    /// returns whether it was refused.
    reenter: Box<dyn Fn(C) -> bool>,
    /// Make a new instance from inside the callback, right after the free,
    /// so that it likely takes the freed memory (a write into the freed
    /// instance would then corrupt it); returns its handle.
    renew: Box<dyn Fn() -> C>,
    /// Messages received, in order.
    messages: RefCell<Vec<String>>,
    /// Whether the re-entrant call was refused, once tried.
    refused: Cell<Option<bool>>,
    /// Messages received after the free.
    after_free: Cell<usize>,
    freed: Cell<bool>,
    /// The instance made by `renew`.
    renewed: Cell<C>,
}

impl Probe {
    fn on_message(&self, msg: String) {
        if self.freed.get() {
            self.after_free.set(self.after_free.get() + 1);
        }
        self.messages.borrow_mut().push(msg);
        let c = self.instance.get();
        if c.is_null() || self.freed.get() {
            return;
        }
        self.refused.set(Some((self.reenter)(c)));
        // SAFETY: `c` is this library's instance; freeing it from here is
        // what is under test.
        unsafe { (self.free)(c) };
        self.freed.set(true);
        self.renewed.set((self.renew)());
    }
}

/// The FMI 3.0 callback: `env` is a `Probe`.
unsafe extern "C" fn free_on_log3(env: *mut c_void, _: fmi3Status, _: *const c_char, msg: *const c_char) {
    // SAFETY: the test passes a `Probe` that outlives the instance as `env`,
    // and the FMU passes a valid NUL-terminated message.
    let (probe, msg) = unsafe { (&*(env as *const Probe), CStr::from_ptr(msg)) };
    probe.on_message(msg.to_string_lossy().into_owned());
}

/// The fixed arguments of the FMI 2.0 callback (see `common::logger`).
unsafe extern "C" fn free_on_log2(env: *mut c_void, _: fmi2String, _: fmi2Status, _: fmi2String, msg: fmi2String) {
    // SAFETY: as for `free_on_log3`.
    let (probe, msg) = unsafe { (&*(env as *const Probe), CStr::from_ptr(msg)) };
    probe.on_message(msg.to_string_lossy().into_owned());
}

/// Checks what every scenario shares, after `step` (the refused step) returned `refused`.
fn check(probe: &Probe, refused: bool) {
    assert!(refused, "the step must be refused");
    let messages = probe.messages.borrow();
    assert_eq!(messages.len(), 1, "one message, then nothing after the free: {messages:?}");
    assert!(messages[0].contains("Illegal call sequence"), "{messages:?}");
    assert_eq!(probe.refused.get(), Some(true), "a call on the logging instance from its callback is refused");
    assert!(probe.freed.get());
    assert_eq!(probe.after_free.get(), 0);
    assert!(!probe.renewed.get().is_null(), "an instance made inside the callback");
}

#[test]
fn fmi3_log_message_that_frees_the_logging_instance_during_a_refused_step() {
    let fmu = Box::leak(Box::new(Fmu::load()));
    let get: Get3<f64> = sym!(fmu, fmi3GetFloat64: Get3<f64>);
    let token = CString::new(awe_fmu::xml3::instantiation_token()).unwrap();
    let fmu_ref: &'static Fmu = fmu;
    let token2 = token.clone();
    let probe = Box::new(Probe {
        instance: Cell::new(null_mut()),
        free: sym!(fmu, fmi3FreeInstance: unsafe extern "C" fn(C)),
        reenter: Box::new(move |c| {
            let mut t = 0.0;
            // SAFETY: one value reference, one value.
            let s = unsafe { get(c, &TIME_VR, 1, &mut t, 1) };
            s == fmi3Error
        }),
        renew: Box::new(move || {
            fmu_ref.instantiate3_with(c"renewed", &token2, false, &[], 0x3e3e, Some(logger3), true)
        }),
        messages: RefCell::new(Vec::new()),
        refused: Cell::new(None),
        after_free: Cell::new(0),
        freed: Cell::new(false),
        renewed: Cell::new(null_mut()),
    });
    let env = &*probe as *const Probe as usize;
    let c = fmu.instantiate3_with(c"frees", &token, false, &[], env, Some(free_on_log3), true);
    assert!(!c.is_null());
    probe.instance.set(c);
    // fmi3DoStep in Instantiated: refused, logged, and (before the guard)
    // the instance was Terminated after the callback had freed it.
    let (status, _, _) = fmu.do_step3(c, 0.0, 1800.0);
    check(&probe, status == fmi3Error);
    // The freed handle is refused without a message; a second free is ignored.
    assert_eq!(fmu.unit3(c, "fmi3Terminate"), fmi3Error);
    // SAFETY: a freed handle, which the FMU must ignore.
    unsafe { (probe.free)(c) };
    assert_eq!(probe.messages.borrow().len(), 1);
    // The instance made inside the callback is intact: it is in
    // Instantiated and goes through a season's first step.
    let r = probe.renewed.get();
    fmu.init3(r, None);
    assert_eq!(fmu.do_step3(r, 0.0, 1800.0).0, fmi3OK);
    // SAFETY: a live instance, freed once.
    unsafe { (probe.free)(r) };
    assert!(take_log3(0x3e3e).iter().all(|(s, _)| *s != fmi3Error));
}

#[test]
fn fmi2_logger_that_frees_the_logging_instance_during_a_refused_step() {
    let fmu = Box::leak(Box::new(Fmu::load()));
    type Get2 = unsafe extern "C" fn(C, Vr, usize, *mut f64) -> fmi2Status;
    let get: Get2 = sym!(fmu, fmi2GetReal: Get2);
    let fmu_ref: &'static Fmu = fmu;
    let renew_cb = Box::leak(Box::new(callbacks(0x2e2e)));
    let probe = Box::new(Probe {
        instance: Cell::new(null_mut()),
        free: sym!(fmu, fmi2FreeInstance: unsafe extern "C" fn(C)),
        reenter: Box::new(move |c| {
            let mut x = 0.0;
            let r = vr(Id::Altitude, 0);
            // SAFETY: one value reference, one value.
            let s = unsafe { get(c, &r, 1, &mut x) };
            s == fmi2Error
        }),
        renew: Box::new(move || fmu_ref.instantiate(renew_cb)),
        messages: RefCell::new(Vec::new()),
        refused: Cell::new(None),
        after_free: Cell::new(0),
        freed: Cell::new(false),
        renewed: Cell::new(null_mut()),
    });
    type Fixed = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
    let cb = fmi2CallbackFunctions {
        // SAFETY: the FMU passes the five fixed arguments only (see `common::logger`).
        logger: Some(unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(free_on_log2) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*probe as *const Probe as *mut c_void,
    };
    let guid = CString::new(awe_fmu::xml::guid()).unwrap();
    let c = fmu.instantiate_with(c"frees", 1, &guid, &cb);
    assert!(!c.is_null());
    probe.instance.set(c);
    let step = sym!(fmu, fmi2DoStep: unsafe extern "C" fn(C, f64, f64, c_int) -> fmi2Status);
    // SAFETY: plain values; in Instantiated the step is refused and logged.
    let status = unsafe { step(c, 0.0, 1800.0, 1) };
    check(&probe, status == fmi2Error);
    assert_eq!(fmu.unit(c, "fmi2Terminate"), fmi2Error);
    // SAFETY: a freed handle, which the FMU must ignore.
    unsafe { (probe.free)(c) };
    assert_eq!(probe.messages.borrow().len(), 1);
    let r = probe.renewed.get();
    fmu.init(r, None);
    // SAFETY: plain values.
    assert_eq!(unsafe { step(r, 0.0, 1800.0, 1) }, fmi2OK);
    // SAFETY: a live instance, freed once.
    unsafe { (probe.free)(r) };
    assert!(take_log(0x2e2e).iter().all(|(s, _)| *s != fmi2Error));
}
