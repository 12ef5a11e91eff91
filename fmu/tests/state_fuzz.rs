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
use awe_fmu::harness::{self, StateOutcome};
use awe_fmu::model::{FieldKind, Model, StateField, STATE_LEN};
use awe_fmu::variables::{self as var, Causality, Ty};
use common::*;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Seed of every generated case; printed on failure.
const SEED: u64 = 0x5eed_fa11_2024_0001;
/// Child processes per fuzz test.
const BATCHES: u64 = 4;
/// Wall-clock limit of one child (a batch takes about a second; this is
/// generous for a loaded two-core machine, and bounds a hang).
const CHILD_TIMEOUT: Duration = Duration::from_secs(120);
const BATCH_ENV: &str = "AWE_FMU_FUZZ_BATCH";

// ---------------------------------------------------------------------
// The parent side: run the batches in children with a timeout.
// ---------------------------------------------------------------------

/// Runs `test` (this test's own name) in [`BATCHES`] child processes, or,
/// inside a child, runs `body` on its batch.
fn in_children(test: &str, body: fn()) {
    if std::env::var_os(BATCH_ENV).is_some() {
        body();
    } else {
        run_children(test);
    }
}

fn run_children(child_test: &str) {
    let exe = std::env::current_exe().unwrap();
    let dir = std::env::temp_dir();
    let mut running = Vec::new();
    for b in 0..BATCHES {
        let out = dir.join(format!("awe-fmu-fuzz-{}-{child_test}-{b}.log", std::process::id()));
        let file = std::fs::File::create(&out).unwrap();
        let child = Command::new(&exe)
            .args(["--exact", child_test, "--nocapture", "--test-threads", "1"])
            .env(BATCH_ENV, b.to_string())
            .stdin(Stdio::null())
            .stdout(file.try_clone().unwrap())
            .stderr(file)
            .spawn()
            .unwrap();
        running.push((b, child, out, Instant::now()));
    }
    let mut failures = Vec::new();
    for (b, mut child, out, started) in running {
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if started.elapsed() > CHILD_TIMEOUT {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut log = String::new();
        std::fs::File::open(&out).unwrap().read_to_string(&mut log).unwrap();
        let _ = std::fs::remove_file(&out);
        let last_case = log.lines().rfind(|l| l.starts_with("case ")).unwrap_or("(none)").to_string();
        let ran = log.lines().filter(|l| l.starts_with("case ")).count();
        match status {
            Some(s) if s.success() && log.contains("1 passed") && ran > 0 => {}
            Some(s) => failures.push(format!(
                "batch {b} (seed {SEED:#x}): child exited with {s} after {ran} cases; last case started: {last_case}\n{}",
                tail(&log)
            )),
            None => failures.push(format!(
                "batch {b} (seed {SEED:#x}): child killed after {CHILD_TIMEOUT:?} (hang); last case started: {last_case}"
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

fn tail(log: &str) -> String {
    let lines: Vec<&str> = log.lines().collect();
    lines[lines.len().saturating_sub(40)..].join("\n")
}

fn batch() -> u64 {
    std::env::var(BATCH_ENV).ok().and_then(|s| s.parse().ok()).unwrap_or(0)
}

#[test]
fn state_blobs_fuzzed_in_child_processes() {
    in_children("state_blobs_fuzzed_in_child_processes", state_child);
}

#[test]
fn extreme_parameters_in_child_processes() {
    in_children("extreme_parameters_in_child_processes", param_child);
}

// ---------------------------------------------------------------------
// Deterministic randomness and an independent CRC-32.
// ---------------------------------------------------------------------

/// SplitMix64: small, seedable, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// CRC-32 (IEEE 802.3, reflected, as zlib), bit by bit: written here
/// independently of the crate so that a change of the algorithm is caught.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 { (c >> 1) ^ 0xedb8_8320 } else { c >> 1 };
        }
    }
    !c
}

const HEADER_LEN: usize = 20;

fn reseal(b: &mut [u8]) {
    let crc = crc32(&b[HEADER_LEN..]);
    b[16..20].copy_from_slice(&crc.to_le_bytes());
}

// ---------------------------------------------------------------------
// Base states, made through the C ABI.
// ---------------------------------------------------------------------

const TAU: f64 = 1800.0;

fn winds(fmu: &Fmu, c: C, k: usize) {
    let vrs: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
    let w: Vec<f64> = (0..GATES).map(|i| 3.0 + 0.4 * i as f64 + ((k * 7 + i * 3) % 11) as f64 * 0.9).collect();
    assert_eq!(fmu.set_reals(c, &vrs, &w), fmi2OK);
}

/// Valid states from every phase: `(description, bytes)`.
fn base_states(fmu: &Fmu) -> Vec<(&'static str, Vec<u8>)> {
    let cb = callbacks(900);
    let mut out = Vec::new();
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.setup(c, 0.0, Some(40.0 * TAU)), fmi2OK);
    out.push(("instantiated", fmu.state_bytes(c)));
    assert_eq!(fmu.set_int(c, vr(Id::Sensor, 0), 3), fmi2OK);
    assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
    out.push(("initialization mode", fmu.state_bytes(c)));
    assert_eq!(fmu.unit(c, "fmi2ExitInitializationMode"), fmi2OK);
    out.push(("running at t0, external", fmu.state_bytes(c)));
    for k in 0..2 {
        winds(fmu, c, k);
        assert_eq!(fmu.set_reals(c, &[vr(Id::Setpoint, 0)], &[150.0 + 100.0 * k as f64]), fmi2OK);
        for j in 0..3 {
            assert_eq!(fmu.do_step(c, (3 * k + j) as f64 * 600.0, 600.0), fmi2OK);
        }
    }
    out.push(("running at a boundary, external", fmu.state_bytes(c)));
    assert_eq!(fmu.unit(c, "fmi2Terminate"), fmi2OK);
    out.push(("terminated", fmu.state_bytes(c)));
    fmu.free(c);
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 2), fmi2OK);
    assert_eq!(fmu.set_int(c, vr(Id::Motion, 0), 2), fmi2OK);
    fmu.init(c, None);
    for k in 0..3 {
        winds(fmu, c, k);
        for j in 0..3 {
            assert_eq!(fmu.do_step(c, (3 * k + j) as f64 * 600.0, 600.0), fmi2OK);
        }
    }
    winds(fmu, c, 3);
    assert_eq!(fmu.do_step(c, 9.0 * 600.0, 600.0), fmi2OK);
    out.push(("running mid-interval, internal EE, ramp", fmu.state_bytes(c)));
    fmu.free(c);
    // With a power table (METHOD.md section 12): the state holds the text
    // of `power_table` and the table's bytes after the fixed fields.
    let table = std::env::temp_dir().join(format!("awe-fmu-fuzz-{}-{}.csv", std::process::id(), batch()));
    std::fs::write(&table, TABLE).unwrap();
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_string(c, awe_fmu::variables::STRING_BASE, table.to_str().unwrap()), fmi2OK);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 2), fmi2OK);
    fmu.init(c, None);
    std::fs::remove_file(&table).unwrap();
    for k in 0..3 {
        winds(fmu, c, k);
        assert_eq!(fmu.do_step(c, k as f64 * TAU, TAU), fmi2OK);
    }
    winds(fmu, c, 3);
    assert_eq!(fmu.do_step(c, 3.0 * TAU, 600.0), fmi2OK);
    out.push(("running mid-interval with a power table, internal EE", fmu.state_bytes(c)));
    fmu.free(c);
    for (name, b) in &out {
        let extra = if name.contains("power table") { table.to_str().unwrap().len() + TABLE.len() } else { 0 };
        assert_eq!(b.len(), STATE_LEN + extra, "{name}");
    }
    out
}

/// The power table of the base state that has one: negative in light wind,
/// rising with height.
const TABLE: &str = "v_m_s,150,500,1000\n0,-1,-1,-1\n4,2,3,4\n9,25,32,40\n12,55,66,80\n40,55,66,80\n";
/// The base state with a power table.
const WITH_TABLE: usize = 6;

/// The reference state every case starts from (and returns to when refused).
const REFERENCE: usize = 5;

// ---------------------------------------------------------------------
// The cases.
// ---------------------------------------------------------------------

#[derive(Debug, Clone)]
enum Mutation {
    /// One bit flipped (the checksum must catch it).
    Flip { byte: usize, bit: u8 },
    /// Several bits flipped at random places.
    Flips { seed: u64, n: usize },
    /// The first `len` bytes only.
    Truncate { len: usize },
    /// `n` bytes appended (`fill` 0..=255, or 256: random).
    Extend { n: usize, fill: u16 },
    /// Random bytes of length `len`.
    Random { len: usize, seed: u64 },
    /// Random payload behind a valid header and checksum.
    RandomSealed { seed: u64 },
    /// One field set to `value` (its little-endian bytes) and resealed.
    Field { field: usize, value: u64 },
    /// The byte `back` bytes before the end set to `value` and resealed
    /// (the texts and the power table at the end of a state).
    Poke { back: usize, value: u8 },
}

#[derive(Debug, Clone)]
struct Case {
    base: usize,
    m: Mutation,
}

fn values_for(kind: FieldKind, name: &str) -> Vec<u64> {
    match kind {
        FieldKind::F64 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e15, 5e-324, -1.0]
            .iter()
            .map(|x| x.to_bits())
            .collect(),
        FieldKind::U64 => vec![0, 1, 1 << 63, (1 << 31) - 1, u64::MAX],
        FieldKind::I32 => [0i32, -1, i32::MIN, i32::MIN | 3, i32::MAX].iter().map(|&x| x as u32 as u64).collect(),
        FieldKind::U32 => vec![0, 1 << 31, u32::MAX as u64],
        FieldKind::U8 if name == "machine_state" => (0..=8).chain([255]).collect(),
        FieldKind::U8 | FieldKind::Bool => vec![0, 1, 2, 255],
        FieldKind::Bytes(_) => vec![],
    }
}

fn cases(layout: &[StateField], n_bases: usize) -> Vec<Case> {
    let mut rng = Rng(SEED);
    let mut v = Vec::new();
    // every bit of the header, and of the state header fields
    for byte in 0..HEADER_LEN + 10 {
        for bit in 0..8 {
            v.push(Case { base: REFERENCE, m: Mutation::Flip { byte, bit } });
        }
    }
    // one bit in every field of the reference state, and random ones elsewhere
    for f in layout.iter().filter(|f| !f.kind.is_empty()) {
        let byte = f.offset + rng.below(f.kind.len());
        v.push(Case { base: REFERENCE, m: Mutation::Flip { byte, bit: rng.below(8) as u8 } });
    }
    for _ in 0..300 {
        v.push(Case {
            base: rng.below(n_bases),
            m: Mutation::Flip { byte: rng.below(STATE_LEN), bit: rng.below(8) as u8 },
        });
    }
    for _ in 0..150 {
        let n = 2 + rng.below(15);
        v.push(Case { base: rng.below(n_bases), m: Mutation::Flips { seed: rng.next(), n } });
    }
    // truncations: every length class (empty, inside the header, at each field boundary, one short)
    let mut lens: Vec<usize> = (0..=HEADER_LEN + 1).collect();
    lens.extend(layout.iter().map(|f| f.offset).step_by(5));
    lens.extend([STATE_LEN - 8, STATE_LEN - 1]);
    for len in lens {
        v.push(Case { base: REFERENCE, m: Mutation::Truncate { len } });
    }
    for n in [1, 7, 8, 64, 4096] {
        for fill in [0, 255, 256] {
            v.push(Case { base: REFERENCE, m: Mutation::Extend { n, fill } });
        }
    }
    for len in [0, 1, 5, HEADER_LEN, STATE_LEN - 1, STATE_LEN, STATE_LEN + 1, 2 * STATE_LEN] {
        for _ in 0..4 {
            v.push(Case { base: 0, m: Mutation::Random { len, seed: rng.next() } });
        }
    }
    for _ in 0..60 {
        v.push(Case { base: rng.below(n_bases), m: Mutation::RandomSealed { seed: rng.next() } });
    }
    // the power table's state: flips anywhere in it (the checksum), and its
    // last bytes (lengths, path, table) edited behind a valid checksum
    for _ in 0..60 {
        v.push(Case {
            base: WITH_TABLE,
            m: Mutation::Flip { byte: STATE_LEN + rng.below(TABLE.len()), bit: rng.below(8) as u8 },
        });
    }
    let tail = TABLE.len() + 80;
    for _ in 0..120 {
        let value = [b'0', b'9', b',', b'\n', b'-', b'x', 0, 0xff, b'.', b'e'][rng.below(10)];
        v.push(Case { base: WITH_TABLE, m: Mutation::Poke { back: 1 + rng.below(tail), value } });
    }
    for len in [STATE_LEN, STATE_LEN + 4, STATE_LEN + TABLE.len()] {
        v.push(Case { base: WITH_TABLE, m: Mutation::Truncate { len } });
    }
    // field-aware: every field of the reference state at every special value;
    // every third field of the other bases
    for base in 0..n_bases {
        for (i, f) in layout.iter().enumerate() {
            if matches!(f.name.as_str(), "magic" | "version" | "length" | "checksum") {
                continue;
            }
            if base != REFERENCE && i % 3 != base % 3 {
                continue;
            }
            for value in values_for(f.kind, &f.name) {
                v.push(Case { base, m: Mutation::Field { field: i, value } });
            }
        }
    }
    v
}

fn apply(case: &Case, bases: &[(&str, Vec<u8>)], layout: &[StateField]) -> Vec<u8> {
    let base = &bases[case.base].1;
    match case.m {
        Mutation::Flip { byte, bit } => {
            let mut b = base.clone();
            b[byte] ^= 1 << bit;
            b
        }
        Mutation::Flips { seed, n } => {
            let mut rng = Rng(seed);
            let mut b = base.clone();
            for _ in 0..n {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            b
        }
        Mutation::Truncate { len } => base[..len].to_vec(),
        Mutation::Extend { n, fill } => {
            let mut rng = Rng(n as u64);
            let mut b = base.clone();
            b.extend((0..n).map(|_| if fill == 256 { rng.next() as u8 } else { fill as u8 }));
            b
        }
        Mutation::Random { len, seed } => {
            let mut rng = Rng(seed);
            (0..len).map(|_| rng.next() as u8).collect()
        }
        Mutation::RandomSealed { seed } => {
            let mut rng = Rng(seed);
            let mut b = base.clone();
            b[HEADER_LEN..].iter_mut().for_each(|x| *x = rng.next() as u8);
            reseal(&mut b);
            b
        }
        Mutation::Poke { back, value } => {
            let mut b = base.clone();
            let at = b.len() - back;
            b[at] = value;
            reseal(&mut b);
            b
        }
        Mutation::Field { field, value } => {
            let f = &layout[field];
            let mut b = base.clone();
            let n = f.kind.len();
            b[f.offset..f.offset + n].copy_from_slice(&value.to_le_bytes()[..n]);
            reseal(&mut b);
            b
        }
    }
}

// ---------------------------------------------------------------------
// The child side.
// ---------------------------------------------------------------------

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Asserts every output readable and finite (after an `fmi2OK` step).
fn assert_outputs_finite(fmu: &Fmu, c: C, what: &str) {
    let reals = fmu.reals(c).unwrap_or_else(|s| panic!("{what}: fmi2GetReal returned {s:?}"));
    for s in var::scalars() {
        if s.spec.ty == Ty::Real {
            let x = reals[s.vr as usize];
            assert!(x.is_finite(), "{what}: {} = {x} after fmi2OK", s.name);
        }
    }
    fmu.ints_and_bools(c).unwrap_or_else(|s| panic!("{what}: integer/boolean getters returned {s:?}"));
}

/// Steps an accepted state as an importer would, checking outputs after each OK.
fn step_on(fmu: &Fmu, c: C, what: &str) {
    let Some(t) = fmu.time(c) else { return };
    let tau = fmu.get_real(c, vr(Id::Tau, 0));
    let mut t = t;
    for h in [tau / 3.0, tau] {
        match fmu.do_step(c, t, h) {
            fmi2OK | fmi2Warning => assert_outputs_finite(fmu, c, what),
            _ => return,
        }
        t += h;
    }
}

/// One batch of corrupted states (a child of `state_blobs_fuzzed_in_child_processes`).
fn state_child() {
    let fmu = Fmu::load();
    let bases = base_states(&fmu);
    let layout = Model::state_layout();
    let all = cases(&layout, bases.len());
    let b = batch();
    let reference = &bases[REFERENCE].1;
    let (mut accepted, mut refused) = (0, 0);
    for (idx, case) in all.iter().enumerate().filter(|(i, _)| *i as u64 % BATCHES == b) {
        let what = match &case.m {
            Mutation::Field { field, value } => {
                format!("{} field {} = {value:#x}", bases[case.base].0, layout[*field].name)
            }
            m => format!("{} {m:?}", bases[case.base].0),
        };
        println!("case {idx} (seed {SEED:#x}): {what}");
        let blob = apply(case, &bases, &layout);
        // the library's own check, as the cargo-fuzz target runs it
        let lib = harness::fmu_state(&blob);
        let env = 1000 + idx;
        let cb = callbacks(env);
        let a = fmu.instantiate(&cb);
        let twin = fmu.instantiate(&cb);
        for c in [a, twin] {
            assert_eq!(fmu.restore(c, reference), (fmi2OK, Some(fmi2OK)), "{what}: the reference state");
        }
        let before = bits(&fmu.reals(a).unwrap());
        let (de, set) = fmu.restore(a, &blob);
        let ok = de == fmi2OK && set == Some(fmi2OK);
        assert_eq!(
            ok,
            matches!(lib, StateOutcome::Accepted { .. }),
            "{what}: FFI {de:?}/{set:?} but the library {lib:?}"
        );
        if let Mutation::Flip { .. } = case.m {
            assert!(!ok, "{what}: a single bit flip was accepted");
        }
        if ok {
            accepted += 1;
            // readable in every saved state but Instantiated
            if bases[case.base].0 != "instantiated" || fmu.time(a).is_some() {
                if let Ok(reals) = fmu.reals(a) {
                    assert!(reals.iter().all(|x| x.is_finite()), "{what}: an accepted state has a non-finite value");
                }
            }
            step_on(&fmu, a, &what);
        } else {
            refused += 1;
            let log = take_log(env);
            assert!(
                log.iter()
                    .any(|(s, m)| *s == fmi2Error
                        && m.contains("fmi2DeSerializeFMUstate: serialized FMU state refused: ")),
                "{what}: no refusal message in {log:?}"
            );
            // unchanged: outputs now, and the next step, bit for bit as the twin's
            assert_eq!(bits(&fmu.reals(a).unwrap()), before, "{what}: a refused state changed the outputs");
            let t = fmu.time(a).expect("the reference state is running");
            assert_eq!(fmu.do_step(a, t, 600.0), fmi2OK, "{what}: the instance cannot step after a refusal");
            assert_eq!(fmu.do_step(twin, t, 600.0), fmi2OK);
            assert_eq!(bits(&fmu.reals(a).unwrap()), bits(&fmu.reals(twin).unwrap()), "{what}: the next step differs");
        }
        fmi3_case(&fmu, env, &what, reference, &blob, ok, |fmu| {
            // what the FMI 2.0 instances hold now: `a` after the blob (and
            // its steps), `twin` after the reference and one 600 s step
            (fmu.reals(a).ok().map(|v| bits(&v)), bits(&fmu.reals(twin).unwrap()))
        });
        for c in [a, twin] {
            fmu.free(c);
            // freed: the handle is no longer a live instance
            assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2Error, "{what}: fmi2FreeInstance did not free");
        }
        take_log(env);
    }
    println!("batch {b}: {accepted} accepted, {refused} refused");
    assert!(refused > 0 && accepted > 0, "every batch has cases of both outcomes");
}

/// The FMI 3.0 half of a state case: `blob` through an FMI 3.0 instance
/// restored to `reference` first; `ok` is the FMI 2.0 verdict, and `fmi2`
/// gives the FMI 2.0 values to compare with (see the call).
fn fmi3_case(
    fmu: &Fmu,
    env: usize,
    what: &str,
    reference: &[u8],
    blob: &[u8],
    ok: bool,
    fmi2: impl Fn(&Fmu) -> (Option<Vec<u64>>, Vec<u64>),
) {
    let c = fmu.instantiate3(env);
    assert_eq!(fmu.restore3(c, reference), (fmi3OK, Some(fmi3OK)), "{what}: FMI 3, the reference state");
    let before = bits(&fmu.reals3(c).unwrap());
    let (de, set) = fmu.restore3(c, blob);
    let ok3 = de == fmi3OK && set == Some(fmi3OK);
    assert_eq!(ok3, ok, "{what}: FMI 3 {de:?}/{set:?} disagrees with FMI 2");
    if ok3 {
        step_on3(fmu, c, what);
        let (a2, _) = fmi2(fmu);
        assert_eq!(fmu.reals3(c).ok().map(|v| bits(&v)), a2, "{what}: FMI 3 and FMI 2 differ after the accepted state");
    } else {
        let log = take_log3(env);
        assert!(
            log.iter()
                .any(|(s, m)| *s == fmi3Error && m.contains("fmi3DeserializeFMUState: serialized FMU state refused: ")),
            "{what}: no FMI 3 refusal message in {log:?}"
        );
        assert_eq!(bits(&fmu.reals3(c).unwrap()), before, "{what}: a refused state changed the FMI 3 outputs");
        let t = fmu.get_f64(c, &[awe_fmu::variables::TIME_VR], 1).1[0];
        assert_eq!(fmu.do_step3(c, t, 600.0).0, fmi3OK, "{what}: FMI 3 cannot step after a refusal");
        assert_eq!(bits(&fmu.reals3(c).unwrap()), fmi2(fmu).1, "{what}: the FMI 3 step differs from FMI 2's twin");
    }
    fmu.free3(c);
    assert_eq!(fmu.unit3(c, "fmi3Reset"), fmi3Error, "{what}: fmi3FreeInstance did not free");
    take_log3(env);
}

/// [`step_on`] through FMI 3.0: `fmi3DoStep`'s flags and last successful
/// time checked after each OK, and every output finite.
fn step_on3(fmu: &Fmu, c: C, what: &str) {
    let (s, t) = fmu.get_f64(c, &[awe_fmu::variables::TIME_VR], 1);
    if s != fmi3OK {
        return;
    }
    let tau = fmu.get_f64(c, &[vr(Id::Tau, 0)], 1).1[0];
    let mut t = t[0];
    for h in [tau / 3.0, tau] {
        match fmu.do_step3(c, t, h) {
            (fmi3OK | fmi3Warning, flags, last) => {
                assert_eq!(flags, [false; 3], "{what}: fmi3DoStep asked for events, termination or returned early");
                assert_eq!(last, fmu.get_f64(c, &[awe_fmu::variables::TIME_VR], 1).1[0], "{what}: lastSuccessfulTime");
                let reals = fmu.reals3(c).unwrap_or_else(|s| panic!("{what}: fmi3GetFloat64 returned {s:?}"));
                assert!(reals.iter().all(|x| x.is_finite()), "{what}: a non-finite output after fmi3OK");
            }
            _ => return,
        }
        t += h;
    }
}

// ---------------------------------------------------------------------
// Parameters at, just inside and just outside their limits.
// ---------------------------------------------------------------------

#[derive(Debug, Clone)]
struct ParamCase {
    /// `(name, value reference, value)`; Integer values are whole numbers.
    set: Vec<(String, u32, f64)>,
    /// Whether setting the last value must be refused (it is outside the table's bounds).
    outside: bool,
    /// Whether initialization must succeed.
    must_init: bool,
}

/// The next value up or down: an ulp for Reals, 1 for Integers.
type Nudge = fn(f64) -> f64;

fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

fn param_cases() -> Vec<ParamCase> {
    let mut v = Vec::new();
    for s in var::scalars().iter().filter(|s| s.spec.causality == Causality::Parameter) {
        if s.element > 1 && s.element + 1 != s.spec.count {
            continue; // first, second and last gate height only
        }
        let int = s.spec.ty != Ty::Real;
        let (up, down): (Nudge, Nudge) = if int { (|x| x + 1.0, |x| x - 1.0) } else { (next_up, next_down) };
        let mut one = |x: f64, outside: bool| {
            v.push(ParamCase { set: vec![(s.name.clone(), s.vr, x)], outside, must_init: false });
        };
        if let Some(m) = s.spec.min {
            one(m, false);
            one(up(m), false);
            one(down(m), true);
        }
        if let Some(m) = s.spec.max {
            one(m, false);
            one(down(m), false);
            one(up(m), true);
        }
        for x in [1e-300, 1e300, -1e300] {
            let outside = s.spec.min.is_some_and(|m| x < m) || s.spec.max.is_some_and(|m| x > m);
            if !int {
                one(x, outside);
            }
        }
    }
    let p = |name: &str, x: f64| -> (String, u32, f64) {
        let s = var::scalars().iter().find(|s| s.name == name).unwrap_or_else(|| panic!("{name}"));
        (name.to_string(), s.vr, x)
    };
    use planner::config::limits::*;
    let ok = |set: Vec<(String, u32, f64)>| ParamCase { set, outside: false, must_init: true };
    // combinations that must initialize and then stay finite at the highest wind
    v.push(ok(vec![p("k1", MAX_K), p("k2", MAX_K), p("k3", MAX_K), p("v_r", MAX_SPEED_M_S)]));
    v.push(ok(vec![p("k1", MAX_K), p("k3", MAX_K), p("v_r", MAX_SPEED_M_S), p("motion", 2.0), p("r_max", MAX_R_MAX)]));
    v.push(ok(vec![p("tau", TAU_S.1), p("r_max", MAX_R_MAX), p("k3", MAX_K), p("controller", 2.0)]));
    v.push(ok(vec![p("tau", TAU_S.0), p("r_max", 1e-12), p("controller", 3.0), p("alpha", 1e-300)]));
    v.push(ok(vec![p("horizon", MAX_HORIZON as f64), p("samples", 1.0), p("controller", 2.0), p("sensor", 1.0)]));
    v.push(ok(vec![p("horizon", 1.0), p("samples", MAX_SAMPLES as f64), p("controller", 4.0)]));
    v.push(ok(vec![
        p("h_min", 0.0),
        p("h_max", MAX_ALTITUDE_M),
        p("h_start", MAX_ALTITUDE_M),
        p("altitude_setpoint", 0.0),
    ]));
    v.push(ok(vec![p("v_cap", 1e-300), p("v_r", 1e-300), p("controller", 2.0), p("sensor", 3.0)]));
    v.push(ok(vec![p("sigma_hh", 0.0), p("sigma_ht", 0.0), p("sigma_tt", 0.0), p("controller", 2.0)]));
    // the largest forecast the work limit allows: refused one sample above it
    let samples = MAX_FORECAST_VALUES / (MAX_HORIZON * GATES);
    v.push(ok(vec![p("horizon", MAX_HORIZON as f64), p("samples", samples as f64), p("controller", 2.0)]));
    v.push(ParamCase {
        set: vec![p("horizon", MAX_HORIZON as f64), p("samples", samples as f64 + 1.0)],
        outside: false,
        must_init: false,
    });
    v.push(ParamCase {
        set: vec![p("sigma_hh", 1e300), p("sigma_tt", 1e300), p("controller", 3.0)],
        outside: false,
        must_init: false,
    });
    v
}

/// One batch of extreme parameters (a child of `extreme_parameters_in_child_processes`).
fn param_child() {
    let fmu = Fmu::load();
    let b = batch();
    let (mut initialized, mut refused) = (0, 0);
    for (idx, case) in param_cases().iter().enumerate().filter(|(i, _)| *i as u64 % BATCHES == b) {
        let what = format!("{:?}", case.set);
        println!("case {idx} (seed {SEED:#x}): {what}");
        let env = 5000 + idx;
        let cb = callbacks(env);
        let c = fmu.instantiate(&cb);
        let (mut set_ok, mut init_ok) = (true, false);
        for (i, (name, r, x)) in case.set.iter().enumerate() {
            let st = if *r >= var::INT_BASE { fmu.set_int(c, *r, *x as i32) } else { fmu.set_reals(c, &[*r], &[*x]) };
            let last = i + 1 == case.set.len();
            if last && case.outside {
                assert_eq!(st, fmi2Error, "{what}: a value outside the table's bounds was accepted");
                let log = take_log(env);
                assert!(
                    log.iter().any(|(_, m)| m.contains(name.as_str())),
                    "{what}: message does not name it: {log:?}"
                );
            }
            if st != fmi2OK {
                set_ok = false;
                break;
            }
        }
        if set_ok {
            assert_eq!(fmu.setup(c, 0.0, None), fmi2OK);
            assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
            let st = fmu.unit(c, "fmi2ExitInitializationMode");
            init_ok = st == fmi2OK;
            if case.must_init {
                assert_eq!(st, fmi2OK, "{what}: {:?}", take_log(env));
            }
            if st == fmi2OK {
                initialized += 1;
                assert_outputs_finite(&fmu, c, &what);
                let h_max = fmu.get_real(c, vr(Id::HMax, 0));
                let _ = fmu.set_reals(c, &[vr(Id::Setpoint, 0)], &[h_max]);
                let vrs: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
                let top = planner::config::limits::MAX_SPEED_M_S;
                for pattern in 0..3 {
                    let w: Vec<f64> =
                        (0..GATES).map(|i| [top, 0.0, if i % 2 == 0 { top } else { 0.0 }][pattern]).collect();
                    if fmu.set_reals(c, &vrs, &w) != fmi2OK {
                        break;
                    }
                    step_on(&fmu, c, &what);
                    if fmu.time(c).is_none() {
                        break;
                    }
                }
            } else {
                refused += 1;
                let log = take_log(env);
                assert!(
                    log.iter().any(|(s, m)| *s == fmi2Error && m.contains("fmi2ExitInitializationMode")),
                    "{what}: {log:?}"
                );
            }
        } else {
            refused += 1;
        }
        // the same case through FMI 3.0: the same verdicts and values
        let final2 = fmu.reals(c).ok().map(|v| bits(&v));
        let (set3, init3, final3) = param_case3(&fmu, env, case);
        assert_eq!((set3, init3), (set_ok, init_ok), "{what}: FMI 3 verdicts differ from FMI 2");
        if init_ok {
            assert_eq!(final3, final2, "{what}: FMI 3 values differ from FMI 2");
        }
        fmu.free(c);
        assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2Error, "{what}: fmi2FreeInstance did not free");
        take_log(env);
    }
    println!("batch {b}: {initialized} initialized, {refused} refused");
    assert!(initialized > 0 && refused > 0, "every batch has cases of both outcomes");
}

/// A parameter case through FMI 3.0, as `param_child` runs it through FMI
/// 2.0: the values set with the accessor of each variable's FMI 3 type (a
/// gate height as the whole `gate_height` array with that element changed),
/// initialization, then the same wind patterns. Returns whether every value
/// was accepted, whether the instance initialized (and stepped), and every
/// Float64 value at the end.
fn param_case3(fmu: &Fmu, env: usize, case: &ParamCase) -> (bool, bool, Option<Vec<u64>>) {
    use awe_fmu::variables::{vars3, Fmi3Type};
    let c = fmu.instantiate3(env);
    let set_i32 = sym!(fmu, fmi3SetInt32: Set3<i32>);
    let mut arrays: std::collections::HashMap<u32, Vec<f64>> = std::collections::HashMap::new();
    let mut set_ok = true;
    for (i, (name, r, x)) in case.set.iter().enumerate() {
        let v = vars3().find(|v| (v.vr..v.vr + v.spec.count as u32).contains(r)).expect("every scalar is in a row");
        let st = match v.ty() {
            Fmi3Type::Float64 if v.spec.count > 1 => {
                let a = arrays.entry(v.vr).or_insert_with(|| {
                    var::scalars().iter().filter(|s| s.spec.id == v.spec.id).map(|s| s.start.unwrap()).collect()
                });
                a[(r - v.vr) as usize] = *x;
                fmu.set_f64(c, &[v.vr], a)
            }
            Fmi3Type::Float64 => fmu.set_f64(c, &[*r], &[*x]),
            Fmi3Type::Int32 => {
                let y = *x as i32;
                // SAFETY: one-element arrays.
                unsafe { set_i32(c, r, 1, &y, 1) }
            }
            _ => fmu.set_enum(c, *r, *x as i64),
        };
        if i + 1 == case.set.len() && case.outside {
            assert_eq!(st, fmi3Error, "{name}: FMI 3 accepted a value outside the table's bounds");
            assert!(take_log3(env).iter().any(|(_, m)| m.contains(name.as_str())), "{name}: FMI 3 message");
        }
        if st != fmi3OK {
            set_ok = false;
            break;
        }
    }
    let mut init_ok = false;
    if set_ok {
        let enter =
            sym!(fmu, fmi3EnterInitializationMode: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> fmi3Status);
        // SAFETY: plain values.
        assert_eq!(unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, fmi3OK);
        if fmu.unit3(c, "fmi3ExitInitializationMode") == fmi3OK {
            init_ok = true;
            let h_max = fmu.get_f64(c, &[vr(Id::HMax, 0)], 1).1[0];
            let _ = fmu.set_f64(c, &[vr(Id::Setpoint, 0)], &[h_max]);
            let top = planner::config::limits::MAX_SPEED_M_S;
            for pattern in 0..3 {
                let w: Vec<f64> = (0..GATES).map(|i| [top, 0.0, if i % 2 == 0 { top } else { 0.0 }][pattern]).collect();
                if fmu.set_f64(c, &[vr(Id::Wind, 0)], &w) != fmi3OK {
                    break;
                }
                step_on3(fmu, c, "param case");
            }
        }
    }
    let values = fmu.reals3(c).ok().map(|v| bits(&v));
    fmu.free3(c);
    take_log3(env);
    (set_ok, init_ok, values)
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
