"""The scenario library (scenarios/, scripts/scenarios.py): every scenario run by exactly its one
fmpy command line, the one README.md shows, and checked against the physics it is meant to show.

Each command runs once per session, in a temporary directory that links the repository's fmu/
and scenarios/, so that its relative paths are the README's and the repository's out/ is left
alone. Expected values come from the scenario's files (start values and input table) through
the closed forms of docs/design (cone.md, dog.md, numerics.md) and the parameter defaults
stated there, never from the FMU's outputs. Where an event time is read off the outputs, the reading is
explained next to it.

What an output row means: fmpy sets the inputs (interpolated in the input table at t_k) before
the doStep from t_k to t_k+1 and records the outputs after it, so the row at t_k+1 is the state
at the end of that step, computed with the inputs held at their t_k values (`held_inputs`).

Tolerances
----------
EXACT (1e-9, relative or absolute): the Dog's backlash contact and both FMUs' linkages follow
  exact solutions, and with inputs held over each step the shafts' accelerations are piecewise
  constant wherever a check uses EXACT, so the closed-form motion or Dormand-Prince 5(4)
  reproduces the polynomial motion
  to round-off (about 1e-16 relative per step, at most 8000 steps: below 1e-12); events are
  located to about 1e-13 s. 1e-9 leaves a margin of 1000 and is far below any modelling error.
EVENT_TIME_TOL (1e-9 s): event times read from exact outputs.
RTOL_INTEGRATOR (1e-6): the FMU's default rtol, where the motion is exponential or follows the
  temperature; taken relative to the size of the quantity.
The synchronizer's lock time and the heating case's unlock time have their own tolerances,
derived next to them.
"""

import math
import shlex
from collections import namedtuple

import fmpy
import numpy as np
import pytest
from fmpy.util import read_csv
from scipy.optimize import brentq

from conftest import ROOT, packed_fmu, r_eff, slip_zero_time
from test_cone_acceptance import assert_close, held_inputs
# scripts/ (conftest.py puts it on sys.path)
import scenarios
from crossing import zero_crossing
from units import RAD_PER_DEG, RAD_S_PER_RPM

EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
RTOL_INTEGRATOR = 1e-6
NEAR_EVENT = 1e-9  # s: rows this close to an event may show either side of it

NAMES = scenarios.names()
SHAFTS = {"Cone": ("B", "F"), "Dog": ("R", "H")}  # (base, follower): w = w_follower - w_base

# Parameter defaults of docs/design/interface.md, docs/design/cone.md section 7 and docs/design/dog.md section 7, for the parameters
# a scenario leaves at their default.
SPEC_DEFAULTS = {
    "Cone": dict(d_o=0.15, d_i=0.10, alpha=12.0 * RAD_PER_DEG, F_threshold=1.0, c_visc=0.0,
                 k_hard_stop=1e6, c_hard_stop=1000.0, temperature_start=300.0),
    "Dog": dict(w_threshold=5 * RAD_S_PER_RPM, ring_hub_backlash=0.003, tooth_height=0.01,
                overlap_length_threshold=0.003, k_engagement=1e7, C_engagement=300.0, v_static_contact_threshold=0.1,
                delta_phi_backlash=10.0 * RAD_PER_DEG, k_backlash=1e7, C_backlash=100.0, delta_phi_start=0.0),
}

Run = namedtuple("Run", "scenario table r printed")


def param(scenario, name):
    """A parameter's value in the scenario: its start value, else the specification's default."""
    if name in scenario["start_values"]:
        return float(scenario["start_values"][name])
    return SPEC_DEFAULTS[scenario["fmu"]][name]


def running_sum(x):
    """Sums of x over the steps up to every row (0 at the first)."""
    return np.concatenate([[0.0], np.cumsum(x)])


def integral(values, t):
    """Integral of values held over each step (values[k] from t[k] to t[k+1]), at every row."""
    return running_sum(values * np.diff(t))


@pytest.fixture(scope="module")
def runs(tmp_path_factory, cone_fmu_path, dog_fmu_path):
    work = tmp_path_factory.mktemp("scenarios")
    for directory in ("fmu", "scenarios"):
        (work / directory).symlink_to(ROOT / directory, target_is_directory=True)
    out = {}
    for name in NAMES:
        csv_path, printed = scenarios.run(name, cwd=work)
        out[name] = Run(scenarios.load(name), scenarios.read_input(name), scenarios.read_result(csv_path), printed)
    return out


def test_the_library_has_the_four_scenarios():
    assert set(NAMES) >= {"synchronizer", "heating", "dog_shift", "rattle"}, NAMES


# ---------------------------------------------------------------------------------------------
# The files and the command

@pytest.mark.parametrize("name", NAMES)
def test_scenario_files(name):
    scenario = scenarios.load(name)  # exactly the keys of scenarios/README.md
    assert scenario["fmu"] in SHAFTS
    assert isinstance(scenario["title"], str) and scenario["title"].strip()
    assert isinstance(scenario["description"], str) and 2 <= scenario["description"].count(". ") + 1 <= 4
    md = fmpy.read_model_description(str(packed_fmu(ROOT / scenarios.fmu_path(scenario))))
    variables = {v.name: v for v in md.modelVariables}
    # fmpy's command line ignores a start value whose name the FMU does not have (it validates
    # only with --validate), so a misspelt parameter would silently keep its default.
    for key, value in scenario["start_values"].items():
        assert key in variables and variables[key].causality == "parameter", f"{name}: {key} is no parameter"
        v = variables[key]
        if v.type in ("Integer", "Enumeration"):
            # fmpy converts these with int(): "2.0" fails, so the JSON value must be an integer
            assert type(value) is int, f"{name}: {key} = {value!r} must be an integer"
            if v.type == "Enumeration":
                assert value in [int(item.value) for item in v.declaredType.items], f"{name}: {key} = {value}"
        else:
            assert v.type == "Real" and type(value) in (int, float) and math.isfinite(value), f"{name}: {key}"
    for output in scenario["outputs"]:
        assert output in variables and variables[output].causality == "output", f"{name}: {output} is no output"
    steps = scenario["stop_time"] / scenario["output_interval"]
    assert steps >= 1 and abs(steps - round(steps)) <= 1e-9 * steps, "the output interval divides the run"

    table = read_csv(ROOT / scenarios.input_path(name))
    columns = table.dtype.names
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert columns[0] == "time" and len(set(columns)) == len(columns)
    assert set(columns[1:]) <= set(inputs), f"{name}: {set(columns[1:]) - set(inputs)} are no inputs"
    t = table["time"]
    assert t[0] == 0.0 and np.all(np.diff(t) >= 0) and t[-1] >= scenario["stop_time"], "rows cover the run"
    assert all(np.all(np.isfinite(table[c])) for c in columns)


@pytest.mark.parametrize("name", NAMES)
def test_command_line_form(name):
    scenario = scenarios.load(name)
    argv = shlex.split(scenarios.command(name))
    head = ["fmpy", "simulate", f"fmu/{scenario['fmu']}.fmu", "--input-file", f"scenarios/{name}/input.csv"]
    assert argv[:5] == head
    assert argv[-6:] == ["--stop-time", argv[-5], "--output-interval", argv[-3], "--output-file",
                         f"out/scenarios/{name}.csv"]
    assert float(argv[-5]) == scenario["stop_time"] and float(argv[-3]) == scenario["output_interval"]
    pairs = argv[6:-6]
    assert argv[5] == "--start-values" and len(pairs) == 2 * len(scenario["start_values"])
    # every value reads back as the JSON number, integers as integers (as fmpy converts them)
    for (key, value), (arg_key, text) in zip(scenario["start_values"].items(), zip(pairs[::2], pairs[1::2])):
        assert arg_key == key and (int(text) if type(value) is int else float(text)) == value


@pytest.mark.parametrize("name", NAMES)
def test_run_is_clean_and_starts_from_the_start_values(runs, name):
    run = runs[name]
    assert run.printed == "", f"fmpy printed (a missing input, a warning?):\n{run.printed}"
    t = run.r["time"]
    h = run.scenario["output_interval"]
    assert math.isclose(t[-1], run.scenario["stop_time"], abs_tol=1e-12)
    assert np.allclose(np.diff(t), h, rtol=1e-9, atol=0), "one row per output interval"
    # The row at t = 0 is the state after initialization: the start speeds set on the command
    # line (the physics tests below show that the other start values and the inputs act too).
    for shaft in SHAFTS[run.scenario["fmu"]]:
        if f"w_{shaft}_start" in run.scenario["start_values"]:
            assert run.r[f"w_{shaft}"][0] == run.scenario["start_values"][f"w_{shaft}_start"]


def test_readme_shows_each_command_verbatim():
    """README.md's Scenarios section must show each scenario's command exactly as
    scripts/scenarios.py builds it (print them with `.venv/bin/python scripts/scenarios.py`)."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    missing = [scenarios.command(name) for name in NAMES if scenarios.command(name) not in readme]
    assert not missing, (
        "README.md does not show these scenario commands verbatim (README.md's Scenarios section "
        "is out of date or not merged yet; put each in its ```sh block):\n" + "\n".join(missing))


# ---------------------------------------------------------------------------------------------
# Energy and momentum (docs/design/cone.md section 8) for every scenario

@pytest.mark.parametrize("name", NAMES)
def test_energy_and_momentum_balance(runs, name):
    """Work of the input torques = kinetic energy change + energy stored in the backlash contact
    + E_loss, and the angular momentum changes by the input torques' impulse only.

    Inputs are held over each step, so the work is sum tau_k (phi_k+1 - phi_k) and the impulse
    sum tau_k h_k, exactly, from the outputs. The shift linkages' losses are not in E_loss and not
    in this balance of the shafts (a massless linkage stores nothing).
    """
    scenario, table, r = runs[name].scenario, runs[name].table, runs[name].r
    base, follower = SHAFTS[scenario["fmu"]]
    J = {s: scenario["start_values"][f"J_{s}"] for s in (base, follower)}
    t = r["time"]
    u = held_inputs(table, t[:-1])
    work = {s: u[f"tau_{s}"] * np.diff(r[f"phi_{s}"]) for s in J}
    W = running_sum(sum(work.values()))
    KE = sum(0.5 * J[s] * r[f"w_{s}"] ** 2 for s in J)
    stored = np.zeros_like(t)
    considered = np.ones_like(t, dtype=bool)
    if scenario["fmu"] == "Dog" and param(scenario, "torque_transmission_model") == 3:
        b = param(scenario, "delta_phi_backlash") / 2
        penetration = np.maximum(np.abs(r["dphi"]) - b, 0.0)
        # the spring energy of a contact that carries torque
        stored = np.where(r["tau"] != 0, 0.5 * param(scenario, "k_backlash") * penetration**2, 0.0)
        # At the end of a contact the ElastoBacklash damping limit cuts the torque to zero while
        # the teeth still overlap (mode 2, tau = 0, penetration > 0): whether the spring energy
        # left then is stored or already lost is a convention (the FMU counts it lost at once),
        # so those few rows are left out.
        considered = ~((r["tau"] == 0) & (penetration > 0))
        assert np.count_nonzero(~considered) < 0.01 * len(t)
    # Rows where the motion is exact (Dog) close to round-off; the Cone's integrator to its rtol.
    rtol = EXACT if scenario["fmu"] == "Dog" else RTOL_INTEGRATOR
    scale = KE[0] + running_sum(sum(np.abs(w) for w in work.values())) + np.abs(r["E_loss"])
    residual = (W - (KE - KE[0]) - stored - r["E_loss"]) / scale
    i = int(np.argmax(np.where(considered, np.abs(residual), 0.0)))
    assert abs(residual[i]) <= rtol, f"{name}: energy residual {residual[i]:.3e} (relative) at t = {t[i]}"
    # E_loss never decreases, up to round-off of the energies it is computed with
    assert np.all(np.diff(r["E_loss"]) >= -1e-12 * scale[1:]), f"{name}: E_loss decreases"

    L = sum(J[s] * r[f"w_{s}"] for s in J)
    impulse = integral(u[f"tau_{base}"] + u[f"tau_{follower}"], t)
    momentum_scale = abs(L[0]) + integral(np.abs(u[f"tau_{base}"]) + np.abs(u[f"tau_{follower}"]), t)
    # the clutch torque is internal; Runge-Kutta methods keep linear invariants to round-off
    assert_close(L - L[0] - impulse, 0.0, rtol=0, atol=EXACT * momentum_scale[-1], what=f"{name} momentum")


# ---------------------------------------------------------------------------------------------
# synchronizer: the lock time of a cone pressed by a ramped shift force through the linkage

def test_synchronizer_locks_at_the_closed_form_time(runs):
    scenario, table, r = runs["synchronizer"].scenario, runs["synchronizer"].table, runs["synchronizer"].r
    t = r["time"]
    u = held_inputs(table, t[:-1])
    J_B, J_F = scenario["start_values"]["J_B"], scenario["start_values"]["J_F"]
    mu_k = scenario["start_values"]["mu_kinetic"]
    b = scenario["start_values"]["translational_viscous_coefficient"]
    g = scenario["start_values"]["ring_hub_backlash"]
    k, c = param(scenario, "k_hard_stop"), param(scenario, "c_hard_stop")
    radius = r_eff(*(param(scenario, n) for n in ("d_o", "d_i", "alpha")))  # r_eff
    assert param(scenario, "c_visc") == 0.0 and np.ptp(u["tau_B"]) == 0 and np.ptp(u["tau_F"]) == 0
    tau_B, tau_F, F_max = u["tau_B"][0], u["tau_F"][0], np.max(u["F_S"])
    t_ramp = table["time"][np.argmax(table["F_S"] == F_max)]  # F_S is held at F_max from here

    # The massless linkage (docs/design/cone.md section 7) with the back stop idle (x >= 0, F_S >= 0):
    # b x' = F_S - F_c, so the normal force's impulse is integral(F_S) - b x, at any time, and
    # the linkage travels freely (F_c = 0) until b x = integral(F_S) reaches b g.
    I_S = integral(u["F_S"], t)

    def impulse_S(x):
        j = min(int(np.searchsorted(t, x, side="right")) - 1, len(t) - 2)
        return I_S[j] + u["F_S"][j] * (x - t[j])

    t_c = brentq(lambda x: impulse_S(x) - b * g, 0.0, t_ramp, xtol=1e-15)
    # At the contact the force jumps to c F_S / (b + c) (the damper at the free speed F_S / b),
    # above F_threshold: F_N = F_c from then on (docs/design/cone.md section 2).
    assert c * np.interp(t_c, t, np.append(u["F_S"], u["F_S"][-1])) / (b + c) > param(scenario, "F_threshold")
    # Slipping with F lagging (w < 0), tau = +tau_K = mu_k F_N r_eff on F (docs/design/cone.md section 2):
    # w(t) = w0 + (tau_F / J_F - tau_B / J_B) t + mu_k r_eff (1/J_B + 1/J_F) (integral(F_S) - b x).
    # Once pressed, the cup's penetration settles to F_max / k at the rate lambda = k / (b + c);
    # at the lock it has settled (checked below), so x = g + F_max / k there.
    w0 = scenario["start_values"]["w_F_start"] - scenario["start_values"]["w_B_start"]
    a_ext = tau_F / J_F - tau_B / J_B
    k_f = mu_k * radius * (1 / J_B + 1 / J_F)
    t_lock = brentq(lambda x: w0 + a_ext * x + k_f * (impulse_S(x) - b * (g + F_max / k)), t_ramp, t[-1],
                    xtol=1e-15)
    assert math.exp(-k / (b + c) * (t_lock - t_ramp)) < 1e-15, "settled at the lock"
    assert w0 < 0 and t_c < t_ramp < t_lock < t[-1]

    # Free travel: X = integral(F_S) / b (linear between rows: exact), no normal force.
    free = t < t_c - NEAR_EVENT
    assert_close(r["X"][free], I_S[free] / b, rtol=EXACT, atol=1e-15, what="free travel X")
    assert np.all(r["F_N"][free] == 0.0) and np.all(r["F_N"][t > t_c + NEAR_EVENT] > 0.0)

    # The lock: the slip is linear once the normal force has settled, so the zero crossing of the
    # line through the last two slipping samples is the lock time. The slip carries the error of
    # integrating the exponential transient of F_N at rtol 1e-6: about 1e-6 of the friction
    # impulse before the ramp's end (mu_k r_eff (1/J_B + 1/J_F) integral(F_N) < 30 rad/s), 3e-5
    # rad/s, which shifts the crossing by 3e-5 / w' (w' > 600 rad/s^2) = 5e-8 s: 1e-7 s.
    k_lock = int(np.argmax(r["locked"]))
    assert k_lock > 2 and t[k_lock - 1] < t_lock <= t[k_lock] + NEAR_EVENT
    assert np.all(r["locked"][k_lock:]) and not np.any(r["locked"][:k_lock])
    assert t[k_lock - 2] > t_ramp + 20 * (b + c) / k, "the two samples are after the settling"
    assert abs(slip_zero_time(t, r["w"], k_lock) - t_lock) <= 1e-7

    # While slipping after the settling, tau = tau_K = mu_k F_max r_eff (exact to exp(-20)).
    settled = (t > t_ramp + 20 * (b + c) / k) & (t < t_lock - NEAR_EVENT)
    assert np.count_nonzero(settled) > 10
    assert_close(r["tau"][settled], mu_k * F_max * radius, rtol=EXACT, atol=0, what="tau while slipping")
    assert_close(r["tau_K"][settled], mu_k * F_max * radius, rtol=EXACT, atol=0, what="tau_K")

    # Locked: one inertia, tau = tau_req = (J_F tau_B - J_B tau_F) / (J_B + J_F) (docs/design/cone.md section 3),
    # well inside the static limit; both shafts at the momentum's speed.
    locked = t > t_lock + NEAR_EVENT
    J = J_B + J_F
    assert abs((J_F * tau_B - J_B * tau_F) / J) < scenario["start_values"]["mu_static"] * F_max * radius
    assert_close(r["tau"][locked], (J_F * tau_B - J_B * tau_F) / J, rtol=EXACT, atol=EXACT, what="tau locked")
    L0 = J_B * scenario["start_values"]["w_B_start"] + J_F * scenario["start_values"]["w_F_start"]
    w_locked = (L0 + (tau_B + tau_F) * t[locked]) / J
    for shaft in ("w_B", "w_F"):
        assert_close(r[shaft][locked], w_locked, rtol=EXACT, atol=0, what=f"{shaft} locked")


# ---------------------------------------------------------------------------------------------
# heating: a locked clutch heated by Q_H unlocks when the static limit falls to the carried torque

def test_heating_unlocks_when_the_static_limit_falls_to_the_carried_torque(runs):
    scenario, table, r = runs["heating"].scenario, runs["heating"].table, runs["heating"].r
    sv = scenario["start_values"]
    t = r["time"]
    u = held_inputs(table, t[:-1])
    assert sv["friction_model"] == 3 and sv["initial_state"] == 2 and param(scenario, "c_visc") == 0.0
    assert sv["extrapolation_method"] == 2 and sv.get("interpolation_method", 1) == 1  # Nearest, Linear
    assert all(np.ptp(u[n]) == 0 for n in ("tau_B", "tau_F", "N", "Q_H"))
    tau_B, tau_F, N, Q_H = (float(u[n][0]) for n in ("tau_B", "tau_F", "N", "Q_H"))
    J_B, J_F, m, T0 = sv["J_B"], sv["J_F"], sv["thermal_mass"], param(scenario, "temperature_start")
    temperatures = [sv[f"temperature_vector[{i + 1}]"] for i in range(sv["n_T"])]
    mu_S = [sv[f"mu_static_T_vector[{i + 1}]"] for i in range(sv["n_T"])]
    mu_K = [sv[f"mu_kinetic_T_vector[{i + 1}]"] for i in range(sv["n_T"])]
    # the default geometry's effective radius, as docs/design/cone.md prints it
    radius = r_eff(*(param(scenario, n) for n in ("d_o", "d_i", "alpha")))
    assert radius == pytest.approx(0.30462, abs=5e-6)
    N_r = N * radius

    def limit(T, mu):
        """Linear table with Nearest extrapolation (extrapolation_method 2), docs/design/cone.md sections 4, 5."""
        return np.interp(T, temperatures, mu) * N_r

    # Locked (docs/design/numerics.md F3): no friction loss, so T = T0 + Q_H t / m; the constraint torque
    # tau_req = (J_F tau_B - J_B tau_F) / J is constant; it unlocks when tau_S(T) falls to it.
    tau_req = (J_F * tau_B - J_B * tau_F) / (J_B + J_F)
    T_unlock = brentq(lambda T: limit(T, mu_S) - tau_req, temperatures[0], temperatures[-1], xtol=1e-13)
    t_unlock = (T_unlock - T0) * m / Q_H
    assert limit(T0, mu_S) > tau_req and 0 < t_unlock < t[-1]

    pre, post = t < t_unlock - NEAR_EVENT, t > t_unlock + NEAR_EVENT
    assert np.all(r["locked"][pre]) and np.all(r["mode"][pre] == 0)
    assert_close(r["T"][pre], T0 + Q_H * t[pre] / m, rtol=EXACT, atol=0, what="T while locked")
    assert_close(r["tau"][pre], tau_req, rtol=EXACT, atol=0, what="tau while locked")
    assert_close(r["tau_S"], limit(r["T"], mu_S), rtol=EXACT, atol=0, what="tau_S(T)")

    # The static test fails with tau_req > tau_S: F lags, Slipping- (mode -1, w < 0), tau = +tau_K(T).
    k_un = int(np.argmax(~r["locked"]))
    assert t[k_un - 1] < t_unlock <= t[k_un] + NEAR_EVENT
    assert np.all(~r["locked"][post]) and np.all(r["mode"][post] == -1) and np.all(r["w"][post] < 0)
    assert_close(r["tau"][post], limit(r["T"][post], mu_K), rtol=EXACT, atol=0, what="tau = tau_K(T) slipping")
    # Unlock time from the outputs: the slip leaves 0 smoothly, so the parabola through the first
    # three slipping samples crosses 0 at the unlock. Its remainder is w''' (t - t_i)^3 / 6, below
    # 1e-10 s here; what counts is the slip's integration error, at most rtol times the speeds
    # (1e-6 * 200 rad/s) over |w'| > 100 rad/s^2: 2e-6 s. Tolerance 1e-5 s (0.1 % of a step).
    coefficients = np.polyfit(t[k_un:k_un + 3], r["w"][k_un:k_un + 3], 2)
    t_zero = min(np.roots(coefficients).real, key=lambda x: abs(x - t[k_un]))
    assert abs(t_zero - t_unlock) <= 1e-5
    # Slip heating: T = T0 + (E_loss + Q_H t) / m (docs/design/cone.md section 6), to the integrator's rtol of
    # the temperature rise; it makes T rise faster than Q_H / m after the unlock.
    rise = r["T"][-1] - T0
    assert_close(r["T"] - T0, (r["E_loss"] + Q_H * t) / m, rtol=0, atol=RTOL_INTEGRATOR * rise, what="T balance")
    assert r["T"][-1] - (T0 + Q_H * t[-1] / m) > 10.0


# ---------------------------------------------------------------------------------------------
# dog_shift: DynamicModal, the sleeve held at the tooth tips until |w| < w_threshold

def test_dog_shift_engages_only_after_the_speeds_match(runs):
    scenario, table, r = runs["dog_shift"].scenario, runs["dog_shift"].table, runs["dog_shift"].r
    sv = scenario["start_values"]
    assert sv["torque_transmission_model"] == 4
    t = r["time"]
    u = held_inputs(table, t[:-1])
    J_R, J_H = sv["J_R"], sv["J_H"]
    J = J_R + J_H
    w_th = param(scenario, "w_threshold")
    g, h, z = (param(scenario, n) for n in ("ring_hub_backlash", "tooth_height", "overlap_length_threshold"))
    k, C = param(scenario, "k_engagement"), param(scenario, "C_engagement")
    v_static = param(scenario, "v_static_contact_threshold")
    b_free, b_engaged = sv["disengaged_viscous_coefficient"], sv["engaged_viscous_coefficient"]

    # Free shafts (tau = 0 while disengaged): exact sums of the held accelerations.
    w_R = sv["w_R_start"] + integral(u["tau_R"] / J_R, t)
    w_H = sv["w_H_start"] + integral(u["tau_H"] / J_H, t)
    slip = w_H - w_R
    # |w| falls below w_threshold (the slip is linear within each step) at t_match.
    k_m = int(np.argmax(np.abs(slip) < w_th))
    assert k_m > 0 and abs(slip[0]) > 50 * w_th
    t_match = zero_crossing(t[k_m - 1], abs(slip[k_m - 1]) - w_th, t[k_m], abs(slip[k_m]) - w_th)

    # The linkage (docs/design/dog.md sections 5, 6): F_S jumps to F at t_F; free at v = F / b_free until the
    # tooth tips at x_e = g; blocked (|w| >= w_threshold), the block pushes back with
    # k pen + C v, so (b_free + C) v = F - k pen and the linkage is held (static contact) once
    # v < v_static, at pen = (F - v_static (b_free + C)) / k. Released when |w| < w_threshold, it
    # travels freely again and engages at the overlap threshold x_e = g + z.
    k_F = int(np.argmax(u["F_S"] > 0))
    t_F, F = t[k_F], u["F_S"][k_F]
    assert np.all(u["F_S"][k_F:] == F) and F > v_static * (b_free + C)
    t_tips = t_F + g * b_free / F
    X_hold = g + (F - v_static * (b_free + C)) / k
    t_engage = t_match + (g + z - X_hold) * b_free / F
    assert t_tips < t_match - 1e-3
    w_engage = np.interp(t_engage, t, slip)
    assert abs(w_engage) < w_th, "the scenario engages before the slip leaves the band again"

    # Never engaged before the closed-form time, in particular not while |w| >= w_threshold;
    # engaged from then on.
    assert not np.any(r["engaged"][t < t_engage - NEAR_EVENT])
    assert np.all(r["engaged"][t > t_engage + NEAR_EVENT]) and np.all(r["mode"][t > t_engage + NEAR_EVENT] == 3)
    held = (t > t_tips + 1e-3) & (t < t_match - NEAR_EVENT)
    assert np.count_nonzero(held) > 100 and np.all(r["mode"][held] == 2)
    assert_close(r["X"][held], X_hold, rtol=0, atol=1e-12, what="X held at the tooth tips")
    # The release and the engagement times read off X (exact, linear in t): free travel at
    # F / b_free from X_hold after the release, engaged travel at F / b_engaged from g + z.
    released = (t > t_match + NEAR_EVENT) & (t < t_engage - NEAR_EVENT)
    assert np.count_nonzero(released) >= 3
    assert_close(t[released] - (r["X"][released] - X_hold) * b_free / F, t_match, rtol=0, atol=EVENT_TIME_TOL,
                 what="release time from X")
    engaging = (t > t_engage + NEAR_EVENT) & (t < t_engage + (h - z) * b_engaged / F - NEAR_EVENT)
    assert np.count_nonzero(engaging) >= 3
    assert_close(t[engaging] - (r["X"][engaging] - g - z) * b_engaged / F, t_engage, rtol=0,
                 atol=EVENT_TIME_TOL, what="engagement time from X")

    # Engaged: rigid lock (docs/design/dog.md section 1), the speeds merged conserving momentum, the impact
    # loss J_R J_H / J w^2 / 2 in E_loss, tau the constraint torque of the held inputs.
    after = t > t_engage + NEAR_EVENT
    L = J_R * sv["w_R_start"] + J_H * sv["w_H_start"] + integral(u["tau_R"] + u["tau_H"], t)
    for shaft in ("w_R", "w_H"):
        assert_close(r[shaft][after], L[after] / J, rtol=EXACT, atol=0, what=f"{shaft} engaged")
    assert_close(r["E_loss"][after], 0.5 * J_R * J_H / J * w_engage**2, rtol=EXACT, atol=1e-15, what="E_loss")
    rows = np.nonzero(after)[0]
    tau = (J_H * u["tau_R"][rows - 1] - J_R * u["tau_H"][rows - 1]) / J  # inputs of the step ending at the row
    assert_close(r["tau"][rows], tau, rtol=EXACT, atol=EXACT, what="tau engaged")
    assert np.ptp(tau) > 10.0, "the drive torque after the shift goes through the dog"


# ---------------------------------------------------------------------------------------------
# rattle: DynamicWithBacklash, engine torsionals drive the teeth across the backlash

RATTLE_MEAN, RATTLE_AMPLITUDE, RATTLE_FREQUENCY = 5.0, 150.0, 25.0  # tau_R = mean + A sin(2 pi f t)


def test_rattle_teeth_hit_flank_to_flank(runs):
    scenario, table, r = runs["rattle"].scenario, runs["rattle"].table, runs["rattle"].r
    sv = scenario["start_values"]
    assert sv["torque_transmission_model"] == 3 and sv["initial_state"] == 2
    # The excitation the expectations below are derived for is the one in input.csv.
    excitation = RATTLE_MEAN + RATTLE_AMPLITUDE * np.sin(2 * math.pi * RATTLE_FREQUENCY * table["time"])
    assert_close(table["tau_R"], excitation, rtol=0, atol=1e-8, what="tau_R in input.csv")
    assert np.all(table["tau_H"] == -RATTLE_MEAN), "a drag equal to the mean drive torque"
    t = r["time"]
    u = held_inputs(table, t[:-1])
    J_R, J_H = sv["J_R"], sv["J_H"]
    J = J_R + J_H
    b = param(scenario, "delta_phi_backlash") / 2
    k, C = param(scenario, "k_backlash"), param(scenario, "C_backlash")

    # Teeth in steady contact would carry (J_H tau_R - J_R tau_H) / J = mean + (J_H / J) A sin:
    # its alternating part exceeds the mean, so the teeth cannot stay on a flank in any cycle.
    assert J_H / J * RATTLE_AMPLITUDE > RATTLE_MEAN

    # The first free flight from the centred locked start (dphi = delta_phi_start = 0, equal
    # speeds): exact parabolas of the held relative acceleration, up to the first flank.
    a = u["tau_H"] / J_H - u["tau_R"] / J_R
    h = np.diff(t)
    w_free = running_sum(a * h)
    dphi_free = param(scenario, "delta_phi_start") + running_sum(w_free[:-1] * h + 0.5 * a * h**2)
    first = int(np.argmax(np.abs(dphi_free) > b))
    assert first > 10
    assert_close(r["dphi"][:first], dphi_free[:first], rtol=0, atol=1e-12, what="first free flight dphi")
    assert_close(r["w"][:first], w_free[:first], rtol=0, atol=1e-12, what="first free flight w")
    assert np.all(r["tau"][:first] == 0.0)

    # The contact torque is the ElastoBacklash law of docs/design/dog.md section 4 at every row (latched gap
    # centre 0: theta = dphi), evaluated on the row's dphi and w: the same arithmetic, round-off.
    theta, w = r["dphi"], r["w"]
    tc = np.where(theta > b, k * (theta - b), np.where(theta < -b, k * (theta + b), 0.0))
    td = C * w
    push = np.where(theta > b, np.where(tc + td <= 0, 0.0, tc + np.minimum(tc, td)),
                    np.where(theta < -b, np.where(tc + td >= 0, 0.0, tc + np.maximum(tc, td)), 0.0))
    assert_close(r["tau"], -push, rtol=1e-12, atol=1e-9, what="contact law")

    # Repeated impacts on both flanks. The teeth leave a flank in every cycle (above) and the
    # alternating drive swings them across the gap: at least one flank change per excitation
    # period, and never more than two periods on one flank. Contacts last about
    # pi sqrt(J_R J_H / J / k) = 0.13 ms, more than two output intervals, so none falls between
    # rows and the rows see every contact.
    assert math.pi * math.sqrt(J_R * J_H / J / k) > 2 * scenario["output_interval"]
    contact = r["tau"] != 0
    starts = np.nonzero(contact[1:] & ~contact[:-1])[0] + 1
    flank = np.sign(r["tau"][starts])  # +1: theta < -b, -1: theta > b
    changes = t[starts[1:][flank[1:] != flank[:-1]]]
    periods = t[-1] * RATTLE_FREQUENCY
    assert len(changes) >= periods, f"{len(changes)} flank changes in {periods:g} periods"
    assert np.max(np.diff(np.concatenate([[0.0], changes, [t[-1]]]))) < 2 / RATTLE_FREQUENCY
    # E_loss grows in every contact (the damper) and is constant in free play.
    ends = np.nonzero(~contact[1:] & contact[:-1])[0] + 1
    assert len(ends) >= len(starts) - 1
    assert np.all(r["E_loss"][ends] > r["E_loss"][starts[:len(ends)] - 1])
    free = ~contact & (np.abs(theta) <= b)
    both_free = free[1:] & free[:-1]
    assert np.all(np.abs(np.diff(r["E_loss"])[both_free]) <= 1e-12 * 0.5 * J * sv["w_R_start"] ** 2)
