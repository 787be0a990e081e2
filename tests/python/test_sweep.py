"""Tests of scripts/sweep (the package scripts/clutch_sweep/), parameter sweeps of the packed
fmu/Cone.fmu on Dask.

One small grid (normal force N x kinetic coefficient mu_kinetic, 4 x 3 = 12 runs of 0.1 s) is
simulated on a real LocalCluster of 2 worker processes and in the serial loop; the tables must
be identical, and every row must agree with the closed form of docs/design/cone.md for the defaults of
Cone.fmu (no external torques, no viscous drag, Fixed friction):

  tau_K  = mu_kinetic N r_eff,   r_eff = (d_o^3 - d_i^3) / (3 sin(alpha) (d_o^2 - d_i^2))
  J_red  = J_B J_F / (J_B + J_F)
  t_lock = J_red (w_B0 - w_F0) / tau_K            (the slip closes linearly)
  E_loss = 0.5 J_red (w_B0 - w_F0)^2              (a perfectly inelastic merge)
  w_lock = (J_B w_B0 + J_F w_F0) / (J_B + J_F)    (angular momentum is conserved)

Runs that do not lock before the stop time must have NaN lock times, and then E_loss is the
kinetic energy lost so far, from their final speeds. mu_static is fixed at its default 0.35,
so mu_kinetic = 0.4 is invalid and must come back as an error row.

Tolerances
----------
TIME_TOL = 1e-9 s for t_lock_interp: while slipping, the slip is linear in time, which the
FMU follows in closed form (docs/design/numerics.md, "Exact pieces"; Dormand-Prince would be
exact for it too, as for any polynomial of degree <= 4),
so the two slipping samples before the lock lie on the exact line and the extrapolated zero
crossing is exact up to round-off (about 1e-16 relative per step over at most 100 steps, far
below 1e-12 s). 1e-9 s is the design's event-time tolerance (docs/design/numerics.md F1).
t_lock_sample is a communication point: the FMU locates the lock inside the step and reports it
at the end of that step, so t_lock <= t_lock_sample < t_lock + step (with 1e-12 s of slack for
the round-off of the comparison).
RTOL = 1e-9 for E_loss and the final speeds: the friction power |w| tau_K is linear in time,
its integral quadratic, again exact for the integrator; the merge at the located lock adds
0.5 J_red w^2 of the residual slip w, which the event location (to about 1e-13 s, times a slip
rate below 1e4 rad/s^2) makes smaller than 1e-16 J. What is left is round-off, below 1e-12
relative; 1e-9 keeps a margin and would still show any integration error at the design's
default tolerance of 1e-6.
"""

import importlib.util
import math
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import dask
import fmpy
import numpy as np
import pandas as pd
import pytest
from distributed import Client, LocalCluster

from conftest import ROOT, r_eff as conftest_r_eff
# scripts/ (conftest.py puts it on sys.path)
from clutch_sweep import SweepError, cluster
from clutch_sweep.cli import parse_args
from clutch_sweep.cluster import connect, run_dask
from clutch_sweep.design import build_design
from clutch_sweep.plots import display, remove_plots
from clutch_sweep.run import RunConfig, run_serial
from units import RPM_PER_RAD_S

TIME_TOL = 1e-9  # s
ROUND_OFF = 1e-12  # s, slack of the t_lock_sample bracket
RTOL = 1e-9
STOP_TIME = 0.1  # s: short runs; some of the grid locks before it, some does not
GRID = ["N=100:400:4", "mu_kinetic=0.2:0.4:3"]
SETS = ["mu_static=0.35"]


@pytest.fixture(scope="module")
def cone_md(cone_fmu_path):
    return fmpy.read_model_description(str(cone_fmu_path))


@pytest.fixture(scope="module")
def defaults(cone_md):
    return {v.name: float(v.start) for v in cone_md.modelVariables
            if v.start is not None and v.type in ("Real", "Integer", "Enumeration")}


@pytest.fixture(scope="module")
def design(cone_md):
    design, swept = build_design(cone_md, "Cone.fmu", grid=GRID, sets=SETS)
    assert swept == ["N", "mu_kinetic"]
    return design


@pytest.fixture(scope="module")
def config(cone_md):
    outputs = tuple(v.name for v in cone_md.modelVariables if v.causality == "output")
    return RunConfig(stop_time=STOP_TIME, step_size=float(cone_md.defaultExperiment.stepSize),
                     tolerance=1e-6, outputs=outputs)


# distributed's connect timeouts (30 s by default) raised for a machine busy with other work: a
# guard against a hang, not a measure of speed.
PATIENT = {"distributed.comm.timeouts.connect": "300s", "distributed.comm.timeouts.tcp": "300s"}


@pytest.fixture(scope="module")
def client():
    with dask.config.set(PATIENT):
        # A local cluster: `timeout` applies to a remote scheduler only.
        client = connect(None, workers=2, timeout=None)
    yield client
    client.close()
    client.cluster.close()


@pytest.fixture(scope="module")
def serial_table(cone_fmu_path, design, config):
    return run_serial(cone_fmu_path, design, config, progress=False)


@pytest.fixture(scope="module")
def dask_table(client, cone_fmu_path, design, config):
    # 3 runs per task: 4 tasks, so the rows come back from both workers and out of order.
    return run_dask(client, cone_fmu_path, design, config, chunk_size=3, progress=False)


def test_local_cluster_has_two_single_threaded_workers(client):
    assert sorted(client.nthreads().values()) == [1, 1]


def test_dask_table_equals_serial_table(dask_table, serial_table, design):
    pd.testing.assert_frame_equal(dask_table, serial_table, check_exact=True)
    assert list(dask_table["run"]) == list(range(len(design)))
    pd.testing.assert_frame_equal(dask_table[design.columns], design)


def test_a_worker_with_two_threads_gives_the_same_table(cone_fmu_path, design, config, serial_table):
    """`dask worker` starts one thread per core unless told otherwise: simulations running at
    the same time in one process must not share an FMU instance."""
    with LocalCluster(n_workers=1, threads_per_worker=2, dashboard_address=":0") as cluster, Client(cluster) as client:
        table = run_dask(client, cone_fmu_path, design, config, chunk_size=1, progress=False)
    pd.testing.assert_frame_equal(table, serial_table, check_exact=True)


def forget_scripts():
    """On a worker: scripts/ off the module path and its modules unloaded, as on a machine that
    has the venv but not this repository. True if clutch_sweep cannot be imported then."""
    scripts = (ROOT / "scripts").resolve()
    sys.path[:] = [p for p in sys.path if not p or Path(p).resolve() != scripts]
    for name in [n for n in sys.modules if n.partition(".")[0] in ("clutch_sweep", "crossing", "units")]:
        del sys.modules[name]
    return importlib.util.find_spec("clutch_sweep") is None


def test_workers_without_the_code_get_it_from_the_client(cone_fmu_path, design, config, serial_table):
    """Workers on other machines need no copy of scripts/: the plugin and the tasks carry the
    package's code (and crossing.py's) by value."""
    with dask.config.set(PATIENT), LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        assert all(client.run(forget_scripts).values())
        # No clock: a worker that cannot unpickle what it is sent stops taking messages, so a
        # regression shows as this test not finishing (the CI run's own limit), not as a race.
        table = run_dask(client, cone_fmu_path, design, config, progress=False)
    pd.testing.assert_frame_equal(table, serial_table, check_exact=True)


def test_workers_that_cannot_load_the_fmu_give_one_error(client, cone_fmu_path, design, config, tmp_path):
    """An FMU without its shared library: the plugin fails on the workers, the sweep stops with
    a message, and the scheduler is left without the plugin."""
    broken = tmp_path / "Cone.fmu"
    with zipfile.ZipFile(cone_fmu_path) as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            if not item.filename.startswith("binaries/"):
                target.writestr(item, source.read(item))
    with pytest.raises(SweepError, match="the workers cannot load Cone.fmu.*Cannot find shared library"):
        run_dask(client, broken, design, config, progress=False)
    plugins = client.run_on_scheduler(lambda dask_scheduler: list(dask_scheduler.worker_plugins))
    assert not [p for p in plugins if p.startswith("sweep-")]


def test_lock_times_and_energy_match_the_closed_form(dask_table, defaults, config):
    d = defaults
    # The closed form holds for the defaults only: no torques, no drag, Fixed friction, N used.
    assert d["tau_B"] == 0 and d["tau_F"] == 0 and d["c_visc"] == 0
    assert d["friction_model"] == 1 and d["shift_linkage_model"] == 1 and d["initial_state"] == 1
    assert d["F_threshold"] < dask_table["N"].min()
    r_eff = conftest_r_eff(d["d_o"], d["d_i"], d["alpha"])
    assert math.isclose(r_eff, 0.30462, abs_tol=5e-6)  # the value docs/design/cone.md states
    j_b, j_f, w_b0, w_f0 = d["J_B"], d["J_F"], d["w_B_start"], d["w_F_start"]
    j_red = j_b * j_f / (j_b + j_f)
    w_lock = (j_b * w_b0 + j_f * w_f0) / (j_b + j_f)
    step = config.step_size

    ok = dask_table[dask_table["status"] == "ok"]
    t_lock = j_red * (w_b0 - w_f0) / (ok["mu_kinetic"] * ok["N"] * r_eff)
    # Neither case may sit within a step of the stop time, where both outcomes would be right.
    assert np.all(np.abs(t_lock - STOP_TIME) > step)
    locks = t_lock < STOP_TIME
    assert 0 < locks.sum() < len(ok), "the grid must have runs that lock and runs that do not"

    locked = ok[locks]
    np.testing.assert_allclose(locked["t_lock_interp"], t_lock[locks], rtol=0, atol=TIME_TOL)
    assert np.all(locked["t_lock_sample"] >= t_lock[locks] - ROUND_OFF)
    assert np.all(locked["t_lock_sample"] < t_lock[locks] + step + ROUND_OFF)
    np.testing.assert_allclose(locked["E_loss_end"], 0.5 * j_red * (w_b0 - w_f0) ** 2, rtol=RTOL, atol=0)
    np.testing.assert_allclose(locked["w_B_end"], w_lock, rtol=RTOL, atol=0)
    np.testing.assert_allclose(locked["w_F_end"], w_lock, rtol=RTOL, atol=0)
    assert locked["locked_end"].all() and (locked["mode_end"] == 0).all()

    slipping = ok[~locks]
    assert slipping["t_lock_sample"].isna().all() and slipping["t_lock_interp"].isna().all()
    assert not slipping["locked_end"].any()
    # Still slipping: E_loss is the kinetic energy lost so far; the momentum is unchanged.
    kinetic_energy = 0.5 * (j_b * slipping["w_B_end"] ** 2 + j_f * slipping["w_F_end"] ** 2)
    np.testing.assert_allclose(slipping["E_loss_end"], 0.5 * (j_b * w_b0**2 + j_f * w_f0**2) - kinetic_energy,
                               rtol=RTOL, atol=0)
    np.testing.assert_allclose(j_b * slipping["w_B_end"] + j_f * slipping["w_F_end"], j_b * w_b0 + j_f * w_f0,
                               rtol=RTOL, atol=0)


def test_invalid_combination_is_an_error_row(dask_table):
    invalid = dask_table["mu_kinetic"] >= dask_table["mu_static"]
    assert invalid.sum() == 4  # mu_kinetic = 0.4 at every N
    errors = dask_table[invalid]
    assert (errors["status"] == "error").all()
    assert errors["error"].str.contains(r"mu_static \(0.35\) must be greater than mu_kinetic \(0.4\)").all()
    assert errors[["t_lock_sample", "t_lock_interp", "E_loss_end", "w_B_end"]].isna().all().all()
    assert errors[["locked_end", "mode_end"]].isna().all().all()
    valid = dask_table[~invalid]
    assert (valid["status"] == "ok").all() and valid["error"].isna().all()


def test_mu_static_as_a_ratio_keeps_every_combination_valid(cone_md, cone_fmu_path, config):
    design, _ = build_design(cone_md, "Cone.fmu", grid=["mu_kinetic=0.2,0.4,0.6"],
                             sets=["mu_static=1.2*mu_kinetic", "w_F_start=0.5*w_B_start"])
    np.testing.assert_allclose(design["mu_static"], 1.2 * design["mu_kinetic"], rtol=1e-15)
    # An expression sees the FMU's default start values of the names not swept.
    w_b0 = float(next(v.start for v in cone_md.modelVariables if v.name == "w_B_start"))
    np.testing.assert_allclose(design["w_F_start"], 0.5 * w_b0, rtol=1e-15)
    table = run_serial(cone_fmu_path, design, config, progress=False)
    assert (table["status"] == "ok").all()


def test_monte_carlo_design_is_reproducible(cone_md):
    def sample(seed):
        design, swept = build_design(cone_md, "Cone.fmu", random=["N=50:400", "mu_kinetic=normal:0.25:0.02"],
                                     samples=200, seed=seed, sets=["mu_static=1.2*mu_kinetic"])
        assert swept == ["N", "mu_kinetic"] and len(design) == 200
        return design

    first = sample(1)
    pd.testing.assert_frame_equal(first, sample(1))
    assert not first["N"].equals(sample(2)["N"])
    assert first["N"].between(50, 400).all()
    assert abs(first["mu_kinetic"].mean() - 0.25) < 0.01  # 5 standard errors of the mean


def test_dog_fmu_sweeps_too(dog_fmu_path):
    """The Dog's default TwoMode clutch engages at once only below its speed threshold (5 rpm)."""
    md = fmpy.read_model_description(str(dog_fmu_path))
    design, _ = build_design(md, "Dog.fmu", grid=["w_H_start=990*rpm,997*rpm,1010*rpm"])
    outputs = ("locked", "E_loss")
    table = run_serial(dog_fmu_path, design, RunConfig(0.01, 1e-3, 1e-6, outputs), progress=False)
    assert (table["status"] == "ok").all()
    assert list(table["locked_end"]) == [False, True, False]
    assert table["t_lock_sample"].iloc[1] == 0.0 and table["t_lock_interp"].iloc[1] == 0.0


def run_cli(*args):
    """The command line as scripts/sweep runs it (python -m clutch_sweep, scripts/ on the path)."""
    path = os.pathsep.join([str(ROOT / "scripts"), *filter(None, [os.environ.get("PYTHONPATH")])])
    return subprocess.run([sys.executable, "-m", "clutch_sweep", "--no-progress", *args],
                          env=dict(os.environ, PYTHONPATH=path), capture_output=True, text=True)


def test_cli_compare_serial_tables_plots(tmp_path, serial_table):
    """The command line, end to end: Dask and serial in one run (the tables must be identical),
    a Parquet and a CSV table that read back equal, and the summary plots."""
    common = ["--grid", *GRID, "--set", *SETS, "--stop-time", str(STOP_TIME)]
    parquet, csv = tmp_path / "results.parquet", tmp_path / "results.csv"
    proc = run_cli(*common, "--workers", "2", "--compare-serial", "--out", str(parquet))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "tables identical: yes" in proc.stdout
    assert "dask (2 workers):" in proc.stdout and "serial:" in proc.stdout and "throughput ratio" in proc.stdout
    assert "8 ok, 4 error" in proc.stdout

    proc = run_cli(*common, "--serial", "--out", str(csv))
    assert proc.returncode == 0, proc.stdout + proc.stderr

    from_parquet = pd.read_parquet(parquet)
    pd.testing.assert_frame_equal(from_parquet, serial_table, check_exact=True)
    # CSV keeps no types: both are read with pandas' nullable types. The values must be exact:
    # pandas writes the shortest repr that round-trips and parses it back correctly rounded.
    nullable = pd.read_parquet(parquet, dtype_backend="numpy_nullable")
    from_csv = pd.read_csv(csv, dtype_backend="numpy_nullable")
    pd.testing.assert_frame_equal(from_csv, nullable, check_exact=True, check_dtype=False)

    for table in (parquet, csv):
        for metric in ("t_lock_interp", "E_loss_end"):
            png = table.with_name(f"results_{metric}.png")
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000


def test_a_new_sweep_removes_the_plots_of_the_old_one(tmp_path):
    """The plots beside a table belong to it: those of the table a sweep replaces (by its
    columns, whatever FMU it was) and of the new one's metrics go; other files stay."""
    table = tmp_path / "results.parquet"
    pd.DataFrame({"run": [0], "w_H_start": [1.0], "t_lock_sample": [0.0]}).to_parquet(table)
    old = [tmp_path / "results_t_lock_sample.png", tmp_path / "results_w_H_start.png"]
    new, other = tmp_path / "results_E_loss_end.png", tmp_path / "notes_t_lock_sample.png"
    for path in (*old, new, other):
        path.write_bytes(b"png")
    remove_plots(table, ["status", "E_loss_end"])
    assert not any(p.exists() for p in (*old, new)) and other.exists()


def test_plots_use_the_display_units(dog_fmu_path):
    """A sweep given in rpm is plotted in rpm (the table stays SI); no display unit: SI."""
    md = fmpy.read_model_description(str(dog_fmu_path))
    v = {x.name: x for x in md.modelVariables}
    factor, offset, unit = display(md, v["w_H_start"])
    assert (unit, offset) == ("rpm", 0.0) and factor == pytest.approx(RPM_PER_RAD_S, rel=1e-12)
    assert display(md, v["T"])[1:] == (-273.15, "degC")
    assert display(md, v["J_R"]) == (1.0, 0.0, "kg.m2")


def test_unknown_parameter_lists_the_fmu_parameters(cone_md):
    with pytest.raises(SweepError) as error:
        build_design(cone_md, "Cone.fmu", grid=["mu_kin=0.1:0.3:3"])
    message = str(error.value)
    assert "no parameter or input 'mu_kin'" in message and "did you mean mu_kinetic" in message
    assert "inputs (held at the value set): tau_B, tau_F, N, F_S, Q_H" in message
    for name in ("J_B", "mu_static", "c_visc", "w_vector[1..10]", "mu_kinetic_matrix[1..10,1..10]"):
        assert name in message


@pytest.mark.parametrize("grid, expected", [
    ("N=50:400", "expected NAME=START:STOP:COUNT"),
    ("N=50:400:3:4", "expected NAME=START:STOP:COUNT"),
    ("N=50:400:2.5", "COUNT must be a positive integer"),
    ("N=50:400:0", "COUNT must be a positive integer"),
    ("N", "expected NAME=START:STOP:COUNT"),
    ("N=50:x:3", "unknown name 'x'"),
    ("N=1;2", "is not an arithmetic expression"),
    ("N=__import__('os')", "has more than numbers"),
    ("friction_model=1:2:3", "takes integral values only"),
])
def test_bad_range_syntax(cone_md, grid, expected):
    with pytest.raises(SweepError, match=expected.replace("(", r"\(").replace("[", r"\[")):
        build_design(cone_md, "Cone.fmu", grid=[grid])


def test_unreachable_scheduler_is_one_message(monkeypatch):
    # distributed gives up on an unreachable scheduler after `--timeout` seconds with an
    # OSError; the test stands in for that failure rather than wait for a clock, and checks what
    # the sweep makes of it (it reads no clock itself). The patience is the command line's
    # default, handed to the stand-in and named in the message: nothing waits on it.
    address = "tcp://127.0.0.1:9"
    args = parse_args(["--scheduler", address])
    seen = {}

    def unreachable(scheduler, timeout):
        seen.update(scheduler=scheduler, timeout=timeout)
        raise OSError(f"Timed out trying to connect to {scheduler} after {timeout} s")

    monkeypatch.setattr(cluster, "Client", unreachable)
    with pytest.raises(SweepError, match=f"cannot reach the Dask scheduler at {address} within "
                                         f"{args.timeout:g} s"):
        connect(args.scheduler, args.workers, args.timeout)
    assert seen == {"scheduler": address, "timeout": args.timeout}


def test_cli_error_is_one_message_and_exit_status_2():
    proc = run_cli("--grid", "mu_kin=0.1:0.3:3")
    assert proc.returncode == 2
    assert proc.stderr.startswith("scripts/sweep: error: Cone.fmu has no parameter or input 'mu_kin'")
    assert "Traceback" not in proc.stderr
