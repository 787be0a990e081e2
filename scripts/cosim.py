"""Cone.fmu and Dog.fmu coupled in one co-simulation by a torsional spring-damper (fmpy master).

The Cone's driven shaft F drives the Dog's ring R through a shaft of stiffness K and damping D.
Both FMUs take torques in and give speeds and angles out, so the shaft cannot be a connection:
the master computes its torque from the exchanged outputs at each communication point,

    tau = K (phi_F - phi_R) + D (w_F - w_R),   tau_F = -tau on the Cone,   tau_R = +tau on the Dog,

and holds it over the step. The Dog starts engaged (S = 1, ring and hub at the Cone's w_F), so R
and H turn as one and the Cone's clutch sees J_F + J_R + J_H behind a nearly rigid shaft.

Usage: .venv/bin/python scripts/cosim.py [--out DIR]
Writes DIR/coupled.csv and DIR/coupled.png (DIR defaults to out/cosim) and prints the lock time
and the dissipated energy against the closed form of the rigid drive line. scripts/demo.py runs
it too (run()).
"""

import argparse
import math
import shutil
import sys
from pathlib import Path

import fmpy
import matplotlib
import numpy as np
from fmpy.fmi2 import FMU2Slave
from fmpy.util import write_csv

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after selecting the backend)

from crossing import zero_crossing  # noqa: E402 (scripts/crossing.py: this script's directory is on sys.path)
from units import RPM_PER_RAD_S  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CONE_FMU = ROOT / "fmu" / "Cone.fmu"
DOG_FMU = ROOT / "fmu" / "Dog.fmu"

# The shaft and the grid. With the torque held over each step (the FMUs integrate a held torque
# exactly) the twist of the shaft follows a linear map per step whose eigenvalues have
# |lambda|^2 = 1 - (D - K H / 2) H / mu, mu the reduced inertia of the two sides (0.01 kg.m2
# while the Cone slips, J_F J_D / (J_F + J_D) with J_D = J_R + J_H): the hold acts as a negative
# damper -K H / 2, so D must exceed K H / 2 (here 20 times), and omega H << 1 keeps it accurate
# (omega = sqrt(K / mu) = 1000 rad/s, omega H = 0.1; damping ratio D / (2 sqrt(K mu)) = 0.5).
# The shaft's twist under the clutch torque is 4.6e-4 rad: near rigid.
K = 1.0e4  # N.m/rad
D = 10.0  # N.m.s/rad
STEP_NS = 100_000  # H = 1e-4 s
STOP_NS = 400_000_000  # 0.4 s, the Cone's default experiment

RECORDED = ("w_B", "w_F", "w_R", "w_H", "phi_F", "phi_R", "w", "tau_c", "E_cone", "E_dog", "W_c")


class Slave:
    """An FMU2Slave addressed by variable names."""

    def __init__(self, fmu_path, name, start_values):
        self.md = fmpy.read_model_description(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.unzipdir = fmpy.extract(str(fmu_path))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.set(start_values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def set(self, values):
        for name, value in values.items():
            self.fmu.setReal([self.vr[name]], [value])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def get_flag(self, name):
        """A Boolean output as 0.0 or 1.0."""
        return float(self.fmu.getBoolean([self.vr[name]])[0])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def start_value(fmu_path, name):
    return float(next(v.start for v in fmpy.read_model_description(str(fmu_path)).modelVariables
                      if v.name == name))


def couple(k=K, d=D, step_ns=STEP_NS, stop_ns=STOP_NS, dog_values=None, dog_flags=()):
    """Runs the coupled model; returns a structured array with a row per communication point.

    Jacobi scheme: both FMUs step from t_k with the torque computed from their outputs at t_k,
    so the order of the two doSteps does not matter. The grid is integer nanoseconds, as in
    libcosim: t_k = k step_ns / 1e9, and H = t_k+1 - t_k, so t + H lands exactly on the next
    grid point and the times never drift. W_c is the work the shaft has taken from the FMUs
    (the torque is constant over a step, so the work is exact): spring energy plus damper loss
    plus the coupling error.

    dog_values are start values of the Dog's parameters and inputs set before its
    initialization, over the default w_R_start = w_H_start = the Cone's w_F_start; an input set
    there (e.g. tau_H) stays constant for the whole run. dog_flags names Boolean outputs of the
    Dog (e.g. "engaged") recorded as extra 0/1 columns after RECORDED.
    """
    w0 = start_value(CONE_FMU, "w_F_start")
    cone = Slave(CONE_FMU, "cone", {})
    # By default S = 1 (its start value) at equal speeds: the Dog engages at t = 0 without an
    # impact.
    dog = Slave(DOG_FMU, "dog", {"w_R_start": w0, "w_H_start": w0, **(dog_values or {})})
    try:
        n = stop_ns // step_ns
        rows = np.zeros(n + 1, dtype=[("time", float)] + [(c, float) for c in RECORDED + tuple(dog_flags)])
        tau = w_c = 0.0
        twist = cone.get("phi_F")[0] - dog.get("phi_R")[0]
        for i in range(n + 1):
            t = i * step_ns / 1e9
            w_B, w_F, phi_F, w, e_cone = cone.get("w_B", "w_F", "phi_F", "w", "E_loss")
            w_R, w_H, phi_R, e_dog = dog.get("w_R", "w_H", "phi_R", "E_loss")
            w_c += tau * (phi_F - phi_R - twist)  # the torque held over the step just taken
            twist = phi_F - phi_R
            tau = k * twist + d * (w_F - w_R)
            rows[i] = (t, w_B, w_F, w_R, w_H, phi_F, phi_R, w, tau, e_cone, e_dog, w_c,
                       *(dog.get_flag(f) for f in dog_flags))
            if i == n:
                break
            h = (i + 1) * step_ns / 1e9 - t
            cone.set({"tau_F": -tau})
            dog.set({"tau_R": tau})
            cone.fmu.doStep(t, h)
            dog.fmu.doStep(t, h)
        return rows
    finally:
        cone.close()
        dog.close()


def closed_form(k=K):
    """The coupled run's lock time, final speed and losses (Cone and Dog defaults).

    Rigid drive line, J_eq = J_F + J_R + J_H: with N constant the kinetic torque
    tau_K = mu_K N r_eff is constant while slipping, so the slip falls linearly and
    t_lock = J_B J_eq dw0 / ((J_B + J_eq) tau_K); no external torque acts, so momentum gives the
    final speed and the total loss is 0.5 J_B J_eq / (J_B + J_eq) dw0^2 (docs/design/cone.md 2, 3). The
    master applies equal and opposite torques, so momentum holds in the coupled run too. The
    shaft carries tau_s = tau_K J_D / (J_F + J_D) (J_D = J_R + J_H) while the Cone slips and
    twists by tau_s / K, which puts F ahead of its rigid motion by J_D / (J_F + J_D) of that
    angle: the Cone's friction work is tau_K J_D / (J_F + J_D) tau_s / K = tau_s^2 / K smaller,
    and the shaft takes that energy instead (its damper, after the start and after the lock).
    """
    c = {n: start_value(CONE_FMU, n) for n in
         ("J_B", "J_F", "w_B_start", "w_F_start", "N", "mu_kinetic", "d_o", "d_i", "alpha")}
    j_d = start_value(DOG_FMU, "J_R") + start_value(DOG_FMU, "J_H")
    j_eq = c["J_F"] + j_d
    r_eff = (c["d_o"] ** 3 - c["d_i"] ** 3) / (3 * math.sin(c["alpha"]) * (c["d_o"] ** 2 - c["d_i"] ** 2))
    tau_k = c["mu_kinetic"] * c["N"] * r_eff
    tau_s = tau_k * j_d / j_eq
    dw0 = c["w_B_start"] - c["w_F_start"]
    j_red = c["J_B"] * j_eq / (c["J_B"] + j_eq)
    return dict(
        t_lock=j_red * dw0 / tau_k,
        w_final=(c["J_B"] * c["w_B_start"] + j_eq * c["w_F_start"]) / (c["J_B"] + j_eq),
        E_total=0.5 * j_red * dw0**2,
        E_shaft=tau_s**2 / k,
    )


def lock_time(rows):
    """Where the Cone's slip, linear while slipping, reaches zero: extrapolated from the last two
    slipping samples (exact for a linear slip, unlike the first locked sample)."""
    k = int(np.argmax(rows["w"] == 0.0))
    t, w = rows["time"], rows["w"]
    return zero_crossing(t[k - 2], w[k - 2], t[k - 1], w[k - 1])


def plot(rows, ref, png):
    t = rows["time"]
    fig, (ax_w, ax_tau, ax_e) = plt.subplots(3, 1, sharex=True, figsize=(8.0, 8.0), constrained_layout=True)
    ax_w.plot(t, rows["w_B"] * RPM_PER_RAD_S, label="$w_B$ (Cone, drive shaft B)")
    ax_w.plot(t, rows["w_F"] * RPM_PER_RAD_S, label="$w_F$ (Cone, driven shaft F)")
    ax_w.plot(t, rows["w_R"] * RPM_PER_RAD_S, "--", label="$w_R$ (Dog ring R)")
    ax_w.plot(t, rows["w_H"] * RPM_PER_RAD_S, ":", label="$w_H$ (Dog hub H)")
    ax_w.set_ylabel("speed [rpm]")
    ax_w.legend(loc="lower right")
    ax_tau.plot(t, rows["tau_c"], color="C3", label=r"shaft torque $\tau = K\,(\varphi_F-\varphi_R) + D\,(w_F-w_R)$")
    ax_tau.set_ylabel("torque [N.m]")
    ax_tau.legend(loc="upper right")
    ax_e.plot(t, rows["E_cone"], color="C4", label="E_loss of Cone.fmu")
    ax_e.axhline(ref["E_total"], color="0.4", linestyle="--",
                 label=f"closed form, rigid drive line: {ref['E_total']:.2f} J")
    ax_e.set_ylabel("dissipated energy [J]")
    ax_e.set_xlabel("time [s]")
    ax_e.set_xlim(t[0], t[-1])
    ax_e.legend(loc="lower right")
    for ax in (ax_w, ax_tau, ax_e):
        ax.grid(True, alpha=0.3)
        ax.axvline(ref["t_lock"], color="0.4", linestyle=":", linewidth=1)
    fig.suptitle("Cone.fmu -> shaft (master) -> Dog.fmu (engaged): engagement of the coupled drive line\n"
                 f"(K = {K:g} N.m/rad, D = {D:g} N.m.s/rad, H = {STEP_NS / 1e9:g} s, Jacobi; "
                 f"closed-form lock at {ref['t_lock']:.4f} s)")
    fig.savefig(png, dpi=100, metadata={"Software": None})
    plt.close(fig)


def run(out):
    """Runs the coupled model, writes out/coupled.csv and out/coupled.png; returns the rows and
    the closed form."""
    rows = couple()
    ref = closed_form()
    out.mkdir(parents=True, exist_ok=True)
    write_csv(str(out / "coupled.csv"), rows)
    plot(rows, ref, out / "coupled.png")
    return rows, ref


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "cosim", help="output directory")
    args = parser.parse_args(argv)
    for fmu in (CONE_FMU, DOG_FMU):
        if not fmu.is_file():
            sys.exit(f"{fmu} not found: run scripts/build first")

    rows, ref = run(args.out)
    t_lock = lock_time(rows)
    print(f"Cone.fmu + Dog.fmu through K = {K:g} N.m/rad, D = {D:g} N.m.s/rad, H = {STEP_NS / 1e9:g} s")
    print(f"  lock            t = {t_lock:.6f} s   (rigid closed form {ref['t_lock']:.6f} s)")
    print(f"  final speeds    w_B = {rows['w_B'][-1] * RPM_PER_RAD_S:.3f}, "
          f"w_H = {rows['w_H'][-1] * RPM_PER_RAD_S:.3f} rpm"
          f"   (closed form {ref['w_final'] * RPM_PER_RAD_S:.3f} rpm)")
    print(f"  E_loss of Cone  {rows['E_cone'][-1]:.6f} J   (closed form {ref['E_total'] - ref['E_shaft']:.6f} J)")
    print(f"  into the shaft  {rows['W_c'][-1]:.6f} J   (closed form {ref['E_shaft']:.6f} J)")
    print(f"  written         {args.out / 'coupled.csv'}, {args.out / 'coupled.png'}")
    return rows


if __name__ == "__main__":
    main()
