//! Cone.fmu: the Cone Clutch (Engee `Engee1DMechanical.Clutches.Cone`) between two rigid
//! shafts, drive shaft B and driven shaft F (`docs/design/cone.md`).
//!
//! Every configuration of the block: normal force from a physical signal or from the
//! conserving-port shift linkage (docs/design/cone.md section 7); friction coefficients fixed, or
//! from tables over slip speed, temperature or both (section 4), with the thermal mass of section
//! 6.
//!
//! Data flows one way: the inputs of a step and the discrete state (`Mode`) give the
//! right-hand side through `Clutch::quantities`; mode decisions happen only in the event
//! iteration (`Clutch::next_mode`), at the start of a step and at located events.

use crate::instance::{Experiment, Model};
use crate::integrator::{
    self, Exact, Hybrid, Indicators, MAX_INDICATORS, Rhs, Simulation, Transition,
};
use crate::model_description::{
    DefaultExperiment, Description, ExchangeInfo, Knowns::These, ModelInfo,
};
use crate::model_variables;
use crate::physics::friction::{self, ClutchMode, Contact};
use crate::physics::linkage::{self, Linkage, Side, Stop, Trajectory};
use crate::physics::shafts::Shafts;
use crate::physics::table::{Axis, Extrapolation, Table1, Table2};
use crate::physics::thermal::ThermalMass;
use crate::variables::units::*;
use crate::variables::{Meta, Num};
use serde::{Deserialize, Serialize};

use super::friction_clutch::{self, FrictionClutch};
use super::running::{self, HeldMode, System};
use super::shared::{self, *};
use crate::instance::Running;

const fn default_matrix() -> [[f64; 10]; 10] {
    let mut m = [[0.0; 10]; 10];
    m[0] = pad([0.34, 0.32, 0.30]);
    m[1] = pad([0.30, 0.28, 0.25]);
    m[2] = pad([0.25, 0.20, 0.15]);
    m
}

model_variables! {
    /// Every variable of Cone.fmu (`docs/design/interface.md`), in value-reference order.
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
        w_B_start: f64 = 1500.0 * RAD_S_PER_RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Initial speed of the driven shaft F
        w_F_start: f64 = 500.0 * RAD_S_PER_RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Contact surface maximum diameter
        d_o: f64 = 0.15, Meta::parameter(&LENGTH);
        /// Contact surface minimum diameter (0 <= d_i < d_o)
        d_i: f64 = 0.10, Meta::parameter(&LENGTH).min(0.0);
        /// Cone half angle (0 < alpha <= 90 deg)
        alpha: f64 = 12.0 * RAD_PER_DEG, Meta::parameter(&ANGLE).max(90.0 * RAD_PER_DEG);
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

        /// Time derivative of phi_B, the state derivative of Model Exchange (equals w_B)
        der_phi_B: f64 = 0.0, Meta::derivative("der(phi_B)", &ANGULAR_VELOCITY);
        /// Time derivative of phi_F (equals w_F)
        der_phi_F: f64 = 0.0, Meta::derivative("der(phi_F)", &ANGULAR_VELOCITY);
        /// Angular acceleration of the drive shaft B
        der_w_B: f64 = 0.0, Meta::derivative("der(w_B)", &ANGULAR_ACCELERATION);
        /// Angular acceleration of the driven shaft F
        der_w_F: f64 = 0.0, Meta::derivative("der(w_F)", &ANGULAR_ACCELERATION);
        /// Time derivative of E_loss: the dissipated power of the current mode
        der_E_loss: f64 = 0.0, Meta::derivative("der(E_loss)", &POWER);
        /// Time derivative of the clutch temperature T (0 in non-thermal models)
        der_T: f64 = 0.0, Meta::derivative("der(T)", &TEMPERATURE_RATE);
        /// Shift linkage speed (0 with shift_linkage_model = PhysicalSignal)
        der_X: f64 = 0.0, Meta::derivative("der(X)", &VELOCITY);
    }
}

static INFO: ModelInfo<ConeVariables> = ModelInfo {
    identifier: "Cone",
    name: "Cone",
    guid: "{7a0b03d1-0287-500b-9729-925f1cf22ba0}",
    description: "Cone Clutch (Engee1DMechanical.Clutches.Cone) between two rigid shafts: \
                  external torques in, speeds and angles out",
    fields: ConeVariables::FIELDS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.4,
        step_size: 1e-3,
        tolerance: 1e-6,
    },
    exchange: ExchangeInfo {
        // The state vector's order (PHI_B .. TEMP), then the linkage position
        // (`running::System::linkage_state`).
        states: &["phi_B", "phi_F", "w_B", "w_F", "E_loss", "T", "X"],
        event_indicators: MAX_INDICATORS,
        dependencies: &[
            ("w_B", These(&["w_B"])),
            ("w_F", These(&["w_F"])),
            ("phi_B", These(&["phi_B"])),
            ("phi_F", These(&["phi_F"])),
            ("w", These(&["w_B", "w_F"])),
            ("tau", These(TORQUE_KNOWNS)),
            ("tau_K", These(FORCE_KNOWNS)),
            ("tau_S", These(FORCE_KNOWNS)),
            ("F_N", These(&["N", "F_S", "X"])),
            ("mode", These(TORQUE_KNOWNS)),
            ("locked", These(TORQUE_KNOWNS)),
            ("engaged", These(FORCE_KNOWNS)),
            ("P_loss", These(FORCE_KNOWNS)),
            ("E_loss", These(&["E_loss"])),
            ("T", These(&["T"])),
            ("X", These(&["X"])),
            ("der(phi_B)", These(&["w_B"])),
            ("der(phi_F)", These(&["w_F"])),
            ("der(w_B)", These(TORQUE_KNOWNS)),
            ("der(w_F)", These(TORQUE_KNOWNS)),
            ("der(E_loss)", These(FORCE_KNOWNS)),
            (
                "der(T)",
                These(&["Q_H", "N", "w_B", "w_F", "T", "F_S", "X"]),
            ),
            ("der(X)", These(&["F_S", "X"])),
        ],
    },
};

/// What the friction torque and the dissipation depend on in Model Exchange: the normal
/// force (the input N, or the shift linkage's contact force from its force and position)
/// and, through the friction tables, slip and temperature.
const FORCE_KNOWNS: &[&str] = &["N", "F_S", "X", "w_B", "w_F", "T"];
/// What the clutch torque, the accelerations and the mode depend on: the external torques
/// (the torque a locked clutch must carry) and the friction torque's knowns.
const TORQUE_KNOWNS: &[&str] = &["tau_B", "tau_F", "N", "F_S", "X", "w_B", "w_F", "T"];

static DESCRIPTION: std::sync::LazyLock<Description<ConeVariables>> =
    std::sync::LazyLock::new(|| Description::new(&INFO));

// State vector.
const PHI_B: usize = 0;
const PHI_F: usize = 1;
const W_B: usize = 2;
const W_F: usize = 3;
const E_LOSS: usize = 4;
/// Temperature of the thermal mass (constant in the non-thermal friction models).
const TEMP: usize = 5;
const NX: usize = 6;
const _: () = assert!(matches!(
    friction_clutch::SHAFT_STATE,
    (PHI_B, PHI_F, W_B, W_F, E_LOSS, TEMP)
));
// The shift linkage position is no integrator state: it follows its exact trajectory
// (`Clutch::linkage_path`, physics::linkage). In Model Exchange it is the seventh state,
// which the importer integrates (`running::System::linkage_state`).

/// Friction coefficients by friction model (docs/design/cone.md section 4), tables validated.
// The 2-D table makes one variant large (about 2 kB); boxing it would put the model state on
// the heap, and that state must stay plain data (copied for FMU states, no allocation).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
enum Coefficients {
    Fixed { mu_k: f64, mu_s: f64 },
    Velocity { mu_k: Table1, mu_s: f64 },
    Temperature { mu_k: Table1, mu_s: Table1 },
    TemperatureVelocity { mu_k: Table2, mu_s: Table1 },
}

impl Coefficients {
    /// Checks the rules of docs/design/cone.md section 4 for the parameters `model` uses.
    fn new(model: FrictionModel, v: &ConeVariables) -> Result<Coefficients, String> {
        if model == FrictionModel::Fixed {
            let mu_k = positive("mu_kinetic", v.mu_kinetic)?;
            let mu_s = finite("mu_static", v.mu_static)?;
            greater("mu_static", mu_s, "mu_kinetic", mu_k)?;
            return Ok(Coefficients::Fixed { mu_k, mu_s });
        }
        let interpolation = shared::interpolation(v.interpolation_method)?;
        let extrapolation = shared::extrapolation(v.extrapolation_method)?;
        let speeds = || -> Result<Axis, String> {
            let axis = Axis::new("w_vector", "n_w", v.n_w, &v.w_vector, interpolation)?;
            let w0 = axis.breakpoints()[0];
            if w0 < 0.0 {
                return Err(format!(
                    "w_vector[1] ({w0}) must be greater than or equal to 0 (the table is over |w|)",
                    w0 = Num(w0)
                ));
            }
            Ok(axis)
        };
        let temperatures = || {
            Axis::new(
                "temperature_vector",
                "n_T",
                v.n_T,
                &v.temperature_vector,
                interpolation,
            )
        };
        let table1 = |axis: Axis, name: &'static str, y: &[f64; 10]| {
            let table = Table1::new(axis, name, y, interpolation, extrapolation)?;
            each_positive(name, &y[..axis.breakpoints().len()])?;
            Ok::<Table1, String>(table)
        };
        Ok(match model {
            // (Fixed returned above.)
            FrictionModel::Fixed | FrictionModel::VelocityDependent => {
                let mu_k = table1(speeds()?, "mu_kinetic_w_vector", &v.mu_kinetic_w_vector)?;
                let mu_s = finite("mu_static", v.mu_static)?;
                let n = mu_k.axis().breakpoints().len();
                greater_than_each(
                    "mu_static",
                    mu_s,
                    "mu_kinetic_w_vector",
                    &v.mu_kinetic_w_vector[..n],
                )?;
                Coefficients::Velocity { mu_k, mu_s }
            }
            FrictionModel::TemperatureDependent => {
                let axis = temperatures()?;
                let n = axis.breakpoints().len();
                let mu_k = table1(axis, "mu_kinetic_T_vector", &v.mu_kinetic_T_vector)?;
                let mu_s = table1(axis, "mu_static_T_vector", &v.mu_static_T_vector)?;
                each_greater(
                    "mu_static_T_vector",
                    &v.mu_static_T_vector[..n],
                    "mu_kinetic_T_vector",
                    &v.mu_kinetic_T_vector[..n],
                )?;
                Coefficients::Temperature { mu_k, mu_s }
            }
            FrictionModel::TemperatureVelocityDependent => {
                let (rows, cols) = (temperatures()?, speeds()?);
                let mu_s = table1(rows, "mu_static_T_vector", &v.mu_static_T_vector)?;
                let mu_k = Table2::new(
                    rows,
                    cols,
                    "mu_kinetic_matrix",
                    &v.mu_kinetic_matrix,
                    interpolation,
                    extrapolation,
                )?;
                let (nr, nc) = (rows.breakpoints().len(), cols.breakpoints().len());
                for (i, row) in v.mu_kinetic_matrix[..nr].iter().enumerate() {
                    let mu_s_i = v.mu_static_T_vector[i];
                    for (j, &mu) in row[..nc].iter().enumerate() {
                        let name = format!("mu_kinetic_matrix[{},{}]", i + 1, j + 1);
                        if mu <= 0.0 {
                            return Err(format!(
                                "{name} ({mu}) must be greater than 0",
                                mu = Num(mu)
                            ));
                        }
                        if mu >= mu_s_i {
                            return Err(format!(
                                "{name} ({mu}) must be less than mu_static_T_vector[{}] ({mu_s_i}) \
                                 (kinetic below static in each temperature row)",
                                i + 1,
                                mu = Num(mu),
                                mu_s_i = Num(mu_s_i)
                            ));
                        }
                    }
                }
                Coefficients::TemperatureVelocity { mu_k, mu_s }
            }
        })
    }

    /// The temperature axis of a thermal friction model.
    fn temperature_axis(&self) -> Option<(&Axis, Extrapolation)> {
        match self {
            Coefficients::Temperature { mu_s, .. }
            | Coefficients::TemperatureVelocity { mu_s, .. } => {
                Some((mu_s.axis(), mu_s.extrapolation()))
            }
            _ => None,
        }
    }

    /// The slip-speed axis of a velocity-dependent friction model.
    fn speed_axis(&self) -> Option<(&Axis, Extrapolation)> {
        match self {
            Coefficients::Velocity { mu_k, .. } => Some((mu_k.axis(), mu_k.extrapolation())),
            Coefficients::TemperatureVelocity { mu_k, .. } => {
                Some((mu_k.cols(), mu_k.extrapolation()))
            }
            _ => None,
        }
    }

    /// `(mu_K, mu_S)` at temperature `temp` and slip speed `speed` with the table regions of `mode`
    /// frozen, so that the coefficients are smooth within a mode. **\[decision\]**
    /// (docs/design/cone.md section 4) a coefficient interpolated or extrapolated below 0 counts as
    /// 0. **\[decision\]** The kinetic coefficient never exceeds the static one: the validation
    /// checks this at the table nodes only, and where interpolation or extrapolation would give
    /// `mu_K > mu_S`, friction at zero slip would be inconsistent in both slip directions (a slip
    /// reaching zero could neither lock nor reverse), so `mu_K` is limited to `mu_S`.
    fn at(&self, mode: &Mode, temp: f64, speed: f64) -> (f64, f64) {
        let (mu_k, mu_s) = match self {
            Coefficients::Fixed { mu_k, mu_s } => (*mu_k, *mu_s),
            Coefficients::Velocity { mu_k, mu_s } => (mu_k.eval(mode.seg_w, speed), *mu_s),
            Coefficients::Temperature { mu_k, mu_s } => {
                (mu_k.eval(mode.seg_t, temp), mu_s.eval(mode.seg_t, temp))
            }
            Coefficients::TemperatureVelocity { mu_k, mu_s } => (
                mu_k.eval(mode.seg_t, temp, mode.seg_w, speed),
                mu_s.eval(mode.seg_t, temp),
            ),
        };
        let mu_s = mu_s.max(0.0);
        (mu_k.clamp(0.0, mu_s), mu_s)
    }
}

/// The conserving-port shift linkage (docs/design/cone.md section 7) in engaging coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ShiftLinkage {
    /// `+1` (Positive) or `-1` (Negative): `x_e = dir * x`.
    dir: f64,
    linkage: Linkage,
}

/// Stop index of the cone meeting the cup; the normal force is its contact force.
const RING_STOP: usize = 0;

impl ShiftLinkage {
    fn new(v: &ConeVariables) -> Result<ShiftLinkage, String> {
        let dir = LinkageTravelDirection::parse(v.linkage_travel_direction)?.sign();
        let b = positive(
            "translational_viscous_coefficient",
            v.translational_viscous_coefficient,
        )?;
        let k = positive("k_hard_stop", v.k_hard_stop)?;
        let c = non_negative("c_hard_stop", v.c_hard_stop)?;
        let gap = non_negative("ring_hub_backlash", v.ring_hub_backlash)?;
        let x_e0 = dir * finite("delta_p_start", v.delta_p_start)?;
        let ring = Stop {
            at: gap,
            side: Side::Front,
            k,
            c,
        };
        let back = Stop {
            at: 0.0,
            side: Side::Back,
            k,
            c,
        };
        let linkage = if v.enable_hard_stop {
            // **[decision]** A start inside the back stop would begin with a spring force
            // the user did not ask for: rejected.
            if x_e0 < 0.0 {
                return Err(format!(
                    "delta_p_start ({}) must not lie behind the back hard stop at 0 when \
                     enable_hard_stop is true (linkage_travel_direction = {})",
                    Num(v.delta_p_start),
                    if dir > 0.0 { "Positive" } else { "Negative" }
                ));
            }
            Linkage::new(b, &[ring, back])
        } else {
            Linkage::new(b, &[ring])
        };
        Ok(ShiftLinkage { dir, linkage })
    }
}

/// Validated parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Params {
    shafts: Shafts,
    r_eff: f64,
    coefficients: Coefficients,
    w_tol: f64,
    f_threshold: f64,
    c_visc: f64,
    /// The thermal mass of the thermal friction models.
    thermal: Option<ThermalMass>,
    /// The linkage of `shift_linkage_model = ConservingPort`.
    linkage: Option<ShiftLinkage>,
    /// The clutch state at the start.
    initial_state: InitialState,
}

/// Effective friction radius of the cone including its wedge factor (docs/design/cone.md section 2,
/// after MapleSim's Cone Clutch): `(d_o^3 - d_i^3) / (3 sin(alpha) (d_o^2 - d_i^2))`.
fn effective_radius(d_o: f64, d_i: f64, alpha: f64) -> f64 {
    (d_o.powi(3) - d_i.powi(3)) / (3.0 * libm::sin(alpha) * (d_o * d_o - d_i * d_i))
}

impl Params {
    /// Checks every parameter this configuration uses; messages name parameter, value, rule.
    /// Parameters the configuration does not use are ignored (docs/design/interface.md, "Both
    /// FMUs").
    fn new(v: &ConeVariables) -> Result<Params, String> {
        let linkage_model = ShiftLinkageModel::parse(v.shift_linkage_model)?;
        let model = FrictionModel::parse(v.friction_model)?;
        let initial_state = InitialState::parse(v.initial_state)?;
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
                Num(alpha / RAD_PER_DEG),
                alpha = Num(alpha)
            ));
        }
        let thermal = if model.thermal() {
            Some(ThermalMass {
                heat_capacity: positive("thermal_mass", v.thermal_mass)?,
            })
        } else {
            None
        };
        positive("temperature_start", v.temperature_start)?;
        Ok(Params {
            shafts: Shafts::new(j_base, j_follower),
            r_eff: effective_radius(d_o, d_i, alpha),
            coefficients: Coefficients::new(model, v)?,
            w_tol: positive("w_tol", v.w_tol)?,
            f_threshold: non_negative("F_threshold", v.F_threshold)?,
            c_visc: non_negative("c_visc", v.c_visc)?,
            thermal,
            linkage: match linkage_model {
                ShiftLinkageModel::ConservingPort => Some(ShiftLinkage::new(v)?),
                ShiftLinkageModel::PhysicalSignal => None,
            },
            initial_state,
        })
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Inputs {
    tau_b: f64,
    tau_f: f64,
    n: f64,
    f_s: f64,
    q_h: f64,
}

impl Inputs {
    fn new(v: &ConeVariables) -> Inputs {
        Inputs {
            tau_b: v.tau_B,
            tau_f: v.tau_F,
            n: v.N,
            f_s: v.F_S,
            q_h: v.Q_H,
        }
    }

    /// By variable name, for the checks of a saved state.
    fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("tau_B", self.tau_b),
            ("tau_F", self.tau_f),
            ("N", self.n),
            ("F_S", self.f_s),
            ("Q_H", self.q_h),
        ]
    }
}

/// The discrete state: everything the event iteration decides and the right-hand side holds
/// fixed within a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Mode {
    clutch: ClutchMode,
    /// Which linkage stop is in contact (ConservingPort).
    stop: linkage::Touching,
    /// The normal force has reached `F_threshold`, so it acts (docs/design/cone.md section 2).
    pressed: bool,
    /// The slip is within the velocity tolerance, `|w| <= w_tol` (the lock band).
    in_band: bool,
    /// Region of the temperature table (thermal models).
    seg_t: usize,
    /// Region of the slip-speed table (velocity-dependent models).
    seg_w: usize,
}

/// The clutch as a hybrid system: parameters, inputs of the step, and the mode.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clutch {
    p: Params,
    u: Inputs,
    mode: Mode,
    /// The linkage's exact motion since the given time, for the present force and contact
    /// state; started anew wherever either changes ([`Trajectory`]).
    linkage_path: (f64, Trajectory),
}

/// Everything that follows from the state in the current mode.
struct Quantities {
    /// Slip `w_F - w_B`.
    w: f64,
    /// Linkage position along the engaging direction, and the actuator force.
    x_e: f64,
    f_e: f64,
    /// Normal force before the threshold rule (`max(N, 0)` or the ring stop force).
    n_in: f64,
    /// Normal force acting on the cone.
    f_n: f64,
    tau_k: f64,
    tau_s: f64,
    /// The clutch transmits friction torque: `F_N > 0` and `tau_K > 0` (docs/design/cone.md section
    /// 2).
    engaged: bool,
    /// Torque on F.
    tau: f64,
    /// Dissipated power, written smooth within the mode (`|w|` as `sign(mode) w`).
    p_loss: f64,
}

impl Clutch {
    fn quantities(&self, t: f64, x: &[f64; NX]) -> Quantities {
        let p = &self.p;
        let w = x[W_F] - x[W_B];
        let (x_e, f_e, n_in) = match &p.linkage {
            None => (0.0, 0.0, self.u.n.max(0.0)),
            Some(l) => {
                let (x_e, f_e) = (self.x_e(t), l.dir * self.u.f_s);
                let n_in = l.linkage.stop_force(self.mode.stop, RING_STOP, x_e, f_e);
                (x_e, f_e, n_in)
            }
        };
        // docs/design/cone.md section 2: below F_threshold no force acts; the threshold is not
        // subtracted.
        let f_n = if self.mode.pressed { n_in } else { 0.0 };
        let s = self.mode.clutch.sign();
        let (mu_k, mu_s) = p.coefficients.at(&self.mode, x[TEMP], s * w);
        let (tau_k, tau_s) = (mu_k * f_n * p.r_eff, mu_s * f_n * p.r_eff);
        let (tau, p_loss) = match self.mode.clutch {
            ClutchMode::Locked => (self.required_torque(), 0.0),
            _ => (-s * tau_k - p.c_visc * w, s * w * tau_k + p.c_visc * w * w),
        };
        Quantities {
            w,
            x_e,
            f_e,
            n_in,
            f_n,
            tau_k,
            tau_s,
            engaged: f_n > 0.0 && tau_k > 0.0,
            tau,
            p_loss,
        }
    }

    fn required_torque(&self) -> f64 {
        self.p.shafts.required_torque(self.u.tau_b, self.u.tau_f)
    }
}

impl Rhs<NX> for Clutch {
    /// docs/design/cone.md sections 1, 6 and 7 with the friction sign and table regions of the
    /// mode.
    fn derivatives(&self, t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        // Locked: the shafts move as one and nothing is dissipated, whatever the friction
        // coefficients are, so the friction quantities are not needed.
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
        (dx[W_B], dx[W_F]) = self
            .p
            .shafts
            .accelerations(locked, self.u.tau_b, self.u.tau_f, tau);
        dx[PHI_B] = x[W_B];
        dx[PHI_F] = x[W_F];
        dx[E_LOSS] = p_loss;
        dx[TEMP] = self
            .p
            .thermal
            .map_or(0.0, |m| m.temperature_rate(p_loss, self.u.q_h));
        dx
    }
}

/// Names of the linkage contact states, for the event log.
fn stop_name(stop: linkage::Touching) -> &'static str {
    match stop {
        None => "linkage free",
        Some(RING_STOP) => "cone pressed against the cup",
        Some(_) => "linkage at the back hard stop",
    }
}

fn pressed_name(pressed: bool) -> &'static str {
    if pressed {
        "normal force at or above F_threshold"
    } else {
        "normal force below F_threshold"
    }
}

impl HeldInputs<NX> for Clutch {
    type Inputs = Inputs;
    fn held(&mut self) -> &mut Inputs {
        &mut self.u
    }
    /// The linkage position along the engaging direction at time `t` (0 without a linkage).
    fn x_e(&self, t: f64) -> f64 {
        let (t0, path) = &self.linkage_path;
        path.position(t - t0)
    }
    /// Starts the linkage's exact trajectory anew at `(t, x_e)` with the present force and
    /// contact state (`x_e` from the trajectory so far, taken before they changed).
    fn restart_linkage(&mut self, t: f64, x_e: f64) {
        let path = self.p.linkage.map_or(Trajectory::REST, |l| {
            l.linkage
                .trajectory(self.mode.stop, x_e, l.dir * self.u.f_s)
        });
        self.linkage_path = (t, path);
    }
}

impl FrictionClutch<NX> for Clutch {
    /// The linkage contact, the threshold state, the temperature and the slip-speed regions.
    const DISCRETE_PARTS: usize = 4;

    /// Decides the first part of the discrete state other than the friction mode that does
    /// not hold at `(t, x)`. A table with `extrapolation_method = Error` fails here when its
    /// argument leaves the table.
    fn next_discrete(
        &mut self,
        t: f64,
        x: &[f64; NX],
    ) -> Result<Option<Transition>, integrator::StepError> {
        let q = self.quantities(t, x);
        if let Some(l) = &self.p.linkage {
            let stop = l.linkage.contact_at(q.x_e, q.f_e);
            if stop != self.mode.stop {
                let from = stop_name(self.mode.stop);
                self.mode.stop = stop;
                return Ok(Some(Transition {
                    from,
                    to: stop_name(stop),
                }));
            }
        }
        let pressed = q.n_in >= self.p.f_threshold;
        if pressed != self.mode.pressed {
            self.mode.pressed = pressed;
            return Ok(Some(Transition {
                from: pressed_name(!pressed),
                to: pressed_name(pressed),
            }));
        }
        let table_error =
            |e: String| integrator::StepError::new(format!("at t = {t}: {e}", t = Num(t)));
        if let Some((axis, extrapolation)) = self.p.coefficients.temperature_axis() {
            let seg = axis
                .segment(x[TEMP], extrapolation, "T")
                .map_err(table_error)?;
            if seg != self.mode.seg_t {
                self.mode.seg_t = seg;
                return Ok(Some(Transition {
                    from: "T in a temperature_vector interval",
                    to: "T in the adjacent interval",
                }));
            }
        }
        if let Some((axis, extrapolation)) = self.p.coefficients.speed_axis() {
            let seg = axis
                .segment(q.w.abs(), extrapolation, "|w|")
                .map_err(table_error)?;
            if seg != self.mode.seg_w {
                self.mode.seg_w = seg;
                return Ok(Some(Transition {
                    from: "|w| in a w_vector interval",
                    to: "|w| in the adjacent interval",
                }));
            }
        }
        Ok(None)
    }
    /// What the friction mode decision needs at state `x`.
    fn contact(&self, t: f64, x: &[f64; NX]) -> Contact {
        self.contact_of(&self.quantities(t, x))
    }
    /// Enters friction mode `to`, merging the speeds when it is Locked (the merge loss goes to
    /// `E_loss`, docs/design/cone.md section 3, and heats the thermal mass).
    fn switch(&mut self, to: Option<ClutchMode>, x: &mut [f64; NX]) -> Option<Transition> {
        let to = to?;
        let from = self.mode.clutch;
        if to == ClutchMode::Locked {
            let loss = self.p.shafts.merge_at(x, W_B, W_F);
            x[E_LOSS] += loss;
            // **[decision]** The merge loss is dissipated heat like the friction loss, so an
            // adiabatic run heats by exactly E_loss / thermal_mass.
            if let Some(m) = &self.p.thermal {
                x[TEMP] += loss / m.heat_capacity;
            }
            // Merged: no slip, so within the velocity tolerance (not logged as a change).
            self.mode.in_band = true;
        }
        self.mode.clutch = to;
        Some(Transition {
            from: from.name(),
            to: to.name(),
        })
    }

    fn friction_state(&mut self) -> (ClutchMode, &mut bool) {
        (self.mode.clutch, &mut self.mode.in_band)
    }

    fn slip(&self, x: &[f64; NX]) -> (f64, f64) {
        (x[W_F] - x[W_B], self.p.w_tol)
    }
}

impl Hybrid<NX> for Clutch {
    fn indicators(&self, t: f64, x: &[f64; NX]) -> Indicators {
        let q = self.quantities(t, x);
        let mut g = Indicators::NONE;
        if let Some(l) = &self.p.linkage {
            g.extend(|out| l.linkage.indicators(self.mode.stop, q.x_e, q.f_e, out));
        }
        // Signed so that it is non-negative while the threshold state holds. With the normal
        // force a physical signal it is constant within a Co-Simulation step (the input is
        // held); in Model Exchange the input moves with the host's time.
        let above = q.n_in - self.p.f_threshold;
        g.push(if self.mode.pressed { above } else { -above });
        if let Some((axis, _)) = self.p.coefficients.temperature_axis() {
            g.extend(|out| {
                out[..2].copy_from_slice(&axis.edges(self.mode.seg_t, x[TEMP]));
                2
            });
        }
        let (mode, in_band, c) = (self.mode.clutch, self.mode.in_band, self.contact_of(&q));
        g.extend(|out| friction::indicators(mode, &c, self.p.w_tol, in_band, out));
        // The slip-speed table's interval, while slipping (|w| as sign(mode) w, smooth).
        if mode != ClutchMode::Locked
            && let Some((axis, _)) = self.p.coefficients.speed_axis()
        {
            g.extend(|out| {
                out[..2].copy_from_slice(&axis.edges(self.mode.seg_w, mode.sign() * q.w));
                2
            });
        }
        g
    }

    /// One pass of the event iteration: this model's discrete state, then the friction mode
    /// and the velocity band ([`friction_clutch::next_mode`]).
    fn next_mode(
        &mut self,
        t: f64,
        x: &mut [f64; NX],
    ) -> Result<Option<Transition>, integrator::StepError> {
        friction_clutch::next_mode(self, t, x)
    }

    fn settle(&mut self, t: f64, x: &mut [f64; NX]) -> Result<&'static str, integrator::StepError> {
        friction_clutch::settle(self, t, x)
    }

    /// The normal force as a physical signal and either the clutch locked (the shafts at their
    /// common acceleration whatever the friction model; a thermal mass heated by `Q_H` alone,
    /// linearly in time, with a Linear temperature table) or fixed friction coefficients (no
    /// thermal model): with held inputs the motion is known in closed form
    /// ([`friction_clutch::motion`]).
    fn exact(&self, t0: f64, x0: [f64; NX]) -> Option<Exact<impl Fn(f64) -> [f64; NX]>> {
        let locked = self.mode.clutch == ClutchMode::Locked;
        let fixed = matches!(self.p.coefficients, Coefficients::Fixed { .. });
        // Locked and heated, the static limit follows the temperature table, whose argument
        // rises linearly in time.
        let static_limit_monotone = match &self.p.coefficients {
            Coefficients::Temperature { mu_s, .. }
            | Coefficients::TemperatureVelocity { mu_s, .. } => mu_s.monotone_in_each_region(),
            _ => true,
        };
        if self.p.linkage.is_some() || !((locked && static_limit_monotone) || fixed) {
            return None;
        }
        let (tau_k, heating) = if locked {
            let heating = self
                .p
                .thermal
                .map_or(0.0, |m| m.temperature_rate(0.0, self.u.q_h));
            (0.0, heating)
        } else {
            (self.quantities(t0, &x0).tau_k, 0.0)
        };
        let (motion, span) = friction_clutch::motion(
            &self.p.shafts,
            self.mode.clutch,
            (self.u.tau_b, self.u.tau_f),
            (tau_k, self.p.c_visc),
            (x0[W_B], x0[W_F]),
            self.p.w_tol,
        );
        let flow = move |t: f64| friction_clutch::follow(&motion, (t0, x0), heating, t);
        Some(Exact { flow, span })
    }
}

impl Clutch {
    /// [`FrictionClutch::contact`] from the quantities already computed.
    fn contact_of(&self, q: &Quantities) -> Contact {
        let w_dot = match self.mode.clutch {
            ClutchMode::Locked => 0.0,
            _ => self
                .p
                .shafts
                .slip_acceleration(self.u.tau_b, self.u.tau_f, q.tau),
        };
        Contact {
            w: q.w,
            w_dot,
            tau_s: q.tau_s,
            engaged: q.engaged,
            tau_req: self.required_torque(),
        }
    }
}

impl System<NX> for Clutch {
    type Vars = ConeVariables;
    type Discrete = HeldMode<Inputs, Mode>;

    fn discrete(&self) -> Self::Discrete {
        HeldMode::new(self.u, self.mode, &self.linkage_path)
    }

    /// The linkage contact must be a stop of this configuration's linkage, the table regions
    /// regions of its tables.
    fn install(&mut self, d: &Self::Discrete, t: f64) -> Result<(), String> {
        running::held_inputs(&d.u.named())?;
        let c = &self.p.coefficients;
        running::stop(
            "mode.stop",
            d.mode.stop,
            self.p.linkage.as_ref().map(|l| &l.linkage),
        )?;
        running::region(
            "mode.seg_t",
            d.mode.seg_t,
            c.temperature_axis().map(|(a, _)| a),
        )?;
        running::region("mode.seg_w", d.mode.seg_w, c.speed_axis().map(|(a, _)| a))?;
        let (t0, x_e0) = d.linkage.checked(t)?;
        (self.u, self.mode) = (d.u, d.mode);
        self.restart_linkage(t0, x_e0);
        Ok(())
    }

    fn inputs(v: &ConeVariables) -> Inputs {
        Inputs::new(v)
    }

    /// The output `X`: `dir` times the position along the engaging direction.
    fn linkage_state(&self, t: f64) -> f64 {
        self.p.linkage.map_or(0.0, |l| l.dir * self.x_e(t))
    }

    fn linkage_rate(&self, t: f64, _x: &[f64; NX]) -> f64 {
        let speed = linkage_speed(&self.linkage_path, t);
        self.p.linkage.map_or(0.0, |l| l.dir * speed)
    }

    fn set_linkage_state(&mut self, t: f64, value: f64) {
        if let Some(l) = self.p.linkage {
            self.restart_linkage(t, l.dir * value);
        }
    }

    /// The discrete state at the start follows from the parameters and inputs: the linkage
    /// contact, threshold and table regions silently, then the friction mode through the event
    /// iteration (a Locked start that cannot hold unlocks at once; an Unlocked start at zero
    /// slip may lock), which is logged.
    fn prepare(&mut self, t: f64, x: &[f64; NX], v: &ConeVariables) -> Result<(), String> {
        friction_clutch::settle_discrete(self, t, x).map_err(|e| e.message)?;
        let x_e0 = self.p.linkage.map_or(0.0, |l| l.dir * v.delta_p_start);
        self.restart_linkage(t, x_e0);
        Ok(())
    }

    fn write_outputs(&self, t: f64, x: &[f64; NX], v: &mut ConeVariables) {
        let q = self.quantities(t, x);
        let locked = self.mode.clutch == ClutchMode::Locked;
        v.w_B = x[W_B];
        v.w_F = x[W_F];
        v.phi_B = x[PHI_B];
        v.phi_F = x[PHI_F];
        v.w = q.w;
        v.tau = q.tau;
        v.tau_K = q.tau_k;
        v.tau_S = q.tau_s;
        v.F_N = q.f_n;
        v.mode = self.mode.clutch.output();
        v.locked = locked;
        v.engaged = q.engaged;
        v.P_loss = if locked {
            0.0
        } else {
            (q.w * q.tau_k).abs() + self.p.c_visc * q.w * q.w
        };
        v.E_loss = x[E_LOSS];
        v.T = x[TEMP];
        v.X = self.p.linkage.map_or(0.0, |l| l.dir * q.x_e);
        let dx = self.rates(x, Some(&q));
        v.der_phi_B = dx[PHI_B];
        v.der_phi_F = dx[PHI_F];
        v.der_w_B = dx[W_B];
        v.der_w_F = dx[W_F];
        v.der_E_loss = dx[E_LOSS];
        v.der_T = dx[TEMP];
        v.der_X = self.linkage_rate(t, x);
    }
}

/// A running Cone Clutch: the hybrid system, time, state and integrator. Plain data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    sim: Simulation<Clutch, NX>,
}

impl Model for Cone {
    type Vars = ConeVariables;

    fn description() -> &'static Description<ConeVariables> {
        &DESCRIPTION
    }

    fn configure(v: &ConeVariables, experiment: &Experiment) -> Result<Cone, String> {
        let p = Params::new(v)?;
        let locked = p.initial_state == InitialState::Locked;
        if locked && v.w_B_start != v.w_F_start {
            return Err(format!(
                "initial_state = Locked requires w_B_start ({}) to equal w_F_start ({})",
                Num(v.w_B_start),
                Num(v.w_F_start)
            ));
        }
        let x_e0 = p.linkage.map_or(0.0, |l| l.dir * v.delta_p_start);
        let clutch = if locked {
            ClutchMode::Locked
        } else {
            ClutchMode::slipping(v.w_F_start - v.w_B_start)
        };
        let solver = shaft_solver(
            experiment.tolerance,
            (v.w_B_start, v.w_F_start),
            v.J_B + v.J_F,
            v.temperature_start,
            p.thermal.is_some(),
        );
        let sim = Simulation {
            sys: Clutch {
                p,
                u: Inputs::new(v),
                mode: Mode {
                    clutch,
                    stop: None,
                    pressed: false,
                    in_band: (v.w_F_start - v.w_B_start).abs() <= v.w_tol || locked,
                    seg_t: 0,
                    seg_w: 0,
                },
                linkage_path: (experiment.start_time, Trajectory::at_rest(x_e0)),
            },
            t: experiment.start_time,
            x: [0.0, 0.0, v.w_B_start, v.w_F_start, 0.0, v.temperature_start],
            solver,
            settled: None,
        };
        Ok(Cone { sim })
    }

    fn retune(&mut self, v: &ConeVariables) -> Result<(), String> {
        self.sim.sys.p = Params::new(v)?;
        self.sim.restart();
        Ok(())
    }

    fn running(&self) -> &dyn Running<ConeVariables> {
        &self.sim
    }

    fn running_mut(&mut self) -> &mut dyn Running<ConeVariables> {
        &mut self.sim
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clutch(clutch: ClutchMode) -> Clutch {
        let v = ConeVariables::default();
        Clutch {
            p: Params::new(&v).unwrap(),
            u: Inputs::new(&v),
            mode: Mode {
                clutch,
                stop: None,
                pressed: true,
                in_band: false,
                seg_t: 0,
                seg_w: 0,
            },
            linkage_path: (0.0, Trajectory::REST),
        }
    }

    #[test]
    fn chatter_guard_locks_an_engaged_clutch_within_its_static_limit() {
        let mut c = clutch(ClutchMode::SlipPositive);
        let mut x = [0.0, 0.0, 100.0, 100.0 + 1e-4, 0.0, 300.0];
        assert_eq!(c.settle(0.0, &mut x), Ok("Locked"));
        assert_eq!(x[W_B], x[W_F], "speeds merged");
        // Beyond the static limit (tau_req = J_F tau_B / J = 20 N.m > tau_S = 10.7 N.m) the
        // slip goes the way the torques drive it: F lags.
        let mut c = clutch(ClutchMode::SlipPositive);
        c.u.tau_b = 70.0;
        let mut x = [0.0, 0.0, 100.0, 100.0 + 1e-4, 0.0, 300.0];
        assert_eq!(c.settle(0.0, &mut x), Ok("Slipping-"));
    }

    #[test]
    fn chatter_guard_fails_the_step_where_the_state_left_an_error_table() {
        // TemperatureDependent with extrapolation_method = Error, the temperature beyond
        // temperature_vector [280, 320] K when the guard acts: the step fails with the table's
        // message (the guard used to ignore it and leave the region stale).
        let v = ConeVariables {
            friction_model: 3,
            extrapolation_method: 3,
            ..ConeVariables::default()
        };
        let mut c = clutch(ClutchMode::SlipPositive);
        c.p = Params::new(&v).unwrap();
        let mut x = [0.0, 0.0, 100.0, 100.0 + 1e-4, 0.0, 400.0];
        assert_eq!(
            c.settle(0.0, &mut x).unwrap_err().message,
            "at t = 0: T (400) is outside the range [280, 320] of temperature_vector \
             (extrapolation_method = Error)"
        );
    }

    #[test]
    fn effective_radius_of_the_default_geometry() {
        // docs/design/cone.md section 2: 150 mm, 100 mm, 12 deg give 0.30462 m.
        let r = effective_radius(0.15, 0.10, 12.0 * RAD_PER_DEG);
        assert!((r - 0.30462).abs() < 5e-6, "{r}");
        // docs/design/numerics.md: alpha = 90 deg, d_i = 0, d_o = 3 m give exactly 1 m.
        assert!((effective_radius(3.0, 0.0, 90.0 * RAD_PER_DEG) - 1.0).abs() < 1e-15);
    }
}
