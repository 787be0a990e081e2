//! Two rigid shafts joined by a clutch: the constraint torque that keeps them locked and the
//! momentum-conserving merge of their speeds.
//!
//! Base shaft (Cone: B, Dog: R) and follower shaft (Cone: F, Dog: H), with
//! `J_base w_base' = tau_base - tau` and `J_follower w_follower' = tau_follower + tau`, where
//! `tau` is the clutch torque on the follower (`docs/design/interface.md`, sign conventions).

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shafts {
    pub j_base: f64,
    pub j_follower: f64,
}

impl Shafts {
    /// Clutch torque on the follower that keeps the slip acceleration zero:
    /// `tau_req = (J_f tau_b - J_b tau_f) / (J_b + J_f)` (docs/design/cone.md section 3).
    pub fn required_torque(&self, tau_base: f64, tau_follower: f64) -> f64 {
        (self.j_follower * tau_base - self.j_base * tau_follower) / (self.j_base + self.j_follower)
    }

    /// Common acceleration of the locked shafts: `(tau_b + tau_f) / (J_b + J_f)`.
    pub fn locked_acceleration(&self, tau_base: f64, tau_follower: f64) -> f64 {
        (tau_base + tau_follower) / (self.j_base + self.j_follower)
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
                (tau_base - tau) / self.j_base,
                (tau_follower + tau) / self.j_follower,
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

#[cfg(test)]
mod tests {
    use super::*;

    const S: Shafts = Shafts {
        j_base: 0.05,
        j_follower: 0.2,
    };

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
}
