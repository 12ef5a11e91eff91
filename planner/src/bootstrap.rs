//! The paired day-block bootstrap of METHOD.md 11.4.
//!
//! The evaluated intervals are cut into blocks of `round(86400 / tau)`
//! intervals from the first evaluated one (the last block may be shorter).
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

/// Largest accepted number of resamples (the draws are kept in memory).
pub const MAX_RESAMPLES: usize = 1_000_000;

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
        let blocks = intervals.div_ceil(block);
        let len = |b: usize| (intervals - b * block).min(block);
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

    /// Number of blocks.
    pub fn blocks(&self) -> usize {
        self.intervals.div_ceil(self.block)
    }

    /// Intervals the series must have.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// Sum of `series` over each block. `series` must have
    /// [`Bootstrap::intervals`] values.
    pub fn block_sums(&self, series: &[f64]) -> Vec<f64> {
        debug_assert_eq!(series.len(), self.intervals);
        series.chunks(self.block).map(|c| c.iter().sum()).collect()
    }

    /// Each resample's sum of the drawn blocks' `sums`.
    pub fn resampled_sums(&self, sums: &[f64]) -> Vec<f64> {
        let blocks = self.blocks();
        if blocks == 0 {
            return vec![f64::NAN; self.resamples];
        }
        self.draws.chunks(blocks).map(|d| d.iter().map(|&b| sums[b as usize]).sum()).collect()
    }

    /// The block of interval `k` (`k <` [`Bootstrap::intervals`]): the
    /// [`Bootstrap::block_sums`] of a series are the sums, in the order of
    /// `k`, of its values over the intervals of each block, so a series can
    /// be summed as it is produced, without being kept.
    #[inline]
    pub fn block_of(&self, k: usize) -> usize {
        k / self.block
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
        let b = Bootstrap::new(10, 4, 50, SEED);
        assert_eq!(b.blocks(), 3);
        assert_eq!(b.block_sums(&[1.0; 10]), vec![4.0, 4.0, 2.0]);
        let series: Vec<f64> = (0..10).map(|k| (k * k) as f64 * 0.1).collect();
        let mut streamed = vec![-0.0; b.blocks()];
        for (k, x) in series.iter().enumerate() {
            streamed[b.block_of(k)] += x;
        }
        assert_eq!(streamed, b.block_sums(&series));
        assert_eq!(b.means_of_sums(&streamed), b.means(&series));
        assert!(b.lengths.iter().all(|&n| (6.0..=12.0).contains(&n)));
        assert_eq!(b, Bootstrap::new(10, 4, 50, SEED));
        assert_eq!(day_block(1800.0), 48);
        assert_eq!(day_block(f64::NAN), 1);
        assert_eq!(interval95(&[f64::NAN]), None);
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(interval95(&v), Some([2.5, 97.5]));
    }
}
