//! `awe fit`'s outputs: a forecast's fitted values (METHOD.md 13) as a
//! TOML parameter file, which `--fitted FILE` reads back
//! ([`crate::config_file::read_fitted`]), or as JSON.

use planner::forecast::Fitted;
use planner::num::Num;

/// The fitted values as TOML: a comment saying what was fitted on what,
/// then the `forecast` key, the report's keys and the `[fit]` table of
/// the values a run, an FMU or another tool takes.
pub fn toml(fitted: &Fitted, fitting_data: &str) -> String {
    let body = toml::to_string(fitted).expect("fitted values serialize as TOML");
    format!(
        "# The {} forecast's values (METHOD.md 13), fitted on {fitting_data}.\n# Read back by `awe run|study|compare --fitted FILE`.\n{body}",
        fitted.model().name()
    )
}

/// The fitted values as JSON (one object, as [`toml`]'s table), with a
/// final newline.
pub fn json(fitted: &Fitted) -> String {
    let mut s = serde_json::to_string_pretty(fitted).expect("fitted values serialize as JSON");
    s.push('\n');
    s
}

/// One line of the fitted values for a run's diagnostics (`None` for
/// persistence and memory, which fit nothing).
pub fn summary(fitted: &Fitted) -> Option<String> {
    match fitted {
        Fitted::Persistence | Fitted::Memory => None,
        Fitted::Shear(r) => {
            let f = &r.fit;
            Some(format!(
                "shear forecast fitted on {} intervals: beta {:.4}, Sigma_b [[{:.4}, {:.4}], [{:.4}, {:.4}]]",
                r.intervals, f.shear_exponent, f.sigma_hh, f.sigma_ht, f.sigma_ht, f.sigma_tt
            ))
        }
        Fitted::Gpkf(r) => {
            let f = &r.fit;
            let edge = if r.at_grid_edge.is_empty() {
                String::new()
            } else {
                format!(" (on the grid's edge: {})", r.at_grid_edge.join(", "))
            };
            Some(format!(
                "gpkf forecast fitted on {} intervals: kernel {}, l_h {} m, l_t {} intervals, r {:.4} m^2/s^2, q {:.4} m^2/s^2{edge}",
                r.intervals,
                f.gp_kernel.name(),
                Num(f.gp_length_height),
                Num(f.gp_length_time),
                f.gp_noise,
                f.gp_variance
            ))
        }
    }
}
