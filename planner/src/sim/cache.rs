//! What a controller keeps from epoch to epoch so as to plan faster with
//! the same decisions ([`PlanCache`]).

use crate::forecast::{SampleCache, Source};
use crate::objective::MeanCache;
use std::cell::RefCell;

/// How many forecast samples a single run's season keeps for reuse across
/// epochs (8 MiB, beyond one epoch's own).
pub const SAMPLE_CACHE_MAX: usize = 1 << 20;

/// What a controller keeps from epoch to epoch so as to plan faster with
/// the same decisions: the forecast samples already drawn and their cells'
/// expected-energy sums, by `(mu, sigma)` (winds recorded to 0.01 m/s
/// recur, and so do a cell's mean and deviation), up to a bound on the
/// samples kept. One cache serves one forecaster and one set of parameters.
#[derive(Debug, Clone, Default)]
pub struct PlanCache {
    pub(super) samples: SampleCache,
    pub(super) means: RefCell<MeanCache>,
    /// The last epoch's forecast sources, kept for their capacity: a
    /// stateful model's sources are written into it, so that an epoch
    /// allocates none (METHOD.md 13.2's filter, in the FMU's loop).
    pub(super) sources: Vec<Source>,
    max: usize,
}

impl PlanCache {
    /// Keeps up to `max_samples` samples (plus one epoch's own) from
    /// epoch to epoch; 0 keeps none.
    pub fn new(max_samples: usize) -> PlanCache {
        PlanCache { max: max_samples, ..PlanCache::default() }
    }

    /// Forgets everything once more than the bound is kept (called at
    /// each epoch's start).
    pub fn bound(&mut self) {
        if self.samples.len() > self.max {
            self.samples.clear();
            self.means.get_mut().clear();
        }
    }

    /// Samples kept.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample is kept.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forecast::Sigma;
    use crate::objective::Objective;
    use crate::sensor::Sensor;
    use crate::sim::{mask, toy, Policy};
    use crate::solve::PlannerKind;

    #[test]
    fn a_cached_epoch_is_the_epoch_and_the_cache_is_bounded() {
        let (params, grid, wind) = toy();
        let sigma = Sigma::estimate(&wind);
        for (sensor, objective) in [
            (Sensor::Remote, Objective::ExpectedEnergy),
            (Sensor::Multiple, Objective::ExpectedEnergy),
            (Sensor::Single, Objective::Ucb { alpha: 0.7 }),
        ] {
            let p = Policy::new(params.clone(), grid.clone(), sigma, sensor, objective, PlannerKind::Dp).unwrap();
            // A bound of two epochs' samples: the cache is cleared on the
            // way; and one never reached, so that the second pass over the
            // wind (the same gates flown) finds every cell again.
            let cells = params.horizon * grid.len() * params.samples;
            let (mut small, mut big) = (PlanCache::new(2 * cells), PlanCache::new(usize::MAX));
            let (mut a_t, mut readings, mut most) = (grid.start(), vec![f64::NAN; grid.len()], 0);
            let mut after_first_pass = 0;
            for (pass, k) in (1..wind.intervals()).map(|k| (0, k)).chain((1..wind.intervals()).map(|k| (1, k))) {
                if pass == 1 && after_first_pass == 0 {
                    (a_t, after_first_pass) = (grid.start(), big.len());
                }
                mask(sensor, a_t, wind.row(k - 1), &mut readings);
                let want = p.epoch(a_t, &readings).unwrap();
                for cache in [&mut small, &mut big] {
                    let got = p.epoch_cached(a_t, &readings, cache).unwrap();
                    assert_eq!(
                        (&got.forecast, &got.rewards, &got.solution),
                        (&want.forecast, &want.rewards, &want.solution)
                    );
                }
                most = most.max(small.len());
                a_t = want.solution.first();
            }
            assert!(most <= 3 * cells && most > cells, "{sensor} {most}");
            // Nothing new was drawn in the second pass: all of it came from the cache.
            assert_eq!(big.len(), after_first_pass, "{sensor}");
        }
    }
}
