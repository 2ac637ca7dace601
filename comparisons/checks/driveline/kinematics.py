"""Driveline check 1: the chain's kinematics in Exudyn (the crosses on revolute joints, no
springs) against the exact chain, every shaft; the report's schematic of the driveline."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.tolerances import tolerance
from ujoint.driveline_case import Driveline
from ujoint.models import DRIVELINE, EXUDYN_TORSION

from . import common

TOL = tolerance("driveline-kinematics", "every shaft's speed against the exact chain")
CONSTANT = tolerance("driveline-kinematics", "constant velocity at the output")
STEPS = (360, 720)  # steps a revolution: the finer is the verdict, the coarser its order
ROUND_OFF = 1e-12  # an exact output flatter than this is a constant-velocity chain


@check("driveline-kinematics", machine=DRIVELINE)
def kinematics(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Every shaft's speed ratio of the rigid chain in Exudyn
    (:func:`multibody.driveline.kinematic_speeds`: kinematically driven, generalized-alpha
    at 720 steps a revolution) against the exact chain's
    (:meth:`ujoint.driveline.Chain.kinematics`, the vector construction differentiated
    exactly), tolerance 1e-6 (measured 7e-8); where the exact output is constant to 1e-12
    (equal angles in phase, Z or W), the multibody output's fluctuation at most 1e-9. Beside:
    the step error's order from 360 to 720 steps (second order expected)."""
    from multibody.driveline import kinematic_speeds

    chain = case.chain()
    errs, runs = {}, {}
    for steps in STEPS:
        tau, speed = kinematic_speeds(case, 1.0, steps)
        exact = chain.kinematics(tau).speed
        runs[steps] = (tau, speed, exact)
        errs[steps] = float(np.max(np.abs(speed - exact)))
    tau, speed, exact = runs[STEPS[-1]]
    per_shaft = [float(np.max(np.abs(speed[i] - exact[i]))) for i in range(len(speed))]
    order = float(np.log2(errs[STEPS[0]] / errs[STEPS[1]])) if errs[STEPS[1]] > 0 else float("inf")
    out_exact = float(np.ptp(exact[-1]))
    out_mb = float(np.ptp(speed[-1]))
    verdicts = [V.at_most(f"{EXUDYN_TORSION} chain vs the exact chain, every shaft (max "
                          f"difference, {STEPS[-1]} steps a revolution)", errs[STEPS[-1]], TOL),
                V.at_least("the step error's order (360 to 720 steps)", order, 1.5, beside=True)]
    cv = out_exact < ROUND_OFF
    if cv:
        verdicts.append(V.at_most("the multibody output's fluctuation (the exact chain's is "
                                  "constant to round-off)", out_mb, CONSTANT))
    else:
        verdicts.append(V.absolute("the multibody output's fluctuation against the exact "
                                   "chain's", out_mb, out_exact, TOL, "the exact chain"))
    res = CheckResult(
        name="driveline-kinematics", case=case.name, models=[EXUDYN_TORSION + " (rigid chain)",
                                                             "exact chain"],
        metrics={"max difference, every shaft": errs[STEPS[-1]],
                 "per shaft": per_shaft, "step error by steps a revolution": errs,
                 "observed order": order, "output fluctuation, exact": out_exact,
                 "output fluctuation, multibody": out_mb},
        tolerance=f"{TOL:g} in every speed ratio", verdicts=verdicts,
        machines={"rigid chain": {"idealization": {"joints": "the file's", "shafts": "rigid",
                                                   "driver": "constant speed"},
                                  "models": [EXUDYN_TORSION, "exact chain"]}},
        details={"joints_deg": [[float(np.degrees(j.angle)), float(np.degrees(j.plane)),
                                 float(np.degrees(j.phase))] for j in case.joints],
                 "constant_velocity": cv},
        summary=(f"every shaft's speed in the Exudyn chain within {errs[STEPS[-1]]:.1e} of the "
                 f"exact chain's (tolerance {TOL:g}, order {order:.2f}); output fluctuation "
                 + (f"{out_mb:.1e} where the exact chain's is constant" if cv else
                    f"{out_mb:.4e} against the exact {out_exact:.4e}")))
    import matplotlib.pyplot as plt

    fig, (ax0, ax) = plt.subplots(2, 1, figsize=(9.0, 6.0), constrained_layout=True,
                                  height_ratios=(1.0, 1.3))
    common.draw(ax0, case)
    rev = tau / (2.0 * np.pi)
    for i in range(1, len(speed)):
        name = case.shafts[i - 1].name
        ax.plot(rev, speed[i] - 1.0, "-", color=f"C{i}", lw=2.5, alpha=0.35,
                label=f"shaft {i} ({name}), {EXUDYN_TORSION}")
        ax.plot(rev, exact[i] - 1.0, "--", color=f"C{i}", lw=0.9, label=f"shaft {i}, exact")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("speed ratio - 1")
    ax.set_title(f"every shaft's speed: Exudyn against the exact chain ({errs[STEPS[-1]]:.1e}, "
                 f"{TOL:g} allowed)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    finish(ax, res, out, "driveline-kinematics")
    return res
