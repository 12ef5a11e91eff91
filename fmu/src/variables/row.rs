//! What one row of the variable table says ([`Spec`]): its identity,
//! causality, variability, type (and the store and FMI 3.0 type that
//! follow from it), start value and unit; and the value-reference bases of
//! the stores.

use crate::controller;

/// Number of gates (wind inputs, gate heights, per-gate outputs). Fixed by the
/// model description; the gates' heights are parameters.
pub const GATES: usize = 18;

/// First value reference of Integer and Enumeration variables.
pub const INT_BASE: u32 = 1000;
/// First value reference of Boolean variables.
pub const BOOL_BASE: u32 = 2000;
/// First value reference of String variables (above FMI 3's `time`).
pub const STRING_BASE: u32 = 4000;
/// Longest value of a String variable (bytes): a path of `PATH_MAX`.
pub const MAX_STRING_BYTES: usize = 4096;

/// Identifies one row of [`SPECS`](super::SPECS).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)] // each variant is documented by its row's description
pub enum Id {
    HMin,
    HMax,
    RMax,
    Tau,
    VR,
    K1,
    K2,
    K3,
    VCap,
    HStart,
    Alpha,
    SigmaHh,
    SigmaHt,
    SigmaTt,
    GateHeight,
    Horizon,
    Samples,
    Sensor,
    Controller,
    Motion,
    PowerTable,
    Wind,
    Setpoint,
    Altitude,
    NetPower,
    P1,
    P2,
    P3,
    Energy,
    HubWind,
    Move,
    PlannedAltitude,
    Reading,
    ForecastMean,
    ForecastStd,
    Moves,
    Interval,
    Observed,
    CurtailedPower,
    ExportLimit,
    CapBlind,
    Forecast,
    ShearExponent,
    Climatology,
    GpVariance,
    GpKernel,
    GpLengthHeight,
    GpLengthTime,
    GpNoise,
}

/// FMI 2.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer before initialization.
    Parameter,
    /// Set by the importer at communication points.
    Input,
    /// Computed by the FMU.
    Output,
}

/// FMI 2.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// Changes only at communication points (piecewise constant).
    Discrete,
    /// May change continuously in time.
    Continuous,
}

/// Enumeration types of the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    /// `planner::sensor::Sensor`.
    Sensor,
    /// The altitude controller.
    Controller,
    /// Step or ramp motion.
    Motion,
    /// `planner::forecast::ForecastModel`.
    Forecast,
    /// `planner::forecast::gpkf::Kernel`.
    Kernel,
}

impl EnumType {
    /// Every enumeration type, in `TypeDefinitions` order.
    pub const ALL: [EnumType; 5] =
        [EnumType::Sensor, EnumType::Controller, EnumType::Motion, EnumType::Forecast, EnumType::Kernel];

    /// Type name in `TypeDefinitions`.
    pub fn name(self) -> &'static str {
        match self {
            EnumType::Sensor => controller::SENSORS.name,
            EnumType::Controller => controller::CONTROLLERS.name,
            EnumType::Motion => controller::MOTIONS.name,
            EnumType::Forecast => controller::FORECASTS.name,
            EnumType::Kernel => controller::KERNELS.name,
        }
    }

    /// Items `(value, name, description)`; values start at 1.
    pub fn items(self) -> Vec<(i32, &'static str, &'static str)> {
        match self {
            EnumType::Sensor => controller::SENSORS.values(),
            EnumType::Controller => controller::CONTROLLERS.values(),
            EnumType::Motion => controller::MOTIONS.values(),
            EnumType::Forecast => controller::FORECASTS.values(),
            EnumType::Kernel => controller::KERNELS.values(),
        }
    }
}

/// Data type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer` (FMI 3: `Int32`).
    Integer,
    /// A count that never goes below 0: `fmi2Integer` in FMI 2, `UInt64`
    /// in FMI 3 (stored as the Integers are).
    Count,
    /// `fmi2Integer` with a declared enumeration type.
    Enum(EnumType),
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl Ty {
    /// Which store holds the values of this type.
    pub const fn store(self) -> Store {
        match self {
            Ty::Real => Store::Real,
            Ty::Integer | Ty::Count | Ty::Enum(_) => Store::Int,
            Ty::Boolean => Store::Bool,
            Ty::String => Store::String,
        }
    }
}

/// FMI 3.0 data types (the FMI 3 view of [`Ty`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    /// `fmi3Float64`.
    Float64,
    /// `fmi3Int32`.
    Int32,
    /// `fmi3UInt64`.
    UInt64,
    /// An enumeration, accessed as `fmi3Int64` (FMI 3.0, section 2.4.7).
    Enumeration(EnumType),
    /// `fmi3Boolean`.
    Boolean,
    /// `fmi3String`.
    String,
}

impl Fmi3Type {
    /// Element name in `ModelVariables` (and the accessor's type name).
    pub fn name(self) -> &'static str {
        match self {
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::UInt64 => "UInt64",
            Fmi3Type::Enumeration(_) => "Enumeration",
            Fmi3Type::Boolean => "Boolean",
            Fmi3Type::String => "String",
        }
    }
}

impl Ty {
    /// The FMI 3.0 type of a variable of this type.
    pub const fn fmi3(self) -> Fmi3Type {
        match self {
            Ty::Real => Fmi3Type::Float64,
            Ty::Integer => Fmi3Type::Int32,
            Ty::Count => Fmi3Type::UInt64,
            Ty::Enum(e) => Fmi3Type::Enumeration(e),
            Ty::Boolean => Fmi3Type::Boolean,
            Ty::String => Fmi3Type::String,
        }
    }
}

/// The four value stores of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Store {
    /// `f64` values, value references `0..`.
    Real,
    /// `i32` values, value references `INT_BASE..`.
    Int,
    /// `bool` values, value references `BOOL_BASE..`.
    Bool,
    /// Text values, value references `STRING_BASE..`.
    String,
}

impl Store {
    /// Value reference of the store's first value.
    pub const fn base(self) -> u32 {
        match self {
            Store::Real => 0,
            Store::Int => INT_BASE,
            Store::Bool => BOOL_BASE,
            Store::String => STRING_BASE,
        }
    }
}

/// Start value of a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// No start value (calculated outputs).
    None,
    /// A constant.
    Value(f64),
    /// Gate `j` (0-based) at `first + j * spacing` metres.
    Gates {
        /// Height of the first gate (m).
        first: f64,
        /// Spacing (m).
        spacing: f64,
    },
    /// Entry `0` (hh), `1` (ht) or `2` (tt) of the Sigma estimated from the
    /// default record ([`crate::controller::default_sigma`]).
    Sigma(usize),
    /// A text (String variables).
    Text(&'static str),
}

/// One row of the table: a scalar (`count == 1`) or a per-gate array.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// Row identity, used by the model to address its store slots.
    pub id: Id,
    /// Name; arrays get `name[1]..name[count]`.
    pub name: &'static str,
    /// 1 or [`GATES`].
    pub count: usize,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Data type.
    pub ty: Ty,
    /// Unit name (one of [`UNITS`](super::UNITS)).
    pub unit: Option<&'static str>,
    /// Description; for arrays the gate number is appended.
    pub description: &'static str,
    /// Start value.
    pub start: Start,
    /// Smallest valid value.
    pub min: Option<f64>,
    /// Largest valid value.
    pub max: Option<f64>,
    /// For outputs: the knowns their initial value depends on
    /// (ModelStructure/InitialUnknowns); every element of each listed row.
    pub initial_deps: &'static [Id],
}

/// A unit definition: name, SI base-unit exponents `(kg, m, s)` and factor.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    /// Unit name as used by variables.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Factor to the SI base unit.
    pub factor: f64,
    /// Name of the FMI 3.0 `Float64Type` that carries this unit (FMI 3.0
    /// variables name their unit through `declaredType`, as the Reference
    /// FMUs do).
    pub type_name: &'static str,
    /// Its `quantity`.
    pub quantity: &'static str,
}
