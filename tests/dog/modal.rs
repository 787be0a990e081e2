//! Dynamic modal (docs/design/dog.md section 5): with a speed difference above the threshold the
//! linkage is blocked and held; it engages once the speeds are close; it disengages only below the
//! overlap band.

use super::*;
use clutch_fmu::variables::units::RAD_S_PER_RPM;

const W_THRESHOLD: f64 = 5.0 * RAD_S_PER_RPM;

/// J = 0.01 each, the hub 10 rad/s slow and driven up by 2 N.m (w' = 200 rad/s^2), and the
/// linkage pushed with 100 N from 0 (2 m/s on disengaged_viscous_coefficient = 50 N.s/m).
fn shift() -> DogVariables {
    DogVariables {
        torque_transmission_model: item::MODAL,
        w_R_start: 100.0,
        w_H_start: 90.0,
        tau_H: 2.0,
        F_S: 100.0,
        ..DogVariables::default()
    }
}

#[test]
fn blocked_and_held_until_the_speeds_are_close_then_engaged() {
    // The speeds come within the threshold at t_slow = (10 - w_th) / 200.
    let t_slow = (10.0 - W_THRESHOLD) / 200.0;
    for h in [1e-4, 1e-3, 7e-3] {
        let r = run(shift(), h, 0.1);
        let at = |to: &str| {
            r.events_into(&[to])
                .first()
                .unwrap_or_else(|| panic!("h {h}: no {to} in {:?}", r.all_events))
                .t
        };
        // The tooth tips meet at x_e = g = 3 mm after 1.5 ms of free travel (exact).
        let t_block = at("Blocked (engagement block)");
        assert!((t_block - 1.5e-3).abs() < 1e-12, "h {h}: {t_block}");
        let t_held = at("Static contact at the block");
        assert!(t_held > t_block && t_held < 0.01, "h {h}: {t_held}");
        let t_free = at("Disengaged");
        assert!((t_free - t_slow).abs() < 1e-12, "h {h}: {t_free}");
        // Released, the linkage crosses the overlap threshold (3 mm more at 2 m/s, less the
        // small press into the block) and the teeth engage; the shafts merge.
        let t_engaged = at("Engaged");
        assert!(
            (t_engaged - (t_slow + 1.5e-3)).abs() < 1e-5,
            "h {h}: {t_engaged}"
        );
        for (t, s) in &r.samples {
            if *t > t_held + 1e-9 && *t < t_slow - 1e-9 {
                // Held at the block: the linkage does not move and the block carries F_S.
                assert_eq!(s.mode, 2, "h {h}, t {t}");
                assert!((s.F_linkage - 100.0).abs() < 1e-6 * 100.0, "h {h}, t {t}");
                assert!(s.X > 0.003 && s.X < 0.003 + 2e-5, "h {h}, t {t}: X {}", s.X);
            }
            if *t < t_engaged {
                assert!(!s.engaged && s.tau == 0.0, "h {h}, t {t}");
            }
        }
        let end = r.last();
        assert!(end.engaged && end.locked && end.mode == 3 && end.w_R == end.w_H);
        // Merged at |w| just below the threshold: the loss is J_eff w^2 / 2 at that instant.
        assert!(end.E_loss > 0.0 && end.E_loss < 0.5 * 0.005 * W_THRESHOLD.powi(2));
        // The end stop holds the linkage at full engagement, 13 mm, plus F_S / k_engagement.
        assert!(
            (end.X - (0.013 + 100.0 / 1e7)).abs() < 1e-9,
            "h {h}: X {}",
            end.X
        );
    }
}

#[test]
fn disengages_only_below_the_overlap_band() {
    // Engaged, then pulled back at 0.06 s: the teeth stay engaged through the band [g, g + z]
    // and disengage when the linkage passes x_e = g.
    let r = run_with(shift(), &uniform(1e-3, 0.2), |t, v| {
        v.F_S = if t < 0.06 - 1e-12 { 100.0 } else { -100.0 };
    });
    let out = r.events_into(&["Disengaged"]);
    let last = out.last().expect("disengages");
    assert!(last.t > 0.06, "{:?}", r.all_events);
    for (t, s) in &r.samples {
        if *t > 0.06 && *t < last.t {
            assert!(s.engaged, "t {t}: engaged while X = {} >= g", s.X);
        }
    }
    assert!(r.at(0.06).X > 0.006);
    let end = r.last();
    assert!(!end.engaged && end.X < 0.003);
}

#[test]
fn momentum_and_energy_balance() {
    let v = shift();
    let r = run_with(v.clone(), &uniform(1e-3, 0.3), |t, v| {
        v.tau_R = 0.5 * (15.0 * t).sin();
        v.F_S = if t < 0.2 { 100.0 } else { -100.0 };
    });
    assert!(r.samples.iter().any(|(_, s)| s.engaged));
    check_balances(&v, &r);
}

#[test]
fn a_weaker_push_lets_the_block_move_the_linkage_back_without_chatter() {
    // Held at the block, then F_S drops from 100 to 50 N: the block pushes the linkage back
    // until it balances at 50 N, held again; the results do not depend on the step size.
    let inputs = |t: f64, v: &mut DogVariables| v.F_S = if t < 0.01 - 1e-12 { 100.0 } else { 50.0 };
    let reference = run_with(shift(), &uniform(1e-4, 0.1), inputs);
    for h in [1e-3, 1e-2] {
        // The harness fails on any chatter warning.
        let r = run_with(shift(), &uniform(h, 0.1), inputs);
        for (t, s) in &r.samples {
            let same = reference.at(*t);
            assert_eq!(s.mode, same.mode, "h {h}, t {t}");
            assert!(
                (s.X - same.X).abs() < 1e-9,
                "h {h}, t {t}: X {} vs {}",
                s.X,
                same.X
            );
        }
    }
    assert!(reference.last().engaged, "engages once the speeds match");
}

#[test]
fn teeth_partly_in_are_not_pushed_out_when_the_speeds_part() {
    // Starting 1 mm into the teeth with the speeds apart: not blocked, it waits there pushed
    // in until the speeds match, then engages.
    let mut v = shift();
    v.delta_p_start = 0.004;
    let r = run(v, 1e-3, 0.1);
    assert!(
        r.samples.iter().all(|(_, s)| s.mode != 1 && s.mode != 2),
        "{:?}",
        r.all_events
    );
    assert!(r.last().engaged);
}
