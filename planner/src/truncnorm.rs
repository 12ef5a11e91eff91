//! The normal distribution truncated to an interval, and its quantiles
//! (METHOD.md section 4). The quantile stays accurate far in the tails: the
//! interval is mirrored so that its mass lies in the lower tail, where
//! `erfc` keeps full relative precision, and when even that underflows the
//! inverse is found by Newton's method on `ln Phi`.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Standard normal CDF `Phi(x)`.
#[inline]
pub fn phi_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * FRAC_1_SQRT_2)
}

/// Scaled complementary error function `exp(y^2) erfc(y)` for `y >= 0`.
fn erfcx(y: f64) -> f64 {
    if y < 25.0 {
        (y * y).exp() * libm::erfc(y)
    } else {
        // Asymptotic series; at y >= 25 six terms reach double precision.
        let t = 1.0 / (2.0 * y * y);
        let mut term = 1.0;
        let mut sum = 1.0;
        for k in 1..8 {
            term *= -((2 * k - 1) as f64) * t;
            sum += term;
        }
        sum / (y * PI.sqrt())
    }
}

/// `ln Phi(x)`, accurate for very negative `x` where `Phi` underflows.
pub fn ln_phi_cdf(x: f64) -> f64 {
    if x > -5.0 {
        phi_cdf(x).ln()
    } else {
        (0.5 * erfcx(-x * FRAC_1_SQRT_2)).ln() - 0.5 * x * x
    }
}

/// `phi(x) / Phi(x)`, the derivative of `ln Phi`, stable for very negative `x`.
fn mills_inv(x: f64) -> f64 {
    if x > -5.0 {
        (-0.5 * x * x).exp() / (2.0 * PI).sqrt() / phi_cdf(x)
    } else {
        (2.0 / PI).sqrt() / erfcx(-x * FRAC_1_SQRT_2)
    }
}

#[inline(always)]
fn horner(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// AS 241's coefficients of its central region, `|p - 1/2| <= 0.425`.
// The coefficients are quoted as published, beyond double precision.
#[allow(clippy::excessive_precision)]
const CENTRAL_A: [f64; 8] = [
    3.387_132_872_796_366_608,
    133.141_667_891_784_377_45,
    1_971.590_950_306_551_442_7,
    13_731.693_765_509_461_125,
    45_921.953_931_549_871_457,
    67_265.770_927_008_700_853,
    33_430.575_583_588_128_105,
    2_509.080_928_730_122_672_7,
];
#[allow(clippy::excessive_precision)]
const CENTRAL_B: [f64; 8] = [
    1.0,
    42.313_330_701_600_911_252,
    687.187_007_492_057_908_3,
    5_394.196_021_424_751_107_7,
    21_213.794_301_586_595_867,
    39_307.895_800_092_710_61,
    28_729.085_735_721_942_674,
    5_226.495_278_852_854_561,
];

/// AS 241 in its central region `|p - 1/2| <= 0.425`, as a function of
/// `q = p - 1/2`.
#[inline(always)]
fn phi_inv_central(q: f64) -> f64 {
    let r = 0.180625 - q * q;
    q * horner(&CENTRAL_A, r) / horner(&CENTRAL_B, r)
}

/// Arguments evaluated side by side by the runs' loops: enough independent
/// lanes that the rational functions' chains of dependent multiplies and
/// adds overlap (two AVX-512 vectors, four AVX2 ones).
const LANES: usize = 16;

/// `horner(c, x)` of every lane, starting from the highest coefficient
/// rather than from `0 * x + c[7]`: the same bits for finite `x` (the only
/// arguments given: AS 241's are bounded in both of its regions used here).
#[inline(always)]
fn horner_lanes(c: &[f64; 8], x: &[f64; LANES]) -> [f64; LANES] {
    let mut acc = [c[7]; LANES];
    for &k in c[..7].iter().rev() {
        for (a, &x) in acc.iter_mut().zip(x) {
            *a = *a * x + k;
        }
    }
    acc
}

/// AS 241 over the arguments `xs[run]` (all in its central region when
/// `CENTRAL`, all outside it else) [`LANES`] at a time: [`central_lanes`]
/// or [`tail_window`] of a window of `LANES` consecutive arguments of `xs`
/// (when `xs` has that many; else the arguments padded with 1/2), of which
/// the lanes `lo..hi` that lie in `run` are written back (the others keep
/// their values). Windows rather than chunks, so that the last few
/// arguments of a run are read and written as a whole vector, not copied
/// one by one into a padded array. (A const parameter rather than a
/// closure, which would be compiled apart from the vector extensions of
/// [`crate::simd`].)
#[inline(always)]
fn by_windows<const CENTRAL: bool>(xs: &mut [f64], run: std::ops::Range<usize>) {
    let n = xs.len();
    let mut c = run.start;
    while c < run.end {
        let e = (c + LANES).min(run.end);
        if n >= LANES {
            let w = c.min(n - LANES);
            let (lo, hi) = (c - w, e - w);
            let window: &mut [f64; LANES] = (&mut xs[w..w + LANES]).try_into().expect("a window of LANES");
            let kept = *window;
            lanes::<CENTRAL>(window, lo, hi);
            for j in 0..LANES {
                if (j < lo) | (j >= hi) {
                    window[j] = kept[j];
                }
            }
        } else {
            let mut padded = [0.5; LANES];
            padded[..e - c].copy_from_slice(&xs[c..e]);
            lanes::<CENTRAL>(&mut padded, 0, e - c);
            xs[c..e].copy_from_slice(&padded[..e - c]);
        }
        c = e;
    }
}

/// [`central_lanes`] or [`tail_window`].
#[inline(always)]
fn lanes<const CENTRAL: bool>(xs: &mut [f64; LANES], lo: usize, hi: usize) {
    if CENTRAL {
        central_lanes(xs);
    } else {
        tail_window(xs, lo, hi);
    }
}

/// [`phi_inv_central`] of `x - 1/2` of every lane, in place.
#[inline(always)]
fn central_lanes(xs: &mut [f64; LANES]) {
    let mut q = [0.0; LANES];
    let mut r = [0.0; LANES];
    for j in 0..LANES {
        q[j] = xs[j] - 0.5;
        r[j] = 0.180625 - q[j] * q[j];
    }
    let (a, b) = (horner_lanes(&CENTRAL_A, &r), horner_lanes(&CENTRAL_B, &r));
    for j in 0..LANES {
        xs[j] = q[j] * a[j] / b[j];
    }
}

/// AS 241's coefficients of its intermediate tail, `r = sqrt(-ln p) <= 5`.
// The coefficients are quoted as published, beyond double precision.
#[allow(clippy::excessive_precision)]
const TAIL_C: [f64; 8] = [
    1.423_437_110_749_683_577_34,
    4.630_337_846_156_545_295_9,
    5.769_497_221_460_691_405_5,
    3.647_848_324_763_204_605_04,
    1.270_458_252_452_368_382_58,
    0.241_780_725_177_450_611_77,
    0.022_723_844_989_269_184_583_3,
    7.745_450_142_783_414_076_4e-4,
];
#[allow(clippy::excessive_precision)]
const TAIL_D: [f64; 8] = [
    1.0,
    2.053_191_626_637_758_821_87,
    1.676_384_830_183_803_849_4,
    0.689_767_334_985_100_004_55,
    0.148_103_976_427_480_074_59,
    0.015_198_666_563_616_457_196_6,
    5.475_938_084_995_344_946e-4,
    1.050_750_071_644_416_843_24e-9,
];

/// Inverse standard normal CDF, Wichura's algorithm AS 241 (about 1e-16 relative).
// The coefficients are quoted as published, beyond double precision.
#[allow(clippy::excessive_precision)]
pub fn phi_inv(p: f64) -> f64 {
    const E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        0.296_560_571_828_504_891_23,
        0.026_532_189_526_576_123_093,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    const F: [f64; 8] = [
        1.0,
        0.599_832_206_555_887_937_69,
        0.136_929_880_922_735_805_31,
        0.014_875_361_290_850_614_852_5,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        return phi_inv_central(q);
    }
    let r = if q < 0.0 { p } else { 1.0 - p };
    let r = (-r.ln()).sqrt();
    let x = if r <= 5.0 { tail_rational(r) } else { horner(&E, r - 5.0) / horner(&F, r - 5.0) };
    if q < 0.0 {
        -x
    } else {
        x
    }
}

/// AS 241's rational function of its intermediate tail, at `r = sqrt(-ln p) <= 5`.
#[inline(always)]
fn tail_rational(r: f64) -> f64 {
    horner(&TAIL_C, r - 1.6) / horner(&TAIL_D, r - 1.6)
}

/// [`phi_inv`] in place of the lanes `lo..hi` of arguments outside the
/// central region: each one's `ln` as [`phi_inv`] takes it (the system's
/// `ln`, one by one), then the square roots and the tails' rational
/// functions side by side, the same operations in the same order, so the
/// same bits. An argument that is not inside `(0, 1)`, outside the central
/// region and within `r <= 5` goes through [`phi_inv`] itself.
#[inline(always)]
fn tail_window(p: &mut [f64; LANES], lo: usize, hi: usize) {
    let mut q = [0.0; LANES];
    let mut ln = [0.0; LANES];
    for j in 0..LANES {
        q[j] = p[j] - 0.5;
        ln[j] = if q[j] < 0.0 { p[j] } else { 1.0 - p[j] };
    }
    // `ln` of 0 or of a negative number is harmless here: the argument then
    // is not plain and goes through `phi_inv`.
    for l in &mut ln[lo..hi] {
        *l = l.ln();
    }
    let (x, plain) = tail_lanes(p, &q, &ln);
    for j in lo..hi {
        p[j] = if plain[j] { x[j] } else { phi_inv(p[j]) };
    }
}

/// The tail of every lane from its argument `p`, `q = p - 1/2` and the
/// `ln` of the tail's mass (`p` or `1 - p`): the value, and whether it is
/// plain (`p` inside `(0, 1)`, outside the central region, `r <= 5`).
#[inline(always)]
fn tail_lanes(p: &[f64; LANES], q: &[f64; LANES], ln: &[f64; LANES]) -> ([f64; LANES], [bool; LANES]) {
    let mut z = [0.0; LANES];
    let mut plain = [false; LANES];
    for j in 0..LANES {
        let r = (-ln[j]).sqrt();
        plain[j] = (p[j] > 0.0) & (p[j] < 1.0) & (q[j].abs() > 0.425) & (r <= 5.0);
        // Arguments that are not plain take `r = 1.6`, and are not read.
        z[j] = if plain[j] { r - 1.6 } else { 0.0 };
    }
    let (c, d) = (horner_lanes(&TAIL_C, &z), horner_lanes(&TAIL_D, &z));
    let mut x = [0.0; LANES];
    for j in 0..LANES {
        let v = c[j] / d[j];
        x[j] = if q[j] < 0.0 { -v } else { v };
    }
    (x, plain)
}

/// Solves `ln Phi(z) = target` for `z` when `Phi(z)` may underflow.
fn phi_inv_ln(target: f64, lo: f64, hi: f64) -> f64 {
    if target > -700.0 {
        return phi_inv(target.exp()).clamp(lo, hi);
    }
    // ln Phi is concave and increasing: Newton converges from either side.
    let mut z = hi;
    for _ in 0..100 {
        let step = (ln_phi_cdf(z) - target) / mills_inv(z);
        z = (z - step).clamp(lo, hi);
        if step.abs() <= 1e-15 * z.abs().max(1.0) {
            break;
        }
    }
    z
}

/// A normal distribution `N(mu, sigma^2)` truncated to `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruncNormal {
    /// Mean of the parent normal.
    pub mu: f64,
    /// Standard deviation of the parent normal (>= 0).
    pub sigma: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl TruncNormal {
    /// The `p`-quantile, `0 < p < 1`. With `sigma = 0`, `clamp(mu, lo, hi)`.
    pub fn quantile(&self, p: f64) -> f64 {
        let mut out = [0.0];
        self.quantiles_into(&[p], &mut out);
        out[0]
    }

    /// Quantiles for every probability in `ps`, written to `out`; shares the
    /// per-distribution work across them. Compiled for the CPU's vector
    /// extensions ([`crate::simd`]), the same bits on every CPU.
    pub fn quantiles_into(&self, ps: &[f64], out: &mut [f64]) {
        crate::simd::dispatch(Quantiles { d: self, ps, out });
    }

    /// [`TruncNormal::quantiles_into`] for any CPU, always inlined into the
    /// kernels of [`crate::simd`] that call it (a lone distribution's,
    /// and a draw's degenerate cells; a draw's others take
    /// [`TruncNormal::quantiles_standard`] with their `erfc` side by side).
    #[inline(always)]
    pub(crate) fn quantiles_portable(&self, ps: &[f64], out: &mut [f64]) {
        let Some(standard) = self.standard() else {
            out.fill(self.mu.clamp(self.lo, self.hi));
            return;
        };
        self.quantiles_standard(&standard, [phi_cdf(standard.b), phi_cdf(standard.a)], ps, out);
    }

    /// The bounds standardized and mirrored ([`Standard`]); `None` when
    /// `sigma` is not positive and finite, where every quantile is
    /// `clamp(mu, lo, hi)`.
    #[inline(always)]
    pub(crate) fn standard(&self) -> Option<Standard> {
        let TruncNormal { mu, sigma, lo, hi } = *self;
        if sigma.is_nan() || sigma <= 0.0 || sigma.is_infinite() {
            return None;
        }
        let a = (lo - mu) / sigma;
        let b = (hi - mu) / sigma;
        // Mirror so that the interval's mass sits in the lower tail.
        let mirror = a + b > 0.0;
        let (a, b) = if mirror { (-b, -a) } else { (a, b) };
        Some(Standard { a, b, mirror })
    }

    /// The quantiles at `ps` into `out`, given `[Phi(b), Phi(a)]` of
    /// `standard` (this distribution's, [`TruncNormal::standard`]), the
    /// halves of `erfc` at [`Standard::erfc_args`]: what is left of
    /// [`TruncNormal::quantiles_into`] once the two `Phi` are known, so
    /// that a draw of many distributions takes their `erfc` side by side.
    /// `Phi(a)` is read only when `Phi(b) > 1e-300`.
    #[inline(always)]
    pub(crate) fn quantiles_standard(&self, standard: &Standard, [pb, pa]: [f64; 2], ps: &[f64], out: &mut [f64]) {
        debug_assert_eq!(ps.len(), out.len());
        let TruncNormal { mu, sigma, lo, hi } = *self;
        let Standard { a, b, mirror } = *standard;
        if pb > 1e-300 {
            let width = pb - pa;
            if mirror {
                for (o, &p) in out.iter_mut().zip(ps) {
                    *o = pa + (1.0 - p) * width;
                }
            } else {
                for (o, &p) in out.iter_mut().zip(ps) {
                    *o = pa + p * width;
                }
            }
            // For sorted `ps` the arguments are monotone in the sample
            // index, so AS 241's central region is one contiguous run:
            // evaluate it branch-free, and the tails on either side four at
            // a time (any argument the run leaves out goes the tails' way,
            // which handles every argument).
            let central = |x: f64| (x - 0.5).abs() <= 0.425;
            let first = out.iter().position(|&x| central(x)).unwrap_or(out.len());
            // The run's length, [`LANES`] at a time while all are central (a
            // test that vectorizes), then one by one.
            let mut len = 0;
            for chunk in out[first..].chunks_exact(LANES) {
                if !chunk.iter().fold(true, |all, &x| all & central(x)) {
                    break;
                }
                len += LANES;
            }
            len += out[first + len..].iter().take_while(|&&x| central(x)).count();
            by_windows::<true>(out, first..first + len);
            let (lower, upper) = (first, out.len() - first - len);
            if (lower > 0) & (upper > 0) & (lower + upper <= LANES) {
                // Both tails' few arguments in one window (each lane is
                // computed on its own, so where it sits changes nothing).
                // (Element by element: a call to `memcpy` for a few
                // values costs more than the copy.)
                let mut window = [0.5; LANES];
                let at = |j: usize| if j < lower { j } else { first + len + j - lower };
                for j in 0..lower + upper {
                    window[j] = out[at(j)];
                }
                tail_window(&mut window, 0, lower + upper);
                for j in 0..lower + upper {
                    out[at(j)] = window[j];
                }
            } else {
                by_windows::<false>(out, 0..first);
                by_windows::<false>(out, first + len..out.len());
            }
            // Clamped to the standardized interval, scaled, then clamped to
            // [lo, hi]: one pass.
            if mirror {
                for o in out.iter_mut() {
                    *o = (mu - sigma * o.clamp(a, b)).clamp(lo, hi);
                }
            } else {
                for o in out.iter_mut() {
                    *o = (mu + sigma * o.clamp(a, b)).clamp(lo, hi);
                }
            }
        } else {
            // Phi(b) underflows: work with logarithms.
            let lb = ln_phi_cdf(b);
            let ratio = (ln_phi_cdf(a) - lb).exp(); // Phi(a) / Phi(b), in [0, 1]
            for (o, &p) in out.iter_mut().zip(ps) {
                let p = if mirror { 1.0 - p } else { p };
                let target = lb + (ratio + p * (1.0 - ratio)).ln();
                let z = phi_inv_ln(target, a, b);
                *o = (if mirror { mu - sigma * z } else { mu + sigma * z }).clamp(lo, hi);
            }
        }
    }
}

/// A truncated normal's bounds standardized, `a = (lo - mu) / sigma` and
/// `b = (hi - mu) / sigma`, and mirrored (`(-b, -a)`, `mirror`) when that
/// puts the interval's mass in the lower tail, where `erfc` keeps full
/// relative precision.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Standard {
    a: f64,
    b: f64,
    mirror: bool,
}

impl Standard {
    /// The arguments of `erfc` whose halves are `Phi(b)` and `Phi(a)`, as
    /// [`phi_cdf`] takes them.
    #[inline(always)]
    pub(crate) fn erfc_args(&self) -> [f64; 2] {
        [-self.b * FRAC_1_SQRT_2, -self.a * FRAC_1_SQRT_2]
    }
}

/// [`TruncNormal::quantiles_into`] as a [`crate::simd::Kernel`].
struct Quantiles<'a> {
    d: &'a TruncNormal,
    ps: &'a [f64],
    out: &'a mut [f64],
}

impl crate::simd::Kernel for Quantiles<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.d.quantiles_portable(self.ps, self.out);
    }
}

/// Midpoint probabilities `(q - 1/2) / n`, `q = 1..n` (METHOD.md section 4).
pub fn midpoints(n: usize) -> Vec<f64> {
    (1..=n).map(|q| (q as f64 - 0.5) / n as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_inv_matches_known_values_and_inverts_phi() {
        assert!((phi_inv(0.975) - 1.959_963_984_540_054).abs() < 1e-14);
        assert!((phi_inv(0.5)).abs() < 1e-16);
        assert!((phi_inv(1e-10) + 6.361_340_902_404_056).abs() < 1e-12);
        for &p in &[1e-300, 1e-100, 1e-20, 1e-5, 0.01, 0.3, 0.7, 0.99, 1.0 - 1e-12] {
            let z = phi_inv(p);
            let back = phi_cdf(z);
            assert!(((back - p) / p.min(1.0 - p)).abs() < 1e-12 || (back - p).abs() < 1e-15, "p={p} z={z} back={back}");
        }
    }

    #[test]
    fn ln_phi_is_continuous_and_matches_in_the_overlap() {
        for &x in &[-4.9, -5.0, -5.1, -10.0, -30.0] {
            let direct = phi_cdf(x).ln();
            assert!((ln_phi_cdf(x) - direct).abs() < 1e-12 * direct.abs(), "x={x}");
        }
        // Phi(-40) underflows doubles' normal range only in its logarithm's use: compare with the asymptote
        let x = -40.0_f64;
        let asym = -0.5 * x * x - (-x).ln() - 0.5 * (2.0 * PI).ln()
            + (1.0 - 1.0 / (x * x) + 3.0 / x.powi(4) - 15.0 / x.powi(6)).ln();
        assert!((ln_phi_cdf(x) - asym).abs() < 1e-9);
    }

    /// Brute force: CDF by Simpson integration of the truncated density on a
    /// fine grid, quantile by bisection on it. Independent of every closed form above.
    fn brute_quantile(d: &TruncNormal, p: f64) -> f64 {
        let (lo, hi) = (d.lo.max(d.mu.min(d.hi) - 60.0 * d.sigma), d.hi.min(d.mu.max(d.lo) + 60.0 * d.sigma));
        // log-density relative to its maximum on [lo, hi], avoiding underflow far in the tails
        let zmax = d.mu.clamp(lo, hi);
        let logf = |v: f64| -0.5 * (((v - d.mu) / d.sigma).powi(2) - ((zmax - d.mu) / d.sigma).powi(2));
        let n = 200_000;
        let h = (hi - lo) / n as f64;
        let mut cdf = vec![0.0; n + 1];
        for k in 0..n {
            let (x0, x1) = (lo + k as f64 * h, lo + (k + 1) as f64 * h);
            let xm = 0.5 * (x0 + x1);
            cdf[k + 1] = cdf[k] + h / 6.0 * (logf(x0).exp() + 4.0 * logf(xm).exp() + logf(x1).exp());
        }
        let total = cdf[n];
        let target = p * total;
        let k = cdf.partition_point(|&c| c < target).clamp(1, n);
        // refine within the cell by bisection on the integral of the density
        let x0 = lo + (k - 1) as f64 * h;
        let (mut a, mut b) = (x0, x0 + h);
        let cell = |x: f64| {
            let m = 0.5 * (x0 + x);
            cdf[k - 1] + (x - x0) / 6.0 * (logf(x0).exp() + 4.0 * logf(m).exp() + logf(x).exp())
        };
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if cell(m) < target {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    }

    #[test]
    fn quantiles_match_brute_force_including_far_tails() {
        let cases = [
            (8.0, 2.0),
            (0.5, 3.0),
            (16.5, 1.0),
            (30.0, 1.0),   // mean far above v_cap
            (100.0, 1.0),  // Phi underflows: log-space Newton
            (-20.0, 1.5),  // mean far below 0
            (-200.0, 2.0), // far below, underflow on the mirrored side
            (8.0, 1000.0), // nearly uniform
            (12.0, 0.01),  // narrow, interior
        ];
        for (mu, sigma) in cases {
            let d = TruncNormal { mu, sigma, lo: 0.0, hi: 17.0 };
            for &p in &[0.005, 0.1, 0.5, 0.9, 0.995] {
                let got = d.quantile(p);
                let want = brute_quantile(&d, p);
                assert!((got - want).abs() < 1e-9, "mu={mu} sigma={sigma} p={p}: {got} vs {want}");
                assert!((0.0..=17.0).contains(&got));
            }
        }
    }

    /// The plain scalar algorithm, one probability at a time: AS 241 per
    /// argument through [`phi_inv`], each step on its own.
    fn scalar_quantile(d: &TruncNormal, p: f64) -> f64 {
        let TruncNormal { mu, sigma, lo, hi } = *d;
        if sigma.is_nan() || sigma <= 0.0 || sigma.is_infinite() {
            return mu.clamp(lo, hi);
        }
        let (a, b) = ((lo - mu) / sigma, (hi - mu) / sigma);
        let mirror = a + b > 0.0;
        let (a, b) = if mirror { (-b, -a) } else { (a, b) };
        let p = if mirror { 1.0 - p } else { p };
        let pb = phi_cdf(b);
        let z = if pb > 1e-300 {
            let pa = phi_cdf(a);
            phi_inv(pa + p * (pb - pa)).clamp(a, b)
        } else {
            let lb = ln_phi_cdf(b);
            let ratio = (ln_phi_cdf(a) - lb).exp();
            phi_inv_ln(lb + (ratio + p * (1.0 - ratio)).ln(), a, b)
        };
        let v = if mirror { mu - sigma * z } else { mu + sigma * z };
        v.clamp(lo, hi)
    }

    #[test]
    fn quantiles_are_the_plain_scalar_ones_bit_for_bit() {
        // Means from far below 0 to far above v_cap (both tails, both
        // mirrorings, the log-space branch), deviations from tiny to huge and
        // the degenerate ones, midpoints of every remainder of a four-wide
        // group, unsorted and extreme probabilities.
        let mut mus: Vec<f64> = (-40..=40).map(|k| k as f64 * 0.53).collect();
        mus.extend([-300.0, -40.0, -9.0, 17.0, 17.0 + 1e-9, 25.0, 26.5, 40.0, 100.0, 1e6, -0.0]);
        let sigmas =
            [1e-9, 1e-3, 0.05, 0.3, 1.0, 1.14, 2.5, 4.0, 9.0, 30.0, 1e3, 1e9, 0.0, -1.0, f64::NAN, f64::INFINITY];
        let mut prob_sets: Vec<Vec<f64>> =
            [1, 2, 3, 4, 5, 7, 8, 9, 13, 100, 257].iter().map(|&n| midpoints(n)).collect();
        let mut rev = midpoints(100);
        rev.reverse();
        prob_sets.push(rev);
        prob_sets.push(vec![0.5, 0.001, 0.999, 0.3, 1e-300, 1.0 - 1e-16, 0.07, 0.93, 0.0, 1.0, 0.2, 0.8, 1e-12]);
        prob_sets.push((1..=40).map(|k| (k as f64 * 0.618_033_988_7).fract()).collect());
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let mut cases = 0;
        let levels = crate::simd::Level::supported();
        for (lo, hi) in [(0.0, 17.0), (0.0, 30.0), (2.0, 2.5)] {
            for &mu in &mus {
                for &sigma in &sigmas {
                    let d = TruncNormal { mu, sigma, lo, hi };
                    for ps in &prob_sets {
                        let want: Vec<f64> = ps.iter().map(|&p| scalar_quantile(&d, p)).collect();
                        let mut got = vec![f64::NAN; ps.len()];
                        d.quantiles_into(ps, &mut got);
                        assert_eq!(bits(&got), bits(&want), "{d:?} {ps:?}");
                        for &level in &levels {
                            let mut at_level = vec![f64::NAN; ps.len()];
                            crate::simd::dispatch_at(level, Quantiles { d: &d, ps, out: &mut at_level });
                            assert_eq!(bits(&at_level), bits(&want), "{level:?} {d:?} {ps:?}");
                        }
                        cases += ps.len();
                    }
                }
            }
        }
        assert!(cases > 500_000, "{cases}");
    }

    #[test]
    fn zero_sigma_clamps_and_quantiles_are_monotone() {
        let d = TruncNormal { mu: 20.0, sigma: 0.0, lo: 0.0, hi: 17.0 };
        assert_eq!(d.quantile(0.3), 17.0);
        let d = TruncNormal { mu: 5.0, sigma: 2.0, lo: 0.0, hi: 17.0 };
        let ps = midpoints(100);
        let mut out = vec![0.0; 100];
        d.quantiles_into(&ps, &mut out);
        assert!(out.windows(2).all(|w| w[0] < w[1]));
    }
}
