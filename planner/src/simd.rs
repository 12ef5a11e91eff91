//! The hot kernels compiled for the vector extensions of the CPU at hand,
//! chosen at run time: the release build targets baseline x86-64 (SSE2,
//! two lanes of `f64`), while most machines it runs on have AVX2 (four) or
//! AVX-512 (eight). A kernel is a [`Kernel`] whose [`Kernel::run`] is
//! `#[inline(always)]`: [`dispatch`] runs it inside a function compiled for
//! the widest extension detected, so the compiler vectorizes its loops that
//! wide.
//!
//! Every version computes the same bits: each is the same IEEE operations in
//! the same order, only more lanes at a time. Rust never contracts a
//! multiply and an add into a fused multiply-add (the `fma` feature that
//! AVX-512 brings only makes the instruction available), and the library
//! functions a kernel calls (`ln`, `exp`, `erfc`) are the same functions in
//! every version. The tests of each kernel compare every [`Level`] this CPU
//! supports bit for bit.
//!
//! This module holds every `unsafe` call of the kernels' compiled versions.

/// A computation to run compiled for the CPU's widest vector extension.
/// `run` must be `#[inline(always)]` (so that it is compiled inside each
/// version rather than called from it) and must not use intrinsics of any
/// extension.
pub(crate) trait Kernel {
    /// What the computation returns.
    type Output;
    /// The computation.
    fn run(self) -> Self::Output;
}

/// The vector extensions a kernel can be compiled for, narrowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Level {
    /// The build's own target (SSE2 on x86-64; any other architecture).
    Portable = 0,
    /// AVX2 (x86-64).
    Avx2 = 1,
    /// AVX-512 F, VL, DQ and BW (x86-64).
    Avx512 = 2,
}

impl Level {
    /// The widest extension this CPU supports (detected once).
    pub(crate) fn detected() -> Level {
        use std::sync::atomic::{AtomicU8, Ordering};
        // 0: not detected yet, else the level's value + 1.
        static KNOWN: AtomicU8 = AtomicU8::new(0);
        match KNOWN.load(Ordering::Relaxed) {
            1 => return Level::Portable,
            2 => return Level::Avx2,
            3 => return Level::Avx512,
            _ => {}
        }
        let level = Level::detect();
        KNOWN.store(level as u8 + 1, Ordering::Relaxed);
        level
    }

    fn detect() -> Level {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512bw")
            {
                return Level::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Level::Avx2;
            }
        }
        Level::Portable
    }

    /// Every level this CPU supports, narrowest first (for tests that
    /// compare them).
    #[cfg(test)]
    pub(crate) fn supported() -> Vec<Level> {
        let top = Level::detected();
        [Level::Portable, Level::Avx2, Level::Avx512].into_iter().filter(|&l| l as u8 <= top as u8).collect()
    }
}

/// Runs `kernel` compiled for the CPU's widest vector extension.
#[inline]
pub(crate) fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    dispatch_at(Level::detected(), kernel)
}

/// Runs `kernel` compiled for `level`, which the CPU must support (a level
/// it does not is run portable).
#[inline]
pub(crate) fn dispatch_at<K: Kernel>(level: Level, kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        // A level above the detected one would run instructions the CPU
        // lacks: never take it.
        let level = if level as u8 <= Level::detected() as u8 { level } else { Level::Portable };
        match level {
            // SAFETY: the CPU supports AVX-512 F, VL, DQ and BW (and so
            // AVX2), checked just above by `Level::detected`.
            Level::Avx512 => return unsafe { run_avx512(kernel) },
            // SAFETY: the CPU supports AVX2, checked just above by
            // `Level::detected`.
            Level::Avx2 => return unsafe { run_avx2(kernel) },
            Level::Portable => {}
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = level;
    kernel.run()
}

/// `kernel` compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw")]
fn run_avx512<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}

/// `kernel` compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Sum<'a>(&'a [f64]);
    impl Kernel for Sum<'_> {
        type Output = f64;
        #[inline(always)]
        fn run(self) -> f64 {
            // In order: a reduction the compiler may not reassociate.
            self.0.iter().fold(0.0, |a, &x| a + x * 1.5)
        }
    }

    #[test]
    fn every_level_runs_the_same_computation() {
        let v: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.37).sin() * 1e3).collect();
        let want = Sum(&v).run();
        for level in Level::supported() {
            assert_eq!(dispatch_at(level, Sum(&v)).to_bits(), want.to_bits(), "{level:?}");
        }
        assert_eq!(dispatch(Sum(&v)).to_bits(), want.to_bits());
        assert_eq!(Level::supported().first(), Some(&Level::Portable));
    }
}
