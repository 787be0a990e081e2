//! TwoMode (docs/design/dog.md section 2): a command waits for the speeds to match, engages at the
//! located instant with a momentum-conserving merge, and disengages when withdrawn.

use super::*;
use clutch_fmu::variables::units::RAD_S_PER_RPM;

const W_THRESHOLD: f64 = 5.0 * RAD_S_PER_RPM;

/// Ring at 100 rad/s, hub at 90 rad/s driven up by 2 N.m (w' = 200 rad/s^2), J = 0.01 each;
/// the command comes at 20 ms, when |w| = 6 rad/s is still above the threshold.
fn shift() -> DogVariables {
    DogVariables {
        w_R_start: 100.0,
        w_H_start: 90.0,
        tau_H: 2.0,
        S: 0.0,
        ..DogVariables::default()
    }
}

fn command_at(t0: f64) -> impl FnMut(f64, &mut DogVariables) {
    move |t, v| v.S = if t >= t0 - 1e-12 { 1.0 } else { 0.0 }
}

#[test]
fn a_command_waits_for_the_speeds_and_engages_at_the_located_instant() {
    // |w| = 10 - 200 t reaches w_threshold at t_e = (10 - w_threshold) / 200.
    let t_e = (10.0 - W_THRESHOLD) / 200.0;
    for h in [1e-4, 1e-3, 7e-3, 0.03] {
        let r = run_with(shift(), &uniform(h, 0.1), command_at(0.02));
        let engage = r.events_into(&["Engaged"]);
        assert_eq!(engage.len(), 1, "h {h}: {:?}", r.all_events);
        // The crossing of a linear |w| is located to the event tolerance.
        assert!(
            (engage[0].t - t_e).abs() < 1e-12,
            "h {h}: engaged at {}",
            engage[0].t
        );
        // The merge conserves momentum: w = (w_R + w_H) / 2 with equal inertias, and the
        // impact loss J_R J_H / (J_R + J_H) w_th^2 / 2 is all of E_loss.
        let w_merged = (100.0 + 90.0 + 200.0 * t_e) / 2.0;
        let loss = 0.5 * 0.005 * W_THRESHOLD * W_THRESHOLD;
        let end = r.last();
        // Engaged: both at (tau_R + tau_H) / (J_R + J_H) = 100 rad/s^2. Exact polynomials.
        let w_end = w_merged + 100.0 * (0.1 - t_e);
        assert!(
            (end.w_R - w_end).abs() < 1e-9 && end.w_H == end.w_R,
            "h {h}"
        );
        assert!(
            (end.E_loss - loss).abs() < 1e-15,
            "h {h}: E_loss {}",
            end.E_loss
        );
        assert!(end.engaged && end.locked && end.mode == 1);
        // tau = J_H tau_R - J_R tau_H over J: -1 N.m on the hub (it must hold it back).
        assert!((end.tau - -1.0).abs() < 1e-12);
        assert!(
            (end.X - 0.013).abs() < 1e-15,
            "logic control shows full engagement"
        );
        // Before the engagement nothing is transmitted.
        for (t, s) in r.samples.iter().filter(|(t, _)| *t < t_e) {
            assert!(!s.engaged && s.tau == 0.0 && s.X == 0.0, "t {t}");
        }
    }
}

#[test]
fn irregular_steps_give_the_same_engagement() {
    let t_e = (10.0 - W_THRESHOLD) / 200.0;
    let r = run_with(shift(), &support::irregular(0.1), command_at(0.02));
    let engage = r.events_into(&["Engaged"]);
    assert!(
        engage.len() == 1 && (engage[0].t - t_e).abs() < 1e-12,
        "{:?}",
        engage
    );
}

#[test]
fn withdrawing_the_command_disengages() {
    let r = run_with(shift(), &uniform(1e-3, 0.1), |t, v| {
        v.S = if (0.0..0.08 - 1e-12).contains(&t) {
            1.0
        } else {
            0.0
        };
    });
    let out = r.events_into(&["Disengaged"]);
    assert_eq!(out.len(), 1);
    assert!((out[0].t - 0.08).abs() < 1e-12);
    // Free afterwards: the ring keeps its speed, the hub accelerates at 200 rad/s^2.
    let (at, end) = (r.at(0.08), r.last());
    assert!((end.w_R - at.w_R).abs() < 1e-12);
    assert!((end.w_H - (at.w_H + 200.0 * 0.02)).abs() < 1e-9);
    assert!(!end.engaged && end.tau == 0.0);
}

#[test]
fn physical_signal_commands_by_tooth_overlap() {
    // x_S gives the overlap x_S - g; the command needs overlap_length_threshold (3 mm).
    let mut v = shift();
    v.two_mode_shift_linkage_model = item::PHYSICAL_SIGNAL_TWO_MODE;
    v.w_H_start = 100.0;
    for (x_s, engaged) in [(0.0059, false), (0.006, true), (0.013, true)] {
        v.x_S = x_s;
        let end = run(v.clone(), 1e-3, 0.01).last().clone();
        assert_eq!(end.engaged, engaged, "x_S {x_s}");
        assert_eq!(end.X, x_s, "X shows the prescribed position");
    }
}

#[test]
fn default_run_engages_at_once_with_the_merge_loss() {
    // 1000 and 997 rpm: within 5 rpm, the command S = 1 engages at t = 0.
    let r = run(DogVariables::default(), 1e-3, 0.1);
    let first = &r.samples[0].1;
    assert!(first.engaged);
    let w = 3.0 * RAD_S_PER_RPM;
    assert!(
        (first.E_loss - 0.5 * 0.005 * w * w).abs() < 1e-15,
        "{}",
        first.E_loss
    );
    let speed = 998.5 * RAD_S_PER_RPM;
    assert!((r.last().w_R - speed).abs() < 1e-9);
}

#[test]
fn momentum_and_energy_balance() {
    let v = shift();
    let r = run_with(v.clone(), &uniform(1e-3, 0.3), |t, v| {
        v.S = if (0.02..0.2).contains(&t) { 1.0 } else { 0.0 };
        v.tau_R = 1.0 + (20.0 * t).sin();
    });
    assert!(r.events_into(&["Engaged"]).len() == 1 && r.events_into(&["Disengaged"]).len() == 1);
    check_balances(&v, &r);
}
