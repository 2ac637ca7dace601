"""Check 3b: the angled joint, each model about its own deflected steady motion."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from comparisons import points
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.checks.common import (
    BEAM_ELEMENTS,
    BEAM_FLOQUET_MODES,
    FLEXIBLE_TOL,
    flexible_pair_verdicts,
    mode_verdicts,
    pair_figure,
)
from comparisons.figures import mark
from comparisons.machines import machine
from comparisons.points import NotApplicable
from comparisons.tolerances import tolerance
from multibody import floquet as mb_floquet
from multibody import make_model as make_multibody
from reduced_models import RigidLinear, RigidNonlinear
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.multipliers import multipliers
from reduced_models.orbit import orbit_multipliers
from ujoint.cases import Case
from ujoint.errors import InputError, UjointError
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID, FE, FLEXIBLE, RIGID_EXACT, RIGID_NONLINEAR
from ujoint.plotting import save

# ---- 3b. the angled joint: each model about its own deflected steady motion ----------------
# per revolution, mode by mode: twice exudyn-rigid's step error at the sum zone (2e-4, also
# with a straight joint), a twentieth of the smallest difference between two load laws (1e-2)
ANGLED_TOLERANCE = tolerance("angled-joint", "mode by mode against rigid-exact")
MULTIBODY_LAWS = ("driving-torque", "nominal-power", "constant", "measured-power")
# Eqs 19-20 take the spin rate about the shaft axis as the undeflected joint's Omega p2
# (eq 6, in eqs 7-8); the exact joint has the deflected joint's. Their difference is that of
# the gyroscopic terms, proportional to the spin inertia eta: automotive zone I centre,
# Gamma = 2e-4, 12.7 deg orbit: 7.76e-4 /rev at the case's eta, 7.65e-5 at eta / 10,
# 7.6e-6 at eta / 100 (the growth itself moves by 6e-4 between eta and eta / 100). So eqs
# 19-20 are judged against rigid-exact with 1 % of the spin inertia (the rest of them: the
# exact joint moment, the bearing law, the orbit), and at the case's eta beside.
SPIN_INERTIA_FACTOR = 0.01
LIGHT = f"spin inertia x {SPIN_INERTIA_FACTOR:g}"  # the metrics and machine key of that run


def _angled_applies(case):
    if case.alpha0 == 0.0 and case.delta0 == 0.0:
        raise NotApplicable("the joint is straight: the steady motion is the axis, and the "
                            "growth check covers it")
    points.growth_points(case, points.growth_gamma(case))

@check("angled-joint", applies=_angled_applies)
def angled_joint(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """At the case's own joint angles the torque through the bent joint deflects the shaft,
    and its stability is that of the deflected steady motion, which each model finds for
    itself (shooting on its own period map): the exact Hooke joint (rigid-exact), eqs 19-20
    where the case's law is the paper's, and exudyn-rigid (its own multipliers, perturbed
    runs). Two comparisons, each of one machine:

    1. the case's idealization: every rigid model that implements it, mode by mode, at the
       centres of the open first-order zones (principal nu1, sum, principal nu2; quick: the
       principal nu1 zone) at the growth torque, against rigid-exact; eqs 19-20 with 1 % of
       the case's spin inertia, and at the case's beside (they take the spin of the
       undeflected joint, eq 6: an approximation whose part is proportional to eta and
       reaches 7.8e-4 per revolution on the automotive tube's 12.7 deg orbit);
    2. each load law the multibody model has (driving-torque, nominal-power, constant,
       measured-power), at the principal nu1 zone's centre: exudyn-rigid against rigid-exact
       under the same law and the case's bearing law.

    Tolerance 5e-4 per revolution, mode by mode: twice exudyn-rigid's step error in the sum
    zone, a twentieth of the smallest difference between two laws. Eq 21 is set beside (not
    counted): it is the
    linearization about the undeflected shaft to first order in the joint angles, and its
    distance from the exact model (3-14 % of the laboratory's zone I growth at 10/10 deg,
    depending on the law) is what the linear models leave out.

    Where the rigid model does not describe the shaft (:mod:`reduced_models.validity`), the
    flexible shafts at the case's joint instead (:func:`_flexible_angled`)."""
    if not points.rigid_valid(case):
        return _flexible_angled(case, out, quick)
    g = points.growth_gamma(case)
    every = points.growth_points(case, g)
    # the zone centres; where damping keeps every zone closed, the emanation points
    pts = {k: v for k, v in every.items() if not k.startswith("stable between")}
    if quick:
        pts = dict(list(pts.items())[:1])
    zone1_name, zone1 = next(iter(pts.items()))
    ref_model = RigidExactHooke(case)
    rigid = {EXUDYN_RIGID: make_multibody(EXUDYN_RIGID, case)}
    if case.load_law == "driving-torque" and case.load == "follower":
        rigid[RIGID_NONLINEAR] = RigidNonlinear(case)
    machines = {"the case's": machine(ref_model, *rigid.values())}
    if RIGID_NONLINEAR in rigid:
        light = case.replace(inertia_ratio_given=case.eta * SPIN_INERTIA_FACTOR)
        light_exact, light_nl = RigidExactHooke(light), RigidNonlinear(light)
        machines[LIGHT] = machine(
            light_exact, light_nl,
            note=f"the case with {100 * SPIN_INERTIA_FACTOR:g} % of its spin inertia: eqs "
                 "19-20 take the spin about the shaft axis as the undeflected joint's (eq 6), "
                 "an approximation whose part of the growth is proportional to eta")
    verdicts, metrics, not_run = [], {}, []
    exact = {nu: orbit_multipliers(ref_model, nu, g) for nu in pts.values()}
    laws = {}
    for law in MULTIBODY_LAWS:
        c = case.with_idealization(load_law=law)
        if law == case.load_law:
            continue
        try:
            em, rm = make_multibody(EXUDYN_RIGID, c), RigidExactHooke(c)
        except InputError as exc:  # a law one of them does not implement: not a comparison
            not_run.append((f"load law {law}", str(exc)))
            continue
        machines[f"load law {law}"] = machine(rm, em)
        laws[law] = (rm, em)
    # every multibody point of both comparisons in one parallel sweep
    try:
        found = mb_floquet.period_maps_of(
            [(rigid[EXUDYN_RIGID], nu, g) for nu in pts.values()]
            + [(em, zone1, g) for _, em in laws.values()], step_check=False)
        mb, law_mb = dict(zip(pts.values(), found)), dict(zip(laws, found[len(pts):]))
        mb_failure = law_failure = None
    except UjointError as exc:
        mb, law_mb = {}, {}
        mb_failure = law_failure = f"{EXUDYN_RIGID} Floquet failed: {exc}"
    for pname, nu in pts.items():
        ref = exact[nu]
        row = metrics.setdefault(pname, {"nu": nu, "gamma": g, "orbit_deg": ref.settings[
            "orbit_deg"], RIGID_EXACT: ref.growth_per_revolution[:2].tolist()})
        verdicts += mode_verdicts(f"{pname}, nu = {nu:.5g}", mb.get(nu), ref, ANGLED_TOLERANCE,
                                  EXUDYN_RIGID, RIGID_EXACT, mb_failure)
        row[EXUDYN_RIGID] = None if nu not in mb else mb[nu].growth_per_revolution[:2].tolist()
        if RIGID_NONLINEAR in rigid:
            nl = orbit_multipliers(rigid[RIGID_NONLINEAR], nu, g)
            row[RIGID_NONLINEAR] = nl.growth_per_revolution[:2].tolist()
            # beside: eqs 19-20 at the case's spin inertia (their spin approximation)
            verdicts += [dataclasses.replace(v, beside=True, metric=v.metric + " (beside: "
                                             "the spin of the undeflected joint)")
                         for v in mode_verdicts(f"{pname}, nu = {nu:.5g}", nl, ref,
                                                ANGLED_TOLERANCE,
                                                f"{RIGID_NONLINEAR} (eqs 19-20)", RIGID_EXACT)]
            nl_l = orbit_multipliers(light_nl, nu, g)
            ex_l = orbit_multipliers(light_exact, nu, g)
            verdicts += mode_verdicts(f"{pname}, nu = {nu:.5g}, {LIGHT}", nl_l, ex_l,
                                      ANGLED_TOLERANCE, f"{RIGID_NONLINEAR} (eqs 19-20)",
                                      RIGID_EXACT)
            row[LIGHT] = {
                RIGID_EXACT: ex_l.growth_per_revolution[:2].tolist(),
                RIGID_NONLINEAR: nl_l.growth_per_revolution[:2].tolist()}
        eq21 = multipliers(RigidLinear(case), nu, g)
        row["eq 21"] = eq21.growth_per_revolution[:2].tolist()
        verdicts.append(V.rel(f"{pname}: eq 21 (first order in the joint angles)",
                              float(np.max(eq21.growth_per_revolution)),
                              float(np.max(ref.growth_per_revolution)),
                              tolerance("angled-joint", "eq 21 beside rigid-exact (not counted)"),
                              RIGID_EXACT,
                              unit="/rev", beside=True))
    for law, (rm, em) in laws.items():
        ref = orbit_multipliers(rm, zone1, g)
        meas = law_mb.get(law)
        verdicts += mode_verdicts(f"{zone1_name}, load law {law}", meas, ref, ANGLED_TOLERANCE,
                                  EXUDYN_RIGID, RIGID_EXACT,
                                  None if meas is not None else law_failure)
        metrics[f"load law {law}"] = {"nu": zone1, RIGID_EXACT:
                                      ref.growth_per_revolution[:2].tolist(),
                                      EXUDYN_RIGID: None if meas is None else
                                      meas.growth_per_revolution[:2].tolist()}
    res = CheckResult(
        name="angled-joint", case=case.name,
        models=[RIGID_EXACT, *rigid, "eq 21 (beside)"], metrics=metrics,
        tolerance=f"{ANGLED_TOLERANCE:g} per revolution, mode by mode", verdicts=verdicts,
        details={"gamma": g, "joint_deg": [math.degrees(case.alpha0),
                                           math.degrees(case.delta0)]},
        machines=machines, not_run=not_run)
    res.summary = V.worst(verdicts).describe() if verdicts else "no verdict"
    res.figure = _angled_figure(case, out, g, metrics, res.passed)
    return res


def _flexible_angled(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The angled joint on a shaft the rigid model does not describe: exudyn-beam about its
    own deflected steady motion (shooting on its period map) and the linear flexible shafts
    (FE, converged modes; the flexible model, the reference) at the case's joint angles, pair
    by pair (:func:`comparisons.checks.common.flexible_pair_verdicts`, tolerance 5 % or the
    beam multipliers' error), at the growth points (quick: the first). The linear models'
    multipliers do not depend on the deflection; the beam's difference from them is what the
    deflection changes (second order in the joint angles) plus the models' own difference."""
    g = points.growth_gamma(case)
    pts = {k: v for k, v in points.growth_points(case, g).items()
           if not k.startswith("stable between")}
    if quick:
        pts = dict(list(pts.items())[:1])
    verdicts, metrics, machines = flexible_pair_verdicts(case, pts, g, BEAM_ELEMENTS,
                                                         BEAM_FLOQUET_MODES, ", case's joint")
    res = CheckResult(
        name="angled-joint", case=case.name, models=[FLEXIBLE, FE, EXUDYN_BEAM],
        metrics=metrics, tolerance=f"{100 * FLEXIBLE_TOL:g} % per pair (or the multipliers' "
        "error estimate)", verdicts=verdicts, machines=machines,
        details={"gamma": g, "joint_deg": [math.degrees(case.alpha0), math.degrees(case.delta0)],
                 "rigid model": points.rigid_reason(case)})
    res.summary = ("the rigid model does not describe this shaft; the flexible shafts at the "
                   "case's joint, the beam about its own steady motion: "
                   + ("all agree" if res.passed else "disagreements: " + "; ".join(
                       v.metric for v in verdicts if not v.passed)))
    res.figure = pair_figure(case, out, "angled_joint", verdicts, res.passed,
                             f"joint {math.degrees(case.alpha0):g}/{math.degrees(case.delta0):g}"
                             f" deg, Gamma = {g:.3g}: flexible shafts against the flexible model")
    return res


def _angled_figure(case, out, gamma, metrics, passed):
    """Top: the largest growth per revolution at each point and law (rigid-exact, the models
    compared with it, eq 21 beside). Bottom: each compared model's deviation from rigid-exact
    (largest over the two modes, log scale) against the tolerance."""
    import matplotlib.pyplot as plt

    keys = list(metrics)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(max(7.5, 1.5 * len(keys)), 6.2), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 2]})
    x = np.arange(len(keys))
    styles = {RIGID_EXACT: ("o", "C0"), EXUDYN_RIGID: ("s", "C1"),
              RIGID_NONLINEAR: ("^", "C2"), "eq 21": ("x", "0.4")}
    for j, (name, (mk, col)) in enumerate(styles.items()):
        ys = [max(metrics[k][name]) if metrics[k].get(name) else np.nan for k in keys]
        if np.any(np.isfinite(ys)):
            ax.plot(x + 0.08 * j, ys, mk, color=col, ms=6, mfc="none", mew=1.5, ls="none",
                    label=name + (" (beside: first order in the joint angles)"
                                  if name == "eq 21" else ""))
        if name in (EXUDYN_RIGID, RIGID_NONLINEAR):
            # eqs 19-20 are judged with 1 % of the spin inertia; at the case's, beside
            judged = [metrics[k].get(LIGHT, metrics[k])
                      if name == RIGID_NONLINEAR else metrics[k] for k in keys]
            dev = [max(abs(a - b) for a, b in zip(m[name], m[RIGID_EXACT]))
                   if m.get(name) else np.nan for m in judged]
            ax2.semilogy(x + 0.08 * j, np.maximum(dev, 1e-9), mk, color=col, ms=6, mfc="none",
                         mew=1.5, ls="none", label=f"{name} against rigid-exact" + (
                             f", {LIGHT}" if name == RIGID_NONLINEAR else ""))
            if name == RIGID_NONLINEAR:
                dev = [max(abs(a - b) for a, b in zip(metrics[k][name],
                                                      metrics[k][RIGID_EXACT]))
                       if metrics[k].get(name) else np.nan for k in keys]
                ax2.semilogy(x + 0.08 * j, np.maximum(dev, 1e-9), mk, color="0.6", ms=5,
                             ls="none", label="eqs 19-20 at the case's eta (beside)")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.3 * (hi - lo))  # room for the legend and the badge
    ax.set_ylabel("largest growth per revolution")
    ax.set_title(f"{case.name}: angled joint {math.degrees(case.alpha0):g}/"
                 f"{math.degrees(case.delta0):g} deg, Gamma = {gamma:.3g}; each model about "
                 "its own steady motion", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    ax.grid(alpha=0.3, axis="y")
    ax2.axhline(ANGLED_TOLERANCE, color="C3", lw=1, ls="--",
                label=f"tolerance {ANGLED_TOLERANCE:g} /rev")
    ax2.set_ylabel("|deviation| per revolution")
    ax2.set_ylim(top=50 * ANGLED_TOLERANCE)  # the legend above the tolerance line
    ax2.legend(fontsize=7, loc="upper left", ncol=3)
    ax2.grid(alpha=0.3, which="both", axis="y")
    lab = [f"case's law\n{k.split(' (')[0]}" if not k.startswith("load law")
           else k.replace("load law ", "law:\n") for k in keys]
    ax2.set_xticks(x)
    ax2.set_xticklabels(lab, fontsize=7)
    mark(ax, passed)
    fig.tight_layout()
    name = f"angled_joint_{case.name}.png"
    save(ax, out / name)
    return name
