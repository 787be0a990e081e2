//! Event location: sign changes of event indicators, found on the dense output with the
//! Illinois variant of regula falsi (Dowell and Jarratt, BIT 11 (1971) 168-174).

use super::MAX_INDICATORS;

/// Event indicator values at one instant; only the first `len` are in use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indicators {
    pub values: [f64; MAX_INDICATORS],
    pub len: usize,
}

impl Indicators {
    pub const NONE: Indicators = Indicators {
        values: [0.0; MAX_INDICATORS],
        len: 0,
    };

    /// Indicators from a list of values (at most [`MAX_INDICATORS`]).
    pub fn from_slice(values: &[f64]) -> Indicators {
        let mut g = Indicators::NONE;
        g.values[..values.len()].copy_from_slice(values);
        g.len = values.len();
        g
    }
}

/// True when indicator `i` crossed zero between `g0` and `g1`. A crossing is armed only from
/// a nonzero value, so an indicator that starts a step at exactly zero (just after an event
/// that put it there) cannot fire again at once.
fn crossed(g0: f64, g1: f64) -> bool {
    g0 != 0.0 && (g1 == 0.0 || (g0 > 0.0) != (g1 > 0.0))
}

/// Location tolerance on time: about 100 ulp of the step's time scale, at least 1e-13 s.
pub fn time_tolerance(t: f64, h: f64) -> f64 {
    (100.0 * f64::EPSILON * (t.abs() + h.abs())).max(1e-13)
}

/// The earliest crossing on `[t0, t1]`: `(indicator index, time)`, where the time is the end
/// of the final bracket on which the indicator already has its new sign. `g` evaluates the
/// indicators at a time inside the step (on the dense output).
///
/// An indicator that is exactly zero at `t0` (an event just put the state there, for example
/// a speed that starts from zero on unlocking) is armed by its sign a little later, 100 times
/// the location tolerance (as SUNDIALS does after a root), so that a return through zero later
/// in the same step is still seen.
pub fn first_crossing(
    t0: f64,
    g0: &Indicators,
    t1: f64,
    g1: &Indicators,
    mut g: impl FnMut(f64) -> Indicators,
) -> Option<(usize, f64)> {
    let tol = time_tolerance(t0, t1 - t0);
    let n = g0.len.min(g1.len);
    let probe = if g0.values[..n].contains(&0.0) {
        let tp = t0 + (100.0 * tol).min(0.5 * (t1 - t0));
        Some((tp, g(tp)))
    } else {
        None
    };
    let mut first: Option<(usize, f64)> = None;
    for i in 0..n {
        let (ta, ga) = match probe {
            Some((tp, gp)) if g0.values[i] == 0.0 => (tp, gp.values[i]),
            _ => (t0, g0.values[i]),
        };
        if !crossed(ga, g1.values[i]) {
            continue;
        }
        let root = illinois(ta, ga, t1, g1.values[i], tol, |t| g(t).values[i]);
        if first.is_none_or(|(_, t)| root < t) {
            first = Some((i, root));
        }
    }
    first
}

/// Illinois root finding on a bracket with `fa` and `fb` of opposite sign (or `fb == 0`).
fn illinois(
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    if fb == 0.0 {
        return b;
    }
    // Which end was kept last time: -1 = a kept, +1 = b kept, 0 = none yet.
    let mut kept = 0;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if kept == -1 {
                fa *= 0.5;
            }
            kept = -1;
        } else {
            a = c;
            fa = fc;
            if kept == 1 {
                fb *= 0.5;
            }
            kept = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_root_is_exact() {
        let g = |t: f64| Indicators::from_slice(&[1.0 - 4.0 * t]);
        let (i, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert_eq!(i, 0);
        assert!((t - 0.25).abs() <= 1e-13);
        assert!(g(t).values[0] <= 0.0, "ends on the new side");
    }

    #[test]
    fn nonlinear_root_within_tolerance() {
        // cos(t) - t has its root at 0.739085133215160641655...
        let g = |t: f64| Indicators::from_slice(&[t.cos() - t]);
        let (_, t) = first_crossing(0.0, &g(0.0), 2.0, &g(2.0), g).unwrap();
        assert!((t - 0.739_085_133_215_160_6).abs() < 2e-13, "{t}");
    }

    #[test]
    fn earliest_of_several_and_unarmed_zero_start() {
        let g = |t: f64| Indicators::from_slice(&[0.8 - t, 0.3 - t, t]);
        let (i, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert_eq!(
            i, 1,
            "the third indicator starts at zero and moves away from it"
        );
        assert!((t - 0.3).abs() < 1e-13);
    }

    #[test]
    fn zero_start_is_armed_by_a_probe() {
        // Leaves zero upwards and comes back down within the step: a crossing at t = 0.5.
        let g = |t: f64| Indicators::from_slice(&[t * (0.5 - t)]);
        let (_, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert!((t - 0.5).abs() < 1e-13, "{t}");
    }

    #[test]
    fn no_crossing() {
        let g = |t: f64| Indicators::from_slice(&[1.0 + t]);
        assert!(first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).is_none());
    }
}
