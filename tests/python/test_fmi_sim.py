"""The FMUs run by `fmi-sim` (rust-fmi's command-line simulator), compared with fmpy, in
Co-Simulation and in Model Exchange.

scripts/test installs fmi-sim 0.7.0 into `.tools/` with `cargo install` (it builds Apache
Arrow, about 5 minutes on two cores). Without it these tests fail, unless
CLUTCH_SKIP_FMI_SIM=1 says to skip them on purpose.

fmi-sim interpolates the inputs with its own arithmetic, so with ramps in the input the two
results agree to rounding (1e-12 relative, far below any physical effect), not bit for bit.
At a jump in the input file fmi-sim still sets the value before the jump for the step that
starts at the jump time: the jump takes effect one step later than in fmpy. That is the
master's choice, not the FMU's; the test pins it down so that a change on either side shows.
"""

import os
import subprocess

import fmpy
import numpy as np
import pandas as pd
import pytest

from conftest import CONE_FMU, DOG_FMU, ROOT, fmpy_file_run

FMI_SIM = ROOT / ".tools" / "bin" / "fmi-sim"

# Relative agreement where only the input interpolation's rounding differs.
RTOL = 1e-12


@pytest.fixture(scope="module")
def fmi_sim():
    # Only the pinned build: another fmi-sim on PATH may apply inputs differently.
    if os.environ.get("CLUTCH_SKIP_FMI_SIM") == "1":
        pytest.skip("CLUTCH_SKIP_FMI_SIM=1")
    if not FMI_SIM.is_file():
        pytest.fail("fmi-sim 0.7.0 is not installed in .tools/: scripts/test installs it "
                    "(CLUTCH_SKIP_FMI_SIM=1 skips these tests on purpose)")
    return FMI_SIM


def fmi_sim_run(fmi_sim, tmp_path, fmu, start_values, input_file, stop_time, step,
                interface="co-simulation"):
    out = tmp_path / "fmi_sim.csv"
    cmd = [str(fmi_sim), "--model", str(fmu), "-o", str(out)]
    if input_file is not None:
        cmd += ["-i", str(input_file)]
    cmd += [interface, "--step", repr(step), "-n", "0", "-f", repr(stop_time)]
    for name, value in start_values.items():
        cmd += ["--init-values", f"{name}={value}"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    # fmi-sim writes Booleans as true/false.
    return pd.read_csv(out, true_values=["true"], false_values=["false"])


def assert_agree(theirs, ours, rtol):
    np.testing.assert_allclose(theirs["time"].to_numpy(), ours["time"], rtol=0, atol=1e-12)
    for name in ours.dtype.names[1:]:
        a = theirs[name].to_numpy(dtype=float)
        b = ours[name].astype(float)
        # Scale each signal by its largest magnitude: a signal crossing zero has no relative error.
        scale = max(np.max(np.abs(b)), 1e-300)
        np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale, err_msg=name)


def write_inputs(path, text):
    path.write_text(text)
    return path


CASES = {
    "cone default experiment": (CONE_FMU, {}, None, 0.4, 1e-3),
    "dog backlash model, default shift": (
        DOG_FMU, {"torque_transmission_model": 3}, None, 0.1, 1e-3),
    "cone through the linkage, force ramps": (
        CONE_FMU, {"shift_linkage_model": 2, "J_F": 0.05},
        "time,F_S,tau_F\n0,0,0\n0.02,150,0\n0.08,80,-2\n0.3,80,-2\n", 0.3, 1e-3),
}


@pytest.mark.parametrize("case", CASES)
def test_fmi_sim_agrees_with_fmpy(case, fmi_sim, tmp_path):
    fmu, start_values, inputs, stop_time, step = CASES[case]
    input_file = None if inputs is None else write_inputs(tmp_path / "in.csv", inputs)
    theirs = fmi_sim_run(fmi_sim, tmp_path, fmu, start_values, input_file, stop_time, step)
    ours = fmpy_file_run(fmu, start_values, input_file, stop_time, step)
    assert_agree(theirs, ours, RTOL)


def test_a_jump_in_the_input_takes_effect_one_step_later_in_fmi_sim(fmi_sim, tmp_path):
    """The force drops from 150 to 80 N at 0.05 s, a communication point. fmpy applies 80 N
    from the step starting at 0.05 s, fmi-sim from the step starting at 0.051 s: with the
    jump moved to 0.051 s for fmpy, the two agree again."""
    start_values = {"shift_linkage_model": 2, "J_F": 0.05}
    head = "time,F_S,tau_F\n0,0,0\n0.02,150,0\n"
    at = write_inputs(tmp_path / "at.csv", head + "0.05,150,0\n0.05,80,-2\n0.3,80,-2\n")
    later = write_inputs(tmp_path / "later.csv", head + "0.051,150,0\n0.051,80,-2\n0.3,80,-2\n")
    theirs = fmi_sim_run(fmi_sim, tmp_path, CONE_FMU, start_values, at, 0.3, 1e-3)
    same_time = fmpy_file_run(CONE_FMU, start_values, at, 0.3, 1e-3)
    assert not np.allclose(theirs["F_N"].to_numpy(), same_time["F_N"], rtol=1e-6)
    assert_agree(theirs, fmpy_file_run(CONE_FMU, start_values, later, 0.3, 1e-3), RTOL)


# Model Exchange: fmi-sim integrates by forward Euler at its step, recording a row before and
# one after each event; fmpy's Euler at the same step (as its output interval). Both make the
# same calls with the same arithmetic on the host's side (x + h dx), so the results agree to
# rounding (measured: bit for bit).
ME_CASES = {
    "cone default engagement": (CONE_FMU, {}, 0.4),
    "dog friction approximation slipping into the lock": (
        DOG_FMU, {"torque_transmission_model": 2, "initial_state": 1, "w_H_start": 90.0,
                  "T_max_const": 1.0}, 0.3),
}


@pytest.mark.parametrize("case", ME_CASES)
def test_fmi_sim_model_exchange_agrees_with_fmpy_euler(case, fmi_sim, tmp_path):
    fmu, start_values, stop_time = ME_CASES[case]
    theirs = fmi_sim_run(fmi_sim, tmp_path, fmu, start_values, None, stop_time, 1e-3,
                         interface="model-exchange")
    assert theirs["time"].duplicated().any(), "fmi-sim recorded the events"
    theirs = theirs.drop_duplicates("time", keep="last").reset_index(drop=True)
    ours = fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="Euler", step_size=1e-3,
                             output_interval=1e-3, stop_time=stop_time, start_values=start_values,
                             record_events=False)
    assert len(set(ours["mode"])) >= 2, "the run changes mode"
    assert_agree(theirs, ours, RTOL)
