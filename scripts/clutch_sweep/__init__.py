"""Parameter sweeps of FMU simulations on a Dask cluster.

Runs one FMI 2.0 co-simulation of an FMU (default fmu/Cone.fmu) for every combination of a
grid, or for every sample of a Monte Carlo design, on a Dask distributed cluster (or in a plain
loop), and writes one table with a row per simulation plus summary plots.

    scripts/sweep --grid N=50:400:8 mu_kinetic=0.1:0.3:7 --set mu_static=0.35
    scripts/sweep --samples 500 --seed 1 --random N=50:400 mu_kinetic=normal:0.25:0.03 \\
        --set 'mu_static=1.2*mu_kinetic'
    scripts/sweep --grid N=50:400:16 mu_kinetic=0.1:0.3:16 --set mu_static=0.35 --compare-serial
    scripts/sweep --fmu fmu/Dog.fmu --grid 'w_H_start=990*rpm:1010*rpm:11' --plot t_lock_sample

scripts/sweep prepares the venv and runs this package with .venv/bin/python
(`python -m clutch_sweep`, scripts/ on the module path); the options are the same either way.
The package, one job a module:

  design    which start values each simulation gets (grids, random samples, --set expressions)
  run       one simulation per design row on a loaded FMU, the result table, the serial loop
  cluster   the same rows on a Dask cluster (the worker plugin that carries the FMU)
  plots     the summary plots beside the table, in display units
  cli       the command line: options, the run configuration, the table file, the report

What is varied
--------------
Any parameter or input of the FMU (the start value of an input is held for the whole run, e.g.
the Cone's normal force N). Values are in the FMU's units (SI: rad/s, not rpm); every number
may be an arithmetic expression with the constants pi, rpm (= pi/30, rad/s per rpm:
units.RAD_S_PER_RPM) and deg (= pi/180, rad per degree: units.RAD_PER_DEG), e.g. 1500*rpm or
12*deg.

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

The FMU file and this package need not be on the worker machines. --timeout (default 10 s)
bounds the wait for the scheduler and for its first worker. The shared library inside the FMU
must match the workers' platform (the FMUs hold linux64 and win64).
"""


class SweepError(Exception):
    """A mistake in the command line or the environment: reported as one message, exit 2."""
