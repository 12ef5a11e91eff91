//! The findings as the figures and `report.html` show them: each claim's
//! verdict of METHOD.md section 8 (holds, fails, inconclusive, n/a), the
//! basis it was judged on, its rows of values (the value itself, or the two
//! parts of a two-sensor claim) and the unit of those values.
//!
//! A finding is read through its JSON form (the very fields of
//! `study.json`), so that what the outputs show is what the report says; a
//! verdict missing from it is derived from `holds`, and a part's from its
//! value and the band.

use planner::study::Finding;
use serde::Deserialize;

/// The four verdicts of METHOD.md section 8.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The 95 % interval (or the point value) lies inside the band.
    Holds,
    /// The 95 % interval (or the point value) lies outside the band.
    Fails,
    /// The interval meets both the band and its outside.
    Inconclusive,
    /// The claim cannot be assessed on this record.
    NotApplicable,
}

impl Verdict {
    /// Every verdict, in the order legends list them.
    pub const ALL: [Verdict; 4] = [Verdict::Holds, Verdict::Fails, Verdict::Inconclusive, Verdict::NotApplicable];

    /// The name `study.json` gives it.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotApplicable => "n/a",
        }
    }

    /// The verdict named `s` (as in `study.json`).
    pub fn parse(s: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// One row of values of a finding: the value itself or one part.
#[derive(Debug, Clone)]
pub struct Row {
    /// `measured`, or the part's name (`single`, `multiple`).
    pub label: String,
    /// The value (`None`: not defined on this record).
    pub value: Option<f64>,
    /// Its 95 % interval.
    pub ci95: Option<[f64; 2]>,
    /// Its verdict.
    pub verdict: Verdict,
}

/// A finding as shown: claim, measured text, verdict, basis, reason, band,
/// value and interval, parts.
#[derive(Debug, Clone)]
pub struct FindingView {
    /// The claim.
    pub claim: String,
    /// What was measured, as text.
    pub measured: String,
    /// The verdict.
    pub verdict: Verdict,
    /// `interval` or `point` (`None` when the report does not say).
    pub basis: Option<String>,
    /// Why the claim is `n/a`.
    pub reason: Option<String>,
    /// The band where the claim holds (`None`: unbounded).
    pub band: [Option<f64>; 2],
    /// The value (`None` for a two-part claim or an undefined value).
    pub value: Option<f64>,
    /// Its 95 % interval.
    pub ci95: Option<[f64; 2]>,
    /// The parts of a two-sensor claim.
    pub parts: Vec<Row>,
}

#[derive(Deserialize)]
struct RawPart {
    name: String,
    #[serde(default)]
    value: Option<f64>,
    #[serde(default)]
    ci95: Option<[f64; 2]>,
    #[serde(default)]
    verdict: Option<String>,
}

#[derive(Deserialize)]
struct Raw {
    claim: String,
    #[serde(default)]
    measured: String,
    #[serde(default)]
    holds: bool,
    #[serde(default)]
    verdict: Option<String>,
    #[serde(default)]
    basis: Option<String>,
    #[serde(default)]
    reason: Option<String>,
    #[serde(default)]
    band: [Option<f64>; 2],
    #[serde(default)]
    value: Option<f64>,
    #[serde(default)]
    ci95: Option<[f64; 2]>,
    #[serde(default)]
    parts: Vec<RawPart>,
}

fn in_band(x: f64, band: [Option<f64>; 2]) -> bool {
    band[0].is_none_or(|lo| x >= lo) && band[1].is_none_or(|hi| x <= hi)
}

impl FindingView {
    /// The view of `f`, read from its JSON form.
    pub fn of(f: &Finding) -> FindingView {
        let raw: Raw =
            serde_json::to_value(f).ok().and_then(|v| serde_json::from_value(v).ok()).unwrap_or_else(|| Raw {
                claim: f.claim.clone(),
                measured: f.measured.clone(),
                holds: false,
                verdict: Some("n/a".into()),
                basis: None,
                reason: Some("the finding could not be read".into()),
                band: [None, None],
                value: None,
                ci95: None,
                parts: Vec::new(),
            });
        let verdict = raw.verdict.as_deref().and_then(Verdict::parse).unwrap_or(if raw.holds {
            Verdict::Holds
        } else {
            Verdict::Fails
        });
        let band = raw.band;
        let parts = raw
            .parts
            .into_iter()
            .map(|p| Row {
                verdict: p.verdict.as_deref().and_then(Verdict::parse).unwrap_or(match p.value {
                    Some(v) if in_band(v, band) => Verdict::Holds,
                    Some(_) => Verdict::Fails,
                    None => Verdict::NotApplicable,
                }),
                label: p.name,
                value: p.value,
                ci95: p.ci95,
            })
            .collect();
        FindingView {
            claim: raw.claim,
            measured: raw.measured,
            verdict,
            basis: raw.basis,
            reason: raw.reason,
            band,
            value: raw.value,
            ci95: raw.ci95,
            parts,
        }
    }

    /// The rows of values: the parts of a two-part claim, else the value.
    pub fn rows(&self) -> Vec<Row> {
        if self.parts.is_empty() {
            vec![Row { label: "measured".into(), value: self.value, ci95: self.ci95, verdict: self.verdict }]
        } else {
            self.parts.clone()
        }
    }
}

/// What a claim's value is, with its unit (METHOD.md section 8: `d` as a
/// fraction, the moves fraction, the slope in kW per unit alpha, `alpha*`).
pub fn unit(claim: &str) -> &'static str {
    if claim.contains("beats") {
        "d = P(remote) / P(other sensor) - 1 (fraction)"
    } else if claim.contains("on par") {
        "d = P(sensor) / P(best fixed altitude) - 1 (fraction)"
    } else if claim.contains("probability of improvement") {
        "moves / decision epochs (fraction)"
    } else if claim.contains("loses power") {
        "slope of mean net power past the best alpha (kW per unit alpha)"
    } else if claim.contains("best UCB alpha") {
        "best alpha, alpha* (dimensionless)"
    } else {
        "value"
    }
}
