//! Two rigid shafts joined by a clutch: the constraint torque that keeps them locked and the
//! momentum-conserving merge of their speeds.
//!
//! Base shaft (Cone: B, Dog: R) and follower shaft (Cone: F, Dog: H), with
//! `J_base w_base' = tau_base - tau` and `J_follower w_follower' = tau_follower + tau`, where
//! `tau` is the clutch torque on the follower (`docs/design/interface.md`, sign conventions).

/// The two shafts' inertias.
///
/// The reciprocals of the inertias and of their sum are kept with them: the accelerations and
/// the required torque are taken at every evaluation of the right-hand side, the indicators
/// and the outputs, and a division costs several times a multiplication (its latency lay on
/// the path of a settled step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shafts {
    pub j_base: f64,
    pub j_follower: f64,
    inv_base: f64,
    inv_follower: f64,
    inv_total: f64,
}

impl Shafts {
    /// The shafts of inertias `j_base` and `j_follower` (positive, checked by the models).
    pub const fn new(j_base: f64, j_follower: f64) -> Shafts {
        Shafts {
            j_base,
            j_follower,
            inv_base: 1.0 / j_base,
            inv_follower: 1.0 / j_follower,
            inv_total: 1.0 / (j_base + j_follower),
        }
    }

    /// Clutch torque on the follower that keeps the slip acceleration zero:
    /// `tau_req = (J_f tau_b - J_b tau_f) / (J_b + J_f)` (docs/design/cone.md section 3).
    pub fn required_torque(&self, tau_base: f64, tau_follower: f64) -> f64 {
        (self.j_follower * tau_base - self.j_base * tau_follower) * self.inv_total
    }

    /// Common acceleration of the locked shafts: `(tau_b + tau_f) / (J_b + J_f)`.
    pub fn locked_acceleration(&self, tau_base: f64, tau_follower: f64) -> f64 {
        (tau_base + tau_follower) * self.inv_total
    }

    /// Accelerations `(base, follower)` with the clutch torque `tau` on the follower, or, when
    /// `locked`, the common acceleration of the locked shafts.
    pub fn accelerations(
        &self,
        locked: bool,
        tau_base: f64,
        tau_follower: f64,
        tau: f64,
    ) -> (f64, f64) {
        if locked {
            let a = self.locked_acceleration(tau_base, tau_follower);
            (a, a)
        } else {
            (
                (tau_base - tau) * self.inv_base,
                (tau_follower + tau) * self.inv_follower,
            )
        }
    }

    /// Slip acceleration `w'` (follower minus base) with the clutch torque `tau` on the follower.
    pub fn slip_acceleration(&self, tau_base: f64, tau_follower: f64, tau: f64) -> f64 {
        let (a_base, a_follower) = self.accelerations(false, tau_base, tau_follower, tau);
        a_follower - a_base
    }

    /// Merges the speeds `x[base]` and `x[follower]` of a state vector in place (perfectly
    /// inelastic, momentum conserved) and returns the energy dissipated ([`Shafts::merge`]).
    pub fn merge_at(&self, x: &mut [f64], base: usize, follower: usize) -> f64 {
        let (w, loss) = self.merge(x[base], x[follower]);
        (x[base], x[follower]) = (w, w);
        loss
    }

    /// Speed after a perfectly inelastic merge and the kinetic energy it dissipates:
    /// `w = (J_b w_b + J_f w_f) / (J_b + J_f)`, loss `J_b J_f / (J_b + J_f) (w_f - w_b)^2 / 2`.
    pub fn merge(&self, w_base: f64, w_follower: f64) -> (f64, f64) {
        let j = self.j_base + self.j_follower;
        let w = (self.j_base * w_base + self.j_follower * w_follower) / j;
        let slip = w_follower - w_base;
        (w, 0.5 * self.j_base * self.j_follower / j * slip * slip)
    }
}

/// The exact motion of the two shafts from a start state over an interval in which the
/// driving torques are held and the clutch torque on the follower is `tau0 - c w` (a constant
/// friction torque and viscous drag on the slip `w = w_follower - w_base`), or in which the
/// shafts are locked: the closed form that replaces numerical integration wherever a mode's
/// motion is this simple (docs/design/numerics.md, "Exact motion").
///
/// The slip obeys `w' = a - k w` with `k = c (1/J_b + 1/J_f)`, so that, with `w0'` the slip
/// acceleration at the start and `phi_n` the functions of exponential integrators
/// (`phi_1(z) = (e^z - 1)/z`, `phi_{n+1}(z) = (phi_n(z) - 1/n!)/z`):
/// `w(t) = w0 + w0' t phi_1(-k t)`, its integral `W1 = w0 t + w0' t^2 phi_2(-k t)` and
/// second integral `W2 = w0 t^2/2 + w0' t^3 phi_3(-k t)`. Each shaft adds the viscous part
/// `+-(c/J) W1` to its constant acceleration, and the dissipated energy is
/// `integral of -tau w = -tau0 W1 + c integral of w^2`, with
/// `integral of w^2 = w0^2 t + 2 w0 w0' t^2 phi_2(-k t) + w0'^2 t^3 2 (2 phi_3(-2 k t) - phi_3(-k t))`.
/// Written with `phi_n`, every term stays accurate as `k t` goes to 0 (no `1/k`); beyond
/// `k t = 1` the same integrals are taken about the slip's limit `a / k`, where they stay
/// accurate however stiff the drag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    w_base: f64,
    w_follower: f64,
    /// Accelerations of the shafts without the viscous part.
    a_base: f64,
    a_follower: f64,
    /// Viscous coefficient of each shaft's acceleration per unit slip (`c/J_b`, `-c/J_f`).
    v_base: f64,
    v_follower: f64,
    /// Slip, slip acceleration at the start, and the slip's decay rate `k`.
    w: f64,
    w_dot: f64,
    k: f64,
    tau0: f64,
    c: f64,
}

/// The state of a [`Motion`] a time `dt` after its start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionAt {
    pub w_base: f64,
    pub w_follower: f64,
    /// Angles turned since the start.
    pub dphi_base: f64,
    pub dphi_follower: f64,
    /// Energy dissipated in the clutch since the start.
    pub loss: f64,
}

impl Motion {
    /// Slipping with the clutch torque `tau0 - c w` on the follower.
    #[inline]
    pub fn slipping(
        shafts: &Shafts,
        tau_base: f64,
        tau_follower: f64,
        tau0: f64,
        c: f64,
        w_base: f64,
        w_follower: f64,
    ) -> Motion {
        let w = w_follower - w_base;
        let (a_base, a_follower) = shafts.accelerations(false, tau_base, tau_follower, tau0);
        let (v_base, v_follower) = (c * shafts.inv_base, -c * shafts.inv_follower);
        Motion {
            w_base,
            w_follower,
            a_base,
            a_follower,
            v_base,
            v_follower,
            w,
            w_dot: (a_follower + v_follower * w) - (a_base + v_base * w),
            k: v_base - v_follower,
            tau0,
            c,
        }
    }

    /// Locked: both shafts at the common acceleration, nothing dissipated.
    #[inline]
    pub fn locked(
        shafts: &Shafts,
        tau_base: f64,
        tau_follower: f64,
        w_base: f64,
        w_follower: f64,
    ) -> Motion {
        let a = shafts.locked_acceleration(tau_base, tau_follower);
        Motion {
            w_base,
            w_follower,
            a_base: a,
            a_follower: a,
            v_base: 0.0,
            v_follower: 0.0,
            w: 0.0,
            w_dot: 0.0,
            k: 0.0,
            tau0: 0.0,
            c: 0.0,
        }
    }

    /// The state `dt` after the start.
    #[inline]
    pub fn at(&self, dt: f64) -> MotionAt {
        if self.c == 0.0 {
            return self.at_without_drag(dt);
        }
        let (w1, w2, w_sq) = if self.k * dt > 1.0 {
            self.integrals_about_the_limit(dt)
        } else {
            self.integrals_from_the_start(dt)
        };
        let dt2 = dt * dt;
        let loss = -self.tau0 * w1 + self.c * w_sq;
        MotionAt {
            w_base: self.w_base + self.a_base * dt + self.v_base * w1,
            w_follower: self.w_follower + self.a_follower * dt + self.v_follower * w1,
            dphi_base: self.w_base * dt + 0.5 * self.a_base * dt2 + self.v_base * w2,
            dphi_follower: self.w_follower * dt
                + 0.5 * self.a_follower * dt2
                + self.v_follower * w2,
            loss,
        }
    }

    /// [`Motion::at`] without viscous drag (`c = 0`: locked, or slipping against a constant
    /// friction torque): constant accelerations, the same sums as the general form gives with
    /// `phi_2 = 1/2`, the viscous terms being zero (it rounds alike), in a fifth of its work.
    #[inline]
    fn at_without_drag(&self, dt: f64) -> MotionAt {
        let dt2 = dt * dt;
        let w1 = self.w * dt + self.w_dot * dt2 * 0.5;
        MotionAt {
            w_base: self.w_base + self.a_base * dt,
            w_follower: self.w_follower + self.a_follower * dt,
            dphi_base: self.w_base * dt + 0.5 * self.a_base * dt2,
            dphi_follower: self.w_follower * dt + 0.5 * self.a_follower * dt2,
            loss: -self.tau0 * w1,
        }
    }

    /// The slip's integral, second integral and the integral of its square over `[0, dt]`
    /// from the start: `W1 = w0 t + w0' t^2 phi_2`, `W2 = w0 t^2/2 + w0' t^3 phi_3`,
    /// `w0^2 t + 2 w0 w0' t^2 phi_2 + w0'^2 t^3 2 (2 phi_3(-2 k t) - phi_3)` (`phi_n` of
    /// `-k t`), accurate while `k t <= 1`: beyond, the terms grow apart from their sum (which
    /// tends to the limit's `w_inf t`), and their rounding with them.
    fn integrals_from_the_start(&self, dt: f64) -> (f64, f64, f64) {
        let z = -self.k * dt;
        let (p2, p3) = phi23(z);
        let (w0, w0_dot) = (self.w, self.w_dot);
        let dt2 = dt * dt;
        let w1 = w0 * dt + w0_dot * dt2 * p2;
        let w2 = 0.5 * w0 * dt2 + w0_dot * dt2 * dt * p3;
        // Only with drag (`at` takes the case without it on its own).
        let w_sq = {
            let (_, q3) = phi23(2.0 * z);
            w0 * w0 * dt
                + 2.0 * w0 * w0_dot * dt2 * p2
                + w0_dot * w0_dot * dt2 * dt * 2.0 * (2.0 * q3 - p3)
        };
        (w1, w2, w_sq)
    }

    /// The same integrals about the slip's limit `w_inf = a / k` (where `w' = a - k w` is
    /// zero), for `k t > 1`: `w = w_inf + d e^(-k t)` with `d = w0 - w_inf`, so `W1 = w_inf t +
    /// d E_k`, `W2 = w_inf t^2/2 + d (t - E_k)/k` and the square's integral `w_inf^2 t + 2 w_inf
    /// d E_k + d^2 E_2k`, with `E_k = (1 - e^(-k t))/k`: every term bounded by the limit's
    /// part, however stiff the drag.
    fn integrals_about_the_limit(&self, dt: f64) -> (f64, f64, f64) {
        let k = self.k;
        let w_inf = (self.a_follower - self.a_base) / k;
        let d = self.w - w_inf;
        let e1 = -libm::expm1(-k * dt) / k;
        let e2 = -libm::expm1(-2.0 * k * dt) / (2.0 * k);
        let w1 = w_inf * dt + d * e1;
        let w2 = 0.5 * w_inf * dt * dt + d * (dt - e1) / k;
        let w_sq = w_inf * w_inf * dt + 2.0 * w_inf * d * e1 + d * d * e2;
        (w1, w2, w_sq)
    }

    /// The time after the start at which the slip reaches `target`, if it does: `w0 + w0' E =
    /// target` with `E = t phi_1(-k t) = (1 - e^(-k t))/k`, so `t = -ln(1 - k r)/k` for
    /// `r = (target - w0)/w0'` (`t = r` without drag); `None` when the slip moves away from
    /// `target` or, with drag, tends to a limit before reaching it.
    pub fn slip_reaches(&self, target: f64) -> Option<f64> {
        let r = (target - self.w) / self.w_dot;
        // Also refuses a NaN ratio (no slip acceleration, already at the target).
        if r.is_nan() || r <= 0.0 {
            return None;
        }
        if self.k == 0.0 {
            return Some(r);
        }
        let kr = self.k * r;
        (kr < 1.0).then(|| -libm::log1p(-kr) / self.k)
    }
}

/// `(phi_2(z), phi_3(z))` for `z <= 0`: the Taylor series `phi_n(z) = sum_j z^j / (j + n)!`
/// for small `|z|` (where the recurrence would cancel), the recurrence from
/// `phi_1 = expm1(z)/z` beyond (at `|z| >= 0.5` it loses at most a factor of about 24 in
/// relative accuracy).
fn phi23(z: f64) -> (f64, f64) {
    if z == 0.0 {
        return (0.5, 1.0 / 6.0);
    }
    if z.abs() < 0.5 {
        // phi_n(z) n! = 1 + z/(n+1) (1 + z/(n+2) (1 + ...)), 16 terms: |z|^16 / 16! < 1e-18.
        let series = |n: f64| {
            let mut sum = 1.0;
            for j in (1..16).rev() {
                sum = 1.0 + z / (n + f64::from(j)) * sum;
            }
            sum
        };
        return (series(2.0) / 2.0, series(3.0) / 6.0);
    }
    let p1 = libm::expm1(z) / z;
    let p2 = (p1 - 1.0) / z;
    (p2, (p2 - 0.5) / z)
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Shafts = Shafts::new(0.05, 0.2);

    #[test]
    fn required_torque_gives_equal_accelerations() {
        let (tb, tf) = (5.0, -2.0);
        let tau = S.required_torque(tb, tf);
        assert!(
            (tau - 4.4).abs() < 1e-12,
            "docs/design/numerics.md F1: tau = 4.4 N.m"
        );
        let ab = (tb - tau) / S.j_base;
        let af = (tf + tau) / S.j_follower;
        assert!((ab - af).abs() < 1e-12);
        assert!((ab - S.locked_acceleration(tb, tf)).abs() < 1e-12);
    }

    #[test]
    fn merge_conserves_momentum_and_reports_the_energy_lost() {
        let (wb, wf) = (100.0, 10.0);
        let (w, loss) = S.merge(wb, wf);
        let l0 = S.j_base * wb + S.j_follower * wf;
        assert!((S.j_base * w + S.j_follower * w - l0).abs() < 1e-12);
        let ke = |b: f64, f: f64| 0.5 * (S.j_base * b * b + S.j_follower * f * f);
        assert!((ke(wb, wf) - ke(w, w) - loss).abs() < 1e-9);
    }

    /// A slipping motion with drag: `k = c (1/J_b + 1/J_f) = 0.5 (20 + 5) = 12.5 /s`.
    fn dragged() -> (Motion, [f64; 4]) {
        let (tau_b, tau_f, tau0, c) = (5.0, -2.0, -3.0, 0.5);
        let m = Motion::slipping(&S, tau_b, tau_f, tau0, c, 100.0, 10.0);
        (m, [tau_b, tau_f, tau0, c])
    }

    #[test]
    fn motion_without_drag_is_constant_acceleration() {
        let (tau_b, tau_f, tau0) = (5.0, -2.0, -3.0);
        let m = Motion::slipping(&S, tau_b, tau_f, tau0, 0.0, 10.0, 100.0);
        let t = 0.37;
        let (a_b, a_f) = ((tau_b - tau0) / S.j_base, (tau_f + tau0) / S.j_follower);
        let at = m.at(t);
        assert!((at.w_base - (10.0 + a_b * t)).abs() < 1e-12);
        assert!((at.w_follower - (100.0 + a_f * t)).abs() < 1e-12);
        assert!((at.dphi_base - (10.0 * t + 0.5 * a_b * t * t)).abs() < 1e-12);
        assert!((at.dphi_follower - (100.0 * t + 0.5 * a_f * t * t)).abs() < 1e-12);
        // Dissipation -tau0 times the integral of the slip, w = 90 + (a_f - a_b) t.
        let slip_integral = 90.0 * t + 0.5 * (a_f - a_b) * t * t;
        assert!((at.loss - (-tau0 * slip_integral)).abs() < 1e-9);
        // The slip closes at a_f - a_b = -185 rad/s^2 and reaches zero at 90 / 185 s.
        let t0 = m.slip_reaches(0.0).expect("the slip closes");
        assert!((t0 - 90.0 / (a_b - a_f)).abs() < 1e-12);
    }

    #[test]
    fn motion_with_drag_satisfies_its_differential_equations() {
        // Central differences of the closed form against the right-hand side of
        // J_b w_b' = tau_b - tau, J_f w_f' = tau_f + tau, tau = tau0 - c w, phi' = w,
        // E' = -tau w, over k t from 1e-5 to 10 (the series and the recurrence of phi_n).
        let (m, [tau_b, tau_f, tau0, c]) = dragged();
        for t in [1e-6_f64, 1e-3, 0.02, 0.039, 0.041, 0.1, 0.8] {
            let d = (0.1 * t).min(1e-5);
            let (lo, hi, at) = (m.at(t - d), m.at(t + d), m.at(t));
            let rate = |f: fn(&MotionAt) -> f64| (f(&hi) - f(&lo)) / (2.0 * d);
            let w = at.w_follower - at.w_base;
            let tau = tau0 - c * w;
            let close = |what: &str, got: f64, want: f64| {
                assert!(
                    (got - want).abs() <= 1e-6 * (1.0 + want.abs()),
                    "t = {t}: {what} {got} vs {want}"
                );
            };
            close("w_b'", rate(|a| a.w_base), (tau_b - tau) / S.j_base);
            close("w_f'", rate(|a| a.w_follower), (tau_f + tau) / S.j_follower);
            close("phi_b'", rate(|a| a.dphi_base), at.w_base);
            close("phi_f'", rate(|a| a.dphi_follower), at.w_follower);
            close("E'", rate(|a| a.loss), -tau * w);
        }
    }

    #[test]
    fn motion_with_drag_balances_energy_and_tends_to_its_limit() {
        let (m, [tau_b, tau_f, ..]) = dragged();
        let ke = |b: f64, f: f64| 0.5 * (S.j_base * b * b + S.j_follower * f * f);
        for t in [1e-4, 0.05, 1.0, 3.0] {
            let at = m.at(t);
            // Work of the held torques minus the change of kinetic energy.
            let work = tau_b * at.dphi_base + tau_f * at.dphi_follower;
            let lost = work - (ke(at.w_base, at.w_follower) - ke(100.0, 10.0));
            assert!(
                (at.loss - lost).abs() < 1e-9 * (1.0 + lost.abs()),
                "t = {t}"
            );
        }
        // w' = a - k w with a = (tau_f + tau0)/J_f - (tau_b - tau0)/J_b = -185, k = 12.5.
        let at = m.at(5.0);
        assert!((at.w_follower - at.w_base - (-185.0 / 12.5)).abs() < 1e-9);
        // Far beyond the time constant (k t = 1e7), still finite and at the limit.
        let at = m.at(1e6);
        assert!((at.w_follower - at.w_base - (-14.8)).abs() < 1e-6);
        // The slip (from -90) reaches a target on its way to the limit, never the limit or
        // beyond.
        let t = m.slip_reaches(-20.0).expect("between start and limit");
        let at = m.at(t);
        assert!((at.w_follower - at.w_base + 20.0).abs() < 1e-9);
        assert_eq!(m.slip_reaches(-10.0), None, "beyond the limit");
        assert_eq!(m.slip_reaches(-100.0), None, "behind the start");
    }

    #[test]
    fn stiff_drag_dissipates_at_the_steady_rate_after_its_transient() {
        // c = 1e9 N.m.s/rad: k = c (1/J_b + 1/J_f) = 2.5e10 /s. Held torques drive the slip to
        // w_inf = a / k, where the clutch torque tau0 - c w_inf leaves no slip acceleration,
        // and from then on (k t = 2.5e7 here) the dissipation is -tau w_inf at that torque.
        let (tau_b, tau_f, tau0, c) = (1e7, -2.0, -3.0, 1e9);
        let m = Motion::slipping(&S, tau_b, tau_f, tau0, c, 100.0, 10.0);
        let a = (tau_f + tau0) / S.j_follower - (tau_b - tau0) / S.j_base;
        let w_inf = a / (c * (1.0 / S.j_base + 1.0 / S.j_follower));
        let rate = -(tau0 - c * w_inf) * w_inf;
        let (early, late) = (m.at(1e-3), m.at(2e-3));
        let slip = late.w_follower - late.w_base;
        // The slip is the difference of speeds of some 1e5 rad/s: exact to their round-off.
        let round_off = 4.0 * f64::EPSILON * late.w_base.abs().max(late.w_follower.abs());
        assert!((slip - w_inf).abs() <= round_off, "{slip} vs {w_inf}");
        let loss = late.loss - early.loss;
        assert!(
            rate > 0.0 && (loss - rate * 1e-3).abs() <= 1e-9 * rate * 1e-3,
            "{loss}"
        );
        // Both forms agree where they meet (k t = 1).
        let m = dragged().0;
        let t = 1.0 / 12.5;
        let (a1, a2) = (
            m.integrals_from_the_start(t),
            m.integrals_about_the_limit(t),
        );
        for (x, y) in [(a1.0, a2.0), (a1.1, a2.1), (a1.2, a2.2)] {
            assert!((x - y).abs() <= 1e-12 * x.abs(), "{x} vs {y}");
        }
    }

    #[test]
    fn phi_functions_join_between_series_and_recurrence() {
        // Either side of |z| = 0.5, against 30-digit values (mpmath, from expm1).
        let close = |(p2, p3): (f64, f64), want: (f64, f64)| {
            assert!(
                (p2 - want.0).abs() < 1e-15 && (p3 - want.1).abs() < 1e-15,
                "{p2} {p3}"
            );
        };
        close(
            phi23(-0.499_999_9),
            (0.426_122_651_911_853_4, 0.147_754_725_727_238_3),
        );
        close(
            phi23(-0.5),
            (0.426_122_638_850_533_7, 0.147_754_722_298_932_6),
        );
        // phi_2(-1) = 1/e, phi_3(-1) = (1/e - 1/2)/(-1).
        let (p2, p3) = phi23(-1.0);
        let e = std::f64::consts::E;
        assert!((p2 - 1.0 / e).abs() < 1e-15);
        assert!((p3 - (0.5 - 1.0 / e)).abs() < 1e-15);
        // phi_2(-0.1) and phi_3(-0.1) to 30 digits (mpmath, from expm1).
        let (p2, p3) = phi23(-0.1);
        assert!((p2 - 0.483_741_803_595_957_3).abs() < 1e-15, "{p2}");
        assert!((p3 - 0.162_581_964_040_426_8).abs() < 1e-15, "{p3}");
    }
}
