"""fmu/Cone.fmu and fmu/Dog.fmu in OSP's libcosim (libcosimpy 0.0.6, libcosim 0.11.2), against fmpy.

libcosim is a second, independent FMI 2.0 importer (a C++ master on the FMI Library). Run alone,
an FMU gets from libcosim and from fmpy.simulate_fmu the same calls into the same library with
the same communication steps, so the outputs can differ only where the two masters differ: how
start values and inputs reach the FMU, and the double-precision times of the grid.

Time grid. libcosim counts time in integer nanoseconds (a step of 1e-3 s is 1_000_000 ns,
simulate_until takes ns too) and calls fmi2DoStep(t_k, t_k+1 - t_k) with t_k = k H_ns / 1e9
(its to_double_time_point / to_double_duration), so that t_k + H_k is exactly t_k+1 in double.
fmpy takes t_k = k * H: at 1 ms, 51 of the 400 points differ from libcosim's by one ulp (1238 of
4000 at 0.1 ms). The FMU integrates from each t_k to exactly t_k + H_k, so a one-ulp shift of a
grid point changes its results only by round-off; on the same double grid they are identical
bit for bit (test_same_double_grid_same_bits).

Tolerance SAME = 1e-12, relative to the largest magnitude of each output over the run (at least
1): each output is a sum of at most 4000 steps' increments with a relative round-off of about
1e-16 each, so round-off stays below 4000 x 2.2e-16 = 1e-12 of the scale. Observed: at most
2e-15 of the scale (4e-13 W on P_loss). Any physical difference (an input one step late, a
start value or parameter not set) is orders of magnitude larger. Closed-form checks use
EXACT = 1e-9 relative, as the acceptance tests do (piecewise constant accelerations: DP5 is
exact up to round-off and located event times).

What libcosim does differently, found here (README "Other importers", "OSP libcosim"):
- It ignores Enumeration variables (torque_transmission_model, friction_model, initial_state,
  ...), so only the default configuration of each FMU can be run; Real, Integer and Boolean
  parameters and every input work.
- fmi2SetupExperiment comes without stop time and without tolerance: the FMU uses its default
  rtol 1e-6, which is also the DefaultExperiment tolerance fmpy passes.
- An override set before the step that starts at t acts from t, as a jump at t in fmpy's input
  table. A scenario event at t acts from the first grid point >= t; fmpy instead ends a step at
  an input event, so between grid points the two differ by up to one step. A scenario without
  "end" resets its overrides one step after its last event.
- libcosimpy's time_series_*_samples drops the last sample when the samples start at step 0 (it
  trims as many entries as there are step numbers equal to 0), so samples are read from step 1.
"""

import json
import re
import subprocess
import sys

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message

from conftest import MODELS, ROOT, cone_lock, fmu_defaults, packed_fmu, slip_zero_time
from units import RAD_S_PER_RPM, RPM_PER_RAD_S  # scripts/units.py (conftest.py puts scripts/ on sys.path)

SAME = 1e-12
EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
H_NS = 1_000_000  # the DefaultExperiment stepSize of both FMUs, 1e-3 s

# libcosimpy logs at TRACE by default (the FMI Library's debug messages, a line per FMU step):
# warnings and errors only, so that a failure's log stays readable.
log_output_level(CosimLogLevel.WARNING)


def libcosim_run(fmu_path, start_values=None, step_ns=H_NS, stop_ns=None, overrides=(), scenario=None):
    """Runs one FMU alone in a libcosim execution of fixed step step_ns.

    start_values are set with the execution's initial values (before initialization, as an
    importer's start values), overrides are (t_ns, {input: value}) applied through an override
    manipulator before the step that starts at t_ns, scenario is a libcosim scenario file
    loaded at t = 0. Returns {name: array} of every Real and Integer output after each step
    (t = step_ns .. stop_ns), with "time" in seconds from the observer's integer ns.
    """
    md = fmpy.read_model_description(str(fmu_path))
    variables = {v.name: v for v in md.modelVariables}
    if stop_ns is None:
        stop_ns = round(float(md.defaultExperiment.stopTime) * 1e9)
    execution = CosimExecution.from_step_size(step_ns)
    slave = CosimLocalSlave(str(fmu_path), fmu_path.stem.lower())
    index = execution.add_local_slave(slave)
    assert index >= 0, f"libcosim cannot load {fmu_path.name}: {get_last_error_message()}"

    for name, value in (start_values or {}).items():
        v = variables[name]
        setter = {"Real": execution.real_initial_value, "Integer": execution.integer_initial_value,
                  "Boolean": execution.boolean_initial_value}[v.type]
        assert setter(index, v.valueReference, value), f"{name}: {get_last_error_message()}"

    outputs = [v for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Integer")]
    n = stop_ns // step_ns
    observer = CosimObserver.create_time_series(buffer_size=n + 1)
    assert execution.add_observer(observer)
    for v in outputs:
        kind = CosimVariableType.REAL if v.type == "Real" else CosimVariableType.INTEGER
        assert observer.start_time_series(index, v.valueReference, kind)

    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator)
    if scenario is not None:
        manager = CosimManipulator.create_scenario_manager()
        assert execution.add_manipulator(manager)
        assert execution.load_scenario(manager, str(scenario)), get_last_error_message()

    # simulate_until always takes at least one step, so it is only called to go forward.
    for t_ns, values in sorted(overrides, key=lambda o: o[0]):
        if t_ns > execution.status().current_time:
            assert execution.simulate_until(t_ns), get_last_error_message()
        for name, value in values.items():
            assert manipulator.slave_real_values(index, [variables[name].valueReference], [value])
    assert execution.simulate_until(stop_ns), get_last_error_message()
    assert execution.status().current_time == stop_ns

    result = {}
    for v in outputs:
        read = observer.time_series_real_samples if v.type == "Real" else observer.time_series_integer_samples
        times, steps, values = read(index, v.valueReference, from_step=1, sample_count=n)
        assert list(steps) == list(range(1, n + 1)), f"{v.name}: steps {steps[:3]}..{steps[-3:]}"
        assert list(times) == [k * step_ns for k in range(1, n + 1)], "integer ns grid"
        result[v.name] = np.array(values, dtype=float)
    result["time"] = np.arange(1, n + 1) * step_ns / 1e9
    return result


def assert_same(lc, reference, what):
    """libcosim's rows (from the first step) against a full fmpy result (row 0 = initial state)."""
    assert len(reference) == len(lc["time"]) + 1, f"{what}: {len(reference)} fmpy rows"
    # fmpy's k * H and libcosim's k H_ns / 1e9 are the same time to within one ulp.
    assert np.all(np.abs(reference["time"][1:] - lc["time"]) <= np.spacing(lc["time"])), what
    for name, values in lc.items():
        expected = np.asarray(reference[name][1:], dtype=float)
        scale = max(1.0, float(np.max(np.abs(expected))))
        err = np.abs(values - expected)
        k = int(np.argmax(err))
        assert err[k] <= SAME * scale, (
            f"{what}: {name} differs by {err[k]:.3e} at t = {lc['time'][k]:.6f} s "
            f"(libcosim {values[k]!r}, fmpy {expected[k]!r}; tolerance {SAME * scale:.1e})")


# ---------------------------------------------------------------------------------------------
# Loading, variables and the time grid


@pytest.mark.parametrize("which", MODELS)
def test_libcosim_sees_every_variable_but_the_enumerations(which):
    path = packed_fmu(ROOT / "fmu" / f"{which}.fmu")
    md = fmpy.read_model_description(str(path))
    execution = CosimExecution.from_step_size(H_NS)
    slave = CosimLocalSlave(str(path), which.lower())
    index = execution.add_local_slave(slave)
    assert index == 0, get_last_error_message()
    seen = {v.name.decode(): (v.reference, CosimVariableType(v.type).name) for v in execution.slave_variables(index)}
    types = {"Real": "REAL", "Integer": "INTEGER", "Boolean": "BOOLEAN"}
    expected = {v.name: (v.valueReference, types[v.type]) for v in md.modelVariables if v.type != "Enumeration"}
    assert seen == expected
    # An enumeration cannot be set either, not even as the Integer it is on the C side.
    enumeration = next(v for v in md.modelVariables if v.type == "Enumeration")
    assert not execution.integer_initial_value(index, enumeration.valueReference, 1)
    assert "not found in model description" in get_last_error_message()


def test_the_fmu_steps_exactly_on_libcosims_nanosecond_grid(cone_fmu_path):
    """With TRACE logging libcosim switches the FMU's logging on: the FMU's logAll message
    'fmi2DoStep: t = ...' prints the end time t + H it computed (shortest round-trip decimal),
    so the log shows exactly what the FMU saw. libcosim logs to stdout; a subprocess, so that the
    whole log is read."""
    worker = (
        "import sys\n"
        "from libcosimpy.CosimExecution import CosimExecution\n"
        "from libcosimpy.CosimSlave import CosimLocalSlave\n"
        "from libcosimpy.CosimLogging import CosimLogLevel, log_output_level\n"
        "log_output_level(CosimLogLevel.TRACE)\n"
        "execution = CosimExecution.from_step_size(int(sys.argv[2]))\n"
        "slave = CosimLocalSlave(sys.argv[1], 'cone')\n"
        "execution.add_local_slave(slave)\n"
        "assert execution.simulate_until(int(sys.argv[3]))\n"
    )
    for step_ns, stop_ns in ((1_000_000, 400_000_000), (100_000, 100_000_000)):
        run = subprocess.run([sys.executable, "-c", worker, str(cone_fmu_path), str(step_ns), str(stop_ns)],
                             capture_output=True, text=True)
        assert run.returncode == 0, (run.stdout + run.stderr)[-2000:]
        ends = [float(x) for x in re.findall(r"fmi2DoStep: t = (\S+): ", run.stdout)]
        n = stop_ns // step_ns
        assert ends == [k * step_ns / 1e9 for k in range(1, n + 1)], f"H = {step_ns} ns"
        fmpy_grid = [k * (step_ns / 1e9) for k in range(1, n + 1)]
        assert ends != fmpy_grid, "the two grids differ somewhere, so the check above tells them apart"
        # No stop time is set (the FMU logs its experiment with Rust's Debug format).
        assert re.search(r"fmi2SetupExperiment: .*\bstop_time: None\b", run.stdout), "stop time set"


def test_same_double_grid_same_bits(cone, cone_fmu_path):
    """The Cone's default run in libcosim, bit for bit equal to an FMU2Slave master that steps
    on libcosim's grid t_k = k H_ns / 1e9; fmpy.simulate_fmu (grid k H) equal to round-off."""
    for step_ns in (1_000_000, 100_000):
        lc = libcosim_run(cone_fmu_path, step_ns=step_ns)
        n = len(lc["time"])
        names = [v.name for v in cone.model_description.modelVariables
                 if v.causality == "output" and v.type == "Real"]
        vrs = [v.valueReference for v in cone.model_description.modelVariables if v.name in names]
        slave = FMU2Slave(guid=cone.model_description.guid, unzipDirectory=cone.unzipdir,
                          modelIdentifier="Cone", instanceName="replica")
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        rows = []
        for k in range(n):
            t = k * step_ns / 1e9
            slave.doStep(t, (k + 1) * step_ns / 1e9 - t)
            rows.append(slave.getReal(vrs))
        slave.terminate()
        slave.freeInstance()
        replica = np.array(rows)
        for j, name in enumerate(names):
            assert np.array_equal(lc[name].view(np.uint64), replica[:, j].view(np.uint64)), name
        reference = cone.simulate({}, None, step_ns / 1e9, n * step_ns / 1e9)
        assert_same(lc, reference, f"Cone default, H = {step_ns} ns")
        assert any(not np.array_equal(lc[name], reference[name][1:]) for name in names), \
            "fmpy's grid is not libcosim's: some output differs in its last bits"


# ---------------------------------------------------------------------------------------------
# Default experiments and changed start values


def test_cone_default_experiment(cone, cone_fmu_path):
    md = cone.model_description
    lc = libcosim_run(cone_fmu_path)
    assert_same(lc, cone.simulate({}, None, 1e-3, float(md.defaultExperiment.stopTime)), "Cone default")
    # The README's figures: lock at 0.1637 s at 1214 rpm, 78.3 J.
    ref = cone_lock(fmu_defaults(md))
    assert slip_zero_time(lc["time"], lc["w"]) == pytest.approx(ref["t_slip"], abs=EVENT_TIME_TOL)
    assert lc["w_B"][-1] == pytest.approx(ref["w_lock"], rel=EXACT)
    assert lc["w_F"][-1] == pytest.approx(ref["w_lock"], rel=EXACT)
    assert lc["E_loss"][-1] == pytest.approx(ref["E_loss"], rel=EXACT)
    rounded = (round(ref["t_slip"], 4), round(ref["w_lock"] * RPM_PER_RAD_S), round(ref["E_loss"], 1))
    assert rounded == (0.1637, 1214, 78.3)


def test_dog_default_engages_at_once(dog, dog_fmu_path):
    md = dog.model_description
    lc = libcosim_run(dog_fmu_path)
    assert_same(lc, dog.simulate({}, None, 1e-3, float(md.defaultExperiment.stopTime)), "Dog default")
    # S = 1 at |w| = 3 rpm < w_threshold: engaged from t = 0, speeds merged (docs/design/dog.md 1, 2).
    d = fmu_defaults(md)
    j_r, j_h, w_r, w_h = (d[n] for n in ("J_R", "J_H", "w_R_start", "w_H_start"))
    assert np.all(lc["mode"] == 1)
    assert np.all(lc["w_R"] == lc["w_H"])
    assert lc["w_H"] == pytest.approx((j_r * w_r + j_h * w_h) / (j_r + j_h), rel=EXACT)
    assert lc["E_loss"][-1] == pytest.approx(0.5 * j_r * j_h / (j_r + j_h) * (w_h - w_r) ** 2, rel=EXACT)


def test_dog_start_values_and_a_shift_command_that_waits(dog, dog_fmu_path):
    """A heavier ring at 1000 rpm, the hub at 900 rpm driven by tau_H = 2 N.m, both set as
    start values (a parameter, a start speed, inputs); the shift command S comes at 20 ms
    through the override manipulator and waits until |w| < w_threshold (docs/design/dog.md 2)."""
    md = dog.model_description
    d = fmu_defaults(md)
    j_r, j_h, w_r, w_thr = 0.02, d["J_H"], d["w_R_start"], d["w_threshold"]
    w_h, tau_h = 900 * RAD_S_PER_RPM, 2.0
    start_values = {"J_R": j_r, "w_H_start": w_h}
    lc = libcosim_run(dog_fmu_path, {**start_values, "S": 0.0, "tau_H": tau_h}, overrides=[(20_000_000, {"S": 1.0})])
    table = dog.input_table((0.0, {"tau_H": tau_h}), (0.02, {"tau_H": tau_h}),
                            (0.02, {"tau_H": tau_h, "S": 1.0}), (0.1, {"tau_H": tau_h, "S": 1.0}))
    assert_same(lc, dog.simulate(start_values, table, 1e-3, 0.1), "Dog shift")
    # The hub gains tau_H / J_H until |w| = w_threshold, then the two merge.
    t_engage = (w_r - w_h - w_thr) / (tau_h / j_h)
    k = int(np.argmax(lc["mode"] == 1))
    assert lc["time"][k - 1] < t_engage <= lc["time"][k]
    w_merged = (j_r * w_r + j_h * (w_r - w_thr)) / (j_r + j_h)
    assert lc["w_H"][-1] == pytest.approx(w_merged + tau_h / (j_r + j_h) * (0.1 - t_engage), rel=EXACT)
    assert lc["E_loss"][-1] == pytest.approx(0.5 * j_r * j_h / (j_r + j_h) * w_thr**2, rel=EXACT)


# ---------------------------------------------------------------------------------------------
# Inputs changed during the run


def test_cone_inputs_changed_on_the_grid(cone, cone_fmu_path):
    """N = 0 at the start (a start value of the input), then N = 200 N and tau_B = 5 N.m from
    50 ms through the override manipulator: the same as a jump at 0.05 in fmpy's input table."""
    lc = libcosim_run(cone_fmu_path, {"N": 0.0}, overrides=[(50_000_000, {"N": 200.0, "tau_B": 5.0})])
    on = {"N": 200.0, "tau_B": 5.0}
    table = cone.input_table((0.0, {}), (0.05, {}), (0.05, on), (0.4, on))
    assert_same(lc, cone.simulate({}, table, 1e-3, 0.4), "Cone, N and tau_B from 50 ms")
    md = cone.model_description
    before = lc["time"] <= 0.05
    assert np.all(lc["w_B"][before] == fmu_defaults(md)["w_B_start"]), "no friction before 50 ms"
    assert np.all(lc["mode"][-10:] == 0), "locked at the end"


def test_a_scenario_event_between_grid_points_acts_at_the_next_one(cone, cone_fmu_path, tmp_path):
    """A scenario file sets N = 100 N at 50.5 ms, between the grid points 50 and 51 ms. libcosim
    applies it from 51 ms; fmpy ends a step at the event and applies it from 50.5 ms. So the
    libcosim run equals fmpy's with the jump at 51 ms, and locks 0.5 ms later than fmpy's with
    the jump at 50.5 ms."""
    md = cone.model_description
    scenario = tmp_path / "n_on.json"
    event = {"time": 0.0505, "model": "cone", "variable": "N", "action": "override", "value": 100.0}
    scenario.write_text(json.dumps({"events": [event], "end": 0.4}))
    lc = libcosim_run(cone_fmu_path, {"N": 0.0}, scenario=scenario)

    def fmpy_jump_at(t_on):
        table = cone.input_table((0.0, {}), (t_on, {}), (t_on, {"N": 100.0}), (0.4, {"N": 100.0}))
        return cone.simulate({}, table, 1e-3, 0.4)

    assert_same(lc, fmpy_jump_at(0.051), "scenario event at 50.5 ms vs fmpy jump at 51 ms")
    t_slip = cone_lock(fmu_defaults(md), 100.0)["t_slip"]
    assert slip_zero_time(lc["time"], lc["w"]) == pytest.approx(0.051 + t_slip, abs=EVENT_TIME_TOL)
    early = fmpy_jump_at(0.0505)
    assert slip_zero_time(early["time"], early["w"]) == pytest.approx(0.0505 + t_slip, abs=EVENT_TIME_TOL)

    # Without "end" the scenario finishes one step after its last event and resets the override:
    # N is back at its start value 0 from 52 ms on.
    scenario.write_text(json.dumps({"events": [event]}))
    once = libcosim_run(cone_fmu_path, {"N": 0.0}, scenario=scenario)
    assert list(once["time"][once["F_N"] > 0]) == [0.052]
