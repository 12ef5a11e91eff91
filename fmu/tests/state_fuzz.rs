//! Seeded, count-bounded fuzzing of the FMU through its C ABI, part of every
//! test run: corrupted and random FMU-state blobs through
//! `fmi2DeSerializeFMUstate` + `fmi2SetFMUstate` + `fmi2DoStep` + the
//! getters + `fmi2FreeInstance`, and every parameter at, just inside and
//! just outside its limits.
//!
//! Each batch runs in a child process (this test binary re-executed with
//! `--exact <the same test>` and the batch number in [`BATCH_ENV`]), so that
//! a signal, an abort or a hang is a failure of the parent test and not a
//! dead test runner: the parent kills a child that exceeds [`CHILD_TIMEOUT`]
//! and reports the seed and the last case it started. With [`BATCH_ENV`]
//! set, a test runs that batch itself instead of spawning children.
//!
//! Invariants checked on every case: the process survives; after any
//! `fmi2OK`/`fmi2Warning` every output is finite; a refused state logs a
//! message naming the refusal and leaves the instance exactly as it was (its
//! outputs and its next step, compared with a twin instance); the library's
//! own check (`awe_fmu::harness::fmu_state`, the cargo-fuzz target) agrees
//! with the FFI; `fmi2FreeInstance` frees in every state. Every blob also
//! goes through the FMI 3.0 ABI (`fmi3DeserializeFMUState` +
//! `fmi3SetFMUState` + `fmi3DoStep` + the array getters +
//! `fmi3FreeInstance`), which must give the same verdict, the same
//! guarantees and the same values as FMI 2.0; so does every parameter case.

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;
/// The parts of this test in `state_fuzz/`: the parent side that runs
/// batches in child processes (`children`), the FMU-state blobs and their
/// child side (`blobs`), the parameters at their limits (`params`).
mod state_fuzz {
    pub(crate) mod blobs;
    pub(crate) mod children;
    pub(crate) mod params;
}
use awe_fmu::model::Model;
use common::*;
use state_fuzz::blobs::*;
use state_fuzz::children::in_children;
use state_fuzz::params::param_child;
use std::time::Duration;

/// Seed of every generated case; printed on failure.
const SEED: u64 = 0x5eed_fa11_2024_0001;
/// Child processes per fuzz test.
const BATCHES: u64 = 4;
/// Wall-clock limit of one child (a batch takes about a second; this is
/// generous for a loaded two-core machine, and bounds a hang).
const CHILD_TIMEOUT: Duration = Duration::from_secs(120);
const BATCH_ENV: &str = "AWE_FMU_FUZZ_BATCH";

#[test]
fn state_blobs_fuzzed_in_child_processes() {
    in_children("state_blobs_fuzzed_in_child_processes", state_child);
}

#[test]
fn extreme_parameters_in_child_processes() {
    in_children("extreme_parameters_in_child_processes", param_child);
}

// ---------------------------------------------------------------------
// Direct regressions of the hostile run, in this process.
// ---------------------------------------------------------------------

/// A blob saved in any state, restored, and the instance freed: never an
/// "Illegal call sequence", never a leak (a freed handle is refused).
#[test]
fn every_saved_state_restores_and_frees() {
    let fmu = Fmu::load();
    let bases = base_states(&fmu);
    let cb = callbacks(800);
    for (name, blob) in &bases {
        let c = fmu.instantiate(&cb);
        assert_eq!(fmu.restore(c, blob), (fmi2OK, Some(fmi2OK)), "{name}");
        assert_eq!(fmu.state_bytes(c), *blob, "{name}: save after restore differs");
        fmu.free(c);
        assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2Error, "{name}: not freed");
    }
    // machine-state code 0 (StartAndEnd) with a valid checksum: refused
    let layout = Model::state_layout();
    let f = layout.iter().find(|f| f.name == "machine_state").unwrap();
    let mut bad = bases[0].1.clone();
    bad[f.offset] = 0;
    reseal(&mut bad);
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.restore(c, &bad).0, fmi2Error);
    let log = take_log(800);
    assert!(log.iter().any(|(_, m)| m.contains("machine state code 0")), "{log:?}");
    assert!(log.iter().all(|(_, m)| !m.contains("Illegal call sequence")), "{log:?}");
    fmu.free(c);
    assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2Error);
    assert!(take_log(800).is_empty());
}

#[test]
fn the_checksum_is_crc32_of_the_payload() {
    let m = Model::new();
    let b = m.save(awe_fmu::machine::State::Instantiated);
    assert_eq!(u32::from_le_bytes(b[16..20].try_into().unwrap()), crc32(&b[HEADER_LEN..]));
    assert_eq!(crc32(b"123456789"), 0xcbf4_3926); // the standard check value
}

#[test]
fn a_step_beyond_the_interval_limit_is_refused_before_any_work() {
    let fmu = Fmu::load();
    let cb = callbacks(810);
    let c = fmu.instantiate(&cb);
    fmu.init(c, None);
    let before = bits(&fmu.reals(c).unwrap());
    assert_eq!(fmu.do_step(c, 0.0, 1e12), fmi2Error);
    let log = take_log(810);
    assert!(log.iter().any(|(_, m)| m.contains("more than 10000 planning intervals")), "{log:?}");
    assert_eq!(bits(&fmu.reals(c).unwrap()), before, "the refused step did work");
    fmu.free(c);
}

/// `sigma_hh = 1e308` through `fmi2SetReal` and `fmi3SetFloat64`: refused by
/// the setter with the bound (`MAX_SIGMA`), the value unchanged; before the
/// bound it was accepted and the first step failed with a non-finite forecast.
#[test]
fn sigma_beyond_its_physical_bound_is_refused_by_both_setters() {
    use planner::config::limits::MAX_SIGMA;
    let fmu = Fmu::load();
    let cb = callbacks(820);
    for (id, name) in [(Id::SigmaHh, "sigma_hh"), (Id::SigmaHt, "sigma_ht"), (Id::SigmaTt, "sigma_tt")] {
        let c = fmu.instantiate(&cb);
        assert_eq!(fmu.setup(c, 0.0, None), fmi2OK);
        assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
        let r = vr(id, 0);
        let before = fmu.get_real(c, r);
        assert_eq!(fmu.set_reals(c, &[r], &[1e308]), fmi2Error, "{name}");
        let log = take_log(820);
        let want = format!("fmi2SetReal: {name} = 1e308 m2/s2 is above its maximum {MAX_SIGMA} m2/s2");
        assert!(log.iter().any(|(_, m)| *m == want), "{log:?}");
        assert_eq!(fmu.get_real(c, r).to_bits(), before.to_bits(), "{name} changed");
        fmu.free(c);
    }
    let c = fmu.instantiate3(821);
    let r = vr(Id::SigmaHt, 0);
    let before = fmu.get_f64(c, &[r], 1).1;
    assert_eq!(fmu.set_f64(c, &[r], &[-1e300]), fmi3Error);
    let log = take_log3(821);
    assert!(
        log.iter().any(|(_, m)| m.contains("sigma_ht = -1e300 m2/s2 is below its minimum -14400 m2/s2")),
        "{log:?}"
    );
    assert_eq!(bits(&fmu.get_f64(c, &[r], 1).1), bits(&before));
    // Within the bounds but not positive semidefinite: refused at
    // initialization (after the reset the refused setter made necessary).
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    assert_eq!(fmu.set_f64(c, &[vr(Id::SigmaHh, 0), r, vr(Id::SigmaTt, 0)], &[1.0, 3.0, 4.0]), fmi3OK);
    let enter = sym!(fmu, fmi3EnterInitializationMode: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> fmi3Status);
    // SAFETY: plain values.
    assert_eq!(unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, fmi3OK);
    assert_eq!(fmu.unit3(c, "fmi3ExitInitializationMode"), fmi3Error);
    let log = take_log3(821);
    assert!(log.iter().any(|(_, m)| m.contains("|sigma_ht| = 3 exceeds sqrt(sigma_hh * sigma_tt) = 2")), "{log:?}");
    fmu.free3(c);
}

/// A state blob whose `sigma_hh` is `f64::MAX`, resealed with a valid
/// checksum: refused by both interfaces with a message naming it, the
/// instance unchanged (still stepping where it was).
#[test]
fn a_state_with_sigma_beyond_its_bound_is_refused_and_changes_nothing() {
    let fmu = Fmu::load();
    let layout = Model::state_layout();
    let field = layout.iter().find(|f| f.name == "real:sigma_hh").expect("sigma_hh is in the state");
    let cb = callbacks(830);
    let c = fmu.instantiate(&cb);
    fmu.init(c, None);
    winds(&fmu, c, 0);
    assert_eq!(fmu.do_step(c, 0.0, TAU), fmi2OK);
    let mut bad = fmu.state_bytes(c);
    bad[field.offset..field.offset + 8].copy_from_slice(&f64::MAX.to_le_bytes());
    reseal(&mut bad);
    let before = bits(&fmu.reals(c).unwrap());
    take_log(830);
    assert_eq!(fmu.restore(c, &bad).0, fmi2Error);
    let log = take_log(830);
    assert!(
        log.iter().any(|(_, m)| m.contains("sigma_hh = 1.7976931348623157e308 m2/s2 is above its maximum")),
        "{log:?}"
    );
    assert_eq!(bits(&fmu.reals(c).unwrap()), before, "a refused state changed the instance");
    assert_eq!(fmu.do_step(c, TAU, TAU), fmi2OK, "the instance goes on");
    fmu.free(c);

    let c = fmu.instantiate3(831);
    fmu.init3(c, None);
    let before = bits(&fmu.reals3(c).unwrap());
    assert_eq!(fmu.restore3(c, &bad).0, fmi3Error);
    let log = take_log3(831);
    assert!(log.iter().any(|(_, m)| m.contains("sigma_hh = 1.7976931348623157e308")), "{log:?}");
    assert_eq!(bits(&fmu.reals3(c).unwrap()), before);
    assert_eq!(fmu.do_step3(c, 0.0, TAU).0, fmi3OK);
    fmu.free3(c);
}

/// One `fmi3DoStep` of 1,000 intervals with the probability-of-improvement
/// planner at horizon 48 and 4629 samples (each within its limit) took 80 s;
/// it is now refused before any work by the step's work bound, with the
/// longest step that fits, which then runs. FMI 2.0 the same.
#[test]
fn a_step_beyond_the_work_limit_is_refused_before_any_work_with_the_step_that_fits() {
    use planner::config::limits::{EPOCH_CELL_SAMPLES, MAX_STEP_WORK};
    let fmu = Fmu::load();
    let set_i32 = sym!(fmu, fmi3SetInt32: Set3<i32>);
    let c = fmu.instantiate3(840);
    let rs = [vr(Id::Horizon, 0), vr(Id::Samples, 0)];
    // SAFETY: two-element arrays.
    assert_eq!(unsafe { set_i32(c, rs.as_ptr(), 2, [48, 4629].as_ptr(), 2) }, fmi3OK);
    assert_eq!(fmu.set_enum(c, vr(Id::Controller, 0), 4), fmi3OK);
    fmu.init3(c, None);
    winds3(&fmu, c);
    let before = bits(&fmu.reals3(c).unwrap());
    let (st, _, last) = fmu.do_step3(c, 0.0, 1000.0 * TAU);
    assert_eq!((st, last), (fmi3Error, 0.0));
    let per_epoch = 48 * GATES as u64 * (4629 + EPOCH_CELL_SAMPLES as u64);
    let fit = MAX_STEP_WORK / per_epoch;
    let log = take_log3(840);
    let want = format!(
        "fmi3DoStep: communicationStepSize = 1.8e6 s runs 1000 planning epochs of {per_epoch} work units each \
         (horizon x operating gates x (samples + 32) = 48 x 18 x 4661): {} exceeds the limit of {MAX_STEP_WORK} \
         per step (MAX_STEP_WORK); split it into communication steps of at most {fit} planning intervals ({} s)",
        1000 * per_epoch,
        fit as f64 * TAU
    );
    assert!(log.iter().any(|(_, m)| *m == want), "{log:?}\n{want}");
    assert_eq!(bits(&fmu.reals3(c).unwrap()), before, "the refused step did work");
    // The instance is Terminated (a refused step); after a reset and the
    // same setup, the shortest budget-sized step (one interval) runs.
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3OK);
    // SAFETY: two-element arrays.
    assert_eq!(unsafe { set_i32(c, rs.as_ptr(), 2, [48, 4629].as_ptr(), 2) }, fmi3OK);
    assert_eq!(fmu.set_enum(c, vr(Id::Controller, 0), 4), fmi3OK);
    fmu.init3(c, None);
    winds3(&fmu, c);
    assert_eq!(fmu.do_step3(c, 0.0, TAU).0, fmi3OK);
    fmu.free3(c);

    // FMI 2.0, at the defaults: a whole 62-day season fits in one step, and
    // the MAX_STEP_INTERVALS step (10,000 intervals) is over the budget.
    let cb = callbacks(841);
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 2), fmi2OK);
    fmu.init(c, None);
    winds(&fmu, c, 0);
    assert_eq!(fmu.do_step(c, 0.0, 10_000.0 * TAU), fmi2Error);
    let log = take_log(841);
    assert!(log.iter().any(|(_, m)| m.contains("MAX_STEP_WORK") && m.contains("fmi2DoStep")), "{log:?}");
    fmu.free(c);
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 2), fmi2OK);
    fmu.init(c, None);
    winds(&fmu, c, 0);
    assert_eq!(fmu.do_step(c, 0.0, 62.0 * 48.0 * TAU), fmi2OK, "{:?}", take_log(841));
    fmu.free(c);
}

fn winds3(fmu: &Fmu, c: C) {
    let w: Vec<f64> = (0..GATES).map(|i| 5.0 + 0.4 * i as f64).collect();
    assert_eq!(fmu.set_f64(c, &[vr(Id::Wind, 0)], &w), fmi3OK);
}
