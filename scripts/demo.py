"""Simulates the default experiment of fmu/Cone.fmu with fmpy (nothing set), writes
out/cone_default.csv and out/cone_default.png and prints a short summary.

Usage: .venv/bin/python scripts/demo.py [--update-docs]   (scripts/demo builds first, then runs this)

--update-docs also copies the plot to docs/cone_default.png (shown in the README).
"""

import argparse
import math
import shutil
import sys
from pathlib import Path

import fmpy
import matplotlib
import numpy as np
from fmpy.util import write_csv

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after selecting the backend)

ROOT = Path(__file__).resolve().parents[1]
RPM = 30.0 / math.pi  # rad/s -> rpm


def lock_times(result):
    """First communication point where `locked` is True, and the slip's linear zero crossing
    through the two last slipping samples (None, None if it never locks)."""
    locked = np.asarray(result["locked"], dtype=bool)
    idx = np.nonzero(locked)[0]
    if len(idx) == 0:
        return None, None
    k = int(idx[0])
    t_first = float(result["time"][k])
    if k < 2:
        return t_first, None
    t_a, t_b = result["time"][k - 2], result["time"][k - 1]
    w_a, w_b = result["w"][k - 2], result["w"][k - 1]
    if w_b == w_a:
        return t_first, None
    return t_first, float(t_b - w_b * (t_b - t_a) / (w_b - w_a))


def plot(result, t_lock, png, title):
    t = result["time"]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.0, 9.0), constrained_layout=True)
    ax_w, ax_slip, ax_tau, ax_lock = axes

    ax_w.plot(t, result["w_B"] * RPM, label="$w_B$ (drive shaft B)")
    ax_w.plot(t, result["w_F"] * RPM, label="$w_F$ (driven shaft F)")
    ax_w.set_ylabel("speed [rpm]")
    ax_w.legend(loc="right")

    ax_slip.plot(t, result["w"] * RPM, color="C2", label="$w = w_F - w_B$")
    ax_slip.set_ylabel("slip [rpm]")
    ax_slip.legend(loc="right")

    ax_tau.plot(t, result["tau"], color="C3", label=r"$\tau$ (clutch torque on F)")
    ax_tau.plot(t, result["tau_K"], color="C4", linestyle="--", label=r"$\tau_K$ (kinetic friction limit)")
    ax_tau.set_ylabel("torque [N.m]")
    ax_tau.legend(loc="right")

    # the value at t_k is the state at the end of the step ending at t_k: draw it over (t_k-1, t_k]
    ax_lock.step(t, np.asarray(result["locked"], dtype=float), where="pre", color="C5", label="locked")
    ax_lock.set_ylabel("locked [0/1]")
    ax_lock.set_yticks([0, 1])
    ax_lock.set_ylim(-0.15, 1.15)
    ax_lock.set_xlabel("time [s]")
    ax_lock.set_xlim(t[0], t[-1])

    for ax in axes:
        ax.grid(True, alpha=0.3)
        if t_lock is not None:
            ax.axvline(t_lock, color="0.4", linestyle=":", linewidth=1)
    if t_lock is not None:
        ax_lock.annotate(f"lock at {t_lock:.4f} s", xy=(t_lock, 0.5), xytext=(6, 0),
                         textcoords="offset points", va="center", color="0.3")
    fig.suptitle(title)
    fig.savefig(png, dpi=100, metadata={"Software": None})
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update-docs", action="store_true", help="also copy the plot to docs/cone_default.png")
    parser.add_argument("--fmu", type=Path, default=ROOT / "fmu" / "Cone.fmu", help="FMU to simulate")
    parser.add_argument("--out", type=Path, default=ROOT / "out", help="output directory")
    args = parser.parse_args(argv)

    if not args.fmu.is_file():
        sys.exit(f"{args.fmu} not found: run scripts/build first")
    md = fmpy.read_model_description(str(args.fmu))
    experiment = md.defaultExperiment
    result = fmpy.simulate_fmu(str(args.fmu))  # the FMU's default experiment, nothing set

    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / "cone_default.csv"
    png_path = args.out / "cone_default.png"
    write_csv(str(csv_path), result)

    t_first, t_sharp = lock_times(result)
    start = {v.name: v.start for v in md.modelVariables}
    title = (f"{md.modelName}.fmu default experiment: engagement of a slipping cone clutch\n"
             f"(J_B = {start['J_B']} kg.m2, J_F = {start['J_F']} kg.m2, N = {start['N']} N, "
             f"H = {float(experiment.stepSize):g} s)")
    plot(result, t_sharp if t_sharp is not None else t_first, png_path, title)

    print(f"{md.modelName}.fmu default experiment: t = {float(experiment.startTime):g} .. "
          f"{float(experiment.stopTime):g} s, communication step {float(experiment.stepSize):g} s")
    w0 = result["w"][0]
    print(f"  initial speeds    w_B = {result['w_B'][0] * RPM:.1f} rpm, w_F = {result['w_F'][0] * RPM:.1f} rpm "
          f"(slip {w0 * RPM:.1f} rpm)")
    if t_first is None:
        print("  lock              none: the clutch is still slipping at the end")
    else:
        print(f"  lock              first locked sample at t = {t_first:.6f} s")
        if t_sharp is not None:
            print(f"                    slip extrapolated to zero at t = {t_sharp:.9f} s")
        print(f"  final speed       w_B = w_F = {result['w_B'][-1] * RPM:.3f} rpm")
    print(f"  dissipated energy E_loss = {result['E_loss'][-1]:.6f} J at t = {result['time'][-1]:g} s")
    print(f"  written           {csv_path.relative_to(ROOT) if csv_path.is_relative_to(ROOT) else csv_path}, "
          f"{png_path.relative_to(ROOT) if png_path.is_relative_to(ROOT) else png_path}")

    if args.update_docs:
        docs = ROOT / "docs"
        docs.mkdir(exist_ok=True)
        shutil.copyfile(png_path, docs / "cone_default.png")
        print("  updated           docs/cone_default.png")


if __name__ == "__main__":
    main()
