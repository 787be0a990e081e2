"""FMU state across processes (docs/design/numerics.md P1, docs/design/fmi.md "FMU state"), through fmpy's FMU2Slave.

One Python process runs an FMU to 0.3 s, takes and serializes its state into a file, and runs on
to 0.6 s; another process, with a fresh instance of a freshly loaded library, deserializes the
file, restores the state and runs from 0.3 to 0.6 s. The outputs must agree bit for bit: the
state is a copy of plain data and the computation is deterministic. The capability flags are
checked in the model descriptions.
"""

import json
import subprocess
import sys

import fmpy
import numpy as np
import pytest

# The worker: run (start values, inputs from 0.3 s) and either save the state at 0.3 s or
# restore it from the file; write the outputs from 0.3 to 0.6 s to an .npy file.
WORKER = r"""
import json, sys
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu, mode, state_file, out_file, config = sys.argv[1:6]
config = json.loads(config)
md = read_model_description(fmu)
vr = {v.name: v for v in md.modelVariables}
unzipdir = extract(fmu)
slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="p1")
slave.instantiate()

def set_values(values):
    for name, value in values.items():
        v = vr[name]
        if v.type == "Real":
            slave.setReal([v.valueReference], [value])
        elif v.type == "Boolean":
            slave.setBoolean([v.valueReference], [bool(value)])
        else:
            slave.setInteger([v.valueReference], [int(value)])

outputs = [v for v in md.modelVariables if v.causality == "output"]
def read():
    row = []
    for v in outputs:
        if v.type == "Real":
            row += slave.getReal([v.valueReference])
        elif v.type == "Boolean":
            row += [float(x) for x in slave.getBoolean([v.valueReference])]
        else:
            row += [float(x) for x in slave.getInteger([v.valueReference])]
    return row

h = 1e-3
if mode == "save":
    set_values(config["start"])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    for k in range(300):
        slave.doStep(k * h, h)
    set_values(config["at_03"])
    state = slave.getFMUstate()
    with open(state_file, "wb") as f:
        f.write(slave.serializeFMUstate(state))
    slave.freeFMUstate(state)
else:
    with open(state_file, "rb") as f:
        state = slave.deSerializeFMUstate(f.read())
    slave.setFMUstate(state)
    slave.freeFMUstate(state)
rows = []
for k in range(300, 600):
    slave.doStep(k * h, h)
    rows.append(read())
np.save(out_file, np.array(rows))
slave.terminate()
slave.freeInstance()
"""

CASES = {
    "cone default, unlocked at 0.3 s": ("cone", {"start": {}, "at_03": {"tau_B": 2000.0}}),
    "cone conserving port, released at 0.3 s": (
        "cone",
        {"start": {"shift_linkage_model": 2, "F_S": 200.0, "mu_static": 0.45}, "at_03": {"F_S": -200.0}},
    ),
    "dog backlash through the conserving port": (
        "dog",
        {
            "start": {"torque_transmission_model": 3, "shift_linkage_model": 2, "w_R_start": 100.0,
                      "w_H_start": 110.0, "delta_phi_start": 0.35, "tau_R": 5.0, "tau_H": -3.0, "F_S": 100.0},
            "at_03": {"tau_H": 30.0, "F_S": -150.0},
        },
    ),
    "dog modal, withdrawn at 0.3 s": (
        "dog",
        {"start": {"torque_transmission_model": 4, "w_H_start": 90.0, "tau_H": 2.0, "F_S": 100.0},
         "at_03": {"F_S": -100.0}},
    ),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_state_serialized_in_one_process_restores_in_another(case, tmp_path, cone_fmu_path, dog_fmu_path):
    which, config = CASES[case]
    fmu = str(cone_fmu_path if which == "cone" else dog_fmu_path)
    worker = tmp_path / "worker.py"
    worker.write_text(WORKER)
    state = tmp_path / "state.bin"
    runs = {}
    for mode in ("save", "restore"):
        out = tmp_path / f"{mode}.npy"
        subprocess.run([sys.executable, str(worker), fmu, mode, str(state), str(out), json.dumps(config)],
                       check=True, capture_output=True)
        runs[mode] = np.load(out)
    assert state.read_bytes()[:8] == b"CLUTCHST"
    saved, restored = runs["save"], runs["restore"]
    assert saved.shape == (300, saved.shape[1]) and saved.shape[1] >= 10
    assert not np.array_equal(saved[0], saved[-1]), "the run from 0.3 s does something"
    assert np.array_equal(saved.view(np.uint64), restored.view(np.uint64)), "bit-identical"


def test_capability_flags(cone_fmu_path, dog_fmu_path):
    for path in (cone_fmu_path, dog_fmu_path):
        cs = fmpy.read_model_description(str(path)).coSimulation
        assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate, path.name
