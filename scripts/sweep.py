"""Parameter sweeps of FMU simulations on a Dask cluster.

Runs one FMI 2.0 co-simulation of an FMU (default fmu/Cone.fmu) for every combination of a
grid, or for every sample of a Monte Carlo design, on a Dask distributed cluster (or in a plain
loop), and writes one table with a row per simulation plus summary plots.

    scripts/sweep --grid N=50:400:8 mu_kinetic=0.1:0.3:7 --set mu_static=0.35
    scripts/sweep --samples 500 --seed 1 --random N=50:400 mu_kinetic=normal:0.25:0.03 \\
        --set 'mu_static=1.2*mu_kinetic'
    scripts/sweep --grid N=50:400:16 mu_kinetic=0.1:0.3:16 --set mu_static=0.35 --compare-serial
    scripts/sweep --fmu fmu/Dog.fmu --grid 'w_H_start=990*rpm:1010*rpm:11' --plot t_lock_sample

scripts/sweep prepares the venv and runs this file with .venv/bin/python; the options are the
same either way.

What is varied
--------------
Any parameter or input of the FMU (the start value of an input is held for the whole run, e.g.
the Cone's normal force N). Values are in the FMU's units (SI: rad/s, not rpm); every number
may be an arithmetic expression with the constants pi, rpm (= pi/30, rad/s per rpm) and deg
(= pi/180, rad per degree), e.g. 1500*rpm or 12*deg.

  --grid NAME=START:STOP:COUNT   COUNT values from START to STOP, both included (linspace)
  --grid NAME=V1,V2,...          the listed values
      Several --grid parameters give their full factorial; the first varies slowest.
  --samples N [--seed S] --random NAME=DIST ...
      a Monte Carlo design of N samples, each parameter drawn independently from DIST:
      LOW:HIGH or uniform:LOW:HIGH, loguniform:LOW:HIGH, normal:MEAN:SD, choice:V1,V2,...
  --set NAME=EXPR                a value for every run; EXPR may use the swept parameters, the
      earlier --set names and the FMU's default start values, e.g. 'mu_static=1.2*mu_kinetic'
      keeps the Cone's static coefficient above the kinetic one at every point of a sweep.
Integer and enumeration variables take integral values (enumeration items count from 1),
Booleans 0 or 1. An unknown name stops before anything runs, with a list of the FMU's
parameters and inputs. A combination the FMU rejects (e.g. mu_static <= mu_kinetic) does not
stop the sweep: its row has status "error" and the FMU's message.

Simulation: from t = 0 to --stop-time with communication steps --step-size and the integrator
tolerance --tolerance (defaults: the FMU's DefaultExperiment; for the Cone 0.4 s, 1 ms, 1e-6);
the last step is shortened to land on the stop time.

The table
---------
One row per simulation, in design order: `run` (0, 1, ...), the parameters (swept and set),
`status` ("ok" or "error"), `error` (the FMU's message, else empty), and the metrics:
  t_lock_sample   first communication point at which the output `locked` is true [s]
  t_lock_interp   the zero crossing of the slip `w`, extrapolated linearly from the last two
                  slipping samples before t_lock_sample [s]; exact while the slip is linear
                  (constant friction torque, no drag), within O(step^2) otherwise; 0 when
                  locked from the start, NaN for a lock inside the first step
  NAME_end        every output (or those of --outputs) at the stop time, e.g. E_loss_end,
                  w_B_end, w_F_end
The lock times are NaN when the clutch does not lock before the stop time (they need the
outputs `locked` and `w`, which Cone.fmu and Dog.fmu both have). Written as Parquet or CSV by
the extension of --out (default out/sweep/<model>/results.parquet, a folder per FMU). Next to
it, one PNG per plotted metric (--plot, default t_lock_interp and E_loss_end), e.g.
out/sweep/Cone/results_E_loss_end.png, over the first two swept parameters: heat maps for a
two-parameter grid, a line for a one-parameter grid, a scatter plot otherwise; the plots of an
earlier sweep to the same table are removed first, so a folder never mixes two sweeps.
Parameters and outputs with a display unit (rpm, deg, mm, degC) are plotted in it.

Where it runs
-------------
By default on a LocalCluster started for the sweep: one worker process per core (--workers),
one thread each. `--serial` runs the same simulations in a plain loop in this process, without
Dask; `--compare-serial` runs the sweep on Dask and then serially, prints both throughputs in
simulations per second and their ratio, checks that the two tables are identical and exits
with status 1 if they are not. The Dask time runs from shipping the FMU to the last result
(the cluster's start-up is printed on its own), the serial time includes extracting the FMU.
`--chunk-size` sets how many simulations one Dask task runs (default: about four tasks per
worker, at most 100 simulations each; one Cone simulation, about 1 ms, is cheaper than the
overhead of one Dask task).

The FMU travels to the workers inside a Dask worker plugin: the scheduler sends its bytes once
to every worker (also to workers that join later), each worker extracts it once into its local
directory, reads the model description and loads the shared library once (once per thread
for a worker with several threads), then runs every simulation of the sweep with a fresh FMU
instance from that library. The plugin is removed again at the end of the sweep (extracted
files deleted, library unloaded).

On an existing cluster: start a scheduler on one machine and workers on the others, each with
this project's venv (same Python, dask, distributed, fmpy and numpy versions as the client):

    .venv/bin/dask scheduler                          # prints tcp://<host>:8786
    .venv/bin/dask worker tcp://<host>:8786 --nworkers 4 --nthreads 1    # on each machine

(one single-threaded worker process per core: a simulation spends most of its time in Python,
holding the GIL, so threads of one process contend for it: on the 2-core development machine
one worker with 2 threads took 1.0 s for 400 runs, two single-threaded workers 0.36 s)
    scripts/sweep --scheduler tcp://<host>:8786 --grid N=50:400:8 mu_kinetic=0.1:0.3:7 \\
        --set mu_static=0.35

The FMU file and this script need not be on the worker machines. --timeout (default 10 s)
bounds the wait for the scheduler and for its first worker. The shared library inside the FMU
must match the workers' platform (the FMUs hold linux64 and win64).
"""

import argparse
import ast
import contextlib
import csv
import ctypes
import difflib
import hashlib
import io
import itertools
import math
import operator
import re
import shutil
import sys
import tempfile
import textwrap
import threading
import time
import types
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path

import cloudpickle
import fmpy
import fmpy.logging
import numpy as np
import pandas as pd
from distributed import Client, LocalCluster, WorkerPlugin, as_completed, get_worker
from fmpy import fmi2
from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "fmu" / "Cone.fmu"
DEFAULT_OUT = ROOT / "out" / "sweep"  # <model>/results.parquet below it
DEFAULT_PLOTS = ("t_lock_interp", "E_loss_end")

# Names an expression may use besides the parameters.
CONSTANTS = {"pi": math.pi, "rpm": math.pi / 30.0, "deg": math.pi / 180.0}
# The lock times need a Boolean output `locked` and the slip `w` (Cone.fmu and Dog.fmu).
LOCK_OUTPUTS = ("locked", "w")
LOCK_COLUMNS = ("t_lock_sample", "t_lock_interp")


class SweepError(Exception):
    """A mistake in the command line or the environment: reported as one message, exit 2."""


# ---------------------------------------------------------------------------------------------
# The design: which start values each simulation gets


_OPERATORS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
    ast.USub: operator.neg,
    ast.UAdd: operator.pos,
}


def evaluate(text, names, context):
    """Value of the arithmetic expression `text` (numbers, + - * / **, parentheses and the
    names in `names`, whose values may be numpy arrays: then the result is one too). Errors
    start with `context`, the option the expression came from.

    Parsed with ast instead of eval() so that a command line can never run code."""

    def value(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                guess = difflib.get_close_matches(node.id, names, n=3)
                hint = f"; did you mean {' or '.join(guess)}?" if guess else ""
                raise SweepError(f"{context}: unknown name {node.id!r}{hint}")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](value(node.left), value(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](value(node.operand))
        raise SweepError(f"{context}: {text!r} has more than numbers, names, + - * / ** and parentheses")

    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        raise SweepError(f"{context}: {text!r} is not an arithmetic expression") from None
    return value(tree.body)


def split_assignment(spec, option, form):
    """'NAME=VALUE' -> (NAME, VALUE), or a SweepError that shows the expected `form`."""
    name, sep, value = spec.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise SweepError(f"{option} {spec!r}: expected {form}")
    return name.strip(), value.strip()


def grid_values(spec):
    """(name, values) of a --grid item: NAME=START:STOP:COUNT (linspace) or NAME=V1,V2,..."""
    form = "NAME=START:STOP:COUNT or NAME=V1,V2,..."
    name, text = split_assignment(spec, "--grid", form)
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise SweepError(f"--grid {spec!r}: expected {form}")
        start, stop, count = (evaluate(p, CONSTANTS, f"--grid {spec!r}") for p in parts)
        if count != int(count) or count < 1:
            raise SweepError(f"--grid {spec!r}: COUNT must be a positive integer, not {parts[2]!r}")
        return name, np.linspace(start, stop, int(count))
    return name, np.array([evaluate(v, CONSTANTS, f"--grid {spec!r}") for v in text.split(",")], dtype=float)


def random_values(spec, samples, rng):
    """(name, `samples` draws) of a --random item NAME=DIST (see the module docstring)."""
    form = ("NAME=LOW:HIGH, NAME=uniform:LOW:HIGH, NAME=loguniform:LOW:HIGH, NAME=normal:MEAN:SD "
            "or NAME=choice:V1,V2,...")
    name, text = split_assignment(spec, "--random", form)
    kind, _, rest = text.partition(":")
    if kind == "choice":
        values = [evaluate(v, CONSTANTS, f"--random {spec!r}") for v in rest.split(",")]
        return name, rng.choice(np.array(values, dtype=float), size=samples)
    if kind not in ("uniform", "loguniform", "normal"):
        kind, rest = "uniform", text
    parts = rest.split(":")
    if len(parts) != 2:
        raise SweepError(f"--random {spec!r}: expected {form}")
    a, b = (evaluate(p, CONSTANTS, f"--random {spec!r}") for p in parts)
    if kind == "uniform":
        return name, rng.uniform(a, b, size=samples)
    if kind == "normal":
        return name, rng.normal(a, b, size=samples)
    if not 0 < a < b:
        raise SweepError(f"--random {spec!r}: loguniform needs 0 < LOW < HIGH")
    return name, np.exp(rng.uniform(math.log(a), math.log(b), size=samples))


def settable_variables(model_description):
    """{name: variable} of what a sweep may set: parameters and inputs that are not String."""
    return {
        v.name: v
        for v in model_description.modelVariables
        if v.causality in ("parameter", "input") and v.type != "String"
    }


def compact_names(names):
    """Names with array elements folded, 'w_vector[1]' ... 'w_vector[10]' -> 'w_vector[1..10]'."""
    folded, arrays = [], {}
    for name in names:
        match = re.fullmatch(r"(.+)\[([\d,]+)\]", name)
        if not match:
            folded.append(name)
            continue
        base, index = match.group(1), [int(i) for i in match.group(2).split(",")]
        if base not in arrays:
            arrays[base] = index
            folded.append(base)
        arrays[base] = [max(a, b) for a, b in zip(arrays[base], index)]
    return [f"{n}[{','.join(f'1..{m}' for m in arrays[n])}]" if n in arrays else n for n in folded]


def unknown_name_error(name, variables, fmu_name):
    guess = difflib.get_close_matches(name, variables, n=3)
    hint = f" (did you mean {' or '.join(guess)}?)" if guess else ""
    inputs = [n for n, v in variables.items() if v.causality == "input"]
    parameters = [n for n, v in variables.items() if v.causality == "parameter"]
    listing = [("inputs (held at the value set): ", inputs), ("parameters: ", compact_names(parameters))]
    lines = [textwrap.fill(", ".join(names), width=100, initial_indent="  " + title, subsequent_indent="    ")
             for title, names in listing]
    return SweepError(f"{fmu_name} has no parameter or input {name!r}{hint}.\n" + "\n".join(lines))


def start_value(variable):
    """A variable's default start value as a number (None if it has none)."""
    if variable.start is None:
        return None
    if variable.type == "Boolean":
        return float(variable.start in (True, "true", "1", 1))
    return float(variable.start)


def typed_column(name, values, variable):
    """`values` as the column the FMU's type of `name` asks for, or a SweepError."""
    values = np.asarray(values, dtype=float)
    if variable.type == "Real":
        return values
    if variable.type == "Boolean":
        if not np.all((values == 0) | (values == 1)):
            raise SweepError(f"{name} is a Boolean variable: give 0 or 1")
        return values.astype(bool)
    if not np.all(values == np.round(values)):
        raise SweepError(f"{name} is an {variable.type} variable and takes integral values only (e.g. {name}=1,2)")
    return values.astype(np.int64)


def build_design(model_description, fmu_name, grid=(), random=(), samples=None, seed=None, sets=()):
    """(design, swept): the table of start values, one row per simulation (`run`, then the swept
    and the set parameters in the order given), and the names of the swept parameters.
    `grid` and `random` are lists of --grid / --random items, `sets` of --set items (see the
    module docstring)."""
    if grid and random:
        raise SweepError("give either --grid or --samples with --random, not both")
    if random and not samples:
        raise SweepError("--random needs --samples N")
    if samples is not None and not random:
        raise SweepError("--samples needs at least one --random NAME=DIST")
    if not grid and not random:
        raise SweepError("nothing to sweep: give --grid NAME=START:STOP:COUNT ... "
                         "or --samples N --random NAME=DIST ...")

    if grid:
        axes = [grid_values(spec) for spec in grid]
        combos = list(itertools.product(*(values for _, values in axes)))
        pairs = [(name, np.array([c[i] for c in combos])) for i, (name, _) in enumerate(axes)]
    else:
        # One generator drawn parameter by parameter: the same seed gives the same design.
        rng = np.random.default_rng(seed)
        pairs = [random_values(spec, samples, rng) for spec in random]
    fixed = [split_assignment(spec, "--set", "NAME=EXPR") for spec in sets]

    variables = settable_variables(model_description)
    names = [name for name, _ in pairs] + [name for name, _ in fixed]
    for name in names:
        if name not in variables:
            raise unknown_name_error(name, variables, fmu_name)
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise SweepError(f"set more than once: {', '.join(repeated)}")
    swept = dict(pairs)

    # Expressions see the FMU's defaults (only names that are identifiers can be written),
    # overridden by the swept columns and then by each --set as it is evaluated.
    scope = {n: start_value(v) for n, v in variables.items() if n.isidentifier() and start_value(v) is not None}
    scope.update(CONSTANTS)
    scope.update(swept)
    rows = len(next(iter(swept.values())))
    columns = {"run": np.arange(rows)}
    for name, values in swept.items():
        columns[name] = typed_column(name, values, variables[name])
    for name, text in fixed:
        scope[name] = np.broadcast_to(evaluate(text, scope, f"--set {name}={text}"), (rows,))
        columns[name] = typed_column(name, scope[name], variables[name])
    return pd.DataFrame(columns), list(swept)


# ---------------------------------------------------------------------------------------------
# Simulation of one design row


@dataclass(frozen=True)
class RunConfig:
    """What every simulation of a sweep shares (it travels with each Dask task)."""

    stop_time: float
    step_size: float
    tolerance: float | None
    outputs: tuple  # outputs whose values at the stop time go into the table


def metric_columns(model_description, config):
    """The result columns after the parameters, in table order."""
    names = {v.name for v in model_description.modelVariables}
    lock = LOCK_COLUMNS if names.issuperset(LOCK_OUTPUTS) else ()
    return ("status", "error") + lock + tuple(f"{o}_end" for o in config.outputs)


def process_logger():
    """The one FMU logger of this process, shared by every Simulator in it: a module holding
    the callback and the message lists of the live Simulators, by token.

    fmpy's native logger proxy keeps one Python logger per process, the last one registered:
    a logger of each Simulator would receive the messages of all of them (several worker
    threads, several sweeps on one worker), and would crash the process when called after its
    Simulator is gone. So the callback is made once per process and kept in sys.modules, which
    outlives the copies of this code that Dask unpickles for its tasks (setdefault is atomic,
    two threads end up with the same one). It tells the runs apart by componentEnvironment,
    which is a token (a plain number, never an address): a message whose token is no longer
    in the table, after its Simulator closed, is dropped.
    """
    # Versioned: a long-lived worker may still hold an earlier sweep.py's module of another shape.
    holder = types.ModuleType("_sweep_fmu_logger_v2")
    holder.lists = {}  # token: the message list of a live Simulator
    holder.tokens = itertools.count(1)  # next() is atomic in CPython

    def log(environment, _instance, status, _category, message):
        messages = holder.lists.get(environment or 0)
        if messages is not None:
            messages.append((status, message.decode(errors="replace")))

    holder.callback = fmi2.fmi2CallbackLoggerTYPE(log)
    return sys.modules.setdefault(holder.__name__, holder)


class Simulator:
    """An extracted FMU whose model description is read and whose shared library is loaded
    once, then runs any number of simulations one after the other, each on a fresh instance."""

    def __init__(self, unzipdir):
        md = fmpy.read_model_description(str(unzipdir))
        self.model_description = md
        self.variables = {v.name: v for v in md.modelVariables}
        self.fmu = fmi2.FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(unzipdir),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="sweep",
        )
        # The FMU's log messages of the current run: an error row reports the FMU's own words.
        # The FMU hands componentEnvironment back with each message: the token under which the
        # process logger holds this list until close(); cleared between runs, never replaced.
        self.messages = []
        self.logger = process_logger()
        self.token = next(self.logger.tokens)
        self.logger.lists[self.token] = self.messages
        # The ctypes objects are reached through their modules (fmi2.X, not `from ... import`):
        # cloudpickle ships this script's globals by value to the workers, and ctypes objects
        # cannot be pickled, while modules are pickled by reference.
        self.callbacks = fmi2.fmi2CallbackFunctions(
            logger=self.logger.callback,
            allocateMemory=fmi2.fmi2CallbackAllocateMemoryTYPE(fmpy.calloc),
            freeMemory=fmi2.fmi2CallbackFreeMemoryTYPE(fmpy.free),
            componentEnvironment=self.token,
        )
        # fmpy's native proxy formats the printf arguments of a message, which ctypes cannot
        # pass on to a Python callback.
        fmpy.logging.addLoggerProxy(ctypes.byref(self.callbacks))
        has_lock = self.variables.keys() >= set(LOCK_OUTPUTS)
        self.lock_vrs = tuple(self.variables[n].valueReference for n in LOCK_OUTPUTS) if has_lock else None

    def close(self):
        self.logger.lists.pop(self.token, None)
        self.fmu.freeLibrary()

    def run(self, values, config):
        """Simulates with the start values `values` ({name: value}) and returns its metrics:
        {column: value} for the columns of metric_columns (missing ones count as NaN)."""
        self.messages.clear()  # the same list: the process logger holds it
        fmu = self.fmu
        t = None  # None until initialized: then the time of the last communication point
        try:
            fmu.instantiate(callbacks=self.callbacks)
            fmu.setupExperiment(tolerance=config.tolerance, startTime=0.0, stopTime=config.stop_time)
            self._set(values)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            t = 0.0
            row = {"status": "ok", "error": None}

            # While the lock is not found: the last two samples (t, w), for the extrapolation.
            if self.lock_vrs:
                before, last = (math.nan, math.nan), (0.0, fmu.getReal([self.lock_vrs[1]])[0])
                # Locked from the start (initial_state Locked, a Dog engaged at once): lock time 0.
                locked = fmu.getBoolean([self.lock_vrs[0]])[0]
                row["t_lock_sample"] = row["t_lock_interp"] = 0.0 if locked else math.nan
            searching = self.lock_vrs is not None and math.isnan(row["t_lock_sample"])

            # Communication points k * h (not accumulated sums), the last one the stop time.
            steps = max(1, math.ceil(config.stop_time / config.step_size - 1e-9))
            for k in range(1, steps + 1):
                t_next = config.stop_time if k == steps else k * config.step_size
                fmu.doStep(t, t_next - t)
                t = t_next
                if searching:
                    if fmu.getBoolean([self.lock_vrs[0]])[0]:
                        row["t_lock_sample"] = t
                        row["t_lock_interp"] = zero_crossing(before, last)
                        searching = False
                    else:
                        before, last = last, (t, fmu.getReal([self.lock_vrs[1]])[0])
            row.update(self._outputs(config.outputs))
            fmu.terminate()
            return row
        except Exception as exc:  # noqa: BLE001 (every failure of one run becomes its error row)
            # fmpy raises FMICallException for an error status and a bare Exception when
            # fmi2Instantiate returns NULL; the FMU's own message says more than either.
            errors = [m for status, m in self.messages if status >= fmi2.fmi2Error]
            text = "; ".join(errors) if errors else f"{type(exc).__name__}: {exc}"
            where = "" if t is None else f" (at t = {t:.6g} s)"
            return {"status": "error", "error": text + where}
        finally:
            if fmu.component:
                fmu.fmi2FreeInstance(fmu.component)
                fmu.component = None

    def _set(self, values):
        """Sets the start values, one fmi2Set* call per type."""
        by_type = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for name, value in values.items():
            variable = self.variables[name]
            kind = "Integer" if variable.type == "Enumeration" else variable.type
            by_type[kind][0].append(variable.valueReference)
            by_type[kind][1].append(value)
        setters = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger, "Boolean": self.fmu.setBoolean}
        for kind, (vrs, vals) in by_type.items():
            if vrs:
                setters[kind](vrs, vals)

    def _outputs(self, names):
        """{NAME_end: value} of the outputs `names` now."""
        row = {}
        for name in names:
            variable = self.variables[name]
            if variable.type == "Real":
                row[f"{name}_end"] = self.fmu.getReal([variable.valueReference])[0]
            elif variable.type == "Boolean":
                row[f"{name}_end"] = bool(self.fmu.getBoolean([variable.valueReference])[0])
            else:
                row[f"{name}_end"] = self.fmu.getInteger([variable.valueReference])[0]
        return row


def zero_crossing(before, last):
    """Time where the line through the samples (t, w) `before` and `last` crosses w = 0 (NaN
    without two distinct slipping samples, i.e. a lock in the first step)."""
    (t_a, w_a), (t_b, w_b) = before, last
    if math.isnan(t_a) or w_a == w_b:
        return math.nan
    return t_b - w_b * (t_b - t_a) / (w_b - w_a)


def simulate_rows(simulator, rows, config):
    """[(run, metrics)] of the design rows `rows` (dicts with `run` and the start values)."""
    return [(row["run"], simulator.run({k: v for k, v in row.items() if k != "run"}, config)) for row in rows]


def assemble(design, results, model_description, config):
    """The result table: the design with the metrics of `results` ([(run, metrics)]) joined
    by run, one dtype per column however the rows arrived (so that tables compare equal)."""
    by_run = dict(results)
    metrics = pd.DataFrame([by_run[run] for run in design["run"]], index=design.index)
    metrics = metrics.reindex(columns=metric_columns(model_description, config))
    types = {v.name: v.type for v in model_description.modelVariables}
    dtypes = {"status": "str", "error": "str", "t_lock_sample": "float64", "t_lock_interp": "float64"}
    # Integer and Boolean outputs are NA in error rows: pandas' nullable types keep them exact.
    dtypes.update({f"{o}_end": {"Real": "float64", "Boolean": "boolean"}.get(types[o], "Int64")
                   for o in config.outputs})
    return pd.concat([design, metrics.astype({c: dtypes[c] for c in metrics.columns})], axis=1)


def failed_results(rows, message):
    """[(run, error metrics)] for design rows that could not be simulated."""
    return [(row["run"], {"status": "error", "error": message}) for row in rows]


# ---------------------------------------------------------------------------------------------
# Running the design: serial loop and Dask


def run_serial(fmu_path, design, config, progress=True):
    """The design simulated in a plain loop in this process; returns the result table."""
    with tempfile.TemporaryDirectory(prefix="sweep-") as unzipdir:
        with zipfile.ZipFile(fmu_path) as archive:
            archive.extractall(unzipdir)
        simulator = Simulator(unzipdir)
        try:
            results = []
            with tqdm(total=len(design), unit="sim", desc="serial", disable=not progress) as bar:
                for row in design.to_dict("records"):
                    results += simulate_rows(simulator, [row], config)
                    bar.update()
        finally:
            simulator.close()
        return assemble(design, results, simulator.model_description, config)


class FmuPlugin(WorkerPlugin):
    """Carries the FMU's bytes to each worker (once per worker, also to ones that join later);
    on the worker it extracts them once into the worker's local directory, and each worker
    thread keeps one Simulator loaded for every task of the sweep."""

    def __init__(self, fmu_bytes, name):
        self.fmu_bytes = fmu_bytes
        self.name = name

    def setup(self, worker):
        self.directory = Path(worker.local_directory) / self.name
        with zipfile.ZipFile(io.BytesIO(self.fmu_bytes)) as archive:
            archive.extractall(self.directory)
        # One Simulator per thread: a worker started with several threads runs tasks at the
        # same time, and a Simulator holds the instance of the run in progress.
        self.local = threading.local()
        self.simulators = []
        self.simulator()  # load it now: a broken FMU fails the registration, not every task

    def simulator(self):
        """The calling thread's Simulator."""
        if not hasattr(self.local, "simulator"):
            self.local.simulator = Simulator(self.directory)
            self.simulators.append(self.local.simulator)
        return self.local.simulator

    def teardown(self, worker):
        for simulator in self.simulators:
            simulator.close()
        shutil.rmtree(self.directory, ignore_errors=True)


def simulate_chunk(plugin_name, rows, config):
    """Dask task: the design rows `rows` on this worker's already extracted FMU."""
    return simulate_rows(get_worker().plugins[plugin_name].simulator(), rows, config)


def default_chunk_size(simulations, workers):
    """About four tasks per worker (so that a slow worker does not hold up the end), at most
    100 simulations per task (so that the progress bar moves)."""
    return max(1, min(100, math.ceil(simulations / (4 * workers))))


def run_dask(client, fmu_path, design, config, chunk_size=None, progress=True):
    """The design simulated on the workers of `client`; returns the result table (the same
    as run_serial's)."""
    if __name__ != "__main__":
        # Imported as a module (tests, notebooks): ship this module's code with the tasks, as
        # cloudpickle does for a script, so that workers on other machines need no copy of it.
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    fmu_bytes = Path(fmu_path).read_bytes()
    # Unique per sweep, so that two sweeps on one cluster do not remove each other's FMU.
    name = f"sweep-{hashlib.sha256(fmu_bytes).hexdigest()[:12]}-{uuid.uuid4().hex[:8]}"
    try:
        client.register_plugin(FmuPlugin(fmu_bytes, name))
    except Exception as exc:  # noqa: BLE001 (whatever FmuPlugin.setup raised on a worker)
        # The scheduler keeps a plugin that failed on its workers and would set it up on every
        # worker that joins; a plugin it never stored is not there to remove.
        with contextlib.suppress(ValueError):
            client.unregister_worker_plugin(name)
        raise SweepError(f"the workers cannot load {Path(fmu_path).name} (do they have this project's venv?): "
                         f"{type(exc).__name__}: {exc}") from None
    try:
        rows = design.to_dict("records")
        size = chunk_size or default_chunk_size(len(rows), sum(client.nthreads().values()))
        # Rows dealt out in turn rather than cut in blocks: the cost of a run follows the
        # design order (e.g. a small normal force locks late), so a block of neighbours can
        # take much longer than another and leave workers idle at the end. The table is put
        # back in design order by assemble().
        count = math.ceil(len(rows) / size)
        chunks = [rows[i::count] for i in range(count)]
        futures = {client.submit(simulate_chunk, name, chunk, config, pure=False): chunk for chunk in chunks}
        results = []
        with tqdm(total=len(rows), unit="sim", desc="dask", disable=not progress) as bar:
            for future in as_completed(futures):
                chunk = futures[future]
                try:
                    results += future.result()
                except Exception as exc:  # noqa: BLE001 (a lost worker fails its rows, not the sweep)
                    results += failed_results(chunk, f"task failed on the cluster: {type(exc).__name__}: {exc}")
                bar.update(len(chunk))
    finally:
        client.unregister_worker_plugin(name)
    return assemble(design, results, fmpy.read_model_description(str(fmu_path)), config)


def connect(scheduler, workers, timeout):
    """A Client of the scheduler at `scheduler` (with at least one worker), or of a new
    LocalCluster of `workers` single-threaded worker processes (default: one per core)."""
    if scheduler is None:
        # The scheduler's HTTP server (health, metrics; the dashboard would need bokeh) starts
        # even without a dashboard address: on a free port, not on 8787, where another sweep or
        # cluster may already listen.
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        return Client(cluster)
    try:
        client = Client(scheduler, timeout=timeout)
    except ValueError as exc:  # a malformed address
        raise SweepError(f"--scheduler {scheduler}: {exc}") from None
    except OSError as exc:  # includes distributed's connect timeout
        raise SweepError(f"cannot reach the Dask scheduler at {scheduler} within {timeout:g} s: {exc}") from None
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        client.close()
        raise SweepError(f"the Dask scheduler at {scheduler} has no worker (waited {timeout:g} s)") from None
    return client


# ---------------------------------------------------------------------------------------------
# Output: table and plots


def check_table_path(path):
    """Only the extensions write_table knows (checked before a sweep, not after it)."""
    if Path(path).suffix not in (".parquet", ".csv"):
        raise SweepError(f"{path}: the table is written as .parquet or .csv (by the extension)")


def write_table(table, path):
    """Writes the table as Parquet or CSV, by the extension of `path`."""
    check_table_path(path)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        table.to_parquet(path, index=False)
    else:
        table.to_csv(path, index=False)


def display(model_description, variable):
    """(factor, offset, unit) that turn the variable's SI values into the display unit it
    declares (rpm for speeds, deg for angles, mm, degC), as the table is in SI; (1, 0, unit)
    without one."""
    unit = getattr(variable, "unit", None) or (variable.declaredType.unit if variable.declaredType else None)
    shown = getattr(variable, "displayUnit", None)
    for definition in model_description.unitDefinitions:
        if definition.name == unit:
            for d in definition.displayUnits:
                if d.name == shown:
                    return d.factor, d.offset, shown
    return 1.0, 0.0, unit


def unit_label(unit):
    """'[unit]' for an axis label ('[-]' for a dimensionless or unitless variable)."""
    return f"[{unit}]" if unit and unit != "1" else "[-]"


def metric_text(column, model_description, config):
    """(axis label with unit, one-line description, factor, offset) of a metric column: its
    values times factor plus offset are in the label's unit."""
    if column == "t_lock_interp":
        return "lock time [s]", "slip zero crossing, extrapolated from the last two slipping samples", 1.0, 0.0
    if column == "t_lock_sample":
        return "lock time [s]", "first communication point with locked = true", 1.0, 0.0
    variable = next(v for v in model_description.modelVariables if v.name == column.removesuffix("_end"))
    factor, offset, unit = display(model_description, variable)
    label = f"{variable.name} at t = {config.stop_time:g} s {unit_label(unit)}"
    return label, variable.description or "", factor, offset


def remove_plots(out_path, columns):
    """Removes the plots next to the table `out_path` of an earlier sweep (of whatever FMU or
    outputs: by the old table's columns) and of this one's `columns`, so that the folder never
    shows one sweep's plots beside another's table."""
    out_path = Path(out_path)
    old = []
    if out_path.is_file():
        with contextlib.suppress(Exception):  # an unreadable old table has no plots to find
            if out_path.suffix == ".parquet":
                import pyarrow.parquet

                old = pyarrow.parquet.read_schema(out_path).names
            else:
                with open(out_path, newline="", encoding="utf-8") as f:
                    old = next(csv.reader(f))
    for column in set(old) | set(columns):
        out_path.with_name(f"{out_path.stem}_{column}.png").unlink(missing_ok=True)


def plot_summary(table, swept, model_description, config, out_path, metrics):
    """One PNG per metric next to `out_path` (results.parquet -> results_<metric>.png) over
    the first two swept parameters: a heat map for a two-parameter grid, a scatter plot
    coloured by the metric otherwise, a line over a single parameter. Returns the paths."""
    # Imported here, not at the top: every Dask worker process re-imports this script, and
    # none of them plots.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    variables = {v.name: v for v in model_description.modelVariables}
    x_name, y_name = (list(swept) + [None])[:2]

    def shown(name):
        """The swept parameter's values and axis label in its display unit."""
        factor, offset, unit = display(model_description, variables[name])
        return table[name].to_numpy(dtype=float) * factor + offset, f"{name} {unit_label(unit)}"

    x, x_label = shown(x_name)
    y, y_label = (None, None) if y_name is None else shown(y_name)
    error = (table["status"] == "error").to_numpy()
    # A heat map needs every (x, y) exactly once: a two-parameter grid.
    heat_map = y is not None and len(table) == len(set(x)) * len(set(y)) == len(set(zip(x, y)))
    never_locked = table["t_lock_sample"].isna().to_numpy() if "t_lock_sample" in table else None
    paths = []
    for metric in metrics:
        label, description, factor, offset = metric_text(metric, model_description, config)
        z = table[metric].to_numpy(dtype=float, na_value=np.nan) * factor + offset
        missing = np.isnan(z) & ~error
        is_time = metric in LOCK_COLUMNS
        if metric in LOCK_COLUMNS and np.all(never_locked[missing]):
            missing_text = f"no lock before t = {config.stop_time:g} s"
        else:
            missing_text = "no value"
        fig, ax = plt.subplots(figsize=(7.5, 5.6), constrained_layout=True)
        if y is None:
            order = np.argsort(x)
            ax.plot(x[order], z[order], marker="o", color="C0", clip_on=False)  # a lock at 0 shows
            ax.set_ylabel(label)
            y_range = ax.get_ylim()
            if is_time:
                # A time is never negative: the axis starts at 0 (a lock at once is on it),
                # and a run that does not lock, later than any lock, is marked at the top.
                top = y_range[1] if np.any(z > 0) else config.stop_time
                y_range = (0.0, top)
                y_marks = np.full(len(x), top)
            else:
                # Runs without a value are marked along the bottom edge.
                y_marks = np.full(len(x), y_range[0])
        elif heat_map:
            xs, ys = np.unique(x), np.unique(y)
            image = np.full((len(ys), len(xs)), np.nan)
            image[np.searchsorted(ys, y), np.searchsorted(xs, x)] = z
            ax.set_facecolor("0.85")  # the colour of the NaN cells, which are left empty
            mesh = ax.pcolormesh(xs, ys, image, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=label)
            annotate_cells(ax, mesh, xs, ys, image)
            y_marks = y
        else:
            ok = ~np.isnan(z)
            points = ax.scatter(x[ok], y[ok], c=z[ok], s=22, cmap="viridis")
            fig.colorbar(points, ax=ax, label=label)
            y_marks = y
        handles = []
        if missing.any() and heat_map:
            handles.append(Patch(facecolor="0.85", edgecolor="0.6", label=missing_text))
        elif missing.any():
            ax.scatter(x[missing], y_marks[missing], s=22, facecolors="none", edgecolors="0.45", clip_on=False)
            handles.append(Line2D([], [], marker="o", markerfacecolor="none", markeredgecolor="0.45",
                                  linestyle="", label=missing_text))
        if error.any():
            ax.scatter(x[error], y_marks[error], marker="x", color="k", s=30, clip_on=False)
            handles.append(Line2D([], [], marker="x", color="k", linestyle="",
                                  label="rejected by the FMU (see the error column)"))
        if y is None:
            ax.set_ylim(y_range)  # the marks must not widen the range
        if handles:
            ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
        ax.set_xlabel(x_label)
        if y is not None:
            ax.set_ylabel(y_label)
        fig.suptitle(f"{model_description.modelName}: {label.rsplit(' [', 1)[0]}, {len(table)} simulations")
        ax.set_title(description, fontsize=9, color="0.3")
        path = Path(out_path).with_name(f"{Path(out_path).stem}_{metric}.png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths


def annotate_cells(ax, mesh, xs, ys, image):
    """Writes each cell's value into a heat map that is small enough to read them."""
    if len(xs) > 12 or len(ys) > 12:
        return
    for (i, j), value in np.ndenumerate(image):
        if np.isnan(value):
            continue
        # Dark text on the light end of the colour map, white on the dark end.
        r, g, b, _ = mesh.cmap(mesh.norm(value))
        colour = "k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w"
        ax.text(xs[j], ys[i], f"{value:.3g}", ha="center", va="center", fontsize=7.5, color=colour)


# ---------------------------------------------------------------------------------------------
# Command line


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="scripts/sweep",
        description="Parameter sweeps of FMU simulations on Dask (details: the docstring of scripts/sweep.py).",
    )
    add = parser.add_argument
    add("--fmu", type=Path, metavar="FILE", default=DEFAULT_FMU, help="the FMU (default fmu/Cone.fmu)")
    add("--grid", nargs="+", action="extend", default=[], metavar="NAME=SPEC",
        help="START:STOP:COUNT (linspace) or V1,V2,..; several give their full factorial")
    add("--samples", type=int, metavar="N", help="Monte Carlo: number of samples")
    add("--seed", type=int, metavar="S", help="Monte Carlo: seed of the random generator")
    add("--random", nargs="+", action="extend", default=[], metavar="NAME=DIST",
        help="LOW:HIGH, uniform:LOW:HIGH, loguniform:LOW:HIGH, normal:MEAN:SD, choice:V1,V2,..")
    add("--set", nargs="+", action="extend", default=[], metavar="NAME=EXPR",
        help="a value for every run, e.g. mu_static=0.45 or 'mu_static=1.2*mu_kinetic'")
    add("--stop-time", type=float, metavar="T", help="[s] default: the FMU's DefaultExperiment")
    add("--step-size", type=float, metavar="H", help="communication step [s], default: the DefaultExperiment")
    add("--tolerance", type=float, metavar="TOL", help="integrator tolerance, default: the DefaultExperiment")
    add("--outputs", nargs="+", metavar="NAME", help="outputs recorded at the stop time (default: all)")
    add("--plot", nargs="+", metavar="COLUMN", help=f"metric columns to plot (default: {' '.join(DEFAULT_PLOTS)})")
    add("--out", type=Path, metavar="FILE", default=None,
        help="the table, .parquet or .csv (default out/sweep/<model>/results.parquet)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of an existing Dask scheduler, e.g. tcp://host:8786")
    where.add_argument("--workers", type=int, metavar="N",
                       help="worker processes of the local cluster (default: one per core)")
    where.add_argument("--serial", action="store_true", help="a plain loop in this process, no Dask")
    add("--compare-serial", action="store_true",
        help="also run serially: both throughputs, their ratio, and whether the tables are identical")
    add("--chunk-size", type=int, metavar="K",
        help="simulations per Dask task (default: about 4 tasks per worker)")
    add("--timeout", type=float, default=10.0, metavar="SECONDS",
        help="[s] to reach --scheduler and its first worker (default 10)")
    add("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.serial and args.compare_serial:
        parser.error("--compare-serial runs the serial loop itself: give it without --serial")
    for option in ("workers", "chunk_size", "samples"):
        if getattr(args, option) is not None and getattr(args, option) < 1:
            parser.error(f"--{option.replace('_', '-')} must be at least 1")
    if args.timeout <= 0:
        parser.error("--timeout must be positive")
    return args


def make_config(model_description, args):
    experiment = model_description.defaultExperiment
    stop = args.stop_time if args.stop_time is not None else getattr(experiment, "stopTime", None)
    step = args.step_size if args.step_size is not None else getattr(experiment, "stepSize", None)
    tolerance = args.tolerance if args.tolerance is not None else getattr(experiment, "tolerance", None)
    if stop is None or step is None:
        raise SweepError(f"{model_description.modelName} has no default experiment: "
                         "give --stop-time and --step-size")
    stop, step = float(stop), float(step)
    if not (stop > 0 and step > 0):
        raise SweepError(f"--stop-time ({stop:g}) and --step-size ({step:g}) must be positive")
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    chosen = args.outputs or outputs
    unknown = [o for o in chosen if o not in outputs]
    if unknown:
        raise SweepError(f"{model_description.modelName} has no output {', '.join(unknown)}; "
                         f"outputs: {', '.join(outputs)}")
    return RunConfig(stop, step, None if tolerance is None else float(tolerance), tuple(chosen))


def sweep(args):
    """The whole command: returns the exit status."""
    if not args.fmu.is_file():
        raise SweepError(f"{args.fmu} does not exist (scripts/build packs fmu/Cone.fmu and fmu/Dog.fmu)")
    if args.out is not None:
        check_table_path(args.out)
    try:
        md = fmpy.read_model_description(str(args.fmu))
    except Exception as exc:  # noqa: BLE001 (fmpy raises plain exceptions for a bad file)
        raise SweepError(f"{args.fmu} is not a readable FMU: {exc}") from None
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise SweepError(f"{args.fmu}: only FMI 2.0 co-simulation FMUs can be swept (this is FMI {md.fmiVersion})")
    out = args.out or DEFAULT_OUT / md.coSimulation.modelIdentifier / "results.parquet"
    design, swept = build_design(md, args.fmu.name, args.grid, args.random, args.samples, args.seed, args.set)
    config = make_config(md, args)
    plottable = metric_columns(md, config)[2:]  # all but status and error
    plots = args.plot or [m for m in DEFAULT_PLOTS if m in plottable]
    unknown = [m for m in plots if m not in plottable]
    if unknown:
        raise SweepError(f"--plot {' '.join(unknown)}: plot one of {', '.join(plottable)}")
    print(f"{args.fmu.name}: {len(design)} simulations over {', '.join(swept)}; "
          f"t = 0..{config.stop_time:g} s, step {config.step_size:g} s")

    progress = not args.no_progress
    timings = {}
    if args.serial:
        start = time.perf_counter()
        table = run_serial(args.fmu, design, config, progress)
        timings["serial"] = time.perf_counter() - start
    else:
        start = time.perf_counter()
        client = connect(args.scheduler, args.workers, args.timeout)
        workers, threads = len(client.nthreads()), sum(client.nthreads().values())
        where = args.scheduler or "a local cluster"
        print(f"dask: {where} with {workers} workers, {threads} threads "
              f"(ready after {time.perf_counter() - start:.1f} s)")
        if threads > workers:
            print("dask: note: workers with several threads are slow here (the GIL); start one worker "
                  "process per core with --nthreads 1")
        try:
            start = time.perf_counter()
            table = run_dask(client, args.fmu, design, config, args.chunk_size, progress)
            timings[f"dask ({workers} workers)"] = time.perf_counter() - start
        finally:
            client.close()
            if args.scheduler is None:
                client.cluster.close()
        if args.compare_serial:
            start = time.perf_counter()
            serial_table = run_serial(args.fmu, design, config, progress)
            timings["serial"] = time.perf_counter() - start

    remove_plots(out, metric_columns(md, config))
    write_table(table, out)
    counts = table["status"].value_counts()
    print(f"{counts.get('ok', 0)} ok, {counts.get('error', 0)} error; table: {out}")
    for path in plot_summary(table, swept, md, config, out, plots):
        print(f"plot: {path}")
    for label, seconds in timings.items():
        print(f"{label}: {len(design) / seconds:.1f} simulations/s ({len(design)} in {seconds:.2f} s)")
    if not args.compare_serial:
        return 0
    (dask_label, dask_s), (_, serial_s) = timings.items()
    print(f"throughput ratio {dask_label} / serial: {serial_s / dask_s:.2f}")
    identical = table.equals(serial_table)
    print(f"tables identical: {'yes' if identical else 'NO'}")
    if not identical:
        diff = table.compare(serial_table, result_names=("dask", "serial"))
        print(diff.to_string(max_rows=20), file=sys.stderr)
    return 0 if identical else 1


def main(argv=None):
    args = parse_args(argv)
    try:
        return sweep(args)
    except SweepError as exc:
        print(f"scripts/sweep: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
