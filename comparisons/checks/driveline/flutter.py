"""Driveline check 6: no torque flutter in the practical box, in every family."""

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
from ujoint.models import DRIVELINE, EXUDYN_TORSION, TORSION

from . import common

TOL = tolerance("driveline-flutter", "growth off the zones")
SPEEDS = (0.25, 0.5, 0.75, 1.0)  # shares of the largest operating speed
# a speed closer than this (relative) to a mode's zone, principal (nu_n) or second (nu_n / 2),
# is moved off it: the check is about growth the zones do not explain
CLEARANCE = 2e-3


def box_points(case: Driveline) -> list[tuple[float, float]]:
    """(nu, Gamma): the speeds :data:`SPEEDS` of nu_max, each moved off every zone of the
    chain's modes by :data:`CLEARANCE`, at no torque and the driveline's."""
    from reduced_models.frequencies import natural_frequencies

    nu_n = np.asarray(natural_frequencies(common.model(TORSION, case)).nu_n)
    centres = np.concatenate([nu_n, nu_n / 2.0])
    pts = []
    for share in SPEEDS:
        nu = share * case.nu_max
        for _ in range(10):
            near = centres[np.abs(nu / centres - 1.0) < CLEARANCE]
            if not len(near):
                break
            nu = float(near[0]) * (1.0 - 2.0 * CLEARANCE)
        pts.append(nu)
    return [(nu, g) for nu in pts for g in (0.0, common.operating_gamma(case))]


@check("driveline-flutter", applies=common.applies, machine=DRIVELINE)
def flutter(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The torque through a chain of Hooke joints is conservative (a load torque on the
    output is a potential; the joints are ideal), so off the parametric zones nothing grows:
    at a quarter, half, three quarters and all of nu_max (each moved 0.2 % off any mode's
    principal or second zone), with no torque and the driveline's, every family's largest
    growth per revolution at most 2e-6 (the multipliers' resolution: shooting with
    finite-difference Jacobians and the multibody map's central differences, 1e-8 to 1e-7
    a period). Undamped, the product of the reduced models' multipliers is 1 (beside); the
    multibody chain's is not (recorded): generalized-alpha damps the chain's stiff modes
    numerically (omega h reaches 0.6 for the propeller shafts' third mode at a quarter of the
    top speed), which also makes its verdict blind to growth in those modes. This is the chain's
    torsion: the intermediate shaft's lateral motion, where the single joint's follower
    torque flutters, is not in these models."""
    pts = box_points(case)
    verdicts, rows = [], []
    damped = bool(case.driver.damping or case.load.damping)
    for name in common.FAMILIES:
        g, liou = [], []
        for nu, gamma in pts:
            mu = common.multipliers(name, case, nu, gamma)
            g.append(2.0 * math.log(float(np.max(np.abs(mu)))))
            liou.append(abs(abs(complex(np.prod(mu))) - 1.0))
        worst = int(np.argmax(g))
        verdicts.append(V.at_most(f"{name}: largest growth off the zones over the box", g[worst],
                                  TOL, unit="/rev"))
        if not damped and name != EXUDYN_TORSION:
            verdicts.append(V.at_most(f"{name}: |product of the multipliers| - 1 (Liouville)",
                                      max(liou), 1e-5, beside=True))
        rows.append({"model": name, "growth_per_revolution": g, "worst_point": list(pts[worst]),
                     "liouville": max(liou)})
    models_ = [common.model(n, case) for n in common.FAMILIES]
    res = CheckResult(
        name="driveline-flutter", case=case.name, models=list(common.FAMILIES),
        metrics={"points": [list(p) for p in pts], "models": rows},
        tolerance=f"<= {TOL:g} /rev", verdicts=verdicts,
        machines={"torsion": machine(*models_, note=f"{common.SEGMENTS} element a shaft in "
                                     "every family")},
        details={"damped": damped, "clearance": CLEARANCE},
        summary="largest growth off the zones: " + ", ".join(
            f"{row['model']} {max(row['growth_per_revolution']):.1e}" for row in rows) + " /rev")
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(8.0, 3.6))
    nus = sorted({p[0] for p in pts})
    for k, row in enumerate(rows):
        for j, gamma in enumerate(sorted({p[1] for p in pts})):
            y = [row["growth_per_revolution"][i] for i, p in enumerate(pts) if p[1] == gamma]
            ax.plot([case.rpm(n) for n in nus], y, "os"[j] + "-", color=f"C{k}", ms=5,
                    label=f"{row['model']}, {case.torque(gamma):.0f} N m")
    ax.axhline(TOL, color="C3", ls="--", lw=0.8, label=f"tolerance {TOL:g} /rev")
    ax.set_yscale("symlog", linthresh=1e-10)
    ax.set_xlabel("driving speed (rpm)")
    ax.set_ylabel("largest growth per revolution")
    ax.set_title(f"{case.name}: no growth off the zones (torque conservative through the joints)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    finish(ax, res, out, "driveline-flutter")
    return res
