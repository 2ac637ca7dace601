"""Figure helpers shared by the checks: the PASS / FAIL badge, saving into the result,
and the categorical verdict panel."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ujoint.plotting import save

PASS_COLOUR, FAIL_COLOUR = "C2", "C3"
BESIDE_COLOUR = "0.55"  # a verdict reported for information, not counted

def mark(ax, passed: bool, text: str = ""):
    """PASS / FAIL in the corner of a figure."""
    ax.text(0.995, 0.99, ("PASS" if passed else "FAIL") + (f" {text}" if text else ""),
            transform=ax.transAxes, ha="right", va="top", fontsize=9, fontweight="bold",
            color=PASS_COLOUR if passed else FAIL_COLOUR,
            bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.85})


def finish(ax, res, out: Path, stem: str):
    """PASS / FAIL on the figure, the verdict closest to failing (or the first failed one)
    under it, and save it as ``<stem>_<case>.png`` into the result."""
    from comparisons import verdicts as V

    mark(ax, res.passed)
    w = V.worst(res.verdicts)
    if w is not None:
        _leave_room(ax.figure, (0.0, 0.04, 1.0, 0.96))  # room for the verdict line
        share = "" if w.ratio is None else f": {100 * w.ratio:.0f} % of its tolerance"
        text = f"{'failed' if not w.passed else 'closest'}: {w.metric}{share}"
        ax.figure.text(0.995, 0.005, text, ha="right", va="bottom", fontsize=6,
                       color=colour(w.passed))
    res.figure = f"{stem}_{res.case}.png"
    save(ax, out / res.figure)


def _leave_room(fig, rect):
    """Lay ``fig`` out inside ``rect``: through its layout engine where it has one that
    takes a rectangle (tight or constrained), again by ``tight_layout`` where the figure
    was laid out once by it (matplotlib >= 3.11 leaves a placeholder engine there, whose
    ``set`` raises)."""
    from matplotlib.layout_engine import ConstrainedLayoutEngine, TightLayoutEngine

    engine = fig.get_layout_engine()
    if isinstance(engine, (TightLayoutEngine, ConstrainedLayoutEngine)):
        engine.set(rect=rect)
    elif engine is not None:
        fig.tight_layout(rect=rect)


def colour(ok):
    return PASS_COLOUR if ok else FAIL_COLOUR

def tick(metric: str) -> str:
    """A short two-line tick label from a verdict's metric ``"<point>, nu = x: <model>"``."""
    metric = metric.split(" (beside")[0]  # the reason is in the report, not on the axis
    point, _, model = metric.rpartition(": ")
    point = point.split(", nu =")[0].split(" (")[0]
    point = point.replace("stable between ", "stable ").replace(" and zone ", "-").replace(
        " and ", "-").replace("bending pair ", "bending ").replace(", ", "\n")
    return f"{point}\n{model.replace(' (must decay)', '')}"


def verdict_panel(ax, verdicts, ylabel, title):
    """Categorical panel: one column per verdict, the reference with its tolerance bar, the
    model's value as a marker (green pass, red fail, 'failed' where the model failed)."""
    x = np.arange(len(verdicts))
    for i, v in enumerate(verdicts):
        if v.comparison in ("rel", "abs"):
            tol = v.tolerance * (abs(v.reference) if v.comparison == "rel" else 1.0)
            ax.errorbar(i - 0.12, v.reference, yerr=tol, fmt="o", color="C0", ms=4, capsize=3,
                        label="reference (tolerance bar)" if i == 0 else None)
        else:
            ax.plot([i - 0.3, i + 0.3], [v.tolerance] * 2, "-", color="C0", lw=1.5,
                    label="bound (must stay below)" if i == 0 else None)
        if v.model_failure:
            ax.annotate("model\nfailed", (i, 0), fontsize=6, ha="center", color=FAIL_COLOUR)
        else:
            ax.plot(i + 0.12, v.value, "s", color=BESIDE_COLOUR if v.beside else colour(v.passed),
                    mfc="none", mew=1.6, ms=6)
    ax.axhline(0.0, color="k", lw=0.5)
    # symlog: the decay at stable points (1e-3 /rev) is visible beside zone growth (0.3 /rev)
    vals = [abs(v.value) for v in verdicts if not v.model_failure and v.value != 0]
    if vals:
        ax.set_yscale("symlog", linthresh=max(1e-4, min(vals)))
    ax.set_xticks(x)
    ax.set_xticklabels([tick(v.metric) for v in verdicts], fontsize=6, rotation=35, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.plot([], [], "s", color=PASS_COLOUR, mfc="none", label="model (green pass, red fail)")
    if any(v.beside for v in verdicts):
        ax.plot([], [], "s", color=BESIDE_COLOUR, mfc="none", label="beside (not counted)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, axis="y")
