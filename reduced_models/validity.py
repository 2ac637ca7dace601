"""Where each reduced model describes the shaft, with the number that decides.

* **The rigid models** (eqs 19-21, the exact joint) take the shaft as a rigid rod on the
  bearing spring: valid while its bending is no part of the bearing modes, i.e. while the
  rigid model's two bearing frequencies lie within :data:`RIGID_TOLERANCE` (3 %) of the
  flexible shaft's (Galerkin, 4 terms). The laboratory shaft: 0.45 %; a stiff bearing under a
  long tube (the bearing modes near the first bending mode): 7-15 %.
* **The flexible models** (Galerkin eq 31, the FE shaft), pair by pair: *converged* when the
  pair's at-rest frequencies move by less than :data:`CONVERGED` (0.1 %) as the model is
  refined (Galerkin: two more terms; FE: twice the elements); *within beam theory* when the
  estimated shear error of the pair (:meth:`ujoint.cases.Case.shear_error`: neither model has
  shear deformation) is below :data:`BEAM_THEORY_TOLERANCE` (5 %). A pair that is not both
  is not the shaft's: its numbers (a flutter threshold) are the model's.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .frequencies import lateral_pairs, modes_at_rest

RIGID_TOLERANCE = 0.03
CONVERGED = 1e-3
BEAM_THEORY_TOLERANCE = 0.05


@dataclass(frozen=True)
class PairValidity:
    """One lateral mode pair (0: the bearing pair; j: bending pair j) of a flexible model."""

    pair: int
    nu_n: tuple  # the pair's at-rest frequencies (units of Omega0)
    change: float  # largest relative change of them under refinement
    shear_error: float  # estimated, against a Timoshenko beam (0 for the bearing pair)

    @property
    def converged(self) -> bool:
        return self.change <= CONVERGED

    @property
    def within_beam_theory(self) -> bool:
        return self.shear_error <= BEAM_THEORY_TOLERANCE

    @property
    def valid(self) -> bool:
        return self.converged and self.within_beam_theory

    def describe(self) -> str:
        if self.valid:
            return "valid"
        why = []
        if not self.converged:
            why.append(f"not converged (its frequency moves {100 * self.change:.2g} % on "
                       "refinement)")
        if not self.within_beam_theory:
            why.append(f"beyond beam theory (shear ~{100 * self.shear_error:.2g} %)")
        return ", ".join(why)


@dataclass(frozen=True)
class Validity:
    """Whether a model describes the case's shaft, and the number that decides."""

    model: str
    valid: bool
    reason: str  # one line: the deciding number against its limit
    pairs: tuple = field(default=())  # of PairValidity (flexible models)

    def valid_pairs(self) -> list[int]:
        return [p.pair for p in self.pairs if p.valid]

    def to_dict(self) -> dict:
        return {"model": self.model, "valid": self.valid, "reason": self.reason,
                "pairs": [{"pair": p.pair, "nu_n": list(p.nu_n), "change": p.change,
                           "shear_error": p.shear_error, "valid": p.valid,
                           "status": p.describe()} for p in self.pairs]}


def _unloaded(case):
    # at rest and unloaded no load law acts (docs/idealization.md)
    return case.with_idealization(load_law="constant")


def rigid_mismatch(case) -> float:
    """Largest relative difference of the rigid model's two bearing frequencies from the
    flexible shaft's (Galerkin, 4 terms), at rest."""
    from .flexible import FlexibleLinear
    from .rigid import RigidLinear

    c = _unloaded(case)
    rigid = np.sort(modes_at_rest(RigidLinear(c))[0][:2])
    flex = np.sort(modes_at_rest(FlexibleLinear(c, 4))[0][:2])
    return float(np.max(np.abs(rigid / flex - 1.0)))


def rigid_validity(case, model: str = "rigid") -> Validity:
    d = rigid_mismatch(case)
    ok = d <= RIGID_TOLERANCE
    reason = (f"the rigid model's bearing frequencies are {100 * d:.2g} % off the flexible "
              f"shaft's (limit {100 * RIGID_TOLERANCE:g} %)")
    if not ok:
        reason += ": the shaft's bending is part of the bearing modes; use a flexible model"
    return Validity(model, ok, reason)


def _pairs(model):
    """{pair: [nu_n of its modes]} of a linear model's at-rest lateral modes."""
    rest = modes_at_rest(model)
    out = {}
    for nu, p in zip(rest[0], lateral_pairs(model, rest)):
        if p >= 0:
            out.setdefault(int(p), []).append(float(nu))
    return out


def _refined(model):
    from .fe import FiniteElementShaft
    from .flexible import FlexibleLinear

    if isinstance(model, FiniteElementShaft):
        return FiniteElementShaft(model.case, 2 * model.elements, "all", model.beam_theory,
                                  model.root, model.root_torque, model.end, model.speed_ratio)
    if isinstance(model, FlexibleLinear):
        return FlexibleLinear(model.case, model.terms + 2, model.speed_ratio, model.rotary)
    raise TypeError(f"no refinement of {type(model).__name__}")


def flexible_validity(model) -> Validity:
    """Pair by pair: converged under refinement, and within beam theory (module docstring)."""
    mine, fine = _pairs(model), _pairs(_refined(model))
    rows = []
    for p, nus in sorted(mine.items()):
        ref = fine.get(p, [])
        change = (max(abs(a / b - 1.0) for a, b in zip(sorted(nus), sorted(ref)))
                  if len(ref) >= len(nus) else float("inf"))
        rows.append(PairValidity(p, tuple(nus), float(change),
                                 0.0 if p == 0 else model.case.shear_error(p)))
    good = [r.pair for r in rows if r.valid]
    bad = [r for r in rows if not r.valid]
    if not bad:
        reason = (f"all {len(rows)} pairs converged (under {100 * CONVERGED:g} % on "
                  f"refinement) and within beam theory (shear under "
                  f"{100 * BEAM_THEORY_TOLERANCE:g} %)")
    else:
        first = bad[0]
        reason = (f"pairs {_span(good)} valid; from pair {first.pair} on: {first.describe()}"
                  if good else f"no pair valid: pair {first.pair} {first.describe()}")
    return Validity(model.name, bool(good) and 0 in good, reason, tuple(rows))


def _span(pairs) -> str:
    return f"{pairs[0]}-{pairs[-1]}" if len(pairs) > 1 else f"{pairs[0]}"


def validity(model) -> Validity:
    """The validity of any reduced model on its case (module docstring)."""
    if hasattr(model, "terms") or hasattr(model, "elements"):
        return flexible_validity(model)
    return rigid_validity(model.case, model.name)


def describe(model, pairs=None) -> tuple[dict, str]:
    """(dict, line) of :func:`validity` (the registry's validity of a reduced model)."""
    v = validity(model)
    return v.to_dict(), v.reason


def describe_rigid_shaft(model, pairs=None) -> tuple[dict, str]:
    """(dict, line): whether any model of a rigid shaft (here the multibody one) suits the
    case's shaft, by the rigid model's bearing frequencies against the flexible shaft's."""
    v = rigid_validity(model.case, model.name)
    return v.to_dict(), v.reason
