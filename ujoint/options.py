"""Keyword options that cannot be misspelled.

Every public function that takes ``**options`` passes them through :func:`check` before it
uses them: a name no consumer reads is refused with :class:`UnknownOption` (an
:class:`~ujoint.errors.InputError` and a ``TypeError``, so it reads as one line in the CLI
and as the usual wrong-keyword error in Python), naming the function, the option, the close
matches and what it takes. ``tests/test_options.py`` finds every such function and shows
that each one refuses a misspelling.
"""

from __future__ import annotations

import difflib
import functools
import inspect
import warnings
from collections.abc import Callable, Iterable, Mapping

from .errors import InputError


class UnknownOption(InputError, TypeError):
    """A keyword option that the function (and everything it passes options to) does not
    read; the message names the function and the option."""


class IgnoredOptionWarning(UserWarning):
    """An option that exists but does not apply here (another Floquet method's tuning knob);
    it is ignored, and the message names it."""


@functools.lru_cache(maxsize=None)
def keywords(func: Callable, skip: tuple[str, ...] = ()) -> frozenset[str]:
    """The names ``func`` takes by keyword (a dataclass: its fields through ``__init__``).
    Cached: :func:`reduced_models.stability.floquet` asks on every call, inside root
    finding."""
    return frozenset(p.name for p in inspect.signature(func).parameters.values()
                     if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)
                     and p.name not in skip)


def check(where: str, given: Mapping, allowed: Iterable[str]) -> None:
    """Refuse the first name in ``given`` that is not in ``allowed``."""
    allowed = set(allowed)
    unknown = sorted(set(given) - allowed)
    if not unknown:
        return
    name = unknown[0]
    close = difflib.get_close_matches(name, sorted(allowed), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    takes = ", ".join(sorted(allowed)) if allowed else "no options"
    raise UnknownOption(f"{where}: unknown option {name!r}{hint}; it takes {takes}")


def split(where: str, given: Mapping, own: Iterable[str], others: Iterable[str]) -> dict:
    """``given`` restricted to ``own``: names in ``others`` only (options that exist for a
    sibling, e.g. another Floquet method) are dropped with an :class:`IgnoredOptionWarning`;
    names in neither are refused (:func:`check`)."""
    own = set(own)
    check(where, given, own | set(others))
    dropped = sorted(set(given) - own)
    if dropped:
        warnings.warn(f"{where}: option(s) {', '.join(dropped)} do not apply here; ignored",
                      IgnoredOptionWarning, stacklevel=3)
    return {k: v for k, v in given.items() if k in own}
