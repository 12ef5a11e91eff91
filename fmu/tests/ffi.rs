//! Loads the built shared library with `libloading`, as an importer does,
//! and drives it through the C ABI: the full lifecycle, FMU state save and
//! restore (also into a fresh instance), every illegal call sequence and bad
//! argument (each must return `fmi2Error`, log why, and leave the process alive).

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;
use common::*;

#[test]
fn lifecycle_state_save_restore_and_fresh_instance() {
    let fmu = Fmu::load();
    let version = sym!(fmu, fmi2GetVersion: unsafe extern "C" fn() -> *const c_char);
    let platform = sym!(fmu, fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char);
    // SAFETY: static strings.
    unsafe {
        assert_eq!(CStr::from_ptr(version()).to_str().unwrap(), "2.0");
        assert_eq!(CStr::from_ptr(platform()).to_str().unwrap(), "default");
    }
    let cb = callbacks(1);
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Sensor, 0), 3), fmi2OK);
    fmu.init(c, Some(20.0 * 1800.0));
    assert_eq!(fmu.get_real(c, vr(Id::Altitude, 0)), 150.0);
    for k in 0..4 {
        fmu.interval(c, k);
    }
    let get_state = sym!(fmu, fmi2GetFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
    let set_state = sym!(fmu, fmi2SetFMUstate: unsafe extern "C" fn(C, fmi2FMUstate) -> fmi2Status);
    let free_state = sym!(fmu, fmi2FreeFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
    let size_fn =
        sym!(fmu, fmi2SerializedFMUstateSize: unsafe extern "C" fn(C, fmi2FMUstate, *mut usize) -> fmi2Status);
    let ser = sym!(fmu, fmi2SerializeFMUstate: unsafe extern "C" fn(C, fmi2FMUstate, *mut c_char, usize) -> fmi2Status);
    let de = sym!(fmu, fmi2DeSerializeFMUstate: unsafe extern "C" fn(C, *const c_char, usize, *mut fmi2FMUstate) -> fmi2Status);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(ffi!(get_state(c, &mut s)), fmi2OK);
    assert!(!s.is_null());
    let mut size = 0usize;
    assert_eq!(ffi!(size_fn(c, s, &mut size)), fmi2OK);
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(ffi!(ser(c, s, bytes.as_mut_ptr(), size)), fmi2OK);
    let straight: Vec<_> = (4..8).map(|k| fmu.interval(c, k)).collect();
    assert_eq!(ffi!(set_state(c, s)), fmi2OK);
    let again: Vec<_> = (4..8).map(|k| fmu.interval(c, k)).collect();
    assert_eq!(straight, again);
    // Re-using the handle updates it in place.
    let before = s;
    assert_eq!(ffi!(get_state(c, &mut s)), fmi2OK);
    assert_eq!(s, before);
    assert_eq!(ffi!(free_state(c, &mut s)), fmi2OK);
    assert!(s.is_null());

    // A fresh instance continues from the serialized bytes.
    let cb2 = callbacks(2);
    let d = fmu.instantiate(&cb2);
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(ffi!(de(d, bytes.as_ptr(), size, &mut t)), fmi2OK);
    assert_eq!(ffi!(set_state(d, t)), fmi2OK);
    let fresh: Vec<_> = (4..8).map(|k| fmu.interval(d, k)).collect();
    assert_eq!(straight, fresh);
    assert_eq!(ffi!(free_state(d, &mut t)), fmi2OK);

    assert_eq!(fmu.unit(c, "fmi2Terminate"), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    fmu.init(c, None); // reset gives a usable instance again
    assert_eq!(fmu.interval(c, 0).0, 150.0);
    fmu.free(c);
    fmu.free(d);
    assert!(take_log(1).iter().all(|(s, _)| *s == fmi2OK), "no warnings or errors expected");
}

/// Calls `f` and checks it returned `fmi2Error` with a message containing `needle`.
fn expect_error(env: usize, status: fmi2Status, needle: &str) {
    assert_eq!(status, fmi2Error, "expected fmi2Error for `{needle}`");
    let log = take_log(env);
    assert!(
        log.iter().any(|(s, m)| *s == fmi2Error && m.contains(needle)),
        "no error message containing `{needle}` in {log:?}"
    );
}

#[test]
fn illegal_call_sequences_return_error_and_the_instance_recovers_by_reset() {
    let fmu = Fmu::load();
    let cb = callbacks(10);
    let c = fmu.instantiate(&cb);
    let illegal = "Illegal call sequence";
    // In Instantiated
    expect_error(10, fmu.do_step(c, 0.0, 60.0), illegal);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    for f in ["fmi2ExitInitializationMode", "fmi2Terminate", "fmi2CancelStep"] {
        expect_error(10, fmu.unit(c, f), illegal);
        assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    }
    let get_real = sym!(fmu, fmi2GetReal: unsafe extern "C" fn(C, Vr, usize, *mut f64) -> fmi2Status);
    let mut v = 0.0;
    let r = vr(Id::Altitude, 0);
    // SAFETY: one-element arrays.
    expect_error(10, unsafe { get_real(c, &r, 1, &mut v) }, illegal);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    // In InitializationMode
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    expect_error(10, fmu.setup(c, 0.0, None), illegal);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    expect_error(10, fmu.unit(c, "fmi2EnterInitializationMode"), illegal);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    expect_error(10, fmu.do_step(c, 0.0, 60.0), illegal);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    // In StepComplete
    fmu.init(c, None);
    for f in ["fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2CancelStep"] {
        expect_error(10, fmu.unit(c, f), illegal);
        assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
        fmu.init(c, None);
    }
    expect_error(10, fmu.setup(c, 0.0, None), illegal);
    // In Terminated (the error above terminated it)
    expect_error(10, fmu.do_step(c, 0.0, 60.0), illegal);
    expect_error(10, fmu.set_int(c, vr(Id::Sensor, 0), 1), illegal);
    expect_error(10, fmu.unit(c, "fmi2Terminate"), illegal);
    assert_eq!(fmu.get_real(c, r), 150.0); // getters still allowed
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    fmu.init(c, None);
    assert_eq!(fmu.unit(c, "fmi2Terminate"), fmi2OK);
    expect_error(10, fmu.do_step(c, 0.0, 60.0), illegal);
    fmu.free(c);
}

#[test]
fn bad_arguments_return_error_with_a_message() {
    let fmu = Fmu::load();
    let cb = callbacks(20);
    let guid = CString::new(awe_fmu::xml::guid()).unwrap();
    // Instantiation refusals: NULL, with a message when a logger exists.
    assert!(fmu.instantiate_with(c"x", 1, &guid, null()).is_null());
    let no_logger = fmi2CallbackFunctions { logger: None, ..callbacks(20) };
    assert!(fmu.instantiate_with(c"x", 1, &guid, &no_logger).is_null());
    assert!(fmu.instantiate_with(c"x", 1, c"{wrong}", &cb).is_null());
    assert!(take_log(20).iter().any(|(_, m)| m.contains("does not match")));
    assert!(fmu.instantiate_with(c"x", 0, &guid, &cb).is_null());
    assert!(take_log(20).iter().any(|(_, m)| m.contains("fmi2CoSimulation")));
    assert!(fmu.instantiate_with(c"", 1, &guid, &cb).is_null());
    assert!(take_log(20).iter().any(|(_, m)| m.contains("instanceName")));

    // NULL and unknown components.
    assert_eq!(fmu.do_step(null_mut(), 0.0, 1.0), fmi2Error);
    let mut junk = [0u64; 16];
    let bogus = junk.as_mut_ptr() as C;
    assert_eq!(fmu.do_step(bogus, 0.0, 1.0), fmi2Error);
    assert_eq!(fmu.unit(bogus, "fmi2Reset"), fmi2Error);
    fmu.free(bogus);
    fmu.free(null_mut());

    let c = fmu.instantiate(&cb);
    let set_real = sym!(fmu, fmi2SetReal: unsafe extern "C" fn(C, Vr, usize, *const f64) -> fmi2Status);
    let get_bool = sym!(fmu, fmi2GetBoolean: unsafe extern "C" fn(C, Vr, usize, *mut c_int) -> fmi2Status);
    let get_string = sym!(fmu, fmi2GetString: unsafe extern "C" fn(C, Vr, usize, *mut fmi2String) -> fmi2Status);
    let reset = |fmu: &Fmu| assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2OK);
    // nvr == 0 with NULL arrays is fine; NULL arrays with nvr > 0 are not.
    assert_eq!(ffi!(set_real(c, null(), 0, null())), fmi2OK);
    expect_error(20, ffi!(set_real(c, null(), 1, null())), "must not be NULL");
    reset(&fmu);
    let w = vr(Id::Wind, 0);
    expect_error(20, ffi!(set_real(c, &w, 1, null())), "must not be NULL");
    reset(&fmu);
    let unknown = 999u32;
    expect_error(20, ffi!(set_real(c, &unknown, 1, &1.0)), "unknown value reference 999");
    reset(&fmu);
    expect_error(20, fmu.set_reals(c, &[w], &[-3.0]), "wind[1] = -3");
    reset(&fmu);
    expect_error(20, fmu.set_reals(c, &[w], &[f64::NAN]), "finite");
    reset(&fmu);
    expect_error(20, fmu.set_reals(c, &[vr(Id::NetPower, 0)], &[1.0]), "is an output");
    reset(&fmu);
    expect_error(20, fmu.set_int(c, vr(Id::Controller, 0), 9), "not a Controller");
    reset(&fmu);
    // r_max = 0 passes its declared min but not the planner's validation at exit.
    assert_eq!(fmu.set_reals(c, &[vr(Id::RMax, 0)], &[0.0]), fmi2OK);
    assert_eq!(fmu.setup(c, 0.0, None), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    expect_error(20, fmu.unit(c, "fmi2ExitInitializationMode"), "r_max");
    reset(&fmu);
    expect_error(20, fmu.setup(c, 0.0, Some(-1.0)), "stopTime");
    reset(&fmu);

    // Step arguments.
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.do_step(c, 5.0, 60.0), "currentCommunicationPoint");
    reset(&fmu);
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.do_step(c, 0.0, 0.0), "communicationStepSize");
    reset(&fmu);
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.do_step(c, 0.0, f64::NAN), "communicationStepSize");
    reset(&fmu);
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.do_step(c, 0.0, 7200.0), "stop time");
    reset(&fmu);
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.set_reals(c, &[vr(Id::Setpoint, 0)], &[5000.0]), "outside [h_min, h_max]");
    reset(&fmu);
    fmu.init(c, Some(3600.0));
    expect_error(20, fmu.set_reals(c, &[vr(Id::K1, 0)], &[1.0]), "fixed");
    reset(&fmu);

    // Getters: NULL, unknown, strings.
    fmu.init(c, None);
    let b = vr(Id::Observed, 0);
    let mut out: c_int = 7;
    assert_eq!(ffi!(get_bool(c, &b, 1, &mut out)), fmi2OK);
    assert_eq!(out, 0);
    expect_error(20, ffi!(get_bool(c, &b, 1, null_mut())), "must not be NULL");
    reset(&fmu);
    fmu.init(c, None);
    let mut sv: fmi2String = null();
    expect_error(20, ffi!(get_string(c, &b, 1, &mut sv)), "unknown value reference 2000 for fmi2GetString");
    reset(&fmu);
    fmu.init(c, None);
    assert_eq!(ffi!(get_string(c, null(), 0, null_mut())), fmi2OK);
    // The String parameter power_table: empty by default, set before
    // initialization, read back as set, fixed after it.
    let set_string = sym!(fmu, fmi2SetString: unsafe extern "C" fn(C, Vr, usize, *const fmi2String) -> fmi2Status);
    let s = awe_fmu::variables::STRING_BASE;
    assert_eq!(ffi!(get_string(c, &s, 1, &mut sv)), fmi2OK);
    // SAFETY: the FMU returned a NUL-terminated string, valid until the next call.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(sv) }.to_bytes(), b"");
    expect_error(20, ffi!(set_string(c, &s, 1, &c"kite.csv".as_ptr())), "parameter `power_table` is fixed");
    reset(&fmu);
    assert_eq!(ffi!(set_string(c, &s, 1, &c"kite.csv".as_ptr())), fmi2OK);
    assert_eq!(fmu.setup(c, 0.0, None), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    assert_eq!(ffi!(get_string(c, &s, 1, &mut sv)), fmi2OK);
    // SAFETY: as above.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(sv) }.to_bytes(), b"kite.csv");
    expect_error(20, ffi!(set_string(c, &s, 1, &null())), "must not be NULL");
    reset(&fmu);
    fmu.init(c, None);

    // Unsupported functions.
    let dd = sym!(fmu, fmi2GetDirectionalDerivative: unsafe extern "C" fn(C, Vr, usize, Vr, usize, *const f64, *mut f64) -> fmi2Status);
    expect_error(20, ffi!(dd(c, null(), 0, null(), 0, null(), null_mut())), "providesDirectionalDerivative");
    reset(&fmu);
    fmu.init(c, None);
    let sid = sym!(fmu, fmi2SetRealInputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const c_int, *const f64) -> fmi2Status);
    expect_error(20, ffi!(sid(c, null(), 0, null(), null())), "canInterpolateInputs");
    reset(&fmu);
    fmu.init(c, None);
    let god = sym!(fmu, fmi2GetRealOutputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const c_int, *mut f64) -> fmi2Status);
    expect_error(20, ffi!(god(c, null(), 0, null(), null_mut())), "maxOutputDerivativeOrder");
    reset(&fmu);
    fmu.init(c, None);

    // Status inquiries.
    let grs = sym!(fmu, fmi2GetRealStatus: unsafe extern "C" fn(C, c_int, *mut f64) -> fmi2Status);
    let gbs = sym!(fmu, fmi2GetBooleanStatus: unsafe extern "C" fn(C, c_int, *mut c_int) -> fmi2Status);
    let gs = sym!(fmu, fmi2GetStatus: unsafe extern "C" fn(C, c_int, *mut fmi2Status) -> fmi2Status);
    let gis = sym!(fmu, fmi2GetIntegerStatus: unsafe extern "C" fn(C, c_int, *mut c_int) -> fmi2Status);
    let gss = sym!(fmu, fmi2GetStringStatus: unsafe extern "C" fn(C, c_int, *mut fmi2String) -> fmi2Status);
    assert_eq!(fmu.do_step(c, 0.0, 60.0), fmi2OK);
    let mut t = 0.0;
    assert_eq!(ffi!(grs(c, 2, &mut t)), fmi2OK);
    assert_eq!(t, 60.0);
    let mut term: c_int = 1;
    assert_eq!(ffi!(gbs(c, 3, &mut term)), fmi2OK);
    assert_eq!(term, 0);
    let mut st = fmi2OK;
    assert_eq!(ffi!(gs(c, 0, &mut st)), fmi2Discard);
    let mut iv: c_int = 0;
    assert_eq!(ffi!(gis(c, 0, &mut iv)), fmi2Discard);
    assert_eq!(ffi!(gss(c, 0, &mut sv)), fmi2Discard);
    take_log(20);
    expect_error(20, ffi!(grs(c, 2, null_mut())), "must not be NULL");
    reset(&fmu);
    fmu.init(c, None);

    // FMU states: foreign handles, wrong sizes, corrupt bytes.
    let set_state = sym!(fmu, fmi2SetFMUstate: unsafe extern "C" fn(C, fmi2FMUstate) -> fmi2Status);
    let get_state = sym!(fmu, fmi2GetFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
    let ser = sym!(fmu, fmi2SerializeFMUstate: unsafe extern "C" fn(C, fmi2FMUstate, *mut c_char, usize) -> fmi2Status);
    let de = sym!(fmu, fmi2DeSerializeFMUstate: unsafe extern "C" fn(C, *const c_char, usize, *mut fmi2FMUstate) -> fmi2Status);
    let free_state = sym!(fmu, fmi2FreeFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status);
    expect_error(20, ffi!(set_state(c, bogus as fmi2FMUstate)), "not created by this instance");
    reset(&fmu);
    expect_error(20, ffi!(get_state(c, null_mut())), "must not be NULL");
    reset(&fmu);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(ffi!(get_state(c, &mut s)), fmi2OK);
    let mut buf = [0 as c_char; 4];
    expect_error(20, ffi!(ser(c, s, buf.as_mut_ptr(), 4)), "size = 4");
    reset(&fmu);
    let garbage = [3 as c_char; 64];
    let mut t2: fmi2FMUstate = null_mut();
    expect_error(20, ffi!(de(c, garbage.as_ptr(), 64, &mut t2)), "refused");
    assert!(t2.is_null());
    reset(&fmu);
    expect_error(20, ffi!(de(c, null(), 10, &mut t2)), "must not be NULL");
    reset(&fmu);
    assert_eq!(ffi!(free_state(c, &mut s)), fmi2OK);
    expect_error(20, ffi!(set_state(c, s)), "must not be NULL");
    reset(&fmu);

    // `%` in a message arrives escaped for the importer's vsnprintf.
    let sdl = sym!(fmu, fmi2SetDebugLogging: unsafe extern "C" fn(C, c_int, usize, *const fmi2String) -> fmi2Status);
    let cat = [c"100%s".as_ptr()];
    expect_error(20, ffi!(sdl(c, 1, 1, cat.as_ptr())), "unknown log category `100%%s`");
    reset(&fmu);
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(ffi!(sdl(c, 1, 1, cats.as_ptr())), fmi2OK);
    fmu.init(c, None);
    assert!(take_log(20).iter().any(|(s, m)| *s == fmi2OK && m.contains("initialized")));
    fmu.free(c);
}

#[test]
fn a_move_beyond_the_rate_limit_warns() {
    let fmu = Fmu::load();
    let cb = callbacks(30);
    let c = fmu.instantiate(&cb);
    fmu.init(c, None);
    assert_eq!(fmu.set_reals(c, &[vr(Id::Setpoint, 0)], &[1000.0]), fmi2OK);
    assert_eq!(fmu.do_step(c, 0.0, 60.0), fmi2Warning);
    assert!(take_log(30).iter().any(|(s, m)| *s == fmi2Warning && m.contains("r_max * tau")));
    assert_eq!(fmu.get_real(c, vr(Id::Altitude, 0)), 1000.0);
    fmu.free(c);
}

#[test]
fn many_instances_at_once_are_independent() {
    let fmu = Fmu::load();
    let cbs: Vec<_> = (0..8).map(|e| callbacks(100 + e)).collect();
    let cs: Vec<C> = cbs.iter().map(|cb| fmu.instantiate(cb)).collect();
    for &c in &cs {
        fmu.init(c, None);
    }
    let first: Vec<_> = cs.iter().map(|&c| fmu.interval(c, 0)).collect();
    assert!(first.windows(2).all(|w| w[0] == w[1]));
    for c in cs {
        fmu.free(c);
    }
}
