"""Plotting helpers shared by every model family (degrees and millimetres only here).

matplotlib is imported lazily, so the models never pay for it, and its backend is left as
the user has it (a notebook's inline backend stays); the command line selects Agg. Each function takes a result and an optional
Axes and returns the Axes.
"""

from __future__ import annotations

import numpy as np


def _axes(ax, figsize=(7.0, 3.6)):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax


def _scaled(name, y):
    from .units import display_unit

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


_WHIRL_COLOURS = {"forward": "C0", "backward": "C3"}


def plot_frequencies(result, ax=None):
    """The natural frequencies nu_n of one speed against their mode number (ascending),
    coloured by whirl (forward, backward, planar), on a log scale when all are positive."""
    ax = _axes(ax)
    n = np.arange(1, len(result.nu_n) + 1)
    whirl = list(result.whirl) + ["planar"] * (len(n) - len(result.whirl))
    for kind in dict.fromkeys(whirl):
        sel = np.array([w == kind for w in whirl], dtype=bool)
        ax.plot(n[sel], np.asarray(result.nu_n)[sel], "o", color=_WHIRL_COLOURS.get(kind, "k"),
                label=kind)
    finite = np.asarray(result.nu_n)[np.isfinite(result.nu_n)]
    if finite.size and np.all(finite > 0):
        ax.set_yscale("log")
    ax.set_xticks(n)
    ax.set_xlabel("mode (ascending)")
    ax.set_ylabel("natural frequency nu_n")
    ax.set_title(f"{result.case}, {result.model}: natural frequencies at nu = {result.nu:g}",
                 fontsize=9)
    if len(n):
        ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return ax


def plot_multipliers(result, ax=None):
    """The Floquet multipliers of one point in the complex plane with the unit circle
    (outside it: growth); filled where the multiplier lies outside."""
    ax = _axes(ax, figsize=(4.6, 4.4))
    m = np.asarray(result.multipliers)
    t = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(t), np.sin(t), "k-", lw=0.8, label="|sigma| = 1")
    outside = np.abs(m) > 1.0
    ax.plot(m.real[~outside], m.imag[~outside], "o", mfc="w", mec="C0", label="|sigma| <= 1")
    ax.plot(m.real[outside], m.imag[outside], "o", color="C3", label="|sigma| > 1 (grows)")
    r = max(1.1, 1.05 * float(np.max(np.abs(m)))) if m.size else 1.1
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.axvline(0.0, color="0.7", lw=0.5)
    ax.set_xlabel("Re sigma")
    ax.set_ylabel("Im sigma")
    radius = f"\nspectral radius {result.spectral_radius:.6g}" if m.size else ""
    ax.set_title(f"{result.case}, {result.model}: nu = {result.nu:g}, Gamma = {result.gamma:g}"
                 f"{radius}", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    return ax


def stamp(fig, provenance: dict | None):
    """A footnote naming the case (its digest) and the settings that made the figure."""
    if not provenance:
        return
    text = f"case {provenance.get('case', '?')} [{provenance.get('case_digest', '?')}]"
    settings = provenance.get("settings") or {}
    if settings:
        text += "; " + ", ".join(f"{k} {v}" for k, v in settings.items())
    # a strip added below the figure: nothing of the plot moves under the note
    engine = fig.get_layout_engine()
    if engine is not None:  # fix the layout first, or it would undo the shift below
        engine.execute(fig)
        fig.set_layout_engine("none")
    h, add = fig.get_figheight(), 0.2
    for ax in fig.axes:
        pos = ax.get_position()
        ax.set_position([pos.x0, (pos.y0 * h + add) / (h + add), pos.width, pos.height * h / (h + add)])
    for t in fig.texts:
        x, y = t.get_position()
        t.set_position((x, (y * h + add) / (h + add)))
    fig.set_figheight(h + add)
    fig.text(0.005, 0.004, text, fontsize=6, color="0.35", ha="left", va="bottom")


def figure_bytes(ax, fmt="png", provenance: dict | None = None) -> bytes:
    """The figure of ``ax`` rendered to bytes (and closed), for
    :func:`ujoint.paths.atomic_write`; ``provenance`` goes into a footnote and, for PNG,
    into the file's metadata (a ``ujoint-provenance`` text chunk, JSON)."""
    import io
    import json

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    meta = None
    if provenance:
        stamp(ax.figure, provenance)
        if fmt == "png":
            meta = {"ujoint-provenance": json.dumps(provenance, default=str)}
    try:
        ax.figure.savefig(buf, format=fmt, dpi=120, metadata=meta)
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


def plot_zones(result, ax=None):
    """The unstable intervals of one Gamma as bars on the nu axis of the scanned range,
    each with its label; an interval open at the end of the range is drawn hatched (its
    edge there is the range's, not a found one)."""
    ax = _axes(ax, figsize=(7.0, 2.4))
    for k, iv in enumerate(result.intervals):
        open_end = iv.get("open_lo") or iv.get("open_hi")
        ax.barh(0.0, iv["nu_hi"] - iv["nu_lo"], left=iv["nu_lo"], height=0.5, color="C3",
                alpha=0.35, hatch="//" if open_end else None, edgecolor="C3")
        ax.annotate(iv["label"], (0.5 * (iv["nu_lo"] + iv["nu_hi"]), 0.25 + 0.25 * (k % 2)),
                    xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                    fontsize=8)
    ax.set_xlim(*result.nu_range)
    ax.set_ylim(-0.5, 1.0)
    ax.set_yticks([])
    ax.set_xlabel("speed ratio nu")
    ax.set_title(f"{result.case}, {result.model}: unstable intervals at Gamma = "
                 f"{result.gamma:g} ({len(result.intervals)}; scan step {result.scan_step:.2e})",
                 fontsize=9)
    ax.grid(alpha=0.3, axis="x")
    return ax


BIFURCATION_MARKERS = {"fold": ("o", "C3"), "period-doubling": ("s", "C2"),
                       "neimark-sacker": ("^", "C4")}


def plot_branch(result, ax=None, color="C0", label=None):
    """Amplitude (bearing-end displacement, mm) against the branch's parameter: stable
    points solid, unstable dashed, bifurcations marked. ``label``: one legend entry for
    the curve (several branches on one axes) instead of "stable" / "unstable"."""
    ax = _axes(ax)
    x = np.asarray(result.values)
    y = 1e3 * np.asarray(result.amplitude["displacement"])
    stable = result.stable
    for flag, style, name_ in ((True, "-", "stable"), (False, "--", "unstable")):
        yy = np.where(stable == flag, y, np.nan)
        # join each run to its neighbour so that the curve has no gaps at a change
        edge = np.flatnonzero(np.diff(stable.astype(int)) != 0)
        for i in edge:
            j = i if stable[i] != flag else i + 1
            yy[j] = y[j]
        if label is None:
            text = name_ if np.any(stable == flag) else None
        else:
            text = label if flag == bool(stable[0]) else None
        ax.plot(x, yy, style, color=color, lw=1.4, label=text)
    for kind, (m, c) in BIFURCATION_MARKERS.items():
        pts = [b for b in result.bifurcations if b["kind"] == kind]
        if pts:
            ax.plot([b["param"] for b in pts], [1e3 * b["displacement"] for b in pts], m,
                    color=c if label is None else color, ms=7, mfc="none", mew=1.6,
                    label=kind if label is None else None)
    name = {"nu": "speed ratio nu", "gamma": "torque Gamma", "alpha0": "alpha0 (deg)",
            "delta0": "delta0 (deg)"}[result.param]
    held = f"Gamma = {result.gamma:g}" if result.param == "nu" else f"nu = {result.nu:g}"
    ax.set_xlabel(name)
    ax.set_ylabel("largest bearing-end displacement (mm)")
    ax.set_title(f"{result.case}, {result.model}: periodic steady states"
                 f"{' of period 2' if result.periods == 2 else ''}, {held}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax
