"""Helpers shared by several checks: growth runs and their fits, multipliers mode by
mode, the beam pairs' verdict."""

from __future__ import annotations

import math

import numpy as np

from comparisons import verdicts as V
from comparisons.growth import MeasuredGrowth, measured_growth
from comparisons.runs import Failed, Run
from comparisons.tolerances import tolerance


def failure_of(res):
    return res.message if isinstance(res, Failed) else None

PERTURBATION = 1e-5  # rad: small-amplitude regime (growth factors <= 1e4 keep it < 0.1 rad)


def growth_run(label, model, nu, gamma, revolutions, amplitude=PERTURBATION) -> Run:
    """A run from a small start (1e-5 rad); multibody runs that outgrow their sanity bound
    are reported, not fatal."""
    a = amplitude
    if label == "rigid-linear":
        return Run(model, nu, gamma, revolutions, (a, a, 0.0, 0.0))
    if label.startswith("flexible"):
        x0 = np.zeros(2 * model.n_dof)
        x0[0], x0[model.terms] = a, -a
        return Run(model, nu, gamma, revolutions, tuple(x0))
    return Run(model, nu, gamma, revolutions, (a, a), allow_failure=True)


def growth_revolutions(rate: float) -> int:
    """Length of a growth run for the expected rate (per revolution): about 6 e-folds (the
    fitted map needs the unstable mode to dominate: with 2.8 e-folds a sum zone's rate came
    out 8.6 % low), within 20..240 revolutions; 40 where the point is stable."""
    return int(np.clip(6.0 / rate, 20, 240)) if rate > 0 else 40


# per revolution: what a fitted time response resolves of a rate near zero
GROWTH_FLOOR = tolerance("growth", "time response floor")


def growth_verdict(metric, measured, floquet_rate, rtol, failure=None,
                   reference_name="Floquet rigid") -> V.Verdict:
    """A measured growth against the Floquet rate, by magnitude: within ``rtol`` of it or
    :data:`GROWTH_FLOOR`, whichever is larger, growing or decaying alike (a sign is not a
    verdict: a decay ten times too fast would pass a sign test)."""
    tol = max(rtol * abs(floquet_rate), GROWTH_FLOOR)
    return V.absolute(metric, measured, floquet_rate, tol, reference_name, unit="/rev",
                      failure=failure)


def growth_of(r, names=("U@1", "V@1"), start_rev=3.0):
    """(response or None, measured growth) of a finished run."""
    if isinstance(r, Failed):  # grew out of the model's sanity bounds: report, go on
        return None, MeasuredGrowth(math.nan, math.nan, 0, math.nan, note=r.message)
    return r, measured_growth(r, names, start_rev=start_rev)

# per revolution, multibody multipliers against Floquet
FLOQUET_GROWTH_TOLERANCE = tolerance("growth", "multipliers mode by mode")


def mode_growth(result, mode: int) -> float:
    """Largest growth per revolution among the multipliers of ``result`` (a
    :class:`ujoint.results.MultiplierResult`, any model) dominated by at-rest mode ``mode``
    (0-based, ascending nu_n); None when no multiplier is."""
    g = result.of_mode(mode, per="revolution")
    return None if g == -math.inf else g


def ranked_growth(result, rank: int):
    """The ``rank``-th largest growth per revolution of ``result`` (0-based), counting a
    complex pair once."""
    g = np.unique(np.round(np.asarray(result.growth_per_revolution, dtype=float), 12))[::-1]
    return float(g[rank]) if rank < len(g) else None

def pair_verdict(reference: float, measured, floor: float, roundoff: bool = False):
    """(tolerance, passed) of one beam pair against the reduced rate: 5 % of the reference
    or the measurement's resolution ``floor``, whichever is larger; a measurement that is
    missing (a failed run), not finite, or never left round-off fails."""
    tol = max(0.05 * abs(reference), floor)
    ok = (measured is not None and math.isfinite(measured) and not roundoff
          and abs(measured - reference) <= tol)
    return tol, bool(ok)


def pair_name(order):
    return "bearing pair" if order == 0 else f"bending pair {order}"

def mode_verdicts(label, measured, reference, tol, name, ref_name, failure=None) -> list:
    """Verdicts of two :class:`MultiplierResult` mode by mode (the largest growth per
    revolution among the multipliers each at-rest mode dominates), or by rank where a mode
    dominates no multiplier in one of them (a sum zone), absolute tolerance ``tol``."""
    by_mode = all(mode_growth(x, k) is not None for x in (measured, reference)
                  if x is not None for k in range(2))
    out = []
    for k in range(2):
        if by_mode:
            meas = None if measured is None else mode_growth(measured, k)
            want, tag = mode_growth(reference, k), f"mode {k + 1}"
        else:
            meas = None if measured is None else ranked_growth(measured, k)
            want, tag = ranked_growth(reference, k), f"rank {k + 1} (modes mixed)"
        out.append(V.absolute(f"{label}: {name}, {tag}", meas, want, tol, ref_name, unit="/rev",
                              failure=failure or (None if meas is not None else
                                                  f"no {name} multiplier ({tag})")))
    return out

# ---- 5. non-linear response -----------------------------------------------------------------
# "bounded": below 80 deg; the multibody run's sanity bound is set to the same angle so that
# it judges a large bounded response (35 deg) by the verdict, not by its default l / 2
BOUNDED_DEG = tolerance("nonlinear", "bounded")
BOUNDED = math.sin(math.radians(BOUNDED_DEG))


BEAM_FLOQUET_MODES = 6  # bearing pair and the first two bending pairs
# The beam set beside the flexible and FE shafts runs their beam theory (Rayleigh: rotary
# inertia, no shear), like with like. Timoshenko's shear is a physical difference, not a
# model error: on the automotive tube it lowers the torque-flutter rates of the first two
# bending pairs by 8 % and 12 % (Rayleigh beam 1.109 and 1.550 /s against the flexible
# model's 1.089 and 1.516; Timoshenko 0.999 and 1.331), where the shear estimate of their
# frequencies is 2.7 % and 8.9 % (reduced_models/validity.py states it per pair).
COMPARED_BEAM_THEORY = "rayleigh"
BEAM_ELEMENTS = 32  # 16 put the second bending pair 5 % high (mesh); 32: 0.3 %
FLEXIBLE_TOL = tolerance("growth", "multipliers pair by pair (flexible shaft)")
FLEXIBLE_PAIRS = 3  # the bearing pair and two bending pairs: the beam's six lateral modes


def flexible_pair_verdicts(case, pts, gamma, elements, n_modes, tag=""):
    """The flexible shafts of ``case`` pair by pair at the points ``pts`` ({label: nu}) and
    ``gamma``: the FE shaft (converged modes) and exudyn-beam (``elements``, ``n_modes``
    lateral modes, perturbed runs of one period about its own steady motion) against the
    flexible model (Galerkin, :data:`comparisons.points.REFERENCE_TERMS` terms), per
    revolution, the bearing pair and the first two bending pairs: tolerance 5 % of the
    reference or the beam multipliers' own error estimate, whichever is larger. Where the
    beam does not implement the case's load law every model of its rows runs
    :func:`comparisons.machines.beam_machine`'s. Returns (verdicts, metrics, machines)."""
    from comparisons import points
    from comparisons.machines import AXIS_EQUIVALENT, AXIS_NOTE, about_the_axis, beam_machine, machine
    from multibody import floquet as mb_floquet
    from multibody import make_model as make_multibody
    from reduced_models import FlexibleLinear
    from reduced_models.fe import FiniteElementShaft
    from reduced_models.multipliers import multipliers
    from ujoint.errors import UjointError

    straight_joint = case.alpha0 == 0.0 and case.delta0 == 0.0
    flex = FlexibleLinear(case, points.REFERENCE_TERMS)
    fe = FiniteElementShaft(case)
    bc, note = beam_machine(case)
    # small motion about a straight joint's axis: the bearing laws agree (the native one is
    # faster); about an angled joint's deflected motion the case's own law is run
    beam = make_multibody("exudyn-beam", about_the_axis(bc) if straight_joint else bc,
                          elements=elements, beam_theory=COMPARED_BEAM_THEORY)
    flex_b = FlexibleLinear(bc, points.REFERENCE_TERMS) if bc is not case else flex
    notes = [x for x in (note, AXIS_NOTE.replace("exudyn-rigid", "exudyn-beam")
                         if straight_joint else None) if x]
    machines = {"reduced": machine(flex, fe),
                "beam": machine(flex_b, beam, equivalent=AXIS_EQUIVALENT if straight_joint
                                else (), note="; ".join(notes) or None)}
    try:
        maps = mb_floquet.period_maps(beam, [(nu, gamma) for nu in pts.values()],
                                      n_modes=n_modes)
        failure = None
    except UjointError as exc:
        maps, failure = [None] * len(pts), f"exudyn-beam Floquet failed: {exc}"
    verdicts, metrics = [], {}
    for (pname, nu), r in zip(pts.items(), maps):
        ref, ref_b, got_fe = (multipliers(flex, nu, gamma), multipliers(flex_b, nu, gamma),
                              multipliers(fe, nu, gamma))
        floor = 0.0 if r is None else 2.0 * r.error_estimate / r.spectral_radius
        row = metrics.setdefault(pname, {"nu": nu, "gamma": gamma})
        if r is not None:
            row["beam steady motion (mm)"] = 1e3 * r.settings["orbit_m"]
        for k in range(FLEXIBLE_PAIRS):
            want, want_b = ref.of_pair(k, "revolution"), ref_b.of_pair(k, "revolution")
            meas = None if r is None else r.of_pair(k, "revolution")
            row[pair_name(k)] = {"flexible": want, "fe": got_fe.of_pair(k, "revolution"),
                                 "exudyn-beam": meas}
            where = f"{pname}, nu = {nu:.5g}{tag}, {pair_name(k)}"
            verdicts.append(V.absolute(f"{where}: fe", got_fe.of_pair(k, "revolution"), want,
                                       FLEXIBLE_TOL * abs(want), "flexible", unit="/rev"))
            verdicts.append(V.absolute(
                f"{where}: exudyn-beam Floquet", meas, want_b,
                max(FLEXIBLE_TOL * abs(want_b), floor), "flexible", unit="/rev",
                failure=failure or (None if meas is None or math.isfinite(meas) else
                                    f"no exudyn-beam multiplier of the {pair_name(k)}")))
    return verdicts, metrics, machines


def pair_figure(case, out, stem, verdicts, passed, title):
    """One categorical panel of pair-by-pair verdicts, saved as ``<stem>_<case>.png``."""
    import matplotlib.pyplot as plt

    from comparisons.figures import mark, verdict_panel
    from ujoint.plotting import save

    fig, ax = plt.subplots(figsize=(max(8.0, 0.55 * len(verdicts)), 4.6))
    verdict_panel(ax, verdicts, "growth per revolution", f"{case.name}: {title}")
    mark(ax, passed)
    fig.tight_layout()
    name = f"{stem}_{case.name}.png"
    save(ax, out / name)
    return name
