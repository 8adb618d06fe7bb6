"""Plotting helpers shared by verify (plot_case.py), analyze (plot_analysis.py) and reproduce
(plot_figures.py): the project's TSV tables as numpy columns, error bands, the FDR panel and
PNG saving. CMake copies this file beside each script; run from the source tree, each script
finds it here.

Run with Debian's /usr/bin/python3 (the python3 first on PATH may not see Debian's matplotlib).
"""
import json
import math
import os

import matplotlib

# Before pyplot is imported: the scripts run without a display.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FLUCTUATION_COLOR = "C0"
RESPONSE_COLOR = "C3"
DPI = 120


def read_table(path):
    """A TSV table as {column name: numpy array}, in the header's order, or None if absent.

    Lines starting with '#' are comments, blank lines are skipped, the first other line names
    the columns; a unit suffix such as "omega[1/tau]" is dropped from the name. Values are
    floats ('nan' and 'inf' allowed)."""
    if not os.path.exists(path):
        return None
    header, rows = None, []
    with open(path) as handle:
        for number, line in enumerate(handle, start=1):
            if line.startswith("#") or not line.strip():
                continue
            fields = [field.strip() for field in line.rstrip("\n").split("\t")]
            if header is None:
                header = [field.split("[")[0] for field in fields]
                continue
            if len(fields) != len(header):
                raise ValueError(f"{path}:{number}: {len(fields)} fields, header has {len(header)}")
            rows.append([float(field) for field in fields])
    if header is None:
        raise ValueError(f"{path}: no header line")
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}


def read_summary(directory):
    """summary.json of an output folder as a dict ({} if absent)."""
    path = os.path.join(directory, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as handle:
        return json.load(handle)


def error_column(table, name):
    """The name of `name`'s error column in `table`, or None. The project writes the pairs as
    name/name_error, name/name_err and name_measured/name_error."""
    candidates = [name + "_error", name + "_err"]
    if name.endswith("_measured"):
        candidates.insert(0, name[: -len("_measured")] + "_error")
    for candidate in candidates:
        if candidate in table:
            return candidate
    return None


def is_error_column(table, name):
    """Whether `name` is the error column of another column of `table`."""
    return any(error_column(table, other) == name for other in table if other != name)


def band(ax, x, y, error, color, label=None, lw=1.0, alpha=0.3):
    """y against x as a line inside its +-error band."""
    x, y, error = (np.asarray(v, dtype=float) for v in (x, y, error))
    ax.fill_between(x, y - error, y + error, color=color, alpha=alpha, lw=0)
    ax.plot(x, y, color=color, lw=lw, label=label)


def errorbar_or_line(ax, table, x_name, name, label=None, **style):
    """Column `name` against `x_name`: points with error bars if `table` holds its error column,
    else a line."""
    error = error_column(table, name)
    label = name if label is None else label
    if error is None:
        ax.plot(table[x_name], table[name], "-", lw=1, label=label, **style)
    else:
        ax.errorbar(table[x_name], table[name], yerr=table[error], fmt="o", ms=2.5, lw=0.8,
                    capsize=1.5, label=label, **style)


def threshold_lines(ax, threshold, label=None):
    """Dashed lines at +-threshold (none if threshold is None or not finite)."""
    if threshold is None or not math.isfinite(threshold):
        return
    label = label if label else f"$\\pm${threshold:.2f}"
    for sign in (1, -1):
        ax.axhline(sign * threshold, color="C3", lw=0.8, ls="--", label=label if sign > 0 else None)


def z_panel(ax, x, z, threshold=None, used=None, threshold_label=None):
    """z-scores against x: every bin as points, or with `used` (a mask) the used ones as black
    points on a grey line through all; dashed lines at +-threshold."""
    x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
    ax.axhline(0, color="0.6", lw=0.5)
    if used is None:
        ax.plot(x, z, "o", ms=2.5, color="k")
    else:
        used = np.asarray(used) > 0
        ax.plot(x, z, color="0.5", lw=0.6)
        ax.plot(x[used], z[used], "o", ms=3, color="k", label="in band statistic")
    threshold_lines(ax, threshold, threshold_label)
    ax.set_ylabel("z")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)


def fdr_panel(main_ax, z_ax, x, fluctuation, fluctuation_error, response, response_error,
              fluctuation_label=r"$\omega S(\omega)/2k_BT$", response_label=r"$\chi''(\omega)$",
              z=None, threshold=None, used=None, band_range=None, threshold_label=None):
    """Both sides of the FDR against frequency, each in its error band, on `main_ax`, and their
    z-scores on `z_ax` (skipped when z is None). band_range (low, high) shades the band the
    statistic is taken over."""
    band(main_ax, x, fluctuation, fluctuation_error, FLUCTUATION_COLOR, fluctuation_label)
    band(main_ax, x, response, response_error, RESPONSE_COLOR, response_label)
    main_ax.legend()
    axes = [main_ax]
    if z is not None and z_ax is not None:
        z_panel(z_ax, x, z, threshold, used, threshold_label)
        axes.append(z_ax)
    if band_range:
        for ax in axes:
            ax.axvspan(band_range[0], band_range[1], color="0.93", zorder=0)


def fdr_figure(figsize=(6.4, 6.0)):
    """A figure for fdr_panel: the FDR above, its z-scores below on the same x."""
    return plt.subplots(2, 1, figsize=figsize, sharex=True, gridspec_kw={"height_ratios": [3, 1]})


def save(fig, path, dpi=DPI, top=1.0):
    """Writes `fig` to `path` as PNG through a temporary renamed into place, so a failure never
    leaves half a file; then closes it. The panels are laid out below `top` (a fraction of the
    height, room for a headline): by the figure's layout engine if it has one, else tight."""
    directory, name = os.path.split(os.path.abspath(path))
    temporary = os.path.join(directory, "." + name + ".tmp.png")
    try:
        engine = fig.get_layout_engine()
        if engine is None:
            fig.tight_layout(rect=(0, 0, 1, top))
        else:
            engine.set(rect=(0, 0, 1, top))
        fig.savefig(temporary, dpi=dpi, format="png")
        os.replace(temporary, path)
    finally:
        plt.close(fig)
        if os.path.exists(temporary):
            os.remove(temporary)
