//! Dynamic with backlash driven through the conserving port (docs/design/dog.md sections 4 and 6):
//! the linkage is held at the blocking stop until the teeth align and the speeds are within
//! `delta_w_threshold`, engages at the located instant, and pulling the teeth out under load takes
//! a larger force because of the tooth-tooth friction on the linkage.

use super::*;

use clutch_fmu::variables::units::RAD_PER_DEG;
/// Interface defaults: clearance g, tooth height h, overlap threshold z (m); linkage viscous
/// coefficient b (N.s/m), stop stiffness k (N/m), its damping c (N.s/m).
const G: f64 = 3e-3;
const H: f64 = 10e-3;
const Z: f64 = 3e-3;
const B: f64 = 100.0;
const K: f64 = 1e6;
const C: f64 = 1000.0;
/// Shift force (N).
const F: f64 = 100.0;

/// The linkage pushed from 0 with F while the hub turns 10 rad/s faster, the teeth on their
/// tips at 20 deg (pitch 60 deg, play +-5 deg): the gap at 60 deg aligns at T_ALIGN.
fn pushed() -> DogVariables {
    DogVariables {
        torque_transmission_model: item::BACKLASH,
        shift_linkage_model: item::CONSERVING_PORT,
        w_R_start: 100.0,
        w_H_start: 110.0,
        delta_phi_start: 20.0 * RAD_PER_DEG,
        F_S: F,
        ..DogVariables::default()
    }
}

const T_ALIGN: f64 = 35.0 * RAD_PER_DEG / 10.0;

/// Penetration of a stop `dt` after the massless linkage met it under F: it relaxes to F / k
/// at k / (b + c) = 909 1/s.
fn penetration(dt: f64) -> f64 {
    F / K * -(-K / (B + C) * dt).exp_m1()
}

/// The instant the linkage reaches the overlap threshold after leaving the blocking stop at
/// `t_free`, having met it at 3 ms: from its penetration then, free at F / b.
fn engagement_after(t_free: f64) -> f64 {
    t_free + (Z - penetration(t_free - G / (F / B))) / (F / B)
}

#[test]
fn the_linkage_waits_at_the_blocking_stop_until_the_teeth_align() {
    // Both travel directions, with and without the back hard stop (the blocking stop then has
    // another index among the stops).
    for (h, direction, hard_stop) in [
        (1e-4, 1, true),
        (1e-3, 1, true),
        (7e-3, 2, true),
        (0.05, 1, false),
        (1e-3, 2, false),
    ] {
        let sign = if direction == 1 { 1.0 } else { -1.0 };
        let v = DogVariables {
            linkage_travel_direction: direction,
            enable_hard_stop: hard_stop,
            F_S: sign * F,
            ..pushed()
        };
        let r = run(v.clone(), h, 0.1);
        let held = r.events_into(&["linkage held at the teeth (blocked)"]);
        // Free at F / b = 1 m/s: it reaches the teeth at 3 ms.
        assert!((held[0].t - G / (F / B)).abs() < 1e-12, "h {h}: {:?}", held);
        let lowered = r.events_into(&["blocking stop lowered (engagement allowed)"]);
        assert!((lowered[0].t - T_ALIGN).abs() < 1e-12, "h {h}: {lowered:?}");
        let engaged = r.events_into(&["teeth in free play"]);
        let t_e = engagement_after(T_ALIGN);
        assert!((engaged[0].t - t_e).abs() < 1e-11, "h {h}: {engaged:?}");
        for (t, s) in &r.samples {
            if *t > 0.004 && *t < T_ALIGN {
                // Held at the static penetration, in mode 1, pushing back with F.
                assert_eq!(s.mode, 1, "h {h}, t {t}");
                assert!(!s.engaged && s.tau == 0.0);
                let pen = penetration(t - G / (F / B));
                // To the contact's location in time (1e-13 s at 1 m/s).
                assert!(
                    (s.X - sign * (G + pen)).abs() < 1e-12,
                    "h {h}, t {t}: {}",
                    s.X
                );
                if *t > 0.04 {
                    assert!((s.F_linkage - F).abs() < 1e-6, "h {h}: {}", s.F_linkage);
                }
            }
            if *t > t_e {
                assert!(s.engaged, "h {h}, t {t}");
            }
        }
        // Fully engaged: the linkage rests on the end stop.
        let end = r.last();
        assert!(
            (end.X - sign * (G + H + F / K)).abs() < 1e-9,
            "h {h}: {}",
            end.X
        );
        check_balances(&v, &r);
    }
}

#[test]
fn teeth_that_leave_the_gap_before_they_latch_push_the_linkage_back() {
    // The hub 100 rad/s faster: a gap passes in 10 deg / 100 rad/s = 1.75 ms. At 1 m/s the
    // linkage needs 2.9 ms to cover z from the blocking stop, so the teeth leave the gap first
    // and push it back onto the raised stop, every time a gap comes round; at 3 m/s it needs
    // 0.9 ms and the teeth latch in the first gap.
    let fast = |f: f64| DogVariables {
        w_H_start: 200.0,
        F_S: f,
        ..pushed()
    };
    let t_align = 35.0 * RAD_PER_DEG / 100.0;
    let r = run(fast(F), 1e-3, 0.05);
    let lowered = r.events_into(&["blocking stop lowered (engagement allowed)"]);
    let raised =
        r.events_into(&["blocking stop raised (teeth not aligned or |w| above delta_w_threshold)"]);
    // Each gap from 55 deg on, every 60 deg: lowered at its edge, raised at its other edge.
    for (k, (down, up)) in lowered.iter().zip(&raised[1..]).enumerate() {
        let edge = t_align + k as f64 * 60.0 * RAD_PER_DEG / 100.0;
        assert!((down.t - edge).abs() < 1e-12, "gap {k}: {down:?}");
        assert!(
            (up.t - (edge + 10.0 * RAD_PER_DEG / 100.0)).abs() < 1e-12,
            "gap {k}: {up:?}"
        );
    }
    assert!(lowered.len() >= 4, "{lowered:?}");
    for (t, s) in &r.samples {
        assert!(!s.engaged && s.X < G + Z, "t {t}: X {}", s.X);
    }
    let f = 3.0 * F;
    let r = run(fast(f), 1e-3, 0.05);
    let engaged = r.events_into(&["teeth in free play"]);
    let pen = f / K * -(-K / (B + C) * (t_align - G / (f / B))).exp_m1();
    let t_e = t_align + (Z - pen) / (f / B);
    assert!((engaged[0].t - t_e).abs() < 1e-11, "{engaged:?} vs {t_e}");
}

#[test]
fn a_force_that_pushes_the_blocking_stop_in_beyond_z_does_not_engage() {
    // 5000 N presses the raised stop in by 5 mm, more than z: the teeth still latch only when
    // engagement is allowed, at 0.05 s when |w| falls to delta_w_threshold (the teeth have
    // been aligned since t_gap), and at once then.
    let v = DogVariables {
        delta_phi_start: -0.375,
        delta_w_threshold: 5.0,
        tau_H: -1.0,
        F_S: 5000.0,
        ..pushed()
    };
    let r = run(v, 1e-3, 0.08);
    let engaged = r.events_into(&["teeth in free play", "teeth in contact"]);
    assert!((engaged[0].t - 0.05).abs() < 1e-12, "{engaged:?}");
    for (t, s) in &r.samples {
        if *t < 0.05 - 1e-9 {
            assert!(!s.engaged && s.mode <= 1, "t {t}");
        }
    }
}

#[test]
fn the_blocking_stop_holds_until_the_speeds_are_within_delta_w_threshold() {
    // The hub decelerates relative to the ring at 100 rad/s^2 from 10 rad/s, so |w| = 5 at
    // 0.05 s, and the teeth arrive at the centre of the gap at 0 then: aligned earlier (at
    // -5 deg) but too fast to engage until 0.05 s.
    let v = DogVariables {
        delta_phi_start: -0.375,
        delta_w_threshold: 5.0,
        tau_H: -1.0,
        ..pushed()
    };
    for h in [1e-3, 0.02] {
        let r = run(v.clone(), h, 0.08);
        let aligned = r.events_into(&["teeth aligned with a gap"]);
        // 10 t - 50 t^2 = 0.375 - 5 deg.
        let t_gap = (10.0 - (100.0 - 200.0 * (0.375 - 5.0 * RAD_PER_DEG)).sqrt()) / 100.0;
        assert!((aligned[0].t - t_gap).abs() < 1e-12, "h {h}: {aligned:?}");
        let slow = r.events_into(&["|w| within delta_w_threshold"]);
        assert!((slow[0].t - 0.05).abs() < 1e-12, "h {h}: {slow:?}");
        let lowered = r.events_into(&["blocking stop lowered (engagement allowed)"]);
        assert!((lowered[0].t - 0.05).abs() < 1e-12, "h {h}: {lowered:?}");
        let engaged = r.events_into(&["teeth in free play"]);
        assert!(
            (engaged[0].t - engagement_after(0.05)).abs() < 1e-11,
            "h {h}: {engaged:?}"
        );
    }
}

/// The linkage speed of the balance `b v + F_t tanh(v / v_th) = f`, by bisection: an
/// independent solution of docs/design/dog.md section 6's free linkage.
fn linkage_speed(f: f64, f_t: f64) -> f64 {
    let (mut lo, mut hi) = (-1e3, 1e3);
    for _ in 0..200 {
        let v = 0.5 * (lo + hi);
        if B * v + f_t * (v / 0.01).tanh() > f {
            hi = v;
        } else {
            lo = v;
        }
    }
    0.5 * (lo + hi)
}

/// Engaged from the start with the linkage at full engagement, the hub loaded with 200 N.m or
/// not. Loaded, both shafts accelerate together and the teeth settle on the positive flank
/// carrying J_R / J 200 = 100 N.m (D3; the contact decays at C / (2 J_eff) = 1e4 1/s, so it
/// is steady long before the pull).
fn engaged(loaded: bool) -> DogVariables {
    DogVariables {
        torque_transmission_model: item::BACKLASH,
        shift_linkage_model: item::CONSERVING_PORT,
        initial_state: item::LOCKED,
        w_R_start: 50.0,
        w_H_start: 50.0,
        tau_H: if loaded { 200.0 } else { 0.0 },
        delta_phi_start: if loaded { 5.0 * RAD_PER_DEG } else { 0.0 },
        ..DogVariables::default()
    }
}

/// When the linkage is pulled back.
const PULL_AT: f64 = 0.01;

/// [`engaged`], pulled back with `pull` from [`PULL_AT`], in steps of `h`.
fn run_pulled(pull: f64, loaded: bool, h: f64, t_end: f64) -> Run<DogVariables> {
    run_with(engaged(loaded), &uniform(h, t_end), |t, v| {
        v.F_S = if t < PULL_AT - 1e-12 { 0.0 } else { -pull };
    })
}

/// Tooth friction at 100 N.m: mu |tau| / r = 0.05 * 100 / 0.05 (N).
const F_TOOTH: f64 = 100.0;

#[test]
fn disengaging_under_load_needs_a_larger_force() {
    // The teeth let go when the overlap falls below z: after h - z at the linkage's speed,
    // which the tooth friction lowers while they carry torque.
    for (pull, loaded) in [(150.0, true), (150.0, false), (80.0, true), (80.0, false)] {
        let speed = linkage_speed(-pull, if loaded { F_TOOTH } else { 0.0 });
        let t_out = (H - Z) / -speed;
        let r = run_pulled(pull, loaded, 1e-3, 0.06);
        let out = r.events_into(&["Disengaged"]);
        if t_out < 0.05 {
            assert!(
                (out[0].t - PULL_AT - t_out).abs() < 1e-10,
                "{pull} N, loaded {loaded}: {out:?} vs {t_out}"
            );
        } else {
            assert!(
                out.is_empty() && r.last().engaged,
                "{pull} N, loaded {loaded}"
            );
        }
    }
    // 80 N frees the unloaded teeth in 8.75 ms; under load it is below the friction force and
    // the linkage creeps at about 1 cm/s (0.66 s to let go), and 150 N takes 14 ms instead of
    // 4.7 ms. Both through the model:
    let out_at = |pull: f64, loaded: bool| {
        run_pulled(pull, loaded, 1e-3, 0.06)
            .events_into(&["Disengaged"])
            .first()
            .map(|e| e.t)
    };
    assert!(out_at(80.0, false).is_some() && out_at(80.0, true).is_none());
    let (free, loaded) = (out_at(150.0, false).unwrap(), out_at(150.0, true).unwrap());
    assert!((loaded - PULL_AT - 3.0 * (free - PULL_AT)).abs() < 1e-10);
}

#[test]
fn the_tooth_friction_energy_is_in_e_loss() {
    // Loaded, pulled with 150 N: the linkage slides at 0.5 m/s, far above v_threshold, so the
    // friction is F_TOOTH tanh(50) over h - z. The teeth settled from the flank under the
    // constant 100 N.m: of its work over the deflection 1e-5 rad, half was damped and half
    // held, and they let go of the held half.
    let r = run_pulled(150.0, true, 1e-3, 0.04);
    let speed = linkage_speed(-150.0, F_TOOTH);
    let friction = F_TOOTH * (speed / 0.01).tanh().abs() * (H - Z);
    let held = 100.0 * 1e-5;
    let end = r.last();
    assert_eq!(end.mode, 0);
    assert!(
        (end.E_loss - (friction + held)).abs() < 1e-9,
        "{} vs {}",
        end.E_loss,
        friction + held
    );
    // While sliding: F_linkage is the friction and P_loss its power.
    let s = r.at(PULL_AT + 0.005);
    assert!((s.F_linkage + F_TOOTH * (speed / 0.01).tanh().abs()).abs() < 1e-9);
    // (The shafts' energy balance does not close here: the linkage's force supplies the
    // friction energy.)
    assert!(
        (s.P_loss - F_TOOTH * speed.abs()).abs() < 1e-9,
        "{}",
        s.P_loss
    );
}

#[test]
fn an_engaged_start_is_fully_engaged_in_either_direction() {
    for (direction, sign) in [(1, 1.0), (2, -1.0)] {
        let v = DogVariables {
            linkage_travel_direction: direction,
            F_S: sign * 50.0,
            ..engaged(false)
        };
        let r = run(v, 1e-3, 0.01);
        for (t, s) in &r.samples {
            assert!(s.engaged, "t {t}");
            // Pressed on the end stop: the static penetration F / k beyond g + h.
            assert!(
                (s.X - sign * (G + H + 50.0 / K * (1.0 - (-K / (B + C) * t).exp()))).abs() < 1e-9,
                "t {t}: {}",
                s.X
            );
        }
    }
}

#[test]
fn results_do_not_depend_on_the_step_size() {
    let reference = run(pushed(), 1e-4, 0.1);
    for steps in [
        uniform(1e-3, 0.1),
        uniform(0.01, 0.1),
        support::irregular(0.1),
    ] {
        let r = run_with(pushed(), &steps, |_, _| {});
        for (t, s) in &r.samples {
            let Some((_, q)) = reference
                .samples
                .iter()
                .find(|(u, _)| (u - t).abs() < 1e-12)
            else {
                continue;
            };
            assert!((s.X - q.X).abs() < 1e-9, "t {t}: {} vs {}", s.X, q.X);
            assert!((s.w - q.w).abs() < 1e-7, "t {t}: {} vs {}", s.w, q.w);
            assert!((s.dphi - q.dphi).abs() < 1e-9, "t {t}");
            assert!((s.E_loss - q.E_loss).abs() < 1e-9, "t {t}");
        }
    }
}

#[test]
fn pulling_out_under_load_does_not_depend_on_the_step_size() {
    let speed = linkage_speed(-150.0, F_TOOTH);
    let t_out = PULL_AT + (H - Z) / -speed;
    for h in [1e-4, 1e-3, 2e-3, 0.01] {
        let r = run_pulled(150.0, true, h, 0.04);
        let out = r.events_into(&["Disengaged"]);
        assert!((out[0].t - t_out).abs() < 1e-10, "h {h}: {out:?}");
        let end = r.last();
        let reference = run_pulled(150.0, true, 1e-3, 0.04);
        assert!((end.X - reference.last().X).abs() < 1e-9, "h {h}");
        assert!((end.E_loss - reference.last().E_loss).abs() < 1e-9, "h {h}");
    }
}
