"""Every `fmpy simulate` line of README.md, run as written, and checked against what its comment
says (the scenario commands are tests/python/test_scenarios.py's).

The commands run from a temporary folder laid out like the repository (fmu/ and examples/
linked, an empty out/), with the venv's fmpy, so that the repository's out/ is left alone.
Each command must exit 0, print no warning and write its output file; each output file has its
check (given the result and the command), from the closed forms in conftest.py or from the
README's own words (a command without a check fails, so a new README command needs one).
"""

import math
import re
from pathlib import Path
import shlex
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest

from conftest import CONE_FMU, DOG_FMU, ROOT, cone_lock, fmu_defaults, r_eff, slip_zero_time
import scenarios  # scripts/scenarios.py (conftest.py puts scripts/ on sys.path)

README = ROOT / "README.md"
# The venv's fmpy, beside the interpreter that runs the tests.
FMPY = Path(sys.executable).parent / "fmpy"


def readme_commands():
    """The `fmpy simulate` commands of README.md's sh blocks, continuation lines joined and
    comments dropped as sh does, in README order, without the scenario commands (those are
    tests/python/test_scenarios.py's)."""
    theirs = {scenarios.command(name) for name in scenarios.names()}
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", README.read_text(), re.S):
        for line in block.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            command = shlex.join(words)
            if words[:2] == ["fmpy", "simulate"] and " ".join(line.split()) not in theirs:
                commands.append(command)
    return commands


def start_values(command):
    """The --start-values of a command as {name: text}."""
    args = shlex.split(command)
    i = args.index("--start-values") + 1
    pairs = []
    while i < len(args) and not args[i].startswith("--"):
        pairs.append(args[i])
        i += 1
    return dict(zip(pairs[::2], pairs[1::2]))


def output_file(command):
    args = shlex.split(command)
    assert "--output-file" in args, f"the README command writes no --output-file: {command}"
    return args[args.index("--output-file") + 1]


def first_row(r, where):
    """The time of the first row where `where` holds."""
    assert np.any(where), "never"
    return float(r["time"][np.argmax(where)])


def check_cone_default(r, _command):
    t_slip = cone_lock(fmu_defaults(CONE_FMU))["t_slip"]
    assert f"locks at {t_slip:.4f} s" in README.read_text()
    assert len(r["time"]) == 401 and r["time"][-1] == pytest.approx(0.4)
    assert not r["locked"][r["time"] < t_slip].any() and r["locked"][r["time"] > t_slip].all()


def check_cone_n300(r, _command):
    t_slip = cone_lock(dict(fmu_defaults(CONE_FMU), N=300.0, J_F=0.05))["t_slip"]
    assert f"locks at {t_slip:.4f} s" in README.read_text()
    assert not r["locked"][r["time"] < t_slip].any() and r["locked"][r["time"] > t_slip].all()


def check_cone_torques(r, _command):
    # No torque on F, 20 N.m on B: the angular momentum grows at 20 N.m (docs/design/cone.md section 8).
    p = dict(fmu_defaults(CONE_FMU), J_B=0.1, w_F_start=0.0)
    momentum = p["J_B"] * r["w_B"] + p["J_F"] * r["w_F"]
    expected = p["J_B"] * p["w_B_start"] + 20.0 * r["time"]
    assert np.allclose(momentum, expected, rtol=1e-9, atol=1e-9)
    assert len(r["time"]) == 1001 and r["F_N"][-1] == 400.0 and r["locked"][-1]


def check_cone_table(r, _command):
    # Slipping rows: mu_kinetic = tau_K / (F_N r_eff), linear in |w| from 0.3 at 0 to 0.2 at
    # 200 rad/s.
    p = fmu_defaults(CONE_FMU)
    slip = ~r["locked"]
    mu = r["tau_K"][slip] / (r["F_N"][slip] * r_eff(p["d_o"], p["d_i"], p["alpha"]))
    assert np.allclose(mu, 0.3 - 0.1 * np.abs(r["w"][slip]) / 200.0, rtol=1e-12, atol=0)
    assert slip.sum() > 10 and np.ptp(mu) > 0.01


def check_dog_default(r, _command):
    assert len(r["time"]) == 101 and r["engaged"].all() and r["locked"].all()


def check_dog_friction(r, command):
    # The torque limit f T_max with the lever f = (x_S - g - z) / (h - z) (docs/design/dog.md section 3)
    # slips the shafts together at a constant rate: the slip w_R - w_H falls linearly to 0 in
    # J_red (w_R0 - w_H0) / (f T_max).
    p = dict(fmu_defaults(DOG_FMU), **{k: float(v) for k, v in start_values(command).items()})
    f = (p["x_S"] - p["ring_hub_backlash"] - p["overlap_length_threshold"]) / (
        p["tooth_height"] - p["overlap_length_threshold"])
    j_red = p["J_R"] * p["J_H"] / (p["J_R"] + p["J_H"])
    t_lock = j_red * (p["w_R_start"] - p["w_H_start"]) / (f * p["T_max_const"])
    assert 0 < f < 1
    assert slip_zero_time(r["time"], r["w"]) == pytest.approx(t_lock, rel=1e-9)
    row = math.ceil(t_lock / 1e-3) * 1e-3
    assert f"locked from the {row:.3f} s row" in README.read_text()
    assert (r["mode"][r["time"] < t_lock] == -1).all()
    assert first_row(r, r["locked"]) == pytest.approx(row)


def check_dog_backlash(r, _command):
    # What the README says of the run: held at the teeth (mode 1) from 4 ms, engaged (mode 2)
    # from the 64 ms row (the physics of this case: test_dog_dynamic.py).
    held, engaged = first_row(r, r["mode"] == 1), first_row(r, r["mode"] == 2)
    assert f"mode 1) from {held * 1e3:.0f} ms" in README.read_text()
    assert f"engaged from the {engaged * 1e3:.0f} ms row" in README.read_text()
    assert (r["mode"][(r["time"] >= held) & (r["time"] < engaged - 2e-3)] == 1).all()


def check_cone_no_stop(r, _command):
    # The massless linkage with viscous friction b = translational_viscous_coefficient moves at
    # F_S / b (docs/design/cone.md section 7); without the back stop nothing holds it at 0.
    b = fmu_defaults(CONE_FMU)["translational_viscous_coefficient"]
    assert r["X"][-1] == pytest.approx(-100.0 / b * 0.1, rel=1e-9)
    assert f"X = {r['X'][-1] * 1e3:.0f} mm at 0.1 s" in README.read_text()


def check_cone_model_exchange(r, _command):
    """The default engagement in Model Exchange with CVode at rtol 1e-10: the located root at the
    closed form's lock time (to 1e-9 s: about 100 ulp of CVode's root location), the energy
    to 1e-7 relative (tests/python/test_model_exchange.py, "Tolerances")."""
    closed = cone_lock(fmu_defaults(CONE_FMU))
    k = int(np.argmax(r["locked"]))
    assert r["locked"][k] and abs(r["time"][k] - closed["t_slip"]) < 1e-9, r["time"][k]
    assert f"locks at {closed['t_slip']:.8f} s" in README.read_text()
    assert r["E_loss"][-1] == pytest.approx(closed["E_loss"], rel=1e-7)
    assert f"E_loss {closed['E_loss']:.4f} J" in README.read_text()


def check_dog_backlash_model_exchange(r, _command):
    """The tooth impact D1 (test_dog_dynamic.py) in Model Exchange with CVode at rtol 1e-12:
    in the free play after the contact dphi = b + w_out (t - t_out); the closed form's
    contact time and restitution to CVode's accuracy (measured: 5e-15 s and 2e-10)."""
    b = math.radians(5.0)
    after = r["time"] > 1e-4
    w_out = float(r["w"][-1])
    assert np.allclose(r["w"][after], w_out, rtol=0, atol=1e-9), "free play after the contact"
    t_out = float(r["time"][-1] - (r["dphi"][-1] - b) / w_out)
    assert t_out == pytest.approx(7.198710668e-5, abs=1e-12)
    assert -w_out / 10.0 == pytest.approx(0.588190793, abs=1e-8)
    assert (f"after {t_out * 1e5:.4f}e-5 s at -{-w_out / 10.0:.6f} times that speed"
            in " ".join(README.read_text().replace("#", " ").split()))


CHECKS = {
    "out/cone.csv": check_cone_default,
    "out/cone_me.csv": check_cone_model_exchange,
    "out/cone_N300.csv": check_cone_n300,
    "out/cone_torques.csv": check_cone_torques,
    "out/cone_table.csv": check_cone_table,
    "out/cone_no_stop.csv": check_cone_no_stop,
    "out/dog.csv": check_dog_default,
    "out/dog_friction.csv": check_dog_friction,
    "out/dog_backlash.csv": check_dog_backlash,
    "out/dog_backlash_me.csv": check_dog_backlash_model_exchange,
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
    proc = subprocess.run([str(FMPY), *args[1:]], cwd=workdir, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "Warning" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    out = output_file(command)
    CHECKS[out](scenarios.read_result(workdir / out), command)
