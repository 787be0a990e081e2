"""Shared fixtures for the Python tests of the packed FMUs (run `scripts/build` first)."""

import shutil
from pathlib import Path

import fmpy
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
CONE_FMU = ROOT / "fmu" / "Cone.fmu"

# The inputs of Cone.fmu, in model-description order. Every input table given to fmpy has all
# of them (unused ones at 0), so fmpy does not warn about missing inputs.
CONE_INPUTS = ("tau_B", "tau_F", "N", "F_S", "Q_H")


@pytest.fixture(scope="session")
def cone_fmu_path():
    if not CONE_FMU.is_file():
        pytest.fail(f"{CONE_FMU} does not exist: run scripts/build first")
    return CONE_FMU


class ConeRunner:
    """Extracts Cone.fmu once and runs fmpy.simulate_fmu on the extracted directory."""

    def __init__(self, fmu_path, unzipdir):
        self.fmu_path = fmu_path
        self.unzipdir = unzipdir
        self.model_description = fmpy.read_model_description(fmu_path)

    @staticmethod
    def input_table(*rows):
        """Structured input array from rows (time, {input name: value}); inputs not named are 0.

        fmpy interpolates the table linearly at the start of each doStep and holds the value
        over the step; a repeated time is an input event (a jump, and a communication point).
        """
        table = np.zeros(len(rows), dtype=[("time", np.float64)] + [(n, np.float64) for n in CONE_INPUTS])
        for i, (t, values) in enumerate(rows):
            table["time"][i] = t
            for name, value in values.items():
                table[name][i] = value
        return table

    def simulate(self, start_values, input_table, step_size, stop_time):
        return fmpy.simulate_fmu(
            self.unzipdir,
            model_description=self.model_description,
            fmi_type="CoSimulation",
            start_values=dict(start_values),
            input=input_table,
            output_interval=step_size,
            stop_time=stop_time,
        )


@pytest.fixture(scope="session")
def cone(cone_fmu_path):
    unzipdir = fmpy.extract(str(cone_fmu_path))
    try:
        yield ConeRunner(cone_fmu_path, unzipdir)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
