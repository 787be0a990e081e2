//! The conserving-port shift linkage of the Dog Clutch (docs/design/dog.md section 6), shared by
//! the friction approximation and the dynamic-with-backlash model: a massless linkage with viscous
//! friction, the back hard stop at `x_e = 0` (`enable_hard_stop`), the end stop at full engagement
//! `x_e = g + h`, and the blocking stop at the teeth `x_e = g`, raised while engagement is not
//! allowed. All stops use `k_hard_stop` and `c_hard_stop`.

use crate::physics::linkage::{Linkage, Side, Stop, Touching};
use crate::variables::Num;

use super::{DogVariables, Geometry};
use crate::models::shared::*;

/// Stops of the conserving-port linkage, by index in [`Linkage`].
const END_STOP: usize = 0;
const BACK_STOP: usize = 1;

/// The conserving-port linkage: the stops without and with the blocking stop at the teeth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ConservingPort {
    pub open: Linkage,
    pub blocking: Linkage,
    /// Index of the blocking stop in `blocking`.
    pub block: usize,
    pub delta_w_threshold: f64,
}

impl ConservingPort {
    pub fn new(v: &DogVariables, geometry: &Geometry) -> Result<ConservingPort, String> {
        let b = positive(
            "translational_viscous_coefficient",
            v.translational_viscous_coefficient,
        )?;
        let k = positive("k_hard_stop", v.k_hard_stop)?;
        let c = non_negative("c_hard_stop", v.c_hard_stop)?;
        let stop = |at: f64, side: Side| Stop { at, side, k, c };
        let end = stop(geometry.g + geometry.h, Side::Front);
        let block = stop(geometry.g, Side::Front);
        let x_e0 = geometry.dir * finite("delta_p_start", v.delta_p_start)?;
        let (open, blocking, index) = if v.enable_hard_stop {
            // **[decision]** As for the Cone: a start inside the back stop is rejected.
            if x_e0 < 0.0 {
                return Err(format!(
                    "delta_p_start ({}) must not lie behind the back hard stop at 0 when \
                     enable_hard_stop is true",
                    Num(v.delta_p_start)
                ));
            }
            let back = stop(0.0, Side::Back);
            (
                Linkage::new(b, &[end, back]),
                Linkage::new(b, &[end, back, block]),
                2,
            )
        } else {
            (Linkage::new(b, &[end]), Linkage::new(b, &[end, block]), 1)
        };
        Ok(ConservingPort {
            open,
            blocking,
            block: index,
            delta_w_threshold: positive("delta_w_threshold", v.delta_w_threshold)?,
        })
    }

    pub fn linkage(&self, blocked: bool) -> &Linkage {
        if blocked { &self.blocking } else { &self.open }
    }

    /// The name of contact state `stop` of the linkage with the blocking stop up or down.
    pub fn stop_name(&self, stop: Touching, blocked: bool) -> &'static str {
        match stop {
            None => "linkage free",
            Some(END_STOP) => "linkage at the end stop (fully engaged)",
            Some(i) if blocked && i == self.block => "linkage held at the teeth (blocked)",
            Some(BACK_STOP) => "linkage at the back hard stop",
            Some(_) => "linkage at a stop",
        }
    }
}

/// Whether the linkage is still before the teeth (`x_e <= g`).
pub(super) fn teeth_name(before: bool) -> &'static str {
    if before {
        "linkage before the teeth"
    } else {
        "linkage at or past the teeth"
    }
}
