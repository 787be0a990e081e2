//! Friction clutch approximation (docs/design/dog.md section 3): a friction clutch with `tau_S = tau_K =
//! f T_max`, the lever law `f` from the tooth overlap, and the thermal port.

use super::*;

/// J = 1 each, ring at 100 rad/s, hub at rest; x_S = 9.5 mm gives an overlap of 6.5 mm,
/// f = (6.5 - 3) / (10 - 3) = 0.5, so tau_S = tau_K = 500 N.m.
fn slipping() -> DogVariables {
    DogVariables {
        torque_transmission_model: item::FRICTION_APPROXIMATION,
        J_R: 1.0,
        J_H: 1.0,
        w_R_start: 100.0,
        w_H_start: 0.0,
        x_S: 0.0095,
        ..DogVariables::default()
    }
}

#[test]
fn slip_under_half_overlap_locks_at_the_closed_form_time() {
    // Slipping-: the hub gains and the ring loses 500 rad/s^2: w' = 1000, lock at 0.1 s.
    for h in [1e-3, 7e-3, 0.03] {
        let r = run(slipping(), h, 0.3);
        let lock = r.events_into(&["Locked"]);
        assert_eq!(lock.len(), 1, "h {h}: {:?}", r.all_events);
        assert!((lock[0].t - 0.1).abs() < 1e-12, "h {h}: {}", lock[0].t);
        for (t, s) in &r.samples {
            let limit = s.F_linkage * s.teeth_mean_radius;
            assert!((limit - 500.0).abs() < 1e-9, "t {t}: f T_max {limit}");
            assert!(s.tau.abs() <= limit * (1.0 + 1e-12), "t {t}: tau {}", s.tau);
            assert!(s.engaged);
        }
        let end = r.last();
        assert!(end.locked && (end.w_R - 50.0).abs() < 1e-9 && end.w_H == end.w_R);
        // All of the relative kinetic energy: J_R J_H / J w^2 / 2 = 0.25 * 100^2.
        assert!((end.E_loss - 2500.0).abs() < 1e-6, "E_loss {}", end.E_loss);
    }
}

#[test]
fn no_overlap_transmits_nothing() {
    let mut v = slipping();
    v.x_S = 0.006; // overlap 3 mm = z: f = 0
    let end = run(v, 1e-3, 0.05).last().clone();
    assert!(!end.engaged && end.tau == 0.0 && end.w_R == 100.0);
}

/// Locked at 0 rad/s with tau_R = 500 N.m (tau_req = 250 N.m), fully engaged, heated through
/// port T at 1000 W into 10 J/K (100 K/s, no friction loss while locked); T_max falls linearly
/// from 600 N.m at 300 K to 200 N.m at 400 K, so it reaches 250 N.m at 387.5 K, t = 0.875 s.
fn heated() -> DogVariables {
    let mut v = slipping();
    v.x_S = 0.013;
    v.has_thermal_port = true;
    v.n_T = 2;
    v.temperature_vector[..2].copy_from_slice(&[300.0, 400.0]);
    v.T_max_vector[..2].copy_from_slice(&[600.0, 200.0]);
    v.thermal_mass = 10.0;
    v.Q_T = 1000.0;
    v.initial_state = item::LOCKED;
    (v.w_R_start, v.w_H_start, v.tau_R) = (0.0, 0.0, 500.0);
    v
}

#[test]
fn heating_unlocks_at_the_located_instant() {
    // T and T_max are linear in t while locked: the crossing is exact to the event tolerance,
    // whether or not a communication point falls on it (0.125 does, 0.1 and 7e-3 do not).
    for h in [0.125, 0.1, 7e-3, 1e-3] {
        let r = run(heated(), h, 1.0);
        let unlock = r.events_into(&["Slipping-"]);
        assert_eq!(unlock.len(), 1, "h {h}: {:?}", r.all_events);
        assert!(
            (unlock[0].t - 0.875).abs() < 1e-12,
            "h {h}: {}",
            unlock[0].t
        );
        for (t, s) in &r.samples {
            let limit = s.F_linkage * s.teeth_mean_radius;
            assert!(s.tau.abs() <= limit * (1.0 + 1e-12), "h {h}, t {t}");
        }
    }
}

#[test]
fn temperature_rise_is_the_dissipated_energy_and_heat_flow_over_the_thermal_mass() {
    let v = heated();
    let r = run_with(v.clone(), &uniform(1e-3, 1.5), |t, v| {
        v.Q_T = 1000.0 + 500.0 * (7.0 * t).sin();
    });
    assert!(
        r.events_into(&["Slipping-"]).len() == 1,
        "it slips after heating"
    );
    let mut heat_in = 0.0;
    for pair in r.samples.windows(2) {
        let ((t0, _), (t1, b)) = (&pair[0], &pair[1]);
        heat_in += b.Q_T * (t1 - t0);
        let expected = (b.E_loss + heat_in) / v.thermal_mass;
        // The integrator's rtol 1e-6 on a rise of about 100 K.
        assert!(
            (b.T - v.temperature_start - expected).abs() < 1e-6 * expected.max(1.0),
            "t {t1}"
        );
    }
}

#[test]
fn momentum_and_energy_balance() {
    let v = slipping();
    let r = run_with(v.clone(), &uniform(1e-3, 1.0), |t, v| {
        v.tau_R = 1500.0 * (10.0 * t).sin();
        v.x_S = 0.0095 + 0.003 * (5.0 * t).cos();
    });
    let (locks, unlocks) = (
        r.events_into(&["Locked"]).len(),
        r.events_into(&["Slipping+", "Slipping-"]).len(),
    );
    assert!(locks >= 2 && unlocks >= 1, "{:?}", r.all_events);
    check_balances(&v, &r);
}

#[test]
fn conserving_port_linkage_moves_at_force_over_viscosity_and_sets_the_limit() {
    // F_S = 100 N on b = 100 N.s/m: 1 m/s. The overlap reaches z at x_e = 6 mm (6 ms) and
    // full engagement at the end stop, 13 mm (13 ms); in between f = (x_e - 6 mm) / 7 mm.
    let mut v = slipping();
    v.shift_linkage_model = item::CONSERVING_PORT;
    v.F_S = 100.0;
    for h in [1e-4, 1e-3, 7e-3] {
        let r = run(v.clone(), h, 0.3);
        for (t, s) in &r.samples {
            if *t <= 0.013 {
                // The exact linkage trajectory: round-off only.
                assert!((s.X - t).abs() < 1e-12, "h {h}, t {t}: X {}", s.X);
            }
            let f = ((s.X - 0.006) / 0.007).clamp(0.0, 1.0);
            assert!(
                s.tau.abs() <= 1000.0 * f * (1.0 + 1e-9) + 1e-9,
                "h {h}, t {t}"
            );
        }
        let lever =
            r.events_into(&["tooth overlap between overlap_length_threshold and tooth_height"]);
        assert!((lever[0].t - 0.006).abs() < 1e-12, "h {h}: {:?}", lever);
        let end_stop = r.events_into(&["linkage at the end stop (fully engaged)"]);
        assert!(
            (end_stop[0].t - 0.013).abs() < 1e-12,
            "h {h}: {:?}",
            end_stop
        );
        assert!(r.last().locked);
    }
}

#[test]
fn the_speed_window_for_engagement_is_seen_at_every_step_size() {
    // Conserving port with delta_w_threshold = 1 rad/s: the linkage waits at the blocking stop
    // while the relative speed falls from 20 rad/s at 800 rad/s^2; it passes through the
    // window |w| <= 1 within 2.5 ms. Seen inside a step, the teeth engage whatever H.
    let mut v = slipping();
    v.shift_linkage_model = item::CONSERVING_PORT;
    (v.J_R, v.J_H) = (0.01, 0.01);
    (v.w_R_start, v.w_H_start) = (20.0, 0.0);
    (v.tau_R, v.tau_H) = (-4.0, 4.0); // w = -20 rad/s, w' = 4/0.01 + 4/0.01 = 800 rad/s^2
    v.delta_w_threshold = 1.0;
    v.delta_p_start = 0.003;
    v.F_S = 200.0;
    let ends: Vec<DogVariables> = [1e-4, 1e-2, 0.05]
        .into_iter()
        .map(|h| run(v.clone(), h, 0.2).last().clone())
        .collect();
    for end in &ends {
        assert!(end.engaged && end.X > 0.013, "X {}", end.X);
    }
}
