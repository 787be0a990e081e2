"""The dynamic models of the packed fmu/Dog.fmu through fmpy: DynamicWithBacklash (docs/design/numerics.md
D1, D2, D3) and DynamicModal (docs/design/dog.md section 5).

What an output row means: fmpy sets the inputs at t_k, the FMU holds them over the step and the
row at t_k+1 is the state at the end of that step (no direct feedthrough).

Tolerances
----------
The backlash model has no numerical integrator: the relative motion is the exact solution of
each contact regime (a parabola or a linear oscillator), regime changes are located to about
1e-13 s, so outputs are exact up to round-off. Where the tests read a value off the sampled
outputs the tolerance is that of the reading (stated at each check). The modal model's shafts
are integrated by DP5 at rtol 1e-6, but with constant torques their motion is polynomial and
exact; its linkage follows an exact trajectory.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from test_dog_acceptance import EVENT_TIME_TOL, EXACT, event_times, simulate
from units import RAD_PER_DEG, RAD_S_PER_RPM  # scripts/units.py (conftest.py puts scripts/ on sys.path)

BACKLASH, MODAL = 3, 4  # TorqueTransmissionModel values
LOCKED = 2  # InitialState value
B = 5.0 * RAD_PER_DEG  # half of the default delta_phi_backlash (10 deg)
J_EFF = 0.005  # J_R = J_H = 0.01 (defaults)


def run(dog, start, h, stop, **inputs):
    """A run with constant inputs (x_S at full engagement unless given)."""
    values = {"x_S": 0.013, **inputs}
    table = dog.input_table((0.0, values), (stop, values))
    return dog.simulate(start, table, h, stop)


def impact(dog, c_backlash, h, stop):
    """docs/design/numerics.md D1/D2: engaged at the positive flank, closing at 10 rad/s, no torques."""
    start = {
        "torque_transmission_model": BACKLASH,
        "initial_state": LOCKED,
        "delta_phi_start": B,
        "w_R_start": 0.0,
        "w_H_start": 10.0,
        "C_backlash": c_backlash,
    }
    return run(dog, start, h, stop)


def read_impact(r):
    """Contact duration and rebound speed from the free play after the contact: dphi there is
    linear, dphi = b + w_out (t - t_out)."""
    after = r["time"] > 2e-4
    t, dphi, w = r["time"][after], r["dphi"][after], r["w"][after]
    w_out = float(w[-1])
    assert np.allclose(w, w_out, rtol=0, atol=1e-12), "free play after the rebound"
    t_out = float(t[-1] - (dphi[-1] - B) / w_out)
    return t_out, w_out


@pytest.mark.parametrize("h", [1e-5, 1e-4, 1e-3])
def test_d1_damped_tooth_impact(dog, h):
    r = impact(dog, 100.0, h, 0.01)
    t_out, w_out = read_impact(r)
    # Exact motion: the reading is exact to round-off of dphi / w (1e-15 relative).
    assert t_out == pytest.approx(7.198710668e-5, abs=1e-13)
    assert -w_out / 10.0 == pytest.approx(0.588190793, abs=1e-9)
    # The loss is the relative kinetic energy lost: J_eff (10^2 - w_out^2) / 2.
    assert r["E_loss"][-1] == pytest.approx(0.5 * J_EFF * (100.0 - w_out**2), rel=1e-12)


def test_d1_deepest_penetration(dog):
    # Sampled every 1e-8 s: near the turning point dphi deviates from its peak by
    # eps'' dt^2 / 2 = (k eps / J_eff) dt^2 / 2 = 2e-11 rad at most.
    r = impact(dog, 100.0, 1e-8, 6e-5)
    assert float(np.max(r["dphi"])) - B == pytest.approx(1.7907671775e-4, abs=3e-11)
    # docs/design/numerics.md prints 1.790767139e-4 (a coarser computation; see physics::backlash).
    assert float(np.max(r["dphi"])) - B == pytest.approx(1.790767139e-4, abs=1e-10)


def test_d2_nearly_undamped_impact(dog):
    # C_backlash must be positive (the seed's rule): 1e-9 N.m.s/rad is undamped to 1e-11.
    r = impact(dog, 1e-9, 1e-4, 0.01)
    t_out, w_out = read_impact(r)
    assert t_out == pytest.approx(math.pi / math.sqrt(1e7 / J_EFF), abs=1e-13)
    assert t_out == pytest.approx(7.024814731e-5, abs=1e-13)
    assert -w_out / 10.0 == pytest.approx(1.0, abs=1e-10)
    assert r["E_loss"][-1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 1e-2])
def test_d3_steady_engaged_deflection(dog, h):
    start = {
        "torque_transmission_model": BACKLASH,
        "initial_state": LOCKED,
        "w_R_start": 50.0,
        "w_H_start": 50.0,
    }
    r = run(dog, start, h, 0.2, tau_R=100.0, tau_H=-100.0)
    # Settled (the contact decays in about 1 ms): 1e-5 rad beyond the negative flank, 100 N.m.
    assert r["dphi"][-1] == pytest.approx(-B - 1e-5, abs=1e-12)
    assert r["tau"][-1] == pytest.approx(100.0, abs=1e-6)
    assert r["mode"][-1] == 3 and bool(r["locked"][-1])
    # Both shafts accelerate together: (tau_R + tau_H) / J = 0.
    assert r["w_R"][-1] == pytest.approx(50.0, abs=1e-9)


@pytest.mark.parametrize("h", [1e-4, 1e-3])
def test_backlash_engagement_waits_for_alignment(dog, h):
    # Blocked on the tooth tips at 20 deg, the hub 10 rad/s faster: the gap at 60 deg (edge
    # at 55 deg) comes round after 35 deg, exactly; until then nothing is transmitted.
    start = {
        "torque_transmission_model": BACKLASH,
        "w_R_start": 100.0,
        "w_H_start": 110.0,
        "delta_phi_start": 20.0 * RAD_PER_DEG,
    }
    r = run(dog, start, h, 0.07)
    t_align = 35.0 * RAD_PER_DEG / 10.0
    before = r["time"] < t_align - h
    assert np.all(r["mode"][before] == 1) and np.all(r["tau"][before] == 0.0)
    after = r["time"] > t_align
    assert np.all(r["mode"][after] == 2)
    # Free play in the gap: dphi = 20 deg + 10 t exactly (no torque, no contact yet).
    assert np.allclose(r["dphi"], 20.0 * RAD_PER_DEG + 10.0 * r["time"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("h", [1e-4, 1e-3])
def test_modal_blocked_until_the_speeds_are_close(dog, h):
    # J = 0.01 each, the hub 10 rad/s slow and driven by 2 N.m (200 rad/s^2), F_S = 100 N:
    # the linkage meets the block at 3 mm after 1.5 ms and is held there; it is released when
    # |w| < w_threshold, at t = (10 - w_th) / 200, and the teeth engage 1.5 ms later.
    w_th = 5.0 * RAD_S_PER_RPM
    start = {"torque_transmission_model": MODAL, "w_R_start": 100.0, "w_H_start": 90.0}
    r = run(dog, start, h, 0.1, tau_H=2.0, F_S=100.0)
    t_slow = (10.0 - w_th) / 200.0
    held = (r["time"] > 0.002) & (r["time"] < t_slow - h)
    assert np.all(r["mode"][held] == 2)
    assert np.all(np.abs(r["X"][held] - r["X"][held][0]) == 0.0), "held still"
    assert np.all(~np.asarray(r["engaged"][r["time"] < t_slow], dtype=bool))
    engaged = np.asarray(r["engaged"], dtype=bool)
    t_engaged = float(r["time"][np.argmax(engaged)])
    # The first engaged sample is the end of the step that holds the engagement.
    assert t_slow + 1.4e-3 < t_engaged <= t_slow + 1.6e-3 + h
    assert bool(engaged[-1]) and r["w_R"][-1] == r["w_H"][-1]
    # Momentum: J (w_R + w_H) / 2 grows by the hub torque's impulse only.
    assert 0.01 * (r["w_R"][-1] + r["w_H"][-1]) == pytest.approx(0.01 * 190.0 + 2.0 * 0.1, rel=1e-12)


def test_modal_results_do_not_depend_on_the_step_size(dog):
    # Torques and force set every 10 ms (the same values for every H): the shafts' motion is
    # polynomial between events and the linkage exact, so the H = 1e-4 run agrees with the
    # others at their common points to round-off and the located events (1e-9).
    start = {"torque_transmission_model": MODAL, "w_R_start": 100.0, "w_H_start": 90.0}
    times = np.arange(0.0, 0.3001, 0.01)
    rows = []
    for k, t in enumerate(times):
        values = {"x_S": 0.013, "tau_H": 2.0 + math.sin(0.7 * k), "F_S": 100.0 if t < 0.2 else -100.0}
        if k:
            rows.append((t, rows[-1][1]))  # hold the previous values up to t (a jump at t)
        rows.append((t, values))
    table = dog.input_table(*rows)
    runs = {h: dog.simulate(start, table, h, 0.3) for h in (1e-4, 1e-3, 1e-2)}
    ref = runs[1e-4]
    for h in (1e-3, 1e-2):
        r = runs[h]
        idx = [int(round(t / 1e-4)) for t in r["time"]]
        for name in ("w_R", "w_H", "X"):
            assert np.allclose(r[name], ref[name][idx], rtol=1e-9, atol=1e-9), (h, name)
        assert np.array_equal(r["mode"], ref["mode"][idx]), h
    # Disengaged, held at the block (the blocked phase before it lasts 37 us, between
    # samples), engaged, and disengaged again after the pull.
    assert set(ref["mode"]) >= {0, 2, 3}
    assert ref["mode"][-1] == 0


# DynamicWithBacklash with the conserving-port linkage (docs/design/dog.md sections 4 and 6). Its linkage
# follows the exact solution of its force balance while the teeth carry no torque; while they
# are latched it is integrated by DP5 at rtol 1e-6 with the travel's absolute tolerance
# 1e-3 rtol (g + h) = 1.3e-11 m. In these cases the latched linkage moves at a constant speed
# (steady contact torque) or rests, which DP5 reproduces exactly, so the located times are
# exact to their location (about 1e-13 s) and checked to EVENT_TIME_TOL.
BACKLASH_PORT = {"torque_transmission_model": BACKLASH, "shift_linkage_model": 2}
G, HT, Z = 0.003, 0.01, 0.003  # clearance, tooth height, overlap threshold (defaults), m
B_LINK, K_STOP, C_STOP = 100.0, 1e6, 1000.0  # linkage viscous coefficient, stop k and c
F_TOOTH = 0.05 * 100.0 / 0.05  # tooth friction at 100 N.m: mu |tau| / teeth_mean_radius, N


@pytest.mark.parametrize("h", [1e-4, 1e-3, 7e-3])
def test_backlash_port_held_at_the_teeth_until_they_align(dog, h):
    # Pushed with 100 N from 0 (free at 1 m/s, at the teeth at 3 ms) onto teeth on their tips
    # at 20 deg, the hub 10 rad/s faster: the blocking stop holds the linkage, its penetration
    # relaxing to F / k at k / (b + c), until the gap edge at 55 deg comes round; then the
    # linkage travels the rest of z at 1 m/s and the teeth latch.
    start = {**BACKLASH_PORT, "w_R_start": 100.0, "w_H_start": 110.0, "delta_phi_start": 20.0 * RAD_PER_DEG}
    log = []
    r, _ = simulate(dog, start, [(0.0, {"F_S": 100.0}), (0.1, {"F_S": 100.0})], h, 0.1, log=log)
    t_meet, t_align = G / 1.0, 35.0 * RAD_PER_DEG / 10.0

    def penetration(t):
        return 100.0 / K_STOP * -np.expm1(-K_STOP / (B_LINK + C_STOP) * (t - t_meet))

    held = (r["time"] > t_meet + 1e-9) & (r["time"] < t_align - 1e-9)
    assert np.all(r["mode"][held] == 1) and np.all(r["tau"][held] == 0.0)
    # Exact up to the located contact time (1e-13 s at 1 m/s).
    assert np.allclose(r["X"][held], G + penetration(r["time"][held]), rtol=0, atol=1e-12)
    assert event_times(log, "blocking stop lowered (engagement allowed)")[0] == pytest.approx(t_align, abs=EVENT_TIME_TOL)
    t_engaged = t_align + (Z - penetration(t_align)) / 1.0
    assert event_times(log, "teeth in free play")[0] == pytest.approx(t_engaged, abs=EVENT_TIME_TOL)
    assert np.all(np.asarray(r["engaged"][r["time"] > t_engaged + 1e-9], dtype=bool))


def linkage_speed(f, f_tooth):
    """The root of b v + f_tooth tanh(v / v_threshold) = f (docs/design/dog.md section 6, free linkage)."""
    return brentq(lambda v: B_LINK * v + f_tooth * math.tanh(v / 0.01) - f, -1e3, 1e3, xtol=1e-15, rtol=1e-15)


@pytest.mark.parametrize("h", [1e-3, 3e-3])
def test_backlash_port_disengaging_under_load_needs_a_larger_force(dog, h):
    # Engaged at full overlap, pulled back from 10 ms. Loaded (tau_H = 200 N.m, both shafts
    # accelerating together), the teeth settle on the positive flank carrying 100 N.m long
    # before the pull, and the tooth friction F_TOOTH opposes the linkage: it leaves the overlap
    # threshold after (h - z) / |v| at the speed of the balance with friction.
    t_pull, stop = 0.01, 0.06
    out = {}
    for load in (0.0, 200.0):
        for pull in (80.0, 150.0):
            start = {**BACKLASH_PORT, "initial_state": LOCKED, "w_R_start": 50.0, "w_H_start": 50.0,
                     "delta_phi_start": B if load else 0.0}
            before, after = {"tau_H": load, "F_S": 0.0}, {"tau_H": load, "F_S": -pull}
            rows = [(0.0, before), (t_pull, before), (t_pull, after), (stop, after)]
            log = []
            r, _ = simulate(dog, start, rows, h, stop, log=log)
            t_out = t_pull + (HT - Z) / -linkage_speed(-pull, F_TOOTH if load else 0.0)
            times = event_times(log, "Disengaged")
            if t_out < stop:
                assert times[0] == pytest.approx(t_out, abs=EVENT_TIME_TOL), (load, pull)
                assert r["mode"][-1] == 0
            else:
                assert not times and r["mode"][-1] == 3, (load, pull)
            out[load, pull] = (times[0] if times else None, r)
    # 80 N frees the unloaded teeth after 8.75 ms of travel at 0.8 m/s but not the loaded ones
    # (below the friction force the linkage creeps at about 1 cm/s); 150 N takes three times
    # as long under load (0.5 against 1.5 m/s).
    assert out[0.0, 80.0][0] is not None and out[200.0, 80.0][0] is None
    assert out[200.0, 150.0][0] - t_pull == pytest.approx(3.0 * (out[0.0, 150.0][0] - t_pull), abs=3 * EVENT_TIME_TOL)
    # E_loss of the loaded 150 N pull: the settling on the flank damped half the work of the
    # 100 N.m over the deflection 1e-5 rad and held the other half, which is lost when the
    # teeth let go; the friction dissipated F_TOOTH tanh(|v| / v_threshold) over h - z.
    r = out[200.0, 150.0][1]
    friction = F_TOOTH * math.tanh(0.5 / 0.01) * (HT - Z)
    assert r["E_loss"][-1] == pytest.approx(friction + 100.0 * 1e-5, abs=EXACT)
