//! The configuration of a run: the parameters read from the stores and
//! validated together at `fmi2ExitInitializationMode` (and again for a
//! restored running state), the grid, the controller and the motion, and
//! the checks of a setpoint and of a time against them.

use super::{err, Model, ModelError, MAX_TIME_OVER_TAU};
use crate::controller::{self, Controller, ControllerKind, Motion, Sensor};
use crate::variables::{self as var, Id, GATES};
use planner::config::check_sigma;
use planner::config::limits::MAX_TABLE_BYTES;
use planner::files;
use planner::forecast::Fitted;
use planner::num::Num;
use planner::power::{PowerModel, PowerTable};
use planner::{Grid, Params};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The power table of a run (METHOD.md section 12): the file's bytes as
/// read at initialization (what a saved state holds) and the table parsed
/// from them, named by the `power_table` parameter as given.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LoadedTable {
    pub(super) bytes: Vec<u8>,
    pub(super) table: Arc<PowerTable>,
}

impl LoadedTable {
    /// Parses `bytes` as the table `name` (the `power_table` parameter).
    pub(super) fn parse(name: &str, bytes: Vec<u8>) -> Result<LoadedTable, String> {
        let table = PowerTable::parse(name, &bytes).map_err(|e| e.to_string())?;
        Ok(LoadedTable { bytes, table: Arc::new(table) })
    }
}

/// Configuration derived from the parameters at initialization (not saved:
/// rebuilt from the stored parameter values on restore).
pub(super) struct Config {
    pub(super) params: Params,
    pub(super) grid: Grid,
    pub(super) sensor: Sensor,
    pub(super) kind: ControllerKind,
    pub(super) motion: Motion,
    /// Operating index of each record gate, if it is operating.
    pub(super) operating: [Option<usize>; GATES],
    pub(super) gate_heights: [f64; GATES],
    pub(super) policy: Controller,
}

impl Model {
    /// Reads and validates the parameters from the stores.
    pub(super) fn configure(&self) -> Result<Config, ModelError> {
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
            power: match &self.table {
                Some(t) => PowerModel::Table(t.table.clone()),
                None => PowerModel::Paper,
            },
        };
        params.validate().map_err(|e| ModelError(format!("invalid parameter: {e}")))?;
        let mut gate_heights = [0.0; GATES];
        gate_heights.copy_from_slice(&self.reals[slot!(GateHeight)..slot!(GateHeight, GATES)]);
        for j in 0..GATES {
            if !gate_heights[j].is_finite() || (j > 0 && gate_heights[j] <= gate_heights[j - 1]) {
                return err(format!(
                    "invalid parameter: gate_height[{}] = {} m: gate heights must be finite and strictly increasing",
                    j + 1,
                    Num(gate_heights[j])
                ));
            }
        }
        let grid = Grid::new(&gate_heights, &params).map_err(|e| ModelError(format!("invalid parameter: {e}")))?;
        let alpha = r(Id::Alpha);
        if !(alpha > 0.0 && alpha <= 1.0) {
            return err(format!("invalid parameter: alpha = {} must lie in (0, 1]", Num(alpha)));
        }
        let sigma = [r(Id::SigmaHh), r(Id::SigmaHt), r(Id::SigmaTt)];
        check_sigma(sigma[0], sigma[1], sigma[2]).map_err(|e| ModelError(format!("invalid parameter: {e}")))?;
        let sensor = controller::sensor_from_fmi(i(Id::Sensor))
            .ok_or_else(|| ModelError(format!("invalid parameter: sensor = {}", i(Id::Sensor))))?;
        let kind = ControllerKind::from_fmi(i(Id::Controller))
            .ok_or_else(|| ModelError(format!("invalid parameter: controller = {}", i(Id::Controller))))?;
        let motion = Motion::from_fmi(i(Id::Motion))
            .ok_or_else(|| ModelError(format!("invalid parameter: motion = {}", i(Id::Motion))))?;
        let cap_blind = self.bools[var::offset(Id::CapBlind)];
        let fitted = self.fitted(&grid, sigma)?;
        let policy = Controller::new(&controller::Setup {
            params: &params,
            grid: &grid,
            sigma,
            sensor,
            kind,
            alpha,
            cap_blind,
            fitted: &fitted,
        })
        .map_err(ModelError)?;
        let mut operating = [None; GATES];
        for (j, &rec) in grid.record_index().iter().enumerate() {
            operating[rec] = Some(j);
        }
        Ok(Config { params, grid, sensor, kind, motion, operating, gate_heights, policy })
    }
}

impl Model {
    /// The forecast model and its fitted values from the parameters
    /// (`forecast`, `shear_exponent` with `sigma` as `Sigma_b`, the `gp_*`
    /// and the climatology at the operating gates), checked against the
    /// planner's limits.
    fn fitted(&self, grid: &Grid, sigma: [f64; 3]) -> Result<Fitted, ModelError> {
        let r = |id: Id| self.reals[var::offset(id)];
        let i = |id: Id| self.ints[var::offset(id)];
        let model = controller::FORECASTS
            .from_fmi(i(Id::Forecast))
            .ok_or_else(|| ModelError(format!("invalid parameter: forecast = {}", i(Id::Forecast))))?;
        let gp_kernel = controller::KERNELS
            .from_fmi(i(Id::GpKernel))
            .ok_or_else(|| ModelError(format!("invalid parameter: gp_kernel = {}", i(Id::GpKernel))))?;
        let climatology: Vec<f64> = grid.record_index().iter().map(|&g| self.reals[slot!(Climatology, g)]).collect();
        controller::FitParams {
            model,
            sigma,
            shear_exponent: r(Id::ShearExponent),
            climatology: &climatology,
            heights: grid.heights_m(),
            gp_variance: r(Id::GpVariance),
            gp_kernel,
            gp_length_height: r(Id::GpLengthHeight),
            gp_length_time: r(Id::GpLengthTime),
            gp_noise: r(Id::GpNoise),
        }
        .fitted()
        .map_err(ModelError)
    }

    /// Where the `power_table` parameter `given` is read from: as given when
    /// absolute; a relative name (without `..`) inside the FMU's resources
    /// folder when the instance has one, resolved through symlinks and
    /// refused when it resolves outside the folder; relative to the working
    /// directory when the importer gave no resources folder.
    fn table_path(&self, given: &str) -> Result<PathBuf, String> {
        use std::path::Component;
        let p = Path::new(given);
        if p.is_absolute() {
            return Ok(p.to_path_buf());
        }
        if !p.components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir)) {
            return Err("a relative name may not contain `..` (it names a file inside the FMU's resources \
                        folder); give an absolute path for a file elsewhere"
                .into());
        }
        let Some(dir) = &self.resources else {
            return Ok(p.to_path_buf());
        };
        let candidate = dir.join(p);
        let io = |what: &Path, e: std::io::Error| format!("{}: {e}", what.display());
        let root = dir.canonicalize().map_err(|e| io(dir, e))?;
        let real = candidate.canonicalize().map_err(|e| io(&candidate, e))?;
        if !real.starts_with(&root) {
            return Err(format!(
                "{} resolves outside the FMU's resources folder {} (a symbolic link out of it); \
                 give the file's absolute path to read it",
                candidate.display(),
                root.display()
            ));
        }
        Ok(real)
    }

    /// Reads and checks the table the `power_table` parameter names (none
    /// when it is empty, the paper's power model): a regular file of at most
    /// `MAX_TABLE_BYTES`, checked before it is opened (a FIFO or a device
    /// is refused from its metadata, before it could block the host;
    /// `planner::files`), parsed as METHOD.md section 12 specifies; an error
    /// names the file, and the line and column of a bad cell.
    pub(super) fn load_table(&self) -> Result<Option<LoadedTable>, ModelError> {
        let given = &self.strings[var::offset(Id::PowerTable)];
        if given.is_empty() {
            return Ok(None);
        }
        let refuse = |why: String| {
            let looked = match &self.resources {
                Some(dir) if !Path::new(given).is_absolute() => {
                    format!(" (a relative name is looked for in the FMU's resources folder {})", dir.display())
                }
                _ => String::new(),
            };
            ModelError(format!("invalid parameter: power_table = {given:?}: {why}{looked}"))
        };
        let path = self.table_path(given).map_err(refuse)?;
        let bytes = files::read_regular(&path, MAX_TABLE_BYTES, "limits::MAX_TABLE_BYTES")
            .map_err(|e| refuse(e.to_string()))?;
        let t = LoadedTable::parse(given, bytes)
            .map_err(|e| ModelError(format!("invalid parameter: power_table (read from {}): {e}", path.display())))?;
        Ok(Some(t))
    }
}

/// Refuses a time beyond `|t| <= MAX_TIME_OVER_TAU * tau`.
pub(super) fn check_time_range(what: &str, t: f64, tau: f64) -> Result<(), ModelError> {
    let max = MAX_TIME_OVER_TAU * tau;
    if t.abs() <= max {
        Ok(())
    } else {
        err(format!(
            "{what} = {} s lies beyond |t| <= {} tau = {} s (tau = {} s): \
             the FMU's time resolution would no longer separate planning intervals",
            Num(t),
            Num(MAX_TIME_OVER_TAU),
            Num(max),
            Num(tau)
        ))
    }
}

pub(super) fn check_setpoint(params: &Params, sp: f64) -> Result<(), ModelError> {
    if sp.is_finite() && sp >= params.h_min && sp <= params.h_max {
        Ok(())
    } else {
        err(format!(
            "altitude_setpoint = {} m lies outside [h_min, h_max] = [{}, {}] m",
            Num(sp),
            Num(params.h_min),
            Num(params.h_max)
        ))
    }
}
