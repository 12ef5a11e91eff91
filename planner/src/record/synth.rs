//! A synthetic summer season of a coastal 915-MHz profiler: 62 days from
//! 2014-07-01T00:00:00Z at 30 min (2976 intervals), gates every 50 m from 150
//! to 1000 m (18 gates). It stands in for a real record (none ships with the
//! project) and is built from the textbook pieces of boundary-layer wind:
//!
//! - a synoptic speed scale, log-normal around [`TOP_SPEED_M_S`], driven by an
//!   AR(1) process with an e-folding time of [`SYNOPTIC_DAYS`] (weather
//!   systems passing);
//! - a power-law mean profile, so that the mean speed rises with height;
//! - a diurnal cycle (local solar time = UTC): by day convective mixing
//!   flattens the profile; by night the surface layer decouples (slower near
//!   the ground) and a nocturnal low-level jet forms a few hundred metres up,
//!   its height and strength drawn afresh each night;
//! - mesoscale and turbulent variability, AR(1) in time (e-folding
//!   [`TURBULENCE_HOURS`]) with vertical correlation `exp(-dz / L)`,
//!   `L` = [`TURBULENCE_CORR_M`], growing with the speed;
//! - speeds clipped at 0 and rounded to 0.01 m/s (what a CSV keeps).
//!
//! Reproducible across platforms: ChaCha20 from the seed, normal deviates by
//! Box-Muller with `libm` (pure Rust, no platform maths library), no fused
//! operations. The constants target plausible statistics (see
//! `planner/data/README.md`), not any downstream result.

use super::Record;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use std::f64::consts::PI;

/// First interval: 2014-07-01T00:00:00Z (s since 1970).
pub const START_S: f64 = 1_404_172_800.0;
/// Number of days.
pub const DAYS: usize = 62;
/// Interval (s).
pub const INTERVAL_S: f64 = 1800.0;
/// Lowest gate (m).
pub const LOWEST_GATE_M: f64 = 150.0;
/// Gate spacing (m).
pub const GATE_SPACING_M: f64 = 50.0;
/// Number of gates (150 to 1000 m).
pub const GATES: usize = 18;

/// Median synoptic speed at the reference height 1000 m (m/s).
pub const TOP_SPEED_M_S: f64 = 7.1;
/// Log-standard deviation of the synoptic speed.
const SYNOPTIC_LOG_SD: f64 = 0.42;
/// E-folding time of the synoptic AR(1) (days).
pub const SYNOPTIC_DAYS: f64 = 3.0;
/// Power-law exponent of the mean profile.
const SHEAR_EXPONENT: f64 = 0.25;
/// Fraction by which daytime mixing closes the gap to the 1000 m speed.
const DAY_MIXING: f64 = 0.35;
/// Night-time slow-down at the lowest gate (fraction).
const NIGHT_DECOUPLING: f64 = 0.2;
/// e-folding depth of the decoupling above the lowest gate (m).
const DECOUPLING_DEPTH_M: f64 = 150.0;
/// Mean jet strength (fraction added at the jet nose).
const JET_STRENGTH: f64 = 0.4;
/// Jet nose height range (m), uniform per night.
const JET_NOSE_M: [f64; 2] = [200.0, 550.0];
/// Jet e-folding half-widths below and above the nose (m): the jet is
/// sharper towards the ground than aloft, where it blends into the flow above.
const JET_WIDTH_M: [f64; 2] = [150.0, 350.0];
/// Hour (local solar time = UTC) of the jet's peak.
const JET_PEAK_HOUR: f64 = 3.0;
/// Hour of the strongest daytime mixing.
const MIXING_PEAK_HOUR: f64 = 14.0;
/// E-folding time of the turbulent/mesoscale AR(1) (h).
pub const TURBULENCE_HOURS: f64 = 2.0;
/// Vertical correlation length of the turbulent/mesoscale part (m).
pub const TURBULENCE_CORR_M: f64 = 250.0;
/// Standard deviation of the turbulent part: `a + b * speed` (m/s).
const TURBULENCE_SD: (f64, f64) = (0.8, 0.1);

/// The synthetic season for `seed` (see the module docs).
pub fn generate(seed: u64) -> Record {
    let mut rng = Normal::new(seed);
    let k_len = DAYS * 24 * 3600 / INTERVAL_S as usize;
    let heights_m: Vec<f64> = (0..GATES).map(|i| LOWEST_GATE_M + GATE_SPACING_M * i as f64).collect();
    let times_s: Vec<f64> = (0..k_len).map(|k| START_S + INTERVAL_S * k as f64).collect();
    let base: Vec<f64> = heights_m.iter().map(|&z| libm::pow(z / 1000.0, SHEAR_EXPONENT)).collect();

    let phi_syn = libm::exp(-INTERVAL_S / (SYNOPTIC_DAYS * 86_400.0));
    let phi_turb = libm::exp(-INTERVAL_S / (TURBULENCE_HOURS * 3600.0));
    let rho_z = libm::exp(-GATE_SPACING_M / TURBULENCE_CORR_M);
    let mut syn = rng.next();
    let mut turb = correlated_column(&mut rng, rho_z);
    // Jet of the current night: (nose height, strength); a night runs from
    // 15:00 to 15:00 so that one jet spans the dark hours.
    let mut night = (usize::MAX, 0.0, 0.0);

    let mut speeds = Vec::with_capacity(k_len * GATES);
    for (k, &t) in times_s.iter().enumerate() {
        if k > 0 {
            syn = phi_syn * syn + libm::sqrt(1.0 - phi_syn * phi_syn) * rng.next();
            let fresh = correlated_column(&mut rng, rho_z);
            let c = libm::sqrt(1.0 - phi_turb * phi_turb);
            for (e, f) in turb.iter_mut().zip(fresh) {
                *e = phi_turb * *e + c * f;
            }
        }
        let hours = (t - START_S) / 3600.0;
        let night_index = ((hours + 9.0) / 24.0) as usize;
        if night.0 != night_index {
            let nose = JET_NOSE_M[0] + (JET_NOSE_M[1] - JET_NOSE_M[0]) * rng.uniform();
            let strength = JET_STRENGTH * libm::exp(0.35 * rng.next() - 0.06125);
            night = (night_index, nose, strength);
        }
        let hour = hours % 24.0;
        let jet_on = envelope(hour, JET_PEAK_HOUR);
        let mixing = envelope(hour, MIXING_PEAK_HOUR);
        let scale = TOP_SPEED_M_S * libm::exp(SYNOPTIC_LOG_SD * syn);
        for (i, &z) in heights_m.iter().enumerate() {
            let profile = base[i] + DAY_MIXING * mixing * (1.0 - base[i]);
            let width = if z < night.1 { JET_WIDTH_M[0] } else { JET_WIDTH_M[1] };
            let jet = night.2 * libm::exp(-sq((z - night.1) / width));
            let decoupling = NIGHT_DECOUPLING * libm::exp(-(z - LOWEST_GATE_M) / DECOUPLING_DEPTH_M);
            let mean = scale * profile * (1.0 + jet_on * (jet - decoupling));
            let v = mean + (TURBULENCE_SD.0 + TURBULENCE_SD.1 * mean) * turb[i];
            speeds.push((v.max(0.0) * 100.0).round() / 100.0);
        }
    }
    Record { times_s, heights_m, speeds, interval_s: INTERVAL_S, source: format!("synthetic (seed {seed})") }
}

/// A smooth daily bump peaking at `peak` hours, zero 6 h or more away:
/// `cos^2` over the 12 h around the peak.
fn envelope(hour: f64, peak: f64) -> f64 {
    let d = (hour - peak + 36.0) % 24.0 - 12.0; // signed distance in (-12, 12]
    if d.abs() >= 6.0 {
        0.0
    } else {
        sq(libm::cos(PI * d / 12.0))
    }
}

fn sq(x: f64) -> f64 {
    x * x
}

/// Standard normal deviates for the gates, correlated `rho^|i - j|`
/// (an AR(1) in height: exponential correlation on evenly spaced gates).
fn correlated_column(rng: &mut Normal, rho: f64) -> Vec<f64> {
    let c = libm::sqrt(1.0 - rho * rho);
    let mut column = Vec::with_capacity(GATES);
    let mut e = rng.next();
    column.push(e);
    for _ in 1..GATES {
        e = rho * e + c * rng.next();
        column.push(e);
    }
    column
}

/// Standard normal deviates by Box-Muller from ChaCha20 uniforms.
struct Normal {
    rng: ChaCha20Rng,
    spare: Option<f64>,
}

impl Normal {
    fn new(seed: u64) -> Normal {
        Normal { rng: ChaCha20Rng::seed_from_u64(seed), spare: None }
    }

    fn uniform(&mut self) -> f64 {
        self.rng.gen::<f64>()
    }

    fn next(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.uniform(); // (0, 1]: the logarithm stays finite
        let u2 = self.uniform();
        let r = libm::sqrt(-2.0 * libm::log(u1));
        self.spare = Some(r * libm::sin(2.0 * PI * u2));
        r * libm::cos(2.0 * PI * u2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_and_reproducibility() {
        let r = generate(7);
        assert_eq!((r.intervals(), r.gates(), r.interval_s), (2976, 18, 1800.0));
        assert_eq!((r.heights_m[0], r.heights_m[17], r.times_s[0]), (150.0, 1000.0, START_S));
        assert!(r.speeds.iter().all(|v| v.is_finite() && *v >= 0.0));
        assert_eq!(r, generate(7));
        assert_ne!(r.speeds, generate(8).speeds);
    }

    #[test]
    fn envelope_peaks_and_vanishes() {
        assert_eq!(envelope(3.0, 3.0), 1.0);
        assert_eq!(envelope(9.0, 3.0), 0.0);
        assert_eq!(envelope(15.0, 3.0), 0.0);
        assert!((envelope(23.0, 3.0) - envelope(7.0, 3.0)).abs() < 1e-12);
        assert!(envelope(22.0, 3.0) > 0.0);
    }

    #[test]
    fn normal_deviates_are_standard() {
        let mut n = Normal::new(1);
        let z: Vec<f64> = (0..100_000).map(|_| n.next()).collect();
        let m = z.iter().sum::<f64>() / z.len() as f64;
        let v = z.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / z.len() as f64;
        assert!(m.abs() < 0.01 && (v - 1.0).abs() < 0.02, "{m} {v}");
    }
}
