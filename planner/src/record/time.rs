//! Times of a record: ISO 8601 UTC text or plain seconds, both held as seconds
//! since 1970-01-01 UTC (plain seconds keep the file's own origin).

use chrono::{DateTime, NaiveDateTime};

/// Times at or after this (1971-01-01 UTC) in whole seconds are taken to be
/// epoch seconds when writing, so they are written as ISO 8601.
const EPOCH_FLOOR_S: f64 = 365.0 * 86_400.0;

/// Parses `2014-07-01T00:00:00Z`, the same without `Z`, with a space for `T`,
/// with fractional seconds, without seconds, or with a numeric UTC offset.
pub(crate) fn parse_iso(text: &str) -> Option<f64> {
    if let Ok(t) = DateTime::parse_from_rfc3339(text) {
        return Some(t.timestamp() as f64 + f64::from(t.timestamp_subsec_nanos()) * 1e-9);
    }
    let naive = text.strip_suffix('Z').or_else(|| text.strip_suffix('z')).unwrap_or(text);
    ["%Y-%m-%dT%H:%M:%S%.f", "%Y-%m-%d %H:%M:%S%.f", "%Y-%m-%dT%H:%M", "%Y-%m-%d %H:%M"]
        .iter()
        .find_map(|f| NaiveDateTime::parse_from_str(naive, f).ok())
        .map(|t| {
            let t = t.and_utc();
            t.timestamp() as f64 + f64::from(t.timestamp_subsec_nanos()) * 1e-9
        })
}

/// Parses a time field: plain seconds (any number) or ISO 8601.
pub(crate) fn parse_time(text: &str) -> Option<f64> {
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() => Some(s),
        Ok(_) => None,
        Err(_) => parse_iso(text),
    }
}

/// True when every time is a whole number of seconds after 1971, i.e. the
/// times look like epoch seconds and ISO text loses nothing.
pub(crate) fn looks_like_epoch(times_s: &[f64]) -> bool {
    !times_s.is_empty() && times_s.iter().all(|&t| t.fract() == 0.0 && (EPOCH_FLOOR_S..=253_402_300_799.0).contains(&t))
}

/// `2014-07-01T00:00:00Z` for whole epoch seconds (ISO 8601 UTC).
pub fn format_iso(t_s: f64) -> String {
    DateTime::from_timestamp(t_s as i64, 0)
        .map_or_else(|| t_s.to_string(), |t| t.format("%Y-%m-%dT%H:%M:%SZ").to_string())
}

/// A time for messages: ISO 8601 when it looks like epoch seconds, else seconds.
pub(crate) fn describe(t_s: f64) -> String {
    if looks_like_epoch(&[t_s]) {
        format_iso(t_s)
    } else {
        format!("{t_s} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_variants_agree() {
        let t = 1_404_172_800.0; // 2014-07-01T00:00:00Z
        for s in [
            "2014-07-01T00:00:00Z",
            "2014-07-01T00:00:00",
            "2014-07-01 00:00:00",
            "2014-07-01 00:00",
            "2014-07-01T02:00:00+02:00",
        ] {
            assert_eq!(parse_time(s), Some(t), "{s}");
        }
        assert_eq!(parse_time("2014-07-01T00:00:00.5Z"), Some(t + 0.5));
        assert_eq!(parse_time("1800"), Some(1800.0));
        assert_eq!(parse_time("inf"), None);
        assert_eq!(parse_time("2014-13-01T00:00:00Z"), None);
        assert_eq!(format_iso(t), "2014-07-01T00:00:00Z");
    }

    #[test]
    fn epoch_detection() {
        assert!(looks_like_epoch(&[1_404_172_800.0, 1_404_174_600.0]));
        assert!(!looks_like_epoch(&[0.0, 1800.0]));
        assert!(!looks_like_epoch(&[1_404_172_800.5]));
    }
}
