"""The FMUs imported by another master: the `fmi` crate (rust-fmi's importer) through
`examples/rust_importer.rs`, compared with fmpy's `simulate_fmu` on the same runs.

Both masters load the same packed library and give it the same calls: start values after
instantiation, the inputs at the start time in initialization mode, then at the start of every
step (interpolated with the same arithmetic), the same communication points (a regular grid,
cut at the input file's time events). So the results must agree bit for bit: any difference
is a difference in how the FMU was driven, or state the FMU kept where it should not.

scripts/test builds the example (`cargo build --release --example rust_importer`).
"""

import subprocess

import numpy as np
import pytest
from fmpy.util import read_csv

from conftest import CONE_FMU, DOG_FMU, ROOT, fmpy_file_run
import scenarios  # scripts/scenarios.py (conftest.py puts scripts/ on sys.path)

IMPORTER = ROOT / "target" / "release" / "examples" / "rust_importer"


def rust_run(tmp_path, fmu, start_values, input_file, stop_time, step):
    if not IMPORTER.is_file():
        pytest.fail(f"{IMPORTER} does not exist: run cargo build --release --example rust_importer")
    out = tmp_path / f"{fmu.stem}_rust.csv"
    cmd = [str(IMPORTER), str(fmu), "--output", str(out)]
    if stop_time is not None:
        cmd += ["--stop-time", repr(stop_time)]
    if step is not None:
        cmd += ["--step", repr(step)]
    if input_file is not None:
        cmd += ["--input-file", str(input_file)]
    for name, value in start_values.items():
        cmd += ["--set", f"{name}={value!r}"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return read_csv(str(out))


def write_inputs(path, header, rows):
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(map(repr, r)) for r in rows) + "\n")
    return path


# Each case: (fmu, start values, input rows or None, stop time, step). The input tables have a
# jump between grid points (a time event that cuts a step short) and ramps between them.
CASES = {
    "cone default experiment": (CONE_FMU, {}, None, None, None),
    "cone linkage engagement with a force ramp and a jump": (
        CONE_FMU,
        {"shift_linkage_model": 2, "J_F": 0.05},
        (("time", "F_S", "tau_F"),
         [(0.0, 0.0, 0.0), (0.02, 150.0, 0.0), (0.0525, 150.0, 0.0), (0.0525, 80.0, -2.0),
          (0.3, 80.0, -2.0)]),
        0.3,
        1e-3,
    ),
    "cone velocity-dependent friction, tunable mu_static changed by the input file": (
        CONE_FMU,
        {"friction_model": 2, "n_w": 2, "w_vector[2]": 200.0,
         "mu_kinetic_w_vector[1]": 0.3, "mu_kinetic_w_vector[2]": 0.2, "mu_static": 0.4},
        # mu_static is tunable: fmpy sets it from the table like a discrete input, held from
        # its row on, and its change is a time event.
        (("time", "N", "tau_B", "mu_static"),
         [(0.0, 0.0, 0.0, 0.4), (0.05, 300.0, 5.0, 0.4), (0.3013, 300.0, 5.0, 0.32),
          (0.5, 300.0, 5.0, 0.32)]),
        0.5,
        2e-3,
    ),
    "dog default experiment": (DOG_FMU, {}, None, None, None),
    "dog backlash through the conserving port": (
        DOG_FMU,
        {"torque_transmission_model": 3, "shift_linkage_model": 2, "w_R_start": 100.0,
         "w_H_start": 110.0, "delta_phi_start": 0.349},
        (("time", "F_S", "tau_R"),
         [(0.0, 100.0, 0.0), (0.0371, 100.0, 0.0), (0.0371, 100.0, 20.0), (0.1, 100.0, 20.0)]),
        0.1,
        1e-3,
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_rust_fmi_crate_agrees_with_fmpy_bit_for_bit(case, tmp_path):
    fmu, start_values, table, stop_time, step = CASES[case]
    input_file = None if table is None else write_inputs(tmp_path / "inputs.csv", *table)
    ours = rust_run(tmp_path, fmu, start_values, input_file, stop_time, step)
    theirs = fmpy_file_run(fmu, start_values, input_file, stop_time, step)
    # fmpy orders its columns by type; the importer in model-description order.
    assert sorted(ours.dtype.names) == sorted(theirs.dtype.names)
    np.testing.assert_array_equal(ours["time"], theirs["time"])
    for name in ours.dtype.names[1:]:
        np.testing.assert_array_equal(
            ours[name].astype(float), theirs[name].astype(float), err_msg=f"{case}: {name}")


def test_the_runs_compared_are_not_trivial(tmp_path):
    """The comparison above means something only if the runs move: the Cone's default run
    locks (at 0.1637 s, README) and the port case presses the cone in."""
    ours = rust_run(tmp_path, CONE_FMU, {}, None, None, None)
    assert not ours["locked"][0] and ours["locked"][-1]
    fmu, start_values, table, stop_time, step = CASES["cone linkage engagement with a force ramp and a jump"]
    ours = rust_run(tmp_path, fmu, start_values, write_inputs(tmp_path / "in.csv", *table),
                    stop_time, step)
    # The jump at 0.0525 s is a communication point of its own, between grid points.
    assert np.any(np.isclose(ours["time"], 0.0525, rtol=0, atol=1e-12))
    assert ours["engaged"].any() and ours["F_N"].max() > 100


def test_a_bad_start_value_name_fails_with_a_message(tmp_path):
    done = subprocess.run([str(IMPORTER), str(CONE_FMU), "--set", "no_such=1"],
                          capture_output=True, text=True)
    assert done.returncode != 0
    assert "no_such" in done.stderr


@pytest.mark.parametrize("name", scenarios.names())
def test_rust_fmi_crate_runs_each_scenario_as_fmpy_does(name, tmp_path):
    s = scenarios.load(name)
    fmu = ROOT / scenarios.fmu_path(s)
    input_file = ROOT / scenarios.input_path(name)
    args = (fmu, s["start_values"], input_file, s["stop_time"], s["output_interval"])
    ours = rust_run(tmp_path, *args)
    theirs = fmpy_file_run(*args)
    np.testing.assert_array_equal(ours["time"], theirs["time"])
    for column in ours.dtype.names[1:]:
        np.testing.assert_array_equal(ours[column].astype(float), theirs[column].astype(float),
                                      err_msg=f"{name}: {column}")
