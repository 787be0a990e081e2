//! Teeth with backlash: the unilateral spring-damper contact law of docs/design/dog.md section 4
//! (after Modelica's `ElastoBacklash`) and its exact solution between regime changes.
//!
//! The relative angle `theta` (within the latched tooth gap) and relative speed `w` obey
//! `J_eff dw/dt = J_eff a - t`, where `J_eff = J_R J_H / (J_R + J_H)`, `a` is the relative
//! acceleration the external torques alone would give, and `t` the contact torque (the hub
//! receives `-t`). With `b` the half backlash, `sigma = sign(theta)` and the penetration
//! `eps = theta - sigma b` beyond the flank:
//!
//! ```text
//! |theta| <= b               free play:   t = 0
//! tc = k eps, td = C w       in contact:  t = 0                    if sigma (tc + td) <= 0 (no pulling)
//!                                          t = tc + min/max(tc, td) otherwise (damping limited)
//! ```
//!
//! so within contact there are three regimes, each linear in `(eps, w)`: the spring-damper
//! `t = k eps + C w`, the damping-limited `t = 2 k eps` (the damper may not exceed the spring),
//! and separated `t = 0`. In each regime the motion is a linear second-order ODE with constant
//! forcing, solved exactly ([`Motion`]); the regime boundaries are event indicators.
//!
//! Why exact: in contact the law is stiff (`k = 1e7` N.m/rad on 0.01 kg.m2 each side is about 7
//! kHz), which holds an explicit integrator to about 6.8e-5 s steps; docs/design/numerics.md
//! measured the exact piecewise solution at 0.03-0.13 us per doStep against 3-5 us for explicit RK.

use crate::integrator::Indicators;
use crate::integrator::events::{first_crossing, time_tolerance};
use crate::variables::Num;
use serde::{Deserialize, Serialize};

/// Contact regime of the relative motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Regime {
    /// `|theta| <= b`: the teeth are apart.
    FreePlay,
    /// Beyond a flank (`side` = sign of `theta`), spring and damper: `t = k eps + C w`.
    SpringDamper { side: Side },
    /// Beyond a flank, the damper limited to the spring: `t = 2 k eps`.
    Limited { side: Side },
    /// Beyond a flank but not pushing (the damper would pull): `t = 0`.
    Separated { side: Side },
}

/// Which flank: the positive one (`theta > b`) or the negative one (`theta < -b`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    Positive,
    Negative,
}

impl Side {
    fn sign(self) -> f64 {
        match self {
            Side::Positive => 1.0,
            Side::Negative => -1.0,
        }
    }
}

impl Regime {
    pub fn name(self) -> &'static str {
        match self {
            Regime::FreePlay => "teeth in free play",
            Regime::SpringDamper { .. } => "teeth in contact",
            Regime::Limited { .. } => "teeth in contact (damping limited)",
            Regime::Separated { .. } => "teeth separating",
        }
    }

    /// The teeth push on each other (the regime carries torque).
    pub fn in_contact(self) -> bool {
        matches!(self, Regime::SpringDamper { .. } | Regime::Limited { .. })
    }
}

/// The contact law: stiffness `k`, damping `c`, half backlash `b`, and the effective inertia of
/// the relative motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Backlash {
    pub k: f64,
    pub c: f64,
    pub b: f64,
    pub j_eff: f64,
}

/// The state of the relative motion: angle within the gap and speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Relative {
    pub theta: f64,
    pub w: f64,
}

impl Backlash {
    /// The regime at `s`, decided from scratch.
    pub fn regime_at(&self, s: Relative) -> Regime {
        if s.theta.abs() <= self.b {
            return Regime::FreePlay;
        }
        let side = if s.theta > 0.0 {
            Side::Positive
        } else {
            Side::Negative
        };
        let sigma = side.sign();
        let tc = sigma * self.k * (s.theta - sigma * self.b);
        let td = sigma * self.c * s.w;
        if tc + td <= 0.0 {
            Regime::Separated { side }
        } else if td >= tc {
            Regime::Limited { side }
        } else {
            Regime::SpringDamper { side }
        }
    }

    /// Penetration beyond the flank of `side`.
    fn eps(&self, side: Side, theta: f64) -> f64 {
        theta - side.sign() * self.b
    }

    /// Contact torque `t` in `regime` (the hub receives `-t`).
    pub fn torque(&self, regime: Regime, s: Relative) -> f64 {
        match regime {
            Regime::FreePlay | Regime::Separated { .. } => 0.0,
            Regime::SpringDamper { side } => self.k * self.eps(side, s.theta) + self.c * s.w,
            Regime::Limited { side } => 2.0 * self.k * self.eps(side, s.theta),
        }
    }

    /// Power dissipated by the damper in `regime`: its torque times the relative speed.
    pub fn damper_power(&self, regime: Regime, s: Relative) -> f64 {
        match regime {
            Regime::FreePlay | Regime::Separated { .. } => 0.0,
            Regime::SpringDamper { .. } => self.c * s.w * s.w,
            Regime::Limited { side } => self.k * self.eps(side, s.theta) * s.w,
        }
    }

    /// Energy stored in the teeth in `regime`: `k eps^2 / 2` while they push, else 0. A
    /// separation releases it (the massless contact lets go), so it counts as dissipated.
    pub fn potential(&self, regime: Regime, theta: f64) -> f64 {
        match regime {
            Regime::SpringDamper { side } | Regime::Limited { side } => {
                0.5 * self.k * self.eps(side, theta).powi(2)
            }
            Regime::FreePlay | Regime::Separated { .. } => 0.0,
        }
    }

    /// Event indicators of `regime`, non-negative while it holds; returns how many.
    pub fn indicators(&self, regime: Regime, s: Relative, out: &mut [f64]) -> usize {
        let values: &[f64] = match regime {
            Regime::FreePlay => &[self.b - s.theta, s.theta + self.b],
            Regime::SpringDamper { side } => {
                let (sigma, eps) = (side.sign(), self.eps(side, s.theta));
                &[
                    sigma * eps,
                    sigma * (self.k * eps + self.c * s.w),
                    sigma * (self.k * eps - self.c * s.w),
                ]
            }
            Regime::Limited { side } => {
                let (sigma, eps) = (side.sign(), self.eps(side, s.theta));
                &[sigma * eps, sigma * (self.c * s.w - self.k * eps)]
            }
            Regime::Separated { side } => {
                let (sigma, eps) = (side.sign(), self.eps(side, s.theta));
                &[sigma * eps, -sigma * (self.k * eps + self.c * s.w)]
            }
        };
        out[..values.len()].copy_from_slice(values);
        values.len()
    }

    /// The exact motion from `s0` in `regime` under the relative acceleration `a`.
    pub fn motion(&self, regime: Regime, s0: Relative, a: f64) -> Motion {
        match regime {
            Regime::FreePlay | Regime::Separated { .. } => Motion::Free { s0, a },
            Regime::SpringDamper { side } => self.oscillator(
                side,
                s0,
                a,
                self.c / (2.0 * self.j_eff),
                self.k / self.j_eff,
            ),
            Regime::Limited { side } => {
                self.oscillator(side, s0, a, 0.0, 2.0 * self.k / self.j_eff)
            }
        }
    }

    /// `eps'' + 2 beta eps' + omega2 eps = a` from `s0`, about the equilibrium `a / omega2`.
    fn oscillator(&self, side: Side, s0: Relative, a: f64, beta: f64, omega2: f64) -> Motion {
        let flank = side.sign() * self.b;
        let eps_eq = a / omega2;
        let (u0, v0) = (s0.theta - flank - eps_eq, s0.w);
        let omega = omega2.sqrt();
        // Within 1e-8 of critical damping the under- and overdamped forms lose their accuracy
        // (they divide by wd or by r1 - r2): the critical form is exact there.
        let kind = if (beta - omega).abs() <= 1e-8 * omega {
            Oscillation::Critical { d: v0 + beta * u0 }
        } else if beta < omega {
            let wd = (omega2 - beta * beta).sqrt();
            Oscillation::Under {
                wd,
                b_sin: (v0 + beta * u0) / wd,
                v_sin: -(omega2 * u0 + beta * v0) / wd,
            }
        } else {
            // u = c1 e^{r1 t} + c2 e^{r2 t}, with r1 = -omega2 / (beta + s) written without
            // cancellation.
            let s = (beta * beta - omega2).sqrt();
            let (r1, r2) = (-omega2 / (beta + s), -beta - s);
            let c1 = (v0 - r2 * u0) / (r1 - r2);
            Oscillation::Over {
                r1,
                r2,
                c1,
                c2: u0 - c1,
            }
        };
        Motion::Oscillator {
            origin: flank + eps_eq,
            u0,
            v0,
            beta,
            kind,
        }
    }
}

impl Backlash {
    /// Advances the relative motion by `dt` under the relative acceleration `a`, locating each
    /// regime change on the exact motion: the pieces are cut at the extrema of the regime's
    /// indicators ([`Motion::next_extremum`]), so that a sign change shows at a piece's end,
    /// and the change is then located by the Illinois method.
    ///
    /// Returns the energy dissipated (the damper work plus the energy the teeth held when they
    /// separated, from the balance `J_eff a dtheta - d(J_eff w^2 / 2) - d(potential)`), and the
    /// time (from the start) at which the bounce guard acted, if it did: after [`MAX_CHANGES`]
    /// regime changes the regime is re-decided at the end of each piece instead of located.
    /// `follower` follows each piece of the motion and hears of every regime change
    /// ([`Follower`]); a follower that ends the advance early leaves `s` and `regime` at that
    /// instant.
    pub fn advance(
        &self,
        regime: &mut Regime,
        s: &mut Relative,
        a: f64,
        dt: f64,
        mut follower: impl Follower,
    ) -> Result<(f64, Option<f64>), String> {
        let mut loss = 0.0;
        let mut elapsed = 0.0;
        let mut changes = 0;
        let mut guard = None;
        let mut pieces = 0;
        while elapsed < dt {
            pieces += 1;
            if pieces > MAX_PIECES {
                return Err(format!(
                    "the tooth contact needed more than {MAX_PIECES} pieces of exact motion \
                     within one step ({elapsed} s of {dt} s done): the communication step is \
                     far too long for the contact oscillation; use shorter steps",
                    elapsed = Num(elapsed),
                    dt = Num(dt)
                ));
            }
            let left = dt - elapsed;
            let m = self.motion(*regime, *s, a);
            if changes == MAX_CHANGES && guard.is_none() {
                guard = Some(elapsed);
            }
            // A regime whose indicators cannot reach zero any more (a decaying oscillation
            // far from its boundaries, the usual steady contact) runs to the end at once.
            // Every piece advances by at least the event location tolerance.
            let h = if self.settled(*regime, &m) {
                left
            } else {
                let least = time_tolerance(elapsed, left).min(left);
                left.min(self.monotone_span(*regime, &m)).max(least)
            };
            let g = |t: f64| {
                let mut ind = Indicators::NONE;
                ind.extend(|out| self.indicators(*regime, m.at(t), out));
                ind
            };
            // After the guard, only the start of a contact is still located (free play cannot
            // chatter), so that the teeth never pass through each other.
            let crossing = if guard.is_some() && *regime != Regime::FreePlay {
                None
            } else {
                first_crossing(0.0, &g(0.0), h, &g(h), g)
            };
            let end = crossing.map_or(h, |(_, te)| te);
            // The caller follows the piece; it may end the advance inside it.
            if let Some(stop) = follower.piece(elapsed, end, *regime, &m) {
                let next = m.at(stop);
                loss += self.loss(*regime, *s, next, a);
                *s = next;
                return Ok((loss, guard));
            }
            let next = m.at(end);
            loss += self.loss(*regime, *s, next, a);
            *s = next;
            // The last piece lands exactly on the end of the interval.
            elapsed = if end >= left { dt } else { elapsed + end };
            let to = self.regime_at(next);
            if crossing.is_some() || (guard.is_some() && to != *regime) {
                loss += self.potential(*regime, next.theta) - self.potential(to, next.theta);
                if to != *regime {
                    follower.changed(elapsed, *regime, to);
                }
                *regime = to;
                changes += 1;
            }
        }
        Ok((loss, guard))
    }

    /// The longest piece of `m` on which every indicator of `regime` is monotone: up to the
    /// first extremum of any of them, and at most an eighth of an oscillation period.
    fn monotone_span(&self, regime: Regime, m: &Motion) -> f64 {
        let mut g0 = [0.0; 3];
        let n = self.indicators(regime, Relative { theta: 0.0, w: 0.0 }, &mut g0);
        let (mut g_theta, mut g_w) = ([0.0; 3], [0.0; 3]);
        self.indicators(regime, Relative { theta: 1.0, w: 0.0 }, &mut g_theta);
        self.indicators(regime, Relative { theta: 0.0, w: 1.0 }, &mut g_w);
        // An eighth of the period caps the pieces of an oscillation. An extremum closer to the
        // start than a 1e-9 part of the motion's time scale is the one the piece starts at (it
        // was cut there), found again through round-off: skipped, so that every piece advances.
        let (eighth, scale) = match m {
            Motion::Oscillator { kind, beta, .. } => match kind {
                Oscillation::Under { wd, .. } => (std::f64::consts::FRAC_PI_4 / wd, 1.0 / wd),
                Oscillation::Over { r2, .. } => (f64::INFINITY, 1.0 / -r2),
                Oscillation::Critical { .. } => (f64::INFINITY, 1.0 / beta),
            },
            Motion::Free { s0, a } => (f64::INFINITY, (s0.w / a).abs()),
        };
        let after = 1e-9 * scale;
        (0..n).fold(eighth, |span, i| {
            span.min(m.next_extremum(g_theta[i] - g0[i], g_w[i] - g0[i], after))
        })
    }

    /// True when no indicator of `regime` can turn negative along the oscillation `m` for any
    /// time ahead: each indicator is linear in `(theta, w)`, and the oscillation's distance from
    /// its equilibrium is bounded by its initial amplitude (it only decays).
    fn settled(&self, regime: Regime, m: &Motion) -> bool {
        let Motion::Oscillator {
            origin,
            u0,
            v0,
            kind: Oscillation::Under { b_sin, v_sin, .. },
            ..
        } = *m
        else {
            return false;
        };
        let (u_max, v_max) = (libm::hypot(u0, b_sin), libm::hypot(v0, v_sin));
        let eval = |theta: f64, w: f64| {
            let mut g = [0.0; 3];
            let n = self.indicators(regime, Relative { theta, w }, &mut g);
            (g, n)
        };
        let (g_eq, n) = eval(origin, 0.0);
        let (g_theta, _) = eval(origin + 1.0, 0.0);
        let (g_w, _) = eval(origin, 1.0);
        (0..n).all(|i| {
            let reach = (g_theta[i] - g_eq[i]).abs() * u_max + (g_w[i] - g_eq[i]).abs() * v_max;
            g_eq[i] > reach
        })
    }

    /// Energy dissipated within one regime from `s0` to `s1`.
    fn loss(&self, regime: Regime, s0: Relative, s1: Relative, a: f64) -> f64 {
        self.j_eff * a * (s1.theta - s0.theta)
            - 0.5 * self.j_eff * (s1.w * s1.w - s0.w * s0.w)
            - (self.potential(regime, s1.theta) - self.potential(regime, s0.theta))
    }
}

/// What the caller of [`Backlash::advance`] does along the motion; `()` does nothing.
pub trait Follower {
    /// The motion follows `m` in `regime` for `h` from `at` (times from the start of the
    /// advance). `Some(stop)`, `0 <= stop <= h`, ends the advance at `at + stop` in `regime`:
    /// something outside the contact law happened there (the teeth were pulled apart).
    fn piece(&mut self, at: f64, h: f64, regime: Regime, m: &Motion) -> Option<f64> {
        let _ = (at, h, regime, m);
        None
    }

    /// The regime changed from `from` to `to` at `at`.
    fn changed(&mut self, at: f64, from: Regime, to: Regime);
}

impl Follower for () {
    fn changed(&mut self, _: f64, _: Regime, _: Regime) {}
}

/// Pieces of exact motion in one call of [`Backlash::advance`] before it gives up: each is at
/// least an eighth of a contact period unless the contact changes, so this is far beyond any
/// sensible step (40 s of undamped contact at 7 kHz), at a fraction of a second of work.
pub const MAX_PIECES: usize = 2_000_000;

/// Regime changes in one call of [`Backlash::advance`] before the bounce guard acts. Each
/// impact takes at least half a contact period, so only many short bounces in a long
/// communication step come near it.
pub const MAX_CHANGES: usize = 10_000;

/// How an oscillator regime moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Oscillation {
    /// `u = e^{-beta t} (u0 cos wd t + b_sin sin wd t)`, `v = e^{-beta t} (v0 cos + v_sin sin)`.
    Under { wd: f64, b_sin: f64, v_sin: f64 },
    /// `u = c1 e^{r1 t} + c2 e^{r2 t}`.
    Over { r1: f64, r2: f64, c1: f64, c2: f64 },
    /// Critical damping: `u = e^{-beta t} (u0 + d t)`, `v = e^{-beta t} (v0 - beta d t)`.
    Critical { d: f64 },
}

/// The exact relative motion within one regime, from its start. Plain data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// No contact torque: `theta = theta0 + w0 t + a t^2 / 2`.
    Free { s0: Relative, a: f64 },
    /// A linear oscillator about `origin` (the flank plus the static deflection).
    Oscillator {
        origin: f64,
        u0: f64,
        v0: f64,
        beta: f64,
        kind: Oscillation,
    },
}

impl Motion {
    /// The state a time `dt` after the start.
    pub fn at(&self, dt: f64) -> Relative {
        match *self {
            Motion::Free { s0, a } => Relative {
                theta: s0.theta + dt * (s0.w + 0.5 * a * dt),
                w: s0.w + a * dt,
            },
            Motion::Oscillator {
                origin,
                u0,
                v0,
                beta,
                kind,
            } => {
                let (u, v) = match kind {
                    Oscillation::Under { wd, b_sin, v_sin } => {
                        let decay = libm::exp(-beta * dt);
                        let (sin, cos) = libm::sincos(wd * dt);
                        (
                            decay * (u0 * cos + b_sin * sin),
                            decay * (v0 * cos + v_sin * sin),
                        )
                    }
                    Oscillation::Over { r1, r2, c1, c2 } => {
                        let (e1, e2) = (libm::exp(r1 * dt), libm::exp(r2 * dt));
                        (c1 * e1 + c2 * e2, r1 * c1 * e1 + r2 * c2 * e2)
                    }
                    Oscillation::Critical { d } => {
                        let decay = libm::exp(-beta * dt);
                        (decay * (u0 + d * dt), decay * (v0 - beta * d * dt))
                    }
                };
                Relative {
                    theta: origin + u,
                    w: v,
                }
            }
        }
    }

    /// The first time beyond `after` at which `c_theta theta + c_w w` has an extremum along
    /// this motion, or infinity: between extrema an indicator (affine in the state) is
    /// monotone, so its end values show whether it crossed zero.
    pub fn next_extremum(&self, c_theta: f64, c_w: f64, after: f64) -> f64 {
        let first_after = |t: f64| if t > after { t } else { f64::INFINITY };
        match *self {
            // g' = c_theta (w0 + a t) + c_w a.
            Motion::Free { s0, a } => first_after(-(c_theta * s0.w + c_w * a) / (c_theta * a)),
            Motion::Oscillator {
                u0, v0, beta, kind, ..
            } => match kind {
                Oscillation::Under { wd, b_sin, v_sin } => {
                    // g - g_eq = e^{-beta t} (p cos wd t + q sin wd t); g' = 0 where
                    // tan wd t = (wd q - beta p) / (beta q + wd p), every half period.
                    let (p, q) = (c_theta * u0 + c_w * v0, c_theta * b_sin + c_w * v_sin);
                    let phase = libm::atan2(wd * q - beta * p, beta * q + wd * p);
                    let t = phase.rem_euclid(std::f64::consts::PI) / wd;
                    if t > after {
                        t
                    } else {
                        t + std::f64::consts::PI / wd
                    }
                }
                Oscillation::Over { r1, r2, c1, c2 } => {
                    // g - g_eq = p e^{r1 t} + q e^{r2 t}: one extremum at most.
                    let (p, q) = ((c_theta + c_w * r1) * c1, (c_theta + c_w * r2) * c2);
                    first_after(libm::log(-q * r2 / (p * r1)) / (r1 - r2))
                }
                Oscillation::Critical { d } => {
                    // g - g_eq = e^{-beta t} (p + q t): its extremum at 1 / beta - p / q.
                    let (p, q) = (c_theta * u0 + c_w * v0, (c_theta - c_w * beta) * d);
                    first_after(1.0 / beta - p / q)
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/design/numerics.md D1/D2: J_R = J_H = 0.01 (J_eff = 0.005), k = 1e7, closing at 10
    /// rad/s on the positive flank, no external torques.
    fn impact(c: f64) -> (Backlash, Relative) {
        let law = Backlash {
            k: 1e7,
            c,
            b: 0.1,
            j_eff: 0.005,
        };
        (
            law,
            Relative {
                theta: 0.1,
                w: 10.0,
            },
        )
    }

    /// The state and regime `t` after the impact begins, through [`Backlash::advance`].
    fn after(law: &Backlash, s0: Relative, t: f64) -> (Regime, Relative) {
        // Just inside the flank, moving in: the regime of the impact.
        let mut regime = law.regime_at(Relative {
            theta: s0.theta + 1e-15,
            ..s0
        });
        let mut s = s0;
        let (_, guard) = law.advance(&mut regime, &mut s, 0.0, t, ()).unwrap();
        assert!(guard.is_none());
        (regime, s)
    }

    /// The time in `(0, hi)` at which `done` becomes true, by bisection of calls to `advance`.
    fn instant(
        law: &Backlash,
        s0: Relative,
        hi: f64,
        done: impl Fn(Regime, Relative) -> bool,
    ) -> f64 {
        let (mut lo, mut hi) = (0.0, hi);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            let (r, s) = after(law, s0, mid);
            if done(r, s) { hi = mid } else { lo = mid }
        }
        hi
    }

    /// Contact duration, rebound speed and deepest penetration of an impact from `s0`.
    fn follow(law: &Backlash, s0: Relative) -> (f64, f64, f64) {
        let duration = instant(law, s0, 1e-3, |r, _| r == Regime::FreePlay);
        let turn = instant(law, s0, duration, |_, s| s.w <= 0.0);
        let (_, out) = after(law, s0, duration);
        let (_, deepest) = after(law, s0, turn);
        (duration, out.w, deepest.theta - law.b)
    }

    #[test]
    fn d1_damped_tooth_impact() {
        let (law, s0) = impact(100.0);
        let (duration, w_out, max_eps) = follow(&law, s0);
        // docs/design/numerics.md D1 (values printed with 9-10 digits).
        assert!((duration - 7.198710668e-5).abs() < 1e-13, "{duration}");
        assert!((-w_out / 10.0 - 0.588190793).abs() < 1e-9, "{w_out}");
        // The deepest penetration: 1.7907671775e-4 rad, which scipy's DOP853 at rtol 1e-13
        // reproduces to 1e-16 (solve_ivp of the same law, event at w = 0). docs/design/numerics.md
        // prints 1.790767139e-4, 3.9e-12 rad (2e-8 relative) lower, presumably from a coarser
        // solve: checked against it to 1e-11.
        assert!((max_eps - 1.790_767_177_5e-4).abs() < 1e-14, "{max_eps}");
        assert!((max_eps - 1.790767139e-4).abs() < 1e-11, "{max_eps}");
    }

    #[test]
    fn d2_undamped_impact_is_elastic() {
        let (law, s0) = impact(0.0);
        let (duration, w_out, _) = follow(&law, s0);
        let expected = std::f64::consts::PI / (1e7_f64 / 0.005).sqrt();
        assert!((duration - 7.024814731e-5).abs() < 1e-13 && (duration - expected).abs() < 1e-15);
        assert!((w_out + 10.0).abs() < 1e-10, "rebound ratio 1: {w_out}");
    }

    #[test]
    fn d3_steady_deflection_under_load() {
        // tau_R = 100, tau_H = -100, J = 0.01 each: a = -100/0.01 - 100/0.01 = -2e4 rad/s^2,
        // pressing on the negative flank; the deflection settles at a J_eff / k = -1e-5 rad and
        // the hub torque -t at 100 N.m.
        let law = Backlash {
            k: 1e7,
            c: 100.0,
            b: 0.1,
            j_eff: 0.005,
        };
        let s0 = Relative {
            theta: -0.1 - 1e-6,
            w: 0.0,
        };
        let regime = law.regime_at(s0);
        assert_eq!(
            regime,
            Regime::SpringDamper {
                side: Side::Negative
            }
        );
        let settled = law.motion(regime, s0, -2e4).at(0.05);
        assert!(
            (settled.theta + 0.1 + 1e-5).abs() < 1e-15,
            "{}",
            settled.theta
        );
        assert!((-law.torque(regime, settled) - 100.0).abs() < 1e-8);
    }

    #[test]
    fn the_exact_motion_solves_its_ode() {
        // Central differences of the closed form against the ODE, for every kind of motion.
        let law = Backlash {
            k: 1e4,
            c: 30.0,
            b: 0.05,
            j_eff: 0.5,
        };
        for (c, regime) in [
            (
                30.0,
                Regime::SpringDamper {
                    side: Side::Positive,
                },
            ),
            (
                500.0,
                Regime::SpringDamper {
                    side: Side::Positive,
                },
            ),
            (
                30.0,
                Regime::Limited {
                    side: Side::Negative,
                },
            ),
            (30.0, Regime::FreePlay),
        ] {
            let law = Backlash { c, ..law };
            let s0 = Relative {
                theta: 0.08,
                w: -1.5,
            };
            let m = law.motion(regime, s0, 7.0);
            assert!((m.at(0.0).theta - s0.theta).abs() < 1e-15);
            let h = 1e-5;
            for t in [0.01, 0.1, 0.3] {
                let (sm, s, sp) = (m.at(t - h), m.at(t), m.at(t + h));
                let theta_dot = (sp.theta - sm.theta) / (2.0 * h);
                let w_dot = (sp.w - sm.w) / (2.0 * h);
                assert!(
                    (theta_dot - s.w).abs() < 1e-6 * (1.0 + s.w.abs()),
                    "{regime:?} t {t}"
                );
                let expected = 7.0 - law.torque(regime, s) / law.j_eff;
                assert!(
                    (w_dot - expected).abs() < 1e-4 * (1.0 + expected.abs()),
                    "{regime:?} t {t}"
                );
            }
        }
    }

    #[test]
    fn critical_damping_keeps_the_initial_speed() {
        // beta = omega exactly: C / (2 J_eff) = sqrt(k / J_eff) with k = 1e6, J_eff = 0.25.
        let law = Backlash {
            k: 1e6,
            c: 1000.0,
            b: 0.1,
            j_eff: 0.25,
        };
        let regime = Regime::SpringDamper {
            side: Side::Positive,
        };
        let s0 = Relative {
            theta: 0.1001,
            w: 0.5,
        };
        let m = law.motion(regime, s0, 3.0);
        assert!(matches!(
            m,
            Motion::Oscillator {
                kind: Oscillation::Critical { .. },
                ..
            }
        ));
        let start = m.at(0.0);
        assert!((start.theta - s0.theta).abs() < 1e-16 && (start.w - s0.w).abs() < 1e-15);
        // A hair off critical, the overdamped form agrees (to its own conditioning).
        let near = Backlash {
            c: 1000.0 * (1.0 + 1e-6),
            ..law
        };
        let (a, b) = (m.at(1e-3), near.motion(regime, s0, 3.0).at(1e-3));
        assert!(
            (a.theta - b.theta).abs() < 1e-9 && (a.w - b.w).abs() < 1e-6,
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn a_short_separation_inside_a_long_piece_is_found() {
        // Undamped contact swinging 1.05 times its static deflection around it: the contact
        // force dips below zero briefly each period. One call over two eighths of a period
        // must see the same separation as many short calls.
        let law = Backlash {
            k: 1e7,
            c: 1e-9,
            b: 0.1,
            j_eff: 0.005,
        };
        let a = -2e4; // pressing on the negative flank: static deflection 1e-5 rad
        let eq = -0.1 - 1e-5;
        let s0 = Relative {
            theta: eq + 1.05e-5,
            w: 0.0,
        };
        let period = 2.0 * std::f64::consts::PI / (1e7_f64 / 0.005).sqrt();
        let run = |pieces: usize| {
            let (mut r, mut s) = (law.regime_at(s0), s0);
            for _ in 0..pieces {
                law.advance(&mut r, &mut s, a, 0.6 * period / pieces as f64, ())
                    .unwrap();
            }
            (r, s)
        };
        let (one, many) = (run(1), run(2000));
        assert_eq!(one.0, many.0);
        assert!(
            (one.1.w - many.1.w).abs() < 1e-9 * (1.0 + many.1.w.abs()),
            "{one:?} {many:?}"
        );
        assert!((one.1.theta - many.1.theta).abs() < 1e-13);
    }
}
