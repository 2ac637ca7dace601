"""The cross-validation suite: named checks that run independent models side by side.

Each check runs two or more models (reduced: ``reduced_models``; multibody:
``multibody``), computes one metric per model, compares the models with a stated
tolerance and with the paper where the paper has a number, and draws a figure. A check's
``passed`` is the cross-model verdict at its tolerance; its agreement with the paper is
reported separately (``paper_agrees``) because several of the paper's numbers are known to
be off for reasons documented in the README (the E I item, eq 6, Fig 15). ``quick`` runs a
CI-sized subset (rigid models only where the beam is slow).

``ujoint validate [--quick] [--case C ...] [--only NAME ...] --out DIR`` runs
:func:`run_suite`; results are written after every check (atomically), so a killed run
keeps what it had finished.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from multibody import make_model as make_multibody
from multibody.frequencies import natural_frequencies as multibody_frequencies
from multibody.simulate import default_settings
from multibody.simulate import simulate as simulate_multibody
from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.kinematics import p2_exact, p2_paper, p2_second_order
from reduced_models.multipliers import multipliers
from reduced_models.stability import chart, floquet, zones
from ujoint import sweep
from ujoint.cases import Case
from ujoint.errors import InputError, SolverError, UjointError
from ujoint.plotting import _axes, plot_response, save

from . import paper
from .growth import MeasuredGrowth, envelope, linear_growth_r2, measured_growth
from .pair_runs import SETTLE, PairRun, measure_all, resolution
from .reproduce import atomic_write
from .runs import Failed, Run, simulate_all


@dataclass
class CheckResult:
    name: str
    case: str
    models: list
    metrics: dict  # model label -> value (or dict of values)
    tolerance: str
    passed: bool
    paper: object = None
    paper_agrees: bool | None = None
    figure: str | None = None
    summary: str = ""
    details: dict = field(default_factory=dict)
    seconds: float = 0.0
    work: dict = field(default_factory=dict)  # the check's sweeps: chunks, from cache, backend


CHECKS: dict = {}


def check(name, cases=("laboratory",)):
    """Register a check for the named cases (``None``: any case)."""
    def deco(fn):
        CHECKS[name] = (fn, cases)
        return fn
    return deco


def _rel(a, b):
    return abs(a - b) / abs(b)


def _straight(case: Case) -> Case:
    return case.replace(alpha0=0.0, delta0=0.0)


# ---- 1. natural frequencies ---------------------------------------------------------------
@check("frequencies", cases=("laboratory", "automotive"))
def frequencies(case: Case, out: Path, quick: bool) -> CheckResult:
    """nu_n at rest: reduced rigid, reduced flexible N = 1..4, exudyn-rigid, exudyn-beam
    (64 elements, +0.035 % mesh error) against each other and the paper. Tolerance 1 %.

    Pairs compared: rigid-like modes of reduced rigid and exudyn-rigid (same physics;
    measured <= 1e-4), of reduced flexible N = 4 and the beam; bending modes of flexible
    N = 4 and the beam in its Rayleigh limit (the reduced model is a Rayleigh beam; its
    printed rotary form is 0.6 % above the weak form for the automotive tube, inside 1 %).
    The shear-deformable (Timoshenko) beam is reported but not compared: shear, absent from
    the paper's models, lowers the automotive bending pair a further 1.2 %."""
    m = {"rigid": natural_frequencies(RigidLinear(case)).nu_n[:2].tolist()}
    for n in (1, 2, 3, 4):
        m[f"flexible N={n}"] = natural_frequencies(FlexibleLinear(case, n)).nu_n[:4].tolist()
    m["exudyn-rigid"] = multibody_frequencies(make_multibody("exudyn-rigid", case)).nu_n[:2].tolist()
    for theory in ("rayleigh", "timoshenko"):
        r = multibody_frequencies(make_multibody("exudyn-beam", case, elements=64,
                                                 beam_theory=theory), n_modes=4)
        m[f"exudyn-beam {theory}"] = r.nu_n.tolist()
    pairs = [("rigid", "exudyn-rigid", 2), ("flexible N=4", "exudyn-beam rayleigh", 4)]
    dev = {f"{a} vs {b}": max(_rel(m[b][i], m[a][i]) for i in range(k)) for a, b, k in pairs}
    passed = all(d <= 0.01 for d in dev.values())
    ref = paper.NATURAL_FREQUENCIES.get(case.name)
    paper_dev = None
    if ref:
        paper_dev = {k: [100 * (v[i] / ref[i] - 1) for i in range(len(v))] for k, v in m.items()}
    ax = _axes(None, figsize=(7.5, 3.8))
    for j, (k, v) in enumerate(m.items()):
        base = ref if ref else m["flexible N=4"]
        ax.plot(range(1, len(v) + 1), [100 * (x / base[i] - 1) for i, x in enumerate(v)], "o-",
                ms=4, lw=0.8, label=k, color=f"C{j % 10}")
    ax.axhspan(-1, 1, color="0.9", zorder=0)
    ax.set_xticks([1, 2, 3, 4])
    ax.set_xlabel("mode")
    ax.set_ylabel("deviation from the paper (%)" if ref else "deviation from flexible N=4 (%)")
    ax.set_title(f"{case.name}: natural frequencies at rest (band: 1 %)", fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    fig = f"frequencies_{case.name}.png"
    save(ax, out / fig)
    agrees = None if not ref else all(abs(x) <= 1.0 for x in paper_dev["exudyn-rigid"] + paper_dev["flexible N=4"])
    return CheckResult(
        name="frequencies", case=case.name, models=list(m), metrics=m, tolerance="1 % between "
        "models (rigid-like and bending pairs)", passed=passed, paper=list(ref) if ref else None,
        paper_agrees=agrees, figure=fig, details={"deviation": dev, "paper_deviation_pct": paper_dev},
        summary=(f"largest model-model deviation {100 * max(dev.values()):.3f} %. "
                 + ("Against the paper: " + ", ".join(f"{k} {max(abs(x) for x in v):.2f} %"
                                                      for k, v in paper_dev.items()) + "." if ref else "")))


# ---- 2. cardan kinematics -------------------------------------------------------------------
@check("kinematics")
def kinematics(case: Case, out: Path, quick: bool) -> CheckResult:
    """Exudyn driven spin (unloaded, 1024 steps per revolution, tight Newton) against the
    exact Hooke ratio (tolerance 2e-6: the generalized-alpha velocity error is 4.6e-7).
    Laboratory only: the automotive tube's polar inertia (eta = 4.6e-3, 100x the rod's)
    needs a torque to follow the spin fluctuation, which tilts the shaft on its soft
    bearing and moves the spin 2.9e-5 off the ratio of the undeflected joint (physics, not
    error). The check also compares
    against the corrected second-order ratio (its truncation, O(angle^4), must match the
    closed-form difference to 2e-6) and against eq 6 as printed (reported: its error is the
    constant (alpha0^2 + delta0^2)/2, the erratum)."""
    m = make_multibody("exudyn-rigid", case)
    st = default_settings(m, steps_per_rev=1024, newton_rtol=1e-10, newton_atol=1e-12)
    r = simulate_multibody(m, 0.067, 0.0, 2, settings=st)
    a0, d0, tau, spin = case.alpha0, case.delta0, r.tau, r.outputs["spin"]
    e_exact = float(np.max(np.abs(spin - p2_exact(tau, a0, d0))))
    e_so = float(np.max(np.abs(spin - p2_second_order(tau, a0, d0))))
    trunc = float(np.max(np.abs(p2_exact(tau, a0, d0) - p2_second_order(tau, a0, d0))))
    e6 = float(np.max(np.abs(spin - p2_paper(tau, a0, d0))))
    passed = e_exact <= 2e-6 and abs(e_so - trunc) <= 2e-6
    ax = _axes(None)
    rev = r.revolutions
    ax.plot(rev, spin, "k-", lw=2.0, alpha=0.4, label="exudyn-rigid")
    ax.plot(rev, p2_exact(tau, a0, d0), "C0--", lw=1, label="exact Hooke ratio")
    ax.plot(rev, p2_paper(tau, a0, d0), "C3:", lw=1.2, label="eq 6 as printed")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("driven spin / driving speed")
    ax.set_title(f"{case.name}: driven spin, joint {math.degrees(a0):g}/{math.degrees(d0):g} deg"
                 f" (errors: exact {e_exact:.1e}, eq 6 {e6:.1e})", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig = f"kinematics_{case.name}.png"
    save(ax, out / fig)
    metrics = {"exudyn vs exact": e_exact, "exudyn vs second order": e_so,
               "second-order truncation (closed form)": trunc, "exudyn vs eq 6 printed": e6,
               "eq 6 mean offset (alpha0^2 + delta0^2)/2": 0.5 * (a0**2 + d0**2)}
    return CheckResult(
        name="kinematics", case=case.name, models=["exudyn-rigid", "closed forms"], metrics=metrics,
        tolerance="2e-6 (exact); truncation matched to 2e-6", passed=passed, figure=fig,
        summary=(f"spin error against the exact ratio {e_exact:.1e}; against eq 6 as printed "
                 f"{e6:.2e}, equal to its mean offset {0.5 * (a0**2 + d0**2):.2e} (erratum)."))


# ---- 3. growth rates in parametric zones ----------------------------------------------------
GROWTH_GAMMA = 0.0008
PERTURBATION = 1e-5  # rad: small-amplitude regime (growth factors <= 1e4 keep it < 0.1 rad)


def _zone_points(case: Case):
    """Centres of zones I, II, III of the straight-joint rigid model at GROWTH_GAMMA, and
    two stable points between them."""
    z = zones(RigidLinear(case), GROWTH_GAMMA, 0.015, 0.15)
    pts = {}
    for iv in z.intervals:
        if iv["paper_name"] in ("I", "II", "III"):
            pts[f"zone {iv['paper_name']}"] = 0.5 * (iv["nu_lo"] + iv["nu_hi"])
    byname = {iv["paper_name"]: iv for iv in z.intervals}
    if "I" in byname and "III" in byname:
        pts["stable I-III"] = 0.5 * (byname["I"]["nu_hi"] + byname["III"]["nu_lo"])
    if "III" in byname and "II" in byname:
        pts["stable III-II"] = 0.5 * (byname["III"]["nu_hi"] + byname["II"]["nu_lo"])
    return pts


def _growth_run(label, model, nu, gamma, revolutions) -> Run:
    """A run from the small 1e-5 rad start; multibody runs that outgrow their sanity bound
    are reported, not fatal."""
    a = PERTURBATION
    if label == "rigid-linear":
        return Run(model, nu, gamma, revolutions, (a, a, 0.0, 0.0))
    if label.startswith("flexible"):
        x0 = np.zeros(2 * model.n_dof)
        x0[0], x0[model.terms] = a, -a
        return Run(model, nu, gamma, revolutions, tuple(x0))
    return Run(model, nu, gamma, revolutions, (a, a), allow_failure=True)


def _growth_of(r, names=("U@1", "V@1")):
    """(response or None, measured growth) of a finished run."""
    if isinstance(r, Failed):  # grew out of the model's sanity bounds: report, go on
        return None, MeasuredGrowth(math.inf, math.inf, 0, math.nan, note=r.message)
    return r, measured_growth(r, names)


@check("growth")
def growth(case: Case, out: Path, quick: bool) -> CheckResult:
    """Growth rates, mode by mode where the models have several.

    Rigid models (quick and full): Floquet growth rate (e-folds per revolution) against the
    growth measured on time responses (one-period map fitted by least squares,
    :mod:`comparisons.growth`), straight joint (no forcing), 1e-5 rad start, for the reduced
    linear rigid model and exudyn-rigid, in zones I, II, III and at two stable points at
    Gamma = 0.0008. Tolerance 5 % of the rate in a zone; at stable points every model must
    decay. Measured agreement: 1e-4 to 5e-3 (the same linear physics; generalized-alpha's
    damping is 2e-6).

    Flexible shaft (full suite): exudyn-beam (16 elements, 4x the default step so that the
    second bending pair is resolved, every step sampled) measured per mode pair
    (:mod:`comparisons.pair_runs`: node histories projected on the at-rest modes) against the
    consistent flexible model (N = 3, docs/torque.md), pair by pair, in 1/s: at the torque
    flutter point (straight joint, nu = 0.3 nu_n1, Gamma = 0.0008), in zone I at
    Gamma = 0.0008 (parametric bearing pair and fluttering bending pairs together) and in zone
    I at Gamma = 0.0002. Tolerance 5 % of the reduced rate or the window's resolution
    (0.1 / window: 0.019 /s over 5.3 s, 0.0045 /s over 22 s),
    whichever is larger; a beam run that fails fails its
    rows. The paper form of eq 31 is shown beside them: it has no bending-pair flutter, and
    its disagreement with the beam is the finding of docs/torque.md, not a tolerance."""
    sc = _straight(case)
    rigid = RigidLinear(sc)
    points = [(k, nu, GROWTH_GAMMA) for k, nu in _zone_points(sc).items()]
    models = {"rigid-linear": rigid, "exudyn-rigid": make_multibody("exudyn-rigid", sc)}
    metrics, verdicts, runs, plan = {}, {}, {}, []
    for pname, nu, gam in points:
        ref_r = float(floquet(rigid, nu, gam).growth_per_revolution()[0])
        metrics[pname] = {"nu": nu, "gamma": gam, "floquet rigid": ref_r}
        for label, model in models.items():
            # about 6 e-folds of the expected growth (the fitted map needs the unstable
            # mode to dominate), within 20..80 revolutions; 40 at stable points
            revs = int(np.clip(6.0 / ref_r, 20, 80)) if ref_r > 0 else 40
            plan.append((pname, label, ref_r, _growth_run(label, model, nu, gam, revs)))
    done = simulate_all([p[3] for p in plan], label=f"growth {case.name}")
    for (pname, label, ref, _), res in zip(plan, done):
        r, g = _growth_of(res)
        metrics[pname][label] = g.growth_per_revolution
        if r is None:  # a run that failed is a failure, never an agreement
            verdicts[f"{pname} {label}"] = False
        elif ref > 0:
            verdicts[f"{pname} {label}"] = _rel(g.growth_per_revolution, ref) <= 0.05
        else:
            verdicts[f"{pname} {label}"] = g.growth_per_revolution < 0.0
        if pname == "zone I" and r is not None:
            runs[label] = r
    pairs = {}
    if not quick:
        pairs = _beam_pairs(case, sc)
        for key, row in pairs.items():
            if row["pass"] is not None:  # None: not measurable, said in the row
                verdicts[key] = row["pass"]
    passed = all(verdicts.values())
    fig = _growth_figure(case, out, runs, metrics, pairs)
    failed = [k for k, v in verdicts.items() if not v]
    return CheckResult(
        name="growth", case=case.name, models=["floquet"] + list(models)
        + (["flexible (consistent)", "exudyn-beam"] if pairs else []),
        metrics={**metrics, **({"beam pairs (1/s)": pairs} if pairs else {})},
        tolerance="5 % of the Floquet rate in zones; decay at stable points; beam pairs: 5 % "
                  "or the window's resolution", passed=passed,
        figure=fig, details={"verdicts": verdicts},
        summary=("all models agree" if passed else "disagreements: " + ", ".join(failed)))


def _beam_pairs(case: Case, sc: Case) -> dict:
    """Rows ``"<point>, <pair>"``: reduced (consistent, paper form) and beam rates, verdict.

    Two runs per point. The bending pairs: a velocity kick along their at-rest shapes (no
    tilt, so the bearing pair stays small), fitted by their modal energy over 5.3 s after the
    ramp where they grow fast, over 22 s where they are slow (a window of several beat
    periods of the pair's x / y split, 5.5 s for the first pair). The bearing pair: a rigid
    tilt (no kick), its one-period map fitted on its filtered modal coordinates over at
    least 16 coefficient periods. Where the bending pairs, started by the tilt at about 1e-2
    of it, would outgrow the bearing pair by more than e^9 over that window (the band filter
    rejects ~1e-4), the bearing pair is not measured and its row says so."""
    flex = FlexibleLinear(sc, 3)
    flex_paper = FlexibleLinear(sc, 3, torque_form="paper")
    nu1 = natural_frequencies(RigidLinear(sc)).nu_n[0]
    zone = _zone_one(sc, GROWTH_GAMMA)
    zone02 = _zone_one(sc, 0.0002)
    pts = [("torque flutter", 0.3 * nu1, GROWTH_GAMMA),
           ("zone I", 0.5 * (zone["nu_lo"] + zone["nu_hi"]), GROWTH_GAMMA),
           ("zone I, Gamma 0.0002", 0.5 * (zone02["nu_lo"] + zone02["nu_hi"]), 0.0002)]
    beam = make_multibody("exudyn-beam", sc, elements=16)
    ramp = PairRun.ramp_seconds + SETTLE  # the runs' default ramp and settling time

    reduced = {p: (multipliers(flex, nu, g), multipliers(flex_paper, nu, g)) for p, nu, g in pts}
    plan, skipped = [], {}
    for pname, nu, g in pts:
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
    measured = measure_all([pr for _, pr in plan], label=f"beam pairs {case.name}")
    rows = {}
    for (pname, pr), res in zip(plan, measured):
        cons, paper_form = reduced[pname]
        for order in pr.pairs:
            ref = cons.of_pair(order)
            row = {"nu": pr.nu, "gamma": pr.gamma, "consistent": ref,
                   "paper form": paper_form.of_pair(order),
                   "method": "period map" if order in pr.split else "modal energy fit"}
            if isinstance(res, Failed):
                row.update(beam=None, note=f"beam run failed: {res.message}")
                meas, off = None, False
            elif order in pr.split:
                m = res[(order, "map")]
                meas, off = m["rate_per_s"], False
                row.update(beam=meas, fit_residual=m["residual"])
            else:
                m = res[order]
                meas, off = m.rate_per_s, m.roundoff
                row.update(beam=meas, r2=m.r2, roundoff=off)
            row["tolerance"], row["pass"] = pair_verdict(ref, meas, resolution(pr), off)
            rows[f"{pname}, {_pair_name(order)}"] = row
    for pname, why in skipped.items():
        cons, paper_form = reduced[pname]
        rows[f"{pname}, {_pair_name(0)}"] = {
            "consistent": cons.of_pair(0), "paper form": paper_form.of_pair(0), "beam": None,
            "tolerance": None, "note": why, "pass": None}
    return rows


def pair_verdict(reference: float, measured, floor: float, roundoff: bool = False):
    """(tolerance, passed) of one beam pair against the reduced rate: 5 % of the reference
    or the measurement's resolution ``floor``, whichever is larger; a measurement that is
    missing (a failed run), not finite, or never left round-off fails."""
    tol = max(0.05 * abs(reference), floor)
    ok = (measured is not None and math.isfinite(measured) and not roundoff
          and abs(measured - reference) <= tol)
    return tol, bool(ok)


def _pair_name(order):
    return "bearing pair" if order == 0 else f"bending pair {order}"


def _growth_figure(case, out, runs, metrics, pairs):
    """Zone I envelopes of the rigid models and, when measured, the beam's rates per pair
    against the consistent and the paper-form reduced model, tolerance bars, pass / fail."""
    import matplotlib.pyplot as plt

    ncol = 2 if pairs else 1
    fig, axes = plt.subplots(1, ncol, figsize=(7.0 * ncol, 4.2), squeeze=False)
    ax = axes[0, 0]
    for j, (label, r) in enumerate(runs.items()):
        rev, env = envelope(r)
        ax.semilogy(rev, env * 1e3, "-" if j == 0 else "--", lw=1.2, color=f"C{j}", label=label)
    if "rigid-linear" in runs:
        rev, env = envelope(runs["rigid-linear"])
        g0 = metrics["zone I"]["floquet rigid"]
        ax.semilogy(rev, env[-2] * 1e3 * np.exp(g0 * (rev - rev[-2])), "k:", lw=1.0,
                    label=f"Floquet rigid {g0:.4f}/rev (slope)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("bearing-end displacement (mm)")
    ax.set_title(f"{case.name}: rigid models, zone I, Gamma = {GROWTH_GAMMA}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    if pairs:
        ax = axes[0, 1]
        keys = list(pairs)
        x = np.arange(len(keys))
        ref = np.array([pairs[k]["consistent"] for k in keys])
        tol = np.array([pairs[k]["tolerance"] or 0.0 for k in keys])
        ax.errorbar(x - 0.15, ref, yerr=tol, fmt="o", color="C0", ms=5, capsize=3,
                    label="flexible, consistent (tolerance bar)")
        ax.plot(x, [pairs[k]["paper form"] for k in keys], "x", color="0.4", ms=7,
                label="flexible, paper form")
        for i, k in enumerate(keys):
            b = pairs[k].get("beam")
            if b is None:
                ax.annotate("not measured", (i, ref[i]), fontsize=6, xytext=(4, -9),
                            textcoords="offset points", color="0.4")
            else:
                ok = pairs[k]["pass"]
                ax.plot(i + 0.15, b, "s", color="C2" if ok else "C3", ms=6, mfc="none", mew=1.6,
                        label=None)
                ax.annotate("pass" if ok else "FAIL", (i + 0.15, b), fontsize=6,
                            xytext=(4, 3), textcoords="offset points")
        ax.plot([], [], "s", color="C2", mfc="none", label="exudyn-beam (green pass, red fail)")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xticks(x)
        ax.set_xticklabels([k.replace(", ", "\n") for k in keys], fontsize=6, rotation=0)
        ax.set_ylabel("growth per second (1/s)")
        ax.set_title(f"{case.name}: beam pairs against the reduced flexible model", fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    name = f"growth_{case.name}.png"
    save(axes[0, 0], out / name)
    return name


def _zone_one(case: Case, gamma: float) -> dict:
    """Zone I of the rigid model at ``gamma`` (its interval from :func:`zones`)."""
    z = zones(RigidLinear(case), gamma, 0.05, 0.08)
    return next(i for i in z.intervals if i["paper_name"] == "I")


# ---- 4. a zone edge from simulation ---------------------------------------------------------
@check("zone-edge")
def zone_edge(case: Case, out: Path, quick: bool) -> CheckResult:
    """Zone I at Gamma = 0.0008 (straight joint): exudyn-rigid growth measured at points
    across each edge; the simulated edge is the zero of the measured growth, interpolated
    linearly between the two points around it, against the monodromy edge. Tolerance
    0.002 in nu (the issue's; measured growth agrees with Floquet to 1e-4, so the simulated
    edge is limited by the interpolation between points 0.001 apart)."""
    sc = _straight(case)
    iv = _zone_one(sc, GROWTH_GAMMA)
    lo, hi = iv["nu_lo"], iv["nu_hi"]
    m = make_multibody("exudyn-rigid", sc)
    offsets = (-0.0015, -0.0005, 0.0005, 0.0015) if quick else (-0.003, -0.0015, -0.0005,
                                                                0.0005, 0.0015, 0.003)
    grid = [edge + d for edge in (lo, hi) for d in offsets]
    done = simulate_all([_growth_run("exudyn-rigid", m, nu, GROWTH_GAMMA, 40) for nu in grid],
                        label=f"zone edge {case.name}")
    failed = [nu for nu, r in zip(grid, done) if isinstance(r, Failed)]
    if failed:  # a failed run is a failure of the check, not a growth of +inf
        raise SolverError(f"zone-edge: exudyn-rigid failed at nu = "
                          f"{', '.join(f'{x:.5f}' for x in failed)}")
    pts = sorted((nu, _growth_of(r)[1].growth_per_revolution) for nu, r in zip(grid, done))
    nus = np.array([p[0] for p in pts])
    g = np.array([p[1] for p in pts])
    edges = []
    for i in range(len(nus) - 1):
        if (g[i] < 0) != (g[i + 1] < 0):
            edges.append(float(nus[i] - g[i] * (nus[i + 1] - nus[i]) / (g[i + 1] - g[i])))
    sim = {"lower": min(edges, key=lambda e: abs(e - lo)) if edges else None,
           "upper": min(edges, key=lambda e: abs(e - hi)) if edges else None}
    dev = {k: (abs(sim[k] - ref) if sim[k] is not None else math.inf)
           for k, ref in (("lower", lo), ("upper", hi))}
    passed = all(d <= 0.002 for d in dev.values())
    ch = chart(RigidLinear(sc), np.linspace(0.055, 0.08, 126), np.linspace(0.0, 0.0012, 61))
    ax = ch.plot(points=[(nu, GROWTH_GAMMA, gg > 0) for nu, gg in pts])
    ax.axhline(GROWTH_GAMMA, color="k", lw=0.5, ls=":")
    fig = f"zone_edge_{case.name}.png"
    save(ax, out / fig)
    return CheckResult(
        name="zone-edge", case=case.name, models=["rigid monodromy", "exudyn-rigid"],
        metrics={"monodromy": {"lower": lo, "upper": hi}, "exudyn-rigid": sim},
        tolerance="0.002 in nu", passed=passed, figure=fig,
        details={"points": [{"nu": float(a), "growth_per_revolution": float(b)} for a, b in pts],
                 "deviation": dev},
        summary=f"edge deviations: lower {dev['lower']:.2e}, upper {dev['upper']:.2e} in nu")


# ---- 5. non-linear response (Fig 15) --------------------------------------------------------
@check("fig15")
def fig15(case: Case, out: Path, quick: bool) -> CheckResult:
    """Fig 15: Gamma = 0.0002, nu = 0.067, straight joint, 1 deg start (as the
    reproduction), paper's bearing law (eqs 9-12) in both non-linear models. Reduced
    linear: unbounded (growth factor reported); reduced non-linear and exudyn-rigid:
    bounded, peak |gamma| within a tolerance of 10 % of each other (they differ only in the spin and joint
    moment taken from the actual rather than the undeflected joint, 1 % in small-amplitude
    runs); paper: about 43 deg."""
    sc = _straight(case)
    nu, g = paper.FIG15["nu"], paper.FIG15["gamma"]
    revs = 300 if quick else 600
    x0 = tuple(np.radians([1.0, 1.0, 0.0, 0.0]))
    lin, nl, mb = simulate_all([
        Run(RigidLinear(sc), nu, g, 150, x0),
        Run(RigidNonlinear(sc, bearing="paper"), nu, g, revs, x0),
        Run(make_multibody("exudyn-rigid", sc, bearing="paper", ramp_revolutions=0.0), nu, g,
            revs, x0[:2])], label=f"fig15 {case.name}")
    peaks = {"rigid-nonlinear": math.degrees(nl.peak("gamma")),
             "exudyn-rigid": math.degrees(mb.peak("gamma"))}
    growth_lin = lin.peak("gamma", 0.1) / math.radians(1.0)
    passed = (_rel(peaks["exudyn-rigid"], peaks["rigid-nonlinear"]) <= 0.10 and growth_lin > 100
              and max(peaks.values()) < 80)
    ax = plot_response(nl, ["gamma"], label="reduced non-linear")
    ax.lines[-1].set_color("0.75")
    for r, style, tag in ((nl, "C0-", "reduced non-linear"), (mb, "C1--", "exudyn-rigid")):
        rev, env = envelope(r, ("gamma",))
        ax.plot(rev, np.degrees(env), style, lw=1.4, label=f"{tag}: peak |gamma| per revolution")
    ax.legend(fontsize=8, loc="lower right")
    fig = f"fig15_{case.name}.png"
    save(ax, out / fig)
    return CheckResult(
        name="fig15", case=case.name, models=["rigid-linear", "rigid-nonlinear", "exudyn-rigid"],
        metrics={"rigid-linear growth factor (150 rev)": growth_lin, **{f"{k} peak gamma deg": v
                                                                        for k, v in peaks.items()}},
        tolerance="10 % between the non-linear models", passed=passed,
        paper=paper.FIG15["amplitude_deg"],
        paper_agrees=all(_rel(v, paper.FIG15["amplitude_deg"]) <= 0.10 for v in peaks.values()),
        figure=fig, summary=(f"linear x{growth_lin:.3g} in 150 revolutions; non-linear peaks "
                             f"{peaks['rigid-nonlinear']:.2f} and {peaks['exudyn-rigid']:.2f} deg"
                             f" (paper 43)"))


# ---- 6. forced resonance at nu_n / 2 ---------------------------------------------------------
def _peak_location(nus, amps):
    """Parabola through the largest sample and its neighbours."""
    i = int(np.argmax(amps))
    if 0 < i < len(nus) - 1:
        c = np.polyfit(nus[i - 1:i + 2], amps[i - 1:i + 2], 2)
        if c[0] < 0:
            return float(-c[1] / (2 * c[0]))
    return float(nus[i])


def _curves(models, grid, g, revs, name="U@1", label="resonance"):
    """Largest ``name`` (mm) over ``revs`` revolutions from rest at every speed of ``grid``,
    for every model; and the peak location of each curve."""
    keys = list(models)
    done = iter(simulate_all([Run(models[k], nu, g, revs) for k in keys for nu in grid],
                             label=label))
    curves = {k: [1e3 * next(done).peak(name) for _ in grid] for k in keys}
    return curves, {k: _peak_location(grid, np.array(v)) for k, v in curves.items()}


def _forced_models(case, quick):
    m = {"rigid-linear": RigidLinear(case),
         "rigid-nonlinear": RigidNonlinear(case, bearing="fixed"),
         "exudyn-rigid": make_multibody("exudyn-rigid", case)}
    if not quick:
        m["flexible"] = FlexibleLinear(case, 3)
        m["exudyn-beam"] = make_multibody("exudyn-beam", case, elements=16)
    return m


@check("forced")
def forced(case: Case, out: Path, quick: bool) -> CheckResult:
    """Section 8, Gamma = 0.0002: resonance curves (largest bearing-end displacement over 60
    revolutions from rest) around nu_n2 / 2 from the reduced linear and non-linear rigid
    models and exudyn-rigid (full suite: also the flexible model and exudyn-beam, 16
    elements), and around nu_n3 / 2 (full suite) from the flexible model and the beam.

    The forcing is proportional to the joint angles. With the case's 10/10 deg joint the
    response at resonance reaches 20-30 deg and the non-linear curves soften: their peak
    moves several per cent below the linear one, so peak locations are compared within a
    class. Verdict (tolerance 1 % in nu, the issue's; rigid and flexible nu_n2 differ by
    0.45 %): at a 1/1 deg joint (linear regime) every model's peak against the linear rigid
    model's; at the case's joint the two non-linear models (same fixed-axis bearing law)
    against each other. Also reported: the small response at nu = 0.04, the early linear
    growth at nu = 0.0605 (R^2 of a straight line through the per-revolution peaks, first
    20 revolutions), and mid-span amplitudes (paper 0.70 flexible, 0.23 rigid, 0.53 static)."""
    g, revs = paper.FORCED["gamma"], 60
    nu2 = natural_frequencies(RigidLinear(case)).nu_n[1]
    small = case.replace(alpha0=math.radians(1.0), delta0=math.radians(1.0))
    grid = nu2 / 2 * (1 + np.linspace(-0.015, 0.015, 7 if quick else 9))
    c_small, p_small = _curves(_forced_models(small, quick), grid, g, revs,
                               label=f"resonance 1 deg {case.name}")
    grid_nl = nu2 / 2 * (1 + np.linspace(-0.09, 0.01, 6 if quick else 11))
    nl_models = {k: v for k, v in _forced_models(case, True).items() if k != "rigid-linear"}
    c_nl, p_nl = _curves(nl_models, grid_nl, g, revs, label=f"resonance {case.name}")
    dev = {f"1 deg joint: {k}": _rel(v, p_small["rigid-linear"]) for k, v in p_small.items()}
    dev["10 deg joint: exudyn-rigid vs rigid-nonlinear"] = _rel(p_nl["exudyn-rigid"],
                                                                 p_nl["rigid-nonlinear"])
    details = {"grid_1deg": grid.tolist(), "curves_1deg_mm": c_small, "peaks_1deg": p_small,
               "grid_case_joint": grid_nl.tolist(), "curves_case_joint_mm": c_nl,
               "peaks_case_joint": p_nl}
    if not quick:
        nu3 = natural_frequencies(FlexibleLinear(case, 3)).nu_n[2]
        grid3 = nu3 / 2 * (1 + np.linspace(-0.012, 0.012, 5))
        c3, p3 = _curves({"flexible": FlexibleLinear(small, 3),
                          "exudyn-beam": make_multibody("exudyn-beam", small, elements=16)},
                         grid3, g, revs, "U@0.5", label=f"resonance bending {case.name}")
        dev["bending, 1 deg joint: exudyn-beam vs flexible"] = _rel(p3["exudyn-beam"], p3["flexible"])
        details.update(grid_bending=grid3.tolist(), curves_bending_mm=c3, peaks_bending=p3)
    passed = all(d <= 0.01 for d in dev.values())
    nu_off, nu_c = paper.FORCED["nu_off"], paper.FORCED["nu_candidate"]
    mb = make_multibody("exudyn-rigid", case)
    at = {"rigid-linear": RigidLinear(case), "rigid-nonlinear": RigidNonlinear(case),
          "exudyn-rigid": mb, "flexible": FlexibleLinear(case, 3)}
    pairs = [("off", k) for k in list(at)[:3]] + [("cand", k) for k in at]
    done = simulate_all([Run(at[k], nu_off if w == "off" else nu_c, g, revs) for w, k in pairs],
                        label=f"forced points {case.name}")
    off = {k: r for (w, k), r in zip(pairs, done) if w == "off"}
    cand = {k: r for (w, k), r in zip(pairs, done) if w == "cand"}
    details["nu_0.04_peak_beta_deg"] = {k: math.degrees(r.peak("beta")) for k, r in off.items()}
    details["early_linear_growth_R2_at_0.0605"] = {k: linear_growth_r2(r, revolutions=20)[0]
                                                   for k, r in cand.items()}
    details["midspan_amplitude_mm_at_0.0605"] = {k: 1e3 * r.amplitude("U@0.5")
                                                 for k, r in cand.items()}
    ax = _axes(None, figsize=(7.5, 4.0))
    for j, (k, v) in enumerate(c_small.items()):
        ax.plot(grid, np.array(v) * 10, "o-", ms=3, lw=1, color=f"C{j}",
                label=f"1 deg joint x 10: {k} ({p_small[k]:.5f})")
    for j, (k, v) in enumerate(c_nl.items()):
        ax.plot(grid_nl, v, "s--", ms=3, lw=1, color=f"C{j + 1}",
                label=f"10 deg joint: {k} ({p_nl[k]:.5f})")
    ax.axvline(nu_c, color="k", ls=":", lw=0.8, label="paper candidate 0.0605")
    ax.set_xlabel("speed ratio nu")
    ax.set_ylabel("largest bearing-end displacement, 60 rev (mm)")
    ax.set_title(f"{case.name}: forced resonance near nu_n2 / 2, Gamma = {g}", fontsize=9)
    ax.legend(fontsize=6.5)
    ax.grid(alpha=0.3)
    fig = f"forced_{case.name}.png"
    save(ax, out / fig)
    return CheckResult(
        name="forced", case=case.name, models=list(c_small), metrics={"peak_nu_1deg": p_small,
                                                                      "peak_nu_case_joint": p_nl},
        tolerance="1 % in nu within a class", passed=passed, paper=nu_c,
        paper_agrees=_rel(p_small["rigid-linear"], nu_c) <= 0.01, figure=fig,
        details={**details, "deviation": dev},
        summary=("1 deg joint peaks " + ", ".join(f"{k} {v:.5f}" for k, v in p_small.items())
                 + "; 10 deg joint non-linear peaks " + ", ".join(f"{k} {v:.5f}"
                                                                 for k, v in p_nl.items())
                 + f"; largest deviation {100 * max(dev.values()):.2f} %"))


# ---- 7. flutter ------------------------------------------------------------------------------
@check("flutter", cases=("laboratory", "automotive"))
def flutter(case: Case, out: Path, quick: bool) -> CheckResult:
    """With C = 0 (straight joint) the rigid system flutters at every point; exudyn-rigid
    must grow at the Floquet rate at a sample point (nu = 0.2, Gamma = 0.5 gamma_max),
    tolerance 5 % (the rate is ~1e-4 per revolution, so 1024 steps per revolution keep the
    integrator's damping below 1 % of it). With the case's damping, at the four corners of
    the practical box (the low-speed side taken at nu = 0.2 nu_n1) exudyn-rigid must decay
    exactly where the Floquet engine says so (sign agreement)."""
    sc = _straight(case)
    und = sc.replace(cx=0.0, cy=0.0)
    nu_s, g_s = 0.2, 0.5 * case.gamma_max
    ref = float(floquet(RigidLinear(und), nu_s, g_s).growth_per_revolution()[0])
    m0 = make_multibody("exudyn-rigid", und)
    nu_lo = 0.2 * natural_frequencies(RigidLinear(case)).nu_n[0]
    corners = [(nu_lo, 0.0), (nu_lo, case.gamma_max), (case.nu_max, 0.0),
               (case.nu_max, case.gamma_max)]
    m = make_multibody("exudyn-rigid", sc)
    # low speed: a few revolutions already span the zone-IV growth (0.4 per revolution)
    done = simulate_all(
        [Run(m0, nu_s, g_s, 200, (PERTURBATION, PERTURBATION),
             default_settings(m0, steps_per_rev=1024))]
        + [_growth_run("exudyn-rigid", m, nu, gam, 15 if nu < 0.05 else 60)
           for nu, gam in corners], label=f"flutter {case.name}")
    r0 = done[0]
    meas = measured_growth(r0).growth_per_revolution
    rows = []
    for (nu, gam), res in zip(corners, done[1:]):
        fq = float(floquet(RigidLinear(sc), nu, gam).growth_per_revolution()[0])
        r, gm = _growth_of(res)
        # a run that failed (e.g. outgrew its sanity bound) is a failure, never "unstable too"
        rows.append({"nu": nu, "gamma": gam, "floquet": fq,
                     "exudyn-rigid": gm.growth_per_revolution if r is not None else None,
                     "agree": r is not None and (fq < 0) == (gm.growth_per_revolution < 0),
                     **({"note": gm.note} if r is None else {})})
    passed = _rel(meas, ref) <= 0.05 and all(r["agree"] for r in rows)
    ax = _axes(None)
    rev, env = envelope(r0)
    ax.semilogy(rev, 1e3 * env, "C0-", lw=1, label=f"exudyn-rigid, C = 0: {meas:.3e}/rev")
    ax.semilogy(rev, 1e3 * env[-2] * np.exp(ref * (rev - rev[-2])), "k--", lw=0.8,
                label=f"Floquet {ref:.3e}/rev (slope)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("bearing-end displacement (mm)")
    ax.set_title(f"{case.name}: undamped flutter at nu = {nu_s}, Gamma = {g_s:g}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig = f"flutter_{case.name}.png"
    save(ax, out / fig)
    unstable = [r for r in rows if r["floquet"] > 0]
    return CheckResult(
        name="flutter", case=case.name, models=["floquet", "exudyn-rigid"],
        metrics={"undamped growth": {"floquet": ref, "exudyn-rigid": meas}, "corners": rows},
        tolerance="5 % of the undamped rate; sign agreement at the corners", passed=passed,
        figure=fig, paper="damped: no flutter in the practical box",
        paper_agrees=not unstable,
        summary=(f"undamped growth {meas:.3e} against {ref:.3e} per revolution; corners "
                 + ", ".join(f"({r['nu']:.3g}, {r['gamma']:g}): "
                             + (f"{r['exudyn-rigid']:+.2e}" if r["exudyn-rigid"] is not None
                                else "run failed") for r in rows)
                 + ("" if not unstable else "; unstable corners lie in parametric zones")))


# ---- the runner -------------------------------------------------------------------------------
def applicable(name: str, case: Case) -> bool:
    cases = CHECKS[name][1]
    return cases is None or case.name in cases


def run_check(name: str, case: Case, out: Path, quick: bool = True) -> CheckResult:
    if name not in CHECKS:
        raise InputError(f"unknown check {name!r}; choose from {', '.join(CHECKS)}")
    out.mkdir(parents=True, exist_ok=True)
    t, start = time.perf_counter(), len(sweep.HISTORY)
    res = CHECKS[name][0](case, out, quick)
    res.seconds = time.perf_counter() - t
    res.work = sweep.summarize(sweep.HISTORY[start:])
    return res


def run_suite(cases, out: Path, quick: bool = False, only=None, progress=print):
    """Run the checks on every case; writes report.md and results.json after each."""
    only = list(only) if only else list(CHECKS)
    for n in only:
        if n not in CHECKS:
            raise InputError(f"--only: unknown check {n!r}; choose from {', '.join(CHECKS)}")
    out.mkdir(parents=True, exist_ok=True)
    results = []
    plan = [(n, c) for c in cases for n in only if applicable(n, c)]
    for i, (n, c) in enumerate(plan, 1):
        progress(f"[validate {i}/{len(plan)}] {n} on {c.name} ...")
        try:
            r = run_check(n, c, out, quick)
        except UjointError as exc:  # a solver that fails fails the check, loudly
            r = CheckResult(name=n, case=c.name, models=[], metrics={}, tolerance="-",
                            passed=False, summary=f"the check could not run: {exc}")
        results.append(r)
        progress(f"[validate {i}/{len(plan)}] {n} on {c.name}: "
                 f"{'pass' if r.passed else 'FAIL'} ({r.seconds:.0f} s)")
        atomic_write(out / "results.json", json.dumps(_strict([asdict(x) for x in results]),
                                                        indent=1, allow_nan=False))
        atomic_write(out / "report.md", render(results, quick))
    return results


def _strict(x):
    """The results as strict JSON: numpy scalars and arrays as Python values, a value that
    is not finite as null (a note or the check's summary says why)."""
    if isinstance(x, dict):
        return {str(k): _strict(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_strict(v) for v in x]
    if isinstance(x, np.ndarray):
        return _strict(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer, np.bool_)):
        return x.item()
    if x is None or isinstance(x, (bool, int, str)):
        return x
    if isinstance(x, complex):
        return {"re": _strict(x.real), "im": _strict(x.imag)}
    return _jsonable(x)


def _jsonable(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def _fmt(v):
    if isinstance(v, dict):
        return "; ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, (float, np.floating)):
        return f"{v:.5g}"
    return str(v)


def render(results, quick) -> str:
    lines = ["# Cross-validation report" + (" (quick)" if quick else ""), "",
             "| check | case | models | metric per model | paper | tolerance | verdict | paper agrees | figure |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r.name} | {r.case} | {', '.join(r.models)} | {_fmt(r.metrics)} | "
                     f"{_fmt(r.paper) if r.paper is not None else '-'} | {r.tolerance} | "
                     f"{'pass' if r.passed else '**FAIL**'} | "
                     f"{'-' if r.paper_agrees is None else ('yes' if r.paper_agrees else 'no')} | "
                     f"![]({r.figure}) |")
    lines.append("")
    for r in results:
        doc = CHECKS[r.name][0].__doc__ or ""
        lines += [f"## {r.name} ({r.case}): {'pass' if r.passed else 'FAIL'}", "",
                  " ".join(doc.split()), "", f"Result: {r.summary}", ""]
        if r.work.get("chunks"):
            w = r.work
            lines += [f"Work: {w['chunks']} chunks in {w['sweeps']} sweeps, {w['cached']} from "
                      f"the cache ({', '.join(w['backend'])}); {r.seconds:.0f} s.", ""]
        if r.figure:
            lines += [f"![{r.name}]({r.figure})", ""]
    return "\n".join(lines)
