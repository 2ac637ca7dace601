"""Check 3: growth rates in the parametric zones, mode by mode; the beam pair by pair."""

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
    COMPARED_BEAM_THEORY,
    FLEXIBLE_TOL,
    FLOQUET_GROWTH_TOLERANCE,
    failure_of,
    flexible_pair_verdicts,
    growth_of,
    growth_revolutions,
    growth_run,
    growth_verdict,
    mode_verdicts,
    pair_figure,
    pair_name,
    pair_verdict,
)
from comparisons.figures import mark, verdict_panel
from comparisons.machines import AXIS_EQUIVALENT, AXIS_NOTE, about_the_axis, beam_machine, machine
from comparisons.pair_runs import SETTLE, PairRun, measure_all, resolution
from comparisons.points import NotApplicable, straight
from comparisons.runs import Failed, simulate_all
from multibody import floquet as mb_floquet
from multibody import make_model as make_multibody
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.multipliers import multipliers
from reduced_models.stability import floquet
from ujoint.cases import Case
from ujoint.errors import UjointError
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID, FE, FLEXIBLE, RIGID_LINEAR
from ujoint.plotting import save


def _growth_applies(case):
    points.growth_points(case, points.growth_gamma(case))


@check("growth", applies=_growth_applies, long=True)
def growth(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """Growth rates, mode by mode where the models have several.

    Rigid models, multipliers: exudyn-rigid's own Floquet multipliers
    (perturbed runs of one period, :mod:`multibody.floquet`) against the reduced rigid
    model's, mode by mode (:func:`_rigid_mode_verdicts`), tolerance 1e-3 per revolution.

    Rigid models, time responses (``--thorough``; a second, independent measurement):
    Floquet growth rate (e-folds per revolution) against the
    growth measured on time responses (one-period map fitted by least squares,
    :mod:`comparisons.growth`), straight joint (no forcing), 1e-5 rad start, for the reduced
    linear rigid model and exudyn-rigid, at the centres of the case's open first-order
    zones (principal nu1, sum, principal nu2) and at the stable midpoints between them, at
    Gamma = 0.4 gamma_max (the paper's section 6 torque for its machines). Tolerance 5 % of
    the rate in a zone; at stable points every model must decay. Measured agreement: 1e-4 to
    5e-3 (the same linear physics; generalized-alpha's damping is 2e-6).

    Flexible shaft (full suite): exudyn-beam's own multipliers per mode pair
    (:func:`_beam_floquet_rows`: six lateral modes, perturbed runs of one period, forward
    differences; central under ``--thorough``) against the consistent flexible model
    (N = 3, docs/torque.md), pair by pair, in 1/s: at the
    torque flutter point (straight joint, nu = 0.3 nu_n1), in the principal nu1 zone at the
    growth torque (parametric bearing pair and fluttering bending pairs together) and at a
    quarter of it; tolerance 5 %. The paper form of eq 31 is shown beside them: it has no
    bending-pair flutter, and its disagreement with the beam is the finding of
    docs/torque.md. With ``--thorough``, the beam's time responses beside its multipliers
    (16 elements, 4x the default step so that the second bending pair is resolved, every
    step sampled; :mod:`comparisons.pair_runs`: node histories projected on the at-rest
    modes; tolerance 5 % of the reduced rate or the window's resolution, 0.1 / window:
    0.019 /s over 5.3 s, 0.0045 /s over 22 s).

    Where the rigid model does not describe the shaft (its bearing frequencies more than 3 %
    off the flexible shaft's, :mod:`reduced_models.validity`) the points come from the
    flexible model and the check compares the flexible shafts instead
    (:func:`_flexible_growth`). Where no zone is open, the points are the emanation points
    and the verdicts compare decay rates, by magnitude like growth."""
    if not points.rigid_valid(case):
        return _flexible_growth(case, out, quick)
    sc = straight(case)
    gamma = points.growth_gamma(case)
    rigid = RigidLinear(sc)
    pts = points.growth_points(case, gamma)
    models = {RIGID_LINEAR: rigid,
              EXUDYN_RIGID: make_multibody(EXUDYN_RIGID, about_the_axis(sc))}
    machines = {"rigid models": machine(*models.values(), note=AXIS_NOTE,
                                        equivalent=AXIS_EQUIVALENT)}
    metrics, plan, verdicts = {}, [], []
    for pname, nu in pts.items():
        ref_r = float(floquet(rigid, nu, gamma).growth_per_revolution()[0])
        metrics[pname] = {"nu": nu, "gamma": gamma, "floquet rigid": ref_r}
        for label, model in models.items():
            if thorough:  # the second opinion; the multipliers below decide
                plan.append((pname, label, ref_r, growth_run(model, nu, gamma,
                                                              growth_revolutions(ref_r))))
    done = simulate_all([p[3] for p in plan], label=f"growth {case.name}") if plan else []
    for (pname, label, ref, _), res in zip(plan, done):
        r, g = growth_of(res)
        metrics[pname][label] = g.growth_per_revolution if r is not None else None
        metric = f"{pname}, nu = {metrics[pname]['nu']:.5g}: {label}"
        verdicts.append(growth_verdict(metric, g.growth_per_revolution, ref, 0.05,
                                       failure_of(res)))
    modal = _rigid_mode_verdicts(case, sc, gamma, pts, metrics, models[EXUDYN_RIGID])
    verdicts += modal
    pairs = {}
    if not quick:
        bc, note = beam_machine(sc)
        pairs = _beam_pairs(case, bc, gamma, fits=thorough)
        found = pairs.pop("_machine")
        if note:
            found["note"] = f"{note}; {found['note']}"
        machines["beam pairs"] = found
        verdicts += [row["verdict"] for row in pairs.values() if row.get("verdict") is not None]
    res = CheckResult(
        name="growth", case=case.name, models=["floquet"] + list(models)
        + ([f"{FLEXIBLE} (consistent)", EXUDYN_BEAM] if pairs else []),
        metrics={**metrics, **({"beam pairs (1/s)": pairs} if pairs else {})},
        tolerance="5 % of the Floquet rate or 1e-3 per revolution; beam pairs (its own "
                  "multipliers): 5 % of the larger of the rate and the pair's rate without "
                  "torque, or the multipliers' error; the time-response fits beside",
        verdicts=verdicts,
        details={"gamma": gamma}, machines=machines)
    failed = [v.metric for v in verdicts if v.counts and not v.passed]
    res.summary = "all models agree" if res.passed else "disagreements: " + "; ".join(failed)
    res.figure = _growth_figure(case, out, gamma, [v for v in verdicts if v.unit == "/rev"],
                                pairs, res.passed)
    for row in pairs.values():  # the verdicts are in res.verdicts; the rows keep the numbers
        row.pop("verdict", None)
    return res

def _flexible_growth(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The growth check on a shaft the rigid model does not describe: at the growth points of
    the flexible model (4 terms; zone centres or, where none is open, emanation points), the
    multipliers of the FE shaft (converged modes) and of exudyn-beam (32 elements, six
    lateral modes, perturbed runs of one period) against the flexible model's, pair by pair
    (:func:`comparisons.checks.common.flexible_pair_verdicts`). Quick: the first point."""
    sc = straight(case)
    gamma = points.growth_gamma(case)
    pts = points.growth_points(case, gamma)
    if quick:
        pts = dict(list(pts.items())[:1])
    verdicts, metrics, machines = flexible_pair_verdicts(sc, pts, gamma, BEAM_ELEMENTS,
                                                         BEAM_FLOQUET_MODES)
    res = CheckResult(
        name="growth", case=case.name, models=[FLEXIBLE, FE, EXUDYN_BEAM],
        metrics=metrics, tolerance=f"{100 * FLEXIBLE_TOL:g} % per pair (or the multipliers' "
        "error estimate)", verdicts=verdicts, machines=machines,
        details={"gamma": gamma, "rigid model": points.rigid_reason(case)})
    res.summary = (f"the rigid model does not describe this shaft ({points.rigid_reason(case)}); "
                   "the flexible shafts compared pair by pair: "
                   + ("all agree" if res.passed else "disagreements: " + "; ".join(
                       v.metric for v in verdicts if not v.passed)))
    res.figure = pair_figure(case, out, "growth", verdicts, res.passed,
                             f"{FLEXIBLE} shafts pair by pair against the flexible model, "
                             f"Gamma = {gamma:.3g}")
    return res


def _rigid_mode_verdicts(case, sc, gamma, pts, metrics, model) -> list:
    """exudyn-rigid's own multipliers (:func:`multibody.floquet.period_map`) against the
    reduced rigid model's, mode by mode (:func:`mode_verdicts`), tolerance 1e-3 per
    revolution (absolute). A Floquet point that fails is a model failure of its rows."""
    rigid = RigidLinear(sc)
    rest = points.rest_frequencies(sc)
    try:
        mb = mb_floquet.period_maps(model, [(nu, gamma) for nu in pts.values()])
        failure = None
    except UjointError as exc:
        mb, failure = [None] * len(pts), f"{EXUDYN_RIGID} Floquet failed: {exc}"
    out = []
    for (pname, nu), r in zip(pts.items(), mb):
        ref = multipliers(rigid, nu, gamma)
        vs = mode_verdicts(f"{pname}, nu = {nu:.5g}", r, ref, FLOQUET_GROWTH_TOLERANCE,
                           f"{EXUDYN_RIGID} Floquet", "Floquet rigid", failure)
        rows = metrics[pname].setdefault("per mode (Floquet, /rev)", {})
        for k, v in enumerate(vs):
            key = (f"mode {k + 1} (nu_n {rest[k]:.4g})"
                   if v.metric.rsplit(", ", 1)[1].startswith("mode")
                   else f"rank {k + 1} (modes mixed)")
            rows[key] = {"floquet rigid": v.reference, EXUDYN_RIGID: v.value,
                         "error_estimate": None if r is None else r.error_estimate}
        out += vs
    return out


def _beam_pairs(case: Case, sc: Case, gamma: float, fits: bool = True) -> dict:
    """Rows ``"<point>, <pair>"``: reduced (consistent, paper form) and beam rates, verdict:
    the beam's own multipliers per pair (:func:`_beam_floquet_rows`) and, with ``fits``
    (``--thorough``), its time-response fits beside them.

    The fits: two runs per point. The bending pairs: a velocity kick along their at-rest shapes (no
    tilt, so the bearing pair stays small), fitted by their modal energy over 5.3 s after the
    ramp where they grow fast, over 22 s where they are slow (a window of several beat
    periods of the pair's x / y split, 5.5 s for the first pair). The bearing pair: a rigid
    tilt (no kick), its one-period map fitted on its filtered modal coordinates over at
    least 16 coefficient periods. Where the bending pairs, started by the tilt at about 1e-2
    of it, would outgrow the bearing pair by more than e^9 over that window (the band filter
    rejects ~1e-4), the bearing pair is not measured and its row says so."""
    flex = FlexibleLinear(sc, 3)
    flex_paper = FlexibleLinear(sc.with_idealization(torque_form="paper", load="follower",
                                                     load_law="driving-torque"), 3)
    nu1 = points.rest_frequencies(sc)[0]
    pts = [("torque flutter", 0.3 * nu1, gamma)]
    for g, tag in ((gamma, "principal nu1"), (0.25 * gamma, f"principal nu1, Gamma {0.25 * gamma:.3g}")):
        try:
            z = points.zone(case, g)
        except NotApplicable:
            continue
        pts.append((tag, 0.5 * (z["nu_lo"] + z["nu_hi"]), g))
    beam = make_multibody(EXUDYN_BEAM, about_the_axis(sc), elements=BEAM_ELEMENTS,
                          beam_theory=COMPARED_BEAM_THEORY)
    # the paper form is shown beside, not compared
    found = machine(flex, beam, equivalent=AXIS_EQUIVALENT, note=AXIS_NOTE.replace(
        EXUDYN_RIGID, EXUDYN_BEAM))
    ramp = PairRun.ramp_seconds + SETTLE  # the runs' default ramp and settling time

    reduced = {p: (multipliers(flex, nu, g), multipliers(flex_paper, nu, g)) for p, nu, g in pts}
    # each pair's rate without torque at the point's speed: the scale of its tolerance
    untorqued = {p: multipliers(flex, nu, 0.0) for p, nu, _ in pts}
    plan, skipped = [], {}
    for pname, nu, g in pts if fits else ():
        cons = reduced[pname][0]
        fastest = max(cons.of_pair(k) for k in (1, 2))
        slow = max(abs(cons.of_pair(k)) for k in (1, 2)) < 0.5
        plan.append((pname, PairRun(beam, nu, g, seconds=25.0 if slow else 8.0, tilt=0.0,
                                    kick=1e-8, pairs=(1, 2), split=())))
        window = max(5.3, 16 * np.pi / (nu * case.omega0))
        bearing = cons.of_pair(0)
        if (fastest - bearing) * window > 9.0:
            skipped[pname] = (f"not measurable: the bending pairs ({fastest:.3g} /s) outgrow the "
                              f"bearing pair ({bearing:.3g} /s) by e^{(fastest - bearing) * window:.0f}"
                              f" over the {window:.1f} s its period map needs")
        else:
            plan.append((pname, PairRun(beam, nu, g, seconds=ramp + window, tilt=1e-6, kick=0.0,
                                        pairs=(0,), split=(0,))))
    measured = measure_all([pr for _, pr in plan], label=f"beam pairs {case.name}") if plan else []
    rows = {}
    for (pname, pr), res in zip(plan, measured):
        cons, paper_form = reduced[pname]
        for order in pr.pairs:
            ref = cons.of_pair(order)
            row = {"nu": pr.nu, "gamma": pr.gamma, "consistent": ref,
                   "paper form": paper_form.of_pair(order),
                   "method": "period map" if order in pr.split else "modal energy fit"}
            failure = None
            if isinstance(res, Failed):
                failure = f"beam run failed: {res.message}"
                row.update(beam=None, note=failure)
                meas, off = None, False
            elif order in pr.split:
                m = res[(order, "map")]
                meas, off = m["rate_per_s"], False
                row.update(beam=meas, fit_residual=m["residual"])
            else:
                m = res[order]
                meas, off = m.rate_per_s, m.roundoff
                row.update(beam=meas, r2=m.r2, roundoff=off)
                if off:
                    failure = "the pair never left round-off"
            if not isinstance(res, Failed):
                row["integrator_share"] = res["integrator"]["largest_share"]
            tol, ok = pair_verdict(ref, meas, resolution(pr), off,
                                   untorqued[pname].of_pair(order))
            key = f"{pname}, {pair_name(order)}"
            row["tolerance"], row["pass"] = tol, ok
            row["verdict"] = V.absolute(f"{key}: exudyn-beam", meas, ref, tol,
                                        f"{FLEXIBLE} (consistent)", unit="/s", failure=failure)
            rows[key] = row
    floquet_rows = _beam_floquet_rows(beam, pts, reduced, untorqued,
                                      "central" if fits else "forward")
    _fits_beside(rows, floquet_rows)
    rows.update(floquet_rows)
    rows["_machine"] = found
    for pname, why in skipped.items():
        cons, paper_form = reduced[pname]
        rows[f"{pname}, {pair_name(0)}"] = {
            "consistent": cons.of_pair(0), "paper form": paper_form.of_pair(0), "beam": None,
            "tolerance": None, "note": why, "pass": None}
    return rows




def _fits_beside(fit_rows: dict, floquet_rows: dict):
    """The time-response fits are measurements of the beam's rates; where the beam's own
    multipliers exist they are the beam's value, and each fit is set beside them (not
    counted). A fit that disagrees with the multipliers beyond the tolerance is a failure of
    the fit (at the automotive tube's zone I the bearing pair's fit read 5.50 /s against
    its multipliers' 1.822 and the flexible model's 1.823), and its row says so."""
    for key, row in fit_rows.items():
        fl = floquet_rows.get(f"{key} (Floquet)")
        v = row.get("verdict")
        if v is None or fl is None or fl["beam"] is None or not math.isfinite(fl["beam"]):
            continue
        off = v.value is not None and math.isfinite(v.value) and abs(v.value - fl["beam"]) > (
            row["tolerance"])
        note = ("beside: the fit disagrees with the beam's own multipliers "
                f"({fl['beam']:.4g} /s), a measurement failure of the fit" if off
                else "beside: the beam's own multipliers are its value")
        row["verdict"] = dataclasses.replace(v, beside=True, metric=f"{v.metric} ({note})")
        row["fit_vs_multipliers"] = "disagrees" if off else "agrees"


def _beam_floquet_rows(beam, pts, reduced, untorqued, differences) -> dict:
    """The beam's own multipliers per pair (:func:`multibody.floquet.period_map`, six
    at-rest lateral modes; ``differences``: forward in the main job, 15 or 17 runs a point
    instead of 25, central under ``--thorough``) against the consistent flexible model's, at
    the same points as the time-response rows: tolerance 5 % of the larger of the reduced rate and the pair's
    rate without torque (``untorqued``), or the Floquet estimate's own error (converted to
    1/s), whichever is larger."""
    try:
        maps = mb_floquet.period_maps(beam, [(nu, g) for _, nu, g in pts],
                                      n_modes=BEAM_FLOQUET_MODES, differences=differences)
        failure = None
    except UjointError as exc:
        maps, failure = [None] * len(pts), f"{EXUDYN_BEAM} Floquet failed: {exc}"
    rows = {}
    for (pname, nu, g), r in zip(pts, maps):
        cons, paper_form = reduced[pname]
        per_s = nu * beam.case.omega0 / math.pi  # d(growth per second) / d(ln rho)
        floor = 0.0 if r is None else r.error_estimate / r.spectral_radius * per_s
        for order in range(BEAM_FLOQUET_MODES // 2):
            ref = cons.of_pair(order)
            meas = None if r is None else r.of_pair(order)
            tol, ok = pair_verdict(ref, meas, floor, scale=untorqued[pname].of_pair(order))
            key = f"{pname}, {pair_name(order)} (Floquet)"
            rows[key] = {"nu": nu, "gamma": g, "consistent": ref,
                         "paper form": paper_form.of_pair(order), "beam": meas,
                         "method": f"Floquet (perturbed runs of one period, {differences} "
                                   "differences)",
                         "outside": None if r is None else r.settings["outside"],
                         "integrator_share": None if r is None else
                         r.settings["integrator"]["largest_share"],
                         "tolerance": tol, "pass": ok,
                         "verdict": V.absolute(f"{pname}, {pair_name(order)}: exudyn-beam "
                                               "Floquet", meas, ref, tol,
                                               f"{FLEXIBLE} (consistent)", unit="/s",
                                               failure=failure)}
    return rows

def _growth_figure(case, out, gamma, rigid_verdicts, pairs, passed):
    """Every verdict of the check: the rigid models' rates against Floquet per point, and
    (full suite) the beam's rates per pair against the consistent model, with the paper
    form's and the unmeasured rows marked."""
    import matplotlib.pyplot as plt

    nrow = 2 if pairs else 1
    columns = max(len(rigid_verdicts), len(pairs))  # wide enough for the tick labels
    fig, axes = plt.subplots(nrow, 1, figsize=(max(10.0, 0.6 * columns), 4.6 * nrow),
                             squeeze=False)
    verdict_panel(axes[0, 0], rigid_verdicts, "growth per revolution",
                   f"{case.name}: rigid models against Floquet, Gamma = {gamma:.3g}")
    if pairs:
        ax = axes[1, 0]
        keys = list(pairs)
        verdict_panel(ax, [pairs[k]["verdict"] for k in keys if pairs[k].get("verdict")],
                       "growth per second (1/s)",
                       f"{case.name}: beam pairs against the consistent flexible model")
        measured = [k for k in keys if pairs[k].get("verdict")]
        ax.plot(range(len(measured)), [pairs[k]["paper form"] for k in measured], "x",
                color="0.4", ms=7, label=f"{FLEXIBLE}, paper form (not a reference)")
        skipped = [k for k in keys if not pairs[k].get("verdict")]
        if skipped:
            ax.text(0.01, 0.02, "not measured (see the report): " + "; ".join(skipped),
                    transform=ax.transAxes, fontsize=6.5, color="0.35", wrap=True)
        ax.legend(fontsize=7)
    mark(axes[0, 0], passed)
    fig.tight_layout()
    name = f"growth_{case.name}.png"
    save(axes[0, 0], out / name)
    return name
