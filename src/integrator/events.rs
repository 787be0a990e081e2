//! Event location on the dense output with the Illinois variant of regula falsi (Dowell and
//! Jarratt, BIT 11 (1971) 168-174).
//!
//! Convention: every indicator is **non-negative while the current mode holds**, and an event
//! is the first instant at which one becomes negative. The located time is the end of the final
//! bracket, where the indicator is strictly negative, so the event iteration there sees the
//! violated condition (a static limit exactly equal to the required torque still holds; one ulp
//! past it does not). Because an indicator at exactly zero still holds, an event that left the
//! state on a boundary (a slip that starts from zero on unlocking, a temperature just on a
//! breakpoint, a step that ends exactly where the static limit runs out) needs no special
//! arming: whatever happens next is seen. An indicator that is already negative at the step
//! start is not armed (the model chose its mode knowing it), so an inconsistency cannot loop.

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

    /// Appends one indicator.
    pub fn push(&mut self, value: f64) {
        self.values[self.len] = value;
        self.len += 1;
    }

    /// Appends indicators written by `write` into the free slots; it returns how many it wrote.
    pub fn extend(&mut self, write: impl FnOnce(&mut [f64]) -> usize) {
        self.len += write(&mut self.values[self.len..]);
    }
}

/// True when an indicator that held at the step start (`g0 >= 0`) is violated at its end.
fn crossed(g0: f64, g1: f64) -> bool {
    g0 >= 0.0 && g1 < 0.0
}

/// Location tolerance on time: about 100 ulp of the step's time scale, at least 1e-13 s.
pub fn time_tolerance(t: f64, h: f64) -> f64 {
    (100.0 * f64::EPSILON * (t.abs() + h.abs())).max(1e-13)
}

/// The earliest violation on `[t0, t1]`: `(indicator index, time)`, where the time is the end
/// of the final bracket, at which the indicator is already negative. `g` evaluates the
/// indicators at a time inside the step (on the dense output).
pub fn first_crossing(
    t0: f64,
    g0: &Indicators,
    t1: f64,
    g1: &Indicators,
    mut g: impl FnMut(f64) -> Indicators,
) -> Option<(usize, f64)> {
    let tol = time_tolerance(t0, t1 - t0);
    let n = g0.len.min(g1.len);
    let mut first: Option<(usize, f64)> = None;
    for i in 0..n {
        if !crossed(g0.values[i], g1.values[i]) {
            continue;
        }
        // A later violation cannot be the first: search only up to the earliest so far.
        let (end, g_end) = match first {
            Some((_, te)) => {
                let ge = g(te).values[i];
                if ge >= 0.0 {
                    continue;
                }
                (te, ge)
            }
            None => (t1, g1.values[i]),
        };
        let root = illinois(t0, g0.values[i], end, g_end, tol, |t| g(t).values[i]);
        first = Some((i, root));
    }
    first
}

/// Illinois root finding on a bracket with `fa >= 0` and `fb < 0`; returns a time with a
/// negative value, within `tol` of the first sign change.
fn illinois(
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    // Which end was kept last time: -1 = a kept, +1 = b kept, 0 = none yet.
    let mut kept = 0;
    // The last point was a step of a few ulp from an end (below).
    let mut stepped = false;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        let on_end = !(c > a && c < b);
        if on_end {
            // The secant falls on an end: the indicator is zero there to round-off. Where that
            // is because the root is there (a linear indicator, once its root is found), a step
            // of a few ulp from that end closes the bracket, where halving would take some 30
            // steps; where it is not (an indicator flat at that end), the step fails and the
            // next point halves the bracket, so that the bracket always shrinks.
            let mid = 0.5 * (a + b);
            let ulps = (4.0 * f64::EPSILON * a.abs().max(b.abs())).min(tol);
            c = match (stepped, c <= a, c >= b) {
                (false, true, _) => (a + ulps).min(mid),
                (false, _, true) => (b - ulps).max(mid),
                _ => mid,
            };
        }
        stepped = on_end && !stepped;
        let fc = f(c);
        if fc < 0.0 {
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
        assert!(g(t).values[0] < 0.0, "ends where the indicator is violated");
    }

    #[test]
    fn a_root_found_to_round_off_closes_its_bracket_at_once() {
        // A slip w(t) = 90 - 185 t: the secant lands on the root to round-off, on either side;
        // a step of a few ulp from there brackets it (before, the fallback halved the whole
        // interval some 30 times), and the time found is within a few ulp of the root.
        let mut evaluations = 0;
        let w = |t: f64| 90.0 - 185.0 * t;
        let g = |t: f64| Indicators::from_slice(&[w(t)]);
        let (_, t) = first_crossing(0.1, &g(0.1), 1.0, &g(1.0), |t| {
            evaluations += 1;
            g(t)
        })
        .unwrap();
        assert!((t - 90.0 / 185.0).abs() <= 8.0 * f64::EPSILON, "{t}");
        assert!(w(t) < 0.0);
        assert!(evaluations <= 4, "{evaluations} evaluations");
    }

    #[test]
    fn nonlinear_root_within_tolerance() {
        // cos(t) - t has its root at 0.739085133215160641655...
        let g = |t: f64| Indicators::from_slice(&[libm::cos(t) - t]);
        let (_, t) = first_crossing(0.0, &g(0.0), 2.0, &g(2.0), g).unwrap();
        assert!((t - 0.739_085_133_215_160_6).abs() < 2e-13, "{t}");
    }

    #[test]
    fn earliest_of_several_and_a_zero_start_that_holds() {
        let g = |t: f64| Indicators::from_slice(&[0.8 - t, 0.3 - t, t]);
        let (i, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert_eq!(
            i, 1,
            "the third indicator starts at zero and moves into its valid side"
        );
        assert!((t - 0.3).abs() < 1e-13);
    }

    #[test]
    fn zero_start_is_armed() {
        // Leaves zero upwards and comes back down within the step: a crossing at t = 0.5.
        let g = |t: f64| Indicators::from_slice(&[t * (0.5 - t)]);
        let (_, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert!((t - 0.5).abs() < 1e-13, "{t}");
    }

    #[test]
    fn a_zero_start_that_is_violated_at_once_is_an_event() {
        // Exactly on the boundary at the step start and going the wrong way (F3 when a step
        // ends exactly where the static limit runs out): located just after t0.
        let g = |t: f64| Indicators::from_slice(&[-t]);
        let (_, t) = first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).unwrap();
        assert!(t > 0.0 && t <= 1e-13, "{t}");
    }

    #[test]
    fn a_negative_start_is_not_armed() {
        let g = |t: f64| Indicators::from_slice(&[-1.0 - t]);
        assert!(first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).is_none());
    }

    #[test]
    fn no_crossing() {
        let g = |t: f64| Indicators::from_slice(&[1.0 + t]);
        assert!(first_crossing(0.0, &g(0.0), 1.0, &g(1.0), g).is_none());
    }
}
