//! The plant's power model (METHOD.md section 2, paper eq. 7, and section
//! 12): generated power minus the cost of holding and of adjusting altitude.
//!
//! The generated power `p1` is the paper's buoyant turbine, `k1 min(v_r,
//! v)^3`, or a power surface `P_gen(v, h)` read from a table ([`table`]);
//! [`PowerModel`] says which. Every power of the library (objectives,
//! simulator, baselines, convex planners, metrics, the FMU) is computed by
//! the functions of this module, through [`crate::plant`] where it is that
//! of a set of parameters: this module names no parameters, so that
//! [`Params`](crate::config::Params) can hold a [`PowerModel`].

pub mod table;

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::{Path, PathBuf};
use std::sync::Arc;
pub use table::{PowerTable, PowerTableError, TableColumn};

/// Power of one interval, split into its three parts (kW).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Power {
    /// Generated power `P_gen(v, h)`: `k1 * min(v_r, v)^3` with the paper's model.
    pub p1: f64,
    /// Holding cost `k2 * v^2`.
    pub p2: f64,
    /// Adjustment cost `k3 * v^2 * |u|`.
    pub p3: f64,
}

impl Power {
    /// Net power `p1 - p2 - p3` (kW); may be negative.
    pub fn net(&self) -> f64 {
        self.p1 - self.p2 - self.p3
    }
}

/// Where the generated power `p1` comes from.
///
/// In parameter files and in the `params` of reports it is the key
/// `power_table`: absent (or empty in a parameter file) for the paper's
/// model, else the table's path.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum PowerModel {
    /// METHOD.md section 2: `k1 min(v_r, v)^3`.
    #[default]
    Paper,
    /// METHOD.md section 12: `P_gen(v, h)` from a table.
    Table(Arc<PowerTable>),
    /// A table named by a parameter file (`power_table = "FILE"`) and not read
    /// yet: [`PowerModel::resolve`] reads it; [`Params::validate`](crate::config::Params::validate) refuses it.
    Unread(PathBuf),
}

/// The power model as reports name it (`"power"`): `{"model": "paper"}` or
/// `{"model": "table", "path", "sha256", "speeds", "heights"}`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum PowerInfo {
    /// METHOD.md section 2.
    #[default]
    Paper,
    /// A table (METHOD.md section 12).
    Table {
        /// Where the table was read from.
        path: String,
        /// SHA-256 of its bytes (hex).
        sha256: String,
        /// Its wind speeds (m/s).
        speeds: Vec<f64>,
        /// Its heights (m).
        heights: Vec<f64>,
    },
}

impl PowerModel {
    /// Whether this is the paper's model.
    pub fn is_paper(&self) -> bool {
        matches!(self, PowerModel::Paper)
    }

    /// The table, if the model is one that has been read.
    pub fn table(&self) -> Option<&PowerTable> {
        match self {
            PowerModel::Table(t) => Some(t),
            _ => None,
        }
    }

    /// A table model read from `path`; the empty path names no table: the
    /// paper's model, as an empty `power_table` does everywhere (the CLI's
    /// `--power-table ""`, a parameter file, Python, a sweep, the FMU).
    pub fn read(path: impl AsRef<Path>) -> Result<PowerModel, PowerTableError> {
        let path = path.as_ref();
        if path.as_os_str().is_empty() {
            return Ok(PowerModel::Paper);
        }
        Ok(PowerModel::Table(Arc::new(PowerTable::read(path)?)))
    }

    /// Reads an [`PowerModel::Unread`] table, its relative path taken from
    /// `base` (the folder of the parameter file that named it); the other
    /// models are returned as they are.
    pub fn resolve(self, base: &Path) -> Result<PowerModel, PowerTableError> {
        match self {
            PowerModel::Unread(p) => PowerModel::read(base.join(p)),
            other => Ok(other),
        }
    }

    /// What reports say of the model.
    pub fn info(&self) -> PowerInfo {
        match self {
            PowerModel::Table(t) => PowerInfo::Table {
                path: t.path.clone(),
                sha256: t.sha256.clone(),
                speeds: t.speeds().to_vec(),
                heights: t.heights().to_vec(),
            },
            PowerModel::Unread(p) => PowerInfo::Table {
                path: p.display().to_string(),
                sha256: String::new(),
                speeds: Vec::new(),
                heights: Vec::new(),
            },
            PowerModel::Paper => PowerInfo::Paper,
        }
    }
}

impl Serialize for PowerModel {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            PowerModel::Paper => s.serialize_none(),
            PowerModel::Table(t) => s.serialize_str(&t.path),
            PowerModel::Unread(p) => s.serialize_str(&p.display().to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for PowerModel {
    /// A path (the table is read later, [`PowerModel::resolve`]); the empty
    /// path is the paper's model.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let path = PathBuf::deserialize(d)?;
        Ok(if path.as_os_str().is_empty() { PowerModel::Paper } else { PowerModel::Unread(path) })
    }
}

/// The generated power `p1` at one height, for evaluating many wind speeds there.
#[derive(Debug, Clone, Copy)]
pub enum Generation<'a> {
    /// `k1 min(v_r, v)^3`.
    Paper {
        /// Generation constant.
        k1: f64,
        /// Rated wind speed (m/s).
        v_r: f64,
    },
    /// `P_gen(v, h)` of a table at the height.
    Table(TableColumn<'a>),
    /// A table not read: every power is NaN (never reached: validation
    /// refuses such parameters).
    Unread,
}

impl Generation<'_> {
    /// `p1` (kW) at wind speed `v` (m/s).
    #[inline]
    pub fn p1(&self, v: f64) -> f64 {
        match self {
            Generation::Paper { k1, v_r } => paper_p1(*k1, *v_r, v),
            Generation::Table(c) => c.p_gen(v),
            Generation::Unread => f64::NAN,
        }
    }
}

/// Net power `p1(v) - hold v^2` (kW) for the hold coefficient `hold = k2 +
/// k3 |u|`: the form the objectives evaluate once per move length.
#[inline]
pub fn power_at_hold(gen: &Generation<'_>, hold: f64, v: f64) -> f64 {
    net_at_hold(gen.p1(v), hold, v)
}

/// The paper's generated power `k1 min(v_r, v)^3` (kW): the one place its
/// formula is written.
#[inline(always)]
pub fn paper_p1(k1: f64, v_r: f64, v: f64) -> f64 {
    let vg = v.min(v_r);
    k1 * vg * vg * vg
}

/// Net power `p1 - hold v^2` (kW) from a generated power `p1` already known
/// at wind `v`: the one place the costs are subtracted, for loops that
/// look `p1` up once and evaluate many holds.
#[inline(always)]
pub fn net_at_hold(p1: f64, hold: f64, v: f64) -> f64 {
    p1 - hold * v * v
}

/// The generated power under an export limit `c` (kW, METHOD.md 14):
/// `min(p1, c)`, the one place the cap is applied. A cap of `+inf` (none)
/// leaves `p1`'s bits as they are, and so does a NaN `p1`.
#[inline(always)]
pub fn cap_p1(p1: f64, c: f64) -> f64 {
    if p1 > c {
        c
    } else {
        p1
    }
}
