//! Time: the experiment's start and stop, initialization (the configuration
//! built and the initial outputs), and `fmi2DoStep` cut at the interval
//! boundaries, the plant integrated over each piece, and the epoch at each
//! interval end.

use super::config::{check_setpoint, check_time_range, Config};
use super::{check_export_limit, err, Model, ModelError, Phase, RunState, B_OUT, MAX_STEP_INTERVALS, R_OUT};
use crate::controller::{ControllerKind, Motion};
use crate::variables::{self as var, Store, GATES};
use planner::config::limits::{EPOCH_CELL_SAMPLES, MAX_STEP_WORK};
use planner::grid::nearest;
use planner::num::Num;
use planner::plant::capped_parts;

/// What a successful step has to report (logged as warnings).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct StepReport {
    /// Warnings (the step still completed); the FFI returns `fmi2Warning`.
    pub warnings: Vec<String>,
}

/// Tolerance on time comparisons (s): relative to the magnitudes involved,
/// so that a season of 60 s steps lands exactly on interval boundaries.
pub(super) fn time_tol(t: f64) -> f64 {
    1e-9 * (1.0 + t.abs())
}

impl Model {
    /// `fmi2SetupExperiment`: start time and optional stop time.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ModelError> {
        if !start.is_finite() {
            return err(format!("startTime = {} must be finite", Num(start)));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop > start) {
                return err(format!(
                    "stopTime = {} must be finite and greater than startTime = {}",
                    Num(stop),
                    Num(start)
                ));
            }
        }
        self.run.start_time = start;
        self.run.time = start;
        self.run.stop_time = stop.unwrap_or(f64::INFINITY);
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: validates every parameter, builds the
    /// grid and the controller, and computes the initial outputs.
    pub fn exit_initialization(&mut self) -> Result<(), ModelError> {
        // The power table is read now, once: a saved state carries it.
        self.table = self.load_table()?;
        let result = self.initialize();
        if result.is_err() {
            self.table = None;
        }
        result
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let cfg = self.configure()?;
        if cfg.kind == ControllerKind::External {
            check_setpoint(&cfg.params, self.reals[slot!(Setpoint)])?;
        }
        check_time_range("startTime", self.run.start_time, cfg.params.tau_s)?;
        if self.run.stop_time.is_finite() {
            check_time_range("stopTime", self.run.stop_time, cfg.params.tau_s)?;
        }
        let start = cfg.grid.start();
        let h0 = cfg.grid.heights_m()[start];
        // The launch interval's export limit: the input as initialized.
        let cap_kw = self.export_limit()?;
        self.run = RunState {
            time: self.run.start_time,
            start_time: self.run.start_time,
            stop_time: self.run.stop_time,
            a_prev: start,
            a_cur: start,
            planned: start,
            altitude_m: h0,
            cap_kw,
            ..RunState::default()
        };
        self.cfg = Some(cfg);
        self.phase = Phase::Running;
        for x in &mut self.reals[R_OUT] {
            *x = 0.0;
        }
        self.ints[slot!(Moves)] = 0;
        self.ints[slot!(Interval)] = 0;
        self.bools[B_OUT].iter_mut().for_each(|b| *b = false);
        self.reals[slot!(Altitude)] = h0;
        self.update_planned_output();
        Ok(())
    }

    /// `fmi2DoStep(t, h)`: advances from the current communication point `t`
    /// by `h` seconds with the inputs held at their current values.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepReport, ModelError> {
        if self.phase != Phase::Running {
            return err("fmi2DoStep before fmi2ExitInitializationMode");
        }
        if !(t.is_finite() && (t - self.run.time).abs() <= time_tol(self.run.time)) {
            return err(format!("currentCommunicationPoint = {} but the FMU is at t = {}", Num(t), Num(self.run.time)));
        }
        if !(h.is_finite() && h > 0.0) {
            return err(format!("communicationStepSize = {} must be finite and > 0", Num(h)));
        }
        let end = self.run.time + h;
        if end > self.run.stop_time + time_tol(self.run.stop_time) {
            return err(format!(
                "a step of {} s from t = {} ends after the stop time {}",
                Num(h),
                Num(self.run.time),
                Num(self.run.stop_time)
            ));
        }
        let Some(cfg) = self.cfg.as_ref() else {
            return err("internal error: running without a configuration");
        };
        let tau = cfg.params.tau_s;
        if h > MAX_STEP_INTERVALS as f64 * tau {
            return err(format!(
                "communicationStepSize = {} s spans more than {MAX_STEP_INTERVALS} planning intervals of tau = {} s, \
                 the most one fmi2DoStep computes (MAX_STEP_INTERVALS): split it into shorter steps",
                Num(h),
                Num(tau)
            ));
        }
        check_time_range("the step's end time", end, tau)?;
        if cfg.kind != ControllerKind::External {
            let epochs = self.epochs_until(end, tau);
            let per_epoch = cfg.params.epoch_work(cfg.grid.len());
            let work = epochs.saturating_mul(per_epoch);
            if work > MAX_STEP_WORK {
                let fit = MAX_STEP_WORK / per_epoch.max(1);
                return err(format!(
                    "communicationStepSize = {} s runs {epochs} planning epochs of {per_epoch} work units each \
                     (horizon x operating gates x (samples + {EPOCH_CELL_SAMPLES}) = {} x {} x {}): {work} exceeds the \
                     limit of {MAX_STEP_WORK} per step (MAX_STEP_WORK); split it into communication steps of at most \
                     {fit} planning intervals ({} s)",
                    Num(h),
                    cfg.params.horizon,
                    cfg.grid.len(),
                    cfg.params.samples + EPOCH_CELL_SAMPLES,
                    Num(fit as f64 * tau)
                ));
            }
        }
        let mut report = StepReport::default();
        let mut now = self.run.time;
        let mut rounds = 0u64;
        loop {
            rounds += 1;
            if rounds > MAX_STEP_INTERVALS + 2 {
                return err("internal error: a step crossed more interval boundaries than its length allows");
            }
            if !self.run.open {
                self.start_interval(&mut report)?;
            }
            let boundary = self.run.start_time + (self.run.k + 1) as f64 * tau;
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
        self.run.time = end;
        self.update_planned_output();
        if let Some(i) = self.reals[R_OUT].iter().position(|x| !x.is_finite()) {
            let i = R_OUT.start + i;
            let name = var::lookup(Store::Real, i as u32).map_or("?", |s| s.name.as_str());
            return err(format!("internal error: output {name} = {} is not finite", Num(self.reals[i])));
        }
        Ok(report)
    }

    /// The planning epochs a step to `end` runs: one at every interval end
    /// it reaches, as the loop of [`Model::do_step`] counts them.
    fn epochs_until(&self, end: f64, tau: f64) -> u64 {
        let first = self.run.start_time + (self.run.k + 1) as f64 * tau;
        if end < first - time_tol(first) {
            return 0;
        }
        // Bounded by MAX_STEP_INTERVALS + 1 (checked before), so exact in f64.
        ((end - first + time_tol(end)) / tau).floor() as u64 + 1
    }

    fn cfg(&self) -> &Config {
        self.cfg.as_ref().expect("configured in Running phase")
    }

    /// Applies the altitude of interval `k` (METHOD.md section 7: interval 0
    /// flies h_start; later ones the controller's gate).
    fn start_interval(&mut self, report: &mut StepReport) -> Result<(), ModelError> {
        let k = self.run.k;
        let cfg = self.cfg();
        let a_prev = if k == 0 { cfg.grid.start() } else { self.run.a_cur };
        let a_cur = match cfg.kind {
            ControllerKind::External => {
                let sp = self.reals[slot!(Setpoint)];
                check_setpoint(&cfg.params, sp)?;
                nearest(cfg.grid.heights_m(), sp)
            }
            _ if k == 0 => cfg.grid.start(),
            _ => self.run.planned,
        };
        let move_km = cfg.grid.move_km(a_prev, a_cur);
        let move_m = move_km.abs() * 1000.0;
        if cfg.kind == ControllerKind::External && move_m > cfg.grid.max_move_m() + 1e-6 {
            report.warnings.push(format!(
                "interval {k}: the setpoint asks for a move of {} m, more than r_max * tau = {} m; {}",
                Num(move_m),
                Num(cfg.grid.max_move_m()),
                match cfg.motion {
                    Motion::Step => "applied as one step at the cost k3 v^2 |u|",
                    Motion::Ramp => "the ramp continues into the next interval",
                }
            ));
        }
        let motion = cfg.motion;
        let gate_h = cfg.grid.heights_m()[a_cur];
        let run = &mut self.run;
        run.a_prev = a_prev;
        run.a_cur = a_cur;
        run.move_km = move_km;
        if move_km != 0.0 {
            run.moves += 1;
        }
        if motion == Motion::Step {
            run.altitude_m = gate_h;
        }
        run.elapsed = 0.0;
        run.wind_sum = [0.0; GATES];
        run.wind_const = [true; GATES];
        run.interval_energy = 0.0;
        run.open = true;
        self.reals[slot!(Move)] = move_km;
        self.ints[slot!(Interval)] = k.min(i32::MAX as u64) as i32;
        self.ints[slot!(Moves)] = self.run.moves.min(i32::MAX as u64) as i32;
        Ok(())
    }

    /// Average of the input at record gate `i` over the interval so far.
    fn reading(&self, i: usize) -> f64 {
        if self.run.wind_const[i] || self.run.elapsed <= 0.0 {
            self.run.wind_first[i]
        } else {
            self.run.wind_sum[i] / self.run.elapsed
        }
    }

    /// Advances the plant by `dt` seconds within the current interval.
    fn integrate(&mut self, dt: f64) {
        let wind: [f64; GATES] = self.reals[slot!(Wind)..slot!(Wind, GATES)].try_into().expect("GATES winds");
        {
            let run = &mut self.run;
            for (i, &w) in wind.iter().enumerate() {
                if run.elapsed == 0.0 {
                    run.wind_first[i] = w;
                } else if w != run.wind_first[i] {
                    run.wind_const[i] = false;
                }
                run.wind_sum[i] += w * dt;
            }
            run.elapsed += dt;
        }
        let cfg = self.cfg.as_ref().expect("configured");
        let p = &cfg.params;
        // The power under the interval's export limit (METHOD.md 14): with
        // none, the parts are the uncapped ones and nothing is curtailed.
        let cap = self.run.cap_kw;
        let (v, (parts, curtailed), altitude) = match cfg.motion {
            Motion::Step => {
                let v = wind[cfg.grid.record_index()[self.run.a_cur]];
                {
                    let h = cfg.grid.heights_m()[self.run.a_cur];
                    (v, capped_parts(p, self.run.move_km, v, h, cap), h)
                }
            }
            Motion::Ramp => {
                // The altitude moves at r_max until it reaches the target, then
                // rests there: the step splits into a moving part (hub wind at
                // its mid altitude) and a resting part (wind at the gate), and
                // the outputs are the step's time averages.
                let target = cfg.grid.heights_m()[self.run.a_cur];
                let rate = p.r_max * 1000.0 / 60.0; // m/s
                let dh = (target - self.run.altitude_m).clamp(-rate * dt, rate * dt);
                let t_move = (dh.abs() / rate).min(dt);
                let t_rest = dt - t_move;
                let v_move = interpolate(&cfg.gate_heights, &wind, self.run.altitude_m + 0.5 * dh);
                let v_rest = interpolate(&cfg.gate_heights, &wind, self.run.altitude_m + dh);
                let (moving, cut_moving) = capped_parts(p, 0.0, v_move, self.run.altitude_m + 0.5 * dh, cap);
                let (resting, cut_resting) = capped_parts(p, 0.0, v_rest, self.run.altitude_m + dh, cap);
                let avg = |a: f64, b: f64| (a * t_move + b * t_rest) / dt;
                let parts = planner::power::Power {
                    p1: avg(moving.p1, resting.p1),
                    p2: avg(moving.p2, resting.p2),
                    // p3(t) = k3 v^2 |dh/dt| tau with dh/dt in km/s (METHOD.md
                    // section 10): over the step, k3 v^2 |dh| tau / dt.
                    p3: p.k3 * v_move * v_move * (dh.abs() / 1000.0) * p.tau_s / dt,
                };
                let v = if t_move > 0.0 { avg(v_move, v_rest) } else { v_rest };
                (v, (parts, avg(cut_moving, cut_resting)), self.run.altitude_m + dh)
            }
        };
        let net = parts.net();
        self.run.altitude_m = altitude;
        self.run.interval_energy += net * dt / 3600.0;
        let r = &mut self.reals;
        r[slot!(Altitude)] = altitude;
        r[slot!(NetPower)] = net;
        r[slot!(P1)] = parts.p1;
        r[slot!(P2)] = parts.p2;
        r[slot!(P3)] = parts.p3;
        r[slot!(HubWind)] = v;
        r[slot!(CurtailedPower)] = curtailed;
        r[slot!(Energy)] = self.run.energy_done + self.run.interval_energy;
        for i in 0..GATES {
            let observed = cfg.operating[i].is_some_and(|j| cfg.sensor.observes(self.run.a_cur, j));
            self.bools[slot!(Observed, i)] = observed;
            self.reals[slot!(Reading, i)] = if observed { self.reading(i) } else { 0.0 };
        }
    }

    /// Closes interval `k`: final readings, forecast, the next decision.
    fn finish_interval(&mut self) -> Result<(), ModelError> {
        let cfg = self.cfg.as_ref().expect("configured");
        let a = self.run.a_cur;
        let readings: Vec<f64> = cfg
            .grid
            .record_index()
            .iter()
            .enumerate()
            .map(|(j, &i)| if cfg.sensor.observes(a, j) { self.reading(i) } else { f64::NAN })
            .collect();
        let n = cfg.grid.len();
        let record_index = cfg.grid.record_index().to_vec();
        let kind = cfg.kind;
        let reach = cfg.grid.reach(a);
        self.run.energy_done += self.run.interval_energy;
        self.run.interval_energy = 0.0;
        // The next interval's export limit, sampled at this epoch.
        let cap_kw = self.export_limit()?;
        let t = usize::try_from(self.run.k).map_err(|_| ModelError(format!("interval {} out of range", self.run.k)))?;
        self.run.k += 1;
        self.run.open = false;
        self.run.cap_kw = cap_kw;
        let policy = &self.cfg.as_ref().expect("configured").policy;
        let (fc, next) = policy.epoch(t, a, &readings, kind != ControllerKind::External, cap_kw).map_err(ModelError)?;
        if fc.len() != n {
            return err(format!("internal error: forecast has {} gates, expected {n}", fc.len()));
        }
        for (j, &(m, s)) in fc.iter().enumerate() {
            if !(m.is_finite() && s.is_finite()) {
                return err(format!(
                    "internal error: forecast at operating gate {j} is not finite ({}, {})",
                    Num(m),
                    Num(s)
                ));
            }
            self.reals[slot!(ForecastMean, record_index[j])] = m;
            self.reals[slot!(ForecastStd, record_index[j])] = s;
        }
        if let Some(next) = next {
            if !reach.contains(&next) {
                return err(format!("internal error: the planner chose gate {next}, not reachable from gate {a}"));
            }
            self.run.planned = next;
        }
        Ok(())
    }

    /// The cap the `export_limit` input holds now (kW; `+inf` for none).
    fn export_limit(&self) -> Result<f64, ModelError> {
        let s = var::lookup(Store::Real, var::vr(var::Id::ExportLimit, 0)).expect("export_limit is a Real");
        check_export_limit(s, self.reals[slot!(ExportLimit)])
    }

    pub(super) fn update_planned_output(&mut self) {
        let cfg = self.cfg();
        let planned = match cfg.kind {
            ControllerKind::External => {
                let sp = self.reals[slot!(Setpoint)];
                if check_setpoint(&cfg.params, sp).is_ok() {
                    cfg.grid.heights_m()[nearest(cfg.grid.heights_m(), sp)]
                } else {
                    self.reals[slot!(PlannedAltitude)]
                }
            }
            _ => cfg.grid.heights_m()[self.run.planned],
        };
        self.reals[slot!(PlannedAltitude)] = planned;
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
