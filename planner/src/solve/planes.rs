//! The horizon problems of many UCB ranks on one forecast (the runs of an
//! alpha sweep that decide on it), solved by the exact DP from the shared
//! [`UcbPlanes`] of their rewards instead of a reward table each.

use super::dp::{self, LaneScratch};
use super::Plan;
use crate::grid::Grid;
use crate::objective::{Evaluator, UcbPlanes};
use std::cell::RefCell;

/// The [`UcbPlanes`] of several ranks and the plans solved from them.
/// Reused from epoch to epoch, so that no epoch allocates.
#[derive(Debug, Clone, Default)]
pub struct UcbPlans {
    planes: UcbPlanes,
    /// The first move of each rank's plan from the planes' one start, once asked for.
    first: RefCell<(bool, Vec<usize>, LaneScratch)>,
}

impl UcbPlans {
    /// Fills the planes with `ev`'s UCB rewards of `ranks` for horizon
    /// problems starting at any gate of `starts` ([`Evaluator::ucb_planes`]),
    /// forgetting the plans of the last fill.
    pub fn fill(&mut self, ev: &Evaluator<'_>, ranks: &[usize], starts: &[usize]) {
        ev.ucb_planes(ranks, starts, &mut self.planes);
        self.first.get_mut().0 = false;
    }

    /// The planes of the last fill.
    pub fn planes(&self) -> &UcbPlanes {
        &self.planes
    }

    /// The exact DP's plan ([`dp::solve`]) of the horizon problem from gate
    /// `start` (one of the starting gates the planes were filled for) with
    /// the UCB rewards of `rank`.
    pub fn plan(&self, grid: &Grid, leads: usize, rank: usize, start: usize) -> Plan {
        let planes = &self.planes;
        let k = planes.ranks().binary_search(&rank).expect("a rank of the planes");
        let (values, lanes, classes) = (planes.values(), planes.ranks().len(), planes.classes());
        dp::solve_by_class(grid, leads, start, |s, class| values[((s - 1) * classes + class) * lanes + k])
    }

    /// The first gate of [`UcbPlans::plan`]'s path. When the planes were
    /// filled for one starting gate, the first call solves every rank's
    /// problem at once ([`dp::first_moves_by_class`]) and the others read
    /// theirs.
    pub fn first_move(&self, grid: &Grid, leads: usize, rank: usize, start: usize) -> usize {
        let planes = &self.planes;
        if planes.start() != Some(start) || planes.ranks().len() == 1 {
            return self.plan(grid, leads, rank, start).path[0];
        }
        let k = planes.ranks().binary_search(&rank).expect("a rank of the planes");
        let mut first = self.first.borrow_mut();
        let (solved, moves, scratch) = &mut *first;
        if !*solved {
            moves.resize(planes.ranks().len(), 0);
            let (classes, lanes) = (planes.classes(), planes.ranks().len());
            dp::first_moves_by_class(grid, leads, start, classes, lanes, planes.values(), scratch, moves);
            *solved = true;
        }
        moves[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;
    use crate::forecast::{Persistence, Sigma};
    use crate::objective::{ucb_rank, Objective};
    use crate::sensor::Sensor;

    #[test]
    fn planes_plan_as_the_reward_tables_do_for_few_and_many_ranks() {
        let params = Params { samples: 40, ..Params::default() };
        let heights: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
        let grid = Grid::new(&heights, &params).unwrap();
        // Light to strong wind, so that every run of the power curve occurs.
        let readings: Vec<f64> = (0..18).map(|i| 0.5 + 0.95 * i as f64).collect();
        let sigma = Sigma { hh: 0.4, ht: 0.05, tt: 2.5 };
        let forecasts =
            [Sensor::Multiple, Sensor::Single].map(|s| Persistence::new(&params, sigma, s).forecast(9, &readings));
        let few = [0.3, 0.7, 0.7];
        let many: Vec<f64> = (1..=40).map(|k| k as f64 / 40.0).collect();
        for (f, alphas) in forecasts.iter().flat_map(|f| [(f, &few[..]), (f, &many[..])]) {
            let ev = Evaluator::new(&params, &grid, f);
            let ranks: Vec<usize> = alphas.iter().map(|&a| ucb_rank(a, 40)).collect();
            let starts = [0, 9, 17];
            let mut planes = UcbPlans::default();
            planes.fill(&ev, &ranks, &starts);
            for &alpha in alphas {
                for &start in &starts {
                    let table = ev.rewards(&Objective::Ucb { alpha }, 0.0, start);
                    let want = dp::solve(&grid, &table, start);
                    assert_eq!(planes.plan(&grid, 3, ucb_rank(alpha, 40), start), want, "alpha {alpha} start {start}");
                    assert_eq!(planes.first_move(&grid, 3, ucb_rank(alpha, 40), start), want.path[0]);
                }
            }
            // Planes of one start solve all their ranks at once; a fill
            // for another start forgets the first moves of the last.
            let mut one = UcbPlans::default();
            for &start in &starts {
                one.fill(&ev, &ranks, &[start]);
                for &alpha in alphas {
                    let want = dp::solve(&grid, &ev.rewards(&Objective::Ucb { alpha }, 0.0, start), start);
                    assert_eq!(one.first_move(&grid, 3, ucb_rank(alpha, 40), start), want.path[0], "alpha {alpha}");
                }
            }
        }
    }
}
