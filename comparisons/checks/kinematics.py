"""Check 2: the cardan kinematics: the driven spin of the multibody model against the exact
joint's, on any shaft."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.machines import machine
from comparisons.tolerances import tolerance
from multibody import make_model as make_multibody
from multibody.simulate import LAB_FORCE_SCALE, default_settings
from multibody.simulate import simulate as simulate_multibody
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.kinematics import p2_exact, p2_paper, p2_second_order
from reduced_models.response import simulate as simulate_reduced
from ujoint.cases import Case
from ujoint.models import EXUDYN_RIGID, RIGID_EXACT
from ujoint.plotting import _axes

TOL = tolerance("kinematics", "spin against the model's own exact joint")
REVOLUTIONS = 2
# the speed: where nothing resonates and the spin inertia acts (the rigid rest frequency's
# tenth would be slow, nu_max may be supercritical): the laboratory's 0.067 in its groups
SPEED = 0.067


@check("kinematics")
def kinematics(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The driven spin of exudyn-rigid (unloaded, 1024 steps per revolution, Newton to 1e-10
    of its force scale) against the same machine's exact joint (rigid-exact: the Hooke joint
    in its exact kinematics, the shaft tilting on its bearing), tolerance 2e-6
    (generalized-alpha's velocity error is 4.6e-7). No cut-off in the polar inertia: following
    the spin fluctuation takes a torque that tilts the shaft on its bearing and moves the spin
    off the undeflected joint's ratio (2.8e-5 for the automotive tube), and both models have
    that physics. Set beside (not counted): that departure itself (rigid-exact against the
    exact Hooke ratio of the undeflected joint), the corrected second-order ratio, and eq 6 as
    printed (for the paper's machines; its error is the constant (alpha0^2 + delta0^2)/2, the
    erratum). Unloaded, with no load law acting (constant, zero), on the fixed-axes bearing
    (the shaft stays near its axis, where the bearing laws agree)."""
    c = case.with_idealization(load_law="constant", bearing="fixed-axes")
    exact_model = RigidExactHooke(c)
    m = make_multibody(EXUDYN_RIGID, c)
    st = default_settings(m, steps_per_rev=1024, newton_rtol=1e-10,
                          newton_atol=1e-12 * c.force_scale / LAB_FORCE_SCALE)
    r = simulate_multibody(m, SPEED, 0.0, REVOLUTIONS, settings=st)
    ref = simulate_reduced(exact_model, SPEED, 0.0, REVOLUTIONS, rtol=1e-11, atol=1e-13)
    a0, d0, tau, spin = case.alpha0, case.delta0, r.tau, r.outputs["spin"]
    n = min(len(tau), len(ref.tau))
    if not np.allclose(tau[:n], ref.tau[:n], rtol=0, atol=1e-9):
        raise RuntimeError("kinematics: the two runs are not sampled alike")
    own = float(np.max(np.abs(spin[:n] - ref.outputs["spin"][:n])))
    hooke = p2_exact(tau, a0, d0)
    tilt = float(np.max(np.abs(ref.outputs["spin"] - p2_exact(ref.tau, a0, d0))))
    e_exact = float(np.max(np.abs(spin - hooke)))
    e_so = float(np.max(np.abs(spin - p2_second_order(tau, a0, d0))))
    trunc = float(np.max(np.abs(hooke - p2_second_order(tau, a0, d0))))
    e6 = float(np.max(np.abs(spin - p2_paper(tau, a0, d0))))
    offset = 0.5 * (a0**2 + d0**2)
    verdicts = [
        V.at_most(f"{EXUDYN_RIGID} spin vs rigid-exact's (max difference)", own, TOL),
        V.absolute(f"{RIGID_EXACT} spin vs the undeflected joint's exact ratio (the tilt)",
                   tilt, 0.0, max(TOL, tilt), "the exact Hooke ratio", beside=True),
        V.absolute(f"{EXUDYN_RIGID} spin vs the second-order ratio (max error)", e_so, trunc,
                   TOL + tilt, "its closed-form truncation", beside=True)]
    if case.reference:
        verdicts.append(V.absolute(f"{EXUDYN_RIGID} spin vs eq 6 as printed (max error)", e6, offset,
                                   TOL + tilt, "the erratum's offset (alpha0^2+delta0^2)/2",
                                   counts=False))
    res = CheckResult(
        name="kinematics", case=case.name, models=[EXUDYN_RIGID, RIGID_EXACT, "closed forms"],
        metrics={"exudyn vs rigid-exact": own, f"{RIGID_EXACT} vs exact Hooke (tilt)": tilt,
                 "exudyn vs exact Hooke": e_exact, "exudyn vs second order": e_so,
                 "second-order truncation (closed form)": trunc, "exudyn vs eq 6 printed": e6,
                 "eq 6 mean offset (alpha0^2 + delta0^2)/2": offset},
        tolerance=f"{TOL:g} between the models", verdicts=verdicts,
        machines={"unloaded": machine(exact_model, m, note="unloaded: no load law acts")},
        details={"nu": SPEED, "eta": case.eta},
        summary=(f"spin of exudyn-rigid against rigid-exact's: {own:.1e} (tolerance {TOL:g}); "
                 f"the tilt moves both {tilt:.1e} off the undeflected joint's exact ratio"
                 + (f"; eq 6 as printed is off by {e6:.2e}, its mean offset {offset:.2e} "
                    "(erratum)" if case.reference else "")))
    ax = _axes(None, figsize=(9.0, 3.6))
    rev = r.revolutions
    ax.plot(rev, spin, "k-", lw=2.0, alpha=0.4, label=EXUDYN_RIGID)
    ax.plot(ref.revolutions, ref.outputs["spin"], "C1-", lw=0.8, label=RIGID_EXACT)
    ax.plot(rev, hooke, "C0--", lw=1, label="exact Hooke ratio, undeflected joint")
    if case.reference:
        ax.plot(rev, p2_paper(tau, a0, d0), "C3:", lw=1.2, label="eq 6 as printed")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("driven spin / driving speed")
    ax.set_title(f"{case.name}: driven spin, joint {math.degrees(a0):g}/{math.degrees(d0):g} deg"
                 f" (exudyn-rigid against rigid-exact: {own:.1e}, {TOL:g} allowed)", fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the curves
    ax.grid(alpha=0.3)
    finish(ax, res, out, "kinematics")
    return res
