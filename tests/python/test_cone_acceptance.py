"""Acceptance cases F1, F2, F4, F5 and F6 of docs/design/numerics.md on the packed fmu/Cone.fmu.

Every case is simulated with fmpy.simulate_fmu (co-simulation, output interval = communication
step size H) at several H, including step sizes that do not divide the event times or the stop
time (fmpy then shortens the last step to land on stop_time). Expected values are the analytic
solutions of docs/design/cone.md sections 1-3; the numbers printed in the acceptance table are checked as well, to
the precision they are printed with.

What an output row means: fmpy sets the inputs (interpolated in the input table at t_k) before
the doStep from t_k to t_k+1 and records the outputs after it, so the row at t_k+1 is the state
at the end of that step, computed with the inputs held at their t_k values. The row at t = 0 is
the state after initialization.

Tolerances
----------
RTOL_EXACT / ATOL_EXACT = 1e-9: with Fixed friction, c_visc = 0 and inputs constant over each
step, the accelerations are piecewise constant, so the exact solution is a polynomial of degree
<= 2 in t (speeds linear; angles and E_loss quadratic), which the FMU follows in closed form
(docs/design/numerics.md, "Exact pieces"; Dormand-Prince 5(4) and its dense output would
reproduce it exactly too). What remains is round-off (about 1e-16 relative per step, at most 1e4
steps here: below 1e-12) and the error of the located event time (about 1e-13 s; times an
acceleration jump of at most 1100 rad/s^2 that is about 1e-10 rad/s, less for angles and
energies). 1e-9 leaves a margin of 10 or more over these and is 1000 times tighter than the
spec's default 1e-6, so any truncation error of the integrator would show.
Event times derived from the outputs are checked to 1e-9 s (the design's F1 tolerance).
Spec-table values are compared with an absolute tolerance of one unit of the last printed digit.
With c_visc > 0 the motion is exponential and the integrator's own tolerance (rtol 1e-6) applies:
those comparisons use the default tolerance 1e-6 relative to the size of the quantity.
"""

import csv
import math
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest

RTOL_EXACT = 1e-9
ATOL_EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
RTOL_INTEGRATOR = 1e-6

# alpha = 90 deg, d_i = 0, d_o = 3 m: r_eff = (d_o^3 - d_i^3) / (3 sin(alpha) (d_o^2 - d_i^2)) = 1 m,
# so every friction torque equals mu * N.
UNIT_RADIUS = dict(alpha=math.pi / 2, d_i=0.0, d_o=3.0)
J_B, J_F = 0.05, 0.2
J = J_B + J_F
LOCKED, UNLOCKED = 2, 1  # InitialState enumeration values
FIXED = 1  # FrictionModel enumeration value


def assert_close(actual, expected, rtol=RTOL_EXACT, atol=ATOL_EXACT, what=""):
    actual = np.asarray(actual, dtype=float)
    expected = np.broadcast_to(np.asarray(expected, dtype=float), actual.shape)
    err = np.abs(actual - expected)
    bound = atol + rtol * np.abs(expected)
    bad = np.nonzero(err > bound)[0] if actual.ndim else ([0] if err > bound else [])
    if len(bad):
        i = bad[0]
        a = actual.flat[i]
        e = expected.flat[i]
        raise AssertionError(
            f"{what}: {len(bad)} value(s) out of tolerance (rtol={rtol}, atol={atol}); "
            f"first at index {i}: actual {a!r}, expected {e!r}, error {abs(a - e):.3e}; "
            f"max error {np.max(err):.3e}"
        )


def held_inputs(table, t):
    """Input values fmpy holds over the steps starting at the times t.

    Linear interpolation in the table, held before the first and after the last row; at an
    input event (a repeated time) fmpy applies the value after the event, also at points within
    math.isclose (rel_tol 1e-9) of the event time, which is what is done here too.
    """
    tt = table["time"]
    t = np.array(t, dtype=float)
    for te in tt[:-1][np.diff(tt) == 0]:
        t[np.isclose(t, te, rtol=1e-9, atol=0.0)] = te
    j = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 1)  # last row with time <= t
    j1 = np.minimum(j + 1, len(tt) - 1)
    span = tt[j1] - tt[j]
    frac = np.clip(np.where(span > 0, (t - tt[j]) / np.where(span > 0, span, 1.0), 0.0), 0.0, 1.0)
    return {name: table[name][j] + frac * (table[name][j1] - table[name][j]) for name in table.dtype.names[1:]}


def first_index(mask):
    idx = np.nonzero(mask)[0]
    return int(idx[0]) if len(idx) else None


def irregular_event_table(values, stop_time, seed):
    """Constant inputs, with dummy input events (repeated times, same values) at irregular times.

    fmpy ends a doStep at every input event (the FMU can handle variable communication step
    sizes), so the run is cut into an irregular sequence of communication steps, in addition to
    the regular points of output_interval.
    """
    h_max = stop_time / 50
    h_min = h_max / 100
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(h_min, h_max, size=int(2 * stop_time / h_min)))
    times = times[times < stop_time - h_max]
    rows = [(0.0, values)]
    for t in times:
        rows += [(t, values), (t, values)]
    rows.append((stop_time, values))
    return rows


# ---------------------------------------------------------------------------------------------
# F1 engagement

F1_PARAMS = dict(
    UNIT_RADIUS, J_B=J_B, J_F=J_F, w_B_start=100.0, w_F_start=0.0,
    mu_kinetic=0.2, mu_static=0.25, friction_model=FIXED, initial_state=UNLOCKED,
)
F1_INPUTS = dict(tau_B=5.0, tau_F=-2.0, N=100.0)

# Analytic solution. Slipping- (w < 0): tau = +tau_K = 20 on F, so
#   w_B' = (5 - 20) / 0.05 = -300,  w_F' = (-2 + 20) / 0.2 = 90,  w' = 390,
# w = -100 + 390 t reaches 0 at t_L = 100/390. tau_req = (J_F tau_B - J_B tau_F)/J = 4.4 <= tau_S = 25,
# so it locks; then both accelerate at (5 - 2)/J = 12 rad/s^2.
F1_TL = 100.0 / 390.0
F1_WL = 100.0 - 300.0 * F1_TL


def f1_exact(t):
    t = np.asarray(t, dtype=float)
    s = t - F1_TL
    pre = t < F1_TL
    phi_B_L = 100 * F1_TL - 150 * F1_TL**2
    phi_F_L = 45 * F1_TL**2
    return dict(
        pre=pre,
        w_B=np.where(pre, 100 - 300 * t, F1_WL + 12 * s),
        w_F=np.where(pre, 90 * t, F1_WL + 12 * s),
        w=np.where(pre, -100 + 390 * t, 0.0),
        phi_B=np.where(pre, 100 * t - 150 * t**2, phi_B_L + F1_WL * s + 6 * s**2),
        phi_F=np.where(pre, 45 * t**2, phi_F_L + F1_WL * s + 6 * s**2),
        # P_loss = tau_K |w| = 20 (100 - 390 t); E_loss its integral, constant after lock
        P_loss=np.where(pre, 20 * (100 - 390 * t), 0.0),
        E_loss=np.where(pre, 20 * (100 * t - 195 * t**2), 1000 * F1_TL),
        tau=np.where(pre, 20.0, 4.4),
        mode=np.where(pre, -1, 0),
    )


def test_f1_analytic_solution_matches_spec_table():
    # The spec table's numbers, to the digits printed there.
    assert abs(F1_TL - 0.256410256410) < 1e-12
    assert abs(F1_WL - 23.076923076923) < 1e-12
    assert abs(1000 * F1_TL - 256.410256410) < 1e-9
    assert abs(f1_exact(1.0)["w_B"] - 32.000000000) < 1e-9
    assert abs((J_F * 5.0 - J_B * -2.0) / J - 4.4) < 1e-15


@pytest.mark.parametrize("H", [1e-4, 1e-3, 1e-2, 7e-3, 3e-2])
def test_f1_engagement(cone, H):
    table = cone.input_table((0.0, F1_INPUTS))
    r = cone.simulate(F1_PARAMS, table, H, 1.0)
    t = r["time"]
    ex = f1_exact(t)
    assert math.isclose(t[-1], 1.0, abs_tol=1e-12)
    assert not np.any(np.isclose(t, F1_TL, rtol=0, atol=1e-6)), "H must not put a point on the lock time"

    for name in ("w_B", "w_F", "w", "phi_B", "phi_F", "E_loss", "P_loss", "tau"):
        assert_close(r[name], ex[name], what=f"F1 H={H} {name}")
    assert_close(r["tau_K"], 20.0, what="tau_K")
    assert_close(r["tau_S"], 25.0, what="tau_S")
    assert_close(r["F_N"], 100.0, what="F_N")
    assert np.all(r["engaged"])
    np.testing.assert_array_equal(r["mode"], ex["mode"])
    # locked first reads True at the first communication point after t_L, and stays True
    np.testing.assert_array_equal(r["locked"], ~ex["pre"])
    k = first_index(r["locked"])
    assert t[k - 1] < F1_TL < t[k]

    # Lock time and lock speed derived from the outputs after the lock:
    #   w_B(t) = 100 - 300 t_L + 12 (t - t_L)  ->  t_L = (100 + 12 t - w_B) / 312
    #   w_F(t) = 90 t_L + 12 (t - t_L)         ->  t_L = (w_F - 12 t) / 78
    post = ~ex["pre"]
    tl_from_wB = (100 + 12 * t[post] - r["w_B"][post]) / 312
    tl_from_wF = (r["w_F"][post] - 12 * t[post]) / 78
    assert_close(tl_from_wB, 0.256410256410, rtol=0, atol=EVENT_TIME_TOL, what="t_L from w_B")
    assert_close(tl_from_wF, 0.256410256410, rtol=0, atol=EVENT_TIME_TOL, what="t_L from w_F")
    w_lock = r["w_B"][post] - 12 * (t[post] - tl_from_wB)
    assert_close(w_lock, 23.076923076923, rtol=1e-9, atol=1e-12, what="speed at lock")

    # spec table values, to their printed digits
    assert_close(r["E_loss"][post], 256.410256410, rtol=0, atol=1e-9, what="E_loss after lock")
    assert_close(r["tau"][post], 4.4, rtol=1e-12, atol=0, what="tau after lock")
    assert abs(r["w_B"][-1] - 32.000000000) <= 1e-9
    assert abs(r["w_F"][-1] - 32.000000000) <= 1e-9


# ---------------------------------------------------------------------------------------------
# F2 stays locked

F2_PARAMS = dict(F1_PARAMS, w_B_start=0.0, w_F_start=0.0, initial_state=LOCKED)


@pytest.mark.parametrize("H", [1e-4, 1e-3, 7e-3, 3e-2])
def test_f2_stays_locked(cone, H):
    # tau_req = 4.4 <= tau_S = 25 at all times: no event; (J_B + J_F) w' = 3 -> w = 12 t.
    # No event and no truncation error, only round-off: 1e-12 relative to max(1, |value|)
    # (the design's "exactly (1e-12)"; 1e4 steps of round-off stay below 3e-13 relative).
    r = cone.simulate(F2_PARAMS, cone.input_table((0.0, F1_INPUTS)), H, 1.0)
    t = r["time"]
    assert math.isclose(t[-1], 1.0, abs_tol=1e-12)
    assert_close(r["w_B"], 12 * t, rtol=1e-12, atol=1e-12, what="w_B")
    assert_close(r["w_F"], 12 * t, rtol=1e-12, atol=1e-12, what="w_F")
    assert_close(r["phi_B"], 6 * t**2, rtol=1e-12, atol=1e-12, what="phi_B")
    assert_close(r["phi_F"], 6 * t**2, rtol=1e-12, atol=1e-12, what="phi_F")
    assert np.all(r["w"] == 0.0)
    assert np.all(r["locked"])
    assert np.all(r["mode"] == 0)
    assert_close(r["tau"], 4.4, rtol=1e-12, atol=0, what="tau")
    assert np.all(r["E_loss"] == 0.0)
    assert np.all(r["P_loss"] == 0.0)


# ---------------------------------------------------------------------------------------------
# F4 unlock by input ramp

F4_PARAMS = dict(F2_PARAMS, mu_static=0.25, mu_kinetic=0.2)  # N = 120: tau_S = 30, tau_K = 24
F4_STOP = 0.6


@pytest.mark.parametrize("H", [7e-4, 2e-3, 7e-3, 1e-2, 3e-2])
def test_f4_unlock_by_input_ramp(cone, H):
    table = cone.input_table((0.0, dict(tau_B=0.0, N=120.0)), (F4_STOP, dict(tau_B=100.0 * F4_STOP, N=120.0)))
    r = cone.simulate(F4_PARAMS, table, H, F4_STOP)
    t = r["time"]
    u = held_inputs(table, t[:-1])["tau_B"]  # tau_B held over step n (from t[n] to t[n+1])
    assert_close(r["tau_S"], 30.0, rtol=1e-12, atol=0, what="tau_S")

    # tau_req = (J_F tau_B - J_B tau_F) / J = 0.8 tau_B. The first sampled input that exceeds
    # tau_S = 30 is the one at t_k, the first point with 80 t_k > 30 (t_k > 0.375 strictly). The
    # step sizes are chosen so that no point is near the tie 0.375 (asserted here).
    assert np.min(np.abs(0.8 * 100 * t - 30.0)) > 1e-6, "H puts a point on the tie t = 0.375"
    k = first_index(0.8 * u > 30.0)
    assert t[k - 1] < 0.375 < t[k]
    # The FMU re-decides the mode with the new input at the start of the step from t_k, and the
    # row at t_k (end of the previous step, input 100 t_k-1) still shows the locked state. So
    # `locked` first reads False at t_k+1, and the slip there is the first step's worth.
    expected_locked = np.arange(len(t)) <= k
    np.testing.assert_array_equal(r["locked"], expected_locked)
    np.testing.assert_array_equal(r["mode"], np.where(expected_locked, 0, -1))  # F lags: Slipping-

    # Reference: step-by-step exact solution with the sampled-and-held input. Locked:
    # (J_B + J_F) w' = tau_B. Slipping- (w < 0, tau = +tau_K = 24 on F):
    # w_B' = (tau_B - 24) / J_B, w_F' = 24 / J_F; w' = 120 - 20 (tau_B - 24) < 0 for tau_B > 30,
    # so it cannot relock before F4_STOP.
    w_B = np.zeros_like(t)
    w_F = np.zeros_like(t)
    tau = np.zeros_like(t)
    for n in range(len(t) - 1):
        h = t[n + 1] - t[n]
        if n < k:
            w_B[n + 1] = w_F[n + 1] = w_B[n] + u[n] / J * h
            tau[n + 1] = 0.8 * u[n]
        else:
            w_B[n + 1] = w_B[n] + (u[n] - 24.0) / J_B * h
            w_F[n + 1] = w_F[n] + 24.0 / J_F * h
            tau[n + 1] = 24.0
    assert_close(r["w_B"], w_B, what="w_B")
    assert_close(r["w_F"], w_F, what="w_F")
    assert_close(r["w"], w_F - w_B, what="w")
    assert_close(r["tau"][1:], tau[1:], what="tau")
    assert r["w"][k + 1] < 0


# ---------------------------------------------------------------------------------------------
# F5 reversal without dwell

F5_PARAMS = dict(
    UNIT_RADIUS, J_B=J_B, J_F=J_F, w_B_start=10.0, w_F_start=0.0,
    mu_kinetic=0.05, mu_static=0.06, friction_model=FIXED, initial_state=UNLOCKED,
)
F5_INPUTS = dict(tau_B=-50.0, tau_F=0.0, N=100.0)
# Slipping- (w < 0, tau = +5): w_B' = -55/0.05 = -1100, w_F' = 5/0.2 = 25, w' = 1125 -> w = 0 at
# t0 = 10/1125 with w_B = w_F = 10 - 1100 t0 = 2/9. tau_req = 0.8 (-50) = -40, |tau_req| > 6: no
# lock, Slipping+ (tau = -5): w_B' = -45/0.05 = -900, w_F' = -25, w' = +875.
F5_T0 = 10.0 / 1125.0
F5_WC = 10.0 - 1100.0 * F5_T0


def f5_exact(t):
    t = np.asarray(t, dtype=float)
    s = t - F5_T0
    pre = t < F5_T0
    return dict(
        pre=pre,
        w_B=np.where(pre, 10 - 1100 * t, F5_WC - 900 * s),
        w_F=np.where(pre, 25 * t, F5_WC - 25 * s),
        w=np.where(pre, -10 + 1125 * t, 875 * s),
        phi_B=np.where(pre, 10 * t - 550 * t**2, 10 * F5_T0 - 550 * F5_T0**2 + F5_WC * s - 450 * s**2),
        phi_F=np.where(pre, 12.5 * t**2, 12.5 * F5_T0**2 + F5_WC * s - 12.5 * s**2),
        E_loss=np.where(pre, 5 * (10 * t - 562.5 * t**2), 25 * F5_T0 + 5 * 437.5 * s**2),
        tau=np.where(pre, 5.0, -5.0),
        mode=np.where(pre, -1, 1),
    )


def test_f5_analytic_solution_matches_spec_table():
    assert abs(F5_T0 - 8.888888889e-3) < 1e-12
    assert abs(F5_WC - 0.222222222222) < 1e-12
    ex = f5_exact(0.02)
    assert abs(ex["w_B"] - -9.777777778) < 1e-9
    assert abs(ex["w_F"] - -0.055555556) < 1e-9


@pytest.mark.parametrize("H", [1e-4, 1e-3, 2e-3, 7e-3])
def test_f5_reversal_without_dwell(cone, H):
    r = cone.simulate(F5_PARAMS, cone.input_table((0.0, F5_INPUTS)), H, 0.02)
    t = r["time"]
    ex = f5_exact(t)
    assert math.isclose(t[-1], 0.02, abs_tol=1e-15)
    assert not np.any(np.isclose(t, F5_T0, rtol=0, atol=1e-6))
    for name in ("w_B", "w_F", "w", "phi_B", "phi_F", "E_loss", "tau"):
        assert_close(r[name], ex[name], what=f"F5 H={H} {name}")
    np.testing.assert_array_equal(r["mode"], ex["mode"])
    assert not np.any(r["locked"])

    # crossing time and speed derived from the outputs after the reversal:
    # w(t) = 875 (t - t0); w_B(t) = 10 - 1100 t0 - 900 (t - t0) -> t0 = (10 - 900 t - w_B) / 200
    post = ~ex["pre"]
    assert np.count_nonzero(post) >= 2
    t0_from_w = t[post] - r["w"][post] / 875
    t0_from_wB = (10 - 900 * t[post] - r["w_B"][post]) / 200
    assert_close(t0_from_w, 8.888888889e-3, rtol=0, atol=EVENT_TIME_TOL, what="t0 from w")
    assert_close(t0_from_wB, 8.888888889e-3, rtol=0, atol=EVENT_TIME_TOL, what="t0 from w_B")
    w_cross = r["w_B"][post] + 900 * (t[post] - t0_from_wB)
    assert_close(w_cross, 0.222222222222, rtol=0, atol=1e-9, what="speed at the crossing")
    # spec values at t = 0.02 (printed to 1e-9)
    assert abs(r["w_B"][-1] - -9.777777778) <= 1e-9
    assert abs(r["w_F"][-1] - -0.055555556) <= 1e-9


# ---------------------------------------------------------------------------------------------
# Viscous drag: c_visc > 0 with constant inputs has an analytic solution too

VISC_C = 0.05
VISC_PARAMS = dict(F1_PARAMS, c_visc=VISC_C)
# Slipping- : tau = 20 - c w, and w' = tau_F/J_F - tau_B/J_B + tau (1/J_F + 1/J_B) = 390 - 25 c w,
# so w = B - A exp(-kt) with k = 25 c, B = 390/k, A = B + 100; lock at A exp(-k t_L) = B.
# Momentum: J_B w_B + J_F w_F = L0 + 3 t with L0 = 5 at all times.
VISC_K = 25 * VISC_C
VISC_B = 390 / VISC_K
VISC_A = VISC_B + 100
VISC_TL = math.log(VISC_A / VISC_B) / VISC_K
# E_loss = integral over [0, t_L] of 20 |w| + c w^2
VISC_E = 20 * ((VISC_A - VISC_B) / VISC_K - VISC_B * VISC_TL) + VISC_C * (
    VISC_B**2 * VISC_TL
    - 2 * VISC_B * (VISC_A - VISC_B) / VISC_K
    + (VISC_A**2 - VISC_B**2) / (2 * VISC_K)
)


def visc_exact(t):
    t = np.asarray(t, dtype=float)
    pre = t < VISC_TL
    L = 5.0 + 3.0 * t
    w = np.where(pre, VISC_B - VISC_A * np.exp(-VISC_K * t), 0.0)
    return dict(pre=pre, w=w, w_B=(L - J_F * w) / J, w_F=(L + J_B * w) / J,
                tau=np.where(pre, 20 - VISC_C * w, 4.4))


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_viscous_drag_constant_inputs(cone, H):
    r = cone.simulate(VISC_PARAMS, cone.input_table((0.0, F1_INPUTS)), H, 1.0)
    t = r["time"]
    ex = visc_exact(t)
    # integrator tolerance (rtol 1e-6) relative to the size of each quantity
    for name, scale in (("w_B", 100.0), ("w_F", 100.0), ("w", 100.0), ("tau", 20.0)):
        assert_close(r[name], ex[name], rtol=0, atol=RTOL_INTEGRATOR * scale, what=f"visc H={H} {name}")
    np.testing.assert_array_equal(r["locked"], ~ex["pre"])
    assert_close(r["E_loss"][-1], VISC_E, rtol=RTOL_INTEGRATOR, atol=0, what="visc E_loss")


# ---------------------------------------------------------------------------------------------
# F6 invariants

def check_invariants(r, table, params, what):
    """Momentum and energy balance (docs/design/cone.md section 8) at every communication point.

    Inputs are constant over each step, so integral(tau_B + tau_F) dt = sum (tau_B,k + tau_F,k) h_k
    and integral(tau_B w_B + tau_F w_F) dt = sum tau_B,k (phi_B,k+1 - phi_B,k) + tau_F,k (...)
    exactly, from the outputs. The residuals are taken relative to the size of the terms (L0
    plus the accumulated |torque impulse|; KE(0) plus the accumulated |input work| plus E_loss),
    which bound every term of each balance.
    """
    jb, jf = params["J_B"], params["J_F"]
    t = r["time"]
    u = held_inputs(table, t[:-1])
    h = np.diff(t)
    cum = lambda x: np.concatenate([[0.0], np.cumsum(x)])

    L = jb * r["w_B"] + jf * r["w_F"]
    impulse = cum((u["tau_B"] + u["tau_F"]) * h)
    momentum_scale = abs(L[0]) + cum((np.abs(u["tau_B"]) + np.abs(u["tau_F"])) * h)
    momentum_residual = (L - L[0] - impulse) / momentum_scale
    i = int(np.argmax(np.abs(momentum_residual)))
    assert abs(momentum_residual[i]) <= 1e-9, (
        f"{what}: momentum residual {momentum_residual[i]:.3e} (relative) at t = {t[i]}")

    KE = 0.5 * jb * r["w_B"] ** 2 + 0.5 * jf * r["w_F"] ** 2
    dW_B = u["tau_B"] * np.diff(r["phi_B"])
    dW_F = u["tau_F"] * np.diff(r["phi_F"])
    work = cum(dW_B + dW_F)
    energy_scale = KE[0] + cum(np.abs(dW_B) + np.abs(dW_F)) + np.abs(r["E_loss"])
    energy_residual = (KE - KE[0] - work + r["E_loss"]) / energy_scale
    i = int(np.argmax(np.abs(energy_residual)))
    assert abs(energy_residual[i]) <= 1e-6, (
        f"{what}: energy balance residual {energy_residual[i]:.3e} (relative) at t = {t[i]}")
    assert np.all(np.diff(r["E_loss"]) >= -1e-12 * np.abs(r["E_loss"][1:])), f"{what}: E_loss decreases"


# A run with viscous drag and torques that change in time: torque steps (input events) and
# ramps, the normal force dropped to 0 and reapplied. It slips, locks, unlocks (ramped tau_B
# gives tau_req > tau_S), slips with N = 0 (viscous drag only), re-engages and locks again.
F6_VISC_PARAMS = dict(F1_PARAMS, w_F_start=-20.0, c_visc=0.05)
F6_VISC_ROWS = [
    (0.0, dict(tau_B=5.0, tau_F=-2.0, N=100.0)),
    (0.3, dict(tau_B=5.0, tau_F=-2.0, N=100.0)),
    (0.3, dict(tau_B=20.0, tau_F=-2.0, N=100.0)),
    (0.6, dict(tau_B=40.0, tau_F=3.0, N=100.0)),
    (0.6, dict(tau_B=40.0, tau_F=3.0, N=0.0)),
    (0.75, dict(tau_B=40.0, tau_F=3.0, N=0.0)),
    (0.75, dict(tau_B=-10.0, tau_F=3.0, N=150.0)),
    (1.2, dict(tau_B=-10.0, tau_F=-8.0, N=150.0)),
]

F6_RUNS = [
    ("F1", F1_PARAMS, [(0.0, F1_INPUTS)], 1.0, [1e-4, 7e-3, 3e-2]),
    ("F5", F5_PARAMS, [(0.0, F5_INPUTS)], 0.05, [1e-4, 1e-3, 7e-3]),
    ("visc", F6_VISC_PARAMS, F6_VISC_ROWS, 1.2, [1e-4, 1e-3, 7e-3, 3e-2]),
]


@pytest.mark.parametrize(
    "name,params,rows,stop,H",
    [(n, p, rows, stop, H) for n, p, rows, stop, hs in F6_RUNS for H in hs],
    ids=[f"{n}-H{H:g}" for n, _, _, _, hs in F6_RUNS for H in hs],
)
def test_f6_invariants(cone, name, params, rows, stop, H):
    table = cone.input_table(*rows)
    r = cone.simulate(params, table, H, stop)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-12)
    check_invariants(r, table, params, f"{name} H={H}")
    if name == "visc":
        # make sure the run exercises what it is meant to: lock, unlock, disengaged slip, relock
        transitions = [(int(a), int(b)) for a, b in zip(r["mode"][:-1], r["mode"][1:]) if a != b]
        assert transitions == [(-1, 0), (0, -1), (-1, 0)], transitions
        assert not np.all(r["engaged"])
        assert np.any(np.diff(r["E_loss"]) > 0)


# ---------------------------------------------------------------------------------------------
# Step-size independence: with constant inputs, the cut into communication steps must not matter

def common_rows(t_ref, t):
    """Indices (i_ref, i) of the times that both grids contain."""
    i = np.clip(np.searchsorted(t, t_ref), 1, len(t) - 1)
    i = np.where(np.abs(t[i - 1] - t_ref) < np.abs(t[i] - t_ref), i - 1, i)  # nearest
    match = np.abs(t[i] - t_ref) <= 1e-12
    return np.nonzero(match)[0], i[match]


@pytest.mark.parametrize(
    "name,params,inputs,stop,rtol,atol",
    [
        # exact cases (piecewise-constant accelerations): 1e-9 as above
        ("F1", F1_PARAMS, F1_INPUTS, 1.0, RTOL_EXACT, ATOL_EXACT),
        ("F5", F5_PARAMS, F5_INPUTS, 0.09, RTOL_EXACT, ATOL_EXACT),
        # exponential motion: the integrator tolerance
        ("visc", VISC_PARAMS, F1_INPUTS, 1.0, RTOL_INTEGRATOR, RTOL_INTEGRATOR * 100),
    ],
)
def test_step_size_independence(cone, name, params, inputs, stop, rtol, atol):
    runs = {}
    for H in (1e-4, 1e-3, 1e-2, 3e-2):
        runs[f"H={H:g}"] = cone.simulate(params, cone.input_table((0.0, inputs)), H, stop)
    # an irregular sequence of steps between stop/5000 and stop/50, plus the points of 0.03
    irregular = cone.simulate(params, cone.input_table(*irregular_event_table(inputs, stop, seed=7)), 3e-2, stop)
    steps = np.diff(irregular["time"])
    assert len(steps) > 30 and np.ptp(steps) > stop / 200, "the irregular run is not irregular"
    runs["irregular"] = irregular

    ref = runs["H=0.0001"]
    for label, r in runs.items():
        if r is ref:
            continue
        i_ref, i = common_rows(ref["time"], r["time"])
        assert len(i) >= 3, f"{label}: too few common points"
        for var in ("w_B", "w_F", "w", "phi_B", "phi_F", "tau", "E_loss"):
            assert_close(r[var][i], ref[var][i_ref], rtol=rtol, atol=atol, what=f"{name} {label} vs H=1e-4: {var}")
        np.testing.assert_array_equal(r["mode"][i], ref["mode"][i_ref], err_msg=f"{name} {label}: mode")
        np.testing.assert_array_equal(r["locked"][i], ref["locked"][i_ref], err_msg=f"{name} {label}: locked")


# ---------------------------------------------------------------------------------------------
# The default FMU, nothing set: `fmpy simulate` shows slip then lock

def read_result_csv(path):
    """fmpy's CSV (booleans written as True/False, which fmpy.util.read_csv cannot read back)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    columns = {}
    for j, name in enumerate(rows[0]):
        cells = [row[j] for row in rows[1:]]
        if cells[0] in ("True", "False"):
            columns[name] = np.array([c == "True" for c in cells])
        else:
            columns[name] = np.array([float(c) for c in cells])
    return columns


def test_default_experiment_slips_then_locks(cone_fmu_path, tmp_path):
    md = fmpy.read_model_description(str(cone_fmu_path))
    start = {v.name: v.start for v in md.modelVariables if v.start is not None}
    # The closed form below needs no external torques and no viscous drag: check the defaults.
    assert float(start["tau_B"]) == 0.0 and float(start["tau_F"]) == 0.0
    assert float(start["c_visc"]) == 0.0
    assert float(start["N"]) >= float(start["F_threshold"]) and float(start["N"]) > 0
    jb, jf = float(start["J_B"]), float(start["J_F"])
    wb0, wf0 = float(start["w_B_start"]), float(start["w_F_start"])
    assert wb0 > wf0  # so the slip w = w_F - w_B starts negative: mode -1

    csv_file = tmp_path / "cone_default.csv"
    fmpy_cli = Path(sys.executable).with_name("fmpy")
    proc = subprocess.run(
        [str(fmpy_cli), "simulate", str(cone_fmu_path), "--output-file", str(csv_file)],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    r = read_result_csv(csv_file)
    assert math.isclose(r["time"][-1], float(md.defaultExperiment.stopTime), abs_tol=1e-12)

    assert not r["locked"][0] and r["locked"][-1]
    assert r["mode"][0] == -1 and r["mode"][-1] == 0
    # one transition only, from slipping to locked
    k = first_index(r["locked"])
    assert np.all(~r["locked"][:k]) and np.all(r["locked"][k:])
    assert np.all(r["mode"][:k] == -1) and np.all(r["mode"][k:] == 0)
    # With no external torque all kinetic energy of the relative motion is dissipated:
    # E_loss = 0.5 J_B J_F / (J_B + J_F) (w_B0 - w_F0)^2
    expected = 0.5 * jb * jf / (jb + jf) * (wb0 - wf0) ** 2
    assert_close(r["E_loss"][-1], expected, rtol=1e-6, atol=0, what="default E_loss")
    assert_close(r["w_B"][-1], (jb * wb0 + jf * wf0) / (jb + jf), rtol=1e-6, atol=0, what="default final speed")
