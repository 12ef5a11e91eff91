//! The seed corpus of the `fmu_state` fuzz target (`fuzz/corpus/fmu_state`)
//! and its replay: every file in the corpus goes through the fuzz target's
//! own function, `awe_fmu::harness::fuzz_state`, in every test run, so that
//! no corpus entry (the seeds or anything a fuzzing run adds) can crash the
//! FMU unnoticed.
//!
//! The seeds (`seed-*.bin`) are valid states from every phase, made here;
//! this test fails when they are not byte-identical to what the FMU writes
//! now (a format change), and regenerates them with
//! `AWE_FMU_WRITE_CORPUS=1 cargo nextest run -p awe-fmu --test fuzz_corpus`.

use awe_fmu::harness::{self, StateOutcome};
use awe_fmu::machine::State;
use awe_fmu::model::Model;
use awe_fmu::variables::{vr, Id, GATES};
use std::path::PathBuf;

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/fmu_state")
}

fn winds(m: &mut Model, k: usize) {
    for i in 0..GATES {
        m.set_real(vr(Id::Wind, i), 4.0 + 0.3 * i as f64 + ((k * 5 + i * 2) % 7) as f64).unwrap();
    }
}

/// `(file name, bytes)` of every seed.
fn seeds() -> Vec<(&'static str, Vec<u8>)> {
    let mut v = Vec::new();
    let mut m = Model::new();
    m.setup_experiment(0.0, Some(48.0 * 1800.0)).unwrap();
    v.push(("seed-instantiated.bin", m.save(State::Instantiated)));
    m.set_integer(vr(Id::Controller, 0), 2).unwrap();
    m.set_integer(vr(Id::Motion, 0), 2).unwrap();
    v.push(("seed-initialization-mode.bin", m.save(State::InitializationMode)));
    m.exit_initialization().unwrap();
    v.push(("seed-running-t0.bin", m.save(State::StepComplete)));
    for k in 0..3 {
        winds(&mut m, k);
        for _ in 0..3 {
            let t = m.time();
            m.do_step(t, 600.0).unwrap();
        }
    }
    v.push(("seed-running-boundary.bin", m.save(State::StepComplete)));
    winds(&mut m, 3);
    let t = m.time();
    m.do_step(t, 600.0).unwrap();
    v.push(("seed-running-mid-interval.bin", m.save(State::StepComplete)));
    v.push(("seed-terminated.bin", m.save(State::Terminated)));
    // With a power table (METHOD.md section 12): the state carries its text
    // and bytes. A bare name, read from a folder of this process alone, so
    // that the seed's bytes do not depend on the process.
    let dir = std::env::temp_dir().join(format!("awe-fmu-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("table.csv"), "v_m_s,150,1000\n0,-1,-1\n5,4,6\n12,60,80\n").unwrap();
    let mut m = Model::new();
    m.setup_experiment(0.0, Some(48.0 * 1800.0)).unwrap();
    m.set_resources(Some(dir.clone()));
    m.set_string(awe_fmu::variables::STRING_BASE, "table.csv").unwrap();
    m.set_integer(vr(Id::Controller, 0), 2).unwrap();
    m.exit_initialization().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    for k in 0..2 {
        winds(&mut m, k);
        let t = m.time();
        m.do_step(t, 1800.0).unwrap();
    }
    v.push(("seed-running-power-table.bin", m.save(State::StepComplete)));
    // The GP-KF forecast (METHOD.md 13.2): the state carries its filter.
    let mut m = Model::new();
    m.setup_experiment(0.0, Some(48.0 * 1800.0)).unwrap();
    m.set_integer(vr(Id::Controller, 0), 2).unwrap();
    m.set_integer(vr(Id::Forecast, 0), 4).unwrap();
    for i in 0..GATES {
        m.set_real(vr(Id::Climatology, i), 5.0 + 0.2 * i as f64).unwrap();
    }
    m.exit_initialization().unwrap();
    for k in 0..3 {
        winds(&mut m, k);
        let t = m.time();
        m.do_step(t, 1800.0).unwrap();
    }
    v.push(("seed-running-gpkf.bin", m.save(State::StepComplete)));
    v
}

/// Asserts that the committed seed `dir/name` holds `bytes` (with
/// `AWE_FMU_WRITE_CORPUS` set, writes it first).
fn seed_is_current(dir: &std::path::Path, name: &str, bytes: &[u8]) {
    let path = dir.join(name);
    if std::env::var_os("AWE_FMU_WRITE_CORPUS").is_some() {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(&path, bytes).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == bytes,
        "{} is stale: run `AWE_FMU_WRITE_CORPUS=1 cargo nextest run -p awe-fmu --test fuzz_corpus`",
        path.display()
    );
}

#[test]
fn seed_corpus_is_current_and_every_corpus_file_replays() {
    let dir = corpus_dir();
    for (name, bytes) in seeds() {
        seed_is_current(&dir, name, &bytes);
        // a seed is a valid state and steps on
        match harness::fmu_state(&bytes) {
            StateOutcome::Accepted { .. } => {}
            StateOutcome::Refused(e) => panic!("{name}: {e}"),
        }
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= seeds().len(), "corpus files missing in {}", dir.display());
    for f in files {
        let bytes = std::fs::read(&f).unwrap();
        println!("{}", f.display());
        harness::fuzz_state(&bytes); // panics on a broken invariant
    }
}

/// The fuzz target's resealing reaches the field validation: a sealed seed
/// with a corrupted field is refused for the field, not the checksum.
#[test]
fn sealing_reaches_the_field_checks() {
    let (_, mut bytes) = seeds().remove(4);
    let f = Model::state_layout().into_iter().find(|f| f.name == "real:tau").unwrap();
    bytes[f.offset..f.offset + 8].copy_from_slice(&5e-324f64.to_le_bytes());
    match harness::fmu_state(&bytes) {
        StateOutcome::Refused(e) => assert!(e.contains("checksum"), "{e}"),
        other => panic!("{other:?}"),
    }
    awe_fmu::model::state::seal(&mut bytes);
    match harness::fmu_state(&bytes) {
        StateOutcome::Refused(e) => assert!(e.contains("tau") && !e.contains("checksum"), "{e}"),
        other => panic!("{other:?}"),
    }
}

#[macro_use]
mod common;

/// Every state corpus file gets the library's verdict through both ABIs:
/// accepted by `fmi2DeSerializeFMUstate` + `fmi2SetFMUstate` and by
/// `fmi3DeserializeFMUState` + `fmi3SetFMUState` exactly when the library
/// (the fuzz target's check) accepts it.
#[test]
fn every_state_corpus_file_gets_the_same_verdict_through_both_abis() {
    use common::*;
    let fmu = Fmu::load();
    let cb = callbacks(710);
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus_dir()).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    for f in files {
        let bytes = std::fs::read(&f).unwrap();
        let accepted = matches!(harness::fmu_state(&bytes), StateOutcome::Accepted { .. });
        let c2 = fmu.instantiate(&cb);
        let c3 = fmu.instantiate3(710);
        let (d2, s2) = fmu.restore(c2, &bytes);
        let (d3, s3) = fmu.restore3(c3, &bytes);
        assert_eq!(d2 == fmi2OK && s2 == Some(fmi2OK), accepted, "{}: FMI 2", f.display());
        assert_eq!(d3 == fmi3OK && s3 == Some(fmi3OK), accepted, "{}: FMI 3", f.display());
        fmu.free(c2);
        fmu.free3(c3);
    }
    take_log(710);
    take_log3(710);
}

fn calls_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/fmi3_calls")
}

/// Call sequences of the `fmi3_calls` target (4 bytes a call, see
/// `awe_fmu::harness::fmi3_calls`): the lifecycle with array reads and
/// writes of the right sizes, then wrong sizes, unknown value references,
/// bad values, steps of every size and state round trips.
fn call_seeds() -> Vec<(&'static str, Vec<u8>)> {
    let lifecycle = vec![
        4, 0, 0, 40, // enter initialization mode, stop at 40 tau
        1, 20, 1, 12, // set wind (right size) to 5.5
        4, 1, 0, 0, // exit initialization mode
        3, 0, 0, 0, // a 60 s step
        0, 20, 1, 0, // get wind
        0, 30, 2, 0, // get two outputs
        7, 36, 1, 0, // get observed
        5, 0, 0, 0, // save and restore the state
        3, 2, 0, 0, // an 1800 s step
        4, 2, 0, 0, // terminate
        0, 23, 1, 0, // get in Terminated
        4, 3, 0, 0, // reset
    ];
    let hostile = vec![
        0, 20, 1, 17, // get wind with nValues 17
        1, 37, 1, 4, // set an unknown value reference
        4, 0, 0, 1, 4, 1, 0, 0, // initialize
        1, 20, 1, 6, // wind -1 with the wrong size
        1, 20, 1, 8, // NaN wind, right size
        3, 5, 0, 0, 3, 6, 0, 0, 3, 7, 0, 0, // negative, NaN and huge steps
        2, 17, 1, 7, // an enumeration set to NaN
        6, 17, 2, 2, // enumerations with nValues 2
        5, 1, 0, 0, // save only
        3, 4, 0, 0, // a zero step
        0, 36, 1, 0, // get observed as Float64
    ];
    vec![("seed-lifecycle.bin", lifecycle), ("seed-hostile.bin", hostile)]
}

#[test]
fn fmi3_call_corpus_is_current_and_replays() {
    let dir = calls_dir();
    for (name, bytes) in call_seeds() {
        seed_is_current(&dir, name, &bytes);
        let out = harness::fmi3_calls(&bytes);
        assert!(out.completed > 0 && out.refused > 0 || name == "seed-lifecycle.bin", "{name}: {out:?}");
        if name == "seed-lifecycle.bin" {
            assert_eq!(out.refused, 0, "{name}: every call of the lifecycle seed completes");
        }
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    for f in files {
        harness::fmi3_calls(&std::fs::read(&f).unwrap()); // panics on a broken invariant
    }
}

/// Seeded, count-bounded random call sequences through the FMI 3.0 ABI.
#[test]
fn random_fmi3_call_sequences() {
    let mut x: u64 = 0x5eed_fa11_2026_0003;
    let mut total = harness::CallsOutcome::default();
    for _ in 0..400 {
        let bytes: Vec<u8> = (0..4 * 48)
            .map(|_| {
                // xorshift64: a fixed, reproducible stream
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        let out = harness::fmi3_calls(&bytes);
        total.completed += out.completed;
        total.refused += out.refused;
        total.freed_in_callback += out.freed_in_callback;
        total.over_budget += out.over_budget;
    }
    println!("{total:?}");
    assert!(total.completed > 1000 && total.refused > 1000, "{total:?}: both outcomes are exercised");
    assert!(total.freed_in_callback > 10, "{total:?}: instances freed from their own logMessage");
    assert!(total.over_budget > 0, "{total:?}: steps over the work bound");
}
