//! The export limit of METHOD.md section 14 in the `awe` program: the
//! options of `study`, `run` and `compare` ([`CapArgs`]) and what the
//! outputs say of the limit (the study's table section, [`table`]; the
//! comparison's line, [`compare_line`]; the report page's section is
//! [`crate::html`]'s).
//! Without a limit every output is as it was: each of these says nothing.

use clap::Args;
use planner::cap::{ExportLimit, ExportLimitInfo};
use planner::record::Record;
use planner::report::RunError;
use planner::study::{CapComparison, StudyReport};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The export limit options (at most one of the two).
#[derive(Debug, Clone, Args, Default)]
#[group(id = "export", multiple = false)]
pub struct CapArgs {
    /// Export limit (METHOD.md 14): a cap on the generated power, in kW, in
    /// every interval; `inf` or any value >= 1e30 is none [none].
    #[arg(long, value_name = "KW", allow_negative_numbers = true)]
    pub export_limit: Option<f64>,
    /// Export limit per record interval (METHOD.md 14): a CSV `time,cap_kw`
    /// with one row per record interval in the record's order, times as the
    /// record's, caps in kW (>= 0, or `inf` for none).
    #[arg(long, value_name = "FILE")]
    pub export_limit_file: Option<PathBuf>,
}

/// The export limit options of the commands whose controllers may plan
/// cap-blind (`run`, `compare`; the study flies both ways).
#[derive(Debug, Clone, Args, Default)]
pub struct PlanCapArgs {
    /// The limit itself.
    #[command(flatten)]
    pub limit: CapArgs,
    /// Under an export limit, plan as if there were none (the cap-blind
    /// controller of METHOD.md 14), the cap still curtailing what is flown.
    #[arg(long, requires = "export")]
    pub cap_blind: bool,
}

impl CapArgs {
    /// The export limit over `record`, checked (none without an option).
    pub fn limit(&self, record: &Record) -> Result<ExportLimit, RunError> {
        Ok(match (&self.export_limit_file, self.export_limit) {
            (Some(path), _) => ExportLimit::read(path, &record.times_s)?,
            (None, Some(kw)) => ExportLimit::constant(kw)?,
            (None, None) => ExportLimit::None,
        })
    }
}

/// The limit in words: `40 kW in every interval`, `caps.csv (96 of 192
/// intervals capped, the smallest 20 kW)`.
pub fn describe(info: &ExportLimitInfo) -> String {
    match info {
        ExportLimitInfo::Constant { kw } => format!("{kw} kW in every interval"),
        ExportLimitInfo::Series { path, intervals, capped, min_kw, .. } => {
            let smallest = min_kw.map_or(String::new(), |m| format!(", the smallest {m} kW"));
            format!("{path} ({capped} of {intervals} intervals capped{smallest})")
        }
    }
}

/// The comparison's line of one sensor.
fn comparison_line(c: &CapComparison) -> String {
    let ci = c.ci95.map_or(String::new(), |[lo, hi]| format!(" [95 % {lo:+.3}, {hi:+.3}]"));
    format!(
        "{:<9} aware {} {:.3} kW (curtailed {:.3} kW, {:.3} MWh) - blind {} {:.3} kW (curtailed {:.3} kW, {:.3} MWh) = {:+.3} kW{ci}",
        c.sensor.name(),
        c.aware,
        c.aware_kw,
        c.aware_curtailed_kw,
        c.aware_curtailed_mwh,
        c.blind,
        c.blind_kw,
        c.blind_curtailed_kw,
        c.blind_curtailed_mwh,
        c.difference_kw
    )
}

/// The study table's section on the export limit: the curtailed power of
/// every scenario (cap-aware and cap-blind) and baseline, and the
/// comparison per sensor; empty without a limit.
pub fn table(r: &StudyReport) -> String {
    let Some(info) = &r.export_limit else { return String::new() };
    let mut s = String::new();
    let _ = writeln!(s, "\nexport limit (METHOD.md 14): {}; curtailed = mean P_gen - p1", describe(info));
    let _ = writeln!(
        s,
        "{:<10} {:<28} {:>6} {:>12} {:>12} {:>12}",
        "sensor", "objective", "alpha", "planning", "net kW", "curtailed kW"
    );
    for (way, scenarios) in [("cap-aware", &r.scenarios), ("cap-blind", &r.cap_blind_scenarios)] {
        for sc in scenarios {
            let alpha = sc.alpha.map_or("-".into(), |a| format!("{a:.2}"));
            let cut = sc.metrics.p1_curtailed_kw.unwrap_or(0.0);
            let _ = writeln!(
                s,
                "{:<10} {:<28} {:>6} {:>12} {:>12.3} {:>12.3}",
                sc.sensor.name(),
                sc.objective,
                alpha,
                way,
                sc.metrics.mean_power_kw,
                cut
            );
        }
    }
    for (name, b) in crate::report::baselines(r) {
        let cut = b.metrics.p1_curtailed_kw.unwrap_or(0.0);
        let _ = writeln!(
            s,
            "{:<10} {:<28} {:>6} {:>12} {:>12.3} {:>12.3}",
            "baseline",
            name.replace('_', " "),
            "-",
            "all caps",
            b.metrics.mean_power_kw,
            cut
        );
    }
    let _ =
        writeln!(s, "\ncap-aware against cap-blind, best strategy per sensor (aware minus blind, paired interval):");
    for c in &r.cap_comparison {
        let _ = writeln!(s, "  {}", comparison_line(c));
    }
    s
}

/// The comparison table's line on the export limit; empty without one.
pub fn compare_line(r: &planner::compare::CompareReport) -> String {
    let Some(info) = &r.export_limit else { return String::new() };
    let plan = if r.cap_blind { "planned cap-blind" } else { "planned cap-aware" };
    let cuts: Vec<String> = r
        .rows
        .iter()
        .map(|row| format!("{} {} {:.3}", row.sensor.name(), row.planner, row.p1_curtailed_kw.unwrap_or(0.0)))
        .collect();
    format!("export limit: {} ({plan}); curtailed kW: {}\n", describe(info), cuts.join(", "))
}
