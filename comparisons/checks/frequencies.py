"""Check 1: natural frequencies at rest, every model against its reference."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons import paper
from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import colour, finish
from comparisons.machines import machine
from comparisons.tolerances import tolerance
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.frequencies import natural_frequencies
from ujoint import models
from ujoint.cases import Case
from ujoint.errors import SolverError
from ujoint.plotting import _axes

TOL = tolerance("frequencies", "between models")


def compared() -> list:
    """(row, reference row, modes, options, reference options) of every registered model
    whose row declares a ``frequency_reference``, in table order."""
    out = []
    for spec in models.MODELS.values():
        if spec.frequency_reference is not None and spec.supports("frequencies"):
            ref, modes, own, ref_options = spec.frequency_reference
            out.append((spec, models.get(ref), modes, dict(own), dict(ref_options)))
    return out


def compared_options(name: str) -> dict:
    """The factory options this check runs model ``name`` with (as a compared model, else
    as a reference; none where it is neither)."""
    for spec, ref, _, own, ref_options in compared():
        if spec.name == name:
            return own
    for spec, ref, _, own, ref_options in compared():
        if ref.name == name:
            return ref_options
    return {}


def _label(spec, options) -> str:
    """``flexible N=4``, ``exudyn-beam (Rayleigh, 64 el)``: the model and its options."""
    options = dict(options)
    name = spec.name + (f" N={options.pop('terms')}" if "terms" in options else "")
    order = sorted(options, key=lambda k: (k != "beam_theory", k != "elements", k))
    text = ", ".join(str(options[k]).capitalize() if k == "beam_theory" else
                     f"{options[k]:g} el" if k == "elements" else f"{k}={options[k]}"
                     for k in order)
    return f"{name} ({text})" if text else name


@check("frequencies")
def frequencies(case: Case, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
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
    m = {rigid.name: natural_frequencies(rigid).nu_n[:2].tolist()}
    flex = {n: FlexibleLinear(unloaded, n) for n in (1, 2, 3, 4)}
    for n, f in flex.items():
        m[f"{f.name} N={n}"] = natural_frequencies(f).nu_n[:4].tolist()
    built, verdicts = [rigid, *flex.values()], []
    # every registered model that declares its reference, against it (the registry's rows)
    for spec, ref, modes, own, ref_options in compared():
        pair = []
        for row, options in ((spec, own), (ref, ref_options)):
            label = _label(row, options)
            if label not in m:
                model = models.make(row.name, unloaded, **options)
                built.append(model)
                m[label] = row.analysis("frequencies")(model).nu_n[:modes].tolist()
            pair.append(label)
        a, b = (m[k] for k in pair)
        if min(len(a), len(b)) < modes:
            raise SolverError(f"{pair[0]} / {pair[1]}: fewer than {modes} modes at rest")
        verdicts += [V.rel(f"nu_n{i + 1}: {pair[0]}", a[i], b[i], TOL, pair[1])
                     for i in range(modes)]
    # reported, not compared: shear, absent from the paper's models
    beam = models.make(models.EXUDYN_BEAM, unloaded, elements=64, beam_theory="timoshenko")
    built.append(beam)
    m[_label(models.get(beam.name), {"elements": 64, "beam_theory": "timoshenko"})] = \
        models.get(beam.name).analysis("frequencies")(beam).nu_n[:4].tolist()
    ref = paper.NATURAL_FREQUENCIES.get(paper.machine(case))
    if ref:
        verdicts += [V.rel(f"nu_n{i + 1}: {k}", m[k][i], ref[i], 0.01, "paper", counts=False)
                     for k, n in ((models.EXUDYN_RIGID, 2), (f"{models.FLEXIBLE} N=4", 4))
                     for i in range(n)]
    res = CheckResult(name="frequencies", case=case.name, models=list(m), metrics=m,
                      tolerance="1 % between models (rigid-like and bending modes)",
                      verdicts=verdicts,
                      machines={"at rest, unloaded": machine(
                          *built, note="at rest and unloaded: the load law does not act")})
    ax = _axes(None, figsize=(9.5, 3.8))
    series = {}
    for v in verdicts:
        series.setdefault((v.metric.split(": ", 1)[1], v.reference_name, v.counts), []).append(v)
    for j, ((label, refname, counts), vs) in enumerate(series.items()):
        x = np.array([int(v.metric.split(":")[0][4:]) for v in vs]) + 0.12 * (j - 1)
        y = [100 * (v.value / v.reference - 1) for v in vs]
        if counts:
            ax.scatter(x, y, c=[colour(v.passed) for v in vs], marker="os"[j % 2], s=30,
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
    finish(ax, res, out, "frequencies")
    w = V.worst(verdicts)
    res.summary = f"largest model-model deviation {100 * w.deviation:.3f} % ({w.metric})" \
        if w.deviation is not None else w.describe()
    return res
