//! `erfc` and `ln` over many values at once, each value getting exactly the
//! bits of the scalar function it replaces (`libm::erfc`, `f64::ln`), for the
//! kernels of [`crate::simd`]: both functions are plain IEEE arithmetic on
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
//!
//! # `ln`: correctly rounded where provably so, else the platform's `ln`
//!
//! glibc's `log` picks an FMA or a non-FMA version at run time, so its
//! operations cannot be repeated; [`ln_in_place`] instead computes `ln x` to
//! far more than double precision and returns the double nearest it only
//! where that double is provably what `log` returns too.
//!
//! For a positive normal `x <= 1/2` or `x >= 2` (so `|ln x| >= ln 2`), write
//! `x = 2^k m`, `m` in `[1, 2)`, and let `i` be the top 8 bits of `m`'s
//! fraction. The table (`vecmath/ln_table.rs`, written by
//! `scripts/ln_table.py`) holds for each `i` a `c = j/512` with nine
//! significant bits and `-ln c` as the two doubles `t_hi + t_lo`: `t_hi` a
//! multiple of `2^-42`, `t_lo` the double nearest the rest with the low 10
//! bits of its significand replaced by `j - 256` (one load gives `c` too;
//! the error of `t_hi + t_lo` is below `2^-86`). `ln 2 = LN2_HI + LN2_LO`
//! with `LN2_HI` a multiple of `2^-42` (`k * LN2_HI` is exact for
//! `|k| <= 1023`; the split's error is at most `2^-98`). Then
//! `ln x = k ln 2 - ln c + ln(1 + r)` with `r = m c - 1`,
//! `|r| <= R_MAX < 2^-8.45` (`R_MAX` is computed exactly by the script).
//!
//! * `r` is exact: `m = a + b` with `a` the top 44 bits of `m`, `a c` (53
//!   bits), `a c - 1` (Sterbenz) and `b c` (18 bits) are exact, and `r` is a
//!   multiple of `2^-61` below `2^-8`, hence a double; their rounded sum is
//!   `r`.
//! * `ln(1 + r) = r + q`, `q` the Taylor polynomial `-r^2/2 + ... + r^7/7`
//!   by Horner: truncation at most `|r|^8 / 8 / (1 - |r|) < 2^-70.6`,
//!   evaluation (the rounded coefficients and six roundings, `|P| < 0.502`
//!   for the inner factor) at most `r^2 * 1.54 * 2^-53 < 2^-69.3`.
//! * `s = k LN2_HI + t_hi` is exact (multiples of `2^-42` below `2^10`);
//!   `small = (k LN2_LO + t_lo) + q` rounds three times on magnitudes
//!   below `2^-34`, `2^-34` and `2^-17.8`: at most `2^-70.8 + 2^-86`;
//!   `r + small = w + ew` (TwoSum) and `s + w = H + L0` (Fast2Sum:
//!   `|s| >= 0.69 > 2^-8 > |w|`) are exact; `L = L0 + ew` rounds once, by at
//!   most `2^-97`.
//!
//! Altogether `|ln x - (H + L)| <= EPS = 2^-67` (the terms sum to below
//! `2^-68.4`). `|H| >= ln 2`, so `ulp(H) >= 2^-53`. The lane keeps `H` when
//! `H` is not a power of two (where the neighbours' spacing differs on its
//! two sides, the binade edge) and `|L| < 115/256 ulp(H) - EPS` (computed
//! exactly: both terms are multiples of `2^-67` with few bits). Then
//! `|ln x - H| < 115/256 ulp(H)`: `ln x` lies in `H`'s binade, more than
//! `13/256 > 0.05` ulp from both midpoints around `H`, so `H` is the
//! correctly rounded `ln x`, and every other double is more than
//! `141/256 = 0.55` ulp away from `ln x`. glibc's `log`
//! (`sysdeps/ieee754/dbl-64/e_log.c`, either version) and musl's state a
//! worst error of 0.519 ulp in rounding to nearest, so they return `H`.
//! Every other lane (about 10 % of the domain, the roundings within
//! `13/256` ulp of a midpoint; and `0`, negatives, subnormals, `x` in
//! `(1/2, 2)`, NaN, infinities) is recomputed by `f64::ln`.

#[rustfmt::skip]
mod ln_table;

use ln_table::{LN2_HI, LN2_LO, R_MAX, TABLE};

// The exactness of `r = m c - 1` needs `|r| < 2^-8` (module docs).
const _: () = assert!(R_MAX < 1.0 / 256.0);

/// The values a block holds: one AVX-512 register of `f64`, two of AVX2.
const LANES: usize = 8;

/// A function computed lane-wise: `lane` gives a lane's value and whether
/// it is to be recomputed by `scalar` instead. Every call is a direct call
/// of an `#[inline(always)]` function (no closure), so that all of it is
/// compiled inside the kernel's vector version.
trait LaneWise {
    /// A value on the common path, to pad the last block with.
    const PAD: f64;
    fn lane(x: f64) -> (f64, bool);
    fn scalar(x: f64) -> f64;
}

struct ErfcLanes;

impl LaneWise for ErfcLanes {
    const PAD: f64 = 2.0;
    #[inline(always)]
    fn lane(x: f64) -> (f64, bool) {
        erfc_lane(x)
    }
    #[inline(always)]
    fn scalar(x: f64) -> f64 {
        libm::erfc(x)
    }
}

struct LnLanes;

impl LaneWise for LnLanes {
    const PAD: f64 = 0.25;
    #[inline(always)]
    fn lane(x: f64) -> (f64, bool) {
        ln_lane(x)
    }
    #[inline(always)]
    fn scalar(x: f64) -> f64 {
        x.ln()
    }
}

/// The values whose flagged lanes are recomputed together: one bit each in
/// a `u64`.
const GROUP: usize = 64;

/// Computes `F` on `xs`: each group of [`GROUP`] values in blocks of
/// [`LANES`] (the last one padded), then the group's flagged lanes one by
/// one. Recomputing after the group, rather than inside each block, keeps
/// the blocks' registers and branches free of the scalar calls.
#[inline(always)]
fn in_place<F: LaneWise>(xs: &mut [f64]) {
    for group in xs.chunks_mut(GROUP) {
        let len = group.len();
        let mut input = [F::PAD; GROUP];
        input[..len].copy_from_slice(group);
        let mut out = [0.0; GROUP];
        let mut flagged = 0u64;
        for k in 0..len.div_ceil(LANES) {
            let lanes = k * LANES..(k + 1) * LANES;
            let x: &[f64; LANES] = input[lanes.clone()].try_into().expect("a block is LANES values");
            let y: &mut [f64; LANES] = (&mut out[lanes]).try_into().expect("a block is LANES values");
            flagged |= (block::<F>(x, y) as u64) << (k * LANES);
        }
        if len < GROUP {
            // The padding is never recomputed.
            flagged &= (1u64 << len) - 1;
        }
        group.copy_from_slice(&out[..len]);
        while flagged != 0 {
            let i = flagged.trailing_zeros() as usize;
            group[i] = F::scalar(input[i]);
            flagged &= flagged - 1;
        }
    }
}

/// `F::lane` on every value of the block (the loop the compiler
/// vectorizes); returns the flagged lanes as bits.
#[inline(always)]
fn block<F: LaneWise>(x: &[f64; LANES], y: &mut [f64; LANES]) -> u8 {
    let mut flagged = 0u8;
    for i in 0..LANES {
        let (v, f) = F::lane(x[i]);
        y[i] = v;
        flagged |= (f as u8) << i;
    }
    flagged
}

/// Replaces each `x` by `libm::erfc(x)`, bit for bit.
#[inline(always)]
pub(crate) fn erfc_in_place(xs: &mut [f64]) {
    in_place::<ErfcLanes>(xs);
}

/// Replaces each `x` by `x.ln()`, bit for bit.
#[inline(always)]
pub(crate) fn ln_in_place(xs: &mut [f64]) {
    in_place::<LnLanes>(xs);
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

/// The bound on `|ln x - (H + L)|` of [`ln_parts`] (module docs).
const LN_EPS: f64 = 1.0 / (1u128 << 67) as f64;
/// `H` is kept when `|L| < LN_ACCEPT ulp(H) - LN_EPS` (module docs).
const LN_ACCEPT: f64 = 115.0 / 256.0;
const EXP_MASK: u64 = 0x7ff0_0000_0000_0000;
const FRAC_MASK: u64 = 0x000f_ffff_ffff_ffff;

/// Knuth's TwoSum: `s + e == a + b` exactly, `s` the rounded sum.
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Dekker's Fast2Sum: `s + e == a + b` exactly when `a`'s exponent is at
/// least `b`'s.
#[inline(always)]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `ln x ~ H + L` (module docs) and whether `x` is in the vector domain
/// (positive normal, `x <= 1/2` or `x >= 2`; else `H` and `L` mean nothing).
#[inline(always)]
fn ln_parts(x: f64) -> (f64, f64, bool) {
    let domain = (f64::MIN_POSITIVE..=f64::MAX).contains(&x) && (x <= 0.5 || x >= 2.0);
    let bits = x.to_bits();
    // The exponent as a double, exactly: 2^52 + biased exponent, less 2^52 + 1023.
    let k = f64::from_bits(0x4330_0000_0000_0000 | (bits >> 52)) - (4_503_599_627_370_496.0 + 1023.0);
    let m = f64::from_bits((bits & FRAC_MASK) | 0x3ff0_0000_0000_0000);
    let [t_hi, t_lo] = TABLE[((bits >> 44) & 0xff) as usize];
    // c = j/512, j - 256 in the low 10 bits of t_lo: 2^52 + (j - 256), less 2^52 - 256.
    let c = (f64::from_bits(0x4330_0000_0000_0000 | (t_lo.to_bits() & 0x3ff)) - (4_503_599_627_370_496.0 - 256.0))
        * (1.0 / 512.0);
    let a = f64::from_bits(m.to_bits() & !0x1ff);
    let b = m - a;
    let r = (a * c - 1.0) + b * c;
    let q = (r * r) * (-0.5 + r * (1.0 / 3.0 + r * (-0.25 + r * (0.2 + r * (-1.0 / 6.0 + r * (1.0 / 7.0))))));
    // Exact: both multiples of 2^-42, below 2^10.
    let s = k * LN2_HI + t_hi;
    let small = (k * LN2_LO + t_lo) + q;
    let (w, ew) = two_sum(r, small);
    // |s| >= 0.69 > |w|.
    let (h, l0) = fast_two_sum(s, w);
    (h, l0 + ew, domain)
}

/// `ln x` where provably the correctly rounded value, and whether it is not.
#[inline(always)]
fn ln_lane(x: f64) -> (f64, bool) {
    let (h, l, domain) = ln_parts(x);
    let hb = h.to_bits();
    let ulp = f64::from_bits((hb & EXP_MASK).wrapping_sub(52 << 52));
    let keep = domain && hb & FRAC_MASK != 0 && l.abs() < LN_ACCEPT * ulp - LN_EPS;
    (h, !keep)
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

/// [`ln_in_place`] as a [`crate::simd::Kernel`].
pub(crate) struct Ln<'a>(pub(crate) &'a mut [f64]);

impl crate::simd::Kernel for Ln<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        ln_in_place(self.0);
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

    /// Replaces each `x` by `x.ln()`, bit for bit.
    pub fn ln_in_place(xs: &mut [f64]) {
        crate::simd::dispatch(super::Ln(xs));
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

    fn ln_at(level: Level, xs: &mut [f64]) {
        dispatch_at(level, Ln(xs));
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

    /// `2^e m`, `e` uniform in `lo..=hi`, `m` uniform on the doubles of
    /// `[1, 2)`: log-uniform by binades. (Drawing `exp(u)` instead would
    /// make `ln x` lie unevenly close to the doubles `u`.)
    fn log_uniform(rng: &mut ChaCha8Rng, lo: i32, hi: i32) -> f64 {
        let e = rng.gen_range(lo..=hi);
        f64::from_bits((((e + 1023) as u64) << 52) | (rng.gen::<u64>() & FRAC_MASK))
    }

    fn ln_inputs() -> (Vec<f64>, usize) {
        let mut rng = ChaCha8Rng::seed_from_u64(0x0000_1a7e);
        let mut xs = Vec::new();
        // 2^-996 > 1e-300, 2^996 < 1e300.
        xs.extend((0..4_500_000).map(|_| log_uniform(&mut rng, -996, -2)));
        xs.extend((0..3_000_000).map(|_| rng.gen_range(0.0..0.075)));
        xs.push(0.075);
        xs.extend((0..2_000_000).map(|_| log_uniform(&mut rng, 1, 995)));
        // The random draws above, all in the vector domain but for a rare 0.
        let random = xs.len();
        // Powers of two (the binade edges of x) and their neighbours.
        for e in -1022..=1023 {
            around(2f64.powi(e), 3, &mut xs);
        }
        // The edges of the table's intervals, at exponents of both sides.
        for i in 0..256 {
            let m = 1.0 + i as f64 / 256.0;
            for e in [-1022, -1000, -300, -40, -8, -3, -2, -1, 1, 2, 5, 60, 700, 1023] {
                around(m * 2f64.powi(e), 2, &mut xs);
            }
            for _ in 0..100 {
                around(m * 2f64.powi(rng.gen_range(-1022..-1)), 1, &mut xs);
            }
        }
        // The fallback domain: specials, negatives, near 1, any bits.
        xs.extend(specials());
        xs.extend((0..100_000).map(|_| -log_uniform(&mut rng, -996, 995)));
        xs.extend((0..200_000).map(|_| rng.gen_range(0.5..2.0)));
        xs.extend((0..500_000).map(|_| f64::from_bits(rng.gen())));
        (xs, random)
    }

    #[test]
    fn ln_is_the_platforms_bit_for_bit_at_every_level() {
        let (xs, random) = ln_inputs();
        let n = assert_same_bits(&xs, f64::ln, ln_at);
        assert!(n > 10_000_000, "{n}");
        // The fast path is really taken: in the vector domain only the
        // roundings within 13/256 ulp of a midpoint fall back, about
        // 26/256 = 10.2 % of values whose rounding is spread evenly.
        let domain: Vec<f64> = xs[..random].iter().copied().filter(|&x| ln_parts(x).2).collect();
        assert!(domain.len() > random - 10, "{} of {random}", domain.len());
        let flagged = domain.iter().filter(|&&x| ln_lane(x).1).count();
        let share = flagged as f64 / domain.len() as f64;
        assert!((0.08..0.12).contains(&share), "{flagged} of {} fell back", domain.len());
        // Outside the domain every lane falls back.
        for x in [0.0, -0.0, -1.0, 0.75, 1.0, 1.9, f64::MIN_POSITIVE / 2.0, f64::INFINITY, f64::NAN] {
            assert!(ln_lane(x).1, "{x}");
        }
    }

    type Dd = (f64, f64);

    /// Dekker's exact product (no fused multiply-add).
    fn two_prod(a: f64, b: f64) -> Dd {
        let split = |v: f64| {
            let c = 134_217_729.0 * v;
            let hi = c - (c - v);
            (hi, v - hi)
        };
        let p = a * b;
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    fn dd_add(a: Dd, b: Dd) -> Dd {
        let (s, e) = two_sum(a.0, b.0);
        let (t, f) = two_sum(a.1, b.1);
        let (s, e) = fast_two_sum(s, e + t);
        fast_two_sum(s, e + f)
    }

    fn dd_mul(a: Dd, b: Dd) -> Dd {
        let (p, e) = two_prod(a.0, b.0);
        fast_two_sum(p, e + (a.0 * b.1 + a.1 * b.0))
    }

    fn dd_div(a: Dd, b: Dd) -> Dd {
        let neg = |v: Dd| (-v.0, -v.1);
        let q1 = a.0 / b.0;
        let r = dd_add(a, neg(dd_mul((q1, 0.0), b)));
        let q2 = r.0 / b.0;
        let r = dd_add(r, neg(dd_mul((q2, 0.0), b)));
        dd_add(fast_two_sum(q1, q2), (r.0 / b.0, 0.0))
    }

    /// `ln(num / den) = 2 atanh((num - den) / (num + den))` by its series, in
    /// double-double: an independent method from the module's table.
    fn dd_ln_ratio(num: Dd, den: Dd) -> Dd {
        let t = dd_div(dd_add(num, (-den.0, -den.1)), dd_add(num, den));
        let t2 = dd_mul(t, t);
        let mut power = t;
        let mut sum = (0.0, 0.0);
        for n in (1..200).step_by(2) {
            let term = dd_div(power, (n as f64, 0.0));
            sum = dd_add(sum, term);
            if term.0.abs() < 1e-40 {
                break;
            }
            power = dd_mul(power, t2);
        }
        dd_add(sum, sum)
    }

    fn dd_ln2() -> Dd {
        dd_ln_ratio((2.0, 0.0), (1.0, 0.0))
    }

    /// `ln x` for a positive normal `x` in double-double: `x = 2^e m` with
    /// `m` in `[1/sqrt 2, sqrt 2)`.
    fn dd_ln(x: f64) -> Dd {
        let mut e = ((x.to_bits() >> 52) as i32) - 1023;
        let mut m = f64::from_bits((x.to_bits() & FRAC_MASK) | 0x3ff0_0000_0000_0000);
        if m > std::f64::consts::SQRT_2 {
            m /= 2.0;
            e += 1;
        }
        dd_add(dd_mul((e as f64, 0.0), dd_ln2()), dd_ln_ratio((m, 0.0), (1.0, 0.0)))
    }

    #[test]
    fn ln_table_is_what_another_method_computes() {
        let ln2 = dd_ln2();
        // The reference's own precision: ln 2 = 0.6931471805599453094172321214581765680755...
        // is LN_2 + 2.3190468138462996154948554638754791e-17.
        assert_eq!(ln2.0, std::f64::consts::LN_2);
        assert!((ln2.1 - 2.319_046_813_846_299_6e-17).abs() < 1e-32, "{:e}", ln2.1);
        let frac = (LN2_HI * (1u64 << 42) as f64).fract();
        assert_eq!(frac, 0.0, "LN2_HI is not a multiple of 2^-42");
        assert!(((LN2_HI - ln2.0) + (LN2_LO - ln2.1)).abs() <= 2f64.powi(-97));
        let mut r_max = 0f64;
        for (i, &[hi, lo]) in TABLE.iter().enumerate() {
            let j = 256.0 + (lo.to_bits() & 0x3ff) as f64;
            assert!(j <= 512.0, "{i}: j = {j}");
            let c = j / 512.0;
            // The interval's ends have 9 bits, c too: the products are exact.
            for m in [1.0 + i as f64 / 256.0, 1.0 + (i + 1) as f64 / 256.0] {
                r_max = r_max.max((m * c - 1.0).abs());
            }
            assert_eq!((hi * (1u64 << 42) as f64).fract(), 0.0, "{i}: hi is not a multiple of 2^-42");
            let want = dd_ln_ratio((512.0, 0.0), (j, 0.0));
            // hi is within 2^-43 of -ln c, lo within 2^-86 of the rest (the
            // ten bits of j in lo's significand, below 2^-43).
            assert!((hi - want.0).abs() <= 2f64.powi(-43), "{i}");
            assert!(((hi - want.0) + (lo - want.1)).abs() <= 2f64.powi(-86), "{i}: {lo:e} vs {:e}", want.1);
            assert!(lo.abs() >= f64::MIN_POSITIVE, "{i}");
        }
        assert_eq!(r_max, R_MAX);
    }

    #[test]
    fn ln_before_rounding_is_within_its_bound() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x00dd_1a7e);
        let mut worst = 0f64;
        let mut compared = 0;
        for _ in 0..200_000 {
            let x = match rng.gen_range(0..3) {
                0 => log_uniform(&mut rng, -1022, -2),
                1 => rng.gen_range(1e-9..0.075),
                _ => log_uniform(&mut rng, 1, 1023),
            };
            let (h, l, domain) = ln_parts(x);
            assert!(domain, "{x}");
            let want = dd_ln(x);
            // h - want.0 is exact (Sterbenz); the reference's own error is
            // below 2^-90 even at ln x ~ 709 (1022 times ln 2's 2^-100).
            let err = ((h - want.0) + (l - want.1)).abs();
            worst = worst.max(err);
            assert!(err <= LN_EPS, "x = {x:e}: error {err:e}");
            compared += 1;
        }
        // The bound is not loose by orders of magnitude either.
        assert!(worst > LN_EPS / 64.0, "worst {worst:e}");
        assert_eq!(compared, 200_000);
    }
}
