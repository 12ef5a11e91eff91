//! The rows of the variable table ([`SPECS`], in model-description order)
//! and the units they use ([`UNITS`]).

use super::row::{Causality, EnumType, Id, Spec, Start, Ty, Unit, Variability, GATES};
use crate::controller;
use planner::config::limits;
use Causality::{Input, Output, Parameter};
use Variability::{Continuous, Discrete, Fixed};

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
    out(Id::P1, "p1", 1, Continuous, Ty::Real, Some("kW"), "Generated power p1 over the last step: k1 min(v_r, v)^3, or P_gen(v, h) of the power_table, capped by the interval's export_limit"),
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
        "Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates",
    ),
    out(
        Id::ForecastStd,
        "forecast_std",
        GATES,
        Discrete,
        Ty::Real,
        Some("m/s"),
        "Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates",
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
    // --- the export limit (METHOD.md section 14), after the rows above so
    // that their value references stay; its Real output first, so that the
    // Real outputs stay one run of slots before the Real input ---
    out(
        Id::CurtailedPower,
        "curtailed_power",
        1,
        Continuous,
        Ty::Real,
        Some("kW"),
        "Curtailed power P_gen - p1 over the last step: what the export limit took of the generated power (0 without a cap)",
    ),
    Spec {
        id: Id::ExportLimit,
        name: "export_limit",
        count: 1,
        causality: Input,
        variability: Continuous,
        ty: Ty::Real,
        unit: Some("kW"),
        description: "Export limit (METHOD.md section 14): the cap on the generated power p1 of the next interval, sampled at each planning epoch (each interval end; at fmi2ExitInitializationMode for the launch interval) and held over that interval; the internal controller plans that interval with it; >= 0, +inf or any value >= 1e30 means none",
        start: Start::Value(planner::cap::NO_CAP_KW),
        min: Some(0.0),
        max: None,
        initial_deps: &[],
    },
    Spec {
        id: Id::CapBlind,
        name: "cap_blind",
        count: 1,
        causality: Parameter,
        variability: Fixed,
        ty: Ty::Boolean,
        unit: None,
        description: "Plan as if there were no export limit (METHOD.md section 14's cap-blind controller); the export_limit still curtails the power flown",
        start: Start::Value(0.0),
        min: None,
        max: None,
        initial_deps: &[],
    },
    // --- the forecasts of METHOD.md 13 and their fitted values (`awe fit`'s
    // `[fit]` table, named as there), after the rows above so that their
    // value references stay ---
    count_param(
        Id::Forecast,
        "forecast",
        Ty::Enum(EnumType::Forecast),
        "Forecast model of the internal planner and of the forecast outputs (METHOD.md 4, 11.3, 13.1, 13.2); shear and gpkf take their fitted values below (awe fit)",
        1,
        controller::FORECASTS.max(),
    ),
    Spec {
        min: Some(limits::SHEAR_EXPONENT.0),
        max: Some(limits::SHEAR_EXPONENT.1),
        ..param(
            Id::ShearExponent,
            "shear_exponent",
            None,
            "Shear forecast (13.1): exponent beta of the power law; its Sigma_b is sigma_hh, sigma_ht, sigma_tt",
            planner::forecast::shear::DEFAULT_EXPONENT,
        )
    },
    Spec {
        count: GATES,
        max: Some(limits::MAX_SPEED_M_S),
        ..param(
            Id::Climatology,
            "climatology",
            Some("m/s"),
            "GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates)",
            0.0,
        )
    },
    Spec {
        max: Some(limits::MAX_GP_VARIANCE),
        ..param(Id::GpVariance, "gp_variance", Some("m2/s2"), "GP-KF forecast (13.2): variance q of the residual field", 1.0)
    },
    count_param(
        Id::GpKernel,
        "gp_kernel",
        Ty::Enum(EnumType::Kernel),
        "GP-KF forecast (13.2): covariance over height of the residual field",
        1,
        controller::KERNELS.max(),
    ),
    Spec {
        min: Some(limits::GP_LENGTH_HEIGHT_M.0),
        max: Some(limits::GP_LENGTH_HEIGHT_M.1),
        ..param(Id::GpLengthHeight, "gp_length_height", Some("m"), "GP-KF forecast (13.2): length l_h over height", 400.0)
    },
    Spec {
        min: Some(limits::GP_LENGTH_TIME.0),
        max: Some(limits::GP_LENGTH_TIME.1),
        ..param(
            Id::GpLengthTime,
            "gp_length_time",
            None,
            "GP-KF forecast (13.2): length l_t in time, in planning intervals (rho = exp(-1 / l_t))",
            16.0,
        )
    },
    Spec {
        min: Some(limits::GP_NOISE.0),
        max: Some(limits::GP_NOISE.1),
        ..param(Id::GpNoise, "gp_noise", Some("m2/s2"), "GP-KF forecast (13.2): measurement noise r (a variance)", 0.01)
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::scalars;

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
