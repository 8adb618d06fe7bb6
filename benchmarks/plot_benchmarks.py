#!/usr/bin/python3
"""Charts and Markdown tables (results/TABLE.md) from the JSON the benchmark programs write.

  /usr/bin/python3 benchmarks/plot_benchmarks.py \
      --events benchmarks/results/bench_events.json \
      --accuracy benchmarks/results/speed_accuracy.json --out benchmarks/results

bench_events.json: Google Benchmark JSON with repetitions (median, min and max are taken over
the repetitions). Writes cost_per_event_vs_N.png, cells_vs_lists.png and speed_accuracy.png,
prints the tables.
"""
import argparse
import sys
import json
import os
import re
from collections import defaultdict
from math import nan

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


EVENT_COUNTERS = ("events_per_second", "collisions_per_second", "ns_per_event",
                  "events_per_collision", "cell_crossings_per_collision",
                  "shell_exits_per_collision", "partner_checks_per_event", "bytes_per_disk")


def load_events(path, keys=EVENT_COUNTERS):
    """{benchmark name: {counter: [values over repetitions]}} from the iteration entries."""
    runs = defaultdict(lambda: defaultdict(list))
    with open(path) as f:
        data = json.load(f)
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name = re.sub(r"/min_time:[0-9.]+$", "", b["run_name"])
        for key in keys:
            if key in b:
                runs[name][key].append(b[key])
    return runs, data.get("context", {})


def events_table(runs):
    lines = ["| benchmark | ns/event (median, min-max) | events/s | collisions/s | "
             "events/collision | cell crossings/collision | shell exits/collision | bytes/disk |",
             "|---|---|---|---|---|---|---|---|"]
    for name, c in runs.items():
        ns = np.array(c["ns_per_event"])
        lines.append(
            f"| {name} | {np.median(ns):.0f} ({ns.min():.0f}-{ns.max():.0f}) | "
            f"{np.median(c['events_per_second']) / 1e6:.2f} M | "
            f"{np.median(c['collisions_per_second']) / 1e6:.2f} M | "
            f"{np.median(c['events_per_collision']):.2f} | "
            f"{np.median(c['cell_crossings_per_collision']):.2f} | "
            f"{np.median(c.get('shell_exits_per_collision', [0.0])):.2f} | "
            f"{np.median(c['bytes_per_disk']):.0f} |")
    return "\n".join(lines)


def cells_against_lists(runs):
    """{scene: (cells collisions/s, {shell: lists collisions/s})} for every scene with both:
    the automatic cell size where it was measured, else cells of 1."""
    scenes = {}
    for name, c in runs.items():
        m = re.match(r"(.+)/lists:([0-9.]+)$", name)
        if m:
            scenes.setdefault(m.group(1), {})[float(m.group(2))] = np.median(
                c["collisions_per_second"])
    result = {}
    for scene, lists in scenes.items():
        cells = runs.get(scene + "/cell:auto") or runs.get(scene + "/cell:1")
        if cells:
            result[scene] = (np.median(cells["collisions_per_second"]), lists)
    return result


def lists_table(runs):
    """Which wins where: cells against the best neighbour-list shell, per scene."""
    lines = ["| scene | cells: collisions/s | best lists shell | lists: collisions/s | "
             "lists / cells |", "|---|---|---|---|---|"]
    for scene, (cells, lists) in cells_against_lists(runs).items():
        shell, best = max(lists.items(), key=lambda item: item[1])
        lines.append(f"| {scene} | {cells / 1e6:.2f} M | {shell:g} | {best / 1e6:.2f} M | "
                     f"{best / cells:.2f} |")
    return "\n".join(lines)


def load_floor(path):
    """{part: median ns} from bench_floor's JSON (floor/partner_check, queue_hold, collision)."""
    runs, _ = load_events(path, ("ns_per_operation",))
    return {name.split("/")[1]: np.median(c["ns_per_operation"]) for name, c in runs.items()}


FLOOR_SCENES = ("box_phi0.5/cell:auto", "box_phi0.05/cell:auto", "paper_r1_g1e-2/cell:auto",
                "paper_r0.99_g1e-3/cell:auto", "box_square_phi0.5/N:1000",
                "box_square_phi0.5/N:1000000")


def floor_table(runs, floor):
    """The cost of one event split into its parts at the floor (bench_floor, all in L1) and the
    rest (memory, branches, bookkeeping): the measured cost minus the floor."""
    lines = ["| benchmark | measured ns/event | partner checks/event | partner floor | "
             "exits floor | queue floor | collision floor | floor | the rest | measured / floor |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name in FLOOR_SCENES:
        c = runs.get(name)
        if not c or "partner_checks_per_event" not in c:
            continue
        ns = np.median(c["ns_per_event"])
        checks = np.median(c["partner_checks_per_event"])
        collisions = 1.0 / np.median(c["events_per_collision"])
        predictions = 1.0 + collisions  # also the queue updates per event
        parts = (checks * floor["partner_check"], predictions * floor["cell_exits"],
                 predictions * floor["queue_hold"], collisions * floor["collision"])
        total = sum(parts)
        lines.append(f"| {name} | {ns:.0f} | {checks:.1f} | " +
                     " | ".join(f"{p:.0f}" for p in parts) +
                     f" | {total:.0f} | {ns - total:.0f} | {ns / total:.1f} |")
    lines.append(f"\nFloor parts (ns, medians): partner check {floor['partner_check']:.1f}, "
                 f"cell exits {floor['cell_exits']:.1f}, queue hold (N = 5000) "
                 f"{floor['queue_hold']:.1f}, collision {floor['collision']:.1f}; predictions and "
                 "queue updates per event = 1 + collisions per event.")
    return "\n".join(lines)


def plot_cells_vs_lists(runs, out):
    compared = cells_against_lists(runs)
    boxes = sorted((float(re.match(r"box_phi([0-9.]+)$", s).group(1)), s)
                   for s in compared if re.match(r"box_phi([0-9.]+)$", s))
    columns = [s for s in compared if s.startswith("paper_")]
    if not boxes and not columns:
        return
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    if boxes:
        phi = [p for p, _ in boxes]
        left.plot(phi, [compared[s][0] / 1e6 for _, s in boxes], "k-o", label="cells (automatic size)")
        for shell in sorted({sh for _, s in boxes for sh in compared[s][1]}):
            left.plot(phi, [compared[s][1].get(shell, nan) / 1e6 for _, s in boxes], "--s",
                      label=f"lists, shell {shell:g}")
        left.set_xlabel("area fraction (closed elastic box, N = 5000)")
        left.set_ylabel("M collisions/s (median)")
        left.set_title("Boxes")
        left.grid(True, alpha=0.3)
        left.legend(fontsize=8)
    if columns:
        shells = sorted({sh for s in columns for sh in compared[s][1]})
        x = np.arange(len(columns))
        width = 0.8 / (len(shells) + 1)
        right.bar(x, [compared[s][0] / 1e6 for s in columns], width, color="k", label="cells")
        for k, shell in enumerate(shells):
            right.bar(x + (k + 1) * width, [compared[s][1].get(shell, nan) / 1e6 for s in columns],
                      width, label=f"lists, shell {shell:g}")
        right.set_xticks(x + 0.4 - width / 2, [s.replace("paper_", "") for s in columns])
        right.set_ylabel("M collisions/s (median)")
        right.set_title("The paper's columns (N = 5000)")
        right.legend(fontsize=8)
    fig.suptitle("Partners from cells against neighbour lists (one core)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cells_vs_lists.png"), dpi=120)


def plot_n_scan(runs, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    for phi in ("0.5", "0.2"):
        points = []
        for name, c in runs.items():
            m = re.match(rf"box_square_phi{phi}/N:(\d+)$", name)
            if m:
                ns = np.array(c["ns_per_event"])
                points.append((int(m.group(1)), np.median(ns), ns.min(), ns.max()))
        if not points:
            continue
        points.sort()
        n, med, lo, hi = map(np.array, zip(*points))
        ax.errorbar(n, med, yerr=[med - lo, hi - med], marker="o", capsize=3,
                    label=f"closed box, area fraction {phi}")
    ax.set_xscale("log")
    ax.set_xlabel("N (disks)")
    ax.set_ylabel("ns per event (median; bars: min-max)")
    ax.set_title("Cost per event against N (g = 0, elastic, cell size 1)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cost_per_event_vs_N.png"), dpi=120)


def accuracy_tables_and_plot(acc, out):
    lines = []
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    quantities = [("t_eff_error", "SE of T_eff [T0]"), ("k_bar_error", "SE of K-bar [T0]"),
                  ("t_fdr_error", "SE of T_FDR (FDR band fit) [T0]")]
    for case, marker in (("r1_equilibrium", "o"), ("r0.99", "s")):
        c = acc[case]
        lines.append(f"\n**{case}** (N = {c['scene']['particles']}, L = {c['scene']['width']}, "
                     f"g = {c['scene']['gravity']}, r = {c['scene']['restitution']}; response for "
                     f"T_FDR: dg/g = {c['reference_response']['relative_step']}, "
                     f"{c['reference_response']['realizations_per_sign']} realizations per sign, "
                     f"{c['reference_response']['cpu_seconds']:.0f} CPU s)\n")
        lines.append("| sweep | realizations | record [tau] | CPU s | T_eff | SE T_eff | K-bar | "
                     "SE K-bar | T_FDR | SE T_FDR | T_FDR / T_eff | SE |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for sweep, style in (("by_realizations", "-"), ("by_record_length", "--")):
            pts = sorted(c[sweep], key=lambda p: p["cpu_seconds"])
            for p in pts:
                lines.append(
                    f"| {sweep.replace('by_', '')} | {p['realizations']} | "
                    f"{p['record_length']:.0f} | {p['cpu_seconds']:.1f} | {p['t_eff']:.4f} | "
                    f"{p['t_eff_error']:.4f} | {p['k_bar']:.4f} | {p['k_bar_error']:.5f} | "
                    f"{p['fdr']['t_fdr']:.3f} | {p['fdr']['t_fdr_error']:.3f} | "
                    f"{p['fdr'].get('t_fdr_over_t_eff', nan):.3f} | "
                    f"{p['fdr'].get('t_fdr_over_t_eff_error', nan):.3f} |")
            cpu = np.array([p["cpu_seconds"] for p in pts])
            for ax, (key, label) in zip(axes.flat, quantities):
                values = [p["fdr"][key] if key == "t_fdr_error" else p[key] for p in pts]
                ax.loglog(cpu, values, style, marker=marker,
                          label=f"{case}, {sweep.replace('by_', 'more ').replace('_', ' ')}")
                ax.set_xlabel("CPU seconds (stationary runs)")
                ax.set_ylabel(label)
        if "response_by_step" in c:
            lines.append("\nResponse at equal cost (dg/g against the error of the linear-response "
                         "estimate; T_FDR from the 128-realization spectrum):\n")
            lines.append("| dg/g | realizations/sign | CPU s | chi'' statistical (rel. to peak) | "
                         "first-order term (rel.) | remainder dg/g x it (rel.) | T_FDR | SE T_FDR "
                         "| T_FDR / T_eff | SE |")
            lines.append("|---|---|---|---|---|---|---|---|---|---|")
            steps = c["response_by_step"]
            for p in steps:
                lines.append(
                    f"| {p['relative_step']} | {p['realizations_per_sign']} | "
                    f"{p['cpu_seconds']:.0f} | {p['chi2_statistical_relative']:.3f} | "
                    f"{p['chi2_first_order_relative']:.3f} | {p['chi2_remainder_relative']:.4f} | "
                    f"{p['t_fdr']:.3f} | {p['t_fdr_error']:.3f} | "
                    f"{p.get('t_fdr_over_t_eff', nan):.3f} | {p.get('t_fdr_over_t_eff_error', nan):.3f} |")
            lines.append("\nResponse, more realizations at dg/g = 0.2:\n")
            lines.append("| realizations/sign | CPU s | T_FDR | SE T_FDR | T_FDR / T_eff | SE |")
            lines.append("|---|---|---|---|---|---|")
            for p in c["response_by_realizations"]:
                lines.append(f"| {p['realizations_per_sign']} | {p['cpu_seconds']:.0f} | "
                             f"{p['t_fdr']:.3f} | {p['t_fdr_error']:.3f} | "
                             f"{p.get('t_fdr_over_t_eff', nan):.3f} | {p.get('t_fdr_over_t_eff_error', nan):.3f} |")
            if case != "r1_equilibrium":
                continue
            ax = axes.flat[3]
            dg = np.array([p["relative_step"] for p in steps])
            ax.loglog(dg, [p["chi2_statistical_relative"] for p in steps], "-o",
                      label="chi'' statistical error (rel. to peak)")
            ax.loglog(dg, [p["chi2_remainder_relative"] for p in steps], "-s",
                      label="finite-dg remainder (rel.)")
            ax.loglog(dg, [abs(p["t_fdr"] - 1.0) for p in steps], ":^",
                      label="|T_FDR - T0| (exact: 1)")
            ax.loglog(dg, [p["t_fdr_error"] for p in steps], "--v", label="SE of T_FDR")
            ax.set_xlabel("dg/g (equal cost: %d realizations per sign)"
                          % steps[0]["realizations_per_sign"])
            ax.set_ylabel("error")
            ax.set_title("r = 1 response: step size at equal cost")
            ax.legend(fontsize=7)
    for ax in list(axes.flat)[:3]:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes.flat[3].grid(True, which="both", alpha=0.3)
    fig.suptitle("Speed against accuracy (quick-scale columns N = 200; CPU seconds, all threads)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "speed_accuracy.png"), dpi=110)
    lines.append(f"\nTotal: {acc['total_cpu_seconds']:.0f} CPU s.")
    return "\n".join(lines)


def write_table(path, text, command):
    """The generated report: `text` under a line that says how it was made (never by hand)."""
    with open(path + ".tmp", "w") as f:
        f.write(f"# Benchmark tables\n\nGenerated by `{command}`: do not edit.\n\n{text}\n")
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--events")
    parser.add_argument("--accuracy")
    parser.add_argument("--out", default=".")
    parser.add_argument("--floor", help="with --events: bench_floor's JSON, for the floor table")
    parser.add_argument("--table", help="with --events: write the tables into this Markdown file")
    args = parser.parse_args()
    if args.events:
        runs, context = load_events(args.events)
        text = (f"Version {context.get('gfdr_version', '(not recorded)')} on "
                f"{context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz, measured "
                f"{context.get('date')}.\n\n" + events_table(runs))
        if cells_against_lists(runs):
            text += "\n\nCells against neighbour lists (collisions/s, medians):\n\n" + lists_table(runs)
        if args.floor:
            text += ("\n\nHow far from the floor (bench_floor, "
                     f"{os.path.basename(args.floor)}):\n\n" + floor_table(runs, load_floor(args.floor)))
        print(text)
        if args.table:
            inputs = f"--events results/{os.path.basename(args.events)}" + (
                f" --floor results/{os.path.basename(args.floor)}" if args.floor else "")
            write_table(args.table, text, f"plot_benchmarks.py {inputs} --table results/"
                        f"{os.path.basename(args.table)}")
        plot_n_scan(runs, args.out)
        plot_cells_vs_lists(runs, args.out)
    if args.accuracy:
        with open(args.accuracy) as f:
            print(accuracy_tables_and_plot(json.load(f), args.out))


if __name__ == "__main__":
    main()
