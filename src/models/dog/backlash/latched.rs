//! The conserving-port linkage while the teeth are latched in a gap (docs/design/dog.md section 6):
//! the tooth-tooth friction `mu |tau| / r tanh(v_e / v_threshold)` couples the linkage to the
//! contact torque, so the linkage has no closed form any more. It is integrated with
//! [`Dopri5`] over each piece of the relative motion's exact solution ([`Motion`]), from which
//! the contact torque is evaluated wherever the integrator needs it.
//!
//! The state is `[x_e - x_e0, E_tooth]`: the travel since the start of the piece (so that the
//! relative tolerance applies to the travel, not to the distance from the back of the linkage)
//! and the energy the tooth friction dissipated.
//! The end stop's contact changes are located on the dense output and the integration goes on
//! in the new contact state; the teeth pulled back below `overlap_length_threshold` end the
//! piece at the located instant (the caller disengages there). Why DP5: the linkage is massless,
//! so its only time constant is the end stop's relaxation `(b + c) / k` (1.1 ms with the
//! defaults, lengthened by the friction), and the contact torque varies on the scale of the
//! pieces (an eighth of a contact period at most): an explicit method takes about one step per
//! piece.

use std::cell::Cell;

use crate::integrator::events::first_crossing;
use crate::integrator::{Indicators, MAX_EVENTS_PER_STEP, MAX_STEPS_PER_ADVANCE, Rhs, Transition};
use crate::physics::backlash::{Backlash as Law, Motion, Regime};
use crate::physics::linkage::{Friction, Linkage, Touching};
use crate::variables::Num;

use super::super::Geometry;
use super::super::port::ConservingPort;
use super::{LinkState, Port};

const TRAVEL: usize = 0;
const E_TOOTH: usize = 1;

/// The linkage's right-hand side and indicators over one piece of the relative motion; time
/// is measured from the start of the piece.
struct Piece<'a> {
    port: &'a Port,
    law: &'a Law,
    geometry: &'a Geometry,
    regime: Regime,
    m: &'a Motion,
    /// Actuator force along the engaging direction.
    f: f64,
    stop: Touching,
    /// The position at the start of the piece.
    x_e0: f64,
    /// The last speed solved for, where the next solution starts.
    last_speed: Cell<f64>,
}

impl Piece<'_> {
    fn linkage(&self) -> &Linkage {
        &self.port.linkage.open
    }

    fn friction(&self, t: f64) -> Friction {
        self.port
            .friction(self.law.torque(self.regime, self.m.at(t)))
    }

    /// The linkage's speed and the tooth friction at `t`, the linkage at `x_e`. Successive
    /// calls are close in time: each starts Newton's method from the previous speed.
    fn speed(&self, t: f64, x_e: f64) -> (f64, Friction) {
        let friction = self.friction(t);
        let v = self.linkage().velocity_with(
            self.stop,
            x_e,
            self.f,
            friction,
            Some(self.last_speed.get()),
        );
        self.last_speed.set(v);
        (v, friction)
    }

    /// The end stop's (and the back stop's) contact indicators, then the overlap above the
    /// threshold: negative when the teeth are pulled out of the gap.
    fn indicators(&self, t: f64, x: &[f64; 2]) -> Indicators {
        let x_e = self.x_e0 + x[TRAVEL];
        let (v, _) = self.speed(t, x_e);
        let mut ind = Indicators::NONE;
        ind.extend(|out| self.linkage().indicators_at(self.stop, x_e, v, out));
        ind.push(unlatch_indicator(self.geometry, x_e));
        ind
    }
}

/// Non-negative while the tooth overlap `x_e - g` reaches `overlap_length_threshold`.
pub(super) fn unlatch_indicator(g: &Geometry, x_e: f64) -> f64 {
    (x_e - g.g) - g.z
}

impl Rhs<2> for Piece<'_> {
    fn derivatives(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        let (v, friction) = self.speed(t, self.x_e0 + x[TRAVEL]);
        dx[TRAVEL] = v;
        dx[E_TOOTH] = friction.at(v) * v;
    }
}

/// How a piece ended for the linkage.
pub(super) struct Followed {
    /// Energy the tooth friction dissipated.
    pub e_tooth: f64,
    /// The time in the piece at which the teeth were pulled out, if they were.
    pub unlatched: Option<f64>,
}

/// Follows the linkage over `h` of the piece `m` in `regime`, starting from `link`; each stop
/// contact change is passed to `log` with its time in the piece.
#[allow(clippy::too_many_arguments)]
pub(super) fn follow(
    port: &Port,
    law: &Law,
    geometry: &Geometry,
    regime: Regime,
    m: &Motion,
    h: f64,
    f: f64,
    link: &mut LinkState,
    mut log: impl FnMut(f64, Transition),
) -> Result<Followed, String> {
    let mut piece = Piece {
        port,
        law,
        geometry,
        regime,
        m,
        f,
        stop: link.stop,
        x_e0: link.x_e,
        last_speed: Cell::new(f64::NAN),
    };
    let (mut t, mut x) = (0.0, [0.0, 0.0]);
    // The contact torque starts a new piece smoothly but from another closed form: the stored
    // derivative is recomputed (the step-size hint is kept).
    link.solver.restart();
    let mut g0 = piece.indicators(t, &x);
    let mut changes = 0;
    let mut unlatched = None;
    let budget = link.solver.accepted + MAX_STEPS_PER_ADVANCE;
    while t < h {
        if link.solver.accepted >= budget {
            return Err(format!(
                "the linkage integrator took {MAX_STEPS_PER_ADVANCE} steps over {h} s of \
                 contact: the step is far too long, or a parameter makes the linkage too stiff",
                h = Num(h)
            ));
        }
        let step = link
            .solver
            .step_towards(&piece, t, &x, h)
            .map_err(|e| e.message)?;
        let g1 = piece.indicators(step.t, &step.x);
        let dense = link.solver.dense();
        let crossing = if changes < MAX_EVENTS_PER_STEP {
            first_crossing(t, &g0, step.t, &g1, |s| piece.indicators(s, &dense.at(s)))
        } else {
            None
        };
        let Some((i, te)) = crossing else {
            (t, x, g0) = (step.t, step.x, g1);
            continue;
        };
        (t, x) = (te, dense.at(te));
        if i == g0.len - 1 {
            unlatched = Some(te);
            break;
        }
        let stop = piece
            .linkage()
            .contact_with(piece.x_e0 + x[TRAVEL], f, piece.friction(t));
        log(
            t,
            Transition {
                from: stop_name(&port.linkage, piece.stop),
                to: stop_name(&port.linkage, stop),
            },
        );
        piece.stop = stop;
        changes += 1;
        link.solver.restart();
        g0 = piece.indicators(t, &x);
    }
    link.x_e = piece.x_e0 + x[TRAVEL];
    link.stop = piece.stop;
    Ok(Followed {
        e_tooth: x[E_TOOTH],
        unlatched,
    })
}

fn stop_name(port: &ConservingPort, stop: Touching) -> &'static str {
    port.stop_name(stop, false)
}
