"""The scenario library in scenarios/ (format: scenarios/README.md): loading a scenario, the one
fmpy command line that runs it, and reading its input and result files.

The command line is the interface: scripts/demo.py runs it, tests/python/test_scenarios.py runs
it and checks the physics, and README.md shows it. Everything here builds or reads exactly what
that command uses, so the three cannot drift apart.
"""

import csv
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
from fmpy.util import read_csv

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
KEYS = ("fmu", "title", "description", "start_values", "stop_time", "output_interval", "outputs")


def names():
    """Every scenario: the directories of scenarios/ that hold a scenario.json."""
    return sorted(path.parent.name for path in SCENARIOS.glob("*/scenario.json"))


def load(name):
    with open(SCENARIOS / name / "scenario.json", encoding="utf-8") as f:
        scenario = json.load(f)
    if set(scenario) != set(KEYS):
        raise ValueError(f"scenarios/{name}/scenario.json must have exactly the keys {', '.join(KEYS)}")
    return scenario


def number(value):
    """A JSON number as it goes on fmpy's command line.

    fmpy converts an Integer or Enumeration start value with int(), which rejects "2.0", so
    integers keep their integer form; reals get the shortest text that reads back exactly.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{value!r} is not a number")
    return str(value) if isinstance(value, int) else repr(value)


def fmu_path(scenario):
    return f"fmu/{scenario['fmu']}.fmu"


def input_path(name):
    return f"scenarios/{name}/input.csv"


def output_path(name):
    return f"out/scenarios/{name}.csv"


def command(name):
    """The fmpy command line of the scenario, to run from the repository root."""
    scenario = load(name)
    args = ["fmpy", "simulate", fmu_path(scenario), "--input-file", input_path(name)]
    if scenario["start_values"]:
        args.append("--start-values")
        for key, value in scenario["start_values"].items():
            args += [key, number(value)]
    args += ["--stop-time", number(scenario["stop_time"]),
             "--output-interval", number(scenario["output_interval"]),
             "--output-file", output_path(name)]
    return shlex.join(args)


def run(name, cwd=ROOT):
    """Runs the scenario's command in cwd (a directory with fmu/ and scenarios/ as in the
    repository) with this interpreter's bin directory (the venv's) first on PATH, so that
    `fmpy` is the venv's. Returns (path of the result CSV, what fmpy printed)."""
    cwd = Path(cwd)
    (cwd / output_path(name)).parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    cmd = command(name)
    proc = subprocess.run(shlex.split(cmd), cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"`{cmd}` failed with exit code {proc.returncode}:\n{proc.stdout}{proc.stderr}")
    return cwd / output_path(name), proc.stdout + proc.stderr


def read_input(name):
    """The input table as fmpy's command line reads it (structured array, a `time` field first)."""
    return read_csv(ROOT / input_path(name))


def read_result(path):
    """A result CSV written by fmpy: {column name: array}.

    fmpy writes Booleans as True / False, which fmpy.util.read_csv cannot read back.
    """
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    result = {}
    for j, column in enumerate(header):
        cells = [row[j] for row in rows]
        if cells and cells[0] in ("True", "False"):
            result[column] = np.array([cell == "True" for cell in cells])
        else:
            result[column] = np.array(cells, dtype=float)
    return result


if __name__ == "__main__":
    # The commands, one a line, for README.md: `.venv/bin/python scripts/scenarios.py`
    for scenario_name in names():
        print(command(scenario_name))
