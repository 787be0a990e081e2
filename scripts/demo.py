"""Simulates the default experiment of fmu/Cone.fmu with fmpy (nothing set) and a gear shift
with fmu/Dog.fmu (a shift command that waits until the speeds match), writes
out/cone_default.{csv,png} and out/dog_gear_shift.{csv,png} and prints a short summary of each.
Then runs every scenario of scenarios/ with its fmpy command line, from the repository root
whatever --fmu, --dog and --out say (the command names fmu/*.fmu and out/scenarios/), plots
out/scenarios/<name>.png next to the command's CSV and prints a summary line each. Last, the
coupled example of scripts/cosim.py (fmu/Cone.fmu and fmu/Dog.fmu joined by a shaft the master
computes): out/cosim/coupled.{csv,png} and a summary line.

Usage: .venv/bin/python scripts/demo.py [--update-docs]   (scripts/demo builds first, then runs this)

--update-docs also copies the plots to docs/, docs/scenarios/ and docs/cosim/ (shown in the README).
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

import cosim  # scripts/cosim.py, scenarios.py, ...: this script's directory is on sys.path
import scenarios
from crossing import zero_crossing
from units import RAD_S_PER_RPM, RPM_PER_RAD_S

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after selecting the backend)

ROOT = Path(__file__).resolve().parents[1]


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
    t, w = result["time"], result["w"]
    return t_first, zero_crossing(t[k - 2], w[k - 2], t[k - 1], w[k - 1])


def plot(result, t_lock, png, title):
    t = result["time"]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.0, 9.0), constrained_layout=True)
    ax_w, ax_slip, ax_tau, ax_lock = axes

    ax_w.plot(t, result["w_B"] * RPM_PER_RAD_S, label="$w_B$ (drive shaft B)")
    ax_w.plot(t, result["w_F"] * RPM_PER_RAD_S, label="$w_F$ (driven shaft F)")
    ax_w.set_ylabel("speed [rpm]")
    ax_w.legend(loc="right")

    ax_slip.plot(t, result["w"] * RPM_PER_RAD_S, color="C2", label="$w = w_F - w_B$")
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


def dog_gear_shift(dog_fmu, out):
    """Dog.fmu, two-mode: the hub (900 rpm) is driven up to the ring (1000 rpm) by 2 N.m; the
    shift command S comes at 20 ms and waits until the speed difference is below w_threshold."""
    # Every input of Dog.fmu (so fmpy does not warn); a repeated time is a jump.
    names = ("tau_R", "tau_H", "S", "x_S", "F_S", "Q_T")
    rows = [(0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0), (0.02, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0),
            (0.02, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0), (0.1, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0)]
    inputs = np.array(rows, dtype=[("time", float)] + [(n, float) for n in names])
    start = {"w_R_start": 1000 * RAD_S_PER_RPM, "w_H_start": 900 * RAD_S_PER_RPM}
    result = fmpy.simulate_fmu(str(dog_fmu), start_values=start, input=inputs, stop_time=0.1,
                               output_interval=1e-3)
    csv_path, png_path = out / "dog_gear_shift.csv", out / "dog_gear_shift.png"
    write_csv(str(csv_path), result)

    t = result["time"]
    engaged = np.asarray(result["engaged"], dtype=bool)
    k = int(np.argmax(engaged)) if engaged.any() else None
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 7.5), constrained_layout=True)
    ax_w, ax_dw, ax_cmd = axes
    ax_w.plot(t, result["w_R"] * RPM_PER_RAD_S, label="$w_R$ (ring, input shaft)")
    ax_w.plot(t, result["w_H"] * RPM_PER_RAD_S, label="$w_H$ (hub, output shaft)")
    ax_w.set_ylabel("speed [rpm]")
    ax_w.legend(loc="lower right")
    ax_dw.plot(t, np.abs(result["w"]) * RPM_PER_RAD_S, color="C2", label="$|w| = |w_H - w_R|$")
    ax_dw.axhline(5.0, color="C3", linestyle="--", label="w_threshold = 5 rpm")
    ax_dw.set_ylabel("speed difference [rpm]")
    ax_dw.legend(loc="upper right")
    ax_cmd.step(t, np.asarray(result["engaged"], dtype=float), where="pre", color="C5", label="engaged")
    ax_cmd.plot(inputs["time"], inputs["S"], color="C1", linestyle=":", label="shift command S")
    ax_cmd.set_ylabel("signal [0/1]")
    ax_cmd.set_yticks([0, 1])
    ax_cmd.set_ylim(-0.15, 1.15)
    ax_cmd.set_xlabel("time [s]")
    ax_cmd.set_xlim(t[0], t[-1])
    ax_cmd.legend(loc="center right")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle("Dog.fmu gear shift (two-mode): the command waits until the speeds match\n"
                 "(J_R = J_H = 0.01 kg.m2, tau_H = 2 N.m, H = 1 ms)")
    fig.savefig(png_path, dpi=100, metadata={"Software": None})
    plt.close(fig)

    print("Dog.fmu gear shift: ring 1000 rpm, hub 900 rpm driven by tau_H = 2 N.m, command S = 1 at 0.02 s")
    if k is None:
        print("  engagement        none")
    else:
        print(f"  engaged           first engaged sample at t = {t[k]:.3f} s "
              f"(the speed difference fell below 5 rpm inside that step)")
        print(f"  after engagement  w_R = w_H = {result['w_R'][k] * RPM_PER_RAD_S:.3f} rpm; impact loss "
              f"E_loss = {result['E_loss'][-1]:.6f} J")
    print(f"  written           {csv_path.relative_to(ROOT) if csv_path.is_relative_to(ROOT) else csv_path}, "
          f"{png_path.relative_to(ROOT) if png_path.is_relative_to(ROOT) else png_path}")
    return png_path


# ---------------------------------------------------------------------------------------------
# The scenario library (scenarios/, format in scenarios/README.md). Each scenario is run by its
# one fmpy command line (scripts/scenarios.py), exactly as README.md shows it.

QUANTITIES = {"rad/s": "speed", "rad": "angle", "N.m": "torque", "N": "force", "W": "power",
              "J": "energy", "K": "temperature", "m": "position"}
# Dog torque_transmission_model items, by their names in the model description (Variables.is_item)
BACKLASH = "DynamicWithBacklash"  # contacts, no single engagement
THRESHOLD_MODELS = ("TwoMode", "DynamicModal")  # engagement waits for |w| < w_threshold


class Variables:
    """What the scenario plots need to know of an FMU's variables, from its model description."""

    def __init__(self, fmu_path):
        md = fmpy.read_model_description(str(fmu_path))
        self.by_name = {v.name: v for v in md.modelVariables}
        self.inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        self.display_units = {u.name: {d.name: d for d in u.displayUnits} for u in md.unitDefinitions}

    def unit(self, name):
        """The base unit; None for Integer and Boolean variables (states and flags)."""
        v = self.by_name[name]
        if v.type != "Real":
            return None
        return v.unit or v.declaredType.unit

    def display(self, name, values):
        """(values in the variable's display unit, that unit's name): rad/s in rpm, K in °C, ..."""
        v = self.by_name[name]
        unit = self.unit(name)
        shown = v.displayUnit or (v.declaredType.displayUnit if v.declaredType else None)
        values = np.asarray(values, dtype=float)
        if unit is None or shown is None:
            return values, unit
        d = self.display_units[unit][shown]
        return values * d.factor + d.offset, "°C" if shown == "degC" else shown

    def label(self, scenario, name):
        """The name and the head of its description, e.g. "w_B: Speed of the drive shaft B"; for
        an Integer state the meaning of its values in the scenario's model."""
        text = self.by_name[name].description or ""
        if self.by_name[name].type == "Integer":
            # Dog's mode: "Model-specific state (docs/design/dog.md): TwoMode 0 disengaged, 1 engaged; ...",
            # one clause per torque transmission model; Cone's mode lists its values directly.
            model = ""
            if "torque_transmission_model" in self.by_name:
                model = self.item(scenario, "torque_transmission_model")
            clauses = [c.strip() for c in text.split(": ", 1)[-1].split(";")]
            text = next((c[len(model):].strip() for c in clauses if c.startswith(model)), text)
        else:
            for stop in (" (", ";", ":", ","):
                text = text.split(stop)[0]
        return f"{name}: {text}" if text else name

    def start(self, scenario, name):
        """The scenario's start value of a parameter, else the FMU's default."""
        return float(scenario["start_values"].get(name, self.by_name[name].start))

    def item(self, scenario, name):
        """The name of an Enumeration parameter's item in the scenario, e.g. "DynamicModal"."""
        number = int(self.start(scenario, name))
        return next(item.name for item in self.by_name[name].declaredType.items if int(item.value) == number)

    def is_item(self, scenario, name, *items):
        """Whether the Enumeration parameter `name` is one of the named items in the scenario;
        raises if the FMU has no item of one of those names (renamed), so that a check cannot
        silently become false."""
        declared = [item.name for item in self.by_name[name].declaredType.items]
        unknown = [item for item in items if item not in declared]
        if unknown:
            raise ValueError(f"{name} has no item {', '.join(unknown)} (it has {', '.join(declared)})")
        return self.item(scenario, name) in items


def scenario_panels(scenario, variables, result, table):
    """The panels of a scenario plot, top to bottom: dicts of unit, outputs and inputs.

    Consecutive outputs with the same unit share a panel, so the order of the list decides (the
    shaft speeds together, the slip apart). An input that changes over the run joins the first
    panel of its unit when it is about as large as that panel's outputs (within a factor of 10),
    else it gets a panel of its own at the top, where the excitation is read first. Constant
    inputs are named in the title instead.
    """
    panels = []
    for name in scenario["outputs"]:
        unit = variables.unit(name)
        if panels and panels[-1]["unit"] == unit:
            panels[-1]["outputs"].append(name)
        else:
            panels.append({"unit": unit, "outputs": [name], "inputs": []})
    own = []
    for name in variables.inputs:
        if np.ptp(table[name]) == 0:
            continue
        unit = variables.unit(name)
        size = np.max(np.abs(table[name]))
        home = next((p for p in panels if p["unit"] == unit), None)
        if home is not None:
            out_size = max(np.max(np.abs(result[n])) for n in home["outputs"])
            if 0.1 * out_size <= size <= 10 * out_size:
                home["inputs"].append(name)
                continue
        same = next((p for p in own if p["unit"] == unit), None)
        if same is not None:
            same["inputs"].append(name)
        else:
            own.append({"unit": unit, "outputs": [], "inputs": [name]})
    return own + panels


def reference_lines(scenario, variables, name):
    """Levels to read a plotted variable against: (value, label) in base units."""
    if scenario["fmu"] != "Dog":
        return []
    if name == "dphi" and variables.is_item(scenario, "torque_transmission_model", BACKLASH):
        b = variables.start(scenario, "delta_phi_backlash") / 2
        return [(b, "flanks"), (-b, None)]
    if name == "w" and variables.is_item(scenario, "torque_transmission_model", *THRESHOLD_MODELS):
        w_th = variables.start(scenario, "w_threshold")
        return [(w_th, "±w_threshold"), (-w_th, None)]
    return []


def scenario_events(scenario, variables, r):
    """(time, what, details) of the state changes to mark and report, e.g.
    (0.1627, "locks at", " at 1719 rpm").

    Cone: lock and unlock, at the zero crossing of the slip through the two slipping samples next
    to the change (exact where the slip is linear). Dog: engagement and disengagement, at the
    first sample in the new state (the speeds merge at engagement: there is no slip to
    extrapolate); none for the backlash model, whose contacts `impacts` counts instead.
    """
    t = r["time"]
    if scenario["fmu"] == "Cone":
        flag, speed = r["locked"], "w_B"
    elif variables.is_item(scenario, "torque_transmission_model", BACKLASH):
        return []
    else:
        flag, speed = r["engaged"], "w_R"
    events = []
    for k in np.nonzero(flag[1:] != flag[:-1])[0] + 1:
        on = bool(flag[k])
        what = {("Cone", True): "locks at", ("Cone", False): "unlocks at",
                ("Dog", True): "engaged by", ("Dog", False): "disengaged by"}[scenario["fmu"], on]
        te = float(t[k])
        if scenario["fmu"] == "Cone":
            i, j = (k - 2, k - 1) if on else (k, k + 1)
            zero = zero_crossing(t[i], r["w"][i], t[j], r["w"][j]) if i >= 0 and j < len(t) else None
            if zero is not None:
                te = zero
        details = f" at {r[speed][k] * RPM_PER_RAD_S:.0f} rpm" if on else ""
        if np.ptp(r["T"]) > 0:
            details += f", T = {np.interp(te, t, r['T']) - 273.15:.1f} °C"
        events.append((te, what, details))
    return events


def impacts(r):
    """Contacts of the backlash model and flank changes among them: how many times the teeth
    come into contact from free play (mode 2 -> 3), and how many times the contact torque has
    the other sign than at the contact before (the teeth crossed the backlash)."""
    contact = r["mode"] == 3
    signs = np.sign(r["tau"][r["tau"] != 0])
    return int(np.count_nonzero(contact[1:] & ~contact[:-1])), int(np.count_nonzero(signs[1:] != signs[:-1]))


def seconds(te, scenario):
    """An event time to one digit below the output interval: what the rows resolve."""
    return f"{te:.{max(0, -math.floor(math.log10(scenario['output_interval']))) + 1}f} s"


def plot_scenario(scenario, variables, r, table, events, png):
    panels = scenario_panels(scenario, variables, r, table)
    t = r["time"]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8.0, 1.3 + 1.7 * len(panels)),
                             constrained_layout=True, squeeze=False)
    axes = axes[:, 0]
    for ax, panel in zip(axes, panels):
        for i, name in enumerate(panel["outputs"]):
            y, _ = variables.display(name, r[name])
            # Earlier lines wider, so that one that another covers (tau = tau_K while slipping,
            # equal speeds when locked) still shows along its edges.
            width = 1.4 + 0.8 * (len(panel["outputs"]) - 1 - i)
            if panel["unit"] is None:
                # the value at t_k is the state at the end of the step ending at t_k
                ax.step(t, y, where="pre", linewidth=width, label=variables.label(scenario, name))
            else:
                ax.plot(t, y, linewidth=width, label=variables.label(scenario, name))
            for level, label in reference_lines(scenario, variables, name):
                ax.axhline(variables.display(name, level)[0], color="0.45", linestyle="--", linewidth=0.8,
                           label=label)
        for name in panel["inputs"]:
            y, _ = variables.display(name, table[name])
            ax.plot(table["time"], y, linestyle="--", label=f"{variables.label(scenario, name)} (input)")
        names = panel["outputs"] + panel["inputs"]
        if panel["unit"] is None:
            low, high = min(np.min(r[n]) for n in names), max(np.max(r[n]) for n in names)
            ax.set_yticks(np.arange(int(low), int(high) + 1))
            ax.set_ylim(low - 0.2, high + 0.2)
            ax.set_ylabel(" / ".join(names))
        else:
            ax.set_ylabel(f"{QUANTITIES.get(panel['unit'], 'value')} [{variables.display(names[0], 0.0)[1]}]")
        ax.grid(True, alpha=0.3)
        # Room above the curves for the legend (one row per entry), so that it hides none of them.
        entries = len(ax.get_legend_handles_labels()[1])
        low, high = ax.get_ylim()
        ax.set_ylim(low, high + (high - low) * 0.15 * entries)
        ax.legend(loc="upper left", fontsize="small")
        for te, _, _ in events:
            ax.axvline(te, color="0.4", linestyle=":", linewidth=1)
    for te, what, _ in events:
        # to the right of the line, or to its left in the last quarter of the axis
        right = te < t[0] + 0.75 * (t[-1] - t[0])
        axes[-1].annotate(f"{what} {seconds(te, scenario)}", xy=(te, 0.5), xycoords=("data", "axes fraction"),
                          xytext=(4 if right else -4, 0), textcoords="offset points", va="center",
                          ha="left" if right else "right", fontsize="small", color="0.3")
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(t[0], t[-1])
    constant = []
    for name in variables.inputs:
        if np.ptp(table[name]) == 0 and table[name][0] != 0:
            value, shown = variables.display(name, table[name][0])
            constant.append(f"{name} = {float(value):g} {shown}")
    # Inputs that stay at one nonzero value are named here rather than plotted.
    subtitle = f"{scenario['fmu']}.fmu" + (f"; held throughout: {', '.join(constant)}" if constant else "")
    fig.suptitle(f"{scenario['title']}\n{subtitle}", fontsize="medium")
    fig.savefig(png, dpi=100, metadata={"Software": None})
    plt.close(fig)


def run_scenarios():
    """Runs every scenario with its command, plots out/scenarios/<name>.png, prints a summary
    line each; returns the plots."""
    print("Scenarios (scenarios/<name>/: input.csv and scenario.json, run by the command README.md shows)")
    pngs = []
    for name in scenarios.names():
        scenario = scenarios.load(name)
        variables = Variables(ROOT / scenarios.fmu_path(scenario))
        csv_path, printed = scenarios.run(name)
        if printed.strip():
            print(printed.rstrip())
        r = scenarios.read_result(csv_path)
        table = scenarios.read_input(name)
        events = scenario_events(scenario, variables, r)
        png = csv_path.with_suffix(".png")
        plot_scenario(scenario, variables, r, table, events, png)
        parts = [f"{what} {seconds(te, scenario)}{details}" for te, what, details in events]
        if scenario["fmu"] == "Dog" and variables.is_item(scenario, "torque_transmission_model", BACKLASH):
            contacts, flank_changes = impacts(r)
            parts.append(f"{contacts} impacts, {flank_changes} flank-to-flank")
        parts.append(f"E_loss = {r['E_loss'][-1]:.4g} J at {r['time'][-1]:g} s")
        print(f"  {name:<13} {'; '.join(parts)}")
        pngs.append(png)
    print(f"  written           {scenarios.output_path('*')} and .png")
    return pngs


def coupled(out):
    """The coupled example of scripts/cosim.py: out/coupled.{csv,png} and a summary line;
    returns the plot."""
    rows, ref = cosim.run(out)
    png = out / "coupled.png"
    shown = png.relative_to(ROOT) if png.is_relative_to(ROOT) else png
    print(f"Coupled Cone.fmu + Dog.fmu (scripts/cosim.py): locks at {cosim.lock_time(rows):.6f} s "
          f"(closed form {ref['t_lock']:.6f} s), E_loss of Cone {rows['E_cone'][-1]:.4g} J; "
          f"written {shown.with_suffix('.csv')}, .png")
    return png


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update-docs", action="store_true", help="also copy the plots to docs/")
    parser.add_argument("--fmu", type=Path, default=ROOT / "fmu" / "Cone.fmu", help="Cone FMU to simulate")
    parser.add_argument("--dog", type=Path, default=ROOT / "fmu" / "Dog.fmu", help="Dog FMU to simulate")
    parser.add_argument("--out", type=Path, default=ROOT / "out", help="output directory")
    args = parser.parse_args(argv)

    for fmu in (args.fmu, args.dog):
        if not fmu.is_file():
            sys.exit(f"{fmu} not found: run scripts/build first")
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
    print(f"  initial speeds    w_B = {result['w_B'][0] * RPM_PER_RAD_S:.1f} rpm, "
          f"w_F = {result['w_F'][0] * RPM_PER_RAD_S:.1f} rpm (slip {w0 * RPM_PER_RAD_S:.1f} rpm)")
    if t_first is None:
        print("  lock              none: the clutch is still slipping at the end")
    else:
        print(f"  lock              first locked sample at t = {t_first:.6f} s")
        if t_sharp is not None:
            print(f"                    slip extrapolated to zero at t = {t_sharp:.9f} s")
        print(f"  final speed       w_B = w_F = {result['w_B'][-1] * RPM_PER_RAD_S:.3f} rpm")
    print(f"  dissipated energy E_loss = {result['E_loss'][-1]:.6f} J at t = {result['time'][-1]:g} s")
    print(f"  written           {csv_path.relative_to(ROOT) if csv_path.is_relative_to(ROOT) else csv_path}, "
          f"{png_path.relative_to(ROOT) if png_path.is_relative_to(ROOT) else png_path}")

    dog_png = dog_gear_shift(args.dog, args.out)
    scenario_pngs = run_scenarios()
    coupled_png = coupled(args.out / "cosim")

    if args.update_docs:
        docs = ROOT / "docs"
        (docs / "scenarios").mkdir(parents=True, exist_ok=True)
        for png in (png_path, dog_png):
            shutil.copyfile(png, docs / png.name)
            print(f"  updated           docs/{png.name}")
        for png in scenario_pngs:
            shutil.copyfile(png, docs / "scenarios" / png.name)
            print(f"  updated           docs/scenarios/{png.name}")
        (docs / "cosim").mkdir(parents=True, exist_ok=True)
        shutil.copyfile(coupled_png, docs / "cosim" / coupled_png.name)
        print(f"  updated           docs/cosim/{coupled_png.name}")


if __name__ == "__main__":
    main()
