//! Tests of the model without FFI: the interval power model, independence
//! of the communication step, the season simulator, ramp convergence, saved
//! states (also hostile ones) and refusals; the export limit's in
//! [`export_limit`].

use super::*;
use crate::controller;
use planner::plant::power;
use planner::{Grid, Params};

mod export_limit;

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
        let want = power(&p, (gate - prev) / 1000.0, v, gate);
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

/// The season simulator's DP controller of the FMU's sensor value `sensor`.
fn dp_policy(
    params: &Params,
    grid: &Grid,
    sigma: planner::forecast::Sigma,
    sensor: i32,
    objective: planner::objective::Objective,
) -> planner::sim::Policy {
    let s = controller::sensor_from_fmi(sensor).unwrap();
    planner::sim::Policy::new(params.clone(), grid.clone(), sigma, s, objective, planner::solve::PlannerKind::Dp)
        .unwrap()
}

/// The internal controller flies exactly the season simulator's gates.
/// The season of 40 intervals of [`wind_row`] the season simulator flies
/// against the FMU: its wind, parameters, gate heights, grid and Sigma.
fn season() -> (planner::record::Wind, Params, Vec<f64>, Grid, planner::forecast::Sigma) {
    let rows: Vec<Vec<f64>> = (0..40).map(|k| wind_row(k).to_vec()).collect();
    let wind = planner::record::Wind::from_rows(&rows);
    let params = Params { h_start: Some(150.0), ..Params::default() };
    let heights: Vec<f64> = (0..GATES).map(|i| 150.0 + 50.0 * i as f64).collect();
    let grid = Grid::new(&heights, &params).unwrap();
    let sg = controller::default_sigma();
    let sigma = planner::forecast::Sigma { hh: sg[0], ht: sg[1], tt: sg[2] };
    (wind, params, heights, grid, sigma)
}

#[test]
fn internal_controller_matches_the_season_simulator() {
    use planner::objective::Objective;
    let (wind, params, heights, grid, sigma) = season();
    for (sensor, kind, objective) in [
        (2, 2, Objective::ExpectedEnergy),
        (1, 3, Objective::Ucb { alpha: 0.6 }),
        (3, 4, Objective::ProbabilityOfImprovement),
    ] {
        let policy = dp_policy(&params, &grid, sigma, sensor, objective);
        let s = policy.sensor();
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

/// Running under the internal EE planner with the GP-KF forecast (METHOD.md
/// 13.2) and its parameters' start values, a climatology rising with height.
fn running_gpkf() -> Model {
    let mut m = Model::new();
    m.setup_experiment(0.0, Some(20.0 * 1800.0)).unwrap();
    m.set_integer(vr(Id::Controller, 0), 2).unwrap();
    m.set_integer(vr(Id::Forecast, 0), 4).unwrap();
    for i in 0..GATES {
        m.set_real(vr(Id::Climatology, i), 5.0 + 0.25 * i as f64).unwrap();
    }
    m.exit_initialization().unwrap();
    m
}

#[test]
fn a_saved_state_carries_the_gpkf_filter_and_refuses_a_corrupt_one() {
    let mut a = running_gpkf();
    drive(&mut a, 600.0, 3);
    let bytes = a.save(State::StepComplete);
    // [intervals, m (18), P's upper triangle (18 x 19 / 2)]
    let values = 1 + GATES + GATES * (GATES + 1) / 2;
    assert_eq!(bytes.len(), STATE_LEN + 8 * values);
    let layout = a.state_layout_of(State::StepComplete);
    let rest_a = drive(&mut a, 600.0, 4);
    let mut b = Model::new();
    assert_eq!(b.restore(&bytes).unwrap(), State::StepComplete);
    assert_eq!(drive(&mut b, 600.0, 4), rest_a);
    // The same run saves the same bytes (nothing of the process in them).
    let mut fresh = running_gpkf();
    drive(&mut fresh, 600.0, 3);
    assert_eq!(fresh.save(State::StepComplete), bytes, "the same run saves the same bytes");
    let mut c = Model::new();
    c.restore(&bytes).unwrap();
    let field =
        |name: &str| layout.iter().find(|f| f.name == name).unwrap_or_else(|| panic!("no field {name}")).clone();
    let diagonal = format!("forecast[{}]", 1 + GATES); // P_00
    let f64b = |x: f64| x.to_bits().to_le_bytes().to_vec();
    let cases: Vec<(String, Vec<u8>, &str)> = vec![
        ("forecast[0]".into(), f64b(2.0), "observed 2 intervals, but 3 are complete"),
        ("forecast[0]".into(), f64b(2.5), "whole number of intervals"),
        ("forecast[1]".into(), f64b(f64::NAN), "forecast's state is refused"),
        ("forecast[4]".into(), f64b(f64::INFINITY), "forecast's state is refused"),
        (diagonal, f64b(-1.0), "forecast's state is refused"),
        ("n_forecast".into(), u32::MAX.to_le_bytes().to_vec(), "above its limit of"),
    ];
    let outputs = |m: &Model| m.reals.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let before = outputs(&c);
    for (name, value, needle) in cases {
        let f = field(&name);
        let mut bad = bytes.clone();
        bad[f.offset..f.offset + value.len()].copy_from_slice(&value);
        state::seal(&mut bad);
        let e = c.restore(&bad).expect_err(&name).0;
        assert!(e.starts_with("serialized FMU state refused") && e.contains(needle), "{name}: {e}");
        assert_eq!(outputs(&c), before, "{name}: the instance changed");
    }
    // A count that matches the bytes but not the model: the GP-KF's values
    // left out, and one value given to a persistence state, which holds no
    // filter. Each blob is well formed otherwise, so only the forecaster's
    // own check of the count refuses it.
    let count = field("n_forecast");
    let first = field("forecast[0]").offset;
    let n = u32::from_le_bytes(bytes[count.offset..count.offset + 4].try_into().unwrap()) as usize;
    let mut none = bytes[..first].to_vec();
    none[count.offset..count.offset + 4].copy_from_slice(&0u32.to_le_bytes());
    none.extend_from_slice(&bytes[first + 8 * n..]);
    let mut p = running(1);
    drive(&mut p, 600.0, 3);
    let plain = p.save(State::StepComplete);
    let mut one = plain[..count.offset].to_vec();
    one.extend_from_slice(&1u32.to_le_bytes());
    one.extend_from_slice(&f64b(0.0));
    one.extend_from_slice(&plain[count.offset + 4..]);
    let gpkf_values = format!("`state` has 0 values; expected {n} for {GATES} operating gates");
    let cases = [
        ("no GP-KF values", none, gpkf_values),
        ("a value for persistence", one, "`state` has 1 values; expected 0".into()),
    ];
    for (what, mut bad, needle) in cases {
        state::seal(&mut bad);
        let e = c.restore(&bad).expect_err(what).0;
        assert!(
            e.starts_with("serialized FMU state refused: the forecast's state is refused") && e.contains(&needle),
            "{what}: {e}"
        );
        assert_eq!(outputs(&c), before, "{what}: the instance changed");
    }
    assert_eq!(drive(&mut c, 600.0, 4), rest_a);
}

#[test]
fn bad_fitted_values_are_refused_with_their_limits() {
    let mut m = Model::new();
    let e = m.set_real(vr(Id::GpNoise, 0), 0.0).unwrap_err().0;
    assert!(e.contains("gp_noise = 0 m2/s2 is below its minimum 1e-6 m2/s2"), "{e}");
    let e = m.set_real(vr(Id::ShearExponent, 0), -3.0).unwrap_err().0;
    assert!(e.contains("shear_exponent = -3") && e.contains("below its minimum -2"), "{e}");
    let e = m.set_integer(vr(Id::GpKernel, 0), 0).unwrap_err().0;
    assert!(e.contains("gp_kernel = 0 is not a Kernel (1 = exponential, 2 = squared_exponential)"), "{e}");
    let e = m.set_integer(vr(Id::Forecast, 0), 5).unwrap_err().0;
    assert!(e.contains("forecast = 5 is not a Forecast"), "{e}");
    // Shear's Sigma_b is the sigma_* parameters: the planner checks them together.
    m.set_integer(vr(Id::Forecast, 0), 3).unwrap();
    m.set_real(vr(Id::SigmaHt, 0), 100.0).unwrap();
    let e = m.exit_initialization().unwrap_err().0;
    assert!(e.contains("invalid parameter") && e.contains("sigma"), "{e}");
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
    assert!(m.exit_initialization().unwrap_err().0.contains("startTime = 1e15 s lies beyond"));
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

/// A power table file in the system's temporary folder, removed on drop.
struct TableFile(std::path::PathBuf);

impl TableFile {
    fn new(name: &str, text: &str) -> TableFile {
        let p = std::env::temp_dir().join(format!("awe-fmu-{}-{name}", std::process::id()));
        std::fs::write(&p, text).unwrap();
        TableFile(p)
    }
    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TableFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A surface that depends on height and goes negative in light wind.
const KITE: &str = "v_m_s,150,400,800\n0,-2,-2,-2\n3,1,1.5,2\n8,20,25,31\n12,60,70,80\n25,60,70,80\n26,0,0,0\n";

fn running_with_table(path: &str) -> Model {
    let mut m = Model::new();
    m.setup_experiment(0.0, Some(20.0 * 1800.0)).unwrap();
    m.set_string(var::STRING_BASE, path).unwrap();
    m.exit_initialization().unwrap();
    m
}

#[test]
fn a_power_table_gives_p_gen_of_the_flown_height() {
    let f = TableFile::new("kite.csv", KITE);
    let mut m = running_with_table(f.path());
    assert_eq!(m.get_string(var::STRING_BASE).unwrap(), f.path());
    let got = drive(&mut m, 600.0, 10);
    let p = Params { power: planner::power::PowerModel::read(f.path()).unwrap(), ..Params::default() };
    let mut prev = 150.0;
    for (k, &(alt, net, _)) in got.iter().enumerate() {
        let v = wind_row(k)[((alt - 150.0) / 50.0) as usize];
        let want = power(&p, (alt - prev) / 1000.0, v, alt);
        assert!((net - want).abs() <= 1e-12 * want.abs().max(1.0), "k={k}: {net} vs {want}");
        prev = alt;
    }
    // The paper's model gives other numbers on the same wind.
    assert_ne!(drive(&mut running(1), 600.0, 10), got);
    // A fixed parameter: refused once running.
    let e = m.set_string(var::STRING_BASE, "other.csv").unwrap_err();
    assert!(e.0.contains("parameter `power_table` is fixed"), "{e}");
}

#[test]
fn a_saved_state_carries_its_table() {
    let f = TableFile::new("saved.csv", KITE);
    let mut a = running_with_table(f.path());
    drive(&mut a, 600.0, 3);
    let bytes = a.save(State::StepComplete);
    assert_eq!(bytes.len(), STATE_LEN + f.path().len() + KITE.len());
    let rest_a = drive(&mut a, 600.0, 4);
    // The file is gone: the state holds the table, not a reference to it.
    drop(f);
    let mut b = Model::new();
    assert_eq!(b.restore(&bytes).unwrap(), State::StepComplete);
    assert_eq!(drive(&mut b, 600.0, 4), rest_a);
    // A table in the state that does not parse is refused with its line and column.
    let mut bad = bytes.clone();
    let at = bad.len() - KITE.len() + KITE.find("-2,-2,-2").unwrap();
    bad[at] = b'x';
    state::seal(&mut bad);
    let e = b.restore(&bad).unwrap_err().0;
    assert!(e.contains("its power table is refused") && e.contains(":2:2: bad value `x2`"), "{e}");
    // A length beyond the bytes left, or a state cut short, is refused.
    let mut long = bytes.clone();
    let len_at = bytes.len() - KITE.len() - 4;
    long[len_at..len_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
    state::seal(&mut long);
    assert!(b.restore(&long).unwrap_err().0.contains("power table has length 4294967295"));
    let mut cut = bytes[..bytes.len() - 1].to_vec();
    state::seal(&mut cut);
    assert!(b.restore(&cut).unwrap_err().0.contains("power table has length"));
    // A table without the parameter that names it is refused.
    let mut none = bytes.clone();
    let s_at = Model::state_layout().iter().find(|x| x.name == "string_len:power_table").unwrap().offset;
    none[s_at..s_at + 4].copy_from_slice(&0u32.to_le_bytes());
    let mut none = [&none[..s_at + 4], &none[s_at + 4 + f_len(&bytes, s_at)..]].concat();
    state::seal(&mut none);
    assert!(b.restore(&none).unwrap_err().0.contains("not running with a power_table"));
    assert_eq!(drive(&mut b, 600.0, 1), drive(&mut a, 600.0, 1), "refusals left b alone");
}

fn f_len(bytes: &[u8], at: usize) -> usize {
    u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize
}

#[test]
fn bad_tables_are_refused_at_initialization_with_line_and_column() {
    let cases = [
        ("v_m_s,150\n0,1\n5,NaN\n", ":3:2: bad value `NaN`"),
        ("v_m_s,400,150\n0,1,1\n5,2,2\n", ":1:3: height `150` is not above"),
        ("v_m_s,150\n0,1\n", ":3:1: 1 speed row(s)"),
    ];
    for (i, (text, words)) in cases.iter().enumerate() {
        let f = TableFile::new(&format!("bad{i}.csv"), text);
        let mut m = Model::new();
        m.setup_experiment(0.0, None).unwrap();
        m.set_string(var::STRING_BASE, f.path()).unwrap();
        let e = m.exit_initialization().unwrap_err().0;
        assert!(e.starts_with("invalid parameter: power_table (read from "), "{e}");
        assert!(e.contains(&format!("{}{words}", f.path())), "{e}");
        assert_eq!(m.phase(), Phase::Configuring);
        // The failed initialization keeps no table: its state restores.
        Model::new().restore(&m.save(State::Terminated)).unwrap();
    }
    let mut m = Model::new();
    m.set_string(var::STRING_BASE, "/nonexistent/kite.csv").unwrap();
    let e = m.exit_initialization().unwrap_err().0;
    assert!(
        e.starts_with("invalid parameter: power_table = \"/nonexistent/kite.csv\": /nonexistent/kite.csv: "),
        "{e}"
    );
    let dir = std::env::temp_dir();
    m.set_string(var::STRING_BASE, dir.to_str().unwrap()).unwrap();
    assert!(m.exit_initialization().unwrap_err().0.contains("not a regular file"));
    let long = "x".repeat(var::MAX_STRING_BYTES + 1);
    assert!(m.set_string(var::STRING_BASE, &long).unwrap_err().0.contains("above the limit of 4096 bytes"));
}

#[test]
fn a_bare_name_is_looked_for_in_the_resources_folder() {
    let f = TableFile::new("res-kite.csv", KITE);
    let name = f.0.file_name().unwrap().to_str().unwrap().to_string();
    let mut m = Model::new();
    m.set_resources(Some(std::env::temp_dir()));
    m.set_string(var::STRING_BASE, &name).unwrap();
    m.exit_initialization().unwrap();
    let mut direct = running_with_table(f.path());
    assert_eq!(drive(&mut m, 1800.0, 3), drive(&mut direct, 1800.0, 3));
    // Reset keeps the folder (it belongs to the instance).
    m.reset();
    m.set_string(var::STRING_BASE, &name).unwrap();
    m.exit_initialization().unwrap();
    let mut none = Model::new();
    none.set_string(var::STRING_BASE, "surely-not-here-kite.csv").unwrap();
    none.set_resources(Some(std::env::temp_dir()));
    let e = none.exit_initialization().unwrap_err().0;
    assert!(e.contains("looked for in the FMU's resources folder"), "{e}");
}

/// A model whose resources folder is `resources` with `power_table` = `name`:
/// the message its initialization fails with, or `None` when it starts.
fn initialized_with(resources: &std::path::Path, name: &str) -> Option<String> {
    let mut m = Model::new();
    m.set_resources(Some(resources.to_path_buf()));
    m.set_string(var::STRING_BASE, name).unwrap();
    m.exit_initialization().err().map(|e| e.0)
}

#[cfg(unix)]
#[test]
fn a_relative_name_stays_inside_the_resources_folder() {
    let dir = tempfile::tempdir().unwrap();
    let resources = dir.path().join("resources");
    std::fs::create_dir_all(resources.join("tables")).unwrap();
    std::fs::write(resources.join("tables/kite.csv"), KITE).unwrap();
    std::fs::write(dir.path().join("secret.csv"), KITE).unwrap();
    // Inside, also through a folder or a symlink that stays inside.
    assert_eq!(initialized_with(&resources, "tables/kite.csv"), None);
    assert_eq!(initialized_with(&resources, "./tables/kite.csv"), None);
    std::os::unix::fs::symlink("tables/kite.csv", resources.join("inside.csv")).unwrap();
    assert_eq!(initialized_with(&resources, "inside.csv"), None);
    // `..` leaves the folder: refused although the file is there.
    for name in ["../secret.csv", "tables/../../secret.csv"] {
        let e = initialized_with(&resources, name).unwrap();
        assert!(
            e.starts_with(&format!(
                "invalid parameter: power_table = \"{name}\": a relative name may not contain `..`"
            )),
            "{e}"
        );
    }
    // A symlink out of the folder, to a file or to a folder.
    std::os::unix::fs::symlink(dir.path().join("secret.csv"), resources.join("out.csv")).unwrap();
    std::os::unix::fs::symlink(dir.path(), resources.join("up")).unwrap();
    for name in ["out.csv", "up/secret.csv"] {
        let e = initialized_with(&resources, name).unwrap();
        assert!(e.contains("resolves outside the FMU's resources folder"), "{e}");
    }
    // A relative name is not looked for elsewhere (the working directory).
    let e = initialized_with(&resources, "secret.csv").unwrap();
    assert!(e.contains("No such file"), "{e}");
    assert!(e.contains("(a relative name is looked for in the FMU's resources folder"), "{e}");
    // An absolute path is read as given.
    assert_eq!(initialized_with(&resources, dir.path().join("secret.csv").to_str().unwrap()), None);
}

#[cfg(unix)]
#[test]
fn special_files_are_refused_and_a_file_that_is_no_table_is_not_quoted() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("kite.fifo");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // The FIFO would block the importer's thread in open() for ever.
    for (path, kind) in [(fifo.to_str().unwrap(), "a FIFO"), ("/dev/zero", "a device")] {
        let e = initialized_with(dir.path(), path).unwrap();
        assert!(e.contains(&format!("{path}: {kind}, not a regular file")), "{e}");
    }
    let e = initialized_with(dir.path(), "kite.fifo").unwrap();
    assert!(e.contains("kite.fifo: a FIFO, not a regular file"), "{e}");
    let passwd = dir.path().join("passwd");
    std::fs::write(&passwd, "root:x:0:0:root:/root:/bin/bash\n").unwrap();
    let e = initialized_with(dir.path(), "passwd").unwrap();
    assert!(e.contains("bad power table header field `root\u{2026}`"), "{e}");
    assert!(!e.contains("x:0"), "a line of the file is quoted: {e}");
    // The name given is quoted escaped.
    let e = initialized_with(dir.path(), "/nonexistent/\u{1b}[2J.csv").unwrap();
    assert!(e.starts_with("invalid parameter: power_table = \"/nonexistent/\\u{1b}[2J.csv\": "), "{e}");
}
