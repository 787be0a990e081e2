"""The two implemented torque transmission models of fmu/Dog.fmu, through the packed FMU with fmpy.

TwoMode (docs/design/dog.md section 2) and FrictionClutchApproximation (section 3, with the shift linkage of
section 6 and the thermal port), checked against closed-form solutions of docs/design/dog.md sections 1-3
and 6 as the FMU's documentation states them, plus the energy and momentum balances of docs/design/cone.md
section 8 and step-size independence. Every case is simulated with fmpy.simulate_fmu
(co-simulation, output interval = communication step size H) at several H, including step sizes
that do not divide the event times or the stop time (fmpy then shortens the last step to land on
stop_time).

What an output row means: fmpy sets the inputs (interpolated in the input table at t_k) before
the doStep from t_k to t_k+1 and records the outputs after it, so the row at t_k+1 is the state
at the end of that step, computed with the inputs held at their t_k values (`held_inputs`). The
row at t = 0 is the state after initialization. Outputs have no direct feedthrough: a command
that changes at t_k acts from the start of the step from t_k, and the row at t_k still shows the
state before it. An input event (a repeated time in the table) ends a doStep there, so input
jumps happen exactly at their table times. Events inside a step (the engagement speed reached,
a lock, an unlock, a linkage stop) are located by the FMU, and the row after them already shows
the new state. A row within NEAR_EVENT of an event time may show either side of it; discrete
outputs are only compared away from such times.

Event times come from the outputs where a closed form allows it, and from the FMU's logEvents
messages ("t = 0.2707543206970123: Disengaged -> Engaged", the time in full) as well.

Enumerations are numbered from 1 in the order modelDescription.xml lists their items.

Cases: (1) the default run engages at t = 0; (2) TwoMode: a command waits for |w| to fall below
w_threshold, the merge conserves momentum and its impact loss goes to E_loss, removing the
command frees the shafts; (3) TwoMode under a physical signal (x_S beyond g + z), both travel
directions; (4) FrictionClutchApproximation at a constant partial overlap: slip at f T_max in
either direction, lock at the closed-form time; (5) thermal port: a locked clutch heated by Q_T
unlocks when T_max(T) falls to |tau_req| (inside a step), and the three extrapolation methods of
the T_max table; (6) T - temperature_start = (E_loss + integral Q_T) / thermal_mass;
(7) conserving port: the linkage travels at F_S / b and the limit follows f(x_e(t)); the
blocking stop holds it while |w| > delta_w_threshold; withdrawing it unlocks the clutch when
f T_max falls to |tau_req| (inside a step); (8) energy and momentum balances; (9) step-size
independence; (10) a locked start needs equal speeds.

Tolerances
----------
EXACT (1e-9, relative or absolute): with inputs held over each step and a torque limit that is
  constant or linear in time, the accelerations are piecewise constant or linear, so the exact
  solution is a polynomial of degree <= 4 in t, which the FMU follows in closed form where the
  torque limit is constant (docs/design/numerics.md, "Exact pieces") and Dormand-Prince 5(4)
  and its dense output reproduce exactly elsewhere. What is left is round-off (about 1e-16 relative per step, at most 1e4 steps
  here: below 1e-12) and the error of each located event time (about 1e-13 s; times an
  acceleration jump of at most 1500 rad/s^2 that is 1.5e-10 rad/s). 1e-9 leaves a margin of 5
  or more and is 1000 times tighter than the FMU's rtol 1e-6, so any truncation error would show.
EVENT_TIME_TOL (1e-9 s): event times derived from exact outputs, and the logged times (printed
  in full, located to about 1e-13 s).
RTOL_INTEGRATOR (1e-6): the FMU's default rtol, where the motion is not polynomial (a torque
  limit that follows the temperature while slipping), taken relative to the scale of the
  quantity; the reference is solve_ivp at rtol 1e-11, 1e5 times more accurate.
X_TOL (1e-12 m): the linkage of Dog.fmu is not integrated but follows the exact solution of its
  force balance from each event; its position carries round-off (1e-18 m) and the located
  contact times (1e-13 s at 0.5 m/s: 5e-14 m). 1e-12 m leaves a margin of 20.
LIMIT_ATOL (1e-9 x T_max): the transmitted torque equals the limit f T_max while slipping, and
  f is recomputed here from X; the quotient (x_e - g - z) / (h - z) loses at most a few ulp of
  x_e / (h - z) < 3, so 1e-9 of T_max is 1e5 times the round-off.
SAME (1e-12 relative): an output against the same formula of other outputs of the same row
  (tau = T_max(T) of the output T, F_linkage r = f T_max, P_loss = |w| tau_K, w = w_H - w_R):
  both sides evaluate one expression, a few ulp apart.
COPY (1e-15 relative): a value the FMU passes through (X = x_S, X = g + h, start values read
  back from the model description, printed with 17 digits): at most an ulp.
F_linkage with a stop in contact: the stop force is k_hard_stop times the penetration, so it is
  good to k_hard_stop X_TOL = 1e-6 N.
"""

import math
import re

import fmpy
import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.integrate import solve_ivp

from test_cone_acceptance import assert_close, common_rows, first_index, held_inputs
from units import RAD_S_PER_RPM  # scripts/units.py (conftest.py puts scripts/ on sys.path)

EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
RTOL_INTEGRATOR = 1e-6
X_TOL = 1e-12  # m
LIMIT_ATOL = 1e-9  # times T_max
SAME = 1e-12
COPY = 1e-15
NEAR_EVENT = 1e-9  # s: rows this close to an event may show either side of it

# Enumeration values (modelDescription.xml, items numbered from 1 in the order listed)
TWO_MODE, FRICTION = 1, 2  # TorqueTransmissionModel
LOGIC, SIGNAL = 1, 2  # TwoModeShiftLinkageModel: LogicControlled, PhysicalSignal
PHYSICAL_SIGNAL, CONSERVING_PORT = 1, 2  # ShiftLinkageModel
POSITIVE, NEGATIVE = 1, 2  # LinkageTravelDirection
UNLOCKED, LOCKED = 1, 2  # InitialState
LINEAR = 1  # Interpolation
EXTRAPOLATE, NEAREST, ERROR = 1, 2, 3  # Extrapolation: Linear, Nearest, Error
DIR = {POSITIVE: 1.0, NEGATIVE: -1.0}

# Geometry (the defaults, set explicitly): clearance g, tooth height h, overlap threshold z
G, HT, Z = 0.003, 0.01, 0.003  # m
GEOMETRY = dict(ring_hub_backlash=G, tooth_height=HT, overlap_length_threshold=Z)
W_THRESHOLD = 5 * RAD_S_PER_RPM  # 5 rpm, the default engagement speed threshold
R_TEETH = 0.05  # teeth_mean_radius default, m
# Conserving-port linkage defaults: viscous coefficient b, stop stiffness k and damping c
B_LINK, K_STOP, C_STOP = 100.0, 1e6, 1000.0
LAMBDA = K_STOP / (B_LINK + C_STOP)  # relaxation rate in contact with a stop, 1/s

J_R, J_H = 0.01, 0.02  # different, so that a formula with J_R and J_H swapped shows
J = J_R + J_H
J_RED = J_R * J_H / J  # reduced inertia of the relative motion


def simulate(dog, params, rows, H, stop, log=None):
    table = dog.input_table(*rows)
    r = dog.simulate(params, table, H, stop, log=log)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-12)
    return r, table


def logged_events(log):
    """(t, from, to) of the logEvents messages."""
    events = []
    for _, category, text in log:
        m = re.fullmatch(r"t = ([-+0-9.eE]+): (.+) -> (.+)", text)
        if category == "logEvents" and m:
            events.append((float(m.group(1)), m.group(2), m.group(3)))
    return events


def event_times(log, to):
    return [t for t, _, new in logged_events(log) if new == to]


def away(t, times):
    """Rows farther than NEAR_EVENT from all the times."""
    return np.all([np.abs(t - te) > NEAR_EVENT for te in times], axis=0)


def lever(x_e):
    """f = clamp((delta - z) / (h - z), 0, 1) with the tooth overlap delta = x_e - g."""
    return np.clip((np.asarray(x_e, float) - G - Z) / (HT - Z), 0.0, 1.0)


def check_torque_limit(r, direction, t_max, what):
    """|tau| <= f(X) T_max at every row, with f from the output X."""
    limit = lever(DIR[direction] * r["X"]) * t_max
    excess = np.abs(r["tau"]) - limit
    i = int(np.argmax(excess))
    assert excess[i] <= LIMIT_ATOL * np.max(t_max), (
        f"{what}: |tau| = {abs(r['tau'][i])!r} exceeds f T_max = {np.broadcast_to(limit, excess.shape)[i]!r} "
        f"at t = {r['time'][i]}")
    return limit


def check_balances(r, table, what, jr=J_R, jh=J_H):
    """Momentum and energy balance (docs/design/cone.md section 8) at every communication point.

    Inputs are constant over each step, so integral(tau_R + tau_H) dt = sum (tau_R,k + tau_H,k) h_k
    and integral(tau_R w_R + tau_H w_H) dt = sum tau_R,k (phi_R,k+1 - phi_R,k) + tau_H,k (...)
    exactly, from the outputs. The clutch torque is internal: momentum changes only by the
    external impulse (round-off: 1e-9 relative), and the kinetic energy by the external work
    minus E_loss (the integrator's rtol, 1e-6, relative to the size of the terms).
    """
    t = r["time"]
    u = held_inputs(table, t[:-1])
    h = np.diff(t)
    cum = lambda x: np.concatenate([[0.0], np.cumsum(x)])

    L = jr * r["w_R"] + jh * r["w_H"]
    impulse = cum((u["tau_R"] + u["tau_H"]) * h)
    momentum_scale = abs(L[0]) + cum((np.abs(u["tau_R"]) + np.abs(u["tau_H"])) * h)
    # (a run that starts at rest has scale 0 at t = 0: there the residual is taken absolute)
    residual = (L - L[0] - impulse) / np.where(momentum_scale > 0, momentum_scale, 1.0)
    i = int(np.argmax(np.abs(residual)))
    assert abs(residual[i]) <= 1e-9, f"{what}: momentum residual {residual[i]:.3e} (relative) at t = {t[i]}"

    KE = 0.5 * jr * r["w_R"] ** 2 + 0.5 * jh * r["w_H"] ** 2
    dW_R = u["tau_R"] * np.diff(r["phi_R"])
    dW_H = u["tau_H"] * np.diff(r["phi_H"])
    work = cum(dW_R + dW_H)
    energy_scale = KE[0] + cum(np.abs(dW_R) + np.abs(dW_H)) + np.abs(r["E_loss"])
    residual = (KE - KE[0] - work + r["E_loss"]) / np.where(energy_scale > 0, energy_scale, 1.0)
    i = int(np.argmax(np.abs(residual)))
    assert abs(residual[i]) <= 1e-6, f"{what}: energy residual {residual[i]:.3e} (relative) at t = {t[i]}"
    assert np.all(np.diff(r["E_loss"]) >= -1e-12 * np.abs(r["E_loss"][1:])), f"{what}: E_loss decreases"
    # dphi = phi_H - phi_R and w = w_H - w_R as outputs (exact differences of the outputs)
    assert_close(r["w"], r["w_H"] - r["w_R"], rtol=SAME, atol=SAME, what=f"{what}: w")
    assert_close(r["dphi"], r["phi_H"] - r["phi_R"], rtol=SAME, atol=SAME, what=f"{what}: dphi")


# ---------------------------------------------------------------------------------------------
# Exact two-mode motion: piecewise-constant accelerations, speeds merged on engaging

def two_mode_exact(t, segments, w_R0, w_H0, dphi0=0.0, jr=J_R, jh=J_H):
    """Exact state of two shafts that are free or rigidly coupled, at the times t.

    segments: (t_start, engaged, tau_R, tau_H), in time order, each lasting until the next
    starts (the first starts at 0). Entering an engaged segment from a free one merges the
    speeds conserving momentum; the impact loss jr jh / (jr + jh) w^2 / 2 goes to E_loss.
    """
    out = {k: np.zeros(len(t)) for k in ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "tau")}
    for n, tn in enumerate(np.asarray(t, float)):
        wr, wh, pr, ph, e, tau = w_R0, w_H0, 0.0, dphi0, 0.0, 0.0
        engaged = False
        for i, (t0, eng, tr, th) in enumerate(segments):
            if tn < t0 or (i > 0 and tn == t0):
                break  # the row at a segment start is the end of the previous segment
            t1 = segments[i + 1][0] if i + 1 < len(segments) else math.inf
            if eng and not engaged:
                wm = (jr * wr + jh * wh) / (jr + jh)
                e += 0.5 * jr * jh / (jr + jh) * (wh - wr) ** 2
                wr = wh = wm
            engaged = eng
            if eng:
                ar = ah = (tr + th) / (jr + jh)
                tau = (jh * tr - jr * th) / (jr + jh)
            else:
                ar, ah, tau = tr / jr, th / jh, 0.0
            d = min(tn, t1) - t0
            pr += wr * d + 0.5 * ar * d * d
            ph += wh * d + 0.5 * ah * d * d
            wr += ar * d
            wh += ah * d
        out["w_R"][n], out["w_H"][n], out["phi_R"][n], out["phi_H"][n] = wr, wh, pr, ph
        out["E_loss"][n], out["tau"][n] = e, tau
    return out


# ---------------------------------------------------------------------------------------------
# 1. The default run: TwoMode, S = 1, 1000 rpm against 997 rpm: engages at t = 0

def test_default_run_engages_at_once(dog_fmu_path):
    md = fmpy.read_model_description(str(dog_fmu_path))
    start = {v.name: v.start for v in md.modelVariables if v.start is not None}
    # The closed form needs these defaults (docs/design/interface.md / the FMU's documentation).
    assert int(start["torque_transmission_model"]) == TWO_MODE
    assert int(start["two_mode_shift_linkage_model"]) == LOGIC
    assert float(start["S"]) > 0.5 and float(start["tau_R"]) == 0.0 and float(start["tau_H"]) == 0.0
    jr, jh = float(start["J_R"]), float(start["J_H"])
    wr0, wh0 = float(start["w_R_start"]), float(start["w_H_start"])
    assert (jr, jh) == (0.01, 0.01)
    assert_close([wr0, wh0], [1000 * RAD_S_PER_RPM, 997 * RAD_S_PER_RPM], rtol=COPY, atol=0, what="start speeds")
    assert_close(float(start["w_threshold"]), W_THRESHOLD, rtol=COPY, atol=0, what="w_threshold")
    assert abs(wr0 - wh0) < W_THRESHOLD

    log = []

    def logger(_env, _instance, status, category, message):
        log.append((status, category.decode(), message.decode()))

    r = fmpy.simulate_fmu(str(dog_fmu_path), logger=logger, debug_logging=True)  # nothing set
    t = r["time"]
    assert math.isclose(t[-1], float(md.defaultExperiment.stopTime), abs_tol=1e-12) and len(t) > 10
    # Engaged from the row at t = 0 on, the speeds merged conserving momentum:
    # E_loss = J_R J_H / (J_R + J_H) (3 rpm)^2 / 2 = 0.005 kg.m2 * (pi/10 rad/s)^2 / 2 = 2.467e-4 J.
    e_expected = jr * jh / (jr + jh) * (3 * RAD_S_PER_RPM) ** 2 / 2
    assert abs(e_expected - 2.4674011002723e-4) < 1e-16
    assert_close(r["E_loss"], e_expected, rtol=EXACT, atol=0, what="default E_loss")
    wm = (jr * wr0 + jh * wh0) / (jr + jh)
    assert_close(r["w_R"], wm, rtol=EXACT, atol=0, what="w_R")
    assert_close(r["w_H"], wm, rtol=EXACT, atol=0, what="w_H")
    assert_close(r["phi_R"], wm * t, rtol=EXACT, atol=EXACT, what="phi_R")
    assert_close(r["phi_H"], wm * t, rtol=EXACT, atol=EXACT, what="phi_H")
    assert np.all(r["w"] == 0.0) and np.all(r["dphi"] == 0.0) and np.all(r["tau"] == 0.0)
    assert np.all(r["mode"] == 1) and np.all(r["engaged"]) and np.all(r["locked"])
    assert_close(r["X"], G + HT, rtol=COPY, atol=0, what="X = g + h when engaged")
    assert np.all(r["P_loss"] == 0.0) and np.all(r["F_linkage"] == 0.0)
    assert np.all(r["T"] == float(start["temperature_start"]))
    assert logged_events(log) == [(0.0, "Disengaged", "Engaged")]


# ---------------------------------------------------------------------------------------------
# 2. TwoMode, logic control: a command given at a large speed difference waits

TM_PARAMS = dict(GEOMETRY, J_R=J_R, J_H=J_H, w_R_start=100.0, w_H_start=90.0,
                 torque_transmission_model=TWO_MODE, two_mode_shift_linkage_model=LOGIC)
TM_TORQUES = dict(tau_R=-0.2, tau_H=0.3)
TM_COMMAND, TM_RELEASE, TM_STOP = 0.1, 0.5, 0.7
TM_ROWS = [
    (0.0, dict(TM_TORQUES, S=0.0)),
    (TM_COMMAND, dict(TM_TORQUES, S=0.0)),
    (TM_COMMAND, dict(TM_TORQUES, S=1.0)),
    (TM_RELEASE, dict(TM_TORQUES, S=1.0)),
    (TM_RELEASE, dict(TM_TORQUES, S=0.0)),
    (TM_STOP, dict(TM_TORQUES, S=0.0)),
]
# Free: w_R' = -0.2 / 0.01 = -20, w_H' = 0.3 / 0.02 = 15, so w = -10 + 35 t and |w| falls
# linearly; at the command (t = 0.1) |w| = 6.5 > w_threshold, and it reaches w_threshold at
# t_e = (10 - w_threshold) / 35 = 0.270754 s. Engaged, both accelerate at 0.1 / 0.03 rad/s^2 and
# tau = (J_H tau_R - J_R tau_H) / J = -0.7/3 N.m. Released at 0.5, the shafts run free again.
TM_TE = (10.0 - W_THRESHOLD) / 35.0
TM_DPHI_E = -10.0 * TM_TE + 17.5 * TM_TE**2  # dphi at the engagement, constant while engaged
TM_A = 0.1 / J
TM_TAU = (J_H * -0.2 - J_R * 0.3) / J
TM_SEGMENTS = [(0.0, False, -0.2, 0.3), (TM_TE, True, -0.2, 0.3), (TM_RELEASE, False, -0.2, 0.3)]


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_two_mode_command_waits_for_the_speed_threshold(dog, H):
    log = []
    r, _ = simulate(dog, TM_PARAMS, TM_ROWS, H, TM_STOP, log)
    t = r["time"]
    assert not np.any(np.isclose(t, TM_TE, rtol=0, atol=1e-6)), "H must not put a point on t_e"
    assert abs(-10.0 + 35.0 * TM_COMMAND) > W_THRESHOLD  # the command is given too early

    ex = two_mode_exact(t, TM_SEGMENTS, 100.0, 90.0)
    for name in ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "tau"):
        assert_close(r[name], ex[name], what=f"H={H} {name}")
    assert_close(r["w"], ex["w_H"] - ex["w_R"], what=f"H={H} w")
    assert_close(r["dphi"], ex["phi_H"] - ex["phi_R"], what=f"H={H} dphi")

    pre, post = t < TM_TE, t > TM_RELEASE
    engaged = ~pre & ~post  # the row at 0.5 ends the last step with S = 1
    np.testing.assert_array_equal(r["mode"], engaged.astype(int))
    np.testing.assert_array_equal(r["engaged"], engaged)
    np.testing.assert_array_equal(r["locked"], engaged)
    assert_close(r["X"], np.where(engaged, G + HT, 0.0), rtol=COPY, atol=0, what="X")
    assert np.all(r["P_loss"] == 0.0) and np.all(r["F_linkage"] == 0.0)
    # the command waited: rows with S = 1 and the clutch still disengaged
    assert np.count_nonzero((t > TM_COMMAND) & pre) >= 1
    # released, the speeds pass through the threshold band without a command: no engagement
    assert np.any(post & (np.abs(r["w"]) < W_THRESHOLD))

    # The engagement time located inside the step, logged and from the outputs: dphi stays at
    # -10 t_e + 17.5 t_e^2 while engaged, so t_e = (10 - sqrt(100 + 70 dphi)) / 35.
    assert [e[1:] for e in logged_events(log)] == [("Disengaged", "Engaged"), ("Engaged", "Disengaged")]
    (t_e_log,), (t_off_log,) = event_times(log, "Engaged"), event_times(log, "Disengaged")
    assert abs(t_e_log - 0.270754320697) <= EVENT_TIME_TOL and abs(t_e_log - TM_TE) <= EVENT_TIME_TOL
    assert t_off_log == TM_RELEASE
    t_e = (10.0 - np.sqrt(100.0 + 70.0 * r["dphi"][engaged])) / 35.0
    assert_close(t_e, TM_TE, rtol=0, atol=EVENT_TIME_TOL, what=f"H={H} t_e from dphi")

    # The merge from the outputs: the speeds of the last row before it, carried on to t_e with
    # the free accelerations, against the merged speed of the first row after it, carried back.
    k = first_index(~pre) - 1
    wr, wh = r["w_R"][k] - 20.0 * (t_e_log - t[k]), r["w_H"][k] + 15.0 * (t_e_log - t[k])
    assert_close(abs(wh - wr), W_THRESHOLD, rtol=EXACT, atol=0, what="|w| at the engagement")
    w_merged = r["w_R"][k + 1] - TM_A * (t[k + 1] - t_e_log)
    assert_close(w_merged, (J_R * wr + J_H * wh) / J, rtol=EXACT, atol=0, what="momentum at the merge")
    assert_close(r["E_loss"][k + 1], J_RED * (wh - wr) ** 2 / 2, rtol=EXACT, atol=0, what="impact loss")
    assert r["E_loss"][-1] > 1e-4  # 0.5 J_RED w_threshold^2 = 9.1e-4 J

    # engaged: both speeds follow (tau_R + tau_H) / (J_R + J_H). The speeds are exact to EXACT
    # (1e-9 x 95 rad/s), so a difference over a step of at least 1e-3 s is good to 2e-4 rad/s^2:
    # 1e-4 of the 3.33 rad/s^2 expected.
    both = engaged & (t > TM_TE + H)
    for name in ("w_R", "w_H"):
        slope = np.diff(r[name])[both[1:]] / np.diff(t)[both[1:]]
        assert_close(slope, TM_A, rtol=1e-4, atol=0, what=f"{name}' engaged")
    assert_close(r["tau"][engaged], TM_TAU, rtol=SAME, atol=0, what="tau engaged")
    check_balances(r, dog.input_table(*TM_ROWS), f"H={H}")


# ---------------------------------------------------------------------------------------------
# 3. TwoMode, physical signal: the command is a tooth overlap of x_S of at least z

PS_TORQUES = dict(tau_R=0.1, tau_H=-0.05)
# Free: w_R' = 10, w_H' = -2.5, w = 0.2 - 12.5 t stays within the threshold up to t = 0.058, so
# only the command decides. x_e = dir x_S: 5.9 mm is just short of g + z = 6 mm, -13 mm is full
# travel the wrong way, 6.1 mm commands. Engaged at the step start 0.02 (w = -0.05), released
# at 0.06 (step start).
PS_ON, PS_OFF, PS_STOP = 0.02, 0.06, 0.1


def ps_rows(d):
    return [
        (0.0, dict(PS_TORQUES, x_S=d * 0.0059)),
        (0.01, dict(PS_TORQUES, x_S=d * 0.0059)),
        (0.01, dict(PS_TORQUES, x_S=-d * 0.013)),
        (PS_ON, dict(PS_TORQUES, x_S=-d * 0.013)),
        (PS_ON, dict(PS_TORQUES, x_S=d * 0.0061)),
        (PS_OFF, dict(PS_TORQUES, x_S=d * 0.0061)),
        (PS_OFF, dict(PS_TORQUES, x_S=d * 0.0059)),
        (PS_STOP, dict(PS_TORQUES, x_S=d * 0.0059)),
    ]


@pytest.mark.parametrize("direction", [POSITIVE, NEGATIVE])
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_two_mode_physical_signal_command(dog, direction, H):
    params = dict(TM_PARAMS, two_mode_shift_linkage_model=SIGNAL, linkage_travel_direction=direction,
                  w_R_start=10.0, w_H_start=10.2, delta_phi_start=-0.2)
    log = []
    r, table = simulate(dog, params, ps_rows(DIR[direction]), H, PS_STOP, log)
    t = r["time"]
    assert r["phi_R"][0] == 0.0 and r["phi_H"][0] == -0.2 and r["dphi"][0] == -0.2  # delta_phi_start
    segments = [(0.0, False, 0.1, -0.05), (PS_ON, True, 0.1, -0.05), (PS_OFF, False, 0.1, -0.05)]
    ex = two_mode_exact(t, segments, 10.0, 10.2, dphi0=-0.2)
    for name in ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "tau"):
        assert_close(r[name], ex[name], what=f"dir {direction} H={H} {name}")
    # the merge at 0.02: w = 0.2 - 12.5 * 0.02 = -0.05, E_loss = J_RED 0.05^2 / 2
    assert_close(r["E_loss"][-1], J_RED * 0.05**2 / 2, rtol=EXACT, atol=0, what="impact loss")
    engaged = (t > PS_ON) & (t <= PS_OFF)
    np.testing.assert_array_equal(r["mode"], engaged.astype(int))
    np.testing.assert_array_equal(r["engaged"], engaged)
    np.testing.assert_array_equal(r["locked"], engaged)
    # X is the prescribed position (the value held over the step that ends at the row; the
    # interpolation between equal table values differs from them by an ulp)
    x_held = np.concatenate([[table["x_S"][0]], held_inputs(table, t[:-1])["x_S"]])
    assert_close(r["X"], x_held, rtol=COPY, atol=0, what="X = x_S")
    assert [e[1:] for e in logged_events(log)] == [("Disengaged", "Engaged"), ("Engaged", "Disengaged")]
    assert [e[0] for e in logged_events(log)] == [PS_ON, PS_OFF]
    check_balances(r, table, f"dir {direction} H={H}")


# ---------------------------------------------------------------------------------------------
# 4. FrictionClutchApproximation, constant x_S at partial overlap: slip at f T_max, then lock

FCA_PARAMS = dict(GEOMETRY, J_R=J_R, J_H=J_H, w_R_start=100.0, w_H_start=0.0,
                  torque_transmission_model=FRICTION, shift_linkage_model=PHYSICAL_SIGNAL,
                  T_max_const=10.0, initial_state=UNLOCKED)
SLIP_X = 0.0088  # x_e: delta = 5.8 mm, f = (5.8 - 3) / 7 = 0.4, f T_max = 4 N.m
SLIP_TORQUES = dict(tau_R=1.0, tau_H=-0.5)
SLIP_DPHI0 = 0.3  # delta_phi_start: phi_H(0) = 0.3 rad, phi_R(0) = 0
# Slipping- (ring at 100 rad/s, hub at rest: w < 0, tau = +4 on H): w_R' = (1 - 4) / 0.01 = -300,
# w_H' = (-0.5 + 4) / 0.02 = 175, w = -100 + 475 t reaches 0 at t_L = 100 / 475.
# Slipping+ (hub at 100 rad/s, ring at rest: w > 0, tau = -4 on H): w_R' = (1 + 4) / 0.01 = 500,
# w_H' = (-0.5 - 4) / 0.02 = -225, w = 100 - 725 t reaches 0 at t_L = 100 / 725.
# tau_req = (J_H tau_R - J_R tau_H) / J = 0.8333 <= 4, so it locks; then both accelerate at 0.5 / J.
SLIP_CASES = {  # slip direction: (w_R_start, w_H_start, w_R', w_H', tau while slipping, mode)
    "w<0": (100.0, 0.0, -300.0, 175.0, 4.0, -1),
    "w>0": (0.0, 100.0, 500.0, -225.0, -4.0, 1),
}
SLIP_A = 0.5 / J
SLIP_TAU_REQ = (J_H * 1.0 - J_R * -0.5) / J


def slip_exact(t, case):
    wr0, wh0, ar, ah, tau, _ = SLIP_CASES[case]
    t = np.asarray(t, float)
    t_l = (wh0 - wr0) / (ar - ah)
    pre = t < t_l
    tc = np.minimum(t, t_l)
    s = np.maximum(t - t_l, 0.0)
    w_l = wr0 + ar * t_l
    w = (wh0 - wr0) + (ah - ar) * tc
    return dict(
        pre=pre, t_l=t_l,
        w_R=wr0 + ar * tc + SLIP_A * s,
        w_H=wh0 + ah * tc + SLIP_A * s,
        w=np.where(pre, w, 0.0),
        phi_R=wr0 * tc + ar / 2 * tc**2 + w_l * s + SLIP_A / 2 * s**2,
        phi_H=SLIP_DPHI0 + wh0 * tc + ah / 2 * tc**2 + w_l * s + SLIP_A / 2 * s**2,
        # integral of 4 |w|, |w| falling linearly from 100 to 0 at t_L
        E_loss=4 * (100 * tc - 50 * tc**2 / t_l),
        P_loss=np.where(pre, 4 * np.abs(w), 0.0),
        tau=np.where(pre, tau, SLIP_TAU_REQ),
    )


@pytest.mark.parametrize("case", sorted(SLIP_CASES))
@pytest.mark.parametrize("direction", [POSITIVE, NEGATIVE])
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_friction_slip_at_partial_overlap_then_lock(dog, case, direction, H):
    d = DIR[direction]
    wr0, wh0, ar, ah, tau_slip, mode_slip = SLIP_CASES[case]
    params = dict(FCA_PARAMS, linkage_travel_direction=direction, w_R_start=wr0, w_H_start=wh0,
                  delta_phi_start=SLIP_DPHI0)
    r, table = simulate(dog, params, [(0.0, dict(SLIP_TORQUES, x_S=d * SLIP_X))], H, 0.5)
    t = r["time"]
    ex = slip_exact(t, case)
    t_l = ex["t_l"]
    assert not np.any(np.isclose(t, t_l, rtol=0, atol=1e-6))
    assert r["phi_R"][0] == 0.0 and r["phi_H"][0] == SLIP_DPHI0 and r["dphi"][0] == SLIP_DPHI0
    for name in ("w_R", "w_H", "w", "phi_R", "phi_H", "E_loss", "P_loss", "tau"):
        assert_close(r[name], ex[name], what=f"{case} dir {direction} H={H} {name}")
    assert np.all(r["X"] == d * SLIP_X)
    # f from X and from F_linkage = f T_max / teeth_mean_radius: 0.4 and 4 N.m
    limit = check_torque_limit(r, direction, 10.0, f"dir {direction} H={H}")
    assert_close(limit, 4.0, rtol=SAME, atol=0, what="f(X) T_max")
    assert_close(r["F_linkage"] * R_TEETH, 4.0, rtol=SAME, atol=0, what="F_linkage r")
    assert np.all(r["engaged"]) and np.all(r["T"] == 300.0)
    np.testing.assert_array_equal(r["mode"], np.where(ex["pre"], mode_slip, 0))
    np.testing.assert_array_equal(r["locked"], ~ex["pre"])
    # the slip phase transmits exactly the limit, against the slip
    assert_close(r["tau"][ex["pre"]], -mode_slip * 4.0, rtol=SAME, atol=0, what="tau slipping")

    # Lock time from the outputs after it: w_R = w_R0 + a_R t_L + a (t - t_L), and so for w_H
    post = ~ex["pre"]
    assert np.count_nonzero(post) >= 3
    tl_from_wR = (wr0 + SLIP_A * t[post] - r["w_R"][post]) / (SLIP_A - ar)
    tl_from_wH = (wh0 + SLIP_A * t[post] - r["w_H"][post]) / (SLIP_A - ah)
    assert_close(tl_from_wR, t_l, rtol=0, atol=EVENT_TIME_TOL, what="t_L from w_R")
    assert_close(tl_from_wH, t_l, rtol=0, atol=EVENT_TIME_TOL, what="t_L from w_H")
    check_balances(r, table, f"{case} dir {direction} H={H}")


# ---------------------------------------------------------------------------------------------
# 5. Thermal port: locked start, heated by Q_T until f T_max(T) falls to |tau_req|

def vector(name, values):
    """Start values of the table parameters name[1..n] (docs/design/interface.md structured naming)."""
    return {f"{name}[{i + 1}]": float(v) for i, v in enumerate(values)}


THERMAL_PARAMS = dict(
    FCA_PARAMS, w_R_start=0.0, w_H_start=0.0, initial_state=LOCKED, has_thermal_port=True,
    n_T=2, **vector("temperature_vector", [300, 400]), **vector("T_max_vector", [50, 10]),
    interpolation_method=LINEAR, extrapolation_method=NEAREST, thermal_mass=10.0, temperature_start=300.0,
)
FULL_X = 0.015  # beyond full overlap: f = 1
THERMAL_Q = 1100.0  # W
THERMAL_INPUTS = dict(tau_R=30.0, tau_H=0.0, x_S=FULL_X, Q_T=THERMAL_Q)
# Locked: J w' = 30 -> w_R = w_H = 1000 t; no loss, so T = 300 + 1100 t / 10 = 300 + 110 t and
# T_max = 50 - 0.4 (T - 300) = 50 - 44 t falls to tau_req = J_H tau_R / J = 20 at t_u = 30 / 44
# (T = 375 K). Then Slipping- (H lags), tau = +T_max(T) with T rising faster still: solve_ivp
# reference.
THERMAL_TU = 30.0 / 44.0
THERMAL_STOP = 1.0


def t_max_table(T):
    """The 2-point Linear table with Nearest extrapolation (np.interp holds the end values)."""
    return np.interp(T, [300.0, 400.0], [50.0, 10.0])


def thermal_reference():
    """docs/design/cone.md section 3 / docs/design/dog.md section 3 after the unlock, integrated by solve_ivp.

    State (phi_R, phi_H, w_R, w_H, T, E_loss) from t_u; the breakpoint T = 400 K (Nearest
    beyond it) is an event, so each piece is smooth.
    """
    def rhs(_t, y):
        _, _, wr, wh, T, _ = y
        tm = t_max_table(T)
        p = (wr - wh) * tm  # |w| tau_K, w < 0
        return [wr, wh, (30.0 - tm) / J_R, tm / J_H, (p + THERMAL_Q) / 10.0, p]

    hot = lambda _t, y: y[4] - 400.0
    hot.terminal = True
    y0 = [500 * THERMAL_TU**2, 500 * THERMAL_TU**2, 1000 * THERMAL_TU, 1000 * THERMAL_TU, 375.0, 0.0]
    pieces, t0 = [], THERMAL_TU
    for events in (hot, None):  # up to 400 K, then beyond (T_max held at 10 N.m)
        sol = solve_ivp(rhs, (t0, THERMAL_STOP), y0, method="DOP853", rtol=1e-11, atol=1e-12,
                        dense_output=True, events=events)
        pieces.append((t0, sol.t[-1], sol.sol))
        t0, y0 = sol.t[-1], sol.y[:, -1]
    assert pieces[0][1] < THERMAL_STOP, "the reference run must pass the 400 K breakpoint"

    def at(t):
        return np.array([next(s for a, b, s in pieces if a <= tk <= b)(tk) for tk in t]).T

    return at


@pytest.fixture(scope="module")
def thermal_ref():
    return thermal_reference()


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2, 0.1])
def test_thermal_unlock_as_T_max_falls(dog, thermal_ref, H):
    log = []
    r, table = simulate(dog, THERMAL_PARAMS, [(0.0, THERMAL_INPUTS)], H, THERMAL_STOP, log)
    t = r["time"]
    assert not np.any(np.isclose(t, THERMAL_TU, rtol=0, atol=1e-6)), "H must not put a point on t_u"

    # unlock time: logged, located inside the step
    unlocks = [e for e in logged_events(log) if e[1:] == ("Locked", "Slipping-")]
    assert len(unlocks) == 1 and abs(unlocks[0][0] - THERMAL_TU) <= EVENT_TIME_TOL, logged_events(log)

    pre, post = t < THERMAL_TU, t > THERMAL_TU
    assert np.count_nonzero(post) >= 2
    # locked: exact polynomials
    tp = t[pre]
    for name, expected in (("w_R", 1000 * tp), ("w_H", 1000 * tp), ("phi_R", 500 * tp**2),
                           ("phi_H", 500 * tp**2), ("T", 300 + 110 * tp), ("tau", 20.0),
                           ("F_linkage", (50 - 44 * tp) / R_TEETH)):
        assert_close(r[name][pre], expected, what=f"H={H} locked {name}")
    assert np.all(r["locked"][pre]) and np.all(r["mode"][pre] == 0)
    assert np.all(r["E_loss"][pre] == 0.0) and np.all(r["P_loss"][pre] == 0.0)

    # slipping: the reference from the exact unlock time; w = w_H - w_R starts as -4500 (t - t_u)^2,
    # so a late or early unlock would show in it
    assert np.all(~r["locked"][post]) and np.all(r["mode"][post] == -1)
    ref = thermal_ref(t[post])
    scale_w = np.max(np.abs(ref[2:4]))
    for i, name, scale in ((2, "w_R", scale_w), (3, "w_H", scale_w), (4, "T", 100.0),
                           (5, "E_loss", np.max(ref[5]))):
        assert_close(r[name][post], ref[i], rtol=0, atol=RTOL_INTEGRATOR * scale, what=f"H={H} slipping {name}")
    assert_close(r["w"][post], ref[3] - ref[2], rtol=0, atol=RTOL_INTEGRATOR * scale_w, what=f"H={H} slipping w")
    assert r["T"][-1] > 400.0  # the Nearest part of the table is reached

    # the limit is T_max(T) of the table at the output T, transmitted exactly while slipping
    t_max = t_max_table(r["T"])
    check_torque_limit(r, POSITIVE, t_max, f"H={H}")
    assert_close(r["F_linkage"] * R_TEETH, t_max, rtol=SAME, atol=0, what="F_linkage r = T_max(T)")
    assert_close(r["tau"][post], t_max[post], rtol=SAME, atol=0, what="tau slipping")
    assert_close(r["P_loss"][post], np.abs(r["w"][post]) * t_max[post], rtol=SAME, atol=0, what="P_loss")

    # T - temperature_start = (E_loss + integral Q_T) / thermal_mass (Q_T constant)
    assert_close(r["T"] - 300.0, (r["E_loss"] + THERMAL_Q * t) / 10.0, rtol=EXACT, atol=EXACT, what="heat balance")
    check_balances(r, table, f"thermal H={H}")


# The other extrapolation methods of the T_max table, on the same run: Linear continues the end
# segment (T_max = 50 - 0.4 (T - 300), clamped at 0 beyond 425 K); Error fails the step in which
# T leaves the table, at the located crossing of 400 K (the Nearest run's breakpoint event).
@pytest.mark.parametrize("method", [EXTRAPOLATE, NEAREST, ERROR])
@pytest.mark.parametrize("H", [7e-3, 3e-2])
def test_thermal_table_extrapolation(dog, method, H):
    params = dict(THERMAL_PARAMS, extrapolation_method=method)
    rows = [(0.0, THERMAL_INPUTS)]
    log = []
    if method == ERROR:
        with pytest.raises(fmpy.fmi1.FMICallException, match="fmi2DoStep failed"):
            simulate(dog, params, rows, H, 1.5, log)
        errors = [text for status, category, text in log if category == "logStatusError" and status == 3]
        assert len(errors) == 1, log
        m = re.search(r"at t = ([-+0-9.eE]+): T \(([-+0-9.eE]+)\) is outside the range \[300, 400\] "
                      r"of temperature_vector \(extrapolation_method = Error\)", errors[0])
        assert m, errors[0]
        nearest_log = []
        simulate(dog, dict(params, extrapolation_method=NEAREST), rows, H, 1.5, nearest_log)
        (t_cross,) = [e[0] for e in logged_events(nearest_log) if e[2] == "T in the adjacent interval"]
        assert abs(float(m.group(1)) - t_cross) <= EVENT_TIME_TOL
        assert abs(float(m.group(2)) - 400.0) <= 1e-9  # T at the crossing, located
        return
    r, _ = simulate(dog, params, rows, H, 1.5, log)
    T = r["T"]
    expected = t_max_table(T) if method == NEAREST else np.maximum(50.0 - 0.4 * (T - 300.0), 0.0)
    assert_close(r["F_linkage"] * R_TEETH, expected, rtol=SAME, atol=SAME, what=f"T_max(T), method {method}")
    assert T[-1] > 430.0  # both extrapolated regions of Linear are reached
    if method == EXTRAPOLATE:
        gone = T > 425.0
        assert np.all(r["tau"][gone] == 0.0) and not np.any(r["engaged"][gone]) and np.any(gone)
    else:
        assert np.all(r["engaged"]) and np.all(r["tau"][T > 400.0] == 10.0)


# ---------------------------------------------------------------------------------------------
# 6. Temperature rise = (E_loss + integral Q_T) / thermal_mass, with heating and cooling

HEAT_PARAMS = dict(THERMAL_PARAMS, w_R_start=100.0, w_H_start=0.0, initial_state=UNLOCKED,
                   **vector("T_max_vector", [10, 8]))
HEAT_ROWS = [
    (0.0, dict(tau_R=1.0, tau_H=0.5, x_S=FULL_X, Q_T=0.0)),
    (0.05, dict(tau_R=1.0, tau_H=0.5, x_S=FULL_X, Q_T=0.0)),
    (0.05, dict(tau_R=1.0, tau_H=0.5, x_S=FULL_X, Q_T=2000.0)),
    (0.3, dict(tau_R=1.0, tau_H=0.5, x_S=FULL_X, Q_T=2000.0)),
    (0.3, dict(tau_R=1.0, tau_H=0.5, x_S=FULL_X, Q_T=-1500.0)),
    (0.6, dict(tau_R=-2.0, tau_H=0.5, x_S=FULL_X, Q_T=500.0)),
]


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_temperature_rise_is_heat_over_thermal_mass(dog, H):
    r, table = simulate(dog, HEAT_PARAMS, HEAT_ROWS, H, 0.6)
    t = r["time"]
    q = held_inputs(table, t[:-1])["Q_T"]
    heat_in = np.concatenate([[0.0], np.cumsum(q * np.diff(t))])  # exact: Q_T held over each step
    # Runge-Kutta methods keep linear invariants: T - E_loss / m - integral(Q_T) / m is one of
    # the ODE (dT/dt = (P_loss + Q_T) / m, dE_loss/dt = P_loss), and the merge adds the same loss
    # to both. Round-off only: 1e-9 relative to the heat terms.
    scale = (np.abs(r["E_loss"]) + np.abs(heat_in)) / 10.0
    assert_close(r["T"] - 300.0, (r["E_loss"] + heat_in) / 10.0, rtol=0, atol=EXACT * (1 + scale.max()),
                 what=f"H={H} T - T0")
    # the run slips (losses), locks, and is heated and cooled
    assert r["E_loss"][-1] > 30.0 and r["locked"][-1] and not r["locked"][0]
    assert np.max(heat_in) > 400.0 and heat_in[-1] < np.max(heat_in) - 100.0
    check_torque_limit(r, POSITIVE, t_max_table(r["T"]), f"H={H}")
    check_balances(r, table, f"heat H={H}")


# ---------------------------------------------------------------------------------------------
# 7. Conserving port: the linkage moves at F_S / b to the teeth, the limit follows f(x_e(t))

PORT_PARAMS = dict(FCA_PARAMS, shift_linkage_model=CONSERVING_PORT, delta_p_start=0.0)
PUSH = 50.0  # N: v_e = F_S / b = 0.5 m/s
PUSH_T1 = (G + Z) * B_LINK / PUSH  # 0.012 s: overlap reaches z, f starts to rise
PUSH_T2 = (G + HT) * B_LINK / PUSH  # 0.026 s: f = 1, the end stop is touched
PUSH_V = PUSH / B_LINK
PUSH_RAMP = PUSH_V / (HT - Z)  # df/dt on the ramp, 1/s


def push_integrals(t):
    """F = integral f dt and G = integral F dt for f(t) = clamp((v t - g - z) / (h - z), 0, 1)."""
    t = np.asarray(t, float)
    s1 = np.clip(t - PUSH_T1, 0.0, PUSH_T2 - PUSH_T1)
    s2 = np.maximum(t - PUSH_T2, 0.0)
    F = PUSH_RAMP * s1**2 / 2 + s2
    G_ = PUSH_RAMP * s1**3 / 6 + PUSH_RAMP * (PUSH_T2 - PUSH_T1) ** 2 / 2 * s2 + s2**2 / 2
    return F, G_


# Slipping- with tau = +10 f on H and no external torque: w_R' = -1000 f, w_H' = 500 f, so
# w = -100 + 1500 F(t) reaches 0 at F = 1/15 (after t_2): t_L = t_2 + 1/15 - 0.007; tau_req = 0.
# E_loss = integral 10 f |w| = (100^2 - w^2) / 300 (as w' = 1500 f); locked, both at 100 / 3.
PUSH_TL = PUSH_T2 + (1.0 / 15.0 - PUSH_RAMP * (PUSH_T2 - PUSH_T1) ** 2 / 2)


@pytest.mark.parametrize("direction", [POSITIVE, NEGATIVE])
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_conserving_port_push_engages(dog, direction, H):
    d = DIR[direction]
    params = dict(PORT_PARAMS, linkage_travel_direction=direction)
    r, table = simulate(dog, params, [(0.0, dict(F_S=d * PUSH))], H, 0.12)
    t = r["time"]
    assert not np.any(np.isclose(t, PUSH_TL, rtol=0, atol=1e-6))
    # linkage: free at F_S / b, then against the end stop, pen = (F/k)(1 - exp(-lambda (t - t_2)))
    contact = t > PUSH_T2
    pen = PUSH / K_STOP * -np.expm1(-LAMBDA * np.maximum(t - PUSH_T2, 0.0))
    x_e = np.where(contact, G + HT + pen, PUSH_V * t)
    assert_close(d * r["X"], x_e, rtol=0, atol=X_TOL, what=f"dir {direction} H={H} X")
    if H < 0.014:
        assert np.any(~contact & (t > PUSH_T1)), "rows on the ramp of f"

    f = lever(x_e)
    F, Gi = push_integrals(t)
    pre = t < PUSH_TL
    w = np.where(pre, -100 + 1500 * F, 0.0)
    w_lock = 100.0 / 3.0
    exact = dict(
        w_R=np.where(pre, 100 - 1000 * F, w_lock), w_H=np.where(pre, 500 * F, w_lock), w=w,
        tau=np.where(pre, 10 * f, 0.0), P_loss=np.where(pre, 10 * f * np.abs(w), 0.0),
        E_loss=(100.0**2 - w**2) / 300.0,
    )
    for name, expected in exact.items():
        assert_close(r[name], expected, what=f"dir {direction} H={H} {name}")
    pre_exact = t < PUSH_TL
    assert_close(r["phi_R"][pre_exact], 100 * t[pre_exact] - 1000 * Gi[pre_exact], what="phi_R")
    assert_close(r["phi_H"][pre_exact], 500 * Gi[pre_exact], what="phi_H")
    # the limit follows f(x_e(t)); transmitted exactly while slipping
    limit = check_torque_limit(r, direction, 10.0, f"dir {direction} H={H}")
    assert_close(limit, 10 * f, rtol=0, atol=LIMIT_ATOL * 10, what="f(X) T_max")
    # F_linkage: tooth force f T_max / r, plus the end stop's force (b k pen + c F) / (b + c)
    # (the end stop's force jumps to c F / (b + c) on contact: not compared at the contact time)
    f_stop = np.where(contact, (B_LINK * K_STOP * pen + C_STOP * PUSH) / (B_LINK + C_STOP), 0.0)
    ok = away(t, [PUSH_T2])
    assert_close(r["F_linkage"][ok], (10 * f / R_TEETH + f_stop)[ok], rtol=0, atol=K_STOP * X_TOL, what="F_linkage")
    np.testing.assert_array_equal(r["engaged"], t > PUSH_T1)
    np.testing.assert_array_equal(r["mode"], np.where(pre, -1, 0))
    check_balances(r, table, f"push dir {direction} H={H}")


# Blocking: with delta_w_threshold = 50 rad/s the linkage is held at x_e = g by the blocking
# stop while |w| > 50. tau_H = 9 and no torque through the teeth (f = 0): w = -100 + 450 t, so
# |w| = 50 at t_b = 1/9 s; then the linkage moves on at F_S / b.
BLOCK_TB = 50.0 / 450.0
BLOCK_T0 = G * B_LINK / PUSH  # 0.006 s: the blocking stop is reached


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_conserving_port_blocked_while_the_speeds_differ(dog, H):
    params = dict(PORT_PARAMS, delta_w_threshold=50.0)
    log = []
    r, table = simulate(dog, params, [(0.0, dict(F_S=PUSH, tau_H=9.0))], H, 0.2, log)
    t = r["time"]
    # linkage: free to x_e = g, held there by the blocking stop (pen = (F/k)(1 - exp(-lambda s))),
    # released at t_b, free again to the end stop at x_e = g + h, reached at t_4
    pen = PUSH / K_STOP * -np.expm1(-LAMBDA * np.maximum(np.minimum(t, BLOCK_TB) - BLOCK_T0, 0.0))
    x_b = G + PUSH / K_STOP * -math.expm1(-LAMBDA * (BLOCK_TB - BLOCK_T0))  # where it is released
    t3 = BLOCK_TB + (G + Z - x_b) / PUSH_V  # overlap z reached: friction from here on
    t4 = BLOCK_TB + (G + HT - x_b) / PUSH_V
    pen_end = PUSH / K_STOP * -np.expm1(-LAMBDA * np.maximum(t - t4, 0.0))
    x_e = np.select([t <= BLOCK_T0, t <= BLOCK_TB, t <= t4],
                    [PUSH_V * t, G + pen, x_b + PUSH_V * (t - BLOCK_TB)], G + HT + pen_end)
    assert_close(r["X"], x_e, rtol=0, atol=X_TOL, what=f"H={H} X")
    before = t < t3
    held = (t > BLOCK_T0) & (t < BLOCK_TB)
    assert np.all(r["X"][held] <= G + PUSH / K_STOP) and np.count_nonzero(held) >= 3
    # no torque through the teeth before the overlap reaches z: the shafts run free
    assert np.all(r["tau"][before] == 0.0) and not np.any(r["engaged"][before])
    assert_close(r["w"][before], -100 + 450 * t[before], what="free w")
    # F_linkage is the blocking stop's force while held
    f_stop = (B_LINK * K_STOP * pen + C_STOP * PUSH) / (B_LINK + C_STOP)
    assert_close(r["F_linkage"][held], f_stop[held], rtol=0, atol=K_STOP * X_TOL, what="F_linkage blocked")
    # release time from the outputs after it (free travel: x = x_b + v (t - t_b)), and logged
    moving = (t > BLOCK_TB) & (t < t4)
    assert np.count_nonzero(moving) >= 1
    t_b = t[moving] - (r["X"][moving] - x_b) / PUSH_V
    assert_close(t_b, BLOCK_TB, rtol=0, atol=EVENT_TIME_TOL, what="release time from X")
    released = [e[0] for e in logged_events(log) if e[2] == "engagement allowed"]
    assert len(released) == 1 and abs(released[0] - BLOCK_TB) <= EVENT_TIME_TOL, logged_events(log)
    # and it engages afterwards: slips (losses), then locks
    assert r["engaged"][-1] and r["locked"][-1] and r["E_loss"][-1] > 1.0
    check_torque_limit(r, POSITIVE, 10.0, f"blocked H={H}")
    check_balances(r, table, f"blocked H={H}")


# Unlock by withdrawal: locked start at full engagement, pulled back at 0.5 m/s. f = 1 - t / 0.014
# falls to tau_req / T_max = 0.2 (tau_R = 3: tau_req = J_H 3 / J = 2 N.m) at t_u = 0.0112, an
# instant inside a step that only the moving limit decides. Then Slipping- (H lags) with
# tau = 10 f until f = 0 at 0.014; free after. The back stop is reached at 0.026.
PULL_TU = 0.8 * (HT - Z) / PUSH_V
PULL_TZ = (HT - Z) / PUSH_V
PULL_TB = (G + HT) / PUSH_V


def pull_exact(t):
    """Exact state after the unlock, from polynomials in s = t - t_u (numpy Polynomial)."""
    s = Polynomial([0.0, 1.0])
    f = 0.2 - s / PULL_TZ  # on [t_u, t_z]
    w0 = 50.0 + 100.0 * PULL_TU
    wr = w0 + (300.0 - 1000.0 * f).integ()  # w_R' = (3 - 10 f) / J_R
    wh = w0 + (500.0 * f).integ()  # w_H' = 10 f / J_H
    phi0 = 50.0 * PULL_TU + 50.0 * PULL_TU**2
    pr, ph = phi0 + wr.integ(), phi0 + wh.integ()
    e = (10.0 * f * (wr - wh)).integ()  # integral of tau_K |w|, w < 0
    sz = PULL_TZ - PULL_TU
    out = {k: np.zeros(len(t)) for k in ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "tau")}
    for n, tn in enumerate(t):
        if tn <= PULL_TU:
            out["w_R"][n] = out["w_H"][n] = 50.0 + 100.0 * tn
            out["phi_R"][n] = out["phi_H"][n] = 50.0 * tn + 50.0 * tn**2
            out["tau"][n] = 2.0
        elif tn <= PULL_TZ:
            sn = tn - PULL_TU
            out["w_R"][n], out["w_H"][n], out["phi_R"][n], out["phi_H"][n] = wr(sn), wh(sn), pr(sn), ph(sn)
            out["E_loss"][n], out["tau"][n] = e(sn), 10 * f(sn)
        else:  # free: w_R' = 300, w_H' = 0
            q = tn - PULL_TZ
            out["w_R"][n] = wr(sz) + 300.0 * q
            out["w_H"][n] = wh(sz)
            out["phi_R"][n] = pr(sz) + wr(sz) * q + 150.0 * q**2
            out["phi_H"][n] = ph(sz) + wh(sz) * q
            out["E_loss"][n] = e(sz)
    return out


@pytest.mark.parametrize("direction", [POSITIVE, NEGATIVE])
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_conserving_port_withdrawal_unlocks_inside_a_step(dog, direction, H):
    d = DIR[direction]
    params = dict(PORT_PARAMS, linkage_travel_direction=direction, initial_state=LOCKED,
                  w_R_start=50.0, w_H_start=50.0, delta_p_start=d * (G + HT))
    log = []
    r, table = simulate(dog, params, [(0.0, dict(F_S=-d * PUSH, tau_R=3.0))], H, 0.04, log)
    t = r["time"]
    unlocks = [e[0] for e in logged_events(log) if e[1:] == ("Locked", "Slipping-")]
    assert len(unlocks) == 1 and abs(unlocks[0] - PULL_TU) <= EVENT_TIME_TOL, logged_events(log)
    if H > 1e-3:
        assert not np.any(np.isclose(t, PULL_TU, rtol=0, atol=1e-6)), "the unlock is inside a step"

    x_e = np.where(t <= PULL_TB, G + HT - PUSH_V * t,
                   PUSH / K_STOP * np.expm1(-LAMBDA * np.maximum(t - PULL_TB, 0.0)))  # back stop
    assert_close(d * r["X"], x_e, rtol=0, atol=X_TOL, what=f"dir {direction} H={H} X")
    ex = pull_exact(t)
    for name in ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "tau"):
        assert_close(r[name], ex[name], what=f"dir {direction} H={H} {name}")
    ok = away(t, [PULL_TU, PULL_TZ])
    np.testing.assert_array_equal(r["locked"][ok], (t <= PULL_TU)[ok])
    np.testing.assert_array_equal(r["mode"][ok], np.where(t <= PULL_TU, 0, -1)[ok])
    np.testing.assert_array_equal(r["engaged"][ok], (t < PULL_TZ)[ok])
    assert np.count_nonzero((t > PULL_TU) & (t < PULL_TZ)) >= 1 or H > 2e-3
    check_torque_limit(r, direction, 10.0, f"pull dir {direction} H={H}")
    check_balances(r, table, f"pull dir {direction} H={H}")


# ---------------------------------------------------------------------------------------------
# 8. Energy and momentum balance in both models, with time-varying inputs

BALANCE_RUNS = {
    # name: (params, input rows, stop time, the mode changes the run must show)
    # engages after waiting, disengages, re-engages after waiting, under torque ramps
    "two_mode": (TM_PARAMS, [
        (0.0, dict(tau_R=-0.2, tau_H=0.3, S=1.0)),
        (0.35, dict(tau_R=-0.2, tau_H=0.3, S=1.0)),  # engaged at 0.27; then tau_R ramps up
        (0.45, dict(tau_R=0.6, tau_H=0.3, S=1.0)),
        (0.45, dict(tau_R=0.6, tau_H=0.3, S=0.0)),  # released: w' = 15 - 60 < 0
        (0.5, dict(tau_R=0.6, tau_H=0.3, S=0.0)),
        (0.5, dict(tau_R=-0.5, tau_H=0.3, S=1.0)),  # w' = 65: |w| falls below the threshold
        (0.8, dict(tau_R=-0.5, tau_H=-0.5, S=1.0)),  # tau_H ramps down, engaged
    ], 0.8, [(0, 1), (1, 0), (0, 1)]),
    # x_S ramps in and out while the torques ramp: slip, lock, unlock (f T_max falls below
    # tau_req), relock
    "friction_signal": (dict(FCA_PARAMS, w_R_start=50.0), [
        (0.0, dict(tau_R=1.0, tau_H=0.0, x_S=0.005)),
        (0.1, dict(tau_R=1.0, tau_H=0.0, x_S=0.014)),
        (0.4, dict(tau_R=8.0, tau_H=-2.0, x_S=0.014)),
        (0.5, dict(tau_R=8.0, tau_H=-2.0, x_S=0.008)),
        (0.8, dict(tau_R=-1.0, tau_H=0.0, x_S=0.014)),
    ], 0.8, [(-1, 0), (0, -1), (-1, 0)]),
    # conserving port: pushed in (slip, lock), pulled out under a larger torque (unlock, the
    # linkage to the back stop), pushed in again (relock)
    "friction_port": (PORT_PARAMS, [
        (0.0, dict(tau_R=2.0, F_S=PUSH)),
        (0.1, dict(tau_R=2.0, F_S=PUSH)),
        (0.1, dict(tau_R=6.0, F_S=-30.0)),
        (0.2, dict(tau_R=6.0, F_S=-30.0)),
        (0.2, dict(tau_R=1.0, tau_H=-1.0, F_S=80.0)),
        (0.4, dict(tau_R=1.0, tau_H=-1.0, F_S=80.0)),
    ], 0.4, [(-1, 0), (0, -1), (-1, 0)]),
    # thermal port, Q_T heating: unlock as T_max(T) falls
    "thermal": (THERMAL_PARAMS, [(0.0, THERMAL_INPUTS)], THERMAL_STOP, [(0, -1)]),
}


@pytest.mark.parametrize("name", sorted(BALANCE_RUNS))
@pytest.mark.parametrize("H", [1e-4, 1e-3, 7e-3, 3e-2])
def test_energy_and_momentum_balance(dog, name, H):
    params, rows, stop, expected = BALANCE_RUNS[name]
    r, table = simulate(dog, params, rows, H, stop)
    check_balances(r, table, f"{name} H={H}")
    # the run exercises what it is meant to
    transitions = [(int(a), int(b)) for a, b in zip(r["mode"][:-1], r["mode"][1:]) if a != b]
    assert transitions == expected, transitions
    if name == "two_mode":
        assert np.count_nonzero(np.diff(r["E_loss"]) > 1e-6) == 2  # two merges with an impact loss
    else:
        assert r["E_loss"][-1] > 1.0
        t_max = t_max_table(r["T"]) if params.get("has_thermal_port") else 10.0
        check_torque_limit(r, POSITIVE, t_max, f"{name} H={H}")


# ---------------------------------------------------------------------------------------------
# 9. Step-size independence: torques, command and linkage changing at input events

def event_rows(times, values):
    """Piecewise-constant inputs: values[i] from times[i] on (input events at the times)."""
    rows = [(0.0, values[0])]
    for ti, before, after in zip(times, values[:-1], values[1:]):
        rows += [(ti, before), (ti, after)]
    return rows


STEP_RUNS = {
    # name: (params, input rows, stop time, tolerance)
    # exact (piecewise-constant accelerations): EXACT. Engages at 0.2708 (located), released at
    # 0.41, re-commanded at 0.52 with |w| = 8.25 and w' = 70: engages at 0.6305 (located).
    "two_mode": (TM_PARAMS, event_rows(
        [0.3, 0.41, 0.52, 0.77],
        [dict(tau_R=-0.2, tau_H=0.3, S=1.0), dict(tau_R=0.7, tau_H=-0.1, S=1.0),
         dict(tau_R=0.7, tau_H=-0.1, S=0.0), dict(tau_R=-0.5, tau_H=0.4, S=1.0),
         dict(tau_R=0.2, tau_H=0.2, S=1.0)]), 0.9, EXACT),
    # slips at f = 2/7, locks at 0.0744 (located) once fully engaged, unlocks at 0.23 (tau_req =
    # 11.3 > 10), locks at 0.448 (located) at f = 3/7 with |tau_req| = 2
    "friction_signal": (dict(FCA_PARAMS, w_R_start=50.0), event_rows(
        [0.05, 0.23, 0.41, 0.6],
        [dict(tau_R=1.0, x_S=0.008), dict(tau_R=1.0, tau_H=-0.5, x_S=0.014),
         dict(tau_R=16.0, tau_H=-2.0, x_S=0.014), dict(tau_R=-3.0, x_S=0.009),
         dict(tau_R=0.5, tau_H=0.5, x_S=0.011)]), 0.9, EXACT),
    # limit following the temperature: the integrator's tolerance. Unlocks at 0.4924 (heated),
    # relocks just after 0.5 (tau_R reversed, Q_T cooling), unlocks again after 0.83 (heated)
    "thermal": (dict(THERMAL_PARAMS, w_R_start=20.0, w_H_start=20.0), event_rows(
        [0.17, 0.5, 0.83],
        [dict(THERMAL_INPUTS, tau_R=10.0), dict(THERMAL_INPUTS, tau_R=40.0, tau_H=-5.0),
         dict(THERMAL_INPUTS, tau_R=-20.0, tau_H=-5.0, Q_T=-500.0), dict(THERMAL_INPUTS, tau_R=-50.0)]),
        1.1, RTOL_INTEGRATOR),
}


@pytest.mark.parametrize("name", sorted(STEP_RUNS))
def test_step_size_independence(dog, name):
    params, rows, stop, rtol = STEP_RUNS[name]
    log = []
    ref, _ = simulate(dog, params, rows, 1e-4, stop, log)
    mode_changes = [e[0] for e in logged_events(log) if e[2] in ("Engaged", "Disengaged", "Locked", "Slipping-", "Slipping+")]
    assert len(mode_changes) >= 3, f"{name}: the reference run has the mode changes {mode_changes}"
    scale = {var: max(np.max(np.abs(ref[var])), 1.0) for var in ("w_R", "w_H", "phi_R", "phi_H", "tau", "E_loss")}
    scale["w"] = max(scale["w_R"], scale["w_H"])
    scale["T"] = max(np.ptp(ref["T"]), 1.0)
    for H in (1e-3, 7e-3, 3e-2):
        r, _ = simulate(dog, params, rows, H, stop)
        i_ref, i = common_rows(ref["time"], r["time"])
        assert len(i) >= 10, f"{name} H={H}: too few common points"
        for var, s in scale.items():
            assert_close(r[var][i], ref[var][i_ref], rtol=0, atol=rtol * s, what=f"{name} H={H} vs H=1e-4: {var}")
        # discrete outputs away from the mode changes (a row within NEAR_EVENT may show either side)
        ok = away(ref["time"][i_ref], mode_changes)
        np.testing.assert_array_equal(r["mode"][i][ok], ref["mode"][i_ref][ok], err_msg=f"{name} H={H}: mode")
        np.testing.assert_array_equal(r["locked"][i][ok], ref["locked"][i_ref][ok], err_msg=f"{name} H={H}: locked")


# ---------------------------------------------------------------------------------------------
# 10. A locked start needs equal speeds

def test_locked_start_requires_equal_speeds(dog):
    log = []
    params = dict(FCA_PARAMS, initial_state=LOCKED, w_R_start=10.0, w_H_start=9.0)
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        dog.simulate(params, dog.input_table((0.0, dict(x_S=FULL_X))), 1e-3, 0.01, log=log)
    errors = [text for status, category, text in log if category == "logStatusError"]
    assert any("initial_state" in e and "w_R_start (10)" in e and "w_H_start (9)" in e for e in errors), log
    # equal speeds: accepted, and it starts locked
    r = dog.simulate(dict(params, w_H_start=10.0), dog.input_table((0.0, dict(x_S=FULL_X))), 1e-3, 0.01)
    assert np.all(r["locked"]) and np.all(r["w_R"] == 10.0) and np.all(r["w_H"] == 10.0)
