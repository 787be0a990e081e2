"""fmu/Cone.fmu and fmu/Dog.fmu pass fmpy's validation and fmutool's checks, and have the
expected zip layout.

Each checker is also run on a deliberately broken copy of each FMU, to show that the way its
result is read here does detect problems (the tests cannot pass by not looking).
"""

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

VENV_BIN = Path(sys.executable).parent
FMUTOOL = VENV_BIN / "fmutool"
FMPY_CLI = VENV_BIN / "fmpy"

# modelIdentifier -> an output whose variability the broken copy makes illegal
FMUS = {"Cone": "w_B", "Dog": "w_R"}


@pytest.fixture(params=sorted(FMUS))
def fmu(request):
    """(modelIdentifier, path) of each packed FMU."""
    return request.param, request.getfixturevalue(f"{request.param.lower()}_fmu_path")


def run_fmutool_check(fmu):
    """Run `fmutool -input FMU -check`; returns (exit code, output lines, problem lines)."""
    proc = subprocess.run(
        [str(FMUTOOL), "-input", str(fmu), "-check"], capture_output=True, text=True
    )
    lines = (proc.stdout + proc.stderr).splitlines()
    # fmutool prefixes each message with its level, e.g. "ERROR    | ..." or "WARNING  | ..."
    problems = [line for line in lines if re.match(r"\s*(ERROR|WARNING|CRITICAL)\b", line)]
    return proc.returncode, lines, problems


def broken_copy(fmu, tmp_path):
    """A copy of the FMU whose model description gives an output variability="fixed" (illegal)."""
    identifier, path = fmu
    output = re.compile(
        rf'(<ScalarVariable name="{FMUS[identifier]}" [^>]*causality="output" variability=)"continuous"'
    )
    out = tmp_path / f"Broken{identifier}.fmu"
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == "modelDescription.xml":
                text, count = output.subn(r'\1"fixed"', data.decode("utf-8"))
                assert count == 1 and 'variability="fixed"' in text
                data = text.encode("utf-8")
            dst.writestr(info, data)
    return out


def test_fmpy_validate_fmu_reports_no_problems(fmu):
    problems = validate_fmu(str(fmu[1]))
    assert problems == [], "\n".join(problems)


def test_fmpy_validate_cli(fmu):
    proc = subprocess.run(
        [str(FMPY_CLI), "validate", str(fmu[1])], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "No problems found." in proc.stdout, proc.stdout + proc.stderr


def test_fmpy_validation_detects_a_broken_fmu(fmu, tmp_path):
    assert validate_fmu(str(broken_copy(fmu, tmp_path))) != []


def test_fmutool_check_passes(fmu):
    code, lines, problems = run_fmutool_check(fmu[1])
    output = "\n".join(lines)
    assert code == 0, f"fmutool exit code {code}\n{output}"
    assert problems == [], output
    assert any("This FMU seems to be compliant with FMI-2.0." in line for line in lines), output
    assert any("No semantic error" in line for line in lines), output


def test_fmutool_check_detects_a_broken_fmu(fmu, tmp_path):
    code, lines, problems = run_fmutool_check(broken_copy(fmu, tmp_path))
    assert code != 0 and problems, "\n".join(lines)
    assert not any("No semantic error" in line for line in lines)


def test_zip_layout(fmu):
    identifier, path = fmu
    with zipfile.ZipFile(path) as z:
        assert z.testzip() is None
        names = z.namelist()
        md_xml = z.read("modelDescription.xml")
        html = z.read("documentation/index.html")
    for name in names:
        assert "\\" not in name, f"backslash in zip entry name {name!r}"
        assert not name.startswith("/") and ".." not in name.split("/"), f"bad zip entry {name!r}"
    assert len(names) == len(set(names)), "duplicate zip entries"
    for required in ("modelDescription.xml", f"binaries/linux64/{identifier}.so", "documentation/index.html"):
        assert required in names, f"{required} missing; entries: {names}"
    # the binary's name is the modelIdentifier of the co-simulation interface
    cs = ET.fromstring(md_xml).find("CoSimulation")
    assert cs is not None and cs.get("modelIdentifier") == identifier
    assert html.lstrip().lower().startswith((b"<!doctype html", b"<html"))
