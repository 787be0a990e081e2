"""The scenarios in each FMU's documentation/index.html: every scenario of the library is
there with its plot and its input file, and the command the page shows, run in a folder that
holds only the FMU and that input file (as a user who has nothing but the FMU would), gives the
same result as the README's command.
"""

import html
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
import scenarios  # scripts/scenarios.py (conftest.py puts scripts/ on sys.path)


def documentation(fmu):
    with zipfile.ZipFile(fmu) as z:
        return z.read("documentation/index.html").decode(), set(z.namelist())


@pytest.mark.parametrize("name", scenarios.names())
def test_the_documentation_command_runs_the_scenario(name, tmp_path):
    scenario = scenarios.load(name)
    fmu = ROOT / scenarios.fmu_path(scenario)
    page, members = documentation(fmu)
    assert f"documentation/scenarios/{name}.png" in members
    assert f"documentation/scenarios/{name}.csv" in members
    assert html.escape(scenario["title"], quote=False) in page

    # The command of this scenario: the <pre> that names its input file, wrapped into lines
    # joined by " \\"; run by sh as it stands, as a user pastes it.
    commands = [html.unescape(c) for c in re.findall(r"<pre>(fmpy simulate .*?)</pre>", page, re.S)]
    mine = [c for c in commands if f"--input-file {name}.csv" in c]
    assert len(mine) == 1, commands
    shutil.copy(fmu, tmp_path / fmu.name)
    with zipfile.ZipFile(fmu) as z:
        (tmp_path / f"{name}.csv").write_bytes(z.read(f"documentation/scenarios/{name}.csv"))
    # The venv's fmpy first on PATH, as scenarios.run has it.
    env = dict(os.environ, PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    done = subprocess.run(["sh", "-c", mine[0]], cwd=tmp_path, capture_output=True, text=True,
                          env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    from_page = scenarios.read_result(tmp_path / f"{name}_result.csv")

    # The README's command, in a folder laid out as the repository (so that nothing is written
    # into the repository's out/).
    repo = tmp_path / "repo"
    repo.mkdir()
    for folder in ("fmu", "scenarios"):
        (repo / folder).symlink_to(ROOT / folder)
    readme_result, _ = scenarios.run(name, cwd=repo)
    from_readme = scenarios.read_result(readme_result)
    assert from_page.keys() == from_readme.keys()
    for column in from_readme:
        np.testing.assert_array_equal(from_page[column], from_readme[column], err_msg=column)
