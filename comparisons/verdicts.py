"""Verdicts as data: what is compared, against what, how, with which tolerance.

A :class:`Verdict` holds a metric's value, the reference it is compared with (another
model, a closed form or the paper), the comparison and the tolerance, and decides
``passed`` from them alone, so a test can feed it synthetic numbers and see it fail. A value
that is missing or not finite (a run that failed, a fit that did not converge) never
passes: it is a model failure, reported as such, whatever the comparison.

Comparisons (``value`` v, ``reference`` r, ``tolerance`` t):

* ``"rel"``: ``|v - r| <= t |r|``;
* ``"abs"``: ``|v - r| <= t``;
* ``"at_most"``: ``v <= t`` (no reference; e.g. an error that must stay small, or a rate
  that must not be positive with t = 0);
* ``"at_least"``: ``v >= t`` (e.g. a growth factor that shows an unbounded response);
* ``"same_sign"``: ``v`` and ``r`` both > 0 or both < 0 (stable against unstable), t unused.

``counts`` is False for comparisons with the paper: they are reported beside the verdict
of the check (several of the paper's numbers are known to be off, README), never in it.
``beside`` marks a comparison that is reported for information and is not the paper's
either (e.g. a first-order model set beside the exact ones): it never counts.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

from ujoint import options

COMPARISONS = ("rel", "abs", "at_most", "at_least", "same_sign")


def _finite(x) -> bool:
    try:
        return x is not None and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


@dataclass(frozen=True)
class Verdict:
    metric: str
    value: float | None
    comparison: str
    tolerance: float | None = None
    reference: float | None = None
    reference_name: str = ""
    unit: str = ""
    counts: bool = True
    failure: str | None = None  # why the value is missing: a model failure
    beside: bool = False  # for information only (not counted, not the paper's)

    def __post_init__(self):
        if self.beside:
            object.__setattr__(self, "counts", False)
        if self.comparison not in COMPARISONS:
            raise ValueError(f"comparison must be one of {COMPARISONS}, got {self.comparison!r}")
        if (self.comparison in ("rel", "abs", "same_sign") and not _finite(self.reference)
                and self.failure is None):
            # the reference model failed: the check cannot pass, and says so
            object.__setattr__(self, "failure", f"the reference ({self.reference_name or 'reference'}) "
                               f"has no finite value")
        if self.comparison in ("rel", "abs", "at_most", "at_least") and not _finite(self.tolerance):
            raise ValueError(f"{self.metric}: a {self.comparison} verdict needs a finite tolerance")

    @property
    def model_failure(self) -> bool:
        return self.failure is not None or not _finite(self.value)

    @property
    def deviation(self) -> float | None:
        """|v - r| (abs), |v - r| / |r| (rel), v (at_most, at_least); None for same_sign."""
        if self.model_failure or (self.comparison in ("rel", "abs") and not _finite(self.reference)):
            return None
        v = float(self.value)
        if self.comparison == "abs":
            return abs(v - float(self.reference))
        if self.comparison == "rel":
            return abs(v - float(self.reference)) / abs(float(self.reference))
        if self.comparison in ("at_most", "at_least"):
            return v
        return None

    @property
    def passed(self) -> bool:
        if self.model_failure:
            return False
        v = float(self.value)
        if self.comparison == "same_sign":
            r = self.reference
            return _finite(r) and ((v > 0 and r > 0) or (v < 0 and r < 0))
        d = self.deviation
        if d is None:
            return False
        if self.comparison == "at_least":
            return d >= self.tolerance
        return d <= self.tolerance

    @property
    def ratio(self) -> float | None:
        """Deviation over tolerance (< 1 passes) for rel / abs / at_most; None otherwise."""
        d = self.deviation
        if d is None or self.comparison not in ("rel", "abs", "at_most") or not self.tolerance:
            return None
        return d / self.tolerance

    def describe(self) -> str:
        """One line: the metric, value against reference, the deviation and its tolerance."""
        if self.model_failure:
            return f"{self.metric}: model failure ({self.failure or 'no finite value'})"
        u = f" {self.unit}" if self.unit else ""
        v = f"{float(self.value):.6g}{u}"
        ref = f" vs {self.reference_name} {float(self.reference):.6g}{u}" if _finite(self.reference) else ""
        if self.comparison == "rel":
            how = f"deviation {100 * self.deviation:.3g} % (tolerance {100 * self.tolerance:.3g} %)"
        elif self.comparison == "abs":
            how = f"deviation {self.deviation:.3g}{u} (tolerance {self.tolerance:.3g}{u})"
        elif self.comparison == "at_most":
            how = f"must be <= {self.tolerance:.3g}{u}"
        elif self.comparison == "at_least":
            how = f"must be >= {self.tolerance:.3g}{u}"
        else:
            how = "same sign required"
        return f"{self.metric}: {v}{ref}; {how}"

    def to_dict(self) -> dict:
        d = asdict(self)
        d.update(passed=self.passed, deviation=self.deviation, model_failure=self.model_failure)
        return d


def _verdict(kind, metric, value, tolerance, reference=None, reference_name="", kw=None):
    """``kw``: the other fields of :class:`Verdict` (``unit``, ``counts``, ``beside``, ...)."""
    kw = kw or {}
    where = {"abs": "absolute"}.get(kind, kind)
    options.check(f"verdicts.{where}", kw, [f.name for f in fields(Verdict)][6:])
    return Verdict(metric, value, kind, tolerance, reference, reference_name, **kw)


def rel(metric, value, reference, tolerance, reference_name="", **kw) -> Verdict:
    return _verdict("rel", metric, value, tolerance, reference, reference_name, kw)


def absolute(metric, value, reference, tolerance, reference_name="", **kw) -> Verdict:
    return _verdict("abs", metric, value, tolerance, reference, reference_name, kw)


def at_most(metric, value, tolerance, **kw) -> Verdict:
    return _verdict("at_most", metric, value, tolerance, kw=kw)


def at_least(metric, value, tolerance, **kw) -> Verdict:
    return _verdict("at_least", metric, value, tolerance, kw=kw)


def same_sign(metric, value, reference, reference_name="", **kw) -> Verdict:
    return _verdict("same_sign", metric, value, None, reference, reference_name, kw)


def worst(verdicts):
    """The verdict that decides the check's headline: the first failure, else the one
    closest to its tolerance."""
    counted = [v for v in verdicts if v.counts]
    if not counted:
        return None
    failed = [v for v in counted if not v.passed]
    if failed:
        return failed[0]
    # model against model first (the point of a check), bounds after
    rated = ([v for v in counted if v.ratio is not None and v.comparison in ("rel", "abs")]
             or [v for v in counted if v.ratio is not None])
    return max(rated, key=lambda v: v.ratio) if rated else counted[0]
