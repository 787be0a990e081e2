"""The configurations of fmu/Cone.fmu beyond Fixed friction, through the packed FMU with fmpy.

Thermal friction models (docs/design/numerics.md F3, adiabatic rise, heat flow through port H, relock after
cooling), friction tables (VelocityDependent closed form, Smooth = makima in 1-D and 2-D against
scipy, docs/design/numerics.md T1, extrapolation Error), the conserving-port shift linkage (docs/design/cone.md section
7), and the energy and momentum balances of docs/design/cone.md section 8 in every friction model.

What an output row means: fmpy sets the inputs (interpolated in the input table at t_k) before
the doStep from t_k to t_k+1 and records the outputs after it, so the row at t_k+1 is the state
at the end of that step, computed with the inputs held at their t_k values (`held_inputs`).
Outputs have no direct feedthrough. An input event (a repeated time in the table) ends a doStep
there, so input jumps happen exactly at their table times. Every case uses the unit-radius
geometry (alpha = 90 deg, d_i = 0, d_o = 3 m: r_eff = 1 m), so tau_K / F_N = mu_K and
tau_S / F_N = mu_S. A row that falls within 1e-9 s of an event time may show the state on
either side of it (an event within the end-of-step comparison of docs/design/numerics.md is taken at the
start of the next step); discrete outputs are only compared away from such times.

Event times come from the outputs where a closed form allows it, otherwise from the FMU's
logEvents messages ("t = 0.6428571428571428: Locked -> Slipping-", the time in full).

Tolerances
----------
EXACT (1e-9, relative or absolute): piecewise-constant accelerations and heat flows give
  polynomial solutions of degree <= 2, which the FMU follows in closed form (fixed friction,
  or locked) or Dormand-Prince 5(4) reproduces exactly; what is
  left is round-off and the located event time (about 1e-13 s), as in test_cone_acceptance.py.
EVENT_TIME_TOL (1e-9 s): the same, for event times derived from exact outputs.
RTOL_INTEGRATOR (1e-6): the FMU's default rtol, for exponential or nonlinear motion, taken
  relative to the scale of the quantity (the run's largest speed, temperature rise, ...).
TABLE_RTOL (1e-12): a makima value computed by scipy and by the FMU with the same formulas
  differs by round-off only: a few ulp, amplified at most ten-fold by the weights' quotients.
T1 values: 1e-13, as docs/design/numerics.md states; the node slopes, printed to 12 digits, to 1e-12.
Linkage: X_TOL = 3e-8 m, N_TOL = 0.03 N (the justification is next to their definition).
Relock reference: solve_ivp at rtol 1e-10 is 1e4 times more accurate than the FMU; the bounds
  are derived from the FMU's rtol 1e-6 next to the test.
"""

import math
import re

import fmpy
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import Akima1DInterpolator

from conftest import r_eff
from test_cone_acceptance import assert_close, check_invariants, held_inputs
from units import RAD_PER_DEG

EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
RTOL_INTEGRATOR = 1e-6
TABLE_RTOL = 1e-12
NEAR_EVENT = 1e-9  # s: rows this close to an event may show either side of it

# Enumeration values (docs/design/interface.md: items numbered from 1 in the order listed)
FIXED, VELOCITY, TEMPERATURE, TEMPERATURE_VELOCITY = 1, 2, 3, 4  # FrictionModel
LINEAR, SMOOTH = 1, 2  # Interpolation
EXTRAPOLATE, NEAREST, ERROR = 1, 2, 3  # Extrapolation: Linear, Nearest, Error
UNLOCKED, LOCKED = 1, 2  # InitialState
CONSERVING_PORT = 2  # ShiftLinkageModel
POSITIVE, NEGATIVE = 1, 2  # LinkageTravelDirection

J_B, J_F = 0.05, 0.2
J = J_B + J_F
UNIT_RADIUS = dict(alpha=math.pi / 2, d_i=0.0, d_o=3.0)
# F1 of docs/design/numerics.md: slips (w = -100 at the start, F lags) and locks; tau_req = 4.4 N.m.
F1_PARAMS = dict(UNIT_RADIUS, J_B=J_B, J_F=J_F, w_B_start=100.0, w_F_start=0.0,
                 mu_kinetic=0.2, mu_static=0.25, friction_model=FIXED, initial_state=UNLOCKED)
F1_INPUTS = dict(tau_B=5.0, tau_F=-2.0, N=100.0)


def vector(name, values):
    """Start values of the table parameters name[1..n] (docs/design/interface.md structured naming)."""
    return {f"{name}[{i + 1}]": float(v) for i, v in enumerate(values)}


def matrix(name, rows):
    return {f"{name}[{i + 1},{j + 1}]": float(v) for i, row in enumerate(rows) for j, v in enumerate(row)}


def test_effective_radius_from_the_contact_integral():
    """conftest.r_eff, the friction torque of uniform pressure integrated over the contact
    surface: the published default (docs/design/cone.md section 2: 150 mm, 100 mm, 12 deg give 0.30462 m)
    and the unit-radius geometry of every case here, a flat disc of radius R = 1.5 m, whose
    torque over axial force is (2/3) R^3 / R^2 = 1 m (exactly, to round-off)."""
    assert abs(r_eff(0.15, 0.10, 12 * RAD_PER_DEG) - 0.30462) <= 5e-6
    assert abs(r_eff(**UNIT_RADIUS) - 1.0) <= 1e-15


def simulate_logged(cone, start_values, input_table, step_size, stop_time, log):
    """cone.simulate with every FMU log message appended to `log` as (status, category, text).

    `log` is filled even when the run fails with an exception.
    """
    def logger(_env, _instance, status, category, message):
        log.append((status, category.decode(), message.decode()))

    return fmpy.simulate_fmu(
        cone.unzipdir, model_description=cone.model_description, fmi_type="CoSimulation",
        start_values=dict(start_values), input=input_table, output_interval=step_size,
        stop_time=stop_time, logger=logger, debug_logging=True,
    )


def logged_events(log):
    """(t, from, to) of the logEvents messages."""
    events = []
    for _, category, text in log:
        m = re.fullmatch(r"t = ([-+0-9.eE]+): (.+) -> (.+)", text)
        if category == "logEvents" and m:
            events.append((float(m.group(1)), m.group(2), m.group(3)))
    return events


def near(t, times):
    """Rows within NEAR_EVENT of any of the times."""
    return np.any([np.abs(t - te) <= NEAR_EVENT for te in times], axis=0)


def makima(x, y, xi):
    return Akima1DInterpolator(np.asarray(x, float), np.asarray(y, float), method="makima")(xi)


def makima_2d(temperatures, speeds, mu, T, u):
    """docs/design/cone.md section 5, 2-D Smooth: makima along |w| in each temperature row, then along T."""
    return np.array([
        makima(temperatures, [makima(speeds, row, uk) for row in mu], Tk) for Tk, uk in zip(T, u)
    ])


def intervals_visited(breakpoints, values):
    return len(set(np.searchsorted(breakpoints, values)) - {0, len(breakpoints)})


# ---------------------------------------------------------------------------------------------
# 1. docs/design/numerics.md F3: unlock by heating inside a step

F3_PARAMS = dict(
    UNIT_RADIUS, J_B=J_B, J_F=J_F, w_B_start=0.0, w_F_start=0.0, friction_model=TEMPERATURE,
    n_T=2, **vector("temperature_vector", [300, 400]), **vector("mu_static_T_vector", [0.5, 0.3]),
    **vector("mu_kinetic_T_vector", [0.2, 0.2]), extrapolation_method=NEAREST,
    thermal_mass=10.0, temperature_start=300.0, initial_state=LOCKED,
)
F3_INPUTS = dict(tau_B=40.0, tau_F=0.0, N=100.0, Q_H=1500.0)
F3_TU = 0.6


def f3_exact(t):
    # Locked: (J_B + J_F) w_B' = 40 -> w_B = 160 t; no friction loss, T = 300 + 150 t;
    # tau_S = 100 (0.5 - 0.002 (T - 300)) = 50 - 30 t falls to tau_req = J_F tau_B / J = 32 at
    # t = 0.6 (T = 390). Slipping- (tau = +20 on F): w_B' = 400, w_F' = 100, w = -300 s
    # (s = t - 0.6); 10 T' = 1500 + 20 * 300 s -> T = 390 + 150 s + 300 s^2; E_loss = 3000 s^2.
    # Above 400 K Nearest holds mu_S at 0.3.
    s = np.maximum(np.asarray(t, float) - F3_TU, 0.0)
    T = 300 + 150 * np.minimum(t, F3_TU) + 150 * s + 300 * s**2
    return dict(
        w=-300 * s, w_B=160 * np.minimum(t, F3_TU) + 400 * s, w_F=160 * np.minimum(t, F3_TU) + 100 * s,
        T=T, E_loss=3000 * s**2, tau_S=100 * np.where(T < 400, 0.5 - 0.002 * (T - 300), 0.3),
    )


@pytest.mark.parametrize("H", [0.1, 0.05, 0.007, 1e-3])
def test_f3_unlock_by_heating(cone, H):
    r = cone.simulate(F3_PARAMS, cone.input_table((0.0, F3_INPUTS)), H, 1.0)
    t = r["time"]
    ex = f3_exact(t)
    assert math.isclose(t[-1], 1.0, abs_tol=1e-12)
    for name in ("w", "w_B", "w_F", "T", "E_loss", "tau_S"):
        assert_close(r[name], ex[name], rtol=EXACT, atol=EXACT, what=f"F3 H={H} {name}")
    assert_close(r["tau_K"], 20.0, rtol=EXACT, atol=0, what="tau_K")
    # spec table: w(1) = -120 rad/s; T(1) = 498 K (tests/cone/thermal.rs)
    assert abs(r["w"][-1] - -120.0) <= 1e-9 and abs(r["T"][-1] - 498.0) <= 1e-9

    away = ~near(t, [F3_TU])
    pre, post = away & (t < F3_TU), away & (t > F3_TU)
    assert np.all(r["locked"][pre]) and np.all(r["mode"][pre] == 0)
    assert np.all(~r["locked"][post]) and np.all(r["mode"][post] == -1)
    assert np.count_nonzero(post) >= 4 and r["T"][-1] > 400  # the 400 K breakpoint is passed

    # Unlock time from the outputs after it (slip linear in t): w = -300 (t - t_u),
    # w_B = 160 t_u + 400 (t - t_u), w_F = 160 t_u + 100 (t - t_u).
    tp = t[post]
    for label, t_u in (("w", tp + r["w"][post] / 300), ("w_B", (400 * tp - r["w_B"][post]) / 240),
                       ("w_F", (r["w_F"][post] - 100 * tp) / 60)):
        assert_close(t_u, F3_TU, rtol=0, atol=EVENT_TIME_TOL, what=f"F3 H={H} unlock time from {label}")


# ---------------------------------------------------------------------------------------------
# 2. VelocityDependent, 2-point Linear table: closed form

VELOCITY_PARAMS = dict(F1_PARAMS, friction_model=VELOCITY, interpolation_method=LINEAR, n_w=2,
                       **vector("w_vector", [0, 200]), **vector("mu_kinetic_w_vector", [0.2, 0.1]))
# mu_K = 0.2 - 0.0005 u with u = |w| = -w (F lags). u' = a - c mu_K with a = tau_B/J_B - tau_F/J_F
# = 110 and c = N (1/J_B + 1/J_F) = 2500: u' = -390 + 1.25 u, u = 312 - 212 exp(1.25 t).
VEL_A, VEL_B, VEL_K = 312.0, 212.0, 1.25
VEL_TL = math.log(VEL_A / VEL_B) / VEL_K


def velocity_energy(t):
    """E_loss = integral of tau_K u = 100 (0.2 u - 0.0005 u^2) dt for u = A - B exp(k t)."""
    e = math.expm1(VEL_K * t) / VEL_K
    e2 = math.expm1(2 * VEL_K * t) / (2 * VEL_K)
    int_u = VEL_A * t - VEL_B * e
    int_u2 = VEL_A**2 * t - 2 * VEL_A * VEL_B * e + VEL_B**2 * e2
    return 20 * int_u - 0.05 * int_u2


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_velocity_dependent_linear_table_closed_form(cone, H):
    log = []
    r = simulate_logged(cone, VELOCITY_PARAMS, cone.input_table((0.0, F1_INPUTS)), H, 0.5, log)
    t = r["time"]
    slip = t < VEL_TL
    L = J_B * 100 + 3 * t  # momentum: J_B w_B + J_F w_F = L0 + (tau_B + tau_F) t
    w = np.where(slip, -(VEL_A - VEL_B * np.exp(VEL_K * t)), 0.0)
    # integrator rtol 1e-6 relative to the 100 rad/s scale of the speeds
    for name, expected in (("w", w), ("w_B", (L - J_F * w) / J), ("w_F", (L + J_B * w) / J)):
        assert_close(r[name], expected, rtol=0, atol=RTOL_INTEGRATOR * 100, what=f"H={H} {name}")
    # the coefficient at the row's own |w|: same formula, round-off only
    mu = 0.2 - 0.0005 * np.abs(r["w"][slip])
    assert_close(r["tau_K"][slip], 100 * mu, rtol=TABLE_RTOL, atol=0, what="tau_K")
    assert_close(r["tau"][slip], r["tau_K"][slip], rtol=TABLE_RTOL, atol=0, what="tau = +tau_K (w < 0)")
    assert np.ptp(r["tau_K"][slip]) > 4.0, "mu_K really varies along the run"
    np.testing.assert_array_equal(r["mode"], np.where(slip, -1, 0))
    assert_close(r["tau"][~slip], 4.4, rtol=EXACT, atol=0, what="tau_req after lock")
    # E_loss: integrator rtol; the merge loss 0.5 J_B J_F / J w_tol^2 = 2e-8 J is far below it
    assert_close(r["E_loss"][-1], velocity_energy(VEL_TL), rtol=RTOL_INTEGRATOR, atol=0, what="E_loss")
    # Located lock time: a speed error of 1e-4 rad/s at |w'| = 390 rad/s^2 is 3e-7 s.
    locks = [e for e in logged_events(log) if e[2] == "Locked"]
    assert len(locks) == 1 and abs(locks[0][0] - VEL_TL) < 1e-6, (locks, VEL_TL)


# ---------------------------------------------------------------------------------------------
# 3. Smooth (makima) tables against scipy, and docs/design/numerics.md T1

T1_X = [1, 2, 3, 4, 5, 5.5, 7, 8, 9, 9.5, 10]
T1_V = [0, 0, 0, 0.5, 0.4, 1.2, 1.2, 0.1, 0, 0.3, 0.6]
T1_AT = [3.5, 4.25, 5.25, 6.0, 6.5, 7.5, 8.5, 9.25, 9.75]
T1_VALUES = [0.205078125, 0.519677734375, 0.780068597560976, 1.416422764227642, 1.418211382113821,
             0.625673076923077, -0.059309440559441, 0.138068181818182, 0.45]
T1_SLOPES = [0, 0, 0, 0.359375, 0.325, 0.643902439024, -0.66, -0.465384615385, 0.409090909091, 0.6, 0.6]


def test_t1_scipy_makima_reproduces_the_spec_values():
    """Our reading of docs/design/cone.md section 5 (makima as scipy, Linear extrapolation with the end-node
    derivative) reproduces the numbers printed in docs/design/numerics.md T1, independently of Rust."""
    f = Akima1DInterpolator(T1_X, T1_V, method="makima")
    assert_close(f(T1_AT), T1_VALUES, rtol=0, atol=1e-13, what="T1 values")
    assert_close(f(T1_X, 1), T1_SLOPES, rtol=0, atol=1e-12, what="T1 node slopes")
    assert_close(f(T1_X), T1_V, rtol=0, atol=1e-15, what="T1 nodes")
    lin_extrapolated = [f(1.0) + f(1.0, 1) * (0 - 1), f(10.0) + f(10.0, 1) * (11 - 10)]
    assert_close(lin_extrapolated, [0.0, 1.2], rtol=0, atol=1e-13, what="T1 Linear extrapolation")


SMOOTH_T = [280, 300, 330, 370]
SMOOTH_W = [0, 30, 70, 120]
SMOOTH_MU_S = [0.5, 0.48, 0.46, 0.45]  # above every kinetic value
SMOOTH_MATRIX = [
    [0.30, 0.26, 0.27, 0.22],
    [0.33, 0.29, 0.25, 0.24],
    [0.28, 0.31, 0.26, 0.20],
    [0.25, 0.24, 0.22, 0.21],
]
# F1's shafts and inputs, heated by friction and by Q_H = 100 W: T rises from 285 K by about
# 60 K, |w| falls from 100 to 0; both stay inside the tables (asserted).
SMOOTH_BASE = dict(F1_PARAMS, mu_static=0.5, interpolation_method=SMOOTH, extrapolation_method=ERROR,
                   thermal_mass=4.0, temperature_start=285.0)
SMOOTH_INPUTS = dict(F1_INPUTS, Q_H=100.0)
SMOOTH_2D_PARAMS = dict(
    SMOOTH_BASE, friction_model=TEMPERATURE_VELOCITY, n_T=4, n_w=4,
    **vector("temperature_vector", SMOOTH_T), **vector("w_vector", SMOOTH_W),
    **vector("mu_static_T_vector", SMOOTH_MU_S), **matrix("mu_kinetic_matrix", SMOOTH_MATRIX),
)


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_smooth_2d_table_matches_scipy_makima(cone, H):
    r = cone.simulate(SMOOTH_2D_PARAMS, cone.input_table((0.0, SMOOTH_INPUTS)), H, 0.3)
    T, u, slip = r["T"], np.abs(r["w"]), ~r["locked"]
    assert np.all((T >= SMOOTH_T[0]) & (T <= SMOOTH_T[-1])) and np.all(u <= SMOOTH_W[-1])
    # the run really moves through the table
    assert intervals_visited(SMOOTH_W, u[slip]) == 3 and intervals_visited(SMOOTH_T, T) >= 2
    assert np.any(~slip), "the engagement completes"
    assert_close(r["F_N"], 100.0, rtol=0, atol=0, what="F_N")
    mu_K = makima_2d(SMOOTH_T, SMOOTH_W, SMOOTH_MATRIX, T[slip], u[slip])
    assert_close(r["tau_K"][slip] / r["F_N"][slip], mu_K, rtol=TABLE_RTOL, atol=0, what=f"H={H} mu_K 2-D")
    assert_close(r["tau_S"] / r["F_N"], makima(SMOOTH_T, SMOOTH_MU_S, T), rtol=TABLE_RTOL, atol=0,
                 what=f"H={H} mu_S")
    assert np.ptp(mu_K) > 0.03


SMOOTH_1D = {
    "TemperatureDependent": dict(
        SMOOTH_BASE, friction_model=TEMPERATURE, n_T=5,
        **vector("temperature_vector", [280, 295, 310, 340, 380]),
        **vector("mu_kinetic_T_vector", [0.30, 0.27, 0.29, 0.24, 0.22]),
        **vector("mu_static_T_vector", [0.42, 0.40, 0.41, 0.37, 0.36]),
    ),
    "VelocityDependent": dict(
        SMOOTH_BASE, friction_model=VELOCITY, mu_static=0.3, n_w=5,
        **vector("w_vector", [0, 20, 45, 80, 130]),
        **vector("mu_kinetic_w_vector", [0.22, 0.18, 0.21, 0.17, 0.16]),
    ),
}


@pytest.mark.parametrize("model", SMOOTH_1D)
@pytest.mark.parametrize("H", [1e-3, 3e-2])
def test_smooth_1d_table_matches_scipy_makima(cone, model, H):
    p = SMOOTH_1D[model]
    r = cone.simulate(p, cone.input_table((0.0, SMOOTH_INPUTS)), H, 0.3)
    slip = ~r["locked"]
    assert np.any(~slip), "the engagement completes"
    if model == "VelocityDependent":
        x, table, at = [p[f"w_vector[{i}]"] for i in range(1, 6)], "mu_kinetic_w_vector", np.abs(r["w"])
        assert_close(r["tau_S"], 0.3 * r["F_N"], rtol=TABLE_RTOL, atol=0, what="mu_S = mu_static")
        assert np.all(r["T"] == 285.0), "non-thermal model: T stays at temperature_start"
    else:
        x, table, at = [p[f"temperature_vector[{i}]"] for i in range(1, 6)], "mu_kinetic_T_vector", r["T"]
        mu_S = makima(x, [p[f"mu_static_T_vector[{i}]"] for i in range(1, 6)], at)
        assert_close(r["tau_S"] / r["F_N"], mu_S, rtol=TABLE_RTOL, atol=0, what=f"{model} H={H} mu_S")
    assert np.all((at >= x[0]) & (at <= x[-1])) and intervals_visited(x, at[slip]) >= 3
    mu_K = makima(x, [p[f"{table}[{i}]"] for i in range(1, 6)], at[slip])
    assert_close(r["tau_K"][slip] / r["F_N"][slip], mu_K, rtol=TABLE_RTOL, atol=0,
                 what=f"{model} H={H} mu_K")


# ---------------------------------------------------------------------------------------------
# 4. Thermal mass: T - T0 = (E_loss + integral Q_H dt) / thermal_mass

def heating(model):
    """F1 in a thermal friction model (default Linear tables); about 25 K of friction heating."""
    return dict(F1_PARAMS, friction_model=model, mu_static=0.35, thermal_mass=10.0, temperature_start=290.0)


def q_h_rows(kind, stop):
    """Input rows for a heat flow: none, a sampled sine (linear between rows), or a ramp with a step."""
    if kind == "adiabatic":
        return [(0.0, F1_INPUTS)]
    if kind == "sine":
        return [(tk, dict(F1_INPUTS, Q_H=200 * math.sin(5 * tk))) for tk in np.linspace(0, stop, 41)]
    return [(0.0, dict(F1_INPUTS, Q_H=-50.0)), (0.5, dict(F1_INPUTS, Q_H=0.0)),
            (0.5, dict(F1_INPUTS, Q_H=150.0)), (stop, dict(F1_INPUTS, Q_H=100.0))]


@pytest.mark.parametrize("model", [TEMPERATURE, TEMPERATURE_VELOCITY])
@pytest.mark.parametrize("kind", ["adiabatic", "sine", "ramp-and-step"])
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_temperature_rise_is_heat_over_thermal_mass(cone, model, kind, H):
    p = heating(model)
    table = cone.input_table(*q_h_rows(kind, 1.0))
    r = cone.simulate(p, table, H, 1.0)
    t = r["time"]
    q = held_inputs(table, t[:-1])["Q_H"]  # the value at each step's start, held over the step
    heat_in = np.concatenate([[0.0], np.cumsum(q * np.diff(t))])
    expected = (r["E_loss"] + heat_in) / p["thermal_mass"]
    rise = r["T"] - p["temperature_start"]
    # T and E_loss are integrated together at rtol 1e-6: relative to the rise (at least 1 K)
    assert_close(rise, expected, rtol=0, atol=RTOL_INTEGRATOR * max(1.0, np.max(np.abs(expected))),
                 what=f"model {model} {kind} H={H}")
    assert r["E_loss"][-1] / p["thermal_mass"] > 10, "friction really heats"
    assert r["locked"][-1] and not r["locked"][0]
    if kind != "adiabatic":
        assert np.ptp(q) > 100 and np.max(np.abs(heat_in)) > 10
        assert np.ptp(r["T"][r["locked"]]) > 1.0, "Q_H changes T while locked (no friction loss)"


# ---------------------------------------------------------------------------------------------
# 5. Energy and momentum balance (docs/design/cone.md section 8) in every friction model and with the linkage

def sampled_rows(stop, f):
    """Input rows every 10 ms with the values f(t) (fmpy interpolates linearly between rows)."""
    return [(tk, f(tk)) for tk in np.linspace(0.0, stop, int(round(stop / 0.01)) + 1)]


BALANCE_RUNS = {
    name: (dict(heating(model), c_visc=0.05, thermal_mass=50.0), sampled_rows(2.0, lambda t: dict(
        tau_B=5 + 50 * math.sin(4 * t), tau_F=-2 - 10 * math.cos(3 * t), N=100.0, Q_H=100.0)), 2.0)
    for name, model in (("Fixed", FIXED), ("VelocityDependent", VELOCITY),
                        ("TemperatureDependent", TEMPERATURE),
                        ("TemperatureVelocityDependent", TEMPERATURE_VELOCITY))
}
BALANCE_RUNS["ConservingPort"] = (
    dict(F1_PARAMS, w_B_start=10.0, shift_linkage_model=CONSERVING_PORT),
    sampled_rows(1.0, lambda t: dict(tau_B=5 + 10 * math.sin(2 * t), tau_F=-2.0,
                                     F_S=100 * math.cos(6 * t))),
    1.0,
)


@pytest.mark.parametrize("name", BALANCE_RUNS)
@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_energy_and_momentum_balance(cone, name, H):
    params, rows, stop = BALANCE_RUNS[name]
    table = cone.input_table(*rows)
    r = cone.simulate(params, table, H, stop)
    assert math.isclose(r["time"][-1], stop, abs_tol=1e-12)
    # momentum to 1e-9 and energy to 1e-6 relative (test_cone_acceptance.py F6)
    check_invariants(r, table, params, f"{name} H={H}")
    # the run slips, locks and unlocks again
    transitions = {(int(a), int(b)) for a, b in zip(r["mode"][:-1], r["mode"][1:]) if a != b}
    assert {(-1, 0)} <= transitions and any(a == 0 for a, _ in transitions), transitions
    if name == "ConservingPort":
        assert not np.all(r["engaged"]) and np.min(r["X"]) < 0.0 < np.max(r["F_N"])  # released, back stop
    elif params["friction_model"] in (TEMPERATURE, TEMPERATURE_VELOCITY):
        assert np.ptp(r["T"]) > 20


# ---------------------------------------------------------------------------------------------
# 6. Conserving port: the shift linkage's closed form

B_LINK, K_STOP, C_STOP, GAP = 100.0, 1e6, 1000.0, 3e-3  # defaults of docs/design/interface.md
LAMBDA = K_STOP / (B_LINK + C_STOP)
# The linkage position is integrated with an absolute tolerance of about rtol * 3 mm = 3e-9 m;
# X_TOL allows ten times that. The contact force is K_STOP times a position error, so the normal
# force is good to 1e6 N/m * 3e-8 m = 0.03 N.
X_TOL = 3e-8  # m
N_TOL = 0.03  # N
LINKAGE_PARAMS = dict(F1_PARAMS, w_B_start=10.0, shift_linkage_model=CONSERVING_PORT)


def linkage_push(f, t):
    """x_e and N for a push f > 0 from x_e = 0 (tests/cone/linkage.rs): free at v_e = f / b until
    t_c = GAP b / f, then pen = (f/k)(1 - exp(-lambda (t - t_c))), N = (k pen b + c f)/(b + c)."""
    t_c = GAP * B_LINK / f
    decay = np.exp(-LAMBDA * np.maximum(t - t_c, 0.0))
    contact = t > t_c
    x_e = np.where(contact, GAP + f / K_STOP * (1 - decay), f / B_LINK * t)
    return x_e, np.where(contact, f * (1 - B_LINK / (B_LINK + C_STOP) * decay), 0.0)


@pytest.mark.parametrize("H", [1e-4, 1e-3, 7e-3])
def test_linkage_push_closed_form_both_directions(cone, H):
    runs = {}
    for direction, sign in ((POSITIVE, 1.0), (NEGATIVE, -1.0)):
        log = []
        table = cone.input_table((0.0, dict(F1_INPUTS, N=0.0, F_S=100.0 * sign)))
        params = dict(LINKAGE_PARAMS, linkage_travel_direction=direction)
        r = simulate_logged(cone, params, table, H, 0.05, log)
        runs[direction] = r
        t = r["time"]
        x_e, n = linkage_push(100.0, t)
        t_c = 3e-3  # GAP b / F_S = 3 mm * 100 N.s/m / 100 N
        free, pressed = t < t_c - NEAR_EVENT, t > t_c + NEAR_EVENT
        # free travel is linear in t: exact to round-off
        assert_close(sign * r["X"][free], t[free], rtol=EXACT, atol=1e-15, what=f"free travel {direction}")
        assert np.all(r["F_N"][free] == 0.0) and not np.any(r["engaged"][free])
        assert_close(sign * r["X"], x_e, rtol=0, atol=X_TOL, what=f"H={H} dir {direction} X")
        assert_close(r["F_N"][~near(t, [t_c])], n[~near(t, [t_c])], rtol=0, atol=N_TOL, what=f"H={H} F_N")
        assert np.all(r["engaged"][pressed]) and np.all(r["F_N"][pressed] > 90.0)
        # settled: no viscous force, N = F_S (K_STOP times the position tolerance: 3e-3 N)
        assert abs(r["F_N"][-1] - 100.0) < 3e-3 and abs(sign * r["X"][-1] - (GAP + 100.0 / K_STOP)) < X_TOL
        # Contact time, located: free travel is exact and the log prints the time in full.
        contacts = [e[0] for e in logged_events(log) if e[2] == "cone pressed against the cup"]
        assert len(contacts) == 1 and abs(contacts[0] - t_c) < 1e-11, logged_events(log)
        # And from the outputs while the penetration rises: with x = pen k / f < 0.9,
        # t_c = t + ln(1 - x) / lambda; an error X_TOL in pen is X_TOL k / f / (lambda (1 - x)) in t_c.
        x = (sign * r["X"] - GAP) * K_STOP / 100.0
        rising = pressed & (x < 0.9)
        if H <= 1e-3:
            assert np.any(rising)
        bound = X_TOL * K_STOP / 100.0 / (LAMBDA * (1 - x[rising]))
        assert np.all(np.abs(t[rising] + np.log1p(-x[rising]) / LAMBDA - t_c) <= bound)
    # Negative with F_S negated is the mirror image of Positive: the same equations in x_e = -x.
    pos, neg = runs[POSITIVE], runs[NEGATIVE]
    assert_close(neg["X"], -pos["X"], rtol=1e-12, atol=1e-18, what="X mirrored")
    for name in ("F_N", "w_B", "w_F", "tau", "E_loss"):
        assert_close(neg[name], pos[name], rtol=1e-12, atol=1e-15, what=f"{name} of both directions")
    assert pos["locked"][-1]


@pytest.mark.parametrize("H", [1e-3, 7e-3])
def test_linkage_back_stop_holds_a_pulling_force(cone, H):
    table = cone.input_table((0.0, dict(F1_INPUTS, N=0.0, F_S=-100.0)))
    r = cone.simulate(LINKAGE_PARAMS, table, H, 0.05)
    t = r["time"]
    # behind 0 the back stop acts: (b + c) v = F_S - k x -> x = (F_S / k)(1 - exp(-lambda t))
    assert_close(r["X"], 100.0 / K_STOP * np.expm1(-LAMBDA * t), rtol=0, atol=X_TOL, what="X, back stop")
    assert abs(r["X"][-1] - -100.0 / K_STOP) < X_TOL
    assert np.all(r["F_N"] == 0.0) and not np.any(r["engaged"])
    # no friction torque: each shaft accelerates freely (exact)
    assert_close(r["w_B"], 10 + 5 / J_B * t, rtol=EXACT, atol=EXACT, what="w_B")
    assert_close(r["w_F"], -2 / J_F * t, rtol=EXACT, atol=EXACT, what="w_F")
    # Without the back stop the linkage keeps moving at F_S / b (linear: exact).
    r = cone.simulate(dict(LINKAGE_PARAMS, enable_hard_stop=False), table, H, 0.05)
    assert_close(r["X"], -100.0 / B_LINK * r["time"], rtol=EXACT, atol=1e-15, what="X without back stop")
    assert np.all(r["F_N"] == 0.0)


# ---------------------------------------------------------------------------------------------
# 7. Extrapolation Error

ERROR_VELOCITY = dict(F1_PARAMS, w_B_start=10.0, friction_model=VELOCITY, extrapolation_method=ERROR, n_w=2,
                      **vector("w_vector", [0, 50]), **vector("mu_kinetic_w_vector", [0.2, 0.2]))
# From w = -10, w' = (tau_F + 20) / J_F - (tau_B - 20) / J_B = 90 - 600 = -510 (tau_B = 50):
# |w| reaches 50 at t = 40 / 510 (constant mu: polynomial, exact).
ERROR_VELOCITY_T = 40 / 510
NUMBER = r"([-+0-9.eE]+)"


def failing_run(cone, params, inputs, H, stop):
    """Runs until fmi2DoStep fails; returns the logStatusError messages."""
    log = []
    with pytest.raises(fmpy.fmi1.FMICallException, match="fmi2DoStep failed"):
        simulate_logged(cone, params, cone.input_table((0.0, inputs)), H, stop, log)
    return [text for status, category, text in log if category == "logStatusError" and status == 3]


@pytest.mark.parametrize("H", [1e-3, 1e-2, 3e-2])
def test_extrapolation_error_velocity(cone, H):
    inputs = dict(F1_INPUTS, tau_B=50.0)
    # inside the table the run succeeds ...
    r = cone.simulate(ERROR_VELOCITY, cone.input_table((0.0, inputs)), H, 0.06)
    assert 40.0 < np.max(np.abs(r["w"])) < 50.0
    # ... and it fails in the step that leaves it
    errors = failing_run(cone, ERROR_VELOCITY, inputs, H, 0.2)
    assert len(errors) == 1, errors
    m = re.fullmatch(r"fmi2DoStep: at t = " + NUMBER + r": \|w\| \(" + NUMBER + r"\) is outside the range "
                     r"\[0, 50\] of w_vector \(extrapolation_method = Error\)", errors[0])
    assert m, errors[0]
    assert abs(float(m.group(1)) - ERROR_VELOCITY_T) < EVENT_TIME_TOL and abs(float(m.group(2)) - 50) < 1e-9


@pytest.mark.parametrize("H", [1e-3, 3e-2])
def test_extrapolation_error_temperature(cone, H):
    # TemperatureDependent with the default tables over [280, 320] K: 256 J of friction heat
    # into thermal_mass = 1 J/K leaves the table during the engagement.
    params = dict(F1_PARAMS, friction_model=TEMPERATURE, extrapolation_method=ERROR, thermal_mass=1.0)
    errors = failing_run(cone, params, F1_INPUTS, H, 1.0)
    assert len(errors) == 1, errors
    m = re.fullmatch(r"fmi2DoStep: at t = " + NUMBER + r": T \(" + NUMBER + r"\) is outside the range "
                     r"\[280, 320\] of temperature_vector \(extrapolation_method = Error\)", errors[0])
    assert m and 0 < float(m.group(1)) < 0.26 and abs(float(m.group(2)) - 320) < 1e-9, errors[0]


# ---------------------------------------------------------------------------------------------
# 8. Unlock by heating, relock after cooling, against an independent solve_ivp reference

# TemperatureDependent, 2-point Linear tables with Linear extrapolation: straight lines in T.
RELOCK_PARAMS = dict(
    UNIT_RADIUS, J_B=J_B, J_F=J_F, w_B_start=0.0, w_F_start=0.0, friction_model=TEMPERATURE,
    n_T=2, **vector("temperature_vector", [300, 400]), **vector("mu_static_T_vector", [0.5, 0.3]),
    **vector("mu_kinetic_T_vector", [0.45, 0.25]), interpolation_method=LINEAR,
    extrapolation_method=EXTRAPOLATE,
    thermal_mass=10.0, temperature_start=300.0, initial_state=LOCKED,
)
RELOCK_TORQUES = dict(tau_B=40.0, tau_F=0.0, N=100.0)
# Heat with 1400 W until tau_S falls to tau_req = 32 (T = 390 K, t = 90/140 s): F lags, Slipping-
# with tau_K = 27 < 32, the slip grows. Cool with -6000 W from 0.7 s: below 365 K, tau_K > 32
# pulls the speeds together; at w = 0, T is about 310 K and tau_S = 48 > 32: it relocks.
# From 0.9 s Q_H = 0.
RELOCK_Q_H = [(0.0, 0.7, 1400.0), (0.7, 0.9, -6000.0), (0.9, 1.0, 0.0)]
RELOCK_ROWS = [row for t0, t1, q in RELOCK_Q_H for row in ((t0, dict(RELOCK_TORQUES, Q_H=q)),
                                                              (t1, dict(RELOCK_TORQUES, Q_H=q)))]


def relock_reference():
    """docs/design/cone.md sections 1-4 and 6, written out here, integrated with solve_ivp.

    State y = (w_B, w_F, phi_B, phi_F, T, E_loss); mode 0 (locked) or -1/+1 (slipping).
    Returns (events [(t, from_mode, to_mode)], y at the end).
    """
    p = RELOCK_PARAMS
    tau_B, tau_F, N = RELOCK_TORQUES["tau_B"], RELOCK_TORQUES["tau_F"], RELOCK_TORQUES["N"]
    tau_req = (J_F * tau_B - J_B * tau_F) / J

    def line(T, name):
        x0, x1, y0, y1 = 300.0, 400.0, p[f"{name}[1]"], p[f"{name}[2]"]
        return y0 + (y1 - y0) * (T - x0) / (x1 - x0)

    def rhs(t, y, mode, q):
        w_B, w_F, _, _, T, _ = y
        tau_K = line(T, "mu_kinetic_T_vector") * N
        if mode == 0:
            a = (tau_B + tau_F) / J
            return [a, a, w_B, w_F, q / p["thermal_mass"], 0.0]
        tau = -mode * tau_K  # friction opposes the slip of the mode
        p_loss = tau_K * abs(w_F - w_B)
        T_dot = (p_loss + q) / p["thermal_mass"]
        return [(tau_B - tau) / J_B, (tau_F + tau) / J_F, w_B, w_F, T_dot, p_loss]

    def unlock(t, y, mode, q):
        return line(y[4], "mu_static_T_vector") * N - abs(tau_req)

    def slip_zero(t, y, mode, q):
        return y[1] - y[0]

    unlock.terminal = slip_zero.terminal = True
    unlock.direction = -1
    y, mode, events = np.array([0.0, 0.0, 0.0, 0.0, p["temperature_start"], 0.0]), 0, []
    for t0, t1, q in RELOCK_Q_H:
        while t0 < t1:
            # the slip returns to 0 from the side of the mode (so w = 0 at the start is no event)
            slip_zero.direction = -mode
            event = unlock if mode == 0 else slip_zero
            sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=1e-10, atol=1e-12,
                            args=(mode, q), events=event)
            assert sol.success, sol.message
            if sol.status != 1:
                y, t0 = sol.y[:, -1], t1
                continue
            t0, y = sol.t_events[0][0], sol.y_events[0][0].copy()
            if mode == 0:
                new = -1 if tau_req > 0 else 1
            else:
                locks = abs(tau_req) <= line(y[4], "mu_static_T_vector") * N
                new = 0 if locks else -mode
                if locks:  # merge conserving momentum (w is 0 here: no loss)
                    y[0] = y[1] = (J_B * y[0] + J_F * y[1]) / J
            events.append((t0, mode, new))
            mode = new
    return events, y


@pytest.fixture(scope="module")
def relock_ref():
    return relock_reference()


@pytest.mark.parametrize("H", [1e-3, 7e-3, 3e-2])
def test_unlock_by_heating_and_relock_after_cooling(cone, relock_ref, H):
    ref_events, y_end = relock_ref
    assert [(a, b) for _, a, b in ref_events] == [(0, -1), (-1, 0)], ref_events
    (t_unlock, _, _), (t_relock, _, _) = ref_events
    assert 0.6 < t_unlock < 0.7 < t_relock < 0.9

    log = []
    table = cone.input_table(*RELOCK_ROWS)
    r = simulate_logged(cone, RELOCK_PARAMS, table, H, 1.0, log)
    t = r["time"]
    # the reference switches Q_H at 0.7 s and 0.9 s: so did the input the FMU saw (input events)
    q = held_inputs(table, t[:-1])["Q_H"]
    np.testing.assert_array_equal(q, np.where(t[:-1] < 0.7 - NEAR_EVENT, 1400.0,
                                              np.where(t[:-1] < 0.9 - NEAR_EVENT, -6000.0, 0.0)))
    assert all(np.any(np.abs(t - te) < 1e-12) for te in (0.7, 0.9))

    events = [(te, a, b) for te, a, b in logged_events(log) if "Locked" in (a, b)]
    assert [(a, b) for _, a, b in events] == [("Locked", "Slipping-"), ("Slipping-", "Locked")], events
    # Unlock: the locked phase is polynomial (T linear): exact, and the log prints it in full.
    assert abs(events[0][0] - t_unlock) < 1e-11 and abs(t_unlock - 90 / 140) < 1e-9
    # Relock: the FMU's rtol 1e-6 on slip speeds of order 10 rad/s (1e-5 rad/s), divided by
    # |w'| at the relock (about 270 rad/s^2), is 4e-8 s; allow 1e-6 s.
    assert abs(events[1][0] - t_relock) < 1e-6, (events, t_relock)

    away = ~near(t, [t_unlock, t_relock])
    expected_mode = np.where((t > t_unlock) & (t < t_relock), -1, 0)
    np.testing.assert_array_equal(r["mode"][away], expected_mode[away])
    assert np.min(r["w"]) < -5.0 and np.ptp(r["T"]) > 80  # it really slips, heats and cools

    # States at the end: rtol 1e-6 relative to each quantity's scale over the run
    # (speeds 160 rad/s, angles 80 rad, temperature 400 K, energy 60 J).
    w_B, w_F, phi_B, phi_F, T, E = y_end
    for name, expected, scale in (("w_B", w_B, 160), ("w_F", w_F, 160), ("phi_B", phi_B, 80),
                                  ("phi_F", phi_F, 80), ("T", T, 400), ("E_loss", E, 60)):
        assert_close(r[name][-1], expected, rtol=0, atol=RTOL_INTEGRATOR * scale, what=f"H={H} {name}(1)")
    assert r["locked"][-1] and r["w"][-1] == 0.0
