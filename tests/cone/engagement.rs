//! The foundation: F1, F2, F4, F5, F6 of docs/design/numerics.md with Fixed friction and a
//! physical-signal normal force.

use super::*;

// Tolerances: in these cases every mode has a constant acceleration, which the FMU follows in
// closed form (docs/design/numerics.md, "Exact pieces"; Dormand-Prince would integrate it
// exactly too), and event times are located on it to ~1e-13 s; values
// are therefore exact up to round-off (~1e-13 relative over ~1e4 steps). The spec's tolerances
// (1e-9 on the lock time, 1e-12 on F2) are used as given.

#[test]
fn f1_engagement_locks_at_the_analytic_time() {
    // Slipping-: w_B' = (5 - 20) / 0.05 = -300, w_F' = (-2 + 20) / 0.2 = 90, w' = 390.
    let t_lock = 100.0 / 390.0;
    for steps in STEP_SIZES
        .map(|h| uniform(h, 1.0))
        .into_iter()
        .chain([irregular()])
    {
        let r = run_with(f1(), &steps, |_, _| {});
        assert_eq!(r.events.len(), 1, "one event: the lock");
        let lock = r.events[0];
        assert_eq!(lock.transition.to, "Locked");
        assert!(
            (lock.t - 0.256_410_256_410).abs() < 1e-9,
            "lock at {}",
            lock.t
        );
        assert!((lock.t - t_lock).abs() < 1e-12);
        let end = r.last();
        assert!(end.locked && end.mode == 0);
        // After lock both accelerate at (5 - 2) / 0.25 = 12 rad/s^2 with tau = 4.4 N.m.
        assert!((end.tau - 4.4).abs() < 1e-12, "tau {}", end.tau);
        assert!((end.w_B - 32.0).abs() < 1e-9, "w_B(1) {}", end.w_B);
        assert_eq!(end.w_B, end.w_F);
        // E_loss = tau_K * integral |w| dt = 20 * 100 * t_lock / 2 (the merge loss is zero
        // when the speeds meet exactly).
        assert!(
            (end.E_loss - 256.410_256_410).abs() < 1e-8,
            "E_loss {}",
            end.E_loss
        );
    }
}

#[test]
fn lock_time_does_not_depend_on_a_communication_point_just_before_it() {
    // A communication point 2.3e-6 s before the lock, where |w| = 9e-4 < w_tol: the slip is
    // heading for zero, so the lock waits for the located crossing.
    let r = run_with(f1(), &[0.256408, 1.0 - 0.256408], |_, _| {});
    assert_eq!(r.events.len(), 1);
    assert!(
        (r.events[0].t - 100.0 / 390.0).abs() < 1e-12,
        "{}",
        r.events[0].t
    );
}

#[test]
fn tiny_velocity_tolerance_still_locks_at_the_crossing() {
    // At t0 = 1000 s the located crossing leaves a slip of a few 1e-11 rad/s, far above
    // w_tol; the clutch must lock there all the same and friction must never drive the slip.
    for (w_tol, c_visc) in [(1e-9, 0.0), (1e-14, 0.1)] {
        let mut v = ConeVariables::default();
        (v.w_tol, v.c_visc, v.tau_B) = (w_tol, c_visc, 2.0);
        let r = run_from(1000.0, v, &uniform(1e-3, 1.0), |_, _| {});
        assert_eq!(r.events.len(), 1, "w_tol {w_tol}: {:?}", r.events);
        assert_eq!(r.events[0].transition.to, "Locked");
        let end = r.last();
        assert!(end.locked && end.E_loss > 0.0, "w_tol {w_tol}");
    }
}

#[test]
fn f1_speed_at_lock() {
    let r = run(f1(), 1e-3, 0.3);
    let lock = r.events[0].t;
    // The sample just after the lock lies on w = 23.0769... + 12 (t - t_lock).
    let (t, v) = r.samples.iter().find(|(t, _)| *t > lock).unwrap();
    let w_lock = v.w_B - 12.0 * (t - lock);
    assert!((w_lock - 23.076_923_076_923).abs() < 1e-9, "{w_lock}");
}

#[test]
fn f2_locked_start_stays_locked() {
    let mut v = f1();
    v.initial_state = 2;
    v.w_B_start = 0.0;
    for h in STEP_SIZES {
        let r = run(v.clone(), h, 0.9);
        assert!(r.events.is_empty(), "no event");
        for (t, s) in &r.samples {
            assert!(s.locked);
            assert!(
                (s.w_B - 12.0 * t).abs() <= 1e-12 * (1.0 + 12.0 * t),
                "t {t}: {}",
                s.w_B
            );
            assert_eq!(s.w_B, s.w_F);
        }
    }
}

#[test]
fn f4_unlocks_at_the_first_communication_point_past_the_ramp_crossing() {
    // Locked, tau_B = 100 t sampled at communication points, tau_S = mu_s N = 30 N.m.
    // tau_req = 0.8 tau_B crosses 30 at t* = 0.375 s.
    let mut v = f1();
    v.initial_state = 2;
    v.w_B_start = 0.0;
    v.tau_F = 0.0;
    v.N = 120.0;
    for h in [0.1, 0.07, 0.03, 1e-3] {
        let r = run_with(v.clone(), &uniform(h, 0.6), |t, v| v.tau_B = 100.0 * t);
        let unlock = r.events.first().expect("unlocks");
        assert_eq!(unlock.transition.from, "Locked");
        assert_eq!(unlock.transition.to, "Slipping-", "F lags");
        // The first communication point t_k with 0.8 * 100 t_k > 30 (the times as the run
        // accumulated them, so that a tie at 0.375 is decided as the model saw it).
        let expected = r
            .samples
            .iter()
            .map(|(t, _)| *t)
            .find(|t| 80.0 * t > 30.0)
            .unwrap();
        assert!(expected > 0.375 && expected <= 0.375 + h + 1e-12);
        assert!(
            (unlock.t - expected).abs() < 1e-9,
            "h {h}: {} vs {expected}",
            unlock.t
        );
    }
}

#[test]
fn f5_reversal_without_dwell() {
    let v = f5();
    for h in [1e-4, 1e-3, 0.004, 0.02] {
        let r = run(v.clone(), h, 0.02);
        assert_eq!(r.events.len(), 1, "one event, no lock");
        let e = r.events[0];
        assert_eq!(
            (e.transition.from, e.transition.to),
            ("Slipping-", "Slipping+")
        );
        assert!((e.t - 8.888_888_889e-3).abs() < 1e-11, "{}", e.t);
        let end = r.at(0.02);
        assert!((end.w_B + 9.777_777_778).abs() < 1e-9, "w_B {}", end.w_B);
        assert!((end.w_F + 0.055_555_556).abs() < 1e-9, "w_F {}", end.w_F);
        assert_eq!(end.mode, 1);
    }
    // At the reversal both speeds are 0.2222... rad/s: w_B = 10 - 1100 t, w_F = 25 t there.
    let r = run(v, 8.888_888_888_888_9e-3, 8.888_888_888_888_9e-3);
    let s = r.last();
    assert!((s.w_B - 0.222_222_222_222).abs() < 1e-9 && (s.w_F - 0.222_222_222_222).abs() < 1e-9);
}

#[test]
fn f6_momentum_and_energy_balance() {
    check_invariants(f1(), &uniform(1e-3, 1.0), |_, _| {});
    check_invariants(f1(), &irregular(), |_, _| {});
    check_invariants(f5(), &uniform(1e-3, 0.05), |_, _| {});
    // Viscous drag and time-varying torques: slip, lock, unlock, relock.
    let mut v = f1();
    v.c_visc = 0.05;
    check_invariants(v, &uniform(1e-3, 2.0), |t, v| {
        v.tau_B = 5.0 + 30.0 * (4.0 * t).sin();
        v.tau_F = -2.0 - 10.0 * (3.0 * t).cos();
    });
}

#[test]
fn step_size_independence() {
    let mut v = f1();
    v.c_visc = 0.02; // a non-polynomial solution, so the integrator's error shows
    let reference = run(v.clone(), 1e-4, 1.0);
    for steps in [
        uniform(1e-3, 1.0),
        uniform(1e-2, 1.0),
        uniform(0.03, 1.0),
        irregular(),
    ] {
        let r = run_with(v.clone(), &steps, |_, _| {});
        for (t, s) in &r.samples {
            let Some((_, ref_s)) = reference
                .samples
                .iter()
                .find(|(u, _)| (u - t).abs() < 1e-12)
            else {
                continue;
            };
            // Global error at rtol 1e-6: a small multiple of 1e-6 of the speed scale (100).
            assert!((s.w_B - ref_s.w_B).abs() < 1e-5 * 100.0, "t {t}");
            assert!((s.w_F - ref_s.w_F).abs() < 1e-5 * 100.0, "t {t}");
            assert_eq!(s.locked, ref_s.locked, "t {t}");
        }
    }
}

#[test]
fn initial_state_locked_needs_equal_speeds_and_unlocks_at_once_if_it_cannot_hold() {
    let mut v = f1();
    v.initial_state = 2;
    let e = Cone::initialize(&v, &Experiment::default(), &mut StepReport::default()).unwrap_err();
    assert_eq!(
        e,
        "initial_state = Locked requires w_B_start (100) to equal w_F_start (0)"
    );
    v.w_B_start = 0.0;
    v.tau_B = 100.0; // tau_req = 80 > tau_S = 25
    let cone = Cone::initialize(&v, &Experiment::default(), &mut StepReport::default()).unwrap();
    cone.write_outputs(&mut v);
    assert!(!v.locked && v.mode == -1);
}

#[test]
fn normal_force_clamping_and_threshold() {
    let mut v = f1();
    v.F_threshold = 10.0;
    for (n, f_n) in [(-5.0, 0.0), (5.0, 0.0), (10.0, 10.0), (50.0, 50.0)] {
        v.N = n;
        let cone =
            Cone::initialize(&v, &Experiment::default(), &mut StepReport::default()).unwrap();
        cone.write_outputs(&mut v);
        assert_eq!(v.F_N, f_n, "N = {n}");
        assert_eq!(v.tau_K, 0.2 * f_n);
        assert_eq!(v.engaged, f_n > 0.0);
    }
}

#[test]
fn dropping_the_normal_force_unlocks_under_load() {
    let mut v = f1();
    v.initial_state = 2;
    v.w_B_start = 0.0;
    let r = run_with(v, &uniform(0.01, 0.2), |t, v| {
        if t >= 0.1 - 1e-12 {
            v.N = 0.0;
        }
    });
    let e = r
        .events
        .iter()
        .find(|e| e.transition.from == "Locked")
        .expect("unlocks");
    assert!((e.t - 0.1).abs() < 1e-12 && e.transition.to == "Slipping-");
    // Free shafts afterwards: w_B' = 5 / 0.05 = 100, w_F' = -2 / 0.2 = -10.
    let end = r.last();
    assert!((end.w_B - (1.2 + 100.0 * 0.1)).abs() < 1e-9 && (end.w_F - (1.2 - 1.0)).abs() < 1e-9);
}
