//! The FMI 3.0 C ABI of the built library, loaded with `libloading` as an
//! importer does: every function of `fmi3Functions.h` exported, the
//! lifecycle, the same results as the FMI 2.0 ABI of the same library bit
//! for bit, FMU states (also across the two ABIs), and every illegal call
//! sequence and bad argument (each returns `fmi3Error`, logs why, and
//! leaves the process alive).

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;
use awe_fmu::variables::{vars3, TIME_VR};
use common::*;

/// The 75 functions of FMI 3.0's `fmi3Functions.h`.
const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Checks `status` is `fmi3Error` with a message containing `needle` for `env`.
fn expect_error(env: usize, status: fmi3Status, needle: &str) {
    assert_eq!(status, fmi3Error, "expected fmi3Error for `{needle}`");
    let log = take_log3(env);
    assert!(
        log.iter().any(|(s, m)| *s == fmi3Error && m.contains(needle)),
        "no error message containing `{needle}` in {log:?}"
    );
}

#[test]
fn every_function_of_the_header_is_exported() {
    let fmu = Fmu::load();
    for name in FMI3_FUNCTIONS {
        // SAFETY: only the symbol's presence is checked; it is not called.
        let f: Result<libloading::Symbol<unsafe extern "C" fn()>, _> = unsafe { fmu.lib.get(name.as_bytes()) };
        assert!(f.is_ok(), "{name} is not exported");
    }
    let version = sym!(fmu, fmi3GetVersion: unsafe extern "C" fn() -> *const c_char);
    // SAFETY: a static string.
    assert_eq!(unsafe { CStr::from_ptr(version()) }.to_str().unwrap(), "3.0");
}

#[test]
fn the_fmi3_abi_equals_the_fmi2_abi_bit_for_bit() {
    let fmu = Fmu::load();
    let cb = callbacks(301);
    for controller in [1, 2] {
        let c2 = fmu.instantiate(&cb);
        let c3 = fmu.instantiate3(301);
        assert_eq!(fmu.set_int(c2, vr(Id::Controller, 0), controller), fmi2OK);
        assert_eq!(fmu.set_enum(c3, vr(Id::Controller, 0), i64::from(controller)), fmi3OK);
        fmu.init(c2, Some(20.0 * 1800.0));
        fmu.init3(c3, Some(20.0 * 1800.0));
        for k in 0..5 {
            assert_eq!(fmu.interval(c2, k), fmu.interval3(c3, k), "controller {controller}, interval {k}");
            let (r2, r3) = (fmu.reals(c2).unwrap(), fmu.reals3(c3).unwrap());
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&r2), bits(&r3), "controller {controller}, interval {k}: every Real");
            let (i2, b2) = fmu.ints_and_bools(c2).unwrap();
            let gu = sym!(fmu, fmi3GetUInt64: Get3<u64>);
            let gb = sym!(fmu, fmi3GetBoolean: Get3<bool>);
            let (mut counts, mut observed) = ([0u64; 2], [false; GATES]);
            let cvr = [vr(Id::Moves, 0), vr(Id::Interval, 0)];
            // SAFETY: arrays of the stated lengths.
            assert_eq!(unsafe { gu(c3, cvr.as_ptr(), 2, counts.as_mut_ptr(), 2) }, fmi3OK);
            // SAFETY: as above.
            assert_eq!(unsafe { gb(c3, &vr(Id::Observed, 0), 1, observed.as_mut_ptr(), GATES) }, fmi3OK);
            let off = awe_fmu::variables::INT_BASE;
            assert_eq!(counts[0] as i32, i2[(cvr[0] - off) as usize]);
            assert_eq!(counts[1] as i32, i2[(cvr[1] - off) as usize]);
            // FMI 2's Booleans are `observed` and then the `cap_blind` parameter.
            let obs = awe_fmu::variables::offset(Id::Observed);
            assert_eq!(observed.iter().map(|&b| c_int::from(b)).collect::<Vec<_>>(), b2[obs..obs + GATES]);
            let (s, t) = fmu.get_f64(c3, &[TIME_VR], 1);
            assert_eq!((s, t[0]), (fmi3OK, fmu.time(c2).unwrap()));
        }
        // the FMI 2 state restores into the FMI 3 instance (same model, same states)
        let bytes = fmu.state_bytes(c2);
        assert_eq!(fmu.state_bytes3(c3), bytes, "the two ABIs save the same bytes");
        assert_eq!(fmu.unit3(c3, "fmi3Terminate"), fmi3OK);
        assert_eq!(fmu.restore3(c3, &bytes), (fmi3OK, Some(fmi3OK)));
        assert_eq!(fmu.interval(c2, 5), fmu.interval3(c3, 5));
        fmu.free(c2);
        fmu.free3(c3);
    }
    assert!(take_log3(301).iter().all(|(s, _)| *s == fmi3OK), "no warnings or errors expected");
}

#[test]
fn state_save_restore_and_serialization_into_a_fresh_instance() {
    let fmu = Fmu::load();
    let c = fmu.instantiate3(302);
    assert_eq!(fmu.set_enum(c, vr(Id::Sensor, 0), 3), fmi3OK);
    fmu.init3(c, Some(20.0 * 1800.0));
    for k in 0..3 {
        fmu.interval3(c, k);
    }
    let bytes = fmu.state_bytes3(c);
    let straight: Vec<_> = (3..6).map(|k| fmu.interval3(c, k)).collect();
    assert_eq!(fmu.restore3(c, &bytes), (fmi3OK, Some(fmi3OK)));
    let again: Vec<_> = (3..6).map(|k| fmu.interval3(c, k)).collect();
    assert_eq!(straight, again);
    let d = fmu.instantiate3(302);
    assert_eq!(fmu.restore3(d, &bytes), (fmi3OK, Some(fmi3OK)));
    let fresh: Vec<_> = (3..6).map(|k| fmu.interval3(d, k)).collect();
    assert_eq!(straight, fresh);
    // a corrupted state is refused and changes nothing
    let before = fmu.reals3(d).unwrap();
    let mut bad = bytes.clone();
    bad[40] ^= 1;
    let (st, set) = fmu.restore3(d, &bad);
    assert_eq!((st, set), (fmi3Error, None));
    assert!(take_log3(302).iter().any(|(_, m)| m.contains("fmi3DeserializeFMUState: serialized FMU state refused")));
    assert_eq!(fmu.reals3(d).unwrap(), before);
    assert_eq!(fmu.interval3(d, 6), fmu.interval3(c, 6), "the refused state left the instance running");
    // reset gives a usable instance again
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    fmu.init3(c, None);
    assert_eq!(fmu.interval3(c, 0).0, 150.0);
    fmu.free3(c);
    fmu.free3(d);
}

#[test]
fn illegal_call_sequences_fail_and_terminate() {
    let fmu = Fmu::load();
    let env = 303;
    let c = fmu.instantiate3(env);
    expect_error(
        env,
        fmu.do_step3(c, 0.0, 60.0).0,
        "fmi3DoStep: Illegal call sequence (the instance is in state Instantiated)",
    );
    // Terminated now: getters allowed, setters and steps not
    assert_eq!(fmu.get_f64(c, &[vr(Id::Tau, 0)], 1).0, fmi3OK);
    expect_error(env, fmu.set_f64(c, &[vr(Id::Tau, 0)], &[900.0]), "fmi3SetFloat64: Illegal call sequence");
    expect_error(env, fmu.unit3(c, "fmi3ExitInitializationMode"), "state Terminated");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    // getters before initialization read the start values (FMI 3.0, unlike FMI 2.0)
    let (st, h) = fmu.get_f64(c, &[vr(Id::GateHeight, 0), vr(Id::Tau, 0)], GATES + 1);
    assert_eq!(st, fmi3OK);
    assert_eq!((h[0], h[GATES - 1], h[GATES]), (150.0, 1000.0, 1800.0));
    expect_error(
        env,
        fmu.unit3(c, "fmi3Terminate"),
        "fmi3Terminate: Illegal call sequence (the instance is in state Instantiated)",
    );
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    let enter = sym!(fmu, fmi3EnterInitializationMode: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> fmi3Status);
    // SAFETY: plain values.
    assert_eq!(unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, fmi3OK);
    // SAFETY: plain values.
    expect_error(env, unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, "state InitializationMode");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    fmu.init3(c, None);
    expect_error(env, fmu.unit3(c, "fmi3ExitInitializationMode"), "state StepMode");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    fmu.init3(c, None);
    // a parameter after initialization: refused with the FMI 3 names
    expect_error(
        env,
        fmu.set_f64(c, &[vr(Id::Tau, 0)], &[900.0]),
        "before fmi3ExitInitializationMode (or call fmi3Reset)",
    );
    fmu.free3(c);
    // a freed handle is no longer an instance: refused without being touched
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3Error);
    assert_eq!(fmu.unit3(null_mut(), "fmi3Terminate"), fmi3Error);
    fmu.free3(null_mut());
}

#[test]
fn an_instance_of_one_abi_is_refused_by_the_other() {
    let fmu = Fmu::load();
    let cb = callbacks(304);
    let c2 = fmu.instantiate(&cb);
    let c3 = fmu.instantiate3(304);
    assert_eq!(fmu.unit3(c2, "fmi3Reset"), fmi3Error);
    assert!(take_log(304)
        .iter()
        .any(|(s, m)| *s == fmi2Error && m.contains("fmi3Reset: the instance was created by fmi2Instantiate")));
    assert_eq!(fmu.unit(c3, "fmi2Reset"), fmi2Error);
    expect_error(304, fmi3Error, "fmi2Reset: the instance was created by fmi3InstantiateCoSimulation");
    // freeing through the wrong ABI does nothing; both still work
    fmu.free3(c2);
    fmu.free(c3);
    fmu.init(c2, None);
    fmu.init3(c3, None);
    assert_eq!(fmu.interval(c2, 0), fmu.interval3(c3, 0));
    fmu.free(c2);
    fmu.free3(c3);
}

/// One bad call on an initialized instance.
type Case<'a> = Box<dyn Fn(&Fmu, C) -> fmi3Status + 'a>;

#[test]
fn null_pointers_unknown_value_references_and_wrong_sizes() {
    let fmu = Fmu::load();
    let env = 305;
    let get = sym!(fmu, fmi3GetFloat64: Get3<f64>);
    let set = sym!(fmu, fmi3SetFloat64: Set3<f64>);
    let wind = vr(Id::Wind, 0);
    let mut out = [0.0; GATES];
    let fresh = |fmu: &Fmu| {
        let c = fmu.instantiate3(env);
        fmu.init3(c, None);
        c
    };
    let cases: Vec<(&str, Case)> = vec![
        (
            "argument `valueReferences` must not be NULL",
            // SAFETY: NULL value references with nvr = 1: the FMU must refuse before reading.
            Box::new(|_, c| unsafe { get(c, null(), 1, [0.0].as_mut_ptr(), 1) }),
        ),
        (
            "argument `values` must not be NULL",
            // SAFETY: a valid value reference, NULL values: refused before writing.
            Box::new(move |_, c| unsafe { get(c, &wind, 1, null_mut(), GATES) }),
        ),
        (
            "argument `values` must not be NULL",
            // SAFETY: as above, for the setter.
            Box::new(move |_, c| unsafe { set(c, &wind, 1, null(), GATES) }),
        ),
        ("unknown value reference 9999", Box::new(|f, c| f.get_f64(c, &[9999], 1).0)),
        ("unknown value reference", Box::new(move |f, c| f.get_f64(c, &[wind + 1], 1).0)),
        (
            "nValues = 17, but the 1 value reference(s) given hold 18 value(s)",
            Box::new(move |f, c| f.get_f64(c, &[wind], 17).0),
        ),
        ("nValues = 19", Box::new(move |f, c| f.set_f64(c, &[wind], &[5.0; 19]))),
        (
            "nValues = 1, but the 2 value reference(s) given hold 2 value(s)",
            Box::new(|f, c| f.get_f64(c, &[vr(Id::Tau, 0), vr(Id::Altitude, 0)], 1).0),
        ),
        (
            "`sensor`, a Enumeration variable: use fmi3GetInt64",
            Box::new(|f, c| f.get_f64(c, &[vr(Id::Sensor, 0)], 1).0),
        ),
        ("`time` is the independent variable", Box::new(|f, c| f.set_f64(c, &[TIME_VR], &[1.0]))),
        ("wind speed must be finite", Box::new(move |f, c| f.set_f64(c, &[wind], &[f64::NAN; GATES]))),
        (
            "a Float64 variable: use fmi3GetFloat64/fmi3SetFloat64",
            Box::new(|f, c| {
                let g = sym!(f, fmi3GetString: Get3<*const c_char>);
                let mut s = [null::<c_char>()];
                // SAFETY: one-element arrays.
                unsafe { g(c, &7, 1, s.as_mut_ptr(), 1) }
            }),
        ),
        (
            "argument `lastSuccessfulTime` must not be NULL",
            Box::new(|f, c| {
                let d = sym!(f, fmi3DoStep: unsafe extern "C" fn(C, f64, f64, u8, *mut bool, *mut bool, *mut bool, *mut f64) -> fmi3Status);
                let (mut a, mut b, mut e) = (false, false, false);
                // SAFETY: writable flags; the time pointer is NULL on purpose.
                unsafe { d(c, 0.0, 60.0, 1, &mut a, &mut b, &mut e, null_mut()) }
            }),
        ),
        (
            "is not a Controller",
            Box::new(|f, c| {
                f.unit3(c, "fmi3Reset");
                f.set_enum(c, vr(Id::Controller, 0), 9)
            }),
        ),
        (
            "outside the range",
            Box::new(|f, c| {
                f.unit3(c, "fmi3Reset");
                f.set_enum(c, vr(Id::Motion, 0), 1 << 40)
            }),
        ),
        (
            "`moves` is an output and cannot be set",
            Box::new(|f, c| {
                let s = sym!(f, fmi3SetUInt64: Set3<u64>);
                // SAFETY: one-element arrays.
                unsafe { s(c, &vr(Id::Moves, 0), 1, &3, 1) }
            }),
        ),
    ];
    for (needle, case) in &cases {
        let c = fresh(&fmu);
        expect_error(env, case(&fmu, c), needle);
        fmu.free3(c);
    }
    // nvr == 0 never touches the arrays
    let c = fresh(&fmu);
    // SAFETY: NULL arrays with zero lengths.
    assert_eq!(unsafe { get(c, null(), 0, null_mut(), 0) }, fmi3OK);
    // every element of the wind array reads back
    let w: Vec<f64> = (0..GATES).map(|i| i as f64 * 0.5).collect();
    assert_eq!(fmu.set_f64(c, &[wind], &w), fmi3OK);
    // SAFETY: arrays of the stated lengths.
    assert_eq!(unsafe { get(c, &wind, 1, out.as_mut_ptr(), GATES) }, fmi3OK);
    assert_eq!(out.to_vec(), w);
    fmu.free3(c);
}

#[test]
fn instantiation_refusals_are_logged_and_return_null() {
    let fmu = Fmu::load();
    let env = 306;
    let token = CString::new(awe_fmu::xml3::instantiation_token()).unwrap();
    let guid = CString::new(awe_fmu::xml::guid()).unwrap();
    let refused = |c: C, needle: &str| {
        assert!(c.is_null(), "{needle}");
        expect_error(env, fmi3Error, needle);
    };
    refused(fmu.instantiate3_with(c"x", &guid, false, &[], env, Some(logger3), true), "does not match this binary's");
    refused(
        fmu.instantiate3_with(c"", &token, false, &[], env, Some(logger3), true),
        "instanceName must be a non-empty string",
    );
    refused(fmu.instantiate3_with(c"x", &token, true, &[], env, Some(logger3), true), "no event mode");
    refused(fmu.instantiate3_with(c"x", &token, false, &[1, 2], env, Some(logger3), true), "no intermediate update");
    assert!(fmu.instantiate3_with(c"x", &guid, false, &[], env, None, true).is_null(), "refused without a logger too");
    type Me = unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        *mut c_void,
        Option<fmi3LogMessageCallback>,
    ) -> C;
    let me = sym!(fmu, fmi3InstantiateModelExchange: Me);
    // SAFETY: valid strings and callback.
    refused(
        unsafe { me(c"x".as_ptr(), token.as_ptr(), null(), 0, 0, env as *mut c_void, Some(logger3)) },
        "Co-Simulation only",
    );
    // no logger: an instance that never logs, and still works
    let c = fmu.instantiate3_with(c"quiet", &token, false, &[], env, None, true);
    assert!(!c.is_null());
    assert_eq!(fmu.do_step3(c, 0.0, 1.0).0, fmi3Error);
    fmu.free3(c);
    // loggingOn = false: errors are logged all the same (a refused
    // instantiation, a failed call), debug messages (the initialization
    // summary in logEvents) only once fmi3SetDebugLogging switches logging on
    refused(fmu.instantiate3_with(c"x", &guid, false, &[], env, Some(logger3), false), "does not match");
    let c = fmu.instantiate3_with(c"off", &token, false, &[], env, Some(logger3), false);
    fmu.init3(c, None);
    assert!(take_log3(env).is_empty(), "a debug message with loggingOn = false");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    expect_error(env, fmu.do_step3(c, 0.0, 1.0).0, "fmi3DoStep: Illegal call sequence");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    let debug = sym!(fmu, fmi3SetDebugLogging: unsafe extern "C" fn(C, u8, usize, *const *const c_char) -> fmi3Status);
    // SAFETY: no categories (all).
    assert_eq!(unsafe { debug(c, 1, 0, null()) }, fmi3OK);
    fmu.init3(c, None);
    let log = take_log3(env);
    assert!(log.iter().any(|(s, m)| *s == fmi3OK && m.contains("initialized at t = 0")), "no debug message in {log:?}");
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    // SAFETY: logging off again, for all categories.
    assert_eq!(unsafe { debug(c, 0, 0, null()) }, fmi3OK);
    expect_error(env, fmu.do_step3(c, 0.0, 1.0).0, "fmi3DoStep: Illegal call sequence");
    fmu.free3(c);
}

#[test]
fn unsupported_functions_fail_with_a_message() {
    let fmu = Fmu::load();
    let env = 307;
    for name in [
        "fmi3EnterEventMode",
        "fmi3EnterStepMode",
        "fmi3EnterConfigurationMode",
        "fmi3ExitConfigurationMode",
        "fmi3EvaluateDiscreteStates",
        "fmi3EnterContinuousTimeMode",
    ] {
        let c = fmu.instantiate3(env);
        fmu.init3(c, None);
        expect_error(env, fmu.unit3(c, name), &format!("{name}: not supported"));
        fmu.free3(c);
    }
    let c = fmu.instantiate3(env);
    let n = sym!(fmu, fmi3GetNumberOfContinuousStates: unsafe extern "C" fn(C, *mut usize) -> fmi3Status);
    let mut k = 0usize;
    // SAFETY: a writable size (not written).
    expect_error(env, unsafe { n(c, &mut k) }, "Model Exchange");
    let od = sym!(fmu, fmi3GetOutputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const i32, *mut f64, usize) -> fmi3Status);
    // SAFETY: the function reads no pointer.
    expect_error(env, unsafe { od(c, null(), 0, null(), null_mut(), 0) }, "maxOutputDerivativeOrder");
    let act = sym!(fmu, fmi3ActivateModelPartition: unsafe extern "C" fn(C, u32, f64) -> fmi3Status);
    // SAFETY: plain values.
    expect_error(env, unsafe { act(c, 0, 0.0) }, "Scheduled Execution");
    fmu.free3(c);
    // the names of the unsupported functions are all in the header
    assert!(FMI3_FUNCTIONS.contains(&"fmi3GetOutputDerivatives"));
    assert_eq!(
        vars3().filter(|v| v.spec.count == GATES).count(),
        7,
        "wind, gate_height, climatology and four per-gate outputs"
    );
}
