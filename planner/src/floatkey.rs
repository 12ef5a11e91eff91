//! Hash maps keyed by the bits of floats, for the per-epoch caches of the
//! season simulator (forecast samples by `(mu, sigma)`, sorted powers by
//! `(mu, sigma, |u|)`): the keys are a few `u64`s, so a multiply-rotate
//! hash (FxHash's) is enough and much cheaper than the default SipHash.
//! Nothing iterates these maps, so their order never reaches a result.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A hash map keyed by float bits (`f64::to_bits`) with [`BitsHasher`].
pub(crate) type BitsMap<K, V> = HashMap<K, V, BuildHasherDefault<BitsHasher>>;

/// FxHash's multiply-rotate step over whole `u64` words.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BitsHasher(u64);

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl Hasher for BitsHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    #[inline]
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(SEED);
    }

    #[inline]
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }

    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distinct_float_keys_stay_distinct() {
        let mut m: BitsMap<(u64, u64), usize> = BitsMap::default();
        for (i, x) in [0.0f64, -0.0, 1.0, 1.0 + f64::EPSILON, f64::MIN_POSITIVE].iter().enumerate() {
            m.insert((x.to_bits(), 2.0f64.to_bits()), i);
        }
        assert_eq!(m.len(), 5);
        assert_eq!(m[&((-0.0f64).to_bits(), 2.0f64.to_bits())], 1);
    }
}
