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
    v
}

#[test]
fn seed_corpus_is_current_and_every_corpus_file_replays() {
    let dir = corpus_dir();
    let write = std::env::var_os("AWE_FMU_WRITE_CORPUS").is_some();
    for (name, bytes) in seeds() {
        let path = dir.join(name);
        if write {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_default();
        assert!(
            committed == bytes,
            "{} is stale: run `AWE_FMU_WRITE_CORPUS=1 cargo nextest run -p awe-fmu --test fuzz_corpus`",
            path.display()
        );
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
