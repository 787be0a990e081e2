"""Shared fixtures and helpers for the Python tests of the packed FMUs (run `scripts/build` first).

The closed forms here are the tests' own (from docs/design), kept apart from scripts/, whose
results the tests check. What is only a way of reading a result or writing a number, the
zero crossing through two samples (scripts/crossing.py) and the unit conversions
(scripts/units.py), the tests share with scripts/: this file puts scripts/ on sys.path for
every test module.
"""

import math
import shutil
import sys
from pathlib import Path

import fmpy
from fmpy.util import read_csv
import numpy as np
import pytest
from scipy.integrate import quad

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from crossing import zero_crossing  # noqa: E402 (scripts/crossing.py, after its directory is on sys.path)

# Every model of the library, one FMU each (modelIdentifier): modelDescription/ holds exactly the
# registered ones, which tests/model_description.rs checks against models::MODELS.
MODELS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))
CONE_FMU = ROOT / "fmu" / "Cone.fmu"
DOG_FMU = ROOT / "fmu" / "Dog.fmu"

# The inputs of each FMU, in model-description order. Every input table given to fmpy has all
# of them (unused ones at 0), so fmpy does not warn about missing inputs.
CONE_INPUTS = ("tau_B", "tau_F", "N", "F_S", "Q_H")
DOG_INPUTS = ("tau_R", "tau_H", "S", "x_S", "F_S", "Q_T")


def fmu_defaults(model):
    """The Real start values of an FMU as {name: float}, from its model description: the
    defaults of its parameters, start speeds and inputs.

    `model` is the FMU's path or its fmpy ModelDescription. Integer, Boolean and Enumeration
    variables are left out.
    """
    if not hasattr(model, "modelVariables"):
        model = fmpy.read_model_description(str(model))
    return {v.name: float(v.start) for v in model.modelVariables if v.type == "Real" and v.start is not None}


def r_eff(d_o, d_i, alpha):
    """The Cone's effective radius, wedge factor included: the kinetic torque is
    tau_K = mu_kinetic F_N r_eff for the axial force F_N (docs/design/cone.md section 2).

    Derived here from first principles rather than by the closed form the FMU evaluates (a
    test that re-implements the formula it checks would share its mistakes). The contact
    surface is the cone's frustum between the radii d_i / 2 and d_o / 2, its generator at the
    half-angle alpha to the axis (alpha = 90 deg: a flat disc), under a uniform contact
    pressure p. Along the generator, s from 0 to (d_o - d_i) / (2 sin(alpha)), the radius is
    r = d_i / 2 + s sin(alpha) and a ring of width ds has the area dA = 2 pi r ds. The pressure
    acts along the surface normal, which makes the angle 90 deg - alpha with the axis, so
    F_N = integral of p sin(alpha) dA; the friction force mu p dA acts along the ring at the
    lever arm r, so T = integral of mu p r dA; r_eff = T / (mu F_N). The two integrals are
    computed numerically (scipy's adaptive Gauss-Kronrod quadrature, exact to round-off for
    these polynomials in s); p and mu cancel and are taken as 1.
    """
    r_i = d_i / 2
    length = (d_o - d_i) / (2 * math.sin(alpha))

    def radius(s):
        return r_i + s * math.sin(alpha)

    def area(s):  # dA / ds
        return 2 * math.pi * radius(s)

    axial_force, _ = quad(lambda s: math.sin(alpha) * area(s), 0.0, length)
    torque, _ = quad(lambda s: radius(s) * area(s), 0.0, length)
    return torque / axial_force


def cone_lock(p, normal_force=None):
    """Closed form of a Cone engagement from its start speeds at a constant normal force, no
    input torque (docs/design/cone.md sections 2, 3).

    `p` holds the Cone's J_B, J_F, w_B_start, w_F_start, mu_kinetic, d_o, d_i, alpha and, unless
    `normal_force` is given, N (e.g. fmu_defaults(...), with J_F replaced for a merged inertia).
    While slipping the kinetic torque tau_K = mu_kinetic N r_eff is constant, so the slip falls
    linearly at tau_K (1/J_B + 1/J_F) from w_B_start - w_F_start to 0. Returns tau_K, t_slip
    (how long it slips: the lock time of a run that slips from t = 0), w_lock (the common speed
    after the lock, from the angular momentum) and E_loss (0.5 J_B J_F / (J_B + J_F) dw0^2, all
    the relative kinetic energy).
    """
    n = p["N"] if normal_force is None else normal_force
    j_b, j_f = p["J_B"], p["J_F"]
    tau_k = p["mu_kinetic"] * n * r_eff(p["d_o"], p["d_i"], p["alpha"])
    j_red = j_b * j_f / (j_b + j_f)
    dw0 = p["w_B_start"] - p["w_F_start"]
    return dict(
        tau_K=tau_k,
        t_slip=j_red * abs(dw0) / tau_k,
        w_lock=(j_b * p["w_B_start"] + j_f * p["w_F_start"]) / (j_b + j_f),
        E_loss=0.5 * j_red * dw0**2,
    )


def slip_zero_time(t, w, k=None):
    """Where a slip that is linear while slipping reaches zero: the zero crossing of the line
    through the last two slipping samples k - 2 and k - 1, exact for a linear slip (unlike the
    first locked sample, which only bounds the lock). k is the first locked row, by default the
    first row where w == 0 (a locked Cone has w exactly 0)."""
    if k is None:
        k = int(np.argmax(np.asarray(w) == 0.0))
    assert k >= 2, "locks after at least two slipping samples"
    crossing = zero_crossing(t[k - 2], w[k - 2], t[k - 1], w[k - 1])
    assert crossing is not None, "the two slipping samples have the same slip"
    return crossing


def fmpy_file_run(fmu, start_values, input_file, stop_time, step):
    """fmpy.simulate_fmu as `fmpy simulate --input-file` runs it, recording every output: the
    reference the other importers are compared with. None for the stop time or the step takes
    the FMU's DefaultExperiment."""
    outputs = [v.name for v in fmpy.read_model_description(str(fmu)).modelVariables
               if v.causality == "output"]
    return fmpy.simulate_fmu(
        str(fmu),
        start_values=start_values,
        input=None if input_file is None else read_csv(str(input_file)),
        stop_time=stop_time,
        output_interval=step,
        output=outputs,
    )


def packed_fmu(path):
    if not path.is_file():
        pytest.fail(f"{path} does not exist: run scripts/build first")
    return path


@pytest.fixture(scope="session")
def cone_fmu_path():
    return packed_fmu(CONE_FMU)


@pytest.fixture(scope="session")
def dog_fmu_path():
    return packed_fmu(DOG_FMU)


class FmuRunner:
    """Extracts an FMU once and runs fmpy.simulate_fmu on the extracted directory.

    `inputs` are the names of the FMU's inputs in model-description order: the columns of every
    input table this runner builds.
    """

    def __init__(self, fmu_path, unzipdir, inputs):
        self.fmu_path = fmu_path
        self.unzipdir = unzipdir
        self.inputs = tuple(inputs)
        self.model_description = fmpy.read_model_description(fmu_path)
        declared = [v.name for v in self.model_description.modelVariables if v.causality == "input"]
        assert declared == list(self.inputs), f"{fmu_path.name} declares the inputs {declared}"

    def input_table(self, *rows):
        """Structured input array from rows (time, {input name: value}); inputs not named are 0.

        fmpy interpolates the table linearly at the start of each doStep and holds the value
        over the step; a repeated time is an input event (a jump, and a communication point).
        """
        table = np.zeros(len(rows), dtype=[("time", np.float64)] + [(n, np.float64) for n in self.inputs])
        for i, (t, values) in enumerate(rows):
            table["time"][i] = t
            for name, value in values.items():
                table[name][i] = value
        return table

    def simulate(self, start_values, input_table, step_size, stop_time, log=None,
                 fmi_type="CoSimulation", **options):
        """fmpy.simulate_fmu with output_interval = step_size (in Co-Simulation the
        communication step; in Model Exchange fmpy's solver and `options` integrate).

        With a list `log`, every FMU log message is appended to it as (status, category, text)
        (debug logging on, so logEvents messages are included); it is filled even when the run
        fails with an exception.
        """
        if log is not None:
            def logger(_env, _instance, status, category, message):
                log.append((status, category.decode(), message.decode()))

            options.update(logger=logger, debug_logging=True)
        return fmpy.simulate_fmu(
            self.unzipdir,
            model_description=self.model_description,
            fmi_type=fmi_type,
            start_values=dict(start_values),
            input=input_table,
            output_interval=step_size,
            stop_time=stop_time,
            **options,
        )


def runner(fmu_path, inputs):
    unzipdir = fmpy.extract(str(fmu_path))
    try:
        yield FmuRunner(fmu_path, unzipdir, inputs)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


@pytest.fixture(scope="session")
def cone(cone_fmu_path):
    yield from runner(cone_fmu_path, CONE_INPUTS)


@pytest.fixture(scope="session")
def dog(dog_fmu_path):
    yield from runner(dog_fmu_path, DOG_INPUTS)
