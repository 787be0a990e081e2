"""Running a design on a Dask cluster: the worker plugin that carries the FMU, the tasks,
and the connection to a scheduler or a new LocalCluster.

The table it returns is the serial loop's (run.run_serial), row for row.
"""

import contextlib
import hashlib
import io
import math
import shutil
import sys
import threading
import uuid
import zipfile
from pathlib import Path

import cloudpickle
import fmpy
from distributed import Client, LocalCluster, WorkerPlugin, as_completed, get_worker
from tqdm import tqdm

import crossing

from . import SweepError
from .run import Simulator, assemble, failed_results, simulate_rows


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


def ship_code_by_value():
    """Makes cloudpickle carry this package's code, and that of scripts/crossing.py, which it
    calls, by value instead of as imports, so that workers on other machines need no copy of
    scripts/. cloudpickle counts a registered package's submodules in; distributed, which
    pickles with the standard pickle where it can, turns to cloudpickle for an object only when
    the module of its class is registered under that very name: this module, for FmuPlugin."""
    for module in (sys.modules[__package__], sys.modules[__name__], crossing):
        cloudpickle.register_pickle_by_value(module)


class _Call:
    """fn(*args), made where it is unpickled: it pickles as fn and its arguments."""

    def __init__(self, fn, *args):
        self.fn, self.args = fn, args

    def __reduce__(self):
        return self.fn, self.args


def task(fn, *args):
    """(function, argument) for client.submit that runs fn(*args) on a worker without this
    package: distributed pickles a task graph with the standard pickle, which would name fn
    and the classes of its arguments (RunConfig) as imports; cloudpickle.loads, importable on
    every worker, gets fn and its arguments as cloudpickle's bytes (by value, see
    ship_code_by_value) and makes the call as it unpickles them."""
    return cloudpickle.loads, cloudpickle.dumps(_Call(fn, *args))


def default_chunk_size(simulations, workers):
    """About four tasks per worker (so that a slow worker does not hold up the end), at most
    100 simulations per task (so that the progress bar moves)."""
    return max(1, min(100, math.ceil(simulations / (4 * workers))))


def run_dask(client, fmu_path, design, config, chunk_size=None, progress=True):
    """The design simulated on the workers of `client`; returns the result table (the same
    as run_serial's)."""
    ship_code_by_value()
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
        futures = {client.submit(*task(simulate_chunk, name, chunk, config), key=f"{name}-chunk-{i}", pure=False): chunk
                   for i, chunk in enumerate(chunks)}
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
