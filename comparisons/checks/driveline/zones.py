"""Driveline check 5: the torsional zones' edges across the families, and the linear
model's validity line against the displacement it predicts."""

from __future__ import annotations

from pathlib import Path

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.machines import machine
from comparisons.tolerances import tolerance
from ujoint.driveline_case import Driveline
from ujoint.models import DRIVELINE, EXUDYN_TORSION, TORSION, TORSION_EXACT

from . import common

EDGE = tolerance("driveline-zones", "edges between families")
WIDTH = {EXUDYN_TORSION: tolerance("driveline-zones", "multibody width against the exact chain"),
         TORSION: tolerance("driveline-zones", "linear width against the exact chain")}
SHIFT = tolerance("driveline-zones", "linear zone's displacement against its validity estimate")
LIMIT = tolerance("driveline-zones", "multibody zone extrapolated to a zero step and massless crosses")


def convergence(case, rows) -> dict:
    """What decides between the multibody chain and the exact one where their zones differ:
    the multibody zone of the widest mode (its middle the most precise) at its default step
    h and inertia share t of its crosses and yokes, at h / 2, and at h / 2 with 10 t; its
    middle's shift from the exact chain's, d(h, t) = a h^2 + b t (the integrator's second
    order; the small bodies' inertia at first order), extrapolated to h = t = 0. A
    principal zone sits where the mode's frequency meets the driving speed, so the
    integrator's relative period error ((omega h)^2 / 12 at the same omega h for every
    principal zone) shifts every mode's zone alike."""
    from multibody.driveline import DEFAULT_STEPS_PER_REV, DEFAULT_TINY

    row = max(rows, key=lambda r: r["width"])
    r = row["mode"]
    ref = common.zone(TORSION_EXACT, case, r)
    runs = [(DEFAULT_STEPS_PER_REV, DEFAULT_TINY), (2 * DEFAULT_STEPS_PER_REV, DEFAULT_TINY),
            (2 * DEFAULT_STEPS_PER_REV, 10 * DEFAULT_TINY)]
    zs = [common.zone(EXUDYN_TORSION, case, r, steps, tiny) for steps, tiny in runs]
    if not (ref["found"] and all(z["found"] for z in zs)):
        return {"mode": r, "found": False}
    d_c, d_f, d_t = (z["middle"] / ref["middle"] - 1.0 for z in zs)
    step_part = (d_c - d_f) / 3.0  # a (h / 2)^2: from h to h / 2 the error falls by 4
    inertia_part = (d_t - d_f) / 9.0  # b t
    return {"mode": r, "found": True, "runs": [list(x) for x in runs],
            "shift": [d_c, d_f, d_t], "step_part_at_fine": step_part,
            "inertia_part": inertia_part, "extrapolated_shift": d_f - step_part - inertia_part}


def _edges(z) -> tuple:
    return (z["lo"], z["hi"]) if z["found"] else (None, None)


@check("driveline-zones", applies=common.applies, machine=DRIVELINE, long=True)
def zones(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Per mode (every mode below 3 nu_max, at least two) at the driveline's torque, the
    edges of its principal zone (where the multiplier pair collides at -1, Brent's method
    to 1e-9) in the three families of the one-element machine: ``exudyn-driveline-torsion``
    against ``driveline-torsion-exact``, each edge within 1e-3 relative in speed and the
    width within 1 %, and what decides where they differ (:func:`convergence`: the
    multibody zone extrapolated to a zero step and massless crosses within 1e-6 of the
    exact chain's); ``driveline-torsion`` likewise (its width within 5 %) where its validity
    line places the zone. Where it does not, the linear zone's displacement from the exact chain's middle against the shift its
    validity line predicts (the dropped O(k R^2)), within 30 %: the validity line is itself
    checked. ``--quick`` leaves the extrapolation out."""
    verdicts, rows = [], []
    for row in common.modes(case):
        r = row["mode"]
        zs = {name: common.zone(name, case, r) for name in common.FAMILIES}
        ref = zs[TORSION_EXACT]
        title = common.mode_title(case, r)
        for name in (EXUDYN_TORSION, TORSION):
            z = zs[name]
            side = name == TORSION and not row["placed"]
            for k, edge in enumerate(("lower", "upper")):
                verdicts.append(V.rel(f"{title}: {name}'s {edge} edge", _edges(z)[k],
                                      _edges(ref)[k], EDGE, TORSION_EXACT, beside=side))
            w = None if not z["found"] else z["hi"] - z["lo"]
            w_ref = None if not ref["found"] else ref["hi"] - ref["lo"]
            verdicts.append(V.rel(f"{title}: {name}'s zone width", w, w_ref, WIDTH[name],
                                  TORSION_EXACT, beside=side))
        shift = None
        if ref["found"] and zs[TORSION]["found"]:
            shift = (ref["middle"] - zs[TORSION]["middle"]) / row["nu_n"]
        if not row["placed"]:
            verdicts.append(V.rel(f"{title}: the linear zone's displacement below the exact "
                                  "chain's (relative)", shift, row["dropped_shift"], SHIFT,
                                  "the validity line's estimate"))
        rows.append({"mode": r + 1, "nu_n": row["nu_n"], "placed_by_linear": row["placed"],
                     "first_order_width": row["width"], "dropped_shift": row["dropped_shift"],
                     "linear_displacement": shift,
                     "edges": {n: list(_edges(z)) for n, z in zs.items()}})
    # the extrapolation costs three multibody zones: the full run's, not --quick's
    conv = {"found": False, "skipped": "--quick"} if quick else convergence(case, common.modes(case))
    if conv["found"]:
        t = common.mode_title(case, conv["mode"])
        verdicts.append(V.at_most(f"{t}: {EXUDYN_TORSION}'s zone middle from the exact chain's, "
                                  "extrapolated to a zero step and massless crosses (relative)",
                                  abs(conv["extrapolated_shift"]), LIMIT))
    models_ = [common.model(n, case) for n in common.FAMILIES]
    res = CheckResult(
        name="driveline-zones", case=case.name, models=list(common.FAMILIES),
        metrics={"modes": rows}, tolerance=f"{EDGE:g} relative in each edge, "
        f"{100 * WIDTH[EXUDYN_TORSION]:g} % (multibody) or {100 * WIDTH[TORSION]:g} % (linear) in width",
        verdicts=verdicts,
        machines={"torsion": machine(*models_, note=f"{common.SEGMENTS} element a shaft in "
                                     "every family")},
        details={"gamma": common.operating_gamma(case), "segments": common.SEGMENTS,
                 "convergence": conv},
        summary="; ".join(
            f"mode {row['mode']} zone (nu/nu_n - 1, ppm): " + ", ".join(
                f"{n} {1e6 * (e[0] / row['nu_n'] - 1):+.1f}..{1e6 * (e[1] / row['nu_n'] - 1):+.1f}"
                for n, e in row["edges"].items() if e[0] is not None) for row in rows)
        + ("" if not conv["found"] else
           f"; the multibody zone's shift {1e6 * conv['shift'][0]:+.1f} ppm, of which the step "
           f"{1e6 * 4 * conv['step_part_at_fine']:+.1f} and the crosses' inertia "
           f"{1e6 * conv['inertia_part']:+.1f}: {1e6 * conv['extrapolated_shift']:+.2f} ppm "
           "extrapolated"))
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(rows), figsize=(4.2 * len(rows) + 1.5, 3.4),
                             constrained_layout=True, squeeze=False)
    for ax, row in zip(axes[0], rows):
        for k, (n, e) in enumerate(row["edges"].items()):
            if e[0] is None:
                continue
            lo, hi = (1e6 * (v / row["nu_n"] - 1.0) for v in e)
            ax.plot([lo, hi], [k, k], "-", color=f"C{k}", lw=6, solid_capstyle="butt", label=n)
        ax.set_yticks(range(len(row["edges"])), list(row["edges"]), fontsize=7)
        ax.set_ylim(-0.8, len(row["edges"]) - 0.2)
        ax.set_xlabel("nu / nu_n - 1 (ppm)")
        ax.set_title(f"mode {row['mode']}: {case.rpm(row['nu_n']):.0f} rpm"
                     + ("" if row["placed_by_linear"] else " (linear: not placed)"), fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{case.name}: principal torsional zones at {case.load.torque:g} N m", fontsize=9)
    finish(axes[0][-1], res, out, "driveline-zones")
    return res
