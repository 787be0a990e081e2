//! The thermal friction models (docs/design/cone.md sections 4 and 6): F3 of
//! docs/design/numerics.md, the adiabatic temperature rise, heat flow through port H, and the
//! energy balance.

use super::*;

/// F3 (docs/design/numerics.md): TemperatureDependent, locked at the start, heated by Q_H until the
/// static limit falls to the required torque.
fn f3() -> ConeVariables {
    let mut v = ConeVariables::default();
    unit_radius(&mut v);
    v.friction_model = item::TEMPERATURE;
    v.n_T = 2;
    v.temperature_vector[..2].copy_from_slice(&[300.0, 400.0]);
    v.mu_static_T_vector[..2].copy_from_slice(&[0.5, 0.3]);
    v.mu_kinetic_T_vector[..2].copy_from_slice(&[0.2, 0.2]);
    v.extrapolation_method = item::NEAREST;
    v.thermal_mass = 10.0;
    v.temperature_start = 300.0;
    v.Q_H = 1500.0;
    v.initial_state = item::LOCKED;
    (v.J_B, v.J_F) = (0.05, 0.2);
    (v.w_B_start, v.w_F_start) = (0.0, 0.0);
    (v.tau_B, v.tau_F, v.N) = (40.0, 0.0, 100.0);
    v
}

#[test]
fn f3_unlock_by_heating_inside_a_step() {
    // Locked: no friction loss, T = 300 + 150 t; tau_S = (0.5 - 0.002 (T - 300)) 100 falls to
    // tau_req = J_F tau_B / J = 32 N.m at T = 390 K, t = 0.6 s. Then Slipping- with
    // tau = +20 N.m on F: w_B' = (40 - 20) / 0.05 = 400, w_F' = 20 / 0.2 = 100, w' = -300.
    // Both are polynomial in t, so DP5 is exact and the event is located to ~1e-13 s.
    for h in [0.1, 0.03, 0.007, 1e-3, 0.6] {
        let r = run(f3(), h, 1.0);
        let unlock = r.events.iter().find(|e| e.transition.from == "Locked");
        let unlock = unlock.unwrap_or_else(|| panic!("h {h}: no unlock in {:?}", r.events));
        assert_eq!(unlock.transition.to, "Slipping-");
        assert!(
            (unlock.t - 0.6).abs() < 1e-12,
            "h {h}: unlock at {}",
            unlock.t
        );
        let end = r.last();
        assert!((end.w - -120.0).abs() < 1e-9, "h {h}: w(1) = {}", end.w);
        // T(1) = 390 + 150 * 0.4 + (20 / 10) * integral of 300 (t - 0.6) over [0.6, 1] = 498.
        assert!((end.T - 498.0).abs() < 1e-9, "h {h}: T(1) = {}", end.T);
        // Above 400 K Nearest holds mu_S at 0.3.
        assert!((end.tau_S - 30.0).abs() < 1e-12, "h {h}: {}", end.tau_S);
        // The crossing of the 400 K breakpoint is an event as well.
        assert!(
            r.all_events
                .iter()
                .any(|e| e.transition.from.starts_with("T in"))
        );
    }
}

/// A slipping engagement in a thermal friction model, adiabatic unless `q_h` is given.
fn heating(model: i32) -> ConeVariables {
    let mut v = f1();
    v.friction_model = model;
    v.mu_static = 0.35; // above the default kinetic tables
    v.thermal_mass = 10.0; // a rise of about 25 K: inside the tables' sensible range
    v.temperature_start = 290.0;
    v
}

/// `T(end) - T(0) = (E_loss + integral Q_H dt) / thermal_mass`, with `Q_H` piecewise constant.
fn check_heat_balance(v: ConeVariables, q_h: impl Fn(f64) -> f64) {
    let steps = uniform(1e-3, 1.0);
    let r = run_with(v.clone(), &steps, |t, v| v.Q_H = q_h(t));
    let mut heat_in = 0.0;
    for pair in r.samples.windows(2) {
        let ((t0, _), (t1, b)) = (&pair[0], &pair[1]);
        heat_in += b.Q_H * (t1 - t0);
        let rise = b.T - v.temperature_start;
        let expected = (b.E_loss + heat_in) / v.thermal_mass;
        // rtol 1e-6 of the integrator on a rise of order 100 K: 1e-6 relative, plus round-off.
        assert!(
            (rise - expected).abs() <= 1e-6 * expected.abs().max(1.0),
            "t {t1}: rise {rise}, expected {expected}"
        );
    }
    assert!(r.last().locked, "the engagement completes");
}

#[test]
fn adiabatic_temperature_rise_is_the_dissipated_energy_over_the_thermal_mass() {
    check_heat_balance(heating(item::TEMPERATURE), |_| 0.0);
    check_heat_balance(heating(item::TEMPERATURE_VELOCITY), |_| 0.0);
}

#[test]
fn heat_flow_through_port_h_adds_its_integral() {
    check_heat_balance(heating(item::TEMPERATURE), |t| 200.0 * (5.0 * t).sin());
    check_heat_balance(heating(item::TEMPERATURE_VELOCITY), |t| -50.0 + 100.0 * t);
}

#[test]
fn non_thermal_models_keep_the_start_temperature() {
    let mut v = f1();
    v.Q_H = 1e4;
    v.temperature_start = 350.0;
    v.mu_static = 0.35; // above the default kinetic table
    for model in [1, item::VELOCITY] {
        v.friction_model = model;
        let r = run(v.clone(), 1e-2, 0.5);
        assert!(r.samples.iter().all(|(_, s)| s.T == 350.0), "model {model}");
    }
}

#[test]
fn energy_balance_closes_in_every_friction_model() {
    // docs/design/cone.md section 8 for each model, with torques that make it slip, lock and
    // unlock.
    for model in [
        1,
        item::VELOCITY,
        item::TEMPERATURE,
        item::TEMPERATURE_VELOCITY,
    ] {
        let mut v = heating(model);
        v.c_visc = 0.05;
        check_invariants(v, &uniform(1e-3, 2.0), |t, v| {
            v.tau_B = 5.0 + 30.0 * (4.0 * t).sin();
            v.tau_F = -2.0 - 10.0 * (3.0 * t).cos();
            v.Q_H = 100.0;
        });
    }
}

#[test]
fn a_locked_clutch_whose_kinetic_coefficient_extrapolates_to_zero_stays_locked_at_every_h() {
    // mu_K reaches 0 at 450 K (t = 1 s) by Linear extrapolation while mu_S = 0.425 still holds
    // the 8 N.m: static friction keeps the shafts locked, whatever the step size.
    let mut v = f3();
    v.mu_static_T_vector[..2].copy_from_slice(&[0.5, 0.45]);
    v.mu_kinetic_T_vector[..2].copy_from_slice(&[0.3, 0.1]);
    v.extrapolation_method = 1;
    v.tau_B = 10.0;
    let ends: Vec<ConeVariables> = [1e-3, 0.3, 0.7]
        .into_iter()
        .map(|h| run(v.clone(), h, 1.5).last().clone())
        .collect();
    for end in &ends {
        assert!(end.locked, "locked at 1.5 s");
        assert!((end.w_B - 40.0 * 1.5).abs() < 1e-9, "w_B {}", end.w_B);
    }
}
