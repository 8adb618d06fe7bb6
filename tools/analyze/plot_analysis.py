#!/usr/bin/python3
"""Plots of an `analyze` output directory (tables + summary.json) as PNG files.

Usage: /usr/bin/python3 tools/analyze/plot_analysis.py OUTDIR [--quiet]

Run with Debian's /usr/bin/python3 (the python3 first on PATH may not see Debian's matplotlib).
Writes, for the tables present: spectrum.png (S and the spectrum of dK/mg, Fig. 7),
spectrum_scaled.png (S_hat with the fit, Fig. 6), response.png (chi_hat', chi_hat'', Fig. 9),
response_time.png, fdr.png (both sides of Eq. (fdt), Figs. 10-11), velocity_distribution.png
(P(C), Fig. 5) and profile.png. Each PNG is written to a temporary and renamed, so a failure never
leaves half a file. Exit codes: 0 ok, 2 usage error, 4 matplotlib or numpy missing.
"""
import json
import os
import sys

# Built copies have gfdr_plot.py beside them; the source tree keeps it in tools/lib/plotting.
_here = os.path.dirname(os.path.realpath(__file__))
if not os.path.exists(os.path.join(_here, "gfdr_plot.py")):
    sys.path.insert(0, os.path.join(_here, "..", "lib", "plotting"))


def main(argv):
    quiet = "--quiet" in argv
    positional = [a for a in argv if not a.startswith("--")]
    if len(positional) != 1:
        print("usage: plot_analysis.py OUTDIR [--quiet]", file=sys.stderr)
        return 2
    out = positional[0]
    try:
        import gfdr_plot
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as error:
        print(f"plot_analysis: matplotlib/numpy not available ({error}); no plots written",
              file=sys.stderr)
        return 4

    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    written = []

    def save(fig, name):
        gfdr_plot.save(fig, os.path.join(out, name), dpi=100)
        written.append(name)

    def arrays(table, *names):
        return [table[n] for n in names]

    def read_table(name):
        return gfdr_plot.read_table(os.path.join(out, name))

    def fit_label(key):
        fit = summary.get(key)
        if not fit:
            return None
        return (f"fit: $\\hat\\mu$ = {fit['mu_hat']['value']:.3f} ± {fit['mu_hat']['error']:.3f}, "
                f"$\\hat\\Omega$ = {fit['Omega_hat']['value']:.3f} ± {fit['Omega_hat']['error']:.3f}")

    band = summary.get("band")
    c_over_g = summary["dimensionless"]["c_over_g"]

    spectrum = read_table("spectrum.tsv")
    spectrum_k = read_table("spectrum_K.tsv")
    if spectrum:
        w, s, e, ok = arrays(spectrum, "omega", "S", "S_err", "reliable")
        keep = (ok > 0) & (w > 0)
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        gfdr_plot.band(ax, w[keep], s[keep], e[keep], "C0", r"$S(\omega)$ of $\delta Z$")
        ax.set_xscale("log")
        ax.set_yscale("log")
        if spectrum_k:
            wk, sk, ek, okk = arrays(spectrum_k, "omega", "S_K", "S_K_err", "reliable")
            kk = (okk > 0) & (wk > 0) & (sk > 0)
            ax.loglog(wk[kk], sk[kk], color="C1", lw=1, label=r"spectrum of $\delta K/mg$")
        ax.set_xlabel(r"$\omega$ [$\tau^{-1}$]")
        ax.set_ylabel(r"power [$\sigma^2\tau$]")
        ax.legend()
        ax.set_title(f"{summary['spectrum']['realizations']} realizations, "
                     f"{summary['spectrum']['window']} window")
        save(fig, "spectrum.png")

        wh, sh, she, fit, paper = arrays(spectrum, "omega_hat", "S_hat", "S_hat_err", "S_hat_fit",
                                         "S_hat_closed_form_paper")
        top = summary["analyze"]["omega_hat_max"]
        sel = keep & (wh <= top)
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        ax.errorbar(wh[sel], sh[sel], yerr=she[sel], fmt=".", ms=3, lw=0.6, color="C0",
                    label="data")
        if np.isfinite(fit[sel]).any():
            ax.plot(wh[sel], fit[sel], color="C3", lw=1.2, label=fit_label("fit_spectrum"))
        ax.plot(wh[sel], paper[sel], "k--", lw=0.8,
                label=r"paper: $\hat\mu$ = 0.50, $\hat\Omega$ = 1.7")
        if band:
            ax.axvspan(band[0] * c_over_g, band[1] * c_over_g, color="0.9", zorder=0)
        ax.set_yscale("log")
        ax.set_xlabel(r"$\hat\omega = \omega c/g$")
        ax.set_ylabel(r"$\hat S(\hat\omega)$")
        ax.legend(fontsize=8)
        save(fig, "spectrum_scaled.png")

    response = read_table("response.tsv")
    if response:
        wh, re, ree, im, ime, ref, imf = arrays(response, "omega_hat", "chi_hat_re", "chi_hat_re_err",
                                                "chi_hat_im", "chi_hat_im_err", "chi_hat_re_fit",
                                                "chi_hat_im_fit")
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
        for ax, y, ye, yf, name in ((a1, re, ree, ref, r"$\hat\chi'$"), (a2, im, ime, imf, r"$\hat\chi''$")):
            gfdr_plot.band(ax, wh, y, ye, "C0", "data")
            if np.isfinite(yf).any():
                ax.plot(wh, yf, color="C3", lw=1.2, label=fit_label("fit_response"))
            ax.axhline(0, color="0.6", lw=0.5)
            ax.set_ylabel(name)
            ax.legend(fontsize=8)
        a2.set_xlabel(r"$\hat\omega = \omega c/g$")
        r = summary["response"]
        a1.set_title(f"{r['realizations']} step runs, $\\Delta g/g$ = {r['relative_step']:.3g}"
                     + (", scaling relation applied" if r["scaling_relation_applied"] else ""))
        save(fig, "response.png")

    relaxation = read_table("response_time.tsv")
    if relaxation:
        t, m, e = arrays(relaxation, "t_since_step", "mean_Z_minus_Z_inf", "mean_Z_minus_Z_inf_err")
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        gfdr_plot.band(ax, t, m, e, "C0")
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_xlabel(r"$t - t_{\rm step}$ [$\tau$]")
        ax.set_ylabel(r"$\langle Z\rangle_t - Z_\infty$ [$\sigma$]")
        save(fig, "response_time.png")

    fdr = read_table("fdr.tsv")
    if fdr:
        w, l, le, r, re, z, used = arrays(fdr, "omega", "lhs_omega_S_over_2Teff", "lhs_err",
                                          "rhs_chi_im", "rhs_err", "z", "used_in_band_statistic")
        stat = summary["fdr"]
        fig, (a1, a2) = gfdr_plot.fdr_figure()
        gfdr_plot.fdr_panel(a1, a2, w, l, le, r, re,
                            fluctuation_label=r"$\omega S(\omega)/2k_BT_{\rm eff}$",
                            z=z, used=used, band_range=band)
        matched = fdr.get("lhs_window_matched")
        if matched is not None and np.isfinite(matched).any():
            a1.plot(w, matched, color="k", lw=0.8, ls="--",
                    label="FDR through the response window")
            a1.legend()
        a1.set_ylabel(r"[$\tau^2/m$]")
        title = (f"FDR: $\\chi^2$ = {stat['chi_square']:.1f} over {stat['points']} bins, "
                 f"p = {stat['p_value']:.3g}; $T_{{\\rm eff}}$ = "
                 f"{summary['effective_temperature']['value']:.4g}")
        scale = stat.get("t_fdr_over_t_eff")
        if scale:
            title += (f"\n$T_{{\\rm FDR}}/T_{{\\rm eff}}$ = {scale['value']:.3f} ± "
                      f"{scale['error']:.3f} (window-matched, {stat['groups']} groups)")
        a1.set_title(title, fontsize=10)
        a2.set_xlabel(r"$\omega$ [$\tau^{-1}$]")
        save(fig, "fdr.png")

    velocity = read_table("velocity_distribution.tsv")
    if velocity:
        lo, hi, p, pe, g = arrays(velocity, "C_low", "C_high", "P", "P_err", "P_gaussian")
        centre = 0.5 * (lo + hi)
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        ax.errorbar(centre, p, yerr=pe, fmt="o", ms=3, label="data")
        x = np.linspace(lo[0], hi[-1], 400)
        ax.plot(x, np.exp(-x * x / 2) / np.sqrt(2 * np.pi), "k-", lw=1, label="unit Gaussian")
        ax.set_yscale("log")
        ax.set_ylim(bottom=max(1e-6, 0.3 * p[p > 0].min()) if (p > 0).any() else 1e-6)
        ax.set_xlabel(r"$C = V_z/(2\bar K_{\rm COMz}/M)^{1/2}$")
        ax.set_ylabel(r"$P(C)$")
        test = summary["velocity_distribution"]["gaussian_test"]
        ax.set_title(f"$\\chi^2$ = {test['chi_square']:.1f} over {test['points']} bins, "
                     f"p = {test['p_value']:.3g}", fontsize=10)
        ax.legend()
        save(fig, "velocity_distribution.png")

    profile = read_table("profile.tsv")
    if profile:
        zc = np.asarray(profile["z"])
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
        if "area_fraction" in profile:
            a1.plot(zc, profile["area_fraction"], lw=1, label="area fraction")
        if "number_density" in profile:
            a1.plot(zc, profile["number_density"], lw=1, label=r"number density [$\sigma^{-2}$]")
        a1.legend()
        for name, label in (("kinetic_energy", "kinetic energy per disk"),
                            ("m_vx2", r"$\langle m v_x^2\rangle$"), ("m_vz2", r"$\langle m v_z^2\rangle$")):
            if name in profile:
                a2.plot(zc, profile[name], lw=1, label=label)
        a2.set_xlabel(r"$z$ [$\sigma$]")
        a2.set_ylabel(r"[$k_BT_0$]")
        a2.legend()
        save(fig, "profile.png")

    if not quiet:
        print("plot_analysis: wrote " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
