"""Is the case's practical box stable? The first thing a reviewer reads in the report.

The checks compare models with each other; they say nothing about the design. This module
answers the design question on the reference model of the case (the rigid model where it
describes the shaft, else the flexible one, :func:`comparisons.points.reference_model`),
with the case's own joint: a Floquet chart over the practical box (the operating speeds of
:func:`comparisons.points.operating_speeds`, torques from 0 to gamma_max), its worst growth per revolution, where, and which
zone holds it.
"""

from __future__ import annotations

import numpy as np

from comparisons import points
from reduced_models.stability import chart, zones
from ujoint.cases import Case

# the grid: speeds spaced geometrically (the zones of the low modes are narrow and at low
# speed: 121 points from 0.2 nu_n1 to 10 nu_n1 are 3.3 % apart), torques evenly; a zone
# narrower than the spacing may be missed
N_NU, N_GAMMA = 121, 9


def box_safety(case: Case, n_nu: int = N_NU, n_gamma: int = N_GAMMA) -> dict:
    """``{"model", "nu", "gamma" (the box's ranges), "stable", "unstable_points", "points",
    "worst": {"growth_per_revolution", "nu", "gamma", "rpm", "torque", "zone"}}``; the zone
    is the unstable interval at the worst point's torque that holds it (its kind and modes),
    or None where the box is stable."""
    from comparisons.check import machine_of
    from ujoint.models import DRIVELINE

    if machine_of(case) == DRIVELINE:  # its torsion: driveline_box_safety
        return driveline_box_safety(case)
    model = points.reference_model(case)
    nus = np.geomspace(*points.operating_speeds(case), n_nu)
    gammas = np.linspace(0.0, case.gamma_max, n_gamma)
    ch = chart(model, nus, gammas)

    def zone_of(nu_w, g_w):
        res = zones(model, g_w, nus[0], nus[-1], n_scan=max(401, 5 * n_nu))
        for iv in res.intervals:
            if iv["nu_lo"] - 1e-9 <= nu_w <= iv["nu_hi"] + 1e-9:
                return {"kind": iv.get("kind"), "modes": list(iv.get("modes") or ()),
                        "order": iv.get("order"), "nu_lo": iv["nu_lo"], "nu_hi": iv["nu_hi"],
                        "title": points.zone_title(case, iv.get("kind"), iv.get("modes") or ())}
        return None

    return _verdict(case, model.name, ch, zone_of)


def _verdict(case, model_name: str, ch, zone_of) -> dict:
    """The safety dict of :func:`box_safety` from a chart ``ch`` over the box;
    ``zone_of(nu, gamma)``: the zone holding the worst point (asked only where some point
    grows)."""
    nus, gammas = ch.nu, ch.gamma
    growth = ch.growth_per_revolution
    i, j = np.unravel_index(np.argmax(growth), growth.shape)
    nu_w, g_w = float(nus[j]), float(gammas[i])
    unstable = ch.unstable
    zone = zone_of(nu_w, g_w) if unstable.any() else None
    return {"case": case.name, "model": model_name,
            "nu": [float(nus[0]), float(nus[-1])], "gamma": [0.0, float(gammas[-1])],
            "rpm": [case.rpm(float(nus[0])), case.rpm(float(nus[-1]))],
            "torque": [0.0, case.torque(float(gammas[-1]))],
            "stable": not bool(unstable.any()), "unstable_points": int(unstable.sum()),
            "points": int(unstable.size),
            "worst": {"growth_per_revolution": float(growth[i, j]), "nu": nu_w, "gamma": g_w,
                      "rpm": case.rpm(nu_w), "torque": case.torque(g_w), "zone": zone}}


def summary_text(s: dict) -> str:
    """The safety summary in words (the report's first paragraph)."""
    w = s["worst"]
    box = (f"speeds nu {s['nu'][0]:.4g}-{s['nu'][1]:.4g} ({s['rpm'][0]:.0f}-{s['rpm'][1]:.0f} rpm), "
           f"torques Gamma 0-{s['gamma'][1]:.3g} (0-{s['torque'][1]:.3g} N m)")
    where = (f"nu = {w['nu']:.4g} ({w['rpm']:.0f} rpm), Gamma = {w['gamma']:.3g} "
             f"({w['torque']:.3g} N m)")
    if s["stable"]:
        return (f"**{s['case']}: the practical box is stable** ({box}; {s['model']}, "
                f"{s['points']} points): the least decay is {w['growth_per_revolution']:.3g} "
                f"per revolution, at {where}.")
    zone = w["zone"]
    ztxt = "" if not zone else (f", in {zone['title']}" if zone["title"].startswith("zone")
                                else f", in the {zone['title']} zone")
    return (f"**{s['case']}: the practical box is NOT stable** ({box}; {s['model']}): "
            f"{s['unstable_points']} of {s['points']} points grow; the worst grows "
            f"{w['growth_per_revolution']:+.3g} per revolution at {where}{ztxt}. The checks "
            "below compare the models with each other; they do not make the box safe.")


# the driveline's design question: the linear chain with this many elements a shaft (the
# modes whose zones lie in an operating range are its lowest, converged to 1e-4 at 4
# elements; more elements put stiff modes in the chain that the Floquet engine must step
# through at the lowest speed), from a tenth of the largest speed; a window of this many speeds about
# every mode's principal zone in the operating range (the zones of a few degrees are ppm
# wide, below any geometric grid's spacing)
DRIVELINE_SEGMENTS = 4
ZONE_POINTS = 41


def driveline_box_safety(case, n_nu: int = 61, n_gamma: int = 3) -> dict:
    """:func:`box_safety` for a driveline (:class:`ujoint.driveline_case.Driveline`): its
    torsion by ``driveline-torsion`` at :data:`DRIVELINE_SEGMENTS` elements a shaft, on
    speeds from a tenth of nu_max to nu_max spaced geometrically together with a window
    of :data:`ZONE_POINTS` speeds across every principal zone in that range (twice its
    first-order width and the dropped shift of the validity line on each side), torques
    from none to the driveline's."""
    from reduced_models.torsion import mode_validity
    from ujoint import models

    model = models.make(models.TORSION, case, segments=DRIVELINE_SEGMENTS)
    lo, hi = case.nu_max / 10.0, case.nu_max
    nus = [np.geomspace(lo, hi, n_nu)]
    windows = {}
    for r in mode_validity(model):
        if lo <= r["nu_n"] <= hi:
            half = 2.0 * (r["width"] + r["dropped_shift"]) * r["nu_n"]
            w = np.linspace(r["nu_n"] - half, r["nu_n"] + half, ZONE_POINTS)
            windows[r["mode"]] = (float(w[0]), float(w[-1]))
            nus.append(w)
    nus = np.unique(np.concatenate(nus))
    gmax = float(case.gamma_from_torque(case.load.torque)) or float(case.gamma_max)
    gammas = np.linspace(0.0, gmax, n_gamma)
    ch = chart(model, nus, gammas)

    def zone_of(nu_w, g_w):
        for mode, (a, b) in windows.items():
            if a <= nu_w <= b:
                return {"kind": "principal", "modes": [mode], "order": 1, "nu_lo": a, "nu_hi": b,
                        "title": f"torsional mode {mode + 1} principal"}
        return None

    return _verdict(case, f"{model.name}, {DRIVELINE_SEGMENTS} elements a shaft", ch, zone_of)
