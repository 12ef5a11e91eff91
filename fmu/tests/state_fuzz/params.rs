//! Every parameter at, just inside and just outside its limits, through
//! both ABIs (the child side of `extreme_parameters_in_child_processes`).

use crate::common::*;
use crate::state_fuzz::blobs::*;
use crate::state_fuzz::children::batch;
use crate::{BATCHES, SEED};
use awe_fmu::variables::{self as var, Causality, Ty};

// ---------------------------------------------------------------------
// Parameters at, just inside and just outside their limits.
// ---------------------------------------------------------------------

#[derive(Debug, Clone)]
pub(crate) struct ParamCase {
    /// `(name, value reference, value)`; Integer values are whole numbers.
    set: Vec<(String, u32, f64)>,
    /// Whether setting the last value must be refused (it is outside the table's bounds).
    outside: bool,
    /// Whether initialization must succeed.
    must_init: bool,
}

/// The next value up or down: an ulp for Reals, 1 for Integers.
type Nudge = fn(f64) -> f64;

pub(crate) fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

pub(crate) fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

pub(crate) fn param_cases() -> Vec<ParamCase> {
    let mut v = Vec::new();
    for s in var::scalars().iter().filter(|s| s.spec.causality == Causality::Parameter) {
        if s.element > 1 && s.element + 1 != s.spec.count {
            continue; // first, second and last gate height only
        }
        let int = s.spec.ty != Ty::Real;
        let (up, down): (Nudge, Nudge) = if int { (|x| x + 1.0, |x| x - 1.0) } else { (next_up, next_down) };
        let mut one = |x: f64, outside: bool| {
            v.push(ParamCase { set: vec![(s.name.clone(), s.vr, x)], outside, must_init: false });
        };
        if let Some(m) = s.spec.min {
            one(m, false);
            one(up(m), false);
            one(down(m), true);
        }
        if let Some(m) = s.spec.max {
            one(m, false);
            one(down(m), false);
            one(up(m), true);
        }
        for x in [1e-300, 1e300, -1e300] {
            let outside = s.spec.min.is_some_and(|m| x < m) || s.spec.max.is_some_and(|m| x > m);
            if !int {
                one(x, outside);
            }
        }
    }
    let p = |name: &str, x: f64| -> (String, u32, f64) {
        let s = var::scalars().iter().find(|s| s.name == name).unwrap_or_else(|| panic!("{name}"));
        (name.to_string(), s.vr, x)
    };
    use planner::config::limits::*;
    let ok = |set: Vec<(String, u32, f64)>| ParamCase { set, outside: false, must_init: true };
    // combinations that must initialize and then stay finite at the highest wind
    v.push(ok(vec![p("k1", MAX_K), p("k2", MAX_K), p("k3", MAX_K), p("v_r", MAX_SPEED_M_S)]));
    v.push(ok(vec![p("k1", MAX_K), p("k3", MAX_K), p("v_r", MAX_SPEED_M_S), p("motion", 2.0), p("r_max", MAX_R_MAX)]));
    v.push(ok(vec![p("tau", TAU_S.1), p("r_max", MAX_R_MAX), p("k3", MAX_K), p("controller", 2.0)]));
    v.push(ok(vec![p("tau", TAU_S.0), p("r_max", 1e-12), p("controller", 3.0), p("alpha", 1e-300)]));
    v.push(ok(vec![p("horizon", MAX_HORIZON as f64), p("samples", 1.0), p("controller", 2.0), p("sensor", 1.0)]));
    v.push(ok(vec![p("horizon", 1.0), p("samples", MAX_SAMPLES as f64), p("controller", 4.0)]));
    v.push(ok(vec![
        p("h_min", 0.0),
        p("h_max", MAX_ALTITUDE_M),
        p("h_start", MAX_ALTITUDE_M),
        p("altitude_setpoint", 0.0),
    ]));
    v.push(ok(vec![p("v_cap", 1e-300), p("v_r", 1e-300), p("controller", 2.0), p("sensor", 3.0)]));
    v.push(ok(vec![p("sigma_hh", 0.0), p("sigma_ht", 0.0), p("sigma_tt", 0.0), p("controller", 2.0)]));
    // the largest forecast the work limit allows: refused one sample above it
    let samples = MAX_FORECAST_VALUES / (MAX_HORIZON * GATES);
    v.push(ok(vec![p("horizon", MAX_HORIZON as f64), p("samples", samples as f64), p("controller", 2.0)]));
    v.push(ParamCase {
        set: vec![p("horizon", MAX_HORIZON as f64), p("samples", samples as f64 + 1.0)],
        outside: false,
        must_init: false,
    });
    v.push(ParamCase {
        set: vec![p("sigma_hh", 1e300), p("sigma_tt", 1e300), p("controller", 3.0)],
        outside: false,
        must_init: false,
    });
    v
}

/// One batch of extreme parameters (a child of `extreme_parameters_in_child_processes`).
pub(crate) fn param_child() {
    let fmu = Fmu::load();
    let b = batch();
    let (mut initialized, mut refused) = (0, 0);
    for (idx, case) in param_cases().iter().enumerate().filter(|(i, _)| *i as u64 % BATCHES == b) {
        let what = format!("{:?}", case.set);
        println!("case {idx} (seed {SEED:#x}): {what}");
        let env = 5000 + idx;
        let cb = callbacks(env);
        let c = fmu.instantiate(&cb);
        let (mut set_ok, mut init_ok) = (true, false);
        for (i, (name, r, x)) in case.set.iter().enumerate() {
            let st = if *r >= var::INT_BASE { fmu.set_int(c, *r, *x as i32) } else { fmu.set_reals(c, &[*r], &[*x]) };
            let last = i + 1 == case.set.len();
            if last && case.outside {
                assert_eq!(st, fmi2Error, "{what}: a value outside the table's bounds was accepted");
                let log = take_log(env);
                assert!(
                    log.iter().any(|(_, m)| m.contains(name.as_str())),
                    "{what}: message does not name it: {log:?}"
                );
            }
            if st != fmi2OK {
                set_ok = false;
                break;
            }
        }
        if set_ok {
            assert_eq!(fmu.setup(c, 0.0, None), fmi2OK);
            assert_eq!(fmu.unit(c, "fmi2EnterInitializationMode"), fmi2OK);
            let st = fmu.unit(c, "fmi2ExitInitializationMode");
            init_ok = st == fmi2OK;
            if case.must_init {
                assert_eq!(st, fmi2OK, "{what}: {:?}", take_log(env));
            }
            if st == fmi2OK {
                initialized += 1;
                assert_outputs_finite(&fmu, c, &what);
                let h_max = fmu.get_real(c, vr(Id::HMax, 0));
                let _ = fmu.set_reals(c, &[vr(Id::Setpoint, 0)], &[h_max]);
                let vrs: Vec<u32> = (0..GATES).map(|i| vr(Id::Wind, i)).collect();
                let top = planner::config::limits::MAX_SPEED_M_S;
                for pattern in 0..3 {
                    let w: Vec<f64> =
                        (0..GATES).map(|i| [top, 0.0, if i % 2 == 0 { top } else { 0.0 }][pattern]).collect();
                    if fmu.set_reals(c, &vrs, &w) != fmi2OK {
                        break;
                    }
                    step_on(&fmu, c, &what);
                    if fmu.time(c).is_none() {
                        break;
                    }
                }
            } else {
                refused += 1;
                let log = take_log(env);
                assert!(
                    log.iter().any(|(s, m)| *s == fmi2Error && m.contains("fmi2ExitInitializationMode")),
                    "{what}: {log:?}"
                );
            }
        } else {
            refused += 1;
        }
        // the same case through FMI 3.0: the same verdicts and values
        let final2 = fmu.reals(c).ok().map(|v| bits(&v));
        let (set3, init3, final3) = param_case3(&fmu, env, case);
        assert_eq!((set3, init3), (set_ok, init_ok), "{what}: FMI 3 verdicts differ from FMI 2");
        if init_ok {
            assert_eq!(final3, final2, "{what}: FMI 3 values differ from FMI 2");
        }
        fmu.free(c);
        assert_eq!(fmu.unit(c, "fmi2Reset"), fmi2Error, "{what}: fmi2FreeInstance did not free");
        take_log(env);
    }
    println!("batch {b}: {initialized} initialized, {refused} refused");
    assert!(initialized > 0 && refused > 0, "every batch has cases of both outcomes");
}

/// A parameter case through FMI 3.0, as `param_child` runs it through FMI
/// 2.0: the values set with the accessor of each variable's FMI 3 type (a
/// gate height as the whole `gate_height` array with that element changed),
/// initialization, then the same wind patterns. Returns whether every value
/// was accepted, whether the instance initialized (and stepped), and every
/// Float64 value at the end.
pub(crate) fn param_case3(fmu: &Fmu, env: usize, case: &ParamCase) -> (bool, bool, Option<Vec<u64>>) {
    use awe_fmu::variables::{vars3, Fmi3Type};
    let c = fmu.instantiate3(env);
    let set_i32 = sym!(fmu, fmi3SetInt32: Set3<i32>);
    let mut arrays: std::collections::HashMap<u32, Vec<f64>> = std::collections::HashMap::new();
    let mut set_ok = true;
    for (i, (name, r, x)) in case.set.iter().enumerate() {
        let v = vars3().find(|v| (v.vr..v.vr + v.spec.count as u32).contains(r)).expect("every scalar is in a row");
        let st = match v.ty() {
            Fmi3Type::Float64 if v.spec.count > 1 => {
                let a = arrays.entry(v.vr).or_insert_with(|| {
                    var::scalars().iter().filter(|s| s.spec.id == v.spec.id).map(|s| s.start.unwrap()).collect()
                });
                a[(r - v.vr) as usize] = *x;
                fmu.set_f64(c, &[v.vr], a)
            }
            Fmi3Type::Float64 => fmu.set_f64(c, &[*r], &[*x]),
            Fmi3Type::Int32 => {
                let y = *x as i32;
                // SAFETY: one-element arrays.
                unsafe { set_i32(c, r, 1, &y, 1) }
            }
            _ => fmu.set_enum(c, *r, *x as i64),
        };
        if i + 1 == case.set.len() && case.outside {
            assert_eq!(st, fmi3Error, "{name}: FMI 3 accepted a value outside the table's bounds");
            assert!(take_log3(env).iter().any(|(_, m)| m.contains(name.as_str())), "{name}: FMI 3 message");
        }
        if st != fmi3OK {
            set_ok = false;
            break;
        }
    }
    let mut init_ok = false;
    if set_ok {
        let enter =
            sym!(fmu, fmi3EnterInitializationMode: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> fmi3Status);
        // SAFETY: plain values.
        assert_eq!(unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, fmi3OK);
        if fmu.unit3(c, "fmi3ExitInitializationMode") == fmi3OK {
            init_ok = true;
            let h_max = fmu.get_f64(c, &[vr(Id::HMax, 0)], 1).1[0];
            let _ = fmu.set_f64(c, &[vr(Id::Setpoint, 0)], &[h_max]);
            let top = planner::config::limits::MAX_SPEED_M_S;
            for pattern in 0..3 {
                let w: Vec<f64> = (0..GATES).map(|i| [top, 0.0, if i % 2 == 0 { top } else { 0.0 }][pattern]).collect();
                if fmu.set_f64(c, &[vr(Id::Wind, 0)], &w) != fmi3OK {
                    break;
                }
                step_on3(fmu, c, "param case");
            }
        }
    }
    let values = fmu.reals3(c).ok().map(|v| bits(&v));
    fmu.free3(c);
    take_log3(env);
    (set_ok, init_ok, values)
}
