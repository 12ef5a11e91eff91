//! The comparison and scaling studies on a short stretch of a season: the
//! comparison's DP loop replays the season simulator, the flow LP agrees with
//! DP to solver tolerance, the relaxation's gap is a bound, and both studies
//! write their files.

use planner::compare::{compare, CompareOptions};
use planner::forecast::Sigma;
use planner::objective::StageRewards;
use planner::record::default_record;
use planner::scale::{scale, ScaleOptions};
use planner::sim::{omniscient, simulate, simulate_observed, Policy};
use planner::solve::{dp, PlannerKind};
use planner::{Grid, Objective, Params, Record, Sensor};

/// The value of a path under the stage rewards, from gate `start`.
fn path_value(rewards: &StageRewards, start: usize, path: &[usize]) -> f64 {
    let mut from = start;
    let mut value = 0.0;
    for (s, &to) in path.iter().enumerate() {
        value += rewards.get(s + 1, from, to);
        from = to;
    }
    value
}

fn stretch(intervals: usize) -> Record {
    let mut r = default_record();
    let g = r.gates();
    r.times_s.truncate(intervals);
    r.speeds.truncate(intervals * g);
    r
}

#[test]
fn compare_agrees_with_the_simulator_and_writes_json() {
    let record = stretch(300);
    let params = Params::default();
    let report = compare(&record, &params, &CompareOptions::default()).unwrap();
    assert_eq!(report.rows.len(), 9);
    let grid = Grid::new(&record.heights_m, &params).unwrap();
    let wind = record.operating(&grid);
    let omni = omniscient(&params, &grid, &wind).mean_power_kw();
    assert!((report.omniscient_kw - omni).abs() < 1e-12);
    for sensor in Sensor::ALL {
        let rows: Vec<_> = report.rows.iter().filter(|r| r.sensor == sensor).collect();
        let policy = Policy::new(
            params.clone(),
            grid.clone(),
            Sigma::estimate(&wind),
            sensor,
            Objective::ExpectedEnergy,
            PlannerKind::Dp,
        )
        .unwrap();
        let sim = simulate(&policy, &wind).unwrap().metrics(omni);
        let (dp, flow, cont) = (rows[0], rows[1], rows[2]);
        assert_eq!((dp.planner.as_str(), flow.planner.as_str(), cont.planner.as_str()), ("dp", "flow", "continuous"));
        assert!((dp.mean_power_kw - sim.mean_power_kw).abs() < 1e-12, "compare's loop is the simulator's");
        assert_eq!((dp.first_move_differs, dp.max_rel_gap), (0, 0.0));
        // Clarabel's stopping tolerances (1e-8 relative gap) leave the LP
        // optimum within 1e-6 relative of DP's.
        assert!(flow.max_rel_gap <= 1e-6, "{}", flow.max_rel_gap);
        // The flow LP is exact, so its first move may differ from DP's only
        // where its path is another optimum: replay its loop and check every
        // differing epoch, and that compare counted them all.
        let flow_policy = Policy { planner: PlannerKind::Flow, ..policy.clone() };
        let mut differing = 0;
        simulate_observed(&flow_policy, &wind, &mut |e| {
            let reference = dp::solve(&grid, e.rewards, e.a_t);
            if e.solution.first() != reference.path[0] {
                differing += 1;
                let value = path_value(e.rewards, e.a_t, &e.solution.plan.path);
                assert!(
                    (value - reference.value).abs() <= 1e-6 * reference.value.abs().max(1.0),
                    "{sensor} epoch {}: the flow path is worth {value}, DP's optimum {}",
                    e.k,
                    reference.value
                );
            }
        })
        .unwrap();
        assert_eq!(flow.first_move_differs, differing, "{sensor}");
        assert!(cont.ratio.unwrap() <= 1.0 + 1e-12);
        assert!(rows.iter().all(|r| r.epochs == 299));
    }
    let dir = tempfile::tempdir().unwrap();
    let path = awe_cli::compare::write(&report, dir.path()).unwrap();
    let back: planner::compare::CompareReport = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(back.rows.len(), 9);
    let table = awe_cli::compare::table(&report);
    assert!(table.contains("continuous") && table.contains("solve_p99"), "{table}");

    // Continuous is skipped, with a note, for other objectives.
    let pi = CompareOptions {
        objective: Objective::ProbabilityOfImprovement,
        sensors: vec![Sensor::Remote],
        ..CompareOptions::default()
    };
    let report = compare(&stretch(40), &params, &pi).unwrap();
    assert_eq!(report.rows.len(), 2);
    assert_eq!(report.skipped.len(), 1);
}

#[test]
fn scale_writes_table_csv_json_and_plot() {
    let options =
        ScaleOptions { spacings_m: vec![50.0, 25.0], horizons: vec![3, 6], epochs: 3, ..ScaleOptions::default() };
    let report = scale(&stretch(200), &Params::default(), &options).unwrap();
    assert_eq!(report.rows.len(), 12);
    let n: Vec<usize> = report.rows.iter().filter(|r| r.sweep == "spacing").map(|r| r.gates).collect();
    assert_eq!(n, vec![18, 18, 18, 35, 35, 35]);
    assert!(report.rows.iter().all(|r| r.solve_ms_median > 0.0 && r.forecast_ms > 0.0));
    assert!(report.rows.iter().filter(|r| r.sweep == "horizon").any(|r| r.horizon == 6 && r.flow_variables > 0));
    assert_eq!(report.slopes.len(), 8);
    let dir = tempfile::tempdir().unwrap();
    let files = awe_cli::scale::write(&report, dir.path()).unwrap();
    assert_eq!(files.len(), 3);
    let svg = std::fs::read_to_string(&files[2]).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("flow"));
    assert!(std::fs::read_to_string(&files[0]).unwrap().lines().count() == 13);
    assert!(awe_cli::scale::table(&report).contains("growth exponents"));
}
