"""Check 7: flutter of the undamped shaft and the damped corners of the practical box."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import paper, points
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.checks.common import (
    BEAM_ELEMENTS,
    BEAM_FLOQUET_MODES,
    FLEXIBLE_TOL,
    PERTURBATION,
    failure_of,
    flexible_pair_verdicts,
    growth_of,
    growth_run,
    pair_figure,
)
from comparisons.figures import mark, verdict_panel
from comparisons.growth import measured_growth
from comparisons.machines import AXIS_EQUIVALENT, AXIS_NOTE, about_the_axis, machine
from comparisons.points import straight
from comparisons.runs import Failed, Run, simulate_all
from comparisons.tolerances import tolerance
from multibody import floquet as mb_floquet
from multibody import make_model as make_multibody
from multibody.simulate import default_settings
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.flutter import growth_margin
from reduced_models.stability import floquet
from ujoint.cases import LOAD_TANGENT_SHARE, Case
from ujoint.errors import UjointError
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID, FE, FLEXIBLE
from ujoint.plotting import save

# ---- 7. flutter ------------------------------------------------------------------------------
UNDAMPED_TOL = tolerance("flutter", "undamped growth against Floquet")
CORNER_TOL = tolerance("flutter", "corner growth against Floquet")
CORNER_FLOOR = tolerance("flutter", "corner growth floor")
FIT_TOL = tolerance("flutter", "corner fit against the model's own multipliers")


def corners(case: Case):
    """The practical box's corners, the low-speed side at 0.2 nu_n1 (the reference model's)."""
    nu1 = points.rest_frequencies(case)[0]
    return [(0.2 * nu1, 0.0), (0.2 * nu1, case.gamma_max), (case.nu_max, 0.0),
            (case.nu_max, case.gamma_max)]


@check("flutter")
def flutter(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """With C = 0 (straight joint) and a follower or axial load the rigid system flutters at
    every point; exudyn-rigid must grow at the Floquet rate at a sample point (nu = 3 nu_n1,
    Gamma = 0.5 gamma_max), tolerance 5 % (the rate is ~1e-4 per revolution, so 1024 steps
    per revolution keep the integrator's damping below 1 % of it). A semitangential load has
    no circulatory term: the undamped system is conservative, and exudyn-rigid's growth there
    must stay below 1e-4 per revolution in magnitude. With the case's damping, at the four
    corners of the practical box (the low-speed side taken at nu = 0.2 nu_n1) exudyn-rigid's
    own multipliers (perturbed runs of one period) against the Floquet engine's, by
    magnitude: tolerance 5 % of the rate or 1e-3 per revolution, whichever is larger. With
    ``--thorough``, a time-response fit at each corner is set beside as a second measurement: where it
    disagrees with the model's own multipliers by more than 5 %, that is the fit failing as a
    measurement (a fast decay outruns its window), reported as such, never as the model's
    value. Where the rigid model does not describe the shaft, the flexible shafts at the
    sample point and the corners instead (:func:`_flexible_flutter`)."""
    if not points.rigid_valid(case):
        return _flexible_flutter(case, out, quick)
    sc = straight(case)
    und = sc.replace(cx=0.0, cy=0.0)
    nu1 = points.rest_frequencies(case)[0]
    nu_s, g_s = 3.0 * nu1, 0.5 * case.gamma_max
    ref = float(floquet(RigidLinear(und), nu_s, g_s).growth_per_revolution()[0])
    m0 = make_multibody(EXUDYN_RIGID, about_the_axis(und))
    box = corners(case)
    m = make_multibody(EXUDYN_RIGID, about_the_axis(sc))
    floquet_corners = [float(floquet(RigidLinear(sc), nu, gam).growth_per_revolution()[0])
                       for nu, gam in box]
    done = simulate_all(
        [Run(m0, nu_s, g_s, 200, (PERTURBATION, PERTURBATION),
             default_settings(m0, steps_per_rev=1024), allow_failure=True)]
        + [growth_run(m, nu, gam, *_corner_run(fq))  # the corners' second opinion
           for (nu, gam), fq in zip(box, floquet_corners) if thorough],
        label=f"flutter {case.name}")
    try:
        own = mb_floquet.period_maps(m, box)
        own_failure = None
    except UjointError as exc:
        own, own_failure = [None] * len(box), f"{EXUDYN_RIGID} Floquet failed: {exc}"
    r0 = done[0]
    meas = None if isinstance(r0, Failed) else measured_growth(r0).growth_per_revolution
    what = f"undamped growth, nu = {nu_s:.4g}, Gamma = {g_s:.3g}: exudyn-rigid"
    if LOAD_TANGENT_SHARE[case.load] == 0.5:  # conservative: no flutter to measure
        verdicts = [V.at_most(what + " (magnitude; conservative load)",
                              None if meas is None else abs(meas), CONSERVATIVE_GROWTH,
                              unit="/rev", failure=failure_of(r0))]
    else:
        verdicts = [V.rel(what, meas, ref, UNDAMPED_TOL, "Floquet rigid", unit="/rev",
                          failure=failure_of(r0))]
    rows, fits = [], []
    fitted = done[1:] if thorough else [None] * len(box)
    for (nu, gam), res, fq, mp in zip(box, fitted, floquet_corners, own):
        where = f"corner nu = {nu:.4g}, Gamma = {gam:.3g}"
        value = None if mp is None else float(np.max(mp.growth_per_revolution))
        verdicts.append(V.absolute(f"{where}: exudyn-rigid (its multipliers)", value, fq,
                                   max(CORNER_TOL * abs(fq), CORNER_FLOOR), "Floquet rigid",
                                   unit="/rev", failure=own_failure))
        r, gm = (None, None) if res is None else growth_of(res, start_rev=CORNER_START_REV)
        fit = gm.growth_per_revolution if r is not None else None
        fit_v = None
        if value is not None and res is not None:
            fit_v = V.absolute(f"{where}: exudyn-rigid time-response fit against its own "
                               "multipliers (a measurement)", fit, value,
                               max(FIT_TOL * abs(value), CORNER_FLOOR), "its multipliers",
                               unit="/rev", beside=True, failure=failure_of(res))
            fits.append(fit_v)
        rows.append({"nu": nu, "gamma": gam, "floquet": fq, EXUDYN_RIGID: value,
                     "time-response fit": fit,
                     "fit status": None if fit_v is None else (
                         "agrees with the multipliers" if fit_v.passed else
                         "measurement failure of the fit (not the model's value)"),
                     **({"note": gm.note} if r is None and gm is not None else {})})
    verdicts += fits
    unstable = [r for r in rows if r["floquet"] > 0]
    if paper.machine(case):  # the paper's claim is about flutter (eqs 35-37), not zones
        margin = max(growth_margin(RigidLinear(sc), nu, gam) for nu, gam in box)
        verdicts.append(V.at_most("largest flutter margin (eqs 35-37) at the damped corners "
                                  "(paper: no flutter in the practical box)", margin, 0.0,
                                  counts=False))
    res = CheckResult(
        name="flutter", case=case.name, models=["floquet", EXUDYN_RIGID],
        machines={"undamped": machine(RigidLinear(und), m0, note=AXIS_NOTE,
                                      equivalent=AXIS_EQUIVALENT),
                  "damped corners": machine(RigidLinear(sc), m, note=AXIS_NOTE,
                                            equivalent=AXIS_EQUIVALENT)},
        metrics={"undamped growth": {"floquet": ref, EXUDYN_RIGID: meas}, "corners": rows},
        tolerance=f"{100 * UNDAMPED_TOL:g} % of the undamped rate; corners "
                  f"{100 * CORNER_TOL:g} % or {CORNER_FLOOR:g} per revolution", verdicts=verdicts,
        summary=(f"undamped growth {meas if meas is None else f'{meas:.3e}'} against {ref:.3e} "
                 "per revolution; corners (exudyn-rigid's multipliers) " + ", ".join(
                     f"({r['nu']:.3g}, {r['gamma']:g}): "
                     + (f"{r[EXUDYN_RIGID]:+.3g}" if r[EXUDYN_RIGID] is not None
                        else "failed") for r in rows)
                 + ("" if not unstable else "; unstable corners lie in parametric zones")
                 + "".join(f"; the fit at ({r['nu']:.3g}, {r['gamma']:g}) failed as a "
                           f"measurement ({r['time-response fit']:+.3g} against "
                           f"{r[EXUDYN_RIGID]:+.3g})" for r in rows
                           if r["fit status"] and r["fit status"].startswith("measurement")
                           and r["time-response fit"] is not None)))
    _sensitivity(case, res)
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [1, 3]})
    # the growth judged is ~1e-4 per revolution, beside a neutral mode that beats with it: no
    # trace shows it; the panel shows the measured rate against Floquet's with its tolerance
    verdict_panel(ax, verdicts[:1], "growth per revolution",
                  f"{case.name}: undamped, nu = {nu_s:.4g}, Gamma = {g_s:.3g}")
    ax.set_yscale("linear")
    lo, hi = sorted((0.0, 1.3 * max(abs(ref), abs(meas or 0.0))))
    ax.set_ylim(-0.3 * hi if ref >= 0 else -hi, hi if ref >= 0 else 0.3 * hi)
    ax.set_xticklabels([f"{EXUDYN_RIGID}, C = 0"], fontsize=8, rotation=0, ha="center")
    _verdict_corners(ax2, rows, verdicts[1:5])
    mark(ax, res.passed)
    fig.tight_layout()
    res.figure = f"flutter_{case.name}.png"
    save(ax, out / res.figure)
    return res


def _sensitivity(case, res):
    sens = material_damping_sensitivity(case)
    res.details["material_damping_sensitivity"] = sens
    res.summary += ("; the flexible shaft's flutter onset (reduced, N = "
                    f"{MATERIAL_DAMPING_TERMS}, the case's speeds, not a verdict) against "
                    "material damping: " + ", ".join(
                        f"{100 * z:g} %: " + ("none" if g is None else f"{g:.3g} (pair {p})")
                        for z, (g, p) in sens.items()))


def _flexible_flutter(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The flutter check on a shaft the rigid model does not describe: the flexible shafts
    (FE, exudyn-beam about the axis) against the flexible model pair by pair
    (:func:`comparisons.checks.common.flexible_pair_verdicts`), with the case's damping, at the
    sample point (nu = 3 nu_n1, Gamma = 0.5 gamma_max) and the four corners of the practical
    box (quick: the sample point and the high-speed corners)."""
    sc = straight(case)
    nu1 = points.rest_frequencies(case)[0]
    pts = {"sample point": (3.0 * nu1, 0.5 * case.gamma_max)}
    for nu, gam in corners(case):
        pts[f"corner nu = {nu:.4g}, Gamma = {gam:.3g}"] = (nu, gam)
    if quick:
        pts = {k: v for k, v in pts.items() if not k.startswith(f"corner nu = {0.2 * nu1:.4g}")}
    verdicts, metrics, machines = [], {}, {}
    by_gamma = {}
    for k, (nu, gam) in pts.items():
        by_gamma.setdefault(gam, {})[k] = nu
    for gam, group in by_gamma.items():
        v, mtr, mach = flexible_pair_verdicts(sc, group, gam, BEAM_ELEMENTS, BEAM_FLOQUET_MODES,
                                              f", Gamma = {gam:.3g}")
        verdicts += v
        metrics.update(mtr)
        machines = mach
    res = CheckResult(
        name="flutter", case=case.name, models=[FLEXIBLE, FE, EXUDYN_BEAM],
        metrics=metrics, tolerance=f"{100 * FLEXIBLE_TOL:g} % per pair (or the multipliers' "
        "error estimate)", verdicts=verdicts, machines=machines,
        details={"rigid model": points.rigid_reason(case)},
        summary=("the rigid model does not describe this shaft; the flexible shafts at the "
                 "sample point and the corners, pair by pair: "
                 + ("all agree" if all(v.passed for v in verdicts) else "disagreements: "
                    + "; ".join(v.metric for v in verdicts if not v.passed))))
    _sensitivity(case, res)
    res.figure = pair_figure(case, out, "flutter", verdicts, res.passed,
                             f"{FLEXIBLE} shafts at the sample point and the box's corners")
    return res


CORNER_START_REV = 1.0  # the fit of a corner run opens after one revolution
# per revolution: what a fit resolves of a neutral system
CONSERVATIVE_GROWTH = tolerance("flutter", "neutral growth (conservative load)")
MATERIAL_DAMPING_SENSITIVITY = (0.0, 0.001, 0.005)  # every report shows these
MATERIAL_DAMPING_TERMS = 6


def material_damping_sensitivity(case: Case) -> dict:
    """{zeta_m: (lowest flutter Gamma of the flexible model over the case's speeds below its
    first bending critical speed, the pair that sets it)} for the material damping ratios
    :data:`MATERIAL_DAMPING_SENSITIVITY` (the case's idealization otherwise): how much the
    flutter of the bending pairs hangs on a number that cases seldom state."""
    from reduced_models.flutter import flutter_speeds, pair_flutter_boundary

    nus = flutter_speeds(case, 8)
    out = {}
    for z in MATERIAL_DAMPING_SENSITIVITY:
        m = FlexibleLinear(case.with_idealization(material_damping_ratio=z),
                           MATERIAL_DAMPING_TERMS)
        r = pair_flutter_boundary(m, nus, gamma_max=1.0)
        sub = nus < r.pair_nu_n[1, 0] if len(r.pair_nu_n) > 1 else np.ones(len(nus), bool)
        t = np.min(r.gamma_f[sub], axis=0)
        p = int(np.argmin(t))
        out[z] = (float(t[p]) if np.isfinite(t[p]) else None, p)
    return out


def _corner_run(rate: float):
    """(revolutions, start amplitude) of a corner run: long enough to show its sign, short
    and small enough not to outgrow the sanity bound. Where Floquet says it decays: 60
    revolutions from 1e-5 rad. Where it grows: 8 e-folds, at least the 6 revolutions the
    fit needs (10 periods after the first revolution, 7), at most 60; a growth too fast for
    that (a light shaft's low-speed corner: 2.3 per revolution) starts smaller, so that it
    ends near 1e-5 e^8 = 3e-2 rad (floor 1e-8 rad, where Newton's tolerance is still 1 %
    of the forces)."""
    if not rate > 0:
        return 60, PERTURBATION
    revs = int(np.clip(8.0 / rate, 7, 60))
    return revs, max(1e-8, PERTURBATION * math.exp(-max(0.0, rate * revs - 8.0)))


def _verdict_corners(ax, rows, verdicts):
    """The corners: each counted verdict (Floquet with its tolerance bar, exudyn-rigid's own
    multipliers as the marker) and the time-response fit beside it (x: a measurement)."""
    verdict_panel(ax, verdicts, "growth per revolution", "damped corners of the practical box")
    fits = [r["time-response fit"] for r in rows]
    if any(f is not None for f in fits):  # --thorough
        ax.plot(np.arange(len(rows)) + 0.3, [np.nan if f is None else f for f in fits], "x",
                color="0.4", ms=6, label="time-response fit (a measurement, beside)")
    ax.set_xticklabels([f"nu {r['nu']:.3g}\nGamma {r['gamma']:.2g}" for r in rows], fontsize=7,
                       rotation=0, ha="center")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
