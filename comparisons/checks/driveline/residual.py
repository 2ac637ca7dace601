"""Driveline check 2: the output's residual fluctuation and its equivalent angle, the exact
chain against a closed form composed from the one joint's relation (or, for a chain that
has none, against the multibody chain), with the industry's second-order sum beside."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.tolerances import tolerance
from ujoint.driveline import equivalent_angle, extremes
from ujoint.driveline_case import Driveline
from ujoint.models import DRIVELINE, EXUDYN_TORSION

TOL = tolerance("driveline-residual", "fluctuation against the closed form")
CONSTANT = tolerance("driveline-residual", "constant velocity in the exact chain")
MULTIBODY = tolerance("driveline-kinematics", "every shaft's speed against the exact chain")
SAMPLES = 4001


def _wrap_pi(x: float) -> float:
    """x modulo pi, in (-pi/2, pi/2]."""
    return (x + 0.5 * math.pi) % math.pi - 0.5 * math.pi


def closed_form(case: Driveline):
    """The output's speed ratio as a function of the driver angle, composed joint by joint
    from the one joint's relation (no vector construction), or None where it does not apply.

    One joint bent by b in the plane p, its driving arm at phi_1 from the driver's x axis:
    the arm is at theta = tau + phi_1 - p from the bend plane and the driven shaft turns
    at ``cos b / (1 - sin^2 b cos^2 theta)``, its arm's projection on its own cross-section
    at ``chi = atan2(sin theta, cos b cos theta)`` from the bend plane. A second joint whose
    bend lies in the same plane (p_2 = p_1 mod pi: the Z and W families) takes the
    intermediate shaft's second fork, a quarter turn from that arm and turned by its yoke
    phase: ``theta_2 = chi + pi / 2 + phi_2`` (mod pi, which is all cos^2 sees). Bends in
    two planes and longer chains have no closed form here."""
    js = case.joints
    if len(js) > 2 or (len(js) == 2 and abs(_wrap_pi(js[1].plane - js[0].plane)) > 1e-12):
        return None

    def speed(tau):
        tau = np.asarray(tau, dtype=float)
        j1 = js[0]
        th = tau + j1.phase - j1.plane
        c1, s1 = math.cos(j1.angle), math.sin(j1.angle)
        w = c1 / (1.0 - s1 ** 2 * np.cos(th) ** 2)
        if len(js) == 1:
            return w
        chi = np.arctan2(np.sin(th), c1 * np.cos(th))
        j2 = js[1]
        th2 = chi + 0.5 * math.pi + j2.phase
        c2, s2 = math.cos(j2.angle), math.sin(j2.angle)
        return w * c2 / (1.0 - s2 ** 2 * np.cos(th2) ** 2)

    return speed


def fluctuation_of(speed) -> dict:
    """Largest minus least of ``speed(tau)`` over a turn (:func:`ujoint.driveline.extremes`
    from :data:`SAMPLES` points)."""
    hi, lo = extremes(speed, SAMPLES, flat=1e-14)
    return {"max": hi, "min": lo, "fluctuation": hi - lo}


@check("driveline-residual", machine=DRIVELINE)
def residual(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The output's fluctuation (largest minus least speed ratio over a turn) of the exact
    chain (:meth:`ujoint.driveline.Chain.fluctuation`) against the closed form composed from
    the one joint's relation (:func:`closed_form`; one joint, or two bent in one plane with
    any angles and yoke phase), tolerance 1e-6; where the closed form is constant (equal
    angles, zero relative phase) the exact output's speed constant to 1e-12 at every
    sample. A chain with no closed form (bends in two planes, three joints) is judged
    against the multibody chain's fluctuation (720 steps, tolerance 1e-6). Beside: the
    equivalent residual angle and the industry's second-order phasor sum (off by O(angle^2)
    relatively for unequal angles, by O(angle^4) for a phase error)."""
    from multibody.driveline import kinematic_speeds

    chain = case.chain()
    ex = chain.fluctuation()
    tau = np.linspace(0.0, 2.0 * math.pi, 721)
    exact_out = chain.kinematics(tau).speed[-1]
    ref = closed_form(case)
    verdicts, metrics = [], {"exact fluctuation": ex["fluctuation"],
                             "exact equivalent angle (deg)": ex["equivalent_angle_deg"],
                             "second-order sum (deg)": chain.second_order_residual_angle()}
    if ref is not None:
        cf = fluctuation_of(ref)
        ref_name = "the closed form"
        metrics["closed-form fluctuation"] = cf["fluctuation"]
        metrics["exact vs closed form, speed (max)"] = float(np.max(np.abs(exact_out - ref(tau))))
        verdicts.append(V.absolute("output fluctuation, exact chain vs closed form",
                                   ex["fluctuation"], cf["fluctuation"], TOL, ref_name))
        verdicts.append(V.at_most("output speed, exact chain vs closed form (max)",
                                  metrics["exact vs closed form, speed (max)"], TOL))
        if cf["fluctuation"] < CONSTANT:
            verdicts.append(V.at_most("exact output's departure from the driver's speed (the "
                                      "closed form is constant)",
                                      float(np.max(np.abs(exact_out - 1.0))), CONSTANT))
        reference_fluct = cf["fluctuation"]
    else:
        _, mb = kinematic_speeds(case, 1.0, 720)
        ref_name = f"{EXUDYN_TORSION} (rigid chain, no closed form for this chain)"
        reference_fluct = float(np.ptp(mb[-1]))
        metrics["multibody fluctuation"] = reference_fluct
        verdicts.append(V.absolute("output fluctuation, exact chain vs the multibody chain",
                                   ex["fluctuation"], reference_fluct, MULTIBODY, ref_name))
    eq_ref = equivalent_angle(max(reference_fluct, 0.0))
    verdicts.append(V.absolute("equivalent residual angle, exact vs reference (deg)",
                               ex["equivalent_angle_deg"], eq_ref,
                               max(1e-3, 0.01 * eq_ref), ref_name, beside=True, unit="deg"))
    verdicts.append(V.absolute("the second-order sum vs the exact equivalent angle (deg)",
                               chain.second_order_residual_angle(), ex["equivalent_angle_deg"],
                               max(1e-3, 0.05 * ex["equivalent_angle_deg"]), "exact",
                               beside=True, unit="deg"))
    res = CheckResult(
        name="driveline-residual", case=case.name,
        models=["exact chain", ref_name, "second-order sum"], metrics=metrics,
        tolerance=f"{TOL:g} in the fluctuation", verdicts=verdicts,
        details={"closed_form": ref is not None},
        summary=(f"output fluctuation {ex['fluctuation']:.4e} (equivalent angle "
                 f"{ex['equivalent_angle_deg']:.4f} deg) against {ref_name}'s "
                 f"{reference_fluct:.4e}; second-order sum "
                 f"{chain.second_order_residual_angle():.4f} deg"))
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(9.0, 3.6))
    rev = tau / (2.0 * np.pi)
    ax.plot(rev, exact_out - 1.0, "k-", lw=2.5, alpha=0.35, label="exact chain")
    if ref is not None:
        ax.plot(rev, ref(tau) - 1.0, "C1--", lw=1.0, label="closed form")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("output speed ratio - 1")
    ax.set_title(f"{case.name}: the output's residual: fluctuation {ex['fluctuation']:.3e}, "
                 f"equivalent angle {ex['equivalent_angle_deg']:.4f} deg", fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    finish(ax, res, out, "driveline-residual")
    return res
