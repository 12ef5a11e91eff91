//! The co-simulation model in safe Rust (METHOD.md section 10), free of FFI.
//!
//! [`Model`] holds every variable of [`crate::variables`] in three flat
//! stores, validates what is set, advances time in [`Model::do_step`] and
//! saves or restores its complete state as versioned, pointer-free bytes.
//!
//! Time is cut into planning intervals `[t0 + k tau, t0 + (k+1) tau)`. An
//! interval starts lazily at the first step that reaches it (so that the
//! external setpoint set at that communication point is used); it completes
//! when a step reaches its end, and then the sensor readings are final, the
//! forecast outputs are refreshed and the internal controller decides the
//! next gate. Outputs after a step describe that step.

use crate::controller::{self, Controller, ControllerKind, Motion, Sensor};
use crate::machine::State;
use crate::variables::{self as var, Causality, Id, Store, Ty, GATES, N_BOOL, N_INT, N_REAL};
use planner::grid::nearest;
use planner::power::power_parts;
use planner::{Grid, Params};
use std::fmt;

pub mod state;

pub use state::{FieldKind, StateField, STATE_LEN, STATE_VERSION};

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

/// Whether parameters may still be set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Before `fmi2ExitInitializationMode`: parameters and inputs settable.
    Configuring,
    /// After it: only inputs settable; `do_step` allowed.
    Running,
}

/// Configuration derived from the parameters at initialization (not saved:
/// rebuilt from the stored parameter values on restore).
struct Config {
    params: Params,
    grid: Grid,
    sensor: Sensor,
    kind: ControllerKind,
    motion: Motion,
    /// Operating index of each record gate, if it is operating.
    operating: [Option<usize>; GATES],
    gate_heights: [f64; GATES],
    policy: Controller,
}

/// Time-varying state, saved and restored with the stores.
#[derive(Debug, Clone, PartialEq)]
struct Dyn {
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
}

impl Default for Dyn {
    fn default() -> Self {
        Dyn {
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
        }
    }
}

/// What a successful step has to report (logged as warnings).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct StepReport {
    /// Warnings (the step still completed); the FFI returns `fmi2Warning`.
    pub warnings: Vec<String>,
}

/// The AWE turbine co-simulation model.
pub struct Model {
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    phase: Phase,
    st: Dyn,
    cfg: Option<Config>,
}

impl Default for Model {
    fn default() -> Self {
        Model::new()
    }
}

impl fmt::Debug for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Model").field("phase", &self.phase).field("time", &self.st.time).finish_non_exhaustive()
    }
}

const R_OUT_START: usize = var::offset(Id::Altitude);

/// Store slot of element `j` of row `id`.
macro_rules! slot {
    ($id:ident) => {
        var::offset(Id::$id)
    };
    ($id:ident, $j:expr) => {
        var::offset(Id::$id) + $j
    };
}

/// Tolerance on time comparisons (s): relative to the magnitudes involved,
/// so that a season of 60 s steps lands exactly on interval boundaries.
fn time_tol(t: f64) -> f64 {
    1e-9 * (1.0 + t.abs())
}

impl Model {
    /// A model with every variable at its start value.
    pub fn new() -> Model {
        let mut reals = vec![0.0; N_REAL];
        let mut ints = vec![0; N_INT];
        let bools = vec![false; N_BOOL];
        for s in var::scalars() {
            let Some(x) = s.start else { continue };
            let idx = (s.vr - store_base(s.spec.ty.store())) as usize;
            match s.spec.ty.store() {
                Store::Real => reals[idx] = x,
                Store::Int => ints[idx] = x as i32,
                Store::Bool => {}
            }
        }
        Model { reals, ints, bools, phase: Phase::Configuring, st: Dyn::default(), cfg: None }
    }

    /// Back to the state right after instantiation (`fmi2Reset`).
    pub fn reset(&mut self) {
        *self = Model::new();
    }

    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Current communication point (s).
    pub fn time(&self) -> f64 {
        self.st.time
    }

    /// `fmi2SetupExperiment`: start time and optional stop time.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ModelError> {
        if !start.is_finite() {
            return err(format!("startTime = {start} must be finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop > start) {
                return err(format!("stopTime = {stop} must be finite and greater than startTime = {start}"));
            }
        }
        self.st.start_time = start;
        self.st.time = start;
        self.st.stop_time = stop.unwrap_or(f64::INFINITY);
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: validates every parameter, builds the
    /// grid and the controller, and computes the initial outputs.
    pub fn exit_initialization(&mut self) -> Result<(), ModelError> {
        let cfg = self.configure()?;
        if cfg.kind == ControllerKind::External {
            check_setpoint(&cfg.params, self.reals[slot!(Setpoint)])?;
        }
        check_time_range("startTime", self.st.start_time, cfg.params.tau_s)?;
        if self.st.stop_time.is_finite() {
            check_time_range("stopTime", self.st.stop_time, cfg.params.tau_s)?;
        }
        let start = cfg.grid.start;
        let h0 = cfg.grid.heights_m[start];
        self.st = Dyn {
            time: self.st.start_time,
            start_time: self.st.start_time,
            stop_time: self.st.stop_time,
            a_prev: start,
            a_cur: start,
            planned: start,
            altitude_m: h0,
            ..Dyn::default()
        };
        self.cfg = Some(cfg);
        self.phase = Phase::Running;
        for x in &mut self.reals[R_OUT_START..] {
            *x = 0.0;
        }
        self.ints[slot!(Moves)] = 0;
        self.ints[slot!(Interval)] = 0;
        self.bools.iter_mut().for_each(|b| *b = false);
        self.reals[slot!(Altitude)] = h0;
        self.update_planned_output();
        Ok(())
    }

    /// Reads and validates the parameters from the stores.
    fn configure(&self) -> Result<Config, ModelError> {
        let r = |id: Id| self.reals[var::offset(id)];
        let i = |id: Id| self.ints[var::offset(id)];
        let params = Params {
            h_min: r(Id::HMin),
            h_max: r(Id::HMax),
            r_max: r(Id::RMax),
            tau_s: r(Id::Tau),
            horizon: i(Id::Horizon).max(0) as usize,
            v_r: r(Id::VR),
            k1: r(Id::K1),
            k2: r(Id::K2),
            k3: r(Id::K3),
            v_cap: r(Id::VCap),
            samples: i(Id::Samples).max(0) as usize,
            h_start: Some(r(Id::HStart)),
        };
        params.validate().map_err(|e| ModelError(format!("invalid parameter: {e}")))?;
        let mut gate_heights = [0.0; GATES];
        gate_heights.copy_from_slice(&self.reals[slot!(GateHeight)..slot!(GateHeight, GATES)]);
        for j in 0..GATES {
            if !gate_heights[j].is_finite() || (j > 0 && gate_heights[j] <= gate_heights[j - 1]) {
                return err(format!(
                    "invalid parameter: gate_height[{}] = {} m: gate heights must be finite and strictly increasing",
                    j + 1,
                    gate_heights[j]
                ));
            }
        }
        let grid = Grid::new(&gate_heights, &params).map_err(|e| ModelError(format!("invalid parameter: {e}")))?;
        let alpha = r(Id::Alpha);
        if !(alpha > 0.0 && alpha <= 1.0) {
            return err(format!("invalid parameter: alpha = {alpha} must lie in (0, 1]"));
        }
        let sigma = [r(Id::SigmaHh), r(Id::SigmaHt), r(Id::SigmaTt)];
        if !(sigma.iter().all(|x| x.is_finite())
            && sigma[0] >= 0.0
            && sigma[2] >= 0.0
            && sigma[1] * sigma[1] <= sigma[0] * sigma[2] * (1.0 + 1e-12))
        {
            return err(format!(
                "invalid parameter: Sigma = [[{}, {}], [{}, {}]] must be finite and positive semidefinite",
                sigma[0], sigma[1], sigma[1], sigma[2]
            ));
        }
        let sensor = controller::sensor_from_fmi(i(Id::Sensor))
            .ok_or_else(|| ModelError(format!("invalid parameter: sensor = {}", i(Id::Sensor))))?;
        let kind = ControllerKind::from_fmi(i(Id::Controller))
            .ok_or_else(|| ModelError(format!("invalid parameter: controller = {}", i(Id::Controller))))?;
        let motion = Motion::from_fmi(i(Id::Motion))
            .ok_or_else(|| ModelError(format!("invalid parameter: motion = {}", i(Id::Motion))))?;
        let policy = Controller::new(&controller::Setup { params: &params, grid: &grid, sigma, sensor, kind, alpha })
            .map_err(ModelError)?;
        let mut operating = [None; GATES];
        for (j, &rec) in grid.record_index.iter().enumerate() {
            operating[rec] = Some(j);
        }
        Ok(Config { params, grid, sensor, kind, motion, operating, gate_heights, policy })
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
                return err(format!("{} = {x} {unit} is below its minimum {m} {unit}", s.name));
            }
        }
        if let Some(m) = s.spec.max {
            if x > m {
                return err(format!("{} = {x} {unit} is above its maximum {m} {unit}", s.name));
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
        if !x.is_finite() {
            return match s.spec.id {
                Id::Wind => err(format!("{} = {x}: wind speed must be finite and >= 0 m/s", s.name)),
                _ => err(format!("{} = {x} must be finite", s.name)),
            };
        }
        if s.spec.id == Id::Wind && x < 0.0 {
            return err(format!("{} = {x} m/s: wind speed must be finite and >= 0 m/s", s.name));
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

    // ----- time -----

    /// `fmi2DoStep(t, h)`: advances from the current communication point `t`
    /// by `h` seconds with the inputs held at their current values.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepReport, ModelError> {
        if self.phase != Phase::Running {
            return err("fmi2DoStep before fmi2ExitInitializationMode");
        }
        if !(t.is_finite() && (t - self.st.time).abs() <= time_tol(self.st.time)) {
            return err(format!("currentCommunicationPoint = {t} but the FMU is at t = {}", self.st.time));
        }
        if !(h.is_finite() && h > 0.0) {
            return err(format!("communicationStepSize = {h} must be finite and > 0"));
        }
        let end = self.st.time + h;
        if end > self.st.stop_time + time_tol(self.st.stop_time) {
            return err(format!(
                "a step of {h} s from t = {} ends after the stop time {}",
                self.st.time, self.st.stop_time
            ));
        }
        let Some(cfg) = self.cfg.as_ref() else {
            return err("internal error: running without a configuration");
        };
        let tau = cfg.params.tau_s;
        if h > MAX_STEP_INTERVALS as f64 * tau {
            return err(format!(
                "communicationStepSize = {h} s spans more than {MAX_STEP_INTERVALS} planning intervals of tau = {tau} s, \
                 the most one fmi2DoStep computes (MAX_STEP_INTERVALS): split it into shorter steps"
            ));
        }
        check_time_range("the step's end time", end, tau)?;
        let mut report = StepReport::default();
        let mut now = self.st.time;
        let mut rounds = 0u64;
        loop {
            rounds += 1;
            if rounds > MAX_STEP_INTERVALS + 2 {
                return err("internal error: a step crossed more interval boundaries than its length allows");
            }
            if !self.st.open {
                self.start_interval(&mut report)?;
            }
            let boundary = self.st.start_time + (self.st.k + 1) as f64 * tau;
            let reaches = end >= boundary - time_tol(boundary);
            let seg_end = if reaches { boundary } else { end };
            if seg_end > now {
                self.integrate(seg_end - now);
            }
            now = seg_end;
            if reaches {
                self.finish_interval()?;
            }
            if end <= now + time_tol(now) {
                break;
            }
        }
        self.st.time = end;
        self.update_planned_output();
        if let Some(i) = self.reals[R_OUT_START..].iter().position(|x| !x.is_finite()) {
            let name = var::lookup(Store::Real, (R_OUT_START + i) as u32).map_or("?", |s| s.name.as_str());
            return err(format!("internal error: output {name} = {} is not finite", self.reals[R_OUT_START + i]));
        }
        Ok(report)
    }

    fn cfg(&self) -> &Config {
        self.cfg.as_ref().expect("configured in Running phase")
    }

    /// Applies the altitude of interval `k` (METHOD.md section 7: interval 0
    /// flies h_start; later ones the controller's gate).
    fn start_interval(&mut self, report: &mut StepReport) -> Result<(), ModelError> {
        let k = self.st.k;
        let cfg = self.cfg();
        let a_prev = if k == 0 { cfg.grid.start } else { self.st.a_cur };
        let a_cur = match cfg.kind {
            ControllerKind::External => {
                let sp = self.reals[slot!(Setpoint)];
                check_setpoint(&cfg.params, sp)?;
                nearest(&cfg.grid.heights_m, sp)
            }
            _ if k == 0 => cfg.grid.start,
            _ => self.st.planned,
        };
        let move_km = cfg.grid.move_km(a_prev, a_cur);
        let move_m = move_km.abs() * 1000.0;
        if cfg.kind == ControllerKind::External && move_m > cfg.grid.max_move_m + 1e-6 {
            report.warnings.push(format!(
                "interval {k}: the setpoint asks for a move of {move_m} m, more than r_max * tau = {} m; {}",
                cfg.grid.max_move_m,
                match cfg.motion {
                    Motion::Step => "applied as one step at the cost k3 v^2 |u|",
                    Motion::Ramp => "the ramp continues into the next interval",
                }
            ));
        }
        let motion = cfg.motion;
        let gate_h = cfg.grid.heights_m[a_cur];
        let st = &mut self.st;
        st.a_prev = a_prev;
        st.a_cur = a_cur;
        st.move_km = move_km;
        if move_km != 0.0 {
            st.moves += 1;
        }
        if motion == Motion::Step {
            st.altitude_m = gate_h;
        }
        st.elapsed = 0.0;
        st.wind_sum = [0.0; GATES];
        st.wind_const = [true; GATES];
        st.interval_energy = 0.0;
        st.open = true;
        self.reals[slot!(Move)] = move_km;
        self.ints[slot!(Interval)] = k.min(i32::MAX as u64) as i32;
        self.ints[slot!(Moves)] = self.st.moves.min(i32::MAX as u64) as i32;
        Ok(())
    }

    /// Average of the input at record gate `i` over the interval so far.
    fn reading(&self, i: usize) -> f64 {
        if self.st.wind_const[i] || self.st.elapsed <= 0.0 {
            self.st.wind_first[i]
        } else {
            self.st.wind_sum[i] / self.st.elapsed
        }
    }

    /// Advances the plant by `dt` seconds within the current interval.
    fn integrate(&mut self, dt: f64) {
        let wind: [f64; GATES] = self.reals[slot!(Wind)..slot!(Wind, GATES)].try_into().expect("GATES winds");
        {
            let st = &mut self.st;
            for (i, &w) in wind.iter().enumerate() {
                if st.elapsed == 0.0 {
                    st.wind_first[i] = w;
                } else if w != st.wind_first[i] {
                    st.wind_const[i] = false;
                }
                st.wind_sum[i] += w * dt;
            }
            st.elapsed += dt;
        }
        let cfg = self.cfg.as_ref().expect("configured");
        let p = &cfg.params;
        let (v, parts, altitude) = match cfg.motion {
            Motion::Step => {
                let v = wind[cfg.grid.record_index[self.st.a_cur]];
                (v, power_parts(p, self.st.move_km, v), cfg.grid.heights_m[self.st.a_cur])
            }
            Motion::Ramp => {
                // The altitude moves at r_max until it reaches the target, then
                // rests there: the step splits into a moving part (hub wind at
                // its mid altitude) and a resting part (wind at the gate), and
                // the outputs are the step's time averages.
                let target = cfg.grid.heights_m[self.st.a_cur];
                let rate = p.r_max * 1000.0 / 60.0; // m/s
                let dh = (target - self.st.altitude_m).clamp(-rate * dt, rate * dt);
                let t_move = (dh.abs() / rate).min(dt);
                let t_rest = dt - t_move;
                let v_move = interpolate(&cfg.gate_heights, &wind, self.st.altitude_m + 0.5 * dh);
                let v_rest = interpolate(&cfg.gate_heights, &wind, self.st.altitude_m + dh);
                let moving = power_parts(p, 0.0, v_move);
                let resting = power_parts(p, 0.0, v_rest);
                let avg = |a: f64, b: f64| (a * t_move + b * t_rest) / dt;
                let parts = planner::power::Power {
                    p1: avg(moving.p1, resting.p1),
                    p2: avg(moving.p2, resting.p2),
                    // p3(t) = k3 v^2 |dh/dt| tau with dh/dt in km/s (METHOD.md
                    // section 10): over the step, k3 v^2 |dh| tau / dt.
                    p3: p.k3 * v_move * v_move * (dh.abs() / 1000.0) * p.tau_s / dt,
                };
                let v = if t_move > 0.0 { avg(v_move, v_rest) } else { v_rest };
                (v, parts, self.st.altitude_m + dh)
            }
        };
        let net = parts.net();
        self.st.altitude_m = altitude;
        self.st.interval_energy += net * dt / 3600.0;
        let r = &mut self.reals;
        r[slot!(Altitude)] = altitude;
        r[slot!(NetPower)] = net;
        r[slot!(P1)] = parts.p1;
        r[slot!(P2)] = parts.p2;
        r[slot!(P3)] = parts.p3;
        r[slot!(HubWind)] = v;
        r[slot!(Energy)] = self.st.energy_done + self.st.interval_energy;
        for i in 0..GATES {
            let observed = cfg.operating[i].is_some_and(|j| cfg.sensor.observes(self.st.a_cur, j));
            self.bools[slot!(Observed, i)] = observed;
            self.reals[slot!(Reading, i)] = if observed { self.reading(i) } else { 0.0 };
        }
    }

    /// Closes interval `k`: final readings, forecast, the next decision.
    fn finish_interval(&mut self) -> Result<(), ModelError> {
        let cfg = self.cfg.as_ref().expect("configured");
        let a = self.st.a_cur;
        let readings: Vec<f64> = cfg
            .grid
            .record_index
            .iter()
            .enumerate()
            .map(|(j, &i)| if cfg.sensor.observes(a, j) { self.reading(i) } else { f64::NAN })
            .collect();
        let n = cfg.grid.len();
        let record_index = cfg.grid.record_index.clone();
        let kind = cfg.kind;
        let reach = cfg.grid.reach(a);
        self.st.energy_done += self.st.interval_energy;
        self.st.interval_energy = 0.0;
        self.st.k += 1;
        self.st.open = false;
        let policy = &self.cfg.as_ref().expect("configured").policy;
        let (fc, next) = policy.epoch(a, &readings, kind != ControllerKind::External).map_err(ModelError)?;
        if fc.len() != n {
            return err(format!("internal error: forecast has {} gates, expected {n}", fc.len()));
        }
        for (j, &(m, s)) in fc.iter().enumerate() {
            if !(m.is_finite() && s.is_finite()) {
                return err(format!("internal error: forecast at operating gate {j} is not finite ({m}, {s})"));
            }
            self.reals[slot!(ForecastMean, record_index[j])] = m;
            self.reals[slot!(ForecastStd, record_index[j])] = s;
        }
        if let Some(next) = next {
            if !reach.contains(&next) {
                return err(format!("internal error: the planner chose gate {next}, not reachable from gate {a}"));
            }
            self.st.planned = next;
        }
        Ok(())
    }

    fn update_planned_output(&mut self) {
        let cfg = self.cfg();
        let planned = match cfg.kind {
            ControllerKind::External => {
                let sp = self.reals[slot!(Setpoint)];
                if check_setpoint(&cfg.params, sp).is_ok() {
                    cfg.grid.heights_m[nearest(&cfg.grid.heights_m, sp)]
                } else {
                    self.reals[slot!(PlannedAltitude)]
                }
            }
            _ => cfg.grid.heights_m[self.st.planned],
        };
        self.reals[slot!(PlannedAltitude)] = planned;
    }

    // ----- state -----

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
        let (machine, model) =
            state::decode(bytes).map_err(|m| ModelError(format!("serialized FMU state refused: {m}")))?;
        *self = model;
        Ok(machine)
    }

    /// Every field of the serialized state with its offset and encoding
    /// (the same for every state of this format).
    pub fn state_layout() -> Vec<StateField> {
        state::encode(&Model::new(), State::Instantiated, true).1
    }
}

fn store_base(store: Store) -> u32 {
    match store {
        Store::Real => 0,
        Store::Int => var::INT_BASE,
        Store::Bool => var::BOOL_BASE,
    }
}

/// Refuses a time beyond `|t| <= MAX_TIME_OVER_TAU * tau`.
fn check_time_range(what: &str, t: f64, tau: f64) -> Result<(), ModelError> {
    let max = MAX_TIME_OVER_TAU * tau;
    if t.abs() <= max {
        Ok(())
    } else {
        err(format!(
            "{what} = {t} s lies beyond |t| <= {MAX_TIME_OVER_TAU:e} tau = {max} s (tau = {tau} s): \
             the FMU's time resolution would no longer separate planning intervals"
        ))
    }
}

fn check_setpoint(params: &Params, sp: f64) -> Result<(), ModelError> {
    if sp.is_finite() && sp >= params.h_min && sp <= params.h_max {
        Ok(())
    } else {
        err(format!("altitude_setpoint = {sp} m lies outside [h_min, h_max] = [{}, {}] m", params.h_min, params.h_max))
    }
}

/// Wind at altitude `h`, linear between gates and held beyond the end gates.
fn interpolate(heights: &[f64; GATES], wind: &[f64; GATES], h: f64) -> f64 {
    if h <= heights[0] {
        return wind[0];
    }
    for j in 1..GATES {
        if h <= heights[j] {
            let w = (h - heights[j - 1]) / (heights[j] - heights[j - 1]);
            return wind[j - 1] + w * (wind[j] - wind[j - 1]);
        }
    }
    wind[GATES - 1]
}

/// 64-bit FNV-1a: a stable hash (the same in every process and build).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use planner::power::power;

    fn vr(id: Id, j: usize) -> u32 {
        var::vr(id, j)
    }

    fn wind_row(k: usize) -> [f64; GATES] {
        std::array::from_fn(|i| 4.0 + 0.3 * i as f64 + ((k * 7 + i * 3) % 11) as f64 * 0.8)
    }

    fn running(motion: i32) -> Model {
        let mut m = Model::new();
        m.setup_experiment(0.0, Some(20.0 * 1800.0)).unwrap();
        m.set_integer(vr(Id::Motion, 0), motion).unwrap();
        m.exit_initialization().unwrap();
        m
    }

    /// Drives `intervals` intervals with step `h`, setpoint gate `(k*2) % 7`.
    fn drive(m: &mut Model, h: f64, intervals: usize) -> Vec<(f64, f64, f64)> {
        let per = (1800.0 / h).round() as usize;
        let mut out = Vec::new();
        for k in 0..intervals {
            for (i, w) in wind_row(k).iter().enumerate() {
                m.set_real(vr(Id::Wind, i), *w).unwrap();
            }
            m.set_real(vr(Id::Setpoint, 0), 150.0 + 50.0 * ((k * 2) % 7) as f64).unwrap();
            for _ in 0..per {
                let t = m.time();
                m.do_step(t, h).unwrap();
            }
            out.push((
                m.get_real(vr(Id::Altitude, 0)).unwrap(),
                m.get_real(vr(Id::NetPower, 0)).unwrap(),
                m.get_real(vr(Id::Energy, 0)).unwrap(),
            ));
        }
        out
    }

    #[test]
    fn step_motion_reproduces_the_interval_power_model() {
        let mut m = running(1);
        let got = drive(&mut m, 1800.0, 10);
        let p = Params::default();
        let mut prev = 150.0;
        let mut energy = 0.0;
        for (k, &(alt, net, e)) in got.iter().enumerate() {
            let gate = 150.0 + 50.0 * ((k * 2) % 7) as f64;
            assert_eq!(alt, gate);
            let v = wind_row(k)[((gate - 150.0) / 50.0) as usize];
            let want = power(&p, (gate - prev) / 1000.0, v);
            assert!((net - want).abs() <= 1e-12 * want.abs().max(1.0), "k={k}: {net} vs {want}");
            energy += want * 0.5;
            assert!((e - energy).abs() <= 1e-9 * energy.abs());
            prev = gate;
        }
        assert_eq!(m.get_integer(vr(Id::Interval, 0)).unwrap(), 9);
    }

    #[test]
    fn step_results_do_not_depend_on_the_communication_step() {
        let base = drive(&mut running(1), 1800.0, 12);
        for h in [600.0, 60.0, 1.0] {
            let got = drive(&mut running(1), h, 12);
            for (a, b) in base.iter().zip(&got) {
                assert_eq!(a.0, b.0);
                assert_eq!(a.1, b.1);
                assert!((a.2 - b.2).abs() <= 1e-12 * a.2.abs(), "h={h}");
            }
        }
    }

    /// The internal controller flies exactly the season simulator's gates.
    #[test]
    fn internal_controller_matches_the_season_simulator() {
        use planner::forecast::Sigma;
        use planner::objective::Objective;
        use planner::record::Wind;
        let rows: Vec<Vec<f64>> = (0..40).map(|k| wind_row(k).to_vec()).collect();
        let wind = Wind::from_rows(&rows);
        let params = Params { h_start: Some(150.0), ..Params::default() };
        let heights: Vec<f64> = (0..GATES).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        let sg = controller::default_sigma();
        let sigma = Sigma { hh: sg[0], ht: sg[1], tt: sg[2] };
        for (sensor, kind, objective) in [
            (2, 2, Objective::ExpectedEnergy),
            (1, 3, Objective::Ucb { alpha: 0.6 }),
            (3, 4, Objective::ProbabilityOfImprovement),
        ] {
            let s = controller::sensor_from_fmi(sensor).unwrap();
            let policy = planner::sim::Policy::new(
                params.clone(),
                grid.clone(),
                sigma,
                s,
                objective,
                planner::solve::PlannerKind::Dp,
            )
            .unwrap();
            let want = planner::sim::simulate(&policy, &wind).unwrap();
            let mut m = Model::new();
            m.setup_experiment(0.0, None).unwrap();
            m.set_integer(vr(Id::Sensor, 0), sensor).unwrap();
            m.set_integer(vr(Id::Controller, 0), kind).unwrap();
            m.exit_initialization().unwrap();
            let mut energy = 0.0;
            for k in 0..40 {
                for (i, w) in wind_row(k).iter().enumerate() {
                    m.set_real(vr(Id::Wind, i), *w).unwrap();
                }
                for _ in 0..3 {
                    let t = m.time();
                    m.do_step(t, 600.0).unwrap();
                }
                assert_eq!(m.get_real(vr(Id::Altitude, 0)).unwrap(), heights[want.gates[k]], "{s} k={k}");
                let net = want.power[k].net();
                assert!((m.get_real(vr(Id::NetPower, 0)).unwrap() - net).abs() <= 1e-12 * net.abs().max(1.0));
                energy += net * 0.5;
            }
            let e = m.get_real(vr(Id::Energy, 0)).unwrap();
            assert!((e - energy).abs() <= 1e-9 * energy.abs(), "{e} vs {energy}");
            assert_eq!(m.get_integer(vr(Id::Moves, 0)).unwrap() as usize, want.metrics(1.0).moves);
        }
    }

    #[test]
    fn ramp_converges_as_the_step_shrinks() {
        let e = |h: f64| drive(&mut running(2), h, 12).last().unwrap().2;
        let (e1, e2, e3) = (e(600.0), e(60.0), e(6.0));
        assert!((e2 - e3).abs() < (e1 - e3).abs(), "{e1} {e2} {e3}");
        assert!((e2 - e3).abs() < 1e-2 * e3.abs());
    }

    #[test]
    fn save_restore_continues_exactly() {
        let mut a = running(1);
        drive(&mut a, 600.0, 5);
        let bytes = a.save(State::StepComplete);
        assert_eq!(bytes.len(), STATE_LEN);
        let rest_a = drive(&mut a, 600.0, 4);
        let mut b = Model::new();
        assert_eq!(b.restore(&bytes).unwrap(), State::StepComplete);
        assert_eq!(b.phase(), Phase::Running);
        let rest_b = drive(&mut b, 600.0, 4);
        assert_eq!(rest_a, rest_b);
        // corrupt and truncated states are refused and leave the instance alone
        let t = b.time();
        assert!(b.restore(&bytes[..bytes.len() - 1]).unwrap_err().0.contains("truncated"));
        let mut bad = bytes.clone();
        bad[0] ^= 1;
        assert!(b.restore(&bad).unwrap_err().0.contains("not an AweTurbine"));
        assert_eq!(b.time(), t);
    }

    /// A state with one field replaced and the checksum recomputed, so that
    /// the field validation itself is under test.
    fn with_field(bytes: &[u8], name: &str, value: &[u8]) -> Vec<u8> {
        let f = Model::state_layout().into_iter().find(|f| f.name == name).unwrap_or_else(|| panic!("no field {name}"));
        assert_eq!(f.kind.len(), value.len(), "{name}");
        let mut b = bytes.to_vec();
        b[f.offset..f.offset + value.len()].copy_from_slice(value);
        let crc = state::checksum(&b[state::HEADER_LEN..]);
        b[state::CHECKSUM_OFFSET..state::HEADER_LEN].copy_from_slice(&crc.to_le_bytes());
        b
    }

    /// The cases a hostile test run found (each was accepted before, and
    /// then aborted, hung or produced NaN): now refused with a message naming
    /// the field, and the instance is left as it was.
    #[test]
    fn hostile_states_are_refused_and_leave_the_instance_alone() {
        let mut a = running(1);
        drive(&mut a, 600.0, 3);
        let t = a.time();
        a.do_step(t, 600.0).unwrap(); // mid-interval
        let good = a.save(State::StepComplete);
        let f64b = |x: f64| x.to_bits().to_le_bytes().to_vec();
        let cases: Vec<(&str, Vec<u8>, &str)> = vec![
            ("int:horizon", (i32::MIN | 3).to_le_bytes().to_vec(), "horizon"),
            ("int:samples", (i32::MIN | 100).to_le_bytes().to_vec(), "samples"),
            ("int:samples", i32::MAX.to_le_bytes().to_vec(), "samples"),
            ("time", f64b(1e15), "time"),
            ("start_time", f64b(f64::NEG_INFINITY), "start_time"),
            ("real:tau", f64b(5e-324), "tau"),
            ("real:wind[1]", f64b(-1e300), "wind[1]"),
            ("real:wind[2]", f64b(1e300), "wind[2]"),
            ("energy_done", f64b(f64::NAN), "energy_done"),
            ("interval_energy", f64b(1e300), "interval_energy"),
            ("machine_state", vec![0], "machine state code 0"),
            ("machine_state", vec![4], "machine state code 4"),
            ("machine_state", vec![1], "does not go with"),
            ("k", 2u64.to_le_bytes().to_vec(), "interval k = 2"),
            ("k", u64::MAX.to_le_bytes().to_vec(), "k = "),
            ("a_cur", (1u64 << 63).to_le_bytes().to_vec(), "a_cur"),
            ("planned", 18u64.to_le_bytes().to_vec(), "planned"),
            ("open", vec![2], "open"),
            ("int:sensor", 9i32.to_le_bytes().to_vec(), "sensor"),
            ("phase", vec![0], "does not go with"),
        ];
        let mut b = Model::new();
        b.restore(&good).unwrap();
        let outputs = |m: &Model| m.reals.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let before = outputs(&b);
        for (field, value, needle) in cases {
            let bad = with_field(&good, field, &value);
            let e = b.restore(&bad).expect_err(field).0;
            assert!(e.starts_with("serialized FMU state refused") && e.contains(needle), "{field}: {e}");
            assert_eq!(outputs(&b), before, "{field}: the instance changed");
        }
        // one bit flipped anywhere: the checksum (or the header check) refuses it
        for byte in 0..good.len() {
            for bit in 0..8 {
                let mut bad = good.clone();
                bad[byte] ^= 1 << bit;
                assert!(b.restore(&bad).is_err(), "bit {bit} of byte {byte} accepted");
            }
        }
        // and the instance continues exactly as the original
        let rest_a = drive(&mut a, 600.0, 2);
        assert_eq!(drive(&mut b, 600.0, 2), rest_a);
    }

    #[test]
    fn one_step_is_bounded_in_intervals_and_time() {
        let mut m = Model::new();
        m.setup_experiment(0.0, None).unwrap();
        m.exit_initialization().unwrap();
        let e = m.do_step(0.0, 1e12).unwrap_err().0;
        assert!(e.contains("10000 planning intervals") && e.contains("MAX_STEP_INTERVALS"), "{e}");
        assert_eq!(m.time(), 0.0);
        // exactly the limit is allowed (10,000 epochs of the default planner)
        m.do_step(0.0, MAX_STEP_INTERVALS as f64 * 1800.0).unwrap();
        assert_eq!(m.get_integer(vr(Id::Interval, 0)).unwrap(), 9999);
        let mut m = Model::new();
        m.setup_experiment(1e15, None).unwrap();
        assert!(m.exit_initialization().unwrap_err().0.contains("startTime = 1000000000000000"));
    }

    #[test]
    fn bad_values_are_refused_with_a_message() {
        let mut m = Model::new();
        let e = m.set_real(vr(Id::Wind, 2), -1.0).unwrap_err();
        assert!(e.0.contains("wind[3]") && e.0.contains(">= 0"), "{e}");
        assert!(m.set_real(vr(Id::Wind, 0), f64::NAN).is_err());
        assert!(m.set_real(vr(Id::NetPower, 0), 1.0).unwrap_err().0.contains("output"));
        assert!(m.set_integer(vr(Id::Sensor, 0), 7).unwrap_err().0.contains("single"));
        assert!(m.set_real(9999, 1.0).unwrap_err().0.contains("unknown value reference"));
        assert!(m.set_boolean(vr(Id::Observed, 0), true).is_err());
        m.set_real(vr(Id::HMax, 0), 100.0).unwrap();
        assert!(m.exit_initialization().unwrap_err().0.contains("h_min"));
        let mut m = running(1);
        assert!(m.set_real(vr(Id::K1, 0), 1.0).unwrap_err().0.contains("fixed"));
        assert!(m.set_real(vr(Id::Setpoint, 0), 2000.0).unwrap_err().0.contains("outside"));
        assert!(m.do_step(5.0, 60.0).unwrap_err().0.contains("currentCommunicationPoint"));
        assert!(m.do_step(0.0, 0.0).is_err());
        assert!(m.do_step(0.0, 1e9).unwrap_err().0.contains("stop time"));
    }
}
