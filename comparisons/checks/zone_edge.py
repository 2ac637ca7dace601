"""Check 4: a zone edge of the multibody model, from its multipliers and from simulation."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons import paper, points
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.checks.common import growth_of, growth_run
from comparisons.figures import colour, finish
from comparisons.machines import AXIS_EQUIVALENT, AXIS_NOTE, about_the_axis, machine
from comparisons.points import straight
from comparisons.runs import Failed, simulate_all
from comparisons.tolerances import tolerance
from multibody import floquet as mb_floquet
from multibody import make_model as make_multibody
from reduced_models import RigidLinear
from reduced_models.stability import chart, floquet
from ujoint.cases import Case
from ujoint.errors import UjointError
from ujoint.models import EXUDYN_RIGID

# ---- 4. a zone edge from simulation ---------------------------------------------------------
EDGE_XTOL = 1e-4     # bisection stops when the bracket is this narrow (in nu)
# in nu: the simulated edge against the monodromy edge
EDGE_TOLERANCE = tolerance("zone-edge", "edge from bisection of fitted growth")
EDGE_REVOLUTIONS = 40
# in nu: the multibody model's own edges (root of rho - 1)
FLOQUET_EDGE_TOLERANCE = tolerance("zone-edge", "edge from the multipliers' root")
FLOQUET_EDGE_XTOL = 1e-6


def _edge_applies(case):
    points.require_rigid(case, "the edges are found on exudyn-rigid (the beam's would take "
                         "some forty of its period maps, minutes each); the growth check "
                         "compares the flexible shafts' multipliers instead")
    points.edge_brackets(case, points.growth_gamma(case))


def bisect_edges(growth_at, inner, lower, upper, xtol=EDGE_XTOL, per_round=3):
    """Both edges of an unstable interval around ``inner`` by bracketing on the sign of a
    measured growth: ``growth_at(list of nu) -> list of growth or None (a failed run)``.

    ``lower`` and ``upper``: start candidates below and above ``inner``, nearest first. The
    first batch runs ``inner`` and every candidate; each side starts from its nearest
    candidate with growth < 0 (``inner`` must grow). Each round then evaluates
    ``per_round`` interior points of both brackets together (one batch, so the runs share
    the cores) and keeps the sub-bracket where the sign changes (the one nearest the stable
    side if it changes more than once). Returns ``(edges, samples, failure)``:
    ``edges = {"lower": nu, "upper": nu}`` interpolated linearly in the final brackets,
    every sample (nu, growth), and a message instead of the edges when ``inner`` does not
    grow, no candidate of a side decays, or a run failed."""
    first = [inner, *lower, *upper]
    got = growth_at(first)
    samples = list(zip(first, got))
    if any(g is None for g in got):
        return None, samples, "a run at a start point failed"
    g_in = got[0]
    if not g_in > 0:
        return None, samples, f"no growth at the inner start nu = {inner:.5g} ({g_in:+.3g} /rev)"
    br = {}
    for side, cands, gs in (("lower", lower, got[1:1 + len(lower)]),
                            ("upper", upper, got[1 + len(lower):])):
        stable = [(nu, g) for nu, g in zip(cands, gs) if g < 0]
        if not stable:
            return None, samples, (f"no {side} start point decays (" + ", ".join(
                f"{g:+.2g} at {nu:.4g}" for nu, g in zip(cands, gs)) + ")")
        out = stable[0]
        br[side] = [out, (inner, g_in)] if side == "lower" else [(inner, g_in), out]
    while any(b[1][0] - b[0][0] > xtol for b in br.values()):
        ask = {k: [b[0][0] + (b[1][0] - b[0][0]) * j / (per_round + 1)
                   for j in range(1, per_round + 1)]
               for k, b in br.items() if b[1][0] - b[0][0] > xtol}
        flat = [nu for v in ask.values() for nu in v]
        got = iter(growth_at(flat))
        for k, nus in ask.items():
            gs = [next(got) for _ in nus]
            samples += list(zip(nus, gs))
            if any(g is None for g in gs):
                return None, samples, f"a run failed while bisecting the {k} edge"
            seq = [br[k][0]] + list(zip(nus, gs)) + [br[k][1]]
            changes = [i for i in range(len(seq) - 1) if (seq[i][1] > 0) != (seq[i + 1][1] > 0)]
            i = changes[0] if k == "lower" else changes[-1]
            br[k] = [seq[i], seq[i + 1]]
    edges = {k: float(a[0] - a[1] * (b[0] - a[0]) / (b[1] - a[1])) for k, (a, b) in br.items()}
    return edges, samples, None


def floquet_edges(model, gamma, inner, lower, upper, xtol=FLOQUET_EDGE_XTOL):
    """Both edges of the unstable interval around ``inner`` as roots of the multibody
    model's own spectral radius (:func:`multibody.floquet.zone_edge`), each bracketed by
    ``inner`` and the nearest candidate of its side that the model finds stable (the
    candidates' multipliers computed together, in parallel). Returns ``(edges,
    evaluations, failure)``: a message instead of the edges when ``inner`` is stable or no
    candidate of a side is."""
    first = [inner, *lower, *upper]
    try:
        maps = mb_floquet.period_maps(model, [(nu, gamma) for nu in first])
    except UjointError as exc:
        return None, 0, f"a multibody Floquet point failed: {exc}"
    rho = [r.spectral_radius for r in maps]
    if not rho[0] > 1.0:
        return None, len(first), (f"{EXUDYN_RIGID} is stable at the inner start nu = "
                                  f"{inner:.5g} (spectral radius {rho[0]:.6f})")
    edges, evals = {}, len(first)
    for side, cands, rs in (("lower", lower, rho[1:1 + len(lower)]),
                            ("upper", upper, rho[1 + len(lower):])):
        stable = [nu for nu, r in zip(cands, rs) if r < 1.0]
        if not stable:
            return None, evals, f"no {side} start point is stable for exudyn-rigid"
        try:
            e = mb_floquet.zone_edge(model, gamma, inner, stable[0], xtol=xtol)
        except UjointError as exc:
            return None, evals, f"the {side} edge's root finding failed: {exc}"
        edges[side], evals = e["nu"], evals + e["evaluations"]
    return edges, evals, None


@check("zone-edge", applies=_edge_applies)
def zone_edge(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Both edges of the principal nu1 zone (straight joint, the growth check's torque)
    found on exudyn-rigid alone, in two independent ways, each starting from the rest
    frequency nu_n1 (inside) and, per side, the nearest of nu_n1 (1 -+ 0.04, 0.08, 0.15,
    0.25) that exudyn-rigid finds stable (outside): placed without the reference.

    1. Roots of its own spectral radius (:func:`floquet_edges`: multipliers from perturbed
       runs of one period, :mod:`multibody.floquet`; Brent's method to 1e-6). Tolerance
       1e-4 in nu.
    2. ``--thorough`` only (a second opinion): bisection on the sign of its measured growth (runs of 8 e-folds of the rate inside
       the zone, 10..40 revolutions, 1e-5 rad start, three points per edge per round), the
       bracket narrowed to 1e-4 and the edge interpolated in it. Tolerance 2e-4 in nu.

    Reference: the monodromy edges of the reduced rigid model (root finding, 1e-7). A run
    that fails, or a start point of the wrong sign, fails the check as a model failure."""
    sc = straight(case)
    gamma = points.growth_gamma(case)
    inner, lower, upper = points.edge_brackets(case, gamma)
    iv = points.zone(case, gamma)
    ref = {"lower": iv["nu_lo"], "upper": iv["nu_hi"]}
    m = make_multibody(EXUDYN_RIGID, about_the_axis(sc))

    # long enough for the sign (8 e-folds of the growth inside), short enough not to outgrow
    # the model's sanity bound from the 1e-5 rad start
    inner_rate = float(floquet(RigidLinear(sc), inner, gamma).growth_per_revolution()[0])
    revs = int(np.clip(8.0 / max(inner_rate, 1e-9), 10, EDGE_REVOLUTIONS))

    def growth_at(nus):
        done = simulate_all([growth_run(m, nu, gamma, revs)
                             for nu in nus], label=f"zone edge {case.name}")
        return [None if isinstance(r, Failed) else growth_of(r)[1].growth_per_revolution
                for r in done]

    f_edges, f_evals, f_failure = floquet_edges(m, gamma, inner, lower, upper)
    verdicts = [V.absolute(f"{k} edge: exudyn-rigid (Floquet root)",
                           None if f_edges is None else f_edges[k], ref[k],
                           FLOQUET_EDGE_TOLERANCE, "rigid monodromy", failure=f_failure)
                for k in ("lower", "upper")]
    edges, samples = None, []
    if thorough:  # the second opinion: the multipliers' roots decide
        edges, samples, failure = bisect_edges(growth_at, inner, lower, upper)
        verdicts += [V.absolute(f"{k} edge: exudyn-rigid (bisection)",
                                None if edges is None else edges[k], ref[k], EDGE_TOLERANCE,
                                "rigid monodromy", failure=failure) for k in ("lower", "upper")]
    res = CheckResult(
        name="zone-edge", case=case.name, models=["rigid monodromy", EXUDYN_RIGID],
        machines={f"{EXUDYN_RIGID} against eq 21": machine(RigidLinear(sc), m, note=AXIS_NOTE,
                                                        equivalent=AXIS_EQUIVALENT)},
        metrics={"monodromy": ref, f"{EXUDYN_RIGID} (Floquet root)": f_edges,
                 f"{EXUDYN_RIGID} (bisection)": edges},
        tolerance=f"{FLOQUET_EDGE_TOLERANCE:g} in nu (Floquet root)" + (
            f", {EDGE_TOLERANCE:g} (bisection of fitted growth)" if thorough else ""),
        verdicts=verdicts,
        details={"gamma": gamma, "start": {"inner": inner, "lower": lower, "upper": upper},
                 "floquet_evaluations": f_evals, "runs": len(samples),
                 "samples": [{"nu": a, "growth_per_revolution": b} for a, b in sorted(samples)]},
        summary=("; ".join(v.describe() for v in verdicts)))
    width = iv["nu_hi"] - iv["nu_lo"]
    ch = paper.name_chart(case, chart(RigidLinear(sc), np.linspace(
        iv["nu_lo"] - 0.6 * width, iv["nu_hi"] + 0.6 * width, 126), np.linspace(0.0, 1.5 * gamma, 61)))
    good = [(a, gamma, b > 0) for a, b in samples if b is not None]
    ax = ch.plot(points=good)
    ax.axhline(gamma, color="k", lw=0.5, ls=":")
    if good:
        ax.plot([], [], "ko", ms=4, label=f"{EXUDYN_RIGID} runs ({len(good)}): dots grew, "
                "open squares decayed")
    for j, k in enumerate(("lower", "upper")):
        first = k == "lower"
        ax.axvline(ref[k], color="C0", lw=0.8, ls="--", label="monodromy edge" if first else None)
        if edges is not None:
            ax.axvline(edges[k], color=colour(verdicts[2 + j].passed), lw=1.2,
                       label=f"{EXUDYN_RIGID} edge (bisection)" if first else None)
        if f_edges is not None:
            ax.plot([f_edges[k]], [gamma], marker="D", ms=7, mfc="none",
                    mec=colour(verdicts[j].passed), ls="none",
                    label=f"{EXUDYN_RIGID} edge (Floquet root)" if first else None)
        band = EDGE_TOLERANCE if thorough else FLOQUET_EDGE_TOLERANCE
        ax.axvspan(ref[k] - band, ref[k] + band, color="C0", alpha=0.15,
                   label=f"tolerance +-{band:g}" if first else None)
    ax.legend(fontsize=7, loc="upper left")
    finish(ax, res, out, "zone_edge")
    return res
