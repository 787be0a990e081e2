//! The conserving-port shift linkage (docs/design/cone.md section 7) against its closed form: free
//! travel at `F_S / b`, contact with the cup after the clearance, and the exponential approach of
//! the normal force to `F_S`.

use super::*;

const B: f64 = 100.0; // translational_viscous_coefficient (default)
const K: f64 = 1e6; // k_hard_stop (default)
const C: f64 = 1000.0; // c_hard_stop (default)
const GAP: f64 = 3e-3; // ring_hub_backlash (default)

/// Shafts of F1 with the normal force from the linkage, pushed with `f_s`.
fn pushed(f_s: f64) -> ConeVariables {
    let mut v = f1();
    v.shift_linkage_model = item::CONSERVING_PORT;
    v.F_S = f_s;
    v.N = 0.0; // not used with the conserving port
    v
}

/// Closed form for a push `f > 0` from `x_e = 0`: free until `t_c = GAP B / f`, then
/// `pen = (f / K) (1 - exp(-lambda (t - t_c)))` with `lambda = K / (B + C)`, and the contact force
/// `N = (K pen B + C f) / (B + C) = f (1 - B / (B + C) exp(-lambda (t - t_c)))`.
fn closed_form(f: f64, t: f64) -> (f64, f64) {
    closed_form_with(f, K, t)
}

/// [`closed_form`] for a ring stop of stiffness `k`.
fn closed_form_with(f: f64, k: f64, t: f64) -> (f64, f64) {
    let t_c = GAP * B / f;
    if t < t_c {
        return (f / B * t, 0.0);
    }
    let decay = (-k / (B + C) * (t - t_c)).exp();
    (GAP + f / k * (1.0 - decay), f * (1.0 - B / (B + C) * decay))
}

/// Tolerances: the model follows the linkage's exact trajectory, so the position and the normal
/// force (an exact function of it) differ from the closed form by round-off only: 1e-12 m on a
/// few millimetres, and K times that on the force.
const X_TOL: f64 = 1e-12;
const N_TOL: f64 = 1e-6;

#[test]
fn constant_force_moves_the_linkage_and_presses_the_cone_as_the_closed_form() {
    for dir in [1, item::NEGATIVE] {
        let sign = if dir == 1 { 1.0 } else { -1.0 };
        let mut v = pushed(100.0 * sign);
        v.linkage_travel_direction = dir;
        v.w_B_start = 10.0; // a slow engagement: slip until the cone is pressed
        for h in [1e-4, 1e-3, 7e-3] {
            let r = run(v.clone(), h, 0.05);
            let contact = r
                .all_events
                .iter()
                .find(|e| e.transition.to == "cone pressed against the cup")
                .expect("contact");
            // t_c = 3 mm * 100 N.s/m / 100 N = 3 ms, exactly: free travel is linear.
            assert!(
                (contact.t - 3e-3).abs() < 1e-12,
                "h {h}: contact at {}",
                contact.t
            );
            // The sample at t_c itself shows the state just before contact: skip it.
            for (t, s) in r.samples.iter().filter(|(t, _)| (t - 3e-3).abs() > 1e-9) {
                let (x_e, n) = closed_form(100.0, *t);
                assert!((sign * s.X - x_e).abs() < X_TOL, "h {h}, t {t}: X {}", s.X);
                assert!(
                    (s.F_N - n).abs() < N_TOL,
                    "h {h}, t {t}: F_N {} vs {n}",
                    s.F_N
                );
            }
            // Settled: the viscous force vanishes and the normal force is F_S.
            let end = r.last();
            assert!((end.F_N - 100.0).abs() < N_TOL, "h {h}: {}", end.F_N);
            assert!((sign * end.X - (GAP + 100.0 / K)).abs() < X_TOL);
        }
    }
}

#[test]
fn the_threshold_is_crossed_at_a_located_instant() {
    // F_threshold = 95 N: N = 100 (1 - exp(-lambda tau) / 11) reaches 95 N at
    // tau = ln(1 / 0.55) / lambda after contact; F_N jumps from 0 to 95 N there.
    let mut v = pushed(100.0);
    v.F_threshold = 95.0;
    let r = run(v, 1e-3, 0.02);
    let lambda = K / (B + C);
    let expected = 3e-3 + (1.0 / 0.55_f64).ln() / lambda;
    let e = r
        .all_events
        .iter()
        .find(|e| e.transition.to == "normal force at or above F_threshold")
        .expect("threshold event");
    // The normal force is exact, so the crossing is located to the event tolerance.
    assert!((e.t - expected).abs() < 1e-12, "{} vs {expected}", e.t);
    for (t, s) in &r.samples {
        assert_eq!(s.F_N > 0.0, *t > e.t, "t {t}: F_N {}", s.F_N);
    }
}

#[test]
fn back_stop_holds_against_a_pulling_force() {
    let mut v = pushed(-100.0);
    let r = run(v.clone(), 1e-3, 0.05);
    // The back stop settles at -F_S / K behind 0; nothing engages.
    let end = r.last();
    assert!((end.X - -100.0 / K).abs() < X_TOL, "X {}", end.X);
    assert!(r.samples.iter().all(|(_, s)| s.F_N == 0.0 && !s.engaged));
    // Without the stop the linkage keeps moving at F_S / b.
    v.enable_hard_stop = false;
    let end = run(v, 1e-3, 0.05).last().clone();
    assert!((end.X - -0.05).abs() < 1e-12, "X {}", end.X);
}

#[test]
fn pulling_back_releases_the_cone_and_unlocks() {
    // Push until locked, then pull at t = 0.5: the ring stop lets go at a located instant,
    // the normal force drops to 0 and the clutch unlocks under load (tau_req = 4.4 N.m).
    let r = run_with(pushed(100.0), &uniform(1e-3, 0.8), |t, v| {
        v.F_S = if t < 0.5 - 1e-12 { 100.0 } else { -100.0 };
    });
    let names: Vec<&str> = r.all_events.iter().map(|e| e.transition.to).collect();
    let release = r
        .all_events
        .iter()
        .position(|e| e.transition.to == "linkage free")
        .expect("released");
    assert!(r.all_events[release].t > 0.5, "{:?}", r.all_events);
    assert!(
        names[..release].contains(&"Locked"),
        "locked before: {names:?}"
    );
    assert!(
        names[release..].contains(&"Slipping-"),
        "unlocked after: {names:?}"
    );
    let end = r.last();
    assert!(!end.locked && end.F_N == 0.0);
}

#[test]
fn energy_and_momentum_balance_with_the_linkage() {
    check_invariants(pushed(100.0), &uniform(1e-3, 1.0), |t, v| {
        v.F_S = 100.0 * (6.0 * t).cos();
        v.tau_B = 5.0 + 10.0 * (2.0 * t).sin();
    });
}

#[test]
fn a_stiff_ring_stop_costs_no_small_steps() {
    // k = 1e8 N/m relaxes at lambda = k / (b + c) = 9.1e4 1/s: an explicit integrator of
    // v_e(x_e) would be held to steps of about 3 / lambda = 3.3e-5 s, 30 per 1 ms. The linkage
    // follows its exact trajectory instead; only the fast rise of the normal force just after
    // contact needs a few short steps of the shaft states.
    let k = 1e8;
    let mut v = pushed(100.0);
    v.k_hard_stop = k;
    let experiment = Experiment::default();
    let mut cone = Cone::initialize(&v, &experiment, &mut StepReport::default()).unwrap();
    let mut report = StepReport::default();
    for i in 1..=400 {
        let t = 1e-3 * f64::from(i);
        cone.do_step(&v, t, &mut report).unwrap();
        let mut out = v.clone();
        cone.write_outputs(&mut out);
        if (t - 3e-3).abs() < 1e-9 {
            continue; // the state just before contact (see above)
        }
        let (x_e, n) = closed_form_with(100.0, k, t);
        // Exact up to round-off, as above (the force: k = 1e8 times the position's).
        assert!((out.X - x_e).abs() < X_TOL, "t {t}: X {}", out.X);
        assert!(
            (out.F_N - n).abs() < 1e2 * N_TOL,
            "t {t}: F_N {} vs {n}",
            out.F_N
        );
    }
    let (accepted, rejected) = cone.statistics();
    assert!(
        accepted < 500 && rejected < 10,
        "{accepted} accepted, {rejected} rejected"
    );
}

#[test]
fn a_lock_inside_the_velocity_tolerance_does_not_depend_on_the_step_size() {
    // Equal speeds, the cone already pressed (95.1 N relaxing to 100 N): tau_S = mu_S F_N rises
    // through tau_req = 4 N.m at about 2.5e-5 s while |w| is still inside w_tol and growing.
    // The lock is a located event there, not a decision at the next communication point.
    let mut v = pushed(100.0);
    v.delta_p_start = 0.003_046_32;
    (v.mu_static, v.mu_kinetic) = (0.042, 0.039);
    (v.w_B_start, v.w_F_start) = (10.0, 10.0);
    (v.tau_B, v.tau_F) = (5.0, 0.0);
    let lock_time = |h: f64| {
        let r = run(v.clone(), h, 0.2);
        assert!(r.last().locked, "h {h}: locked at the end");
        r.events
            .iter()
            .find(|e| e.transition.to == "Locked")
            .map(|e| e.t)
            .expect("locks")
    };
    let reference = lock_time(1e-5);
    for h in [1e-4, 1e-3, 0.05] {
        let t = lock_time(h);
        // The crossing of tau_S through tau_req is located to ~1e-13 s on the dense output;
        // the slip before it is integrated to rtol, so allow 1e-9 s.
        assert!(
            (t - reference).abs() < 1e-9,
            "h {h}: lock at {t}, at {reference} with 1e-5"
        );
    }
}
