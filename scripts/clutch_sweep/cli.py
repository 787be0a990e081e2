"""The command line of scripts/sweep: the options, the run configuration, the whole sweep
(design, serial or Dask, the table file, the plots) and its report and exit status.
"""

import argparse
import sys
import time
from pathlib import Path

import fmpy

from . import SweepError
from .cluster import connect, run_dask
from .design import build_design
from .plots import plot_summary, remove_plots
from .run import RunConfig, metric_columns, run_serial

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "fmu" / "Cone.fmu"
DEFAULT_OUT = ROOT / "out" / "sweep"  # <model>/results.parquet below it
DEFAULT_PLOTS = ("t_lock_interp", "E_loss_end")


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


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="scripts/sweep",
        description="Parameter sweeps of FMU simulations on Dask (details: scripts/clutch_sweep/__init__.py).",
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
