//! Parameter rules of docs/design/dog.md section 1 and of the implemented models, each in its own
//! test, with the exact message.

use super::*;

macro_rules! rule {
    ($name:ident, |$v:ident| $change:expr, $message:expr) => {
        #[test]
        fn $name() {
            let mut $v = DogVariables::default();
            $change;
            assert_eq!(rejection(&$v), $message);
        }
    };
}

rule!(
    j_r_positive,
    |v| v.J_R = 0.0,
    "J_R (0) must be greater than 0"
);
rule!(
    w_threshold_positive,
    |v| v.w_threshold = -1.0,
    "w_threshold (-1) must be greater than 0"
);
rule!(
    transmission_model_item,
    |v| v.torque_transmission_model = 5,
    "torque_transmission_model (5) must be one of the TorqueTransmissionModel values 1 to 4"
);
rule!(
    tooth_height_above_overlap_threshold,
    |v| (v.two_mode_shift_linkage_model, v.overlap_length_threshold) =
        (item::PHYSICAL_SIGNAL_TWO_MODE, 0.02),
    "tooth_height (0.01) must be greater than overlap_length_threshold (0.02)"
);
rule!(
    clearance_positive,
    |v| (v.torque_transmission_model, v.ring_hub_backlash) = (item::FRICTION_APPROXIMATION, 0.0),
    "ring_hub_backlash (0) must be greater than 0"
);
rule!(
    max_torque_positive,
    |v| (v.torque_transmission_model, v.T_max_const) = (item::FRICTION_APPROXIMATION, 0.0),
    "T_max_const (0) must be greater than 0"
);
rule!(
    max_torque_table_positive,
    |v| (
        v.torque_transmission_model,
        v.has_thermal_port,
        v.T_max_vector[1]
    ) = (item::FRICTION_APPROXIMATION, true, -5.0),
    "T_max_vector[2] (-5) must be greater than 0"
);
rule!(
    teeth_mean_radius_positive,
    |v| (v.torque_transmission_model, v.teeth_mean_radius) = (item::FRICTION_APPROXIMATION, 0.0),
    "teeth_mean_radius (0) must be greater than 0"
);
rule!(
    locked_start_needs_equal_speeds,
    |v| (v.torque_transmission_model, v.initial_state) =
        (item::FRICTION_APPROXIMATION, item::LOCKED),
    "initial_state = Locked requires w_R_start (104.71975511965977) to equal w_H_start (104.40559585430078)"
);
rule!(
    linkage_viscosity_positive,
    |v| (
        v.torque_transmission_model,
        v.shift_linkage_model,
        v.translational_viscous_coefficient
    ) = (item::FRICTION_APPROXIMATION, item::CONSERVING_PORT, 0.0),
    "translational_viscous_coefficient (0) must be greater than 0"
);
rule!(
    engagement_block_stiffness_positive,
    |v| (v.torque_transmission_model, v.k_engagement) = (item::MODAL, 0.0),
    "k_engagement (0) must be greater than 0"
);
rule!(
    static_contact_speed_positive,
    |v| (v.torque_transmission_model, v.v_static_contact_threshold) = (item::MODAL, 0.0),
    "v_static_contact_threshold (0) must be greater than 0"
);
rule!(
    tooth_friction_non_negative,
    |v| (
        v.torque_transmission_model,
        v.shift_linkage_model,
        v.tooth_to_tooth_kinetic_friction_coefficient
    ) = (item::BACKLASH, item::CONSERVING_PORT, -0.1),
    "tooth_to_tooth_kinetic_friction_coefficient (-0.1) must be greater than or equal to 0"
);
rule!(
    tooth_friction_speed_positive,
    |v| (
        v.torque_transmission_model,
        v.shift_linkage_model,
        v.v_threshold
    ) = (item::BACKLASH, item::CONSERVING_PORT, 0.0),
    "v_threshold (0) must be greater than 0"
);
rule!(
    backlash_linkage_stiffness_positive,
    |v| (
        v.torque_transmission_model,
        v.shift_linkage_model,
        v.k_hard_stop
    ) = (item::BACKLASH, item::CONSERVING_PORT, 0.0),
    "k_hard_stop (0) must be greater than 0"
);
rule!(
    backlash_linkage_start_behind_the_back_stop,
    |v| (
        v.torque_transmission_model,
        v.shift_linkage_model,
        v.delta_p_start
    ) = (item::BACKLASH, item::CONSERVING_PORT, -1e-3),
    "delta_p_start (-0.001) must not lie behind the back hard stop at 0 when enable_hard_stop \
     is true"
);
rule!(
    teeth_count_whole,
    |v| (v.torque_transmission_model, v.teeth_count) = (item::BACKLASH, 6.5),
    "teeth_count (6.5) must be a whole number"
);
rule!(
    backlash_below_pitch,
    |v| (v.torque_transmission_model, v.teeth_count) = (item::BACKLASH, 40.0),
    "delta_phi_backlash (0.17453292519943295) must be less than the tooth pitch 2 pi / \
     teeth_count (0.15707963267948966)"
);
rule!(
    backlash_stiffness_positive,
    |v| (v.torque_transmission_model, v.k_backlash) = (item::BACKLASH, 0.0),
    "k_backlash (0) must be greater than 0"
);
rule!(
    start_angle_within_half_a_pitch,
    |v| (v.torque_transmission_model, v.delta_phi_start) = (item::BACKLASH, 0.6),
    "delta_phi_start (0.6) must lie within half a tooth pitch, [-pi / teeth_count, pi / \
     teeth_count] = [-0.5235987755982988, 0.5235987755982988]"
);
rule!(
    engaged_start_within_the_play,
    |v| (
        v.torque_transmission_model,
        v.initial_state,
        v.delta_phi_start
    ) = (item::BACKLASH, item::LOCKED, 0.1),
    "initial_state = Locked requires -delta_phi_backlash / 2 <= delta_phi_start <= \
     delta_phi_backlash / 2 (delta_phi_start = 0.1, delta_phi_backlash / 2 = \
     0.08726646259971647)"
);
rule!(
    backlash_positive,
    |v| (v.torque_transmission_model, v.delta_phi_backlash) = (item::BACKLASH, 0.0),
    "delta_phi_backlash (0) must be greater than 0"
);
rule!(
    backlash_damping_positive,
    |v| (v.torque_transmission_model, v.C_backlash) = (item::BACKLASH, 0.0),
    "C_backlash (0) must be greater than 0"
);
