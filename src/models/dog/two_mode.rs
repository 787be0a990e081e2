//! Two-mode torque transmission (docs/design/dog.md section 2): the teeth are either disengaged (no
//! torque) or engaged (the shafts locked rigidly, without a torque limit).
//!
//! The command is the logic input `S > 0.5`, or a prescribed linkage position `x_S` whose
//! tooth overlap reaches `overlap_length_threshold`. Engagement also needs the relative speed
//! below `w_threshold`: a command given at a higher speed waits, and the moment the speed
//! difference falls below the threshold is a located event. On engaging the speeds merge
//! conserving angular momentum; the impact loss goes to `E_loss`.

use crate::instance::Experiment;
use crate::integrator::{Exact, Hybrid, Indicators, Rhs, Simulation, StepError, Transition};
use crate::physics::shafts::{Motion, Shafts};
use serde::{Deserialize, Serialize};

use super::state::*;
use super::{DogVariables, Geometry, TwoModeShiftLinkageModel, shaft_solver, shafts, start_speeds};
use super::{write_rates, write_shafts};
use crate::models::friction_clutch;
use crate::models::running::{self, System};
use crate::models::shared::{HeldInputs, finite, positive};

/// How the engagement is commanded.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Command {
    /// `S > 0.5`.
    Logic,
    /// Tooth overlap of the prescribed position `x_S` at least `overlap_length_threshold`.
    Position(Geometry),
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    w_threshold: f64,
    command: Command,
    /// `ring_hub_backlash + tooth_height`: `X` when engaged under logic control.
    full_engagement: f64,
    temperature_start: f64,
}

impl Params {
    fn new(v: &DogVariables) -> Result<Params, String> {
        let logic = TwoModeShiftLinkageModel::parse(v.two_mode_shift_linkage_model)?
            == TwoModeShiftLinkageModel::LogicControlled;
        let command = if logic {
            Command::Logic
        } else {
            Command::Position(Geometry::new(v)?)
        };
        Ok(Params {
            shafts: shafts(v)?,
            w_threshold: positive("w_threshold", v.w_threshold)?,
            command,
            full_engagement: finite("ring_hub_backlash", v.ring_hub_backlash)?
                + finite("tooth_height", v.tooth_height)?,
            temperature_start: finite("temperature_start", v.temperature_start)?,
        })
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Inputs {
    tau_r: f64,
    tau_h: f64,
    s: f64,
    x_s: f64,
}

impl Inputs {
    fn new(v: &DogVariables) -> Inputs {
        Inputs {
            tau_r: v.tau_R,
            tau_h: v.tau_H,
            s: v.S,
            x_s: v.x_S,
        }
    }

    /// By variable name, for the checks of a saved state.
    fn named(&self) -> [(&'static str, f64); 4] {
        [
            ("tau_R", self.tau_r),
            ("tau_H", self.tau_h),
            ("S", self.s),
            ("x_S", self.x_s),
        ]
    }
}

/// The clutch as a hybrid system: its discrete state is whether the teeth are engaged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Clutch {
    p: Params,
    u: Inputs,
    engaged: bool,
    /// Disengaged: the sign of the relative speed at the last decision, so that the approach
    /// to the threshold is the smooth `side w - w_threshold` rather than `|w| - w_threshold`
    /// (which would miss a relative speed passing through the whole band within one step).
    side: f64,
}

fn name(engaged: bool) -> &'static str {
    if engaged { "Engaged" } else { "Disengaged" }
}

impl Clutch {
    /// The engagement command of the inputs.
    fn command(&self) -> bool {
        match self.p.command {
            Command::Logic => self.u.s > 0.5,
            Command::Position(g) => g.overlap(self.u.x_s) >= g.z,
        }
    }

    fn required_torque(&self) -> f64 {
        self.p.shafts.required_torque(self.u.tau_r, self.u.tau_h)
    }
}

impl Rhs<NX> for Clutch {
    /// docs/design/dog.md section 1: free shafts, or both at the common acceleration.
    fn derivatives(&self, _t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        (dx[W_R], dx[W_H]) =
            self.p
                .shafts
                .accelerations(self.engaged, self.u.tau_r, self.u.tau_h, 0.0);
        dx[PHI_R] = x[W_R];
        dx[PHI_H] = x[W_H];
        dx[E_LOSS] = 0.0;
        dx[TEMP] = 0.0;
    }
}

impl HeldInputs<NX> for Clutch {
    type Inputs = Inputs;
    fn held(&mut self) -> &mut Inputs {
        &mut self.u
    }
}

impl Hybrid<NX> for Clutch {
    /// Disengaged under a command: `side w - w_threshold`, negative once the speeds are close
    /// enough to engage. The command itself is an input, constant within a step.
    fn indicators(&self, _t: f64, x: &[f64; NX]) -> Indicators {
        if !self.engaged && self.command() {
            Indicators::from_slice(&[self.side * (x[W_H] - x[W_R]) - self.p.w_threshold])
        } else {
            Indicators::NONE
        }
    }

    fn next_mode(&mut self, _t: f64, x: &mut [f64; NX]) -> Result<Option<Transition>, StepError> {
        self.side = if x[W_H] >= x[W_R] { 1.0 } else { -1.0 };
        let command = self.command();
        let engage = !self.engaged && command && (x[W_H] - x[W_R]).abs() < self.p.w_threshold;
        let disengage = self.engaged && !command;
        if engage {
            x[E_LOSS] += self.p.shafts.merge_at(x, W_R, W_H);
        } else if !disengage {
            return Ok(None);
        }
        self.engaged = !self.engaged;
        Ok(Some(Transition {
            from: name(!self.engaged),
            to: name(self.engaged),
        }))
    }

    /// One event at most per command: chatter cannot happen; keep the mode.
    fn settle(&mut self, _t: f64, _x: &mut [f64; NX]) -> Result<&'static str, StepError> {
        Ok(name(self.engaged))
    }

    /// Free shafts or locked ones at held torques: constant accelerations ([`Motion`]), and the
    /// one indicator linear in time, so the whole step is one piece.
    fn exact(&self, t0: f64, x0: [f64; NX]) -> Option<Exact<impl Fn(f64) -> [f64; NX]>> {
        let (shafts, (tau_r, tau_h)) = (&self.p.shafts, (self.u.tau_r, self.u.tau_h));
        let motion = if self.engaged {
            Motion::locked(shafts, tau_r, tau_h, x0[W_R], x0[W_H])
        } else {
            Motion::slipping(shafts, tau_r, tau_h, 0.0, 0.0, x0[W_R], x0[W_H])
        };
        let flow = move |t: f64| friction_clutch::follow(&motion, (t0, x0), 0.0, t);
        Some(Exact {
            flow,
            span: f64::INFINITY,
        })
    }
}

/// A running two-mode Dog Clutch. Plain data.
pub(super) type TwoMode = Simulation<Clutch, NX>;

/// The two-mode clutch with its parameters checked, at the start, before any decision.
pub(super) fn configure(v: &DogVariables, experiment: &Experiment) -> Result<TwoMode, String> {
    let p = Params::new(v)?;
    let (w_r, w_h) = start_speeds(v, false)?;
    let phi_h = finite("delta_phi_start", v.delta_phi_start)?;
    let rtol = experiment.tolerance;
    let temp = p.temperature_start;
    Ok(Simulation {
        sys: Clutch {
            p,
            u: Inputs::new(v),
            engaged: false,
            side: 1.0,
        },
        t: experiment.start_time,
        x: [0.0, phi_h, w_r, w_h, 0.0, temp],
        solver: shaft_solver(rtol, (w_r, w_h), v, temp),
        settled: None,
    })
}

/// The two-mode clutch's own part of the dynamic state ([`System::Discrete`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Discrete {
    u: Inputs,
    engaged: bool,
    side: f64,
}

impl System<NX> for Clutch {
    type Vars = DogVariables;
    type Discrete = Discrete;

    fn discrete(&self) -> Discrete {
        Discrete {
            u: self.u,
            engaged: self.engaged,
            side: self.side,
        }
    }

    fn install(&mut self, d: &Discrete, _t: f64) -> Result<(), String> {
        running::held_inputs(&d.u.named())?;
        running::sign("side", d.side)?;
        (self.u, self.engaged, self.side) = (d.u, d.engaged, d.side);
        Ok(())
    }

    fn inputs(v: &DogVariables) -> Inputs {
        Inputs::new(v)
    }

    fn write_outputs(&self, t: f64, x: &[f64; NX], v: &mut DogVariables) {
        write_shafts(x, v);
        v.tau = if self.engaged {
            self.required_torque()
        } else {
            0.0
        };
        v.X = match self.p.command {
            Command::Logic if self.engaged => self.p.full_engagement,
            Command::Logic => 0.0,
            Command::Position(_) => self.u.x_s,
        };
        v.engaged = self.engaged;
        v.locked = self.engaged;
        v.mode = i32::from(self.engaged);
        v.F_linkage = 0.0;
        v.P_loss = 0.0;
        v.E_loss = x[E_LOSS];
        v.T = x[TEMP];
        write_rates(&self.derivatives_at(t, x), (0.0, 0.0), v);
    }
}
