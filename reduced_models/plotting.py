"""Plotting functions for the analysis results (degrees and millimetres only here).

Each function takes a result object and an optional matplotlib Axes and returns the Axes.
matplotlib is imported lazily with the non-interactive Agg backend, so the package works
headless and the models never pay for it.
"""

from __future__ import annotations

import numpy as np


def _axes(ax, figsize=(7.0, 3.6)):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax


def _scaled(name, y):
    if name in ("gamma", "beta"):
        return np.degrees(y), f"{name} (deg)"
    return 1e3 * y, f"{name.replace('@', ' at Z = ')} (mm)"


def plot_response(result, names=None, ax=None, label=None):
    """Time series against driving revolutions; angles in degrees, displacements in mm."""
    ax = _axes(ax)
    names = names or [k for k in ("gamma", "beta") if k in result.outputs]
    ylabel = ""
    for name in names:
        y, ylabel = _scaled(name, result.outputs[name])
        tag = f"{label}: {name}" if label else name
        ax.plot(result.revolutions, y, lw=0.7, label=tag)
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel(ylabel if len(names) == 1 else ("angle (deg)" if names[0] in ("gamma", "beta")
                                                   else "displacement (mm)"))
    who = result.case if label else f"{result.case}, {result.model}"
    ax.set_title(f"{who}: nu = {result.nu:g}, Gamma = {result.gamma:g}", fontsize=9)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return ax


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


def save(ax, path):
    ax.figure.savefig(path, dpi=120)
    import matplotlib.pyplot as plt

    plt.close(ax.figure)
    return path
