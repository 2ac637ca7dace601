"""Helpers shared by several checks: growth runs and their fits, multipliers mode by
mode, the beam pairs' verdict."""

from __future__ import annotations

import math

import numpy as np

from comparisons import verdicts as V
from comparisons.growth import MeasuredGrowth, measured_growth
from comparisons.runs import Failed, Run
from comparisons.tolerances import tolerance
from ujoint import models
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID, FE, FLEXIBLE


def failure_of(res):
    return res.message if isinstance(res, Failed) else None

PERTURBATION = 1e-5  # rad: small-amplitude regime (growth factors <= 1e4 keep it < 0.1 rad)


def growth_run(model, nu, gamma, revolutions, amplitude=PERTURBATION) -> Run:
    """A run from a small start (bearing-end angles of 1e-5 rad, mapped to the model's own
    start by its registry row); multibody runs that outgrow their sanity bound are
    reported, not fatal."""
    return Run(model, nu, gamma, revolutions, (amplitude, amplitude),
               allow_failure=models.spec_of(model).multibody)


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
        return None, MeasuredGrowth(None, None, 0, None, note=r.message)
    return r, measured_growth(r, names, start_rev=start_rev)

# per revolution, multibody multipliers against Floquet
FLOQUET_GROWTH_TOLERANCE = tolerance("growth", "multipliers mode by mode")


def mode_growth(result, mode: int) -> float:
    """Largest growth per revolution among the multipliers of ``result`` (a
    :class:`ujoint.results.MultiplierResult`, any model) dominated by at-rest mode ``mode``
    (0-based, ascending nu_n); None when no multiplier is."""
    return result.of_mode(mode, per="revolution")


def ranked_growth(result, rank: int):
    """The ``rank``-th largest growth per revolution of ``result`` (0-based), counting a
    complex pair once."""
    g = np.unique(np.round(np.asarray(result.growth_per_revolution, dtype=float), 12))[::-1]
    return float(g[rank]) if rank < len(g) else None

def pair_tolerance(reference: float, floor: float = 0.0, scale: float = 0.0) -> float:
    """5 % of the larger of the reference rate and ``scale`` (the pair's rate without
    torque: a net rate near zero is the difference of the torque's drive and the damping,
    and 5 % of it would ask each to agree far better than 5 %), or the measurement's
    resolution ``floor``, whichever is larger."""
    return max(FLEXIBLE_TOL * max(abs(reference), abs(scale)), floor)


def pair_verdict(reference: float, measured, floor: float, roundoff: bool = False,
                 scale: float = 0.0):
    """(tolerance, passed) of one beam pair against the reduced rate (:func:`pair_tolerance`);
    a measurement that is missing (a failed run), not finite, or never left round-off
    fails."""
    tol = pair_tolerance(reference, floor, scale)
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
    :func:`comparisons.machines.beam_machine`'s.

    At an angled joint under a prescribed load torque with elastic torsion, the linear models
    carry the tilt-spin coupling averaged over a turn (:mod:`reduced_models.root_spin`),
    which does not describe a pair near a torsion mode
    (:meth:`~reduced_models.root_spin.RootSpin.averaging_problem`). There the beam's verdict
    against them is set beside (with the number), and the beam is judged against the flexible
    model with both shafts torsionally rigid (the same machine with its torsion removed).
    Returns (verdicts, metrics, machines)."""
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
    beam = make_multibody(EXUDYN_BEAM, about_the_axis(bc) if straight_joint else bc,
                          elements=elements, beam_theory=COMPARED_BEAM_THEORY)
    flex_b = FlexibleLinear(bc, points.REFERENCE_TERMS) if bc is not case else flex
    notes = [x for x in (note, AXIS_NOTE.replace(EXUDYN_RIGID, EXUDYN_BEAM)
                         if straight_joint else None) if x]
    machines = {"reduced": machine(flex, fe),
                "beam": machine(flex_b, beam, equivalent=AXIS_EQUIVALENT if straight_joint
                                else (), note="; ".join(notes) or None)}
    try:
        maps = mb_floquet.period_maps(beam, [(nu, gamma) for nu in pts.values()],
                                      n_modes=n_modes)
        failure = None
    except UjointError as exc:
        maps, failure = [None] * len(pts), f"{EXUDYN_BEAM} Floquet failed: {exc}"
    # pairs outside the averaged tilt-spin coupling's validity: judged with rigid torsion
    pair_nu = _pair_frequencies(flex_b)
    outside = {nu: {k: flex_b.spin.averaging_problem(nu, pair_nu[k])
                    for k in range(FLEXIBLE_PAIRS)} for nu in pts.values()}
    outside = {nu: {k: why for k, why in v.items() if why} for nu, v in outside.items()}
    rigid_maps, rigid_failure = {}, None
    if any(outside.values()):
        rc = bc.with_idealization(torsion="rigid")
        flex_r = FlexibleLinear(rc, points.REFERENCE_TERMS)
        beam_r = make_multibody(EXUDYN_BEAM, rc, elements=elements,
                                beam_theory=COMPARED_BEAM_THEORY)
        machines["beam, rigid torsion"] = machine(flex_r, beam_r, note=(
            "the case with torsion rigid: the pairs near a torsion mode, where the linear "
            "models' averaged tilt-spin coupling does not apply"))
        need = [nu for nu in pts.values() if outside[nu]]
        rigid_ref = {nu: (multipliers(flex_r, nu, gamma), multipliers(flex_r, nu, 0.0))
                     for nu in need}
        try:
            rigid_maps = dict(zip(need, mb_floquet.period_maps(
                beam_r, [(nu, gamma) for nu in need], n_modes=n_modes)))
        except UjointError as exc:
            rigid_failure = f"{EXUDYN_BEAM} Floquet (rigid torsion) failed: {exc}"
    verdicts, metrics = [], {}
    for (pname, nu), r in zip(pts.items(), maps):
        ref, got_fe = multipliers(flex, nu, gamma), multipliers(fe, nu, gamma)
        # each pair's rate without torque: the scale of its tolerance (pair_tolerance)
        free = multipliers(flex, nu, 0.0)
        ref_b, free_b = ((ref, free) if flex_b is flex else
                         (multipliers(flex_b, nu, gamma), multipliers(flex_b, nu, 0.0)))
        floor = 0.0 if r is None else 2.0 * r.error_estimate / r.spectral_radius
        row = metrics.setdefault(pname, {"nu": nu, "gamma": gamma})
        if r is not None:
            row["beam steady motion (mm)"] = 1e3 * r.settings["orbit_m"]
        for k in range(FLEXIBLE_PAIRS):
            want, want_b = ref.of_pair(k, "revolution"), ref_b.of_pair(k, "revolution")
            meas = None if r is None else r.of_pair(k, "revolution")
            row[pair_name(k)] = {FLEXIBLE: want, FE: got_fe.of_pair(k, "revolution"),
                                 EXUDYN_BEAM: meas}
            where = f"{pname}, nu = {nu:.5g}{tag}, {pair_name(k)}"
            verdicts.append(V.absolute(f"{where}: fe", got_fe.of_pair(k, "revolution"), want,
                                       pair_tolerance(want, scale=free.of_pair(k, "revolution")),
                                       FLEXIBLE, unit="/rev"))
            why = outside[nu].get(k)
            verdicts.append(V.absolute(
                f"{where}: exudyn-beam Floquet" + (f" (beside: {why})" if why else ""), meas,
                want_b, pair_tolerance(want_b, floor, free_b.of_pair(k, "revolution")),
                FLEXIBLE, unit="/rev",
                beside=bool(why),
                failure=failure or (None if meas is None or math.isfinite(meas) else
                                    f"no exudyn-beam multiplier of the {pair_name(k)}")))
            if why:
                ref_r, free_r = (x.of_pair(k, "revolution") for x in rigid_ref[nu])
                rr = rigid_maps.get(nu)
                meas_r = None if rr is None else rr.of_pair(k, "revolution")
                floor_r = 0.0 if rr is None else 2.0 * rr.error_estimate / rr.spectral_radius
                row[pair_name(k)].update({f"{FLEXIBLE}, rigid torsion": ref_r,
                                          f"{EXUDYN_BEAM}, rigid torsion": meas_r})
                verdicts.append(V.absolute(
                    f"{where}, rigid torsion: exudyn-beam Floquet", meas_r, ref_r,
                    pair_tolerance(ref_r, floor_r, free_r), FLEXIBLE, unit="/rev",
                    failure=rigid_failure or (None if meas_r is None or math.isfinite(meas_r)
                                              else f"no exudyn-beam multiplier of the "
                                                   f"{pair_name(k)}")))
    return verdicts, metrics, machines


def _pair_frequencies(model) -> list:
    """At-rest frequency (units of Omega0) of each lateral pair of ``model``, the mean of its
    two modes."""
    from reduced_models.frequencies import lateral_pairs, modes_at_rest

    rest = modes_at_rest(model)
    pairs = lateral_pairs(model, rest)
    return [float(np.mean(rest[0][pairs == k])) for k in range(int(pairs.max()) + 1)]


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
