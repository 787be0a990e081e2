"""The summary plots beside a sweep's table: one PNG per metric over the swept parameters,
in the display units the FMU declares, and the removal of an earlier sweep's plots.
"""

import contextlib
import csv
from pathlib import Path

import numpy as np

from .run import LOCK_COLUMNS


def display(model_description, variable):
    """(factor, offset, unit) that turn the variable's SI values into the display unit it
    declares (rpm for speeds, deg for angles, mm, degC), as the table is in SI; (1, 0, unit)
    without one."""
    unit = getattr(variable, "unit", None) or (variable.declaredType.unit if variable.declaredType else None)
    shown = getattr(variable, "displayUnit", None)
    for definition in model_description.unitDefinitions:
        if definition.name == unit:
            for d in definition.displayUnits:
                if d.name == shown:
                    return d.factor, d.offset, shown
    return 1.0, 0.0, unit


def unit_label(unit):
    """'[unit]' for an axis label ('[-]' for a dimensionless or unitless variable)."""
    return f"[{unit}]" if unit and unit != "1" else "[-]"


def metric_text(column, model_description, config):
    """(axis label with unit, one-line description, factor, offset) of a metric column: its
    values times factor plus offset are in the label's unit."""
    if column == "t_lock_interp":
        return "lock time [s]", "slip zero crossing, extrapolated from the last two slipping samples", 1.0, 0.0
    if column == "t_lock_sample":
        return "lock time [s]", "first communication point with locked = true", 1.0, 0.0
    variable = next(v for v in model_description.modelVariables if v.name == column.removesuffix("_end"))
    factor, offset, unit = display(model_description, variable)
    label = f"{variable.name} at t = {config.stop_time:g} s {unit_label(unit)}"
    return label, variable.description or "", factor, offset


def remove_plots(out_path, columns):
    """Removes the plots next to the table `out_path` of an earlier sweep (of whatever FMU or
    outputs: by the old table's columns) and of this one's `columns`, so that the folder never
    shows one sweep's plots beside another's table."""
    out_path = Path(out_path)
    old = []
    if out_path.is_file():
        with contextlib.suppress(Exception):  # an unreadable old table has no plots to find
            if out_path.suffix == ".parquet":
                import pyarrow.parquet

                old = pyarrow.parquet.read_schema(out_path).names
            else:
                with open(out_path, newline="", encoding="utf-8") as f:
                    old = next(csv.reader(f))
    for column in set(old) | set(columns):
        out_path.with_name(f"{out_path.stem}_{column}.png").unlink(missing_ok=True)


def plot_summary(table, swept, model_description, config, out_path, metrics):
    """One PNG per metric next to `out_path` (results.parquet -> results_<metric>.png) over
    the first two swept parameters: a heat map for a two-parameter grid, a scatter plot
    coloured by the metric otherwise, a line over a single parameter. Returns the paths."""
    # Imported here, not at the top: only plotting needs matplotlib; the simulations, on Dask
    # workers or in the tests, do not load it.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    variables = {v.name: v for v in model_description.modelVariables}
    x_name, y_name = (list(swept) + [None])[:2]

    def shown(name):
        """The swept parameter's values and axis label in its display unit."""
        factor, offset, unit = display(model_description, variables[name])
        return table[name].to_numpy(dtype=float) * factor + offset, f"{name} {unit_label(unit)}"

    x, x_label = shown(x_name)
    y, y_label = (None, None) if y_name is None else shown(y_name)
    error = (table["status"] == "error").to_numpy()
    # A heat map needs every (x, y) exactly once: a two-parameter grid.
    heat_map = y is not None and len(table) == len(set(x)) * len(set(y)) == len(set(zip(x, y)))
    never_locked = table["t_lock_sample"].isna().to_numpy() if "t_lock_sample" in table else None
    paths = []
    for metric in metrics:
        label, description, factor, offset = metric_text(metric, model_description, config)
        z = table[metric].to_numpy(dtype=float, na_value=np.nan) * factor + offset
        missing = np.isnan(z) & ~error
        is_time = metric in LOCK_COLUMNS
        if metric in LOCK_COLUMNS and np.all(never_locked[missing]):
            missing_text = f"no lock before t = {config.stop_time:g} s"
        else:
            missing_text = "no value"
        fig, ax = plt.subplots(figsize=(7.5, 5.6), constrained_layout=True)
        if y is None:
            order = np.argsort(x)
            ax.plot(x[order], z[order], marker="o", color="C0", clip_on=False)  # a lock at 0 shows
            ax.set_ylabel(label)
            y_range = ax.get_ylim()
            if is_time:
                # A time is never negative: the axis starts at 0 (a lock at once is on it),
                # and a run that does not lock, later than any lock, is marked at the top.
                top = y_range[1] if np.any(z > 0) else config.stop_time
                y_range = (0.0, top)
                y_marks = np.full(len(x), top)
            else:
                # Runs without a value are marked along the bottom edge.
                y_marks = np.full(len(x), y_range[0])
        elif heat_map:
            xs, ys = np.unique(x), np.unique(y)
            image = np.full((len(ys), len(xs)), np.nan)
            image[np.searchsorted(ys, y), np.searchsorted(xs, x)] = z
            ax.set_facecolor("0.85")  # the colour of the NaN cells, which are left empty
            mesh = ax.pcolormesh(xs, ys, image, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=label)
            annotate_cells(ax, mesh, xs, ys, image)
            y_marks = y
        else:
            ok = ~np.isnan(z)
            points = ax.scatter(x[ok], y[ok], c=z[ok], s=22, cmap="viridis")
            fig.colorbar(points, ax=ax, label=label)
            y_marks = y
        handles = []
        if missing.any() and heat_map:
            handles.append(Patch(facecolor="0.85", edgecolor="0.6", label=missing_text))
        elif missing.any():
            ax.scatter(x[missing], y_marks[missing], s=22, facecolors="none", edgecolors="0.45", clip_on=False)
            handles.append(Line2D([], [], marker="o", markerfacecolor="none", markeredgecolor="0.45",
                                  linestyle="", label=missing_text))
        if error.any():
            ax.scatter(x[error], y_marks[error], marker="x", color="k", s=30, clip_on=False)
            handles.append(Line2D([], [], marker="x", color="k", linestyle="",
                                  label="rejected by the FMU (see the error column)"))
        if y is None:
            ax.set_ylim(y_range)  # the marks must not widen the range
        if handles:
            ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
        ax.set_xlabel(x_label)
        if y is not None:
            ax.set_ylabel(y_label)
        fig.suptitle(f"{model_description.modelName}: {label.rsplit(' [', 1)[0]}, {len(table)} simulations")
        ax.set_title(description, fontsize=9, color="0.3")
        path = Path(out_path).with_name(f"{Path(out_path).stem}_{metric}.png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths


def annotate_cells(ax, mesh, xs, ys, image):
    """Writes each cell's value into a heat map that is small enough to read them."""
    if len(xs) > 12 or len(ys) > 12:
        return
    for (i, j), value in np.ndenumerate(image):
        if np.isnan(value):
            continue
        # Dark text on the light end of the colour map, white on the dark end.
        r, g, b, _ = mesh.cmap(mesh.norm(value))
        colour = "k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w"
        ax.text(xs[j], ys[i], f"{value:.3g}", ha="center", va="center", fontsize=7.5, color=colour)
