//! The reference study's headline claims (METHOD.md section 8), measured on
//! one study's scenarios, UCB sweep and baselines.

use super::{Baselines, Scenario, SweepPoint};
use crate::sensor::Sensor;
use crate::stats::{pct, slope};
use serde::Serialize;

/// A headline claim of the reference study, checked on this record.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    /// The claim, as the reference study states it.
    pub claim: String,
    /// What this run measured.
    pub measured: String,
    /// Whether the claim holds here.
    pub holds: bool,
}

/// The reference study's headline claims, measured on this run.
pub(super) fn findings(scenarios: &[Scenario], sweep: &[SweepPoint], baselines: &Baselines) -> Vec<Finding> {
    let best_of = |sensor: Sensor| {
        scenarios
            .iter()
            .filter(|s| s.sensor == sensor)
            .map(|s| s.metrics.mean_power_kw)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (single, multiple, remote) = (best_of(Sensor::Single), best_of(Sensor::Multiple), best_of(Sensor::Remote));
    let fixed = baselines.fixed_best.metrics.mean_power_kw;
    let pi_moves = |sensor: Sensor| {
        scenarios
            .iter()
            .find(|s| s.sensor == sensor && s.objective == "probability_of_improvement")
            .map_or(0, |s| s.metrics.moves)
    };
    let multi: Vec<&SweepPoint> = sweep.iter().filter(|p| p.sensor == Sensor::Multiple).collect();
    let best = multi.iter().fold(multi[0], |b, p| if p.mean_power_kw > b.mean_power_kw { p } else { b });
    let past: Vec<(f64, f64)> =
        multi.iter().filter(|p| p.alpha > best.alpha).map(|p| (p.alpha, p.mean_power_kw)).collect();
    let slope = slope(&past);
    let last = multi.last().expect("non-empty sweep");
    vec![
        Finding {
            claim: "remote beats multiple by about 11% (best strategy per sensor)".into(),
            measured: format!("remote {remote:.3} kW vs multiple {multiple:.3} kW: {:+.1}%", pct(remote, multiple)),
            holds: remote > multiple,
        },
        Finding {
            claim: "remote beats single by about 15% (best strategy per sensor)".into(),
            measured: format!("remote {remote:.3} kW vs single {single:.3} kW: {:+.1}%", pct(remote, single)),
            holds: remote > single,
        },
        Finding {
            claim: "single and multiple perform about on par with the best fixed altitude (within 5%)".into(),
            measured: format!(
                "single {:+.1}%, multiple {:+.1}% vs fixed best {fixed:.3} kW",
                pct(single, fixed),
                pct(multiple, fixed)
            ),
            holds: pct(single, fixed).abs() <= 5.0 && pct(multiple, fixed).abs() <= 5.0,
        },
        Finding {
            claim: "probability of improvement holds a fixed altitude with single and multiple sensors".into(),
            measured: format!("moves: single {}, multiple {}", pi_moves(Sensor::Single), pi_moves(Sensor::Multiple)),
            holds: pi_moves(Sensor::Single) == 0 && pi_moves(Sensor::Multiple) == 0,
        },
        Finding {
            claim: "UCB with multiple sensors loses power as alpha grows past its best value".into(),
            measured: format!(
                "best alpha {:.2} ({:.3} kW); at alpha {:.2}: {:.3} kW; slope past the best {}",
                best.alpha,
                best.mean_power_kw,
                last.alpha,
                last.mean_power_kw,
                slope.map_or("n/a".to_string(), |s| format!("{s:.3} kW per unit alpha"))
            ),
            holds: slope.is_some_and(|s| s < 0.0) && last.mean_power_kw < best.mean_power_kw,
        },
        Finding {
            claim: "the best UCB alpha with multiple sensors is 0.54".into(),
            measured: format!("best alpha {:.2}", best.alpha),
            holds: (best.alpha - 0.54).abs() <= 0.02 + 1e-9,
        },
    ]
}
