"""The reference results inside each FMU (FMI layered standard org.fmi-standard.fmi-ls-ref):
the manifest is well formed and names the result file, fmpy's run of the default experiment
reproduces the result exactly, and the result is right (closed forms of the default runs).
"""

import io
import math
import zipfile
import xml.etree.ElementTree as ET

import fmpy
import numpy as np
import pandas as pd
import pytest

from conftest import CONE_FMU, DOG_FMU, MODELS, ROOT, fmu_defaults, r_eff, slip_zero_time

FOLDER = "extra/org.fmi-standard.fmi-ls-ref"
LS = "{http://fmi-standard.org/fmi-ls-manifest}"


def reference(fmu):
    """(manifest root, the result named in it as a DataFrame)."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read(f"{FOLDER}/fmi-ls-manifest.xml"))
        related = root.findall("Related")
        assert len(related) == 1
        source = related[0].get("source")
        result = pd.read_csv(io.BytesIO(z.read(f"{FOLDER}/{source}")))
    return root, related[0], result


@pytest.mark.parametrize("fmu", [ROOT / "fmu" / f"{m}.fmu" for m in MODELS], ids=MODELS)
def test_the_manifest_names_the_result_of_the_default_experiment(fmu):
    root, related, result = reference(fmu)
    assert root.tag == "fmiReferences"
    assert root.get(f"{LS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert root.get(f"{LS}fmi-ls-version") == "1.0.0-alpha.1"
    assert root.get(f"{LS}fmi-ls-description")
    assert related.get("role") == "result" and related.get("type") == "text/csv"
    assert related.get("source") == f"{fmu.stem}_out.csv"
    md = fmpy.read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert list(result.columns) == ["time"] + outputs
    exp = md.defaultExperiment
    n = round(float(exp.stopTime) / float(exp.stepSize))
    assert len(result) == n + 1 and result["time"].iloc[-1] == pytest.approx(float(exp.stopTime), abs=1e-12)


@pytest.mark.parametrize("fmu", [ROOT / "fmu" / f"{m}.fmu" for m in MODELS], ids=MODELS)
def test_fmpy_reproduces_the_reference_result_exactly(fmu):
    """fmpy with nothing set runs the default experiment; the FMU is deterministic and the
    result was written with round-trip precision, so every value must be the same double."""
    _, _, result = reference(fmu)
    ours = fmpy.simulate_fmu(str(fmu))
    np.testing.assert_array_equal(ours["time"], result["time"].to_numpy())
    for name in result.columns[1:]:
        np.testing.assert_array_equal(ours[name].astype(float), result[name].to_numpy(dtype=float),
                                      err_msg=name)


def test_the_cone_reference_result_is_right():
    """Default Cone run (no torques, no drag; test_cone_acceptance.py checks these defaults):
    kinetic friction tau_K = mu_k N r_eff (docs/design/cone.md) until the lock, then one speed, and the
    merge loses all the kinetic energy of the relative motion. The slip falls linearly, which
    the integrator reproduces to round-off and the lock is located on it, so everything holds
    to 1e-9; the lock time is the slip's zero crossing through the last two slipping samples
    (exact for a linear slip)."""
    s = fmu_defaults(CONE_FMU)
    _, _, r = reference(CONE_FMU)
    jb, jf, wb0, wf0 = s["J_B"], s["J_F"], s["w_B_start"], s["w_F_start"]
    tau_k = s["mu_kinetic"] * s["N"] * r_eff(s["d_o"], s["d_i"], s["alpha"])
    assert math.isclose(r["tau_K"].iloc[0], tau_k, rel_tol=1e-12)

    w_lock = (jb * wb0 + jf * wf0) / (jb + jf)
    assert math.isclose(r["w_B"].iloc[-1], w_lock, rel_tol=1e-9)
    assert math.isclose(r["w_F"].iloc[-1], w_lock, rel_tol=1e-9)
    e_merge = 0.5 * jb * jf / (jb + jf) * (wb0 - wf0) ** 2
    assert math.isclose(r["E_loss"].iloc[-1], e_merge, rel_tol=1e-9)

    t_lock = (wb0 - wf0) / (tau_k * (1 / jb + 1 / jf))
    k = int(np.argmax(r["locked"].to_numpy() == 1))
    assert abs(slip_zero_time(r["time"].to_numpy(), r["w"].to_numpy(), k) - t_lock) < 1e-9
    assert r["time"].iloc[k - 1] < t_lock <= r["time"].iloc[k]


def test_the_dog_reference_result_is_right():
    """Default Dog run: engaged at once, the speeds merged conserving momentum."""
    s = fmu_defaults(DOG_FMU)
    _, _, r = reference(DOG_FMU)
    jr, jh, wr0, wh0 = s["J_R"], s["J_H"], s["w_R_start"], s["w_H_start"]
    wm = (jr * wr0 + jh * wh0) / (jr + jh)
    assert np.allclose(r["w_R"], wm, rtol=1e-12) and np.allclose(r["w_H"], wm, rtol=1e-12)
    assert math.isclose(r["E_loss"].iloc[-1], 0.5 * jr * jh / (jr + jh) * (wr0 - wh0) ** 2,
                        rel_tol=1e-12)
    assert (r["engaged"] == 1).all()
