//! The variable table: the single source of truth for every FMU variable.
//!
//! Each [`Spec`] row declares one scalar or one per-gate array (value
//! reference block, name, causality, variability, type, unit, description,
//! start, min/max, initial dependencies). The model stores values in three
//! flat stores (Real, Integer incl. Enumeration, Boolean) whose offsets are
//! computed from this table at compile time (a fourth store holds the
//! String parameter `power_table`), and `modelDescription.xml` plus
//! `documentation/index.html` are generated from it ([`crate::xml`]).
//!
//! The FMI 3.0 interface is a view of the same table, not a second one
//! ([`Var3`]): each row is one FMI 3 variable, a per-gate row one array
//! variable of [`GATES`] elements whose value reference is that of its first
//! element here, so both interfaces address the same store slots; the FMI 3
//! data type follows from the row's [`Ty`] ([`Ty::fmi3`]). FMI 3 adds the
//! independent variable `time` ([`TIME_VR`]).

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

/// Identifies one row of [`SPECS`].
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
}

impl EnumType {
    /// Type name in `TypeDefinitions`.
    pub fn name(self) -> &'static str {
        match self {
            EnumType::Sensor => controller::SENSORS.name,
            EnumType::Controller => controller::CONTROLLERS.name,
            EnumType::Motion => controller::MOTIONS.name,
        }
    }

    /// Items `(value, name, description)`; values start at 1.
    pub fn items(self) -> Vec<(i32, &'static str, &'static str)> {
        match self {
            EnumType::Sensor => controller::SENSORS.values(),
            EnumType::Controller => controller::CONTROLLERS.values(),
            EnumType::Motion => controller::MOTIONS.values(),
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

    /// Number of values in the store.
    #[allow(clippy::len_without_is_empty)] // no store is empty
    pub const fn len(self) -> usize {
        match self {
            Store::Real => N_REAL,
            Store::Int => N_INT,
            Store::Bool => N_BOOL,
            Store::String => N_STRING,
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
    /// Unit name (one of [`UNITS`]).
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

/// Every unit used by [`SPECS`].
pub const UNITS: &[Unit] = &[
    Unit { name: "m", kg: 0, m: 1, s: 0, factor: 1.0, type_name: "Length", quantity: "Length" },
    Unit { name: "km", kg: 0, m: 1, s: 0, factor: 1000.0, type_name: "LengthKm", quantity: "Length" },
    Unit { name: "s", kg: 0, m: 0, s: 1, factor: 1.0, type_name: "Time", quantity: "Time" },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, factor: 1.0, type_name: "Velocity", quantity: "Velocity" },
    Unit {
        name: "km/min",
        kg: 0,
        m: 1,
        s: -1,
        factor: 1000.0 / 60.0,
        type_name: "VelocityKmPerMin",
        quantity: "Velocity",
    },
    Unit {
        name: "m2/s2",
        kg: 0,
        m: 2,
        s: -2,
        factor: 1.0,
        type_name: "VelocityVariance",
        quantity: "VelocityVariance",
    },
    Unit { name: "kW", kg: 1, m: 2, s: -3, factor: 1000.0, type_name: "Power", quantity: "Power" },
    Unit { name: "kWh", kg: 1, m: 2, s: -2, factor: 3.6e6, type_name: "Energy", quantity: "Energy" },
    // k1: kW s^3/m^3 = 1000 kg m^-1
    Unit {
        name: "kW.s3/m3",
        kg: 1,
        m: -1,
        s: 0,
        factor: 1000.0,
        type_name: "PowerPerCubicVelocity",
        quantity: "PowerCoefficient",
    },
    // k2: kW s^2/m^2 = 1000 kg s^-1
    Unit {
        name: "kW.s2/m2",
        kg: 1,
        m: 0,
        s: -1,
        factor: 1000.0,
        type_name: "PowerPerSquaredVelocity",
        quantity: "PowerCoefficient",
    },
    // k3: kW s^2/(m^2 km) = 1 kg m^-1 s^-1
    Unit {
        name: "kW.s2/(m2.km)",
        kg: 1,
        m: -1,
        s: -1,
        factor: 1.0,
        type_name: "PowerPerSquaredVelocityAndClimb",
        quantity: "PowerCoefficient",
    },
];

use crate::controller;
use planner::config::limits;
use Causality::{Input, Output, Parameter};
use Variability::{Continuous, Discrete, Fixed};

/// Knowns that fix the start altitude's gate.
const START_DEPS: &[Id] = &[Id::HMin, Id::HMax, Id::HStart, Id::GateHeight];
/// Knowns that fix the first planned altitude.
const PLAN_DEPS: &[Id] = &[Id::HMin, Id::HMax, Id::HStart, Id::GateHeight, Id::Controller, Id::Setpoint];

const fn param(id: Id, name: &'static str, unit: Option<&'static str>, description: &'static str, start: f64) -> Spec {
    Spec {
        id,
        name,
        count: 1,
        causality: Parameter,
        variability: Fixed,
        ty: Ty::Real,
        unit,
        description,
        start: Start::Value(start),
        min: Some(0.0),
        max: None,
        initial_deps: &[],
    }
}

/// An Integer or Enumeration parameter with values `1..=max`.
const fn count_param(id: Id, name: &'static str, ty: Ty, description: &'static str, start: i32, max: i32) -> Spec {
    Spec { ty, min: Some(1.0), max: Some(max as f64), ..param(id, name, None, description, start as f64) }
}

const fn out(
    id: Id,
    name: &'static str,
    count: usize,
    variability: Variability,
    ty: Ty,
    unit: Option<&'static str>,
    description: &'static str,
) -> Spec {
    Spec {
        id,
        name,
        count,
        causality: Output,
        variability,
        ty,
        unit,
        description,
        start: Start::None,
        min: None,
        max: None,
        initial_deps: &[],
    }
}

/// The table, in model-description order.
pub const SPECS: &[Spec] = &[
    // --- parameters (METHOD.md section 1) ---
    Spec { max: Some(limits::MAX_ALTITUDE_M), ..param(Id::HMin, "h_min", Some("m"), "Lowest operating altitude h_min", 150.0) },
    Spec { max: Some(limits::MAX_ALTITUDE_M), ..param(Id::HMax, "h_max", Some("m"), "Highest operating altitude h_max", 1000.0) },
    Spec {
        max: Some(limits::MAX_R_MAX),
        ..param(Id::RMax, "r_max", Some("km/min"), "Climb/descent rate limit r_max (> 0)", 0.01)
    },
    Spec {
        min: Some(limits::TAU_S.0),
        max: Some(limits::TAU_S.1),
        ..param(
            Id::Tau,
            "tau",
            Some("s"),
            "Planning interval tau: wind inputs are averages over intervals of this length, epochs fall every tau",
            1800.0,
        )
    },
    Spec { max: Some(limits::MAX_SPEED_M_S), ..param(Id::VR, "v_r", Some("m/s"), "Rated wind speed v_r (> 0)", 12.0) },
    Spec {
        max: Some(limits::MAX_K),
        ..param(Id::K1, "k1", Some("kW.s3/m3"), "Generation constant k1 of p1 = k1 min(v_r, v)^3", 0.0579)
    },
    Spec { max: Some(limits::MAX_K), ..param(Id::K2, "k2", Some("kW.s2/m2"), "Hold constant k2 of p2 = k2 v^2", 0.09) },
    Spec {
        max: Some(limits::MAX_K),
        ..param(Id::K3, "k3", Some("kW.s2/(m2.km)"), "Adjustment constant k3 of p3 = k3 v^2 |u|", 1.08)
    },
    Spec {
        max: Some(limits::MAX_SPEED_M_S),
        ..param(Id::VCap, "v_cap", Some("m/s"), "Forecast truncation bound v_cap (> 0)", 17.0)
    },
    Spec {
        max: Some(limits::MAX_ALTITUDE_M),
        ..param(
        Id::HStart,
        "h_start",
        Some("m"),
            "Altitude before the first interval (snapped to the nearest operating gate, ties lower); within [h_min, h_max]",
            150.0,
        )
    },
    Spec {
        max: Some(1.0),
        ..param(Id::Alpha, "alpha", None, "Quantile level alpha of the UCB objective, in (0, 1]", 0.6)
    },
    Spec {
        start: Start::Sigma(0),
        max: Some(limits::MAX_SIGMA),
        ..param(
            Id::SigmaHh,
            "sigma_hh",
            Some("m2/s2"),
            "Forecast Sigma entry E[D_h^2] (gate-to-gate differences); default estimated from the default record",
            0.0,
        )
    },
    Spec {
        start: Start::Sigma(1),
        min: Some(-limits::MAX_SIGMA),
        max: Some(limits::MAX_SIGMA),
        ..param(
            Id::SigmaHt,
            "sigma_ht",
            Some("m2/s2"),
            "Forecast Sigma entry E[D_h D_t]; default estimated from the default record",
            0.0,
        )
    },
    Spec {
        start: Start::Sigma(2),
        max: Some(limits::MAX_SIGMA),
        ..param(
            Id::SigmaTt,
            "sigma_tt",
            Some("m2/s2"),
            "Forecast Sigma entry E[D_t^2] (interval-to-interval differences); default estimated from the default record",
            0.0,
        )
    },
    Spec {
        count: GATES,
        start: Start::Gates { first: 150.0, spacing: 50.0 },
        max: Some(limits::MAX_ALTITUDE_M),
        ..param(
            Id::GateHeight,
            "gate_height",
            Some("m"),
            "Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes",
            0.0,
        )
    },
    count_param(Id::Horizon, "horizon", Ty::Integer, "Planning horizon T in intervals", 3, limits::MAX_HORIZON as i32),
    count_param(Id::Samples, "samples", Ty::Integer, "Quantile samples n per forecast", 100, limits::MAX_SAMPLES as i32),
    count_param(
        Id::Sensor,
        "sensor",
        Ty::Enum(EnumType::Sensor),
        "Wind sensor configuration (what is observed after each interval)",
        2,
        controller::SENSORS.max(),
    ),
    count_param(
        Id::Controller,
        "controller",
        Ty::Enum(EnumType::Controller),
        "Altitude controller: external setpoint or the internal planner",
        1,
        controller::CONTROLLERS.max(),
    ),
    count_param(
        Id::Motion,
        "motion",
        Ty::Enum(EnumType::Motion),
        "Altitude motion between gates: step (exact interval semantics) or ramp",
        1,
        controller::MOTIONS.max(),
    ),
    // --- inputs: discrete variability, so that fmpy holds them between samples ---
    Spec {
        id: Id::Wind,
        name: "wind",
        count: GATES,
        causality: Input,
        variability: Discrete,
        ty: Ty::Real,
        unit: Some("m/s"),
        description: "Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max]",
        start: Start::Value(0.0),
        min: Some(0.0),
        max: Some(limits::MAX_SPEED_M_S),
        initial_deps: &[],
    },
    Spec {
        id: Id::Setpoint,
        name: "altitude_setpoint",
        count: 1,
        causality: Input,
        variability: Discrete,
        ty: Ty::Real,
        unit: Some("m"),
        description: "External controller: altitude to fly during the interval starting at this communication point (snapped to the nearest operating gate); within [h_min, h_max]",
        start: Start::Value(150.0),
        min: Some(0.0),
        max: Some(limits::MAX_ALTITUDE_M),
        initial_deps: &[],
    },
    // --- outputs ---
    Spec {
        initial_deps: START_DEPS,
        ..out(Id::Altitude, "altitude", 1, Continuous, Ty::Real, Some("m"), "Altitude flown at the end of the last step")
    },
    out(Id::NetPower, "net_power", 1, Continuous, Ty::Real, Some("kW"), "Net power p1 - p2 - p3 over the last step (may be negative)"),
    out(Id::P1, "p1", 1, Continuous, Ty::Real, Some("kW"), "Generated power p1 over the last step: k1 min(v_r, v)^3, or P_gen(v, h) of the power_table"),
    out(Id::P2, "p2", 1, Continuous, Ty::Real, Some("kW"), "Holding cost k2 v^2 over the last step"),
    out(
        Id::P3,
        "p3",
        1,
        Continuous,
        Ty::Real,
        Some("kW"),
        "Adjustment cost over the last step (step motion: k3 v^2 |u| spread evenly over the interval)",
    ),
    out(Id::Energy, "energy", 1, Continuous, Ty::Real, Some("kWh"), "Cumulative net energy since the start time"),
    out(Id::HubWind, "hub_wind", 1, Continuous, Ty::Real, Some("m/s"), "Wind speed at the hub over the last step"),
    out(Id::Move, "move", 1, Discrete, Ty::Real, Some("km"), "Move u = a_k - a_(k-1) commanded at the start of the current interval"),
    Spec {
        initial_deps: PLAN_DEPS,
        ..out(
            Id::PlannedAltitude,
            "planned_altitude",
            1,
            Discrete,
            Ty::Real,
            Some("m"),
            "Gate to fly in the next interval: the internal controller's decision once the current interval is complete, else the snapped setpoint",
        )
    },
    out(
        Id::Reading,
        "reading",
        GATES,
        Discrete,
        Ty::Real,
        Some("m/s"),
        "Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0",
    ),
    out(
        Id::ForecastMean,
        "forecast_mean",
        GATES,
        Discrete,
        Ty::Real,
        Some("m/s"),
        "Persistence forecast mean at gate i for the next interval (lead 1), updated when an interval completes; 0 at non-operating gates",
    ),
    out(
        Id::ForecastStd,
        "forecast_std",
        GATES,
        Discrete,
        Ty::Real,
        Some("m/s"),
        "Persistence forecast standard deviation at gate i for the next interval (lead 1); 0 at non-operating gates",
    ),
    out(Id::Moves, "moves", 1, Discrete, Ty::Count, None, "Number of intervals started with a nonzero move"),
    out(Id::Interval, "interval", 1, Discrete, Ty::Count, None, "Index k of the current interval (0 = launch interval)"),
    out(
        Id::Observed,
        "observed",
        GATES,
        Discrete,
        Ty::Boolean,
        None,
        "Whether the sensor configuration observes gate i in the current interval",
    ),
    // --- a String parameter, last, so that the other rows keep their
    // positions (and the indices of the FMI 2.0 ModelVariables) ---
    Spec {
        id: Id::PowerTable,
        name: "power_table",
        count: 1,
        causality: Parameter,
        variability: Fixed,
        ty: Ty::String,
        unit: None,
        description: "Power table (METHOD.md section 12): a CSV file of the generated power P_gen(v, h) in kW, header v_m_s then one height (m) per column, one row per wind speed (m/s), bilinear in between; a path, or a file name inside the FMU's resources folder; read and checked at fmi2ExitInitializationMode (an error names its line and column); empty: the paper's k1 min(v_r, v)^3",
        start: Start::Text(""),
        min: None,
        max: None,
        initial_deps: &[],
    },
];

/// Index of `id` in [`SPECS`].
pub const fn row(id: Id) -> usize {
    let mut r = 0;
    while r < SPECS.len() {
        if SPECS[r].id as u8 == id as u8 {
            return r;
        }
        r += 1;
    }
    panic!("id missing from SPECS");
}

const fn same_store(a: Store, b: Store) -> bool {
    a as u8 == b as u8
}

/// Offset of `id`'s first element in its store.
pub const fn offset(id: Id) -> usize {
    let target = row(id);
    let store = SPECS[target].ty.store();
    let mut sum = 0;
    let mut r = 0;
    while r < target {
        if same_store(SPECS[r].ty.store(), store) {
            sum += SPECS[r].count;
        }
        r += 1;
    }
    sum
}

/// Number of values in `store`.
pub const fn store_len(store: Store) -> usize {
    let mut sum = 0;
    let mut r = 0;
    while r < SPECS.len() {
        if same_store(SPECS[r].ty.store(), store) {
            sum += SPECS[r].count;
        }
        r += 1;
    }
    sum
}

/// Number of Real values.
pub const N_REAL: usize = store_len(Store::Real);
/// Number of Integer (and Enumeration) values.
pub const N_INT: usize = store_len(Store::Int);
/// Number of Boolean values.
pub const N_BOOL: usize = store_len(Store::Bool);
/// Number of String values.
pub const N_STRING: usize = store_len(Store::String);

/// Value reference of element `j` (0-based) of row `id`.
pub const fn vr(id: Id, j: usize) -> u32 {
    SPECS[row(id)].ty.store().base() + (offset(id) + j) as u32
}

/// One scalar variable, expanded from a [`Spec`] row.
#[derive(Debug, Clone)]
pub struct Scalar {
    /// The row it comes from.
    pub spec: &'static Spec,
    /// Element index within the row (0 for scalars).
    pub element: usize,
    /// Value reference.
    pub vr: u32,
    /// Full name, e.g. `wind[3]`.
    pub name: String,
    /// Description, with the gate number for arrays.
    pub description: String,
    /// Start value, resolved (`None` for String variables: [`Scalar::text`]).
    pub start: Option<f64>,
    /// Start value of a String variable.
    pub text: Option<&'static str>,
}

/// Every scalar variable in model-description order (1-based index = position + 1).
pub fn scalars() -> &'static [Scalar] {
    static CELL: std::sync::OnceLock<Vec<Scalar>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let sigma = controller::default_sigma();
        let mut v = Vec::new();
        for spec in SPECS {
            for j in 0..spec.count {
                let (name, description) = if spec.count == 1 {
                    (spec.name.to_string(), spec.description.to_string())
                } else {
                    (format!("{}[{}]", spec.name, j + 1), format!("{} (gate {})", spec.description, j + 1))
                };
                let (start, text) = match spec.start {
                    Start::None => (None, None),
                    Start::Value(x) => (Some(x), None),
                    Start::Gates { first, spacing } => (Some(first + spacing * j as f64), None),
                    Start::Sigma(e) => (Some(sigma[e]), None),
                    Start::Text(t) => (None, Some(t)),
                };
                v.push(Scalar { spec, element: j, vr: vr(spec.id, j), name, description, start, text });
            }
        }
        v
    })
}

/// The scalar with value reference `vr` in `store`, if any.
pub fn lookup(store: Store, vr: u32) -> Option<&'static Scalar> {
    let idx = vr.checked_sub(store.base())? as usize;
    if idx >= store.len() {
        return None;
    }
    let s = &scalars()[position(store, idx)];
    debug_assert_eq!(s.vr, vr);
    Some(s)
}

/// Position in [`scalars`] of store slot `idx` (cached per store).
fn position(store: Store, idx: usize) -> usize {
    static CELL: std::sync::OnceLock<[Vec<usize>; 4]> = std::sync::OnceLock::new();
    let maps = CELL.get_or_init(|| {
        let mut maps: [Vec<usize>; 4] = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (p, s) in scalars().iter().enumerate() {
            maps[s.spec.ty.store() as usize].push(p);
        }
        maps
    });
    maps[store as usize][idx]
}

/// Value reference of the FMI 3.0 independent variable `time` (s), the
/// current communication point; read-only. FMI 2.0 has no such variable.
pub const TIME_VR: u32 = 3000;

/// One FMI 3.0 variable: a row of [`SPECS`], an array of `spec.count`
/// elements when per gate. Element `j` is the FMI 2 scalar `vr + j`.
#[derive(Debug, Clone, Copy)]
pub struct Var3 {
    /// The row.
    pub spec: &'static Spec,
    /// Its FMI 3 value reference: that of its first element.
    pub vr: u32,
}

impl Var3 {
    /// The FMI 3 type.
    pub fn ty(&self) -> Fmi3Type {
        self.spec.ty.fmi3()
    }
}

/// Every FMI 3.0 variable but `time`, in model-description order.
pub fn vars3() -> impl Iterator<Item = Var3> {
    SPECS.iter().map(|spec| Var3 { spec, vr: vr(spec.id, 0) })
}

/// The FMI 3.0 variable with value reference `vr` (not `time`), if any.
pub fn lookup3(vr: u32) -> Option<Var3> {
    // A first-element value reference identifies its row; the store lookup
    // is O(1), and the row's first element must be this very scalar.
    let store = if vr >= STRING_BASE {
        Store::String
    } else if vr >= BOOL_BASE {
        Store::Bool
    } else if vr >= INT_BASE {
        Store::Int
    } else {
        Store::Real
    };
    let s = lookup(store, vr)?;
    (s.element == 0).then_some(Var3 { spec: s.spec, vr })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmi3_view_has_one_variable_per_row_on_the_same_slots() {
        let v: Vec<Var3> = vars3().collect();
        assert_eq!(v.len(), SPECS.len());
        for x in &v {
            let found = lookup3(x.vr).expect("every row is found by its value reference");
            assert_eq!(found.spec.id, x.spec.id);
            assert_ne!(x.vr, TIME_VR);
            for j in 1..x.spec.count {
                assert!(lookup3(x.vr + j as u32).is_none(), "element {j} of {} is not a variable", x.spec.name);
            }
        }
        assert_eq!(lookup3(vr(Id::Wind, 0)).unwrap().spec.count, GATES);
        assert_eq!(lookup3(vr(Id::Moves, 0)).unwrap().ty(), Fmi3Type::UInt64);
        assert_eq!(lookup3(vr(Id::Horizon, 0)).unwrap().ty(), Fmi3Type::Int32);
        assert_eq!(lookup3(vr(Id::Sensor, 0)).unwrap().ty(), Fmi3Type::Enumeration(EnumType::Sensor));
        assert!(lookup3(TIME_VR).is_none() && lookup3(BOOL_BASE + N_BOOL as u32).is_none());
    }

    #[test]
    fn value_references_are_unique_and_dense_per_store() {
        let all = scalars();
        let mut seen = std::collections::HashSet::new();
        for s in all {
            assert!(seen.insert(s.vr), "duplicate vr {}", s.vr);
            assert_eq!(lookup(s.spec.ty.store(), s.vr).unwrap().name, s.name);
        }
        assert_eq!(all.len(), N_REAL + N_INT + N_BOOL + N_STRING);
        assert_eq!(lookup(Store::String, STRING_BASE).unwrap().name, "power_table");
        assert_eq!(lookup3(STRING_BASE).unwrap().ty(), Fmi3Type::String);
        assert!(lookup(Store::Real, N_REAL as u32).is_none());
        assert!(lookup(Store::Int, 0).is_none());
        assert!(lookup(Store::Bool, BOOL_BASE + N_BOOL as u32).is_none());
    }

    #[test]
    fn names_are_unique_units_defined_and_starts_within_bounds() {
        let mut names = std::collections::HashSet::new();
        for s in scalars() {
            assert!(names.insert(s.name.clone()), "duplicate name {}", s.name);
            if let Some(u) = s.spec.unit {
                assert!(UNITS.iter().any(|d| d.name == u), "unit {u} undefined");
            }
            assert!(!s.description.is_empty());
            if let Some(x) = s.start {
                assert!(x.is_finite());
                assert!(!matches!(s.spec.min, Some(m) if x < m), "{} start below min", s.name);
                assert!(!matches!(s.spec.max, Some(m) if x > m), "{} start above max", s.name);
            }
            let started = s.start.is_some() || s.text.is_some();
            assert_eq!(!started, s.spec.causality == Causality::Output, "{}", s.name);
            assert_eq!(s.text.is_some(), s.spec.ty == Ty::String, "{}", s.name);
        }
    }
}
