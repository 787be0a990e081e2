//! Dynamic modal (docs/design/dog.md section 5): the engagement seen as modes of the shift linkage,
//! driven by the force `F_S` (conserving port).
//!
//! - Disengaged (`mode` 0): no torque; linkage friction `disengaged_viscous_coefficient`.
//! - Blocked (1): the tooth tips meet (`x_e >= g`) while `|w| >= w_threshold`; the engagement
//!   block, a one-sided spring-damper (`k_engagement`, `C_engagement`) at `x_e = g`, pushes the
//!   linkage back. It ends when the linkage withdraws (`x_e < g`) or the speeds come within the
//!   threshold.
//! - Static contact (2): blocked, and the linkage slower than `v_static_contact_threshold`: it
//!   is held at the block. **\[decision\]** It is released when the block pushes back harder
//!   than the actuator pushes in by more than `F_static_contact_release_threshold` (the "net
//!   force pulling it back"), or when the speeds come within the threshold.
//! - Engaged (3): entered at `x_e >= g + z` with `|w| < w_threshold`; the shafts lock rigidly
//!   (speeds merged, the impact loss in `E_loss`); linkage friction
//!   `engaged_viscous_coefficient`; the end stop at `x_e = g + h`. It is left only when the
//!   linkage withdraws below `x_e = g` (the band `[g, g + z]` is the hysteresis).
//!
//! The back hard stop at `x_e = 0` (`enable_hard_stop`) uses `k_engagement`, `C_engagement`
//! too. The shafts are integrated by the Dormand-Prince integrator (they are free or rigidly
//! locked, never stiff); the linkage follows its exact trajectory ([`crate::physics::linkage`]).
//! **\[decision\]** `P_loss` and `E_loss` account for the shafts (the merge at engagement); the
//! linkage's own friction is not part of them.

use crate::instance::Experiment;
use crate::integrator::{Hybrid, Indicators, Rhs, Simulation, StepError, Transition};
use crate::physics::linkage::{self, Linkage, Side, Stop, Trajectory};
use crate::physics::shafts::Shafts;
use crate::variables::Num;
use serde::{Deserialize, Serialize};

use super::{DogVariables, Geometry, shaft_solver, shafts, start_speeds};
use super::{write_rates, write_shafts};
use crate::models::running::{self, HeldMode, System};
use crate::models::shared::*;

use super::state::*;

/// The linkage of each mode: its friction and the stops that can touch it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Linkages {
    disengaged: Linkage,
    blocked: Linkage,
    engaged: Linkage,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    geometry: Geometry,
    w_threshold: f64,
    v_static: f64,
    f_release: f64,
    linkages: Linkages,
}

/// Stop indices: the back stop first in every linkage, then the block or the end stop.
const BACK_STOP: usize = 0;

impl Params {
    fn new(v: &DogVariables) -> Result<Params, String> {
        let geometry = Geometry::new(v)?;
        let k = positive("k_engagement", v.k_engagement)?;
        let c = non_negative("C_engagement", v.C_engagement)?;
        let b_dis = positive(
            "disengaged_viscous_coefficient",
            v.disengaged_viscous_coefficient,
        )?;
        let b_eng = positive("engaged_viscous_coefficient", v.engaged_viscous_coefficient)?;
        let stop = |at: f64, side: Side| Stop { at, side, k, c };
        // Without the back stop it is placed beyond reach, so that indices stay the same.
        let back = if v.enable_hard_stop {
            stop(0.0, Side::Back)
        } else {
            stop(f64::NEG_INFINITY, Side::Back)
        };
        let x_e0 = geometry.dir * finite("delta_p_start", v.delta_p_start)?;
        if v.enable_hard_stop && x_e0 < 0.0 {
            return Err(format!(
                "delta_p_start ({}) must not lie behind the back hard stop at 0 when \
                 enable_hard_stop is true",
                Num(v.delta_p_start)
            ));
        }
        Ok(Params {
            shafts: shafts(v)?,
            geometry,
            w_threshold: positive("w_threshold", v.w_threshold)?,
            v_static: positive("v_static_contact_threshold", v.v_static_contact_threshold)?,
            f_release: non_negative(
                "F_static_contact_release_threshold",
                v.F_static_contact_release_threshold,
            )?,
            linkages: Linkages {
                disengaged: Linkage::new(b_dis, &[back]),
                blocked: Linkage::new(b_dis, &[back, stop(geometry.g, Side::Front)]),
                engaged: Linkage::new(b_eng, &[back, stop(geometry.g + geometry.h, Side::Front)]),
            },
        })
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Inputs {
    tau_r: f64,
    tau_h: f64,
    f_s: f64,
}

impl Inputs {
    fn new(v: &DogVariables) -> Inputs {
        Inputs {
            tau_r: v.tau_R,
            tau_h: v.tau_H,
            f_s: v.F_S,
        }
    }

    /// By variable name, for the checks of a saved state.
    fn named(&self) -> [(&'static str, f64); 3] {
        [
            ("tau_R", self.tau_r),
            ("tau_H", self.tau_h),
            ("F_S", self.f_s),
        ]
    }
}

/// The engagement modes of docs/design/dog.md section 5.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Phase {
    Disengaged,
    Blocked,
    StaticContact,
    Engaged,
}

impl Phase {
    fn number(self) -> i32 {
        match self {
            Phase::Disengaged => 0,
            Phase::Blocked => 1,
            Phase::StaticContact => 2,
            Phase::Engaged => 3,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Phase::Disengaged => "Disengaged",
            Phase::Blocked => "Blocked (engagement block)",
            Phase::StaticContact => "Static contact at the block",
            Phase::Engaged => "Engaged",
        }
    }
}

/// The discrete state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Mode {
    phase: Phase,
    /// `|w| < w_threshold`: a discrete state, so that entering and leaving the band are
    /// located even when the relative speed passes through it within one step.
    slow: bool,
    /// The sign of `w` when the band was last decided (approach from that side).
    side: f64,
    /// Which stop the moving linkage touches.
    stop: linkage::Touching,
    /// The linkage has not reached the tooth tips (`x_e < g`).
    before_teeth: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Clutch {
    p: Params,
    u: Inputs,
    mode: Mode,
    /// The linkage's exact motion since the given time.
    linkage_path: (f64, Trajectory),
}

impl Clutch {
    fn linkage(&self) -> Option<&Linkage> {
        self.linkage_in(self.mode.phase)
    }

    /// The linkage of `phase`: its friction and the stops that can touch it.
    fn linkage_in(&self, phase: Phase) -> Option<&Linkage> {
        let l = &self.p.linkages;
        match phase {
            Phase::Disengaged => Some(&l.disengaged),
            Phase::Blocked => Some(&l.blocked),
            Phase::StaticContact => None,
            Phase::Engaged => Some(&l.engaged),
        }
    }

    fn f_e(&self) -> f64 {
        self.p.geometry.dir * self.u.f_s
    }

    fn v_e(&self, t: f64) -> f64 {
        linkage_speed(&self.linkage_path, t)
    }

    /// Force of the stop in contact on the linkage; in static contact the block holds the
    /// linkage still, against the actuator's push.
    fn stop_force(&self, t: f64) -> f64 {
        match (self.linkage(), self.mode.stop) {
            (Some(l), Some(i)) => l.stop_force(Some(i), i, self.x_e(t), self.f_e()),
            (Some(_), None) => 0.0,
            (None, _) => self.f_e().max(0.0),
        }
    }

    fn required_torque(&self) -> f64 {
        self.p.shafts.required_torque(self.u.tau_r, self.u.tau_h)
    }

    /// The phase that holds at `t`, from the present one (the speed band decided already).
    fn next_phase(&self, t: f64) -> Phase {
        let g = &self.p.geometry;
        let x_e = self.x_e(t);
        let slow = self.mode.slow;
        match self.mode.phase {
            Phase::Engaged if x_e < g.g => Phase::Disengaged,
            Phase::Disengaged if slow && x_e >= g.g + g.z => Phase::Engaged,
            // The tips meet: reached from before the teeth (teeth already partly in are not
            // pushed out when the speeds part, as in the friction approximation).
            Phase::Disengaged if !slow && x_e >= g.g && self.mode.before_teeth => Phase::Blocked,
            Phase::Blocked if slow || x_e < g.g => Phase::Disengaged,
            // Held once it comes to rest pushing against the block; not while the block is
            // pushing it back out (it would be released at once).
            Phase::Blocked if self.v_e(t).abs() < self.p.v_static && !self.released(x_e) => {
                Phase::StaticContact
            }
            Phase::StaticContact if slow => Phase::Disengaged,
            Phase::StaticContact if self.released(x_e) => Phase::Blocked,
            phase => phase,
        }
    }

    /// Static contact ends when the block pushes back harder than the actuator pushes in, by
    /// more than `F_static_contact_release_threshold`.
    fn released(&self, x_e: f64) -> bool {
        let block = self.p.linkages.blocked.stop(BLOCK).spring_force(x_e);
        block - self.f_e() > self.p.f_release
    }

    /// Enters `phase`, merging the speeds on engagement (the impact loss to `E_loss`).
    fn enter(&mut self, phase: Phase, x: &mut [f64; NX]) -> Transition {
        if phase == Phase::Engaged {
            x[E_LOSS] += self.p.shafts.merge_at(x, W_R, W_H);
        }
        let from = self.mode.phase.name();
        self.mode.phase = phase;
        Transition {
            from,
            to: phase.name(),
        }
    }

    /// Decides one part of the discrete state: the speed band, the linkage contact, the phase.
    fn decide(&mut self, t: f64, x: &mut [f64; NX]) -> Option<Transition> {
        let w = x[W_H] - x[W_R];
        let slow = w.abs() < self.p.w_threshold;
        if slow != self.mode.slow {
            self.mode.slow = slow;
            return Some(Transition {
                from: band_name(!slow),
                to: band_name(slow),
            });
        }
        self.mode.side = if w >= 0.0 { 1.0 } else { -1.0 };
        if let Some(l) = self.linkage() {
            let stop = l.contact_at(self.x_e(t), self.f_e());
            if stop != self.mode.stop {
                let from = stop_name(self.mode.phase, self.mode.stop);
                self.mode.stop = stop;
                return Some(Transition {
                    from,
                    to: stop_name(self.mode.phase, stop),
                });
            }
        }
        let phase = self.next_phase(t);
        if phase != self.mode.phase {
            let transition = self.enter(phase, x);
            // Another phase has other stops: decided on the next pass.
            self.mode.stop = None;
            return Some(transition);
        }
        // Decided after the phase, which needs to know where the linkage came from.
        let before = self.x_e(t) < self.p.geometry.g;
        if before != self.mode.before_teeth {
            self.mode.before_teeth = before;
            return Some(Transition {
                from: teeth_name(!before),
                to: teeth_name(before),
            });
        }
        None
    }
}

/// The block's index in the blocked linkage, the end stop's in the engaged one.
const BLOCK: usize = 1;

fn teeth_name(before: bool) -> &'static str {
    if before {
        "linkage before the tooth tips"
    } else {
        "linkage at or past the tooth tips"
    }
}

fn band_name(slow: bool) -> &'static str {
    if slow {
        "|w| below w_threshold"
    } else {
        "|w| at or above w_threshold"
    }
}

fn stop_name(phase: Phase, stop: linkage::Touching) -> &'static str {
    match (phase, stop) {
        (_, None) => "linkage clear of the stops",
        (_, Some(BACK_STOP)) => "linkage at the back hard stop",
        (Phase::Engaged, Some(_)) => "linkage at the end stop",
        (_, Some(_)) => "linkage against the engagement block",
    }
}

impl Rhs<NX> for Clutch {
    /// Free shafts, or both at the common acceleration when engaged.
    fn derivatives(&self, _t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        (dx[W_R], dx[W_H]) = self.p.shafts.accelerations(
            self.mode.phase == Phase::Engaged,
            self.u.tau_r,
            self.u.tau_h,
            0.0,
        );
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

    fn x_e(&self, t: f64) -> f64 {
        let (t0, path) = &self.linkage_path;
        path.position(t - t0)
    }

    /// Starts the linkage's exact motion anew at `(t, x_e)` for the present mode and force.
    fn restart_linkage(&mut self, t: f64, x_e: f64) {
        let path = match self.linkage() {
            Some(l) => l.trajectory(self.mode.stop, x_e, self.f_e()),
            None => Trajectory::at_rest(x_e),
        };
        self.linkage_path = (t, path);
    }
}

impl Hybrid<NX> for Clutch {
    fn indicators(&self, t: f64, x: &[f64; NX]) -> Indicators {
        let g = &self.p.geometry;
        let (w, x_e) = (x[W_H] - x[W_R], self.x_e(t));
        let w_th = self.p.w_threshold;
        let mut ind = Indicators::NONE;
        if let Some(l) = self.linkage() {
            ind.extend(|out| l.indicators(self.mode.stop, x_e, self.f_e(), out));
        }
        if self.mode.phase != Phase::Engaged {
            // The band: leaving it on either side, or entering it from the side last seen.
            if self.mode.slow {
                ind.push(w_th - w);
                ind.push(w_th + w);
            } else {
                ind.push(self.mode.side * w - w_th);
            }
        }
        ind.push(if self.mode.before_teeth {
            g.g - x_e
        } else {
            x_e - g.g
        });
        match self.mode.phase {
            Phase::Disengaged if self.mode.slow => ind.push(g.g + g.z - x_e),
            Phase::Disengaged => {}
            Phase::Blocked => {
                ind.push(x_e - g.g);
                // Held when slow and not pushed back out (`next_phase`).
                let block = self.p.linkages.blocked.stop(BLOCK).spring_force(x_e);
                let pushed_out = block - self.f_e() - self.p.f_release;
                ind.push((self.v_e(t).abs() - self.p.v_static).max(pushed_out));
            }
            Phase::StaticContact => {}
            Phase::Engaged => ind.push(x_e - g.g),
        }
        ind
    }

    fn next_mode(&mut self, t: f64, x: &mut [f64; NX]) -> Result<Option<Transition>, StepError> {
        let x_e = self.x_e(t);
        let change = self.decide(t, x);
        if change.is_some() {
            self.restart_linkage(t, x_e);
        }
        Ok(change)
    }

    /// Every phase change moves the linkage or the speeds away from its boundary, so the
    /// event iteration settles; should it not, the remaining parts of the discrete state (the
    /// stop the linkage touches) are still decided, and the phase kept.
    fn settle(&mut self, t: f64, _x: &mut [f64; NX]) -> Result<&'static str, StepError> {
        let x_e = self.x_e(t);
        if let Some(l) = self.linkage() {
            self.mode.stop = l.contact_at(x_e, self.f_e());
        }
        self.restart_linkage(t, x_e);
        Ok(self.mode.phase.name())
    }
}

/// A running dynamic modal Dog Clutch. Plain data.
pub(super) type DynamicModal = Simulation<Clutch, NX>;

/// The dynamic modal clutch with its parameters checked, at the start, before any decision.
pub(super) fn configure(v: &DogVariables, experiment: &Experiment) -> Result<DynamicModal, String> {
    let p = Params::new(v)?;
    let (w_r, w_h) = start_speeds(v, false)?;
    let phi_h = finite("delta_phi_start", v.delta_phi_start)?;
    let rtol = experiment.tolerance;
    let x_e0 = p.geometry.dir * v.delta_p_start;
    let temp = finite("temperature_start", v.temperature_start)?;
    Ok(Simulation {
        sys: Clutch {
            p,
            u: Inputs::new(v),
            mode: Mode {
                phase: Phase::Disengaged,
                slow: (w_h - w_r).abs() < p.w_threshold,
                side: 1.0,
                stop: None,
                before_teeth: x_e0 < p.geometry.g,
            },
            linkage_path: (experiment.start_time, Trajectory::at_rest(x_e0)),
        },
        t: experiment.start_time,
        x: [0.0, phi_h, w_r, w_h, 0.0, temp],
        solver: shaft_solver(rtol, (w_r, w_h), v, temp),
        settled: None,
    })
}

impl System<NX> for Clutch {
    type Vars = DogVariables;
    type Discrete = HeldMode<Inputs, Mode>;

    fn discrete(&self) -> Self::Discrete {
        HeldMode::new(self.u, self.mode, &self.linkage_path)
    }

    /// The linkage contact must be a stop of the phase's linkage (none in static contact,
    /// where the block holds the linkage).
    fn install(&mut self, d: &Self::Discrete, t: f64) -> Result<(), String> {
        running::held_inputs(&d.u.named())?;
        let (t0, x_e0) = d.linkage.checked(t)?;
        running::sign("mode.side", d.mode.side)?;
        running::stop("mode.stop", d.mode.stop, self.linkage_in(d.mode.phase))?;
        (self.u, self.mode) = (d.u, d.mode);
        self.restart_linkage(t0, x_e0);
        Ok(())
    }

    fn inputs(v: &DogVariables) -> Inputs {
        Inputs::new(v)
    }

    /// The linkage's trajectory from its start position; the mode through the logged event
    /// iteration.
    fn prepare(&mut self, t: f64, _x: &[f64; NX], v: &DogVariables) -> Result<(), String> {
        self.restart_linkage(t, self.p.geometry.dir * v.delta_p_start);
        Ok(())
    }

    fn write_outputs(&self, t: f64, x: &[f64; NX], v: &mut DogVariables) {
        let engaged = self.mode.phase == Phase::Engaged;
        write_shafts(x, v);
        v.tau = if engaged { self.required_torque() } else { 0.0 };
        let x_e = self.x_e(t);
        v.X = self.p.geometry.dir * x_e;
        v.engaged = engaged;
        v.locked = engaged;
        v.mode = self.mode.phase.number();
        v.F_linkage = self.stop_force(t);
        v.P_loss = 0.0;
        v.E_loss = x[E_LOSS];
        v.T = x[TEMP];
        write_rates(&self.derivatives_at(t, x), (x_e, self.v_e(t)), v);
    }

    fn linkage_state(&self, t: f64) -> f64 {
        self.x_e(t)
    }

    fn linkage_rate(&self, t: f64, _x: &[f64; NX]) -> f64 {
        self.v_e(t)
    }

    fn set_linkage_state(&mut self, t: f64, value: f64) {
        self.restart_linkage(t, value);
    }
}
