"""Simulating the rows of a design: one fmpy FMU2Slave run per row, its metrics, the table.

A Simulator loads an extracted FMU once and runs any number of rows, each on a fresh instance;
the FMU's log messages reach it through one logger per process (a token table, so that runs
in several threads or sweeps never see each other's messages). assemble joins the metrics to
the design as the result table; run_serial is the plain loop in this process.
"""

import ctypes
import itertools
import math
import sys
import tempfile
import types
import zipfile
from dataclasses import dataclass

import fmpy
import fmpy.logging
import pandas as pd
from fmpy import fmi2
from tqdm import tqdm

from crossing import zero_crossing

# The lock times need a Boolean output `locked` and the slip `w` (Cone.fmu and Dog.fmu).
LOCK_OUTPUTS = ("locked", "w")
LOCK_COLUMNS = ("t_lock_sample", "t_lock_interp")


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
    # Versioned: a long-lived worker may still hold an earlier sweep's module of another shape.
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
        # cloudpickle ships this package's globals by value to the workers, and ctypes objects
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
                        # NaN without two slipping samples (a lock in the first step) or for a
                        # flat line, where zero_crossing gives None
                        zero = None if math.isnan(before[0]) else zero_crossing(*before, *last)
                        row["t_lock_interp"] = math.nan if zero is None else zero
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
