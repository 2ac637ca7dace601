"""The cross-validation suite: named checks that run independent models side by side.

Each check runs two or more models (reduced: ``reduced_models``; multibody:
``multibody``) at points derived from the case it is given (:mod:`comparisons.points`: its
own natural frequencies, zones and operating range), computes one metric per model and
decides by :class:`comparisons.verdicts.Verdict` objects: metric, value, reference,
comparison and tolerance as data. A check passes when every verdict that counts passes;
comparisons with the paper (only for a case that declares ``reference = ...``) are
verdicts that do not count: several of the paper's numbers are known to be off for reasons
documented in the README (the E I item, eq 6, Fig 15). A check that cannot apply to a case
says why (status ``not applicable``); a run that fails is a model failure, never an
agreement. ``quick`` runs a CI-sized subset (rigid models only where the beam is slow).

``ujoint validate [--quick] [--case C ...] [--only NAME ...] --out DIR`` runs
:func:`run_suite`; report.md and results.json (schema :data:`SCHEMA`, docs/validate.md) are
written atomically after every check, so a killed run keeps what it had finished.
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from multibody import floquet as mb_floquet
from multibody import make_model as make_multibody
from multibody.frequencies import natural_frequencies as multibody_frequencies
from multibody.simulate import default_settings
from multibody.simulate import simulate as simulate_multibody
from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.flutter import growth_margin
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.orbit import orbit_multipliers
from reduced_models.frequencies import natural_frequencies
from reduced_models.kinematics import p2_exact, p2_paper, p2_second_order
from reduced_models.multipliers import multipliers
from reduced_models.stability import chart, floquet
from ujoint import sweep
from ujoint.cases import LOAD_TANGENT_SHARE, Case
from ujoint.errors import InputError, UjointError
from ujoint.idealization import same_machine
from ujoint.paths import atomic_write
from ujoint.results import strict_json
from ujoint.plotting import _axes, save

from . import paper, points
from . import verdicts as V
from .growth import MeasuredGrowth, envelope, linear_growth_r2, measured_growth
from .pair_runs import SETTLE, PairRun, measure_all, resolution
from .points import NotApplicable, straight
from .runs import Failed, Run, simulate_all

SCHEMA = "ujoint.validate/3"
PASS_COLOUR, FAIL_COLOUR = "C2", "C3"


# ---- the machine each comparison runs (like with like) ------------------------------------
def reduced_nonlinear(case: Case):
    """The non-linear reduced model of the case's idealization: eqs 19-20 where it is the
    paper's (driving-torque law, follower load), else the exact Hooke joint, which implements
    every law (eqs 19-20 would be another machine)."""
    if case.load_law == "driving-torque" and case.load == "follower":
        return RigidNonlinear(case)
    return RigidExactHooke(case)


def start_state(model, gamma0: float, beta0: float):
    """A run's start for bearing-end angles (gamma0, beta0): the state vector of a reduced
    model (the exact joint's joint angles), the angles themselves for a multibody model."""
    if isinstance(model, RigidExactHooke):
        return tuple(model.from_bearing_angles(gamma0, beta0))
    if hasattr(model, "build"):
        return (gamma0, beta0)
    return (gamma0, beta0, 0.0, 0.0)


def beam_machine(case: Case):
    """(case, note): the machine of the rows that set exudyn-beam beside the flexible
    models: the case's own, unless its load law is one the beam does not implement under
    torque (driving-torque, measured-power: they need a torsionally rigid shaft), then the
    case under nominal-power, with the note saying so. Both models of such a row run it."""
    from multibody.model import IMPLEMENTS

    if IMPLEMENTS["beam"].allows("load_law", case.load_law):
        return case, None
    note = (f"run under load law nominal-power: exudyn-beam does not implement "
            f"{case.load_law!r} under torque" + (
                " (with a straight joint every load law linearizes to the same equations)"
                if case.alpha0 == 0.0 and case.delta0 == 0.0 else ""))
    return case.with_idealization(load_law="nominal-power"), note


def machine(*models, note=None, equivalent=()) -> dict:
    """The one idealization ``models`` share (:func:`ujoint.idealization.same_machine`
    refuses a mixed set), with a note on why it is not the case's own; ``equivalent``:
    fields shown not to matter for the comparison (:func:`about_the_axis`)."""
    out = {"idealization": same_machine(*models, equivalent=equivalent),
           "models": [m.name for m in models]}
    if note:
        out["note"] = note
    return out


# small motion about a straight joint's axis: the bearing laws linearize to the same eq 21
# (tests/test_orbit.py: every bearing and load law of the exact joint gives eq 21 there)
AXIS_EQUIVALENT = ("bearing",)
AXIS_NOTE = ("small motion about a straight joint's axis: the moving-axes and fixed-axes "
             "bearing laws linearize to the same equations (eq 21); exudyn-rigid runs the "
             "fixed-axes law, its native spring-damper")


def about_the_axis(case: Case) -> Case:
    """The case for a multibody model whose comparison is the small motion about a straight
    joint's axis: the fixed-axes bearing law (Exudyn's native spring-damper, 4x faster than
    the moving-axes law's user function), equivalent there (:data:`AXIS_EQUIVALENT`)."""
    return case.with_idealization(bearing="fixed-axes")


@dataclass
class CheckResult:
    """One check on one case. ``status``: pass, fail (a verdict failed), not applicable
    (``reason`` says why) or error (the check could not run; ``reason``)."""

    name: str
    case: str
    models: list
    metrics: dict  # model label -> value (or dict of values), for the record
    tolerance: str
    verdicts: list = field(default_factory=list)  # of comparisons.verdicts.Verdict
    status: str = ""
    reason: str = ""
    figure: str | None = None
    summary: str = ""
    details: dict = field(default_factory=dict)
    seconds: float = 0.0
    work: dict = field(default_factory=dict)  # the check's sweeps: chunks, from cache, backend
    reference: str | None = None  # the case's ``reference`` (one of the paper's machines)
    # the machines its comparisons ran: group -> machine() (each group one idealization)
    machines: dict = field(default_factory=dict)
    not_run: list = field(default_factory=list)  # (row, why): comparisons refused, with why

    def __post_init__(self):
        if not self.status:
            counted = [v for v in self.verdicts if v.counts]
            self.status = "pass" if counted and all(v.passed for v in counted) else "fail"
            if not counted and not self.reason:
                self.reason = "no verdict was made"

    @property
    def passed(self) -> bool:
        return self.status == "pass"

    @property
    def failed(self) -> bool:
        return self.status in ("fail", "error")

    @property
    def paper_verdicts(self) -> list:
        return [v for v in self.verdicts if not v.counts and not v.beside]

    @property
    def beside_verdicts(self) -> list:
        return [v for v in self.verdicts if v.beside]

    @property
    def paper_agrees(self):
        pv = self.paper_verdicts
        return None if not pv else all(v.passed for v in pv)

    def key_figure(self) -> str:
        w = V.worst(self.verdicts)
        return self.reason if w is None else w.describe()

    def to_dict(self) -> dict:
        return {"name": self.name, "case": self.case, "reference": self.reference,
                "status": self.status,
                "reason": self.reason, "models": self.models, "tolerance": self.tolerance,
                "verdicts": [v.to_dict() for v in self.verdicts if v.counts],
                "paper": [v.to_dict() for v in self.paper_verdicts],
                "beside": [v.to_dict() for v in self.beside_verdicts],
                "paper_agrees": self.paper_agrees, "key_figure": self.key_figure(),
                "metrics": self.metrics, "details": self.details, "figure": self.figure,
                "summary": self.summary, "seconds": self.seconds, "work": self.work,
                "machines": self.machines, "not_run": [list(x) for x in self.not_run]}


@dataclass(frozen=True)
class Check:
    name: str
    run: object  # (case, out, quick) -> CheckResult
    applies: object = None  # (case) -> None, raises NotApplicable(reason) when it cannot apply

    @property
    def doc(self) -> str:
        return self.run.__doc__ or ""


CHECKS: dict = {}
# former names still accepted by --only
ALIASES = {"fig15": "nonlinear"}


def check(name, applies=None):
    """Register a check; ``applies(case)`` raises NotApplicable when it cannot apply."""
    def deco(fn):
        CHECKS[name] = Check(name, fn, applies)
        return fn
    return deco


def _failure(res):
    return res.message if isinstance(res, Failed) else None


def _mark(ax, passed: bool, text: str = ""):
    """PASS / FAIL in the corner of a figure."""
    ax.text(0.995, 0.99, ("PASS" if passed else "FAIL") + (f" {text}" if text else ""),
            transform=ax.transAxes, ha="right", va="top", fontsize=9, fontweight="bold",
            color=PASS_COLOUR if passed else FAIL_COLOUR,
            bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.85})


def _finish(ax, res, out: Path, stem: str):
    """PASS / FAIL on the figure, and save it as ``<stem>_<case>.png`` into the result."""
    _mark(ax, res.passed)
    res.figure = f"{stem}_{res.case}.png"
    save(ax, out / res.figure)


def _colour(ok):
    return PASS_COLOUR if ok else FAIL_COLOUR


# ---- 1. natural frequencies ---------------------------------------------------------------
@check("frequencies")
def frequencies(case: Case, out: Path, quick: bool) -> CheckResult:
    """nu_n at rest: reduced rigid, reduced flexible N = 1..4, exudyn-rigid, exudyn-beam
    (64 elements, +0.035 % mesh error) against each other. Tolerance 1 %.

    Pairs compared: the two rigid-like modes of exudyn-rigid against the reduced rigid model
    (same physics; measured <= 1e-4); the four lowest modes of the beam in its Rayleigh
    limit against flexible N = 4 (the reduced model is a Rayleigh beam; its printed rotary
    form is 0.6 % above the weak form for the automotive tube, inside 1 %). The
    shear-deformable (Timoshenko) beam is reported but not compared: shear, absent from the
    paper's models, lowers the automotive bending pair a further 1.2 %. For the paper's
    machines the paper's four values are set beside (1 %, not counted).

    The machine: at rest and unloaded no load law acts, and nothing absorbs the shaft's spin,
    so the reduced models run with a prescribed (zero) load torque: at an angled joint the
    shaft's polar inertia then acts on the root as the beam's does (the tilt-spin coupling;
    its mean over a turn in the reduced models, the joint's rest position in the beam: 8e-4
    at most on the automotive tube's y-plane mode)."""
    unloaded = case.with_idealization(load_law="constant")
    rigid = RigidLinear(unloaded)
    m = {"rigid": natural_frequencies(rigid).nu_n[:2].tolist()}
    flex = {n: FlexibleLinear(unloaded, n) for n in (1, 2, 3, 4)}
    for n, f in flex.items():
        m[f"flexible N={n}"] = natural_frequencies(f).nu_n[:4].tolist()
    mb_rigid = make_multibody("exudyn-rigid", unloaded)
    m["exudyn-rigid"] = multibody_frequencies(mb_rigid).nu_n[:2].tolist()
    beams = {theory: make_multibody("exudyn-beam", unloaded, elements=64, beam_theory=theory)
             for theory in ("rayleigh", "timoshenko")}
    for theory, beam in beams.items():
        r = multibody_frequencies(beam, n_modes=4)
        m[f"exudyn-beam {theory}"] = r.nu_n.tolist()
    verdicts = [V.rel(f"nu_n{i + 1}: exudyn-rigid", m["exudyn-rigid"][i], m["rigid"][i], 0.01,
                      "rigid-linear") for i in range(2)]
    verdicts += [V.rel(f"nu_n{i + 1}: exudyn-beam (Rayleigh, 64 el)", m["exudyn-beam rayleigh"][i],
                       m["flexible N=4"][i], 0.01, "flexible N=4") for i in range(4)]
    ref = paper.NATURAL_FREQUENCIES.get(paper.machine(case))
    if ref:
        verdicts += [V.rel(f"nu_n{i + 1}: {k}", m[k][i], ref[i], 0.01, "paper", counts=False)
                     for k, n in (("exudyn-rigid", 2), ("flexible N=4", 4)) for i in range(n)]
    res = CheckResult(name="frequencies", case=case.name, models=list(m), metrics=m,
                      tolerance="1 % between models (rigid-like and bending modes)",
                      verdicts=verdicts,
                      machines={"at rest, unloaded": machine(
                          rigid, *flex.values(), mb_rigid, *beams.values(),
                          note="at rest and unloaded: the load law does not act")})
    ax = _axes(None, figsize=(9.5, 3.8))
    series = {}
    for v in verdicts:
        series.setdefault((v.metric.split(": ", 1)[1], v.reference_name, v.counts), []).append(v)
    for j, ((label, refname, counts), vs) in enumerate(series.items()):
        x = np.array([int(v.metric.split(":")[0][4:]) for v in vs]) + 0.12 * (j - 1)
        y = [100 * (v.value / v.reference - 1) for v in vs]
        if counts:
            ax.scatter(x, y, c=[_colour(v.passed) for v in vs], marker="os"[j % 2], s=30,
                       zorder=3, label=f"{label} vs {refname}")
        else:
            ax.scatter(x, y, facecolors="none", edgecolors="0.35", marker="^v"[j % 2], s=30,
                       zorder=2, label=f"{label} vs the paper (not counted)")
    ax.axhspan(-1, 1, color="0.9", zorder=0, label="tolerance 1 %")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks([1, 2, 3, 4])
    ax.set_xlabel("mode (markers side by side; green pass, red fail)")
    ax.set_ylabel("deviation from the reference (%)")
    ax.set_title(f"{case.name}: natural frequencies at rest, each model against its reference",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: hides nothing
    ax.grid(alpha=0.3, axis="y")
    _finish(ax, res, out, "frequencies")
    w = V.worst(verdicts)
    res.summary = f"largest model-model deviation {100 * w.deviation:.3f} % ({w.metric})" \
        if w.deviation is not None else w.describe()
    return res


# ---- 2. cardan kinematics -------------------------------------------------------------------
@check("kinematics", applies=points.kinematics_applies)
def kinematics(case: Case, out: Path, quick: bool) -> CheckResult:
    """Exudyn driven spin (unloaded, 1024 steps per revolution, tight Newton) against the
    exact Hooke ratio (tolerance 2e-6: the generalized-alpha velocity error is 4.6e-7).
    Not applicable when the polar inertia ratio eta exceeds 1e-3 (the automotive tube's is
    4.6e-3): following the spin fluctuation then takes a torque that tilts the shaft on its
    soft bearing and moves the spin off the ratio of the undeflected joint (2.9e-5 for the
    automotive tube; physics, not error). The check also compares against the corrected
    second-order ratio (its truncation, O(angle^4), must match the closed-form difference
    to 2e-6) and reports eq 6 as printed (not counted: its error is the constant
    (alpha0^2 + delta0^2)/2, the erratum). Unloaded, the shaft stays on its axis, where
    the bearing law does not act: the fixed-axes one is run."""
    m = make_multibody("exudyn-rigid", about_the_axis(case))
    st = default_settings(m, steps_per_rev=1024, newton_rtol=1e-10, newton_atol=1e-12)
    r = simulate_multibody(m, 0.067, 0.0, 2, settings=st)
    a0, d0, tau, spin = case.alpha0, case.delta0, r.tau, r.outputs["spin"]
    e_exact = float(np.max(np.abs(spin - p2_exact(tau, a0, d0))))
    e_so = float(np.max(np.abs(spin - p2_second_order(tau, a0, d0))))
    trunc = float(np.max(np.abs(p2_exact(tau, a0, d0) - p2_second_order(tau, a0, d0))))
    e6 = float(np.max(np.abs(spin - p2_paper(tau, a0, d0))))
    offset = 0.5 * (a0**2 + d0**2)
    verdicts = [V.at_most("exudyn spin vs the exact Hooke ratio (max error)", e_exact, 2e-6),
                V.absolute("exudyn spin vs the second-order ratio (max error)", e_so, trunc,
                           2e-6, "its closed-form truncation"),
                V.absolute("exudyn spin vs eq 6 as printed (max error)", e6, offset, 2e-6,
                           "the erratum's offset (alpha0^2+delta0^2)/2", counts=False)]
    res = CheckResult(
        name="kinematics", case=case.name, models=["exudyn-rigid", "closed forms"],
        metrics={"exudyn vs exact": e_exact, "exudyn vs second order": e_so,
                 "second-order truncation (closed form)": trunc, "exudyn vs eq 6 printed": e6,
                 "eq 6 mean offset (alpha0^2 + delta0^2)/2": offset},
        tolerance="2e-6 (exact); truncation matched to 2e-6", verdicts=verdicts,
        summary=(f"spin error against the exact ratio {e_exact:.1e}; against eq 6 as printed "
                 f"{e6:.2e}, equal to its mean offset {offset:.2e} (erratum)."))
    ax = _axes(None, figsize=(9.0, 3.6))
    rev = r.revolutions
    ax.plot(rev, spin, "k-", lw=2.0, alpha=0.4, label="exudyn-rigid")
    ax.plot(rev, p2_exact(tau, a0, d0), "C0--", lw=1, label="exact Hooke ratio")
    ax.plot(rev, p2_paper(tau, a0, d0), "C3:", lw=1.2, label="eq 6 as printed")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("driven spin / driving speed")
    ax.set_title(f"{case.name}: driven spin, joint {math.degrees(a0):g}/{math.degrees(d0):g} deg"
                 f" (max error: exact {e_exact:.1e} of 2e-6 allowed; eq 6 {e6:.1e})", fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the curves
    ax.grid(alpha=0.3)
    _finish(ax, res, out, "kinematics")
    return res


# ---- 3. growth rates in parametric zones ----------------------------------------------------
PERTURBATION = 1e-5  # rad: small-amplitude regime (growth factors <= 1e4 keep it < 0.1 rad)


def _growth_run(label, model, nu, gamma, revolutions, amplitude=PERTURBATION) -> Run:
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


def growth_verdict(metric, measured, floquet_rate, rtol, failure=None) -> V.Verdict:
    """A measured growth against the rigid Floquet rate: within ``rtol`` where Floquet says
    unstable; where it says stable, the response must decay."""
    if floquet_rate > 0:
        return V.rel(metric, measured, floquet_rate, rtol, "Floquet rigid", unit="/rev",
                     failure=failure)
    return V.at_most(metric + " (must decay)", measured, 0.0, unit="/rev", failure=failure)


def _growth_of(r, names=("U@1", "V@1"), start_rev=3.0):
    """(response or None, measured growth) of a finished run."""
    if isinstance(r, Failed):  # grew out of the model's sanity bounds: report, go on
        return None, MeasuredGrowth(math.nan, math.nan, 0, math.nan, note=r.message)
    return r, measured_growth(r, names, start_rev=start_rev)


def _growth_applies(case):
    points.growth_points(case, points.growth_gamma(case))


@check("growth", applies=_growth_applies)
def growth(case: Case, out: Path, quick: bool) -> CheckResult:
    """Growth rates, mode by mode where the models have several.

    Rigid models, multipliers (quick and full): exudyn-rigid's own Floquet multipliers
    (perturbed runs of one period, :mod:`multibody.floquet`) against the reduced rigid
    model's, mode by mode (:func:`_rigid_mode_verdicts`), tolerance 1e-3 per revolution.

    Rigid models, time responses (quick and full; a second, independent measurement):
    Floquet growth rate (e-folds per revolution) against the
    growth measured on time responses (one-period map fitted by least squares,
    :mod:`comparisons.growth`), straight joint (no forcing), 1e-5 rad start, for the reduced
    linear rigid model and exudyn-rigid, at the centres of the case's open first-order
    zones (principal nu1, sum, principal nu2) and at the stable midpoints between them, at
    Gamma = 0.4 gamma_max (the paper's section 6 torque for its machines). Tolerance 5 % of
    the rate in a zone; at stable points every model must decay. Measured agreement: 1e-4 to
    5e-3 (the same linear physics; generalized-alpha's damping is 2e-6).

    Flexible shaft (full suite): exudyn-beam (16 elements, 4x the default step so that the
    second bending pair is resolved, every step sampled) measured per mode pair
    (:mod:`comparisons.pair_runs`: node histories projected on the at-rest modes) against the
    consistent flexible model (N = 3, docs/torque.md), pair by pair, in 1/s: at the torque
    flutter point (straight joint, nu = 0.3 nu_n1), in the principal nu1 zone at the growth
    torque (parametric bearing pair and fluttering bending pairs together) and at a quarter
    of it. Tolerance 5 % of the reduced rate or the window's resolution (0.1 / window:
    0.019 /s over 5.3 s, 0.0045 /s over 22 s), whichever is larger; a beam run that fails
    fails its rows. The paper form of eq 31 is shown beside them: it has no bending-pair
    flutter, and its disagreement with the beam is the finding of docs/torque.md. The same
    points also get the beam's own multipliers per pair (:func:`_beam_floquet_rows`: six
    lateral modes, perturbed runs of one period) against the same reference, 5 %."""
    sc = straight(case)
    gamma = points.growth_gamma(case)
    rigid = RigidLinear(sc)
    pts = points.growth_points(case, gamma)
    models = {"rigid-linear": rigid,
              "exudyn-rigid": make_multibody("exudyn-rigid", about_the_axis(sc))}
    machines = {"rigid models": machine(*models.values(), note=AXIS_NOTE,
                                        equivalent=AXIS_EQUIVALENT)}
    metrics, plan, verdicts = {}, [], []
    for pname, nu in pts.items():
        ref_r = float(floquet(rigid, nu, gamma).growth_per_revolution()[0])
        metrics[pname] = {"nu": nu, "gamma": gamma, "floquet rigid": ref_r}
        for label, model in models.items():
            plan.append((pname, label, ref_r, _growth_run(label, model, nu, gamma,
                                                          growth_revolutions(ref_r))))
    done = simulate_all([p[3] for p in plan], label=f"growth {case.name}")
    for (pname, label, ref, _), res in zip(plan, done):
        r, g = _growth_of(res)
        metrics[pname][label] = g.growth_per_revolution if r is not None else None
        metric = f"{pname}, nu = {metrics[pname]['nu']:.5g}: {label}"
        verdicts.append(growth_verdict(metric, g.growth_per_revolution, ref, 0.05,
                                       _failure(res)))
    modal = _rigid_mode_verdicts(case, sc, gamma, pts, metrics, models["exudyn-rigid"])
    verdicts += modal
    pairs = {}
    if not quick:
        bc, note = beam_machine(sc)
        pairs = _beam_pairs(case, bc, gamma)
        found = pairs.pop("_machine")
        if note:
            found["note"] = f"{note}; {found['note']}"
        machines["beam pairs"] = found
        verdicts += [row["verdict"] for row in pairs.values() if row.get("verdict") is not None]
    res = CheckResult(
        name="growth", case=case.name, models=["floquet"] + list(models)
        + (["flexible (consistent)", "exudyn-beam"] if pairs else []),
        metrics={**metrics, **({"beam pairs (1/s)": pairs} if pairs else {})},
        tolerance="5 % of the Floquet rate in zones; decay at stable points; beam pairs: 5 % "
                  "or the window's resolution", verdicts=verdicts,
        details={"gamma": gamma}, machines=machines)
    failed = [v.metric for v in verdicts if not v.passed]
    res.summary = "all models agree" if res.passed else "disagreements: " + "; ".join(failed)
    res.figure = _growth_figure(case, out, gamma, [v for v in verdicts if v.unit == "/rev"],
                                pairs, res.passed)
    for row in pairs.values():  # the verdicts are in res.verdicts; the rows keep the numbers
        row.pop("verdict", None)
    return res


FLOQUET_GROWTH_TOLERANCE = 1e-3  # per revolution, multibody multipliers against Floquet


def mode_growth(result, mode: int) -> float:
    """Largest growth per revolution among the multipliers of ``result`` (a
    :class:`ujoint.results.MultiplierResult`, any model) dominated by at-rest mode ``mode``
    (0-based, ascending nu_n); None when no multiplier is."""
    g = result.of_mode(mode, per="revolution")
    return None if g == -math.inf else g


def _ranked_growth(result, rank: int):
    """The ``rank``-th largest growth per revolution of ``result`` (0-based), counting a
    complex pair once."""
    g = np.unique(np.round(np.asarray(result.growth_per_revolution, dtype=float), 12))[::-1]
    return float(g[rank]) if rank < len(g) else None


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
        mb, failure = [None] * len(pts), f"exudyn-rigid Floquet failed: {exc}"
    out = []
    for (pname, nu), r in zip(pts.items(), mb):
        ref = multipliers(rigid, nu, gamma)
        vs = mode_verdicts(f"{pname}, nu = {nu:.5g}", r, ref, FLOQUET_GROWTH_TOLERANCE,
                           "exudyn-rigid Floquet", "Floquet rigid", failure)
        rows = metrics[pname].setdefault("per mode (Floquet, /rev)", {})
        for k, v in enumerate(vs):
            key = (f"mode {k + 1} (nu_n {rest[k]:.4g})"
                   if v.metric.rsplit(", ", 1)[1].startswith("mode")
                   else f"rank {k + 1} (modes mixed)")
            rows[key] = {"floquet rigid": v.reference, "exudyn-rigid": v.value,
                         "error_estimate": None if r is None else r.error_estimate}
        out += vs
    return out


def _beam_pairs(case: Case, sc: Case, gamma: float) -> dict:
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
    beam = make_multibody("exudyn-beam", about_the_axis(sc), elements=BEAM_ELEMENTS)
    # the paper form is shown beside, not compared
    found = machine(flex, beam, equivalent=AXIS_EQUIVALENT, note=AXIS_NOTE.replace(
        "exudyn-rigid", "exudyn-beam"))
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
            tol, ok = pair_verdict(ref, meas, resolution(pr), off)
            key = f"{pname}, {_pair_name(order)}"
            row["tolerance"], row["pass"] = tol, ok
            row["verdict"] = V.absolute(f"{key}: exudyn-beam", meas, ref, tol,
                                        "flexible (consistent)", unit="/s", failure=failure)
            rows[key] = row
    rows.update(_beam_floquet_rows(beam, pts, reduced))
    rows["_machine"] = found
    for pname, why in skipped.items():
        cons, paper_form = reduced[pname]
        rows[f"{pname}, {_pair_name(0)}"] = {
            "consistent": cons.of_pair(0), "paper form": paper_form.of_pair(0), "beam": None,
            "tolerance": None, "note": why, "pass": None}
    return rows


BEAM_FLOQUET_MODES = 6  # bearing pair and the first two bending pairs
BEAM_ELEMENTS = 32  # 16 put the second bending pair 5 % high (mesh); 32: 0.3 %


def _beam_floquet_rows(beam, pts, reduced) -> dict:
    """The beam's own multipliers per pair (:func:`multibody.floquet.period_map`, six
    at-rest lateral modes) against the consistent flexible model's, at the same points as
    the time-response rows: tolerance 5 % of the reduced rate, or the Floquet estimate's own
    error (converted to 1/s), whichever is larger."""
    try:
        maps = mb_floquet.period_maps(beam, [(nu, g) for _, nu, g in pts],
                                      n_modes=BEAM_FLOQUET_MODES)
        failure = None
    except UjointError as exc:
        maps, failure = [None] * len(pts), f"exudyn-beam Floquet failed: {exc}"
    rows = {}
    for (pname, nu, g), r in zip(pts, maps):
        cons, paper_form = reduced[pname]
        per_s = nu * beam.case.omega0 / math.pi  # d(growth per second) / d(ln rho)
        floor = 0.0 if r is None else r.error_estimate / r.spectral_radius * per_s
        for order in range(BEAM_FLOQUET_MODES // 2):
            ref = cons.of_pair(order)
            meas = None if r is None else r.of_pair(order)
            tol, ok = pair_verdict(ref, meas, floor)
            key = f"{pname}, {_pair_name(order)} (Floquet)"
            rows[key] = {"nu": nu, "gamma": g, "consistent": ref,
                         "paper form": paper_form.of_pair(order), "beam": meas,
                         "method": "Floquet (perturbed runs of one period)",
                         "outside": None if r is None else r.settings["outside"],
                         "integrator_share": None if r is None else
                         r.settings["integrator"]["largest_share"],
                         "tolerance": tol, "pass": ok,
                         "verdict": V.absolute(f"{pname}, {_pair_name(order)}: exudyn-beam "
                                               "Floquet", meas, ref, tol,
                                               "flexible (consistent)", unit="/s",
                                               failure=failure)}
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


def _tick(metric: str) -> str:
    """A short two-line tick label from a verdict's metric ``"<point>, nu = x: <model>"``."""
    point, _, model = metric.rpartition(": ")
    point = point.split(", nu =")[0].split(" (")[0]
    point = point.replace("stable between ", "stable ").replace(" and zone ", "-").replace(
        " and ", "-").replace("bending pair ", "bending ").replace(", ", "\n")
    return f"{point}\n{model.replace(' (must decay)', '')}"


def _verdict_panel(ax, verdicts, ylabel, title):
    """Categorical panel: one column per verdict, the reference with its tolerance bar, the
    model's value as a marker (green pass, red fail, 'failed' where the model failed)."""
    x = np.arange(len(verdicts))
    for i, v in enumerate(verdicts):
        if v.comparison in ("rel", "abs"):
            tol = v.tolerance * (abs(v.reference) if v.comparison == "rel" else 1.0)
            ax.errorbar(i - 0.12, v.reference, yerr=tol, fmt="o", color="C0", ms=4, capsize=3,
                        label="reference (tolerance bar)" if i == 0 else None)
        else:
            ax.plot([i - 0.3, i + 0.3], [v.tolerance] * 2, "-", color="C0", lw=1.5,
                    label="bound (must stay below)" if i == 0 else None)
        if v.model_failure:
            ax.annotate("model\nfailed", (i, 0), fontsize=6, ha="center", color=FAIL_COLOUR)
        else:
            ax.plot(i + 0.12, v.value, "s", color=_colour(v.passed), mfc="none", mew=1.6, ms=6)
    ax.axhline(0.0, color="k", lw=0.5)
    # symlog: the decay at stable points (1e-3 /rev) is visible beside zone growth (0.3 /rev)
    vals = [abs(v.value) for v in verdicts if not v.model_failure and v.value != 0]
    if vals:
        ax.set_yscale("symlog", linthresh=max(1e-4, min(vals)))
    ax.set_xticks(x)
    ax.set_xticklabels([_tick(v.metric) for v in verdicts], fontsize=6, rotation=35, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.plot([], [], "s", color=PASS_COLOUR, mfc="none", label="model (green pass, red fail)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, axis="y")


def _growth_figure(case, out, gamma, rigid_verdicts, pairs, passed):
    """Every verdict of the check: the rigid models' rates against Floquet per point, and
    (full suite) the beam's rates per pair against the consistent model, with the paper
    form's and the unmeasured rows marked."""
    import matplotlib.pyplot as plt

    nrow = 2 if pairs else 1
    columns = max(len(rigid_verdicts), len(pairs))  # wide enough for the tick labels
    fig, axes = plt.subplots(nrow, 1, figsize=(max(10.0, 0.6 * columns), 4.6 * nrow),
                             squeeze=False)
    _verdict_panel(axes[0, 0], rigid_verdicts, "growth per revolution",
                   f"{case.name}: rigid models against Floquet, Gamma = {gamma:.3g}")
    if pairs:
        ax = axes[1, 0]
        keys = list(pairs)
        _verdict_panel(ax, [pairs[k]["verdict"] for k in keys if pairs[k].get("verdict")],
                       "growth per second (1/s)",
                       f"{case.name}: beam pairs against the consistent flexible model")
        measured = [k for k in keys if pairs[k].get("verdict")]
        ax.plot(range(len(measured)), [pairs[k]["paper form"] for k in measured], "x",
                color="0.4", ms=7, label="flexible, paper form (not a reference)")
        skipped = [k for k in keys if not pairs[k].get("verdict")]
        if skipped:
            ax.text(0.01, 0.02, "not measured (see the report): " + "; ".join(skipped),
                    transform=ax.transAxes, fontsize=6.5, color="0.35", wrap=True)
        ax.legend(fontsize=7)
    _mark(axes[0, 0], passed)
    fig.tight_layout()
    name = f"growth_{case.name}.png"
    save(axes[0, 0], out / name)
    return name


# ---- 3b. the angled joint: each model about its own deflected steady motion ----------------
# per revolution, mode by mode: twice exudyn-rigid's step error at the sum zone (2e-4, also
# with a straight joint), a twentieth of the smallest difference between two load laws (1e-2)
ANGLED_TOLERANCE = 5e-4
MULTIBODY_LAWS = ("driving-torque", "nominal-power", "constant", "measured-power")


def _angled_applies(case):
    if case.alpha0 == 0.0 and case.delta0 == 0.0:
        raise NotApplicable("the joint is straight: the steady motion is the axis, and the "
                            "growth check covers it")
    points.growth_points(case, points.growth_gamma(case))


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
            meas = None if measured is None else _ranked_growth(measured, k)
            want, tag = _ranked_growth(reference, k), f"rank {k + 1} (modes mixed)"
        out.append(V.absolute(f"{label}: {name}, {tag}", meas, want, tol, ref_name, unit="/rev",
                              failure=failure or (None if meas is not None else
                                                  f"no {name} multiplier ({tag})")))
    return out


@check("angled-joint", applies=_angled_applies)
def angled_joint(case: Case, out: Path, quick: bool) -> CheckResult:
    """At the case's own joint angles the torque through the bent joint deflects the shaft,
    and its stability is that of the deflected steady motion, which each model finds for
    itself (shooting on its own period map): the exact Hooke joint (rigid-exact), eqs 19-20
    where the case's law is the paper's, and exudyn-rigid (its own multipliers, perturbed
    runs). Two comparisons, each of one machine:

    1. the case's idealization: every rigid model that implements it, mode by mode, at the
       centres of the open first-order zones (principal nu1, sum, principal nu2; quick: the
       principal nu1 zone) at the growth torque, against rigid-exact;
    2. each load law the multibody model has (driving-torque, nominal-power, constant,
       measured-power), at the principal nu1 zone's centre: exudyn-rigid against rigid-exact
       under the same law and the case's bearing law.

    Tolerance 5e-4 per revolution, mode by mode: twice exudyn-rigid's step error in the sum
    zone, a twentieth of the smallest difference between two laws. Eq 21 is set beside (not counted): it is the
    linearization about the undeflected shaft to first order in the joint angles, and its
    distance from the exact model (3-14 % of the laboratory's zone I growth at 10/10 deg,
    depending on the law) is what the linear models leave out."""
    g = points.growth_gamma(case)
    pts = {k: v for k, v in points.growth_points(case, g).items() if not k.startswith("stable")}
    if quick:
        pts = dict(list(pts.items())[:1])
    zone1_name, zone1 = next(iter(pts.items()))
    ref_model = RigidExactHooke(case)
    rigid = {"exudyn-rigid": make_multibody("exudyn-rigid", case)}
    if case.load_law == "driving-torque" and case.load == "follower":
        rigid["rigid-nonlinear"] = RigidNonlinear(case)
    machines = {"the case's": machine(ref_model, *rigid.values())}
    verdicts, metrics, not_run = [], {}, []
    exact = {nu: orbit_multipliers(ref_model, nu, g) for nu in pts.values()}
    try:
        mb = dict(zip(pts.values(), mb_floquet.period_maps(rigid["exudyn-rigid"],
                                                           [(nu, g) for nu in pts.values()],
                                                           step_check=False)))
        mb_failure = None
    except UjointError as exc:
        mb, mb_failure = {}, f"exudyn-rigid Floquet failed: {exc}"
    for pname, nu in pts.items():
        ref = exact[nu]
        row = metrics.setdefault(pname, {"nu": nu, "gamma": g, "orbit_deg": ref.settings[
            "orbit_deg"], "rigid-exact": ref.growth_per_revolution[:2].tolist()})
        verdicts += mode_verdicts(f"{pname}, nu = {nu:.5g}", mb.get(nu), ref, ANGLED_TOLERANCE,
                                  "exudyn-rigid", "rigid-exact", mb_failure)
        row["exudyn-rigid"] = None if nu not in mb else mb[nu].growth_per_revolution[:2].tolist()
        if "rigid-nonlinear" in rigid:
            nl = orbit_multipliers(rigid["rigid-nonlinear"], nu, g)
            verdicts += mode_verdicts(f"{pname}, nu = {nu:.5g}", nl, ref, ANGLED_TOLERANCE,
                                      "rigid-nonlinear (eqs 19-20)", "rigid-exact")
            row["rigid-nonlinear"] = nl.growth_per_revolution[:2].tolist()
        eq21 = multipliers(RigidLinear(case), nu, g)
        row["eq 21"] = eq21.growth_per_revolution[:2].tolist()
        verdicts.append(V.rel(f"{pname}: eq 21 (first order in the joint angles)",
                              float(np.max(eq21.growth_per_revolution)),
                              float(np.max(ref.growth_per_revolution)), 0.05, "rigid-exact",
                              unit="/rev", beside=True))
    laws = {}
    for law in MULTIBODY_LAWS:
        c = case.with_idealization(load_law=law)
        if law == case.load_law:
            continue
        try:
            em, rm = make_multibody("exudyn-rigid", c), RigidExactHooke(c)
        except InputError as exc:  # a law one of them does not implement: not a comparison
            not_run.append((f"load law {law}", str(exc)))
            continue
        machines[f"load law {law}"] = machine(rm, em)
        laws[law] = (rm, em)
    law_mb = {}
    if laws:
        try:
            law_mb = dict(zip(laws, [r for law in laws for r in mb_floquet.period_maps(
                laws[law][1], [(zone1, g)], step_check=False)]))
            law_failure = None
        except UjointError as exc:
            law_failure = f"exudyn-rigid Floquet failed: {exc}"
    for law, (rm, em) in laws.items():
        ref = orbit_multipliers(rm, zone1, g)
        meas = law_mb.get(law)
        verdicts += mode_verdicts(f"{zone1_name}, load law {law}", meas, ref, ANGLED_TOLERANCE,
                                  "exudyn-rigid", "rigid-exact",
                                  None if meas is not None else law_failure)
        metrics[f"load law {law}"] = {"nu": zone1, "rigid-exact":
                                      ref.growth_per_revolution[:2].tolist(),
                                      "exudyn-rigid": None if meas is None else
                                      meas.growth_per_revolution[:2].tolist()}
    res = CheckResult(
        name="angled-joint", case=case.name,
        models=["rigid-exact", *rigid, "eq 21 (beside)"], metrics=metrics,
        tolerance=f"{ANGLED_TOLERANCE:g} per revolution, mode by mode", verdicts=verdicts,
        details={"gamma": g, "joint_deg": [math.degrees(case.alpha0),
                                           math.degrees(case.delta0)]},
        machines=machines, not_run=not_run)
    res.summary = V.worst(verdicts).describe() if verdicts else "no verdict"
    res.figure = _angled_figure(case, out, g, metrics, res.passed)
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
    styles = {"rigid-exact": ("o", "C0"), "exudyn-rigid": ("s", "C1"),
              "rigid-nonlinear": ("^", "C2"), "eq 21": ("x", "0.4")}
    for j, (name, (mk, col)) in enumerate(styles.items()):
        ys = [max(metrics[k][name]) if metrics[k].get(name) else np.nan for k in keys]
        if np.any(np.isfinite(ys)):
            ax.plot(x + 0.08 * j, ys, mk, color=col, ms=6, mfc="none", mew=1.5, ls="none",
                    label=name + (" (beside: first order in the joint angles)"
                                  if name == "eq 21" else ""))
        if name in ("exudyn-rigid", "rigid-nonlinear"):
            dev = [max(abs(a - b) for a, b in zip(metrics[k][name], metrics[k]["rigid-exact"]))
                   if metrics[k].get(name) else np.nan for k in keys]
            ax2.semilogy(x + 0.08 * j, np.maximum(dev, 1e-9), mk, color=col, ms=6, mfc="none",
                         mew=1.5, ls="none", label=f"{name} against rigid-exact")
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
    _mark(ax, passed)
    fig.tight_layout()
    name = f"angled_joint_{case.name}.png"
    save(ax, out / name)
    return name


# ---- 4. a zone edge from simulation ---------------------------------------------------------
EDGE_XTOL = 1e-4     # bisection stops when the bracket is this narrow (in nu)
EDGE_TOLERANCE = 2e-4  # the verdict: simulated edge against the monodromy edge, in nu
EDGE_REVOLUTIONS = 40
FLOQUET_EDGE_TOLERANCE = 1e-4  # the multibody model's own edges (root of rho - 1), in nu
FLOQUET_EDGE_XTOL = 1e-6


def _edge_applies(case):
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
        return None, len(first), (f"exudyn-rigid is stable at the inner start nu = "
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
def zone_edge(case: Case, out: Path, quick: bool) -> CheckResult:
    """Both edges of the principal nu1 zone (straight joint, the growth check's torque)
    found on exudyn-rigid alone, in two independent ways, each starting from the rest
    frequency nu_n1 (inside) and, per side, the nearest of nu_n1 (1 -+ 0.04, 0.08, 0.15,
    0.25) that exudyn-rigid finds stable (outside): placed without the reference.

    1. Roots of its own spectral radius (:func:`floquet_edges`: multipliers from perturbed
       runs of one period, :mod:`multibody.floquet`; Brent's method to 1e-6). Tolerance
       1e-4 in nu.
    2. Bisection on the sign of its measured growth (runs of 8 e-folds of the rate inside
       the zone, 10..40 revolutions, 1e-5 rad start, three points per edge per round), the
       bracket narrowed to 1e-4 and the edge interpolated in it. Tolerance 2e-4 in nu.

    Reference: the monodromy edges of the reduced rigid model (root finding, 1e-7). A run
    that fails, or a start point of the wrong sign, fails the check as a model failure."""
    sc = straight(case)
    gamma = points.growth_gamma(case)
    inner, lower, upper = points.edge_brackets(case, gamma)
    iv = points.zone(case, gamma)
    ref = {"lower": iv["nu_lo"], "upper": iv["nu_hi"]}
    m = make_multibody("exudyn-rigid", about_the_axis(sc))

    # long enough for the sign (8 e-folds of the growth inside), short enough not to outgrow
    # the model's sanity bound from the 1e-5 rad start
    inner_rate = float(floquet(RigidLinear(sc), inner, gamma).growth_per_revolution()[0])
    revs = int(np.clip(8.0 / max(inner_rate, 1e-9), 10, EDGE_REVOLUTIONS))

    def growth_at(nus):
        done = simulate_all([_growth_run("exudyn-rigid", m, nu, gamma, revs)
                             for nu in nus], label=f"zone edge {case.name}")
        return [None if isinstance(r, Failed) else _growth_of(r)[1].growth_per_revolution
                for r in done]

    f_edges, f_evals, f_failure = floquet_edges(m, gamma, inner, lower, upper)
    edges, samples, failure = bisect_edges(growth_at, inner, lower, upper)
    verdicts = [V.absolute(f"{k} edge: exudyn-rigid (Floquet root)",
                           None if f_edges is None else f_edges[k], ref[k],
                           FLOQUET_EDGE_TOLERANCE, "rigid monodromy", failure=f_failure)
                for k in ("lower", "upper")]
    verdicts += [V.absolute(f"{k} edge: exudyn-rigid (bisection)",
                            None if edges is None else edges[k], ref[k], EDGE_TOLERANCE,
                            "rigid monodromy", failure=failure) for k in ("lower", "upper")]
    res = CheckResult(
        name="zone-edge", case=case.name, models=["rigid monodromy", "exudyn-rigid"],
        machines={"exudyn-rigid against eq 21": machine(RigidLinear(sc), m, note=AXIS_NOTE,
                                                        equivalent=AXIS_EQUIVALENT)},
        metrics={"monodromy": ref, "exudyn-rigid (Floquet root)": f_edges,
                 "exudyn-rigid (bisection)": edges},
        tolerance=f"{FLOQUET_EDGE_TOLERANCE:g} in nu (Floquet root), {EDGE_TOLERANCE:g} "
                  "(bisection of fitted growth)",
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
    ax.plot([], [], "ko", ms=4, label=f"exudyn-rigid runs ({len(good)}): dots grew, open squares decayed")
    for k, v, vf in zip(("lower", "upper"), verdicts[2:], verdicts[:2]):
        ax.axvline(ref[k], color="C0", lw=0.8, ls="--", label="monodromy edge" if k == "lower" else None)
        if edges is not None:
            ax.axvline(edges[k], color=_colour(v.passed), lw=1.2,
                       label="exudyn-rigid edge (bisection)" if k == "lower" else None)
        if f_edges is not None:
            ax.plot([f_edges[k]], [gamma], marker="D", ms=7, mfc="none",
                    mec=_colour(vf.passed), ls="none",
                    label="exudyn-rigid edge (Floquet root)" if k == "lower" else None)
        ax.axvspan(ref[k] - EDGE_TOLERANCE, ref[k] + EDGE_TOLERANCE, color="C0", alpha=0.15,
                   label=f"tolerance +-{EDGE_TOLERANCE:g}" if k == "lower" else None)
    ax.legend(fontsize=7, loc="upper left")
    _finish(ax, res, out, "zone_edge")
    return res


# ---- 5. non-linear response -----------------------------------------------------------------
# "bounded": below 80 deg; the multibody run's sanity bound is set to the same angle so that
# it judges a large bounded response (35 deg) by the verdict, not by its default l / 2
BOUNDED_DEG = 80.0
BOUNDED = math.sin(math.radians(BOUNDED_DEG))


def _nonlinear_applies(case):
    points.nonlinear_point(case)


@check("nonlinear", applies=_nonlinear_applies)
def nonlinear(case: Case, out: Path, quick: bool) -> CheckResult:
    """A parametric resonance limited by the bearing's non-linearity: straight joint, 1 deg
    start, the case's bearing and load laws in every model, in the principal nu1 zone at a
    quarter of the growth torque (the paper's laboratory: Fig 15's point, Gamma = 0.0002,
    nu = 0.067). Reduced linear: unbounded (its per-revolution peak grows by a factor at
    least 100 from its smallest to its last); the reduced non-linear model (eqs 19-20 under
    the paper's law, the exact Hooke joint under any other) and exudyn-rigid: bounded (below
    80 deg), peak |gamma| within a tolerance of 10 % of each other. The paper's Fig 15
    (about 43 deg) is set beside for its laboratory (not counted)."""
    sc = straight(case)
    nu, g = points.nonlinear_point(case)
    rate = float(floquet(RigidLinear(sc), nu, g).growth_per_revolution()[0])
    if rate <= 0:
        raise NotApplicable(f"the rigid model is stable at nu = {nu:.5g}, Gamma = {g:.3g}: no "
                            "parametric resonance to limit")
    # long enough for the unstable mode to outgrow the decay of the rest of the 1 deg start
    # by 1e3 (ln 1e3 = 6.9 e-folds, 30 % margin); Fig 15's 150 revolutions for the paper's
    lin_revs = 150 if paper.machine(case) == "laboratory" else int(np.clip(9.0 / rate, 150, 3000))
    revs = 300 if quick else 600
    if paper.machine(case) != "laboratory":  # saturation takes a few e-folds of the growth
        revs = int(np.clip(15.0 / rate, revs, 1200))
    one = math.radians(1.0)
    lin_m, nl_m = RigidLinear(sc), reduced_nonlinear(sc)
    mb_m = make_multibody("exudyn-rigid", sc, ramp_revolutions=0.0)
    lin, nl, mb = simulate_all([
        Run(lin_m, nu, g, lin_revs, start_state(lin_m, one, one)),
        Run(nl_m, nu, g, revs, start_state(nl_m, one, one)),
        Run(mb_m, nu, g, revs, start_state(mb_m, one, one), allow_failure=True,
            max_deflection=BOUNDED * case.length)],
        label=f"nonlinear {case.name}")
    ref_name = nl_m.name
    peaks = {ref_name: math.degrees(nl.peak("gamma")),
             "exudyn-rigid": None if isinstance(mb, Failed) else math.degrees(mb.peak("gamma"))}
    # unbounded: the final per-revolution peak over the smallest one (the start's stable
    # part decays first, so the peak over the start's 1 deg would understate it)
    _, env_lin = envelope(lin, ("gamma",))
    growth_lin = float(env_lin[-1] / env_lin.min())
    verdicts = [V.rel("peak |gamma|: exudyn-rigid", peaks["exudyn-rigid"], peaks[ref_name],
                      0.10, ref_name, unit="deg", failure=_failure(mb)),
                V.at_least(f"rigid-linear growth factor over {lin_revs} rev", growth_lin, 100.0),
                *[V.at_most(f"peak |gamma|: {k} (bounded)", v, BOUNDED_DEG, unit="deg",
                            failure=_failure(mb) if k == "exudyn-rigid" else None)
                  for k, v in peaks.items()]]
    if paper.machine(case) == "laboratory":
        verdicts += [V.rel(f"peak |gamma|: {k}", v, paper.FIG15["amplitude_deg"], 0.10,
                           "the paper's Fig 15", unit="deg", counts=False,
                           failure=_failure(mb) if k == "exudyn-rigid" else None)
                     for k, v in peaks.items()]
    res = CheckResult(
        name="nonlinear", case=case.name, models=["rigid-linear", ref_name, "exudyn-rigid"],
        machines={"all": machine(lin_m, nl_m, mb_m)},
        metrics={f"rigid-linear growth factor ({lin_revs} rev)": growth_lin,
                 **{f"{k} peak gamma deg": v for k, v in peaks.items()}},
        tolerance="10 % between the non-linear models", verdicts=verdicts,
        details={"nu": nu, "gamma": g, "revolutions": revs, "floquet_rate_per_rev": rate},
        summary=(f"nu = {nu:.5g}, Gamma = {g:.3g}: linear x{growth_lin:.3g} in {lin_revs} "
                 "revolutions; non-linear peaks " + ", ".join(
                     f"{k} {v:.2f} deg" if v is not None else f"{k} failed"
                     for k, v in peaks.items())
                 + (" (paper 43)" if paper.machine(case) == "laboratory" else "")))
    ax = _axes(None)
    for r, style, tag in ((nl, "C0-", "reduced non-linear"), (mb, "C1--", "exudyn-rigid")):
        if isinstance(r, Failed):
            continue
        rev, env = envelope(r, ("gamma",))
        ax.plot(rev, np.degrees(env), style, lw=1.4, label=f"{tag}: peak |gamma| per revolution")
    p0 = peaks[ref_name]
    ax.axhspan(0.9 * p0, 1.1 * p0, color="C0", alpha=0.12,
               label=f"tolerance: +-10 % of the {ref_name} peak")
    if paper.machine(case) == "laboratory":
        ax.axhline(paper.FIG15["amplitude_deg"], color="0.4", ls=":", lw=1,
                   label="the paper's Fig 15 (not counted)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("|gamma| (deg)")
    ax.set_title(f"{case.name}: bounded parametric resonance, nu = {nu:.4g}, Gamma = {g:.3g}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    _finish(ax, res, out, "nonlinear")
    return res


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
    return V.rel(metric, peaks[model], peaks[reference], 0.01, reference_name or reference,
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
    m = {"rigid-linear": RigidLinear(case), nl.name: nl,
         "exudyn-rigid": make_multibody("exudyn-rigid", case if not small else
                                        about_the_axis(case))}
    if not quick:
        m["flexible"] = FlexibleLinear(case, 3)
        m["exudyn-beam"] = make_multibody("exudyn-beam", case, elements=16)
    return m, note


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
    revolutions) and mid-span amplitudes (paper 0.70 flexible, 0.23 rigid, 0.53 static)."""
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
    nl_models = {k: v for k, v in _forced_models(case, True)[0].items() if k != "rigid-linear"}
    nl_ref = next(k for k in nl_models if k != "exudyn-rigid")
    c_nl, p_nl = _curves(nl_models, grid_nl, g, revs, label=f"resonance {case.name}")
    verdicts = [_peak_verdict(f"peak nu, 1 deg joint: {k}", p_small, k, "rigid-linear")
                for k in p_small if k != "rigid-linear"]
    verdicts.append(_peak_verdict("peak nu, case's joint: exudyn-rigid", p_nl, "exudyn-rigid",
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
        grid3 = points.resonance_speed(FlexibleLinear(case, 3), 2) * (
            1 + np.linspace(-0.012, 0.012, 5))
        bending = {k: small_models[k] for k in ("flexible", "exudyn-beam")}
        c3, p3 = _curves(bending, grid3, g, revs, "U@0.5",
                         label=f"resonance bending {case.name}")
        verdicts.append(_peak_verdict("peak nu, bending, 1 deg joint: exudyn-beam", p3,
                                      "exudyn-beam", "flexible"))
        details.update(grid_bending=grid3.tolist(), curves_bending_mm=c3, peaks_bending=p3)
    if paper.machine(case) == "laboratory":
        verdicts.append(V.rel("peak nu, 1 deg joint: rigid-linear", p_small["rigid-linear"], nu_c,
                              0.01, "the paper's candidate nu_n2/2", counts=False,
                              failure=None if p_small["rigid-linear"] else "not bracketed"))
    mb = make_multibody("exudyn-rigid", case)
    nl = reduced_nonlinear(case)
    at = {"rigid-linear": RigidLinear(case), nl.name: nl,
          "exudyn-rigid": mb, "flexible": FlexibleLinear(case, 3)}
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
    for ref in (p_small["rigid-linear"], p_nl[nl_ref]):
        if ref is not None:
            ax.axvspan(0.99 * ref, 1.01 * ref, color="0.85", zorder=0)
    ax.plot([], [], "s", color="0.85", label="tolerance: +-1 % around each reference peak")
    for v in verdicts:
        if v.counts and "bending" not in v.metric and not v.model_failure:
            ax.axvline(v.value, color=_colour(v.passed), lw=0.8, ls=":")
    if paper.machine(case) == "laboratory":
        ax.axvline(nu_c, color="k", ls="-.", lw=0.8, label=f"paper candidate {nu_c}")
    ax.set_xlabel("speed ratio nu (dotted: the compared peaks, green pass, red fail)")
    ax.set_ylabel("largest bearing-end displacement, 60 rev (mm)")
    ax.set_title(f"{case.name}: forced resonance near nu_n2 / 2, Gamma = {g:.3g}", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper left")
    ax.grid(alpha=0.3)
    _finish(ax, res, out, "forced")
    return res


# ---- 7. flutter ------------------------------------------------------------------------------
@check("flutter")
def flutter(case: Case, out: Path, quick: bool) -> CheckResult:
    """With C = 0 (straight joint) and a follower or axial load the rigid system flutters at
    every point; exudyn-rigid must grow at the Floquet rate at a sample point (nu = 3 nu_n1,
    Gamma = 0.5 gamma_max), tolerance 5 % (the rate is ~1e-4 per revolution, so 1024 steps
    per revolution keep the integrator's damping below 1 % of it). A semitangential load has
    no circulatory term: the undamped system is conservative, and exudyn-rigid's growth there
    must stay below 1e-4 per revolution in magnitude. With the case's damping, at the four corners of
    the practical box (the low-speed side taken at nu = 0.2 nu_n1) exudyn-rigid must decay
    exactly where the Floquet engine says so (sign agreement); a run that fails is a model
    failure, never "unstable too"."""
    sc = straight(case)
    und = sc.replace(cx=0.0, cy=0.0)
    nu1 = points.rest_frequencies(case)[0]
    nu_s, g_s = 3.0 * nu1, 0.5 * case.gamma_max
    ref = float(floquet(RigidLinear(und), nu_s, g_s).growth_per_revolution()[0])
    m0 = make_multibody("exudyn-rigid", about_the_axis(und))
    corners = [(0.2 * nu1, 0.0), (0.2 * nu1, case.gamma_max), (case.nu_max, 0.0),
               (case.nu_max, case.gamma_max)]
    m = make_multibody("exudyn-rigid", about_the_axis(sc))
    floquet_corners = [float(floquet(RigidLinear(sc), nu, gam).growth_per_revolution()[0])
                       for nu, gam in corners]
    done = simulate_all(
        [Run(m0, nu_s, g_s, 200, (PERTURBATION, PERTURBATION),
             default_settings(m0, steps_per_rev=1024), allow_failure=True)]
        + [_growth_run("exudyn-rigid", m, nu, gam, *_corner_run(fq))
           for (nu, gam), fq in zip(corners, floquet_corners)], label=f"flutter {case.name}")
    r0 = done[0]
    meas = None if isinstance(r0, Failed) else measured_growth(r0).growth_per_revolution
    what = f"undamped growth, nu = {nu_s:.4g}, Gamma = {g_s:.3g}: exudyn-rigid"
    if LOAD_TANGENT_SHARE[case.load] == 0.5:  # conservative: no flutter to measure
        verdicts = [V.at_most(what + " (magnitude; conservative load)",
                              None if meas is None else abs(meas), CONSERVATIVE_GROWTH,
                              unit="/rev", failure=_failure(r0))]
    else:
        verdicts = [V.rel(what, meas, ref, 0.05, "Floquet rigid", unit="/rev",
                          failure=_failure(r0))]
    rows = []
    for (nu, gam), res, fq in zip(corners, done[1:], floquet_corners):
        r, gm = _growth_of(res, start_rev=CORNER_START_REV)
        value = gm.growth_per_revolution if r is not None else None
        verdicts.append(V.same_sign(f"corner nu = {nu:.4g}, Gamma = {gam:.3g}: exudyn-rigid growth",
                                    value, fq, "Floquet rigid", unit="/rev", failure=_failure(res)))
        rows.append({"nu": nu, "gamma": gam, "floquet": fq, "exudyn-rigid": value,
                     **({"note": gm.note} if r is None else {})})
    unstable = [r for r in rows if r["floquet"] > 0]
    if paper.machine(case):  # the paper's claim is about flutter (eqs 35-37), not zones
        margin = max(growth_margin(RigidLinear(sc), nu, gam) for nu, gam in corners)
        verdicts.append(V.at_most("largest flutter margin (eqs 35-37) at the damped corners "
                                  "(paper: no flutter in the practical box)", margin, 0.0,
                                  counts=False))
    res = CheckResult(
        name="flutter", case=case.name, models=["floquet", "exudyn-rigid"],
        machines={"undamped": machine(RigidLinear(und), m0, note=AXIS_NOTE,
                                      equivalent=AXIS_EQUIVALENT),
                  "damped corners": machine(RigidLinear(sc), m, note=AXIS_NOTE,
                                            equivalent=AXIS_EQUIVALENT)},
        metrics={"undamped growth": {"floquet": ref, "exudyn-rigid": meas}, "corners": rows},
        tolerance="5 % of the undamped rate; sign agreement at the corners", verdicts=verdicts,
        summary=(f"undamped growth {meas if meas is None else f'{meas:.3e}'} against {ref:.3e} "
                 "per revolution; corners " + ", ".join(
                     f"({r['nu']:.3g}, {r['gamma']:g}): "
                     + (f"{r['exudyn-rigid']:+.2e}" if r["exudyn-rigid"] is not None
                        else "run failed") for r in rows)
                 + ("" if not unstable else "; unstable corners lie in parametric zones")))
    sens = material_damping_sensitivity(case)
    res.details["material_damping_sensitivity"] = sens
    res.summary += ("; the flexible shaft's flutter onset (reduced, N = "
                    f"{MATERIAL_DAMPING_TERMS}, the case's speeds, not a verdict) against "
                    "material damping: " + ", ".join(
                        f"{100 * z:g} %: " + ("none" if g is None else f"{g:.3g} (pair {p})")
                        for z, (g, p) in sens.items()))
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [3, 2]})
    if meas is not None:
        rev, env = envelope(r0)
        ax.semilogy(rev, 1e3 * env, "-", color=_colour(verdicts[0].passed), lw=1,
                    label=f"exudyn-rigid, C = 0: {meas:.3e}/rev")
        ax.semilogy(rev, 1e3 * env[-2] * np.exp(ref * (rev - rev[-2])), "k--", lw=0.8,
                    label=f"Floquet {ref:.3e}/rev +-5 % (slope)")
    ax.set_xlabel("driving revolutions")
    ax.set_ylabel("bearing-end displacement (mm)")
    ax.set_title(f"{case.name}: undamped flutter at nu = {nu_s:.4g}, Gamma = {g_s:.3g}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    _verdict_corners(ax2, rows, verdicts[1:5])
    _mark(ax2, res.passed)
    fig.tight_layout()
    res.figure = f"flutter_{case.name}.png"
    save(ax, out / res.figure)
    return res


CORNER_START_REV = 1.0  # the fit of a corner run opens after one revolution
CONSERVATIVE_GROWTH = 1e-4  # per revolution: what a fit resolves of a neutral system
MATERIAL_DAMPING_SENSITIVITY = (0.0, 0.001, 0.005)  # every report shows these
MATERIAL_DAMPING_TERMS = 6


def material_damping_sensitivity(case: Case) -> dict:
    """{zeta_m: (lowest flutter Gamma of the flexible model over the case's speeds below its
    first bending critical speed, the pair that sets it)} for the material damping ratios
    :data:`MATERIAL_DAMPING_SENSITIVITY` (the case's idealization otherwise): how much the
    flutter of the bending pairs hangs on a number that cases seldom state."""
    from reduced_models.flutter import flutter_speeds, pair_flutter_boundary

    nus = flutter_speeds(case, 8)
    out = {}
    for z in MATERIAL_DAMPING_SENSITIVITY:
        m = FlexibleLinear(case.with_idealization(material_damping_ratio=z),
                           MATERIAL_DAMPING_TERMS)
        r = pair_flutter_boundary(m, nus, gamma_max=1.0)
        sub = nus < r.pair_nu_n[1, 0] if len(r.pair_nu_n) > 1 else np.ones(len(nus), bool)
        t = np.min(r.gamma_f[sub], axis=0)
        p = int(np.argmin(t))
        out[z] = (float(t[p]) if np.isfinite(t[p]) else None, p)
    return out


def _corner_run(rate: float):
    """(revolutions, start amplitude) of a corner run: long enough to show its sign, short
    and small enough not to outgrow the sanity bound. Where Floquet says it decays: 60
    revolutions from 1e-5 rad. Where it grows: 8 e-folds, at least the 6 revolutions the
    fit needs (10 periods after the first revolution, 7), at most 60; a growth too fast for
    that (a light shaft's low-speed corner: 2.3 per revolution) starts smaller, so that it
    ends near 1e-5 e^8 = 3e-2 rad (floor 1e-8 rad, where Newton's tolerance is still 1 %
    of the forces)."""
    if not rate > 0:
        return 60, PERTURBATION
    revs = int(np.clip(8.0 / rate, 7, 60))
    return revs, max(1e-8, PERTURBATION * math.exp(-max(0.0, rate * revs - 8.0)))


def _verdict_corners(ax, rows, verdicts):
    """The corners: Floquet and exudyn-rigid growth side by side (same sign required)."""
    x = np.arange(len(rows))
    ax.bar(x - 0.18, [r["floquet"] for r in rows], width=0.35, color="C0", label="Floquet rigid")
    ax.bar(x + 0.18, [r["exudyn-rigid"] or 0.0 for r in rows], width=0.35,
           color=[_colour(v.passed) for v in verdicts], label="exudyn-rigid (green: same sign)")
    for i, v in enumerate(verdicts):
        if v.model_failure:
            ax.annotate("failed", (i + 0.18, 0), fontsize=7, ha="center", color=FAIL_COLOUR)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_yscale("symlog", linthresh=1e-4)
    ax.set_xticks(x)
    ax.set_xticklabels([f"nu {r['nu']:.3g}\nGamma {r['gamma']:.2g}" for r in rows], fontsize=7)
    ax.set_ylabel("growth per revolution")
    ax.set_title("damped corners of the practical box", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, axis="y")


# ---- the runner -------------------------------------------------------------------------------
def resolve(name: str) -> str:
    name = ALIASES.get(name, name)
    if name not in CHECKS:
        raise InputError(f"--only: unknown check {name!r}; choose from {', '.join(CHECKS)}")
    return name


def applicability(name: str, case: Case) -> str | None:
    """None when the check applies to the case, else the reason it cannot."""
    chk = CHECKS[resolve(name)]
    if chk.applies is None:
        return None
    try:
        chk.applies(case)
    except NotApplicable as exc:
        return str(exc)
    return None


def not_applicable(name: str, case: Case, reason: str) -> CheckResult:
    return CheckResult(name=name, case=case.name, models=[], metrics={}, tolerance="-",
                       status="not applicable", reason=reason)


def run_check(name: str, case: Case, out: Path, quick: bool = True) -> CheckResult:
    """Run one check on one case (not applicable: the reason instead); the result records
    the case's idealization, and the machines its comparisons ran."""
    name = resolve(name)
    why = applicability(name, case)
    if why is not None:
        return not_applicable(name, case, why)
    out.mkdir(parents=True, exist_ok=True)
    t, start = time.perf_counter(), len(sweep.HISTORY)
    try:
        res = CHECKS[name].run(case, out, quick)
    except NotApplicable as exc:  # found out only once the check had its numbers
        res = not_applicable(name, case, str(exc))
    res.seconds = time.perf_counter() - t
    res.work = sweep.summarize(sweep.HISTORY[start:])
    res.reference = case.reference
    res.details.setdefault("idealization", case.idealization.as_dict())
    return res


def plan(cases, only=None):
    """[(name, case, reason or None)] for every selected check on every case; InputError
    when nothing would run (an empty plan is never a pass)."""
    names = [resolve(n) for n in only] if only else list(CHECKS)
    items = [(n, c, applicability(n, c)) for c in cases for n in names]
    if not any(why is None for _, _, why in items):
        reasons = "; ".join(f"{n} on {c.name}: {why}" for n, c, why in items)
        raise InputError(f"validate: no check applies ({reasons or 'nothing selected'})")
    return items


class _Heartbeat:
    """A line every ``every`` seconds while a check runs (a CI log must not go silent)."""

    def __init__(self, progress, text, every=30.0):
        self.progress, self.text, self.every = progress, text, every
        self.stop = threading.Event()
        self.t0 = time.perf_counter()
        self.thread = threading.Thread(target=self._beat, daemon=True)

    def _beat(self):
        while not self.stop.wait(self.every):
            self.progress(f"{self.text} still running ({time.perf_counter() - self.t0:.0f} s)")

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        return False


def run_suite(cases, out: Path, quick: bool = False, only=None, progress=print,
              heartbeat: float = 30.0):
    """Run the checks on every case; writes report.md and results.json after each."""
    items = plan(cases, only)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    runnable = [(n, c) for n, c, why in items if why is None]
    k = 0
    for n, c, why in items:
        if why is not None:
            r = not_applicable(n, c, why)
            progress(f"[validate] {n} on {c.name}: not applicable ({why})")
        else:
            k += 1
            tag = f"[validate {k}/{len(runnable)}] {n} on {c.name}"
            progress(f"{tag} ...")
            try:
                with _Heartbeat(progress, tag, heartbeat):
                    r = run_check(n, c, out, quick)
            except UjointError as exc:  # a solver that fails fails the check, loudly
                r = CheckResult(name=n, case=c.name, models=[], metrics={}, tolerance="-",
                                status="error", reason=f"the check could not run: {exc}")
            progress(f"{tag}: {r.status if not r.failed else r.status.upper()} "
                     f"({r.seconds:.0f} s)")
        results.append(r)
        write_results(out, results, quick)
    return results


def write_results(out: Path, results, quick):
    doc = {"schema": SCHEMA, "quick": quick,
           "summary": {s: sum(r.status == s for r in results)
                       for s in ("pass", "fail", "error", "not applicable")},
           "checks": [r.to_dict() for r in results]}
    atomic_write(out / "results.json", json.dumps(strict_json(doc, fallback=str), indent=1, allow_nan=False))
    atomic_write(out / "report.md", render(results, quick))


def load_results(path) -> dict:
    """results.json back as a dict (schema checked)."""
    doc = json.loads(Path(path).read_text())
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        raise InputError(f"{path}: not a ujoint validate results file of schema {SCHEMA}")
    return doc


def _verdict_text(r: CheckResult) -> str:
    if r.status == "pass":
        return "pass"
    if r.status == "not applicable":
        return "n/a"
    return f"**{r.status.upper()}**"


def _paper_cell(v) -> str:
    if v.model_failure:
        return f"{v.metric}: model failure"
    ref = f" ({v.reference_name} {float(v.reference):.4g})" if v.reference is not None else ""
    return f"{v.metric} {float(v.value):.4g}{ref}"


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _machine_text(ideal: dict, case_ideal: dict | None) -> str:
    """An idealization, as the fields that differ from the case's (or in full)."""
    if case_ideal is None:
        return "; ".join(f"{k} {v}" for k, v in ideal.items())
    diff = {k: v for k, v in ideal.items() if case_ideal.get(k) != v}
    return "the case's" if not diff else "the case's, except " + "; ".join(
        f"{k} {v}" for k, v in diff.items())


def render(results, quick, cases=None) -> str:
    """report.md: the one-screen summary first, then each check with its verdicts and figure.
    Each case's idealization heads the report (``cases``: name -> idealization dict, else
    from the results), and each check says which machine each of its comparisons ran."""
    n = {s: sum(r.status == s for r in results) for s in ("pass", "fail", "error", "not applicable")}
    head = (f"{n['pass']} passed, {n['fail']} failed, {n['error']} could not run, "
            f"{n['not applicable']} not applicable")
    if cases is None:
        cases = {r.case: r.details.get("idealization") for r in results
                 if r.details.get("idealization")}
    ideal_lines = []
    for name, ideal in cases.items():
        text = "; ".join(f"{k} {v}" for k, v in ideal.items())
        ideal_lines.append(f"Idealization of **{name}** (every comparison runs one machine; "
                           f"where a row runs another, it says so): {text}.")
    lines = ["# Cross-validation report" + (" (quick)" if quick else ""), "", *ideal_lines,
             "", f"**{head}.**", "",
             "| check | case | verdict | key figure (the verdict closest to failing, or why not run) | the paper |",
             "|---|---|---|---|---|"]
    for r in results:
        # the paper's column only for the paper's machines; another case's comparisons with
        # the paper's formulas (eq 6) are in its details
        pv = r.paper_verdicts if r.reference else []
        ptxt = "-" if not pv else ("agrees" if r.paper_agrees else "differs") + ": " + "; ".join(
            _paper_cell(v) for v in ([x for x in pv if not x.passed] or pv)[:2])
        lines.append(f"| {r.name} | {r.case} | {_verdict_text(r)} | {_cell(r.key_figure())} | "
                     f"{_cell(ptxt)} |")
    lines.append("")
    for r in results:
        doc = CHECKS[r.name].doc if r.name in CHECKS else ""
        lines += [f"## {r.name} ({r.case}): {_verdict_text(r)}", "", " ".join(doc.split()), ""]
        if r.reason:
            lines += [f"**{'Not applicable' if r.status == 'not applicable' else 'Reason'}:** "
                      f"{r.reason}", ""]
        case_ideal = cases.get(r.case)
        for group, mach in r.machines.items():
            note = f" ({mach['note']})" if mach.get("note") else ""
            lines.append(f"Machine of {group} ({', '.join(mach['models'])}): "
                         f"{_machine_text(mach['idealization'], case_ideal)}{note}.")
        for row, why in r.not_run:
            lines.append(f"Not run, {row}: {why}")
        if r.machines or r.not_run:
            lines.append("")
        if r.verdicts:
            lines += ["| metric | value | reference | tolerance | deviation | verdict |",
                      "|---|---|---|---|---|---|"]
            for v in r.verdicts:
                val = "model failure: " + (v.failure or "no value") if v.model_failure \
                    else f"{float(v.value):.6g} {v.unit}"
                refv = f"{v.reference_name} {float(v.reference):.6g}" if v.reference is not None \
                    and math.isfinite(v.reference) else v.reference_name or "-"
                tol = {"rel": lambda t: f"{100 * t:.3g} %", "abs": lambda t: f"{t:.3g} {v.unit}",
                       "at_most": lambda t: f"<= {t:.3g}", "at_least": lambda t: f">= {t:.3g}",
                       "same_sign": lambda t: "same sign"}[v.comparison](v.tolerance)
                dev = "-" if v.deviation is None or v.comparison not in ("rel", "abs") else (
                    f"{100 * v.deviation:.3g} %" if v.comparison == "rel" else f"{v.deviation:.3g}")
                word = "pass" if v.passed else "**FAIL**"
                if not v.counts:
                    word = ("agrees" if v.passed else "differs") + (
                        " (beside, not counted)" if v.beside else " (paper, not counted)")
                lines.append(f"| {_cell(v.metric)} | {_cell(val)} | {_cell(refv)} | {tol} | {dev} | "
                             f"{word} |")
            lines.append("")
        if r.summary:
            lines += [f"Result: {r.summary}", ""]
        if r.work.get("chunks"):
            w = r.work
            lines += [f"Work: {w['chunks']} chunks in {w['sweeps']} sweeps, {w['cached']} from "
                      f"the cache ({', '.join(w['backend'])}); {r.seconds:.0f} s.", ""]
        if r.figure:
            lines += [f"![{r.name}]({r.figure})", ""]
    return "\n".join(lines)
