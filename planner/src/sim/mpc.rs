//! A season checked once for every entry point ([`Season`]), and the entry
//! points of the MPC loop: one controller or several over a record, with an
//! observer or without, keeping each run's trajectory or telling its gates
//! as they are flown. The loop itself is [`super::lockstep`]'s.

use super::lockstep::{lockstep, SigmaSchedule};
use super::policy::{EpochView, Policy};
use super::trajectory::Trajectory;
use crate::config::{ConfigError, Params};
use crate::grid::Grid;
use crate::record::{Record, Wind};
use crate::solve::SolveError;

/// A season's operating gates and the record's wind on them, checked once
/// for every entry point (the study, compare, scale, single runs).
#[derive(Debug, Clone)]
pub struct Season {
    /// Operating gates.
    pub grid: Grid,
    /// The record's wind on the operating gates.
    pub wind: Wind,
}

impl Season {
    /// Validates `params` against the record (the interval must be `tau`)
    /// and builds the operating gates.
    pub fn new(record: &Record, params: &Params) -> Result<Season, ConfigError> {
        params.validate()?;
        params.check_interval(record.interval_s)?;
        let grid = Grid::new(&record.heights_m, params)?;
        let wind = record.operating(&grid);
        Ok(Season { grid, wind })
    }
}

/// Runs several controllers over the same record in lockstep. Controllers
/// that share a sensor configuration and `Sigma` see the same forecast
/// whenever they flew the same gate (and, with memory, remember the same
/// last-seen intervals), so each distinct forecast is built and evaluated
/// once per epoch.
pub fn simulate_many(policies: &[Policy], wind: &Wind) -> Result<Vec<Trajectory>, SolveError> {
    simulate_many_with(policies, wind, &|| {})
}

/// As [`simulate_many`], calling `tick` after every epoch (for progress bars).
pub fn simulate_many_with(
    policies: &[Policy],
    wind: &Wind,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Trajectory>, SolveError> {
    season_unobserved(policies, wind, SigmaSchedule::Fixed, tick)
}

/// Runs one controller over the record.
pub fn simulate(policy: &Policy, wind: &Wind) -> Result<Trajectory, SolveError> {
    Ok(season_unobserved(std::slice::from_ref(policy), wind, SigmaSchedule::Fixed, &|| {})?.remove(0))
}

/// As [`simulate`], showing every planning epoch to `observe`.
pub fn simulate_observed(
    policy: &Policy,
    wind: &Wind,
    observe: &mut dyn FnMut(&EpochView<'_>),
) -> Result<Trajectory, SolveError> {
    Ok(season(std::slice::from_ref(policy), wind, SigmaSchedule::Fixed, &|| {}, observe)?.remove(0))
}

/// The MPC loop of METHOD.md section 7 (with 11.2's `Sigma_k` and 11.3's
/// memory), for one or more controllers in lockstep; `tick` after every
/// epoch, `observe` sees every run's every epoch. `wind` is the evaluated
/// part: its interval 0 is the launch interval. [`season_flown`], keeping
/// every run's gates for its trajectory.
pub fn season(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    observe: &mut dyn FnMut(&EpochView<'_>),
) -> Result<Vec<Trajectory>, SolveError> {
    trajectories(policies, wind, |flown| lockstep(policies, wind, schedule, tick, Some(observe), flown))
}

/// [`season`] with no observer: the runs' horizon problems are solved
/// without building what only an observer reads (a UCB sweep's runs read
/// shared [`UcbPlanes`](crate::objective::UcbPlanes) instead of each building a reward table). The
/// trajectories are the same.
pub fn season_unobserved(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Trajectory>, SolveError> {
    trajectories(policies, wind, |flown| lockstep(policies, wind, schedule, tick, None, flown))
}

/// What a season tells of every run's gate of every interval: `(run, k, gate)`.
type Flown<'a> = dyn FnMut(usize, usize, usize) + 'a;

/// Every run's trajectory from the gates that `run` tells its `flown`.
fn trajectories(
    policies: &[Policy],
    wind: &Wind,
    run: impl FnOnce(&mut Flown<'_>) -> Result<(), SolveError>,
) -> Result<Vec<Trajectory>, SolveError> {
    let mut gates: Vec<Vec<usize>> = vec![Vec::with_capacity(wind.intervals()); policies.len()];
    run(&mut |run, _, gate| gates[run].push(gate))?;
    Ok(policies
        .iter()
        .zip(gates)
        .map(|(p, g)| Trajectory::evaluate_capped(&p.params, &p.grid, wind, &p.export_limit, g))
        .collect())
}

/// The loop of [`season`], keeping only each run's last gate: `flown(run,
/// k, gate)` is told every run's gate of every interval `k`, in the order
/// of `k` (interval 0 is the launch gate), so that a caller may keep what
/// it needs of a run (a [`Tally`](super::Tally), say) instead of its whole trajectory.
pub fn season_flown(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    observe: &mut dyn FnMut(&EpochView<'_>),
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    lockstep(policies, wind, schedule, tick, Some(observe), flown)
}

/// [`season_flown`] with no observer, as [`season_unobserved`] solves.
pub fn season_flown_unobserved(
    policies: &[Policy],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    tick: &(dyn Fn() + Sync),
    flown: &mut dyn FnMut(usize, usize, usize),
) -> Result<(), SolveError> {
    lockstep(policies, wind, schedule, tick, None, flown)
}
