"""Check 6: forced resonance at nu_n / 2 (section 8)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import paper, points
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.checks.common import BOUNDED, COMPARED_BEAM_THEORY
from comparisons.figures import colour, finish
from comparisons.machines import AXIS_NOTE, about_the_axis, beam_machine, machine, reduced_nonlinear
from comparisons.runs import Failed, Run, simulate_all
from comparisons.tolerances import tolerance
from multibody import make_model as make_multibody
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.steady import steady_state
from ujoint import models as models_
from ujoint import sweep
from ujoint.cases import Case
from ujoint.errors import InputError, SolverError
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID, FE, FLEXIBLE, RIGID_LINEAR
from ujoint.plotting import _axes


# ---- 6. forced resonance at nu_n / 2 ---------------------------------------------------------
def _peak_location(nus, amps):
    """Parabola through the largest sample and its neighbours; None when the largest
    sample is at an end of the grid (the peak is not bracketed: no location to compare)."""
    i = int(np.argmax(amps))
    if 0 < i < len(nus) - 1:
        c = np.polyfit(nus[i - 1:i + 2], amps[i - 1:i + 2], 2)
        if c[0] < 0:
            return float(-c[1] / (2 * c[0]))
    return None


def _peak_verdict(metric, peaks, model, reference, reference_name=None):
    """Relative 1 % verdict of one model's peak location against another's; a peak that
    the grid does not bracket is a failure that says so."""
    why = [f"{k}'s peak is at the edge of the grid (not bracketed)" for k in (model, reference)
           if peaks[k] is None]
    return V.rel(metric, peaks[model], peaks[reference], tolerance("forced", "peak location"),
                 reference_name or reference,
                 failure="; ".join(why) or None)


def _curves(models, grid, g, revs, name="U@1", label="resonance"):
    """Largest ``name`` (mm) over ``revs`` revolutions from rest at every speed of ``grid``,
    for every model; and the peak location of each curve. A multibody run may swing the
    bearing end up to 80 deg (the bound of the non-linear check) before it counts as
    failed; a failed run leaves its curve without a peak (the verdict says so)."""
    keys = list(models)
    runs = [Run(models[k], nu, g, revs, allow_failure=True,
                max_deflection=BOUNDED * models[k].case.length) for k in keys for nu in grid]
    done = iter(simulate_all(runs, label=label))
    curves = {}
    for k in keys:
        res = [next(done) for _ in grid]
        curves[k] = [math.nan if isinstance(r, Failed) else 1e3 * r.peak(name) for r in res]
    return curves, {k: (None if np.any(~np.isfinite(v)) else _peak_location(grid, np.array(v)))
                    for k, v in curves.items()}


def _nu(v):
    return "not bracketed" if v is None else f"{v:.5f}"


FORCED_ELEMENTS = 16  # the beam of the resonance curves: the bearing pair to 0.1 %
PEAK_TOL = tolerance("forced", "peak location")


def _flexible_forced(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Resonance curves on a shaft the rigid model does not describe: the flexible model (3
    terms, the reference), the FE shaft (converged modes) and exudyn-beam (16 elements,
    the flexible model's beam theory: Rayleigh; on the tube example Timoshenko's peaked
    1.24 % below the flexible model's bending resonance, Rayleigh's 0.75 %) at a
    1/1 deg joint (the linear regime), around the resonance 2 nu = nu_n2(nu) of the flexible
    model; the grid spans +-1.5 % or +-2.5 damping ratios of that mode, whichever is wider (a
    heavily damped bearing's peak lies up to 2 zeta^2 below the resonance and is broad).
    Verdict: each peak location against the flexible model's, tolerance 1 % in nu; and the
    steady-state branches of the flexible model and the FE shaft over the same speeds
    (exact affine period maps), FE against flexible by peak speed (0.1 %) and amplitude
    (2 %), both stable. Full suite: also the bending resonance near nu_n3 / 2 (flexible
    against the beam)."""
    from reduced_models.fe import FiniteElementShaft
    from reduced_models.frequencies import natural_frequencies

    g = points.response_gamma(case)
    revs = 60
    small = case.replace(alpha0=math.radians(1.0), delta0=math.radians(1.0))
    bc, note = beam_machine(small)
    flex = FlexibleLinear(bc, 3)
    centre = points.resonance_speed(flex, 1)
    zeta = float(natural_frequencies(flex, centre).damping_ratio[1])
    span = max(0.015, 2.5 * zeta)
    grid = centre * (1 + np.linspace(-span, span, 7 if quick else 9))
    models = {FLEXIBLE: flex, FE: FiniteElementShaft(bc),
              EXUDYN_BEAM: make_multibody(EXUDYN_BEAM, bc, elements=FORCED_ELEMENTS,
                                            beam_theory=COMPARED_BEAM_THEORY)}
    curves, peaks = _curves(models, grid, g, revs, label=f"resonance 1 deg {case.name}")
    verdicts = [_peak_verdict(f"peak nu, 1 deg joint: {k}", peaks, k, FLEXIBLE)
                for k in models if k != FLEXIBLE]
    # the steady-state curves of the reduced flexible shafts (exact affine period maps;
    # exudyn-beam's branch, 12 states and seconds per run, would take hours: its time
    # responses above stand for it)
    steady = _branches({("1 deg", FLEXIBLE): (bc, grid[0], grid[-1], {"terms": 3}, {}),
                        ("1 deg", FE): (bc, grid[0], grid[-1], {}, {})}, g,
                       f"resonance branches {case.name}")
    steady = {k: b for (_, k), b in steady.items()}
    verdicts += _regime_verdicts("1 deg joint, steady states", steady, FLEXIBLE, [FE])
    details = {"gamma": g, "grid_1deg": grid.tolist(), "curves_1deg_mm": curves,
               "peaks_1deg": peaks, "zeta_of_the_mode": zeta,
               "rigid model": points.rigid_reason(case),
               "steady_1deg": {k: (None if isinstance(b, Failed) else b.peak())
                               for k, b in steady.items()}}
    if not quick:
        grid3 = points.bending_grid(flex)
        bending = {k: models[k] for k in (FLEXIBLE, EXUDYN_BEAM)}
        c3, p3 = _curves(bending, grid3, g, revs, "U@0.5", label=f"resonance bending {case.name}")
        verdicts.append(_peak_verdict("peak nu, bending, 1 deg joint: exudyn-beam", p3,
                                      EXUDYN_BEAM, FLEXIBLE))
        details.update(grid_bending=grid3.tolist(), curves_bending_mm=c3, peaks_bending=p3)
    res = CheckResult(
        name="forced", case=case.name, models=list(models), metrics={"peak_nu_1deg": peaks},
        tolerance=f"{100 * PEAK_TOL:g} % in nu", verdicts=verdicts, details=details,
        machines={"1 deg joint": machine(*models.values(), note=note)},
        summary=("the rigid model does not describe this shaft; the flexible shafts' peaks at a "
                 "1 deg joint: " + ", ".join(f"{k} {_nu(v)}" for k, v in peaks.items())))
    ax = _axes(None, figsize=(7.5, 4.2))
    for j, (k, v) in enumerate(curves.items()):
        ax.plot(grid, v, "o-", ms=3, lw=1, color=f"C{j}", label=f"{k} (peak {_nu(peaks[k])})")
    if peaks[FLEXIBLE] is not None:
        ref = peaks[FLEXIBLE]
        ax.axvspan((1 - PEAK_TOL) * ref, (1 + PEAK_TOL) * ref, color="0.85", zorder=0,
                   label=f"tolerance: +-{100 * PEAK_TOL:g} % around the flexible model's peak")
    for v in verdicts:
        if "bending" not in v.metric and not v.model_failure:
            ax.axvline(v.value, color=colour(v.passed), lw=0.8, ls=":")
    ax.set_xlabel("speed ratio nu (dotted: the compared peaks, green pass, red fail)")
    ax.set_ylabel("largest bearing-end displacement, 60 rev (mm)")
    ax.set_title(f"{case.name}: forced resonance near nu_n2 / 2, 1 deg joint, Gamma = {g:.3g}",
                 fontsize=9)
    ax.legend(fontsize=6.5, loc="upper left")
    ax.grid(alpha=0.3)
    finish(ax, res, out, "forced")
    return res


def _forced_applies(case):
    points.forced_points(case)


# the linear regime: the joint angle at which the linear model's steady peak is this share
# of the shaft length (0.6 deg of tilt: the softening shifts the peak by 2.5e-5 there)
LINEAR_REGIME = 0.01
NONLINEAR_JOINT_DEG = 1.0  # the non-linear regime's joint (the response reaches ~13 deg)
# ... or less, where the linear model's peak at that joint would pass this share of the
# length: a lightly damped shaft's softened branch otherwise leaves the model's domain before
# it turns back (a drawn 0.3 m aluminium rod at zeta ~ 5e-4: 0.45 at 1 deg, both non-linear
# models' branches run out at 300 mm with no peak; at 0.54 deg both peak at 0.30 of the
# length, to 4e-5 in nu). The laboratory's is 0.22: its regime stays at 1 deg
NONLINEAR_REGIME = 0.25
SPAN_LINEAR = (-0.015, 0.015)  # of the resonance speed
SPAN_NONLINEAR = (-0.05, 0.015)  # the softened peak lies below it (1.4 % on the laboratory)
REPLAY_PERIODS = 4
# the branches' largest tangent turn per step (rad). Measured on the laboratory against 0.15:
# the linear regime's peak moves by 3e-7 of itself (34 points instead of 76), the non-linear
# regime's by 1.3e-5 in nu and 2e-4 in amplitude (55 points instead of 90), its folds (located
# by bisection either way) not at all; the tolerances are 1e-3 and 2e-2
STEP_ANGLE = 0.5
TOL_SPEED = tolerance("forced", "peak speed between branches")
TOL_AMPLITUDE = tolerance("forced", "peak amplitude between branches")
TOL_FOLD = tolerance("forced", "fold speed between the non-linear models")
TOL_REPLAY = tolerance("forced", "orbit replayed by a time response")


def _joint(case, deg):
    return case.replace(alpha0=math.radians(deg), delta0=math.radians(deg))


def regime_joints(case: Case, centre: float, g: float) -> tuple[float, float]:
    """The joint angles (deg, both planes) of the linear and the non-linear regime: where
    rigid-linear's steady peak at the resonance speed ``centre`` (Gamma = ``g``) is
    :data:`LINEAR_REGIME` and at most :data:`NONLINEAR_REGIME` of the length, the latter
    at most :data:`NONLINEAR_JOINT_DEG` or the case's joint. Both from the linear peak at
    that joint (the linear response is proportional to the joint angle to O(angle^2))."""
    deg_1 = min(NONLINEAR_JOINT_DEG, math.degrees(max(case.alpha0, case.delta0)))
    lin1 = RigidLinear(about_the_axis(_joint(case, deg_1)))
    a1 = steady_state(lin1, centre, g).amplitudes["displacement"]
    return (deg_1 * min(1.0, LINEAR_REGIME * case.length / a1),
            deg_1 * min(1.0, NONLINEAR_REGIME * case.length / a1))


def _branch_chunk(g, items):
    """Sweep chunk: the branch of each (model name, case, lo, hi, options, steps), through
    the model's registry row's ``continue`` analysis (``steps``: its step options); a branch
    that fails is reported as such."""
    out = []
    for name, case, lo, hi, options, steps in items:
        try:
            m = models_.make(name, case, **options)
            out.append(models_.spec_of(m).analysis("continue")(m, "nu", lo, hi, gamma=g, **steps))
        except (SolverError, InputError) as exc:
            out.append(Failed(f"{name}: the branch failed ({exc})"))
    return out


def _branches(jobs, g, label):
    """Every job's branch ``{(tag, name): (case, lo, hi, options, steps)}`` at Gamma = g, as one sweep
    (parallel and cached; the multibody branches, the longest, first)."""
    keys = sorted(jobs, key=lambda k: not models_.get(k[1]).multibody)
    res = sweep.map(_branch_chunk, [(k[1], *jobs[k]) for k in keys], common=(float(g),),
                    label=label)
    return dict(zip(keys, res))


def _stretches(b) -> int:
    """The number of unstable stretches along a branch."""
    s = ~np.asarray(b.stable)
    return int(np.sum(s[1:] & ~s[:-1]) + s[0]) if len(s) else 0


def _regime_verdicts(regime, branches, ref, others, folds=False, **kw):
    """Peak speed and amplitude of each of ``others`` against ``ref``'s branch; with
    ``folds`` also the folds and unstable stretches (``kw``: of every verdict)."""
    out = []
    rb = branches[ref]
    for k in others:
        b = branches[k]
        fail = b.message if isinstance(b, Failed) else (
            rb.message if isinstance(rb, Failed) else None)
        ok = fail is None
        pk = b.peak() if ok else None
        pr = rb.peak() if ok else None
        if ok and not (pk["interior"] and pr["interior"]):
            fail = "the peak is at an end of the branch (not bracketed)"
        out.append(V.rel(f"peak nu, {regime}: {k}", pk and pk["param"], pr and pr["param"],
                         TOL_SPEED, ref, failure=fail, **kw))
        out.append(V.rel(f"peak displacement, {regime}: {k}",
                         pk and 1e3 * pk["displacement"], pr and 1e3 * pr["displacement"],
                         TOL_AMPLITUDE, ref, unit="mm", failure=fail, **kw))
        if not folds:
            out.append(V.absolute(f"unstable stretches, {regime}: {k}",
                                  _stretches(b) if ok else None, 0, 0, "a stable linear branch",
                                  failure=fail))
            continue
        fk, fr = (b.folds(), rb.folds()) if ok else ([], [])
        out.append(V.absolute(f"folds, {regime}: {k}", len(fk) if ok else None, len(fr), 0, ref,
                              failure=fail))
        out.append(V.absolute(f"unstable stretches, {regime}: {k}",
                              _stretches(b) if ok else None, _stretches(rb) if ok else None, 0,
                              ref, failure=fail))
        for j, (a, r) in enumerate(zip(sorted(fk), sorted(fr))):
            out.append(V.rel(f"fold {j + 1} nu, {regime}: {k}", a, r, TOL_FOLD, ref))
    return out


def _replays(branches, models, g):
    """Each branch's peak orbit replayed by a time response over REPLAY_PERIODS periods
    (the model's registry row's ``replay``: the multibody models at half the map's steps,
    the reduced ones at their default tolerance), its last period's amplitude against the
    branch's: (verdicts, details)."""
    verdicts, details = [], {}
    for k, b in branches.items():
        if isinstance(b, Failed):
            continue
        i = int(np.argmax(b.amplitude["displacement"]))
        nu, x = float(b.values[i]), b.states[i]
        m = models[k]
        a = models_.spec_of(m).analysis("replay")(m, nu, g, x, periods=REPLAY_PERIODS)
        a, ref = a["displacement"], float(b.amplitude["displacement"][i])
        details[k] = {"nu": nu, "branch_mm": 1e3 * ref, "replayed_mm": 1e3 * a}
        verdicts.append(V.rel(f"orbit replayed, nu = {nu:.5f}: {k}", 1e3 * a, 1e3 * ref,
                              TOL_REPLAY, "its branch", unit="mm"))
    return verdicts, details


def _plot_regime(ax, branches, title):
    from ujoint.plotting import plot_branch

    for j, (k, b) in enumerate(branches.items()):
        if isinstance(b, Failed):
            continue
        pk = b.peak()
        plot_branch(b, ax=ax, color=f"C{j}", label=f"{k} (peak {pk['param']:.5f}, "
                    f"{1e3 * pk['displacement']:.4g} mm)")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=6, loc="upper left")


@check("forced", applies=_forced_applies, long=True)
def forced(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Section 8 as resonance curves of periodic steady states (:mod:`ujoint.steady`):
    branches continued in nu through the resonance 2 nu = nu_n2(nu) (at speed, so the
    gyroscopic shift is in) at the response torque (the paper's laboratory: Gamma =
    0.0002), of rigid-linear, the non-linear reduced model of the law and exudyn-rigid,
    all on the fixed-axes bearing law (exudyn-rigid's native spring-damper; equivalent in
    the linear regime, one declared machine in the non-linear one). Not applicable to a
    straight joint (nothing forces the shaft).

    * **Linear regime**: the joint angle at which the linear model's peak is
      :data:`LINEAR_REGIME` of the length. Each model's peak speed (0.1 %) and amplitude
      (2 %) against rigid-linear's; every branch stable throughout.
    * **Non-linear regime** (1 deg joint, or the case's if smaller, or less where the
      linear peak there would pass :data:`NONLINEAR_REGIME` of the length, so that the
      softened branch turns back inside the model's domain): the response reaches
      about 13 deg on the laboratory and softens, with two folds and an unstable stretch
      between them. exudyn-rigid against the reduced non-linear model: peak speed,
      amplitude, the number of folds and unstable stretches, each fold to 0.5 % in nu.
      rigid-linear set beside (not counted): its peak is where the softening is not.
    * **Time responses** as the cross-check: each branch's peak orbit replayed (the
      multibody model at half the map's steps) stays on it to 1 %.
    * ``--thorough`` (not quick): the bending resonance near nu_n3 / 2 from 60-revolution
      time responses of the flexible model and exudyn-beam (peak location 1 %). It stays a
      time-response measurement: on the laboratory the consistent flexible model is
      unstable there at the response torque (its second bending pair grows at 0.30 /s:
      torque flutter), so no stable steady state stands for it, and exudyn-beam's branch
      (12 states, seconds per run) would take hours.

    Where the rigid model does not describe the shaft (:mod:`reduced_models.validity`), the
    flexible shafts instead (:func:`_flexible_forced`)."""
    if not points.rigid_valid(case):
        return _flexible_forced(case, out, quick)
    g, nu_off, nu_c = points.forced_points(case)
    centre = points.resonance_speed(RigidLinear(case), 1)
    deg_lin, deg_nl = regime_joints(case, centre, g)
    regimes, jobs = {}, {}
    for tag, deg, span in (("linear", deg_lin, SPAN_LINEAR), ("non-linear", deg_nl, SPAN_NONLINEAR)):
        c = about_the_axis(_joint(case, deg))
        ms = {RIGID_LINEAR: RigidLinear(c), reduced_nonlinear(c).name: reduced_nonlinear(c),
              EXUDYN_RIGID: make_multibody(EXUDYN_RIGID, c)}
        lo, hi = centre * (1 + span[0]), centre * (1 + span[1])
        regimes[tag] = (deg, ms)
        jobs.update({(tag, k): (c, lo, hi, {}, {"max_angle": STEP_ANGLE}) for k in ms})
    done = _branches(jobs, g, f"resonance branches {case.name}")
    regimes = {tag: (deg, ms, {k: done[(tag, k)] for k in ms})
               for tag, (deg, ms) in regimes.items()}
    _, lin_models, lin_b = regimes["linear"]
    _, nl_models, nl_b = regimes["non-linear"]
    nl_ref = next(k for k in nl_models if k not in (RIGID_LINEAR, EXUDYN_RIGID))
    verdicts = _regime_verdicts(f"{deg_lin:.3g} deg joint (linear regime)", lin_b, RIGID_LINEAR,
                                [k for k in lin_b if k != RIGID_LINEAR])
    verdicts += _regime_verdicts(f"{deg_nl:.3g} deg joint (non-linear)", nl_b, nl_ref,
                                 [EXUDYN_RIGID], folds=True)
    # beside, not counted: the linear model has no softening
    verdicts += _regime_verdicts(f"{deg_nl:.3g} deg joint (non-linear, beside)", nl_b, nl_ref,
                                 [RIGID_LINEAR], beside=True)[:2]
    rv, replayed = _replays({k: nl_b[k] for k in (nl_ref, EXUDYN_RIGID)}, nl_models, g)
    verdicts += rv
    if paper.machine(case) == "laboratory" and not isinstance(lin_b[RIGID_LINEAR], Failed):
        pk = lin_b[RIGID_LINEAR].peak()["param"]
        verdicts.append(V.rel("peak nu, linear regime: rigid-linear", pk, nu_c, 0.01,
                              "the paper's candidate nu_n2/2", counts=False))

    def summary_of(bs):
        return {k: (None if isinstance(b, Failed) else
                    {**b.peak(), "folds": b.folds(), "points": int(len(b.values)),
                     "unstable_stretches": _stretches(b), "stop": b.stop})
                for k, b in bs.items()}

    details = {"gamma": g, "resonance_nu": centre, "joint_deg_linear": deg_lin,
               "joint_deg_nonlinear": deg_nl, "linear_regime": summary_of(lin_b),
               "nonlinear_regime": summary_of(nl_b), "replayed": replayed,
               "nu_candidate": nu_c}
    machines = {"linear regime": machine(*lin_models.values(), note=AXIS_NOTE),
                "non-linear regime": machine(*nl_models.values(), note=(
                    "the fixed-axes bearing law in every model (exudyn-rigid's native "
                    "spring-damper): one declared machine"))}
    bending = None
    if thorough and not quick:  # the beam's time responses: its steady states would take hours
        small = _joint(case, 1.0)
        bc, note = beam_machine(small)
        grid3 = points.bending_grid(FlexibleLinear(bc, 3))
        bmodels = {FLEXIBLE: FlexibleLinear(bc, 3),
                   EXUDYN_BEAM: make_multibody(EXUDYN_BEAM, bc, elements=FORCED_ELEMENTS,
                                               beam_theory=COMPARED_BEAM_THEORY)}
        c3, p3 = _curves(bmodels, grid3, g, 60, "U@0.5", label=f"resonance bending {case.name}")
        verdicts.append(_peak_verdict("peak nu, bending, 1 deg joint: exudyn-beam", p3,
                                      EXUDYN_BEAM, FLEXIBLE))
        details.update(grid_bending=grid3.tolist(), curves_bending_mm=c3, peaks_bending=p3)
        machines["bending, 1 deg joint"] = machine(*bmodels.values(), note=note)
        bending = (grid3, c3, p3)
    res = CheckResult(
        name="forced", case=case.name, models=list(nl_b),
        metrics={"peak_nu_linear_regime": {k: v and v["param"] for k, v in
                                            details["linear_regime"].items()},
                 "peak_nu_nonlinear_regime": {k: v and v["param"] for k, v in
                                               details["nonlinear_regime"].items()},
                 "folds_nonlinear_regime": {k: v and v["folds"] for k, v in
                                             details["nonlinear_regime"].items()}},
        tolerance=(f"peak {100 * TOL_SPEED:g} % in nu and {100 * TOL_AMPLITUDE:g} % in "
                   f"amplitude, folds {100 * TOL_FOLD:g} % in nu"),
        verdicts=verdicts, details=details, machines=machines,
        summary=("steady-state peaks, " + "; ".join(
            f"{tag} ({regimes[tag][0]:.3g} deg joint): " + ", ".join(
                f"{k} {v['param']:.5f} / {1e3 * v['displacement']:.4g} mm"
                + (f", folds {', '.join(f'{f:.5f}' for f in v['folds'])}" if v["folds"] else "")
                if v else f"{k} failed" for k, v in summary_of(regimes[tag][2]).items())
            for tag in regimes)))
    import matplotlib.pyplot as plt

    n = 3 if bending else 2
    fig, axes = plt.subplots(1, n, figsize=(5.0 * n, 4.2))
    _plot_regime(axes[0], lin_b, f"linear regime: {deg_lin:.3g} deg joint, Gamma = {g:.3g}")
    _plot_regime(axes[1], nl_b, f"non-linear regime: {deg_nl:.3g} deg joint (dashed: unstable; "
                 f"circles: folds)")
    if bending:
        grid3, c3, p3 = bending
        for j, (k, v) in enumerate(c3.items()):
            axes[2].plot(grid3, v, "o-", ms=3, lw=1, color=f"C{j + 3}",
                         label=f"{k} (peak {_nu(p3[k])})")
        axes[2].set_xlabel("speed ratio nu")
        axes[2].set_ylabel("largest mid-span displacement, 60 rev (mm)")
        axes[2].set_title("bending resonance near nu_n3 / 2: time responses", fontsize=8)
        axes[2].legend(fontsize=6)
        axes[2].grid(alpha=0.3)
    fig.suptitle(f"{case.name}: forced resonance near nu_n2 / 2 = {centre:.5f}, periodic "
                 "steady states", fontsize=9)
    fig.tight_layout()
    finish(axes[0], res, out, "forced")
    return res
