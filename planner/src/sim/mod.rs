//! The closed-loop season simulator and its baselines (METHOD.md section 7):
//! model predictive control over a wind record, the omniscient optimum, the
//! best and worst fixed altitudes, and the metrics of section 8.
//!
//! From the top down, each file one concept, each using only those below it:
//!
//! - [`pool`]: several lockstep seasons side by side on a pool of threads
//!   (a study's three sensors);
//! - [`mpc`]: a checked season ([`Season`]) and the entry points of the
//!   MPC loop ([`simulate`], [`season()`], [`season_flown`], ...);
//! - [`lockstep`]: the engine of the loop, several controllers in lockstep
//!   sharing each epoch's forecasts, and the `Sigma` of each epoch
//!   ([`SigmaSchedule`]);
//! - [`policy`]: the controller and its planning epoch ([`Policy`],
//!   [`Epoch`], [`EpochView`]) and what a sensor observes ([`mask`]);
//! - [`cache`]: what a controller keeps from epoch to epoch ([`PlanCache`]);
//! - [`baselines`]: the omniscient optimum and the fixed altitudes;
//! - [`trajectory`]: what a run flew ([`Trajectory`], or its running
//!   [`Tally`]) and its [`Metrics`].

pub mod baselines;
pub mod cache;
pub mod lockstep;
pub mod mpc;
pub mod policy;
pub mod pool;
pub mod trajectory;

pub use baselines::{
    fixed, fixed_at, fixed_at_capped, fixed_capped, fixed_gate, fixed_gate_capped, omniscient, omniscient_capped,
};
pub use cache::{PlanCache, SAMPLE_CACHE_MAX};
pub use lockstep::SigmaSchedule;
pub use mpc::{
    season, season_flown, season_flown_unobserved, season_unobserved, simulate, simulate_many, simulate_many_with,
    simulate_observed, Season,
};
pub use policy::{mask, Epoch, EpochView, Policy};
pub use pool::{seasons_flown_unobserved, Unit, MAX_THREADS};
pub use trajectory::{ratio, Metrics, Tally, Trajectory};

#[cfg(test)]
use fixture::toy;

/// What the tests of the simulator share.
#[cfg(test)]
mod fixture {
    use crate::config::Params;
    use crate::grid::Grid;
    use crate::record::Wind;

    /// A small season shared by the tests of the simulator: 18 gates, 60
    /// intervals of smooth wind.
    pub(super) fn toy() -> (Params, Grid, Wind) {
        let params = Params { samples: 20, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        let rows: Vec<Vec<f64>> = (0..60)
            .map(|k| (0..18).map(|i| 5.0 + 0.3 * i as f64 + 3.0 * ((k as f64) / 7.0 + i as f64 / 9.0).sin()).collect())
            .collect();
        (params, grid, Wind::from_rows(&rows))
    }
}
