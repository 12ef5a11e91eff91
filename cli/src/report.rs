//! The study's report as the report files show it, beside what the planner
//! reports: the extras of the record read ([`Extras`]) and the baselines in
//! report order ([`baselines`]). Shared by the study's outputs
//! ([`crate::study`]) and the report page ([`crate::html`]), which is one
//! of them.

use crate::args::{date_time, format_time, Loaded};
use crate::figures;
use planner::study::{Baseline, StudyReport};

/// The baselines in report order, named as in `study.csv`.
pub fn baselines(r: &StudyReport) -> Vec<(&'static str, &Baseline)> {
    let b = &r.baselines;
    let mut out = vec![("omniscient", &b.omniscient), ("fixed_best", &b.fixed_best), ("fixed_worst", &b.fixed_worst)];
    if let Some(x) = &b.fixed_trained_best {
        out.push(("fixed_trained_best", x));
    }
    if let Some(x) = &b.fixed_trained_worst {
        out.push(("fixed_trained_worst", x));
    }
    out
}

/// What the report files say about the study beyond its report: when the
/// record's intervals are (for dated axes and the span), how many values
/// reading filled, and the program's version.
#[derive(Debug, Clone, Default)]
pub struct Extras {
    /// The record's times (for the figures' time axes).
    pub timeline: figures::Timeline,
    /// The record's first and last interval start, as written in a trajectory.
    pub span: Option<[String; 2]>,
    /// Values reading filled (`--fill`).
    pub filled: usize,
    /// What reading did (fills, resampling), as stderr said it.
    pub note: Option<String>,
}

impl Extras {
    /// The extras of a study of `r` on the record `loaded`.
    pub fn new(loaded: &Loaded, r: &StudyReport) -> Extras {
        let times = &loaded.record.times_s;
        let first = r.evaluation.train_intervals;
        Extras {
            timeline: figures::Timeline { start_s: times.get(first).copied().filter(|&t| date_time(t).is_some()) },
            span: times.first().zip(times.last()).map(|(&a, &b)| [format_time(a), format_time(b)]),
            filled: loaded.filled,
            note: loaded.note.clone(),
        }
    }
}

/// A scenario's objective as the tables of a study of several forecasts
/// name it: `ucb(0.62)` for UCB at its alpha.
pub fn objective(objective: &str, alpha: Option<f64>) -> String {
    alpha.map_or(objective.to_string(), |a| format!("{objective}({a:.2})"))
}
