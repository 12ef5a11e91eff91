//! The statistics the synthetic default record is built to have (see
//! `planner/data/README.md`), asserted on the committed record.

use planner::record::{default_record, stats, RecordStats};
use std::sync::OnceLock;

fn s() -> &'static RecordStats {
    static S: OnceLock<RecordStats> = OnceLock::new();
    S.get_or_init(|| stats(&default_record()))
}

#[test]
fn shape() {
    let s = s();
    assert_eq!((s.intervals, s.interval_s, s.missing, s.days), (2976, 1800.0, 0, 62));
    let expected: Vec<f64> = (0..18).map(|i| 150.0 + 50.0 * i as f64).collect();
    assert_eq!(s.heights_m, expected);
}

#[test]
fn mean_speed_rises_with_height() {
    let m = &s().mean_m_s;
    // Over 150 m blocks (three gates) the mean rises strictly; gate to gate
    // the flattening profile aloft is within sampling noise.
    let blocks: Vec<f64> = m.chunks(3).map(|c| c.iter().sum::<f64>() / c.len() as f64).collect();
    assert!(blocks.windows(2).all(|w| w[1] > w[0]), "{blocks:?}");
    assert!(m[m.len() - 1] - m[0] > 2.0, "{m:?}");
    assert!(m.iter().skip(1).all(|&v| v > m[0]), "the lowest gate is the slowest: {m:?}");
}

#[test]
fn nocturnal_low_level_jet() {
    let s = s();
    let (night, day) = (&s.night_mean_m_s, &s.day_mean_m_s);
    let top = night.len() - 1;
    let jet = s.heights_m.iter().position(|&h| h == s.night_max_height_m).unwrap();
    // A night-time maximum a few hundred metres up, clearly above the top.
    assert!((300.0..=700.0).contains(&s.night_max_height_m), "{}", s.night_max_height_m);
    assert!(night[jet] - night[top] > 0.3, "{night:?}");
    // Faster than by day at the jet, slower than by day near the ground.
    assert!(night[jet] - day[jet] > 1.0, "{night:?} {day:?}");
    assert!(night[0] < day[0], "{night:?} {day:?}");
    // By day the profile is mixed, with its maximum aloft.
    assert!(s.day_max_height_m >= 900.0, "{}", s.day_max_height_m);
}

#[test]
fn persistent_at_one_interval() {
    let s = s();
    assert!(s.lag1_autocorr_min > 0.8, "{}", s.lag1_autocorr_min);
    assert!(s.lag1_autocorr > 0.9, "{}", s.lag1_autocorr);
}

#[test]
fn multi_day_synoptic_swing() {
    let s = s();
    assert!(s.daily_lag1_autocorr > 0.3, "{}", s.daily_lag1_autocorr);
    assert!(s.daily_mean_max_m_s - s.daily_mean_min_m_s > 6.0, "{} {}", s.daily_mean_min_m_s, s.daily_mean_max_m_s);
    assert!(s.daily_mean_sd_m_s > 1.5, "{}", s.daily_mean_sd_m_s);
}

#[test]
fn vertical_correlation_decays_with_separation() {
    let s = s();
    let c = &s.change_corr_with_lowest;
    // Fluctuations: decaying over a few hundred metres, within sampling noise.
    assert!(c.windows(2).all(|w| w[1] < w[0] + 0.03), "{c:?}");
    assert!((200.0..=500.0).contains(&s.change_corr_length_m), "{}", s.change_corr_length_m);
    assert!(c[c.len() - 1] < 0.25, "{c:?}");
    // Speeds themselves: the common synoptic swing keeps them correlated, but
    // less so with separation.
    let r = &s.corr_with_lowest;
    assert!(r[1] > 0.9 && r[1] > r[4] && r[4] > r[8] && r.iter().all(|&x| x > 0.5), "{r:?}");
}

#[test]
fn high_speed_tail() {
    let s = s();
    assert!((0.01..=0.03).contains(&s.frac_above_17), "{}", s.frac_above_17);
    assert!(s.max_m_s < 40.0, "{}", s.max_m_s);
}
