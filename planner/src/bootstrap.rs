//! The paired day-block bootstrap of METHOD.md 11.4.
//!
//! The evaluated intervals are cut into `B = max(1, floor(n / L))` blocks of
//! `L = round(86400 / tau)` intervals from the first evaluated one, the last
//! block also taking the remaining `n - B L` intervals (so it has `L` to
//! `2L - 1` of them, or all `n` when `n < L`): a short trailing block would
//! otherwise weigh as much as a whole day in a resample. An interval needs at
//! least [`MIN_BLOCKS`] blocks; with fewer the evaluation has no bootstrap.
//! A resample draws as many blocks as there are, uniformly with replacement;
//! its value of a per-interval series is the mean over the drawn blocks'
//! intervals, `sum of drawn block sums / sum of drawn block lengths`. Every
//! series resampled by one [`Bootstrap`] uses the same draws (paired), so a
//! difference or ratio of two runs is resampled on the same days. The draws
//! come from ChaCha8 seeded with [`SEED`], so reports are reproducible.
//!
//! Cost: one pass over a series for its block sums, then `R x blocks`
//! additions; the draws are made once.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The documented seed of the resampling generator
/// (`ChaCha8Rng::seed_from_u64(SEED)`).
pub const SEED: u64 = 20_140_701;

/// Default number of resamples `R`.
pub const DEFAULT_RESAMPLES: usize = 2000;

pub use crate::limits::MAX_RESAMPLES;

/// The fewest day blocks that give a 95 % interval (METHOD.md 11.4).
pub const MIN_BLOCKS: usize = 10;

/// Number of blocks of `block` intervals (at least 1) over `intervals`
/// intervals, the last one taking the remainder: `max(1, floor(n / L))`.
pub fn block_count(intervals: usize, block: usize) -> usize {
    (intervals / block.max(1)).max(1)
}

/// Why a bootstrap of `blocks` blocks gives no interval (`None`: it gives one).
pub fn no_interval_reason(blocks: usize) -> Option<String> {
    (blocks < MIN_BLOCKS).then(|| format!("{blocks} day blocks; an interval needs at least {MIN_BLOCKS}"))
}

/// Resampled blocks shared by every series of one evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Bootstrap {
    intervals: usize,
    block: usize,
    resamples: usize,
    seed: u64,
    /// Block index drawn, `draws[r * blocks + b]`.
    draws: Vec<u32>,
    /// Intervals in each resample (sum of the drawn blocks' lengths).
    lengths: Vec<f64>,
}

impl Bootstrap {
    /// `resamples` resamples of `intervals` intervals in blocks of `block`
    /// intervals (at least 1), drawn from `seed`.
    pub fn new(intervals: usize, block: usize, resamples: usize, seed: u64) -> Bootstrap {
        let block = block.max(1);
        let blocks = block_count(intervals, block);
        let len = |b: usize| if b + 1 == blocks { intervals - b * block } else { block };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut draws = Vec::with_capacity(resamples * blocks);
        let mut lengths = Vec::with_capacity(resamples);
        for _ in 0..resamples {
            let mut n = 0usize;
            for _ in 0..blocks {
                let b = rng.gen_range(0..blocks);
                n += len(b);
                draws.push(b as u32);
            }
            lengths.push(n as f64);
        }
        Bootstrap { intervals, block, resamples, seed, draws, lengths }
    }

    /// Day blocks (`round(86400 / tau_s)` intervals) with [`SEED`].
    pub fn days(intervals: usize, tau_s: f64, resamples: usize) -> Bootstrap {
        Bootstrap::new(intervals, day_block(tau_s), resamples, SEED)
    }

    /// Number of resamples `R`.
    pub fn resamples(&self) -> usize {
        self.resamples
    }

    /// Intervals per block.
    pub fn block_intervals(&self) -> usize {
        self.block
    }

    /// The generator's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Number of blocks `B`.
    pub fn blocks(&self) -> usize {
        block_count(self.intervals, self.block)
    }

    /// Intervals the series must have.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// Sum of `series` over each block. `series` must have
    /// [`Bootstrap::intervals`] values.
    pub fn block_sums(&self, series: &[f64]) -> Vec<f64> {
        debug_assert_eq!(series.len(), self.intervals);
        let blocks = self.blocks();
        (0..blocks)
            .map(|b| {
                let end = if b + 1 == blocks { series.len() } else { (b + 1) * self.block };
                series[(b * self.block).min(end)..end].iter().sum()
            })
            .collect()
    }

    /// Each resample's sum of the drawn blocks' `sums`.
    pub fn resampled_sums(&self, sums: &[f64]) -> Vec<f64> {
        let blocks = self.blocks();
        if blocks == 0 {
            return vec![f64::NAN; self.resamples];
        }
        self.draws.chunks(blocks).map(|d| d.iter().map(|&b| sums[b as usize]).sum()).collect()
    }

    /// The block of interval `k` (`k <` [`Bootstrap::intervals`]; the last
    /// block takes the remainder): the
    /// [`Bootstrap::block_sums`] of a series are the sums, in the order of
    /// `k`, of its values over the intervals of each block, so a series can
    /// be summed as it is produced, without being kept.
    #[inline]
    pub fn block_of(&self, k: usize) -> usize {
        (k / self.block).min(self.blocks() - 1)
    }

    /// Each resample's mean of `series` over its intervals.
    pub fn means(&self, series: &[f64]) -> Vec<f64> {
        self.means_of_sums(&self.block_sums(series))
    }

    /// [`Bootstrap::means`] of the series whose block sums are `sums`.
    pub fn means_of_sums(&self, sums: &[f64]) -> Vec<f64> {
        let sums = self.resampled_sums(sums);
        sums.iter().zip(&self.lengths).map(|(s, n)| s / n).collect()
    }

    /// Each resample's `sum num / sum den` (paired series of equal length).
    pub fn ratios(&self, num: &[f64], den: &[f64]) -> Vec<f64> {
        self.ratios_of_sums(&self.block_sums(num), &self.block_sums(den))
    }

    /// [`Bootstrap::ratios`] of the series whose block sums are `num` and `den`.
    pub fn ratios_of_sums(&self, num: &[f64], den: &[f64]) -> Vec<f64> {
        let (a, b) = (self.resampled_sums(num), self.resampled_sums(den));
        a.iter().zip(&b).map(|(x, y)| x / y).collect()
    }
}

/// Intervals per day block: `round(86400 / tau_s)`, at least 1.
pub fn day_block(tau_s: f64) -> usize {
    let b = (86_400.0 / tau_s).round();
    if b.is_finite() && b >= 1.0 {
        b as usize
    } else {
        1
    }
}

/// The 2.5 and 97.5 percentiles of `values` (NaN left out; linear
/// interpolation between order statistics at `p (n - 1)`); `None` when no
/// value is finite.
pub fn interval95(values: &[f64]) -> Option<[f64; 2]> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some([percentile(&v, 0.025), percentile(&v, 0.975)])
}

/// Percentile `p` of ascending `v` (non-empty), linear between order statistics.
fn percentile(v: &[f64], p: f64) -> f64 {
    let pos = p * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    let w = pos - lo as f64;
    if w == 0.0 || v[lo] == v[hi] {
        v[lo]
    } else {
        v[lo] + (v[hi] - v[lo]) * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_and_lengths() {
        // 10 intervals in blocks of 4: two blocks, the last taking the remainder
        let b = Bootstrap::new(10, 4, 50, SEED);
        assert_eq!(b.blocks(), 2);
        assert_eq!(b.block_sums(&[1.0; 10]), vec![4.0, 6.0]);
        assert!(b.lengths.iter().all(|&n| [8.0, 10.0, 12.0].contains(&n)));
        // fewer intervals than a block: one block of all of them
        let short = Bootstrap::new(3, 4, 5, SEED);
        assert_eq!((short.blocks(), short.block_sums(&[1.0, 2.0, 3.0])), (1, vec![6.0]));
        assert!(short.lengths.iter().all(|&n| n == 3.0));
        // exact days: every block a day
        assert_eq!(Bootstrap::new(96, 48, 1, SEED).block_sums(&[1.0; 96]), vec![48.0, 48.0]);
        assert_eq!(no_interval_reason(9).as_deref(), Some("9 day blocks; an interval needs at least 10"));
        assert_eq!(no_interval_reason(10), None);
        // a series summed as it is produced, block by block, is its block sums
        for short in [false, true] {
            let b = if short { Bootstrap::new(3, 4, 5, SEED) } else { Bootstrap::new(10, 4, 50, SEED) };
            let series: Vec<f64> = (0..b.intervals()).map(|k| (k * k) as f64 * 0.1).collect();
            let mut streamed = vec![-0.0; b.blocks()];
            for (k, x) in series.iter().enumerate() {
                streamed[b.block_of(k)] += x;
            }
            assert_eq!(streamed, b.block_sums(&series));
            assert_eq!(b.means_of_sums(&streamed), b.means(&series));
        }
        assert_eq!(b, Bootstrap::new(10, 4, 50, SEED));
        assert_eq!(day_block(1800.0), 48);
        assert_eq!(day_block(f64::NAN), 1);
        assert_eq!(interval95(&[f64::NAN]), None);
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(interval95(&v), Some([2.5, 97.5]));
    }
}
