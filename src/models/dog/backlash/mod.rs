//! Dynamic with backlash (docs/design/dog.md section 4): teeth with a gap between them, a stiff
//! unilateral spring-damper where they touch, and engagement only when the teeth are aligned.
//!
//! Modes (the `mode` output): 0 disengaged (tooth overlap below `overlap_length_threshold`),
//! 1 blocked (with the physical signal, overlap wanted but the teeth ride on their tips; with the
//! conserving port, the linkage held at the teeth by the blocking stop), 2 engaged in free play,
//! 3 engaged with the
//! teeth in contact. The tooth gap is latched when the teeth engage: while engaged the relative
//! angle `theta = dphi - phi_gap` is not wrapped.
//!
//! The shafts' motion is solved exactly, without a numerical integrator: the centre of mass of
//! the two shafts moves with constant acceleration, and the relative motion follows the exact
//! solution of [`crate::physics::backlash`] in each contact regime (free, spring-damper, damping
//! limited, separated), with every regime change and the moment of alignment located on it.
//! The contact is stiff (`k_backlash = 1e7` N.m/rad is about 7 kHz on the default inertias);
//! docs/design/numerics.md measured this approach at 0.03-0.13 us per doStep against 3-5 us for an
//! explicit Runge-Kutta method, and it has no truncation error.
//!
//! The linkage position is the physical signal `x_S`, or follows the force `F_S` on the
//! conserving-port linkage of docs/design/dog.md section 6 (`models::dog::port`):
//! - Engagement is allowed while the teeth are aligned with a gap and `|w| <=
//!   delta_w_threshold`. While the linkage is at the teeth (`x_e > g`) and not latched, the
//!   blocking stop there is raised whenever engagement is not allowed: it holds a linkage that
//!   arrives, and teeth that leave the gap (or speeds that part) before the overlap reaches `z`
//!   push the linkage back onto it **\[decision\]**, as docs/design/dog.md section 4 stops the linkage at
//!   `g` while the teeth are not aligned. Before the teeth the stop cannot be touched and is
//!   decided on arrival, so the alignment and the speed band are tracked only at the teeth.
//!   They and the linkage's contacts are discrete state with located changes on the exact
//!   motions (the linkage has its closed form while the teeth carry no torque).
//! - The teeth latch the gap at `delta >= z` when engagement is allowed (with the stop down; a
//!   stop pressed in beyond `z` by a huge force still blocks), and let go at `delta < z`.
//! - While latched the tooth friction `mu |tau| / r tanh(v_e / v_threshold)` opposes the
//!   linkage, so pulling the teeth apart under load takes a larger force. The linkage is then
//!   integrated over each exact piece of the relative motion (the private module `latched`).
//! - `P_loss` and `E_loss` count the tooth friction with the contact damping **\[decision\]**:
//!   the linkage's own viscous and stop losses are the linkage's, as in the other models.

mod latched;
pub(super) mod ode;

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

use crate::instance::Experiment;
use crate::integrator::events::{first_crossing, time_tolerance};
use crate::integrator::{ChatterGuard, Dopri5, Event, Indicators, StepReport, Transition};
use crate::physics::backlash::{Backlash as Law, Follower, MAX_PIECES, Motion, Regime, Relative};
use crate::physics::linkage::{Friction, Linkage, Touching};
use crate::physics::shafts::Shafts;
use crate::variables::Num;

use super::port::{ConservingPort, teeth_name};
use super::{DogVariables, Geometry, shafts, start_speeds, state, write_rates};
use crate::instance::Running;
use crate::integrator::dopri5::Memory;
use crate::models::running::{self, decode, encode};
use crate::models::shared::*;

/// Passes of the decision at one instant (each changes one part of the discrete state).
const MAX_PASSES: usize = 10;

/// The conserving-port linkage with the tooth-tooth friction on it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Port {
    linkage: ConservingPort,
    /// `tooth_to_tooth_kinetic_friction_coefficient / teeth_mean_radius`: the Coulomb force on
    /// the linkage per N.m of contact torque.
    friction_per_torque: f64,
    v_threshold: f64,
}

impl Port {
    fn new(v: &DogVariables, geometry: &Geometry) -> Result<Port, String> {
        let mu = non_negative(
            "tooth_to_tooth_kinetic_friction_coefficient",
            v.tooth_to_tooth_kinetic_friction_coefficient,
        )?;
        Ok(Port {
            linkage: ConservingPort::new(v, geometry)?,
            friction_per_torque: mu / positive("teeth_mean_radius", v.teeth_mean_radius)?,
            v_threshold: positive("v_threshold", v.v_threshold)?,
        })
    }

    /// The tooth friction on the linkage while the teeth carry `tau` (docs/design/dog.md section
    /// 6).
    fn friction(&self, tau: f64) -> Friction {
        Friction {
            force: self.friction_per_torque * tau.abs(),
            v_threshold: self.v_threshold,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    geometry: Geometry,
    law: Law,
    /// Tooth pitch `2 pi / teeth_count`.
    pitch: f64,
    /// The linkage of `shift_linkage_model = ConservingPort`; `None`: `x_S` prescribes it.
    port: Option<Port>,
}

impl Params {
    fn new(v: &DogVariables) -> Result<Params, String> {
        let conserving =
            ShiftLinkageModel::parse(v.shift_linkage_model)? == ShiftLinkageModel::ConservingPort;
        let shafts = shafts(v)?;
        let geometry = Geometry::new(v)?;
        let teeth = positive("teeth_count", v.teeth_count)?;
        if teeth.fract() != 0.0 {
            return Err(format!(
                "teeth_count ({teeth}) must be a whole number",
                teeth = Num(teeth)
            ));
        }
        let pitch = TAU / teeth;
        let backlash = positive("delta_phi_backlash", v.delta_phi_backlash)?;
        if backlash >= pitch {
            return Err(format!(
                "delta_phi_backlash ({backlash}) must be less than the tooth pitch 2 pi / \
                 teeth_count ({pitch})",
                backlash = Num(backlash),
                pitch = Num(pitch)
            ));
        }
        let j_eff = shafts.j_base * shafts.j_follower / (shafts.j_base + shafts.j_follower);
        Ok(Params {
            shafts,
            geometry,
            law: Law {
                k: positive("k_backlash", v.k_backlash)?,
                c: positive("C_backlash", v.C_backlash)?,
                b: 0.5 * backlash,
                j_eff,
            },
            pitch,
            port: if conserving {
                Some(Port::new(v, &geometry)?)
            } else {
                None
            },
        })
    }

    fn total_inertia(&self) -> f64 {
        self.shafts.j_base + self.shafts.j_follower
    }

    /// Where the relative angle `dphi` lies: in a tooth gap (within the play of its centre) or
    /// on the tips between two gaps. Gaps are numbered, so that regions compare exactly.
    fn region(&self, dphi: f64) -> Region {
        // k is integer valued (exact in f64 far beyond any run's number of turns).
        let k = (dphi / self.pitch).round();
        let off = dphi - k * self.pitch;
        if off.abs() <= self.law.b {
            Region::Gap(k)
        } else if off > 0.0 {
            Region::Tips(k)
        } else {
            Region::Tips(k - 1.0)
        }
    }

    /// The centre of gap `k`, always computed the same way.
    fn centre(&self, k: f64) -> f64 {
        k * self.pitch
    }

    /// Indicators of `region`, non-negative while `dphi` stays in it.
    fn region_indicators(&self, region: Region, dphi: f64) -> [f64; 2] {
        let b = self.law.b;
        match region {
            Region::Gap(k) => {
                let centre = self.centre(k);
                [dphi - (centre - b), (centre + b) - dphi]
            }
            Region::Tips(k) => [
                dphi - (self.centre(k) + b),
                (self.centre(k + 1.0) - b) - dphi,
            ],
        }
    }
}

/// Where the teeth are, angularly, while they are not latched. Gaps are numbered by their
/// centres `k pitch` (`k` integer valued).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Region {
    /// Aligned with gap `k`.
    Gap(f64),
    /// On the tips between gaps `k` and `k + 1`.
    Tips(f64),
}

impl Region {
    fn name(self) -> &'static str {
        match self {
            Region::Gap(_) => "teeth aligned with a gap",
            Region::Tips(_) => "teeth on their tips",
        }
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Inputs {
    tau_r: f64,
    tau_h: f64,
    x_s: f64,
    f_s: f64,
}

impl Inputs {
    fn new(v: &DogVariables) -> Inputs {
        Inputs {
            tau_r: v.tau_R,
            tau_h: v.tau_H,
            x_s: v.x_S,
            f_s: v.F_S,
        }
    }

    /// By variable name, for the checks of a saved state.
    fn named(&self) -> [(&'static str, f64); 4] {
        [
            ("tau_R", self.tau_r),
            ("tau_H", self.tau_h),
            ("x_S", self.x_s),
            ("F_S", self.f_s),
        ]
    }
}

/// The teeth's discrete state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Mode {
    Disengaged,
    /// Overlap wanted, but the teeth ride on their tips (the region says between which gaps).
    Blocked,
    /// Engaged in the gap centred at `gap`, in contact regime `regime`.
    Engaged {
        gap: f64,
        regime: Regime,
    },
}

impl Mode {
    fn name(self) -> &'static str {
        match self {
            Mode::Disengaged => "Disengaged",
            Mode::Blocked => "Blocked (teeth on their tips)",
            Mode::Engaged { regime, .. } => regime.name(),
        }
    }
}

/// The conserving-port linkage's state.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LinkState {
    x_e: f64,
    /// The stop the linkage touches (an index into the linkage in use).
    stop: Touching,
    /// The blocking stop at the teeth is up.
    raised: bool,
    /// The linkage has not reached the teeth (`x_e <= g`): the blocking stop is not in reach.
    before_teeth: bool,
    /// `|w| > delta_w_threshold`, and the sign of `w` when that was decided.
    fast: bool,
    side: f64,
    /// The integrator of the linkage while the teeth are latched ([`latched`]).
    solver: Dopri5<2>,
}

/// What the teeth and the linkage exert ([`DynamicBacklash::contact`]).
struct Contact {
    /// The contact torque on the hub (the ring receives `-tau`).
    tau: f64,
    /// The linkage's speed along the engaging direction (0 without the conserving port).
    v_e: f64,
    /// The force on the linkage against engagement.
    f_linkage: f64,
    /// The power the contact damping and the tooth friction dissipate.
    p_loss: f64,
}

/// The motion in plain terms: centre of mass and relative motion, and the energy dissipated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    /// `(J_R phi_R + J_H phi_H) / J` and its speed.
    phi_c: f64,
    w_c: f64,
    /// While engaged `theta` is measured from the gap centre, otherwise it is `dphi`; `w`.
    rel: Relative,
    e_loss: f64,
}

/// The dynamic state of the backlash model: everything but its parameters.
#[derive(Serialize, Deserialize)]
struct Saved {
    teeth: Teeth,
    t: f64,
    s: State,
}

/// The discrete state (and the held inputs and the linkage) of a dynamic state: all of it in
/// Model Exchange, where the importer holds the shafts' motion ([`ode`]).
#[derive(Serialize, Deserialize)]
pub(super) struct Teeth {
    u: Inputs,
    mode: Mode,
    region: Region,
    link: SavedLink,
}

/// The linkage's state without its integrator's settings (which follow from the parameters).
#[derive(Serialize, Deserialize)]
struct SavedLink {
    x_e: f64,
    stop: Touching,
    raised: bool,
    before_teeth: bool,
    fast: bool,
    side: f64,
    solver: Memory<2>,
}

/// A running dynamic-with-backlash Dog Clutch. Plain data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicBacklash {
    p: Params,
    u: Inputs,
    mode: Mode,
    /// The teeth's region while not latched (kept up to date with the conserving port, or
    /// while overlap is wanted).
    region: Region,
    link: LinkState,
    t: f64,
    s: State,
}

impl DynamicBacklash {
    /// The backlash model with its parameters checked, at the start, before any decision.
    pub(super) fn configure(
        v: &DogVariables,
        experiment: &Experiment,
    ) -> Result<DynamicBacklash, String> {
        let p = Params::new(v)?;
        let locked = InitialState::parse(v.initial_state)? == InitialState::Locked;
        let dphi = finite("delta_phi_start", v.delta_phi_start)?;
        // Engaged at the start does not need equal speeds here (the teeth have play).
        let (w_r, w_h) = start_speeds(v, false)?;
        // docs/design/dog.md section 4: the start angle within half a pitch, or within the play
        // when engaged.
        if locked && dphi.abs() > p.law.b {
            return Err(format!(
                "initial_state = Locked requires -delta_phi_backlash / 2 <= delta_phi_start <= \
                 delta_phi_backlash / 2 (delta_phi_start = {dphi}, delta_phi_backlash / 2 = {})",
                Num(p.law.b),
                dphi = Num(dphi)
            ));
        }
        if dphi.abs() > 0.5 * p.pitch {
            return Err(format!(
                "delta_phi_start ({dphi}) must lie within half a tooth pitch, [-pi / teeth_count, \
                 pi / teeth_count] = [{}, {}]",
                Num(-PI / v.teeth_count),
                Num(PI / v.teeth_count),
                dphi = Num(dphi)
            ));
        }
        let g = p.geometry;
        // docs/design/dog.md section 4: an engaged start is fully engaged; otherwise the linkage
        // starts at delta_p_start (conserving port).
        let x_e = if locked {
            g.g + g.h
        } else {
            g.dir * finite("delta_p_start", v.delta_p_start)?
        };
        let j = p.total_inertia();
        let rel = Relative {
            theta: dphi,
            w: w_h - w_r,
        };
        let mode = if locked {
            Mode::Engaged {
                gap: 0.0,
                regime: p.law.regime_at(rel),
            }
        } else {
            Mode::Disengaged
        };
        let rtol = experiment.tolerance;
        let m = DynamicBacklash {
            p,
            u: Inputs::new(v),
            mode,
            region: p.region(dphi),
            link: LinkState {
                x_e,
                stop: None,
                raised: false,
                before_teeth: x_e <= g.g,
                fast: false,
                side: 1.0,
                // The travel to within a 1e-3 part of the tolerance of the linkage's range; the
                // tooth friction energy is a quadrature along it, not in the norm.
                solver: Dopri5::new(rtol, [1e-3 * rtol * (g.g + g.h), 0.0], [true, false]),
            },
            t: experiment.start_time,
            s: State {
                phi_c: p.shafts.j_follower / j * dphi,
                w_c: (p.shafts.j_base * w_r + p.shafts.j_follower * w_h) / j,
                rel,
                e_loss: 0.0,
            },
        };
        Ok(m)
    }

    /// The relative acceleration the external torques alone give, and the centre of mass's.
    fn accelerations(&self) -> (f64, f64) {
        let s = &self.p.shafts;
        (
            self.u.tau_h / s.j_follower - self.u.tau_r / s.j_base,
            (self.u.tau_r + self.u.tau_h) / self.p.total_inertia(),
        )
    }

    /// Actuator force along the engaging direction (conserving port).
    fn f_e(&self) -> f64 {
        self.p.geometry.dir * self.u.f_s
    }

    fn x_e(&self) -> f64 {
        match self.p.port {
            Some(_) => self.link.x_e,
            None => self.p.geometry.dir * self.u.x_s,
        }
    }

    /// The relative angle `dphi`.
    fn dphi(&self) -> f64 {
        match self.mode {
            Mode::Engaged { gap, .. } => gap + self.s.rel.theta,
            _ => self.s.rel.theta,
        }
    }

    /// The linkage state of Model Exchange: the conserving port's position (0 where `x_S`
    /// prescribes the linkage).
    fn linkage_state(&self) -> f64 {
        self.p.port.map_or(0.0, |_| self.link.x_e)
    }

    /// The contact torque on the hub at relative state `rel` (in the latched gap while
    /// engaged), in the current discrete state.
    fn torque_at(&self, rel: Relative) -> f64 {
        match self.mode {
            Mode::Engaged { regime, .. } => -self.p.law.torque(regime, rel),
            _ => 0.0,
        }
    }

    /// The tooth friction on the linkage now (none while the teeth carry no torque).
    fn friction(&self) -> Friction {
        match &self.p.port {
            Some(port) => port.friction(self.torque_at(self.s.rel)),
            None => Friction::NONE,
        }
    }

    /// What the teeth and the linkage exert at relative state `rel` (in the latched gap while
    /// engaged) and linkage position `x_e`, in the current discrete state.
    fn contact(&self, rel: Relative, x_e: f64) -> Contact {
        let tau = self.torque_at(rel);
        let damper = match self.mode {
            Mode::Engaged { regime, .. } => self.p.law.damper_power(regime, rel),
            _ => 0.0,
        };
        let Some(port) = &self.p.port else {
            return Contact {
                tau,
                v_e: 0.0,
                f_linkage: 0.0,
                p_loss: damper,
            };
        };
        // docs/design/dog.md section 6: the stop's force and the tooth friction, along the
        // engaging direction against engagement (the stop's force as a magnitude, as in the
        // friction approximation).
        let friction = port.friction(tau);
        let link = &self.link;
        let linkage: &Linkage = port.linkage.linkage(link.raised);
        let (f, stop) = (self.f_e(), link.stop);
        let v_e = linkage.velocity_with(stop, x_e, f, friction, None);
        let f_stop = stop.map_or(0.0, |i| linkage.stop_force_at(i, x_e, v_e));
        let f_tooth = friction.at(v_e);
        Contact {
            tau,
            v_e,
            f_linkage: f_stop + f_tooth,
            p_loss: damper + f_tooth * v_e,
        }
    }

    /// The state derivatives (the layout of [`state`]) with the shafts at speeds `w_r`,
    /// `w_h`, under the external torques and the contact `c`: their accelerations, the
    /// dissipated power, no heating.
    fn rates(&self, c: &Contact, w_r: f64, w_h: f64) -> [f64; state::NX] {
        let (a_r, a_h) = self
            .p
            .shafts
            .accelerations(false, self.u.tau_r, self.u.tau_h, c.tau);
        [w_r, w_h, a_r, a_h, c.p_loss, 0.0]
    }

    /// Writes what follows from the discrete state, the shafts' speeds `w_r`, `w_h`, the
    /// relative state `rel` and the linkage position `x_e` into `v`: the torque, the
    /// linkage's outputs, the modes, the losses, and the state derivatives
    /// ([`DynamicBacklash::rates`], the linkage's speed where it moves by its own dynamics).
    fn write_teeth(&self, (w_r, w_h): (f64, f64), rel: Relative, x_e: f64, v: &mut DogVariables) {
        let c = self.contact(rel, x_e);
        v.tau = c.tau;
        v.X = self.p.geometry.dir * x_e;
        let held = self
            .p
            .port
            .is_some_and(|port| self.link.raised && self.link.stop == Some(port.linkage.block));
        v.mode = match self.mode {
            Mode::Disengaged if held => 1,
            Mode::Disengaged => 0,
            Mode::Blocked => 1,
            Mode::Engaged { regime, .. } if regime.in_contact() => 3,
            Mode::Engaged { .. } => 2,
        };
        v.engaged = v.mode >= 2;
        // The shafts turn together (up to the contact deflection) while the teeth push.
        v.locked = v.mode == 3;
        (v.F_linkage, v.P_loss) = (c.f_linkage, c.p_loss);
        write_rates(&self.rates(&c, w_r, w_h), (self.linkage_state(), c.v_e), v);
    }

    /// Whether the linkage overlaps the teeth by `z`: with the conserving port not while it
    /// presses into the raised blocking stop (a stop pushed in that far by a huge force still
    /// blocks).
    fn overlap_reached(&self) -> bool {
        latched::unlatch_indicator(&self.p.geometry, self.x_e()) >= 0.0
            && !(self.p.port.is_some() && self.link.raised)
    }

    /// Whether the teeth's region (and, with the conserving port, the speed band) is tracked:
    /// with the conserving port while the linkage is at or past the teeth, where the blocking
    /// stop acts (before them it is decided on arrival); with the physical signal while the
    /// overlap is reached.
    fn tracks_region(&self) -> bool {
        match self.p.port {
            Some(_) => !self.link.before_teeth,
            None => self.overlap_reached(),
        }
    }

    /// The contact regime of the relative state, decided from scratch while latched, with
    /// the stored energy accounted for; the change, if there is one. It follows the state:
    /// re-decided at every communication point, as any discrete state is
    /// (docs/design/numerics.md), and first at every event of Model Exchange.
    fn next_regime(&mut self) -> Option<Transition> {
        let Mode::Engaged { gap, regime } = self.mode else {
            return None;
        };
        let now = self.p.law.regime_at(self.s.rel);
        if now == regime {
            return None;
        }
        let theta = self.s.rel.theta;
        self.s.e_loss += self.p.law.potential(regime, theta) - self.p.law.potential(now, theta);
        self.mode = Mode::Engaged { gap, regime: now };
        Some(Transition {
            from: regime.name(),
            to: now.name(),
        })
    }

    /// Decides the discrete state at `self.t`, one part per pass, logging each change.
    fn decide(&mut self, report: &mut StepReport) {
        for _ in 0..MAX_PASSES {
            let Some(transition) = self.next_change() else {
                return;
            };
            let _ = report.push(Event {
                t: self.t,
                transition,
            });
        }
    }

    /// The first part of the discrete state that does not hold, changed; `None` when all hold.
    fn next_change(&mut self) -> Option<Transition> {
        let x_e = self.x_e();
        let dphi = self.dphi();
        if let Mode::Engaged { .. } = self.mode {
            if !self.overlap_reached() {
                return self.switch(Mode::Disengaged);
            }
            let port = self.p.port.as_ref()?;
            let stop = port
                .linkage
                .open
                .contact_with(x_e, self.f_e(), self.friction());
            return self.change_stop(stop);
        }
        if let Some(port) = &self.p.port {
            let before_teeth = x_e <= self.p.geometry.g;
            if before_teeth != self.link.before_teeth {
                self.link.before_teeth = before_teeth;
                return Some(Transition {
                    from: teeth_name(!before_teeth),
                    to: teeth_name(before_teeth),
                });
            }
            if !before_teeth {
                let w = self.s.rel.w;
                let fast = w.abs() > port.linkage.delta_w_threshold;
                self.link.side = if w >= 0.0 { 1.0 } else { -1.0 };
                if fast != self.link.fast {
                    self.link.fast = fast;
                    return Some(Transition {
                        from: speed_name(!fast),
                        to: speed_name(fast),
                    });
                }
            }
        }
        if self.tracks_region() {
            let region = self.p.region(dphi);
            if region != self.region {
                let from = self.region.name();
                self.region = region;
                return Some(Transition {
                    from,
                    to: region.name(),
                });
            }
        }
        if let Some(port) = &self.p.port {
            // docs/design/dog.md sections 4 and 6: at the teeth, the blocking stop holds the
            // linkage at x_e = g while engagement is not allowed; teeth that fall out of alignment
            // before they latch push the linkage back onto it. Before the teeth it acts on arrival.
            let link = &mut self.link;
            let allowed = matches!(self.region, Region::Gap(_)) && !link.fast;
            let raised = !link.before_teeth && !allowed;
            if raised != link.raised {
                link.raised = raised;
                // The blocking linkage is the open one with the blocking stop appended: the
                // other stops keep their indices.
                if link.stop == Some(port.linkage.block) {
                    link.stop = None;
                }
                return Some(Transition {
                    from: raised_name(!raised),
                    to: raised_name(raised),
                });
            }
            let stop = port.linkage.linkage(raised).contact_at(x_e, self.f_e());
            if stop != self.link.stop {
                return self.change_stop(stop);
            }
        }
        match (self.mode, self.region, self.overlap_reached()) {
            (Mode::Blocked, _, false) => self.switch(Mode::Disengaged),
            (_, Region::Gap(k), true) => {
                let centre = self.p.centre(k);
                let rel = Relative {
                    theta: dphi - centre,
                    ..self.s.rel
                };
                self.switch(Mode::Engaged {
                    gap: centre,
                    regime: self.p.law.regime_at(rel),
                })
            }
            (Mode::Disengaged, Region::Tips(_), true) => self.switch(Mode::Blocked),
            _ => None,
        }
    }

    fn change_stop(&mut self, stop: Touching) -> Option<Transition> {
        let port = self.p.port.as_ref()?;
        let link = &mut self.link;
        if stop == link.stop {
            return None;
        }
        let from = port.linkage.stop_name(link.stop, link.raised);
        link.stop = stop;
        Some(Transition {
            from,
            to: port.linkage.stop_name(stop, link.raised),
        })
    }

    /// Enters `next`, rewriting the relative angle for the latched gap.
    fn switch(&mut self, next: Mode) -> Option<Transition> {
        let gap_of = |m: Mode| match m {
            Mode::Engaged { gap, .. } => gap,
            _ => 0.0,
        };
        // Teeth let go under load: the energy they held is dissipated.
        if let Mode::Engaged { regime, .. } = self.mode {
            self.s.e_loss += self.p.law.potential(regime, self.s.rel.theta);
        }
        // Latching needs the blocking stop down: the linkage is the open one, its contact
        // decided afresh with the tooth friction.
        if let Mode::Engaged { .. } = next {
            self.link.stop = None;
        }
        self.s.rel.theta += gap_of(self.mode) - gap_of(next);
        let from = self.mode.name();
        self.mode = next;
        Some(Transition {
            from,
            to: next.name(),
        })
    }

    /// Advances the latched teeth by the exact contact law, and the conserving-port linkage
    /// with them, up to `left` or to the instant the teeth are pulled out of the gap. Returns
    /// the time advanced.
    fn step_latched(&mut self, left: f64, a: f64, report: &mut StepReport) -> Result<f64, String> {
        let Mode::Engaged { gap, mut regime } = self.mode else {
            unreachable!("only called while engaged");
        };
        let mut follow = Follow {
            p: &self.p,
            f: self.f_e(),
            link: &mut self.link,
            report,
            t0: self.t,
            e_tooth: 0.0,
            stopped: None,
            error: None,
        };
        let (loss, guard) = self
            .p
            .law
            .advance(&mut regime, &mut self.s.rel, a, left, &mut follow)
            .map_err(|m| format!("at t = {}: {m}", Num(self.t)))?;
        let (e_tooth, stopped, error) = (follow.e_tooth, follow.stopped, follow.error);
        if let Some(after) = guard {
            report.chatter = Some(ChatterGuard {
                t: self.t + after,
                reason: "too many tooth contact changes in one step",
                mode: regime.name(),
            });
        }
        if let Some(message) = error {
            return Err(message);
        }
        self.s.e_loss += loss + e_tooth;
        self.mode = Mode::Engaged { gap, regime };
        Ok(stopped.unwrap_or(left))
    }

    /// Advances the unlatched teeth (free relative motion) and the linkage's closed form to the
    /// first event or the end of a monotone piece. Returns the time advanced.
    fn step_unlatched(&mut self, left: f64, a: f64) -> f64 {
        let m = Motion::Free { s0: self.s.rel, a };
        let path = self.p.port.map(|port| {
            port.linkage.linkage(self.link.raised).trajectory(
                self.link.stop,
                self.link.x_e,
                self.f_e(),
            )
        });
        // Every indicator is monotone up to the turning point of dphi (w is linear in time,
        // the linkage's closed form monotone): their end values show a crossing.
        let least = time_tolerance(self.t, left).min(left);
        let h = left.min(m.next_extremum(1.0, 0.0, 0.0)).max(least);
        let g = |t: f64| {
            let x_e = path.map_or(self.x_e(), |path| path.position(t));
            self.unlatched_indicators(m.at(t), x_e)
        };
        let end = first_crossing(0.0, &g(0.0), h, &g(h), g).map_or(h, |(_, te)| te);
        self.s.rel = m.at(end);
        if let Some(path) = path {
            self.link.x_e = path.position(end);
        }
        end
    }

    /// The indicators while the teeth are not latched, at relative state `rel` and linkage
    /// position `x_e`; each non-negative while the discrete state holds. Their layout follows
    /// the discrete state alone (the region is tracked where [`DynamicBacklash::tracks_region`]
    /// held when it was decided), so that Model Exchange may compare them across its steps.
    fn unlatched_indicators(&self, rel: Relative, x_e: f64) -> Indicators {
        let mut ind = Indicators::NONE;
        let g = &self.p.geometry;
        let over = latched::unlatch_indicator(g, x_e);
        let region = |ind: &mut Indicators| {
            ind.extend(|out| {
                out[..2].copy_from_slice(&self.p.region_indicators(self.region, rel.theta));
                2
            })
        };
        let Some(port) = &self.p.port else {
            // With the physical signal the overlap is reached exactly while the teeth are
            // blocked (they engage where it is reached in a gap): the region, and the overlap
            // falling below the threshold; disengaged, the overlap reaching it (constant over a
            // Co-Simulation step, where x_S is held; the importer's x_S moves in Model
            // Exchange).
            if self.mode == Mode::Blocked {
                region(&mut ind);
                ind.push(over);
            } else {
                ind.push(-over);
            }
            return ind;
        };
        let link = &self.link;
        if !link.before_teeth {
            region(&mut ind);
        }
        let f = self.f_e();
        ind.extend(|out| {
            port.linkage
                .linkage(link.raised)
                .indicators(link.stop, x_e, f, out)
        });
        if link.before_teeth {
            ind.push(g.g - x_e);
        } else {
            ind.push(x_e - g.g);
            let dwt = port.linkage.delta_w_threshold;
            if link.fast {
                ind.push(link.side * rel.w - dwt);
            } else {
                ind.push(dwt - rel.w);
                ind.push(dwt + rel.w);
            }
            // The overlap reaching the threshold (the teeth latch there), unless the blocking
            // stop is up.
            if !link.raised {
                ind.push(-over);
            }
        }
        ind
    }

    /// Every indicator of the discrete state at relative state `rel` (in the latched gap while
    /// engaged) and linkage position `x_e`: latched, the contact regime's, the linkage's stops
    /// (with the tooth friction) and the overlap above the threshold; else
    /// [`DynamicBacklash::unlatched_indicators`].
    fn indicators_at(&self, rel: Relative, x_e: f64) -> Indicators {
        let Mode::Engaged { regime, .. } = self.mode else {
            return self.unlatched_indicators(rel, x_e);
        };
        let mut ind = Indicators::NONE;
        ind.extend(|out| self.p.law.indicators(regime, rel, out));
        if let Some(port) = &self.p.port {
            let v_e = self.contact(rel, x_e).v_e;
            ind.extend(|out| {
                port.linkage
                    .open
                    .indicators_at(self.link.stop, x_e, v_e, out)
            });
        }
        ind.push(latched::unlatch_indicator(&self.p.geometry, x_e));
        ind
    }
}

/// The backlash model's own event loop behind the stepping of every model.
impl Running<DogVariables> for DynamicBacklash {
    /// Decides the discrete state at the start time.
    fn start(&mut self, _v: &DogVariables, report: &mut StepReport) -> Result<(), String> {
        report.clear();
        self.decide(report);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &DogVariables,
        t_end: f64,
        report: &mut StepReport,
    ) -> Result<(), String> {
        report.clear();
        self.u = Inputs::new(v);
        let _ = self.next_regime();
        self.decide(report);
        let (a, a_c) = self.accelerations();
        let mut pieces = 0;
        while self.t < t_end {
            pieces += 1;
            if pieces > MAX_PIECES {
                return Err(format!(
                    "at t = {}: more than {MAX_PIECES} pieces of motion within one step to \
                     t = {t_end} (the teeth passing by, the linkage's contacts): the \
                     communication step is far too long; use shorter steps",
                    Num(self.t),
                    t_end = Num(t_end)
                ));
            }
            let left = t_end - self.t;
            let h = match self.mode {
                Mode::Engaged { .. } => self.step_latched(left, a, report)?,
                _ => self.step_unlatched(left, a),
            };
            // The centre of mass has no events: it is advanced over each piece as it comes.
            let s = &mut self.s;
            s.phi_c += h * (s.w_c + 0.5 * a_c * h);
            s.w_c += a_c * h;
            self.t = if h >= left { t_end } else { self.t + h };
            self.decide(report);
        }
        Ok(())
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn write_outputs(&self, v: &mut DogVariables) {
        let (j_r, j_h) = (self.p.shafts.j_base, self.p.shafts.j_follower);
        let j = j_r + j_h;
        let dphi = self.dphi();
        let s = &self.s;
        v.w_R = s.w_c - j_h / j * s.rel.w;
        v.w_H = s.w_c + j_r / j * s.rel.w;
        v.phi_R = s.phi_c - j_h / j * dphi;
        v.phi_H = s.phi_c + j_r / j * dphi;
        v.w = s.rel.w;
        v.dphi = dphi;
        v.E_loss = s.e_loss;
        v.T = v.temperature_start;
        self.write_teeth((v.w_R, v.w_H), s.rel, self.x_e(), v);
    }

    /// The shafts need no numerical integrator; the latched linkage's integrator steps.
    fn statistics(&self) -> (u64, u64) {
        (self.link.solver.accepted, self.link.solver.rejected)
    }

    fn save(&self) -> Result<Vec<u8>, String> {
        encode(&Saved {
            teeth: self.teeth(),
            t: self.t,
            s: self.s,
        })
    }

    fn install(&mut self, state: &[u8]) -> Result<(), String> {
        let saved: Saved = decode(state)?;
        let s = &saved.s;
        for (field, v) in [
            ("t", saved.t),
            ("s.phi_c", s.phi_c),
            ("s.w_c", s.w_c),
            ("s.rel.theta", s.rel.theta),
            ("s.rel.w", s.rel.w),
            ("s.e_loss", s.e_loss),
        ] {
            finite(field, v)?;
        }
        self.install_teeth(&saved.teeth)?;
        (self.t, self.s) = (saved.t, saved.s);
        Ok(())
    }
}

impl DynamicBacklash {
    fn teeth(&self) -> Teeth {
        let link = &self.link;
        Teeth {
            u: self.u,
            mode: self.mode,
            region: self.region,
            link: SavedLink {
                x_e: link.x_e,
                stop: link.stop,
                raised: link.raised,
                before_teeth: link.before_teeth,
                fast: link.fast,
                side: link.side,
                solver: link.solver.memory(),
            },
        }
    }

    /// Takes `saved` over after checking it: gaps must be numbered by whole numbers, the
    /// latched gap's centre one of them; the linkage contact a stop of the linkage in use (the
    /// open one while latched, whose blocking stop is down; none without the conserving port).
    fn install_teeth(&mut self, saved: &Teeth) -> Result<(), String> {
        running::held_inputs(&saved.u.named())?;
        let link = &saved.link;
        finite("link.x_e", link.x_e)?;
        let (Region::Gap(k) | Region::Tips(k)) = saved.region;
        if !(k.is_finite() && k.fract() == 0.0) {
            return Err(format!(
                "region ({k}): a gap's number must be a whole number",
                k = Num(k)
            ));
        }
        let latched = match saved.mode {
            Mode::Engaged { gap, .. } => {
                if !(gap.is_finite() && gap == self.p.centre((gap / self.p.pitch).round())) {
                    return Err(format!(
                        "mode's gap ({gap}) must be the centre of a gap, a whole number of \
                         tooth pitches 2 pi / teeth_count ({pitch})",
                        gap = Num(gap),
                        pitch = Num(self.p.pitch)
                    ));
                }
                true
            }
            Mode::Disengaged | Mode::Blocked => false,
        };
        if link.raised && (latched || self.p.port.is_none()) {
            return Err(
                "link.raised (true) must be false while the teeth are latched or without the \
                 conserving port: the blocking stop is down then"
                    .to_owned(),
            );
        }
        let linkage = self
            .p
            .port
            .as_ref()
            .map(|port| port.linkage.linkage(link.raised));
        running::stop("link.stop", link.stop, linkage)?;
        running::sign("link.side", link.side)?;
        self.link.solver.install(&link.solver)?;
        (self.u, self.mode, self.region) = (saved.u, saved.mode, saved.region);
        let l = &mut self.link;
        (l.x_e, l.stop, l.raised, l.before_teeth, l.fast, l.side) = (
            link.x_e,
            link.stop,
            link.raised,
            link.before_teeth,
            link.fast,
            link.side,
        );
        Ok(())
    }
}

fn speed_name(fast: bool) -> &'static str {
    if fast {
        "|w| above delta_w_threshold"
    } else {
        "|w| within delta_w_threshold"
    }
}

fn raised_name(raised: bool) -> &'static str {
    if raised {
        "blocking stop raised (teeth not aligned or |w| above delta_w_threshold)"
    } else {
        "blocking stop lowered (engagement allowed)"
    }
}

/// Follows the latched linkage along the exact relative motion, and logs the regime changes.
struct Follow<'a> {
    p: &'a Params,
    f: f64,
    link: &'a mut LinkState,
    report: &'a mut StepReport,
    t0: f64,
    e_tooth: f64,
    /// The time from the start of the step at which the teeth were pulled out.
    stopped: Option<f64>,
    error: Option<String>,
}

impl Follower for &mut Follow<'_> {
    fn piece(&mut self, at: f64, h: f64, regime: Regime, m: &Motion) -> Option<f64> {
        let port = self.p.port.as_ref()?;
        let (t0, report) = (self.t0 + at, &mut *self.report);
        let followed = latched::follow(
            port,
            &self.p.law,
            &self.p.geometry,
            regime,
            m,
            h,
            self.f,
            self.link,
            |t, transition| {
                let _ = report.push(Event {
                    t: t0 + t,
                    transition,
                });
            },
        );
        let stop = match followed {
            Ok(followed) => {
                self.e_tooth += followed.e_tooth;
                followed.unlatched?
            }
            Err(message) => {
                self.error = Some(format!("at t = {t0}: {message}", t0 = Num(t0)));
                0.0
            }
        };
        self.stopped = Some(at + stop);
        Some(stop)
    }

    fn changed(&mut self, at: f64, from: Regime, to: Regime) {
        let _ = self.report.push(Event {
            t: self.t0 + at,
            transition: Transition {
                from: from.name(),
                to: to.name(),
            },
        });
    }
}
