"""What the driveline checks share: the machine every family builds (the lumped torsion at
:data:`SEGMENTS` elements a shaft), the modes whose principal zones they look at, each
model's multipliers and its principal zone (found once a run and shared by the growth and
zone checks), and the driveline's schematic for the report."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from comparisons.points import NotApplicable
from ujoint import models
from ujoint.driveline_case import Driveline
from ujoint.models import EXUDYN_TORSION, TORSION, TORSION_EXACT
from ujoint.zone_scan import principal_zone

# one element a shaft in every family: the same lumped machine (the driveline-frequencies
# check says how far that machine's modes are from the continuous shafts')
SEGMENTS = 1
FAMILIES = (TORSION, TORSION_EXACT, EXUDYN_TORSION)
# the modes a check looks at: those whose principal zone lies below this multiple of the
# largest operating speed (a design review's speed margin), and at least the first two
SPEED_MARGIN = 3.0
# options of each family's multipliers in the checks: the exact chain's shooting to 1e-9
# (its default 1e-11 costs 4x; the multipliers move by 1e-9 between the two, far inside
# every tolerance)
OPTIONS = {TORSION_EXACT: {"rtol": 1e-9}}
# a multiplier counts as growing beyond 1 + this (the models' own zone scans use it)
UNSTABLE = 1e-7


def applies(case) -> None:
    """Refuses a driveline without torsion (its models need a degree of freedom); a
    single-joint case never reaches it (:func:`comparisons.check.applicability` asks the
    check's machine first)."""
    from ujoint.driveline_torsion import lumped_torsion

    if not lumped_torsion(case, SEGMENTS).nodes:
        raise NotApplicable("the driveline has no torsional degree of freedom at one element "
                            "a shaft (a rigid coupling and a constant-speed load)")


@lru_cache(maxsize=8)
def model(name: str, case: Driveline, steps: int | None = None, tiny: float | None = None):
    """Family ``name``'s model of the one-element machine; ``steps``, ``tiny``: the multibody
    chain's steps a revolution and its crosses' and yokes' inertia as a share of the least
    node's (None: its defaults)."""
    extra = {k: v for k, v in (("steps_per_rev", steps), ("tiny", tiny)) if v is not None}
    return models.make(name, case, segments=SEGMENTS, **extra)


def operating_gamma(case: Driveline) -> float:
    """The torque group the driveline carries (its load's mean torque)."""
    return float(case.gamma_from_torque(case.load.torque))


@lru_cache(maxsize=512)
def multipliers(name: str, case: Driveline, nu: float, gamma: float,
                steps: int | None = None, tiny: float | None = None) -> np.ndarray:
    """All multipliers of one family over the period pi / Omega at (nu, Gamma)."""
    m = model(name, case, steps, tiny)
    r = models.spec_of(m).analysis("floquet")(m, nu, gamma, **OPTIONS.get(name, {}))
    return np.ravel(r.multipliers)


@lru_cache(maxsize=8)
def modes(case: Driveline) -> tuple:
    """The modes the checks look at (:data:`SPEED_MARGIN`), each the linear model's
    :func:`reduced_models.torsion.mode_validity` row: ``nu_n``, its zone's first-order
    ``width`` and the ``dropped_shift`` (relative), ``placed``."""
    from reduced_models.torsion import mode_validity

    rows = mode_validity(model(TORSION, case))
    keep = [r for r in rows if r["nu_n"] <= SPEED_MARGIN * case.nu_max]
    return tuple(keep if len(keep) >= 2 else rows[:2])


@lru_cache(maxsize=64)
def zone(name: str, case: Driveline, mode: int, steps: int | None = None,
         tiny: float | None = None) -> dict:
    """The principal zone of at-rest ``mode`` in family ``name`` at the operating torque
    (:func:`ujoint.zone_scan.principal_zone`, edges to 1e-9 relative): bracketed about the
    mode's nu_n shifted by the linear model's dropped term (the exact chain's zone sits
    there, the linear one below), the bracket twice the zone's first-order width and that
    shift, and at least 1e-4 (the multibody chain's period error is 2e-5)."""
    row = next(r for r in modes(case) if r["mode"] == mode)
    gamma = operating_gamma(case)
    c = row["nu_n"] * (1.0 + row["dropped_shift"])
    half = row["nu_n"] * max(2.0 * (row["width"] + row["dropped_shift"]), 1e-4)
    z = principal_zone(lambda nu: multipliers(name, case, nu, gamma, steps, tiny), c, half,
                       xtol=1e-9 * row["nu_n"], tolerance=UNSTABLE)
    z.update(mode=mode, model=name, nu_n=row["nu_n"], gamma=gamma)
    return z


def mode_title(case: Driveline, mode: int) -> str:
    row = next(r for r in modes(case) if r["mode"] == mode)
    return f"torsional mode {mode + 1} (nu_n = {row['nu_n']:.5g}, {case.rpm(row['nu_n']):.0f} rpm)"


def draw(ax, case: Driveline):
    """The driveline's schematic: the shafts' centre lines in the plane of the first bend
    (each shaft's axis from :meth:`ujoint.driveline.Chain.frames`, drawn as its projection
    on the x-z plane with the angles exaggerated), each joint with its angle, bend plane and
    yoke phase, the supports and the driver's and load's laws."""
    chain = case.chain()
    F = chain.frames()
    # exaggerate the bends so a 3 deg joint is visible, keeping their signs and ratios
    largest = max(j.angle for j in case.joints) or 1.0
    scale = math.radians(20.0) / largest if largest < math.radians(20.0) else 1.0
    lengths = [0.4 * max(s.length for s in case.shafts)] + [s.length for s in case.shafts]
    p = np.zeros(2)
    pts = [p.copy()]
    for i, L in enumerate(lengths):
        k = F[i][:, 2]
        lateral = math.atan2(k[0], k[2]) * scale  # the bend seen in the x-z plane
        p = p + L * np.array([math.cos(lateral), math.sin(lateral)])
        pts.append(p.copy())
    pts = np.array(pts)
    ax.plot(pts[:2, 0], pts[:2, 1], "-", color="0.5", lw=3)  # the driver's shaft
    for i in range(1, len(pts) - 1):
        s = case.shafts[i - 1]
        ax.plot(pts[i:i + 2, 0], pts[i:i + 2, 1], "-", color="C0" if s.support == "joints" else "C2",
                lw=3)
        mid = 0.5 * (pts[i] + pts[i + 1])
        ax.annotate(f"{s.name} ({s.support})", mid, textcoords="offset points", xytext=(0, -14),
                    ha="right" if i == len(pts) - 2 else "center", fontsize=7)
    for j, joint in enumerate(case.joints, start=1):
        ax.plot(*pts[j], "o", ms=8, mfc="white", mec="k")
        ax.annotate(f"joint {j}: {math.degrees(joint.angle):g} deg\nplane "
                    f"{math.degrees(joint.plane):g} deg, phase {math.degrees(joint.phase):g} deg",
                    pts[j], textcoords="offset points", xytext=(0, 10), ha="center", fontsize=7)
    # under the driver's shaft from its far end (to its left a long law ran off the figure)
    ax.annotate(f"driver:\n{case.idealization.as_dict()['driver']}", pts[0],
                textcoords="offset points", xytext=(0, -8), ha="left", va="top", fontsize=7)
    ax.annotate(f"load:\n{case.load.kind},\n{case.load.torque:g} N m", pts[-1],
                textcoords="offset points", xytext=(6, -6), ha="left", va="top", fontsize=7)
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.3, 0.6)
    ax.axis("off")
    ax.set_title(f"{case.name}: the chain (bends drawn x{scale:.3g})", fontsize=9)
