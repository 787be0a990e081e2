"""The packed binaries of every platform (README "Platforms"): what they export, import and
need, and the proof under emulation that the win64 DLL computes what the linux64 library does.

- linux64: no dynamic symbol version above GLIBC_2.17 (the manylinux2014 floor), no library
  outside glibc, exactly the 44 functions of fmi2Functions.h exported.
- win64: the same 44 exports and nothing else, imports only from DLLs that every Windows 10
  has (no MinGW runtime DLL).
- One C importer of ours (tests/importer/run.c), built with gcc for linux64 and with mingw-w64
  for win64 and run by wine, drives both FMUs in every configuration below; its outputs at every
  communication point, printed as the bits of each IEEE 754 double, must be identical. A state
  serialized on linux64 must restore on win64 and continue identically.
- The panic boundary on the libraries as built for packing (zig's unwinder on linux64, SEH under
  wine on win64): `scripts/build --panic-test` builds them with a Cone that panics on demand.

mingw-w64 and wine come from `scripts/setup win64 --test` (scripts/test runs it): missing, the
tests fail. The wine prefix is kept in target/wineprefix (about 700 MB, made once).

"""

import bisect
import json
import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from conftest import MODELS, ROOT
from test_cone_configurations import BALANCE_RUNS as CONE_RUNS
from test_dog_acceptance import BALANCE_RUNS as DOG_RUNS

IMPORTER = ROOT / "tests" / "importer" / "run.c"
PRNG_STAND_IN = ROOT / "tests" / "importer" / "bcryptprimitives.c"
PANIC_TEST = ROOT / "target" / "panic-test"
WINE_PREFIX = ROOT / "target" / "wineprefix"
EXTENSION = {"linux64": "so", "win64": "dll"}

# The DLLs a Windows 10 installation always has; the DLL may import from these only.
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll", "ntdll.dll", "msvcrt.dll", "advapi32.dll", "userenv.dll", "ws2_32.dll",
    "bcryptprimitives.dll", "api-ms-win-core-synch-l1-2-0.dll",
}
# glibc's own libraries: the linux64 library may need these only.
GLIBC_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "ld-linux-x86-64.so.2"}


def tool(name):
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"{name} not found: scripts/setup --test installs it (scripts/test runs it)")
    return path


def run(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, **kwargs)


@pytest.fixture(scope="session")
def headers():
    """The folder of the official FMI 2.0 headers, which ship with the fmi-sys crate."""
    meta = json.loads(run(["cargo", "metadata", "--format-version", "1", "--locked"], cwd=ROOT,
                          check=True).stdout)
    (fmi_sys,) = [p for p in meta["packages"] if p["name"] == "fmi-sys"]
    return Path(fmi_sys["manifest_path"]).parent / "fmi-standard2" / "headers"


@pytest.fixture(scope="session")
def header_functions(headers):
    """The 44 functions fmi2Functions.h declares (FMI2_Export fmi2XxxTYPE fmi2Xxx;)."""
    text = (headers / "fmi2Functions.h").read_text()
    names = re.findall(r"^\s*FMI2_Export\s+(fmi2\w+)TYPE\s+(fmi2\w+);", text, re.M)
    functions = sorted(name for typedef, name in names if typedef == name)
    assert len(functions) == 44, functions
    return functions


class Fmu:
    """A packed FMU extracted into a folder: its model description and binaries."""

    def __init__(self, path, folder):
        self.path = path
        with zipfile.ZipFile(path) as z:
            z.extractall(folder)
        self.folder = folder
        self.md = fmpy.read_model_description(str(path))
        self.id = self.md.coSimulation.modelIdentifier
        self.variables = {v.name: v for v in self.md.modelVariables}

    def binary(self, platform):
        path = self.folder / "binaries" / platform / f"{self.id}.{EXTENSION[platform]}"
        assert path.is_file(), f"{self.path.name} has no {platform} binary: run scripts/build"
        return path

    def outputs(self):
        return [v for v in self.md.modelVariables if v.causality == "output"]


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fmus")
    return {name: Fmu(ROOT / "fmu" / f"{name}.fmu", folder / name) for name in MODELS}


@pytest.mark.parametrize("name", MODELS)
def test_both_platforms_are_packed(fmus, name):
    assert sorted(fmpy.supported_platforms(str(fmus[name].path))) == ["linux64", "win64"]
    info = run([str(ROOT / ".venv" / "bin" / "fmpy"), "info", str(fmus[name].path)], check=True)
    assert re.search(r"^\s*Platforms\s+linux64, win64\s*$", info.stdout, re.M), info.stdout


# ---------------------------------------------------------------------------------------------
# What the binaries export, import and need

def glibc_versions(library):
    """The GLIBC_x.y versions of the dynamic symbols of `library` (objdump -T), sorted."""
    out = run(["objdump", "-T", str(library)], check=True).stdout
    versions = set(re.findall(r"GLIBC_(\d+(?:\.\d+)+)", out))
    return sorted(versions, key=lambda v: tuple(int(x) for x in v.split(".")))


@pytest.mark.parametrize("name", MODELS)
def test_linux64_loads_on_glibc_2_17(fmus, name, header_functions):
    so = fmus[name].binary("linux64")
    versions = glibc_versions(so)
    assert versions, "objdump found the versioned glibc symbols"
    assert tuple(int(x) for x in versions[-1].split(".")) <= (2, 17), versions
    dynamic = run(["readelf", "-d", str(so)], check=True).stdout
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", dynamic))
    assert needed and needed <= GLIBC_LIBRARIES, needed  # no libgcc_s: zig links its unwinder
    nm = run(["nm", "-D", "--defined-only", str(so)], check=True).stdout
    exported = sorted(line.split()[-1].split("@")[0] for line in nm.splitlines() if line.strip())
    assert exported == header_functions


def pe_table(dll):
    return run([tool("x86_64-w64-mingw32-objdump"), "-p", str(dll)], check=True).stdout


@pytest.mark.parametrize("name", MODELS)
def test_win64_exports_the_fmi2_functions_and_imports_only_windows_dlls(fmus, name, header_functions):
    table = pe_table(fmus[name].binary("win64"))
    names = table.split("[Ordinal/Name Pointer] Table", 1)[1].split("\n\n", 1)[0]
    exported = sorted(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)$", names, re.M))
    assert exported == header_functions
    imported = {dll.lower() for dll in re.findall(r"^\s*DLL Name: (\S+)$", table, re.M)}
    assert "kernel32.dll" in imported and imported <= WINDOWS_SYSTEM_DLLS, imported


# ---------------------------------------------------------------------------------------------
# The same C importer on linux64 and under wine

class Importer:
    """tests/importer/run.c built for one platform; `command(library)` runs it on a library."""

    def __init__(self, platform, folder, headers, prefix=None):
        self.platform = platform
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        flags = ["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"]
        if platform == "linux64":
            self.exe = folder / "run"
            run([tool("gcc"), *flags, "-I", str(headers), "-o", str(self.exe), str(IMPORTER), "-ldl"],
                check=True)
            self.env = None
        else:
            mingw = tool("x86_64-w64-mingw32-gcc")
            self.exe = folder / "run.exe"
            run([mingw, *flags, "-I", str(headers), "-o", str(self.exe), str(IMPORTER)], check=True)
            # The loader looks for the DLL's imports in the importer's folder first.
            run([mingw, *flags, "-shared", "-o", str(folder / "bcryptprimitives.dll"),
                 str(PRNG_STAND_IN), "-ladvapi32"], check=True)
            # The tests' own prefix; no Mono or Gecko installers (nothing here needs them).
            self.env = dict(os.environ, WINEPREFIX=str(prefix), WINEDEBUG="-all",
                            WINEDLLOVERRIDES="mscoree,mshtml=")

    def command(self, library, args):
        """Runs the importer on `library` with `args`; returns (exit code, stdout, stderr).
        Under wine, the library is copied beside the importer and file arguments must be plain
        names in the importer's folder (wine's programs see Windows paths)."""
        if self.platform == "linux64":
            p = run([str(self.exe), str(library), *args], cwd=self.folder)
            return p.returncode, p.stdout, p.stderr
        dll = self.folder / library.name
        if not dll.exists() or dll.read_bytes() != library.read_bytes():
            shutil.copyfile(library, dll)
        p = run([tool("wine"), self.exe.name, dll.name, *args], cwd=self.folder, env=self.env)
        return p.returncode, p.stdout.replace("\r\n", "\n"), p.stderr


@pytest.fixture(scope="session")
def importers(tmp_path_factory, headers):
    folder = tmp_path_factory.mktemp("importers")
    tool("wine")
    return {
        "linux64": Importer("linux64", folder / "linux64", headers),
        "win64": Importer("win64", folder / "win64", headers, prefix=WINE_PREFIX),
    }


def input_value(rows, times, name, t):
    """The value of input `name` at t in the rows [(time, {name: value})] of the Python tests
    (`times`: their times, on the communication grid wherever a time repeats): linear between
    rows, the later row where a time repeats (an input event), held before the first row and
    after the last, 0 for an input the rows do not name (as the tests' input tables have it;
    every scenario's input.csv names every input). The platforms get the same inputs; how
    close they are to fmpy's reading of the table does not matter here."""
    i = max(bisect.bisect_right(times, t) - 1, 0)
    if times[i] >= t or i == len(rows) - 1:
        return rows[i][1].get(name, 0.0)
    (t0, a), (t1, b) = rows[i], rows[i + 1]
    return a.get(name, 0.0) + (b.get(name, 0.0) - a.get(name, 0.0)) * (t - t0) / (t1 - t0)


class Case:
    """One run: start values, input rows, stop time and communication step."""

    def __init__(self, fmu, start, rows, stop, step):
        self.fmu, self.start, self.rows, self.stop, self.step = fmu, start, rows, stop, step

    def arguments(self, fmus, folder):
        """The importer's arguments; writes the input file into `folder`."""
        fmu = fmus[self.fmu]
        args = ["--stop", repr(self.stop), "--step", repr(self.step)]
        for name, value in self.start.items():
            v = fmu.variables[name]
            flag = {"Real": "-r", "Integer": "-i", "Enumeration": "-i", "Boolean": "-b"}[v.type]
            text = float(value).hex() if v.type == "Real" else str(int(value))
            args += [flag, f"{v.valueReference}={text}"]
        inputs = [v for v in fmu.md.modelVariables if v.causality == "input"]
        assert all(v.type == "Real" for v in inputs)
        lines = []
        times = [r[0] for r in self.rows]
        for k in range(int(round(self.stop / self.step))):
            for v in inputs:
                value = float(input_value(self.rows, times, v.name, k * self.step))
                lines.append(f"{k} {v.valueReference} {value.hex()}")
        (folder / f"{self.fmu}.inputs").write_text("\n".join(lines) + "\n")
        args += ["--inputs", f"{self.fmu}.inputs"]
        for v in fmu.outputs():
            args += [{"Real": "-R", "Integer": "-I", "Boolean": "-B"}[v.type], str(v.valueReference)]
        return args


def scenario_case(name):
    """A scenario of scenarios/ as a Case: its start values, its input.csv, stop and interval."""
    folder = ROOT / "scenarios" / name
    spec = json.loads((folder / "scenario.json").read_text())
    table = np.genfromtxt(folder / "input.csv", delimiter=",", names=True)
    rows = [(float(r["time"]), {n: float(r[n]) for n in table.dtype.names if n != "time"})
            for r in table]
    return Case(spec["fmu"], spec["start_values"], rows, spec["stop_time"], spec["output_interval"])


CASES = {
    # the Cone: every friction model, both linkage modes, slipping, locking and unlocking
    **{f"cone {name}": Case("Cone", params, rows, stop, 1e-3)
       for name, (params, rows, stop) in CONE_RUNS.items()},
    # the Dog: TwoMode, the friction approximation with the signal and the port, thermal
    **{f"dog {name}": Case("Dog", params, rows, stop, 1e-3)
       for name, (params, rows, stop, _) in DOG_RUNS.items()},
    # the scenarios: the synchronizer, heating, the modal shift and the backlash rattle
    **{f"scenario {name}": scenario_case(name)
       for name in ("synchronizer", "heating", "dog_shift", "rattle")},
    # the backlash model through the conserving port
    "dog backlash port": Case("Dog", dict(
        torque_transmission_model=3, shift_linkage_model=2, w_R_start=100.0, w_H_start=110.0,
        delta_phi_start=0.35), [(0.0, dict(tau_R=5.0, tau_H=-3.0, F_S=100.0)),
                                (0.3, dict(tau_R=5.0, tau_H=-3.0, F_S=100.0)),
                                (0.3, dict(tau_R=5.0, tau_H=30.0, F_S=-150.0))], 0.6, 1e-3),
}


def parse(stdout):
    """The importer's rows as lists of strings (the time's bits first)."""
    return [line.split() for line in stdout.splitlines()]


def run_case(importer, fmus, case, library=None, extra=()):
    fmu = fmus[case.fmu]
    library = library or fmu.binary(importer.platform)
    args = [fmu.md.guid, *case.arguments(fmus, importer.folder), *extra]
    code, out, err = importer.command(library, args)
    assert code == 0, f"{importer.platform}: exit {code}\n{out[-2000:]}\n{err[-2000:]}"
    return parse(out)


def varies(rows, column):
    return len({r[column] for r in rows}) > 1


@pytest.mark.parametrize("name", list(CASES))
def test_win64_under_wine_computes_what_linux64_does(fmus, importers, name):
    case = CASES[name]
    linux = run_case(importers["linux64"], fmus, case)
    windows = run_case(importers["win64"], fmus, case)
    outputs = [v.name for v in fmus[case.fmu].outputs()]
    assert len(linux) == int(round(case.stop / case.step)) + 1
    # the run does something: its mode changes (an event) and its speeds move
    mode = 1 + outputs.index("mode")
    assert varies(linux, mode) and varies(linux, 1 + outputs.index("w")), name
    for k, (a, b) in enumerate(zip(linux, windows)):
        assert a == b, (
            f"{name}: first difference at row {k} (t = {k * case.step:g} s): "
            + ", ".join(f"{n}: {x} != {y}" for n, x, y in zip(["time"] + outputs, a, b) if x != y))
    assert len(linux) == len(windows)


STATE_CASES = ["cone ConservingPort", "cone TemperatureVelocityDependent", "dog friction_port",
               "dog backlash port", "scenario dog_shift"]


@pytest.mark.parametrize("name", STATE_CASES)
def test_a_state_saved_on_linux64_restores_on_win64(fmus, importers, name):
    """fmi2SerializeFMUstate on linux64 at mid-run, fmi2DeSerializeFMUstate and fmi2SetFMUstate
    on win64: the run continues exactly as the uninterrupted linux64 run."""
    case = CASES[name]
    k_save = int(round(case.stop / case.step)) // 2
    t_save = repr(k_save * case.step)
    linux, windows = importers["linux64"], importers["win64"]
    for folder in (linux.folder, windows.folder):
        (folder / "state.bin").unlink(missing_ok=True)
    uninterrupted = run_case(linux, fmus, case)
    saved = run_case(linux, fmus, case, extra=["--save", t_save, "state.bin"])
    assert saved == uninterrupted, "taking and serializing the state changes nothing"
    state = (linux.folder / "state.bin").read_bytes()
    assert state[:8] == b"CLUTCHST"
    (windows.folder / "state.bin").write_bytes(state)
    restored = run_case(windows, fmus, case, extra=["--restore", "state.bin", t_save])
    assert restored[0][0] == saved[k_save][0], "restored at the saved communication point"
    assert restored == uninterrupted[k_save:]
    assert len({tuple(r[1:]) for r in restored}) > 1, "the continued run moves"


# ---------------------------------------------------------------------------------------------
# The panic boundary on the libraries as built for packing

def panic_library(platform):
    path = PANIC_TEST / platform / {"linux64": "libclutch_fmu.so", "win64": "clutch_fmu.dll"}[platform]
    if not path.is_file():
        pytest.fail(f"{path} does not exist: run scripts/build --panic-test (scripts/test does)")
    return path


@pytest.mark.parametrize("platform", ["linux64", "win64"])
def test_a_panic_is_contained_as_fmi2Fatal(fmus, importers, platform):
    """The Cone built with the feature panic-test panics in the step from 10 ms (tau_B = 13):
    fmi2DoStep returns fmi2Fatal and logs the reason, the instance refuses further calls with
    fmi2Fatal, fmi2FreeInstance frees it and the host process carries on to its own exit."""
    importer = importers[platform]
    cone = fmus["Cone"]
    case = Case("Cone", {}, [(0.0, {}), (0.01, {}), (0.01, dict(tau_B=13.0))], 0.02, 1e-3)
    args = [cone.md.guid, *case.arguments(fmus, importer.folder)]
    code, out, err = importer.command(panic_library(platform), args)
    bits = f"{np.float64(10 * 1e-3).view(np.uint64):016x}"
    assert code == 3, (code, out, err)
    lines = out.splitlines()
    assert lines[-2:] == [f"status fmi2DoStep 4 {bits}", f"status fmi2GetReal 4 {bits}"], out[-500:]
    assert len(lines) == 11 + 2, "a row for each communication point from 0 to 10 ms"
    assert "[run] 4 logStatusError: fmi2DoStep: internal error (provoked for the test)" in err, err
    assert "fmi2GetReal: the instance is unusable" in err, err


@pytest.mark.parametrize("platform", ["linux64", "win64"])
def test_the_packed_cone_does_not_panic_on_demand(fmus, importers, platform):
    """The same inputs through the packed binary: no panic-test build was packed."""
    importer = importers[platform]
    case = Case("Cone", {}, [(0.0, {}), (0.01, {}), (0.01, dict(tau_B=13.0))], 0.02, 1e-3)
    rows = run_case(importer, fmus, case)
    assert len(rows) == 21
