//! The serialized FMU state: framed, checksummed, versioned, pointer-free
//! bytes, and the validation of everything read back. A state blob is
//! untrusted input (importers keep it in files), so [`decode`] refuses
//! anything [`encode`] could not have written for a reachable instance.
//!
//! Layout (little-endian; [`STATE_LEN`] bytes with an empty `power_table`,
//! at most [`MAX_STATE_LEN`] with one):
//!
//! | bytes | field |
//! |---|---|
//! | 0..8 | magic `AWEFMUST` |
//! | 8..12 | format version ([`STATE_VERSION`]) |
//! | 12..16 | total length in bytes |
//! | 16..20 | CRC-32 (IEEE 802.3, as zlib's `crc32`) of bytes 20.. |
//! | 20.. | payload: GUID hash (u64), FMI machine state (u8), model phase (u8), the Real, Integer and Boolean stores (each after its u32 count), the run state, the forecast's state (u32 count, then that many f64: `planner::forecast::RunState::values`, none before initialization and for persistence and shear), the String store (its u32 count, then each text's u32 length and UTF-8 bytes), the power table file's bytes as read at initialization (u32 length, 0 for none, then the bytes) |
//!
//! Checks, in order: the header is complete, magic, version, declared and
//! actual length equal and within [`STATE_LEN`]..=[`MAX_STATE_LEN`], the
//! checksum (before any payload field is read), the GUID, the machine state (only those `fmi2GetFMUstate` can
//! produce, consistent with the phase), the counts, booleans 0 or 1, and then
//! every value against the bounds the setters and the parameters' own
//! validation (`Params::validate`, `Params::check_work` via `Grid::new`) use;
//! every length against its limit and the bytes left, the texts UTF-8, and
//! the power table parsed and checked as a file is (its size, line and
//! column limits: `planner::power::table`), present exactly when running
//! with a non-empty `power_table`, and the forecast's state, of the length
//! its model has (`Forecaster::state_len`), its counts whole, its filter
//! finite with variances `>= 0`, and the GP-KF's count of observed
//! intervals equal to the intervals completed.
//! [`Model::state_layout`] lists every field with its offset, for tools
//! that mutate states on purpose (the fuzz tests).

use super::config::LoadedTable;
use super::config::{check_setpoint, check_time_range};
use super::step::time_tol;
use super::{check_export_limit, Model, Phase, RunState, B_OUT, MAX_ENERGY_KWH, MAX_TIME_OVER_TAU, R_OUT};
use crate::controller::ControllerKind;
use crate::identity;
use crate::lifecycle::State;
use crate::variables::{
    self as var, Causality, Id, Store, Ty, GATES, MAX_STRING_BYTES, N_BOOL, N_INT, N_REAL, N_STRING,
};
use planner::config::limits::{MAX_SPEED_M_S, MAX_TABLE_BYTES, MAX_TABLE_POWER_KW};
use planner::num::Num;

/// Magic bytes at the start of every state.
pub const MAGIC: &[u8; 8] = b"AWEFMUST";
/// Version of the serialized state format; bump on any layout change.
pub const STATE_VERSION: u32 = 5;
/// Bytes before the checksummed payload (magic, version, length, checksum).
pub const HEADER_LEN: usize = 20;
/// Offset of the CRC-32 in the header.
pub const CHECKSUM_OFFSET: usize = 16;
/// Length of the fields every state has (bytes): all but the texts and the table.
const FIXED_LEN: usize =
    HEADER_LEN + 8 + 1 + 1 + 4 + 8 * N_REAL + 4 + 4 * N_INT + 4 + N_BOOL + 8 * 9 + 8 * 5 + 1 + 4 + GATES * (8 + 8 + 1);
/// Length of a serialized state with empty texts, no power table and a
/// forecast without state (bytes): the shortest, and the length of every
/// persistence or shear state with the paper's model.
pub const STATE_LEN: usize = FIXED_LEN + 4 + 4 * N_STRING + 4 + 4;
/// The most numbers a forecast's state holds (`Forecaster::state_len`):
/// the GP-KF's `[intervals, m (N), P's upper triangle (N(N+1)/2)]` over
/// every gate, more than the memory's `1 + 2 N`.
pub const MAX_FORECAST_VALUES: usize = 1 + GATES + GATES * (GATES + 1) / 2;
/// Longest serialized state (bytes): every text at [`MAX_STRING_BYTES`], a
/// power table of `MAX_TABLE_BYTES` and the largest forecast state.
pub const MAX_STATE_LEN: usize =
    STATE_LEN + N_STRING * MAX_STRING_BYTES + MAX_TABLE_BYTES as usize + 8 * MAX_FORECAST_VALUES;

/// How a field of the state is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// Raw bytes of the given length (the magic).
    Bytes(usize),
    /// One byte holding a code.
    U8,
    /// One byte, 0 or 1.
    Bool,
    /// Unsigned 32-bit integer (counts, the header's version and length).
    U32,
    /// Signed 32-bit integer (Integer and Enumeration variables).
    I32,
    /// Unsigned 64-bit integer (interval counts, gate indices, hashes).
    U64,
    /// IEEE 754 double.
    F64,
}

impl FieldKind {
    /// Encoded length in bytes.
    pub fn len(self) -> usize {
        match self {
            FieldKind::Bytes(n) => n,
            FieldKind::U8 | FieldKind::Bool => 1,
            FieldKind::U32 | FieldKind::I32 => 4,
            FieldKind::U64 | FieldKind::F64 => 8,
        }
    }

    /// Whether the encoding is empty (never, except `Bytes(0)`).
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

/// One field of the serialized state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateField {
    /// Name: a header field, `real:NAME`, `int:NAME`, `bool:NAME`, or a
    /// run-state field (`time`, `k`, `wind_sum[3]`, ...).
    pub name: String,
    /// Offset in the state (bytes).
    pub offset: usize,
    /// Encoding.
    pub kind: FieldKind,
}

struct Writer {
    buf: Vec<u8>,
    layout: Option<Vec<StateField>>,
}

impl Writer {
    fn put(&mut self, name: impl FnOnce() -> String, kind: FieldKind, bytes: &[u8]) {
        debug_assert_eq!(bytes.len(), kind.len());
        if let Some(l) = &mut self.layout {
            l.push(StateField { name: name(), offset: self.buf.len(), kind });
        }
        self.buf.extend_from_slice(bytes);
    }
    fn u8(&mut self, name: impl FnOnce() -> String, x: u8) {
        self.put(name, FieldKind::U8, &[x]);
    }
    fn bool(&mut self, name: impl FnOnce() -> String, x: bool) {
        self.put(name, FieldKind::Bool, &[u8::from(x)]);
    }
    fn u32(&mut self, name: impl FnOnce() -> String, x: u32) {
        self.put(name, FieldKind::U32, &x.to_le_bytes());
    }
    fn i32(&mut self, name: impl FnOnce() -> String, x: i32) {
        self.put(name, FieldKind::I32, &x.to_le_bytes());
    }
    fn u64(&mut self, name: impl FnOnce() -> String, x: u64) {
        self.put(name, FieldKind::U64, &x.to_le_bytes());
    }
    fn f64(&mut self, name: impl FnOnce() -> String, x: f64) {
        self.put(name, FieldKind::F64, &x.to_bits().to_le_bytes());
    }
}

/// Hash of the GUID: a state restores only into the FMU that wrote it.
fn guid_hash() -> u64 {
    identity::fnv1a(identity::GUID.as_bytes())
}

fn scalar_name(store: Store, idx: usize) -> &'static str {
    var::lookup(store, store.base() + idx as u32).map_or("?", |s| s.name.as_str())
}

/// The CRC-32 of a state's payload (everything after the header).
pub fn checksum(payload: &[u8]) -> u32 {
    crc32fast::hash(payload)
}

/// Writes a valid header onto `bytes` (magic, version, their own length and
/// the checksum of everything after the header), leaving the payload as it
/// is; shorter inputs are left alone. For fuzzing and tests that mutate
/// fields behind the checksum.
pub fn seal(bytes: &mut [u8]) {
    if bytes.len() < HEADER_LEN {
        return;
    }
    bytes[..8].copy_from_slice(MAGIC);
    bytes[8..12].copy_from_slice(&STATE_VERSION.to_le_bytes());
    let len = u32::try_from(bytes.len()).unwrap_or(u32::MAX);
    bytes[12..16].copy_from_slice(&len.to_le_bytes());
    let crc = checksum(&bytes[HEADER_LEN..]);
    bytes[CHECKSUM_OFFSET..HEADER_LEN].copy_from_slice(&crc.to_le_bytes());
}

/// Writes the state of `m` with the FMI machine state `machine`; with
/// `layout`, also lists every field.
pub(super) fn encode(m: &Model, machine: State, layout: bool) -> (Vec<u8>, Vec<StateField>) {
    let mut w = Writer { buf: Vec::with_capacity(STATE_LEN), layout: layout.then(Vec::new) };
    w.put(|| "magic".into(), FieldKind::Bytes(MAGIC.len()), MAGIC);
    w.u32(|| "version".into(), STATE_VERSION);
    w.u32(|| "length".into(), 0); // sealed below
    w.u32(|| "checksum".into(), 0); // sealed below
    w.u64(|| "guid_hash".into(), guid_hash());
    w.u8(|| "machine_state".into(), machine.code());
    w.u8(
        || "phase".into(),
        match m.phase {
            Phase::Configuring => 0,
            Phase::Running => 1,
        },
    );
    w.u32(|| "n_real".into(), N_REAL as u32);
    for (i, &x) in m.reals.iter().enumerate() {
        w.f64(|| format!("real:{}", scalar_name(Store::Real, i)), x);
    }
    w.u32(|| "n_int".into(), N_INT as u32);
    for (i, &x) in m.ints.iter().enumerate() {
        w.i32(|| format!("int:{}", scalar_name(Store::Int, i)), x);
    }
    w.u32(|| "n_bool".into(), N_BOOL as u32);
    for (i, &x) in m.bools.iter().enumerate() {
        w.bool(|| format!("bool:{}", scalar_name(Store::Bool, i)), x);
    }
    let s = &m.run;
    for (name, x) in [
        ("time", s.time),
        ("start_time", s.start_time),
        ("stop_time", s.stop_time),
        ("altitude_m", s.altitude_m),
        ("move_km", s.move_km),
        ("elapsed", s.elapsed),
        ("interval_energy", s.interval_energy),
        ("energy_done", s.energy_done),
        ("cap_kw", s.cap_kw),
    ] {
        w.f64(|| name.into(), x);
    }
    for (name, x) in [
        ("k", s.k),
        ("a_prev", s.a_prev as u64),
        ("a_cur", s.a_cur as u64),
        ("planned", s.planned as u64),
        ("moves", s.moves),
    ] {
        w.u64(|| name.into(), x);
    }
    w.bool(|| "open".into(), s.open);
    w.u32(|| "n_gates".into(), GATES as u32);
    for i in 0..GATES {
        w.f64(|| format!("wind_sum[{}]", i + 1), s.wind_sum[i]);
        w.f64(|| format!("wind_first[{}]", i + 1), s.wind_first[i]);
        w.bool(|| format!("wind_const[{}]", i + 1), s.wind_const[i]);
    }
    let forecast = m.cfg.as_ref().map_or_else(Vec::new, |c| c.policy.state_values());
    w.u32(|| "n_forecast".into(), forecast.len() as u32);
    for (i, &x) in forecast.iter().enumerate() {
        w.f64(|| format!("forecast[{i}]"), x);
    }
    w.u32(|| "n_string".into(), N_STRING as u32);
    for (i, x) in m.strings.iter().enumerate() {
        let name = scalar_name(Store::String, i);
        w.u32(|| format!("string_len:{name}"), x.len() as u32);
        w.put(|| format!("string:{name}"), FieldKind::Bytes(x.len()), x.as_bytes());
    }
    let table: &[u8] = m.table.as_ref().map_or(&[], |t| &t.bytes);
    w.u32(|| "table_len".into(), table.len() as u32);
    w.put(|| "table".into(), FieldKind::Bytes(table.len()), table);
    let mut buf = w.buf;
    debug_assert!((STATE_LEN..=MAX_STATE_LEN).contains(&buf.len()));
    seal(&mut buf);
    (buf, w.layout.unwrap_or_default())
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.b.get(self.pos..self.pos + N).ok_or("internal error: read past the end")?;
        self.pos += N;
        Ok(s.try_into().expect("N bytes"))
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take::<1>()?[0])
    }
    fn bool(&mut self, name: impl FnOnce() -> String) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!("boolean `{}` = {x} (must be 0 or 1)", name())),
        }
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn count(&mut self, name: &str, want: usize) -> Result<(), String> {
        let n = self.u32()?;
        if n as usize != want {
            return Err(format!("{name} = {n}, this FMU has {want}"));
        }
        Ok(())
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn index(&mut self, name: &str) -> Result<usize, String> {
        let x = self.u64()?;
        usize::try_from(x).ok().filter(|&i| i < GATES).ok_or_else(|| format!("gate index {name} = {x} is out of range"))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// A u32 length, then that many bytes: at most `limit` and no more than are left.
    fn bytes(&mut self, name: &str, limit: usize) -> Result<&'a [u8], String> {
        let n = self.u32()? as usize;
        let left = self.b.len() - self.pos;
        if n > limit || n > left {
            return Err(format!("{name} has length {n}: above its limit of {limit} bytes or the {left} bytes left"));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
}

/// Reads and validates a state; the message says what was refused.
pub(super) fn decode(bytes: &[u8]) -> Result<(State, Model), String> {
    if bytes.len() < HEADER_LEN {
        return Err(format!("{} bytes, shorter than the {HEADER_LEN}-byte header (truncated)", bytes.len()));
    }
    if &bytes[..8] != MAGIC {
        return Err("not an AweTurbine FMU state (bad magic bytes)".into());
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let version = word(8);
    if version != STATE_VERSION {
        return Err(format!("format version {version}, this FMU reads version {STATE_VERSION}"));
    }
    let declared = word(12) as usize;
    if declared != bytes.len() || !(STATE_LEN..=MAX_STATE_LEN).contains(&bytes.len()) {
        return Err(format!(
            "length {} bytes (header says {declared}), a version {STATE_VERSION} state has {STATE_LEN} to {MAX_STATE_LEN} (truncated, extended or corrupt)",
            bytes.len()
        ));
    }
    let stored = word(CHECKSUM_OFFSET);
    let computed = checksum(&bytes[HEADER_LEN..]);
    if stored != computed {
        return Err(format!("checksum mismatch (stored {stored:08x}, computed {computed:08x}): the bytes are corrupt"));
    }
    let mut r = Reader { b: bytes, pos: HEADER_LEN };
    if r.u64()? != guid_hash() {
        return Err("written by an FMU with another model description (GUID)".into());
    }
    let code = r.u8()?;
    let machine = State::from_code(code)
        .filter(|s| {
            matches!(s, State::Instantiated | State::InitializationMode | State::StepComplete | State::Terminated)
        })
        .ok_or_else(|| format!("machine state code {code} is not a state fmi2GetFMUstate saves"))?;
    let phase = match r.u8()? {
        0 => Phase::Configuring,
        1 => Phase::Running,
        x => return Err(format!("phase code {x} (must be 0 or 1)")),
    };
    let consistent = match phase {
        Phase::Configuring => matches!(machine, State::Instantiated | State::InitializationMode | State::Terminated),
        Phase::Running => matches!(machine, State::StepComplete | State::Terminated),
    };
    if !consistent {
        return Err(format!("machine state {} does not go with the model phase {phase:?}", machine.name()));
    }
    r.count("n_real", N_REAL)?;
    let reals = (0..N_REAL).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
    r.count("n_int", N_INT)?;
    let ints = (0..N_INT).map(|_| r.u32().map(|x| x as i32)).collect::<Result<Vec<_>, _>>()?;
    r.count("n_bool", N_BOOL)?;
    let bools =
        (0..N_BOOL).map(|i| r.bool(|| scalar_name(Store::Bool, i).to_string())).collect::<Result<Vec<_>, _>>()?;
    let mut run = RunState {
        time: r.f64()?,
        start_time: r.f64()?,
        stop_time: r.f64()?,
        altitude_m: r.f64()?,
        move_km: r.f64()?,
        elapsed: r.f64()?,
        interval_energy: r.f64()?,
        energy_done: r.f64()?,
        cap_kw: r.f64()?,
        k: r.u64()?,
        a_prev: r.index("a_prev")?,
        a_cur: r.index("a_cur")?,
        planned: r.index("planned")?,
        moves: r.u64()?,
        open: r.bool(|| "open".into())?,
        ..RunState::default()
    };
    r.count("n_gates", GATES)?;
    for i in 0..GATES {
        run.wind_sum[i] = r.f64()?;
        run.wind_first[i] = r.f64()?;
        run.wind_const[i] = r.bool(|| format!("wind_const[{}]", i + 1))?;
    }
    if r.pos != FIXED_LEN {
        return Err("internal error: state layout and length disagree".into());
    }
    let n_forecast = r.u32()? as usize;
    let left = (bytes.len() - r.pos) / 8;
    if n_forecast > MAX_FORECAST_VALUES || n_forecast > left {
        return Err(format!(
            "the forecast's state has {n_forecast} values: above its limit of {MAX_FORECAST_VALUES} or the {left} values left"
        ));
    }
    let forecast = (0..n_forecast).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
    r.count("n_string", N_STRING)?;
    let mut strings = Vec::with_capacity(N_STRING);
    for i in 0..N_STRING {
        let name = scalar_name(Store::String, i);
        let text = r.bytes(&format!("string `{name}`"), MAX_STRING_BYTES)?;
        let text = std::str::from_utf8(text).map_err(|e| format!("string `{name}` is not UTF-8 text ({e})"))?;
        if text.contains('\0') {
            return Err(format!("string `{name}` contains a NUL character"));
        }
        strings.push(text.to_string());
    }
    let table = r.bytes("power table", MAX_TABLE_BYTES as usize)?;
    if r.pos != bytes.len() {
        return Err(format!("{} bytes after the last field", bytes.len() - r.pos));
    }
    let given = &strings[var::offset(Id::PowerTable)];
    let table = match (phase, given.is_empty(), table.is_empty()) {
        (_, true, true) | (Phase::Configuring, false, true) => None,
        (Phase::Running, false, false) => {
            Some(LoadedTable::parse(given, table.to_vec()).map_err(|e| format!("its power table is refused: {e}"))?)
        }
        (Phase::Running, false, true) => {
            return Err(format!("power_table = \"{given}\" while running, but the state holds no table"))
        }
        (_, _, false) => {
            return Err("a power table, but the state is not running with a power_table".into());
        }
    };
    let mut model = Model { reals, ints, bools, strings, phase, run, table, cfg: None, resources: None };
    check(&mut model, &forecast)?;
    Ok((machine, model))
}

fn within(name: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Result<(), String> {
    if x.is_finite() && x >= lo && x <= hi {
        Ok(())
    } else {
        Err(format!("{name} = {} {unit} lies outside [{}, {}] {unit}", Num(x), Num(lo), Num(hi)))
    }
}

/// Checks every restored value and, when running, rebuilds the
/// configuration through the same path as `fmi2ExitInitializationMode`
/// and takes back the forecast's state `forecast` (none before).
fn check(m: &mut Model, forecast: &[f64]) -> Result<(), String> {
    // Every parameter and input as its setter checks it; every output finite.
    for s in var::scalars() {
        let store = s.spec.ty.store();
        let idx = (s.vr - store.base()) as usize;
        match store {
            Store::Real => {
                let x = m.reals[idx];
                if s.spec.id == Id::ExportLimit {
                    // +inf is a valid cap (none): checked as its setter does.
                    check_export_limit(s, x).map_err(|e| e.0)?;
                    continue;
                }
                if !x.is_finite() {
                    return Err(format!("`{}` = {} is not finite", s.name, Num(x)));
                }
                if s.spec.causality != Causality::Output {
                    Model::check_bounds(s, x).map_err(|e| e.0)?;
                }
            }
            Store::Int => {
                let x = m.ints[idx];
                if let Ty::Enum(e) = s.spec.ty {
                    if !e.items().iter().any(|&(v, _, _)| v == x) {
                        return Err(format!("`{}` = {x} is not a {}", s.name, e.name()));
                    }
                }
                if s.spec.causality == Causality::Output {
                    if x < 0 {
                        return Err(format!("`{}` = {x} is negative", s.name));
                    }
                } else {
                    Model::check_bounds(s, f64::from(x)).map_err(|e| e.0)?;
                }
            }
            Store::Bool | Store::String => {}
        }
    }
    let run = m.run.clone();
    for (name, t) in [("time", run.time), ("start_time", run.start_time)] {
        if !t.is_finite() {
            return Err(format!("{name} = {} s is not finite", Num(t)));
        }
    }
    if !(run.stop_time == f64::INFINITY || (run.stop_time.is_finite() && run.stop_time > run.start_time)) {
        return Err(format!(
            "stop_time = {} s must be finite and after start_time = {} s (or +inf: none)",
            Num(run.stop_time),
            Num(run.start_time)
        ));
    }
    if run.time < run.start_time - time_tol(run.start_time) || run.time > run.stop_time + time_tol(run.stop_time) {
        return Err(format!(
            "time = {} s lies outside [start_time, stop_time] = [{}, {}] s",
            Num(run.time),
            Num(run.start_time),
            Num(run.stop_time)
        ));
    }
    match m.phase {
        Phase::Configuring => {
            let fresh = RunState {
                time: run.start_time,
                start_time: run.start_time,
                stop_time: run.stop_time,
                ..RunState::default()
            };
            if run != fresh {
                return Err("a state before initialization may hold only its start and stop time".into());
            }
            let outputs_zero = m.reals[R_OUT].iter().all(|&x| x == 0.0)
                && m.ints[var::offset(Id::Moves)] == 0
                && m.ints[var::offset(Id::Interval)] == 0
                && m.bools[B_OUT].iter().all(|&b| !b);
            if !outputs_zero {
                return Err("outputs before initialization must all be 0".into());
            }
            if !forecast.is_empty() {
                return Err(format!("a state before initialization holds {} forecast values (none)", forecast.len()));
            }
            m.cfg = None;
        }
        Phase::Running => {
            let cfg = m.configure().map_err(|e| e.0)?;
            if cfg.kind == ControllerKind::External {
                check_setpoint(&cfg.params, m.reals[var::offset(Id::Setpoint)]).map_err(|e| e.0)?;
            }
            let tau = cfg.params.tau_s;
            check_time_range("time", run.time, tau).map_err(|e| e.0)?;
            check_time_range("start_time", run.start_time, tau).map_err(|e| e.0)?;
            if run.stop_time.is_finite() {
                check_time_range("stop_time", run.stop_time, tau).map_err(|e| e.0)?;
            }
            // Interval k: [t_k, t_k + tau); not begun yet means the time is t_k.
            if run.k as f64 > 2.0 * MAX_TIME_OVER_TAU {
                return Err(format!("interval count k = {} is beyond any reachable time", run.k));
            }
            let t_k = run.start_time + run.k as f64 * tau;
            let tol = 2.0 * time_tol(t_k.abs().max(run.time.abs()) + tau);
            let in_interval = if run.open {
                run.time >= t_k - tol && run.time <= t_k + tau + tol
            } else {
                (run.time - t_k).abs() <= tol
            };
            if !in_interval {
                return Err(format!(
                    "time = {} s does not belong to interval k = {} (starts at {} s, tau = {} s, begun: {})",
                    Num(run.time),
                    run.k,
                    Num(t_k),
                    Num(tau),
                    run.open
                ));
            }
            within("elapsed", run.elapsed, 0.0, tau + tol, "s")?;
            if !(planner::cap::check_cap(run.cap_kw) == Some(run.cap_kw)) {
                return Err(format!(
                    "cap_kw = {} kW is no export limit: >= 0 and below {} kW, or +inf (none)",
                    Num(run.cap_kw),
                    Num(planner::cap::NO_CAP_KW)
                ));
            }
            let n = cfg.grid.len();
            for (name, a) in [("a_prev", run.a_prev), ("a_cur", run.a_cur), ("planned", run.planned)] {
                if a >= n {
                    return Err(format!("gate index {name} = {a} is outside the {n} operating gates"));
                }
            }
            if cfg.kind != ControllerKind::External && !cfg.grid.reach(run.a_cur).contains(&run.planned) {
                return Err(format!(
                    "planned gate {} is not reachable from the current gate {}",
                    run.planned, run.a_cur
                ));
            }
            let u = cfg.grid.move_km(run.a_prev, run.a_cur);
            if run.move_km != u {
                return Err(format!(
                    "move_km = {} km is not the move {} km from gate a_prev to a_cur",
                    Num(run.move_km),
                    Num(u)
                ));
            }
            let (lo, hi) = (cfg.grid.heights_m()[0], cfg.grid.heights_m()[n - 1]);
            within("altitude_m", run.altitude_m, lo, hi, "m")?;
            within("output altitude", m.reals[var::offset(Id::Altitude)], lo, hi, "m")?;
            let speed_max = MAX_SPEED_M_S * (1.0 + 1e-9);
            within("output hub_wind", m.reals[var::offset(Id::HubWind)], 0.0, speed_max, "m/s")?;
            for i in 0..GATES {
                within(&format!("wind_first[{}]", i + 1), run.wind_first[i], 0.0, MAX_SPEED_M_S, "m/s")?;
                within(&format!("wind_sum[{}]", i + 1), run.wind_sum[i], 0.0, speed_max * run.elapsed, "m")?;
                within(
                    &format!("output reading[{}]", i + 1),
                    m.reals[var::offset(Id::Reading) + i],
                    0.0,
                    speed_max,
                    "m/s",
                )?;
                within(
                    &format!("output forecast_std[{}]", i + 1),
                    m.reals[var::offset(Id::ForecastStd) + i],
                    0.0,
                    f64::MAX,
                    "m/s",
                )?;
            }
            // A table's generation may be negative (METHOD.md section 12).
            let p1_min = if m.table.is_some() { -MAX_TABLE_POWER_KW } else { 0.0 };
            within("output p1", m.reals[var::offset(Id::P1)], p1_min, f64::MAX, "kW")?;
            for (name, id) in [("p2", Id::P2), ("p3", Id::P3), ("curtailed_power", Id::CurtailedPower)] {
                within(&format!("output {name}"), m.reals[var::offset(id)], 0.0, f64::MAX, "kW")?;
            }
            for (name, e) in [
                ("interval_energy", run.interval_energy),
                ("energy_done", run.energy_done),
                ("output energy", m.reals[var::offset(Id::Energy)]),
            ] {
                within(name, e, -MAX_ENERGY_KWH, MAX_ENERGY_KWH, "kWh")?;
            }
            let started = run.k + u64::from(run.open);
            if run.moves > started {
                return Err(format!("moves = {} exceeds the {started} intervals begun", run.moves));
            }
            if i64::from(m.ints[var::offset(Id::Moves)]) != run.moves.min(i32::MAX as u64) as i64 {
                return Err(format!(
                    "output moves = {} differs from the move count {}",
                    m.ints[var::offset(Id::Moves)],
                    run.moves
                ));
            }
            if m.ints[var::offset(Id::Interval)] as u64 > run.k {
                return Err(format!("output interval = {} exceeds k = {}", m.ints[var::offset(Id::Interval)], run.k));
            }
            cfg.policy.restore_state(forecast, run.k)?;
            m.cfg = Some(cfg);
        }
    }
    Ok(())
}
