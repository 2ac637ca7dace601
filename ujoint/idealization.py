"""Which idealization a model implements, and the one refusal every model gives otherwise.

A case declares its machine once (:attr:`ujoint.cases.Case.idealization`). Each model
declares, field by field, the values it implements (:class:`Implements`); building a model
on a case whose idealization it does not implement raises :class:`ujoint.errors.InputError`
with one line that names the case file, the model, the field and the value, and says what
the model does implement. Comparisons take the idealization from the models themselves
(:func:`same_machine`), so two models of different machines are never set side by side.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .cases import IDEALIZATION_FIELDS, Case
from .errors import InputError


class MixedComparison(InputError):
    """Two models of one comparison run different idealizations."""


@dataclass(frozen=True)
class Implements:
    """Values a model implements, per idealization field (a field left out: every value).
    ``why``: field -> a short reason the other values are refused, for the message."""

    values: dict = field(default_factory=dict)
    why: dict = field(default_factory=dict)

    def __post_init__(self):
        for k, vals in self.values.items():
            if k not in IDEALIZATION_FIELDS:
                raise ValueError(f"unknown idealization field {k!r}")
            bad = [v for v in vals if v not in IDEALIZATION_FIELDS[k]]
            if bad:
                raise ValueError(f"idealization.{k}: unknown values {bad}")

    def allows(self, name: str, value) -> bool:
        return name not in self.values or value in self.values[name]

    def check(self, model: str, case: Case, fields=None) -> None:
        """InputError naming the first field of ``case`` (of ``fields``, default all) that
        ``model`` does not implement."""
        ideal = case.idealization.as_dict()
        for name in IDEALIZATION_FIELDS if fields is None else fields:
            value = ideal[name]
            if not self.allows(name, value):
                refuse(model, case, name, value, ", ".join(self.values[name]),
                       self.why.get(name))


def refuse(model: str, case: Case, name: str, value, implemented: str, why: str | None = None):
    """Raise the one-line refusal (also for conditions :class:`Implements` cannot state)."""
    reason = f" ({why})" if why else ""
    raise InputError(f"{case.source}: {model} does not implement idealization.{name} = "
                     f"{value!r}{reason}; it implements {implemented}. Set it in the case's "
                     f"[idealization] table or on the command line")


def machine_of(model) -> dict:
    """The idealization a model runs (its ``idealization()`` if it has one, else its
    case's), as a dict."""
    get = getattr(model, "idealization", None)
    ideal = get() if callable(get) else model.case.idealization
    return ideal.as_dict() if hasattr(ideal, "as_dict") else dict(ideal)


def same_machine(*models, what: str = "comparison", equivalent=()) -> dict:
    """The common idealization of ``models``; :class:`MixedComparison` naming the first
    field in which two of them differ. ``equivalent``: fields the caller has shown not to
    matter for this comparison (e.g. the bearing law about a straight joint's axis, where
    both laws linearize to eq 21); they may differ and are reported as such."""
    ref = machine_of(models[0])
    for m in models[1:]:
        other = machine_of(m)
        for k, v in ref.items():
            if k in equivalent and other.get(k) != v:
                ref[k] = f"{v} / {other.get(k)} (equivalent here)"
                continue
            if k in equivalent:
                continue
            if other.get(k) != v:
                raise MixedComparison(
                    f"{what}: {getattr(models[0], 'name', models[0])} and "
                    f"{getattr(m, 'name', m)} run different machines ({k}: {v!r} against "
                    f"{other.get(k)!r}); compare models of the same idealization")
    return ref
