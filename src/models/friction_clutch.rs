//! The event iteration of a friction clutch with other discrete state (linkage contact, table
//! intervals, lever regions...), shared by the Cone and the Dog's friction clutch
//! approximation: first the model's own discrete state, then the friction mode of
//! [`crate::physics::friction`], then the velocity band; the linkage's exact trajectory starts
//! anew after any change.

use crate::integrator::{StepError, Transition};
use crate::physics::friction::{self, ClutchMode, Contact};
use crate::physics::shafts::{Motion, Shafts};

/// The state layout of the models whose motion [`follow`] gives (the Cone, the Dog's two-mode
/// and friction-approximation models; each asserts it): `[phi_base, phi_follower, w_base,
/// w_follower, E_loss]`, then the temperature where there is a thermal mass.
pub const SHAFT_STATE: (usize, usize, usize, usize, usize, usize) = (0, 1, 2, 3, 4, 5);
use crate::variables::Num;

use super::shared::HeldInputs;

/// What a friction clutch model provides to the shared event iteration.
pub trait FrictionClutch<const N: usize>: HeldInputs<N> {
    /// The parts of the model's own discrete state. [`FrictionClutch::next_discrete`] changes
    /// one part per call, each decided from scratch after the parts it depends on, so this
    /// many calls plus one that changes nothing settle them ([`settle_discrete`]).
    const DISCRETE_PARTS: usize;
    /// Decides the first part of the model's own discrete state that does not hold at `(t, x)`.
    fn next_discrete(&mut self, t: f64, x: &[f64; N]) -> Result<Option<Transition>, StepError>;
    /// What the friction mode decision needs at `(t, x)`.
    fn contact(&self, t: f64, x: &[f64; N]) -> Contact;
    /// Enters friction mode `to` (merging the speeds on lock).
    fn switch(&mut self, to: Option<ClutchMode>, x: &mut [f64; N]) -> Option<Transition>;
    /// The friction mode, and the velocity band flag to decide.
    fn friction_state(&mut self) -> (ClutchMode, &mut bool);
    /// The slip `w_follower - w_base` and the velocity tolerance.
    fn slip(&self, x: &[f64; N]) -> (f64, f64);
}

/// Decides the velocity band after the friction mode ([`friction::next_band`]).
fn band<C: FrictionClutch<N>, const N: usize>(c: &mut C, x: &[f64; N]) -> Option<Transition> {
    let (w, w_tol) = c.slip(x);
    let (mode, in_band) = c.friction_state();
    friction::next_band(mode, in_band, w, w_tol)
}

/// One pass of the event iteration ([`crate::integrator::Hybrid::next_mode`]).
pub fn next_mode<C: FrictionClutch<N>, const N: usize>(
    c: &mut C,
    t: f64,
    x: &mut [f64; N],
) -> Result<Option<Transition>, StepError> {
    // Where the linkage is now, on the trajectory of the mode before any change.
    let x_e = c.x_e(t);
    let change = match c.next_discrete(t, x)? {
        Some(change) => Some(change),
        None => {
            let contact = c.contact(t, x);
            let (mode, _) = c.friction_state();
            let (_, w_tol) = c.slip(x);
            let to = friction::next_mode(mode, &contact, w_tol);
            c.switch(to, x).or_else(|| band(c, x))
        }
    };
    if change.is_some() {
        c.restart_linkage(t, x_e);
    }
    Ok(change)
}

/// Decides the model's own discrete state at `(t, x)` silently, part after part, within
/// [`FrictionClutch::DISCRETE_PARTS`] changes; a table error (`extrapolation_method = Error`)
/// is returned, and so is a state that keeps changing (which the parts' order rules out).
pub fn settle_discrete<C: FrictionClutch<N>, const N: usize>(
    c: &mut C,
    t: f64,
    x: &[f64; N],
) -> Result<(), StepError> {
    for _ in 0..=C::DISCRETE_PARTS {
        if c.next_discrete(t, x)?.is_none() {
            return Ok(());
        }
    }
    Err(StepError::new(format!(
        "at t = {t}: the discrete state still changed after {} changes, one per part of it",
        C::DISCRETE_PARTS + 1,
        t = Num(t)
    )))
}

/// The chatter guard ([`crate::integrator::Hybrid::settle`]): the slip keeps returning to
/// zero, so decide as at a located crossing (slip taken as zero): an engaged clutch within its
/// static limit locks, otherwise the slip continues the way the torques drive it. The other
/// parts of the discrete state follow the state as usual ([`settle_discrete`]); where that
/// fails (the state has left a table with `extrapolation_method = Error` at the instant the
/// guard acts), the step fails with the table's message, as it does wherever else the
/// argument leaves such a table.
pub fn settle<C: FrictionClutch<N>, const N: usize>(
    c: &mut C,
    t: f64,
    x: &mut [f64; N],
) -> Result<&'static str, StepError> {
    let x_e = c.x_e(t);
    settle_discrete(c, t, x)?;
    let at_zero = Contact {
        w: 0.0,
        ..c.contact(t, x)
    };
    let (mode, _) = c.friction_state();
    let (_, w_tol) = c.slip(x);
    c.switch(friction::next_mode(mode, &at_zero, w_tol), x);
    band(c, x);
    c.restart_linkage(t, x_e);
    Ok(c.friction_state().0.name())
}

/// The exact motion of a friction clutch in `mode` with held torques `tau_base`,
/// `tau_follower`, a constant kinetic torque `tau_k` while slipping and viscous drag `c_visc`
/// ([`Motion`]), and how long it may be followed as one piece of [`crate::integrator::Exact`]:
/// until the slip has passed zero by half the velocity tolerance `w_tol`. Every indicator of
/// [`friction::indicators`] changes sign at most once within that span (`|w|` turns at zero but
/// does not reach `w_tol` again), and it ends beyond the zero crossing by far more than the
/// rounding of the slip, so that the crossing shows at its end.
#[inline]
pub fn motion(
    shafts: &Shafts,
    mode: ClutchMode,
    (tau_base, tau_follower): (f64, f64),
    (tau_k, c_visc): (f64, f64),
    (w_base, w_follower): (f64, f64),
    w_tol: f64,
) -> (Motion, f64) {
    if mode == ClutchMode::Locked {
        let motion = Motion::locked(shafts, tau_base, tau_follower, w_base, w_follower);
        return (motion, f64::INFINITY);
    }
    let s = mode.sign();
    let motion = Motion::slipping(
        shafts,
        tau_base,
        tau_follower,
        -s * tau_k,
        c_visc,
        w_base,
        w_follower,
    );
    let span = motion.slip_reaches(-s * 0.5 * w_tol);
    (motion, span.unwrap_or(f64::INFINITY))
}

/// The state `t - t0` after `(t0, x0)` along `motion`, in the layout [`SHAFT_STATE`]: speeds,
/// angles turned, energy dissipated, and the temperature (where the layout has one) rising at
/// `heating` K/s.
#[inline]
pub fn follow<const N: usize>(
    motion: &Motion,
    (t0, x0): (f64, [f64; N]),
    heating: f64,
    t: f64,
) -> [f64; N] {
    let (phi_b, phi_f, w_b, w_f, e_loss, temp) = SHAFT_STATE;
    let m = motion.at(t - t0);
    let mut x = x0;
    (x[w_b], x[w_f]) = (m.w_base, m.w_follower);
    x[phi_b] += m.dphi_base;
    x[phi_f] += m.dphi_follower;
    x[e_loss] += m.loss;
    if let Some(temperature) = x.get_mut(temp) {
        *temperature += heating * (t - t0);
    }
    x
}
