//! Shared by the integration tests: loads the built shared library with
//! `libloading`, as an importer does, and gives typed access to its
//! functions plus a logger that records every message per environment.

#![allow(dead_code, unused_imports, unused_macros)] // each test crate uses a part

pub use awe_fmu::ffi::fmi2::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component, fmi2ComponentEnvironment, fmi2FMUstate, fmi2Status,
    fmi2String,
};
pub use awe_fmu::variables::{vr, Id, GATES};
pub use fmi2Status::{fmi2Discard, fmi2Error, fmi2OK, fmi2Warning};
use libloading::Library;
pub use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
pub use std::ptr::{null, null_mut};
use std::sync::Mutex;
/// Messages received by [`logger`], tagged with the environment pointer so
/// that tests running in parallel read only their own.
static LOG: Mutex<Vec<(usize, fmi2Status, String)>> = Mutex::new(Vec::new());

/// Receives the five fixed arguments; Rust cannot define C-variadic
/// functions, and the FMU passes no variadic ones (it escapes `%` instead).
pub unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _: fmi2String,
    status: fmi2Status,
    _: fmi2String,
    msg: fmi2String,
) {
    // SAFETY: the FMU passes a valid NUL-terminated message.
    let text = unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    LOG.lock().unwrap().push((env as usize, status, text));
}

pub fn callbacks(env: usize) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
    fmi2CallbackFunctions {
        // SAFETY: same fixed arguments; see `logger`.
        logger: Some(unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(logger) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *mut c_void,
    }
}

/// Every message logged for environment `env` since the last call.
pub fn take_log(env: usize) -> Vec<(fmi2Status, String)> {
    let mut log = LOG.lock().unwrap();
    let (mine, rest): (Vec<_>, Vec<_>) = log.drain(..).partition(|(e, _, _)| *e == env);
    *log = rest;
    mine.into_iter().map(|(_, s, m)| (s, m)).collect()
}

/// The cdylib next to this test binary (cargo builds it with the rlib), or
/// built on demand.
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    for dir in [deps.to_path_buf(), deps.parent().unwrap().to_path_buf()] {
        let p = dir.join("libawe_fmu.so");
        if p.exists() {
            return p;
        }
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = std::process::Command::new(cargo).args(["build", "-p", "awe-fmu", "--lib"]).status().unwrap();
    assert!(status.success());
    let p = deps.parent().unwrap().join("libawe_fmu.so");
    assert!(p.exists(), "{} not found", p.display());
    p
}

/// The loaded library and typed access to its functions.
pub struct Fmu {
    pub lib: Library,
}

macro_rules! sym {
    ($fmu:expr, $name:ident : $ty:ty) => {{
        // SAFETY: the symbol has the FMI 2.0 signature `$ty`.
        let f: libloading::Symbol<$ty> = unsafe { $fmu.lib.get(concat!(stringify!($name), "\0").as_bytes()) }
            .unwrap_or_else(|e| panic!("{}: {e}", stringify!($name)));
        *f
    }};
}

/// Calls into the loaded library. Every call passes NULL or pointers to
/// live arrays and out-values of the stated lengths, which is what each FMI
/// function requires; the FMU checks the rest (that is under test).
macro_rules! ffi {
    ($e:expr) => {{
        // SAFETY: see the macro's documentation.
        unsafe { $e }
    }};
}

pub type C = fmi2Component;
pub type Vr = *const u32;

impl Fmu {
    pub fn load() -> Fmu {
        // SAFETY: loading our own library, whose initializers are Rust statics only.
        let lib = unsafe { Library::new(library_path()) }.unwrap();
        Fmu { lib }
    }

    pub fn instantiate_with(&self, name: &CStr, ty: c_int, guid: &CStr, cb: *const fmi2CallbackFunctions) -> C {
        let f = sym!(self, fmi2Instantiate: unsafe extern "C" fn(fmi2String, c_int, fmi2String, fmi2String, *const fmi2CallbackFunctions, c_int, c_int) -> C);
        // SAFETY: valid strings; `cb` is null or valid for the instance's lifetime.
        unsafe { f(name.as_ptr(), ty, guid.as_ptr(), null(), cb, 0, 0) }
    }

    pub fn instantiate(&self, cb: &fmi2CallbackFunctions) -> C {
        let guid = CString::new(awe_fmu::xml::guid()).unwrap();
        let c = self.instantiate_with(c"test", 1, &guid, cb);
        assert!(!c.is_null());
        c
    }

    pub fn setup(&self, c: C, start: f64, stop: Option<f64>) -> fmi2Status {
        let f = sym!(self, fmi2SetupExperiment: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> fmi2Status);
        // SAFETY: plain values.
        unsafe { f(c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) }
    }

    pub fn unit(&self, c: C, name: &str) -> fmi2Status {
        // SAFETY: every one of these takes the component only.
        let f: libloading::Symbol<unsafe extern "C" fn(C) -> fmi2Status> =
            unsafe { self.lib.get(format!("{name}\0").as_bytes()) }.unwrap();
        // SAFETY: as above.
        unsafe { f(c) }
    }

    pub fn init(&self, c: C, stop: Option<f64>) {
        assert_eq!(self.setup(c, 0.0, stop), fmi2OK);
        assert_eq!(self.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
        assert_eq!(self.unit(c, "fmi2ExitInitializationMode"), fmi2OK);
    }

    pub fn set_reals(&self, c: C, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        let f = sym!(self, fmi2SetReal: unsafe extern "C" fn(C, Vr, usize, *const f64) -> fmi2Status);
        // SAFETY: arrays of the stated length.
        unsafe { f(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }

    pub fn get_real(&self, c: C, r: u32) -> f64 {
        let f = sym!(self, fmi2GetReal: unsafe extern "C" fn(C, Vr, usize, *mut f64) -> fmi2Status);
        let mut v = f64::NAN;
        // SAFETY: one-element arrays.
        assert_eq!(unsafe { f(c, &r, 1, &mut v) }, fmi2OK);
        v
    }

    pub fn set_int(&self, c: C, r: u32, v: i32) -> fmi2Status {
        let f = sym!(self, fmi2SetInteger: unsafe extern "C" fn(C, Vr, usize, *const i32) -> fmi2Status);
        // SAFETY: one-element arrays.
        unsafe { f(c, &r, 1, &v) }
    }

    pub fn set_bools(&self, c: C, vrs: &[u32], vals: &[c_int]) -> fmi2Status {
        let f = sym!(self, fmi2SetBoolean: unsafe extern "C" fn(C, Vr, usize, *const c_int) -> fmi2Status);
        // SAFETY: arrays of the stated length.
        unsafe { f(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }

    pub fn set_string(&self, c: C, r: u32, v: &str) -> fmi2Status {
        let f = sym!(self, fmi2SetString: unsafe extern "C" fn(C, Vr, usize, *const *const c_char) -> fmi2Status);
        let v = std::ffi::CString::new(v).unwrap();
        // SAFETY: one-element arrays, a NUL-terminated string.
        unsafe { f(c, &r, 1, &v.as_ptr()) }
    }

    pub fn do_step(&self, c: C, t: f64, h: f64) -> fmi2Status {
        let f = sym!(self, fmi2DoStep: unsafe extern "C" fn(C, f64, f64, c_int) -> fmi2Status);
        // SAFETY: plain values.
        unsafe { f(c, t, h, 1) }
    }

    pub fn free(&self, c: C) {
        let f = sym!(self, fmi2FreeInstance: unsafe extern "C" fn(C));
        // SAFETY: `c` is a live instance (or anything: the FMU checks).
        unsafe { f(c) }
    }

    /// Sets the winds of interval `k` and a setpoint, then steps one interval in 60 s steps.
    pub fn interval(&self, c: C, k: usize) -> (f64, f64, f64) {
        let vrs: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
        let w: Vec<f64> = (0..GATES).map(|i| 5.0 + 0.2 * i as f64 + ((k * 5 + i) % 9) as f64 * 0.7).collect();
        assert_eq!(self.set_reals(c, &vrs, &w), fmi2OK);
        assert_eq!(self.set_reals(c, &[vr(Id::Setpoint, 0)], &[150.0 + 50.0 * ((k * 3) % 7) as f64]), fmi2OK);
        for j in 0..30 {
            let t = (k * 30 + j) as f64 * 60.0;
            assert_eq!(self.do_step(c, t, 60.0), fmi2OK);
        }
        (
            self.get_real(c, vr(Id::Altitude, 0)),
            self.get_real(c, vr(Id::NetPower, 0)),
            self.get_real(c, vr(Id::Energy, 0)),
        )
    }
}

impl Fmu {
    /// Every Real value (all value references), or the status that refused it.
    pub fn reals(&self, c: C) -> Result<Vec<f64>, fmi2Status> {
        let f = sym!(self, fmi2GetReal: unsafe extern "C" fn(C, Vr, usize, *mut f64) -> fmi2Status);
        let vrs: Vec<u32> = (0..awe_fmu::variables::N_REAL as u32).collect();
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the stated length.
        match unsafe { f(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) } {
            fmi2OK => Ok(v),
            s => Err(s),
        }
    }

    /// Every Integer and Boolean value, or the status that refused them.
    pub fn ints_and_bools(&self, c: C) -> Result<(Vec<i32>, Vec<c_int>), fmi2Status> {
        use awe_fmu::variables::{BOOL_BASE, INT_BASE, N_BOOL, N_INT};
        let gi = sym!(self, fmi2GetInteger: unsafe extern "C" fn(C, Vr, usize, *mut i32) -> fmi2Status);
        let gb = sym!(self, fmi2GetBoolean: unsafe extern "C" fn(C, Vr, usize, *mut c_int) -> fmi2Status);
        let ivr: Vec<u32> = (0..N_INT as u32).map(|i| INT_BASE + i).collect();
        let bvr: Vec<u32> = (0..N_BOOL as u32).map(|i| BOOL_BASE + i).collect();
        let mut iv = vec![0; ivr.len()];
        let mut bv = vec![0; bvr.len()];
        // SAFETY: arrays of the stated length.
        let s1 = unsafe { gi(c, ivr.as_ptr(), ivr.len(), iv.as_mut_ptr()) };
        // SAFETY: arrays of the stated length.
        let s2 = unsafe { gb(c, bvr.as_ptr(), bvr.len(), bv.as_mut_ptr()) };
        match (s1, s2) {
            (fmi2OK, fmi2OK) => Ok((iv, bv)),
            (fmi2OK, s) | (s, _) => Err(s),
        }
    }

    /// `fmi2LastSuccessfulTime`, when the state allows asking.
    pub fn time(&self, c: C) -> Option<f64> {
        let f = sym!(self, fmi2GetRealStatus: unsafe extern "C" fn(C, c_int, *mut f64) -> fmi2Status);
        let mut t = f64::NAN;
        // SAFETY: a writable out-value.
        (unsafe { f(c, 2, &mut t) } == fmi2OK).then_some(t)
    }

    /// The serialized bytes of the instance's current state.
    pub fn state_bytes(&self, c: C) -> Vec<u8> {
        let get = sym!(self, fmi2GetFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
        let size_fn =
            sym!(self, fmi2SerializedFMUstateSize: unsafe extern "C" fn(C, fmi2FMUstate, *mut usize) -> fmi2Status);
        let ser =
            sym!(self, fmi2SerializeFMUstate: unsafe extern "C" fn(C, fmi2FMUstate, *mut c_char, usize) -> fmi2Status);
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: a writable handle.
        assert_eq!(unsafe { get(c, &mut s) }, fmi2OK);
        let mut n = 0usize;
        // SAFETY: a state of this instance and a writable size.
        assert_eq!(unsafe { size_fn(c, s, &mut n) }, fmi2OK);
        let mut b = vec![0 as c_char; n];
        // SAFETY: a buffer of the stated size.
        assert_eq!(unsafe { ser(c, s, b.as_mut_ptr(), n) }, fmi2OK);
        self.free_state(c, s);
        b.into_iter().map(|x| x as u8).collect()
    }

    /// `fmi2DeSerializeFMUstate` into a new handle.
    pub fn deserialize(&self, c: C, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let de = sym!(self, fmi2DeSerializeFMUstate: unsafe extern "C" fn(C, *const c_char, usize, *mut fmi2FMUstate) -> fmi2Status);
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: a buffer of the stated size and a writable handle.
        let st = unsafe { de(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s) };
        (st, s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, c: C, s: fmi2FMUstate) -> fmi2Status {
        let f = sym!(self, fmi2SetFMUstate: unsafe extern "C" fn(C, fmi2FMUstate) -> fmi2Status);
        // SAFETY: plain handles; the FMU checks them.
        unsafe { f(c, s) }
    }

    /// `fmi2FreeFMUstate` (a NULL handle is fine).
    pub fn free_state(&self, c: C, mut s: fmi2FMUstate) {
        let f = sym!(self, fmi2FreeFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
        // SAFETY: a writable handle.
        assert_eq!(unsafe { f(c, &mut s) }, fmi2OK);
    }

    /// Deserializes and sets `bytes`: the statuses of both calls.
    pub fn restore(&self, c: C, bytes: &[u8]) -> (fmi2Status, Option<fmi2Status>) {
        let (st, s) = self.deserialize(c, bytes);
        if st != fmi2OK {
            assert!(s.is_null(), "a refused state handed out a handle");
            return (st, None);
        }
        let set = self.set_state(c, s);
        self.free_state(c, s);
        (st, Some(set))
    }
}

// ---------------------------------------------------------------------
// FMI 3.0: the same library through its fmi3* functions.
// ---------------------------------------------------------------------

pub use awe_fmu::ffi::fmi3::{fmi3LogMessageCallback, fmi3Status};
pub use fmi3Status::{fmi3Error, fmi3OK, fmi3Warning};

/// Messages received by [`logger3`], tagged with the environment pointer.
static LOG3: Mutex<Vec<(usize, fmi3Status, String)>> = Mutex::new(Vec::new());

/// The FMI 3.0 `logMessage` callback of the tests.
pub unsafe extern "C" fn logger3(env: *mut c_void, status: fmi3Status, _: *const c_char, msg: *const c_char) {
    // SAFETY: the FMU passes a valid NUL-terminated message.
    let text = unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    LOG3.lock().unwrap().push((env as usize, status, text));
}

/// Every FMI 3.0 message logged for environment `env` since the last call.
pub fn take_log3(env: usize) -> Vec<(fmi3Status, String)> {
    let mut log = LOG3.lock().unwrap();
    let (mine, rest): (Vec<_>, Vec<_>) = log.drain(..).partition(|(e, _, _)| *e == env);
    *log = rest;
    mine.into_iter().map(|(_, s, m)| (s, m)).collect()
}

/// Types of the FMI 3.0 accessors of the tests.
pub type Get3<T> = unsafe extern "C" fn(C, Vr, usize, *mut T, usize) -> fmi3Status;
pub type Set3<T> = unsafe extern "C" fn(C, Vr, usize, *const T, usize) -> fmi3Status;
type Instantiate3 = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    u8,
    u8,
    u8,
    u8,
    *const u32,
    usize,
    *mut c_void,
    Option<fmi3LogMessageCallback>,
    Option<unsafe extern "C" fn()>,
) -> C;
type DoStep3 = unsafe extern "C" fn(C, f64, f64, u8, *mut bool, *mut bool, *mut bool, *mut f64) -> fmi3Status;

impl Fmu {
    /// `fmi3InstantiateCoSimulation` with every argument given.
    #[allow(clippy::too_many_arguments)]
    pub fn instantiate3_with(
        &self,
        name: &CStr,
        token: &CStr,
        event_mode: bool,
        required: &[u32],
        env: usize,
        log: Option<fmi3LogMessageCallback>,
        logging_on: bool,
    ) -> C {
        let f = sym!(self, fmi3InstantiateCoSimulation: Instantiate3);
        // SAFETY: valid strings and arrays; the callback lives as long as the library.
        unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                0,
                logging_on as u8,
                event_mode as u8,
                0,
                required.as_ptr(),
                required.len(),
                env as *mut c_void,
                log,
                None,
            )
        }
    }

    /// A new FMI 3.0 instance logging to [`logger3`] under `env`.
    pub fn instantiate3(&self, env: usize) -> C {
        let token = CString::new(awe_fmu::xml3::instantiation_token()).unwrap();
        let c = self.instantiate3_with(c"test3", &token, false, &[], env, Some(logger3), true);
        assert!(!c.is_null());
        c
    }

    /// A function of the FMI 3.0 ABI taking the instance only.
    pub fn unit3(&self, c: C, name: &str) -> fmi3Status {
        // SAFETY: every one of these takes the instance only.
        let f: libloading::Symbol<unsafe extern "C" fn(C) -> fmi3Status> =
            unsafe { self.lib.get(format!("{name}\0").as_bytes()) }.unwrap();
        // SAFETY: as above.
        unsafe { f(c) }
    }

    /// `fmi3EnterInitializationMode` (start 0) and `fmi3ExitInitializationMode`.
    pub fn init3(&self, c: C, stop: Option<f64>) {
        let f = sym!(self, fmi3EnterInitializationMode: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> fmi3Status);
        // SAFETY: plain values.
        assert_eq!(unsafe { f(c, 0, 0.0, 0.0, stop.is_some() as u8, stop.unwrap_or(0.0)) }, fmi3OK);
        assert_eq!(self.unit3(c, "fmi3ExitInitializationMode"), fmi3OK);
    }

    /// `fmi3SetFloat64` with `nValues = vals.len()`.
    pub fn set_f64(&self, c: C, vrs: &[u32], vals: &[f64]) -> fmi3Status {
        let f = sym!(self, fmi3SetFloat64: Set3<f64>);
        // SAFETY: arrays of the stated lengths.
        unsafe { f(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }

    /// `fmi3GetFloat64` of `n` values.
    pub fn get_f64(&self, c: C, vrs: &[u32], n: usize) -> (fmi3Status, Vec<f64>) {
        let f = sym!(self, fmi3GetFloat64: Get3<f64>);
        let mut v = vec![f64::NAN; n];
        // SAFETY: arrays of the stated lengths.
        let s = unsafe { f(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n) };
        (s, v)
    }

    /// `fmi3SetInt64` of one value (the enumerations).
    pub fn set_enum(&self, c: C, r: u32, v: i64) -> fmi3Status {
        let f = sym!(self, fmi3SetInt64: Set3<i64>);
        // SAFETY: one-element arrays.
        unsafe { f(c, &r, 1, &v, 1) }
    }

    /// `fmi3DoStep`: the status, `[eventHandlingNeeded, terminateSimulation,
    /// earlyReturn]` and `lastSuccessfulTime`.
    pub fn do_step3(&self, c: C, t: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
        let f = sym!(self, fmi3DoStep: DoStep3);
        let (mut a, mut b, mut e, mut last) = (true, true, true, f64::NAN);
        // SAFETY: writable out-values.
        let s = unsafe { f(c, t, h, 1, &mut a, &mut b, &mut e, &mut last) };
        (s, [a, b, e], last)
    }

    /// `fmi3FreeInstance`.
    pub fn free3(&self, c: C) {
        let f = sym!(self, fmi3FreeInstance: unsafe extern "C" fn(C));
        // SAFETY: any pointer: the FMU checks.
        unsafe { f(c) }
    }

    /// Every Float64 value of the FMI 3 view but `time`, in
    /// model-description order: the FMI 2 Reals in value-reference order.
    pub fn reals3(&self, c: C) -> Result<Vec<f64>, fmi3Status> {
        use awe_fmu::variables::{vars3, Fmi3Type, N_REAL};
        let vrs: Vec<u32> = vars3().filter(|v| v.ty() == Fmi3Type::Float64).map(|v| v.vr).collect();
        match self.get_f64(c, &vrs, N_REAL) {
            (fmi3OK, v) => Ok(v),
            (s, _) => Err(s),
        }
    }

    /// The serialized bytes of the FMI 3 instance's current state.
    pub fn state_bytes3(&self, c: C) -> Vec<u8> {
        let get = sym!(self, fmi3GetFMUState: unsafe extern "C" fn(C, *mut *mut c_void) -> fmi3Status);
        let size_fn =
            sym!(self, fmi3SerializedFMUStateSize: unsafe extern "C" fn(C, *mut c_void, *mut usize) -> fmi3Status);
        let ser = sym!(self, fmi3SerializeFMUState: unsafe extern "C" fn(C, *mut c_void, *mut u8, usize) -> fmi3Status);
        let free = sym!(self, fmi3FreeFMUState: unsafe extern "C" fn(C, *mut *mut c_void) -> fmi3Status);
        let mut s: *mut c_void = null_mut();
        // SAFETY: a writable handle.
        assert_eq!(unsafe { get(c, &mut s) }, fmi3OK);
        let mut n = 0usize;
        // SAFETY: a state of this instance and a writable size.
        assert_eq!(unsafe { size_fn(c, s, &mut n) }, fmi3OK);
        let mut b = vec![0u8; n];
        // SAFETY: a buffer of the stated size.
        assert_eq!(unsafe { ser(c, s, b.as_mut_ptr(), n) }, fmi3OK);
        // SAFETY: a writable handle of this instance.
        assert_eq!(unsafe { free(c, &mut s) }, fmi3OK);
        assert!(s.is_null());
        b
    }

    /// `fmi3DeserializeFMUState` + `fmi3SetFMUState` + `fmi3FreeFMUState`:
    /// the statuses of the first two.
    pub fn restore3(&self, c: C, bytes: &[u8]) -> (fmi3Status, Option<fmi3Status>) {
        let de = sym!(self, fmi3DeserializeFMUState: unsafe extern "C" fn(C, *const u8, usize, *mut *mut c_void) -> fmi3Status);
        let set = sym!(self, fmi3SetFMUState: unsafe extern "C" fn(C, *mut c_void) -> fmi3Status);
        let free = sym!(self, fmi3FreeFMUState: unsafe extern "C" fn(C, *mut *mut c_void) -> fmi3Status);
        let mut s: *mut c_void = null_mut();
        // SAFETY: a buffer of the stated size and a writable handle.
        let st = unsafe { de(c, bytes.as_ptr(), bytes.len(), &mut s) };
        if st != fmi3OK {
            assert!(s.is_null(), "a refused state handed out a handle");
            return (st, None);
        }
        // SAFETY: a handle of this instance.
        let st2 = unsafe { set(c, s) };
        // SAFETY: a writable handle of this instance.
        assert_eq!(unsafe { free(c, &mut s) }, fmi3OK);
        (st, Some(st2))
    }

    /// The FMI 3 twin of [`Fmu::interval`]: the winds of interval `k` and a
    /// setpoint (the whole wind array in one call), then one interval in 60 s steps.
    pub fn interval3(&self, c: C, k: usize) -> (f64, f64, f64) {
        let w: Vec<f64> = (0..GATES).map(|i| 5.0 + 0.2 * i as f64 + ((k * 5 + i) % 9) as f64 * 0.7).collect();
        assert_eq!(self.set_f64(c, &[vr(Id::Wind, 0)], &w), fmi3OK);
        assert_eq!(self.set_f64(c, &[vr(Id::Setpoint, 0)], &[150.0 + 50.0 * ((k * 3) % 7) as f64]), fmi3OK);
        for j in 0..30 {
            let t = (k * 30 + j) as f64 * 60.0;
            let (s, flags, last) = self.do_step3(c, t, 60.0);
            assert_eq!((s, flags, last), (fmi3OK, [false; 3], t + 60.0));
        }
        let (s, v) = self.get_f64(c, &[vr(Id::Altitude, 0), vr(Id::NetPower, 0), vr(Id::Energy, 0)], 3);
        assert_eq!(s, fmi3OK);
        (v[0], v[1], v[2])
    }
}

/// Whether every Real of `reals` (in value-reference order, as
/// [`Fmu::reals`] and [`Fmu::reals3`] read them) is finite, but for the
/// `export_limit` input, which may be `+inf` (none, METHOD.md 14) and must
/// be a cap.
pub fn reals_valid(reals: &[f64]) -> bool {
    let cap = awe_fmu::variables::offset(Id::ExportLimit);
    reals.iter().enumerate().all(|(i, x)| if i == cap { *x >= 0.0 } else { x.is_finite() })
}
