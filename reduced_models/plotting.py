"""Plotting functions for the analysis results (degrees and millimetres only here).

Each function takes a result object and an optional matplotlib Axes and returns the Axes.
matplotlib is imported lazily (the models never pay for it) and its backend is left as the
user has it (the command line chooses Agg for itself).
"""

from __future__ import annotations

import numpy as np

from ujoint.plotting import _axes, plot_response, plot_zones, save  # noqa: F401  (shared)


def plot_campbell(result, ax=None, n_modes=None):
    """nu_n(nu) on log-log axes with the excitation lines: the coefficients and the
    forcing vary at 2 nu, so nu_n = nu marks the principal zones (eq 39, j = 1) and
    nu_n = 2 nu the forced resonances (eq 41, j = 1)."""
    ax = _axes(ax)
    nm = result.nu_n.shape[1] if n_modes is None else n_modes
    keep = result.nu > 0
    nu = result.nu[keep]
    for j in range(nm):
        fw = result.forward[keep, j]
        ax.plot(nu, result.nu_n[keep, j], "-", lw=1.2, color="C0" if fw.mean() > 0.5 else "C3")
    ax.plot([], [], "-", color="C0", label="forward whirl")
    ax.plot([], [], "-", color="C3", label="backward whirl")
    ax.plot(nu, nu, "k--", lw=0.8, label="nu_n = nu (principal zones, eq 39)")
    ax.plot(nu, 2 * nu, "k:", lw=0.8, label="nu_n = 2 nu (forced resonance, eq 41)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("speed ratio nu")
    ax.set_ylabel("natural frequency nu_n")
    ax.set_title(f"{result.case}, {result.model}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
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
