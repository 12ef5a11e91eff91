//! Tests of the model under an export limit (METHOD.md 14): a cap series
//! against the season simulator (cap-aware and cap-blind), no cap
//! changing nothing, bad caps refused, the cap in a saved state.

use super::*;

/// A cap series over 40 intervals that bites at most winds of
/// [`wind_row`] (its generation runs to 100 kW): none, 0, and values
/// between, so that the capped planner chooses otherwise than the
/// uncapped one.
fn cap_series() -> Vec<f64> {
    (0..40)
        .map(|k| match k % 5 {
            0 => f64::INFINITY,
            1 => 0.0,
            _ => 5.0 + 6.0 * (k % 7) as f64,
        })
        .collect()
}

#[test]
fn an_export_limit_series_matches_the_season_simulator_aware_and_blind() {
    use planner::cap::ExportLimit;
    use planner::objective::Objective;
    let (wind, params, heights, grid, sigma) = season();
    let caps = cap_series();
    let limit = ExportLimit::series("caps", &caps).unwrap();
    let mut gates_seen = Vec::new();
    for (sensor, kind, objective, blind) in [
        (2, 2, Objective::ExpectedEnergy, false),
        (2, 2, Objective::ExpectedEnergy, true),
        (1, 3, Objective::Ucb { alpha: 0.6 }, false),
        (3, 4, Objective::ProbabilityOfImprovement, false),
    ] {
        let policy = dp_policy(&params, &grid, sigma, sensor, objective).with_export_limit(limit.clone(), blind);
        let s = policy.sensor();
        let want = planner::sim::simulate(&policy, &wind).unwrap();
        let curtailed = want.curtailed.as_ref().expect("a capped trajectory has its curtailed power");
        let mut m = Model::new();
        m.setup_experiment(0.0, None).unwrap();
        m.set_integer(vr(Id::Sensor, 0), sensor).unwrap();
        m.set_integer(vr(Id::Controller, 0), kind).unwrap();
        m.set_boolean(vr(Id::CapBlind, 0), blind).unwrap();
        // The launch interval's cap is the input at initialization; each
        // later one is the input at the epoch before its interval.
        m.set_real(vr(Id::ExportLimit, 0), caps[0]).unwrap();
        m.exit_initialization().unwrap();
        for k in 0..40 {
            for (i, w) in wind_row(k).iter().enumerate() {
                m.set_real(vr(Id::Wind, i), *w).unwrap();
            }
            m.set_real(vr(Id::ExportLimit, 0), caps.get(k + 1).copied().unwrap_or(f64::INFINITY)).unwrap();
            for _ in 0..3 {
                let t = m.time();
                m.do_step(t, 600.0).unwrap();
            }
            let ctx = format!("{s} blind={blind} k={k}");
            assert_eq!(m.get_real(vr(Id::Altitude, 0)).unwrap(), heights[want.gates[k]], "{ctx}");
            let p = &want.power[k];
            assert_eq!(m.get_real(vr(Id::P1, 0)).unwrap().to_bits(), p.p1.to_bits(), "{ctx}");
            assert_eq!(m.get_real(vr(Id::NetPower, 0)).unwrap().to_bits(), p.net().to_bits(), "{ctx}");
            assert_eq!(m.get_real(vr(Id::CurtailedPower, 0)).unwrap().to_bits(), curtailed[k].to_bits(), "{ctx}");
            assert!(p.p1 <= caps[k], "{ctx}: p1 {} above the cap {}", p.p1, caps[k]);
        }
        gates_seen.push(want.gates.clone());
    }
    // The cap changes what the aware planner flies (else the test proves little).
    assert_ne!(gates_seen[0], gates_seen[1], "aware and blind fly the same gates");
}

#[test]
fn no_export_limit_changes_nothing_and_bad_caps_are_refused() {
    // +inf and any value >= 1e30 are none: the same outputs as the default.
    let outputs = |cap: Option<f64>| {
        let mut m = Model::new();
        m.setup_experiment(0.0, None).unwrap();
        m.set_integer(vr(Id::Controller, 0), 2).unwrap();
        if let Some(c) = cap {
            m.set_real(vr(Id::ExportLimit, 0), c).unwrap();
        }
        m.exit_initialization().unwrap();
        let mut out = Vec::new();
        for k in 0..12 {
            for (i, w) in wind_row(k).iter().enumerate() {
                m.set_real(vr(Id::Wind, i), *w).unwrap();
            }
            if let Some(c) = cap {
                m.set_real(vr(Id::ExportLimit, 0), c).unwrap();
            }
            let t = m.time();
            m.do_step(t, 1800.0).unwrap();
            out.push(m.reals[R_OUT].iter().map(|x| x.to_bits()).collect::<Vec<_>>());
            assert_eq!(m.get_real(vr(Id::CurtailedPower, 0)).unwrap(), 0.0);
        }
        out
    };
    let base = outputs(None);
    assert_eq!(outputs(Some(f64::INFINITY)), base);
    assert_eq!(outputs(Some(1e30)), base);
    assert_eq!(outputs(Some(3e38)), base);
    let mut m = running(1);
    for bad in [-1.0, -1e-300, f64::NAN, f64::NEG_INFINITY] {
        let e = m.set_real(vr(Id::ExportLimit, 0), bad).unwrap_err().0;
        assert!(e.contains("export_limit") && e.contains(">= 0 kW") && e.contains("1e30"), "{e}");
    }
    assert_eq!(m.get_real(vr(Id::ExportLimit, 0)).unwrap(), 1e30, "a refused cap leaves the input alone");
    // cap_blind is a fixed parameter; curtailed_power an output.
    assert!(m.set_boolean(vr(Id::CapBlind, 0), true).unwrap_err().0.contains("fixed"));
    assert!(m.set_real(vr(Id::CurtailedPower, 0), 1.0).is_err());
}

#[test]
fn a_saved_state_carries_the_cap_of_the_interval() {
    let mut m = Model::new();
    m.setup_experiment(0.0, None).unwrap();
    m.set_integer(vr(Id::Controller, 0), 2).unwrap();
    m.set_real(vr(Id::ExportLimit, 0), 7.5).unwrap();
    m.exit_initialization().unwrap();
    for (i, w) in wind_row(3).iter().enumerate() {
        m.set_real(vr(Id::Wind, i), *w).unwrap();
    }
    m.set_real(vr(Id::ExportLimit, 0), f64::INFINITY).unwrap();
    m.do_step(0.0, 900.0).unwrap();
    let saved = m.save(State::StepComplete);
    let mut r = Model::new();
    r.restore(&saved).unwrap();
    assert_eq!(r.run.cap_kw, 7.5, "the interval's cap, not the input's");
    assert_eq!(r.get_real(vr(Id::ExportLimit, 0)).unwrap(), f64::INFINITY);
    let (a, b) = (m.do_step(900.0, 900.0), r.do_step(900.0, 900.0));
    assert_eq!(a.is_ok(), b.is_ok());
    assert_eq!(
        m.reals.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        r.reals.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(m.run, r.run);
    // A state whose cap is NaN or negative is refused, naming the field.
    let at = Model::state_layout().iter().find(|f| f.name == "cap_kw").expect("cap_kw is a field").offset;
    for bad in [f64::NAN, -2.0, 1e31] {
        let mut b = saved.clone();
        b[at..at + 8].copy_from_slice(&bad.to_bits().to_le_bytes());
        state::seal(&mut b);
        let e = Model::new().restore(&b).unwrap_err().0;
        assert!(e.contains("cap_kw"), "{e}");
    }
}
