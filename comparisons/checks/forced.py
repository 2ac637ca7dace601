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
from comparisons.growth import linear_growth_r2
from comparisons.machines import AXIS_EQUIVALENT, about_the_axis, beam_machine, machine, reduced_nonlinear
from comparisons.runs import Failed, Run, simulate_all
from comparisons.tolerances import tolerance
from multibody import make_model as make_multibody
from reduced_models import FlexibleLinear, RigidLinear
from ujoint.cases import Case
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


def _forced_models(case, quick, small=False):
    """The models of a resonance curve, all of one machine: the rigid ones (the non-linear
    reduced model of the case's law, see :func:`reduced_nonlinear`), and in the full suite
    the flexible model and the beam; where the beam does not implement the case's load law
    every model runs :func:`beam_machine`'s. ``small``: the 1 deg joint, whose response
    stays within a few degrees, where the bearing laws differ by O(angle^2) (< 0.3 %, against
    the 1 % tolerance in nu): exudyn-rigid runs the fixed-axes law there (native, 4x faster).
    Returns (models keyed by name, note)."""
    note = None
    if not quick:
        case, note = beam_machine(case)
    nl = reduced_nonlinear(case)
    m = {RIGID_LINEAR: RigidLinear(case), nl.name: nl,
         EXUDYN_RIGID: make_multibody(EXUDYN_RIGID, case if not small else
                                        about_the_axis(case))}
    if not quick:
        m[FLEXIBLE] = FlexibleLinear(case, 3)
        m[EXUDYN_BEAM] = make_multibody(EXUDYN_BEAM, case, elements=FORCED_ELEMENTS,
                                          beam_theory=COMPARED_BEAM_THEORY)
    return m, note


FORCED_ELEMENTS = 16  # the beam of the resonance curves: the bearing pair to 0.1 %
PEAK_TOL = tolerance("forced", "peak location")


def _flexible_forced(case: Case, out: Path, quick: bool) -> CheckResult:
    """Resonance curves on a shaft the rigid model does not describe: the flexible model (3
    terms, the reference), the FE shaft (converged modes) and exudyn-beam (16 elements,
    the flexible model's beam theory: Rayleigh; on the tube example Timoshenko's peaked
    1.24 % below the flexible model's bending resonance, Rayleigh's 0.75 %) at a
    1/1 deg joint (the linear regime), around the resonance 2 nu = nu_n2(nu) of the flexible
    model; the grid spans +-1.5 % or +-2.5 damping ratios of that mode, whichever is wider (a
    heavily damped bearing's peak lies up to 2 zeta^2 below the resonance and is broad).
    Verdict: each peak location against the flexible model's, tolerance 1 % in nu. Full suite:
    also the bending resonance near nu_n3 / 2 (flexible against the beam)."""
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
    details = {"gamma": g, "grid_1deg": grid.tolist(), "curves_1deg_mm": curves,
               "peaks_1deg": peaks, "zeta_of_the_mode": zeta,
               "rigid model": points.rigid_reason(case)}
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


@check("forced", applies=_forced_applies)
def forced(case: Case, out: Path, quick: bool) -> CheckResult:
    """Section 8: resonance curves (largest bearing-end displacement over 60 revolutions
    from rest) around the resonance 2 nu = nu_n2(nu) (nu_n2 at that speed, so the gyroscopic
    shift is in) from the reduced linear and non-linear rigid models and
    exudyn-rigid (full suite: also the flexible model and exudyn-beam, 16 elements), and
    around nu_n3 / 2 (full suite) from the flexible model and the beam, at a quarter of the
    growth torque (the paper's laboratory: its Gamma = 0.0002). Not applicable to a
    straight joint (nothing forces the shaft).

    The forcing is proportional to the joint angles. With a 10/10 deg joint the response at
    resonance reaches 20-30 deg and the non-linear curves soften: their peak moves several
    per cent below the linear one, so peak locations are compared within a class. Verdict
    (tolerance 1 % in nu; rigid and flexible nu_n2 differ by 0.45 % on the laboratory): at a
    1/1 deg joint (linear regime) every model's peak against the linear rigid model's; at
    the case's joint the two non-linear models (same fixed-axis bearing law) against each
    other. Peaks are located by a parabola through the largest sample and its neighbours; a
    peak at an end of the grid is not bracketed and fails its verdict.
    Also reported: the small response at 0.66 nu_n2 / 2, the early linear growth at
    nu_n2 / 2 (R^2 of a straight line through the per-revolution peaks, first 20
    revolutions) and mid-span amplitudes (paper 0.70 flexible, 0.23 rigid, 0.53 static).

    Where the rigid model does not describe the shaft (:mod:`reduced_models.validity`), the
    flexible shafts instead (:func:`_flexible_forced`)."""
    if not points.rigid_valid(case):
        return _flexible_forced(case, out, quick)
    g, nu_off, nu_c = points.forced_points(case)
    revs = 60
    small = case.replace(alpha0=math.radians(1.0), delta0=math.radians(1.0))
    # the resonance where 2 nu meets nu_n2 at that speed (gyroscopic shift included: -1.5 %
    # for the automotive tube, whose peak fell off a grid centred on nu_n2 / 2 at rest)
    centre = points.resonance_speed(RigidLinear(case), 1)
    grid = centre * (1 + np.linspace(-0.015, 0.015, 7 if quick else 9))
    small_models, small_note = _forced_models(small, quick, small=True)
    c_small, p_small = _curves(small_models, grid, g, revs,
                               label=f"resonance 1 deg {case.name}")
    grid_nl = centre * (1 + np.linspace(points.FORCED_SPAN[0], 0.01, 6 if quick else 11))
    nl_models = {k: v for k, v in _forced_models(case, True)[0].items() if k != RIGID_LINEAR}
    nl_ref = next(k for k in nl_models if k != EXUDYN_RIGID)
    c_nl, p_nl = _curves(nl_models, grid_nl, g, revs, label=f"resonance {case.name}")
    verdicts = [_peak_verdict(f"peak nu, 1 deg joint: {k}", p_small, k, RIGID_LINEAR)
                for k in p_small if k != RIGID_LINEAR]
    verdicts.append(_peak_verdict("peak nu, case's joint: exudyn-rigid", p_nl, EXUDYN_RIGID,
                                  nl_ref))
    machines = {"1 deg joint": machine(*small_models.values(), equivalent=AXIS_EQUIVALENT,
                                       note="; ".join(x for x in (small_note, (
                                           "a response of a few degrees: the bearing laws "
                                           "differ by O(angle^2), exudyn-rigid runs the "
                                           "fixed-axes one")) if x)),
                "case's joint": machine(*nl_models.values())}
    details = {"gamma": g, "grid_1deg": grid.tolist(), "curves_1deg_mm": c_small,
               "peaks_1deg": p_small, "grid_case_joint": grid_nl.tolist(),
               "curves_case_joint_mm": c_nl, "peaks_case_joint": p_nl}
    if not quick:
        grid3 = points.bending_grid(FlexibleLinear(case, 3))
        bending = {k: small_models[k] for k in (FLEXIBLE, EXUDYN_BEAM)}
        c3, p3 = _curves(bending, grid3, g, revs, "U@0.5",
                         label=f"resonance bending {case.name}")
        verdicts.append(_peak_verdict("peak nu, bending, 1 deg joint: exudyn-beam", p3,
                                      EXUDYN_BEAM, FLEXIBLE))
        details.update(grid_bending=grid3.tolist(), curves_bending_mm=c3, peaks_bending=p3)
    if paper.machine(case) == "laboratory":
        verdicts.append(V.rel("peak nu, 1 deg joint: rigid-linear", p_small[RIGID_LINEAR], nu_c,
                              0.01, "the paper's candidate nu_n2/2", counts=False,
                              failure=None if p_small[RIGID_LINEAR] else "not bracketed"))
    mb = make_multibody(EXUDYN_RIGID, case)
    nl = reduced_nonlinear(case)
    at = {RIGID_LINEAR: RigidLinear(case), nl.name: nl,
          EXUDYN_RIGID: mb, FLEXIBLE: FlexibleLinear(case, 3)}
    pairs = [("off", k) for k in list(at)[:3]] + [("cand", k) for k in at]
    done = simulate_all([Run(at[k], nu_off if w == "off" else nu_c, g, revs) for w, k in pairs],
                        label=f"forced points {case.name}")
    off = {k: r for (w, k), r in zip(pairs, done) if w == "off"}
    cand = {k: r for (w, k), r in zip(pairs, done) if w == "cand"}
    details["nu_off"], details["nu_candidate"] = nu_off, nu_c
    details["off_peak_beta_deg"] = {k: math.degrees(r.peak("beta")) for k, r in off.items()}
    details["early_linear_growth_R2_at_candidate"] = {k: linear_growth_r2(r, revolutions=20)[0]
                                                      for k, r in cand.items()}
    details["midspan_amplitude_mm_at_candidate"] = {k: 1e3 * r.amplitude("U@0.5")
                                                    for k, r in cand.items()}
    res = CheckResult(
        name="forced", case=case.name, models=list(c_small),
        metrics={"peak_nu_1deg": p_small, "peak_nu_case_joint": p_nl},
        tolerance="1 % in nu within a class", verdicts=verdicts, details=details,
        machines=machines,
        summary=("1 deg joint peaks " + ", ".join(f"{k} {_nu(v)}" for k, v in p_small.items())
                 + "; case's joint non-linear peaks " + ", ".join(f"{k} {_nu(v)}"
                                                                 for k, v in p_nl.items())))
    ax = _axes(None, figsize=(7.5, 4.2))
    for j, (k, v) in enumerate(c_small.items()):
        ax.plot(grid, np.array(v) * 10, "o-", ms=3, lw=1, color=f"C{j}",
                label=f"1 deg joint x 10: {k} (peak {_nu(p_small[k])})")
    for j, (k, v) in enumerate(c_nl.items()):
        ax.plot(grid_nl, v, "s--", ms=3, lw=1, color=f"C{j + 1}",
                label=f"case's joint: {k} (peak {_nu(p_nl[k])})")
    for ref in (p_small[RIGID_LINEAR], p_nl[nl_ref]):
        if ref is not None:
            ax.axvspan(0.99 * ref, 1.01 * ref, color="0.85", zorder=0)
    ax.plot([], [], "s", color="0.85", label="tolerance: +-1 % around each reference peak")
    for v in verdicts:
        if v.counts and "bending" not in v.metric and not v.model_failure:
            ax.axvline(v.value, color=colour(v.passed), lw=0.8, ls=":")
    if paper.machine(case) == "laboratory":
        ax.axvline(nu_c, color="k", ls="-.", lw=0.8, label=f"paper candidate {nu_c}")
    ax.set_xlabel("speed ratio nu (dotted: the compared peaks, green pass, red fail)")
    ax.set_ylabel("largest bearing-end displacement, 60 rev (mm)")
    ax.set_title(f"{case.name}: forced resonance near nu_n2 / 2, Gamma = {g:.3g}", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper left")
    ax.grid(alpha=0.3)
    finish(ax, res, out, "forced")
    return res
