//! The findings as the figures and `report.html` show them: each claim's
//! verdict of METHOD.md section 8 (holds, fails, inconclusive, n/a, the
//! planner's [`Verdict`]), the basis it was judged on, its rows of values
//! (the value itself, or the two parts of a two-sensor claim) and the unit of
//! those values.

pub use planner::study::Verdict;
use planner::study::{Basis, Finding};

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
    /// `interval` or `point` (`None` when the claim is `n/a`).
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

impl FindingView {
    /// The view of `f`.
    pub fn of(f: &Finding) -> FindingView {
        let parts = f
            .parts
            .iter()
            .map(|p| Row { label: p.name.to_string(), value: p.value, ci95: p.ci95, verdict: p.verdict })
            .collect();
        FindingView {
            claim: f.claim.clone(),
            measured: f.measured.clone(),
            verdict: f.verdict,
            basis: f.basis.map(|b| match b {
                Basis::Interval => "interval".to_string(),
                Basis::Point => "point".to_string(),
            }),
            reason: f.reason.clone(),
            band: f.band,
            value: f.value,
            ci95: f.ci95,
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
