"""Cross-model assertions for a user's own pytest suite.

Each helper takes a case (a :class:`ujoint.cases.Case`, a built-in name or a TOML path) and
raises ``AssertionError`` with the numbers (metric, value, reference, deviation, tolerance)
when the models disagree. The named checks of ``ujoint validate`` are available one by one
(:func:`assert_check`: ``frequencies``, ``kinematics``, ``growth``, ``zone-edge``,
``nonlinear``, ``forced``, ``flutter``; on a driveline ``driveline-kinematics``, ``-residual``,
``-frequencies``, ``-growth``, ``-zones``, ``-flutter``), with the same points (derived from the case) and
tolerances as the suite; the finer helpers compare two models at a point you choose.

A check that does not apply to the case (e.g. ``forced`` on a straight joint) skips the
test with the reason when run under pytest (``skip_not_applicable=True``), else fails.

The pytest plugin (:mod:`comparisons.pytest_plugin`, installed with the package) adds
``--ujoint-case PATH`` (repeatable) and the ``ujoint_case`` fixture, parametrized over the
given cases, so that one test file runs on every driveline you pass::

    from comparisons.testing import assert_check, assert_frequencies

    def test_rigid_models_agree(ujoint_case):
        assert_frequencies(ujoint_case, "exudyn-rigid", "rigid-linear", modes=2)

    def test_zone_edges(ujoint_case, tmp_path):
        assert_check("zone-edge", ujoint_case, out=tmp_path)
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from reduced_models import RigidLinear
from reduced_models.stability import floquet
from ujoint import models
from ujoint.cases import Case, load_case
from ujoint.errors import InputError

from . import verdicts as V
from .checks.frequencies import compared_options
from .runs import simulate_all
from .validate import CHECKS, growth_of, growth_revolutions, growth_run, growth_verdict, resolve, run_check


def _case(case) -> Case:
    return case if isinstance(case, Case) else load_case(case)


def _machine(case):
    """A case or a driveline as itself (a name or a path: whichever the file is)."""
    from ujoint.driveline_case import Driveline, load_machine

    return case if isinstance(case, (Case, Driveline)) else load_machine(case)


def _fail_unless(verdicts, what):
    # pytest hides the helpers' frames: the message carries the verdict
    __tracebackhide__ = True
    bad = [v for v in verdicts if v.counts and not v.passed]
    if bad:
        raise AssertionError(f"{what}: " + "; ".join(v.describe() for v in bad))


def assert_check(name: str, case, quick: bool = True, out=None, skip_not_applicable=True):
    """Run the named check of ``ujoint validate`` on ``case``; AssertionError listing every
    failed verdict. Returns the :class:`comparisons.validate.CheckResult`. A driveline
    (a file with ``[[joint]]`` tables, or a built-in one) takes the ``driveline-*`` checks."""
    __tracebackhide__ = True
    case = _machine(case)
    name = resolve(name)
    out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix=f"ujoint-{name}-"))
    r = run_check(name, case, out, quick=quick)
    if r.status == "not applicable":
        if skip_not_applicable:
            import pytest

            pytest.skip(f"{name} on {case.name}: {r.reason}")
        raise AssertionError(f"{name} on {case.name}: not applicable: {r.reason}")
    if r.status == "error":
        raise AssertionError(f"{name} on {case.name}: {r.reason}")
    _fail_unless(r.verdicts, f"{name} on {case.name}")
    return r


def _frequencies(case, name, modes, options=None):
    """The lowest ``modes`` nu_n at rest of the registered model ``name``; ``options``: its
    factory's (default: those its registry row compares with, see
    :func:`comparisons.checks.frequencies.compared_options`)."""
    spec = models.get(name)
    if not spec.supports("frequencies"):
        raise InputError(f"model must be one of {', '.join(models.names('frequencies'))}, "
                         f"got {name!r}")
    m = models.make(spec.name, case, **(compared_options(spec.name) if options is None else options))
    return spec.analysis("frequencies")(m).nu_n[:modes]


def assert_frequencies(case, model: str, reference: str, modes: int = 2, rtol: float = 0.01,
                       model_options=None, reference_options=None):
    """Natural frequencies at rest of ``model`` against ``reference`` (any registered models
    with frequencies), mode by mode (the lowest ``modes``), relative tolerance ``rtol``;
    ``*_options``: the models' factory options (default: the ``frequencies`` check's, e.g.
    the beam at 64 Rayleigh elements, the flexible model at 4 terms). Returns the verdicts."""
    __tracebackhide__ = True
    case = _case(case)
    a = _frequencies(case, model, modes, model_options)
    b = _frequencies(case, reference, modes, reference_options)
    if len(a) < modes or len(b) < modes:
        raise AssertionError(f"{model} / {reference}: fewer than {modes} modes")
    vs = [V.rel(f"nu_n{i + 1}: {model}", float(a[i]), float(b[i]), rtol, reference)
          for i in range(modes)]
    _fail_unless(vs, f"frequencies on {case.name}")
    return vs


def assert_growth(case, nu: float, gamma: float, model: str = models.EXUDYN_RIGID,
                  rtol: float = 0.05, revolutions: float | None = None, straight: bool = True):
    """The largest growth per revolution of ``model`` (any registered model with multipliers
    and time responses; default exudyn-rigid) at (nu, gamma) against the rigid model's
    Floquet rate, by magnitude (within ``rtol`` of it or 1e-3 per revolution, growing or
    decaying alike). The model's value is its own multipliers (its registry row's
    ``floquet``; exudyn-rigid: perturbed runs of one period, :mod:`multibody.floquet`). A
    time response (1e-5 rad start, one-period map fitted) is measured beside: where its fit
    disagrees with the same model's multipliers it is a measurement failure of the fit,
    reported by a :class:`MeasurementWarning` naming both numbers, never as the model's value.
    ``straight``: the joint angles set to zero (no forcing, as the validate growth check).
    Returns the verdict."""
    __tracebackhide__ = True
    import warnings

    case = _case(case)
    if straight:
        case = case.replace(alpha0=0.0, delta0=0.0)
    spec = models.get(model)
    if not (spec.supports("floquet") and spec.supports("simulate")):
        have = [n for n in models.names("floquet") if models.get(n).supports("simulate")]
        raise InputError(f"assert_growth: model must be one of {', '.join(have)}, got {model!r}")
    ref = float(floquet(RigidLinear(case), nu, gamma).growth_per_revolution()[0])
    m = models.make(spec.name, case)
    own = float(np.max(spec.analysis("floquet")(m, nu, gamma).growth_per_revolution))
    v = growth_verdict(f"growth at nu = {nu:g}, Gamma = {gamma:g}: {model} (its multipliers)",
                       own, ref, rtol)
    if revolutions is None:
        revolutions = growth_revolutions(ref)
    (res,) = simulate_all([growth_run(m, nu, gamma, revolutions)], label="assert_growth")
    r, g = growth_of(res)
    fit = growth_verdict(f"growth at nu = {nu:g}, Gamma = {gamma:g}: {model} (time-response fit)",
                         g.growth_per_revolution, own, rtol, None if r is not None else g.note,
                         reference_name=f"{model}'s own multipliers")
    if not fit.passed:
        warnings.warn(MeasurementWarning(
            f"measurement failure of the fit: {model}'s time response fitted "
            f"{'no rate' if g.growth_per_revolution is None else f'{g.growth_per_revolution:.4g}'}"
            f" per revolution ({g.note or 'fitted'}), its own multipliers {own:.4g} "
            f"(tolerance {fit.tolerance:.2g}); the multipliers are the model's value"), stacklevel=2)
    _fail_unless([v], f"growth on {case.name}")
    return v


class MeasurementWarning(UserWarning):
    """A time-response fit that disagrees with the same model's multipliers."""


def assert_zone_edges(case, out=None):
    """Edges of the principal nu1 zone by bisection on exudyn-rigid against the monodromy
    edges (the validate zone-edge check)."""
    __tracebackhide__ = True
    return assert_check("zone-edge", case, out=out)


def assert_forced_resonance(case, quick: bool = True, out=None):
    __tracebackhide__ = True
    return assert_check("forced", case, quick=quick, out=out)


def assert_nonlinear_amplitude(case, quick: bool = True, out=None):
    __tracebackhide__ = True
    return assert_check("nonlinear", case, quick=quick, out=out)


def assert_flutter(case, out=None):
    __tracebackhide__ = True
    return assert_check("flutter", case, out=out)


__all__ = ["MeasurementWarning", "assert_check", "assert_frequencies", "assert_growth", "assert_zone_edges",
           "assert_forced_resonance", "assert_nonlinear_amplitude", "assert_flutter", "CHECKS"]
