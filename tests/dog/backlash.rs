//! Dynamic with backlash through the model (docs/design/dog.md section 4): engagement waits for
//! tooth alignment, the impact and rebound follow the contact law's closed forms, a loaded clutch
//! settles at the static deflection, and the results do not depend on the step size.

use super::*;

use clutch_fmu::variables::units::RAD_PER_DEG;

/// J = 0.01 each, the hub 10 rad/s faster, no torques, the linkage fully engaged (x_S =
/// 13 mm) from the start, and the teeth on their tips at 20 deg (pitch 60 deg, play +-5 deg).
fn blocked() -> DogVariables {
    DogVariables {
        torque_transmission_model: item::BACKLASH,
        w_R_start: 100.0,
        w_H_start: 110.0,
        delta_phi_start: 20.0 * RAD_PER_DEG,
        ..DogVariables::default()
    }
}

/// The free motion until the gap at 60 deg aligns: its edge at 55 deg is 35 deg ahead.
const T_ALIGN: f64 = 35.0 * RAD_PER_DEG / 10.0;
/// Then 10 deg of free play to the positive flank.
const T_IMPACT: f64 = T_ALIGN + 10.0 * RAD_PER_DEG / 10.0;
/// docs/design/numerics.md D1: contact duration and rebound ratio for these inertias, k and C.
const CONTACT: f64 = 7.198_710_668e-5;
const REBOUND: f64 = 0.588_190_793;

#[test]
fn engagement_waits_for_alignment_then_the_teeth_impact_and_rebound() {
    for h in [1e-4, 1e-3, 7e-3, 0.05] {
        let r = run(blocked(), h, 0.1);
        assert_eq!(r.samples[0].1.mode, 1, "blocked at the start");
        let aligned = r.events_into(&["teeth in free play"]);
        assert!(!aligned.is_empty(), "h {h}: {:?}", r.all_events);
        // The alignment is located on the exact free motion.
        assert!(
            (aligned[0].t - T_ALIGN).abs() < 1e-12,
            "h {h}: {}",
            aligned[0].t
        );
        for (t, s) in &r.samples {
            if *t < T_ALIGN {
                assert!(s.mode == 1 && s.tau == 0.0 && !s.engaged, "h {h}, t {t}");
            }
        }
        // After the rebound: free play at -REBOUND * 10 rad/s until the other flank, which is
        // 10 deg away (reached after 0.1 s).
        let t_out = T_IMPACT + CONTACT;
        let end = r.last();
        assert!((end.w + 10.0 * REBOUND).abs() < 1e-8, "h {h}: w {}", end.w);
        let dphi = 65.0 * RAD_PER_DEG - 10.0 * REBOUND * (0.1 - t_out);
        assert!((end.dphi - dphi).abs() < 1e-9, "h {h}: dphi {}", end.dphi);
        assert_eq!(end.mode, 2);
        // Momentum: the centre of mass keeps its speed (no external torque).
        assert!((end.w_R + end.w_H - 210.0).abs() < 1e-9);
        // The impact's loss is the relative kinetic energy lost: J_eff (10^2 - w_out^2) / 2.
        let loss = 0.5 * 0.005 * (100.0 - (10.0 * REBOUND).powi(2));
        assert!(
            (end.E_loss - loss).abs() < 1e-9,
            "h {h}: E_loss {}",
            end.E_loss
        );
    }
}

#[test]
fn d3_a_loaded_clutch_settles_at_the_static_deflection() {
    // tau_R = 100, tau_H = -100 from an engaged start in the middle of the gap: the hub is
    // pressed onto the negative flank and settles 1e-5 rad beyond it, carrying 100 N.m.
    let v = DogVariables {
        torque_transmission_model: item::BACKLASH,
        initial_state: item::LOCKED,
        w_R_start: 50.0,
        w_H_start: 50.0,
        tau_R: 100.0,
        tau_H: -100.0,
        ..DogVariables::default()
    };
    let end = run(v, 1e-3, 0.2).last().clone();
    assert_eq!(end.mode, 3);
    assert!(end.locked && end.engaged);
    assert!(
        (end.dphi + 5.0 * RAD_PER_DEG + 1e-5).abs() < 1e-12,
        "{}",
        end.dphi
    );
    assert!((end.tau - 100.0).abs() < 1e-6, "{}", end.tau);
}

#[test]
fn withdrawing_the_linkage_disengages() {
    let r = run_with(blocked(), &uniform(1e-3, 0.2), |t, v| {
        v.x_S = if t < 0.15 - 1e-12 { 0.013 } else { 0.0055 };
    });
    let out = r.events_into(&["Disengaged"]);
    assert!(
        out.len() == 1 && (out[0].t - 0.15).abs() < 1e-12,
        "{:?}",
        r.all_events
    );
    let end = r.last();
    assert!(end.mode == 0 && end.tau == 0.0 && !end.engaged);
}

#[test]
fn results_do_not_depend_on_the_step_size() {
    // Torques varying between steps: every step size sees the same inputs at the common
    // communication points (every 0.01 s) and the exact solution gives the same states.
    let inputs = |t: f64, v: &mut DogVariables| {
        let k = (t / 0.01 + 1e-9).floor();
        v.tau_R = 30.0 * (k * 0.7).sin();
        v.tau_H = -20.0;
    };
    let reference = run_with(blocked(), &uniform(0.01, 0.3), inputs);
    for h in [1e-3, 2.5e-3, 5e-3] {
        let r = run_with(blocked(), &uniform(h, 0.3), inputs);
        for (t, s) in &reference.samples {
            let other = r.at(*t);
            // Round-off only: the pieces are cut at different points.
            assert!((s.w - other.w).abs() < 1e-9, "h {h}, t {t}");
            assert!((s.dphi - other.dphi).abs() < 1e-11, "h {h}, t {t}");
            assert_eq!(s.mode, other.mode, "h {h}, t {t}");
        }
    }
}

#[test]
fn momentum_and_energy_balance() {
    let v = blocked();
    let r = run_with(v.clone(), &uniform(1e-3, 0.5), |t, v| {
        v.tau_R = 40.0 * (9.0 * t).sin();
        v.tau_H = -15.0;
    });
    assert!(
        r.samples.iter().any(|(_, s)| s.mode == 3),
        "contact happens"
    );
    check_balances(&v, &r);
}

#[test]
fn light_damping_keeps_the_teeth_in_their_gap_at_every_step_size() {
    // C_backlash = 5: many nearly elastic bounces per step at large H. Every regime change is
    // located, so the teeth never pass through each other and the step size does not matter.
    let v = DogVariables {
        torque_transmission_model: item::BACKLASH,
        initial_state: item::LOCKED,
        w_R_start: 50.0,
        w_H_start: 50.0,
        tau_H: 20.0,
        C_backlash: 5.0,
        ..DogVariables::default()
    };
    let b = 5.0 * RAD_PER_DEG;
    let reference = run(v.clone(), 1e-3, 0.3);
    for h in [0.01, 0.1] {
        let r = run(v.clone(), h, 0.3);
        for (t, s) in &r.samples {
            assert!(s.dphi.abs() < b + 1e-3, "h {h}, t {t}: dphi {}", s.dphi);
            let same = reference.at(*t);
            assert!((s.dphi - same.dphi).abs() < 1e-9, "h {h}, t {t}");
            assert!((s.w - same.w).abs() < 1e-6, "h {h}, t {t}");
        }
    }
}

#[test]
fn disengaging_under_load_dissipates_the_energy_the_teeth_held() {
    // D3's loaded contact, then the linkage withdrawn at 0.2 s: the balance closes after it.
    let v = DogVariables {
        torque_transmission_model: item::BACKLASH,
        initial_state: item::LOCKED,
        w_R_start: 50.0,
        w_H_start: 50.0,
        tau_R: 100.0,
        tau_H: -100.0,
        ..DogVariables::default()
    };
    let r = run_with(v.clone(), &uniform(1e-3, 0.3), |t, v| {
        v.x_S = if t < 0.2 - 1e-12 { 0.013 } else { 0.0 };
    });
    assert_eq!(r.last().mode, 0);
    check_balances(&v, &r);
}

#[test]
fn contact_changes_are_logged_with_their_times() {
    // One long step holds the alignment, the impact and the rebound: each is an event at its
    // located time.
    let r = run(blocked(), 0.1, 0.1);
    let hit = r.events_into(&["teeth in contact (damping limited)"]);
    assert!((hit[0].t - T_IMPACT).abs() < 1e-12, "{:?}", r.all_events);
    let free = r.events_into(&["teeth in free play"]);
    // The alignment, then the end of the contact.
    assert!(
        (free[0].t - T_ALIGN).abs() < 1e-12 && (free[1].t - (T_IMPACT + CONTACT)).abs() < 1e-12
    );
}

#[test]
fn an_overdamped_contact_settles_and_steps_on() {
    // C_backlash = 1000 and 5000 N.m.s/rad are above critical damping (2 sqrt(k J_eff) =
    // 447): the contact creeps to its deflection; every step must end.
    for c in [447.213_595_499_958, 1000.0, 5000.0] {
        let v = DogVariables {
            torque_transmission_model: item::BACKLASH,
            initial_state: item::LOCKED,
            w_R_start: 100.0,
            w_H_start: 100.0,
            tau_R: 50.0,
            C_backlash: c,
            ..DogVariables::default()
        };
        let end = run(v, 1e-3, 0.05).last().clone();
        // tau_R alone: a = -50 / 0.01 = -5000 rad/s^2 presses the negative flank; settled,
        // the hub carries J_H tau_R / J = 25 N.m.
        assert!((end.tau - 25.0).abs() < 1e-6, "C {c}: tau {}", end.tau);
    }
}

#[test]
fn after_the_bounce_guard_the_teeth_still_do_not_pass_through() {
    // A tiny play (2e-4 rad) and almost no damping: thousands of impacts in a 1 s step, so the
    // guard acts; the teeth must still stay within their gap and no energy be created.
    let v = DogVariables {
        torque_transmission_model: item::BACKLASH,
        initial_state: item::LOCKED,
        delta_phi_backlash: 2e-4,
        C_backlash: 1e-3,
        w_R_start: 0.0,
        w_H_start: 10.0,
        ..DogVariables::default()
    };
    let mut dog = Dog::initialize(&v, &Experiment::default(), &mut StepReport::default()).unwrap();
    let mut report = StepReport::default();
    let mut out = v.clone();
    for k in 1..=2 {
        dog.do_step(&v, f64::from(k), &mut report).unwrap();
        dog.write_outputs(&mut out);
        assert!(out.dphi.abs() < 1e-4 + 1e-3, "t {k}: dphi {}", out.dphi);
        assert!(out.E_loss > -1e-9, "t {k}: E_loss {}", out.E_loss);
    }
}
