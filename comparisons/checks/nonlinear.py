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
from comparisons.tolerances import tolerance
from multibody import make_model as make_multibody
from multibody.simulate import default_settings
from reduced_models import RigidLinear
from reduced_models.stability import floquet
from ujoint import models, sweep
from ujoint.cases import Case
from ujoint.errors import SolverError
from ujoint.models import EXUDYN_RIGID, RIGID_LINEAR
from ujoint.plotting import _axes

ATTRACTOR_TOL = tolerance("nonlinear", "attractor amplitude between the non-linear models")
PEAK_TOL = tolerance("nonlinear", "peak between the non-linear models")
LINEAR_GROWTH = tolerance("nonlinear", "linear growth factor")


def _attractor(model, nu, g, response):
    """What ``response`` settles to (the model's registry row's ``attractor`` analysis); a
    solver failure is reported as the model's failure."""
    try:
        return models.spec_of(model).analysis("attractor")(model, nu, g, response)
    except SolverError as exc:
        return Failed(f"{model.name}: no attractor found ({exc})")


def _attractor_chunk(items):
    """Sweep chunk: the attractor of each (model, nu, Gamma, response)."""
    return [_attractor(*item) for item in items]


def _nonlinear_applies(case):
    points.require_rigid(case, "the bounded response is compared between the rigid models "
                         "(no reduced flexible model has the bearing's non-linearity)")
    points.nonlinear_point(case)


@check("nonlinear", applies=_nonlinear_applies)
def nonlinear(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """A parametric resonance limited by the bearing's non-linearity: straight joint, 1 deg
    start, the case's bearing and load laws in every model, in the principal nu1 zone at a
    quarter of the growth torque (the paper's laboratory: Fig 15's point, Gamma = 0.0002,
    nu = 0.067). Reduced linear: unbounded (its per-revolution peak grows by a factor at
    least 100 from its smallest to its last). The reduced non-linear model (eqs 19-20 under
    the paper's law, the exact Hooke joint under any other) and exudyn-rigid: bounded (below
    80 deg), and what each settles to is found as an attractor (:mod:`ujoint.steady`): from
    its time response's last 40 periods, the stable periodic orbit of 1, 2 or 4 periods the
    response approaches, by shooting (the runs: 10 e-folds of the rigid model's growth, at
    least 150 revolutions, exudyn-rigid's at half its default steps, since the run only
    finds the basin; with ``--thorough`` 20 e-folds at the default steps). Verdicts: both attractors periodic, of the same
    period, stable; their peak |gamma| within 10 % of each other. The time responses' own
    peaks (which include the transient's overshoot) and the paper's Fig 15 (about 43 deg)
    are set beside, not counted."""
    sc = straight(case)
    nu, g = points.nonlinear_point(case)
    rate = float(floquet(RigidLinear(sc), nu, g).growth_per_revolution()[0])
    if rate <= 0:
        raise NotApplicable(f"the rigid model is stable at nu = {nu:.5g}, Gamma = {g:.3g}: no "
                            "parametric resonance to limit")
    # long enough for the unstable mode to outgrow the decay of the rest of the 1 deg start
    # by 1e3 (ln 1e3 = 6.9 e-folds, 30 % margin); Fig 15's 150 revolutions for the paper's
    lin_revs = 150 if paper.machine(case) == "laboratory" else int(np.clip(9.0 / rate, 150, 3000))
    # the attractor search needs the response in its basin, not settled on it: saturation
    # takes about 5 e-folds of the linear growth (Fig 15's first peak, at 90 revolutions),
    # and twice that leaves a spiral that shooting closes (--thorough: twice as long again)
    revs = int(np.clip((20.0 if thorough else 10.0) / rate, 150, 2400 if thorough else 1200))
    one = math.radians(1.0)
    lin_m, nl_m = RigidLinear(sc), reduced_nonlinear(sc)
    mb_m = make_multibody(EXUDYN_RIGID, sc, ramp_revolutions=0.0)
    # the multibody run finds the basin and the bound; the attractor is then shot for with
    # the period map's own steps, so the run may take half the default's (--thorough: the
    # default, for the time-response peak set beside)
    st = default_settings(mb_m, nu)
    if not thorough:
        st = st.halved(at_least=256)
    lin, nl, mb = simulate_all([
        Run(lin_m, nu, g, lin_revs, (one, one)),
        Run(nl_m, nu, g, revs, (one, one)),
        Run(mb_m, nu, g, revs, (one, one), st, allow_failure=True,
            max_deflection=BOUNDED * case.length)],
        label=f"nonlinear {case.name}")
    ref_name = nl_m.name
    peaks = {ref_name: math.degrees(nl.peak("gamma")),
             EXUDYN_RIGID: None if isinstance(mb, Failed) else math.degrees(mb.peak("gamma"))}
    # the two searches side by side (each shoots serially inside its worker)
    jobs = {ref_name: (nl_m, nu, g, nl)}
    if not isinstance(mb, Failed):
        jobs[EXUDYN_RIGID] = (mb_m, nu, g, mb)
    found = dict(zip(jobs, sweep.map(_attractor_chunk, list(jobs.values()),
                                     label=f"attractors {case.name}")))
    attractors = {ref_name: found[ref_name], EXUDYN_RIGID: found.get(EXUDYN_RIGID, mb)}
    amp = {k: (None if isinstance(a, Failed) or a.kind != "periodic"
               else math.degrees(a.amplitudes["gamma"])) for k, a in attractors.items()}
    why = {k: (a.message if isinstance(a, Failed) else None if a.kind == "periodic" else
               f"no stable periodic orbit of at most 4 periods near the response (spread "
               f"{a.section_spread:.3g} deg): not periodic") for k, a in attractors.items()}
    # unbounded: the final per-revolution peak over the smallest one (the start's stable
    # part decays first, so the peak over the start's 1 deg would understate it)
    _, env_lin = envelope(lin, ("gamma",))
    growth_lin = float(env_lin[-1] / env_lin.min())
    a_ref, a_mb = attractors[ref_name], attractors[EXUDYN_RIGID]
    fail_pair = why[EXUDYN_RIGID] or why[ref_name]
    verdicts = [
        V.rel("attractor peak |gamma|: exudyn-rigid", amp[EXUDYN_RIGID], amp[ref_name],
              ATTRACTOR_TOL, ref_name, unit="deg", failure=fail_pair),
        V.absolute("attractor period (periods of pi / Omega): exudyn-rigid",
                   None if fail_pair else a_mb.periods, None if why[ref_name] else a_ref.periods,
                   0, ref_name, failure=fail_pair),
        *[V.at_most(f"attractor spectral radius: {k}",
                    None if why[k] else float(np.max(np.abs(a.multipliers))), 1.0,
                    failure=why[k]) for k, a in attractors.items()],
        V.at_least(f"{RIGID_LINEAR} growth factor over {lin_revs} rev", growth_lin, LINEAR_GROWTH),
        *[V.at_most(f"peak |gamma|: {k} (bounded)", v, BOUNDED_DEG, unit="deg",
                    failure=failure_of(mb) if k == EXUDYN_RIGID else None)
          for k, v in peaks.items()],
        V.rel("time-response peak |gamma| (beside): exudyn-rigid", peaks[EXUDYN_RIGID],
              peaks[ref_name], PEAK_TOL, ref_name, unit="deg", beside=True, failure=failure_of(mb))]
    if paper.machine(case) == "laboratory":
        verdicts += [V.rel(f"attractor peak |gamma| against Fig 15: {k}", v,
                           paper.FIG15["amplitude_deg"], 0.10,
                           "the paper's Fig 15", unit="deg", counts=False, failure=why[k])
                     for k, v in amp.items()]
    res = CheckResult(
        name="nonlinear", case=case.name, models=[RIGID_LINEAR, ref_name, EXUDYN_RIGID],
        machines={"all": machine(lin_m, nl_m, mb_m)},
        metrics={f"{RIGID_LINEAR} growth factor ({lin_revs} rev)": growth_lin,
                 **{f"{k} attractor peak gamma deg": v for k, v in amp.items()},
                 **{f"{k} time-response peak gamma deg": v for k, v in peaks.items()}},
        tolerance="10 % between the non-linear models' attractors", verdicts=verdicts,
        details={"nu": nu, "gamma": g, "revolutions": revs, "floquet_rate_per_rev": rate,
                 "attractors": {k: (a.message if isinstance(a, Failed) else a.to_dict())
                                for k, a in attractors.items()}},
        summary=(f"nu = {nu:.5g}, Gamma = {g:.3g}: linear x{growth_lin:.3g} in {lin_revs} "
                 "revolutions; attractors " + ", ".join(
                     f"{k} period-{attractors[k].periods} orbit, {v:.2f} deg" if v is not None
                     else f"{k}: {why[k]}" for k, v in amp.items())
                 + "; time-response peaks " + ", ".join(
                     f"{k} {v:.2f} deg" if v is not None else f"{k} failed"
                     for k, v in peaks.items())
                 + (" (paper 43)" if paper.machine(case) == "laboratory" else "")))
    ax = _axes(None)
    # at half its steps the multibody run's transient drifts ahead (by 15 revolutions at the
    # first peak on examples/my_driveline.toml); its attractor, shot at the map's steps, does not
    mb_tag = EXUDYN_RIGID + ("" if thorough else " (half its steps: it finds the basin)")
    for r, style, tag in ((nl, "C0-", ref_name), (mb, "C1--", mb_tag)):
        if isinstance(r, Failed):
            continue
        rev, env = envelope(r, ("gamma",))
        ax.plot(rev, np.degrees(env), style, lw=1.4, label=f"{tag}: peak |gamma| per revolution")
    for j, (k, v) in enumerate(amp.items()):
        if v is not None:
            ax.axhline(v, color=f"C{j}", lw=1.0, ls="-." if j else "-",
                       label=f"{k}: attractor, period-{attractors[k].periods} orbit, {v:.2f} deg")
    p0 = amp[ref_name]
    if p0 is not None:
        ax.axhspan(0.9 * p0, 1.1 * p0, color="C0", alpha=0.12,
                   label=f"tolerance: +-10 % of the {ref_name} attractor")
    if paper.machine(case) == "laboratory":
        ax.axhline(paper.FIG15["amplitude_deg"], color="0.4", ls=":", lw=1,
                   label="the paper's Fig 15 (not counted)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("|gamma| (deg)")
    ax.set_title(f"{case.name}: bounded parametric resonance, nu = {nu:.4g}, Gamma = {g:.3g}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    finish(ax, res, out, "nonlinear")
    return res
