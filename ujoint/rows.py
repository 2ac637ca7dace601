"""Typed rows of results, and the one "no value".

A row (:class:`Row`) is a dataclass with named, typed fields that also reads as a mapping
(``row["nu_lo"]``, ``{**row}``, ``json``), so tables, reports and ``--json`` take it as they
take a dict while code reads ``row.nu_lo``. Results that hold rows rebuild them from the
plain dicts of a loaded document (:meth:`Row.from_mapping`, which names a missing or
unknown field).

**No value** is ``None`` (JSON ``null``): a scalar that does not exist (no flutter pair
there, no multiplier of that mode, a failed run's rate). NaN appears only as an element of
an array (a grid point with no value, which an array cannot hold as None), and infinity only
where it is the value (a flutter torque that is never reached). :func:`value` turns a float
that is not finite into ``None`` at the boundary between the two.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

from .errors import InputError

NO_VALUE = None


def value(x) -> float | None:
    """``x`` as a float, or :data:`NO_VALUE` if it is None or not finite."""
    if x is None:
        return NO_VALUE
    x = float(x)
    return x if math.isfinite(x) else NO_VALUE


def as_tuple(x):
    """Lists (nested too) as tuples: a frozen row holds no mutable value."""
    return tuple(as_tuple(v) for v in x) if isinstance(x, (list, tuple)) else x


class Row(Mapping):
    """Base of the typed rows (subclasses are dataclasses)."""

    @classmethod
    def field_names(cls) -> tuple:
        return tuple(f.name for f in dataclasses.fields(cls))

    def __getitem__(self, key):
        if key in self.field_names():
            return getattr(self, key)
        raise KeyError(key)

    def __iter__(self):
        return iter(self.field_names())

    def __len__(self):
        return len(self.field_names())

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.field_names()}

    def replace(self, **changes):
        """A copy with ``changes`` (field names; an unknown one is refused)."""
        from .options import check

        check(f"{type(self).__name__}.replace", changes, self.field_names())
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_mapping(cls, d, where: str = "row"):
        """The row of a mapping (a loaded document's dict); a field it lacks (without a
        default) or one the row does not have is an :class:`InputError` naming it."""
        if isinstance(d, cls):
            return d
        if not isinstance(d, Mapping):
            raise InputError(f"{where}: expected a {cls.__name__} (a mapping), got {type(d).__name__}")
        names = cls.field_names()
        unknown = sorted(set(d) - set(names))
        if unknown:
            raise InputError(f"{where}: unknown field {unknown[0]!r} of {cls.__name__}")
        required = [f.name for f in dataclasses.fields(cls)
                    if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
        missing = [k for k in required if k not in d]
        if missing:
            raise InputError(f"{where}: {cls.__name__} lacks field {missing[0]!r}")
        return cls(**{k: as_tuple(v) for k, v in d.items()})


@dataclasses.dataclass(frozen=True)
class ZoneInterval(Row):
    """One unstable interval in nu at one Gamma (:func:`reduced_models.stability.zones`,
    :func:`multibody.floquet.zones`). ``open_lo``/``open_hi``: the interval reaches the end
    of the scanned range there (its edge lies beyond it). The reduced models name the zone
    (``kind``: principal, sum or difference; ``modes``: the at-rest modes; ``order`` k of
    nu = (nu_i +- nu_j) / 2k; ``emanation_nu``; ``crossing``: the multipliers' exit, +1 or
    -1); the multibody model gives the growth at its centre. ``paper_name``: the paper's
    numeral where the case is the paper's (:func:`comparisons.paper.name_zones`)."""

    nu_lo: float
    nu_hi: float
    width_rpm: float
    label: str
    open_lo: bool = False
    open_hi: bool = False
    kind: str | None = None
    modes: tuple | None = None
    order: int | None = None
    coincident: tuple | None = None
    emanation_nu: float | None = None
    crossing: str | None = None
    growth_per_revolution: float | None = None
    paper_name: str | None = None

    @property
    def centre(self) -> float:
        return 0.5 * (self.nu_lo + self.nu_hi)

    def contains(self, nu: float, tol: float = 0.0) -> bool:
        return self.nu_lo - tol <= nu <= self.nu_hi + tol


@dataclasses.dataclass(frozen=True)
class PairThreshold(Row):
    """The flutter threshold of one lateral mode pair (:class:`reduced_models.flutter.
    PairFlutterResult`): pair 0 the bearing pair, j the j-th bending pair; ``nu_n`` its
    at-rest frequencies (None: no second mode); ``threshold`` the lowest Gamma_f over the
    speeds and ``at_nu`` where (None: no flutter below gamma_max)."""

    pair: int
    nu_n: tuple
    threshold: float | None
    at_nu: float | None
