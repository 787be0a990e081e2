//! Cone.fmu: the Cone Clutch (Engee `Engee1DMechanical.Clutches.Cone`) between two rigid
//! shafts, drive shaft B and driven shaft F (`cone.md`).
//!
//! This version implements the Physical signal normal force and Fixed friction coefficients;
//! the other configurations of the interface are declared and rejected at initialization.

use crate::instance::{Experiment, Model};
use crate::integrator::{self, Dopri5, Hybrid, Indicators, Rhs, StepReport, Transition};
use crate::model_description::{DefaultExperiment, Description, ModelInfo};
use crate::model_variables;
use crate::physics::friction::{self, ClutchMode, Contact};
use crate::physics::shafts::Shafts;
use crate::variables::Meta;
use crate::variables::units::*;

use super::shared::{self, *};

const RPM: f64 = std::f64::consts::PI / 30.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// A table axis or column padded to the interface's capacity of 10 breakpoints.
const fn pad<const K: usize>(v: [f64; K]) -> [f64; 10] {
    let mut out = [0.0; 10];
    let mut i = 0;
    while i < K {
        out[i] = v[i];
        i += 1;
    }
    out
}

const fn default_matrix() -> [[f64; 10]; 10] {
    let mut m = [[0.0; 10]; 10];
    m[0] = pad([0.34, 0.32, 0.30]);
    m[1] = pad([0.30, 0.28, 0.25]);
    m[2] = pad([0.25, 0.20, 0.15]);
    m
}

model_variables! {
    /// Every variable of Cone.fmu (`interface.md`), in value-reference order.
    pub struct ConeVariables {
        /// External torque on the drive shaft B
        tau_B: f64 = 0.0, Meta::input(&TORQUE);
        /// External torque on the driven shaft F
        tau_F: f64 = 0.0, Meta::input(&TORQUE);
        /// Normal (axial engagement) force (shift_linkage_model = PhysicalSignal); negative values count as 0
        N: f64 = 100.0, Meta::input(&FORCE);
        /// Force on the shift linkage along its axis (shift_linkage_model = ConservingPort)
        F_S: f64 = 0.0, Meta::input(&FORCE);
        /// Heat flow into the clutch through thermal port H (thermal friction models)
        Q_H: f64 = 0.0, Meta::input(&HEAT_FLOW_RATE);

        /// Speed of the drive shaft B
        w_B: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Speed of the driven shaft F
        w_F: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Angle of the drive shaft B
        phi_B: f64 = 0.0, Meta::output(&ANGLE);
        /// Angle of the driven shaft F
        phi_F: f64 = 0.0, Meta::output(&ANGLE);
        /// Slip w_F - w_B
        w: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Torque the clutch applies to F (friction plus viscous drag); B receives -tau
        tau: f64 = 0.0, Meta::output(&TORQUE);
        /// Kinetic friction torque magnitude available now (mu_K F_N r_eff)
        tau_K: f64 = 0.0, Meta::output(&TORQUE);
        /// Static friction torque limit now (mu_S F_N r_eff)
        tau_S: f64 = 0.0, Meta::output(&TORQUE);
        /// Normal force acting on the cone after clamping and threshold
        F_N: f64 = 0.0, Meta::output(&FORCE);
        /// -1 slipping with w < 0, 0 locked, +1 slipping with w > 0
        mode: i32 = 0, Meta::integer_output();
        /// The shafts are locked together
        locked: bool = false, Meta::boolean_output();
        /// The clutch transmits friction torque (F_N > 0 and tau_K > 0)
        engaged: bool = false, Meta::boolean_output();
        /// Dissipated power: friction |w tau_K| while slipping plus viscous drag c_visc w^2
        P_loss: f64 = 0.0, Meta::output(&POWER);
        /// Energy dissipated since the start, including the loss when speeds merge at lock
        E_loss: f64 = 0.0, Meta::output(&ENERGY);
        /// Temperature of the clutch thermal mass (temperature_start in non-thermal models)
        T: f64 = 0.0, Meta::output(&TEMPERATURE);
        /// Shift linkage position (0 with shift_linkage_model = PhysicalSignal)
        X: f64 = 0.0, Meta::output(&LENGTH);

        /// Inertia of the drive side B
        J_B: f64 = 0.05, Meta::parameter(&INERTIA);
        /// Inertia of the driven side F
        J_F: f64 = 0.02, Meta::parameter(&INERTIA);
        /// Initial speed of the drive shaft B
        w_B_start: f64 = 1500.0 * RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Initial speed of the driven shaft F
        w_F_start: f64 = 500.0 * RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Contact surface maximum diameter
        d_o: f64 = 0.15, Meta::parameter(&LENGTH);
        /// Contact surface minimum diameter (0 <= d_i < d_o)
        d_i: f64 = 0.10, Meta::parameter(&LENGTH).min(0.0);
        /// Cone half angle (0 < alpha <= 90 deg)
        alpha: f64 = 12.0 * DEG, Meta::parameter(&ANGLE).max(90.0 * DEG);
        /// How the normal force is applied
        shift_linkage_model: i32 = 1, Meta::enum_parameter(&SHIFT_LINKAGE_MODEL);
        /// Friction coefficient parameterization
        friction_model: i32 = 1, Meta::enum_parameter(&FRICTION_MODEL);
        /// Static friction coefficient (greater than mu_kinetic)
        mu_static: f64 = 0.35, Meta::parameter(&COEFFICIENT).min(0.0).tunable();
        /// Kinetic friction coefficient (greater than 0)
        mu_kinetic: f64 = 0.3, Meta::parameter(&COEFFICIENT).tunable();
        /// Velocity tolerance: the clutch can lock only below this slip
        w_tol: f64 = 0.001, Meta::parameter(&ANGULAR_VELOCITY);
        /// Normal force below which no friction torque acts
        F_threshold: f64 = 1.0, Meta::parameter(&FORCE).min(0.0).tunable();
        /// Viscous drag torque coefficient
        c_visc: f64 = 0.0, Meta::parameter(&ROTATIONAL_DAMPING).min(0.0).tunable();
        /// Length of the relative velocity breakpoints w_vector
        n_w: i32 = 3, Meta::integer_parameter(1, 10);
        /// Relative velocity breakpoints, strictly increasing, >= 0
        w_vector: [f64; 10] = pad([0.0, 100.0, 1000.0]), Meta::parameter(&ANGULAR_VELOCITY);
        /// Kinetic friction coefficient at w_vector (VelocityDependent)
        mu_kinetic_w_vector: [f64; 10] = pad([0.3, 0.22, 0.19]), Meta::parameter(&COEFFICIENT);
        /// Length of the temperature breakpoints temperature_vector
        n_T: i32 = 3, Meta::integer_parameter(1, 10);
        /// Temperature breakpoints, strictly increasing
        temperature_vector: [f64; 10] = pad([280.0, 300.0, 320.0]), Meta::parameter(&TEMPERATURE);
        /// Static friction coefficient at temperature_vector (thermal models)
        mu_static_T_vector: [f64; 10] = pad([0.4, 0.38, 0.36]), Meta::parameter(&COEFFICIENT);
        /// Kinetic friction coefficient at temperature_vector (TemperatureDependent)
        mu_kinetic_T_vector: [f64; 10] = pad([0.3, 0.28, 0.25]), Meta::parameter(&COEFFICIENT);
        /// Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)
        mu_kinetic_matrix: [[f64; 10]; 10] = default_matrix(), Meta::parameter(&COEFFICIENT);
        /// Table interpolation
        interpolation_method: i32 = 1, Meta::enum_parameter(&INTERPOLATION);
        /// Table extrapolation
        extrapolation_method: i32 = 1, Meta::enum_parameter(&EXTRAPOLATION);
        /// Clutch state at the start
        initial_state: i32 = 1, Meta::enum_parameter(&INITIAL_STATE);
        /// Heat capacity of the clutch (thermal models)
        thermal_mass: f64 = 50.0, Meta::parameter(&HEAT_CAPACITY);
        /// Initial temperature
        temperature_start: f64 = 300.0, Meta::parameter(&TEMPERATURE);
        /// Initial shift linkage position (ConservingPort)
        delta_p_start: f64 = 0.0, Meta::parameter(&LENGTH);
        /// Axial clearance before the cone contacts the cup (ConservingPort)
        ring_hub_backlash: f64 = 0.003, Meta::parameter(&LENGTH).min(0.0);
        /// Ring stop (contact) stiffness (ConservingPort)
        k_hard_stop: f64 = 1e6, Meta::parameter(&TRANSLATIONAL_STIFFNESS).min(0.0);
        /// Ring stop (contact) damping (ConservingPort)
        c_hard_stop: f64 = 1000.0, Meta::parameter(&TRANSLATIONAL_DAMPING).min(0.0);
        /// Shift linkage viscous friction (ConservingPort)
        translational_viscous_coefficient: f64 = 100.0, Meta::parameter(&TRANSLATIONAL_DAMPING).min(0.0);
        /// Hard stop behind the fully disengaged position (ConservingPort)
        enable_hard_stop: bool = true, Meta::boolean_parameter();
        /// Which linkage displacement engages the clutch (ConservingPort)
        linkage_travel_direction: i32 = 1, Meta::enum_parameter(&LINKAGE_TRAVEL_DIRECTION);
    }
}

static INFO: ModelInfo<ConeVariables> = ModelInfo {
    identifier: "Cone",
    name: "Cone",
    description: "Cone Clutch (Engee1DMechanical.Clutches.Cone) between two rigid shafts: \
                  external torques in, speeds and angles out",
    fields: ConeVariables::FIELDS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.4,
        step_size: 1e-3,
        tolerance: 1e-6,
    },
};

static DESCRIPTION: std::sync::LazyLock<Description<ConeVariables>> =
    std::sync::LazyLock::new(|| Description::new(&INFO));

// State vector.
const PHI_B: usize = 0;
const PHI_F: usize = 1;
const W_B: usize = 2;
const W_F: usize = 3;
const E_LOSS: usize = 4;
const NX: usize = 5;

/// Validated parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    r_eff: f64,
    mu_static: f64,
    mu_kinetic: f64,
    w_tol: f64,
    f_threshold: f64,
    c_visc: f64,
    temperature_start: f64,
}

/// Effective friction radius of the cone including its wedge factor (cone.md section 2,
/// after MapleSim's Cone Clutch): `(d_o^3 - d_i^3) / (3 sin(alpha) (d_o^2 - d_i^2))`.
fn effective_radius(d_o: f64, d_i: f64, alpha: f64) -> f64 {
    (d_o.powi(3) - d_i.powi(3)) / (3.0 * alpha.sin() * (d_o * d_o - d_i * d_i))
}

impl Params {
    /// Checks every parameter this configuration uses; messages name parameter, value, rule.
    fn new(v: &ConeVariables) -> Result<Params, String> {
        let linkage = shared::item(
            "shift_linkage_model",
            &SHIFT_LINKAGE_MODEL,
            v.shift_linkage_model,
        )?;
        if linkage != 0 {
            return Err(not_available(
                "shift_linkage_model",
                &SHIFT_LINKAGE_MODEL,
                v.shift_linkage_model,
            ));
        }
        let model = shared::item("friction_model", &FRICTION_MODEL, v.friction_model)?;
        if model != 0 {
            return Err(not_available(
                "friction_model",
                &FRICTION_MODEL,
                v.friction_model,
            ));
        }
        shared::item("initial_state", &INITIAL_STATE, v.initial_state)?;
        let j_base = positive("J_B", v.J_B)?;
        let j_follower = positive("J_F", v.J_F)?;
        finite("w_B_start", v.w_B_start)?;
        finite("w_F_start", v.w_F_start)?;
        let d_o = positive("d_o", v.d_o)?;
        let d_i = non_negative("d_i", v.d_i)?;
        greater("d_o", d_o, "d_i", d_i)?;
        let alpha = positive("alpha", v.alpha)?;
        if alpha > std::f64::consts::FRAC_PI_2 {
            return Err(format!(
                "alpha ({alpha} rad = {} deg) must be at most 90 deg",
                alpha / DEG
            ));
        }
        let mu_kinetic = positive("mu_kinetic", v.mu_kinetic)?;
        let mu_static = finite("mu_static", v.mu_static)?;
        greater("mu_static", mu_static, "mu_kinetic", mu_kinetic)?;
        Ok(Params {
            shafts: Shafts { j_base, j_follower },
            r_eff: effective_radius(d_o, d_i, alpha),
            mu_static,
            mu_kinetic,
            w_tol: positive("w_tol", v.w_tol)?,
            f_threshold: non_negative("F_threshold", v.F_threshold)?,
            c_visc: non_negative("c_visc", v.c_visc)?,
            temperature_start: positive("temperature_start", v.temperature_start)?,
        })
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Inputs {
    tau_b: f64,
    tau_f: f64,
    n: f64,
}

impl Inputs {
    fn new(v: &ConeVariables) -> Inputs {
        Inputs {
            tau_b: v.tau_B,
            tau_f: v.tau_F,
            n: v.N,
        }
    }
}

/// The clutch as a hybrid system: parameters, inputs of the step, and the mode.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clutch {
    p: Params,
    u: Inputs,
    mode: ClutchMode,
}

/// Friction torques at an instant.
struct Torques {
    f_n: f64,
    tau_k: f64,
    tau_s: f64,
}

impl Clutch {
    /// Normal force after clamping and threshold (cone.md section 2): negative input counts
    /// as 0; below `F_threshold` no force acts (the threshold is not subtracted).
    fn normal_force(&self) -> f64 {
        let n = self.u.n.max(0.0);
        if n >= self.p.f_threshold { n } else { 0.0 }
    }

    fn torques(&self) -> Torques {
        let f_n = self.normal_force();
        Torques {
            f_n,
            tau_k: self.p.mu_kinetic * f_n * self.p.r_eff,
            tau_s: self.p.mu_static * f_n * self.p.r_eff,
        }
    }

    fn required_torque(&self) -> f64 {
        self.p.shafts.required_torque(self.u.tau_b, self.u.tau_f)
    }

    /// Torque on F in the current mode (the constraint torque when locked).
    fn torque(&self, w: f64, tau_k: f64) -> f64 {
        match self.mode {
            ClutchMode::Locked => self.required_torque(),
            slipping => -slipping.sign() * tau_k - self.p.c_visc * w,
        }
    }

    fn lock(&mut self, x: &mut [f64; NX]) {
        let (w, loss) = self.p.shafts.merge(x[W_B], x[W_F]);
        x[W_B] = w;
        x[W_F] = w;
        x[E_LOSS] += loss;
        self.mode = ClutchMode::Locked;
    }

    fn write_outputs(&self, x: &[f64; NX], v: &mut ConeVariables) {
        let t = self.torques();
        let w = x[W_F] - x[W_B];
        let locked = self.mode == ClutchMode::Locked;
        v.w_B = x[W_B];
        v.w_F = x[W_F];
        v.phi_B = x[PHI_B];
        v.phi_F = x[PHI_F];
        v.w = w;
        v.tau = self.torque(w, t.tau_k);
        v.tau_K = t.tau_k;
        v.tau_S = t.tau_s;
        v.F_N = t.f_n;
        v.mode = self.mode.output();
        v.locked = locked;
        v.engaged = t.f_n > 0.0 && t.tau_k > 0.0;
        v.P_loss = if locked {
            0.0
        } else {
            (w * t.tau_k).abs() + self.p.c_visc * w * w
        };
        v.E_loss = x[E_LOSS];
        v.T = self.p.temperature_start;
        v.X = 0.0;
    }
}

impl Rhs<NX> for Clutch {
    /// cone.md section 1 with the friction sign of the frozen mode.
    fn derivatives(&self, _t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        let (tau_b, tau_f) = (self.u.tau_b, self.u.tau_f);
        let s = &self.p.shafts;
        match self.mode {
            ClutchMode::Locked => {
                let a = s.locked_acceleration(tau_b, tau_f);
                dx[W_B] = a;
                dx[W_F] = a;
                dx[E_LOSS] = 0.0;
            }
            slipping => {
                let w = x[W_F] - x[W_B];
                let tau_k = self.torques().tau_k;
                let tau = -slipping.sign() * tau_k - self.p.c_visc * w;
                dx[W_B] = (tau_b - tau) / s.j_base;
                dx[W_F] = (tau_f + tau) / s.j_follower;
                // P_loss with |w| written as sign(mode) w: smooth within the mode.
                dx[E_LOSS] = slipping.sign() * w * tau_k + self.p.c_visc * w * w;
            }
        }
        dx[PHI_B] = x[W_B];
        dx[PHI_F] = x[W_F];
    }
}

impl Hybrid<NX> for Clutch {
    fn indicators(&self, _t: f64, x: &[f64; NX]) -> Indicators {
        match self.mode {
            ClutchMode::Locked => {
                let tau_s = self.torques().tau_s;
                let tau_req = self.required_torque();
                Indicators::from_slice(&[tau_s - tau_req, tau_s + tau_req])
            }
            _ => Indicators::from_slice(&[x[W_F] - x[W_B]]),
        }
    }

    fn next_mode(
        &mut self,
        _t: f64,
        x: &mut [f64; NX],
    ) -> Result<Option<Transition>, integrator::StepError> {
        let contact = self.contact(x);
        Ok(self.switch(friction::next_mode(self.mode, &contact, self.p.w_tol), x))
    }

    /// Chatter means the slip keeps returning to zero: decide as at a located crossing (slip
    /// taken as zero), so an engaged clutch within its static limit locks and otherwise the
    /// slip continues the way the torques drive it.
    fn settle(&mut self, _t: f64, x: &mut [f64; NX]) -> &'static str {
        let at_zero = Contact {
            w: 0.0,
            ..self.contact(x)
        };
        self.switch(friction::next_mode(self.mode, &at_zero, self.p.w_tol), x);
        self.mode.name()
    }
}

impl Clutch {
    /// What the mode decision needs at state `x`.
    fn contact(&self, x: &[f64; NX]) -> Contact {
        let t = self.torques();
        let mut dx = [0.0; NX];
        self.derivatives(0.0, x, &mut dx);
        Contact {
            w: x[W_F] - x[W_B],
            w_dot: dx[W_F] - dx[W_B],
            tau_s: t.tau_s,
            engaged: t.f_n > 0.0 && t.tau_k > 0.0,
            tau_req: self.required_torque(),
        }
    }

    /// Enters mode `to` (merging the speeds when it is Locked).
    fn switch(&mut self, to: Option<ClutchMode>, x: &mut [f64; NX]) -> Option<Transition> {
        let to = to?;
        let from = self.mode;
        if to == ClutchMode::Locked {
            self.lock(x);
        } else {
            self.mode = to;
        }
        Some(Transition {
            from: from.name(),
            to: to.name(),
        })
    }
}

/// A running Cone Clutch: the hybrid system, time, state and integrator. Plain data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    clutch: Clutch,
    t: f64,
    x: [f64; NX],
    solver: Dopri5<NX>,
}

impl Model for Cone {
    type Vars = ConeVariables;

    fn description() -> &'static Description<ConeVariables> {
        &DESCRIPTION
    }

    fn initialize(
        v: &ConeVariables,
        experiment: &Experiment,
        report: &mut StepReport,
    ) -> Result<Cone, String> {
        let p = Params::new(v)?;
        let locked = v.initial_state == 2;
        if locked && v.w_B_start != v.w_F_start {
            return Err(format!(
                "initial_state = Locked requires w_B_start ({}) to equal w_F_start ({})",
                v.w_B_start, v.w_F_start
            ));
        }
        let x = [0.0, 0.0, v.w_B_start, v.w_F_start, 0.0];
        let mode = if locked {
            ClutchMode::Locked
        } else {
            ClutchMode::slipping(v.w_F_start - v.w_B_start)
        };
        // Error weights from nominal values: speeds on the scale of the initial speeds,
        // energy on the scale of the initial kinetic energy; angles are left out.
        let rtol = experiment.tolerance;
        let w_nominal = v.w_B_start.abs().max(v.w_F_start.abs()).max(1.0);
        let e_nominal = (0.5 * (v.J_B + v.J_F) * w_nominal * w_nominal).max(1.0);
        let atol = [
            0.0,
            0.0,
            rtol * w_nominal,
            rtol * w_nominal,
            rtol * e_nominal,
        ];
        let in_norm = [false, false, true, true, true];
        let mut cone = Cone {
            clutch: Clutch {
                p,
                u: Inputs::new(v),
                mode,
            },
            t: experiment.start_time,
            x,
            solver: Dopri5::new(rtol, atol, in_norm),
        };
        // The mode at the start follows from the inputs (a Locked start that cannot hold
        // unlocks at once; an Unlocked start at zero slip may lock).
        report.clear();
        integrator::event_iteration(&mut cone.clutch, cone.t, &mut cone.x, report)
            .map_err(|e| e.message)?;
        Ok(cone)
    }

    fn retune(&mut self, v: &ConeVariables) -> Result<(), String> {
        self.clutch.p = Params::new(v)?;
        self.solver.restart();
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &ConeVariables,
        t_end: f64,
        report: &mut StepReport,
    ) -> Result<(), String> {
        let u = Inputs::new(v);
        // New inputs change the right-hand side: the integrator's stored derivative is stale.
        if u != self.clutch.u {
            self.clutch.u = u;
            self.solver.restart();
        }
        integrator::advance(
            &mut self.clutch,
            &mut self.solver,
            &mut self.t,
            &mut self.x,
            t_end,
            report,
        )
        .map_err(|e| e.message)
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn write_outputs(&self, v: &mut ConeVariables) {
        self.clutch.write_outputs(&self.x, v);
    }

    fn statistics(&self) -> (u64, u64) {
        (self.solver.accepted, self.solver.rejected)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clutch(mode: ClutchMode) -> Clutch {
        let v = ConeVariables::default();
        Clutch {
            p: Params::new(&v).unwrap(),
            u: Inputs::new(&v),
            mode,
        }
    }

    #[test]
    fn chatter_guard_locks_an_engaged_clutch_within_its_static_limit() {
        let mut c = clutch(ClutchMode::SlipPositive);
        let mut x = [0.0, 0.0, 100.0, 100.0 + 1e-4, 0.0];
        assert_eq!(c.settle(0.0, &mut x), "Locked");
        assert_eq!(x[W_B], x[W_F], "speeds merged");
        // Beyond the static limit (tau_req = J_F tau_B / J = 20 N.m > tau_S = 10.7 N.m) the
        // slip goes the way the torques drive it: F lags.
        let mut c = clutch(ClutchMode::SlipPositive);
        c.u.tau_b = 70.0;
        let mut x = [0.0, 0.0, 100.0, 100.0 + 1e-4, 0.0];
        assert_eq!(c.settle(0.0, &mut x), "Slipping-");
    }

    #[test]
    fn effective_radius_of_the_default_geometry() {
        // cone.md section 2: 150 mm, 100 mm, 12 deg give 0.30462 m.
        let r = effective_radius(0.15, 0.10, 12.0 * DEG);
        assert!((r - 0.30462).abs() < 5e-6, "{r}");
        // numerics.md: alpha = 90 deg, d_i = 0, d_o = 3 m give exactly 1 m.
        assert!((effective_radius(3.0, 0.0, 90.0 * DEG) - 1.0).abs() < 1e-15);
    }
}
