//! The study on the default record under the evaluation options of
//! METHOD.md section 11, with wall times and, for the memory-aware forecast,
//! how many distinct forecasts the lockstep runs of each sensor share.
//!
//! `cargo run --release -p awe-planner --example evaluation [-- --json DIR] [--sharing-only]`

use planner::evaluation::{Evaluation, SigmaMode};
use planner::forecast::ForecastModel;
use planner::record::default_record;
use planner::sim;
use planner::solve::PlannerKind;
use planner::{study, Objective, Params, Sensor};
use std::time::Instant;

fn fmt_ci(ci: Option<[f64; 2]>) -> String {
    ci.map_or("-".into(), |[a, b]| format!("[{a:.3}, {b:.3}]"))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let json_dir = args.iter().position(|a| a == "--json").map(|i| std::path::PathBuf::from(&args[i + 1]));
    let rec = default_record();
    let params = Params::default();
    let alphas = study::default_alphas();
    let configs: [(&str, Evaluation); 6] = [
        ("full-persistence-noboot", Evaluation { bootstrap: 0, ..Evaluation::default() }),
        ("full-persistence", Evaluation::default()),
        ("train14-persistence", Evaluation { train_days: Some(14.0), ..Evaluation::default() }),
        (
            "online-persistence",
            Evaluation { train_days: Some(14.0), sigma: Some(SigmaMode::Online), ..Evaluation::default() },
        ),
        (
            "online-memory",
            Evaluation {
                train_days: Some(14.0),
                sigma: Some(SigmaMode::Online),
                forecast: ForecastModel::Memory,
                ..Evaluation::default()
            },
        ),
        ("full-memory", Evaluation { forecast: ForecastModel::Memory, ..Evaluation::default() }),
    ];
    let sharing_only = args.iter().any(|a| a == "--sharing-only");
    for (name, eval) in configs.iter().filter(|_| !sharing_only) {
        let t0 = Instant::now();
        let r = study::run(
            &study::StudyInput::new(&rec, &params, &alphas).with_evaluation(eval.clone()),
            &Default::default(),
        )
        .unwrap();
        let wall = t0.elapsed().as_secs_f64();
        println!("\n== {name}: {wall:.2} s  evaluation {}", serde_json::to_string(&r.evaluation).unwrap());
        println!("sigma {:?}", r.sigma);
        for s in &r.scenarios {
            println!(
                "{:<9} {:<27} {:>5} {:>8.3} {:<20} ratio {:?} moves {}",
                s.sensor.name(),
                s.objective,
                s.alpha.map_or("-".into(), |a| format!("{a:.2}")),
                s.metrics.mean_power_kw,
                fmt_ci(s.ci95),
                s.metrics.ratio,
                s.metrics.moves
            );
        }
        let b = &r.baselines;
        for (n, x) in [
            ("omniscient", Some(&b.omniscient)),
            ("fixed_best", Some(&b.fixed_best)),
            ("fixed_worst", Some(&b.fixed_worst)),
            ("fixed_trained_best", b.fixed_trained_best.as_ref()),
            ("fixed_trained_worst", b.fixed_trained_worst.as_ref()),
        ] {
            if let Some(x) = x {
                println!(
                    "{n:<37} {:>8.3} {:<20} ratio {:?} alt {:?}",
                    x.metrics.mean_power_kw,
                    fmt_ci(x.ci95),
                    x.metrics.ratio,
                    x.altitude_m
                );
            }
        }
        for f in &r.findings {
            println!(
                "[{}] {}\n      value {:?} ci {}  parts {:?}\n      {}",
                if f.holds { "holds" } else { "fails" },
                f.claim,
                f.value,
                fmt_ci(f.ci95),
                f.parts.iter().map(|p| (p.name, p.value, p.ci95)).collect::<Vec<_>>(),
                f.measured
            );
        }
        if let Some(dir) = &json_dir {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::write(dir.join(format!("{name}.json")), serde_json::to_string_pretty(&r).unwrap()).unwrap();
        }
    }
    // Sharing with memory: distinct forecasts per epoch over each sensor's 52 lockstep runs.
    for forecast in [ForecastModel::Persistence, ForecastModel::Memory] {
        let eval = Evaluation { forecast, bootstrap: 0, ..Evaluation::default() };
        let setup = eval.prepare(&rec, &params).unwrap();
        for sensor in Sensor::ALL {
            let mut objectives = vec![Objective::ExpectedEnergy, Objective::ProbabilityOfImprovement];
            objectives.extend(alphas.iter().map(|&alpha| Objective::Ucb { alpha }));
            let policies: Vec<_> =
                objectives.into_iter().map(|o| setup.policy(sensor, o, PlannerKind::Dp).unwrap()).collect();
            let mut distinct = 0.0;
            let mut views = 0usize;
            let t0 = Instant::now();
            sim::season(&policies, &setup.test, setup.schedule(), &|| {}, &mut |e| {
                views += 1;
                distinct += 1.0 / e.shared_by as f64;
            })
            .unwrap();
            println!(
                "{forecast} {sensor}: {} forecasts for {views} run-epochs ({:.2} per epoch), {:.2} s",
                distinct.round(),
                distinct / (setup.test.intervals() - 1) as f64,
                t0.elapsed().as_secs_f64()
            );
        }
    }
}
