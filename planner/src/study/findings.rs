//! The reference study's headline claims (METHOD.md section 8), measured on
//! one study's scenarios, UCB sweep and baselines, judged by magnitude, with
//! bootstrap intervals (section 11.4).
//!
//! Every finding's statistic is a function of a [`Sample`]: each sensor's
//! mean power under EE, PI and every UCB alpha, the fixed baseline's mean
//! power and the PI moves fractions. The point value applies it to the
//! study's own numbers; each bootstrap resample applies the same function to
//! that resample's numbers, so every choice inside a statistic is made again
//! on each resample: the best UCB alpha per sensor, each sensor's best
//! scenario, the best fixed altitude (re-chosen among all gates on the
//! resample when it is the hindsight choice; the trained choice is fixed by
//! the training part and is only resampled), the alphas past the best for
//! the slope, and which of the two sensors binds in a two-part finding. A
//! statistic undefined on a resample (a slope with fewer than two alphas past
//! the best) is left out of that finding's interval.

use crate::bootstrap::interval95;
use crate::stats::{pct, slope};
use serde::Serialize;

/// A headline claim of the reference study, checked on this record.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    /// The claim, as the reference study states it.
    pub claim: String,
    /// What this run measured.
    pub measured: String,
    /// Whether the claim holds here, by the bands of METHOD.md section 8.
    pub holds: bool,
    /// The band `[lo, hi]` of values for which the claim holds (`null`:
    /// unbounded), for each part of a two-part claim.
    pub band: [Option<f64>; 2],
    /// The measured value: `d = P_a / P_b - 1` as a fraction; for the parity
    /// claim the `d` of larger magnitude of its two parts; for PI the larger
    /// moves fraction (moves / decision epochs) of its two parts; the slope
    /// in kW per unit alpha; `alpha*`. `None` when undefined (a slope with
    /// fewer than two alphas past the best).
    pub value: Option<f64>,
    /// 95 % bootstrap interval of `value` (`None` without the bootstrap).
    pub ci95: Option<[f64; 2]>,
    /// The two parts of a two-sensor claim (single, multiple), each with its
    /// value and interval; empty for the others.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<FindingPart>,
}

/// One sensor's part of a two-sensor claim.
#[derive(Debug, Clone, Serialize)]
pub struct FindingPart {
    /// `single` or `multiple`.
    pub name: &'static str,
    /// Its value (`d` or moves fraction).
    pub value: f64,
    /// Its 95 % bootstrap interval.
    pub ci95: Option<[f64; 2]>,
}

/// What the findings are computed from (sensors in `Sensor::ALL` order:
/// single, multiple, remote).
#[derive(Debug, Clone, Default)]
pub(super) struct Sample {
    /// Mean power (kW) under EE per sensor.
    pub ee: [f64; 3],
    /// Mean power under PI per sensor.
    pub pi: [f64; 3],
    /// Mean power at each alpha of the sweep per sensor.
    pub sweep: [Vec<f64>; 3],
    /// Mean power of the best fixed altitude.
    pub fixed: f64,
    /// PI moves / decision epochs, single and multiple.
    pub pi_moves: [f64; 2],
}

/// Each finding's statistics on one sample.
#[derive(Debug, Clone, Copy)]
struct Values {
    /// Best mean power per sensor.
    best: [f64; 3],
    remote_multiple: f64,
    remote_single: f64,
    single_fixed: f64,
    multiple_fixed: f64,
    /// Index of the best alpha for multiple (ties: the smallest alpha).
    best_alpha: usize,
    slope: Option<f64>,
}

/// The `d` of larger magnitude (ties: the first).
fn larger(a: f64, b: f64) -> f64 {
    if b.abs() > a.abs() {
        b
    } else {
        a
    }
}

/// Index of the first maximum.
fn argmax(v: &[f64]) -> usize {
    let mut k = 0;
    for (i, &x) in v.iter().enumerate() {
        if x > v[k] {
            k = i;
        }
    }
    k
}

fn values(s: &Sample, alphas: &[f64]) -> Values {
    let best = [0, 1, 2].map(|j| {
        let ucb = s.sweep[j][argmax(&s.sweep[j])];
        s.ee[j].max(ucb).max(s.pi[j])
    });
    let [single, multiple, remote] = best;
    let d = |a: f64, b: f64| a / b - 1.0;
    let best_alpha = argmax(&s.sweep[1]);
    let past: Vec<(f64, f64)> = alphas.iter().zip(&s.sweep[1]).skip(best_alpha + 1).map(|(&a, &p)| (a, p)).collect();
    Values {
        best,
        remote_multiple: d(remote, multiple),
        remote_single: d(remote, single),
        single_fixed: d(single, s.fixed),
        multiple_fixed: d(multiple, s.fixed),
        best_alpha,
        slope: slope(&past),
    }
}

/// The six statistics of one sample, in finding order, with the parts of
/// the two-sensor findings: `[value, part single, part multiple]`.
fn statistics(s: &Sample, alphas: &[f64]) -> [[f64; 3]; 6] {
    let v = values(s, alphas);
    let nan = f64::NAN;
    [
        [v.remote_multiple, nan, nan],
        [v.remote_single, nan, nan],
        [larger(v.single_fixed, v.multiple_fixed), v.single_fixed, v.multiple_fixed],
        [s.pi_moves[0].max(s.pi_moves[1]), s.pi_moves[0], s.pi_moves[1]],
        [v.slope.unwrap_or(nan), nan, nan],
        [alphas[v.best_alpha], nan, nan],
    ]
}

/// METHOD.md section 8's band of each claim, `[lo, hi]` (`None`: unbounded):
/// the claim holds when its value (each part, for the two-part claims) lies in
/// it; the slope's upper bound 0 is strict, and `alpha*` gets 1e-9 of slack
/// for the decimal alpha grid.
pub const BANDS: [[Option<f64>; 2]; 6] = [
    [Some(0.055), Some(0.165)],
    [Some(0.075), Some(0.225)],
    [Some(-0.05), Some(0.05)],
    [None, Some(0.01)],
    [None, Some(0.0)],
    [Some(0.49), Some(0.59)],
];

/// Whether `x` lies in `band` (`slack` widens it; `strict` excludes the upper bound).
fn in_band(x: f64, band: [Option<f64>; 2], slack: f64, strict: bool) -> bool {
    let above = band[0].is_none_or(|lo| x >= lo - slack);
    let below = band[1].is_none_or(|hi| if strict { x < hi } else { x <= hi + slack });
    above && below
}

/// Whether each claim holds for the statistics `st` (value in column 0, the
/// parts of a two-part claim in columns 1 and 2), by [`BANDS`].
fn holds(st: &[[f64; 3]; 6]) -> [bool; 6] {
    let b = |f: usize, c: usize| in_band(st[f][c], BANDS[f], 0.0, false);
    [
        b(0, 0),
        b(1, 0),
        b(2, 1) && b(2, 2),
        b(3, 1) && b(3, 2),
        in_band(st[4][0], BANDS[4], 0.0, true),
        in_band(st[5][0], BANDS[5], 1e-9, false),
    ]
}

/// The reference study's headline claims, measured on `point` (with
/// `moves` the PI moves of single and multiple, for the text), with the
/// intervals of `resamples` (one [`Sample`] per bootstrap resample; empty:
/// no intervals). `alphas` is the UCB sweep, ascending.
pub(super) fn findings(point: &Sample, moves: [usize; 2], alphas: &[f64], resamples: &[Sample]) -> Vec<Finding> {
    let st = statistics(point, alphas);
    let v = values(point, alphas);
    let ok = holds(&st);
    // Resampled statistics: for finding f and column c, every resample's value.
    let mut cis = [[None; 3]; 6];
    if !resamples.is_empty() {
        let all: Vec<[[f64; 3]; 6]> = resamples.iter().map(|s| statistics(s, alphas)).collect();
        for (f, row) in cis.iter_mut().enumerate() {
            for (c, ci) in row.iter_mut().enumerate() {
                if !st[f][c].is_nan() {
                    *ci = interval95(&all.iter().map(|x| x[f][c]).collect::<Vec<_>>());
                }
            }
        }
    }
    let [single, multiple, remote] = v.best;
    let fixed = point.fixed;
    let best_alpha = alphas[v.best_alpha];
    let best_kw = point.sweep[1][v.best_alpha];
    let (last_alpha, last_kw) = (alphas[alphas.len() - 1], point.sweep[1][alphas.len() - 1]);
    let texts = [
        (
            "remote beats multiple by about 11% (best strategy per sensor)",
            format!("remote {remote:.3} kW vs multiple {multiple:.3} kW: {:+.1}%", pct(remote, multiple)),
        ),
        (
            "remote beats single by about 15% (best strategy per sensor)",
            format!("remote {remote:.3} kW vs single {single:.3} kW: {:+.1}%", pct(remote, single)),
        ),
        (
            "single and multiple perform about on par with the best fixed altitude (within 5%)",
            format!(
                "single {:+.1}%, multiple {:+.1}% vs fixed best {fixed:.3} kW",
                pct(single, fixed),
                pct(multiple, fixed)
            ),
        ),
        (
            "probability of improvement holds a fixed altitude with single and multiple sensors",
            format!(
                "moves: single {} ({:.1}% of epochs), multiple {} ({:.1}% of epochs)",
                moves[0],
                100.0 * point.pi_moves[0],
                moves[1],
                100.0 * point.pi_moves[1]
            ),
        ),
        (
            "UCB with multiple sensors loses power as alpha grows past its best value",
            format!(
                "best alpha {best_alpha:.2} ({best_kw:.3} kW); at alpha {last_alpha:.2}: {last_kw:.3} kW; slope past the best {}",
                v.slope.map_or("n/a".to_string(), |s| format!("{s:.3} kW per unit alpha"))
            ),
        ),
        ("the best UCB alpha with multiple sensors is 0.54", format!("best alpha {best_alpha:.2}")),
    ];
    texts
        .into_iter()
        .enumerate()
        .map(|(f, (claim, measured))| Finding {
            claim: claim.into(),
            measured,
            holds: ok[f],
            band: BANDS[f],
            value: (!st[f][0].is_nan()).then_some(st[f][0]),
            ci95: cis[f][0],
            parts: if st[f][1].is_nan() {
                Vec::new()
            } else {
                vec![
                    FindingPart { name: "single", value: st[f][1], ci95: cis[f][1] },
                    FindingPart { name: "multiple", value: st[f][2], ci95: cis[f][2] },
                ]
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(remote: f64, multiple: f64, single: f64, fixed: f64) -> Sample {
        Sample {
            ee: [single, multiple, remote],
            pi: [0.0; 3],
            sweep: [vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0]],
            fixed,
            pi_moves: [0.0, 0.02],
        }
    }

    #[test]
    fn claims_are_judged_by_magnitude() {
        let alphas = [0.54, 0.55];
        // remote +11% over multiple, +15% over single; single -4%, multiple -3.5% vs fixed
        let f = findings(&sample(111.0, 100.0, 111.0 / 1.15, 100.0), [0, 3], &alphas, &[]);
        assert!(f[0].holds && f[1].holds, "{f:?}");
        assert!((f[0].value.unwrap() - 0.11).abs() < 1e-12);
        assert!(f[2].holds);
        assert!(!f[3].holds, "multiple moves 2% of epochs");
        assert_eq!(f[3].value, Some(0.02));
        assert_eq!(f[5].value, Some(0.54));
        assert!(f[5].holds);
        assert!(!f[4].holds && f[4].value.is_none(), "one alpha past the best: no slope");
        // +30% is "beats" by sign but not "by about 11%"
        let f = findings(&sample(130.0, 100.0, 100.0, 100.0), [0, 0], &alphas, &[]);
        assert!(!f[0].holds && !f[1].holds);
        assert_eq!(f[2].parts.len(), 2);
        assert!(f[2].ci95.is_none());
    }
}
