//! How a Real value is written in a message (error, warning and log text).

use std::fmt;

/// A Real value as a message shows it: Rust's shortest round-trip digits for
/// `1e-4 <= |x| < 1e15` (and 0), exponent notation (`1e300`, `-2.5e-12`) outside that range.
///
/// `{}` on f64 never uses an exponent: a step refused at t = 1e300 s would print the time as a
/// 301-digit number, and 1e-300 with 299 zeros after the point. NaN and the infinities print as
/// Rust prints them (`NaN`, `inf`, `-inf`).
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let magnitude = self.0.abs();
        if !self.0.is_finite() || magnitude == 0.0 || (1e-4..1e15).contains(&magnitude) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    fn shown(x: f64) -> String {
        Num(x).to_string()
    }

    #[test]
    fn plain_digits_in_the_ordinary_range() {
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(-0.0), "-0");
        assert_eq!(shown(0.1), "0.1");
        assert_eq!(shown(1500.0), "1500");
        assert_eq!(shown(-0.3), "-0.3");
        assert_eq!(shown(1e-4), "0.0001");
        assert_eq!(shown(999_999_999_999_999.9), "999999999999999.9");
    }

    #[test]
    fn exponent_outside_the_ordinary_range() {
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-2.5e-12), "-2.5e-12");
        assert_eq!(shown(1e15), "1e15");
        assert_eq!(shown(9.9e-5), "9.9e-5");
        assert_eq!(shown(f64::MAX), "1.7976931348623157e308");
        assert_eq!(shown(5e-324), "5e-324");
    }

    #[test]
    fn not_a_number_and_infinities_as_rust_prints_them() {
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::INFINITY), "inf");
        assert_eq!(shown(f64::NEG_INFINITY), "-inf");
    }
}
