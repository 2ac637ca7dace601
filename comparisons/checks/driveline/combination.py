"""Driveline check 7: the lateral-torsional combination zone of an intermediate shaft, at
2 Omega = omega_whirl + omega_torsion, in both families."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.machines import machine
from comparisons.points import NotApplicable
from comparisons.tolerances import tolerance
from ujoint import models
from ujoint.driveline_case import Driveline
from ujoint.errors import SolverError
from ujoint.models import DRIVELINE, EXUDYN_LATERAL, LATERAL, TORSION

from . import common

CENTRE = tolerance("driveline-combination", "zone centre between families")
GROWTH = tolerance("driveline-combination", "growth at the zone centres")
FLOOR = tolerance("driveline-combination", "multibody growth floor")
OFFSET = 0.01  # the multibody runs beside the zone: its centre -+ this (relative)
WINDOW = 0.02  # the reduced scan: half the sum of the frequencies -+ this (relative)
# the multibody centre (from its frequencies) lies within about 1e-4 of its own zone's (the
# test with the reduced multipliers standing in): its growth there is counted only where the
# reduced zone is wider than this (relative)
WIDE = 1e-3
# a frequency the multibody run identifies lies within this of the reduced at-rest one (the
# whirl's gyroscopic split and the families' difference are a few tenths of a %)
BAND = 0.05
ELEMENTS = {"quick": 16, "default": 32, "thorough": 64}  # the beam's (0.56, 0.14, 0.035 % stiff)
REVOLUTIONS = {"quick": 60.0, "default": 100.0, "thorough": 100.0}


def applies(case) -> None:
    common.applies(case)
    if not case.bending_shafts:
        raise NotApplicable("no shaft is held by two crosses: nothing bends between joints")
    if not any(j.angle for j in case.joints):
        raise NotApplicable("every joint is straight: no joint couples bending and torsion")


def _reduced_zone(m, case, gamma):
    """(the combination zone of the lowest torsional mode and the first bending pair, the
    at-rest torsional and bending frequencies), the zone from a scan 2 % about half the sum
    of the at-rest frequencies (the whirl's gyroscopic shift is a few tenths of a %), the
    widest sum zone there."""
    from reduced_models.frequencies import natural_frequencies
    from reduced_models.stability import zones

    nu_t = float(natural_frequencies(common.model(TORSION, case)).nu_n[0])
    nu_b = float(m.spans[0].nu_n[0])
    c = 0.5 * (nu_t + nu_b)
    # a step of 5e-5 relative: a W's zones are 1e-4 wide (a scan of 121 missed them)
    z = [iv for iv in zones(m, gamma, (1.0 - WINDOW) * c, (1.0 + WINDOW) * c,
                            n_scan=int(2 * WINDOW / 5e-5) + 1).intervals if iv.kind == "sum"]
    # the widest: on the Z propeller shaft the forward whirl's (7 rpm wide; the backward
    # whirl's is 0.1 rpm)
    return (max(z, key=lambda iv: iv.nu_hi - iv.nu_lo) if z else None), nu_t, nu_b


def _identified(mu, nu, near, count):
    """At most ``count`` frequencies (units of Omega0) of the multipliers ``mu`` of a period
    pi / Omega closest to ``near`` and within :data:`BAND` of it: a mode at nu_x turns its
    multiplier by pi nu_x / nu, so its frequency is nu (2k +- theta / pi) for the
    multiplier's angle theta, the k that puts it nearest; one frequency per conjugate pair.
    Near a combination zone one mode's alias lies near the other's frequency (that is the
    resonance): give the multipliers of one kind of mode only (their ``mode_share``). Farther
    than the band an alias of another mode is nearer than the mode sought (on a spindle, a
    whirl at 1.27 for one at rest at 1.00): none is taken there."""
    theta = np.unique(np.round(np.abs(np.angle(np.asarray(mu))), 12))
    k = np.arange(0, int(near / nu) + 3)
    cand = np.concatenate([nu * (2 * k[:, None] + s * theta[None] / math.pi).ravel()
                           for s in (1.0, -1.0)])
    cand = np.unique(cand[np.abs(cand / near - 1.0) < BAND])
    return sorted(cand[np.argsort(np.abs(cand - near))[:count]])


@check("driveline-combination", applies=applies, machine=DRIVELINE, long=True)
def combination(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The combination zone of the lowest torsional mode and the first bending pair of the
    first shaft held by two crosses, at the driveline's torque: the reduced model's
    (``driveline-lateral``: its FE shaft bending, the torsion of ``driveline-torsion``, the
    joints' moments at both ends) from a scan 2 % about (nu_t + nu_b) / 2, edges by Brent's
    method; the multibody driveline's (``exudyn-driveline-lateral``, a geometrically exact
    beam between crosses, 32 elements; 16 with ``--quick``, 64 with ``--thorough``) from its
    own multipliers (one strobed run): at the reduced zone's centre -1 % it gives its torsional
    and forward-whirl frequencies, its zone's centre is their mean, where it must grow, and
    at the reduced centre +-1 % it must not. Verdicts: the centres within 1 %, the multibody
    growth above its floor at its centre and below it at +-1 %. The growth at the two
    centres (within 10 %) is reported beside, not counted: the reduced model's is not
    converged in the torsion's elements a shaft (1, 2, 4: 5.97, 5.85, 5.61e-3 /rev on the Z
    propeller shaft; the centre moves by 1.5e-4), with the joint spring's energy a whole
    square (the relief test), so not its unrelieved part; a converged reference must decide.
    The multibody run's torsional and whirl frequencies are taken within 5 % of the at-rest
    ones (farther, an alias of another mode is nearer). Where the
    reduced model has no such zone (the joints' couplings of the first bending shape
    cancelled), the multibody growth at the reduced sum -1 % and at its own centre must stay
    below its floor. A zone narrower than 1e-3 relative (a W's, 1.4e-4: its two joints'
    couplings of the first bending shape nearly cancel) may lie beside the multibody run at
    the centre its frequencies give: the growth there is then reported beside."""
    from multibody.driveline_lateral import multipliers
    from reduced_models.stability import floquet, floquet_sweep

    level = "quick" if quick else "thorough" if thorough else "default"
    gamma = common.operating_gamma(case)
    m = models.make(LATERAL, case, segments=common.SEGMENTS)
    z, nu_t, nu_b = _reduced_zone(m, case, gamma)
    verdicts, exu_rows = [], []
    g_r = None
    e = models.make(EXUDYN_LATERAL, case, segments=common.SEGMENTS, elements=ELEMENTS[level])

    def run(nu):
        r = multipliers(e, nu, gamma, revolutions=REVOLUTIONS[level])
        g = float(r.growth_per_revolution[0])
        exu_rows.append({"nu": nu, "growth_per_revolution": g, "residual": r.error_estimate,
                         "multipliers": [[float(x.real), float(x.imag)] for x in r.multipliers[:6]]})
        return r, g

    # where the reduced zone is (or, absent, where it would be: the sum of the frequencies)
    centre_r = z.centre if z is not None else 0.5 * (nu_t + nu_b)
    below, g_lo = run(centre_r * (1.0 - OFFSET))
    mu, share = np.asarray(below.multipliers), np.asarray(below.mode_share)
    tors = _identified(mu[share < 0.5], below.nu, nu_t, 1)
    whirl = _identified(mu[share >= 0.5], below.nu, nu_b, 2)
    ident = {"torsion": tors, "whirl": whirl, "at_nu": below.nu}
    if not tors or not whirl:
        raise SolverError(
            f"{EXUDYN_LATERAL} at nu = {below.nu:g}: no multiplier of a "
            f"{'torsional' if not tors else 'bending'} mode within {100 * BAND:g} % of the "
            f"at-rest {nu_t if not tors else nu_b:.4g} (multipliers {np.round(mu, 6).tolist()})")
    centre_e = 0.5 * (tors[0] + max(whirl))
    _, g_e = run(centre_e)
    if z is not None:
        g_r = float(2.0 * math.log(floquet(m, centre_r, gamma).spectral_radius[0]))
        _, g_hi = run(centre_r * (1.0 + OFFSET))
        verdicts += [
            V.rel("the zone's centre: multibody against reduced", centre_e, centre_r, CENTRE,
                  LATERAL),
            # beside: the reduced growth is not converged in the torsion's elements
            V.rel("growth per revolution at the zone centres", g_e, g_r, GROWTH, LATERAL,
                  beside=True)]
        for label, g in (("-1 %", g_lo), ("+1 %", g_hi)):
            verdicts.append(V.at_most(f"{EXUDYN_LATERAL}: growth at the reduced centre {label}",
                                      g, FLOOR, unit="/rev"))
        # a zone narrower than the multibody centre's uncertainty may lie beside that run
        narrow = (z.nu_hi - z.nu_lo) < WIDE * centre_r
        verdicts.append(V.at_least(f"{EXUDYN_LATERAL}: growth at its own centre", g_e, FLOOR,
                                   unit="/rev", beside=narrow))
    else:
        # no reduced zone: the joints' couplings of this pair cancel; the multibody
        # driveline must not grow there either
        verdicts.append(V.at_most(f"{EXUDYN_LATERAL}: growth where the zone would be (the "
                                  f"reduced model has none)", max(g_lo, g_e), FLOOR, unit="/rev"))
        centre_e = None
    res = CheckResult(
        name="driveline-combination", case=case.name, models=[LATERAL, EXUDYN_LATERAL],
        metrics={"reduced": {"nu_t": nu_t, "nu_b": nu_b, "zone": None if z is None else
                             [z.nu_lo, z.nu_hi], "label": None if z is None else z.label,
                             "centre": centre_r, "growth_per_revolution": g_r},
                 "multibody": {"identified": ident, "centre": centre_e, "runs": exu_rows}},
        tolerance=f"centres within {100 * CENTRE:g} %, growth within {100 * GROWTH:g} %",
        verdicts=verdicts,
        machines={"driveline": machine(m, e, note=f"{common.SEGMENTS} element a shaft in the "
                                       "torsion; the bending shaft: FE (reduced), "
                                       f"{ELEMENTS[level]} beam elements (multibody)")},
        details={"gamma": gamma, "elements": ELEMENTS[level], "revolutions": REVOLUTIONS[level]},
        summary=(f"no zone of this pair in either family near {case.rpm(centre_r):.0f} rpm "
                 f"(multibody growth {max(g_lo, g_e):.1e} /rev)") if z is None else (
            f"{z.label} at {case.rpm(centre_r):.0f} rpm (reduced, growth {g_r:.2e} /rev), "
            + (f"{case.rpm(centre_e):.0f} rpm (multibody, {g_e:.2e} /rev)"
               if centre_e is not None else "multibody not found")))
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(7.5, 3.6))
    nus = np.linspace(centre_r * (1.0 - 1.5 * OFFSET), centre_r * (1.0 + 1.5 * OFFSET), 301)
    sc = floquet_sweep(m, nus, gamma)
    ax.plot(case.rpm(nus), 2.0 * np.log(sc.spectral_radius), "-", color="C0",
            label=f"{LATERAL} (FE shaft)")
    ax.plot([case.rpm(r["nu"]) for r in exu_rows],
            [r["growth_per_revolution"] for r in exu_rows], "s", color="C1", ms=7,
            label=f"{EXUDYN_LATERAL} ({ELEMENTS[level]} beam elements)")
    if z is not None:
        ax.axvline(case.rpm(centre_r), color="C0", lw=0.8, ls=":")
    if centre_e is not None:
        ax.axvline(case.rpm(centre_e), color="C1", lw=0.8, ls=":")
    ax.axhline(FLOOR, color="C3", ls="--", lw=0.8, label=f"multibody floor {FLOOR:g} /rev")
    ax.set_xlabel("driving speed (rpm)")
    ax.set_ylabel("largest growth per revolution")
    ax.set_title(f"{case.name}: the lateral-torsional combination zone\n2 Omega = omega_whirl + "
                 f"omega_torsion, {case.load.torque:g} N m", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    finish(ax, res, out, "driveline-combination")
    return res
