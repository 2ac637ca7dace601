"""Driveline check 4: growth mode by mode across the families, at the middle of each
mode's principal zone as each family places it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.machines import machine
from comparisons.tolerances import tolerance
from ujoint.driveline_case import Driveline
from ujoint.models import DRIVELINE, EXUDYN_TORSION, TORSION, TORSION_EXACT

from . import common

MULTIBODY = tolerance("driveline-growth", "multibody growth against the exact chain")
LINEAR = tolerance("driveline-growth", "linear growth against the exact chain")
FLOOR = tolerance("driveline-growth", "floor")


def growth_of(z: dict) -> float:
    """Growth per revolution at the zone's middle (or, where the pair never split, at its
    nearest approach to -1)."""
    if z["found"]:
        return float(z["growth_per_revolution"])
    return 2.0 * math.log(z["radius"])


def growth_verdict(metric, value, reference, reference_name, rel, **kw):
    """|value - reference| within ``rel`` of the reference or FLOOR per revolution."""
    return V.absolute(metric, value, reference, max(rel * abs(reference), FLOOR),
                      reference_name, unit="/rev", **kw)


@check("driveline-growth", applies=common.applies, machine=DRIVELINE, long=True)
def growth(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Per mode (every mode below 3 nu_max, at least two) at the driveline's torque: the
    growth per revolution at the middle of its principal zone (between the edges where the
    multiplier pair collides at -1, :func:`ujoint.zone_scan.principal_zone`) in the three
    families of the one-element machine: ``exudyn-driveline-torsion`` (its period map) and
    ``driveline-torsion`` (Floquet) against ``driveline-torsion-exact`` (shooting), within
    1 % (the multibody chain) or 5 % (the linear model, first order in the joints'
    harmonics) or 1e-6 per revolution. The growth at the middle measures the joints' modulation of
    that mode, whatever shift each family gives the zone. The linear model counts where its
    validity line places the mode's zone and is set beside elsewhere."""
    rows, verdicts = [], []
    ref_name = TORSION_EXACT
    for row in common.modes(case):
        r = row["mode"]
        zs = {name: common.zone(name, case, r) for name in common.FAMILIES}
        g = {name: growth_of(z) for name, z in zs.items()}
        title = common.mode_title(case, r)
        verdicts.append(growth_verdict(f"{title}: {EXUDYN_TORSION}'s growth", g[EXUDYN_TORSION],
                                       g[TORSION_EXACT], ref_name, MULTIBODY))
        verdicts.append(growth_verdict(f"{title}: {TORSION}'s growth", g[TORSION],
                                       g[TORSION_EXACT], ref_name, LINEAR, beside=not row["placed"]))
        rows.append({"mode": r + 1, "nu_n": row["nu_n"], "placed_by_linear": row["placed"],
                     "growth_per_revolution": g,
                     "middle": {n: z["middle"] for n, z in zs.items()},
                     "evaluations": {n: z["evaluations"] for n, z in zs.items()}})
    models_ = [common.model(n, case) for n in common.FAMILIES]
    res = CheckResult(
        name="driveline-growth", case=case.name, models=list(common.FAMILIES),
        metrics={"modes": rows},
        tolerance=f"{100 * MULTIBODY:g} % (multibody), {100 * LINEAR:g} % (linear) or {FLOOR:g} /rev",
        verdicts=verdicts,
        machines={"torsion": machine(*models_, note=f"{common.SEGMENTS} element a shaft in "
                                     "every family")},
        details={"gamma": common.operating_gamma(case), "segments": common.SEGMENTS},
        summary="; ".join(
            f"mode {row['mode']}: " + ", ".join(f"{n} {v:.4g}" for n, v in
                                                row["growth_per_revolution"].items()) + " /rev"
            for row in rows))
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(8.0, 3.8))
    width = 0.25
    x = np.arange(len(rows))
    for k, n in enumerate(common.FAMILIES):
        ax.bar(x + (k - 1) * width, [row["growth_per_revolution"][n] for row in rows], width,
               label=n, color=f"C{k}")
    ax.set_xticks(x, [f"mode {row['mode']}\n{case.rpm(row['nu_n']):.0f} rpm" for row in rows])
    values = [v for row in rows for v in row["growth_per_revolution"].values()]
    if min(values) > 0:
        ax.set_yscale("log")
        ax.set_ylim(0.3 * min(values), 3.0 * max(values))
    else:  # a damped zone may decay
        ax.set_yscale("symlog", linthresh=1e-7)
    ax.set_ylabel("growth per revolution at the zone's middle")
    ax.set_title(f"{case.name}: growth in each mode's principal zone, three families", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3, axis="y")
    finish(ax, res, out, "driveline-growth")
    return res
