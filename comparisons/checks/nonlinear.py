"""Check 5: a parametric resonance bounded by the non-linearity."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import paper, points
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.checks.common import BOUNDED, BOUNDED_DEG, failure_of
from comparisons.figures import finish
from comparisons.growth import envelope
from comparisons.machines import machine, reduced_nonlinear
from comparisons.points import NotApplicable, straight
from comparisons.runs import Failed, Run, simulate_all
from multibody import make_model as make_multibody
from reduced_models import RigidLinear
from reduced_models.stability import floquet
from ujoint.cases import Case
from ujoint.models import EXUDYN_RIGID, RIGID_LINEAR
from ujoint.plotting import _axes


def _nonlinear_applies(case):
    points.require_rigid(case, "the bounded response is compared between the rigid models "
                         "(no reduced flexible model has the bearing's non-linearity)")
    points.nonlinear_point(case)


@check("nonlinear", applies=_nonlinear_applies)
def nonlinear(case: Case, out: Path, quick: bool) -> CheckResult:
    """A parametric resonance limited by the bearing's non-linearity: straight joint, 1 deg
    start, the case's bearing and load laws in every model, in the principal nu1 zone at a
    quarter of the growth torque (the paper's laboratory: Fig 15's point, Gamma = 0.0002,
    nu = 0.067). Reduced linear: unbounded (its per-revolution peak grows by a factor at
    least 100 from its smallest to its last); the reduced non-linear model (eqs 19-20 under
    the paper's law, the exact Hooke joint under any other) and exudyn-rigid: bounded (below
    80 deg), peak |gamma| within a tolerance of 10 % of each other. The paper's Fig 15
    (about 43 deg) is set beside for its laboratory (not counted)."""
    sc = straight(case)
    nu, g = points.nonlinear_point(case)
    rate = float(floquet(RigidLinear(sc), nu, g).growth_per_revolution()[0])
    if rate <= 0:
        raise NotApplicable(f"the rigid model is stable at nu = {nu:.5g}, Gamma = {g:.3g}: no "
                            "parametric resonance to limit")
    # long enough for the unstable mode to outgrow the decay of the rest of the 1 deg start
    # by 1e3 (ln 1e3 = 6.9 e-folds, 30 % margin); Fig 15's 150 revolutions for the paper's
    lin_revs = 150 if paper.machine(case) == "laboratory" else int(np.clip(9.0 / rate, 150, 3000))
    revs = 300 if quick else 600
    if paper.machine(case) != "laboratory":  # saturation takes a few e-folds of the growth
        revs = int(np.clip(15.0 / rate, revs, 1200))
    one = math.radians(1.0)
    lin_m, nl_m = RigidLinear(sc), reduced_nonlinear(sc)
    mb_m = make_multibody(EXUDYN_RIGID, sc, ramp_revolutions=0.0)
    lin, nl, mb = simulate_all([
        Run(lin_m, nu, g, lin_revs, (one, one)),
        Run(nl_m, nu, g, revs, (one, one)),
        Run(mb_m, nu, g, revs, (one, one), allow_failure=True,
            max_deflection=BOUNDED * case.length)],
        label=f"nonlinear {case.name}")
    ref_name = nl_m.name
    peaks = {ref_name: math.degrees(nl.peak("gamma")),
             EXUDYN_RIGID: None if isinstance(mb, Failed) else math.degrees(mb.peak("gamma"))}
    # unbounded: the final per-revolution peak over the smallest one (the start's stable
    # part decays first, so the peak over the start's 1 deg would understate it)
    _, env_lin = envelope(lin, ("gamma",))
    growth_lin = float(env_lin[-1] / env_lin.min())
    verdicts = [V.rel("peak |gamma|: exudyn-rigid", peaks[EXUDYN_RIGID], peaks[ref_name],
                      0.10, ref_name, unit="deg", failure=failure_of(mb)),
                V.at_least(f"{RIGID_LINEAR} growth factor over {lin_revs} rev", growth_lin, 100.0),
                *[V.at_most(f"peak |gamma|: {k} (bounded)", v, BOUNDED_DEG, unit="deg",
                            failure=failure_of(mb) if k == EXUDYN_RIGID else None)
                  for k, v in peaks.items()]]
    if paper.machine(case) == "laboratory":
        verdicts += [V.rel(f"peak |gamma|: {k}", v, paper.FIG15["amplitude_deg"], 0.10,
                           "the paper's Fig 15", unit="deg", counts=False,
                           failure=failure_of(mb) if k == EXUDYN_RIGID else None)
                     for k, v in peaks.items()]
    res = CheckResult(
        name="nonlinear", case=case.name, models=[RIGID_LINEAR, ref_name, EXUDYN_RIGID],
        machines={"all": machine(lin_m, nl_m, mb_m)},
        metrics={f"{RIGID_LINEAR} growth factor ({lin_revs} rev)": growth_lin,
                 **{f"{k} peak gamma deg": v for k, v in peaks.items()}},
        tolerance="10 % between the non-linear models", verdicts=verdicts,
        details={"nu": nu, "gamma": g, "revolutions": revs, "floquet_rate_per_rev": rate},
        summary=(f"nu = {nu:.5g}, Gamma = {g:.3g}: linear x{growth_lin:.3g} in {lin_revs} "
                 "revolutions; non-linear peaks " + ", ".join(
                     f"{k} {v:.2f} deg" if v is not None else f"{k} failed"
                     for k, v in peaks.items())
                 + (" (paper 43)" if paper.machine(case) == "laboratory" else "")))
    ax = _axes(None)
    for r, style, tag in ((nl, "C0-", "reduced non-linear"), (mb, "C1--", EXUDYN_RIGID)):
        if isinstance(r, Failed):
            continue
        rev, env = envelope(r, ("gamma",))
        ax.plot(rev, np.degrees(env), style, lw=1.4, label=f"{tag}: peak |gamma| per revolution")
    p0 = peaks[ref_name]
    ax.axhspan(0.9 * p0, 1.1 * p0, color="C0", alpha=0.12,
               label=f"tolerance: +-10 % of the {ref_name} peak")
    if paper.machine(case) == "laboratory":
        ax.axhline(paper.FIG15["amplitude_deg"], color="0.4", ls=":", lw=1,
                   label="the paper's Fig 15 (not counted)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("|gamma| (deg)")
    ax.set_title(f"{case.name}: bounded parametric resonance, nu = {nu:.4g}, Gamma = {g:.3g}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    finish(ax, res, out, "nonlinear")
    return res
