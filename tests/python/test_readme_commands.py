"""Every `fmpy simulate` line of README.md, run as written, and checked against what its comment
says (the scenario commands are tests/python/test_scenarios.py's).

The commands run from a temporary folder laid out like the repository (fmu/ and examples/
linked, an empty out/), with the venv's fmpy, so that the repository's out/ is left alone.
Each command must exit 0, print no warning and write its output file; each output file has its
check, from the closed forms in conftest.py or from the README's own words (a command without a
check fails, so a new README command needs one).
"""

import math
import re
import shlex
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest

from conftest import CONE_FMU, DOG_FMU, ROOT, cone_lock, fmu_defaults, r_eff

sys.path.insert(0, str(ROOT / "scripts"))
from scenarios import read_result  # noqa: E402 (fmpy's read_csv cannot read Booleans back)

README = ROOT / "README.md"
FMPY = ROOT / ".venv" / "bin" / "fmpy"


def readme_commands():
    """The `fmpy simulate` commands of README.md's sh blocks, continuation lines joined, in
    README order, without the scenario commands."""
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", README.read_text(), re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = line.strip()
            if line.startswith("fmpy simulate") and "scenarios/" not in line:
                commands.append(" ".join(line.split()))
    return commands


def output_file(command):
    args = shlex.split(command)
    assert "--output-file" in args, f"the README command writes no --output-file: {command}"
    return args[args.index("--output-file") + 1]


def first_row(r, where):
    """The time of the first row where `where` holds."""
    assert np.any(where), "never"
    return float(r["time"][np.argmax(where)])


def check_cone_default(r):
    t_slip = cone_lock(fmu_defaults(CONE_FMU))["t_slip"]
    assert f"locks at {t_slip:.4f} s" in README.read_text()
    assert len(r["time"]) == 401 and r["time"][-1] == pytest.approx(0.4)
    assert not r["locked"][r["time"] < t_slip].any() and r["locked"][r["time"] > t_slip].all()


def check_cone_n300(r):
    t_slip = cone_lock(dict(fmu_defaults(CONE_FMU), N=300.0, J_F=0.05))["t_slip"]
    assert f"locks at {t_slip:.4f} s" in README.read_text()
    assert not r["locked"][r["time"] < t_slip].any() and r["locked"][r["time"] > t_slip].all()


def check_cone_torques(r):
    # No torque on F, 20 N.m on B: the angular momentum grows at 20 N.m (cone.md section 8).
    p = dict(fmu_defaults(CONE_FMU), J_B=0.1, w_F_start=0.0)
    momentum = p["J_B"] * r["w_B"] + p["J_F"] * r["w_F"]
    expected = p["J_B"] * p["w_B_start"] + 20.0 * r["time"]
    assert np.allclose(momentum, expected, rtol=1e-9, atol=1e-9)
    assert len(r["time"]) == 1001 and r["F_N"][-1] == 400.0 and r["locked"][-1]


def check_cone_table(r):
    # Slipping rows: mu_kinetic = tau_K / (F_N r_eff), linear in |w| from 0.3 at 0 to 0.2 at
    # 200 rad/s.
    p = fmu_defaults(CONE_FMU)
    slip = ~r["locked"]
    mu = r["tau_K"][slip] / (r["F_N"][slip] * r_eff(p["d_o"], p["d_i"], p["alpha"]))
    assert np.allclose(mu, 0.3 - 0.1 * np.abs(r["w"][slip]) / 200.0, rtol=1e-12, atol=0)
    assert slip.sum() > 10 and np.ptp(mu) > 0.01


def check_dog_default(r):
    assert len(r["time"]) == 101 and r["engaged"].all() and r["locked"].all()


def check_dog_friction(r):
    # f = (x_S - g - z) / (h - z) = 0.5 of T_max = 1000 N.m slips J_R = J_H = 1 together from
    # w_R_start (the default) to 0 in J_red w / (f T_max) (dog.md section 4).
    p = fmu_defaults(DOG_FMU)
    f = (0.0095 - p["ring_hub_backlash"] - p["overlap_length_threshold"]) / (
        p["tooth_height"] - p["overlap_length_threshold"])
    t_lock = 0.5 * p["w_R_start"] / (f * p["T_max_const"])
    row = math.ceil(t_lock / 1e-3) * 1e-3
    assert f"locked from the {row:.3f} s row" in README.read_text()
    assert (r["mode"][r["time"] < t_lock] == -1).all()
    assert first_row(r, r["locked"]) == pytest.approx(row)


def check_dog_backlash(r):
    # What the README says of the run: held at the teeth (mode 1) from 4 ms, engaged (mode 2)
    # from the 64 ms row (the physics of this case: test_dog_dynamic.py).
    held, engaged = first_row(r, r["mode"] == 1), first_row(r, r["mode"] == 2)
    assert f"mode 1) from {held * 1e3:.0f} ms" in README.read_text()
    assert f"engaged from the {engaged * 1e3:.0f} ms row" in README.read_text()
    assert (r["mode"][(r["time"] >= held) & (r["time"] < engaged - 2e-3)] == 1).all()


CHECKS = {
    "out/cone.csv": check_cone_default,
    "out/cone_N300.csv": check_cone_n300,
    "out/cone_torques.csv": check_cone_torques,
    "out/cone_table.csv": check_cone_table,
    "out/dog.csv": check_dog_default,
    "out/dog_friction.csv": check_dog_friction,
    "out/dog_backlash.csv": check_dog_backlash,
}


@pytest.mark.parametrize("fmu", [CONE_FMU, DOG_FMU])
def test_readme_and_documentation_list_every_enumeration_with_its_values(fmu):
    """fmpy's command line takes enumerations as integers: README.md's table and the FMU's
    documentation page give the value of every item, as the model description numbers them."""
    readme = README.read_text()
    with zipfile.ZipFile(fmu) as z:
        page = z.read("documentation/index.html").decode()
    md = fmpy.read_model_description(str(fmu))
    enumerations = [v for v in md.modelVariables if v.type == "Enumeration"]
    assert len(enumerations) >= 6
    for v in enumerations:
        values = ", ".join(f"{i} = {item.name}" for i, item in enumerate(v.declaredType.items, 1))
        assert [int(item.value) for item in v.declaredType.items] == list(range(1, len(v.declaredType.items) + 1))
        assert f"| {fmu.stem} | `{v.name}` | {values} |" in readme, v.name
        row = re.search(rf"<tr><td><code>{v.name}</code></td>.*?</tr>", page)
        assert row and f"<br>{values}</td>" in row.group(0), v.name


def test_every_readme_command_has_a_check():
    assert sorted(output_file(c) for c in readme_commands()) == sorted(CHECKS)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory, cone_fmu_path, dog_fmu_path):
    folder = tmp_path_factory.mktemp("readme")
    for name in ("fmu", "examples"):
        (folder / name).symlink_to(ROOT / name)
    (folder / "out").mkdir()
    return folder


@pytest.mark.parametrize("command", readme_commands())
def test_readme_command(workdir, command):
    args = shlex.split(command)
    proc = subprocess.run([str(FMPY), *args[1:]], cwd=workdir, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "Warning" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    out = output_file(command)
    CHECKS[out](read_result(workdir / out))
