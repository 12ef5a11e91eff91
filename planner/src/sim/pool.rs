//! Several lockstep seasons over the same wind side by side on a pool of
//! threads ([`seasons_flown_unobserved`]): each epoch of a season is one
//! task, and a thread with no epoch to take helps decide the groups of one
//! under way. The results do not depend on the threads.

use super::lockstep::{grid_len, lockstep, Lockstep, SigmaSchedule, Workspace};
use super::policy::Policy;
use crate::record::Wind;
use crate::solve::SolveError;
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError, RwLock};
use std::time::Instant;

/// One of several lockstep seasons run side by side by
/// [`seasons_flown_unobserved`]: its runs and what it tells of their gates.
pub struct Unit<'a> {
    /// The runs, in lockstep (as [`season_flown_unobserved`](super::season_flown_unobserved)'s `policies`).
    pub policies: &'a [Policy],
    /// Told every run's gate of every interval, as [`season_flown`](super::season_flown)'s `flown`.
    pub flown: &'a mut (dyn FnMut(usize, usize, usize) + Send),
}

/// Most threads of computation [`seasons_flown_unobserved`] (and a study)
/// takes. A study's three sensors decide on about 1 to 10 forecasts per
/// epoch each (the single sensor about 10, the multiple 5, the remote 1),
/// so that past 16 threads none would find work.
pub const MAX_THREADS: usize = 16;

/// [`season_flown_unobserved`](super::season_flown_unobserved) for several lockstep seasons over the same
/// wind, on `threads` threads of computation (the calling thread among
/// them; at most [`MAX_THREADS`]). With one thread the seasons run one
/// after another, each as [`season_flown_unobserved`](super::season_flown_unobserved) runs it. With more,
/// each epoch of a season is one task for the thread that takes it, and a
/// thread that finds no season's epoch to take helps decide the groups of
/// one under way (the runs that decide on one forecast): a group decides
/// the same alone or beside others, so the results do not depend on the
/// threads, only the caches a group finds filled do. `tick` is called
/// after every epoch of every season. On an error every thread stops and
/// the error of the first season (in the order of `units`) that failed is
/// returned.
pub fn seasons_flown_unobserved(
    units: &mut [Unit<'_>],
    wind: &Wind,
    schedule: SigmaSchedule<'_>,
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<(), SolveError> {
    let threads = threads.clamp(1, MAX_THREADS);
    if threads == 1 {
        for unit in units.iter_mut() {
            lockstep(unit.policies, wind, schedule, tick, None, unit.flown)?;
        }
        return Ok(());
    }
    let mut slots = Vec::new();
    let mut progress = Vec::new();
    for unit in units.iter_mut() {
        let Some(mut step) = Lockstep::new(unit.policies, wind, schedule) else { continue };
        step.launch(unit.flown);
        progress.push(Progress { left: wind.intervals().saturating_sub(1), ..Progress::default() });
        slots.push(Slot {
            step: RwLock::new(step),
            decided: Mutex::new(Vec::new()),
            flown: Mutex::new(&mut *unit.flown),
            gates: grid_len(unit.policies),
        });
    }
    let pool = Pool {
        sched: Mutex::new(Sched { units: progress, failed: None, stop: false, waiting: 0 }),
        wake: Condvar::new(),
        slots,
    };
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads)
            .map(|_| {
                let (token, pool) = (crate::cancel::current(), &pool);
                scope.spawn(move || crate::cancel::within(token, || pool.work(tick)))
            })
            .collect();
        pool.work(tick);
        for h in helpers {
            h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
    });
    match pool.sched.into_inner().unwrap_or_else(PoisonError::into_inner).failed {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

/// A season of [`seasons_flown_unobserved`]: its state between epochs,
/// the decisions of the epoch under way, its `flown`.
struct Slot<'p, 'f> {
    step: RwLock<Lockstep<'p>>,
    decided: Mutex<Vec<(usize, usize)>>,
    flown: Mutex<&'f mut (dyn FnMut(usize, usize, usize) + Send)>,
    gates: usize,
}

/// Where a season of the pool is, as the threads see it (under the
/// pool's lock).
#[derive(Default)]
struct Progress {
    /// A thread runs its epoch under way (or is about to).
    owned: bool,
    done: bool,
    /// The epoch under way: its groups, how many are taken, how many
    /// being decided, and the order they are taken in (the largest first,
    /// so that the last ones taken are short).
    groups: usize,
    claimed: usize,
    running: usize,
    claim: Vec<usize>,
    /// Epochs done and left, and the seconds they took, to estimate the
    /// work left.
    epochs: usize,
    left: usize,
    spent: f64,
}

impl Progress {
    /// Seconds of work left, as the epochs so far took (a season not yet
    /// begun comes first).
    fn work_left(&self) -> f64 {
        if self.epochs == 0 {
            f64::INFINITY
        } else {
            self.left as f64 * self.spent / self.epochs as f64
        }
    }
}

struct Sched {
    units: Vec<Progress>,
    /// The first season (by index) that failed, and its error.
    failed: Option<(usize, SolveError)>,
    stop: bool,
    /// Threads waiting on the pool's condition variable.
    waiting: usize,
}

struct Pool<'p, 'f> {
    sched: Mutex<Sched>,
    /// Signalled whenever an epoch may be taken, a group may be helped
    /// with, an epoch's last group is decided, or the pool stops.
    wake: Condvar,
    slots: Vec<Slot<'p, 'f>>,
}

/// Stops the pool if its thread panics, so that no other waits for it.
struct StopOnPanic<'a, 'p, 'f>(&'a Pool<'p, 'f>);

impl Drop for StopOnPanic<'_, '_, '_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.lock().stop = true;
            self.0.wake.notify_all();
        }
    }
}

/// A thread's workspace and which season's epoch its caches hold.
struct Hand {
    ws: Workspace,
    holds: Option<(usize, usize)>,
    decided: Vec<(usize, usize)>,
}

impl Pool<'_, '_> {
    fn lock(&self) -> MutexGuard<'_, Sched> {
        self.sched.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn wait<'g>(&self, mut guard: MutexGuard<'g, Sched>) -> MutexGuard<'g, Sched> {
        guard.waiting += 1;
        let mut guard = self.wake.wait(guard).unwrap_or_else(PoisonError::into_inner);
        guard.waiting -= 1;
        guard
    }

    /// Wakes the waiting threads, if any (a notification is a system call
    /// even when no thread waits: an epoch makes several).
    fn notify(&self, s: &Sched) {
        if s.waiting > 0 {
            self.wake.notify_all();
        }
    }

    fn fail(&self, unit: usize, e: SolveError) {
        let mut s = self.lock();
        if s.failed.as_ref().is_none_or(|(u, _)| unit < *u) {
            s.failed = Some((unit, e));
        }
        s.stop = true;
        drop(s);
        self.wake.notify_all();
    }

    /// A thread's loop: takes the epoch of the season with the most work
    /// left that no thread runs, else helps with the epoch under way that
    /// has the most groups not yet taken, else waits.
    fn work(&self, tick: &(dyn Fn() + Sync)) {
        let _stop = StopOnPanic(self);
        let gates = self.slots.iter().map(|s| s.gates).max().unwrap_or(0);
        let mut hand = Hand { ws: Workspace::new(gates, 0), holds: None, decided: Vec::new() };
        let mut s = self.lock();
        loop {
            if s.stop || s.units.iter().all(|p| p.done) {
                return;
            }
            let free = (0..s.units.len()).filter(|&u| !s.units[u].owned && !s.units[u].done);
            if let Some(u) =
                free.max_by(|&a, &b| s.units[a].work_left().total_cmp(&s.units[b].work_left()).then(b.cmp(&a)))
            {
                s.units[u].owned = true;
                drop(s);
                self.epoch(u, &mut hand, tick);
                s = self.lock();
                continue;
            }
            let open = (0..s.units.len()).filter(|&u| s.units[u].owned && s.units[u].claimed < s.units[u].groups);
            if let Some(u) = open.max_by_key(|&u| (s.units[u].groups - s.units[u].claimed, std::cmp::Reverse(u))) {
                let p = &mut s.units[u];
                let (g, epoch) = (p.claim[p.claimed], p.epochs);
                p.claimed += 1;
                p.running += 1;
                drop(s);
                self.group(u, epoch, g, &mut hand);
                s = self.lock();
                let p = &mut s.units[u];
                p.running -= 1;
                if p.running == 0 && p.claimed == p.groups {
                    self.notify(&s);
                }
                continue;
            }
            s = self.wait(s);
        }
    }

    /// Decides group `g` of season `u`'s epoch (the `epoch`-th).
    fn group(&self, u: usize, epoch: usize, g: usize, hand: &mut Hand) {
        if hand.holds != Some((u, epoch)) {
            // The caches are one season's, of one epoch (as one thread's
            // season keeps them).
            hand.ws.forget();
            hand.holds = Some((u, epoch));
        }
        let slot = &self.slots[u];
        hand.decided.clear();
        let step = slot.step.read().unwrap_or_else(PoisonError::into_inner);
        let decided = step.decide(g, &mut hand.ws, None, &mut hand.decided);
        drop(step);
        match decided {
            Ok(()) => slot.decided.lock().unwrap_or_else(PoisonError::into_inner).extend_from_slice(&hand.decided),
            Err(e) => self.fail(u, e),
        }
    }

    /// Runs the next epoch of season `u`, which this thread took: begins
    /// it, decides its groups (others may help), ends it.
    fn epoch(&self, u: usize, hand: &mut Hand, tick: &(dyn Fn() + Sync)) {
        let started = Instant::now();
        let slot = &self.slots[u];
        let mut step = slot.step.write().unwrap_or_else(PoisonError::into_inner);
        let more = step.begin();
        let groups = step.groups.len();
        let mut claim: Vec<usize> = (0..groups).collect();
        claim.sort_by_key(|&g| std::cmp::Reverse(step.groups[g].len()));
        drop(step);
        let mut s = self.lock();
        let p = &mut s.units[u];
        if !more {
            (p.done, p.owned) = (true, false);
            self.notify(&s);
            return;
        }
        let epoch = p.epochs;
        (p.groups, p.claimed, p.running, p.claim) = (groups, 0, 0, claim);
        if groups > 1 {
            self.notify(&s);
        }
        loop {
            if s.stop {
                return;
            }
            let p = &mut s.units[u];
            if p.claimed == p.groups {
                break;
            }
            let g = p.claim[p.claimed];
            p.claimed += 1;
            p.running += 1;
            drop(s);
            self.group(u, epoch, g, hand);
            s = self.lock();
            s.units[u].running -= 1;
        }
        while s.units[u].running > 0 && !s.stop {
            s = self.wait(s);
        }
        if s.stop {
            return;
        }
        drop(s);
        let mut step = slot.step.write().unwrap_or_else(PoisonError::into_inner);
        for (i, gate) in slot.decided.lock().unwrap_or_else(PoisonError::into_inner).drain(..) {
            step.next[i] = gate;
        }
        step.end(&mut **slot.flown.lock().unwrap_or_else(PoisonError::into_inner));
        drop(step);
        tick();
        if let Err(e) = crate::cancel::check() {
            self.fail(u, e.into());
            return;
        }
        let mut s = self.lock();
        let p = &mut s.units[u];
        p.owned = false;
        p.epochs += 1;
        p.left = p.left.saturating_sub(1);
        p.spent += started.elapsed().as_secs_f64();
        self.notify(&s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::forecast::ForecastKind;
    use crate::forecast::Sigma;
    use crate::grid::Grid;
    use crate::objective::Objective;
    use crate::sensor::Sensor;
    use crate::sim::{simulate, toy};
    use crate::solve::PlannerKind;

    /// Every sensor's runs (EE, PI, three UCB levels) of `toy`, as a study
    /// has them, with memory or without.
    fn study_like(memory: bool) -> (Params, Grid, Wind, Vec<Vec<Policy>>) {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        let kind = if memory { ForecastKind::Memory } else { ForecastKind::Persistence };
        let objectives = [
            Objective::ExpectedEnergy,
            Objective::ProbabilityOfImprovement,
            Objective::Ucb { alpha: 0.5 },
            Objective::Ucb { alpha: 0.7 },
            Objective::Ucb { alpha: 0.95 },
        ];
        let policies = Sensor::ALL
            .into_iter()
            .map(|sensor| {
                objectives
                    .iter()
                    .map(|&o| {
                        let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, o, PlannerKind::Dp).unwrap();
                        p.with_forecast(kind)
                    })
                    .collect()
            })
            .collect();
        (params, grid, wind, policies)
    }

    /// Every season's `(run, k, gate)`, in the order told.
    type Told = Vec<Vec<(usize, usize, usize)>>;

    /// What `seasons_flown_unobserved` returns and tells on `threads`
    /// threads, and its ticks.
    fn side_by_side(policies: &[Vec<Policy>], wind: &Wind, threads: usize) -> (Result<(), SolveError>, Told, usize) {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let mut told: Told = vec![Vec::new(); policies.len()];
        let mut flown: Vec<_> =
            told.iter_mut().map(|t| move |run: usize, k: usize, gate: usize| t.push((run, k, gate))).collect();
        let mut units: Vec<Unit<'_>> =
            policies.iter().zip(&mut flown).map(|(policies, flown)| Unit { policies, flown }).collect();
        let ticks = AtomicUsize::new(0);
        let tick = || {
            ticks.fetch_add(1, Ordering::Relaxed);
        };
        let done = seasons_flown_unobserved(&mut units, wind, SigmaSchedule::Fixed, threads, &tick);
        drop(units);
        drop(flown);
        (done, told, ticks.into_inner())
    }

    #[test]
    fn seasons_side_by_side_do_not_depend_on_the_threads() {
        for memory in [false, true] {
            let (_, _, wind, policies) = study_like(memory);
            // Alone, one run at a time: what every thread count must give.
            let alone: Vec<Vec<Vec<usize>>> =
                policies.iter().map(|runs| runs.iter().map(|p| simulate(p, &wind).unwrap().gates).collect()).collect();
            for threads in [1, 2, 3, 8, MAX_THREADS, MAX_THREADS + 5] {
                let (done, told, ticks) = side_by_side(&policies, &wind, threads);
                done.unwrap();
                assert_eq!(ticks, policies.len() * (wind.intervals() - 1), "threads {threads}");
                for (unit, told) in told.iter().enumerate() {
                    // Each run's gates are told in the order of the intervals.
                    let mut gates = vec![Vec::new(); policies[unit].len()];
                    for &(run, k, gate) in told {
                        assert_eq!(k, gates[run].len(), "threads {threads} unit {unit} run {run}");
                        gates[run].push(gate);
                    }
                    assert_eq!(gates, alone[unit], "memory {memory} threads {threads} unit {unit}");
                }
            }
        }
    }

    #[test]
    fn seasons_side_by_side_stop_on_cancellation_and_on_a_panic() {
        let (_, _, wind, policies) = study_like(false);
        for threads in [1, 3, 8] {
            let token = crate::cancel::Token::new();
            token.cancel();
            let (done, told, ticks) = crate::cancel::scope(token, || side_by_side(&policies, &wind, threads));
            assert!(matches!(done, Err(SolveError::Cancelled(_))), "threads {threads}: {done:?}");
            // Each season stops after its first epoch at the latest.
            assert!(ticks <= policies.len(), "threads {threads}: {ticks} epochs");
            assert!(told.iter().all(|t| t.len() <= 2 * policies[0].len()), "threads {threads}");
        }
        // A panic in one season's `flown` reaches the caller: no thread is
        // left waiting for the one that panicked.
        for threads in [1, 3, 8] {
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                let mut quiet = |_: usize, _: usize, _: usize| {};
                let mut loud = |_: usize, k: usize, _: usize| assert!(k < 5, "interval {k}");
                let mut units = vec![
                    Unit { policies: &policies[0], flown: &mut quiet },
                    Unit { policies: &policies[1], flown: &mut loud },
                ];
                seasons_flown_unobserved(&mut units, &wind, SigmaSchedule::Fixed, threads, &|| {})
            }));
            let panic = caught.expect_err("the panic reaches the caller");
            let message = panic.downcast_ref::<String>().map(String::as_str).unwrap_or_default();
            assert!(message.contains("interval 5"), "threads {threads}: {message}");
        }
    }
}
