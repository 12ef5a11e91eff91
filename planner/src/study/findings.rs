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
use crate::stats::{pct, relative, slope};
use serde::Serialize;

/// The verdict on a claim (METHOD.md 8): whether its value lies in its band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// The 95 % interval (or, without one, the value) lies inside the band.
    #[serde(rename = "holds")]
    Holds,
    /// The 95 % interval (or, without one, the value) lies entirely outside the band.
    #[serde(rename = "fails")]
    Fails,
    /// The 95 % interval meets both the band and its outside.
    #[serde(rename = "inconclusive")]
    Inconclusive,
    /// The claim cannot be assessed on this record (the finding says why).
    #[serde(rename = "n/a")]
    NotAssessable,
}

impl Verdict {
    /// Every verdict, in the order legends list them.
    pub const ALL: [Verdict; 4] = [Verdict::Holds, Verdict::Fails, Verdict::Inconclusive, Verdict::NotAssessable];

    /// The word of reports and tables: `holds`, `fails`, `inconclusive`, `n/a`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotAssessable => "n/a",
        }
    }

    /// A two-part claim's verdict from its parts' (METHOD.md 8): `holds`
    /// when both hold, `fails` when either fails, `n/a` when either is
    /// `n/a`, else `inconclusive`.
    pub fn both(a: Verdict, b: Verdict) -> Verdict {
        use Verdict::*;
        match (a, b) {
            (Holds, Holds) => Holds,
            (Fails, _) | (_, Fails) => Fails,
            (NotAssessable, _) | (_, NotAssessable) => NotAssessable,
            _ => Inconclusive,
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a verdict rests on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// The 95 % bootstrap interval of the value.
    Interval,
    /// The point value alone (no interval: the bootstrap is off or has fewer than 10 day blocks).
    Point,
}

/// A claim's band: the values for which it holds (METHOD.md 8's table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lower bound (`None`: unbounded).
    pub lo: Option<f64>,
    /// Upper bound (`None`: unbounded).
    pub hi: Option<f64>,
    /// Whether the lower bound itself is outside the band (METHOD.md
    /// 13.4's `d > 0`).
    pub strict_lo: bool,
    /// Whether the upper bound itself is outside the band (the slope's `< 0`).
    pub strict_hi: bool,
    /// Widening of both bounds (the decimal alpha grid's rounding).
    pub slack: f64,
}

impl Band {
    /// Whether `x` lies in the band.
    pub fn contains(&self, x: f64) -> bool {
        let above = self.lo.is_none_or(|lo| if self.strict_lo { x > lo } else { x >= lo - self.slack });
        let below = self.hi.is_none_or(|hi| if self.strict_hi { x < hi } else { x <= hi + self.slack });
        above && below
    }

    /// Whether no point of `[lo, hi]` lies in the band.
    fn misses(&self, [lo, hi]: [f64; 2]) -> bool {
        let below = self.lo.is_some_and(|b| if self.strict_lo { hi <= b } else { hi < b - self.slack });
        let above = self.hi.is_some_and(|b| if self.strict_hi { lo >= b } else { lo > b + self.slack });
        below || above
    }

    /// The verdict on a value `x` with its 95 % interval `ci` (`None`:
    /// judged by the point value).
    pub fn verdict(&self, x: f64, ci: Option<[f64; 2]>) -> (Verdict, Basis) {
        match ci {
            // The band is an interval, so it holds the whole of [lo, hi]
            // exactly when it holds both ends.
            Some([lo, hi]) if self.contains(lo) && self.contains(hi) => (Verdict::Holds, Basis::Interval),
            Some(ci) if self.misses(ci) => (Verdict::Fails, Basis::Interval),
            Some(_) => (Verdict::Inconclusive, Basis::Interval),
            None if self.contains(x) => (Verdict::Holds, Basis::Point),
            None => (Verdict::Fails, Basis::Point),
        }
    }
}

/// A headline claim of the reference study, checked on this record.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    /// The claim, as the reference study states it.
    pub claim: String,
    /// What this run measured.
    pub measured: String,
    /// The verdict (METHOD.md 8).
    pub verdict: Verdict,
    /// Whether the claim holds (`verdict == holds`), kept for readers of
    /// earlier reports.
    pub holds: bool,
    /// What the verdict rests on (`null` when `n/a`; for a two-part claim
    /// `interval` only when both parts' verdicts rest on intervals).
    pub basis: Option<Basis>,
    /// Why the claim cannot be assessed (`n/a` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The band `[lo, hi]` of values for which the claim holds (`null`:
    /// unbounded), for each part of a two-part claim.
    pub band: [Option<f64>; 2],
    /// The measured value: `d = (P_a - P_b) / |P_b|` as a fraction; the slope in kW
    /// per unit alpha; `alpha*`. `None` for a two-part claim (its parts have
    /// the values) and where the claim cannot be assessed.
    pub value: Option<f64>,
    /// 95 % bootstrap interval of `value` (`None` without the bootstrap, with
    /// fewer than 10 day blocks, and for a two-part claim).
    pub ci95: Option<[f64; 2]>,
    /// The two parts of a two-sensor claim (single, multiple), each with its
    /// value, interval and verdict; empty for the others.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<FindingPart>,
}

/// One sensor's part of a two-sensor claim.
#[derive(Debug, Clone, Serialize)]
pub struct FindingPart {
    /// `single` or `multiple`.
    pub name: &'static str,
    /// Its value (`d` or moves fraction); `None` where it cannot be assessed.
    pub value: Option<f64>,
    /// Its 95 % bootstrap interval.
    pub ci95: Option<[f64; 2]>,
    /// Its verdict.
    pub verdict: Verdict,
    /// What its verdict rests on (`null` when `n/a`).
    pub basis: Option<Basis>,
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

/// Index of the first maximum.
pub(super) fn argmax(v: &[f64]) -> usize {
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
    let d = relative;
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

/// The six statistics of one sample, in finding order: `[value, NaN, NaN]`,
/// or for a two-sensor finding `[NaN, part single, part multiple]`.
fn statistics(s: &Sample, alphas: &[f64]) -> [[f64; 3]; 6] {
    let v = values(s, alphas);
    let nan = f64::NAN;
    [
        [v.remote_multiple, nan, nan],
        [v.remote_single, nan, nan],
        [nan, v.single_fixed, v.multiple_fixed],
        [nan, s.pi_moves[0], s.pi_moves[1]],
        [v.slope.unwrap_or(nan), nan, nan],
        [alphas[v.best_alpha], nan, nan],
    ]
}

/// METHOD.md section 8's band of each claim, `[lo, hi]` (`None`: unbounded):
/// the claim holds when its value (each part, for the two-part claims) lies in
/// it; the slope's upper bound 0 is strict, and `alpha*` gets 1e-9 of slack
/// for the decimal alpha grid ([`band`]).
pub const BANDS: [[Option<f64>; 2]; 6] = [
    [Some(0.055), Some(0.165)],
    [Some(0.075), Some(0.225)],
    [Some(-0.05), Some(0.05)],
    [None, Some(0.01)],
    [None, Some(0.0)],
    [Some(0.49), Some(0.59)],
];

/// The band of finding `f` (index into [`BANDS`]) with its strictness and slack.
pub fn band(f: usize) -> Band {
    Band {
        lo: BANDS[f][0],
        hi: BANDS[f][1],
        strict_lo: false,
        strict_hi: f == SLOPE,
        slack: if f == ALPHA { 1e-9 } else { 0.0 },
    }
}

/// The findings in report order.
const SLOPE: usize = 4;
const ALPHA: usize = 5;

/// Why a claim comparing `P_a` with a reference power `P_b = 0` cannot be
/// assessed (METHOD.md 8): `d = (P_a - P_b) / |P_b|` is undefined.
const ZERO_REFERENCE: &str = "reference power is zero";

/// `P_a` against `P_b` for a claim's text: `+3.0%`, or `n/a` when the
/// reference is zero.
fn pct_text(a: f64, b: f64) -> String {
    if b == 0.0 {
        "n/a".to_string()
    } else {
        format!("{:+.1}%", pct(a, b))
    }
}

/// Why the UCB claims (the slope, `alpha*`) cannot be assessed on `s`, if so
/// (METHOD.md 8): a flat sweep of the multiple sensor (every alpha ties), and
/// for the slope fewer than two swept alphas above the best.
fn ucb_reasons(s: &Sample, alphas: &[f64]) -> [Option<String>; 2] {
    let sweep = &s.sweep[1];
    let (lo, hi) = sweep.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let scale = sweep.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if hi - lo <= 1e-9 * scale {
        let why = format!(
            "the UCB sweep of the multiple sensor is flat ({} alphas within {:.3e} kW of {hi:.3} kW): every alpha ties",
            sweep.len(),
            hi - lo
        );
        return [Some(why.clone()), Some(why)];
    }
    let best = argmax(sweep);
    let above = alphas.len() - 1 - best;
    let slope = (above < 2)
        .then(|| format!("fewer than two swept alphas above the best ({above} above alpha* = {:.2})", alphas[best]));
    [slope, None]
}

/// A value and its interval judged in `band`; `reason` makes it `n/a`.
pub(super) fn judge(
    band: Band,
    value: f64,
    ci: Option<[f64; 2]>,
    reason: Option<&str>,
) -> (Verdict, Option<Basis>, Option<String>) {
    match reason {
        Some(why) => (Verdict::NotAssessable, None, Some(why.to_string())),
        None if !value.is_finite() => {
            (Verdict::NotAssessable, None, Some("the value is undefined on this record".to_string()))
        }
        None => {
            let (v, b) = band.verdict(value, ci);
            (v, Some(b), None)
        }
    }
}

/// The reference study's headline claims, measured on `point` (with
/// `moves` the PI moves of single and multiple, for the text), with the
/// intervals of `resamples` (one [`Sample`] per bootstrap resample; empty:
/// no intervals). `alphas` is the UCB sweep, ascending. `all_na` makes every
/// claim `n/a` with that reason (fewer than one day evaluated).
pub(super) fn findings(
    point: &Sample,
    moves: [usize; 2],
    alphas: &[f64],
    resamples: &[Sample],
    all_na: Option<&str>,
) -> Vec<Finding> {
    let st = statistics(point, alphas);
    let v = values(point, alphas);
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
    let [slope_na, alpha_na] = ucb_reasons(point, alphas);
    let [single, multiple, remote] = v.best;
    let fixed = point.fixed;
    // The reference power `P_b` of the claims judged by `d`, in finding order.
    let references = [multiple, single, fixed];
    let reason = |f: usize| -> Option<String> {
        all_na.map(str::to_string).or(match f {
            SLOPE => slope_na.clone(),
            ALPHA => alpha_na.clone(),
            _ if references.get(f) == Some(&0.0) => Some(ZERO_REFERENCE.to_string()),
            _ => None,
        })
    };
    let best_alpha = alphas[v.best_alpha];
    let best_kw = point.sweep[1][v.best_alpha];
    let (last_alpha, last_kw) = (alphas[alphas.len() - 1], point.sweep[1][alphas.len() - 1]);
    let texts = [
        (
            "remote beats multiple by about 11% (best strategy per sensor)",
            format!("remote {remote:.3} kW vs multiple {multiple:.3} kW: {}", pct_text(remote, multiple)),
        ),
        (
            "remote beats single by about 15% (best strategy per sensor)",
            format!("remote {remote:.3} kW vs single {single:.3} kW: {}", pct_text(remote, single)),
        ),
        (
            "single and multiple perform about on par with the best fixed altitude (within 5%)",
            format!(
                "single {}, multiple {} vs fixed best {fixed:.3} kW",
                pct_text(single, fixed),
                pct_text(multiple, fixed)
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
        .map(|(f, (claim, measured))| {
            let why = reason(f);
            // (verdict, basis, reason, value, interval, parts)
            let (verdict, basis, reason, value, ci95, parts) = if st[f][1].is_nan() {
                let (verdict, basis, reason) = judge(band(f), st[f][0], cis[f][0], why.as_deref());
                let assessed = verdict != Verdict::NotAssessable;
                let ci = if assessed { cis[f][0] } else { None };
                (verdict, basis, reason, assessed.then_some(st[f][0]), ci, Vec::new())
            } else {
                let parts: Vec<FindingPart> = [(1, "single"), (2, "multiple")]
                    .into_iter()
                    .map(|(c, name)| {
                        let (verdict, basis, _) = judge(band(f), st[f][c], cis[f][c], why.as_deref());
                        let assessed = verdict != Verdict::NotAssessable;
                        FindingPart {
                            name,
                            value: assessed.then_some(st[f][c]),
                            ci95: if assessed { cis[f][c] } else { None },
                            verdict,
                            basis,
                        }
                    })
                    .collect();
                let verdict = Verdict::both(parts[0].verdict, parts[1].verdict);
                let basis = match (parts[0].basis, parts[1].basis) {
                    _ if verdict == Verdict::NotAssessable => None,
                    (Some(Basis::Interval), Some(Basis::Interval)) => Some(Basis::Interval),
                    _ => Some(Basis::Point),
                };
                let reason = (verdict == Verdict::NotAssessable)
                    .then(|| why.unwrap_or_else(|| "a part's value is undefined on this record".to_string()));
                (verdict, basis, reason, None, None, parts)
            };
            Finding {
                claim: claim.into(),
                measured,
                verdict,
                holds: verdict == Verdict::Holds,
                basis,
                reason,
                band: BANDS[f],
                value,
                ci95,
                parts,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sample(remote: f64, multiple: f64, single: f64, fixed: f64) -> Sample {
        Sample {
            ee: [single, multiple, remote],
            pi: [0.0; 3],
            sweep: [vec![0.0, 0.0], vec![2.0, 1.0], vec![0.0, 0.0]],
            fixed,
            pi_moves: [0.0, 0.02],
        }
    }

    #[test]
    fn claims_are_judged_by_magnitude() {
        let alphas = [0.54, 0.55];
        // remote +11% over multiple, +15% over single; single -4%, multiple -3.5% vs fixed
        let f = findings(&sample(111.0, 100.0, 111.0 / 1.15, 100.0), [0, 3], &alphas, &[], None);
        assert!(f[0].holds && f[1].holds, "{f:?}");
        assert_eq!((f[0].verdict, f[0].basis), (Verdict::Holds, Some(Basis::Point)));
        assert!((f[0].value.unwrap() - 0.11).abs() < 1e-12);
        assert_eq!(f[2].verdict, Verdict::Holds);
        // two-part claims: no value or interval of their own
        assert_eq!((f[2].value, f[2].ci95, f[2].parts.len()), (None, None, 2));
        assert_eq!(f[3].verdict, Verdict::Fails, "multiple moves 2% of epochs");
        assert_eq!(f[3].parts[0].verdict, Verdict::Holds);
        assert_eq!((f[3].parts[1].value, f[3].parts[1].verdict), (Some(0.02), Verdict::Fails));
        assert_eq!((f[5].value, f[5].verdict), (Some(0.54), Verdict::Holds));
        // best alpha 0.54 with one alpha above it: the slope cannot be assessed
        assert_eq!((f[4].verdict, f[4].value, f[4].basis), (Verdict::NotAssessable, None, None));
        assert!(f[4].reason.as_deref().unwrap().contains("fewer than two swept alphas above the best"), "{f:?}");
        assert!(!f[4].holds);
        // +30% is "beats" by sign but not "by about 11%"
        let f = findings(&sample(130.0, 100.0, 100.0, 100.0), [0, 0], &alphas, &[], None);
        assert_eq!((f[0].verdict, f[1].verdict), (Verdict::Fails, Verdict::Fails));
    }

    /// `sample(...)` with PI and the UCB sweeps far below EE, so that EE is
    /// every sensor's best whatever its sign.
    fn ee_best(remote: f64, multiple: f64, single: f64, fixed: f64) -> Sample {
        let low = -1e4;
        Sample {
            pi: [low; 3],
            sweep: [vec![low, low], vec![low + 2.0, low + 1.0], vec![low, low]],
            ..sample(remote, multiple, single, fixed)
        }
    }

    #[test]
    fn negative_references_keep_the_direction_of_a_claim() {
        let alphas = [0.54, 0.55];
        // Both negative: remote -715 kW against multiple -737 kW makes 22 kW
        // more, so remote beats multiple (by 3 %): `d > 0`, as for positive powers.
        let f = findings(&ee_best(-715.0, -737.0, -900.0, -740.0), [0, 0], &alphas, &[], None);
        let d = f[0].value.unwrap();
        assert!(d > 0.0 && (d - 22.0 / 737.0).abs() < 1e-12, "{:?}", f[0]);
        assert_eq!(f[0].verdict, Verdict::Fails, "3 % is not about 11 %");
        assert!(f[0].measured.ends_with(": +3.0%"), "{}", f[0].measured);
        // remote against single: 185 kW more than -900 kW
        assert!((f[1].value.unwrap() - 185.0 / 900.0).abs() < 1e-12, "{:?}", f[1]);
        assert_eq!(f[1].verdict, Verdict::Holds);
        // single 160 kW below the fixed -740 kW, multiple 3 kW above it
        let parts: Vec<f64> = f[2].parts.iter().map(|p| p.value.unwrap()).collect();
        assert!((parts[0] + 160.0 / 740.0).abs() < 1e-12 && (parts[1] - 3.0 / 740.0).abs() < 1e-12, "{parts:?}");
        assert_eq!((f[2].parts[0].verdict, f[2].parts[1].verdict), (Verdict::Fails, Verdict::Holds));
        assert!(
            f[2].measured.starts_with("single -21.6%, multiple +0.4% vs fixed best -740.000 kW"),
            "{}",
            f[2].measured
        );
        // The intervals use the same `d`: resamples where remote gains 1 to 40
        // kW on a negative multiple all have d > 0.
        let resamples: Vec<Sample> = (1..=40).map(|i| ee_best(-737.0 + i as f64, -737.0, -900.0, -740.0)).collect();
        let f = findings(&ee_best(-715.0, -737.0, -900.0, -740.0), [0, 0], &alphas, &resamples, None);
        let [lo, hi] = f[0].ci95.unwrap();
        assert!(lo > 0.0 && hi < 41.0 / 737.0, "{:?}", f[0]);
    }

    #[test]
    fn a_zero_reference_power_leaves_its_claims_unassessed() {
        let alphas = [0.54, 0.55];
        let f = findings(&ee_best(5.0, 0.0, 0.0, 0.0), [0, 0], &alphas, &[], None);
        for x in &f[..3] {
            assert_eq!((x.verdict, x.value, x.basis), (Verdict::NotAssessable, None, None), "{x:?}");
            assert_eq!(x.reason.as_deref(), Some("reference power is zero"), "{x:?}");
            assert!(x.parts.iter().all(|p| p.verdict == Verdict::NotAssessable && p.value.is_none()), "{x:?}");
            assert!(x.measured.contains("n/a") && !x.measured.contains("NaN"), "{}", x.measured);
        }
        // Only the claims against a zero power: remote against a positive single holds.
        let f = findings(&ee_best(111.0, 0.0, 111.0 / 1.15, 100.0), [0, 0], &alphas, &[], None);
        assert_eq!(f[0].reason.as_deref(), Some("reference power is zero"));
        assert_eq!((f[1].verdict, f[1].reason.as_deref()), (Verdict::Holds, None));
        // A resample whose reference is zero is left out of the interval.
        let resamples: Vec<Sample> =
            (0..41).map(|i| ee_best(111.0, if i == 0 { 0.0 } else { 100.0 }, 96.0, 100.0)).collect();
        let f = findings(&ee_best(111.0, 100.0, 96.0, 100.0), [0, 0], &alphas, &resamples, None);
        let d = f[0].value.unwrap();
        assert_eq!(f[0].ci95, Some([d, d]), "the 40 resamples of d = 0.11, the zero one left out");
    }

    #[test]
    fn a_flat_sweep_leaves_the_alpha_claims_unassessed() {
        let alphas = [0.5, 0.6, 0.7, 0.8];
        let mut s = sample(111.0, 100.0, 96.0, 100.0);
        // equal up to rounding error: the sign of the slope means nothing
        s.sweep[1] = vec![50.809, 50.809 + 1e-12, 50.809 - 1e-12, 50.809];
        let f = findings(&s, [0, 0], &alphas, &[], None);
        for k in [SLOPE, ALPHA] {
            assert_eq!(f[k].verdict, Verdict::NotAssessable, "{:?}", f[k]);
            assert!(f[k].reason.as_deref().unwrap().contains("flat"), "{:?}", f[k]);
        }
        assert_eq!(f[0].verdict, Verdict::Holds);
        // a sweep that falls by more than the rounding: assessed
        s.sweep[1] = vec![50.7, 51.0, 50.9, 50.8];
        let f = findings(&s, [0, 0], &alphas, &[], None);
        assert_eq!((f[SLOPE].verdict, f[ALPHA].verdict), (Verdict::Holds, Verdict::Fails));
    }

    #[test]
    fn under_a_day_every_claim_is_unassessed() {
        let f = findings(&sample(111.0, 100.0, 96.0, 100.0), [0, 0], &[0.54, 0.55], &[], Some("too short"));
        for x in &f {
            assert_eq!((x.verdict, x.basis, x.reason.as_deref()), (Verdict::NotAssessable, None, Some("too short")));
            assert!(x.value.is_none() && x.ci95.is_none() && !x.holds);
            assert!(x.parts.iter().all(|p| p.verdict == Verdict::NotAssessable && p.value.is_none()));
        }
    }

    #[test]
    fn intervals_decide_against_the_point() {
        // a point inside the band but an interval reaching out of it
        let resamples: Vec<Sample> =
            (0..41).map(|i| sample(100.0 * (1.0 + 0.005 * i as f64), 90.0, 87.0, 90.0)).collect();
        let f = findings(&sample(100.0, 90.0, 87.0, 90.0), [0, 0], &[0.54, 0.55], &resamples, None);
        // point d = 0.111; resampled d from 0.111 to 0.222
        assert_eq!((f[0].verdict, f[0].basis), (Verdict::Inconclusive, Some(Basis::Interval)), "{:?}", f[0]);
        assert!(f[0].ci95.unwrap()[1] > 0.165);
        assert_eq!(f[2].basis, Some(Basis::Interval));
    }

    #[test]
    fn two_part_verdicts_combine_as_method_8_says() {
        use Verdict::*;
        let all = [Holds, Fails, Inconclusive, NotAssessable];
        for a in all {
            for b in all {
                let want = if a == Holds && b == Holds {
                    Holds
                } else if a == Fails || b == Fails {
                    Fails
                } else if a == NotAssessable || b == NotAssessable {
                    NotAssessable
                } else {
                    Inconclusive
                };
                assert_eq!(Verdict::both(a, b), want, "{a} {b}");
                assert_eq!(Verdict::both(a, b), Verdict::both(b, a));
            }
        }
    }

    /// A band's edges, from a seeded draw.
    fn arb_band() -> impl Strategy<Value = Band> {
        (
            prop::option::of(-2.0f64..2.0),
            prop::option::of(0.0f64..3.0),
            any::<bool>(),
            any::<bool>(),
            prop_oneof![Just(0.0), Just(1e-9), Just(0.1)],
        )
            .prop_map(|(lo, width, strict_lo, strict_hi, slack)| Band {
                lo,
                hi: width.map(|w| lo.unwrap_or(0.0) + w),
                strict_lo,
                strict_hi,
                slack,
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha, ..ProptestConfig::default() })]
        /// Section 8's rule, checked on the points of the interval: holds
        /// when every point lies in the band, fails when none does,
        /// inconclusive when some do and some do not; without an interval,
        /// the point value alone.
        #[test]
        fn verdicts_follow_the_interval_and_the_band(
            band in arb_band(),
            a in -3.0f64..4.0,
            w in 0.0f64..2.0,
            x in -3.0f64..4.0,
        ) {
            let ci = [a, a + w];
            let (verdict, basis) = band.verdict(x, Some(ci));
            prop_assert_eq!(basis, Basis::Interval);
            // The interval's ends, a fine grid inside it and the band's edges
            // (where they fall inside it) decide membership of the whole.
            let mut points: Vec<f64> = (0..=400).map(|i| a + w * i as f64 / 400.0).collect();
            for edge in [band.lo.map(|l| l - band.slack), band.hi, band.hi.map(|h| h + band.slack)].into_iter().flatten() {
                for e in [edge, edge.next_down(), edge.next_up()] {
                    if e >= ci[0] && e <= ci[1] {
                        points.push(e);
                    }
                }
            }
            let inside = points.iter().filter(|&&p| band.contains(p)).count();
            let want = if inside == points.len() {
                Verdict::Holds
            } else if inside == 0 {
                Verdict::Fails
            } else {
                Verdict::Inconclusive
            };
            prop_assert_eq!(verdict, want, "band {:?} interval {:?}", band, ci);
            let point = band.verdict(x, None);
            prop_assert_eq!(point, (if band.contains(x) { Verdict::Holds } else { Verdict::Fails }, Basis::Point));
        }
    }
}
