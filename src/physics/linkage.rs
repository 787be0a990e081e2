//! A massless shift linkage with viscous friction, driven by a force and stopped by one-sided
//! spring-damper stops (docs/design/cone.md section 7; the Dog Clutch's linkage of
//! docs/design/dog.md section 6 has the same form with more stops).
//!
//! Coordinates are along the engaging direction: `x_e = dir * x`, `v_e = dir * dx/dt`, and the
//! actuator force `f = dir * F_S`. The linkage has no mass, so its speed follows from the force
//! balance `b v_e = f - (stop forces)`. A stop at `at` is penetrated by `pen = x_e - at` (a
//! front stop, resisting engagement beyond it) or `pen = at - x_e` (a back stop); it pushes
//! with `F = max(0, k pen + c dpen/dt)` while `pen > 0`. With one stop in contact the balance is
//! linear in `v_e` and has the unique solution
//! `v_e = (f - s k pen) / (b + c)`, `F = (b k pen + s c f) / (b + c)`, where `s = +1` for a
//! front and `-1` for a back stop. The stop carries force exactly while `pen >= 0` and
//! `b k pen + s c f > 0`; both are event indicators, so the contact starts and ends at located
//! instants and the right-hand side is smooth in between. Stiffnesses must be positive. Stops must not overlap (at most one
//! in contact at a time), which holds for the clutches' stop layouts.
//!
//! Within one contact state and constant force the balance is a linear ODE in `x_e` with the
//! exact solution [`Trajectory`]. The models use that solution instead of
//! integrating `dx_e/dt = v_e(x_e)`: the linkage is then no stiff state for the integrator,
//! however stiff the stop (it relaxes at `lambda = k / (b + c)`, 909 1/s with the Cone's
//! defaults and 9.1e4 1/s with `k = 1e8` N/m, which would hold an explicit integrator to steps
//! of about `3 / lambda`), and its position has no truncation error.
//!
//! A [`Friction`] on the linkage (the Dog's tooth-tooth friction, docs/design/dog.md section 6)
//! adds the smooth Coulomb force `F tanh(v_e / v_threshold)` to the balance. The balance stays
//! monotone in `v_e`, so the speed is still unique ([`Linkage::velocity_with`], solved by
//! safeguarded Newton), and the stop carries force exactly while `pen >= 0` and `F = k pen + s c
//! v_e > 0` (this force grows with the penetration). There is no closed-form trajectory then: a
//! model integrates `dx_e/dt = v_e`.

/// Stops a linkage can have (the Dog's layout: back stop, blocking stop, end stop).
pub const MAX_STOPS: usize = 3;

/// Which way a stop resists the linkage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Resists motion beyond `at` in the engaging direction (a ring or end stop).
    Front,
    /// Resists motion behind `at` (the hard stop at the back of the linkage).
    Back,
}

/// A one-sided spring-damper stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    /// Position along the engaging direction where contact begins.
    pub at: f64,
    pub side: Side,
    /// Contact stiffness (N/m).
    pub k: f64,
    /// Contact damping (N.s/m).
    pub c: f64,
}

impl Stop {
    fn sign(&self) -> f64 {
        match self.side {
            Side::Front => 1.0,
            Side::Back => -1.0,
        }
    }

    /// Penetration into the stop, positive in contact.
    pub fn penetration(&self, x_e: f64) -> f64 {
        self.sign() * (x_e - self.at)
    }

    /// Force of the spring alone at `x_e` (a linkage held still against the stop).
    pub fn spring_force(&self, x_e: f64) -> f64 {
        self.k * self.penetration(x_e).max(0.0)
    }

    /// Numerator of the contact force, `b k pen + s c f`: the stop pushes while it is positive.
    fn force_numerator(&self, b: f64, x_e: f64, f: f64) -> f64 {
        b * self.k * self.penetration(x_e) + self.sign() * self.c * f
    }
}

/// Friction on the linkage opposing its motion: `force tanh(v_e / v_threshold)`, a Coulomb
/// force of magnitude `force` smoothed over `v_threshold`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// The Coulomb force (N), non-negative.
    pub force: f64,
    /// Smoothing speed (m/s), positive.
    pub v_threshold: f64,
}

impl Friction {
    /// No friction.
    pub const NONE: Friction = Friction {
        force: 0.0,
        v_threshold: 1.0,
    };

    /// The friction force at linkage speed `v_e`, positive against a positive speed.
    pub fn at(&self, v_e: f64) -> f64 {
        self.force * libm::tanh(v_e / self.v_threshold)
    }

    /// The root of `damping v + self.at(v) = drive` (increasing in `v`): exact without friction,
    /// otherwise by Newton's method from `guess` (or from the branch the drive is on), kept
    /// inside the bracket `(drive -+ force) / damping`.
    fn balance(&self, damping: f64, drive: f64, guess: Option<f64>) -> f64 {
        if self.force == 0.0 {
            return drive / damping;
        }
        let (force, vt) = (self.force, self.v_threshold);
        let (mut lo, mut hi) = ((drive - force) / damping, (drive + force) / damping);
        // Without a guess, start on the branch the drive is on: the linearisation at rest when
        // friction holds most of it, the sliding asymptote otherwise.
        let mut v = guess.filter(|g| *g > lo && *g < hi).unwrap_or_else(|| {
            if drive.abs() <= force {
                drive / (damping + force / vt)
            } else {
                (drive - force.copysign(drive)) / damping
            }
        });
        // Newton converges quadratically with an error after a step of about step^2 / vt
        // (the balance's curvature over its slope is at most of order 1 / vt): a step below
        // 1e-8 vt leaves an error of about 1e-16 vt.
        let done = 1e-8 * vt;
        for _ in 0..MAX_BALANCE_ITERATIONS {
            let th = libm::tanh(v / vt);
            let g = damping * v + force * th - drive;
            if g > 0.0 {
                hi = v;
            } else if g < 0.0 {
                lo = v;
            } else {
                return v;
            }
            let mut next = v - g / (damping + force / vt * (1.0 - th * th));
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - v).abs() <= done.max(4.0 * f64::EPSILON * v.abs()) {
                return next;
            }
            v = next;
        }
        v
    }
}

/// Newton iterations of the balance with friction; it converges in a handful, quadratically.
const MAX_BALANCE_ITERATIONS: usize = 60;

/// The linkage's exact motion in one contact state under a constant force: `x_e0 + v0 t` when
/// free, `x_e0 + (v0 / lambda) (1 - exp(-lambda t))` in contact. Plain data, so that a model
/// can keep it as part of its state and evaluate it anywhere in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    x_e0: f64,
    v0: f64,
    lambda: f64,
    /// `v0 / lambda`: the distance still to travel in contact.
    reach: f64,
}

impl Trajectory {
    /// A linkage at rest at 0 (a model without one).
    pub const REST: Trajectory = Trajectory::at_rest(0.0);

    /// A linkage at rest at `x_e0`.
    pub const fn at_rest(x_e0: f64) -> Trajectory {
        Trajectory {
            x_e0,
            v0: 0.0,
            lambda: 0.0,
            reach: 0.0,
        }
    }

    /// The position it starts from.
    pub fn start(&self) -> f64 {
        self.x_e0
    }

    /// Speed a time `dt` after the start: `v0 exp(-lambda dt)`.
    pub fn speed(&self, dt: f64) -> f64 {
        if self.lambda > 0.0 {
            self.v0 * libm::exp(-self.lambda * dt)
        } else {
            self.v0
        }
    }

    /// Position a time `dt` after the start.
    pub fn position(&self, dt: f64) -> f64 {
        if self.lambda > 0.0 {
            self.x_e0 - self.reach * libm::expm1(-self.lambda * dt)
        } else {
            self.x_e0 + self.v0 * dt
        }
    }
}

/// Which stop, if any, the linkage touches (is in contact with). Part of the model's discrete
/// state.
pub type Touching = Option<usize>;

/// A massless linkage with viscous friction `b > 0` and up to [`MAX_STOPS`] stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linkage {
    b: f64,
    stops: [Stop; MAX_STOPS],
    n: usize,
}

impl Linkage {
    /// A linkage with viscous coefficient `b` (must be positive: a massless linkage without
    /// friction has no defined speed) and the given stops.
    pub fn new(b: f64, stops: &[Stop]) -> Linkage {
        let mut all = [Stop {
            at: 0.0,
            side: Side::Front,
            k: 0.0,
            c: 0.0,
        }; MAX_STOPS];
        all[..stops.len()].copy_from_slice(stops);
        Linkage {
            b,
            stops: all,
            n: stops.len(),
        }
    }

    /// How many stops it has.
    pub fn stop_count(&self) -> usize {
        self.n
    }

    fn stops(&self) -> &[Stop] {
        &self.stops[..self.n]
    }

    /// Stop `i`, as given to [`Linkage::new`].
    pub fn stop(&self, i: usize) -> &Stop {
        &self.stops()[i]
    }

    /// The stop in contact at `x_e` under force `f`, decided from scratch.
    pub fn contact_at(&self, x_e: f64, f: f64) -> Touching {
        self.stops()
            .iter()
            .position(|s| s.penetration(x_e) >= 0.0 && s.force_numerator(self.b, x_e, f) > 0.0)
    }

    /// Linkage speed `v_e` in contact state `contact`.
    pub fn velocity(&self, contact: Touching, x_e: f64, f: f64) -> f64 {
        self.velocity_with(contact, x_e, f, Friction::NONE, None)
    }

    /// Linkage speed `v_e` in contact state `contact` with friction `friction`: the root of
    /// `(b + c) v_e + friction(v_e) = f - s k pen` (`c = k = 0` when free). `guess`, a speed
    /// near the root (the last solution along a trajectory), saves Newton iterations.
    pub fn velocity_with(
        &self,
        contact: Touching,
        x_e: f64,
        f: f64,
        friction: Friction,
        guess: Option<f64>,
    ) -> f64 {
        match contact {
            None => friction.balance(self.b, f, guess),
            Some(i) => {
                let s = &self.stops[i];
                friction.balance(self.b + s.c, f - s.sign() * s.k * s.penetration(x_e), guess)
            }
        }
    }

    /// Force of stop `i`, in contact, with the linkage at `x_e` moving at `v_e`:
    /// `k pen + s c v_e`.
    pub fn stop_force_at(&self, i: usize, x_e: f64, v_e: f64) -> f64 {
        let s = &self.stops[i];
        s.k * s.penetration(x_e) + s.sign() * s.c * v_e
    }

    /// The stop in contact at `x_e` under force `f` with friction, decided from scratch.
    pub fn contact_with(&self, x_e: f64, f: f64, friction: Friction) -> Touching {
        (0..self.n).find(|&i| {
            self.stops[i].penetration(x_e) >= 0.0 && {
                let v_e = self.velocity_with(Some(i), x_e, f, friction, None);
                self.stop_force_at(i, x_e, v_e) > 0.0
            }
        })
    }

    /// Event indicators of `contact` with the linkage at `x_e` moving at `v_e` (its speed in
    /// that contact state, with friction), as [`Linkage::indicators`]: free, for each stop
    /// `-pen + max(0, -s c v_e) / k`, where the stop would start to carry force (it does where
    /// `k pen + s c v_e = 0`); in contact `pen` and the stop force.
    pub fn indicators_at(&self, contact: Touching, x_e: f64, v_e: f64, out: &mut [f64]) -> usize {
        match contact {
            None => {
                for (o, s) in out.iter_mut().zip(self.stops()) {
                    *o = -s.penetration(x_e) + (-s.sign() * s.c * v_e).max(0.0) / s.k;
                }
                self.n
            }
            Some(i) => {
                out[0] = self.stops[i].penetration(x_e);
                out[1] = self.stop_force_at(i, x_e, v_e);
                2
            }
        }
    }

    /// The exact motion from `x_e0` in contact state `contact` under force `f`: speed `v0`
    /// there, relaxing at `lambda = k / (b + c)` of the stop in contact (0 when free).
    pub fn trajectory(&self, contact: Touching, x_e0: f64, f: f64) -> Trajectory {
        let v0 = self.velocity(contact, x_e0, f);
        let lambda = contact.map_or(0.0, |i| self.stops[i].k / (self.b + self.stops[i].c));
        Trajectory {
            x_e0,
            v0,
            lambda,
            reach: if lambda > 0.0 { v0 / lambda } else { 0.0 },
        }
    }

    /// Force of stop `i` on the linkage (its magnitude; zero unless it is in contact).
    pub fn stop_force(&self, contact: Touching, i: usize, x_e: f64, f: f64) -> f64 {
        if contact != Some(i) {
            return 0.0;
        }
        let s = &self.stops[i];
        s.force_numerator(self.b, x_e, f) / (self.b + s.c)
    }

    /// Event indicators of `contact`, written to `out`; returns how many. Each is non-negative
    /// while `contact` holds (the integrator's convention). Free: for each stop, the distance
    /// to where it would start to push, `-pen + max(0, -s c f) / (b k)` (a pulling force lets
    /// the stop carry force only beyond a penetration). In contact: `pen` and the force
    /// numerator.
    pub fn indicators(&self, contact: Touching, x_e: f64, f: f64, out: &mut [f64]) -> usize {
        match contact {
            None => {
                for (o, s) in out.iter_mut().zip(self.stops()) {
                    *o = -s.penetration(x_e) + (-s.sign() * s.c * f).max(0.0) / (self.b * s.k);
                }
                self.n
            }
            Some(i) => {
                let s = &self.stops[i];
                out[0] = s.penetration(x_e);
                out[1] = s.force_numerator(self.b, x_e, f);
                2
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Cone's layout with the interface defaults: ring stop at 3 mm, back stop at 0.
    fn cone() -> Linkage {
        Linkage::new(
            100.0,
            &[
                Stop {
                    at: 3e-3,
                    side: Side::Front,
                    k: 1e6,
                    c: 1000.0,
                },
                Stop {
                    at: 0.0,
                    side: Side::Back,
                    k: 1e6,
                    c: 1000.0,
                },
            ],
        )
    }

    #[test]
    fn free_linkage_moves_at_force_over_viscous_coefficient() {
        let l = cone();
        assert_eq!(l.contact_at(1e-3, 50.0), None);
        assert_eq!(l.velocity(None, 1e-3, 50.0), 0.5);
        assert_eq!(l.trajectory(None, 1e-3, 50.0).position(2.0), 1.001);
        assert_eq!(l.trajectory(None, 1e-3, 50.0).speed(2.0), 0.5);
    }

    #[test]
    fn exact_position_in_contact_solves_the_balance() {
        // pen(t) = pen_eq + (pen0 - pen_eq) exp(-lambda t), pen_eq = f / k.
        let l = cone();
        let (f, lambda): (f64, f64) = (80.0, 1e6 / 1100.0);
        let (pen0, pen_eq) = (1e-5, 80.0 / 1e6);
        for dt in [0.0_f64, 1e-4, 1e-3, 5e-3] {
            let pen = pen_eq + (pen0 - pen_eq) * libm::exp(-lambda * dt);
            let path = l.trajectory(Some(0), 3e-3 + pen0, f);
            let x = path.position(dt);
            assert!((x - (3e-3 + pen)).abs() < 1e-17, "dt {dt}: {x}");
            // Its speed is the balance's speed at that position.
            let v = l.velocity(Some(0), x, f);
            assert!((path.speed(dt) - v).abs() < 1e-12, "dt {dt}");
        }
    }

    #[test]
    fn contact_force_satisfies_the_force_balance() {
        // In contact: b v = f - F and F = k pen + c v (front stop), checked with the solution.
        let l = cone();
        let (x_e, f) = (3.05e-3, 80.0);
        assert_eq!(l.contact_at(x_e, f), Some(0));
        let v = l.velocity(Some(0), x_e, f);
        let force = l.stop_force(Some(0), 0, x_e, f);
        assert!((100.0 * v - (f - force)).abs() < 1e-12);
        assert!((force - (1e6 * 0.05e-3 + 1000.0 * v)).abs() < 1e-12);
        // At rest the contact force equals the actuator force.
        let pen = f / 1e6;
        assert!((l.stop_force(Some(0), 0, 3e-3 + pen, f) - f).abs() < 1e-12);
        assert!(l.velocity(Some(0), 3e-3 + pen, f).abs() < 1e-15);
    }

    #[test]
    fn a_pulled_contact_ends_when_the_stop_would_pull() {
        // Pulling back from a small penetration: the damper would need to pull, so the stop
        // lets go before the penetration reaches zero.
        let l = cone();
        let x_e = 3e-3 + 1e-6;
        assert_eq!(l.contact_at(x_e, -10.0), None);
        assert_eq!(l.contact_at(x_e, 10.0), Some(0));
    }

    #[test]
    fn back_stop_holds_against_a_pulling_force() {
        let l = cone();
        assert_eq!(l.contact_at(0.0, -100.0), Some(1));
        assert_eq!(l.contact_at(0.0, 0.0), None);
        // Equilibrium penetration -f/k behind the stop.
        let x_e = -100.0 / 1e6;
        assert!(l.velocity(Some(1), x_e, -100.0).abs() < 1e-15);
        assert!((l.stop_force(Some(1), 1, x_e, -100.0) - 100.0).abs() < 1e-9);
    }

    #[test]
    fn friction_balance_is_solved_and_agrees_without_friction() {
        let l = cone();
        let friction = Friction {
            force: 100.0,
            v_threshold: 0.01,
        };
        for (contact, x_e, f) in [
            (None, 1e-3, 50.0),
            (None, 1e-3, -150.0),
            (None, 1e-3, 1e-3),
            (Some(0), 3.05e-3, 80.0),
            (Some(0), 3.05e-3, -500.0),
            (Some(1), -1e-4, -300.0),
        ] {
            let v = l.velocity_with(contact, x_e, f, friction, None);
            // The balance b v + friction(v) = f - (stop force).
            let stop = contact.map_or(0.0, |i| l.stop(i).sign() * l.stop_force_at(i, x_e, v));
            let residual = 100.0 * v + friction.at(v) + stop - f;
            assert!(
                residual.abs() < 1e-10 * f.abs().max(1.0),
                "{contact:?} {f}: {residual}"
            );
            // Without friction: the closed form, and the same contact decisions.
            let exact = l.velocity(contact, x_e, f);
            assert_eq!(
                l.velocity_with(contact, x_e, f, Friction::NONE, None),
                exact
            );
            // A guess changes nothing but the work.
            let guessed = l.velocity_with(contact, x_e, f, friction, Some(0.9 * v + 1e-3));
            assert!(
                (guessed - v).abs() < 1e-13 * v.abs().max(0.01),
                "{guessed} {v}"
            );
            assert_eq!(l.contact_with(x_e, f, Friction::NONE), l.contact_at(x_e, f));
            let force = contact.map_or(0.0, |i| l.stop_force(contact, i, x_e, f));
            let with = contact.map_or(0.0, |i| l.stop_force_at(i, x_e, exact));
            assert!((force - with).abs() < 1e-9 * force.abs().max(1.0));
        }
        // Sliding: v -> (f - F) / b far beyond the smoothing speed.
        let v = l.velocity_with(None, 0.0, 300.0, friction, None);
        assert!((v - 2.0).abs() < 1e-12, "{v}");
    }

    #[test]
    fn friction_indicators_hold_until_the_stop_carries_force() {
        let l = cone();
        let friction = Friction {
            force: 20.0,
            v_threshold: 0.01,
        };
        let mut g = [0.0; 4];
        // Pulled back from a small penetration: free until k pen = c |v_free|.
        let v_free = l.velocity_with(None, 0.0, -50.0, friction, None);
        let pen = 1000.0 * -v_free / 1e6;
        l.indicators_at(None, 3e-3 + 0.9 * pen, v_free, &mut g);
        assert!(g[0] > 0.0);
        l.indicators_at(None, 3e-3 + 1.1 * pen, v_free, &mut g);
        assert!(g[0] < 0.0);
        assert_eq!(l.contact_with(3e-3 + 1.1 * pen, -50.0, friction), Some(0));
        assert_eq!(l.contact_with(3e-3 + 0.9 * pen, -50.0, friction), None);
    }

    #[test]
    fn indicators_change_sign_at_the_transitions() {
        let l = cone();
        let mut g = [0.0; 4];
        assert_eq!(l.indicators(None, 1e-3, 1.0, &mut g), 2);
        assert!(g[0] > 0.0 && g[1] > 0.0);
        assert_eq!(l.indicators(None, 4e-3, 1.0, &mut g), 2);
        assert!(g[0] < 0.0, "past the ring stop");
        assert_eq!(l.indicators(Some(0), 3.1e-3, 1.0, &mut g), 2);
        assert!(g[0] > 0.0 && g[1] > 0.0);
        // Free with a small penetration and a pull: holds until pen = c |f| / (b k).
        let pen = 1000.0 * 10.0 / (100.0 * 1e6);
        l.indicators(None, 3e-3 + 0.9 * pen, -10.0, &mut g);
        assert!(g[0] > 0.0);
        l.indicators(None, 3e-3 + 1.1 * pen, -10.0, &mut g);
        assert!(g[0] < 0.0);
        assert_eq!(l.contact_at(3e-3 + 1.1 * pen, -10.0), Some(0));
    }
}
