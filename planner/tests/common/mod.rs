//! What the planner's integration tests share.

use planner::record::Record;

/// Intervals `from..to` of a record, as a record of its own.
pub fn slice(r: &Record, from: usize, to: usize) -> Record {
    let g = r.gates();
    Record {
        times_s: r.times_s[from..to].to_vec(),
        heights_m: r.heights_m.clone(),
        speeds: r.speeds[from * g..to * g].to_vec(),
        interval_s: r.interval_s,
        source: format!("{} [{from}..{to})", r.source),
    }
}
