#!/usr/bin/python3
"""DIR/plot.png: one picture of a verify output folder's claim, drawn from its tables and
checks, chosen by the case named in DIR/summary.json. An unknown case gets every table, one
panel each (the first column against the others, errors as bars where a column has an *_error
partner).

Usage: /usr/bin/python3 verification/plot_case.py DIR
"""
import glob
import math
import os
import re
import sys
import textwrap

# Built copies have gfdr_plot.py beside them; the source tree keeps it in tools/lib/plotting.
_here = os.path.dirname(os.path.realpath(__file__))
if not os.path.exists(os.path.join(_here, "gfdr_plot.py")):
    sys.path.insert(0, os.path.join(_here, "..", "tools", "lib", "plotting"))

import gfdr_plot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter  # noqa: E402

OMEGA_HAT = r"$\hat\omega = \omega c/g$"
# boltzmann_profile.cpp's dilute column (m = k_B T0 = 1): its scale height is 1/g.
DILUTE_GRAVITY = 0.05


def table(directory, name):
    """DIR/name.tsv; a case's picture needs its tables, so a missing one is an error."""
    path = os.path.join(directory, name + ".tsv")
    columns = gfdr_plot.read_table(path)
    if columns is None:
        raise FileNotFoundError(path)
    return columns


def find_check(summary, quantity):
    """The check whose quantity starts with `quantity`, or None."""
    for check in summary.get("checks", []):
        if check["quantity"].startswith(quantity):
            return check
    return None


def check_threshold(summary, quantity):
    """The threshold of find_check's check, or None."""
    check = find_check(summary, quantity)
    return None if check is None else check["threshold"]


def describe(check):
    """'measured ± error, expected e: z = .., |z| < threshold' of a check ('' if absent)."""
    if check is None:
        return ""
    z = check["z"]
    z_text = "z = n/a" if z is None else f"z = {z:.2f}"
    return (f"{check['measured']:.4g} ± {check['error']:.2g}, expected {check['expected']:.4g}: "
            f"{z_text}, |z| < {check['threshold']:.2f}")


def headline(fig, summary, claim, details):
    """The claim in words as the figure's title, the checks behind it and the verdict below it;
    returns the fraction of the height left for the panels."""
    passed = summary.get("passed")
    verdict = {True: "all checks passed", False: "CHECKS FAILED"}.get(passed, "")
    # The details quote checks: a summary without them gets the claim alone.
    lines = [line for line in details if line] if summary.get("checks") else []
    if verdict:
        lines.append(f"{verdict} ({summary.get('scale', '?')} scale, "
                     f"seed {summary.get('seed', '?')})")
    # Heights in inches, as fractions of the figure's: the title, then one per line of text.
    height = fig.get_figheight()
    title, line, margin = 12 * 1.4 / 72, 8.5 * 1.25 / 72, 0.08
    fig.suptitle(claim, fontsize=12, fontweight="bold", y=1 - margin / height, va="top")
    fig.text(0.5, 1 - (margin + title) / height, "\n".join(lines), ha="center", va="top",
             fontsize=8.5, color="C3" if passed is False else "k")
    return 1 - (margin + title + line * len(lines) + margin) / height


def r1_equilibrium(directory, summary):
    """The FDR at r = 1: both sides against omega_hat and their z-scores; below, if their
    tables are there, the same claim as a sum rule and in time, and the step relaxations the
    response comes from."""
    fdr = table(directory, "fdr")
    extras = [(columns, panel) for columns, panel in (
        (gfdr_plot.read_table(os.path.join(directory, "sum_rule.tsv")), sum_rule_panel),
        (gfdr_plot.read_table(os.path.join(directory, "fdr_in_time.tsv")), fdr_in_time_panel),
        (gfdr_plot.read_table(os.path.join(directory, "relaxation.tsv")), relaxation_panel))
        if columns is not None]
    fig = plt.figure(figsize=(11, 10.5 if extras else 8), layout="constrained")
    grid = fig.add_gridspec(3 if extras else 2, max(len(extras), 1),
                            height_ratios=[3.2, 1.1, 1.9] if extras else [3.2, 1.1])
    main = fig.add_subplot(grid[0, :])
    zs = fig.add_subplot(grid[1, :], sharex=main)
    gfdr_plot.fdr_panel(
        main, zs, fdr["omega_hat"], fdr["lhs_T0"], fdr["lhs_error"], fdr["chi2_imag"],
        fdr["chi2_imag_error"],
        fluctuation_label=r"fluctuation: $\omega S(\omega)/2k_BT_0$",
        response_label=r"response: $\chi''(\omega)$ from $\pm\Delta g$ steps",
        z=fdr["z_score"], threshold=2.0,
        threshold_label=r"$\pm 2$ (a guide: the check is the band's $\chi^2$)")
    main.plot(fdr["omega_hat"], fdr["fdr_window_T0"], "k--", lw=0.8,
              label=r"$\omega S/2k_BT_0$ through the response window (tested)")
    main.legend(fontsize=9)
    main.set_ylabel(r"[$\sigma^2/k_BT_0$]")
    # Log: the peak and the rise below it take most of the width, the tail the rest.
    main.set_xscale("log")
    main.xaxis.set_major_locator(FixedLocator([0.5, 1, 2, 5, 10]))
    main.xaxis.set_major_formatter(ScalarFormatter())
    main.xaxis.set_minor_formatter(NullFormatter())
    plt.setp(main.get_xticklabels(), visible=False)
    zs.set_ylabel(r"z ($\chi''$ vs window)")
    zs.set_xlabel(OMEGA_HAT)
    for k, (columns, panel) in enumerate(extras):
        panel(fig.add_subplot(grid[2, k]), columns)

    t_fdr = find_check(summary, "T_FDR:")
    band_check = find_check(summary, "FDR band:")
    top = headline(fig, summary, r"r = 1 equilibrium: $\omega S(\omega)/2k_BT_0 = \chi''(\omega)$"
                   r" over the measured band, $T_{\rm eff} = T_0$", [
                       "T_FDR/T0 = " + describe(t_fdr),
                       "band: " + band_check["note"] if band_check else "",
                       "T_eff/T0 = M<Vz²> = " + describe(find_check(summary, "T_eff ="))])
    return fig, top


def sum_rule_panel(ax, sum_rule):
    """First moments of both sides of the FDR below each cutoff, in units of their limit."""
    shift = 0.08
    cutoff = sum_rule["cutoff_hat"]
    ax.errorbar(cutoff - shift, sum_rule["response"], yerr=sum_rule["response_error"], fmt="o",
                ms=4, capsize=2, color=gfdr_plot.RESPONSE_COLOR, label=r"$\int\omega\chi''$")
    ax.errorbar(cutoff + shift, sum_rule["fluctuation"], yerr=sum_rule["fluctuation_error"],
                fmt="s", ms=4, capsize=2, color=gfdr_plot.FLUCTUATION_COLOR,
                label=r"$\int\omega\,(\omega S/2k_BT_{\rm eff})$")
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":", label=r"limit $\pi/2M$")
    ax.set_xlabel(r"cutoff $\hat\omega_c$")
    ax.set_ylabel(r"first moment [$\pi/2M$]")
    ax.set_title(r"sum rule below $\hat\omega_c$ (checked at 4)", fontsize=9)
    ax.legend(fontsize=7)


def fdr_in_time_panel(ax, in_time):
    """R(t) from the steps against (C(0) - C(t)) / k_B T_eff."""
    gfdr_plot.band(ax, in_time["lag_hat"], in_time["response"], in_time["response_error"],
                   gfdr_plot.RESPONSE_COLOR, r"$R(t)$ from steps")
    gfdr_plot.band(ax, in_time["lag_hat"], in_time["fluctuation"], in_time["fluctuation_error"],
                   gfdr_plot.FLUCTUATION_COLOR, r"$(C(0)-C(t))/k_BT_{\rm eff}$")
    ax.set_xlabel(r"lag $t\,g/c$")
    ax.set_ylabel(r"[$\sigma^2/k_BT_0$]")
    ax.set_title("the FDR in time", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")


def relaxation_panel(ax, relaxation):
    """<Z>_t - Z_inf after each sign of the step."""
    gfdr_plot.band(ax, relaxation["t"], relaxation["u_plus"], relaxation["u_plus_error"], "C2",
                   r"$g \to g(1+\Delta g/g)$")
    gfdr_plot.band(ax, relaxation["t"], relaxation["u_minus"], relaxation["u_minus_error"], "C4",
                   r"$g \to g(1-\Delta g/g)$")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel(r"$t$ since the step [$\tau$]")
    ax.set_ylabel(r"$\langle Z\rangle_t - Z_\infty$ [$\sigma$]")
    ax.set_title(r"step relaxations ($\chi''$'s input)", fontsize=9)
    ax.legend(fontsize=7)


def boltzmann_profile(directory, summary):
    """n(z) of the dense column against the hydrostatic (Henderson EOS) and the ideal-gas
    profiles, with the z-scores the check takes the worst of; the dilute column against the
    barometric law, and their ratio."""
    dense = table(directory, "dense_profile")
    dilute = table(directory, "dilute_profile")
    fig = plt.figure(figsize=(12, 8), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[2.4, 1])
    z = dense["z_sigma"]
    hydrostatic = dense["density_hydrostatic_henderson"]
    # The bins the check compares (boltzmann_profile.cpp): above the wall's layering and up to
    # the 2% density level.
    tested = (z >= 4.0) & (hydrostatic >= 0.02 * hydrostatic[0]) & (dense["density_error"] > 0)

    ax = fig.add_subplot(grid[0, 0])
    ax.errorbar(z, dense["density_measured"], yerr=dense["density_error"], fmt="o", ms=2.5,
                color="k", label="measured", zorder=3)
    ax.plot(z, hydrostatic, color="C3", lw=1.2, label="hydrostatic, Henderson EOS (claim)",
            zorder=4)
    ax.plot(z, dense["density_ideal_barometric"], "C0--", lw=1, label="ideal-gas barometric")
    shade_untested(ax, z, tested)
    ax.set_yscale("log")
    ax.set_ylabel(r"$n(z)$ [$\sigma^{-2}$]")
    ax.set_title(r"dense column ($N_z$ = 20, g = 0.02)", fontsize=10)
    ax.legend(fontsize=8)
    low = dense["density_measured"][tested].min() if tested.any() else None
    if low:
        ax.set_ylim(bottom=0.3 * low)

    zs = fig.add_subplot(grid[1, 0], sharex=ax)
    threshold = check_threshold(summary, "dense: n(z) vs hydrostatic")
    gfdr_plot.z_panel(zs, z[tested], dense["z_score"][tested], threshold,
                      threshold_label="threshold (Bonferroni)")
    # The untested bins in grey; the layered ones at the wall fall off the axis.
    zs.plot(z[~tested], dense["z_score"][~tested], "o", ms=2.5, color="0.7")
    limit = z_limit(dense["z_score"][tested], threshold)
    zs.set_ylim(-limit, limit)
    shade_untested(zs, z, tested)
    zs.set_xlabel(r"$z$ [$\sigma$]")
    zs.set_ylabel("z vs hydrostatic")

    zd = dilute["z_sigma"]
    ax = fig.add_subplot(grid[0, 1])
    ax.errorbar(zd, dilute["density_measured"], yerr=dilute["density_error"], fmt="o", ms=2.5,
                color="k", label="measured", zorder=3)
    ax.plot(zd, dilute["density_barometric"], color="C3", lw=1.2, zorder=4,
            label=r"ideal-gas barometric $\propto e^{-mgz/k_BT_0}$")
    # The check: the decay rate between 1 and 5 scale heights k_BT0/mg above the wall contact.
    scale_height = 1.0 / DILUTE_GRAVITY
    window = (0.5 + scale_height, 0.5 + 5 * scale_height)
    ax.axvspan(*window, color="0.93", zorder=0, label="rate measured here")
    ax.set_yscale("log")
    ax.set_ylabel(r"$n(z)$ [$\sigma^{-2}$]")
    ax.set_title(r"dilute column ($N_z$ = 0.25, g = 0.05)", fontsize=10)
    ax.legend(fontsize=8)

    ratio_ax = fig.add_subplot(grid[1, 1], sharex=ax)
    ratio = dilute["density_measured"] / dilute["density_barometric"]
    ratio_ax.errorbar(zd, ratio, yerr=dilute["density_error"] / dilute["density_barometric"],
                      fmt="o", ms=2.5, color="k")
    ratio_ax.axhline(1.0, color="C3", lw=1)
    ratio_ax.axvspan(*window, color="0.93", zorder=0)
    ratio_ax.set_xlabel(r"$z$ [$\sigma$]")
    ratio_ax.set_ylabel("measured / ideal barometric")

    top = headline(fig, summary, "r = 1 column at rest: n(z) is barometric where dilute, "
                   "hydrostatic (Henderson EOS) where dense", [
                       "dilute: barometric rate mg/k_BT0 [1/σ] = "
                       + describe(find_check(summary, "dilute: barometric")),
                       "dense: worst z vs hydrostatic "
                       + worst_text(find_check(summary, "dense: n(z) vs hydrostatic"))
                       + ";  vs ideal gas (must fail) "
                       + worst_text(find_check(summary, "POWER dense: n(z) vs ideal"))])
    return fig, top


def shade_untested(ax, z, tested):
    """Greys the heights a check leaves out (below the first and above the last tested bin)."""
    if not tested.any():
        return
    ax.axvspan(z.min(), z[tested].min(), color="0.92", zorder=0, lw=0)
    ax.axvspan(z[tested].max(), z.max(), color="0.92", zorder=0, lw=0)


def z_limit(z, threshold):
    """A z axis that shows the threshold and every tested bin (untested ones may fall off)."""
    finite = np.abs(z[np.isfinite(z)])
    largest = finite.max() if finite.size else 0.0
    return 1.25 * max(largest, threshold or 0.0, 1.0)


def score_axis(ax, z, threshold):
    """A z panel's frame for points already drawn: zero, the check's +-threshold, limits."""
    ax.axhline(0, color="0.6", lw=0.5)
    gfdr_plot.threshold_lines(ax, threshold, "threshold (Bonferroni)")
    limit = z_limit(z, threshold)
    ax.set_ylim(-limit, limit)
    ax.set_ylabel("z")
    ax.legend(fontsize=8)


def worst_text(check):
    """A worst-z check's measured z and its threshold ('' if absent)."""
    if check is None:
        return ""
    measured = check["measured"]
    return f"{measured:.3g} (threshold ±{check['threshold']:.2f})"


def gaussian_bin_density(v, width, variance):
    """The normal density of zero mean and `variance`, averaged over the bin of centre v."""
    s = math.sqrt(2.0 * variance)
    return np.array([0.5 * (math.erf((x + width / 2) / s) - math.erf((x - width / 2) / s))
                     for x in v]) / width


def equipartition_r1(directory, summary):
    """<m v^2>(z) of both components against k_B T0 with their z-scores, and P(v) against the
    Maxwellian with theirs."""
    heights = table(directory, "equipartition_by_height")
    velocity = table(directory, "velocity_distribution")
    fig = plt.figure(figsize=(12, 8), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[2.4, 1])
    z = heights["z_sigma"]
    ax = fig.add_subplot(grid[0, 0])
    zs = fig.add_subplot(grid[1, 0], sharex=ax)
    scores = []
    for component, color, label in (("vx", "C0", r"$\langle m v_x^2\rangle$"),
                                    ("vz", "C3", r"$\langle m v_z^2\rangle$")):
        measured = heights[f"m_{component}2_measured"]
        error = heights[f"m_{component}2_error"]
        expected = heights[f"m_{component}2_expected"]
        ax.errorbar(z, measured, yerr=error, fmt="o", ms=2.5, lw=0.8, color=color, label=label)
        ax.plot(z, expected, color=color, lw=1, ls="--", label=label + " expected")
        scores.append((measured - expected) / error)
        zs.plot(z, scores[-1], "o", ms=2.5, color=color)
    ax.set_ylabel(r"[$k_BT_0$]")
    ax.set_title(r"per height bin; $v_x$ expects $(1-1/N)\,k_BT_0$ (total $P_x$ = 0)",
                 fontsize=10)
    ax.legend(fontsize=8, ncol=2)
    score_axis(zs, np.concatenate(scores), check_threshold(summary, "<m vz^2>(z)"))
    zs.set_xlabel(r"$z$ [$\sigma$]")

    v = velocity["v"]
    width = float(np.median(np.diff(v)))
    ax = fig.add_subplot(grid[0, 1])
    vs = fig.add_subplot(grid[1, 1], sharex=ax)
    x_variance = float(heights["m_vx2_expected"][0])
    scores = []
    for component, color, variance in (("vx", "C0", x_variance), ("vz", "C3", 1.0)):
        measured = velocity[f"p_{component}_measured"]
        error = velocity[f"p_{component}_error"]
        ax.errorbar(v, measured, yerr=error, fmt="o", ms=2.5, lw=0.8, color=color,
                    label=f"$P(v_{component[1]})$")
        # The check's expectation: the bin average at the component's variance; the table's
        # p_maxwell is at unit variance for both.
        expected = gaussian_bin_density(v, width, variance)
        keep = (expected * width > 1e-4) & (error > 0)
        scores.append((measured[keep] - expected[keep]) / error[keep])
        vs.plot(v[keep], scores[-1], "o", ms=2.5, color=color)
    ax.plot(v, velocity["p_maxwell"], "k-", lw=1, label=r"Maxwellian at $T_0$")
    ax.set_yscale("log")
    ax.set_ylabel(r"$P(v)$ [$(k_BT_0/m)^{-1/2}$]")
    ax.set_title("velocity distributions", fontsize=10)
    ax.legend(fontsize=8)
    score_axis(vs, np.concatenate(scores), check_threshold(summary, "Maxwellian P(vx)"))
    vs.set_xlabel(r"$v$ [$(k_BT_0/m)^{1/2}$]")
    vs.set_ylabel(r"z (bins with $P\,\Delta v > 10^{-4}$)")

    top = headline(fig, summary, r"r = 1: equipartition at $T_0$ at every height, "
                   "Maxwellian velocities", [
                       "K per disk [k_BT0] = " + describe(find_check(summary, "K per disk")),
                       "M<Vz²> [k_BT0] = " + describe(find_check(summary, "2 K_COMz")),
                       "worst z: <m vx²>(z) " + worst_text(find_check(summary, "<m vx^2>(z)"))
                       + ", <m vz²>(z) " + worst_text(find_check(summary, "<m vz^2>(z)"))
                       + ", P(v) " + worst_text(find_check(summary, "Maxwellian P(vx)"))])
    return fig, top


def columns_by_g(columns, prefix):
    """{g: column name} of the columns named prefix + g (their _error partners left out)."""
    found = {}
    for name in columns:
        match = re.fullmatch(re.escape(prefix) + r"([0-9.eE+-]+)", name)
        if match:
            found[float(match.group(1))] = name
    return dict(sorted(found.items()))


def scaling_collapse_g(directory, summary):
    """S_hat and chi_hat of the three g overlaid, S_hat over the middle g's, and
    Z_bar - K_bar/(m g) per g."""
    spectra = table(directory, "scaled_spectra")
    response = table(directory, "scaled_response")
    heights = table(directory, "height_vs_kinetic")
    fig = plt.figure(figsize=(12, 8.5), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[2.2, 1])
    w = spectra["omega_hat"]
    by_g = columns_by_g(spectra, "S_hat_g")
    colors = {g: f"C{k}" for k, g in enumerate(by_g)}

    ax = fig.add_subplot(grid[0, 0])
    for g, name in by_g.items():
        gfdr_plot.band(ax, w, spectra[name], spectra[name + "_error"], colors[g], f"g = {g:g}")
    ax.set_yscale("log")
    ax.set_ylabel(r"$\hat S(\hat\omega)$")
    ax.set_title(r"scaled spectra (compared bin by bin over $\hat\omega \in$ [0.4, 8])",
                 fontsize=10)
    ax.axvspan(0.4, 8.0, color="0.95", zorder=0)
    ax.legend(fontsize=8)

    ratio_ax = fig.add_subplot(grid[1, 0], sharex=ax)
    reference = sorted(by_g)[len(by_g) // 2]
    ref, ref_error = spectra[by_g[reference]], spectra[by_g[reference] + "_error"]
    for g, name in by_g.items():
        if g == reference:
            continue
        ratio = spectra[name] / ref
        error = ratio * np.hypot(spectra[name + "_error"] / spectra[name], ref_error / ref)
        gfdr_plot.band(ratio_ax, w, ratio, error, colors[g], f"g = {g:g} / g = {reference:g}")
    ratio_ax.axhline(1.0, color="k", lw=0.8)
    ratio_ax.axvspan(0.4, 8.0, color="0.95", zorder=0)
    ratio_ax.set_ylim(0.5, 1.5)
    ratio_ax.set_xlabel(OMEGA_HAT)
    ratio_ax.set_ylabel(r"$\hat S$ ratio")
    ratio_ax.legend(fontsize=7)

    ax = fig.add_subplot(grid[0, 1])
    wr = response["omega_hat"]
    for part, style, symbol in (("real", "-", r"$\hat\chi'$"), ("imag", "--", r"$\hat\chi''$")):
        for g, name in columns_by_g(response, f"chi_hat_{part}_g").items():
            color = colors.get(g, "k")
            gfdr_plot.band(ax, wr, response[name], response[name + "_error"], color,
                           f"{symbol}, g = {g:g}")
            ax.lines[-1].set_linestyle(style)
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel(OMEGA_HAT)
    ax.set_ylabel(r"$\hat\chi$")
    ax.set_title(r"scaled response $\hat\chi', \hat\chi''$", fontsize=10)
    ax.legend(fontsize=7, ncol=2)

    ax = fig.add_subplot(grid[1, 1])
    g = heights["g"]
    offset = heights["Z_minus_K_over_mg"]
    error = np.hypot(heights["Z_bar_error"], heights["K_bar_error"] / g)
    ax.errorbar(g, offset, yerr=error, fmt="o", ms=4, capsize=2, color="k")
    middle = len(g) // 2
    ax.axhline(offset[middle], color="C3", lw=0.8, ls="--", label=f"g = {g[middle]:g}")
    ax.set_xscale("log")
    ax.xaxis.set_major_locator(FixedLocator(list(g)))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("g")
    ax.set_ylabel(r"$\bar Z - \bar K/mg$ [$\sigma$]")
    ax.set_title(r"$\bar Z = \bar K/mg$ + const", fontsize=10)
    ax.legend(fontsize=7)

    top = headline(fig, summary, r"fixed $N_z$, r: $\hat S(\hat\omega)$ and $\hat\chi(\hat\omega)$"
                   r" collapse for three g; $\bar Z = \bar K/mg$ + const", [
                       "worst z: S_hat "
                       + worst_text(find_check(summary, "S_hat(omega_hat) collapses"))
                       + ", chi_hat " + worst_text(find_check(summary, "chi_hat', chi_hat''"))
                       + ", const " + worst_text(find_check(summary, "Z_bar = K_bar")),
                       "without the scaling of S (must fail): "
                       + worst_text(find_check(summary, "POWER without the (c/g)^3"))])
    return fig, top


def steady_state_balance(directory, summary):
    """n <m v_z^2> and n near the wall for r = 1 and 0.99, their contact values, and the
    wall's expectations M g / L and N m g / (L k_B T0)."""
    contact = table(directory, "contact")
    fig, (stress_ax, density_ax, relative_ax) = plt.subplots(
        1, 3, figsize=(15, 5.8), layout="constrained", gridspec_kw={"width_ratios": [1, 1, 0.9]})
    stress_expected = find_check(summary, "r = 1: n <m v_z^2> at contact = M g / L")
    density_expected = find_check(summary, "r = 1: n at contact")
    for k, restitution in enumerate(contact["restitution"]):
        name = "r1" if restitution == 1.0 else f"r{restitution:g}"
        path = os.path.join(directory, f"near_wall_{name}.tsv")
        near = gfdr_plot.read_table(path)
        color = f"C{k}"
        label = f"r = {restitution:g}"
        for ax, column, contact_column in ((stress_ax, "kinetic_stress", "stress_contact"),
                                           (density_ax, "density", "density_contact")):
            if near is not None:
                ax.errorbar(near["z_sigma"], near[column + "_measured"],
                            yerr=near[column + "_error"], fmt="o", ms=2.5, lw=0.8, color=color,
                            label=label + " near the wall")
            ax.errorbar([0.5], [contact[contact_column + "_measured"][k]],
                        yerr=[contact[contact_column + "_error"][k]], fmt="*", ms=11, capsize=3,
                        color=color, markeredgecolor="k",
                        label=label + " at contact (extrapolated)")
    if stress_expected:
        stress_ax.axhline(stress_expected["expected"], color="k", lw=1, ls="--",
                          label="M g / L (claim, any r)")
    if density_expected:
        density_ax.axhline(density_expected["expected"], color="k", lw=1, ls="--",
                           label=r"N m g / (L $k_BT_0$) (claim at r = 1)")
    stress_ax.set_ylabel(r"$n\langle m v_z^2\rangle$ [$k_BT_0/\sigma^2$]")
    stress_ax.set_title("kinetic stress: the momentum flux into the wall", fontsize=10)
    density_ax.set_ylabel(r"$n$ [$\sigma^{-2}$]")
    density_ax.set_title("number density: the contact theorem at the wall temperature",
                         fontsize=10)
    for ax in (stress_ax, density_ax):
        ax.axvline(0.5, color="0.7", lw=0.5)
        ax.set_xlabel(r"height of the disk centre $z$ [$\sigma$] (contact at 0.5)")
        ax.legend(fontsize=7)

    claims = [c for c in summary.get("checks", []) if not c["power"]]
    claims += [c for c in summary.get("checks", []) if c["quantity"].startswith(
        "POWER r = 0.99: n at contact")]
    relative_panel(relative_ax, claims)
    relative_ax.set_title("contact values against the claims", fontsize=10)

    top = headline(fig, summary, r"the wall seen from the disks: $n\langle m v_z^2\rangle$ at "
                   r"contact = Mg/L; at r = 1, n at contact = Nmg/(L$k_BT_0$)", [
                       "r = 1: stress " + describe(stress_expected) + ";  density "
                       + describe(density_expected),
                       "r = 0.99: stress " + describe(find_check(summary, "r = 0.99: n <m v_z^2>")),
                       "r = 1: wall collisions per unit time = "
                       + describe(find_check(summary, "r = 1: wall collisions"))])
    return fig, top


def relative_panel(ax, checks):
    """Each check's measured / expected - 1 [%] with its error (statistical and systematic in
    quadrature, as in its z), one row per check."""
    y = np.arange(len(checks))[::-1]
    for row, check in zip(y, checks):
        expected = check["expected"]
        error = math.hypot(check["error"], check["systematic"]) / abs(expected)
        color = "C1" if check["power"] else "k"
        ax.errorbar([100 * (check["measured"] / expected - 1)], [row], xerr=[100 * error],
                    fmt="o", ms=5, capsize=3, color=color)
    ax.axvline(0, color="k", lw=0.8, ls="--")
    ax.set_yticks(y)
    ax.set_yticklabels([shorten(c["quantity"], 44) for c in checks], fontsize=7)
    ax.set_xlabel("measured / expected - 1 [%]   (orange: must fail)")


def checks_panel(ax, checks):
    """Each check's |z| / threshold as a bar: a claim must stay below 1, a power check (which
    must fail its wrong expectation) above it."""
    clip = 6.0
    names, ratios = [], []
    for check in checks:
        z = check["z"]
        ratio = math.inf if z is None else abs(z) / check["threshold"]
        names.append(shorten(check["quantity"]))
        ratios.append(ratio)
    y = np.arange(len(checks))[::-1]
    for row, check, ratio in zip(y, checks, ratios):
        color = "C1" if check["power"] else "C0"
        # A failed check gets a red frame.
        ax.barh(row, min(ratio, clip), color=color, alpha=0.8,
                edgecolor=color if check["passed"] else "C3", lw=0.5 if check["passed"] else 2,
                hatch="//" if check["power"] else None)
        text = "∞" if math.isinf(ratio) else f"{ratio:.2g}"
        ax.text(min(ratio, clip), row, " " + text, va="center", fontsize=7)
    ax.axvline(1.0, color="k", lw=1)
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=7)
    ax.set_xlim(0, clip * 1.12)
    ax.set_xlabel("|z| / threshold   (claims: plain, < 1;  power checks: hatched, > 1)")


def short_numbers(text):
    """`text` with its long decimals to 4 significant digits."""
    return re.sub(r"\d+\.\d{5,}", lambda m: f"{float(m.group()):.4g}", text)


def shorten(text, length=58):
    """`text` cut to `length` characters, an ellipsis marking the cut."""
    return text if len(text) <= length else text[: length - 1] + "…"


def stability(directory, summary):
    """kappa = chi''(steps) / chi''(FDR) per step size and sign, and every check's z."""
    fig, (ax, checks_ax) = plt.subplots(1, 2, figsize=(13, 5.8),
                                        gridspec_kw={"width_ratios": [1, 1.25]},
                                        layout="constrained")
    linearity = gfdr_plot.read_table(os.path.join(directory, "response_linearity.tsv"))
    if linearity is not None:
        step = linearity["dg_over_g"]
        offsets = {"kappa_plus": -0.006, "kappa_mean": 0.0, "kappa_minus": 0.006}
        labels = {"kappa_plus": r"$+\Delta g$", "kappa_mean": r"mean of $\pm\Delta g$ (claim)",
                  "kappa_minus": r"$-\Delta g$"}
        for k, (name, shift) in enumerate(offsets.items()):
            ax.errorbar(step + shift, linearity[name], yerr=linearity[name + "_error"], fmt="o",
                        ms=5, capsize=3, color=("C2", "k", "C4")[k], label=labels[name])
        ax.axhline(1.0, color="C3", lw=1, ls="--", label=r"$\kappa$ = 1: the FDR at $T_0$")
        ax.set_xlabel(r"step $\Delta g/g$")
        ax.set_ylabel(r"$\kappa = \chi''_{\rm steps} / \chi''_{\rm FDR}$")
        ax.set_xticks(step)
        ax.set_title(r"r = 1 response: linear at $\pm$0.1 averaged, not at one sign of 0.3",
                     fontsize=10)
        ax.legend(fontsize=8)
    else:
        ax.axis("off")
    checks_panel(checks_ax, summary.get("checks", []))
    checks_ax.set_title("every check", fontsize=10)

    watchdog = find_check(summary, "no TC, r = 0.3")
    top = headline(fig, summary, "stability: collapse caught by the watchdog without TC; "
                   "with TC, K insensitive to t_c; the ±0.1 step average matches the FDR", [
                       "watchdog (no TC, r = 0.3): "
                       + (shorten(short_numbers(watchdog["note"]), 120) if watchdog else ""),
                       "K(t_c = 1e-5) - K(t_c = 1e-6) [k_BT0] = "
                       + describe(find_check(summary, "TC: K"))])
    return fig, top


def generic(directory, summary):
    """Every table but checks.tsv, one panel each: the first column against the others."""
    paths = sorted(p for p in glob.glob(os.path.join(directory, "*.tsv"))
                   if os.path.basename(p) != "checks.tsv")
    if not paths:
        return None, 1.0
    fig, axes = plt.subplots(len(paths), 1, figsize=(7.5, 3.3 * len(paths)), squeeze=False)
    for ax, path in zip(axes[:, 0], paths):
        columns = gfdr_plot.read_table(path)
        names = list(columns)
        ax.set_title(os.path.basename(path), fontsize=9)
        if len(names) < 2 or columns[names[0]].size == 0:
            continue
        for name in names[1:]:
            if gfdr_plot.is_error_column(columns, name) or name in ("z_score", "z"):
                continue
            gfdr_plot.errorbar_or_line(ax, columns, names[0], name)
        ax.set_xlabel(names[0])
        ax.legend(fontsize=7)
    title = summary.get("claim") or summary.get("case") or os.path.basename(directory)
    fig.suptitle(textwrap.fill(title, 85), fontsize=10)
    return fig, 1.0


CASES = {
    "r1_equilibrium": r1_equilibrium,
    "boltzmann_profile": boltzmann_profile,
    "equipartition_r1": equipartition_r1,
    "scaling_collapse_g": scaling_collapse_g,
    "steady_state_balance": steady_state_balance,
    "stability": stability,
}


def main(argv):
    if len(argv) != 1:
        print("usage: plot_case.py DIR", file=sys.stderr)
        return 2
    directory = argv[0]
    summary = gfdr_plot.read_summary(directory)
    fig, top = CASES.get(summary.get("case"), generic)(directory, summary)
    if fig is not None:
        gfdr_plot.save(fig, os.path.join(directory, "plot.png"), top=top)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
