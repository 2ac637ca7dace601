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
from ujoint.models import DRIVELINE, EXUDYN_LATERAL, EXUDYN_TORSION, LATERAL, TORSION

from . import common

TOL = tolerance("driveline-flutter", "growth off the zones")
FLOOR = tolerance("driveline-combination", "multibody growth floor")
SPEEDS = (0.25, 0.5, 0.75, 1.0)  # shares of the largest operating speed
LATERAL_SPEEDS = (0.5, 1.0)  # the multibody bending driveline's (one long run a point)
# a speed closer than this (relative) to a mode's zone, principal (nu_n) or second (nu_n / 2),
# is moved off it: the check is about growth the zones do not explain
CLEARANCE = 2e-3
# with bending, every sum of two modes' frequencies makes a zone too, and the whirl's
# gyroscopic shift (0.2 % on the propeller shafts) moves them from the at-rest sums
LATERAL_CLEARANCE = 1e-2


def _off_zones(case, name, speeds, clearance, combinations=False) -> list:
    """The speeds (shares of nu_max), each moved off every zone of model ``name``'s at-rest
    modes by ``clearance``: principal (nu_n) and second (nu_n / 2), and with
    ``combinations`` every (nu_i + nu_j) / 2."""
    from reduced_models.frequencies import natural_frequencies

    nu_n = np.asarray(natural_frequencies(common.model(name, case)).nu_n)
    centres = [nu_n, nu_n / 2.0]
    if combinations:
        i, j = np.triu_indices(len(nu_n), 1)
        centres.append(0.5 * (nu_n[i] + nu_n[j]))
    centres = np.concatenate(centres)
    pts = []
    for share in speeds:
        nu = share * case.nu_max
        for _ in range(20):
            near = centres[np.abs(nu / centres - 1.0) < clearance]
            if not len(near):
                break
            nu = float(near.min()) * (1.0 - 2.0 * clearance)
        pts.append(nu)
    return pts


def box_points(case: Driveline) -> list[tuple[float, float]]:
    """(nu, Gamma): the speeds :data:`SPEEDS` of nu_max, each moved off every zone of the
    chain's modes by :data:`CLEARANCE`, at no torque and the driveline's."""
    pts = _off_zones(case, TORSION, SPEEDS, CLEARANCE)
    return [(nu, g) for nu in pts for g in (0.0, common.operating_gamma(case))]


def lateral_points(case: Driveline, speeds=SPEEDS, torques=None) -> list[tuple[float, float]]:
    """The box points of the bending driveline: off its zones, sums included, by
    :data:`LATERAL_CLEARANCE`; no torque and the driveline's (``torques``: the groups)."""
    pts = _off_zones(case, LATERAL, speeds, LATERAL_CLEARANCE, combinations=True)
    gammas = (0.0, common.operating_gamma(case)) if torques is None else torques
    return [(nu, g) for nu in pts for g in gammas]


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
    torsion. Where a shaft is held by two crosses its bending, where the single joint's
    follower torque flutters, is checked too: ``driveline-lateral`` at the same shares of
    nu_max moved 1 % off every zone of its modes, sums included (2e-6 /rev, Liouville beside),
    and ``exudyn-driveline-lateral`` at half and all of nu_max under the driveline's torque
    (its floor 2e-4 /rev, what one strobed run resolves)."""
    verdicts, rows = [], []
    damped = bool(case.driver.damping or case.load.damping)
    families = [(n, box_points(case), TOL) for n in common.FAMILIES]
    if case.bending_shafts:
        families += [(LATERAL, lateral_points(case), TOL),
                     (EXUDYN_LATERAL, lateral_points(case, LATERAL_SPEEDS,
                                                     (common.operating_gamma(case),)), FLOOR)]
    pts = families[0][1]
    for name, pts_, tol in families:
        g, liou = [], []
        for nu, gamma in pts_:
            mu = common.multipliers(name, case, nu, gamma)
            g.append(2.0 * math.log(float(np.max(np.abs(mu)))))
            liou.append(abs(abs(complex(np.prod(mu))) - 1.0))
        worst = int(np.argmax(g))
        verdicts.append(V.at_most(f"{name}: largest growth off the zones over the box", g[worst],
                                  tol, unit="/rev"))
        if not damped and name not in (EXUDYN_TORSION, EXUDYN_LATERAL):
            verdicts.append(V.at_most(f"{name}: |product of the multipliers| - 1 (Liouville)",
                                      max(liou), 1e-5, beside=True))
        rows.append({"model": name, "points": [list(p) for p in pts_],
                     "growth_per_revolution": g, "worst_point": list(pts_[worst]),
                     "liouville": max(liou)})
    names = [f[0] for f in families]
    models_ = [common.model(n, case) for n in names]
    nt = len(common.FAMILIES)  # the torsion's models first, then the bending ones
    machines = {"torsion": machine(*models_[:nt], note=f"{common.SEGMENTS} element a shaft in "
                                   "every family")}
    if models_[nt:]:
        machines["bending"] = machine(*models_[nt:], note="the shafts held by two crosses bend "
                                      "(FE shaft, beam elements); the torsion as above")
    res = CheckResult(
        name="driveline-flutter", case=case.name, models=names,
        metrics={"points": [list(p) for p in pts], "models": rows},
        tolerance=f"<= {TOL:g} /rev", verdicts=verdicts,
        machines=machines,
        details={"damped": damped, "clearance": CLEARANCE},
        summary="largest growth off the zones: " + ", ".join(
            f"{row['model']} {max(row['growth_per_revolution']):.1e}" for row in rows) + " /rev")
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(8.0, 3.6))
    for k, row in enumerate(rows):
        pts_ = [tuple(p) for p in row["points"]]
        for j, gamma in enumerate(sorted({p[1] for p in pts_})):
            x = [case.rpm(p[0]) for p in pts_ if p[1] == gamma]
            y = [row["growth_per_revolution"][i] for i, p in enumerate(pts_) if p[1] == gamma]
            ax.plot(x, y, "os"[j] + "-", color=f"C{k}", ms=5,
                    label=f"{row['model']}, {case.torque(gamma):.0f} N m")
    ax.axhline(TOL, color="C3", ls="--", lw=0.8, label=f"tolerance {TOL:g} /rev")
    if case.bending_shafts:
        ax.axhline(FLOOR, color="C4", ls=":", lw=0.8,
                   label=f"{EXUDYN_LATERAL}'s floor {FLOOR:g} /rev")
    ax.set_yscale("symlog", linthresh=1e-10)
    ax.set_xlabel("driving speed (rpm)")
    ax.set_ylabel("largest growth per revolution")
    ax.set_title(f"{case.name}: no growth off the zones (torque conservative through the joints)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    finish(ax, res, out, "driveline-flutter")
    return res
