//! `erfc` over many values at once, each value getting exactly the bits of
//! the scalar function it replaces (`libm::erfc`), for the kernels of
//! [`crate::simd`]: the function is plain IEEE arithmetic on
//! blocks of [`LANES`] values with selects instead of branches, so that the
//! compiler vectorizes them at every [`crate::simd::Level`] and every level
//! computes the same bits. A lane the block's arithmetic cannot vouch for is
//! recomputed by the scalar function itself.
//!
//! # `erfc`: libm's own algorithm, lane-wise
//!
//! [`erfc_in_place`] repeats libm 0.2.16's `erfc` (FreeBSD's `s_erf.c`) on
//! the branch `1.25 <= |x| < 28` (high word of `|x|` in
//! `[0x3ff40000, 0x403c0000)`), which is the one the quantile kernel takes:
//! the same operations in the same order, `erfc2`'s two rational functions
//! chosen per lane by selecting coefficients (the shorter one padded with a
//! zero leading coefficient, which adds `s * 0 = +0` to the next one and so
//! changes no bit), `with_set_low_word(|x|, 0)` as a mask of the bits, and
//! `exp` (`e_exp.c`) with its three argument reductions selected per lane
//! (its `k = 0` reduction is the general one with `k = 0`: `x - 0 * ln2hi`
//! and `0 * ln2lo` are exact, and `scalbn(y, 0)` is `y`). `scalbn(y, k)` for
//! `-1022 <= k <= 1023` is one multiplication by `2^k`, as in libm. Lanes on
//! any other path (`|x| < 1.25`, `|x| >= 28`, NaN, infinities, an `exp`
//! argument with `|t| >= 708.39` or `|t| <= 2^-28`) are recomputed by
//! `libm::erfc`.

/// The values a block holds: one AVX-512 register of `f64`, two of AVX2.
const LANES: usize = 8;

/// A value on the common path, to pad the last block with.
const PAD: f64 = 2.0;

/// The values whose flagged lanes are recomputed together: one bit each in
/// a `u64`.
const GROUP: usize = 64;

/// `libm::erfc` of `xs`: each group of [`GROUP`] values in blocks of
/// [`LANES`] (the last one padded), then the group's flagged lanes one by
/// one. Recomputing after the group, rather than inside each block, keeps
/// the blocks' registers and branches free of the scalar calls.
#[inline(always)]
fn in_place(xs: &mut [f64]) {
    for group in xs.chunks_mut(GROUP) {
        let len = group.len();
        let mut input = [PAD; GROUP];
        input[..len].copy_from_slice(group);
        let mut out = [0.0; GROUP];
        let mut flagged = 0u64;
        for k in 0..len.div_ceil(LANES) {
            let lanes = k * LANES..(k + 1) * LANES;
            let x: &[f64; LANES] = input[lanes.clone()].try_into().expect("a block is LANES values");
            let y: &mut [f64; LANES] = (&mut out[lanes]).try_into().expect("a block is LANES values");
            flagged |= (block(x, y) as u64) << (k * LANES);
        }
        if len < GROUP {
            // The padding is never recomputed.
            flagged &= (1u64 << len) - 1;
        }
        group.copy_from_slice(&out[..len]);
        while flagged != 0 {
            let i = flagged.trailing_zeros() as usize;
            group[i] = libm::erfc(input[i]);
            flagged &= flagged - 1;
        }
    }
}

/// [`erfc_lane`] on every value of the block (the loop the compiler
/// vectorizes); returns the flagged lanes as bits.
#[inline(always)]
fn block(x: &[f64; LANES], y: &mut [f64; LANES]) -> u8 {
    let mut flagged = 0u8;
    for i in 0..LANES {
        let (v, f) = erfc_lane(x[i]);
        y[i] = v;
        flagged |= (f as u8) << i;
    }
    flagged
}

/// Replaces each `x` by `libm::erfc(x)`, bit for bit.
#[inline(always)]
pub(crate) fn erfc_in_place(xs: &mut [f64]) {
    in_place(xs);
}

// libm 0.2.16's constants of `erfc` (erf.rs) and `exp` (exp.rs), written as
// libm writes them, so that they parse to its bits.
#[allow(clippy::excessive_precision, clippy::approx_constant)]
mod libm_consts {
    pub(super) const RA: [f64; 8] = [
        -9.86494403484714822705e-03,
        -6.93858572707181764372e-01,
        -1.05586262253232909814e+01,
        -6.23753324503260060396e+01,
        -1.62396669462573470355e+02,
        -1.84605092906711035994e+02,
        -8.12874355063065934246e+01,
        -9.81432934416914548592e+00,
    ];
    pub(super) const SA: [f64; 8] = [
        1.96512716674392571292e+01,
        1.37657754143519042600e+02,
        4.34565877475229228821e+02,
        6.45387271733267880336e+02,
        4.29008140027567833386e+02,
        1.08635005541779435134e+02,
        6.57024977031928170135e+00,
        -6.04244152148580987438e-02,
    ];
    /// `RB0..RB6` and a zero in place of the missing `RB7`.
    pub(super) const RB: [f64; 8] = [
        -9.86494292470009928597e-03,
        -7.99283237680523006574e-01,
        -1.77579549177547519889e+01,
        -1.60636384855821916062e+02,
        -6.37566443368389627722e+02,
        -1.02509513161107724954e+03,
        -4.83519191608651397019e+02,
        0.0,
    ];
    /// `SB1..SB7` and a zero in place of the missing `SB8`.
    pub(super) const SB: [f64; 8] = [
        3.03380607434824582924e+01,
        3.25792512996573918826e+02,
        1.53672958608443695994e+03,
        3.19985821950859553908e+03,
        2.55305040643316442583e+03,
        4.74528541206955367215e+02,
        -2.24409524465858183362e+01,
        0.0,
    ];
    pub(super) const LN2HI: f64 = 6.93147180369123816490e-01;
    pub(super) const LN2LO: f64 = 1.90821492927058770002e-10;
    pub(super) const INVLN2: f64 = 1.44269504088896338700e+00;
    pub(super) const P1: f64 = 1.66666666666666019037e-01;
    pub(super) const P2: f64 = -2.77777777770155933842e-03;
    pub(super) const P3: f64 = 6.61375632143793436117e-05;
    pub(super) const P4: f64 = -1.65339022054652515390e-06;
    pub(super) const P5: f64 = 4.13813679705723846039e-08;
}

use libm_consts::*;

const SIGN: u64 = 1 << 63;

/// libm's `erfc(x)` on its branch `1.25 <= |x| < 28`, and whether the lane
/// is on another path (then the value is to be discarded).
#[inline(always)]
fn erfc_lane(x: f64) -> (f64, bool) {
    let bits = x.to_bits();
    let ix = (bits >> 32) as u32 & 0x7fff_ffff;
    let common = (0x3ff4_0000..0x403c_0000).contains(&ix);
    // erfc2
    let x = f64::from_bits(bits & !SIGN);
    let s = 1.0 / (x * x);
    // |x| < 1/0.35: the first pair of rational functions.
    let near = ix < 0x4006_db6d;
    let (ra, sa) = if near { (&RA, &SA) } else { (&RB, &SB) };
    let r = ra[0] + s * (ra[1] + s * (ra[2] + s * (ra[3] + s * (ra[4] + s * (ra[5] + s * (ra[6] + s * ra[7]))))));
    let big_s = 1.0
        + s * (sa[0] + s * (sa[1] + s * (sa[2] + s * (sa[3] + s * (sa[4] + s * (sa[5] + s * (sa[6] + s * sa[7])))))));
    let z = f64::from_bits(bits & !SIGN & 0xffff_ffff_0000_0000);
    let (e1, rare1) = exp_lane(-z * z - 0.5625);
    let (e2, rare2) = exp_lane((z - x) * (z + x) + r / big_s);
    let y = e1 * e2 / x;
    let y = if bits & SIGN != 0 { 2.0 - y } else { y };
    (y, !common || rare1 || rare2)
}

/// libm's `exp(x)` for `2^-28 < |x| < 708.39` (high word of `|x|` in
/// `(0x3e300000, 0x4086232b)`), and whether `x` is outside that range.
#[inline(always)]
fn exp_lane(x: f64) -> (f64, bool) {
    let bits = x.to_bits();
    let neg = bits & SIGN != 0;
    let hx = (bits >> 32) as u32 & 0x7fff_ffff;
    let rare = hx >= 0x4086_232b || hx <= 0x3e30_0000;
    let k = if hx >= 0x3ff0_a2b2 {
        // |x| >= 1.5 ln 2
        (INVLN2 * x + if neg { -0.5 } else { 0.5 }) as i32
    } else if hx > 0x3fd6_2e42 {
        // |x| > 0.5 ln 2
        if neg {
            -1
        } else {
            1
        }
    } else {
        0
    };
    let kf = k as f64;
    let hi = x - kf * LN2HI;
    let lo = kf * LN2LO;
    let x = hi - lo;
    let xx = x * x;
    let c = x - xx * (P1 + xx * (P2 + xx * (P3 + xx * (P4 + xx * P5))));
    let y = 1.0 + (x * c / (2.0 - c) - lo + hi);
    // scalbn(y, k): one multiplication by 2^k for -1022 <= k <= 1023.
    let kc = k.clamp(-1022, 1023);
    let scale = f64::from_bits(((0x3ff + kc) as u64) << 52);
    (y * scale, rare || kc != k)
}

/// [`erfc_in_place`] as a [`crate::simd::Kernel`].
pub(crate) struct Erfc<'a>(pub(crate) &'a mut [f64]);

impl crate::simd::Kernel for Erfc<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        erfc_in_place(self.0);
    }
}

/// The functions of this module at the CPU's widest vector extension, for
/// the benchmarks only.
#[doc(hidden)]
pub mod bench_support {
    /// Replaces each `x` by `libm::erfc(x)`, bit for bit.
    pub fn erfc_in_place(xs: &mut [f64]) {
        crate::simd::dispatch(super::Erfc(xs));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::{dispatch_at, Level};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn erfc_at(level: Level, xs: &mut [f64]) {
        dispatch_at(level, Erfc(xs));
    }

    /// Asserts that `at` gives `scalar`'s bits for every value of `xs` at
    /// every level this CPU supports, and on every slice length 0..40 (the
    /// padded last block); returns how many values were compared per level.
    fn assert_same_bits(xs: &[f64], scalar: fn(f64) -> f64, at: fn(Level, &mut [f64])) -> usize {
        let want: Vec<u64> = xs.iter().map(|&x| scalar(x).to_bits()).collect();
        let levels = Level::supported();
        for &level in &levels {
            let mut got = xs.to_vec();
            at(level, &mut got);
            if let Some(i) = (0..xs.len()).find(|&i| got[i].to_bits() != want[i]) {
                panic!(
                    "{level:?}: x = {:e} ({:#018x}) gives {:e}, the scalar function {:e}",
                    xs[i],
                    xs[i].to_bits(),
                    got[i],
                    f64::from_bits(want[i])
                );
            }
        }
        for len in 0..40.min(xs.len()) {
            for start in [0, xs.len() / 3, xs.len() - len] {
                let part = &xs[start..start + len];
                for &level in &levels {
                    let mut got = part.to_vec();
                    at(level, &mut got);
                    assert_eq!(
                        got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                        want[start..start + len],
                        "{level:?} length {len} from {start}"
                    );
                }
            }
        }
        xs.len()
    }

    /// `x` and its `n` neighbours on each side, by their bits.
    fn around(x: f64, n: usize, out: &mut Vec<f64>) {
        let (mut up, mut down) = (x, x);
        out.push(x);
        for _ in 0..n {
            up = up.next_up();
            down = down.next_down();
            out.extend([up, down]);
        }
    }

    fn specials() -> Vec<f64> {
        let mut xs = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            f64::MIN,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_dead_beef),
            f64::from_bits(0xfff8_0000_0000_0001),
            1.0,
            -1.0,
            0.5,
            2.0,
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        // Subnormals of both signs.
        xs.extend((0..1000).map(|_| f64::from_bits(rng.gen_range(1..1u64 << 52) | (rng.gen::<u64>() & SIGN))));
        xs
    }

    fn erfc_inputs() -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(0x00e4_fc00);
        let mut xs = specials();
        // Each branch of libm's erfc, erfc2's two rational functions, and
        // where exp's argument -z^2 - 0.5625 passes -708.39 (|x| ~ 26.6) and
        // -745.13 (|x| ~ 27.3), the results going subnormal and then 0.
        let ranges = [
            (0.0, 1.0 / (1u64 << 56) as f64),
            (1.0 / (1u64 << 56) as f64, 0.25),
            (0.25, 0.84375),
            (0.84375, 1.25),
            (1.25, 1.0 / 0.35),
            (1.0 / 0.35, 6.0),
            (6.0, 26.0),
            (26.0, 28.0),
            (28.0, 40.0),
        ];
        for (lo, hi) in ranges {
            for _ in 0..300_000 {
                let a: f64 = rng.gen_range(lo..hi);
                xs.extend([a, -a]);
            }
        }
        // What the quantile kernel sees.
        for _ in 0..300_000 {
            let a: f64 = rng.gen_range(1.5..10.0);
            xs.extend([a, -a]);
        }
        // Any bits: every exponent, NaN payloads, infinities.
        xs.extend((0..300_000).map(|_| f64::from_bits(rng.gen())));
        // The high-word thresholds of erfc (0x3e300000 and 0x40180000 are
        // erf's, kept as ordinary points here) and their neighbours.
        for hw in [
            0x3c70_0000u64,
            0x3e30_0000,
            0x3fd0_0000,
            0x3feb_0000,
            0x3ff4_0000,
            0x4006_db6d,
            0x4018_0000,
            0x403c_0000,
            0x7ff0_0000,
        ] {
            for t in
                [f64::from_bits(hw << 32), f64::from_bits((hw << 32) - 1), f64::from_bits((hw << 32) | 0xffff_ffff)]
            {
                around(t, 8, &mut xs);
                around(-t, 8, &mut xs);
            }
        }
        // exp's thresholds on its first argument, -z^2 - 0.5625 with z = x
        // with its low word cleared: the |x| where that crosses them, densely.
        for t in [708.396_418_532_264_1_f64, 745.133_219_101_941_1, 709.0, 744.0] {
            let x0 = (t - 0.5625).sqrt();
            for _ in 0..20_000 {
                let a = x0 + rng.gen_range(-1e-5..1e-5);
                xs.extend([a, -a]);
            }
            around(x0, 100, &mut xs);
        }
        xs
    }

    #[test]
    fn erfc_is_libm_bit_for_bit_at_every_level() {
        let xs = erfc_inputs();
        let n = assert_same_bits(&xs, libm::erfc, erfc_at);
        assert!(n > 6_000_000, "{n}");
        // The lanes of the exp-threshold scan really reach the results
        // libm computes there: subnormal and zero.
        assert!(xs.iter().any(|&x| libm::erfc(x) != 0.0 && libm::erfc(x) < f64::MIN_POSITIVE));
        assert!(xs.iter().any(|&x| x < 28.0 && libm::erfc(x) == 0.0));
    }

    #[test]
    fn erfc_takes_the_vector_path_on_the_kernels_arguments() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let xs: Vec<f64> =
            (0..1_000_000).map(|_| rng.gen_range(1.25..26.5) * if rng.gen() { 1.0 } else { -1.0 }).collect();
        let flagged = xs.iter().filter(|&&x| erfc_lane(x).1).count();
        // None falls back: exp's first argument -z^2 - 0.5625 stays above
        // -708.39 for |x| < 26.6, and its second, (z - x)(z + x) + R/S, in
        // its k = 0 reduction and far from 2^-28 (R/S lies in [-0.215,
        // -0.0105] on this branch, |(z - x)(z + x)| < 2^-10).
        assert_eq!(flagged, 0, "{flagged} of {} fell back", xs.len());
        assert!(erfc_lane(1.0).1 && erfc_lane(28.0).1 && erfc_lane(f64::NAN).1 && !erfc_lane(-3.0).1);
    }
}
