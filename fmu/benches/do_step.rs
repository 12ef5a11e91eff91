//! fmi2DoStep and fmi3DoStep at a 60 s communication step in external
//! mode, through the C ABI (the FFI helper, the state machine and the
//! model), with the wind inputs set once per interval as an importer would
//! (18 scalars through fmi2SetReal, one array through fmi3SetFloat64).

#![warn(clippy::undocumented_unsafe_blocks)]

use awe_fmu::ffi::fmi2::*;
use awe_fmu::ffi::fmi3::*;
use awe_fmu::variables::{vr, Id, GATES};
use criterion::{criterion_main, Criterion};
use std::ffi::{c_char, CString};

/// A logger that drops every message. Rust cannot define a C-variadic
/// function, so this takes the five fixed arguments and is called through
/// the variadic pointer type: on the C ABIs this crate targets the callee
/// may ignore the variadic part (the FMU passes no extra arguments).
unsafe extern "C" fn quiet(_: fmi2ComponentEnvironment, _: fmi2String, _: fmi2Status, _: fmi2String, _: fmi2String) {}

/// Wind of interval `k` at the 18 gates.
fn wind(k: usize) -> Vec<f64> {
    (0..GATES).map(|i| 5.0 + 0.2 * i as f64 + ((k * 5 + i) % 9) as f64 * 0.7).collect()
}

/// The inputs both interfaces' step benches set before step `n` (60 s
/// steps, 30 to an interval): the interval's wind and an external setpoint
/// at each interval start, nothing in between.
fn schedule(n: u64) -> Option<(Vec<f64>, [f64; 1])> {
    n.is_multiple_of(30).then(|| {
        let k = (n / 30) as usize;
        (wind(k), [150.0 + 50.0 * ((k % 7) as f64)])
    })
}

/// Callbacks that discard log messages.
fn quiet_callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: see `quiet`; same fixed arguments, no variadic ones passed.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String),
                fmi2CallbackLogger,
            >(quiet)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// A full planning epoch: the FMU at a 1800 s step with the internal
/// controller (each step completes an interval and plans the next), next to
/// the planner's own epoch (`Policy::decide` on the same readings).
fn epoch(c: &mut Criterion) {
    use planner::forecast::Sigma;
    let callbacks = quiet_callbacks();
    let guid = CString::new(awe_fmu::xml::guid()).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    let inst = unsafe { fmi2Instantiate(c"epoch".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0) };
    let (ctl, sensor) = ([vr(Id::Controller, 0)], [vr(Id::Sensor, 0)]);
    // SAFETY: one-element arrays.
    unsafe {
        fmi2SetInteger(inst, ctl.as_ptr(), 1, [2].as_ptr());
        fmi2SetInteger(inst, sensor.as_ptr(), 1, [2].as_ptr());
    }
    assert_eq!(fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0), fmi2Status::fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(inst), fmi2Status::fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status::fmi2OK);
    let wind_vr: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
    let (mut t, mut k) = (0.0, 0usize);
    c.bench_function("fmi2DoStep 1800 s internal expected energy, multiple (one epoch)", |b| {
        b.iter(|| {
            let w = wind(k);
            // SAFETY: arrays of the stated lengths.
            unsafe { fmi2SetReal(inst, wind_vr.as_ptr(), GATES, w.as_ptr()) };
            let s = fmi2DoStep(inst, t, 1800.0, 1);
            t += 1800.0;
            k += 1;
            s
        })
    });
    fmi2FreeInstance(inst);

    let params = planner::Params::default();
    let heights: Vec<f64> = (0..GATES).map(|i| 150.0 + 50.0 * i as f64).collect();
    let grid = planner::Grid::new(&heights, &params).unwrap();
    let sg = awe_fmu::controller::default_sigma();
    let policy = planner::sim::Policy::new(
        params,
        grid,
        Sigma { hh: sg[0], ht: sg[1], tt: sg[2] },
        planner::sensor::Sensor::Multiple,
        planner::objective::Objective::ExpectedEnergy,
        planner::solve::PlannerKind::Dp,
    )
    .unwrap();
    let (mut a, mut k) = (0usize, 0usize);
    c.bench_function("planner Policy::decide, expected energy, multiple (one epoch)", |b| {
        b.iter(|| {
            let mut r = wind(k);
            for (i, x) in r.iter_mut().enumerate() {
                if i > a {
                    *x = f64::NAN;
                }
            }
            a = policy.decide(a, &r).unwrap();
            k += 1;
            a
        })
    });
}

fn bench(c: &mut Criterion) {
    let callbacks = quiet_callbacks();
    let guid = CString::new(awe_fmu::xml::guid()).unwrap();
    let name = c"bench".as_ptr();
    // SAFETY: valid strings and callbacks that outlive the instance.
    let inst = unsafe { fmi2Instantiate(name, 1, guid.as_ptr(), std::ptr::null::<c_char>(), &callbacks, 0, 0) };
    assert!(!inst.is_null());
    assert_eq!(fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0), fmi2Status::fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(inst), fmi2Status::fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status::fmi2OK);
    let wind_vr: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
    let sp_vr = [vr(Id::Setpoint, 0)];
    let mut t = 0.0;
    let mut n = 0u64;
    c.bench_function("fmi2DoStep 60 s external step motion", |b| {
        b.iter(|| {
            if let Some((w, sp)) = schedule(n) {
                // SAFETY: arrays of the stated lengths.
                unsafe {
                    fmi2SetReal(inst, wind_vr.as_ptr(), GATES, w.as_ptr());
                    fmi2SetReal(inst, sp_vr.as_ptr(), 1, sp.as_ptr());
                }
            }
            let s = fmi2DoStep(inst, t, 60.0, 1);
            debug_assert!(s <= fmi2Status::fmi2Warning);
            t += 60.0;
            n += 1;
            s
        })
    });
    fmi2FreeInstance(inst);
}

/// Drops every FMI 3.0 message.
unsafe extern "C" fn quiet3(_: fmi3InstanceEnvironment, _: fmi3Status, _: fmi3String, _: fmi3String) {}

/// The FMI 3.0 twin of `bench`: the same schedule through fmi3SetFloat64
/// (the wind as one array) and fmi3DoStep.
fn bench3(c: &mut Criterion) {
    let token = CString::new(awe_fmu::xml3::instantiation_token()).unwrap();
    // SAFETY: valid strings and a callback that outlives the instance.
    let inst = unsafe {
        fmi3InstantiateCoSimulation(
            c"bench3".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(quiet3),
            None,
        )
    };
    assert!(!inst.is_null());
    assert_eq!(fmi3EnterInitializationMode(inst, 0, 0.0, 0.0, 0, 0.0), fmi3Status::fmi3OK);
    assert_eq!(fmi3ExitInitializationMode(inst), fmi3Status::fmi3OK);
    let (wind_vr, sp_vr) = ([vr(Id::Wind, 0)], [vr(Id::Setpoint, 0)]);
    let (mut t, mut n) = (0.0, 0u64);
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    c.bench_function("fmi3DoStep 60 s external step motion", |b| {
        b.iter(|| {
            if let Some((w, sp)) = schedule(n) {
                // SAFETY: arrays of the stated lengths.
                unsafe {
                    fmi3SetFloat64(inst, wind_vr.as_ptr(), 1, w.as_ptr(), GATES);
                    fmi3SetFloat64(inst, sp_vr.as_ptr(), 1, sp.as_ptr(), 1);
                }
            }
            // SAFETY: writable out-values.
            let s = unsafe { fmi3DoStep(inst, t, 60.0, 1, &mut event, &mut terminate, &mut early, &mut last) };
            debug_assert!(s <= fmi3Status::fmi3Warning);
            t += 60.0;
            n += 1;
            s
        })
    });
    fmi3FreeInstance(inst);
}

#[allow(missing_docs)] // generated by the macro
mod group {
    criterion::criterion_group!(benches, super::bench, super::bench3, super::epoch);
}
use group::benches;
criterion_main!(benches);
