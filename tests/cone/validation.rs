//! Every parameter rule of docs/design/cone.md sections 2-7 and docs/design/interface.md, each in
//! its own test, with the exact message: it names the parameter, its value and the rule.

use super::*;

/// A test that changes the default parameters with `$change` and expects `$message`.
macro_rules! rule {
    ($name:ident, |$v:ident| $change:expr, $message:expr) => {
        #[test]
        fn $name() {
            let mut $v = ConeVariables::default();
            $change;
            assert_eq!(rejection(&$v), $message);
        }
    };
}

// Shafts, geometry, friction state machine.
rule!(
    j_b_positive,
    |v| v.J_B = 0.0,
    "J_B (0) must be greater than 0"
);
rule!(
    j_f_finite,
    |v| v.J_F = f64::NAN,
    "J_F (NaN) must be a finite number"
);
rule!(
    start_speed_finite,
    |v| v.w_B_start = f64::INFINITY,
    "w_B_start (inf) must be a finite number"
);
rule!(
    d_o_positive,
    |v| v.d_o = -0.1,
    "d_o (-0.1) must be greater than 0"
);
rule!(
    d_i_non_negative,
    |v| v.d_i = -0.01,
    "d_i (-0.01) must be greater than or equal to 0"
);
rule!(
    d_o_greater_than_d_i,
    |v| v.d_i = 0.2,
    "d_o (0.15) must be greater than d_i (0.2)"
);
rule!(
    alpha_positive,
    |v| v.alpha = 0.0,
    "alpha (0) must be greater than 0"
);
rule!(
    alpha_at_most_90_deg,
    |v| v.alpha = 2.0,
    "alpha (2 rad = 114.59155902616465 deg) must be at most 90 deg"
);
rule!(
    w_tol_positive,
    |v| v.w_tol = 0.0,
    "w_tol (0) must be greater than 0"
);
rule!(
    f_threshold_non_negative,
    |v| v.F_threshold = -1.0,
    "F_threshold (-1) must be greater than or equal to 0"
);
rule!(
    c_visc_non_negative,
    |v| v.c_visc = -1.0,
    "c_visc (-1) must be greater than or equal to 0"
);
rule!(
    initial_state_item,
    |v| v.initial_state = 3,
    "initial_state (3) must be one of the InitialState values 1 to 2"
);
rule!(
    locked_start_needs_equal_speeds,
    |v| v.initial_state = item::LOCKED,
    "initial_state = Locked requires w_B_start (157.07963267948966) to equal w_F_start (52.35987755982988)"
);
rule!(
    friction_model_item,
    |v| v.friction_model = 5,
    "friction_model (5) must be one of the FrictionModel values 1 to 4"
);
rule!(
    shift_linkage_model_item,
    |v| v.shift_linkage_model = 0,
    "shift_linkage_model (0) must be one of the ShiftLinkageModel values 1 to 2"
);

// Fixed coefficients.
rule!(
    mu_kinetic_positive,
    |v| v.mu_kinetic = 0.0,
    "mu_kinetic (0) must be greater than 0"
);
rule!(
    mu_static_above_mu_kinetic,
    |v| v.mu_static = 0.2,
    "mu_static (0.2) must be greater than mu_kinetic (0.3)"
);

// Tables.
rule!(
    interpolation_item,
    |v| (v.friction_model, v.interpolation_method) = (item::VELOCITY, 3),
    "interpolation_method (3) must be one of the Interpolation values 1 to 2"
);
rule!(
    extrapolation_item,
    |v| (v.friction_model, v.extrapolation_method) = (item::VELOCITY, 4),
    "extrapolation_method (4) must be one of the Extrapolation values 1 to 3"
);
rule!(
    linear_needs_two_breakpoints,
    |v| (v.friction_model, v.n_w) = (item::VELOCITY, 1),
    "n_w (1) must be at least 2 for interpolation_method = Linear"
);
rule!(
    smooth_needs_three_breakpoints,
    |v| (v.friction_model, v.interpolation_method, v.n_T) = (item::TEMPERATURE, item::SMOOTH, 2),
    "n_T (2) must be at least 3 for interpolation_method = Smooth"
);
rule!(
    length_within_capacity,
    |v| (v.friction_model, v.n_w) = (item::VELOCITY, 11),
    "n_w (11) must be at most 10 (the table capacity)"
);
rule!(
    breakpoints_strictly_increasing,
    |v| (v.friction_model, v.w_vector[2]) = (item::VELOCITY, 100.0),
    "w_vector[3] (100) must be greater than w_vector[2] (100) (breakpoints strictly increasing)"
);
rule!(
    temperature_breakpoints_strictly_increasing,
    |v| (v.friction_model, v.temperature_vector[1]) = (item::TEMPERATURE, 270.0),
    "temperature_vector[2] (270) must be greater than temperature_vector[1] (280) (breakpoints strictly increasing)"
);
rule!(
    breakpoints_finite,
    |v| (v.friction_model, v.w_vector[1]) = (item::VELOCITY, f64::NAN),
    "w_vector[2] (NaN) must be a finite number"
);
rule!(
    speed_breakpoints_non_negative,
    |v| (v.friction_model, v.w_vector[0]) = (item::VELOCITY, -1.0),
    "w_vector[1] (-1) must be greater than or equal to 0 (the table is over |w|)"
);
rule!(
    kinetic_speed_table_positive,
    |v| (v.friction_model, v.mu_kinetic_w_vector[1]) = (item::VELOCITY, 0.0),
    "mu_kinetic_w_vector[2] (0) must be greater than 0"
);
rule!(
    mu_static_above_kinetic_speed_table,
    |v| (v.friction_model, v.mu_static) = (item::VELOCITY, 0.25),
    "mu_static (0.25) must be greater than mu_kinetic_w_vector[1] (0.3)"
);
rule!(
    kinetic_temperature_table_positive,
    |v| (v.friction_model, v.mu_kinetic_T_vector[2]) = (item::TEMPERATURE, -0.1),
    "mu_kinetic_T_vector[3] (-0.1) must be greater than 0"
);
rule!(
    static_above_kinetic_per_temperature,
    |v| (v.friction_model, v.mu_static_T_vector[1]) = (item::TEMPERATURE, 0.27),
    "mu_static_T_vector[2] (0.27) must be greater than mu_kinetic_T_vector[2] (0.28)"
);
rule!(
    kinetic_matrix_positive,
    |v| (v.friction_model, v.mu_kinetic_matrix[1][2]) = (item::TEMPERATURE_VELOCITY, 0.0),
    "mu_kinetic_matrix[2,3] (0) must be greater than 0"
);
rule!(
    kinetic_matrix_below_static_of_its_row,
    |v| (v.friction_model, v.mu_kinetic_matrix[2][0]) = (item::TEMPERATURE_VELOCITY, 0.36),
    "mu_kinetic_matrix[3,1] (0.36) must be less than mu_static_T_vector[3] (0.36) (kinetic below static in each temperature row)"
);
rule!(
    matrix_values_finite,
    |v| (v.friction_model, v.mu_kinetic_matrix[0][1]) = (item::TEMPERATURE_VELOCITY, f64::NAN),
    "mu_kinetic_matrix[1,2] (NaN) must be a finite number"
);

// Thermal mass.
rule!(
    thermal_mass_positive,
    |v| (v.friction_model, v.thermal_mass) = (item::TEMPERATURE, 0.0),
    "thermal_mass (0) must be greater than 0"
);
rule!(
    temperature_start_positive,
    |v| v.temperature_start = -5.0,
    "temperature_start (-5) must be greater than 0"
);

// Conserving-port shift linkage.
rule!(
    linkage_viscous_coefficient_positive,
    |v| (v.shift_linkage_model, v.translational_viscous_coefficient) = (item::CONSERVING_PORT, 0.0),
    "translational_viscous_coefficient (0) must be greater than 0"
);
rule!(
    ring_stop_stiffness_positive,
    |v| (v.shift_linkage_model, v.k_hard_stop) = (item::CONSERVING_PORT, 0.0),
    "k_hard_stop (0) must be greater than 0"
);
rule!(
    ring_stop_damping_non_negative,
    |v| (v.shift_linkage_model, v.c_hard_stop) = (item::CONSERVING_PORT, -1.0),
    "c_hard_stop (-1) must be greater than or equal to 0"
);
rule!(
    clearance_non_negative,
    |v| (v.shift_linkage_model, v.ring_hub_backlash) = (item::CONSERVING_PORT, -0.001),
    "ring_hub_backlash (-0.001) must be greater than or equal to 0"
);
rule!(
    travel_direction_item,
    |v| (v.shift_linkage_model, v.linkage_travel_direction) = (item::CONSERVING_PORT, 3),
    "linkage_travel_direction (3) must be one of the LinkageTravelDirection values 1 to 2"
);
#[test]
fn start_behind_the_back_stop() {
    let mut v = ConeVariables::default();
    (
        v.shift_linkage_model,
        v.linkage_travel_direction,
        v.delta_p_start,
    ) = (item::CONSERVING_PORT, item::NEGATIVE, 0.001);
    assert_eq!(
        rejection(&v),
        "delta_p_start (0.001) must not lie behind the back hard stop at 0 when enable_hard_stop \
         is true (linkage_travel_direction = Negative)"
    );
    v.enable_hard_stop = false;
    Cone::initialize(&v, &Experiment::default(), &mut StepReport::default())
        .expect("no back stop: any start position");
}

#[test]
fn parameters_of_other_configurations_are_ignored() {
    // docs/design/interface.md: parameters the configuration does not use are accepted and ignored.
    let mut v = ConeVariables::default();
    v.w_vector[1] = -5.0;
    v.mu_kinetic_T_vector[0] = -1.0;
    v.k_hard_stop = -1.0;
    v.thermal_mass = 0.0;
    v.n_w = 0;
    Cone::initialize(&v, &Experiment::default(), &mut StepReport::default())
        .expect("Fixed friction with a physical signal uses none of these");
}
