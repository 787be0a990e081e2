//! Friction coefficients from tables (docs/design/cone.md sections 4 and 5): the VelocityDependent
//! closed form, breakpoints as located events, extrapolation Error.

use super::*;

/// F1 with a 2-point Linear kinetic table over |w|: mu_K = 0.2 - 0.0005 |w| on [0, 200].
fn velocity_table() -> ConeVariables {
    let mut v = f1();
    v.friction_model = item::VELOCITY;
    v.n_w = 2;
    v.w_vector[..2].copy_from_slice(&[0.0, 200.0]);
    v.mu_kinetic_w_vector[..2].copy_from_slice(&[0.2, 0.1]);
    v
}

/// Closed form: with u = |w| = -w (F lags), u' = a - c (mu0 + mu1 u), a = tau_B / J_B -
/// tau_F / J_F = 110, c = N (1 / J_B + 1 / J_F) = 2500; so u' = -390 + 1.25 u and
/// u = 312 - 212 exp(1.25 t), reaching 0 at t = ln(312 / 212) / 1.25.
fn slip(t: f64) -> f64 {
    -(312.0 - 212.0 * (1.25 * t).exp())
}

#[test]
fn velocity_dependent_slip_follows_its_closed_form() {
    let t_lock = (312.0_f64 / 212.0).ln() / 1.25;
    for steps in [uniform(1e-3, 0.5), uniform(0.03, 0.5), irregular()] {
        let r = run_with(velocity_table(), &steps, |_, _| {});
        let lock = r
            .events
            .iter()
            .find(|e| e.transition.to == "Locked")
            .unwrap();
        // rtol 1e-6 on a slip of 100 rad/s is 1e-4 rad/s; w' is about 390 rad/s^2 near the
        // lock, so the lock time is good to about 3e-7 s: 1e-6 s leaves a margin.
        assert!(
            (lock.t - t_lock).abs() < 1e-6,
            "lock at {} vs {t_lock}",
            lock.t
        );
        for (t, s) in r.samples.iter().filter(|(t, _)| *t < lock.t) {
            assert!(
                (s.w - slip(*t)).abs() < 1e-4,
                "t {t}: w {} vs {}",
                s.w,
                slip(*t)
            );
            let mu = 0.2 - 0.0005 * s.w.abs();
            assert!(
                (s.tau_K - 100.0 * mu).abs() < 1e-9,
                "t {t}: tau_K {}",
                s.tau_K
            );
        }
    }
}

#[test]
fn breakpoints_of_linear_tables_are_events_not_rejected_steps() {
    // A 10-point Linear table with a kink every 10 rad/s: each crossing is located, so the
    // integrator never steps over a kink and rejects (almost) no steps.
    let mut v = f1();
    v.friction_model = item::VELOCITY;
    v.n_w = 10;
    for i in 0..10 {
        v.w_vector[i] = 12.0 * i as f64;
        v.mu_kinetic_w_vector[i] = 0.2 + 0.02 * (i % 2) as f64;
    }
    v.mu_static = 0.3;
    let experiment = Experiment::default();
    let mut cone = Cone::initialize(&v, &experiment, &mut StepReport::default()).unwrap();
    let mut report = StepReport::default();
    let mut crossings = 0;
    for k in 1..=30 {
        cone.do_step(&v, 0.01 * f64::from(k), &mut report).unwrap();
        crossings += report
            .events()
            .iter()
            .filter(|e| e.transition.from.starts_with("|w| in"))
            .count();
    }
    cone.write_outputs(&mut v);
    assert!(v.locked);
    // |w| falls from 100 through the breakpoints 96, 84, ..., 12 and reaches 0 at the lock.
    assert_eq!(crossings, 8, "one event per breakpoint passed");
    let (accepted, rejected) = cone.statistics();
    assert!(rejected <= 2, "{accepted} accepted, {rejected} rejected");
}

#[test]
fn extrapolation_error_fails_the_step_that_leaves_the_table() {
    let mut v = f1();
    v.friction_model = item::VELOCITY;
    v.extrapolation_method = item::ERROR;
    v.n_w = 2;
    v.w_vector[..2].copy_from_slice(&[0.0, 50.0]);
    v.mu_kinetic_w_vector[..2].copy_from_slice(&[0.2, 0.2]);
    // Starting outside: rejected at initialization.
    assert_eq!(
        rejection(&v),
        "at t = 0: |w| (100) is outside the range [0, 50] of w_vector (extrapolation_method = Error)"
    );
    // Leaving during a step: from w = -10 with w' = (tau_F + tau_K) / J_F - (tau_B - tau_K) / J_B
    // = 90 - 600 = -510 rad/s^2, |w| reaches 50 at t = 40 / 510 s.
    (v.w_B_start, v.tau_B) = (10.0, 50.0);
    let mut cone = Cone::initialize(&v, &Experiment::default(), &mut StepReport::default())
        .expect("inside the table at the start");
    let mut report = StepReport::default();
    for k in 1..=7 {
        cone.do_step(&v, 0.01 * f64::from(k), &mut report).unwrap();
    }
    let e = cone.do_step(&v, 0.1, &mut report).unwrap_err();
    assert!(
        e.starts_with("at t = 0.0784313725")
            && e.contains("|w| (50")
            && e.contains("[0, 50] of w_vector"),
        "{e}"
    );
}

#[test]
fn temperature_extrapolation_error_names_the_temperature() {
    let mut v = f1();
    v.friction_model = item::TEMPERATURE;
    v.extrapolation_method = item::ERROR;
    v.thermal_mass = 1.0; // E_loss of 256 J heats far beyond 320 K
    let mut cone =
        Cone::initialize(&v, &Experiment::default(), &mut StepReport::default()).unwrap();
    let e = cone
        .do_step(&v, 1.0, &mut StepReport::default())
        .unwrap_err();
    assert!(
        e.contains("T (320") && e.contains("[280, 320] of temperature_vector"),
        "{e}"
    );
}

#[test]
fn smooth_tables_run_in_every_model() {
    // Makima tables are C1; their breakpoints are events all the same (frozen pieces).
    for model in [
        item::VELOCITY,
        item::TEMPERATURE,
        item::TEMPERATURE_VELOCITY,
    ] {
        let mut v = f1();
        v.friction_model = model;
        v.interpolation_method = item::SMOOTH;
        v.mu_static = 0.35; // above the default kinetic tables
        v.thermal_mass = 10.0;
        let r = run(v, 1e-3, 1.0);
        assert!(r.last().locked, "model {model}");
    }
}

#[test]
fn kinetic_above_static_from_extrapolation_is_limited_to_static() {
    // The table starts at 10 rad/s; Linear extrapolation gives mu_K(0) = 0.3089 above
    // mu_static = 0.305 (the nodes satisfy the rule). With tau_S = 30.5 < |tau_req| = 30.7 <
    // 30.89 the slip could neither lock nor reverse at zero; mu_K is limited to mu_S, so it
    // reverses, and friction never drives the slip.
    let mut v = f1();
    v.friction_model = item::VELOCITY;
    v.n_w = 3;
    v.w_vector[..3].copy_from_slice(&[10.0, 100.0, 1000.0]);
    v.mu_kinetic_w_vector[..3].copy_from_slice(&[0.3, 0.22, 0.19]);
    v.mu_static = 0.305;
    (v.w_B_start, v.w_F_start) = (0.0, 1.0);
    (v.tau_B, v.tau_F) = (-38.375, 0.0); // tau_req = 0.8 tau_B = -30.7
    for h in [1e-3, 0.03] {
        let r = run(v.clone(), h, 1.0);
        let mut e_loss = 0.0;
        for (t, s) in &r.samples {
            assert!(
                s.mode == 0 || s.w * f64::from(s.mode) >= 0.0,
                "t {t}: mode {} with w {}",
                s.mode,
                s.w
            );
            assert!(s.tau_K <= s.tau_S, "t {t}");
            assert!(s.E_loss >= e_loss, "t {t}: E_loss falls to {}", s.E_loss);
            e_loss = s.E_loss;
        }
        assert_eq!(r.last().mode, 1, "h {h}: F leads (tau_req < -tau_S)");
    }
}
