"""Plotting helpers shared by every model family (degrees and millimetres only here).

matplotlib is imported lazily with the non-interactive Agg backend, so the package works
headless and the models never pay for it. Each function takes a result and an optional
Axes and returns the Axes.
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
    from .results import display_unit

    scale, unit = display_unit(name)
    return scale * np.asarray(y), f"{name.replace('@', ' at Z = ')} ({unit})"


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


def figure_bytes(ax, fmt="png") -> bytes:
    """The figure of ``ax`` rendered to bytes (and closed), for
    :func:`ujoint.paths.atomic_write`."""
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        ax.figure.savefig(buf, format=fmt, dpi=120)
    finally:
        plt.close(ax.figure)
    return buf.getvalue()


def save(ax, path):
    """Save the figure atomically (a killed run never leaves half a PNG; a failed write is
    one line naming the file); the format follows the suffix."""
    from .paths import atomic_write

    atomic_write(path, figure_bytes(ax, (str(path).rsplit(".", 1)[-1] if "." in str(path)
                                         else "png")))
    return path
