"""Plotting functions for the analysis results (degrees and millimetres only here).

Each function takes a result object and an optional matplotlib Axes and returns the Axes.
matplotlib is imported lazily (the models never pay for it) and its backend is left as the
user has it (the command line chooses Agg for itself).
"""

from __future__ import annotations

import numpy as np

from ujoint.plotting import _axes, plot_response, plot_zones, save  # noqa: F401  (shared)


def plot_campbell(result, ax=None, n_modes=None):
    """The Campbell diagram: every tracked line (forward whirl blue, backward red, planar
    grey, torsion green), the excitation lines nu_n = k nu (k = 1, 2, 4), the operating
    speeds shaded, and where the result carries them (:func:`.campbell.campbell_diagram`)
    the Floquet zones at its torque as bands, each labelled at its crossing (o) of its line
    with its k x line, over a strip chart of the tongues from zero torque up, with the
    flutter onset and the operating box. ``ax``: the diagram's Axes (the strip then goes
    below it on the same figure only when ``ax`` is None)."""
    import matplotlib.pyplot as plt

    strip = result.tongue_unstable is not None and ax is None
    if strip:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9.0, 7.2), sharex=True,
                                      gridspec_kw={"height_ratios": [2.2, 1]})
    else:
        ax = _axes(ax, figsize=(9.0, 4.8))
    nu = result.nu
    nm = result.nu_n.shape[1] if n_modes is None else min(n_modes, result.nu_n.shape[1])
    colours = {"forward": "C0", "backward": "C3", "planar": "0.5", "torsion": "C2"}
    shown = result.nu_n[:, :nm]
    top = 1.6 * float(np.max(shown))
    bottom = 0.4 * float(np.min(shown[shown > 0])) if np.any(shown > 0) else 1e-3 * top
    for j in range(nm):
        w = result.line_whirl(j) if result.whirl else ("forward" if result.forward[:, j].mean() > 0.5
                                                       else "backward")
        ax.plot(nu, result.nu_n[:, j], "-", lw=1.4, color=colours[w])
    for w, c in colours.items():
        if any(result.line_whirl(j) == w for j in range(nm)) if result.whirl else w in ("forward", "backward"):
            ax.plot([], [], "-", color=c, label=f"{w}" + (" whirl" if w in ("forward", "backward") else ""))
    for k, ls in zip(result.orders, ("--", ":", "-.")):
        ax.plot(nu, k * nu, "k", ls=ls, lw=0.8, label=f"{k}x")
    if result.box:
        ax.axvspan(max(result.box[0], nu[0]), result.box[1], color="0.85", alpha=0.5, lw=0,
                   label="operating speeds")
    for z, x in zip(result.zones, result.crossings):
        ax.axvspan(z["nu_lo"], z["nu_hi"], color="C1", alpha=0.35, lw=0)
        if x is not None:
            ax.plot(x[0], x[1], "o", ms=4, mfc="w", mec="C1")
        at = x[0] if x is not None else 0.5 * (z["nu_lo"] + z["nu_hi"])
        ax.annotate(z["label"], (at, 0.95 * top), rotation=90, ha="center", va="top",
                    fontsize=7, color="C1")
    if result.zones:
        ax.plot([], [], "s", color="C1", alpha=0.5, label=f"unstable at Gamma = {result.gamma:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(nu[nu > 0][0], nu[-1])
    ax.set_ylim(bottom, top)
    ax.set_ylabel("at-speed frequency nu_n")
    how = "" if result.method in (None, "monodromy") else f", zones by {result.method}"
    ax.set_title(f"Campbell diagram, {result.case}, {result.model} (Gamma = {result.gamma:g}{how})",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3, which="both")
    if np.isfinite(result.rpm_per_nu):
        rpm = result.rpm_per_nu
        sec = ax.secondary_xaxis("top", functions=(lambda x: x * rpm, lambda n: n / rpm))
        sec.set_xlabel("driving speed (rpm)")
    if not strip:
        ax.set_xlabel("speed ratio nu")
        return ax
    g = result.tongue_gamma
    uns = result.tongue_unstable.astype(float)
    ax2.contourf(nu, g, uns, levels=[0.5, 1.5], colors=["C1"], alpha=0.45)
    ax2.contour(nu, g, uns, levels=[0.5], colors="C1", linewidths=0.8)
    if result.flutter_gamma is not None:
        fg = np.where(np.isfinite(result.flutter_gamma), result.flutter_gamma, np.nan)
        ax2.plot(nu, fg, "k-", lw=1.0, label="flutter onset (eqs 35-37)")
    if result.box:
        from matplotlib.patches import Rectangle

        ax2.add_patch(Rectangle((result.box[0], 0), result.box[1] - result.box[0], result.box[2],
                                fill=False, ls="--", color="k", lw=1.0, label="operating box"))
    ax2.axhline(result.gamma, color="C1", lw=0.8, ls=":")
    ax2.set_ylim(g[0], g[-1])
    ax2.set_xlabel("speed ratio nu")
    ax2.set_ylabel("torque group Gamma")
    ax2.set_title("the tongues: unstable in orange", fontsize=8)
    ax2.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return ax


def plot_flutter(result, ax=None, label=None):
    """Flutter boundary Gamma_f(nu), unstable side shaded, practical box drawn."""
    ax = _axes(ax)
    g = np.where(np.isfinite(result.gamma_f), result.gamma_f, np.nan)
    line, = ax.plot(result.nu, g, lw=1.5, label=label or f"{result.model}: Gamma_f")
    top = np.nanmax(g) * 1.3 if np.any(np.isfinite(g)) else 1.0
    ax.fill_between(result.nu, g, top, color=line.get_color(), alpha=0.12)
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((0, 0), result.nu_box, result.gamma_box, fill=False, ls="--",
                           color="k", lw=1))
    ax.text(0.02 * result.nu_box, 0.9 * result.gamma_box, "practical range", fontsize=8)
    ax.set_xlim(0, max(result.nu.max(), result.nu_box) * 1.02)
    ax.set_ylim(0, top)
    ax.set_xlabel("speed ratio nu")
    ax.set_ylabel("torque group Gamma")
    ax.set_title(f"Flutter boundary, {result.case} (unstable above the line)", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    return ax


def plot_chart(result, ax=None, box=True, points=None):
    """Stability chart in the paper's style: unstable regions hatched, the practical box,
    zone labels, nu and Gamma axes with rpm and N m on the secondary axes.

    ``points``: optional iterable of (nu, gamma, unstable: bool) to mark (e.g. simulations).
    """
    ax = _axes(ax, figsize=(7.5, 4.6))
    unstable = result.unstable.astype(float)
    ax.contourf(result.nu, result.gamma, unstable, levels=[0.5, 1.5], colors="none",
                hatches=["////"])
    ax.contourf(result.nu, result.gamma, unstable, levels=[0.5, 1.5], colors=["C3"], alpha=0.25)
    ax.contour(result.nu, result.gamma, unstable, levels=[0.5], colors="C3", linewidths=0.8)
    if box:
        from matplotlib.patches import Rectangle

        ax.add_patch(Rectangle((0, 0), result.nu_box, result.gamma_box, fill=False, ls="--",
                               color="k", lw=1.0))
    for label, nu_c, g in result.labels:
        ax.annotate(label.split(":")[0], (nu_c, g), xytext=(0, 4), textcoords="offset points",
                    ha="center", va="bottom", fontsize=8,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    if points is not None:
        for nu, g, uns in points:
            ax.plot(nu, g, "o" if uns else "s", ms=4, mfc="k" if uns else "w", mec="k")
    ax.set_xlim(result.nu[0], result.nu[-1])
    ax.set_ylim(result.gamma[0], result.gamma[-1])
    ax.set_xlabel("speed ratio nu")
    ax.set_ylabel("torque group Gamma")
    rpm, torque = result.rpm_per_nu, result.torque_per_gamma
    top = ax.secondary_xaxis("top", functions=(lambda nu: nu * rpm, lambda n: n / rpm))
    top.set_xlabel("driving speed (rpm)")
    right = ax.secondary_yaxis("right", functions=(lambda g: g * torque, lambda t: t / torque))
    right.set_ylabel("driving torque T0 (N m)")
    if not unstable.any():
        # nothing to hatch: say so, and show how far from unstable the grid is
        rho = result.spectral_radius
        i, j = np.unravel_index(np.argmax(rho), rho.shape)
        levels = np.unique(np.quantile(rho, [0.1, 0.3, 0.5, 0.7, 0.9, 0.99]))
        if len(result.nu) > 1 and len(result.gamma) > 1 and len(levels) > 1:
            cs = ax.contour(result.nu, result.gamma, rho, levels=levels, colors="0.45",
                            linewidths=0.7)
            ax.clabel(cs, fmt="%.4g", fontsize=7)
        ax.plot(result.nu[j], result.gamma[i], "x", color="C3", ms=7)
        ax.set_title(f"{result.case}, {result.model}: stable at every point; contours of the "
                     f"spectral radius, largest {rho[i, j]:.5g} (x)", fontsize=9)
    else:
        ax.set_title(f"{result.case}, {result.model}: unstable hatched (rho > 1)", fontsize=9)
    return ax


def plot_pair_flutter(result, ax=None):
    """Gamma_f(nu) of every mode pair (none drawn where a pair does not flutter up to the
    scan's limit)."""
    ax = _axes(ax)
    drawn = False
    for p in range(result.gamma_f.shape[1]):
        g = np.where(np.isfinite(result.gamma_f[:, p]), result.gamma_f[:, p], np.nan)
        if np.any(np.isfinite(g)):
            lo, hi = result.pair_nu_n[p]
            ax.plot(result.nu, g, "o-", ms=3, lw=1.2,
                    label=f"pair {p} (nu_n {lo:.4g}, {hi:.4g})")
            drawn = True
    if np.isfinite(getattr(result, "limit", np.inf)):
        ax.axhline(result.limit, color="k", ls=":", lw=1,
                   label=f"limit as the pairs grow: {result.limit:.3g} (closed form)")
    if np.isfinite(getattr(result, "box_gamma", np.nan)):
        ax.axhline(result.box_gamma, color="0.4", ls="--", lw=0.8,
                   label=f"practical torque limit {result.box_gamma:g}")
    if drawn:
        ax.set_yscale("log")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_xlabel("speed ratio nu")
    ax.set_ylabel("flutter onset Gamma_f")
    ax.set_title(f"Flutter onset per mode pair, {result.case}, {result.model}", fontsize=9)
    ax.grid(alpha=0.3)
    return ax
