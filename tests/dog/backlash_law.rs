//! The tooth contact law alone (`physics::backlash`, docs/design/dog.md section 4):
//! docs/design/numerics.md D1 and D4.

use clutch_fmu::physics::backlash::{Backlash, Regime, Relative};

/// D4: Modelica.Mechanics.Rotational.Examples.Backlash: an inertia J = 5 on a fixed flange
/// through an ElastoBacklash (c = 20e3, d = 50, total backlash 45 deg), released at rest from
/// 90 deg. With the other side fixed the relative motion has J_eff = J and no forcing.
#[test]
fn d4_matches_the_modelica_reference() {
    let law = Backlash {
        k: 20e3,
        c: 50.0,
        b: 22.5_f64.to_radians(),
        j_eff: 5.0,
    };
    let csv = include_str!("../data/Backlash.csv");
    let mut rows = csv.lines().skip(1).map(|line| {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        (v[0], v[1])
    });
    let (t0, theta0) = rows.next().unwrap();
    // 90 deg, as the reference prints it (16 digits).
    assert!(t0 == 0.0 && (theta0 - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let mut s = Relative {
        theta: theta0,
        w: 0.0,
    };
    let mut regime = law.regime_at(s);
    assert_eq!(regime.name(), "teeth in contact");
    let (mut t, mut worst, mut first_release) = (0.0, 0.0_f64, None);
    for (t_ref, theta_ref) in rows {
        // Step to the next reference time; note where the contact first ends.
        let was_in_contact = regime.in_contact();
        let (loss, guarded) = law
            .advance(&mut regime, &mut s, 0.0, t_ref - t, ())
            .unwrap();
        assert!(guarded.is_none() && loss >= -1e-9, "t {t_ref}");
        if was_in_contact && !regime.in_contact() && first_release.is_none() {
            first_release = Some((t, t_ref));
        }
        t = t_ref;
        worst = worst.max((s.theta - theta_ref).abs());
    }
    // docs/design/numerics.md: within 2e-3 rad of the Dymola/DASSL result at tolerance 1e-6.
    assert!(worst < 2e-3, "largest difference {worst} rad");
    // The first loss of contact, 0.023659216 s, falls in the reference interval where our
    // regime left contact.
    let (before, after) = first_release.expect("the contact ends");
    assert!(
        before < 0.023_659_216 && 0.023_659_216 <= after,
        "{before} .. {after}"
    );
}

#[test]
fn d4_first_loss_of_contact_is_located() {
    // The same release, with the instant located by the exact solution.
    let law = Backlash {
        k: 20e3,
        c: 50.0,
        b: 22.5_f64.to_radians(),
        j_eff: 5.0,
    };
    let mut s = Relative {
        theta: std::f64::consts::FRAC_PI_2,
        w: 0.0,
    };
    let mut regime = law.regime_at(s);
    let (mut lo, mut hi) = (0.0, 0.05);
    // Bisect on the time at which the contact has ended, each trial from the start.
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let (mut r, mut x) = (regime, s);
        law.advance(&mut r, &mut x, 0.0, mid, ()).unwrap();
        if r.in_contact() { lo = mid } else { hi = mid }
    }
    // docs/design/numerics.md D4 prints 0.023659216 s; the reference was computed at tolerance
    // 1e-6.
    assert!((hi - 0.023_659_216).abs() < 1e-6, "{hi}");
    law.advance(&mut regime, &mut s, 0.0, hi + 1e-9, ())
        .unwrap();
    assert!(matches!(
        regime,
        Regime::Separated { .. } | Regime::FreePlay
    ));
}
