"""fmu/Cone.fmu and fmu/Dog.fmu in Model Exchange: fmpy's solvers integrate the clutches' states, and
decides its mode at the events its indicators signal (README "Model Exchange").

Expected values are the closed forms of docs/design/cone.md (conftest.cone_lock) and, where the
motion has none (friction tables, thermal mass, viscous drag), the Co-Simulation result of the same
run, whose own accuracy the other test modules prove.

Tolerances
----------
CVode (BDF with root finding) at relative tolerance 1e-10: its error on the speeds and energies is
of the order of the tolerance times their size; 1e-7 relative leaves a margin of 1000. Its roots
are located to about 100 ulp of the time: event times agree to 1e-9 s.
fmpy's Euler solver at step h (output interval h, as fmpy steps Euler from one output point to
the next): with constant torques the accelerations are constant within a mode, so Euler's speeds
are exact (linear in t) and the lock, found at the first step end past the slip's zero crossing,
merges the speeds with the angular momentum kept: the merged speed is exact to round-off. The
lock time is found within one step. E_loss, the integral of a dissipated power that falls
linearly while slipping, is a left Riemann sum: too large by h/2 times the power's fall, at most
h P(0) / 2, plus at most one step's power where the step ends past the crossing: within h P(0).

Every Dog acceptance case and scenario (DOG_CASES, scenarios/), in all four models, against
Co-Simulation with the same inputs held between input events: CVode at ME_RTOL = 1e-12, because
the backlash contact is stiff (44721 rad/s with the defaults) and its impacts carry the solver's
errors on: measured at this tolerance, the event times agree to 2e-9 s (the worst: 42 events of a
contact bouncing across the play) and the states to 2.4e-8 of their scale (the worst: the speeds
through the 30 bounces of D3); ME_EVENT_TIME_TOL = 1e-8 s and ME_RTOL_RESULT = 1e-7 leave margins
of 5 and 4. Rows within ME_NEAR_EVENT = 1e-6 s of an event may show either side of it and are left
out (and, for an output that follows an input, of that input's jumps).
"""

import math
import re

import fmpy
import numpy as np
import pytest

import scenarios  # scripts/ (conftest.py puts it on sys.path)

from conftest import cone_lock, fmu_defaults
from test_cone_acceptance import (F1_INPUTS, F1_PARAMS, F2_PARAMS, F4_PARAMS, F4_STOP, F5_INPUTS,
                                  F5_PARAMS, F6_VISC_PARAMS, F6_VISC_ROWS, VISC_PARAMS, f1_exact,
                                  f5_exact, held_inputs)
from test_cone_configurations import F3_INPUTS, F3_PARAMS, LINKAGE_PARAMS, linkage_push
from test_dog_dynamic import B, BACKLASH, MODAL  # half the default backlash; model values
from test_dog_acceptance import (FCA_PARAMS, J_H as J_H_DOG, J_R as J_R_DOG, PORT_PARAMS, PS_STOP,
                                 PUSH, PUSH_TL, SLIP_CASES, SLIP_DPHI0, SLIP_TORQUES, SLIP_X,
                                 BALANCE_RUNS, HEAT_PARAMS, HEAT_ROWS, STEP_RUNS, THERMAL_INPUTS,
                                 THERMAL_PARAMS, THERMAL_STOP,
                                 TM_PARAMS, TM_TE, TM_TORQUES, event_rows, logged_events, ps_rows,
                                 slip_exact)

OUTPUTS = ["w_B", "w_F", "w", "E_loss", "T", "tau", "mode", "locked", "P_loss", "der(w_B)",
           "der(E_loss)"]
FIXED, VELOCITY, TEMPERATURE, TEMPERATURE_VELOCITY = 1, 2, 3, 4  # FrictionModel
CONSERVING_PORT = 2  # ShiftLinkageModel


def simulate_me(fmu, solver, start_values=None, **options):
    return fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", solver=solver,
                             start_values=start_values or {}, output=OUTPUTS, **options)


def lock_row(r):
    """Index of the first locked row."""
    k = int(np.argmax(r["locked"]))
    assert r["locked"][k], "the clutch locks"
    return k


def test_the_default_engagement_with_cvode_matches_the_closed_form(cone_fmu_path):
    closed = cone_lock(fmu_defaults(cone_fmu_path))
    r = simulate_me(cone_fmu_path, "CVode", relative_tolerance=1e-10, output_interval=1e-3)
    k = lock_row(r)
    # With record_events, fmpy records the state at the located root (before the event), then
    # the state after it at the same time.
    t_event = r["time"][k - 1]
    assert abs(t_event - closed["t_slip"]) < 1e-9, (t_event, closed["t_slip"])
    assert r["time"][k] == t_event, "the row after the event is at the event time"
    for name in ("w_B", "w_F"):
        assert np.allclose(r[name][k:], closed["w_lock"], rtol=1e-7, atol=0), name
    assert math.isclose(r["E_loss"][-1], closed["E_loss"], rel_tol=1e-7)
    # Locked: no slip, no acceleration without external torque, no dissipation.
    assert np.all(r["w"][k:] == 0.0) and np.all(r["der(w_B)"][k:] == 0.0)
    assert np.all(r["mode"][:k] == -1) and np.all(r["mode"][k:] == 0)
    assert math.isclose(r["time"][-1], 0.4, abs_tol=1e-12)


@pytest.mark.parametrize("h", [1e-4, 1e-5])
def test_the_default_engagement_with_euler_matches_the_closed_form(cone_fmu_path, h):
    closed = cone_lock(fmu_defaults(cone_fmu_path))
    r = simulate_me(cone_fmu_path, "Euler", step_size=h, output_interval=h, record_events=False)
    k = lock_row(r)
    assert r["time"][k - 1] < closed["t_slip"] <= r["time"][k] + 1e-12, (r["time"][k], closed)
    w0 = fmu_defaults(cone_fmu_path)["w_B_start"]
    for name in ("w_B", "w_F"):
        assert np.allclose(r[name][k:], closed["w_lock"], rtol=0, atol=1e-12 * w0), name
    p0 = r["P_loss"][0]
    assert p0 > 900, "the engagement dissipates about 1 kW at first"
    assert abs(r["E_loss"][-1] - closed["E_loss"]) <= h * p0, (r["E_loss"][-1], closed["E_loss"])
    # The speeds are exact while slipping too: linear in t at the closed form's accelerations.
    tau_k = closed["tau_K"]
    j_b = fmu_defaults(cone_fmu_path)["J_B"]
    slipping = r["time"][:k]
    assert np.allclose(r["w_B"][:k], w0 - tau_k / j_b * slipping, rtol=0, atol=1e-9 * w0)


# The acceptance cases of docs/design/numerics.md with closed forms (test_cone_acceptance.py):
# F1 engagement (slips, locks), F2 stays locked, F5 reversal without dwell (slips through zero
# into the other direction).
ACCEPTANCE = {
    "F1": (F1_PARAMS, F1_INPUTS, 1.0, f1_exact),
    "F2": (F2_PARAMS, F1_INPUTS, 1.0, lambda t: dict(w_B=12 * t, w_F=12 * t, phi_B=6 * t**2,
                                                     phi_F=6 * t**2, E_loss=0 * t,
                                                     mode=0 * t)),
    "F5": (F5_PARAMS, F5_INPUTS, 0.02, f5_exact),
}


@pytest.mark.parametrize("case", ACCEPTANCE)
@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_acceptance_cases_in_model_exchange(cone_fmu_path, case, solver):
    params, inputs, stop, exact = ACCEPTANCE[case]
    h = stop / 1000  # output interval; Euler steps h_e = h / 10
    h_e = h / 10
    options = (dict(relative_tolerance=1e-10, output_interval=h) if solver == "CVode" else
               dict(step_size=h_e, output_interval=h_e))
    r = fmpy.simulate_fmu(str(cone_fmu_path), fmi_type="ModelExchange", solver=solver,
                          start_values=params, input=constant_inputs(inputs), stop_time=stop,
                          record_events=False, output=OUTPUTS + ["phi_B", "phi_F"], **options)
    t = r["time"]
    ex = exact(t)
    for name in ("w_B", "w_F", "phi_B", "phi_F", "E_loss"):
        scale = max(1.0, np.max(np.abs(ex[name])))
        if solver == "CVode":
            # its tolerance times the quantity's size (a margin of 1000)
            bound = 1e-7 * scale
        elif name in ("w_B", "w_F"):
            # Linear in each mode, so exact; the event is found at the first step end past it,
            # so the new mode starts up to one step late: off by at most two steps of the
            # largest acceleration (the closed form's slopes, away from the kink).
            rate = np.max(np.abs(np.diff(ex[name]) / np.diff(t)))
            bound = 2 * h_e * rate + 1e-9 * scale
        else:
            # Quadratic in each mode: Euler's left sums of their linear rates are off by h_e / 2
            # times the rate's change within each mode, plus the late event's step of rate.
            rates = np.diff(ex[name]) / np.diff(t)
            bound = h_e * (np.ptp(rates) + 2 * np.max(np.abs(rates))) + 1e-9 * scale
        err = np.max(np.abs(r[name] - ex[name]))
        assert err <= bound, f"{case} {solver} {name}: {err:.3e} > {bound:.3e}"
    # The mode of each row: CVode's located events make them all agree; Euler's can differ in
    # the one row of the event.
    wrong = np.count_nonzero(r["mode"] != ex["mode"])
    assert wrong <= (0 if solver == "CVode" else 1), f"{case} {solver}: {wrong} rows"


# Runs in every friction model with constant inputs, which slip and lock: F1's unit radius
# (tau = mu N), external torques, viscous drag and heat flow.
UNIT_RADIUS = dict(alpha=math.pi / 2, d_i=0.0, d_o=3.0)
BASE = dict(UNIT_RADIUS, J_B=0.05, J_F=0.2, w_B_start=100.0, w_F_start=0.0, mu_kinetic=0.2,
            mu_static=0.25, c_visc=0.05, thermal_mass=20.0)
INPUTS = dict(tau_B=5.0, tau_F=-2.0, N=100.0, Q_H=100.0)
TABLES = dict(n_w=3, n_T=3, interpolation_method=1, extrapolation_method=1)
RUNS = {
    "Fixed": dict(BASE, friction_model=FIXED),
    "VelocityDependent": dict(BASE, **TABLES, friction_model=VELOCITY, mu_static=0.35),
    "TemperatureDependent": dict(BASE, **TABLES, friction_model=TEMPERATURE),
    "TemperatureVelocityDependent": dict(BASE, **TABLES, friction_model=TEMPERATURE_VELOCITY),
}


def constant_inputs(values):
    names = ("tau_B", "tau_F", "N", "F_S", "Q_H")
    table = np.zeros(2, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    table["time"] = [0.0, 1.0]
    for name in names:
        table[name] = values.get(name, 0.0)
    return table


@pytest.mark.parametrize("name", RUNS)
def test_model_exchange_matches_co_simulation_in_every_friction_model(cone_fmu_path, name):
    params = RUNS[name]
    table = constant_inputs(INPUTS)
    common = dict(start_values=params, input=table, stop_time=1.0, output_interval=1e-3,
                  relative_tolerance=1e-10, output=OUTPUTS)
    cs = fmpy.simulate_fmu(str(cone_fmu_path), **common)
    me = fmpy.simulate_fmu(str(cone_fmu_path), fmi_type="ModelExchange", solver="CVode",
                           record_events=False, **common)
    assert np.array_equal(cs["time"], me["time"])
    assert np.array_equal(cs["mode"], me["mode"]), name
    assert len(set(cs["mode"])) >= 2, "the run changes mode"
    for quantity in ("w_B", "w_F", "E_loss", "T"):
        scale = max(1.0, np.max(np.abs(cs[quantity])))
        err = np.max(np.abs(me[quantity] - cs[quantity]))
        assert err <= 1e-7 * scale, f"{name}: {quantity} differs by {err:.3e} (scale {scale})"


def test_a_locked_clutch_unlocks_under_a_rising_torque_at_the_closed_form_time(cone_fmu_path):
    # Locked at 50 rad/s, tau_B rising linearly from 0 to 60 N.m over 1 s (fmpy interpolates the
    # input table linearly wherever the solver evaluates), no tau_F: F needs
    # J_F / (J_B + J_F) tau_B = 48 t N.m to stay locked, the static limit is mu_S N r_eff = 25 N.m,
    # so the clutch unlocks at t = 25 / 48 s (F lags: Slipping-, mode -1).
    params = dict(BASE, friction_model=FIXED, initial_state=2, w_B_start=50.0, w_F_start=50.0,
                  c_visc=0.0)
    table = constant_inputs(dict(N=100.0))
    table["tau_B"] = [0.0, 60.0]
    r = fmpy.simulate_fmu(str(cone_fmu_path), fmi_type="ModelExchange", solver="CVode",
                          start_values=params, input=table, stop_time=1.0, output_interval=1e-3,
                          relative_tolerance=1e-10, output=OUTPUTS)
    k = int(np.argmax(r["mode"] != 0))
    assert r["mode"][k] == -1 and np.all(r["locked"][:k])
    assert r["time"][k] == r["time"][k - 1], "the event's two rows"
    assert abs(r["time"][k] - 25 / 48) < 1e-9, r["time"][k]
    # (Only the event time has a closed form here: fmpy's CVode applies the inputs where it
    # evaluates the event indicators, not in its right-hand side calls, so its speeds follow
    # the ramp in steps. The locked clutch's indicators depend on the inputs alone.)


def test_a_rising_normal_force_presses_the_cone_where_it_reaches_the_threshold(cone_fmu_path):
    # N ramps from 0 to 200 N over 0.4 s in the default engagement: the normal force acts from
    # where it reaches F_threshold = 1 N, t = 2 ms, an event of the host's time (the input is
    # not held as in Co-Simulation); then the clutch slips and locks as the torque grows.
    table = constant_inputs(dict())
    table["time"] = [0.0, 0.4]
    table["N"] = [0.0, 200.0]
    log = []

    def logger(_env, _instance, status, category, message):
        log.append(message.decode())

    r = fmpy.simulate_fmu(str(cone_fmu_path), fmi_type="ModelExchange", solver="CVode",
                          input=table, output_interval=1e-3, relative_tolerance=1e-10,
                          output=OUTPUTS + ["F_N", "engaged"], logger=logger, debug_logging=True)
    pressed = [m for m in log if "-> normal force at or above F_threshold" in m]
    assert len(pressed) == 1, log[:20]
    t_pressed = float(pressed[0].split("t = ")[1].split(":")[0])
    assert abs(t_pressed - 1.0 / 500.0) < 1e-9, pressed
    k = int(np.argmax(r["engaged"]))
    assert np.all(r["F_N"][:k] == 0.0) and r["time"][k] == pytest.approx(2e-3, abs=1e-9)
    assert r["locked"][-1], "the growing friction torque locks the clutch"


@pytest.mark.parametrize("direction, sign", [(1, 1.0), (2, -1.0)])
def test_the_shift_linkage_pushes_the_cone_in_at_the_closed_form(cone_fmu_path, direction, sign):
    # The linkage position X is the seventh state; free, it travels at F_S / b, meets the cup
    # at t_c = gap b / F_S = 3 ms and then relaxes at lambda = k / (b + c) onto
    # gap + F_S / k, pressing the cone with the contact force (linkage_push of
    # test_cone_configurations.py, which Co-Simulation matches). CVode at rtol 1e-10 with the
    # position's nominal 1 mm: X to 1e-9 m, the normal force (k times a position error) to
    # 1e6 N/m * 1e-9 m = 1e-3 N.
    params = dict(LINKAGE_PARAMS, linkage_travel_direction=direction)
    table = constant_inputs(dict(tau_B=5.0, tau_F=-2.0, F_S=100.0 * sign))
    r = fmpy.simulate_fmu(str(cone_fmu_path), fmi_type="ModelExchange", solver="CVode",
                          start_values=params, input=table, stop_time=0.05, output_interval=1e-4,
                          relative_tolerance=1e-10, output=OUTPUTS + ["X", "F_N", "engaged"])
    x_e, n = linkage_push(100.0, r["time"])
    assert np.max(np.abs(sign * r["X"] - x_e)) < 1e-9
    # The force jumps at the contact (the stop's damping takes c / (b + c) of F_S at once):
    # the two rows fmpy records at the event are left out.
    t_c = 3e-3
    apart = np.abs(r["time"] - t_c) > 1e-9
    assert np.max(np.abs(r["F_N"] - n)[apart]) < 1e-3
    k = int(np.argmax(r["engaged"]))
    assert abs(r["time"][k] - t_c) < 1e-9 and np.all(r["F_N"][:k] == 0.0)
    assert r["F_N"][k] == pytest.approx(100.0 * 1000.0 / 1100.0, rel=1e-6), "c F_S / (b + c)"
    assert abs(r["F_N"][-1] - 100.0) < 1e-3 and r["locked"][-1]


# ---------------------------------------------------------------------------------------------
# Dog.fmu: closed forms in Model Exchange

DOG_NAMES = ("tau_R", "tau_H", "S", "x_S", "F_S", "Q_T")
DOG_OUTPUTS = ["w_R", "w_H", "w", "phi_R", "phi_H", "E_loss", "T", "X", "mode", "engaged",
               "locked", "tau"]


def dog_inputs(values):
    table = np.zeros(2, dtype=[("time", np.float64)] + [(n, np.float64) for n in DOG_NAMES])
    table["time"] = [0.0, 1.0]
    for name in DOG_NAMES:
        table[name] = values.get(name, 0.0)
    return table


def simulate_dog_me(fmu, params, inputs, stop, h=1e-3, **options):
    return fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode",
                             start_values=params, input=dog_inputs(inputs), stop_time=stop,
                             output_interval=h, relative_tolerance=1e-10, output=DOG_OUTPUTS,
                             **options)


def test_dog_two_mode_engages_at_the_speed_threshold(dog_fmu_path):
    # The command from the start, the shafts 10 rad/s apart closing at 35 rad/s^2: engaged
    # where |w| reaches w_threshold, t_e = (10 - w_threshold) / 35 (test_dog_acceptance.py),
    # the speeds merged with the angular momentum kept.
    r = simulate_dog_me(dog_fmu_path, TM_PARAMS, dict(TM_TORQUES, S=1.0), 0.5)
    k = int(np.argmax(r["engaged"]))
    assert r["engaged"][k] and abs(r["time"][k] - TM_TE) < 1e-9, r["time"][k]
    assert r["time"][k - 1] == r["time"][k], "the event's two rows"
    w_r, w_h = r["w_R"][k - 1], r["w_H"][k - 1]
    merged = (J_R_DOG * w_r + J_H_DOG * w_h) / (J_R_DOG + J_H_DOG)
    assert r["w_R"][k] == pytest.approx(merged, rel=1e-12) and r["w_R"][k] == r["w_H"][k]
    # Free before it at -20 and 15 rad/s^2 (exact for CVode to its tolerance).
    t = r["time"][:k]
    assert np.allclose(r["w_R"][:k], 100.0 - 20.0 * t, rtol=1e-8, atol=0)


@pytest.mark.parametrize("h", [1e-4, 1e-5])
def test_dog_two_mode_with_euler_engages_within_a_step_of_the_threshold(dog_fmu_path, h):
    # As above with fmpy's Euler at step h: the accelerations are constant while free, so the
    # speeds are exact; the engagement comes at the first step end past TM_TE, the merge keeps
    # the angular momentum (to round-off), and afterwards the shafts turn together.
    r = fmpy.simulate_fmu(str(dog_fmu_path), fmi_type="ModelExchange", solver="Euler",
                          step_size=h, output_interval=h, start_values=TM_PARAMS,
                          input=dog_inputs(dict(TM_TORQUES, S=1.0)), stop_time=0.5,
                          output=DOG_OUTPUTS, record_events=False)
    k = int(np.argmax(r["engaged"]))
    assert r["time"][k - 1] < TM_TE <= r["time"][k] + 1e-12, (r["time"][k], TM_TE)
    t = r["time"][:k]
    assert np.allclose(r["w_R"][:k], 100.0 - 20.0 * t, rtol=0, atol=1e-11 * 100.0)
    assert np.allclose(r["w_H"][:k], 90.0 + 15.0 * t, rtol=0, atol=1e-11 * 100.0)
    momentum = J_R_DOG * r["w_R"] + J_H_DOG * r["w_H"]
    impulse = (TM_TORQUES["tau_R"] + TM_TORQUES["tau_H"]) * r["time"]
    assert np.allclose(momentum - impulse, momentum[0], rtol=0, atol=1e-11 * abs(momentum[0]))
    assert np.all(r["w_R"][k:] == r["w_H"][k:])


@pytest.mark.parametrize("case", sorted(SLIP_CASES))
def test_dog_friction_approximation_slips_then_locks_at_the_closed_form(dog_fmu_path, case):
    wr0, wh0, *_ = SLIP_CASES[case]
    params = dict(FCA_PARAMS, w_R_start=wr0, w_H_start=wh0, delta_phi_start=SLIP_DPHI0)
    r = simulate_dog_me(dog_fmu_path, params, dict(SLIP_TORQUES, x_S=SLIP_X), 0.5,
                        record_events=False)
    ex = slip_exact(r["time"], case)
    for name in ("w_R", "w_H", "phi_R", "phi_H", "E_loss"):
        scale = max(1.0, np.max(np.abs(ex[name])))
        err = np.max(np.abs(r[name] - ex[name]))
        assert err <= 1e-7 * scale, f"{case} {name}: {err:.3e}"
    assert np.allclose(r["X"], SLIP_X, rtol=1e-15, atol=0), "x_S prescribes the linkage"


def test_dog_conserving_port_push_engages_and_locks_at_the_closed_form(dog_fmu_path):
    # The linkage (the state x_linkage) travels at F_S / b to the teeth, the torque limit
    # follows the overlap, and the slip reaches zero at PUSH_TL (test_dog_acceptance.py); then
    # both shafts turn at 100 / 3 rad/s.
    r = simulate_dog_me(dog_fmu_path, PORT_PARAMS, dict(F_S=PUSH), 0.12, h=1e-4)
    k = int(np.argmax(r["locked"]))
    assert r["locked"][k] and abs(r["time"][k] - PUSH_TL) < 1e-8, (r["time"][k], PUSH_TL)
    assert r["w_R"][-1] == pytest.approx(100.0 / 3.0, rel=1e-8)
    assert r["w_H"][-1] == pytest.approx(100.0 / 3.0, rel=1e-8)


def test_dog_modal_model_matches_co_simulation(dog_fmu_path):
    # Blocked until the speeds are close, then engaged (test_dog_dynamic.py); no closed form
    # for the whole run: against Co-Simulation at the same tolerance.
    params = dict(torque_transmission_model=4, w_R_start=100.0, w_H_start=90.0)
    inputs = dict(tau_H=2.0, F_S=100.0)
    common = dict(start_values=params, input=dog_inputs(inputs), stop_time=0.1,
                  output_interval=1e-3, relative_tolerance=1e-10, output=DOG_OUTPUTS)
    cs = fmpy.simulate_fmu(str(dog_fmu_path), **common)
    me = fmpy.simulate_fmu(str(dog_fmu_path), fmi_type="ModelExchange", solver="CVode",
                           record_events=False, **common)
    assert np.array_equal(cs["mode"], me["mode"])
    assert {0, 2, 3} <= set(cs["mode"]), set(cs["mode"])
    for name in ("w_R", "w_H", "X"):
        scale = max(1e-3, np.max(np.abs(cs[name])))
        err = np.max(np.abs(me[name] - cs[name]))
        assert err <= 1e-7 * scale, f"{name}: {err:.3e}"


# Every Dog acceptance case (the runs of test_dog_acceptance.py and test_dog_dynamic.py, in all
# four models): Model Exchange against Co-Simulation, whose exactness those modules prove
# against closed forms, with the inputs as Co-Simulation holds them over each step (`dog_table`:
# the temperature rise's ramp is the one input that is not constant between input events).
BACKLASH_PORT = dict(torque_transmission_model=BACKLASH, shift_linkage_model=CONSERVING_PORT)
TM_SIGNAL = dict(TM_PARAMS, two_mode_shift_linkage_model=2, w_R_start=10.0, w_H_start=10.2,
                 delta_phi_start=-0.2)
DOG_CASES = {
    # name: (start values, input rows, stop time, output interval)
    **{f"step_runs {name}": (params, rows, stop, 1e-3)
       for name, (params, rows, stop, _) in STEP_RUNS.items()},
    "two-mode physical signal +": (dict(TM_SIGNAL, linkage_travel_direction=1), ps_rows(1.0),
                                   PS_STOP, 1e-3),
    "two-mode physical signal -": (dict(TM_SIGNAL, linkage_travel_direction=2), ps_rows(-1.0),
                                   PS_STOP, 1e-3),
    "default run": ({}, [(0.0, dict(S=1.0, x_S=0.013))], 0.1, 1e-3),
    **{f"friction slip {case} then lock": (
        dict(FCA_PARAMS, w_R_start=SLIP_CASES[case][0], w_H_start=SLIP_CASES[case][1],
             delta_phi_start=SLIP_DPHI0), [(0.0, dict(SLIP_TORQUES, x_S=SLIP_X))], 0.5, 1e-3)
       for case in sorted(SLIP_CASES)},
    "port push engages and locks": (PORT_PARAMS, [(0.0, dict(F_S=PUSH))], 0.12, 1e-4),
    "thermal unlock": (THERMAL_PARAMS, [(0.0, THERMAL_INPUTS)], THERMAL_STOP, 1e-3),
    "thermal table extrapolated linearly": (dict(THERMAL_PARAMS, extrapolation_method=1),
                                            [(0.0, THERMAL_INPUTS)], 1.5, 1e-3),
    "thermal table held at its ends": (dict(THERMAL_PARAMS, extrapolation_method=2),
                                       [(0.0, THERMAL_INPUTS)], 1.5, 1e-3),
    "temperature rise under heating and cooling": (HEAT_PARAMS, HEAT_ROWS, 0.6, 1e-3),
    "port blocked while the speeds differ": (dict(PORT_PARAMS, delta_w_threshold=50.0),
                                             [(0.0, dict(F_S=PUSH, tau_H=9.0))], 0.2, 1e-3),
    "port withdrawal unlocks": (dict(PORT_PARAMS, initial_state=2, w_R_start=50.0,
                                     w_H_start=50.0, delta_p_start=0.013),
                                [(0.0, dict(F_S=-PUSH, tau_R=3.0))], 0.04, 1e-4),
    "modal blocked until the speeds are close": (
        dict(torque_transmission_model=MODAL, w_R_start=100.0, w_H_start=90.0),
        [(0.0, dict(tau_H=2.0, F_S=100.0, x_S=0.013))], 0.1, 1e-4),
    "backlash D1 damped impact": (
        dict(torque_transmission_model=BACKLASH, initial_state=2, delta_phi_start=B,
             w_R_start=0.0, w_H_start=10.0), [(0.0, dict(x_S=0.013))], 2e-3, 1e-5),
    "backlash D2 nearly undamped impact": (
        dict(torque_transmission_model=BACKLASH, initial_state=2, delta_phi_start=B,
             w_R_start=0.0, w_H_start=10.0, C_backlash=1e-9), [(0.0, dict(x_S=0.013))], 2e-3,
        1e-5),
    "backlash D3 steady deflection": (
        dict(torque_transmission_model=BACKLASH, initial_state=2, w_R_start=50.0,
             w_H_start=50.0), [(0.0, dict(tau_R=100.0, tau_H=-100.0, x_S=0.013))], 0.02, 1e-4),
    "backlash bouncing across the play": (
        dict(torque_transmission_model=BACKLASH, initial_state=2, w_R_start=0.0,
             w_H_start=0.0), [(0.0, dict(tau_H=10.0, x_S=0.013))], 0.1, 1e-3),
    "backlash waits for alignment": (
        dict(torque_transmission_model=BACKLASH, w_R_start=100.0, w_H_start=110.0,
             delta_phi_start=20.0 * math.pi / 180), [(0.0, dict(x_S=0.013))], 0.07, 1e-4),
    "backlash signal withdrawn under load": (
        dict(torque_transmission_model=BACKLASH, initial_state=2, w_R_start=50.0,
             w_H_start=50.0, delta_phi_start=B),
        event_rows([0.01], [dict(tau_H=200.0, x_S=0.013), dict(tau_H=200.0, x_S=0.005)]), 0.03,
        1e-4),
    "backlash port held at the teeth": (
        dict(BACKLASH_PORT, w_R_start=100.0, w_H_start=110.0,
             delta_phi_start=20.0 * math.pi / 180), [(0.0, dict(F_S=100.0))], 0.1, 1e-4),
    **{f"backlash port pulled with {pull} N under {load} N.m": (
        dict(BACKLASH_PORT, initial_state=2, w_R_start=50.0, w_H_start=50.0,
             delta_phi_start=B if load else 0.0),
        event_rows([0.01], [dict(tau_H=load), dict(tau_H=load, F_S=-pull)]), 0.06, 1e-4)
       for load in (0.0, 200.0) for pull in (80.0, 150.0)},
}


ME_RTOL = 1e-12
ME_EVENT_TIME_TOL = 1e-8
ME_NEAR_EVENT = 1e-6
ME_RTOL_RESULT = 1e-7


def apart_from(t, times, near):
    """Rows farther than `near` from every time."""
    return np.all([np.abs(t - te) > near for te in times], axis=0)


def assert_model_exchange_matches(runner, params, table, stop, h, quantities,
                                  rtol_result=None):
    """Runs `runner`'s FMU in Co-Simulation and in Model Exchange (CVode at ME_RTOL) and
    compares the events each logs and the `quantities` (a name: its scale) at the rows away
    from events and input jumps."""
    cs_log, me_log = [], []
    # (Co-Simulation at the same tolerance: its own integrator follows the motions it has no
    # closed form for, such as a torque limit that follows the temperature.)
    cs = runner.simulate(params, table, h, stop, log=cs_log, relative_tolerance=ME_RTOL)
    me = runner.simulate(params, table, h, stop, log=me_log, fmi_type="ModelExchange",
                         solver="CVode", relative_tolerance=ME_RTOL, record_events=False)
    cs_events, me_events = logged_events(cs_log), logged_events(me_log)
    assert cs_events, "the run changes its discrete state"
    # Every state Co-Simulation enters, Model Exchange enters at the same time. Besides, it
    # may only pass through a regime for 1e-16 s where Co-Simulation's location tolerance
    # (1e-13 s) steps over it, or let the slip enter the w_tol band at an instant of its own
    # where Co-Simulation decides the band with the lock that follows (measured: 0.2-1.6 us
    # before it; at most 5 us asserted).
    unmatched = list(me_events)
    for t_cs, _, new in cs_events:
        near = [e for e in unmatched if e[2] == new and abs(e[0] - t_cs) <= ME_EVENT_TIME_TOL]
        assert near, f"-> {new} at t = {t_cs}: not so in Model Exchange, {me_events}"
        unmatched.remove(near[0])
    for t_me, old, new in unmatched:
        at_a_cs_event = min(abs(t_me - e[0]) for e in cs_events) <= ME_EVENT_TIME_TOL
        band_before_a_lock = new == "|w| within w_tol" and any(
            0 <= e[0] - t_me <= 5e-6 for e in cs_events)
        assert at_a_cs_event or band_before_a_lock, (t_me, old, new, cs_events)
    assert np.array_equal(cs["time"], me["time"])
    # The states and modes at the rows away from the events; what follows an input (X where
    # x_S prescribes it) also away from that input's jumps, where a row of Co-Simulation shows
    # the value before the jump and Model Exchange the one after it.
    apart = apart_from(cs["time"], [e[0] for e in cs_events], ME_NEAR_EVENT)
    assert np.count_nonzero(apart) >= len(apart) // 2, "most rows are compared"
    t = table["time"]
    followed = [n for n in ("x_S",) if n in table.dtype.names]
    jumps = [t[i] for i in range(len(t) - 1)
             if t[i] == t[i + 1] and any(table[n][i] != table[n][i + 1] for n in followed)]
    apart_inputs = apart & apart_from(cs["time"], jumps, ME_NEAR_EVENT)
    assert np.array_equal(cs["mode"][apart], me["mode"][apart])
    for quantity, scale in quantities.items():
        rows = apart_inputs if quantity in INPUT_FOLLOWERS else apart
        if not rows.any():
            continue
        scale = scale or max(1.0, np.max(np.abs(cs[quantity])))
        err = np.max(np.abs(me[quantity] - cs[quantity])[rows])
        bound = (rtol_result or ME_RTOL_RESULT) * scale
        assert err <= bound, f"{quantity} differs by {err:.3e} (scale {scale})"


def test_dog_backlash_impact_with_euler_converges_to_the_closed_form(dog_fmu_path):
    # docs/design/numerics.md D1 (test_dog_dynamic.py): engaged at the positive flank, closing
    # at 10 rad/s, the damped contact lasts 7.198710668e-5 s and returns the teeth at
    # -0.588190793 times their speed. The contact oscillates at sqrt(k / J_eff) = 44721 rad/s:
    # explicit Euler needs steps far below its period. Its error is of first order: four times
    # smaller steps, four times smaller errors (to the next order's share, within 10 %), and
    # below 1 % at 1e-7 s (1/1400 of the period).
    params = dict(torque_transmission_model=BACKLASH, initial_state=2, delta_phi_start=B,
                  w_R_start=0.0, w_H_start=10.0)
    errors = []
    for h in (1e-7, 2.5e-8):
        r = fmpy.simulate_fmu(str(dog_fmu_path), fmi_type="ModelExchange", solver="Euler",
                              step_size=h, output_interval=h, start_values=params,
                              stop_time=2e-4, output=["w", "dphi", "mode"], record_events=False)
        assert r["mode"][-1] == 2, "back in free play"
        w_out = float(r["w"][-1])
        # free play after the contact: dphi = b + w_out (t - t_out)
        t_out = float(r["time"][-1] - (r["dphi"][-1] - B) / w_out)
        errors.append((abs(-w_out / 10.0 - 0.588190793), abs(t_out - 7.198710668e-5)))
    (dw1, dt1), (dw2, dt2) = errors
    assert dw1 < 1e-2 * 0.588 and dt1 < 1e-2 * 7.2e-5, errors
    assert 3.6 < dw1 / dw2 < 4.4 and 3.6 < dt1 / dt2 < 4.4, errors


# Outputs that may follow an input at once: the linkage position where x_S prescribes it (left
# out at the jumps of x_S).
INPUT_FOLLOWERS = ("X",)

# The quantities compared, with their scales (None: the largest magnitude in the run, at least
# 1): the linkage positions on the scale of the Dog's full travel (13 mm).
DOG_QUANTITIES = dict(w_R=None, w_H=None, phi_R=None, phi_H=None, E_loss=None, T=None, X=0.013)
CONE_QUANTITIES = dict(w_B=None, w_F=None, phi_B=None, phi_F=None, E_loss=None, T=None,
                       X=0.013)


def dog_table(dog, rows, h, stop):
    """The input table of `rows`, held over the steps h where it ramps."""
    table = dog.input_table(*rows)
    ramps = any(t0 != t1 and v0 != v1 for (t0, v0), (t1, v1) in zip(rows, rows[1:]))
    return held_table(dog, table, h, stop) if ramps else table


@pytest.mark.parametrize("name", DOG_CASES)
def test_dog_model_exchange_matches_co_simulation(dog, name):
    params, rows, stop, h = DOG_CASES[name]
    table = dog_table(dog, rows, h, stop)
    assert_model_exchange_matches(dog, params, table, stop, h, DOG_QUANTITIES)


@pytest.mark.parametrize("name", BALANCE_RUNS)
def test_dog_balance_runs_in_model_exchange_match_co_simulation(dog, name):
    # The energy and momentum balance runs of test_dog_acceptance.py (torque, position and
    # force ramps), with the inputs held as Co-Simulation holds them over 1 ms steps.
    params, rows, stop, _ = BALANCE_RUNS[name]
    table = held_table(dog, dog.input_table(*rows), 1e-3, stop)
    assert_model_exchange_matches(dog, params, table, stop, 1e-3, DOG_QUANTITIES)


def test_a_table_left_with_extrapolation_error_fails_where_co_simulation_fails(dog):
    # The thermal table with extrapolation_method = Error: the temperature leaves its range
    # [300, 400] K at the same time in both interfaces, and the call that meets it fails with
    # the same message (fmi2DoStep there; in Model Exchange the event at the table's end).
    params = dict(THERMAL_PARAMS, extrapolation_method=3)
    table = dog.input_table((0.0, THERMAL_INPUTS))
    times = {}
    for fmi_type, options in (("CoSimulation", {}),
                              ("ModelExchange", dict(solver="CVode", relative_tolerance=ME_RTOL))):
        log = []
        with pytest.raises(Exception):
            dog.simulate(params, table, 1e-3, 1.5, log=log, fmi_type=fmi_type, **options)
        errors = [text for status, category, text in log if category == "logStatusError"]
        found = [re.search(r"^(fmi2\w+): .*at t = ([-+0-9.eE]+): T \(([-+0-9.eE]+)\) is outside "
                           r"the range \[300, 400\] of temperature_vector "
                           r"\(extrapolation_method = Error\)", e) for e in errors]
        (m,) = [m for m in found if m]
        times[fmi_type] = (m.group(1), float(m.group(2)), float(m.group(3)))
    (f_cs, t_cs, temp_cs), (f_me, t_me, temp_me) = times["CoSimulation"], times["ModelExchange"]
    assert f_cs == "fmi2DoStep" and f_me.startswith("fmi2"), times
    assert abs(t_me - t_cs) <= ME_EVENT_TIME_TOL, times
    assert abs(temp_me - 400.0) <= 1e-6 and abs(temp_cs - 400.0) <= 1e-6, times


def test_a_locked_start_with_different_speeds_is_refused_as_in_co_simulation(dog):
    log = []
    params = dict(FCA_PARAMS, initial_state=2, w_R_start=10.0, w_H_start=9.0)
    with pytest.raises(Exception):
        dog.simulate(params, dog.input_table((0.0, dict(x_S=0.013))), 1e-3, 0.01, log=log,
                     fmi_type="ModelExchange", solver="CVode")
    assert any("fmi2ExitInitializationMode: initial_state = Locked requires w_R_start (10) to "
               "equal w_H_start (9)" in text for _, _, text in log), log


# The rattle's impacts amplify the differences of the two solutions (the times at which the
# teeth hit agree to 4e-11 s at the first impact, 2e-10 s at the 17th and 2e-7 s from the 25th
# on, where the speeds differ by 6e-4 of their size): compared over its first 0.1 s (8
# impacts), where its states agree to 7e-6 of their scale (measured: w_H, the light shaft,
# sampled within a contact, where its speed swings by 1e5 rad/s^2; 3e-5 leaves a margin of 4).
SCENARIO_HORIZON = {"rattle": 0.1}
SCENARIO_RTOL = {"rattle": 3e-5}


def held_table(runner, table, h, stop):
    """`table`'s inputs as Co-Simulation holds them over each step h, as an input table with an
    input event at every step (so that Model Exchange sees the inputs Co-Simulation uses)."""
    steps = np.arange(0.0, stop - 0.5 * h, h)
    held = held_inputs(table, steps)
    values = [{n: float(held[n][k]) for n in held} for k in range(len(steps))]
    return runner.input_table(*event_rows(steps[1:], values))


@pytest.mark.parametrize("name", scenarios.names())
def test_every_scenario_in_model_exchange_matches_co_simulation(cone, dog, name):
    scenario = scenarios.load(name)
    h = scenario["output_interval"]
    stop = SCENARIO_HORIZON.get(name, scenario["stop_time"])
    runner = dog if scenario["fmu"] == "Dog" else cone
    quantities = DOG_QUANTITIES if scenario["fmu"] == "Dog" else CONE_QUANTITIES
    table = held_table(runner, scenarios.read_input(name), h, stop)
    assert_model_exchange_matches(runner, scenario["start_values"], table, stop, h, quantities,
                                  SCENARIO_RTOL.get(name))


# fmpy's Euler solver on every case and scenario of both FMUs but the backlash model's (its tooth
# contact rings at 44721 rad/s: explicit Euler is unstable above h = 2 beta / omega^2 = 1e-5 s
# and needs 1e-7 s for 1 %, test_dog_backlash_impact_with_euler_converges_to_the_closed_form),
# at steps h_e of a quarter and a sixteenth of the output interval, against Co-Simulation at
# the rows common to both, away from Co-Simulation's events by two of the longer steps (Euler
# finds an event at the first step end past it). Euler's global error on a state is about
# h_e / 2 times the total variation of its rate over the run (its left sums are off by half a
# step of each change of the rate, and an event found up to a step late shifts the state by a
# step of the rate's change there), and a merge found up to a step late changes the loss it
# takes by a part of it. At both steps each state stays within 4 h_e times that variation plus
# half its largest jump at an event (measured: at most 1.44 h_e times the variation, and 0.14
# of the jump where the loss comes from merges alone; exact motions stay at round-off, 1e-10
# of the scale).
EULER_STATES = {"Dog": ("w_R", "w_H", "phi_R", "phi_H", "E_loss", "T"),
                "Cone": ("w_B", "w_F", "phi_B", "phi_F", "E_loss", "T")}


def assert_euler_converges(runner, params, table, stop, h):
    cs_log = []
    cs = runner.simulate(params, table, h, stop, log=cs_log)
    events = [e[0] for e in logged_events(cs_log)]
    t = cs["time"]
    apart = apart_from(t, events, 2 * h / 4)
    assert np.count_nonzero(apart) >= 10
    states = EULER_STATES[runner.fmu_path.stem]
    errors = {}
    for h_e in (h / 4, h / 16):
        me = fmpy.simulate_fmu(runner.unzipdir, model_description=runner.model_description,
                               fmi_type="ModelExchange", solver="Euler", step_size=h_e,
                               output_interval=h_e, start_values=dict(params), input=table,
                               stop_time=stop, record_events=False)
        rows = np.rint(t / h_e).astype(int)
        assert np.allclose(me["time"][rows], t, rtol=0, atol=1e-9)
        errors[h_e] = {q: np.max(np.abs(me[q][rows] - cs[q])[apart]) for q in states}
    near = ~apart
    smooth = ~(near[:-1] | near[1:])
    for e in events:
        smooth &= ~((t[:-1] <= e) & (e <= t[1:]))
    for q in states:
        scale = max(1.0, np.max(np.abs(cs[q])))
        # The total variation of the state's rate between events and across them, and the
        # largest jump it makes at an event (a merge's loss).
        tv = np.sum(np.abs(np.diff((np.diff(cs[q]) / np.diff(t))[smooth])))
        dq = np.abs(np.diff(cs[q]))
        jump = max([np.max(dq[(t[:-1] <= e) & (e <= t[1:])]) for e in events], default=0.0)
        for h_e, error in errors.items():
            bound = 4 * h_e * tv + 0.5 * jump + 1e-10 * scale
            assert error[q] <= bound, (q, h_e, error[q], tv, jump)


@pytest.mark.parametrize("name", [n for n in DOG_CASES if "backlash" not in n])
def test_dog_cases_with_euler_converge_to_co_simulation(dog, name):
    params, rows, stop, h = DOG_CASES[name]
    assert_euler_converges(dog, params, dog_table(dog, rows, h, stop), stop, h)


# The Cone's acceptance cases that the closed-form tests above leave out (test_cone_acceptance.py,
# test_cone_configurations.py): the unlock by a torque ramp, viscous drag, the unlock by heating
# inside a step, and the run of slips, locks and unlocks under torque steps, ramps and a normal
# force taken away and reapplied; the inputs held over 1 ms steps.
CONE_CASES = {
    "F4 unlock by an input ramp": (F4_PARAMS, [(0.0, dict(tau_B=0.0, N=120.0)),
                                               (F4_STOP, dict(tau_B=100.0 * F4_STOP, N=120.0))],
                                   F4_STOP),
    "viscous drag": (VISC_PARAMS, [(0.0, F1_INPUTS)], 1.0),
    "F3 unlock by heating inside a step": (F3_PARAMS, [(0.0, F3_INPUTS)], 1.0),
    "F6 slips, locks and unlocks": (F6_VISC_PARAMS, F6_VISC_ROWS, 1.2),
}


@pytest.mark.parametrize("name", CONE_CASES)
def test_cone_model_exchange_matches_co_simulation(cone, name):
    params, rows, stop = CONE_CASES[name]
    table = held_table(cone, cone.input_table(*rows), 1e-3, stop)
    assert_model_exchange_matches(cone, params, table, stop, 1e-3, CONE_QUANTITIES)


@pytest.mark.parametrize("name", BALANCE_RUNS)
def test_dog_balance_runs_with_euler_converge_to_co_simulation(dog, name):
    params, rows, stop, _ = BALANCE_RUNS[name]
    table = held_table(dog, dog.input_table(*rows), 1e-3, stop)
    assert_euler_converges(dog, params, table, stop, 1e-3)


@pytest.mark.parametrize("name", RUNS)
def test_cone_friction_models_with_euler_converge_to_co_simulation(cone, name):
    assert_euler_converges(cone, RUNS[name], cone.input_table((0.0, INPUTS)), 1.0, 1e-3)


@pytest.mark.parametrize("name", CONE_CASES)
def test_cone_cases_with_euler_converge_to_co_simulation(cone, name):
    params, rows, stop = CONE_CASES[name]
    table = held_table(cone, cone.input_table(*rows), 1e-3, stop)
    assert_euler_converges(cone, params, table, stop, 1e-3)


@pytest.mark.parametrize("name", [n for n in scenarios.names() if n != "rattle"])
def test_scenarios_with_euler_converge_to_co_simulation(cone, dog, name):
    scenario = scenarios.load(name)
    h, stop = scenario["output_interval"], scenario["stop_time"]
    runner = dog if scenario["fmu"] == "Dog" else cone
    table = held_table(runner, scenarios.read_input(name), h, stop)
    assert_euler_converges(runner, scenario["start_values"], table, stop, h)


def test_both_fmus_declare_their_states(cone_fmu_path, dog_fmu_path):
    for fmu, states in ((cone_fmu_path, ["phi_B", "phi_F", "w_B", "w_F", "E_loss", "T", "X"]),
                        (dog_fmu_path, ["phi_R", "phi_H", "w_R", "w_H", "E_loss", "T",
                                        "x_linkage"])):
        md = fmpy.read_model_description(str(fmu))
        assert md.modelExchange is not None and md.numberOfEventIndicators == 12
        assert [d.variable.derivative.name for d in md.derivatives] == states
