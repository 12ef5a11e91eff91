//! The co-simulation model in safe Rust (METHOD.md section 10), free of FFI.
//!
//! [`Model`] holds every variable of [`crate::variables`] in three flat
//! stores, validates what is set, advances time in [`Model::do_step`] and
//! saves or restores its complete state as versioned, pointer-free bytes.
//! Its parts: the configuration read from the parameters at initialization
//! ([`config`]), stepping ([`step`]) and the saved state ([`state`]).
//!
//! Time is cut into planning intervals `[t0 + k tau, t0 + (k+1) tau)`. An
//! interval starts lazily at the first step that reaches it (so that the
//! external setpoint set at that communication point is used); it completes
//! when a step reaches its end, and then the sensor readings are final, the
//! forecast outputs are refreshed and the internal controller decides the
//! next gate. Outputs after a step describe that step.

use crate::controller::ControllerKind;
use crate::lifecycle::State;
use crate::variables::{self as var, Causality, Id, Store, Ty, GATES, MAX_STRING_BYTES, N_BOOL, N_INT, N_REAL};
use config::{check_setpoint, Config, LoadedTable};
use planner::num::Num;
use std::fmt;
use std::path::PathBuf;

/// Store slot of element `j` of row `id`.
macro_rules! slot {
    ($id:ident) => {
        crate::variables::offset(crate::variables::Id::$id)
    };
    ($id:ident, $j:expr) => {
        crate::variables::offset(crate::variables::Id::$id) + $j
    };
}

pub mod config;
pub mod state;
pub mod step;
#[cfg(test)]
mod tests;

pub use state::{FieldKind, StateField, MAX_STATE_LEN, STATE_LEN, STATE_VERSION};
pub use step::StepReport;

/// Most planning intervals one `fmi2DoStep` may span: a longer step is
/// refused before any work (each interval end runs one planning epoch).
pub const MAX_STEP_INTERVALS: u64 = 10_000;

/// Largest `|t| / tau` for every time (start, stop, current): the time
/// tolerance `1e-9 (1 + |t|)` then stays below `tau / 100`, so interval
/// boundaries keep their meaning.
pub const MAX_TIME_OVER_TAU: f64 = 1e7;

/// Largest magnitude of a restored energy (kWh): far above anything the
/// parameter limits allow in the longest run (about 1e24 kWh), far below
/// overflow.
pub const MAX_ENERGY_KWH: f64 = 1e30;

/// A refused call: the message is logged by the FFI layer and the call
/// returns `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

fn err<T>(msg: impl Into<String>) -> Result<T, ModelError> {
    Err(ModelError(msg.into()))
}

/// Checks a value of the `export_limit` input (scalar `s`) as
/// `planner::cap::check_cap` does and returns the cap it means (kW; `+inf`
/// for none).
fn check_export_limit(s: &var::Scalar, x: f64) -> Result<f64, ModelError> {
    planner::cap::check_cap(x).ok_or_else(|| {
        ModelError(format!(
            "{} = {} kW: the export limit must be >= 0 kW (+inf or any value >= {} kW: none)",
            s.name,
            Num(x),
            Num(planner::cap::NO_CAP_KW)
        ))
    })
}

/// Whether parameters may still be set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Before `fmi2ExitInitializationMode`: parameters and inputs settable.
    Configuring,
    /// After it: only inputs settable; `do_step` allowed.
    Running,
}

/// Time-varying state, saved and restored with the stores.
#[derive(Debug, Clone, PartialEq)]
struct RunState {
    time: f64,
    start_time: f64,
    /// `f64::INFINITY` when no stop time was given.
    stop_time: f64,
    /// Current interval index.
    k: u64,
    /// Whether interval `k` has started (its altitude applied).
    open: bool,
    /// Gate flown in the previous interval (operating index).
    a_prev: usize,
    /// Gate of the current interval.
    a_cur: usize,
    /// Gate decided for the next interval (internal controller).
    planned: usize,
    /// Actual altitude (m); differs from the gate's height only under ramp motion.
    altitude_m: f64,
    /// Move of the current interval (km).
    move_km: f64,
    /// Time elapsed in the current interval (s).
    elapsed: f64,
    wind_sum: [f64; GATES],
    wind_first: [f64; GATES],
    /// Whether the input at each gate has stayed at `wind_first` over the
    /// interval: then the reading is that value exactly, so that readings
    /// do not depend on the communication step by rounding.
    wind_const: [bool; GATES],
    /// Net energy of the current interval so far (kWh).
    interval_energy: f64,
    /// Net energy of the completed intervals (kWh).
    energy_done: f64,
    moves: u64,
    /// The export limit of the current interval (kW; `+inf` for none):
    /// the `export_limit` input sampled at the epoch before it (METHOD.md 14).
    cap_kw: f64,
}

impl Default for RunState {
    fn default() -> Self {
        RunState {
            time: 0.0,
            start_time: 0.0,
            stop_time: f64::INFINITY,
            k: 0,
            open: false,
            a_prev: 0,
            a_cur: 0,
            planned: 0,
            altitude_m: 0.0,
            move_km: 0.0,
            elapsed: 0.0,
            wind_sum: [0.0; GATES],
            wind_first: [0.0; GATES],
            wind_const: [true; GATES],
            interval_energy: 0.0,
            energy_done: 0.0,
            moves: 0,
            cap_kw: f64::INFINITY,
        }
    }
}

/// The AWE turbine co-simulation model.
pub struct Model {
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    /// The String variables (`power_table`).
    strings: Vec<String>,
    phase: Phase,
    run: RunState,
    /// The power table read at initialization (saved with the state, so
    /// that a restored state does not read the file again).
    table: Option<LoadedTable>,
    cfg: Option<Config>,
    /// The FMU's `resources` folder, where a bare `power_table` file name
    /// is looked for: of the instance, not of its state (kept by reset and
    /// restore).
    resources: Option<PathBuf>,
}

impl Default for Model {
    fn default() -> Self {
        Model::new()
    }
}

impl fmt::Debug for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Model").field("phase", &self.phase).field("time", &self.run.time).finish_non_exhaustive()
    }
}

/// First Real slot of the outputs.
const R_OUT_START: usize = var::offset(Id::Altitude);

/// The Real slots of the outputs: one run, from [`R_OUT_START`] to the
/// `export_limit` input (the rows after the outputs are inputs and
/// parameters).
const R_OUT: std::ops::Range<usize> = R_OUT_START..var::offset(Id::ExportLimit);

/// The Boolean slots of the outputs (`observed`; `cap_blind` is a parameter).
const B_OUT: std::ops::Range<usize> = var::offset(Id::Observed)..var::offset(Id::Observed) + GATES;

impl Model {
    /// A model with every variable at its start value.
    pub fn new() -> Model {
        let mut reals = vec![0.0; N_REAL];
        let mut ints = vec![0; N_INT];
        let mut bools = vec![false; N_BOOL];
        let mut strings = Vec::new();
        for s in var::scalars() {
            if let Some(t) = s.text {
                strings.push(t.to_string());
            }
            let Some(x) = s.start else { continue };
            let idx = (s.vr - s.spec.ty.store().base()) as usize;
            match s.spec.ty.store() {
                Store::Real => reals[idx] = x,
                Store::Int => ints[idx] = x as i32,
                Store::Bool => bools[idx] = x != 0.0,
                Store::String => {}
            }
        }
        Model {
            reals,
            ints,
            bools,
            strings,
            phase: Phase::Configuring,
            run: RunState::default(),
            table: None,
            cfg: None,
            resources: None,
        }
    }

    /// Back to the state right after instantiation (`fmi2Reset`); the
    /// resources folder stays.
    pub fn reset(&mut self) {
        let resources = self.resources.take();
        *self = Model::new();
        self.resources = resources;
    }

    /// Sets the FMU's `resources` folder (from the resource location given
    /// at instantiation), where a bare `power_table` file name is looked for.
    pub fn set_resources(&mut self, dir: Option<PathBuf>) {
        self.resources = dir;
    }

    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Current communication point (s).
    pub fn time(&self) -> f64 {
        self.run.time
    }

    // ----- get / set -----

    fn scalar(store: Store, vr: u32, what: &str) -> Result<&'static var::Scalar, ModelError> {
        var::lookup(store, vr).ok_or_else(|| ModelError(format!("unknown value reference {vr} for {what}")))
    }

    /// Value of the Real variable `vr`.
    pub fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Model::scalar(Store::Real, vr, "fmi2GetReal")?;
        Ok(self.reals[vr as usize])
    }

    /// Value of the Integer or Enumeration variable `vr`.
    pub fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Model::scalar(Store::Int, vr, "fmi2GetInteger")?;
        Ok(self.ints[(vr - var::INT_BASE) as usize])
    }

    /// Value of the Boolean variable `vr`.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Model::scalar(Store::Bool, vr, "fmi2GetBoolean")?;
        Ok(self.bools[(vr - var::BOOL_BASE) as usize])
    }

    /// Value of the String variable `vr`.
    pub fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        Model::scalar(Store::String, vr, "fmi2GetString")?;
        Ok(&self.strings[(vr - var::STRING_BASE) as usize])
    }

    /// Sets the String variable `vr` (`power_table`, a fixed parameter:
    /// before `fmi2ExitInitializationMode` only); at most
    /// [`MAX_STRING_BYTES`] bytes, no NUL. The file it names is read at
    /// `fmi2ExitInitializationMode`.
    pub fn set_string(&mut self, vr: u32, x: &str) -> Result<(), ModelError> {
        let s = Model::scalar(Store::String, vr, "fmi2SetString")?;
        self.check_settable(s)?;
        if x.len() > MAX_STRING_BYTES {
            return err(format!(
                "{} is {} bytes long, above the limit of {MAX_STRING_BYTES} bytes (a path)",
                s.name,
                x.len()
            ));
        }
        if x.contains('\0') {
            return err(format!("{} contains a NUL character", s.name));
        }
        self.strings[(vr - var::STRING_BASE) as usize] = x.to_string();
        Ok(())
    }

    fn check_settable(&self, s: &var::Scalar) -> Result<(), ModelError> {
        match s.spec.causality {
            Causality::Output => err(format!("`{}` is an output and cannot be set", s.name)),
            Causality::Parameter if self.phase == Phase::Running => err(format!(
                "parameter `{}` is fixed: set it before fmi2ExitInitializationMode (or call fmi2Reset)",
                s.name
            )),
            _ => Ok(()),
        }
    }

    fn check_bounds(s: &var::Scalar, x: f64) -> Result<(), ModelError> {
        let unit = s.spec.unit.unwrap_or("");
        if let Some(m) = s.spec.min {
            if x < m {
                return err(format!("{} = {} {unit} is below its minimum {} {unit}", s.name, Num(x), Num(m)));
            }
        }
        if let Some(m) = s.spec.max {
            if x > m {
                return err(format!("{} = {} {unit} is above its maximum {} {unit}", s.name, Num(x), Num(m)));
            }
        }
        Ok(())
    }

    /// Sets the Real variable `vr`; refuses outputs, fixed parameters after
    /// initialization, non-finite values and values outside min/max (a wind
    /// speed must be finite and >= 0; the setpoint must lie in [h_min, h_max]).
    pub fn set_real(&mut self, vr: u32, x: f64) -> Result<(), ModelError> {
        let s = Model::scalar(Store::Real, vr, "fmi2SetReal")?;
        self.check_settable(s)?;
        if s.spec.id == Id::ExportLimit {
            // +inf is a valid cap (none), so this input has its own check.
            check_export_limit(s, x)?;
            self.reals[vr as usize] = x;
            return Ok(());
        }
        if !x.is_finite() {
            return match s.spec.id {
                Id::Wind => err(format!("{} = {}: wind speed must be finite and >= 0 m/s", s.name, Num(x))),
                _ => err(format!("{} = {} must be finite", s.name, Num(x))),
            };
        }
        if s.spec.id == Id::Wind && x < 0.0 {
            return err(format!("{} = {} m/s: wind speed must be finite and >= 0 m/s", s.name, Num(x)));
        }
        Model::check_bounds(s, x)?;
        if s.spec.id == Id::Setpoint {
            if let Some(cfg) = &self.cfg {
                if cfg.kind == ControllerKind::External {
                    check_setpoint(&cfg.params, x)?;
                }
            }
        }
        self.reals[vr as usize] = x;
        Ok(())
    }

    /// Sets the Integer or Enumeration variable `vr`.
    pub fn set_integer(&mut self, vr: u32, x: i32) -> Result<(), ModelError> {
        let s = Model::scalar(Store::Int, vr, "fmi2SetInteger")?;
        self.check_settable(s)?;
        if let Ty::Enum(e) = s.spec.ty {
            if !e.items().iter().any(|&(v, _, _)| v == x) {
                let items: Vec<String> = e.items().iter().map(|(v, n, _)| format!("{v} = {n}")).collect();
                return err(format!("{} = {x} is not a {} ({})", s.name, e.name(), items.join(", ")));
            }
        }
        Model::check_bounds(s, f64::from(x))?;
        self.ints[(vr - var::INT_BASE) as usize] = x;
        Ok(())
    }

    /// Sets the Boolean variable `vr` (every Boolean is an output, so this
    /// only ever reports why not).
    pub fn set_boolean(&mut self, vr: u32, x: bool) -> Result<(), ModelError> {
        let s = Model::scalar(Store::Bool, vr, "fmi2SetBoolean")?;
        self.check_settable(s)?;
        self.bools[(vr - var::BOOL_BASE) as usize] = x;
        Ok(())
    }

    /// The complete state as framed, checksummed, versioned, pointer-free
    /// bytes ([`state`] describes the layout), with the FMI machine state
    /// `machine` of the instance inside the checksummed payload.
    pub fn save(&self, machine: State) -> Vec<u8> {
        state::encode(self, machine, false).0
    }

    /// Restores a state written by [`Model::save`] (of this FMU version, in
    /// any process) and returns the machine state saved with it. The bytes
    /// are untrusted: everything is validated ([`state`]), and when they are
    /// refused the message names what was wrong and `self` is unchanged.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<State, ModelError> {
        let (machine, mut model) =
            state::decode(bytes).map_err(|m| ModelError(format!("serialized FMU state refused: {m}")))?;
        model.resources = self.resources.take();
        *self = model;
        Ok(machine)
    }

    /// Every field of the serialized state with its offset and encoding:
    /// those of a state with an empty `power_table` (the fixed fields keep
    /// their offsets in every state of this format; the texts and the table
    /// come last, each after its length).
    pub fn state_layout() -> Vec<StateField> {
        state::encode(&Model::new(), State::Instantiated, true).1
    }

    /// Every field of this instance's serialized state (as saved in
    /// `machine`) with its offset and encoding: the forecast's state too
    /// (`forecast[i]`), whose length depends on the model.
    pub fn state_layout_of(&self, machine: State) -> Vec<StateField> {
        state::encode(self, machine, true).1
    }
}
