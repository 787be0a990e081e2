//! The Fundamental Friction Clutch state machine (docs/design/cone.md section 3): modes Slipping-,
//! Locked, Slipping+ and the decision between them at an instant.
//!
//! The mode is a discrete state: within a mode the friction sign is fixed and the right-hand side
//! is smooth (docs/design/numerics.md, "What works"). Simscape's virtual "Wait" state is the event
//! iteration that calls [`next_mode`] until the mode holds.

use crate::integrator::Transition;
use serde::{Deserialize, Serialize};

/// Mode of a friction clutch; the sign convention is that of the slip `w = w_follower - w_base`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ClutchMode {
    /// Slipping with `w < 0`: friction drives the follower forward.
    SlipNegative,
    Locked,
    /// Slipping with `w > 0`: friction holds the follower back.
    SlipPositive,
}

impl ClutchMode {
    /// The `mode` output: -1, 0, +1 (as Simscape's mode port).
    pub fn output(self) -> i32 {
        match self {
            ClutchMode::SlipNegative => -1,
            ClutchMode::Locked => 0,
            ClutchMode::SlipPositive => 1,
        }
    }

    /// Slip direction of a slipping mode (0 when locked).
    pub fn sign(self) -> f64 {
        f64::from(self.output())
    }

    pub fn name(self) -> &'static str {
        match self {
            ClutchMode::SlipNegative => "Slipping-",
            ClutchMode::Locked => "Locked",
            ClutchMode::SlipPositive => "Slipping+",
        }
    }

    /// The slipping mode for slip `w` (Slipping+ at exactly zero).
    pub fn slipping(w: f64) -> ClutchMode {
        if w < 0.0 {
            ClutchMode::SlipNegative
        } else {
            ClutchMode::SlipPositive
        }
    }
}

/// What the mode decision needs at an instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Slip `w_follower - w_base`.
    pub w: f64,
    /// Slip acceleration `dw/dt` in the current mode (zero when locked).
    pub w_dot: f64,
    /// Static friction limit `tau_S >= 0`: locked torque range `[-tau_S, tau_S]`.
    pub tau_s: f64,
    /// The clutch transmits friction torque (normal force and kinetic torque positive).
    pub engaged: bool,
    /// Torque on the follower that would keep the shafts locked.
    pub tau_req: f64,
}

/// One pass of the event iteration: the mode that holds at this instant given the current one,
/// or `None` if the current one holds.
///
/// - Locked unlocks when `tau_req` leaves `[-tau_S, tau_S]`: above it the follower lags
///   (Slipping-), below it it leads (Slipping+). **\[decision\]** It also unlocks when no
///   static friction is left (`tau_S = 0`, no normal force) even without torque to carry (into
///   Slipping+ then, at zero slip): a clutch is disengaged, engaged and slipping, or engaged
///   and locked (MathWorks, "How a Clutch Works", Simscape Driveline User's Guide), so
///   `locked` never shows with no normal force.
/// - Slipping that reached or passed `w = 0` (a located crossing; the slip there is a few ulp
///   on the far side, whatever `w_tol` is) locks when the clutch is engaged and
///   `|tau_req| <= tau_S`; otherwise it continues into the direction the torques drive it
///   (the opposite slip direction when `|tau_req| > tau_S`; no dwell).
/// - Slipping within `|w| <= w_tol` of zero locks under the same torque test when the slip is
///   not heading for zero in its mode (it would never cross). A slip heading for zero is left
///   to its located crossing. **\[decision\]** This keeps the lock time independent of where
///   the communication points fall (docs/design/numerics.md), at the price of locking up to
///   `w_tol / |w'|` later than at the first moment `|w| <= w_tol`.
pub fn next_mode(mode: ClutchMode, c: &Contact, w_tol: f64) -> Option<ClutchMode> {
    let holds = c.engaged && c.tau_req.abs() <= c.tau_s;
    let next = match mode {
        ClutchMode::Locked if c.tau_req > c.tau_s => ClutchMode::SlipNegative,
        ClutchMode::Locked if c.tau_req < -c.tau_s || c.tau_s <= 0.0 => ClutchMode::SlipPositive,
        ClutchMode::Locked => ClutchMode::Locked,
        slipping => {
            let at_zero = c.w * slipping.sign() <= 0.0;
            let heading_for_zero = c.w * c.w_dot < 0.0;
            if holds && (at_zero || (c.w.abs() <= w_tol && !heading_for_zero)) {
                ClutchMode::Locked
            } else if !at_zero {
                slipping
            } else {
                // At or past w = 0: the torques decide the direction; none acting keeps it.
                match c.tau_req {
                    t if t > 0.0 => ClutchMode::SlipNegative,
                    t if t < 0.0 => ClutchMode::SlipPositive,
                    _ if c.w != 0.0 => ClutchMode::slipping(c.w),
                    _ => slipping,
                }
            }
        }
    };
    (next != mode).then_some(next)
}

/// Names of the velocity band states, for the event log.
pub fn band_name(in_band: bool) -> &'static str {
    if in_band {
        "|w| within w_tol"
    } else {
        "|w| above w_tol"
    }
}

/// Decides the velocity band after the friction mode: within `w_tol` (a locked clutch counts
/// as within it). The change, if any, as a transition for the event log.
pub fn next_band(mode: ClutchMode, in_band: &mut bool, w: f64, w_tol: f64) -> Option<Transition> {
    let now = mode == ClutchMode::Locked || w.abs() <= w_tol;
    if now == *in_band {
        return None;
    }
    *in_band = now;
    Some(Transition {
        from: band_name(!now),
        to: band_name(now),
    })
}

/// Event indicators of a friction clutch in `mode`, written to `out` (non-negative while the
/// mode and `in_band` hold); returns how many. Locked: `tau_S -/+ tau_req`, negative once the
/// required torque leaves the static range; slipping: [`slipping_indicators`].
pub fn indicators(
    mode: ClutchMode,
    c: &Contact,
    w_tol: f64,
    in_band: bool,
    out: &mut [f64],
) -> usize {
    match mode {
        ClutchMode::Locked => {
            out[0] = c.tau_s - c.tau_req;
            out[1] = c.tau_s + c.tau_req;
            2
        }
        slipping => slipping_indicators(slipping, c, w_tol, in_band, out),
    }
}

/// Event indicators of a slipping clutch, written to `out` (non-negative while the slipping
/// mode and `in_band` hold); returns how many:
/// - `sign(mode) w`: the slip reaching zero;
/// - `w_tol - |w|` inside the band `|w| <= w_tol` (`in_band`), `|w| - w_tol` outside it: the
///   band is part of the discrete state, so that entering and leaving it are located;
/// - inside the band, `max(|tau_req| - tau_S, -w w')` when engaged (1 otherwise): negative
///   when the static limit holds and the slip is not heading for zero, the lock of
///   [`next_mode`] inside the band. It can turn negative inside a step once `tau_S` or `w'` vary (tables, temperature,
///   the shift linkage); with the band a discrete state each condition is a single crossing.
pub fn slipping_indicators(
    mode: ClutchMode,
    c: &Contact,
    w_tol: f64,
    in_band: bool,
    out: &mut [f64],
) -> usize {
    out[0] = mode.sign() * c.w;
    out[1] = if in_band {
        w_tol - c.w.abs()
    } else {
        c.w.abs() - w_tol
    };
    if !in_band {
        return 2;
    }
    // The layout depends on the discrete state only (the integrator compares indicators by
    // index); a disengaged clutch cannot lock, so its lock indicator holds a positive constant.
    out[2] = if c.engaged {
        (c.tau_req.abs() - c.tau_s).max(-c.w * c.w_dot)
    } else {
        1.0
    };
    3
}

#[cfg(test)]
mod tests {
    use super::ClutchMode::*;
    use super::*;

    /// A contact whose slip is heading away from zero (or standing still).
    fn contact(w: f64, tau_s: f64, tau_req: f64) -> Contact {
        Contact {
            w,
            w_dot: 0.0,
            tau_s,
            engaged: tau_s > 0.0,
            tau_req,
        }
    }

    #[test]
    fn locked_holds_inside_the_static_range_and_unlocks_outside() {
        assert_eq!(next_mode(Locked, &contact(0.0, 10.0, 9.9), 1e-3), None);
        assert_eq!(next_mode(Locked, &contact(0.0, 10.0, 10.0), 1e-3), None);
        assert_eq!(
            next_mode(Locked, &contact(0.0, 10.0, 10.1), 1e-3),
            Some(SlipNegative)
        );
        assert_eq!(
            next_mode(Locked, &contact(0.0, 10.0, -10.1), 1e-3),
            Some(SlipPositive)
        );
    }

    #[test]
    fn dropping_the_normal_force_unlocks_under_load() {
        assert_eq!(
            next_mode(Locked, &contact(0.0, 0.0, 1e-9), 1e-3),
            Some(SlipNegative)
        );
        assert_eq!(
            next_mode(Locked, &contact(0.0, 0.0, -1e-9), 1e-3),
            Some(SlipPositive)
        );
        // Disengaged without torque: not locked either (the slip stays zero).
        assert_eq!(
            next_mode(Locked, &contact(0.0, 0.0, 0.0), 1e-3),
            Some(SlipPositive)
        );
        assert_eq!(next_mode(SlipPositive, &contact(0.0, 0.0, 0.0), 1e-3), None);
    }

    #[test]
    fn slipping_locks_only_when_engaged_slow_and_within_the_limit() {
        assert_eq!(
            next_mode(SlipPositive, &contact(5e-4, 10.0, 3.0), 1e-3),
            Some(Locked)
        );
        assert_eq!(
            next_mode(SlipPositive, &contact(2e-3, 10.0, 3.0), 1e-3),
            None
        );
        let free = Contact {
            engaged: false,
            ..contact(5e-4, 10.0, 3.0)
        };
        assert_eq!(next_mode(SlipPositive, &free, 1e-3), None);
    }

    #[test]
    fn a_located_crossing_locks_whatever_w_tol_is() {
        // Slipping-, the located crossing leaves w a few ulp positive: far above w_tol = 1e-12.
        let at_crossing = Contact {
            w_dot: 390.0,
            ..contact(3e-11, 25.0, 4.4)
        };
        assert_eq!(next_mode(SlipNegative, &at_crossing, 1e-12), Some(Locked));
    }

    #[test]
    fn a_slip_heading_for_zero_is_left_to_its_crossing() {
        let approaching = Contact {
            w_dot: -390.0,
            ..contact(5e-4, 25.0, 4.4)
        };
        assert_eq!(next_mode(SlipPositive, &approaching, 1e-3), None);
    }

    #[test]
    fn band_indicators_agree_with_the_decision() {
        let g = |c: &Contact, in_band: bool| {
            let mut out = [0.0; 3];
            let n = slipping_indicators(SlipPositive, c, 1e-3, in_band, &mut out);
            out[..n].to_vec()
        };
        // In the band, holding, heading away from zero: the lock indicator is negative, and
        // next_mode locks.
        let away = Contact {
            w_dot: 10.0,
            ..contact(5e-4, 10.0, 3.0)
        };
        assert!(g(&away, true)[2] < 0.0);
        assert_eq!(next_mode(SlipPositive, &away, 1e-3), Some(Locked));
        // Beyond the static limit, or heading for zero: non-negative, and the mode holds.
        for c in [
            Contact {
                tau_req: 11.0,
                ..away
            },
            Contact {
                w_dot: -10.0,
                ..away
            },
        ] {
            assert!(g(&c, true)[2] >= 0.0, "{c:?}");
            assert_eq!(next_mode(SlipPositive, &c, 1e-3), None, "{c:?}");
        }
        // Outside the band: no lock indicator; disengaged: one that cannot fire.
        assert_eq!(g(&Contact { w: 2e-3, ..away }, false).len(), 2);
        let free = Contact {
            engaged: false,
            ..away
        };
        assert_eq!(
            g(&free, true),
            vec![g(&away, true)[0], g(&away, true)[1], 1.0]
        );
        // The band indicator is non-negative on its own side.
        assert!(g(&away, true)[1] > 0.0 && g(&Contact { w: 2e-3, ..away }, false)[1] > 0.0);
    }

    #[test]
    fn passing_zero_without_lock_reverses_without_dwell() {
        // docs/design/numerics.md F5: tau_req = -40 beyond tau_S = 6: Slipping- continues into
        // Slipping+.
        assert_eq!(
            next_mode(SlipNegative, &contact(1e-15, 6.0, -40.0), 1e-3),
            Some(SlipPositive)
        );
        // Disengaged, no torque: the direction of the slip decides.
        let free = contact(-1e-15, 0.0, 0.0);
        assert_eq!(next_mode(SlipPositive, &free, 1e-3), Some(SlipNegative));
    }
}
