//! Numbers in messages: [`Num`] prints an `f64` in the fewest digits that
//! read back as the same value (shortest round trip), in scientific
//! notation when its magnitude is very large or very small, so that a
//! message stays one short line whatever value it names (`1e300`, not 301
//! digits; `1e-300`, not 300 zeros). Every float in an error message goes
//! through it. A leaf: it depends on nothing in the crate.

use std::fmt;

/// Magnitudes from this one up print in scientific notation.
const LARGE: f64 = 1e6;
/// Nonzero magnitudes below this one print in scientific notation.
const SMALL: f64 = 1e-4;

/// An `f64` displayed for a message: `1800`, `0.0579`, `1e6`, `1.5e-7`,
/// `-0`, `NaN`, `inf`, `-inf`; the text parses back to the same `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x.is_finite() && a != 0.0 && !(SMALL..LARGE).contains(&a) {
            // `{:e}` is the shortest round trip in scientific notation.
            write!(f, "{x:e}")
        } else {
            // `{}` is the shortest round trip in positional notation.
            write!(f, "{x}")
        }
    }
}

/// `x` as [`Num`] prints it.
pub fn num(x: f64) -> String {
    Num(x).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short_and_read_back_exactly() {
        let cases = [
            (0.0, "0"),
            (-0.0, "-0"),
            (1800.0, "1800"),
            (0.0579, "0.0579"),
            (150.5, "150.5"),
            (999_999.0, "999999"),
            (1e6, "1e6"),
            (4e6, "4e6"),
            (1.234567e6, "1.234567e6"),
            (0.0001, "0.0001"),
            (0.00009, "9e-5"),
            (1e300, "1e300"),
            (1e-300, "1e-300"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
            (-1e308, "-1e308"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, text) in cases {
            assert_eq!(num(x), text);
            if x.is_finite() {
                let back: f64 = text.parse().unwrap();
                assert_eq!(back.to_bits(), x.to_bits(), "{text}");
            }
        }
    }

    #[test]
    fn every_magnitude_stays_short_and_round_trips() {
        // The longest shortest-round-trip mantissa has 17 digits; with the
        // sign, point, `e`, exponent sign and three digits that is 25.
        let mut x = 1e-320_f64;
        while x < 1e308 {
            for y in [x, -x * 1.000_000_000_000_2, x * 3.3] {
                let t = num(y);
                assert!(t.len() <= 25, "{t}");
                assert_eq!(t.parse::<f64>().unwrap().to_bits(), y.to_bits(), "{t}");
            }
            x *= 7.1;
        }
    }
}
