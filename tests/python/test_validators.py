"""fmu/Cone.fmu passes fmpy's validation and fmutool's checks, and has the expected zip layout.

Each checker is also run on a deliberately broken copy, to show that the way its result is read
here does detect problems (the tests cannot pass by not looking).
"""

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmpy.validation import validate_fmu

VENV_BIN = Path(sys.executable).parent
FMUTOOL = VENV_BIN / "fmutool"
FMPY_CLI = VENV_BIN / "fmpy"


def run_fmutool_check(fmu):
    """Run `fmutool -input FMU -check`; returns (exit code, output lines, problem lines)."""
    proc = subprocess.run(
        [str(FMUTOOL), "-input", str(fmu), "-check"], capture_output=True, text=True, timeout=120
    )
    lines = (proc.stdout + proc.stderr).splitlines()
    # fmutool prefixes each message with its level, e.g. "ERROR    | ..." or "WARNING  | ..."
    problems = [line for line in lines if re.match(r"\s*(ERROR|WARNING|CRITICAL)\b", line)]
    return proc.returncode, lines, problems


def broken_copy(fmu, tmp_path):
    """A copy of the FMU whose model description gives an output variability="fixed" (illegal)."""
    out = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == "modelDescription.xml":
                text = data.decode("utf-8")
                text = text.replace(
                    'name="w_B" valueReference="5" description="Speed of the drive shaft B" '
                    'causality="output" variability="continuous"',
                    'name="w_B" valueReference="5" description="Speed of the drive shaft B" '
                    'causality="output" variability="fixed"',
                )
                assert 'variability="fixed"' in text
                data = text.encode("utf-8")
            dst.writestr(info, data)
    return out


def test_fmpy_validate_fmu_reports_no_problems(cone_fmu_path):
    problems = validate_fmu(str(cone_fmu_path))
    assert problems == [], "\n".join(problems)


def test_fmpy_validate_cli(cone_fmu_path):
    proc = subprocess.run(
        [str(FMPY_CLI), "validate", str(cone_fmu_path)], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "No problems found." in proc.stdout, proc.stdout + proc.stderr


def test_fmpy_validation_detects_a_broken_fmu(cone_fmu_path, tmp_path):
    assert validate_fmu(str(broken_copy(cone_fmu_path, tmp_path))) != []


def test_fmutool_check_passes(cone_fmu_path):
    code, lines, problems = run_fmutool_check(cone_fmu_path)
    output = "\n".join(lines)
    assert code == 0, f"fmutool exit code {code}\n{output}"
    assert problems == [], output
    assert any("This FMU seems to be compliant with FMI-2.0." in line for line in lines), output
    assert any("No semantic error" in line for line in lines), output


def test_fmutool_check_detects_a_broken_fmu(cone_fmu_path, tmp_path):
    code, lines, problems = run_fmutool_check(broken_copy(cone_fmu_path, tmp_path))
    assert code != 0 and problems, "\n".join(lines)
    assert not any("No semantic error" in line for line in lines)


def test_zip_layout(cone_fmu_path):
    with zipfile.ZipFile(cone_fmu_path) as z:
        assert z.testzip() is None
        names = z.namelist()
        md_xml = z.read("modelDescription.xml")
        html = z.read("documentation/index.html")
    for name in names:
        assert "\\" not in name, f"backslash in zip entry name {name!r}"
        assert not name.startswith("/") and ".." not in name.split("/"), f"bad zip entry {name!r}"
    assert len(names) == len(set(names)), "duplicate zip entries"
    for required in ("modelDescription.xml", "binaries/linux64/Cone.so", "documentation/index.html"):
        assert required in names, f"{required} missing; entries: {names}"
    # the binary's name is the modelIdentifier of the co-simulation interface
    cs = ET.fromstring(md_xml).find("CoSimulation")
    assert cs is not None and cs.get("modelIdentifier") == "Cone"
    assert html.lstrip().lower().startswith((b"<!doctype html", b"<html"))

