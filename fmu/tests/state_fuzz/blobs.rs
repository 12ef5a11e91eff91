//! FMU-state blobs: deterministic randomness and an independent CRC-32,
//! the base states made through the C ABI, the corrupted and random cases
//! built from them, and the child side that runs a batch of them through
//! both ABIs.

use crate::common::*;
use crate::state_fuzz::children::batch;
use crate::{BATCHES, SEED};
use awe_fmu::harness::{self, StateOutcome};
use awe_fmu::model::{FieldKind, Model, StateField, STATE_LEN};
use awe_fmu::variables::{self as var, Ty};

// ---------------------------------------------------------------------
// Deterministic randomness and an independent CRC-32.
// ---------------------------------------------------------------------

/// SplitMix64: small, seedable, good enough to pick mutations.
pub(crate) struct Rng(u64);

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
pub(crate) fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 { (c >> 1) ^ 0xedb8_8320 } else { c >> 1 };
        }
    }
    !c
}

pub(crate) const HEADER_LEN: usize = 20;

pub(crate) fn reseal(b: &mut [u8]) {
    let crc = crc32(&b[HEADER_LEN..]);
    b[16..20].copy_from_slice(&crc.to_le_bytes());
}

// ---------------------------------------------------------------------
// Base states, made through the C ABI.
// ---------------------------------------------------------------------

pub(crate) const TAU: f64 = 1800.0;

pub(crate) fn winds(fmu: &Fmu, c: C, k: usize) {
    let vrs: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
    let w: Vec<f64> = (0..GATES).map(|i| 3.0 + 0.4 * i as f64 + ((k * 7 + i * 3) % 11) as f64 * 0.9).collect();
    assert_eq!(fmu.set_reals(c, &vrs, &w), fmi2OK);
}

/// Valid states from every phase: `(description, bytes)`.
pub(crate) fn base_states(fmu: &Fmu) -> Vec<(&'static str, Vec<u8>)> {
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
    three_intervals_and_a_third(fmu, c);
    out.push(("running mid-interval with a power table, internal EE", fmu.state_bytes(c)));
    fmu.free(c);
    // Under an export limit (METHOD.md 14), cap-blind: the state holds the
    // interval's cap (the run state's cap_kw) besides the input's value.
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 2), fmi2OK);
    assert_eq!(fmu.set_bools(c, &[vr(Id::CapBlind, 0)], &[1]), fmi2OK);
    assert_eq!(fmu.set_reals(c, &[vr(Id::ExportLimit, 0)], &[12.5]), fmi2OK);
    fmu.init(c, None);
    for k in 0..3 {
        winds(fmu, c, k);
        let cap = [30.0, f64::INFINITY, 4.0][k];
        assert_eq!(fmu.set_reals(c, &[vr(Id::ExportLimit, 0)], &[cap]), fmi2OK);
        assert_eq!(fmu.do_step(c, k as f64 * TAU, TAU), fmi2OK);
    }
    winds(fmu, c, 3);
    assert_eq!(fmu.do_step(c, 3.0 * TAU, 600.0), fmi2OK);
    out.push(("running mid-interval under an export limit, cap-blind EE", fmu.state_bytes(c)));
    fmu.free(c);
    // The GP-KF forecast (METHOD.md 13.2): the state holds its filter
    // (`forecast[i]`, before the texts) of FILTER_VALUES numbers.
    let c = fmu.instantiate(&cb);
    assert_eq!(fmu.set_int(c, vr(Id::Controller, 0), 3), fmi2OK);
    assert_eq!(fmu.set_int(c, vr(Id::Forecast, 0), 4), fmi2OK);
    let clim: Vec<u32> = (0..GATES).map(|i| vr(Id::Climatology, i)).collect();
    let m: Vec<f64> = (0..GATES).map(|i| 4.0 + 0.3 * i as f64).collect();
    assert_eq!(fmu.set_reals(c, &clim, &m), fmi2OK);
    fmu.init(c, None);
    three_intervals_and_a_third(fmu, c);
    out.push(("running mid-interval with the gpkf forecast, internal UCB", fmu.state_bytes(c)));
    fmu.free(c);
    for (name, b) in &out {
        let extra = if name.contains("power table") {
            table.to_str().unwrap().len() + TABLE.len()
        } else if name.contains("gpkf") {
            8 * FILTER_VALUES
        } else {
            0
        };
        assert_eq!(b.len(), STATE_LEN + extra, "{name}");
    }
    out
}

/// Flies three whole intervals from t = 0 and 600 s of the fourth.
fn three_intervals_and_a_third(fmu: &Fmu, c: C) {
    for k in 0..3 {
        winds(fmu, c, k);
        assert_eq!(fmu.do_step(c, k as f64 * TAU, TAU), fmi2OK);
    }
    winds(fmu, c, 3);
    assert_eq!(fmu.do_step(c, 3.0 * TAU, 600.0), fmi2OK);
}

/// The base state with the GP-KF forecast.
pub(crate) const WITH_FILTER: usize = 8;
/// Its filter's numbers: `[intervals, m (N), P's upper triangle]` over the
/// 18 operating gates.
const FILTER_VALUES: usize = 1 + GATES + GATES * (GATES + 1) / 2;

/// The offset of the forecast's count (`n_forecast`) in every state (a
/// fixed field), with the filter's numbers after it.
fn forecast_offset(layout: &[StateField]) -> usize {
    layout.iter().find(|f| f.name == "n_forecast").expect("the state has the forecast's count").offset
}

/// The power table of the base state that has one: negative in light wind,
/// rising with height.
pub(crate) const TABLE: &str = "v_m_s,150,500,1000\n0,-1,-1,-1\n4,2,3,4\n9,25,32,40\n12,55,66,80\n40,55,66,80\n";
/// The base state with a power table.
pub(crate) const WITH_TABLE: usize = 6;

/// The reference state every case starts from (and returns to when refused).
pub(crate) const REFERENCE: usize = 5;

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
    /// `len` bytes at `offset` set to `value`'s first ones and resealed (the
    /// fields of a base whose layout is not the reference's: the filter).
    At { offset: usize, len: usize, value: u64 },
    /// The byte `back` bytes before the end set to `value` and resealed
    /// (the texts and the power table at the end of a state).
    Poke { back: usize, value: u8 },
}

#[derive(Debug, Clone)]
pub(crate) struct Case {
    base: usize,
    m: Mutation,
}

pub(crate) fn values_for(kind: FieldKind, name: &str) -> Vec<u64> {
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

pub(crate) fn cases(layout: &[StateField], n_bases: usize) -> Vec<Case> {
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
    // the GP-KF filter's numbers (finite, whole counts, variances >= 0,
    // the count of observed intervals) and their count, behind a valid
    // checksum; and flips anywhere in them
    let at = forecast_offset(layout);
    assert_eq!(n_bases, WITH_FILTER + 1, "the filter's base is the last");
    for value in [0, 1, FILTER_VALUES as u64 - 1, FILTER_VALUES as u64 + 1, u32::MAX as u64] {
        v.push(Case { base: WITH_FILTER, m: Mutation::At { offset: at, len: 4, value } });
    }
    for i in 0..FILTER_VALUES {
        for value in values_for(FieldKind::F64, "forecast").into_iter().chain([0.0f64.to_bits(), 3.5f64.to_bits()]) {
            if i % 7 == 0 || i < 2 + GATES {
                v.push(Case { base: WITH_FILTER, m: Mutation::At { offset: at + 4 + 8 * i, len: 8, value } });
            }
        }
    }
    for _ in 0..40 {
        let byte = at + rng.below(4 + 8 * FILTER_VALUES);
        v.push(Case { base: WITH_FILTER, m: Mutation::Flip { byte, bit: rng.below(8) as u8 } });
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

pub(crate) fn apply(case: &Case, bases: &[(&str, Vec<u8>)], layout: &[StateField]) -> Vec<u8> {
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
        Mutation::At { offset, len, value } => {
            let mut b = base.clone();
            b[offset..offset + len].copy_from_slice(&value.to_le_bytes()[..len]);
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

pub(crate) fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Asserts every output readable and finite (after an `fmi2OK` step).
pub(crate) fn assert_outputs_finite(fmu: &Fmu, c: C, what: &str) {
    let reals = fmu.reals(c).unwrap_or_else(|s| panic!("{what}: fmi2GetReal returned {s:?}"));
    for s in var::scalars() {
        // The export limit's input may hold +inf (none, METHOD.md 14).
        if s.spec.ty == Ty::Real && s.spec.id != Id::ExportLimit {
            let x = reals[s.vr as usize];
            assert!(x.is_finite(), "{what}: {} = {x} after fmi2OK", s.name);
        }
    }
    fmu.ints_and_bools(c).unwrap_or_else(|s| panic!("{what}: integer/boolean getters returned {s:?}"));
}

/// Steps an accepted state as an importer would, checking outputs after each OK.
pub(crate) fn step_on(fmu: &Fmu, c: C, what: &str) {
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
pub(crate) fn state_child() {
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
                    assert!(reals_valid(&reals), "{what}: an accepted state has a non-finite value");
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
pub(crate) fn fmi3_case(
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
pub(crate) fn step_on3(fmu: &Fmu, c: C, what: &str) {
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
                assert!(reals_valid(&reals), "{what}: a non-finite output after fmi3OK");
            }
            _ => return,
        }
        t += h;
    }
}
