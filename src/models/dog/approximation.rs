//! Friction clutch approximation (docs/design/dog.md section 3): a Fundamental Friction Clutch
//! whose torque limit follows the tooth overlap,
//!
//! ```text
//! f     = clamp((delta - z) / (h - z), 0, 1)      delta = x_e - g, the tooth overlap
//! T_max = T_max_const, or the table T_max_vector over temperature_vector (thermal port)
//! tau_S = tau_K = f T_max
//! ```
//!
//! with the lock/unlock state machine of [`crate::physics::friction`]. The linkage position is
//! prescribed (`x_S`, physical signal) or follows the force `F_S` on a massless linkage with stops
//! (conserving port, docs/design/dog.md section 6): the back hard stop at `x_e = 0`, the end stop
//! at full engagement `x_e = g + h`, and a blocking stop at `x_e = g` while the relative speed is
//! above `delta_w_threshold`, raised only while the teeth have not met yet (`x_e <= g`). All stops
//! use `k_hard_stop` and `c_hard_stop`.

use crate::instance::Experiment;
use crate::integrator::{Exact, Hybrid, Indicators, Rhs, Simulation, StepError, Transition};
use crate::physics::friction::{self, ClutchMode, Contact};
use crate::physics::linkage::{self, Trajectory};
use crate::physics::shafts::Shafts;
use crate::physics::table::{Axis, Table1};
use crate::physics::thermal::ThermalMass;
use crate::variables::Num;
use serde::{Deserialize, Serialize};

use super::port::{ConservingPort, teeth_name};
use super::{DogVariables, Geometry, shafts, start_speeds, write_rates, write_shafts};
use crate::models::friction_clutch::{self, FrictionClutch};
use crate::models::running::{self, HeldMode, System};
use crate::models::shared::{self, *};

use super::state::*;

/// Maximum transmitted torque: constant, or over temperature with the thermal port.
// The table makes one variant large; boxing it would put the model state on the heap, and that
// state must stay plain data (copied for FMU states, no allocation).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
enum MaxTorque {
    Constant(f64),
    Thermal { table: Table1, mass: ThermalMass },
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    geometry: Geometry,
    max_torque: MaxTorque,
    teeth_mean_radius: f64,
    w_tol: f64,
    /// The linkage of `shift_linkage_model = ConservingPort`; `None`: `x_S` prescribes it.
    port: Option<ConservingPort>,
}

impl Params {
    fn new(v: &DogVariables) -> Result<Params, String> {
        let geometry = Geometry::new(v)?;
        let max_torque = if v.has_thermal_port {
            let interpolation = shared::interpolation(v.interpolation_method)?;
            let extrapolation = shared::extrapolation(v.extrapolation_method)?;
            let axis = Axis::new(
                "temperature_vector",
                "n_T",
                v.n_T,
                &v.temperature_vector,
                interpolation,
            )?;
            let table = Table1::new(
                axis,
                "T_max_vector",
                &v.T_max_vector,
                interpolation,
                extrapolation,
            )?;
            each_positive("T_max_vector", &v.T_max_vector[..axis.breakpoints().len()])?;
            MaxTorque::Thermal {
                table,
                mass: ThermalMass {
                    heat_capacity: positive("thermal_mass", v.thermal_mass)?,
                },
            }
        } else {
            MaxTorque::Constant(positive("T_max_const", v.T_max_const)?)
        };
        let conserving =
            ShiftLinkageModel::parse(v.shift_linkage_model)? == ShiftLinkageModel::ConservingPort;
        Ok(Params {
            shafts: shafts(v)?,
            geometry,
            max_torque,
            teeth_mean_radius: positive("teeth_mean_radius", v.teeth_mean_radius)?,
            w_tol: positive("w_tol", v.w_tol)?,
            port: if conserving {
                Some(ConservingPort::new(v, &geometry)?)
            } else {
                None
            },
        })
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Inputs {
    tau_r: f64,
    tau_h: f64,
    x_s: f64,
    f_s: f64,
    q_t: f64,
}

impl Inputs {
    fn new(v: &DogVariables) -> Inputs {
        Inputs {
            tau_r: v.tau_R,
            tau_h: v.tau_H,
            x_s: v.x_S,
            f_s: v.F_S,
            q_t: v.Q_T,
        }
    }

    /// By variable name, for the checks of a saved state.
    fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("tau_R", self.tau_r),
            ("tau_H", self.tau_h),
            ("x_S", self.x_s),
            ("F_S", self.f_s),
            ("Q_T", self.q_t),
        ]
    }
}

/// Where the tooth overlap `delta` lies on the lever law `f = clamp((delta - z) / (h - z))`:
/// its kinks are events, so that `f` is smooth within a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Lever {
    /// `delta <= z`: `f = 0`.
    Clear,
    /// `z < delta < h`: `f` rises linearly.
    Ramp,
    /// `delta >= h`: `f = 1`.
    Full,
}

impl Lever {
    fn at(g: &Geometry, delta: f64) -> Lever {
        if delta <= g.z {
            Lever::Clear
        } else if delta < g.h {
            Lever::Ramp
        } else {
            Lever::Full
        }
    }

    /// `f` of the lever law in this region (the ramp continued, so that it is smooth).
    fn f(self, g: &Geometry, delta: f64) -> f64 {
        match self {
            Lever::Clear => 0.0,
            Lever::Ramp => (delta - g.z) / (g.h - g.z),
            Lever::Full => 1.0,
        }
    }

    /// Indicators, non-negative while the region holds.
    fn indicators(self, g: &Geometry, delta: f64) -> [f64; 2] {
        match self {
            Lever::Clear => [g.z - delta, 1.0],
            Lever::Ramp => [delta - g.z, g.h - delta],
            Lever::Full => [delta - g.h, 1.0],
        }
    }

    fn name(self) -> &'static str {
        match self {
            Lever::Clear => "tooth overlap below overlap_length_threshold",
            Lever::Ramp => "tooth overlap between overlap_length_threshold and tooth_height",
            Lever::Full => "tooth overlap at tooth_height",
        }
    }
}

/// The discrete state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Mode {
    clutch: ClutchMode,
    /// The slip is within `w_tol` (the lock band, [`friction::slipping_indicators`]).
    in_band: bool,
    lever: Lever,
    /// Region of the temperature table (thermal port).
    seg_t: usize,
    /// Conserving port: which stop the linkage touches, and whether the blocking stop is up.
    stop: linkage::Touching,
    blocked: bool,
    /// The linkage has not reached the teeth yet (`x_e <= g`).
    before_teeth: bool,
    /// The sign of the relative speed at the last decision (conserving port).
    side: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Clutch {
    p: Params,
    u: Inputs,
    mode: Mode,
    /// Conserving port: the linkage's exact motion since the given time.
    linkage_path: (f64, Trajectory),
}

/// Everything that follows from the state in the current mode.
struct Quantities {
    w: f64,
    x_e: f64,
    /// Actuator force along the engaging direction (conserving port).
    f_e: f64,
    /// `f T_max`: the kinetic torque and the static limit.
    tau_max: f64,
    /// Force of the stop in contact (conserving port).
    f_stop: f64,
    tau: f64,
    p_loss: f64,
}

impl Clutch {
    fn f_e(&self) -> f64 {
        self.p.geometry.dir * self.u.f_s
    }

    fn quantities(&self, t: f64, x: &[f64; NX]) -> Quantities {
        let p = &self.p;
        let w = x[W_H] - x[W_R];
        let x_e = self.x_e(t);
        let f_e = self.f_e();
        let f = self.mode.lever.f(&p.geometry, x_e - p.geometry.g);
        let t_max = match &p.max_torque {
            MaxTorque::Constant(t_max) => *t_max,
            MaxTorque::Thermal { table, .. } => table.eval(self.mode.seg_t, x[TEMP]).max(0.0),
        };
        let tau_max = f * t_max;
        let f_stop = match (&p.port, self.mode.stop) {
            (Some(port), Some(i)) => {
                port.linkage(self.mode.blocked)
                    .stop_force(Some(i), i, x_e, f_e)
            }
            _ => 0.0,
        };
        let s = self.mode.clutch.sign();
        let (tau, p_loss) = match self.mode.clutch {
            ClutchMode::Locked => (self.required_torque(), 0.0),
            _ => (-s * tau_max, s * w * tau_max),
        };
        Quantities {
            w,
            x_e,
            f_e,
            tau_max,
            f_stop,
            tau,
            p_loss,
        }
    }

    fn required_torque(&self) -> f64 {
        self.p.shafts.required_torque(self.u.tau_r, self.u.tau_h)
    }

    fn contact_of(&self, q: &Quantities) -> Contact {
        let w_dot = match self.mode.clutch {
            ClutchMode::Locked => 0.0,
            _ => self
                .p
                .shafts
                .slip_acceleration(self.u.tau_r, self.u.tau_h, q.tau),
        };
        Contact {
            w: q.w,
            w_dot,
            tau_s: q.tau_max,
            engaged: q.tau_max > 0.0,
            tau_req: self.required_torque(),
        }
    }
}

fn blocked_name(blocked: bool) -> &'static str {
    if blocked {
        "engagement blocked (|w| above delta_w_threshold)"
    } else {
        "engagement allowed"
    }
}

impl Rhs<NX> for Clutch {
    /// docs/design/dog.md sections 1 and 3 with the friction sign of the mode.
    fn derivatives(&self, t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        // Locked, the friction quantities are not needed.
        let q = (self.mode.clutch != ClutchMode::Locked).then(|| self.quantities(t, x));
        *dx = self.rates(x, q.as_ref());
    }
}

impl Clutch {
    /// The state derivatives at `x` from its quantities (`None` when locked, where they are
    /// not needed).
    fn rates(&self, x: &[f64; NX], q: Option<&Quantities>) -> [f64; NX] {
        let locked = self.mode.clutch == ClutchMode::Locked;
        let (tau, p_loss) = match q {
            Some(q) if !locked => (q.tau, q.p_loss),
            _ => (0.0, 0.0),
        };
        let mut dx = [0.0; NX];
        (dx[W_R], dx[W_H]) = self
            .p
            .shafts
            .accelerations(locked, self.u.tau_r, self.u.tau_h, tau);
        dx[PHI_R] = x[W_R];
        dx[PHI_H] = x[W_H];
        dx[E_LOSS] = p_loss;
        dx[TEMP] = match &self.p.max_torque {
            MaxTorque::Thermal { mass, .. } => mass.temperature_rate(p_loss, self.u.q_t),
            MaxTorque::Constant(_) => 0.0,
        };
        dx
    }
}

impl HeldInputs<NX> for Clutch {
    type Inputs = Inputs;
    fn held(&mut self) -> &mut Inputs {
        &mut self.u
    }
    fn x_e(&self, t: f64) -> f64 {
        match &self.p.port {
            None => self.p.geometry.dir * self.u.x_s,
            Some(_) => {
                let (t0, path) = &self.linkage_path;
                path.position(t - t0)
            }
        }
    }
    fn restart_linkage(&mut self, t: f64, x_e: f64) {
        if let Some(port) = &self.p.port {
            let path = port
                .linkage(self.mode.blocked)
                .trajectory(self.mode.stop, x_e, self.f_e());
            self.linkage_path = (t, path);
        }
    }
}

impl FrictionClutch<NX> for Clutch {
    /// Before the teeth, blocked, the linkage contact, the lever region and the temperature
    /// region.
    const DISCRETE_PARTS: usize = 5;

    /// Decides the first part of the discrete state other than the friction mode that does
    /// not hold: linkage contact and blocking, lever region, temperature table region.
    fn next_discrete(&mut self, t: f64, x: &[f64; NX]) -> Result<Option<Transition>, StepError> {
        let q = self.quantities(t, x);
        let g = self.p.geometry;
        let lever = Lever::at(&g, q.x_e - g.g);
        if let Some(port) = &self.p.port {
            // The blocking stop is raised only before the teeth meet (x_e <= g): teeth
            // already inside are not pushed out when the speeds part.
            self.mode.side = if q.w >= 0.0 { 1.0 } else { -1.0 };
            let before_teeth = q.x_e <= g.g;
            if before_teeth != self.mode.before_teeth {
                self.mode.before_teeth = before_teeth;
                return Ok(Some(Transition {
                    from: teeth_name(!before_teeth),
                    to: teeth_name(before_teeth),
                }));
            }
            let fast = q.w.abs() > port.delta_w_threshold;
            let blocked = fast && (self.mode.blocked || before_teeth);
            if blocked != self.mode.blocked {
                self.mode.blocked = blocked;
                // The other linkage has other stops: decided on the next pass.
                self.mode.stop = None;
                return Ok(Some(Transition {
                    from: blocked_name(!blocked),
                    to: blocked_name(blocked),
                }));
            }
            let linkage = port.linkage(self.mode.blocked);
            let stop = linkage.contact_at(q.x_e, q.f_e);
            if stop != self.mode.stop {
                let from = port.stop_name(self.mode.stop, self.mode.blocked);
                self.mode.stop = stop;
                return Ok(Some(Transition {
                    from,
                    to: port.stop_name(stop, self.mode.blocked),
                }));
            }
        }
        if lever != self.mode.lever {
            let from = self.mode.lever.name();
            self.mode.lever = lever;
            return Ok(Some(Transition {
                from,
                to: lever.name(),
            }));
        }
        if let MaxTorque::Thermal { table, .. } = &self.p.max_torque {
            let seg = table
                .axis()
                .segment(x[TEMP], table.extrapolation(), "T")
                .map_err(|e| StepError::new(format!("at t = {t}: {e}", t = Num(t))))?;
            if seg != self.mode.seg_t {
                self.mode.seg_t = seg;
                return Ok(Some(Transition {
                    from: "T in a temperature_vector interval",
                    to: "T in the adjacent interval",
                }));
            }
        }
        Ok(None)
    }
    /// Enters friction mode `to`, merging the speeds when it is Locked; the merge loss goes to
    /// `E_loss` and, with the thermal port, heats the thermal mass (as for the Cone).
    fn switch(&mut self, to: Option<ClutchMode>, x: &mut [f64; NX]) -> Option<Transition> {
        let to = to?;
        let from = self.mode.clutch;
        if to == ClutchMode::Locked {
            let loss = self.p.shafts.merge_at(x, W_R, W_H);
            x[E_LOSS] += loss;
            if let MaxTorque::Thermal { mass, .. } = &self.p.max_torque {
                x[TEMP] += loss / mass.heat_capacity;
            }
            self.mode.in_band = true;
        }
        self.mode.clutch = to;
        Some(Transition {
            from: from.name(),
            to: to.name(),
        })
    }

    fn contact(&self, t: f64, x: &[f64; NX]) -> Contact {
        self.contact_of(&self.quantities(t, x))
    }

    fn friction_state(&mut self) -> (ClutchMode, &mut bool) {
        (self.mode.clutch, &mut self.mode.in_band)
    }

    fn slip(&self, x: &[f64; NX]) -> (f64, f64) {
        (x[W_H] - x[W_R], self.p.w_tol)
    }
}

impl Hybrid<NX> for Clutch {
    fn indicators(&self, t: f64, x: &[f64; NX]) -> Indicators {
        let q = self.quantities(t, x);
        let g = &self.p.geometry;
        let mut ind = Indicators::NONE;
        if let Some(port) = &self.p.port {
            let linkage = port.linkage(self.mode.blocked);
            ind.extend(|out| linkage.indicators(self.mode.stop, q.x_e, q.f_e, out));
            // Blocked: until the speeds come within delta_w_threshold, approached from the side
            // of the last decision (so a relative speed passing through the band within a step
            // is seen). Before the teeth meet: until the speeds part on either side.
            let dwt = port.delta_w_threshold;
            // Whether the teeth have met: the blocking stop is raised only before.
            ind.push(if self.mode.before_teeth {
                g.g - q.x_e
            } else {
                q.x_e - g.g
            });
            if self.mode.blocked {
                ind.push(self.mode.side * q.w - dwt);
            } else if self.mode.before_teeth {
                ind.push(dwt - q.w);
                ind.push(dwt + q.w);
            }
            ind.extend(|out| {
                out[..2].copy_from_slice(&self.mode.lever.indicators(g, q.x_e - g.g));
                2
            });
        }
        if let MaxTorque::Thermal { table, .. } = &self.p.max_torque {
            ind.extend(|out| {
                out[..2].copy_from_slice(&table.axis().edges(self.mode.seg_t, x[TEMP]));
                2
            });
        }
        let (mode, in_band, c) = (self.mode.clutch, self.mode.in_band, self.contact_of(&q));
        ind.extend(|out| friction::indicators(mode, &c, self.p.w_tol, in_band, out));
        ind
    }

    /// One pass of the event iteration: this model's discrete state, then the friction mode
    /// and the velocity band ([`friction_clutch::next_mode`]).
    fn next_mode(&mut self, t: f64, x: &mut [f64; NX]) -> Result<Option<Transition>, StepError> {
        friction_clutch::next_mode(self, t, x)
    }

    fn settle(&mut self, t: f64, x: &mut [f64; NX]) -> Result<&'static str, StepError> {
        friction_clutch::settle(self, t, x)
    }

    /// The position prescribed by `x_S` and either the clutch locked (a thermal mass heated by
    /// `Q_T` alone, linearly in time, with a Linear `T_max_vector` table) or a constant maximum
    /// torque: with held inputs the lever
    /// and so the friction torque are constant in each mode, and the motion is known in closed
    /// form ([`friction_clutch::motion`]).
    fn exact(&self, t0: f64, x0: [f64; NX]) -> Option<Exact<impl Fn(f64) -> [f64; NX]>> {
        let locked = self.mode.clutch == ClutchMode::Locked;
        let constant = matches!(self.p.max_torque, MaxTorque::Constant(_));
        // Locked and heated, the limit follows T_max_vector, linearly in time.
        let limit_monotone = match &self.p.max_torque {
            MaxTorque::Thermal { table, .. } => table.monotone_in_each_region(),
            MaxTorque::Constant(_) => true,
        };
        if self.p.port.is_some() || !((locked && limit_monotone) || constant) {
            return None;
        }
        let (tau_k, heating) = match (&self.p.max_torque, locked) {
            (MaxTorque::Thermal { mass, .. }, true) => {
                (0.0, mass.temperature_rate(0.0, self.u.q_t))
            }
            (_, true) => (0.0, 0.0),
            (_, false) => (self.quantities(t0, &x0).tau_max, 0.0),
        };
        let (motion, span) = friction_clutch::motion(
            &self.p.shafts,
            self.mode.clutch,
            (self.u.tau_r, self.u.tau_h),
            (tau_k, 0.0),
            (x0[W_R], x0[W_H]),
            self.p.w_tol,
        );
        let flow = move |t: f64| friction_clutch::follow(&motion, (t0, x0), heating, t);
        Some(Exact { flow, span })
    }
}

/// A running friction clutch approximation. Plain data.
pub(super) type Approximation = Simulation<Clutch, NX>;

/// The friction clutch approximation with its parameters checked, at the start, before any
/// decision.
pub(super) fn configure(
    v: &DogVariables,
    experiment: &Experiment,
) -> Result<Approximation, String> {
    let p = Params::new(v)?;
    let locked = InitialState::parse(v.initial_state)? == InitialState::Locked;
    let (w_r, w_h) = start_speeds(v, locked)?;
    let phi_h = finite("delta_phi_start", v.delta_phi_start)?;
    let temperature = positive("temperature_start", v.temperature_start)?;
    let thermal = matches!(p.max_torque, MaxTorque::Thermal { .. });
    let rtol = experiment.tolerance;
    let x_e0 = p.geometry.dir * v.delta_p_start;
    Ok(Simulation {
        sys: Clutch {
            p,
            u: Inputs::new(v),
            mode: Mode {
                clutch: if locked {
                    ClutchMode::Locked
                } else {
                    ClutchMode::slipping(w_h - w_r)
                },
                in_band: locked || (w_h - w_r).abs() <= v.w_tol,
                lever: Lever::Clear,
                seg_t: 0,
                stop: None,
                blocked: false,
                before_teeth: true,
                side: 1.0,
            },
            linkage_path: (experiment.start_time, Trajectory::at_rest(x_e0)),
        },
        t: experiment.start_time,
        x: [0.0, phi_h, w_r, w_h, 0.0, temperature],
        solver: shaft_solver(rtol, (w_r, w_h), v.J_R + v.J_H, temperature, thermal),
        settled: None,
    })
}

impl System<NX> for Clutch {
    type Vars = DogVariables;
    type Discrete = HeldMode<Inputs, Mode>;

    fn discrete(&self) -> Self::Discrete {
        HeldMode::new(self.u, self.mode, &self.linkage_path)
    }

    /// The linkage contact must be a stop of the conserving port's linkage in use (blocking
    /// stop up or down; none without the port), the temperature region one of its table.
    fn install(&mut self, d: &Self::Discrete, t: f64) -> Result<(), String> {
        running::held_inputs(&d.u.named())?;
        let m = &d.mode;
        let linkage = self.p.port.as_ref().map(|port| port.linkage(m.blocked));
        running::stop("mode.stop", m.stop, linkage)?;
        let table = match &self.p.max_torque {
            MaxTorque::Thermal { table, .. } => Some(table.axis()),
            MaxTorque::Constant(_) => None,
        };
        running::region("mode.seg_t", m.seg_t, table)?;
        running::sign("mode.side", m.side)?;
        let (t0, x_e0) = d.linkage.checked(t)?;
        (self.u, self.mode) = (d.u, d.mode);
        self.linkage_path = (t0, Trajectory::at_rest(x_e0));
        self.restart_linkage(t0, x_e0);
        Ok(())
    }

    fn inputs(v: &DogVariables) -> Inputs {
        Inputs::new(v)
    }

    /// The lever, linkage and table state follow from the start silently; the friction mode
    /// through the logged event iteration.
    fn prepare(&mut self, t: f64, x: &[f64; NX], v: &DogVariables) -> Result<(), String> {
        friction_clutch::settle_discrete(self, t, x).map_err(|e| e.message)?;
        self.restart_linkage(t, self.p.geometry.dir * v.delta_p_start);
        Ok(())
    }

    fn write_outputs(&self, t: f64, x: &[f64; NX], v: &mut DogVariables) {
        let q = self.quantities(t, x);
        let locked = self.mode.clutch == ClutchMode::Locked;
        write_shafts(x, v);
        v.tau = q.tau;
        v.X = self.p.geometry.dir * q.x_e;
        v.engaged = q.tau_max > 0.0;
        v.locked = locked;
        v.mode = self.mode.clutch.output();
        // docs/design/dog.md section 3: the tooth contact force f T_max / r; with the conserving
        // port plus the force of the stop the linkage rests against **[decision]**.
        v.F_linkage = q.tau_max / self.p.teeth_mean_radius + q.f_stop;
        v.P_loss = if locked { 0.0 } else { (q.w * q.tau_max).abs() };
        v.E_loss = x[E_LOSS];
        v.T = x[TEMP];
        // (The linkage state from the position the quantities found, not evaluated again.)
        let linkage = (self.p.port.map_or(0.0, |_| q.x_e), self.linkage_rate(t, x));
        write_rates(&self.rates(x, Some(&q)), linkage, v);
    }

    /// The conserving port's linkage position (0 where `x_S` prescribes it).
    fn linkage_state(&self, t: f64) -> f64 {
        self.p.port.map_or(0.0, |_| self.x_e(t))
    }

    fn linkage_rate(&self, t: f64, _x: &[f64; NX]) -> f64 {
        let speed = linkage_speed(&self.linkage_path, t);
        self.p.port.map_or(0.0, |_| speed)
    }

    fn set_linkage_state(&mut self, t: f64, value: f64) {
        if self.p.port.is_some() {
            self.restart_linkage(t, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lever_law_and_its_regions() {
        let g = Geometry {
            dir: 1.0,
            g: 0.003,
            h: 0.01,
            z: 0.003,
        };
        for (delta, lever, f) in [
            (0.0, Lever::Clear, 0.0),
            (0.003, Lever::Clear, 0.0),
            (0.0065, Lever::Ramp, 0.5),
            (0.01, Lever::Full, 1.0),
            (0.02, Lever::Full, 1.0),
        ] {
            assert_eq!(Lever::at(&g, delta), lever, "delta {delta}");
            assert!((lever.f(&g, delta) - f).abs() < 1e-15, "delta {delta}");
            assert!(lever.indicators(&g, delta).iter().all(|&i| i >= 0.0));
        }
    }
}
