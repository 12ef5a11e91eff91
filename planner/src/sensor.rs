//! Sensor configurations (METHOD.md section 3): which operating gates are
//! observed after an interval flown at gate `a`.

use serde::{Deserialize, Serialize};

/// Where the wind is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    /// One anemometer at the hub: only the flown gate.
    Single,
    /// Sensors along the tether: every gate at or below the flown one.
    Multiple,
    /// A ground profiler: every gate.
    Remote,
}

crate::names::named!(Sensor, "sensor", "single, multiple or remote", [
    Single => "single",
    Multiple => "multiple",
    Remote => "remote",
]);

impl Sensor {
    /// Whether gate `i` is observed after flying gate `a`.
    #[inline]
    pub fn observes(self, a: usize, i: usize) -> bool {
        match self {
            Sensor::Single => i == a,
            Sensor::Multiple => i <= a,
            Sensor::Remote => true,
        }
    }

    /// Whether every gate is observed whatever the gate flown (then the
    /// forecast does not depend on it).
    #[inline]
    pub fn observes_every_gate(self) -> bool {
        matches!(self, Sensor::Remote)
    }

    /// The observed gate nearest to gate `i` after flying gate `a`
    /// (METHOD.md section 4; ties cannot occur for these sets).
    #[inline]
    pub fn nearest_observed(self, a: usize, i: usize) -> usize {
        match self {
            Sensor::Single => a,
            Sensor::Multiple => i.min(a),
            Sensor::Remote => i,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observation_sets() {
        let set = |s: Sensor, a: usize| (0..6).filter(|&i| s.observes(a, i)).collect::<Vec<_>>();
        assert_eq!(set(Sensor::Single, 3), vec![3]);
        assert_eq!(set(Sensor::Multiple, 3), vec![0, 1, 2, 3]);
        assert_eq!(set(Sensor::Remote, 3), vec![0, 1, 2, 3, 4, 5]);
        for s in Sensor::ALL {
            for a in 0..6 {
                for i in 0..6 {
                    let j = s.nearest_observed(a, i);
                    assert!(s.observes(a, j));
                    // no observed gate is strictly nearer
                    assert!((0..6).filter(|&k| s.observes(a, k)).all(|k| k.abs_diff(i) >= j.abs_diff(i)));
                }
            }
        }
        for s in Sensor::ALL {
            let every = (0..6).all(|a| (0..6).all(|i| s.observes(a, i)));
            assert_eq!(s.observes_every_gate(), every, "{s}");
        }
        assert_eq!("remote".parse::<Sensor>().unwrap(), Sensor::Remote);
        assert!("radar".parse::<Sensor>().is_err());
    }
}
