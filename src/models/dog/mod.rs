//! Dog.fmu: the Dog Clutch (Engee `Engee1DMechanical.Clutches.Dog`) between two rigid shafts,
//! ring R (input shaft, the base) and hub H (output shaft, the follower) (`docs/design/dog.md`).
//!
//! The block offers four torque transmission models, one module each; this module holds the
//! interface they share and chooses between them at initialization:
//! - [`two_mode`]: engaged or disengaged, switched by a command (docs/design/dog.md section 2);
//! - [`approximation`]: the friction clutch approximation (section 3);
//! - [`backlash`]: teeth with backlash and a stiff contact, solved exactly (section 4);
//! - [`modal`]: engagement modes of the shift linkage with the engagement block (section 5).

pub mod approximation;
pub mod backlash;
pub mod modal;
mod port;
pub mod two_mode;

use crate::instance::{Experiment, Interface, Model};
use crate::integrator::MAX_INDICATORS;
use crate::integrator::{Dopri5, Simulation};
use crate::model_description::{
    DefaultExperiment, Description, ExchangeInfo, Knowns::Every, Knowns::These, ModelInfo,
};
use crate::model_variables;
use crate::physics::shafts::Shafts;
use crate::variables::units::*;
use crate::variables::{EnumType, Meta, Num};

use super::shared::{self, *};
use crate::instance::Running;

pub static TORQUE_TRANSMISSION_MODEL: EnumType = EnumType {
    name: "TorqueTransmissionModel",
    description: "How the dog clutch transmits torque",
    items: &[
        ("TwoMode", "engaged or disengaged by a command"),
        (
            "FrictionClutchApproximation",
            "a friction clutch whose torque limit follows the tooth overlap",
        ),
        (
            "DynamicWithBacklash",
            "teeth with backlash, torsional compliance and contact forces",
        ),
        (
            "DynamicModal",
            "engagement modes with the engagement block of the shift linkage",
        ),
    ],
};

pub static TWO_MODE_SHIFT_LINKAGE_MODEL: EnumType = EnumType {
    name: "TwoModeShiftLinkageModel",
    description: "How the two-mode clutch is commanded",
    items: &[
        ("LogicControlled", "engage while the input S is above 0.5"),
        (
            "PhysicalSignal",
            "engage while the prescribed linkage position x_S gives enough tooth overlap",
        ),
    ],
};

/// `torque_transmission_model` ([`TORQUE_TRANSMISSION_MODEL`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum TorqueTransmissionModel {
    TwoMode,
    FrictionClutchApproximation,
    DynamicWithBacklash,
    DynamicModal,
}

impl TorqueTransmissionModel {
    fn parse(value: i32) -> Result<TorqueTransmissionModel, String> {
        use TorqueTransmissionModel::*;
        let all = [
            TwoMode,
            FrictionClutchApproximation,
            DynamicWithBacklash,
            DynamicModal,
        ];
        shared::parse(
            "torque_transmission_model",
            &TORQUE_TRANSMISSION_MODEL,
            value,
            all,
        )
    }
}

/// `two_mode_shift_linkage_model` ([`TWO_MODE_SHIFT_LINKAGE_MODEL`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum TwoModeShiftLinkageModel {
    LogicControlled,
    PhysicalSignal,
}

impl TwoModeShiftLinkageModel {
    fn parse(value: i32) -> Result<TwoModeShiftLinkageModel, String> {
        use TwoModeShiftLinkageModel::*;
        shared::parse(
            "two_mode_shift_linkage_model",
            &TWO_MODE_SHIFT_LINKAGE_MODEL,
            value,
            [LogicControlled, PhysicalSignal],
        )
    }
}

/// Default `ring_hub_backlash`: the clearance when disengaged.
const RING_HUB_BACKLASH: f64 = 0.003;
/// Default `tooth_height`.
const TOOTH_HEIGHT: f64 = 0.01;
/// The fully engaged linkage position of the defaults, ring-hub clearance plus tooth height
/// (the default of `x_S`).
const FULL_ENGAGEMENT: f64 = RING_HUB_BACKLASH + TOOTH_HEIGHT;

model_variables! {
    /// Every variable of Dog.fmu (`docs/design/interface.md`), in value-reference order.
    pub struct DogVariables {
        /// External torque on the ring (input) shaft R
        tau_R: f64 = 0.0, Meta::input(&TORQUE);
        /// External torque on the hub (output) shaft H
        tau_H: f64 = 0.0, Meta::input(&TORQUE);
        /// Logic shift command (TwoMode, LogicControlled): engage while S > 0.5
        S: f64 = 1.0, Meta::input(&DIMENSIONLESS);
        /// Prescribed shift linkage position (physical-signal control)
        x_S: f64 = FULL_ENGAGEMENT, Meta::input(&LENGTH);
        /// Force on the shift linkage (conserving-port control, DynamicModal)
        F_S: f64 = 0.0, Meta::input(&FORCE);
        /// Heat flow into thermal port T (FrictionClutchApproximation with has_thermal_port)
        Q_T: f64 = 0.0, Meta::input(&HEAT_FLOW_RATE);

        /// Speed of the ring shaft R
        w_R: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Speed of the hub shaft H
        w_H: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Angle of the ring shaft R
        phi_R: f64 = 0.0, Meta::output(&ANGLE);
        /// Angle of the hub shaft H
        phi_H: f64 = 0.0, Meta::output(&ANGLE);
        /// Relative speed w_H - w_R
        w: f64 = 0.0, Meta::output(&ANGULAR_VELOCITY);
        /// Relative angle phi_H - phi_R
        dphi: f64 = 0.0, Meta::output(&ANGLE);
        /// Torque the clutch applies to the hub; the ring receives -tau
        tau: f64 = 0.0, Meta::output(&TORQUE);
        /// Shift linkage position (TwoMode LogicControlled: ring_hub_backlash + tooth_height when engaged, else 0)
        X: f64 = 0.0, Meta::output(&LENGTH);
        /// Teeth engaged: torque can be transmitted
        engaged: bool = false, Meta::boolean_output();
        /// Shafts locked together
        locked: bool = false, Meta::boolean_output();
        // The description (in the model description: its words are part of the GUID) names the
        // design page by its bare name, docs/design/dog.md.
        /// Model-specific state (dog.md): TwoMode 0 disengaged, 1 engaged; FrictionClutchApproximation -1 slipping with w < 0, 0 locked, +1 slipping with w > 0; DynamicWithBacklash 0 disengaged, 1 blocked, 2 free play, 3 teeth in contact; DynamicModal 0 disengaged, 1 blocked, 2 static contact, 3 engaged
        mode: i32 = 0, Meta::integer_output();
        /// Force the clutch exerts on the shift linkage
        F_linkage: f64 = 0.0, Meta::output(&FORCE);
        /// Dissipated power
        P_loss: f64 = 0.0, Meta::output(&POWER);
        /// Energy dissipated since the start, including impacts at engagement
        E_loss: f64 = 0.0, Meta::output(&ENERGY);
        /// Temperature (FrictionClutchApproximation with has_thermal_port; else temperature_start)
        T: f64 = 0.0, Meta::output(&TEMPERATURE);

        /// Inertia of the ring side R
        J_R: f64 = 0.01, Meta::parameter(&INERTIA);
        /// Inertia of the hub side H
        J_H: f64 = 0.01, Meta::parameter(&INERTIA);
        /// Initial speed of the ring shaft R
        w_R_start: f64 = 1000.0 * RAD_S_PER_RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Initial speed of the hub shaft H
        w_H_start: f64 = 997.0 * RAD_S_PER_RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Torque transmission model
        torque_transmission_model: i32 = 1, Meta::enum_parameter(&TORQUE_TRANSMISSION_MODEL);
        /// Engagement speed threshold: the teeth engage only below this relative speed (TwoMode, DynamicModal)
        w_threshold: f64 = 5.0 * RAD_S_PER_RPM, Meta::parameter(&ANGULAR_VELOCITY);
        /// Thermal port (FrictionClutchApproximation)
        has_thermal_port: bool = false, Meta::boolean_parameter();
        /// Clutch teeth mean radius
        teeth_mean_radius: f64 = 0.05, Meta::parameter(&LENGTH);
        /// Maximum transmitted torque (FrictionClutchApproximation without thermal port)
        T_max_const: f64 = 1000.0, Meta::parameter(&TORQUE);
        /// Length of temperature_vector and T_max_vector
        n_T: i32 = 3, Meta::integer_parameter(1, 10);
        /// Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)
        temperature_vector: [f64; 10] = pad([280.0, 300.0, 320.0]), Meta::parameter(&TEMPERATURE);
        /// Maximum transmitted torque at temperature_vector
        T_max_vector: [f64; 10] = pad([1000.0, 1050.0, 1000.0]), Meta::parameter(&TORQUE);
        /// Table interpolation
        interpolation_method: i32 = 1, Meta::enum_parameter(&INTERPOLATION);
        /// Table extrapolation
        extrapolation_method: i32 = 1, Meta::enum_parameter(&EXTRAPOLATION);
        /// Number of teeth (integer valued, DynamicWithBacklash)
        teeth_count: f64 = 6.0, Meta::parameter(&DIMENSIONLESS);
        /// Rotational backlash, the total play between the teeth (DynamicWithBacklash)
        delta_phi_backlash: f64 = 10.0 * RAD_PER_DEG, Meta::parameter(&ANGLE);
        /// Torsional stiffness of the teeth in contact (DynamicWithBacklash)
        k_backlash: f64 = 1e7, Meta::parameter(&ROTATIONAL_STIFFNESS);
        /// Torsional damping of the teeth in contact (DynamicWithBacklash)
        C_backlash: f64 = 100.0, Meta::parameter(&ROTATIONAL_DAMPING);
        /// Abstract shift linkage control (TwoMode)
        two_mode_shift_linkage_model: i32 = 1, Meta::enum_parameter(&TWO_MODE_SHIFT_LINKAGE_MODEL);
        /// Tooth height
        tooth_height: f64 = TOOTH_HEIGHT, Meta::parameter(&LENGTH);
        /// Ring-hub clearance when disengaged
        ring_hub_backlash: f64 = RING_HUB_BACKLASH, Meta::parameter(&LENGTH);
        /// Shift linkage control (FrictionClutchApproximation, DynamicWithBacklash)
        shift_linkage_model: i32 = 1, Meta::enum_parameter(&SHIFT_LINKAGE_MODEL);
        /// Hard stop at the back of the shift linkage (conserving port)
        enable_hard_stop: bool = true, Meta::boolean_parameter();
        /// Ring stop stiffness (conserving port)
        k_hard_stop: f64 = 1e6, Meta::parameter(&TRANSLATIONAL_STIFFNESS);
        /// Ring stop damping (conserving port)
        c_hard_stop: f64 = 1000.0, Meta::parameter(&TRANSLATIONAL_DAMPING);
        /// Shift linkage viscous friction coefficient (conserving port)
        translational_viscous_coefficient: f64 = 100.0, Meta::parameter(&TRANSLATIONAL_DAMPING);
        /// Tooth-tooth kinetic friction coefficient on the linkage (DynamicWithBacklash, conserving port)
        tooth_to_tooth_kinetic_friction_coefficient: f64 = 0.05, Meta::parameter(&COEFFICIENT);
        /// Shift linkage viscous friction when engaged (DynamicModal)
        engaged_viscous_coefficient: f64 = 100.0, Meta::parameter(&TRANSLATIONAL_DAMPING);
        /// Shift linkage viscous friction when disengaged (DynamicModal)
        disengaged_viscous_coefficient: f64 = 50.0, Meta::parameter(&TRANSLATIONAL_DAMPING);
        /// Static contact speed threshold of the linkage at the engagement block (DynamicModal)
        v_static_contact_threshold: f64 = 0.1, Meta::parameter(&VELOCITY);
        /// Static contact release force threshold (DynamicModal)
        F_static_contact_release_threshold: f64 = 0.001, Meta::parameter(&FORCE);
        /// Which linkage displacement engages the clutch
        linkage_travel_direction: i32 = 1, Meta::enum_parameter(&LINKAGE_TRAVEL_DIRECTION);
        /// Tooth overlap to engage
        overlap_length_threshold: f64 = 0.003, Meta::parameter(&LENGTH);
        /// Maximum engagement speed: above it the linkage is blocked at the teeth (conserving port; 1e10 stands for no limit)
        delta_w_threshold: f64 = 1e10, Meta::parameter(&ANGULAR_VELOCITY);
        /// Engagement block stiffness (DynamicModal)
        k_engagement: f64 = 1e7, Meta::parameter(&TRANSLATIONAL_STIFFNESS);
        /// Engagement block damping (DynamicModal)
        C_engagement: f64 = 300.0, Meta::parameter(&TRANSLATIONAL_DAMPING);
        /// Initial shift linkage position (conserving port)
        delta_p_start: f64 = 0.0, Meta::parameter(&LENGTH);
        /// Clutch state at the start (FrictionClutchApproximation, DynamicWithBacklash)
        initial_state: i32 = 1, Meta::enum_parameter(&INITIAL_STATE);
        /// Initial ring-hub offset angle phi_H - phi_R
        delta_phi_start: f64 = 0.0, Meta::parameter(&ANGLE);
        /// Heat capacity of the clutch (thermal port)
        thermal_mass: f64 = 50e3, Meta::parameter(&HEAT_CAPACITY);
        /// Initial temperature
        temperature_start: f64 = 300.0, Meta::parameter(&TEMPERATURE);
        /// Lock velocity tolerance of the friction clutch approximation
        w_tol: f64 = 0.001, Meta::parameter(&ANGULAR_VELOCITY);
        /// Smoothing velocity of the tooth-tooth friction (tanh)
        v_threshold: f64 = 0.01, Meta::parameter(&VELOCITY);

        /// Shift linkage position along the engaging direction: the conserving port's continuous state in Model Exchange (0 where S, x_S or a command prescribes the linkage)
        x_linkage: f64 = 0.0, Meta::local(&LENGTH);
        /// Time derivative of phi_R, the state derivative of Model Exchange (equals w_R)
        der_phi_R: f64 = 0.0, Meta::derivative("der(phi_R)", &ANGULAR_VELOCITY);
        /// Time derivative of phi_H (equals w_H)
        der_phi_H: f64 = 0.0, Meta::derivative("der(phi_H)", &ANGULAR_VELOCITY);
        /// Angular acceleration of the ring shaft R
        der_w_R: f64 = 0.0, Meta::derivative("der(w_R)", &ANGULAR_ACCELERATION);
        /// Angular acceleration of the hub shaft H
        der_w_H: f64 = 0.0, Meta::derivative("der(w_H)", &ANGULAR_ACCELERATION);
        /// Time derivative of E_loss: the dissipated power of the current mode
        der_E_loss: f64 = 0.0, Meta::derivative("der(E_loss)", &POWER);
        /// Time derivative of the temperature T (0 without the thermal port)
        der_T: f64 = 0.0, Meta::derivative("der(T)", &TEMPERATURE_RATE);
        /// Shift linkage speed along the engaging direction (0 where the linkage is prescribed)
        der_x_linkage: f64 = 0.0, Meta::derivative("der(x_linkage)", &VELOCITY);
    }
}

static INFO: ModelInfo<DogVariables> = ModelInfo {
    identifier: "Dog",
    name: "Dog",
    guid: "{cd44510b-4e5c-527e-b0b2-f4065ee3b483}",
    description: "Dog Clutch (Engee1DMechanical.Clutches.Dog) between two rigid shafts: \
                  external torques in, speeds and angles out",
    fields: DogVariables::FIELDS,
    exchange: ExchangeInfo {
        // The state vector the four models share in Model Exchange ([`state`]), then the
        // linkage position (`running::System::linkage_state`). The torque, the modes and the
        // rates depend, across the four models, on every input and state (`Every`).
        states: &["phi_R", "phi_H", "w_R", "w_H", "E_loss", "T", "x_linkage"],
        event_indicators: MAX_INDICATORS,
        dependencies: &[
            ("w_R", These(&["w_R"])),
            ("w_H", These(&["w_H"])),
            ("phi_R", These(&["phi_R"])),
            ("phi_H", These(&["phi_H"])),
            ("w", These(&["w_R", "w_H"])),
            ("dphi", These(&["phi_R", "phi_H"])),
            ("tau", Every),
            ("X", Every),
            ("engaged", Every),
            ("locked", Every),
            ("mode", Every),
            ("F_linkage", Every),
            ("P_loss", Every),
            ("E_loss", These(&["E_loss"])),
            ("T", These(&["T"])),
            ("der(phi_R)", These(&["w_R"])),
            ("der(phi_H)", These(&["w_H"])),
            ("der(w_R)", Every),
            ("der(w_H)", Every),
            ("der(E_loss)", Every),
            ("der(T)", Every),
            ("der(x_linkage)", Every),
        ],
    },
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.1,
        step_size: 1e-3,
        tolerance: 1e-6,
    },
};

static DESCRIPTION: std::sync::LazyLock<Description<DogVariables>> =
    std::sync::LazyLock::new(|| Description::new(&INFO));

/// The state layout the Dog's models share (in Model Exchange all four, before the linkage
/// state; in Co-Simulation the three integrated by Dormand-Prince): the Cone's
/// (`friction_clutch::SHAFT_STATE`), with the temperature always a state, constant without the
/// thermal port.
mod state {
    use crate::models::friction_clutch;

    pub const PHI_R: usize = 0;
    pub const PHI_H: usize = 1;
    pub const W_R: usize = 2;
    pub const W_H: usize = 3;
    pub const E_LOSS: usize = 4;
    pub const TEMP: usize = 5;
    pub const NX: usize = 6;
    const _: () = assert!(matches!(
        friction_clutch::SHAFT_STATE,
        (PHI_R, PHI_H, W_R, W_H, E_LOSS, TEMP)
    ));
}

/// Writes the shafts' outputs of the state `x` (the layout of [`state`]) into `v`: speeds,
/// angles, and their differences.
fn write_shafts(x: &[f64; state::NX], v: &mut DogVariables) {
    use state::*;
    v.w_R = x[W_R];
    v.w_H = x[W_H];
    v.phi_R = x[PHI_R];
    v.phi_H = x[PHI_H];
    v.w = x[W_H] - x[W_R];
    v.dphi = x[PHI_H] - x[PHI_R];
}

/// Writes the state derivatives `dx` (the layout of [`state`]) and the linkage state and its
/// rate (`linkage`) into `v`.
fn write_rates(dx: &[f64; state::NX], linkage: (f64, f64), v: &mut DogVariables) {
    use state::*;
    v.der_phi_R = dx[PHI_R];
    v.der_phi_H = dx[PHI_H];
    v.der_w_R = dx[W_R];
    v.der_w_H = dx[W_H];
    v.der_E_loss = dx[E_LOSS];
    v.der_T = dx[TEMP];
    (v.x_linkage, v.der_x_linkage) = linkage;
}

/// The integrator of a Dog model without a thermal mass, in the shared state layout (`PHI_R ..
/// TEMP`) from the start speeds `w_r`, `w_h` and temperature `temp`: the speeds and the energy
/// in its error norm, the angles and the constant temperature not (in Model Exchange these set
/// the states' nominals).
fn shaft_solver(rtol: f64, (w_r, w_h): (f64, f64), v: &DogVariables, temp: f64) -> Dopri5<6> {
    shared::shaft_solver(rtol, (w_r, w_h), v.J_R + v.J_H, temp, false)
}

/// The two shafts of `v`, checked.
fn shafts(v: &DogVariables) -> Result<Shafts, String> {
    Ok(Shafts::new(
        positive("J_R", v.J_R)?,
        positive("J_H", v.J_H)?,
    ))
}

/// Initial speeds, checked: finite, and equal for a start with the shafts locked.
fn start_speeds(v: &DogVariables, locked: bool) -> Result<(f64, f64), String> {
    let (w_r, w_h) = (
        finite("w_R_start", v.w_R_start)?,
        finite("w_H_start", v.w_H_start)?,
    );
    if locked && w_r != w_h {
        return Err(format!(
            "initial_state = Locked requires w_R_start ({w_r}) to equal w_H_start ({w_h})",
            w_r = Num(w_r),
            w_h = Num(w_h)
        ));
    }
    Ok((w_r, w_h))
}

/// Shift linkage geometry (docs/design/dog.md section 1), along the engaging direction `x_e = dir
/// x`: 0 fully disengaged, `g` where the teeth start to overlap, `g + h` fully engaged.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Geometry {
    /// `+1` (Positive) or `-1` (Negative).
    dir: f64,
    /// `ring_hub_backlash`: clearance when disengaged.
    g: f64,
    /// `tooth_height`.
    h: f64,
    /// `overlap_length_threshold`: the overlap needed to engage.
    z: f64,
}

impl Geometry {
    /// Checks `h > z > 0` and `g > 0` (docs/design/dog.md section 1).
    fn new(v: &DogVariables) -> Result<Geometry, String> {
        let dir = LinkageTravelDirection::parse(v.linkage_travel_direction)?.sign();
        let g = positive("ring_hub_backlash", v.ring_hub_backlash)?;
        let h = positive("tooth_height", v.tooth_height)?;
        let z = positive("overlap_length_threshold", v.overlap_length_threshold)?;
        greater("tooth_height", h, "overlap_length_threshold", z)?;
        Ok(Geometry { dir, g, h, z })
    }

    /// Tooth overlap `delta = x_e - g` at linkage position `x`.
    fn overlap(&self, x: f64) -> f64 {
        self.dir * x - self.g
    }
}

/// The running model, one variant per torque transmission model. Plain data (the variants
/// differ in size, and boxing them would put the model state on the heap).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dog(Transmission);

#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
enum Transmission {
    TwoMode(two_mode::TwoMode),
    Approximation(approximation::Approximation),
    Backlash(backlash::DynamicBacklash),
    /// The backlash model for Model Exchange, where the importer integrates its ODE.
    BacklashOde(Simulation<backlash::ode::Ode, 6>),
    Modal(modal::DynamicModal),
}

impl Model for Dog {
    type Vars = DogVariables;

    fn description() -> &'static Description<DogVariables> {
        &DESCRIPTION
    }

    fn configure(v: &DogVariables, experiment: &Experiment) -> Result<Dog, String> {
        use TorqueTransmissionModel::*;
        let model = match TorqueTransmissionModel::parse(v.torque_transmission_model)? {
            TwoMode => Transmission::TwoMode(two_mode::configure(v, experiment)?),
            FrictionClutchApproximation => {
                Transmission::Approximation(approximation::configure(v, experiment)?)
            }
            DynamicWithBacklash => match experiment.interface {
                Interface::CoSimulation => {
                    Transmission::Backlash(backlash::DynamicBacklash::configure(v, experiment)?)
                }
                Interface::ModelExchange => {
                    Transmission::BacklashOde(backlash::ode::configure(v, experiment)?)
                }
            },
            DynamicModal => Transmission::Modal(modal::configure(v, experiment)?),
        };
        Ok(Dog(model))
    }

    fn retune(&mut self, _v: &DogVariables) -> Result<(), String> {
        // Dog.fmu has no tunable parameters (docs/design/interface.md): nothing can change between
        // steps.
        Ok(())
    }

    fn running(&self) -> &dyn Running<DogVariables> {
        match &self.0 {
            Transmission::TwoMode(m) => m,
            Transmission::Approximation(m) => m,
            Transmission::Backlash(m) => m,
            Transmission::BacklashOde(m) => m,
            Transmission::Modal(m) => m,
        }
    }

    fn running_mut(&mut self) -> &mut dyn Running<DogVariables> {
        match &mut self.0 {
            Transmission::TwoMode(m) => m,
            Transmission::Approximation(m) => m,
            Transmission::Backlash(m) => m,
            Transmission::BacklashOde(m) => m,
            Transmission::Modal(m) => m,
        }
    }
}
