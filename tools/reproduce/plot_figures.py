#!/usr/bin/env python3
"""Draws figN.png from each figN.json that reproduce wrote (panels of series, see figures.cpp),
and fig11_ratio.png: kappa(omega_hat) = prediction / chi'' per restitution, from the "ratio" of
each Fig. 11 panel.

Usage: plot_figures.py FIGURES_DIR
"""
import json
import os
import pathlib
import sys

# Built copies have gfdr_plot.py beside them; the source tree keeps it in tools/lib/plotting.
_here = os.path.dirname(os.path.realpath(__file__))
if not os.path.exists(os.path.join(_here, "gfdr_plot.py")):
    sys.path.insert(0, os.path.join(_here, "..", "lib", "plotting"))

import gfdr_plot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def draw_series(ax, s):
    x, y, err = s["x"], s["y"], s.get("yerr")
    style = s["style"]
    if style == "disks":
        # Disk centres; x is stretched to the column's width (a true aspect ratio would make
        # a narrow column a line).
        ax.scatter(x, y, s=0.5, color="k", marker=".", linewidths=0)
        ax.set_xlim(min(x), max(x))
    elif style in ("line", "dashed", "dotted"):
        dash = {"line": "-", "dashed": "--", "dotted": ":"}[style]
        ax.plot(x, y, dash, label=s["label"], lw=1.5)
    elif err is not None:
        ax.errorbar(x, y, yerr=err, fmt="o", ms=3, capsize=1.5, label=s["label"], lw=0.8)
    else:
        ax.plot(x, y, "o", ms=3, label=s["label"])


def draw(path):
    figure = json.loads(path.read_text())
    panels = figure["panels"]
    columns = min(len(panels), 3)
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(max(5 * columns, 7.5), 3.8 * rows + 0.4),
                             squeeze=False)
    for ax, p in zip(axes.flat, panels):
        for s in p["series"]:
            draw_series(ax, s)
        ax.set_xscale(p["xscale"])
        if p["xscale"] == "linear":
            # Restitutions 0.99 ... 0.999 need five digits a tick: fewer ticks keep them apart.
            ax.xaxis.set_major_locator(MaxNLocator(nbins=5))
        ax.set_yscale(p["yscale"])
        ax.set_xlabel(p["xlabel"])
        ax.set_ylabel(p["ylabel"])
        if p["title"]:
            ax.set_title(p["title"], fontsize=10)
        if any(s["style"] != "disks" for s in p["series"]):
            ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    scale = figure.get("scale", "")
    title = f"Fig. {figure['figure']}: {figure['title']}"
    if scale != "paper":
        title += f"  [{scale.upper()} scale]"
    fig.suptitle(title, fontsize=11)
    gfdr_plot.save(fig, path.with_suffix(".png"), dpi=110)


def draw_ratio(path):
    """fig11_ratio.png beside fig11.json: one panel per restitution that has a ratio."""
    figure = json.loads(path.read_text())
    panels = [p for p in figure["panels"] if isinstance(p.get("ratio"), dict)]
    if not panels:
        return
    columns = min(len(panels), 3)
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 3.4 * rows + 0.4),
                             squeeze=False, sharey=True)
    for ax, p in zip(axes.flat, panels):
        r = p["ratio"]
        keep = [i for i, w in enumerate(r["omega_hat"]) if w <= 8.0 and r["kappa"][i] is not None]
        ax.errorbar([r["omega_hat"][i] for i in keep], [r["kappa"][i] for i in keep],
                    yerr=[r["kappa_error"][i] for i in keep], fmt="o", ms=3, capsize=1.5, lw=0.8)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_ylim(0.0, 3.0)
        ax.set_xlabel("omega_hat")
        ax.set_ylabel("prediction / chi''")
        ax.set_title(p["title"], fontsize=10)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    title = "Fig. 11: kappa(omega) = FDR prediction through the window / chi''"
    if figure.get("scale", "") != "paper":
        title += f"  [{figure.get('scale', '').upper()} scale]"
    fig.suptitle(title, fontsize=11)
    gfdr_plot.save(fig, path.with_name("fig11_ratio.png"), dpi=110)


def main():
    folder = pathlib.Path(sys.argv[1])
    for path in sorted(folder.glob("fig*.json")):
        draw(path)
    if (folder / "fig11.json").exists():
        draw_ratio(folder / "fig11.json")


if __name__ == "__main__":
    main()
